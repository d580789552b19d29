//! `hexapod sweep SPEC --out DIR`: a parameter sweep (see [`crate::sweep`]) on every core,
//! one row per run appended to `DIR/rows.jsonl` as it finishes, then `DIR/rows.csv`, the
//! summary (`summary.md`, `summary.json`) and its figures (`by_<field>.svg`). Started again
//! on the same directory it makes only the runs without a row; Ctrl-C keeps the finished
//! rows.

use super::{CliError, interrupt, output};
use crate::sweep::{self, SweepError, SweepPlan};
use clap::Args;
use serde_json::json;
use std::path::PathBuf;

/// `sweep` arguments.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// The sweep spec (TOML; see `scenarios/sweeps/`).
    pub spec: PathBuf,
    /// Directory of the rows and the summary (needed unless `--dry-run`).
    #[arg(long, value_name = "DIR", required_unless_present = "dry_run")]
    pub out: Option<PathBuf>,
    /// Worker threads (0: one per core); the rows do not depend on it.
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub jobs: usize,
    /// List the runs (one JSON object per line: run, key, seed, params) and run nothing.
    #[arg(long)]
    pub dry_run: bool,
    /// Print the outcome as one JSON object instead of the summary tables.
    #[arg(long)]
    pub json: bool,
}

fn sweep_error(e: SweepError) -> CliError {
    CliError::new("sweep", e.to_string()).with_details(json!({ "problem": e.kind() }))
}

/// Runs `hexapod sweep`.
///
/// # Errors
/// A bad spec, rows of another spec in `--out`, a file error, or an interrupt (after the
/// finished rows are kept).
pub fn run(args: SweepArgs) -> Result<(), CliError> {
    let plan = SweepPlan::load(&args.spec).map_err(sweep_error)?;
    if args.dry_run {
        for r in &plan.runs {
            let row = sweep::Row::new(r, Err(String::new()));
            output::line(json!({
                "run": r.index, "key": r.key, "seed": r.seed, "params": row.params,
            }))?;
        }
        return Ok(());
    }
    let Some(out) = args.out else {
        return Err(CliError::invalid("--out DIR is needed to run the sweep"));
    };
    // A bar on a terminal (stderr), nothing when stderr is redirected or with --json.
    let bar = if args.json {
        indicatif::ProgressBar::hidden()
    } else {
        indicatif::ProgressBar::new(plan.runs.len() as u64).with_style(
            indicatif::ProgressStyle::with_template(
                "{spinner} sweep runs [{bar:40}] {pos}/{len} ({per_sec}, {elapsed}, eta {eta})",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        )
    };
    let interrupt = interrupt::install();
    let outcome = sweep::run_local(&plan, &out, args.jobs, interrupt.flag(), &|done, total| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
    });
    bar.finish_and_clear();
    let outcome = outcome.map_err(sweep_error)?;
    if outcome.interrupted {
        eprintln!(
            "hexapod: sweep stopped: {} of {} runs have rows in {}; run the same command to \
             resume",
            outcome.resumed + outcome.ran,
            outcome.runs,
            out.join(sweep::rows::ROWS_FILE).display()
        );
        interrupt.check()?;
    }
    let finished = sweep::finish(&plan, &out).map_err(sweep_error)?;
    let figures =
        sweep::plots::write(&finished.summary, &out).map_err(|e| CliError::new("io", e))?;
    let files: Vec<String> = finished
        .files
        .iter()
        .chain(&figures)
        .map(|p| p.display().to_string())
        .collect();
    if args.json {
        output::line(json!({
            "runs": outcome.runs,
            "resumed": outcome.resumed,
            "ran": outcome.ran,
            "failed": finished.rows.iter().filter(|r| r.error.is_some()).count(),
            "summary": finished.summary,
            "files": files,
        }))?;
    } else {
        output::text(finished.summary.markdown())?;
        output::line(format_args!("\nwrote {}", files.join(", ")))?;
    }
    Ok(())
}
