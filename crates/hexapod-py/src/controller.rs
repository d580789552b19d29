//! `hexapod.Controller`: the kinematic controller of the paper's §II (command → gait →
//! transform chain (8)-(18) → 18 joint targets), one `tick` per control period, on a
//! terrain (flat by default), with Q_ter (eq (8); the identity by default, or a
//! `TerrainFit` report or 4×4 transform per tick) and the platform feedback of each tick, as
//! the Rust `TickInput` has them.

use crate::convert::{from_py, read_array, to_numpy};
use crate::errors::{controller_error, guard, value_error};
use crate::robot::Robot;
use crate::terrain::Terrain;
use crate::terrain_fit::FitReport;
use hexapod_core::gait::LegPhase;
use hexapod_core::platform::Feedback;
use hexapod_core::terrain::TerrainModel;
use hexapod_core::touchdown::{FootContact, TouchdownConfig};
use hexapod_core::{
    Command, CommandDesc, Controller as CoreController, ControllerConfig, ControllerData,
    HexapodModel, Isometry3, LegId, Matrix3, Rotation3, TickInput, UnitQuaternion,
};
use nalgebra::Translation3;
use numpy::PyArrayDyn;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

/// A command from a dict, read as a [`CommandDesc`] (`vx`, `vy` (m/s, body frame),
/// `yaw_rate` (rad/s), `gait` (a name: ripple, ripple-smooth, amble, amble-smooth, tripod,
/// wave), `lift_height` (m) and `pose` (x, y, z, roll, pitch, yaw) (m, rad)); omitted keys
/// take the defaults (stand still, tripod, 30 mm lift).
fn command(dict: &Bound<'_, PyDict>) -> PyResult<Command> {
    from_py::<CommandDesc>(dict, "command").map(Command::from)
}

/// How far from a rotation (orthonormal, det 1) the 3×3 block of a Q_ter matrix may be.
const ROTATION_TOLERANCE: f64 = 1e-9;

/// Q_ter (eq (8)) from `None` (the identity), a `FitReport` (its `pose`) or a 4×4
/// homogeneous rigid transform (array-like).
///
/// # Errors
/// `ValueError` for a matrix that is not 4×4, not finite or not a rigid transform.
fn q_ter(obj: Option<&Bound<'_, PyAny>>) -> PyResult<Isometry3<f64>> {
    let Some(obj) = obj else {
        return Ok(Isometry3::identity());
    };
    if let Ok(report) = obj.cast::<FitReport>() {
        return Ok(report.get().report.pose.q_ter());
    }
    let m = read_array(obj, "q_ter")?;
    if m.shape() != [4, 4] {
        return Err(value_error(format!(
            "q_ter: expected a FitReport or a (4, 4) matrix, got shape {:?}",
            m.shape()
        )));
    }
    if m.iter().any(|v| !v.is_finite()) {
        return Err(value_error("q_ter: the matrix is not finite"));
    }
    let r = Matrix3::from_fn(|i, j| m[[i, j]]);
    let off = (r.transpose() * r - Matrix3::identity()).amax();
    let bottom = [m[[3, 0]], m[[3, 1]], m[[3, 2]], m[[3, 3]] - 1.0];
    if off > ROTATION_TOLERANCE
        || r.determinant() < 0.0
        || bottom.iter().any(|v| v.abs() > ROTATION_TOLERANCE)
    {
        return Err(value_error(
            "q_ter: not a rigid transform (the 3×3 block must be a rotation and the last row \
             [0, 0, 0, 1])",
        ));
    }
    Ok(Isometry3::from_parts(
        Translation3::new(m[[0, 3]], m[[1, 3]], m[[2, 3]]),
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r)),
    ))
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

/// The kinematic controller of a robot on a terrain, with its per-tick state: starts
/// standing at world `start` (x, y) (m) with the feet on the terrain under their neutral
/// endpoints. `tick(command, dt)` returns the 18 joint targets (rad, leg-major).
/// `touchdown=True` (or a dict of settings) switches on the closed loop of the paper's
/// Algorithm 1, which reads the `feedback` given to `tick`; the default is the stock
/// open-loop controller.
#[pyclass(module = "hexapod", name = "Controller")]
#[derive(Clone, Debug)]
pub struct Controller {
    model: HexapodModel,
    terrain: TerrainModel,
    controller: CoreController,
    data: ControllerData,
}

#[pymethods]
impl Controller {
    #[new]
    #[pyo3(signature = (robot = None, terrain = None, *, start = (0.0, 0.0), command = None, q_ter = None, touchdown = None))]
    fn new(
        py: Python<'_>,
        robot: Option<PyRef<'_, Robot>>,
        terrain: Option<PyRef<'_, Terrain>>,
        start: (f64, f64),
        command: Option<&Bound<'_, PyDict>>,
        q_ter: Option<&Bound<'_, PyAny>>,
        touchdown: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        guard(py, || {
            let model = robot.map_or_else(HexapodModel::phantomx, |r| r.model.clone());
            let terrain = terrain.map_or_else(TerrainModel::default, |t| t.model.clone());
            let command = command.map(self::command).transpose()?.unwrap_or_default();
            let q_ter = self::q_ter(q_ter)?;
            let controller = CoreController::new(ControllerConfig {
                start: [start.0, start.1],
                touchdown: touchdown_config(touchdown)?,
                ..ControllerConfig::default()
            })
            .map_err(|e| controller_error(py, &e))?;
            let data = controller
                .init(&model, &command, &q_ter, &terrain)
                .map_err(|e| controller_error(py, &e))?;
            Ok(Controller {
                model,
                terrain,
                controller,
                data,
            })
        })
    }

    /// One control tick of `dt` seconds with `command` (a dict, see the class doc; the same
    /// dict every tick to keep walking), the terrain compensation `q_ter` (Q_ter of eq (8):
    /// a `FitReport`, a 4×4 rigid transform, or None for the identity) and the platform's
    /// `feedback` at the start of the tick (a dict of `time`, `position`, `velocity`, `load`
    /// and `valid`; None: no measurement). Returns the 18 joint targets (18,) (rad,
    /// leg-major). A foot the leg cannot reach keeps its previous joints (see `ik_errors`).
    ///
    /// Raises ControllerError for a bad time step (not finite, ≤ 0 or longer than the
    /// gait's shortest swing or push) or command value; ValueError for an unknown key or a
    /// bad `q_ter` or `feedback`.
    #[pyo3(signature = (command, dt, *, q_ter = None, feedback = None))]
    fn tick<'py>(
        &mut self,
        py: Python<'py>,
        command: &Bound<'py, PyDict>,
        dt: f64,
        q_ter: Option<&Bound<'py, PyAny>>,
        feedback: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        guard(py, || {
            let command = self::command(command)?;
            let feedback = self::feedback(feedback)?;
            let q_ter = self::q_ter(q_ter)?;
            let input = TickInput {
                command: &command,
                feedback: &feedback,
                q_ter: &q_ter,
                terrain: &self.terrain,
                dt,
            };
            let targets = self
                .controller
                .tick(&self.model, &mut self.data, &input)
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

    /// The rate-limited walking velocity in use (vx, vy, yaw_rate) (m/s, m/s, rad/s).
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

    /// The closed loop's state of each leg (Algorithm 1), in leg order: "stance", "swing",
    /// "lowering", "held" (contact sensed, stopped) or "searching" (lowered below the planned
    /// touchdown). Always "stance" with the stock controller.
    #[getter]
    fn touchdown_states<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        PyTuple::new(
            py,
            LegId::ALL.map(|leg| contact_name(self.data.touchdown(leg).contact)),
        )
    }

    /// The closed loop's event counts: early, on_time, late, steps, not_found, released,
    /// stalled.
    #[getter]
    fn touchdown_counts<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let c = self.data.touchdown_counts();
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
        self.data.ground_offset()
    }

    /// How far (m, world x, y; shape (2,)) the closed loop has sensed the believed terrain to
    /// be misplaced, with `ground_yaw`: it plans on the terrain looked up at
    /// R(ground_yaw) p + ground_shift. Zeros with the stock controller and on flat terrain.
    #[getter]
    fn ground_shift<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let s = self.data.ground_shift();
        to_numpy(py, vec![s.x, s.y], None, &[2])
    }

    /// The rotation (rad, about world z through the origin) of the believed terrain's
    /// sensed misplacement; see `ground_shift`. 0 with the stock controller.
    #[getter]
    fn ground_yaw(&self) -> f64 {
        self.data.ground_yaw()
    }

    /// True if the last tick's gait waited for a leg searching for the ground.
    #[getter]
    fn waiting(&self) -> bool {
        self.data.waiting()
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
