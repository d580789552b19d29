//! Forward kinematics of one leg through the joint frames of eqs (38)-(40).

use crate::leg::JointAngles;
use crate::math;
use crate::model::LegModel;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

/// Body-frame poses of the joint frames of one leg (eqs 38-40) and its foot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegFrames {
    /// T_bodycoxa, eq (38): at the mount, yawed by ε + θ.
    pub coxa: Isometry3<f64>,
    /// T_bodyfemur = T_bodycoxa · T_coxafemur, eq (39).
    pub femur: Isometry3<f64>,
    /// T_bodytibia = T_bodyfemur · T_femurtibia, eq (40).
    pub tibia: Isometry3<f64>,
    /// Foot endpoint in the body frame (m): T_bodytibia · (l_t, 0, 0).
    pub foot: Vector3<f64>,
}

/// Composes T_bodycoxa (38), T_coxafemur (39) and T_femurtibia (40) for joint angles `q`.
pub fn leg_frames(leg: &LegModel, q: &JointAngles) -> LegFrames {
    let coxa = Isometry3::from_parts(
        Translation3::from(leg.mount),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), leg.epsilon + q.theta),
    );
    let pitch = |length: f64, angle: f64| {
        Isometry3::from_parts(
            Translation3::new(length, 0.0, 0.0),
            UnitQuaternion::from_axis_angle(&Vector3::y_axis(), angle),
        )
    };
    let femur = coxa * pitch(leg.coxa_length, q.phi);
    let tibia = femur * pitch(leg.femur_length, q.psi);
    let foot = tibia.transform_point(&Vector3::new(leg.tibia_length, 0.0, 0.0).into());
    LegFrames {
        coxa,
        femur,
        tibia,
        foot: foot.coords,
    }
}

/// Foot position in the body frame (m) for joint angles `q` (rad): the closed form of
/// (38)-(40) applied to the endpoint (l_t, 0, 0) of the tibia frame.
///
/// With γ = ε + θ and r = l_c + l_f cos φ + l_t cos(φ + ψ):
/// p = mount + (r cos γ, r sin γ, −l_f sin φ − l_t sin(φ + ψ)).
#[inline]
pub fn leg_fk(leg: &LegModel, q: &JointAngles) -> Vector3<f64> {
    let (sg, cg) = math::sin_cos(leg.epsilon + q.theta);
    let (s1, c1) = math::sin_cos(q.phi);
    let (s12, c12) = math::sin_cos(q.phi + q.psi);
    let r = leg.coxa_length + leg.femur_length * c1 + leg.tibia_length * c12;
    leg.mount
        + Vector3::new(
            r * cg,
            r * sg,
            -(leg.femur_length * s1 + leg.tibia_length * s12),
        )
}
