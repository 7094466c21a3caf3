//! `vigil table`: escape distances over sweeps of angles and speeds; also the rows and the
//! figure of `vigil plot bounds` and of `plot all`'s main figure.

use vigil::game::BracketSettings;
use vigil::plot;
use vigil::progress::Progress;
use vigil::report::{self, engine::Table};
use vigil::table::{self, Row, Sweep, TargetSpeeds, DEFAULT_RATIOS};
use vigil::Error;

use super::args::{parse_sweep, NumberList, OutputArgs, SocpArgs, SvgArgs};
use super::progress::Bar;
use super::{to_stdout, write_file, Failure};

/// Sweeps of at least this many rows show a progress bar.
const BAR_ROWS: usize = 200;

/// With the L* columns, sweeps of at least this many rows show a progress bar.
const LSTAR_BAR_ROWS: usize = 10;

/// Arguments of `vigil table`. Each sweep is a comma-separated list of items, each a VALUE
/// or an inclusive range START:STOP:STEP.
#[derive(Debug, Clone, clap::Args)]
#[command(mut_arg("svg", |a| a.help(
    "Also draw L against θ₁ (or θ₀) for each parameter set to this SVG file"
)))]
pub struct Args {
    /// Initial relative angles θ₀ in degrees.
    #[arg(long = "theta0-deg", default_value_t = Args::default().theta0_deg, value_parser = parse_sweep, allow_hyphen_values = true)]
    pub theta0_deg: NumberList,
    /// Final relative angles θ₁ in degrees.
    #[arg(long = "theta1-deg", default_value_t = Args::default().theta1_deg, value_parser = parse_sweep, allow_hyphen_values = true)]
    pub theta1_deg: NumberList,
    /// Speed ratios Vt/Vo in (0, 1), each used with every `--vo` (default 0.25,0.5,0.75,0.9
    /// unless `--vt` is given).
    #[arg(long, value_parser = parse_sweep, conflicts_with = "vt", allow_hyphen_values = true)]
    pub ratio: Option<NumberList>,
    /// Target speeds Vt (instead of `--ratio`).
    #[arg(long, value_parser = parse_sweep, allow_hyphen_values = true)]
    pub vt: Option<NumberList>,
    /// Observer speeds Vo.
    #[arg(long, default_value_t = Args::default().vo, value_parser = parse_sweep, allow_hyphen_values = true)]
    pub vo: NumberList,
    /// Rod lengths Lss.
    #[arg(long, default_value_t = Args::default().lss, value_parser = parse_sweep, allow_hyphen_values = true)]
    pub lss: NumberList,
    /// SOCP options.
    #[command(flatten)]
    pub socp: SocpArgs,
    /// Leave out the bracket on L* (the distance against every target path): only the
    /// straight-line numbers, much faster.
    #[arg(long = "no-game")]
    pub no_game: bool,
    /// The figure.
    #[command(flatten)]
    pub svg: SvgArgs,
    /// Output format.
    #[command(flatten)]
    pub output: OutputArgs,
}

impl Default for Args {
    /// The defaults of the command line.
    fn default() -> Self {
        Args {
            theta0_deg: NumberList::of(&[0.0]),
            theta1_deg: NumberList::range(15.0, 360.0, 15.0),
            ratio: None,
            vt: None,
            vo: NumberList::of(&[1.0]),
            lss: NumberList::of(&[1.0]),
            socp: SocpArgs::default(),
            no_game: false,
            svg: SvgArgs::default(),
            output: OutputArgs::default(),
        }
    }
}

impl Args {
    /// The library's sweep.
    fn sweep(&self) -> Sweep {
        let target = match (&self.vt, &self.ratio) {
            (Some(vt), _) => TargetSpeeds::Speeds(vt.values().to_vec()),
            (None, Some(r)) => TargetSpeeds::Ratios(r.values().to_vec()),
            (None, None) => TargetSpeeds::Ratios(DEFAULT_RATIOS.to_vec()),
        };
        Sweep {
            target,
            vo: self.vo.values().to_vec(),
            lss: self.lss.values().to_vec(),
            theta0_deg: self.theta0_deg.values().to_vec(),
            theta1_deg: self.theta1_deg.values().to_vec(),
        }
    }

    /// Validates the sweep and computes its rows (with a progress bar for long sweeps).
    ///
    /// # Errors
    /// See [`Failure`].
    pub fn rows(&self) -> Result<Vec<Row>, Failure> {
        let inputs = self.sweep().inputs()?;
        let settings = self.socp.settings();
        let lstar = BracketSettings::default();
        let compute = |progress: Option<&dyn Progress>| {
            if self.no_game {
                table::compute(&inputs, &settings, progress)
            } else {
                table::compute_lstar(&inputs, &settings, &lstar, progress)
            }
        };
        // The L* columns take about a tenth of a second per row: a bar from a few rows.
        let bar_rows = if self.no_game {
            BAR_ROWS
        } else {
            LSTAR_BAR_ROWS
        };
        let rows = if inputs.len() >= bar_rows {
            let bar = Bar::new("rows");
            let rows = compute(Some(&bar));
            bar.finish();
            rows
        } else {
            compute(None)
        };
        Ok(rows?)
    }
}

/// Runs `vigil table`.
///
/// # Errors
/// See [`Failure`].
pub fn run(a: &Args) -> Result<(), Failure> {
    let rows = a.rows()?;
    if let Some(path) = &a.svg.svg {
        write_file(path, chart(&rows, a.socp.headings)?.as_bytes())?;
    }
    to_stdout(|out| report::write(out, &Table(&rows), a.output.format()))
}

/// The figure of `rows`: L against θ₁ (or θ₀); `headings` is the SOCPs' N.
///
/// # Errors
/// As [`plot::table_chart`].
pub fn chart(rows: &[Row], headings: usize) -> Result<String, Error> {
    plot::table_chart(rows, &chart_title(rows, headings))
}

/// The chart's title: the parameters every row shares, and N.
fn chart_title(rows: &[Row], n: usize) -> String {
    let one = |f: fn(&Row) -> f64, name: &str, unit: &str| -> Option<String> {
        let v = f(&rows[0]);
        rows.iter()
            .all(|r| f(r) == v)
            .then(|| format!("{name} = {}{unit}", plot::fmt_short(v)))
    };
    let fixed: Vec<String> = [
        one(|r| r.vo, "Vo", ""),
        one(|r| r.lss, "Lss", ""),
        one(|r| r.theta0_deg, "θ₀", "°"),
    ]
    .into_iter()
    .flatten()
    .collect();
    if rows.iter().all(|r| r.lstar.is_some()) {
        format!(
            "Escape distance — {}; safe against every target path: the band's top",
            fixed.join(", ")
        )
    } else {
        format!(
            "Escape distance, target running straight — {}, SOCP N = {n}",
            fixed.join(", ")
        )
    }
}
