//! The plane's primitives, shared by every module: points and vectors ([`Vec2`]), the unit
//! vectors of an angle, angle arithmetic ([`angle`]), senses of rotation and arcs of angles
//! ([`arc`]), and angles in the output ([`degrees`]). Nothing here knows about obstacles,
//! speeds or solvers; `geometry`, `bounds` and everything above them build on it.

use nalgebra::Vector2;

pub mod angle;
pub mod arc;
pub mod degrees;

pub use angle::{ccw_delta, on_arc, radians, wrap_2pi, wrap_pi, ANGLE_EPS};
pub use arc::{SafeArc, Sense};

/// A point or vector in the plane.
pub type Vec2 = Vector2<f64>;

/// The unit vector u(φ) = (cos φ, sin φ).
#[inline]
pub fn unit(phi: f64) -> Vec2 {
    let (s, c) = phi.sin_cos();
    Vec2::new(c, s)
}

/// The unit normal u⊥(φ) = (−sin φ, cos φ), the rod's positive tangent direction.
#[inline]
pub fn unit_perp(phi: f64) -> Vec2 {
    let (s, c) = phi.sin_cos();
    Vec2::new(-s, c)
}
