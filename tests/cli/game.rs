//! `vigil game` end to end: the free-space game in JSON (fields and the ordering of the
//! bounds), `vigil game FILE --compare` on a problem file (CSV, JSON, SVG), and bad input.
//! Small grids keep each run to a few seconds; the tolerances come from the resolution each
//! run reports.

use crate::common::*;

use std::path::PathBuf;

/// The fields the issue lists, the ordering straight ≤ antagonistic ≤ kernel ≤ fixed sense ≤
/// guaranteed with the kernel within its read-out error of the exact bracket [antagonistic,
/// fixed sense] — at most a quarter of its reported cell below it and an eighth above (the
/// tolerances of `game::tests::ordering_of_every_bound`) — `straight` equal to `vigil
/// bound`'s exact distance, and `paper_unsafe` saying what the numbers say. The first case
/// is the README's example (`--grid 41`).
#[test]
fn free_space_game_json_has_the_fields_and_the_ordering() {
    for (vt, t0, t1, grid) in [("0.5", "0", "90", "41"), ("0.75", "90", "270", "25")] {
        let common = [
            "--vt",
            vt,
            "--vo",
            "1",
            "--lss",
            "1",
            "--theta0-deg",
            t0,
            "--theta1-deg",
            t1,
        ];
        let mut args = vec!["game"];
        args.extend(common);
        args.extend(["--grid", grid, "--format", "json"]);
        let g = json(&args);
        let straight = num(&g["straight"]["distance"]);
        let paper = num(&g["paper"]["distance"]);
        let fixed = num(&g["fixed_sense"]["distance"]);
        let anta = num(&g["antagonistic"]["lower"]);
        let kernel = num(&g["kernel"]["distance"]);
        let upper = num(&g["guaranteed"]["upper"]);
        let res = &g["kernel"]["resolution"];
        let cell = num(&res["cell"]);
        assert_eq!(res["nodes"].as_u64().unwrap(), grid.parse::<u64>().unwrap());
        assert!(res["converged"].as_bool().unwrap());
        assert!(cell > 0.0 && num(&res["angle_cell_deg"]) > 0.0);
        let ctx = format!("vt {vt}, θ {t0} → {t1}: {g}");
        assert!(straight <= anta * (1.0 + 1e-3), "{ctx}");
        assert!(anta <= kernel + 0.25 * cell, "{ctx}");
        assert!(kernel <= fixed + 0.125 * cell, "{ctx}");
        assert!(fixed <= upper * (1.0 + 1e-9), "{ctx}");
        let beaten = paper < fixed * (1.0 - 1e-9);
        assert_eq!(g["paper_unsafe"].as_bool().unwrap(), beaten, "{ctx}");
        assert!(!g["fixed_sense"]["path"].as_array().unwrap().is_empty());
        assert!(!g["antagonistic"]["path"].as_array().unwrap().is_empty());

        let mut args = vec!["bound"];
        args.extend(common);
        args.extend(["--format", "json"]);
        let b = json(&args);
        assert_eq!(num(&b["exact"]["distance"]), straight, "{ctx}");
        assert_eq!(num(&b["paper"]["distance"]), paper, "{ctx}");
    }
}

/// A small grid: 21 nodes per side; the φ nodes are raised to span the rotation anyway.
const COMPARE: [&str; 7] = [
    "game",
    "problems/convex-corner.toml",
    "--compare",
    "--grid",
    "21",
    "--angles",
    "64",
];

fn compare_args<'a>(extra: &[&'a str]) -> Vec<&'a str> {
    let mut args: Vec<&str> = COMPARE.to_vec();
    args.extend(extra);
    args
}

/// Every angle of the free-space game's JSON is in degrees under a `_deg` key: the
/// fixed-sense path turns the rod from θ₀ = 0° to θ₁ = 90°.
#[test]
fn free_space_game_json_speaks_degrees() {
    let g = json(&[
        "game",
        "--vt",
        "0.5",
        "--vo",
        "1",
        "--lss",
        "1",
        "--theta0-deg",
        "0",
        "--theta1-deg",
        "90",
        "--grid",
        "21",
        "--format",
        "json",
    ]);
    fn keys(v: &serde_json::Value, out: &mut Vec<String>) {
        match v {
            serde_json::Value::Object(m) => {
                for (k, x) in m {
                    out.push(k.clone());
                    keys(x, out);
                }
            }
            serde_json::Value::Array(a) => a.iter().for_each(|x| keys(x, out)),
            _ => {}
        }
    }
    let mut all = Vec::new();
    keys(&g, &mut all);
    for bare in [
        "phi", "heading", "normal", "delta", "theta0", "theta1", "rotation",
    ] {
        assert!(
            !all.iter().any(|k| k == bare),
            "key `{bare}` without its unit"
        );
    }
    let path = g["fixed_sense"]["path"].as_array().unwrap();
    assert_eq!(num(&path[0]["phi_deg"]), 0.0);
    assert!((num(&path[path.len() - 1]["phi_deg"]) - 90.0).abs() < 1e-9);
    assert!(num(&path[0]["heading_deg"]).abs() <= 360.0);
    let normal = num(&g["fixed_sense"]["normal_deg"]);
    assert!(normal > 1.0 && normal <= 360.0, "{normal}");
}

/// `--compare --format json --svg`: one row per escape point with the straight-line and
/// kernel numbers, L* never more than a cell below the straight-line number, flags that say
/// what the numbers say, the obstacle bracket L_obs ≤ L* (+ one cell); the SVG is well-formed with an `<svg>` root and draws the loci.
/// The CSV of a second run carries the same numbers (the output is deterministic).
#[test]
fn compare_on_the_convex_corner_in_json_csv_and_svg() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("game-compare");
    let svg_path = dir.join("corner.svg");
    let _ = std::fs::remove_file(&svg_path);
    let svg_arg = svg_path.to_str().unwrap();
    let j = json(&compare_args(&["--format", "json", "--svg", svg_arg]));
    assert_eq!(j["input"]["problem"], "convex-corner");
    let points = j["points"].as_array().unwrap();
    assert_eq!(points.len(), 4);
    for p in points {
        let s = num(&p["straight"]["distance"]);
        let paper = num(&p["paper"]["distance"]);
        let l = num(&p["kernel"]["distance"]);
        let cell = num(&p["kernel"]["resolution"]["cell"]);
        assert!(l >= s - cell, "{p}");
        assert_eq!(p["straight_below_kernel"].as_bool().unwrap(), s < l - cell);
        assert_eq!(p["paper_below_kernel"].as_bool().unwrap(), paper < l - cell);
        assert!(num(&p["approach"]["ray"]) >= num(&p["approach"]["distance"]));
        // L_obs among the walls for the same approach: at least the free-space number, and a
        // straight target is one of the kernel's paths, so L_obs ≤ L* (+ one cell).
        let o = &p["obstacle"];
        assert_eq!(o["outcome"], "bracket", "{p}");
        let (lo, up) = (num(&o["lower"]), num(&o["upper"]));
        assert!(lo >= s - 1e-9 && lo <= up, "{p}");
        assert!(lo <= l + cell, "L_obs {lo} above L* {l} + {cell}");
        // The antagonistic bound among walls: the straight run is a candidate, and it is a
        // lower bound on L* (to a cell); its path ends at the escape point.
        let w = &p["antagonistic_walls"];
        let anta = num(&w["lower"]);
        assert!(anta >= lo && anta <= l + cell, "among walls {anta}: {p}");
        let path = w["path"].as_array().unwrap();
        let end = &path[path.len() - 1];
        assert!((num(&end[0]) - num(&p["position"][0])).abs() < 1e-9, "{p}");
        assert!(num(&p["fixed_sense"]["distance"]) <= num(&p["guaranteed"]["upper"]) * 1.000001);
    }

    let svg = std::fs::read_to_string(&svg_path).expect("svg written");
    let doc = roxmltree::Document::parse(&svg).expect("well-formed SVG");
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    let paths = doc
        .descendants()
        .filter(|n| matches!(n.tag_name().name(), "polyline" | "path"))
        .count();
    assert!(paths >= 8, "{paths} lines: the loci are missing");
    assert!(svg.contains("L* locus"));

    let out = vigil(&compare_args(&["--format", "csv"]));
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = String::from_utf8(out.stdout).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 4);
    for (row, p) in rows.iter().zip(points) {
        assert_eq!(row.len(), header.len());
        for (c, v) in [
            ("straight_distance", &p["straight"]["distance"]),
            ("kernel_distance", &p["kernel"]["distance"]),
            (
                "antagonistic_walls_lower",
                &p["antagonistic_walls"]["lower"],
            ),
            ("obstacle_lower_distance", &p["obstacle"]["lower"]),
            ("obstacle_upper_distance", &p["obstacle"]["upper"]),
            ("fixed_sense_distance", &p["fixed_sense"]["distance"]),
        ] {
            let x: f64 = row[col(c)].parse().unwrap();
            assert_eq!(x, num(v), "{c}");
        }
    }
}

/// Bad input: one line on stderr naming the problem, exit status 2, nothing on stdout.
#[test]
fn bad_game_input_exits_2_with_a_message() {
    let cases: [(&[&str], &str); 6] = [
        (
            &["game", "problems/no-such-file.toml", "--compare"],
            "no-such-file.toml",
        ),
        (
            &["game", "tests/data/bad/vo-not-above-vt.toml", "--compare"],
            "vo",
        ),
        (&["game", "problems/convex-corner.toml"], "--compare"),
        (
            &[
                "game",
                "problems/convex-corner.toml",
                "--compare",
                "--grid",
                "3",
            ],
            "--grid",
        ),
        (
            &[
                "game",
                "--vt",
                "1",
                "--vo",
                "0.5",
                "--lss",
                "1",
                "--theta0-deg",
                "0",
                "--theta1-deg",
                "90",
            ],
            "--vo",
        ),
        (&["game", "--vt", "0.5", "--vo", "1"], "--lss"),
    ];
    for (args, names) in cases {
        let out = vigil(args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(out.stdout.is_empty(), "{args:?}");
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(err.starts_with("vigil: "), "{args:?}: {err}");
        assert!(err.contains(names), "{args:?}: {err} should name {names}");
    }
}

/// Units do not matter (issue 12's leftover): the free-space game in metres and in
/// millimetres (times in minutes) gives the same straight, antagonistic and fixed-sense
/// distances, scaled by 1000 (to 1e-9); and Vt/Vo = 1e-44 (`--vo 1e42`, which used to end
/// in InsufficientProgress) exits 0 with finite, ordered numbers.
#[test]
fn free_space_game_is_the_same_in_every_unit() {
    let run = |vt: &str, vo: &str, lss: &str| {
        json(&[
            "game",
            "--vt",
            vt,
            "--vo",
            vo,
            "--lss",
            lss,
            "--theta0-deg",
            "-85",
            "--theta1-deg",
            "85",
            "--grid",
            "11",
            "--format",
            "json",
        ])
    };
    let m = run("0.75", "1", "1");
    let mm = run("12.5", "16.666666666666668", "1000");
    let small = run("7.5e-21", "1e-20", "1e-20");
    for (key, field) in [
        ("straight", "distance"),
        ("antagonistic", "lower"),
        ("fixed_sense", "distance"),
    ] {
        let (a, b, c) = (
            num(&m[key][field]),
            num(&mm[key][field]),
            num(&small[key][field]),
        );
        assert!(
            (b / a / 1000.0 - 1.0).abs() < 1e-9,
            "{key}: {a} m vs {b} mm"
        );
        assert!(
            (c / a / 1e-20 - 1.0).abs() < 1e-9,
            "{key}: {a} vs {c} at 1e-20"
        );
    }
    assert!(num(&m["antagonistic"]["lower"]) > num(&m["straight"]["distance"]));
    let tiny = vigil(&[
        "game",
        "--vt",
        "0.01",
        "--vo",
        "1e42",
        "--lss",
        "1",
        "--theta0-deg",
        "90",
        "--theta1-deg",
        "270",
        "--grid",
        "11",
        "--format",
        "json",
    ]);
    let err = String::from_utf8_lossy(&tiny.stderr);
    assert_eq!(tiny.status.code(), Some(0), "{err}");
    let g: serde_json::Value = serde_json::from_slice(&tiny.stdout).expect("valid JSON");
    let (s, a, f) = (
        num(&g["straight"]["distance"]),
        num(&g["antagonistic"]["lower"]),
        num(&g["fixed_sense"]["distance"]),
    );
    assert!(
        s.is_finite() && s > 0.0 && s <= a && a <= f * (1.0 + 1e-9),
        "{g}"
    );
    // Vt·Lss·π/Vo to first order in Vt/Vo, for every bound.
    assert!(
        (f / (0.01 * std::f64::consts::PI / 1e42) - 1.0).abs() < 1e-9,
        "{g}"
    );
}
