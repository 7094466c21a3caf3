//! The outputs of `vigil game`: the free-space requirement as a game ([`Game`]) and the
//! comparison at every escape point of a problem file ([`Comparison`]).

use std::io::{self, Write};

use serde::{Serialize, Serializer};

use super::{human, optional, shown, write_csv, write_json, write_text, Column, Report};
use crate::bounds::Rotation;
use crate::decomposition::{EscapeKind, ObstacleSummary};
use crate::game::{
    Antagonistic, Approach, ApproachState, FixedSense, GameReport, KernelDistance, PointComparison,
    Resolution, WallAntagonistic,
};
use crate::plane::wrap_2pi;
use crate::problem::Problem;
use crate::table::RowInput;

/// The output of `vigil game` for one free-space requirement: its input (as `vigil bound`'s)
/// and every number of the game.
#[derive(Debug, Clone, PartialEq)]
pub struct Game {
    /// The requirement, with θ₀ and θ₁ in degrees as given.
    pub input: RowInput,
    /// The game's numbers.
    pub report: GameReport,
}

/// The CSV columns of [`Game`] (one row).
pub const GAME_CSV: &[Column<Game>] = &[
    Column::new("vt", |g| g.input.vt.to_string()),
    Column::new("vo", |g| g.input.vo.to_string()),
    Column::new("lss", |g| g.input.lss.to_string()),
    Column::degrees("theta0", |g| g.input.theta0_deg.to_string()),
    Column::degrees("theta1", |g| g.input.theta1_deg.to_string()),
    Column::new("straight_distance", |g| {
        g.report.straight.distance.to_string()
    }),
    Column::new("paper_distance", |g| g.report.paper.distance.to_string()),
    Column::new("antagonistic_lower", |g| {
        g.report.antagonistic.lower.to_string()
    }),
    Column::new("kernel_distance", |g| optional(g.report.kernel.distance)),
    Column::new("fixed_sense_distance", |g| {
        g.report.fixed_sense.distance.to_string()
    }),
    Column::new("guaranteed_upper", |g| {
        g.report.guaranteed_upper.to_string()
    }),
    Column::new("paper_unsafe", |g| g.report.paper_unsafe.to_string()),
    Column::new("kernel_cell", |g| {
        optional(g.report.kernel.resolution.as_ref().map(|r| r.cell))
    }),
    Column::degrees("kernel_angle_cell", |g| {
        optional(
            g.report
                .kernel
                .resolution
                .as_ref()
                .map(|r| r.angle_cell_deg),
        )
    }),
    Column::new("kernel_time_step", |g| {
        optional(g.report.kernel.resolution.as_ref().map(|r| r.time_step))
    }),
];

impl Game {
    /// The lines of the text table.
    fn quantities(&self) -> [Quantity; 6] {
        let g = &self.report;
        let q = |name, distance, meaning| Quantity {
            name,
            distance: Some(distance),
            meaning,
        };
        [
            q(
                "straight",
                g.straight.distance,
                "exact, target running straight (both senses)",
            ),
            q("paper", g.paper.distance, "seed's bound, positive sense"),
            q(
                "antagonistic",
                g.antagonistic.lower,
                "lower bound on L*: worst polyline vs a path-knowing observer",
            ),
            Quantity {
                name: "kernel L*",
                distance: g.kernel.distance,
                meaning: if g.kernel.resolution.is_some() {
                    "game value from the grid"
                } else {
                    "exact: no rotation, no grid needed"
                },
            },
            q(
                "fixed sense",
                g.fixed_sense.distance,
                "seed's observer vs any target path (exact)",
            ),
            q(
                "guaranteed",
                g.guaranteed_upper,
                "Vt·Lss·Δ/(Vo − Vt), safe against every target",
            ),
        ]
    }
}

/// One line of the text table of [`Game`]: a number (`None`: the kernel's target wins to
/// the grid's edge) and what it means.
struct Quantity {
    name: &'static str,
    distance: Option<f64>,
    meaning: &'static str,
}

const QUANTITY_TEXT: &[Column<Quantity>] = &[
    Column::new("", |q| q.name.to_string()),
    Column::new("distance", |q| {
        q.distance
            .map_or_else(|| NO_KERNEL_DISTANCE.to_string(), human)
    }),
    Column::new("meaning", |q| q.meaning.to_string()),
];

/// Said for the kernel's L* when the target wins all the way to the window's edge.
const NO_KERNEL_DISTANCE: &str = "none: the target wins to the grid's edge";

/// Why `kernel.resolution` is null: a zero rotation is answered without a grid.
const NO_KERNEL_GRID: &str = "no kernel grid needed";

/// The document of `vigil game`: the input beside the report's numbers.
#[derive(Serialize)]
struct GameJson<'a> {
    input: &'a RowInput,
    straight: &'a Rotation,
    paper: &'a Rotation,
    fixed_sense: &'a FixedSense,
    antagonistic: &'a Antagonistic,
    kernel: &'a KernelDistance,
    /// Why `kernel.distance` is null, when it is.
    #[serde(skip_serializing_if = "Option::is_none")]
    kernel_distance_reason: Option<&'static str>,
    /// Why `kernel.resolution` is null, when it is.
    #[serde(skip_serializing_if = "Option::is_none")]
    kernel_resolution_reason: Option<&'static str>,
    guaranteed: Guaranteed,
    paper_unsafe: bool,
}

/// Vt·Lss·Δ/(Vo − Vt) with the positive-sense rotation Δ it is computed for.
#[derive(Serialize)]
struct Guaranteed {
    upper: f64,
    rotation_deg: f64,
}

impl Report for Game {
    fn text(&self, out: &mut dyn Write) -> io::Result<()> {
        let (i, g) = (&self.input, &self.report);
        writeln!(
            out,
            "Vt = {}, Vo = {}, Lss = {}, θ₀ = {}°, θ₁ = {}° (free space, any target path)",
            shown(i.vt),
            shown(i.vo),
            shown(i.lss),
            shown(i.theta0_deg),
            shown(i.theta1_deg)
        )?;
        write_text(out, QUANTITY_TEXT, &self.quantities())?;
        match &g.kernel.resolution {
            Some(r) => kernel_line(out, r)?,
            None => writeln!(out, "no rotation: L* = 0 at once, {NO_KERNEL_GRID}")?,
        }
        writeln!(
            out,
            "antagonistic bound certified against every observer (the path-knowing observer's time is exact); paper bound {}",
            if g.paper_unsafe {
                "UNSAFE: a curving target beats the seed's own strategy from farther away"
            } else {
                "safe against the seed's strategy"
            }
        )
    }

    fn csv(&self, out: &mut dyn Write) -> io::Result<()> {
        write_csv(out, GAME_CSV, [self])
    }

    fn json(&self, out: &mut dyn Write) -> io::Result<()> {
        let g = &self.report;
        let doc = GameJson {
            input: &self.input,
            straight: &g.straight,
            paper: &g.paper,
            fixed_sense: &g.fixed_sense,
            antagonistic: &g.antagonistic,
            kernel: &g.kernel,
            kernel_distance_reason: g.kernel.distance.is_none().then_some(NO_KERNEL_DISTANCE),
            kernel_resolution_reason: g
                .kernel
                .resolution
                .is_none()
                .then_some("no rotation: L* = 0 exactly, no kernel grid needed"),
            guaranteed: Guaranteed {
                upper: g.guaranteed_upper,
                rotation_deg: g.paper.delta.to_degrees(),
            },
            paper_unsafe: g.paper_unsafe,
        };
        write_json(out, &doc)
    }
}

/// The text line on the kernel's grid `r`.
fn kernel_line(out: &mut dyn Write, r: &Resolution) -> io::Result<()> {
    writeln!(
        out,
        "kernel grid {}×{}×{} (cell {}, φ cell {:.3}°, Δt {}, {} headings + standing, {} sweeps{})",
        r.nodes,
        r.nodes,
        r.angles,
        human(r.cell),
        r.angle_cell_deg,
        human(r.time_step),
        r.headings,
        r.sweeps,
        match (r.converged, r.settled_on_ray) {
            (false, _) => ", NOT converged",
            (true, true) => ", stopped when L* on the ray settled",
            (true, false) => "",
        }
    )
}

/// The output of `vigil game FILE --compare`: one row per escape point of `problem`.
#[derive(Debug, Clone, Copy)]
pub struct Comparison<'a> {
    /// The problem file.
    pub problem: &'a Problem,
    /// How the target approached each escape point.
    pub approach: &'a Approach,
    /// The rows, one per escape point.
    pub points: &'a [PointComparison],
}

/// The CSV columns of [`Comparison`]: the escape point, the approach, every number and the
/// kernel's resolution (empty cells where a point has no value).
pub const COMPARE_CSV: &[Column<PointComparison>] = &[
    Column::new("index", |r| r.index.to_string()),
    Column::new("kind", |r| r.kind.name().to_string()),
    Column::new("x", |r| r.position[0].to_string()),
    Column::new("y", |r| r.position[1].to_string()),
    Column::degrees("heading", |r| {
        optional(r.approach.map(|a| a.heading.to_degrees()))
    }),
    Column::degrees("rod_angle", |r| {
        optional(r.approach.map(|a| a.rod_angle.to_degrees()))
    }),
    Column::degrees("theta0", |r| {
        optional(r.approach.map(|a| a.theta0.to_degrees()))
    }),
    Column::new("start_x", |r| optional(r.approach.map(|a| a.start[0]))),
    Column::new("start_y", |r| optional(r.approach.map(|a| a.start[1]))),
    Column::new("start_distance", |r| {
        optional(r.approach.map(|a| a.distance))
    }),
    Column::new("ray", |r| optional(r.approach.map(|a| a.ray))),
    Column::degrees("rotation", |r| optional(r.rotation.map(f64::to_degrees))),
    Column::new("straight_distance", |r| {
        optional(r.straight.map(|s| s.distance))
    }),
    Column::new("straight_sense", |r| optional(r.straight.map(|s| s.sense))),
    Column::new("obstacle_lower_distance", |r| {
        optional(r.obstacle.and_then(|o| o.lower))
    }),
    Column::new("obstacle_upper_distance", |r| {
        optional(r.obstacle.and_then(|o| o.upper))
    }),
    Column::new("obstacle_outcome", |r| {
        optional(r.obstacle.map(|o| o.outcome))
    }),
    Column::new("paper_distance", |r| optional(r.paper.map(|s| s.distance))),
    Column::new("antagonistic_walls_lower", |r| {
        optional(r.antagonistic.as_ref().map(|a| a.lower))
    }),
    Column::new("kernel_distance", |r| {
        optional(r.kernel.as_ref().and_then(|k| k.distance))
    }),
    Column::new("fixed_sense_distance", |r| optional(r.fixed_sense)),
    Column::new("guaranteed_upper", |r| optional(r.guaranteed)),
    Column::new("straight_below_kernel", |r| {
        r.straight_below_kernel.to_string()
    }),
    Column::new("paper_below_kernel", |r| r.paper_below_kernel.to_string()),
    Column::new("kernel_nodes", |r| optional(resolution(r).map(|x| x.nodes))),
    Column::new("kernel_angles", |r| {
        optional(resolution(r).map(|x| x.angles))
    }),
    Column::new("kernel_cell", |r| optional(resolution(r).map(|x| x.cell))),
    Column::degrees("kernel_angle_cell", |r| {
        optional(resolution(r).map(|x| x.angle_cell_deg))
    }),
    Column::new("kernel_time_step", |r| {
        optional(resolution(r).map(|x| x.time_step))
    }),
    Column::new("kernel_converged", |r| {
        optional(resolution(r).map(|x| x.converged))
    }),
];

/// The kernel's resolution at a point with a safe arc.
fn resolution(r: &PointComparison) -> Option<&crate::game::Resolution> {
    r.kernel.as_ref().and_then(|k| k.resolution.as_ref())
}

/// A number for people, `-` when absent.
fn human_or_dash(x: Option<f64>) -> String {
    x.map_or("-".to_string(), human)
}

/// An angle in radians, in degrees to a tenth, `-` when absent.
fn degrees_or_dash(x: Option<f64>) -> String {
    x.map_or("-".to_string(), |v| format!("{:.1}", v.to_degrees()))
}

/// The text columns of [`Comparison`].
pub const COMPARE_TEXT: &[Column<PointComparison>] = &[
    Column::new("#", |r| r.index.to_string()),
    Column::new("kind", |r| r.kind.name().to_string()),
    Column::new("x", |r| human(r.position[0])),
    Column::new("y", |r| human(r.position[1])),
    Column::degrees("h", |r| {
        degrees_or_dash(r.approach.map(|a| wrap_2pi(a.heading)))
    }),
    Column::degrees("φ", |r| {
        degrees_or_dash(r.approach.map(|a| wrap_2pi(a.rod_angle)))
    }),
    Column::degrees("Δ₊", |r| degrees_or_dash(r.rotation)),
    Column::new("straight", |r| {
        human_or_dash(r.straight.map(|s| s.distance))
    }),
    Column::new("L obs low", |r| {
        human_or_dash(r.obstacle.and_then(|o| o.lower))
    }),
    Column::new("L obs up", |r| {
        human_or_dash(r.obstacle.and_then(|o| o.upper))
    }),
    Column::new("paper", |r| human_or_dash(r.paper.map(|s| s.distance))),
    Column::new("antag. walls", |r| {
        human_or_dash(r.antagonistic.as_ref().map(|a| a.lower))
    }),
    Column::new("kernel L*", kernel_text),
    Column::new("fixed sense", |r| human_or_dash(r.fixed_sense)),
    Column::new("guaranteed", |r| human_or_dash(r.guaranteed)),
    Column::new("cell", |r| human_or_dash(resolution(r).map(|x| x.cell))),
    Column::new("below L*", |r| {
        match (r.straight_below_kernel, r.paper_below_kernel) {
            (true, true) => "straight, paper < L*",
            (true, false) => "straight < L*",
            (false, true) => "paper < L*",
            (false, false) => "",
        }
        .to_string()
    }),
];

/// L* for people: `∞ (no safe arc)` without a kernel, `> r` when the target wins on the
/// whole approach ray (which ends at r).
fn kernel_text(r: &PointComparison) -> String {
    match &r.kernel {
        None => "∞ (no safe arc)".to_string(),
        Some(k) => k.distance.map_or_else(
            || {
                r.approach
                    .map_or("∞".to_string(), |a| format!("> {}", human(a.ray)))
            },
            human,
        ),
    }
}

/// What the comparison echoes about its input.
#[derive(Serialize)]
struct CompareInput<'a> {
    problem: &'a str,
    file: &'a str,
    vt: f64,
    vo: f64,
    lss: f64,
    #[serde(serialize_with = "approach_name")]
    approach: &'a Approach,
}

/// `worst`, or `initial` for the file's `[initial]` configuration (the one the command line
/// gives as [`Approach::Given`]).
fn approach_name<S: Serializer>(a: &&Approach, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(match a {
        Approach::Worst => "worst",
        Approach::Given(_) => "initial",
    })
}

/// The document of `vigil game FILE --compare`.
#[derive(Serialize)]
struct CompareJson<'a> {
    input: CompareInput<'a>,
    points: Vec<PointJson<'a>>,
}

/// One row of the comparison in JSON. It differs from [`PointComparison`] in naming the
/// bound among walls `antagonistic_walls` ({lower, path, candidates}), in grouping the
/// free-space references as objects — `fixed_sense.distance`,
/// `guaranteed.upper`, the keys of `vigil game`'s document — and in giving Δ₊ in degrees.
#[derive(Serialize)]
struct PointJson<'a> {
    index: usize,
    kind: &'a EscapeKind,
    position: [f64; 2],
    safe_arcs_deg: &'a [[f64; 2]],
    approach: Option<&'a ApproachState>,
    rotation_deg: Option<f64>,
    straight: Option<&'a Rotation>,
    obstacle: Option<&'a ObstacleSummary>,
    paper: Option<&'a Rotation>,
    antagonistic_walls: Option<&'a WallAntagonistic>,
    kernel: Option<&'a KernelDistance>,
    fixed_sense: Distance,
    guaranteed: Upper,
    straight_below_kernel: bool,
    paper_below_kernel: bool,
}

/// `{"distance": …}`.
#[derive(Serialize)]
struct Distance {
    distance: Option<f64>,
}

/// `{"upper": …}`.
#[derive(Serialize)]
struct Upper {
    upper: Option<f64>,
}

impl<'a> From<&'a PointComparison> for PointJson<'a> {
    fn from(r: &'a PointComparison) -> Self {
        PointJson {
            index: r.index,
            kind: &r.kind,
            position: r.position,
            safe_arcs_deg: &r.safe_arcs_deg,
            approach: r.approach.as_ref(),
            rotation_deg: r.rotation.map(f64::to_degrees),
            straight: r.straight.as_ref(),
            obstacle: r.obstacle.as_ref(),
            paper: r.paper.as_ref(),
            antagonistic_walls: r.antagonistic.as_ref(),
            kernel: r.kernel.as_ref(),
            fixed_sense: Distance {
                distance: r.fixed_sense,
            },
            guaranteed: Upper {
                upper: r.guaranteed,
            },
            straight_below_kernel: r.straight_below_kernel,
            paper_below_kernel: r.paper_below_kernel,
        }
    }
}

impl Report for Comparison<'_> {
    fn text(&self, out: &mut dyn Write) -> io::Result<()> {
        let (p, k) = (self.problem, &self.problem.kinematics);
        writeln!(
            out,
            "{} ({}): Vt = {}, Vo = {}, Lss = {}; approach: {}",
            p.name,
            p.file,
            shown(k.vt()),
            shown(k.vo()),
            shown(k.lss()),
            match self.approach {
                Approach::Worst =>
                    "per escape point, the straight run with the largest straight-line L",
                Approach::Given(_) =>
                    "the [initial] rod configuration, straight at each escape point",
            }
        )?;
        write_text(out, COMPARE_TEXT, self.points)?;
        writeln!(
            out,
            "straight, paper: target running straight (as vigil decompose); kernel L*: any target path, with the file's obstacles;"
        )?;
        writeln!(
            out,
            "antag. walls: lower bound on L* among the walls (legal polylines vs a path-knowing observer, never below L obs low);"
        )?;
        writeln!(
            out,
            "fixed sense, guaranteed: free space, same rotation. Flagged: more than one cell below L*;\n\
             kernel L* > r: the target wins from every free start on the approach ray, which ends at r."
        )
    }

    fn csv(&self, out: &mut dyn Write) -> io::Result<()> {
        write_csv(out, COMPARE_CSV, self.points)
    }

    fn json(&self, out: &mut dyn Write) -> io::Result<()> {
        let (p, k) = (self.problem, &self.problem.kinematics);
        let doc = CompareJson {
            input: CompareInput {
                problem: &p.name,
                file: &p.file,
                vt: k.vt(),
                vo: k.vo(),
                lss: k.lss(),
                approach: self.approach,
            },
            points: self.points.iter().map(PointJson::from).collect(),
        };
        write_json(out, &doc)
    }
}
