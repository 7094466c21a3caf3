//! The observer's answers: for one target velocity v and one rate rule, where one step takes
//! the rod from every φ node off the safe arcs, and where it reaches a safe arc on the way.
//!
//! # Rates
//!
//! Knowing v, the observer may turn at any rate φ̇ with |v + Lss φ̇ u⊥(φ)| ≤ Vo; with
//! s, c = sin, cos(φ + π/2 − ψ) for v = |v|(cos ψ, sin ψ) the interval's ends are
//!
//! ```text
//! ω₊(v, φ) = ( √(Vo² − |v|² s²) − |v| c) / Lss > 0,   ω₋(v, φ) = −(√(Vo² − |v|² s²) + |v| c) / Lss < 0
//! ```
//!
//! A rate rule is a multiplier: +f is f·ω₊, −f is f·ω₋, 0 holds the rod (φ̇ = 0). The rod
//! angle follows φ̇ = f·ω±(v, φ) over the step, integrated with `RK4_STEPS` classical
//! Runge–Kutta steps; a safe arc crossed within a sub-step is located by linear
//! interpolation in it, giving the fraction λ of the step at which the rod reaches it.

use std::f64::consts::FRAC_PI_2;

use rayon::prelude::*;

use super::actions::{Actions, Answered, AIM_HEADINGS};
use super::arcs::ArcCells;
use super::grid::Grid;
use super::{Game, KernelSettings, Observer};
use crate::bounds::Kinematics;
use crate::plane::Vec2;

/// Runge–Kutta steps per time step for the rod angle.
const RK4_STEPS: usize = 4;

/// The observer's answers to one target action with one rate rule, for every φ node off the
/// safe arcs.
#[derive(Debug, Clone, Default)]
pub(super) struct Answers {
    /// The φ node below the landing coordinate.
    pub lo: Vec<u32>,
    /// The weight of the node above it.
    pub w: Vec<f32>,
    /// The landing φ-cell coordinate.
    pub land: Vec<f32>,
    /// (node, fraction of the step at which a safe arc is reached, φ-cell coordinate of
    /// that arc end).
    pub hits: Vec<(u32, f32, f32)>,
}

impl Answers {
    /// Empty answers for `nphi` nodes.
    pub fn new(nphi: usize) -> Self {
        Answers {
            lo: vec![0; nphi],
            w: vec![0.0; nphi],
            land: vec![0.0; nphi],
            hits: Vec::new(),
        }
    }

    /// Fills the answers on `grid` for target velocity `v` and the rate rule `mult` (see
    /// the module docs), the arcs' crossings recorded as hits.
    pub fn fill(&mut self, grid: &Grid, arcs: &ArcCells, k: &Kinematics, v: Vec2, mult: f64) {
        let nphi = grid.nphi;
        self.hits.clear();
        if mult == 0.0 {
            for j in 0..nphi {
                self.lo[j] = j as u32;
                self.w[j] = 0.0;
                self.land[j] = j as f32;
            }
            return;
        }
        let rate = Rate::new(grid, k, v, mult);
        for &(from, to) in &arcs.off {
            for j in from..to {
                let (u, hit) = rate.integrate(arcs, j as f64, grid.dt);
                if let Some((lam, edge)) = hit {
                    self.hits.push((j as u32, lam as f32, edge as f32));
                }
                let land = arcs.wrap(u);
                let lo = (land.floor() as usize).min(nphi - 1);
                self.lo[j] = lo as u32;
                self.w[j] = (land - lo as f64) as f32;
                self.land[j] = land as f32;
            }
        }
    }
}

/// The rod's rate f·ω±(v, φ) in φ cells per unit time, for one velocity and rate rule.
pub(super) struct Rate {
    vo: f64,
    lss: f64,
    /// |v| and its heading ψ.
    speed: f64,
    heading: f64,
    /// The sense (ω₊ or ω₋) and the fraction f.
    positive: bool,
    frac: f64,
    /// The grid's φ₀ and hφ.
    phi0: f64,
    hphi: f64,
}

impl Rate {
    /// The rule `mult` (its sign the sense, its size the fraction) against velocity `v`.
    pub(super) fn new(grid: &Grid, k: &Kinematics, v: Vec2, mult: f64) -> Self {
        let speed = v.norm();
        Rate {
            vo: k.vo(),
            lss: k.lss(),
            speed,
            heading: if speed > 0.0 { v.y.atan2(v.x) } else { 0.0 },
            positive: mult > 0.0,
            frac: mult.abs(),
            phi0: grid.phi0,
            hphi: grid.hphi,
        }
    }

    /// The rate at φ-cell coordinate `u`, in φ cells per unit time.
    pub(super) fn at(&self, u: f64) -> f64 {
        let (vo, speed) = (self.vo, self.speed);
        let phi = self.phi0 + u * self.hphi;
        let (s, c) = (phi + FRAC_PI_2 - self.heading).sin_cos();
        let root = (vo * vo - speed * speed * s * s).sqrt();
        let omega = if self.positive {
            (root - speed * c) / self.lss
        } else {
            -(root + speed * c) / self.lss
        };
        self.frac * omega / self.hphi
    }

    /// The rod from φ-cell coordinate `u` over a step `dt`: where it lands (unwrapped),
    /// and, when it reaches a safe arc first, the fraction of the step and the arc end's
    /// coordinate (the landing is then the start of the sub-step that crossed).
    fn integrate(&self, arcs: &ArcCells, mut u: f64, dt: f64) -> (f64, Option<(f64, f64)>) {
        let h = dt / RK4_STEPS as f64;
        for step in 0..RK4_STEPS {
            let k1 = self.at(u);
            let k2 = self.at(u + 0.5 * h * k1);
            let k3 = self.at(u + 0.5 * h * k2);
            let k4 = self.at(u + h * k3);
            let next = u + h * (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0;
            if let Some(t) = arcs.first_crossing(u, next, self.positive) {
                let f = (t - u) / (next - u);
                let edge = arcs.wrap(t);
                return (u, Some(((step as f64 + f) / RK4_STEPS as f64, edge)));
            }
            u = next;
        }
        (u, None)
    }
}

/// The observer's rate rules for `settings` (see the module docs): the maximal rate in
/// its sense for the maximal-rate observer; else the fractions k/`rates` of ω₊ and ω₋,
/// largest first, and (with `hold`) 0.
pub(super) fn multipliers(settings: &KernelSettings) -> Vec<f64> {
    match settings.observer {
        Observer::MaximalRate(s) => vec![s.sign()],
        Observer::Optimal => {
            let m = settings.rates;
            let mut out: Vec<f64> = (1..=m)
                .rev()
                .flat_map(|k| {
                    let f = k as f64 / m as f64;
                    [f, -f]
                })
                .collect();
            if settings.hold {
                out.push(0.0);
            }
            out
        }
    }
}

/// The answers of every rate rule to every tabulated target action.
pub(super) struct Tables {
    /// The rate rules.
    pub mults: Vec<f64>,
    /// Speeds and rod length.
    kinematics: Kinematics,
    /// Per fixed action, the answers of each rule.
    fixed: Vec<Vec<Answers>>,
    /// The same for `AIM_HEADINGS` headings at full speed (the action aimed at E; empty
    /// for viability).
    aim: Vec<Vec<Answers>>,
}

impl Tables {
    /// The tables of `settings`' rate rules against `actions` on `game`.
    pub fn new(game: &Game, actions: &Actions, settings: &KernelSettings, k: &Kinematics) -> Self {
        let mut tables = Tables {
            mults: multipliers(settings),
            kinematics: *k,
            fixed: Vec::new(),
            aim: Vec::new(),
        };
        let table = |v: Vec2| {
            let mut rules = vec![Answers::new(game.grid.nphi); tables.mults.len()];
            tables.fill(game, v, &mut rules);
            rules
        };
        let fixed = actions.fixed.par_iter().map(|&v| table(v)).collect();
        let aim = if actions.aims() {
            (0..AIM_HEADINGS)
                .into_par_iter()
                .map(|i| table(actions.aimed(i)))
                .collect()
        } else {
            Vec::new()
        };
        tables.fixed = fixed;
        tables.aim = aim;
        tables
    }

    /// The tabulated answers (`None` for [`Answered::OntoE`], computed per column).
    pub fn get(&self, at: Answered) -> Option<&[Answers]> {
        match at {
            Answered::Fixed(i) => Some(&self.fixed[i]),
            Answered::Aimed(i) => Some(&self.aim[i]),
            Answered::OntoE => None,
        }
    }

    /// Fills `rules` (one per rate rule) with the answers to velocity `v`.
    pub fn fill(&self, game: &Game, v: Vec2, rules: &mut [Answers]) {
        for (ans, &m) in rules.iter_mut().zip(&self.mults) {
            ans.fill(&game.grid, &game.goal.arcs, &self.kinematics, v, m);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::game::GridWindow;

    /// The kernel's observer rates are the maximal ones, checked from their definition
    /// rather than their formula: with the target's velocity v and the rod's rate ω (the
    /// rate `Rate::new` builds from the kinematics, in φ cells, times the φ cell), the
    /// observer T + Lss·u(φ) moves at v + Lss·ω·u⊥(φ), whose speed must be exactly Vo (the
    /// largest allowed, 1e-12 relative) in each sense, with ω of that sense's sign (so ω₊
    /// and ω₋ are the two ends of the admissible interval), over target speeds 0 to 0.9 Vo,
    /// 12 headings and 64 rod angles, Vo = 2, Lss = 1.5; half the rule halves the rate.
    #[test]
    fn rates_move_the_observer_at_exactly_vo() {
        let k = Kinematics::new(0.9 * 2.0, 2.0, 1.5).unwrap();
        let settings = KernelSettings {
            nodes: 5,
            ..KernelSettings::default()
        };
        let window = GridWindow {
            center: [0.0, 0.0],
            half_width: 1.0,
        };
        let grid = Grid::new(&window, &settings, &k, &[]);
        for speed in [0.0, 0.3, 1.5, 1.8] {
            for ih in 0..12 {
                let heading = ih as f64 * std::f64::consts::TAU / 12.0 + 0.1;
                let v = Vec2::new(speed * heading.cos(), speed * heading.sin());
                for sign in [1.0, -1.0] {
                    let (full, half) = (
                        Rate::new(&grid, &k, v, sign),
                        Rate::new(&grid, &k, v, 0.5 * sign),
                    );
                    for iu in 0..64 {
                        let u = iu as f64 * 2.0 + 0.37;
                        let phi = grid.phi0 + u * grid.hphi;
                        let omega = full.at(u) * grid.hphi;
                        let perp = Vec2::new(-phi.sin(), phi.cos());
                        let observer = v + perp * (k.lss() * omega);
                        assert!(
                            (observer.norm() - k.vo()).abs() <= 1e-12 * k.vo(),
                            "|v| {speed}, heading {heading}, φ {phi}, sense {sign}: speed {}",
                            observer.norm()
                        );
                        assert_eq!(omega > 0.0, sign > 0.0, "{omega}");
                        let halved = half.at(u) - 0.5 * full.at(u);
                        assert!(halved.abs() <= 1e-12 * full.at(u).abs(), "{halved}");
                    }
                }
            }
        }
    }
}
