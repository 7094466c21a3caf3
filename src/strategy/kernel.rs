//! The kernel policy: the observer climbs the surveillance kernel's margin
//! ([`crate::game::surveillance()`]).
//!
//! Each step of length dt the policy sees the target's position T and velocity v and the rod
//! angle φ. Its candidates are the rates ω = f·ω_max(sense) for the fractions
//! f = k/`fractions` (k = 1…`fractions`) in either sense, and ω = 0, where ω_max is the
//! largest rate that keeps |v + Lss ω u⊥(ψ)| ≤ Vo over the whole step
//! ([`super::step_rate`]), so every candidate keeps the speed bound exactly. It scores each
//! by the kernel's value V after a look-ahead τ = `look_ahead`·Δt with the rate and the
//! target's velocity held, (T + vτ, φ + ωτ): the rate it prefers keeps the state deepest
//! inside the kernel, read over a time much longer than dt (1 ms against Δt = 0.125 at the
//! default grid). Ties go to the smaller |ω| (holding first).
//!
//! The look-ahead was measured (60 s runs on the 6 × 5 room against the greedy target, at
//! the default kernel): τ = dt (pure one-step greedy on the interpolated V) and τ = Δt/4
//! hold, τ = Δt/2, Δt and 2Δt lose at t ≈ 3.4 (the head-on-wall case: a rate held for a
//! whole kernel step reads the rod through the wall for every candidate, all tie at 0 and
//! the policy chatters), 4Δt holds again. Both τ = dt and Δt/4 held every run of 10 random
//! seeds and the greedy target on the room, the pillar, the open room and the convex corner
//! (30 s). The default is Δt/4. It applies the best candidate for dt whose sweep keeps the rod free
//! ([`crate::geometry::Environment::sweep`]); when none does, the step fails
//! ([`EscapeReason::Collision`]).

use super::{max_speed_over_step, step_rate, Decision, EscapeReason, MotionKind};
use crate::bounds::Kinematics;
use crate::error::{require_finite, Error, Parameter, Result};
use crate::game::Surveillance;
use crate::geometry::{Environment, RodConfig, SweepOutcome};
use crate::plane::{unit_perp, Sense, Vec2};

/// Settings of the kernel policy, with documented defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct KernelPolicySettings {
    /// Rate fractions per sense (default 8, between 1 and 64).
    pub fractions: usize,
    /// Relative safety margin kept below Vo (default 1e-12), as the seed policy's.
    pub speed_margin: f64,
    /// How far ahead the candidates are scored, in kernel steps Δt (default 0.25; see the
    /// module docs).
    pub look_ahead: f64,
}

impl Default for KernelPolicySettings {
    fn default() -> Self {
        KernelPolicySettings {
            fractions: 8,
            speed_margin: 1e-12,
            look_ahead: 0.25,
        }
    }
}

impl KernelPolicySettings {
    /// Checks the settings.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `rates` (fractions out of range) or `margin`.
    pub fn validate(&self) -> Result<()> {
        if !(1..=64).contains(&self.fractions) {
            return Err(Error::invalid(
                Parameter::Rates,
                "must be between 1 and 64",
                self.fractions,
            ));
        }
        require_finite(Parameter::Margin, self.speed_margin)?;
        if !(0.0..1.0).contains(&self.speed_margin) {
            return Err(Error::invalid(
                Parameter::Margin,
                "must lie in [0, 1)",
                self.speed_margin,
            ));
        }
        require_finite(Parameter::TimeStep, self.look_ahead)?;
        if self.look_ahead <= 0.0 {
            return Err(Error::invalid(
                Parameter::TimeStep,
                "must be positive",
                self.look_ahead,
            ));
        }
        Ok(())
    }
}

/// The kernel policy in one workspace with its surveillance kernel.
#[derive(Debug, Clone)]
pub struct KernelPolicy<'a> {
    env: &'a Environment,
    kernel: &'a Surveillance,
    settings: KernelPolicySettings,
}

impl<'a> KernelPolicy<'a> {
    /// The policy in `env` climbing `kernel` (computed for `env`).
    ///
    /// # Errors
    /// As [`KernelPolicySettings::validate`]; [`Error::InvalidParameter`] naming `lss` when
    /// the kernel's rod length is not the environment's.
    pub fn new(
        env: &'a Environment,
        kernel: &'a Surveillance,
        settings: KernelPolicySettings,
    ) -> Result<Self> {
        settings.validate()?;
        env.require_lss(kernel.kinematics().lss())?;
        Ok(KernelPolicy {
            env,
            kernel,
            settings,
        })
    }

    /// The kernel it climbs.
    pub fn kernel(&self) -> &Surveillance {
        self.kernel
    }

    /// The speeds and rod length.
    pub fn kinematics(&self) -> &Kinematics {
        self.kernel.kinematics()
    }

    /// The candidate rates at `config` against `v` for a step `dt`, holding first, then by
    /// growing |ω| (positive before negative).
    fn candidates(&self, config: RodConfig, v: Vec2, dt: f64) -> Vec<f64> {
        let k = self.kinematics();
        let n = self.settings.fractions;
        let top = [Sense::Positive, Sense::Negative].map(|sense| {
            let w = step_rate(
                v,
                config.phi,
                sense,
                dt,
                k.vo(),
                k.lss(),
                self.settings.speed_margin,
            );
            sense.sign() * w
        });
        let mut out = Vec::with_capacity(2 * n + 1);
        out.push(0.0);
        for i in 1..=n {
            let f = i as f64 / n as f64;
            out.extend(top.map(|w| f * w));
        }
        out
    }

    /// The kernel's value after its own step Δt from `config` with the target at `v` and the
    /// rod at rate `omega`, both held.
    pub fn look_ahead(&self, config: RodConfig, v: Vec2, omega: f64) -> f64 {
        let dt = self.settings.look_ahead * self.kernel.time_step();
        self.kernel.value(RodConfig::new(
            config.target + v * dt,
            config.phi + omega * dt,
        ))
    }

    /// The observer's best kernel margin after the look-ahead from `config` against `v`: the
    /// largest [`KernelPolicy::look_ahead`] over its candidates for a step `dt` (what the
    /// kernel adversary minimises).
    pub fn best_margin(&self, config: RodConfig, v: Vec2, dt: f64) -> f64 {
        self.candidates(config, v, dt)
            .into_iter()
            .map(|w| self.look_ahead(config, v, w))
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// The observer's best time to loss after the look-ahead from `config` against `v`: the
    /// largest [`Surveillance::time_to_loss`] over its candidates for a step `dt`, read where
    /// [`KernelPolicy::look_ahead`] reads V (what the kernel adversary minimises outside the
    /// kernel, where V is 0 or flat).
    pub fn best_time(&self, config: RodConfig, v: Vec2, dt: f64) -> f64 {
        let tau = self.settings.look_ahead * self.kernel.time_step();
        self.candidates(config, v, dt)
            .into_iter()
            .map(|w| {
                self.kernel.time_to_loss(RodConfig::new(
                    config.target + v * tau,
                    config.phi + w * tau,
                ))
            })
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// True when the rod at `config` moved for `dt` at the target's `v` and rate `omega` stays
    /// free along the whole step.
    fn free_step(&self, config: RodConfig, v: Vec2, omega: f64, dt: f64) -> bool {
        let lss = self.env.lss();
        if self.env.clearance(config) > (v.norm() + lss * omega.abs()) * dt * (1.0 + 1e-9) {
            return true;
        }
        let to = RodConfig::new(config.target + v * dt, config.phi + omega * dt);
        self.env.is_free(to.target, to.phi) && self.env.sweep(config, to) == SweepOutcome::Free
    }

    /// The observer's answer for one step of length `dt` at `config` against `v` (see the
    /// module docs).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for non-finite input or dt ≤ 0.
    pub fn decide(&self, config: RodConfig, v: Vec2, dt: f64) -> Result<Decision> {
        require_finite(Parameter::Dt, dt)?;
        if dt <= 0.0 {
            return Err(Error::invalid(Parameter::Dt, "must be positive", dt));
        }
        require_finite(Parameter::TargetVelocity, v.x)?;
        require_finite(Parameter::TargetVelocity, v.y)?;
        let mut scored: Vec<(f64, f64)> = self
            .candidates(config, v, dt)
            .into_iter()
            .map(|w| (self.look_ahead(config, v, w), w))
            .collect();
        // Stable: ties keep the candidates' order (holding, then growing |ω|).
        scored.sort_by(|a, b| b.0.total_cmp(&a.0));
        let chosen = scored
            .iter()
            .find(|&&(_, w)| self.free_step(config, v, w, dt));
        let lss = self.env.lss();
        let (omega, margin, next) = match chosen {
            Some(&(m, w)) => (
                w,
                m,
                Ok(RodConfig::new(config.target + v * dt, config.phi + w * dt)),
            ),
            None => (0.0, scored[0].0, Err(EscapeReason::Collision)),
        };
        let motion = if omega == 0.0 {
            MotionKind::Reactive
        } else {
            MotionKind::Rotational
        };
        Ok(Decision {
            motion,
            why: format!("kernel policy: margin {margin:.4} after the kernel's step"),
            omega,
            observer_velocity: v + unit_perp(config.phi) * (lss * omega),
            max_speed: max_speed_over_step(v, config.phi, omega, dt, lss),
            escape_point: None,
            next,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::game::{surveillance, SurveillanceSettings};

    /// The 6 × 5 room of `problems/nonconvex-corner.toml` and its coarse kernel.
    fn room() -> (Environment, Surveillance) {
        let room = [(0.0, 0.0), (6.0, 0.0), (6.0, 5.0), (0.0, 5.0)].map(|(x, y)| Vec2::new(x, y));
        let env = Environment::new(1.0, Some(room.to_vec()), vec![]).unwrap();
        let k = Kinematics::new(1.0, 2.0, 1.0).unwrap();
        let settings = SurveillanceSettings {
            cell: Some(0.25),
            angles: 48,
            ..SurveillanceSettings::default()
        };
        let kernel = surveillance(&env, k, &settings, None).unwrap();
        (env, kernel)
    }

    /// Every decision keeps the speed ≤ Vo over the step (checked by sampling the step
    /// independently of the closed form) and picks the best-scored free candidate.
    #[test]
    fn decisions_keep_the_speed_bound_over_the_step() {
        let (env, kernel) = room();
        let policy = KernelPolicy::new(&env, &kernel, KernelPolicySettings::default()).unwrap();
        let dt = 0.001;
        for (x, y, deg, heading) in [
            (3.0, 2.5, 90.0, 90.0),
            (0.5, 0.5, 45.0, 225.0),
            (5.5, 2.0, 180.0, 0.0),
        ] {
            let config = RodConfig::new(Vec2::new(x, y), f64::to_radians(deg));
            let v = crate::plane::unit(f64::to_radians(heading));
            let d = policy.decide(config, v, dt).unwrap();
            let worst = (0..=100)
                .map(|i| {
                    let psi = config.phi + d.omega * dt * i as f64 / 100.0;
                    (v + unit_perp(psi) * d.omega).norm()
                })
                .fold(0.0, f64::max);
            assert!(worst <= 2.0 * (1.0 + 1e-9), "{worst}");
            let best = policy
                .candidates(config, v, dt)
                .into_iter()
                .map(|w| policy.look_ahead(config, v, w))
                .fold(f64::NEG_INFINITY, f64::max);
            assert!(d.next.is_ok());
            assert_eq!(policy.look_ahead(config, v, d.omega), best);
        }
    }

    /// Refused for a kernel of another rod length.
    #[test]
    fn another_rod_length_is_refused() {
        let (_, kernel) = room();
        let env = Environment::new(1.5, None, vec![]).unwrap();
        assert!(KernelPolicy::new(&env, &kernel, KernelPolicySettings::default()).is_err());
    }
}
