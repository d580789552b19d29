//! The planar motion the gait engine commands: the per-tick increments δx_gait, δy_gait,
//! δrot_z_gait of eqs (11)-(12), and the swing displacements of eq (16).

use crate::command::Twist;
use crate::math;

/// A planar rigid displacement: translate by (x, y) in the current frame, then rotate by
/// `rot_z` about the new z axis. As a gait increment it is Q_tr = δT_mov · δRotZ_g,
/// eq (10).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PlanarDisplacement {
    /// x translation (m).
    pub x: f64,
    /// y translation (m).
    pub y: f64,
    /// Rotation about z (rad).
    pub rot_z: f64,
}

/// The displacement of the gait frame after holding `twist` for `t` seconds (t may be
/// negative): the exact exponential of the planar twist, so the increments of any tick
/// length compose to the same motion (rate independence):
/// rot_z = ω t and (x, y) = V(ω t) · (v_x, v_y) t with V(θ) = [[sin θ/θ, −(1 − cos θ)/θ],
/// [(1 − cos θ)/θ, sin θ/θ]]. Used for δx_gait, δy_gait, δrot_z_gait of (11)-(12).
pub fn gait_increment(twist: &Twist, t: f64) -> PlanarDisplacement {
    let theta = twist.yaw_rate * t;
    let (a, b) = if theta.abs() < 1e-4 {
        // Series of sin θ/θ and (1 − cos θ)/θ; the first omitted terms are below 1e-17.
        let t2 = theta * theta;
        (1.0 - t2 / 6.0, theta / 2.0 * (1.0 - t2 / 12.0))
    } else {
        let (s, c) = math::sin_cos(theta);
        (s / theta, (1.0 - c) / theta)
    };
    let (vx, vy) = (twist.vx * t, twist.vy * t);
    PlanarDisplacement {
        x: a * vx - b * vy,
        y: b * vx + a * vy,
        rot_z: theta,
    }
}

/// The swing displacement of eq (16) for a swing target: RotZ_g · T_mov equal to the gait
/// displacement `d` (translate, then rotate). Returns (rot_z_gait, x_gait, y_gait) with
/// RotZ_g(rot_z) · T_mov(x, y) = T(d.x, d.y) · RotZ(d.rot_z).
pub fn swing_displacement(d: &PlanarDisplacement) -> (f64, f64, f64) {
    let (s, c) = math::sin_cos(d.rot_z);
    // T_mov = RotZ(−rot) · (d.x, d.y).
    (d.rot_z, c * d.x + s * d.y, -s * d.x + c * d.y)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Isometry3, Vector3};

    fn iso(d: &PlanarDisplacement) -> Isometry3<f64> {
        Isometry3::new(Vector3::new(d.x, d.y, 0.0), Vector3::z() * d.rot_z)
    }

    #[test]
    fn increments_compose_exactly() {
        for twist in [
            Twist::new(0.05, 0.0, 0.0),
            Twist::new(0.0, 0.0, 0.7),
            Twist::new(0.04, -0.03, -0.5),
            Twist::new(0.04, 0.02, 1e-7),
        ] {
            let whole = iso(&gait_increment(&twist, 0.9));
            let mut parts = Isometry3::identity();
            for _ in 0..90 {
                parts *= iso(&gait_increment(&twist, 0.01));
            }
            assert!((whole.translation.vector - parts.translation.vector).norm() < 1e-15 * 90.0);
            assert!(whole.rotation.angle_to(&parts.rotation) < 1e-13);
        }
    }

    #[test]
    fn increment_matches_numerical_integration_of_the_twist() {
        let twist = Twist::new(0.05, 0.02, 0.8);
        let d = gait_increment(&twist, 1.3);
        // Midpoint integration of ṗ = R(ωt) v with 1e5 steps.
        let n = 100_000;
        let h = 1.3 / f64::from(n);
        let (mut x, mut y) = (0.0, 0.0);
        for k in 0..n {
            let th = twist.yaw_rate * (f64::from(k) + 0.5) * h;
            let (s, c) = math::sin_cos(th);
            x += (c * twist.vx - s * twist.vy) * h;
            y += (s * twist.vx + c * twist.vy) * h;
        }
        assert!(
            (d.x - x).abs() < 1e-10 && (d.y - y).abs() < 1e-10,
            "{d:?} {x} {y}"
        );
        assert!((d.rot_z - 1.04).abs() < 1e-15);
    }

    #[test]
    fn swing_displacement_reorders_translation_and_rotation() {
        let d = PlanarDisplacement {
            x: 0.02,
            y: -0.01,
            rot_z: 0.3,
        };
        let (rot, x, y) = swing_displacement(&d);
        let lhs = Isometry3::rotation(Vector3::z() * rot) * Isometry3::translation(x, y, 0.0);
        let rhs = iso(&d);
        assert!((lhs.translation.vector - rhs.translation.vector).norm() < 1e-16);
        assert!(lhs.rotation.angle_to(&rhs.rotation) < 1e-15);
    }
}
