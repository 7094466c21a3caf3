use super::*;
use crate::plane::{unit, wrap_2pi};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

fn v(x: f64, y: f64) -> Vec2 {
    Vec2::new(x, y)
}

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<Vec2> {
    vec![v(x0, y0), v(x1, y0), v(x1, y1), v(x0, y1)]
}

fn deg(a: f64) -> f64 {
    a.to_radians()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-9
}

fn vertex(polygon: usize, index: usize) -> Option<Contact> {
    Some(Contact::Vertex { polygon, index })
}

fn edge(polygon: usize, index: usize) -> Option<Contact> {
    Some(Contact::Edge { polygon, index })
}

#[test]
fn open_plane_is_a_full_circle() {
    let env = Environment::new(1.0, None, vec![rect(0.0, 0.0, 1.0, 1.0)]).unwrap();
    let a = env.free_arcs(v(5.0, 5.0));
    assert_eq!(a.location(), PointLocation::Free);
    assert_eq!(a.arcs(), &[FreeArc::FULL]);
    assert!(a.arcs()[0].is_full());
}

#[test]
fn room_wall_contacts() {
    // Target 0.5 from the floor of a 4 × 2 room: blocked within 60° of straight down.
    let env = Environment::new(1.0, Some(rect(0.0, 0.0, 4.0, 2.0)), vec![]).unwrap();
    let a = env.free_arcs(v(2.0, 0.5));
    assert_eq!(a.arcs().len(), 1);
    let arc = a.arcs()[0];
    assert!(close(arc.start(), deg(330.0)) && close(arc.end(), deg(570.0)));
    assert_eq!(arc.start_contact(), edge(0, 0));
    assert_eq!(arc.end_contact(), edge(0, 0));
    // Near the corner (0.3, 0.4): floor and left wall blocked arcs merge (|corner| < 1).
    let a = env.free_arcs(v(0.3, 0.4));
    assert_eq!(a.arcs().len(), 1);
    assert_eq!(a.arcs()[0].start_contact(), edge(0, 0));
    assert_eq!(a.arcs()[0].end_contact(), edge(0, 3));
    // Corner square but outside the corner circle: two arcs, one into the corner.
    let a = env.free_arcs(v(0.8, 0.8));
    assert_eq!(a.arcs().len(), 2);
    let into = a.arc_containing(deg(225.0)).unwrap();
    assert_eq!(into.start_contact(), edge(0, 3));
    assert_eq!(into.end_contact(), edge(0, 0));
    // The into-corner arc: rod tip on the left wall at angle 180° + acos(0.8), on the floor
    // at 270° − acos(0.8).
    let c = 0.8f64.acos();
    assert!(close(into.start(), PI + c) && close(into.end(), 1.5 * PI - c));
}

#[test]
fn convex_obstacle_corner_gives_vertex_contacts() {
    // Square obstacle [0, 2]²; target beside its bottom edge, right of the corner's
    // extension x = 0: the left edge hides behind the corner.
    let env = Environment::new(1.0, None, vec![rect(0.0, 0.0, 2.0, 2.0)]).unwrap();
    let p = v(0.3, -0.5);
    let a = env.free_arcs(p);
    assert_eq!(a.arcs().len(), 1);
    let arc = a.arcs()[0];
    // Free from the rod grazing vertex 0 (the corner) round to the rod's tip on the bottom
    // edge, 30° above the x axis (sin 30° = 0.5).
    assert_eq!(arc.start_contact(), vertex(1, 0));
    assert_eq!(arc.end_contact(), edge(1, 0));
    let corner = v(0.0, 0.0) - p;
    assert!(close(arc.start(), wrap_2pi(corner.y.atan2(corner.x))));
    assert!(close(arc.end(), deg(390.0)));
    // Below-left of the corner (the diagonal region) both edges show: tips on both.
    let a = env.free_arcs(v(-0.2, -0.5));
    assert_eq!(a.arcs().len(), 1);
    assert_eq!(a.arcs()[0].start_contact(), edge(1, 3));
    assert_eq!(a.arcs()[0].end_contact(), edge(1, 0));
}

#[test]
fn target_on_edge_and_vertex() {
    let env = Environment::new(1.0, None, vec![rect(0.0, 0.0, 2.0, 2.0)]).unwrap();
    // On the bottom edge: the lower half-plane is free, ends along the edge.
    let a = env.free_arcs(v(1.0, 0.0));
    assert_eq!(a.location(), PointLocation::OnBoundary);
    assert_eq!(a.arcs().len(), 1);
    assert!(close(a.arcs()[0].start(), PI) && close(a.arcs()[0].end(), TAU));
    assert!(a.contains(deg(270.0)) && !a.contains(deg(90.0)));
    // On the corner: the 270° outside the obstacle is free.
    let a = env.free_arcs(v(0.0, 0.0));
    assert_eq!(a.arcs().len(), 1);
    assert!(close(a.arcs()[0].start(), deg(90.0)) && close(a.arcs()[0].end(), TAU));
    // Inside: nothing.
    let a = env.free_arcs(v(1.0, 1.0));
    assert_eq!(a.location(), PointLocation::Forbidden);
    assert!(a.is_empty());
    assert!(env.free_arcs(v(f64::NAN, 0.0)).is_empty());
}

#[test]
fn no_rod_fits_in_a_small_room() {
    let env = Environment::new(1.0, Some(rect(0.0, 0.0, 0.6, 0.6)), vec![]).unwrap();
    let a = env.free_arcs(v(0.3, 0.3));
    assert_eq!(a.location(), PointLocation::Free);
    assert!(a.is_empty());
    // Outside the boundary: forbidden.
    assert_eq!(
        env.free_arcs(v(2.0, 2.0)).location(),
        PointLocation::Forbidden
    );
    assert_eq!(env.locate(v(0.7, 0.3)), PointLocation::Forbidden);
    assert_eq!(env.locate(v(0.6, 0.3)), PointLocation::OnBoundary);
}

#[test]
fn orientation_does_not_matter() {
    let mut cw = rect(0.0, 0.0, 2.0, 2.0);
    cw.reverse();
    let a = Environment::new(
        1.0,
        Some(rect(-3.0, -3.0, 5.0, 5.0)),
        vec![rect(0.0, 0.0, 2.0, 2.0)],
    )
    .unwrap();
    let mut boundary_cw = rect(-3.0, -3.0, 5.0, 5.0);
    boundary_cw.reverse();
    let b = Environment::new(1.0, Some(boundary_cw), vec![cw]).unwrap();
    for p in [v(-0.3, -0.4), v(1.0, -0.5), v(-2.5, 4.6), v(2.5, 2.5)] {
        let (x, y) = (a.free_arcs(p), b.free_arcs(p));
        assert_eq!(x.arcs().len(), y.arcs().len(), "{p:?}");
        for (s, t) in x.arcs().iter().zip(y.arcs()) {
            assert!(
                close(s.start(), t.start()) && close(s.end(), t.end()),
                "{p:?}"
            );
        }
    }
}

#[test]
fn arcs_wrap_through_zero() {
    // Obstacle to the left and right of the target: two arcs, up and down; the one through
    // 0 is absent and the others do not wrap wrongly.
    let env = Environment::new(
        1.0,
        None,
        vec![rect(0.5, -2.0, 1.0, 2.0), rect(-1.0, -2.0, -0.5, 2.0)],
    )
    .unwrap();
    let a = env.free_arcs(v(0.0, 0.0));
    assert_eq!(a.arcs().len(), 2);
    assert!(a.contains(deg(90.0)) && a.contains(deg(270.0)));
    assert!(!a.contains(0.0) && !a.contains(PI));
    // Only the right obstacle: one arc that wraps through 180°, start in [0, 2π).
    let env = Environment::new(1.0, None, vec![rect(0.5, -2.0, 1.0, 2.0)]).unwrap();
    let a = env.free_arcs(v(0.0, 0.0));
    assert_eq!(a.arcs().len(), 1);
    let arc = a.arcs()[0];
    assert!(close(arc.start(), deg(60.0)) && close(arc.end(), deg(300.0)));
    // Only the left one: the arc passes through 0 (start in (0, 2π), end beyond 2π).
    let env = Environment::new(1.0, None, vec![rect(-1.0, -2.0, -0.5, 2.0)]).unwrap();
    let arc = env.free_arcs(v(0.0, 0.0)).arcs()[0];
    assert!(close(arc.start(), deg(240.0)) && close(arc.end(), deg(480.0)));
    assert!(arc.contains(0.0));
}

#[test]
fn overlaps_and_intersections() {
    let a = FreeArc {
        start: deg(350.0),
        end: deg(370.0),
        start_contact: None,
        end_contact: None,
    };
    let b = FreeArc {
        start: deg(5.0),
        end: deg(20.0),
        start_contact: None,
        end_contact: None,
    };
    assert!(close(a.overlap(&b), deg(5.0)));
    assert!(close(b.overlap(&a), deg(5.0)));
    assert!(close(a.overlap(&FreeArc::FULL), deg(20.0)));
    let far = FreeArc {
        start: deg(100.0),
        end: deg(200.0),
        ..b
    };
    assert_eq!(a.overlap(&far), 0.0);
    // An arc overlapping another near both of its ends.
    let big = FreeArc {
        start: deg(5.0),
        end: deg(355.0),
        ..b
    };
    assert!(close(a.overlap(&big), deg(10.0)));
    let mut out = Vec::new();
    intersect_arcs(&big, deg(350.0), deg(20.0), &mut out);
    assert_eq!(out.len(), 2);
    let total: f64 = out.iter().map(FreeArc::len).sum();
    assert!(close(total, deg(10.0)));
    // Touching at a point is no overlap.
    let touching = FreeArc {
        start: deg(10.0),
        end: deg(90.0),
        ..b
    };
    assert_eq!(a.overlap(&touching), 0.0);
}

#[test]
fn safe_arc_of_a_convex_corner() {
    // Square obstacle corner at the origin: the safe wedge points away, 180°…270°.
    let env = Environment::new(1.0, None, vec![rect(0.0, 0.0, 2.0, 2.0)]).unwrap();
    let reflex = env.reflex_vertices();
    assert_eq!(reflex.len(), 4);
    assert!(reflex.iter().all(|r| close(r.free_angle, 1.5 * PI)));
    let safe = env.vertex_safe_arcs(&reflex[0]);
    assert_eq!(safe.len(), 1);
    assert!(close(safe[0].start(), PI) && close(safe[0].end(), 1.5 * PI));
    // The safe arc is free at every target position near the corner (brute force).
    for k in 0..360 {
        let p = v(0.0, 0.0) + unit(deg(k as f64)) * 1e-4;
        if env.locate(p) != PointLocation::Free {
            continue;
        }
        for j in 0..=90 {
            let phi = deg(180.0 + j as f64);
            assert!(env.is_free(p, phi), "{k}° {phi}");
        }
    }
    // A room has no reflex vertices; an L-shaped room has one.
    let room = Environment::new(1.0, Some(rect(0.0, 0.0, 4.0, 4.0)), vec![]).unwrap();
    assert!(room.reflex_vertices().is_empty());
    let l_room = vec![
        v(0.0, 0.0),
        v(4.0, 0.0),
        v(4.0, 2.0),
        v(2.0, 2.0),
        v(2.0, 4.0),
        v(0.0, 4.0),
    ];
    let env = Environment::new(1.0, Some(l_room), vec![]).unwrap();
    let r = env.reflex_vertices();
    assert_eq!(r.len(), 1);
    assert_eq!(
        r[0].contact,
        Contact::Vertex {
            polygon: 0,
            index: 3
        }
    );
    let safe = env.vertex_safe_arcs(&r[0]);
    assert!(close(safe[0].start(), PI) && close(safe[0].end(), 1.5 * PI));
}

#[test]
fn validation_rules() {
    let s = GeometrySettings::default();
    assert_eq!(
        check_polygon(&[v(0.0, 0.0), v(1.0, 0.0)], &s),
        Some(PolygonIssue::TooFewVertices { count: 2 })
    );
    assert_eq!(
        check_polygon(&[v(0.0, 0.0), v(1.0, 0.0), v(1.0, 1.0), v(1.0, 0.0)], &s),
        Some(PolygonIssue::RepeatedVertex {
            first: 1,
            second: 3
        })
    );
    assert_eq!(
        check_polygon(&[v(0.0, 0.0), v(1.0, 0.0), v(2.0, 0.0), v(1.0, 1.0)], &s),
        Some(PolygonIssue::Collinear { vertex: 1 })
    );
    // Bow tie.
    assert!(matches!(
        check_polygon(&[v(0.0, 0.0), v(1.0, 1.0), v(1.0, 0.0), v(0.0, 1.0)], &s),
        Some(PolygonIssue::SelfIntersecting { .. })
    ));
    assert_eq!(check_polygon(&rect(0.0, 0.0, 1.0, 1.0), &s), None);
    let b = rect(0.0, 0.0, 10.0, 10.0);
    assert_eq!(
        check_layout(Some(&b), &[rect(9.0, 9.0, 11.0, 11.0)]),
        Some(LayoutIssue::OutsideBoundary { obstacle: 0 })
    );
    assert_eq!(
        check_layout(Some(&b), &[rect(20.0, 20.0, 21.0, 21.0)]),
        Some(LayoutIssue::OutsideBoundary { obstacle: 0 })
    );
    // Touching the boundary is not allowed either.
    assert_eq!(
        check_layout(Some(&b), &[rect(0.0, 2.0, 1.0, 3.0)]),
        Some(LayoutIssue::OutsideBoundary { obstacle: 0 })
    );
    assert_eq!(
        check_layout(
            Some(&b),
            &[rect(1.0, 1.0, 3.0, 3.0), rect(2.0, 2.0, 4.0, 4.0)]
        ),
        Some(LayoutIssue::Overlap {
            first: 0,
            second: 1
        })
    );
    assert_eq!(
        check_layout(None, &[rect(1.0, 1.0, 5.0, 5.0), rect(2.0, 2.0, 3.0, 3.0)]),
        Some(LayoutIssue::Overlap {
            first: 0,
            second: 1
        })
    );
    assert_eq!(
        check_layout(
            Some(&b),
            &[rect(1.0, 1.0, 3.0, 3.0), rect(4.0, 4.0, 5.0, 5.0)]
        ),
        None
    );
    assert!(Environment::new(0.0, None, vec![]).is_err());
    let e = Environment::new(
        1.0,
        None,
        vec![vec![v(0.0, 0.0), v(1.0, 0.0), v(2.0, 0.0), v(1.0, 1.0)]],
    )
    .unwrap_err()
    .to_string();
    assert_eq!(e, "obstacles[0] is not a simple polygon: vertex 1 is collinear with its neighbours (a degenerate corner: remove it) (got 4 vertices)");
    let bad = GeometrySettings {
        on_boundary: f64::NAN,
        ..GeometrySettings::default()
    };
    assert!(Environment::with_settings(1.0, None, vec![], bad).is_err());
    assert!(Environment::new(
        1.0,
        None,
        vec![vec![v(0.0, 0.0), v(f64::INFINITY, 0.0), v(0.0, 1.0)]]
    )
    .is_err());
}

#[test]
fn segments_in_free_space() {
    let env = Environment::new(
        1.0,
        Some(rect(0.0, 0.0, 10.0, 10.0)),
        vec![rect(4.0, 4.0, 6.0, 6.0)],
    )
    .unwrap();
    assert!(env.segment_is_free(v(1.0, 1.0), v(9.0, 1.0)));
    assert!(!env.segment_is_free(v(1.0, 5.0), v(9.0, 5.0)));
    // Along an obstacle edge and through its corners: allowed.
    assert!(env.segment_is_free(v(3.0, 4.0), v(7.0, 4.0)));
    // Corner to corner through the inside: not allowed, although no edge is crossed.
    assert!(!env.segment_is_free(v(4.0, 4.0), v(6.0, 6.0)));
    assert!(!env.segment_is_free(v(5.0, 1.0), v(5.0, 11.0)));
}

/// Deterministic uniform numbers in [0, 1) (splitmix64).
fn rng(seed: &mut u64) -> f64 {
    *seed = seed.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *seed;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
}

#[test]
fn sweeps_agree_with_dense_sampling() {
    let env = Environment::new(
        1.0,
        Some(rect(0.0, 0.0, 6.0, 4.0)),
        vec![
            rect(2.0, 1.5, 3.0, 2.5),
            vec![v(4.0, 1.0), v(5.0, 1.2), v(4.5, 2.0)],
        ],
    )
    .unwrap();
    let mut seed = 7;
    let (mut free, mut blocked) = (0, 0);
    for _ in 0..3000 {
        let p0 = v(6.0 * rng(&mut seed), 4.0 * rng(&mut seed));
        let phi0 = TAU * rng(&mut seed);
        if !env.is_free(p0, phi0) {
            continue;
        }
        let step = 0.3 * rng(&mut seed);
        let p1 = p0 + unit(TAU * rng(&mut seed)) * step;
        let phi1 = phi0 + (rng(&mut seed) - 0.5) * 1.2;
        let (c0, c1) = (RodConfig::new(p0, phi0), RodConfig::new(p1, phi1));
        let dense_first = (0..=4000).map(|k| k as f64 / 4000.0).find(|&t| {
            let p = p0 + (p1 - p0) * t;
            !env.is_free(p, phi0 + (phi1 - phi0) * t)
        });
        match env.sweep(c0, c1) {
            SweepOutcome::Free => {
                free += 1;
                assert!(
                    dense_first.is_none(),
                    "sweep free but blocked at {dense_first:?}: {c0:?} → {c1:?}"
                );
            }
            SweepOutcome::Blocked { at } => {
                blocked += 1;
                // Nothing is blocked before the reported time, and the rod is blocked
                // right after it.
                assert!(
                    dense_first.is_none_or(|f| f >= at - 1e-9),
                    "sweep blocked at {at}, dense sampling earlier at {dense_first:?}: {c0:?} → {c1:?}"
                );
                let after = (1..=200).any(|k| {
                    let t = (at + 1e-8 * k as f64).min(1.0);
                    !env.is_free(p0 + (p1 - p0) * t, phi0 + (phi1 - phi0) * t)
                });
                assert!(after, "not blocked right after {at}: {c0:?} → {c1:?}");
            }
        }
    }
    assert!(free > 300 && blocked > 300, "free {free} blocked {blocked}");
}

#[test]
fn sweep_allows_sliding_contact() {
    // The rod lying along the floor while the target slides along it: a contact all along.
    let env = Environment::new(1.0, Some(rect(0.0, 0.0, 6.0, 4.0)), vec![]).unwrap();
    let c0 = RodConfig::new(v(1.0, 0.0), 0.0);
    let c1 = RodConfig::new(v(3.0, 0.0), 0.0);
    assert_eq!(env.sweep(c0, c1), SweepOutcome::Free);
    // The same motion with the rod tilted into the floor is blocked from the start.
    let c0 = RodConfig::new(v(1.0, 0.0), -0.1);
    assert_eq!(env.sweep(c0, c1), SweepOutcome::Blocked { at: 0.0 });
    // Turning the rod from up to down at 0.5 above the floor hits the floor.
    let c0 = RodConfig::new(v(3.0, 0.5), FRAC_PI_2);
    let c1 = RodConfig::new(v(3.0, 0.5), FRAC_PI_2 + PI);
    match env.sweep(c0, c1) {
        SweepOutcome::Blocked { at } => {
            // The tip reaches the floor at φ = 210°: 120° into a 180° turn.
            assert!((at - 120.0 / 180.0).abs() < 1e-9, "{at}");
        }
        SweepOutcome::Free => panic!("turning through the floor is not free"),
    }
}

#[test]
fn critical_curves_of_a_square() {
    let env = Environment::new(1.0, None, vec![rect(0.0, 0.0, 3.0, 3.0)]).unwrap();
    let curves = env.critical_curves(32);
    let count = |f: fn(&CurveKind) -> bool| curves.iter().filter(|c| f(&c.kind)).count();
    assert_eq!(count(|k| matches!(k, CurveKind::ReachLine { .. })), 4);
    assert_eq!(count(|k| matches!(k, CurveKind::VertexCircle { .. })), 4);
    assert_eq!(count(|k| matches!(k, CurveKind::EdgeExtension { .. })), 8);
    // Vertices 3 apart: no vertex pairs, no conchoid (no edge within Lss of a far vertex).
    assert_eq!(count(|k| matches!(k, CurveKind::VertexPair { .. })), 0);
    assert_eq!(count(|k| matches!(k, CurveKind::Conchoid { .. })), 0);
    // Reach lines lie outside (free side) at distance 1.
    let bottom = curves
        .iter()
        .find(|c| {
            c.kind
                == CurveKind::ReachLine {
                    edge: Contact::Edge {
                        polygon: 1,
                        index: 0,
                    },
                }
        })
        .unwrap();
    assert!(close(bottom.points[0].y, -1.0));
    assert!(close(bottom.residual(&env, v(1.5, -1.0)), 0.0));
}

#[test]
fn fast_location_agrees_with_the_free_arcs() {
    // `locate` mirrors the location part of the free-arc query; check them against each other
    // on points scattered over a room with two obstacles, many of them on edges and vertices.
    let tri = vec![v(5.0, 1.0), v(7.0, 1.5), v(5.5, 3.0)];
    let env = Environment::new(
        1.0,
        Some(rect(0.0, 0.0, 8.0, 5.0)),
        vec![rect(1.0, 1.0, 3.0, 2.0), tri.clone()],
    )
    .unwrap();
    let mut seed = 7u64;
    let mut rnd = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let corners: Vec<Vec2> = rect(0.0, 0.0, 8.0, 5.0)
        .into_iter()
        .chain(rect(1.0, 1.0, 3.0, 2.0))
        .chain(tri)
        .collect();
    let mut kinds = [0usize; 3];
    for k in 0..20_000 {
        let p = match k % 4 {
            0 => corners[(rnd() * corners.len() as f64) as usize % corners.len()],
            1 => {
                // On an edge of the rectangle obstacle.
                v(1.0 + 2.0 * rnd(), 2.0)
            }
            _ => v(-0.5 + 9.0 * rnd(), -0.5 + 6.0 * rnd()),
        };
        let fast = env.locate(p);
        assert_eq!(fast, env.free_arcs(p).location(), "{p:?}");
        kinds[fast as usize] += 1;
    }
    assert!(kinds.iter().all(|&n| n > 100), "{kinds:?}");
}
