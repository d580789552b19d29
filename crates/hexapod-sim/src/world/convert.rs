//! Conversions between rapier's f32 glam types and the f64 nalgebra types of the API.
//!
//! rapier3d 0.36 is f32 (`Real = f32`, glam `Vec3`/`Quat`/`Pose3`); every public value of
//! this crate is f64 nalgebra, as in `hexapod-core`. The narrowing happens here only.

use hexapod_core::{Isometry3, UnitQuaternion, Vector3};
use nalgebra::{Quaternion, Translation3};
use rapier3d::math::{Pose, Rotation, Vector};

/// f64 vector of a rapier vector.
pub fn to_na(v: Vector) -> Vector3<f64> {
    Vector3::new(f64::from(v.x), f64::from(v.y), f64::from(v.z))
}

/// Rapier vector of an f64 vector (narrowed to f32).
pub fn to_rapier(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x as f32, v.y as f32, v.z as f32)
}

/// f64 unit quaternion of a rapier rotation.
pub fn rot_to_na(q: Rotation) -> UnitQuaternion<f64> {
    UnitQuaternion::new_normalize(Quaternion::new(
        f64::from(q.w),
        f64::from(q.x),
        f64::from(q.y),
        f64::from(q.z),
    ))
}

/// Rapier rotation of an f64 unit quaternion.
pub fn rot_to_rapier(q: &UnitQuaternion<f64>) -> Rotation {
    Rotation::from_xyzw(q.i as f32, q.j as f32, q.k as f32, q.w as f32).normalize()
}

/// f64 isometry of a rapier pose.
pub fn pose_to_na(p: &Pose) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::from(to_na(p.translation)),
        rot_to_na(p.rotation),
    )
}

/// Rapier pose of an f64 isometry.
pub fn pose_to_rapier(iso: &Isometry3<f64>) -> Pose {
    Pose::from_parts(
        to_rapier(&iso.translation.vector),
        rot_to_rapier(&iso.rotation),
    )
}

#[cfg(test)]
// Exact comparisons: the expected values are exact by construction.
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;

    #[test]
    fn round_trips_within_f32_precision() {
        let iso = Isometry3::from_parts(
            Translation3::new(0.1, -0.2, 0.3),
            UnitQuaternion::from_euler_angles(0.1, -0.4, 2.0),
        );
        let back = pose_to_na(&pose_to_rapier(&iso));
        assert!((back.translation.vector - iso.translation.vector).norm() < 1e-7);
        assert!(back.rotation.angle_to(&iso.rotation) < 1e-6);
        // The rotation acts the same way in both libraries.
        let p = Vector3::new(0.3, 0.5, -0.7);
        let a = iso.transform_vector(&p);
        let b = to_na(pose_to_rapier(&iso).rotation * to_rapier(&p));
        assert!((a - b).norm() < 1e-6);
    }
}
