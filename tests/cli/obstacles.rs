//! `vigil table FILE` (the escape-distance table among a problem file's obstacles) and the
//! obstacle bracket of `vigil decompose --at`.

use crate::common::*;

const HEADER: &str = "point,x,y,heading_deg,rod_deg,free_distance,free_sense,obstacle_lower_distance,obstacle_upper_distance,obstacle_sense,outcome";

const FILES: [&str; 8] = [
    "convex-corner",
    "corridor",
    "diffdrive-corner",
    "diffdrive-open",
    "nonconvex-corner",
    "open-room",
    "pillar",
    "rectangle",
];

/// Over every problem file (on a coarse grid of headings and rod angles): the header
/// verbatim, the outcomes named as documented, obstacles only restrict the observer
/// (obstacle_lower ≥ free exact − 1e-9), lower ≤ upper, and no numbers without a bracket;
/// the gap (upper − lower)/upper ≤ 10⁻² in every bracket of this sample (measured: at
/// most 4.9·10⁻³; the full count over the default grid in docs/obstacles.md), and brackets
/// are a fifth of the rows or more, so the gap check is not vacuous.
#[test]
fn table_file_rows_over_every_problem() {
    let (mut rows, mut brackets, mut wide) = (0, 0, Vec::new());
    for f in FILES {
        let path = format!("problems/{f}.toml");
        let out = ok(&[
            "table",
            &path,
            "--heading-deg",
            "0:315:45",
            "--rod-deg",
            "0:270:90",
            "--format",
            "csv",
        ]);
        let text = String::from_utf8(out).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some(HEADER), "{f}");
        for line in lines {
            rows += 1;
            let c: Vec<&str> = line.split(',').collect();
            assert_eq!(c.len(), 11, "{f}: {line}");
            let num = |i: usize| c[i].parse::<f64>().ok();
            match c[10] {
                "bracket" => {
                    let (free, lo, up) = (num(5).unwrap(), num(7).unwrap(), num(8).unwrap());
                    assert!(lo >= free - 1e-9, "{f}: {line}");
                    assert!(lo <= up, "{f}: {line}");
                    assert!(!c[9].is_empty());
                    brackets += 1;
                    if up - lo > 1e-2 * up {
                        wide.push(line.to_string());
                    }
                }
                "escapes" | "blocked" | "undetermined" => {
                    assert!(c[8].is_empty() && c[9].is_empty(), "{f}: {line}");
                }
                other => panic!("{f}: unknown outcome {other}"),
            }
        }
    }
    assert!(5 * brackets >= rows, "{brackets} brackets in {rows} rows");
    assert!(wide.is_empty(), "{} gaps above 1e-2: {wide:?}", wide.len());
}

/// JSON: the same keys per row plus, with --schedule, the upper schedule, whose start is the
/// upper distance from the point; the same bytes twice; the figure is written.
#[test]
fn table_file_json_schedule_and_svg() {
    let dir = std::env::temp_dir().join(format!("vigil-obs-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let svg = dir.join("t.svg");
    let args = [
        "table",
        "problems/pillar.toml",
        "--point",
        "0,7",
        "--heading-deg",
        "0:90:45",
        "--rod-deg",
        "0",
        "--format",
        "json",
        "--schedule",
        "--svg",
        svg.to_str().unwrap(),
    ];
    let a = ok(&args);
    assert_eq!(a, ok(&args), "deterministic");
    assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg"));
    let v: serde_json::Value = serde_json::from_slice(&a).unwrap();
    let rows = v.as_array().unwrap();
    assert_eq!(rows.len(), 6);
    for r in rows {
        for k in HEADER.split(',') {
            assert!(r.get(k).is_some(), "missing {k} in {r}");
        }
        if r["outcome"] == "bracket" {
            let s = &r["schedule"];
            let nodes = s["nodes"].as_array().unwrap();
            assert_eq!(num(&nodes[0]["arrive"]), 0.0);
            // Vt = 1 in pillar.toml: the target covers `distance` until the goal, at most the
            // start distance.
            assert!(num(&s["distance"]) <= num(&r["obstacle_upper_distance"]) + 1e-9);
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// Bad input: one line on stderr, exit status 2, nothing on stdout.
#[test]
fn table_file_bad_input() {
    for args in [
        vec!["table", "problems/pillar.toml", "--point", "99"],
        vec!["table", "problems/pillar.toml", "--schedule"],
        vec!["table", "--heading-deg", "0"],
        vec!["table", "problems/pillar.toml", "--rod-deg", "1:0:1"],
        vec!["table", "problems/pillar.toml", "--headings", "0"],
        vec!["table", "problems/nope.toml"],
    ] {
        let out = vigil(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(out.stdout.is_empty(), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
    }
}

/// `vigil decompose --at` reports the obstacle bracket beside the free-space one; walls only
/// restrict, so its lower bound is never below the exact free-space distance.
#[test]
fn decompose_reports_the_obstacle_bracket() {
    let v = json(&[
        "decompose",
        "problems/pillar.toml",
        "--at",
        "2.5,1.5",
        "--rod-angle-deg",
        "60",
        "--format",
        "json",
    ]);
    let statuses = v["state"]["escape_points"].as_array().unwrap();
    assert!(!statuses.is_empty());
    let mut changed = 0;
    for st in statuses {
        let e = &st["escape_distance"];
        let o = &e["obstacle"];
        assert_eq!(o["outcome"], "bracket", "{st}");
        let (exact, lo, up) = (num(&e["exact"]), num(&o["lower"]), num(&o["upper"]));
        assert!(lo >= exact - 1e-9 && lo <= up, "{st}");
        if lo > 1.01 * exact + 1e-9 {
            changed += 1;
        }
    }
    assert!(changed > 0, "the pillar changes some escape distance");
}
