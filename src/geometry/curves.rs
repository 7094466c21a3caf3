//! The candidate critical curves (docs/design.md §4): every curve across which the structure of
//! the free arcs — and so the label of a target position — can change.
//!
//! The ends of a blocked arc B_e(p) are of two kinds: the rod through a vertex (angle of
//! v − p, when |v − p| ≤ Lss) or the rod's far end on the edge. The free-arc labels change
//! only when a blocked arc appears or vanishes, when an end changes kind, or when two ends of
//! different blocked arcs pass each other. That happens on
//!
//! * **reach lines**: the lines at distance Lss from an edge, on its free side;
//! * **vertex circles**: radius Lss about a vertex (a vertex enters reach);
//! * **edge extensions**: the edge's line beyond a vertex, up to Lss from it (the edge's
//!   blocked arc shrinks to nothing);
//! * **vertex pairs**: the line through two vertices less than Lss apart, beyond the nearer
//!   one while both are in reach (two vertex ends coincide);
//! * **conchoids** of a vertex v and an edge e: target positions where the rod through v
//!   ends exactly on e, p = q − Lss·(q − v)/|q − v| for q ∈ e (a vertex end meets a
//!   far-end end). Two far-end ends meet only where two edges meet, on a vertex circle.
//!
//! Only the free side of an edge matters: a ray reaching an edge from its forbidden side has
//! already crossed another edge.

use std::f64::consts::TAU;

use serde::Serialize;

use super::{Contact, Environment};
use crate::plane::{unit, Vec2};

/// What kind of critical curve, with the features that define it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum CurveKind {
    /// The segment at distance Lss from an edge, on its free side, as long as the edge.
    ReachLine {
        /// The edge.
        edge: Contact,
    },
    /// The circle of radius Lss about a vertex.
    VertexCircle {
        /// The vertex (the centre).
        vertex: Contact,
    },
    /// The continuation of an edge's line beyond one of its vertices, of length Lss.
    EdgeExtension {
        /// The vertex it starts at.
        vertex: Contact,
        /// The edge it continues.
        edge: Contact,
    },
    /// The line through two vertices less than Lss apart, beyond `near` (away from `far`)
    /// while `far` is within Lss.
    VertexPair {
        /// The vertex the curve starts at.
        near: Contact,
        /// The other vertex.
        far: Contact,
    },
    /// Target positions from which the rod through `vertex` ends exactly on `edge`.
    Conchoid {
        /// The vertex the rod passes through.
        vertex: Contact,
        /// The edge its far end touches.
        edge: Contact,
    },
}

/// One candidate critical curve: its kind and a polyline tracing it (two points for a
/// segment, `samples` points for circles — closed, last = first — and conchoids).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CriticalCurve {
    /// Kind and defining features.
    #[serde(flatten)]
    pub kind: CurveKind,
    /// Points along the curve.
    pub points: Vec<Vec2>,
}

impl CriticalCurve {
    /// How far `p` is from the curve: the exact distance for segments and circles; for a
    /// conchoid, |Lss − distance from p to the edge along the ray through the vertex|
    /// (zero exactly on the curve, about the distance near it). +∞ when `p` is beyond the
    /// curve's extent.
    pub fn residual(&self, env: &Environment, p: Vec2) -> f64 {
        let l = env.lss();
        let point = |c: Contact| env.feature_points(c).map(|(a, _)| a);
        match self.kind {
            CurveKind::ReachLine { .. }
            | CurveKind::EdgeExtension { .. }
            | CurveKind::VertexPair { .. } => segment_distance(p, self.points[0], self.points[1]),
            CurveKind::VertexCircle { vertex } => match point(vertex) {
                Some(v) => ((p - v).norm() - l).abs(),
                None => f64::INFINITY,
            },
            CurveKind::Conchoid { vertex, edge } => {
                let (Some(v), Some((a, b))) = (point(vertex), env.feature_points(edge)) else {
                    return f64::INFINITY;
                };
                let to_v = v - p;
                let dv = to_v.norm();
                if dv == 0.0 || dv > l * (1.0 + 1e-9) {
                    return f64::INFINITY;
                }
                let dir = to_v / dv;
                // p + λ·dir on the line a + μ(b − a).
                let e = b - a;
                let den = dir.x * e.y - dir.y * e.x;
                if den.abs() < 1e-300 {
                    return f64::INFINITY;
                }
                let ap = a - p;
                let lambda = (ap.x * e.y - ap.y * e.x) / den;
                let mu = (ap.x * dir.y - ap.y * dir.x) / den;
                if !(-1e-9..=1.0 + 1e-9).contains(&mu) || lambda < dv {
                    return f64::INFINITY;
                }
                (lambda - l).abs()
            }
        }
    }
}

fn segment_distance(p: Vec2, a: Vec2, b: Vec2) -> f64 {
    let d = b - a;
    let len2 = d.norm_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(&d) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + d * t)).norm()
}

/// Every candidate critical curve of `env`, in the order reach lines, vertex circles, edge
/// extensions, vertex pairs, conchoids (see [`Environment::critical_curves`]).
pub(super) fn critical_curves(env: &Environment, samples: usize) -> Vec<CriticalCurve> {
    let samples = samples.max(3);
    let mut out = Vec::new();
    reach_lines(env, &mut out);
    vertex_circles(env, samples, &mut out);
    edge_extensions(env, &mut out);
    vertex_pairs(env, &mut out);
    conchoids(env, samples, &mut out);
    out
}

/// Each edge's parallel at distance Lss on the free side.
fn reach_lines(env: &Environment, out: &mut Vec<CriticalCurve>) {
    let l = env.lss();
    for e in &env.edges {
        let away = if e.forbidden_left { -e.nl } else { e.nl };
        out.push(CriticalCurve {
            kind: CurveKind::ReachLine { edge: e.edge },
            points: vec![e.a + away * l, e.b + away * l],
        });
    }
}

/// The circle of radius Lss about each vertex, with `samples` + 1 points.
fn vertex_circles(env: &Environment, samples: usize, out: &mut Vec<CriticalCurve>) {
    let l = env.lss();
    for v in &env.vertices {
        out.push(CriticalCurve {
            kind: CurveKind::VertexCircle { vertex: v.contact },
            points: (0..=samples)
                .map(|k| v.p + unit(TAU * k as f64 / samples as f64) * l)
                .collect(),
        });
    }
}

/// Each edge extended by Lss beyond both of its vertices.
fn edge_extensions(env: &Environment, out: &mut Vec<CriticalCurve>) {
    let l = env.lss();
    for e in &env.edges {
        for (vertex, at, other) in [(e.va, e.a, e.b), (e.vb, e.b, e.a)] {
            let dir = (at - other).normalize();
            out.push(CriticalCurve {
                kind: CurveKind::EdgeExtension {
                    vertex,
                    edge: e.edge,
                },
                points: vec![at, at + dir * l],
            });
        }
    }
}

/// For two non-adjacent vertices closer than Lss, the segment from the near one away from
/// the far one, of length Lss minus their gap.
fn vertex_pairs(env: &Environment, out: &mut Vec<CriticalCurve>) {
    let l = env.lss();
    let adjacent = |i: usize, j: usize| {
        env.edges
            .iter()
            .any(|e| (e.ia, e.ib) == (i, j) || (e.ia, e.ib) == (j, i))
    };
    for (i, v) in env.vertices.iter().enumerate() {
        for (j, w) in env.vertices.iter().enumerate() {
            let gap = (v.p - w.p).norm();
            if i == j || gap >= l || adjacent(i, j) {
                continue;
            }
            let dir = (v.p - w.p) / gap;
            out.push(CriticalCurve {
                kind: CurveKind::VertexPair {
                    near: v.contact,
                    far: w.contact,
                },
                points: vec![v.p, v.p + dir * (l - gap)],
            });
        }
    }
}

/// For each vertex and each edge not at it, the conchoid over the part of the edge within
/// Lss of the vertex, sampled with `samples` points.
fn conchoids(env: &Environment, samples: usize, out: &mut Vec<CriticalCurve>) {
    let l = env.lss();
    for (i, v) in env.vertices.iter().enumerate() {
        for e in &env.edges {
            if e.ia == i || e.ib == i {
                continue;
            }
            // Part of e within Lss of v: |a + μ(b − a) − v| ≤ Lss.
            let d = e.b - e.a;
            let f = e.a - v.p;
            let (qa, qb, qc) = (d.dot(&d), 2.0 * f.dot(&d), f.dot(&f) - l * l);
            let disc = qb * qb - 4.0 * qa * qc;
            if disc <= 0.0 {
                continue;
            }
            let r = disc.sqrt();
            let (m0, m1) = (
                ((-qb - r) / (2.0 * qa)).max(0.0),
                ((-qb + r) / (2.0 * qa)).min(1.0),
            );
            if m1 <= m0 {
                continue;
            }
            let points: Vec<Vec2> = (0..samples)
                .filter_map(|k| {
                    let mu = m0 + (m1 - m0) * k as f64 / (samples - 1) as f64;
                    let q = e.a + d * mu;
                    let qv = q - v.p;
                    let n = qv.norm();
                    (n > 0.0).then(|| q - qv * (l / n))
                })
                .collect();
            out.push(CriticalCurve {
                kind: CurveKind::Conchoid {
                    vertex: v.contact,
                    edge: e.edge,
                },
                points,
            });
        }
    }
}
