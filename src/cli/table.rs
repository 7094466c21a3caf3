//! `vigil table`: escape distances over sweeps of angles and speeds; also the rows and the
//! figure of `vigil plot bounds` and of `plot all`'s main figure; with a problem file, the
//! table among its obstacles (`table_file`).

use std::path::PathBuf;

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
    /// Problem file (TOML): the escape-distance table among its obstacles, per escape point,
    /// approach heading and rod angle (the free-space sweep flags do not apply).
    pub file: Option<PathBuf>,
    /// With FILE: the escape points (indices as `vigil decompose` numbers them), default all.
    #[arg(long, value_delimiter = ',', requires = "file")]
    pub point: Vec<usize>,
    /// With FILE: approach headings in degrees (the target runs at the point along this
    /// heading).
    #[arg(long = "heading-deg", value_parser = parse_sweep, allow_hyphen_values = true, requires = "file")]
    pub heading_deg: Option<NumberList>,
    /// With FILE: absolute rod angles in degrees at the start.
    #[arg(long = "rod-deg", value_parser = parse_sweep, allow_hyphen_values = true, requires = "file")]
    pub rod_deg: Option<NumberList>,
    /// With FILE and --format json: add each row's upper schedule.
    #[arg(long, requires = "file")]
    pub schedule: bool,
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
            file: None,
            point: Vec::new(),
            heading_deg: None,
            rod_deg: None,
            schedule: false,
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
    if let Some(file) = &a.file {
        return run_file(a, file);
    }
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

/// Default approach headings of `vigil table FILE` (degrees): every 15°.
const FILE_HEADINGS: (f64, f64, f64) = (0.0, 345.0, 15.0);

/// Default rod angles of `vigil table FILE` (degrees): every 30°.
const FILE_RODS: (f64, f64, f64) = (0.0, 330.0, 30.0);

/// `vigil table FILE`: the table among the file's obstacles.
///
/// # Errors
/// See [`Failure`].
fn run_file(a: &Args, file: &std::path::Path) -> Result<(), Failure> {
    use vigil::decomposition::{self, DecompositionSettings};
    use vigil::obstacle::{table as obs, ObstacleSettings, Scene};
    if a.schedule && a.output.format() != report::Format::Json {
        return Err(Failure::Usage("--schedule needs --format json".into()));
    }
    let problem = vigil::problem::Problem::load(file)?;
    let env = &problem.environment;
    let d = decomposition::decompose_with(env, &DecompositionSettings::default())?;
    let points = decomposition::escape_points(env, &d, &problem.escape_points);
    let chosen: Vec<usize> = if a.point.is_empty() {
        (0..points.len()).collect()
    } else {
        a.point.clone()
    };
    if let Some(bad) = chosen.iter().find(|&&i| i >= points.len()) {
        return Err(Failure::Usage(format!(
            "--point {bad}: {} has {} escape points (0 to {})",
            file.display(),
            points.len(),
            points.len().saturating_sub(1)
        )));
    }
    let list = |l: &Option<NumberList>, (a0, a1, st): (f64, f64, f64)| {
        l.clone().unwrap_or_else(|| NumberList::range(a0, a1, st))
    };
    let (headings, rods) = (
        list(&a.heading_deg, FILE_HEADINGS),
        list(&a.rod_deg, FILE_RODS),
    );
    let mut inputs: Vec<obs::RowInput> = Vec::new();
    for &point in &chosen {
        for &heading_deg in headings.values() {
            for &rod_deg in rods.values() {
                inputs.push(obs::RowInput {
                    point,
                    heading_deg,
                    rod_deg,
                });
            }
        }
    }
    if inputs.len() > vigil::table::MAX_ROWS {
        return Err(Failure::Usage(format!(
            "{} rows: at most {} (fewer points, headings or rod angles)",
            inputs.len(),
            vigil::table::MAX_ROWS
        )));
    }
    let settings = ObstacleSettings {
        headings: a.socp.headings,
        ..ObstacleSettings::default()
    };
    let scene = Scene::new(env, &problem.kinematics)?;
    let rows = if inputs.len() >= LSTAR_BAR_ROWS {
        let bar = Bar::new("rows");
        let rows = obs::compute(&scene, &points, &inputs, &settings, Some(&bar));
        bar.finish();
        rows
    } else {
        obs::compute(&scene, &points, &inputs, &settings, None)
    }?;
    if let Some(path) = &a.svg.svg {
        write_file(
            path,
            file_chart(&rows, &problem.name, rods.values()[0])?.as_bytes(),
        )?;
    }
    let t = obs::Table {
        rows: &rows,
        schedule: a.schedule,
    };
    to_stdout(|out| report::write(out, &t, a.output.format()))
}

/// The figure of `vigil table FILE`: per escape point, L_obs (upper) and the free-space L
/// against the approach heading, at the first rod angle.
///
/// # Errors
/// As [`plot::obstacle_chart`].
fn file_chart(rows: &[vigil::obstacle::table::Row], name: &str, rod: f64) -> Result<String, Error> {
    let mut series: Vec<plot::ObstacleSeries> = Vec::new();
    for r in rows.iter().filter(|r| r.rod_deg == rod) {
        if series
            .last()
            .is_none_or(|s| s.label != format!("point {}", r.point))
        {
            series.push(plot::ObstacleSeries {
                label: format!("point {}", r.point),
                points: Vec::new(),
            });
        }
        if let Some(s) = series.last_mut() {
            s.points
                .push((r.heading_deg, r.free_distance, r.obstacle_upper()));
        }
    }
    let title = format!("{name}: escape distance against the approach heading, rod at {rod}°");
    plot::obstacle_chart(&series, &title)
}
