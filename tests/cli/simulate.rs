//! `vigil simulate` run as a binary on the problem files: the JSON report, the CSV
//! trajectory checked against the simulation's invariants, the SVG, and bad input.

use crate::common::*;

use serde_json::Value;

const MOTIONS: [&str; 5] = [
    "reactive",
    "rotational",
    "pivot-vertex",
    "slide-edge",
    "no-determinable",
];

#[test]
fn the_json_report_has_the_outcome_the_invariants_and_the_motion_counts() {
    // The seed's Fig. 6 rectangle: the straight target escapes, for reason `speed`: no free
    // rod angle lies within one step's reach (the library's
    // `the_straight_adversary_escapes_in_the_rectangle` re-derives that it is forced).
    let j = json(&[
        "simulate",
        "problems/rectangle.toml",
        "--adversary",
        "straight",
        "--format",
        "json",
    ]);
    assert_eq!(j["outcome"], "escaped");
    let t = num(&j["escape"]["time"]);
    assert!(t > 0.0 && t < 60.0);
    assert_eq!(j["escape"]["reason"], "speed");
    // Steps until the escape, each counted once under its motion.
    let counted: u64 = MOTIONS
        .iter()
        .map(|m| j["motions"][m].as_u64().unwrap())
        .sum();
    assert_eq!(counted, j["steps"].as_u64().unwrap());
    assert!((t / num(&j["dt"]) - counted as f64).abs() <= 1.0);

    // The open room's path: maintained, with the invariants the issue demands.
    let j = json(&[
        "simulate",
        "problems/open-room.toml",
        "--target-path",
        "out-of-the-room",
        "--duration",
        "20",
        "--format",
        "json",
    ]);
    assert_eq!(j["outcome"], "maintained");
    assert!(j.get("escape").is_none_or(Value::is_null));
    assert!(num(&j["max_observer_speed"]) <= num(&j["vo"]) * (1.0 + 1e-9));
    assert!(num(&j["max_distance_error"]) <= 1e-9);
    assert!(num(&j["min_clearance"]) >= 0.0);
    assert_eq!(j["rod_free"], true);
    let acted: u64 = ["rotational", "pivot-vertex", "slide-edge"]
        .iter()
        .map(|m| j["motions"][m].as_u64().unwrap())
        .sum();
    assert!(acted > 0, "the path passes the walls closer than Lss: {j}");
}

/// The CSV trajectory, checked row by row: |O − T| = Lss, the rod angle is the direction
/// from T to O, the observer's displacement per step at most Vo·dt.
#[test]
fn the_csv_trajectory_keeps_the_distance_and_the_speed() {
    let (vo, lss, dt) = (2.0, 1.0, 1e-3);
    let out = ok(&[
        "simulate",
        "problems/convex-corner.toml",
        "--adversary",
        "greedy",
        "--duration",
        "5",
        "--format",
        "csv",
    ]);
    let text = String::from_utf8(out).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("t,target_x,target_y,observer_x,observer_y,rod_angle_deg,motion")
    );
    let mut prev: Option<(f64, f64, f64)> = None;
    let mut rows = 0;
    for line in lines {
        let f: Vec<&str> = line.split(',').collect();
        assert_eq!(f.len(), 7, "{line}");
        let v: Vec<f64> = f[..6].iter().map(|x| x.parse().unwrap()).collect();
        let (t, tx, ty, ox, oy, deg) = (v[0], v[1], v[2], v[3], v[4], v[5]);
        assert!(
            ((ox - tx).hypot(oy - ty) - lss).abs() <= 1e-9 * lss,
            "{line}"
        );
        let a = (oy - ty).atan2(ox - tx).to_degrees();
        assert!(
            ((a - deg).rem_euclid(360.0) + 1e-7) % 360.0 < 2e-7,
            "{line}"
        );
        assert!(MOTIONS.contains(&f[6]), "{line}");
        if let Some((t0, x0, y0)) = prev {
            assert!((t - t0 - dt).abs() < 1e-9);
            assert!((ox - x0).hypot(oy - y0) <= vo * dt * (1.0 + 1e-9), "{line}");
        }
        prev = Some((t, ox, oy));
        rows += 1;
    }
    assert_eq!(rows, 5001);
}

#[test]
fn the_same_input_gives_the_same_bytes_and_the_svg_is_an_svg() {
    let dir = std::env::temp_dir().join(format!("vigil-simulate-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let svg = dir.join("run.svg");
    let svg_arg = svg.to_str().unwrap();
    let args = [
        "simulate",
        "problems/pillar.toml",
        "--adversary",
        "random",
        "--seed",
        "7",
        "--duration",
        "4",
        "--format",
        "json",
        "--svg",
        svg_arg,
    ];
    let a = ok(&args);
    let first_svg = std::fs::read(&svg).unwrap();
    let b = ok(&args);
    assert_eq!(a, b);
    assert_eq!(first_svg, std::fs::read(&svg).unwrap());
    let text = String::from_utf8(first_svg).unwrap();
    assert!(text.trim_start().starts_with("<svg") || text.contains("<svg "));
    assert!(text.trim_end().ends_with("</svg>"));
    // Another seed, another walk.
    let mut other = args;
    other[5] = "8";
    assert_ne!(a, ok(&other));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_input_is_a_one_line_error_with_exit_status_2() {
    let cases: [(&[&str], &str); 7] = [
        (
            &["simulate", "problems/no-such-file.toml"],
            "no-such-file.toml",
        ),
        (
            &[
                "simulate",
                "problems/open-room.toml",
                "--target-path",
                "nowhere",
            ],
            "nowhere",
        ),
        (
            &["simulate", "problems/convex-corner.toml", "--dt", "0"],
            "dt",
        ),
        (
            &["simulate", "problems/convex-corner.toml", "--dt", "NaN"],
            "dt",
        ),
        (
            &["simulate", "problems/convex-corner.toml", "--duration=-1"],
            "duration",
        ),
        (
            &["simulate", "problems/pillar.toml", "--start", "4,3"],
            "start",
        ),
        (
            &[
                "simulate",
                "problems/convex-corner.toml",
                "--adversary",
                "sneaky",
            ],
            "sneaky",
        ),
    ];
    for (args, what) in cases {
        let out = vigil(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(out.stdout.is_empty(), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(what), "{args:?}: {err}");
    }
}
