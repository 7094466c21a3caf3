//! The bracket on L* of a free-space requirement, as `vigil table` prints it: the largest
//! distance from which vigil can show that a target wins, and the smallest distance from
//! which vigil can guarantee that the observer does, against every target path.
//!
//! * **Lower**: max(straight, antagonistic). The straight-line exact distance (a target
//!   running straight wins from any nearer start) and the [`antagonistic`] bound (a path
//!   that beats even the observer that knows it in advance), seeded with the fixed-sense
//!   optimal paths of both senses; and, where these leave a relative width above
//!   [`BracketSettings::reactive_above`], the [`reactive`](super::reactive) bound of a
//!   target that reads the rod angle and, where one reading leaves the width above
//!   [`ReactiveSettings::again_above`], reads it again ([`ReactiveSettings::reactions`]).
//! * **Upper**: min over the two senses of the exact [`fixed_sense`](super::fixed_sense)
//!   distance: the seed's maximal-rate observer, turning the better way, guarantees it
//!   against every target path.
//!
//! The fixed-sense tables depend on the speed ratio only (distances scale with Lss), so a
//! [`BracketTable`] is built once per ratio and reused for every row of a sweep.

use std::f64::consts::TAU;
use std::sync::OnceLock;

use serde::Serialize;

use super::antagonistic::{antagonistic_seeded, Antagonistic, AntagonisticSettings, Seed};
use super::fixed_sense::{FixedSenseSettings, FixedSenseSolver};
use super::reactive::{Reactive, ReactiveSettings, ReactiveSolver};
use super::switching::{switching, Switching, SwitchingSettings};
use crate::bounds::{Goal, Kinematics};
use crate::error::{require_finite, Parameter, Result};
use crate::plane::{ccw_delta, Sense};

/// Settings of the bracket, with documented defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct BracketSettings {
    /// The fixed-sense tables (default [`FixedSenseSettings::default`]; the seeds of the
    /// lower bound are integrated at full resolution whatever `path_points` says).
    pub fixed_sense: FixedSenseSettings,
    /// The antagonistic search (default [`AntagonisticSettings::default`]).
    pub antagonistic: AntagonisticSettings,
    /// The reactive (two-phase) search (default [`ReactiveSettings::default`]).
    pub reactive: ReactiveSettings,
    /// The reactive search runs only where the open-loop bracket's relative width
    /// (upper − lower)/upper exceeds this (default 9e-4: a tenth below issue 14's goal of
    /// 1e-3, so that a width just under the goal is not read as one above it from the
    /// table's six printed digits; `f64::INFINITY`: never).
    pub reactive_above: f64,
}

impl Default for BracketSettings {
    fn default() -> Self {
        BracketSettings {
            fixed_sense: FixedSenseSettings::default(),
            antagonistic: AntagonisticSettings::default(),
            reactive: ReactiveSettings::default(),
            reactive_above: 9e-4,
        }
    }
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
    /// max(straight-line exact distance, antagonistic bound, reactive bound where run).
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
    reactive: OnceLock<ReactiveSolver>,
    settings: BracketSettings,
}

impl BracketTable {
    /// Tabulates both senses for `kinematics`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) for bad settings.
    pub fn new(kinematics: &Kinematics, settings: &BracketSettings) -> Result<Self> {
        settings.antagonistic.validate()?;
        settings.reactive.validate()?;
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
            reactive: OnceLock::new(),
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
                let open = straight.max(self.antagonistic(theta0, delta)?.lower);
                let width = (upper.distance - open) / upper.distance;
                if width > self.settings.reactive_above {
                    let reactive = self.reactive(theta0, delta, open, upper.distance)?;
                    reactive.map_or(open, |r| r.lower.max(open))
                } else {
                    open
                }
            }
        };
        Ok(LStarBracket { lower, upper })
    }

    /// The reactive (two-phase) bound for start θ₀ and positive-sense rotation Δ, searched
    /// between `floor` (a distance already won) and `ceiling`; `None` when it does not
    /// beat `floor`.
    ///
    /// # Errors
    /// As [`ReactiveSolver::lower`], and [`Error::InvalidParameter`](crate::Error::InvalidParameter)
    /// for bad reactive settings.
    pub fn reactive(
        &self,
        theta0: f64,
        delta: f64,
        floor: f64,
        ceiling: f64,
    ) -> Result<Option<Reactive>> {
        if self.reactive.get().is_none() {
            let solver = ReactiveSolver::new(&self.kinematics, &self.settings.reactive)?;
            // A racing thread may have set it first: the same table either way.
            let _ = self.reactive.set(solver);
        }
        match self.reactive.get() {
            Some(solver) => solver.lower(theta0, delta, 0.0, floor, ceiling),
            None => Ok(None),
        }
    }

    /// The sense-switching observer's guaranteed distance for start θ₀ and positive-sense
    /// rotation Δ ∈ (0, 2π) (module `switching`): at most the smaller fixed-sense distance
    /// (times 1 + its slack), safe against every target path.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) for bad settings, a
    /// non-finite θ₀ or Δ outside (0, 2π).
    pub fn switching(
        &self,
        theta0: f64,
        delta: f64,
        settings: &SwitchingSettings,
    ) -> Result<Switching> {
        settings.validate()?;
        require_finite(Parameter::Theta0Deg, theta0)?;
        if !(delta > 0.0 && delta < TAU) {
            return Err(crate::Error::invalid(
                Parameter::Rotation,
                "must lie strictly between 0 and 360 degrees",
                delta.to_degrees(),
            ));
        }
        Ok(switching(
            &self.positive,
            &self.negative,
            theta0,
            delta,
            settings,
        ))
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::game::fixed_sense_with;
    use crate::path::TargetPath;
    use crate::plane::Vec2;
    use crate::socp::{self, RotationProblem, SenseChoice, SocpOutcome, SocpSettings};
    use std::f64::consts::PI;

    /// Coarse search settings: the tests check orderings and certificates, not tightness.
    fn coarse() -> BracketSettings {
        BracketSettings {
            antagonistic: AntagonisticSettings {
                stages: 4,
                rounds: 3,
                bisection: 24,
                ..AntagonisticSettings::default()
            },
            // The reactive bound has its own tests (game::reactive, game::tests).
            reactive_above: f64::INFINITY,
            ..BracketSettings::default()
        }
    }

    /// Over a grid of Vt/Vo, θ₀, θ₁: straight ≤ lower ≤ upper, and the upper end is the
    /// smaller of the two senses' fixed-sense distances, the positive one equal to
    /// [`fixed_sense_with`] and the negative one to its mirror image.
    #[test]
    fn straight_below_lower_below_upper_on_a_grid() {
        let s = coarse();
        for ratio in [0.25, 0.6, 0.9] {
            let k = Kinematics::new(ratio, 1.0, 1.0).unwrap();
            let table = BracketTable::new(&k, &s).unwrap();
            for t0 in [-120.0, 0.0, 90.0, 170.0] {
                for t1 in [t0 + 40.0, t0 + 135.0, t0 + 200.0, t0 + 330.0] {
                    let (a, b): (f64, f64) = (f64::to_radians(t0), f64::to_radians(t1));
                    let bracket = table.bracket(a, b).unwrap();
                    let straight = k.exact(a, Goal::Angle(b)).distance;
                    let at = format!("{ratio} {t0} {t1}: {bracket:?}, straight {straight}");
                    assert!(bracket.lower >= straight, "{at}");
                    assert!(bracket.lower <= bracket.upper.distance, "{at}");
                    let delta = ccw_delta(a, b);
                    let pos = fixed_sense_with(&k, a, delta, &s.fixed_sense).unwrap();
                    let neg = fixed_sense_with(&k, PI - a, TAU - delta, &s.fixed_sense).unwrap();
                    let (want, sense) = if neg.distance < pos.distance {
                        (neg.distance, Sense::Negative)
                    } else {
                        (pos.distance, Sense::Positive)
                    };
                    assert!((bracket.upper.distance - want).abs() <= 1e-9, "{at}");
                    assert_eq!(bracket.upper.sense, sense, "{at}");
                }
            }
        }
    }

    /// The two cases where the old SOCP-certified bound fell below the straight
    /// line: the straight candidate's time is exact, so the bound is at least the straight
    /// distance.
    #[test]
    fn antagonistic_never_below_the_straight_line() {
        for (vt, vo, lss, t0, t1) in [(0.75, 1.0, 1.0, 90.0, 270.0), (1.0, 2.5, 0.7, -30.0, 150.0)]
        {
            let k = Kinematics::new(vt, vo, lss).unwrap();
            let (a, b): (f64, f64) = (f64::to_radians(t0), f64::to_radians(t1));
            let table = BracketTable::new(&k, &coarse()).unwrap();
            let anta = table.antagonistic(a, ccw_delta(a, b)).unwrap();
            let straight = k.exact(a, Goal::Angle(b)).distance;
            assert!(anta.lower >= straight, "{} < {straight}", anta.lower);
        }
    }

    /// Independently of the search: the returned worst path, run at full speed and solved
    /// by the engine's SOCP (both senses) at a fine N, still beats the observer that knows
    /// it — the certified lower bound on the rotation time exceeds the arrival time.
    #[test]
    fn worst_path_still_wins_in_the_socp_at_fine_n() {
        for (ratio, t0, d) in [(0.5, 0.0, 90.0), (0.75, -85.0, 170.0), (0.9, 60.0, 120.0)] {
            let k = Kinematics::new(ratio, 1.0, 1.0).unwrap();
            let (t0, d): (f64, f64) = (f64::to_radians(t0), f64::to_radians(d));
            let table = BracketTable::new(&k, &coarse()).unwrap();
            let anta = table.antagonistic(t0, d).unwrap();
            if anta.path.len() == 2 {
                // The straight run: its distance is the closed form's, no SOCP needed.
                let straight = k.exact(t0, Goal::Angle(t0 + d)).distance;
                assert!((anta.lower - straight).abs() <= 1e-12 * straight);
                continue;
            }
            let pts: Vec<Vec2> = anta.path.iter().map(|p| Vec2::new(p[0], p[1])).collect();
            let length: f64 = pts.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
            let end = pts[pts.len() - 1];
            assert!((end.x.abs() + (end.y - anta.lower).abs()) < 1e-9 * anta.lower);
            let problem = RotationProblem {
                kinematics: k,
                path: TargetPath::polyline(&pts, k.vt()).unwrap(),
                phi_start: t0,
                goal: Goal::Angle(t0 + d),
                sense: SenseChoice::Fastest,
                windows: None,
            };
            let fine = SocpSettings {
                headings: 2048,
                ..SocpSettings::default()
            };
            let arrival = length / k.vt();
            let lower = match socp::solve_with(&problem, &fine).unwrap() {
                SocpOutcome::Bracket(b) => b.lower.time,
                SocpOutcome::Undetermined { lower, .. } => lower.time,
                SocpOutcome::Escapes { .. } => f64::INFINITY,
            };
            assert!(
                lower > arrival,
                "{ratio}: SOCP {lower} vs arrival {arrival}"
            );
        }
    }
}
