//! The bracket on L* of a free-space requirement, as `vigil table` prints it: the largest
//! distance from which vigil can show that a target wins, and the smallest distance from
//! which vigil can guarantee that the observer does, against every target path.
//!
//! * **Lower**: max(straight, antagonistic). The straight-line exact distance (a target
//!   running straight wins from any nearer start) and the [`antagonistic`] bound (a path
//!   that beats even the observer that knows it in advance), seeded with the fixed-sense
//!   optimal paths of both senses.
//! * **Upper**: min over the two senses of the exact [`fixed_sense`](super::fixed_sense)
//!   distance: the seed's maximal-rate observer, turning the better way, guarantees it
//!   against every target path.
//!
//! The fixed-sense tables depend on the speed ratio only (distances scale with Lss), so a
//! [`BracketTable`] is built once per ratio and reused for every row of a sweep.

use std::f64::consts::TAU;

use serde::Serialize;

use super::antagonistic::{antagonistic_seeded, Antagonistic, AntagonisticSettings, Seed};
use super::fixed_sense::{FixedSenseSettings, FixedSenseSolver};
use crate::bounds::{Goal, Kinematics};
use crate::error::{require_finite, Parameter, Result};
use crate::plane::{ccw_delta, Sense};

/// Settings of the bracket, with documented defaults.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BracketSettings {
    /// The fixed-sense tables (default [`FixedSenseSettings::default`]; the seeds of the
    /// lower bound are integrated at full resolution whatever `path_points` says).
    pub fixed_sense: FixedSenseSettings,
    /// The antagonistic search (default [`AntagonisticSettings::default`]).
    pub antagonistic: AntagonisticSettings,
}

/// The upper end of the bracket: the distance and the sense of the observer that
/// guarantees it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Upper {
    /// The fixed-sense distance in `sense`, the smaller of the two.
    pub distance: f64,
    /// The sense of the maximal-rate observer that guarantees it (ties: positive).
    pub sense: Sense,
}

/// The bracket lower ≤ L* ≤ upper.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LStarBracket {
    /// max(straight-line exact distance, antagonistic bound).
    pub lower: f64,
    /// The verified observer's distance.
    pub upper: Upper,
}

/// The fixed-sense tables of one kinematics in both senses, for many requirements.
#[derive(Debug, Clone)]
pub struct BracketTable {
    kinematics: Kinematics,
    positive: FixedSenseSolver,
    negative: FixedSenseSolver,
    settings: BracketSettings,
}

impl BracketTable {
    /// Tabulates both senses for `kinematics`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) for bad settings.
    pub fn new(kinematics: &Kinematics, settings: &BracketSettings) -> Result<Self> {
        settings.antagonistic.validate()?;
        let fine = FixedSenseSettings {
            path_points: settings.fixed_sense.path_steps + 1,
            ..settings.fixed_sense.clone()
        };
        let (positive, negative) = rayon::join(
            || FixedSenseSolver::new(kinematics, Sense::Positive, &fine),
            || FixedSenseSolver::new(kinematics, Sense::Negative, &fine),
        );
        Ok(BracketTable {
            kinematics: *kinematics,
            positive: positive?,
            negative: negative?,
            settings: settings.clone(),
        })
    }

    /// The kinematics of the table.
    pub fn kinematics(&self) -> &Kinematics {
        &self.kinematics
    }

    /// The upper end for the rotation from θ₀ to θ₁ (radians, relative angles; the
    /// positive sense turns through Δ₊ = θ₁ − θ₀ mod 2π, the negative one through 2π − Δ₊).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) for non-finite angles.
    pub fn upper(&self, theta0: f64, theta1: f64) -> Result<Upper> {
        let Some((delta, _)) = rotations(theta0, theta1)? else {
            return Ok(Upper {
                distance: 0.0,
                sense: Sense::Positive,
            });
        };
        let pos = self.positive.distance(theta0, delta)?;
        let neg = self.negative.distance(theta0, TAU - delta)?;
        Ok(if neg < pos {
            Upper {
                distance: neg,
                sense: Sense::Negative,
            }
        } else {
            Upper {
                distance: pos,
                sense: Sense::Positive,
            }
        })
    }

    /// The whole bracket for the rotation from θ₀ to θ₁, as [`BracketTable::upper`].
    ///
    /// # Errors
    /// As [`BracketTable::upper`].
    pub fn bracket(&self, theta0: f64, theta1: f64) -> Result<LStarBracket> {
        let upper = self.upper(theta0, theta1)?;
        let lower = match rotations(theta0, theta1)? {
            None => 0.0,
            Some((delta, _)) => {
                let straight = self.kinematics.exact(theta0, Goal::Angle(theta1)).distance;
                straight.max(self.antagonistic(theta0, delta)?.lower)
            }
        };
        Ok(LStarBracket { lower, upper })
    }

    /// The antagonistic bound for start θ₀ and positive-sense rotation Δ > 0, seeded with
    /// the fixed-sense optimal paths of both senses.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) for a non-finite θ₀ or
    /// Δ outside (0, 2π).
    pub fn antagonistic(&self, theta0: f64, delta: f64) -> Result<Antagonistic> {
        let (pos, neg) = rayon::join(
            || self.positive.solve(theta0, delta),
            || self.negative.solve(theta0, TAU - delta),
        );
        let (pos, neg) = (pos?, neg?);
        antagonistic_seeded(
            &self.kinematics,
            theta0,
            delta,
            0.0,
            &[Seed::fixed(&pos), Seed::fixed(&neg)],
            &self.settings.antagonistic,
        )
    }
}

/// (Δ₊, Δ₋) of the rotation from θ₀ to θ₁, or `None` when θ₁ ≡ θ₀ (no rotation).
fn rotations(theta0: f64, theta1: f64) -> Result<Option<(f64, f64)>> {
    require_finite(Parameter::Theta0Deg, theta0)?;
    require_finite(Parameter::Theta1Deg, theta1)?;
    let delta = ccw_delta(theta0, theta1);
    Ok((delta > 0.0).then_some((delta, TAU - delta)))
}
