//! An upper bound on L* from an observer that may switch its sense of rotation at chosen rod
//! angles (docs/game.md, "An observer that may switch sense").
//!
//! The rod turns at the maximal rate, in one sense or the other, between consecutive nodes
//! φ₀ < φ₁ < … < φₙ of a grid over one gap between two lifts of the goal (φ₀ = G − 2π,
//! φₙ = G, the start θ₀ a node); at each interior node the observer, seeing the target,
//! picks the sense for the next step. Against a maximal-rate step from φᵢ by h in a sense
//! the target's displacements form the convex set K(φᵢ, h) of
//! [`fixed_sense`](super::fixed_sense) (an Aumann integral: the rate depends on the
//! target's velocity, not its position), so the set Wᵢ of displacements y = E − p from which
//! the target beats this observer from (p, φᵢ) obeys
//!
//! Wᵢ = (K₊(φᵢ, hᵢ) ⊕ Wᵢ₊₁) ∩ (K₋(φᵢ, hᵢ₋₁) ⊕ Wᵢ₋₁),  W₀ = Wₙ = {0}:
//!
//! the observer picks the step after which the target cannot win, if there is one. Every W
//! is convex. Starting from the committed observer (Wᵢ = K₊(φᵢ → G) ∩ K₋(φᵢ → G − 2π),
//! choose a sense at φᵢ and keep it) and sweeping the recursion, each Wᵢ is at every stage
//! the target's winning set against a finite decision tree of switches, so the observer
//! that follows it guarantees every D with D·ĥ ∉ W at θ₀: the bound is the radial function
//! of W at θ₀ towards the escape point.
//!
//! Each set is kept as its support function at M equally spaced normals, i.e. as the outer
//! polygon {x : ⟨uₖ, x⟩ ≤ sₖ}, which contains it: Minkowski sums add the samples (exact for
//! the polygons), intersections take the smaller sample and then the polygon's own support
//! values (its vertices, from the convex hull of the polar points uₖ/sₖ). Every step
//! over-approximates the target's winning set, so the distance errs on the safe side (too
//! large), by O((π/M)²) from the polygons, and is multiplied by 1 + `slack` for the
//! fixed-sense table's interpolation error.

use std::f64::consts::TAU;

use serde::Serialize;

use super::fixed_sense::FixedSenseSolver;
use crate::error::{Error, Parameter, Result};

/// Settings of the sense-switching observer, with documented defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct SwitchingSettings {
    /// Normals of the support-function samples, M (default 2048; at least 16).
    pub normals: usize,
    /// Decision nodes per full turn of the rod (default 240: every 1.5°; both arcs from θ₀
    /// to the goal get at least one step).
    pub steps: usize,
    /// Sweeps of the recursion over the nodes, at most (default 64; forward and backward
    /// alternately). Any number is sound: fewer only allow fewer switches.
    pub sweeps: usize,
    /// Relative safety factor on the distance for the support table's interpolation error
    /// (default 1e-6, the fixed-sense computation's error bound).
    pub slack: f64,
}

impl Default for SwitchingSettings {
    fn default() -> Self {
        SwitchingSettings {
            normals: 2048,
            steps: 240,
            sweeps: 64,
            slack: 1e-6,
        }
    }
}

impl SwitchingSettings {
    /// Checks the settings.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for fewer than 16 or more than 2²⁰ normals, steps
    /// outside 2…2²⁰, sweeps above 10⁶, or a slack outside [0, 1).
    pub fn validate(&self) -> Result<()> {
        if !(16..=1 << 20).contains(&self.normals) {
            return Err(Error::invalid(
                Parameter::Pieces,
                "the switching observer needs 16 to 2^20 normals",
                self.normals,
            ));
        }
        if !(2..=1 << 20).contains(&self.steps) || self.sweeps > 1_000_000 {
            return Err(Error::invalid(
                Parameter::Pieces,
                "the switching observer needs 2 to 2^20 steps and at most 10^6 sweeps",
                self.steps.max(self.sweeps),
            ));
        }
        if !(0.0..1.0).contains(&self.slack) {
            return Err(Error::invalid(
                Parameter::Pieces,
                "the switching observer's slack must lie in [0, 1)",
                self.slack,
            ));
        }
        Ok(())
    }
}

/// The sense-switching observer's guaranteed distance.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Switching {
    /// The distance it guarantees (safe side), with the slack.
    pub distance: f64,
    /// The same computation without switches (the committed observer), with the slack: at
    /// least the smaller fixed-sense distance, the excess being the polygons' error.
    pub committed: f64,
    /// Sweeps run.
    pub sweeps: usize,
}

/// The sense-switching observer for start θ₀ and positive-sense rotation Δ ∈ (0, 2π), in
/// the frame of [`FixedSenseSolver::distance`] (escape point towards heading π/2), from the
/// two senses' tables.
pub(crate) fn switching(
    positive: &FixedSenseSolver,
    negative: &FixedSenseSolver,
    theta0: f64,
    delta: f64,
    settings: &SwitchingSettings,
) -> Switching {
    let grid = Grid::new(theta0, delta, settings.steps);
    let normals = Normals::new(settings.normals);
    let n = grid.n;
    let sample = |solver: &FixedSenseSolver, phi: f64, len: f64| -> Vec<f64> {
        (0..normals.m)
            .map(|k| solver.support(phi, len, normals.angle(k)))
            .collect()
    };
    // up[i]: the positive step i → i + 1; dn[i]: the negative step i → i − 1.
    let up: Vec<Vec<f64>> = (0..n)
        .map(|i| sample(positive, grid.phi(i), grid.step(i)))
        .collect();
    let dn: Vec<Vec<f64>> = (0..=n)
        .map(|i| match i {
            0 => Vec::new(),
            _ => sample(negative, grid.phi(i), grid.step(i - 1)),
        })
        .collect();
    let mut w = committed(&up, &dn, &normals);
    let factor = 1.0 + settings.slack;
    let committed = factor * normals.radial(&w[grid.start]);
    let mut sweeps = 0;
    while sweeps < settings.sweeps {
        let order: Vec<usize> = if sweeps % 2 == 0 {
            (1..n).collect()
        } else {
            (1..n).rev().collect()
        };
        let mut change = 0.0f64;
        for i in order {
            let cand: Vec<f64> = (0..normals.m)
                .map(|k| {
                    let a = up[i][k] + w[i + 1][k];
                    let b = dn[i][k] + w[i - 1][k];
                    w[i][k].min(a).min(b)
                })
                .collect();
            let next = normals.hull(&cand);
            for (old, new) in w[i].iter().zip(&next) {
                change = change.max((old - new) / old.abs().max(f64::MIN_POSITIVE));
            }
            w[i] = next;
        }
        sweeps += 1;
        if change <= 1e-12 {
            break;
        }
    }
    Switching {
        distance: factor * normals.radial(&w[grid.start]).min(committed / factor),
        committed,
        sweeps,
    }
}

/// The committed observer's sets K₊(φᵢ → G) ∩ K₋(φᵢ → G − 2π) (Aumann additivity: the sums
/// of the steps' samples), {0} at both ends.
fn committed(up: &[Vec<f64>], dn: &[Vec<f64>], normals: &Normals) -> Vec<Vec<f64>> {
    let n = up.len();
    let m = normals.m;
    let mut plus = vec![vec![0.0; m]; n + 1];
    for i in (0..n).rev() {
        plus[i] = (0..m).map(|k| plus[i + 1][k] + up[i][k]).collect();
    }
    let mut minus = vec![vec![0.0; m]; n + 1];
    for i in 1..=n {
        minus[i] = (0..m).map(|k| minus[i - 1][k] + dn[i][k]).collect();
    }
    (0..=n)
        .map(|i| {
            if i == 0 || i == n {
                vec![0.0; m]
            } else {
                let g: Vec<f64> = (0..m).map(|k| plus[i][k].min(minus[i][k])).collect();
                normals.hull(&g)
            }
        })
        .collect()
}

/// The decision nodes: n₋ equal steps from G − 2π to θ₀, n₊ from θ₀ to G.
struct Grid {
    theta0: f64,
    n: usize,
    start: usize,
    h_minus: f64,
    h_plus: f64,
}

impl Grid {
    fn new(theta0: f64, delta: f64, steps: usize) -> Self {
        let count = |len: f64| ((steps as f64 * len / TAU).ceil() as usize).max(1);
        let (n_plus, n_minus) = (count(delta), count(TAU - delta));
        Grid {
            theta0,
            n: n_minus + n_plus,
            start: n_minus,
            h_minus: (TAU - delta) / n_minus as f64,
            h_plus: delta / n_plus as f64,
        }
    }

    /// φᵢ, as an offset from θ₀ (θ₀ itself exactly).
    fn phi(&self, i: usize) -> f64 {
        if i <= self.start {
            self.theta0 - (self.start - i) as f64 * self.h_minus
        } else {
            self.theta0 + (i - self.start) as f64 * self.h_plus
        }
    }

    /// The length of the step from node i to node i + 1.
    fn step(&self, i: usize) -> f64 {
        if i < self.start {
            self.h_minus
        } else {
            self.h_plus
        }
    }
}

/// M equally spaced unit normals uₖ at angles 2πk/M.
struct Normals {
    m: usize,
    cos: Vec<f64>,
    sin: Vec<f64>,
}

impl Normals {
    fn new(m: usize) -> Self {
        let (sin, cos) = (0..m)
            .map(|k| (TAU * k as f64 / m as f64).sin_cos())
            .unzip();
        Normals { m, cos, sin }
    }

    fn angle(&self, k: usize) -> f64 {
        TAU * k as f64 / self.m as f64
    }

    /// The radial function towards heading π/2 of the polygon {x : ⟨uₖ, x⟩ ≤ sₖ}:
    /// min over the normals facing it of sₖ / sin ψₖ.
    fn radial(&self, s: &[f64]) -> f64 {
        (0..self.m)
            .filter(|&k| self.sin[k] > 1e-12)
            .map(|k| s[k] / self.sin[k])
            .fold(f64::INFINITY, f64::min)
    }

    /// The support values at the normals of the polygon {x : ⟨uₖ, x⟩ ≤ gₖ} (gₖ > 0: the
    /// origin inside): its edges are the vertices of the convex hull of the polar points
    /// uₖ/gₖ (a Graham scan, the points being sorted by angle about the origin from the
    /// farthest one, a hull vertex); between two consecutive edges a, b the support at uₖ
    /// is ⟨uₖ, v⟩ with v their common vertex, never above gₖ.
    fn hull(&self, g: &[f64]) -> Vec<f64> {
        let m = self.m;
        let g: Vec<f64> = g.iter().map(|&x| x.max(1e-300)).collect();
        let q = |k: usize| (self.cos[k] / g[k], self.sin[k] / g[k]);
        let k0 = (0..m).fold(0, |b, k| if g[k] < g[b] { k } else { b });
        let mut stack: Vec<usize> = Vec::with_capacity(m + 1);
        for j in 0..=m {
            let c = (k0 + j) % m;
            while stack.len() >= 2 {
                let (a, b) = (stack[stack.len() - 2], stack[stack.len() - 1]);
                let (pa, pb, pc) = (q(a), q(b), q(c));
                let cross = (pb.0 - pa.0) * (pc.1 - pb.1) - (pb.1 - pa.1) * (pc.0 - pb.0);
                if cross <= 0.0 {
                    stack.pop();
                } else {
                    break;
                }
            }
            stack.push(c);
        }
        stack.pop(); // k0 again
        let mut out = g.clone();
        for (idx, &a) in stack.iter().enumerate() {
            let b = stack[(idx + 1) % stack.len()];
            let gap = (b + m - a) % m;
            if gap < 2 || 2 * gap >= m {
                continue;
            }
            let span = (self.sin[b] * self.cos[a] - self.cos[b] * self.sin[a]).max(1e-300);
            let vx = (g[a] * self.sin[b] - g[b] * self.sin[a]) / span;
            let vy = (g[b] * self.cos[a] - g[a] * self.cos[b]) / span;
            for j in 1..gap {
                let k = (a + j) % m;
                out[k] = out[k].min(vx * self.cos[k] + vy * self.sin[k]);
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bounds::Kinematics;
    use crate::game::FixedSenseSettings;
    use crate::plane::Sense;

    /// The switching recursion, swept to convergence, keeps the committed observer's sets
    /// (docs/game.md: K₋ of a step is −K₊ of it, so the target answers a step with the
    /// matching part of its plan and stays in the committed set); and the committed
    /// observer's polygon radial, an independent computation (outer polygons at 512
    /// normals against the golden-section radial of the support function), lies within
    /// (π/512)² above the smaller fixed-sense distance, never below it.
    #[test]
    fn switching_gains_nothing_over_the_committed_observer() {
        let settings = SwitchingSettings {
            normals: 512,
            steps: 96,
            ..SwitchingSettings::default()
        };
        for ratio in [0.5, 0.9] {
            let k = Kinematics::new(ratio, 1.0, 1.0).unwrap();
            let fs = FixedSenseSettings::default();
            let pos = FixedSenseSolver::new(&k, Sense::Positive, &fs).unwrap();
            let neg = FixedSenseSolver::new(&k, Sense::Negative, &fs).unwrap();
            for (t0, d) in [(135.0, 120.0), (180.0, 120.0), (90.0, 180.0), (0.0, 60.0)] {
                let (a, d): (f64, f64) = (f64::to_radians(t0), f64::to_radians(d));
                let s = switching(&pos, &neg, a, d, &settings);
                let fixed = pos
                    .distance(a, d)
                    .unwrap()
                    .min(neg.distance(a, TAU - d).unwrap());
                let at = format!("{ratio} {t0} {d}: {s:?} vs fixed {fixed}");
                assert!(s.sweeps >= 1, "{at}");
                assert!((s.distance - s.committed).abs() <= 1e-12 * fixed, "{at}");
                let excess = s.committed / fixed - 1.0;
                assert!((0.0..4e-5).contains(&excess), "{at}: {excess:e}");
            }
        }
    }

    /// The tightened samples of a polygon given by redundant constraints are its own
    /// support values: a square [−1, 1]² given with huge samples off the axes.
    #[test]
    fn hull_tightens_redundant_constraints() {
        let normals = Normals::new(16);
        let g: Vec<f64> = (0..16)
            .map(|k| if k % 4 == 0 { 1.0 } else { 100.0 })
            .collect();
        let s = normals.hull(&g);
        for (k, got) in s.iter().enumerate() {
            let want = normals.cos[k].abs() + normals.sin[k].abs();
            assert!((got - want).abs() < 1e-12, "{k}: {got} vs {want}");
        }
        // A disc's samples are already tight.
        let ones = vec![1.0; 16];
        assert_eq!(normals.hull(&ones), ones);
    }
}
