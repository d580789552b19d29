//! The rows of a sweep: one per finished run, appended to `DIR/rows.jsonl` as each run
//! finishes (one JSON object per line, written whole and at once), so that a killed sweep
//! keeps every finished run and a new start skips them; `DIR/rows.csv` is the same rows in
//! run order, written at the end.
//!
//! A row holds the run index, its key (see [`SweepRun::key`]), the seed, the varied values
//! by field path (`params`), and the fields of [`MetricsReport`] (`metrics`) or the error
//! that ended the run. The real-time factor is left out: it measures the machine, and rows
//! are the same wherever and however often a run is made.

use super::SweepError;
use super::spec::{SweepPlan, SweepRun};
use crate::runtime::MetricsReport;
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The rows file in a sweep's output directory.
pub const ROWS_FILE: &str = "rows.jsonl";
/// The CSV copy of the rows, in run order.
pub const CSV_FILE: &str = "rows.csv";
/// The [`MetricsReport`] fields that depend on the machine, not on the run: not in rows.
pub const MACHINE_FIELDS: &[&str] = &["real_time_factor"];

/// One finished run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Row {
    /// The run index.
    pub run: usize,
    /// The run's key.
    pub key: String,
    /// The scenario's seed.
    pub seed: u64,
    /// The varied values, by field path.
    pub params: Map<String, Value>,
    /// The metrics (angles in rad, lengths in m, times in s), without [`MACHINE_FIELDS`];
    /// `None` if the run failed.
    pub metrics: Option<Map<String, Value>>,
    /// Why the run failed, if it did (the scenario could not be built, the simulator or
    /// controller failed).
    pub error: Option<String>,
}

impl Row {
    /// The row of `run`, with its metrics or its error.
    pub fn new(run: &SweepRun, outcome: Result<&MetricsReport, String>) -> Row {
        let params = run
            .params
            .iter()
            .map(|(f, v)| (f.to_string(), toml_to_json(v)))
            .collect();
        let (metrics, error) = match outcome {
            Ok(m) => (Some(metrics_map(m)), None),
            Err(e) => (None, Some(e)),
        };
        Row {
            run: run.index,
            key: run.key.clone(),
            seed: run.seed,
            params,
            metrics,
            error,
        }
    }

    /// The row as one JSON line (no newline).
    pub fn to_line(&self) -> String {
        serde_json::to_string(self).unwrap_or_default()
    }

    /// A metric as a number, if the run has it.
    pub fn metric(&self, name: &str) -> Option<f64> {
        self.metrics.as_ref()?.get(name)?.as_f64()
    }
}

/// A TOML value as JSON (dates as their text).
pub fn toml_to_json(v: &toml::Value) -> Value {
    match v {
        toml::Value::String(s) => Value::String(s.clone()),
        toml::Value::Integer(i) => Value::from(*i),
        toml::Value::Float(f) => Value::from(*f),
        toml::Value::Boolean(b) => Value::Bool(*b),
        toml::Value::Datetime(d) => Value::String(d.to_string()),
        toml::Value::Array(a) => Value::Array(a.iter().map(toml_to_json).collect()),
        toml::Value::Table(t) => Value::Object(
            t.iter()
                .map(|(k, v)| (k.clone(), toml_to_json(v)))
                .collect(),
        ),
    }
}

/// The report's fields, without [`MACHINE_FIELDS`].
fn metrics_map(m: &MetricsReport) -> Map<String, Value> {
    let mut map = match serde_json::to_value(m) {
        Ok(Value::Object(map)) => map,
        _ => Map::new(),
    };
    for f in MACHINE_FIELDS {
        map.remove(*f);
    }
    map
}

/// The metric names of a row, in [`MetricsReport`]'s order.
pub fn metric_names() -> Vec<&'static str> {
    // The field order of the struct (serde_json's map is sorted, the struct is not).
    const NAMES: &[&str] = &[
        "duration",
        "distance",
        "commanded_distance",
        "distance_ratio",
        "roll_rms",
        "roll_max",
        "pitch_rms",
        "pitch_max",
        "tilt_max",
        "height_error_rms",
        "height_error_max",
        "foot_slip",
        "falls",
        "hanging_legs",
        "oversteps",
        "touchdowns",
        "ik_failures",
        "fit_failures",
    ];
    NAMES.to_vec()
}

/// The rows file of a sweep, open for appending after the rows already in it.
#[derive(Debug)]
pub struct RowLog {
    path: PathBuf,
    file: Mutex<std::fs::File>,
    /// Whether each run has a row (by index).
    done: Vec<bool>,
}

fn io(path: &Path) -> impl Fn(std::io::Error) -> SweepError + '_ {
    move |source| SweepError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Checks `row` (line `line` of `path`) against the plan's run of that index.
fn check(plan: &SweepPlan, row: &Row, path: &Path, line: usize) -> Result<(), SweepError> {
    let rows_err = |message: String| SweepError::Rows {
        path: path.to_path_buf(),
        line,
        message,
    };
    let Some(run) = plan.runs.get(row.run) else {
        return Err(rows_err(format!(
            "run {} is not in this sweep ({} runs): the rows are of another spec; use another \
             output directory",
            row.run,
            plan.runs.len()
        )));
    };
    if run.key != row.key {
        return Err(rows_err(format!(
            "run {} has key {} but this spec's run {} has key {}: the spec or its base scenario \
             changed since these rows were written; use another output directory",
            row.run, row.key, row.run, run.key
        )));
    }
    Ok(())
}

/// The rows of `text` (the rows file's content) and the length of its complete lines: a
/// last line without its newline is the remains of a killed write and is dropped.
fn parse_rows(plan: &SweepPlan, text: &str, path: &Path) -> Result<(Vec<Row>, usize), SweepError> {
    let complete = text.rfind('\n').map_or(0, |i| i + 1);
    let mut rows = Vec::new();
    for (k, line) in text[..complete].lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let row: Row = serde_json::from_str(line).map_err(|e| SweepError::Rows {
            path: path.to_path_buf(),
            line: k + 1,
            message: format!("not a row: {e}"),
        })?;
        check(plan, &row, path, k + 1)?;
        rows.push(row);
    }
    Ok((rows, complete))
}

/// The rows in `dir`'s rows file (none if there is none), checked against `plan`, in run
/// order (one per run: the first of repeated ones).
///
/// # Errors
/// An unreadable file, a line that is not a row, or a row of another spec.
pub fn read_rows(plan: &SweepPlan, dir: &Path) -> Result<Vec<Row>, SweepError> {
    let path = dir.join(ROWS_FILE);
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(io(&path)(e)),
    };
    let (mut rows, _) = parse_rows(plan, &text, &path)?;
    rows.sort_by_key(|r| r.run);
    rows.dedup_by_key(|r| r.run);
    Ok(rows)
}

impl RowLog {
    /// Opens (creating `dir` and the file if needed) the rows file of `plan` in `dir`: reads
    /// the rows already there, checks them against the plan, and cuts off a last line a
    /// kill left unfinished.
    ///
    /// # Errors
    /// As [`read_rows`], or the directory or file cannot be made.
    pub fn open(plan: &SweepPlan, dir: &Path) -> Result<RowLog, SweepError> {
        std::fs::create_dir_all(dir).map_err(io(dir))?;
        let path = dir.join(ROWS_FILE);
        let mut file = std::fs::OpenOptions::new()
            .read(true)
            .append(true)
            .create(true)
            .open(&path)
            .map_err(io(&path))?;
        let mut text = String::new();
        std::io::Read::read_to_string(&mut file, &mut text).map_err(io(&path))?;
        let (rows, complete) = parse_rows(plan, &text, &path)?;
        if complete < text.len() {
            file.set_len(complete as u64).map_err(io(&path))?;
        }
        let mut done = vec![false; plan.runs.len()];
        for r in &rows {
            done[r.run] = true;
        }
        Ok(RowLog {
            path,
            file: Mutex::new(file),
            done,
        })
    }

    /// The file's path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The indices of the runs without a row, in order.
    pub fn pending(&self) -> Vec<usize> {
        (0..self.done.len()).filter(|k| !self.done[*k]).collect()
    }

    /// Appends `row` as one line, written in one call (a kill leaves at most this line
    /// unfinished, which [`RowLog::open`] drops).
    ///
    /// # Errors
    /// The write failed.
    pub fn append(&self, row: &Row) -> Result<(), SweepError> {
        let mut line = row.to_line();
        line.push('\n');
        let mut file = self
            .file
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        file.write_all(line.as_bytes())
            .and_then(|()| file.flush())
            .map_err(io(&self.path))
    }

    /// Appends a row given as its JSON line (made by another process, e.g. a Ray worker),
    /// after checking it belongs to `plan`.
    ///
    /// # Errors
    /// A line that is not a row of `plan`, or the write failed.
    pub fn append_line(&self, plan: &SweepPlan, line: &str) -> Result<(), SweepError> {
        let row: Row = serde_json::from_str(line.trim_end()).map_err(|e| SweepError::Rows {
            path: self.path.clone(),
            line: 0,
            message: format!("not a row: {e}"),
        })?;
        check(plan, &row, &self.path, 0)?;
        self.append(&row)
    }
}

/// One CSV field, quoted when it holds a comma, a quote or a line break (RFC 4180).
fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_owned()
    }
}

fn cell(v: Option<&Value>) -> String {
    match v {
        None | Some(Value::Null) => String::new(),
        Some(Value::String(s)) => s.clone(),
        Some(other) => other.to_string(),
    }
}

/// The rows as CSV: `run,key,seed`, one column per varied field (its path; `scenario.PATH`
/// where the path is also a metric's name; none for `seed`, which has its column), one per
/// metric, `error`.
pub fn csv(plan: &SweepPlan, rows: &[Row]) -> String {
    let metrics = metric_names();
    let fields: Vec<String> = plan
        .axes
        .iter()
        .flat_map(|a| a.fields().map(ToString::to_string))
        .filter(|f| f != "seed")
        .collect();
    let mut header = vec!["run".to_owned(), "key".to_owned(), "seed".to_owned()];
    header.extend(fields.iter().map(|f| {
        if metrics.contains(&f.as_str()) || ["run", "key", "error"].contains(&f.as_str()) {
            format!("scenario.{f}")
        } else {
            f.clone()
        }
    }));
    header.extend(metrics.iter().map(|m| (*m).to_owned()));
    header.push("error".to_owned());
    let mut out = header
        .iter()
        .map(|h| csv_field(h))
        .collect::<Vec<_>>()
        .join(",");
    out.push('\n');
    for r in rows {
        let mut cells = vec![r.run.to_string(), r.key.clone(), r.seed.to_string()];
        cells.extend(fields.iter().map(|f| cell(r.params.get(f))));
        cells.extend(
            metrics
                .iter()
                .map(|m| cell(r.metrics.as_ref().and_then(|x| x.get(*m)))),
        );
        cells.push(r.error.clone().unwrap_or_default());
        out.push_str(
            &cells
                .iter()
                .map(|c| csv_field(c))
                .collect::<Vec<_>>()
                .join(","),
        );
        out.push('\n');
    }
    out
}

/// Writes [`csv`] of `rows` to `dir/rows.csv`; its path.
///
/// # Errors
/// The write failed.
pub fn write_csv(plan: &SweepPlan, rows: &[Row], dir: &Path) -> Result<PathBuf, SweepError> {
    let path = dir.join(CSV_FILE);
    std::fs::write(&path, csv(plan, rows)).map_err(io(&path))?;
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_metric_but_the_machine_ones_is_a_column() {
        let map = metrics_map(&MetricsReport::default());
        let mut names: Vec<&str> = map.keys().map(String::as_str).collect();
        names.sort_unstable();
        let mut want = metric_names();
        want.sort_unstable();
        assert_eq!(names, want);
    }

    #[test]
    fn a_row_keeps_every_bit_of_its_metrics_through_its_json_line() {
        // A row relayed from a Ray worker, or read back on resume, is parsed from its line:
        // serde_json's default float parser reads this ratio one ulp low.
        let x: f64 = 0.392_856_097_666_705_5 / 0.398_000_000_000_000_3;
        let mut metrics = Map::new();
        metrics.insert("distance_ratio".to_owned(), Value::from(x));
        let row = Row {
            run: 0,
            key: "k".to_owned(),
            seed: 1,
            params: Map::new(),
            metrics: Some(metrics),
            error: None,
        };
        let line = serde_json::to_string(&row).unwrap();
        let back: Row = serde_json::from_str(&line).unwrap();
        assert_eq!(serde_json::to_string(&back).unwrap(), line);
        let got = back.metrics.unwrap()["distance_ratio"]
            .as_f64()
            .map(f64::to_bits);
        assert_eq!(got, Some(x.to_bits()), "{line}");
    }

    #[test]
    fn csv_fields_are_quoted_when_needed() {
        assert_eq!(csv_field("a,b"), "\"a,b\"");
        assert_eq!(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
        assert_eq!(csv_field("plain"), "plain");
    }
}
