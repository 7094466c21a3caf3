//! Validation of polygons and layouts, and the segment-in-free-space test, on parry's
//! segment intersection and point-in-polygon predicates.

use std::fmt;

use parry2d_f64::shape::SegmentPointLocation;
use parry2d_f64::utils::{point_in_poly2d, segments_intersection2d, SegmentsIntersection};

use super::frame::ROUNDING;
use super::{pv, Environment, Frame, GeometrySettings, PointLocation};
use crate::plane::Vec2;

/// Why a polygon is not a valid simple polygon.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PolygonIssue {
    /// Fewer than three vertices.
    TooFewVertices {
        /// How many there are.
        count: usize,
    },
    /// Two vertices coincide.
    RepeatedVertex {
        /// The earlier vertex.
        first: usize,
        /// The later one, equal to it.
        second: usize,
    },
    /// A vertex lies on the line through its two neighbours (a straight or folded-back
    /// corner, including every vertex of a zero-area polygon).
    Collinear {
        /// The vertex.
        vertex: usize,
    },
    /// Two non-adjacent edges meet.
    SelfIntersecting {
        /// The earlier edge (edge j runs from vertex j to vertex j + 1).
        edge: usize,
        /// The later edge.
        other: usize,
    },
}

impl PolygonIssue {
    /// The vertex the issue is best reported at (for pointing at a line of a file).
    pub fn vertex(&self) -> Option<usize> {
        match *self {
            PolygonIssue::TooFewVertices { .. } => None,
            PolygonIssue::RepeatedVertex { second, .. } => Some(second),
            PolygonIssue::Collinear { vertex } => Some(vertex),
            PolygonIssue::SelfIntersecting { other, .. } => Some(other),
        }
    }
}

impl fmt::Display for PolygonIssue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            PolygonIssue::TooFewVertices { count } => {
                write!(f, "a polygon needs at least 3 vertices (got {count})")
            }
            PolygonIssue::RepeatedVertex { first, second } => {
                write!(f, "vertex {second} repeats vertex {first}")
            }
            PolygonIssue::Collinear { vertex } => write!(
                f,
                "vertex {vertex} is collinear with its neighbours (a degenerate corner: remove it)"
            ),
            PolygonIssue::SelfIntersecting { edge, other } => write!(
                f,
                "the polygon intersects itself: edge {edge} meets edge {other} (edge j runs from vertex j to vertex j+1)"
            ),
        }
    }
}

/// Why obstacles and boundary do not form a valid workspace.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LayoutIssue {
    /// Obstacle `obstacle` (0-based in file order) is not strictly inside the boundary.
    OutsideBoundary {
        /// Index into the obstacle list.
        obstacle: usize,
    },
    /// Two obstacles overlap, touch, or one contains the other.
    Overlap {
        /// The earlier obstacle (0-based).
        first: usize,
        /// The later one.
        second: usize,
    },
}

impl fmt::Display for LayoutIssue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            LayoutIssue::OutsideBoundary { obstacle } => write!(
                f,
                "obstacles[{obstacle}] is not strictly inside the boundary (it crosses, touches or lies outside it; model a wall-attached obstacle as part of the boundary)"
            ),
            LayoutIssue::Overlap { first, second } => write!(
                f,
                "obstacles[{second}] overlaps, touches or contains obstacles[{first}] (merge them into one polygon)"
            ),
        }
    }
}

/// `polygons` in the unit frame of all their vertices (translated to the lower corner of
/// their bounding box, divided by its largest side), with the rounding of their coordinates
/// in that frame: the checks then see O(1) numbers whatever the file's units and origin.
fn normalised(polygons: &[&[Vec2]]) -> (Vec<Vec<Vec2>>, f64) {
    let Some(frame) = Frame::of(polygons.iter().flat_map(|p| p.iter())) else {
        return (Vec::new(), 0.0);
    };
    let unit = polygons
        .iter()
        .map(|p| p.iter().map(|&v| frame.to_unit(v)).collect())
        .collect();
    (unit, ROUNDING * frame.magnitude / frame.length)
}

/// Checks that `v` is a simple polygon: at least three vertices, no repeated vertex, no
/// vertex collinear with its neighbours, no two non-adjacent edges meeting. Coordinates must
/// be finite (the caller checks). The tolerances are relative to the polygon's size (the
/// checks run in its unit frame), so the answer does not depend on the units or the origin.
pub fn check_polygon(v: &[Vec2], settings: &GeometrySettings) -> Option<PolygonIssue> {
    let n = v.len();
    if n < 3 {
        return Some(PolygonIssue::TooFewVertices { count: n });
    }
    let (unit, rounding) = normalised(&[v]);
    let v = unit[0].as_slice();
    // Well above the on-boundary tolerance, so that a target is never "on" two vertices.
    let same = 1e3 * settings.on_boundary.max(1e-15) + rounding;
    for j in 1..n {
        for i in 0..j {
            if (v[i] - v[j]).norm() <= same {
                return Some(PolygonIssue::RepeatedVertex {
                    first: i,
                    second: j,
                });
            }
        }
    }
    for j in 0..n {
        let (a, b, c) = (v[(j + n - 1) % n], v[j], v[(j + 1) % n]);
        let (d1, d2) = (b - a, c - b);
        let cross = d1.x * d2.y - d1.y * d2.x;
        if cross.abs() <= settings.collinear * d1.norm() * d2.norm() {
            return Some(PolygonIssue::Collinear { vertex: j });
        }
    }
    let eps = 1e-14 + rounding;
    for j in 2..n {
        for i in 0..j - 1 {
            if i == 0 && j == n - 1 {
                continue; // adjacent through vertex 0
            }
            let (a, b) = (v[i], v[i + 1]);
            let (c, d) = (v[j], v[(j + 1) % n]);
            if segments_intersection2d(pv(a), pv(b), pv(c), pv(d), eps).is_some() {
                return Some(PolygonIssue::SelfIntersecting { edge: i, other: j });
            }
        }
    }
    None
}

fn edges(v: &[Vec2]) -> impl Iterator<Item = (Vec2, Vec2)> + '_ {
    (0..v.len()).map(move |i| (v[i], v[(i + 1) % v.len()]))
}

fn polygons_meet(p: &[Vec2], q: &[Vec2], eps: f64) -> bool {
    edges(p).any(|(a, b)| {
        edges(q).any(|(c, d)| segments_intersection2d(pv(a), pv(b), pv(c), pv(d), eps).is_some())
    })
}

fn inside(poly: &[Vec2], p: Vec2) -> bool {
    let pts: Vec<_> = poly.iter().map(|&v| pv(v)).collect();
    point_in_poly2d(pv(p), &pts)
}

/// Checks the layout of valid polygons: every obstacle strictly inside the boundary (no
/// shared point), obstacles pairwise disjoint (no shared point, neither inside the other).
/// Keeping obstacles apart from each other and from the boundary keeps the free space
/// connected. The checks run in the unit frame of all the polygons (relative tolerances).
pub fn check_layout(boundary: Option<&[Vec2]>, obstacles: &[Vec<Vec2>]) -> Option<LayoutIssue> {
    let all: Vec<&[Vec2]> = boundary
        .into_iter()
        .chain(obstacles.iter().map(Vec::as_slice))
        .collect();
    let (mut unit, rounding) = normalised(&all);
    let eps = 1e-14 + rounding;
    let boundary = boundary.map(|_| unit.remove(0));
    let obstacles = unit;
    if let Some(b) = &boundary {
        for (i, o) in obstacles.iter().enumerate() {
            if polygons_meet(b, o, eps) || !inside(b, o[0]) {
                return Some(LayoutIssue::OutsideBoundary { obstacle: i });
            }
        }
    }
    for j in 1..obstacles.len() {
        for i in 0..j {
            let (p, q) = (&obstacles[i], &obstacles[j]);
            if polygons_meet(p, q, eps) || inside(p, q[0]) || inside(q, p[0]) {
                return Some(LayoutIssue::Overlap {
                    first: i,
                    second: j,
                });
            }
        }
    }
    None
}

fn location_param(loc: &SegmentPointLocation) -> f64 {
    match *loc {
        SegmentPointLocation::OnVertex(0) => 0.0,
        SegmentPointLocation::OnVertex(_) => 1.0,
        SegmentPointLocation::OnEdge([_, s]) => s,
    }
}

/// True when the closed segment [a, b] stays in the closure of the free space: both ends
/// are not forbidden and, between consecutive points where it meets an edge, its midpoint
/// is not forbidden either. Exact up to the on-boundary tolerance.
pub(crate) fn segment_in_closure(env: &Environment, a: Vec2, b: Vec2) -> bool {
    if env.locate(a) == PointLocation::Forbidden || env.locate(b) == PointLocation::Forbidden {
        return false;
    }
    // In the environment's unit frame, where parry's absolute tolerances are relative ones.
    let frame = env.frame();
    let (a1, b1) = (frame.to_unit(a), frame.to_unit(b));
    let eps = 1e-14 + ROUNDING * frame.magnitude / frame.length.max(f64::MIN_POSITIVE);
    let mut ts = vec![0.0, 1.0];
    for (_, poly) in env.polygons() {
        for (c, d) in edges(poly.vertices()) {
            let (c, d) = (frame.to_unit(c), frame.to_unit(d));
            match segments_intersection2d(pv(a1), pv(b1), pv(c), pv(d), eps) {
                Some(SegmentsIntersection::Point { loc1, .. }) => ts.push(location_param(&loc1)),
                Some(SegmentsIntersection::Segment {
                    first_loc1,
                    second_loc1,
                    ..
                }) => {
                    ts.push(location_param(&first_loc1));
                    ts.push(location_param(&second_loc1));
                }
                None => {}
            }
        }
    }
    ts.sort_by(f64::total_cmp);
    ts.dedup();
    ts.windows(2).all(|w| {
        let m = a + (b - a) * (0.5 * (w[0] + w[1]));
        env.locate(m) != PointLocation::Forbidden
    })
}
