//! Terrain compensation, paper §II-B: the body pose Q_ter that keeps the body isolated from
//! the ground (eqs 19-34 and 58).
//!
//! Given the elevation h(x, y), the horizontal pose T_tr of the gait engine (eqs 9-12, with
//! the body height SP_z) and the six shoulder points of the body (Fig. 5,
//! [`HexapodModel::shoulders`](crate::HexapodModel::shoulders)), [`TerrainFit`] finds
//! Q_ter = D_ter · RotY_ter · RotX_ter (eq 19) minimising the shoulder cost
//! f = Σ (z_j,ter − h(x_j,ter, y_j,ter) − SP_z)² (eq 24), or only D_ter with the body kept
//! horizontal (eq 58). Two solvers share the interface ([`Solver`]):
//! - [`PaperParams`]: the paper's steepest descent on the Lagrangian (eqs 26-34), the
//!   reference;
//! - [`FastParams`]: Levenberg-Marquardt on (δz, α, β) with the terrain gradient,
//!   warm-started from the previous solve (linearly extrapolated from the last two).
//!
//! The cost's target clearance for shoulder j is SP_z + z_j (see `cost.rs`): the paper's
//! SP_z for shoulders in the body xy plane, as on the PhantomX, and Q_ter = identity on flat
//! ground for any shoulder layout.
//!
//! Every solve returns a [`FitReport`] (iterations, cost, status). A solve that does not
//! converge, produces a non-finite pose, or ends with a higher cost than its starting pose
//! is never used: the report carries the last good pose and a status other than
//! [`FitStatus::Converged`]. Solving allocates nothing.

mod cost;
mod fast;
mod paper;
mod pose;

pub use fast::FastParams;
pub use paper::PaperParams;
pub use pose::{TerrainPose, TrPose, d_ter, q_ter, rot_x_ter, rot_y_ter};

use crate::leg::PerLeg;
use crate::model::HexapodModel;
use crate::terrain::Terrain;
use nalgebra::Vector3;
use pose::{TrFrame, Trig};

/// Which degrees of freedom of Q_ter the fit may use.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum FitMode {
    /// δz, α and β: eq (19).
    #[default]
    Full,
    /// δz only, the body kept horizontal: eq (58) (the paper's ramp-climbing task).
    HeightOnly,
    /// Q_ter = identity (flat-ground behaviour).
    Off,
}

/// The solver and its parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Solver {
    /// The paper's steepest descent, eqs (26)-(34).
    Paper(PaperParams),
    /// Levenberg-Marquardt with the terrain gradient.
    Fast(FastParams),
}

impl Default for Solver {
    /// The fast solver with its default tolerances.
    fn default() -> Self {
        Solver::Fast(FastParams::default())
    }
}

/// The terrain fit's settings: which degrees of freedom of Q_ter it uses and how it solves
/// for them. The controller owns the fit ([`crate::ControllerConfig::terrain_fit`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FitConfig {
    /// The degrees of freedom (default: all three, eq (19)).
    pub mode: FitMode,
    /// The solver (default: the fast one).
    pub solver: Solver,
}

impl Solver {
    /// Short name: `paper` or `fast`.
    pub fn name(&self) -> &'static str {
        match self {
            Solver::Paper(_) => "paper",
            Solver::Fast(_) => "fast",
        }
    }
}

/// How a solve ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum FitStatus {
    /// The stopping condition held; the solver's pose is used.
    Converged,
    /// The iteration cap was reached first; the last good pose is kept.
    MaxIterations,
    /// The terrain or the iteration produced NaN or infinity; the last good pose is kept.
    NonFinite,
    /// The solver's pose has a higher cost than its start (beyond [`COST_ROUNDING`]); the
    /// last good pose is kept.
    CostIncreased,
}

/// The result of one solve.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FitReport {
    /// The Q_ter to use: the solver's pose if it converged, otherwise the last good one.
    pub pose: TerrainPose,
    /// The pose the solver ended at (equal to `pose` when converged).
    pub solved: TerrainPose,
    /// Iterations taken (eq 34 steps, or Levenberg-Marquardt linearisations).
    pub iterations: u32,
    /// Cost f of eq (24) at `solved` (m²).
    pub cost: f64,
    /// Cost f at the pose the solve started from (m²): the previous solve's pose, or for the
    /// fast solver its extrapolation. `cost` ≤ `start_cost` whenever `status` is
    /// [`FitStatus::Converged`] (up to [`COST_ROUNDING`] and [`COST_FLOOR`]).
    pub start_cost: f64,
    /// How the solve ended.
    pub status: FitStatus,
}

impl FitReport {
    /// Whether the solver's pose was accepted.
    pub fn converged(&self) -> bool {
        self.status == FitStatus::Converged
    }
}

/// Invalid fit parameters.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum FitError {
    /// A tolerance is not finite and positive, or a weight not finite and ≥ 0.
    #[error("terrain fit parameter `{name}` = {value} must be finite and > 0 (weights ≥ 0)")]
    Parameter {
        /// Parameter name.
        name: &'static str,
        /// Offending value.
        value: f64,
    },
    /// A shoulder point is not finite.
    #[error("shoulder point {index} is not finite")]
    Shoulder {
        /// Leg index (0..5).
        index: usize,
    },
}

/// Relative slack on "the cost did not increase": recomputing the cost of an unchanged
/// optimum may differ in the last bits.
pub const COST_ROUNDING: f64 = 1e-12;

/// Absolute slack on the same test (m²): 1e-24 m² is a residual of 1e-12 m.
pub const COST_FLOOR: f64 = 1e-24;

/// The terrain fit: shoulder points, mode, solver, and the state carried from one solve to
/// the next: the last good pose, the warm start (the last good pose, or the lower-cost end of
/// an unfinished solve), and the paper solver's multipliers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TerrainFit {
    shoulders: [Vector3<f64>; 6],
    mode: FitMode,
    solver: Solver,
    last_good: TerrainPose,
    warm: TerrainPose,
    /// The converged pose before `warm`, when the last two solves both converged.
    previous: Option<TerrainPose>,
    /// Whether the last solve converged (its pose is `last_good`).
    last_converged: bool,
    multipliers: [f64; 2],
}

impl TerrainFit {
    /// A fit over the given body-frame shoulder points (m), starting from Q_ter = identity.
    ///
    /// # Errors
    /// [`FitError`] for a non-finite shoulder or a non-positive tolerance or weight.
    pub fn new(
        shoulders: &PerLeg<Vector3<f64>>,
        mode: FitMode,
        solver: Solver,
    ) -> Result<Self, FitError> {
        if let Some(index) = shoulders
            .0
            .iter()
            .position(|p| !p.iter().all(|v| v.is_finite()))
        {
            return Err(FitError::Shoulder { index });
        }
        let (fields, cap): (&[(&'static str, f64)], u32) = match &solver {
            Solver::Paper(p) => (&p.fields(), p.max_iterations),
            Solver::Fast(p) => (
                &[
                    ("tol_height", p.tol_height),
                    ("tol_angle", p.tol_angle),
                    ("tol_edge", p.tol_edge),
                ],
                p.max_iterations,
            ),
        };
        // Tolerances must be positive; a weight may be 0 (that block of X does not move).
        let bad = |name: &str, v: f64| {
            !(v.is_finite() && (v > 0.0 || (v == 0.0 && name.starts_with("weight"))))
        };
        if let Some(&(name, value)) = fields.iter().find(|(n, v)| bad(n, *v)) {
            return Err(FitError::Parameter { name, value });
        }
        if cap == 0 {
            return Err(FitError::Parameter {
                name: "max_iterations",
                value: 0.0,
            });
        }
        Ok(TerrainFit {
            shoulders: shoulders.0,
            mode,
            solver,
            last_good: TerrainPose::IDENTITY,
            warm: TerrainPose::IDENTITY,
            previous: None,
            last_converged: false,
            multipliers: [0.0; 2],
        })
    }

    /// A fit over the shoulders (coxa joints) of `model`.
    ///
    /// # Errors
    /// As [`TerrainFit::new`].
    pub fn for_model(
        model: &HexapodModel,
        mode: FitMode,
        solver: Solver,
    ) -> Result<Self, FitError> {
        TerrainFit::new(&model.shoulders(), mode, solver)
    }

    /// The mode.
    pub fn mode(&self) -> FitMode {
        self.mode
    }

    /// The solver.
    pub fn solver(&self) -> &Solver {
        &self.solver
    }

    /// Switches the mode (e.g. to [`FitMode::HeightOnly`] for the ramp task); the next solve
    /// starts from the last good pose.
    pub fn set_mode(&mut self, mode: FitMode) {
        if mode != self.mode {
            self.mode = mode;
            self.reset(self.last_good);
        }
    }

    /// The last good pose: the last converged solve's, the Q_ter in use.
    pub fn pose(&self) -> TerrainPose {
        self.last_good
    }

    /// Restarts from `pose` (e.g. after teleporting the robot); clears the multipliers.
    pub fn reset(&mut self, pose: TerrainPose) {
        self.last_good = pose;
        self.warm = pose;
        self.previous = None;
        self.last_converged = false;
        self.multipliers = [0.0; 2];
    }

    /// The cost f of eq (24) of `pose` at `tr` (m²).
    pub fn cost<T: Terrain + ?Sized>(&self, terrain: &T, tr: &TrPose, pose: &TerrainPose) -> f64 {
        cost::cost(
            terrain,
            &TrFrame::from(tr),
            &Trig::from_pose(pose),
            &self.shoulders,
        )
    }

    /// Fits Q_ter over `terrain` at the gait pose `tr`, warm-started from the previous solve.
    pub fn solve<T: Terrain + ?Sized>(&mut self, terrain: &T, tr: &TrPose) -> FitReport {
        let frame = TrFrame::from(tr);
        let start = match self.mode {
            FitMode::Full => match (&self.solver, self.previous) {
                (Solver::Fast(p), Some(prev)) if p.extrapolate => TerrainPose {
                    dz: 2.0 * self.warm.dz - prev.dz,
                    alpha: 2.0 * self.warm.alpha - prev.alpha,
                    beta: 2.0 * self.warm.beta - prev.beta,
                },
                _ => self.warm,
            },
            FitMode::HeightOnly => TerrainPose {
                dz: self.warm.dz,
                ..TerrainPose::IDENTITY
            },
            FitMode::Off => TerrainPose::IDENTITY,
        };
        let shoulders = &self.shoulders;
        let cost_of = |p: &TerrainPose| cost::cost(terrain, &frame, &Trig::from_pose(p), shoulders);
        let (solved, iterations, converged, start_cost, cost) = match (&self.solver, self.mode) {
            (_, FitMode::Off) => {
                let c = cost_of(&start);
                (start, 0, true, c, c)
            }
            (Solver::Paper(p), mode) => {
                let o = paper::solve(
                    terrain,
                    &frame,
                    shoulders,
                    &start,
                    &mut self.multipliers,
                    p,
                    mode,
                );
                (
                    o.pose,
                    o.iterations,
                    o.converged,
                    cost_of(&start),
                    cost_of(&o.pose),
                )
            }
            (Solver::Fast(p), mode) => {
                let o = fast::solve(terrain, &frame, shoulders, &start, p, mode);
                (o.pose, o.iterations, o.converged, o.start_cost, o.cost)
            }
        };
        let status = if !(solved.is_finite() && cost.is_finite() && tr.is_finite()) {
            FitStatus::NonFinite
        } else if !converged {
            FitStatus::MaxIterations
        } else if cost > start_cost * (1.0 + COST_ROUNDING) + COST_FLOOR {
            FitStatus::CostIncreased
        } else {
            FitStatus::Converged
        };
        let pose = if status == FitStatus::Converged {
            self.previous = self.last_converged.then_some(self.last_good);
            self.last_converged = true;
            self.last_good = solved;
            self.warm = solved;
            solved
        } else {
            self.previous = None;
            self.last_converged = false;
            // Not used, but an unfinished descent is a better place to continue from.
            self.warm = if status == FitStatus::MaxIterations && cost <= start_cost {
                solved
            } else {
                self.last_good
            };
            if status == FitStatus::NonFinite {
                self.multipliers = [0.0; 2];
            }
            self.last_good
        };
        FitReport {
            pose,
            solved,
            iterations,
            cost,
            start_cost,
            status,
        }
    }
}
