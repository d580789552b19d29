//! The AX-12A position controller: compliance margin, slope and punch (ROBOTIS
//! e-Manual, AX-12A Compliance Slope; the Dynamixel RX-64 manual's example, p. 27).

use hexapod_core::servo::ax12;

// The law itself lives with the AX-12A's other constants, where the torque model reads it too.
pub use ax12::{ComplianceSide, compliance_duty};

/// The "representative value" (ticks) the firmware uses for a Compliance Slope register
/// value ([`ax12::compliance_slope_steps`]: quantised to 7 steps, AX-12A e-Manual).
pub fn slope_steps(register: u8) -> f64 {
    ax12::compliance_slope_steps(register)
}

#[cfg(test)]
// Exact comparisons: the expected values are exact by construction.
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;

    const SIDE: ComplianceSide = ComplianceSide {
        margin: 1.0,
        slope: 32.0,
    };

    #[test]
    fn slope_is_quantised_to_seven_steps() {
        let cases = [
            (0u8, 2.0),
            (3, 2.0),
            (4, 4.0),
            (7, 4.0),
            (8, 8.0),
            (15, 8.0),
            (16, 16.0),
            (31, 16.0),
            (32, 32.0),
            (63, 32.0),
            (64, 64.0),
            (127, 64.0),
            (128, 128.0),
            (254, 128.0),
        ];
        for (reg, steps) in cases {
            assert_eq!(slope_steps(reg), steps, "register {reg}");
        }
    }

    /// The RX-64 manual's worked example (p. 27): goal 512, slope 16, margin 5, punch 10.
    /// Full torque up to 491 (= 512 − 16 − 5), a ramp down to punch from 491 to 507, nothing
    /// from 507 to 517.
    #[test]
    fn rx64_worked_example() {
        let side = ComplianceSide {
            margin: 5.0,
            slope: 16.0,
        };
        let punch = 10.0 / 1023.0;
        let duty = |present: f64| compliance_duty(512.0 - present, side, side, punch, 1.0);
        assert_eq!(duty(200.0), 1.0);
        // From 491 on the drive is below full and falls linearly to punch at 507.
        assert!((duty(491.0) - (punch + 16.0 / 16.0).min(1.0)).abs() < 1e-12);
        assert!(duty(495.0) < 1.0);
        assert!((duty(499.0) - (punch + 8.0 / 16.0)).abs() < 1e-12);
        assert!((duty(506.999) - punch).abs() < 1e-3);
        for p in [507.0, 510.0, 512.0, 515.0, 517.0] {
            assert_eq!(duty(p), 0.0, "present {p}");
        }
        assert!((duty(518.0) + (punch + 1.0 / 16.0)).abs() < 1e-12);
        assert_eq!(duty(900.0), -1.0);
    }

    #[test]
    fn limit_caps_the_drive_and_sides_are_separate() {
        let stiff = ComplianceSide {
            margin: 0.0,
            slope: 2.0,
        };
        assert_eq!(compliance_duty(100.0, SIDE, SIDE, 0.03, 0.4), 0.4);
        assert_eq!(compliance_duty(-100.0, SIDE, SIDE, 0.03, 0.4), -0.4);
        // CCW errors use the CCW side, CW errors the CW side.
        assert!((compliance_duty(1.0, SIDE, stiff, 0.0, 1.0) - 0.5).abs() < 1e-12);
        assert_eq!(compliance_duty(-1.0, SIDE, stiff, 0.0, 1.0), 0.0);
        // Punch larger than the limit is capped too.
        assert_eq!(compliance_duty(2.0, SIDE, SIDE, 0.5, 0.2), 0.2);
        assert_eq!(compliance_duty(5.0, SIDE, SIDE, 0.0, 0.0), 0.0);
    }
}
