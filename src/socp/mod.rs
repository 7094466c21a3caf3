//! Minimum-time rotation of the rod as second-order cone programmes over N discretised
//! headings, solved with Clarabel, bracketing the true minimum time from below and above.
//!
//! # The discretisation (docs/design.md §3)
//!
//! The rod heading runs monotonically from φ_start to the goal in the chosen sense through
//! φᵢ = φ_start ± i·Δφ, i = 0…N, Δφ = Δ/N. The target's path T(t) is known (a straight run
//! or a constant-speed polyline). τᵢ is the time at which the rod reaches φᵢ.
//!
//! **Lower bound (necessary conditions).** Whatever the observer does, it cannot move
//! farther than Vo·(τᵢ₊₁ − τᵢ) between two nodes, so
//!
//! ```text
//! ‖T(τᵢ₊₁) − T(τᵢ) + Lss·(u(φᵢ₊₁) − u(φᵢ))‖ ≤ Vo·(τᵢ₊₁ − τᵢ),   i = 0…N−1.
//! ```
//!
//! Minimising τ_N under these cones (and the time windows) gives a time no larger than the
//! true minimum; the error is O(N⁻²). The number reported is certified from the dual:
//! with z projected onto the dual cone and r = Aᵀz + q, τ_N* ≥ −bᵀz / (1 + Σ max(−rⱼ, 0)),
//! which holds whatever the solver's tolerances.
//!
//! **Upper bound (sufficient conditions).** The schedule is a real strategy: between nodes
//! the slowness s = 1/|ω| is linear in φ (so a step lasts Δφ·(sᵢ + sᵢ₊₁)/2), and at node i
//! the observer may dwell (reactive motion, speed Vt < Vo) for wᵢ ≥ 0. The observer speed
//! |v + Lss·ω·u⊥(φ)| ≤ Vo is, after multiplying by s > 0, ‖v·s + ±Lss·u⊥(φ)‖ ≤ Vo·s. On a
//! step, v·s(φ) ± Lss·u⊥(φ) is the convex combination of its values at the two nodes plus
//! Lss times the chord-to-arc deviation of u⊥, which is at most Δφ²/8; the norm is convex, so
//!
//! ```text
//! ‖v·sⱼ ± Lss·u⊥(φⱼ)‖ ≤ Vo·sⱼ − Lss·Δφ²/8    at both nodes of a step, for every target
//!                                            velocity v that occurs during the step
//! ```
//!
//! suffices for the whole step. Its error is also O(N⁻²). After the solve the schedule is
//! re-checked in floating point and any node whose cone the solver left violated within its
//! tolerance has its slowness raised to the exact root, so the reported upper bound is a
//! feasible strategy.
//!
//! Time windows restrict when the rod may be at each node heading (the rod must be free at
//! the target's position then); the goal may be one angle or a safe arc (the arc's nearer end
//! in the chosen sense); either sense, or the faster of the two, may be asked for.
//!
//! For a straight target path both programmes are convex and the bracket is certified. For a
//! polyline the target's position is piecewise affine in time: each node is assigned the
//! path segment it falls on, the programmes are solved for that assignment, and the
//! assignment is updated until it stops changing. The upper bound is still a verified
//! strategy; the lower bound is then certified only for the final assignment
//! ([`LowerBound::global`] is `false`).
//!
//! ```
//! use vigil::bounds::{Goal, Kinematics};
//! use vigil::plane::Sense;
//! use vigil::socp::{self, SenseChoice, SocpOutcome, SocpSettings};
//!
//! let k = Kinematics::new(0.5, 1.0, 1.0)?;
//! let theta1 = 120f64.to_radians();
//! let exact = k.exact(0.0, Goal::Angle(theta1));
//! let settings = SocpSettings { headings: 128, ..SocpSettings::default() };
//! let SocpOutcome::Bracket(b) =
//!     socp::free_space(&k, 0.0, Goal::Angle(theta1), SenseChoice::Fastest, &settings)?
//! else { unreachable!("free space always has a bracket") };
//! assert_eq!(b.sense, Sense::Positive);
//! assert!(b.lower.time <= exact.time && exact.time <= b.upper.time);
//! assert!((b.upper.time - b.lower.time) / exact.time < 1e-3);
//! # Ok::<(), vigil::Error>(())
//! ```

mod ellipse;
mod grid;
mod lower;
mod program;
mod status;
mod upper;

pub use crate::error::SolverStatus;
pub use ellipse::{ellipse_support, EllipseSupport};

use std::f64::consts::FRAC_PI_2;
use std::time::Instant;

use serde::Serialize;

use crate::bounds::{Goal, Kinematics};
use crate::error::{Error, Parameter, Result};
use crate::path::TargetPath;
use crate::plane::Sense;
use crate::plane::Vec2;
use grid::grid;
use lower::lower_bound;
use upper::upper_schedule;

/// The largest number of headings accepted; larger programmes would need gigabytes.
pub const MAX_HEADINGS: usize = 1 << 20;

/// Checks a number of discretised headings N against 1 ≤ N ≤ [`MAX_HEADINGS`] (shared by
/// every programme over headings, here and in `obstacle`).
///
/// # Errors
/// [`Error::InvalidParameter`] naming `headings` otherwise.
pub(crate) fn check_headings(n: usize) -> Result<()> {
    if n == 0 || n > MAX_HEADINGS {
        return Err(Error::invalid(
            Parameter::Headings,
            format!("must be between 1 and {MAX_HEADINGS}"),
            n,
        ));
    }
    Ok(())
}

/// Sparse LDLᵀ factorisation used inside Clarabel's interior-point iterations.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum LinearSolver {
    /// QDLDL, Clarabel's built-in solver (the default).
    #[default]
    Qdldl,
    /// faer's sparse LDLᵀ; needs vigil built with the `faer-backend` feature.
    Faer,
}

/// Settings of the SOCP bracket, with documented defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct SocpSettings {
    /// Number of heading steps N (default 256). The bracket's width shrinks as N⁻².
    pub headings: usize,
    /// Linear solver inside Clarabel (default QDLDL).
    pub linear_solver: LinearSolver,
    /// Clarabel's absolute duality-gap tolerance (default 1e-8, Clarabel's own). The
    /// reported bounds do not rely on it: the lower bound is certified from the dual and the
    /// upper schedule is repaired and verified.
    pub tol_gap_abs: f64,
    /// Clarabel's relative duality-gap tolerance (default 1e-8).
    pub tol_gap_rel: f64,
    /// Clarabel's feasibility tolerance (default 1e-8).
    pub tol_feas: f64,
    /// Let Clarabel equilibrate (rescale) the data first (default false: vigil builds its
    /// programmes with O(1) coefficients, and equilibration costs about a third of the solve
    /// time at N = 256 without changing the iteration count).
    pub equilibrate: bool,
    /// Let Clarabel refine each KKT solve iteratively (default false: it costs about 30% of
    /// the solve at N = 256, and the bounds are certified independently of the KKT
    /// accuracy). A solve that stalls is repeated with both this and `equilibrate` on.
    pub iterative_refinement: bool,
    /// Interior-point iteration limit (default 100).
    pub max_iter: u32,
    /// Safety margin kept from every time-window end by the upper schedule, relative to the
    /// time scale Lss/(Vo − Vt) (default 1e-7), so that the tolerance-level repair of the
    /// schedule cannot push it out of a window.
    pub window_margin: f64,
    /// How many times a polyline's segment assignment is refined (default 20).
    pub max_refits: usize,
}

impl Default for SocpSettings {
    fn default() -> Self {
        SocpSettings {
            headings: 256,
            linear_solver: LinearSolver::Qdldl,
            tol_gap_abs: 1e-8,
            tol_gap_rel: 1e-8,
            tol_feas: 1e-8,
            equilibrate: false,
            iterative_refinement: false,
            max_iter: 100,
            window_margin: 1e-7,
            max_refits: 20,
        }
    }
}

impl SocpSettings {
    /// Checks the settings.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `headings` when N is 0 or above [`MAX_HEADINGS`],
    /// or the tolerance that is not a positive finite number.
    pub fn validate(&self) -> Result<()> {
        check_headings(self.headings)?;
        for (name, v) in [
            (Parameter::TolGapAbs, self.tol_gap_abs),
            (Parameter::TolGapRel, self.tol_gap_rel),
            (Parameter::TolFeas, self.tol_feas),
            (Parameter::WindowMargin, self.window_margin),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::invalid(name, "must be a positive finite number", v));
            }
        }
        if self.max_iter == 0 {
            return Err(Error::invalid(Parameter::MaxIter, "must be at least 1", 0));
        }
        Ok(())
    }
}

/// When the rod may be at a given heading: between `earliest` and `latest` (absolute times
/// since the start of the rotation, t = 0). `latest` may be +∞, `earliest` −∞.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TimeWindow {
    /// Earliest admissible time.
    pub earliest: f64,
    /// Latest admissible time.
    pub latest: f64,
}

impl TimeWindow {
    /// No restriction.
    pub const ALWAYS: TimeWindow = TimeWindow {
        earliest: f64::NEG_INFINITY,
        latest: f64::INFINITY,
    };

    /// True when no time is admissible.
    pub fn is_empty(&self) -> bool {
        self.latest < self.earliest
    }
}

/// Which sense(s) of rotation to consider.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SenseChoice {
    /// Only counter-clockwise.
    Positive,
    /// Only clockwise.
    Negative,
    /// Both, reporting the faster.
    Fastest,
}

impl From<Sense> for SenseChoice {
    fn from(s: Sense) -> Self {
        match s {
            Sense::Positive => SenseChoice::Positive,
            Sense::Negative => SenseChoice::Negative,
        }
    }
}

/// Time windows as a function of the absolute rod heading φ.
pub type WindowFn<'a> = &'a (dyn Fn(f64) -> TimeWindow + Sync);

/// A minimum-time rotation to solve.
#[derive(Clone)]
pub struct RotationProblem<'a> {
    /// Observer speed Vo and rod length Lss (Vt bounds nothing here: the target's motion is
    /// `path`, whose speed must be below Vo).
    pub kinematics: Kinematics,
    /// The target's motion, known to the observer.
    pub path: TargetPath,
    /// Absolute rod angle at t = 0.
    pub phi_start: f64,
    /// Goal in absolute rod angles.
    pub goal: Goal,
    /// Sense(s) to consider.
    pub sense: SenseChoice,
    /// Optional time windows per heading (the rod must be free there then).
    pub windows: Option<WindowFn<'a>>,
}

/// A node of a schedule: the rod reaches heading `phi` at `arrive` and leaves it at `depart`.
/// Its output form has the heading in degrees, `phi_deg`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ScheduleNode {
    /// Absolute rod heading (radians).
    #[serde(
        rename = "phi_deg",
        serialize_with = "crate::plane::degrees::serialize"
    )]
    pub phi: f64,
    /// Arrival time.
    pub arrive: f64,
    /// Departure time (after dwelling; equal to `arrive` when the rod does not stop).
    pub depart: f64,
}

/// The certified lower bound on the minimum time, with the relaxation's node times (these
/// are not a feasible strategy, only the optimiser of the necessary conditions).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LowerBound {
    /// Sense in which the bound was computed.
    pub sense: Sense,
    /// Certified lower bound on the minimum time.
    pub time: f64,
    /// Distance the target travels in that time.
    pub distance: f64,
    /// True when the programme is convex (straight path) so the bound is global; false for
    /// a polyline, where it holds for the final segment assignment.
    pub global: bool,
    /// Node headings and the relaxation's arrival times.
    pub nodes: Vec<ScheduleNode>,
}

/// A verified strategy: heading and time at every node, slowness linear in φ between nodes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Schedule {
    /// Sense of rotation.
    pub sense: Sense,
    /// Time at which the goal is reached: an upper bound on the minimum time.
    pub time: f64,
    /// Distance the target travels in that time.
    pub distance: f64,
    /// Node headings with arrival and departure times.
    pub nodes: Vec<ScheduleNode>,
    /// Slowness 1/|ω| at each node (time per radian).
    pub slowness: Vec<f64>,
}

impl Schedule {
    /// The rod heading φ(t) and the rate φ̇(t) the schedule prescribes at time `t`
    /// (before the start: the first node; after the end: the goal, at rest).
    pub fn state_at(&self, t: f64) -> (f64, f64) {
        let nodes = &self.nodes;
        let last = nodes.len() - 1;
        if t <= nodes[0].depart || last == 0 {
            return (nodes[0].phi, 0.0);
        }
        if t >= nodes[last].arrive {
            return (nodes[last].phi, 0.0);
        }
        // Step i runs from nodes[i].depart to nodes[i+1].arrive.
        let i = nodes
            .partition_point(|n| n.arrive <= t)
            .saturating_sub(1)
            .min(last - 1);
        let n = nodes[i];
        if t <= n.depart {
            return (n.phi, 0.0);
        }
        let dphi = (nodes[i + 1].phi - n.phi).abs();
        let sign = (nodes[i + 1].phi - n.phi).signum();
        let (s0, s1) = (self.slowness[i], self.slowness[i + 1]);
        // Elapsed time after λ of the step: Δφ·(s0 λ + (s1 − s0) λ²/2).
        let e = (t - n.depart) / dphi;
        let a = 0.5 * (s1 - s0);
        let lam = if a.abs() < 1e-14 * s0.abs().max(1e-300) {
            e / s0
        } else {
            // Root of a λ² + s0 λ − e = 0 in [0, 1], written to avoid cancellation.
            2.0 * e / (s0 + (s0 * s0 + 4.0 * a * e).max(0.0).sqrt())
        }
        .clamp(0.0, 1.0);
        let s = s0 + (s1 - s0) * lam;
        (n.phi + sign * lam * dphi, sign / s)
    }
}

/// The bracket on the minimum time.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Bracket {
    /// Sense of the upper schedule (the faster one when both were considered).
    pub sense: Sense,
    /// Number of heading steps N.
    pub headings: usize,
    /// Certified lower bound (over every sense considered).
    pub lower: LowerBound,
    /// Verified upper schedule.
    pub upper: Schedule,
    /// Wall-clock time of all solves, in seconds.
    pub solve_seconds: f64,
}

/// What the SOCPs say about a rotation problem.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "outcome", rename_all = "kebab-case")]
pub enum SocpOutcome {
    /// Both programmes solved: lower ≤ true minimum time ≤ upper.
    Bracket(Bracket),
    /// The necessary conditions hold but no schedule satisfying the sufficient ones exists at
    /// this N; the true answer is at least `lower` (if the rotation is possible at all).
    Undetermined {
        /// Certified lower bound over the senses whose relaxation is feasible.
        lower: LowerBound,
        /// Wall-clock time of all solves, in seconds.
        solve_seconds: f64,
    },
    /// Even the necessary conditions cannot be met in any sense considered: no monotone
    /// rotation satisfies the time windows, so the target escapes.
    Escapes {
        /// Wall-clock time of all solves, in seconds.
        solve_seconds: f64,
    },
}

/// One line on the outcome (without the schedules): for messages.
impl std::fmt::Display for SocpOutcome {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SocpOutcome::Bracket(b) => write!(
                f,
                "bracket: distance from {} to {}",
                b.lower.distance, b.upper.distance
            ),
            SocpOutcome::Undetermined { lower, .. } => write!(
                f,
                "undetermined: no schedule meets the sufficient conditions; lower bound on the distance {}",
                lower.distance
            ),
            SocpOutcome::Escapes { .. } => {
                write!(f, "escapes: not even the necessary conditions hold")
            }
        }
    }
}

/// Result for one sense.
enum SenseResult {
    Bracket(LowerBound, Schedule),
    LowerOnly(LowerBound),
    Infeasible,
}

/// Solves `problem` with default settings. See [`solve_with`].
///
/// # Errors
/// As [`solve_with`].
pub fn solve(problem: &RotationProblem) -> Result<SocpOutcome> {
    solve_with(problem, &SocpSettings::default())
}

/// Brackets the minimum rotation time of `problem` by the two SOCPs of this module.
///
/// # Errors
/// [`Error::InvalidParameter`] for bad settings, a path at least as fast as the observer,
/// or a NaN in a time window; [`Error::Solver`] when Clarabel stops without a solution or
/// an infeasibility certificate; [`Error::Verification`] when the repaired schedule cannot
/// be verified (not expected; reported rather than turned into a number).
pub fn solve_with(problem: &RotationProblem, settings: &SocpSettings) -> Result<SocpOutcome> {
    settings.validate()?;
    let vo = problem.kinematics.vo();
    if problem.path.speed() >= vo {
        return Err(Error::invalid(
            Parameter::PathSpeed,
            "must be below the observer speed vo",
            format!("{} >= {vo}", problem.path.speed()),
        ));
    }
    crate::error::require_finite(Parameter::PhiStart, problem.phi_start)?;
    let started = Instant::now();
    let senses: &[Sense] = match problem.sense {
        SenseChoice::Positive => &[Sense::Positive],
        SenseChoice::Negative => &[Sense::Negative],
        SenseChoice::Fastest => &[Sense::Positive, Sense::Negative],
    };
    let mut results = Vec::with_capacity(senses.len());
    for &sense in senses {
        results.push(solve_sense(problem, sense, settings)?);
    }
    let solve_seconds = started.elapsed().as_secs_f64();

    let mut best_lower: Option<LowerBound> = None;
    let mut best_upper: Option<Schedule> = None;
    for r in results {
        let (lower, upper) = match r {
            SenseResult::Bracket(l, u) => (Some(l), Some(u)),
            SenseResult::LowerOnly(l) => (Some(l), None),
            SenseResult::Infeasible => (None, None),
        };
        if let Some(l) = lower {
            if best_lower.as_ref().is_none_or(|b| l.time < b.time) {
                best_lower = Some(l);
            }
        }
        if let Some(u) = upper {
            if best_upper.as_ref().is_none_or(|b| u.time < b.time) {
                best_upper = Some(u);
            }
        }
    }
    Ok(match (best_lower, best_upper) {
        (Some(lower), Some(upper)) => SocpOutcome::Bracket(Bracket {
            sense: upper.sense,
            headings: settings.headings,
            lower,
            upper,
            solve_seconds,
        }),
        (Some(lower), None) => SocpOutcome::Undetermined {
            lower,
            solve_seconds,
        },
        _ => SocpOutcome::Escapes { solve_seconds },
    })
}

/// The free-space requirement of `vigil bound`: a target running straight at full speed
/// Vt, rod at relative angle θ₀, goal in relative angles (θ = φ + π/2 − h). The target runs
/// along +y (h = π/2), so φ = θ.
///
/// # Errors
/// As [`solve_with`].
pub fn free_space(
    kinematics: &Kinematics,
    theta0: f64,
    goal: Goal,
    sense: SenseChoice,
    settings: &SocpSettings,
) -> Result<SocpOutcome> {
    // Solved in units of Lss (lengths) and Lss/Vo (times), where the programmes' data and
    // tolerances are O(1) whatever the units of the input; the results are scaled back.
    let (length, time) = (kinematics.lss(), kinematics.lss() / kinematics.vo());
    let unit = Kinematics::new(kinematics.vt() / kinematics.vo(), 1.0, 1.0)?;
    let path = TargetPath::straight(Vec2::zeros(), FRAC_PI_2, unit.vt())?;
    let problem = RotationProblem {
        kinematics: unit,
        path,
        phi_start: theta0,
        goal,
        sense,
        windows: None,
    };
    Ok(solve_with(&problem, settings)?.rescaled(time, length))
}

impl SocpOutcome {
    /// The outcome in other units: times and slownesses × `time`, distances × `length`.
    fn rescaled(self, time: f64, length: f64) -> Self {
        match self {
            SocpOutcome::Bracket(b) => SocpOutcome::Bracket(Bracket {
                lower: b.lower.rescaled(time, length),
                upper: b.upper.rescaled(time, length),
                ..b
            }),
            SocpOutcome::Undetermined {
                lower,
                solve_seconds,
            } => SocpOutcome::Undetermined {
                lower: lower.rescaled(time, length),
                solve_seconds,
            },
            escapes @ SocpOutcome::Escapes { .. } => escapes,
        }
    }
}

impl LowerBound {
    /// As [`SocpOutcome::rescaled`].
    fn rescaled(self, time: f64, length: f64) -> Self {
        LowerBound {
            time: self.time * time,
            distance: self.distance * length,
            nodes: rescaled_nodes(self.nodes, time),
            ..self
        }
    }
}

impl Schedule {
    /// As [`SocpOutcome::rescaled`].
    fn rescaled(self, time: f64, length: f64) -> Self {
        Schedule {
            time: self.time * time,
            distance: self.distance * length,
            nodes: rescaled_nodes(self.nodes, time),
            slowness: self.slowness.iter().map(|s| s * time).collect(),
            ..self
        }
    }
}

/// `nodes` with their arrival and departure times × `time`.
fn rescaled_nodes(nodes: Vec<ScheduleNode>, time: f64) -> Vec<ScheduleNode> {
    nodes
        .into_iter()
        .map(|n| ScheduleNode {
            arrive: n.arrive * time,
            depart: n.depart * time,
            ..n
        })
        .collect()
}

/// Both bounds for one sense of rotation.
fn solve_sense(
    problem: &RotationProblem,
    sense: Sense,
    settings: &SocpSettings,
) -> Result<SenseResult> {
    let g = grid(problem, sense, settings)?;
    // The rod starts at φ_start at t = 0: that must be admissible.
    let w0 = g.windows[0];
    if w0.is_empty() || w0.earliest > 0.0 || w0.latest < 0.0 {
        return Ok(SenseResult::Infeasible);
    }
    if g.windows.iter().any(TimeWindow::is_empty) {
        return Ok(SenseResult::Infeasible);
    }
    if g.n == 0 {
        let node = ScheduleNode {
            phi: problem.phi_start,
            arrive: 0.0,
            depart: 0.0,
        };
        return Ok(SenseResult::Bracket(
            LowerBound {
                sense,
                time: 0.0,
                distance: 0.0,
                global: true,
                nodes: vec![node],
            },
            Schedule {
                sense,
                time: 0.0,
                distance: 0.0,
                nodes: vec![node],
                slowness: vec![0.0],
            },
        ));
    }
    let upper = upper_schedule(problem, &g, settings)?;
    let lower = lower_bound(problem, &g, settings, upper.as_ref())?;
    Ok(match (lower, upper) {
        (None, _) => SenseResult::Infeasible,
        (Some(l), Some(u)) => SenseResult::Bracket(l, u),
        (Some(l), None) => SenseResult::LowerOnly(l),
    })
}

#[cfg(test)]
mod tests;
