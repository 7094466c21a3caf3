//! The clairvoyant observer: the minimum time in which an observer that knows the target's
//! whole path in advance can turn the rod to its goal, exactly, in closed form.
//!
//! # Why the maximal rate is optimal against a known path
//!
//! Whatever the observer does, its velocity v + Lss·φ̇·u⊥(φ) has norm ≤ Vo, so
//! −|ω₋(v(t), φ)| ≤ φ̇ ≤ ω₊(v(t), φ) at every instant (module [`bounds`](crate::bounds)).
//! The right-hand sides are Lipschitz in φ, so by the comparison theorem every admissible
//! rod angle stays between the two extreme solutions φ⁻(t) ≤ φ(t) ≤ φ⁺(t) of
//! φ̇ = −|ω₋| and φ̇ = ω₊. A trajectory that first reaches the goal (an angle or a safe
//! arc, mod 2π) at time T therefore finds φ⁺ or φ⁻ there by T: the minimum over every
//! observer, turning back and forth or dwelling included, is the smaller of the two
//! maximal-rate arrival times. This is the bound the engine's SOCP relaxes.
//!
//! # Closed forms stage by stage
//!
//! The target runs a sequence of [`Stage`]s at full speed Vt, each with a fixed heading,
//! and then stands still. On a stage the relative angle θ = φ + π/2 − h changes only
//! through φ, so the time to turn through δ is the closed form
//! [`Kinematics::time`]; the rotation reached at the end of a stage is its inverse,
//! found by safeguarded Newton iteration (t′(δ) = 1/|ω|) and rounded up, so that the
//! observer computed here is never behind the true one. Once the target stands still the
//! rod turns at Vo/Lss. Every number is exact up to the closed forms' rounding (1e-14
//! relative, [`bounds`](crate::bounds)).

use std::f64::consts::FRAC_PI_2;

use crate::bounds::{Goal, Kinematics};
use crate::plane::Sense;

/// A stage of a target path: full speed Vt along `heading` (radians) for `duration`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stage {
    /// Absolute heading h of the target's velocity (radians).
    pub heading: f64,
    /// How long the stage lasts (≥ 0).
    pub duration: f64,
}

/// Where a maximal-rate observer is after the stages: either done, at the time it
/// reached its goal, or still turning, with the rotation it has covered.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Progress {
    /// The goal was reached at this time, during the stages.
    Done(f64),
    /// The stages ended first; the rod turned through this rotation (≥ 0, radians) in
    /// the observer's sense.
    Turning(f64),
}

/// The maximal-rate observer turning in `sense` from rod angle `phi` through at most
/// `delta` ≥ 0 radians while the target runs `stages`.
pub fn advance(k: &Kinematics, phi: f64, delta: f64, stages: &[Stage], sense: Sense) -> Progress {
    let (mut turned, mut clock) = (0.0, 0.0);
    for s in stages {
        let theta = phi + sense.sign() * turned + FRAC_PI_2 - s.heading;
        let rest = delta - turned;
        let finish = k.time(theta, rest, sense);
        if finish <= s.duration {
            return Progress::Done(clock + finish);
        }
        turned += rotation_within(k, theta, rest, s.duration, sense);
        clock += s.duration;
    }
    if turned >= delta {
        Progress::Done(clock)
    } else {
        Progress::Turning(turned)
    }
}

/// The time the maximal-rate observer in `sense` needs to turn through `delta` from `phi`
/// against `stages` (then a standing target, at the rate Vo/Lss).
pub fn time_in_sense(k: &Kinematics, phi: f64, delta: f64, stages: &[Stage], sense: Sense) -> f64 {
    match advance(k, phi, delta, stages, sense) {
        Progress::Done(t) => t,
        Progress::Turning(turned) => {
            let clock: f64 = stages.iter().map(|s| s.duration).sum();
            clock + (delta - turned) * k.lss() / k.vo()
        }
    }
}

/// The clairvoyant observer's minimum time to bring the rod from `phi` to `goal` (absolute
/// rod angles) against `stages`: the faster of the two senses, each to the first goal angle
/// it meets.
pub fn min_time(k: &Kinematics, phi: f64, goal: Goal, stages: &[Stage]) -> f64 {
    [Sense::Positive, Sense::Negative]
        .map(|sense| time_in_sense(k, phi, goal.delta_from(phi, sense), stages, sense))
        .into_iter()
        .fold(f64::INFINITY, f64::min)
}

/// The rotation δ ∈ [0, `rest`] the rod covers in time `tau` from relative angle `theta`
/// in `sense` (given that it needs longer than `tau` for `rest`): the root of
/// t(δ) = `tau` by Newton's method, then moved up until t(δ) ≥ `tau` holds in floating
/// point (so the observer is never placed behind its true position).
fn rotation_within(k: &Kinematics, theta: f64, rest: f64, tau: f64, sense: Sense) -> f64 {
    if tau <= 0.0 {
        return 0.0;
    }
    let time = |x: f64| k.time(theta, x, sense);
    let mut x = (tau * k.max_rate(theta, sense)).min(rest);
    for _ in 0..12 {
        let step = (time(x) - tau) * k.max_rate(theta + sense.sign() * x, sense);
        let next = (x - step).clamp(0.0, rest);
        let done = (next - x).abs() <= 4.0 * f64::EPSILON * x;
        x = next;
        if done {
            break;
        }
    }
    let mut up = 4.0 * f64::EPSILON * x.max(f64::MIN_POSITIVE);
    while x < rest && time(x) < tau {
        x = (x + up).min(rest);
        up *= 2.0;
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plane::unit;
    use std::f64::consts::PI;

    fn kin(ratio: f64) -> Kinematics {
        Kinematics::new(ratio * 1.5, 1.5, 0.8).unwrap()
    }

    /// A straight run: the clairvoyant observer is the closed form, in both senses.
    #[test]
    fn straight_run_is_the_closed_form() {
        for ratio in [0.1, 0.5, 0.9] {
            let k = kin(ratio);
            for (t0, t1) in [(0.0, 90.0), (-30.0, 150.0), (90.0, 270.0), (10.0, 350.0)] {
                let (t0, t1): (f64, f64) = (f64::to_radians(t0), f64::to_radians(t1));
                let exact = k.exact(t0, Goal::Angle(t1));
                // Target heading +y: rod angle φ = θ.
                let long = [Stage {
                    heading: FRAC_PI_2,
                    duration: 10.0 * exact.time,
                }];
                let t = min_time(&k, t0, Goal::Angle(t1), &long);
                assert!(
                    (t - exact.time).abs() <= 1e-13 * exact.time,
                    "{t} vs {exact:?}"
                );
                // Split into many stages of the same heading: the same time.
                let pieces: Vec<Stage> = (0..37)
                    .map(|_| Stage {
                        heading: FRAC_PI_2,
                        duration: exact.time / 30.0,
                    })
                    .collect();
                let t = min_time(&k, t0, Goal::Angle(t1), &pieces);
                assert!(
                    (t - exact.time).abs() <= 1e-12 * exact.time,
                    "{t} vs {exact:?}"
                );
            }
        }
    }

    /// Stopping early: the rest of the rotation at Vo/Lss.
    #[test]
    fn standing_target_turns_at_vo_over_lss() {
        let k = kin(0.5);
        let t = time_in_sense(&k, 0.0, PI, &[], Sense::Positive);
        assert!((t - PI * k.lss() / k.vo()).abs() < 1e-15);
    }

    /// Against a curving path the closed forms agree with a fine RK4 integration of the
    /// maximal-rate ODE.
    #[test]
    fn curving_path_agrees_with_rk4() {
        let k = kin(0.75);
        let stages: Vec<Stage> = (0..12)
            .map(|i| Stage {
                heading: 0.4 * i as f64 - 1.0,
                duration: 0.3 + 0.05 * i as f64,
            })
            .collect();
        for sense in [Sense::Positive, Sense::Negative] {
            let (phi0, delta) = (0.7, 3.9);
            let exact = time_in_sense(&k, phi0, delta, &stages, sense);
            // RK4 in time with the heading of the current stage.
            let (mut phi, mut t, h) = (phi0, 0.0, 1e-4);
            let heading_at = |t: f64| {
                let mut acc = 0.0;
                for s in &stages {
                    acc += s.duration;
                    if t < acc {
                        return Some(s.heading);
                    }
                }
                None
            };
            let rate = |t: f64, phi: f64| match heading_at(t) {
                Some(hd) => sense.sign() * k.max_rate(phi + FRAC_PI_2 - hd, sense),
                None => sense.sign() * k.vo() / k.lss(),
            };
            while sense.sign() * (phi - phi0) < delta {
                let k1 = rate(t, phi);
                let k2 = rate(t + 0.5 * h, phi + 0.5 * h * k1);
                let k3 = rate(t + 0.5 * h, phi + 0.5 * h * k2);
                let k4 = rate(t + h, phi + h * k3);
                phi += h * (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0;
                t += h;
            }
            assert!((t - exact).abs() < 2e-4, "{sense}: rk4 {t} vs {exact}");
        }
        let _ = unit(0.0);
    }
}
