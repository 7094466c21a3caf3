//! Issue 12, one test per example of a hostile user's input: each returns promptly (no
//! hang: the binary is killed after [`PATIENCE`]), without a panic or an abort, prints no
//! inf or NaN as a result, and an error is one line on stderr with exit 2 that names the
//! rule broken.

use std::fs;
use std::io::Read;
use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

mod near_one;
mod scales;
mod units;

/// How long a command may take before it counts as a hang.
const PATIENCE: Duration = Duration::from_secs(60);

/// What a run of the binary gave: exit code (`None`: killed or by a signal), stdout, stderr.
struct Run {
    code: Option<i32>,
    stdout: String,
    stderr: String,
}

/// Runs `vigil args` from the crate's root; fails the test if it takes longer than
/// [`PATIENCE`].
fn run(args: &[&str]) -> Run {
    run_within(args, PATIENCE)
}

/// Runs `vigil args` from the crate's root; fails the test if it takes longer than
/// `patience` (the binary is then killed).
fn run_within(args: &[&str], patience: Duration) -> Run {
    let mut child = Command::new(crate::common::binary())
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run vigil");
    let (mut out, mut err) = (child.stdout.take().unwrap(), child.stderr.take().unwrap());
    let reader = std::thread::spawn(move || {
        let mut s = String::new();
        out.read_to_string(&mut s).ok();
        s
    });
    let err_reader = std::thread::spawn(move || {
        let mut s = String::new();
        err.read_to_string(&mut s).ok();
        s
    });
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().expect("wait") {
            break status;
        }
        if start.elapsed() > patience {
            child.kill().ok();
            child.wait().ok();
            panic!("vigil {args:?} did not return within {patience:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    Run {
        code: status.code(),
        stdout: reader.join().unwrap(),
        stderr: err_reader.join().unwrap(),
    }
}

/// The run must fail with exit 2 and one line on stderr containing every one of `needles`.
fn refused(args: &[&str], needles: &[&str]) -> String {
    let r = run(args);
    assert_eq!(r.code, Some(2), "vigil {args:?}: {}", r.stderr);
    assert_eq!(
        r.stderr.lines().count(),
        1,
        "vigil {args:?}: {:?}",
        r.stderr
    );
    assert!(r.stderr.len() < 600, "vigil {args:?}: long: {}", r.stderr);
    for n in needles {
        assert!(
            r.stderr.contains(n),
            "vigil {args:?}: no {n:?} in {}",
            r.stderr
        );
    }
    r.stderr
}

/// The run must succeed and print no inf or NaN; gives stdout.
fn finite(args: &[&str]) -> String {
    let r = run(args);
    assert_eq!(r.code, Some(0), "vigil {args:?}: {}", r.stderr);
    for word in r.stdout.split(|c: char| !c.is_alphanumeric()) {
        let w = word.to_ascii_lowercase();
        assert!(
            w != "inf" && w != "nan" && w != "infinity",
            "vigil {args:?} printed {word}: {}",
            r.stdout
        );
    }
    r.stdout
}

/// A problem file with `text` in the test's own temporary directory.
fn problem_file(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("vigil-robust-{}", std::process::id()));
    fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    fs::write(&path, text).unwrap();
    path
}

const FREE: [&str; 8] = [
    "--vt",
    "0.5",
    "--vo",
    "1",
    "--lss",
    "1",
    "--theta0-deg",
    "0",
];

#[test]
fn a_tiny_rod_is_refused_at_once_with_the_rule() {
    let args = [
        "bound",
        "--vt",
        "0.75",
        "--vo",
        "1",
        "--lss",
        "1e-200",
        "--theta0-deg",
        "0",
        "--theta1-deg",
        "270",
    ];
    refused(&args, &["--lss", "must lie between"]);
}

#[test]
fn game_answers_a_zero_rotation_at_once() {
    for t1 in ["0", "360"] {
        let mut args = vec!["game"];
        args.extend(FREE);
        args.extend(["--theta1-deg", t1]);
        let out = finite(&args);
        assert!(out.contains("no rotation: L* = 0"), "{out}");
        args.extend(["--format", "json"]);
        let doc: serde_json::Value = serde_json::from_str(&finite(&args)).unwrap();
        assert_eq!(doc["kernel"]["distance"], 0.0, "{doc}");
        // No grid was built: no resolution of zeros, a null with the reason beside it.
        assert!(doc["kernel"]["resolution"].is_null(), "{doc}");
        let reason = doc["kernel_resolution_reason"].as_str().unwrap_or("");
        assert!(reason.contains("no rotation"), "{doc}");
        args.pop();
        args.push("csv");
        let csv = finite(&args);
        let (head, row) = csv.split_once('\n').unwrap();
        let cells: Vec<(&str, &str)> = head.split(',').zip(row.trim().split(',')).collect();
        for (name, value) in cells
            .iter()
            .filter(|(n, _)| n.starts_with("kernel_") && *n != "kernel_distance")
        {
            assert_eq!(*value, "", "{name} of a run without a grid: {csv}");
        }
        assert!(cells.contains(&("kernel_distance", "0")), "{csv}");
    }
    // A rotation still builds its grid and reports it.
    let mut args = vec!["game", "--grid", "11", "--angles", "64", "--format", "json"];
    args.extend(FREE);
    args.extend(["--theta1-deg", "30"]);
    let doc: serde_json::Value = serde_json::from_str(&finite(&args)).unwrap();
    assert!(
        doc["kernel"]["resolution"]["cell"].as_f64().unwrap() > 0.0,
        "{doc}"
    );
    assert!(doc.get("kernel_resolution_reason").is_none(), "{doc}");
}

#[test]
fn a_kernel_too_large_for_memory_is_refused_before_allocating() {
    let mut args = vec!["game"];
    args.extend(FREE);
    args.extend(["--theta1-deg", "90", "--grid", "2001", "--angles", "4096"]);
    refused(&args, &["--grid", "--angles", "bytes", "memory"]);
}

/// The straight-line distance of a rotation 0° → 90° in free space (Vo = Lss = 1) by
/// quadrature of the rate of docs/design.md §2.2 multiplied by its conjugate,
/// Vt·∫ (√(1 − Vt² sin²θ) + Vt cos θ) dθ / ((1 − Vt)(1 + Vt)): a computation independent of
/// the elliptic integrals vigil uses, and without the cancellation of the plain rate when
/// Vt is next to 1 (1 − Vt is exact in f64). Near 90° the root bends on the scale
/// √(1 − Vt²), so Simpson's rule runs on intervals halving towards 90°.
fn straight_distance_0_to_90(vt: f64) -> f64 {
    // In x = 90° − θ: √(1 − Vt² cos²x) + Vt sin x.
    let f = |x: f64| (1.0 - vt * vt * x.cos().powi(2)).sqrt() + vt * x.sin();
    let simpson = |a: f64, b: f64| {
        let n = 64;
        let h = (b - a) / n as f64;
        let w = |i: usize| match i {
            0 => 1.0,
            i if i == n => 1.0,
            i if i % 2 == 1 => 4.0,
            _ => 2.0,
        };
        (0..=n).map(|i| w(i) * f(a + i as f64 * h)).sum::<f64>() * h / 3.0
    };
    let edges: Vec<f64> = (0..=80)
        .map(|k| std::f64::consts::FRAC_PI_2 * 0.5f64.powi(k))
        .chain([0.0])
        .collect();
    let integral: f64 = edges.windows(2).map(|w| simpson(w[1], w[0])).sum();
    vt * integral / ((1.0 - vt) * (1.0 + vt))
}

#[test]
fn a_speed_ratio_next_to_one_is_a_result() {
    // Vt/Vo = 1 − 1e-6, 1 − 1e-9, 1 − 1e-12: the SOCP finds no upper schedule (it exited 1
    // with "gave no bracket"); the answer is the exact distance with the certified lower
    // end, and the upper end null with its reason, in every unit.
    for (gap, lss) in [(1e-6, "1"), (1e-9, "1"), (1e-9, "1000"), (1e-12, "1")] {
        let vt = format!("{}", 1.0 - gap);
        let scale: f64 = lss.parse().unwrap();
        let args = [
            "bound",
            "--vt",
            &vt,
            "--vo",
            "1",
            "--lss",
            lss,
            "--theta0-deg",
            "0",
            "--theta1-deg",
            "90",
            "--format",
            "json",
        ];
        let doc: serde_json::Value = serde_json::from_str(&finite(&args)).unwrap();
        let exact = doc["exact"]["distance"].as_f64().unwrap();
        let want = straight_distance_0_to_90(vt.parse().unwrap()) * scale;
        assert!(
            (exact - want).abs() <= 1e-9 * want,
            "{vt}: {exact} vs {want}"
        );
        let lower = doc["socp"]["lower"]["distance"].as_f64().unwrap();
        assert!(
            lower > 0.0 && lower <= exact * (1.0 + 1e-9),
            "{vt}: {lower}"
        );
        let upper = &doc["socp"]["upper"];
        assert!(upper["distance"].is_null(), "{vt}: {upper}");
        assert!(upper["reason"]
            .as_str()
            .unwrap()
            .starts_with("undetermined"));
        // table: one CSV row with an empty upper cell; text says none.
        let csv = finite(&[
            "table",
            "--vt",
            &vt,
            "--vo",
            "1",
            "--lss",
            lss,
            "--theta1-deg",
            "90",
            "--no-game",
            "--format",
            "csv",
        ]);
        let row: Vec<&str> = csv.lines().nth(1).unwrap().split(',').collect();
        assert_eq!(row[9], "", "{csv}");
        let text = finite(&[
            "table",
            "--vt",
            &vt,
            "--vo",
            "1",
            "--theta1-deg",
            "90",
            "--no-game",
        ]);
        assert!(text.contains("none"), "{text}");
    }
    // Far enough from 1 the bracket is there and holds the exact value.
    let args = [
        "bound",
        "--vt",
        "0.999",
        "--vo",
        "1",
        "--lss",
        "1",
        "--theta0-deg",
        "0",
        "--theta1-deg",
        "90",
        "--format",
        "json",
    ];
    let doc: serde_json::Value = serde_json::from_str(&finite(&args)).unwrap();
    let (exact, upper) = (&doc["exact"]["distance"], &doc["socp"]["upper"]["distance"]);
    assert!(upper.as_f64().unwrap() >= exact.as_f64().unwrap(), "{doc}");
    // Vt/Vo = 1: refused with the rule.
    let mut at_one = FREE;
    at_one[1] = "1";
    let args = [&["bound"], &at_one[..], &["--theta1-deg", "90"]].concat();
    refused(&args, &["--vo must be greater than vt"]);
    // plot bounds draws the band from the lower end to the exact distance.
    let svg = std::env::temp_dir().join(format!("vigil-robust-bounds-{}.svg", std::process::id()));
    let svg = svg.to_str().unwrap();
    finite(&["plot", "bounds", "--ratio", "0.999999999", "--out", svg]);
    fs::remove_file(svg).ok();
}

#[test]
fn obstacle_rows_next_to_a_speed_ratio_of_one_are_results() {
    // The pillar room with Vt/Vo = 1 − 1e-12: the upper schedules failed their dense
    // re-check (observer speed 1.0000134 > Vo) and `table FILE` exited 1. A schedule
    // that fails the re-check is no upper bound: the row is undetermined, with the
    // certified lower bound, which is at least the free-space exact distance.
    let text = fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/problems/pillar.toml"))
        .unwrap()
        .replace("vt = 1.0", "vt = 1.999999999998");
    let file = problem_file("pillar-near-one.toml", &text);
    let args = [
        "table",
        file.to_str().unwrap(),
        "--point",
        "1",
        "--heading-deg",
        "0,90",
        "--format",
        "json",
    ];
    let rows: serde_json::Value = serde_json::from_str(&finite(&args)).unwrap();
    let mut undetermined = 0;
    for r in rows.as_array().unwrap() {
        let (lower, upper) = (&r["obstacle_lower_distance"], &r["obstacle_upper_distance"]);
        match r["outcome"].as_str().unwrap() {
            "undetermined" => {
                undetermined += 1;
                let (l, free) = (
                    lower.as_f64().unwrap(),
                    r["free_distance"].as_f64().unwrap(),
                );
                assert!(l.is_finite() && l >= free * (1.0 - 1e-12), "{r}");
                assert!(upper.is_null(), "{r}");
            }
            "bracket" => assert!(lower.as_f64().unwrap() <= upper.as_f64().unwrap(), "{r}"),
            "escapes" | "blocked" => assert!(lower.is_null() && upper.is_null(), "{r}"),
            other => panic!("{other}: {r}"),
        }
    }
    assert!(undetermined > 0, "{rows}");
}

#[test]
fn a_kernel_cell_too_small_to_count_is_refused() {
    // --cell 1e-300: the lattice's count overflowed usize and wrapped to 0 nodes, which
    // passed the node limit and panicked in rayon ("chunk_size must not be zero").
    let k = ["--cell", "1e-300", "--angles", "32"];
    let svg = std::env::temp_dir().join(format!("vigil-robust-kernel-{}.svg", std::process::id()));
    for cmd in [
        &["synthesize", "problems/pillar.toml"][..],
        &[
            "plot",
            "kernel",
            "problems/pillar.toml",
            "--out",
            svg.to_str().unwrap(),
        ],
        &[
            "simulate",
            "problems/pillar.toml",
            "--policy",
            "kernel",
            "--duration",
            "1",
        ],
    ] {
        refused(
            &[cmd, &k[..]].concat(),
            &["--cell", "lattice nodes", "(got 1e-300)"],
        );
    }
}

/// The pillar room in millimetres (every length and speed × 1000, times unchanged).
fn pillar_in_millimetres() -> PathBuf {
    problem_file(
        "pillar-mm.toml",
        "name = \"pillar\"\nvt = 1000.0\nvo = 2000.0\nlss = 1000.0\n[boundary]\n\
         vertices = [[0.0, 0.0], [8000.0, 0.0], [8000.0, 6000.0], [0.0, 6000.0]]\n\
         [[obstacles]]\n\
         vertices = [[3000.0, 2000.0], [5000.0, 2000.0], [5000.0, 4000.0], [3000.0, 4000.0]]\n",
    )
}

#[test]
fn table_file_and_synthesize_do_not_depend_on_the_units() {
    // table FILE: every distance × 1000 (to 1e-12), angles, senses and outcomes equal.
    let mm = pillar_in_millimetres();
    let mm = mm.to_str().unwrap();
    let rows = |file: &str| -> serde_json::Value {
        let args = [
            "table",
            file,
            "--point",
            "1,2",
            "--heading-deg",
            "0:90:45",
            "--format",
            "json",
        ];
        serde_json::from_str(&finite(&args)).unwrap()
    };
    let (m, k) = (rows("problems/pillar.toml"), rows(mm));
    let (m, k) = (m.as_array().unwrap(), k.as_array().unwrap());
    assert_eq!(m.len(), k.len());
    for (a, b) in m.iter().zip(k) {
        for (key, v) in a.as_object().unwrap() {
            let w = &b[key];
            match (v.as_f64(), key.ends_with("_deg") || key == "point") {
                (Some(x), false) => {
                    let y = w.as_f64().unwrap();
                    assert!(
                        (y - 1e3 * x).abs() <= 1e-12 * (1e3 * x).abs(),
                        "{key}: {x} {y}"
                    );
                }
                _ => assert_eq!(v, w, "{key}"),
            }
        }
    }
    // synthesize: the kept and keepable fractions are equal, the threshold × 1000.
    let synth = |file: &str, cell: &str| -> serde_json::Value {
        let args = [
            "synthesize",
            file,
            "--cell",
            cell,
            "--angles",
            "32",
            "--format",
            "json",
        ];
        serde_json::from_str(&finite(&args)).unwrap()
    };
    let (a, b) = (synth("problems/pillar.toml", "0.5"), synth(mm, "500"));
    assert_eq!(a["kept_fraction"], b["kept_fraction"]);
    assert_eq!(a["keepable_fraction"], b["keepable_fraction"]);
    let (t, u) = (&a["resolution"]["threshold"], &b["resolution"]["threshold"]);
    assert!(
        (u.as_f64().unwrap() - 1e3 * t.as_f64().unwrap()).abs() < 1e-9,
        "{t} {u}"
    );
}

#[test]
fn no_obstacle_in_reach_is_said_in_words() {
    let args = [
        "simulate",
        "problems/diffdrive-open.toml",
        "--adversary",
        "random",
        "--duration",
        "1",
    ];
    let out = finite(&args);
    assert!(
        out.contains("min clearance none (no obstacle in reach)"),
        "{out}"
    );
    let mut json = args.to_vec();
    json.extend(["--format", "json"]);
    let doc: serde_json::Value = serde_json::from_str(&finite(&json)).unwrap();
    assert!(doc["min_clearance"].is_null(), "{doc}");
    assert_eq!(doc["min_clearance_reason"], "no obstacle in reach");
}

#[test]
fn overflowing_speeds_and_lengths_are_refused_up_front() {
    let mut args = vec!["game", "--vt", "0.5", "--vo", "1", "--lss", "1e-300"];
    args.extend(["--theta0-deg", "0", "--theta1-deg", "90"]);
    refused(&args, &["--lss", "must lie between"]);
    let args = [
        "diffdrive",
        "bounds",
        "--vt",
        "1e300",
        "--lss",
        "1",
        "--relative-deg",
        "30",
        "--cross-check",
    ];
    refused(&args, &["--vt", "must lie between"]);
    let huge = problem_file(
        "huge-vo.toml",
        "name = \"huge\"\nvt = 1.0\nvo = 1.7976931348623157e308\nlss = 1.0\n\
         [[obstacles]]\nvertices = [[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]]\n",
    );
    let out = huge.with_extension("svg");
    let args = [
        "plot",
        "environment",
        huge.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    refused(&args, &["vo"]);
}

#[test]
fn control_characters_in_keys_and_paths_stay_on_one_line() {
    let key = problem_file(
        "key.toml",
        "name = \"k\"\nvt = 1.0\nvo = 2.0\nlss = 1.0\n\"bad\\nkey\" = 3\n",
    );
    refused(&["decompose", key.to_str().unwrap()], &["bad\\nkey"]);
    let path = std::env::temp_dir().join("vigil-no\nsuch-file.toml");
    refused(&["decompose", path.to_str().unwrap()], &["\\n"]);
}

#[test]
fn huge_and_tiny_numbers_are_printed_short() {
    // In error messages (the value given, and values computed from it) ...
    let err = refused(
        &[
            "bound",
            "--vt",
            "0.5",
            "--vo",
            "1",
            "--lss",
            "1e300",
            "--theta0-deg",
            "0",
            "--theta1-deg",
            "90",
        ],
        &["--lss", "(got 1e300)"],
    );
    assert!(err.len() < 200, "{err}");
    refused(
        &[
            "simulate",
            "problems/pillar.toml",
            "--duration",
            "1",
            "--dt",
            "1e-300",
        ],
        &["--dt", "1e-300"],
    );
    // ... and in the inputs a report echoes.
    let out = finite(&[
        "bound",
        "--vt",
        "0.5",
        "--vo",
        "1",
        "--lss",
        "1e99",
        "--theta0-deg",
        "1e300",
        "--theta1-deg",
        "90",
    ]);
    let head = out.lines().next().unwrap();
    assert!(
        head.contains("Lss = 1e99") && head.contains("θ₀ = 1e300°"),
        "{head}"
    );
    let out = finite(&["arcs", "problems/pillar.toml", "--at", "1e300,1e300"]);
    assert!(
        out.starts_with("pillar — target at (1e300, 1e300)"),
        "{out}"
    );
    let out = finite(&[
        "table",
        "--no-game",
        "--ratio",
        "0.5",
        "--theta1-deg",
        "1e300",
    ]);
    assert!(out.lines().all(|l| l.len() < 200), "{out}");
    // A count that overflows is said in words, and the sampling that fits is finite.
    let err = refused(
        &[
            "decompose",
            "problems/pillar.toml",
            "--samples-per-lss",
            "1e300",
        ],
        &[
            "--samples-per-lss",
            "more than 1.7976931348623157e308 samples",
            "at most 5.774e2",
        ],
    );
    assert!(!err.contains("inf"), "{err}");
}

#[test]
fn the_time_step_is_judged_against_lss_over_vo_in_any_units() {
    // Lss/Vo = 0.5 in problems/pillar.toml: 0.5 runs, 0.6 is refused with the bound.
    finite(&[
        "simulate",
        "problems/pillar.toml",
        "--dt",
        "0.5",
        "--duration",
        "5",
    ]);
    refused(
        &[
            "simulate",
            "problems/pillar.toml",
            "--dt",
            "0.6",
            "--duration",
            "5",
        ],
        &["--dt", "Lss/Vo = 0.5", "(got 0.6)"],
    );
    // The open plane with a micrometre rod: the default step of 1e-3 is 1000 Lss/Vo.
    let tiny = problem_file(
        "tiny-open-plane.toml",
        "name = \"tiny\"\nvt = 0.5\nvo = 1.0\nlss = 1e-6\n",
    );
    let tiny = tiny.to_str().unwrap();
    refused(
        &["simulate", tiny],
        &["--dt", "Lss/Vo = 0.000001", "(got 0.001)"],
    );
    finite(&["simulate", tiny, "--dt", "1e-9", "--duration", "1e-6"]);
    // Too many steps: the count and the least step that fits are stated.
    refused(
        &["simulate", "problems/pillar.toml", "--dt", "1e-300"],
        &["--dt", "6.000e301 steps", "limit of 1e8", "at least 6e-7"],
    );
}

#[test]
fn the_diffdrive_time_step_is_judged_against_lss_over_vt() {
    // problems/diffdrive-open.toml: Lss = 1, Vt = 1, so Lss/Vt = 1; in the same file in
    // millimetres it is 1 too. A step of 1 runs, 1.1 is refused with the bound.
    let mm = problem_file(
        "diffdrive-open-mm.toml",
        "name = \"mm\"\nvt = 1000.0\nvo = 1200.0\nlss = 1000.0\n[initial]\n\
         target = [0.0, 0.0]\nrod_angle_deg = 0.0\n",
    );
    for file in ["problems/diffdrive-open.toml", mm.to_str().unwrap()] {
        let sim = |dt: &'static str| {
            let mut a = vec!["diffdrive", "simulate", file, "--adversary", "antagonistic"];
            a.extend_from_slice(&["--u2max", "1.2", "--duration", "5", "--dt", dt]);
            a
        };
        finite(&sim("1"));
        refused(&sim("1.1"), &["--dt", "Lss/Vt = 1 (", "(got 1.1)"]);
    }
}

#[test]
fn a_time_step_beyond_the_duration_is_refused() {
    refused(
        &[
            "simulate",
            "problems/pillar.toml",
            "--duration",
            "1",
            "--dt",
            "1e300",
        ],
        &["--dt", "must not exceed the duration"],
    );
}

#[test]
fn negative_numbers_reach_the_validator_and_name_the_flag() {
    refused(
        &[
            "simulate",
            "problems/pillar.toml",
            "--duration",
            "1",
            "--dt",
            "-1",
        ],
        &["--dt", "must be positive"],
    );
    refused(
        &["simulate", "problems/pillar.toml", "--duration", "-1"],
        &["--duration", "must not be negative"],
    );
}

/// The θ₁ column of `vigil table … --format csv`.
fn theta1_column(args: &[&str]) -> Vec<f64> {
    // The ranges are the point here, not the L* columns (101 rows of them took 11 s of CPU
    // and passed the 60 s patience under a loaded machine's contention); the Lss sweep
    // below still prints them.
    let mut all = vec!["table", "--ratio", "0.5", "--format", "csv", "--no-game"];
    all.extend(args);
    let out = finite(&all);
    let mut lines = out.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = header.iter().position(|h| h.starts_with("theta1")).unwrap();
    lines
        .map(|l| l.split(',').nth(col).unwrap().parse().unwrap())
        .collect()
}

#[test]
fn ranges_do_not_overflow_nor_round_to_a_fixed_grid() {
    let wide = theta1_column(&["--theta1-deg", "-1e308:1e308:1e307"]);
    assert_eq!(wide.len(), 21);
    let fine = theta1_column(&["--theta1-deg", "0:1e-9:1e-11"]);
    assert_eq!(fine.len(), 101);
    assert!(fine.windows(2).all(|w| w[0] < w[1]), "{fine:?}");
    let out = finite(&[
        "table",
        "--ratio",
        "0.5",
        "--theta1-deg",
        "90",
        "--lss",
        "1e-10:5e-10:1e-10",
        "--format",
        "csv",
    ]);
    assert_eq!(out.lines().count(), 6, "{out}");
}

#[test]
fn the_least_number_of_angles_that_works_is_stated() {
    refused(
        &[
            "game",
            "problems/pillar.toml",
            "--compare",
            "--angles",
            "32",
        ],
        &["--angles", "at least 49"],
    );
}

#[test]
fn a_huge_rod_angle_lands_on_the_angle_it_names() {
    // 1.000000000000002e18 (the nearest double) is 168° mod 360, exactly.
    let run_at = |deg: &str| {
        finite(&[
            "simulate",
            "problems/pillar.toml",
            "--rod-angle-deg",
            deg,
            "--duration",
            "0.05",
            "--format",
            "json",
        ])
    };
    assert_eq!(run_at("1.000000000000002e18"), run_at("168"));
}

#[test]
fn a_rod_tiny_against_the_room_says_why_the_sampling_is_too_fine() {
    let text = fs::read_to_string("problems/pillar.toml").unwrap();
    let tiny = problem_file("tiny-rod.toml", &text.replace("lss = 1.0", "lss = 1e-12"));
    // No sampling of at least 2 per Lss fits: the message does not suggest one.
    let err = refused(
        &["decompose", tiny.to_str().unwrap()],
        &[
            "--samples-per-lss",
            "rod lengths wide",
            "rod must be at least",
            "times longer",
        ],
    );
    assert!(
        !err.contains("0000000000") && !err.contains("use at most"),
        "{err}"
    );
    // 8 × 6 at Lss = 0.05 and 64 samples per Lss: 7.9e7 samples; 28.8 per Lss fit.
    let short = problem_file("short-rod.toml", &text.replace("lss = 1.0", "lss = 0.05"));
    refused(
        &["decompose", short.to_str().unwrap()],
        &["--samples-per-lss", "use at most 2.8"],
    );
}

#[test]
fn a_room_far_from_the_origin_or_in_tiny_units_is_the_same_room() {
    let text = fs::read_to_string("problems/pillar.toml").unwrap();
    let moved = problem_file(
        "moved.toml",
        &text
            .replace(
                "[[0.0, 0.0], [8.0, 0.0], [8.0, 6.0], [0.0, 6.0]]",
                "[[1e8, 0.0], [100000008.0, 0.0], [100000008.0, 6.0], [1e8, 6.0]]",
            )
            .replace(
                "[[3.0, 2.0], [5.0, 2.0], [5.0, 4.0], [3.0, 4.0]]",
                "[[100000003.0, 2.0], [100000005.0, 2.0], [100000005.0, 4.0], [100000003.0, 4.0]]",
            ),
    );
    let regions = |file: &str| {
        let out = finite(&["decompose", file, "--format", "json"]);
        let doc: serde_json::Value = serde_json::from_str(&out).unwrap();
        (
            doc["regions"].clone(),
            doc["cells"].clone(),
            doc["decision"].clone(),
        )
    };
    assert_eq!(
        regions(moved.to_str().unwrap()),
        regions("problems/pillar.toml")
    );
    let open = fs::read_to_string("problems/open-room.toml").unwrap();
    let scaled = open
        .lines()
        .map(|l| {
            if l.starts_with("vertices") || l.starts_with("lss") || l.starts_with("target =") {
                scale_numbers(l, 1e-12)
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    let tiny = problem_file("open-tiny.toml", &scaled);
    assert_eq!(
        regions(tiny.to_str().unwrap()),
        regions("problems/open-room.toml")
    );
}

/// `line` with every decimal number times `s`.
fn scale_numbers(line: &str, s: f64) -> String {
    let mut out = String::new();
    let mut num = String::new();
    for c in line.chars().chain(std::iter::once(' ')) {
        if c.is_ascii_digit() || c == '.' || (c == '-' && num.is_empty()) || c == 'e' {
            num.push(c);
            continue;
        }
        if !num.is_empty() {
            match num.parse::<f64>() {
                Ok(v) => out += &format!("{:e}", v * s),
                Err(_) => out += &num,
            }
            num.clear();
        }
        out.push(c);
    }
    out.pop();
    out
}

/// The fast straight-line rotation 0 → −x (negative sense, Vo = Lss = 1) at Vt next to 1:
/// Vt · ½ ln(sec x + tan x), the limit Vt → 1 of the time (at Vt = Vo the rate is
/// 2 cos θ), with an error O(1 − Vt) relative: independent of vigil's elliptic integrals
/// and quadrature.
fn fast_distance_limit(vt: f64, x_deg: f64) -> f64 {
    let x = x_deg.to_radians();
    vt * 0.5 * (1.0 / x.cos() + x.tan()).ln()
}

#[test]
fn a_speed_ratio_one_ulp_below_one_gives_the_exact_distance_and_says_what_the_socp_gave() {
    // The long property run's minimal case (seed 20261221): exit 1, "conic solver failed
    // (lower-bound SOCP): status DualInfeasible"; and its closed form gave 2.5 for the
    // true 0.8318 (the terms cancel as Vt/Vo → 1). Its neighbours 1 − 2⁻⁵², 1 − 1e-15 and
    // 1 − 1e-12 too (the closed form was 1.125, 0.944, 0.83196).
    let theta1 = "-68.54290317287374";
    for vt in [
        "0.9999999999999999",
        "0.9999999999999998",
        "0.999999999999999",
        "0.999999999999",
    ] {
        let args = [
            "bound",
            "--headings",
            "32",
            "--vt",
            vt,
            "--vo",
            "1",
            "--lss",
            "1",
            "--theta0-deg",
            "0",
            "--theta1-deg",
            theta1,
            "--format",
            "json",
        ];
        let doc: serde_json::Value = serde_json::from_str(&finite(&args)).unwrap();
        let exact = doc["exact"]["distance"].as_f64().unwrap();
        let want = fast_distance_limit(vt.parse().unwrap(), 68.54290317287374);
        assert!(
            (exact - want).abs() <= 1e-10 * want,
            "{vt}: {exact} vs {want}"
        );
        // Each SOCP end is a number on the right side of the exact distance, or null with
        // its reason.
        let socp = &doc["socp"];
        let (lower, upper) = (&socp["lower"], &socp["upper"]);
        match lower["distance"].as_f64() {
            Some(l) => assert!(l <= exact * (1.0 + 1e-9), "{vt}: {socp}"),
            None => assert!(lower["reason"].as_str().unwrap().starts_with("unavailable")),
        }
        match upper["distance"].as_f64() {
            Some(u) => assert!(u >= exact * (1.0 - 1e-9), "{vt}: {socp}"),
            None => assert!(upper["reason"].is_string(), "{vt}: {socp}"),
        }
        // table: JSON null with the reason, an empty CSV cell, "none" in the text.
        let table = |format: &str| {
            finite(&[
                "table",
                "--no-game",
                "--headings",
                "32",
                "--vt",
                vt,
                "--vo",
                "1",
                "--lss",
                "1",
                "--theta0-deg",
                "0",
                "--theta1-deg",
                theta1,
                "--format",
                format,
            ])
        };
        let rows: serde_json::Value = serde_json::from_str(&table("json")).unwrap();
        let row = &rows[0];
        assert_eq!(row["exact_distance"].as_f64(), Some(exact), "{row}");
        assert_eq!(row["socp_lower_distance"], lower["distance"], "{row}");
        assert_eq!(row["socp_lower_reason"], lower["reason"], "{row}");
        let csv = table("csv");
        let cells: Vec<&str> = csv.lines().nth(1).unwrap().split(',').collect();
        let lower_cell = lower["distance"]
            .as_f64()
            .map_or(String::new(), |l| l.to_string());
        assert_eq!(cells[8], lower_cell, "{csv}");
        if lower["distance"].is_null() {
            assert!(table("table").contains("none: unavailable"), "{vt}");
        }
    }
    // The case itself has no certified lower end from the solver (were one found, it would
    // be checked above): today it is null with its reason.
    let out = finite(&[
        "bound",
        "--headings",
        "32",
        "--vt",
        "0.9999999999999999",
        "--vo",
        "1",
        "--lss",
        "1",
        "--theta0-deg",
        "0",
        "--theta1-deg",
        theta1,
    ]);
    assert!(out.contains("none (unavailable"), "{out}");
    // plot bounds at one ulp below 1 (it exited 1: the relaxation "infeasible").
    let svg = std::env::temp_dir().join(format!("vigil-robust-ulp-{}.svg", std::process::id()));
    let svg = svg.to_str().unwrap();
    finite(&[
        "plot",
        "bounds",
        "--ratio",
        "0.9999999999999999",
        "--out",
        svg,
    ]);
    fs::remove_file(svg).ok();
}
