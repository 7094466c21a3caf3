//! Clearance of a rod: its distance to the nearest obstacle or boundary edge.

use parry2d_f64::math::Pose;
use parry2d_f64::query::details::distance_segment_segment;
use parry2d_f64::shape::Segment;

use super::{pv, Environment, RodConfig};

impl Environment {
    /// The distance from the rod (target to observer) to the nearest edge of the boundary or
    /// an obstacle: 0 when the rod touches one (as in compliant motion), +∞ with no edges.
    pub fn clearance(&self, config: RodConfig) -> f64 {
        let rod = Segment::new(pv(config.target), pv(config.observer(self.lss)));
        self.edges
            .iter()
            .map(|e| distance_segment_segment(&Pose::IDENTITY, &rod, &Segment::new(pv(e.a), pv(e.b))))
            .fold(f64::INFINITY, f64::min)
    }
}

#[cfg(test)]
mod tests {
    use crate::geometry::{Environment, RodConfig};
    use crate::path::Vec2;

    #[test]
    fn clearance_against_hand_values() {
        let sq = vec![Vec2::new(0.0, 0.0), Vec2::new(2.0, 0.0), Vec2::new(2.0, 2.0), Vec2::new(0.0, 2.0)];
        let env = Environment::new(1.0, None, vec![sq]).unwrap();
        // Rod from (3, 1) pointing right: 1 away from the edge x = 2.
        assert!((env.clearance(RodConfig::new(Vec2::new(3.0, 1.0), 0.0)) - 1.0).abs() < 1e-12);
        // Pointing left it touches the edge.
        assert!(env.clearance(RodConfig::new(Vec2::new(3.0, 1.0), std::f64::consts::PI)).abs() < 1e-12);
        // Below the corner (2, 0), rod pointing up-right: distance from (2, 0) to the rod.
        let c = env.clearance(RodConfig::new(Vec2::new(2.0, -1.0), std::f64::consts::FRAC_PI_4));
        assert!((c - (0.5f64).sqrt()).abs() < 1e-12, "{c}");
    }
}
