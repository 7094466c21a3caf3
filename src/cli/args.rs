//! Argument groups shared by several commands (flattened into their `Args` with
//! `#[command(flatten)]`), the value parsers of numbers, points and sweeps, and the clap
//! enums that map onto the library's types.

use std::fmt;
use std::path::PathBuf;

use clap::{Args, ValueEnum};

use vigil::decomposition::DecompositionSettings;
use vigil::game::{Surveillance, SurveillanceSettings};
use vigil::geometry::{Environment, RodConfig};
use vigil::plane::Vec2;
use vigil::problem::Problem;
use vigil::report::Format;
use vigil::simulation::SimulationSettings;
use vigil::socp::{LinearSolver, SocpSettings, MAX_HEADINGS};
use vigil::table::{RowInput, MAX_ROWS};

use super::Failure;

/// Output format (`--format`), the command line's name for [`Format`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ValueEnum)]
pub enum FormatArg {
    /// Aligned columns for a terminal.
    #[default]
    Table,
    /// Comma-separated values with a header line.
    Csv,
    /// JSON.
    Json,
}

impl From<FormatArg> for Format {
    fn from(f: FormatArg) -> Self {
        match f {
            FormatArg::Table => Format::Table,
            FormatArg::Csv => Format::Csv,
            FormatArg::Json => Format::Json,
        }
    }
}

/// `--format`. A command whose formats differ says so with
/// `#[command(mut_arg("format", ...))]`.
#[derive(Debug, Clone, Copy, Default, Args)]
pub struct OutputArgs {
    /// Output format.
    #[arg(long, value_enum, default_value_t = FormatArg::Table)]
    pub format: FormatArg,
}

impl OutputArgs {
    /// The library's format.
    pub fn format(&self) -> Format {
        self.format.into()
    }
}

/// `--svg FILE`: a command's figure. Each command says what it draws with
/// `#[command(mut_arg("svg", ...))]`.
#[derive(Debug, Clone, Default, Args)]
pub struct SvgArgs {
    /// Draw the figure to this SVG file.
    #[arg(long, value_name = "FILE")]
    pub svg: Option<PathBuf>,
}

/// One requirement of the escape-distance engine: speeds, rod length and the rotation.
#[derive(Debug, Clone, Args)]
pub struct RequirementArgs {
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
}

impl RequirementArgs {
    /// The engine's input.
    pub fn input(&self) -> RowInput {
        RowInput {
            vt: self.vt,
            vo: self.vo,
            lss: self.lss,
            theta0_deg: self.theta0_deg,
            theta1_deg: self.theta1_deg,
        }
    }
}

/// Observer speed and rod length of a figure, both 1 unless given.
#[derive(Debug, Clone, Args)]
pub struct ObserverArgs {
    /// Observer speed Vo.
    #[arg(long, default_value_t = ObserverArgs::default().vo, value_parser = parse_finite, allow_hyphen_values = true)]
    pub vo: f64,
    /// Rod length Lss.
    #[arg(long, default_value_t = ObserverArgs::default().lss, value_parser = parse_finite, allow_hyphen_values = true)]
    pub lss: f64,
}

impl Default for ObserverArgs {
    fn default() -> Self {
        ObserverArgs { vo: 1.0, lss: 1.0 }
    }
}

/// The differential-drive model: target speed and rod length.
#[derive(Debug, Clone, Args)]
pub struct DriveArgs {
    /// Target speed Vt (> 0).
    #[arg(long, value_parser = parse_finite)]
    pub vt: f64,
    /// Rod (surveillance) length l (> 0).
    #[arg(long, value_parser = parse_finite)]
    pub lss: f64,
}

/// Linear solver inside Clarabel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ValueEnum)]
pub enum SolverChoice {
    /// QDLDL (built in).
    #[default]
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
    #[arg(long, default_value_t = SocpSettings::default().headings, value_parser = parse_headings, allow_hyphen_values = true)]
    pub headings: usize,
    /// Linear solver inside Clarabel.
    #[arg(long, value_enum, default_value_t = SolverChoice::default())]
    pub linear_solver: SolverChoice,
}

impl Default for SocpArgs {
    fn default() -> Self {
        SocpArgs {
            headings: SocpSettings::default().headings,
            linear_solver: SolverChoice::default(),
        }
    }
}

impl SocpArgs {
    /// The library's settings.
    pub fn settings(&self) -> SocpSettings {
        SocpSettings {
            headings: self.headings,
            linear_solver: self.linear_solver.into(),
            ..SocpSettings::default()
        }
    }
}

/// Sampling of the cell decomposition.
#[derive(Debug, Clone, Args)]
pub struct DecompositionArgs {
    /// Grid samples per rod length along each axis.
    #[arg(long, default_value_t = DecompositionSettings::default().samples_per_lss, value_parser = parse_finite)]
    pub samples_per_lss: f64,
}

impl Default for DecompositionArgs {
    fn default() -> Self {
        DecompositionArgs {
            samples_per_lss: DecompositionSettings::default().samples_per_lss,
        }
    }
}

impl DecompositionArgs {
    /// The library's settings.
    pub fn settings(&self) -> DecompositionSettings {
        DecompositionSettings {
            samples_per_lss: self.samples_per_lss,
            ..DecompositionSettings::default()
        }
    }
}

/// A rod configuration to assess: `--at X,Y --rod-angle-deg A`, both or neither.
#[derive(Debug, Clone, Args)]
pub struct RodArgs {
    /// Target position X,Y of a rod configuration to assess (with --rod-angle-deg; default:
    /// the file's `[initial]` when it has a rod angle).
    #[arg(long, value_name = "X,Y", value_parser = parse_point, allow_hyphen_values = true)]
    pub at: Option<Vec2>,
    /// Absolute rod angle φ of that configuration, in degrees (with --at).
    #[arg(long = "rod-angle-deg", value_parser = parse_finite, allow_hyphen_values = true)]
    pub rod_angle_deg: Option<f64>,
}

impl RodArgs {
    /// The target position and rod angle (degrees) given; `None` when neither flag is.
    ///
    /// # Errors
    /// A usage error when only one of the two flags is given.
    pub fn given(&self) -> Result<Option<(Vec2, f64)>, Failure> {
        match (self.at, self.rod_angle_deg) {
            (None, None) => Ok(None),
            (Some(p), Some(deg)) => Ok(Some((p, deg))),
            _ => Err(Failure::Usage(
                "--at and --rod-angle-deg go together: give both to assess a rod configuration"
                    .into(),
            )),
        }
    }

    /// The rod at target position `p` and angle `deg` (degrees), checked to be free in
    /// `env`.
    ///
    /// # Errors
    /// A usage error naming `--rod-angle-deg` when the rod is not free.
    pub fn free(env: &Environment, p: Vec2, deg: f64) -> Result<RodConfig, Failure> {
        let phi = vigil::plane::radians(deg);
        if env.is_free(p, phi) {
            Ok(RodConfig::new(p, phi))
        } else {
            Err(Failure::bad_flag(
                "rod-angle-deg",
                format!(
                    "gives a rod that is not free at --at {},{} (it crosses an obstacle or the target is not in free space)",
                    p.x, p.y
                ),
                deg,
            ))
        }
    }
}

/// The resolution of a surveillance kernel: `--cell H --angles M`.
#[derive(Debug, Clone, Args)]
pub struct KernelArgs {
    /// Cell size of the surveillance kernel's grid in x and y (default Lss/8).
    #[arg(long, value_parser = parse_finite, allow_hyphen_values = true)]
    pub cell: Option<f64>,
    /// Rod-angle nodes of the surveillance kernel's grid over one turn.
    #[arg(long, default_value_t = SurveillanceSettings::default().angles)]
    pub angles: usize,
    /// Radius, in cells, of the wall points each lattice column stands for when the rod's
    /// freedom is tested (the robust freedom; default 1, between 0 and 4; 0: the column's
    /// own position only, the plain kernel).
    #[arg(long, value_parser = parse_finite, allow_hyphen_values = true)]
    pub hug: Option<f64>,
}

impl Default for KernelArgs {
    /// The defaults of the command line (the library's: cell Lss/8, 96 angles, hug 1).
    fn default() -> Self {
        KernelArgs {
            cell: None,
            angles: SurveillanceSettings::default().angles,
            hug: None,
        }
    }
}

impl KernelArgs {
    /// The library's settings.
    pub fn settings(&self) -> SurveillanceSettings {
        SurveillanceSettings {
            cell: self.cell,
            angles: self.angles,
            hug: self.hug.unwrap_or(SurveillanceSettings::default().hug),
            ..SurveillanceSettings::default()
        }
    }

    /// The kernel of `problem`: read from `file` (refused when it was computed for another
    /// problem, or at another resolution than `--cell`/`--angles`/`--hug` ask for; a flag
    /// not given is not checked, the file's own value stands), or computed at this
    /// resolution with a spinner on stderr.
    ///
    /// # Errors
    /// As [`Surveillance::load`] and [`vigil::game::surveillance`].
    pub fn kernel(
        &self,
        problem: &Problem,
        file: Option<&std::path::Path>,
    ) -> Result<Surveillance, Failure> {
        let settings = self.settings();
        let asked = self.cell.is_some()
            || self.hug.is_some()
            || self.angles != SurveillanceSettings::default().angles;
        let env = &problem.environment;
        Ok(match file {
            Some(path) => {
                let kernel = Surveillance::load(path, env, problem.kinematics, None)?;
                if asked {
                    // A flag not given is not checked: the file's own value stands.
                    let hug = self.hug.unwrap_or(kernel.settings().hug);
                    kernel.check_settings(path, &SurveillanceSettings { hug, ..settings })?;
                }
                kernel
            }
            None => {
                let spinner = super::progress::spinner("computing the surveillance kernel");
                let kernel = vigil::game::surveillance(env, problem.kinematics, &settings, None);
                spinner.finish_and_clear();
                kernel?
            }
        })
    }
}

/// A second kernel file of `problem`, read at whatever resolution it was computed at (any
/// `hug`, cell and angles) but refused when it was computed for another problem; its errors
/// name `--flag`.
///
/// # Errors
/// As [`Surveillance::load`], naming `--flag` instead of `--kernel`.
pub fn other_kernel(
    problem: &Problem,
    path: &std::path::Path,
    flag: &str,
) -> Result<Surveillance, Failure> {
    Surveillance::load(path, &problem.environment, problem.kinematics, None).map_err(|e| match e {
        vigil::Error::InvalidParameter {
            parameter: vigil::error::Parameter::Kernel,
            rule,
            value,
        } => Failure::bad_flag(flag, rule, value),
        other => other.into(),
    })
}

/// Antagonistic target models of `vigil simulate`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Adversary {
    /// Full speed straight at the nearest escape point, then on in the escape direction.
    Straight,
    /// One-step lookahead minimising the observer's margin.
    Greedy,
    /// A seeded random walk of the heading at full speed.
    Random,
    /// The velocity that minimises the observer's best surveillance-kernel margin.
    Kernel,
}

/// Seed of the random targets unless `--seed` is given.
pub const DEFAULT_SEED: u64 = 0;

/// What to simulate: shared by `vigil simulate` and `vigil plot trajectory`.
#[derive(Debug, Clone, Args)]
pub struct RunArgs {
    /// Problem file (TOML).
    pub file: PathBuf,
    /// Follow this named target path of the file (at its speed, from its first vertex).
    #[arg(long = "target-path", conflicts_with = "adversary")]
    pub target_path: Option<String>,
    /// An antagonistic target instead of a path (default: straight, when no path is given).
    #[arg(long, value_enum)]
    pub adversary: Option<Adversary>,
    /// Seed of the random target.
    #[arg(long, default_value_t = DEFAULT_SEED)]
    pub seed: u64,
    /// Time step.
    #[arg(long, default_value_t = SimulationSettings::default().dt, value_parser = parse_finite)]
    pub dt: f64,
    /// Simulated duration.
    #[arg(long, default_value_t = SimulationSettings::default().duration, value_parser = parse_finite)]
    pub duration: f64,
    /// Target start X,Y (default: the file's [initial], or the path's first vertex).
    #[arg(long, value_name = "X,Y", value_parser = parse_point, allow_hyphen_values = true)]
    pub start: Option<Vec2>,
    /// Absolute rod angle at the start, degrees (default: the file's [initial], else the
    /// middle of the widest free arc at the start).
    #[arg(long = "rod-angle-deg", value_parser = parse_finite, allow_hyphen_values = true)]
    pub rod_angle_deg: Option<f64>,
    /// Headings the greedy and straight targets consider.
    #[arg(long, default_value_t = SimulationSettings::default().headings)]
    pub headings: usize,
    /// The observer's policy.
    #[arg(long, value_enum, default_value_t = PolicyName::Seed)]
    pub policy: PolicyName,
    /// What triggers the seed policy's rotation: the escape distance among the file's
    /// obstacles (the verified upper bound on L_obs) or the free-space one.
    #[arg(long, value_enum, default_value_t = TriggerName::Obstacle)]
    pub trigger: TriggerName,
    /// A kernel file from `vigil synthesize --out` (default: the kernel is computed at
    /// `--cell`/`--angles` when the kernel policy or the kernel adversary needs it).
    #[arg(long, value_name = "KERNEL")]
    pub kernel: Option<PathBuf>,
    /// A kernel file (`vigil synthesize --out`) that the kernel adversary descends instead
    /// of the policy's kernel, at its own resolution (e.g. one computed with `--hug 0`);
    /// it must be for the same problem. Only with `--adversary kernel`.
    #[arg(long = "adversary-kernel", value_name = "KERNEL")]
    pub adversary_kernel: Option<PathBuf>,
    /// The kernel's resolution.
    #[command(flatten)]
    pub grid: KernelArgs,
}

/// What triggers the seed policy's rotation (`--trigger`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum TriggerName {
    /// The free-space exact escape distance (the rod may turn through walls).
    Free,
    /// The escape distance among the obstacles, free all the way.
    Obstacle,
}

/// The observer's policies of `vigil simulate`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum PolicyName {
    /// The seed paper's reactive, rotational and compliant motion.
    Seed,
    /// Climb the surveillance kernel's margin (`vigil synthesize`).
    Kernel,
}

impl PolicyName {
    /// `seed` or `kernel`, as in the JSON.
    pub fn name(self) -> &'static str {
        match self {
            PolicyName::Seed => "seed",
            PolicyName::Kernel => "kernel",
        }
    }
}

impl RunArgs {
    /// The run on `file` with the command line's defaults.
    pub fn new(file: PathBuf) -> Self {
        let settings = SimulationSettings::default();
        RunArgs {
            file,
            target_path: None,
            adversary: None,
            seed: DEFAULT_SEED,
            dt: settings.dt,
            duration: settings.duration,
            start: None,
            rod_angle_deg: None,
            headings: settings.headings,
            policy: PolicyName::Seed,
            trigger: TriggerName::Obstacle,
            kernel: None,
            adversary_kernel: None,
            grid: KernelArgs::default(),
        }
    }

    /// The library's settings.
    pub fn settings(&self) -> SimulationSettings {
        SimulationSettings {
            dt: self.dt,
            duration: self.duration,
            headings: self.headings,
            ..SimulationSettings::default()
        }
    }
}

/// A list of numbers given as comma-separated `VALUE` or inclusive `START:STOP:STEP`
/// items; it prints as it was given.
#[derive(Debug, Clone, PartialEq)]
pub struct NumberList {
    /// The text it was given as.
    text: String,
    /// The numbers, in order.
    values: Vec<f64>,
}

impl NumberList {
    /// The list of `values`.
    pub fn of(values: &[f64]) -> Self {
        let text: Vec<String> = values.iter().map(f64::to_string).collect();
        NumberList {
            text: text.join(","),
            values: values.to_vec(),
        }
    }

    /// The inclusive range `start:stop:step` (`step` ≠ 0, `stop` on its side of `start`).
    pub fn range(start: f64, stop: f64, step: f64) -> Self {
        NumberList {
            text: format!("{start}:{stop}:{step}"),
            values: expand(start, stop, step),
        }
    }

    /// The numbers.
    pub fn values(&self) -> &[f64] {
        &self.values
    }
}

impl fmt::Display for NumberList {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.text)
    }
}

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

/// Parses `X,Y,DEG`: a target position and an absolute rod angle in degrees.
///
/// # Errors
/// A message for clap when the text is not three comma-separated finite numbers.
pub fn parse_rod(s: &str) -> Result<(Vec2, f64), String> {
    let parts: Vec<&str> = s.split(',').collect();
    if parts.len() != 3 {
        return Err(format!("expected X,Y,DEG (three numbers), got `{s}`"));
    }
    let mut v = [0.0; 3];
    for (x, p) in v.iter_mut().zip(&parts) {
        *x = parse_finite(p.trim())?;
    }
    Ok((Vec2::new(v[0], v[1]), v[2]))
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

/// Parses the number of headings N of the SOCPs.
///
/// # Errors
/// A message for clap when the text is not a whole number between 1 and [`MAX_HEADINGS`].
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
pub fn parse_sweep(s: &str) -> Result<NumberList, String> {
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
                let span = steps_between(start, stop, step);
                if span < -1e-9 {
                    return Err(format!(
                        "range `{item}` is empty (STOP lies before START in the direction of STEP)"
                    ));
                }
                if range_count(start, stop, step) > MAX_ROWS as f64 {
                    return Err(format!("range `{item}` has more than {MAX_ROWS} values"));
                }
                out.extend(expand(start, stop, step));
            }
            _ => return Err(format!("`{item}` is neither VALUE nor START:STOP:STEP")),
        }
        if out.len() > MAX_ROWS {
            return Err(format!("more than {MAX_ROWS} values"));
        }
    }
    Ok(NumberList {
        text: s.to_string(),
        values: out,
    })
}

/// The number of values of the range `start:stop:step`, STOP included up to rounding; the
/// span is measured in steps (stop/step − start/step), so that it does not overflow where
/// stop − start would (`-1e308:1e308:1e307` has 21 values).
fn range_count(start: f64, stop: f64, step: f64) -> f64 {
    (steps_between(start, stop, step) + 1e-9).floor() + 1.0
}

/// (stop − start)/step, computed without overflow.
fn steps_between(start: f64, stop: f64, step: f64) -> f64 {
    let direct = (stop - start) / step;
    if direct.is_finite() {
        direct
    } else {
        stop / step - start / step
    }
}

/// The values of the range `start:stop:step`, with rounding noise snapped relative to the
/// step (0.1 + 2·0.1 → 0.3; `0:1e-9:1e-11` keeps its 101 distinct values), never beyond
/// STOP.
fn expand(start: f64, stop: f64, step: f64) -> Vec<f64> {
    (0..range_count(start, stop, step) as usize)
        .map(|k| {
            let v = start + step * k as f64;
            let v = if (v - stop) * step.signum() > 0.0 || !v.is_finite() {
                stop
            } else {
                v
            };
            snap(v, step)
        })
        .collect()
}

/// `v` rounded to the decimal digits that resolve a billionth of `step` (at most the 17
/// significant digits of an `f64`; 0 below that): the rounding noise of start + k·step
/// goes, the values stay distinct.
fn snap(v: f64, step: f64) -> f64 {
    let resolution = step.abs() * 1e-9;
    if v.abs() < resolution {
        return 0.0;
    }
    let resolution = resolution.log10().floor();
    let digits = (v.abs().log10().floor() - resolution).clamp(0.0, 16.0) as usize;
    format!("{v:.digits$e}").parse().unwrap_or(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sweeps() {
        assert_eq!(
            parse_sweep("15:60:15").unwrap().values,
            vec![15.0, 30.0, 45.0, 60.0]
        );
        assert_eq!(
            parse_sweep("0.25,0.5,0.75:0.9:0.15").unwrap().values,
            vec![0.25, 0.5, 0.75, 0.9]
        );
        assert_eq!(
            parse_sweep("0:0.3:0.1").unwrap().values,
            vec![0.0, 0.1, 0.2, 0.3]
        );
        assert_eq!(
            parse_sweep("360:0:-180").unwrap().values,
            vec![360.0, 180.0, 0.0]
        );
        assert_eq!(parse_sweep("-30").unwrap().values, vec![-30.0]);
        // Spans that overflow, steps far below a billionth, tiny values (issue 12).
        let wide = parse_sweep("-1e308:1e308:1e307").unwrap().values;
        assert_eq!(wide.len(), 21);
        assert!(wide.iter().all(|v| v.is_finite()));
        assert_eq!((wide[0], wide[10], wide[20]), (-1e308, 0.0, 1e308));
        let fine = parse_sweep("0:1e-9:1e-11").unwrap().values;
        assert_eq!(fine.len(), 101);
        assert!(fine.windows(2).all(|w| w[0] < w[1]), "{fine:?}");
        assert_eq!(fine[100], 1e-9);
        assert_eq!(
            parse_sweep("1e-10:5e-10:1e-10").unwrap().values,
            vec![1e-10, 2e-10, 3e-10, 4e-10, 5e-10]
        );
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

    #[test]
    fn typed_lists_print_and_parse_as_their_text() {
        for list in [
            NumberList::range(0.0, 360.0, 5.0),
            NumberList::range(-180.0, 180.0, 6.0),
            NumberList::of(&[0.1, 0.25, 0.5, 0.75, 0.9]),
            NumberList::of(&[16.0, 32.0, 1024.0]),
        ] {
            assert_eq!(parse_sweep(&list.to_string()).unwrap(), list);
        }
        assert_eq!(NumberList::range(0.0, 360.0, 5.0).to_string(), "0:360:5");
    }
}
