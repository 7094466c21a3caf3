//! The antagonistic lower bound among the walls (issue 13, item 5): the target commits to a
//! path of straight stages that stays in free space, the observer knows it in advance; if
//! even that observer cannot bring the rod onto a safe arc of E, free all the way, by the
//! target's arrival, every observer loses (docs/obstacles.md, "Item 5").
//!
//! # Certified per candidate
//! A candidate path (a shape and a scale) is a **win** when it is a legal play — the rod is
//! free at its start, every stage stays in free space, the start lies within `reach` of E
//! on the approach ray — and one of two certified lower bounds on the walled clairvoyant
//! observer's time exceeds the arrival time T:
//!
//! * the free-space clairvoyant time ([`clairvoyant::min_time`], exact): walls only take
//!   options from the observer, so among walls it needs at least as long; kept with the
//!   free-space search's relative margin, as there;
//! * the lower chain with windows along the whole polyline (module `walls`): per stage the
//!   free set of the rod along a straight run, times offset, and steps no shorter than the
//!   observer needs against any velocity the target has then. When the chain admits no
//!   motion in either sense reaching a safe arc by time left −margin·T (the target standing
//!   at E after it arrives), no observer does it by (1 + margin)·T. In free space the chain
//!   is a relaxation of the clairvoyant observer, so it never wins where the free-space time
//!   does not: far from the walls this search is the free-space one.
//!
//! The straight run is a candidate with the distance `straight` given by the caller (the
//! obstacle bracket's certified lower end: every straight start below it loses), so the
//! bound is never below it. The search itself is the free-space one
//! ([`antagonistic`](super::antagonistic): seeds, then coordinate steps on the headings of
//! equal-duration stages, bisection on the scale keeping only verified wins) in the frame
//! where the path's displacement is the approach heading and the rod angle stays the
//! approach's absolute φ.
//!
//! # What holds
//! A win at distance D is a start on the approach ray from which the target beats every
//! observer, so the kernel's L\* on that ray is at least D (to its cell) when D is within the
//! ray the kernel reads. Neither this bound nor the free-space one dominates the other:
//! walls restrict the observer's rod but also the target's paths.

mod search;
mod walls;

use std::f64::consts::FRAC_PI_2;

use serde::Serialize;

use crate::bounds::Kinematics;
use crate::error::{require_finite, Error, Parameter, Result};
use crate::geometry::{Environment, FreeArc};
use crate::obstacle::Scene;
use crate::plane::{Sense, Vec2};

use super::{AntagonisticSettings, Seed};

/// Settings of the search among walls, with documented defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct WallSettings {
    /// The free-space search's settings (stages, rounds, steps, bisection, margin).
    pub search: AntagonisticSettings,
    /// Heading steps N of the lower chain per sense and safe arc (default 64).
    pub headings: usize,
}

impl Default for WallSettings {
    fn default() -> Self {
        WallSettings {
            search: AntagonisticSettings::default(),
            headings: 64,
        }
    }
}

impl WallSettings {
    /// Checks the settings.
    ///
    /// # Errors
    /// As [`AntagonisticSettings::validate`]; [`Error::InvalidParameter`] naming `headings`
    /// for N = 0 or above the SOCPs' maximum.
    pub fn validate(&self) -> Result<()> {
        self.search.validate()?;
        crate::socp::check_headings(self.headings)
    }
}

/// The approach a bound among walls is for, in the input's units.
#[derive(Debug, Clone, Copy)]
pub struct WallApproach<'a> {
    /// The escape point E.
    pub point: Vec2,
    /// The approach heading h (radians): the target starts at E − D·u(h).
    pub heading: f64,
    /// The absolute rod angle φ at the start (radians).
    pub phi: f64,
    /// The safe arcs of E (absolute rod angles).
    pub safe: &'a [FreeArc],
    /// A certified bound for the straight run (every straight start below it loses).
    pub straight: f64,
    /// Farthest start distance considered (the approach ray the kernel reads).
    pub reach: f64,
}

/// The bound among walls and the worst path found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WallAntagonistic {
    /// D from which the worst path found beats every observer among the walls.
    pub lower: f64,
    /// Vertices of that path from the target's start to E (absolute coordinates).
    pub path: Vec<[f64; 2]>,
    /// Candidate shapes evaluated.
    pub candidates: usize,
}

/// Searches legal target paths for the largest start distance on the approach ray from
/// which the target beats the path-knowing observer among the walls of `scene` (module
/// docs), seeded by `seeds` (paths with E on +y, as the free-space search takes them).
///
/// # Errors
/// [`Error::InvalidParameter`] for bad settings, a non-finite approach or a negative reach.
pub fn antagonistic_among_walls(
    scene: &Scene,
    approach: &WallApproach,
    seeds: &[Seed],
    settings: &WallSettings,
) -> Result<WallAntagonistic> {
    settings.validate()?;
    require_finite(Parameter::TargetX, approach.point.x)?;
    require_finite(Parameter::TargetY, approach.point.y)?;
    require_finite(Parameter::ApproachHeading, approach.heading)?;
    require_finite(Parameter::RodAngle, approach.phi)?;
    if approach.reach.is_nan() || approach.reach < 0.0 || approach.straight.is_nan() {
        return Err(Error::invalid(
            Parameter::ApproachMargin,
            "reach must be a non-negative number",
            approach.reach,
        ));
    }
    let kin = scene.kinematics();
    let lss = kin.lss();
    let unit_kin = kin.normalized();
    let goals: Vec<(f64, f64)> = approach
        .safe
        .iter()
        .map(|a| {
            (
                a.as_safe_arc().delta_from(approach.phi, Sense::Positive),
                a.len(),
            )
        })
        .collect();
    let delta = goals.iter().map(|g| g.0).fold(f64::INFINITY, f64::min);
    let straight_path = vec![[0.0, 0.0]];
    if goals.is_empty() || delta == 0.0 {
        return Ok(WallAntagonistic {
            lower: if goals.is_empty() { f64::INFINITY } else { 0.0 },
            path: straight_path,
            candidates: 0,
        });
    }
    let scaled: Vec<Seed> = seeds
        .iter()
        .map(|s| Seed {
            path: s.path,
            distance: s.distance.map(|d| d / lss),
        })
        .collect();
    let search = Search {
        k: &unit_kin,
        env: scene.unit_environment(),
        end: approach.point / lss,
        heading: approach.heading,
        phi: approach.phi,
        theta0: approach.phi + FRAC_PI_2 - approach.heading,
        safe: approach.safe,
        goals,
        delta,
        reach: approach.reach / lss,
        settings,
    };
    let (best, candidates) = search.run(&scaled, approach.straight / lss);
    let path = search
        .path(&best)
        .iter()
        .map(|p| [p.x * lss, p.y * lss])
        .collect();
    Ok(WallAntagonistic {
        lower: best.distance * lss,
        path,
        candidates,
    })
}

/// One approach in unit scale and the search's settings.
struct Search<'a> {
    k: &'a Kinematics,
    env: &'a Environment,
    end: Vec2,
    heading: f64,
    phi: f64,
    theta0: f64,
    safe: &'a [FreeArc],
    /// Per safe arc: the positive-sense rotation from φ to it and its width.
    goals: Vec<(f64, f64)>,
    /// The smallest of those rotations.
    delta: f64,
    reach: f64,
    settings: &'a WallSettings,
}

#[cfg(test)]
mod tests;
