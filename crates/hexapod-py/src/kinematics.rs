//! Leg kinematics on `Robot`: FK (38)-(40), IK (2)-(7), foot Jacobians and joint frames,
//! vectorised over a leading batch axis. Batched work runs with the GIL released.

use crate::convert::{self, Batch, OnError, PER_LEG_VEC3, VEC3, read_batch, to_numpy};
use crate::errors::{self, guard};
use crate::robot::Robot;
use hexapod_core::{IkError, Isometry3, JointAngles, LegId, Vector3};
use numpy::PyArrayDyn;
use pyo3::prelude::*;

/// A 4×4 homogeneous transform as 16 numbers, row-major.
fn homogeneous(t: &Isometry3<f64>) -> [f64; 16] {
    let m = t.to_homogeneous();
    std::array::from_fn(|k| m[(k / 4, k % 4)])
}

/// `f` of every joint triple of `joints` ((3,) or (N, 3), finite), computed with the GIL
/// released; the result has the item shape `shape` (O numbers), with the batch axis if any.
fn map_joints<'py, const O: usize>(
    py: Python<'py>,
    joints: &Bound<'py, PyAny>,
    shape: &[usize],
    f: impl Fn(&JointAngles) -> [f64; O] + Sync,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let q = read_batch(joints, "joints", VEC3)?;
    q.require_finite("joints")?;
    let out: Vec<f64> = py.detach(|| {
        q.items::<3>()
            .flat_map(|j| f(&JointAngles::from_array(j)))
            .collect()
    });
    to_numpy(py, out, q.count, shape)
}

/// Solves the feet of every item of `feet` (`legs.len()` feet per item, the k-th for leg
/// `legs[k]`), three angles per foot. A failure is returned as (item, foot, error) under
/// [`OnError::Raise`], and fills that foot's angles with NaN under [`OnError::Nan`].
fn solve_all(
    robot: &Robot,
    feet: &Batch,
    legs: &[LegId],
    policy: OnError,
) -> Result<Vec<f64>, (usize, usize, IkError)> {
    let mut out = Vec::with_capacity(3 * legs.len() * feet.count.unwrap_or(1));
    for (i, item) in feet.rows().enumerate() {
        for (k, &leg) in legs.iter().enumerate() {
            let target = Vector3::new(item[3 * k], item[3 * k + 1], item[3 * k + 2]);
            match robot.model.leg_ik(leg, &target) {
                Ok(q) => out.extend(q.to_array()),
                Err(e) if policy == OnError::Raise => return Err((i, k, e)),
                Err(_) => out.extend([f64::NAN; 3]),
            }
        }
    }
    Ok(out)
}

#[pymethods]
impl Robot {
    /// Foot position of `leg` in the body frame (m) for joint angles (θ, φ, ψ) (rad), eqs
    /// (38)-(40). `joints` has shape (3,) or (N, 3); the result has the same shape.
    /// Raises ValueError for another shape or a non-finite angle.
    fn leg_fk<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = convert::leg)] leg: LegId,
        joints: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        guard(py, || {
            map_joints(py, joints, &[3], |q| self.model.leg_fk(leg, q).into())
        })
    }

    /// Joint angles (θ, φ, ψ) (rad) that put the foot of `leg` at `foot` (body frame, m),
    /// eqs (2)-(7), knee-up branch, within the joint limits. `foot` has shape (3,) or (N, 3);
    /// the result has the same shape.
    ///
    /// A target without a solution raises the matching IkError subclass (the first failing
    /// row of a batch, with its `index`), or with `errors="nan"` gives NaN angles in its row.
    #[pyo3(signature = (leg, foot, *, errors = "raise"))]
    fn leg_ik<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = convert::leg)] leg: LegId,
        foot: &Bound<'py, PyAny>,
        errors: &str,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        guard(py, || {
            let policy = OnError::parse(errors)?;
            let p = read_batch(foot, "foot", VEC3)?;
            let out = py
                .detach(|| solve_all(self, &p, &[leg], policy))
                .map_err(|(i, _, e)| {
                    errors::ik_error(py, &e, &Vector3::from(p.item::<3>(i)), p.user_index(i))
                })?;
            to_numpy(py, out, p.count, &[3])
        })
    }

    /// Body-frame foot Jacobian ∂p_foot/∂(θ, φ, ψ) of `leg` (m/rad). `joints` has shape (3,)
    /// or (N, 3); the result has shape (3, 3) or (N, 3, 3), rows x, y, z.
    fn leg_jacobian<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = convert::leg)] leg: LegId,
        joints: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        guard(py, || {
            map_joints(py, joints, &[3, 3], |q| {
                convert::matrix_rows(&self.model.leg_jacobian(leg, q))
            })
        })
    }

    /// Body-frame poses of the coxa, femur and tibia joint frames of `leg`, eqs (38)-(40),
    /// as 4×4 homogeneous transforms (m). `joints` has shape (3,) or (N, 3); the result has
    /// shape (3, 4, 4) or (N, 3, 4, 4). The foot is `leg_fk`.
    fn leg_frames<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = convert::leg)] leg: LegId,
        joints: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        guard(py, || {
            map_joints(py, joints, &[3, 4, 4], |q| {
                let f = self.model.leg_frames(leg, q);
                let m = [f.coxa, f.femur, f.tibia].map(|t| homogeneous(&t));
                std::array::from_fn::<f64, 48, _>(|k| m[k / 16][k % 16])
            })
        })
    }

    /// Forward kinematics of all 18 joints: the six feet in the body frame (m). `joints` has
    /// shape (6, 3) or (18,) (leg-major), or either with a leading batch axis N; the result
    /// has shape (6, 3) or (N, 6, 3).
    fn fk<'py>(
        &self,
        py: Python<'py>,
        joints: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        guard(py, || {
            let q = read_batch(joints, "joints", PER_LEG_VEC3)?;
            q.require_finite("joints")?;
            let out: Vec<f64> = py.detach(|| {
                q.items::<18>()
                    .flat_map(|item| {
                        let feet = self.model.fk(&hexapod_core::PerLeg::from_array(&item));
                        feet.0.into_iter().flat_map(<[f64; 3]>::from)
                    })
                    .collect()
            });
            to_numpy(py, out, q.count, &[6, 3])
        })
    }

    /// Inverse kinematics of all six feet (body frame, m) into joint angles (rad). `feet`
    /// has shape (6, 3) or (18,), or either with a leading batch axis N; the result has
    /// shape (6, 3) or (N, 6, 3) (legs × coxa, femur, tibia). Failures as in `leg_ik`
    /// (the first in row order, then leg order).
    #[pyo3(signature = (feet, *, errors = "raise"))]
    fn ik<'py>(
        &self,
        py: Python<'py>,
        feet: &Bound<'py, PyAny>,
        errors: &str,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        guard(py, || {
            let policy = OnError::parse(errors)?;
            let p = read_batch(feet, "feet", PER_LEG_VEC3)?;
            let out = py
                .detach(|| solve_all(self, &p, &LegId::ALL, policy))
                .map_err(|(i, k, e)| {
                    let target = convert::per_leg_vectors(&p.item::<18>(i)).0[k];
                    errors::ik_error(py, &e, &target, p.user_index(i))
                })?;
            to_numpy(py, out, p.count, &[6, 3])
        })
    }
}
