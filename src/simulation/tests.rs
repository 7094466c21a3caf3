use std::f64::consts::FRAC_PI_2;

use super::*;
use crate::decomposition::{assess_with, ConditionSettings};
use crate::geometry::RodConfig;
use crate::path::TargetPath;
use crate::plane::{unit, unit_perp, Vec2};
use crate::problem::{fixture as load, Problem};
use crate::strategy::MotionKind;

/// The invariants every run must keep: observer speed ≤ Vo (1e-9 relative), distance error
/// ≤ 1e-9·Lss, rod free at every step; as reported, and re-derived from the trajectory
/// ([`rederive`]).
fn assert_invariants(p: &Problem, run: &PolicyRun, what: &str) {
    let k = &p.kinematics;
    assert!(
        run.max_observer_speed <= k.vo() * (1.0 + 1e-9),
        "{what}: speed {} > Vo {}",
        run.max_observer_speed,
        k.vo()
    );
    assert!(
        run.summary.max_distance_error <= 1e-9 * k.lss(),
        "{what}: distance error {}",
        run.summary.max_distance_error
    );
    assert!(run.summary.rod_free, "{what}: the rod left the free space");
    rederive(p, run, what);
    // The recorded trajectory agrees: the chord speed of the observer is below Vo and the
    // recorded rods are free.
    for w in run.trajectory.windows(2) {
        let dt = w[1].t - w[0].t;
        if dt > 0.0 {
            let chord = (w[1].observer - w[0].observer).norm() / dt;
            assert!(
                chord <= k.vo() * (1.0 + 1e-9),
                "{what}: chord speed {chord} at t = {}",
                w[0].t
            );
        }
        assert!(
            p.environment.is_free(w[0].target, w[0].phi),
            "{what}: rod not free at t = {}",
            w[0].t
        );
    }
}

/// The run re-derived from its recorded trajectory (every step recorded, a uniform clock),
/// independently of the policy's speed bound, of `max_speed_over_step` and of
/// the simulator's bookkeeping of the observer:
///
/// * the policy's reported rates, integrated: φ(t + dt) = φ(t) + ω·dt and
///   T(t + dt) = T(t) + v·dt with the rate ω and the target velocity v recorded for each
///   step, against the next recorded φ and T (the motion made is the motion reported);
/// * the target's speed |v| ≤ Vt;
/// * the observer's velocity v + Lss·ω·u⊥(φ + ω s), the rod turning during the step,
///   sampled at 65 instants s ∈ [0, dt] of every step made: at most Vo (1e-9 relative), and
///   its largest sample within 1e-6·Vo of the run's reported maximum;
/// * the observer's position integrated from T(0) + Lss·u(φ(0)) by 3-point Gauss–Legendre
///   quadrature of that velocity (error O((ω dt)⁶) per step): equal to the recorded O to
///   1e-9·Lss, and |O − T| = Lss to 1e-9·Lss.
///
/// Returns the largest sampled speed.
fn rederive(p: &Problem, run: &PolicyRun, what: &str) -> f64 {
    let k = &p.kinematics;
    let (vt, vo, lss) = (k.vt(), k.vo(), k.lss());
    let tr = &run.trajectory;
    assert_eq!(
        tr.len(),
        run.steps + 1,
        "{what}: every step recorded, and the last state"
    );
    let dt = if tr.len() > 1 { tr[1].t - tr[0].t } else { 0.0 };
    let speed = |v: Vec2, w: f64, psi: f64| (v + unit_perp(psi) * (lss * w)).norm();
    // Gauss–Legendre nodes on [0, 1] and weights.
    let r = 0.5 * (0.6f64).sqrt();
    let gauss = [
        (0.5 - r, 5.0 / 18.0),
        (0.5, 8.0 / 18.0),
        (0.5 + r, 5.0 / 18.0),
    ];
    let mut observer = tr[0].target + unit(tr[0].phi) * lss;
    let mut worst: f64 = 0.0;
    for (i, w) in tr.windows(2).enumerate() {
        let (a, b) = (&w[0], &w[1]);
        let (v, omega) = (a.detail.target_velocity, a.detail.rate);
        let ctx = format!("{what}: step {i} at t = {}", a.t);
        assert!((b.t - a.t - dt).abs() <= 1e-9 * dt, "{ctx}: steps of dt");
        assert!(
            v.norm() <= vt * (1.0 + 1e-9),
            "{ctx}: target speed {}",
            v.norm()
        );
        assert!(
            (a.target + v * dt - b.target).norm() <= 1e-12 * (1.0 + a.target.norm()),
            "{ctx}: the target did not move at its recorded velocity"
        );
        assert!(
            (a.phi + omega * dt - b.phi).abs() <= 1e-12 * (1.0 + a.phi.abs()),
            "{ctx}: the rod did not turn at the reported rate {omega}"
        );
        for j in 0..=64 {
            let s = speed(v, omega, a.phi + omega * dt * j as f64 / 64.0);
            assert!(
                s <= vo * (1.0 + 1e-9),
                "{ctx}: observer speed {s} > Vo {vo}"
            );
            worst = worst.max(s);
        }
        for (x, wt) in gauss {
            observer += (v + unit_perp(a.phi + omega * dt * x) * (lss * omega)) * (wt * dt);
        }
        assert!(
            (observer - b.observer).norm() <= 1e-9 * lss,
            "{ctx}: integrated observer {observer:?} vs recorded {:?}",
            b.observer
        );
        assert!(
            ((observer - b.target).norm() - lss).abs() <= 1e-9 * lss,
            "{ctx}: |O − T| = {}",
            (observer - b.target).norm()
        );
    }
    if run.steps > 0 {
        assert!(
            (worst - run.max_observer_speed).abs() <= 1e-6 * vo,
            "{what}: sampled speed {worst} vs reported {}",
            run.max_observer_speed
        );
    }
    worst
}

fn settings(dt: f64, duration: f64) -> SimulationSettings {
    SimulationSettings {
        dt,
        duration,
        ..SimulationSettings::default()
    }
}

#[test]
fn any_scripted_path_in_the_open_plane_is_maintained() {
    let p = Problem::from_toml(
        "name = \"open\"\nvt = 1.0\nvo = 1.5\nlss = 1.0\n",
        "open.toml",
    )
    .unwrap();
    let policy = p.policy().unwrap();
    let mut seed = 11u64;
    let mut rnd = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    for case in 0..12 {
        let pts: Vec<Vec2> = (0..6)
            .map(|_| Vec2::new(8.0 * rnd() - 4.0, 8.0 * rnd() - 4.0))
            .collect();
        let speed = 0.2 + 0.8 * rnd();
        let path = TargetPath::polyline(&pts, speed).unwrap();
        let start = RodConfig::new(pts[0], std::f64::consts::TAU * rnd());
        let run = simulate(
            &policy,
            &TargetModel::Path(path),
            start,
            &settings(2e-3, 15.0),
        )
        .unwrap();
        assert_eq!(run.outcome, Outcome::Maintained, "case {case}");
        assert_invariants(&p, &run, &format!("open plane case {case}"));
    }
}

#[test]
fn the_open_rooms_scripted_path_is_maintained() {
    let p = load("open-room");
    let policy = p.policy().unwrap();
    let named = &p.target_paths[0];
    let init = p.initial.unwrap();
    let start = RodConfig::new(named.vertices[0], init.rod_angle.unwrap());
    let run = simulate(
        &policy,
        &TargetModel::Path(named.path.clone()),
        start,
        &settings(1e-3, 20.0),
    )
    .unwrap();
    assert_eq!(run.outcome, Outcome::Maintained);
    assert_invariants(&p, &run, "open-room");
    // The path leaves the room past its walls' ends: the observer had to act.
    assert!(
        run.count(MotionKind::Rotational)
            + run.count(MotionKind::PivotVertex)
            + run.count(MotionKind::SlideEdge)
            > 0
    );
}

#[test]
fn the_straight_adversary_escapes_in_the_rectangle() {
    let p = load("rectangle");
    let policy = p.policy().unwrap();
    let init = p.initial.unwrap();
    let start = RodConfig::new(init.target, init.rod_angle.unwrap());
    for model in [TargetModel::Straight, TargetModel::Greedy] {
        let run = simulate(&policy, &model, start, &settings(1e-3, 20.0)).unwrap();
        let what = format!("rectangle {}", model.name());
        assert!(
            matches!(
                run.outcome,
                Outcome::Escaped {
                    reason: EscapeReason::Speed,
                    ..
                }
            ),
            "{what}: {:?}",
            run.outcome
        );
        assert_invariants(&p, &run, &what);
        assert_speed_escape_is_forced(&p, &run, &what);
    }
}

/// The convex corner (4, 0) of the square obstacle, approached straight from the lower right
/// (heading 135°) with the rod up (90°): it must turn into the safe arc [270°, 360°].
fn corner_start(d: f64) -> RodConfig {
    let h = 135f64.to_radians();
    RodConfig::new(Vec2::new(4.0, 0.0) - unit(h) * d, FRAC_PI_2)
}

#[test]
fn convex_corner_crossover_lies_in_the_engines_bracket() {
    let p = load("convex-corner");
    let policy = p.policy().unwrap();
    let dt = 1e-3;
    // The engine's escape distance for this approach, with its SOCP bracket.
    let a = assess_with(
        &p.kinematics,
        policy.escape_points(),
        corner_start(2.0),
        &ConditionSettings::default(),
    )
    .unwrap();
    let corner = a
        .statuses
        .iter()
        .find(|s| (s.nearest - Vec2::new(4.0, 0.0)).norm() < 1e-9)
        .expect("the corner is an escape point");
    let e = corner.escape.as_ref().expect("it has a safe arc");
    let (lower, upper) = (e.socp_lower.unwrap(), e.socp_upper.unwrap());
    assert!(lower <= e.exact.distance && e.exact.distance <= upper);
    let outcome = |d: f64| {
        let run = simulate(
            &policy,
            &TargetModel::Straight,
            corner_start(d),
            &settings(dt, d + 1.5),
        )
        .unwrap();
        assert_invariants(&p, &run, &format!("corner from {d}"));
        // An escape is the target's win, forced by the geometry (not the policy failing).
        if let Outcome::Escaped { reason, .. } = run.outcome {
            assert_eq!(reason, EscapeReason::Speed, "corner from {d}");
            assert_speed_escape_is_forced(&p, &run, &format!("corner from {d}"));
        }
        run.escaped()
    };
    // Held from beyond the escape distance, lost from well inside the lower bound.
    assert!(!outcome(upper + 0.1), "held beyond L");
    assert!(outcome(0.5 * lower), "lost inside L");
    // Bisection on the start distance.
    let (mut lo, mut hi) = (0.5 * lower, upper + 0.1);
    while hi - lo > 0.2 * dt {
        let mid = 0.5 * (lo + hi);
        if outcome(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    // The crossover is the engine's escape distance up to the simulation's resolution: the
    // target reaches the corner to within one step, the rate is bounded over whole steps and
    // compliant motion absorbs the last fraction of a step (measured: 4.8 steps short at
    // dt = 1e-3, 3.6 at 2e-4). Tolerance: 10 steps of the target.
    let tol = 10.0 * p.kinematics.vt() * dt;
    let crossover = 0.5 * (lo + hi);
    assert!(
        crossover >= lower - tol && crossover <= upper + tol,
        "crossover {crossover} outside [{lower}, {upper}] ± {tol}"
    );
}

/// The crossover with walls that matter: the convex corner (4, 0) approached straight from
/// below (h = 60°) with the rod up (90°), turning in the negative sense into the safe arc
/// [270°, 360°] (through 0°, the arc's end). In free space the rod turns within 0.82; here
/// the rod's tip must clear the square's floor while it turns, so L_obs ≈ 1.35 (65 % more;
/// the same sense; the start itself is free down to 1.15). The seed policy with the obstacle
/// trigger holds the straight target from just beyond L_obs's upper bound and loses it from
/// just inside the lower bound; with the free trigger it loses from beyond L_obs too (it
/// waits for the free-space distance), which is what the walls change.
#[test]
fn obstacle_trigger_crossover_with_walls_that_matter() {
    use crate::obstacle::{ObstacleSettings, Scene};
    let p = load("convex-corner");
    let free_policy = p.policy().unwrap();
    let policy = p.policy().unwrap().with_obstacle_trigger().unwrap();
    let (h, phi) = (60f64.to_radians(), FRAC_PI_2);
    let e = policy
        .escape_points()
        .iter()
        .find(|e| (e.position - Vec2::new(4.0, 0.0)).norm() < 1e-9)
        .expect("the corner (4, 0) is an escape point");
    let scene = Scene::new(&p.environment, &p.kinematics).unwrap();
    let out = scene
        .bracket(
            e.position,
            h,
            phi,
            &e.safe_arcs,
            &ObstacleSettings::default(),
        )
        .unwrap();
    let (lower, upper) = (out.lower().unwrap(), out.upper().unwrap());
    let free = crate::decomposition::fastest_rotation(&p.kinematics, phi, h, &e.safe_arcs)
        .unwrap()
        .1
        .distance;
    assert!(
        lower > 1.01 * free,
        "the walls matter: {free} vs [{lower}, {upper}]"
    );
    let dt = 1e-3;
    let escaped = |policy: &crate::strategy::Policy<'_>, d: f64| {
        let start = RodConfig::new(e.position - unit(h) * d, phi);
        let run = simulate(
            policy,
            &TargetModel::Straight,
            start,
            &settings(dt, d + 1.5),
        )
        .unwrap();
        assert_invariants(&p, &run, &format!("corner (4, 0) from {d}"));
        run.escaped()
    };
    let margin = 20.0 * p.kinematics.vt() * dt;
    assert!(
        !escaped(&policy, upper + margin),
        "held beyond L_obs ({upper})"
    );
    assert!(
        escaped(&policy, lower - margin),
        "lost inside L_obs ({lower})"
    );
    assert!(
        escaped(&free_policy, upper + margin),
        "the free trigger starts too late"
    );
}

#[test]
fn greedy_never_does_worse_than_straight() {
    for (name, starts) in [
        (
            "convex-corner",
            (0..8)
                .map(|i| corner_start(0.1 + 0.12 * i as f64))
                .collect::<Vec<_>>(),
        ),
        (
            "rectangle",
            vec![
                RodConfig::new(Vec2::new(2.5, 0.8), 0.0),
                RodConfig::new(Vec2::new(1.5, 0.8), 3.0),
            ],
        ),
    ] {
        let p = load(name);
        let policy = p.policy().unwrap();
        for (i, &start) in starts.iter().enumerate() {
            let s = settings(1e-3, 4.0);
            let straight = simulate(&policy, &TargetModel::Straight, start, &s).unwrap();
            let greedy = simulate(&policy, &TargetModel::Greedy, start, &s).unwrap();
            if straight.escaped() {
                assert!(
                    greedy.escaped(),
                    "{name} start {i}: straight escapes, greedy does not"
                );
            }
            assert_invariants(&p, &greedy, &format!("{name} greedy {i}"));
        }
    }
}

/// The largest rod rate in `sense` (sign ±1) for which the observer's speed, sampled at 65
/// instants of a step of `dt` while the rod turns, stays ≤ Vo: by bisection on that dense
/// sampling (independent of `step_rate` and `max_speed_over_step`).
fn sampled_reach(p: &Problem, v: Vec2, phi: f64, sign: f64, dt: f64) -> f64 {
    let (vo, lss) = (p.kinematics.vo(), p.kinematics.lss());
    let ok = |w: f64| {
        (0..=64).all(|j| {
            let psi = phi + sign * w * dt * j as f64 / 64.0;
            (v + unit_perp(psi) * (lss * sign * w)).norm() <= vo
        })
    };
    let (mut lo, mut hi) = (0.0, (vo + v.norm()) / lss * 1.01);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if ok(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    hi
}

/// An escape for reason `speed` that the geometry forces: at the refused step (the run's
/// last sample, with the target's velocity for it), no rod angle the observer can reach in
/// one step within Vo (a slightly generous [`sampled_reach`]) is free at the target's next
/// position (checked at 2,001 angles). A `speed` escape with a free angle in reach would be
/// the policy's failure, not the target's win.
fn assert_speed_escape_is_forced(p: &Problem, run: &PolicyRun, what: &str) {
    let last = run.trajectory.last().expect("the refused step is recorded");
    let dt = run.trajectory[1].t - run.trajectory[0].t;
    let v = last.detail.target_velocity;
    let next = last.target + v * dt;
    let (phi, slack) = (last.phi, 1e-9);
    let lo = phi - sampled_reach(p, v, phi, -1.0, dt) * dt - slack;
    let hi = phi + sampled_reach(p, v, phi, 1.0, dt) * dt + slack;
    for j in 0..=2000 {
        let a = lo + (hi - lo) * j as f64 / 2000.0;
        assert!(
            !p.environment.is_free(next, a),
            "{what}: `speed` escape at t = {} with the free angle {a} in reach",
            last.t
        );
    }
}

/// Every problem file from its start (`[initial]`, else the default start) under the
/// straight, greedy and random targets for 3 s, every run within the invariants, and the
/// outcomes derived:
///
/// * **No strategy** (the decomposition's decision, the start in an eliminated cell: the
///   rectangle, seed Fig. 6): the straight and greedy targets escape, and the escape is
///   forced (reason `speed`, re-derived: no free rod angle in the observer's reach).
/// * **A strategy may exist** and the start is in a surviving cell with a positive margin
///   (the target farther from every escape point than its escape distance): the straight
///   target, the seed's own model, is held (the seed's claim, whose crossover distance
///   `convex_corner_crossover_lies_in_the_engines_bracket` checks against the engine).
///   Except on `nonconvex-corner.toml`: there every target escapes (reason `speed`, at
///   2.3–2.6 s), a known failure of the seed's policy, the point of this exception — the
///   rod, reactive, runs head-on into a wall whose free arc's end then moves faster than
///   Vo allows (docs/simulate.md, "A head-on wall beats the seed's policy"); it is asserted
///   so that a fix shows up here. The greedy target escapes exactly when the straight one
///   does, and the random walk (seed 3) escapes only where the same head-on wall is known
///   to beat the policy (nonconvex-corner, pillar), for reason `speed`.
#[test]
fn every_problem_simulates_under_every_adversary() {
    use crate::decomposition::Decision;
    let dir = format!("{}/problems", env!("CARGO_MANIFEST_DIR"));
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 6);
    let mut no_strategy = 0;
    for f in files {
        let name = f.file_stem().unwrap().to_str().unwrap().to_string();
        let p = Problem::load(&f).unwrap();
        let policy = p.policy().unwrap();
        let start = match p.initial {
            Some(i) if i.rod_angle.is_some() => RodConfig::new(i.target, i.rod_angle.unwrap()),
            _ => default_start(&p.environment).expect("a start"),
        };
        let d = policy.decomposition();
        let cell = d
            .cell_of(&p.environment, start.target, start.phi)
            .expect("a cell");
        let lost = matches!(d.decision, Decision::NoStrategy { .. });
        assert_eq!(lost, !d.cells[cell].alive, "{name}: start cell vs decision");
        let head_on_wall = name == "nonconvex-corner";
        let mut escaped = Vec::new();
        for model in [
            TargetModel::Straight,
            TargetModel::Greedy,
            TargetModel::RandomWalk { seed: 3 },
        ] {
            let what = format!("{name} {}", model.name());
            let run = simulate(&policy, &model, start, &settings(2e-3, 3.0)).unwrap();
            assert_invariants(&p, &run, &what);
            if let Outcome::Escaped { reason, .. } = run.outcome {
                assert_eq!(reason, EscapeReason::Speed, "{what}");
                if lost {
                    assert_speed_escape_is_forced(&p, &run, &what);
                }
            }
            escaped.push(run.escaped());
        }
        let ctx = format!("{name}: escaped (straight, greedy, random) {escaped:?}");
        if lost {
            no_strategy += 1;
            assert!(escaped[0] && escaped[1], "{ctx}");
        } else {
            assert!(
                policy.margin(start) > 0.0,
                "{ctx}: start inside an escape distance"
            );
            assert_eq!(escaped[0], head_on_wall, "{ctx}");
            assert_eq!(escaped[1], escaped[0], "{ctx}");
            let random_known = head_on_wall || name == "pillar";
            assert_eq!(escaped[2], random_known, "{ctx}");
        }
    }
    assert_eq!(no_strategy, 1, "the rectangle");
}

#[test]
fn random_runs_are_reproducible() {
    let p = load("pillar");
    let policy = p.policy().unwrap();
    let start = default_start(&p.environment).unwrap();
    let s = settings(2e-3, 4.0);
    let a = simulate(&policy, &TargetModel::RandomWalk { seed: 42 }, start, &s).unwrap();
    let b = simulate(&policy, &TargetModel::RandomWalk { seed: 42 }, start, &s).unwrap();
    let c = simulate(&policy, &TargetModel::RandomWalk { seed: 43 }, start, &s).unwrap();
    assert_eq!(a, b);
    assert_ne!(a.trajectory, c.trajectory);
}

#[test]
fn pivoting_on_a_vertex_follows_the_seeds_formula() {
    // The rod from (3.5, −0.5) grazing the corner (4, 0) (l = √0.5) at 45°, target moving
    // left: the reactive motion would cut the rod on the corner, so it pivots there. Seed
    // §V-C: the observer keeps the target's velocity along the rod, and (Lss − l)/l times the
    // perpendicular part, reversed.
    let p = load("convex-corner");
    let policy = p.policy().unwrap();
    let phi = 45f64.to_radians();
    let t = Vec2::new(3.5, -0.5);
    let v = Vec2::new(-0.6, 0.0);
    let dt = 1e-4;
    let d = policy.decide(RodConfig::new(t, phi), v, dt).unwrap();
    assert_eq!(d.motion, MotionKind::PivotVertex, "{}", d.why);
    let l = 0.5f64.sqrt();
    let u = unit(phi);
    let n = unit_perp(phi);
    let expected = u * v.dot(&u) - n * ((p.kinematics.lss() - l) / l * v.dot(&n));
    assert!(
        (d.observer_velocity - expected).norm() < 1e-3,
        "{:?} vs {expected:?}",
        d.observer_velocity
    );
    // And the next rod still passes through the corner.
    let next = d.next.unwrap();
    let to_corner = Vec2::new(4.0, 0.0) - next.target;
    assert!((to_corner.y.atan2(to_corner.x) - next.phi).abs() < 1e-9);
}

/// The random models watch no observer: the differential drive's random-hold target runs
/// against the holonomic policy too (redrawn on the first step at or after each `hold`,
/// since the uniform clock does not end steps early), within the invariants and
/// reproducibly; the models that watch a differential drive are refused.
#[test]
fn target_models_run_against_the_observers_they_watch() {
    let p = load("pillar");
    let policy = p.policy().unwrap();
    let start = default_start(&p.environment).unwrap();
    let s = settings(2e-3, 3.0);
    let hold = TargetModel::RandomHold {
        seed: 5,
        hold: 0.25,
    };
    let a = simulate(&policy, &hold, start, &s).unwrap();
    assert_invariants(&p, &a, "random hold");
    assert_eq!(a, simulate(&policy, &hold, start, &s).unwrap());
    let bad = TargetModel::RandomHold { seed: 5, hold: 0.0 };
    assert!(simulate(&policy, &bad, start, &s).is_err());
    let e = simulate(&policy, &TargetModel::Antagonistic, start, &s).unwrap_err();
    let e = e.to_string();
    assert!(
        e.starts_with("target must be a model for the holonomic observer"),
        "{e}"
    );
}

/// The time to loss gives the kernel adversary a gradient outside the kernel, where V is 0:
/// in the rectangle (no strategy; a coarse kernel, every state lost), from 8 lost starts
/// spread over the lattice, the kernel adversary escapes within 5 s against the kernel
/// policy from at least 6, and from at least 3 of those from which it does not escape with
/// the time to loss dropped (the adversary before it: all candidates tie at V = 0 and it
/// falls back to the straight run). Measured when written: 7 of 8 against 2 of 8 (the last
/// escape at t = 4.2 s).
#[test]
fn the_kernel_adversary_descends_the_time_to_loss() {
    use crate::game::{surveillance, SurveillanceSettings};
    use crate::strategy::{KernelPolicy, KernelPolicySettings};
    use rayon::prelude::*;
    let p = load("rectangle");
    let policy = p.policy().unwrap();
    let coarse = SurveillanceSettings {
        cell: Some(0.25),
        angles: 48,
        ..SurveillanceSettings::default()
    };
    let kernel = surveillance(&p.environment, p.kinematics, &coarse, None).unwrap();
    assert_eq!(kernel.kept_fraction(), 0.0);
    let flat = kernel.without_time_to_loss();
    let starts: Vec<_> = kernel.lost_starts(16).into_iter().step_by(2).collect();
    assert_eq!(starts.len(), 8);
    let wins = |k| -> Vec<bool> {
        let kp = KernelPolicy::new(&p.environment, k, KernelPolicySettings::default()).unwrap();
        starts
            .par_iter()
            .map(|s| {
                let run = simulate_with(
                    &policy,
                    Some(&kp),
                    Driver::Kernel,
                    &TargetModel::Kernel,
                    s.config,
                    &settings(1e-3, 5.0),
                )
                .unwrap();
                assert_invariants(&p, &run, "kernel adversary");
                run.escaped()
            })
            .collect()
    };
    let (new, old) = (wins(&kernel), wins(&flat));
    let count = |w: &[bool]| w.iter().filter(|&&x| x).count();
    let gained = new.iter().zip(&old).filter(|&(&n, &o)| n && !o).count();
    let ctx = format!("new {new:?}, old {old:?}");
    assert!(count(&new) >= 6, "{ctx}");
    assert!(gained >= 3, "{ctx}");
}

/// The room of the stop-22 property failure (docs/robustness.md), where the seed policy's
/// obstacle trigger took 6.6 s of CPU for a 72-step run.
fn stop22_room() -> Problem {
    Problem::from_toml(
        r#"name = "room"
vt = 0.6214473508792966
vo = 1.0
lss = 0.851816119007933
[boundary]
vertices = [[1.3004208667418107, -0.270560917032035], [0.527687621774054, 1.0023736383462203], [-0.527756643208989, 1.202961883001009], [-1.3937457812286376, -0.14552493479355322], [-0.8681602544437573, -1.0394632141744211], [0.7838387124919112, -1.249869835154356]]
[[obstacles]]
vertices = [[-0.14622038424641812, -0.1855469048531604], [-0.1613705821042197, -0.07709597752646344], [-0.2691952118427306, -0.057991492322614746], [-0.3206842999877014, -0.15463519845576376], [-0.2446816767725218, -0.2334687788486552]]
"#,
        "room.toml",
    )
    .unwrap()
}

/// The trigger in that room computed 442 L_obs brackets (N = 64) for the run, 290 of them
/// for cells whose rod angle already lies on the point's safe arc with the rod free at the
/// point, where L_obs = 0 exactly (`Scene::on_safe_arc`). A count of the brackets, not a
/// time.
#[test]
fn the_obstacle_trigger_skips_rods_already_on_a_safe_arc() {
    let p = stop22_room();
    let policy = p.policy().unwrap().with_obstacle_trigger().unwrap();
    let start = resolve_start(&p.environment, p.initial, None, None, None).unwrap();
    let run = simulate(
        &policy,
        &TargetModel::Straight,
        start,
        &SimulationSettings::default(),
    )
    .unwrap();
    let n = policy.obstacle_trigger().unwrap().work().brackets;
    eprintln!("brackets {n} steps {}", run.steps);
    assert_eq!(run.steps, 72, "the run of the failure");
    assert!(n <= 160, "{n} brackets");
}

/// Over its budget the trigger fires early, never late: with 8 brackets to spend, its
/// distance is at least the unbudgeted trigger's at every escape point of the stop-22 room
/// and a spread of states, +∞ where it ran out; and a whole run computes no more than 8.
#[test]
fn the_obstacle_trigger_over_its_budget_fires_early() {
    use crate::obstacle::TriggerSettings;
    let p = stop22_room();
    let full = p.policy().unwrap().with_obstacle_trigger().unwrap();
    let budget = TriggerSettings { max_brackets: 8 };
    let small = p.policy().unwrap();
    let small = small.with_obstacle_trigger_settings(budget).unwrap();
    let (tf, ts) = (
        full.obstacle_trigger().unwrap(),
        small.obstacle_trigger().unwrap(),
    );
    let conditions = ConditionSettings {
        bracket: false,
        ..ConditionSettings::default()
    };
    let (mut compared, mut fired) = (0, 0);
    for (x, y, phi) in [
        (0.3, 0.2, 0.4),
        (-0.6, 0.5, 2.0),
        (0.5, -0.7, 4.0),
        (-0.9, -0.4, 5.5),
    ] {
        let config = RodConfig::new(Vec2::new(x, y), phi);
        let a = assess_with(&p.kinematics, full.escape_points(), config, &conditions).unwrap();
        for st in &a.statuses {
            let Some(esc) = &st.escape else { continue };
            let e = &full.escape_points()[st.point];
            let (f, s) = (
                tf.distance(e, st.heading, phi, esc),
                ts.distance(e, st.heading, phi, esc),
            );
            assert!(s >= f, "point {}: budgeted {s} below {f}", st.point);
            compared += 1;
            fired += usize::from(s == f64::INFINITY);
        }
    }
    let work = ts.work();
    assert!(
        compared > 20 && fired > 0,
        "{compared} compared, {fired} fired early"
    );
    assert_eq!(work.brackets, 8);
    assert!(work.over_budget >= fired);
    let fresh = p
        .policy()
        .unwrap()
        .with_obstacle_trigger_settings(budget)
        .unwrap();
    let start = resolve_start(&p.environment, p.initial, None, None, None).unwrap();
    simulate(
        &fresh,
        &TargetModel::Straight,
        start,
        &SimulationSettings::default(),
    )
    .unwrap();
    assert!(fresh.obstacle_trigger().unwrap().work().brackets <= 8);
}
