//! The sweep spec: a base scenario, fixed changes to it and the axes to vary, expanded into
//! the list of runs (the cartesian product of the axes, the first axis slowest).
//!
//! ```toml
//! name = "obstacle_height"           # titles of the summary; the file stem if absent
//! scenario = "obstacle_course"       # shipped name, path (relative to this file), or a table
//! seed = 1                           # seed of the `uniform` draws
//!
//! [set]                              # every run: fields by path (tables merge)
//! duration = 8.0
//! "controller.touchdown.step" = 0.01
//!
//! [[axis]]
//! field = "controller.mode"
//! values = ["stock", "closed_loop"]  # a list of any TOML values
//! [[axis]]
//! field = "obstacles[0].size[2]"
//! linspace = [0.01, 0.05]            # `steps` evenly spaced values, both ends included
//! steps = 5
//! with = { "obstacles[0].center[2]" = [0.005, 0.01, 0.015, 0.02, 0.025] }  # one per value
//! [[axis]]
//! field = "seed"
//! range = [1, 10]                    # integers, both ends included (`step`, default 1)
//! [[axis]]
//! field = "conditions.drift_velocity[0]"
//! uniform = [-0.002, 0.002]          # `draws` uniform samples, from the spec's seed
//! draws = 4
//! ```
//!
//! An axis's `with` fields change together with it, one value per axis value (the box's
//! centre height with its height keeps it on the ground); rows carry them, tables and plots
//! use the axis's own field.
//!
//! Each run's scenario is the base scenario's TOML table with the `[set]` fields and the
//! run's axis values written in by [`FieldPath`], then read by the scenario parser: any
//! scenario field can be varied, and a field it does not know, a value of the wrong type or
//! out of range is refused with its error, naming the axis and the field.

use super::SweepError;
use super::path::FieldPath;
use crate::scenario::Scenario;
use hexapod_sim::rng::SplitMix64;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The largest sweep spec file read (bytes).
pub const MAX_SPEC_BYTES: u64 = 1 << 20;
/// The most runs a sweep may expand to.
pub const MAX_RUNS: usize = 1_000_000;

/// The spec's TOML form.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SpecFile {
    #[serde(default)]
    name: Option<String>,
    #[serde(default)]
    description: String,
    scenario: toml::Value,
    #[serde(default)]
    seed: u64,
    #[serde(default)]
    set: toml::Table,
    #[serde(default)]
    axis: Vec<AxisFile>,
}

/// One `[[axis]]`: the field and exactly one way of giving its values.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct AxisFile {
    field: String,
    #[serde(default)]
    values: Option<Vec<toml::Value>>,
    #[serde(default)]
    linspace: Option<[f64; 2]>,
    #[serde(default)]
    steps: Option<usize>,
    #[serde(default)]
    range: Option<[i64; 2]>,
    #[serde(default)]
    step: Option<i64>,
    #[serde(default)]
    uniform: Option<[f64; 2]>,
    #[serde(default)]
    draws: Option<usize>,
    #[serde(default)]
    with: toml::Table,
}

/// One varied field and its values, in order.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// The scenario field.
    pub field: FieldPath,
    /// Its values, in run order.
    pub values: Vec<toml::Value>,
    /// Fields that change with it: each with one value per value of the axis.
    pub with: Vec<(FieldPath, Vec<toml::Value>)>,
}

impl Axis {
    /// Every field this axis sets: its own, then its `with` fields.
    pub fn fields(&self) -> impl Iterator<Item = &FieldPath> {
        std::iter::once(&self.field).chain(self.with.iter().map(|(f, _)| f))
    }
}

/// One run of a sweep.
#[derive(Debug, Clone)]
pub struct SweepRun {
    /// Position in the run list (0-based).
    pub index: usize,
    /// The value of each field the axes set (each axis's own, then its `with` fields), in
    /// axis order.
    pub params: Vec<(FieldPath, toml::Value)>,
    /// The run's scenario as TOML text (the base with `[set]` and the params written in).
    pub scenario: String,
    /// The file the base scenario came from (`shipped:NAME` for a shipped one): errors name
    /// it and relative paths (heightmaps, URDF) are resolved against its directory.
    pub source: PathBuf,
    /// The run's identity: 16 hex digits of FNV-1a 64 over the index and the scenario text.
    /// Rows carry it, so rows of another spec (or a changed base scenario) are recognised.
    pub key: String,
    /// The scenario's seed.
    pub seed: u64,
}

/// A parsed and expanded sweep.
#[derive(Debug, Clone)]
pub struct SweepPlan {
    /// Name (titles of the summary).
    pub name: String,
    /// One line on what it varies.
    pub description: String,
    /// Where the spec came from (a file, or `<dict>`).
    pub source: PathBuf,
    /// The varied fields.
    pub axes: Vec<Axis>,
    /// Every run, by index.
    pub runs: Vec<SweepRun>,
}

/// FNV-1a 64 of `bytes` (Fowler, Noll, Vo): a stable hash, the same on every machine and
/// build, unlike `std`'s hasher.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// `v` rounded to 12 significant digits, so that `linspace` gives 0.35 rather than
/// 0.35000000000000003 in tables and rows.
fn tidy(v: f64) -> f64 {
    format!("{v:.11e}").parse().unwrap_or(v)
}

impl AxisFile {
    /// The values this axis asks for.
    fn values(&self, seed: u64) -> Result<Vec<toml::Value>, String> {
        let given = [
            self.values.is_some(),
            self.linspace.is_some(),
            self.range.is_some(),
            self.uniform.is_some(),
        ];
        if given.iter().filter(|g| **g).count() != 1 {
            return Err("give exactly one of `values`, `linspace`, `range`, `uniform`".into());
        }
        let unused = |name: &str, set: bool| {
            if set {
                Err(format!("`{name}` does not belong with this kind of axis"))
            } else {
                Ok(())
            }
        };
        let values = if let Some(v) = &self.values {
            unused("steps", self.steps.is_some())?;
            unused("step", self.step.is_some())?;
            unused("draws", self.draws.is_some())?;
            v.clone()
        } else if let Some([lo, hi]) = self.linspace {
            unused("step", self.step.is_some())?;
            unused("draws", self.draws.is_some())?;
            let n = self
                .steps
                .ok_or("`linspace` needs `steps` (the number of values)")?;
            if !(lo.is_finite() && hi.is_finite()) {
                return Err(format!("`linspace` = [{lo}, {hi}]: must be finite"));
            }
            check_count("steps", n)?;
            (0..n)
                .map(|k| {
                    let v = if n == 1 {
                        lo
                    } else {
                        lo + (hi - lo) * k as f64 / (n - 1) as f64
                    };
                    toml::Value::Float(tidy(v))
                })
                .collect()
        } else if let Some([first, last]) = self.range {
            unused("steps", self.steps.is_some())?;
            unused("draws", self.draws.is_some())?;
            let step = self.step.unwrap_or(1);
            if step <= 0 || last < first {
                return Err(format!(
                    "`range` = [{first}, {last}], step {step}: needs first <= last and a positive step"
                ));
            }
            let n = (last.abs_diff(first) / step.unsigned_abs()).saturating_add(1);
            check_count("range", usize::try_from(n).unwrap_or(usize::MAX))?;
            (0..n as i64)
                .map(|k| toml::Value::Integer(first + k * step))
                .collect()
        } else if let Some([lo, hi]) = self.uniform {
            unused("steps", self.steps.is_some())?;
            unused("step", self.step.is_some())?;
            let n = self
                .draws
                .ok_or("`uniform` needs `draws` (the number of samples)")?;
            if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                return Err(format!("`uniform` = [{lo}, {hi}]: needs finite lo <= hi"));
            }
            check_count("draws", n)?;
            // One stream per field: the draws do not depend on the order of the axes.
            let mut rng = SplitMix64::new(seed ^ fnv1a64(self.field.as_bytes()));
            (0..n)
                .map(|_| toml::Value::Float(lo + (hi - lo) * rng.next_f64()))
                .collect()
        } else {
            Vec::new()
        };
        if values.is_empty() {
            return Err("has no values".into());
        }
        Ok(values)
    }
}

fn check_count(what: &str, n: usize) -> Result<(), String> {
    if n == 0 {
        Err(format!("`{what}` = 0: has no values"))
    } else if n > MAX_RUNS {
        Err(format!(
            "`{what}` = {n}: more than {MAX_RUNS} values (MAX_RUNS)"
        ))
    } else {
        Ok(())
    }
}

/// The leaves of `[set]`: each non-table value with its path (tables merge field by field).
fn set_leaves(prefix: &str, table: &toml::Table, out: &mut Vec<(String, toml::Value)>) {
    for (k, v) in table {
        let path = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        match v {
            toml::Value::Table(t) if !t.is_empty() => set_leaves(&path, t, out),
            other => out.push((path, other.clone())),
        }
    }
}

/// `value` as written in a TOML file, for messages.
pub fn show(value: &toml::Value) -> String {
    match value {
        toml::Value::String(s) => format!("{s:?}"),
        other => other.to_string(),
    }
}

impl SweepPlan {
    /// Reads and expands a spec file.
    ///
    /// # Errors
    /// [`SweepError`] naming the file and the field.
    pub fn load(path: &Path) -> Result<SweepPlan, SweepError> {
        let text = hexapod_core::input_file::read_text_limited(path, MAX_SPEC_BYTES).map_err(
            |source| SweepError::Io {
                path: path.to_path_buf(),
                source,
            },
        )?;
        let table: toml::Table = toml::from_str(&text).map_err(|e| SweepError::Spec {
            path: path.to_path_buf(),
            message: e.to_string().trim_end().to_owned(),
        })?;
        let dir = path.parent().unwrap_or(Path::new("."));
        let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("sweep");
        SweepPlan::from_table(table, path, dir, stem)
    }

    /// Expands a spec given as a table (a parsed file, or a Python dict). `source` names it
    /// in errors, `dir` anchors a relative `scenario` path, `default_name` is the name when
    /// the spec gives none.
    ///
    /// # Errors
    /// [`SweepError::Spec`] naming the field; [`SweepError::Scenario`] for the base scenario.
    pub fn from_table(
        table: toml::Table,
        source: &Path,
        dir: &Path,
        default_name: &str,
    ) -> Result<SweepPlan, SweepError> {
        let spec_err = |message: String| SweepError::Spec {
            path: source.to_path_buf(),
            message,
        };
        let spec: SpecFile = toml::Value::Table(table)
            .try_into()
            .map_err(|e: toml::de::Error| spec_err(e.to_string().trim_end().to_owned()))?;
        let (base, base_source) = base_scenario(&spec.scenario, source, dir)?;
        let mut fixed = Vec::new();
        set_leaves("", &spec.set, &mut fixed);
        let fixed = fixed
            .into_iter()
            .map(|(p, v)| {
                FieldPath::parse(&p)
                    .map(|f| (f, v))
                    .map_err(|e| spec_err(format!("`set`: {e}")))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let mut axes: Vec<Axis> = Vec::new();
        for (k, a) in spec.axis.iter().enumerate() {
            let field = FieldPath::parse(&a.field)
                .map_err(|e| spec_err(format!("`axis[{k}].field`: {e}")))?;
            let values = a
                .values(spec.seed)
                .map_err(|e| spec_err(format!("`axis[{k}]` (field `{field}`): {e}")))?;
            let mut with = Vec::new();
            for (p, v) in &a.with {
                let f =
                    FieldPath::parse(p).map_err(|e| spec_err(format!("`axis[{k}].with`: {e}")))?;
                let list = match v {
                    toml::Value::Array(list) if list.len() == values.len() => list.clone(),
                    other => {
                        return Err(spec_err(format!(
                            "`axis[{k}].with.\"{p}\"`: expected an array of {} values (one per \
                             value of `{field}`), got {}",
                            values.len(),
                            show(other)
                        )));
                    }
                };
                with.push((f, list));
            }
            let axis = Axis {
                field,
                values,
                with,
            };
            for f in axis.fields() {
                if axes.iter().flat_map(Axis::fields).any(|g| g == f)
                    || axis.fields().filter(|g| *g == f).count() > 1
                {
                    return Err(spec_err(format!(
                        "`axis[{k}]`: field `{f}` is varied twice"
                    )));
                }
                if fixed.iter().any(|(g, _)| g == f) {
                    return Err(spec_err(format!(
                        "`axis[{k}]`: field `{f}` is also fixed in `set`"
                    )));
                }
            }
            axes.push(axis);
        }
        let total = axes
            .iter()
            .try_fold(1usize, |n, a| n.checked_mul(a.values.len()))
            .filter(|n| *n <= MAX_RUNS)
            .ok_or_else(|| {
                spec_err(format!(
                    "the axes give more than {MAX_RUNS} runs (MAX_RUNS): {}",
                    axes.iter()
                        .map(|a| format!("{} × `{}`", a.values.len(), a.field))
                        .collect::<Vec<_>>()
                        .join(", ")
                ))
            })?;
        let mut with_fixed = base;
        for (f, v) in &fixed {
            f.set(&mut with_fixed, v.clone())
                .map_err(|e| spec_err(format!("`set`: {e}")))?;
        }
        let mut runs = Vec::with_capacity(total);
        for index in 0..total {
            // Mixed radix, the last axis fastest.
            let mut rest = index;
            let mut picks = vec![0; axes.len()];
            for (a, axis) in axes.iter().enumerate().rev() {
                picks[a] = rest % axis.values.len();
                rest /= axis.values.len();
            }
            let params: Vec<(FieldPath, toml::Value)> = axes
                .iter()
                .zip(&picks)
                .flat_map(|(a, &p)| {
                    std::iter::once((a.field.clone(), a.values[p].clone()))
                        .chain(a.with.iter().map(move |(f, v)| (f.clone(), v[p].clone())))
                })
                .collect();
            let described = || {
                params
                    .iter()
                    .map(|(f, v)| format!("{f} = {}", show(v)))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            let mut table = with_fixed.clone();
            for (f, v) in &params {
                f.set(&mut table, v.clone())
                    .map_err(|e| spec_err(format!("run {index} ({}): {e}", described())))?;
            }
            let text = toml::to_string(&table)
                .map_err(|e| spec_err(format!("run {index} ({}): {e}", described())))?;
            let scenario = Scenario::from_toml(&text, &base_source)
                .map_err(|e| spec_err(format!("run {index} ({}): {e}", described())))?;
            let mut hashed = index.to_le_bytes().to_vec();
            hashed.extend_from_slice(text.as_bytes());
            runs.push(SweepRun {
                index,
                params,
                key: format!("{:016x}", fnv1a64(&hashed)),
                seed: scenario.seed,
                scenario: text,
                source: base_source.clone(),
            });
        }
        Ok(SweepPlan {
            name: spec.name.unwrap_or_else(|| default_name.to_owned()),
            description: spec.description,
            source: source.to_path_buf(),
            axes,
            runs,
        })
    }
}

/// A [`SweepRun`] as JSON, for a worker in another process (a Ray task).
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Payload {
    index: usize,
    key: String,
    seed: u64,
    params: Vec<(String, toml::Value)>,
    scenario: String,
    source: PathBuf,
}

impl SweepRun {
    /// The run's scenario, parsed.
    ///
    /// # Errors
    /// The scenario parser's error (a plan checks every run, so only for a payload made
    /// elsewhere).
    pub fn scenario(&self) -> Result<Scenario, crate::scenario::ScenarioError> {
        Scenario::from_toml(&self.scenario, &self.source)
    }

    /// The run as one JSON string: what a worker elsewhere needs to make it
    /// ([`SweepRun::from_payload`]).
    pub fn to_payload(&self) -> String {
        let p = Payload {
            index: self.index,
            key: self.key.clone(),
            seed: self.seed,
            params: self
                .params
                .iter()
                .map(|(f, v)| (f.to_string(), v.clone()))
                .collect(),
            scenario: self.scenario.clone(),
            source: self.source.clone(),
        };
        serde_json::to_string(&p).unwrap_or_default()
    }

    /// The run of a [`SweepRun::to_payload`] string.
    ///
    /// # Errors
    /// Not a payload, or a field path in it is malformed.
    pub fn from_payload(text: &str) -> Result<SweepRun, String> {
        let p: Payload =
            serde_json::from_str(text).map_err(|e| format!("not a sweep run payload: {e}"))?;
        let params = p
            .params
            .into_iter()
            .map(|(f, v)| FieldPath::parse(&f).map(|f| (f, v)))
            .collect::<Result<_, _>>()?;
        Ok(SweepRun {
            index: p.index,
            params,
            scenario: p.scenario,
            source: p.source,
            key: p.key,
            seed: p.seed,
        })
    }
}

/// The base scenario's table and source: a path (relative to `dir`, else as
/// [`Scenario::open`]: a path from the working directory or a shipped name), or a table.
fn base_scenario(
    value: &toml::Value,
    source: &Path,
    dir: &Path,
) -> Result<(toml::Table, PathBuf), SweepError> {
    match value {
        toml::Value::String(arg) => {
            let near = dir.join(arg);
            let s = if near.is_file() {
                Scenario::load(&near)
            } else {
                Scenario::open(arg)
            }
            .map_err(SweepError::Scenario)?;
            let table = toml::from_str(&s.text).map_err(|e| SweepError::Spec {
                path: s.source.clone(),
                message: e.to_string(),
            })?;
            Ok((table, s.source))
        }
        toml::Value::Table(t) => {
            Scenario::from_table(t.clone(), source).map_err(SweepError::Scenario)?;
            Ok((t.clone(), source.to_path_buf()))
        }
        other => Err(SweepError::Spec {
            path: source.to_path_buf(),
            message: format!(
                "`scenario`: expected a scenario name, a path or a table, got {}",
                other.type_str()
            ),
        }),
    }
}
