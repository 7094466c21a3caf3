//! The rectangular (x, y, φ) lattice over a room, its time step, and trilinear reading of
//! node values.
//!
//! # Layout
//!
//! Column (ix, iy) of the nx × ny lattice is the target position origin + (ix, iy)·h, index
//! c = iy·nx + ix; node j of column c (rod angle j·hφ, j < nphi) is value c·nphi + j.
//!
//! # Window
//!
//! A room with a boundary is covered by its bounding box (nodes on its lower-left corner,
//! spacing h; the last row and column may reach up to a cell past the box). In the open
//! plane the box is the obstacles' bounding box grown by Lss + cap + one step's reach and
//! a cell: a target farther than Lss + cap from every obstacle has clearance cap at every
//! rod angle, so beyond the lattice the value is the cap (the target that walks off the
//! grid has not won). Without any edge the box is a square of that half width about the
//! origin.
//!
//! # Time step
//!
//! ```text
//! Δt = min(cfl · h / Vt, max_angle_cells · hφ · Lss / (Vo + Vt))     (or as given)
//! ```
//!
//! the target moves `cfl` cells per step, the rod never turns more than `max_angle_cells`
//! φ cells at its fastest rate (Vo + Vt)/Lss.

use std::f64::consts::TAU;

use crate::bounds::Kinematics;
use crate::geometry::Environment;
use crate::plane::{wrap_2pi, Vec2};

/// How far past the lattice's edge (in cells) a position still counts as on it.
const EDGE: f64 = 1e-9;

/// The lattice over (x, y, φ) and the time step.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Lattice {
    /// Columns along x.
    pub nx: usize,
    /// Columns along y.
    pub ny: usize,
    /// Nodes in φ over one turn.
    pub nphi: usize,
    /// Position of column (0, 0).
    pub origin: Vec2,
    /// Cell size in x and y.
    pub h: f64,
    /// Cell size in φ.
    pub hphi: f64,
    /// Time step Δt.
    pub dt: f64,
    /// True in the open plane (no boundary): beyond the lattice the value is the cap.
    pub open: bool,
}

/// The lattice cell a target position falls in: its corner columns (ix, iy), (ix+1, iy),
/// (ix, iy+1), (ix+1, iy+1) and their bilinear weights.
#[derive(Debug, Clone, Copy)]
pub(super) struct Cell {
    /// The corner columns, in the order above.
    pub columns: [usize; 4],
    /// Their bilinear weights (summing to 1).
    pub weights: [f64; 4],
}

impl Lattice {
    /// The lattice of cell `h` and `nphi` angles over `env` for speeds `k`, with value cap
    /// `cap` (length) and time step `dt` (see the module docs).
    pub fn new(env: &Environment, k: &Kinematics, h: f64, nphi: usize, cap: f64, dt: f64) -> Self {
        let open = env.boundary().is_none();
        let grow = k.lss() + cap + k.vt() * dt + h;
        let (lo, hi) = env.bounding_box(grow);
        // Saturating: a cell of 1e-300 gives a count beyond usize, which must stay huge
        // (and be refused by the caller's node limit), not wrap to 0.
        let count = |span: f64| ((span / h - 1e-9).ceil().max(1.0) as usize).saturating_add(1);
        Lattice {
            nx: count(hi.x - lo.x),
            ny: count(hi.y - lo.y),
            nphi,
            origin: lo,
            h,
            hphi: TAU / nphi as f64,
            dt,
            open,
        }
    }

    /// The default time step for cell `h`, `nphi` angles, `cfl` cells per step and at most
    /// `max_angle_cells` φ cells per step (see the module docs).
    pub fn time_step(k: &Kinematics, h: f64, nphi: usize, cfl: f64, max_angle_cells: f64) -> f64 {
        let hphi = TAU / nphi as f64;
        (cfl * h / k.vt()).min(max_angle_cells * hphi * k.lss() / (k.vo() + k.vt()))
    }

    /// Columns, nx·ny (saturating).
    pub fn columns(&self) -> usize {
        self.nx.saturating_mul(self.ny)
    }

    /// Nodes, nx·ny·nphi (saturating, so that a lattice too large to count is still
    /// refused by the node limit).
    pub fn nodes(&self) -> usize {
        self.columns().saturating_mul(self.nphi)
    }

    /// The target position of column `c`.
    pub fn point(&self, c: usize) -> Vec2 {
        let (ix, iy) = (c % self.nx, c / self.nx);
        self.origin + Vec2::new(ix as f64 * self.h, iy as f64 * self.h)
    }

    /// The rod angle of φ node `j`.
    pub fn angle(&self, j: usize) -> f64 {
        j as f64 * self.hphi
    }

    /// The φ-cell coordinate of rod angle `phi`, in [0, nphi).
    pub fn coord(&self, phi: f64) -> f64 {
        let u = wrap_2pi(phi) / self.hphi;
        if u >= self.nphi as f64 {
            0.0
        } else {
            u
        }
    }

    /// The cell target position `q` falls in; `None` beyond the lattice (positions within
    /// 10⁻⁹ cells of its edge, rounding off a wall on the box, are on it).
    pub fn cell(&self, q: Vec2) -> Option<Cell> {
        let (lx, ly) = ((self.nx - 1) as f64, (self.ny - 1) as f64);
        let snap = |g: f64, last: f64| {
            if (-EDGE..0.0).contains(&g) {
                0.0
            } else if (last..last + EDGE).contains(&g) {
                last
            } else {
                g
            }
        };
        let gx = snap((q.x - self.origin.x) / self.h, lx);
        let gy = snap((q.y - self.origin.y) / self.h, ly);
        if !(0.0..=lx).contains(&gx) || !(0.0..=ly).contains(&gy) {
            return None;
        }
        let ix = (gx.floor() as usize).min(self.nx.saturating_sub(2));
        let iy = (gy.floor() as usize).min(self.ny.saturating_sub(2));
        let (fx, fy) = (gx - ix as f64, gy - iy as f64);
        let base = iy * self.nx + ix;
        let (right, up) = (
            usize::from(self.nx > 1),
            if self.ny > 1 { self.nx } else { 0 },
        );
        Some(Cell {
            columns: [base, base + right, base + up, base + up + right],
            weights: [
                (1.0 - fx) * (1.0 - fy),
                fx * (1.0 - fy),
                (1.0 - fx) * fy,
                fx * fy,
            ],
        })
    }

    /// Columns within `reach` columns (Chebyshev) of a `dirty` one.
    pub fn dilate(&self, dirty: &[bool], reach: usize) -> Vec<bool> {
        let (nx, ny) = (self.nx, self.ny);
        let mut rows = vec![false; nx * ny];
        for iy in 0..ny {
            for ix in 0..nx {
                if dirty[iy * nx + ix] {
                    let (lo, hi) = (ix.saturating_sub(reach), (ix + reach).min(nx - 1));
                    rows[iy * nx + lo..=iy * nx + hi].fill(true);
                }
            }
        }
        let mut out = vec![false; nx * ny];
        for iy in 0..ny {
            for ix in 0..nx {
                if rows[iy * nx + ix] {
                    let (lo, hi) = (iy.saturating_sub(reach), (iy + reach).min(ny - 1));
                    for k in lo..=hi {
                        out[k * nx + ix] = true;
                    }
                }
            }
        }
        out
    }
}
