//! The nonholonomic (differential-drive) observer of seeds 001/002: the system model, the
//! lower bounds α and β on its speed limits, the admissible wheel–rod angles, the strategy
//! u2 = u3 and the corner condition under which the target wins.
//!
//! # The model ([Seed-nonholonomic-2] §III, docs/design.md §6)
//!
//! The observer O = (x_O, y_O) is a differential drive with wheel heading θ_w. Its controls
//! are the linear speed u1 = w_r + w_l and the turn rate u2 = w_r − w_l (|u1| ≤ u1*,
//! |u2| ≤ u2*, the seed's independent bounds); the rod angle φ is the third coordinate,
//! with rate u3 (equation 1):
//!
//! ```text
//! (ẋ_O, ẏ_O, θ̇_w, φ̇) = (cos θ_w, sin θ_w, 0, 0)·u1 + (0, 0, 1, 0)·u2 + (0, 0, 0, 1)·u3.
//! ```
//!
//! vigil's rod convention (docs/design.md §1) is the seed's equation 11: **O = T + l·u(φ)**, the
//! rod points from the target to the observer. (The seed's section III, equation 2, points
//! it the other way, T = O + l·u(φ_seed), so φ_seed = φ + π.) Differentiating,
//! Ṫ = u1·u(θ_w) − l·u3·u⊥(φ), i.e. Ṫ = A·(u1, u3) with
//!
//! ```text
//! A = [ cos θ_w    l sin φ ]        det A = −l cos(θ_w − φ)  (= l cos(θ_w − φ_seed)),
//!     [ sin θ_w   −l cos φ ]
//! ```
//!
//! which is the seed's equation 4 after φ_seed = φ + π. The observer keeps the distance only
//! while det A ≠ 0: never with its wheels perpendicular to the rod. Writing the relative angle
//! δ = θ_w − φ, projecting O's velocity on u(φ) gives equation 15,
//!
//! ```text
//! u1 = (cos φ·ẋ_T + sin φ·ẏ_T) / cos δ,        l·u3 = u1 sin δ − Ṫ·u⊥(φ).
//! ```
//!
//! # The bounds (equations 6–9)
//!
//! |Ṫ|² = (u1, u3) AᵀA (u1, u3)ᵀ = u1² − 2 l u1 u3 sin δ + l² u3² (equation 7 with the sign of
//! the cross term flipped by φ_seed = φ + π), so the controls needed against every target
//! velocity |Ṫ| ≤ Vt fill the ellipse E(δ) = {(u1, u3) : ‖A (u1, u3)‖ ≤ Vt}. Its projections on
//! the axes are
//!
//! ```text
//! α = Vt / |cos δ| ≤ u1*,      β = Vt / (l |cos δ|) ≤ u2*   (under u2 = u3),
//! ```
//!
//! the seed's (8) and (9) for Vt = 1. [`ControlEllipse`] computes the same two numbers from
//! the ellipse's axes (a symmetric eigen-decomposition with faer) and as SOCPs (Clarabel,
//! through [`crate::socp::ellipse_support`]); the tests hold the three routes together.
//!
//! Under u2 = u3 the relative angle δ never changes, and with u1 from (15) the required
//! controls are u1 = Vt cos ψ / cos δ and u3 = Vt sin(δ − ψ)/(l cos δ) for a target velocity
//! Vt·(cos ψ, sin ψ) in the rod's frame, so |u1| ≤ α and |u3| ≤ β for ever: Proposition I.
//! [`crate::simulation::diffdrive::simulate`] runs it against random and antagonistic
//! targets.
//!
//! ```
//! use vigil::nonholonomic::{DiffDrive, Limits, Admissible};
//! let drive = DiffDrive::new(1.0, 2.0)?;           // Vt = 1, l = 2
//! let b = drive.bounds(30f64.to_radians())?;
//! assert!((b.alpha - 1.0 / 30f64.to_radians().cos()).abs() < 1e-15);
//! assert!((b.beta - b.alpha / 2.0).abs() < 1e-15);
//! // Wheels perpendicular to the rod: no finite speed suffices, and vigil says so.
//! assert!(drive.bounds(90f64.to_radians()).is_err());
//! // Given the limits, the admissible relative angles are two intervals around 0° and 180°.
//! let Admissible::Intervals { half_width, .. } = drive.admissible(&Limits::new(2.0, 1.0)?)
//! else { unreachable!() };
//! assert!((half_width.to_degrees() - 60.0).abs() < 1e-9);
//! # Ok::<(), vigil::Error>(())
//! ```

mod corner;
mod ellipse;

use std::f64::consts::PI;

use nalgebra::Matrix2;
use serde::Serialize;

use crate::error::{require_finite, require_magnitude, Error, Parameter, Result};
use crate::plane::wrap_pi;
use crate::plane::{unit, unit_perp, Vec2};

pub use corner::{
    decide, gamma, least_final_gamma, Corner, CornerAngles, CornerDecision, UndecidedReason,
};
pub use ellipse::{ControlEllipse, CrossCheck, EllipseAxis};

/// How close to ±90° the relative angle may come before the bounds are refused.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoundSettings {
    /// The smallest |cos δ| accepted (default 1e-6, about 0.000057° from ±90°). Closer to
    /// the perpendicular, α and β exceed 10⁶·Vt and the rounding of δ itself dominates their
    /// value; at the perpendicular they are infinite.
    pub min_cos: f64,
}

impl Default for BoundSettings {
    fn default() -> Self {
        BoundSettings { min_cos: 1e-6 }
    }
}

/// The seed's lower bounds on the observer's speed limits at one relative angle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SpeedBounds {
    /// Relative angle δ = θ_w − φ (radians, wrapped to (−π, π]).
    pub relative: f64,
    /// α = Vt/|cos δ|: the linear speed u1* must be at least this (equation 8).
    pub alpha: f64,
    /// β = Vt/(l|cos δ|): the turn rate u2* must be at least this under u2 = u3 (equation 9).
    pub beta: f64,
}

/// The observer's control limits: |u1| ≤ u1*, |u2| ≤ u2* (the seed's box, section III).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Limits {
    /// u1*, the largest linear speed (length per time).
    pub u1_max: f64,
    /// u2*, the largest turn rate (radians per time).
    pub u2_max: f64,
}

impl Limits {
    /// Checked limits.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `u1max` or `u2max` when a limit is not a positive
    /// finite number within [`MAGNITUDES`](crate::error::MAGNITUDES).
    pub fn new(u1_max: f64, u2_max: f64) -> Result<Self> {
        Ok(Limits {
            u1_max: require_magnitude(Parameter::U1Max, u1_max)?,
            u2_max: require_magnitude(Parameter::U2Max, u2_max)?,
        })
    }
}

/// A closed interval of relative angles, `start ≤ end` (radians, not wrapped).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AngleInterval {
    /// Lower end.
    pub start: f64,
    /// Upper end.
    pub end: f64,
}

impl AngleInterval {
    /// True when `a` (mod 2π) lies in the interval, with `slack` radians at both ends.
    pub fn contains(&self, a: f64, slack: f64) -> bool {
        let mid = 0.5 * (self.start + self.end);
        wrap_pi(a - mid).abs() <= 0.5 * (self.end - self.start) + slack
    }
}

/// Which limit decides the admissible intervals.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Binding {
    /// u1* (Vt/u1* > Vt/(l·u2*)).
    LinearSpeed,
    /// u2* (Vt/(l·u2*) > Vt/u1*).
    TurnRate,
    /// Both equally (u1* = l·u2*).
    Both,
}

/// The relative angles δ = θ_w − φ at which both (8) and (9) hold for given limits.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum Admissible {
    /// |cos δ| ≥ c = max(Vt/u1*, Vt/(l u2*)): two disjoint intervals of width 2·arccos c
    /// (the seed's figure 7), one around 0 (wheels pointing along the rod, away from the
    /// target) and one around π (towards it). They touch only when c = 0, which finite limits
    /// never give, and shrink to two points when c = 1.
    Intervals {
        /// arccos c, the half-width of each interval.
        half_width: f64,
        /// Which limit sets c.
        binding: Binding,
        /// [−w, w] and [π − w, π + w].
        intervals: [AngleInterval; 2],
    },
    /// c > 1: no wheel orientation satisfies both bounds; at least u1* ≥ Vt and u2* ≥ Vt/l
    /// are needed (the bounds at δ = 0).
    Empty {
        /// The smallest u1* with any admissible angle (Vt).
        min_u1: f64,
        /// The smallest u2* with any admissible angle (Vt/l).
        min_u2: f64,
    },
}

/// The differential-drive observer against a target of speed at most Vt, at rod length l.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DiffDrive {
    vt: f64,
    lss: f64,
}

/// Differential-drive controls: linear speed u1, turn rate u2 and rod rate u3.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Controls {
    /// Linear speed u1 (along the wheels' heading; negative drives backwards).
    pub u1: f64,
    /// Turn rate of the wheels u2 = θ̇_w.
    pub u2: f64,
    /// Rate of the rod angle u3 = φ̇.
    pub u3: f64,
}

/// The observer's state (x_O, y_O, θ_w, φ) of equation 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// Observer position.
    pub observer: Vec2,
    /// Wheel heading θ_w (absolute, radians).
    pub wheel: f64,
    /// Rod angle φ (absolute, radians; O = T + l·u(φ)).
    pub rod: f64,
}

impl State {
    /// The relative angle δ = θ_w − φ, wrapped to (−π, π].
    pub fn relative(&self) -> f64 {
        wrap_pi(self.wheel - self.rod)
    }

    /// The rate of the state under `controls`: equation 1.
    pub fn rate(&self, controls: &Controls) -> (Vec2, f64, f64) {
        (unit(self.wheel) * controls.u1, controls.u2, controls.u3)
    }
}

impl DiffDrive {
    /// The model for target speed `vt` and rod length `lss`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `vt` or `lss` when it is not a positive finite number
    /// within [`MAGNITUDES`](crate::error::MAGNITUDES).
    pub fn new(vt: f64, lss: f64) -> Result<Self> {
        Ok(DiffDrive {
            vt: require_magnitude(Parameter::Vt, vt)?,
            lss: require_magnitude(Parameter::Lss, lss)?,
        })
    }

    /// Target speed bound Vt.
    pub fn vt(&self) -> f64 {
        self.vt
    }

    /// Rod length l.
    pub fn lss(&self) -> f64 {
        self.lss
    }

    /// The target's position T = O − l·u(φ) (equation 11).
    pub fn target(&self, state: &State) -> Vec2 {
        state.observer - unit(state.rod) * self.lss
    }

    /// The matrix A of equation 4 (in vigil's rod convention): Ṫ = A·(u1, u3).
    pub fn matrix(&self, state: &State) -> Matrix2<f64> {
        let (sw, cw) = state.wheel.sin_cos();
        let (sr, cr) = state.rod.sin_cos();
        Matrix2::new(cw, self.lss * sr, sw, -self.lss * cr)
    }

    /// det A = −l cos(θ_w − φ) (equation 5; l cos(θ_w − φ_seed) in the seed's convention).
    pub fn det(&self, relative: f64) -> f64 {
        -self.lss * relative.cos()
    }

    /// The controls that keep |O − T| = l when the target moves with `target_velocity`:
    /// u1 from equation 15, u3 the resulting rod rate, and u2 = u3 (the seed's strategy).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `relative-deg` when the wheels are within
    /// [`BoundSettings::min_cos`] of perpendicular to the rod (det A ≈ 0: equation 15 is
    /// undetermined).
    pub fn tracking_controls(&self, state: &State, target_velocity: Vec2) -> Result<Controls> {
        let delta = state.relative();
        check_not_perpendicular(delta, &BoundSettings::default())?;
        let u1 = linear_speed(target_velocity, state.rod, delta);
        let u3 = rod_rate(target_velocity, state.rod, delta, u1, self.lss);
        Ok(Controls { u1, u2: u3, u3 })
    }

    /// α and β at relative angle δ, with default [`BoundSettings`].
    ///
    /// # Errors
    /// As [`DiffDrive::bounds_with`].
    pub fn bounds(&self, relative: f64) -> Result<SpeedBounds> {
        self.bounds_with(relative, &BoundSettings::default())
    }

    /// α = Vt/|cos δ| and β = Vt/(l|cos δ|) (equations 8 and 9, scaled by Vt).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `relative-deg` for a non-finite δ or one within
    /// `settings.min_cos` of ±90°, where the bounds are unbounded.
    pub fn bounds_with(&self, relative: f64, settings: &BoundSettings) -> Result<SpeedBounds> {
        require_finite(Parameter::RelativeDeg, relative)?;
        check_not_perpendicular(relative, settings)?;
        let c = relative.cos().abs();
        Ok(SpeedBounds {
            relative: wrap_pi(relative),
            alpha: self.vt / c,
            beta: self.vt / (self.lss * c),
        })
    }

    /// The control ellipse E(δ) of equation 7.
    ///
    /// # Errors
    /// As [`DiffDrive::bounds`]: at the perpendicular the ellipse degenerates to an
    /// unbounded strip.
    pub fn ellipse(&self, relative: f64) -> Result<ControlEllipse> {
        let bounds = self.bounds(relative)?;
        Ok(ControlEllipse::new(*self, bounds))
    }

    /// The relative angles at which `limits` satisfy both (8) and (9) (figure 7).
    pub fn admissible(&self, limits: &Limits) -> Admissible {
        let c1 = self.vt / limits.u1_max;
        let c2 = self.vt / (self.lss * limits.u2_max);
        let c = c1.max(c2);
        if c > 1.0 {
            return Admissible::Empty {
                min_u1: self.vt,
                min_u2: self.vt / self.lss,
            };
        }
        let w = c.acos();
        let binding = if c1 > c2 {
            Binding::LinearSpeed
        } else if c2 > c1 {
            Binding::TurnRate
        } else {
            Binding::Both
        };
        Admissible::Intervals {
            half_width: w,
            binding,
            intervals: [
                AngleInterval { start: -w, end: w },
                AngleInterval {
                    start: PI - w,
                    end: PI + w,
                },
            ],
        }
    }
}

/// Equation 15: u1 = (cos φ·ẋ_T + sin φ·ẏ_T)/cos δ, the linear speed that keeps the distance
/// (±∞ with the wheels exactly perpendicular to the rod, 0 if the target then moves along
/// the rod's normal).
pub(crate) fn linear_speed(target_velocity: Vec2, rod: f64, delta: f64) -> f64 {
    let along = target_velocity.dot(&unit(rod));
    let c = delta.cos();
    if c != 0.0 {
        along / c
    } else if along == 0.0 {
        0.0
    } else {
        along.signum() * f64::INFINITY
    }
}

/// The rod's rate when the observer drives at `u1` with the rod of length `r`:
/// r·φ̇ = u1 sin δ − Ṫ·u⊥(φ) (the normal component of equation 12).
pub(crate) fn rod_rate(target_velocity: Vec2, rod: f64, delta: f64, u1: f64, r: f64) -> f64 {
    (u1 * delta.sin() - target_velocity.dot(&unit_perp(rod))) / r
}

/// `value` when it is a positive finite number, else [`Error::InvalidParameter`] naming `name`.
pub(crate) fn require_positive(name: Parameter, value: f64) -> Result<f64> {
    require_finite(name, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(Error::invalid(name, "must be positive", value))
    }
}

/// Refuses relative angles within `settings.min_cos` of the perpendicular.
pub(crate) fn check_not_perpendicular(relative: f64, settings: &BoundSettings) -> Result<()> {
    if relative.cos().abs() < settings.min_cos {
        return Err(Error::invalid(
            Parameter::RelativeDeg,
            format!(
                "must stay more than {:.2e}° away from ±90°: with the wheels perpendicular to \
                 the rod det A = 0 and no finite speed keeps the distance (α and β are unbounded)",
                (settings.min_cos).asin().to_degrees()
            ),
            format!("{}°", relative.to_degrees()),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::socp::SocpSettings;

    /// Relative angles every 1° (offset by 0.5° to avoid exact multiples), minus a band of
    /// 1° around ±90° where the bounds blow up.
    fn grid() -> impl Iterator<Item = f64> {
        (-180..180)
            .map(|d| (d as f64 + 0.5).to_radians())
            .filter(|d| (d.abs() - PI / 2.0).abs() > 1f64.to_radians())
    }

    /// The matrix A is the Jacobian of T = O − l·u(φ) along equation 1: compare with a
    /// central finite difference of the target's position.
    #[test]
    fn matrix_is_the_jacobian_of_equation_11() {
        let drive = DiffDrive::new(1.0, 1.7).unwrap();
        let s = State {
            observer: Vec2::new(0.3, -1.2),
            wheel: 0.7,
            rod: -2.1,
        };
        let c = Controls {
            u1: 0.8,
            u2: 0.0,
            u3: -0.45,
        };
        let h = 1e-6;
        let step = |sign: f64| {
            let (v, w, r) = s.rate(&c);
            State {
                observer: s.observer + v * sign * h,
                wheel: s.wheel + w * sign * h,
                rod: s.rod + r * sign * h,
            }
        };
        let fd = (drive.target(&step(1.0)) - drive.target(&step(-1.0))) / (2.0 * h);
        let a = drive.matrix(&s) * Vec2::new(c.u1, c.u3);
        assert!((fd - a).norm() < 1e-8, "{fd:?} vs {a:?}");
        assert!((drive.matrix(&s).determinant() - drive.det(s.relative())).abs() < 1e-14);
    }

    /// Equation 15's u1 and the rod rate solve A·(u1, u3) = Ṫ, checked by nalgebra's solve.
    #[test]
    fn tracking_controls_solve_equation_3() {
        let drive = DiffDrive::new(1.3, 0.9).unwrap();
        for k in 0..50 {
            let s = State {
                observer: Vec2::zeros(),
                wheel: 0.37 * k as f64,
                rod: -0.91 * k as f64 + 0.2,
            };
            if s.relative().cos().abs() < 0.05 {
                continue;
            }
            let v = unit(1.3 * k as f64) * (1.3 * (k % 7) as f64 / 6.0);
            let c = drive.tracking_controls(&s, v).unwrap();
            let x = drive.matrix(&s).lu().solve(&v).unwrap();
            assert!((x - Vec2::new(c.u1, c.u3)).norm() < 1e-12 * (1.0 + x.norm()));
            assert_eq!(c.u2, c.u3);
        }
    }

    /// Closed forms against the ellipse's axes (faer) and against the SOCP (Clarabel), over a
    /// grid of relative angles, several rod lengths and target speeds, and rotated frames
    /// (the ellipse depends on δ only, not on θ_w and φ separately).
    #[test]
    fn closed_forms_match_axes_and_socp() {
        let socp = SocpSettings::default();
        let mut worst: f64 = 0.0;
        for (vt, lss) in [(1.0, 1.0), (0.6, 2.5), (2.0, 0.4)] {
            let drive = DiffDrive::new(vt, lss).unwrap();
            for (i, delta) in grid().enumerate() {
                let b = drive.bounds(delta).unwrap();
                let e = drive.ellipse(delta).unwrap();
                let axes = e.axes().unwrap();
                let from_axes = [
                    e.projection_from_axes(&axes, Vec2::new(1.0, 0.0)),
                    e.projection_from_axes(&axes, Vec2::new(0.0, 1.0)),
                ];
                // A frame with the same δ but arbitrary absolute angles.
                let rod = 0.37 * i as f64 - 2.0;
                let state = State {
                    observer: Vec2::zeros(),
                    wheel: rod + delta,
                    rod,
                };
                let a = drive.matrix(&state);
                let by_socp = [
                    crate::socp::ellipse_support(&a, vt, Vec2::new(1.0, 0.0), &socp).unwrap(),
                    crate::socp::ellipse_support(&a, vt, Vec2::new(0.0, 1.0), &socp).unwrap(),
                ];
                for (closed, (ax, sp)) in [b.alpha, b.beta]
                    .into_iter()
                    .zip(from_axes.into_iter().zip(by_socp))
                {
                    let rel_axes = (ax - closed).abs() / closed;
                    let rel_socp = (sp.value - closed).abs() / closed;
                    worst = worst.max(rel_socp);
                    assert!(rel_axes < 1e-12, "δ = {delta}: axes {ax} vs {closed}");
                    assert!(
                        rel_socp < 1e-6,
                        "δ = {delta}: socp {} vs {closed}",
                        sp.value
                    );
                }
                // The SOCP's maximiser is the seed's tangent point, u3 = u1 sin δ / l for α.
                let t = e.tangent_points();
                assert!((by_socp[0].maximiser - t[0]).norm() < 1e-4 * b.alpha);
                assert!((by_socp[1].maximiser - t[1]).norm() < 1e-4 * b.alpha);
            }
        }
        eprintln!("worst relative SOCP error of α, β: {worst:e}");
    }

    #[test]
    fn perpendicular_is_refused_not_infinite() {
        let drive = DiffDrive::new(1.0, 1.0).unwrap();
        for deg in [90.0, -90.0, 270.0, 89.99999] {
            let e = drive.bounds(f64::to_radians(deg)).unwrap_err();
            assert!(e.to_string().contains("perpendicular"), "{e}");
        }
        assert!(drive
            .bounds(f64::to_radians(89.9))
            .unwrap()
            .alpha
            .is_finite());
        assert!(drive.bounds(f64::NAN).is_err());
        assert!(drive.ellipse(PI / 2.0).is_err());
    }

    /// Admissible intervals against brute-force sampling of the bounds.
    #[test]
    fn admissible_intervals_match_sampled_bounds() {
        for (vt, lss, u1, u2) in [
            (1.0, 1.0, 2.0, 1.5),
            (1.0, 2.0, 1.2, 3.0),
            (0.5, 1.0, 0.9, 0.5),
            (1.0, 1.0, 1.0, 1.0),
        ] {
            let drive = DiffDrive::new(vt, lss).unwrap();
            let limits = Limits::new(u1, u2).unwrap();
            let adm = drive.admissible(&limits);
            let Admissible::Intervals { intervals, .. } = adm else {
                panic!("{vt} {lss} {u1} {u2}: expected intervals")
            };
            assert!(intervals[0].end < intervals[1].start || intervals[0].end == 0.0);
            for k in 0..36_000 {
                let d = (k as f64 * 0.01 - 180.0).to_radians();
                let ok = drive
                    .bounds(d)
                    .map(|b| b.alpha <= u1 && b.beta <= u2)
                    .unwrap_or(false);
                let inside = intervals.iter().any(|iv| iv.contains(d, 0.0));
                let near_end = intervals.iter().any(|iv| {
                    wrap_pi(d - iv.start).abs() < 1e-9 || wrap_pi(d - iv.end).abs() < 1e-9
                });
                assert!(ok == inside || near_end, "δ = {}°", d.to_degrees());
            }
        }
        let drive = DiffDrive::new(1.0, 2.0).unwrap();
        assert!(matches!(
            drive.admissible(&Limits::new(0.9, 5.0).unwrap()),
            Admissible::Empty { .. }
        ));
        assert!(matches!(
            drive.admissible(&Limits::new(5.0, 0.4).unwrap()),
            Admissible::Empty { .. }
        ));
        assert!(Limits::new(0.0, 1.0).is_err());
        assert!(Limits::new(1.0, f64::INFINITY).is_err());
    }
}
