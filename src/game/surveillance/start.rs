//! The start a user would deploy: a kept state deep in the kernel, with the rod in the
//! middle of its kept arc.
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
//! 2. **Deepest.** Of those, the column of the node deepest in the kernel: the depth of a
//!    node is its distance in lattice steps (±x, ±y in the same φ node, ±φ in the same
//!    column; φ cyclic) to the nearest node that is not kept — a column that is no target
//!    position and the lattice's edge count as not kept. Ties to the larger V, then the
//!    first in lattice order.
//! 3. **Rod in the middle.** In that column, of its candidates at least as deep as half
//!    the column's best (at least 1: never on the kernel's boundary), the node nearest (in
//!    φ nodes) the middle of the contiguous run of kept φ nodes it lies in (a whole kept
//!    circle: the candidate with the largest V); ties to the longer run, then the smaller φ.
//!
//! The depth is a breadth-first search from every node that is not kept (one pass over the
//! lattice).

use super::{KernelStart, Surveillance};

/// The tolerance on the start's margin, in cells: the start's V is at least the best
/// kept V less this many cells (module docs).
pub const START_TOLERANCE_CELLS: f64 = 1.0;

impl Surveillance {
    /// The start a user would deploy (module `start`: of the kept nodes within one cell of
    /// the best margin the deepest in the kernel, the rod in the middle of its kept arc);
    /// `None` when nothing is kept.
    pub fn start(&self) -> Option<KernelStart> {
        let n = self.lattice.nphi;
        let tau = self.tau();
        let best = self.kept_nodes().map(|i| self.values[i]).reduce(f32::max)?;
        let floor = best - (START_TOLERANCE_CELLS * self.lattice.h) as f32;
        let depth = self.depths(tau);
        let near: Vec<usize> = self
            .kept_nodes()
            .filter(|&i| self.values[i] >= floor)
            .collect();
        let deepest = near.iter().copied().max_by(|&a, &b| {
            (depth[a], self.values[a])
                .partial_cmp(&(depth[b], self.values[b]))
                .unwrap_or(std::cmp::Ordering::Equal)
                .then(b.cmp(&a))
        })?;
        let column = deepest / n;
        let least = (depth[deepest] / 2).max(1).min(depth[deepest]);
        let in_column: Vec<usize> = near
            .iter()
            .filter(|&&i| i / n == column && depth[i] >= least)
            .map(|&i| i % n)
            .collect();
        let j = self.middle_of_arc(column, &in_column, tau);
        Some(self.start_at(column * n + j))
    }

    /// Per node, its distance in lattice steps to the nearest node that is not kept
    /// (V ≤ `tau`, a column that is no target position, or beyond the lattice's edge): 0
    /// there (module docs, step 2).
    pub(super) fn depths(&self, tau: f32) -> Vec<u32> {
        let l = &self.lattice;
        let n = l.nphi;
        let mut depth = vec![u32::MAX; l.nodes()];
        let mut queue = std::collections::VecDeque::new();
        for (i, d) in depth.iter_mut().enumerate() {
            let (ix, iy) = ((i / n) % l.nx, (i / n) / l.nx);
            let edge = ix == 0 || iy == 0 || ix + 1 == l.nx || iy + 1 == l.ny;
            if edge || !self.allowed[i / n] || self.values[i] <= tau {
                *d = 0;
                queue.push_back(i);
            }
        }
        while let Some(i) = queue.pop_front() {
            let (c, j) = (i / n, i % n);
            let next = [
                i.wrapping_sub(n),
                i + n,
                i.wrapping_sub(l.nx * n),
                i + l.nx * n,
                c * n + (j + 1) % n,
                c * n + (j + n - 1) % n,
            ];
            for k in next {
                if k < depth.len() && depth[k] == u32::MAX {
                    depth[k] = depth[i] + 1;
                    queue.push_back(k);
                }
            }
        }
        depth
    }

    /// The kept nodes (V > τ at a target position), in lattice order.
    fn kept_nodes(&self) -> impl Iterator<Item = usize> + '_ {
        let n = self.lattice.nphi;
        let tau = self.tau();
        (0..self.lattice.columns())
            .filter(|&c| self.allowed[c])
            .flat_map(move |c| c * n..(c + 1) * n)
            .filter(move |&i| self.values[i] > tau)
    }

    /// Of the φ nodes `candidates` (kept) of `column`, the one nearest the middle of its run
    /// of kept φ nodes (module docs, step 3).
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
        candidates
            .iter()
            .copied()
            .min_by_key(|&j| key(j))
            .unwrap_or(0)
    }
}
