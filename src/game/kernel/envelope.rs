//! An upper envelope of the value: what the straight-running target forces, in closed form.
//!
//! One strategy of the target is to run straight at E at full speed. Against it the
//! observer's problem is one-dimensional and autonomous (the rate interval depends on φ
//! alone while v is fixed), so its best answer is the maximal rate in one sense until the
//! rod reaches the nearest safe arc in that sense: the time T*(θ, Δ_σ) of
//! [`Kinematics::time`] with θ = φ + π/2 − ψ the rod's angle to the heading ψ of E − p and
//! Δ_σ the turn left to the arc, minimised over the senses the observer may use. The target
//! is then |p − E| − Vt·T* from E, or has reached E (V = 0) when that is negative, so
//!
//! ```text
//! V(p, φ) ≤ S(p, φ) = max(0, |p − E| − Vt · min_σ T*(θ, Δ_σ))
//! ```
//!
//! for the true value of the free-space game, at every state. With obstacles the same run
//! is open to the target wherever the segment from p to E is free for it, and there the
//! obstacles only take answers away from the observer (a blocked rod loses), so S still
//! bounds V; elsewhere there is no cap. The sweeps cap every node at S: the cap is sound (it
//! never takes V above its true value where V was not already), and it removes most of the
//! upward bias that interpolating V's kink at the capture basin gives (docs/game.md). There
//! is none for viability or without safe arcs.

use std::f64::consts::FRAC_PI_2;

use rayon::prelude::*;

use super::super::arena::Arena;
use super::goal::{Goal, Mode};
use super::grid::Grid;
use crate::bounds::Kinematics;

/// The straight-run value S at every node (empty: no envelope).
pub(super) struct Envelope {
    cap: Vec<f32>,
}

impl Envelope {
    /// S at every node of `grid` for `goal`, +∞ in the columns from which `arena` does not
    /// let the target run straight to E; empty for viability or without safe arcs.
    pub fn new(grid: &Grid, goal: &Goal, k: &Kinematics, arena: &dyn Arena) -> Self {
        if goal.mode != Mode::Reach || goal.arcs.is_empty() {
            return Envelope { cap: Vec::new() };
        }
        let nphi = grid.nphi;
        let free = arena.is_free_space();
        let cap = (0..grid.columns())
            .into_par_iter()
            .flat_map_iter(|c| {
                let open = free || arena.target_can_move(grid.point(c), goal.e);
                (0..nphi).map(move |j| {
                    if open {
                        straight(grid, goal, k, c, j) as f32
                    } else {
                        f32::INFINITY
                    }
                })
            })
            .collect();
        Envelope { cap }
    }

    /// True when V is capped (a requirement with safe arcs).
    pub fn is_active(&self) -> bool {
        !self.cap.is_empty()
    }

    /// `v` capped at S of node `idx` (unchanged without an envelope).
    #[inline]
    pub fn cap(&self, idx: usize, v: f32) -> f32 {
        self.cap.get(idx).map_or(v, |&s| v.min(s))
    }
}

/// S at column `c`, φ node `j`: |p − E| on a safe arc, 0 at E.
fn straight(grid: &Grid, goal: &Goal, k: &Kinematics, c: usize, j: usize) -> f64 {
    let r = goal.e - grid.point(c);
    let d = r.norm();
    if goal.arcs.on_arc[j] {
        return d;
    }
    if d == 0.0 {
        return 0.0;
    }
    let u = j as f64;
    let theta = grid.angle(u) + FRAC_PI_2 - r.y.atan2(r.x);
    let time = goal
        .senses()
        .iter()
        .map(|&s| k.time(theta, goal.arcs.cells_to(u, s) * grid.hphi, s))
        .fold(f64::INFINITY, f64::min);
    (d - k.vt() * time).max(0.0)
}
