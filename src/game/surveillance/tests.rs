//! Tests of the surveillance kernel, on coarse grids.

use super::*;
use crate::decomposition::decompose;
use crate::plane::Vec2;
use crate::problem::Problem;

/// A coarse grid: cell 0.25, 48 angles.
fn coarse() -> SurveillanceSettings {
    SurveillanceSettings {
        cell: Some(0.25),
        angles: 48,
        ..SurveillanceSettings::default()
    }
}

/// The problem file `problems/NAME.toml`.
fn problem(name: &str) -> Problem {
    Problem::load(format!(
        "{}/problems/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

/// The kernel of problem file `name` on `settings`.
fn kernel_of(name: &str, settings: &SurveillanceSettings) -> (Problem, Surveillance) {
    let p = problem(name);
    let k = surveillance(&p.environment, p.kinematics, settings, None).unwrap();
    (p, k)
}

/// The nonconvex corner's kernel on [`coarse`], computed once for the four tests that read
/// it (the same as `kernel_of("nonconvex-corner", &coarse())`).
fn nonconvex_coarse() -> &'static (Problem, Surveillance) {
    static KERNEL: std::sync::OnceLock<(Problem, Surveillance)> = std::sync::OnceLock::new();
    KERNEL.get_or_init(|| kernel_of("nonconvex-corner", &coarse()))
}

/// The kernel of problem file `name` on [`coarse`]: the shared one for the nonconvex corner.
fn coarse_of(name: &str) -> std::borrow::Cow<'static, Surveillance> {
    if name == "nonconvex-corner" {
        std::borrow::Cow::Borrowed(&nonconvex_coarse().1)
    } else {
        std::borrow::Cow::Owned(kernel_of(name, &coarse()).1)
    }
}

/// Every lattice node as a rod configuration with its value.
fn nodes(k: &Surveillance) -> impl Iterator<Item = (RodConfig, f32)> + '_ {
    let n = k.lattice.nphi;
    (0..k.lattice.columns())
        .filter(|&c| k.allowed[c])
        .flat_map(move |c| {
            (0..n).map(move |j| {
                let config = RodConfig::new(k.lattice.point(c), k.lattice.angle(j));
                (config, k.values[c * n + j])
            })
        })
}

/// The rectangle (no strategy, by the decomposition) keeps nothing.
#[test]
fn rectangle_keeps_nothing() {
    let (p, k) = kernel_of("rectangle", &coarse());
    assert_eq!(
        decompose(&p.environment).unwrap().decision.name(),
        "no-strategy"
    );
    assert_eq!(k.kept_fraction(), 0.0);
    assert_eq!(k.keepable_fraction(), 0.0);
    assert!(k.start().is_none());
}

/// Zero clearance exactly where the rod is not free (checked against the geometry), and a
/// kept state always has a free rod.
#[test]
fn clearance_is_zero_exactly_where_the_rod_is_blocked() {
    let (p, k) = nonconvex_coarse();
    let n = k.lattice.nphi;
    let mut blocked = 0;
    for c in (0..k.lattice.columns()).filter(|&c| k.allowed[c]) {
        for j in 0..n {
            let config = RodConfig::new(k.lattice.point(c), k.lattice.angle(j));
            let free = p.environment.is_free(config.target, config.phi);
            let cl = k.clearance[c * n + j];
            // c is the distance to the blocked set: 0 on it and on its closure (a free
            // arc's ends), positive elsewhere.
            assert!(free || cl == 0.0, "{config:?}: blocked, clearance {cl}");
            assert!(cl == 0.0 || free, "{config:?}: clearance {cl} but not free");
            blocked += usize::from(!free);
            if k.values[c * n + j] > k.threshold() as f32 {
                assert!(free);
            }
        }
    }
    assert!(blocked > 0);
    // The middle of the room with the rod along the long side is kept, the file's start too.
    assert!(k.keeps(RodConfig::new(Vec2::new(3.0, 2.5), 0.0)));
    assert!(k.kept_fraction() > 0.5 && k.kept_fraction() < 1.0);
}

/// The robust freedom only removes kept states (module `clearance`, *Robust freedom*): on
/// the nonconvex corner, V with `hug` = 1 is at most V with `hug` = 0 at every node (up to
/// the iteration's tolerance, which decides where the sweeps stop), every node it keeps is
/// kept without it, and it drops some (the comparison sees the change).
#[test]
fn the_robust_freedom_only_removes_kept_states() {
    let robust = &nonconvex_coarse().1;
    let plain = SurveillanceSettings {
        hug: 0.0,
        ..coarse()
    };
    let plain = kernel_of("nonconvex-corner", &plain).1;
    let tau = robust.tau();
    let slack = (coarse().tolerance * 0.25) as f32;
    let mut dropped = 0;
    for (i, (&r, &p)) in robust.values.iter().zip(&plain.values).enumerate() {
        assert!(r <= p + slack, "node {i}: {r} with hug, {p} without");
        assert!(r <= tau || p > tau, "node {i}: kept only with hug");
        dropped += usize::from(p > tau && r <= tau);
    }
    assert!(dropped > 0);
}

/// No kept node lies in a cell the decomposition eliminated (stronger than "robustly
/// inside": no node of such a cell at all), and such nodes exist to check. The room's
/// eliminated cells are the small diagonal-rod cells in its corners.
#[test]
fn kept_states_avoid_eliminated_cells() {
    let finer = SurveillanceSettings {
        cell: Some(0.125),
        ..coarse()
    };
    let (p, k) = kernel_of("nonconvex-corner", &finer);
    let env = &p.environment;
    let d = decompose(env).unwrap();
    let mut checked = 0;
    for (config, v) in nodes(&k) {
        let Some(cell) = d.cell_of(env, config.target, config.phi) else {
            continue;
        };
        if !d.cells[cell].alive {
            checked += 1;
            assert!(
                v <= k.threshold() as f32,
                "{config:?} kept (V = {v}) in eliminated cell {cell}"
            );
        }
    }
    assert!(checked >= 8, "only {checked} nodes in eliminated cells");
    assert!(k.kept_fraction() > 0.0);
}

/// The kernel grows with Vo (at one fixed time step): the values are monotone node by
/// node, and the kept fraction grows strictly from 1.2 to 3.
#[test]
fn kernel_grows_with_the_observer_speed() {
    let p = problem("nonconvex-corner");
    let settings = SurveillanceSettings {
        time_step: Some(0.25),
        ..coarse()
    };
    let kernels: Vec<Surveillance> = [1.2, 2.0, 3.0]
        .iter()
        .map(|&vo| {
            let k = Kinematics::new(1.0, vo, 1.0).unwrap();
            surveillance(&p.environment, k, &settings, None).unwrap()
        })
        .collect();
    for pair in kernels.windows(2) {
        let (slow, fast) = (&pair[0], &pair[1]);
        assert!(slow.values.iter().zip(&fast.values).all(|(a, b)| a <= b));
        assert!(slow.kept_fraction() < fast.kept_fraction());
    }
}

/// A kernel file reads back identically, and is refused for other speeds, another
/// workspace or other settings.
#[test]
fn kernel_files_round_trip_and_refuse_other_problems() {
    let settings = coarse();
    let (p, k) = kernel_of("nonconvex-corner", &settings);
    let dir = std::env::temp_dir().join(format!("vigil-kernel-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("room.kernel");
    k.save(&path, &p.name).unwrap();
    let back = Surveillance::load(&path, &p.environment, p.kinematics, Some(&settings)).unwrap();
    assert_eq!(back.values, k.values);
    assert_eq!(back.start(), k.start());
    let faster = Kinematics::new(1.0, 2.5, 1.0).unwrap();
    let err = Surveillance::load(&path, &p.environment, faster, None).unwrap_err();
    assert!(err.to_string().contains("vo = 2"), "{err}");
    let other = problem("pillar");
    assert!(Surveillance::load(&path, &other.environment, other.kinematics, None).is_err());
    let finer = SurveillanceSettings {
        angles: 64,
        ..settings
    };
    assert!(Surveillance::load(&path, &p.environment, p.kinematics, Some(&finer)).is_err());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The lost starts are free, not kept (read back through the trilinear value), distinct,
/// as many as asked for, and every lost node is counted: brute force over the lattice.
#[test]
fn lost_starts_are_free_unkept_nodes_spread_over_all_of_them() {
    let (p, k) = nonconvex_coarse();
    let tau = k.threshold() as f32;
    let n = k.lattice.nphi;
    let lost = (0..k.lattice.columns())
        .filter(|&c| k.allowed[c])
        .flat_map(|c| (0..n).map(move |j| c * n + j))
        .filter(|&i| k.clearance[i] > 0.0 && k.values[i] <= tau)
        .count();
    assert!(lost > 100, "{lost}");
    let starts = k.lost_starts(10);
    assert_eq!(starts.len(), 10);
    for s in &starts {
        assert!(
            p.environment.is_free(s.config.target, s.config.phi),
            "{s:?}"
        );
        assert!(!k.keeps(s.config), "{s:?}");
    }
    for (a, b) in starts.iter().zip(starts.iter().skip(1)) {
        assert_ne!(a.config, b.config);
    }
    // Asking for more than there are gives every one of them.
    assert_eq!(k.lost_starts(lost + 5).len(), lost);
    assert!(k.lost_starts(0).is_empty());
}

/// Brute force: the L1 distance in lattice steps (φ cyclic) from node `i` to the nearest
/// node that is not kept, the lattice's edge columns counting as not kept.
fn brute_depth(k: &Surveillance, i: usize) -> u32 {
    let (l, n) = (&k.lattice, k.lattice.nphi);
    let tau = k.threshold() as f32;
    let (c, j) = (i / n, i % n);
    let (ix, iy) = (c % l.nx, c / l.nx);
    let mut best = ix.min(iy).min(l.nx - 1 - ix).min(l.ny - 1 - iy);
    for c2 in 0..l.columns() {
        let (x2, y2) = (c2 % l.nx, c2 / l.nx);
        for j2 in 0..n {
            if k.allowed[c2] && k.values[c2 * n + j2] > tau {
                continue;
            }
            let dj = j.abs_diff(j2).min(n - j.abs_diff(j2));
            best = best.min(ix.abs_diff(x2) + iy.abs_diff(y2) + dj);
        }
    }
    best as u32
}

/// The start rule (module `start`): the start is a kept node, its margin within one cell
/// of the best kept margin (brute force over the nodes), not on the kernel's boundary (its
/// depth, re-derived by brute force, at least 2) and at least as deep as the node of the
/// largest margin, the old rule's start.
#[test]
fn the_start_is_kept_near_best_and_deep() {
    for name in ["nonconvex-corner", "pillar"] {
        let k = coarse_of(name);
        let s = k.start().unwrap();
        let n = k.lattice.nphi;
        let (best_v, best_i) = nodes(&k)
            .zip(
                (0..k.lattice.columns())
                    .filter(|&c| k.allowed[c])
                    .flat_map(|c| c * n..(c + 1) * n),
            )
            .map(|((_, v), i)| (v, i))
            .fold((f32::MIN, 0), |a, b| if b.0 > a.0 { b } else { a });
        assert!(k.keeps(s.config), "{name}: {s:?}");
        let h = k.lattice.h;
        assert!(
            s.margin >= best_v as f64 - START_TOLERANCE_CELLS * h - 1e-6,
            "{name}: {s:?}"
        );
        let l = &k.lattice;
        let index = |x: f64, o: f64| ((x - o) / l.h).round() as usize;
        let (ix, iy) = (
            index(s.config.target.x, l.origin.x),
            index(s.config.target.y, l.origin.y),
        );
        let c = iy * l.nx + ix;
        let j = l.coord(s.config.phi).round() as usize % n;
        assert_eq!(l.point(c), s.config.target);
        let depth = brute_depth(&k, c * n + j);
        assert_eq!(depth, k.depths(k.threshold() as f32)[c * n + j], "{name}");
        assert!(depth >= 2, "{name}: start at depth {depth}");
        assert!(depth >= brute_depth(&k, best_i), "{name}");
    }
}

/// The side a* of the smallest square box, in the open plane, round which the observer can
/// follow a target that hugs it (docs/synthesis.md, *A small box*): on each side the rod's
/// angle ψ to the target's heading must advance by a quarter turn, from the backward tangent
/// (−π) to the outward normal (−π/2), at a rate limited by |v + Lss ψ̇ u⊥| ≤ Vo to
/// Lss ψ̇ ≤ Vt sin ψ + √(Vo² − Vt² cos² ψ); a* = Vt ∫ dψ / ψ̇max over [−π, −π/2]. Composite
/// Simpson quadrature, 400 intervals (the integrand is smooth: Vo > Vt).
fn hugged_square_side(vt: f64, vo: f64, lss: f64) -> f64 {
    use std::f64::consts::{FRAC_PI_2, PI};
    let rate = |psi: f64| (vt * psi.sin() + (vo * vo - (vt * psi.cos()).powi(2)).sqrt()) / lss;
    let n = 400;
    let h = FRAC_PI_2 / n as f64;
    let sum: f64 = (0..=n)
        .map(|k| {
            let w = if k == 0 || k == n {
                1.0
            } else {
                2.0 + 2.0 * (k % 2) as f64
            };
            w / rate(-PI + k as f64 * h)
        })
        .sum();
    vt * sum * h / 3.0
}

/// The kernel of one square box of side `side` (corner at the origin) in the open plane.
fn box_kernel(side: f64, kinematics: Kinematics, settings: &SurveillanceSettings) -> Surveillance {
    let square = [(0.0, 0.0), (side, 0.0), (side, side), (0.0, side)].map(|(x, y)| Vec2::new(x, y));
    let env = Environment::new(kinematics.lss(), None, vec![square.to_vec()]).unwrap();
    surveillance(&env, kinematics, settings, None).unwrap()
}

/// A square box just below a* (hugged_square_side: a target hugging it forces the rod round
/// it faster than Vo allows) keeps nothing; one a cell above a* keeps most states. Vt = 1,
/// Vo = 2, Lss = 1: a* = 1.312. The side a* − h/4 = 1.249 is the regression: without the
/// robust freedom (`hug` = 0, the kernel before it) the lattice target cannot hug the box
/// and that box keeps 0.943 of its states (docs/synthesis.md, *A small box*).
#[test]
fn a_box_smaller_than_the_hugged_side_keeps_nothing() {
    let k = Kinematics::new(1.0, 2.0, 1.0).unwrap();
    let settings = coarse();
    let h = settings.cell.unwrap();
    let side = hugged_square_side(k.vt(), k.vo(), k.lss());
    assert!((1.30..1.32).contains(&side), "a* = {side}");
    assert_eq!(
        box_kernel(side - 0.25 * h, k, &settings).kept_fraction(),
        0.0
    );
    assert!(box_kernel(side + h, k, &settings).kept_fraction() > 0.5);
}
