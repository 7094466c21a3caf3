use std::f64::consts::{FRAC_PI_2, PI};

use super::*;
use crate::bounds::Kinematics;
use crate::geometry::{PointLocation, RodConfig};
use crate::plane::Sense;
use crate::problem::{fixture as load, Problem};

fn v(x: f64, y: f64) -> Vec2 {
    Vec2::new(x, y)
}

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<Vec2> {
    vec![v(x0, y0), v(x1, y0), v(x1, y1), v(x0, y1)]
}

fn rotate(p: &[Vec2], angle: f64, shift: Vec2) -> Vec<Vec2> {
    let (s, c) = angle.sin_cos();
    p.iter()
        .map(|q| v(c * q.x - s * q.y, s * q.x + c * q.y) + shift)
        .collect()
}

fn counts(d: &Decomposition) -> (usize, usize, usize, &'static str) {
    (
        d.regions.len(),
        d.cells.len(),
        d.escapable(),
        d.decision.name(),
    )
}

const FILES: [&str; 6] = [
    "rectangle",
    "convex-corner",
    "nonconvex-corner",
    "pillar",
    "open-room",
    "corridor",
];

/// Rooms W × H with W, H > 2·Lss: in the middle the rod turns freely (1 region, 1 cell);
/// along each wall one strip with one blocked arc (4 × 1); in each corner the square within
/// Lss of both walls splits into the disc of radius Lss about the corner (the two blocked
/// arcs merge: 1 cell) and the rest (2 cells, one pointing into the corner). That is 13
/// regions and 17 cells; the four into-corner cells are escapable (entering the disc leaves
/// them no continuation) and nothing else follows.
#[test]
fn rooms_match_the_hand_count() {
    for (w, h) in [(6.0, 5.0), (2.5, 7.0)] {
        let env = Environment::new(1.0, Some(rect(0.0, 0.0, w, h)), vec![]).unwrap();
        let d = decompose(&env).unwrap();
        assert_eq!(counts(&d), (13, 17, 4, "strategy-may-exist"), "{w} × {h}");
        // Areas: the regions tile the room; each corner disc is a quarter of the unit disc
        // and the rest of its corner square holds the two-cell region.
        let total: f64 = d.regions.iter().map(|r| r.area).sum();
        assert!((total - w * h).abs() < 1e-9 * w * h);
        let corners = [v(0.0, 0.0), v(w, 0.0), v(w, h), v(0.0, h)];
        let in_disc = |p: Vec2| corners.iter().any(|c| (p - c).norm() < 1.0);
        let discs: Vec<f64> = d
            .regions
            .iter()
            .filter(|r| r.cells.len() == 1 && in_disc(r.representative))
            .map(|r| r.area)
            .collect();
        let zones: Vec<f64> = d
            .regions
            .iter()
            .filter(|r| r.cells.len() == 2)
            .map(|r| r.area)
            .collect();
        assert_eq!((discs.len(), zones.len()), (4, 4));
        for a in discs {
            assert!((a - PI / 4.0).abs() < 0.01, "disc area {a}");
        }
        for a in zones {
            assert!((a - (1.0 - PI / 4.0)).abs() < 0.01, "corner zone area {a}");
        }
        // The escapable cells point into the corners.
        for c in d.cells.iter().filter(|c| !c.alive) {
            let r = d.regions[c.region].representative;
            let corner = v(
                if r.x < w / 2.0 { 0.0 } else { w },
                if r.y < h / 2.0 { 0.0 } else { h },
            );
            let to = corner - r;
            assert!(c.arc.contains(to.y.atan2(to.x)), "cell {}", c.id);
            assert!((r - corner).norm() < 2f64.sqrt());
        }
    }
}

/// The seed's rectangle, and any W × H with Lss < H < 2·Lss < W: the middle column has three
/// bands (floor only, both walls, roof only: 1 + 2 + 1 cells). Each end column (within Lss of
/// the end wall) has the same bands; the outer two are cut by one corner circle (inside: the
/// blocked arcs merge, 1 cell; outside: 2), the middle one in four by the two corner
/// circles, which cross there (inside both 1, inside one 2 and 2, inside neither 3). That is
/// 3 + 2·(2 + 4 + 2) = 19 regions and 4 + 2·(3 + 8 + 3) = 32 cells. Every cell is escapable.
#[test]
fn narrow_rectangles_match_the_hand_count() {
    for (w, h) in [(5.0, 1.6), (6.0, 1.3)] {
        let env = Environment::new(1.0, Some(rect(0.0, 0.0, w, h)), vec![]).unwrap();
        let d = decompose(&env).unwrap();
        assert_eq!(counts(&d), (19, 32, 32, "no-strategy"), "{w} × {h}");
        // The seed's procedure stops at the first lost region: the middle band's two cells
        // go once their continuations into the end columns have gone (round 2).
        assert_eq!(d.first_loss_round(), Some(2));
    }
}

/// A square obstacle with corners more than 2·Lss apart: the far region (1), a strip along
/// each edge (4), and at each corner the disc of radius Lss split by the two edges'
/// extensions into three (12). One cell each; nothing is escapable.
#[test]
fn square_obstacle_matches_the_hand_count() {
    let env = Environment::new(1.0, None, vec![rect(0.0, 0.0, 4.0, 4.0)]).unwrap();
    let d = decompose(&env).unwrap();
    assert_eq!(counts(&d), (17, 17, 0, "strategy-may-exist"));
    // Exactly one region has the full circle: the far region.
    let full = d.cells.iter().filter(|c| c.arc.is_full()).count();
    assert_eq!(full, 1);
}

#[test]
fn the_empty_plane_is_one_region() {
    let env = Environment::new(1.0, None, vec![]).unwrap();
    let d = decompose(&env).unwrap();
    assert_eq!(counts(&d), (1, 1, 0, "strategy-may-exist"));
    assert!(d.cells[0].arc.is_full());
}

#[test]
fn counts_do_not_depend_on_orientation_or_position() {
    type Layout = (Option<Vec<Vec2>>, Vec<Vec<Vec2>>);
    let cases: Vec<Layout> = vec![
        (Some(rect(0.0, 0.0, 5.0, 1.6)), vec![]),
        (Some(rect(0.0, 0.0, 6.0, 5.0)), vec![]),
        (None, vec![rect(0.0, 0.0, 4.0, 4.0)]),
        (
            Some(rect(0.0, 0.0, 8.0, 6.0)),
            vec![rect(3.0, 2.0, 5.0, 4.0)],
        ),
    ];
    for (boundary, obstacles) in cases {
        let env = Environment::new(1.0, boundary.clone(), obstacles.clone()).unwrap();
        let base = counts(&decompose(&env).unwrap());
        for (angle, shift) in [(0.3, v(1.7, -0.4)), (0.7, v(-3.1, 2.2)), (2.0, v(0.0, 0.0))] {
            let env = Environment::new(
                1.0,
                boundary.as_ref().map(|b| rotate(b, angle, shift)),
                obstacles.iter().map(|o| rotate(o, angle, shift)).collect(),
            )
            .unwrap();
            let d = decompose(&env).unwrap();
            assert_eq!(counts(&d), base, "rotated by {angle}");
            assert_eq!(d.diagnostics.unsampled_labels, 0);
        }
    }
}

/// Issue 12's open property failure, at its root: the samples land at the same relative
/// places whatever the units. An obstacle edge 4e-9·Lss from a sample (the room in Lss = 1
/// units, then × 5.8e4 and moved by 5e10, near the property suite's case). Before the
/// decomposition worked in local units, the moved room's samples were placed, and the
/// on-boundary tolerance sized (64 ε times 5e10, 1.2e-8·Lss), in file coordinates: that
/// sample counted as on the obstacle and was dropped there, and kept in Lss units.
#[test]
fn samples_land_at_the_same_relative_places_in_any_units() {
    let settings = DecompositionSettings {
        samples_per_lss: 12.0,
        ..Default::default()
    };
    let room = rect(0.0, 0.0, 5.0, 3.0);
    let empty = Environment::new(1.0, Some(room.clone()), vec![]).unwrap();
    let at = decompose_with(&empty, &settings)
        .unwrap()
        .grid
        .point(30, 18);
    let hole = rect(at.x + 4e-9, at.y - 0.2, at.x + 0.4, at.y + 0.2);
    let (s, t) = (5.8e4, v(5e10, 5e10));
    let map = |p: &[Vec2]| p.iter().map(|&q| q * s + t).collect::<Vec<_>>();
    let env = Environment::new(1.0, Some(room.clone()), vec![hole.clone()]).unwrap();
    let moved = Environment::new(s, Some(map(&room)), vec![map(&hole)]).unwrap();
    let (d, d2) = (
        decompose_with(&env, &settings).unwrap(),
        decompose_with(&moved, &settings).unwrap(),
    );
    assert_eq!(d.grid.size, d2.grid.size);
    let k = 18 * d.grid.size.0 + 30;
    assert!(d.grid.region[k].is_some() && d2.grid.region[k].is_some());
    let kept = |d: &Decomposition| {
        d.grid
            .region
            .iter()
            .map(Option::is_some)
            .collect::<Vec<_>>()
    };
    assert_eq!(kept(&d), kept(&d2));
    assert_eq!(counts(&d), counts(&d2));
    // The result is in the file's units: the grid's points map back onto each other.
    let (p, p2) = (d.grid.point(30, 18), d2.grid.point(30, 18));
    assert!((p2 - (p * s + t)).norm() <= 1e-9 * s, "{p:?} {p2:?}");
    let area = |d: &Decomposition| d.regions.iter().map(|r| r.area).sum::<f64>();
    assert!((area(&d2) - area(&d) * s * s).abs() <= 1e-9 * area(&d) * s * s);
}

#[test]
fn problem_files_are_stable_under_doubled_resolution() {
    for name in FILES {
        let p = load(name);
        let s = DecompositionSettings::default();
        let a = decompose_with(&p.environment, &s).unwrap();
        let b = decompose_with(&p.environment, &s.doubled()).unwrap();
        assert_eq!(counts(&a), counts(&b), "{name}");
        assert_eq!(a.decision, b.decision, "{name}");
        assert_eq!(a.boundaries.len(), b.boundaries.len(), "{name}");
        assert_eq!(a.diagnostics.unsampled_labels, 0, "{name}");
        assert_eq!(b.diagnostics.unsampled_labels, 0, "{name}");
        // The same cells are eliminated: compare their labels.
        type Gone = Vec<(Option<Contact>, Option<Contact>, usize)>;
        let gone = |d: &Decomposition| -> Gone {
            let mut v: Vec<_> = d
                .cells
                .iter()
                .filter(|c| !c.alive)
                .map(|c| {
                    (
                        c.start_contact,
                        c.end_contact,
                        d.regions[c.region].cells.len(),
                    )
                })
                .collect();
            v.sort();
            v
        };
        assert_eq!(gone(&a), gone(&b), "{name}");
    }
}

/// splitmix64.
fn next(seed: &mut u64) -> u64 {
    *seed = seed.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *seed;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

#[test]
fn elimination_order_does_not_matter() {
    let mut seed = 42;
    let mut nontrivial = 0;
    for name in FILES {
        let p = load(name);
        let d = decompose(&p.environment).unwrap();
        let alive: Vec<bool> = d.cells.iter().map(|c| c.alive).collect();
        if alive.iter().any(|a| !a) {
            nontrivial += 1;
        }
        let n = d.cells.len();
        let mut orders: Vec<Vec<usize>> = vec![(0..n).collect(), (0..n).rev().collect()];
        for _ in 0..20 {
            let mut o: Vec<usize> = (0..n).collect();
            for i in (1..n).rev() {
                o.swap(i, (next(&mut seed) % (i as u64 + 1)) as usize);
            }
            orders.push(o);
        }
        for o in orders {
            assert_eq!(d.eliminate_in_order(&o), alive, "{name}");
        }
    }
    assert!(
        nontrivial >= 4,
        "only {nontrivial} files eliminate anything"
    );
}

#[test]
fn boundaries_lie_on_critical_curves() {
    for name in FILES {
        let p = load(name);
        let env = &p.environment;
        let curves = env.critical_curves(8);
        let d = decompose(env).unwrap();
        for b in &d.boundaries {
            for q in &b.points {
                let r = curves
                    .iter()
                    .map(|c| c.residual(env, *q))
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    r < 1e-6,
                    "{name}: boundary point {q:?} is {r} from every critical curve"
                );
            }
        }
    }
}

#[test]
fn boundary_sides_carry_their_regions_labels() {
    for name in ["pillar", "corridor"] {
        let p = load(name);
        let env = &p.environment;
        let d = decompose(env).unwrap();
        for b in &d.boundaries {
            for (side, region) in [(b.sides.0, b.regions.0), (b.sides.1, b.regions.1)] {
                let arcs = env.free_arcs(side);
                let r = &d.regions[region];
                assert_eq!(arcs.arcs().len(), r.cells.len(), "{name}");
                let labels: BTreeSet<(Option<Contact>, Option<Contact>)> = arcs
                    .arcs()
                    .iter()
                    .map(|a| (a.start_contact(), a.end_contact()))
                    .collect();
                for &k in &r.cells {
                    assert!(labels.contains(&(d.cells[k].start_contact, d.cells[k].end_contact)));
                }
            }
        }
    }
}

#[test]
fn initial_cells_are_found() {
    let p = load("rectangle");
    let d = decompose(&p.environment).unwrap();
    let i = p.initial.unwrap();
    let c = d
        .cell_of(&p.environment, i.target, i.rod_angle.unwrap())
        .unwrap();
    // The middle band, rod along the room: bounded by the rod's tip on the floor and roof.
    assert!(d.cells[c].arc.contains(0.0));
    assert!(!d.cells[c].alive);
    let p = load("corridor");
    let d = decompose(&p.environment).unwrap();
    let i = p.initial.unwrap();
    let c = d
        .cell_of(&p.environment, i.target, i.rod_angle.unwrap())
        .unwrap();
    assert!(d.cells[c].alive);
    // Blocked configurations have no cell.
    assert_eq!(d.cell_of(&p.environment, i.target, FRAC_PI_2), None);
}

#[test]
fn escape_points_of_the_examples() {
    // Convex corners: four reflex vertices, safe arcs pointing away.
    let p = load("convex-corner");
    let d = decompose(&p.environment).unwrap();
    let e = escape_points(&p.environment, &d, &p.escape_points);
    assert_eq!(e.len(), 4);
    assert!(e
        .iter()
        .all(|x| matches!(x.kind, EscapeKind::ReflexVertex { .. })));
    for x in &e {
        assert_eq!(x.safe_arcs.len(), 1);
        let a = x.safe_arcs[0];
        assert!((a.len() - FRAC_PI_2).abs() < 1e-12);
        // Its middle points from the corner away from the square's centre.
        let mid = 0.5 * (a.start() + a.end());
        let away = x.position - v(2.0, 2.0);
        assert!((crate::plane::wrap_pi(mid - away.y.atan2(away.x))).abs() < 1e-9);
    }
    // Concave corners: the into-corner cells escape across the corner circles; the safe
    // arcs there point out of the corner.
    let p = load("nonconvex-corner");
    let d = decompose(&p.environment).unwrap();
    let e = escape_points(&p.environment, &d, &p.escape_points);
    assert_eq!(e.len(), 4);
    for x in &e {
        let EscapeKind::EscapableCells { cells, .. } = &x.kind else {
            panic!("{:?}", x.kind)
        };
        assert_eq!(cells.len(), 1);
        let corner = v(
            if x.position.x < 3.0 { 0.0 } else { 6.0 },
            if x.position.y < 2.5 { 0.0 } else { 5.0 },
        );
        for q in &x.extent {
            assert!(((q - corner).norm() - 1.0).abs() < 1e-6);
        }
        let out = x.position - corner;
        assert!(x.safe_arcs.iter().any(|a| a.contains(out.y.atan2(out.x))));
        assert!(!x
            .safe_arcs
            .iter()
            .any(|a| a.contains((-out).y.atan2(-out.x))));
    }
    // Declared points keep their arc, or get the neighbourhood's.
    let text = std::fs::read_to_string(format!("{}/problems/pillar.toml", env!("CARGO_MANIFEST_DIR"))).unwrap()
        + "[[escape_points]]\nname = \"corner\"\nat = [3.0, 2.0]\n[[escape_points]]\nname = \"given\"\nat = [1.0, 1.0]\nsafe_arc_deg = [-45.0, 45.0]\n";
    let p = Problem::from_toml(&text, "pillar+").unwrap();
    let d = decompose(&p.environment).unwrap();
    let e = escape_points(&p.environment, &d, &p.escape_points);
    let corner = e
        .iter()
        .find(|x| {
            x.kind
                == EscapeKind::Declared {
                    name: "corner".into(),
                }
        })
        .unwrap();
    let vertex = e
        .iter()
        .find(|x| x.position == v(3.0, 2.0) && matches!(x.kind, EscapeKind::ReflexVertex { .. }))
        .unwrap();
    assert_eq!(corner.safe_arcs.len(), 1);
    assert!((corner.safe_arcs[0].start() - vertex.safe_arcs[0].start()).abs() < 1e-4);
    assert!((corner.safe_arcs[0].end() - vertex.safe_arcs[0].end()).abs() < 1e-4);
    let given = e
        .iter()
        .find(|x| {
            x.kind
                == EscapeKind::Declared {
                    name: "given".into(),
                }
        })
        .unwrap();
    assert!((given.safe_arcs[0].start() - 1.75 * PI).abs() < 1e-12);
}

#[test]
fn escape_distance_is_the_engines() {
    let p = load("convex-corner");
    let d = decompose(&p.environment).unwrap();
    let e = escape_points(&p.environment, &d, &p.escape_points);
    let k = p.kinematics;
    // Target 2 below the corner (4, 0) heading up at it, rod pointing left (180°): the safe
    // arc is 270°…360°, so θ₀ = 180° + 90° − 90° = 180° and the goal is θ ∈ [270°, 360°].
    let state = RodConfig::new(v(4.0, -2.0), PI);
    let a = assess(&k, &e, state).unwrap();
    let s = &a.statuses[1];
    assert!((s.distance - 2.0).abs() < 1e-12);
    let x = s.escape.as_ref().unwrap();
    let want = k.exact(
        PI,
        crate::bounds::Goal::Arc(crate::plane::SafeArc::new(1.5 * PI, 2.0 * PI).unwrap()),
    );
    assert!((x.exact.distance - want.distance).abs() < 1e-12);
    let (lo, up) = (x.socp_lower.unwrap(), x.socp_upper.unwrap());
    assert!(lo <= want.distance + 1e-12 && want.distance <= up + 1e-12);
    assert_eq!(s.within, 2.0 <= want.distance);
    // The locus: lower ≤ exact ≤ upper along every approach, and it passes through the
    // status's point when the approach is the same.
    let settings = ConditionSettings {
        locus_directions: 24,
        ..ConditionSettings::default()
    };
    let l = escape_locus(&k, &e, 1, PI, &settings).unwrap();
    assert_eq!(l.exact.len(), 24);
    for i in 0..24 {
        let r = |q: Vec2| (q - e[1].position).norm();
        assert!(
            r(l.socp_lower[i]) <= r(l.exact[i]) + 1e-9
                && r(l.exact[i]) <= r(l.socp_upper[i]) + 1e-9
        );
    }
    // Heading 90° is direction 6 of 24.
    assert!(((l.exact[6] - e[1].position).norm() - want.distance).abs() < 1e-12);
    // All loci at once: each point's locus, in order.
    let all = escape_loci(&k, &e, PI, &settings).unwrap();
    assert_eq!(all.len(), e.len());
    assert_eq!(all[1], l);
}

/// The seed's Fig. 1 situation at the corridor's mouth: the two corners of the mouth need
/// the rod on opposite sides (safe arcs 90°…180° and 180°…270° meet only at 180°).
#[test]
fn no_determinable_motion_at_the_corridor_mouth() {
    let p = load("corridor");
    let env = &p.environment;
    let d = decompose(env).unwrap();
    let e = escape_points(env, &d, &p.escape_points);
    // An observer only 25% faster than the target: escape distances of a quarter turn are
    // larger than the mouth's half-width.
    let slow = Kinematics::new(1.0, 1.25, 1.0).unwrap();
    // In the corridor just right of the mouth, rod pointing along it away from the room:
    // one corner needs a quarter turn up, the other a quarter turn down.
    let state = RodConfig::new(v(4.05, 2.0), 0.0);
    assert_eq!(env.locate(state.target), PointLocation::Free);
    assert!(env.is_free(state.target, state.phi));
    let a = assess(&slow, &e, state).unwrap();
    let mouth: Vec<usize> = e
        .iter()
        .enumerate()
        .filter(|(_, x)| matches!(x.kind, EscapeKind::ReflexVertex { .. }) && x.position.x == 4.0)
        .map(|(i, _)| i)
        .collect();
    assert_eq!(mouth.len(), 2);
    for &i in &mouth {
        assert!(a.statuses[i].within, "{:?}", a.statuses[i]);
    }
    match &a.motion {
        Motion::NoDeterminableMotion {
            escape_points,
            reason,
        } => {
            assert!(mouth.iter().all(|i| escape_points.contains(i)));
            assert_eq!(*reason, Incompatibility::DisjointSafeArcs);
        }
        other => panic!("{other:?}"),
    }
    // Deep in the corridor, with the file's speeds, nothing threatens: reactive motion.
    let k = p.kinematics;
    let a = assess(&k, &e, RodConfig::new(v(6.5, 2.0), 0.0)).unwrap();
    assert_eq!(a.motion, Motion::Reactive);
    // Elsewhere the motion follows the statuses: none within → reactive; one → its own
    // rotation.
    for (x, y, deg) in [
        (4.1, 1.35, 200.0),
        (3.0, 1.0, 0.0),
        (10.0, 2.0, 180.0),
        (8.6, 2.3, 300.0),
    ] {
        let state = RodConfig::new(v(x, y), f64::to_radians(deg));
        if !env.is_free(state.target, state.phi) {
            continue;
        }
        let a = assess(&k, &e, state).unwrap();
        let within: Vec<&EscapeStatus> = a.statuses.iter().filter(|s| s.within).collect();
        match (within.as_slice(), &a.motion) {
            ([], Motion::Reactive) => {}
            (
                [one],
                Motion::Rotate {
                    escape_points,
                    sense,
                    ..
                },
            ) => {
                assert_eq!(escape_points, &vec![one.point]);
                assert_eq!(*sense, one.escape.as_ref().unwrap().exact.sense);
            }
            (w, m) if w.len() >= 2 => assert!(!matches!(m, Motion::Reactive)),
            (w, m) => panic!("{} within but {m:?}", w.len()),
        }
    }
}

#[test]
fn compatible_rotations_are_merged() {
    let k = Kinematics::new(1.0, 2.0, 1.0).unwrap();
    let arc = |a: f64, b: f64| {
        let mut v = Vec::new();
        crate::geometry::intersect_arcs(
            &FreeArc::FULL,
            a.to_radians(),
            (b - a).to_radians(),
            &mut v,
        );
        v[0]
    };
    let point = |x: f64, a: FreeArc| EscapePoint {
        kind: EscapeKind::Declared {
            name: format!("{x}"),
        },
        position: v(x, 0.0),
        extent: vec![v(x, 0.0)],
        safe_arcs: vec![a],
    };
    let at = RodConfig::new(v(0.0, 0.0), 0.0);
    // Both need the rod turned positively to 100°, which both safe arcs start at: one
    // rotation serves both (late: the target is 0.3 from each).
    let pts = vec![
        point(0.3, arc(100.0, 120.0)),
        point(-0.3, arc(100.0, 200.0)),
    ];
    let a = assess(&k, &pts, at).unwrap();
    assert!(a.statuses.iter().all(|s| s.within));
    match a.motion {
        Motion::Rotate {
            escape_points,
            goal,
            sense,
            late,
        } => {
            assert_eq!(escape_points, vec![0, 1]);
            assert_eq!(sense, Sense::Positive);
            assert!(late);
            assert!((goal.start().to_degrees() - 100.0).abs() < 1e-9);
            assert!((goal.end().to_degrees() - 120.0).abs() < 1e-9);
        }
        other => panic!("{other:?}"),
    }
    // The second point alone would turn the other way (to 300° through 0°), faster: the
    // common goal costs it time it does not have.
    let pts = vec![
        point(0.3, arc(100.0, 120.0)),
        point(-0.3, arc(100.0, 300.0)),
    ];
    let a = assess(&k, &pts, at).unwrap();
    assert_eq!(
        a.statuses[1].escape.as_ref().unwrap().exact.sense,
        Sense::Negative
    );
    assert_eq!(
        a.motion,
        Motion::NoDeterminableMotion {
            escape_points: vec![0, 1],
            reason: Incompatibility::NoCommonRotation
        }
    );
    // Disjoint safe arcs.
    let pts = vec![point(0.3, arc(60.0, 90.0)), point(-0.3, arc(100.0, 200.0))];
    let a = assess(&k, &pts, at).unwrap();
    assert_eq!(
        a.motion,
        Motion::NoDeterminableMotion {
            escape_points: vec![0, 1],
            reason: Incompatibility::DisjointSafeArcs
        }
    );
    // Far from both: reactive.
    let a = assess(&k, &pts, RodConfig::new(v(0.0, 50.0), 0.0)).unwrap();
    assert_eq!(a.motion, Motion::Reactive);
}
