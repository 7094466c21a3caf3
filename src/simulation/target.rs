//! Target models: how the target moves, for every observer.
//!
//! A scripted path, the two random targets and the target's own bookkeeping (its position,
//! its memory between steps) are here; the models that watch one kind of observer are in
//! [`policy`] (`straight`, `greedy`: the holonomic observer's plan) and [`wheels`]
//! (`antagonistic`, `corner`: the differential drive's wheels and limits).

mod policy;
mod wheels;

use std::f64::consts::TAU;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::Step;
use crate::error::{require_finite, Error, Parameter, Result};
use crate::geometry::{Environment, RodConfig};
use crate::nonholonomic::{Corner, Limits};
use crate::path::TargetPath;
use crate::plane::{unit, Vec2};
use crate::strategy::{KernelPolicy, Plan, Policy};

/// How the target moves.
#[derive(Debug, Clone, PartialEq)]
pub enum TargetModel {
    /// Along a known path at its speed (the simulation starts at its first vertex). On the
    /// holonomic observer's uniform steps it moves at its mean velocity over each step; the
    /// differential drive's steps end at the path's corners.
    Path(TargetPath),
    /// Full speed straight at the nearest escape point, then on through it in the escape
    /// direction that defeats the rod (watches the holonomic observer's policy).
    Straight,
    /// One-step lookahead: the velocity that minimises the observer's margin (escape
    /// distance minus distance to the escape point); once the margin is negative, the
    /// straight run that realises it (watches the holonomic observer's policy).
    Greedy,
    /// The kernel adversary: each step the velocity that minimises the observer's best
    /// kernel margin after the step ([`KernelPolicy::best_margin`]) among the greedy
    /// target's headings, standing still, the straight run and full speed toward each
    /// escape point within 2·Lss (watches the holonomic observer and its kernel).
    Kernel,
    /// Full speed along a randomly wandering heading: a random walk of the heading with
    /// standard deviation [`SimulationSettings::random_turn`](super::SimulationSettings)·√h
    /// per step of length h, sliding along what blocks it (`vigil simulate`'s `random`).
    RandomWalk {
        /// Seed of the generator (the same seed gives the same run).
        seed: u64,
    },
    /// Random piecewise-constant velocities with |v| ≤ Vt: heading uniform in [0, 2π) and
    /// speed uniform in [0, Vt], redrawn every `hold` time units; a step that would leave the
    /// free space is replaced by standing still (`vigil diffdrive simulate`'s `random`).
    RandomHold {
        /// Seed of the ChaCha8 stream.
        seed: u64,
        /// Time between velocity changes (> 0).
        hold: f64,
    },
    /// With full knowledge of a differential drive's state, the velocity that needs the
    /// largest fraction of a control limit: along the rod away from the observer when
    /// α/u1* ≥ β/u2*, else so that |u3| = β with the sign that, once u2 saturates, turns δ
    /// towards the perpendicular. When (8) and (9) hold it achieves one of the bounds
    /// exactly and still loses; when either fails it wins. It never leaves the free space
    /// (it stands still instead).
    Antagonistic,
    /// The corner adversary of seed 002 §V ([`Corner`]) against a differential drive: full
    /// speed straight into the corner's vertex and then along the far edge, touching the
    /// obstacle, stopping at the edge's end. Whenever the observer's wheels make
    /// α = Vt/|cos δ| exceed u1* (a wheel policy other than u2 = u3 can turn them there) it
    /// punishes instead: it runs along the rod toward the observer, which needs |u1| = α,
    /// and resumes its route from where it is once α ≤ u1* again.
    Corner(Corner),
}

impl TargetModel {
    /// The name used on the command line.
    pub fn name(&self) -> &'static str {
        match self {
            TargetModel::Path(_) => "path",
            TargetModel::Straight => "straight",
            TargetModel::Greedy => "greedy",
            TargetModel::Kernel => "kernel",
            TargetModel::RandomWalk { .. } | TargetModel::RandomHold { .. } => "random",
            TargetModel::Antagonistic => "antagonistic",
            TargetModel::Corner(_) => "corner",
        }
    }

    /// Checks the model's parameters.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `hold` when it is not a positive finite number.
    pub fn validate(&self) -> Result<()> {
        if let TargetModel::RandomHold { hold, .. } = *self {
            require_finite(Parameter::Hold, hold)?;
            if hold <= 0.0 {
                return Err(Error::invalid(Parameter::Hold, "must be positive", hold));
            }
        }
        Ok(())
    }

    /// The kind of observer the model watches, if it watches one.
    pub(crate) fn watches(&self) -> Option<Watched> {
        match self {
            TargetModel::Straight | TargetModel::Greedy | TargetModel::Kernel => {
                Some(Watched::Policy)
            }
            TargetModel::Antagonistic | TargetModel::Corner(_) => Some(Watched::Wheels),
            _ => None,
        }
    }

    /// Refuses a model that watches another kind of observer than `observer`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `target`.
    pub(crate) fn check(&self, observer: Watched) -> Result<()> {
        match self.watches() {
            Some(w) if w != observer => Err(self.mismatch(observer)),
            _ => Ok(()),
        }
    }

    /// The error of running this model against `observer`, which it does not watch.
    fn mismatch(&self, observer: Watched) -> Error {
        Error::invalid(
            Parameter::Target,
            format!("must be a model for {}", observer.observer()),
            self.name(),
        )
    }
}

/// What the observer-watching target models look at.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Watched {
    /// The holonomic observer's policy and plan.
    Policy,
    /// A differential drive's wheels and control limits.
    Wheels,
}

impl Watched {
    /// The observer, in words.
    fn observer(self) -> &'static str {
        match self {
            Watched::Policy => "the holonomic observer",
            Watched::Wheels => "the differential drive",
        }
    }
}

/// What a target model sees of the observer at the start of a step.
pub(crate) enum Sight<'a> {
    /// The holonomic observer: its policy, its plan and the rod configuration.
    Policy {
        /// The policy.
        policy: &'a Policy<'a>,
        /// Its plan at `config`.
        plan: &'a Plan,
        /// The rod: target position and angle.
        config: RodConfig,
        /// The kernel the kernel adversary descends, if at hand (the policy's unless
        /// another was given: [`super::Kernels`]).
        kernel: Option<&'a KernelPolicy<'a>>,
    },
    /// A differential drive.
    Wheels(Wheels<'a>),
}

/// A differential drive as its adversaries see it.
pub(crate) struct Wheels<'a> {
    /// Observer position.
    pub observer: Vec2,
    /// Wheel heading θ_w.
    pub wheel: f64,
    /// Control limits.
    pub limits: &'a Limits,
}

/// The models' search settings (the holonomic observer's
/// [`SimulationSettings`](super::SimulationSettings) sets them).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct TargetSettings {
    /// Headings the greedy and straight targets consider (default 16).
    pub headings: usize,
    /// Standard deviation of the random walk's heading change per √time (default 1.5).
    pub random_turn: f64,
}

impl Default for TargetSettings {
    fn default() -> Self {
        TargetSettings {
            headings: 16,
            random_turn: 1.5,
        }
    }
}

/// What a target model remembers between steps.
#[derive(Debug, Clone)]
struct Memory {
    /// The random walk's heading.
    heading: Option<f64>,
    /// The straight target's escape direction, once chosen.
    escape: Option<f64>,
    /// The random targets' stream (seeded from the model's seed, 0 for the others).
    rng: ChaCha8Rng,
    /// The random-hold target's current velocity.
    held: Vec2,
    /// The time of the random-hold target's next draw.
    next_draw: f64,
    /// The corner adversary's progress.
    leg: wheels::Leg,
    /// Where the corner adversary lands at the end of this step, if it does.
    lands: Option<Vec2>,
}

/// A target in motion: its model, where it is, what it remembers.
pub(crate) struct Target<'m> {
    model: &'m TargetModel,
    env: &'m Environment,
    vt: f64,
    settings: TargetSettings,
    position: Vec2,
    memory: Memory,
}

impl<'m> Target<'m> {
    /// `model` at `position` in `env`, at speed at most `vt`.
    pub fn new(
        model: &'m TargetModel,
        env: &'m Environment,
        vt: f64,
        position: Vec2,
        settings: TargetSettings,
    ) -> Self {
        let seed = match model {
            TargetModel::RandomWalk { seed } | TargetModel::RandomHold { seed, .. } => *seed,
            _ => 0,
        };
        Target {
            model,
            env,
            vt,
            settings,
            position,
            memory: Memory {
                heading: None,
                escape: None,
                rng: ChaCha8Rng::seed_from_u64(seed),
                held: Vec2::zeros(),
                next_draw: 0.0,
                leg: wheels::Leg::ToVertex,
                lands: None,
            },
        }
    }

    /// The model.
    pub fn model(&self) -> &TargetModel {
        self.model
    }

    /// Where the target is.
    pub fn position(&self) -> Vec2 {
        self.position
    }

    /// The target's velocity over `step`, seeing `sight`; the model may end the step early
    /// (at a breakpoint of its velocity) and move the target onto a goal within the step's
    /// tolerance.
    ///
    /// # Errors
    /// As the policy, for the models that watch it; [`Error::InvalidParameter`] (`target`)
    /// for a model that watches another kind of observer.
    pub fn velocity(&mut self, sight: &Sight<'_>, step: &mut Step) -> Result<Vec2> {
        self.memory.lands = None;
        let (env, vt, p, h) = (self.env, self.vt, self.position, step.h);
        let headings = self.settings.headings;
        Ok(match (self.model, sight) {
            (TargetModel::Path(path), _) => path_velocity(path, step),
            (TargetModel::RandomWalk { .. }, _) => self.random_walk(h),
            (TargetModel::RandomHold { hold, .. }, _) => self.random_hold(*hold, step),
            (TargetModel::Straight, Sight::Policy { policy, config, .. }) => {
                policy::straight(&mut self.memory.escape, policy, *config, vt, h, headings)?
            }
            (
                TargetModel::Greedy,
                Sight::Policy {
                    policy,
                    plan,
                    config,
                    ..
                },
            ) => {
                // The straight run is a candidate, preferred on ties: greedy never does less.
                let v_straight =
                    policy::straight(&mut self.memory.escape, policy, *config, vt, h, headings)?;
                policy::greedy(policy, plan, *config, vt, h, headings, v_straight)?
            }
            (
                TargetModel::Kernel,
                Sight::Policy {
                    policy,
                    config,
                    kernel: Some(kernel),
                    ..
                },
            ) => {
                let v_straight =
                    policy::straight(&mut self.memory.escape, policy, *config, vt, h, headings)?;
                policy::kernel(policy, kernel, *config, vt, h, headings, v_straight)
            }
            (TargetModel::Antagonistic, Sight::Wheels(w)) => {
                stay_free(env, p, wheels::antagonist(vt, w, p), h)
            }
            (TargetModel::Corner(corner), Sight::Wheels(w)) => {
                let run = wheels::CornerRun {
                    corner,
                    leg: &mut self.memory.leg,
                    lands: &mut self.memory.lands,
                    position: &mut self.position,
                };
                wheels::corner(run, env, vt, w, step)
            }
            (model, Sight::Policy { .. }) => return Err(model.mismatch(Watched::Policy)),
            (model, Sight::Wheels(_)) => return Err(model.mismatch(Watched::Wheels)),
        })
    }

    /// Where the target is at the end of `step` at velocity `v`.
    pub fn end(&self, v: Vec2, step: &Step) -> Vec2 {
        match (self.model, self.memory.lands) {
            (TargetModel::Path(path), _) if step.breakpoints => path.position(step.end()),
            (_, Some(goal)) => goal,
            _ => self.position + v * step.h,
        }
    }

    /// Moves the target to `to`, the end of the step made.
    pub fn arrive(&mut self, to: Vec2) {
        self.position = to;
        if self.memory.lands.take().is_some() {
            self.memory.leg = self.memory.leg.next();
        }
    }

    /// The random walk's velocity over a step of length `h`.
    fn random_walk(&mut self, h: f64) -> Vec2 {
        let rng = &mut self.memory.rng;
        let heading = match self.memory.heading {
            None => TAU * rng.gen::<f64>(),
            Some(a) => a + self.settings.random_turn * h.sqrt() * gaussian(rng),
        };
        let v = clamp(self.env, self.position, unit(heading) * self.vt, h);
        // Turn away from what blocked it.
        self.memory.heading = Some(if v.norm() > 0.0 {
            v.y.atan2(v.x)
        } else {
            heading + 0.5 * TAU
        });
        v
    }

    /// The random-hold target's velocity over `step`, redrawn every `hold`.
    fn random_hold(&mut self, hold: f64, step: &mut Step) -> Vec2 {
        let m = &mut self.memory;
        let t = step.t;
        if t >= m.next_draw - step.tolerance {
            let heading = m.rng.gen_range(0.0..TAU);
            let speed = m.rng.gen_range(0.0..=self.vt);
            m.held = unit(heading) * speed;
            m.next_draw += hold;
        }
        step.end_at(m.next_draw - t);
        stay_free(self.env, self.position, m.held, step.h)
    }
}

/// A scripted path's velocity over `step`: on a clock with breakpoints the leg's velocity,
/// the step ending at the leg's end (a corner within the tolerance of the step's start
/// belongs to the next leg); on a uniform clock the mean velocity over the step.
fn path_velocity(path: &TargetPath, step: &mut Step) -> Vec2 {
    let t = step.t;
    if !step.breakpoints {
        return (path.position(t + step.h) - path.position(t)) / step.h;
    }
    let segments = path.segments();
    let mut i = path.segment_index(t);
    if segments[i].t_end - t <= step.tolerance && i + 1 < segments.len() {
        i += 1;
    }
    let seg = segments[i];
    step.end_at(seg.t_end - t);
    seg.velocity
}

/// A standard normal deviate (Box–Muller).
fn gaussian(rng: &mut ChaCha8Rng) -> f64 {
    let u1: f64 = rng.gen::<f64>().max(f64::MIN_POSITIVE);
    let u2: f64 = rng.gen();
    (-2.0 * u1.ln()).sqrt() * (TAU * u2).cos()
}

/// Keeps the target in the free space: `v` if the step p → p + v·dt stays in it, else the
/// velocity turned by the smallest angle (±5°, ±10°, … ±90°, speed reduced by the cosine,
/// i.e. sliding along what blocks it), else standing still.
fn clamp(env: &Environment, p: Vec2, v: Vec2, dt: f64) -> Vec2 {
    if v.norm() == 0.0
        || env.point_clearance(p) > v.norm() * dt * (1.0 + 1e-9)
        || env.segment_is_free(p, p + v * dt)
    {
        return v;
    }
    let h = v.y.atan2(v.x);
    for k in 1..=18 {
        let a = (5.0 * k as f64).to_radians();
        for s in [1.0, -1.0] {
            let w = unit(h + s * a) * (v.norm() * a.cos());
            if env.segment_is_free(p, p + w * dt) {
                return w;
            }
        }
    }
    Vec2::zeros()
}

/// `v` unless the step of length `h` from `p` would leave the free space, else rest.
fn stay_free(env: &Environment, p: Vec2, v: Vec2, h: f64) -> Vec2 {
    if env.edge_count() > 0 && !env.segment_is_free(p, p + v * h) {
        Vec2::zeros()
    } else {
        v
    }
}
