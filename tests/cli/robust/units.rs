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
    // Paper and fixed sense are equal in exact arithmetic here (Vt → 0): the flag must not
    // be decided by rounding, which differs between the units.
    assert_eq!(
        a["paper_unsafe"], b["paper_unsafe"],
        "paper_unsafe: {a} against {b}"
    );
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

/// `problems/pillar.toml` with every length and speed × `s` (times unchanged), its numbers
/// written as Rust prints the products.
fn pillar_times(s: f64, tag: &str) -> String {
    let p = |x: f64| format!("{:?}", x * s);
    let square = |x0: f64, y0: f64, x1: f64, y1: f64| {
        format!(
            "[[{}, {}], [{}, {}], [{}, {}], [{}, {}]]",
            p(x0),
            p(y0),
            p(x1),
            p(y0),
            p(x1),
            p(y1),
            p(x0),
            p(y1)
        )
    };
    let text = format!(
        "name = \"pillar\"\nvt = {}\nvo = {}\nlss = {}\n[boundary]\nvertices = {}\n\
         [[obstacles]]\nvertices = {}\n",
        p(1.0),
        p(2.0),
        p(1.0),
        square(0.0, 0.0, 8.0, 6.0),
        square(3.0, 2.0, 5.0, 4.0)
    );
    let path = super::problem_file(&format!("pillar-{tag}.toml"), &text);
    path.to_str().unwrap().to_string()
}

/// `vigil synthesize FILE` as JSON, at cell `cell` (file units) and `angles` when given,
/// else at the default resolution (cell Lss/8, 96 angles).
fn synthesize(file: &str, resolution: Option<(f64, &str)>) -> Value {
    let mut args = vec!["synthesize".to_string(), file.to_string()];
    if let Some((cell, angles)) = resolution {
        args.extend([
            "--cell".into(),
            format!("{cell:?}"),
            "--angles".into(),
            angles.into(),
        ]);
    }
    args.extend(["--format".into(), "json".into()]);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let r = run_within(&args, Duration::from_secs(300));
    assert_eq!(r.code, Some(0), "vigil {args:?}: {}", r.stderr);
    serde_json::from_str(&r.stdout).unwrap()
}

/// The pillar room in metres and × `s` at `resolution` (cell in metres, angles) keeps the
/// same nodes (equal kept and keepable fractions over the same lattice, so equal counts) and
/// the same start, scaled, to 1e-12.
fn same_kernel_in_other_units(s: f64, resolution: Option<(f64, &str)>) {
    let metres = synthesize("problems/pillar.toml", resolution);
    let scaled = resolution.map(|(cell, angles)| (cell * s, angles));
    let other = synthesize(&pillar_times(s, &s.to_string()), scaled);
    for key in ["kept_fraction", "keepable_fraction"] {
        assert_eq!(metres[key], other[key], "{key} at × {s}");
    }
    let (a, b) = (&metres["start"], &other["start"]);
    for key in ["x", "y", "margin"] {
        let (x, y) = (num(a, &[key]) * s, num(b, &[key]));
        assert!(
            (x - y).abs() <= 1e-12 * x.abs().max(s),
            "start {key} × {s}: {x} {y}"
        );
    }
    for key in ["rod_angle_deg", "time_to_loss"] {
        let (x, y) = (num(a, &[key]), num(b, &[key]));
        assert!(
            (x - y).abs() <= 1e-12 * x.abs(),
            "start {key} × {s}: {x} {y}"
        );
    }
    let (r, q) = (&metres["resolution"], &other["resolution"]);
    for key in ["cell", "threshold", "cap"] {
        let (x, y) = (num(r, &[key]) * s, num(q, &[key]));
        assert!((x - y).abs() <= 1e-12 * x, "{key} × {s}: {x} {y}");
    }
    for key in ["nx", "ny", "sweeps"] {
        assert_eq!(r[key], q[key], "{key} × {s}");
    }
}

/// The surveillance kernel in units of Lss: the pillar room in metres, in millimetres
/// (× 1000) and × 0.3048 (not a power of two), at cell Lss/4 and 48 angles (in the file's
/// units the kept fractions differed there as at the default resolution, where they were
/// 0.8956331 in metres and 0.8956374 in millimetres; the coarser grid takes an eighth of the
/// time).
#[test]
fn the_surveillance_kernel_does_not_depend_on_the_units() {
    for s in [1000.0, 0.3048] {
        same_kernel_in_other_units(s, Some((0.25, "48")));
    }
}
