//! The property suite of issue 12 (docs/robustness.md): random simple rooms with holes,
//! random units (a scale s and a translation t), random speeds, angles and flags, over
//! `arcs`, `decompose`, `bound`, `table`, `simulate` and `game`.
//!
//! * Library properties (the same code path as the command, much faster): free arcs agree
//!   with brute-force sampling; free arcs, region and cell counts and the decision do not
//!   change with the units or under translation (angles unchanged); `bound`'s and `table`'s
//!   distances are finite and scale as s.
//! * Binary properties (the real `vigil`, for the command-line contract): whatever the
//!   flags, no panic, no abort and no hang; exit 0 or 2; an error is one line; results
//!   printed are finite (no inf or NaN).
//!
//! Each property runs a small default number of cases (CI), from a fixed seed so that CI
//! is deterministic; `PROPTEST_RNG_SEED` sets another. `PROPTEST_CASES=N` (random seed) sets the
//! cases of the cheap properties to N and of the costly ones to N divided by their cost
//! (shown beside each), at least 1: `PROPTEST_CASES=30000 cargo test --release --test
//! properties` runs about 100,000 cases in total.

use std::f64::consts::TAU;
use std::fs;
use std::io::Read;
use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use vigil::bounds::{Goal, Kinematics};
use vigil::decomposition::{decompose_with, Decision, DecompositionSettings};
use vigil::geometry::{Environment, PointLocation};
use vigil::plane::{unit, Vec2};
use vigil::socp::SocpSettings;
use vigil::table::{evaluate, RowInput};

/// The configuration of a property of `cost` (cases per case of a cheap one) with `default`
/// cases unless `PROPTEST_CASES` says otherwise.
fn config(default: u32, cost: u32) -> ProptestConfig {
    let long = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse::<u32>().ok());
    let base = ProptestConfig::default();
    // The default (CI) run draws the same cases every time; a long run, or one given
    // PROPTEST_RNG_SEED, draws its own.
    let rng_seed = match (long, base.rng_seed) {
        (None, RngSeed::Random) => RngSeed::Fixed(12),
        (_, seed) => seed,
    };
    ProptestConfig {
        cases: long.map_or(default, |n| (n / cost).max(1)),
        rng_seed,
        failure_persistence: None,
        ..base
    }
}

/// A room: a star-shaped boundary around the origin (radii 1 to 1.5 at jittered angles,
/// so the disk of radius 0.74 lies inside) and up to four convex holes in separate
/// quadrants (centres at radius 0.25 to 0.5, at most ±0.15 of a quadrant off its middle,
/// radii up to 0.1: inside that disk and at least 0.26 apart).
#[derive(Debug, Clone)]
struct Room {
    boundary: Vec<Vec2>,
    holes: Vec<Vec<Vec2>>,
}

impl Room {
    /// The room in other units: every point p becomes s·p + t.
    fn map(&self, s: f64, t: Vec2) -> Room {
        let f = |v: &Vec<Vec2>| v.iter().map(|&p| p * s + t).collect::<Vec<_>>();
        Room {
            boundary: f(&self.boundary),
            holes: self.holes.iter().map(f).collect(),
        }
    }

    fn environment(&self, lss: f64) -> Environment {
        Environment::new(lss, Some(self.boundary.clone()), self.holes.clone())
            .unwrap_or_else(|e| panic!("{self:?}: {e}"))
    }

    /// The room as a problem file.
    fn toml(&self, vt: f64, vo: f64, lss: f64) -> String {
        let poly = |v: &[Vec2]| {
            let pts: Vec<String> = v
                .iter()
                .map(|p| format!("[{:e}, {:e}]", p.x, p.y))
                .collect();
            format!("vertices = [{}]\n", pts.join(", "))
        };
        let mut s = format!(
            "name = \"room\"\nvt = {vt:e}\nvo = {vo:e}\nlss = {lss:e}\n[boundary]\n{}",
            poly(&self.boundary)
        );
        for h in &self.holes {
            s += &format!("[[obstacles]]\n{}", poly(h));
        }
        s
    }
}

fn room() -> impl Strategy<Value = Room> {
    let hole = (
        0.25f64..0.5,
        0.04f64..0.1,
        3usize..7,
        0.0f64..TAU,
        -0.15f64..0.15,
    );
    (
        6usize..11,
        prop::collection::vec((1.0f64..1.5, -0.2f64..0.2), 11),
        prop::collection::vec(prop::option::of(hole), 4),
    )
        .prop_map(|(n, radii, holes)| {
            let step = TAU / n as f64;
            let boundary = (0..n)
                .map(|i| {
                    let (r, j) = radii[i];
                    unit((i as f64 + j) * step) * r
                })
                .collect();
            let holes = holes
                .iter()
                .enumerate()
                .filter_map(|(q, h)| h.map(|h| (q, h)))
                .map(|(q, (rho, size, m, rot, off))| {
                    let c = unit((q as f64 + 0.5 + off) * TAU / 4.0) * rho;
                    (0..m)
                        .map(|k| c + unit(rot + k as f64 * TAU / m as f64) * size)
                        .collect()
                })
                .collect();
            Room { boundary, holes }
        })
}

/// A change of units: a scale 10^[-6, 6] and a translation of up to 10⁶ times it.
fn units() -> impl Strategy<Value = (f64, Vec2)> {
    (-6.0f64..6.0, -1e6f64..1e6, -1e6f64..1e6)
        .prop_map(|(e, x, y)| (10f64.powf(e), Vec2::new(x, y) * 10f64.powf(e)))
}

/// A change of units that `f64` performs exactly: a scale s = 2^k (k in [−20, 20], about
/// 10^±6) and a translation t of up to 10⁶ (in the room's units, before scaling).
fn exact_units() -> impl Strategy<Value = (i32, Vec2)> {
    (-20i32..=20, -1e6f64..1e6, -1e6f64..1e6).prop_map(|(k, x, y)| (k, Vec2::new(x, y)))
}

/// The power of two g such that every point of `room` and `t`, rounded to a multiple of
/// g, and their sum are exact in `f64`: 2^(e − 52) for 2^e above |t| + 2 (the rooms lie
/// within radius 1.5), so that the sums are multiples of g below 2^52·g.
fn exact_grid(t: Vec2) -> f64 {
    let m = t.abs().max() + 2.0;
    2f64.powi(m.log2().ceil() as i32 - 52)
}

impl Room {
    /// The room with every coordinate rounded to a multiple of `g` (a power of two).
    fn rounded(&self, g: f64) -> Room {
        let f = |v: &Vec<Vec2>| v.iter().map(|p| (p / g).map(f64::round) * g).collect();
        Room {
            boundary: f(&self.boundary),
            holes: self.holes.iter().map(f).collect(),
        }
    }
}

fn cross(a: Vec2, b: Vec2) -> f64 {
    a.x * b.y - a.y * b.x
}

/// Crossing-number point-in-polygon.
fn inside(poly: &[Vec2], p: Vec2) -> bool {
    let n = poly.len();
    let mut c = false;
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        if (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y) {
            c = !c;
        }
    }
    c
}

/// The rod from `p` along `phi`, written here without `vigil::geometry`: blocked when its
/// far end is forbidden or it crosses an edge properly.
fn rod_free(room: &Room, p: Vec2, phi: f64, lss: f64) -> bool {
    let q = p + unit(phi) * lss;
    if !inside(&room.boundary, q) || room.holes.iter().any(|h| inside(h, q)) {
        return false;
    }
    let polys = std::iter::once(&room.boundary).chain(&room.holes);
    !polys
        .flat_map(|v| (0..v.len()).map(move |i| (v[i], v[(i + 1) % v.len()])))
        .any(|(a, b)| {
            let (d1, d2) = (cross(q - p, a - p), cross(q - p, b - p));
            let (d3, d4) = (cross(b - a, p - a), cross(b - a, q - a));
            d1 * d2 < 0.0 && d3 * d4 < 0.0
        })
}

/// A target position in the room's free space, from two numbers in [0, 1).
fn free_point(room: &Room, u: f64, v: f64) -> Option<Vec2> {
    let p = unit(u * TAU) * (0.74 * v.sqrt());
    (!room.holes.iter().any(|h| inside(h, p))).then_some(p)
}

/// The free arcs at `p` as (start, end) radians in [0, 2π) order, and the location.
fn arcs_at(env: &Environment, p: Vec2) -> (PointLocation, Vec<(f64, f64)>) {
    let a = env.free_arcs(p);
    (
        a.location(),
        a.arcs().iter().map(|f| (f.start(), f.end())).collect(),
    )
}

proptest! {
    #![proptest_config(config(64, 1))]

    /// Free arcs agree with sampling the rod every 0.5° (away from 0.05° of the arcs' ends).
    #[test]
    fn free_arcs_agree_with_brute_force(
        room in room(), lss in 0.05f64..1.2, u in 0.0f64..1.0, v in 0.0f64..1.0,
    ) {
        let Some(p) = free_point(&room, u, v) else { return Ok(()) };
        let env = room.environment(lss);
        let arcs = env.free_arcs(p);
        prop_assume!(arcs.location() == PointLocation::Free);
        let margin = 0.05f64.to_radians();
        for k in 0..720 {
            let phi = k as f64 * TAU / 720.0;
            let near_end = arcs.arcs().iter().any(|a| {
                let d = |x: f64| vigil::plane::wrap_pi(phi - x).abs();
                d(a.start()) < margin || d(a.end()) < margin
            });
            if !near_end {
                prop_assert_eq!(arcs.contains(phi), rod_free(&room, p, phi, lss),
                    "p = {:?}, φ = {}°", p, phi.to_degrees());
            }
        }
    }

    /// Free arcs do not change with the units (angles unchanged) or under translation.
    #[test]
    fn free_arcs_do_not_depend_on_units(
        room in room(), lss in 0.05f64..1.2, u in 0.0f64..1.0, v in 0.0f64..1.0,
        (s, t) in units(),
    ) {
        let Some(p) = free_point(&room, u, v) else { return Ok(()) };
        let (loc, arcs) = arcs_at(&room.environment(lss), p);
        prop_assume!(loc == PointLocation::Free);
        let (loc2, arcs2) = arcs_at(&room.map(s, t).environment(lss * s), p * s + t);
        prop_assert_eq!(loc, loc2);
        prop_assert_eq!(arcs.len(), arcs2.len(), "{:?} vs {:?}", arcs, arcs2);
        for (a, b) in arcs.iter().zip(&arcs2) {
            let close = |x: f64, y: f64| vigil::plane::wrap_pi(x - y).abs() < 1e-6;
            prop_assert!(close(a.0, b.0) && close(a.1, b.1), "{:?} vs {:?}", arcs, arcs2);
        }
    }

    /// The straight-line distances are finite and scale with the units: Lss × s gives
    /// distances × s; speeds × c leave them unchanged.
    #[test]
    fn bound_distances_are_finite_and_scale(
        ratio in 0.01f64..0.99, vo in 0.1f64..10.0, lss in 0.1f64..10.0,
        t0 in -360.0f64..360.0, t1 in -360.0f64..360.0, e in -30.0f64..30.0,
        c in -30.0f64..30.0,
    ) {
        let (s, c) = (10f64.powf(e), 10f64.powf(c));
        let (t0, t1) = (t0.to_radians(), t1.to_radians());
        let k = Kinematics::new(ratio * vo, vo, lss).unwrap();
        let k2 = Kinematics::new(ratio * vo * c, vo * c, lss * s).unwrap();
        for (a, b) in [
            (k.paper(t0, t1).distance, k2.paper(t0, t1).distance),
            (k.exact(t0, Goal::Angle(t1)).distance, k2.exact(t0, Goal::Angle(t1)).distance),
        ] {
            prop_assert!(a.is_finite() && b.is_finite() && a >= 0.0);
            prop_assert!((b - a * s).abs() <= 1e-9 * (a * s).max(f64::MIN_POSITIVE),
                "{} × {} vs {}", a, s, b);
        }
    }
}

proptest! {
    #![proptest_config(config(12, 8))]

    /// Decomposition: region and cell counts, the diagnostics and the decision do not
    /// change with the units or under translation, and areas scale exactly as s².
    ///
    /// The change of units is one `f64` performs exactly (s a power of two, t a multiple
    /// of the rounded room's grid, `exact_grid`), so the two rooms are the same room to the
    /// last bit and only a units bug (a tolerance or a sample placed in file units) can
    /// make them differ. With an inexact change (s = 10^e, any t) the moved room is another
    /// room, perturbed by the rounding of its coordinates (ε·|t|, relative), and a sampled
    /// decomposition can legitimately differ by a region where a check point lies that
    /// close to a critical curve (docs/robustness.md).
    #[test]
    fn decompositions_do_not_depend_on_units(
        room in room(), lss in 0.3f64..1.0, (k, t) in exact_units(),
    ) {
        let (g, s) = (exact_grid(t), 2f64.powi(k));
        let (room, t) = (room.rounded(g), (t / g).map(f64::round) * g);
        let settings = DecompositionSettings { samples_per_lss: 12.0, ..Default::default() };
        let d = decompose_with(&room.environment(lss), &settings).unwrap();
        let d2 = decompose_with(&room.map(s, t * s).environment(lss * s), &settings)
            .unwrap_or_else(|e| panic!("s = {s}, t = {t:?}: {e}"));
        prop_assert_eq!(d.regions.len(), d2.regions.len());
        prop_assert_eq!(d.cells.len(), d2.cells.len());
        prop_assert_eq!(&d.diagnostics, &d2.diagnostics);
        for (a, b) in d.regions.iter().zip(&d2.regions) {
            prop_assert_eq!(a.area * (s * s), b.area, "region {}", a.id);
        }
        let decided = |d: &Decision| matches!(d, Decision::StrategyMayExist);
        prop_assert_eq!(decided(&d.decision), decided(&d2.decision));
    }

    /// `table`'s rows (the SOCP bracket beside the closed forms) are finite, ordered and
    /// scale with the rod length.
    #[test]
    fn table_rows_are_finite_and_scale(
        ratio in 0.05f64..0.95, t0 in -180.0f64..180.0, t1 in -360.0f64..360.0,
        e in -20.0f64..20.0,
    ) {
        let settings = SocpSettings { headings: 32, ..SocpSettings::default() };
        let input = RowInput { vt: ratio, vo: 1.0, lss: 1.0, theta0_deg: t0, theta1_deg: t1 };
        let s = 10f64.powf(e);
        let row = evaluate(&input, &settings).unwrap().row();
        let scaled = evaluate(&RowInput { lss: s, ..input }, &settings).unwrap().row();
        // Vt/Vo ≤ 0.95: far from 1, where the upper schedule may be undetermined.
        let upper = |r: &vigil::table::Row| r.socp_upper_distance.expect("an upper schedule");
        let lower = |r: &vigil::table::Row| r.socp_lower_distance.expect("a certified bound");
        for (a, b) in [
            (row.exact_distance, scaled.exact_distance),
            (lower(&row), lower(&scaled)),
            (upper(&row), upper(&scaled)),
        ] {
            prop_assert!(a.is_finite() && b.is_finite());
            prop_assert!((b - a * s).abs() <= 1e-4 * (a * s) + 1e-12 * s, "{} × {} vs {}", a, s, b);
        }
        prop_assert!(lower(&row) <= row.exact_distance * (1.0 + 1e-6) + 1e-12);
        prop_assert!(row.exact_distance <= upper(&row) * (1.0 + 1e-6) + 1e-12);
    }
}

/// How long one run of the binary may take before it counts as a hang.
const PATIENCE: Duration = Duration::from_secs(120);

/// The binary under test: `VIGIL_BIN` when set (a long run on a copy of the binaries, so
/// that a rebuild meanwhile does not change what it runs), else the one cargo built.
fn binary() -> PathBuf {
    std::env::var_os("VIGIL_BIN").map_or_else(|| env!("CARGO_BIN_EXE_vigil").into(), PathBuf::from)
}

/// Runs `vigil args`; gives (exit code, stdout, stderr), failing on a hang. Its output is
/// read as it comes (a child that fills a pipe nobody reads would block and count as a hang).
fn vigil(args: &[String]) -> (Option<i32>, String, String) {
    let mut child = Command::new(binary())
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run vigil");
    let read = |mut pipe: Box<dyn Read + Send>| {
        std::thread::spawn(move || {
            let mut bytes = Vec::new();
            pipe.read_to_end(&mut bytes).ok();
            String::from_utf8_lossy(&bytes).into_owned()
        })
    };
    let out = read(Box::new(child.stdout.take().expect("stdout")));
    let err = read(Box::new(child.stderr.take().expect("stderr")));
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().expect("wait") {
            break status;
        }
        if start.elapsed() > PATIENCE {
            child.kill().ok();
            child.wait().ok();
            panic!("vigil {args:?} did not return within {PATIENCE:?}");
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    (
        status.code(),
        out.join().expect("stdout reader"),
        err.join().expect("stderr reader"),
    )
}

/// The command-line contract: exit 0 with finite results, or exit 2 with one line.
fn contract(args: &[String]) -> Result<(), TestCaseError> {
    let (code, out, err) = vigil(args);
    match code {
        Some(0) => {
            for word in out.split(|c: char| !c.is_alphanumeric()) {
                let w = word.to_ascii_lowercase();
                prop_assert!(
                    w != "inf" && w != "nan",
                    "vigil {:?} printed {}:\n{}",
                    args,
                    word,
                    out
                );
            }
        }
        Some(2) => prop_assert_eq!(err.lines().count(), 1, "vigil {:?}: {}", args, err),
        other => prop_assert!(false, "vigil {:?} exited {:?}: {}", args, other, err),
    }
    Ok(())
}

/// A number a hostile user might type: ordinary, negative, zero, tiny, huge or extreme.
fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => (0.01f64..10.0).prop_map(|x| format!("{x}")),
        1 => (-10.0f64..0.0).prop_map(|x| format!("{x}")),
        1 => Just("0".to_string()),
        1 => (-300.0f64..300.0).prop_map(|e| format!("1e{}", e as i32)),
        1 => prop::sample::select(vec!["1.7976931348623157e308", "5e-324", "-0", "0.9999999999999999"])
            .prop_map(str::to_string),
    ]
}

fn angle() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => (-720.0f64..720.0).prop_map(|x| format!("{x}")),
        1 => prop::sample::select(vec!["0", "360", "-360", "1e18", "1e-300"]).prop_map(str::to_string),
    ]
}

/// A problem file of `room` in the test's temporary directory.
fn problem_file(room: &Room, vt: f64, vo: f64, lss: f64, tag: u64) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("vigil-properties-{}", std::process::id()));
    fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("room-{tag}.toml"));
    fs::write(&path, room.toml(vt, vo, lss)).unwrap();
    path
}

fn strings(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| s.to_string()).collect()
}

proptest! {
    #![proptest_config(config(12, 20))]

    /// `bound`, `table` and `game` on hostile numbers keep the contract.
    #[test]
    fn free_space_commands_keep_the_contract(
        vt in number(), vo in number(), lss in number(), t0 in angle(), t1 in angle(),
        which in 0usize..3,
    ) {
        let mut args = match which {
            0 => strings(&["bound", "--headings", "32"]),
            1 => strings(&["table", "--headings", "32"]),
            _ => strings(&["game", "--grid", "11", "--angles", "64"]),
        };
        if which == 1 {
            args.extend(strings(&["--vt", &vt, "--vo", &vo, "--lss", &lss, "--theta0-deg", &t0]));
            args.extend(strings(&["--theta1-deg", &t1]));
        } else {
            args.extend(strings(&["--vt", &vt, "--vo", &vo, "--lss", &lss]));
            args.extend(strings(&["--theta0-deg", &t0, "--theta1-deg", &t1]));
        }
        contract(&args)?;
    }

    /// `arcs`, `decompose` and `simulate` on random rooms in random units keep the contract.
    #[test]
    fn problem_commands_keep_the_contract(
        room in room(), (s, t) in units(), lss in 0.3f64..1.0, ratio in 0.1f64..0.9,
        u in 0.0f64..1.0, v in 0.0f64..1.0, which in 0usize..3, tag in any::<u64>(),
    ) {
        let mapped = room.map(s, t);
        let file = problem_file(&mapped, ratio, 1.0, lss * s, tag);
        let file = file.to_string_lossy().into_owned();
        let p = unit(u * TAU) * (0.74 * v.sqrt()) * s + t;
        let at = format!("{:e},{:e}", p.x, p.y);
        let args = match which {
            0 => strings(&["arcs", &file, "--at", &at]),
            1 => strings(&["decompose", &file, "--samples-per-lss", "12"]),
            _ => {
                let dt = format!("{:e}", 0.01 * lss * s);
                let duration = format!("{:e}", 0.5 * lss * s);
                strings(&["simulate", &file, "--dt", &dt, "--duration", &duration])
            }
        };
        contract(&args)?;
        fs::remove_file(&file).ok();
    }
}
