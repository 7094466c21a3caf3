//! The upper schedule as a [`Schedule`], its dense re-check against the environment, and its
//! rescaling to the input's units.

use super::{Candidate, Grid, Run};
use crate::error::{Error, Result};
use crate::geometry::{FreeArc, RodConfig, SweepOutcome};
use crate::plane::{unit, unit_perp};
use crate::socp::{Schedule, ScheduleNode};

/// Relative slack of the speed check (rounding of the schedule's arithmetic).
const SPEED_SLACK: f64 = 1e-9;

/// The schedule of the upper chain's (arrival, departure) times left, in unit scale, with
/// t = σ₀ − σ (t = 0 at the start).
pub(super) fn candidate(
    grid: &Grid,
    times: &[(f64, f64)],
    slowness: Vec<f64>,
    k: f64,
    goal: FreeArc,
) -> Candidate {
    let start = times[0].0;
    let nodes: Vec<ScheduleNode> = grid
        .phis
        .iter()
        .zip(times)
        .map(|(&phi, &(alpha, delta))| ScheduleNode {
            phi,
            arrive: start - alpha,
            depart: start - delta,
        })
        .collect();
    let time = nodes.last().map_or(0.0, |n| n.arrive);
    Candidate {
        start,
        goal,
        schedule: Schedule {
            sense: grid.sense,
            time,
            distance: k * time,
            nodes,
            slowness,
        },
    }
}

/// Re-checks `c` densely: between consecutive samples (every node's arrival and departure,
/// and `samples` per step) the rod's motion is swept against the environment, and at every
/// sample the observer's speed |v + ω·u⊥(φ)| is at most Vo = 1.
///
/// # Errors
/// [`Error::Verification`] naming the first sample that fails.
pub(super) fn verify(run: &Run, c: &Candidate, samples: usize) -> Result<()> {
    let s = &c.schedule;
    let mut ts = Vec::with_capacity(s.nodes.len() * (samples + 2));
    for (j, n) in s.nodes.iter().enumerate() {
        ts.push(n.arrive);
        ts.push(n.depart);
        if let Some(next) = s.nodes.get(j + 1) {
            let span = next.arrive - n.depart;
            ts.extend((1..samples).map(|m| n.depart + span * m as f64 / samples as f64));
        }
    }
    let v = unit(run.heading) * run.k;
    let config = |t: f64| {
        let (phi, rate) = s.state_at(t);
        (RodConfig::new(run.target(c.start - t), phi), rate)
    };
    let (mut prev, _) = config(0.0);
    if !run.env.is_free(prev.target, prev.phi) {
        return Err(Error::Verification(
            "obstacle upper schedule: the start is not free".into(),
        ));
    }
    for &t in &ts {
        let (cfg, rate) = config(t);
        let speed = (v + unit_perp(cfg.phi) * rate).norm();
        if speed > 1.0 + SPEED_SLACK {
            return Err(Error::Verification(format!(
                "obstacle upper schedule: observer speed {speed} > Vo at t = {t} (unit scale)"
            )));
        }
        if let SweepOutcome::Blocked { at } = run.env.sweep(prev, cfg) {
            return Err(Error::Verification(format!(
                "obstacle upper schedule: the rod is blocked at fraction {at} of the motion ending at t = {t} (unit scale)"
            )));
        }
        prev = cfg;
    }
    Ok(())
}

/// `s` in other units: times and slownesses × `time`, distances × `length`.
pub(super) fn rescaled(s: Schedule, time: f64, length: f64) -> Schedule {
    Schedule {
        time: s.time * time,
        distance: s.distance * length,
        nodes: s
            .nodes
            .into_iter()
            .map(|n| ScheduleNode {
                arrive: n.arrive * time,
                depart: n.depart * time,
                ..n
            })
            .collect(),
        slowness: s.slowness.iter().map(|x| x * time).collect(),
        ..s
    }
}
