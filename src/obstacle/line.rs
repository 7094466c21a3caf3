//! The lower bound over the line of nodes between the two nearest safe-arc ends, with the
//! time the rod spends between nodes covered by the free times of the headings it passes.
//!
//! Times are *time left* σ (unit scale). Until the rod first reaches a safe arc its angle
//! stays strictly between the nearest arc end below the start (φ₋) and the nearest one above
//! (φ₊), so it lives on one line of nodes ψ₀ = φ₋ < … < ψ_M = φ₊ (N steps on either side of
//! the start, the two senses' grids), the start a node s. Per node the exact free set Hₖ of
//! the rod at ψₖ; per cell [ψₖ, ψₖ₊₁] a superset Aₖ of the times at which *some* heading of
//! the cell is free (`Environment::some_rod_free_along_run`, united with Hₖ and Hₖ₊₁).
//!
//! # Why it is a lower bound
//! Cut a motion at the *last* visit of a node before the *first* arrival at a neighbouring
//! node. Between the two the rod lies inside one cell, so that stretch [σ', σ] lies in one
//! component of the cell's A, and it lasts at least the step's xₖ (the observer's
//! displacement from T(σ) + u(ψₖ) to T(σ') + u(ψₖ₊₁) at speed ≤ 1, for any path in between).
//! From the first arrival at node k to its last visit the rod stays in the two cells beside
//! it, so that stretch lies in one component of Aₖ₋₁ ∪ Aₖ; both ends are in Hₖ. A motion
//! therefore gives a path of node states (k, σ ∈ Hₖ) with those transitions, ending at ψ₀ or
//! ψ_M at σ ≥ 0; the least start σ over such paths is at most the motion's. Within one
//! interval I of Hₖ the set of σ from which the goal can be reached is [b, sup I] (the rod
//! may wait at ψₖ), so a label-setting search over (node, interval) with labels b, smallest
//! first (every transition's label is at least its source's), finds that least σ exactly.
//!
//! A rod that waits therefore waits at a heading that is free all that time (as far as the
//! cell's superset can tell), which the node-only chain (`chain::lower`) does not require.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use super::chain::{union, Set};

/// The line's sets and steps: `h[k]` the free set of node k, `cells[k]` the superset of
/// cell k (already containing `h[k]` and `h[k + 1]`), `up[k]` / `down[k]` the least duration
/// of a move from node k to k + 1 / from k + 1 to k, `start` the start node (not an end).
pub(super) struct Line {
    pub h: Vec<Set>,
    pub cells: Vec<Set>,
    pub up: Vec<f64>,
    pub down: Vec<f64>,
    pub start: usize,
}

/// A label in the search's heap: smallest first.
#[derive(PartialEq)]
struct Label(f64, usize, usize);

impl Eq for Label {}

impl PartialOrd for Label {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Label {
    fn cmp(&self, other: &Self) -> Ordering {
        other.0.total_cmp(&self.0)
    }
}

/// A transition of the search: the node reached, its intervals' component indices in the
/// set that joins the two states, the popped state's index there, the least duration.
type Move<'a> = (usize, &'a [Option<usize>], Option<usize>, f64);

/// The index of the interval of `set` that contains `iv`.
fn component(set: &Set, iv: (f64, f64)) -> Option<usize> {
    set.iter().position(|c| c.0 <= iv.0 && iv.1 <= c.1)
}

impl Line {
    /// The least start σ over the relaxation's paths (module docs), or `None` when no path
    /// reaches either end.
    pub(super) fn lower(&self) -> Option<f64> {
        let m = self.h.len() - 1;
        let comp = |cell: Option<&Set>, k: usize| -> Vec<Option<usize>> {
            self.h[k]
                .iter()
                .map(|&iv| cell.and_then(|c| component(c, iv)))
                .collect()
        };
        let below: Vec<Vec<Option<usize>>> = (0..=m)
            .map(|k| comp(k.checked_sub(1).map(|c| &self.cells[c]), k))
            .collect();
        let above: Vec<Vec<Option<usize>>> = (0..=m).map(|k| comp(self.cells.get(k), k)).collect();
        let both: Vec<Vec<Option<usize>>> = (0..=m)
            .map(|k| {
                let lo = k.checked_sub(1).map(|c| &self.cells[c]);
                let set = match (lo, self.cells.get(k)) {
                    (Some(a), Some(b)) => union(a, b),
                    (a, b) => a.or(b).cloned().unwrap_or_default(),
                };
                comp(Some(&set), k)
            })
            .collect();
        let mut label: Vec<Vec<f64>> = self
            .h
            .iter()
            .map(|s| vec![f64::INFINITY; s.len()])
            .collect();
        let mut heap = BinaryHeap::new();
        for k in [0, m] {
            for (i, iv) in self.h[k].iter().enumerate() {
                if iv.1 >= 0.0 {
                    label[k][i] = iv.0.max(0.0);
                    heap.push(Label(label[k][i], k, i));
                }
            }
        }
        while let Some(Label(b, j, p)) = heap.pop() {
            if b > label[j][p] {
                continue;
            }
            if j == self.start {
                return Some(b);
            }
            let mut moves: Vec<Move> = vec![(j, both[j].as_slice(), both[j][p], 0.0)];
            if j > 0 {
                moves.push((j - 1, above[j - 1].as_slice(), below[j][p], self.up[j - 1]));
            }
            if j < m {
                moves.push((j + 1, below[j + 1].as_slice(), above[j][p], self.down[j]));
            }
            for (k, comps, c, step) in moves {
                let Some(c) = c else { continue };
                for (i, iv) in self.h[k].iter().enumerate() {
                    let cand = iv.0.max(b + step);
                    if comps[i] == Some(c) && cand <= iv.1 && cand < label[k][i] {
                        label[k][i] = cand;
                        heap.push(Label(cand, k, i));
                    }
                }
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const INF: f64 = f64::INFINITY;

    /// Three nodes, the start (1) in the middle, the goal node 2 free for σ ∈ [0, 0.5], the
    /// other end never free, steps 0.1. With the start free only from σ = 0.9 on, the node-only
    /// chain (and this search with free cells) leaves at 0.9 and waits between the nodes; a
    /// cell blocked for σ ∈ (0.5, 0.9) makes that impossible, so nothing reaches the goal.
    #[test]
    fn the_cell_set_forbids_waiting_where_nothing_is_free() {
        let h: Vec<Set> = vec![vec![], vec![(0.0, 0.2), (0.9, INF)], vec![(0.0, 0.5)]];
        let open: Vec<Set> = vec![vec![(0.0, INF)], vec![(0.0, INF)]];
        let gap: Vec<Set> = vec![vec![(0.0, INF)], vec![(0.0, 0.5), (0.9, INF)]];
        let line = |cells: Vec<Set>| Line {
            h: h.clone(),
            cells,
            up: vec![0.1, 0.1],
            down: vec![0.1, 0.1],
            start: 1,
        };
        // The start also free in [0, 0.2]: leave at 0.1, arrive at 0, cells or not.
        assert_eq!(line(open.clone()).lower(), Some(0.1));
        assert_eq!(line(gap.clone()).lower(), Some(0.1));
        // The start free only from 0.9 on.
        let mut l = line(gap);
        l.h[1] = vec![(0.9, INF)];
        assert_eq!(l.lower(), None);
        let mut l = line(open);
        l.h[1] = vec![(0.9, INF)];
        assert_eq!(l.lower(), Some(0.9));
    }
}
