//! The outputs of `vigil diffdrive`: what each subcommand reports, as serialisable structs
//! with angles in degrees (fields ending in `_deg`), and their text, CSV and JSON forms.
//! The structs here are output shapes: they hold the domain's radians as degrees, rounded
//! so that angles typed in degrees read back as typed.

use std::fmt;
use std::io::{self, Write};

use serde::Serialize;

use super::simulation::{outcome_name, sample_columns, Escape};
use super::{
    human, optional, shown, write_csv, write_json, write_key_values, write_text, Column, Report,
};
use crate::error::Result;
use crate::nonholonomic::{
    decide, gamma, least_final_gamma, Admissible, Binding, Corner, CornerAngles, CornerDecision,
    CrossCheck, DiffDrive, EllipseAxis, Limits, UndecidedReason,
};
use crate::simulation::diffdrive::{DriveRun, DriveSample, PropositionI, SimSettings};
use crate::simulation::{Outcome, Sample};

/// Degrees for output, rounded to 1e-10° so that angles typed in degrees read back as typed
/// (30° → 0.5236 rad → 30°, not 29.999999999999996°).
fn degrees(radians: f64) -> f64 {
    (radians.to_degrees() * 1e10).round() / 1e10
}

/// One principal axis of the control ellipse, for output.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AxisReport {
    /// Semi-axis length.
    pub semi_length: f64,
    /// Direction in the (u1, u3) plane, degrees from the u1 axis, in (−90°, 90°].
    pub angle_deg: f64,
}

impl From<&EllipseAxis> for AxisReport {
    fn from(a: &EllipseAxis) -> Self {
        let mut angle = a.direction.y.atan2(a.direction.x).to_degrees();
        if angle <= -90.0 {
            angle += 180.0;
        } else if angle > 90.0 {
            angle -= 180.0;
        }
        AxisReport {
            semi_length: a.semi_length,
            angle_deg: angle,
        }
    }
}

/// The report of `vigil diffdrive bounds`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BoundsReport {
    /// Target speed bound Vt.
    pub vt: f64,
    /// Rod length l.
    pub lss: f64,
    /// Relative angle θ_w − φ as given.
    pub relative_deg: f64,
    /// α = Vt/|cos δ| (lower bound on u1*).
    pub alpha: f64,
    /// β = Vt/(l|cos δ|) (lower bound on u2* under u2 = u3).
    pub beta: f64,
    /// The control ellipse's axes, shortest first.
    pub ellipse_axes: [AxisReport; 2],
    /// The two numerical routes, with `--cross-check`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cross_check: Option<CrossCheck>,
}

impl BoundsReport {
    /// The report at relative angle `relative_deg` (degrees, as typed), with the cross-check
    /// if it was computed ([`ControlEllipse::cross_check`](crate::nonholonomic::ControlEllipse::cross_check)).
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] near ±90° (see [`DiffDrive::bounds`]); as
    /// [`ControlEllipse::axes`](crate::nonholonomic::ControlEllipse::axes).
    pub fn new(
        drive: &DiffDrive,
        relative_deg: f64,
        cross_check: Option<CrossCheck>,
    ) -> Result<Self> {
        let e = drive.ellipse(relative_deg.to_radians())?;
        let b = e.bounds();
        let [a0, a1] = e.axes()?;
        Ok(BoundsReport {
            vt: drive.vt(),
            lss: drive.lss(),
            relative_deg,
            alpha: b.alpha,
            beta: b.beta,
            ellipse_axes: [(&a0).into(), (&a1).into()],
            cross_check,
        })
    }
}

/// The CSV columns of [`BoundsReport`] (one row; the cross-check's cells empty without it).
pub const BOUNDS_CSV: &[Column<BoundsReport>] = &[
    Column::new("vt", |r| r.vt.to_string()),
    Column::new("lss", |r| r.lss.to_string()),
    Column::degrees("relative", |r| r.relative_deg.to_string()),
    Column::new("alpha", |r| r.alpha.to_string()),
    Column::new("beta", |r| r.beta.to_string()),
    Column::new("axes_alpha", |r| {
        optional(r.cross_check.map(|c| c.axes_alpha))
    }),
    Column::new("axes_beta", |r| {
        optional(r.cross_check.map(|c| c.axes_beta))
    }),
    Column::new("socp_alpha", |r| {
        optional(r.cross_check.map(|c| c.socp_alpha))
    }),
    Column::new("socp_beta", |r| {
        optional(r.cross_check.map(|c| c.socp_beta))
    }),
];

impl Report for BoundsReport {
    fn text(&self, out: &mut dyn Write) -> io::Result<()> {
        writeln!(
            out,
            "Vt = {}, l = {}, θ_w − φ = {}° (differential-drive observer, seed 002 eqs. 8–9)",
            shown(self.vt),
            shown(self.lss),
            shown(self.relative_deg)
        )?;
        let mut rows = vec![
            ("α  (u1* must be ≥)", human(self.alpha)),
            ("β  (u2* must be ≥, under u2 = u3)", human(self.beta)),
        ];
        for (name, a) in ["ellipse semi-axis 1", "ellipse semi-axis 2"]
            .into_iter()
            .zip(&self.ellipse_axes)
        {
            let axis = format!("{} at {:.3}°", human(a.semi_length), a.angle_deg);
            rows.push((name, axis));
        }
        if let Some(c) = self.cross_check {
            rows.push(("α from the ellipse's axes", human(c.axes_alpha)));
            rows.push(("β from the ellipse's axes", human(c.axes_beta)));
            rows.push(("α as an SOCP (Clarabel)", human(c.socp_alpha)));
            rows.push(("β as an SOCP (Clarabel)", human(c.socp_beta)));
        }
        write_key_values(out, &rows)
    }

    fn csv(&self, out: &mut dyn Write) -> io::Result<()> {
        write_csv(out, BOUNDS_CSV, [self])
    }

    fn json(&self, out: &mut dyn Write) -> io::Result<()> {
        write_json(out, self)
    }
}

/// One admissible interval, for output.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct IntervalReport {
    /// Lower end (degrees).
    pub start_deg: f64,
    /// Upper end (degrees).
    pub end_deg: f64,
    /// Centre: 0° (wheels along the rod, pointing away from the target) or 180° (toward it).
    pub centre_deg: f64,
}

/// The report of `vigil diffdrive admissible`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AdmissibleReport {
    /// Target speed bound Vt.
    pub vt: f64,
    /// Rod length l.
    pub lss: f64,
    /// u1*.
    pub u1max: f64,
    /// u2*.
    pub u2max: f64,
    /// Half-width of each interval (degrees); absent when there is none.
    pub half_width_deg: Option<f64>,
    /// Which limit decides (`linear-speed`, `turn-rate`, `both`); absent when empty.
    pub binding: Option<Binding>,
    /// The intervals of θ_w − φ in which (8) and (9) hold: two, or none.
    pub intervals: Vec<IntervalReport>,
    /// When empty: the smallest u1* and u2* that admit any angle (Vt and Vt/l).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub needed: Option<[f64; 2]>,
}

impl AdmissibleReport {
    /// The admissible relative angles of `drive` under `limits`.
    pub fn new(drive: &DiffDrive, limits: &Limits) -> Self {
        let mut r = AdmissibleReport {
            vt: drive.vt(),
            lss: drive.lss(),
            u1max: limits.u1_max,
            u2max: limits.u2_max,
            half_width_deg: None,
            binding: None,
            intervals: Vec::new(),
            needed: None,
        };
        match drive.admissible(limits) {
            Admissible::Intervals {
                half_width,
                binding,
                intervals,
            } => {
                r.half_width_deg = Some(half_width.to_degrees());
                r.binding = Some(binding);
                r.intervals = intervals
                    .iter()
                    .map(|iv| IntervalReport {
                        start_deg: iv.start.to_degrees(),
                        end_deg: iv.end.to_degrees(),
                        centre_deg: degrees(0.5 * (iv.start + iv.end)),
                    })
                    .collect();
            }
            Admissible::Empty { min_u1, min_u2 } => r.needed = Some([min_u1, min_u2]),
        }
        r
    }
}

/// The CSV columns of [`AdmissibleReport`]: one row per interval.
pub const INTERVAL_CSV: &[Column<IntervalReport>] = &[
    Column::degrees("start", |iv| iv.start_deg.to_string()),
    Column::degrees("end", |iv| iv.end_deg.to_string()),
    Column::degrees("centre", |iv| iv.centre_deg.to_string()),
];

/// The text columns of [`AdmissibleReport`].
const INTERVAL_TEXT: &[Column<IntervalReport>] = &[
    Column::degrees("from", |iv| format!("{:.4}", iv.start_deg)),
    Column::degrees("to", |iv| format!("{:.4}", iv.end_deg)),
    Column::new("centre", |iv| {
        if iv.centre_deg == 0.0 {
            "wheels along the rod, away from the target"
        } else {
            "wheels along the rod, toward the target"
        }
        .to_string()
    }),
];

impl Report for AdmissibleReport {
    fn text(&self, out: &mut dyn Write) -> io::Result<()> {
        writeln!(
            out,
            "Vt = {}, l = {}, u1* = {}, u2* = {}: relative angles θ_w − φ where α ≤ u1* and β ≤ u2*",
            shown(self.vt),
            shown(self.lss),
            shown(self.u1max),
            shown(self.u2max)
        )?;
        if let Some([u1, u2]) = self.needed {
            return writeln!(
                out,
                "none: no wheel orientation keeps a target of speed {} at distance {}; that needs u1* ≥ {} and u2* ≥ {}",
                self.vt, self.lss, human(u1), human(u2)
            );
        }
        write_text(out, INTERVAL_TEXT, &self.intervals)?;
        let binding = match self.binding {
            Some(Binding::LinearSpeed) => "u1* (linear speed)",
            Some(Binding::TurnRate) => "u2* (turn rate)",
            _ => "u1* and u2* equally",
        };
        writeln!(
            out,
            "half-width {:.4}°, set by {binding}",
            self.half_width_deg.unwrap_or(0.0)
        )
    }

    fn csv(&self, out: &mut dyn Write) -> io::Result<()> {
        write_csv(out, INTERVAL_CSV, &self.intervals)
    }

    fn json(&self, out: &mut dyn Write) -> io::Result<()> {
        write_json(out, self)
    }
}

/// Who wins at a corner by the seed's rule.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Winner {
    /// The rule applies: the target wins.
    Target,
    /// The rule does not apply.
    Undecided,
}

impl fmt::Display for Winner {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Winner::Target => "target",
            Winner::Undecided => "undecided",
        })
    }
}

/// The report of `vigil diffdrive corner` (and the corner part of `simulate`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CornerReport {
    /// p (degrees).
    pub p_deg: f64,
    /// q (degrees).
    pub q_deg: f64,
    /// γ_i (degrees).
    pub gamma_i_deg: f64,
    /// γ_f (degrees).
    pub gamma_f_deg: f64,
    /// 180° − p − q: the least γ_f that clears the corner's far edge.
    pub least_gamma_f_deg: f64,
    /// The verdict.
    pub winner: Winner,
    /// The conditions that fail (empty when the target wins).
    pub failing: Vec<UndecidedReason>,
    /// One sentence.
    pub reason: String,
}

impl CornerReport {
    /// The corner rule on `angles`.
    pub fn new(angles: &CornerAngles) -> Self {
        let d = decide(angles);
        let (winner, failing) = match &d {
            CornerDecision::Target => (Winner::Target, Vec::new()),
            CornerDecision::Undecided { reasons } => (Winner::Undecided, reasons.clone()),
        };
        CornerReport {
            p_deg: degrees(angles.p),
            q_deg: degrees(angles.q),
            gamma_i_deg: degrees(angles.gamma_i),
            gamma_f_deg: degrees(angles.gamma_f),
            least_gamma_f_deg: degrees(least_final_gamma(angles.p, angles.q)),
            winner,
            failing,
            reason: d.reason(),
        }
    }
}

/// The CSV columns of [`CornerReport`] (one row).
pub const CORNER_CSV: &[Column<CornerReport>] = &[
    Column::degrees("p", |r| r.p_deg.to_string()),
    Column::degrees("q", |r| r.q_deg.to_string()),
    Column::degrees("gamma_i", |r| r.gamma_i_deg.to_string()),
    Column::degrees("gamma_f", |r| r.gamma_f_deg.to_string()),
    Column::degrees("least_gamma_f", |r| r.least_gamma_f_deg.to_string()),
    Column::new("winner", |r| r.winner.to_string()),
];

impl Report for CornerReport {
    fn text(&self, out: &mut dyn Write) -> io::Result<()> {
        writeln!(
            out,
            "p = {}°, q = {}°, γ_i = {}°, γ_f = {}° (least γ_f clearing the corner: {}°)",
            self.p_deg,
            self.q_deg,
            self.gamma_i_deg,
            self.gamma_f_deg,
            human(self.least_gamma_f_deg)
        )?;
        writeln!(out, "winner: {}", self.winner)?;
        writeln!(out, "{}", self.reason)
    }

    fn csv(&self, out: &mut dyn Write) -> io::Result<()> {
        write_csv(out, CORNER_CSV, [self])
    }

    fn json(&self, out: &mut dyn Write) -> io::Result<()> {
        write_json(out, self)
    }
}

/// The corner seen by a scripted run: the seed's angles from the geometry and the largest γ
/// the rod reached while the target ran straight at it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunCorner {
    /// Corner vertex.
    pub vertex: [f64; 2],
    /// The rule on the corner's angles (γ_f = the least final angle).
    pub rule: CornerReport,
    /// Largest γ during the straight approach (degrees): below 90° means the observer never
    /// got ahead of the target.
    pub max_gamma_approach_deg: f64,
}

/// The report of `vigil diffdrive simulate`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimulationReport {
    /// Problem name.
    pub problem: String,
    /// `path:NAME`, `random` or `antagonistic`.
    pub target: String,
    /// u1*.
    pub u1max: f64,
    /// u2*.
    pub u2max: f64,
    /// Initial θ_w − φ (degrees).
    pub relative_deg: f64,
    /// Step.
    pub dt: f64,
    /// Horizon.
    pub duration: f64,
    /// Maintained or escaped (written as its name).
    #[serde(serialize_with = "outcome_name")]
    pub outcome: Outcome,
    /// When and why the target got away.
    pub escape: Option<Escape>,
    /// Proposition I's hypotheses at t = 0.
    pub proposition_i: PropositionI,
    /// Steps taken.
    pub steps: usize,
    /// Least clearance of the rod over the run (distance to the nearest edge, checked at
    /// the start and at the end of every step before the end); `null` without obstacles
    /// or boundary.
    pub min_clearance: Option<f64>,
    /// Largest observer speed |u1| (at most u1*).
    pub max_observer_speed: f64,
    /// Largest relative distance error | |O − T| − l | / l before the end.
    pub max_distance_error: f64,
    /// Largest |u1| equation 15 asked for.
    pub max_required_u1: f64,
    /// Largest |u2| the policy asked for.
    pub max_required_u2: f64,
    /// Largest |θ_w − φ − δ₀| (degrees).
    pub max_relative_drift_deg: f64,
    /// First time a control saturated.
    pub first_saturation: Option<f64>,
    /// For a scripted path with obstacles: the corner its first leg runs into.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub corner: Option<RunCorner>,
}

impl SimulationReport {
    /// Assembles the report of a finished run; `corner` is the corner the scripted path's
    /// first leg runs into, with the time that leg ends.
    ///
    /// # Errors
    /// As [`Corner::angles`] (an approach that runs away from the corner).
    pub fn new(
        problem: &str,
        target: String,
        relative: f64,
        settings: &SimSettings,
        run: &DriveRun,
        corner: Option<(&Corner, f64)>,
    ) -> Result<Self> {
        let corner = match corner {
            Some((c, approach_end)) => Some(run_corner(run, c, approach_end)?),
            None => None,
        };
        let s = &run.summary;
        Ok(SimulationReport {
            problem: problem.to_string(),
            target,
            u1max: s.proposition_i.u1_max,
            u2max: s.proposition_i.u2_max,
            relative_deg: degrees(relative),
            dt: settings.dt,
            duration: settings.duration,
            outcome: run.outcome,
            escape: Escape::of(run.outcome),
            proposition_i: s.proposition_i,
            steps: run.steps,
            min_clearance: run.min_clearance.is_finite().then_some(run.min_clearance),
            max_observer_speed: run.max_observer_speed,
            max_distance_error: s.max_distance_error,
            max_required_u1: s.max_required_u1,
            max_required_u2: s.max_required_u2,
            max_relative_drift_deg: s.max_relative_drift.to_degrees(),
            first_saturation: s.first_saturation,
            corner,
        })
    }
}

/// The corner rule at `c` for the run's first rod angle, and the largest γ up to
/// `approach_end`.
fn run_corner(run: &DriveRun, c: &Corner, approach_end: f64) -> Result<RunCorner> {
    let first = run.trajectory.first().map_or(0.0, |s| s.phi);
    let max_gamma = run
        .trajectory
        .iter()
        .filter(|s| s.t <= approach_end)
        .map(|s| gamma(c.heading, s.phi))
        .fold(0.0, f64::max);
    Ok(RunCorner {
        vertex: [c.vertex.x, c.vertex.y],
        rule: CornerReport::new(&c.angles(first)?),
        max_gamma_approach_deg: degrees(max_gamma),
    })
}

/// The CSV columns of a trajectory of the differential drive: the shared ones, the rod and
/// wheel angles and the applied controls.
pub fn trajectory_columns() -> Vec<Column<Sample<DriveSample>>> {
    let own: [Column<Sample<DriveSample>>; 4] = [
        Column::degrees("rod", |s| s.phi.to_degrees().to_string()),
        Column::degrees("wheel", |s| s.detail.wheel.to_degrees().to_string()),
        Column::new("u1", |s| s.detail.u1.to_string()),
        Column::new("u2", |s| s.detail.u2.to_string()),
    ];
    sample_columns().into_iter().chain(own).collect()
}

/// The output of `vigil diffdrive simulate`: the report (text and JSON) and the run, whose
/// trajectory is the CSV.
#[derive(Clone, Copy)]
pub struct DriveSimulation<'a> {
    /// The report.
    pub report: &'a SimulationReport,
    /// The run.
    pub run: &'a DriveRun,
}

impl Report for DriveSimulation<'_> {
    fn text(&self, out: &mut dyn Write) -> io::Result<()> {
        let r = self.report;
        writeln!(
            out,
            "{}: differential drive u1* = {}, u2* = {}, θ_w − φ = {}° at t = 0, target {}; u2 = u3, u1 from eq. 15",
            r.problem, r.u1max, r.u2max, human(r.relative_deg), r.target
        )?;
        let mut rows = summary_rows(r);
        if let Some(c) = &r.corner {
            let rule = &c.rule;
            rows.push((
                "corner",
                format!(
                    "at ({}, {}): p = {:.2}°, q = {:.2}°, γ_i = {:.2}°, γ_f ≥ {:.2}°: {}",
                    c.vertex[0],
                    c.vertex[1],
                    rule.p_deg,
                    rule.q_deg,
                    rule.gamma_i_deg,
                    rule.gamma_f_deg,
                    rule.winner
                ),
            ));
            rows.push((
                "max γ on the approach (°)",
                format!("{:.3}", c.max_gamma_approach_deg),
            ));
        }
        write_key_values(out, &rows)
    }

    fn csv(&self, out: &mut dyn Write) -> io::Result<()> {
        write_csv(out, &trajectory_columns(), &self.run.trajectory)
    }

    fn json(&self, out: &mut dyn Write) -> io::Result<()> {
        write_json(out, self.report)
    }
}

/// The quantities of a run's text summary, before the corner.
fn summary_rows(r: &SimulationReport) -> Vec<(&'static str, String)> {
    let p = &r.proposition_i;
    let outcome = match &r.escape {
        None => format!("maintained until t = {}", r.duration),
        Some(e) => format!("escaped at t = {} ({})", human(e.time), e.reason.name()),
    };
    let proposition = format!(
        "{}: α = {} vs u1* = {}, β = {} vs u2* = {}",
        if p.holds { "holds" } else { "fails" },
        human(p.alpha),
        p.u1_max,
        human(p.beta),
        p.u2_max
    );
    vec![
        ("outcome", outcome),
        ("Proposition I at t = 0", proposition),
        ("steps", r.steps.to_string()),
        (
            "min clearance of the rod",
            r.min_clearance
                .map_or("∞ (no obstacles)".to_string(), human),
        ),
        ("max observer speed |u1|", human(r.max_observer_speed)),
        ("max distance error / l", human(r.max_distance_error)),
        ("max |u1| required", human(r.max_required_u1)),
        ("max |u2| required", human(r.max_required_u2)),
        ("max drift of θ_w − φ (°)", human(r.max_relative_drift_deg)),
        (
            "first saturation",
            r.first_saturation
                .map_or("never".to_string(), |t| format!("t = {}", human(t))),
        ),
    ]
}
