//! Closed-form rotation times: the seed paper's bound L(x, y, θ) and the exact straight-line
//! minimum over both senses of rotation.
//!
//! # The model (docs/design.md §2)
//!
//! The target moves with velocity v, |v| = Vt, heading h. The rod angle φ is absolute and the
//! observer sits at O = T + Lss·u(φ). The relative angle θ = φ + π/2 − h is the angle between
//! the target's velocity and the rod's positive tangent u⊥(φ). The observer velocity is
//! v + Lss·ω·u⊥(φ) with ω = φ̇, and |v + Lss ω u⊥| ≤ Vo bounds ω to an interval whose ends are
//!
//! ```text
//! Lss·ω₊ = √(Vo² − Vt² sin²θ) − Vt cos θ      (positive sense, ω > 0)
//! Lss·|ω₋| = √(Vo² − Vt² sin²θ) + Vt cos θ    (negative sense, ω < 0)
//! ```
//!
//! For a target running straight at full speed, θ changes only through φ, so the time to turn
//! from θ₀ to θ₁ is ∫ dθ/|ω|. Multiplying by the conjugate gives, with the incomplete elliptic
//! integral of the second kind E(φ|m) and **parameter m = (Vt/Vo)²**,
//!
//! ```text
//! t₊(θ₀→θ₁) = Lss/(Vo²−Vt²) · [Vo (E(θ₁|m) − E(θ₀|m)) + Vt (sin θ₁ − sin θ₀)],  θ₁ ≥ θ₀
//! t₋(θ₀→θ₁) = Lss/(Vo²−Vt²) · [Vo (E(θ₀|m) − E(θ₁|m)) − Vt (sin θ₀ − sin θ₁)],  θ₁ ≤ θ₀
//! ```
//!
//! and the escape distance is L = Vt·t. E is evaluated for every real amplitude through
//! E(φ + nπ|m) = E(φ|m) + 2n·E(m), with the reduced amplitude handed to the `ellip` crate.
//!
//! * [`Kinematics::paper`] is the seed's strategy: the positive sense, to the first angle
//!   ≡ θ₁ (mod 2π) at or after θ₀ (θ₁ ≡ θ₀ needs no rotation).
//! * [`Kinematics::exact`] is the minimum over both senses (and over the two ends of a safe
//!   arc). Saturating the observer's speed is optimal for a fixed sense, so for a target that
//!   runs straight this is the exact minimum time. A target that curves its path can do
//!   better than this model: the numbers are safe only against straight-running targets.
//!
//! ```
//! use vigil::bounds::{Goal, Kinematics};
//! use vigil::plane::Sense;
//! let k = Kinematics::new(0.5, 1.0, 1.0)?;
//! // Turning a quarter turn from θ₀ = 0 in the positive sense:
//! let paper = k.paper(0.0, std::f64::consts::FRAC_PI_2);
//! let exact = k.exact(0.0, Goal::Angle(std::f64::consts::FRAC_PI_2));
//! assert_eq!(exact.sense, Sense::Positive); // Δ ≤ 180°: the positive sense is never slower
//! assert!((paper.time - exact.time).abs() < 1e-15);
//! assert!((paper.distance - 0.5 * paper.time).abs() < 1e-15);
//! # Ok::<(), vigil::Error>(())
//! ```

use std::f64::consts::{FRAC_PI_2, PI};

use serde::Serialize;

use crate::error::{require_finite, require_magnitude, Error, Parameter, Result};
use crate::plane::{ccw_delta, wrap_pi, SafeArc, Sense, Vec2};

mod near_one;

/// What the rotation must achieve: one final angle (mod 2π) or any angle of a safe arc.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Goal {
    /// Reach this angle (mod 2π).
    Angle(f64),
    /// Reach any angle of this arc.
    Arc(SafeArc),
}

impl Goal {
    /// The rotation magnitude Δ ≥ 0 from `a` to the goal in `sense` (mod 2π, the first time
    /// the goal is reached).
    pub fn delta_from(&self, a: f64, sense: Sense) -> f64 {
        match *self {
            Goal::Angle(g) => match sense {
                Sense::Positive => ccw_delta(a, g),
                Sense::Negative => ccw_delta(g, a),
            },
            Goal::Arc(arc) => arc.delta_from(a, sense),
        }
    }
}

/// One rotation of the rod at the maximal rate in one sense, with its time and the escape
/// distance L = Vt·t it implies.
///
/// Its output form (`Serialize`) is `time`, `distance`, `sense` and `rotation_deg` (Δ in
/// degrees); θ₀ is left out, as every document that carries a rotation states it with its
/// input.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Rotation {
    /// Minimum time t for a straight-running target (seconds or your time unit).
    pub time: f64,
    /// Escape distance L = Vt·t.
    pub distance: f64,
    /// The sense of rotation.
    pub sense: Sense,
    /// Rotation magnitude Δ ≥ 0 (radians); the final angle is θ₀ + sign·Δ.
    #[serde(
        rename = "rotation_deg",
        serialize_with = "crate::plane::degrees::serialize"
    )]
    pub delta: f64,
    /// Start angle θ₀ (radians, as given).
    #[serde(skip)]
    pub theta0: f64,
}

impl Rotation {
    /// The final (unwrapped) angle θ₀ ± Δ.
    pub fn theta1(&self) -> f64 {
        self.theta0 + self.sense.sign() * self.delta
    }
}

/// Speeds and rod length, validated: Vo > Vt > 0, Lss > 0, all finite. Holds the elliptic
/// parameter m = (Vt/Vo)² and the complete integral E(m) so that evaluations are cheap.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kinematics {
    vt: f64,
    vo: f64,
    lss: f64,
    m: f64,
    /// The complementary modulus √(1 − m).
    kc: f64,
    e_complete: f64,
    /// Lss / (Vo² − Vt²).
    scale: f64,
}

/// φ = nπ + r with |r| ≤ π/2: (n, r), for E(φ|m) = 2n·E(m) + E(r|m).
#[inline]
fn reduce_amplitude(phi: f64) -> (f64, f64) {
    let n = (phi / PI).round();
    (n, (phi - n * PI).clamp(-FRAC_PI_2, FRAC_PI_2))
}

/// Bulirsch's `el2` evaluates E(φ|m) from tan φ about 30 % faster than Carlson's
/// `ellipeinc` but loses digits as the complementary modulus kc = √(1 − m) → 0 (measured
/// against `ellipeinc`: 3e-15 at m = 0.95, 1.5e-14 at 0.99, 1e-11 at 1 − 1e-6); vigil uses it
/// for kc ≥ this (m ≤ 0.96, Vt/Vo ≤ 0.98) and Carlson's above.
const BULIRSCH_MIN_KC: f64 = 0.2;

/// Amplitudes within this of ±π/2 (tan φ beyond 1000) go to Carlson's form, where `el2`'s
/// argument would be huge.
const BULIRSCH_EDGE: f64 = 1e-3;

/// Rotations shorter than this (radians, and than an eighth of the integrand's analytic
/// radius, [`Kinematics::short_rotation`]) are timed by quadrature, not by the closed form.
const SHORT_ROTATION: f64 = 1.0 / 16.0;

/// The positive nodes of 8-point Gauss–Legendre on [−1, 1] and their weights (the rule is
/// symmetric).
const GAUSS_LEGENDRE_8: [(f64, f64); 4] = [
    (0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (0.796_666_477_413_626_7, 0.222_381_034_453_374_5),
    (0.960_289_856_497_536_3, 0.101_228_536_290_376_3),
];

/// The target speed Vt = `ratio`·Vo of the speed ratio `ratio` = Vt/Vo.
///
/// # Errors
/// [`Error::InvalidParameter`] naming `ratio` unless 0 < ratio < 1.
pub fn target_speed(ratio: f64, vo: f64) -> Result<f64> {
    if ratio > 0.0 && ratio < 1.0 {
        Ok(ratio * vo)
    } else {
        Err(Error::invalid(
            Parameter::Ratio,
            "must lie strictly between 0 and 1 (Vt/Vo)",
            ratio,
        ))
    }
}

impl Kinematics {
    /// The kinematics of speed ratio `ratio` = Vt/Vo, observer speed `vo` and rod length
    /// `lss`.
    ///
    /// # Errors
    /// As [`target_speed`], then as [`Kinematics::new`].
    pub fn from_ratio(ratio: f64, vo: f64, lss: f64) -> Result<Self> {
        Self::new(target_speed(ratio, vo)?, vo, lss)
    }

    /// Validates and stores target speed `vt`, observer speed `vo` and rod length `lss`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] (naming `vt`, `vo` or `lss`) when a value is not finite,
    /// when Vt ≤ 0, when Vo ≤ Vt (the observer could not turn the rod against an
    /// antagonistic target), when Lss ≤ 0 or when a value lies outside
    /// [`MAGNITUDES`](crate::error::MAGNITUDES) (its products would overflow).
    pub fn new(vt: f64, vo: f64, lss: f64) -> Result<Self> {
        require_finite(Parameter::Vt, vt)?;
        require_finite(Parameter::Vo, vo)?;
        require_finite(Parameter::Lss, lss)?;
        if vt <= 0.0 {
            return Err(Error::invalid(Parameter::Vt, "must be positive", vt));
        }
        if vo <= vt {
            return Err(Error::invalid(
                Parameter::Vo,
                "must be greater than vt (the observer must outrun the target to turn the rod)",
                format!("vo = {vo}, vt = {vt}"),
            ));
        }
        if lss <= 0.0 {
            return Err(Error::invalid(Parameter::Lss, "must be positive", lss));
        }
        for (p, v) in [
            (Parameter::Vt, vt),
            (Parameter::Vo, vo),
            (Parameter::Lss, lss),
        ] {
            require_magnitude(p, v)?;
        }
        let k = vt / vo;
        let m = k * k;
        if m >= 1.0 {
            return Err(Error::invalid(
                Parameter::Vo,
                "must be greater than vt by more than rounding",
                format!("vo = {vo}, vt = {vt}"),
            ));
        }
        let e_complete = ellip::ellipe(m).map_err(|e| Error::invalid(Parameter::Vo, e, vo))?;
        let scale = lss / ((vo - vt) * (vo + vt));
        if !scale.is_finite() {
            return Err(Error::invalid(
                Parameter::Lss,
                "is too large for these speeds (Lss/(Vo²−Vt²) overflows)",
                lss,
            ));
        }
        Ok(Kinematics {
            vt,
            vo,
            lss,
            m,
            kc: (1.0 - m).sqrt(),
            e_complete,
            scale,
        })
    }

    /// Target speed Vt.
    pub fn vt(&self) -> f64 {
        self.vt
    }

    /// Observer speed Vo.
    pub fn vo(&self) -> f64 {
        self.vo
    }

    /// Rod (surveillance) length Lss.
    pub fn lss(&self) -> f64 {
        self.lss
    }

    /// The same kinematics in unit scale: lengths in Lss, times in Lss/Vo (so Vo = Lss = 1
    /// and Vt = Vt/Vo). A distance computed with it times Lss, or a time times Lss/Vo, is
    /// the answer in the caller's units; the elliptic parameter is carried over unchanged,
    /// so the closed forms see exactly the same m in every unit.
    pub fn normalized(&self) -> Kinematics {
        let r = self.ratio();
        Kinematics {
            vt: r,
            vo: 1.0,
            lss: 1.0,
            m: self.m,
            kc: self.kc,
            e_complete: self.e_complete,
            scale: 1.0 / ((1.0 - r) * (1.0 + r)),
        }
    }

    /// Speed ratio Vt/Vo in (0, 1).
    pub fn ratio(&self) -> f64 {
        self.vt / self.vo
    }

    /// The elliptic parameter m = (Vt/Vo)².
    pub fn parameter(&self) -> f64 {
        self.m
    }

    /// The maximal angular rate |ω| (rad per time unit) in `sense` at relative angle θ:
    /// `(√(Vo² − Vt² sin²θ) ∓ Vt cos θ) / Lss`.
    #[inline]
    pub fn max_rate(&self, theta: f64, sense: Sense) -> f64 {
        let (s, c) = theta.sin_cos();
        let root = (self.vo * self.vo - self.vt * self.vt * s * s).sqrt();
        match sense {
            Sense::Positive => (root - self.vt * c) / self.lss,
            Sense::Negative => (root + self.vt * c) / self.lss,
        }
    }

    /// The maximal angular rate |ω| (rad per time unit) in `sense` with the rod at absolute
    /// angle `phi` and the target moving at any velocity `v` with |v| ≤ Vo: the end of the
    /// feasible interval |v + Lss φ̇ u⊥(φ)| ≤ Vo, `(√(Vo² − (v·u(φ))²) ∓ v·u⊥(φ)) / Lss`
    /// (for |v| = Vt this is [`Kinematics::max_rate`] at θ = φ + π/2 − heading).
    #[inline]
    pub fn max_rate_for(&self, v: Vec2, phi: f64, sense: Sense) -> f64 {
        let (s, c) = phi.sin_cos();
        let along = v.x * c + v.y * s;
        let across = -v.x * s + v.y * c;
        let root = (self.vo * self.vo - along * along).max(0.0).sqrt();
        match sense {
            Sense::Positive => (root - across) / self.lss,
            Sense::Negative => (root + across) / self.lss,
        }
    }

    /// E(φ|m), the incomplete elliptic integral of the second kind with this parameter, for
    /// every real amplitude: φ = nπ + r with |r| ≤ π/2 and E(φ|m) = 2n·E(m) + E(r|m).
    #[inline]
    pub fn elliptic_e(&self, phi: f64) -> f64 {
        let (n, r) = reduce_amplitude(phi);
        2.0 * n * self.e_complete + self.elliptic_e_reduced(r.sin(), r.cos())
    }

    /// E(φ|m) for |φ| ≤ π/2 given s = sin φ and c = cos φ ≥ 0 (not necessarily normalised
    /// exactly): Bulirsch's el2(s/c, kc, 1, kc²) where it is accurate, Carlson's form
    /// otherwise.
    fn elliptic_e_reduced(&self, s: f64, c: f64) -> f64 {
        let result = if self.kc >= BULIRSCH_MIN_KC && c > BULIRSCH_EDGE * s.abs() {
            ellip::el2(s / c, self.kc, 1.0, self.kc * self.kc)
        } else {
            // |atan2(s, c)| ≤ π/2 and 0 < m < 1, so m sin²φ < 1.
            ellip::ellipeinc(s.atan2(c).clamp(-FRAC_PI_2, FRAC_PI_2), self.m)
        };
        // With 0 < m < 1 (Kinematics::new) only a NaN amplitude fails: NaN in, NaN out,
        // as for every unchecked evaluation here.
        result.unwrap_or(f64::NAN)
    }

    /// E(b|m) − E(a|m) with a single evaluation of E: both amplitudes are reduced to
    /// [−π/2, π/2] (E(φ + nπ|m) = E(φ|m) + 2n·E(m)), and the addition theorem
    /// E(u) + E(v) = E(σ) + m sin u sin v sin σ, with D = 1 − m sin²u sin²v,
    /// Δ(x) = √(1 − m sin²x), sin σ = (sin u cos v Δ(v) + cos u sin v Δ(u))/D and
    /// cos σ = (cos u cos v − sin u sin v Δ(u) Δ(v))/D, joins E(r_b) and E(−r_a) (E is
    /// odd); |σ| ≤ π. Also avoids the cancellation of E(b) − E(a) for nearby amplitudes.
    pub fn elliptic_e_between(&self, a: f64, b: f64) -> f64 {
        let (na, ra) = reduce_amplitude(a);
        let (nb, rb) = reduce_amplitude(b);
        let m = self.m;
        let (su, cu) = rb.sin_cos();
        let (sv, cv) = (-ra).sin_cos();
        let du = (1.0 - m * su * su).sqrt();
        let dv = (1.0 - m * sv * sv).sqrt();
        let d = 1.0 - m * su * su * sv * sv;
        let sin_sigma = (su * cv * dv + cu * sv * du) / d;
        let cos_sigma = (cu * cv - su * sv * du * dv) / d;
        // E(σ) from sin σ and cos σ; for |σ| > π/2, E(σ) = ±2E(m) − E(±π − σ), whose
        // tangent is sin σ/(−cos σ) (the sign of sin σ, ±0 included, picks the side).
        let e_sigma = if cos_sigma >= 0.0 {
            self.elliptic_e_reduced(sin_sigma, cos_sigma)
        } else {
            sin_sigma.signum() * 2.0 * self.e_complete
                - self.elliptic_e_reduced(sin_sigma, -cos_sigma)
        };
        2.0 * (nb - na) * self.e_complete + e_sigma + m * su * sv * sin_sigma
    }

    /// The time to turn by Δ ≥ 0 from θ₀ in `sense` at the maximal rate, against a target
    /// running straight at full speed: t₊(θ₀ → θ₀+Δ) or t₋(θ₀ → θ₀−Δ).
    ///
    /// Negative or non-finite Δ gives NaN; use [`Kinematics::rotation_time`] for a checked
    /// version.
    #[inline]
    pub fn time(&self, theta0: f64, delta: f64, sense: Sense) -> f64 {
        let a = wrap_pi(theta0);
        self.time_from(a, delta, sense)
    }

    /// [`Kinematics::time`] from θ₀ already shifted into (−π, π] (the shift by a multiple of
    /// 2π changes E by a multiple of 4E(m) and sin not at all).
    #[inline]
    fn time_from(&self, a: f64, delta: f64, sense: Sense) -> f64 {
        if delta == 0.0 {
            return 0.0;
        }
        if delta.is_nan() || delta < 0.0 {
            return f64::NAN;
        }
        if delta < SHORT_ROTATION && delta < self.short_rotation() {
            return self.short_time(a, delta, sense);
        }
        if 1.0 - self.m < near_one::NEAR_ONE_KC2 {
            return self.split_time(a, delta, sense);
        }
        self.closed_time(a, delta, sense)
    }

    /// The closed form of [`Kinematics::time_from`] (Δ > 0 finite), without the short and
    /// near-one routes.
    fn closed_time(&self, a: f64, delta: f64, sense: Sense) -> f64 {
        let b = a + sense.sign() * delta;
        let de = self.elliptic_e_between(a, b);
        // sin b − sin a without cancellation for small Δ.
        let ds = 2.0 * (0.5 * (a + b)).cos() * (0.5 * (b - a)).sin();
        let bracket = match sense {
            Sense::Positive => self.vo * de + self.vt * ds,
            Sense::Negative => self.vt * ds - self.vo * de,
        };
        // Rounding can leave a tiny negative time; clamp it, but let a NaN through.
        let t = self.scale * bracket;
        if t < 0.0 {
            0.0
        } else {
            t
        }
    }

    /// The longest rotation [`Kinematics::short_time`] integrates (at most
    /// [`SHORT_ROTATION`]): an eighth of y = arcosh(1/√m) = ln((1 + kc)/√m), the distance
    /// of the integrand's nearest complex singularity (√(1 − m sin²θ) = 0 at θ = π/2 ± iy)
    /// from the real axis.
    fn short_rotation(&self) -> f64 {
        (((1.0 + self.kc) / self.m.sqrt()).ln() / 8.0).min(SHORT_ROTATION)
    }

    /// [`Kinematics::time_from`] for a short rotation, integrated directly instead of
    /// through θ₀ ± Δ: the closed form differences O(1) values at both ends, so its relative
    /// error grows as ε/Δ, and for Δ of a few ulps of θ₀ it is exact only for the rounded
    /// rotation. With the conjugate (design §2.2) the integrand is smooth,
    ///
    /// ```text
    /// t = Lss/(Vo² − Vt²) · ∫₀^Δ Vo √(1 − m sin²(θ₀ ± s)) ± Vt cos(θ₀ ± s) ds,
    /// ```
    ///
    /// and 8-point Gauss–Legendre in s (weights times Δ/2, so Δ enters exactly) is exact to
    /// rounding: Δ ≤ y/8 puts the nearest singularity 16 half-lengths away, a Bernstein
    /// ellipse of parameter > 32 and an error below 32⁻¹⁶ relative. Each node evaluates
    /// 1/|ω| in the form whose two terms have the same sign (the conjugate above where
    /// ±cos θ ≥ 0, Lss/(√(Vo² − Vt² sin²θ) ∓ Vt cos θ) elsewhere), so nothing cancels even
    /// as Vt/Vo → 1.
    fn short_time(&self, a: f64, delta: f64, sense: Sense) -> f64 {
        let (sign, half) = (sense.sign(), 0.5 * delta);
        let inverse_rate = |theta: f64| {
            let (s, c) = theta.sin_cos();
            let root = (self.vo * self.vo - self.vt * self.vt * s * s).sqrt();
            if sign * c >= 0.0 {
                self.scale * (root + sign * self.vt * c)
            } else {
                self.lss / (root - sign * self.vt * c)
            }
        };
        let integral: f64 = GAUSS_LEGENDRE_8
            .iter()
            .flat_map(|&(x, w)| [(x, w), (-x, w)])
            .map(|(x, w)| w * inverse_rate(a + sign * half * (1.0 + x)))
            .sum();
        half * integral
    }

    /// Checked form of [`Kinematics::time`].
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] when θ₀ or Δ is not finite or Δ < 0.
    pub fn rotation_time(&self, theta0: f64, delta: f64, sense: Sense) -> Result<f64> {
        require_finite(Parameter::Theta0, theta0)?;
        require_finite(Parameter::Delta, delta)?;
        if delta < 0.0 {
            return Err(Error::invalid(
                Parameter::Delta,
                "must be non-negative",
                delta,
            ));
        }
        Ok(self.time(theta0, delta, sense))
    }

    /// The rotation by Δ from θ₀ in `sense`, with time and escape distance.
    #[inline]
    pub fn rotation(&self, theta0: f64, delta: f64, sense: Sense) -> Rotation {
        let a = wrap_pi(theta0);
        self.rotation_from(a, theta0, delta, sense)
    }

    /// [`Kinematics::rotation`] with θ₀ reduced to `a` ∈ (−π, π] and E(a|m) given.
    #[inline]
    fn rotation_from(&self, a: f64, theta0: f64, delta: f64, sense: Sense) -> Rotation {
        let time = self.time_from(a, delta, sense);
        Rotation {
            sense,
            theta0,
            delta,
            time,
            distance: self.vt * time,
        }
    }

    /// The seed paper's bound: the positive sense, from θ₀ to the first angle ≡ θ₁ (mod 2π)
    /// at or after θ₀; θ₁ ≡ θ₀ needs no rotation.
    #[inline]
    pub fn paper(&self, theta0: f64, theta1: f64) -> Rotation {
        self.rotation(theta0, ccw_delta(theta0, theta1), Sense::Positive)
    }

    /// The first arrival at `goal` from θ₀ turning in `sense`.
    #[inline]
    pub fn in_sense(&self, theta0: f64, goal: Goal, sense: Sense) -> Rotation {
        self.rotation(theta0, goal.delta_from(theta0, sense), sense)
    }

    /// The exact straight-line minimum: the faster of the two senses (for a safe arc, each
    /// sense reaches its nearer end first). Ties go to the positive sense, the paper's.
    #[inline]
    pub fn exact(&self, theta0: f64, goal: Goal) -> Rotation {
        let a = wrap_pi(theta0);
        let rotation = |sense| self.rotation_from(a, theta0, goal.delta_from(theta0, sense), sense);
        let (pos, neg) = (rotation(Sense::Positive), rotation(Sense::Negative));
        if neg.time < pos.time {
            neg
        } else {
            pos
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    /// Gauss–Legendre nodes and weights on [−1, 1], by Newton's method on P_n.
    fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
        (0..n)
            .map(|i| {
                let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
                let mut dp = 0.0;
                for _ in 0..100 {
                    let (mut p0, mut p1) = (1.0, x);
                    for k in 2..=n {
                        let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                        p0 = p1;
                        p1 = p2;
                    }
                    dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                    let dx = p1 / dp;
                    x -= dx;
                    if dx.abs() < 1e-16 {
                        break;
                    }
                }
                (x, 2.0 / ((1.0 - x * x) * dp * dp))
            })
            .collect()
    }

    /// ∫ dθ/|ω| over the rotation, by composite 20-point Gauss–Legendre: independent of the
    /// elliptic-integral route.
    fn quadrature_time(k: &Kinematics, theta0: f64, delta: f64, sense: Sense) -> f64 {
        let gl = gauss_legendre(20);
        let panels = 64;
        let h = delta / panels as f64;
        let mut total = 0.0;
        for p in 0..panels {
            let mid = h * (p as f64 + 0.5);
            for &(x, w) in &gl {
                let s = mid + 0.5 * h * x;
                let theta = theta0 + sense.sign() * s;
                total += 0.5 * h * w / k.max_rate(theta, sense);
            }
        }
        total
    }

    /// The hard-coded 8-point rule of [`Kinematics::short_time`] is Newton's.
    #[test]
    fn short_rule_is_gauss_legendre() {
        let mut newton = gauss_legendre(8);
        newton.sort_by(|p, q| p.0.total_cmp(&q.0));
        for (i, &(x, w)) in GAUSS_LEGENDRE_8.iter().enumerate() {
            let (xn, wn) = newton[4 + i];
            assert!((x - xn).abs() < 1e-15 && (w - wn).abs() < 1e-15, "{i}");
        }
    }

    /// Tiny rotations keep their length: down to Δ = 1e-16 rad (a fraction of an ulp of
    /// θ₀ = 3, where rebuilding θ₀ + Δ rounds the rotation itself), the time agrees with
    /// the second-order expansion Δ/ω(θ₀)·(1 − σΔ·ω′(θ₀)/(2ω(θ₀))), ω′ by a central
    /// difference of [`Kinematics::max_rate`], to 1e-13 + (1000 Δ)² relative; and short
    /// rotations up to the switch to the closed form match composite quadrature to 1e-13.
    /// With the closed form throughout, Δ = 1e-16 from θ₀ = −2 takes no time at all.
    #[test]
    fn tiny_rotations_keep_their_length() {
        for ratio in [0.05, 0.5, 0.9, 0.999] {
            let k = Kinematics::new(ratio * 1.3, 1.3, 0.7).unwrap();
            for sense in [Sense::Positive, Sense::Negative] {
                let sign = sense.sign();
                for t0 in [-2.0, 0.0, 0.7, FRAC_PI_2, 3.0] {
                    let w = k.max_rate(t0, sense);
                    let h = 1e-5;
                    let dw = (k.max_rate(t0 + h, sense) - k.max_rate(t0 - h, sense)) / (2.0 * h);
                    for d in [1e-16, 1e-15, 1e-13, 1e-11, 1e-9] {
                        let want = d / w * (1.0 - sign * d * dw / (2.0 * w));
                        let got = k.time(t0, d, sense);
                        let tol = 1e-13 + (1000.0 * d).powi(2);
                        assert!(
                            (got / want - 1.0).abs() <= tol,
                            "{ratio} {sense} {t0} {d}: {got} vs {want}"
                        );
                    }
                    // Beyond the edge the closed form, to its own 1e-10
                    // (`closed_form_matches_quadrature`; 7e-12 at 0.999, θ₀ = −2).
                    let edge = k.short_rotation();
                    for (d, tol) in [
                        (1e-6, 1e-13),
                        (1e-3, 1e-13),
                        (0.999_999 * edge, 1e-13),
                        (1.000_001 * edge, 1e-10),
                    ] {
                        let q = quadrature_time(&k, t0, d, sense);
                        let got = k.time(t0, d, sense);
                        assert!(
                            (got / q - 1.0).abs() <= tol,
                            "{ratio} {sense} {t0} {d}: {got} vs {q}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn closed_form_matches_quadrature() {
        let mut worst: f64 = 0.0;
        let mut ratio = 0.05;
        while ratio < 0.995 {
            let k = Kinematics::new(ratio * 1.3, 1.3, 0.7).unwrap();
            for i0 in (-360..=360).step_by(45) {
                for i1 in (-360..=360).step_by(40) {
                    let t0 = (i0 as f64 + 0.3).to_radians();
                    let t1 = (i1 as f64).to_radians();
                    for sense in [Sense::Positive, Sense::Negative] {
                        let r = k.in_sense(t0, Goal::Angle(t1), sense);
                        if r.delta == 0.0 {
                            continue;
                        }
                        let q = quadrature_time(&k, t0, r.delta, sense);
                        let rel = (r.time - q).abs() / q;
                        worst = worst.max(rel);
                        assert!(
                            rel <= 1e-10,
                            "ratio {ratio} θ0 {i0}° θ1 {i1}° {sense}: closed {} quad {q} rel {rel:e}",
                            r.time
                        );
                    }
                }
            }
            ratio += if ratio < 0.9 { 0.05 } else { 0.03 };
        }
        assert!(worst > 0.0);
    }

    #[test]
    fn elliptic_e_every_amplitude() {
        let k = Kinematics::new(0.8, 1.0, 1.0).unwrap();
        // Quasi-periodicity and oddness against the direct library call.
        for &phi in &[0.3, 1.2, 2.0, 3.5, 7.0, 12.0, -4.0, -9.5] {
            let direct = ellip::ellipeinc(phi, k.parameter()).unwrap();
            assert!(
                (k.elliptic_e(phi) - direct).abs() < 1e-13 * (1.0 + direct.abs()),
                "{phi}"
            );
        }
        assert!((k.elliptic_e(PI) - 2.0 * ellip::ellipe(k.parameter()).unwrap()).abs() < 1e-14);
        // Both evaluation routes (Bulirsch below the kc threshold, Carlson above, Carlson near
        // ±π/2) against the library's Carlson form, densely, edges included.
        for &ratio in &[0.05, 0.5, 0.9, 0.97, 0.99, 0.9999] {
            let k = Kinematics::new(ratio, 1.0, 1.0).unwrap();
            for i in 0..=4000 {
                let phi = -7.0 + 14.0 * i as f64 / 4000.0;
                let direct = ellip::ellipeinc(phi, k.parameter()).unwrap();
                let got = k.elliptic_e(phi);
                assert!(
                    (got - direct).abs() < 1e-14 * (1.0 + direct.abs()),
                    "ratio {ratio} φ {phi}: {got} vs {direct}"
                );
            }
            for phi in [
                FRAC_PI_2,
                -FRAC_PI_2,
                FRAC_PI_2 - 1e-3,
                FRAC_PI_2 - 1.0001e-3,
                1.5 * PI,
            ] {
                let direct = ellip::ellipeinc(phi, k.parameter()).unwrap();
                assert!(
                    (k.elliptic_e(phi) - direct).abs() < 1e-14 * (1.0 + direct.abs()),
                    "{phi}"
                );
            }
        }
    }

    #[test]
    fn elliptic_e_between_matches_the_difference() {
        // The addition theorem against two direct evaluations, every quadrant, several m.
        for &(vt, vo) in &[(0.05, 1.0), (0.5, 1.0), (0.9, 1.0), (0.999, 1.0)] {
            let k = Kinematics::new(vt, vo, 1.0).unwrap();
            for i in 0..=60 {
                for j in 0..=60 {
                    let a = -3.0 * PI + PI * i as f64 / 10.0 + 0.013;
                    let b = -3.0 * PI + PI * j as f64 / 10.0 - 0.007;
                    let want = k.elliptic_e(b) - k.elliptic_e(a);
                    let got = k.elliptic_e_between(a, b);
                    assert!(
                        (got - want).abs() < 1e-13 * (1.0 + want.abs()),
                        "m {} a {a} b {b}: {got} vs {want}",
                        k.parameter()
                    );
                }
            }
            // Nearby amplitudes: no cancellation, E′(φ) = Δ(φ).
            for &a in &[-2.0, -0.3, 0.0, 0.7, 1.5, 2.9] {
                let h = 1e-9;
                let slope = k.elliptic_e_between(a, a + h) / h;
                let delta = (1.0 - k.parameter() * a.sin().powi(2)).sqrt();
                assert!((slope - delta).abs() < 1e-6, "{a}: {slope} vs {delta}");
            }
        }
    }

    #[test]
    fn slow_target_limit() {
        // Vt → 0: t = Lss Δ / Vo.
        let k = Kinematics::new(1e-7, 2.0, 3.0).unwrap();
        for d in [0.1, 1.0, 3.0, 6.0] {
            for s in [Sense::Positive, Sense::Negative] {
                let t = k.time(0.4, d, s);
                let lim = 3.0 * d / 2.0;
                assert!((t - lim).abs() / lim < 1e-6, "{d} {s}: {t} vs {lim}");
            }
        }
    }

    #[test]
    fn non_finite_angles_give_nan_not_a_panic() {
        let k = Kinematics::new(0.5, 1.0, 1.0).unwrap();
        assert!(k.elliptic_e(f64::NAN).is_nan());
        assert!(k.elliptic_e_between(f64::NAN, 1.0).is_nan());
        assert!(k.time(f64::NAN, 1.0, Sense::Positive).is_nan());
        assert!(k.paper(f64::INFINITY, 1.0).time.is_nan());
        assert!(k.exact(0.0, Goal::Angle(f64::NAN)).time.is_nan());
    }

    #[test]
    fn small_rotation_limit() {
        // Small Δθ from θ = 0: t ≈ Lss Δθ / (Vo − Vt) in the positive sense.
        let k = Kinematics::new(0.6, 1.0, 2.0).unwrap();
        for d in [1e-3, 1e-5, 1e-7] {
            let t = k.time(0.0, d, Sense::Positive);
            let lim = 2.0 * d / 0.4;
            assert!((t - lim).abs() / lim < 2.0 * d, "{d}: {t} vs {lim}");
            // Negative sense at θ = 0 uses Vo + Vt.
            let t = k.time(0.0, d, Sense::Negative);
            let lim = 2.0 * d / 1.6;
            assert!((t - lim).abs() / lim < 2.0 * d, "{d}: {t} vs {lim}");
        }
    }

    #[test]
    fn senses_and_paper() {
        let k = Kinematics::new(0.75, 1.0, 1.0).unwrap();
        // Δ ≤ 180°: positive never slower, equal at 180° from the symmetric start.
        for d in 1..=180 {
            let d = (d as f64).to_radians();
            for t0 in [-1.0, 0.0, 0.5, 2.0] {
                let p = k.time(t0, d, Sense::Positive);
                let n = k.time(t0, TAU - d, Sense::Negative);
                assert!(p <= n * (1.0 + 1e-12), "Δ {d} θ0 {t0}");
            }
        }
        // Paper rotates positively to the first θ₁ at or after θ₀.
        let r = k.paper(1.0, 0.5);
        assert_eq!(r.sense, Sense::Positive);
        assert!((r.delta - (TAU - 0.5)).abs() < 1e-12);
        assert_eq!(k.paper(0.3, 0.3 + TAU).time, 0.0);
        // Exact picks the negative sense for a large positive rotation.
        let e = k.exact(0.0, Goal::Angle(-0.5));
        assert_eq!(e.sense, Sense::Negative);
        assert!(e.time < k.paper(0.0, -0.5).time);
    }

    #[test]
    fn safe_arcs() {
        let k = Kinematics::new(0.5, 1.0, 1.0).unwrap();
        let arc = SafeArc::new(1.0, 2.0).unwrap();
        assert_eq!(k.exact(1.5, Goal::Arc(arc)).time, 0.0);
        // From 0: positive reaches 1.0 (start), negative reaches 2.0 going clockwise.
        let e = k.exact(0.0, Goal::Arc(arc));
        assert_eq!(e.sense, Sense::Positive);
        assert!((e.delta - 1.0).abs() < 1e-15);
        // From 3.0: negative reaches 2.0 after 1.0 rad, positive needs 2π − 2.
        let e = k.exact(3.0, Goal::Arc(arc));
        assert_eq!(e.sense, Sense::Negative);
        assert!((e.delta - 1.0).abs() < 1e-15);
        // The arc result is the minimum over both ends, both senses.
        for t0 in [-2.0, 0.0, 2.5, 4.0, 5.5] {
            let best = [1.0, 2.0]
                .iter()
                .flat_map(|&g| {
                    [Sense::Positive, Sense::Negative]
                        .map(|s| k.in_sense(t0, Goal::Angle(g), s).time)
                })
                .fold(f64::INFINITY, f64::min);
            assert!((k.exact(t0, Goal::Arc(arc)).time - best).abs() < 1e-15);
        }
        assert!(SafeArc::new(0.0, 7.0).is_err());
        assert!(SafeArc::new(1.0, 0.5).is_err());
    }

    #[test]
    fn bad_kinematics() {
        assert!(Kinematics::new(1.0, 1.0, 1.0).is_err());
        assert!(Kinematics::new(2.0, 1.0, 1.0).is_err());
        assert!(Kinematics::new(0.5, 1.0, 0.0).is_err());
        assert!(Kinematics::new(0.5, 1.0, -1.0).is_err());
        assert!(Kinematics::new(f64::NAN, 1.0, 1.0).is_err());
        assert!(Kinematics::new(0.5, f64::INFINITY, 1.0).is_err());
        assert!(Kinematics::new(0.0, 1.0, 1.0).is_err());
        match Kinematics::new(1.0, 0.5, 1.0) {
            Err(Error::InvalidParameter { parameter, .. }) => {
                assert_eq!(parameter, crate::error::Parameter::Vo)
            }
            other => panic!("{other:?}"),
        }
    }
}
