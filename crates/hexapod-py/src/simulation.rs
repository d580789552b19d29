//! `hexapod.Simulation`: a scenario (TOML file or dict) run in the simulator, tick by tick
//! or to completion, with the state as numpy arrays, the metrics of `hexapod sim` and an
//! optional MCAP log.
//!
//! The run is the root crate's [`Run`] (the same loop as `hexapod sim`), held by the
//! `Simulation` and stepped with the GIL released, so other Python threads run during
//! `run()` and `step(n)`. Dropping the `Simulation` (or `close()`, `__exit__`, an error)
//! ends the run and finishes the log (the recorder's `Drop`).

use crate::convert::{self, TomlProblem, to_numpy, toml_value_with};
use crate::errors::{
    guard, run_error_part, scenario_error, scenario_error_with, simulation_error, value_error,
};
use hexapod::runtime::{MetricsReport, Run, RunError, TickView};
use hexapod::scenario::{BuiltScenario, Scenario, shipped};
use hexapod_core::gait::LegPhase;
use hexapod_core::{Isometry3, LegId};
use hexapod_sim::SimPlatform;
use numpy::{PyArray1, PyArrayDyn};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The `path` of a scenario given as a dict (errors name it; relative paths inside it are
/// resolved against the working directory).
const DICT_SOURCE: &str = "<dict>";

/// Ticks per request in `run()`, between which Python signals (Ctrl-C) are checked.
const RUN_CHUNK: u64 = 25;

/// X_b = [x, y, z, rot_x, rot_y, rot_z] (m, rad) of a pose, R = Rz·Ry·Rx as in eq (8).
fn body_dof(pose: &Isometry3<f64>) -> [f64; 6] {
    let p = pose.translation.vector;
    let (rx, ry, rz) = pose.rotation.euler_angles();
    [p.x, p.y, p.z, rx, ry, rz]
}

/// Everything the state exposes, copied out of one [`TickView`].
#[derive(Clone, Debug)]
struct TickState {
    time: f64,
    ticks: u64,
    body: Option<[f64; 6]>,
    planned_body: [f64; 6],
    commanded: [f64; 18],
    measured: [f64; 18],
    velocity: [f64; 18],
    load: [f64; 18],
    model_torque: Option<[f64; 18]>,
    motor_torque: Option<[f64; 18]>,
    feet: Option<[[f64; 3]; 6]>,
    contact: Option<[bool; 6]>,
    body_contact: Option<bool>,
    swing: [Option<f64>; 6],
}

impl TickState {
    /// The state of `view`; `ticks` is set by the caller.
    fn of(view: &TickView<'_>) -> Self {
        let truth = view.truth;
        TickState {
            time: view.time,
            ticks: 0,
            body: truth.map(|t| body_dof(&t.body)),
            planned_body: body_dof(view.data.locomotion().t_gb()),
            commanded: view.data.targets().position,
            measured: view.feedback.position,
            velocity: view.feedback.velocity,
            load: view.feedback.load,
            model_torque: view.model_torque.copied(),
            motor_torque: truth.map(|t| t.motor_torque),
            feet: truth.map(|t| t.feet.map(|f| [f.x, f.y, f.z])),
            contact: truth.map(|t| t.contact),
            body_contact: truth.map(|t| t.body_contact),
            swing: LegId::ALL.map(|leg| match view.data.leg_phase(leg) {
                LegPhase::Stance => None,
                LegPhase::Swing(s) => Some(s.progress()),
            }),
        }
    }
}

/// A failure of the run, to become a Python exception once the GIL is held again.
#[derive(Debug)]
struct Failure {
    message: String,
    part: &'static str,
    time: Option<f64>,
}

impl From<RunError> for Failure {
    fn from(e: RunError) -> Self {
        let (part, time) = run_error_part(&e);
        Failure {
            message: e.to_string(),
            part,
            time,
        }
    }
}

impl Failure {
    fn into_py(self, py: Python<'_>) -> PyErr {
        simulation_error(py, self.message, self.part, self.time)
    }
}

/// What up to `n` ticks of [`step_run`] did.
struct Stepped {
    /// Ticks run.
    ran: u64,
    /// The state after the last of them, if any ran.
    state: Option<TickState>,
    /// Whether the run is over.
    over: bool,
    /// The metrics so far.
    metrics: MetricsReport,
    /// The failure that ended the steps early, if one did (the run is then over).
    failure: Option<RunError>,
}

/// Runs up to `n` ticks of `run` (called with the GIL released).
fn step_run(run: &mut Run<SimPlatform>, n: u64) -> Stepped {
    let mut ran = 0;
    let mut state = None;
    let mut failure = None;
    while ran < n {
        match run.step() {
            Ok(Some(view)) => {
                ran += 1;
                state = Some(TickState::of(&view));
            }
            Ok(None) => break,
            Err(e) => {
                failure = Some(e);
                break;
            }
        }
    }
    if let Some(s) = state.as_mut() {
        s.ticks = run.ticks_done();
    }
    Stepped {
        ran,
        state,
        over: run.is_over(),
        metrics: run.metrics(),
        failure,
    }
}

/// The run of `built` on the simulator, logging to `log` (its path and the scenario's TOML
/// text) if given.
fn start_run(
    built: &BuiltScenario,
    log: Option<(PathBuf, String)>,
) -> Result<Run<SimPlatform>, Failure> {
    let platform =
        SimPlatform::new(&built.model, &built.sim, &built.scene).map_err(|e| Failure {
            message: e.to_string(),
            part: "sim",
            time: None,
        })?;
    let recorder = log
        .map(|(path, toml)| built.recorder(&path, &toml))
        .transpose()
        .map_err(|e| Failure::from(RunError::from(e)))?;
    let parts = built.run_parts(platform, recorder).map_err(|e| Failure {
        message: e.to_string(),
        part: "controller",
        time: Some(0.0),
    })?;
    Ok(Run::new(parts)?)
}

/// The scenario dict as a TOML table ([`toml_value_with`]): a value TOML cannot hold is a
/// `ScenarioError` naming its field, a non-str key a `TypeError`.
pub fn toml_table(dict: &Bound<'_, PyDict>) -> PyResult<toml::Table> {
    let py = dict.py();
    let bad = |field: &str, problem: TomlProblem| match problem {
        TomlProblem::Key(what) => PyTypeError::new_err(format!(
            "scenario: `{}`: {what}",
            if field.is_empty() {
                "(top level)"
            } else {
                field
            }
        )),
        TomlProblem::Range(what) | TomlProblem::Type(what) => scenario_error_with(
            py,
            format!("scenario {DICT_SOURCE}: `{field}`: {what}"),
            "parse",
            DICT_SOURCE,
            Some(field),
            None,
        ),
    };
    match toml_value_with(dict.as_any(), "", &bad)? {
        toml::Value::Table(table) => Ok(table),
        other => Err(PyTypeError::new_err(format!(
            "scenario: expected a table, got {}",
            other.type_str()
        ))),
    }
}

/// The scenario of `scenario` (a path or a dict) and its TOML text (for the log).
fn load(scenario: &Bound<'_, PyAny>) -> PyResult<(Scenario, String)> {
    let py = scenario.py();
    if let Ok(dict) = scenario.cast::<PyDict>() {
        let table = toml_table(dict)?;
        let text = toml::to_string(&table).unwrap_or_default();
        let s = Scenario::from_table(table, Path::new(DICT_SOURCE))
            .map_err(|e| scenario_error(py, &e))?;
        return Ok((s, text));
    }
    let path: PathBuf = scenario.extract().map_err(|_| {
        PyTypeError::new_err(format!(
            "scenario: expected a path (str or os.PathLike) or a dict, got {}",
            scenario
                .get_type()
                .name()
                .map(|n| n.to_string())
                .unwrap_or_default()
        ))
    })?;
    // A shipped scenario's name (e.g. "flat_walk") where no such file exists.
    if let Some(name) = path
        .to_str()
        .filter(|n| !path.exists() && shipped(n).is_some())
    {
        let s = Scenario::open(name).map_err(|e| scenario_error(py, &e))?;
        let text = s.text.clone();
        return Ok((s, text));
    }
    let s = Scenario::load(&path).map_err(|e| scenario_error(py, &e))?;
    let text = s.text.clone();
    Ok((s, text))
}

/// The summary of a run (the `metrics` of `hexapod sim --json`): the fields of
/// [`MetricsReport`] (angles in rad, lengths in m, times in s), read-only attributes made
/// from its serde form by [`convert::add_field_properties`] in [`register`].
#[pyclass(frozen, module = "hexapod", name = "Metrics")]
#[derive(Clone, Debug)]
pub struct Metrics {
    report: MetricsReport,
}

impl From<&MetricsReport> for Metrics {
    fn from(m: &MetricsReport) -> Self {
        Metrics { report: m.clone() }
    }
}

impl Metrics {
    /// The serde form of the report, as a dict.
    fn fields<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        Ok(convert::to_py(py, &self.report)?.cast_into::<PyDict>()?)
    }
}

#[pymethods]
impl Metrics {
    /// The fields as a dict, keyed as the CLI's JSON `metrics`.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        self.fields(py)
    }

    fn __repr__(&self) -> String {
        let m = &self.report;
        format!(
            "Metrics(duration={}, distance={:.4}, distance_ratio={:.3}, roll_max={:.4}, \
             pitch_max={:.4}, falls={}, ...)",
            m.duration, m.distance, m.distance_ratio, m.roll_max, m.pitch_max, m.falls
        )
    }
}

/// The state of a simulated robot after a control tick. Joint vectors are (18,) leg-major;
/// world-frame poses and points; SI units. The simulator's truth (`body`, `feet`,
/// `contact`, `body_contact`, `motor_torque`) is what the controller does not see.
#[pyclass(frozen, module = "hexapod", name = "SimState")]
#[derive(Clone, Debug)]
pub struct SimState {
    state: TickState,
}

fn vec18<'py>(py: Python<'py>, v: &[f64; 18]) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    to_numpy(py, v.to_vec(), None, &[18])
}

#[pymethods]
impl SimState {
    /// Run time at the end of the tick (s).
    #[getter]
    fn time(&self) -> f64 {
        self.state.time
    }
    /// Control ticks run.
    #[getter]
    fn ticks(&self) -> u64 {
        self.state.ticks
    }
    /// True body DOF X_b = [x, y, z, rot_x, rot_y, rot_z] (6,) of `base_link` (m, rad;
    /// R = Rz·Ry·Rx, eq (8)).
    #[getter]
    fn body<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let b = self.state.body.unwrap_or([f64::NAN; 6]);
        to_numpy(py, b.to_vec(), None, &[6])
    }
    /// The controller's planned body pose T_gb as X_b (6,) (m, rad).
    #[getter]
    fn planned_body<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        to_numpy(py, self.state.planned_body.to_vec(), None, &[6])
    }
    /// Commanded joint positions (18,) (rad): the tick's targets.
    #[getter]
    fn commanded<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        vec18(py, &self.state.commanded)
    }
    /// Measured joint positions (18,) (rad): the feedback the tick consumed.
    #[getter]
    fn measured<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        vec18(py, &self.state.measured)
    }
    /// Measured joint velocities (18,) (rad/s).
    #[getter]
    fn velocity<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        vec18(py, &self.state.velocity)
    }
    /// Sensed joint load (18,) (N·m, the servo model's Present Load as a torque).
    #[getter]
    fn load<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        vec18(py, &self.state.load)
    }
    /// The dynamic model's joint torques (18,) (N·m, eq (53)), or None where the run loop
    /// does not compute them.
    #[getter]
    fn model_torque<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyArrayDyn<f64>>>> {
        self.state.model_torque.map(|t| vec18(py, &t)).transpose()
    }
    /// Torque each simulated servo applies (18,) (N·m).
    #[getter]
    fn motor_torque<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        vec18(py, &self.state.motor_torque.unwrap_or([f64::NAN; 18]))
    }
    /// True foot positions (6, 3) (world, m).
    #[getter]
    fn feet<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let f = self.state.feet.unwrap_or([[f64::NAN; 3]; 6]);
        to_numpy(py, f.as_flattened().to_vec(), None, &[6, 3])
    }
    /// Whether each foot touches the ground or an obstacle (6,) bool.
    #[getter]
    fn contact<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        PyArray1::from_slice(py, &self.state.contact.unwrap_or([false; 6]))
    }
    /// Whether the body itself touches the ground or an obstacle.
    #[getter]
    fn body_contact(&self) -> bool {
        self.state.body_contact.unwrap_or(false)
    }
    /// The phase of each leg, in leg order: "stance" or "swing".
    #[getter]
    fn phases<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        PyTuple::new(
            py,
            self.state
                .swing
                .map(|s| if s.is_some() { "swing" } else { "stance" }),
        )
    }
    /// Swing progress τ in [0, 1] of each leg (6,), NaN for legs in stance.
    #[getter]
    fn swing_progress<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let data = self.state.swing.map(|s| s.unwrap_or(f64::NAN)).to_vec();
        to_numpy(py, data, None, &[6])
    }

    fn __repr__(&self) -> String {
        format!(
            "SimState(time={:.3}, ticks={})",
            self.state.time, self.state.ticks
        )
    }
}

/// A simulated run of a scenario (the run of `hexapod sim`): build it with
/// `Simulation.from_scenario`, advance it with `step(n)` or `run()`, read `state` and
/// `metrics`. With `log=` it writes the MCAP log of `hexapod sim`, finished on `close()`,
/// at the end of `run()`, on leaving a `with` block, on an error and when garbage-collected.
#[pyclass(module = "hexapod", name = "Simulation")]
pub struct Simulation {
    /// The run, until it is finished (the `Mutex` makes the class `Sync`; every method has
    /// `&mut self` and reaches it with `get_mut`, never blocking).
    run: Mutex<Option<Run<SimPlatform>>>,
    name: String,
    seed: u64,
    dt: f64,
    total: u64,
    ticks: u64,
    over: bool,
    state: Option<TickState>,
    metrics: MetricsReport,
    saturated: Vec<&'static str>,
    log: Option<PathBuf>,
    closed: bool,
}

impl Simulation {
    /// Runs up to `n` ticks with the GIL released; the ticks run.
    fn advance(&mut self, py: Python<'_>, n: u64) -> PyResult<u64> {
        if self.over || n == 0 {
            return Ok(0);
        }
        let Some(run) = self.run.get_mut().unwrap_or_else(|p| p.into_inner()) else {
            return Ok(0);
        };
        let stepped = py.detach(|| step_run(run, n));
        self.saturated = run.saturated().names().collect();
        self.ticks += stepped.ran;
        if let Some(s) = stepped.state {
            self.state = Some(s);
        }
        self.over = stepped.over;
        self.metrics = stepped.metrics;
        match stepped.failure {
            None => Ok(stepped.ran),
            Some(e) => {
                // Finish the log now; the run's error is the one to report.
                let _ = self.finish(py);
                Err(Failure::from(e).into_py(py))
            }
        }
    }

    /// Finishes the run and the log (once), with the GIL released.
    fn finish(&mut self, py: Python<'_>) -> PyResult<()> {
        let run = self.run.get_mut().unwrap_or_else(|p| p.into_inner()).take();
        self.over = true;
        self.closed = true;
        let Some(run) = run else {
            return Ok(());
        };
        let outcome = py
            .detach(|| run.finish())
            .map_err(|e| Failure::from(e).into_py(py))?;
        self.metrics = outcome.metrics;
        self.saturated = outcome.saturated.names().collect();
        if outcome.log.is_some() {
            self.log = outcome.log;
        }
        Ok(())
    }
}

#[pymethods]
impl Simulation {
    /// A simulation of `scenario`: a path to a scenario TOML file, or a dict with the same
    /// keys (`name`, `duration`, `seed`, `command`, `terrain`, `obstacles`, `controller`,
    /// `sim`, ...; see `scenarios/*.toml`). `seed` replaces the scenario's seed; `log` is the
    /// path of an MCAP log to write.
    ///
    /// Raises ScenarioError naming the field of a bad scenario, OSError for an unreadable
    /// file, SimulationError if the simulator or controller cannot start or the log cannot
    /// be created.
    #[staticmethod]
    #[pyo3(signature = (scenario, *, seed = None, log = None))]
    fn from_scenario(
        py: Python<'_>,
        scenario: &Bound<'_, PyAny>,
        seed: Option<u64>,
        log: Option<PathBuf>,
    ) -> PyResult<Simulation> {
        guard(py, || {
            let (mut s, text) = load(scenario)?;
            if let Some(seed) = seed {
                s.seed = seed;
            }
            let built = s.build().map_err(|e| scenario_error(py, &e))?;
            let (name, seed, dt) = (s.name.clone(), s.seed, 1.0 / s.controller.control_rate);
            let log_spec = log.clone().map(|p| (p, text));
            let run = py
                .detach(|| start_run(&built, log_spec))
                .map_err(|f| f.into_py(py))?;
            let total = run.ticks_total();
            Ok(Simulation {
                run: Mutex::new(Some(run)),
                name,
                seed,
                dt,
                total,
                ticks: 0,
                over: total == 0,
                state: None,
                metrics: MetricsReport::default(),
                saturated: Vec::new(),
                log,
                closed: false,
            })
        })
    }

    /// Runs `n` control ticks (fewer at the end of the run); returns the ticks run (0 once
    /// the run is over). The GIL is released while the ticks run.
    ///
    /// Raises SimulationError if the run fails (the log is then finished).
    #[pyo3(signature = (n = 1))]
    fn step(&mut self, py: Python<'_>, n: i64) -> PyResult<u64> {
        let n = u64::try_from(n).map_err(|_| value_error(format!("n = {n}: expected ≥ 0")))?;
        guard(py, || self.advance(py, n))
    }

    /// Runs the rest of the scenario, finishes the run (and the log) and returns its
    /// metrics. The GIL is released while it runs; Ctrl-C (KeyboardInterrupt) is honoured
    /// between chunks of ticks, leaving the run where it stopped.
    ///
    /// Raises SimulationError if the run fails.
    fn run(&mut self, py: Python<'_>) -> PyResult<Metrics> {
        guard(py, || {
            while !self.over {
                self.advance(py, RUN_CHUNK)?;
                py.check_signals()?;
            }
            self.finish(py)?;
            Ok(Metrics::from(&self.metrics))
        })
    }

    /// Ends the run now and finishes the log (idempotent).
    fn close(&mut self, py: Python<'_>) -> PyResult<()> {
        guard(py, || self.finish(py))
    }

    fn __enter__(slf: PyRef<'_, Self>) -> PyRef<'_, Self> {
        slf
    }

    #[pyo3(signature = (*_exc))]
    fn __exit__(&mut self, py: Python<'_>, _exc: &Bound<'_, PyTuple>) -> PyResult<bool> {
        guard(py, || self.finish(py))?;
        Ok(false)
    }

    /// The scenario's name.
    #[getter]
    fn name(&self) -> &str {
        &self.name
    }

    /// The seed in use.
    #[getter]
    fn seed(&self) -> u64 {
        self.seed
    }

    /// The control period (s).
    #[getter]
    fn dt(&self) -> f64 {
        self.dt
    }

    /// Run time (s): ticks run times `dt`.
    #[getter]
    fn time(&self) -> f64 {
        self.ticks as f64 * self.dt
    }

    /// Control ticks run.
    #[getter]
    fn ticks(&self) -> u64 {
        self.ticks
    }

    /// Control ticks of the whole scenario (duration × control rate).
    #[getter]
    fn total_ticks(&self) -> u64 {
        self.total
    }

    /// True once no tick is left (the end, a failure or `close()`).
    #[getter]
    fn finished(&self) -> bool {
        self.over
    }

    /// True once the run and its log are finished (`run()`, `close()`, an error).
    #[getter]
    fn closed(&self) -> bool {
        self.closed
    }

    /// The state after the latest tick, or None before the first.
    #[getter]
    fn state(&self) -> Option<SimState> {
        self.state.clone().map(|state| SimState { state })
    }

    /// The metrics so far (final after `run()` or `close()`).
    #[getter]
    fn metrics(&self) -> Metrics {
        Metrics::from(&self.metrics)
    }

    /// The command parts the controller saturated at its limits so far, by name (`speed`,
    /// `yaw_rate`, `body_offset`, `body_angles`, `lift_height`, `stride`): the robot
    /// executed less than the scenario commanded. Each part's first saturation is also a
    /// warning in the log's `/log`.
    #[getter]
    fn saturated(&self) -> Vec<&'static str> {
        self.saturated.clone()
    }

    /// The MCAP log path (complete once closed), or None.
    #[getter]
    fn log(&self) -> Option<PathBuf> {
        self.log.clone()
    }

    fn __repr__(&self) -> String {
        format!(
            "Simulation(name={:?}, seed={}, ticks={}/{}, finished={})",
            self.name, self.seed, self.ticks, self.total, self.over
        )
    }
}

/// Adds `Simulation`, `SimState` and `Metrics` to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Simulation>()?;
    m.add_class::<SimState>()?;
    m.add_class::<Metrics>()?;
    convert::add_field_properties(
        m,
        &Metrics::from(&MetricsReport::default()),
        Metrics::fields,
    )?;
    Ok(())
}
