use std::f64::consts::{FRAC_PI_2, TAU};

use super::*;
use crate::bounds::Goal;
use crate::geometry::intersect_arcs;
use crate::plane::SafeArc;
use crate::socp::{self, SenseChoice, SocpOutcome, SocpSettings};

fn arc(start_deg: f64, end_deg: f64) -> FreeArc {
    let (s, e) = (start_deg.to_radians(), end_deg.to_radians());
    let mut v = Vec::new();
    intersect_arcs(&FreeArc::FULL, s, e - s, &mut v);
    v.pop().unwrap()
}

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<Vec2> {
    vec![
        Vec2::new(x0, y0),
        Vec2::new(x1, y0),
        Vec2::new(x1, y1),
        Vec2::new(x0, y1),
    ]
}

fn bracket(o: &ObstacleOutcome) -> &ObstacleBracket {
    match o {
        ObstacleOutcome::Bracket(b) => b,
        other => panic!("expected a bracket, got {}", other.name()),
    }
}

/// An obstacle far from the run and the rod changes nothing (to 1e-9 relative) over a grid
/// of headings and rod angles; and in free space the bracket agrees with the SOCPs' (Clarabel)
/// to their tolerance and contains the exact closed form.
#[test]
fn far_obstacle_changes_nothing() {
    let kin = Kinematics::new(0.6, 1.0, 1.0).unwrap();
    let far = Environment::new(1.0, None, vec![rect(200.0, 200.0, 201.0, 203.0)]).unwrap();
    let open = Environment::new(1.0, None, vec![]).unwrap();
    let (sf, so) = (
        Scene::new(&far, &kin).unwrap(),
        Scene::new(&open, &kin).unwrap(),
    );
    let safe = [arc(20.0, 80.0)];
    let st = ObstacleSettings::default();
    let socp_settings = SocpSettings::default();
    for hk in 0..6 {
        let h = 0.37 + hk as f64 * TAU / 6.0;
        for pk in 0..6 {
            let phi = 1.1 + pk as f64 * TAU / 6.0;
            let a = sf.bracket(Vec2::new(1.0, 2.0), h, phi, &safe, &st).unwrap();
            let b = so.bracket(Vec2::new(1.0, 2.0), h, phi, &safe, &st).unwrap();
            let (a, b) = (bracket(&a), bracket(&b));
            let rel = |x: f64, y: f64| (x - y).abs() <= 1e-9 * y.abs().max(1e-300);
            assert!(
                rel(a.lower, b.lower) && rel(a.upper, b.upper),
                "h {h} φ {phi}"
            );
            assert!(rel(a.windows_lower, b.windows_lower));
            let (_, exact) = fastest_rotation(&kin, phi, h, &safe).unwrap();
            assert!(a.windows_lower <= exact.distance * (1.0 + 1e-12));
            assert!(exact.distance <= a.upper * (1.0 + 1e-12));
            let theta0 = phi + FRAC_PI_2 - h;
            let g = SafeArc::new(
                safe[0].start() + FRAC_PI_2 - h,
                safe[0].end() + FRAC_PI_2 - h,
            )
            .unwrap();
            let s = socp::free_space(
                &kin,
                theta0,
                Goal::Arc(g),
                SenseChoice::Fastest,
                &socp_settings,
            )
            .unwrap();
            let SocpOutcome::Bracket(s) = s else {
                panic!("free space has a bracket")
            };
            let tol = 1e-6 * exact.distance.max(1e-3);
            assert!(
                (s.upper.distance - a.upper).abs() <= tol,
                "{} vs {}",
                s.upper.distance,
                a.upper
            );
            assert!((s.lower.distance - a.windows_lower).abs() <= tol);
        }
    }
}

/// The wall scene: a long wall parallel to the run at x ∈ [0.5, 0.7] blocks every rod angle
/// within 60° of +x at every position of the run, so the short (negative) sense from 70° to
/// the arc [280°, 290°] is impossible and L_obs is the positive-sense free-space distance.
fn wall_scene(scale: f64) -> (Environment, Kinematics) {
    let r = rect(0.5, -50.0, 0.7, 50.0);
    let r: Vec<Vec2> = r.iter().map(|v| v * scale).collect();
    let env = Environment::new(scale, None, vec![r]).unwrap();
    (env, Kinematics::new(0.5 * scale, scale, scale).unwrap())
}

#[test]
fn wall_blocking_the_short_sense_gives_the_long_sense_closed_form() {
    let (env, kin) = wall_scene(1.0);
    let scene = Scene::new(&env, &kin).unwrap();
    let safe = [arc(280.0, 290.0)];
    let (h, phi) = (FRAC_PI_2, 70f64.to_radians());
    let out = scene
        .bracket(Vec2::zeros(), h, phi, &safe, &ObstacleSettings::default())
        .unwrap();
    let b = bracket(&out);
    let g = SafeArc::new(safe[0].start(), safe[0].end()).unwrap();
    let long = kin.in_sense(phi, Goal::Arc(g), Sense::Positive).distance;
    let short = kin.in_sense(phi, Goal::Arc(g), Sense::Negative).distance;
    assert!(
        short < 0.8 * long,
        "the blocked sense is the faster one in free space"
    );
    assert!(
        b.lower <= long * (1.0 + 1e-12) && long <= b.upper * (1.0 + 1e-12),
        "{b:?}"
    );
    assert!((b.upper - b.lower) / long < 1e-3);
    assert_eq!(b.sense, Sense::Positive);
}

/// Units do not matter: the wall scene in millimetres gives the same numbers × 1000.
#[test]
fn wall_scene_in_millimetres() {
    let safe = [arc(280.0, 290.0)];
    let (h, phi) = (FRAC_PI_2, 70f64.to_radians());
    let st = ObstacleSettings::default();
    let (env, kin) = wall_scene(1.0);
    let m = bracket(
        &Scene::new(&env, &kin)
            .unwrap()
            .bracket(Vec2::zeros(), h, phi, &safe, &st)
            .unwrap(),
    )
    .clone();
    let (env, kin) = wall_scene(1000.0);
    let mm = bracket(
        &Scene::new(&env, &kin)
            .unwrap()
            .bracket(Vec2::zeros(), h, phi, &safe, &st)
            .unwrap(),
    )
    .clone();
    assert!((mm.lower / 1000.0 - m.lower).abs() <= 1e-9 * m.lower);
    assert!((mm.upper / 1000.0 - m.upper).abs() <= 1e-9 * m.upper);
    assert!((mm.schedule.time - m.schedule.time).abs() <= 1e-9 * m.schedule.time);
}

/// In a box narrower than the rod, a rod angle through its walls at every position of the
/// run is `blocked`, and a safe arc that needs the rod to pass the horizontal `escapes`;
/// beside a wall that ends, the same rod angle is free beyond its end (a bracket from there).
#[test]
fn blocked_and_escapes() {
    let kin = Kinematics::new(0.5, 1.0, 1.0).unwrap();
    let st = ObstacleSettings::default();
    let boxed = Environment::new(1.0, Some(rect(-0.9, -30.0, 0.9, 30.0)), vec![]).unwrap();
    let scene = Scene::new(&boxed, &kin).unwrap();
    let out = scene
        .bracket(Vec2::zeros(), FRAC_PI_2, 0.0, &[arc(80.0, 100.0)], &st)
        .unwrap();
    assert_eq!(out.name(), "blocked");
    let out = scene
        .bracket(
            Vec2::zeros(),
            FRAC_PI_2,
            FRAC_PI_2,
            &[arc(260.0, 280.0)],
            &st,
        )
        .unwrap();
    assert_eq!(out.name(), "escapes");
    let (env, kin) = wall_scene(1.0);
    let scene = Scene::new(&env, &kin).unwrap();
    let out = scene
        .bracket(Vec2::zeros(), FRAC_PI_2, 0.0, &[arc(100.0, 120.0)], &st)
        .unwrap();
    let b = bracket(&out);
    // The rod at 0° is free once the target is below the wall's end, 50 from E.
    assert!((b.lower - 50.0).abs() < 1e-6 && b.upper >= b.lower && b.upper < 50.1);
}

/// An independent computation: reachability on (time left σ, rod angle) over `m` angle
/// cells and time steps dσ in which the fastest rotation covers `d` cells. Backwards from the
/// free cells of the safe arc at σ = 0, a cell is reachable at σ + dσ when the rod there is
/// free and some cell reachable at σ lies within the rates [ω₋·dσ, ω₊·dσ] of it (rates at
/// the departure angle), the displacement rounded outwards (`optimistic`) or inwards.
/// Returns Vt times the least σ at which the start cell is reachable.
fn reachability(
    env: &Environment,
    kin: &Kinematics,
    h: f64,
    phi0: f64,
    safe: &FreeArc,
    (m, d): (usize, usize),
    optimistic: bool,
) -> f64 {
    let dphi = TAU / m as f64;
    let ds = d as f64 * dphi * kin.lss() / (kin.vo() + kin.vt());
    let free_at = |s: f64| {
        let arcs = env.free_arcs(-unit(h) * (kin.vt() * s));
        (0..m)
            .map(|c| arcs.contains(c as f64 * dphi))
            .collect::<Vec<bool>>()
    };
    let start = ((crate::plane::wrap_2pi(phi0) / dphi).round() as usize) % m;
    let free0 = free_at(0.0);
    let mut reach: Vec<bool> = (0..m)
        .map(|c| free0[c] && safe.contains(c as f64 * dphi))
        .collect();
    let range: Vec<(i64, i64)> = (0..m)
        .map(|c| {
            let th = c as f64 * dphi + FRAC_PI_2 - h;
            let hi = kin.max_rate(th, Sense::Positive) * ds / dphi;
            let lo = -kin.max_rate(th, Sense::Negative).abs() * ds / dphi;
            if optimistic {
                (lo.floor() as i64, hi.ceil() as i64)
            } else {
                (lo.ceil() as i64, hi.floor() as i64)
            }
        })
        .collect();
    for t in 0..200_000 {
        if reach[start] {
            return kin.vt() * ds * t as f64;
        }
        // Prefix sums of the reachable cells over two turns, for window queries.
        let mut prefix = vec![0u32; 3 * m + 1];
        for i in 0..3 * m {
            prefix[i + 1] = prefix[i] + u32::from(reach[i % m]);
        }
        let free = free_at(ds * (t + 1) as f64);
        reach = (0..m)
            .map(|c| {
                let (lo, hi) = range[c];
                let (a, b) = ((c + m) as i64 + lo, (c + m) as i64 + hi);
                free[c] && prefix[(b + 1) as usize] > prefix[a as usize]
            })
            .collect();
        if !reach.iter().any(|&r| r) {
            return f64::INFINITY;
        }
    }
    f64::INFINITY
}

/// The bracket agrees with the reachability on (time left, rod angle): the optimistic and
/// the pessimistic grid values, refined (1440 → 5760 cells) until they agree to 5 %, enclose
/// the bracket within that resolution.
#[test]
fn bracket_agrees_with_reachability() {
    let kin = Kinematics::new(0.5, 1.0, 1.0).unwrap();
    // A pillar beside the run, which the rod must wait out or pass.
    let pillar = Environment::new(1.0, None, vec![rect(-1.2, -2.0, -0.6, -1.4)]).unwrap();
    let scene = Scene::new(&pillar, &kin).unwrap();
    let st = ObstacleSettings::default();
    for (phi_deg, arc_deg) in [(200.0, (20.0, 40.0)), (150.0, (300.0, 320.0))] {
        let safe = arc(arc_deg.0, arc_deg.1);
        let phi = f64::to_radians(phi_deg);
        let b = bracket(
            &scene
                .bracket(Vec2::zeros(), FRAC_PI_2, phi, &[safe], &st)
                .unwrap(),
        )
        .clone();
        let mut last = (0.0, f64::INFINITY);
        for grid in [(1440, 16), (2880, 32), (5760, 64)] {
            let opt = reachability(&pillar, &kin, FRAC_PI_2, phi, &safe, grid, true);
            let pess = reachability(&pillar, &kin, FRAC_PI_2, phi, &safe, grid, false);
            assert!(opt <= pess, "{opt} {pess}");
            last = (opt, pess);
        }
        let (opt, pess) = last;
        assert!(pess - opt <= 0.05 * pess, "not refined: [{opt}, {pess}]");
        assert!(
            opt <= b.upper * 1.01 && pess >= b.lower * 0.99,
            "[{opt}, {pess}] vs [{}, {}]",
            b.lower,
            b.upper
        );
    }
}

/// The dense re-check can fail, and for the reason it names: in the wall scene the negative
/// sense (through 0°, into the wall at x ∈ [0.5, 0.7]) has a valid schedule in free space,
/// which the re-check passes there and refuses among the walls ("blocked"); the wall scene's
/// own schedule passes, and the same schedule run 1 % faster (times and slownesses × 0.99) is
/// refused for its speed.
#[test]
fn dense_recheck_refuses_a_bad_schedule() {
    let (walls, kin) = wall_scene(1.0);
    let free = Environment::new(1.0, None, vec![]).unwrap();
    let (walls, free) = (
        Scene::new(&walls, &kin).unwrap(),
        Scene::new(&free, &kin).unwrap(),
    );
    fn run(scene: &Scene) -> Run<'_> {
        Run {
            env: &scene.unit_env,
            end: Vec2::zeros(),
            heading: FRAC_PI_2,
            k: scene.unit.vt(),
        }
    }
    let (safe, phi) = (arc(280.0, 290.0), 70f64.to_radians());
    let grid = |sense| {
        let delta = safe.as_safe_arc().delta_from(phi, sense);
        Grid::new(phi, delta, sense, 64)
    };
    let samples = ObstacleSettings::default().check_samples;

    let good = run(&walls).upper(&grid(Sense::Positive), safe).unwrap();
    check::verify(&run(&walls), &good, samples).expect("the chain's own schedule passes");
    let mut fast = run(&walls).upper(&grid(Sense::Positive), safe).unwrap();
    for n in &mut fast.schedule.nodes {
        n.arrive *= 0.99;
        n.depart *= 0.99;
    }
    for s in &mut fast.schedule.slowness {
        *s *= 0.99;
    }
    let err = check::verify(&run(&walls), &fast, samples).unwrap_err();
    assert!(err.to_string().contains("speed"), "{err}");

    let through = run(&free).upper(&grid(Sense::Negative), safe).unwrap();
    check::verify(&run(&free), &through, samples).expect("valid in free space");
    let err = check::verify(&run(&walls), &through, samples).unwrap_err();
    assert!(err.to_string().contains("blocked"), "{err}");
}

/// The line bound closes the gap the node chain left where the rod must wait (open-room,
/// point 5, h = 105°, φ = 330°: the old worst row, [4.75, 6.60]): the node chains alone stay
/// below 0.75 × upper, the reported lower bound is within 10⁻² of the verified upper one.
#[test]
fn line_bound_closes_the_waiting_gap() {
    use crate::decomposition::{self, DecompositionSettings};
    let problem = crate::problem::Problem::load("problems/open-room.toml").unwrap();
    let env = &problem.environment;
    let d = decomposition::decompose_with(env, &DecompositionSettings::default()).unwrap();
    let e = &decomposition::escape_points(env, &d, &problem.escape_points)[5];
    let scene = Scene::new(env, &problem.kinematics).unwrap();
    let (h, phi) = (105f64.to_radians(), 330f64.to_radians());
    let st = ObstacleSettings::default();
    let out = scene
        .bracket(e.position, h, phi, &e.safe_arcs, &st)
        .unwrap();
    let b = bracket(&out);
    assert!(
        b.upper - b.lower <= 1e-2 * b.upper,
        "{} {}",
        b.lower,
        b.upper
    );
    let run = Run {
        env: &scene.unit_env,
        end: e.position / env.lss(),
        heading: h,
        k: scene.unit.vt(),
    };
    let chains = e
        .safe_arcs
        .iter()
        .flat_map(|a| [Sense::Positive, Sense::Negative].map(|s| (a, s)))
        .filter_map(|(a, s)| run.lower(&Grid::new(phi, a.as_safe_arc().delta_from(phi, s), s, 256)))
        .fold(f64::INFINITY, f64::min);
    let chains = chains * scene.unit.vt() * env.lss();
    assert!(
        chains < 0.75 * b.upper,
        "node chains {chains} vs upper {}",
        b.upper
    );
}

/// The one wide bracket over `problems/` (diffdrive-corner, point 0 at the sharp vertex,
/// h = 225°, φ = 210°): at N = 256 alone its gap exceeds 10⁻² because the lower bound is
/// loose (the rod slides along the 35° corner's edge); the refinement to 4N closes it to
/// ≤ 10⁻², inside the N = 256 bracket, and consistent with an independent bracket at
/// N = 4096.
#[test]
fn wide_bracket_is_refined() {
    let p = crate::problem::fixture("diffdrive-corner");
    let scene = Scene::new(&p.environment, &p.kinematics).unwrap();
    let safe = [arc(0.0, 35.000_390_884_273_71)];
    let (h, phi) = (225f64.to_radians(), 210f64.to_radians());
    let at = |st: ObstacleSettings| {
        bracket(&scene.bracket(Vec2::zeros(), h, phi, &safe, &st).unwrap()).clone()
    };
    let gap = |b: &ObstacleBracket| (b.upper - b.lower) / b.upper;
    let plain = at(ObstacleSettings {
        refine_gap: f64::INFINITY,
        ..ObstacleSettings::default()
    });
    let refined = at(ObstacleSettings::default());
    let fine = at(ObstacleSettings {
        headings: 4096,
        refine_gap: f64::INFINITY,
        ..ObstacleSettings::default()
    });
    assert!(gap(&plain) > 1e-2, "{plain:?}");
    assert!(gap(&refined) <= 1e-2, "{refined:?}");
    assert!(refined.lower >= plain.lower && refined.upper <= plain.upper);
    assert!(refined.lower <= fine.upper && fine.lower <= refined.upper);
    // The loose side was the lower one: it moves most towards the N = 4096 bracket.
    assert!(refined.lower - plain.lower > 2.0 * (plain.upper - refined.upper));
}
