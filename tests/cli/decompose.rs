//! The `vigil arcs` and `vigil decompose` commands on the problem files, and one bad problem
//! file per validation rule.

use crate::common::*;

use serde_json::Value;

/// The decisions of the paper's examples and of the other files, with the reason.
const DECISIONS: [(&str, &str); 6] = [
    // Seed Fig. 6: both short sides shorter than 2·Lss — no strategy.
    ("rectangle", "no-strategy"),
    // Seed Fig. 7: convex corners — a strategy exists for some initial configurations.
    ("convex-corner", "strategy-may-exist"),
    // Seed Fig. 8: concave corners — their into-corner cells go, the rest survives.
    ("nonconvex-corner", "strategy-may-exist"),
    // Room and pillar 2·Lss apart: the rod turns freely in the open parts.
    ("pillar", "strategy-may-exist"),
    ("open-room", "strategy-may-exist"),
    // A corridor narrower than 2·Lss between rooms: the rod turns in the rooms.
    ("corridor", "strategy-may-exist"),
];

/// The counts README.md and docs/decomposition.md state, each derived there by hand:
/// (file, regions, cells, escapable, rounds).
const STATED_COUNTS: [(&str, u64, u64, u64, u64); 3] = [
    // Seed Fig. 6: three bands in the middle column, eight regions per end column (the
    // outer bands cut by one corner circle, the middle one by both, which cross there):
    // 3 + 2·8 regions; 4 + 2·14 cells; every cell escapable, in five rounds.
    ("rectangle", 3 + 2 * 8, 4 + 2 * 14, 4 + 2 * 14, 5),
    // Seed Fig. 7, per corner of the square: the far region, two edge strips shared with
    // the neighbours, three parts of the corner disc: 1 + 4 + 4·3 regions, one cell each.
    ("convex-corner", 1 + 4 + 4 * 3, 1 + 4 + 4 * 3, 0, 0),
    // Seed Fig. 8, per corner of the room: two regions of its own, three cells, the
    // into-corner one escapable (one per corner, all in the first round).
    ("nonconvex-corner", 1 + 4 + 4 * 2, 1 + 4 + 4 * 3, 4, 1),
];

/// A polygon's vertices.
type Ring = Vec<[f64; 2]>;

/// Vertices of a problem file's boundary (if any) and obstacles, read from the TOML here.
fn rings(name: &str) -> (Option<Ring>, Vec<Ring>) {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("problems/{name}.toml"));
    let v: toml::Value = toml::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let ring = |t: &toml::Value| -> Vec<[f64; 2]> {
        t["vertices"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| [p[0].as_float().unwrap(), p[1].as_float().unwrap()])
            .collect()
    };
    let obstacles = v
        .get("obstacles")
        .and_then(|o| o.as_array())
        .map(|a| a.iter().map(ring).collect())
        .unwrap_or_default();
    (v.get("boundary").map(ring), obstacles)
}

/// The reflex vertices of the free space, by orientation: the corners of an obstacle that
/// turn with its own orientation (convex obstacle corners) and the corners of the boundary
/// that turn against it (reflex boundary corners).
fn reflex_vertices(name: &str) -> Vec<[f64; 2]> {
    let (boundary, obstacles) = rings(name);
    let turning = |ring: &[[f64; 2]], with: bool| -> Vec<[f64; 2]> {
        let n = ring.len();
        let area: f64 = (0..n)
            .map(|i| {
                let (a, b) = (ring[i], ring[(i + 1) % n]);
                a[0] * b[1] - a[1] * b[0]
            })
            .sum();
        (0..n)
            .filter(|&i| {
                let (a, b, c) = (ring[(i + n - 1) % n], ring[i], ring[(i + 1) % n]);
                let cross = (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0]);
                (cross * area > 0.0) == with
            })
            .map(|i| ring[i])
            .collect()
    };
    let mut out: Vec<[f64; 2]> = boundary.iter().flat_map(|b| turning(b, false)).collect();
    for o in &obstacles {
        out.extend(turning(o, true));
    }
    out
}

#[test]
fn decisions_of_the_problem_files() {
    for (name, decision) in DECISIONS {
        let file = format!("problems/{name}.toml");
        let j = json(&["decompose", &file, "--format", "json"]);
        assert_eq!(j["decision"], decision, "{name}");
        assert_eq!(j["problem"], name);
        let (regions, cells, escapable) = (
            j["regions"].as_u64().unwrap(),
            j["cells"].as_u64().unwrap(),
            j["escapable"].as_u64().unwrap(),
        );
        assert!(regions > 0 && cells > 0 && escapable <= cells);
        assert_eq!(j["diagnostics"]["unsampled_labels"], 0, "{name}");
        // The surviving graph holds exactly the cells not eliminated.
        let alive = j["graph"]["cells"].as_array().unwrap().len() as u64;
        assert_eq!(alive + escapable, cells, "{name}");
        assert_eq!(j["eliminated"].as_array().unwrap().len() as u64, escapable);
        for e in j["graph"]["edges"].as_array().unwrap() {
            let (a, b) = (e["from"].as_u64().unwrap(), e["to"].as_u64().unwrap());
            assert!(a < b);
            assert!(e["from_label"].as_str().unwrap().starts_with("(R"));
        }
        for e in j["escape_points"].as_array().unwrap() {
            assert!(e["x"].is_number() && e["y"].is_number());
            assert!(["reflex-vertex", "escapable-cells", "declared"]
                .contains(&e["kind"].as_str().unwrap()));
            for a in e["safe_arcs"].as_array().unwrap() {
                let (s, t) = (num(&a["start_deg"]), num(&a["end_deg"]));
                assert!((0.0..360.0).contains(&s) && t > s && t <= s + 360.0);
            }
        }
        if decision == "no-strategy" {
            assert!(!j["lost_regions"].as_array().unwrap().is_empty());
        } else {
            assert!(j["lost_regions"].as_array().unwrap().is_empty());
        }
        // The counts the documents state.
        if let Some(&(_, r, c, e, rounds)) = STATED_COUNTS.iter().find(|s| s.0 == name) {
            assert_eq!((regions, cells, escapable), (r, c, e), "{name}");
            assert_eq!(j["rounds"].as_u64(), Some(rounds), "{name}: rounds");
        }
        // One reflex-vertex escape point at every reflex vertex of the free space.
        let mut found: Vec<[f64; 2]> = j["escape_points"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|e| e["kind"] == "reflex-vertex")
            .map(|e| [num(&e["x"]), num(&e["y"])])
            .collect();
        let mut want = reflex_vertices(name);
        for v in [&mut found, &mut want] {
            v.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
        }
        assert_eq!(found, want, "{name}: reflex vertices");
        // Doubling the resolution changes neither the decision nor the counts.
        let d = json(&[
            "decompose",
            &file,
            "--format",
            "json",
            "--samples-per-lss",
            "128",
        ]);
        for key in ["decision", "regions", "cells", "escapable"] {
            assert_eq!(j[key], d[key], "{name}: {key}");
        }
    }
}

/// The rectangle's elimination as docs/decomposition.md tells it (the seed would stop where
/// the first region is lost: the middle band, in round 2, after 14 eliminations), and the
/// concave room's as the README tells it: its four into-corner cells R3, R4, R9 and R11 go
/// in the first round, each between the two walls of its own corner.
#[test]
fn eliminations_of_the_seeds_examples() {
    let j = json(&["decompose", "problems/rectangle.toml", "--format", "json"]);
    assert_eq!(j["first_loss_round"], 2);
    assert_eq!(j["escapable_at_first_loss"], 14);
    assert_eq!(j["lost_regions"].as_array().unwrap().len(), 19);
    let j = json(&[
        "decompose",
        "problems/nonconvex-corner.toml",
        "--format",
        "json",
    ]);
    let gone = j["eliminated"].as_array().unwrap();
    let mut regions: Vec<u64> = gone.iter().map(|c| c["region"].as_u64().unwrap()).collect();
    regions.sort();
    assert_eq!(regions, [3, 4, 9, 11]);
    let mut corners = Vec::new();
    for c in gone {
        assert_eq!(c["eliminated_in_round"], 1, "{c}");
        let edge = |k: &str| {
            assert_eq!(c[k]["kind"], "edge", "{c}");
            assert_eq!(c[k]["polygon"], 0, "{c}: the boundary");
            c[k]["index"].as_u64().unwrap()
        };
        let (a, b) = (edge("start_contact"), edge("end_contact"));
        // Consecutive walls of the four-sided room meet at the corner between them.
        assert!((a + 1) % 4 == b || (b + 1) % 4 == a, "{c}");
        corners.push(if (a + 1) % 4 == b { b } else { a });
    }
    corners.sort();
    assert_eq!(corners, [0, 1, 2, 3], "one cell per corner");
}

#[test]
fn paper_examples_have_their_initial_cells() {
    // Rectangle: the initial cell is escapable; the others survive.
    let j = json(&["decompose", "problems/rectangle.toml", "--format", "json"]);
    assert_eq!(j["initial"]["survives"], false);
    for name in ["convex-corner", "nonconvex-corner", "open-room", "corridor"] {
        let j = json(&[
            "decompose",
            &format!("problems/{name}.toml"),
            "--format",
            "json",
        ]);
        assert_eq!(j["initial"]["survives"], true, "{name}");
        assert_eq!(j["state"]["motion"]["motion"], "reactive", "{name}");
    }
}

#[test]
fn output_is_deterministic() {
    for args in [
        vec!["decompose", "problems/corridor.toml", "--format", "json"],
        vec!["decompose", "problems/pillar.toml"],
        vec![
            "arcs",
            "problems/pillar.toml",
            "--at",
            "2.5,1.5",
            "--format",
            "json",
        ],
    ] {
        let (a, b) = (vigil(&args), vigil(&args));
        assert!(a.status.success());
        assert_eq!(a.stdout, b.stdout, "{args:?}");
    }
}

#[test]
fn arcs_json_format_and_contacts() {
    // Below-left of the pillar's corner (3, 2), within Lss of it: the rod's tip on the
    // pillar's left edge at 60° and on its bottom edge at 30° bound the blocked arc.
    let j = json(&[
        "arcs",
        "problems/pillar.toml",
        "--at",
        "2.5,1.5",
        "--format",
        "json",
    ]);
    assert_eq!(j["location"], "free");
    assert_eq!(j["target"], serde_json::json!([2.5, 1.5]));
    let arcs = j["arcs"].as_array().unwrap();
    assert_eq!(arcs.len(), 1);
    assert!((num(&arcs[0]["start_deg"]) - 60.0).abs() < 1e-9);
    assert!((num(&arcs[0]["end_deg"]) - 390.0).abs() < 1e-9);
    assert_eq!(
        arcs[0]["start_contact"],
        serde_json::json!({"kind": "edge", "polygon": 1, "index": 3})
    );
    assert_eq!(
        arcs[0]["end_contact"],
        serde_json::json!({"kind": "edge", "polygon": 1, "index": 0})
    );
    // Beside the bottom edge: the rod grazes the corner vertex at 135°.
    let j = json(&[
        "arcs",
        "problems/pillar.toml",
        "--at",
        "3.5,1.5",
        "--format",
        "json",
    ]);
    let a = &j["arcs"][0];
    assert!((num(&a["start_deg"]) - 135.0).abs() < 1e-9);
    assert!((num(&a["end_deg"]) - 390.0).abs() < 1e-9);
    assert_eq!(
        a["start_contact"],
        serde_json::json!({"kind": "vertex", "polygon": 1, "index": 0})
    );
    // Out in the open: one full circle with null contacts.
    let j = json(&[
        "arcs",
        "problems/pillar.toml",
        "--at",
        "1.5,3",
        "--format",
        "json",
    ]);
    assert_eq!(
        j["arcs"],
        serde_json::json!([{"start_deg": 0.0, "end_deg": 360.0, "start_contact": null, "end_contact": null}])
    );
    // Inside the pillar, or where no rod fits: no arcs.
    let j = json(&[
        "arcs",
        "problems/pillar.toml",
        "--at",
        "4,3",
        "--format",
        "json",
    ]);
    assert_eq!(j["location"], "forbidden");
    assert_eq!(j["arcs"], serde_json::json!([]));
    // Every arc of a busy position is well formed.
    for at in ["4.2,1.9", "0.4,0.9", "8.7,3.8", "12.6,0.3"] {
        let j = json(&[
            "arcs",
            "problems/corridor.toml",
            "--at",
            at,
            "--format",
            "json",
        ]);
        for a in j["arcs"].as_array().unwrap() {
            let (s, t) = (num(&a["start_deg"]), num(&a["end_deg"]));
            assert!(
                (0.0..360.0).contains(&s) && t > s && t <= s + 360.0,
                "{at}: {a}"
            );
            assert!(a["start_contact"]["kind"].is_string() && a["end_contact"]["polygon"].is_u64());
        }
    }
    // Text and CSV forms.
    let out = vigil(&["arcs", "problems/pillar.toml", "--at", "2.5,1.5"]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("edge 3 of polygon 1") && text.contains("60.0000"));
    let out = vigil(&[
        "arcs",
        "problems/pillar.toml",
        "--at",
        "2.5,1.5",
        "--format",
        "csv",
    ]);
    let csv = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], "start_deg,end_deg,start_contact,end_contact");
    let cells: Vec<&str> = lines[1].split(',').collect();
    assert!((cells[0].parse::<f64>().unwrap() - 60.0).abs() < 1e-9);
    assert!((cells[1].parse::<f64>().unwrap() - 390.0).abs() < 1e-9);
    assert_eq!(&cells[2..], &["E1.3", "E1.0"]);
    assert_eq!(lines.len(), 2);
}

#[test]
fn state_and_loci_in_json() {
    // Beside the corner (4, 0) of the square, rod pointing back along the edge.
    let j = json(&[
        "decompose",
        "problems/convex-corner.toml",
        "--format",
        "json",
        "--at",
        "4.3,0.6",
        "--rod-angle-deg",
        "90",
        "--loci",
        "--headings",
        "64",
    ]);
    let st = &j["state"];
    assert_eq!(st["rod_angle_deg"], 90.0);
    let points = j["escape_points"].as_array().unwrap().len();
    assert_eq!(st["escape_points"].as_array().unwrap().len(), points);
    let loci = st["loci"].as_array().unwrap();
    assert_eq!(loci.len(), points);
    for (i, l) in loci.iter().enumerate() {
        let e = &j["escape_points"][i];
        let q = (num(&e["x"]), num(&e["y"]));
        let r = |p: &Value| ((num(&p[0]) - q.0).powi(2) + (num(&p[1]) - q.1).powi(2)).sqrt();
        let (ex, lo, up) = (
            l["exact"].as_array().unwrap(),
            l["socp_lower"].as_array().unwrap(),
            l["socp_upper"].as_array().unwrap(),
        );
        assert_eq!(ex.len(), 72);
        assert_eq!(l["headings_deg"].as_array().unwrap().len(), 72);
        for k in 0..72 {
            assert!(
                r(&lo[k]) <= r(&ex[k]) + 1e-9 && r(&ex[k]) <= r(&up[k]) + 1e-9,
                "point {i} heading {k}"
            );
        }
    }
    // The nearest corner (4, 0) is 0.67 away and needs a quarter turn: within.
    let corner = (0..points)
        .find(|&i| j["escape_points"][i]["x"] == 4.0 && j["escape_points"][i]["y"] == 0.0)
        .unwrap();
    assert_eq!(st["escape_points"][corner]["within"], true);
    assert_eq!(st["motion"]["motion"], "rotate");
}

#[test]
fn bad_input_gives_one_line_and_status_2() {
    // (file, line, field, message fragment)
    let cases: &[(&str, usize, Option<&str>, &str)] = &[
        (
            "too-few-vertices",
            8,
            Some("obstacles[0].vertices"),
            "a polygon needs at least 3 vertices (got 2)",
        ),
        (
            "repeated-vertex",
            8,
            Some("obstacles[0].vertices[3]"),
            "vertex 3 repeats vertex 1",
        ),
        (
            "collinear-vertex",
            8,
            Some("obstacles[0].vertices[1]"),
            "vertex 1 is collinear with its neighbours",
        ),
        (
            "self-intersecting",
            8,
            Some("obstacles[0].vertices[2]"),
            "the polygon intersects itself: edge 0 meets edge 2",
        ),
        (
            "obstacle-outside-boundary",
            10,
            Some("obstacles[1].vertices"),
            "obstacles[1] is not strictly inside the boundary",
        ),
        (
            "obstacles-overlap",
            10,
            Some("obstacles[1].vertices"),
            "obstacles[1] overlaps, touches or contains obstacles[0]",
        ),
        (
            "initial-inside-obstacle",
            10,
            Some("initial.target"),
            "the initial target lies inside an obstacle",
        ),
        (
            "initial-rod-blocked",
            11,
            Some("initial.rod_angle_deg"),
            "the rod at 180° crosses an obstacle",
        ),
        ("vo-not-above-vt", 3, Some("vo"), "must be greater than vt"),
        ("vt-not-positive", 2, Some("vt"), "must be positive (got 0)"),
        (
            "lss-not-positive",
            4,
            Some("lss"),
            "must be positive (got -1)",
        ),
        (
            "lss-not-finite",
            4,
            Some("lss"),
            "must be a finite number (got NaN)",
        ),
        (
            "vertex-not-finite",
            6,
            Some("boundary.vertices[2]"),
            "coordinates must be finite numbers",
        ),
        (
            "point-not-pair",
            6,
            Some("boundary.vertices[2]"),
            "a point is [x, y] (got 3 numbers)",
        ),
        ("unknown-field", 5, Some("colour"), "unknown field `colour`"),
        (
            "unknown-obstacle-field",
            9,
            Some("obstacles[0].height"),
            "unknown field `height`, expected `vertices`",
        ),
        ("missing-field", 1, Some("vo"), "missing field `vo`"),
        (
            "wrong-type",
            2,
            Some("vt"),
            "invalid type: string \"fast\", expected f64",
        ),
        ("syntax-error", 1, None, "invalid basic string"),
        (
            "path-through-obstacle",
            11,
            Some("target_paths[0].vertices[0]"),
            "the path leaves the free space between vertex 0 and vertex 1",
        ),
        (
            "path-too-fast",
            9,
            Some("target_paths[0].speed"),
            "must be positive and at most vt = 1 (got 1.5)",
        ),
        (
            "duplicate-name",
            11,
            Some("target_paths[1].name"),
            "the name `lap` is used twice",
        ),
        (
            "bad-safe-arc",
            10,
            Some("escape_points[0].safe_arc_deg"),
            "counter-clockwise, with 0 < end − start ≤ 360",
        ),
        (
            "escape-point-outside",
            9,
            Some("escape_points[0].at"),
            "lies inside an obstacle or outside the boundary",
        ),
    ];
    for &(name, line, field, fragment) in cases {
        let file = format!("tests/data/bad/{name}.toml");
        for cmd in [
            vec!["decompose", file.as_str()],
            vec!["arcs", file.as_str(), "--at", "1,1"],
        ] {
            let out = vigil(&cmd);
            assert_eq!(
                out.status.code(),
                Some(2),
                "{name}: {:?}",
                String::from_utf8_lossy(&out.stderr)
            );
            assert!(out.stdout.is_empty());
            let err = String::from_utf8(out.stderr).unwrap();
            assert_eq!(err.lines().count(), 1, "{name}: {err}");
            let want = match field {
                Some(f) => format!("vigil: {file}:{line}: field `{f}`: "),
                None => format!("vigil: {file}:{line}: "),
            };
            assert!(
                err.starts_with(&want),
                "{name}: {err:?} does not start with {want:?}"
            );
            assert!(err.contains(fragment), "{name}: {err:?} lacks {fragment:?}");
        }
    }
    // Every bad file is covered.
    let dir = std::fs::read_dir(format!("{}/tests/data/bad", env!("CARGO_MANIFEST_DIR"))).unwrap();
    assert_eq!(dir.count(), cases.len());
}

#[test]
fn bad_command_lines() {
    let cases: &[(&[&str], &str)] = &[
        (
            &["arcs", "problems/pillar.toml", "--at", "1"],
            "is not a point X,Y",
        ),
        (
            &["arcs", "problems/pillar.toml", "--at", "1,nan"],
            "must be a finite number",
        ),
        (
            &["arcs", "problems/none.toml", "--at", "1,1"],
            "problems/none.toml: cannot read the problem file",
        ),
        (
            &[
                "decompose",
                "problems/pillar.toml",
                "--samples-per-lss",
                "1",
            ],
            "--samples-per-lss must be a finite number of at least 2",
        ),
        (
            &[
                "decompose",
                "problems/pillar.toml",
                "--samples-per-lss",
                "1e6",
            ],
            "--samples-per-lss gives",
        ),
        (
            &[
                "decompose",
                "problems/pillar.toml",
                "--at",
                "4,3",
                "--rod-angle-deg",
                "0",
            ],
            "--rod-angle-deg gives a rod that is not free",
        ),
        (
            &["decompose", "problems/pillar.toml", "--at", "1,1"],
            "--at and --rod-angle-deg go together",
        ),
        (
            &["decompose", "problems/pillar.toml", "--loci"],
            "--loci needs --format json",
        ),
        (
            &[
                "decompose",
                "problems/pillar.toml",
                "--loci",
                "--format",
                "json",
            ],
            "--loci needs a rod configuration",
        ),
        (
            &["decompose", "problems/pillar.toml", "--format", "csv"],
            "no CSV form",
        ),
    ];
    for &(args, fragment) in cases {
        let out = vigil(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8(out.stderr).unwrap();
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(
            err.starts_with("vigil: ") && err.contains(fragment),
            "{args:?}: {err}"
        );
    }
}
