//! `vigil synthesize` end to end on coarse grids: the JSON fields, the kept start checked
//! against the geometry, the rectangle keeping nothing, kernel files written and refused
//! for another problem or resolution (one-line error, exit 2), and bad input.

use crate::common::*;

use std::path::PathBuf;

/// A scratch path for a kernel file.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("vigil-synth-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// The JSON has the fields the issue lists; the start is a free rod inside the room, its
/// margin above the threshold; the fractions lie in [0, 1].
#[test]
fn synthesize_json_has_the_fields() {
    // `synthesize problems/nonconvex-corner.toml --cell 0.25 --angles 48 --format json`
    // (with `--out`, which the plot tests read), computed once in tests/cli/common.rs.
    let g = &nonconvex_coarse_kernel().1;
    let kept = num(&g["kept_fraction"]);
    let keepable = num(&g["keepable_fraction"]);
    assert!(kept > 0.0 && kept < 1.0, "{kept}");
    assert!(keepable >= kept && keepable <= 1.0, "{keepable}");
    let r = &g["resolution"];
    assert_eq!(r["angles"], 48);
    assert_eq!(num(&r["cell"]), 0.25);
    // The 6 × 5 room at cell 0.25: 25 × 21 columns.
    assert_eq!((r["nx"].as_u64(), r["ny"].as_u64()), (Some(25), Some(21)));
    assert!(num(&r["time_step"]) > 0.0);
    assert!(num(&g["seconds"]) >= 0.0);
    let s = &g["start"];
    let (x, y) = (num(&s["x"]), num(&s["y"]));
    assert!((0.0..=6.0).contains(&x) && (0.0..=5.0).contains(&y), "{s}");
    assert!(num(&s["margin"]) > num(&r["threshold"]));
    // The rod at the start stays in the room: its observer end is inside the box.
    let phi = num(&s["rod_angle_deg"]).to_radians();
    let (ox, oy) = (x + phi.cos(), y + phi.sin());
    assert!((-1e-9..=6.0 + 1e-9).contains(&ox) && (-1e-9..=5.0 + 1e-9).contains(&oy));
    assert_eq!(g["initial"]["kept"], true);
}

/// The rectangle (no strategy) keeps nothing; the table says so.
#[test]
fn rectangle_keeps_nothing() {
    let args = [
        "synthesize",
        "problems/rectangle.toml",
        "--cell",
        "0.25",
        "--angles",
        "48",
    ];
    let g = json(&[&args[..], &["--format", "json"]].concat());
    assert_eq!(num(&g["kept_fraction"]), 0.0);
    assert!(g["start"].is_null());
    let text = String::from_utf8(ok(&args)).unwrap();
    assert!(text.contains("none (nothing is kept)"), "{text}");
}

/// `--out` writes a versioned kernel file of the lattice's size.
#[test]
fn synthesize_writes_a_kernel_file() {
    let path = scratch("room.kernel");
    let file = path.to_str().unwrap();
    ok(&[
        "synthesize",
        "problems/nonconvex-corner.toml",
        "--out",
        file,
        "--cell",
        "0.25",
        "--angles",
        "48",
    ]);
    // One byte per column, three f32 per node (clearance, value, time to loss), after the
    // header.
    assert!(path.metadata().unwrap().len() > 25 * 21 * (1 + 48 * 12));
    let bytes = std::fs::read(&path).unwrap();
    assert!(bytes.starts_with(b"vigil-kernel 4\n"));
    // A version-3 file (the rod's freedom tested at the column only) is refused with one
    // line, exit 2.
    let mut old = b"vigil-kernel 3\n".to_vec();
    old.extend_from_slice(&bytes[b"vigil-kernel 4\n".len()..]);
    std::fs::write(&path, &old).unwrap();
    let out = vigil(&[
        "simulate",
        "problems/nonconvex-corner.toml",
        "--policy",
        "kernel",
        "--kernel",
        file,
        "--cell",
        "0.25",
        "--angles",
        "48",
        "--duration",
        "0.01",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains("version 3"), "{err}");
    std::fs::remove_file(&path).unwrap();
}

/// Bad input: a non-positive cell, too few angles, CSV.
#[test]
fn synthesize_refuses_bad_input() {
    for extra in [
        &["--cell", "0"][..],
        &["--angles", "4"][..],
        &["--format", "csv"][..],
    ] {
        let mut args = vec!["synthesize", "problems/rectangle.toml"];
        args.extend(extra);
        let out = vigil(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
    }
}

/// `simulate --policy kernel` reads a kernel file: JSON `policy` and `start_kept`, the
/// simulator's invariants kept; the file is refused for another problem or resolution
/// with one line and exit 2.
#[test]
fn simulate_reads_kernel_files_and_refuses_others() {
    let path = scratch("sim.kernel");
    let file = path.to_str().unwrap();
    let coarse = ["--cell", "0.25", "--angles", "48"];
    let mut args = vec![
        "synthesize",
        "problems/nonconvex-corner.toml",
        "--out",
        file,
    ];
    args.extend(coarse);
    ok(&args);
    let mut sim = vec![
        "simulate",
        "problems/nonconvex-corner.toml",
        "--policy",
        "kernel",
        "--kernel",
        file,
        "--adversary",
        "random",
        "--duration",
        "5",
        "--format",
        "json",
    ];
    sim.extend(coarse);
    let g = json(&sim);
    assert_eq!(g["policy"], "kernel");
    assert_eq!(g["start_kept"], true);
    assert_eq!(g["rod_free"], true);
    assert!(num(&g["max_observer_speed"]) <= 2.0 * (1.0 + 1e-9));
    assert!(num(&g["max_distance_error"]) < 1e-9);
    for (problem, extra) in [
        ("problems/pillar.toml", &coarse[..]),
        (
            "problems/nonconvex-corner.toml",
            &["--cell", "0.2", "--angles", "48"][..],
        ),
    ] {
        let mut sim = vec![
            "simulate",
            problem,
            "--policy",
            "kernel",
            "--kernel",
            file,
            "--duration",
            "0.01",
        ];
        sim.extend(extra);
        let out = vigil(&sim);
        assert_eq!(out.status.code(), Some(2), "{sim:?}");
        let err = String::from_utf8(out.stderr).unwrap();
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(err.contains("kernel"), "{err}");
    }
    std::fs::remove_file(&path).unwrap();
}

/// The kernel adversary: from the rectangle's start (outside the kernel, which is empty)
/// it escapes against both policies; in the 6 × 5 room the kernel policy holds against it
/// from the kept `[initial]` for 3 s on a coarse kernel, keeping the invariants.
#[test]
fn kernel_adversary_escapes_from_lost_starts() {
    let coarse = ["--cell", "0.25", "--angles", "48"];
    for policy in ["seed", "kernel"] {
        let mut args = vec![
            "simulate",
            "problems/rectangle.toml",
            "--policy",
            policy,
            "--adversary",
            "kernel",
            "--duration",
            "10",
            "--format",
            "json",
        ];
        args.extend(coarse);
        let g = json(&args);
        assert_eq!(g["start_kept"], false);
        assert_eq!(g["outcome"], "escaped", "{policy}");
    }
    let mut args = vec![
        "simulate",
        "problems/nonconvex-corner.toml",
        "--policy",
        "kernel",
        "--adversary",
        "kernel",
        "--duration",
        "3",
        "--format",
        "json",
    ];
    args.extend(coarse);
    let g = json(&args);
    assert_eq!(g["start_kept"], true);
    assert_eq!(g["target"], "kernel");
    assert_eq!(g["rod_free"], true);
    assert!(num(&g["max_observer_speed"]) <= 2.0 * (1.0 + 1e-9));
}

/// `--lost-starts N`: N states outside the kernel, each a valid start that `simulate`
/// reads back as not kept; the kernel adversary wins from some of them against each
/// policy (docs/simulate.md reports how many over every room: outside the kernel V is 0,
/// so the adversary has no gradient to follow and many lost starts are held).
#[test]
fn lost_starts_are_outside_the_kernel_and_some_are_won() {
    let k = scratch("lost.kernel");
    let k = k.to_str().unwrap();
    let file = "problems/nonconvex-corner.toml";
    let g = json(&[
        "synthesize",
        file,
        "--cell",
        "0.25",
        "--angles",
        "48",
        "--lost-starts",
        "6",
        "--out",
        k,
        "--format",
        "json",
    ]);
    let starts = g["lost_starts"].as_array().expect("lost_starts");
    assert_eq!(starts.len(), 6);
    let mut won = [0, 0];
    for s in starts {
        assert!(num(&s["margin"]) <= num(&g["resolution"]["threshold"]));
        let at = format!("{},{}", num(&s["x"]), num(&s["y"]));
        let deg = num(&s["rod_angle_deg"]).to_string();
        for (i, policy) in ["seed", "kernel"].into_iter().enumerate() {
            let r = json(&[
                "simulate",
                file,
                "--start",
                &at,
                "--rod-angle-deg",
                &deg,
                "--policy",
                policy,
                "--kernel",
                k,
                "--adversary",
                "kernel",
                "--duration",
                "4",
                "--format",
                "json",
            ]);
            assert_eq!(r["start_kept"], false, "{at} {deg}°");
            won[i] += usize::from(r["outcome"] == "escaped");
        }
    }
    assert!(won[0] > 0 && won[1] > 0, "{won:?}");
}

/// The coarse grid of the `--hug` and `--adversary-kernel` tests.
const COARSE: [&str; 4] = ["--cell", "0.25", "--angles", "48"];

/// The nonconvex corner's coarse kernel at `hug` (none: the default) written to `name`;
/// its JSON with `extra` flags.
fn coarse_kernel(name: &str, hug: Option<&str>, extra: &[&str]) -> (String, serde_json::Value) {
    let path = scratch(name).to_str().unwrap().to_string();
    let mut args = vec![
        "synthesize",
        "problems/nonconvex-corner.toml",
        "--out",
        &path,
        "--format",
        "json",
    ];
    args.extend(COARSE);
    if let Some(h) = hug {
        args.extend(["--hug", h]);
    }
    args.extend(extra);
    let g = json(&args);
    (path, g)
}

/// Exit 2 with one line on stderr that contains `needle`.
fn refused_with(args: &[&str], needle: &str) {
    let out = vigil(args);
    assert_eq!(out.status.code(), Some(2), "{args:?}");
    let err = stderr(&out);
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains(needle), "{args:?}: {err}");
}

/// `--hug` is validated by the library's range (0 to 4) with one line naming the flag, in
/// `synthesize` and in `simulate`'s kernel flags; `--hug 0` is the plain kernel, which keeps
/// strictly more than the robust one (the robust freedom only removes kept states:
/// `the_robust_freedom_only_removes_kept_states`), and the default is `--hug 1`.
#[test]
fn hug_is_validated_and_zero_keeps_more() {
    for bad in ["5", "-1", "nan"] {
        refused_with(
            &["synthesize", "problems/rectangle.toml", "--hug", bad],
            "--hug",
        );
    }
    let sim = ["simulate", "problems/rectangle.toml", "--policy", "kernel"];
    refused_with(&[&sim[..], &["--hug", "4.5"]].concat(), "--hug");
    let kept = |hug: &[&str]| {
        let mut args = vec!["synthesize", "problems/nonconvex-corner.toml"];
        args.extend(COARSE);
        args.extend(hug);
        args.extend(["--format", "json"]);
        num(&json(&args)["kept_fraction"])
    };
    let (plain, robust, default) = (kept(&["--hug", "0"]), kept(&["--hug", "1"]), kept(&[]));
    assert!(plain > robust, "{plain} {robust}");
    assert_eq!(robust, default);
}

/// A kernel file computed with another `hug` is refused when `--hug` asks for a different
/// one (one line, exit 2: it is another resolution of the same problem), and accepted when
/// `--hug` is not given (the file's own `hug` stands, as for `--cell` and `--angles`) or
/// matches.
#[test]
fn a_kernel_file_of_another_hug_is_refused_when_hug_is_asked() {
    let (plain, _) = coarse_kernel("plain-hug.kernel", Some("0"), &[]);
    let mut sim = vec![
        "simulate",
        "problems/nonconvex-corner.toml",
        "--policy",
        "kernel",
        "--kernel",
        &plain,
        "--duration",
        "0.01",
    ];
    sim.extend(COARSE);
    refused_with(&[&sim[..], &["--hug", "1"]].concat(), "hug");
    assert_eq!(vigil(&sim).status.code(), Some(0));
    assert_eq!(
        vigil(&[&sim[..], &["--hug", "0"]].concat()).status.code(),
        Some(0)
    );
    std::fs::remove_file(&plain).unwrap();
}

/// `--adversary-kernel`: refused (one line, exit 2) for another problem's kernel and without
/// `--adversary kernel`; equal to the policy's kernel, the run is byte-identical to the run
/// without it (a second computation), and with the plain kernel the adversary plays
/// differently (the flag is read) from a state lost only by the robust freedom (where the
/// two kernels disagree on whether the state is kept).
#[test]
fn the_adversary_kernel_is_checked_and_read() {
    let (plain, _) = coarse_kernel("adv-plain.kernel", Some("0"), &[]);
    let only = ["--lost-starts", "1", "--kept-by", &plain];
    let (robust, g) = coarse_kernel("adv-robust.kernel", None, &only);
    let s = &g["lost_starts"][0];
    let at = format!("{},{}", num(&s["x"]), num(&s["y"]));
    let deg = num(&s["rod_angle_deg"]).to_string();
    let pillar = scratch("adv-pillar.kernel").to_str().unwrap().to_string();
    ok(&[
        &["synthesize", "problems/pillar.toml", "--out", &pillar][..],
        &COARSE,
    ]
    .concat());
    let run = [
        "simulate",
        "problems/nonconvex-corner.toml",
        "--policy",
        "kernel",
        "--kernel",
        &robust,
        "--adversary",
        "kernel",
        "--start",
        &at,
        "--rod-angle-deg",
        &deg,
        "--duration",
        "2",
        "--format",
        "csv",
    ];
    let with = |k: &str| ok(&[&run[..], &["--adversary-kernel", k]].concat());
    refused_with(
        &[&run[..], &["--adversary-kernel", &pillar]].concat(),
        "--adversary-kernel",
    );
    let mut seed = run.to_vec();
    seed[7] = "random";
    refused_with(
        &[&seed[..], &["--adversary-kernel", &robust]].concat(),
        "--adversary kernel",
    );
    let alone = ok(&run);
    assert!(
        alone == with(&robust),
        "the same kernel twice changed the run"
    );
    assert!(
        alone != with(&plain),
        "the plain kernel did not change the adversary"
    );
    for f in [robust, plain, pillar] {
        std::fs::remove_file(&f).unwrap();
    }
}

/// `--kept-by KERNEL`: the lost starts listed are lost in this kernel (`simulate` reads
/// them back as not kept) and kept in the other (read back as kept with it): with the plain
/// kernel, the states lost only by the robust freedom.
#[test]
fn lost_starts_kept_by_another_kernel_are_kept_there() {
    let (plain, _) = coarse_kernel("kept-plain.kernel", Some("0"), &[]);
    let (robust, g) = coarse_kernel(
        "kept-robust.kernel",
        None,
        &["--lost-starts", "4", "--kept-by", &plain],
    );
    let starts = g["lost_starts"].as_array().expect("lost_starts");
    assert!(!starts.is_empty());
    for s in starts {
        let at = format!("{},{}", num(&s["x"]), num(&s["y"]));
        let deg = num(&s["rod_angle_deg"]).to_string();
        let kept = |k: &str| {
            json(&[
                "simulate",
                "problems/nonconvex-corner.toml",
                "--start",
                &at,
                "--rod-angle-deg",
                &deg,
                "--kernel",
                k,
                "--duration",
                "0.01",
                "--format",
                "json",
            ])["start_kept"]
                .clone()
        };
        assert_eq!(kept(&robust), false, "{at} {deg}°");
        assert_eq!(kept(&plain), true, "{at} {deg}°");
    }
    for f in [robust, plain] {
        std::fs::remove_file(&f).unwrap();
    }
}
