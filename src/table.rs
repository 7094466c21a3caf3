//! Escape-distance evaluations and sweeps: for each (Vt, Vo, Lss, θ₀, θ₁) the paper's
//! bound, the exact straight-line minimum and the SOCP bracket, computed in parallel, and
//! with [`compute_lstar`] the bracket on L* against every target path
//! ([`game::BracketTable`](crate::game::BracketTable)).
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
//! assert_eq!(row.exact_sense, vigil::plane::Sense::Negative);
//! assert!(row.tightening < 0.5);
//! let upper = row.socp_upper_distance.expect("a schedule at 64 headings");
//! let lower = row.socp_lower_distance.expect("a certified bound far from Vt/Vo = 1");
//! assert!(lower <= row.exact_distance && row.exact_distance <= upper);
//! # Ok::<(), vigil::Error>(())
//! ```

use rayon::prelude::*;
use serde::Serialize;

use crate::bounds::{Goal, Kinematics, Rotation};
use crate::error::{Error, Parameter, Result};
use crate::game::{BracketSettings, BracketTable};
use crate::plane::{radians, Sense};
use crate::progress::{Progress, Steps};
use crate::socp::{self, LowerBound, Schedule, SenseChoice, SocpOutcome, SocpSettings};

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

/// The speed ratios Vt/Vo of a sweep that gives neither ratios nor target speeds.
pub const DEFAULT_RATIOS: [f64; 4] = [0.25, 0.5, 0.75, 0.9];

/// The target speeds of a [`Sweep`].
#[derive(Debug, Clone, PartialEq)]
pub enum TargetSpeeds {
    /// Speed ratios Vt/Vo in (0, 1), each used with every observer speed.
    Ratios(Vec<f64>),
    /// Target speeds Vt, each used with every observer speed.
    Speeds(Vec<f64>),
}

/// A sweep of requirements: every combination of its speeds, rod lengths and angles.
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    /// Target speeds, or ratios of the observer speeds.
    pub target: TargetSpeeds,
    /// Observer speeds Vo.
    pub vo: Vec<f64>,
    /// Rod lengths Lss.
    pub lss: Vec<f64>,
    /// Start relative angles θ₀ in degrees.
    pub theta0_deg: Vec<f64>,
    /// Final relative angles θ₁ in degrees.
    pub theta1_deg: Vec<f64>,
}

impl Sweep {
    /// The sweep's requirements in output order: speeds outermost (each target speed or
    /// ratio with each Vo), then Lss, θ₀, θ₁. Every distinct (Vt, Vo, Lss) is validated
    /// here, so that a bad one is reported before any row is computed.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `ratio` for a ratio outside (0, 1), `rows` for
    /// more than [`MAX_ROWS`] requirements, or as [`Kinematics::new`].
    pub fn inputs(&self) -> Result<Vec<RowInput>> {
        let mut speeds: Vec<(f64, f64)> = Vec::new();
        match &self.target {
            TargetSpeeds::Speeds(vts) => {
                for &vt in vts {
                    speeds.extend(self.vo.iter().map(|&vo| (vt, vo)));
                }
            }
            TargetSpeeds::Ratios(ratios) => {
                for &r in ratios {
                    for &vo in &self.vo {
                        speeds.push((crate::bounds::target_speed(r, vo)?, vo));
                    }
                }
            }
        }
        let total = speeds.len() * self.lss.len() * self.theta0_deg.len() * self.theta1_deg.len();
        if total > MAX_ROWS {
            return Err(Error::invalid(
                Parameter::Rows,
                format!("must not exceed {MAX_ROWS}: narrow the sweeps"),
                total,
            ));
        }
        let mut inputs = Vec::with_capacity(total);
        let mut seen: Vec<(u64, u64, u64)> = Vec::new();
        for &(vt, vo) in &speeds {
            for &lss in &self.lss {
                let key = (vt.to_bits(), vo.to_bits(), lss.to_bits());
                if !seen.contains(&key) {
                    Kinematics::new(vt, vo, lss)?;
                    seen.push(key);
                }
                for &theta0_deg in &self.theta0_deg {
                    for &theta1_deg in &self.theta1_deg {
                        inputs.push(RowInput {
                            vt,
                            vo,
                            lss,
                            theta0_deg,
                            theta1_deg,
                        });
                    }
                }
            }
        }
        Ok(inputs)
    }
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
    pub socp: FreeSpaceBracket,
}

/// Why a row has no SOCP upper end (JSON `socp_upper_reason`, text "none").
pub const UPPER_UNDETERMINED: &str =
    "undetermined: no schedule met the SOCP's sufficient conditions at this number of headings";

/// Why a row has no SOCP end at all (JSON `socp_lower_reason` and `socp_upper_reason`,
/// text "none"): the conic solver stopped without an answer in the regime of
/// [`NEAR_ONE`].
pub const SOLVER_FAILED: &str =
    "unavailable: the conic solver gave no usable answer at Vt/Vo this close to 1 (numerical)";

/// How close to 1 Vt/Vo must be (1 − Vt/Vo at most this) for a failure of the conic solver
/// to be a result ([`SOLVER_FAILED`]) rather than an error.
///
/// There, 1 − (Vt/Vo)² is the curvature of every chord cone (`socp::lower`'s rotated cones
/// are scaled by its square root), so the programmes' data span 1/√(1 − (Vt/Vo)²) ≈ 7·10⁷
/// at one ulp below 1: Clarabel can stop with DualInfeasible on the lower-bound programme,
/// which is bounded below by 0 and always feasible, so the status is numerical (found by
/// the long property run at Vt/Vo = 1 − 2⁻⁵³, N = 32, θ₁ = −68.54°; 1 − 1e-15 fails too,
/// 1 − 1e-12 gives a bracket), or find the relaxation PrimalInfeasible (`plot bounds
/// --ratio 0.9999999999999999`). 10⁻⁵ is five times the regime where the upper schedule is
/// already not found ([`UPPER_UNDETERMINED`]); farther from 1 a solver failure is
/// unexpected and stays an error (exit 1).
pub const NEAR_ONE: f64 = 1e-5;

/// The free-space SOCP's answer for one requirement: the certified lower end, and the
/// verified upper schedule when one meets the sufficient conditions at N headings.
///
/// The relaxation of an unconstrained rotation is always feasible, so the lower end
/// exists mathematically. The upper programme can fail to find a schedule when Vt/Vo is
/// within about 2e-6 of 1 (measured at a 90° rotation: 1 − 3e-6 gives a bracket and 1 − 1e-6
/// none, at every N from 256 to 4096; the time grows as Lss/(Vo − Vt)): the outcome is then
/// a result — the exact straight-line distance, which is exact, and the certified lower
/// bound — with `upper` `None` ([`UPPER_UNDETERMINED`]), not an error. Within [`NEAR_ONE`]
/// of 1 the conic solver itself can stop without an answer: then both ends are `None`,
/// `failure` says why ([`SOLVER_FAILED`]), and the exact distance is still exact (no
/// number is derived from the failed run).
#[derive(Debug, Clone, PartialEq)]
pub struct FreeSpaceBracket {
    /// Sense of the upper schedule, or of the lower bound when there is none (the exact
    /// minimum's sense when there is neither).
    pub sense: Sense,
    /// Number of heading steps N.
    pub headings: usize,
    /// Certified lower bound, unless the solver failed (`failure`).
    pub lower: Option<LowerBound>,
    /// Verified upper schedule, when one was found.
    pub upper: Option<Schedule>,
    /// The solver's own message when it stopped without an answer (Vt/Vo within
    /// [`NEAR_ONE`] of 1); `None` otherwise.
    pub failure: Option<String>,
    /// Wall-clock time of all solves, in seconds.
    pub solve_seconds: f64,
}

impl FreeSpaceBracket {
    /// Why the lower end is `None` (absent when there is one).
    pub fn lower_reason(&self) -> Option<&'static str> {
        self.lower.is_none().then_some(SOLVER_FAILED)
    }

    /// Why the upper end is `None` (absent when there is one).
    pub fn upper_reason(&self) -> Option<&'static str> {
        match (&self.upper, &self.failure) {
            (Some(_), _) => None,
            (None, Some(_)) => Some(SOLVER_FAILED),
            (None, None) => Some(UPPER_UNDETERMINED),
        }
    }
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
    /// Certified SOCP lower bound on the escape distance; `None` (JSON `null`, an empty CSV
    /// cell) when the conic solver stopped without one, with the reason in
    /// `socp_lower_reason`.
    pub socp_lower_distance: Option<f64>,
    /// Why `socp_lower_distance` is `None` (absent otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub socp_lower_reason: Option<&'static str>,
    /// SOCP upper bound (a verified strategy); `None` (JSON `null`, an empty CSV cell) when
    /// no schedule met the sufficient conditions, with the reason in `socp_upper_reason`.
    pub socp_upper_distance: Option<f64>,
    /// Why `socp_upper_distance` is `None` (absent otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub socp_upper_reason: Option<&'static str>,
    /// exact / paper (1 when both are 0: no rotation is needed).
    pub tightening: f64,
    /// The bracket on L*, the distance that holds against every target path (absent
    /// when the table is computed without it).
    #[serde(flatten)]
    pub lstar: Option<LStarColumns>,
}

/// The L* columns of a table row: the bracket on the escape distance against every target
/// path ([`BracketTable`]), and whether the paper's number is beaten.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LStarColumns {
    /// max(exact straight-line distance, antagonistic bound): a target is shown to win
    /// from this distance against every observer, so L* is at least it.
    pub lstar_lower_distance: f64,
    /// The smallest distance vigil guarantees against every target path: the exact
    /// fixed-sense distance in the better sense.
    pub lstar_upper_distance: f64,
    /// The sense of the maximal-rate observer that guarantees `lstar_upper_distance`.
    pub lstar_upper_sense: Sense,
    /// True when the paper's distance is below `lstar_lower_distance`: a target beats it.
    pub paper_unsafe: bool,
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
            socp_lower_distance: self.socp.lower.as_ref().map(|l| l.distance),
            socp_lower_reason: self.socp.lower_reason(),
            socp_upper_distance: self.socp.upper.as_ref().map(|u| u.distance),
            socp_upper_reason: self.socp.upper_reason(),
            tightening: tightening(self.exact.distance, self.paper.distance),
            lstar: None,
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
/// sense, with the target running straight in free space. An undetermined SOCP (no
/// upper schedule, [`FreeSpaceBracket`]) is a result, not an error.
///
/// # Errors
/// [`Error::InvalidParameter`] for bad speeds, rod length, angles or settings;
/// [`Error::Solver`] from the SOCP layer; [`Error::Verification`] if the relaxation of the
/// unconstrained rotation were infeasible (not expected).
pub fn evaluate(input: &RowInput, settings: &SocpSettings) -> Result<Evaluation> {
    let k = Kinematics::new(input.vt, input.vo, input.lss)?;
    let t0 = crate::error::require_finite(Parameter::Theta0Deg, input.theta0_deg).map(radians)?;
    let t1 = crate::error::require_finite(Parameter::Theta1Deg, input.theta1_deg).map(radians)?;
    let paper = k.paper(t0, t1);
    let exact = k.exact(t0, Goal::Angle(t1));
    let socp = free_space_bracket(
        &k,
        t0,
        Goal::Angle(t1),
        (exact.sense.into(), exact.sense),
        settings,
    )?;
    Ok(Evaluation {
        input: *input,
        paper,
        exact,
        socp,
    })
}

/// The free-space SOCP bracket of a target starting at relative angle `theta0` (radians)
/// with the rod to reach `goal`, in the sense `choice` (`fallback`: the sense to report
/// when the solver gives neither end, the exact minimum's): the one typed outcome of
/// [`evaluate`] (`vigil bound`, `vigil table`) and of the decomposition's escape distances
/// (`vigil decompose --at`). A solver that stops without an answer, or reports the
/// relaxation infeasible, within [`NEAR_ONE`] of Vt/Vo = 1 is a result with both ends
/// `None` ([`FreeSpaceBracket::failure`]).
///
/// # Errors
/// [`Error::Solver`] from the SOCP layer and [`Error::Verification`] for an infeasible
/// relaxation (not expected), both only farther than [`NEAR_ONE`] from Vt/Vo = 1; errors of
/// the SOCP layer's input checks.
pub fn free_space_bracket(
    k: &Kinematics,
    theta0: f64,
    goal: Goal,
    (choice, fallback): (SenseChoice, Sense),
    settings: &SocpSettings,
) -> Result<FreeSpaceBracket> {
    let started = std::time::Instant::now();
    // Within NEAR_ONE of 1 the solver's failure (or its claim that the always feasible
    // relaxation is infeasible, which is numerical) is a result with no SOCP end.
    let near_one = |e: Error| {
        if 1.0 - k.ratio() > NEAR_ONE {
            return Err(e);
        }
        Ok(FreeSpaceBracket {
            sense: fallback,
            headings: settings.headings,
            lower: None,
            upper: None,
            failure: Some(e.to_string()),
            solve_seconds: started.elapsed().as_secs_f64(),
        })
    };
    Ok(match socp::free_space(k, theta0, goal, choice, settings) {
        Ok(SocpOutcome::Bracket(b)) => FreeSpaceBracket {
            sense: b.sense,
            headings: b.headings,
            lower: Some(b.lower),
            upper: Some(b.upper),
            failure: None,
            solve_seconds: b.solve_seconds,
        },
        Ok(SocpOutcome::Undetermined {
            lower,
            solve_seconds,
        }) => FreeSpaceBracket {
            sense: lower.sense,
            headings: settings.headings,
            lower: Some(lower),
            upper: None,
            failure: None,
            solve_seconds,
        },
        Ok(other) => {
            let e = Error::Verification(format!(
                "free-space SOCP gave no bracket ({other}): the relaxation of an unconstrained rotation cannot be infeasible"
            ));
            near_one(e)?
        }
        Err(e @ Error::Solver { .. }) => near_one(e)?,
        Err(e) => return Err(e),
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
    progress: Option<&dyn Progress>,
) -> Result<Vec<Row>> {
    check_sweep(inputs, settings)?;
    let steps = Steps::new(progress, inputs.len());
    inputs
        .par_iter()
        .map(|input| {
            let row = evaluate(input, settings).map(|e| e.row());
            steps.step();
            row
        })
        .collect()
}

/// The checks every sweep starts with: at most [`MAX_ROWS`] rows, valid SOCP settings.
fn check_sweep(inputs: &[RowInput], settings: &SocpSettings) -> Result<()> {
    if inputs.len() > MAX_ROWS {
        return Err(Error::invalid(
            Parameter::Rows,
            format!("must not exceed {MAX_ROWS} (narrow the sweep)"),
            inputs.len(),
        ));
    }
    settings.validate()
}

/// [`compute`] with the L* columns: one [`BracketTable`] per speed ratio (the
/// fixed-sense tables depend on Vt/Vo only and distances scale with Lss), built in
/// parallel, then every row in parallel. `progress`, when given, is advanced once per row.
///
/// # Errors
/// As [`compute`], and [`Error::InvalidParameter`] for bad bracket settings.
pub fn compute_lstar(
    inputs: &[RowInput],
    settings: &SocpSettings,
    lstar: &BracketSettings,
    progress: Option<&dyn Progress>,
) -> Result<Vec<Row>> {
    check_sweep(inputs, settings)?;
    let mut ratios: Vec<u64> = inputs.iter().map(|i| (i.vt / i.vo).to_bits()).collect();
    ratios.sort_unstable();
    ratios.dedup();
    let tables: Vec<(u64, BracketTable)> = ratios
        .par_iter()
        .map(|&r| {
            let k = Kinematics::new(f64::from_bits(r), 1.0, 1.0)?;
            Ok((r, BracketTable::new(&k, lstar)?))
        })
        .collect::<Result<_>>()?;
    let steps = Steps::new(progress, inputs.len());
    inputs
        .par_iter()
        .map(|input| {
            let mut row = evaluate(input, settings)?.row();
            let r = (input.vt / input.vo).to_bits();
            // Every ratio of the inputs has its table.
            let table = &tables[tables.partition_point(|t| t.0 < r)].1;
            let b = table.bracket(input.theta0_deg.to_radians(), input.theta1_deg.to_radians())?;
            let lower = row.exact_distance.max(input.lss * b.lower);
            row.lstar = Some(LStarColumns {
                lstar_lower_distance: lower,
                lstar_upper_distance: input.lss * b.upper.distance,
                lstar_upper_sense: b.upper.sense,
                paper_unsafe: row.paper_distance < lower,
            });
            steps.step();
            Ok(row)
        })
        .collect()
}

/// How the SOCP bracket closes on the exact time as N grows.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Convergence {
    /// The requirement.
    pub input: RowInput,
    /// Sense of the exact minimum (the SOCPs are solved in it).
    pub sense: Sense,
    /// The exact straight-line time.
    pub exact_time: f64,
    /// One point per N.
    pub points: Vec<ConvergencePoint>,
    /// Fitted order p of the lower bound's error, error ∝ N^(−p).
    pub lower_order: f64,
    /// Fitted order of the upper bound's error.
    pub upper_order: f64,
}

/// The bracket's relative errors at one N.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ConvergencePoint {
    /// Number of headings N.
    pub headings: usize,
    /// (exact − lower) / exact.
    pub lower_gap: f64,
    /// (upper − exact) / exact.
    pub upper_gap: f64,
}

/// The order p of a power law err ≈ C·N^(−p), by least squares on log err against log N.
pub fn fit_order(ns: &[usize], errs: &[f64]) -> f64 {
    let pts: Vec<(f64, f64)> = ns
        .iter()
        .zip(errs)
        .filter(|(_, &e)| e > 0.0 && e.is_finite())
        .map(|(&n, &e)| ((n as f64).ln(), e.ln()))
        .collect();
    if pts.len() < 2 {
        return f64::NAN;
    }
    let k = pts.len() as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / k;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / k;
    let sxy: f64 = pts.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = pts.iter().map(|(x, _)| (x - mx) * (x - mx)).sum();
    -sxy / sxx
}

/// Solves the bracket of `input` for every N in `headings` (in parallel) and fits the
/// orders of convergence of both bounds.
///
/// # Errors
/// As [`evaluate`]; [`Error::InvalidParameter`] naming `headings` for an empty list,
/// `theta1-deg` when no rotation is needed (nothing converges), or `vt` when some N has
/// no upper schedule (Vt/Vo too close to 1, [`FreeSpaceBracket`]).
pub fn convergence(
    input: &RowInput,
    headings: &[usize],
    settings: &SocpSettings,
) -> Result<Convergence> {
    if headings.is_empty() {
        return Err(Error::invalid(
            Parameter::Headings,
            "must list at least one N",
            "none",
        ));
    }
    let evals: Vec<Evaluation> = headings
        .par_iter()
        .map(|&n| {
            let s = SocpSettings {
                headings: n,
                ..settings.clone()
            };
            evaluate(input, &s)
        })
        .collect::<Result<_>>()?;
    let exact = evals[0].exact;
    if exact.time == 0.0 {
        return Err(Error::invalid(
            Parameter::Theta1Deg,
            "must differ from theta0-deg (mod 360) for a convergence study",
            input.theta1_deg,
        ));
    }
    let points: Vec<ConvergencePoint> = evals
        .iter()
        .zip(headings)
        .map(|(e, &n)| {
            let (Some(lower), Some(upper)) = (&e.socp.lower, &e.socp.upper) else {
                let reason = e.socp.upper_reason().unwrap_or(SOLVER_FAILED);
                return Err(Error::invalid(
                    Parameter::Vt,
                    format!("gives no SOCP bracket at N = {n} ({reason}): a convergence study needs Vt/Vo farther from 1"),
                    input.vt,
                ));
            };
            Ok(ConvergencePoint {
                headings: n,
                lower_gap: (exact.time - lower.time) / exact.time,
                upper_gap: (upper.time - exact.time) / exact.time,
            })
        })
        .collect::<Result<_>>()?;
    let lower: Vec<f64> = points.iter().map(|p| p.lower_gap).collect();
    let upper: Vec<f64> = points.iter().map(|p| p.upper_gap).collect();
    Ok(Convergence {
        input: *input,
        sense: exact.sense,
        exact_time: exact.time,
        lower_order: fit_order(headings, &lower),
        upper_order: fit_order(headings, &upper),
        points,
    })
}

/// Which closed-form quantity a heat map shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// The exact straight-line escape distance.
    Distance,
    /// The paper's escape distance.
    Paper,
    /// exact / paper.
    Tightening,
    /// lstar_lower / paper: above 1 where a curving or straight target beats the paper's
    /// number, by that factor ([`BracketTable`] with default settings; not a closed form:
    /// about a tenth of a second per cell).
    Unsafe,
}

impl Quantity {
    /// Axis or colour-bar label, with units.
    pub fn label(self) -> &'static str {
        match self {
            Quantity::Distance => "exact escape distance L (length units)",
            Quantity::Paper => "paper escape distance L (length units)",
            Quantity::Tightening => "tightening: exact / paper",
            Quantity::Unsafe => "L* lower / paper (> 1: the paper's number is beaten)",
        }
    }
}

/// `quantity` over the grid θ₀ × θ₁ (degrees): `values[i][j]` at
/// (θ₀ = `theta0_deg[i]`, θ₁ = `theta1_deg[j]`), the rows of θ₀ in parallel.
///
/// # Errors
/// [`Error::InvalidParameter`] for bad kinematics or non-finite angles.
pub fn heat_map(
    kinematics: &Kinematics,
    theta0_deg: &[f64],
    theta1_deg: &[f64],
    quantity: Quantity,
) -> Result<Vec<Vec<f64>>> {
    for &a in theta0_deg {
        crate::error::require_finite(Parameter::Theta0Deg, a)?;
    }
    for &b in theta1_deg {
        crate::error::require_finite(Parameter::Theta1Deg, b)?;
    }
    let lstar = match quantity {
        Quantity::Unsafe => Some(BracketTable::new(kinematics, &BracketSettings::default())?),
        _ => None,
    };
    theta0_deg
        .par_iter()
        .map(|&a| {
            theta1_deg
                .iter()
                .map(|&b| {
                    let (t0, t1) = (a.to_radians(), b.to_radians());
                    let paper = kinematics.paper(t0, t1).distance;
                    let exact = kinematics.exact(t0, Goal::Angle(t1)).distance;
                    Ok(match (quantity, &lstar) {
                        (Quantity::Distance, _) => exact,
                        (Quantity::Paper, _) => paper,
                        (Quantity::Unsafe, Some(table)) => {
                            tightening(table.bracket(t0, t1)?.lower, paper)
                        }
                        (Quantity::Tightening | Quantity::Unsafe, _) => tightening(exact, paper),
                    })
                })
                .collect()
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

    #[test]
    fn power_law_fit() {
        let ns = [10, 20, 40, 80];
        let errs: Vec<f64> = ns.iter().map(|&n| 3.0 * (n as f64).powf(-1.5)).collect();
        assert!((fit_order(&ns, &errs) - 1.5).abs() < 1e-12);
        assert!(fit_order(&[10], &[1.0]).is_nan());
    }

    #[test]
    fn heat_map_matches_evaluate() {
        let k = Kinematics::new(0.5, 1.0, 2.0).unwrap();
        let (a, b) = ([-90.0, 0.0, 45.0], [10.0, 200.0]);
        let m = heat_map(&k, &a, &b, Quantity::Tightening).unwrap();
        let s = SocpSettings {
            headings: 16,
            ..SocpSettings::default()
        };
        for (i, &t0) in a.iter().enumerate() {
            for (j, &t1) in b.iter().enumerate() {
                let row = evaluate(
                    &RowInput {
                        vt: 0.5,
                        vo: 1.0,
                        lss: 2.0,
                        theta0_deg: t0,
                        theta1_deg: t1,
                    },
                    &s,
                )
                .unwrap()
                .row();
                assert_eq!(m[i][j], row.tightening);
            }
        }
    }

    /// The grid of `plots/unsafe.svg` (`vigil plot all`): θ₀, θ₁ ∈ −180°, −150°, …, 180°.
    fn unsafe_grid() -> Vec<f64> {
        (0..13).map(|i| -180.0 + 30.0 * f64::from(i)).collect()
    }

    /// The four cells that `tests/cli/engine.rs::unsafe_figure_peaks_where_the_readme_says`
    /// computes through the binary (the README's peak 1.37 at θ₀ = 90°, θ₁ = −120°, and the
    /// largest of them).
    fn peak_cells(t0: f64, t1: f64) -> bool {
        [90.0, 120.0].contains(&t0) && [-120.0, -90.0].contains(&t1)
    }

    /// The README's figures for `plots/unsafe.svg` (Vt/Vo = 0.75), the cheap half: the value
    /// drawn, L* lower / paper, is at most L* upper / paper (the bracket's order, checked in
    /// `game::bracket`), and the upper end is a fixed-sense distance, a table look-up. Outside
    /// the four peak cells it stays below 1.355, under the quoted maximum 1.37, so the maximum
    /// over the grid is the peak cells' (asserted through the binary); where the positive
    /// rotation exceeds 180° (70 cells) it is below the paper's number, and where there is no
    /// rotation (15 cells) the value is 1: at most the README's 84 of 169 cells are above 1.
    /// The full grid is `unsafe_figure_grid_at_the_readme_values` (ignored, run by `.ci/run`).
    #[test]
    fn unsafe_figure_maximum_and_count_bounded_by_the_upper_end() {
        let k = Kinematics::from_ratio(0.75, 1.0, 1.0).unwrap();
        let table = BracketTable::new(&k, &BracketSettings::default()).unwrap();
        let (mut below, mut still) = (0, 0);
        for &a in &unsafe_grid() {
            for &b in &unsafe_grid() {
                let (t0, t1) = (a.to_radians(), b.to_radians());
                let paper = k.paper(t0, t1).distance;
                let upper = table.upper(t0, t1).unwrap().distance;
                let delta = crate::plane::ccw_delta(t0, t1);
                if delta == 0.0 {
                    assert_eq!((paper, upper), (0.0, 0.0), "{a} {b}");
                    assert_eq!(tightening(upper, paper), 1.0);
                    still += 1;
                    continue;
                }
                if !peak_cells(a, b) {
                    assert!(upper / paper < 1.355, "{a} {b}: {}", upper / paper);
                }
                if delta > std::f64::consts::PI + 1e-9 {
                    assert!(upper < paper, "{a} {b}: {upper} ≥ {paper}");
                    below += 1;
                }
            }
        }
        assert_eq!((below, still), (70, 15));
    }

    /// The README's figures for `plots/unsafe.svg` on the whole grid, through the function
    /// that builds the figure's data ([`heat_map`], [`Quantity::Unsafe`]): "up to 1.37, at
    /// θ₀ = 90°, θ₁ = −120°" (the maximum of the 169 cells, at the value quoted to its two
    /// decimals) and "84 of the 169 cells … are above 1", each cell with a positive rotation of
    /// at most 180° (where the paper's number is the straight-line minimum) among them, and
    /// every value at most L* upper / paper. 40 s of CPU: ignored here, run by `.ci/run`.
    #[test]
    #[ignore = "40 s of CPU (the 169 antagonistic searches of plots/unsafe.svg): .ci/run runs it"]
    fn unsafe_figure_grid_at_the_readme_values() {
        let k = Kinematics::from_ratio(0.75, 1.0, 1.0).unwrap();
        let grid = unsafe_grid();
        let m = heat_map(&k, &grid, &grid, Quantity::Unsafe).unwrap();
        let table = BracketTable::new(&k, &BracketSettings::default()).unwrap();
        let (mut above, mut top) = (0, (0.0, 0.0, 0.0));
        for (i, &a) in grid.iter().enumerate() {
            for (j, &b) in grid.iter().enumerate() {
                let (t0, t1) = (a.to_radians(), b.to_radians());
                let v = m[i][j];
                let upper = table.upper(t0, t1).unwrap().distance;
                let paper = k.paper(t0, t1).distance;
                assert!(v <= tightening(upper, paper), "{a} {b}: {v}");
                let delta = crate::plane::ccw_delta(t0, t1);
                if delta > 0.0 && delta <= std::f64::consts::PI + 1e-9 {
                    assert!(v > 1.0, "{a} {b}: {v}");
                }
                above += usize::from(v > 1.0);
                if v > top.0 {
                    top = (v, a, b);
                }
            }
        }
        assert_eq!(above, 84);
        assert_eq!((top.1, top.2), (90.0, -120.0), "{top:?}");
        assert!((1.365..1.375).contains(&top.0), "{top:?}");
    }

    #[test]
    fn sweeps_run_speeds_outermost_and_check_before_computing() {
        let sweep = Sweep {
            target: TargetSpeeds::Ratios(vec![0.25, 0.5]),
            vo: vec![1.0, 2.0],
            lss: vec![1.0],
            theta0_deg: vec![0.0],
            theta1_deg: vec![90.0, 180.0],
        };
        let speeds: Vec<(f64, f64, f64)> = sweep
            .inputs()
            .unwrap()
            .iter()
            .map(|i| (i.vt, i.vo, i.theta1_deg))
            .collect();
        assert_eq!(
            speeds,
            [
                (0.25, 1.0, 90.0),
                (0.25, 1.0, 180.0),
                (0.5, 2.0, 90.0),
                (0.5, 2.0, 180.0),
                (0.5, 1.0, 90.0),
                (0.5, 1.0, 180.0),
                (1.0, 2.0, 90.0),
                (1.0, 2.0, 180.0),
            ]
        );
        let bad_ratio = Sweep {
            target: TargetSpeeds::Ratios(vec![0.5, 1.2]),
            ..sweep.clone()
        };
        assert_eq!(
            bad_ratio.inputs().unwrap_err().to_string(),
            "ratio must lie strictly between 0 and 1 (Vt/Vo) (got 1.2)"
        );
        let slow = Sweep {
            target: TargetSpeeds::Speeds(vec![0.5]),
            vo: vec![0.4],
            ..sweep.clone()
        };
        assert!(matches!(
            slow.inputs(),
            Err(Error::InvalidParameter {
                parameter: Parameter::Vo,
                ..
            })
        ));
        let huge = Sweep {
            theta1_deg: vec![0.0; MAX_ROWS / 4 + 1],
            ..sweep
        };
        assert!(huge
            .inputs()
            .unwrap_err()
            .to_string()
            .starts_with("rows must not exceed"));
    }
}
