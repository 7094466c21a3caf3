//! The workspace and the rod's free angles: polygons, point location, the exact free arcs
//! A(p) of docs/design.md §4, rod freedom at a configuration and along a small motion, the rod's
//! clearance, reflex vertices and the candidate critical curves. This is the one module that
//! uses parry (segment intersections and point-in-polygon for validation, segment distances
//! for the clearance); parry's glam types stay in here, the public API speaks [`Vec2`].
//!
//! # Free arcs
//!
//! The rod at target position p and angle φ is the closed segment [p, p + Lss·u(φ)]. It is
//! *free* when it does not enter the interior of an obstacle or the outside of the boundary
//! (touching is allowed: free arcs are closed). For an edge e = [a, b] with p off its line
//! at distance h ≤ Lss, the rod meets e exactly for the angles under which p sees the part of
//! e inside the disc of radius Lss about p: with s the coordinate along e measured from the
//! foot of the perpendicular through p, that part is s ∈ [max(s_a, −w), min(s_b, w)],
//! w = √(Lss² − h²), so the blocked arc is
//!
//! ```text
//! B_e(p) = { angle(X(s) − p) : max(s_a, −w) ≤ s ≤ min(s_b, w) }     (an arc shorter than π)
//! ```
//!
//! Its end at s = s_a is the rod passing through vertex a when s_a ≥ −w, otherwise the rod's
//! far end touching e; likewise at s_b. Inside B_e the rod crosses e transversally before its
//! far end, so it enters forbidden space; a free rod meets some edge only if it touches it.
//! Hence the free angles are the complement of the interior of ∪ B_e: closed arcs whose ends
//! are labelled with the feature the rod touches there ([`Contact`]). A target on an edge
//! blocks the open half-circle of directions into forbidden space; a target on a vertex
//! blocks the forbidden wedge between its two edges.
//!
//! ```
//! use vigil::geometry::{Contact, Environment};
//! use vigil::plane::Vec2;
//! // A 4 × 2 room, rod length 1, target 0.5 above the floor's middle.
//! let room = vec![Vec2::new(0.0, 0.0), Vec2::new(4.0, 0.0), Vec2::new(4.0, 2.0), Vec2::new(0.0, 2.0)];
//! let env = Environment::new(1.0, Some(room), vec![])?;
//! let arcs = env.free_arcs(Vec2::new(2.0, 0.5));
//! assert_eq!(arcs.arcs().len(), 1);
//! let a = arcs.arcs()[0];
//! // The rod may point anywhere but within 60° of straight down (cos 60° = 0.5).
//! assert!((a.start().to_degrees() - 330.0).abs() < 1e-9);
//! assert!((a.end().to_degrees() - 570.0).abs() < 1e-9);
//! assert_eq!(a.start_contact(), Some(Contact::Edge { polygon: 0, index: 0 }));
//! assert!(env.is_free(Vec2::new(2.0, 0.5), 0.0));
//! assert!(!env.is_free(Vec2::new(2.0, 0.5), -std::f64::consts::FRAC_PI_2));
//! # Ok::<(), vigil::Error>(())
//! ```

mod arcs;
mod clearance;
mod curves;
mod environment;
mod frame;
mod run;
mod sweep;
mod validate;

use std::fmt;

use serde::Serialize;

use crate::error::{Error, Parameter, Result};
use crate::plane::{Vec2, ANGLE_EPS};

pub(crate) use arcs::intersect_arcs;
pub use arcs::{FreeArc, FreeArcs};
pub use curves::{CriticalCurve, CurveKind};
pub use environment::{Environment, Polygon, ReflexVertex};
pub(crate) use frame::Frame;
pub use frame::Units;
pub(crate) use run::intersect as intersect_intervals;
pub use run::RunInterval;
pub use sweep::{RodConfig, SweepOutcome};
pub use validate::{check_layout, check_polygon, LayoutIssue, PolygonIssue};

/// Index of the boundary polygon in [`Contact`]s; obstacles are 1, 2, … in file order.
pub const BOUNDARY: usize = 0;

/// Tolerances of the geometric predicates, with documented defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeometrySettings {
    /// A target closer than this to an edge or vertex is *on* it, relative to the
    /// environment's scale (the largest side of its vertices' bounding box, Lss without
    /// vertices; plus the rounding of the coordinates, see [`Environment::scale`]). Default
    /// 1e-10: far below any physical size, far above rounding.
    pub on_boundary: f64,
    /// Two blocked arcs whose gap is at most this many radians are merged (default
    /// [`ANGLE_EPS`] = 1e-12): the rod cannot pass through a gap it cannot resolve.
    pub merge_gap: f64,
    /// Penetration allowed when checking a motion, relative to Lss (default 1e-9): an obstacle
    /// vertex within this distance of the rod, or a rod end within it of an edge, is a
    /// contact (compliant motion), not a collision.
    pub sweep_tolerance: f64,
    /// A vertex whose turning angle has a sine below this is collinear with its neighbours
    /// and rejected (default 1e-9).
    pub collinear: f64,
}

impl GeometrySettings {
    /// Checks the settings.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the field that is not a finite number ≥ 0.
    pub fn validate(&self) -> Result<()> {
        for (name, v) in [
            (Parameter::OnBoundary, self.on_boundary),
            (Parameter::MergeGap, self.merge_gap),
            (Parameter::SweepTolerance, self.sweep_tolerance),
            (Parameter::Collinear, self.collinear),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(Error::invalid(name, "must be a finite number ≥ 0", v));
            }
        }
        Ok(())
    }
}

impl Default for GeometrySettings {
    fn default() -> Self {
        GeometrySettings {
            on_boundary: 1e-10,
            merge_gap: ANGLE_EPS,
            sweep_tolerance: 1e-9,
            collinear: 1e-9,
        }
    }
}

/// A feature the rod touches at the end of a free arc. Polygon 0 is the boundary, 1… the
/// obstacles in file order; vertex j and edge j (from vertex j to vertex j + 1) are numbered
/// in file order too.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum Contact {
    /// The rod passes through (or lies along the edges of) this vertex.
    Vertex {
        /// Polygon index (0 = boundary).
        polygon: usize,
        /// Vertex index within the polygon.
        index: usize,
    },
    /// The rod's far end touches this edge (or the rod lies along it).
    Edge {
        /// Polygon index (0 = boundary).
        polygon: usize,
        /// Edge index within the polygon.
        index: usize,
    },
}

impl fmt::Display for Contact {
    /// `V{polygon}.{index}` or `E{polygon}.{index}`, the short form used in cell labels.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Contact::Vertex { polygon, index } => write!(f, "V{polygon}.{index}"),
            Contact::Edge { polygon, index } => write!(f, "E{polygon}.{index}"),
        }
    }
}

/// Where a target position lies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum PointLocation {
    /// In the interior of the free space.
    Free,
    /// On an edge or vertex of the boundary or an obstacle (within the on-boundary tolerance).
    OnBoundary,
    /// Inside an obstacle or outside the boundary: not a target position.
    Forbidden,
}

/// Converts to parry's vector type.
#[inline]
fn pv(v: Vec2) -> parry2d_f64::math::Vector2 {
    parry2d_f64::math::Vector2::new(v.x, v.y)
}

#[cfg(test)]
mod tests;
