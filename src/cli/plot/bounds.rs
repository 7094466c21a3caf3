//! `vigil plot bounds`: L against θ₁ (or θ₀) for several speed ratios.

use std::path::PathBuf;

use super::super::args::{parse_sweep, NumberList, ObserverArgs, SocpArgs};
use super::super::table::{self as table_cmd, chart};
use super::super::{write_figure, Failure};

/// The figure's file unless `--out` is given.
const OUT: &str = "plots/bounds.svg";

/// Arguments of `vigil plot bounds`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Speed ratios Vt/Vo, one colour each.
    #[arg(long, default_value_t = Args::default().ratio, value_parser = parse_sweep, allow_hyphen_values = true)]
    pub ratio: NumberList,
    /// Observer speed and rod length.
    #[command(flatten)]
    pub observer: ObserverArgs,
    /// Initial relative angles θ₀ in degrees (a list makes it the x axis when θ₁ is fixed).
    #[arg(long = "theta0-deg", default_value_t = Args::default().theta0_deg, value_parser = parse_sweep, allow_hyphen_values = true)]
    pub theta0_deg: NumberList,
    /// Final relative angles θ₁ in degrees.
    #[arg(long = "theta1-deg", default_value_t = Args::default().theta1_deg, value_parser = parse_sweep, allow_hyphen_values = true)]
    pub theta1_deg: NumberList,
    /// SOCP options.
    #[command(flatten)]
    pub socp: SocpArgs,
    /// Output SVG file.
    #[arg(long, default_value = OUT)]
    pub out: PathBuf,
}

impl Default for Args {
    /// The defaults of the command line.
    fn default() -> Self {
        Args {
            ratio: NumberList::of(&[0.1, 0.25, 0.5, 0.75, 0.9]),
            observer: ObserverArgs::default(),
            theta0_deg: NumberList::of(&[0.0]),
            theta1_deg: NumberList::range(0.0, 360.0, 5.0),
            socp: SocpArgs::default(),
            out: PathBuf::from(OUT),
        }
    }
}

/// Runs `vigil plot bounds`.
///
/// # Errors
/// See [`Failure`].
pub fn run(a: &Args) -> Result<(), Failure> {
    let sweep = table_cmd::Args {
        theta0_deg: a.theta0_deg.clone(),
        theta1_deg: a.theta1_deg.clone(),
        ratio: Some(a.ratio.clone()),
        vo: NumberList::of(&[a.observer.vo]),
        lss: NumberList::of(&[a.observer.lss]),
        socp: a.socp.clone(),
        no_game: true,
        ..table_cmd::Args::default()
    };
    let rows = sweep.rows()?;
    write_figure(&a.out, &chart(&rows, a.socp.headings)?)?;
    Ok(())
}
