//! Angle arithmetic shared by every module: wrapping, counter-clockwise differences and the
//! tolerance under which two angles count as equal (mod 2π).
//!
//! Angles are radians throughout the library; the command line speaks degrees.

use std::f64::consts::TAU;

/// Two angles closer than this (mod 2π) are the same angle: a rotation shorter than
/// `ANGLE_EPS` radians is no rotation. It absorbs the rounding of degree-to-radian
/// conversions such as −350° → 10° (a full turn that should read as none); it is far below
/// anything a rod can resolve (1e-12 rad at Lss = 1 km is a nanometre).
pub const ANGLE_EPS: f64 = 1e-12;

/// `deg` degrees in radians, whole turns taken off first when |deg| > 360: `deg % 360` is
/// exact in floating point, whereas π/180 times a huge angle is not, so that
/// 1.000000000000002e18° lands on the angle it names (40°), not on whatever the rounding of
/// the product leaves. Angles of at most one turn convert as `to_radians` does.
#[inline]
pub fn radians(deg: f64) -> f64 {
    if deg.abs() <= 360.0 {
        deg.to_radians()
    } else {
        (deg % 360.0).to_radians()
    }
}

/// Wraps `a` into [0, 2π).
#[inline]
pub fn wrap_2pi(a: f64) -> f64 {
    if (0.0..TAU - ANGLE_EPS).contains(&a) {
        return a;
    }
    let r = a.rem_euclid(TAU);
    if r >= TAU - ANGLE_EPS {
        0.0
    } else {
        r
    }
}

/// Wraps `a` into (−π, π].
#[inline]
pub fn wrap_pi(a: f64) -> f64 {
    if a > -std::f64::consts::PI && a <= std::f64::consts::PI {
        return a;
    }
    let r = wrap_2pi(a);
    if r > std::f64::consts::PI {
        r - TAU
    } else {
        r
    }
}

/// The counter-clockwise rotation from `from` to `to`, in [0, 2π): the Δ such that
/// `from + Δ ≡ to (mod 2π)`. Differences within [`ANGLE_EPS`] of a whole turn are 0.
#[inline]
pub fn ccw_delta(from: f64, to: f64) -> f64 {
    let d = wrap_2pi(to - from);
    if d <= ANGLE_EPS {
        0.0
    } else {
        d
    }
}

/// True when `a` lies on the closed counter-clockwise arc from `start` spanning `len`
/// radians (0 ≤ len ≤ 2π), with [`ANGLE_EPS`] slack at both ends.
#[inline]
pub fn on_arc(a: f64, start: f64, len: f64) -> bool {
    len >= TAU - ANGLE_EPS || {
        let d = wrap_2pi(a - start);
        d <= len + ANGLE_EPS || d >= TAU - ANGLE_EPS
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn full_turns_read_as_none() {
        assert_eq!(radians(90.0), 90f64.to_radians());
        assert_eq!(radians(1.000000000000002e18), 168f64.to_radians());
        assert_eq!(radians(-370.0), (-10f64).to_radians());
        let a = (-350f64).to_radians();
        let b = 10f64.to_radians();
        assert_eq!(ccw_delta(a, b), 0.0);
        assert_eq!(ccw_delta(0.0, TAU), 0.0);
        assert!((ccw_delta(0.0, -0.5) - (TAU - 0.5)).abs() < 1e-15);
        assert!((ccw_delta(1.0, 2.5) - 1.5).abs() < 1e-15);
    }

    #[test]
    fn wrapping_ranges() {
        for k in -20..20 {
            let a = k as f64 * 0.77;
            let w = wrap_2pi(a);
            assert!((0.0..TAU).contains(&w));
            let p = wrap_pi(a);
            assert!(p > -std::f64::consts::PI - 1e-15 && p <= std::f64::consts::PI);
            assert!(((a - w) / TAU - ((a - w) / TAU).round()).abs() < 1e-12);
        }
    }

    #[test]
    fn arcs() {
        assert!(on_arc(0.1, 6.0, 1.0));
        assert!(!on_arc(1.0, 6.0, 1.0));
        assert!(on_arc(3.0, 0.0, TAU));
        assert!(on_arc(6.0, 6.0, 0.0));
    }
}
