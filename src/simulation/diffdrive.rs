//! Simulation of the differential-drive observer running the seed's strategy: u1 from
//! equation 15 and u2 = u3 (or a biased variant), against a scripted, random or antagonistic
//! target ([`TargetModel`]), with the invariants checked at every step. The differential
//! drive plugs its dynamics into the simulator's loop ([`crate::simulation`]), whose steps
//! end at every breakpoint of the target's velocity.
//!
//! # Integration
//!
//! The state is the observer's (x_O, y_O, θ_w) and the target's position; the rod angle and
//! length are read off the positions, φ = arg(O − T), r = |O − T|. On each step the target's
//! velocity v is constant (steps are cut at the corners of a scripted path) and the closed
//! loop
//!
//! ```text
//! u1 = clamp(v·u(φ) / cos δ, ±u1*),  φ̇ = (u1 sin δ − v·u⊥(φ)) / r,  u2 = clamp(φ̇ [+ bias], ±u2*)
//! Ȯ = u1·u(θ_w),  θ̇_w = u2
//! ```
//!
//! is integrated with the classical fourth-order Runge–Kutta scheme. Without clamping,
//! ṙ = u1 cos δ − v·u(φ) = 0 and δ̇ = u2 − φ̇ = 0 hold exactly, so the distance and the
//! relative angle are invariants of the ODE that the integrator keeps to ~1e-12. The run
//! stops when the distance error exceeds [`SimSettings::distance_tolerance`]·l (the target
//! got away: reason `distance`), when the rod is cut (`occluded`) or when the observer is in
//! an obstacle (`collision`). The rod is checked *along* every step, not only at its ends:
//! [`Environment::sweep`] from the configuration at the start of the step to the one at its
//! end (target on its straight piece, rod angle interpolated linearly; over a step of
//! 1e-3 the interpolated rod is within O(φ̈·Δt²) of the integrated one). The escape time of
//! an occlusion is the instant inside the step at which the sweep first finds the rod cut.
//!
//! # Targets
//!
//! * [`TargetModel::Path`]: a polyline at constant speed (it must stay in the free space).
//! * [`TargetModel::RandomHold`]: heading uniform in [0, 2π) and speed uniform in [0, Vt],
//!   redrawn every `hold` time units (ChaCha8 stream from `seed`).
//! * [`TargetModel::Antagonistic`]: with full knowledge of the observer's state, the
//!   velocity that needs the largest fraction of a control limit.
//! * [`TargetModel::Corner`]: the corner adversary of seed 002 §V ([`Corner`](crate::nonholonomic::Corner)).
//!
//! Random and antagonistic targets never leave the free space: a step that would take them
//! out is replaced by standing still.

mod closed_loop;

use serde::Serialize;

use super::{Clock, Run, Target, TargetModel, TargetSettings};
use crate::error::{require_finite, Error, Parameter, Result};
use crate::geometry::{Environment, RodConfig};
use crate::nonholonomic::{
    check_not_perpendicular, require_positive, BoundSettings, DiffDrive, Limits,
};
use crate::plane::{unit, Vec2};

use closed_loop::{blocked_reason, Drive};

/// How the observer turns its wheels.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", content = "bias", rename_all = "kebab-case")]
pub enum WheelPolicy {
    /// u2 = u3: the seed's strategy, keeping θ_w − φ constant.
    FollowRod,
    /// u2 = u3 + bias (clamped): turns the wheels relative to the rod at rate `bias`, to
    /// try to steer the rod; used to show what no steering can achieve at a corner.
    Bias(f64),
}

/// The state at t = 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InitialState {
    /// Target position.
    pub target: Vec2,
    /// Rod angle φ (O = T + l·u(φ)).
    pub rod: f64,
    /// Relative angle δ = θ_w − φ of the wheels to the rod.
    pub relative: f64,
}

/// Step size, horizon and tolerances of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimSettings {
    /// Step Δt (default 1e-3 time units).
    pub dt: f64,
    /// Horizon (default 20 time units).
    pub duration: f64,
    /// The target is lost when | |O − T| − l | exceeds this times l (default 1e-6). The
    /// integrator keeps a maintained run about a thousand times below it.
    pub distance_tolerance: f64,
    /// Keep every k-th step in [`Run::trajectory`] (default 1: all).
    pub record_every: usize,
}

impl Default for SimSettings {
    fn default() -> Self {
        SimSettings {
            dt: 1e-3,
            duration: 20.0,
            distance_tolerance: 1e-6,
            record_every: 1,
        }
    }
}

impl SimSettings {
    /// Checks the settings.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `dt`, `duration` or `distance-tolerance` when it is
    /// not a positive finite number, `dt` above `duration`, more than 10⁸ steps, or
    /// `record_every` = 0.
    pub fn validate(&self) -> Result<()> {
        for (name, v) in [
            (Parameter::Dt, self.dt),
            (Parameter::Duration, self.duration),
            (Parameter::DistanceTolerance, self.distance_tolerance),
        ] {
            require_positive(name, v)?;
        }
        if self.dt > self.duration {
            return Err(Error::invalid(
                Parameter::Dt,
                format!("must not exceed the duration {}", self.duration),
                self.dt,
            ));
        }
        if self.duration / self.dt > super::holonomic::MAX_STEPS {
            return Err(super::holonomic::too_many_steps(self.duration, self.dt));
        }
        if self.record_every == 0 {
            return Err(Error::invalid(
                Parameter::RecordEvery,
                "must be at least 1",
                0,
            ));
        }
        Ok(())
    }
}

/// Proposition I's hypotheses at t = 0: (8) α ≤ u1* and (9) β ≤ u2*.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PropositionI {
    /// α at the initial relative angle.
    pub alpha: f64,
    /// β at the initial relative angle.
    pub beta: f64,
    /// u1*.
    pub u1_max: f64,
    /// u2*.
    pub u2_max: f64,
    /// True when both bounds hold: then no target motion breaks the surveillance in free
    /// space.
    pub holds: bool,
}

/// The differential drive's part of a [`crate::simulation::Sample`] (controls are those
/// applied from this instant on).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DriveSample {
    /// Wheel heading θ_w.
    pub wheel: f64,
    /// Target velocity.
    pub target_velocity: Vec2,
    /// Applied linear speed u1.
    pub u1: f64,
    /// Applied turn rate u2.
    pub u2: f64,
}

/// The differential drive's own measurements of a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DriveSummary {
    /// The hypotheses of Proposition I at t = 0.
    pub proposition_i: PropositionI,
    /// Largest | |O − T| − l | over the steps before the end (relative to l).
    pub max_distance_error: f64,
    /// Largest |u1| that equation 15 asked for.
    pub max_required_u1: f64,
    /// Largest |u2| the wheel policy asked for (before clamping).
    pub max_required_u2: f64,
    /// Largest applied |u2| at any evaluation of the closed loop (≤ u2*).
    pub max_u2: f64,
    /// Largest |δ(t) − δ(0)|: zero up to rounding under u2 = u3 while nothing saturates.
    pub max_relative_drift: f64,
    /// First time a control had to be clamped, if ever.
    pub first_saturation: Option<f64>,
}

impl DriveSummary {
    /// Nothing measured yet.
    fn zero(proposition_i: PropositionI) -> Self {
        DriveSummary {
            proposition_i,
            max_distance_error: 0.0,
            max_required_u1: 0.0,
            max_required_u2: 0.0,
            max_u2: 0.0,
            max_relative_drift: 0.0,
            first_saturation: None,
        }
    }
}

/// The record of one run of the differential drive. Its
/// [`max_observer_speed`](Run::max_observer_speed) is the largest |Ȯ| = |u1| at any
/// evaluation of the closed loop (every Runge–Kutta stage of every step): at most u1*, since
/// the controls are clamped. Its [`min_clearance`](Run::min_clearance) is +∞ without
/// obstacles or boundary.
pub type DriveRun = Run<DriveSample, DriveSummary>;

/// Runs the observer with `policy` from `initial` against `motion` in `env`.
///
/// ```
/// use vigil::geometry::Environment;
/// use vigil::nonholonomic::{DiffDrive, Limits};
/// use vigil::plane::Vec2;
/// use vigil::simulation::diffdrive::*;
/// use vigil::simulation::{Outcome, TargetModel};
/// let drive = DiffDrive::new(1.0, 1.0)?;
/// let limits = Limits::new(1.5, 1.5)?;          // α = β = 1/cos 30° ≈ 1.155 at δ = 30°
/// let plane = Environment::new(drive.lss(), None, vec![])?;
/// let start = InitialState { target: Vec2::zeros(), rod: 0.0, relative: 30f64.to_radians() };
/// let settings = SimSettings { duration: 5.0, ..SimSettings::default() };
/// let run = simulate(&drive, &limits, &plane, &start,
///                    &TargetModel::Antagonistic, WheelPolicy::FollowRod, &settings)?;
/// assert!(run.summary.proposition_i.holds);
/// assert_eq!(run.outcome, Outcome::Maintained);
/// assert!(run.summary.max_distance_error < 1e-9);
/// assert!(run.max_observer_speed <= limits.u1_max);
/// # Ok::<(), vigil::Error>(())
/// ```
///
/// # Errors
/// [`Error::InvalidParameter`] for bad settings (also `dt` above Lss/Vt, the problem's own
/// time scale, as Lss/Vo for the holonomic observer: the limit u1* is not the speed the
/// observer runs at), an environment whose rod length is not the model's (`lss`), an initial relative angle at the perpendicular (`relative-deg`), a
/// non-finite initial state, a path faster than Vt or leaving the free space
/// (`target-path`), a random `hold` ≤ 0, a bias that is not finite, or a target model that
/// watches the holonomic observer (`target`).
pub fn simulate(
    drive: &DiffDrive,
    limits: &Limits,
    env: &Environment,
    initial: &InitialState,
    motion: &TargetModel,
    policy: WheelPolicy,
    settings: &SimSettings,
) -> Result<DriveRun> {
    validate(drive, env, initial, motion, policy, settings)?;
    let summary = DriveSummary::zero(proposition_i(drive, limits, initial.relative)?);
    let target = match motion {
        TargetModel::Path(p) => p.position(0.0),
        _ => initial.target,
    };
    let l = drive.lss();
    let o = target + unit(initial.rod) * l;
    if !env.is_free(target, initial.rod) {
        return Ok(Run::lost_at_start(blocked_reason(env, o), summary));
    }
    let observer = Drive {
        limits,
        policy,
        env,
        l,
        distance_tolerance: settings.distance_tolerance,
        delta0: initial.relative,
        o,
        wheel: initial.rod + initial.relative,
        summary,
    };
    let mut target = Target::new(motion, env, drive.vt(), target, TargetSettings::default());
    let clock = Clock::Breakpoints {
        dt: settings.dt,
        duration: settings.duration,
    };
    let clearance = env.clearance(RodConfig::new(target.position(), initial.rod));
    super::run(
        observer,
        &mut target,
        clock,
        settings.record_every,
        clearance,
    )
}

/// The checks of [`simulate`]'s input, in the order their errors are reported.
fn validate(
    drive: &DiffDrive,
    env: &Environment,
    initial: &InitialState,
    motion: &TargetModel,
    policy: WheelPolicy,
    settings: &SimSettings,
) -> Result<()> {
    settings.validate()?;
    super::holonomic::require_step_within(
        settings.dt,
        drive.lss() / drive.vt(),
        "Lss/Vt",
        "the target",
    )?;
    require_finite(Parameter::Target, initial.target.x)?;
    require_finite(Parameter::Target, initial.target.y)?;
    require_finite(Parameter::RodAngleDeg, initial.rod)?;
    require_finite(Parameter::RelativeDeg, initial.relative)?;
    check_not_perpendicular(initial.relative, &BoundSettings::default())?;
    env.require_lss(drive.lss())?;
    if let WheelPolicy::Bias(b) = policy {
        require_finite(Parameter::Bias, b)?;
    }
    motion.validate()?;
    if let TargetModel::Path(p) = motion {
        if p.speed() > drive.vt() * (1.0 + 1e-12) {
            return Err(Error::invalid(
                Parameter::PathSpeed,
                format!("must not exceed vt = {}", drive.vt()),
                p.speed(),
            ));
        }
        for seg in p.segments() {
            let end = seg.position(seg.t_end.min(settings.duration));
            if seg.t_start < settings.duration && !env.segment_is_free(seg.start, end) {
                return Err(Error::invalid(
                    Parameter::TargetPath,
                    "must stay in the free space",
                    format!(
                        "a leg from ({}, {}) to ({}, {})",
                        seg.start.x, seg.start.y, end.x, end.y
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// Proposition I's hypotheses at the initial relative angle.
///
/// # Errors
/// As [`DiffDrive::bounds`].
fn proposition_i(drive: &DiffDrive, limits: &Limits, relative: f64) -> Result<PropositionI> {
    let bounds = drive.bounds(relative)?;
    Ok(PropositionI {
        alpha: bounds.alpha,
        beta: bounds.beta,
        u1_max: limits.u1_max,
        u2_max: limits.u2_max,
        // A relative 1e-12 absorbs the rounding of cos δ (δ = 60° gives α = 2 + 4e-16).
        holds: bounds.alpha <= limits.u1_max * (1.0 + 1e-12)
            && bounds.beta <= limits.u2_max * (1.0 + 1e-12),
    })
}

#[cfg(test)]
mod tests;
