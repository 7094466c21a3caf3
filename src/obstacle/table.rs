//! The escape-distance table of a problem file (`vigil table FILE`): one row per escape
//! point, approach heading and rod angle, with the free-space exact distance beside the
//! obstacle bracket; and its report (text, CSV, JSON).

use std::io::{self, Write};

use rayon::prelude::*;
use serde::Serialize;

use super::{ObstacleOutcome, ObstacleSettings, Scene};
use crate::decomposition::{fastest_rotation, EscapePoint};
use crate::error::Result;
use crate::plane::{radians, Sense};
use crate::progress::{Progress, Steps};
use crate::report::{write_csv, write_json, write_text, Column, Report};

/// One row to compute: an escape point (index), an approach heading and a rod angle, both
/// in degrees.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RowInput {
    /// Index of the escape point.
    pub point: usize,
    /// Approach heading h (degrees): the target runs at the point along u(h).
    pub heading_deg: f64,
    /// Absolute rod angle φ at the start (degrees).
    pub rod_deg: f64,
}

/// One row of the table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Row {
    /// Index of the escape point.
    pub point: usize,
    /// Its position.
    pub x: f64,
    /// Its position.
    pub y: f64,
    /// Approach heading (degrees).
    pub heading_deg: f64,
    /// Rod angle (degrees).
    pub rod_deg: f64,
    /// The free-space exact distance (none without safe arcs).
    pub free_distance: Option<f64>,
    /// Its sense.
    pub free_sense: Option<Sense>,
    /// What the windows say (with the bracket and the upper schedule).
    #[serde(skip)]
    pub outcome: ObstacleOutcome,
}

impl Row {
    /// The certified lower bound on L_obs, if any.
    pub fn obstacle_lower(&self) -> Option<f64> {
        self.outcome.lower()
    }

    /// The verified upper bound on L_obs, if any.
    pub fn obstacle_upper(&self) -> Option<f64> {
        self.outcome.upper()
    }

    /// The upper schedule's sense, if any.
    pub fn obstacle_sense(&self) -> Option<Sense> {
        match &self.outcome {
            ObstacleOutcome::Bracket(b) => Some(b.sense),
            _ => None,
        }
    }
}

/// The rows of `inputs` over `points` (computed in parallel, in input order).
///
/// # Errors
/// As [`Scene::bracket`].
pub fn compute(
    scene: &Scene,
    points: &[EscapePoint],
    inputs: &[RowInput],
    settings: &ObstacleSettings,
    progress: Option<&dyn Progress>,
) -> Result<Vec<Row>> {
    settings.validate()?;
    let steps = Steps::new(progress, inputs.len());
    inputs
        .par_iter()
        .map(|i| {
            let row = row(scene, points, i, settings);
            steps.step();
            row
        })
        .collect()
}

fn row(
    scene: &Scene,
    points: &[EscapePoint],
    i: &RowInput,
    settings: &ObstacleSettings,
) -> Result<Row> {
    let e = &points[i.point];
    let (h, phi) = (radians(i.heading_deg), radians(i.rod_deg));
    let free = fastest_rotation(scene.kinematics(), phi, h, &e.safe_arcs).map(|(_, r)| r);
    let outcome = scene.bracket(e.position, h, phi, &e.safe_arcs, settings)?;
    Ok(Row {
        point: i.point,
        x: e.position.x,
        y: e.position.y,
        heading_deg: i.heading_deg,
        rod_deg: i.rod_deg,
        free_distance: free.map(|r| r.distance),
        free_sense: free.map(|r| r.sense),
        outcome,
    })
}

fn opt(v: Option<f64>) -> String {
    v.map_or(String::new(), |x| x.to_string())
}

fn opt_sense(v: Option<Sense>) -> String {
    v.map_or(String::new(), |s| s.to_string())
}

/// The CSV columns, in the order of the header.
const CSV: &[Column<Row>] = &[
    Column::new("point", |r| r.point.to_string()),
    Column::new("x", |r| r.x.to_string()),
    Column::new("y", |r| r.y.to_string()),
    Column::degrees("heading", |r| r.heading_deg.to_string()),
    Column::degrees("rod", |r| r.rod_deg.to_string()),
    Column::new("free_distance", |r| opt(r.free_distance)),
    Column::new("free_sense", |r| opt_sense(r.free_sense)),
    Column::new("obstacle_lower_distance", |r| opt(r.obstacle_lower())),
    Column::new("obstacle_upper_distance", |r| opt(r.obstacle_upper())),
    Column::new("obstacle_sense", |r| opt_sense(r.obstacle_sense())),
    Column::new("outcome", |r| r.outcome.name().to_string()),
];

fn short(v: Option<f64>) -> String {
    v.map_or("-".into(), |x| format!("{x:.6}"))
}

const TEXT: &[Column<Row>] = &[
    Column::new("point", |r| r.point.to_string()),
    Column::new("x", |r| format!("{}", r.x)),
    Column::new("y", |r| format!("{}", r.y)),
    Column::degrees("heading", |r| r.heading_deg.to_string()),
    Column::degrees("rod", |r| r.rod_deg.to_string()),
    Column::new("L free", |r| short(r.free_distance)),
    Column::new("sense", |r| opt_sense(r.free_sense)),
    Column::new("L obs low", |r| short(r.obstacle_lower())),
    Column::new("L obs up", |r| short(r.obstacle_upper())),
    Column::new("obs sense", |r| opt_sense(r.obstacle_sense())),
    Column::new("outcome", |r| r.outcome.name().to_string()),
];

/// The table's report; `schedule` adds each row's upper schedule to the JSON form.
pub struct Table<'a> {
    /// The rows.
    pub rows: &'a [Row],
    /// Include the upper schedules in JSON.
    pub schedule: bool,
}

/// The JSON form of one row.
#[derive(Serialize)]
struct JsonRow<'a> {
    #[serde(flatten)]
    row: &'a Row,
    obstacle_lower_distance: Option<f64>,
    obstacle_upper_distance: Option<f64>,
    obstacle_sense: Option<Sense>,
    outcome: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    schedule: Option<&'a crate::socp::Schedule>,
}

impl Report for Table<'_> {
    fn text(&self, out: &mut dyn Write) -> io::Result<()> {
        write_text(out, TEXT, self.rows)?;
        writeln!(
            out,
            "L free: the rod may turn through walls; L obs: free all the way (lower certified, upper a verified schedule)."
        )
    }

    fn csv(&self, out: &mut dyn Write) -> io::Result<()> {
        write_csv(out, CSV, self.rows)
    }

    fn json(&self, out: &mut dyn Write) -> io::Result<()> {
        let rows: Vec<JsonRow> = self
            .rows
            .iter()
            .map(|r| JsonRow {
                row: r,
                obstacle_lower_distance: r.obstacle_lower(),
                obstacle_upper_distance: r.obstacle_upper(),
                obstacle_sense: r.obstacle_sense(),
                outcome: r.outcome.name(),
                schedule: match (&r.outcome, self.schedule) {
                    (ObstacleOutcome::Bracket(b), true) => Some(&b.schedule),
                    _ => None,
                },
            })
            .collect();
        write_json(out, &rows)
    }
}
