//! The `vigil` command line: argument definitions (clap derive), number and range parsing,
//! and the mapping of errors to one-line messages and exit codes (2 for bad input, 1 for a
//! failure of the machinery). Results go to stdout, progress and errors to stderr.

use std::fs;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};

use crate::error::Error;
use crate::plot;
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
    /// L* as a game: the straight-line numbers beside the exact fixed-sense distance, an
    /// antagonistic lower bound and the discriminating kernel's value, for the free-space
    /// requirement of `bound` (or, with FILE --compare, every escape point of a problem
    /// file).
    Game(GameArgs),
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
    #[arg(long, default_value_t = 256, value_parser = parse_headings, allow_hyphen_values = true)]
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
    #[arg(long, value_parser = parse_finite, allow_hyphen_values = true)]
    pub vt: f64,
    /// Observer speed Vo (> Vt).
    #[arg(long, value_parser = parse_finite, allow_hyphen_values = true)]
    pub vo: f64,
    /// Rod (surveillance) length Lss (> 0).
    #[arg(long, value_parser = parse_finite, allow_hyphen_values = true)]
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
    #[arg(long, value_parser = parse_sweep, conflicts_with = "vt", allow_hyphen_values = true)]
    pub ratio: Option<Sweep>,
    /// Target speeds Vt (instead of `--ratio`).
    #[arg(long, value_parser = parse_sweep, allow_hyphen_values = true)]
    pub vt: Option<Sweep>,
    /// Observer speeds Vo.
    #[arg(long, default_value = "1", value_parser = parse_sweep, allow_hyphen_values = true)]
    pub vo: Sweep,
    /// Rod lengths Lss.
    #[arg(long, default_value = "1", value_parser = parse_sweep, allow_hyphen_values = true)]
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

/// Arguments of `vigil game`.
#[derive(Debug, Args)]
pub struct GameArgs {
    /// A problem file (with --compare: every escape point of it).
    pub file: Option<PathBuf>,
    /// Compare straight-line numbers with L* at every escape point of FILE.
    #[arg(long, requires = "file")]
    pub compare: bool,
    /// Target speed Vt (> 0).
    #[arg(long, value_parser = parse_finite, allow_hyphen_values = true)]
    pub vt: Option<f64>,
    /// Observer speed Vo (> Vt).
    #[arg(long, value_parser = parse_finite, allow_hyphen_values = true)]
    pub vo: Option<f64>,
    /// Rod (surveillance) length Lss (> 0).
    #[arg(long, value_parser = parse_finite, allow_hyphen_values = true)]
    pub lss: Option<f64>,
    /// Initial relative angle θ₀ in degrees.
    #[arg(long = "theta0-deg", value_parser = parse_finite, allow_hyphen_values = true)]
    pub theta0_deg: Option<f64>,
    /// Final relative angle θ₁ in degrees (the positive-sense rotation is θ₁ − θ₀ mod 360°).
    #[arg(long = "theta1-deg", value_parser = parse_finite, allow_hyphen_values = true)]
    pub theta1_deg: Option<f64>,
    /// Kernel grid nodes per side in x and y.
    #[arg(long, default_value_t = 101)]
    pub grid: usize,
    /// Kernel grid nodes in φ (raised so that the rotation spans at least 24 of them).
    #[arg(long, default_value_t = 128)]
    pub angles: usize,
    /// With FILE --compare: draw a kernel slice and the L* loci to this SVG file.
    #[arg(long, value_name = "FILE")]
    pub svg: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
}

/// A list of numbers given as `a,b,START:STOP:STEP,...`.
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep(pub Vec<f64>);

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
    "grid",
    "angles",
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
        Command::Game(a) => game(a),
    }
}

fn game(a: GameArgs) -> Result<(), Failure> {
    if let Some(file) = &a.file {
        return Err(Failure::Vigil(Error::Unsupported(format!(
            "{}: `vigil game FILE --compare` needs the problem-file loader and geometry (issue 3), which this build does not have yet",
            file.display()
        ))));
    }
    if a.svg.is_some() {
        return Err(Failure::Usage(
            "--svg draws the kernel of a problem file: use it with FILE --compare".into(),
        ));
    }
    let (Some(vt), Some(vo), Some(lss), Some(t0), Some(t1)) =
        (a.vt, a.vo, a.lss, a.theta0_deg, a.theta1_deg)
    else {
        return Err(Failure::Usage(
            "game needs --vt, --vo, --lss, --theta0-deg and --theta1-deg (or FILE --compare)"
                .into(),
        ));
    };
    let k = crate::bounds::Kinematics::new(vt, vo, lss)?;
    let settings = crate::game::GameSettings {
        kernel: crate::game::KernelSettings {
            nodes: a.grid,
            angles: a.angles,
            ..crate::game::KernelSettings::default()
        },
        ..crate::game::GameSettings::default()
    };
    let g = crate::game::evaluate(&k, t0.to_radians(), t1.to_radians(), &settings)?;
    let input = report::GameInput {
        vt,
        vo,
        lss,
        theta0_deg: t0,
        theta1_deg: t1,
    };
    let mut out = stdout_writer();
    report::write_game(&mut out, input, &g, a.format)?;
    out.flush()?;
    Ok(())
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
