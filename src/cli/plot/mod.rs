//! `vigil plot`: the figures, one module per figure, and `plot all`, which redraws every
//! committed figure.

pub mod all;
pub mod bounds;
pub mod convergence;
pub mod diffdrive;
pub mod environment;
pub mod graph;
pub mod kernel;
pub mod table;
pub mod trajectory;

use std::path::{Path, PathBuf};

use clap::Subcommand;
use vigil::decomposition::Decomposition;

use super::Failure;

/// Arguments of `vigil plot`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Which figure.
    #[command(subcommand)]
    pub chart: Command,
}

/// The figures.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// L against θ₁ (or θ₀) for several Vt/Vo: paper bound dashed, exact minimum solid, SOCP
    /// bracket shaded.
    Bounds(bounds::Args),
    /// A heat map over (θ₀, θ₁) of the exact escape distance, the paper's, or their ratio.
    Table(table::Args),
    /// The SOCP bracket's relative errors against N on log–log axes, with fitted orders.
    Convergence(convergence::Args),
    /// The environment: boundary, obstacles, regions shaded, region boundaries, escape
    /// points, escape-distance loci and optionally a rod.
    Environment(environment::Args),
    /// The cell adjacency graph before and after the elimination of escapable cells.
    Graph(graph::Args),
    /// A room's surveillance kernel: the fraction of rod angles kept per target position,
    /// the decomposition's eliminated regions, and a φ-slice.
    Kernel(kernel::Args),
    /// A simulation's trajectories with rod snapshots and the motion coloured along the path
    /// (the run is set up as by `vigil simulate`).
    Trajectory(trajectory::Args),
    /// The differential-drive observer: control ellipse with its projections, and the
    /// admissible wheel–rod angles.
    Diffdrive(diffdrive::Args),
    /// Redraws every committed figure into a directory.
    All(all::Args),
}

/// Runs `vigil plot`.
///
/// # Errors
/// See [`Failure`].
pub fn run(a: &Args) -> Result<(), Failure> {
    match &a.chart {
        Command::Bounds(a) => bounds::run(a),
        Command::Table(a) => table::run(a),
        Command::Convergence(a) => convergence::run(a),
        Command::Environment(a) => environment::run(a),
        Command::Graph(a) => graph::run(a),
        Command::Kernel(a) => kernel::run(a),
        Command::Trajectory(a) => trajectory::run(a),
        Command::Diffdrive(a) => diffdrive::run(a),
        Command::All(a) => all::run(a),
    }
}

/// `out`, or `plots/KIND-STEM.svg` for the problem `file`.
fn default_out(out: &Option<PathBuf>, kind: &str, file: &Path) -> PathBuf {
    out.clone().unwrap_or_else(|| {
        let stem = file
            .file_stem()
            .map_or("problem".into(), |s| s.to_string_lossy());
        PathBuf::from(format!("plots/{kind}-{stem}.svg"))
    })
}

/// The decomposition's counts and decision, for titles.
fn summary(d: &Decomposition) -> String {
    format!(
        "{} regions, {} cells, {} escapable: {}",
        d.regions.len(),
        d.cells.len(),
        d.escapable(),
        d.decision.name()
    )
}
