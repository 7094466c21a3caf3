//! The semi-Lagrangian operator on one column and the sweeps to its fixed point.
//!
//! # The operator
//!
//! For target action v from column p and φ node j, the observer lands on any φ node j′ it
//! reaches in the step (module `rules`):
//!
//! ```text
//! option(v, j′)   = min( Ṽ(p + v Δt, φ_j′),  min over the φ nodes from j to j′ of c(p, ·) )
//! (T V)(p, j)     = min over allowed v of max over reached j′ of option(v, j′)
//! V ← min(V, T V)
//! ```
//!
//! Ṽ is bilinear in (x, y) over the landing cell's allowed corners (renormalised; no allowed
//! corner: 0) and read at the node φ_j′ (no interpolation in φ); beyond the lattice it is the
//! cap in the open plane. A target action is allowed from a column when its straight move
//! stays in the free space; standing always is. The least clearance over the swept nodes is
//! a running minimum as j′ moves away from j.
//!
//! # Sweeps
//!
//! From V₀ = c the values only decrease. Each sweep is Jacobi-style (it reads the previous
//! sweep's values only, so the result does not depend on the threads) and recomputes only
//! the columns within one step of a column that changed in the sweep before; the iteration
//! stops when no value moves by more than the tolerance. Two buffers are swapped after
//! every sweep, as in [`crate::game::kernel`].
//!
//! # Time to loss
//!
//! The minimum-time game on the same lattice, moves and rules: T = 0 where the rod is
//! blocked (c = 0), and
//!
//! ```text
//! T(p, j) = min( T_max, min over allowed v of max over reached j′ of option(v, j′) )
//! option(v, j′) = Δt + T̃(p + v Δt, φ_j′)      (0 when the rule sweeps a blocked node)
//! ```
//!
//! the time in which the target forces the rod to be blocked against the observer's best
//! answers, capped at T_max = H + Δt (never within the horizon). It is the same operator
//! with the landing raised by Δt and the clearance replaced by the mask T_max / 0
//! (free / blocked): min(landing, least mask over the sweep) is the landing when the sweep
//! is free and 0 when it is not. Iterated from T₀ = the mask, it only decreases, as V does.
//! It ranks the lost states, where V is 0 or flat: the kernel adversary descends it
//! ([`crate::strategy::KernelPolicy::best_time`]).

use rayon::prelude::*;

use super::lattice::Lattice;
use super::rules::{Reach, Tables};
use crate::game::arena::Arena;

/// Everything a sweep reads.
pub(super) struct Sweep<'a> {
    /// The lattice.
    pub lattice: &'a Lattice,
    /// The observer's answers to the target's actions.
    pub tables: &'a Tables,
    /// Per column: a target position.
    pub allowed: &'a [bool],
    /// Per column and action: the move stays in the free space.
    pub moves: &'a [bool],
    /// The clearance per node.
    pub clearance: &'a [f32],
    /// The value beyond the lattice (the cap in the open plane, 0 in a room).
    pub beyond: f32,
    /// Added to every landing's value: 0 for V, Δt for the time to loss.
    pub offset: f32,
}

/// Per-thread scratch space.
struct Scratch {
    /// The landing's interpolated column.
    column: Vec<f32>,
    /// The target's best over the actions.
    target: Vec<f32>,
}

/// Where a step lands.
enum Landing {
    /// In a cell with an allowed corner: `Scratch::column` holds it.
    Inside,
    /// In a cell without one: lost.
    Dead,
    /// Beyond the lattice.
    Beyond,
}

/// Per column and action of `tables`: whether the move from the column's position stays in
/// the free space of `arena` (standing always does; nothing from a column that is not a
/// target position).
pub(super) fn allowed_moves(
    arena: &dyn Arena,
    lattice: &Lattice,
    tables: &Tables,
    allowed: &[bool],
) -> Vec<bool> {
    let dt = lattice.dt;
    (0..lattice.columns())
        .into_par_iter()
        .flat_map_iter(|c| {
            let p = lattice.point(c);
            tables.actions.iter().map(move |&v| {
                allowed[c] && (v.norm() == 0.0 || arena.target_can_move(p, p + v * dt))
            })
        })
        .collect()
}

impl Sweep<'_> {
    /// Recomputes column `c` from `old` into `out`; true when a value moved by more than
    /// `tol`.
    fn update_column(
        &self,
        old: &[f32],
        c: usize,
        out: &mut [f32],
        s: &mut Scratch,
        tol: f32,
    ) -> bool {
        let (l, t) = (self.lattice, self.tables);
        let n = l.nphi;
        let base = c * n;
        let clearance = &self.clearance[base..base + n];
        s.target.fill(f32::INFINITY);
        let p = l.point(c);
        for (a, &v) in t.actions.iter().enumerate() {
            if !self.moves[c * t.actions.len() + a] {
                continue;
            }
            match self.land(old, p + v * l.dt, s) {
                Landing::Inside => s.column[..n].iter_mut().for_each(|x| *x += self.offset),
                Landing::Dead => s.column[..n].fill(0.0),
                Landing::Beyond => s.column[..n].fill(self.beyond),
            }
            let reach = &t.reach[a * n..(a + 1) * n];
            for (j, (tj, &r)) in s.target.iter_mut().zip(reach).enumerate() {
                *tj = tj.min(best_landing(&s.column[..n], clearance, j, r));
            }
        }
        let mut changed = false;
        for (j, o) in out.iter_mut().enumerate() {
            let was = old[base + j];
            let now = was.min(s.target[j]).max(0.0);
            changed |= was - now > tol;
            *o = now;
        }
        changed
    }

    /// Interpolates `old` at landing position `q` into `s.column`.
    fn land(&self, old: &[f32], q: crate::plane::Vec2, s: &mut Scratch) -> Landing {
        let n = self.lattice.nphi;
        let Some(cell) = self.lattice.cell(q) else {
            return Landing::Beyond;
        };
        let mut w = cell.weights.map(|x| x as f32);
        for (wk, &ck) in w.iter_mut().zip(&cell.columns) {
            if !self.allowed[ck] {
                *wk = 0.0;
            }
        }
        let sum: f32 = w.iter().sum();
        if sum <= 0.0 {
            return Landing::Dead;
        }
        let w = w.map(|x| x / sum);
        let b = cell.columns.map(|ck| ck * n);
        let corner = |k: usize| &old[b[k]..b[k] + n];
        let (c0, c1, c2, c3) = (corner(0), corner(1), corner(2), corner(3));
        let corners = c0.iter().zip(c1).zip(c2.iter().zip(c3));
        for (out, ((v0, v1), (v2, v3))) in s.column[..n].iter_mut().zip(corners) {
            *out = w[0] * v0 + w[1] * v1 + w[2] * v2 + w[3] * v3;
        }
        Landing::Inside
    }
}

/// The observer's best landing from φ node `j` over `reach`: the largest min(landing value,
/// least clearance over the nodes swept from `j`); the full rates' landings between two
/// nodes read the value linearly and the clearance of both.
fn best_landing(landing: &[f32], clearance: &[f32], j: usize, reach: Reach) -> f32 {
    let n = landing.len();
    let mut best = landing[j].min(clearance[j]);
    for (steps, w, dir) in [(reach.up, reach.w_up, 1), (reach.down, reach.w_down, n - 1)] {
        let mut swept = clearance[j];
        let mut i = j;
        for _ in 0..steps {
            i = (i + dir) % n;
            swept = swept.min(clearance[i]);
            best = best.max(landing[i].min(swept));
        }
        if w > 0.0 {
            let next = (i + dir) % n;
            let value = landing[i] + w * (landing[next] - landing[i]);
            best = best.max(value.min(swept.min(clearance[next])));
        }
    }
    best
}

/// The converged (or last) values and the work done.
pub(super) struct Iteration {
    /// Node values.
    pub values: Vec<f32>,
    /// Sweeps done.
    pub sweeps: usize,
    /// Column updates summed over the sweeps.
    pub column_updates: u64,
    /// False when `max_sweeps` stopped the iteration before its fixed point.
    pub converged: bool,
}

/// Sweeps from V₀ = c until no value moves by more than `tol` or `max_sweeps` sweeps are
/// done; `progress` hears of every sweep (sweeps done, `max_sweeps`).
pub(super) fn iterate(
    sweep: &Sweep,
    tol: f32,
    max_sweeps: usize,
    progress: Option<&dyn crate::progress::Progress>,
) -> Iteration {
    let l = sweep.lattice;
    let n = l.nphi;
    let reach = (l.dt
        * sweep
            .tables
            .actions
            .iter()
            .map(|v| v.norm())
            .fold(0.0, f64::max)
        / l.h)
        .ceil() as usize
        + 1;
    let mut old: Vec<f32> = sweep.clearance.to_vec();
    let mut next = old.clone();
    let mut dirty: Vec<bool> = sweep.allowed.to_vec();
    let mut was_active = vec![false; l.columns()];
    let (mut sweeps, mut column_updates, mut converged) = (0, 0u64, false);
    while sweeps < max_sweeps {
        let mut active = l.dilate(&dirty, reach);
        for (a, &ok) in active.iter_mut().zip(sweep.allowed) {
            *a &= ok;
        }
        let count = active.iter().filter(|&&a| a).count();
        if count == 0 {
            converged = true;
            break;
        }
        column_updates += count as u64;
        sweeps += 1;
        let prev = &old;
        dirty = next
            .par_chunks_mut(n)
            .enumerate()
            .map_init(
                || Scratch {
                    column: vec![0.0; n],
                    target: vec![0.0; n],
                },
                |s, (c, out)| {
                    if active[c] {
                        sweep.update_column(prev, c, out, s, tol)
                    } else {
                        if was_active[c] {
                            out.copy_from_slice(&prev[c * n..(c + 1) * n]);
                        }
                        false
                    }
                },
            )
            .collect();
        std::mem::swap(&mut old, &mut next);
        was_active = active;
        if let Some(p) = progress {
            p.advance(sweeps, max_sweeps);
        }
    }
    Iteration {
        values: old,
        sweeps,
        column_updates,
        converged,
    }
}
