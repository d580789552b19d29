//! The fast solver: Levenberg-Marquardt on (δz, α, β) with the terrain gradient.
//!
//! The six residuals ε_j of eq (24) are least-squares in the three unknowns of eq (19)
//! directly (no trigonometric constraints). Their Jacobian includes how h changes as the
//! rotated shoulder points move over the ground:
//! ∂ε_j/∂θ = ∂z_j/∂θ − ∇h(x_j, y_j) · ∂(x_j, y_j)/∂θ. Warm-started from the previous
//! tick's pose, a Gauss-Newton step is accepted when it lowers the cost; otherwise the
//! Marquardt damping μ·diag(JᵀJ) grows until one does, so the cost never increases. The
//! solve converges when the next step is below the tolerances; that step is not taken, so
//! the reported pose and cost are the last evaluated ones. On piecewise terrain (steps,
//! blocks) a short step that raises the cost marks a discontinuity next to the pose, which
//! is then accepted ([`FastParams::tol_edge`]).

use super::FitMode;
use super::pose::{TerrainPose, TrFrame, Trig, shoulder_world};
use crate::terrain::Terrain;
use nalgebra::Vector3;

/// Tolerances and limits of the fast solver.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct FastParams {
    /// Converged when the next δz step is at most this (m).
    pub tol_height: f64,
    /// ... and the next α and β steps at most this (rad).
    pub tol_angle: f64,
    /// A step of at most this (m and rad) that raises the cost means a discontinuity of h
    /// (a step or block edge) lies this close to the pose: the pose is accepted as the
    /// minimiser of the piecewise-smooth cost to this accuracy. Smooth terrain never
    /// triggers it in practice (Gauss-Newton steps that short do not raise the cost).
    pub tol_edge: f64,
    /// Linearisations before the solve is reported as not converged.
    pub max_iterations: u32,
}

impl Default for FastParams {
    /// 1e-7 m and 1e-7 rad, edges within 0.1 mm / 0.1 mrad, at most 30 iterations.
    fn default() -> Self {
        FastParams {
            tol_height: 1e-7,
            tol_angle: 1e-7,
            tol_edge: 1e-4,
            max_iterations: 30,
        }
    }
}

/// Residuals ε_j (eq 24), their Jacobian rows with respect to (δz, α, β) including the
/// terrain gradient, and the cost Σ ε_j².
#[derive(Clone, Copy, Debug)]
struct Linearization {
    r: [f64; 6],
    j: [[f64; 3]; 6],
    cost: f64,
}

/// Eq (24) and its Jacobian at `pose`.
///
/// With w = RotX(β)·p and v = RotY(α)·w (eqs 21-23): ∂v/∂α = (−b·w_x + d·w_z, 0,
/// −d·w_x − b·w_z), ∂v/∂β = (b·w_y, −w_z, d·w_y), where b, d = sin α, cos α.
#[inline]
fn linearize<T: Terrain + ?Sized>(
    terrain: &T,
    frame: &TrFrame,
    shoulders: &[Vector3<f64>; 6],
    pose: &TerrainPose,
) -> Linearization {
    let t = Trig::from_pose(pose);
    let mut out = Linearization {
        r: [0.0; 6],
        j: [[0.0; 3]; 6],
        cost: 0.0,
    };
    for (k, p) in shoulders.iter().enumerate() {
        let w = shoulder_world(frame, &t, p);
        let (h, g) = terrain.height_gradient(w.x, w.y);
        let r = w.z - h - (frame.height + p.z);
        // w' = RotX(β)·p.
        let (wx, wy, wz) = (p.x, p.y * t.c - p.z * t.e, p.y * t.e + p.z * t.c);
        let dv_da = [-t.b * wx + t.d * wz, 0.0, -t.d * wx - t.b * wz];
        let dv_db = [t.b * wy, -wz, t.d * wy];
        let slope = |dv: &[f64; 3]| {
            let (dx, dy) = frame.world_dir(dv[0], dv[1]);
            dv[2] - (g.x * dx + g.y * dy)
        };
        out.r[k] = r;
        out.j[k] = [1.0, slope(&dv_da), slope(&dv_db)];
        out.cost += r * r;
    }
    out
}

/// Solves (JᵀJ + μ·diag(JᵀJ))·Δ = −Jᵀr for the 3 unknowns by Cholesky; `None` if the
/// damped normal matrix is not positive definite (e.g. all shoulders collinear).
fn damped_step(lin: &Linearization, mu: f64) -> Option<[f64; 3]> {
    let mut a = [[0.0f64; 3]; 3];
    let mut g = [0.0f64; 3];
    for (row, r) in lin.j.iter().zip(&lin.r) {
        for i in 0..3 {
            g[i] += row[i] * r;
            for k in 0..=i {
                a[i][k] += row[i] * row[k];
            }
        }
    }
    for (i, ai) in a.iter_mut().enumerate() {
        ai[i] *= 1.0 + mu;
    }
    // Cholesky a = L·Lᵀ (lower triangle).
    let mut l = [[0.0f64; 3]; 3];
    for i in 0..3 {
        for k in 0..=i {
            let s = a[i][k] - (0..k).map(|m| l[i][m] * l[k][m]).sum::<f64>();
            if i == k {
                if s.is_nan() || s <= 1e-18 * (1.0 + a[i][i].abs()) {
                    return None;
                }
                l[i][i] = crate::math::sqrt(s);
            } else {
                l[i][k] = s / l[k][k];
            }
        }
    }
    // L·y = −g, then Lᵀ·Δ = y.
    let mut y = [0.0f64; 3];
    for i in 0..3 {
        y[i] = (-g[i] - (0..i).map(|m| l[i][m] * y[m]).sum::<f64>()) / l[i][i];
    }
    let mut d = [0.0f64; 3];
    for i in (0..3).rev() {
        d[i] = (y[i] - (i + 1..3).map(|m| l[m][i] * d[m]).sum::<f64>()) / l[i][i];
    }
    Some(d)
}

/// What a fast solve ended with.
pub(crate) struct FastOutcome {
    pub pose: TerrainPose,
    pub start_cost: f64,
    pub cost: f64,
    pub iterations: u32,
    pub converged: bool,
}

/// Height-only fit (eq 58): with α = β = 0 the shoulder positions do not depend on δz, so
/// the least-squares δz is the mean of the per-shoulder offsets, in one evaluation.
fn solve_height<T: Terrain + ?Sized>(
    terrain: &T,
    frame: &TrFrame,
    shoulders: &[Vector3<f64>; 6],
    start: &TerrainPose,
) -> FastOutcome {
    let flat = TerrainPose {
        dz: 0.0,
        ..TerrainPose::IDENTITY
    };
    let lin = linearize(terrain, frame, shoulders, &flat);
    let dz = -lin.r.iter().sum::<f64>() / 6.0;
    let cost = lin.r.iter().map(|r| (r + dz) * (r + dz)).sum();
    let start_cost = lin.r.iter().map(|r| (r + start.dz) * (r + start.dz)).sum();
    FastOutcome {
        pose: TerrainPose { dz, ..flat },
        start_cost,
        cost,
        iterations: 1,
        converged: dz.is_finite() && f64::is_finite(cost),
    }
}

/// Runs Levenberg-Marquardt from `start`.
pub(crate) fn solve<T: Terrain + ?Sized>(
    terrain: &T,
    frame: &TrFrame,
    shoulders: &[Vector3<f64>; 6],
    start: &TerrainPose,
    prm: &FastParams,
    mode: FitMode,
) -> FastOutcome {
    if mode == FitMode::HeightOnly {
        return solve_height(terrain, frame, shoulders, start);
    }
    let mut pose = *start;
    let mut lin = linearize(terrain, frame, shoulders, &pose);
    let start_cost = lin.cost;
    let mut mu = 0.0f64;
    // After a rejection the damping is not relaxed on the next success: near a step edge
    // the successful short steps then walk up to the edge instead of bouncing off it.
    let mut rejected = false;
    let mut iterations = 0;
    let mut converged = false;
    if lin.cost.is_finite() {
        while iterations < prm.max_iterations {
            iterations += 1;
            let Some(d) = damped_step(&lin, mu) else {
                mu = (mu * 10.0).max(1e-3);
                continue;
            };
            if d[0].abs() <= prm.tol_height
                && d[1].abs() <= prm.tol_angle
                && d[2].abs() <= prm.tol_angle
            {
                converged = true;
                break;
            }
            let short = d.iter().all(|v| v.abs() <= prm.tol_edge);
            let trial = TerrainPose {
                dz: pose.dz + d[0],
                alpha: pose.alpha + d[1],
                beta: pose.beta + d[2],
            };
            let next = linearize(terrain, frame, shoulders, &trial);
            if next.cost <= lin.cost {
                pose = trial;
                lin = next;
                if !rejected {
                    mu = if mu < 1e-6 { 0.0 } else { mu * 0.1 };
                }
                rejected = false;
            } else if short && next.cost.is_finite() {
                converged = true;
                break;
            } else {
                mu = (mu * 10.0).max(1e-3);
                rejected = true;
            }
        }
    }
    FastOutcome {
        pose,
        start_cost,
        cost: lin.cost,
        iterations,
        converged,
    }
}
