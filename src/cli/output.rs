//! Everything a command prints on stdout goes through here (or through a `Write` on a locked
//! stdout with `?`): a write error becomes a [`CliError`], and a closed pipe (`hexapod gait |
//! head -2`) the quiet [`CliError::broken_pipe`] instead of `println!`'s panic.

use super::CliError;
use std::fmt::Display;
use std::io::Write;

/// Prints `text` and a newline on stdout.
///
/// # Errors
/// [`CliError::broken_pipe`] if the reader has gone, an `io` error otherwise.
pub fn line(text: impl Display) -> Result<(), CliError> {
    let mut out = std::io::stdout().lock();
    writeln!(out, "{text}").map_err(stdout_error)?;
    out.flush().map_err(stdout_error)
}

/// Prints `text` on stdout as it is (no newline added).
///
/// # Errors
/// As [`line()`].
pub fn text(text: impl Display) -> Result<(), CliError> {
    let mut out = std::io::stdout().lock();
    write!(out, "{text}").map_err(stdout_error)?;
    out.flush().map_err(stdout_error)
}

/// The error of a failed write to stdout: [`CliError::broken_pipe`] if the reader has gone,
/// else an `io` error naming standard output (e.g. `> /dev/full`).
pub fn stdout_error(e: std::io::Error) -> CliError {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        CliError::broken_pipe()
    } else {
        CliError::new("io", format!("standard output: {e}"))
    }
}
