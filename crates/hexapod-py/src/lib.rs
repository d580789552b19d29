//! Python bindings of hexapod (the `hexapod._native` extension module).
//!
//! Thin for now: it exposes the version and the PhantomX leg kinematics; the wheel, numpy
//! API and stubs grow with the Python issue.

use hexapod_core::{HexapodModel, JointAngles, LegId, Vector3};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

fn leg_from_name(name: &str) -> PyResult<LegId> {
    name.parse::<LegId>()
        .map_err(|e| PyValueError::new_err(format!("leg `{name}`: {e}")))
}

/// Foot position (m, body frame) of leg `leg` of the PhantomX for joints (θ, φ, ψ) in rad.
#[pyfunction]
fn leg_fk(leg: &str, joints: [f64; 3]) -> PyResult<[f64; 3]> {
    let id = leg_from_name(leg)?;
    let p = HexapodModel::phantomx().leg_fk(id, &JointAngles::from_array(joints));
    Ok([p.x, p.y, p.z])
}

/// Joint angles (θ, φ, ψ) in rad that put foot `leg` of the PhantomX at `foot` (m, body frame).
#[pyfunction]
fn leg_ik(leg: &str, foot: [f64; 3]) -> PyResult<[f64; 3]> {
    let id = leg_from_name(leg)?;
    HexapodModel::phantomx()
        .leg_ik(id, &Vector3::from(foot))
        .map(JointAngles::to_array)
        .map_err(|e| PyValueError::new_err(e.to_string()))
}

/// The native module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(leg_fk, m)?)?;
    m.add_function(wrap_pyfunction!(leg_ik, m)?)?;
    Ok(())
}
