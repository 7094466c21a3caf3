//! Rotation times for Vt/Vo next to 1, where the closed form loses its digits.
//!
//! On a half-period where the rod turns fast (sign·cos θ < 0: the negative sense while
//! cos θ > 0, the positive sense while cos θ < 0) the closed form's two terms Vo·ΔE and
//! Vt·Δsin have opposite signs and each is about Lss/(Vo²−Vt²), while their difference is
//! O(Lss/Vo): its relative error is about ε/(1 − m) (m = (Vt/Vo)²), 2e-6 at Vt/Vo = 1 − 1e-10
//! and every digit at one ulp below 1 (2.5 for the true 0.8318 of `vigil bound --vt
//! 0.9999999999999999 --theta1-deg -68.54290317287374`). Carlson's E(φ|m) also loses digits
//! for φ next to ±π/2 as m → 1 (E(π/2 − 4e-8 | 1 − 2⁻⁵²) came out 1.0345 for 1.0000), which
//! the closed form's differences between such amplitudes inherit. Below [`NEAR_ONE_KC2`]
//! the rotation is therefore timed by quadrature, split at the zeros of cos θ, of
//!
//! ```text
//! 1/|ω| = Lss/(R − sign·Vt cos θ) = Lss·(R + sign·Vt cos θ)/(Vo² − Vt²),
//! R = √((Vo − Vt)(Vo + Vt) + Vt² cos²θ),
//! ```
//!
//! in the form whose two terms have the same sign (the first where sign·cos θ < 0, the
//! second elsewhere), with R written without the cancellation of Vo² − Vt² sin²θ. On each
//! half-period the integrand is analytic except near its ends, where R vanishes at
//! θ = z ± i·y, z a zero of cos and y = arcosh(1/√m) ≈ √(1 − m). Each half of a piece is
//! graded geometrically toward its end (panels [h/2^(j+1), h/2^j] from the end, each split
//! in two, down to h/2^K ≤ |end − (z ± iy)|/8, so a rotation that starts or ends far from a
//! zero needs few panels), so that every 8-point Gauss–Legendre panel has the nearest
//! singularity at least five half-lengths from its centre: relative error below 1e-15 per
//! panel (a Bernstein ellipse of parameter ≥ 9.9, 9.9⁻¹⁶).

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use super::{Kinematics, GAUSS_LEGENDRE_8};
use crate::plane::Sense;

/// Below this 1 − m = 1 − (Vt/Vo)² the rotation time is integrated, split at the zeros of
/// cos θ ([module docs](self)): the closed form's relative error there, about ε/(1 − m),
/// would exceed 2.2e-13.
pub(super) const NEAR_ONE_KC2: f64 = 1e-3;

/// The deepest grading toward a half-period's end: h/2⁶⁰ is below y/8 for every m that
/// `Kinematics::new` admits (m ≤ 1 − 2⁻⁵³ gives y ≥ √(1 − m) > 2⁻²⁷).
const MAX_GRADING: i32 = 60;

impl Kinematics {
    /// The time to turn by Δ ≥ 0 (finite) from `a` in `sense`, split at the zeros of cos θ
    /// ([module docs](self)); whole turns are timed once and multiplied.
    pub(super) fn split_time(&self, a: f64, delta: f64, sense: Sense) -> f64 {
        let turns = (delta / TAU).floor();
        let rest = delta - turns * TAU;
        let whole = if turns > 0.0 {
            turns * self.pieces_time(a, TAU, sense)
        } else {
            0.0
        };
        whole + self.pieces_time(a, rest, sense)
    }

    /// The time over θ from `a` by Δ ≤ 2π in `sense`, one half-period of cos at a time.
    fn pieces_time(&self, a: f64, delta: f64, sense: Sense) -> f64 {
        let sign = sense.sign();
        let b = a + sign * delta;
        let (lo, hi) = (a.min(b), a.max(b));
        // The zeros of cos are π/2 + kπ; start at the first one above lo.
        let mut k = ((lo - FRAC_PI_2) / PI).floor() + 1.0;
        let (mut u, mut total) = (lo, 0.0);
        while u < hi {
            let v = (FRAC_PI_2 + k * PI).min(hi);
            if v > u {
                total += self.piece_time(u, v, sense);
            }
            u = v;
            k += 1.0;
        }
        total
    }

    /// The time over θ ∈ [u, v] (inside one half-period of cos) in `sense`.
    fn piece_time(&self, u: f64, v: f64, sense: Sense) -> f64 {
        let mid = 0.5 * (u + v);
        self.graded(mid, u, sense) + self.graded(mid, v, sense)
    }

    /// ∫ between `from` and `end` of the fast integrand, graded geometrically toward `end`.
    fn graded(&self, from: f64, end: f64, sense: Sense) -> f64 {
        let (h, dir) = ((from - end).abs(), (from - end).signum());
        // The integrand's singularities nearest `end`: z ± iy at the zero z of cos nearest
        // to it; grading stops once the panel at `end` is within an eighth of that distance.
        let y = ((1.0 + self.kc) / self.m.sqrt()).ln();
        let z = FRAC_PI_2 + ((end - FRAC_PI_2) / PI).round() * PI;
        let reach = (end - z).hypot(y);
        let at = |d0: f64, d1: f64| self.panel(end, dir, (d0, d1), sense);
        let mut total = 0.0;
        let mut outer = h;
        for _ in 0..MAX_GRADING {
            if outer <= reach / 8.0 {
                break;
            }
            let (inner, split) = (0.5 * outer, 0.75 * outer);
            total += at(inner, split) + at(split, outer);
            outer = inner;
        }
        total + at(0.0, outer)
    }

    /// 8-point Gauss–Legendre of the fast integrand over θ = `end` + `dir`·d, d ∈ [d0, d1].
    fn panel(&self, end: f64, dir: f64, (d0, d1): (f64, f64), sense: Sense) -> f64 {
        let sign = sense.sign();
        let (centre, half) = (0.5 * (d0 + d1), 0.5 * (d1 - d0));
        let gap = (self.vo - self.vt) * (self.vo + self.vt);
        // 1/|ω| = Lss/(root − sign·Vt cos θ) = Lss (root + sign·Vt cos θ)/(Vo² − Vt²): the
        // form whose two terms have the same sign.
        let inverse_rate = |theta: f64| {
            let along = sign * self.vt * theta.cos();
            let root = (gap + along * along).sqrt();
            if along >= 0.0 {
                self.scale * (root + along)
            } else {
                self.lss / (root - along)
            }
        };
        let sum: f64 = GAUSS_LEGENDRE_8
            .iter()
            .flat_map(|&(x, w)| [(x, w), (-x, w)])
            .map(|(x, w)| w * inverse_rate(end + dir * (centre + half * x)))
            .sum();
        half * sum
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The largest f64 below 1.
    const ONE_ULP_BELOW: f64 = 1.0 - f64::EPSILON / 2.0;

    /// Where the closed form holds (1 − m ≥ 1e-2: relative error about 2e-14), the split
    /// route and the closed form agree: two computations, one through elliptic integrals,
    /// one by graded quadrature on the fast half-periods.
    #[test]
    fn split_route_matches_the_closed_form_where_it_holds() {
        for ratio in [0.3, 0.9, 0.99] {
            let k = Kinematics::new(ratio, 1.0, 1.0).unwrap();
            for a in [-3.0, -FRAC_PI_2, -0.4, 0.0, 1.0, 2.5, 3.1] {
                for delta in [0.07, 0.5, 1.3, 3.0, 4.7, 6.5, 20.0] {
                    for sense in [Sense::Positive, Sense::Negative] {
                        let closed = k.closed_time(a, delta, sense);
                        let split = k.split_time(a, delta, sense);
                        assert!(
                            (split - closed).abs() <= 1e-12 * closed,
                            "{ratio} {a} {delta} {sense:?}: {split} vs {closed}"
                        );
                    }
                }
            }
        }
    }

    /// At Vt/Vo one ulp below 1 the fast rotation 0 → −x (negative sense) takes
    /// Lss/Vo · ½ ln(sec x + tan x) + O(1 − Vt/Vo) (at Vt = Vo the rate is 2 Vo cos θ/Lss),
    /// and so does π → π + x in the positive sense (the O(1 − Vt/Vo) term, about
    /// (1 − m)/(16 cos²x) absolute, is below 1e-15 up to x = 1.5). The closed form gave 2.5
    /// for the 0.8318 of x = 68.54°.
    #[test]
    fn fast_rotations_one_ulp_below_one_have_their_limit() {
        let k = Kinematics::new(ONE_ULP_BELOW, 1.0, 1.0).unwrap();
        for x in [0.2, 1.0, 1.1963_f64, 1.5] {
            let want = 0.5 * (1.0 / x.cos() + x.tan()).ln();
            for (a, sense) in [(0.0, Sense::Negative), (PI, Sense::Positive)] {
                let got = k.time(a, x, sense);
                assert!(
                    (got - want).abs() <= 1e-12 * want,
                    "{x} {sense:?}: {got} vs {want}"
                );
            }
        }
    }

    /// A slow half-period and a long rotation through slow and fast ones, one ulp below 1:
    /// the half-period −π/2 → π/2 in the positive sense takes Lss·2(Vo E(m) + Vt)/(Vo² − Vt²)
    /// (the closed form between the ends, where sin θ and E(θ|m) are exact), and the paper's
    /// rotation 0 → 291.457° (360° − 68.543°) took 9631472528093498.1357 by mpmath at 60
    /// digits (`mp.quad` of 1/(√(1 − r² sin²θ) − r cos θ) split at the zeros of cos, r = 1 −
    /// 2⁻⁵³). The closed form's E between 270° and 291.457° came out 0.1038 for 0.0693.
    #[test]
    fn slow_half_periods_one_ulp_below_one() {
        let k = Kinematics::new(ONE_ULP_BELOW, 1.0, 1.0).unwrap();
        let want = k.scale * 2.0 * (k.e_complete + k.vt);
        let got = k.time(-FRAC_PI_2, PI, Sense::Positive);
        assert!((got - want).abs() <= 1e-13 * want, "{got} vs {want}");
        let paper = k.time(0.0, 291.45709682712624_f64.to_radians(), Sense::Positive);
        let want = 9_631_472_528_093_498.135_7;
        assert!((paper - want).abs() <= 1e-13 * want, "{paper} vs {want}");
    }

    /// Either side of the switch (1 − m = 1e-3) the two routes give the same time to
    /// rounding of the closed form there (ε/(1 − m) ≈ 2e-13).
    #[test]
    fn the_switch_is_continuous() {
        let below = (1.0 - NEAR_ONE_KC2 * (1.0 + 1e-9)).sqrt();
        let k = Kinematics::new(below, 1.0, 1.0).unwrap();
        for (a, delta) in [(0.0, 1.2), (0.3, 2.0), (-2.0, 5.0)] {
            for sense in [Sense::Positive, Sense::Negative] {
                let (closed, split) = (k.closed_time(a, delta, sense), k.time(a, delta, sense));
                assert!(
                    (split - closed).abs() <= 1e-11 * closed,
                    "{split} vs {closed}"
                );
            }
        }
    }
}
