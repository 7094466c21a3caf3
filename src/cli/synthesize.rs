//! `vigil synthesize`: the surveillance kernel of a problem file, optionally written to a
//! kernel file for `vigil simulate --policy kernel` and `vigil plot kernel`.

use std::path::PathBuf;
use std::time::Instant;

use vigil::problem::Problem;
use vigil::report::{self, synthesis::Synthesis, Format};

use super::args::{other_kernel, KernelArgs, OutputArgs};
use super::{to_stdout, Failure};

/// Arguments of `vigil synthesize`.
#[derive(Debug, clap::Args)]
#[command(mut_arg("format", |a| a.help("Output format (table or json)")))]
pub struct Args {
    /// Problem file (TOML).
    pub file: PathBuf,
    /// The kernel's resolution.
    #[command(flatten)]
    pub kernel: KernelArgs,
    /// Write the kernel to this file (versioned; it records the problem and the resolution).
    #[arg(long, value_name = "KERNEL")]
    pub out: Option<PathBuf>,
    /// List this many lost states (rod free, not kept), spread evenly over the lattice's
    /// lost nodes, to test the kernel from (JSON `lost_starts`).
    #[arg(long = "lost-starts", value_name = "N", default_value_t = 0)]
    pub lost_starts: usize,
    /// With --lost-starts: only the lost states that the kernel in this file (for the same
    /// problem, any resolution) keeps; with a `--hug 0` kernel, the states lost only by the
    /// robust freedom.
    #[arg(long = "kept-by", value_name = "KERNEL", requires = "lost_starts")]
    pub kept_by: Option<PathBuf>,
    /// Output format.
    #[command(flatten)]
    pub output: OutputArgs,
}

/// Runs `vigil synthesize`.
///
/// # Errors
/// See [`Failure`].
pub fn run(a: &Args) -> Result<(), Failure> {
    let format = a.output.format();
    if format == Format::Csv {
        return Err(Failure::Usage(
            "synthesize has no CSV form: use --format table or --format json".into(),
        ));
    }
    let problem = Problem::load(&a.file)?;
    let other = match &a.kept_by {
        Some(path) => Some(other_kernel(&problem, path, "kept-by")?),
        None => None,
    };
    let begin = Instant::now();
    let kernel = a.kernel.kernel(&problem, None)?;
    let seconds = begin.elapsed().as_secs_f64();
    let out = a.out.as_ref().map(|p| p.display().to_string());
    if let Some(path) = &a.out {
        kernel.save(path, &problem.name)?;
    }
    let synthesis = Synthesis {
        problem: &problem,
        kernel: &kernel,
        seconds,
        out: out.as_deref(),
        lost_starts: &match &other {
            Some(o) => kernel.lost_starts_kept_by(a.lost_starts, o),
            None => kernel.lost_starts(a.lost_starts),
        },
    };
    to_stdout(|o| report::write(o, &synthesis, format))
}
