//! Integration tests of `vigil bound` and `vigil table`: the real binary, its JSON keys,
//! CSV header and row counts, exit codes and one-line errors for each bad-input class.

use std::path::PathBuf;
use std::process::{Command, Output};

fn vigil(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_vigil"))
        .args(args)
        .output()
        .expect("the vigil binary runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).expect("utf-8 stdout")
}

fn stderr(o: &Output) -> String {
    String::from_utf8(o.stderr.clone()).expect("utf-8 stderr")
}

fn json(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "vigil failed: {}", stderr(o));
    serde_json::from_slice(&o.stdout).expect("valid JSON on stdout")
}

fn num(v: &serde_json::Value, path: &str) -> f64 {
    let mut cur = v;
    for key in path.split('.') {
        cur = cur.get(key).unwrap_or_else(|| panic!("missing key {path}"));
    }
    cur.as_f64()
        .unwrap_or_else(|| panic!("{path} is not a number: {cur}"))
}

const BOUND: &[&str] = &[
    "bound",
    "--vt",
    "0.75",
    "--vo",
    "1",
    "--lss",
    "2",
    "--theta0-deg",
    "-30",
    "--theta1-deg",
    "250",
];

#[test]
fn bound_json_has_every_key_and_a_consistent_bracket() {
    let mut args = BOUND.to_vec();
    args.extend(["--format", "json", "--headings", "128"]);
    let v = json(&vigil(&args));
    for key in [
        "paper.time",
        "paper.distance",
        "exact.time",
        "exact.distance",
        "socp.headings",
        "socp.lower.time",
        "socp.lower.distance",
        "socp.upper.time",
        "socp.upper.distance",
        "socp.solve_seconds",
    ] {
        num(&v, key);
    }
    for key in ["exact", "socp"] {
        let s = v[key]["sense"].as_str().expect("sense is a string");
        assert!(s == "positive" || s == "negative", "{key}.sense = {s}");
    }
    assert_eq!(v["paper"]["sense"], "positive");
    assert_eq!(num(&v, "socp.headings"), 128.0);
    // 280° the paper's way, 80° the other: exact takes the negative sense.
    assert_eq!(v["exact"]["sense"], "negative");
    assert_eq!(v["socp"]["sense"], v["exact"]["sense"]);
    let (lo, ex, up) = (
        num(&v, "socp.lower.time"),
        num(&v, "exact.time"),
        num(&v, "socp.upper.time"),
    );
    assert!(
        lo <= ex && ex <= up && (up - lo) / ex < 1e-3,
        "{lo} {ex} {up}"
    );
    assert!(num(&v, "exact.distance") < num(&v, "paper.distance"));
    // L = Vt t.
    assert!((num(&v, "paper.distance") - 0.75 * num(&v, "paper.time")).abs() < 1e-12);
    // No schedule unless asked for; with --schedule one node per heading plus the start.
    assert!(v["socp"]["upper"].get("nodes").is_none());
    args.push("--schedule");
    let v = json(&vigil(&args));
    let nodes = v["socp"]["upper"]["nodes"].as_array().expect("nodes");
    assert_eq!(nodes.len(), 129);
    assert!((nodes[0]["phi_deg"].as_f64().unwrap() - (-30.0)).abs() < 1e-9);
}

#[test]
fn bound_csv_and_table() {
    let mut args = BOUND.to_vec();
    args.extend(["--format", "csv"]);
    let o = vigil(&args);
    assert!(o.status.success());
    let text = stdout(&o);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 2);
    let header: Vec<&str> = lines[0].split(',').collect();
    let row: Vec<&str> = lines[1].split(',').collect();
    assert_eq!(header.len(), row.len());
    assert!(header.contains(&"socp_upper_distance"));
    let o = vigil(BOUND);
    assert!(o.status.success());
    let text = stdout(&o);
    assert!(text.contains("paper") && text.contains("socp upper") && text.contains("negative"));
}

const HEADER: &str = "vt,vo,lss,theta0_deg,theta1_deg,paper_distance,exact_distance,exact_sense,socp_lower_distance,socp_upper_distance,tightening";

#[test]
fn default_table_csv() {
    let o = vigil(&["table", "--format", "csv", "--headings", "64", "--no-game"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some(HEADER));
    let rows: Vec<Vec<String>> = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    // θ₁ = 15°…360° step 15° (24 values) for 4 ratios.
    assert_eq!(rows.len(), 96);
    let ratios: Vec<f64> = rows.iter().map(|r| r[0].parse::<f64>().unwrap()).collect();
    assert_eq!(ratios[0], 0.25);
    assert_eq!(ratios[95], 0.9);
    for r in &rows {
        assert_eq!(r.len(), 11);
        let f = |i: usize| r[i].parse::<f64>().unwrap();
        let (paper, exact, lo, up, tight) = (f(5), f(6), f(8), f(9), f(10));
        assert!(exact <= paper * (1.0 + 1e-12));
        assert!(lo <= exact * (1.0 + 1e-12) && exact <= up * (1.0 + 1e-12));
        if paper > 0.0 {
            assert!((tight - exact / paper).abs() < 1e-12);
        } else {
            assert_eq!(tight, 1.0);
        }
        assert!(r[7] == "positive" || r[7] == "negative");
    }
}

/// The L* columns: the header is today's followed by the bracket's four columns, and
/// every row satisfies exact ≤ lower ≤ upper, with paper_unsafe = paper < lower and the
/// upper end equal to `vigil game`'s fixed-sense distance in the sense it names (the
/// negative sense is the positive one of the mirrored requirement θ ↦ 180° − θ).
#[test]
fn table_lstar_columns() {
    let args = [
        "table",
        "--ratio",
        "0.5,0.75",
        "--theta0-deg",
        "-85,30",
        "--theta1-deg",
        "85,200",
        "--headings",
        "32",
        "--format",
        "csv",
    ];
    let o = vigil(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let mut lines = text.lines();
    let lstar = ",lstar_lower_distance,lstar_upper_distance,lstar_upper_sense,paper_unsafe";
    assert_eq!(lines.next(), Some(format!("{HEADER}{lstar}").as_str()));
    let rows: Vec<Vec<String>> = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    assert_eq!(rows.len(), 8);
    for r in &rows {
        assert_eq!(r.len(), 15);
        let f = |i: usize| r[i].parse::<f64>().unwrap();
        let (paper, exact, lower, upper) = (f(5), f(6), f(11), f(12));
        assert!(exact <= lower && lower <= upper, "{r:?}");
        assert_eq!(r[14] == "true", paper < lower, "{r:?}");
        let (t0, t1) = (f(3), f(4));
        let (a, b) = match r[13].as_str() {
            "positive" => (t0, t1),
            "negative" => (180.0 - t0, 180.0 - t1),
            other => panic!("sense {other}"),
        };
        let game = vigil(&[
            "game",
            "--vt",
            &r[0],
            "--vo",
            &r[1],
            "--lss",
            &r[2],
            "--theta0-deg",
            &a.to_string(),
            "--theta1-deg",
            &b.to_string(),
            "--grid",
            "11",
            "--format",
            "json",
        ]);
        let fixed = json(&game)["fixed_sense"]["distance"].as_f64().unwrap();
        assert!((fixed - upper).abs() <= 1e-9, "{r:?}: game {fixed}");
    }
    // The JSON rows carry the same keys; --no-game drops them.
    let mut json_args = args.to_vec();
    let last = json_args.len() - 1;
    json_args[last] = "json";
    let v = json(&vigil(&json_args));
    for key in lstar.split(',').skip(1) {
        assert!(v[0].get(key).is_some(), "{key}");
    }
    json_args.push("--no-game");
    let v = json(&vigil(&json_args));
    assert!(v[0].get("lstar_lower_distance").is_none());
}

#[test]
fn table_sweeps_json_and_determinism() {
    let args = [
        "table",
        "--vt",
        "0.5,0.8",
        "--vo",
        "1:2:1",
        "--lss",
        "1.5",
        "--theta0-deg",
        "-90:90:90",
        "--theta1-deg",
        "45,200",
        "--headings",
        "32",
        "--format",
        "json",
    ];
    let a = vigil(&args);
    let v = json(&a);
    let rows = v.as_array().expect("an array of rows");
    assert_eq!(rows.len(), 2 * 2 * 3 * 2);
    for r in rows {
        for key in [
            "vt",
            "vo",
            "lss",
            "theta0_deg",
            "theta1_deg",
            "paper_distance",
            "exact_distance",
            "socp_lower_distance",
            "socp_upper_distance",
            "tightening",
        ] {
            assert!(r[key].is_number(), "{key}");
        }
    }
    let b = vigil(&args);
    assert_eq!(a.stdout, b.stdout, "same input, same bytes");
}

#[test]
fn table_svg_holds_one_exact_line_per_ratio() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("table-svg");
    let path = dir.join("t.svg");
    let _ = std::fs::remove_file(&path);
    let o = vigil(&[
        "table",
        "--headings",
        "32",
        "--ratio",
        "0.3,0.6,0.9",
        "--theta1-deg",
        "30:330:60",
        "--svg",
        path.to_str().unwrap(),
        "--format",
        "csv",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let svg = std::fs::read_to_string(&path).expect("svg written");
    let doc = roxmltree::Document::parse(&svg).expect("well-formed SVG");
    let texts: Vec<String> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text().map(String::from))
        .collect();
    for r in ["0.3", "0.6", "0.9"] {
        assert!(
            texts.iter().any(|t| t.contains(&format!("Vt/Vo = {r}"))),
            "legend for {r}: {texts:?}"
        );
    }
    assert!(texts.iter().any(|t| t.contains("θ₁")));
    // One filled band per ratio.
    let bands = doc
        .descendants()
        .filter(|n| n.has_tag_name("polygon"))
        .count();
    assert!(bands >= 3, "{bands} bands");
}

/// Every bad-input class: exit status 2, nothing on stdout, one line on stderr naming the flag.
#[test]
fn bad_input_is_a_one_line_error() {
    let base = |vt: &'static str, vo: &'static str, lss: &'static str| {
        vec![
            "bound",
            "--vt",
            vt,
            "--vo",
            vo,
            "--lss",
            lss,
            "--theta0-deg",
            "0",
            "--theta1-deg",
            "90",
        ]
    };
    let with = |mut v: Vec<&'static str>, extra: &[&'static str]| {
        v.extend_from_slice(extra);
        v
    };
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (base("1", "1", "1"), "--vo"),
        (base("2", "1", "1"), "--vo"),
        (base("0.5", "1", "0"), "--lss"),
        (base("0.5", "1", "-2"), "--lss"),
        (base("nan", "1", "1"), "--vt"),
        (base("0.5", "inf", "1"), "--vo"),
        (base("0.5", "1", "abc"), "--lss"),
        (base("-0.5", "1", "1"), "--vt"),
        (
            with(base("0.5", "1", "1"), &["--headings", "0"]),
            "--headings",
        ),
        (
            with(base("0.5", "1", "1"), &["--headings", "100000000000"]),
            "--headings",
        ),
        (
            vec![
                "bound",
                "--vt",
                "0.5",
                "--vo",
                "1",
                "--lss",
                "1",
                "--theta0-deg",
                "NaN",
                "--theta1-deg",
                "1",
            ],
            "--theta0-deg",
        ),
        (vec!["table", "--theta1-deg", "10:0:5"], "--theta1-deg"),
        (vec!["table", "--theta1-deg", "0:10:0"], "--theta1-deg"),
        (vec!["table", "--theta1-deg", ""], "--theta1-deg"),
        (vec!["table", "--theta0-deg", "1:2"], "--theta0-deg"),
        (vec!["table", "--ratio", "1.2"], "--ratio"),
        (vec!["table", "--ratio", "0.5", "--vt", "0.5"], "--vt"),
        (vec!["table", "--vt", "0.5", "--vo", "0.4"], "--vo"),
        (
            vec!["table", "--theta1-deg", "0:1000000:0.01"],
            "--theta1-deg",
        ),
        (vec!["table", "--lss", "0"], "--lss"),
        (vec!["bound", "--vt", "0.5", "--vo", "1"], "--lss"),
    ];
    for (args, flag) in cases {
        let o = vigil(&args);
        let err = stderr(&o);
        assert_eq!(
            o.status.code(),
            Some(2),
            "{args:?}: status {:?}, stderr {err}",
            o.status
        );
        assert!(o.stdout.is_empty(), "{args:?}: stdout not empty");
        assert_eq!(
            err.trim_end().lines().count(),
            1,
            "{args:?}: not one line: {err}"
        );
        assert!(err.contains(flag), "{args:?}: {err} does not name {flag}");
    }
}

#[test]
fn faer_backend_without_the_feature_is_reported() {
    let mut args = BOUND.to_vec();
    args.extend(["--linear-solver", "faer"]);
    let o = vigil(&args);
    if cfg!(feature = "faer-backend") {
        // Same programmes, another factorisation: the certified numbers agree closely.
        args.extend(["--format", "json"]);
        let faer = json(&vigil(&args));
        let mut q = BOUND.to_vec();
        q.extend(["--format", "json"]);
        let qdldl = json(&vigil(&q));
        for key in ["socp.lower.time", "socp.upper.time"] {
            let (a, b) = (num(&faer, key), num(&qdldl, key));
            assert!((a - b).abs() <= 1e-6 * b, "{key}: faer {a} vs qdldl {b}");
        }
    } else {
        assert_eq!(o.status.code(), Some(2));
        assert!(stderr(&o).contains("faer-backend"));
    }
}
