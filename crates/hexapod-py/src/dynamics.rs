//! Dynamics as `Robot` methods: the constrained actuator torques of paper eq (53)
//! (Algorithm 1, eqs (46)-(57)) for a body and joint motion and the stance flags, and the
//! "leg touched down now" what-if, with the paper's minimum-norm stance forces or the
//! compliant legs with pinned feet (`stance_forces`). The inputs are those of the CLI's
//! `hexapod dynamics torques` document.

use crate::convert::{PER_LEG_VEC3, read_batch, to_numpy};
use crate::errors::{dynamics_error, guard, value_error};
use crate::robot::Robot;
use hexapod_core::dynamics::{
    ConstrainedTorques, DynamicsData, DynamicsModel, Motion, StanceForces, State,
};
use hexapod_core::servo::ax12::FACTORY_STIFFNESS;
use hexapod_core::{JointAngles, LegId, PerLeg};
use nalgebra::{SVector, Vector3};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict};

/// A vector argument of exactly `N` numbers (`forms` its accepted shapes), unbatched.
fn vector<const N: usize>(
    obj: &Bound<'_, PyAny>,
    name: &str,
    forms: &[&[usize]],
) -> PyResult<SVector<f64, N>> {
    let batch = read_batch(obj, name, forms)?;
    if batch.count.is_some() {
        return Err(value_error(format!(
            "{name}: expected one state, got a batch along a leading axis"
        )));
    }
    Ok(SVector::from(batch.item::<N>(0)))
}

/// The stance flags ip: six booleans (a sequence or a bool array), in leg order.
fn stance(obj: &Bound<'_, PyAny>) -> PyResult<PerLeg<bool>> {
    let items: Vec<Bound<'_, PyAny>> = obj
        .try_iter()
        .map_err(|_| value_error("stance: expected 6 booleans (lf, lm, lr, rf, rm, rr)"))?
        .collect::<PyResult<_>>()?;
    if items.len() != 6 {
        return Err(value_error(format!(
            "stance: expected 6 booleans (lf, lm, lr, rf, rm, rr), got {}",
            items.len()
        )));
    }
    let mut ip = PerLeg([false; 6]);
    for (leg, item) in LegId::ALL.into_iter().zip(&items) {
        // Python bools and numpy.bool_ (whose `__bool__` is exact); not 0/1 or floats.
        let is_bool =
            item.is_instance_of::<PyBool>() || item.get_type().name()?.to_cow()?.as_ref() == "bool";
        if !is_bool {
            return Err(value_error(format!(
                "stance[{}] ({leg}): {} is not a boolean",
                leg.index(),
                item.repr()?
            )));
        }
        ip[leg] = item.is_truthy()?;
    }
    Ok(ip)
}

/// The stance-force model named `name` (`paper`, `compliant`, `deflection`).
fn stance_forces(name: &str) -> PyResult<StanceForces> {
    StanceForces::from_name(name).ok_or_else(|| {
        let names: Vec<String> = StanceForces::ALL
            .iter()
            .map(|m| format!("{:?}", m.name()))
            .collect();
        value_error(format!(
            "stance_forces: unknown model {name:?}, expected one of {}",
            names.join(", ")
        ))
    })
}

/// The compliant model's optional inputs: commanded joint angles ((18,) or (6, 3), rad),
/// touchdown points (a sequence of 6 entries, each (3,) world m or None) and the joint
/// stiffness ((3,), N·m/rad).
struct Pins {
    commanded: Option<PerLeg<JointAngles>>,
    touchdown: PerLeg<Option<Vector3<f64>>>,
    stiffness: Vector3<f64>,
}

impl Pins {
    fn read(
        commanded: Option<&Bound<'_, PyAny>>,
        touchdown: Option<&Bound<'_, PyAny>>,
        stiffness: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Pins> {
        let mut pins = Pins {
            commanded: None,
            touchdown: PerLeg::default(),
            stiffness: Vector3::repeat(FACTORY_STIFFNESS),
        };
        if let Some(c) = commanded {
            let q = vector::<18>(c, "commanded", PER_LEG_VEC3)?;
            pins.commanded = Some(PerLeg::from_fn(|leg| {
                let i = 3 * leg.index();
                JointAngles::new(q[i], q[i + 1], q[i + 2])
            }));
        }
        if let Some(t) = touchdown {
            let items: Vec<Bound<'_, PyAny>> = t
                .try_iter()
                .map_err(|_| value_error("touchdown: expected 6 points (3,) or None"))?
                .collect::<PyResult<_>>()?;
            if items.len() != 6 {
                return Err(value_error(format!(
                    "touchdown: expected 6 points (3,) or None, got {}",
                    items.len()
                )));
            }
            for (leg, item) in LegId::ALL.into_iter().zip(&items) {
                if !item.is_none() {
                    let name = format!("touchdown[{}]", leg.index());
                    pins.touchdown[leg] = Some(vector::<3>(item, &name, &[&[3]])?);
                }
            }
        }
        if let Some(k) = stiffness {
            pins.stiffness = vector::<3>(k, "stiffness", &[&[3]])?;
        }
        Ok(pins)
    }
}

/// The state of (56)-(57) from the six arguments.
fn state(
    body_q: &Bound<'_, PyAny>,
    body_qd: &Bound<'_, PyAny>,
    body_qdd: &Bound<'_, PyAny>,
    q: &Bound<'_, PyAny>,
    qd: &Bound<'_, PyAny>,
    qdd: &Bound<'_, PyAny>,
) -> PyResult<State> {
    let six: &[&[usize]] = &[&[6]];
    Ok(State {
        body: Motion {
            q: vector::<6>(body_q, "body_q", six)?,
            qd: vector::<6>(body_qd, "body_qd", six)?,
            qdd: vector::<6>(body_qdd, "body_qdd", six)?,
        },
        joints: Motion {
            q: vector::<18>(q, "q", PER_LEG_VEC3)?,
            qd: vector::<18>(qd, "qd", PER_LEG_VEC3)?,
            qdd: vector::<18>(qdd, "qdd", PER_LEG_VEC3)?,
        },
    })
}

/// The result dict: `tau` (18,), `tau_a` (18,), `tau_b` (6,), `contact_forces` (6, 3).
fn result<'py>(
    py: Python<'py>,
    data: &DynamicsData,
    out: &ConstrainedTorques,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item(
        "tau",
        to_numpy(py, out.tau.as_slice().to_vec(), None, &[18])?,
    )?;
    d.set_item(
        "tau_a",
        to_numpy(py, data.tau_a().as_slice().to_vec(), None, &[18])?,
    )?;
    d.set_item(
        "tau_b",
        to_numpy(py, data.tau_b().as_slice().to_vec(), None, &[6])?,
    )?;
    let forces = out
        .contact_forces
        .0
        .iter()
        .flat_map(|f| [f.x, f.y, f.z])
        .collect();
    d.set_item("contact_forces", to_numpy(py, forces, Some(6), &[3])?)?;
    Ok(d)
}

impl Robot {
    /// Evaluates (56)-(57) for the state, then the stance-force model `forces` for the stance
    /// set `ip`, or its touchdown hypothesis for the leg `touched`.
    #[allow(clippy::too_many_arguments)]
    fn dynamics<'py>(
        &self,
        py: Python<'py>,
        body_q: &Bound<'py, PyAny>,
        body_qd: &Bound<'py, PyAny>,
        body_qdd: &Bound<'py, PyAny>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: &Bound<'py, PyAny>,
        forces: StanceForces,
        pins: &Pins,
        ip: &PerLeg<bool>,
        touched: Option<LegId>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let state = state(body_q, body_qd, body_qdd, q, qd, qdd)?;
        let model = DynamicsModel::new(&self.model);
        let mut data = DynamicsData::new(&model);
        data.update(&model, &state)
            .map_err(|e| dynamics_error(py, &e))?;
        let compliance = data.pinned_compliance(
            &model,
            pins.stiffness,
            pins.commanded.as_ref(),
            &pins.touchdown,
        );
        let out = match touched {
            Some(leg) => data.stance_touchdown(ip, leg, forces, &compliance),
            None => data.stance_torques(ip, forces, &compliance),
        }
        .map_err(|e| dynamics_error(py, &e))?;
        result(py, &data, &out)
    }
}

#[pymethods]
impl Robot {
    /// The actuator torques of eq (53) for the body motion `body_q`, `body_qd`, `body_qdd`
    /// (6,) each (X_b = [x, y, z, rot_x, rot_y, rot_z] in m and rad, R = Rz·Ry·Rx, and their
    /// plain time derivatives), the joint motion `q`, `qd`, `qdd` ((18,) or (6, 3); rad,
    /// rad/s, rad/s²) and the stance flags `stance` (6 booleans, leg order).
    ///
    /// `stance_forces` picks the model of the statically indeterminate stance forces:
    /// "paper" (eq 53's minimum norm, the default) or "compliant" (every servo a spring of
    /// `stiffness` (3,) N·m/rad, default the AX-12A's 9.17; each stance foot pinned at its
    /// `touchdown` point (6 entries, (3,) world m or None) and deflected from where its
    /// `commanded` joint angles ((18,) or (6, 3), rad) would put it; the forces of least
    /// compliance energy that carry the body). Without pins or commands the springs only
    /// share the load. "deflection": every joint's torque by the AX-12A's own torque law
    /// (factory compliance margin, slope and punch on the motor's speed–torque line) at its
    /// `commanded` goal (required) and its measured angle `q` and speed `qd`; the contact
    /// forces are those the stance legs' torques show. With `touchdown` (the method), the
    /// touched leg carries what the other legs leave of the body's load.
    ///
    /// Returns a dict: "tau" (18,) the constrained torques (N·m), "tau_a" (18,) and "tau_b"
    /// (6,) of (56)-(57), "contact_forces" (6, 3) the model's ground force on each stance
    /// foot (N, world axes; zero for swing legs). No stance leg: tau = tau_a.
    ///
    /// Raises DynamicsError for one or two stance legs, collinear stance feet, a singular
    /// leg or Euler-rate map, a non-positive stiffness; ValueError for bad shapes,
    /// non-finite values or an unknown model.
    #[allow(clippy::too_many_arguments)]
    #[pyo3(signature = (body_q, body_qd, body_qdd, q, qd, qdd, stance, *, stance_forces = "paper", commanded = None, touchdown = None, stiffness = None))]
    fn torques<'py>(
        &self,
        py: Python<'py>,
        body_q: &Bound<'py, PyAny>,
        body_qd: &Bound<'py, PyAny>,
        body_qdd: &Bound<'py, PyAny>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: &Bound<'py, PyAny>,
        stance: &Bound<'py, PyAny>,
        stance_forces: &str,
        commanded: Option<&Bound<'py, PyAny>>,
        touchdown: Option<&Bound<'py, PyAny>>,
        stiffness: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        guard(py, || {
            let ip = self::stance(stance)?;
            let forces = self::stance_forces(stance_forces)?;
            let pins = Pins::read(commanded, touchdown, stiffness)?;
            self.dynamics(
                py, body_q, body_qd, body_qdd, q, qd, qdd, forces, &pins, &ip, None,
            )
        })
    }

    /// Algorithm 1, lines 5-7: the torques of eq (53) if `leg` (a name or index) touched
    /// down now, i.e. with its stance flag set on top of `stance` ("paper", "compliant");
    /// with "deflection", the leg carries what the other legs' servo torques leave
    /// of the body's load. Arguments, result and errors as `torques`.
    #[allow(clippy::too_many_arguments)]
    #[pyo3(signature = (body_q, body_qd, body_qdd, q, qd, qdd, stance, leg, *, stance_forces = "paper", commanded = None, touchdown = None, stiffness = None))]
    fn touchdown<'py>(
        &self,
        py: Python<'py>,
        body_q: &Bound<'py, PyAny>,
        body_qd: &Bound<'py, PyAny>,
        body_qdd: &Bound<'py, PyAny>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: &Bound<'py, PyAny>,
        stance: &Bound<'py, PyAny>,
        #[pyo3(from_py_with = crate::convert::leg)] leg: LegId,
        stance_forces: &str,
        commanded: Option<&Bound<'py, PyAny>>,
        touchdown: Option<&Bound<'py, PyAny>>,
        stiffness: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        guard(py, || {
            let ip = self::stance(stance)?;
            let forces = self::stance_forces(stance_forces)?;
            let pins = Pins::read(commanded, touchdown, stiffness)?;
            self.dynamics(
                py,
                body_q,
                body_qd,
                body_qdd,
                q,
                qd,
                qdd,
                forces,
                &pins,
                &ip,
                Some(leg),
            )
        })
    }
}
