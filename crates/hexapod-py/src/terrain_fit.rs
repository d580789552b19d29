//! `hexapod.TerrainFit` and `hexapod.FitReport`: the body reorientation Q_ter over the
//! terrain (paper §II-B, eqs (19)-(34); the fast Levenberg-Marquardt solver or the paper's
//! steepest descent).

use crate::convert::{from_toml, serde_name, to_numpy, toml_value};
use crate::errors::{guard, value_error};
use crate::robot::Robot;
use crate::terrain::Terrain;
use hexapod_core::HexapodModel;
use hexapod_core::terrain_fit::{
    FitConfig, FitMode, FitReport as CoreReport, Solver, TerrainFit as CoreFit, TerrainPose, TrPose,
};
use numpy::PyArrayDyn;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The mode named `name` (its serde spelling: "full", "height_only" or "off").
pub(crate) fn parse_mode(name: &str) -> PyResult<FitMode> {
    from_toml(toml::Value::String(name.to_owned()), "mode")
}

/// The solver named `name` ("fast" or "paper") with the parameters of `params` (the fields
/// of its serde parameter type) overriding its defaults.
fn parse_solver(name: &str, params: Option<&Bound<'_, PyDict>>) -> PyResult<Solver> {
    let tagged = |params| toml::Value::Table(toml::Table::from_iter([(name.to_owned(), params)]));
    let defaults: Solver = from_toml(tagged(toml::Value::Table(toml::Table::new())), "solver")?;
    match params {
        Some(p) => from_toml(tagged(toml_value(p, "params")?), "params"),
        None => Ok(defaults),
    }
}

/// The 4×4 homogeneous matrix of Q_ter (eq 19) for `pose`, row-major.
fn q_ter_rows(pose: &TerrainPose) -> Vec<f64> {
    let m = pose.q_ter().to_homogeneous();
    (0..16).map(|k| m[(k / 4, k % 4)]).collect()
}

/// The gait pose T_tr (eqs 9-12) from its four numbers, checked finite.
fn tr_pose(x: f64, y: f64, yaw: f64, height: f64) -> PyResult<TrPose> {
    for (name, v) in [("x", x), ("y", y), ("yaw", yaw), ("height", height)] {
        if !v.is_finite() {
            return Err(value_error(format!("{name} = {v} is not finite")));
        }
    }
    Ok(TrPose { x, y, yaw, height })
}

/// The result of one `TerrainFit.solve`: the Q_ter to use and how the solve went.
#[pyclass(frozen, module = "hexapod", name = "FitReport")]
#[derive(Clone, Debug)]
pub struct FitReport {
    /// The core report (the controller takes its Q_ter).
    pub(crate) report: CoreReport,
}

#[pymethods]
impl FitReport {
    /// δz_ter of the pose to use (m), eq (20).
    #[getter]
    fn dz(&self) -> f64 {
        self.report.pose.dz
    }
    /// α_ter of the pose to use (rad, about body y; positive turns the nose down), eq (21).
    #[getter]
    fn alpha(&self) -> f64 {
        self.report.pose.alpha
    }
    /// β_ter of the pose to use (rad, about body x; positive lowers the right side), eq (22).
    #[getter]
    fn beta(&self) -> f64 {
        self.report.pose.beta
    }
    /// (δz, α, β) of the pose to use: the solver's if it converged, else the last good one.
    #[getter]
    fn pose(&self) -> (f64, f64, f64) {
        let p = self.report.pose;
        (p.dz, p.alpha, p.beta)
    }
    /// (δz, α, β) the solver ended at (equal to `pose` when converged).
    #[getter]
    fn solved(&self) -> (f64, f64, f64) {
        let p = self.report.solved;
        (p.dz, p.alpha, p.beta)
    }
    /// Q_ter = D_ter·RotY_ter·RotX_ter of `pose` as a 4×4 homogeneous matrix, eq (19).
    #[getter]
    fn q_ter<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        to_numpy(py, q_ter_rows(&self.report.pose), None, &[4, 4])
    }
    /// Tilt of the body z axis from the vertical, acos(cos α·cos β) (rad).
    #[getter]
    fn tilt(&self) -> f64 {
        self.report.pose.tilt()
    }
    /// Iterations taken.
    #[getter]
    fn iterations(&self) -> u32 {
        self.report.iterations
    }
    /// Cost f of eq (24) at `solved` (m²).
    #[getter]
    fn cost(&self) -> f64 {
        self.report.cost
    }
    /// Cost f at the pose the solve started from (m²).
    #[getter]
    fn start_cost(&self) -> f64 {
        self.report.start_cost
    }
    /// "converged", "max_iterations", "non_finite" or "cost_increased".
    #[getter]
    fn status(&self) -> String {
        serde_name(&self.report.status)
    }
    /// Whether the solver's pose was accepted (`status == "converged"`).
    #[getter]
    fn converged(&self) -> bool {
        self.report.converged()
    }

    fn __repr__(&self) -> String {
        let p = self.report.pose;
        format!(
            "FitReport(dz={}, alpha={}, beta={}, iterations={}, cost={}, status={:?})",
            p.dz,
            p.alpha,
            p.beta,
            self.report.iterations,
            self.report.cost,
            self.status()
        )
    }
}

/// The terrain fit of a robot: finds Q_ter (δz, α, β) putting the shoulders at their
/// neutral clearance above the terrain, warm-started from the previous solve (so call
/// `solve` once per control tick along a path; `reset` after a jump).
///
/// `mode`: "full" (δz, α, β; eq (19)), "height_only" (δz; eq (58)) or "off" (identity).
/// `solver`: "fast" (Levenberg-Marquardt with the terrain gradient) or "paper" (the paper's
/// steepest descent, eqs (26)-(34)); `params` overrides the solver's parameters by name.
#[pyclass(module = "hexapod", name = "TerrainFit")]
#[derive(Clone, Debug)]
pub struct TerrainFit {
    fit: CoreFit,
}

impl TerrainFit {
    /// Its mode and solver, for a controller that runs the fit itself.
    pub(crate) fn config(&self) -> FitConfig {
        FitConfig {
            mode: self.fit.mode(),
            solver: *self.fit.solver(),
        }
    }
}

#[pymethods]
impl TerrainFit {
    #[new]
    #[pyo3(signature = (robot = None, *, mode = "full", solver = "fast", params = None))]
    fn new(
        py: Python<'_>,
        robot: Option<PyRef<'_, Robot>>,
        mode: &str,
        solver: &str,
        params: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        guard(py, || {
            let mode = parse_mode(mode)?;
            let solver = parse_solver(solver, params)?;
            let fit = match robot {
                Some(r) => CoreFit::for_model(&r.model, mode, solver),
                None => CoreFit::for_model(&HexapodModel::phantomx(), mode, solver),
            }
            .map_err(|e| value_error(e.to_string()))?;
            Ok(TerrainFit { fit })
        })
    }

    /// Fits Q_ter over `terrain` at the gait pose T_tr = (x, y, yaw, height) (m, m, rad, m;
    /// `height` is the body height SP_z above z = 0), starting from the previous solve.
    fn solve(
        &mut self,
        py: Python<'_>,
        terrain: PyRef<'_, Terrain>,
        x: f64,
        y: f64,
        yaw: f64,
        height: f64,
    ) -> PyResult<FitReport> {
        guard(py, || {
            let tr = tr_pose(x, y, yaw, height)?;
            let report = self.fit.solve(&terrain.model, &tr);
            Ok(FitReport { report })
        })
    }

    /// Solves along a path of N gait poses `poses` (N, 4) = (x, y, yaw, height) per row, in
    /// order (each solve warm-starts the next), with the GIL released. Returns a dict of
    /// arrays: "pose" (N, 3) (δz, α, β), "iterations" (N,), "cost" (N,), "converged" (N,).
    fn solve_path<'py>(
        &mut self,
        py: Python<'py>,
        terrain: PyRef<'py, Terrain>,
        poses: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        guard(py, || {
            let batch = crate::convert::read_batch(poses, "poses", &[&[4]])?;
            let Some(n) = batch.count else {
                return Err(value_error(
                    "poses: expected shape (N, 4), got (4,): use solve() for one pose",
                ));
            };
            batch.require_finite("poses")?;
            let trs: Vec<TrPose> = batch
                .items::<4>()
                .map(|[x, y, yaw, height]| TrPose { x, y, yaw, height })
                .collect();
            let model = terrain.model.clone();
            let fit = &mut self.fit;
            let reports: Vec<CoreReport> =
                py.detach(|| trs.iter().map(|tr| fit.solve(&model, tr)).collect());
            let out = PyDict::new(py);
            let pose = reports
                .iter()
                .flat_map(|r| [r.pose.dz, r.pose.alpha, r.pose.beta])
                .collect();
            out.set_item("pose", to_numpy(py, pose, Some(n), &[3])?)?;
            out.set_item(
                "iterations",
                numpy::PyArray1::from_iter(py, reports.iter().map(|r| i64::from(r.iterations))),
            )?;
            out.set_item(
                "cost",
                to_numpy(py, reports.iter().map(|r| r.cost).collect(), Some(n), &[])?,
            )?;
            out.set_item(
                "converged",
                numpy::PyArray1::from_iter(py, reports.iter().map(CoreReport::converged)),
            )?;
            Ok(out)
        })
    }

    /// The cost f of eq (24) (m²) of the pose (dz, alpha, beta) at the gait pose
    /// (x, y, yaw, height) over `terrain`.
    #[allow(clippy::too_many_arguments)]
    fn cost(
        &self,
        py: Python<'_>,
        terrain: PyRef<'_, Terrain>,
        x: f64,
        y: f64,
        yaw: f64,
        height: f64,
        dz: f64,
        alpha: f64,
        beta: f64,
    ) -> PyResult<f64> {
        guard(py, || {
            let tr = tr_pose(x, y, yaw, height)?;
            for (name, v) in [("dz", dz), ("alpha", alpha), ("beta", beta)] {
                if !v.is_finite() {
                    return Err(value_error(format!("{name} = {v} is not finite")));
                }
            }
            Ok(self
                .fit
                .cost(&terrain.model, &tr, &TerrainPose { dz, alpha, beta }))
        })
    }

    /// Restarts from the pose (dz, alpha, beta) (default: the identity).
    #[pyo3(signature = (dz = 0.0, alpha = 0.0, beta = 0.0))]
    fn reset(&mut self, dz: f64, alpha: f64, beta: f64) -> PyResult<()> {
        for (name, v) in [("dz", dz), ("alpha", alpha), ("beta", beta)] {
            if !v.is_finite() {
                return Err(value_error(format!("{name} = {v} is not finite")));
            }
        }
        self.fit.reset(TerrainPose { dz, alpha, beta });
        Ok(())
    }

    /// The last good pose (δz, α, β): the Q_ter in use.
    #[getter]
    fn pose(&self) -> (f64, f64, f64) {
        let p = self.fit.pose();
        (p.dz, p.alpha, p.beta)
    }

    /// "full", "height_only" or "off"; setting it restarts from the last good pose.
    #[getter]
    fn get_mode(&self) -> String {
        serde_name(&self.fit.mode())
    }

    #[setter]
    fn set_mode(&mut self, mode: &str) -> PyResult<()> {
        self.fit.set_mode(parse_mode(mode)?);
        Ok(())
    }

    /// "fast" or "paper".
    #[getter]
    fn solver(&self) -> &'static str {
        self.fit.solver().name()
    }

    fn __repr__(&self) -> String {
        format!(
            "TerrainFit(mode={:?}, solver={:?})",
            serde_name(&self.fit.mode()),
            self.fit.solver().name()
        )
    }
}

/// Adds `TerrainFit` and `FitReport` to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<TerrainFit>()?;
    m.add_class::<FitReport>()?;
    Ok(())
}
