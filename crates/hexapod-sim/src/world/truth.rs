//! Ground-truth state of the simulated robot, for metrics and logs (never seen by the
//! controller, which only gets [`hexapod_core::Feedback`]).

use hexapod_core::{Isometry3, Joint, LegId, Matrix3, PerLeg, Vector3};

/// Body pose in the world.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyPose {
    /// Pose of `base_link` in the world.
    pub isometry: Isometry3<f64>,
    /// The body DOF X_b = [x, y, z, rot_x, rot_y, rot_z] of the conventions: position (m) and
    /// the angles (rad) of R = Rz(rot_z)·Ry(rot_y)·Rx(rot_x), eq (8).
    pub x_b: [f64; 6],
}

impl BodyPose {
    /// Pose from the world isometry of `base_link`.
    pub fn from_isometry(isometry: Isometry3<f64>) -> BodyPose {
        let (rx, ry, rz) = isometry.rotation.euler_angles();
        let p = isometry.translation.vector;
        BodyPose {
            isometry,
            x_b: [p.x, p.y, p.z, rx, ry, rz],
        }
    }

    /// Roll rot_x (rad).
    pub fn roll(&self) -> f64 {
        self.x_b[3]
    }

    /// Pitch rot_y (rad).
    pub fn pitch(&self) -> f64 {
        self.x_b[4]
    }

    /// Yaw rot_z (rad).
    pub fn yaw(&self) -> f64 {
        self.x_b[5]
    }

    /// Tilt of the body z axis from the world vertical (rad): the fall criterion's angle.
    pub fn tilt(&self) -> f64 {
        let up = self.isometry.rotation * Vector3::z();
        up.z.clamp(-1.0, 1.0).acos()
    }
}

/// Body velocity in the world.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyVelocity {
    /// Velocity of the `base_link` origin (m/s), world frame.
    pub linear: Vector3<f64>,
    /// Angular velocity ω (rad/s), world frame.
    pub angular: Vector3<f64>,
    /// Ẋ_b: time derivatives of the six numbers of [`BodyPose::x_b`]; `None` at the Euler
    /// singularity |rot_y| = 90°, where the angle rates are undefined.
    pub x_b_dot: Option<[f64; 6]>,
}

/// Euler-angle rates (ṙot_x, ṙot_y, ṙot_z) of R = Rz·Ry·Rx with angles `rx, ry, rz` for a
/// world angular velocity `omega`: solves ω = [Rz·Ry·x̂ | Rz·ŷ | ẑ]·(ṙx, ṙy, ṙz). `None`
/// where cos(ry) = 0.
pub fn euler_rates(rx: f64, ry: f64, rz: f64, omega: &Vector3<f64>) -> Option<Vector3<f64>> {
    let _ = rx; // the map does not depend on rot_x
    let (sy, cy) = ry.sin_cos();
    let (sz, cz) = rz.sin_cos();
    if cy.abs() < 1e-9 {
        return None;
    }
    let e = Matrix3::new(cz * cy, -sz, 0.0, sz * cy, cz, 0.0, -sy, 0.0, 1.0);
    e.try_inverse().map(|inv| inv * omega)
}

/// Ground truth of one foot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FootState {
    /// World position of the foot endpoint (m): the foot sphere's centre, the point of eqs
    /// (38)-(40).
    pub position: Vector3<f64>,
    /// True if the foot sphere touches the ground or an obstacle (a contact point within
    /// 1 mm).
    pub in_contact: bool,
    /// Total contact force on the foot (N), world frame: normal plus friction.
    pub force: Vector3<f64>,
    /// Sum of the normal-force magnitudes (N).
    pub normal_force: f64,
    /// Velocity (m/s, world) of the foot sphere's material point at its lowest point, where
    /// it touches flat ground: v_centre + ω_tibia × (−r·ẑ). Zero while the foot sticks,
    /// including while it rolls; its horizontal part is the sliding speed.
    pub slip_velocity: Vector3<f64>,
}

/// World poses of the robot's frames, for `/tf`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobotPoses {
    /// `base_link`.
    pub body: Isometry3<f64>,
    /// Per leg: the coxa, femur and tibia link frames (eqs 38-40), then the foot frame.
    pub legs: PerLeg<[Isometry3<f64>; 4]>,
}

/// One parent-to-child transform of the frame tree.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameTransform {
    /// Parent frame name (`world`, `base_link`, `lf_coxa_link`, ...).
    pub parent: String,
    /// Child frame name.
    pub child: String,
    /// Pose of the child in the parent frame.
    pub transform: Isometry3<f64>,
}

/// URDF name of a leg link: `lf_coxa_link`, `rr_tibia_link`, ...
pub fn link_name(leg: LegId, joint: Joint) -> String {
    format!("{}_{}_link", leg.name(), joint.name())
}

/// URDF name of a foot frame: `lf_foot`, ...
pub fn foot_name(leg: LegId) -> String {
    format!("{}_foot", leg.name())
}

impl RobotPoses {
    /// The frame tree as the URDF has it: world → base_link → coxa → femur → tibia → foot,
    /// each transform relative to its parent.
    pub fn frame_transforms(&self) -> Vec<FrameTransform> {
        let mut out = Vec::with_capacity(1 + 4 * 6);
        out.push(FrameTransform {
            parent: "world".to_owned(),
            child: "base_link".to_owned(),
            transform: self.body,
        });
        for (leg, poses) in self.legs.iter() {
            let names = [
                link_name(leg, Joint::Coxa),
                link_name(leg, Joint::Femur),
                link_name(leg, Joint::Tibia),
                foot_name(leg),
            ];
            let mut parent = ("base_link".to_owned(), self.body);
            for (name, pose) in names.into_iter().zip(poses.iter()) {
                out.push(FrameTransform {
                    parent: parent.0.clone(),
                    child: name.clone(),
                    transform: parent.1.inverse() * pose,
                });
                parent = (name, *pose);
            }
        }
        out
    }
}

#[cfg(test)]
// Exact comparisons: the expected values are exact by construction.
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;
    use hexapod_core::{Rotation3, UnitQuaternion};

    #[test]
    fn x_b_uses_the_zyx_convention_of_eq_8() {
        let (rx, ry, rz) = (0.1, -0.2, 0.7);
        let r = Rotation3::from_axis_angle(&Vector3::z_axis(), rz)
            * Rotation3::from_axis_angle(&Vector3::y_axis(), ry)
            * Rotation3::from_axis_angle(&Vector3::x_axis(), rx);
        let pose = BodyPose::from_isometry(Isometry3::from_parts(
            Vector3::new(1.0, 2.0, 3.0).into(),
            UnitQuaternion::from_rotation_matrix(&r),
        ));
        let x = pose.x_b;
        assert!((x[3] - rx).abs() < 1e-12 && (x[4] - ry).abs() < 1e-12);
        assert!((x[5] - rz).abs() < 1e-12 && x[2] == 3.0);
        assert!((pose.tilt() - (rx.cos() * ry.cos()).acos()).abs() < 1e-12);
    }

    #[test]
    fn euler_rates_match_finite_differences() {
        let a = [0.2, -0.3, 1.1];
        let rate = [0.5, -0.7, 0.9];
        let rot = |t: f64| {
            UnitQuaternion::from_euler_angles(
                a[0] + rate[0] * t,
                a[1] + rate[1] * t,
                a[2] + rate[2] * t,
            )
        };
        let h = 1e-6;
        // World angular velocity from the finite difference R(t+h)·R(t−h)ᵀ.
        let d = rot(h) * rot(-h).inverse();
        let omega = d.scaled_axis() / (2.0 * h);
        let r = euler_rates(a[0], a[1], a[2], &omega).unwrap();
        for k in 0..3 {
            assert!(
                (r[k] - rate[k]).abs() < 1e-6,
                "{k}: {} vs {}",
                r[k],
                rate[k]
            );
        }
        assert!(euler_rates(0.0, core::f64::consts::FRAC_PI_2, 0.0, &omega).is_none());
    }
}
