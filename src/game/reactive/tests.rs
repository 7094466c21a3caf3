//! Tests of the reactive bound: brute force over sampled observers, units.

use super::*;
use crate::game::{BracketSettings, BracketTable};
use std::f64::consts::TAU;

/// The open-loop bracket (no reactive search) and the reactive bound for one case.
fn case(k: &Kinematics, t0: f64, d: f64) -> (f64, f64, Option<Reactive>) {
    let open = BracketSettings {
        reactive_above: f64::INFINITY,
        ..BracketSettings::default()
    };
    let b = BracketTable::new(k, &open)
        .unwrap()
        .bracket(t0, t0 + d)
        .unwrap();
    let once = ReactiveSettings {
        reactions: 0,
        ..ReactiveSettings::default()
    };
    let solver = ReactiveSolver::new(k, &once).unwrap();
    let r = solver.lower(t0, d, 0.0, b.lower, b.upper.distance).unwrap();
    (b.lower, b.upper.distance, r)
}

/// The maximal-rate rod angle in `sense` after `time` along the polyline `pts` (full
/// speed), by RK4 in time, independently of the closed forms.
fn rk4(k: &Kinematics, phi0: f64, pts: &[[f64; 2]], sense: Sense) -> (f64, f64) {
    let (mut phi, mut clock) = (phi0, 0.0);
    for w in pts.windows(2) {
        let d = Vec2::new(w[1][0] - w[0][0], w[1][1] - w[0][1]);
        let (h, dur) = (d.y.atan2(d.x), d.norm() / k.vt());
        let rate = |p: f64| sense.sign() * k.max_rate(p + FRAC_PI_2 - h, sense);
        let n = 2000;
        let dt = dur / n as f64;
        for _ in 0..n {
            let k1 = rate(phi);
            let k2 = rate(phi + 0.5 * dt * k1);
            let k3 = rate(phi + 0.5 * dt * k2);
            let k4 = rate(phi + dt * k3);
            phi += dt * (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0;
        }
        clock += dur;
    }
    (phi, clock)
}

/// Brute force on two cases, in units where Vo = 1.3, Lss = 0.7: Vt/Vo = 0.75, θ₀ = 90°,
/// Δ = 180° (a straight phase 1) and Vt/Vo = 0.9, θ₀ = 90°, Δ = 120° (a curved one, a
/// prefix of the fixed-sense optimal path). The phase-1 extremes integrated by RK4 lie
/// inside the pieces, the pieces are contiguous, and from 81 rod angles spread over the
/// reachable interval the maximal-rate rotations of both senses (RK4, the only
/// rotations an observer can beat, by the comparison theorem) are still short of the
/// goal when the target reaches E along its piece's path. Each bound also beats the
/// open-loop one by 10 %.
#[test]
fn every_sampled_observer_is_too_late() {
    for (ratio, t0, d, curved) in [(0.75, 90.0, 180.0, false), (0.9, 90.0, 120.0, true)] {
        let k = Kinematics::new(ratio * 1.3, 1.3, 0.7).unwrap();
        let (t0, d) = (f64::to_radians(t0), f64::to_radians(d));
        let (open, upper, r) = case(&k, t0, d);
        let r = r.expect("a two-phase target beats the open-loop bound here");
        assert!(
            r.lower > 1.1 * open && r.lower < upper,
            "{open} {upper} {r:?}"
        );
        assert!(!curved || r.phase1.len() > 2, "{:?}", r.phase1);
        brute_force(&k, t0, t0 + d, &r, 80);
    }
}

/// The checks of [`every_sampled_observer_is_too_late`] on one strategy.
fn brute_force(k: &Kinematics, t0: f64, goal: f64, r: &Reactive, samples: usize) {
    let end = r.phase1[r.phase1.len() - 1];
    let (hi, _) = rk4(k, t0, &r.phase1, Sense::Positive);
    let (lo, _) = rk4(k, t0, &r.phase1, Sense::Negative);
    assert!(
        hi < goal && lo > goal - TAU,
        "goal reached in phase 1: {lo} {hi}"
    );
    let e = [0.0, r.lower];
    node(k, goal, end, e, &r.pieces, lo, hi, samples);
}

/// One reaction, checked by brute force: the pieces are contiguous, cover the RK4
/// interval [lo, hi] (to 1e-9), start at `x1`; from `samples` + 1 rod angles spread
/// over it, a final piece's maximal-rate rotations of both senses (RK4) are short of
/// the goal when the target reaches `e`, and a reacting piece's are short of it at the
/// end of its run, whose own interval (from that angle) is checked in turn from 5
/// rod angles.
#[allow(clippy::too_many_arguments)]
fn node(
    k: &Kinematics,
    goal: f64,
    x1: [f64; 2],
    e: [f64; 2],
    pieces: &[Piece],
    lo: f64,
    hi: f64,
    samples: usize,
) {
    let (first, last) = (&pieces[0], &pieces[pieces.len() - 1]);
    assert!(
        first.rod[0] <= lo + 1e-9 && last.rod[1] >= hi - 1e-9,
        "{lo} {hi} {:?} {:?}",
        first.rod,
        last.rod
    );
    for w in pieces.windows(2) {
        assert_eq!(w[0].rod[1], w[1].rod[0]);
    }
    let scale = e[0].abs() + e[1].abs();
    for p in pieces {
        let s = p.path[0];
        assert!((s[0] - x1[0]).abs() + (s[1] - x1[1]).abs() < 1e-9 * scale);
        if p.then.is_empty() {
            let f = p.path[p.path.len() - 1];
            assert!((f[0] - e[0]).abs() + (f[1] - e[1]).abs() < 1e-9 * scale);
        }
    }
    // Within 1e-9 of the RK4 extremes (checked above), inside the pieces' span.
    let (lo, hi) = (lo.max(first.rod[0]), hi.min(last.rod[1]));
    for i in 0..=samples {
        let phi = lo + (hi - lo) * i as f64 / samples as f64;
        let p = pieces
            .iter()
            .find(|p| p.rod[0] <= phi && phi <= p.rod[1])
            .expect("covered");
        let (up, arrival) = rk4(k, phi, &p.path, Sense::Positive);
        let (down, _) = rk4(k, phi, &p.path, Sense::Negative);
        let at = format!("start {phi}, piece {:?}, arrival {arrival}", p.rod);
        assert!(up < goal - 1e-6, "positive reaches the goal: {up} {at}");
        assert!(down > goal - TAU + 1e-6, "negative reaches it: {down} {at}");
        if !p.then.is_empty() {
            let end = p.path[p.path.len() - 1];
            node(k, goal, end, e, &p.then, down, up, 4);
        }
    }
}

/// A target that reacts twice, at Vt/Vo = 0.9, θ₀ = 135°, Δ = 120° in units where
/// Vo = 1.3, Lss = 0.7 (a short search: 2 bisection steps up from the open-loop
/// bound). The bound rises by more than 5 % above the open-loop one, stays below the
/// upper end, uses a second reaction, and passes the brute force above, reactions
/// included; the one-reaction search (default settings) wins nothing at that D.
#[test]
fn a_second_reaction_passes_the_brute_force() {
    let k = Kinematics::new(0.9 * 1.3, 1.3, 0.7).unwrap();
    let (t0, d) = (135f64.to_radians(), 120f64.to_radians());
    let open = BracketSettings {
        reactive_above: f64::INFINITY,
        ..BracketSettings::default()
    };
    let b = BracketTable::new(&k, &open).unwrap().bracket(t0, t0 + d);
    let (floor, upper) = b.map(|b| (b.lower, b.upper.distance)).unwrap();
    let twice = ReactiveSettings {
        reactions: 1,
        bisection: 2,
        ..ReactiveSettings::default()
    };
    let solver = ReactiveSolver::new(&k, &twice).unwrap();
    let r = solver.lower(t0, d, 0.0, floor, upper).unwrap();
    let r = r.expect("a second reaction beats the open loop here");
    assert!(
        r.lower > 1.05 * floor && r.lower < upper,
        "{floor} {upper} {r:?}"
    );
    assert!(has_reaction(&r.pieces), "{r:?}");
    brute_force(&k, t0, t0 + d, &r, 40);
    let once = ReactiveSettings {
        bisection: 1,
        resolution: 0.0,
        reactions: 0,
        ..ReactiveSettings::default()
    };
    let solver = ReactiveSolver::new(&k, &once).unwrap();
    let at = solver.lower(t0, d, 0.0, r.lower * (1.0 - 1e-9), r.lower * (1.0 + 1e-9));
    assert!(at.unwrap().is_none(), "one reaction wins from {}", r.lower);
}

/// True when some piece reacts again.
fn has_reaction(pieces: &[Piece]) -> bool {
    pieces.iter().any(|p| !p.then.is_empty())
}

/// Units do not matter: the same case in metres and millimetres (and a time unit 60
/// times longer) gives the same bound, scaled.
#[test]
fn same_bound_in_every_unit() {
    let (t0, d) = (-85f64.to_radians(), 170f64.to_radians());
    let m = Kinematics::new(0.75, 1.0, 1.0).unwrap();
    let mm = Kinematics::new(750.0 / 60.0, 1000.0 / 60.0, 1000.0).unwrap();
    let (open_m, _, r_m) = case(&m, t0, d);
    let (open_mm, _, r_mm) = case(&mm, t0, d);
    let (r_m, r_mm) = (r_m.unwrap(), r_mm.unwrap());
    assert!((open_mm / open_m / 1000.0 - 1.0).abs() < 1e-12);
    assert!((r_mm.lower / r_m.lower / 1000.0 - 1.0).abs() < 1e-12);
    assert!((r_mm.duration / r_m.duration / 60.0 - 1.0).abs() < 1e-12);
    assert_eq!(r_m.pieces.len(), r_mm.pieces.len());
}

/// [`ReactiveSettings::budget`]: with one piece per attempt, a win can only be a single
/// piece that no reaction splits (the budget is spent on the first piece tried), and it is
/// still a win by the brute force; the default budget, on the same case, covers the
/// interval with several pieces (so ignoring the budget fails this).
#[test]
fn a_budget_of_one_piece_wins_with_one_piece_or_not_at_all() {
    let k = Kinematics::new(0.75 * 1.3, 1.3, 0.7).unwrap();
    let (t0, d) = (90f64.to_radians(), 180f64.to_radians());
    let (open, upper, full) = case(&k, t0, d);
    let full = full.expect("the default search wins here");
    assert!(full.pieces.len() > 1, "{full:?}");
    let tight = ReactiveSettings {
        budget: 1,
        ..ReactiveSettings::default()
    };
    let solver = ReactiveSolver::new(&k, &tight).unwrap();
    if let Some(r) = solver.lower(t0, d, 0.0, open, upper).unwrap() {
        assert_eq!(r.pieces.len(), 1, "{r:?}");
        assert!(!has_reaction(&r.pieces), "{r:?}");
        assert!(r.lower > open && r.lower < upper, "{open} {upper} {r:?}");
        brute_force(&k, t0, t0 + d, &r, 40);
    }
}

/// [`FixedSenseSolver::sketch`] (the cheap path that seeds the candidates) follows
/// [`FixedSenseSolver::solve`]'s path (fresh maximisation at every step, fine scan of the
/// normal) to 1e-3 of the distance at every returned point, in both senses.
#[test]
fn sketched_paths_follow_the_optimal_ones() {
    for (ratio, t0, d) in [(0.5, 0.0, 90.0), (0.9, 135.0, 120.0), (0.75, -85.0, 170.0)] {
        let k = Kinematics::new(ratio * 1.3, 1.3, 0.7).unwrap();
        let solver = ReactiveSolver::new(&k, &ReactiveSettings::default()).unwrap();
        let (t0, d): (f64, f64) = (f64::to_radians(t0), f64::to_radians(d));
        for fs in [&solver.positive, &solver.negative] {
            let exact = fs.solve(t0, d).unwrap();
            let sketch = fs.sketch(t0, d).unwrap();
            assert_eq!(exact.path.len(), sketch.len());
            for (p, q) in exact.path.iter().zip(&sketch) {
                let gap = Vec2::new(p.position[0] - q.position[0], p.position[1] - q.position[1]);
                assert!(
                    gap.norm() < 1e-3 * exact.distance,
                    "{ratio} {t0} {d}: {:?} vs {:?}",
                    p.position,
                    q.position
                );
            }
        }
    }
}

/// The new settings are checked: a budget of 0, path steps of 0, a resolution of 1 or NaN,
/// a NaN or negative `refine_within`.
#[test]
fn bad_search_budgets_are_rejected() {
    let d = ReactiveSettings::default();
    assert!(d.validate().is_ok());
    for bad in [
        ReactiveSettings {
            budget: 0,
            ..d.clone()
        },
        ReactiveSettings {
            path_steps: 0,
            ..d.clone()
        },
        ReactiveSettings {
            resolution: 1.0,
            ..d.clone()
        },
        ReactiveSettings {
            resolution: f64::NAN,
            ..d.clone()
        },
        ReactiveSettings {
            refine_within: f64::NAN,
            ..d.clone()
        },
        ReactiveSettings {
            refine_within: -1.0,
            ..d.clone()
        },
    ] {
        assert!(bad.validate().is_err(), "{bad:?}");
    }
}

/// The curved phase 1 ending between the legs of the resampled fixed-sense path
/// ([`ReactiveSettings::refine_within`]), at Vt/Vo = 0.9, θ₀ = 180°, Δ = 120° (the
/// default table's row θ₁ = 240° by the mirror) in units where Vo = 1.3, Lss = 0.7,
/// without the fine phase-2 candidates (`fine_stages` = 0, which close the cell on the
/// leg grid as well): the refinement beats the search on the leg grid alone
/// (`refine_within` = 0) by more than
/// 1e-4 of the distance, stays below the fixed-sense upper end, and its strategy passes
/// the brute force of [`every_sampled_observer_is_too_late`].
#[test]
fn a_prefix_between_legs_passes_the_brute_force() {
    let k = Kinematics::new(0.9 * 1.3, 1.3, 0.7).unwrap();
    let (t0, d) = (180f64.to_radians(), 120f64.to_radians());
    let open = BracketSettings {
        reactive_above: f64::INFINITY,
        ..BracketSettings::default()
    };
    let b = BracketTable::new(&k, &open).unwrap().bracket(t0, t0 + d);
    let (floor, upper) = b.map(|b| (b.lower, b.upper.distance)).unwrap();
    let bound = |s: &ReactiveSettings| {
        let solver = ReactiveSolver::new(&k, s).unwrap();
        let r = solver.lower(t0, d, 0.0, floor, upper).unwrap();
        r.expect("the reactive target beats the open loop here")
    };
    // Without the fine phase-2 candidates, which close this cell on the leg grid too.
    let coarse_paths = ReactiveSettings {
        fine_stages: 0,
        ..ReactiveSettings::default()
    };
    let r = bound(&coarse_paths);
    let coarse = bound(&ReactiveSettings {
        refine_within: 0.0,
        ..coarse_paths.clone()
    });
    assert!(
        r.lower > coarse.lower * (1.0 + 1e-4) && r.lower < upper,
        "{} {} {upper}",
        coarse.lower,
        r.lower
    );
    brute_force(&k, t0, t0 + d, &r, 40);
}

/// The deepest-nested longest path of a strategy's pieces, in vertices.
fn longest_path(pieces: &[Piece]) -> usize {
    pieces
        .iter()
        .map(|p| p.path.len().max(longest_path(&p.then)))
        .max()
        .unwrap_or(0)
}

/// [`ReactiveSettings::fine_stages`], at Vt/Vo = 0.9, θ₀ = 165°, Δ = 120° (the widest
/// cell of issue 14's fifth-round map) in units where Vo = 1.3, Lss = 0.7: at D 1.5e-3
/// below the fixed-sense upper end (the coarse candidates' bound is 2.6e-3 below it)
/// the search without the fine candidates wins nothing, the default one wins with a
/// piece whose path has `fine_stages` legs, and that strategy passes the brute force of
/// [`every_sampled_observer_is_too_late`].
#[test]
fn a_fine_path_passes_the_brute_force() {
    let k = Kinematics::new(0.9 * 1.3, 1.3, 0.7).unwrap();
    let (t0, d) = (165f64.to_radians(), 120f64.to_radians());
    let open = BracketSettings {
        reactive_above: f64::INFINITY,
        ..BracketSettings::default()
    };
    let b = BracketTable::new(&k, &open).unwrap().bracket(t0, t0 + d);
    let upper = b.unwrap().upper.distance;
    let at = upper * (1.0 - 1.5e-3);
    let bound = |fine_stages: usize| {
        let s = ReactiveSettings {
            fine_stages,
            bisection: 1,
            resolution: 0.0,
            ..ReactiveSettings::default()
        };
        let solver = ReactiveSolver::new(&k, &s).unwrap();
        let (lo, hi) = (at * (1.0 - 1e-9), at * (1.0 + 1e-9));
        solver.lower(t0, d, 0.0, lo, hi).unwrap()
    };
    assert!(bound(0).is_none(), "the coarse candidates win at {at}");
    let r = bound(ReactiveSettings::default().fine_stages).expect("a fine path wins");
    let fine = ReactiveSettings::default().fine_stages;
    assert_eq!(longest_path(&r.pieces), fine + 1, "{r:?}");
    brute_force(&k, t0, t0 + d, &r, 40);
}
