//! Python bindings of hexapod: the extension module `hexapod._hexapod` of the `hexapod` wheel
//! (built by maturin, see `pyproject.toml`; the Python package is in `python/hexapod/`).
//!
//! One file per area, each adding its classes, methods and functions:
//! - `errors`: the exception hierarchy, the mapping of core errors, the panic guard;
//! - `convert`: numpy arrays and leg names in, numpy arrays out;
//! - `robot`: `Robot`, the immutable model;
//! - `kinematics`: leg FK/IK, Jacobians and frames as `Robot` methods;
//! - `controller`: `Controller`, the kinematic controller tick by tick;
//! - `dynamics`: constrained torques (eq (53)) and touchdown as `Robot` methods;
//! - `terrain`: `Terrain` and its types (h(x, y), gradient, normal, heightmaps);
//! - `terrain_fit`: `TerrainFit` and `FitReport` (Q_ter, eqs (19)-(34));
//! - `simulation`: `Simulation`, `SimState`, `Metrics` (scenario runs in the simulator);
//! - `sweep`: `SweepPlan` and `sweep_run`, the pieces of `hexapod.sweep` (local or Ray);
//! - `dxl`: the Dynamixel `Bus` and the AX-12A `Emulator` (`hexapod.dxl`).
//!
//! Entry points run inside `errors::guard`, so a Rust panic reaches Python as
//! `hexapod.InternalError`; batched computations release the GIL.

mod controller;
mod convert;
mod dxl;
mod dynamics;
mod errors;
mod kinematics;
mod robot;
mod simulation;
mod sweep;
mod terrain;
mod terrain_fit;

use pyo3::prelude::*;

/// The native module `hexapod._hexapod`.
#[pymodule]
fn _hexapod(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    errors::register(m)?;
    robot::register(m)?;
    terrain::register(m)?;
    terrain_fit::register(m)?;
    controller::register(m)?;
    simulation::register(m)?;
    sweep::register(m)?;
    dxl::register(m)?;
    Ok(())
}
