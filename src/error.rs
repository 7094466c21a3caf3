//! Errors: misuse of the library or bad input. Results such as "the target escapes" are
//! outcomes, not errors, and live with the computation that produces them.

use std::fmt;

/// Convenient alias used throughout the crate.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Everything that can go wrong when vigil is used with bad input, or when a numerical
/// back end fails to produce a trustworthy answer.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A numeric parameter broke one of the engine's rules (Vo > Vt > 0, Lss > 0, finite
    /// numbers, N ≥ 1, ...). `parameter` says which, typed, so that a front end can point
    /// at its own name for it (the `vigil` binary maps each to its flag).
    #[error("{parameter} {rule} (got {value})")]
    InvalidParameter {
        /// The parameter, e.g. [`Parameter::Vo`].
        parameter: Parameter,
        /// The rule that was broken, phrased to follow the name: "must be greater than vt".
        rule: String,
        /// The offending value(s), already formatted.
        value: String,
    },

    /// A problem file is malformed or breaks a validation rule.
    #[error("{location}: {message}")]
    Problem {
        /// File, line and field the message is about.
        location: Location,
        /// What is wrong.
        message: String,
    },

    /// The conic solver stopped with a status that is neither a solution nor a proof of
    /// infeasibility; no number is derived from such a run.
    #[error("conic solver failed ({context}): status {status}")]
    Solver {
        /// The solver's status (Clarabel's, mirrored by [`SolverStatus`]).
        status: SolverStatus,
        /// Which programme was being solved.
        context: String,
    },

    /// A computed result failed its own a-posteriori verification (for example a repaired
    /// schedule that still breaks a constraint). This is a bug or a numerically hopeless
    /// instance; it is reported rather than turned into a number.
    #[error("verification failed: {0}")]
    Verification(String),

    /// Drawing a figure failed (the plotting back end reported an error).
    #[error("drawing the figure failed: {source}")]
    Render {
        /// The back end's error.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },

    /// A feature that this build does not include was requested.
    #[error("{0}")]
    Unsupported(String),

    /// Reading or writing a file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The underlying error.
        source: std::io::Error,
    },
}

impl Error {
    /// Shorthand for [`Error::InvalidParameter`].
    pub fn invalid(
        parameter: Parameter,
        rule: impl Into<String>,
        value: impl fmt::Display,
    ) -> Self {
        Error::InvalidParameter {
            parameter,
            rule: short_numbers(&rule.into()),
            value: short_numbers(&value.to_string()),
        }
    }

    /// True when the error is the caller's fault (bad input), as opposed to a failure of the
    /// machinery. The CLI maps the first kind to exit status 2 and the second to 1.
    pub fn is_input_error(&self) -> bool {
        matches!(
            self,
            Error::InvalidParameter { .. } | Error::Problem { .. } | Error::Unsupported(_)
        )
    }
}

/// The parameters whose rules [`Error::InvalidParameter`] reports, grouped by the type or
/// function that checks them. Its `Display` is the spelling in messages; a front end
/// matches on the variant to point at its own name for it (the binary's flags).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Parameter {
    // Kinematics (`bounds::Kinematics`, `nonholonomic::DiffDrive`) and rotations.
    /// Target speed Vt (`vt`).
    Vt,
    /// Observer speed Vo (`vo`).
    Vo,
    /// Rod length Lss (`lss`).
    Lss,
    /// A speed ratio Vt/Vo (`ratio`).
    Ratio,
    /// Initial relative angle θ₀ in radians (`theta0`).
    Theta0,
    /// A rotation Δ in radians (`delta`).
    Delta,
    /// Initial relative angle θ₀ in degrees (`theta0-deg`).
    Theta0Deg,
    /// Final relative angle θ₁ in degrees (`theta1-deg`).
    Theta1Deg,
    /// A fixed-sense rotation (`rotation`).
    Rotation,

    // SOCP settings and programmes (`socp`).
    /// Number of headings N (`headings`); also the kernel's, the simulated targets' and a
    /// convergence study's list of N.
    Headings,
    /// Clarabel's absolute gap tolerance (`tol-gap-abs`).
    TolGapAbs,
    /// Clarabel's relative gap tolerance (`tol-gap-rel`).
    TolGapRel,
    /// Clarabel's feasibility tolerance (`tol-feas`).
    TolFeas,
    /// Margin of the time windows (`window-margin`).
    WindowMargin,
    /// Clarabel's iteration limit (`max-iter`).
    MaxIter,
    /// The rod angle a programme starts from (`phi start`).
    PhiStart,
    /// A time window of a programme (`time window`).
    TimeWindow,
    /// Data of an ellipse support programme (`ellipse data`).
    EllipseData,
    /// Radius of an ellipse support programme (`ellipse radius`).
    EllipseRadius,
    /// Direction of an ellipse support programme (`ellipse direction`).
    EllipseDirection,
    /// Matrix of an ellipse support programme (`ellipse matrix`).
    EllipseMatrix,

    // Target paths (`path`).
    /// A path as a whole (`path`).
    Path,
    /// A path's speed (`path speed`).
    PathSpeed,
    /// A straight run's origin (`path origin`).
    PathOrigin,
    /// A straight run's heading (`path heading`).
    PathHeading,
    /// A polyline's vertex (`path vertex`).
    PathVertex,

    // Angles and arcs (`plane`).
    /// An arc's start (`arc start`).
    ArcStart,
    /// An arc's end (`arc end`).
    ArcEnd,
    /// An arc's span (`arc`).
    Arc,
    /// The width of a goal arc (`arc width`).
    ArcWidth,

    // Geometry (`geometry::GeometrySettings`, `geometry::Environment`).
    /// Tolerance of points on the boundary (`on-boundary`).
    OnBoundary,
    /// Gap under which free arcs merge (`merge-gap`).
    MergeGap,
    /// Tolerance of the rod sweep (`sweep-tolerance`).
    SweepTolerance,
    /// Tolerance of collinear vertices (`collinear`).
    Collinear,
    /// The workspace boundary polygon (`boundary`).
    Boundary,
    /// The obstacle polygon with this index (`obstacles[i]`).
    Obstacle(usize),
    /// The obstacles' layout (`obstacles`).
    Obstacles,

    // Decomposition and escape points (`decomposition`).
    /// Grid samples per rod length (`samples-per-lss`).
    SamplesPerLss,
    /// Decomposition margin (`margin`).
    Margin,
    /// Decomposition boundary tolerance (`boundary-tolerance`).
    BoundaryTolerance,
    /// Least overlap of adjacent cells (`min-overlap`).
    MinOverlap,
    /// A state's target x (`target x`).
    TargetX,
    /// A state's target y (`target y`).
    TargetY,
    /// A state's rod angle in radians (`rod angle`).
    RodAngle,
    /// A target's approach heading in radians (`approach heading`).
    ApproachHeading,
    /// Directions of an escape-distance locus (`locus directions`).
    LocusDirections,
    /// An escape point (`escape point`).
    EscapePoint,

    // The game (`game`).
    /// Kernel grid nodes per side (`grid`).
    Grid,
    /// Kernel grid nodes in φ (`angles`).
    Angles,
    /// Kernel rotation rates (`rates`).
    Rates,
    /// Kernel CFL number (`cfl`).
    Cfl,
    /// Kernel's largest rotation per step in φ cells (`max-angle-cells`).
    MaxAngleCells,
    /// Kernel convergence tolerance (`tolerance`).
    Tolerance,
    /// The kernel's window (`window`).
    Window,
    /// Stages of the antagonistic search (`stages`).
    Stages,
    /// Pieces, headings, durations or blends of the reactive search (`pieces`).
    Pieces,
    /// Relative time margin of an antagonistic win (`win margin`).
    WinMargin,
    /// Heading tolerance of an antagonistic seed path (`seed tolerance`).
    SeedTolerance,
    /// Table size of the fixed-sense computation (`table`).
    Table,
    /// Velocity samples of the fixed-sense computation (`velocity-samples`).
    VelocitySamples,
    /// Path points of the fixed-sense computation (`path-points`).
    PathPoints,
    /// Samples of the worst approach (`approach samples`).
    ApproachSamples,
    /// Factor of the comparison's kernel window (`window factor`).
    WindowFactor,
    /// Largest move of the game kernel's basin edge per φ cell, in cells (`basin cells`).
    BasinCells,
    /// Least half width of the comparison's kernel window (`min half width`).
    MinHalfWidth,
    /// Free margin of the worst approach (`approach margin`).
    ApproachMargin,
    /// Rod angle of a kernel slice, degrees (`phi-deg`).
    PhiDeg,
    /// An escape point of a comparison (`point`).
    Point,
    /// Cell size of the surveillance kernel (`cell`).
    Cell,
    /// A fixed time step of the surveillance kernel (`time-step`).
    TimeStep,
    /// The surveillance kernel's clearance cap (`cap`).
    Cap,
    /// A surveillance kernel file (`kernel`).
    Kernel,
    /// The surveillance game's horizon (`horizon`).
    Horizon,
    /// The radius of the positions a surveillance lattice column stands for (`hug`).
    Hug,

    // Simulation and the observer's policy (`simulation`, `strategy`, `nonholonomic`).
    /// Time step (`dt`).
    Dt,
    /// Simulated duration (`duration`).
    Duration,
    /// Steps between recorded samples (`record-every`).
    RecordEvery,
    /// Turn rate of the random target (`random-turn`).
    RandomTurn,
    /// The target's start (`start`).
    Start,
    /// Absolute rod angle, degrees (`rod-angle-deg`).
    RodAngleDeg,
    /// A target velocity (`target velocity`).
    TargetVelocity,
    /// A target position (`target`).
    Target,
    /// A scripted target path (`target-path`).
    TargetPath,
    /// Linear-speed limit u1* (`u1max`).
    U1Max,
    /// Turn-rate limit u2* (`u2max`).
    U2Max,
    /// Relative angle θ_w − φ, degrees (`relative-deg`).
    RelativeDeg,
    /// Tolerance of the kept distance (`distance-tolerance`).
    DistanceTolerance,
    /// Hold time of the random target's velocities (`hold`).
    Hold,
    /// Bias of the antagonistic target (`bias`).
    Bias,
    /// Corner angle p, degrees (`p-deg`).
    PDeg,
    /// Corner angle q, degrees (`q-deg`).
    QDeg,
    /// Initial γ, degrees (`gamma-i-deg`).
    GammaIDeg,
    /// Final γ, degrees (`gamma-f-deg`).
    GammaFDeg,

    // Tables and figures (`table`, `plot`).
    /// Rows of a table or chart (`rows`).
    Rows,
    /// The grid of a heat map (`grid`).
    HeatMapGrid,
}

impl fmt::Display for Parameter {
    /// The parameter's name in messages.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use Parameter as P;
        let name = match *self {
            P::Vt => "vt",
            P::Vo => "vo",
            P::Lss => "lss",
            P::Ratio => "ratio",
            P::Theta0 => "theta0",
            P::Delta => "delta",
            P::Theta0Deg => "theta0-deg",
            P::Theta1Deg => "theta1-deg",
            P::Rotation => "rotation",
            P::Headings => "headings",
            P::TolGapAbs => "tol-gap-abs",
            P::TolGapRel => "tol-gap-rel",
            P::TolFeas => "tol-feas",
            P::WindowMargin => "window-margin",
            P::MaxIter => "max-iter",
            P::PhiStart => "phi start",
            P::TimeWindow => "time window",
            P::EllipseData => "ellipse data",
            P::EllipseRadius => "ellipse radius",
            P::EllipseDirection => "ellipse direction",
            P::EllipseMatrix => "ellipse matrix",
            P::Path => "path",
            P::PathSpeed => "path speed",
            P::PathOrigin => "path origin",
            P::PathHeading => "path heading",
            P::PathVertex => "path vertex",
            P::ArcStart => "arc start",
            P::ArcEnd => "arc end",
            P::Arc => "arc",
            P::ArcWidth => "arc width",
            P::OnBoundary => "on-boundary",
            P::MergeGap => "merge-gap",
            P::SweepTolerance => "sweep-tolerance",
            P::Collinear => "collinear",
            P::Boundary => "boundary",
            P::Obstacle(i) => return write!(f, "obstacles[{i}]"),
            P::Obstacles => "obstacles",
            P::SamplesPerLss => "samples-per-lss",
            P::Margin => "margin",
            P::BoundaryTolerance => "boundary-tolerance",
            P::MinOverlap => "min-overlap",
            P::TargetX => "target x",
            P::TargetY => "target y",
            P::RodAngle => "rod angle",
            P::ApproachHeading => "approach heading",
            P::LocusDirections => "locus directions",
            P::EscapePoint => "escape point",
            P::Grid | P::HeatMapGrid => "grid",
            P::Angles => "angles",
            P::Rates => "rates",
            P::Cfl => "cfl",
            P::MaxAngleCells => "max-angle-cells",
            P::Tolerance => "tolerance",
            P::Window => "window",
            P::Stages => "stages",
            P::Pieces => "pieces",
            P::WinMargin => "win margin",
            P::SeedTolerance => "seed tolerance",
            P::Table => "table",
            P::VelocitySamples => "velocity-samples",
            P::PathPoints => "path-points",
            P::ApproachSamples => "approach samples",
            P::WindowFactor => "window factor",
            P::BasinCells => "basin cells",
            P::MinHalfWidth => "min half width",
            P::ApproachMargin => "approach margin",
            P::PhiDeg => "phi-deg",
            P::Point => "point",
            P::Cell => "cell",
            P::TimeStep => "time-step",
            P::Cap => "cap",
            P::Kernel => "kernel",
            P::Horizon => "horizon",
            P::Hug => "hug",
            P::Dt => "dt",
            P::Duration => "duration",
            P::RecordEvery => "record-every",
            P::RandomTurn => "random-turn",
            P::Start => "start",
            P::RodAngleDeg => "rod-angle-deg",
            P::TargetVelocity => "target velocity",
            P::Target => "target",
            P::TargetPath => "target-path",
            P::U1Max => "u1max",
            P::U2Max => "u2max",
            P::RelativeDeg => "relative-deg",
            P::DistanceTolerance => "distance-tolerance",
            P::Hold => "hold",
            P::Bias => "bias",
            P::PDeg => "p-deg",
            P::QDeg => "q-deg",
            P::GammaIDeg => "gamma-i-deg",
            P::GammaFDeg => "gamma-f-deg",
            P::Rows => "rows",
        };
        f.write_str(name)
    }
}

/// Where in a problem file a message applies.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    /// The file's path as given.
    pub file: String,
    /// 1-based line, when known.
    pub line: Option<usize>,
    /// Dotted field path, e.g. `obstacles[1].vertices`, when known.
    pub field: Option<String>,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
        }
        if let Some(field) = &self.field {
            write!(f, ": field `{field}`")?;
        }
        Ok(())
    }
}

/// Numbers longer than [`SHORT_NUMBER`] characters in `text` (Rust prints every `f64` in
/// full decimal: 1e300 as 301 digits) written in the shortest exponent form that gives the
/// same `f64` (`{:e}`: `1e300`, `1.7976931348623157e308`), so that a message stays short
/// and still names the exact value. Only whole words are rewritten (a run of digits with
/// at most one point and an optional sign, after a space, a bracket, `=`, `,` or `:` and
/// before the end of a word, not before a path separator): digits inside a path or a name
/// are left alone.
pub fn short_numbers(text: &str) -> String {
    let b = text.as_bytes();
    let mut out = String::with_capacity(text.len());
    let (mut i, mut copied) = (0, 0);
    while i < b.len() {
        let starts = i == 0 || matches!(b[i - 1], b' ' | b'(' | b'[' | b'=' | b',' | b':');
        let digit_at = |k: usize| k < b.len() && b[k].is_ascii_digit();
        let first = if b[i] == b'-' { i + 1 } else { i };
        if !(starts && digit_at(first)) {
            i += 1;
            continue;
        }
        let mut end = first;
        let mut points = 0;
        while end < b.len() && (b[end].is_ascii_digit() || b[end] == b'.') {
            points += usize::from(b[end] == b'.');
            end += 1;
        }
        let ends = end == b.len()
            || !(b[end].is_ascii_alphanumeric() || matches!(b[end], b'_' | b'/' | b'\\' | b'-'));
        let token = &text[i..end];
        if ends && points <= 1 && token.len() > SHORT_NUMBER {
            if let Ok(x) = token.parse::<f64>() {
                out.push_str(&text[copied..i]);
                out.push_str(&format!("{x:e}"));
                copied = end;
            }
        }
        i = end.max(i + 1);
    }
    out.push_str(&text[copied..]);
    out
}

/// The longest number [`short_numbers`] leaves in decimal: ordinary numbers (up to 17
/// significant digits with a sign and a point, 0.30000000000000004) print within it, 1e20
/// (21 digits) and 1e-300 do not.
pub const SHORT_NUMBER: usize = 20;

/// Checks that `value` is a finite number.
///
/// # Errors
/// [`Error::InvalidParameter`] naming `parameter` when `value` is NaN or infinite.
pub fn require_finite(parameter: Parameter, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::invalid(parameter, "must be a finite number", value))
    }
}

/// The magnitudes of a speed or a length that vigil computes with: their products, squares
/// and quotients (Lss·Vt/(Vo − Vt), Lss², the kernel's cells) stay finite and normal in
/// `f64` (whose range is about 1e±308). Outside, the problem overflows or underflows before
/// any tolerance can see it, and is refused up front.
pub const MAGNITUDES: std::ops::RangeInclusive<f64> = 1e-100..=1e100;

/// `value` if it is a finite, positive magnitude in [`MAGNITUDES`].
///
/// # Errors
/// [`Error::InvalidParameter`] naming `parameter` when `value` is not finite, not positive
/// or outside [`MAGNITUDES`] (the rule says the range).
pub fn require_magnitude(parameter: Parameter, value: f64) -> Result<f64> {
    require_finite(parameter, value)?;
    if value <= 0.0 {
        return Err(Error::invalid(parameter, "must be positive", value));
    }
    if !MAGNITUDES.contains(&value) {
        return Err(Error::invalid(
            parameter,
            format!(
                "must lie between {:e} and {:e} (beyond, products of speeds and lengths overflow or underflow)",
                MAGNITUDES.start(),
                MAGNITUDES.end()
            ),
            value,
        ));
    }
    Ok(value)
}

/// How a conic solve ended, when it ended in an [`Error::Solver`]: Clarabel's statuses
/// mirrored (the conversion is in `socp`, the only module that talks to Clarabel), plus a
/// programme the solver refused to set up.
///
/// `Display` spells each status as Clarabel does (`MaxIterations`, `NumericalError`, ...).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SolverStatus {
    /// The solver has not run.
    Unsolved,
    /// Solved.
    Solved,
    /// Primal infeasible (a certificate was found).
    PrimalInfeasible,
    /// Dual infeasible (a certificate was found).
    DualInfeasible,
    /// Solved to reduced accuracy.
    AlmostSolved,
    /// Primal infeasible to reduced accuracy.
    AlmostPrimalInfeasible,
    /// Dual infeasible to reduced accuracy.
    AlmostDualInfeasible,
    /// The iteration limit was reached.
    MaxIterations,
    /// The time limit was reached.
    MaxTime,
    /// A numerical error stopped the solver.
    NumericalError,
    /// The solver stopped for lack of progress.
    InsufficientProgress,
    /// A user callback stopped the solver.
    CallbackTerminated,
    /// The solver refused the programme before iterating (its message).
    SetupError(String),
}

impl fmt::Display for SolverStatus {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use SolverStatus as S;
        let name = match self {
            S::Unsolved => "Unsolved",
            S::Solved => "Solved",
            S::PrimalInfeasible => "PrimalInfeasible",
            S::DualInfeasible => "DualInfeasible",
            S::AlmostSolved => "AlmostSolved",
            S::AlmostPrimalInfeasible => "AlmostPrimalInfeasible",
            S::AlmostDualInfeasible => "AlmostDualInfeasible",
            S::MaxIterations => "MaxIterations",
            S::MaxTime => "MaxTime",
            S::NumericalError => "NumericalError",
            S::InsufficientProgress => "InsufficientProgress",
            S::CallbackTerminated => "CallbackTerminated",
            S::SetupError(message) => return write!(f, "setup error: {message}"),
        };
        f.write_str(name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Long numbers are rewritten to the `f64` they name; short ones, digits in paths and
    /// names, and exponent forms are left as they are.
    #[test]
    fn long_numbers_are_written_short_and_exact() {
        let huge = 1e300f64.to_string();
        let tiny = 1e-300f64.to_string();
        let text = format!("got {huge} / ({tiny}, -{huge}) at x={}", f64::MAX);
        let short = short_numbers(&text);
        assert_eq!(
            short,
            "got 1e300 / (1e-300, -1e300) at x=1.7976931348623157e308"
        );
        for token in short
            .split([' ', '(', ')', ',', '='])
            .filter(|t| t.contains('e'))
        {
            if let Ok(x) = token.parse::<f64>() {
                assert!([1e300, -1e300, 1e-300, f64::MAX].contains(&x), "{token}");
            }
        }
        let kept = "0.30000000000000004 and 123 in /tmp/room-18446744073709551615.toml, \
                    obstacles[3], 2.5e-7, v1.2.3, x18446744073709551615";
        assert_eq!(short_numbers(kept), kept);
        let e = Error::invalid(Parameter::Lss, format!("is not {huge}"), 1e-200);
        assert_eq!(e.to_string(), "lss is not 1e300 (got 1e-200)");
    }
}
