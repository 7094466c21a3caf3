use std::f64::consts::FRAC_PI_2;

use super::*;
use crate::game::{
    antagonistic_to_arc, fixed_sense_with, AntagonisticSettings, FixedSenseSettings,
};
use crate::geometry::intersect_arcs;
use crate::obstacle::ObstacleSettings;

fn arc(start_deg: f64, end_deg: f64) -> FreeArc {
    let (s, e) = (start_deg.to_radians(), end_deg.to_radians());
    let mut v = Vec::new();
    intersect_arcs(&FreeArc::FULL, s, e - s, &mut v);
    v.pop().unwrap()
}

fn rect(x0: f64, y0: f64, x1: f64, y1: f64, scale: f64) -> Vec<Vec2> {
    [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
        .iter()
        .map(|&(x, y)| Vec2::new(x, y) * scale)
        .collect()
}

/// The search's settings, small enough for a test (the same for both searches compared).
fn quick() -> WallSettings {
    WallSettings {
        search: AntagonisticSettings {
            rounds: 3,
            bisection: 16,
            ..AntagonisticSettings::default()
        },
        ..WallSettings::default()
    }
}

/// The bound among walls for the straight approach to `e` with heading `h` and rod `phi`,
/// the straight run's bound from the obstacle bracket, seeded as `vigil game FILE
/// --compare` seeds it; with the free-space fixed-sense result.
fn among_walls(
    scene: &Scene,
    e: Vec2,
    h: f64,
    phi: f64,
    safe: &[FreeArc],
    reach: f64,
) -> (WallAntagonistic, f64, crate::game::FixedSense) {
    let kin = scene.kinematics();
    let o = scene
        .bracket(e, h, phi, safe, &ObstacleSettings::default())
        .unwrap();
    let straight = o.lower().unwrap();
    let delta = safe[0].as_safe_arc().delta_from(phi, Sense::Positive);
    let theta0 = phi + FRAC_PI_2 - h;
    let fixed = fixed_sense_with(kin, theta0, delta, &FixedSenseSettings::default()).unwrap();
    let seed = Seed {
        path: &fixed.path,
        distance: None,
    };
    let approach = WallApproach {
        point: e,
        heading: h,
        phi,
        safe,
        straight,
        reach,
    };
    let w = antagonistic_among_walls(scene, &approach, &[seed], &quick()).unwrap();
    (w, straight, fixed)
}

/// An obstacle far from everything gives the free-space antagonistic bound (to 1e-9
/// relative), for several approaches: the chain never wins where the free-space
/// clairvoyant time does not, and every candidate is a legal play.
#[test]
fn far_obstacle_gives_the_free_space_bound() {
    let kin = Kinematics::new(0.6, 1.0, 1.0).unwrap();
    let env = Environment::new(1.0, None, vec![rect(200.0, 200.0, 201.0, 203.0, 1.0)]).unwrap();
    let scene = Scene::new(&env, &kin).unwrap();
    let safe = [arc(20.0, 80.0)];
    let e = Vec2::new(1.0, 2.0);
    for (h, phi) in [(0.37, 2.2), (2.5, 4.0), (4.4, 0.1)] {
        let (w, straight, fixed) = among_walls(&scene, e, h, phi, &safe, f64::INFINITY);
        let delta = safe[0].as_safe_arc().delta_from(phi, Sense::Positive);
        let theta0 = phi + FRAC_PI_2 - h;
        let free = antagonistic_to_arc(
            &kin,
            theta0,
            delta,
            safe[0].len(),
            &fixed.path,
            &quick().search,
        )
        .unwrap();
        assert!(
            (w.lower - free.lower).abs() <= 1e-9 * free.lower,
            "h {h} φ {phi}: walls {} free {}",
            w.lower,
            free.lower
        );
        assert!(w.lower >= straight);
        // The path ends at E and starts on the approach ray at the bound's distance.
        let (p0, pn) = (w.path[0], w.path[w.path.len() - 1]);
        assert!((pn[0] - e.x).abs() < 1e-9 && (pn[1] - e.y).abs() < 1e-9);
        let d = Vec2::new(p0[0], p0[1]) - e;
        assert!((d.norm() - w.lower).abs() < 1e-6 * w.lower, "{d:?}");
        assert!((d.normalize() + crate::plane::unit(h)).norm() < 1e-6);
    }
}

/// Beside a wall that blocks the short sense (the obstacle tests' scene): the bound is never
/// below the straight run's obstacle lower end, every vertex of its path is in free space,
/// and it is the same in millimetres (× 1000, to 1e-9).
#[test]
fn wall_scene_bound_is_legal_and_unit_free() {
    let safe = [arc(280.0, 290.0)];
    let (h, phi) = (FRAC_PI_2, 70f64.to_radians());
    let mut out = Vec::new();
    for scale in [1.0, 1000.0] {
        let env = Environment::new(scale, None, vec![rect(0.5, -50.0, 0.7, 50.0, scale)]).unwrap();
        let kin = Kinematics::new(0.5 * scale, scale, scale).unwrap();
        let scene = Scene::new(&env, &kin).unwrap();
        let (w, straight, _) = among_walls(&scene, Vec2::zeros(), h, phi, &safe, 20.0 * scale);
        assert!(w.lower >= straight, "{} < {straight}", w.lower);
        for p in w.path.windows(2) {
            let (a, b) = (Vec2::new(p[0][0], p[0][1]), Vec2::new(p[1][0], p[1][1]));
            assert!(env.segment_is_free(a, b), "{:?}", w.path);
        }
        eprintln!(
            "scale {scale}: walls {} straight {straight} path {:?}",
            w.lower, w.path
        );
        out.push(w.lower / scale);
    }
    assert!((out[0] - out[1]).abs() <= 1e-9 * out[0], "{out:?}");
}
