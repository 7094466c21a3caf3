//! Target models: scripted polylines and three antagonists.

use std::f64::consts::TAU;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::SimulationSettings;
use crate::error::Result;
use crate::geometry::{Environment, RodConfig};
use crate::path::{unit, TargetPath, Vec2};
use crate::strategy::Policy;

/// How the target moves.
#[derive(Debug, Clone, PartialEq)]
pub enum TargetModel {
    /// Along a known path at its speed (the simulation starts at its first vertex).
    Path(TargetPath),
    /// Full speed straight at the nearest escape point, then on through it in the escape
    /// direction that defeats the rod.
    Straight,
    /// One-step lookahead: the velocity that minimises the observer's margin.
    Greedy,
    /// Full speed along a randomly wandering heading.
    Random {
        /// Seed of the generator (the same seed gives the same run).
        seed: u64,
    },
}

/// What a target model remembers between steps.
#[derive(Debug, Clone)]
pub(crate) struct TargetState {
    heading: Option<f64>,
    escape_heading: Option<f64>,
    rng: Option<ChaCha8Rng>,
}

impl TargetModel {
    /// The name used on the command line.
    pub fn name(&self) -> &'static str {
        match self {
            TargetModel::Path(_) => "path",
            TargetModel::Straight => "straight",
            TargetModel::Greedy => "greedy",
            TargetModel::Random { .. } => "random",
        }
    }

    pub(crate) fn start_state(&self, _settings: &SimulationSettings) -> TargetState {
        let rng = match self {
            TargetModel::Random { seed } => Some(ChaCha8Rng::seed_from_u64(*seed)),
            _ => None,
        };
        TargetState {
            heading: None,
            escape_heading: None,
            rng,
        }
    }

    /// The target's velocity for the step starting at time `t` in configuration `config`.
    pub(crate) fn velocity(
        &self,
        state: &mut TargetState,
        policy: &Policy,
        config: RodConfig,
        t: f64,
        settings: &SimulationSettings,
    ) -> Result<Vec2> {
        let dt = settings.dt;
        let env = &policy.problem().environment;
        let vt = policy.problem().kinematics.vt();
        let p = config.target;
        Ok(match self {
            TargetModel::Path(path) => (path.position(t + dt) - path.position(t)) / dt,
            TargetModel::Straight => {
                if let Some(h) = state.escape_heading {
                    return Ok(clamp(env, p, unit(h) * vt, dt));
                }
                match nearest_escape(policy, p) {
                    None => Vec2::zeros(),
                    Some(q) if (q - p).norm() > vt * dt => {
                        let d = q - p;
                        clamp(env, p, d * (vt / d.norm()), dt)
                    }
                    Some(q) => {
                        // At the escape point: pick the direction to escape in, and keep it.
                        let to_q = q - p;
                        let v_last = if to_q.norm() > 0.0 { to_q / dt } else { Vec2::zeros() };
                        let h = escape_heading(policy, config, vt, dt, settings.headings, v_last)?;
                        state.escape_heading = Some(h);
                        clamp(env, p, unit(h) * vt, dt)
                    }
                }
            }
            TargetModel::Greedy => greedy(policy, config, vt, dt, settings.headings)?,
            TargetModel::Random { .. } => {
                let rng = state.rng.get_or_insert_with(|| ChaCha8Rng::seed_from_u64(0));
                let h = match state.heading {
                    None => TAU * rng.gen::<f64>(),
                    Some(h) => h + settings.random_turn * dt.sqrt() * gaussian(rng),
                };
                let v = clamp(env, p, unit(h) * vt, dt);
                // Turn away from what blocked it.
                state.heading = Some(if v.norm() > 0.0 { v.y.atan2(v.x) } else { h + 0.5 * TAU });
                v
            }
        })
    }
}

/// A standard normal deviate (Box–Muller).
fn gaussian(rng: &mut ChaCha8Rng) -> f64 {
    let u1: f64 = rng.gen::<f64>().max(f64::MIN_POSITIVE);
    let u2: f64 = rng.gen();
    (-2.0 * u1.ln()).sqrt() * (TAU * u2).cos()
}

/// The nearest point of the nearest escape point.
fn nearest_escape(policy: &Policy, p: Vec2) -> Option<Vec2> {
    policy
        .escape_points()
        .iter()
        .flat_map(|e| e.extent.iter().copied())
        .min_by(|a, b| (a - p).norm().total_cmp(&(b - p).norm()))
}

/// Keeps the target in the free space: `v` if the step p → p + v·dt stays in it, else the
/// velocity turned by the smallest angle (±5°, ±10°, … ±90°, speed reduced by the cosine,
/// i.e. sliding along what blocks it), else standing still.
pub(crate) fn clamp(env: &Environment, p: Vec2, v: Vec2, dt: f64) -> Vec2 {
    if v.norm() == 0.0 || env.segment_is_free(p, p + v * dt) {
        return v;
    }
    let h = v.y.atan2(v.x);
    for k in 1..=18 {
        let a = (5.0 * k as f64).to_radians();
        for s in [1.0, -1.0] {
            let w = unit(h + s * a) * (v.norm() * a.cos());
            if env.segment_is_free(p, p + w * dt) {
                return w;
            }
        }
    }
    Vec2::zeros()
}

/// Candidate velocities: `k` headings at full speed, plus the extra ones given.
fn candidates(k: usize, vt: f64, extra: &[Vec2]) -> Vec<Vec2> {
    let mut c: Vec<Vec2> = extra.to_vec();
    c.extend((0..k).map(|i| unit(TAU * i as f64 / k as f64) * vt));
    c
}

/// How far the rod angle is from the nearest end of its free arc (radians): the observer's
/// slack against the obstacles.
fn slack(env: &Environment, c: RodConfig) -> f64 {
    let arcs = env.free_arcs(c.target);
    match arcs.arc_containing(c.phi) {
        None => 0.0,
        Some(a) if a.is_full() => TAU,
        Some(a) => {
            let d = crate::angle::wrap_2pi(c.phi - a.start());
            d.min(a.len() - d).max(0.0)
        }
    }
}

/// The escape direction at an escape point: the first candidate in which the observer's next
/// step fails, else the one leaving the least slack; ties go to continuing straight.
fn escape_heading(policy: &Policy, config: RodConfig, vt: f64, dt: f64, k: usize, v_last: Vec2) -> Result<f64> {
    let env = &policy.problem().environment;
    let straight = if v_last.norm() > 0.0 { v_last * (vt / v_last.norm()) } else { unit(0.0) * vt };
    let mut best = (f64::INFINITY, straight);
    for v in candidates(k, vt, &[straight]) {
        let v = clamp(env, config.target, v, dt);
        if v.norm() == 0.0 {
            continue;
        }
        let d = policy.decide(config, v, dt)?;
        let score = match d.next {
            Err(_) => f64::NEG_INFINITY,
            Ok(next) => slack(env, next),
        };
        if score < best.0 {
            best = (score, v);
        }
        if score == f64::NEG_INFINITY {
            break;
        }
    }
    Ok(best.1.y.atan2(best.1.x))
}

/// The greedy adversary's velocity: the candidate after which the observer's margin is
/// smallest (a failing step first of all); ties go to the straight run at the nearest escape
/// point.
fn greedy(policy: &Policy, config: RodConfig, vt: f64, dt: f64, k: usize) -> Result<Vec2> {
    let env = &policy.problem().environment;
    let p = config.target;
    let direct = nearest_escape(policy, p)
        .map(|q| q - p)
        .filter(|d| d.norm() > 0.0)
        .map(|d| d * (vt / d.norm()));
    let mut extra: Vec<Vec2> = direct.into_iter().collect();
    extra.push(Vec2::zeros());
    let mut best: Option<(f64, Vec2)> = None;
    for v in candidates(k, vt, &extra) {
        let v = clamp(env, p, v, dt);
        let d = policy.decide(config, v, dt)?;
        let margin = match d.next {
            Err(_) => return Ok(v),
            Ok(next) => policy.margin(next)?,
        };
        if best.is_none_or(|(m, _)| margin < m - 1e-12) {
            best = Some((margin, v));
        }
    }
    Ok(best.map_or(Vec2::zeros(), |b| b.1))
}
