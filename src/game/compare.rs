//! Every escape point of a workspace as a game (`vigil game FILE --compare`): the
//! straight-line numbers of `vigil decompose` beside L* from the kernel with the workspace's
//! obstacles, and the free-space references of `vigil game` for the same rotation.
//!
//! # The approach
//!
//! A number needs a configuration. For each escape point E with safe arcs S, the target
//! runs straight at E from a start position with heading h and the rod at φ (relative angle
//! θ₀ = φ + π/2 − h):
//!
//! * [`Approach::Worst`] (default): the straight approach with the largest straight-line
//!   escape distance L among 72 headings × 72 rod angles (5° steps) whose start
//!   configuration E − L·u(h), φ has a free rod and whose straight run to E stays in free
//!   space, and likewise for starts up to Lss/2 farther back on the same ray (room to read
//!   the kernel's boundary) — the case the seed's formula is most relied on at that point;
//! * [`Approach::Given`]: one rod configuration (with `vigil game FILE --compare --approach
//!   initial`, the file's `[initial]`), the target heading straight from its position at
//!   every escape point, as `vigil decompose` assumes.
//!
//! # The numbers
//!
//! With Δ₊ the positive-sense rotation from φ into S:
//!
//! * `straight` — the exact straight-line minimum over both senses and the arcs' ends (as
//!   `vigil decompose`'s "L exact"); `paper` — the seed's bound, positive sense, Δ₊;
//! * `antagonistic`, `fixed_sense`, `guaranteed` — the free-space references of
//!   [`evaluate`](super::evaluate) for the same θ₀ and rotation (the antagonistic bound for
//!   the arc of width |S|, only for a single safe arc);
//! * `kernel` — L* along the approach ray from the kernel of the requirement (E, S) *with
//!   the workspace's obstacles*: the target may not enter them, the rod must stay free, the
//!   observer turns at the maximal rates or holds the rod. The ray is cut where a start
//!   on it stops being free (the rod blocked, or the straight run to E crossing an
//!   obstacle).
//!
//! A straight-line number is flagged when it lies below L* by more than one grid cell:
//! starting the rotation there loses to some target path. With obstacles the free-space
//! ordering straight ≤ antagonistic ≤ L* ≤ fixed sense ≤ guaranteed keeps only its first
//! link, straight ≤ L* (obstacles take options from the observer, so L* may exceed the
//! free-space references, and they also hem the target in, so it may fall below them).

use std::f64::consts::{FRAC_PI_2, TAU};

use serde::Serialize;

use super::{
    angles_for, antagonistic_among_walls, fixed_sense_with, kernel, EscapeRequirement, FixedSense,
    FixedSenseSettings, GridWindow, Kernel, KernelDistance, KernelProblem, KernelSettings, Seed,
    WallAntagonistic, WallApproach, WallSettings,
};

use crate::bounds::{Kinematics, Rotation};
use crate::decomposition::{
    assess_with, decompose, escape_locus, escape_points, ConditionSettings, DeclaredEscape,
    EscapeKind, EscapePoint, ObstacleSummary,
};
use crate::error::{Error, Parameter, Result};
use crate::geometry::{Environment, RodConfig};
use crate::obstacle::ObstacleSettings;
use crate::plane::Sense;
use crate::plane::{unit, Vec2};
use crate::progress::{Progress, Steps};

/// How the target approaches each escape point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Approach {
    /// Per escape point, the straight approach with the largest straight-line escape
    /// distance (see the module documentation).
    Worst,
    /// This rod configuration, the target heading straight at every escape point.
    Given(RodConfig),
}

/// Settings of [`compare`], with documented defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct CompareSettings {
    /// The kernel grid (default 61 × 61 × 96 nodes, 64 headings, maximal rates and holding
    /// still; the φ nodes are raised so that the rotation spans `min_rotation_cells`).
    pub kernel: KernelSettings,
    /// At least this many φ cells across the rotation (default 24, at most 2048 nodes).
    pub min_rotation_cells: usize,
    /// Window half width relative to the farthest the free-space fixed-sense optimal path
    /// gets from E (default 1.3, as [`evaluate`](super::evaluate)).
    pub window_factor: f64,
    /// Smallest window half width, in Lss (default 2).
    pub min_half_width: f64,
    /// Headings and rod angles of the worst-approach search, each (default 72: 5° steps).
    pub approach_samples: usize,
    /// Room behind a worst-approach start, in Lss (default 0.5): starts on the approach ray
    /// from L to L + this margin must be free too, so that the kernel's boundary can be read
    /// there (a start with its rod grazing a wall lies within a cell of the collision set,
    /// which the grid resolves conservatively as lost).
    pub approach_margin: f64,
    /// The exact fixed-sense computation.
    pub fixed_sense: FixedSenseSettings,
    /// The antagonistic search among the walls.
    pub antagonistic: WallSettings,
}

impl Default for CompareSettings {
    fn default() -> Self {
        CompareSettings {
            kernel: KernelSettings {
                nodes: 61,
                angles: 96,
                hold: true,
                ..KernelSettings::default()
            },
            min_rotation_cells: 24,
            window_factor: 1.3,
            min_half_width: 2.0,
            approach_samples: 72,
            approach_margin: 0.5,
            fixed_sense: FixedSenseSettings::default(),
            antagonistic: WallSettings::default(),
        }
    }
}

/// The configuration a row is computed for. Its output form has the angles in degrees
/// (`heading_deg`, `rod_angle_deg`, `theta0_deg`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ApproachState {
    /// Target heading h (radians), straight at the escape point.
    #[serde(
        rename = "heading_deg",
        serialize_with = "crate::plane::degrees::serialize"
    )]
    pub heading: f64,
    /// Rod angle φ (radians, absolute).
    #[serde(
        rename = "rod_angle_deg",
        serialize_with = "crate::plane::degrees::serialize"
    )]
    pub rod_angle: f64,
    /// Relative angle θ₀ = φ + π/2 − h (radians).
    #[serde(
        rename = "theta0_deg",
        serialize_with = "crate::plane::degrees::serialize"
    )]
    pub theta0: f64,
    /// Where the target starts: the given position, or E − L·u(h) for the worst approach.
    pub start: [f64; 2],
    /// Its distance to the escape point.
    pub distance: f64,
    /// How far from E the approach ray holds free starts: from the start outwards, the rod
    /// free and the straight run to E in free space, up to the kernel window's edge. L* is
    /// read on the ray up to there.
    pub ray: f64,
}

/// One escape point's row.
#[derive(Debug, Clone, PartialEq)]
pub struct PointComparison {
    /// Index among the escape points (as `vigil decompose` numbers them).
    pub index: usize,
    /// What makes it an escape point.
    pub kind: EscapeKind,
    /// Its position.
    pub position: [f64; 2],
    /// Its safe arcs, `[start, end]` in degrees.
    pub safe_arcs_deg: Vec<[f64; 2]>,
    /// The approach (`None` for the worst approach to a point without safe arcs).
    pub approach: Option<ApproachState>,
    /// Positive-sense rotation Δ₊ into the safe arcs (radians).
    pub rotation: Option<f64>,
    /// Exact straight-line minimum, both senses.
    pub straight: Option<Rotation>,
    /// The seed's bound, positive sense.
    pub paper: Option<Rotation>,
    /// Among the walls, same approach: lower bound on L* from legal polylines against the
    /// path-knowing observer ([`antagonistic_among_walls`]), never below the obstacle
    /// bracket's lower end.
    pub antagonistic: Option<WallAntagonistic>,
    /// Free space, same rotation: the seed's observer against any target path.
    pub fixed_sense: Option<f64>,
    /// Free space, same rotation: Vt·Lss·Δ₊/(Vo − Vt).
    pub guaranteed: Option<f64>,
    /// L* with the workspace's obstacles (`None` without safe arcs: no distance is safe).
    pub kernel: Option<KernelDistance>,
    /// L_obs among the walls for the same straight approach (heading and rod angle): the
    /// obstacle bracket of [`crate::obstacle`] at its default N, `None` without safe arcs.
    /// A straight target is one of the kernel's target paths, so L_obs ≤ L* (to a cell).
    pub obstacle: Option<ObstacleSummary>,
    /// `straight` lies below L* by more than one grid cell.
    pub straight_below_kernel: bool,
    /// `paper` lies below L* by more than one grid cell.
    pub paper_below_kernel: bool,
}

/// The rows of [`compare`], with the kernels for loci and figures.
pub struct Comparison {
    /// One row per escape point.
    pub points: Vec<PointComparison>,
    escape: Vec<EscapePoint>,
    kernels: Vec<Option<Kernel>>,
}

/// An escape point's escape-distance locus for one rod angle: target positions E − L(h)·u(h)
/// over approach headings h, from the kernel and from the straight-line formula (`None`
/// where the value does not exist for that heading).
#[derive(Debug, Clone, PartialEq)]
pub struct LocusPair {
    /// Index of the escape point.
    pub point: usize,
    /// Approach headings (radians).
    pub headings: Vec<f64>,
    /// From L* of the kernel (the ray cut where it leaves free space).
    pub kernel: Vec<Option<Vec2>>,
    /// From the exact straight-line distance ([`escape_locus`]); `None` where the straight
    /// run from that start to the point would cross an obstacle.
    pub straight: Vec<Option<Vec2>>,
}

/// Compares the straight-line escape distances with L* at every escape point of `env` at
/// speeds `kin` (see the module documentation): the escape points the decomposition finds
/// and the `declared` ones ([`escape_points`]). `progress`, when given, is advanced once per
/// escape point, with the number of escape points as the total.
///
/// ```no_run
/// use vigil::game::{compare, Approach, CompareSettings};
/// use vigil::problem::Problem;
/// let p = Problem::load("problems/convex-corner.toml")?;
/// let settings = CompareSettings::default();
/// let c = compare(&p.environment, &p.kinematics, &p.escape_points, Approach::Worst, &settings, None)?;
/// for row in &c.points {
///     let l = row.kernel.as_ref().and_then(|k| k.distance);
///     println!("{}: straight {:?}, L* {:?}", row.index, row.straight.map(|s| s.distance), l);
/// }
/// # Ok::<(), vigil::Error>(())
/// ```
///
/// # Errors
/// [`Error::InvalidParameter`] for bad settings or a rod length of `kin` that is not the
/// environment's (`lss`); errors of the decomposition, the SOCP layer and the kernel.
pub fn compare(
    env: &Environment,
    kin: &Kinematics,
    declared: &[DeclaredEscape],
    approach: Approach,
    settings: &CompareSettings,
    progress: Option<&dyn Progress>,
) -> Result<Comparison> {
    settings.kernel.validate()?;
    if !(4..=4096).contains(&settings.approach_samples) {
        return Err(Error::invalid(
            Parameter::ApproachSamples,
            "must be between 4 and 4096",
            settings.approach_samples,
        ));
    }
    for (name, v) in [
        (Parameter::WindowFactor, settings.window_factor),
        (Parameter::MinHalfWidth, settings.min_half_width),
        (Parameter::ApproachMargin, settings.approach_margin),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(Error::invalid(name, "must be a positive finite number", v));
        }
    }
    env.require_lss(kin.lss())?;
    let d = decompose(env)?;
    let escape = escape_points(env, &d, declared);
    let mut points = Vec::with_capacity(escape.len());
    let mut kernels = Vec::with_capacity(escape.len());
    let mut references = References::default();
    let steps = Steps::new(progress, escape.len());
    for (index, e) in escape.iter().enumerate() {
        let (row, kern) = compare_point(env, kin, index, e, approach, settings, &mut references)?;
        points.push(row);
        kernels.push(kern);
        steps.step();
    }
    Ok(Comparison {
        points,
        escape,
        kernels,
    })
}

/// Straight-line escape distance at `e` for a target heading straight at it from `start`
/// with the rod at `phi`, through [`assess_with`] (the numbers of `vigil decompose`).
fn straight(kin: &Kinematics, e: &EscapePoint, start: Vec2, phi: f64) -> Result<Option<Rotation>> {
    let one = EscapePoint {
        extent: vec![e.position],
        ..e.clone()
    };
    let settings = ConditionSettings {
        bracket: false,
        ..ConditionSettings::default()
    };
    let a = assess_with(
        kin,
        std::slice::from_ref(&one),
        RodConfig::new(start, phi),
        &settings,
    )?;
    Ok(a.statuses
        .into_iter()
        .next()
        .and_then(|s| s.escape)
        .map(|x| x.exact))
}

/// Two straight-line distances within this relative difference are a tie: the first
/// sampled approach keeps it, so that rounding (which differs between units) does not
/// choose among symmetric approaches.
const TIE: f64 = 1e-9;

/// The worst straight approach (largest straight-line L over the sampled headings and rod
/// angles whose starts are free from L to L + `margin` along the ray, runs included; a
/// tie within [`TIE`] keeps the first in sampling order).
fn worst_approach(
    env: &Environment,
    kin: &Kinematics,
    e: &EscapePoint,
    samples: usize,
    margin: f64,
) -> Result<Option<(f64, f64, f64)>> {
    if e.safe_arcs.is_empty() {
        return Ok(None);
    }
    let mut best: Option<(f64, f64, f64)> = None;
    for ih in 0..samples {
        let h = TAU * ih as f64 / samples as f64;
        for ip in 0..samples {
            let phi = TAU * ip as f64 / samples as f64;
            let Some(r) = straight(kin, e, e.position - unit(h), phi)? else {
                continue;
            };
            let l = r.distance;
            if best.is_some_and(|b| l <= b.2 * (1.0 + TIE)) {
                continue;
            }
            let room = (0..=MARGIN_SAMPLES).all(|k| {
                let d = l + margin * k as f64 / MARGIN_SAMPLES as f64;
                let start = e.position - unit(h) * d;
                env.is_free(start, phi) && env.segment_is_free(start, e.position)
            });
            if room {
                best = Some((h, phi, l));
            }
        }
    }
    Ok(best)
}

/// Samples of the room behind a worst-approach start.
const MARGIN_SAMPLES: usize = 8;

/// How far the ray from `e` backwards along −`dir` holds free starts for rod angle `phi`:
/// from distance `from` outwards, up to `max`, the target's straight run to `e` stays in
/// free space and the rod is free (marching in steps of `step`, the last one bisected to
/// 10⁻⁹·`max`). `None` when the start at `from` itself is not free.
fn free_ray(
    env: &Environment,
    e: Vec2,
    dir: Vec2,
    phi: f64,
    from: f64,
    max: f64,
    step: f64,
) -> Option<f64> {
    let ok = |d: f64| {
        let p = e - dir * d;
        env.is_free(p, phi) && env.segment_is_free(p, e)
    };
    if !ok(from) {
        return None;
    }
    let mut lo = from;
    while lo < max {
        let hi = (lo + step).min(max);
        if ok(hi) {
            lo = hi;
            continue;
        }
        let mut hi = hi;
        while hi - lo > 1e-9 * max {
            let mid = 0.5 * (lo + hi);
            if ok(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        return Some(lo);
    }
    Some(max)
}

/// The free-space fixed-sense references of the rows computed so far, by (θ₀, Δ₊) to
/// 1e-9 rad: points that need the same rotation (the symmetric corners of a square, say)
/// share them.
#[derive(Default)]
struct References {
    done: Vec<(RotationKey, FixedSense)>,
}

/// θ₀ and Δ₊ in units of 1e-9 rad.
type RotationKey = (i64, i64);

impl References {
    /// The fixed-sense result for start θ₀ and positive-sense rotation Δ₊.
    fn get(
        &mut self,
        kin: &Kinematics,
        theta0: f64,
        delta: f64,
        settings: &CompareSettings,
    ) -> Result<&FixedSense> {
        // Rotations equal to 1e-9 rad (the same corner seen mirrored, say) are the same.
        let q = |x: f64| (x * 1e9).round() as i64;
        let key = (q(theta0), q(delta));
        let i = match self.done.iter().position(|d| d.0 == key) {
            Some(i) => i,
            None => {
                let fixed = fixed_sense_with(kin, theta0, delta, &settings.fixed_sense)?;
                self.done.push((key, fixed));
                self.done.len() - 1
            }
        };
        Ok(&self.done[i].1)
    }
}

/// The row of escape point `e` (number `index`) and its kernel (`None` without an approach
/// or without safe arcs).
fn compare_point(
    env: &Environment,
    kin: &Kinematics,
    index: usize,
    e: &EscapePoint,
    approach: Approach,
    settings: &CompareSettings,
    references: &mut References,
) -> Result<(PointComparison, Option<Kernel>)> {
    let q = e.position;
    let mut row = empty_row(index, e);
    let Some((h, phi, start)) = approach_to(env, kin, e, approach, settings)? else {
        return Ok((row, None));
    };
    let theta0 = phi + FRAC_PI_2 - h;
    let mut state = ApproachState {
        heading: h,
        rod_angle: phi,
        theta0,
        start: [start.x, start.y],
        distance: (q - start).norm(),
        ray: 0.0,
    };
    if e.safe_arcs.is_empty() {
        row.approach = Some(state);
        return Ok((row, None));
    }
    let straight = straight(kin, e, start, phi)?;
    let scene = crate::obstacle::Scene::new(env, kin)?;
    let o = scene.bracket(q, h, phi, &e.safe_arcs, &ObstacleSettings::default())?;
    row.obstacle = Some(ObstacleSummary {
        outcome: o.name(),
        lower: o.lower(),
        upper: o.upper(),
    });
    // The positive-sense rotation into the nearest arc.
    let delta = e
        .safe_arcs
        .iter()
        .map(|a| a.as_safe_arc().delta_from(phi, Sense::Positive))
        .fold(f64::INFINITY, f64::min);
    let paper = kin.rotation(theta0, delta, Sense::Positive);
    let fixed = references.get(kin, theta0, delta, settings)?;
    let guaranteed = kin.vt() * kin.lss() * delta / (kin.vo() - kin.vt());

    let straight_l = straight.map_or(0.0, |s| s.distance);
    let half = (settings.window_factor * fixed.reach().max(straight_l))
        .max(settings.min_half_width * kin.lss());
    let mut ks = settings.kernel.clone();
    let needed = straight.map_or(delta, |s| s.delta).min(delta);
    ks.angles = angles_for(ks.angles, needed, settings.min_rotation_cells);
    let kern = point_kernel(env, kin, e, half, &ks)?;
    let dir = unit(h);
    let max = half * std::f64::consts::SQRT_2;
    let cell = 2.0 * half / (ks.nodes - 1) as f64;
    state.ray =
        free_ray(env, q, dir, phi, state.distance, max, 0.25 * cell).unwrap_or(state.distance);
    let distance = if straight.is_some_and(|s| s.delta == 0.0) {
        Some(0.0)
    } else {
        kern.escape_distance_within(dir, phi, state.ray)
    };
    let cell = kern.resolution().cell;
    let below = |x: f64| distance.is_none_or(|l| x < l - cell);
    row.straight_below_kernel = straight.is_some_and(|s| below(s.distance));
    row.paper_below_kernel = below(paper.distance);
    row.approach = Some(state);
    row.rotation = Some(delta);
    row.straight = straight;
    row.paper = Some(paper);
    row.antagonistic = Some(antagonistic_among_walls(
        &scene,
        &WallApproach {
            point: q,
            heading: h,
            phi,
            safe: &e.safe_arcs,
            straight: straight_bound(&o, straight, state.ray),
            reach: state.ray,
        },
        &[Seed {
            path: &fixed.path,
            distance: None,
        }],
        &settings.antagonistic,
    )?);
    row.fixed_sense = Some(fixed.distance);
    row.guaranteed = Some(guaranteed);
    row.kernel = Some(KernelDistance {
        distance,
        resolution: Some(kern.resolution().clone()),
    });
    Ok((row, Some(kern)))
}

/// The straight run's certified bound for the search among walls: the obstacle bracket's
/// lower end (every straight start below it loses); `reach` when no rotation reaches a safe
/// arc from any start (the target wins from every start on the ray); the free-space
/// straight-line distance where the start is blocked.
fn straight_bound(
    o: &crate::obstacle::ObstacleOutcome,
    straight: Option<Rotation>,
    reach: f64,
) -> f64 {
    use crate::obstacle::ObstacleOutcome;
    match o {
        ObstacleOutcome::Escapes => reach,
        ObstacleOutcome::Blocked => straight.map_or(0.0, |s| s.distance),
        _ => o.lower().unwrap_or(0.0),
    }
}

/// The row of escape point `e` before anything is computed for it.
fn empty_row(index: usize, e: &EscapePoint) -> PointComparison {
    PointComparison {
        index,
        kind: e.kind.clone(),
        position: [e.position.x, e.position.y],
        safe_arcs_deg: e
            .safe_arcs
            .iter()
            .map(|a| [a.start().to_degrees(), a.end().to_degrees()])
            .collect(),
        approach: None,
        rotation: None,
        straight: None,
        paper: None,
        antagonistic: None,
        fixed_sense: None,
        guaranteed: None,
        kernel: None,
        obstacle: None,
        straight_below_kernel: false,
        paper_below_kernel: false,
    }
}

/// The approach to `e`: heading, rod angle and the target's start (`None` for the worst
/// approach to a point without safe arcs).
fn approach_to(
    env: &Environment,
    kin: &Kinematics,
    e: &EscapePoint,
    approach: Approach,
    settings: &CompareSettings,
) -> Result<Option<(f64, f64, Vec2)>> {
    let q = e.position;
    Ok(match approach {
        Approach::Given(cfg) => {
            let to = q - cfg.target;
            let h = if to.norm() > 0.0 {
                to.y.atan2(to.x)
            } else {
                cfg.phi + FRAC_PI_2
            };
            Some((h, cfg.phi, cfg.target))
        }
        Approach::Worst => worst_approach(
            env,
            kin,
            e,
            settings.approach_samples,
            settings.approach_margin * kin.lss(),
        )?
        .map(|(h, phi, l)| (h, phi, q - unit(h) * l)),
    })
}

/// The kernel of the requirement (`e`, its safe arcs) in `env` over the window of half
/// width `half` about `e`.
fn point_kernel(
    env: &Environment,
    kin: &Kinematics,
    e: &EscapePoint,
    half: f64,
    settings: &KernelSettings,
) -> Result<Kernel> {
    let q = e.position;
    let problem = KernelProblem {
        kinematics: *kin,
        arena: env,
        requirement: Some(EscapeRequirement {
            point: q,
            safe_arcs: e.safe_arcs.iter().map(|a| a.as_safe_arc()).collect(),
        }),
        window: GridWindow {
            center: [q.x, q.y],
            half_width: half,
        },
    };
    kernel(&problem, settings)
}

impl Comparison {
    /// The kernel computed for escape point `index` (`None` without safe arcs).
    pub fn kernel(&self, index: usize) -> Option<&Kernel> {
        self.kernels.get(index).and_then(Option::as_ref)
    }

    /// The escape points, as [`escape_points`] gives them.
    pub fn escape_points(&self) -> &[EscapePoint] {
        &self.escape
    }

    /// The escape point whose straight-line number falls farthest below L* (the most
    /// telling figure), the lowest index on ties; `None` when no point has a kernel.
    pub fn most_telling(&self) -> Option<usize> {
        let gap = |r: &PointComparison| {
            let l = r.kernel.as_ref()?.distance?;
            Some(l - r.straight?.distance)
        };
        self.points
            .iter()
            .filter_map(|r| gap(r).map(|g| (r.index, g)))
            .fold(None, |b: Option<(usize, f64)>, x| match b {
                Some(b) if b.1 >= x.1 => Some(b),
                _ => Some(x),
            })
            .map(|b| b.0)
            .or_else(|| self.kernels.iter().position(Option::is_some))
    }

    /// The L* and straight-line loci of every escape point with a kernel, for rod angle
    /// `phi` (radians), over `directions` approach headings.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a non-finite angle or no directions; errors of
    /// [`escape_locus`].
    pub fn loci(
        &self,
        env: &Environment,
        kin: &Kinematics,
        phi: f64,
        directions: usize,
    ) -> Result<Vec<LocusPair>> {
        crate::error::require_finite(Parameter::PhiDeg, phi)?;
        if directions == 0 {
            return Err(Error::invalid(
                Parameter::LocusDirections,
                "must be at least 1",
                0,
            ));
        }
        let settings = ConditionSettings {
            bracket: false,
            locus_directions: directions,
            ..ConditionSettings::default()
        };
        let headings: Vec<f64> = (0..directions)
            .map(|i| TAU * i as f64 / directions as f64)
            .collect();
        let mut out = Vec::new();
        for (i, kern) in self.kernels.iter().enumerate() {
            let Some(kern) = kern else { continue };
            let q = self.escape[i].position;
            let half = kern.resolution().window.half_width;
            let exact = escape_locus(kin, &self.escape, i, phi, &settings)?.exact;
            let starts: Vec<Option<Vec2>> =
                (0..directions).map(|k| exact.get(k).copied()).collect();
            let max = half * std::f64::consts::SQRT_2;
            let step = 0.25 * kern.resolution().cell;
            // Along each heading, from the straight-line start outwards while it is free.
            let kernel = headings
                .iter()
                .zip(&starts)
                .map(|(&h, s)| {
                    let dir = unit(h);
                    let from = (s.as_ref()? - q).norm();
                    let ray = free_ray(env, q, dir, phi, from, max, step)?;
                    kern.escape_distance_within(dir, phi, ray)
                        .map(|l| q - dir * l)
                })
                .collect();
            // A straight-line start from which the straight run to the point is blocked is
            // no start at all: the straight locus is drawn where the run is possible.
            let straight = starts
                .iter()
                .map(|s| s.filter(|&p| env.segment_is_free(p, q)))
                .collect();
            out.push(LocusPair {
                point: i,
                headings: headings.clone(),
                kernel,
                straight,
            });
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::PointLocation;

    fn quick() -> CompareSettings {
        CompareSettings {
            kernel: KernelSettings {
                nodes: 41,
                angles: 64,
                headings: 32,
                hold: true,
                ..KernelSettings::default()
            },
            approach_samples: 24,
            antagonistic: WallSettings {
                search: crate::game::AntagonisticSettings {
                    rounds: 2,
                    bisection: 12,
                    ..Default::default()
                },
                ..WallSettings::default()
            },
            ..CompareSettings::default()
        }
    }

    /// The worst approach is the same in every unit. At the pillar room's obstacle corners
    /// symmetric approaches have the same straight-line distance to the last bits, and
    /// rounding chose among them differently in metres and millimetres (corners 1 and 3
    /// took other headings, so `vigil game FILE --compare` differed); a tie within
    /// [`TIE`] keeps the first in sampling order.
    #[test]
    fn worst_approaches_do_not_depend_on_the_units() {
        let mm = crate::problem::Problem::from_toml(
            "name = \"pillar\"\nvt = 1000.0\nvo = 2000.0\nlss = 1000.0\n[boundary]\n\
             vertices = [[0.0, 0.0], [8000.0, 0.0], [8000.0, 6000.0], [0.0, 6000.0]]\n\
             [[obstacles]]\n\
             vertices = [[3000.0, 2000.0], [5000.0, 2000.0], [5000.0, 4000.0], [3000.0, 4000.0]]\n",
            "pillar-mm",
        )
        .unwrap();
        let m = crate::problem::fixture("pillar");
        let s = CompareSettings::default();
        // The escape points as `vigil game FILE` finds them (the obstacle's corners first).
        let corners = |p: &crate::problem::Problem| {
            let env = &p.environment;
            let d = crate::decomposition::decompose(env).unwrap();
            crate::decomposition::escape_points(env, &d, &p.escape_points)
        };
        let worst = |p: &crate::problem::Problem, e: &EscapePoint| {
            let (env, kin) = (&p.environment, &p.kinematics);
            worst_approach(
                env,
                kin,
                e,
                s.approach_samples,
                s.approach_margin * kin.lss(),
            )
            .unwrap()
            .expect("an approach")
        };
        let (pm, pmm) = (corners(&m), corners(&mm));
        assert_eq!(pm.len(), pmm.len());
        for (a, b) in pm.iter().zip(&pmm).take(4) {
            let ((h, phi, l), (h2, phi2, l2)) = (worst(&m, a), worst(&mm, b));
            assert_eq!((h, phi), (h2, phi2), "corner {:?}", a.position);
            assert!((l2 - 1e3 * l).abs() <= 1e-9 * l2, "{l} {l2}");
        }
    }

    /// At the convex corners of a square obstacle: every row has the straight-line numbers,
    /// the kernel's L* is at least the straight-line distance (obstacles only take options
    /// from the observer when the target runs straight), the flags say what the numbers
    /// say, and the worst approach starts free.
    #[test]
    fn convex_corner_rows_are_ordered_and_flagged_consistently() {
        let problem = crate::problem::fixture("convex-corner");
        let (env, kin) = (&problem.environment, &problem.kinematics);
        let c = compare(
            env,
            kin,
            &problem.escape_points,
            Approach::Worst,
            &quick(),
            None,
        )
        .unwrap();
        assert_eq!(c.points.len(), 4);
        for row in &c.points {
            let s = row.straight.unwrap().distance;
            let k = row.kernel.as_ref().unwrap();
            let l = k.distance.unwrap();
            let cell = k.resolution.as_ref().unwrap().cell;
            assert!(l >= s - cell, "{row:?}");
            assert_eq!(row.straight_below_kernel, s < l - cell);
            let a = row.approach.unwrap();
            let start = Vec2::new(a.start[0], a.start[1]);
            assert!(env.is_free(start, a.rod_angle));
            assert!((a.distance - s).abs() < 1e-9);
            let fs = row.fixed_sense.unwrap();
            assert!(fs <= row.guaranteed.unwrap() * (1.0 + 1e-9));
            // Among walls: never below the straight run's obstacle lower end, and a lower
            // bound on the kernel's L* (which has the walls) to a cell.
            let anta = row.antagonistic.as_ref().unwrap().lower;
            let obstacle = row.obstacle.unwrap().lower.unwrap();
            assert!(anta >= obstacle, "{anta} < {obstacle}");
            assert!(anta <= l + cell, "{anta} > L* {l} + {cell}");
        }
        // The square is symmetric: the four corners give the same numbers.
        let ls: Vec<f64> = c
            .points
            .iter()
            .map(|r| r.kernel.as_ref().unwrap().distance.unwrap())
            .collect();
        for l in &ls {
            assert!(
                (l - ls[0]).abs()
                    < 2.0
                        * c.points[0]
                            .kernel
                            .as_ref()
                            .unwrap()
                            .resolution
                            .as_ref()
                            .unwrap()
                            .cell,
                "{ls:?}"
            );
        }
        // The straight-line loci keep only starts whose straight run to the corner misses the
        // square (checked by sampling the run), and the square hides some of them (a point
        // whose safe arc holds φ has L = 0: its locus is the point itself, all kept).
        let loci = c.loci(env, kin, 0.3, 72).unwrap();
        assert_eq!(loci.len(), 4);
        let hidden: usize = loci
            .iter()
            .map(|l| l.straight.iter().filter(|p| p.is_none()).count())
            .sum();
        assert!(hidden > 0);
        for locus in &loci {
            let q = c.points[locus.point].position;
            let q = Vec2::new(q[0], q[1]);
            assert!(
                locus.straight.iter().flatten().count() > 0,
                "point {}",
                locus.point
            );
            for p in locus.straight.iter().flatten() {
                for i in 0..=200 {
                    let x = *p + (q - *p) * (i as f64 / 200.0);
                    assert_ne!(env.locate(x), PointLocation::Forbidden, "{p:?} → {q:?}");
                }
            }
        }
    }

    /// In the concave room the worst approaches start near walls, where the value along the
    /// ray flattens: L* is still never below the straight-line number (the target may run
    /// straight, and the walls only take options from the observer), within a cell. Every
    /// corner has a kernel value, and the straight-line number is flagged below it at all
    /// four, as the README says (L* about 0.81 against 0.69 straight).
    #[test]
    fn concave_corners_keep_straight_below_l_star() {
        let problem = crate::problem::fixture("nonconvex-corner");
        let (env, kin) = (&problem.environment, &problem.kinematics);
        let c = compare(
            env,
            kin,
            &problem.escape_points,
            Approach::Worst,
            &quick(),
            None,
        )
        .unwrap();
        assert_eq!(c.points.len(), 4);
        for row in &c.points {
            let s = row.straight.unwrap().distance;
            let k = row.kernel.as_ref().unwrap();
            let cell = k.resolution.as_ref().unwrap().cell;
            let l = k
                .distance
                .unwrap_or_else(|| panic!("no kernel value at corner {}: {row:?}", row.index));
            assert!(l >= s - cell, "{row:?}");
            let a = row.approach.unwrap();
            assert!(a.ray >= a.distance, "{a:?}");
            // Flagged, and by the numbers: the straight line is more than a cell below L*.
            assert!(row.straight_below_kernel, "corner {}: {row:?}", row.index);
            assert!(s < l - cell, "corner {}: straight {s}, L* {l}", row.index);
            let anta = row.antagonistic.as_ref().unwrap().lower;
            let obstacle = row.obstacle.unwrap().lower.unwrap();
            assert!(
                anta >= obstacle && anta <= l + cell,
                "{anta}: {obstacle}, L* {l}"
            );
            eprintln!("corner {}: straight {s}, L* {l}, cell {cell}", row.index);
        }
    }
}
