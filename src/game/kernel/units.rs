//! The kernel's units: lengths in Lss, times in Lss/Vo, speeds in Vo.
//!
//! [`kernel`](super::kernel) maps its problem into these units at its boundary and its
//! results back out, so that the grid, the single-precision values and every tolerance see
//! the same O(1) numbers whatever the file's units. A length ℓ in the caller's units is
//! ℓ / Lss here, a time t is t·Vo/Lss; angles need no map. With Lss = 1 the length map is
//! the identity exactly (a product with 1), so problems stated in Lss keep every bit.
//!
//! Before, the values were `f32` in the caller's units: at Lss = 1e41 the window's ring lies
//! beyond `f32::MAX` (3.4e38), its values became infinite, and the sweeps never settled
//! (the hang of `vigil game … --vo 1e36 --lss 1e41`, 100,000 sweeps).

use super::super::arena::Arena;
use super::{GridWindow, KernelProblem};
use crate::bounds::Kinematics;
use crate::plane::{SafeArc, Vec2};

/// The scales between the caller's units and the kernel's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Units {
    /// One kernel length unit in the caller's units: Lss.
    pub length: f64,
    /// One kernel time unit in the caller's units: Lss/Vo.
    pub time: f64,
}

impl Units {
    /// The units of kinematics `k`.
    pub fn of(k: &Kinematics) -> Self {
        Units {
            length: k.lss(),
            time: k.lss() / k.vo(),
        }
    }

    /// A position in kernel units.
    pub fn point_in(&self, p: Vec2) -> Vec2 {
        p / self.length
    }

    /// `problem` in kernel units, its arena seen through `arena` (a [`Scaled`] view of it).
    pub fn problem<'a>(&self, problem: &KernelProblem, arena: &'a Scaled<'a>) -> KernelProblem<'a> {
        let w = &problem.window;
        KernelProblem {
            kinematics: problem.kinematics.normalized(),
            arena,
            requirement: problem
                .requirement
                .as_ref()
                .map(|r| super::EscapeRequirement {
                    point: self.point_in(r.point),
                    safe_arcs: r.safe_arcs.clone(),
                }),
            window: GridWindow {
                center: [w.center[0] / self.length, w.center[1] / self.length],
                half_width: w.half_width / self.length,
            },
        }
    }
}

/// An arena in kernel units: position p here is p·`scale` in `inner`.
pub(super) struct Scaled<'a> {
    /// The arena in the caller's units.
    pub inner: &'a dyn Arena,
    /// Lss in the caller's units.
    pub scale: f64,
}

impl Arena for Scaled<'_> {
    fn free_angles(&self, p: Vec2) -> Option<Vec<SafeArc>> {
        self.inner.free_angles(p * self.scale)
    }

    fn target_can_move(&self, a: Vec2, b: Vec2) -> bool {
        self.inner.target_can_move(a * self.scale, b * self.scale)
    }

    fn is_free_space(&self) -> bool {
        self.inner.is_free_space()
    }

    fn is_free(&self, p: Vec2, phi: f64) -> bool {
        self.inner.is_free(p * self.scale, phi)
    }
}
