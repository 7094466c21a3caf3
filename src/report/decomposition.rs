//! The outputs of `vigil arcs` ([`Arcs`]) and `vigil decompose` ([`Summary`]). Angles are
//! degrees.

use std::io::{self, Write};

use serde::{Serialize, Serializer};

use super::engine::NONE;
use super::{human, no_csv, optional, shown, write_csv, write_json, write_text, Column, Report};
use crate::decomposition::{
    Cell, Decision, Decomposition, Diagnostics, EscapeKind, EscapePoint, EscapeStatus,
    Incompatibility, Locus, Motion, Region, StateAssessment,
};
use crate::geometry::{Contact, FreeArc, FreeArcs, PointLocation, RodConfig};
use crate::plane::{Sense, Vec2};
use crate::problem::Problem;

/// The output of `vigil arcs`: the free arcs at one target position.
#[derive(Clone, Copy)]
pub struct Arcs<'a> {
    /// The problem.
    pub problem: &'a Problem,
    /// The target position.
    pub at: Vec2,
    /// The free arcs there.
    pub arcs: &'a FreeArcs,
}

/// The CSV columns of [`Arcs`]: one row per arc.
pub const ARCS_CSV: &[Column<FreeArc>] = &[
    Column::degrees("start", |a| a.start_deg().to_string()),
    Column::degrees("end", |a| a.end_deg().to_string()),
    Column::new("start_contact", |a| optional(a.start_contact())),
    Column::new("end_contact", |a| optional(a.end_contact())),
];

/// The text columns of [`Arcs`].
pub const ARCS_TEXT: &[Column<FreeArc>] = &[
    Column::degrees("start", |a| format!("{:.4}", a.start_deg())),
    Column::degrees("end", |a| format!("{:.4}", a.end_deg())),
    Column::degrees("span", |a| format!("{:.4}", a.end_deg() - a.start_deg())),
    Column::new("start contact", |a| contact_text(a.start_contact())),
    Column::new("end contact", |a| contact_text(a.end_contact())),
];

/// A contact in words, `-` for none.
fn contact_text(c: Option<Contact>) -> String {
    match c {
        None => "-".to_string(),
        Some(Contact::Vertex { polygon, index }) => format!("vertex {index} of polygon {polygon}"),
        Some(Contact::Edge { polygon, index }) => format!("edge {index} of polygon {polygon}"),
    }
}

/// The document of `vigil arcs`.
#[derive(Serialize)]
struct ArcsJson<'a> {
    problem: &'a str,
    file: &'a str,
    target: [f64; 2],
    lss: f64,
    location: PointLocation,
    arcs: &'a [FreeArc],
}

impl Report for Arcs<'_> {
    fn text(&self, out: &mut dyn Write) -> io::Result<()> {
        let p = self.problem;
        writeln!(
            out,
            "{} — target at ({}, {}), Lss = {}: {}",
            p.name,
            shown(self.at.x),
            shown(self.at.y),
            shown(p.environment.lss()),
            match self.arcs.location() {
                PointLocation::Forbidden => "inside an obstacle or outside the boundary",
                PointLocation::OnBoundary => "on the boundary of an obstacle or the workspace",
                PointLocation::Free => "in free space",
            }
        )?;
        if self.arcs.arcs().is_empty() {
            return writeln!(out, "no free rod angle");
        }
        write_text(out, ARCS_TEXT, self.arcs.arcs())?;
        writeln!(out, "Polygon 0 is the boundary, 1… the obstacles in file order; edge j runs from vertex j to vertex j+1.")
    }

    fn csv(&self, out: &mut dyn Write) -> io::Result<()> {
        write_csv(out, ARCS_CSV, self.arcs.arcs())
    }

    fn json(&self, out: &mut dyn Write) -> io::Result<()> {
        let doc = ArcsJson {
            problem: &self.problem.name,
            file: &self.problem.file,
            target: [self.at.x, self.at.y],
            lss: self.problem.environment.lss(),
            location: self.arcs.location(),
            arcs: self.arcs.arcs(),
        };
        write_json(out, &doc)
    }
}

/// The output of `vigil decompose`: the decomposition, its escape points, and at a rod
/// configuration the second and third conditions. It has no CSV form.
#[derive(Debug, Clone, Copy)]
pub struct Summary<'a> {
    /// The problem.
    pub problem: &'a Problem,
    /// Its decomposition.
    pub decomposition: &'a Decomposition,
    /// Its escape points.
    pub escape_points: &'a [EscapePoint],
    /// The cell of the file's initial configuration, if it has one with a rod angle.
    pub initial_cell: Option<Option<usize>>,
    /// The second and third conditions at a rod configuration, if one was given.
    pub state: Option<&'a StateAssessment>,
    /// Escape-distance loci at that configuration, if asked for.
    pub loci: Option<&'a [Locus]>,
}

/// The file's initial configuration and the cell it lies in.
#[derive(Serialize)]
struct Initial {
    target: [f64; 2],
    rod_angle_deg: f64,
    cell: Option<usize>,
    cell_label: Option<String>,
    survives: Option<bool>,
}

impl Summary<'_> {
    /// The initial configuration, when the file has one with a rod angle.
    fn initial(&self) -> Option<Initial> {
        let d = self.decomposition;
        match (self.initial_cell, self.problem.initial) {
            (Some(cell), Some(init)) => init.rod_angle.map(|phi| Initial {
                target: [init.target.x, init.target.y],
                rod_angle_deg: phi.to_degrees(),
                cell,
                cell_label: cell.map(|c| d.cells[c].label()),
                survives: cell.map(|c| d.cells[c].alive),
            }),
            _ => None,
        }
    }
}

/// A cell in JSON. It differs from [`Cell`] in carrying the seed's label `(R, a, b)` and in
/// leaving out `alive`, which the list it is in says (`graph.cells` or `eliminated`).
#[derive(Serialize)]
struct CellJson<'a> {
    id: usize,
    region: usize,
    label: String,
    start_contact: Option<Contact>,
    end_contact: Option<Contact>,
    arc: &'a FreeArc,
    #[serde(skip_serializing_if = "Option::is_none")]
    eliminated_in_round: Option<usize>,
}

impl<'a> From<&'a Cell> for CellJson<'a> {
    fn from(c: &'a Cell) -> Self {
        CellJson {
            id: c.id,
            region: c.region,
            label: c.label(),
            start_contact: c.start_contact,
            end_contact: c.end_contact,
            arc: &c.arc,
            eliminated_in_round: c.eliminated_in_round,
        }
    }
}

/// An edge of the surviving graph, with the labels of its cells.
#[derive(Serialize)]
struct EdgeJson {
    from: usize,
    to: usize,
    from_label: String,
    to_label: String,
}

/// The surviving cell graph.
#[derive(Serialize)]
struct GraphJson<'a> {
    cells: Vec<CellJson<'a>>,
    edges: Vec<EdgeJson>,
}

/// An escape point in JSON. It differs from [`EscapePoint`] in being numbered, in giving its
/// position as `x` and `y`, and in leaving out the located points of its extent.
#[derive(Serialize)]
struct EscapePointJson<'a> {
    index: usize,
    #[serde(flatten)]
    kind: &'a EscapeKind,
    x: f64,
    y: f64,
    safe_arcs: &'a [FreeArc],
}

/// The sampling of the decomposition.
#[derive(Serialize)]
struct SettingsJson {
    samples_per_lss: f64,
    grid: [usize; 2],
    spacing: [f64; 2],
}

/// The second condition for one escape point in JSON. It differs from [`EscapeStatus`] in
/// naming its fields for the document (`escape_point`, `heading_deg`, `escape_distance`)
/// and in giving the escape distance as [`DistanceJson`].
#[derive(Serialize)]
struct StatusJson<'a> {
    escape_point: usize,
    nearest: [f64; 2],
    distance: f64,
    heading_deg: f64,
    within: bool,
    escape_distance: Option<DistanceJson<'a>>,
}

/// An escape distance in JSON. It differs from
/// [`EscapeDistance`](crate::decomposition::EscapeDistance) in putting the three distances
/// side by side (`exact`, `socp_lower`, `socp_upper`, as the text table does) with the
/// exact rotation's sense and size, without its time.
#[derive(Serialize)]
struct DistanceJson<'a> {
    exact: f64,
    sense: Sense,
    rotation_deg: f64,
    socp_lower: Option<f64>,
    socp_upper: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    socp_lower_reason: Option<&'static str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    socp_upper_reason: Option<&'static str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    obstacle: Option<crate::decomposition::ObstacleSummary>,
    goal: &'a FreeArc,
}

impl<'a> From<&'a EscapeStatus> for StatusJson<'a> {
    fn from(st: &'a EscapeStatus) -> Self {
        StatusJson {
            escape_point: st.point,
            nearest: [st.nearest.x, st.nearest.y],
            distance: st.distance,
            heading_deg: st.heading.to_degrees(),
            within: st.within,
            escape_distance: st.escape.as_ref().map(|e| DistanceJson {
                exact: e.exact.distance,
                sense: e.exact.sense,
                rotation_deg: e.exact.delta.to_degrees(),
                socp_lower: e.socp_lower,
                socp_upper: e.socp_upper,
                socp_lower_reason: e.socp_lower_reason,
                socp_upper_reason: e.socp_upper_reason,
                obstacle: e.obstacle,
                goal: &e.goal,
            }),
        }
    }
}

/// The rod configuration assessed, what the observer must do, the status of every escape
/// point and, when asked for, the loci.
#[derive(Serialize)]
struct StateJson<'a> {
    #[serde(flatten)]
    state: &'a RodConfig,
    motion: &'a Motion,
    escape_points: Vec<StatusJson<'a>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    loci: Option<&'a [Locus]>,
}

/// The document of `vigil decompose`.
#[derive(Serialize)]
struct DecomposeJson<'a> {
    problem: &'a str,
    file: &'a str,
    vt: f64,
    vo: f64,
    lss: f64,
    settings: SettingsJson,
    #[serde(serialize_with = "decision_name")]
    decision: &'a Decision,
    lost_regions: &'a [usize],
    regions: usize,
    cells: usize,
    escapable: usize,
    rounds: usize,
    first_loss_round: Option<usize>,
    escapable_at_first_loss: Option<usize>,
    diagnostics: &'a Diagnostics,
    region_list: &'a [Region],
    graph: GraphJson<'a>,
    eliminated: Vec<CellJson<'a>>,
    escape_points: Vec<EscapePointJson<'a>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    initial: Option<Initial>,
    #[serde(skip_serializing_if = "Option::is_none")]
    state: Option<StateJson<'a>>,
}

/// `strategy-may-exist` or `no-strategy`.
fn decision_name<S: Serializer>(d: &&Decision, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(d.name())
}

impl Report for Summary<'_> {
    fn text(&self, out: &mut dyn Write) -> io::Result<()> {
        self.header_text(out)?;
        writeln!(out)?;
        cells_text(out, self.decomposition)?;
        writeln!(out)?;
        escape_points_text(out, self.escape_points)?;
        if let Some(st) = self.state {
            writeln!(out)?;
            state_text(out, st)?;
        }
        Ok(())
    }

    fn csv(&self, _: &mut dyn Write) -> io::Result<()> {
        Err(no_csv("the decomposition"))
    }

    fn json(&self, out: &mut dyn Write) -> io::Result<()> {
        let (d, p) = (self.decomposition, self.problem);
        let k = &p.kinematics;
        let doc = DecomposeJson {
            problem: &p.name,
            file: &p.file,
            vt: k.vt(),
            vo: k.vo(),
            lss: k.lss(),
            settings: SettingsJson {
                samples_per_lss: d.settings.samples_per_lss,
                grid: [d.grid.size.0, d.grid.size.1],
                spacing: [d.grid.spacing.0, d.grid.spacing.1],
            },
            decision: &d.decision,
            lost_regions: match &d.decision {
                Decision::NoStrategy { lost_regions } => lost_regions,
                Decision::StrategyMayExist => &[],
            },
            regions: d.regions.len(),
            cells: d.cells.len(),
            escapable: d.escapable(),
            rounds: d.rounds(),
            first_loss_round: d.first_loss_round(),
            escapable_at_first_loss: d.escapable_at_first_loss(),
            diagnostics: &d.diagnostics,
            region_list: &d.regions,
            graph: graph_json(d),
            eliminated: d
                .cells
                .iter()
                .filter(|c| !c.alive)
                .map(Into::into)
                .collect(),
            escape_points: escape_points_json(self.escape_points),
            initial: self.initial(),
            state: self.state.map(|st| StateJson {
                state: &st.state,
                motion: &st.motion,
                escape_points: st.statuses.iter().map(Into::into).collect(),
                loci: self.loci,
            }),
        };
        write_json(out, &doc)
    }
}

/// The surviving cells and the edges between them.
fn graph_json(d: &Decomposition) -> GraphJson<'_> {
    let edges = d
        .surviving_edges()
        .into_iter()
        .map(|(a, b)| EdgeJson {
            from: a,
            to: b,
            from_label: d.cells[a].label(),
            to_label: d.cells[b].label(),
        })
        .collect();
    GraphJson {
        cells: d.cells.iter().filter(|c| c.alive).map(Into::into).collect(),
        edges,
    }
}

/// The escape points, numbered.
fn escape_points_json(points: &[EscapePoint]) -> Vec<EscapePointJson<'_>> {
    points
        .iter()
        .enumerate()
        .map(|(i, e)| EscapePointJson {
            index: i,
            kind: &e.kind,
            x: e.position.x,
            y: e.position.y,
            safe_arcs: &e.safe_arcs,
        })
        .collect()
}

impl Summary<'_> {
    /// The problem, the sampling, the counts, the decision and the initial configuration.
    fn header_text(&self, out: &mut dyn Write) -> io::Result<()> {
        let (d, p) = (self.decomposition, self.problem);
        let k = &p.kinematics;
        writeln!(
            out,
            "{} ({}): Vt = {}, Vo = {}, Lss = {}",
            p.name,
            p.file,
            shown(k.vt()),
            shown(k.vo()),
            shown(k.lss())
        )?;
        writeln!(
            out,
            "grid {} × {} samples (spacing {} × {}, {} per Lss); {} unsampled labels",
            d.grid.size.0,
            d.grid.size.1,
            human(d.grid.spacing.0),
            human(d.grid.spacing.1),
            d.settings.samples_per_lss,
            d.diagnostics.unsampled_labels
        )?;
        writeln!(
            out,
            "regions {}, cells {}, escapable {} (removed in {} rounds)",
            d.regions.len(),
            d.cells.len(),
            d.escapable(),
            d.rounds()
        )?;
        writeln!(out, "decision: {}", decision_text(d))?;
        if let Some(i) = self.initial() {
            writeln!(
                out,
                "initial configuration ({}, {}, {}°): {}",
                i.target[0],
                i.target[1],
                i.rod_angle_deg,
                match (&i.cell_label, i.survives) {
                    (Some(l), Some(true)) => format!("cell {l}, which survives"),
                    (Some(l), _) => format!("cell {l}, which is escapable"),
                    _ => "not in a sampled cell (raise --samples-per-lss)".to_string(),
                }
            )?;
        }
        Ok(())
    }
}

/// Proposition 1's decision, in words.
fn decision_text(d: &Decomposition) -> String {
    match &d.decision {
        Decision::StrategyMayExist => {
            "strategy-may-exist (a cell survives over every region)".to_string()
        }
        Decision::NoStrategy { lost_regions } => format!(
            "no-strategy (every cell over {} eliminated; first region lost in round {})",
            lost_regions
                .iter()
                .map(|r| format!("R{r}"))
                .collect::<Vec<_>>()
                .join(", "),
            d.first_loss_round()
                .map_or("-".to_string(), |r| r.to_string())
        ),
    }
}

/// The text columns of the surviving cells.
const CELL_TEXT: &[Column<Cell>] = &[
    Column::new("cell", |c| c.id.to_string()),
    Column::new("(R, start, end)", Cell::label),
    Column::degrees("from", |c| format!("{:.2}", c.arc.start().to_degrees())),
    Column::degrees("to", |c| format!("{:.2}", c.arc.end().to_degrees())),
];

/// The surviving cells and edges.
fn cells_text(out: &mut dyn Write, d: &Decomposition) -> io::Result<()> {
    let alive: Vec<&Cell> = d.cells.iter().filter(|c| c.alive).collect();
    writeln!(
        out,
        "surviving cells ({}), arcs at each region's representative point:",
        alive.len()
    )?;
    write_text(out, CELL_TEXT, alive)?;
    let edges: Vec<String> = d
        .surviving_edges()
        .iter()
        .map(|(a, b)| format!("{a}–{b}"))
        .collect();
    writeln!(
        out,
        "surviving edges ({}): {}",
        edges.len(),
        edges.join(" ")
    )
}

/// The escape points, numbered.
fn escape_points_text(out: &mut dyn Write, points: &[EscapePoint]) -> io::Result<()> {
    let columns: [Column<(usize, &EscapePoint)>; 5] = [
        Column::new("#", |(i, _)| i.to_string()),
        Column::new("kind", |(_, e)| kind_text(&e.kind)),
        Column::new("x", |(_, e)| human(e.position.x)),
        Column::new("y", |(_, e)| human(e.position.y)),
        Column::degrees("safe arcs", |(_, e)| arcs_text(&e.safe_arcs)),
    ];
    let rows: Vec<(usize, &EscapePoint)> = points.iter().enumerate().collect();
    writeln!(out, "escape points ({}):", rows.len())?;
    write_text(out, &columns, &rows)
}

/// Arcs in degrees to a hundredth, `none` for no arc.
fn arcs_text(arcs: &[FreeArc]) -> String {
    if arcs.is_empty() {
        return "none".to_string();
    }
    arcs.iter()
        .map(|a| format!("{:.2}–{:.2}", a.start().to_degrees(), a.end().to_degrees()))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Indices separated by commas.
fn list(indices: &[usize]) -> String {
    indices
        .iter()
        .map(|i| i.to_string())
        .collect::<Vec<_>>()
        .join(", ")
}

/// What makes a point an escape point, in words.
fn kind_text(k: &EscapeKind) -> String {
    match k {
        EscapeKind::ReflexVertex { vertex } => format!("reflex vertex {vertex}"),
        EscapeKind::EscapableCells { boundary, cells } => format!(
            "boundary {boundary} (escape of cell{} {})",
            if cells.len() > 1 { "s" } else { "" },
            list(cells)
        ),
        EscapeKind::Declared { name } => format!("declared `{name}`"),
    }
}

/// What the observer must do, in words.
fn motion_text(m: &Motion) -> String {
    match m {
        Motion::Reactive => {
            "reactive motion (no escape point within its escape distance)".to_string()
        }
        Motion::Rotate {
            escape_points,
            sense,
            goal,
            late,
        } => format!(
            "rotate {sense} to {} now (escape point{} {}){}",
            arcs_text(std::slice::from_ref(goal)),
            if escape_points.len() > 1 { "s" } else { "" },
            list(escape_points),
            if *late {
                "; too late against a target running straight at it"
            } else {
                ""
            }
        ),
        Motion::NoDeterminableMotion {
            escape_points,
            reason,
        } => format!(
            "no determinable motion (escape points {}: {})",
            list(escape_points),
            match reason {
                Incompatibility::DisjointSafeArcs => "their safe arcs do not intersect",
                Incompatibility::NoCommonRotation =>
                    "no single rotation reaches a common safe angle in time",
            }
        ),
    }
}

/// The text columns of the escape points' status at a rod configuration.
const STATUS_TEXT: &[Column<EscapeStatus>] = &[
    Column::new("#", |x| x.point.to_string()),
    Column::new("distance", |x| human(x.distance)),
    Column::new("L exact", |x| {
        x.escape
            .as_ref()
            .map_or("no safe arc".into(), |e| human(e.exact.distance))
    }),
    Column::new("L socp low", |x| {
        x.escape
            .as_ref()
            .map_or("-".into(), |e| socp_end(e.socp_lower, e.socp_lower_reason))
    }),
    Column::new("L socp up", |x| {
        x.escape
            .as_ref()
            .map_or("-".into(), |e| socp_end(e.socp_upper, e.socp_upper_reason))
    }),
    Column::new("L obs low", |x| {
        x.escape
            .as_ref()
            .and_then(|e| e.obstacle)
            .map_or("-".into(), |o| o.lower.map_or(o.outcome.into(), human))
    }),
    Column::new("L obs up", |x| {
        x.escape
            .as_ref()
            .and_then(|e| e.obstacle)
            .map_or("-".into(), |o| o.upper.map_or(o.outcome.into(), human))
    }),
    Column::new("within", |x| {
        if x.within { "yes" } else { "no" }.to_string()
    }),
];

/// One end of the SOCP bracket in text: the distance, "none" when it was computed and has
/// no value (its reason follows the table), "-" when it was not computed.
fn socp_end(distance: Option<f64>, reason: Option<&str>) -> String {
    match (distance, reason) {
        (Some(d), _) => human(d),
        (None, Some(_)) => NONE.into(),
        (None, None) => "-".into(),
    }
}

/// Each reason for a "none" SOCP end among `statuses` once, in the order met.
fn socp_reasons(statuses: &[EscapeStatus]) -> Vec<&'static str> {
    let mut reasons = Vec::new();
    for e in statuses.iter().filter_map(|x| x.escape.as_ref()) {
        for reason in [e.socp_lower_reason, e.socp_upper_reason]
            .into_iter()
            .flatten()
        {
            if !reasons.contains(&reason) {
                reasons.push(reason);
            }
        }
    }
    reasons
}

/// The rod configuration, the motion and every escape point's status.
fn state_text(out: &mut dyn Write, st: &StateAssessment) -> io::Result<()> {
    writeln!(
        out,
        "rod configuration ({}, {}, {}°): {}",
        human(st.state.target.x),
        human(st.state.target.y),
        human(st.state.phi.to_degrees()),
        motion_text(&st.motion)
    )?;
    write_text(out, STATUS_TEXT, &st.statuses)?;
    for reason in socp_reasons(&st.statuses) {
        writeln!(out, "{NONE}: {reason}")?;
    }
    writeln!(
        out,
        "Escape distances assume a target running straight at the escape point."
    )
}
