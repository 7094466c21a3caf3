//! The commands of `vigil`, one module each (its `Args` and its `run`), the argument
//! groups they share ([`args`]), failures and exit codes ([`failure`]), progress bars
//! ([`progress`]) and the writing of results.

pub mod args;
pub mod failure;
pub mod progress;

pub mod arcs;
pub mod bound;
pub mod decompose;
pub mod diffdrive;
pub mod game;
pub mod plot;
pub mod simulate;
pub mod synthesize;
pub mod table;

use std::fs;
use std::io::{self, BufWriter, Write};
use std::path::Path;

use vigil::Error;

pub use failure::Failure;

/// Writes a command's result to stdout (buffered) through `write` and flushes it.
///
/// # Errors
/// [`Failure::Output`] when writing fails.
pub fn to_stdout(write: impl FnOnce(&mut dyn Write) -> io::Result<()>) -> Result<(), Failure> {
    let mut out = BufWriter::new(io::stdout());
    write(&mut out)?;
    out.flush()?;
    Ok(())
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

/// Writes a figure of `vigil plot` to `path` and says so on stderr.
///
/// # Errors
/// As [`write_file`].
pub fn write_figure(path: &Path, svg: &str) -> Result<(), Error> {
    write_file(path, svg.as_bytes())?;
    eprintln!("vigil: wrote {}", path.display());
    Ok(())
}
