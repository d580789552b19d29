//! `hexapod.SweepPlan` and `hexapod.sweep_run`: the pieces of a parameter sweep (see the
//! root crate's `sweep` module) that the Python layer (`hexapod.sweep`, `python/hexapod/
//! _sweep.py`) joins into a local or a Ray backend. The plan expands a spec and keeps the
//! rows file; a run's payload (a JSON string) is all a worker in another process needs, and
//! `sweep_run` turns it into the row's JSON line, the same line the local runner writes.

use crate::errors::{SWEEP_ERROR, guard, os_error, value_error};
use crate::simulation::toml_table;
use hexapod::sweep::{self, RowLog, SweepError, SweepPlan, SweepRun};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

/// The `path` of a spec given as a dict.
const DICT_SOURCE: &str = "<dict>";

/// How often a local sweep looks for Ctrl-C (KeyboardInterrupt) while its runs go on.
const SIGNAL_POLL: Duration = Duration::from_millis(100);

/// The Python exception of `e`: `SweepError` (kind 'spec', 'scenario' or 'rows'), or the
/// `OSError` of a file.
pub fn sweep_error(py: Python<'_>, e: &SweepError) -> PyErr {
    if let SweepError::Io { path, source } = e {
        return os_error(source, path);
    }
    let kind = match e.kind().into_pyobject(py) {
        Ok(k) => k.into_any(),
        Err(err) => return err.into(),
    };
    SWEEP_ERROR.error(py, e.to_string(), &[("kind", kind)])
}

fn json<'py>(py: Python<'py>, value: &impl serde::Serialize) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(value)
        .map_err(|e| crate::errors::internal_error(py, &format!("serialization: {e}")))?;
    py.import("json")?.call_method1("loads", (text,))
}

/// A sweep spec expanded into its runs: from a spec file (path) or a dict of the same
/// keys (`scenario`, `set`, `axis`, `seed`, `name`).
#[pyclass(frozen, module = "hexapod", name = "SweepPlan")]
pub struct PySweepPlan {
    plan: SweepPlan,
}

impl PySweepPlan {
    fn log(&self, py: Python<'_>, out: &Path) -> PyResult<RowLog> {
        RowLog::open(&self.plan, out).map_err(|e| sweep_error(py, &e))
    }

    fn run(&self, index: usize) -> PyResult<&SweepRun> {
        self.plan.runs.get(index).ok_or_else(|| {
            value_error(format!(
                "run {index}: the sweep has {} runs",
                self.plan.runs.len()
            ))
        })
    }
}

#[pymethods]
impl PySweepPlan {
    /// Expands `spec` (a path to a sweep TOML file, or a dict). Raises SweepError naming
    /// the field of a bad spec (an unknown scenario field, an index out of range, a value
    /// of the wrong type, an empty axis), ScenarioError-like messages inside it for the base
    /// scenario, OSError for an unreadable file.
    #[new]
    fn new(py: Python<'_>, spec: &Bound<'_, PyAny>) -> PyResult<PySweepPlan> {
        guard(py, || {
            let plan = if let Ok(dict) = spec.cast::<PyDict>() {
                let table = toml_table(dict)?;
                let dir = std::env::current_dir().map_err(|e| os_error(&e, Path::new(".")))?;
                SweepPlan::from_table(table, Path::new(DICT_SOURCE), &dir, "sweep")
            } else {
                let path: PathBuf = spec.extract().map_err(|_| {
                    PyTypeError::new_err("spec: expected a path (str or os.PathLike) or a dict")
                })?;
                SweepPlan::load(&path)
            }
            .map_err(|e| sweep_error(py, &e))?;
            Ok(PySweepPlan { plan })
        })
    }

    /// The sweep's name.
    #[getter]
    fn name(&self) -> &str {
        &self.plan.name
    }

    /// The varied fields (each axis's own field), in axis order.
    #[getter]
    fn fields(&self) -> Vec<String> {
        self.plan.axes.iter().map(|a| a.field.to_string()).collect()
    }

    fn __len__(&self) -> usize {
        self.plan.runs.len()
    }

    /// Every run as a dict: run (index), key, seed, params (value by field path).
    fn runs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let list: Vec<_> = self
            .plan
            .runs
            .iter()
            .map(|r| {
                let row = sweep::Row::new(r, Err(String::new()));
                serde_json::json!({"run": r.index, "key": r.key, "seed": r.seed, "params": row.params})
            })
            .collect();
        json(py, &list)
    }

    /// The payload of run `index`: a JSON string, all that `sweep_run` needs to make the run
    /// anywhere (a Ray worker).
    fn payload(&self, index: usize) -> PyResult<String> {
        Ok(self.run(index)?.to_payload())
    }

    /// Opens (creating) the rows file `out/rows.jsonl`, checks the rows already in it
    /// against this plan (rows of another spec raise SweepError), drops a last line a kill
    /// left unfinished, and returns the indices of the runs without a row.
    fn pending(&self, py: Python<'_>, out: PathBuf) -> PyResult<Vec<usize>> {
        guard(py, || Ok(self.log(py, &out)?.pending()))
    }

    /// Appends a row line made by `sweep_run` to `out/rows.jsonl`, after checking that it
    /// is a row of this plan.
    fn append(&self, py: Python<'_>, out: PathBuf, line: &str) -> PyResult<()> {
        guard(py, || {
            self.log(py, &out)?
                .append_line(&self.plan, line)
                .map_err(|e| sweep_error(py, &e))
        })
    }

    /// Makes every run without a row on this machine, on `jobs` threads (None: one per
    /// core), appending each row as it finishes; returns {"runs", "resumed", "ran"}. The GIL
    /// is released; Ctrl-C stops the runs at their next tick, keeps the finished rows and
    /// raises KeyboardInterrupt.
    #[pyo3(signature = (out, jobs = None))]
    fn run_local<'py>(
        &self,
        py: Python<'py>,
        out: PathBuf,
        jobs: Option<usize>,
    ) -> PyResult<Bound<'py, PyAny>> {
        guard(py, || {
            let stop = AtomicBool::new(false);
            let (tx, rx) = std::sync::mpsc::channel();
            // Receivers are not Sync; the lock lets the GIL-free wait borrow it.
            let rx = std::sync::Mutex::new(rx);
            let wait = |timeout: Option<Duration>| {
                let rx = rx.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
                // Done when the worker said so or is gone (a panic drops its sender).
                match timeout {
                    Some(t) => !matches!(
                        rx.recv_timeout(t),
                        Err(std::sync::mpsc::RecvTimeoutError::Timeout)
                    ),
                    None => {
                        let _ = rx.recv();
                        true
                    }
                }
            };
            let outcome = std::thread::scope(|scope| {
                let worker = scope.spawn(|| {
                    let r =
                        sweep::run_local(&self.plan, &out, jobs.unwrap_or(0), &stop, &|_, _| {});
                    let _ = tx.send(());
                    r
                });
                let mut signal = Ok(());
                loop {
                    let done = py.detach(|| wait(Some(SIGNAL_POLL)));
                    if done {
                        break;
                    }
                    if let Err(e) = py.check_signals() {
                        stop.store(true, Ordering::Relaxed);
                        signal = Err(e);
                        py.detach(|| wait(None));
                        break;
                    }
                }
                let r = worker
                    .join()
                    .map_err(|_| crate::errors::internal_error(py, "the sweep thread panicked"))?;
                signal?;
                Ok::<_, PyErr>(r)
            })?
            .map_err(|e| sweep_error(py, &e))?;
            json(
                py,
                &serde_json::json!({
                    "runs": outcome.runs, "resumed": outcome.resumed, "ran": outcome.ran,
                }),
            )
        })
    }

    /// Writes `out/rows.csv` (run order), `out/summary.md` and `out/summary.json` from the
    /// rows in `out`; returns {"rows": the rows as dicts in run order, "summary": the
    /// summary's numbers, "files": the paths written}. The SVG figures are the CLI's
    /// (`hexapod sweep SPEC --out DIR` on the same directory writes them, running nothing).
    fn finish<'py>(&self, py: Python<'py>, out: PathBuf) -> PyResult<Bound<'py, PyAny>> {
        guard(py, || {
            let f = py
                .detach(|| sweep::finish(&self.plan, &out))
                .map_err(|e| sweep_error(py, &e))?;
            json(
                py,
                &serde_json::json!({
                    "rows": f.rows,
                    "summary": f.summary,
                    "files": f.files.iter().map(|p| p.display().to_string()).collect::<Vec<_>>(),
                }),
            )
        })
    }

    fn __repr__(&self) -> String {
        format!(
            "SweepPlan(name={:?}, runs={}, fields={:?})",
            self.plan.name,
            self.plan.runs.len(),
            self.fields()
        )
    }
}

/// Makes the run of `payload` (from `SweepPlan.payload`) in the simulator and returns its
/// row as a JSON line: run, key, seed, params and metrics (or the run's error). The GIL is
/// released while it runs.
#[pyfunction]
fn sweep_run(py: Python<'_>, payload: &str) -> PyResult<String> {
    guard(py, || {
        let run = SweepRun::from_payload(payload).map_err(value_error)?;
        let never = AtomicBool::new(false);
        let row = py
            .detach(|| sweep::run_row(&run, &never))
            .ok_or_else(|| crate::errors::internal_error(py, "an uninterrupted run gave no row"))?;
        Ok(row.to_line())
    })
}

/// Adds `SweepPlan` and `sweep_run` to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PySweepPlan>()?;
    m.add_function(wrap_pyfunction!(sweep_run, m)?)?;
    Ok(())
}
