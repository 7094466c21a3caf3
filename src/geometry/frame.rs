//! The length scale of a set of points, for tolerances that are relative to the geometry
//! and not to the units or the origin of the file: the largest side of the points'
//! bounding box (invariant under translation, proportional to a change of units), and the
//! map into the frame where that box has side 1 at the origin.

use crate::plane::Vec2;

/// Rounding of a coordinate of magnitude m is at most ε·m/2; a tolerance that must stay
/// above the rounding of a few operations on coordinates keeps `ROUNDING · m` in hand.
pub const ROUNDING: f64 = 64.0 * f64::EPSILON;

/// The bounding box of a set of points: its lower corner, the largest of its sides and
/// the largest coordinate magnitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    /// The box's lower-left corner.
    pub origin: Vec2,
    /// The largest side of the box (the geometry's length scale); 0 for a single point.
    pub length: f64,
    /// The largest |x| or |y| of the points (what their rounding scales with).
    pub magnitude: f64,
}

impl Frame {
    /// The frame of `points`; `None` when there are none.
    pub fn of<'a>(points: impl IntoIterator<Item = &'a Vec2>) -> Option<Frame> {
        let mut it = points.into_iter();
        let first = *it.next()?;
        let (mut lo, mut hi, mut magnitude) = (first, first, first.abs().max());
        for p in it {
            lo = lo.inf(p);
            hi = hi.sup(p);
            magnitude = magnitude.max(p.abs().max());
        }
        let side = hi - lo;
        Some(Frame {
            origin: lo,
            length: side.x.max(side.y),
            magnitude,
        })
    }

    /// `p` in the frame's units: (p − origin)/length (the box becomes a unit square at the
    /// origin); a frame of length 0 only translates.
    pub fn to_unit(self, p: Vec2) -> Vec2 {
        let d = p - self.origin;
        if self.length > 0.0 {
            d / self.length
        } else {
            d
        }
    }

    /// A tolerance `relative` to the geometry's length, never below the rounding of its
    /// coordinates.
    pub fn tolerance(&self, relative: f64) -> f64 {
        relative * self.length + ROUNDING * self.magnitude
    }
}

/// A change of units of length: the similarity p ↦ (p − origin)/length from the file's
/// units to local ones (lengths in `length`, from `origin`), and back.
///
/// Algorithms that place points of their own (the decomposition's samples, its bisections)
/// run in the local units so that those points land at the same relative places whatever
/// the file's units and origin: the local coordinates of a room moved or rescaled differ
/// only by the rounding of the file's own coordinates. When `origin` is 0 and `length` 1
/// both maps are the identity, exactly.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Units {
    /// The file's point that is the local origin.
    pub origin: Vec2,
    /// The file's length that is the local unit (positive).
    pub length: f64,
}

impl Units {
    /// `p` (file units) in local units: (p − origin)/length.
    pub fn to_local(&self, p: Vec2) -> Vec2 {
        (p - self.origin) / self.length
    }

    /// `p` (local units) in the file's: origin + length·p.
    pub fn to_file(&self, p: Vec2) -> Vec2 {
        self.origin + p * self.length
    }

    /// A length (local units) in the file's.
    pub fn length_to_file(&self, l: f64) -> f64 {
        l * self.length
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_follow_the_units_and_ignore_the_origin() {
        let pts = [
            Vec2::new(1.0, 2.0),
            Vec2::new(9.0, 3.0),
            Vec2::new(4.0, 8.0),
        ];
        let f = Frame::of(&pts).unwrap();
        assert_eq!(
            (f.origin, f.length, f.magnitude),
            (Vec2::new(1.0, 2.0), 8.0, 9.0)
        );
        assert_eq!(f.to_unit(Vec2::new(9.0, 3.0)), Vec2::new(1.0, 0.125));
        let moved: Vec<Vec2> = pts
            .iter()
            .map(|&p| p * 1e-12 + Vec2::new(1e-4, 0.0))
            .collect();
        let g = Frame::of(&moved).unwrap();
        assert!((g.length - 8e-12).abs() < 1e-6 * 8e-12, "{}", g.length);
        assert!(Frame::of(&[]).is_none());
    }

    #[test]
    fn units_map_there_and_back_and_the_identity_is_exact() {
        let u = Units {
            origin: Vec2::new(5e10, -3.0),
            length: 5.8e4,
        };
        let p = Vec2::new(5e10 + 1.16e5, 2.9e4 - 3.0);
        let local = u.to_local(p);
        assert!((local - Vec2::new(2.0, 0.5)).norm() < 1e-9, "{local:?}");
        assert!((u.to_file(local) - p).norm() <= 1e-15 * 5e10);
        assert_eq!(u.length_to_file(0.25), 1.45e4);
        let id = Units {
            origin: Vec2::zeros(),
            length: 1.0,
        };
        let q = Vec2::new(0.1 + 0.2, 1.0 / 3.0);
        assert_eq!((id.to_local(q), id.to_file(q)), (q, q));
    }
}
