//! The output of `vigil simulate` ([`Simulation`]): a summary (text or JSON) or the
//! trajectory (CSV); and what both simulation outputs share with `vigil diffdrive simulate`
//! ([`Escape`], the trajectory's first columns).

use std::io::{self, Write};

use serde::{Serialize, Serializer};

use super::{human, write_csv, write_json, write_text, Column, Report};
#[cfg(doc)]
use crate::obstacle::TriggerSettings;
use crate::obstacle::TriggerWork;
use crate::problem::Problem;
use crate::simulation::{
    EscapeReason, Outcome, PolicyRun, PolicySample, Sample, SimulationSettings,
};
use crate::strategy::MotionKind;

/// When and why the target got away, as the simulation documents print it beside the
/// outcome's name.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Escape {
    /// When.
    pub time: f64,
    /// Why.
    pub reason: EscapeReason,
}

impl Escape {
    /// The escape of a run that ended with `outcome` (`None` when maintained).
    pub fn of(outcome: Outcome) -> Option<Escape> {
        match outcome {
            Outcome::Maintained => None,
            Outcome::Escaped { time, reason } => Some(Escape { time, reason }),
        }
    }
}

/// Serializes an [`Outcome`] as its name: `maintained` or `escaped`.
pub(crate) fn outcome_name<S: Serializer>(o: &Outcome, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(match o {
        Outcome::Maintained => "maintained",
        Outcome::Escaped { .. } => "escaped",
    })
}

/// The columns every trajectory starts with: time, target and observer positions.
pub fn sample_columns<D>() -> [Column<Sample<D>>; 5] {
    [
        Column::new("t", |s| s.t.to_string()),
        Column::new("target_x", |s| s.target.x.to_string()),
        Column::new("target_y", |s| s.target.y.to_string()),
        Column::new("observer_x", |s| s.observer.x.to_string()),
        Column::new("observer_y", |s| s.observer.y.to_string()),
    ]
}

/// The CSV columns of a trajectory of the holonomic observer: the shared ones, the rod
/// angle and the motion of the step that starts there.
pub fn trajectory_columns() -> Vec<Column<Sample<PolicySample>>> {
    let own: [Column<Sample<PolicySample>>; 2] = [
        Column::degrees("rod_angle", |s| s.phi.to_degrees().to_string()),
        Column::new("motion", |s| s.detail.motion.name().to_string()),
    ];
    sample_columns().into_iter().chain(own).collect()
}

/// The output of `vigil simulate`: one run. Text and JSON summarise it, CSV writes the
/// trajectory.
#[derive(Clone, Copy)]
pub struct Simulation<'a> {
    /// The problem.
    pub problem: &'a Problem,
    /// The target path's name or the model's.
    pub target: &'a str,
    /// The settings of the run.
    pub settings: &'a SimulationSettings,
    /// The run.
    pub run: &'a PolicyRun,
    /// The observer's policy: `seed` or `kernel`.
    pub policy: &'a str,
    /// Whether the start lies in the surveillance kernel, when one was at hand.
    pub start_kept: Option<bool>,
    /// The obstacle trigger's work, when the policy had one.
    pub trigger: Option<TriggerWork>,
}

/// The document of `vigil simulate`.
#[derive(Serialize)]
struct RunJson<'a> {
    problem: &'a str,
    policy: &'a str,
    #[serde(skip_serializing_if = "Option::is_none")]
    start_kept: Option<bool>,
    target: &'a str,
    dt: f64,
    duration: f64,
    steps: usize,
    #[serde(serialize_with = "outcome_name")]
    outcome: Outcome,
    #[serde(skip_serializing_if = "Option::is_none")]
    escape: Option<Escape>,
    /// Null (with `min_clearance_reason`) when no obstacle came within reach.
    min_clearance: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    min_clearance_reason: Option<&'static str>,
    max_observer_speed: f64,
    vo: f64,
    max_distance_error: f64,
    rod_free: bool,
    #[serde(serialize_with = "motion_counts")]
    motions: &'a PolicyRun,
    /// Present only when the obstacle trigger's budget of brackets was spent.
    #[serde(skip_serializing_if = "Option::is_none")]
    trigger_budget: Option<BudgetNote>,
}

/// The obstacle trigger's budget, spent ([`TriggerSettings::max_brackets`]): how many
/// brackets it computed and how many answers it gave early (threatening) instead.
#[derive(Serialize)]
struct BudgetNote {
    brackets: usize,
    fired_early: usize,
}

/// The note of a run whose trigger spent its budget, `None` otherwise.
fn budget_note(work: Option<TriggerWork>) -> Option<BudgetNote> {
    work.filter(|w| w.over_budget > 0).map(|w| BudgetNote {
        brackets: w.brackets,
        fired_early: w.over_budget,
    })
}

/// The steps of each motion, as a map from its name, the names in alphabetical order.
fn motion_counts<S: Serializer>(run: &&PolicyRun, s: S) -> Result<S::Ok, S::Error> {
    let mut kinds = MotionKind::ALL;
    kinds.sort_by_key(|k| k.name());
    s.collect_map(kinds.iter().map(|&k| (k, run.count(k))))
}

/// Said for the clearance when no obstacle comes within reach (it has no finite value).
const NO_OBSTACLE: &str = "no obstacle in reach";

/// The minimum clearance for people: the number, or [`NO_OBSTACLE`] when it is not finite.
fn clearance_text(clearance: f64) -> String {
    if clearance.is_finite() {
        human(clearance)
    } else {
        format!("none ({NO_OBSTACLE})")
    }
}

/// The text columns of the motion counts.
const MOTION_TEXT: &[Column<(MotionKind, usize)>] = &[
    Column::new("motion", |m| m.0.name().to_string()),
    Column::new("steps", |m| m.1.to_string()),
];

impl Report for Simulation<'_> {
    fn text(&self, out: &mut dyn Write) -> io::Result<()> {
        let (p, run, s) = (self.problem, self.run, self.settings);
        writeln!(
            out,
            "{} ({}): {} target, dt = {}, duration = {}",
            p.name, p.file, self.target, s.dt, s.duration
        )?;
        match Escape::of(run.outcome) {
            None => writeln!(out, "outcome: maintained for {} steps", run.steps)?,
            Some(e) => writeln!(
                out,
                "outcome: escaped at t = {} ({})",
                human(e.time),
                e.reason.name()
            )?,
        }
        writeln!(
            out,
            "max observer speed {} (Vo = {}), max distance error {}, min clearance {}",
            human(run.max_observer_speed),
            p.kinematics.vo(),
            human(run.summary.max_distance_error),
            clearance_text(run.min_clearance)
        )?;
        if let Some(b) = budget_note(self.trigger) {
            writeln!(
                out,
                "obstacle trigger: budget spent after {} brackets, {} answers fired early (the safe side)",
                b.brackets, b.fired_early
            )?;
        }
        let counts: Vec<(MotionKind, usize)> =
            MotionKind::ALL.iter().map(|&k| (k, run.count(k))).collect();
        write_text(out, MOTION_TEXT, &counts)
    }

    fn csv(&self, out: &mut dyn Write) -> io::Result<()> {
        write_csv(out, &trajectory_columns(), &self.run.trajectory)
    }

    fn json(&self, out: &mut dyn Write) -> io::Result<()> {
        let (p, run) = (self.problem, self.run);
        let doc = RunJson {
            problem: &p.name,
            policy: self.policy,
            start_kept: self.start_kept,
            target: self.target,
            dt: self.settings.dt,
            duration: self.settings.duration,
            steps: run.steps,
            outcome: run.outcome,
            escape: Escape::of(run.outcome),
            min_clearance: run.min_clearance.is_finite().then_some(run.min_clearance),
            min_clearance_reason: (!run.min_clearance.is_finite()).then_some(NO_OBSTACLE),
            max_observer_speed: run.max_observer_speed,
            vo: p.kinematics.vo(),
            max_distance_error: run.summary.max_distance_error,
            rod_free: run.summary.rod_free,
            motions: run,
            trigger_budget: budget_note(self.trigger),
        };
        write_json(out, &doc)
    }
}
