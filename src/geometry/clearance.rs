//! The rod's clearance: how far the rod at a configuration is from the nearest edge.
//!
//! For the rod segment R = [p, p + Lss·u(φ)] and an edge E, the distance between two
//! closed segments is the least distance between their points; parry's
//! `distance_segment_segment` computes it (0 when they meet). The clearance is the least
//! such distance over every edge of the boundary and of the obstacles (0 below the
//! on-boundary tolerance, which absorbs the rounding of crossing segments). A positive minimum
//! means the rod meets no edge, so it lies wholly in the free space or wholly outside it;
//! one point location tells which.

use parry2d_f64::math::{Pose, Vector};
use parry2d_f64::query::details::distance_segment_segment;
use parry2d_f64::shape::Segment;

use super::{Environment, PointLocation, RodConfig};
use crate::plane::Vec2;

fn dv(v: Vec2) -> Vector {
    Vector::new(v.x, v.y)
}

impl Environment {
    /// The clearance of the rod at `config`: the Euclidean distance from the closed rod
    /// segment [target, target + Lss·u(φ)] to the nearest edge of the boundary or of an
    /// obstacle.
    ///
    /// It is 0 when the rod touches or crosses an edge (distances within the on-boundary
    /// tolerance of [`GeometrySettings`](super::GeometrySettings) count as touching) or lies
    /// in forbidden space (inside an obstacle, outside the boundary), and +∞ when the
    /// environment has no edges (the plane without obstacles). A non-finite configuration
    /// has clearance 0.
    ///
    /// ```
    /// use vigil::geometry::{Environment, RodConfig};
    /// use vigil::plane::Vec2;
    /// let room = vec![Vec2::new(0.0, 0.0), Vec2::new(4.0, 0.0), Vec2::new(4.0, 2.0), Vec2::new(0.0, 2.0)];
    /// let env = Environment::new(1.0, Some(room), vec![])?;
    /// // A horizontal rod from (1, 0.5) to (2, 0.5): half a unit above the floor.
    /// let c = env.clearance(RodConfig::new(Vec2::new(1.0, 0.5), 0.0));
    /// assert!((c - 0.5).abs() < 1e-12);
    /// // Pointing straight down it reaches through the floor.
    /// assert_eq!(env.clearance(RodConfig::new(Vec2::new(1.0, 0.5), -std::f64::consts::FRAC_PI_2)), 0.0);
    /// # Ok::<(), vigil::Error>(())
    /// ```
    pub fn clearance(&self, config: RodConfig) -> f64 {
        let a = config.target;
        let b = config.observer(self.lss);
        if !(a.x.is_finite() && a.y.is_finite() && b.x.is_finite() && b.y.is_finite()) {
            return 0.0;
        }
        let rod = Segment::new(dv(a), dv(b));
        let mut best = f64::INFINITY;
        for e in &self.edges {
            let d =
                distance_segment_segment(&Pose::IDENTITY, &rod, &Segment::new(dv(e.a), dv(e.b)));
            if d <= self.tol {
                return 0.0;
            }
            best = best.min(d);
        }
        if best.is_finite() && self.locate(a) == PointLocation::Forbidden {
            return 0.0;
        }
        best
    }

    /// The distance from point `p` to the nearest edge of the boundary or an obstacle (0 on
    /// an edge, within the on-boundary tolerance, or in forbidden space; +∞ without edges).
    /// A target step shorter than this from a free `p` stays in the free space.
    pub fn point_clearance(&self, p: Vec2) -> f64 {
        if !(p.x.is_finite() && p.y.is_finite()) {
            return 0.0;
        }
        let mut best = f64::INFINITY;
        for e in &self.edges {
            let t = (p - e.a).dot(&e.t).clamp(0.0, e.len);
            let d = (e.a + e.t * t - p).norm();
            if d <= self.tol {
                return 0.0;
            }
            best = best.min(d);
        }
        if best.is_finite() && self.locate(p) == PointLocation::Forbidden {
            return 0.0;
        }
        best
    }

    /// The nearest point of every edge of the boundary and the obstacles that lies within
    /// `reach` of `p` (and not at `p`), in edge order: the foot of the perpendicular from `p`
    /// when it falls on the edge, else the nearer end, q = a + t·clamp((p − a)·t, 0, |E|).
    /// These are the points a target runs at to hit a wall head-on.
    pub fn nearest_wall_points(&self, p: Vec2, reach: f64) -> Vec<Vec2> {
        self.edges
            .iter()
            .map(|e| e.a + e.t * (p - e.a).dot(&e.t).clamp(0.0, e.len))
            .filter(|q| {
                let d = (q - p).norm();
                d > 0.0 && d <= reach
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn point_clearance_by_hand() {
        let sq = vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(2.0, 0.0),
            Vec2::new(2.0, 2.0),
            Vec2::new(0.0, 2.0),
        ];
        let env = Environment::new(1.0, None, vec![sq]).unwrap();
        assert!((env.point_clearance(Vec2::new(3.0, 1.0)) - 1.0).abs() < 1e-15);
        assert!((env.point_clearance(Vec2::new(3.0, 3.0)) - 2f64.sqrt()).abs() < 1e-15);
        assert_eq!(env.point_clearance(Vec2::new(1.0, 1.0)), 0.0);
        assert_eq!(env.point_clearance(Vec2::new(2.0, 1.0)), 0.0);
        let open = Environment::new(1.0, None, vec![]).unwrap();
        assert_eq!(open.point_clearance(Vec2::new(1.0, 1.0)), f64::INFINITY);
    }

    #[test]
    fn nearest_wall_points_by_hand() {
        // The square obstacle [0, 2]² seen from (3, 1): its right side at (2, 1), 1 away;
        // the top and bottom sides' nearest points are the corners (2, 2) and (2, 0), √2
        // away; the left side's are the same corners.
        let sq = vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(2.0, 0.0),
            Vec2::new(2.0, 2.0),
            Vec2::new(0.0, 2.0),
        ];
        let env = Environment::new(1.0, None, vec![sq]).unwrap();
        let p = Vec2::new(3.0, 1.0);
        assert_eq!(env.nearest_wall_points(p, 1.2), vec![Vec2::new(2.0, 1.0)]);
        let mut all = env.nearest_wall_points(p, 1.5);
        all.sort_by(|a, b| (a.x, a.y).partial_cmp(&(b.x, b.y)).unwrap());
        all.dedup();
        let want = [(2.0, 0.0), (2.0, 1.0), (2.0, 2.0)].map(|(x, y)| Vec2::new(x, y));
        assert_eq!(all, want);
        assert!(env.nearest_wall_points(p, 0.5).is_empty());
    }

    /// Distance from point `p` to segment [a, b], by projection.
    fn point_segment(p: Vec2, a: Vec2, b: Vec2) -> f64 {
        let d = b - a;
        let t = ((p - a).dot(&d) / d.norm_squared()).clamp(0.0, 1.0);
        (a + d * t - p).norm()
    }

    /// Proper or touching intersection of two segments, by orientations.
    fn meet(a: Vec2, b: Vec2, c: Vec2, d: Vec2) -> bool {
        let o = |p: Vec2, q: Vec2, r: Vec2| (q - p).perp(&(r - p));
        let (d1, d2, d3, d4) = (o(a, b, c), o(a, b, d), o(c, d, a), o(c, d, b));
        d1 * d2 <= 0.0 && d3 * d4 <= 0.0
    }

    /// Against the closed form for two disjoint segments (the closest pair has an endpoint
    /// of one of them) and against dense sampling of the rod, over many random rods around
    /// a pillar in a room.
    #[test]
    fn matches_endpoint_distances_and_sampling() {
        let room = vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(8.0, 0.0),
            Vec2::new(8.0, 6.0),
            Vec2::new(0.0, 6.0),
        ];
        let pillar = vec![
            Vec2::new(3.0, 2.0),
            Vec2::new(3.0, 4.0),
            Vec2::new(5.0, 4.0),
            Vec2::new(5.0, 2.0),
        ];
        let env = Environment::new(1.5, Some(room.clone()), vec![pillar.clone()]).unwrap();
        let edges: Vec<(Vec2, Vec2)> = [&room, &pillar]
            .iter()
            .flat_map(|p| (0..p.len()).map(move |i| (p[i], p[(i + 1) % p.len()])))
            .collect();
        let (mut positive, mut zero) = (0, 0);
        for k in 0..2000 {
            let x = k as f64;
            let t = Vec2::new(
                4.0 + 3.9 * (0.37 * x).sin(),
                3.0 + 2.9 * (0.53 * x + 1.0).cos(),
            );
            let phi = 0.91 * x;
            let cfg = RodConfig::new(t, phi);
            let o = cfg.observer(1.5);
            let c = env.clearance(cfg);
            let crosses = edges.iter().any(|&(a, b)| meet(t, o, a, b));
            let inside_pillar = t.x > 3.0 && t.x < 5.0 && t.y > 2.0 && t.y < 4.0;
            if crosses || inside_pillar {
                assert_eq!(c, 0.0, "{t:?} {phi}");
                zero += 1;
                continue;
            }
            let closed = edges
                .iter()
                .map(|&(a, b)| {
                    point_segment(t, a, b)
                        .min(point_segment(o, a, b))
                        .min(point_segment(a, t, o))
                        .min(point_segment(b, t, o))
                })
                .fold(f64::INFINITY, f64::min);
            assert!((c - closed).abs() < 1e-12, "{t:?} {phi}: {c} vs {closed}");
            let sampled = (0..=400)
                .map(|i| {
                    let p = t + (o - t) * (i as f64 / 400.0);
                    edges
                        .iter()
                        .map(|&(a, b)| point_segment(p, a, b))
                        .fold(f64::INFINITY, f64::min)
                })
                .fold(f64::INFINITY, f64::min);
            assert!(
                c <= sampled + 1e-12 && sampled - c < 1.5 / 400.0,
                "{c} {sampled}"
            );
            positive += 1;
        }
        assert!(positive > 500 && zero > 200, "{positive} {zero}");
    }

    #[test]
    fn free_plane_and_bad_input() {
        let env = Environment::new(1.0, None, vec![]).unwrap();
        assert_eq!(
            env.clearance(RodConfig::new(Vec2::zeros(), 0.3)),
            f64::INFINITY
        );
        assert_eq!(env.clearance(RodConfig::new(Vec2::zeros(), f64::NAN)), 0.0);
        // Outside the boundary, far from every edge: forbidden, so 0.
        let square = vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(0.0, 1.0),
        ];
        let env = Environment::new(0.25, Some(square), vec![]).unwrap();
        assert_eq!(env.clearance(RodConfig::new(Vec2::new(5.0, 5.0), 0.0)), 0.0);
        let c = env.clearance(RodConfig::new(Vec2::new(0.5, 0.5), 0.0));
        assert!((c - 0.25).abs() < 1e-12, "{c}");
        // A rod ending exactly on an edge touches it.
        assert_eq!(
            env.clearance(RodConfig::new(Vec2::new(0.75, 0.5), 0.0)),
            0.0
        );
    }
}
