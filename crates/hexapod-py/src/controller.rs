//! `hexapod.Controller`: the kinematic controller of the paper's §II (command → gait →
//! transform chain (8)-(18) → 18 joint targets), one `tick` per control period, on a
//! terrain (flat by default) with Q_ter the identity.

use crate::convert::to_numpy;
use crate::errors::{controller_error, guard, value_error};
use crate::robot::Robot;
use crate::terrain::Terrain;
use hexapod_core::gait::{GaitKind, LegPhase};
use hexapod_core::platform::Feedback;
use hexapod_core::terrain::TerrainModel;
use hexapod_core::{
    Command, Controller as CoreController, ControllerConfig, ControllerData, HexapodModel,
    Isometry3, LegId, TickInput, Vector3,
};
use numpy::PyArrayDyn;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

/// The keys a command dict may have.
const KEYS: &str = "vx, vy, yaw_rate, gait, lift_height, pose";

/// A command from a dict: `vx`, `vy` (m/s, body frame), `yaw_rate` (rad/s), `gait` (a name:
/// ripple, ripple-smooth, amble, amble-smooth, tripod, wave), `lift_height` (m) and `pose`
/// (x, y, z, roll, pitch, yaw) (m, rad); omitted keys take the defaults (stand still,
/// tripod, 30 mm lift).
fn command(dict: &Bound<'_, PyDict>) -> PyResult<Command> {
    let mut c = Command::default();
    for (key, value) in dict.iter() {
        let key: String = key.extract()?;
        let number = || -> PyResult<f64> {
            value
                .extract::<f64>()
                .map_err(|_| value_error(format!("command[{key:?}]: expected a number")))
        };
        match key.as_str() {
            "vx" => c.twist.vx = number()?,
            "vy" => c.twist.vy = number()?,
            "yaw_rate" => c.twist.yaw_rate = number()?,
            "lift_height" => c.lift_height = number()?,
            "gait" => {
                let name: String = value.extract()?;
                c.gait = name
                    .parse::<GaitKind>()
                    .map_err(|e| value_error(format!("command[\"gait\"] = {name:?}: {e}")))?
                    .gait();
            }
            "pose" => {
                let (x, y, z, roll, pitch, yaw): (f64, f64, f64, f64, f64, f64) =
                    value.extract().map_err(|_| {
                        value_error("command[\"pose\"]: expected (x, y, z, roll, pitch, yaw)")
                    })?;
                c.pose.position = Vector3::new(x, y, z);
                c.pose.roll = roll;
                c.pose.pitch = pitch;
                c.pose.yaw = yaw;
            }
            other => {
                return Err(value_error(format!(
                    "command: unknown key {other:?} (expected {KEYS})"
                )));
            }
        }
    }
    Ok(c)
}

/// The kinematic controller of a robot on a terrain, with its per-tick state: starts
/// standing at world `start` (x, y) (m) with the feet on the terrain under their neutral
/// endpoints. `tick(command, dt)` returns the 18 joint targets (rad, leg-major).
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
    #[pyo3(signature = (robot = None, terrain = None, *, start = (0.0, 0.0), command = None))]
    fn new(
        py: Python<'_>,
        robot: Option<PyRef<'_, Robot>>,
        terrain: Option<PyRef<'_, Terrain>>,
        start: (f64, f64),
        command: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        guard(py, || {
            let model = robot.map_or_else(HexapodModel::phantomx, |r| r.model.clone());
            let terrain = terrain.map_or_else(TerrainModel::default, |t| t.model.clone());
            let command = command.map(self::command).transpose()?.unwrap_or_default();
            let controller = CoreController::new(ControllerConfig {
                start: [start.0, start.1],
                ..ControllerConfig::default()
            })
            .map_err(|e| controller_error(py, &e))?;
            let data = controller
                .init(&model, &command, &Isometry3::identity(), &terrain)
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
    /// dict every tick to keep walking). Returns the 18 joint targets (18,) (rad,
    /// leg-major). A foot the leg cannot reach keeps its previous joints (see `ik_errors`).
    ///
    /// Raises ControllerError for a bad time step (not finite, ≤ 0 or longer than the
    /// gait's shortest swing or push) or command value; ValueError for an unknown key.
    #[pyo3(signature = (command, dt))]
    fn tick<'py>(
        &mut self,
        py: Python<'py>,
        command: &Bound<'py, PyDict>,
        dt: f64,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        guard(py, || {
            let command = self::command(command)?;
            let feedback = Feedback::default();
            let q_ter = Isometry3::identity();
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

/// Adds `Controller` to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Controller>()?;
    Ok(())
}
