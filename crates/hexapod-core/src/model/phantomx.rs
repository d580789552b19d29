//! The built-in PhantomX AX Metal Hexapod Mark II, equal to `robots/phantomx_mk2.urdf`.
//!
//! Values and their sources are documented in the URDF's header comment; a test checks that
//! the two agree. Geometry: KurtE's Phoenix V2 (KurtE/Arduino_Phoenix_Parts,
//! `Phoenix/PhantomX_V2_Commander_AX12_Stock/Hex_Cfg.h`); limits: hase111111's Mk-2
//! (hase111111/gait-generation-by-graph-search, `DesignLab/phantomx_mk2_const.h`); masses: the
//! estimated budget of the URDF.

use super::{HexapodModel, Inertial, JointLimit, LegModel, Stance};
use crate::leg::{LegId, PerLeg};
use crate::servo::ax12;
use core::f64::consts::PI;
use nalgebra::Vector3;

/// Coxa length l_c (m).
pub const COXA_LENGTH: f64 = 0.052;
/// Femur length l_f (m).
pub const FEMUR_LENGTH: f64 = 0.066;
/// Tibia length l_t (m).
pub const TIBIA_LENGTH: f64 = 0.133;

const fn deg(d: f64) -> f64 {
    d * PI / 180.0
}

/// Coxa mount (x_j, y_j) in m and mount angle ε in degrees, per leg.
const MOUNTS: [(f64, f64, f64); 6] = [
    (0.120, 0.060, 45.0),
    (0.0, 0.100, 90.0),
    (-0.120, 0.060, 135.0),
    (0.120, -0.060, -45.0),
    (0.0, -0.100, -90.0),
    (-0.120, -0.060, -135.0),
];

fn limit(lower_deg: f64, upper_deg: f64) -> JointLimit {
    JointLimit {
        lower: deg(lower_deg),
        upper: deg(upper_deg),
        velocity: ax12::NO_LOAD_SPEED,
        effort: ax12::STALL_TORQUE,
    }
}

fn leg(id: LegId) -> LegModel {
    let (x, y, eps) = MOUNTS[id.index()];
    LegModel {
        id,
        mount: Vector3::new(x, y, 0.0),
        epsilon: deg(eps),
        coxa_length: COXA_LENGTH,
        femur_length: FEMUR_LENGTH,
        tibia_length: TIBIA_LENGTH,
        links: [
            Inertial::solid_box(
                0.0746,
                Vector3::new(0.040, 0.0, -0.004),
                Vector3::new(0.052, 0.040, 0.034),
            ),
            Inertial::solid_box(
                0.0796,
                Vector3::new(0.050, 0.0, 0.003),
                Vector3::new(0.066, 0.040, 0.034),
            ),
            Inertial::solid_box(
                0.0350,
                Vector3::new(0.053, 0.0, -0.006),
                Vector3::new(0.133, 0.030, 0.020),
            ),
        ],
        limits: [limit(-81.0, 81.0), limit(-99.0, 105.0), limit(-25.5, 145.0)],
    }
}

impl HexapodModel {
    /// The built-in PhantomX AX Metal Hexapod Mark II with the default [`Stance`]; equal to
    /// `robots/phantomx_mk2.urdf`.
    pub fn phantomx() -> HexapodModel {
        HexapodModel {
            legs: PerLeg::from_fn(leg),
            body: Inertial::solid_box(
                0.800,
                Vector3::new(-0.004, 0.0, 0.006),
                Vector3::new(0.26, 0.15, 0.045),
            ),
            stance: Stance::default(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtin_model_is_valid_and_near_two_kilograms() {
        let m = HexapodModel::phantomx();
        super::super::validate::validate(&m).expect("built-in model validates");
        assert!(
            (m.total_mass() - 1.9352).abs() < 1e-12,
            "{}",
            m.total_mass()
        );
    }
}
