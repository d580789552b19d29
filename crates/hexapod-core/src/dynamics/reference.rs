//! A slow, literal evaluation of the Lagrangian model (53)-(57), the reference the fast
//! recursion is tested against.
//!
//! Everything here follows the paper's formulas as written: the mass matrix (54) as a sum of
//! Jᵀ M J over the 19 bodies with geometric Jacobians built from the joint axes (42)-(44),
//! the potential (55) from the frame poses of (38)-(41), the Christoffel terms of (56)-(57)
//! by central finite differences of M, the gravity terms by central differences of U, and
//! (53) with a dense 18×6 A_c and 18×18 B_c. Frames come from [`kinematics::leg_frames`]
//! (quaternion compositions of 38-40), independently of the recursion's joint transforms.
//! Cost: about 50 mass-matrix evaluations per call, so tests only.

use super::DynamicsError;
use super::constraint::constraint_matrices;
use super::euler::EulerMap;
use super::state::State;
use crate::kinematics::{self, LegFrames};
use crate::leg::{LegId, PerLeg};
use crate::model::{HexapodModel, Inertial};
use nalgebra::{Isometry3, Matrix3, SMatrix, SVector, Vector3, Vector6};

/// The 24 generalised coordinates X = [X_a; X_b] of (52) (or their rates).
pub type Coordinates = SVector<f64, 24>;
/// A 24×24 matrix over X, such as M(X) of (54).
pub type MassMatrix = SMatrix<f64, 24, 24>;

/// Finite-difference step for ∂M/∂X and ∂U/∂X (rad or m).
pub const DIFF_STEP: f64 = 1e-5;

/// Index of X_b's first entry in X.
const BODY: usize = 18;

/// X, Ẋ, Ẍ of `state`, ordered as (52).
pub fn coordinates(state: &State) -> (Coordinates, Coordinates, Coordinates) {
    let join = |a: &SVector<f64, 18>, b: &Vector6<f64>| {
        Coordinates::from_fn(|i, _| if i < BODY { a[i] } else { b[i - BODY] })
    };
    (
        join(&state.joints.q, &state.body.q),
        join(&state.joints.qd, &state.body.qd),
        join(&state.joints.qdd, &state.body.qdd),
    )
}

/// The body pose of X: world position of the body origin and the Euler maps.
fn body_pose(x: &Coordinates) -> (Vector3<f64>, EulerMap) {
    let p = Vector3::new(x[BODY], x[BODY + 1], x[BODY + 2]);
    let eta = Vector3::new(x[BODY + 3], x[BODY + 4], x[BODY + 5]);
    (p, EulerMap::new(&eta))
}

fn leg_frames_of(model: &HexapodModel, x: &Coordinates) -> PerLeg<LegFrames> {
    PerLeg::from_fn(|leg| {
        let i = 3 * leg.index();
        let q = crate::leg::JointAngles::new(x[i], x[i + 1], x[i + 2]);
        kinematics::leg_frames(model.leg(leg), &q)
    })
}

/// One rigid body's contribution to (54): Jᵀ diag(m 1, R I_c Rᵀ) J with J the 6×24 Jacobian
/// of its centre-of-mass velocity and angular velocity (world frame).
fn body_term(
    jv: &SMatrix<f64, 3, 24>,
    jw: &SMatrix<f64, 3, 24>,
    m: f64,
    iw: &Matrix3<f64>,
) -> MassMatrix {
    jv.transpose() * jv * m + jw.transpose() * iw * jw
}

/// M(X) of (54) (kg, kg·m, kg·m²) over the coordinates (52).
pub fn mass_matrix(model: &HexapodModel, x: &Coordinates) -> MassMatrix {
    let (p, e) = body_pose(x);
    let frames = leg_frames_of(model, x);
    let r = e.rotation;
    // Columns of the body coordinates: linear (identity) and Euler (E_w cols × lever).
    let body_columns =
        |jv: &mut SMatrix<f64, 3, 24>, jw: &mut SMatrix<f64, 3, 24>, c: &Vector3<f64>| {
            for k in 0..3 {
                jv[(k, BODY + k)] = 1.0;
                let w = e.rate_world.column(k).into_owned();
                jv.fixed_view_mut::<3, 1>(0, BODY + 3 + k)
                    .copy_from(&w.cross(&(c - p)));
                jw.fixed_view_mut::<3, 1>(0, BODY + 3 + k).copy_from(&w);
            }
        };
    let mut m = MassMatrix::zeros();
    let world_inertia = |rot: &Matrix3<f64>, i: &Inertial| rot * i.inertia * rot.transpose();
    // The body (J_b, M_b).
    {
        let b = model.body();
        let c = p + r * b.com;
        let (mut jv, mut jw) = (SMatrix::zeros(), SMatrix::zeros());
        body_columns(&mut jv, &mut jw, &c);
        m += body_term(&jv, &jw, b.mass, &world_inertia(&r, b));
    }
    // The links (J_c, J_f, J_t of each leg).
    for leg in LegId::ALL {
        let f = &frames[leg];
        let poses: [&Isometry3<f64>; 3] = [&f.coxa, &f.femur, &f.tibia];
        let axes = [Vector3::z(), Vector3::y(), Vector3::y()];
        // World joint origins and axes, (42)-(44).
        let origin = poses.map(|t| p + r * t.translation.vector);
        let axis: [Vector3<f64>; 3] = core::array::from_fn(|j| r * (poses[j].rotation * axes[j]));
        for (j, link) in model.leg(leg).links.iter().enumerate() {
            let rot = r * poses[j].rotation.to_rotation_matrix().matrix();
            let c = p + r * poses[j].transform_point(&link.com.into()).coords;
            let (mut jv, mut jw) = (SMatrix::zeros(), SMatrix::zeros());
            body_columns(&mut jv, &mut jw, &c);
            for k in 0..=j {
                let col = 3 * leg.index() + k;
                jv.fixed_view_mut::<3, 1>(0, col)
                    .copy_from(&axis[k].cross(&(c - origin[k])));
                jw.fixed_view_mut::<3, 1>(0, col).copy_from(&axis[k]);
            }
            m += body_term(&jv, &jw, link.mass, &world_inertia(&rot, link));
        }
    }
    m
}

/// U(X) of (55) (J) under gravity of magnitude `gravity` along world −z:
/// −gᵀ Σ m_k r_k over the body and the 18 links, r_k their world centres of mass.
pub fn potential_energy(model: &HexapodModel, gravity: f64, x: &Coordinates) -> f64 {
    let (p, e) = body_pose(x);
    let r = e.rotation;
    let frames = leg_frames_of(model, x);
    let height = |m: f64, c: Vector3<f64>| m * gravity * c.z;
    let mut u = height(model.body().mass, p + r * model.body().com);
    for leg in LegId::ALL {
        let f = &frames[leg];
        for (pose, link) in [&f.coxa, &f.femur, &f.tibia]
            .into_iter()
            .zip(model.leg(leg).links.iter())
        {
            u += height(
                link.mass,
                p + r * pose.transform_point(&link.com.into()).coords,
            );
        }
    }
    u
}

/// Kinetic energy T = ½ Ẋᵀ M(X) Ẋ (J).
pub fn kinetic_energy(model: &HexapodModel, x: &Coordinates, xd: &Coordinates) -> f64 {
    0.5 * (xd.transpose() * mass_matrix(model, x) * xd)[(0, 0)]
}

/// ∂M/∂X_i by central differences.
fn mass_matrix_derivative(model: &HexapodModel, x: &Coordinates, i: usize) -> MassMatrix {
    let mut xp = *x;
    let mut xm = *x;
    xp[i] += DIFF_STEP;
    xm[i] -= DIFF_STEP;
    (mass_matrix(model, &xp) - mass_matrix(model, &xm)) / (2.0 * DIFF_STEP)
}

/// (∂U/∂X)ᵀ of (56)-(57) by central differences of (55).
pub fn gravity_forces(model: &HexapodModel, gravity: f64, x: &Coordinates) -> Coordinates {
    Coordinates::from_fn(|i, _| {
        let mut xp = *x;
        let mut xm = *x;
        xp[i] += DIFF_STEP;
        xm[i] -= DIFF_STEP;
        (potential_energy(model, gravity, &xp) - potential_energy(model, gravity, &xm))
            / (2.0 * DIFF_STEP)
    })
}

/// [τ_a; τ_b] of (56)-(57): M Ẍ + ((Ẋᵀ ⊗ 1) ∂M/∂X − ½ (1 ⊗ Ẋᵀ) ∂M/∂X) Ẋ + (∂U/∂X)ᵀ, i.e.
/// row i: Σ_j M_ij ẍ_j + Σ_jk (∂M_ij/∂x_k − ½ ∂M_jk/∂x_i) ẋ_j ẋ_k + ∂U/∂x_i.
pub fn generalized_forces(
    model: &HexapodModel,
    gravity: f64,
    x: &Coordinates,
    xd: &Coordinates,
    xdd: &Coordinates,
) -> Coordinates {
    let mut q = mass_matrix(model, x) * xdd + gravity_forces(model, gravity, x);
    let mut m_dot = MassMatrix::zeros();
    for i in 0..24 {
        let dm = mass_matrix_derivative(model, x, i);
        m_dot += dm * xd[i];
        q[i] -= 0.5 * (xd.transpose() * dm * xd)[(0, 0)];
    }
    q + m_dot * xd
}

/// (53) literally: τ = τ_a + (−A_c⁺ B_c)ᵀ τ_b with the dense A_c (18×6), B_c (18×18) of
/// (49)-(50) and A_c⁺ = (A_cᵀA_c)⁻¹A_cᵀ, for the body pose and joint angles of `state`.
///
/// # Errors
/// [`DynamicsError::TooFewStanceLegs`], [`DynamicsError::GimbalLock`] (Ψ singular) or
/// [`DynamicsError::DegenerateSupport`] when A_cᵀA_c cannot be inverted.
pub fn dense_torques(
    model: &HexapodModel,
    state: &State,
    ip: &PerLeg<bool>,
    tau_a: &SVector<f64, 18>,
    tau_b: &Vector6<f64>,
) -> Result<SVector<f64, 18>, DynamicsError> {
    let count = ip.0.iter().filter(|&&s| s).count();
    if count < 3 {
        return Err(DynamicsError::TooFewStanceLegs { count });
    }
    let (x, _, _) = coordinates(state);
    let (_, e) = body_pose(&x);
    let rot_y = x[BODY + 4];
    if crate::math::cos(rot_y).abs() < 1e-9 {
        return Err(DynamicsError::GimbalLock { rot_y });
    }
    let (a, b) = constraint_matrices(&e, &leg_frames_of(model, &x), ip);
    let degenerate = DynamicsError::DegenerateSupport {
        pivot: 0.0,
        tolerance: super::PIVOT_TOLERANCE,
    };
    let a_pinv = (a.transpose() * a).try_inverse().ok_or(degenerate)? * a.transpose();
    Ok(tau_a + (-(a_pinv * b)).transpose() * tau_b)
}
