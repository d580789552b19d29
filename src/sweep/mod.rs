//! Parameter sweeps: one base scenario run many times with fields varied over a grid, a
//! list or random draws (terrain seeds, obstacle sizes and positions, drift, load noise,
//! controller and touchdown parameters), one row of metrics per run.
//!
//! - [`spec`]: the sweep spec (TOML or a table) and its expansion into runs;
//! - [`path`]: field paths such as `obstacles[0].size[2]` written into the scenario table;
//! - [`rows`]: the row of a run, the resumable rows file, the CSV copy;
//! - [`runner`]: one run to its row, and every pending run on this machine's cores;
//! - [`summary`]: tables of falls, tilt, oversteps per varied value and controller;
//! - `plots` (feature `cli`): the same as SVG figures.
//!
//! `hexapod sweep SPEC --out DIR` runs a sweep; the Python package runs the same runs on this
//! machine or as Ray tasks, row for row the same (a run is deterministic for its scenario).

pub mod path;
#[cfg(feature = "cli")]
pub mod plots;
pub mod rows;
pub mod runner;
pub mod spec;
pub mod summary;

pub use path::FieldPath;
pub use rows::{Row, RowLog, read_rows};
pub use runner::{LocalOutcome, run_local, run_row};
pub use spec::{Axis, SweepPlan, SweepRun};
pub use summary::Summary;

use crate::scenario::ScenarioError;
use std::path::{Path, PathBuf};

/// Why a sweep could not be expanded, resumed or written.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// The spec is malformed, or a field, axis or run of it is wrong; the message names it.
    #[error("sweep {path}: {message}")]
    Spec {
        /// The spec file (`<dict>` for a table from Python).
        path: PathBuf,
        /// What is wrong, naming the field.
        message: String,
    },
    /// The base scenario could not be read.
    #[error("sweep base {0}")]
    Scenario(#[source] ScenarioError),
    /// The rows file holds something other than rows of this sweep.
    #[error("{path}: line {line}: {message}")]
    Rows {
        /// The rows file.
        path: PathBuf,
        /// The line (1-based; 0 for a row handed over by a worker).
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
}

impl SweepError {
    /// One word for the kind of problem: `spec`, `scenario`, `rows` or `io`.
    pub fn kind(&self) -> &'static str {
        match self {
            SweepError::Spec { .. } => "spec",
            SweepError::Scenario(_) => "scenario",
            SweepError::Rows { .. } => "rows",
            SweepError::Io { .. } => "io",
        }
    }
}

/// What [`finish`] wrote.
#[derive(Debug, Clone)]
pub struct Finished {
    /// Every row, in run order.
    pub rows: Vec<Row>,
    /// The summary.
    pub summary: Summary,
    /// `rows.csv`, `summary.md`, `summary.json`.
    pub files: Vec<PathBuf>,
}

/// Reads the rows in `dir` and writes `rows.csv` (run order) and the summary next to them.
///
/// # Errors
/// The rows cannot be read or are of another spec, or a write failed.
pub fn finish(plan: &SweepPlan, dir: &Path) -> Result<Finished, SweepError> {
    let rows = read_rows(plan, dir)?;
    std::fs::create_dir_all(dir).map_err(|source| SweepError::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    let csv = rows::write_csv(plan, &rows, dir)?;
    let summary = Summary::of(plan, &rows);
    let [md, js] = summary.write(dir)?;
    Ok(Finished {
        rows,
        summary,
        files: vec![csv, md, js],
    })
}
