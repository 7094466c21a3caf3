//! The holonomic observer plugged into the simulator: [`crate::strategy::Policy`] decides
//! each step's rod rate (see the module docs of [`crate::simulation`]).

use serde::Serialize;

use super::target::{Target, TargetSettings};
use super::{
    Clock, Observer, Outcome, Run, Sight, Step, StepEnd, StepResult, TargetModel, Watched,
};
use crate::error::{Error, Parameter, Result};
use crate::geometry::{Environment, PointLocation, RodConfig};
use crate::plane::{unit, Vec2};
use crate::strategy::{KernelPolicy, MotionKind, Plan, Policy};

/// Settings of a simulation, with documented defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulationSettings {
    /// Time step (default 1e-3).
    pub dt: f64,
    /// Simulated duration (default 60).
    pub duration: f64,
    /// Headings the greedy and straight targets consider (default 16).
    pub headings: usize,
    /// Standard deviation of the random target's heading change per √time (default 1.5
    /// rad/√s).
    pub random_turn: f64,
    /// Keep every k-th step in the trajectory (default 1: all of them).
    pub record_every: usize,
}

impl Default for SimulationSettings {
    fn default() -> Self {
        let target = TargetSettings::default();
        SimulationSettings {
            dt: 1e-3,
            duration: 60.0,
            headings: target.headings,
            random_turn: target.random_turn,
            record_every: 1,
        }
    }
}

impl SimulationSettings {
    /// Checks the settings.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `dt` (also when a positive duration is shorter than
    /// one step), `duration`, `headings` or `record-every`.
    pub fn validate(&self) -> Result<()> {
        crate::error::require_finite(Parameter::Dt, self.dt)?;
        crate::error::require_finite(Parameter::Duration, self.duration)?;
        if self.dt <= 0.0 {
            return Err(Error::invalid(Parameter::Dt, "must be positive", self.dt));
        }
        if self.duration < 0.0 {
            return Err(Error::invalid(
                Parameter::Duration,
                "must not be negative",
                self.duration,
            ));
        }
        if self.duration > 0.0 && self.dt > self.duration {
            return Err(Error::invalid(
                Parameter::Dt,
                format!("must not exceed the duration {}", self.duration),
                self.dt,
            ));
        }
        if self.duration / self.dt > MAX_STEPS {
            return Err(too_many_steps(self.duration, self.dt));
        }
        if !(self.random_turn.is_finite() && self.random_turn >= 0.0) {
            return Err(Error::invalid(
                Parameter::RandomTurn,
                "must be a non-negative number",
                self.random_turn,
            ));
        }
        if self.headings < 4 || self.headings > 4096 {
            return Err(Error::invalid(
                Parameter::Headings,
                "must be between 4 and 4096",
                self.headings,
            ));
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

impl SimulationSettings {
    /// Checks the settings ([`validate`](Self::validate)) and the time step against the
    /// problem's own time scale Lss/Vo, so that the rule does not depend on the units: a
    /// step may move the observer at most one rod length (dt ≤ Lss/Vo).
    ///
    /// # Errors
    /// As [`validate`](Self::validate); [`Error::InvalidParameter`] naming `dt` when it
    /// exceeds Lss/Vo (the message gives that bound).
    pub fn validate_for(&self, k: &crate::bounds::Kinematics) -> Result<()> {
        self.validate()?;
        require_step_within(self.dt, k.lss() / k.vo(), "Lss/Vo", "the observer")
    }
}

/// The time-step rule of every simulator: `dt` at most the problem's own time scale
/// `most` (`name`, e.g. Lss/Vo), so that the rule does not depend on the units — a step
/// moves `mover` at most one rod length.
///
/// # Errors
/// [`Error::InvalidParameter`] naming `dt` when it exceeds `most` (the message gives the
/// bound).
pub(crate) fn require_step_within(dt: f64, most: f64, name: &str, mover: &str) -> Result<()> {
    if dt > most {
        return Err(Error::invalid(
            Parameter::Dt,
            format!(
                "must be at most {name} = {most} (a step moves {mover} at most one rod length)"
            ),
            dt,
        ));
    }
    Ok(())
}

/// The most steps a run may take (10⁸).
pub const MAX_STEPS: f64 = 1e8;

/// The error of a time step that gives more than [`MAX_STEPS`] steps over `duration`: it
/// says how many, and the least step that fits.
pub(crate) fn too_many_steps(duration: f64, dt: f64) -> Error {
    Error::invalid(
        Parameter::Dt,
        format!(
            "gives {:.3e} steps over the duration {duration}, more than the limit of 1e8; the step must be at least {:e}",
            duration / dt,
            duration / MAX_STEPS
        ),
        dt,
    )
}

/// The holonomic observer's part of a [`Sample`](super::Sample).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PolicySample {
    /// The motion used in the step that starts here.
    pub motion: MotionKind,
    /// The rod rate ω the policy reported for that step (`Decision::omega`; 0 for the final
    /// sample of a run). Not in the outputs: it lets a test integrate the policy's rates
    /// independently of the simulator's bookkeeping.
    #[serde(skip)]
    pub rate: f64,
    /// The target's velocity during that step (0 for the final sample). Not in the outputs.
    #[serde(skip)]
    pub target_velocity: Vec2,
}

/// The holonomic observer's own measurements of a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PolicySummary {
    /// Largest | |O − T| − Lss | with O advanced by its own displacements.
    pub max_distance_error: f64,
    /// Steps per motion kind, in [`MotionKind::ALL`] order.
    pub motion_counts: Vec<(MotionKind, usize)>,
    /// The rod was free at the end of every completed step (checked along the step).
    pub rod_free: bool,
}

/// The result of a simulation of the holonomic observer.
pub type PolicyRun = Run<PolicySample, PolicySummary>;

/// Runs `policy` against `target` from `start`.
///
/// # Errors
/// [`Error::InvalidParameter`] for bad settings, a start outside the free space
/// (`target` position), a rod that is not free at the start (`rod-angle-deg`), or a target
/// model that watches a differential drive (`target`); as the policy otherwise.
pub fn simulate(
    policy: &Policy,
    target: &TargetModel,
    start: RodConfig,
    settings: &SimulationSettings,
) -> Result<PolicyRun> {
    simulate_with(policy, None, Driver::Seed, target, start, settings)
}

/// Which policy decides the holonomic observer's steps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Driver {
    /// The seed's [`Policy`].
    Seed,
    /// The [`KernelPolicy`].
    Kernel,
}

/// Runs the observer against `target` from `start`: `driver` decides every step, `policy`
/// or `kernel`; the targets that read the observer's plan read `policy`'s, the kernel
/// adversary reads `kernel`.
///
/// # Errors
/// As [`simulate`]; [`Error::InvalidParameter`] (`kernel`) when the kernel policy's speeds
/// are not `policy`'s, or the driver or the target needs a kernel and none is given.
pub fn simulate_with(
    policy: &Policy,
    kernel: Option<&KernelPolicy>,
    driver: Driver,
    target: &TargetModel,
    start: RodConfig,
    settings: &SimulationSettings,
) -> Result<PolicyRun> {
    let kernels = Kernels {
        policy: kernel,
        adversary: kernel,
    };
    simulate_against(policy, kernels, driver, target, start, settings)
}

/// The kernels of a run: the one the kernel policy climbs and the one the kernel adversary
/// descends (the same one unless the adversary is given another, e.g. the plain kernel
/// `hug` = 0 against a policy on the robust one).
#[derive(Debug, Clone, Copy, Default)]
pub struct Kernels<'a, 'p> {
    /// The kernel policy's (read by [`Driver::Kernel`]).
    pub policy: Option<&'a KernelPolicy<'p>>,
    /// The kernel adversary's (read by [`TargetModel::Kernel`]).
    pub adversary: Option<&'a KernelPolicy<'p>>,
}

/// [`simulate_with`] with the kernel adversary descending `kernels.adversary`, which may
/// differ from the kernel policy's `kernels.policy`.
///
/// # Errors
/// As [`simulate`]; [`Error::InvalidParameter`] (`kernel`) when a kernel's speeds are not
/// `policy`'s, or the driver needs a kernel policy or the target a kernel and none is given.
pub fn simulate_against(
    policy: &Policy,
    kernels: Kernels,
    driver: Driver,
    target: &TargetModel,
    start: RodConfig,
    settings: &SimulationSettings,
) -> Result<PolicyRun> {
    let missing = (driver == Driver::Kernel && kernels.policy.is_none())
        || (*target == TargetModel::Kernel && kernels.adversary.is_none());
    if missing {
        return Err(Error::invalid(
            Parameter::Kernel,
            "must be given for the kernel policy and the kernel adversary",
            "none",
        ));
    }
    for k in kernels.policy.iter().chain(&kernels.adversary) {
        let (a, b) = (k.kinematics(), policy.kinematics());
        if (a.vt(), a.vo(), a.lss()) != (b.vt(), b.vo(), b.lss()) {
            return Err(Error::invalid(
                Parameter::Kernel,
                "must be computed for the policy's speeds",
                format!("vt = {}, vo = {}", a.vt(), a.vo()),
            ));
        }
    }
    settings.validate_for(policy.kinematics())?;
    target.validate()?;
    let env = policy.environment();
    if env.locate(start.target) == PointLocation::Forbidden {
        return Err(Error::invalid(
            Parameter::Start,
            "must lie in the free space",
            format!("({}, {})", start.target.x, start.target.y),
        ));
    }
    if !env.is_free(start.target, start.phi) {
        return Err(Error::invalid(
            Parameter::RodAngleDeg,
            "must give a free rod at the start",
            format!("{}°", start.phi.to_degrees()),
        ));
    }
    let lss = policy.kinematics().lss();
    let vt = policy.kinematics().vt();
    let search = TargetSettings {
        headings: settings.headings,
        random_turn: settings.random_turn,
    };
    let model = target;
    let mut target = Target::new(model, env, vt, start.target, search);
    let observer = Holonomic {
        policy,
        kernel: kernels.policy,
        adversary: kernels.adversary,
        driver,
        plans: driver == Driver::Seed || matches!(model, TargetModel::Greedy),
        phi: start.phi,
        position: start.observer(lss),
        plan: None,
        summary: PolicySummary {
            max_distance_error: 0.0,
            motion_counts: MotionKind::ALL.iter().map(|&k| (k, 0)).collect(),
            rod_free: true,
        },
    };
    let clock = Clock::Uniform {
        dt: settings.dt,
        steps: (settings.duration / settings.dt).round() as usize,
    };
    super::run(
        observer,
        &mut target,
        clock,
        settings.record_every,
        env.clearance(start),
    )
}

/// The holonomic observer in a run: the policy, the rod angle and the observer's position
/// advanced by its own displacements.
struct Holonomic<'a, 'p> {
    policy: &'a Policy<'p>,
    /// The kernel policy, if at hand.
    kernel: Option<&'a KernelPolicy<'p>>,
    /// The kernel the kernel adversary descends, if at hand.
    adversary: Option<&'a KernelPolicy<'p>>,
    /// Who decides the steps.
    driver: Driver,
    /// Whether anyone reads `policy`'s plan: its policy, or the greedy target.
    plans: bool,
    /// The rod angle φ.
    phi: f64,
    /// The observer's position, advanced by its own displacements.
    position: Vec2,
    /// The plan at the current step's start, made for the target's sight.
    plan: Option<Plan>,
    summary: PolicySummary,
}

impl Observer for Holonomic<'_, '_> {
    const WATCHED: Watched = Watched::Policy;
    type Sample = PolicySample;
    type Summary = PolicySummary;

    fn pose(&self, _target: Vec2) -> (Vec2, f64) {
        (self.position, self.phi)
    }

    fn sight(&mut self, target: Vec2) -> Result<Sight<'_>> {
        let config = RodConfig::new(target, self.phi);
        let plan = self.plan.insert(match self.plans {
            true => self.policy.plan(config)?,
            false => Plan::Reactive,
        });
        Ok(Sight::Policy {
            policy: self.policy,
            plan,
            config,
            kernel: self.adversary,
        })
    }

    fn step(
        &mut self,
        from: Vec2,
        _to: Vec2,
        v: Vec2,
        step: &Step,
    ) -> Result<StepResult<PolicySample>> {
        let config = RodConfig::new(from, self.phi);
        // The plan made for the target's sight at this step's start.
        let plan = match self.plan.take() {
            Some(plan) => plan,
            None => self.policy.plan(config)?,
        };
        let d = match (self.driver, self.kernel) {
            (Driver::Kernel, Some(k)) => k.decide(config, v, step.h)?,
            _ => self.policy.step(&plan, config, v, step.h)?,
        };
        let sample = PolicySample {
            motion: d.motion,
            rate: d.omega,
            target_velocity: v,
        };
        let next = match d.next {
            Ok(next) => next,
            Err(reason) => {
                return Ok(StepResult {
                    sample,
                    end: StepEnd::Refused(reason),
                })
            }
        };
        let s = &mut self.summary;
        if let Some(c) = s.motion_counts.iter_mut().find(|c| c.0 == d.motion) {
            c.1 += 1;
        }
        let env = self.policy.environment();
        let lss = self.policy.kinematics().lss();
        self.position += v * step.h + (unit(next.phi) - unit(self.phi)) * lss;
        s.max_distance_error = s
            .max_distance_error
            .max(((self.position - next.target).norm() - lss).abs());
        s.rod_free &= env.is_free(next.target, next.phi);
        self.phi = next.phi;
        Ok(StepResult {
            sample,
            end: StepEnd::Kept {
                max_speed: d.max_speed,
                clearance: Some(env.clearance(next)),
            },
        })
    }

    fn last_sample(
        &self,
        _target: Vec2,
        _last_velocity: Option<Vec2>,
        outcome: &Outcome,
        last_recorded: Option<&PolicySample>,
    ) -> Option<PolicySample> {
        // A maintained run ends with its final state, in the motion last recorded.
        (*outcome == Outcome::Maintained).then(|| PolicySample {
            motion: last_recorded.map_or(MotionKind::Reactive, |s| s.motion),
            rate: 0.0,
            target_velocity: Vec2::zeros(),
        })
    }

    fn summary(self) -> PolicySummary {
        self.summary
    }
}

/// A configuration to start from when the caller gives none (a problem file's `[initial]`):
/// the target's position and, if known, the rod angle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Initial {
    /// Target position (in the free space).
    pub target: Vec2,
    /// Rod angle φ in radians (a free rod), if given.
    pub rod_angle: Option<f64>,
}

/// The start of a run in `env`: the target at `path_start` (a scripted path's first
/// vertex), else at `start`, else at the `initial` target, else at [`default_start`]; the
/// rod at `rod_angle` (radians), else at the `initial` angle when the target starts there,
/// else in the middle of the widest free arc at the target.
///
/// # Errors
/// [`Error::InvalidParameter`] (`start`) when `start` contradicts `path_start`, when no rod
/// fits at the target's position, or when nothing gives a start and no rod fits anywhere.
pub fn resolve_start(
    env: &Environment,
    initial: Option<Initial>,
    path_start: Option<Vec2>,
    start: Option<Vec2>,
    rod_angle: Option<f64>,
) -> Result<RodConfig> {
    let target = match (path_start, start, initial) {
        (Some(p), Some(s), _) if (p - s).norm() > 1e-12 => {
            return Err(Error::invalid(
                Parameter::Start,
                "must be the target path's first vertex (or be left out)",
                format!("{},{}", s.x, s.y),
            ))
        }
        (Some(p), _, _) => p,
        (None, Some(s), _) => s,
        (None, None, Some(init)) => init.target,
        (None, None, None) => match default_start(env) {
            Some(c) => c.target,
            None => {
                return Err(Error::invalid(
                    Parameter::Start,
                    "must be given: the problem has no [initial] and no rod fits anywhere",
                    "none",
                ))
            }
        },
    };
    let phi = match (rod_angle, initial.and_then(|i| i.rod_angle)) {
        (Some(phi), _) => phi,
        (None, Some(phi)) if initial.is_some_and(|i| (i.target - target).norm() <= 1e-12) => phi,
        _ => {
            let arcs = env.free_arcs(target);
            let Some(widest) = arcs
                .arcs()
                .iter()
                .max_by(|x, y| x.len().total_cmp(&y.len()))
            else {
                return Err(Error::invalid(
                    Parameter::Start,
                    "must be a target position where a rod fits",
                    format!("{},{}", target.x, target.y),
                ));
            };
            0.5 * (widest.start() + widest.end())
        }
    };
    Ok(RodConfig::new(target, phi))
}

/// A start for problems that give none: on a 41 × 41 grid over the workspace's bounding box
/// (obstacles grown by Lss in the open plane), the target position with the most free rod
/// angles (ties: nearest the box's centre, then grid order), the rod in the middle of the
/// widest free arc there. `None` when no grid point has a free rod.
pub fn default_start(env: &Environment) -> Option<RodConfig> {
    const N: usize = 41;
    let (lo, hi) = env.bounding_box(env.lss());
    let centre = (lo + hi) * 0.5;
    let mut best: Option<(f64, f64, RodConfig)> = None;
    for i in 0..N {
        for j in 0..N {
            let p = Vec2::new(
                lo.x + (hi.x - lo.x) * (i as f64 + 0.5) / N as f64,
                lo.y + (hi.y - lo.y) * (j as f64 + 0.5) / N as f64,
            );
            let arcs = env.free_arcs(p);
            let Some(widest) = arcs
                .arcs()
                .iter()
                .max_by(|a, b| a.len().total_cmp(&b.len()))
            else {
                continue;
            };
            let total: f64 = arcs.arcs().iter().map(|a| a.len()).sum();
            let dist = (p - centre).norm();
            let better = best.as_ref().is_none_or(|(t, d, _)| {
                total > t + 1e-12 || ((total - t).abs() <= 1e-12 && dist < d - 1e-12)
            });
            if better {
                best = Some((
                    total,
                    dist,
                    RodConfig::new(p, 0.5 * (widest.start() + widest.end())),
                ));
            }
        }
    }
    best.map(|b| b.2)
}

impl PolicyRun {
    /// Steps that used `kind`.
    pub fn count(&self, kind: MotionKind) -> usize {
        self.summary
            .motion_counts
            .iter()
            .find(|c| c.0 == kind)
            .map_or(0, |c| c.1)
    }
}
