use std::f64::consts::{FRAC_PI_2, PI};

use super::*;
use crate::geometry::PointLocation;
use crate::path::TargetPath;
use crate::simulation::{EscapeReason, Outcome};

fn free_run(
    drive: &DiffDrive,
    limits: &Limits,
    relative_deg: f64,
    motion: &TargetModel,
    duration: f64,
) -> DriveRun {
    let start = InitialState {
        target: Vec2::new(0.3, -0.2),
        rod: 0.7,
        relative: relative_deg.to_radians(),
    };
    let settings = SimSettings {
        duration,
        record_every: 100,
        ..SimSettings::default()
    };
    let plane = Environment::new(drive.lss(), None, vec![]).unwrap();
    simulate(
        drive,
        limits,
        &plane,
        &start,
        motion,
        WheelPolicy::FollowRod,
        &settings,
    )
    .unwrap()
}

/// Proposition I by simulation: whenever (8) and (9) hold at t = 0, many random target
/// velocity sequences and the antagonist never break the surveillance, and the
/// invariants hold at every step: distance error ≤ 1e-9·l, |u1| ≤ α ≤ u1*, |u2| ≤ β ≤ u2*
/// without any clamping, θ_w − φ constant.
#[test]
fn proposition_i_holds_against_random_and_antagonistic_targets() {
    let mut runs = 0;
    for (vt, lss) in [(1.0, 1.0), (0.7, 2.0), (1.5, 0.6)] {
        let drive = DiffDrive::new(vt, lss).unwrap();
        for relative_deg in [0.0, 25.0, -50.0, 70.0, 160.0, -135.0] {
            let b = drive.bounds(f64::to_radians(relative_deg)).unwrap();
            // Limits just above the bounds: Proposition I's hypotheses hold, barely.
            let limits = Limits::new(b.alpha * 1.0001, b.beta * 1.0001).unwrap();
            let mut motions: Vec<TargetModel> = (0..6)
                .map(|seed| TargetModel::RandomHold { seed, hold: 0.1 })
                .collect();
            motions.push(TargetModel::Antagonistic);
            for m in &motions {
                let run = free_run(&drive, &limits, relative_deg, m, 4.0);
                runs += 1;
                let tag = format!("vt {vt} lss {lss} δ {relative_deg}° {m:?}");
                assert!(run.summary.proposition_i.holds, "{tag}");
                assert_eq!(run.outcome, Outcome::Maintained, "{tag}");
                assert!(run.summary.max_distance_error <= 1e-9, "{tag}: {run:?}");
                assert!(run.summary.first_saturation.is_none(), "{tag}");
                assert!(
                    run.summary.max_required_u1 <= b.alpha * (1.0 + 1e-9),
                    "{tag}"
                );
                assert!(
                    run.summary.max_required_u2 <= b.beta * (1.0 + 1e-9),
                    "{tag}"
                );
                assert!(run.summary.max_relative_drift <= 1e-9, "{tag}");
                // The observer's speed is |u1|, within α; the recorded trajectory
                // (every 100th step) never moves faster than that.
                assert!(run.max_observer_speed <= b.alpha * (1.0 + 1e-9), "{tag}");
                assert_eq!(run.min_clearance, f64::INFINITY, "{tag}");
                for s in &run.trajectory {
                    assert!(((s.observer - s.target).norm() - lss).abs() <= 1e-9 * lss);
                }
                for w in run.trajectory.windows(2) {
                    let chord = (w[1].observer - w[0].observer).norm() / (w[1].t - w[0].t);
                    assert!(chord <= run.max_observer_speed * (1.0 + 1e-9), "{tag}");
                }
            }
            // The antagonist attains the larger of the two ratios exactly: the bounds
            // are tight, not merely sufficient.
            let run = free_run(
                &drive,
                &limits,
                relative_deg,
                &TargetModel::Antagonistic,
                1.0,
            );
            let tight =
                (run.summary.max_required_u1 / b.alpha).max(run.summary.max_required_u2 / b.beta);
            assert!((tight - 1.0).abs() < 1e-9, "δ {relative_deg}°: {tight}");
        }
    }
    assert!(runs > 100);
}

/// When (8) fails at t = 0, the antagonist breaks the distance at once; when only (9)
/// fails, it turns δ towards the perpendicular until (8) fails too. Random targets are
/// not required to win, only the antagonist.
#[test]
fn failing_hypotheses_lose_the_target() {
    let drive = DiffDrive::new(1.0, 1.0).unwrap();
    for relative_deg in [20.0, -40.0, 150.0] {
        let b = drive.bounds(f64::to_radians(relative_deg)).unwrap();
        for (limits, which) in [
            (
                Limits::new(b.alpha * 0.95, b.beta * 3.0).unwrap(),
                "α > u1*",
            ),
            (
                Limits::new(b.alpha * 3.0, b.beta * 0.95).unwrap(),
                "β > u2*",
            ),
        ] {
            let run = free_run(
                &drive,
                &limits,
                relative_deg,
                &TargetModel::Antagonistic,
                30.0,
            );
            assert!(!run.summary.proposition_i.holds);
            match run.outcome {
                Outcome::Escaped {
                    reason: EscapeReason::Distance,
                    time,
                } => assert!(time < 30.0),
                other => panic!("δ {relative_deg}°, {which}: {other:?}"),
            }
            assert!(run.summary.first_saturation.is_some());
            // The applied controls never exceed the limits, even while losing.
            assert!(run.max_observer_speed <= limits.u1_max && run.summary.max_u2 <= limits.u2_max);
        }
    }
}

#[test]
fn rejects_bad_input() {
    let drive = DiffDrive::new(1.0, 1.0).unwrap();
    let limits = Limits::new(2.0, 2.0).unwrap();
    let plane = Environment::new(1.0, None, vec![]).unwrap();
    let run = |relative: f64, settings: SimSettings, motion: TargetModel| {
        simulate(
            &drive,
            &limits,
            &plane,
            &InitialState {
                target: Vec2::zeros(),
                rod: 0.0,
                relative,
            },
            &motion,
            WheelPolicy::FollowRod,
            &settings,
        )
    };
    let s = SimSettings::default();
    assert!(run(FRAC_PI_2, s, TargetModel::Antagonistic).is_err());
    assert!(run(0.0, SimSettings { dt: 0.0, ..s }, TargetModel::Antagonistic).is_err());
    assert!(run(0.0, s, TargetModel::RandomHold { seed: 1, hold: 0.0 }).is_err());
    let fast = TargetPath::straight(Vec2::zeros(), 0.0, 2.0).unwrap();
    assert!(run(0.0, s, TargetModel::Path(fast)).is_err());
    // An environment built for another rod length; a path through an obstacle.
    let start = InitialState {
        target: Vec2::zeros(),
        rod: 0.0,
        relative: 0.0,
    };
    let other = Environment::new(2.0, None, vec![]).unwrap();
    let m = TargetModel::Antagonistic;
    let e = simulate(
        &drive,
        &limits,
        &other,
        &start,
        &m,
        WheelPolicy::FollowRod,
        &s,
    );
    assert!(e.unwrap_err().to_string().starts_with("lss must equal"));
    let block = vec![
        Vec2::new(2.0, -1.0),
        Vec2::new(3.0, -1.0),
        Vec2::new(3.0, 1.0),
        Vec2::new(2.0, 1.0),
    ];
    let env = Environment::new(1.0, None, vec![block]).unwrap();
    let through = TargetModel::Path(TargetPath::straight(Vec2::zeros(), 0.0, 1.0).unwrap());
    let s5 = SimSettings { duration: 5.0, ..s };
    let e = simulate(
        &drive,
        &limits,
        &env,
        &start,
        &through,
        WheelPolicy::FollowRod,
        &s5,
    );
    assert!(e
        .unwrap_err()
        .to_string()
        .starts_with("target-path must stay in the free space"));
}

/// The time step is judged against Lss/Vt, the problem's own time scale (as Lss/Vo for
/// the holonomic observer), so the rule is the same in every unit: with Lss = 1, Vt = 2
/// and in millimetres (Lss = 1000, Vt = 2000) a step of 0.5 runs and 0.6 is refused.
#[test]
fn the_time_step_is_at_most_lss_over_vt_in_any_units() {
    for mm in [1.0, 1e3] {
        let drive = DiffDrive::new(2.0 * mm, 1.0 * mm).unwrap();
        let limits = Limits::new(3.0 * mm, 3.0).unwrap();
        let plane = Environment::new(mm, None, vec![]).unwrap();
        let start = InitialState {
            target: Vec2::zeros(),
            rod: 0.0,
            relative: 0.0,
        };
        let run = |dt: f64| {
            let settings = SimSettings {
                dt,
                duration: 5.0,
                ..SimSettings::default()
            };
            let m = TargetModel::Antagonistic;
            simulate(
                &drive,
                &limits,
                &plane,
                &start,
                &m,
                WheelPolicy::FollowRod,
                &settings,
            )
        };
        assert!(run(0.5).is_ok(), "{mm}");
        let e = run(0.6).unwrap_err().to_string();
        assert!(
            e.starts_with("dt must be at most Lss/Vt = 0.5 (") && e.ends_with("(got 0.6)"),
            "{e}"
        );
    }
}

/// Distance from the point `p` to the segment [a, b].
fn point_segment(p: Vec2, a: Vec2, b: Vec2) -> f64 {
    let ab = b - a;
    let t = ((p - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0);
    (a + ab * t - p).norm()
}

/// Distance between the segments [a, b] and [c, d]: 0 when they cross, otherwise the least
/// distance from an end of one to the other.
fn segment_segment(a: Vec2, b: Vec2, c: Vec2, d: Vec2) -> f64 {
    let cross = |u: Vec2, v: Vec2| u.x * v.y - u.y * v.x;
    let (d1, d2) = (cross(b - a, c - a), cross(b - a, d - a));
    let (d3, d4) = (cross(d - c, a - c), cross(d - c, b - c));
    if d1 * d2 < 0.0 && d3 * d4 < 0.0 {
        return 0.0;
    }
    point_segment(a, c, d)
        .min(point_segment(b, c, d))
        .min(point_segment(c, a, b))
        .min(point_segment(d, a, b))
}

/// The rod's clearance computed here, independently of `geometry` (parry): the least
/// distance from the segment target → observer to any edge of the polygons.
fn clearance_by_hand(polygons: &[&[Vec2]], target: Vec2, observer: Vec2) -> f64 {
    polygons
        .iter()
        .flat_map(|p| (0..p.len()).map(move |i| (p[i], p[(i + 1) % p.len()])))
        .map(|(a, b)| segment_segment(target, observer, a, b))
        .fold(f64::INFINITY, f64::min)
}

/// Random and antagonistic targets stay in the free space, and the run's invariants
/// hold among obstacles: the rod's clearance never goes below the recorded minimum, and the
/// recorded minimum is the least clearance over the steps as computed by hand from the
/// trajectory (segment-to-edge distances, not `Environment::clearance`).
#[test]
fn adversaries_respect_obstacles() {
    let drive = DiffDrive::new(1.0, 1.0).unwrap();
    let limits = Limits::new(3.0, 3.0).unwrap();
    let room = vec![
        Vec2::new(-4.0, -4.0),
        Vec2::new(4.0, -4.0),
        Vec2::new(4.0, 4.0),
        Vec2::new(-4.0, 4.0),
    ];
    let pillar = vec![
        Vec2::new(1.5, -0.5),
        Vec2::new(2.5, -0.5),
        Vec2::new(2.5, 0.5),
        Vec2::new(1.5, 0.5),
    ];
    let env = Environment::new(1.0, Some(room.clone()), vec![pillar.clone()]).unwrap();
    let start = InitialState {
        target: Vec2::new(0.0, 0.0),
        rod: PI,
        relative: 20f64.to_radians(),
    };
    let settings = SimSettings {
        duration: 8.0,
        ..SimSettings::default()
    };
    let motions = [
        TargetModel::Antagonistic,
        TargetModel::RandomHold { seed: 3, hold: 0.5 },
        TargetModel::RandomHold { seed: 4, hold: 0.5 },
    ];
    for m in &motions {
        let run = simulate(
            &drive,
            &limits,
            &env,
            &start,
            m,
            WheelPolicy::FollowRod,
            &settings,
        )
        .unwrap();
        for s in &run.trajectory {
            assert_ne!(env.locate(s.target), PointLocation::Forbidden, "{m:?}");
        }
        let kept = if run.outcome == Outcome::Maintained {
            &run.trajectory[..]
        } else {
            &run.trajectory[..run.trajectory.len() - 1]
        };
        for s in kept {
            let c = env.clearance(RodConfig::new(s.target, s.phi));
            assert!(
                c >= run.min_clearance - 1e-9,
                "{m:?}: {c} < {}",
                run.min_clearance
            );
        }
        assert!(run.min_clearance.is_finite() && run.max_observer_speed <= limits.u1_max);
        // The target is inside the room and outside the pillar, by coordinates.
        for s in &run.trajectory {
            let (x, y) = (s.target.x, s.target.y);
            assert!(x.abs() <= 4.0 && y.abs() <= 4.0, "{m:?}: {:?}", s.target);
            assert!(
                !((1.5..=2.5).contains(&x) && y.abs() < 0.5),
                "{m:?}: {:?}",
                s.target
            );
        }
        let by_hand = kept
            .iter()
            .map(|s| clearance_by_hand(&[&room, &pillar], s.target, s.observer))
            .fold(f64::INFINITY, f64::min);
        assert!(
            (by_hand - run.min_clearance).abs() <= 1e-9,
            "{m:?}: recorded {} vs by hand {by_hand}",
            run.min_clearance
        );
        assert!(by_hand > 0.0, "{m:?}: {by_hand}");
        if *m == TargetModel::Antagonistic {
            // Running away along the rod, it meets the pillar and is held there.
            let held = run
                .trajectory
                .iter()
                .filter(|s| s.detail.target_velocity == Vec2::zeros());
            assert!(held.count() > 100, "{m:?}");
        }
    }
}

/// The rod is swept along each step: a small triangle that the rod passes over in the
/// middle of a single long step (free at both of its ends) still ends the run, at the
/// instant a fine run (dt = 1e-4) finds, to within the step's interpolation error.
#[test]
fn the_rod_is_checked_along_each_step() {
    let drive = DiffDrive::new(1.0, 1.0).unwrap();
    let limits = Limits::new(5.0, 5.0).unwrap();
    let speck = vec![
        Vec2::new(0.19, 0.49),
        Vec2::new(0.21, 0.49),
        Vec2::new(0.2, 0.51),
    ];
    let env = Environment::new(1.0, None, vec![speck]).unwrap();
    // The target runs along +x under an observer straight above it: the rod swings
    // clockwise over the speck at t ≈ 0.38.
    let path = TargetPath::straight(Vec2::zeros(), 0.0, 1.0).unwrap();
    let start = InitialState {
        target: Vec2::zeros(),
        rod: FRAC_PI_2,
        relative: 0.0,
    };
    let run = |dt: f64| {
        let settings = SimSettings {
            duration: 0.5,
            dt,
            // One step of 0.5 keeps the distance to 7e-5 only.
            distance_tolerance: 1e-3,
            ..SimSettings::default()
        };
        let motion = TargetModel::Path(path.clone());
        simulate(
            &drive,
            &limits,
            &env,
            &start,
            &motion,
            WheelPolicy::FollowRod,
            &settings,
        )
        .unwrap()
    };
    let escape_time = |r: &DriveRun| match r.outcome {
        Outcome::Escaped {
            time,
            reason: EscapeReason::Occluded,
        } => time,
        other => panic!("{other:?}"),
    };
    let (coarse, fine) = (run(0.5), run(1e-4));
    assert_eq!(coarse.steps, 1);
    let (a, b) = (&coarse.trajectory[0], &coarse.trajectory[1]);
    assert!(env.is_free(a.target, a.phi) && env.is_free(b.target, b.phi));
    let (tc, tf) = (escape_time(&coarse), escape_time(&fine));
    assert!(
        tc > 0.0 && tc < 0.5 && (tc - tf).abs() < 0.02,
        "{tc} vs {tf}"
    );
    // The fine run's clearance shrank to (almost) nothing before the rod was cut.
    assert!(
        fine.min_clearance > 0.0 && fine.min_clearance < 1e-3,
        "{}",
        fine.min_clearance
    );
}

/// Same input, same run (the random stream is seeded).
#[test]
fn deterministic() {
    let drive = DiffDrive::new(1.0, 1.0).unwrap();
    let limits = Limits::new(2.0, 2.0).unwrap();
    let m = TargetModel::RandomHold { seed: 7, hold: 0.3 };
    let a = free_run(&drive, &limits, 10.0, &m, 2.0);
    let b = free_run(&drive, &limits, 10.0, &m, 2.0);
    assert_eq!(a, b);
}

/// The holonomic observer's random walk runs against the differential drive too (at full
/// speed, heading a random walk over the drive's steps): Proposition I holds against it as
/// against any target with |v| ≤ Vt. The models that watch the holonomic policy are refused.
#[test]
fn target_models_run_against_the_observers_they_watch() {
    let drive = DiffDrive::new(1.0, 1.0).unwrap();
    let b = drive.bounds(25f64.to_radians()).unwrap();
    let limits = Limits::new(b.alpha * 1.0001, b.beta * 1.0001).unwrap();
    let walk = TargetModel::RandomWalk { seed: 9 };
    let run = free_run(&drive, &limits, 25.0, &walk, 4.0);
    assert_eq!(run.outcome, Outcome::Maintained);
    assert!(run.summary.max_distance_error <= 1e-9, "{run:?}");
    assert!(run.summary.first_saturation.is_none());
    assert_eq!(run, free_run(&drive, &limits, 25.0, &walk, 4.0));
    let plane = Environment::new(1.0, None, vec![]).unwrap();
    let start = InitialState {
        target: Vec2::zeros(),
        rod: 0.0,
        relative: 0.0,
    };
    for model in [TargetModel::Straight, TargetModel::Greedy] {
        let s = SimSettings::default();
        let e = simulate(
            &drive,
            &limits,
            &plane,
            &start,
            &model,
            WheelPolicy::FollowRod,
            &s,
        );
        let e = e.unwrap_err().to_string();
        assert!(
            e.starts_with("target must be a model for the differential drive"),
            "{e}"
        );
    }
}
