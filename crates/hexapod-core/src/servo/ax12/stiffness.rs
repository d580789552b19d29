//! The AX-12A position controller as a spring: the static joint stiffness of its compliance
//! law (ROBOTIS e-Manual, AX-12A, Compliance Slope; the Dynamixel RX-64 manual's example,
//! p. 27), the stiffness a stance-force model needs ([`crate::dynamics::Compliance`]).

use super::{RAD_PER_TICK, STALL_TORQUE};

/// The "representative value" (ticks) the firmware uses for a Compliance Slope register
/// value: the slope is quantised to 7 steps (AX-12A e-Manual): 0–3 → 2, 4–7 → 4, 8–15 → 8,
/// 16–31 → 16, 32–63 → 32, 64–127 → 64, 128–254 → 128.
pub const fn compliance_slope_steps(register: u8) -> f64 {
    match register {
        0..=3 => 2.0,
        4..=7 => 4.0,
        8..=15 => 8.0,
        16..=31 => 16.0,
        32..=63 => 32.0,
        64..=127 => 64.0,
        _ => 128.0,
    }
}

/// The factory Compliance Slope (registers 28 and 29): 32.
pub const FACTORY_COMPLIANCE_SLOPE: u8 = 32;

/// Static joint stiffness (N·m/rad) of the compliance law at slope register `register`: the
/// drive rises from punch to full over the slope's representative value in ticks, so the
/// output torque at rest grows by τ_stall / (steps · rad per tick) per radian of position
/// error beyond the compliance margin. Margin (1 tick) and punch (~3 % of the stall torque
/// at the factory values) make the real law affine with a small dead band; this is its slope.
/// At the factory slope 32: 1.5 N·m / (32 · 5.11 mrad) = 9.17 N·m/rad.
pub const fn position_stiffness(register: u8) -> f64 {
    STALL_TORQUE / (compliance_slope_steps(register) * RAD_PER_TICK)
}

/// [`position_stiffness`] at the factory Compliance Slope: 9.17 N·m/rad.
pub const FACTORY_STIFFNESS: f64 = position_stiffness(FACTORY_COMPLIANCE_SLOPE);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn factory_stiffness_is_stall_torque_over_the_slope() {
        // 1.5 N·m over 32 ticks of 300°/1024 each.
        let expected = 1.5 / (32.0 * (300.0 / 1024.0_f64).to_radians());
        assert!((FACTORY_STIFFNESS - expected).abs() < 1e-12);
        assert!((FACTORY_STIFFNESS - 9.167).abs() < 1e-3);
        // Steeper slope register, softer servo; quantised.
        assert!((position_stiffness(64) - 0.5 * FACTORY_STIFFNESS).abs() < 1e-12);
        assert_eq!(position_stiffness(40), FACTORY_STIFFNESS);
        assert_eq!(compliance_slope_steps(3), 2.0);
        assert_eq!(compliance_slope_steps(254), 128.0);
    }
}
