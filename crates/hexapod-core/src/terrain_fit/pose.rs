//! The poses of the terrain fit: T_tr (eqs 9-12) and Q_ter (eqs 19-22), and the shoulder
//! points after reorientation (eq 23).

use crate::math;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

/// T_tr, eqs (9)-(12): the horizontal pose the gait engine alone gives the body. World
/// position (x, y), heading `yaw` about world z, and `height` SP_z of the body origin
/// above z = 0 (eq 1; the gait engine never changes it).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TrPose {
    /// World x (m).
    pub x: f64,
    /// World y (m).
    pub y: f64,
    /// Heading about world z (rad).
    pub yaw: f64,
    /// Body height SP_z (m), eq (1).
    pub height: f64,
}

impl TrPose {
    /// The fit's view of a gait frame T_tr (eq 9, world): its position, its heading (the
    /// z angle of R = Rz·Ry·Rx, eq (8)) and the body height SP_z (m).
    pub fn from_gait_frame(t_tr: &Isometry3<f64>, height: f64) -> Self {
        let p = t_tr.translation.vector;
        TrPose {
            x: p.x,
            y: p.y,
            yaw: t_tr.rotation.euler_angles().2,
            height,
        }
    }

    /// T_tr as a rigid transform (body frame to world).
    pub fn to_isometry(&self) -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::new(self.x, self.y, self.height),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), self.yaw),
        )
    }

    /// Whether every field is finite.
    pub fn is_finite(&self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.yaw.is_finite() && self.height.is_finite()
    }
}

/// The three degrees of freedom of Q_ter, eq (19): the z displacement δz_ter of D_ter
/// (eq 20), the rotation α_ter about the body y axis (eq 21, pitch; positive turns the nose
/// down) and the rotation β_ter about the body x axis (eq 22, roll; positive lowers the
/// right side).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TerrainPose {
    /// δz_ter (m), eq (20).
    pub dz: f64,
    /// α_ter (rad), eq (21).
    pub alpha: f64,
    /// β_ter (rad), eq (22).
    pub beta: f64,
}

impl TerrainPose {
    /// Q_ter = identity: flat ground, or the fit switched off.
    pub const IDENTITY: TerrainPose = TerrainPose {
        dz: 0.0,
        alpha: 0.0,
        beta: 0.0,
    };

    /// Q_ter as a rigid transform, eq (19).
    pub fn q_ter(&self) -> Isometry3<f64> {
        q_ter(self)
    }

    /// Tilt of the body z axis from the vertical (rad): acos(cos α · cos β).
    pub fn tilt(&self) -> f64 {
        math::acos((math::cos(self.alpha) * math::cos(self.beta)).clamp(-1.0, 1.0))
    }

    /// Whether every field is finite.
    pub fn is_finite(&self) -> bool {
        self.dz.is_finite() && self.alpha.is_finite() && self.beta.is_finite()
    }
}

/// D_ter, eq (20): translation by δz along the z axis of T_tr (world z).
pub fn d_ter(dz: f64) -> Isometry3<f64> {
    Isometry3::translation(0.0, 0.0, dz)
}

/// RotY_ter, eq (21): rotation by α about the body y axis.
pub fn rot_y_ter(alpha: f64) -> UnitQuaternion<f64> {
    UnitQuaternion::from_axis_angle(&Vector3::y_axis(), alpha)
}

/// RotX_ter, eq (22): rotation by β about the body x axis.
pub fn rot_x_ter(beta: f64) -> UnitQuaternion<f64> {
    UnitQuaternion::from_axis_angle(&Vector3::x_axis(), beta)
}

/// Q_ter = D_ter · RotY_ter · RotX_ter, eq (19); with α = β = 0 it is eq (58).
pub fn q_ter(p: &TerrainPose) -> Isometry3<f64> {
    d_ter(p.dz)
        * Isometry3::from_parts(
            Translation3::identity(),
            rot_y_ter(p.alpha) * rot_x_ter(p.beta),
        )
}

/// T_tr with its heading's sine and cosine precomputed: the per-solve constant of eq (23).
#[derive(Clone, Copy, Debug)]
pub(crate) struct TrFrame {
    pub x: f64,
    pub y: f64,
    pub height: f64,
    pub cos_yaw: f64,
    pub sin_yaw: f64,
}

impl From<&TrPose> for TrFrame {
    fn from(t: &TrPose) -> Self {
        let (s, c) = math::sin_cos(t.yaw);
        TrFrame {
            x: t.x,
            y: t.y,
            height: t.height,
            cos_yaw: c,
            sin_yaw: s,
        }
    }
}

impl TrFrame {
    /// World (x, y) of a horizontal offset (vx, vy) expressed in the T_tr frame.
    #[inline]
    pub fn world_xy(&self, vx: f64, vy: f64) -> (f64, f64) {
        (
            self.x + self.cos_yaw * vx - self.sin_yaw * vy,
            self.y + self.sin_yaw * vx + self.cos_yaw * vy,
        )
    }

    /// A T_tr-frame direction (vx, vy) rotated into the world.
    #[inline]
    pub fn world_dir(&self, vx: f64, vy: f64) -> (f64, f64) {
        (
            self.cos_yaw * vx - self.sin_yaw * vy,
            self.sin_yaw * vx + self.cos_yaw * vy,
        )
    }
}

/// The trigonometric unknowns of eq (25): a = δz, b = sin α, c = cos β, d = cos α,
/// e = sin β. The paper's solver moves them independently (the constraints b² + d² = 1,
/// c² + e² = 1 enter through the Lagrangian, eq 26).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Trig {
    pub a: f64,
    pub b: f64,
    pub c: f64,
    pub d: f64,
    pub e: f64,
}

impl Trig {
    /// Eq (25) at a pose.
    pub fn from_pose(p: &TerrainPose) -> Self {
        let (b, d) = math::sin_cos(p.alpha);
        let (e, c) = math::sin_cos(p.beta);
        Trig {
            a: p.dz,
            b,
            c,
            d,
            e,
        }
    }

    /// RotY_ter · RotX_ter applied to a body-frame point p_j (eqs 21-22 in terms of eq 25):
    /// (d·x + b·(y·e + z·c), y·c − z·e, −b·x + d·(y·e + z·c)).
    #[inline]
    pub fn rotate(&self, p: &Vector3<f64>) -> Vector3<f64> {
        let wz = p.y * self.e + p.z * self.c;
        Vector3::new(
            self.d * p.x + self.b * wz,
            p.y * self.c - p.z * self.e,
            -self.b * p.x + self.d * wz,
        )
    }
}

/// Eq (23): world position of the body-frame point `p` (a shoulder) after T_tr · D_ter ·
/// RotY_ter · RotX_ter, with the rotation given by the eq (25) unknowns.
#[inline]
pub(crate) fn shoulder_world(frame: &TrFrame, t: &Trig, p: &Vector3<f64>) -> Vector3<f64> {
    let v = t.rotate(p);
    let (x, y) = frame.world_xy(v.x, v.y);
    Vector3::new(x, y, frame.height + t.a + v.z)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq23_matches_the_transform_chain() {
        let tr = TrPose {
            x: 0.3,
            y: -0.2,
            yaw: 0.7,
            height: 0.1,
        };
        let pose = TerrainPose {
            dz: 0.02,
            alpha: -0.3,
            beta: 0.15,
        };
        let p = Vector3::new(0.12, 0.06, -0.01);
        let chain = tr.to_isometry() * pose.q_ter() * nalgebra::Point3::from(p);
        let fast = shoulder_world(&TrFrame::from(&tr), &Trig::from_pose(&pose), &p);
        assert!((chain.coords - fast).norm() < 1e-15, "{chain} vs {fast}");
        // Positive α lowers the nose, positive β lowers the right (−y) side.
        let nose = TerrainPose {
            alpha: 0.1,
            ..TerrainPose::IDENTITY
        }
        .q_ter()
            * nalgebra::Point3::new(1.0, 0.0, 0.0);
        assert!(nose.z < 0.0);
        let right = TerrainPose {
            beta: 0.1,
            ..TerrainPose::IDENTITY
        }
        .q_ter()
            * nalgebra::Point3::new(0.0, -1.0, 0.0);
        assert!(right.z < 0.0);
        assert!((pose.tilt() - (0.3f64.cos() * 0.15f64.cos()).acos()).abs() < 1e-15);
        let t = Trig::from_pose(&pose);
        assert!(
            (t.b * t.b + t.d * t.d - 1.0).abs() < 1e-15
                && (t.c * t.c + t.e * t.e - 1.0).abs() < 1e-15
        );
    }
}
