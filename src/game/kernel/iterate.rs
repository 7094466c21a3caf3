//! The sweeps to the fixed point V = T V, from the initial values.
//!
//! # Initial values
//!
//! For a requirement a lower bound: |p − E| on the safe arcs, 0 off them inside the window
//! (the signed lower bound of `goal` for a signed V), the outer value on the ring; for viability 1 (every free node kept). Blocked nodes are 0.
//! The ring keeps its values.
//!
//! # Sweeps
//!
//! Each sweep is Jacobi-style: every column updated reads the previous sweep's values only,
//! so the result does not depend on the threads. A column can only change when a column it
//! reads changed, so a sweep updates only the columns within one step (`pad` columns,
//! Chebyshev) of a column that changed in the sweep before; the iteration has converged when
//! none changed by more than `tolerance`·cell (for a signed V, when none did above
//! `Goal::settled_below`, deep in the capture basin: deeper changes still keep their
//! columns' neighbours updated until then, but do not keep the sweeps going). The values live in two
//! buffers swapped after every sweep: the new sweep writes the updated columns, and copies
//! from the previous sweep only the columns that the sweep before it updated and this one
//! does not (elsewhere the two buffers agree already).
//!
//! With a watched ray (`KernelSettings::watch`, a signed V) the sweeps also stop when its
//! L\*, read every `WATCH_SWEEPS` sweeps, moved by at most `tolerance`·cell between two
//! readings.

use rayon::prelude::*;

use super::goal::Mode;
use super::update::{Change, Scratch, Sweep};
use super::{Game, WATCH_SWEEPS};

/// A watched ray's L\* read from the values (`KernelSettings::watch`; `None` when the target
/// wins all along it).
pub(super) type Watch<'a> = &'a dyn Fn(&[f32]) -> Option<f64>;

/// The converged (or last) values and the work done.
pub(super) struct Iteration {
    /// Node values, column by column.
    pub values: Vec<f32>,
    /// Sweeps done.
    pub sweeps: usize,
    /// Column updates summed over the sweeps.
    pub column_updates: u64,
    /// False when `max_sweeps` stopped the iteration first.
    pub converged: bool,
    /// The watched ray's L\* settled first (`KernelSettings::watch`).
    pub settled_on_ray: bool,
}

/// Sweeps `sweep`'s operator from the initial values until no column changes by more than
/// `tol`, `watch` (a ray's L\*, read every `WATCH_SWEEPS` sweeps) moves by at most `tol`
/// between two readings, or `max_sweeps` sweeps are done.
pub(super) fn iterate(
    sweep: &Sweep,
    tol: f32,
    max_sweeps: usize,
    watch: Option<Watch>,
) -> Iteration {
    let game = sweep.game;
    let (nt, nphi) = (game.grid.nt, game.grid.nphi);
    let rules = sweep.tables.mults.len();
    let mut old = initial_values(game);
    let mut next = old.clone();
    let mut dirty: Vec<bool> = (0..nt * nt).map(|c| updatable(game, c)).collect();
    let mut was_active = vec![false; nt * nt];
    let (mut sweeps, mut column_updates, mut converged) = (0, 0u64, false);
    let (mut reading, mut settled_on_ray): (Option<Option<f64>>, bool) = (None, false);
    while sweeps < max_sweeps {
        let active = active_columns(game, &dirty);
        let count = active.iter().filter(|&&a| a).count();
        if count == 0 {
            converged = true;
            break;
        }
        column_updates += count as u64;
        sweeps += 1;
        let prev = &old;
        let changes: Vec<Change> = next
            .par_chunks_mut(nphi)
            .enumerate()
            .map_init(
                || Scratch::new(nphi, rules),
                |scratch, (c, out)| {
                    if active[c] {
                        sweep.update_column(prev, c, out, scratch, tol)
                    } else {
                        if was_active[c] {
                            out.copy_from_slice(&prev[c * nphi..(c + 1) * nphi]);
                        }
                        Change::default()
                    }
                },
            )
            .collect();
        std::mem::swap(&mut old, &mut next);
        was_active = active;
        dirty = changes.iter().map(|c| c.moved).collect();
        if !changes.iter().any(|c| c.counted) {
            converged = true;
            break;
        }
        if let Some(read) = watch.filter(|_| sweeps % WATCH_SWEEPS == 0) {
            let now = read(&old);
            settled_on_ray = match (reading, now) {
                (Some(Some(a)), Some(b)) => (a - b).abs() <= f64::from(tol),
                _ => false,
            };
            if settled_on_ray {
                converged = true;
                break;
            }
            reading = Some(now);
        }
    }
    Iteration {
        values: old,
        sweeps,
        column_updates,
        converged,
        settled_on_ray,
    }
}

/// True when column `c` is updated at all: inside the window, its target position allowed.
fn updatable(game: &Game, c: usize) -> bool {
    game.grid.inner(c) && game.mask.column_allowed(c)
}

/// The columns to update after the `dirty` ones changed: those within one step of them.
fn active_columns(game: &Game, dirty: &[bool]) -> Vec<bool> {
    let mut active = dilate(dirty, game.grid.nt, game.grid.pad);
    for (c, a) in active.iter_mut().enumerate() {
        *a = *a && updatable(game, c);
    }
    active
}

/// The initial values (see the module docs), node by node.
fn initial_values(game: &Game) -> Vec<f32> {
    let (grid, goal) = (&game.grid, &game.goal);
    let nphi = grid.nphi;
    (0..grid.columns() * nphi)
        .into_par_iter()
        .map(|idx| {
            let (c, j) = (idx / nphi, idx % nphi);
            if game.mask.blocked(idx) {
                return 0.0;
            }
            let p = grid.point(c);
            match goal.mode {
                Mode::Viability => 1.0,
                Mode::Reach if goal.arcs.on_arc[j] => (p - goal.e).norm() as f32,
                Mode::Reach if grid.inner(c) && !goal.is_signed() => 0.0,
                Mode::Reach => goal.outer(grid, p, j as f64) as f32,
            }
        })
        .collect()
}

/// Columns within `reach` (Chebyshev) of a dirty column, on an n × n lattice.
fn dilate(dirty: &[bool], n: usize, reach: usize) -> Vec<bool> {
    // Separable: rows, then columns.
    let mut rows = vec![false; n * n];
    for i in 0..n {
        for k in 0..n {
            if dirty[i * n + k] {
                let (lo, hi) = (k.saturating_sub(reach), (k + reach).min(n - 1));
                for kk in lo..=hi {
                    rows[i * n + kk] = true;
                }
            }
        }
    }
    let mut out = vec![false; n * n];
    for i in 0..n {
        for k in 0..n {
            if rows[i * n + k] {
                let (lo, hi) = (i.saturating_sub(reach), (i + reach).min(n - 1));
                for ii in lo..=hi {
                    out[ii * n + k] = true;
                }
            }
        }
    }
    out
}
