//! The simulator: an observer model against a target model, stepped in one loop, with the
//! invariants checked at every step.
//!
//! # One loop, two observers
//!
//! vigil simulates two observers: the holonomic one running [`crate::strategy::Policy`]
//! ([`simulate`]) and the differential drive running u2 = u3 ([`diffdrive::simulate`]).
//! Both go through the same loop. Each step of length h from time t:
//!
//! 1. the target's model picks its velocity v for the step ([`TargetModel`]; the
//!    antagonistic models watch the observer: the holonomic policy's plan, or the drive's
//!    wheels and limits);
//! 2. the observer decides its controls against v and carries the step out with its own
//!    dynamics, checking that the target stays in view;
//! 3. the loop records a [`Sample`] (every `record_every`-th step, plus the end of the run),
//!    moves the target and tallies the shared measurements of the [`Run`].
//!
//! The observer plugs in its dynamics and its policy; the loop owns time, the target, the
//! samples and the outcome. The two observers step time differently:
//!
//! * the holonomic observer on a uniform grid: exactly round(duration/dt) steps of dt, the
//!   k-th starting at k·dt; a scripted path moves at its mean velocity over each step;
//! * the differential drive's steps of at most dt end early at every breakpoint of the
//!   target's velocity (a scripted path's corners, the random target's redraws, the corner
//!   adversary's arrivals) and at the horizon, so that each Runge–Kutta step integrates one
//!   constant target velocity; the time accumulates.
//!
//! A run ends when the target gets away ([`Outcome::Escaped`]) for an [`EscapeReason`]: the
//! holonomic observer *refuses* a step it cannot make (the escape is at the step's start;
//! the step is not counted), the differential drive *loses* the target during a step (the
//! escape is at the instant it is detected; the step is counted).
//!
//! # The holonomic observer
//!
//! A fixed-step integrator: each step of length dt the target picks its velocity v (its model
//! sees the state and, for the antagonistic models, the policy), the policy picks the rod
//! rate ω, and the state advances to T + v·dt, φ + ω·dt. The observer is at
//! O = T + Lss·u(φ), so |O − T| = Lss holds exactly; vigil also advances O by its own
//! displacement v·dt + Lss·(u(φ') − u(φ)) and reports the drift as `max_distance_error`.
//! The observer's speed is bounded over the whole step (the policy's rate is the largest that
//! keeps max |v + Lss ω u⊥(ψ)| ≤ Vo for ψ along the step; the maximum is exact), and the rod's
//! freedom is checked along every step by [`crate::geometry::Environment::sweep`].
//!
//! Its targets ([`TargetModel`]):
//! * a named polyline of the problem file at its speed;
//! * `straight` — the seed's model: full speed straight at the nearest escape point, then on
//!   through it in the escape direction that defeats the rod (the direction among the point's
//!   candidates in which the observer's next step fails, or the one leaving the rod the least
//!   slack to its free arc's ends);
//! * `greedy` — at each step, among discretised headings (and the straight one, and standing
//!   still), the velocity after which the observer's margin (distance to the escape point
//!   minus escape distance) is smallest, a step that defeats the observer first of all;
//! * `random` — full speed with a heading that wanders (a seeded random walk).
//!
//! ```
//! use vigil::problem::Problem;
//! use vigil::simulation::{resolve_start, simulate, Outcome, SimulationSettings, TargetModel};
//! use vigil::strategy::Policy;
//!
//! // The seed's Fig. 6: a room whose short sides are under 2·Lss — no strategy exists, and
//! // the seed's straight target escapes.
//! let problem = Problem::from_toml(
//!     r#"
//! name = "rectangle"
//! vt = 1.0
//! vo = 2.0
//! lss = 1.0
//! [boundary]
//! vertices = [[0.0, 0.0], [5.0, 0.0], [5.0, 1.6], [0.0, 1.6]]
//! [initial]
//! target = [2.5, 0.8]
//! rod_angle_deg = 0.0
//! "#,
//!     "rectangle.toml",
//! )?;
//! let env = &problem.environment;
//! let policy = Policy::new(env, problem.kinematics, &problem.escape_points)?;
//! let start = resolve_start(env, problem.initial, None, None, None)?;
//! let settings = SimulationSettings { duration: 5.0, ..SimulationSettings::default() };
//! let run = simulate(&policy, &TargetModel::Straight, start, &settings)?;
//! assert!(matches!(run.outcome, Outcome::Escaped { .. }));
//! // Up to the escape every step kept the speed, the distance and the rod's freedom.
//! assert!(run.max_observer_speed <= problem.kinematics.vo() * (1.0 + 1e-9));
//! assert!(run.summary.max_distance_error <= 1e-9 * problem.kinematics.lss());
//! assert!(run.summary.rod_free);
//! # Ok::<(), vigil::Error>(())
//! ```

pub mod diffdrive;
mod holonomic;
mod run;
mod target;

use serde::Serialize;

use crate::plane::Vec2;

pub use crate::strategy::EscapeReason;
pub use holonomic::{
    default_start, resolve_start, simulate, simulate_against, simulate_with, Driver, Initial,
    Kernels, PolicyRun, PolicySample, PolicySummary, SimulationSettings, MAX_STEPS,
};
pub(crate) use run::{run, Clock, Observer, Step, StepEnd, StepResult};
pub use target::TargetModel;
pub(crate) use target::{Sight, Target, TargetSettings, Watched, Wheels};

/// How a simulation ended.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "outcome", rename_all = "kebab-case")]
pub enum Outcome {
    /// The observer kept the target in view for the whole duration.
    Maintained,
    /// The target escaped.
    Escaped {
        /// When: the start of the step the holonomic observer could not make; for the
        /// differential drive the instant inside the step at which it was detected.
        time: f64,
        /// Why.
        reason: EscapeReason,
    },
}

/// One recorded instant: the shared state, and the observer's own part `D`
/// ([`PolicySample`] for the holonomic observer, [`diffdrive::DriveSample`] for the
/// differential drive).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Sample<D> {
    /// Time.
    pub t: f64,
    /// Target position.
    pub target: Vec2,
    /// Observer position.
    pub observer: Vec2,
    /// Rod angle φ (radians; the observer's own record of it for the holonomic observer,
    /// arg(O − T) for the differential drive).
    pub phi: f64,
    /// What the observer does in the step that starts here.
    #[serde(flatten)]
    pub detail: D,
}

/// The record of one run: what every observer measures, the samples (observer part `D`) and
/// the observer's own summary `S` ([`PolicyRun`], [`diffdrive::DriveRun`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Run<D, S> {
    /// Maintained or escaped.
    pub outcome: Outcome,
    /// Steps integrated (for the differential drive including the step during which the
    /// target got away).
    pub steps: usize,
    /// Least clearance of the rod (distance to the nearest edge of the workspace, 0 in
    /// contact, +∞ without edges) at the start and at the end of every step kept.
    pub min_clearance: f64,
    /// Largest observer speed over the steps (holonomic: exact over each step's constant
    /// rate; differential drive: |u1| at every Runge–Kutta stage).
    pub max_observer_speed: f64,
    /// Recorded states.
    pub trajectory: Vec<Sample<D>>,
    /// The observer's own measurements.
    pub summary: S,
}

impl<D, S> Run<D, S> {
    /// A run that ends before its first step: the target got away at t = 0 for `reason`
    /// (the rod is not free at the start: clearance 0).
    pub(crate) fn lost_at_start(reason: EscapeReason, summary: S) -> Self {
        Run {
            outcome: Outcome::Escaped { time: 0.0, reason },
            steps: 0,
            min_clearance: 0.0,
            max_observer_speed: 0.0,
            trajectory: Vec::new(),
            summary,
        }
    }

    /// True when the target escaped.
    pub fn escaped(&self) -> bool {
        matches!(self.outcome, Outcome::Escaped { .. })
    }
}

#[cfg(test)]
mod tests;
