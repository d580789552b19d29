//! The summary of a sweep's rows: per value of each varied field (and per value of the
//! series field, e.g. the controller), how many runs fell, the tilt, oversteps, hanging legs
//! and distance, as Markdown tables (`DIR/summary.md`) and JSON (`DIR/summary.json`).
//!
//! The series field is the first axis whose values are all strings (`controller.mode`,
//! `command.gait`, ...); each other axis with more than one value, except `seed` (the
//! replicates), gets a table with the runs of each of its values pooled over the other axes.

use super::SweepError;
use super::rows::Row;
use super::spec::SweepPlan;
use serde::Serialize;
use serde_json::Value;
use std::path::{Path, PathBuf};

/// The summary file (Markdown).
pub const SUMMARY_FILE: &str = "summary.md";
/// The summary numbers (JSON).
pub const SUMMARY_JSON: &str = "summary.json";

/// Statistics of a group of rows. Angles in rad, distances as ratios.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct GroupStats {
    /// Rows in the group.
    pub runs: usize,
    /// Runs that failed (their row has an error and no metrics).
    pub failed: usize,
    /// Runs with at least one fall.
    pub fell: usize,
    /// Mean fall events per run.
    pub falls_mean: f64,
    /// Mean of the runs' largest tilt (rad).
    pub tilt_max_mean: f64,
    /// Largest tilt of any run (rad).
    pub tilt_max_worst: f64,
    /// Mean overstep events per run.
    pub oversteps_mean: f64,
    /// Mean hanging legs per run.
    pub hanging_mean: f64,
    /// Mean travelled over commanded distance.
    pub distance_ratio_mean: f64,
}

impl GroupStats {
    /// The statistics of `rows`.
    pub fn of<'a>(rows: impl IntoIterator<Item = &'a Row>) -> GroupStats {
        let mut s = GroupStats::default();
        let mut ok = 0usize;
        for r in rows {
            s.runs += 1;
            if r.metrics.is_none() {
                s.failed += 1;
                continue;
            }
            ok += 1;
            let m = |n| r.metric(n).unwrap_or(0.0);
            if m("falls") > 0.0 {
                s.fell += 1;
            }
            s.falls_mean += m("falls");
            s.tilt_max_mean += m("tilt_max");
            s.tilt_max_worst = s.tilt_max_worst.max(m("tilt_max"));
            s.oversteps_mean += m("oversteps");
            s.hanging_mean += m("hanging_legs");
            s.distance_ratio_mean += m("distance_ratio");
        }
        if ok > 0 {
            let n = ok as f64;
            s.falls_mean /= n;
            s.tilt_max_mean /= n;
            s.oversteps_mean /= n;
            s.hanging_mean /= n;
            s.distance_ratio_mean /= n;
        }
        s
    }

    /// The share of the successful runs that fell (0 with none).
    pub fn fall_rate(&self) -> f64 {
        let ok = self.runs - self.failed;
        if ok == 0 {
            0.0
        } else {
            self.fell as f64 / ok as f64
        }
    }
}

/// One line of an [`AxisTable`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AxisLine {
    /// The axis value.
    pub value: Value,
    /// The series value (e.g. the controller), if the sweep has a series field.
    pub series: Option<Value>,
    /// The rows with these values, pooled over the other axes.
    pub stats: GroupStats,
}

/// The statistics per value of one axis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AxisTable {
    /// The axis's field path.
    pub field: String,
    /// Whether every value is a number (a plot's x axis).
    pub numeric: bool,
    /// One line per value (and series value), in axis order.
    pub lines: Vec<AxisLine>,
}

/// The summary of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// The sweep's name.
    pub name: String,
    /// Runs in the plan.
    pub runs: usize,
    /// Runs with a row.
    pub rows: usize,
    /// The series field, if any.
    pub series: Option<String>,
    /// All rows per series value (one line without a series field).
    pub overall: Vec<AxisLine>,
    /// Per varied field.
    pub tables: Vec<AxisTable>,
}

fn json(v: &toml::Value) -> Value {
    super::rows::toml_to_json(v)
}

impl Summary {
    /// The summary of `rows` (of `plan`).
    pub fn of(plan: &SweepPlan, rows: &[Row]) -> Summary {
        let series = plan
            .axes
            .iter()
            .find(|a| a.values.iter().all(|v| v.is_str()));
        let series_values: Vec<Option<Value>> = match series {
            Some(a) => a.values.iter().map(|v| Some(json(v))).collect(),
            None => vec![None],
        };
        let in_series = |r: &Row, s: &Option<Value>| match (series, s) {
            (Some(a), Some(v)) => r.params.get(a.field.as_str()) == Some(v),
            _ => true,
        };
        let overall = series_values
            .iter()
            .map(|s| AxisLine {
                value: Value::String("all".to_owned()),
                series: s.clone(),
                stats: GroupStats::of(rows.iter().filter(|r| in_series(r, s))),
            })
            .collect();
        let tables = plan
            .axes
            .iter()
            .filter(|a| {
                Some(a.field.as_str()) != series.map(|s| s.field.as_str())
                    && a.field.as_str() != "seed"
                    && a.values.len() > 1
            })
            .map(|a| AxisTable {
                field: a.field.to_string(),
                numeric: a.values.iter().all(|v| v.is_float() || v.is_integer()),
                lines: a
                    .values
                    .iter()
                    .flat_map(|v| {
                        let v = json(v);
                        series_values.iter().map(move |s| (v.clone(), s.clone()))
                    })
                    .map(|(v, s)| AxisLine {
                        stats: GroupStats::of(rows.iter().filter(|r| {
                            r.params.get(a.field.as_str()) == Some(&v) && in_series(r, &s)
                        })),
                        value: v,
                        series: s,
                    })
                    .collect(),
            })
            .collect();
        Summary {
            name: plan.name.clone(),
            runs: plan.runs.len(),
            rows: rows.len(),
            series: series.map(|s| s.field.to_string()),
            overall,
            tables,
        }
    }

    /// The summary as Markdown.
    pub fn markdown(&self) -> String {
        let mut out = format!("# Sweep `{}`\n\n", self.name);
        out.push_str(&format!(
            "{} of {} runs have a row{}. Falls: runs with at least one fall (tilt over 30°, \
             body contact or 0.25 s airborne) of the runs that ran; means are per run; tilt \
             in degrees.\n",
            self.rows,
            self.runs,
            if self.rows < self.runs {
                " (the sweep is unfinished: run it again to resume)"
            } else {
                ""
            }
        ));
        let series = self.series.as_deref();
        let head = |first: &str| {
            let mut h = format!("| {first} |");
            let mut rule = String::from("|---|");
            if let Some(s) = series {
                h.push_str(&format!(" {s} |"));
                rule.push_str("---|");
            }
            h.push_str(
                " runs | failed | fell | falls/run | tilt max mean | tilt max worst | \
                 oversteps/run | hanging legs/run | travelled/commanded |\n",
            );
            rule.push_str("---|---|---|---|---|---|---|---|---|\n");
            h + &rule
        };
        let line = |l: &AxisLine| {
            let s = &l.stats;
            let mut t = format!("| {} |", cell(&l.value));
            if series.is_some() {
                t.push_str(&format!(
                    " {} |",
                    l.series.as_ref().map(cell).unwrap_or_default()
                ));
            }
            t.push_str(&format!(
                " {} | {} | {} ({:.0} %) | {:.2} | {:.2}° | {:.2}° | {:.2} | {:.2} | {:.3} |\n",
                s.runs,
                s.failed,
                s.fell,
                100.0 * s.fall_rate(),
                s.falls_mean,
                s.tilt_max_mean.to_degrees(),
                s.tilt_max_worst.to_degrees(),
                s.oversteps_mean,
                s.hanging_mean,
                s.distance_ratio_mean
            ));
            t
        };
        out.push_str("\n## All runs\n\n");
        out.push_str(&head(""));
        for l in &self.overall {
            out.push_str(&line(l));
        }
        for t in &self.tables {
            out.push_str(&format!("\n## By `{}`\n\n", t.field));
            out.push_str(&head(&format!("`{}`", t.field)));
            for l in &t.lines {
                out.push_str(&line(l));
            }
        }
        out
    }

    /// Writes `summary.md` and `summary.json` into `dir`; their paths.
    ///
    /// # Errors
    /// A write failed.
    pub fn write(&self, dir: &Path) -> Result<[PathBuf; 2], SweepError> {
        let md = dir.join(SUMMARY_FILE);
        let js = dir.join(SUMMARY_JSON);
        let io = |path: &Path| {
            let path = path.to_path_buf();
            move |source| SweepError::Io { path, source }
        };
        std::fs::write(&md, self.markdown()).map_err(io(&md))?;
        let text = serde_json::to_string_pretty(self).unwrap_or_default();
        std::fs::write(&js, text + "\n").map_err(io(&js))?;
        Ok([md, js])
    }
}

/// A value in a table cell.
fn cell(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}
