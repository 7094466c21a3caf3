//! The observer's online policy (seed §V, DESIGN.md §5): reactive, rotational and compliant
//! motion.
//!
//! Each control step of length dt the policy sees the target's position T and velocity v and
//! the rod angle φ, and chooses the rod rate ω; the observer's velocity is then
//! v + Lss·ω·u⊥(φ) and it stays at O = T + Lss·u(φ).
//!
//! * **Reactive motion** (ω = 0, the observer copies the target's velocity) while the target
//!   is farther than the escape distance L from every escape point. L is the exact
//!   straight-line escape distance of the engine ([`crate::bounds::Kinematics::exact`]) for a
//!   target running straight at the point, to the point's safe arc
//!   ([`crate::decomposition::assess_with`], the second condition).
//! * **Rotational motion** once the target is within L of an escape point: the maximal rate
//!   in the faster sense toward the safe arc, holding it once reached. The rate is the largest
//!   that keeps the observer's speed ≤ Vo *throughout* the step: with s = ±1 the sense,
//!   |v + Lss ω u⊥(ψ)|² = |v|² + Lss²ω² + 2 Lss |ω| s v·u⊥(ψ) for ψ between φ and φ + ω dt,
//!   and s v·u⊥(ψ) = |v| cos(ψ − c) has a closed-form maximum over that interval, so the rate
//!   is the fixed point of |ω| = (√(b² + Vo² − |v|²) − b)/Lss with b that maximum.
//! * **Compliant motion** when the chosen motion would make the rod leave the free space
//!   (checked along the step by [`crate::geometry::Environment::sweep`]): the rod takes the
//!   free angle at the target's next position closest to the one it wanted, within the rates
//!   the speed bound allows — the minimal rotation that keeps the rod free, which is the
//!   seed's compliant motion: at an arc end labelled with a vertex the rod pivots on that
//!   vertex (the observer keeps the target's velocity along the rod and −(Lss − l)/l times its
//!   perpendicular component), at an end labelled with an edge the observer slides along it.
//! * **No determinable motion** (Proposition 3) when two escape points within their escape
//!   distances need incompatible rotations; the policy then serves the nearest and says so.
//!
//! When no free angle is reachable the step fails and the policy names why: the rod would be
//! cut by an obstacle ([`EscapeReason::Occluded`]), the observer would enter one
//! ([`EscapeReason::Collision`]), no rod of length Lss fits at all
//! ([`EscapeReason::Distance`]), or keeping it free would need more than Vo
//! ([`EscapeReason::Speed`]).

use std::f64::consts::{PI, TAU};

use serde::Serialize;

use crate::bounds::Sense;
use crate::decomposition::{assess_with, ConditionSettings, EscapePoint, Motion as Assessed};
use crate::error::{Error, Result};
use crate::geometry::{Contact, Environment, FreeArc, PointLocation, RodConfig, SweepOutcome};
use crate::path::{unit, unit_perp, Vec2};
use crate::problem::Problem;

/// Settings of the policy, with documented defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct StrategySettings {
    /// Relative safety margin kept below Vo by the rotation rate (default 1e-12), so that
    /// rounding cannot push the observer's speed over Vo.
    pub speed_margin: f64,
    /// Two rod angles closer than this (radians) are the same (default 1e-9): the rod is at a
    /// free arc's end, in contact.
    pub contact_tolerance: f64,
}

impl Default for StrategySettings {
    fn default() -> Self {
        StrategySettings {
            speed_margin: 1e-12,
            contact_tolerance: 1e-9,
        }
    }
}

/// The motion the policy chose for a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum MotionKind {
    /// Copy the target's velocity (ω = 0).
    Reactive,
    /// Turn at the maximal rate toward an escape point's safe arc.
    Rotational,
    /// Compliant: the rod pivots on an obstacle vertex.
    PivotVertex,
    /// Compliant: the observer slides along an obstacle edge.
    SlideEdge,
    /// Two threatened escape points need incompatible rotations (Proposition 3); the nearest
    /// is served.
    NoDeterminable,
}

impl MotionKind {
    /// Every kind, in report order.
    pub const ALL: [MotionKind; 5] = [
        MotionKind::Reactive,
        MotionKind::Rotational,
        MotionKind::PivotVertex,
        MotionKind::SlideEdge,
        MotionKind::NoDeterminable,
    ];

    /// Kebab-case name, as in the JSON and CSV output.
    pub fn name(self) -> &'static str {
        match self {
            MotionKind::Reactive => "reactive",
            MotionKind::Rotational => "rotational",
            MotionKind::PivotVertex => "pivot-vertex",
            MotionKind::SlideEdge => "slide-edge",
            MotionKind::NoDeterminable => "no-determinable",
        }
    }
}

/// Why the observer loses the target.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum EscapeReason {
    /// An obstacle cuts the rod: the target is hidden.
    Occluded,
    /// The observer would enter an obstacle (or leave the boundary).
    Collision,
    /// No rod of length Lss fits at the target's position: the fixed distance cannot be kept.
    Distance,
    /// Keeping the rod free would need an observer speed above Vo.
    Speed,
}

impl EscapeReason {
    /// Lower-case name, as in the JSON output.
    pub fn name(self) -> &'static str {
        match self {
            EscapeReason::Occluded => "occluded",
            EscapeReason::Collision => "collision",
            EscapeReason::Distance => "distance",
            EscapeReason::Speed => "speed",
        }
    }
}

/// The policy's answer for one step.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Decision {
    /// The motion chosen.
    pub motion: MotionKind,
    /// Why, in words.
    pub why: String,
    /// Rod rate ω over the step (rad per time unit).
    pub omega: f64,
    /// The observer's velocity at the start of the step, v + Lss·ω·u⊥(φ).
    pub observer_velocity: Vec2,
    /// The largest observer speed during the step (exact for a constant rate).
    pub max_speed: f64,
    /// The escape point that drives a rotation, if any.
    pub escape_point: Option<usize>,
    /// The rod configuration at the end of the step, or why none is possible.
    pub next: std::result::Result<RodConfig, EscapeReason>,
}

/// The observer's policy for one problem.
#[derive(Debug, Clone)]
pub struct Policy<'a> {
    problem: &'a Problem,
    points: Vec<EscapePoint>,
    settings: StrategySettings,
    conditions: ConditionSettings,
}

impl<'a> Policy<'a> {
    /// The policy for `problem` with its escape points (from
    /// [`crate::decomposition::escape_points`]) and default settings.
    pub fn new(problem: &'a Problem, points: Vec<EscapePoint>) -> Self {
        Self::with_settings(problem, points, StrategySettings::default())
    }

    /// The policy with explicit settings.
    pub fn with_settings(problem: &'a Problem, points: Vec<EscapePoint>, settings: StrategySettings) -> Self {
        Policy {
            problem,
            points,
            settings,
            conditions: ConditionSettings {
                bracket: false,
                ..ConditionSettings::default()
            },
        }
    }

    /// The escape points the policy watches.
    pub fn escape_points(&self) -> &[EscapePoint] {
        &self.points
    }

    /// The problem.
    pub fn problem(&self) -> &Problem {
        self.problem
    }

    fn env(&self) -> &Environment {
        &self.problem.environment
    }

    /// The observer's margin at a configuration: min over escape points with a safe arc of
    /// (distance to the point − exact escape distance); +∞ without any.
    /// Negative means the observer is late for some point.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a non-finite configuration.
    pub fn margin(&self, config: RodConfig) -> Result<f64> {
        let a = assess_with(&self.problem.kinematics, &self.points, config, &self.conditions)?;
        Ok(a.statuses
            .iter()
            .filter_map(|s| s.escape.as_ref().map(|e| s.distance - e.exact.distance))
            .fold(f64::INFINITY, f64::min))
    }

    /// Decides the step from rod configuration `config` with target velocity `v` over `dt`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for non-finite input or dt ≤ 0.
    pub fn decide(&self, config: RodConfig, v: Vec2, dt: f64) -> Result<Decision> {
        crate::error::require_finite("dt", dt)?;
        if dt <= 0.0 {
            return Err(Error::invalid("dt", "must be positive", dt));
        }
        crate::error::require_finite("target velocity", v.x)?;
        crate::error::require_finite("target velocity", v.y)?;
        let kin = &self.problem.kinematics;
        let (vo, lss) = (kin.vo(), kin.lss());
        let phi = config.phi;
        let assessment = assess_with(kin, &self.points, config, &self.conditions)?;
        // The wanted motion: reactive, or a rotation toward a safe arc.
        let (mut motion, mut why, wanted, escape_point) = match &assessment.motion {
            Assessed::Reactive => (
                MotionKind::Reactive,
                "no escape point within its escape distance".to_string(),
                0.0,
                None,
            ),
            Assessed::Rotate {
                escape_points,
                sense,
                goal,
                late,
            } => {
                let w = self.rotation_rate(config, v, dt, *sense, goal);
                let why = format!(
                    "within the escape distance of escape point {}: turning {} toward {:.2}°–{:.2}°{}",
                    escape_points[0],
                    sense,
                    goal.start().to_degrees(),
                    goal.end().to_degrees(),
                    if *late { " (late: a straight run wins)" } else { "" }
                );
                let kind = if w == 0.0 { MotionKind::Reactive } else { MotionKind::Rotational };
                (kind, why, w, Some(escape_points[0]))
            }
            Assessed::NoDeterminableMotion { escape_points, reason } => {
                // Serve the nearest threatened point.
                let nearest = escape_points
                    .iter()
                    .copied()
                    .min_by(|&a, &b| assessment.statuses[a].distance.total_cmp(&assessment.statuses[b].distance))
                    .unwrap_or(escape_points[0]);
                let s = &assessment.statuses[nearest];
                let w = s
                    .escape
                    .as_ref()
                    .map_or(0.0, |e| self.rotation_rate(config, v, dt, e.exact.sense, &e.goal));
                (
                    MotionKind::NoDeterminable,
                    format!("escape points {escape_points:?} need incompatible rotations ({reason:?}); serving {nearest}"),
                    w,
                    Some(nearest),
                )
            }
        };
        let target_next = config.target + v * dt;
        let env = self.env();
        let free_step = |w: f64| -> bool {
            let to = RodConfig::new(target_next, phi + w * dt);
            env.is_free(to.target, to.phi) && env.sweep(config, to) == SweepOutcome::Free
        };
        let mut omega = wanted;
        let mut next = Ok(RodConfig::new(target_next, phi + wanted * dt));
        if !free_step(wanted) {
            match self.comply(config, v, dt, target_next, wanted) {
                Ok((w, kind)) => {
                    why = format!("{why}; the wanted motion would make the rod collide: compliant {}", kind.name());
                    if motion != MotionKind::NoDeterminable {
                        motion = kind;
                    }
                    omega = w;
                    next = Ok(RodConfig::new(target_next, phi + w * dt));
                }
                Err(reason) => {
                    why = format!("{why}; no free rod angle is reachable: {}", reason.name());
                    next = Err(reason);
                }
            }
        }
        let observer_velocity = v + unit_perp(phi) * (lss * omega);
        let max_speed = max_speed_over_step(v, phi, omega, dt, lss);
        // The speed bound is part of every motion chosen; keep the report honest.
        if next.is_ok() && max_speed > vo * (1.0 + 1e-9) {
            next = Err(EscapeReason::Speed);
        }
        Ok(Decision {
            motion,
            why,
            omega,
            observer_velocity,
            max_speed,
            escape_point,
            next,
        })
    }

    /// The rate toward `goal` in `sense`: maximal within the speed bound over the step,
    /// without overshooting the arc; 0 once the rod is on it.
    fn rotation_rate(&self, config: RodConfig, v: Vec2, dt: f64, sense: Sense, goal: &FreeArc) -> f64 {
        if goal.contains(config.phi) {
            return 0.0;
        }
        let kin = &self.problem.kinematics;
        let remaining = goal.as_safe_arc().delta_from(config.phi, sense);
        let w = step_rate(v, config.phi, sense, dt, kin.vo(), kin.lss(), self.settings.speed_margin);
        sense.sign() * w.min(remaining / dt)
    }

    /// Compliant motion: the free angle at the next target position closest to the wanted
    /// one, reachable within the speed bound and along a free sweep.
    fn comply(
        &self,
        config: RodConfig,
        v: Vec2,
        dt: f64,
        target_next: Vec2,
        wanted: f64,
    ) -> std::result::Result<(f64, MotionKind), EscapeReason> {
        let env = self.env();
        let kin = &self.problem.kinematics;
        let (vo, lss) = (kin.vo(), kin.lss());
        let arcs = env.free_arcs(target_next);
        if arcs.location() == PointLocation::Forbidden || arcs.is_empty() {
            return Err(EscapeReason::Distance);
        }
        let phi = config.phi;
        let m = self.settings.speed_margin;
        let lo = phi - step_rate(v, phi, Sense::Negative, dt, vo, lss, m) * dt;
        let hi = phi + step_rate(v, phi, Sense::Positive, dt, vo, lss, m) * dt;
        let want = phi + wanted * dt;
        // Candidates: the wanted angle clamped into each arc (unwrapped near φ) ∩ [lo, hi].
        let mut candidates: Vec<(f64, Option<Contact>)> = Vec::new();
        let mut reachable_any = false;
        for a in arcs.arcs() {
            for k in [-1.0, 0.0, 1.0] {
                let shift = unwrap_near(a.start(), phi - PI) + k * TAU - a.start();
                let (s, e) = (a.start() + shift, a.end() + shift);
                let (s2, e2) = (s.max(lo), e.min(hi));
                if s2 > e2 {
                    continue;
                }
                reachable_any = true;
                let c = want.clamp(s2, e2);
                let tol = self.settings.contact_tolerance;
                let contact = if (c - s).abs() <= tol {
                    a.start_contact()
                } else if (c - e).abs() <= tol {
                    a.end_contact()
                } else {
                    None
                };
                candidates.push((c, contact));
            }
        }
        candidates.sort_by(|x, y| (x.0 - want).abs().total_cmp(&(y.0 - want).abs()));
        for (c, contact) in &candidates {
            let to = RodConfig::new(target_next, *c);
            if env.sweep(config, to) == SweepOutcome::Free {
                let kind = match contact {
                    Some(Contact::Edge { .. }) => MotionKind::SlideEdge,
                    _ => MotionKind::PivotVertex,
                };
                return Ok(((c - phi) / dt, kind));
            }
        }
        if !reachable_any {
            return Err(EscapeReason::Speed);
        }
        // Something cuts the rod or the observer runs into an obstacle.
        let observer = target_next + unit(want) * lss;
        Err(if env.locate(observer) == PointLocation::Forbidden {
            EscapeReason::Collision
        } else {
            EscapeReason::Occluded
        })
    }
}

/// `a` shifted by a multiple of 2π into [reference, reference + 2π).
fn unwrap_near(a: f64, reference: f64) -> f64 {
    reference + (a - reference).rem_euclid(TAU)
}

/// The maximum over ψ ∈ [min(a, b), max(a, b)] of cos(ψ − c).
fn max_cos_on(a: f64, b: f64, c: f64) -> f64 {
    let (lo, hi) = if a <= b { (a, b) } else { (b, a) };
    // The peak ψ = c + 2πk inside the interval?
    let k = ((lo - c) / TAU).ceil();
    if c + k * TAU <= hi {
        return 1.0;
    }
    (lo - c).cos().max((hi - c).cos())
}

/// The largest observer speed over a step of length `dt` at constant rod rate `omega` from
/// rod angle `phi`, the target moving at `v`:
/// max over ψ of √(|v|² + Lss²ω² + 2 Lss ω v·u⊥(ψ)), with v·u⊥(ψ) = |v| cos(ψ − c).
pub fn max_speed_over_step(v: Vec2, phi: f64, omega: f64, dt: f64, lss: f64) -> f64 {
    let sv = v.norm();
    if omega == 0.0 || sv == 0.0 {
        return (v + unit_perp(phi) * (lss * omega)).norm();
    }
    // v·u⊥(ψ) = −vx sin ψ + vy cos ψ = |v| cos(ψ − c), c = atan2(−vx, vy).
    let c = (-v.x).atan2(v.y);
    let s = omega.signum();
    let cmax = if s > 0.0 {
        max_cos_on(phi, phi + omega * dt, c)
    } else {
        max_cos_on(phi, phi + omega * dt, c + PI)
    };
    let b = sv * cmax; // max of s·v·u⊥
    let lw = lss * omega.abs();
    (sv * sv + lw * lw + 2.0 * lw * b).max(0.0).sqrt()
}

/// The largest rate |ω| in `sense` that keeps the observer's speed ≤ Vo·(1 − margin) for the
/// whole step: the fixed point of |ω| = (√(b² + Vo² − |v|²) − b)/Lss, b the maximum of
/// s·v·u⊥ over the step's angles.
pub fn step_rate(v: Vec2, phi: f64, sense: Sense, dt: f64, vo: f64, lss: f64, margin: f64) -> f64 {
    let vmax = vo * (1.0 - margin);
    let sv = v.norm();
    let c2 = (vmax * vmax - sv * sv).max(0.0);
    let s = sense.sign();
    let rate = |b: f64| ((b * b + c2).sqrt() - b) / lss;
    let mut w = rate(s * v.dot(&unit_perp(phi)));
    for _ in 0..8 {
        let c = (-v.x).atan2(v.y) + if s > 0.0 { 0.0 } else { PI };
        let b = sv * max_cos_on(phi, phi + s * w * dt, c);
        let next = rate(b);
        if (next - w).abs() <= 1e-15 * w {
            w = next;
            break;
        }
        w = next;
    }
    // Guard the last rounding: shrink until the exact maximum is within the bound.
    while w > 0.0 && max_speed_over_step(v, phi, s * w, dt, lss) > vmax {
        w *= 1.0 - 1e-12;
    }
    w
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_speed_bound_holds_throughout_the_step() {
        // Dense sampling of the speed within the step (independent of the closed form).
        let (vo, lss) = (2.0, 1.3);
        for k in 0..50 {
            let v = Vec2::new((k as f64 * 0.7).cos(), (k as f64 * 1.3).sin()) * 1.5;
            let phi = k as f64 * 0.37;
            for sense in [Sense::Positive, Sense::Negative] {
                for dt in [1e-3, 0.05, 0.4] {
                    let w = step_rate(v, phi, sense, dt, vo, lss, 1e-12);
                    let omega = sense.sign() * w;
                    let mut worst: f64 = 0.0;
                    for i in 0..=2000 {
                        let psi = phi + omega * dt * i as f64 / 2000.0;
                        worst = worst.max((v + unit_perp(psi) * (lss * omega)).norm());
                    }
                    assert!(worst <= vo * (1.0 + 1e-12), "k {k} {sense} dt {dt}: {worst}");
                    assert!((max_speed_over_step(v, phi, omega, dt, lss) - worst).abs() < 1e-6);
                    // Nearly saturated for small steps.
                    if dt == 1e-3 {
                        assert!(worst > vo * 0.999, "k {k}: {worst}");
                    }
                }
            }
        }
    }

    #[test]
    fn instantaneous_rate_matches_the_closed_form() {
        // For dt → 0 the step rate is the engine's maximal rate.
        let k = crate::bounds::Kinematics::new(0.75, 1.0, 2.0).unwrap();
        for i in 0..36 {
            let theta = i as f64 * 10f64.to_radians();
            // Target heading h = π/2 (along +y): θ = φ.
            let v = Vec2::new(0.0, 0.75);
            for sense in [Sense::Positive, Sense::Negative] {
                let w = step_rate(v, theta, sense, 1e-12, 1.0, 2.0, 0.0);
                let exact = k.max_rate(theta, sense);
                assert!((w - exact).abs() < 1e-9 * exact, "{i} {sense}: {w} vs {exact}");
            }
        }
    }
}
