//! The target models that watch the holonomic observer's policy: `straight` (the seed's) and
//! `greedy` (one-step lookahead on the observer's margin).

use std::f64::consts::TAU;

use super::clamp;
use crate::error::Result;
use crate::geometry::{Environment, RodConfig};
use crate::plane::{unit, Vec2};
use crate::strategy::{KernelPolicy, Plan, Policy};

/// The seed's straight target: with the rod in an eliminated cell, straight across that
/// cell's nearest descending escape route; otherwise straight at the nearest escape point and
/// on through it in the escape direction chosen on arrival.
pub(super) fn straight(
    escape: &mut Option<f64>,
    policy: &Policy,
    config: RodConfig,
    vt: f64,
    dt: f64,
    headings: usize,
) -> Result<Vec2> {
    let env = policy.environment();
    let p = config.target;
    // A rod in an eliminated cell: run straight across the nearest boundary through
    // which that cell escapes (first condition), aiming just beyond it.
    if let Some(aim) = escape_route_aim(policy, config) {
        *escape = None;
        let d = aim - p;
        return Ok(clamp(env, p, d * (vt / d.norm()), dt));
    }
    if let Some(h) = *escape {
        return Ok(clamp(env, p, unit(h) * vt, dt));
    }
    Ok(match nearest_escape(policy, p) {
        None => Vec2::zeros(),
        Some(q) if (q - p).norm() > vt * dt => {
            let d = q - p;
            clamp(env, p, d * (vt / d.norm()), dt)
        }
        Some(q) => {
            // At the escape point: pick the direction to escape in, and keep it.
            let to_q = q - p;
            let v_last = if to_q.norm() > 0.0 {
                to_q / dt
            } else {
                Vec2::zeros()
            };
            let h = escape_heading(policy, config, vt, dt, headings, v_last)?;
            *escape = Some(h);
            clamp(env, p, unit(h) * vt, dt)
        }
    })
}

/// For a rod in an eliminated cell with escape routes: a point just across the nearest
/// boundary stretch of those routes (the located boundary point nearest the target, pushed a
/// little further along the approach), so that running straight at it crosses into the
/// region where the cell has no continuation.
fn escape_route_aim(policy: &Policy, config: RodConfig) -> Option<Vec2> {
    let d = policy.decomposition();
    let env = policy.environment();
    let cell = d.cell_of(env, config.target, config.phi)?;
    if d.cells[cell].alive {
        return None;
    }
    let p = config.target;
    let q = d
        .descending_escape_routes(cell)
        .into_iter()
        .flat_map(|b| d.boundaries[b].points.iter().copied())
        .min_by(|a, b| (a - p).norm().total_cmp(&(b - p).norm()))?;
    let to = q - p;
    let n = to.norm();
    // Beyond the boundary by a few grid spacings (the stretch is located to 1e-7·Lss, the
    // regions are resolved at the grid's spacing).
    let beyond = 3.0 * env.lss() / d.settings.samples_per_lss;
    Some(if n > 0.0 { q + to * (beyond / n) } else { q })
}

/// The nearest point of the nearest escape point.
fn nearest_escape(policy: &Policy, p: Vec2) -> Option<Vec2> {
    policy
        .escape_points()
        .iter()
        .flat_map(|e| e.extent.iter().copied())
        .min_by(|a, b| (a - p).norm().total_cmp(&(b - p).norm()))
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
            let d = crate::plane::wrap_2pi(c.phi - a.start());
            d.min(a.len() - d).max(0.0)
        }
    }
}

/// The escape direction at an escape point: the first candidate in which the observer's next
/// step fails, else the one leaving the least slack; ties go to continuing straight.
fn escape_heading(
    policy: &Policy,
    config: RodConfig,
    vt: f64,
    dt: f64,
    k: usize,
    v_last: Vec2,
) -> Result<f64> {
    let env = policy.environment();
    let straight = if v_last.norm() > 0.0 {
        v_last * (vt / v_last.norm())
    } else {
        unit(0.0) * vt
    };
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
/// smallest (a step the observer cannot make first of all); ties go to the straight
/// target's velocity `v_straight`. The observer's plan depends on the configuration only, so it is
/// made once; each candidate is previewed with the plan's wanted rate, and only a candidate
/// whose wanted motion collides gets the full compliant step.
pub(super) fn greedy(
    policy: &Policy,
    plan: &Plan,
    config: RodConfig,
    vt: f64,
    dt: f64,
    k: usize,
    v_straight: Vec2,
) -> Result<Vec2> {
    // Once the observer is late (margin < 0: a straight run at an escape point beats its
    // rotation), the margin has done its work: the greedy target takes the straight run.
    if policy.margin(config) < 0.0 {
        return Ok(v_straight);
    }
    let env = policy.environment();
    let p = config.target;
    let extra = [v_straight, Vec2::zeros()];
    let mut best: Option<(f64, Vec2)> = None;
    // Far from every edge no candidate can collide: skip the free-space checks.
    let lss = policy.kinematics().lss();
    let w_max = policy.kinematics().vo() * 2.0 / lss;
    let clear = policy.clear_for(config, (vt + lss * w_max) * dt);
    let target_clear = clear || env.point_clearance(p) > vt * dt * (1.0 + 1e-9);
    for (i, v) in candidates(k, vt, &extra).into_iter().enumerate() {
        // Near an edge the straight candidate slides along it (clamp); a discretised heading
        // that runs into an obstacle is simply not a candidate.
        // The straight candidate is already kept in the free space.
        if !(target_clear || i == 0 || env.segment_is_free(p, p + v * dt)) {
            continue;
        }
        let w = policy.wanted_rate(plan, config, v, dt);
        let next = RodConfig::new(p + v * dt, config.phi + w * dt);
        let margin = if clear || env.is_free(next.target, next.phi) {
            policy.margin(next)
        } else {
            match policy.step(plan, config, v, dt)?.next {
                Err(_) => return Ok(v),
                Ok(next) => policy.margin(next),
            }
        };
        if best.is_none_or(|(m, _)| margin < m - 1e-12) {
            best = Some((margin, v));
        }
    }
    Ok(best.map_or(Vec2::zeros(), |b| b.1))
}

/// The kernel adversary's velocity ([`TargetModel::Kernel`](super::TargetModel)): the
/// candidate of [`kernel_candidates`] after which the observer's best kernel margin is
/// smallest when `config` is kept; outside the kernel (V ≤ τ, where V is 0 or flat) the one
/// after which the observer's best time to loss is smallest
/// ([`KernelPolicy::best_time`]), ties by the margin. Ties go to the straight target's
/// velocity `v_straight`, then standing.
pub(super) fn kernel(
    policy: &Policy,
    kernel: &KernelPolicy,
    config: RodConfig,
    vt: f64,
    dt: f64,
    k: usize,
    v_straight: Vec2,
) -> Vec2 {
    let env = policy.environment();
    let p = config.target;
    let escapes: Vec<Vec2> = policy.escape_points().iter().map(|e| e.position).collect();
    let reach = KERNEL_REACH * policy.kinematics().lss();
    let lost = !kernel.kernel().keeps(config);
    let mut best: Option<((f64, f64), Vec2)> = None;
    for (i, v) in kernel_candidates(env, &escapes, p, vt, k, v_straight, reach)
        .into_iter()
        .enumerate()
    {
        if !(i == 0 || v.norm() == 0.0 || env.segment_is_free(p, p + v * dt)) {
            continue;
        }
        let time = if lost {
            kernel.best_time(config, v, dt)
        } else {
            0.0
        };
        let key = (time, kernel.best_margin(config, v, dt));
        if best.is_none_or(|(m, _)| lower(key, m)) {
            best = Some((key, v));
        }
    }
    best.map_or(Vec2::zeros(), |b| b.1)
}

/// `a` below `b` by more than 1e-12, the first component first.
fn lower(a: (f64, f64), b: (f64, f64)) -> bool {
    if (a.0 - b.0).abs() > 1e-12 {
        a.0 < b.0
    } else {
        a.1 < b.1 - 1e-12
    }
}

/// How far (in Lss) the kernel adversary looks for escape points and walls to run at.
pub(super) const KERNEL_REACH: f64 = 2.0;

/// The kernel adversary's candidate velocities from `p`, in order: the straight target's
/// `v_straight`, standing, full speed toward each escape point in `escapes` and toward the
/// nearest point of each wall (edge of the boundary or an obstacle) within `reach`, then
/// `k` headings at full speed.
pub(super) fn kernel_candidates(
    env: &Environment,
    escapes: &[Vec2],
    p: Vec2,
    vt: f64,
    k: usize,
    v_straight: Vec2,
    reach: f64,
) -> Vec<Vec2> {
    let toward = |q: Vec2| {
        let d = q - p;
        (d.norm() > 0.0 && d.norm() <= reach).then(|| d * (vt / d.norm()))
    };
    let mut extra = vec![v_straight, Vec2::zeros()];
    extra.extend(escapes.iter().filter_map(|&q| toward(q)));
    extra.extend(
        env.nearest_wall_points(p, reach)
            .into_iter()
            .filter_map(toward),
    );
    candidates(k, vt, &extra)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// In a room turned by 10°, no one of the 16 headings runs head-on at a wall: the
    /// kernel adversary's candidates hold the run perpendicular to the nearest wall (the
    /// head-on-wall case), and the runs at the walls within reach only.
    #[test]
    fn kernel_candidates_run_head_on_at_the_walls_within_reach() {
        let turn = 10f64.to_radians();
        let room: Vec<Vec2> = [(0.0, 0.0), (6.0, 0.0), (6.0, 5.0), (0.0, 5.0)]
            .iter()
            .map(|&(x, y)| {
                let (s, c) = turn.sin_cos();
                Vec2::new(c * x - s * y, s * x + c * y)
            })
            .collect();
        let env = Environment::new(1.0, Some(room), vec![]).unwrap();
        // 0.8 from the first wall (along x before the turn), 2.5 from the others' nearest.
        let p = Vec2::new(3.0, 0.8);
        let p = Vec2::new(
            turn.cos() * p.x - turn.sin() * p.y,
            turn.sin() * p.x + turn.cos() * p.y,
        );
        let head_on = -unit(turn + std::f64::consts::FRAC_PI_2);
        let c = kernel_candidates(&env, &[], p, 1.0, 16, Vec2::zeros(), 2.0);
        let runs = |c: &[Vec2]| c.iter().filter(|v| (*v - head_on).norm() < 1e-12).count();
        assert_eq!(runs(&c), 1, "{c:?}");
        assert_eq!(runs(&candidates(16, 1.0, &[])), 0, "no heading is head-on");
        // Within 2 Lss of the point only the first wall: 2 extras + 1 wall + 16 headings.
        assert_eq!(c.len(), 19);
        assert!(c
            .iter()
            .all(|v| (v.norm() - 1.0).abs() < 1e-12 || v.norm() == 0.0));
    }
}
