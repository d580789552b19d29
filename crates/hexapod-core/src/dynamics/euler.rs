//! The body orientation R = Rz·Ry·Rx of (8)/(41) and the Euler-rate map Ψ of (48).

use crate::math;
use nalgebra::{Matrix3, Matrix6, Vector3};

/// Rotation and Euler-rate maps of the body at Euler angles (rot_x, rot_y, rot_z).
///
/// ω_world = `rate_world` · [rot_ẋ, rot_ẏ, rot_ż] and ω_body = Rᵀ ω_world =
/// `rate_body` · [rot_ẋ, rot_ẏ, rot_ż] (rad/s). Both are singular at cos(rot_y) = 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EulerMap {
    /// R = Rz(rot_z)·Ry(rot_y)·Rx(rot_x): body axes in world coordinates, eq (8) and the
    /// rotation part of T_trbody (41).
    pub rotation: Matrix3<f64>,
    /// E_b with ω_body = E_b η̇: columns e_x, Rxᵀ e_y, Rxᵀ Ryᵀ e_z.
    pub rate_body: Matrix3<f64>,
    /// E_w = R E_b with ω_world = E_w η̇: columns Rz Ry e_x, Rz e_y, e_z.
    pub rate_world: Matrix3<f64>,
}

impl EulerMap {
    /// The maps at Euler angles `eta` = (rot_x, rot_y, rot_z) (rad).
    pub fn new(eta: &Vector3<f64>) -> Self {
        let (sa, ca) = math::sin_cos(eta.x);
        let (sb, cb) = math::sin_cos(eta.y);
        let (sc, cc) = math::sin_cos(eta.z);
        #[rustfmt::skip]
        let rotation = Matrix3::new(
            cc * cb, cc * sb * sa - sc * ca, cc * sb * ca + sc * sa,
            sc * cb, sc * sb * sa + cc * ca, sc * sb * ca - cc * sa,
            -sb,     cb * sa,                cb * ca,
        );
        #[rustfmt::skip]
        let rate_body = Matrix3::new(
            1.0, 0.0, -sb,
            0.0, ca,  sa * cb,
            0.0, -sa, ca * cb,
        );
        #[rustfmt::skip]
        let rate_world = Matrix3::new(
            cc * cb, -sc, 0.0,
            sc * cb, cc,  0.0,
            -sb,     0.0, 1.0,
        );
        EulerMap {
            rotation,
            rate_body,
            rate_world,
        }
    }

    /// Ė_b η̇: the part of the body angular acceleration that the Euler-angle rates `eta_d`
    /// (rad/s) produce on their own, so that ω̇_body = E_b η̈ + Ė_b η̇ (rad/s²).
    pub fn rate_body_dot_times(eta: &Vector3<f64>, eta_d: &Vector3<f64>) -> Vector3<f64> {
        let (sa, ca) = math::sin_cos(eta.x);
        let (sb, cb) = math::sin_cos(eta.y);
        let (ad, bd, cd) = (eta_d.x, eta_d.y, eta_d.z);
        // d/dt of the columns (0, ca, -sa) and (-sb, sa cb, ca cb).
        Vector3::new(
            -cb * bd * cd,
            -sa * ad * bd + (ca * cb * ad - sa * sb * bd) * cd,
            -ca * ad * bd + (-sa * cb * ad - ca * sb * bd) * cd,
        )
    }

    /// Ψ of (48): maps Ẋ_b = [ẋ, ẏ, ż, rot_ẋ, rot_ẏ, rot_ż] to the body twist
    /// [v_body; ω_body] = [Rᵀ ṗ; E_b η̇] (body-frame linear velocity of the body origin, m/s,
    /// and angular velocity, rad/s).
    pub fn psi(&self) -> Matrix6<f64> {
        let mut psi = Matrix6::zeros();
        psi.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&self.rotation.transpose());
        psi.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.rate_body);
        psi
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Rotation3;

    fn eta() -> Vector3<f64> {
        Vector3::new(0.3, -0.7, 2.1)
    }

    #[test]
    fn rotation_is_rz_ry_rx() {
        let e = eta();
        let r = Rotation3::from_axis_angle(&Vector3::z_axis(), e.z)
            * Rotation3::from_axis_angle(&Vector3::y_axis(), e.y)
            * Rotation3::from_axis_angle(&Vector3::x_axis(), e.x);
        assert!((EulerMap::new(&e).rotation - r.matrix()).norm() < 1e-15);
    }

    /// Ṙ Rᵀ = ω̂_world, with Ṙ by central differences along a constant Euler rate.
    #[test]
    fn rate_maps_match_finite_differences_of_r() {
        let (e, ed) = (eta(), Vector3::new(0.4, -1.3, 0.9));
        let h = 1e-6;
        let rp = EulerMap::new(&(e + ed * h)).rotation;
        let rm = EulerMap::new(&(e - ed * h)).rotation;
        let m = EulerMap::new(&e);
        let w_hat = (rp - rm) / (2.0 * h) * m.rotation.transpose();
        let w = Vector3::new(w_hat[(2, 1)], w_hat[(0, 2)], w_hat[(1, 0)]);
        assert!(
            (w - m.rate_world * ed).norm() < 1e-9,
            "{w} vs {}",
            m.rate_world * ed
        );
        assert!((m.rotation.transpose() * w - m.rate_body * ed).norm() < 1e-9);
        assert!((m.rotation * m.rate_body - m.rate_world).norm() < 1e-15);
    }

    #[test]
    fn rate_body_dot_matches_finite_differences() {
        let (e, ed) = (eta(), Vector3::new(0.4, -1.3, 0.9));
        let h = 1e-6;
        let d = (EulerMap::new(&(e + ed * h)).rate_body - EulerMap::new(&(e - ed * h)).rate_body)
            / (2.0 * h);
        let exact = EulerMap::rate_body_dot_times(&e, &ed);
        assert!((d * ed - exact).norm() < 1e-8, "{} vs {exact}", d * ed);
    }
}
