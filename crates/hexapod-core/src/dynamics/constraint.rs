//! The stance constraints of (45)-(51): grounded feet have zero world velocity,
//! A_c Ẋ_b + B_c Ẋ_a = 0.
//!
//! These are the literal world-frame matrices of the paper. The torque solution of (53) in
//! [`super::support`] uses the same matrices in body coordinates (Rᵀ A_{c,l} Ψ⁻¹ and
//! Rᵀ B_{c,l}), where the rotation and Ψ cancel.

use super::DynamicsError;
use super::euler::EulerMap;
use crate::kinematics::{self, LegFrames};
use crate::leg::{JointAngles, LegId, PerLeg};
use crate::model::LegModel;
use nalgebra::{Matrix3, SMatrix, SVector, Vector3, Vector6};

/// The skew-symmetric matrix r̂ with r̂ u = r × u.
#[inline]
pub fn hat(r: &Vector3<f64>) -> Matrix3<f64> {
    r.cross_matrix()
}

/// A_{c,l} of (48): the world velocity of a grounded foot due to the body rates,
/// [R | −r̂_{f-b} R] Ψ (3×6), with r_{f-b} = R `foot` the world vector from the body origin
/// to the foot and `foot` the body-frame foot position (m).
pub fn constraint_a(euler: &EulerMap, foot: &Vector3<f64>) -> SMatrix<f64, 3, 6> {
    let r = &euler.rotation;
    let mut a = SMatrix::<f64, 3, 6>::zeros();
    a.fixed_view_mut::<3, 3>(0, 0).copy_from(r);
    a.fixed_view_mut::<3, 3>(0, 3)
        .copy_from(&(-hat(&(r * foot)) * r));
    a * euler.psi()
}

/// B_{c,l} of (47): the world velocity of the foot due to the joint rates,
/// [−r̂_{ft-c} A_c | −r̂_{ft-f} A_f | −r̂_{ft-t} A_t] (3×3, m/rad), with the world joint axes
/// of (42)-(44) and r_{ft-j} the world vector from joint j to the foot.
pub fn constraint_b(euler: &EulerMap, frames: &LegFrames) -> Matrix3<f64> {
    let r = &euler.rotation;
    let column = |pose: &nalgebra::Isometry3<f64>, axis: Vector3<f64>| {
        let a = r * (pose.rotation * axis); // (42)-(44): T_trbody T_body* A_z|A_y
        let r_ft = r * (frames.foot - pose.translation.vector);
        -hat(&r_ft) * a
    };
    Matrix3::from_columns(&[
        column(&frames.coxa, Vector3::z()),
        column(&frames.femur, Vector3::y()),
        column(&frames.tibia, Vector3::y()),
    ])
}

/// The stacked constraint matrices of (49)-(50): A_c (18×6) with rows ip_l A_{c,l} and the
/// block-diagonal B_c (18×18) with blocks ip_l B_{c,l}; legs with ip_l = 0 give zero rows.
pub fn constraint_matrices(
    euler: &EulerMap,
    frames: &PerLeg<LegFrames>,
    ip: &PerLeg<bool>,
) -> (SMatrix<f64, 18, 6>, SMatrix<f64, 18, 18>) {
    let mut a = SMatrix::<f64, 18, 6>::zeros();
    let mut b = SMatrix::<f64, 18, 18>::zeros();
    for leg in LegId::ALL {
        if ip[leg] {
            let i = 3 * leg.index();
            a.fixed_view_mut::<3, 6>(i, 0)
                .copy_from(&constraint_a(euler, &frames[leg].foot));
            b.fixed_view_mut::<3, 3>(i, i)
                .copy_from(&constraint_b(euler, &frames[leg]));
        }
    }
    (a, b)
}

/// A leg whose |det B_{c,l}| is below this fraction of (l_c + l_f + l_t)³ is singular.
pub const SINGULAR_LEG_TOLERANCE: f64 = 1e-9;

/// Joint rates that keep the foot of `leg` grounded while the body moves, eq (46):
/// Ẋ_{a,l} = −B_{c,l}⁻¹ A_{c,l} Ẋ_b (rad/s), for body Euler angles `eta` (rad) and body
/// rates `body_qd` = Ẋ_b.
///
/// # Errors
/// [`DynamicsError::SingularLeg`] when B_{c,l} is singular (tibia in line with the femur,
/// or the foot on the coxa axis), so the foot cannot follow every body motion.
pub fn constrained_joint_rates(
    leg: &LegModel,
    q: &JointAngles,
    eta: &Vector3<f64>,
    body_qd: &Vector6<f64>,
) -> Result<Vector3<f64>, DynamicsError> {
    let euler = EulerMap::new(eta);
    let frames = kinematics::leg_frames(leg, q);
    let b = constraint_b(&euler, &frames);
    let det = b.determinant();
    let scale = leg.coxa_length + leg.femur_length + leg.tibia_length;
    let singular = DynamicsError::SingularLeg { leg: leg.id, det };
    if det.abs() <= SINGULAR_LEG_TOLERANCE * scale * scale * scale {
        return Err(singular);
    }
    let v: SVector<f64, 3> = constraint_a(&euler, &frames.foot) * body_qd;
    let x = b.lu().solve(&(-v)).ok_or(singular)?;
    Ok(x)
}
