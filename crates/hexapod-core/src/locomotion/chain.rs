//! The transform chain of paper §II-A, eqs (1) and (8)-(18), one function per equation.
//!
//! Frames: the global (world) frame gCS, z up; the body frame bCS; the gait frame T_tr (the
//! body as moved by the gait engine alone, horizontal). All transforms map child to parent
//! coordinates (T_gb maps body to world).

use super::PlanarDisplacement;
use crate::command::BodyPose;
use crate::terrain::Terrain;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

/// T_gb,0 of eq (1): the starting position SP (world, m) with the body level and facing +x.
pub fn start_transform(sp: &Vector3<f64>) -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::from(*sp), UnitQuaternion::identity())
}

/// Q_tr,i = δT_mov,i · δRotZ_g,i of eqs (10)-(12): the gait engine's motion in one tick.
pub fn gait_step(d: &PlanarDisplacement) -> Isometry3<f64> {
    let delta_t_mov = Translation3::new(d.x, d.y, 0.0); // (11)
    let delta_rot_z = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), d.rot_z); // (12)
    Isometry3::from_parts(delta_t_mov, delta_rot_z) // (10)
}

/// T_tr,i = T_tr,i−1 · Q_tr,i, eq (9).
pub fn accumulate_gait(t_tr_prev: &Isometry3<f64>, q_tr: &Isometry3<f64>) -> Isometry3<f64> {
    t_tr_prev * q_tr
}

/// Mov_i · RotZ_b,i · RotY_i · RotX_i of eq (8), with Mov of eq (13): the user-imposed body
/// pose relative to the terrain-compensated gait frame.
pub fn body_pose_transform(pose: &BodyPose) -> Isometry3<f64> {
    let mov = Translation3::from(pose.position); // (13)
    let rot = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), pose.yaw)
        * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), pose.pitch)
        * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), pose.roll);
    Isometry3::from_parts(mov, rot)
}

/// T_gb,i = T_tr,i · Q_ter,i · Mov_i · RotZ_b,i · RotY_i · RotX_i, eq (8); `pose` is
/// [`body_pose_transform`].
pub fn global_body(
    t_tr: &Isometry3<f64>,
    q_ter: &Isometry3<f64>,
    pose: &Isometry3<f64>,
) -> Isometry3<f64> {
    t_tr * q_ter * pose
}

/// Q_body,i = T_gb,i−1⁻¹ · T_gb,i, eq (14): the body motion of one tick in the previous body
/// frame.
pub fn body_motion(t_gb_prev: &Isometry3<f64>, t_gb: &Isometry3<f64>) -> Isometry3<f64> {
    t_gb_prev.inv_mul(t_gb)
}

/// Pushing-leg endpoint, eq (15): p_i = Q_body,i⁻¹ · p_i−1 (body frame, m). The foot stays
/// where it is in the world while the body moves by Q_body.
pub fn push_endpoint(q_body: &Isometry3<f64>, p_prev: &Vector3<f64>) -> Vector3<f64> {
    q_body
        .inverse_transform_point(&Point3::from(*p_prev))
        .coords
}

/// Swinging-leg endpoint in the world, eq (16):
/// T_tr,i · Q_ter,i · RotZ_g,i · T_mov,i · p_neu, with T_mov the gait displacement
/// (x_gait, y_gait, z_gait) and RotZ_g the rotation by `rot_z_gait` (rad).
pub fn swing_endpoint(
    t_tr: &Isometry3<f64>,
    q_ter: &Isometry3<f64>,
    rot_z_gait: f64,
    t_mov: &Vector3<f64>,
    p_neu: &Vector3<f64>,
) -> Point3<f64> {
    let rot_z_g = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), rot_z_gait);
    let displaced = rot_z_g * Point3::from(p_neu + t_mov);
    t_tr * q_ter * displaced
}

/// Terrain correction of a swinging endpoint, eq (17): z = z_gait + h(x, y) at the point's
/// world (x, y).
pub fn terrain_correction<T: Terrain + ?Sized>(
    p: &Point3<f64>,
    z_gait: f64,
    terrain: &T,
) -> Point3<f64> {
    Point3::new(p.x, p.y, z_gait + terrain.height(p.x, p.y))
}

/// World point to body frame, eq (18): p_bCS = T_gb,i⁻¹ · p_gCS (m).
pub fn world_to_body(t_gb: &Isometry3<f64>, p: &Point3<f64>) -> Vector3<f64> {
    t_gb.inverse_transform_point(p).coords
}
