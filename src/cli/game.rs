//! `vigil game`: L* as a game value, for the free-space requirement of `bound` or at every
//! escape point of a problem file (`FILE --compare`).

use std::path::{Path, PathBuf};

use clap::ValueEnum;

use vigil::bounds::Kinematics;
use vigil::game::{self, Approach, CompareSettings, GameSettings, KernelSettings};
use vigil::geometry::RodConfig;
use vigil::plane::{radians, wrap_2pi};
use vigil::plot;
use vigil::problem::Problem;
use vigil::report::{self, game::Comparison, game::Game};
use vigil::table::RowInput;

use super::args::{parse_finite, OutputArgs, SvgArgs};
use super::progress::{spinner, Bar};
use super::{to_stdout, write_file, Failure};

/// Directions of the loci drawn by `vigil game FILE --compare --svg`.
const LOCUS_DIRECTIONS: usize = 72;

/// How `vigil game FILE --compare` sets up each escape point's approach.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ValueEnum)]
pub enum ApproachArg {
    /// Per escape point, the straight run with the largest straight-line escape distance
    /// (free start, free run; 5° steps in heading and rod angle).
    #[default]
    Worst,
    /// The file's `[initial]` target and rod angle, heading straight at each escape point
    /// (as `vigil decompose`).
    Initial,
}

/// Arguments of `vigil game`.
#[derive(Debug, clap::Args)]
#[command(mut_arg("svg", |a| a.help(
    "With FILE --compare: draw a kernel slice and the L* loci to this SVG file"
)))]
pub struct Args {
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
    /// Kernel grid nodes per side in x and y [default: 101; 61 with FILE --compare].
    #[arg(long)]
    pub grid: Option<usize>,
    /// Kernel grid nodes in φ, raised so that the rotation spans at least 24 of them
    /// [default: 128; 96 with FILE --compare].
    #[arg(long)]
    pub angles: Option<usize>,
    /// With FILE --compare: the approach to each escape point.
    #[arg(long, value_enum, default_value_t = ApproachArg::Worst, requires = "compare")]
    pub approach: ApproachArg,
    /// The figure.
    #[command(flatten)]
    pub svg: SvgArgs,
    /// With --svg: the escape point whose kernel is sliced [default: the one whose
    /// straight-line number falls farthest below L*].
    #[arg(long, requires = "svg")]
    pub point: Option<usize>,
    /// With --svg: the rod angle of the slice and the loci, degrees [default: that point's
    /// approach rod angle].
    #[arg(long = "phi-deg", value_parser = parse_finite, allow_hyphen_values = true, requires = "svg")]
    pub phi_deg: Option<f64>,
    /// Output format.
    #[command(flatten)]
    pub output: OutputArgs,
}

impl Args {
    /// `defaults` with the grid sizes given on the command line.
    fn kernel(&self, defaults: &KernelSettings) -> KernelSettings {
        KernelSettings {
            nodes: self.grid.unwrap_or(defaults.nodes),
            angles: self.angles.unwrap_or(defaults.angles),
            ..defaults.clone()
        }
    }
}

/// Runs `vigil game`.
///
/// # Errors
/// See [`Failure`].
pub fn run(a: &Args) -> Result<(), Failure> {
    if let Some(file) = &a.file {
        return compare(file, a);
    }
    if a.svg.svg.is_some() {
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
    let k = Kinematics::new(vt, vo, lss)?;
    let defaults = GameSettings::default();
    let settings = GameSettings {
        kernel: a.kernel(&defaults.kernel),
        ..defaults
    };
    // A spinner while the kernel and the searches run (drawn only on a terminal).
    let spinner = spinner("vigil game: fixed sense, antagonistic search, kernel");
    let g = game::evaluate(&k, radians(t0), radians(t1), &settings);
    spinner.finish_and_clear();
    let g = g?;
    let game = Game {
        input: RowInput {
            vt,
            vo,
            lss,
            theta0_deg: t0,
            theta1_deg: t1,
        },
        report: g,
    };
    to_stdout(|out| report::write(out, &game, a.output.format()))
}

/// `vigil game FILE --compare`.
fn compare(file: &Path, a: &Args) -> Result<(), Failure> {
    if !a.compare {
        return Err(Failure::Usage(format!(
            "{}: a problem file needs --compare (vigil game FILE --compare)",
            file.display()
        )));
    }
    if a.vt.is_some()
        || a.vo.is_some()
        || a.lss.is_some()
        || a.theta0_deg.is_some()
        || a.theta1_deg.is_some()
    {
        return Err(Failure::Usage(
            "--vt, --vo, --lss, --theta0-deg and --theta1-deg set up the free-space game; FILE --compare takes them from the file"
                .into(),
        ));
    }
    let problem = Problem::load(file)?;
    let approach = match a.approach {
        ApproachArg::Worst => Approach::Worst,
        ApproachArg::Initial => {
            let need = "--approach initial needs `[initial] target` and `rod_angle_deg`";
            let phi = problem.initial_rod_angle(need)?;
            Approach::Given(RodConfig::new(problem.initial_target(need)?, phi))
        }
    };
    let defaults = CompareSettings::default();
    let settings = CompareSettings {
        kernel: a.kernel(&defaults.kernel),
        ..defaults
    };
    // One tick per escape point (each is a kernel solve and an SOCP search).
    let bar = Bar::new("escape points");
    let (env, kin) = (&problem.environment, &problem.kinematics);
    let c = game::compare(
        env,
        kin,
        &problem.escape_points,
        approach,
        &settings,
        Some(&bar),
    );
    bar.finish();
    let c = c?;
    if let Some(path) = &a.svg.svg {
        draw(path, &problem, &c, a)?;
    }
    let comparison = Comparison {
        problem: &problem,
        approach: &approach,
        points: &c.points,
    };
    to_stdout(|out| report::write(out, &comparison, a.output.format()))
}

/// Draws a kernel slice of the comparison `c` and the L* loci to `path`.
fn draw(path: &Path, problem: &Problem, c: &game::Comparison, a: &Args) -> Result<(), Failure> {
    let point = match a.point {
        Some(i) if c.kernel(i).is_some() => i,
        Some(i) => {
            return Err(Failure::bad_flag(
                "point",
                format!(
                "must be an escape point with a safe arc (the file has {}; see vigil decompose)",
                c.points.len()
            ),
                i,
            ))
        }
        None => c.most_telling().ok_or_else(|| {
            Failure::Usage(format!(
                "{}: no escape point has a safe arc, so there is no kernel to draw",
                problem.file
            ))
        })?,
    };
    let phi = match a.phi_deg {
        Some(d) => radians(d),
        None => c.points[point].approach.map_or(0.0, |s| s.rod_angle),
    };
    let loci = c.loci(
        &problem.environment,
        &problem.kinematics,
        phi,
        LOCUS_DIRECTIONS,
    )?;
    let title = format!(
        "{} — kernel of escape point {} at φ = {}°, L* and straight-line loci",
        problem.name,
        point,
        plot::fmt_short(wrap_2pi(phi).to_degrees())
    );
    let svg = plot::game_compare_chart(&problem.environment, c, point, phi, &loci, &title)?;
    write_file(path, svg.as_bytes())?;
    Ok(())
}
