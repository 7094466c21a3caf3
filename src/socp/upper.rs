//! The upper bound: the slowness-form schedule (sufficient conditions), its repair in
//! floating point and its verification.

//!
//! Variables: node slowness s₀…s_N, node times τ₁…τ_N, dwell w₀…w_{N−1} (with windows). For
//! a polyline the set of target velocities each node's cones cover is refined from the
//! velocities the schedule actually meets.

use super::grid::Grid;
use super::program::{Program, Solved};
use super::{RotationProblem, Schedule, ScheduleNode, SocpSettings, TimeWindow};
use crate::error::{Error, Result};
use crate::path::TargetPath;
use crate::plane::{unit_perp, Vec2};

/// For every node, the distinct target velocities that occur during its adjacent steps.
type VelocitySets = Vec<Vec<Vec2>>;

/// The fastest verified schedule of one sense, or `None` when the sufficient conditions have
/// no solution at this N.
///
/// # Errors
/// As [`Program::solve`]; [`Error::Verification`] when a repaired schedule fails its check.
pub(super) fn upper_schedule(
    problem: &RotationProblem,
    g: &Grid,
    settings: &SocpSettings,
) -> Result<Option<Schedule>> {
    let path = &problem.path;
    let segs = path.segments();
    let all: Vec<Vec2> = distinct(segs.iter().map(|s| s.velocity));
    let mut sets: VelocitySets = vec![all; g.n + 1];
    let rounds = if path.is_straight() {
        1
    } else {
        settings.max_refits.max(1) + 1
    };
    let mut best: Option<Schedule> = None;
    for round in 0..rounds {
        let Some(sched) = upper_solve(problem, g, &sets, settings)? else {
            break;
        };
        let actual = velocity_sets(path, &sched.nodes);
        let covered = actual
            .iter()
            .zip(&sets)
            .all(|(a, s)| a.iter().all(|v| s.contains(v)));
        if covered && best.as_ref().is_none_or(|b| sched.time < b.time) {
            best = Some(sched);
        }
        if path.is_straight() {
            break;
        }
        // Refine towards the velocities actually met; in the second half only grow the
        // sets, which must end with a covered schedule.
        let next: VelocitySets = if round < settings.max_refits / 2 {
            actual
        } else {
            sets.iter()
                .zip(&actual)
                .map(|(s, a)| distinct(s.iter().chain(a).copied()))
                .collect()
        };
        if covered && next == sets {
            break;
        }
        sets = next;
    }
    if best.is_none() && !path.is_straight() {
        // Fall back to every velocity at every node: always a valid (if slow) cover.
        let all: Vec<Vec2> = distinct(segs.iter().map(|s| s.velocity));
        best = upper_solve(problem, g, &vec![all; g.n + 1], settings)?;
    }
    Ok(best)
}

/// The distinct velocities of `vs`, in order of first appearance.
fn distinct(vs: impl Iterator<Item = Vec2>) -> Vec<Vec2> {
    let mut out: Vec<Vec2> = Vec::new();
    for v in vs {
        if !out.contains(&v) {
            out.push(v);
        }
    }
    out
}

/// The velocities met during the steps adjacent to each node of a schedule.
fn velocity_sets(path: &TargetPath, nodes: &[ScheduleNode]) -> VelocitySets {
    let segs = path.segments();
    let during = |t0: f64, t1: f64| -> Vec<Vec2> {
        distinct(
            segs.iter()
                .filter(|s| s.t_start <= t1 && s.t_end >= t0)
                .map(|s| s.velocity),
        )
    };
    let n = nodes.len() - 1;
    let steps: Vec<Vec<Vec2>> = (0..n)
        .map(|i| during(nodes[i].depart, nodes[i + 1].arrive))
        .collect();
    (0..=n)
        .map(|j| {
            let before = j
                .checked_sub(1)
                .map(|i| steps[i].iter())
                .into_iter()
                .flatten();
            let after = steps.get(j).into_iter().flatten();
            distinct(before.chain(after).copied())
        })
        .collect()
}

/// The programme's variables: s₀…s_N → 0…n; unless the grid is free, also τ₁…τ_N →
/// n+1…2n and, with windows, the dwell w₀…w_{N−1} → 2n+1…3n.
#[derive(Clone, Copy)]
struct SlownessVars {
    n: usize,
    free: bool,
    windows: bool,
}

impl SlownessVars {
    /// The slowness s_j.
    fn s(self, j: usize) -> usize {
        j
    }

    /// The node time τᵢ (none for τ₀ = 0).
    fn t(self, i: usize) -> Option<usize> {
        (i >= 1).then(|| self.n + i)
    }

    /// The dwell wᵢ at node i.
    fn w(self, i: usize) -> usize {
        2 * self.n + 1 + i
    }

    /// Number of variables.
    fn count(self) -> usize {
        if self.free {
            self.n + 1
        } else if self.windows {
            3 * self.n + 1
        } else {
            2 * self.n + 1
        }
    }
}

/// The node speed cones ‖v sⱼ + cⱼ‖ ≤ Vo sⱼ − ε, cⱼ = ±Lss·u⊥(φⱼ), ε = Lss·Δφ²/8, for every
/// velocity v of node j's set.
struct NodeCones<'a> {
    g: &'a Grid,
    sets: &'a VelocitySets,
    vo: f64,
    lss: f64,
    eps: f64,
}

impl<'a> NodeCones<'a> {
    /// Each node j with its offset cⱼ and its velocity set.
    fn nodes(&self) -> impl Iterator<Item = (usize, Vec2, &'a [Vec2])> + '_ {
        let sign = self.g.sense.sign();
        self.sets
            .iter()
            .enumerate()
            .take(self.g.n + 1)
            .map(move |(j, set)| (j, unit_perp(self.g.phis[j]) * (sign * self.lss), &set[..]))
    }
}

/// Solves the sufficient conditions for the velocity sets `sets` and returns the repaired,
/// verified schedule (`None` when the programme is infeasible).
fn upper_solve(
    problem: &RotationProblem,
    g: &Grid,
    sets: &VelocitySets,
    settings: &SocpSettings,
) -> Result<Option<Schedule>> {
    let k = &problem.kinematics;
    let (vo, lss) = (k.vo(), k.lss());
    let cones = NodeCones {
        g,
        sets,
        vo,
        lss,
        eps: lss * g.dphi * g.dphi / 8.0,
    };
    let vars = SlownessVars {
        n: g.n,
        free: g.free,
        windows: g.windows.iter().any(|w| *w != TimeWindow::ALWAYS),
    };
    let scale = lss / (vo - problem.path.speed());
    let margin = settings.window_margin * scale;
    let mut p = Program::new(vars.count());
    set_objective(&mut p, g, vars);
    if !g.free {
        step_equalities(&mut p, g, vars);
    }
    if vars.windows {
        window_constraints(&mut p, g, vars, margin);
    }
    speed_cones(&mut p, &cones, vars);
    let Solved::Optimal { x, .. } = p.solve(settings, "upper-bound SOCP")? else {
        return Ok(None);
    };
    let slowness = repaired_slowness(&x, &cones, vars);
    let nodes = timed_nodes(g, &x, &slowness, vars);
    verify(&cones, &slowness, &nodes)?;
    let time = nodes[g.n].arrive;
    Ok(Some(Schedule {
        sense: g.sense,
        time,
        distance: problem.path.distance_at(time),
        nodes,
        slowness,
    }))
}

/// Minimise the arrival time at the goal: on a free grid the total Σ Δφ (sᵢ + sᵢ₊₁)/2
/// (trapezoid weights on the slowness), otherwise τ_N.
fn set_objective(p: &mut Program, g: &Grid, vars: SlownessVars) {
    let n = g.n;
    if g.free {
        for j in 0..=n {
            let w = if j == 0 || j == n { 0.5 } else { 1.0 };
            p.set_objective(vars.s(j), w * g.dphi);
        }
    } else {
        p.set_objective(n + n, 1.0);
    }
}

/// The step durations: τᵢ₊₁ − τᵢ − wᵢ − Δφ (sᵢ + sᵢ₊₁)/2 = 0.
fn step_equalities(p: &mut Program, g: &Grid, vars: SlownessVars) {
    for i in 0..g.n {
        let mut terms = vec![(vars.s(i), -0.5 * g.dphi), (vars.s(i + 1), -0.5 * g.dphi)];
        terms.extend(vars.t(i + 1).map(|j| (j, 1.0)));
        terms.extend(vars.t(i).map(|j| (j, -1.0)));
        if vars.windows {
            terms.push((vars.w(i), -1.0));
        }
        p.equal(&terms, 0.0);
    }
}

/// Dwell wᵢ ≥ 0, arrival τᵢ ≥ earliest + margin and departure τᵢ + wᵢ ≤ latest − margin
/// (arrival at the last node) at every node.
fn window_constraints(p: &mut Program, g: &Grid, vars: SlownessVars, margin: f64) {
    let n = g.n;
    for i in 0..=n {
        let w = g.windows[i];
        if i < n {
            p.at_least(&[(vars.w(i), 1.0)], 0.0);
        }
        if let Some(j) = vars.t(i) {
            if w.earliest.is_finite() && w.earliest > 0.0 {
                p.at_least(&[(j, 1.0)], w.earliest + margin);
            }
        }
        if w.latest.is_finite() {
            let mut terms: Vec<(usize, f64)> = vars.t(i).map(|j| (j, -1.0)).into_iter().collect();
            if i < n {
                terms.push((vars.w(i), -1.0));
            }
            p.at_least(&terms, -(w.latest - margin));
        }
    }
}

/// One second-order cone per node and velocity of its set.
fn speed_cones(p: &mut Program, cones: &NodeCones, vars: SlownessVars) {
    let (vo, eps) = (cones.vo, cones.eps);
    for (j, c, set) in cones.nodes() {
        for v in set {
            p.cone([
                (&[(vars.s(j), vo)], -eps),
                (&[(vars.s(j), v.x)], c.x),
                (&[(vars.s(j), v.y)], c.y),
            ]);
        }
    }
}

/// The solution's slowness, each raised to satisfy its cones exactly in floating point.
fn repaired_slowness(x: &[f64], cones: &NodeCones, vars: SlownessVars) -> Vec<f64> {
    let mut slowness: Vec<f64> = (0..=vars.n).map(|j| x[vars.s(j)].max(0.0)).collect();
    for (j, c, set) in cones.nodes() {
        for v in set {
            slowness[j] = repair_slowness(slowness[j], *v, c, cones.vo, cones.eps);
        }
    }
    slowness
}

/// The nodes' arrival and departure times: the solution's dwell (none without windows)
/// and steps of Δφ (sᵢ + sᵢ₊₁)/2 with the repaired slowness.
fn timed_nodes(g: &Grid, x: &[f64], slowness: &[f64], vars: SlownessVars) -> Vec<ScheduleNode> {
    let n = g.n;
    let dwell: Vec<f64> = (0..n)
        .map(|i| {
            if vars.windows {
                x[vars.w(i)].max(0.0)
            } else {
                0.0
            }
        })
        .collect();
    let mut nodes = Vec::with_capacity(n + 1);
    let mut t = 0.0;
    for i in 0..=n {
        let arrive = t;
        let depart = arrive + dwell.get(i).copied().unwrap_or(0.0);
        nodes.push(ScheduleNode {
            phi: g.phis[i],
            arrive,
            depart,
        });
        if i < n {
            t = depart + 0.5 * g.dphi * (slowness[i] + slowness[i + 1]);
        }
    }
    nodes
}

/// Checks the repaired schedule: every cone holds exactly, every node inside its window.
///
/// # Errors
/// [`Error::Verification`] naming the first node that fails.
fn verify(cones: &NodeCones, slowness: &[f64], nodes: &[ScheduleNode]) -> Result<()> {
    for (j, c, set) in cones.nodes() {
        for v in set {
            if !cone_holds(slowness[j], *v, c, cones.vo, cones.eps) {
                return Err(Error::Verification(format!(
                    "upper schedule: node {j} still breaks its speed cone after repair"
                )));
            }
        }
        let w = cones.g.windows[j];
        let node = nodes[j];
        if node.arrive < w.earliest || node.depart > w.latest {
            return Err(Error::Verification(format!(
                "upper schedule: node {j} at [{}, {}] leaves its window [{}, {}] after repair",
                node.arrive, node.depart, w.earliest, w.latest
            )));
        }
    }
    Ok(())
}

/// ‖v s + c‖ ≤ Vo s − ε, evaluated in floating point.
#[inline]
fn cone_holds(s: f64, v: Vec2, c: Vec2, vo: f64, eps: f64) -> bool {
    (v * s + c).norm() <= vo * s - eps
}

/// The smallest slowness ≥ `s` satisfying the node cone: f(s) = Vo s − ε − ‖v s + c‖ is
/// increasing (|v| < Vo), so the larger root of (Vo s − ε)² = ‖v s + c‖² is the threshold.
fn repair_slowness(s: f64, v: Vec2, c: Vec2, vo: f64, eps: f64) -> f64 {
    if cone_holds(s, v, c, vo, eps) {
        return s;
    }
    let a = vo * vo - v.norm_squared();
    let hb = vo * eps + v.dot(&c);
    let cc = eps * eps - c.norm_squared();
    let disc = (hb * hb - a * cc).max(0.0);
    let mut r = ((hb + disc.sqrt()) / a).max(s);
    let mut bump = 4.0 * f64::EPSILON;
    while !cone_holds(r, v, c, vo, eps) {
        r *= 1.0 + bump;
        bump *= 2.0;
    }
    r
}
