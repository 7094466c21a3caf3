//! Escape distances among obstacles: the SOCP's time windows built from the rod's free sets
//! along a straight run, and the bracket L_obs(E, h, φ) on the smallest start distance from
//! which the rod reaches a safe arc of E, free all the way, before the target arrives.
//!
//! # The problem (docs/obstacles.md)
//!
//! A target runs straight at the escape point E with heading h at full speed Vt; written as
//! a function of the time left σ, its position is T(σ) = E − Vt·σ·u(h), so whether the rod at
//! a heading is free is a set of σ that does not depend on the start distance (the design
//! notes' §8 device). The rod starts at φ and must reach a safe arc of E (either sense, at the
//! arc's near end) at some σ ≥ 0, free at every moment; the observer may dwell (wait at a
//! heading for an obstacle to pass). L_obs is Vt times the smallest start σ₀ from which that
//! is possible. Walls only remove options, so L_obs ≥ the free-space exact distance, which is
//! therefore also a lower bound; the reported lower bound is the larger of the two.
//!
//! # Windows and programmes
//!
//! The rotation is discretised as in [`crate::socp`] (N steps to the goal's near end, per
//! sense and safe arc). *Necessary* windows: the exact free set of the rod at each node
//! heading ([`Environment::rod_free_along_run`]). *Sufficient* windows: per step, the set where
//! every heading of the step is free ([`Environment::fan_free_along_run`], conservative), so
//! that a step that starts and ends inside one interval of its step's set is free throughout
//! — this is the "conservative over the neighbouring half-steps" the SOCP's docs ask for,
//! taken over whole steps. On a straight run both programmes are chains in one variable per
//! step, and the chain solver (`obstacle::chain`, docs/obstacles.md) solves them exactly, over every choice of intervals (a heading free in
//! several disjoint intervals loses nothing). The upper schedule is then re-checked densely
//! ([`Environment::sweep`] between samples, speed ≤ Vo at every sample).
//!
//! Everything is computed in unit scale (lengths / Lss, times / (Lss/Vo)) and scaled back,
//! so the units of the input do not matter.

mod chain;
mod check;
mod line;
pub mod table;
#[cfg(test)]
mod tests;
mod trigger;

use std::f64::consts::FRAC_PI_2;

use serde::Serialize;

use crate::bounds::Kinematics;
use crate::decomposition::fastest_rotation;
use crate::error::{require_finite, Error, Parameter, Result};
use crate::geometry::{Environment, FreeArc, RunInterval};
use crate::plane::{unit, unit_perp, Sense, Vec2};
#[cfg(doc)]
use crate::socp::MAX_HEADINGS;
use crate::socp::{check_headings, Schedule};
use chain::Set;
pub use trigger::{Trigger, TriggerSettings, TriggerWork};

/// Settings of the obstacle bracket, with documented defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObstacleSettings {
    /// Number of heading steps N of each rotation (default 256, as the SOCPs').
    pub headings: usize,
    /// Samples per step of the dense re-check of the upper schedule (default 4).
    pub check_samples: usize,
    /// A bracket whose relative gap (upper − lower)/upper exceeds this is recomputed at
    /// 4N, up to [`ObstacleSettings::refine_to`] (default 1e-2; `f64::INFINITY`: never).
    pub refine_gap: f64,
    /// The largest N of that refinement (default 1024).
    pub refine_to: usize,
}

impl Default for ObstacleSettings {
    fn default() -> Self {
        ObstacleSettings {
            headings: 256,
            check_samples: 4,
            refine_gap: 1e-2,
            refine_to: 1024,
        }
    }
}

impl ObstacleSettings {
    /// Checks the settings.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `headings` when N or the refinement's largest N is
    /// 0 or above [`MAX_HEADINGS`], or the refinement's gap is not positive.
    pub fn validate(&self) -> Result<()> {
        check_headings(self.headings)?;
        check_headings(self.refine_to)?;
        if self.refine_gap.is_nan() || self.refine_gap <= 0.0 {
            return Err(Error::invalid(
                Parameter::Headings,
                "refinement gap must be positive",
                self.refine_gap,
            ));
        }
        Ok(())
    }
}

/// The bracket on L_obs, with the verified upper schedule.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ObstacleBracket {
    /// Certified lower bound on L_obs: max(windows lower bound, free-space exact distance).
    pub lower: f64,
    /// The windows' own bound: the larger of the node chain's and the line's (necessary
    /// windows alone, without the free-space distance).
    pub windows_lower: f64,
    /// Verified upper bound on L_obs: the start distance of `schedule`.
    pub upper: f64,
    /// The sense of the upper schedule.
    pub sense: Sense,
    /// The safe arc the upper schedule reaches.
    pub goal: FreeArc,
    /// The upper schedule, times from the start (t = 0 at distance `upper`); its `time` is
    /// when the goal is reached and its `distance` what the target covers until then.
    pub schedule: Schedule,
}

/// What the windows say about one (escape point, heading, rod angle).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "outcome", rename_all = "kebab-case")]
pub enum ObstacleOutcome {
    /// lower ≤ L_obs ≤ upper.
    Bracket(ObstacleBracket),
    /// The necessary conditions hold but no schedule meets the conservative windows at this
    /// N; L_obs ≥ `lower` if the rotation is possible at all.
    Undetermined {
        /// Certified lower bound on L_obs.
        lower: f64,
    },
    /// No rotation reaches a safe arc free all the way, from any start distance (or the
    /// point has no safe arc).
    Escapes,
    /// The start itself is never free: the rod at φ is blocked at every position of the run.
    Blocked,
}

impl ObstacleOutcome {
    /// `bracket`, `undetermined`, `escapes` or `blocked`.
    pub fn name(&self) -> &'static str {
        match self {
            ObstacleOutcome::Bracket(_) => "bracket",
            ObstacleOutcome::Undetermined { .. } => "undetermined",
            ObstacleOutcome::Escapes => "escapes",
            ObstacleOutcome::Blocked => "blocked",
        }
    }

    /// The lower bound, when there is one.
    pub fn lower(&self) -> Option<f64> {
        match self {
            ObstacleOutcome::Bracket(b) => Some(b.lower),
            ObstacleOutcome::Undetermined { lower } => Some(*lower),
            _ => None,
        }
    }

    /// The upper bound, when there is one.
    pub fn upper(&self) -> Option<f64> {
        match self {
            ObstacleOutcome::Bracket(b) => Some(b.upper),
            _ => None,
        }
    }
}

/// A workspace and speeds prepared for obstacle brackets: the environment in unit scale
/// (coordinates / Lss, rod length 1) and the kinematics with Vo = Lss = 1.
#[derive(Debug, Clone)]
pub struct Scene {
    unit_env: Environment,
    unit: Kinematics,
    kin: Kinematics,
}

impl Scene {
    /// Prepares `env` (whose rod length must be `kin`'s Lss) for brackets.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `lss` when the rod lengths differ, or when the
    /// scaled environment fails validation (not expected: validation is scale-free).
    pub fn new(env: &Environment, kin: &Kinematics) -> Result<Scene> {
        env.require_lss(kin.lss())?;
        let s = 1.0 / kin.lss();
        let scale = |p: &crate::geometry::Polygon| p.vertices().iter().map(|v| v * s).collect();
        let unit_env = Environment::with_settings(
            1.0,
            env.boundary().map(scale),
            env.obstacles().iter().map(scale).collect(),
            *env.settings(),
        )?;
        let unit = Kinematics::new(kin.ratio(), 1.0, 1.0)?;
        Ok(Scene {
            unit_env,
            unit,
            kin: *kin,
        })
    }

    /// The kinematics in the input's units.
    pub fn kinematics(&self) -> &Kinematics {
        &self.kin
    }

    /// The environment in unit scale: coordinates divided by Lss, rod length 1.
    pub fn unit_environment(&self) -> &Environment {
        &self.unit_env
    }

    /// The bracket on L_obs for a target running straight at `point` with `heading`, the
    /// rod at absolute angle `phi`, goal any of the absolute `safe` arcs (module docs).
    ///
    /// A bracket wider than `settings.refine_gap` (relative) is recomputed at 4N while N ≤
    /// `settings.refine_to`; both are certified, so the larger lower bound and the schedule
    /// with the smaller start are kept.
    ///
    /// An upper schedule that fails the dense re-check is no upper bound: the outcome is
    /// then [`ObstacleOutcome::Undetermined`] with the certified lower bound, as when no
    /// schedule was found (seen with Vt/Vo within 1e-12 of 1, where the schedule's speed
    /// margin, Vo − Vt, is below the rounding of its nodes' times).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a non-finite input or bad settings;
    /// [`Error::Verification`] when the certified lower bound contradicts the verified
    /// schedule (above it, or no motion where the schedule is one); not expected, reported
    /// rather than turned into a number. An upper schedule that fails the dense re-check is
    /// no upper bound: the outcome is then [`ObstacleOutcome::Undetermined`] with the
    /// certified lower bound.
    pub fn bracket(
        &self,
        point: Vec2,
        heading: f64,
        phi: f64,
        safe: &[FreeArc],
        settings: &ObstacleSettings,
    ) -> Result<ObstacleOutcome> {
        settings.validate()?;
        let mut out = self.bracket_at(point, heading, phi, safe, settings)?;
        let mut n = settings.headings;
        while n * 4 <= settings.refine_to {
            let ObstacleOutcome::Bracket(b) = &out else {
                break;
            };
            if b.upper - b.lower <= settings.refine_gap * b.upper {
                break;
            }
            n *= 4;
            let finer = ObstacleSettings {
                headings: n,
                ..*settings
            };
            let f = self.bracket_at(point, heading, phi, safe, &finer)?;
            out = tighter(b, f)?;
        }
        Ok(out)
    }

    /// True when L_obs(E, h, φ) = 0 exactly, for every heading: the rod at `phi` is already
    /// on a safe arc and free at E, so the target arriving finds it there. This is
    /// [`Scene::bracket`]'s own zero-step schedule (its upper bound is then 0, the
    /// free-space distance 0 and every lower bound ≤ 0), found without the chains and the
    /// line bound of the other arcs, which cost a bracket's full price.
    pub fn on_safe_arc(&self, point: Vec2, phi: f64, safe: &[FreeArc]) -> bool {
        let e = point / self.kin.lss();
        e.x.is_finite()
            && e.y.is_finite()
            && phi.is_finite()
            && safe.iter().any(|a| a.as_safe_arc().contains(phi))
            && self.unit_env.is_free(e, phi)
    }

    /// [`Scene::bracket`] at `settings.headings` alone.
    fn bracket_at(
        &self,
        point: Vec2,
        heading: f64,
        phi: f64,
        safe: &[FreeArc],
        settings: &ObstacleSettings,
    ) -> Result<ObstacleOutcome> {
        require_finite(Parameter::TargetX, point.x)?;
        require_finite(Parameter::TargetY, point.y)?;
        require_finite(Parameter::ApproachHeading, heading)?;
        require_finite(Parameter::RodAngle, phi)?;
        let e = point / self.kin.lss();
        let run = Run {
            env: &self.unit_env,
            end: e,
            heading,
            k: self.unit.vt(),
        };
        if run.rod(phi).is_empty() {
            return Ok(ObstacleOutcome::Blocked);
        }
        let Some((_, free)) = fastest_rotation(&self.kin, phi, heading, safe) else {
            return Ok(ObstacleOutcome::Escapes);
        };
        let (mut lower, mut upper): (Option<f64>, Option<Candidate>) = (None, None);
        for arc in safe {
            for sense in [Sense::Positive, Sense::Negative] {
                let delta = arc.as_safe_arc().delta_from(phi, sense);
                let grid = Grid::new(phi, delta, sense, settings.headings);
                if let Some(l) = run.lower(&grid) {
                    lower = Some(lower.map_or(l, |b: f64| b.min(l)));
                }
                if let Some(c) = run.upper(&grid, *arc) {
                    if upper.as_ref().is_none_or(|b| c.start < b.start) {
                        upper = Some(c);
                    }
                }
            }
        }
        if let Some(line) = run.line(phi, safe, settings.headings) {
            lower = match line.lower() {
                Some(v) => lower.map(|l| l.max(v)),
                None if upper.is_some() => {
                    return Err(Error::Verification(
                        "obstacle bracket: a verified schedule where the line bound finds none"
                            .into(),
                    ))
                }
                None => None,
            };
        }
        let Some(windows_lower) = lower else {
            return Ok(ObstacleOutcome::Escapes);
        };
        let (length, time) = (self.kin.lss(), self.kin.lss() / self.kin.vo());
        let windows_lower = windows_lower * self.unit.vt() * length;
        let certified = windows_lower.max(free.distance);
        let Some(c) = upper else {
            return Ok(ObstacleOutcome::Undetermined { lower: certified });
        };
        if check::verify(&run, &c, settings.check_samples).is_err() {
            return Ok(ObstacleOutcome::Undetermined { lower: certified });
        }
        let verified = c.start * self.unit.vt() * length;
        if certified > verified * (1.0 + 1e-9) {
            return Err(Error::Verification(format!(
                "obstacle bracket: lower bound {certified} above the verified schedule's {verified}"
            )));
        }
        Ok(ObstacleOutcome::Bracket(ObstacleBracket {
            lower: certified,
            windows_lower,
            upper: verified.max(certified),
            sense: c.schedule.sense,
            goal: c.goal,
            schedule: check::rescaled(c.schedule, time, length),
        }))
    }
}

/// The tighter of a bracket and a finer computation of the same L_obs: the larger lower
/// bound, the schedule with the smaller start (the finer result's outcome when it is not a
/// bracket; its lower bound still counts).
///
/// # Errors
/// [`Error::Verification`] when the finer lower bound exceeds the coarser verified schedule.
fn tighter(coarse: &ObstacleBracket, finer: ObstacleOutcome) -> Result<ObstacleOutcome> {
    let lower = coarse.lower.max(finer.lower().unwrap_or(coarse.lower));
    if lower > coarse.upper * (1.0 + 1e-9) {
        return Err(Error::Verification(format!(
            "obstacle bracket: refined lower bound {lower} above the verified schedule's {}",
            coarse.upper
        )));
    }
    let mut best = match finer {
        ObstacleOutcome::Bracket(f) if f.upper < coarse.upper => f,
        _ => coarse.clone(),
    };
    best.lower = lower;
    best.windows_lower = best.windows_lower.max(coarse.windows_lower);
    best.upper = best.upper.max(lower);
    Ok(ObstacleOutcome::Bracket(best))
}

/// One sense's discretisation: node headings φ₀…φ_N and the step Δφ.
struct Grid {
    sense: Sense,
    phis: Vec<f64>,
    dphi: f64,
}

impl Grid {
    fn new(phi: f64, delta: f64, sense: Sense, headings: usize) -> Grid {
        let n = if delta == 0.0 { 0 } else { headings };
        let dphi = if n == 0 { 0.0 } else { delta / n as f64 };
        let phis = (0..=n)
            .map(|i| phi + sense.sign() * dphi * i as f64)
            .collect();
        Grid { sense, phis, dphi }
    }

    fn steps(&self) -> usize {
        self.phis.len() - 1
    }
}

/// A straight run in unit scale: the target at `end − k·σ·u(heading)` at time left σ.
struct Run<'a> {
    env: &'a Environment,
    end: Vec2,
    heading: f64,
    k: f64,
}

/// An upper schedule in unit scale, with the time left at its start.
struct Candidate {
    start: f64,
    goal: FreeArc,
    schedule: Schedule,
}

impl Run<'_> {
    /// The target's position at time left σ.
    fn target(&self, sigma: f64) -> Vec2 {
        self.end - unit(self.heading) * (self.k * sigma)
    }

    /// Distances to go → times left.
    fn times(&self, set: Vec<RunInterval>) -> Set {
        set.into_iter()
            .map(|(a, b)| (a / self.k, b / self.k))
            .collect()
    }

    /// The necessary window of heading `phi` (times left), with the arrival σ = 0 kept when
    /// the rod is free there even as an isolated point (a rod already on a safe arc at E).
    fn rod(&self, phi: f64) -> Set {
        let mut set = self.times(self.env.rod_free_along_run(self.end, self.heading, phi));
        if set.first().is_none_or(|iv| iv.0 > 0.0) && self.env.is_free(self.end, phi) {
            set.insert(0, (0.0, 0.0));
        }
        set
    }

    /// The sufficient set of the step between headings `a` and `b` (times left).
    fn fan(&self, a: f64, b: f64) -> Set {
        let (lo, hi) = if a <= b { (a, b) } else { (b, a) };
        self.times(self.env.fan_free_along_run(self.end, self.heading, lo, hi))
    }

    /// The lower chain's optimum σ₀ for `grid`.
    fn lower(&self, grid: &Grid) -> Option<f64> {
        let windows: Vec<Set> = grid.phis.iter().map(|&p| self.rod(p)).collect();
        let a = unit(self.heading) * self.k;
        let steps: Vec<f64> = grid
            .phis
            .windows(2)
            .map(|w| min_step(a, unit(w[1]) - unit(w[0]), self.k))
            .collect();
        chain::lower(&windows, &steps)
    }

    /// The line of nodes between the nearest safe-arc ends below and above `phi`, N steps
    /// on either side (`line` module); `None` when `phi` is on a safe arc.
    fn line(&self, phi: f64, safe: &[FreeArc], n: usize) -> Option<line::Line> {
        let near = |sense| {
            safe.iter()
                .map(|a| a.as_safe_arc().delta_from(phi, sense))
                .min_by(f64::total_cmp)
                .filter(|&d| d > 0.0)
        };
        let (below, above) = (near(Sense::Negative)?, near(Sense::Positive)?);
        let psi: Vec<f64> = (0..=n)
            .rev()
            .map(|i| phi - below * i as f64 / n as f64)
            .chain((1..=n).map(|i| phi + above * i as f64 / n as f64))
            .collect();
        let h: Vec<Set> = psi.iter().map(|&p| self.rod(p)).collect();
        let cross: Vec<_> = psi
            .iter()
            .map(|&p| self.env.rod_crossings_along_run(self.end, self.heading, p))
            .collect();
        let a = unit(self.heading) * self.k;
        let (mut cells, mut up, mut down) = (Vec::new(), Vec::new(), Vec::new());
        for k in 0..psi.len() - 1 {
            let some = if psi[k + 1] - psi[k] < 1.0 {
                let s = self.env.some_rod_free_along_run(
                    self.end,
                    self.heading,
                    &cross[k],
                    &cross[k + 1],
                );
                self.times(s)
            } else {
                vec![(0.0, f64::INFINITY)]
            };
            cells.push(chain::union(&chain::union(&some, &h[k]), &h[k + 1]));
            let c = unit(psi[k + 1]) - unit(psi[k]);
            up.push(min_step(a, c, self.k));
            down.push(min_step(a, -c, self.k));
        }
        Some(line::Line {
            h,
            cells,
            up,
            down,
            start: n,
        })
    }

    /// The upper chain's schedule for `grid`, reaching `goal`.
    fn upper(&self, grid: &Grid, goal: FreeArc) -> Option<Candidate> {
        let n = grid.steps();
        let a = unit(self.heading) * self.k;
        let eps = grid.dphi * grid.dphi / 8.0;
        let slowness: Vec<f64> = if n == 0 {
            vec![0.0]
        } else {
            let s: Option<Vec<f64>> = grid
                .phis
                .iter()
                .map(|&p| min_slowness(a, grid.sense.sign() * unit_perp(p), self.k, eps))
                .collect();
            s?
        };
        let y: Vec<f64> = (0..n)
            .map(|j| grid.dphi * 0.5 * (slowness[j] + slowness[j + 1]))
            .collect();
        let g: Vec<Set> = grid.phis.windows(2).map(|w| self.fan(w[0], w[1])).collect();
        let times = if n == 0 {
            // Already on the arc: done at arrival if the rod is free there.
            self.env
                .is_free(self.end, grid.phis[0])
                .then_some(vec![(0.0, 0.0)])?
        } else {
            let dwell: Vec<Set> = (0..n)
                .map(|j| match j {
                    0 => g[0].clone(),
                    _ => chain::union(&g[j - 1], &g[j]),
                })
                .collect();
            chain::upper(&g, &dwell, &y)?
        };
        Some(check::candidate(grid, &times, slowness, self.k, goal))
    }
}

/// The smallest duration x of a step whose observer displacement is a·x + c at speed ≤ 1:
/// the root of (1 − k²)x² − 2(a·c)x − |c|² = 0, rounded down.
fn min_step(a: Vec2, c: Vec2, k: f64) -> f64 {
    let (ac, cc, q) = (a.dot(&c), c.norm_squared(), 1.0 - k * k);
    let root = (ac * ac + q * cc).sqrt();
    let x = if ac >= 0.0 {
        (ac + root) / q
    } else {
        cc / (root - ac)
    };
    x * (1.0 - 1e-12)
}

/// The smallest slowness s with ‖a·s + c‖ ≤ s − ε (c = ±u⊥(φ)): the larger root of
/// (1 − k²)s² − 2(ε + a·c)s + ε² − 1 = 0, rounded up; `None` when ε ≥ 1 (N too small).
fn min_slowness(a: Vec2, c: Vec2, k: f64, eps: f64) -> Option<f64> {
    if eps >= 1.0 {
        return None;
    }
    let (b, q) = (eps + a.dot(&c), 1.0 - k * k);
    let s = (b + (b * b + q * (1.0 - eps * eps)).sqrt()) / q;
    Some(s * (1.0 + 1e-12))
}

/// The heading of a target at `from` running straight at `to` (along the rod's tangent when
/// the two coincide).
pub fn heading_to(from: Vec2, to: Vec2, phi: f64) -> f64 {
    let d = to - from;
    if d.norm() > 0.0 {
        d.y.atan2(d.x)
    } else {
        phi + FRAC_PI_2
    }
}

/// Fills in the obstacle bracket of every escape distance of `assessment` (its statuses'
/// `escape.obstacle`), for a target running straight at each point's nearest point from the
/// assessed configuration (`vigil decompose --at`).
///
/// # Errors
/// As [`Scene::bracket`].
pub fn assess(
    scene: &Scene,
    points: &[crate::decomposition::EscapePoint],
    assessment: &mut crate::decomposition::StateAssessment,
    settings: &ObstacleSettings,
) -> Result<()> {
    let phi = assessment.state.phi;
    for st in &mut assessment.statuses {
        let Some(e) = st.escape.as_mut() else {
            continue;
        };
        let safe = &points[st.point].safe_arcs;
        let o = scene.bracket(st.nearest, st.heading, phi, safe, settings)?;
        e.obstacle = Some(crate::decomposition::ObstacleSummary {
            outcome: o.name(),
            lower: o.lower(),
            upper: o.upper(),
        });
    }
    Ok(())
}
