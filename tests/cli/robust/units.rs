//! The kernel in units of Lss: the same problem in other units gives the same answer, scaled,
//! promptly.

use std::time::Duration;

use serde_json::Value;

use super::run_within;

/// The long property run's hang took more than 100 s; the fixed binary answers in about
/// 1.5 s. A loaded CI machine gets twenty times that.
const PROMPT: Duration = Duration::from_secs(30);

/// `vigil game` on the free-space problem of `speeds` (vt, vo, lss) at θ₀ = `theta0`,
/// θ₁ = 0 on an 11 × 11 × 64 grid, within [`PROMPT`], as JSON.
fn game(speeds: [&str; 3], theta0: &str) -> Value {
    let args = [
        "game",
        "--grid",
        "11",
        "--angles",
        "64",
        "--vt",
        speeds[0],
        "--vo",
        speeds[1],
        "--lss",
        speeds[2],
        "--theta0-deg",
        theta0,
        "--theta1-deg",
        "0",
        "--format",
        "json",
    ];
    let r = run_within(&args, PROMPT);
    assert_eq!(r.code, Some(0), "vigil {args:?}: {}", r.stderr);
    serde_json::from_str(&r.stdout).unwrap()
}

fn num(doc: &Value, path: &[&str]) -> f64 {
    let v = path.iter().fold(doc, |v, k| &v[*k]);
    v.as_f64()
        .unwrap_or_else(|| panic!("{path:?} not a number in {doc}"))
}

/// `a` (in units where Lss = `s`) is `b` (Lss = 1) × `s`: the closed-form and exact
/// distances to 1e-9, the kernel's cell to 1e-12 and its L* to one cell (it is read off the
/// grid to that resolution).
fn same_scaled(a: &Value, b: &Value, s: f64) {
    for path in [
        &["straight", "distance"][..],
        &["paper", "distance"],
        &["fixed_sense", "distance"],
        &["antagonistic", "lower"],
        &["guaranteed", "upper"],
    ] {
        let (x, y) = (num(a, path), num(b, path) * s);
        assert!((x - y).abs() <= 1e-9 * y.abs(), "{path:?}: {x} against {y}");
    }
    let cell = num(a, &["kernel", "resolution", "cell"]);
    let other = num(b, &["kernel", "resolution", "cell"]) * s;
    assert!(
        (cell - other).abs() <= 1e-12 * other,
        "cell {cell} against {other}"
    );
    let (x, y) = (
        num(a, &["kernel", "distance"]),
        num(b, &["kernel", "distance"]) * s,
    );
    assert!(
        (x - y).abs() <= cell,
        "kernel L* {x} against {y} (cell {cell})"
    );
    assert_eq!(a["kernel"]["resolution"]["converged"], true, "{a}");
}

/// The long property run's hang: Vt/Vo = 1e-38 at Lss = 1e41, a rotation of more than a
/// turn. The kernel's values were `f32` in file units, its ring beyond `f32::MAX`, and the
/// sweeps never settled (100,000 of them). In units of Lss it is the Vt → 0 limit at
/// Lss = 1, and a rotation of −445.65° is that of −85.65°.
#[test]
fn the_game_at_a_speed_ratio_of_1e_minus_38_and_lss_1e41_returns_the_scaled_answer() {
    let theta0 = "-445.6525071834825";
    let hang = game(["0.01", "1e36", "1e41"], theta0);
    let unit = game(["0.01", "1e36", "1"], theta0);
    same_scaled(&hang, &unit, 1e41);
    // The same speed ratio stated as Vt = 1e-38, Vo = 1, and the rotation less a turn.
    let stated = game(["1e-38", "1", "1"], theta0);
    same_scaled(&stated, &unit, 1.0);
    let less_a_turn = game(["0.01", "1e36", "1e41"], "-85.6525071834825");
    same_scaled(&less_a_turn, &hang, 1.0);
    // The Vt → 0 limit: the straight-line distance is Vt·Lss·Δ/Vo to first order.
    let delta = 85.6525071834825f64.to_radians();
    let limit = 1e-38 * 1e41 * delta;
    let straight = num(&hang, &["straight", "distance"]);
    assert!(
        (straight - limit).abs() <= 1e-9 * limit,
        "{straight} against {limit}"
    );
}
