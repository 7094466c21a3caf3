//! The semi-Lagrangian operator T on one column: the target's worst action against the
//! observer's best answer at every φ node off the safe arcs.
//!
//! For target action v from column p and rate rule ω, node (p, φ) takes
//!
//! ```text
//! d(E; p, p + λ v Δt)                         if the step reaches a safe arc at λ ≤ 1
//! min(d(E; p, p + v Δt), Ṽ(p + v Δt, φ'))     otherwise, φ' where the rule takes the rod
//! ```
//!
//! (d(E; a, b) the distance from E to the segment ab, +∞ for viability), and
//! (T V)(p, φ) = min over v of max over ω. Ṽ interpolates bilinearly in (x, y), over the
//! landing cell's allowed corners (renormalised), and linearly in φ, periodic; a landing
//! beyond the lattice takes the outer value. With a mask an answer is lost (0) when a corner
//! of its landing cell with weight is blocked at the φ nodes used, when the rod sweeps a
//! blocked node of the starting column, or when no corner of the cell is allowed.
//!
//! For a signed V (module `goal`) a step on which the target reaches E at λ scores the
//! terminal payoff P at the rod's angle then, φ + λ (φ' − φ), and the step's rate, unless the
//! rod reached a safe arc first.
//!
//! The new value is V ← min(S, max(V, T V)) for a requirement (S the straight-run envelope
//! of `envelope`, +∞ where that run is not open to the target) and V ← [V > 0 and T V ≥ ½] for viability;
//! blocked nodes stay 0.

use super::actions::Actions;
use super::answers::{Answers, Tables};
use super::goal::Mode;
use super::Game;
use crate::plane::Vec2;

/// Everything a sweep reads.
pub(super) struct Sweep<'a> {
    /// The discretised game.
    pub game: &'a Game,
    /// The target's actions.
    pub actions: &'a Actions,
    /// The observer's answers.
    pub tables: &'a Tables,
}

/// What an update did to a column.
#[derive(Clone, Copy, Default)]
pub(super) struct Change {
    /// A value moved by more than the tolerance: the columns within a step are updated in
    /// the next sweep.
    pub moved: bool,
    /// One did so above `Goal::settled_below`: the iteration has not converged.
    pub counted: bool,
}

/// Per-thread scratch space of a sweep.
pub(super) struct Scratch {
    /// Bilinear column at the landing position, with the first value repeated at the end.
    column: Vec<f32>,
    /// A landing corner is not free (masked arenas), likewise.
    blocked: Vec<bool>,
    /// Value of one rate rule.
    option: Vec<f32>,
    /// The observer's best over the rules of one action.
    observer: Vec<f32>,
    /// The target's best over the actions.
    target: Vec<f32>,
    /// Answers to the move onto E, computed per column.
    onto: Vec<Answers>,
}

impl Scratch {
    /// Scratch for `nphi` φ nodes and `rules` rate rules.
    pub fn new(nphi: usize, rules: usize) -> Self {
        Scratch {
            column: vec![0.0; nphi + 1],
            blocked: vec![false; nphi + 1],
            option: vec![0.0; nphi],
            observer: vec![0.0; nphi],
            target: vec![0.0; nphi],
            onto: (0..rules).map(|_| Answers::new(nphi)).collect(),
        }
    }
}

/// The column being updated: its index, target position p, and p − E in single precision.
struct Start {
    c: usize,
    p: Vec2,
    r: [f32; 2],
}

/// One step of the target: where it lands, its displacement v Δt (single precision), its
/// closest approach to E on the way.
struct Step {
    q: Vec2,
    d: [f32; 2],
    seg: f32,
    /// For a signed V: the fraction of the step at which the target reaches E (its closest
    /// approach within [`ARRIVAL`] cells of E), if it does.
    arrive: Option<f32>,
    landing: Landing,
}

/// A step whose closest approach to E is within this many cells has reached E (the move
/// onto E lands on it exactly; a full-speed heading passes E only by accident).
const ARRIVAL: f32 = 1e-4;

/// Where a step lands.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Landing {
    /// In a lattice cell: `Scratch::column` (and `blocked`) hold its interpolated column.
    Inside,
    /// In a lattice cell with no allowed corner (a sliver of free space thinner than a
    /// cell): lost.
    Dead,
    /// Beyond the lattice: the outer value.
    Beyond,
}

impl Sweep<'_> {
    /// Recomputes column `c` from `old` into `out` (its off-arc nodes only); says whether a
    /// value moved by more than `tol`, and whether one did above `Goal::settled_below`.
    pub fn update_column(
        &self,
        old: &[f32],
        c: usize,
        out: &mut [f32],
        s: &mut Scratch,
        tol: f32,
    ) -> Change {
        let g = self.game;
        let p = g.grid.point(c);
        let r = p - g.goal.e;
        let start = Start {
            c,
            p,
            r: [r.x as f32, r.y as f32],
        };
        s.target.fill(f32::INFINITY);
        for a in 0..self.actions.slots() {
            if !self.actions.allowed(c, a) {
                continue;
            }
            let Some((v, answered)) = self.actions.velocity(p, a) else {
                continue;
            };
            match self.tables.get(answered) {
                Some(rules) => self.action(old, &start, v, rules, s),
                None => {
                    let mut onto = std::mem::take(&mut s.onto);
                    self.tables.fill(g, v, &mut onto);
                    self.action(old, &start, v, &onto, s);
                    s.onto = onto;
                }
            }
        }
        self.settle(old, c, out, s, tol)
    }

    /// Writes the new values of column `c` from the target's best, `s.target`, into `out`;
    /// says which moved by more than `tol`.
    fn settle(&self, old: &[f32], c: usize, out: &mut [f32], s: &Scratch, tol: f32) -> Change {
        let g = self.game;
        let base = c * g.grid.nphi;
        let mut change = Change::default();
        let settled = g.goal.settled_below();
        for &(from, to) in &g.goal.arcs.off {
            for j in from..to {
                let was = old[base + j];
                let now = if g.mask.blocked(base + j) {
                    0.0
                } else if g.goal.mode == Mode::Viability {
                    if was > 0.0 && s.target[j] >= 0.5 {
                        1.0
                    } else {
                        0.0
                    }
                } else {
                    g.envelope.cap(base + j, was.max(s.target[j]))
                };
                if (now - was).abs() > tol {
                    change.moved = true;
                    change.counted |= now.max(was) > settled;
                }
                out[j] = now;
            }
        }
        change
    }

    /// Folds target action `v` into `s.target`: the observer's best answer among `rules`
    /// at every node.
    fn action(&self, old: &[f32], start: &Start, v: Vec2, rules: &[Answers], s: &mut Scratch) {
        let off = &self.game.goal.arcs.off;
        let step = self.step(old, start, v, s);
        for &(lo, hi) in off {
            s.observer[lo..hi].fill(f32::NEG_INFINITY);
        }
        for rule in rules {
            self.answer(start, &step, rule, s);
            for &(lo, hi) in off {
                for (o, &x) in s.observer[lo..hi].iter_mut().zip(&s.option[lo..hi]) {
                    *o = o.max(x);
                }
            }
        }
        for &(lo, hi) in off {
            for (t, &x) in s.target[lo..hi].iter_mut().zip(&s.observer[lo..hi]) {
                *t = t.min(x);
            }
        }
    }

    /// The target's step `v` Δt from `start`, its landing interpolated from `old` into `s`.
    fn step(&self, old: &[f32], start: &Start, v: Vec2, s: &mut Scratch) -> Step {
        let g = self.game;
        let d = v * g.grid.dt;
        let q = start.p + d;
        let d = [d.x as f32, d.y as f32];
        let (seg, at) = if g.goal.mode == Mode::Viability {
            (f32::INFINITY, 1.0)
        } else {
            closest(start.r, d)
        };
        let near = ARRIVAL * g.grid.h as f32;
        Step {
            q,
            d,
            seg,
            arrive: (g.goal.is_signed() && seg <= near).then_some(at),
            landing: self.land(old, q, s),
        }
    }

    /// Interpolates `old` at landing position `q` into `s.column` (and, with a mask, the
    /// blocked corners into `s.blocked`), periodic in φ.
    fn land(&self, old: &[f32], q: Vec2, s: &mut Scratch) -> Landing {
        let g = self.game;
        let nphi = g.grid.nphi;
        let Some(cell) = g.grid.cell(q) else {
            return Landing::Beyond;
        };
        let mut w = cell.weights_f32();
        if g.mask.is_masked() {
            for (wk, &ck) in w.iter_mut().zip(&cell.columns) {
                if !g.mask.column_allowed(ck) {
                    *wk = 0.0;
                }
            }
            let sum: f32 = w.iter().sum();
            if sum <= 0.0 {
                return Landing::Dead;
            }
            for wk in &mut w {
                *wk /= sum;
            }
        }
        let b = cell.columns.map(|ck| ck * nphi);
        let corner = |k: usize| &old[b[k]..b[k] + nphi];
        let (c0, c1, c2, c3) = (corner(0), corner(1), corner(2), corner(3));
        let corners = c0.iter().zip(c1).zip(c2.iter().zip(c3));
        for (out, ((v0, v1), (v2, v3))) in s.column[..nphi].iter_mut().zip(corners) {
            *out = w[0] * v0 + w[1] * v1 + w[2] * v2 + w[3] * v3;
        }
        s.column[nphi] = s.column[0];
        if g.mask.is_masked() {
            for j in 0..nphi {
                s.blocked[j] = (0..4).any(|k| w[k] > 0.0 && g.mask.blocked(b[k] + j));
            }
            s.blocked[nphi] = s.blocked[0];
        }
        Landing::Inside
    }

    /// The value of answering `step` from `start` with `rule`, into `s.option`.
    fn answer(&self, start: &Start, step: &Step, rule: &Answers, s: &mut Scratch) {
        let g = self.game;
        let (c, seg) = (start.c, step.seg);
        for &(from, to) in &g.goal.arcs.off {
            match step.landing {
                Landing::Dead => s.option[from..to].fill(0.0),
                Landing::Inside => {
                    let nodes = rule.lo[from..to].iter().zip(&rule.w[from..to]);
                    for (out, (&lo, &w)) in s.option[from..to].iter_mut().zip(nodes) {
                        let (a, b) = (s.column[lo as usize], s.column[lo as usize + 1]);
                        *out = seg.min(a + w * (b - a));
                    }
                    if g.mask.is_masked() {
                        for j in from..to {
                            let lo = rule.lo[j] as usize;
                            if s.blocked[lo]
                                || (rule.w[j] > 0.0 && s.blocked[lo + 1])
                                || !g.mask.swept_free(&g.grid, c, j, rule.land[j] as f64)
                            {
                                s.option[j] = 0.0;
                            }
                        }
                    }
                }
                Landing::Beyond => {
                    for j in from..to {
                        let outer = g.goal.outer(&g.grid, step.q, rule.land[j] as f64);
                        s.option[j] = seg.min(outer as f32);
                    }
                }
            }
        }
        if let Some(at) = step.arrive {
            self.arrival(at, rule, s);
        }
        // The rod reaches a safe arc at λ of the step: the target got as close as it did
        // by then (0 when the rod sweeps a blocked node on the way); for a signed V, unless
        // the target reached E first.
        let d = step.d;
        for &(j, lam, edge) in &rule.hits {
            if step.arrive.is_some_and(|at| at < lam) {
                continue;
            }
            let j = j as usize;
            let swept = !g.mask.is_masked() || g.mask.swept_free(&g.grid, c, j, edge as f64);
            s.option[j] = if swept {
                seg_dist(start.r, [d[0] * lam, d[1] * lam])
            } else {
                0.0
            };
        }
    }
}

impl Sweep<'_> {
    /// A signed V's terminal payoff when the target reaches E at fraction `at` of the step
    /// (`Goal::arrival`): at the rod's angle then, taken on the line from the node to where
    /// `rule` lands it (a step turns less than half a turn), and its rate over the step,
    /// into `s.option`.
    fn arrival(&self, at: f32, rule: &Answers, s: &mut Scratch) {
        let g = self.game;
        let n = g.grid.nphi as f64;
        for &(from, to) in &g.goal.arcs.off {
            for j in from..to {
                let turn = (rule.land[j] as f64 - j as f64 + 0.5 * n).rem_euclid(n) - 0.5 * n;
                let u = j as f64 + at as f64 * turn;
                s.option[j] = g.goal.arrival(&g.grid, u, turn) as f32;
            }
        }
    }
}

/// Distance from the origin to the segment a → a + d, and the fraction of the segment at
/// which it is closest.
#[inline]
fn closest(a: [f32; 2], d: [f32; 2]) -> (f32, f32) {
    let dd = d[0] * d[0] + d[1] * d[1];
    let s = if dd > 0.0 {
        (-(a[0] * d[0] + a[1] * d[1]) / dd).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = a[0] + s * d[0];
    let y = a[1] + s * d[1];
    ((x * x + y * y).sqrt(), s)
}

/// Distance from the origin to the segment a → a + d.
#[inline]
fn seg_dist(a: [f32; 2], d: [f32; 2]) -> f32 {
    closest(a, d).0
}
