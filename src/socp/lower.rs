//! The lower bound: the necessary-conditions programme on the node times τ₁…τ_N (τ₀ = 0),
//! chord cones between consecutive headings, and its certificate from the dual.
//!
//! For a polyline each node is assigned the path segment it falls on; the programme is
//! solved for that assignment and the assignment updated until it stops changing.

use super::grid::Grid;
use super::program::{Program, Solved};
use super::{LowerBound, RotationProblem, Schedule, ScheduleNode, SocpSettings};
use crate::error::Result;
use crate::path::PathSegment;
use crate::plane::{unit, Vec2};

/// The certified lower bound of one sense, or `None` when the relaxation of a straight path
/// is infeasible (no rotation meets the windows). `upper`, when there is one, seeds a
/// polyline's segment assignment.
///
/// # Errors
/// As [`Program::solve`].
pub(super) fn lower_bound(
    problem: &RotationProblem,
    g: &Grid,
    settings: &SocpSettings,
    upper: Option<&Schedule>,
) -> Result<Option<LowerBound>> {
    let path = &problem.path;
    let straight = path.is_straight();
    let assign = initial_assignment(problem, g, upper);
    let (bound, times) = match refit(problem, g, settings, assign)? {
        Some(found) => found,
        None if straight => return Ok(None),
        // No feasible assignment found: only the trivial bound is certain.
        None => (0.0, vec![0.0; g.n + 1]),
    };
    let nodes = g
        .phis
        .iter()
        .zip(&times)
        .map(|(&phi, &t)| ScheduleNode {
            phi,
            arrive: t,
            depart: t,
        })
        .collect();
    Ok(Some(LowerBound {
        sense: g.sense,
        time: bound,
        distance: path.distance_at(bound),
        global: straight,
        nodes,
    }))
}

/// The path segment of each node to start from: from the upper schedule's arrival times when
/// there is one, otherwise spread over the guaranteed time; node 0 is on segment 0.
fn initial_assignment(problem: &RotationProblem, g: &Grid, upper: Option<&Schedule>) -> Vec<usize> {
    let path = &problem.path;
    let mut assign: Vec<usize> = match upper {
        _ if path.is_straight() => vec![0; g.n + 1],
        Some(u) => u
            .nodes
            .iter()
            .map(|n| path.segment_index(n.arrive))
            .collect(),
        None => {
            // No schedule to start from: spread the guaranteed time Lss·Δ/(Vo − speed).
            let k = &problem.kinematics;
            let total = k.lss() * g.dphi * g.n as f64 / (k.vo() - path.speed());
            (0..=g.n)
                .map(|i| path.segment_index(total * i as f64 / g.n as f64))
                .collect()
        }
    };
    assign[0] = 0;
    assign
}

/// Solves the programme for `assign` and updates the assignment from the node times until it
/// stops changing (once for a straight path): the certified bound and the node times of the
/// last feasible assignment, `None` when there was none.
fn refit(
    problem: &RotationProblem,
    g: &Grid,
    settings: &SocpSettings,
    mut assign: Vec<usize>,
) -> Result<Option<(f64, Vec<f64>)>> {
    let segs = problem.path.segments();
    let straight = problem.path.is_straight();
    let rounds = if straight {
        1
    } else {
        settings.max_refits.max(1)
    };
    let mut last: Option<(f64, Vec<f64>)> = None;
    for _ in 0..rounds {
        let (prog, solved, times) = lower_program(problem, g, &assign, settings)?;
        let Solved::Optimal { z, .. } = solved else {
            // For a straight path the relaxation is the whole problem: infeasible means no
            // rotation meets the windows. For a polyline only this assignment failed.
            break;
        };
        let bound = prog.certified_lower_bound(&z);
        last = Some((bound, times.clone()));
        if straight {
            break;
        }
        let next: Vec<usize> = times
            .iter()
            .enumerate()
            .map(|(i, &t)| reassign(segs, assign[i], t, settings))
            .collect();
        if next == assign {
            break;
        }
        assign = next;
    }
    Ok(last)
}

/// The segment a node time belongs to, moving across a segment end that the solution sits on.
fn reassign(segs: &[PathSegment], current: usize, t: f64, settings: &SocpSettings) -> usize {
    let tol = settings.tol_feas * (1.0 + t.abs()) * 10.0;
    let s = &segs[current];
    if t >= s.t_end - tol && current + 1 < segs.len() {
        current + 1
    } else if t <= s.t_start + tol && current > 0 {
        current - 1
    } else {
        current
    }
}

/// The programme's variables. Free grid: x_i = Δτ_i = τ_{i+1} − τ_i (i = 0…N−1);
/// otherwise x_{i−1} = τ_i (i = 1…N, τ₀ = 0).
#[derive(Clone, Copy)]
struct TimeVars {
    free: bool,
}

impl TimeVars {
    /// τᵢ as terms.
    fn tau(self, i: usize) -> Vec<(usize, f64)> {
        match i.checked_sub(1) {
            Some(j) if !self.free => vec![(j, 1.0)],
            Some(_) => (0..i).map(|j| (j, 1.0)).collect(),
            None => Vec::new(),
        }
    }

    /// τᵢ₊₁ − τᵢ as terms.
    fn step(self, i: usize) -> Vec<(usize, f64)> {
        if self.free {
            vec![(i, 1.0)]
        } else {
            let mut t = vec![(i, 1.0)];
            if i >= 1 {
                t.push((i - 1, -1.0));
            }
            t
        }
    }
}

/// Builds and solves the necessary conditions for one segment assignment: the programme (for
/// its certificate), the solver's answer and the node times τ₀…τ_N (empty when infeasible).
pub(super) fn lower_program(
    problem: &RotationProblem,
    g: &Grid,
    assign: &[usize],
    settings: &SocpSettings,
) -> Result<(Program, Solved, Vec<f64>)> {
    let k = &problem.kinematics;
    let (vo, lss) = (k.vo(), k.lss());
    let segs = problem.path.segments();
    let vars = TimeVars { free: g.free };
    let mut p = Program::new(g.n);
    objective_and_windows(&mut p, g, segs, assign, vars);
    for i in 0..g.n {
        let pair = (&segs[assign[i]], &segs[assign[i + 1]]);
        step_cone(&mut p, g, pair, i, vars, (vo, lss));
    }
    let solved = p.solve(settings, "lower-bound SOCP")?;
    let times = node_times(g, &solved);
    Ok((p, solved, times))
}

/// Minimise τ_N; unless the grid is free, keep each τᵢ (i ≥ 1) inside its window and its
/// assigned segment's interval.
fn objective_and_windows(
    p: &mut Program,
    g: &Grid,
    segs: &[PathSegment],
    assign: &[usize],
    vars: TimeVars,
) {
    let n = g.n;
    if g.free {
        (0..n).for_each(|j| p.set_objective(j, 1.0));
        return;
    }
    p.set_objective(n - 1, 1.0);
    for i in 1..=n {
        let seg = &segs[assign[i]];
        let lo = g.windows[i].earliest.max(seg.t_start).max(0.0);
        let hi = g.windows[i].latest.min(seg.t_end);
        if lo > 0.0 {
            p.at_least(&vars.tau(i), lo);
        }
        if hi.is_finite() {
            let neg: Vec<(usize, f64)> = vars.tau(i).into_iter().map(|(j, a)| (j, -a)).collect();
            p.at_least(&neg, -hi);
        }
    }
}

/// The chord cone of step i, ‖T(τᵢ₊₁) − T(τᵢ) + Lss·(u(φᵢ₊₁) − u(φᵢ))‖ ≤ Vo·(τᵢ₊₁ − τᵢ), with
/// the target on segments `sa` at node i and `sb` at node i + 1.
fn step_cone(
    p: &mut Program,
    g: &Grid,
    (sa, sb): (&PathSegment, &PathSegment),
    i: usize,
    vars: TimeVars,
    (vo, lss): (f64, f64),
) {
    // T(τ) = c + v τ on a segment, c = start − v t_start.
    let (ca, cb) = (
        sa.start - sa.velocity * sa.t_start,
        sb.start - sb.velocity * sb.t_start,
    );
    let c = cb - ca + (unit(g.phis[i + 1]) - unit(g.phis[i])) * lss;
    if sa.velocity == sb.velocity {
        rotated_step_cone(p, &vars.step(i), sa.velocity, c, vo);
    } else {
        let (ta, tb) = (vars.tau(i), vars.tau(i + 1));
        let lin = |fb: f64, fa: f64| -> Vec<(usize, f64)> {
            tb.iter()
                .map(|&(j, a)| (j, a * fb))
                .chain(ta.iter().map(|&(j, a)| (j, -a * fa)))
                .collect()
        };
        p.cone([
            (&lin(vo, vo), 0.0),
            (&lin(sb.velocity.x, sa.velocity.x), c.x),
            (&lin(sb.velocity.y, sa.velocity.y), c.y),
        ]);
    }
}

/// The chord cone ‖a x + c‖ ≤ Vo x of a step whose two nodes see the same target velocity a
/// (so T(τᵢ₊₁) − T(τᵢ) = a·x with x = τᵢ₊₁ − τᵢ, given as the terms `x`), as a rotated cone.
///
/// For x ≥ 0 it is the hyperbolic constraint ((Vo² − |a|²) x − 2 a·c) · x ≥ |c|², written as
/// ‖(2|c|, u − w)‖ ≤ u + w with u = ((Vo² − |a|²) x − 2 a·c)/σ, w = σ x. It is the same set,
/// and well conditioned when |a| is close to Vo, where the plain cone is nearly tangent to
/// its own boundary.
fn rotated_step_cone(p: &mut Program, x: &[(usize, f64)], a: Vec2, c: Vec2, vo: f64) {
    let curv = vo * vo - a.norm_squared();
    let sigma = curv.sqrt();
    let scaled = |f: f64| x.iter().map(|&(j, a)| (j, a * f)).collect::<Vec<_>>();
    let (uf, wf) = (curv / sigma, sigma);
    let u0 = -2.0 * a.dot(&c) / sigma;
    p.cone([
        (&scaled(uf + wf), u0),
        (&[], 2.0 * c.norm()),
        (&scaled(uf - wf), u0),
    ]);
}

/// The node times τ₀ = 0, τ₁…τ_N of a solution (accumulated steps on a free grid); empty
/// when the programme is infeasible.
fn node_times(g: &Grid, solved: &Solved) -> Vec<f64> {
    match solved {
        Solved::Optimal { x, .. } => {
            let mut t = Vec::with_capacity(g.n + 1);
            t.push(0.0);
            if g.free {
                let mut acc = 0.0;
                for &dx in x {
                    acc += dx.max(0.0);
                    t.push(acc);
                }
            } else {
                t.extend(x.iter().copied());
            }
            t
        }
        Solved::Infeasible => Vec::new(),
    }
}
