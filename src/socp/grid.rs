//! The discretisation of one sense of rotation: the node headings φᵢ = φ_start ± i·Δφ and
//! their time windows, shared by the lower and the upper programme.

use super::{RotationProblem, SocpSettings, TimeWindow};
use crate::error::{Error, Parameter, Result};
use crate::plane::Sense;

/// The discretisation of one sense.
pub(super) struct Grid {
    pub(super) sense: Sense,
    /// Number of steps (0 when no rotation is needed).
    pub(super) n: usize,
    /// The step Δφ = Δ/N (radians, positive).
    pub(super) dphi: f64,
    /// The node headings φ₀…φ_N (absolute rod angles).
    pub(super) phis: Vec<f64>,
    /// The time window of each node.
    pub(super) windows: Vec<TimeWindow>,
    /// Straight path and no windows: the programmes separate by step (lower: one variable
    /// Δτᵢ per step; upper: one slowness per node), which keeps Clarabel's KKT systems
    /// block-diagonal.
    pub(super) free: bool,
}

/// The grid of `problem` in `sense` with the settings' N (no steps when the goal is
/// already reached).
///
/// # Errors
/// [`Error::InvalidParameter`] naming the time window when one is NaN.
pub(super) fn grid(
    problem: &RotationProblem,
    sense: Sense,
    settings: &SocpSettings,
) -> Result<Grid> {
    let delta = problem.goal.delta_from(problem.phi_start, sense);
    let n = if delta == 0.0 { 0 } else { settings.headings };
    let dphi = if n == 0 { 0.0 } else { delta / n as f64 };
    let phis: Vec<f64> = (0..=n)
        .map(|i| problem.phi_start + sense.sign() * dphi * i as f64)
        .collect();
    let windows = match problem.windows {
        None => vec![TimeWindow::ALWAYS; n + 1],
        Some(f) => {
            let w: Vec<TimeWindow> = phis.iter().map(|&p| f(p)).collect();
            if let Some(bad) = w.iter().find(|w| w.earliest.is_nan() || w.latest.is_nan()) {
                return Err(Error::invalid(
                    Parameter::TimeWindow,
                    "must not be NaN",
                    format!("{bad:?}"),
                ));
            }
            w
        }
    };
    let free = problem.path.is_straight() && windows.iter().all(|w| *w == TimeWindow::ALWAYS);
    Ok(Grid {
        sense,
        n,
        dphi,
        phis,
        windows,
        free,
    })
}
