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
//!
//! # Plateaus
//!
//! V is often flat in φ: where the clearance c is the distance to a blocked column nearby
//! (a wall's face the target can walk to), it is the same for every rod angle that is
//! blocked there, and V = min(c, …) inherits the plateau. Every candidate's look-ahead then
//! reads the same value, and the tie went to holding: next to the open room's wall ends the
//! policy held the rod on such a plateau while the target walked to the face, until the
//! end vertex met the rod (three escapes from kept starts in 300 random runs,
//! docs/synthesis.md, *Plateaus*), although turning early holds those states. Candidates
//! whose look-ahead value is within [`TIE`] cells of the best are therefore ranked by their
//! [`KernelPolicy::depth`], the mean of V over the rod angles one kernel step's rotation
//! either side of the landing: it rises towards the middle of the kept run of angles, away
//! from the plateau's edge. The safety of a step is unchanged (the sweep check below); only
//! the choice among equally valued rates changes.

use super::{max_speed_over_step, step_rate, Decision, EscapeReason, MotionKind};
use crate::bounds::Kinematics;
use crate::error::{require_finite, Error, Parameter, Result};
use crate::game::Surveillance;
use crate::geometry::{Environment, RodConfig, SweepOutcome};
use crate::plane::{unit_perp, Sense, Vec2};

/// Look-ahead values closer than this many kernel cells to the best count as tied
/// (module docs, *Plateaus*).
pub const TIE: f64 = 1e-6;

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
    /// Break ties of the look-ahead value by the candidates' depth (default true; module
    /// docs, *Plateaus*). False only to compare with the policy before the tie-break.
    pub plateau: bool,
}

impl Default for KernelPolicySettings {
    fn default() -> Self {
        KernelPolicySettings {
            fractions: 8,
            speed_margin: 1e-12,
            look_ahead: 0.25,
            plateau: true,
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

    /// The candidates at `config` against `v` for a step `dt` with their look-ahead values,
    /// best first: by the look-ahead value V, and the candidates tied with the best (within
    /// [`TIE`] cells) by their [`KernelPolicy::depth`] (module docs, *Plateaus*); remaining
    /// ties keep the candidates' order (holding, then growing |ω|).
    fn ranked(&self, config: RodConfig, v: Vec2, dt: f64) -> Vec<(f64, f64)> {
        let mut scored: Vec<(f64, f64)> = self
            .candidates(config, v, dt)
            .into_iter()
            .map(|w| (self.look_ahead(config, v, w), w))
            .collect();
        scored.sort_by(|a, b| b.0.total_cmp(&a.0));
        let tol = TIE * self.kernel.resolution().cell;
        let best = scored[0].0;
        let tied = scored.iter().take_while(|s| best - s.0 <= tol).count();
        if self.settings.plateau && tied > 1 {
            let mut group: Vec<(f64, (f64, f64))> = scored[..tied]
                .iter()
                .map(|&s| (self.depth(config, v, s.1), s))
                .collect();
            group.sort_by(|a, b| b.0.total_cmp(&a.0));
            for (slot, (_, s)) in scored.iter_mut().zip(group) {
                *slot = s;
            }
        }
        scored
    }

    /// The depth of candidate rate `omega`: the mean of V over the rod angles within one
    /// kernel step's rotation of its look-ahead landing, φ′ + k·hφ for |k| ≤ m,
    /// m = ⌈(Vo + Vt)/Lss · Δt / hφ⌉, at the landing's target position (module docs,
    /// *Plateaus*).
    pub fn depth(&self, config: RodConfig, v: Vec2, omega: f64) -> f64 {
        let k = self.kinematics();
        let r = self.kernel.resolution();
        let hphi = r.angle_cell_deg.to_radians();
        let m = ((k.vo() + k.vt()) / k.lss() * r.time_step / hphi).ceil() as i32;
        let tau = self.settings.look_ahead * r.time_step;
        let (target, phi) = (config.target + v * tau, config.phi + omega * tau);
        let sum: f64 = (-m..=m)
            .map(|i| {
                self.kernel
                    .value(RodConfig::new(target, phi + f64::from(i) * hphi))
            })
            .sum();
        sum / f64::from(2 * m + 1)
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
        let scored = self.ranked(config, v, dt);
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

    /// A wall's convex end in the open plane: the wall [0, 0.5] × [1.5, 4.5] (the open
    /// room's left wall, shortened; at 1.5 long the kernel keeps nothing, docs/synthesis.md),
    /// Vt = 1, Vo = 2, Lss = 1, and its kernel at the default grid over a horizon of 3 (the
    /// losses below come within 0.5; at a horizon of 2 V has no plateau where the test
    /// needs one; computed once for the tests that share it).
    fn wall_end() -> &'static (Environment, Surveillance) {
        static WALL: std::sync::OnceLock<(Environment, Surveillance)> = std::sync::OnceLock::new();
        WALL.get_or_init(|| {
            let wall =
                [(0.0, 1.5), (0.5, 1.5), (0.5, 4.5), (0.0, 4.5)].map(|(x, y)| Vec2::new(x, y));
            let env = Environment::new(1.0, None, vec![wall.to_vec()]).unwrap();
            let k = Kinematics::new(1.0, 2.0, 1.0).unwrap();
            let settings = SurveillanceSettings {
                horizon: 3.0,
                ..SurveillanceSettings::default()
            };
            let kernel = surveillance(&env, k, &settings, None).unwrap();
            (env, kernel)
        })
    }

    /// The direction from target position `t` to the wall's end (0, 4.5).
    fn to_the_end(t: Vec2) -> f64 {
        (4.5 - t.y).atan2(-t.x)
    }

    /// The target a distance d left of the wall's face, 0.2 below its end, the rod just
    /// counter-clockwise of the end (α + 0.5°, α the direction to the end): walking east
    /// at Vt the target reaches the face at time d, where the free arc starts at 90°; the
    /// rod cannot cross the wall, so it must stay at or above α(t) and turn from α + 0.5°
    /// to 90° in time d, but no rate exceeds (Vo + Vt)/Lss = 3. Every d here gives
    /// α + 0.5° + 3d < 90° (checked): the state is lost, whatever the lattice, and the
    /// kernel must not keep it.
    #[test]
    fn the_kernel_does_not_keep_a_rod_pinned_at_a_wall_end() {
        let (env, kernel) = wall_end();
        for d in [0.01, 0.03, 0.05, 0.08, 0.12, 0.2] {
            let t = Vec2::new(-d, 4.3);
            let phi = to_the_end(t) + 0.5f64.to_radians();
            assert!(phi + 3.0 * d < std::f64::consts::FRAC_PI_2, "d = {d}");
            assert!(env.is_free(t, phi), "d = {d}");
            let config = RodConfig::new(t, phi);
            assert!(
                !kernel.keeps(config),
                "d = {d}: V = {}",
                kernel.value(config)
            );
        }
    }

    /// The open room's three kernel-policy escapes (docs/simulate.md, *At 100 seeds*) in
    /// one deterministic run: the target 0.45 left of the wall's face, 0.2 below its end,
    /// walks east into the face at Vt with the rod at 82.5°. The observer can hold it:
    /// turning at its largest rate (integrated independently here) the rod stays above the
    /// direction α(t) to the end, where its free arc starts, all the way to the face. But V
    /// is flat in φ about 82.5° (a plateau: the clearance there is the distance to the
    /// blocked column at the face, the same for all those angles), every look-ahead ties,
    /// and the policy without the plateau tie-break holds the rod until the end meets it
    /// (the comparison, asserted too); with it the rod stays free over every step.
    #[test]
    fn the_policy_turns_off_a_plateau_before_a_wall_end() {
        let (env, kernel) = wall_end();
        let k = *kernel.kinematics();
        let (v, dt, steps) = (Vec2::new(1.0, 0.0), 1e-3, 449);
        let start = RodConfig::new(Vec2::new(-0.45, 4.3), 82.5f64.to_radians());
        assert!(kernel.keeps(start));
        // Holdable: the largest rate, Euler steps at the smaller of its two ends.
        let (mut phi, h) = (start.phi, 1e-4);
        for i in 0..4500 {
            let t = start.target + v * (i as f64 * h);
            assert!(phi > to_the_end(t), "not holdable at x = {}", t.x);
            let rate = k.max_rate_for(v, phi, Sense::Positive);
            phi += h * rate.min(k.max_rate_for(v, phi + h * rate, Sense::Positive));
        }
        let run = |plateau: bool| {
            let settings = KernelPolicySettings {
                plateau,
                ..KernelPolicySettings::default()
            };
            let policy = KernelPolicy::new(env, kernel, settings).unwrap();
            let mut config = start;
            for step in 0..steps {
                match policy.decide(config, v, dt).unwrap().next {
                    Ok(next) => config = next,
                    Err(e) => return Err((step, e)),
                }
            }
            Ok(config)
        };
        let end = run(true).unwrap_or_else(|e| panic!("{e:?}"));
        assert!(env.is_free(end.target, end.phi));
        assert!(end.phi > to_the_end(end.target), "{end:?}");
        assert!(
            run(false).is_err(),
            "the comparison no longer meets the plateau"
        );
    }

    /// Refused for a kernel of another rod length.
    #[test]
    fn another_rod_length_is_refused() {
        let (_, kernel) = room();
        let env = Environment::new(1.5, None, vec![]).unwrap();
        assert!(KernelPolicy::new(&env, &kernel, KernelPolicySettings::default()).is_err());
    }
}
