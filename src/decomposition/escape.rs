//! Escape points (Definition 2) with their safe arcs, and the second and third necessary
//! conditions: the escape distance L to each escape point for a rod configuration, its locus
//! (the seed's second set of critical curves), and "no determinable motion"
//! (Proposition 3).
//!
//! # Escape points
//!
//! * **Reflex vertices** of the free space (convex obstacle corners, reflex boundary
//!   corners). The safe arcs are the rod angles free at every target position near the
//!   vertex: the corner's wedge reflected through the vertex, cut by what else is in reach
//!   ([`Environment::vertex_safe_arcs`]).
//! * **Escapable-cell boundaries**: a boundary stretch through which an eliminated cell
//!   escapes (it has no surviving continuation there; a stretch into a region with no free
//!   arc is the seed's "critical curve bounding an obstacle region"). The point is the
//!   stretch's representative point, its extent every located point of the stretch; the
//!   safe arcs are the rod angles free on both sides there in surviving cells that continue
//!   each other.
//! * **Declared** by the caller ([`DeclaredEscape`], from a problem file's
//!   `[[escape_points]]`), with the safe arc given there or, if none, the intersection of
//!   the free arcs at the point and at 32 points around it at 10⁻⁶·Lss.
//!
//! # The second condition
//!
//! A target at distance d from escape point q running straight at it (heading h, towards
//! q) with the rod at φ has relative angle θ₀ = φ + π/2 − h; the observer must turn the rod
//! into a safe arc before the target arrives. The escape distance L is Vt times the
//! minimum time of that rotation ([`Kinematics::exact`] over the safe arcs, bracketed by
//! the SOCPs of [`crate::socp`]); the target is *within* it when d ≤ L. For a fixed rod angle
//! L depends only on the approach direction, so the locus of target positions at distance L
//! is the closed curve q − L(h)·u(h), h ∈ [0, 2π) ([`escape_locus`]).
//!
//! # The third condition
//!
//! When two or more escape points are within their escape distances, the observer must
//! serve them with one rotation: a single sense and a single goal in the intersection of
//! their safe arcs that, for each point (the target heading at it), takes no longer than
//! that point allows — the target's time to reach it, or the fastest rotation the point
//! alone needs if the observer is already late. If the safe arcs do not intersect, or no
//! such rotation exists, there is *no determinable motion* (Proposition 3).

use std::f64::consts::{FRAC_PI_2, TAU};

use rayon::prelude::*;
use serde::Serialize;

use super::Decomposition;
use crate::bounds::{Goal, Kinematics, Rotation};
use crate::error::{Parameter, Result};
use crate::geometry::{intersect_arcs, Contact, Environment, FreeArc, PointLocation, RodConfig};
use crate::plane::{unit, Vec2};
use crate::plane::{SafeArc, Sense};
use crate::socp::{SenseChoice, SocpSettings};
use crate::table::{free_space_bracket, FreeSpaceBracket};

/// What makes a point an escape point.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum EscapeKind {
    /// A vertex where the free space's interior angle exceeds π.
    ReflexVertex {
        /// The vertex.
        vertex: Contact,
    },
    /// A boundary stretch through which eliminated cells escape.
    EscapableCells {
        /// Index into [`Decomposition::boundaries`].
        boundary: usize,
        /// The eliminated cells that escape through it.
        cells: Vec<usize>,
    },
    /// Declared by the caller (a problem file's `[[escape_points]]`).
    Declared {
        /// Its name there.
        name: String,
    },
}

impl EscapeKind {
    /// `reflex-vertex`, `escapable-cells` or `declared`.
    pub fn name(&self) -> &'static str {
        match self {
            EscapeKind::ReflexVertex { .. } => "reflex-vertex",
            EscapeKind::EscapableCells { .. } => "escapable-cells",
            EscapeKind::Declared { .. } => "declared",
        }
    }
}

/// An escape point with the rod angles that survive an escape attempt there.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EscapePoint {
    /// What it is.
    pub kind: EscapeKind,
    /// Its position.
    pub position: Vec2,
    /// Every located point of a boundary stretch (just the position otherwise); distances
    /// are measured to the nearest.
    pub extent: Vec<Vec2>,
    /// Absolute rod angles that survive (possibly none: the escape cannot be prevented).
    pub safe_arcs: Vec<FreeArc>,
}

/// An escape point given in addition to those the decomposition finds (a problem file's
/// `[[escape_points]]`): a named position in the free space, with the rod angles that
/// survive an escape attempt there if they are known.
#[derive(Debug, Clone, PartialEq)]
pub struct DeclaredEscape {
    /// Its name.
    pub name: String,
    /// Position.
    pub at: Vec2,
    /// Rod angles that survive an escape attempt there, if known; otherwise
    /// [`escape_points`] takes the rod angles free all around the point.
    pub safe_arc: Option<SafeArc>,
}

/// All escape points of a decomposed environment, in order: reflex vertices (polygon
/// order), escapable-cell boundaries (boundary order), `declared` points (in their order).
pub fn escape_points(
    env: &Environment,
    d: &Decomposition,
    declared: &[DeclaredEscape],
) -> Vec<EscapePoint> {
    let mut out = Vec::new();
    for v in env.reflex_vertices() {
        out.push(EscapePoint {
            kind: EscapeKind::ReflexVertex { vertex: v.contact },
            position: v.position,
            extent: vec![v.position],
            safe_arcs: env.vertex_safe_arcs(&v),
        });
    }
    for (bi, cells) in escaping_cells(d).into_iter().enumerate() {
        if cells.is_empty() {
            continue;
        }
        out.push(boundary_escape(env, d, bi, cells));
    }
    for e in declared {
        let safe_arcs = match e.safe_arc {
            Some(a) => {
                let start = crate::plane::wrap_2pi(a.start());
                vec![arc(start, start + a.len())]
            }
            None => neighbourhood_arcs(env, e.at),
        };
        out.push(EscapePoint {
            kind: EscapeKind::Declared {
                name: e.name.clone(),
            },
            position: e.at,
            extent: vec![e.at],
            safe_arcs,
        });
    }
    out
}

/// Per boundary stretch, the eliminated cells that escape across it.
fn escaping_cells(d: &Decomposition) -> Vec<Vec<usize>> {
    let mut escaping: Vec<Vec<usize>> = vec![Vec::new(); d.boundaries.len()];
    for c in d.cells.iter().filter(|c| !c.alive) {
        for b in d.escape_routes(c.id) {
            escaping[b].push(c.id);
        }
    }
    escaping
}

/// The escape point of boundary stretch `bi` across which `cells` escape: its safe arcs are
/// where the surviving cells on its two sides continue each other.
fn boundary_escape(
    env: &Environment,
    d: &Decomposition,
    bi: usize,
    cells: Vec<usize>,
) -> EscapePoint {
    let b = &d.boundaries[bi];
    let side0 = cell_arcs(env, d, b.sides.0, b.regions.0);
    let side1 = cell_arcs(env, d, b.sides.1, b.regions.1);
    let mut safe = Vec::new();
    for &(x, y) in &b.continuation {
        if !(d.cells[x].alive && d.cells[y].alive) {
            continue;
        }
        let ax = side0.iter().find(|(k, _)| *k == x);
        let ay = side1.iter().find(|(k, _)| *k == y);
        if let (Some((_, ax)), Some((_, ay))) = (ax, ay) {
            intersect_arcs(ax, ay.start(), ay.len(), &mut safe);
        }
    }
    EscapePoint {
        kind: EscapeKind::EscapableCells {
            boundary: bi,
            cells,
        },
        position: b.representative,
        extent: b.points.clone(),
        safe_arcs: normalise(safe),
    }
}

/// The free arcs at `p` with the cells of `region` they belong to (none when the arc count
/// differs from the region's cell count).
fn cell_arcs(
    env: &Environment,
    d: &Decomposition,
    p: Vec2,
    region: usize,
) -> Vec<(usize, FreeArc)> {
    let cell_ids = &d.regions[region].cells;
    let a = env.free_arcs(p);
    let (_, offset) = super::sample::label_of(a.arcs());
    let n = a.arcs().len();
    if n != cell_ids.len() {
        return Vec::new();
    }
    a.arcs()
        .iter()
        .enumerate()
        .map(|(i, arc)| (cell_ids[(i + n - offset) % n], *arc))
        .collect()
}

fn arc(start: f64, end: f64) -> FreeArc {
    let mut v = Vec::new();
    intersect_arcs(&FreeArc::FULL, start, end - start, &mut v);
    v.pop().unwrap_or(FreeArc::FULL)
}

/// Sorts arcs by start and drops exact duplicates.
fn normalise(mut arcs: Vec<FreeArc>) -> Vec<FreeArc> {
    arcs.sort_by(|a, b| {
        a.start()
            .total_cmp(&b.start())
            .then(a.end().total_cmp(&b.end()))
    });
    arcs.dedup_by(|a, b| a.start() == b.start() && a.end() == b.end());
    arcs
}

/// The intersection of two sets of arcs.
fn intersect_sets(a: &[FreeArc], b: &[FreeArc]) -> Vec<FreeArc> {
    let mut out = Vec::new();
    for x in a {
        for y in b {
            intersect_arcs(x, y.start(), y.len(), &mut out);
        }
    }
    normalise(out)
}

/// Rod angles free at `p` and at 32 points around it at 10⁻⁶·Lss (those in free space).
fn neighbourhood_arcs(env: &Environment, p: Vec2) -> Vec<FreeArc> {
    let r = 1e-6 * env.lss();
    let mut safe = env.free_arcs(p).arcs().to_vec();
    for k in 0..32 {
        let q = p + unit(TAU * k as f64 / 32.0) * r;
        let a = env.free_arcs(q);
        if a.location() != PointLocation::Forbidden {
            safe = intersect_sets(&safe, a.arcs());
        }
    }
    safe
}

/// Settings of the second and third conditions, with documented defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct ConditionSettings {
    /// SOCP settings for the bracket (default: 64 headings, else the engine's defaults).
    pub socp: SocpSettings,
    /// Also compute the SOCP bracket (default true); the exact straight-line value is
    /// always computed.
    pub bracket: bool,
    /// Approach directions of an escape-distance locus (default 72, every 5°).
    pub locus_directions: usize,
}

impl Default for ConditionSettings {
    fn default() -> Self {
        ConditionSettings {
            socp: SocpSettings {
                headings: 64,
                ..SocpSettings::default()
            },
            bracket: true,
            locus_directions: 72,
        }
    }
}

/// The escape distance for one approach.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EscapeDistance {
    /// The safe arc (absolute rod angles) reached fastest.
    pub goal: FreeArc,
    /// The exact straight-line rotation (sense, Δ, time, distance L).
    pub exact: Rotation,
    /// SOCP certified lower bound on L (when computed).
    pub socp_lower: Option<f64>,
    /// SOCP verified upper bound on L (when computed).
    pub socp_upper: Option<f64>,
    /// Why the SOCP's lower end is `None` although the bracket was computed (the solver
    /// gave no usable answer next to Vt/Vo = 1, [`crate::table::SOLVER_FAILED`]).
    pub socp_lower_reason: Option<&'static str>,
    /// Why the SOCP's upper end is `None` although the bracket was computed
    /// ([`crate::table::UPPER_UNDETERMINED`] or [`crate::table::SOLVER_FAILED`]).
    pub socp_upper_reason: Option<&'static str>,
    /// The bracket among the obstacles (when computed: [`crate::obstacle::assess`]).
    pub obstacle: Option<ObstacleSummary>,
}

/// The escape distance among the obstacles, free all the way ([`crate::obstacle`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ObstacleSummary {
    /// `bracket`, `undetermined`, `escapes` or `blocked`.
    pub outcome: &'static str,
    /// Certified lower bound on L_obs.
    pub lower: Option<f64>,
    /// Verified upper bound on L_obs.
    pub upper: Option<f64>,
}

/// The second condition for one escape point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EscapeStatus {
    /// Index into the escape-point list.
    pub point: usize,
    /// The nearest point of its extent.
    pub nearest: Vec2,
    /// Distance from the target to it.
    pub distance: f64,
    /// Heading of a target running straight at it (radians).
    pub heading: f64,
    /// The escape distance (`None` when it has no safe arc: reaching it cannot be survived).
    pub escape: Option<EscapeDistance>,
    /// The target is within the escape distance (d ≤ L): the observer must rotate now.
    pub within: bool,
}

/// Why no single motion serves the threatened escape points.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Incompatibility {
    /// No rod angle is safe for all of them.
    DisjointSafeArcs,
    /// Some angles are safe for all, but reaching them in one rotation takes, for at least
    /// one point, longer than its budget (the target's time to it, or the fastest rotation
    /// it alone needs when the observer is already late).
    NoCommonRotation,
}

/// What the observer must do now (seed §V, Proposition 3).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "motion", rename_all = "kebab-case")]
pub enum Motion {
    /// No escape point is within its escape distance: copy the target's velocity.
    Reactive,
    /// Turn the rod in `sense` to `goal` now (serving `escape_points`).
    Rotate {
        /// The escape points this rotation serves.
        escape_points: Vec<usize>,
        /// Sense of rotation.
        sense: Sense,
        /// Target arc of absolute rod angles.
        goal: FreeArc,
        /// The target is already closer than the rotation's escape distance for one of the
        /// points (d < L): a target running straight at it wins.
        late: bool,
    },
    /// Two or more escape points are within their escape distances and need incompatible
    /// rotations (Proposition 3).
    NoDeterminableMotion {
        /// The threatened escape points.
        escape_points: Vec<usize>,
        /// Why they are incompatible.
        reason: Incompatibility,
    },
}

/// The second and third conditions at one rod configuration.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StateAssessment {
    /// The configuration.
    pub state: RodConfig,
    /// One status per escape point, in order.
    pub statuses: Vec<EscapeStatus>,
    /// What the observer must do.
    pub motion: Motion,
}

/// Relative angle θ = φ + π/2 − h and a safe arc moved to relative angles.
fn relative(phi: f64, heading: f64, goal: &FreeArc) -> (f64, SafeArc) {
    let shift = FRAC_PI_2 - heading;
    let g = SafeArc::new(goal.start() + shift, goal.end() + shift)
        .unwrap_or_else(|_| unreachable!("free arcs are valid safe arcs"));
    (phi + shift, g)
}

/// The exact straight-line escape distance for a target approaching at `heading` with the
/// rod at absolute angle `phi`: the fastest rotation (either sense) onto any of the absolute
/// `safe` arcs, with the arc it reaches; `None` without safe arcs.
pub fn fastest_rotation(
    kin: &Kinematics,
    phi: f64,
    heading: f64,
    safe: &[FreeArc],
) -> Option<(FreeArc, Rotation)> {
    safe.iter()
        .map(|a| {
            let (theta0, g) = relative(phi, heading, a);
            (*a, kin.exact(theta0, Goal::Arc(g)))
        })
        .min_by(|x, y| x.1.time.total_cmp(&y.1.time))
}

/// The free-space SOCP bracket onto `goal` ([`crate::table::free_space_bracket`], the
/// outcome `vigil table` uses: next to Vt/Vo = 1 a solver failure is "none" with its
/// reason); `None` when the settings ask for no bracket.
///
/// # Errors
/// As [`crate::table::free_space_bracket`].
fn bracket(
    kin: &Kinematics,
    phi: f64,
    heading: f64,
    (goal, exact): (&FreeArc, &Rotation),
    settings: &ConditionSettings,
) -> Result<Option<FreeSpaceBracket>> {
    if !settings.bracket {
        return Ok(None);
    }
    let (theta0, g) = relative(phi, heading, goal);
    let choice = (SenseChoice::Fastest, exact.sense);
    free_space_bracket(kin, theta0, Goal::Arc(g), choice, &settings.socp).map(Some)
}

fn escape_distance(
    kin: &Kinematics,
    phi: f64,
    heading: f64,
    safe: &[FreeArc],
    settings: &ConditionSettings,
) -> Result<Option<EscapeDistance>> {
    let Some((goal, exact)) = fastest_rotation(kin, phi, heading, safe) else {
        return Ok(None);
    };
    let socp = bracket(kin, phi, heading, (&goal, &exact), settings)?;
    let socp = socp.as_ref();
    Ok(Some(EscapeDistance {
        goal,
        exact,
        socp_lower: socp.and_then(|b| b.lower.as_ref()).map(|l| l.distance),
        socp_upper: socp.and_then(|b| b.upper.as_ref()).map(|u| u.distance),
        socp_lower_reason: socp.and_then(FreeSpaceBracket::lower_reason),
        socp_upper_reason: socp.and_then(FreeSpaceBracket::upper_reason),
        obstacle: None,
    }))
}

/// The second and third conditions at `state` with default settings. See [`assess_with`].
///
/// # Errors
/// As [`assess_with`].
pub fn assess(
    kin: &Kinematics,
    points: &[EscapePoint],
    state: RodConfig,
) -> Result<StateAssessment> {
    assess_with(kin, points, state, &ConditionSettings::default())
}

/// For each escape point, the distance from the target, the escape distance of a target
/// running straight at it, and whether the target is within it; then the motion the
/// observer must make (reactive, one rotation, or none determinable — Proposition 3).
///
/// # Errors
/// [`crate::Error::InvalidParameter`] for a non-finite state or bad SOCP settings;
/// [`crate::Error::Solver`] if Clarabel fails.
pub fn assess_with(
    kin: &Kinematics,
    points: &[EscapePoint],
    state: RodConfig,
    settings: &ConditionSettings,
) -> Result<StateAssessment> {
    assess_triggered(kin, points, state, settings, &|_, _, x| x.exact.distance)
}

/// The distance at which an escape point triggers the rotation: from the point's index, the
/// target's heading at it and its escape distance ([`assess_triggered`]).
pub type TriggerFn<'a> = &'a dyn Fn(usize, f64, &EscapeDistance) -> f64;

/// [`assess_with`] with the target *within* a point when its distance is at most
/// `trigger(point, heading, escape distance)` instead of the exact straight-line distance
/// (the seed policy's obstacle trigger, [`crate::strategy::Policy::with_obstacle_trigger`]).
///
/// # Errors
/// As [`assess_with`].
pub fn assess_triggered(
    kin: &Kinematics,
    points: &[EscapePoint],
    state: RodConfig,
    settings: &ConditionSettings,
    trigger: TriggerFn,
) -> Result<StateAssessment> {
    crate::error::require_finite(Parameter::TargetX, state.target.x)?;
    crate::error::require_finite(Parameter::TargetY, state.target.y)?;
    crate::error::require_finite(Parameter::RodAngle, state.phi)?;
    let p = state.target;
    let mut statuses = Vec::with_capacity(points.len());
    for (i, e) in points.iter().enumerate() {
        let nearest = e
            .extent
            .iter()
            .copied()
            .min_by(|a, b| (a - p).norm().total_cmp(&(b - p).norm()))
            .unwrap_or(e.position);
        let to = nearest - p;
        let distance = to.norm();
        // At the point itself any heading will do; take the one along the rod's tangent.
        let heading = if distance > 0.0 {
            to.y.atan2(to.x)
        } else {
            state.phi + FRAC_PI_2
        };
        let escape = escape_distance(kin, state.phi, heading, &e.safe_arcs, settings)?;
        let within = escape
            .as_ref()
            .is_some_and(|x| distance <= x.exact.distance || distance <= trigger(i, heading, x));
        statuses.push(EscapeStatus {
            point: i,
            nearest,
            distance,
            heading,
            escape,
            within,
        });
    }
    let threatened: Vec<&EscapeStatus> = statuses.iter().filter(|s| s.within).collect();
    let motion = match threatened.as_slice() {
        [] => Motion::Reactive,
        [one] => {
            let Some(x) = &one.escape else {
                unreachable!("a threatening point has an escape distance")
            };
            Motion::Rotate {
                escape_points: vec![one.point],
                sense: x.exact.sense,
                goal: x.goal,
                late: one.distance < x.exact.distance,
            }
        }
        many => common_rotation(kin, points, state.phi, many),
    };
    Ok(StateAssessment {
        state,
        statuses,
        motion,
    })
}

/// One rotation (a sense and a goal in the intersection of the safe arcs) that serves every
/// threatened point: for each, reaching the goal takes no longer than its budget — the
/// time the target needs to reach it, or, if the observer is already late for it, the
/// fastest rotation it alone would need. Among such rotations the one finishing first.
fn common_rotation(
    kin: &Kinematics,
    points: &[EscapePoint],
    phi: f64,
    threatened: &[&EscapeStatus],
) -> Motion {
    let ids: Vec<usize> = threatened.iter().map(|s| s.point).collect();
    let mut common = points[ids[0]].safe_arcs.clone();
    for &i in &ids[1..] {
        common = intersect_sets(&common, &points[i].safe_arcs);
    }
    if common.is_empty() {
        return Motion::NoDeterminableMotion {
            escape_points: ids,
            reason: Incompatibility::DisjointSafeArcs,
        };
    }
    let mut best: Option<(f64, Sense, FreeArc, bool)> = None;
    for goal in &common {
        for sense in [Sense::Positive, Sense::Negative] {
            let (mut worst, mut ok, mut late) = (0.0f64, true, false);
            for s in threatened {
                let own = s.escape.as_ref().map_or(0.0, |x| x.exact.distance);
                let budget = s.distance.max(own) * (1.0 + 1e-12);
                let (theta0, g) = relative(phi, s.heading, goal);
                let r = kin.in_sense(theta0, Goal::Arc(g), sense);
                ok &= r.distance <= budget;
                late |= r.distance > s.distance;
                worst = worst.max(r.distance);
            }
            if ok && best.is_none_or(|b| worst < b.0) {
                best = Some((worst, sense, *goal, late));
            }
        }
    }
    match best {
        Some((_, sense, goal, late)) => Motion::Rotate {
            escape_points: ids,
            sense,
            goal,
            late,
        },
        None => Motion::NoDeterminableMotion {
            escape_points: ids,
            reason: Incompatibility::NoCommonRotation,
        },
    }
}

/// The locus of target positions at the escape distance from one escape point, for rod
/// angle φ: q − L(h)·u(h) over approach headings h = 2πk/K.
///
/// Its output form is `escape_point`, `headings_deg` and the three polylines; φ is left
/// out, as the document that carries loci states the rod configuration they are for.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Locus {
    /// Index of the escape point.
    #[serde(rename = "escape_point")]
    pub point: usize,
    /// Rod angle φ (radians).
    #[serde(skip)]
    pub phi: f64,
    /// Approach headings (radians).
    #[serde(
        rename = "headings_deg",
        serialize_with = "crate::plane::degrees::serialize_seq"
    )]
    pub headings: Vec<f64>,
    /// From the exact straight-line distance.
    pub exact: Vec<Vec2>,
    /// From the SOCP certified lower bound (inside the exact locus), when computed.
    pub socp_lower: Vec<Vec2>,
    /// From the SOCP verified upper bound (outside it), when computed.
    pub socp_upper: Vec<Vec2>,
}

/// The escape-distance loci of every escape point in `points` for rod angle `phi`
/// ([`escape_locus`] of each), computed in parallel (rayon), in the order of `points`.
///
/// # Errors
/// As [`escape_locus`].
pub fn escape_loci(
    kin: &Kinematics,
    points: &[EscapePoint],
    phi: f64,
    settings: &ConditionSettings,
) -> Result<Vec<Locus>> {
    (0..points.len())
        .into_par_iter()
        .map(|i| escape_locus(kin, points, i, phi, settings))
        .collect()
}

/// The escape-distance locus of escape point `points[index]` for rod angle `phi`; empty
/// curves when it has no safe arc.
///
/// # Errors
/// [`crate::Error::InvalidParameter`] for a non-finite φ, bad settings or no directions;
/// [`crate::Error::Solver`] if Clarabel fails.
pub fn escape_locus(
    kin: &Kinematics,
    points: &[EscapePoint],
    index: usize,
    phi: f64,
    settings: &ConditionSettings,
) -> Result<Locus> {
    crate::error::require_finite(Parameter::RodAngle, phi)?;
    if settings.locus_directions == 0 {
        return Err(crate::Error::invalid(
            Parameter::LocusDirections,
            "must be at least 1",
            0,
        ));
    }
    let e = points
        .get(index)
        .ok_or_else(|| crate::Error::invalid(Parameter::EscapePoint, "does not exist", index))?;
    let k = settings.locus_directions;
    let headings: Vec<f64> = (0..k).map(|i| TAU * i as f64 / k as f64).collect();
    let (mut exact, mut lower, mut upper) = (Vec::new(), Vec::new(), Vec::new());
    for &h in &headings {
        let Some(x) = escape_distance(kin, phi, h, &e.safe_arcs, settings)? else {
            break;
        };
        let back = -unit(h);
        exact.push(e.position + back * x.exact.distance);
        if let Some(l) = x.socp_lower {
            lower.push(e.position + back * l);
        }
        if let Some(u) = x.socp_upper {
            upper.push(e.position + back * u);
        }
    }
    Ok(Locus {
        point: index,
        phi,
        headings,
        exact,
        socp_lower: lower,
        socp_upper: upper,
    })
}
