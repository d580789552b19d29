//! `hexapod.Robot`: the immutable robot model (geometry, limits, inertia, neutral stance).
//!
//! The kinematics methods live in `kinematics.rs` (another `#[pymethods]` block); every
//! area that computes with a robot adds its methods the same way.

use crate::convert::{self, to_numpy};
use crate::errors::{self, guard};
use hexapod_core::{HexapodModel, Joint, LegId, Stance, UrdfLimits};
use numpy::PyArrayDyn;
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use std::path::PathBuf;

/// The robot: six legs, the body inertia and the neutral stance (SI units, body frame x
/// forward, y left, z up; legs LF, LM, LR, RF, RM, RR; joints coxa, femur, tibia).
#[pyclass(frozen, eq, module = "hexapod", name = "Robot")]
#[derive(Clone, Debug, PartialEq)]
pub struct Robot {
    /// The core model.
    pub model: HexapodModel,
}

/// A `(6, 3)` array with entry `[leg, joint]` equal to `f(leg, joint)`.
fn per_joint<'py>(
    py: Python<'py>,
    f: impl Fn(LegId, Joint) -> f64,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    convert::per_leg(py, |leg| Joint::ALL.map(|j| f(leg, j)))
}

#[pymethods]
impl Robot {
    /// The PhantomX AX Metal Hexapod Mark II (the model of `robots/phantomx_mk2.urdf`).
    #[new]
    fn new() -> Self {
        Robot {
            model: HexapodModel::phantomx(),
        }
    }

    /// Reads, parses and validates the URDF file at `path`. `max_bytes` (default 16 MiB) and
    /// `max_depth` (element nesting, default 64) bound what is read and parsed
    /// (`UrdfLimits`).
    ///
    /// Raises OSError (FileNotFoundError, ...) if the file cannot be read or is larger than
    /// `max_bytes`, ModelError if the description is not a valid hexapod or nests deeper
    /// than `max_depth`.
    #[staticmethod]
    #[pyo3(signature = (path, *, max_bytes = None, max_depth = None))]
    fn from_urdf(
        py: Python<'_>,
        path: PathBuf,
        max_bytes: Option<usize>,
        max_depth: Option<usize>,
    ) -> PyResult<Robot> {
        let limits = urdf_limits(max_bytes, max_depth);
        guard(py, || {
            let shown = path.display().to_string();
            let text = hexapod_core::input_file::read_text_limited(&path, limits.max_bytes as u64)
                .map_err(|e| {
                    pyo3::exceptions::PyOSError::new_err((
                        e.raw_os_error().unwrap_or(0),
                        e.to_string(),
                        shown.clone(),
                    ))
                })?;
            HexapodModel::from_urdf_str_with(&text, &limits)
                .map(|model| Robot { model })
                .map_err(|e| errors::model_error(py, &e, Some(&shown)))
        })
    }

    /// Parses and validates a URDF document, within `max_bytes` and `max_depth` as
    /// `from_urdf`. Raises ModelError if it is not a valid hexapod or exceeds a limit.
    #[staticmethod]
    #[pyo3(signature = (text, *, max_bytes = None, max_depth = None))]
    fn from_urdf_string(
        py: Python<'_>,
        text: &str,
        max_bytes: Option<usize>,
        max_depth: Option<usize>,
    ) -> PyResult<Robot> {
        let limits = urdf_limits(max_bytes, max_depth);
        guard(py, || {
            HexapodModel::from_urdf_str_with(text, &limits)
                .map(|model| Robot { model })
                .map_err(|e| errors::model_error(py, &e, None))
        })
    }

    /// The same robot with another neutral stance: `foot_radius` (m, coxa axis to foot,
    /// along the mount direction) and `body_height` (m, coxa plane above the ground, eq (1));
    /// an omitted value is kept. Raises ModelError if the stance is not reachable.
    #[pyo3(signature = (*, foot_radius = None, body_height = None))]
    fn with_stance(
        &self,
        py: Python<'_>,
        foot_radius: Option<f64>,
        body_height: Option<f64>,
    ) -> PyResult<Robot> {
        guard(py, || {
            let old = self.model.stance();
            let stance = Stance {
                foot_radius: foot_radius.unwrap_or(old.foot_radius),
                body_height: body_height.unwrap_or(old.body_height),
            };
            self.model
                .with_stance(stance)
                .map(|model| Robot { model })
                .map_err(|e| errors::model_error(py, &e, None))
        })
    }

    /// Leg names in index order: ("lf", "lm", "lr", "rf", "rm", "rr").
    #[getter]
    fn legs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        PyTuple::new(py, LegId::ALL.map(LegId::name))
    }

    /// Coxa joint positions (the shoulders of §II-B) in the body frame, shape (6, 3), m.
    #[getter]
    fn shoulders<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        guard(py, || {
            convert::per_leg(py, |leg| self.model.shoulders()[leg].into())
        })
    }

    /// Mount angles ε of the coxas about body z from the forward axis, shape (6,), rad.
    #[getter]
    fn mount_angles<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        guard(py, || {
            let data = LegId::ALL.map(|l| self.model.leg(l).epsilon).to_vec();
            to_numpy(py, data, Some(6), &[])
        })
    }

    /// Link lengths (l_c, l_f, l_t) of each leg: coxa, femur, tibia, shape (6, 3), m.
    #[getter]
    fn link_lengths<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        guard(py, || {
            convert::per_leg(py, |leg| {
                let l = self.model.leg(leg);
                [l.coxa_length, l.femur_length, l.tibia_length]
            })
        })
    }

    /// Reach of each leg from its femur joint: columns (|l_f − l_t|, l_f + l_t), shape
    /// (6, 2), m.
    #[getter]
    fn reach<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        guard(py, || {
            convert::per_leg(py, |leg| {
                let l = self.model.leg(leg);
                [l.min_reach(), l.max_reach()]
            })
        })
    }

    /// Lower joint limits, shape (6, 3) (legs × coxa, femur, tibia), rad.
    #[getter]
    fn lower_limits<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        guard(py, || {
            per_joint(py, |l, j| self.model.leg(l).limit(j).lower)
        })
    }

    /// Upper joint limits, shape (6, 3), rad.
    #[getter]
    fn upper_limits<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        guard(py, || {
            per_joint(py, |l, j| self.model.leg(l).limit(j).upper)
        })
    }

    /// Joint speed limits, shape (6, 3), rad/s.
    #[getter]
    fn velocity_limits<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        guard(py, || {
            per_joint(py, |l, j| self.model.leg(l).limit(j).velocity)
        })
    }

    /// Joint torque limits, shape (6, 3), N·m.
    #[getter]
    fn effort_limits<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        guard(py, || {
            per_joint(py, |l, j| self.model.leg(l).limit(j).effort)
        })
    }

    /// Mass of the body (`base_link`), kg.
    #[getter]
    fn body_mass(&self) -> f64 {
        self.model.body().mass
    }

    /// Centre of mass of the body in the body frame, shape (3,), m.
    #[getter]
    fn body_com<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        guard(py, || {
            let c = self.model.body().com;
            to_numpy(py, vec![c.x, c.y, c.z], None, &[3])
        })
    }

    /// Inertia tensor of the body about its centre of mass, body axes, shape (3, 3), kg·m².
    #[getter]
    fn body_inertia<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        guard(py, || {
            to_numpy(
                py,
                convert::matrix_rows(&self.model.body().inertia).to_vec(),
                None,
                &[3, 3],
            )
        })
    }

    /// Masses of the coxa, femur and tibia links, shape (6, 3), kg.
    #[getter]
    fn link_masses<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        guard(py, || {
            per_joint(py, |l, j| self.model.leg(l).links[j.index()].mass)
        })
    }

    /// Centres of mass of the links, each in its own joint frame (38)-(40), shape (6, 3, 3)
    /// (leg, link, xyz), m.
    #[getter]
    fn link_coms<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        guard(py, || {
            let data = LegId::ALL
                .into_iter()
                .flat_map(|l| self.model.leg(l).links)
                .flat_map(|i| [i.com.x, i.com.y, i.com.z])
                .collect();
            to_numpy(py, data, Some(6), &[3, 3])
        })
    }

    /// Inertia tensors of the links about their centres of mass, joint-frame axes, shape
    /// (6, 3, 3, 3) (leg, link, row, column), kg·m².
    #[getter]
    fn link_inertias<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        guard(py, || {
            let data = LegId::ALL
                .into_iter()
                .flat_map(|l| self.model.leg(l).links)
                .flat_map(|i| convert::matrix_rows(&i.inertia))
                .collect();
            to_numpy(py, data, Some(6), &[3, 3, 3])
        })
    }

    /// Total mass: body and all 18 links, kg.
    #[getter]
    fn total_mass(&self) -> f64 {
        self.model.total_mass()
    }

    /// Neutral stance: horizontal distance from each coxa axis to its foot, m.
    #[getter]
    fn foot_radius(&self) -> f64 {
        self.model.stance().foot_radius
    }

    /// Neutral stance: body height SP_z of the coxa plane above the ground (eq (1)), m.
    #[getter]
    fn body_height(&self) -> f64 {
        self.model.stance().body_height
    }

    /// Neutral foot positions (x_neu, y_neu, z_neu of eq (16)) in the body frame, shape
    /// (6, 3), m.
    fn neutral_feet<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        guard(py, || {
            convert::per_leg(py, |leg| self.model.neutral_foot(leg).into())
        })
    }

    /// Joint angles of the neutral stance, shape (6, 3) (legs × coxa, femur, tibia), rad.
    fn neutral_joints<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        guard(py, || {
            let q = self.model.neutral_joints();
            convert::per_leg(py, |leg| q[leg].to_array())
        })
    }

    fn __repr__(&self) -> String {
        format!(
            "Robot(total_mass={:.4} kg, foot_radius={} m, body_height={} m)",
            self.model.total_mass(),
            self.model.stance().foot_radius,
            self.model.stance().body_height
        )
    }
}

/// Adds `Robot`, `LEGS` and `JOINTS` to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Robot>()?;
    m.add("LEGS", PyTuple::new(m.py(), LegId::ALL.map(LegId::name))?)?;
    m.add("JOINTS", PyTuple::new(m.py(), Joint::ALL.map(Joint::name))?)?;
    Ok(())
}

/// The URDF limits with the given overrides (`None`: the default).
fn urdf_limits(max_bytes: Option<usize>, max_depth: Option<usize>) -> UrdfLimits {
    let d = UrdfLimits::default();
    UrdfLimits {
        max_bytes: max_bytes.unwrap_or(d.max_bytes),
        max_depth: max_depth.unwrap_or(d.max_depth),
    }
}
