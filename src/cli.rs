//! The `vigil` command line: argument definitions (clap derive), number and range parsing,
//! and the mapping of errors to one-line messages and exit codes (2 for bad input, 1 for a
//! failure of the machinery). Results go to stdout, progress and errors to stderr.

use std::fs;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};

use crate::decomposition::{self, report as dreport, ConditionSettings, DecompositionSettings};
use crate::error::Error;
use crate::geometry::RodConfig;
use crate::path::Vec2;
use crate::plot;
use crate::problem::Problem;
use crate::report::{self, Format};
use crate::socp::{LinearSolver, SocpSettings, MAX_HEADINGS};
use crate::table::{self, RowInput, MAX_ROWS};

/// Command-line interface of vigil.
#[derive(Debug, Parser)]
#[command(
    name = "vigil",
    version,
    about = "Surveillance strategies for a robot observer that keeps a moving target in view at a fixed distance",
    long_about = None
)]
pub struct Cli {
    /// What to compute.
    #[command(subcommand)]
    pub command: Command,
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Escape distance of one rotation: the paper's bound, the exact straight-line minimum and
    /// the SOCP bracket.
    Bound(BoundArgs),
    /// A table of escape distances over sweeps of angles and speeds (default: θ₀ = 0°, θ₁ from
    /// 15° to 360°, Vt/Vo ∈ {0.25, 0.5, 0.75, 0.9}, Vo = Lss = 1).
    Table(TableArgs),
    /// The free rod angles at one target position of a problem file, with what the rod
    /// touches at each arc's ends.
    Arcs(ArcsArgs),
    /// The cell decomposition of a problem file: regions, cells, recursive elimination of
    /// escapable cells, the decision of Proposition 1 and the escape points; with a rod
    /// configuration (flags or the file's `[initial]`), the second and third conditions.
    Decompose(DecomposeArgs),
}

/// Arguments of `vigil arcs`.
#[derive(Debug, Args)]
pub struct ArcsArgs {
    /// Problem file (TOML).
    pub file: PathBuf,
    /// Target position X,Y.
    #[arg(long, value_name = "X,Y", value_parser = parse_point, allow_hyphen_values = true)]
    pub at: Vec2,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
}

/// Arguments of `vigil decompose`.
#[derive(Debug, Args)]
pub struct DecomposeArgs {
    /// Problem file (TOML).
    pub file: PathBuf,
    /// Grid samples per rod length along each axis.
    #[arg(long, default_value_t = DecompositionSettings::default().samples_per_lss, value_parser = parse_finite)]
    pub samples_per_lss: f64,
    /// Target position X,Y of a rod configuration to assess (with --rod-angle-deg; default:
    /// the file's `[initial]` when it has a rod angle).
    #[arg(long, value_name = "X,Y", value_parser = parse_point, allow_hyphen_values = true)]
    pub at: Option<Vec2>,
    /// Absolute rod angle φ of that configuration, in degrees (with --at).
    #[arg(long = "rod-angle-deg", value_parser = parse_finite, allow_hyphen_values = true)]
    pub rod_angle_deg: Option<f64>,
    /// With --format json and a rod configuration, also export each escape point's
    /// escape-distance locus (exact and SOCP bracket, every 5°).
    #[arg(long)]
    pub loci: bool,
    /// SOCP options for the escape distances.
    #[command(flatten)]
    pub socp: SocpArgs,
    /// Output format (table or json).
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
}

/// Linear solver inside Clarabel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SolverChoice {
    /// QDLDL (built in).
    Qdldl,
    /// faer sparse LDLᵀ (needs the `faer-backend` feature).
    Faer,
}

impl From<SolverChoice> for LinearSolver {
    fn from(c: SolverChoice) -> Self {
        match c {
            SolverChoice::Qdldl => LinearSolver::Qdldl,
            SolverChoice::Faer => LinearSolver::Faer,
        }
    }
}

/// Options of the SOCP layer shared by several commands.
#[derive(Debug, Clone, Args)]
pub struct SocpArgs {
    /// Number of heading steps N of the SOCPs.
    #[arg(long, default_value_t = 256, value_parser = parse_headings)]
    pub headings: usize,
    /// Linear solver inside Clarabel.
    #[arg(long, value_enum, default_value_t = SolverChoice::Qdldl)]
    pub linear_solver: SolverChoice,
}

impl SocpArgs {
    fn settings(&self) -> SocpSettings {
        SocpSettings {
            headings: self.headings,
            linear_solver: self.linear_solver.into(),
            ..SocpSettings::default()
        }
    }
}

/// Arguments of `vigil bound`.
#[derive(Debug, Args)]
pub struct BoundArgs {
    /// Target speed Vt (> 0).
    #[arg(long, value_parser = parse_finite)]
    pub vt: f64,
    /// Observer speed Vo (> Vt).
    #[arg(long, value_parser = parse_finite)]
    pub vo: f64,
    /// Rod (surveillance) length Lss (> 0).
    #[arg(long, value_parser = parse_finite)]
    pub lss: f64,
    /// Initial relative angle θ₀ between the target's velocity and the rod's positive tangent,
    /// in degrees.
    #[arg(long = "theta0-deg", value_parser = parse_finite, allow_hyphen_values = true)]
    pub theta0_deg: f64,
    /// Final relative angle θ₁ in degrees (reached mod 360°).
    #[arg(long = "theta1-deg", value_parser = parse_finite, allow_hyphen_values = true)]
    pub theta1_deg: f64,
    /// SOCP options.
    #[command(flatten)]
    pub socp: SocpArgs,
    /// With `--format json`, include the upper schedule's nodes (heading, arrival, departure).
    #[arg(long)]
    pub schedule: bool,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
}

/// Arguments of `vigil table`. Each sweep is a comma-separated list of items, each a VALUE
/// or an inclusive range START:STOP:STEP.
#[derive(Debug, Args)]
pub struct TableArgs {
    /// Initial relative angles θ₀ in degrees.
    #[arg(long = "theta0-deg", default_value = "0", value_parser = parse_sweep, allow_hyphen_values = true)]
    pub theta0_deg: Sweep,
    /// Final relative angles θ₁ in degrees.
    #[arg(long = "theta1-deg", default_value = "15:360:15", value_parser = parse_sweep, allow_hyphen_values = true)]
    pub theta1_deg: Sweep,
    /// Speed ratios Vt/Vo in (0, 1), each used with every `--vo` (default 0.25,0.5,0.75,0.9
    /// unless `--vt` is given).
    #[arg(long, value_parser = parse_sweep, conflicts_with = "vt")]
    pub ratio: Option<Sweep>,
    /// Target speeds Vt (instead of `--ratio`).
    #[arg(long, value_parser = parse_sweep)]
    pub vt: Option<Sweep>,
    /// Observer speeds Vo.
    #[arg(long, default_value = "1", value_parser = parse_sweep)]
    pub vo: Sweep,
    /// Rod lengths Lss.
    #[arg(long, default_value = "1", value_parser = parse_sweep)]
    pub lss: Sweep,
    /// SOCP options.
    #[command(flatten)]
    pub socp: SocpArgs,
    /// Also draw L against θ₁ (or θ₀) for each parameter set to this SVG file.
    #[arg(long, value_name = "FILE")]
    pub svg: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
}

/// A list of numbers given as `a,b,START:STOP:STEP,...`.
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep(pub Vec<f64>);

/// Parses a point `X,Y` of finite numbers.
///
/// # Errors
/// A message for clap when the text is not two comma-separated finite numbers.
pub fn parse_point(s: &str) -> Result<Vec2, String> {
    match s.split(',').collect::<Vec<_>>().as_slice() {
        [x, y] => Ok(Vec2::new(parse_finite(x)?, parse_finite(y)?)),
        _ => Err(format!("`{s}` is not a point X,Y")),
    }
}

/// Parses a finite number (rejects NaN and ±∞).
///
/// # Errors
/// A message for clap when the text is not a finite number.
pub fn parse_finite(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("`{s}` is not a number"))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("must be a finite number, got `{s}`"))
    }
}

fn parse_headings(s: &str) -> Result<usize, String> {
    let n: usize = s
        .trim()
        .parse()
        .map_err(|_| format!("`{s}` is not a whole number"))?;
    if n == 0 || n > MAX_HEADINGS {
        return Err(format!("must be between 1 and {MAX_HEADINGS}, got {n}"));
    }
    Ok(n)
}

/// Parses a sweep: comma-separated VALUE or START:STOP:STEP items (STOP included when it
/// lies on the grid, up to rounding).
///
/// # Errors
/// A message for clap for empty lists or items, malformed numbers, NaN or infinities, a
/// zero step, a range that holds no value (STOP on the wrong side of START) or more than
/// [`MAX_ROWS`] values.
pub fn parse_sweep(s: &str) -> Result<Sweep, String> {
    let mut out = Vec::new();
    if s.trim().is_empty() {
        return Err("empty list".into());
    }
    for item in s.split(',') {
        let parts: Vec<&str> = item.split(':').collect();
        match parts.as_slice() {
            [v] => out.push(parse_finite(v)?),
            [a, b, c] => {
                let (start, stop, step) = (parse_finite(a)?, parse_finite(b)?, parse_finite(c)?);
                if step == 0.0 {
                    return Err(format!("range `{item}` has a zero step"));
                }
                let span = (stop - start) / step;
                if span < -1e-9 {
                    return Err(format!(
                        "range `{item}` is empty (STOP lies before START in the direction of STEP)"
                    ));
                }
                let count = (span + 1e-9).floor() + 1.0;
                if count > MAX_ROWS as f64 {
                    return Err(format!("range `{item}` has more than {MAX_ROWS} values"));
                }
                for k in 0..count as usize {
                    let v = start + step * k as f64;
                    // Snap the range's rounding noise (0.1 + 2·0.1 → 0.3).
                    let snapped = (v * 1e9).round() / 1e9;
                    out.push(if v.abs() < 1e6 { snapped } else { v });
                }
            }
            _ => return Err(format!("`{item}` is neither VALUE nor START:STOP:STEP")),
        }
        if out.len() > MAX_ROWS {
            return Err(format!("more than {MAX_ROWS} values"));
        }
    }
    Ok(Sweep(out))
}

/// Names of parameters that are also flags, so library errors can point at the flag.
const FLAGS: &[&str] = &[
    "vt",
    "vo",
    "lss",
    "headings",
    "theta0-deg",
    "theta1-deg",
    "ratio",
    "rows",
    "samples-per-lss",
    "rod-angle-deg",
];

/// One-line message for an error.
pub fn describe(e: &Error) -> String {
    match e {
        Error::InvalidParameter { name, rule, value } if FLAGS.contains(&name.as_str()) => {
            format!("--{name} {rule} (got {value})")
        }
        other => other.to_string(),
    }
}

/// Runs the command line: parses `std::env::args`, runs the command, prints errors.
pub fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(
                e.kind(),
                ErrorKind::DisplayHelp
                    | ErrorKind::DisplayVersion
                    | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
            ) {
                let _ = e.print();
                return if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
                    ExitCode::from(2)
                } else {
                    ExitCode::SUCCESS
                };
            }
            // One line: clap's first line names the flag and the rule.
            let text = e.render().to_string();
            let first = text.lines().next().unwrap_or("error: bad arguments");
            eprintln!("vigil: {}", first.trim_start_matches("error: ").trim());
            return ExitCode::from(2);
        }
    };
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Vigil(e)) => {
            eprintln!("vigil: {}", describe(&e));
            ExitCode::from(if e.is_input_error() { 2 } else { 1 })
        }
        Err(Failure::Usage(msg)) => {
            eprintln!("vigil: {msg}");
            ExitCode::from(2)
        }
        Err(Failure::Output(e)) if e.kind() == io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
        Err(Failure::Output(e)) => {
            eprintln!("vigil: writing output failed: {e}");
            ExitCode::from(1)
        }
    }
}

/// Why a command did not finish.
#[derive(Debug)]
pub enum Failure {
    /// An error of the library.
    Vigil(Error),
    /// A bad combination of arguments that clap cannot see.
    Usage(String),
    /// Writing to stdout failed.
    Output(io::Error),
}

impl From<Error> for Failure {
    fn from(e: Error) -> Self {
        Failure::Vigil(e)
    }
}

impl From<io::Error> for Failure {
    fn from(e: io::Error) -> Self {
        Failure::Output(e)
    }
}

/// Runs a parsed command line.
///
/// # Errors
/// See [`Failure`].
pub fn run(cli: Cli) -> Result<(), Failure> {
    match cli.command {
        Command::Bound(a) => bound(a),
        Command::Table(a) => table(a),
        Command::Arcs(a) => arcs(a),
        Command::Decompose(a) => decompose(a),
    }
}

fn stdout_writer() -> BufWriter<io::Stdout> {
    BufWriter::new(io::stdout())
}

fn bound(a: BoundArgs) -> Result<(), Failure> {
    let input = RowInput {
        vt: a.vt,
        vo: a.vo,
        lss: a.lss,
        theta0_deg: a.theta0_deg,
        theta1_deg: a.theta1_deg,
    };
    let e = table::evaluate(&input, &a.socp.settings())?;
    let mut out = stdout_writer();
    report::write_bound(&mut out, &e, a.format, a.schedule)?;
    out.flush()?;
    Ok(())
}

/// The rows of a table sweep, in output order: speeds outermost, then Lss, θ₀, θ₁.
fn table_inputs(a: &TableArgs) -> Result<Vec<RowInput>, Failure> {
    let mut speeds: Vec<(f64, f64)> = Vec::new();
    match (&a.vt, &a.ratio) {
        (Some(vt), _) => {
            for &vt in &vt.0 {
                for &vo in &a.vo.0 {
                    speeds.push((vt, vo));
                }
            }
        }
        (None, ratio) => {
            let default = Sweep(vec![0.25, 0.5, 0.75, 0.9]);
            for &r in &ratio.as_ref().unwrap_or(&default).0 {
                if !(r > 0.0 && r < 1.0) {
                    return Err(Failure::Vigil(Error::invalid(
                        "ratio",
                        "must lie strictly between 0 and 1 (Vt/Vo)",
                        r,
                    )));
                }
                for &vo in &a.vo.0 {
                    speeds.push((r * vo, vo));
                }
            }
        }
    }
    let total = speeds.len() * a.lss.0.len() * a.theta0_deg.0.len() * a.theta1_deg.0.len();
    if total > MAX_ROWS {
        return Err(Failure::Vigil(Error::invalid(
            "rows",
            format!("must not exceed {MAX_ROWS}: narrow the sweeps"),
            total,
        )));
    }
    let mut inputs = Vec::with_capacity(total);
    for &(vt, vo) in &speeds {
        for &lss in &a.lss.0 {
            for &theta0_deg in &a.theta0_deg.0 {
                for &theta1_deg in &a.theta1_deg.0 {
                    inputs.push(RowInput {
                        vt,
                        vo,
                        lss,
                        theta0_deg,
                        theta1_deg,
                    });
                }
            }
        }
    }
    Ok(inputs)
}

fn table(a: TableArgs) -> Result<(), Failure> {
    let inputs = table_inputs(&a)?;
    // Validate every parameter set before the long part starts.
    let mut seen: Vec<(u64, u64, u64)> = Vec::new();
    for i in &inputs {
        let key = (i.vt.to_bits(), i.vo.to_bits(), i.lss.to_bits());
        if !seen.contains(&key) {
            crate::bounds::Kinematics::new(i.vt, i.vo, i.lss)?;
            seen.push(key);
        }
    }
    let settings = a.socp.settings();
    let progress = (inputs.len() >= 200).then(|| {
        let bar = ProgressBar::new(inputs.len() as u64);
        if let Ok(style) = ProgressStyle::with_template(
            "{spinner} rows {pos}/{len} [{bar:40}] {elapsed_precise} (eta {eta})",
        ) {
            bar.set_style(style.progress_chars("=> "));
        }
        bar
    });
    let rows = table::compute(&inputs, &settings, progress.as_ref());
    if let Some(p) = &progress {
        p.finish_and_clear();
    }
    let rows = rows?;
    if let Some(path) = &a.svg {
        let title = table_title(&rows, settings.headings);
        let svg = plot::table_chart(&rows, &title)?;
        write_file(path, svg.as_bytes())?;
    }
    let mut out = stdout_writer();
    report::write_rows(&mut out, &rows, a.format)?;
    out.flush()?;
    Ok(())
}

fn arcs(a: ArcsArgs) -> Result<(), Failure> {
    let problem = Problem::load(&a.file)?;
    let free = problem.free_arcs(a.at);
    let mut out = stdout_writer();
    dreport::write_arcs(&mut out, &problem, a.at, &free, a.format)?;
    out.flush()?;
    Ok(())
}

fn decompose(a: DecomposeArgs) -> Result<(), Failure> {
    if a.format == Format::Csv {
        return Err(Failure::Usage(
            "decompose has no CSV form: use --format table or --format json".into(),
        ));
    }
    if a.loci && a.format != Format::Json {
        return Err(Failure::Usage("--loci needs --format json".into()));
    }
    if a.at.is_some() != a.rod_angle_deg.is_some() {
        return Err(Failure::Usage(
            "--at and --rod-angle-deg go together: give both to assess a rod configuration".into(),
        ));
    }
    let problem = Problem::load(&a.file)?;
    let settings = DecompositionSettings {
        samples_per_lss: a.samples_per_lss,
        ..DecompositionSettings::default()
    };
    let env = &problem.environment;
    let d = decomposition::decompose_with(env, &settings)?;
    let points = decomposition::escape_points(env, &d, &problem.escape_points);
    let initial_cell = problem
        .initial
        .and_then(|i| i.rod_angle.map(|phi| d.cell_of(env, i.target, phi)));
    let state = match (a.at, a.rod_angle_deg, problem.initial) {
        (Some(p), Some(deg), _) => {
            let phi = deg.to_radians();
            if !env.is_free(p, phi) {
                return Err(Failure::Vigil(Error::invalid(
                    "rod-angle-deg",
                    format!(
                        "gives a rod that is not free at --at {},{} (it crosses an obstacle or the target is not in free space)",
                        p.x, p.y
                    ),
                    deg,
                )));
            }
            Some(RodConfig::new(p, phi))
        }
        (_, _, Some(init)) => init.rod_angle.map(|phi| RodConfig::new(init.target, phi)),
        _ => None,
    };
    if a.loci && state.is_none() {
        return Err(Failure::Usage(
            "--loci needs a rod configuration: give --at X,Y --rod-angle-deg A or an [initial] with rod_angle_deg".into(),
        ));
    }
    let conditions = ConditionSettings {
        socp: a.socp.settings(),
        ..ConditionSettings::default()
    };
    let kin = &problem.kinematics;
    let assessment = state
        .map(|s| decomposition::assess_with(kin, &points, s, &conditions))
        .transpose()?;
    let loci = match (&assessment, a.loci) {
        (Some(st), true) => {
            use rayon::prelude::*;
            let phi = st.state.phi;
            Some(
                (0..points.len())
                    .into_par_iter()
                    .map(|i| decomposition::escape_locus(kin, &points, i, phi, &conditions))
                    .collect::<Result<Vec<_>, Error>>()?,
            )
        }
        _ => None,
    };
    let summary = dreport::Summary {
        problem: &problem,
        decomposition: &d,
        escape_points: &points,
        initial_cell,
        state: assessment.as_ref(),
        loci: loci.as_deref(),
    };
    let mut out = stdout_writer();
    dreport::write_decomposition(&mut out, &summary, a.format)?;
    out.flush()?;
    Ok(())
}

fn table_title(rows: &[table::Row], n: usize) -> String {
    let one = |f: fn(&table::Row) -> f64, name: &str, unit: &str| -> Option<String> {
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
    format!(
        "Escape distance, target running straight — {}, SOCP N = {n}",
        fixed.join(", ")
    )
}

/// Writes `bytes` to `path`, creating its directory.
///
/// # Errors
/// [`Error::Io`] naming the path.
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    let io_err = |source| Error::Io {
        path: path.display().to_string(),
        source,
    };
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        fs::create_dir_all(dir).map_err(io_err)?;
    }
    fs::write(path, bytes).map_err(io_err)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sweeps() {
        assert_eq!(
            parse_sweep("15:60:15").unwrap().0,
            vec![15.0, 30.0, 45.0, 60.0]
        );
        assert_eq!(
            parse_sweep("0.25,0.5,0.75:0.9:0.15").unwrap().0,
            vec![0.25, 0.5, 0.75, 0.9]
        );
        assert_eq!(
            parse_sweep("0:0.3:0.1").unwrap().0,
            vec![0.0, 0.1, 0.2, 0.3]
        );
        assert_eq!(
            parse_sweep("360:0:-180").unwrap().0,
            vec![360.0, 180.0, 0.0]
        );
        assert_eq!(parse_sweep("-30").unwrap().0, vec![-30.0]);
        for bad in [
            "",
            "a",
            "1:2",
            "1:0:1",
            "0:1:0",
            "nan",
            "1,inf",
            "0:1e9:1e-3",
            "1::2",
        ] {
            assert!(parse_sweep(bad).is_err(), "{bad}");
        }
    }
}
