use super::*;
use crate::game::fixed_sense;

fn free_problem(k: Kinematics, theta0: f64, delta: f64, half: f64) -> KernelProblem<'static> {
    let goal = theta0 + delta;
    KernelProblem {
        kinematics: k,
        arena: &FreeSpace,
        requirement: EscapeRequirement {
            point: Vec2::zeros(),
            safe_arc: SafeArc::new(goal, goal).unwrap(),
        },
        window: GridWindow {
            center: [0.0, 0.0],
            half_width: half,
        },
    }
}

fn small(nodes: usize, observer: Observer) -> KernelSettings {
    KernelSettings {
        nodes,
        headings: 32,
        observer,
        ..KernelSettings::default()
    }
}

/// The grid with the maximal-rate observer against the exact characterisation of
/// `fixed_sense` (support functions of an Aumann integral): independent methods.
#[test]
fn maximal_rate_kernel_matches_the_exact_fixed_sense_distance() {
    for (ratio, t0, d) in [(0.5f64, 0.0f64, 90.0f64), (0.75, 90.0, 180.0)] {
        let k = Kinematics::new(ratio, 1.0, 1.0).unwrap();
        let (t0, d) = (t0.to_radians(), d.to_radians());
        let fs = fixed_sense(&k, t0, d).unwrap();
        let settings = small(41, Observer::MaximalRate(Sense::Positive));
        let kern = kernel(&free_problem(k, t0, d, 1.3 * fs.distance), &settings).unwrap();
        assert!(kern.resolution().converged);
        let l = kern.escape_distance(Vec2::new(0.0, 1.0), t0).unwrap();
        let rel = (l - fs.distance) / fs.distance;
        assert!(
            rel.abs() < 0.03,
            "ratio {ratio}: grid {l} exact {}",
            fs.distance
        );
    }
}

/// The kernel shrinks as Vo decreases and as Vt increases: L* grows, and (on one window)
/// hardly any state the weaker observer keeps is lost by the stronger one.
#[test]
fn kernel_shrinks_with_a_slower_observer_or_a_faster_target() {
    let (t0, d) = (0.0f64, 90f64.to_radians());
    let base = Kinematics::new(0.5, 1.0, 1.0).unwrap();
    let half = 1.3 * fixed_sense(&base, t0, d).unwrap().distance * 1.3;
    let run = |vt: f64, vo: f64| {
        let k = Kinematics::new(vt, vo, 1.0).unwrap();
        kernel(&free_problem(k, t0, d, half), &small(31, Observer::Optimal)).unwrap()
    };
    let strong = run(0.5, 1.0);
    for weak in [run(0.5, 0.9), run(0.55, 1.0)] {
        let ls = strong.escape_distance(Vec2::new(0.0, 1.0), t0).unwrap();
        let lw = weak.escape_distance(Vec2::new(0.0, 1.0), t0).unwrap();
        assert!(lw > ls, "L* {lw} (weaker observer) vs {ls}");
        let (mut kept, mut violations) = (0, 0);
        for phi_i in 0..32 {
            let phi = TAU * phi_i as f64 / 32.0;
            for i in 0..31 {
                for j in 0..31 {
                    let p = Vec2::new(
                        -half + 2.0 * half * i as f64 / 30.0,
                        -half + 2.0 * half * j as f64 / 30.0,
                    );
                    if weak.keeps(p, phi) {
                        kept += 1;
                        if !strong.keeps(p, phi) {
                            violations += 1;
                        }
                    }
                }
            }
        }
        assert!(kept > 1000);
        assert!(
            (violations as f64) < 0.005 * kept as f64,
            "{violations} of {kept}"
        );
    }
}

/// Refinement: L* on grids of 25, 37, 49 nodes settles (each step moves it less than the
/// cell size and the last two agree within 2%).
#[test]
fn refinement_converges() {
    let k = Kinematics::new(0.5, 1.0, 1.0).unwrap();
    let (t0, d) = (0.0f64, 90f64.to_radians());
    let half = 1.7 * fixed_sense(&k, t0, d).unwrap().distance;
    let seq: Vec<(f64, f64)> = [25, 37, 49]
        .iter()
        .map(|&n| {
            let kern = kernel(&free_problem(k, t0, d, half), &small(n, Observer::Optimal)).unwrap();
            let l = kern.escape_distance(Vec2::new(0.0, 1.0), t0);
            (l.unwrap_or(f64::NAN), kern.resolution().cell)
        })
        .collect();
    for w in seq.windows(2) {
        assert!((w[1].0 - w[0].0).abs() < w[0].1, "{seq:?}");
    }
    assert!((seq[2].0 - seq[1].0).abs() < 0.02 * seq[2].0, "{seq:?}");
}

#[test]
fn bad_settings_and_windows() {
    let k = Kinematics::new(0.5, 1.0, 1.0).unwrap();
    let mut p = free_problem(k, 0.0, 1.0, 1.0);
    assert!(kernel(
        &p,
        &KernelSettings {
            nodes: 3,
            ..KernelSettings::default()
        }
    )
    .is_err());
    assert!(kernel(
        &p,
        &KernelSettings {
            cfl: f64::NAN,
            ..KernelSettings::default()
        }
    )
    .is_err());
    p.window.half_width = 0.0;
    assert!(kernel(&p, &KernelSettings::default()).is_err());
}
