//! Why a command did not finish, its one-line message and its exit code: 2 for bad input
//! (the library's input errors, usage errors, clap's), 1 for a failure of the machinery,
//! 0 when stdout was closed early (a broken pipe is not a failure).

use std::fmt;
use std::io;
use std::process::ExitCode;

use vigil::error::{short_numbers, Parameter};
use vigil::Error;

/// Why a command did not finish.
#[derive(Debug)]
pub enum Failure {
    /// An error of the library.
    Vigil(Error),
    /// A bad combination or value of arguments that clap cannot see.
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

impl Failure {
    /// A value of flag `--flag` that breaks `rule`, in the library's phrasing:
    /// "--flag rule (got value)".
    pub fn bad_flag(flag: &str, rule: impl fmt::Display, value: impl fmt::Display) -> Self {
        Failure::Usage(format!("--{flag} {rule} (got {value})"))
    }

    /// Prints the one-line message (if any) and gives the exit code.
    pub fn report(self) -> ExitCode {
        match self {
            Failure::Vigil(e) => {
                eprintln!("vigil: {}", printed(&describe(&e)));
                ExitCode::from(if e.is_input_error() { 2 } else { 1 })
            }
            Failure::Usage(msg) => {
                eprintln!("vigil: {}", printed(&msg));
                ExitCode::from(2)
            }
            Failure::Output(e) if e.kind() == io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
            Failure::Output(e) => {
                eprintln!(
                    "vigil: writing output failed: {}",
                    escape_controls(&e.to_string())
                );
                ExitCode::from(1)
            }
        }
    }
}

/// A message as printed: long numbers short ([`short_numbers`]), control characters
/// escaped ([`escape_controls`]).
fn printed(text: &str) -> String {
    escape_controls(&short_numbers(text))
}

/// `text` with its control characters (newlines, tabs, escapes: from a TOML key, a path or
/// a solver's message) written as Rust escapes (`\\n`, `\\u{1b}`), so that an error is one line.
pub fn escape_controls(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        if c.is_control() {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    out
}

/// One-line message for an error of the library, pointing at the flag of the parameter
/// when the command line has one.
fn describe(e: &Error) -> String {
    match e {
        Error::InvalidParameter {
            parameter,
            rule,
            value,
        } => match flag(*parameter) {
            Some(flag) => format!("--{flag} {rule} (got {value})"),
            None => e.to_string(),
        },
        other => other.to_string(),
    }
}

/// The flag that sets a library parameter, when the command line has one (each such flag
/// is spelled as the library names the parameter).
fn flag(parameter: Parameter) -> Option<&'static str> {
    use Parameter as P;
    match parameter {
        P::Vt => Some("vt"),
        P::Vo => Some("vo"),
        P::Lss => Some("lss"),
        P::Ratio => Some("ratio"),
        P::Theta0Deg => Some("theta0-deg"),
        P::Theta1Deg => Some("theta1-deg"),
        P::Headings => Some("headings"),
        P::SamplesPerLss => Some("samples-per-lss"),
        P::Grid => Some("grid"),
        P::Angles => Some("angles"),
        P::PhiDeg => Some("phi-deg"),
        P::Point => Some("point"),
        P::Dt => Some("dt"),
        P::Duration => Some("duration"),
        P::Start => Some("start"),
        P::RodAngleDeg => Some("rod-angle-deg"),
        P::TargetPath => Some("target-path"),
        P::U1Max => Some("u1max"),
        P::U2Max => Some("u2max"),
        P::RelativeDeg => Some("relative-deg"),
        P::Hold => Some("hold"),
        P::PDeg => Some("p-deg"),
        P::QDeg => Some("q-deg"),
        P::GammaIDeg => Some("gamma-i-deg"),
        P::GammaFDeg => Some("gamma-f-deg"),
        P::Cell => Some("cell"),
        P::Kernel => Some("kernel"),
        P::Hug => Some("hug"),
        // Parameters the command line does not set.
        P::Theta0
        | P::Delta
        | P::Rotation
        | P::TolGapAbs
        | P::TolGapRel
        | P::TolFeas
        | P::WindowMargin
        | P::MaxIter
        | P::PhiStart
        | P::TimeWindow
        | P::EllipseData
        | P::EllipseRadius
        | P::EllipseDirection
        | P::EllipseMatrix
        | P::Path
        | P::PathSpeed
        | P::PathOrigin
        | P::PathHeading
        | P::PathVertex
        | P::ArcStart
        | P::ArcEnd
        | P::Arc
        | P::ArcWidth
        | P::OnBoundary
        | P::MergeGap
        | P::SweepTolerance
        | P::Collinear
        | P::Boundary
        | P::Obstacle(_)
        | P::Obstacles
        | P::Margin
        | P::WinMargin
        | P::SeedTolerance
        | P::BoundaryTolerance
        | P::MinOverlap
        | P::TargetX
        | P::TargetY
        | P::RodAngle
        | P::ApproachHeading
        | P::LocusDirections
        | P::EscapePoint
        | P::Rates
        | P::Cfl
        | P::MaxAngleCells
        | P::Tolerance
        | P::Window
        | P::Stages
        | P::Pieces
        | P::Table
        | P::VelocitySamples
        | P::PathPoints
        | P::ApproachSamples
        | P::WindowFactor
        | P::BasinCells
        | P::MinHalfWidth
        | P::ApproachMargin
        | P::RecordEvery
        | P::RandomTurn
        | P::TargetVelocity
        | P::Target
        | P::DistanceTolerance
        | P::Bias
        | P::Rows
        | P::HeatMapGrid
        | P::TimeStep
        | P::Cap
        | P::Horizon => None,
    }
}

/// Handles a command line clap refused: help and version go to stdout (exit 0; 2 when
/// help is shown for a missing subcommand), anything else is one line on stderr (exit 2).
pub fn parse_error(e: &clap::Error) -> ExitCode {
    use clap::error::ErrorKind;
    match e.kind() {
        ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => {
            let _ = e.print();
            ExitCode::SUCCESS
        }
        ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
            let _ = e.print();
            ExitCode::from(2)
        }
        _ => {
            eprintln!("vigil: {}", printed(&one_line(&e.render().to_string())));
            ExitCode::from(2)
        }
    }
}

/// Folds clap's message into one line: everything before its usage and help hints (the
/// rule broken and, for missing arguments, which ones), joined with spaces.
fn one_line(text: &str) -> String {
    let parts: Vec<&str> = text
        .lines()
        .map(str::trim)
        .take_while(|l| !l.starts_with("Usage:") && !l.starts_with("For more information"))
        .filter(|l| !l.is_empty() && !l.starts_with("tip:"))
        .collect();
    let joined = parts.join(" ");
    let joined = joined.trim_start_matches("error: ").trim();
    if joined.is_empty() {
        "bad arguments (see `vigil --help`)".to_string()
    } else {
        joined.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flags_name_the_parameter_as_the_library_does() {
        for p in [Parameter::Vo, Parameter::Theta1Deg, Parameter::GammaIDeg] {
            assert_eq!(flag(p), Some(p.to_string()).as_deref());
        }
        let e = Error::invalid(Parameter::Vo, "must be greater than vt", "vo = 0.5, vt = 1");
        assert_eq!(
            describe(&e),
            "--vo must be greater than vt (got vo = 0.5, vt = 1)"
        );
        let e = Error::invalid(Parameter::Rows, "must not exceed 3", 4);
        assert_eq!(describe(&e), "rows must not exceed 3 (got 4)");
    }

    /// The exit codes the README promises, one per kind of failure: a solver that stops
    /// short (`Error::Solver`, as `socp` returns it on a status other than solved) and a
    /// failed verification are machinery, 1; bad input (a parameter, a problem file, an
    /// unsupported feature) and usage errors are 2; a closed pipe is 0; another write
    /// failure 1.
    #[test]
    fn exit_codes_separate_machinery_from_bad_input() {
        use vigil::error::SolverStatus;
        let solver = Error::Solver {
            status: SolverStatus::MaxIterations,
            context: "lower bound".into(),
        };
        let machinery = [solver, Error::Verification("schedule".into())];
        for e in machinery {
            assert_eq!(Failure::Vigil(e).report(), ExitCode::from(1));
        }
        let input = [
            Error::invalid(Parameter::Vo, "must be greater than vt", 0.5),
            Error::Unsupported("faer".into()),
        ];
        for e in input {
            assert_eq!(Failure::Vigil(e).report(), ExitCode::from(2));
        }
        assert_eq!(Failure::Usage("--x".into()).report(), ExitCode::from(2));
        let pipe = io::Error::from(io::ErrorKind::BrokenPipe);
        assert_eq!(Failure::Output(pipe).report(), ExitCode::SUCCESS);
        let full = io::Error::other("no space left on device");
        assert_eq!(Failure::Output(full).report(), ExitCode::from(1));
    }

    #[test]
    fn control_characters_are_escaped_into_one_line() {
        assert_eq!(escape_controls("a\nb\tc\u{1b}d é"), "a\\nb\\tc\\u{1b}d é");
        assert_eq!(escape_controls("plain"), "plain");
    }
}
