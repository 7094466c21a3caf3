//! What the target plays for, and the value it is held to beyond the window.
//!
//! With an escape requirement the target wants to reach E with the rod off the safe arcs
//! (V is the distance to E it can still force); for viability it only wants the rod not
//! free (V is the indicator of the kept nodes).
//!
//! # Beyond the window
//!
//! For a requirement, the maximal-rate observer turning in sense σ keeps the target at least
//! G_σ(E − q, φ, Δ_σ) from E, with Δ_σ the turn left to the nearest safe arc in that sense
//! and G_σ its support function ([`SupportTable`]): exact for that observer, a sound lower
//! bound for the optimal one in free space. The value used is the best of the senses the
//! observer may use, |E − q| on a safe arc and 0 without safe arcs. For viability it is 1:
//! beyond the window the plane is taken as empty.

use super::arcs::ArcCells;
use super::grid::Grid;
use super::Observer;
use crate::bounds::Kinematics;
use crate::game::fixed_sense::SupportTable;
use crate::plane::{Sense, Vec2};

/// Table nodes of the maximal-rate observers' support functions used beyond the window.
const OUTER_TABLE: usize = 2048;

/// Which game the grid solves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Mode {
    /// Reach the safe arcs before the target reaches E (from below, V ← max(V, T V)).
    Reach,
    /// Keep the rod free forever (from above, V ← min(V, [T V ≥ ½]) on an indicator).
    Viability,
}

/// The game's goal: the mode, the escape point, its safe arcs and the value beyond the
/// window.
pub(super) struct Goal {
    /// Which game.
    pub mode: Mode,
    /// The escape point E (the origin, unused, for viability).
    pub e: Vec2,
    /// The safe arcs (none for viability).
    pub arcs: ArcCells,
    /// The maximal-rate observer's support function in each sense the observer may use
    /// (empty unless a requirement has safe arcs).
    outer: Vec<SupportTable>,
    /// The senses the observer may turn in.
    senses: &'static [Sense],
}

impl Goal {
    /// The goal of escaping at `e` with the rod off `arcs` (`Mode::Reach`) or of viability.
    pub fn new(mode: Mode, e: Vec2, arcs: ArcCells, k: &Kinematics, observer: Observer) -> Self {
        let senses: &'static [Sense] = match observer {
            Observer::Optimal => &[Sense::Positive, Sense::Negative],
            Observer::MaximalRate(Sense::Positive) => &[Sense::Positive],
            Observer::MaximalRate(Sense::Negative) => &[Sense::Negative],
        };
        let outer = if mode == Mode::Reach && !arcs.is_empty() {
            senses
                .iter()
                .map(|&s| SupportTable::new(k, s, OUTER_TABLE))
                .collect()
        } else {
            Vec::new()
        };
        Goal {
            mode,
            e,
            arcs,
            outer,
            senses,
        }
    }

    /// The senses the observer may turn in.
    pub fn senses(&self) -> &'static [Sense] {
        self.senses
    }

    /// The value used beyond the window at position `q` and φ-cell coordinate `u` of
    /// `grid` (see the module docs).
    pub fn outer(&self, grid: &Grid, q: Vec2, u: f64) -> f64 {
        if self.mode == Mode::Viability {
            return 1.0;
        }
        if self.arcs.is_empty() {
            return 0.0;
        }
        let y = self.e - q;
        if self.arcs.contains(u) {
            return y.norm();
        }
        let phi = grid.angle(u);
        self.outer
            .iter()
            .map(|t| {
                let cells = self.arcs.cells_to(u, t.sense());
                t.distance(y, phi, cells * grid.hphi)
            })
            .fold(0.0, f64::max)
    }

    /// The level of V above which a state is kept: half a cell `h` for a requirement (the
    /// scheme smears V's kink at the capture basin over about a cell), ½ for viability.
    pub fn threshold(&self, h: f64) -> f64 {
        match self.mode {
            Mode::Reach => 0.5 * h,
            Mode::Viability => 0.5,
        }
    }
}
