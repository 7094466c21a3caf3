use super::lower::lower_program;
use super::program::{Program, Solved};
use super::*;
use crate::bounds::{Goal, Kinematics};
use crate::plane::{unit, unit_perp, SafeArc, Sense};
use std::f64::consts::{PI, TAU};

fn bracket(outcome: SocpOutcome) -> Bracket {
    match outcome {
        SocpOutcome::Bracket(b) => b,
        other => panic!("expected a bracket, got {other:?}"),
    }
}

#[test]
fn brackets_closed_form_over_grid() {
    let settings = SocpSettings::default();
    let mut worst_gap: f64 = 0.0;
    for &ratio in &[0.05, 0.3, 0.6, 0.8, 0.9, 0.99] {
        let k = Kinematics::new(ratio, 1.0, 1.3).unwrap();
        for i0 in (-360..=360).step_by(90) {
            for i1 in (-330..=360).step_by(75) {
                let t0 = (i0 as f64 + 7.0).to_radians();
                let t1 = (i1 as f64).to_radians();
                for sense in [Sense::Positive, Sense::Negative] {
                    let exact = k.in_sense(t0, Goal::Angle(t1), sense);
                    let b = match free_space(&k, t0, Goal::Angle(t1), sense.into(), &settings) {
                        Ok(o) => bracket(o),
                        Err(e) => panic!("ratio {ratio} {i0}->{i1} {sense}: {e}"),
                    };
                    assert_eq!(b.sense, sense);
                    let (lo, up, ex) = (b.lower.time, b.upper.time, exact.time);
                    assert!(
                        lo <= ex * (1.0 + 1e-12),
                        "ratio {ratio} {i0}->{i1} {sense}: lower {lo} > exact {ex}"
                    );
                    assert!(
                        up >= ex * (1.0 - 1e-12),
                        "ratio {ratio} {i0}->{i1} {sense}: upper {up} < exact {ex}"
                    );
                    if ex > 0.0 {
                        let gap = (up - lo) / ex;
                        worst_gap = worst_gap.max(gap);
                        // The README's figure: at most 6.1e-4 over this grid.
                        assert!(
                            gap <= 6.1e-4,
                            "ratio {ratio} {i0}->{i1} {sense}: gap {gap:e}"
                        );
                    }
                }
            }
        }
    }
    eprintln!(
        "worst relative gap at N = {}: {worst_gap:e}",
        settings.headings
    );
}

#[test]
fn convergence_orders() {
    let k = Kinematics::new(0.75, 1.0, 1.0).unwrap();
    let (t0, t1) = (-0.5, 2.6);
    let exact = k.in_sense(t0, Goal::Angle(t1), Sense::Positive).time;
    let ns = [64, 128, 256, 512, 1024];
    let mut lo_err = Vec::new();
    let mut up_err = Vec::new();
    for &n in &ns {
        let s = SocpSettings {
            headings: n,
            ..SocpSettings::default()
        };
        let b = bracket(free_space(&k, t0, Goal::Angle(t1), SenseChoice::Positive, &s).unwrap());
        lo_err.push((exact - b.lower.time) / exact);
        up_err.push((b.upper.time - exact) / exact);
    }
    let (pl, pu) = (
        crate::table::fit_order(&ns, &lo_err),
        crate::table::fit_order(&ns, &up_err),
    );
    eprintln!("lower errors {lo_err:?} order {pl:.3}; upper errors {up_err:?} order {pu:.3}");
    assert!((1.8..=2.2).contains(&pl), "lower-bound order {pl}");
    assert!((1.8..=2.2).contains(&pu), "upper-bound order {pu}");
}

/// Both bounds converge as N⁻² on every case, not only one: seven requirements (speed
/// ratios 0.05 to 0.99, rotations of 57° to 344°, both senses), N = 64 … 1024, fitted
/// orders within 0.015 of 2 (measured 1.987 to 2.000). The solver's tolerances are tightened
/// to 1e-11 so that its own error (about 1e-8 of the time at the default settings, which
/// flattens the fit at N = 1024 to as little as 1.62) stays below the discretisation's.
#[test]
fn convergence_orders_over_cases() {
    let settings = with_tolerance(1e-11);
    let ns = [64, 128, 256, 512, 1024];
    let (mut lowest, mut highest) = (f64::INFINITY, f64::NEG_INFINITY);
    for &(ratio, t0, t1, sense) in &[
        (0.75, -0.5, 2.6, Sense::Positive),
        (0.25, 0.0, 1.0, Sense::Positive),
        (0.5, 0.3, 4.0, Sense::Positive),
        (0.9, 0.0, -2.0, Sense::Negative),
        (0.99, 1.0, 2.0, Sense::Positive),
        (0.05, 0.0, 6.0, Sense::Positive),
        (0.6, 2.0, 0.5, Sense::Negative),
    ] {
        let k = Kinematics::new(ratio, 1.0, 1.0).unwrap();
        let exact = k.in_sense(t0, Goal::Angle(t1), sense).time;
        let (mut lo_err, mut up_err) = (Vec::new(), Vec::new());
        for &n in &ns {
            let s = SocpSettings {
                headings: n,
                ..settings.clone()
            };
            let b = bracket(free_space(&k, t0, Goal::Angle(t1), sense.into(), &s).unwrap());
            lo_err.push((exact - b.lower.time) / exact);
            up_err.push((b.upper.time - exact) / exact);
        }
        for (which, errs) in [("lower", &lo_err), ("upper", &up_err)] {
            let p = crate::table::fit_order(&ns, errs);
            lowest = lowest.min(p);
            highest = highest.max(p);
            assert!(
                (p - 2.0).abs() <= 0.015,
                "ratio {ratio} {t0}->{t1} {sense}: {which} order {p} ({errs:?})"
            );
        }
    }
    eprintln!("fitted orders from {lowest:.4} to {highest:.4}");
}

/// The observer speed along the upper schedule, sampled densely and computed from the
/// schedule's own heading law (independent of the node cones).
fn max_speed_ratio(k: &Kinematics, path: &TargetPath, sched: &Schedule, samples: usize) -> f64 {
    let t_end = sched.time;
    let mut worst: f64 = 0.0;
    for i in 0..=samples {
        let t = t_end * i as f64 / samples as f64;
        let (phi, omega) = sched.state_at(t);
        let v = path.segments()[path.segment_index(t)].velocity;
        let vo = v + unit_perp(phi) * (k.lss() * omega);
        worst = worst.max(vo.norm() / k.vo());
    }
    worst
}

#[test]
fn upper_schedule_is_a_real_strategy() {
    let settings = SocpSettings {
        headings: 64,
        ..SocpSettings::default()
    };
    for &(ratio, t0, t1) in &[
        (0.5, 0.0, 3.0),
        (0.9, -1.0, 4.0),
        (0.99, 0.2, -2.0),
        (0.3, 1.0, 1.5),
    ] {
        let k = Kinematics::new(ratio, 1.0, 2.0).unwrap();
        let path = TargetPath::straight(Vec2::zeros(), FRAC_PI_2, k.vt()).unwrap();
        let b =
            bracket(free_space(&k, t0, Goal::Angle(t1), SenseChoice::Fastest, &settings).unwrap());
        let r = max_speed_ratio(&k, &path, &b.upper, 20_000);
        assert!(r <= 1.0 + 1e-12, "ratio {ratio}: speed ratio {r}");
        // It is also nearly saturated (the bound is tight).
        assert!(r > 0.99, "ratio {ratio}: speed ratio {r}");
        // The schedule ends at the goal.
        let (phi_end, _) = b.upper.state_at(b.upper.time * 2.0);
        assert!((crate::plane::wrap_pi(phi_end - t1)).abs() < 1e-9);
    }
}

#[test]
fn fastest_takes_the_shorter_way_round() {
    let k = Kinematics::new(0.75, 1.0, 1.0).unwrap();
    let b = bracket(
        free_space(
            &k,
            0.0,
            Goal::Angle(-1.0),
            SenseChoice::Fastest,
            &SocpSettings::default(),
        )
        .unwrap(),
    );
    assert_eq!(b.sense, Sense::Negative);
    let exact = k.exact(0.0, Goal::Angle(-1.0));
    assert!(b.lower.time <= exact.time && exact.time <= b.upper.time);
}

#[test]
fn safe_arc_goal_matches_closed_form() {
    let k = Kinematics::new(0.6, 1.0, 1.0).unwrap();
    let arc = SafeArc::new(2.0, 2.8).unwrap();
    for t0 in [0.0, 1.0, 2.5, 3.5, 5.0] {
        let exact = k.exact(t0, Goal::Arc(arc));
        let b = bracket(
            free_space(
                &k,
                t0,
                Goal::Arc(arc),
                SenseChoice::Fastest,
                &SocpSettings::default(),
            )
            .unwrap(),
        );
        assert!(
            b.lower.time <= exact.time * (1.0 + 1e-12)
                && exact.time <= b.upper.time * (1.0 + 1e-12),
            "{t0}"
        );
        if exact.time > 0.0 {
            assert_eq!(b.sense, exact.sense, "{t0}");
        } else {
            assert_eq!(b.upper.time, 0.0);
        }
    }
}

#[test]
fn stationary_and_collinear_polylines() {
    let k = Kinematics::new(0.5, 1.0, 1.5).unwrap();
    let settings = SocpSettings {
        headings: 128,
        ..SocpSettings::default()
    };
    // A target that never moves: the rod turns at Vo/Lss, t = Lss Δ / Vo.
    let still = TargetPath::polyline(&[Vec2::new(1.0, 1.0)], 0.5).unwrap();
    let problem = RotationProblem {
        kinematics: k,
        path: still,
        phi_start: 0.3,
        goal: Goal::Angle(2.3),
        sense: SenseChoice::Positive,
        windows: None,
    };
    let b = bracket(solve_with(&problem, &settings).unwrap());
    let t = 1.5 * 2.0 / 1.0;
    assert!(b.lower.time <= t && t <= b.upper.time, "{b:?}");
    assert!((b.upper.time - b.lower.time) / t < 1e-3);
    // A polyline that keeps going straight is the straight problem.
    let h = FRAC_PI_2;
    let pts: Vec<Vec2> = (0..4).map(|i| Vec2::new(0.0, 1.7 * i as f64)).collect();
    let poly = TargetPath::polyline(&pts, 0.5).unwrap();
    let problem = RotationProblem {
        path: poly,
        phi_start: 0.0,
        goal: Goal::Angle(2.0),
        ..problem
    };
    let bp = bracket(solve_with(&problem, &settings).unwrap());
    let bs =
        bracket(free_space(&k, 0.0, Goal::Angle(2.0), SenseChoice::Positive, &settings).unwrap());
    let _ = h;
    assert!(
        (bp.upper.time - bs.upper.time).abs() < 1e-6 * bs.upper.time,
        "{} vs {}",
        bp.upper.time,
        bs.upper.time
    );
    assert!(
        (bp.lower.time - bs.lower.time).abs() < 1e-6 * bs.lower.time,
        "{} vs {}",
        bp.lower.time,
        bs.lower.time
    );
}

#[test]
fn turning_target_schedule_is_verified() {
    // The target turns left after 0.8 s; the schedule must respect Vo across the corner.
    let k = Kinematics::new(0.7, 1.0, 1.0).unwrap();
    let path = TargetPath::polyline(
        &[
            Vec2::new(0.0, 0.0),
            Vec2::new(0.0, 0.56),
            Vec2::new(-5.0, 0.56),
        ],
        0.7,
    )
    .unwrap();
    let problem = RotationProblem {
        kinematics: k,
        path: path.clone(),
        phi_start: 0.0,
        goal: Goal::Angle(PI),
        sense: SenseChoice::Positive,
        windows: None,
    };
    let b = bracket(
        solve_with(
            &problem,
            &SocpSettings {
                headings: 128,
                ..SocpSettings::default()
            },
        )
        .unwrap(),
    );
    let r = max_speed_ratio(&k, &path, &b.upper, 50_000);
    assert!(r <= 1.0 + 1e-12, "speed ratio {r}");
    assert!(b.lower.time <= b.upper.time);
    assert!(!b.lower.global);
}

/// Brute-force dynamic programme on a (time, heading) grid, independent of the SOCPs: the
/// earliest grid time at which the rod can be at the goal heading. Grid headings cover the
/// whole circle (so both senses and waiting are open to it); from heading j at time t the
/// rod may move in one time step to any heading j' whose observer displacement
/// ‖v·dt + Lss(u(φ_j') − u(φ_j))‖ ≤ Vo·dt, provided the window of φ_j' admits t + dt. For
/// each j' those j form an arc around j' (the disc of radius Vo·dt around Lss·u(φ_j') + v·dt
/// meets the rod circle in one arc), so each step costs O(M) with prefix sums.
fn brute_force(
    k: &Kinematics,
    phi0: f64,
    goal: f64,
    window: &dyn Fn(f64) -> TimeWindow,
    dt: f64,
    m: usize,
) -> f64 {
    let dphi = TAU / m as f64;
    let v = Vec2::new(0.0, k.vt());
    let idx = |phi: f64| ((crate::plane::wrap_2pi(phi) / dphi).round() as usize) % m;
    let (j0, jg) = (idx(phi0), idx(goal));
    let heads: Vec<f64> = (0..m).map(|j| j as f64 * dphi).collect();
    let wins: Vec<TimeWindow> = heads.iter().map(|&p| window(p)).collect();
    // The unit vectors once per heading (the arcs below test each about 2·Vo·dt/(Lss·dφ)
    // times): the same numbers as calling `unit` in the test, without its sine and cosine.
    let units: Vec<Vec2> = heads.iter().map(|&p| unit(p)).collect();
    let ok = |from: usize, to: usize| {
        ((v * dt) + (units[to] - units[from]) * k.lss()).norm() <= k.vo() * dt
    };
    // For each target heading, how far back (a) and forward (b) the sources reach.
    let arcs: Vec<(usize, usize)> = (0..m)
        .map(|to| {
            let mut a = 0;
            while a < m / 4 && ok((to + m - a - 1) % m, to) {
                a += 1;
            }
            let mut b = 0;
            while b < m / 4 && ok((to + b + 1) % m, to) {
                b += 1;
            }
            (a, b)
        })
        .collect();
    let mut cur = vec![false; m];
    cur[j0] = true;
    // prefix[i] counts the reachable headings below i; `count(x)` is the same over the
    // circle unrolled three times (x in [0, 3M]), as a prefix sum over 3M entries would.
    let mut prefix = vec![0u32; m + 1];
    let count = |prefix: &[u32], x: usize| (x / m) as u32 * prefix[m] + prefix[x % m];
    let mut t = 0.0;
    for _ in 0..10_000_000 {
        if cur[jg] {
            return t;
        }
        for i in 0..m {
            prefix[i + 1] = prefix[i] + cur[i] as u32;
        }
        let tn = t + dt;
        let next: Vec<bool> = (0..m)
            .map(|to| {
                let w = wins[to];
                if tn < w.earliest || tn > w.latest {
                    return false;
                }
                let (a, b) = arcs[to];
                count(&prefix, m + to + b + 1) - count(&prefix, m + to - a) > 0
            })
            .collect();
        if !next.iter().any(|&c| c) {
            return f64::INFINITY;
        }
        cur = next;
        t = tn;
    }
    f64::INFINITY
}

fn deg(d: f64) -> f64 {
    d.to_radians()
}

#[test]
fn windows_force_a_wait() {
    // Target runs along +y; positive sense from 0° to 150°. Headings in [60°, 90°] are free
    // only after t = 4 (the rod would cross an obstacle before), headings near 200° never
    // (so the negative sense cannot go round).
    let k = Kinematics::new(0.5, 1.0, 1.0).unwrap();
    let window = |phi: f64| {
        let d = crate::plane::wrap_2pi(phi).to_degrees();
        if (60.0..=90.0).contains(&d) {
            TimeWindow {
                earliest: 4.0,
                latest: f64::INFINITY,
            }
        } else if (195.0..=205.0).contains(&d) {
            TimeWindow {
                earliest: 1.0,
                latest: 0.0,
            }
        } else {
            TimeWindow::ALWAYS
        }
    };
    let problem = RotationProblem {
        kinematics: k,
        path: TargetPath::straight(Vec2::zeros(), FRAC_PI_2, k.vt()).unwrap(),
        phi_start: 0.0,
        goal: Goal::Angle(deg(150.0)),
        sense: SenseChoice::Fastest,
        windows: Some(&window),
    };
    let b = bracket(solve_with(&problem, &SocpSettings::default()).unwrap());
    let dp = brute_force(&k, 0.0, deg(150.0), &window, 0.01, 1 << 18);
    let free = k.exact(0.0, Goal::Angle(deg(150.0))).time;
    eprintln!(
        "wait: socp [{}, {}], dp {dp}, free-space {free}",
        b.lower.time, b.upper.time
    );
    assert_eq!(b.sense, Sense::Positive);
    assert!(b.lower.time > free + 1.0, "the window must cost time");
    // Grid error: one time step, plus heading rounding (< 1 of ≥ 150 cells a step).
    let tol = 0.01 + 0.01 * dp;
    assert!(
        b.lower.time <= dp + tol && dp <= b.upper.time + tol,
        "dp {dp} vs [{}, {}]",
        b.lower.time,
        b.upper.time
    );
    // The bracket itself is narrow: measured (upper − lower)/lower = 6.8e-6.
    assert!(
        b.upper.time - b.lower.time <= 1e-4 * b.lower.time,
        "width of [{}, {}]",
        b.lower.time,
        b.upper.time
    );
    // The schedule waits for the window to open and respects every window.
    let first_inside = b.upper.nodes.iter().find(|n| n.phi >= deg(60.0)).unwrap();
    assert!(first_inside.arrive >= 4.0);
    for n in &b.upper.nodes {
        let w = window(n.phi);
        assert!(n.arrive >= w.earliest && n.depart <= w.latest);
    }
}

#[test]
fn windows_force_the_other_way() {
    // Goal at 90° (positive is the natural way); headings around 45° are never free, so the
    // rod must go round through the negative sense (270° of rotation).
    let k = Kinematics::new(0.4, 1.0, 1.0).unwrap();
    let window = |phi: f64| {
        let d = crate::plane::wrap_2pi(phi).to_degrees();
        if (40.0..=50.0).contains(&d) {
            TimeWindow {
                earliest: 0.0,
                latest: -1.0,
            }
        } else {
            TimeWindow::ALWAYS
        }
    };
    let problem = RotationProblem {
        kinematics: k,
        path: TargetPath::straight(Vec2::zeros(), FRAC_PI_2, k.vt()).unwrap(),
        phi_start: 0.0,
        goal: Goal::Angle(deg(90.0)),
        sense: SenseChoice::Fastest,
        windows: Some(&window),
    };
    let b = bracket(solve_with(&problem, &SocpSettings::default()).unwrap());
    assert_eq!(b.sense, Sense::Negative);
    let neg = k
        .in_sense(0.0, Goal::Angle(deg(90.0)), Sense::Negative)
        .time;
    assert!(b.lower.time <= neg * (1.0 + 1e-12) && neg <= b.upper.time * (1.0 + 1e-12));
    let dp = brute_force(&k, 0.0, deg(90.0), &window, 0.01, 1 << 18);
    eprintln!(
        "other way: socp [{}, {}], dp {dp}, closed negative {neg}",
        b.lower.time, b.upper.time
    );
    let tol = 0.01 + 0.01 * dp;
    assert!(b.lower.time <= dp + tol && dp <= b.upper.time + tol);
    // The bracket itself is narrow: measured (upper − lower)/lower = 5.5e-5.
    assert!(
        b.upper.time - b.lower.time <= 1e-4 * b.lower.time,
        "width of [{}, {}]",
        b.lower.time,
        b.upper.time
    );
    // Only positive: the windows make it impossible.
    let pos_only = RotationProblem {
        sense: SenseChoice::Positive,
        ..problem.clone()
    };
    assert!(matches!(
        solve_with(&pos_only, &SocpSettings::default()).unwrap(),
        SocpOutcome::Escapes { .. }
    ));
}

#[test]
fn windows_that_close_mean_escape() {
    // The goal heading must be reached by t = 0.5, impossible at these speeds.
    let k = Kinematics::new(0.5, 1.0, 1.0).unwrap();
    let window = |phi: f64| {
        if (phi - 3.0).abs() < 1e-9 {
            TimeWindow {
                earliest: f64::NEG_INFINITY,
                latest: 0.5,
            }
        } else {
            TimeWindow::ALWAYS
        }
    };
    let problem = RotationProblem {
        kinematics: k,
        path: TargetPath::straight(Vec2::zeros(), FRAC_PI_2, k.vt()).unwrap(),
        phi_start: 0.0,
        goal: Goal::Angle(3.0),
        sense: SenseChoice::Positive,
        windows: Some(&window),
    };
    assert!(matches!(
        solve_with(&problem, &SocpSettings::default()).unwrap(),
        SocpOutcome::Escapes { .. }
    ));
}

#[test]
fn bad_settings_and_inputs() {
    let k = Kinematics::new(0.5, 1.0, 1.0).unwrap();
    for n in [0, MAX_HEADINGS + 1] {
        let s = SocpSettings {
            headings: n,
            ..SocpSettings::default()
        };
        assert!(matches!(
            free_space(&k, 0.0, Goal::Angle(1.0), SenseChoice::Positive, &s),
            Err(Error::InvalidParameter { .. })
        ));
    }
    let fast = TargetPath::straight(Vec2::zeros(), 0.0, 1.0).unwrap();
    let problem = RotationProblem {
        kinematics: k,
        path: fast,
        phi_start: 0.0,
        goal: Goal::Angle(1.0),
        sense: SenseChoice::Positive,
        windows: None,
    };
    assert!(solve(&problem).is_err());
    let nan_window = |_: f64| TimeWindow {
        earliest: f64::NAN,
        latest: 1.0,
    };
    let problem = RotationProblem {
        path: TargetPath::straight(Vec2::zeros(), 0.0, 0.5).unwrap(),
        windows: Some(&nan_window),
        ..problem
    };
    assert!(solve(&problem).is_err());
}

#[test]
fn solver_failure_is_an_error_not_a_number() {
    // One interior-point iteration cannot converge: the status must surface as an error.
    let k = Kinematics::new(0.5, 1.0, 1.0).unwrap();
    let s = SocpSettings {
        max_iter: 1,
        ..SocpSettings::default()
    };
    match free_space(&k, 0.0, Goal::Angle(2.0), SenseChoice::Positive, &s) {
        Err(Error::Solver { status, .. }) => assert_eq!(status.to_string(), "MaxIterations"),
        other => panic!("expected a solver error, got {other:?}"),
    }
}

// ---------------------------------------------------------------------------------------
// Certified whatever the solver's tolerances: the lower bound re-certified from loose solves
// and from perturbed duals.

/// Settings with every Clarabel tolerance (gap absolute and relative, feasibility) at `tol`.
fn with_tolerance(tol: f64) -> SocpSettings {
    SocpSettings {
        tol_gap_abs: tol,
        tol_gap_rel: tol,
        tol_feas: tol,
        ..SocpSettings::default()
    }
}

/// Free-space requirements over every speed ratio of `brackets_closed_form_over_grid`:
/// rotations short and long, both senses, (ratio, θ₀, θ₁, sense) in radians.
fn certificate_cases() -> Vec<(f64, f64, f64, Sense)> {
    let mut cases = Vec::new();
    for &ratio in &[0.05, 0.3, 0.6, 0.8, 0.9, 0.99] {
        for &(t0, t1) in &[(7.0, 90.0), (-353.0, 300.0), (97.0, -30.0), (187.0, 60.0)] {
            for sense in [Sense::Positive, Sense::Negative] {
                cases.push((ratio, deg(t0), deg(t1), sense));
            }
        }
    }
    cases
}

/// The window of `windows_force_a_wait`: headings in [60°, 90°] free only after t = 4.
fn wait_window(phi: f64) -> TimeWindow {
    let d = crate::plane::wrap_2pi(phi).to_degrees();
    if (60.0..=90.0).contains(&d) {
        TimeWindow {
            earliest: 4.0,
            latest: f64::INFINITY,
        }
    } else {
        TimeWindow::ALWAYS
    }
}

/// A target running along +y at Vt, the rod from `t0` to `t1` in `sense`.
fn straight_problem<'a>(
    k: &Kinematics,
    t0: f64,
    t1: f64,
    sense: Sense,
    windows: Option<WindowFn<'a>>,
) -> RotationProblem<'a> {
    RotationProblem {
        kinematics: *k,
        path: TargetPath::straight(Vec2::zeros(), FRAC_PI_2, k.vt()).unwrap(),
        phi_start: t0,
        goal: Goal::Angle(t1),
        sense: sense.into(),
        windows,
    }
}

/// With every Clarabel tolerance loosened from 1e-8 to 1e-3 the bracket is wider but still
/// holds the closed form: the lower bound comes from the dual certificate, not from the
/// solver's optimality, and the upper schedule is repaired and verified. With time windows
/// (no closed form) the loose bracket overlaps the tight one.
#[test]
fn loose_tolerances_keep_the_bracket_certified() {
    let loose = with_tolerance(1e-3);
    let mut worst: f64 = 0.0;
    for (ratio, t0, t1, sense) in certificate_cases() {
        let k = Kinematics::new(ratio, 1.0, 1.3).unwrap();
        let exact = k.in_sense(t0, Goal::Angle(t1), sense).time;
        let b = bracket(free_space(&k, t0, Goal::Angle(t1), sense.into(), &loose).unwrap());
        let (lo, up) = (b.lower.time, b.upper.time);
        let tag = format!("ratio {ratio} {t0}->{t1} {sense}");
        assert!(
            lo <= exact * (1.0 + 1e-12),
            "{tag}: lower {lo} > exact {exact}"
        );
        assert!(
            up >= exact * (1.0 - 1e-12),
            "{tag}: upper {up} < exact {exact}"
        );
        // Still a useful bound (measured: within 1.3e-2 of the exact time).
        worst = worst.max((exact - lo) / exact);
        assert!(
            lo >= exact * (1.0 - 2e-2),
            "{tag}: lower {lo} far below {exact}"
        );
    }
    eprintln!("worst relative shortfall of the lower bound at tolerance 1e-3: {worst:e}");
    let k = Kinematics::new(0.5, 1.0, 1.0).unwrap();
    let problem = straight_problem(&k, 0.0, deg(150.0), Sense::Positive, Some(&wait_window));
    let tight = bracket(solve_with(&problem, &SocpSettings::default()).unwrap());
    let b = bracket(solve_with(&problem, &loose).unwrap());
    assert!(
        b.lower.time <= tight.upper.time && tight.lower.time <= b.upper.time,
        "loose [{}, {}] vs tight [{}, {}]",
        b.lower.time,
        b.upper.time,
        tight.lower.time,
        tight.upper.time
    );
}

/// The reported lower bound is the dual certificate, not the solver's primal objective: a
/// second computation rebuilds the lower-bound programme of the same requirement, takes
/// Clarabel's dual z and evaluates the certificate −bᵀz / (1 + Σ max(−rⱼ, 0)) itself; the
/// bracket's lower time must be that number, while the primal τ_N of the same solve differs
/// from it (by the duality gap: visibly at loose tolerances, 1e-3, where the primal may sit
/// above the programme's minimum and is certified by nothing). In free space (Vo = Lss = 1,
/// so no rescaling) and with time windows.
#[test]
fn the_reported_lower_bound_is_the_certificate_not_the_primal() {
    let (mut differ, mut cases) = (0, 0);
    for settings in [SocpSettings::default(), with_tolerance(1e-3)] {
        for (ratio, t0, t1, sense) in certificate_cases() {
            let k = Kinematics::new(ratio, 1.0, 1.0).unwrap();
            let problem = straight_problem(&k, t0, t1, sense, None);
            let b = bracket(solve_with(&problem, &settings).unwrap());
            let g = grid(&problem, sense, &settings).unwrap();
            let (prog, solved, times) =
                lower_program(&problem, &g, &vec![0; g.n + 1], &settings).unwrap();
            let Solved::Optimal { z, .. } = solved else {
                panic!("the relaxation is feasible");
            };
            let certificate = prog.certified_lower_bound(&z);
            let primal = *times.last().unwrap();
            let tag = format!("ratio {ratio} {t0}->{t1} {sense}");
            assert_eq!(b.lower.time, certificate, "{tag}: primal τ_N {primal}");
            cases += 1;
            differ += usize::from(primal != certificate);
        }
    }
    assert_eq!(
        differ, cases,
        "the primal and the certificate differ in every case"
    );
}

/// A small deterministic generator (SplitMix64), uniform in [−1, 1).
fn splitmix(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}

/// The lower-bound programme of `problem` in `sense` (a straight path: one segment),
/// solved at the default settings, with Clarabel's dual z.
fn lower_with_dual(problem: &RotationProblem, sense: Sense) -> (Program, Vec<f64>) {
    let settings = SocpSettings::default();
    let g = grid(problem, sense, &settings).unwrap();
    let assign = vec![0; g.n + 1];
    let (prog, solved, _) = lower_program(problem, &g, &assign, &settings).unwrap();
    match solved {
        Solved::Optimal { z, .. } => (prog, z),
        Solved::Infeasible => panic!("the relaxation is feasible"),
    }
}

/// Any dual vector certifies a lower bound: z is projected onto the dual cone and the bound
/// −bᵀz / (1 + Σ max(−rⱼ, 0)) corrected for the reduced cost r = Aᵀz + q it leaves. So
/// Clarabel's dual with noise of every size (relative 1e-6 to 1), scaled up or down, or
/// with its sign flipped, never certifies more than the true minimum — the closed form in
/// free space, the verified schedule's time with windows — while the unperturbed dual is
/// tight.
#[test]
fn perturbed_duals_still_certify_a_lower_bound() {
    let mut seed = 16u64;
    let mut check = |prog: &Program, z: &[f64], truth: f64, tag: &str| {
        let base = prog.certified_lower_bound(z);
        assert!(
            base <= truth * (1.0 + 1e-12) && base >= truth * (1.0 - 1e-3),
            "{tag}: unperturbed {base} vs {truth}"
        );
        for scale in [1e-6, 1e-3, 1e-1, 1.0] {
            for _ in 0..4 {
                let zp: Vec<f64> = z
                    .iter()
                    .map(|&zi| zi + scale * splitmix(&mut seed) * (zi.abs() + 1.0))
                    .collect();
                let lb = prog.certified_lower_bound(&zp);
                assert!(
                    lb <= truth * (1.0 + 1e-12),
                    "{tag}: noise {scale}: {lb} > {truth}"
                );
            }
            for f in [1.0 + scale, 1.0 - scale, -1.0] {
                let zp: Vec<f64> = z.iter().map(|&zi| zi * f).collect();
                let lb = prog.certified_lower_bound(&zp);
                assert!(
                    lb <= truth * (1.0 + 1e-12),
                    "{tag}: factor {f}: {lb} > {truth}"
                );
            }
        }
    };
    for (ratio, t0, t1, sense) in certificate_cases().into_iter().step_by(3) {
        let k = Kinematics::new(ratio, 1.0, 1.3).unwrap();
        let exact = k.in_sense(t0, Goal::Angle(t1), sense).time;
        let (prog, z) = lower_with_dual(&straight_problem(&k, t0, t1, sense, None), sense);
        check(
            &prog,
            &z,
            exact,
            &format!("ratio {ratio} {t0}->{t1} {sense}"),
        );
    }
    // With windows the variables are the node times, not the steps.
    let k = Kinematics::new(0.5, 1.0, 1.0).unwrap();
    let problem = straight_problem(&k, 0.0, deg(150.0), Sense::Positive, Some(&wait_window));
    let upper = bracket(solve_with(&problem, &SocpSettings::default()).unwrap())
        .upper
        .time;
    let (prog, z) = lower_with_dual(&problem, Sense::Positive);
    check(&prog, &z, upper, "windows");
}

/// A dual outside the cone is projected before it certifies anything. Two hand-made
/// programmes whose minimum is known: min x s.t. x ≥ 1 and x ≥ −5 (minimum 1), where the
/// unprojected z = (1, −1) on the two non-negative rows would give −bᵀz = 6 with r = 0; and
/// min t s.t. x = 3, ‖(x, 0)‖ ≤ t (minimum 3), where z = (−2 | 1, −2, 0) outside the
/// second-order cone would give 6 with r = 0. Projected, both certify exactly the minimum.
#[test]
fn duals_outside_the_cone_are_projected() {
    let mut p = Program::new(1);
    p.set_objective(0, 1.0);
    p.at_least(&[(0, 1.0)], 1.0);
    p.at_least(&[(0, 1.0)], -5.0);
    let lb = p.certified_lower_bound(&[1.0, -1.0]);
    assert!((lb - 1.0).abs() <= 1e-12, "non-negative cone: {lb}");
    let mut p = Program::new(2);
    p.set_objective(0, 1.0);
    p.equal(&[(1, 1.0)], 3.0);
    p.cone([(&[(0, 1.0)], 0.0), (&[(1, 1.0)], 0.0), (&[], 0.0)]);
    let lb = p.certified_lower_bound(&[-2.0, 1.0, -2.0, 0.0]);
    assert!(
        (3.0 * (1.0 - 1e-12)..=3.0 * (1.0 + 1e-12)).contains(&lb),
        "second-order cone: {lb}"
    );
}
