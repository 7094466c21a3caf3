//! The start a user would deploy: a kept state deep in the kernel, near the middle of the
//! kept set, with the rod in the middle of its kept arc.
//!
//! # The rule
//!
//! With V* the largest value of a kept node and h the cell:
//!
//! 1. **Near-best.** The candidates are the kept nodes (V > τ) with V ≥ V* − t·h, t =
//!    [`START_TOLERANCE_CELLS`] (one cell): the horizon's drift lowers the margins
//!    unevenly (module docs, *Horizon*), so the single largest margin sits wherever the
//!    drift is least — a room's corner, with an odd rod angle — while a cell's worth of
//!    margin is within the lattice's resolution.
//! 2. **Interior.** Of those, the nodes whose six lattice neighbours (±x, ±y in the same φ
//!    node, ±φ in the same column) are all kept; when none is, every candidate.
//! 3. **Central.** Of those, the column nearest the centroid of the kept set (the mean
//!    target position over all kept nodes); ties to the first in lattice order.
//! 4. **Rod in the middle.** In that column, the candidate node nearest (in φ nodes) the
//!    middle of the contiguous run of kept φ nodes it lies in (a whole kept circle: the
//!    candidate with the largest V); ties to the longer run, then the smaller φ.

use super::{KernelStart, Surveillance};
use crate::geometry::RodConfig;

/// The tolerance on the start's margin, in cells: the start's V is at least the best
/// kept V less this many cells (module docs).
pub const START_TOLERANCE_CELLS: f64 = 1.0;

impl Surveillance {
    /// The start a user would deploy (module `start`: a near-best, interior kept node
    /// nearest the kept set's centroid, the rod in the middle of its kept arc); `None` when
    /// nothing is kept.
    pub fn start(&self) -> Option<KernelStart> {
        let n = self.lattice.nphi;
        let tau = self.threshold() as f32;
        let best = self.kept_nodes().map(|i| self.values[i]).reduce(f32::max)?;
        let floor = best - (START_TOLERANCE_CELLS * self.lattice.h) as f32;
        let near: Vec<usize> = self
            .kept_nodes()
            .filter(|&i| self.values[i] >= floor)
            .collect();
        let interior: Vec<usize> = near
            .iter()
            .copied()
            .filter(|&i| self.interior(i, tau))
            .collect();
        let pool = if interior.is_empty() { near } else { interior };
        let centre = self.kept_centroid();
        let column = pool
            .iter()
            .map(|&i| i / n)
            .min_by(|&a, &b| {
                let d = |c: usize| (self.lattice.point(c) - centre).norm();
                d(a).total_cmp(&d(b)).then(a.cmp(&b))
            })?;
        let in_column: Vec<usize> = pool
            .iter()
            .filter(|&&i| i / n == column)
            .map(|&i| i % n)
            .collect();
        let j = self.middle_of_arc(column, &in_column, tau);
        let idx = column * n + j;
        Some(KernelStart {
            config: RodConfig::new(self.lattice.point(column), self.lattice.angle(j)),
            margin: self.values[idx] as f64,
            time_to_loss: self.loss[idx] as f64,
        })
    }

    /// The kept nodes (V > τ at a target position), in lattice order.
    fn kept_nodes(&self) -> impl Iterator<Item = usize> + '_ {
        let n = self.lattice.nphi;
        let tau = self.threshold() as f32;
        (0..self.lattice.columns())
            .filter(|&c| self.allowed[c])
            .flat_map(move |c| c * n..(c + 1) * n)
            .filter(move |&i| self.values[i] > tau)
    }

    /// True when the six lattice neighbours of node `i` are kept (V > `tau`).
    fn interior(&self, i: usize, tau: f32) -> bool {
        let l = &self.lattice;
        let n = l.nphi;
        let (c, j) = (i / n, i % n);
        let (ix, iy) = (c % l.nx, c / l.nx);
        if ix == 0 || iy == 0 || ix + 1 == l.nx || iy + 1 == l.ny {
            return false;
        }
        let kept = |c: usize, j: usize| self.allowed[c] && self.values[c * n + j] > tau;
        [c - 1, c + 1, c - l.nx, c + l.nx]
            .into_iter()
            .all(|c2| kept(c2, j))
            && kept(c, (j + 1) % n)
            && kept(c, (j + n - 1) % n)
    }

    /// The mean target position over all kept nodes.
    fn kept_centroid(&self) -> crate::plane::Vec2 {
        let n = self.lattice.nphi;
        let (mut sum, mut count) = (crate::plane::Vec2::zeros(), 0usize);
        for i in self.kept_nodes() {
            sum += self.lattice.point(i / n);
            count += 1;
        }
        sum / count.max(1) as f64
    }

    /// Of the φ nodes `candidates` (kept) of `column`, the one nearest the middle of its run
    /// of kept φ nodes (module docs, step 4).
    fn middle_of_arc(&self, column: usize, candidates: &[usize], tau: f32) -> usize {
        let n = self.lattice.nphi;
        let vs = &self.values[column * n..(column + 1) * n];
        let kept = |j: usize| vs[j % n] > tau;
        if (0..n).all(kept) {
            let best = |a: &usize, b: &usize| vs[*a].total_cmp(&vs[*b]).then(b.cmp(a));
            return candidates.iter().copied().max_by(best).unwrap_or(0);
        }
        // Per candidate: (distance to its run's middle in half nodes, −run length, j).
        let key = |j: usize| {
            let below = (1..n).take_while(|&d| kept(j + n - d)).count();
            let above = (1..n).take_while(|&d| kept(j + d)).count();
            let run = below + above + 1;
            // The middle sits (above − below)/2 nodes above j; in half nodes, exactly.
            let off = (above as i64 - below as i64).unsigned_abs();
            (off, std::cmp::Reverse(run), j)
        };
        candidates.iter().copied().min_by_key(|&j| key(j)).unwrap_or(0)
    }
}
