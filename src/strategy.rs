//! The observer's online policy ([Seed-holonomic] §V, docs/design.md §5): reactive,
//! rotational and compliant motion.
//!
//! Each control step of length dt the policy sees the target's position T and velocity v and
//! the rod angle φ, and chooses the rod rate ω; the observer's velocity is then
//! v + Lss·ω·u⊥(φ) and it stays at O = T + Lss·u(φ).
//!
//! * **Reactive motion** (ω = 0, the observer copies the target's velocity) while the target
//!   is farther than the escape distance L from every escape point. L is the exact
//!   straight-line escape distance of the engine ([`crate::bounds::Kinematics::exact`]) for a
//!   target running straight at the point, to the point's safe arc
//!   ([`crate::decomposition::assess_with`], the second condition).
//! * **Rotational motion** once the target is within L of an escape point: the maximal rate
//!   in the faster sense toward the safe arc, holding it once reached. The rate is the largest
//!   that keeps the observer's speed ≤ Vo *throughout* the step: with s = ±1 the sense,
//!   |v + Lss ω u⊥(ψ)|² = |v|² + Lss²ω² + 2 Lss |ω| s v·u⊥(ψ) for ψ between φ and φ + ω dt,
//!   and s v·u⊥(ψ) = |v| cos(ψ − c) has a closed-form maximum over that interval, so the rate
//!   is the fixed point of |ω| = (√(b² + Vo² − |v|²) − b)/Lss with b that maximum.
//! * **Compliant motion** when the chosen motion would make the rod leave the free space
//!   (checked along the step by [`crate::geometry::Environment::sweep`]): the rod takes the
//!   free angle at the target's next position closest to the one it wanted, within the rates
//!   the speed bound allows — the minimal rotation that keeps the rod free, which is the
//!   seed's compliant motion: at an arc end labelled with a vertex the rod pivots on that
//!   vertex (the observer keeps the target's velocity along the rod and −(Lss − l)/l times its
//!   perpendicular component), at an end labelled with an edge the observer slides along it.
//! * **No determinable motion** (Proposition 3) when two escape points within their escape
//!   distances need incompatible rotations; the policy then serves the nearest and says so.
//!
//! When no free angle is reachable the step fails and the policy names why: the rod would be
//! cut by an obstacle ([`EscapeReason::Occluded`]), the observer would enter one
//! ([`EscapeReason::Collision`]), no rod of length Lss fits at all
//! ([`EscapeReason::Distance`]), or keeping it free would need more than Vo
//! ([`EscapeReason::Speed`]).

//!
//! ```
//! use vigil::bounds::Kinematics;
//! use vigil::geometry::{Environment, RodConfig};
//! use vigil::plane::Vec2;
//! use vigil::strategy::{MotionKind, Policy};
//!
//! // A square pillar in the open plane (the seed's convex corners), Vt = 1, Vo = 2, Lss = 1.
//! let pillar = [(0.0, 0.0), (4.0, 0.0), (4.0, 4.0), (0.0, 4.0)].map(|(x, y)| Vec2::new(x, y));
//! let env = Environment::new(1.0, None, vec![pillar.to_vec()])?;
//! let policy = Policy::new(&env, Kinematics::new(1.0, 2.0, 1.0)?, &[])?;
//! let v = Vec2::new(0.0, -1.0); // the target runs down, at full speed
//! let dt = 1e-3;
//! // Far from every corner: reactive motion, the observer copies the target's velocity.
//! let far = policy.decide(RodConfig::new(Vec2::new(10.0, 10.0), 0.0), v, dt)?;
//! assert_eq!(far.motion, MotionKind::Reactive);
//! assert_eq!(far.observer_velocity, v);
//! // Beside the corner (4, 0) with the rod along the wall, pointing up: within the escape
//! // distance, so the rod turns, and never faster than Vo allows.
//! let near = policy.decide(RodConfig::new(Vec2::new(4.3, 0.6), 90f64.to_radians()), v, dt)?;
//! assert_ne!(near.motion, MotionKind::Reactive);
//! assert!(near.max_speed <= 2.0 * (1.0 + 1e-9));
//! # Ok::<(), vigil::Error>(())
//! ```

use std::f64::consts::{PI, TAU};

use serde::Serialize;

use crate::bounds::Kinematics;
use crate::decomposition::{
    assess_with, fastest_rotation, ConditionSettings, DeclaredEscape, Decomposition, EscapePoint,
    Motion as Assessed,
};
use crate::error::{Error, Parameter, Result};
use crate::geometry::{Contact, Environment, FreeArc, PointLocation, RodConfig, SweepOutcome};
use crate::plane::Sense;
use crate::plane::{unit, unit_perp, Vec2};

mod kernel;

pub use kernel::{KernelPolicy, KernelPolicySettings, TIE as KERNEL_TIE};

/// Settings of the policy, with documented defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct StrategySettings {
    /// Relative safety margin kept below Vo by the rotation rate (default 1e-12), so that
    /// rounding cannot push the observer's speed over Vo.
    pub speed_margin: f64,
    /// Two rod angles closer than this (radians) are the same (default 1e-9): the rod is at a
    /// free arc's end, in contact.
    pub contact_tolerance: f64,
    /// Compliance: rotations (radians) by which an angle on a free arc's end is moved into
    /// the arc when the sweep to the end itself is not free, in the order tried (default
    /// 1e-6, 1e-5, 1e-4, 1e-3; always clipped to what the step can reach).
    pub compliance_backoff: Vec<f64>,
}

impl Default for StrategySettings {
    fn default() -> Self {
        StrategySettings {
            speed_margin: 1e-12,
            contact_tolerance: 1e-9,
            compliance_backoff: vec![1e-6, 1e-5, 1e-4, 1e-3],
        }
    }
}

/// The motion the policy chose for a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum MotionKind {
    /// Copy the target's velocity (ω = 0).
    Reactive,
    /// Turn at the maximal rate toward an escape point's safe arc.
    Rotational,
    /// Compliant: the rod pivots on an obstacle vertex.
    PivotVertex,
    /// Compliant: the observer slides along an obstacle edge.
    SlideEdge,
    /// Two threatened escape points need incompatible rotations (Proposition 3); the nearest
    /// is served.
    NoDeterminable,
}

impl MotionKind {
    /// Every kind, in report order.
    pub const ALL: [MotionKind; 5] = [
        MotionKind::Reactive,
        MotionKind::Rotational,
        MotionKind::PivotVertex,
        MotionKind::SlideEdge,
        MotionKind::NoDeterminable,
    ];

    /// Kebab-case name, as in the JSON and CSV output.
    pub fn name(self) -> &'static str {
        match self {
            MotionKind::Reactive => "reactive",
            MotionKind::Rotational => "rotational",
            MotionKind::PivotVertex => "pivot-vertex",
            MotionKind::SlideEdge => "slide-edge",
            MotionKind::NoDeterminable => "no-determinable",
        }
    }
}

/// Why the observer loses the target: the policy's reasons for a step it cannot make, and
/// the simulator's for every observer (it re-exports this as `simulation::EscapeReason`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum EscapeReason {
    /// An obstacle cuts the rod: the target is hidden.
    Occluded,
    /// The observer would enter an obstacle (or leave the boundary).
    Collision,
    /// The fixed distance cannot be kept: for the holonomic observer no rod of length Lss
    /// fits at the target's position; for the differential drive | |O − T| − l | left its
    /// tolerance (the observer could not follow).
    Distance,
    /// Keeping the rod free would need an observer speed above Vo (holonomic observer).
    Speed,
}

impl EscapeReason {
    /// Lower-case name, as in the JSON output.
    pub fn name(self) -> &'static str {
        match self {
            EscapeReason::Occluded => "occluded",
            EscapeReason::Collision => "collision",
            EscapeReason::Distance => "distance",
            EscapeReason::Speed => "speed",
        }
    }
}

/// The policy's answer for one step.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Decision {
    /// The motion chosen.
    pub motion: MotionKind,
    /// Why, in words.
    pub why: String,
    /// Rod rate ω over the step (rad per time unit).
    pub omega: f64,
    /// The observer's velocity at the start of the step, v + Lss·ω·u⊥(φ).
    pub observer_velocity: Vec2,
    /// The largest observer speed during the step (exact for a constant rate).
    pub max_speed: f64,
    /// The escape point that drives a rotation, if any.
    pub escape_point: Option<usize>,
    /// The rod configuration at the end of the step, or why none is possible.
    pub next: std::result::Result<RodConfig, EscapeReason>,
}

/// What the observer wants at a rod configuration (from the second and third conditions).
#[derive(Debug, Clone, PartialEq)]
pub enum Plan {
    /// No escape point within its escape distance.
    Reactive,
    /// Turn toward an escape point's safe arc.
    Rotate {
        /// The escape point served.
        escape_point: usize,
        /// Sense of rotation.
        sense: Sense,
        /// The safe arc to reach (absolute rod angles).
        goal: FreeArc,
        /// Already closer than the escape distance: a straight run wins.
        late: bool,
    },
    /// Proposition 3: incompatible rotations; the nearest point is served if it can be.
    NoDeterminable {
        /// The threatened escape points.
        escape_points: Vec<usize>,
        /// Why they are incompatible.
        reason: String,
        /// The nearest of them.
        nearest: usize,
        /// Its rotation (sense and goal), if it has a safe arc.
        serve: Option<(Sense, FreeArc)>,
    },
}

/// The observer's policy in one workspace at one pair of speeds.
#[derive(Debug, Clone)]
pub struct Policy<'a> {
    env: &'a Environment,
    kinematics: Kinematics,
    decomposition: Decomposition,
    points: Vec<EscapePoint>,
    settings: StrategySettings,
    conditions: ConditionSettings,
    obstacle_trigger: Option<std::sync::Arc<crate::obstacle::Trigger>>,
}

impl<'a> Policy<'a> {
    /// The policy in `env` at `kinematics` (whose Lss is the environment's) with default
    /// settings: decomposes the workspace (default
    /// [`crate::decomposition::DecompositionSettings`]) and watches every escape point
    /// ([`crate::decomposition::escape_points`]: reflex vertices, escapable-cell boundaries,
    /// the `declared` points).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `lss` when the kinematics' rod length is not the
    /// environment's; as [`crate::decomposition::decompose`].
    pub fn new(
        env: &'a Environment,
        kinematics: Kinematics,
        declared: &[DeclaredEscape],
    ) -> Result<Self> {
        let d = crate::decomposition::decompose(env)?;
        Self::with_decomposition(env, kinematics, declared, d, StrategySettings::default())
    }

    /// The policy over an existing decomposition of `env`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `lss` when the kinematics' rod length is not the
    /// environment's.
    pub fn with_decomposition(
        env: &'a Environment,
        kinematics: Kinematics,
        declared: &[DeclaredEscape],
        decomposition: Decomposition,
        settings: StrategySettings,
    ) -> Result<Self> {
        env.require_lss(kinematics.lss())?;
        let points = crate::decomposition::escape_points(env, &decomposition, declared);
        Ok(Policy {
            env,
            kinematics,
            decomposition,
            points,
            settings,
            conditions: ConditionSettings {
                bracket: false,
                ..ConditionSettings::default()
            },
            obstacle_trigger: None,
        })
    }

    /// The same policy triggered by the escape distance among the obstacles (the verified
    /// upper bound on L_obs, [`crate::obstacle::Trigger`]) instead of the free-space one.
    ///
    /// # Errors
    /// As [`crate::obstacle::Scene::new`].
    pub fn with_obstacle_trigger(self) -> Result<Self> {
        self.with_obstacle_trigger_settings(crate::obstacle::TriggerSettings::default())
    }

    /// [`Policy::with_obstacle_trigger`] with the trigger's `settings` (its budget).
    ///
    /// # Errors
    /// As [`crate::obstacle::Trigger::with_settings`].
    pub fn with_obstacle_trigger_settings(
        mut self,
        settings: crate::obstacle::TriggerSettings,
    ) -> Result<Self> {
        let t = crate::obstacle::Trigger::with_settings(self.env, &self.kinematics, settings)?;
        self.obstacle_trigger = Some(std::sync::Arc::new(t));
        Ok(self)
    }

    /// The obstacle trigger, when the policy has one ([`Policy::with_obstacle_trigger`]).
    pub fn obstacle_trigger(&self) -> Option<&crate::obstacle::Trigger> {
        self.obstacle_trigger.as_deref()
    }

    /// The decomposition the policy's escape points come from.
    pub fn decomposition(&self) -> &Decomposition {
        &self.decomposition
    }

    /// The escape points the policy watches.
    pub fn escape_points(&self) -> &[EscapePoint] {
        &self.points
    }

    /// The workspace.
    pub fn environment(&self) -> &'a Environment {
        self.env
    }

    /// The speeds and the rod length.
    pub fn kinematics(&self) -> &Kinematics {
        &self.kinematics
    }

    /// The observer's margin at a configuration: min over escape points with a safe arc of
    /// (distance to the point − exact straight-line escape distance); +∞ without any.
    /// Negative means the observer is late for some point. Points farther than the largest
    /// possible escape distance, Vt·Lss·π/(Vo − Vt) (a rotation of at most π at the rate
    /// (Vo − Vt)/Lss that is always available), beyond the best margin so far are skipped.
    pub fn margin(&self, config: RodConfig) -> f64 {
        let kin = &self.kinematics;
        let l_max = kin.vt() * kin.lss() * PI / (kin.vo() - kin.vt());
        let p = config.target;
        let mut best = f64::INFINITY;
        for e in &self.points {
            if e.safe_arcs.is_empty() {
                continue;
            }
            let Some(q) = e
                .extent
                .iter()
                .copied()
                .min_by(|a, b| (a - p).norm().total_cmp(&(b - p).norm()))
            else {
                continue;
            };
            let to = q - p;
            let d = to.norm();
            if d - l_max >= best {
                continue;
            }
            let heading = if d > 0.0 {
                to.y.atan2(to.x)
            } else {
                config.phi + std::f64::consts::FRAC_PI_2
            };
            if let Some((_, r)) = fastest_rotation(kin, config.phi, heading, &e.safe_arcs) {
                best = best.min(d - r.distance);
            }
        }
        best
    }

    /// What the observer wants to do at `config` (it depends on the rod configuration only,
    /// not on the target's velocity): the second and third conditions.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a non-finite configuration.
    pub fn plan(&self, config: RodConfig) -> Result<Plan> {
        let a = match &self.obstacle_trigger {
            None => assess_with(&self.kinematics, &self.points, config, &self.conditions)?,
            Some(t) => crate::decomposition::assess_triggered(
                &self.kinematics,
                &self.points,
                config,
                &self.conditions,
                &|i, heading, x| t.distance(&self.points[i], heading, config.phi, x),
            )?,
        };
        Ok(match a.motion {
            Assessed::Reactive => Plan::Reactive,
            Assessed::Rotate {
                escape_points,
                sense,
                goal,
                late,
            } => Plan::Rotate {
                escape_point: escape_points[0],
                sense,
                goal,
                late,
            },
            Assessed::NoDeterminableMotion {
                escape_points,
                reason,
            } => {
                let nearest = escape_points
                    .iter()
                    .copied()
                    .min_by(|&x, &y| a.statuses[x].distance.total_cmp(&a.statuses[y].distance))
                    .unwrap_or(escape_points[0]);
                let serve = a.statuses[nearest]
                    .escape
                    .as_ref()
                    .map(|e| (e.exact.sense, e.goal));
                Plan::NoDeterminable {
                    escape_points,
                    reason: format!("{reason:?}"),
                    nearest,
                    serve,
                }
            }
        })
    }

    /// True when the rod at `config` certainly stays free for any motion of the target by at
    /// most `reach` and of the rod's far end by at most `reach + Lss·|Δφ|`: its clearance
    /// exceeds that bound.
    pub fn clear_for(&self, config: RodConfig, reach: f64) -> bool {
        self.env.clearance(config) > reach * (1.0 + 1e-9)
    }

    /// The rod rate the plan wants for target velocity `v` over `dt` (before any compliance).
    pub fn wanted_rate(&self, plan: &Plan, config: RodConfig, v: Vec2, dt: f64) -> f64 {
        match plan {
            Plan::Reactive => 0.0,
            Plan::Rotate { sense, goal, .. } => self.rotation_rate(config, v, dt, *sense, goal),
            Plan::NoDeterminable { serve, .. } => serve.map_or(0.0, |(sense, goal)| {
                self.rotation_rate(config, v, dt, sense, &goal)
            }),
        }
    }

    /// Decides the step from rod configuration `config` with target velocity `v` over `dt`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for non-finite input or dt ≤ 0.
    pub fn decide(&self, config: RodConfig, v: Vec2, dt: f64) -> Result<Decision> {
        let plan = self.plan(config)?;
        self.step(&plan, config, v, dt)
    }

    /// Carries out `plan` (from [`Policy::plan`] at `config`) for one step: the wanted rate,
    /// compliance if the rod would collide, and the speed check.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for non-finite input or dt ≤ 0.
    pub fn step(&self, plan: &Plan, config: RodConfig, v: Vec2, dt: f64) -> Result<Decision> {
        crate::error::require_finite(Parameter::Dt, dt)?;
        if dt <= 0.0 {
            return Err(Error::invalid(Parameter::Dt, "must be positive", dt));
        }
        crate::error::require_finite(Parameter::TargetVelocity, v.x)?;
        crate::error::require_finite(Parameter::TargetVelocity, v.y)?;
        let kin = &self.kinematics;
        let (vo, lss) = (kin.vo(), kin.lss());
        let phi = config.phi;
        let wanted = self.wanted_rate(plan, config, v, dt);
        let (mut motion, mut why, escape_point) = match plan {
            Plan::Reactive => (
                MotionKind::Reactive,
                "no escape point within its escape distance".to_string(),
                None,
            ),
            Plan::Rotate { escape_point, sense, goal, late } => (
                if wanted == 0.0 { MotionKind::Reactive } else { MotionKind::Rotational },
                format!(
                    "within the escape distance of escape point {escape_point}: turning {sense} toward {:.2}°–{:.2}°{}",
                    goal.start().to_degrees(),
                    goal.end().to_degrees(),
                    if *late { " (late: a straight run wins)" } else { "" }
                ),
                Some(*escape_point),
            ),
            Plan::NoDeterminable { escape_points, reason, nearest, .. } => (
                MotionKind::NoDeterminable,
                format!("escape points {escape_points:?} need incompatible rotations ({reason}); serving {nearest}"),
                Some(*nearest),
            ),
        };
        let target_next = config.target + v * dt;
        let env = self.env;
        let free_step = |w: f64| -> bool {
            // Every point of the rod moves at most (|v| + Lss·|ω|)·dt: with more clearance than
            // that the rod cannot reach an edge during the step.
            if env.clearance(config) > (v.norm() + lss * w.abs()) * dt * (1.0 + 1e-9) {
                return true;
            }
            let to = RodConfig::new(target_next, phi + w * dt);
            env.is_free(to.target, to.phi) && env.sweep(config, to) == SweepOutcome::Free
        };
        let mut omega = wanted;
        let mut next = Ok(RodConfig::new(target_next, phi + wanted * dt));
        if !free_step(wanted) {
            match self.comply(config, v, dt, target_next, wanted) {
                Ok((w, kind)) => {
                    why = format!(
                        "{why}; the wanted motion would make the rod collide: compliant {}",
                        kind.name()
                    );
                    if motion != MotionKind::NoDeterminable {
                        motion = kind;
                    }
                    omega = w;
                    next = Ok(RodConfig::new(target_next, phi + w * dt));
                }
                Err(reason) => {
                    why = format!("{why}; no free rod angle is reachable: {}", reason.name());
                    next = Err(reason);
                }
            }
        }
        let observer_velocity = v + unit_perp(phi) * (lss * omega);
        let max_speed = max_speed_over_step(v, phi, omega, dt, lss);
        // The speed bound is part of every motion chosen; keep the report honest.
        if next.is_ok() && max_speed > vo * (1.0 + 1e-9) {
            next = Err(EscapeReason::Speed);
        }
        Ok(Decision {
            motion,
            why,
            omega,
            observer_velocity,
            max_speed,
            escape_point,
            next,
        })
    }

    /// The rate toward `goal` in `sense`: maximal within the speed bound over the step,
    /// without overshooting the arc; 0 once the rod is on it.
    fn rotation_rate(
        &self,
        config: RodConfig,
        v: Vec2,
        dt: f64,
        sense: Sense,
        goal: &FreeArc,
    ) -> f64 {
        if goal.contains(config.phi) {
            return 0.0;
        }
        let kin = &self.kinematics;
        let remaining = goal.as_safe_arc().delta_from(config.phi, sense);
        let w = step_rate(
            v,
            config.phi,
            sense,
            dt,
            kin.vo(),
            kin.lss(),
            self.settings.speed_margin,
        );
        sense.sign() * w.min(remaining / dt)
    }

    /// Compliant motion: the free angle at the next target position closest to the wanted
    /// one, reachable within the speed bound and along a free sweep.
    fn comply(
        &self,
        config: RodConfig,
        v: Vec2,
        dt: f64,
        target_next: Vec2,
        wanted: f64,
    ) -> std::result::Result<(f64, MotionKind), EscapeReason> {
        let env = self.env;
        let kin = &self.kinematics;
        let (vo, lss) = (kin.vo(), kin.lss());
        let arcs = env.free_arcs(target_next);
        if arcs.location() == PointLocation::Forbidden || arcs.is_empty() {
            return Err(EscapeReason::Distance);
        }
        let phi = config.phi;
        let m = self.settings.speed_margin;
        let lo = phi - step_rate(v, phi, Sense::Negative, dt, vo, lss, m) * dt;
        let hi = phi + step_rate(v, phi, Sense::Positive, dt, vo, lss, m) * dt;
        let want = phi + wanted * dt;
        // Candidates: the wanted angle clamped into each arc (unwrapped near φ) ∩ [lo, hi].
        let mut candidates: Vec<(f64, Option<Contact>, f64, f64)> = Vec::new();
        let mut reachable_any = false;
        for a in arcs.arcs() {
            for k in [-1.0, 0.0, 1.0] {
                let shift = unwrap_near(a.start(), phi - PI) + k * TAU - a.start();
                let (s, e) = (a.start() + shift, a.end() + shift);
                let (s2, e2) = (s.max(lo), e.min(hi));
                if s2 > e2 {
                    continue;
                }
                reachable_any = true;
                let c = want.clamp(s2, e2);
                let tol = self.settings.contact_tolerance;
                let contact = if (c - s).abs() <= tol {
                    a.start_contact()
                } else if (c - e).abs() <= tol {
                    a.end_contact()
                } else {
                    None
                };
                candidates.push((c, contact, s2, e2));
            }
        }
        candidates.sort_by(|x, y| (x.0 - want).abs().total_cmp(&(y.0 - want).abs()));
        for (c, contact, s2, e2) in &candidates {
            // The sweep is checked along the real motion; where the rod is about to slide off
            // a contact onto the next (a vertex contact handing over to an edge), the angle
            // on the arc's end can cut the corner between steps by a hair, so angles a little
            // inside the arc are tried too, still within reach.
            let inside =
                std::iter::once(0.0).chain(self.settings.compliance_backoff.iter().copied());
            for delta in inside {
                for cand in [(*c - delta).max(*s2), (*c + delta).min(*e2)] {
                    let to = RodConfig::new(target_next, cand);
                    if env.sweep(config, to) == SweepOutcome::Free {
                        let kind = match contact {
                            Some(Contact::Edge { .. }) => MotionKind::SlideEdge,
                            _ => MotionKind::PivotVertex,
                        };
                        return Ok(((cand - phi) / dt, kind));
                    }
                    if delta == 0.0 {
                        break;
                    }
                }
            }
        }
        if !reachable_any {
            return Err(EscapeReason::Speed);
        }
        // Something cuts the rod or the observer runs into an obstacle.
        let observer = target_next + unit(want) * lss;
        Err(if env.locate(observer) == PointLocation::Forbidden {
            EscapeReason::Collision
        } else {
            EscapeReason::Occluded
        })
    }
}

/// `a` shifted by a multiple of 2π into [reference, reference + 2π).
fn unwrap_near(a: f64, reference: f64) -> f64 {
    reference + (a - reference).rem_euclid(TAU)
}

/// The maximum over ψ ∈ [min(a, b), max(a, b)] of cos(ψ − c).
fn max_cos_on(a: f64, b: f64, c: f64) -> f64 {
    let (lo, hi) = if a <= b { (a, b) } else { (b, a) };
    // The peak ψ = c + 2πk inside the interval?
    let k = ((lo - c) / TAU).ceil();
    if c + k * TAU <= hi {
        return 1.0;
    }
    (lo - c).cos().max((hi - c).cos())
}

/// The largest observer speed over a step of length `dt` at constant rod rate `omega` from
/// rod angle `phi`, the target moving at `v`:
/// max over ψ of √(|v|² + Lss²ω² + 2 Lss ω v·u⊥(ψ)), with v·u⊥(ψ) = |v| cos(ψ − c).
pub fn max_speed_over_step(v: Vec2, phi: f64, omega: f64, dt: f64, lss: f64) -> f64 {
    let sv = v.norm();
    if omega == 0.0 || sv == 0.0 {
        return (v + unit_perp(phi) * (lss * omega)).norm();
    }
    // v·u⊥(ψ) = −vx sin ψ + vy cos ψ = |v| cos(ψ − c), c = atan2(−vx, vy).
    let c = (-v.x).atan2(v.y);
    let s = omega.signum();
    let cmax = if s > 0.0 {
        max_cos_on(phi, phi + omega * dt, c)
    } else {
        max_cos_on(phi, phi + omega * dt, c + PI)
    };
    let b = sv * cmax; // max of s·v·u⊥
    let lw = lss * omega.abs();
    (sv * sv + lw * lw + 2.0 * lw * b).max(0.0).sqrt()
}

/// The largest rate |ω| in `sense` that keeps the observer's speed ≤ Vo·(1 − margin) for the
/// whole step: the fixed point of |ω| = (√(b² + Vo² − |v|²) − b)/Lss, b the maximum of
/// s·v·u⊥ over the step's angles. 0 when the target alone is at least that fast (|v| < Vo
/// always holds in a valid problem, Vt < Vo).
pub fn step_rate(v: Vec2, phi: f64, sense: Sense, dt: f64, vo: f64, lss: f64, margin: f64) -> f64 {
    let vmax = vo * (1.0 - margin);
    let sv = v.norm();
    if sv >= vmax {
        return 0.0;
    }
    let c2 = (vmax * vmax - sv * sv).max(0.0);
    let s = sense.sign();
    let rate = |b: f64| ((b * b + c2).sqrt() - b) / lss;
    let mut w = rate(s * v.dot(&unit_perp(phi)));
    for _ in 0..8 {
        let c = (-v.x).atan2(v.y) + if s > 0.0 { 0.0 } else { PI };
        let b = sv * max_cos_on(phi, phi + s * w * dt, c);
        let next = rate(b);
        if (next - w).abs() <= 1e-15 * w {
            w = next;
            break;
        }
        w = next;
    }
    // The speed over the step grows with w; the fixed point may end a little above the
    // largest admissible rate. Then bisect between it and rate(|v|), admissible whatever the
    // interval swept (the bound b ≤ |v|), guarding that end against rounding too.
    let admissible = |w: f64| max_speed_over_step(v, phi, s * w, dt, lss) <= vmax;
    if admissible(w) {
        return w;
    }
    let mut lo = rate(sv);
    let mut shrink = 1e-15;
    while lo > 0.0 && !admissible(lo) {
        lo *= 1.0 - shrink;
        shrink = (2.0 * shrink).min(1.0);
    }
    let mut hi = w;
    while lo < hi {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if admissible(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn speeds_with_another_rod_length_are_refused() {
        let env = Environment::new(1.0, None, vec![]).unwrap();
        let kin = Kinematics::new(1.0, 2.0, 1.5).unwrap();
        let e = Policy::new(&env, kin, &[]).unwrap_err();
        assert!(
            matches!(
                e,
                Error::InvalidParameter {
                    parameter: Parameter::Lss,
                    ..
                }
            ),
            "{e}"
        );
        assert_eq!(
            e.to_string(),
            "lss must equal the environment's rod length 1 (got 1.5)"
        );
    }

    #[test]
    fn step_speed_bound_holds_throughout_the_step() {
        // Dense sampling of the speed within the step (independent of the closed form).
        let (vo, lss) = (2.0, 1.3);
        for k in 0..50 {
            // Target speeds 0.15 … 1.95 < Vo in every direction.
            let v = unit(k as f64 * 0.7) * (0.15 + 1.8 * (k as f64 * 0.61).fract());
            let phi = k as f64 * 0.37;
            for sense in [Sense::Positive, Sense::Negative] {
                for dt in [1e-3, 0.05, 0.4] {
                    let w = step_rate(v, phi, sense, dt, vo, lss, 1e-12);
                    let omega = sense.sign() * w;
                    let mut worst: f64 = 0.0;
                    for i in 0..=2000 {
                        let psi = phi + omega * dt * i as f64 / 2000.0;
                        worst = worst.max((v + unit_perp(psi) * (lss * omega)).norm());
                    }
                    assert!(
                        worst <= vo * (1.0 + 1e-12),
                        "k {k} {sense} dt {dt}: {worst}"
                    );
                    assert!((max_speed_over_step(v, phi, omega, dt, lss) - worst).abs() < 1e-6);
                    // Nearly saturated for small steps.
                    if dt == 1e-3 {
                        assert!(worst > vo * 0.999, "k {k}: {worst}");
                    }
                }
            }
        }
    }

    #[test]
    fn instantaneous_rate_matches_the_closed_form() {
        // For dt → 0 the step rate is the engine's maximal rate.
        let k = crate::bounds::Kinematics::new(0.75, 1.0, 2.0).unwrap();
        for i in 0..36 {
            let theta = i as f64 * 10f64.to_radians();
            // Target heading h = π/2 (along +y): θ = φ.
            let v = Vec2::new(0.0, 0.75);
            for sense in [Sense::Positive, Sense::Negative] {
                let w = step_rate(v, theta, sense, 1e-12, 1.0, 2.0, 0.0);
                let exact = k.max_rate(theta, sense);
                assert!(
                    (w - exact).abs() < 1e-9 * exact,
                    "{i} {sense}: {w} vs {exact}"
                );
            }
        }
    }
}
