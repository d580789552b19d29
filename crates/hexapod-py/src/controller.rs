//! `hexapod.Controller`: the controller of the paper (command → gait → terrain fit Q_ter
//! (19)-(34) → transform chain (8)-(18) → 18 joint targets, with Algorithm 1 if asked),
//! one `tick` per control period, on a terrain (flat by default), with the platform feedback
//! of each tick, as the Rust `TickInput` has them.

use crate::convert::{from_py, read_array, to_numpy};
use crate::errors::{controller_error, guard, value_error};
use crate::robot::Robot;
use crate::terrain::Terrain;
use crate::terrain_fit::{FitReport, TerrainFit, parse_mode};
use hexapod_core::gait::LegPhase;
use hexapod_core::platform::Feedback;
use hexapod_core::terrain::TerrainModel;
use hexapod_core::terrain_fit::FitConfig;
use hexapod_core::touchdown::{FootContact, TouchdownConfig};
use hexapod_core::{
    Command, CommandDesc, Controller as CoreController, ControllerConfig, ControllerData,
    HexapodModel, LegId, TickInput, Vector2,
};
use numpy::PyArrayDyn;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

/// A command from a dict, read as a [`CommandDesc`] (`vx`, `vy` (m/s, body frame),
/// `yaw_rate` (rad/s), `gait` (a name: ripple, ripple-smooth, amble, amble-smooth, tripod,
/// wave), `lift_height` (m), `pose` (x, y, z, roll, pitch, yaw) (m, rad) and `step_time`
/// (s per gait step)); omitted keys take the defaults (stand still, tripod, 30 mm lift, the
/// gait's own step time).
///
/// # Errors
/// `ValueError` naming the key at fault.
fn command(dict: &Bound<'_, PyDict>) -> PyResult<Command> {
    let desc = from_py::<CommandDesc>(dict, "command")?;
    // Only the step time can be wrong once the dict has been read.
    Command::try_from(desc).map_err(|_| {
        let t = desc.step_time.unwrap_or(f64::NAN);
        value_error(format!(
            "command.step_time: {t} s must be finite and positive"
        ))
    })
}

/// The terrain fit's settings from Python: None (the full fit with the fast solver), a mode
/// name ("full", "height_only", "off") or a `TerrainFit` (its mode and solver).
///
/// # Errors
/// `ValueError` for an unknown mode name or another type.
fn fit_config(obj: Option<&Bound<'_, PyAny>>) -> PyResult<FitConfig> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok(FitConfig::default());
    };
    if let Ok(fit) = obj.cast::<TerrainFit>() {
        return Ok(fit.borrow().config());
    }
    let mode: String = obj.extract().map_err(|_| {
        value_error("terrain_fit must be None, a mode name or a TerrainFit".to_owned())
    })?;
    Ok(FitConfig {
        mode: parse_mode(&mode)?,
        ..FitConfig::default()
    })
}

/// The keys a feedback dict may have.
const FEEDBACK_KEYS: &str = "time, position, velocity, load, valid";

/// The platform feedback of a tick from `None` (none: zeros, every joint invalid) or a dict:
/// `time` (s), `position` (rad), `velocity` (rad/s), `load` (N·m, sensed joint torque) as
/// 18 numbers or (6, 3) leg-major, `valid` (18 bools; all true if omitted).
///
/// # Errors
/// `ValueError` for an unknown key, a wrong shape or a non-finite value.
fn feedback(dict: Option<&Bound<'_, PyDict>>) -> PyResult<Feedback> {
    let Some(dict) = dict else {
        return Ok(Feedback::default());
    };
    let mut f = Feedback {
        valid: [true; 18],
        ..Feedback::default()
    };
    let joints = |value: &Bound<'_, PyAny>, key: &str| -> PyResult<[f64; 18]> {
        let name = format!("feedback[{key:?}]");
        let a = read_array(value, &name)?;
        if a.len() != 18 || !(a.shape() == [18] || a.shape() == [6, 3]) {
            return Err(value_error(format!(
                "{name}: expected shape (18,) or (6, 3), got {:?}",
                a.shape()
            )));
        }
        if let Some(v) = a.iter().find(|v| !v.is_finite()) {
            return Err(value_error(format!("{name}: {v} is not finite")));
        }
        let v: Vec<f64> = a.iter().copied().collect();
        Ok(std::array::from_fn(|k| v[k]))
    };
    for (key, value) in dict.iter() {
        let key: String = key.extract()?;
        match key.as_str() {
            "time" => {
                f.time = value
                    .extract::<f64>()
                    .ok()
                    .filter(|t| t.is_finite())
                    .ok_or_else(|| value_error("feedback[\"time\"]: expected a finite number"))?;
            }
            "position" => f.position = joints(&value, &key)?,
            "velocity" => f.velocity = joints(&value, &key)?,
            "load" => f.load = joints(&value, &key)?,
            "valid" => {
                let flags: Vec<Bound<'_, PyAny>> = value
                    .try_iter()?
                    .collect::<PyResult<_>>()
                    .map_err(|_| value_error("feedback[\"valid\"]: expected 18 bools"))?;
                if flags.len() != 18 {
                    return Err(value_error(format!(
                        "feedback[\"valid\"]: expected 18 bools, got {}",
                        flags.len()
                    )));
                }
                for (k, flag) in flags.iter().enumerate() {
                    f.valid[k] = flag.is_truthy()?;
                }
            }
            other => {
                return Err(value_error(format!(
                    "feedback: unknown key {other:?} (expected {FEEDBACK_KEYS})"
                )));
            }
        }
    }
    Ok(f)
}

/// The controller of a robot on a terrain, with its per-tick state: starts standing at
/// world `start` (x, y) (m) with the feet on the terrain under their neutral endpoints.
/// `tick(command, dt)` returns the 18 joint targets (rad, leg-major). Every tick fits Q_ter
/// (eqs 19-34) to the terrain at the gait frame: `terrain_fit` is a mode name ("full", the
/// default; "height_only"; "off" for Q_ter = identity) or a `TerrainFit` (mode and solver).
/// `touchdown=True` (or a dict of settings) switches on the closed loop of the paper's
/// Algorithm 1, which reads the `feedback` given to `tick`; the default is the stock
/// open-loop controller.
#[pyclass(module = "hexapod", name = "Controller")]
#[derive(Clone, Debug)]
pub struct Controller {
    terrain: TerrainModel,
    controller: CoreController,
    data: ControllerData,
}

#[pymethods]
impl Controller {
    #[new]
    #[pyo3(signature = (robot = None, terrain = None, *, start = (0.0, 0.0), command = None, terrain_fit = None, touchdown = None))]
    fn new(
        py: Python<'_>,
        robot: Option<PyRef<'_, Robot>>,
        terrain: Option<PyRef<'_, Terrain>>,
        start: (f64, f64),
        command: Option<&Bound<'_, PyDict>>,
        terrain_fit: Option<&Bound<'_, PyAny>>,
        touchdown: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        guard(py, || {
            let model = robot.map_or_else(HexapodModel::phantomx, |r| r.model.clone());
            let terrain = terrain.map_or_else(TerrainModel::default, |t| t.model.clone());
            let command = command.map(self::command).transpose()?.unwrap_or_default();
            let config = ControllerConfig {
                start: [start.0, start.1],
                terrain_fit: fit_config(terrain_fit)?,
                touchdown: touchdown_config(touchdown)?,
                ..ControllerConfig::default()
            };
            let controller =
                CoreController::new(&model, config).map_err(|e| controller_error(py, &e))?;
            let data = controller
                .init(&command, &terrain)
                .map_err(|e| controller_error(py, &e))?;
            Ok(Controller {
                terrain,
                controller,
                data,
            })
        })
    }

    /// One control tick of `dt` seconds with `command` (a dict, see the class doc; the same
    /// dict every tick to keep walking) and the platform's `feedback` at the start of the tick (a dict of `time`, `position`, `velocity`, `load`
    /// and `valid`; None: no measurement). Returns the 18 joint targets (18,) (rad,
    /// leg-major). A foot the leg cannot reach keeps its previous joints (see `ik_errors`).
    ///
    /// Raises ControllerError for a bad time step (not finite, ≤ 0 or longer than the
    /// gait's shortest swing or push) or command value; ValueError for an unknown key or a
    /// bad `feedback`.
    #[pyo3(signature = (command, dt, *, feedback = None))]
    fn tick<'py>(
        &mut self,
        py: Python<'py>,
        command: &Bound<'py, PyDict>,
        dt: f64,
        feedback: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        guard(py, || {
            let command = self::command(command)?;
            let feedback = self::feedback(feedback)?;
            let input = TickInput {
                command: &command,
                feedback: &feedback,
                terrain: &self.terrain,
                dt,
            };
            let targets = self
                .controller
                .tick(&mut self.data, &input)
                .map_err(|e| controller_error(py, &e))?;
            to_numpy(py, targets.position.to_vec(), None, &[18])
        })
    }

    /// Time since the start (s).
    #[getter]
    fn time(&self) -> f64 {
        self.data.time()
    }

    /// The current joint angles (6, 3) (rad).
    #[getter]
    fn joints<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        crate::convert::per_leg(py, |leg| self.data.joints()[leg].to_array())
    }

    /// The phase of each leg, in leg order: "stance" or "swing".
    #[getter]
    fn phases<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        PyTuple::new(
            py,
            LegId::ALL.map(|leg| match self.data.leg_phase(leg) {
                LegPhase::Stance => "stance",
                LegPhase::Swing(_) => "swing",
            }),
        )
    }

    /// Swing progress τ in [0, 1] of each leg (6,), NaN for legs in stance.
    #[getter]
    fn swing_progress<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let data = LegId::ALL
            .map(|leg| match self.data.leg_phase(leg) {
                LegPhase::Stance => f64::NAN,
                LegPhase::Swing(s) => s.progress(),
            })
            .to_vec();
        to_numpy(py, data, None, &[6])
    }

    /// The commanded walking velocity as saturated and rate-limited (vx, vy, yaw_rate) (m/s,
    /// m/s, rad/s); the closed loop may walk faster while it makes up a wait
    /// (`time_behind`).
    #[getter]
    fn twist(&self) -> (f64, f64, f64) {
        let t = self.data.twist();
        (t.vx, t.vy, t.yaw_rate)
    }

    /// The dynamic model's joint torques (53) at the last tick's feedback (18,) (N·m,
    /// leg-major), for the stance set the controller believes in; None without valid
    /// feedback.
    #[getter]
    fn model_torques<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyArrayDyn<f64>>>> {
        self.data
            .model_torques()
            .map(|m| to_numpy(py, m.tau.as_slice().to_vec(), None, &[18]))
            .transpose()
    }

    /// The terrain fit of the last tick (eqs 19-34): the Q_ter in use (`q_ter`, a 4×4
    /// matrix), its iterations and status. Before the first tick, the fit of the start.
    #[getter]
    fn fit_report(&self) -> FitReport {
        FitReport {
            report: *self.data.fit_report(),
        }
    }

    /// The closed loop's state of each leg (Algorithm 1), in leg order: "stance", "swing",
    /// "lowering", "held" (contact sensed, stopped) or "searching" (lowered below the planned
    /// touchdown). Always "stance" with the stock controller.
    #[getter]
    fn touchdown_states<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        PyTuple::new(
            py,
            LegId::ALL.map(|leg| {
                contact_name(
                    self.data
                        .closed_loop()
                        .map_or(FootContact::Stance, |c| c.leg(leg).contact),
                )
            }),
        )
    }

    /// Whether each leg's foot touches the ground, in leg order: the closed loop's contact
    /// estimate (in stance; held, unless measured above its hold point by more than
    /// `arrival_band`; or struck this tick by an upright load over `impact_threshold`), the
    /// gait's stance with the stock controller.
    #[getter]
    fn touching<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        PyTuple::new(py, LegId::ALL.map(|leg| self.data.touching(leg)))
    }

    /// The closed loop's event counts: early, on_time, late, steps, not_found, released,
    /// stalled.
    #[getter]
    fn touchdown_counts<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let c = self
            .data
            .closed_loop()
            .map(|c| *c.counts())
            .unwrap_or_default();
        let d = PyDict::new(py);
        for (k, v) in [
            ("early", c.early),
            ("on_time", c.on_time),
            ("late", c.late),
            ("steps", c.steps),
            ("not_found", c.not_found),
            ("released", c.released),
            ("stalled", c.stalled),
        ] {
            d.set_item(k, v)?;
        }
        Ok(d)
    }

    /// The sensed ground height offset from the believed terrain the closed loop plans with
    /// (m); 0 with the stock controller.
    #[getter]
    fn ground_offset(&self) -> f64 {
        self.data.closed_loop().map_or(0.0, |c| c.ground_offset())
    }

    /// How far (m, world x, y; shape (2,)) the closed loop has sensed the believed terrain to
    /// be misplaced, with `ground_yaw`: it plans on the terrain looked up at
    /// R(ground_yaw) p + ground_shift. Zeros with the stock controller and on flat terrain.
    #[getter]
    fn ground_shift<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let s = self
            .data
            .closed_loop()
            .map_or_else(Vector2::zeros, |c| c.ground_shift());
        to_numpy(py, vec![s.x, s.y], None, &[2])
    }

    /// The rotation (rad, about world z through the origin) of the believed terrain's
    /// sensed misplacement; see `ground_shift`. 0 with the stock controller.
    #[getter]
    fn ground_yaw(&self) -> f64 {
        self.data.closed_loop().map_or(0.0, |c| c.ground_yaw())
    }

    /// True if the last tick's gait waited for a leg searching for the ground.
    #[getter]
    fn waiting(&self) -> bool {
        self.data.waiting()
    }

    /// How far the body is behind its command (s of commanded motion): the time the closed
    /// loop's gait stood still at touchdowns, not yet made up by longer strides (touchdown
    /// setting `catch_up`; at most one gait cycle). 0 with the stock controller.
    #[getter]
    fn time_behind(&self) -> f64 {
        self.data.time_behind()
    }

    /// The legs whose last inverse kinematics failed, with the message, e.g.
    /// `{"lf": "..."}` (empty when every foot was reached).
    #[getter]
    fn ik_errors<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for leg in LegId::ALL {
            if let Some(e) = self.data.ik_error(leg) {
                d.set_item(leg.name(), e.to_string())?;
            }
        }
        Ok(d)
    }
}

/// The closed-loop settings from Python: None or False for the stock open-loop controller,
/// True for the defaults, or a dict of `TouchdownConfig` fields (SI units) over the defaults.
fn touchdown_config(obj: Option<&Bound<'_, PyAny>>) -> PyResult<Option<TouchdownConfig>> {
    let Some(obj) = obj else { return Ok(None) };
    if obj.is_none() {
        return Ok(None);
    }
    if let Ok(on) = obj.extract::<bool>() {
        return Ok(on.then(TouchdownConfig::default));
    }
    if !obj.is_instance_of::<PyDict>() {
        return Err(value_error(
            "touchdown must be None, a bool or a dict of settings",
        ));
    }
    from_py(obj, "touchdown").map(Some)
}

/// The closed loop's per-leg state as a name.
fn contact_name(c: FootContact) -> &'static str {
    match c {
        FootContact::Stance => "stance",
        FootContact::Swing => "swing",
        FootContact::Lowering => "lowering",
        FootContact::Held => "held",
        FootContact::Searching { .. } => "searching",
    }
}

/// Adds `Controller` to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Controller>()?;
    Ok(())
}
