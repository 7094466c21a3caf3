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
//!
//! # The signed value
//!
//! With `signed` (a requirement with safe arcs, free space) V is not floored at 0 in the
//! capture basin: a target that reaches E on a step on which the observer turns the rod at
//! rate ω, with the rod at φ off the safe arcs, scores the terminal payoff
//!
//! ```text
//! P = max(−Vt · Δ_σ(φ) / |ω|, −B),   B = `BAND_CELLS` cells,
//! ```
//!
//! Δ_σ(φ) the turn left to the goal in ω's sense σ: −Vt × the time the rod still needs at
//! that rate, the distance the target would have had to start farther back to arrive with
//! the rod. P is 0 on the goal, negative off it, and continuous; it continues the positive
//! side's "distance the target falls short by" with the same slope to first order, so V
//! has no kink at the basin's edge for the interpolation to bias.
//!
//! **The rate at the arrival heading.** With the arriving step's own rate ω the target
//! chooses |ω| by the heading of its last step: close to E a detour costs it next to
//! nothing, so it arrives along the heading that slows the rod most, |ω| → (Vo − Vt)/Lss,
//! and the slope of P against the start distance becomes ω_play/ω_min > 1 (up to
//! (Vo + Vt)/(Vo − Vt)): a concave kink at V = 0 again, which the interpolation biases
//! towards the target (L\* read 0.8–3.4 % high on 41-node grids, docs/game.md). With an
//! arrival heading ψ\* (`KernelSettings::arrival_heading`; `vigil game` takes the
//! fixed-sense optimal play's) the rate is ω_σ(Vt·(cos ψ\*, sin ψ\*), φ), a function of
//! the state alone that the target cannot choose; the slope is 1 on plays that arrive along
//! ψ\* and near it to first order in the heading's error. The zero level is the same for
//! every choice (P < 0 exactly off the goal). (The terminal payoff
//! sd(0, K_σ) of the maximal-rate observer's reachable set was tried first: its slope is
//! 1/3 to 1/19 of the positive side's, and L\* read 0.8–2.9 % low, docs/game.md). The
//! positive part of V is the unsigned value (the payoffs agree on every play the observer
//! wins), so the kernel {V > 0} is the same set. The floor −B (a narrow band) is a
//! monotone transform of the payoff, g(x) = max(x, −B), so the game's value is g of the
//! unfloored one and the zero level is unchanged; it keeps the sweeps from raising the
//! deep basin from its loose initial bound (a value constant along optimal plays, so the
//! zero level never reads values near −B).
//!
//! **The lower bound** beyond the window and as the initial guess is
//! g(c · max_σ sd(E − q, K_σ(φ, Δ_σ))) where negative (else as unsigned), c = (Vo + Vt)/(Vo −
//! Vt), sd the signed distance and K_σ(φ, Δ_σ) the maximal-rate observer's reachable
//! displacements over the turn left ([`SupportTable::signed_distance`]). Sound: under the
//! maximal-rate observer in sense σ the target's displacement y₁ until it reaches E lies in
//! K[φ, φ₁], K[φ → G] = K[φ, φ₁] ⊕ K[φ₁ → G] (Aumann additivity: support functions add), and
//! for y₁ ∈ A, sd(y₁, A ⊕ B) = max_u ⟨u, y₁⟩ − h_A(u) − h_B(u) ≤ max_u −h_B(u) = sd(0, B); so
//! sd(0, K[φ₁ → G]) ≥ sd(E − q, K[φ → G]). Then |ω| ≥ (Vo − Vt)/Lss and h_{K[φ₁ → G]}(u) ≥
//! Δ·Vt·Lss/(Vo + Vt) for every u (the target runs along u at Vt, the rod turns at most at
//! (Vo + Vt)/Lss), so P ≥ −Vt·Lss·Δ/(Vo − Vt) ≥ c·sd(0, K[φ₁ → G]) ≥ c·sd(E − q, K[φ → G]); a
//! play the observer wins scores ≥ 0, and more than the distance to K when that is positive.
//!
use super::answers::Rate;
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
    /// V is signed (see the module docs); `None` when it is floored at 0.
    signed: Option<Signed>,
}

/// The constants of a signed V (see the module docs).
struct Signed {
    /// The maximal rates in each sense (positive, negative) against the target arriving at
    /// the arrival heading ψ*, when one is given.
    rates: Option<[Rate; 2]>,
    /// The lower bound at E at every φ node, the payoff of an arrival without a turn.
    payoff: Vec<f64>,
    /// c = (Vo + Vt)/(Vo − Vt).
    scale: f64,
    /// −B, the narrow band's floor.
    floor: f64,
    /// Vt.
    vt: f64,
}

/// The narrow band of a signed V: its floor −B, in cells (8: well beyond the interpolation
/// stencils at the zero level).
const BAND_CELLS: f64 = 8.0;

impl Goal {
    /// The goal of escaping at `e` with the rod off `arcs` (`Mode::Reach`) or of viability;
    /// with `signed` (and safe arcs) V is signed on `grid` (see the module docs).
    pub fn new(
        mode: Mode,
        e: Vec2,
        arcs: ArcCells,
        k: &Kinematics,
        observer: Observer,
        signed: Option<(&Grid, Option<f64>)>,
    ) -> Self {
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
        let mut goal = Goal {
            mode,
            e,
            arcs,
            outer,
            senses,
            signed: None,
        };
        if let Some((grid, heading)) = signed.filter(|_| !goal.outer.is_empty()) {
            let rates = heading.filter(|h| h.is_finite()).map(|psi| {
                let v = Vec2::new(psi.cos(), psi.sin()) * k.vt();
                [1.0, -1.0].map(|m| Rate::new(grid, k, v, m))
            });
            let mut constants = Signed {
                rates,
                payoff: Vec::new(),
                scale: (k.vo() + k.vt()) / (k.vo() - k.vt()),
                floor: -BAND_CELLS * grid.h,
                vt: k.vt(),
            };
            constants.payoff = (0..grid.nphi)
                .map(|j| constants.lower(goal.signed_bound(grid, goal.e, j as f64)))
                .collect();
            goal.signed = Some(constants);
        }
        goal
    }

    /// The senses the observer may turn in.
    pub fn senses(&self) -> &'static [Sense] {
        self.senses
    }

    /// True when V is signed (see the module docs).
    pub fn is_signed(&self) -> bool {
        self.signed.is_some()
    }

    /// The terminal payoff of a signed V (module docs) when the target reaches E with the
    /// rod at φ-cell coordinate `u` (any real) on a step of `grid` that turns it by `turn`
    /// φ cells; without a turn, the lower bound at E (linear between the φ nodes, periodic).
    /// 0 when V is not signed.
    pub fn arrival(&self, grid: &Grid, u: f64, turn: f64) -> f64 {
        let Some(sg) = &self.signed else {
            return 0.0;
        };
        if turn != 0.0 {
            let sense = if turn > 0.0 {
                Sense::Positive
            } else {
                Sense::Negative
            };
            let cells = self.arcs.cells_to(u, sense);
            let time = match &sg.rates {
                Some([pos, neg]) => {
                    let rate = if turn > 0.0 { pos } else { neg };
                    cells / rate.at(u).abs()
                }
                None => cells * grid.dt / turn.abs(),
            };
            return (-sg.vt * time).max(sg.floor);
        }
        let n = sg.payoff.len();
        let u = u.rem_euclid(n as f64);
        let lo = (u.floor() as usize).min(n - 1);
        let w = u - lo as f64;
        let (a, b) = (sg.payoff[lo], sg.payoff[(lo + 1) % n]);
        a + w * (b - a)
    }

    /// max over the senses of sd(E − q, K_σ(φ, Δ_σ)) at φ-cell coordinate `u` (a
    /// requirement with safe arcs).
    fn signed_bound(&self, grid: &Grid, q: Vec2, u: f64) -> f64 {
        let (y, phi) = (self.e - q, grid.angle(u));
        self.outer
            .iter()
            .map(|t| {
                let cells = self.arcs.cells_to(u, t.sense());
                t.signed_distance(y, phi, cells * grid.hphi)
            })
            .fold(f64::NEG_INFINITY, f64::max)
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
        if self.arcs.contains(u) {
            return (self.e - q).norm();
        }
        let bound = self.signed_bound(grid, q, u);
        match &self.signed {
            Some(sg) => sg.lower(bound),
            None => bound.max(0.0),
        }
    }

    /// The level below which a change of V does not keep the sweeps going: −B/2, half the
    /// narrow band's floor, for a signed V (module docs), −∞ otherwise. Deep in the capture
    /// basin V creeps up from its loose lower bound over thousands of sweeps (0.9 / 0° /
    /// 90° at the default grid: 2,402 sweeps, against 23 with this level and the same L\*
    /// to 6 digits). The values there are still updated, and keep their columns'
    /// neighbours updated, until the sweeps stop (when their columns stopped being updated
    /// instead, a level of −2 cells read L\* 0.06 cell high at 0.9 / 20° / 120° on 41 nodes).
    pub fn settled_below(&self) -> f32 {
        match &self.signed {
            Some(sg) => (0.5 * sg.floor) as f32,
            None => f32::NEG_INFINITY,
        }
    }

    /// The level of V above which a state is kept: half a cell `h` for a requirement (the
    /// scheme smears V's kink at the capture basin over about a cell), 0 for a signed V (no
    /// kink), ½ for viability.
    pub fn threshold(&self, h: f64) -> f64 {
        match self.mode {
            Mode::Reach if self.is_signed() => 0.0,
            Mode::Reach => 0.5 * h,
            Mode::Viability => 0.5,
        }
    }
}

impl Signed {
    /// The signed lower bound from the signed distance `sd` (module docs): `sd` where it is
    /// positive, else max(c·sd, −B).
    fn lower(&self, sd: f64) -> f64 {
        if sd >= 0.0 {
            sd
        } else {
            (self.scale * sd).max(self.floor)
        }
    }
}
