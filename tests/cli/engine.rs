//! Integration tests of `vigil bound` and `vigil table`: the real binary, its JSON keys,
//! CSV header and row counts, exit codes and one-line errors for each bad-input class.

use std::path::PathBuf;

use crate::common::{num_at, parsed, stderr, stdout, vigil};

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
    let v = parsed(&vigil(&args));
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
        num_at(&v, key);
    }
    for key in ["exact", "socp"] {
        let s = v[key]["sense"].as_str().expect("sense is a string");
        assert!(s == "positive" || s == "negative", "{key}.sense = {s}");
    }
    assert_eq!(v["paper"]["sense"], "positive");
    assert_eq!(num_at(&v, "socp.headings"), 128.0);
    // 280° the paper's way, 80° the other: exact takes the negative sense.
    assert_eq!(v["exact"]["sense"], "negative");
    assert_eq!(v["socp"]["sense"], v["exact"]["sense"]);
    let (lo, ex, up) = (
        num_at(&v, "socp.lower.time"),
        num_at(&v, "exact.time"),
        num_at(&v, "socp.upper.time"),
    );
    assert!(
        lo <= ex && ex <= up && (up - lo) / ex < 1e-3,
        "{lo} {ex} {up}"
    );
    assert!(num_at(&v, "exact.distance") < num_at(&v, "paper.distance"));
    // L = Vt t.
    assert!((num_at(&v, "paper.distance") - 0.75 * num_at(&v, "paper.time")).abs() < 1e-12);
    // No schedule unless asked for; with --schedule one node per heading plus the start.
    assert!(v["socp"]["upper"].get("nodes").is_none());
    args.push("--schedule");
    let v = parsed(&vigil(&args));
    let nodes = v["socp"]["upper"]["nodes"].as_array().expect("nodes");
    assert_eq!(nodes.len(), 129);
    assert!((nodes[0]["phi_deg"].as_f64().unwrap() - (-30.0)).abs() < 1e-9);
}

/// Minimum rotation time from the rates alone, by composite Simpson quadrature (no
/// elliptic integral): Lss·|ω±| = √(Vo² − Vt² sin²θ) ∓ Vt cos θ, so
/// t₊ = ∫ Lss dθ / (√(…) − Vt cos θ) over θ₀ → θ₀ + Δ₊ and t₋ = ∫ Lss dθ / (√(…) + Vt cos θ)
/// over θ₀ − Δ₋ → θ₀, with Δ₊ the counter-clockwise rotation from θ₀ to θ₁ and Δ₋ = 2π − Δ₊.
fn quadrature_times(vt: f64, vo: f64, lss: f64, theta0_deg: f64, theta1_deg: f64) -> (f64, f64) {
    let tau = std::f64::consts::TAU;
    let t0 = theta0_deg.to_radians();
    let dpos = (theta1_deg - theta0_deg).to_radians().rem_euclid(tau);
    let root = |t: f64| (vo * vo - vt * vt * t.sin().powi(2)).sqrt();
    let simpson = |f: &dyn Fn(f64) -> f64, a: f64, b: f64| {
        let n = 20_000;
        let h = (b - a) / n as f64;
        let inner: f64 = (1..n)
            .map(|i| f(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 })
            .sum();
        h / 3.0 * (f(a) + inner + f(b))
    };
    if dpos == 0.0 {
        return (0.0, 0.0);
    }
    let pos = simpson(&|t| lss / (root(t) - vt * t.cos()), t0, t0 + dpos);
    let neg = simpson(&|t| lss / (root(t) + vt * t.cos()), t0 - (tau - dpos), t0);
    (pos, neg)
}

/// A CSV text as rows of name → field.
fn csv_rows(text: &str) -> Vec<std::collections::HashMap<String, String>> {
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .expect("a header")
        .split(',')
        .map(String::from)
        .collect();
    lines
        .map(|l| {
            let fields: Vec<&str> = l.split(',').collect();
            assert_eq!(fields.len(), header.len(), "{l}");
            header
                .iter()
                .cloned()
                .zip(fields.iter().map(|f| f.to_string()))
                .collect()
        })
        .collect()
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs().max(1e-300)
}

/// `bound`'s CSV row and its table hold the numbers of its JSON (the CSV to the last digit,
/// the table to its six figures), and those agree with the rates integrated by quadrature:
/// the paper's positive-sense time, the exact minimum over both senses, L = Vt·t, and
/// tightening = exact/paper.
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
    let table = stdout(&o);
    assert!(table.contains("paper") && table.contains("socp upper") && table.contains("negative"));

    let mut jargs = BOUND.to_vec();
    jargs.extend(["--format", "json"]);
    let j = parsed(&vigil(&jargs));
    let csv = &csv_rows(&text)[0];
    let field = |k: &str| {
        csv[k]
            .parse::<f64>()
            .unwrap_or_else(|_| panic!("{k}: {}", csv[k]))
    };
    for (key, path) in [
        ("paper_time", "paper.time"),
        ("paper_distance", "paper.distance"),
        ("exact_time", "exact.time"),
        ("exact_distance", "exact.distance"),
        ("socp_lower_time", "socp.lower.time"),
        ("socp_lower_distance", "socp.lower.distance"),
        ("socp_upper_time", "socp.upper.time"),
        ("socp_upper_distance", "socp.upper.distance"),
        ("socp_headings", "socp.headings"),
        ("tightening", "tightening"),
        ("vt", "input.vt"),
        ("theta1_deg", "input.theta1_deg"),
    ] {
        assert_eq!(field(key), num_at(&j, path), "{key}");
    }
    assert_eq!(csv["exact_sense"], j["exact"]["sense"].as_str().unwrap());
    assert_eq!(csv["socp_sense"], j["socp"]["sense"].as_str().unwrap());
    // The table: per method its sense, then time and distance at six significant figures.
    for (label, key) in [
        ("paper", "paper"),
        ("exact", "exact"),
        ("socp lower", "socp.lower"),
        ("socp upper", "socp.upper"),
    ] {
        let line = table
            .lines()
            .find(|l| l.trim_start().starts_with(label) && !l.contains('='))
            .unwrap_or_else(|| panic!("no {label} row: {table}"));
        let words: Vec<&str> = line.split_whitespace().collect();
        let n = words.len();
        let (t, d): (f64, f64) = (words[n - 2].parse().unwrap(), words[n - 1].parse().unwrap());
        assert!(
            close(t, num_at(&j, &format!("{key}.time")), 5e-6),
            "{label}: {line}"
        );
        assert!(
            close(d, num_at(&j, &format!("{key}.distance")), 5e-6),
            "{label}: {line}"
        );
    }
    // Independent numbers: the rates integrated.
    let vt = 0.75;
    let (pos, neg) = quadrature_times(vt, 1.0, 2.0, -30.0, 250.0);
    assert!(close(num_at(&j, "paper.time"), pos, 1e-9), "{pos}");
    assert!(close(num_at(&j, "exact.time"), pos.min(neg), 1e-9), "{neg}");
    assert_eq!(
        j["exact"]["sense"],
        if neg < pos { "negative" } else { "positive" }
    );
    for m in ["paper", "exact", "socp.lower", "socp.upper"] {
        let (t, d) = (
            num_at(&j, &format!("{m}.time")),
            num_at(&j, &format!("{m}.distance")),
        );
        assert!(close(d, vt * t, 1e-12), "{m}: L = Vt t");
    }
    let tightening = num_at(&j, "exact.distance") / num_at(&j, "paper.distance");
    assert!(close(num_at(&j, "tightening"), tightening, 1e-12));
}

/// Every row of a sweep over all five flags comes in the documented order (speeds — each
/// Vt with each Vo — then Lss, θ₀, θ₁, the last varying fastest), and each row holds its
/// own requirement's numbers: the exact distance equals Vt times the quadrature minimum.
#[test]
fn table_rows_follow_the_documented_order() {
    let (vts, vos, lsss, t0s, t1s) = (
        [0.5, 0.8],
        [1.0, 2.0],
        [1.0, 1.5],
        [-90.0, 0.0],
        [45.0, 200.0, 300.0],
    );
    let o = vigil(&[
        "table",
        "--vt",
        "0.5,0.8",
        "--vo",
        "1,2",
        "--lss",
        "1,1.5",
        "--theta0-deg",
        "-90,0",
        "--theta1-deg",
        "45,200,300",
        "--headings",
        "16",
        "--format",
        "csv",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let rows = csv_rows(&stdout(&o));
    let mut want = Vec::new();
    for vt in vts {
        for vo in vos {
            for lss in lsss {
                for t0 in t0s {
                    for t1 in t1s {
                        want.push([vt, vo, lss, t0, t1]);
                    }
                }
            }
        }
    }
    assert_eq!(rows.len(), want.len());
    for (i, (r, w)) in rows.iter().zip(&want).enumerate() {
        let f = |k: &str| r[k].parse::<f64>().unwrap();
        let got = [f("vt"), f("vo"), f("lss"), f("theta0_deg"), f("theta1_deg")];
        assert_eq!(&got, w, "row {i}");
        let (pos, neg) = quadrature_times(w[0], w[1], w[2], w[3], w[4]);
        assert!(
            close(f("exact_distance"), w[0] * pos.min(neg), 1e-9),
            "row {i} {w:?}: {} vs {}",
            f("exact_distance"),
            w[0] * pos.min(neg)
        );
    }
}

/// Vt/Vo = 1 − 1e-16 is valid input (Vt < Vo); the rotation then takes ~1e16 time units and
/// the SOCP finds no schedule meeting the sufficient conditions. That used to be exit 1 (a
/// machinery failure); it is now a result (issue 12): exit 0, the exact distance and the
/// certified lower end, the upper end "none". (The exit-1 path of a solver failure is
/// tested in `socp::tests::solver_failure_is_an_error_not_a_number`; Lss = 1e300, which made
/// Clarabel stop with a numerical error, is refused up front as bad input, exit 2.)
#[test]
fn a_ratio_next_to_one_is_a_result_not_a_solver_failure() {
    for cmd in ["bound", "table"] {
        let o = vigil(&[
            cmd,
            "--vt",
            "0.9999999999999999",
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
        ]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(0), "{cmd}: {err}");
        let doc: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let upper = if cmd == "bound" {
            doc["socp"]["upper"]["distance"].clone()
        } else {
            doc[0]["socp_upper_distance"].clone()
        };
        assert!(upper.is_null(), "{cmd}: {doc}");
    }
}

/// Closing stdout early is not a failure: a 800 kB table read for one byte exits 0 and
/// says nothing on stderr (`--no-game`: the L\* columns of 7,201 rows would take minutes).
#[test]
fn closed_stdout_exits_0() {
    use std::io::Read;
    use std::process::{Command, Stdio};
    let mut child = Command::new(crate::common::binary())
        .args([
            "table",
            "--format",
            "csv",
            "--ratio",
            "0.5",
            "--theta1-deg",
            "0:360:0.05",
            "--headings",
            "1",
            "--no-game",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the vigil binary runs");
    let mut out = child.stdout.take().unwrap();
    let mut byte = [0u8; 1];
    out.read_exact(&mut byte).expect("one byte");
    drop(out);
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(o.stderr.is_empty(), "{}", stderr(&o));
}

/// The README's figure for `plots/unsafe.svg` (Vt/Vo = 0.75, the 30° grid): lstar_lower /
/// paper "up to 1.37, at θ₀ = 90°, θ₁ = −120°", asserted at the value it quotes (to its two
/// decimals) and as the largest of θ₀ ∈ {90°, 120°}, θ₁ ∈ {−120°, −90°} (measured 1.3651
/// with the fine phase-2 candidates, 1.3646 before them; the runner-up of the whole grid,
/// 1.3649 at θ₀ = 120°, θ₁ = −90°, the peak with one reaction, is among them), with `paper_unsafe` set exactly
/// where the ratio exceeds 1. That these four hold the maximum over the grid, and that at
/// most 84 of the 169 cells are above 1, is
/// `table::tests::unsafe_figure_maximum_and_count_bounded_by_the_upper_end` (every other
/// cell's upper end is below 1.355); the whole grid is the ignored
/// `table::tests::unsafe_figure_grid_at_the_readme_values`, which `.ci/run` runs.
#[test]
fn unsafe_figure_peaks_where_the_readme_says() {
    let o = vigil(&[
        "table",
        "--ratio",
        "0.75",
        "--theta0-deg",
        "90,120",
        "--theta1-deg=-120,-90",
        "--format",
        "csv",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let rows = csv_rows(&stdout(&o));
    assert_eq!(rows.len(), 4);
    let f = |r: &std::collections::HashMap<String, String>, k: &str| r[k].parse::<f64>().unwrap();
    let ratio = |r| f(r, "lstar_lower_distance") / f(r, "paper_distance");
    let peak = rows
        .iter()
        .find(|r| f(r, "theta0_deg") == 90.0 && f(r, "theta1_deg") == -120.0)
        .unwrap();
    let top = ratio(peak);
    assert!((1.365..1.375).contains(&top), "{top}");
    for r in &rows {
        assert!(ratio(r) <= top, "{r:?} above the peak {top}");
        assert_eq!(r["paper_unsafe"] == "true", ratio(r) > 1.0, "{r:?}");
    }
}

/// A write that fails for another reason than a closed pipe is a failure of the machinery:
/// with stdout on `/dev/full` (every write fails with "no space left") `bound` and `table`
/// exit 1 with one line on stderr, the README's "machinery failure exit 1" through the real
/// binary (the solver's own exit-1 path is mapped by the same `Failure::report`, tested in
/// `cli::failure::tests`). Skipped where there is no `/dev/full`.
#[test]
fn failed_write_exits_1() {
    use std::fs::OpenOptions;
    use std::process::{Command, Stdio};
    let Ok(full) = OpenOptions::new().write(true).open("/dev/full") else {
        eprintln!("no /dev/full: skipped");
        return;
    };
    let common = [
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
    ];
    for cmd in [
        &["bound"][..],
        &["table", "--no-game", "--format", "csv"][..],
    ] {
        let o = Command::new(crate::common::binary())
            .args(cmd)
            .args(common)
            .stdout(Stdio::from(full.try_clone().unwrap()))
            .stderr(Stdio::piped())
            .output()
            .expect("the vigil binary runs");
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{cmd:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{cmd:?}: {err}");
        assert!(err.contains("writing output failed"), "{cmd:?}: {err}");
    }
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
        let fixed = parsed(&game)["fixed_sense"]["distance"].as_f64().unwrap();
        assert!((fixed - upper).abs() <= 1e-9, "{r:?}: game {fixed}");
    }
    // The JSON rows carry the same keys, with the CSV's values; --no-game drops them. The
    // sweep's first row alone (θ₁ varies fastest, then θ₀, then the ratio: the first row
    // is 0.5, -85°, 85°) is the same row as `v[0]` of the whole sweep, without seven more
    // L* searches.
    let mut json_args = args.to_vec();
    json_args[2] = "0.5";
    json_args[4] = "-85";
    json_args[6] = "85";
    let last = json_args.len() - 1;
    json_args[last] = "json";
    let v = parsed(&vigil(&json_args));
    assert_eq!(v.as_array().map(Vec::len), Some(1), "{v}");
    for (i, key) in lstar.split(',').skip(1).enumerate() {
        let (got, csv) = (&v[0][key], &rows[0][11 + i]);
        match (got.as_f64(), got.as_str()) {
            (Some(x), _) => assert_eq!(x, csv.parse::<f64>().unwrap(), "{key}"),
            (None, Some(t)) => assert_eq!(t, csv, "{key}"),
            (None, None) => assert_eq!(&got.to_string(), csv, "{key}: {got}"),
        }
    }
    json_args.push("--no-game");
    let v = parsed(&vigil(&json_args));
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
    let v = parsed(&a);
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
        let faer = parsed(&vigil(&args));
        let mut q = BOUND.to_vec();
        q.extend(["--format", "json"]);
        let qdldl = parsed(&vigil(&q));
        for key in ["socp.lower.time", "socp.upper.time"] {
            let (a, b) = (num_at(&faer, key), num_at(&qdldl, key));
            assert!((a - b).abs() <= 1e-6 * b, "{key}: faer {a} vs qdldl {b}");
        }
    } else {
        assert_eq!(o.status.code(), Some(2));
        assert!(stderr(&o).contains("faer-backend"));
    }
}
