//! `vigil diffdrive` end to end: the real binary on `problems/`; its figures, checked
//! element by element, in [`figures`].

mod figures;

use crate::common::*;

use std::path::PathBuf;

use serde_json::Value;

fn num(v: &Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} missing in {v}"))
}

/// A point of the plane.
type P = [f64; 2];

/// The file's first target path's first leg, and the edges of its obstacles, read from the
/// TOML here (not through vigil's loader).
fn corner_geometry(file: &str) -> ((P, P), Vec<(P, P)>) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
    let v: toml::Value = toml::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let point = |p: &toml::Value| [p[0].as_float().unwrap(), p[1].as_float().unwrap()];
    let legs = v["target_paths"][0]["vertices"].as_array().unwrap();
    let first = (point(&legs[0]), point(&legs[1]));
    let mut edges = Vec::new();
    for o in v["obstacles"].as_array().unwrap() {
        let ring: Vec<P> = o["vertices"]
            .as_array()
            .unwrap()
            .iter()
            .map(point)
            .collect();
        for i in 0..ring.len() {
            edges.push((ring[i], ring[(i + 1) % ring.len()]));
        }
    }
    (first, edges)
}

fn point_segment(p: P, a: P, b: P) -> f64 {
    let ab = [b[0] - a[0], b[1] - a[1]];
    let t = (((p[0] - a[0]) * ab[0] + (p[1] - a[1]) * ab[1]) / (ab[0] * ab[0] + ab[1] * ab[1]))
        .clamp(0.0, 1.0);
    (a[0] + t * ab[0] - p[0]).hypot(a[1] + t * ab[1] - p[1])
}

/// Distance between the segments [a, b] and [c, d] (0 when they cross).
fn segment_segment(a: P, b: P, c: P, d: P) -> f64 {
    let cross = |o: P, u: P, v: P| (u[0] - o[0]) * (v[1] - o[1]) - (u[1] - o[1]) * (v[0] - o[0]);
    if cross(a, b, c) * cross(a, b, d) < 0.0 && cross(c, d, a) * cross(c, d, b) < 0.0 {
        return 0.0;
    }
    point_segment(a, c, d)
        .min(point_segment(b, c, d))
        .min(point_segment(c, a, b))
        .min(point_segment(d, a, b))
}

/// The rows of a `diffdrive simulate --format csv` trajectory, by column name.
fn trajectory(csv: &str) -> Vec<std::collections::HashMap<String, f64>> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    lines
        .map(|l| {
            header
                .iter()
                .zip(l.split(','))
                .map(|(k, v)| (k.to_string(), v.parse().unwrap()))
                .collect()
        })
        .collect()
}

/// The least clearance of the rod (target → observer) from the obstacles' edges over the
/// trajectory's samples, computed here from the CSV; the last sample is left out of an
/// escaped run (it is where the rod was cut).
fn clearance_from_trajectory(csv: &str, edges: &[(P, P)], escaped: bool) -> f64 {
    let rows = trajectory(csv);
    let kept = if escaped {
        &rows[..rows.len() - 1]
    } else {
        &rows[..]
    };
    kept.iter()
        .map(|r| {
            let t = [r["target_x"], r["target_y"]];
            let o = [r["observer_x"], r["observer_y"]];
            edges
                .iter()
                .map(|&(a, b)| segment_segment(t, o, a, b))
                .fold(f64::INFINITY, f64::min)
        })
        .fold(f64::INFINITY, f64::min)
}

/// The rod angle at which wheels `relative_deg` off the rod keep it still behind a target
/// running along the file's first leg (u2 = u3 holds δ, and l·φ̇ = Vt·sin(φ − h + δ)/cos δ
/// vanishes at φ = h + 180° − δ, the observer trailing): derived from the TOML.
fn trailing_equilibrium_deg(file: &str, relative_deg: f64) -> f64 {
    let ((a, b), _) = corner_geometry(file);
    let h = (b[1] - a[1]).atan2(b[0] - a[0]).to_degrees();
    h + 180.0 - relative_deg
}

fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("diffdrive");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// α and β against the closed forms, and the two numerical routes of `--cross-check`.
#[test]
fn bounds_json_and_cross_check() {
    for (vt, lss, deg) in [
        (1.0, 1.0, 0.0),
        (1.0, 2.0, 30.0),
        (0.5, 0.8, -75.0),
        (2.0, 3.0, 140.0),
    ] {
        let (vt_s, lss_s, deg_s) = (vt.to_string(), lss.to_string(), deg.to_string());
        let v = json(&[
            "diffdrive",
            "bounds",
            "--vt",
            &vt_s,
            "--lss",
            &lss_s,
            "--relative-deg",
            &deg_s,
            "--cross-check",
            "--format",
            "json",
        ]);
        let c = f64::to_radians(deg).cos().abs();
        let (alpha, beta) = (vt / c, vt / (lss * c));
        assert!((num(&v, "alpha") - alpha).abs() < 1e-12 * alpha);
        assert!((num(&v, "beta") - beta).abs() < 1e-12 * beta);
        let x = &v["cross_check"];
        for (key, want) in [
            ("axes_alpha", alpha),
            ("axes_beta", beta),
            ("socp_alpha", alpha),
            ("socp_beta", beta),
        ] {
            assert!(
                (num(x, key) - want).abs() < 1e-6 * want,
                "{deg}°: {key} {x}"
            );
        }
    }
}

/// Near ±90° the answer is a clear message and exit status 2, never inf.
#[test]
fn perpendicular_wheels_are_refused() {
    for deg in ["90", "-90", "270", "89.999999999"] {
        let out = vigil(&[
            "diffdrive",
            "bounds",
            "--vt",
            "1",
            "--lss",
            "1",
            "--relative-deg",
            deg,
        ]);
        assert_eq!(out.status.code(), Some(2), "{deg}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.starts_with("vigil: --relative-deg"), "{err}");
        assert!(
            err.contains("perpendicular") && err.lines().count() == 1,
            "{err}"
        );
        assert!(out.stdout.is_empty());
    }
    // Close but outside the band: a finite, large number.
    let v = json(&[
        "diffdrive",
        "bounds",
        "--vt",
        "1",
        "--lss",
        "1",
        "--relative-deg",
        "89.9",
        "--format",
        "json",
    ]);
    assert!(num(&v, "alpha") > 500.0 && num(&v, "alpha").is_finite());
}

#[test]
fn admissible_intervals() {
    let v = json(&[
        "diffdrive",
        "admissible",
        "--vt",
        "1",
        "--lss",
        "2",
        "--u1max",
        "2",
        "--u2max",
        "1",
        "--format",
        "json",
    ]);
    // c = max(1/2, 1/(2·1)) = 1/2: half-width 60°, both limits bind.
    assert!((num(&v, "half_width_deg") - 60.0).abs() < 1e-9);
    assert_eq!(v["binding"], "both");
    let iv = v["intervals"].as_array().unwrap();
    assert_eq!(iv.len(), 2);
    assert!((num(&iv[0], "start_deg") + 60.0).abs() < 1e-9);
    assert!((num(&iv[1], "end_deg") - 240.0).abs() < 1e-9);
    let none = json(&[
        "diffdrive",
        "admissible",
        "--vt",
        "1",
        "--lss",
        "2",
        "--u1max",
        "0.9",
        "--u2max",
        "1",
        "--format",
        "json",
    ]);
    assert!(none["intervals"].as_array().unwrap().is_empty());
    assert_eq!(none["needed"][0], 1.0);
}

/// The corner rule from the command line, on cases worked by hand (see the unit test's
/// table): 35 + 20 < 90 with 30 < 90 < 125 → target; a wide corner → undecided.
#[test]
fn corner_rule() {
    let run = |p: &str, q: &str, gi: &str, gf: &str| {
        json(&[
            "diffdrive",
            "corner",
            "--p-deg",
            p,
            "--q-deg",
            q,
            "--gamma-i-deg",
            gi,
            "--gamma-f-deg",
            gf,
            "--format",
            "json",
        ])
    };
    let v = run("35", "20", "30", "125");
    assert_eq!(v["winner"], "target");
    assert_eq!(num(&v, "least_gamma_f_deg"), 125.0);
    let v = run("80", "30", "30", "70");
    assert_eq!(v["winner"], "undecided");
    assert_eq!(
        v["failing"],
        serde_json::json!(["wide-corner", "no-perpendicular-crossing"])
    );
    let out = vigil(&[
        "diffdrive",
        "corner",
        "--p-deg",
        "200",
        "--q-deg",
        "1",
        "--gamma-i-deg",
        "1",
        "--gamma-f-deg",
        "1",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--p-deg"));
}

/// The corner problem file: the seed's strategy keeps the distance exactly (Proposition I
/// holds, nothing saturates) and the rod never gets past the perpendicular on the approach,
/// yet the target hides behind the corner; the rule, from the file's geometry, agrees.
#[test]
fn corner_problem_shows_the_target_winning() {
    for relative in ["-150", "30", "-170", "50"] {
        let v = json(&[
            "diffdrive",
            "simulate",
            "problems/diffdrive-corner.toml",
            "--target-path",
            "round-the-corner",
            "--u2max",
            "2",
            "--relative-deg",
            relative,
            "--format",
            "json",
        ]);
        assert_eq!(v["outcome"], "escaped", "{relative}: {v}");
        assert_eq!(v["escape"]["reason"], "occluded");
        assert!(v["proposition_i"]["holds"].as_bool().unwrap());
        assert!(num(&v, "max_distance_error") < 1e-9);
        assert!(v["first_saturation"].is_null());
        // The invariant fields shared with `vigil simulate`: the rod stayed clear of the
        // obstacle until it was cut, and the observer never outran u1* (the file's vo = 2).
        let clearance = num(&v, "min_clearance");
        assert!(
            clearance > 0.0 && clearance < 0.1,
            "{relative}: {clearance}"
        );
        // The same minimum, computed here from the trajectory.
        let csv = String::from_utf8(ok(&[
            "diffdrive",
            "simulate",
            "problems/diffdrive-corner.toml",
            "--target-path",
            "round-the-corner",
            "--u2max",
            "2",
            "--relative-deg",
            relative,
            "--format",
            "csv",
        ]))
        .unwrap();
        let (_, edges) = corner_geometry("problems/diffdrive-corner.toml");
        let by_hand = clearance_from_trajectory(&csv, &edges, true);
        assert!(
            (by_hand - clearance).abs() <= 1e-9,
            "{relative}: recorded {clearance}, by hand {by_hand}"
        );
        assert!(num(&v, "max_observer_speed") <= 2.0);
        let c = &v["corner"];
        assert_eq!(c["rule"]["winner"], "target");
        assert!((num(&c["rule"], "p_deg") - 35.0).abs() < 0.01);
        assert!(num(c, "max_gamma_approach_deg") < 90.0);
        // The target rounds the corner 5 length units in, at speed 1.
        let t = num(&v["escape"], "time");
        assert!(t > 5.0 && t < 5.5, "{t}");
    }
}

/// The caveat of the first version, settled. With generous limits and wheels 85° off the
/// rod the observer survives the file's scripted turn, which rounds the corner 0.02 from the
/// vertex: its rod swings clear of the far edge in time, by a clearance of 1e-4 (the rod
/// is swept along every step, so this is not a gap between checks). The corner adversary,
/// rounding the corner through the vertex and along the far edge, cuts the rod one step
/// after reaching the vertex (5 units from the start at speed 1), as the rule says. The rod
/// starts at the trailing equilibrium of the approach (75.1391° in docs/nonholonomic.md),
/// derived here from the file and confirmed by the run: the rod does not move on the way
/// in.
#[test]
fn corner_adversary_beats_the_observer_that_survives_the_scripted_turn() {
    let file = "problems/diffdrive-corner.toml";
    let rod = trailing_equilibrium_deg(file, 85.0);
    assert!((rod - 75.1391).abs() < 1e-4, "{rod}");
    let rod = rod.to_string();
    let run = |target: &[&str], format: &str| {
        let mut args = vec![
            "diffdrive",
            "simulate",
            file,
            "--u1max",
            "20",
            "--u2max",
            "20",
            "--relative-deg",
            "85",
            "--rod-angle-deg",
            &rod,
            "--format",
            format,
        ];
        args.extend_from_slice(target);
        ok(&args)
    };
    let json = |target: &[&str]| -> Value { serde_json::from_slice(&run(target, "json")).unwrap() };
    let scripted = json(&["--target-path", "round-the-corner"]);
    assert_eq!(scripted["outcome"], "maintained", "{scripted}");
    assert_eq!(scripted["corner"]["rule"]["winner"], "target");
    let clearance = num(&scripted, "min_clearance");
    assert!(clearance > 0.0 && clearance < 1e-3, "{clearance}");
    assert!(num(&scripted, "max_observer_speed") <= 20.0);
    // A second computation of the close shave, from the trajectory: the same minimum.
    let csv = String::from_utf8(run(&["--target-path", "round-the-corner"], "csv")).unwrap();
    let (_, edges) = corner_geometry(file);
    let by_hand = clearance_from_trajectory(&csv, &edges, false);
    assert!(
        (by_hand - clearance).abs() <= 1e-9,
        "recorded {clearance}, by hand {by_hand}"
    );
    // The equilibrium: on the first leg (5 units at speed 1) the rod stays where it starts.
    let rod_deg: f64 = rod.parse().unwrap();
    for r in trajectory(&csv).iter().filter(|r| r["t"] < 4.9) {
        assert!(
            (r["rod_deg"] - rod_deg).abs() < 1e-6,
            "t = {}: {}",
            r["t"],
            r["rod_deg"]
        );
    }

    let adversary = json(&["--adversary", "corner"]);
    assert_eq!(adversary["outcome"], "escaped", "{adversary}");
    assert_eq!(adversary["escape"]["reason"], "occluded");
    let t = num(&adversary["escape"], "time");
    assert!((5.0..=5.0 + 2e-3).contains(&t), "{t}");
    assert_eq!(adversary["target"], "corner at (0, 0)");
    let rule = &adversary["corner"]["rule"];
    assert_eq!(rule["winner"], "target");
    assert!((num(rule, "q_deg") - 20.0).abs() < 0.01 && (num(rule, "p_deg") - 35.0).abs() < 0.01);
    assert!(num(&adversary["corner"], "max_gamma_approach_deg") < 90.0);
}

/// Free space: the antagonist loses when Proposition I holds and wins when (9) fails.
#[test]
fn open_problem_proposition_i() {
    let run = |u2: &str| {
        json(&[
            "diffdrive",
            "simulate",
            "problems/diffdrive-open.toml",
            "--adversary",
            "antagonistic",
            "--u2max",
            u2,
            "--relative-deg",
            "30",
            "--duration",
            "10",
            "--format",
            "json",
        ])
    };
    let held = run("1.2");
    assert_eq!(held["outcome"], "maintained");
    assert!(held["escape"].is_null());
    assert!(num(&held, "max_distance_error") < 1e-9);
    assert!(num(&held, "max_required_u1") <= 1.2);
    // α = 1/cos 30°, within the file's vo = u1* = 1.2; nothing to hit in the open plane.
    let alpha = 1.0 / 30f64.to_radians().cos();
    assert!((num(&held, "max_observer_speed") - alpha).abs() < 1e-6);
    assert!(held["min_clearance"].is_null());
    let lost = run("1.1");
    assert_eq!(lost["outcome"], "escaped");
    assert_eq!(lost["escape"]["reason"], "distance");
    assert!(!lost["proposition_i"]["holds"].as_bool().unwrap());
}

/// Same input, same bytes: JSON, CSV trajectory and SVG.
#[test]
fn deterministic_output() {
    let args = |svg: &str, format: &str| {
        vec![
            "diffdrive".to_string(),
            "simulate".into(),
            "problems/diffdrive-open.toml".into(),
            "--adversary".into(),
            "random".into(),
            "--seed".into(),
            "11".into(),
            "--u2max".into(),
            "1.2".into(),
            "--relative-deg".into(),
            "20".into(),
            "--duration".into(),
            "3".into(),
            "--svg".into(),
            svg.into(),
            "--format".into(),
            format.into(),
        ]
    };
    let (a, b) = (scratch("a.svg"), scratch("b.svg"));
    for format in ["json", "csv"] {
        let oa = vigil(
            &args(a.to_str().unwrap(), format)
                .iter()
                .map(String::as_str)
                .collect::<Vec<_>>(),
        );
        let ob = vigil(
            &args(b.to_str().unwrap(), format)
                .iter()
                .map(String::as_str)
                .collect::<Vec<_>>(),
        );
        assert!(oa.status.success());
        assert_eq!(oa.stdout, ob.stdout);
        assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    }
    let csv = String::from_utf8(
        vigil(
            &args(a.to_str().unwrap(), "csv")
                .iter()
                .map(String::as_str)
                .collect::<Vec<_>>(),
        )
        .stdout,
    )
    .unwrap();
    assert!(csv.starts_with("t,target_x,target_y,observer_x,observer_y,rod_deg,wheel_deg,u1,u2\n"));
    assert!(csv.lines().count() > 3000);
}

/// Bad problem files and flags: one line, file:line: field, exit status 2.
#[test]
fn bad_input() {
    let bad = scratch("bad.toml");
    for (text, needle) in [
        (
            "name = \"b\"\nvt = 1.0\nvo = 0.5\nlss = 1.0\n",
            "bad.toml:3: field `vo`",
        ),
        // No [initial] target for an adversary.
        (
            "name = \"b\"\nvt = 1.0\nvo = 2.0\nlss = 1.0\n",
            "initial.target",
        ),
        (
            "name = \"b\"\nvt = 1.0\nvo = 2.0\nlss = 1.0\nwheels = 2\n",
            "bad.toml:5",
        ),
    ] {
        std::fs::write(&bad, text).unwrap();
        let file = bad.to_str().unwrap();
        let out = vigil(&[
            "diffdrive",
            "simulate",
            file,
            "--adversary",
            "random",
            "--u2max",
            "1",
        ]);
        assert_eq!(out.status.code(), Some(2), "{text}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle) && err.lines().count() == 1, "{err}");
    }
    // Every malformed problem file of the shared loader's collection: its file:line: field
    // message, on one line, exit status 2.
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/bad");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    assert!(files.len() > 20);
    for path in &files {
        let file = format!(
            "tests/data/bad/{}",
            path.file_name().unwrap().to_str().unwrap()
        );
        let out = vigil(&[
            "diffdrive",
            "simulate",
            &file,
            "--adversary",
            "random",
            "--u2max",
            "1",
        ]);
        assert_eq!(out.status.code(), Some(2), "{file}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.starts_with(&format!("vigil: {file}:")) && err.lines().count() == 1,
            "{file}: {err}"
        );
        assert!(out.stdout.is_empty());
    }
    // Neither a path nor an adversary; an unknown path; a zero limit; no corner to attack;
    // a file that does not exist.
    for args in [
        vec![
            "diffdrive",
            "simulate",
            "problems/diffdrive-open.toml",
            "--u2max",
            "1",
        ],
        vec![
            "diffdrive",
            "simulate",
            "problems/diffdrive-corner.toml",
            "--target-path",
            "nope",
            "--u2max",
            "1",
        ],
        vec![
            "diffdrive",
            "simulate",
            "problems/diffdrive-open.toml",
            "--adversary",
            "random",
            "--u2max",
            "0",
        ],
        vec![
            "diffdrive",
            "admissible",
            "--vt",
            "1",
            "--lss",
            "1",
            "--u1max",
            "nan",
            "--u2max",
            "1",
        ],
        vec![
            "diffdrive",
            "simulate",
            "problems/diffdrive-open.toml",
            "--adversary",
            "corner",
            "--u2max",
            "1",
        ],
        vec![
            "diffdrive",
            "simulate",
            "problems/no-such-file.toml",
            "--adversary",
            "random",
            "--u2max",
            "1",
        ],
    ] {
        let out = vigil(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.starts_with("vigil: ") && err.lines().count() == 1,
            "{args:?}: {err}"
        );
    }
}
