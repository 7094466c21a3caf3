//! Escape-distance evaluations and sweeps: for each (Vt, Vo, Lss, θ₀, θ₁) the paper's
//! bound, the exact straight-line minimum and the SOCP bracket, computed in parallel.
//!
//! Rows carry θ₀ and θ₁ in degrees, as the user gave them, because they are printed; the
//! computations convert to radians.
//!
//! ```
//! use vigil::socp::SocpSettings;
//! use vigil::table::{evaluate, RowInput};
//! let input = RowInput { vt: 0.5, vo: 1.0, lss: 1.0, theta0_deg: 0.0, theta1_deg: 300.0 };
//! let e = evaluate(&input, &SocpSettings { headings: 64, ..SocpSettings::default() })?;
//! let row = e.row();
//! // 300° the paper's way, or 60° the other way: the exact distance is much shorter.
//! assert_eq!(row.exact_sense, vigil::bounds::Sense::Negative);
//! assert!(row.tightening < 0.5);
//! assert!(row.socp_lower_distance <= row.exact_distance && row.exact_distance <= row.socp_upper_distance);
//! # Ok::<(), vigil::Error>(())
//! ```

use indicatif::ProgressBar;
use rayon::prelude::*;
use serde::Serialize;

use crate::bounds::{Goal, Kinematics, Rotation, Sense};
use crate::error::{Error, Result};
use crate::socp::{self, Bracket, SocpOutcome, SocpSettings};

/// The largest sweep accepted, in rows.
pub const MAX_ROWS: usize = 1_000_000;

/// One requirement: speeds, rod length and the rotation from θ₀ to θ₁ (degrees).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RowInput {
    /// Target speed Vt.
    pub vt: f64,
    /// Observer speed Vo.
    pub vo: f64,
    /// Rod length Lss.
    pub lss: f64,
    /// Start relative angle θ₀ in degrees.
    pub theta0_deg: f64,
    /// Final relative angle θ₁ in degrees.
    pub theta1_deg: f64,
}

/// Everything vigil knows about one requirement.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// The input.
    pub input: RowInput,
    /// The seed's bound (positive sense).
    pub paper: Rotation,
    /// The exact straight-line minimum over both senses.
    pub exact: Rotation,
    /// The SOCP bracket, solved in the exact minimum's sense.
    pub socp: Bracket,
}

/// One line of an escape-distance table (the CSV columns, in order).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Row {
    /// Target speed.
    pub vt: f64,
    /// Observer speed.
    pub vo: f64,
    /// Rod length.
    pub lss: f64,
    /// θ₀ in degrees.
    pub theta0_deg: f64,
    /// θ₁ in degrees.
    pub theta1_deg: f64,
    /// The paper's escape distance L.
    pub paper_distance: f64,
    /// The exact straight-line escape distance.
    pub exact_distance: f64,
    /// Sense of the exact minimum.
    pub exact_sense: Sense,
    /// Certified SOCP lower bound on the escape distance.
    pub socp_lower_distance: f64,
    /// SOCP upper bound (a verified strategy).
    pub socp_upper_distance: f64,
    /// exact / paper (1 when both are 0: no rotation is needed).
    pub tightening: f64,
}

impl Evaluation {
    /// The table row of this evaluation.
    pub fn row(&self) -> Row {
        let i = self.input;
        Row {
            vt: i.vt,
            vo: i.vo,
            lss: i.lss,
            theta0_deg: i.theta0_deg,
            theta1_deg: i.theta1_deg,
            paper_distance: self.paper.distance,
            exact_distance: self.exact.distance,
            exact_sense: self.exact.sense,
            socp_lower_distance: self.socp.lower.distance,
            socp_upper_distance: self.socp.upper.distance,
            tightening: tightening(self.exact.distance, self.paper.distance),
        }
    }
}

/// exact / paper, with 0/0 (no rotation needed) read as 1.
pub fn tightening(exact: f64, paper: f64) -> f64 {
    if paper == 0.0 {
        1.0
    } else {
        exact / paper
    }
}

/// Evaluates one requirement: closed forms and the SOCP bracket in the exact minimum's
/// sense, with the target running straight in free space.
///
/// # Errors
/// [`Error::InvalidParameter`] for bad speeds, rod length, angles or settings;
/// [`Error::Solver`] or [`Error::Verification`] from the SOCP layer.
pub fn evaluate(input: &RowInput, settings: &SocpSettings) -> Result<Evaluation> {
    let k = Kinematics::new(input.vt, input.vo, input.lss)?;
    let t0 = crate::error::require_finite("theta0-deg", input.theta0_deg)?.to_radians();
    let t1 = crate::error::require_finite("theta1-deg", input.theta1_deg)?.to_radians();
    let paper = k.paper(t0, t1);
    let exact = k.exact(t0, Goal::Angle(t1));
    let socp = match socp::free_space(&k, t0, Goal::Angle(t1), exact.sense.into(), settings)? {
        SocpOutcome::Bracket(b) => b,
        other => {
            return Err(Error::Verification(format!(
                "free-space SOCP gave no bracket ({other:?}): the relaxation of an unconstrained rotation cannot be infeasible"
            )))
        }
    };
    Ok(Evaluation {
        input: *input,
        paper,
        exact,
        socp,
    })
}

/// Evaluates every input in parallel (rayon), keeping the input order. `progress`, when
/// given, is advanced once per row.
///
/// # Errors
/// The first error of any row (in input order), or [`Error::InvalidParameter`] naming
/// `rows` for more than [`MAX_ROWS`] inputs.
pub fn compute(
    inputs: &[RowInput],
    settings: &SocpSettings,
    progress: Option<&ProgressBar>,
) -> Result<Vec<Row>> {
    if inputs.len() > MAX_ROWS {
        return Err(Error::invalid(
            "rows",
            format!("must not exceed {MAX_ROWS} (narrow the sweep)"),
            inputs.len(),
        ));
    }
    settings.validate()?;
    inputs
        .par_iter()
        .map(|input| {
            let row = evaluate(input, settings).map(|e| e.row());
            if let Some(p) = progress {
                p.inc(1);
            }
            row
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_keep_order_and_agree_with_evaluate() {
        let settings = SocpSettings {
            headings: 32,
            ..SocpSettings::default()
        };
        let inputs: Vec<RowInput> = (0..12)
            .map(|i| RowInput {
                vt: 0.5,
                vo: 1.0,
                lss: 1.0,
                theta0_deg: 0.0,
                theta1_deg: 30.0 * i as f64,
            })
            .collect();
        let rows = compute(&inputs, &settings, None).unwrap();
        for (r, i) in rows.iter().zip(&inputs) {
            assert_eq!(r.theta1_deg, i.theta1_deg);
            assert_eq!(*r, evaluate(i, &settings).unwrap().row());
        }
        // θ₁ = θ₀: nothing to do, tightening 1.
        assert_eq!(rows[0].paper_distance, 0.0);
        assert_eq!(rows[0].tightening, 1.0);
    }
}
