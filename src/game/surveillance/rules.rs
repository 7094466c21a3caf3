//! The observer's answers to a target velocity, how a rod turns under one for a step, and
//! the tables of where every φ node lands.
//!
//! # Rules
//!
//! Knowing the target's velocity v, the observer may turn the rod at any rate φ̇ with
//! |v + Lss φ̇ u⊥(φ)| ≤ Vo, whose ends are ±ω±(v, φ)
//! ([`Kinematics::max_rate_for`]). A [`Rule`] is a fixed fraction f of the maximal rate in
//! one sense, φ̇ = ±f·ω±(v, φ), or holding the rod, φ̇ = 0; the rod angle follows it over
//! the step, integrated with `RK4_STEPS` classical Runge–Kutta steps. Every rule keeps the
//! observer's speed at most Vo at every instant (f ≤ 1).
//!
//! # Tables
//!
//! For every target action (a heading at full speed, or standing) and every φ node j, the
//! tables hold the φ nodes the rod can land on after Δt: all those between the landings of
//! the full rates in the two senses (every angle in between is the landing of some rule).
//! The kernel lets the observer land on any of them, exactly on a node, so that the φ
//! direction needs no interpolation: interpolating the value between φ nodes at every step
//! lowers it at its ridges by a little each step, and over the infinite horizon those
//! losses add up until nothing is kept (measured: the 6 × 5 room's best margin fell from
//! 0.79 to 0.19 over 800 sweeps and kept falling).

use serde::{Deserialize, Serialize};

use super::lattice::Lattice;
use crate::bounds::Kinematics;
use crate::plane::{Sense, Vec2};

/// Runge–Kutta steps per time step for the rod angle.
const RK4_STEPS: usize = 4;

/// One of the observer's answers to the target's velocity (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Rule {
    /// φ̇ = sign(sense)·fraction·ω_sense(v, φ): a fixed fraction (0 < f ≤ 1) of the maximal
    /// rate in one sense.
    Turn {
        /// The sense of rotation.
        #[serde(with = "sense_name")]
        sense: Sense,
        /// The fraction f of the maximal rate.
        fraction: f64,
    },
    /// φ̇ = 0: the observer copies the target's velocity.
    Hold,
}

/// The sense as its name (`positive`, `negative`) in the kernel file.
mod sense_name {
    use serde::{Deserialize, Deserializer, Serializer};

    use crate::plane::Sense;

    pub fn serialize<S: Serializer>(s: &Sense, out: S) -> Result<S::Ok, S::Error> {
        out.serialize_str(s.name())
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Sense, D::Error> {
        match String::deserialize(d)?.as_str() {
            "positive" => Ok(Sense::Positive),
            "negative" => Ok(Sense::Negative),
            other => Err(serde::de::Error::custom(format!("unknown sense `{other}`"))),
        }
    }
}

impl Rule {
    /// The rule's signed rod rate with the target at `v` and the rod at `phi`.
    pub fn rate(&self, k: &Kinematics, v: Vec2, phi: f64) -> f64 {
        match *self {
            Rule::Hold => 0.0,
            Rule::Turn { sense, fraction } => {
                sense.sign() * fraction * k.max_rate_for(v, phi, sense)
            }
        }
    }

    /// The rod angle after `dt` under this rule from `phi` with the target at `v` (not
    /// wrapped), and the length of the motion in the clearance's metric,
    /// ∫ √(|v|² + Lss² φ̇²) dt (midpoint rule on the Runge–Kutta steps).
    pub fn turn(&self, k: &Kinematics, v: Vec2, phi: f64, dt: f64) -> (f64, f64) {
        if *self == Rule::Hold {
            return (phi, v.norm() * dt);
        }
        let h = dt / RK4_STEPS as f64;
        let (speed, lss) = (v.norm(), k.lss());
        let (mut u, mut length) = (phi, 0.0);
        for _ in 0..RK4_STEPS {
            let k1 = self.rate(k, v, u);
            let k2 = self.rate(k, v, u + 0.5 * h * k1);
            let k3 = self.rate(k, v, u + 0.5 * h * k2);
            let k4 = self.rate(k, v, u + h * k3);
            length += h * speed.hypot(lss * k2);
            u += h * (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0;
        }
        (u, length)
    }

    /// The rules of `rates` fractions per sense (k/`rates`, k = 1…`rates`, largest first,
    /// positive before negative) and, with `hold`, holding the rod.
    pub fn all(rates: usize, hold: bool) -> Vec<Rule> {
        let mut out: Vec<Rule> = (1..=rates)
            .rev()
            .flat_map(|k| {
                let fraction = k as f64 / rates as f64;
                [Sense::Positive, Sense::Negative].map(|sense| Rule::Turn { sense, fraction })
            })
            .collect();
        if hold {
            out.push(Rule::Hold);
        }
        out
    }
}

/// The target's actions (velocities) and, per action and φ node, the φ nodes the observer
/// can land on in one step.
pub(super) struct Tables {
    /// The target's velocities: `headings` at full speed, then standing.
    pub actions: Vec<Vec2>,
    /// Per action a and φ node j, at index a·nphi + j: the reach below and above j.
    pub reach: Vec<Reach>,
}

impl Tables {
    /// The tables against `headings` directions at speed Vt and standing still.
    pub fn new(lattice: &Lattice, k: &Kinematics, headings: usize) -> Self {
        let actions: Vec<Vec2> = (0..headings)
            .map(|a| {
                crate::plane::unit(std::f64::consts::TAU * a as f64 / headings as f64) * k.vt()
            })
            .chain(std::iter::once(Vec2::zeros()))
            .collect();
        let reach = actions
            .iter()
            .flat_map(|&v| (0..lattice.nphi).map(move |j| reach(lattice, k, v, j)))
            .collect();
        Tables { actions, reach }
    }
}

/// The φ nodes a rod at node j lands on in one step, below and above it: every node up to
/// `down` below and `up` above, and the full rates' landings, `down + w_down` below and
/// `up + w_up` above (w in [0, 1), read between two nodes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Reach {
    /// Whole nodes reached below j.
    pub down: u16,
    /// Whole nodes reached above j.
    pub up: u16,
    /// The negative full rate's landing past node j − down, in φ cells.
    pub w_down: f32,
    /// The positive full rate's landing past node j + up, in φ cells.
    pub w_up: f32,
}

/// The reach of node `j` against `v`: every angle between the landings of the full rates in
/// the two senses is the landing of a constant fraction of one of them (the landing is
/// continuous in the fraction, and the fraction 0 holds the rod), so every node in between
/// is a landing.
fn reach(lattice: &Lattice, k: &Kinematics, v: Vec2, j: usize) -> Reach {
    let phi = lattice.angle(j);
    let full = |sense| {
        Rule::Turn {
            sense,
            fraction: 1.0,
        }
        .turn(k, v, phi, lattice.dt)
        .0
    };
    let most = (lattice.nphi / 2 - 1) as f64;
    let cells = |d: f64| {
        let u = (d / lattice.hphi).clamp(0.0, most);
        let whole = (u + 1e-6).floor();
        (whole as u16, (u - whole).max(0.0) as f32)
    };
    let (up, w_up) = cells(full(Sense::Positive) - phi);
    let (down, w_down) = cells(phi - full(Sense::Negative));
    Reach {
        down,
        up,
        w_down,
        w_up,
    }
}
