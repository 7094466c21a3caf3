//! Issue 12's examples at extreme scales: a rod longer than the room, and a problem file in
//! tiny units or at a tiny speed ratio.

use std::fs;

use super::{finite, problem_file, scale_numbers};

/// Issue 12's class 4 example: the pillar room (8 × 6, diameter 10) with Lss = 1e11. No rod
/// that long fits anywhere in it, so no rod angle is free at any point (arcs empty) and no
/// strategy exists; `arcs` reported 0°–90° and `decompose` 0 regions with
/// "strategy-may-exist".
#[test]
fn a_rod_longer_than_the_room_fits_nowhere() {
    let text = fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/pillar.toml"),
    )
    .unwrap();
    let long = problem_file("long-rod.toml", &text.replace("lss = 1.0", "lss = 1e11"));
    let file = long.to_str().unwrap();
    for at in ["1,1", "7,5", "4,1", "0.5,5.5"] {
        let out = finite(&["arcs", file, "--at", at, "--format", "json"]);
        let doc: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert_eq!(doc["lss"], 1e11, "{out}");
        assert_eq!(
            doc["arcs"].as_array().map(Vec::len),
            Some(0),
            "at {at}: {out}"
        );
    }
    let out = finite(&["decompose", file, "--format", "json"]);
    let doc: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(doc["decision"], "no-strategy", "{out}");
    assert_eq!(doc["cells"], 0, "{out}");
}

/// Issue 12's class 1 examples: `convex-corner.toml` with every length and speed × 1e-12
/// (it failed in Clarabel with DualInfeasible), through `table FILE`: the same rows, every
/// position and distance × 1e-12 (to 1e-9), angles, senses and outcomes equal; and
/// Vt/Vo = 1e-12 (InsufficientProgress) through `bound`: the exact distance is the Vt → 0
/// limit Vt·Lss·Δ/Vo (Δ = π/2, first order; the next term is O((Vt/Vo)²)) and the SOCP's
/// bracket holds it.
#[test]
fn the_convex_corner_in_tiny_units_and_a_tiny_speed_ratio_are_results() {
    let text = fs::read_to_string("problems/convex-corner.toml").unwrap();
    let scaled: Vec<String> = text
        .lines()
        .map(|l| {
            match ["vertices", "lss", "target =", "vt", "vo"]
                .iter()
                .any(|k| l.starts_with(k))
            {
                true => scale_numbers(l, 1e-12),
                false => l.to_string(),
            }
        })
        .collect();
    let tiny = problem_file("convex-tiny.toml", &scaled.join("\n"));
    let rows = |file: &str| {
        let args = [
            "table",
            file,
            "--point",
            "0",
            "--heading-deg",
            "0,90",
            "--format",
            "csv",
        ];
        finite(&args)
            .lines()
            .map(str::to_string)
            .collect::<Vec<_>>()
    };
    let (unit, small) = (
        rows("problems/convex-corner.toml"),
        rows(tiny.to_str().unwrap()),
    );
    assert_eq!(unit.len(), small.len());
    assert!(unit.len() > 5, "{unit:?}");
    let header: Vec<&str> = unit[0].split(',').collect();
    for (a, b) in unit.iter().zip(&small).skip(1) {
        for ((name, x), y) in header.iter().zip(a.split(',')).zip(b.split(',')) {
            let lengths = *name == "x" || *name == "y" || name.ends_with("_distance");
            match (x.parse::<f64>(), y.parse::<f64>()) {
                (Ok(x), Ok(y)) if lengths => assert!(
                    (y - 1e-12 * x).abs() <= 1e-9 * (1e-12 * x).abs(),
                    "{name}: {a} / {b}"
                ),
                _ => assert_eq!(x, y, "{name}: {a} / {b}"),
            }
        }
    }
    let args = ["bound", "--vt", "1e-12", "--vo", "1", "--lss", "1"];
    let args = [
        &args[..],
        &[
            "--theta0-deg",
            "0",
            "--theta1-deg",
            "90",
            "--format",
            "json",
        ],
    ];
    let doc: serde_json::Value = serde_json::from_str(&finite(&args.concat())).unwrap();
    let limit = 1e-12 * std::f64::consts::FRAC_PI_2;
    let exact = doc["exact"]["distance"].as_f64().unwrap();
    assert!(
        (exact - limit).abs() <= 1e-9 * limit,
        "{exact} against {limit}"
    );
    let (lo, up) = (
        doc["socp"]["lower"]["distance"].as_f64().unwrap(),
        doc["socp"]["upper"]["distance"].as_f64().unwrap(),
    );
    assert!(
        lo <= exact * (1.0 + 1e-9) && exact <= up * (1.0 + 1e-9),
        "{lo} {exact} {up}"
    );
}
