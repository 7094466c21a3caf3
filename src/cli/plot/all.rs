//! `vigil plot all`: every committed figure, each built from its command's `Args` with the
//! command line's defaults.

use std::path::{Path, PathBuf};

use vigil::decomposition::{self, Decision};
use vigil::problem::Problem;

use vigil::plane::Vec2;

use super::super::args::{Adversary, NumberList, RunArgs};
use super::super::table::{self as table_cmd, chart};
use super::super::{write_figure, Failure};
use super::table::QuantityArg;
use super::{bounds, convergence, diffdrive, environment, graph, kernel, table, trajectory};

/// Arguments of `vigil plot all`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Directory the figures are written to.
    #[arg(long, default_value = "plots")]
    pub out: PathBuf,
    /// Directory of the problem files the map figures are drawn from.
    #[arg(long, default_value = "problems")]
    pub problems: PathBuf,
}

/// The seed's three examples (Figs 6–8) with the rod drawn on their maps: target X,Y and
/// rod angle in degrees.
const MAPS: [(&str, (f64, f64), f64); 3] = [
    ("convex-corner", (4.3, 3.0), 0.0),
    ("nonconvex-corner", (3.0, 2.5), 90.0),
    ("rectangle", (2.5, 0.8), 0.0),
];

/// Runs `vigil plot all`.
///
/// # Errors
/// See [`Failure`].
pub fn run(a: &Args) -> Result<(), Failure> {
    let out = |name: &str| a.out.join(name);
    let problem = |stem: &str| a.problems.join(format!("{stem}.toml"));
    // The main job's figure: `vigil table`'s sweep, without printing its table.
    let main = table_cmd::Args::default();
    let svg = chart(&main.rows()?, main.socp.headings)?;
    write_figure(&out("escape-distance.svg"), &svg)?;
    bounds::run(&bounds::Args {
        out: out("bounds.svg"),
        ..bounds::Args::default()
    })?;
    for (quantity, name) in [
        (QuantityArg::Tightening, "heatmap-tightening.svg"),
        (QuantityArg::Distance, "heatmap-distance.svg"),
    ] {
        table::run(&table::Args {
            quantity,
            out: Some(out(name)),
            ..table::Args::default()
        })?;
    }
    // Where the paper's number is beaten (lstar_lower / paper), on a 30° grid: each cell
    // is an antagonistic search, about a tenth of a second.
    table::run(&table::Args {
        quantity: QuantityArg::Unsafe,
        theta0_deg: NumberList::range(-180.0, 180.0, 30.0),
        theta1_deg: NumberList::range(-180.0, 180.0, 30.0),
        out: Some(out("unsafe.svg")),
        ..table::Args::default()
    })?;
    convergence::run(&convergence::Args {
        out: out("convergence.svg"),
        ..convergence::Args::default()
    })?;
    for (stem, (x, y), deg) in MAPS {
        environment::run(&environment::Args {
            rod: Some((Vec2::new(x, y), deg)),
            out: Some(out(&format!("environment-{stem}.svg"))),
            ..environment::Args::new(problem(stem))
        })?;
        graph::run(&graph::Args {
            out: Some(out(&format!("graph-{stem}.svg"))),
            ..graph::Args::new(problem(stem))
        })?;
    }
    trajectory::run(&trajectory::Args {
        run: RunArgs {
            target_path: Some("out-of-the-room".into()),
            ..RunArgs::new(problem("open-room"))
        },
        out: Some(out("trajectory-open-room.svg")),
    })?;
    // A random target in the pillar room: every motion, and an escape near a pillar corner
    // (the straight-line trigger is not safe against a curving target).
    trajectory::run(&trajectory::Args {
        run: RunArgs {
            adversary: Some(Adversary::Random),
            duration: 22.0,
            ..RunArgs::new(problem("pillar"))
        },
        out: Some(out("trajectory-pillar-random.svg")),
    })?;
    diffdrive::run(&diffdrive::Args {
        out: out("diffdrive.svg"),
        ..diffdrive::Args::default()
    })?;
    kernels(a)
}

/// The kernel figure of every problem file in `--problems` (in name order) whose
/// decomposition says a strategy may exist, at the default resolution: one kernel
/// computation and one decomposition per file.
///
/// # Errors
/// See [`Failure`].
fn kernels(a: &Args) -> Result<(), Failure> {
    for file in problem_files(&a.problems)? {
        let problem = Problem::load(&file)?;
        let args = kernel::Args::new(file.clone());
        let d =
            decomposition::decompose_with(&problem.environment, &args.decomposition.settings())?;
        if matches!(d.decision, Decision::NoStrategy { .. }) {
            continue;
        }
        let stem = file
            .file_stem()
            .map_or("problem".into(), |s| s.to_string_lossy());
        let args = kernel::Args {
            out: Some(a.out.join(format!("kernel-{stem}.svg"))),
            ..args
        };
        kernel::draw(&args, &problem, &d)?;
    }
    Ok(())
}

/// The `.toml` files in `dir`, sorted by name.
///
/// # Errors
/// [`Failure::Usage`] (`--problems`) when `dir` cannot be read.
fn problem_files(dir: &Path) -> Result<Vec<PathBuf>, Failure> {
    let entries = std::fs::read_dir(dir).map_err(|e| {
        Failure::bad_flag(
            "problems",
            format!("must be a readable directory ({e})"),
            dir.display(),
        )
    })?;
    let mut files: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    Ok(files)
}
