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
//! half-period [z₀, z₀ + π] between zeros of cos, |cos θ| = sin t with t = θ − z₀, so the
//! integrand is a function g(sin t) of one of two forms (fast: Lss/(R + Vt sin t); slow:
//! Lss (R + Vt sin t)/(Vo² − Vt²), R = √(Vo² − Vt² + Vt² sin²t)), symmetric about the
//! half-period's middle: every piece is a sum of integrals ∫ g over sub-intervals of
//! [0, π/2] measured from the nearer zero. It is analytic except at t = ±iy, y =
//! arcosh(1/√m) ≈ √(1 − m).
//!
//! # Shells
//!
//! [0, π/2] is cut once per (Vt, Vo, Lss) into dyadic *shells* toward the zero, [b/2, b]
//! with b = π/2, π/4, …, each in two halves ([b/2, 3b/4], [3b/4, b]), down to a core
//! [0, b_J] with b_J ≤ y/8 (J ≤ [`MAX_GRADING`]), and the 8-point Gauss–Legendre integral of
//! both forms over every half-shell and the core is kept ([`Shells`], built once per thread
//! and kinematics, at most 2(2J + 1) ≤ 242 panels). Every panel, and every sub-interval of
//! one, has the nearest singularity at least five half-lengths from its centre: relative
//! error below 1e-15 per panel (a Bernstein ellipse of parameter ≥ 9.9, 9.9⁻¹⁶). An
//! integral over [t₀, t₁] ⊂ [0, π/2] is then the kept half-shells between t₀ and t₁ plus
//! one panel over the part of each end's half-shell: at most two new panels, so one
//! rotation time costs at most 6 panels a half-period (with the slivers of `piece_time`) and
//! 36 in all
//! ([`Kinematics::split_time_counted`], `MAX_PANELS_PER_TIME`), whatever the ratio, where
//! grading every piece toward its ends (the earlier route) took up to 2(2J + 1) panels a
//! half-period (about 120 at one ulp below 1). All terms are positive, so the sum keeps
//! each term's relative error; the shells' values do not depend on the call, so the result
//! is the same whichever thread or order computed them.

use std::cell::RefCell;
use std::f64::consts::{FRAC_PI_2, PI, TAU};
use std::rc::Rc;

use super::{Kinematics, GAUSS_LEGENDRE_8};
use crate::plane::Sense;

/// Below this 1 − m = 1 − (Vt/Vo)² the rotation time is integrated, split at the zeros of
/// cos θ ([module docs](self)): the closed form's relative error there, about ε/(1 − m),
/// would exceed 2.2e-13.
pub(super) const NEAR_ONE_KC2: f64 = 1e-3;

/// The deepest shell: π/2·2⁻⁶⁰ is below y/8 for every m that `Kinematics::new` admits
/// (m ≤ 1 − 2⁻⁵³ gives y ≥ √(1 − m) > 2⁻²⁷).
const MAX_GRADING: usize = 60;

/// The most panels one [`Kinematics::split_time_counted`] evaluates outside the shells:
/// two calls of `pieces_time` (whole turns and the rest), each over at most three
/// half-periods, each split at its middle into two sub-intervals of two panels, and a
/// sliver beyond each of its two zeros.
#[cfg(test)]
pub(super) const MAX_PANELS_PER_TIME: usize = 2 * 3 * (2 * 2 + 2);

/// How many kinematics' shells a thread keeps (a table row uses one).
const KEPT_SHELLS: usize = 4;

/// The two forms of 1/|ω| on a half-period ([module docs](self)).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Form {
    /// sign·cos θ < 0: Lss/(R + Vt sin t).
    Fast,
    /// sign·cos θ ≥ 0: Lss (R + Vt sin t)/(Vo² − Vt²).
    Slow,
}

impl Form {
    /// The form across a zero of cos.
    fn other(self) -> Form {
        match self {
            Form::Fast => Form::Slow,
            Form::Slow => Form::Fast,
        }
    }
}

/// The kept integrals of one kinematics ([module docs](self)): cell k < 2J is a half-shell
/// ((3/4)·b_j, b_j] for k = 2j and (b_j/2, (3/4)·b_j] for k = 2j + 1, b_j = π/2·2⁻ʲ; cell
/// 2J is the core [0, b_J].
#[derive(Debug)]
struct Shells {
    /// (Vt, Vo, Lss) as bits.
    key: [u64; 3],
    /// J.
    levels: usize,
    /// ∫ of the fast form over each cell.
    fast: Vec<f64>,
    /// ∫ of the slow form over each cell.
    slow: Vec<f64>,
}

thread_local! {
    /// The last [`KEPT_SHELLS`] shells this thread built, most recent first.
    static SHELLS: RefCell<Vec<Rc<Shells>>> = const { RefCell::new(Vec::new()) };
}

impl Shells {
    /// The cell's ends (lower, upper).
    fn edges(&self, k: usize) -> (f64, f64) {
        if k == 2 * self.levels {
            return (0.0, shell_top(self.levels));
        }
        let b = shell_top(k / 2);
        let split = 0.75 * b;
        if k.is_multiple_of(2) {
            (split, b)
        } else {
            (0.5 * b, split)
        }
    }

    /// The cell holding t ∈ [0, π/2] (cells are open below, the core closed).
    fn cell(&self, t: f64) -> usize {
        for j in 0..self.levels {
            let b = shell_top(j);
            if t > 0.5 * b {
                return if t > 0.75 * b { 2 * j } else { 2 * j + 1 };
            }
        }
        2 * self.levels
    }

    /// The kept integral over cell k in `form`.
    fn kept(&self, k: usize, form: Form) -> f64 {
        match form {
            Form::Fast => self.fast[k],
            Form::Slow => self.slow[k],
        }
    }
}

/// The low part of π/2: π/2 = `FRAC_PI_2` + this to about 1e-33.
const FRAC_PI_2_LO: f64 = 6.123_233_995_736_766e-17;

/// θ − n·π/2 for an odd n (a zero of cos), against the true π/2, without cancellation next
/// to the zero: n·`FRAC_PI_2` split exactly into its rounding and remainder (`mul_add`),
/// then the low part.
fn from_zero(theta: f64, n: f64) -> f64 {
    let hi = n * FRAC_PI_2;
    let remainder = n.mul_add(FRAC_PI_2, -hi);
    ((theta - hi) - remainder) - n * FRAC_PI_2_LO
}

/// b_j = π/2·2⁻ʲ (exact: a power-of-two multiple).
fn shell_top(j: usize) -> f64 {
    FRAC_PI_2 * 0.5_f64.powi(j as i32)
}

impl Kinematics {
    /// The time to turn by Δ ≥ 0 (finite) from `a` in `sense`, split at the zeros of cos θ
    /// ([module docs](self)); whole turns are timed once and multiplied.
    pub(super) fn split_time(&self, a: f64, delta: f64, sense: Sense) -> f64 {
        self.split_time_counted(a, delta, sense).0
    }

    /// [`Kinematics::split_time`] and the number of quadrature panels it evaluated besides
    /// the shells (at most `MAX_PANELS_PER_TIME`, [module docs](self)).
    pub(super) fn split_time_counted(&self, a: f64, delta: f64, sense: Sense) -> (f64, usize) {
        let shells = self.shells();
        let mut work = 0;
        let turns = (delta / TAU).floor();
        let rest = delta - turns * TAU;
        let whole = if turns > 0.0 {
            turns * self.pieces_time(&shells, a, TAU, sense, &mut work)
        } else {
            0.0
        };
        let time = whole + self.pieces_time(&shells, a, rest, sense, &mut work);
        (time, work)
    }

    /// This kinematics' shells, from the thread's cache or built ([module docs](self)).
    fn shells(&self) -> Rc<Shells> {
        let key = [self.vt.to_bits(), self.vo.to_bits(), self.lss.to_bits()];
        SHELLS.with(|cache| {
            let mut cache = cache.borrow_mut();
            if let Some(i) = cache.iter().position(|s| s.key == key) {
                let s = cache.remove(i);
                cache.insert(0, Rc::clone(&s));
                return s;
            }
            let s = Rc::new(self.build_shells(key));
            cache.insert(0, Rc::clone(&s));
            cache.truncate(KEPT_SHELLS);
            s
        })
    }

    /// Integrates both forms over every cell: J is the least with b_J ≤ y/8.
    fn build_shells(&self, key: [u64; 3]) -> Shells {
        let y = ((1.0 + self.kc) / self.m.sqrt()).ln();
        let levels = (0..MAX_GRADING)
            .find(|&j| shell_top(j) <= y / 8.0)
            .unwrap_or(MAX_GRADING);
        let mut shells = Shells {
            key,
            levels,
            fast: Vec::new(),
            slow: Vec::new(),
        };
        for k in 0..=2 * levels {
            let ends = shells.edges(k);
            shells.fast.push(self.panel(ends, Form::Fast));
            shells.slow.push(self.panel(ends, Form::Slow));
        }
        shells
    }

    /// The time over θ from `a` by Δ ≤ 2π in `sense`, one half-period of cos at a time.
    fn pieces_time(
        &self,
        shells: &Shells,
        a: f64,
        delta: f64,
        sense: Sense,
        work: &mut usize,
    ) -> f64 {
        let sign = sense.sign();
        let b = a + sign * delta;
        let (lo, hi) = (a.min(b), a.max(b));
        // The zeros of cos are π/2 + kπ; start at the first one above lo.
        let mut k = ((lo - FRAC_PI_2) / PI).floor() + 1.0;
        let (mut u, mut total) = (lo, 0.0);
        while u < hi {
            let v = (FRAC_PI_2 + k * PI).min(hi);
            if v > u {
                // Inside (z₀, z₁) cos θ has the sign of cos kπ = (−1)^k.
                let slow = sign * if k.rem_euclid(2.0) == 0.0 { 1.0 } else { -1.0 } >= 0.0;
                let form = if slow { Form::Slow } else { Form::Fast };
                total += self.piece_time(shells, (u, v), k, form, work);
            }
            u = v;
            k += 1.0;
        }
        total
    }

    /// The time over θ ∈ [u, v] inside the half-period between the zeros z₀ = (2k − 1)·π/2
    /// and z₁ = (2k + 1)·π/2 (`k` as in `pieces_time`): the part nearer z₀ and the part
    /// nearer z₁, each measured from its true zero ([`from_zero`]). The float zeros that end
    /// the pieces are off the true ones by up to about 1e-15; an end beyond its true zero
    /// (by that much) adds that sliver in the neighbouring half-period's form.
    fn piece_time(
        &self,
        shells: &Shells,
        (u, v): (f64, f64),
        k: f64,
        form: Form,
        work: &mut usize,
    ) -> f64 {
        // Each end's distance from each zero, computed directly (π minus the distance from
        // the other zero would lose the digits of a short one).
        let (n0, n1) = (2.0 * k - 1.0, 2.0 * k + 1.0);
        let (u0, u1) = (from_zero(u, n0), -from_zero(u, n1));
        let (v0, v1) = (from_zero(v, n0), -from_zero(v, n1));
        let mut total = 0.0;
        for span in [
            (u0.max(0.0), v0.min(FRAC_PI_2)),
            (v1.max(0.0), u1.min(FRAC_PI_2)),
        ] {
            if span.0 < span.1 {
                total += self.within(shells, span, form, work);
            }
        }
        for beyond in [u0, v1] {
            if beyond < 0.0 {
                *work += 1;
                total += self.panel((0.0, (-beyond).min(FRAC_PI_2)), form.other());
            }
        }
        total
    }

    /// ∫ of `form` over t ∈ [t₀, t₁] ⊂ [0, π/2]: the kept cells strictly between the
    /// ends' cells and one panel over each end's part of its cell.
    fn within(&self, shells: &Shells, (t0, t1): (f64, f64), form: Form, work: &mut usize) -> f64 {
        let mut part = |(p, q): (f64, f64), k: usize| {
            if (p, q) == shells.edges(k) {
                shells.kept(k, form)
            } else if p < q {
                *work += 1;
                self.panel((p, q), form)
            } else {
                0.0
            }
        };
        // t₀ on a cell's lower end belongs to the cell below; start in the cell above.
        let (k0, k1) = (shells.cell(t0), shells.cell(t1));
        if k0 == k1 {
            return part((t0, t1), k0);
        }
        let mut total = part((t0, shells.edges(k0).1), k0);
        for k in (k1 + 1..k0).rev() {
            total += shells.kept(k, form);
        }
        total + part((shells.edges(k1).0, t1), k1)
    }

    /// 8-point Gauss–Legendre of `form` over t ∈ [d0, d1] (|cos θ| = sin t).
    fn panel(&self, (d0, d1): (f64, f64), form: Form) -> f64 {
        let (centre, half) = (0.5 * (d0 + d1), 0.5 * (d1 - d0));
        let gap = (self.vo - self.vt) * (self.vo + self.vt);
        let inverse_rate = |t: f64| {
            let along = self.vt * t.sin();
            let root = (gap + along * along).sqrt();
            match form {
                Form::Slow => self.scale * (root + along),
                Form::Fast => self.lss / (root + along),
            }
        };
        let sum: f64 = GAUSS_LEGENDRE_8
            .iter()
            .flat_map(|&(x, w)| [(x, w), (-x, w)])
            .map(|(x, w)| w * inverse_rate(centre + half * x))
            .sum();
        half * sum
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The largest f64 below 1.
    const ONE_ULP_BELOW: f64 = 1.0 - f64::EPSILON / 2.0;

    /// The earlier route, kept as a second computation: each piece graded geometrically
    /// from its middle toward both ends, down to an eighth of the distance from the end to
    /// the nearest singularity, panels evaluated at θ itself. Counts its panels in `work`.
    fn graded_reference(k: &Kinematics, a: f64, delta: f64, sense: Sense, work: &mut usize) -> f64 {
        let sign = sense.sign();
        let b = a + sign * delta;
        let (lo, hi) = (a.min(b), a.max(b));
        let mut j = ((lo - FRAC_PI_2) / PI).floor() + 1.0;
        let (mut u, mut total) = (lo, 0.0);
        while u < hi {
            let v = (FRAC_PI_2 + j * PI).min(hi);
            if v > u {
                let mid = 0.5 * (u + v);
                total += graded(k, mid, u, sign, work) + graded(k, mid, v, sign, work);
            }
            u = v;
            j += 1.0;
        }
        total
    }

    /// ∫ from `from` to `end` of 1/|ω|, graded toward `end`.
    fn graded(k: &Kinematics, from: f64, end: f64, sign: f64, work: &mut usize) -> f64 {
        let (h, dir) = ((from - end).abs(), (from - end).signum());
        let y = ((1.0 + k.kc) / k.m.sqrt()).ln();
        let z = FRAC_PI_2 + ((end - FRAC_PI_2) / PI).round() * PI;
        let reach = (end - z).hypot(y);
        let gap = (k.vo - k.vt) * (k.vo + k.vt);
        let mut at = |d0: f64, d1: f64| {
            *work += 1;
            let (centre, half) = (0.5 * (d0 + d1), 0.5 * (d1 - d0));
            let rate = |theta: f64| {
                let along = sign * k.vt * theta.cos();
                let root = (gap + along * along).sqrt();
                if along >= 0.0 {
                    k.scale * (root + along)
                } else {
                    k.lss / (root - along)
                }
            };
            let sum: f64 = GAUSS_LEGENDRE_8
                .iter()
                .flat_map(|&(x, w)| [(x, w), (-x, w)])
                .map(|(x, w)| w * rate(end + dir * (centre + half * x)))
                .sum();
            half * sum
        };
        let (mut total, mut outer) = (0.0, h);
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

    /// Rotations that start and end anywhere (at zeros of cos, next to them, far from
    /// them), of less and more than a turn, in both senses.
    fn rotations() -> Vec<(f64, f64, Sense)> {
        let starts = [
            -3.0,
            -FRAC_PI_2,
            -FRAC_PI_2 + 1e-9,
            -0.4,
            0.0,
            1.0,
            FRAC_PI_2 - 1e-7,
            2.5,
            PI,
        ];
        let deltas = [0.07, 0.5, 1.3, FRAC_PI_2, PI, 3.0, 4.7, TAU, 6.5, 20.0];
        let mut all = Vec::new();
        for &a in &starts {
            for &delta in &deltas {
                for sense in [Sense::Positive, Sense::Negative] {
                    all.push((a, delta, sense));
                }
            }
        }
        all
    }

    /// The shells against the earlier graded route, a second computation with other panels
    /// (evaluated at θ, where cos θ next to a zero carries the rounding of θ: that route's
    /// own error reaches about 5e-11 one ulp below 1, against an mpmath quadrature), over
    /// every rotation of [`rotations`] at every ratio of the near-one route.
    #[test]
    fn shells_match_the_graded_quadrature() {
        for ratio in [0.9995, 0.999999, 1.0 - 1e-12, ONE_ULP_BELOW] {
            let k = Kinematics::new(ratio, 1.0, 1.0).unwrap();
            for (a, delta, sense) in rotations() {
                let shells = k.split_time(a, delta, sense);
                let graded = graded_reference(&k, a, delta, sense, &mut 0);
                assert!(
                    (shells - graded).abs() <= 1e-10 * graded,
                    "{ratio} {a} {delta} {sense:?}: {shells} vs {graded}"
                );
            }
        }
    }

    /// Against an independent value: mpmath's `quad` at 40 digits of
    /// 1/(√(1 − r² sin²θ) ∓ r cos θ) from the exact f64 inputs, split at the true zeros
    /// of cos and graded toward them. The rotations start and end at, next to (1e-7, 1e-9)
    /// and far from the zeros; the shells agree to 2e-14 where the earlier route was off by
    /// up to 2.6e-11 (0 → −π/2 one ulp below 1).
    #[test]
    fn shells_match_an_mpmath_quadrature() {
        let cases = [
            (
                ONE_ULP_BELOW,
                PI,
                FRAC_PI_2,
                Sense::Positive,
                9.954_060_515_511_537,
            ),
            (
                ONE_ULP_BELOW,
                FRAC_PI_2 - 1e-7,
                0.07,
                Sense::Positive,
                54.863_876_068_905_28,
            ),
            (
                ONE_ULP_BELOW,
                FRAC_PI_2 - 1e-7,
                PI,
                Sense::Negative,
                64.944_117_326_211_32,
            ),
            (
                ONE_ULP_BELOW,
                0.0,
                FRAC_PI_2,
                Sense::Negative,
                9.954_060_523_730_002,
            ),
            (
                ONE_ULP_BELOW,
                -FRAC_PI_2 + 1e-9,
                0.07,
                Sense::Negative,
                22_058_628_063_540.19,
            ),
            (
                ONE_ULP_BELOW,
                -0.4,
                4.7,
                Sense::Positive,
                12_514_767_857_365_961.6,
            ),
            (
                ONE_ULP_BELOW,
                2.5,
                6.5,
                Sense::Negative,
                19_440_511_530_849_316.8,
            ),
            (
                0.999999,
                PI,
                FRAC_PI_2,
                Sense::Positive,
                4.223_740_973_959_353,
            ),
            (
                0.999999,
                FRAC_PI_2 - 1e-7,
                0.07,
                Sense::Positive,
                2.547_835_818_430_263,
            ),
            (
                0.999999,
                FRAC_PI_2 - 1e-7,
                PI,
                Sense::Negative,
                8.447_481_952_918_877,
            ),
            (
                0.999999,
                0.0,
                FRAC_PI_2,
                Sense::Negative,
                4.223_740_973_959_44,
            ),
            (
                0.999999,
                -FRAC_PI_2 + 1e-9,
                0.07,
                Sense::Negative,
                2_451.546_218_726_686,
            ),
            (0.999999, -0.4, 4.7, Sense::Positive, 1_389_427.082_908_745),
            (0.999999, 2.5, 6.5, Sense::Negative, 2_158_346.315_902_633),
        ];
        for (ratio, a, delta, sense, want) in cases {
            let k = Kinematics::new(ratio, 1.0, 1.0).unwrap();
            let got = k.time(a, delta, sense);
            assert!(
                (got - want).abs() <= 2e-14 * want,
                "{ratio} {a} {delta} {sense:?}: {got} vs {want}"
            );
        }
    }

    /// The work of one near-one time is bounded whatever the ratio: at most
    /// `MAX_PANELS_PER_TIME` panels besides the shells (built once, at most 2(2J + 1) with
    /// J ≤ 31 here). The earlier route took up to about 120 a half-period one ulp below 1
    /// (the reference's count is shown in the message).
    #[test]
    fn a_near_one_time_costs_a_bounded_number_of_panels() {
        for ratio in [0.9995, 0.999999, 1.0 - 1e-12, ONE_ULP_BELOW] {
            let k = Kinematics::new(ratio, 1.0, 1.0).unwrap();
            assert!(k.shells().levels <= 31, "{ratio}: {}", k.shells().levels);
            for (a, delta, sense) in rotations() {
                let (_, work) = k.split_time_counted(a, delta, sense);
                let mut earlier = 0;
                graded_reference(&k, a, delta, sense, &mut earlier);
                assert!(
                    work <= MAX_PANELS_PER_TIME,
                    "{ratio} {a} {delta} {sense:?}: {work} panels (earlier route {earlier})"
                );
            }
        }
    }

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
