//! The `vigil` command line: one module per command under `cli/`, the argument groups they
//! share in `cli/args.rs`, and here the parser, the dispatch and the exit codes (0 success,
//! also on a closed stdout; 2 bad input, one line `vigil: …` on stderr; 1 a failure of the
//! machinery). Results go to stdout, progress and errors to stderr.

mod cli;

use std::process::ExitCode;

use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};

use cli::Failure;

/// Command-line interface of vigil.
#[derive(Debug, Parser)]
#[command(
    name = "vigil",
    version,
    about = "Surveillance strategies for a robot observer that keeps a moving target in view at a fixed distance",
    long_about = None
)]
struct Cli {
    /// What to compute.
    #[command(subcommand)]
    command: Command,
}

/// Subcommands.
#[derive(Debug, Subcommand)]
enum Command {
    /// Escape distance of one rotation: the paper's bound, the exact straight-line minimum and
    /// the SOCP bracket.
    Bound(cli::bound::Args),
    /// A table of escape distances over sweeps of angles and speeds (default: θ₀ = 0°, θ₁ from
    /// 15° to 360°, Vt/Vo ∈ {0.25, 0.5, 0.75, 0.9}, Vo = Lss = 1).
    Table(Box<cli::table::Args>),
    /// Figures (SVG) in the house style; `vigil plot all` redraws every committed figure.
    Plot(cli::plot::Args),
    /// L* as a game: the straight-line numbers beside the exact fixed-sense distance, an
    /// antagonistic lower bound and the discriminating kernel's value, for the free-space
    /// requirement of `bound` (or, with FILE --compare, every escape point of a problem
    /// file).
    Game(cli::game::Args),
    /// Simulates the observer's policy (reactive, rotational and compliant motion) against a
    /// scripted or antagonistic target, checking speed, distance and rod freedom every step.
    Simulate(cli::simulate::Args),
    /// The surveillance kernel of a problem file: from which rod configurations the observer
    /// keeps the target against any target, with the margin the kernel policy climbs.
    Synthesize(cli::synthesize::Args),
    /// The differential-drive (nonholonomic) observer: speed bounds α and β, admissible
    /// wheel–rod angles, the corner rule and simulations of the strategy u2 = u3.
    Diffdrive(cli::diffdrive::Args),
    /// The free rod angles at one target position of a problem file, with what the rod
    /// touches at each arc's ends.
    Arcs(cli::arcs::Args),
    /// The cell decomposition of a problem file: regions, cells, recursive elimination of
    /// escapable cells, the decision of Proposition 1 and the escape points; with a rod
    /// configuration (flags or the file's `[initial]`), the second and third conditions.
    Decompose(cli::decompose::Args),
}

/// Runs a parsed command.
fn run(command: Command) -> Result<(), Failure> {
    match command {
        Command::Bound(a) => cli::bound::run(&a),
        Command::Table(a) => cli::table::run(&a),
        Command::Plot(a) => cli::plot::run(&a),
        Command::Game(a) => cli::game::run(&a),
        Command::Simulate(a) => cli::simulate::run(&a),
        Command::Synthesize(a) => cli::synthesize::run(&a),
        Command::Diffdrive(a) => cli::diffdrive::run(&a),
        Command::Arcs(a) => cli::arcs::run(&a),
        Command::Decompose(a) => cli::decompose::run(&a),
    }
}

/// `command` and every subcommand under it taking a negative number such as `-1` as a
/// flag's value (vigil has no short flags that are digits), so that `--dt -1` reaches the
/// validator of `--dt` instead of being read as an unknown flag.
fn negative_numbers_as_values(command: clap::Command) -> clap::Command {
    command
        .allow_negative_numbers(true)
        .mut_subcommands(negative_numbers_as_values)
}

fn main() -> ExitCode {
    let parsed = negative_numbers_as_values(Cli::command())
        .try_get_matches()
        .and_then(|m| Cli::from_arg_matches(&m));
    let cli = match parsed {
        Ok(cli) => cli,
        Err(e) => return cli::failure::parse_error(&e),
    };
    match run(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => f.report(),
    }
}
