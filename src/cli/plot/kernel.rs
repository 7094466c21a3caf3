//! `vigil plot kernel`: a room's surveillance kernel — the fraction of rod angles kept per
//! target position, the decomposition's eliminated regions, and a φ-slice (kept or lost, or
//! the time to loss with `--slice time`).

use std::path::PathBuf;

use vigil::decomposition::{self, Decomposition};
use vigil::plot;
use vigil::problem::Problem;

use super::super::args::{parse_finite, DecompositionArgs, KernelArgs};
use super::super::{write_figure, Failure};
use super::default_out;

/// Arguments of `vigil plot kernel`.
#[derive(Debug, clap::Args)]
#[command(mut_arg("samples_per_lss", |a| a.help(
    "Grid samples per rod length of the decomposition"
)))]
pub struct Args {
    /// Problem file (TOML).
    pub file: PathBuf,
    /// Read the kernel from this file (written by `vigil synthesize --out`) instead of
    /// computing it.
    #[arg(long, value_name = "KERNEL")]
    pub kernel: Option<PathBuf>,
    /// The kernel's resolution (when computed; checked against the file when given).
    #[command(flatten)]
    pub grid: KernelArgs,
    /// Rod angle of the lower panel's slice, degrees (default: the file's `[initial]
    /// rod_angle_deg`, else the angle of the kernel's `start`, else 0).
    #[arg(long = "phi-deg", value_parser = parse_finite, allow_hyphen_values = true)]
    pub phi_deg: Option<f64>,
    /// What the lower panel shows at its rod angle: `kept` (kept, lost, blocked) or `time`
    /// (the time to loss T, 0 to T_max).
    #[arg(long, value_enum, default_value_t = SliceShows::Kept)]
    pub slice: SliceShows,
    /// Sampling of the decomposition.
    #[command(flatten)]
    pub decomposition: DecompositionArgs,
    /// Output SVG file (default plots/kernel-STEM.svg).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// What the lower panel of `vigil plot kernel` shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum SliceShows {
    /// Kept (V > τ), lost (rod free, V ≤ τ) and blocked target positions.
    Kept,
    /// The time to loss T in viridis from 0 to T_max (not lost within the horizon).
    Time,
}

impl Args {
    /// The figure of `file` with the command line's defaults.
    pub fn new(file: PathBuf) -> Self {
        Args {
            file,
            kernel: None,
            grid: KernelArgs::default(),
            phi_deg: None,
            slice: SliceShows::Kept,
            decomposition: DecompositionArgs::default(),
            out: None,
        }
    }
}

/// Runs `vigil plot kernel`.
///
/// # Errors
/// See [`Failure`].
pub fn run(a: &Args) -> Result<(), Failure> {
    let problem = Problem::load(&a.file)?;
    let d = decomposition::decompose_with(&problem.environment, &a.decomposition.settings())?;
    draw(a, &problem, &d)
}

/// Draws the figure of `problem` (loaded from `a.file`) with its decomposition `d`.
///
/// # Errors
/// See [`Failure`].
pub fn draw(a: &Args, problem: &Problem, d: &Decomposition) -> Result<(), Failure> {
    let kernel = a.grid.kernel(problem, a.kernel.as_deref())?;
    let phi = match a.phi_deg {
        Some(deg) => vigil::plane::radians(deg),
        None => problem
            .initial
            .and_then(|i| i.rod_angle)
            .or(kernel.start().map(|s| s.config.phi))
            .unwrap_or(0.0),
    };
    let r = kernel.resolution();
    let k = &problem.kinematics;
    let fraction = format!(
        "{} — Vt = {}, Vo = {}, Lss = {}: kept {:.1} % of free states",
        problem.name,
        plot::fmt_short(k.vt()),
        plot::fmt_short(k.vo()),
        plot::fmt_short(k.lss()),
        100.0 * kernel.kept_fraction(),
    );
    let (shows, what) = match a.slice {
        SliceShows::Kept => (plot::KernelSlice::Kept, "φ-slice"),
        SliceShows::Time => (
            plot::KernelSlice::TimeToLoss,
            "time to loss T at the φ-slice",
        ),
    };
    let slice = format!(
        "{what} at {}° (node nearest {}°; cell {}, {} angles) — {}",
        plot::fmt_short(kernel.slice_angle(phi).to_degrees()),
        plot::fmt_short(phi.to_degrees()),
        plot::fmt_short(r.cell),
        r.angles,
        d.decision.name(),
    );
    let titles = plot::KernelTitles {
        fraction: &fraction,
        slice: &slice,
    };
    let svg = plot::kernel_chart(&problem.environment, &kernel, d, phi, shows, titles)?;
    write_figure(&default_out(&a.out, "kernel", &a.file), &svg)?;
    Ok(())
}
