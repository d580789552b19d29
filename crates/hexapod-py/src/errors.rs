//! The Python exceptions of `hexapod`, the mapping of core errors onto them, and the panic
//! guard that keeps Rust panics from crossing into Python.
//!
//! Hierarchy (every class has `__module__ == "hexapod"`):
//!
//! ```text
//! Exception
//! ├── HexapodError                      domain failures: the robot cannot do what was asked
//! │   ├── IkError (+ ValueError)        no joint solution for a foot target
//! │   │   ├── OutOfReachError
//! │   │   ├── JointLimitError
//! │   │   ├── SingularError
//! │   │   └── NonFiniteError
//! │   ├── ModelError (+ ValueError)     a robot description was rejected
//! │   ├── TerrainError (+ ValueError)   a terrain parameter or heightmap file was rejected
//! │   ├── DynamicsError (+ ValueError)  eq (53) cannot be evaluated (stance, state)
//! │   ├── ControllerError (+ ValueError) a controller tick or setup was rejected
//! │   ├── ScenarioError (+ ValueError)  a scenario (file or dict) was rejected, naming the field
//! │   ├── SimulationError               a simulated run failed (controller, physics, log)
//! │   ├── SweepError (+ ValueError)     a sweep spec or its rows file was rejected
//! │   └── ServoError (+ OSError)        a Dynamixel bus transaction failed, naming the servo
//! │       ├── ServoTimeoutError (+ TimeoutError)
//! │       ├── ServoChecksumError
//! │       └── ServoStatusError          the servo refused the instruction
//! └── RuntimeError
//!     └── InternalError                 a bug in hexapod (a caught Rust panic)
//! ```
//!
//! Bad arguments (wrong shape, unknown leg name, a NaN joint angle) are plain `ValueError` or
//! `TypeError`, as in numpy. Each area's errors derive from `HexapodError` the same way: one
//! [`ExceptionClass`] static each, listed in [`CLASSES`], plus a mapping function like
//! [`ik_error`].

use hexapod::runtime::RunError;
use hexapod::scenario::ScenarioError;
use hexapod_core::dynamics::DynamicsError;
use hexapod_core::terrain::{HeightmapError, HeightmapErrorKind, TerrainError};
use hexapod_core::{IkError, ModelError, Vector3};
use hexapod_dxl::BusError;
use hexapod_dxl::protocol1::ErrorBits;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyTuple, PyType};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;

/// A base class of an [`ExceptionClass`].
pub enum Base {
    /// Another class of the hierarchy.
    Class(&'static ExceptionClass),
    /// The built-in `Exception`.
    Exception,
    /// The built-in `ValueError`.
    ValueError,
    /// The built-in `RuntimeError`.
    RuntimeError,
    /// The built-in `OSError`.
    OsError,
    /// The built-in `TimeoutError`.
    TimeoutError,
}

/// A Python exception class, created on first use (per interpreter) from its name, bases and
/// docstring.
pub struct ExceptionClass {
    name: &'static str,
    doc: &'static str,
    bases: &'static [Base],
    class: PyOnceLock<Py<PyType>>,
}

impl ExceptionClass {
    const fn new(name: &'static str, doc: &'static str, bases: &'static [Base]) -> Self {
        ExceptionClass {
            name,
            doc,
            bases,
            class: PyOnceLock::new(),
        }
    }

    /// The class object, created with `type(name, bases, namespace)` the first time.
    pub fn get<'py>(&'static self, py: Python<'py>) -> PyResult<&'py Bound<'py, PyType>> {
        self.class
            .get_or_try_init(py, || {
                let bases = self
                    .bases
                    .iter()
                    .map(|b| match b {
                        Base::Class(c) => c.get(py).cloned(),
                        Base::Exception => Ok(py.get_type::<pyo3::exceptions::PyException>()),
                        Base::ValueError => Ok(py.get_type::<PyValueError>()),
                        Base::RuntimeError => Ok(py.get_type::<pyo3::exceptions::PyRuntimeError>()),
                        Base::OsError => Ok(py.get_type::<pyo3::exceptions::PyOSError>()),
                        Base::TimeoutError => Ok(py.get_type::<pyo3::exceptions::PyTimeoutError>()),
                    })
                    .collect::<PyResult<Vec<_>>>()?;
                let namespace = PyDict::new(py);
                namespace.set_item("__module__", "hexapod")?;
                namespace.set_item("__doc__", self.doc)?;
                let class = py.get_type::<PyType>().call1((
                    self.name,
                    PyTuple::new(py, bases)?,
                    namespace,
                ))?;
                Ok(class.cast_into::<PyType>()?.unbind())
            })
            .map(|c| c.bind(py))
    }

    /// A new instance with message `message` and the attributes `attrs`.
    pub fn error<'py>(
        &'static self,
        py: Python<'py>,
        message: String,
        attrs: &[(&str, Bound<'py, PyAny>)],
    ) -> PyErr {
        let build = || -> PyResult<PyErr> {
            let value = self.get(py)?.call1((message,))?;
            for (name, v) in attrs {
                value.setattr(*name, v)?;
            }
            Ok(PyErr::from_value(value))
        };
        build().unwrap_or_else(|e| e)
    }
}

/// `hexapod.HexapodError`.
pub static HEXAPOD_ERROR: ExceptionClass = ExceptionClass::new(
    "HexapodError",
    "Base class of the errors hexapod raises when the robot cannot do what was asked: \
     inverse kinematics (IkError), robot descriptions (ModelError), terrain, dynamics, \
     controller, scenarios (ScenarioError), simulated runs (SimulationError) and the servo \
     bus (ServoError). Bad arguments are plain ValueError/TypeError; bugs are InternalError, \
     which is deliberately not a HexapodError.",
    &[Base::Exception],
);

/// `hexapod.IkError`.
pub static IK_ERROR: ExceptionClass = ExceptionClass::new(
    "IkError",
    "A foot target has no joint solution (paper eqs (2)-(7)). Also a ValueError.\n\n\
     Attributes: leg (str, 'lf'..'rr'), target (tuple of 3 floats, body frame, m), index \
     (int: the row of a batched call, else None). Subclasses add the numbers of the failure.",
    &[Base::Class(&HEXAPOD_ERROR), Base::ValueError],
);

/// `hexapod.OutOfReachError`.
pub static OUT_OF_REACH_ERROR: ExceptionClass = ExceptionClass::new(
    "OutOfReachError",
    "The target is outside the reachable shell of femur and tibia.\n\n\
     Attributes (m): distance (femur joint to target, im of eq (4)), min (|l_f - l_t|), \
     max (l_f + l_t).",
    &[Base::Class(&IK_ERROR)],
);

/// `hexapod.JointLimitError`.
pub static JOINT_LIMIT_ERROR: ExceptionClass = ExceptionClass::new(
    "JointLimitError",
    "The solution exists but a joint would leave its limits.\n\n\
     Attributes: joint ('coxa', 'femur' or 'tibia'), value (the angle the solution needs, \
     rad), lower, upper (its limits, rad).",
    &[Base::Class(&IK_ERROR)],
);

/// `hexapod.SingularError`.
pub static SINGULAR_ERROR: ExceptionClass = ExceptionClass::new(
    "SingularError",
    "The target lies on the coxa axis, where the coxa angle is undefined.\n\n\
     Attributes: radius (horizontal distance of the target from the coxa axis, m).",
    &[Base::Class(&IK_ERROR)],
);

/// `hexapod.NonFiniteError`.
pub static NON_FINITE_ERROR: ExceptionClass = ExceptionClass::new(
    "NonFiniteError",
    "The target has a NaN or infinite coordinate.",
    &[Base::Class(&IK_ERROR)],
);

/// `hexapod.ModelError`.
pub static MODEL_ERROR: ExceptionClass = ExceptionClass::new(
    "ModelError",
    "A robot description (URDF, stance) was rejected; the message names the offending \
     element. Also a ValueError. An unreadable file is an OSError instead.",
    &[Base::Class(&HEXAPOD_ERROR), Base::ValueError],
);

/// `hexapod.TerrainError`.
pub static TERRAIN_ERROR: ExceptionClass = ExceptionClass::new(
    "TerrainError",
    "A terrain parameter or heightmap file was rejected; the message names it. Also a \
     ValueError.\n\n\
     Attributes: parameter (the offending parameter's name, e.g. 'wavelength', or None), \
     value (its value, or None), path (the heightmap file, or None).",
    &[Base::Class(&HEXAPOD_ERROR), Base::ValueError],
);

/// `hexapod.DynamicsError`.
pub static DYNAMICS_ERROR: ExceptionClass = ExceptionClass::new(
    "DynamicsError",
    "The dynamic model cannot evaluate eq (53) for this state or stance. Also a ValueError.\n\n\
     Attributes: kind (as in the CLI's JSON: 'non_finite', 'overflow', \
     'too_few_stance_legs', 'degenerate_support', 'singular_leg', 'gimbal_lock'), and the \
     numbers of the failure: field, index, value (non_finite); field (overflow); \
     stance_legs; pivot, tolerance; leg, det; rot_y.",
    &[Base::Class(&HEXAPOD_ERROR), Base::ValueError],
);

/// `hexapod.ControllerError`.
pub static CONTROLLER_ERROR: ExceptionClass = ExceptionClass::new(
    "ControllerError",
    "The controller rejected a tick or its setup: a time step that is not finite and \
     positive or longer than the gait allows, a command out of its limits, a start position \
     that is not finite, or an initial stance a foot cannot reach. Also a ValueError.",
    &[Base::Class(&HEXAPOD_ERROR), Base::ValueError],
);

/// `hexapod.ScenarioError`.
pub static SCENARIO_ERROR: ExceptionClass = ExceptionClass::new(
    "ScenarioError",
    "A scenario (TOML file or dict) was rejected; the message names the field. Also a \
     ValueError. An unreadable file is an OSError instead.\n\n\
     Attributes: kind ('parse': malformed, unknown, missing or mistyped field, the message \
     names it; 'invalid': a value out of range; 'terrain': a terrain that cannot be built), \
     field (the dotted field path, e.g. 'command.vx'; for 'parse' errors of a file only the \
     key, or None if the parser names none), value (the \
     offending value as text, or None), path (the file, or '<dict>').",
    &[Base::Class(&HEXAPOD_ERROR), Base::ValueError],
);

/// `hexapod.SimulationError`.
pub static SIMULATION_ERROR: ExceptionClass = ExceptionClass::new(
    "SimulationError",
    "A simulated run failed: the controller refused a tick or could not start, the physics \
     failed, or the MCAP log could not be written. The log, if any, has been finished.\n\n\
     Attributes: part ('controller', 'platform', 'sim' or 'log'), time (run time of the \
     failure, s, or None).",
    &[Base::Class(&HEXAPOD_ERROR)],
);

/// `hexapod.SweepError`.
pub static SWEEP_ERROR: ExceptionClass = ExceptionClass::new(
    "SweepError",
    "A sweep spec was rejected, naming the field (an unknown or mistyped scenario field, an \
     index out of range, an empty axis), or its rows file holds rows of another spec. Also a \
     ValueError. An unreadable file is an OSError instead.\n\n\
     Attributes: kind ('spec': the spec or one of its runs; 'scenario': the base scenario; \
     'rows': the rows file).",
    &[Base::Class(&HEXAPOD_ERROR), Base::ValueError],
);

/// `hexapod.ServoError`.
pub static SERVO_ERROR: ExceptionClass = ExceptionClass::new(
    "ServoError",
    "A Dynamixel bus transaction failed (ROBOTIS e-Manual, Protocol 1.0). Also an OSError.\n\n\
     Attributes: id (the servo addressed, 254 for broadcast), kind ('timeout', 'checksum', \
     'status', 'wrong_id', 'reply_length', 'no_reply_expected', 'io'). Subclasses: \
     ServoTimeoutError, ServoChecksumError, ServoStatusError.",
    &[Base::Class(&HEXAPOD_ERROR), Base::OsError],
);

/// `hexapod.ServoTimeoutError`.
pub static SERVO_TIMEOUT_ERROR: ExceptionClass = ExceptionClass::new(
    "ServoTimeoutError",
    "No (complete) reply came from the servo within the reply timeout, on every attempt: \
     the servo is absent, unpowered or at another baud rate. Also a TimeoutError.\n\n\
     Attributes: timeout (per attempt, s), attempts.",
    &[Base::Class(&SERVO_ERROR), Base::TimeoutError],
);

/// `hexapod.ServoChecksumError`.
pub static SERVO_CHECKSUM_ERROR: ExceptionClass = ExceptionClass::new(
    "ServoChecksumError",
    "Replies framed correctly but failed their checksum (noise, or two servos with one ID).",
    &[Base::Class(&SERVO_ERROR)],
);

/// `hexapod.ServoStatusError`.
pub static SERVO_STATUS_ERROR: ExceptionClass = ExceptionClass::new(
    "ServoStatusError",
    "The servo refused the instruction: its status packet carried a refusal bit \
     (range, checksum or instruction; Protocol 1.0 status packet).\n\n\
     Attributes: refusals, alarms (tuples of bit names, e.g. ('range',), ('overheating',)).",
    &[Base::Class(&SERVO_ERROR)],
);

/// `hexapod.InternalError`.
pub static INTERNAL_ERROR: ExceptionClass = ExceptionClass::new(
    "InternalError",
    "A bug in hexapod: the native code panicked. The state of the objects involved is \
     unchanged (they are immutable). Please report it with the message.",
    &[Base::RuntimeError],
);

/// Every class, in the order they are added to the module.
pub const CLASSES: &[&ExceptionClass] = &[
    &HEXAPOD_ERROR,
    &IK_ERROR,
    &OUT_OF_REACH_ERROR,
    &JOINT_LIMIT_ERROR,
    &SINGULAR_ERROR,
    &NON_FINITE_ERROR,
    &MODEL_ERROR,
    &TERRAIN_ERROR,
    &DYNAMICS_ERROR,
    &CONTROLLER_ERROR,
    &SCENARIO_ERROR,
    &SIMULATION_ERROR,
    &SWEEP_ERROR,
    &SERVO_ERROR,
    &SERVO_TIMEOUT_ERROR,
    &SERVO_CHECKSUM_ERROR,
    &SERVO_STATUS_ERROR,
    &INTERNAL_ERROR,
];

/// The Python exception of an inverse-kinematics failure for foot target `target` (body
/// frame, m); `index` is the row of a batched call.
pub fn ik_error(py: Python<'_>, e: &IkError, target: &Vector3<f64>, index: Option<usize>) -> PyErr {
    let f = |v: f64| v.into_pyobject(py).map(Bound::into_any);
    let attrs = || -> PyResult<_> {
        let (class, leg, extra) = match *e {
            IkError::OutOfReach {
                leg,
                distance,
                min,
                max,
            } => (
                &OUT_OF_REACH_ERROR,
                leg,
                vec![
                    ("distance", f(distance)?),
                    ("min", f(min)?),
                    ("max", f(max)?),
                ],
            ),
            IkError::JointLimit {
                leg,
                joint,
                value,
                lower,
                upper,
            } => (
                &JOINT_LIMIT_ERROR,
                leg,
                vec![
                    ("joint", joint.name().into_pyobject(py)?.into_any()),
                    ("value", f(value)?),
                    ("lower", f(lower)?),
                    ("upper", f(upper)?),
                ],
            ),
            IkError::Singular { leg, radius } => {
                (&SINGULAR_ERROR, leg, vec![("radius", f(radius)?)])
            }
            IkError::NonFinite { leg } => (&NON_FINITE_ERROR, leg, vec![]),
        };
        let mut attrs = vec![
            ("leg", leg.name().into_pyobject(py)?.into_any()),
            (
                "target",
                (target.x, target.y, target.z).into_pyobject(py)?.into_any(),
            ),
            ("index", index.into_pyobject(py)?),
        ];
        attrs.extend(extra);
        Ok((class, attrs))
    };
    let message = match index {
        Some(i) => format!(
            "{e} (target {i}: [{}, {}, {}])",
            target.x, target.y, target.z
        ),
        None => e.to_string(),
    };
    match attrs() {
        Ok((class, attrs)) => class.error(py, message, &attrs),
        Err(err) => err,
    }
}

/// The Python exception of a rejected robot description; `source` (a file name) prefixes
/// the message when given.
pub fn model_error(py: Python<'_>, e: &ModelError, source: Option<&str>) -> PyErr {
    let message = match source {
        Some(s) => format!("{s}: {e}"),
        None => e.to_string(),
    };
    MODEL_ERROR.error(py, message, &[])
}

/// The Python exception of a rejected terrain parameter.
pub fn terrain_error(py: Python<'_>, e: &TerrainError) -> PyErr {
    let (parameter, value) = match *e {
        TerrainError::NotFinite { name, value }
        | TerrainError::NotPositive { name, value }
        | TerrainError::Block { name, value, .. } => (Some(name), Some(value)),
        TerrainError::RampAngle { value } => (Some("angle"), Some(value)),
        TerrainError::GridShape { .. } | TerrainError::GridSlope { .. } => (Some("heights"), None),
        TerrainError::GridValue { value, .. } => (Some("heights"), Some(value)),
    };
    terrain_error_with(py, e.to_string(), parameter, value, None)
}

/// The Python exception of a heightmap file that could not be loaded.
pub fn heightmap_error(py: Python<'_>, e: &HeightmapError) -> PyErr {
    let (parameter, value) = match e.kind {
        HeightmapErrorKind::Spec { name, value } => (Some(name), Some(value)),
        _ => (None, None),
    };
    terrain_error_with(py, e.to_string(), parameter, value, e.path.as_deref())
}

fn terrain_error_with(
    py: Python<'_>,
    message: String,
    parameter: Option<&str>,
    value: Option<f64>,
    path: Option<&Path>,
) -> PyErr {
    let attrs = || -> PyResult<_> {
        Ok(vec![
            ("parameter", parameter.into_pyobject(py)?.into_any()),
            ("value", value.into_pyobject(py)?.into_any()),
            (
                "path",
                path.map(|p| p.display().to_string())
                    .into_pyobject(py)?
                    .into_any(),
            ),
        ])
    };
    match attrs() {
        Ok(attrs) => TERRAIN_ERROR.error(py, message, &attrs),
        Err(err) => err,
    }
}

/// The Python exception of a failed dynamics evaluation; `kind` and the attributes are the
/// CLI's JSON error (`hexapod dynamics torques`).
pub fn dynamics_error(py: Python<'_>, e: &DynamicsError) -> PyErr {
    let attrs = || -> PyResult<Vec<(&str, Bound<'_, PyAny>)>> {
        let f = |v: f64| v.into_pyobject(py).map(Bound::into_any);
        let s = |v: &str| v.into_pyobject(py).map(Bound::into_any);
        let mut extra = match *e {
            DynamicsError::NonFinite {
                field,
                index,
                value,
            }
            | DynamicsError::InvalidCompliance {
                field,
                index,
                value,
            } => vec![
                ("field", s(field)?),
                ("index", index.into_pyobject(py)?.into_any()),
                ("value", f(value)?),
            ],
            DynamicsError::Overflow { field } => vec![("field", s(field)?)],
            DynamicsError::TooFewStanceLegs { count } => {
                vec![("stance_legs", count.into_pyobject(py)?.into_any())]
            }
            DynamicsError::DegenerateSupport { pivot, tolerance } => {
                vec![("pivot", f(pivot)?), ("tolerance", f(tolerance)?)]
            }
            DynamicsError::SingularLeg { leg, det } => {
                vec![("leg", s(leg.name())?), ("det", f(det)?)]
            }
            DynamicsError::GimbalLock { rot_y } => vec![("rot_y", f(rot_y)?)],
            DynamicsError::MissingInput { field, model } => {
                vec![("field", s(field)?), ("model", s(model)?)]
            }
            _ => vec![],
        };
        extra.insert(0, ("kind", s(e.kind())?));
        Ok(extra)
    };
    match attrs() {
        Ok(attrs) => DYNAMICS_ERROR.error(py, e.to_string(), &attrs),
        Err(err) => err,
    }
}

/// The Python exception of a rejected controller tick or setup.
pub fn controller_error(py: Python<'_>, e: &hexapod_core::ControllerError) -> PyErr {
    CONTROLLER_ERROR.error(py, e.to_string(), &[])
}

/// The Python exception of a rejected scenario: `ScenarioError`, or the `OSError` of an
/// unreadable file.
pub fn scenario_error(py: Python<'_>, e: &ScenarioError) -> PyErr {
    let (path, field, value) = match e {
        ScenarioError::Io { path, source } => return os_error(source, path),
        ScenarioError::Parse { path, message } => (path, parse_error_field(message), None),
        ScenarioError::Invalid {
            path, field, value, ..
        } => (path, Some(field.clone()), Some(value.as_str())),
        ScenarioError::Terrain { path, field, .. } => (path, Some((*field).to_owned()), None),
        ScenarioError::Unknown { arg, .. } => {
            return scenario_error_with(py, e.to_string(), e.kind(), arg, None, None);
        }
    };
    scenario_error_with(
        py,
        e.to_string(),
        e.kind(),
        &path.display().to_string(),
        field.as_deref(),
        value,
    )
}

/// The field a TOML deserialization error names: the key of an unknown or missing field,
/// under the table path of the error's trailing ``in `path` `` line (given when there is no
/// source text to point at, as for a dict).
fn parse_error_field(message: &str) -> Option<String> {
    let quoted = |s: &str, prefix: &str| -> Option<String> {
        let rest = &s[s.find(prefix)? + prefix.len()..];
        Some(rest[..rest.find('`')?].to_owned())
    };
    let table = message
        .lines()
        .last()
        .and_then(|l| l.strip_prefix("in `"))
        .and_then(|l| l.strip_suffix('`'))
        .map(str::to_owned);
    let key = quoted(message, "unknown field `").or_else(|| quoted(message, "missing field `"));
    match (table, key) {
        (Some(t), Some(k)) => Some(format!("{t}.{k}")),
        (t, k) => t.or(k),
    }
}

/// A `ScenarioError` of `kind` built by the bindings (a dict value TOML cannot hold).
pub fn scenario_error_with(
    py: Python<'_>,
    message: String,
    kind: &str,
    path: &str,
    field: Option<&str>,
    value: Option<&str>,
) -> PyErr {
    let attrs = || -> PyResult<Vec<(&str, Bound<'_, PyAny>)>> {
        Ok(vec![
            ("kind", kind.into_pyobject(py)?.into_any()),
            ("field", field.into_pyobject(py)?.into_any()),
            ("value", value.into_pyobject(py)?.into_any()),
            ("path", path.into_pyobject(py)?.into_any()),
        ])
    };
    match attrs() {
        Ok(attrs) => SCENARIO_ERROR.error(py, message, &attrs),
        Err(err) => err,
    }
}

/// The Python exception of a failed simulated run: `SimulationError` with the failing part
/// and the run time.
pub fn simulation_error(py: Python<'_>, message: String, part: &str, time: Option<f64>) -> PyErr {
    let attrs = || -> PyResult<Vec<(&str, Bound<'_, PyAny>)>> {
        Ok(vec![
            ("part", part.into_pyobject(py)?.into_any()),
            ("time", time.into_pyobject(py)?.into_any()),
        ])
    };
    match attrs() {
        Ok(attrs) => SIMULATION_ERROR.error(py, message, &attrs),
        Err(err) => err,
    }
}

/// The failing part and run time of a [`RunError`] (`SimulationError.part` and `.time`).
pub fn run_error_part(e: &RunError) -> (&'static str, Option<f64>) {
    (e.kind(), e.time())
}

/// The Python exception of a failed bus transaction: a `ServoError` subclass naming the
/// servo, or a `ValueError` for a request that cannot be sent (a bad ID, a too long packet,
/// a register value out of range).
pub fn bus_error(py: Python<'_>, e: &BusError) -> PyErr {
    if e.kind() == "invalid_input" {
        return value_error(e.to_string());
    }
    let names = |bits: &ErrorBits| -> Vec<&'static str> { bits.names().collect() };
    type Attrs<'py> = Vec<(&'static str, Bound<'py, PyAny>)>;
    let attrs = || -> PyResult<(&'static ExceptionClass, Attrs<'_>)> {
        let s = |v: &str| v.into_pyobject(py).map(Bound::into_any);
        let (class, mut extra) = match e {
            BusError::Timeout {
                timeout, attempts, ..
            } => (
                &SERVO_TIMEOUT_ERROR,
                vec![
                    (
                        "timeout",
                        timeout.as_secs_f64().into_pyobject(py)?.into_any(),
                    ),
                    ("attempts", attempts.into_pyobject(py)?.into_any()),
                ],
            ),
            BusError::Checksum { .. } => (&SERVO_CHECKSUM_ERROR, vec![]),
            BusError::Status {
                refusals, alarms, ..
            } => (
                &SERVO_STATUS_ERROR,
                vec![
                    ("refusals", PyTuple::new(py, names(refusals))?.into_any()),
                    ("alarms", PyTuple::new(py, names(alarms))?.into_any()),
                ],
            ),
            BusError::WrongId { received, .. } => (
                &SERVO_ERROR,
                vec![("received", received.into_pyobject(py)?.into_any())],
            ),
            BusError::ReplyLength { .. } => (&SERVO_ERROR, vec![]),
            BusError::NoReplyExpected { .. } => (&SERVO_ERROR, vec![]),
            _ => (&SERVO_ERROR, vec![]),
        };
        extra.insert(0, ("kind", s(e.kind())?));
        extra.insert(0, ("id", e.id().into_pyobject(py)?.into_any()));
        Ok((class, extra))
    };
    match attrs() {
        Ok((class, attrs)) => class.error(py, e.to_string(), &attrs),
        Err(err) => err,
    }
}

/// The `OSError` (FileNotFoundError, PermissionError, ...) of a failed file access.
pub fn os_error(e: &std::io::Error, path: &Path) -> PyErr {
    pyo3::exceptions::PyOSError::new_err((
        e.raw_os_error().unwrap_or(0),
        e.to_string(),
        path.display().to_string(),
    ))
}

/// A `ValueError` for a bad argument.
pub fn value_error(message: impl Into<String>) -> PyErr {
    PyValueError::new_err(message.into())
}

/// `hexapod.InternalError` for a bug: `what` went wrong (a panic's message, [`guard`]).
pub fn internal_error(py: Python<'_>, what: &str) -> PyErr {
    INTERNAL_ERROR.error(
        py,
        format!("hexapod internal error (a bug, please report it): {what}"),
        &[],
    )
}

/// Runs `f`, turning a Rust panic into `hexapod.InternalError` (pyo3's own fallback, a
/// `PanicException` that derives from `BaseException`, would escape `except Exception`).
/// Every entry point that computes or builds arrays runs inside it (getters of a single
/// number, which only read a field, do not need to).
pub fn guard<T>(py: Python<'_>, f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|payload| {
        let what = payload
            .downcast_ref::<&str>()
            .map(|s| (*s).to_owned())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "(no message)".to_owned());
        Err(internal_error(py, &what))
    })
}

/// Panics with `message` inside the guard, optionally with the GIL released: the test of
/// [`guard`]. Hidden (leading underscore) and not part of the API.
#[pyfunction]
#[pyo3(signature = (message, *, detached = false))]
fn _debug_panic(py: Python<'_>, message: &str, detached: bool) -> PyResult<()> {
    guard(py, || {
        if detached {
            let message = message.to_owned();
            py.detach(move || panic!("{message}"))
        } else {
            panic!("{message}")
        }
    })
}

/// Adds the exception classes and `_debug_panic` to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    for class in CLASSES {
        m.add(class.name, class.get(m.py())?)?;
    }
    m.add_function(wrap_pyfunction!(_debug_panic, m)?)?;
    Ok(())
}
