//! `vigil plot environment`: the workspace with its regions, escape points and loci.

use std::path::PathBuf;

use vigil::decomposition::{self, ConditionSettings};
use vigil::geometry::RodConfig;
use vigil::plane::Vec2;
use vigil::plot;
use vigil::problem::Problem;

use super::super::args::{parse_finite, parse_rod, DecompositionArgs};
use super::super::{write_figure, Failure};
use super::{default_out, summary};

/// Arguments of `vigil plot environment`.
#[derive(Debug, clap::Args)]
#[command(mut_arg("samples_per_lss", |a| a.help(
    "Grid samples per rod length of the decomposition"
)))]
pub struct Args {
    /// Problem file (TOML).
    pub file: PathBuf,
    /// Draw the rod at this configuration: target X,Y and absolute rod angle in degrees.
    #[arg(long, value_name = "X,Y,DEG", value_parser = parse_rod, allow_hyphen_values = true)]
    pub rod: Option<(Vec2, f64)>,
    /// Rod angle (degrees) of the escape-distance loci (default: the `--rod` angle, else
    /// the file's `[initial] rod_angle_deg`; no loci when neither is given).
    #[arg(long = "locus-rod-deg", value_parser = parse_finite, allow_hyphen_values = true)]
    pub locus_rod_deg: Option<f64>,
    /// Sampling of the decomposition.
    #[command(flatten)]
    pub decomposition: DecompositionArgs,
    /// Output SVG file (default plots/environment-STEM.svg).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

impl Args {
    /// The figure of `file` with the command line's defaults.
    pub fn new(file: PathBuf) -> Self {
        Args {
            file,
            rod: None,
            locus_rod_deg: None,
            decomposition: DecompositionArgs::default(),
            out: None,
        }
    }
}

/// Runs `vigil plot environment`.
///
/// # Errors
/// See [`Failure`].
pub fn run(a: &Args) -> Result<(), Failure> {
    let problem = Problem::load(&a.file)?;
    let env = &problem.environment;
    let d = decomposition::decompose_with(env, &a.decomposition.settings())?;
    let points = decomposition::escape_points(env, &d, &problem.escape_points);
    let rod = match a.rod {
        Some((p, deg)) if !env.is_free(p, vigil::plane::radians(deg)) => {
            return Err(Failure::bad_flag(
                "rod",
                format!(
                    "must be a free rod (target in free space, rod crossing no obstacle) of {}",
                    a.file.display()
                ),
                format!("{},{},{}", p.x, p.y, deg),
            ))
        }
        Some((p, deg)) => Some(RodConfig::new(p, vigil::plane::radians(deg))),
        None => None,
    };
    let phi = a
        .locus_rod_deg
        .map(vigil::plane::radians)
        .or(rod.map(|r| r.phi))
        .or(problem.initial.and_then(|i| i.rod_angle));
    let conditions = ConditionSettings {
        bracket: false,
        ..ConditionSettings::default()
    };
    let loci = match phi {
        Some(phi) => decomposition::escape_loci(&problem.kinematics, &points, phi, &conditions)?,
        None => Vec::new(),
    };
    let k = &problem.kinematics;
    let title = format!(
        "{} — Vt = {}, Vo = {}, Lss = {}: {}",
        problem.name,
        plot::fmt_short(k.vt()),
        plot::fmt_short(k.vo()),
        plot::fmt_short(k.lss()),
        summary(&d)
    );
    let layers = plot::EnvironmentLayers {
        decomposition: &d,
        escape_points: &points,
        loci: &loci,
        rod,
    };
    let svg = plot::environment_chart(env, &layers, &title)?;
    write_figure(&default_out(&a.out, "environment", &a.file), &svg)?;
    Ok(())
}
