//! The AX-12A's geared DC motor: the linear speed–torque curve (an assumption: ROBOTIS
//! publishes only its endpoints, stall torque and no-load speed, AX-12A e-Manual).

/// Output torque (N·m) of the motor at drive duty `duty` (signed fraction of full drive) and
/// joint velocity `omega` (rad/s):
///
/// τ = τ_stall · (d − ω/ω₀).
///
/// At full duty this is the line through (0, τ_stall) and (ω₀, 0); the term −τ_stall·ω/ω₀ is
/// the back-EMF damping c·ω with c = τ_stall/ω₀, which the simulator integrates implicitly.
pub fn motor_torque(duty: f64, omega: f64, stall_torque: f64, no_load_speed: f64) -> f64 {
    stall_torque * (duty - omega / no_load_speed)
}

#[cfg(test)]
// Exact comparisons: the expected values are exact by construction.
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;

    use hexapod_core::servo::ax12::{NO_LOAD_SPEED as W0, STALL_TORQUE as STALL};

    #[test]
    fn speed_torque_curve_endpoints() {
        // Stall: 1.5 N·m at zero speed.
        assert_eq!(motor_torque(1.0, 0.0, STALL, W0), 1.5);
        assert_eq!(motor_torque(-1.0, 0.0, STALL, W0), -1.5);
        // No load: zero torque at 59 rpm = 6.178 rad/s.
        assert!(motor_torque(1.0, 6.178_465_552_059_927, STALL, W0).abs() < 1e-12);
        assert!(motor_torque(-1.0, -W0, STALL, W0).abs() < 1e-12);
        // Linear in between: half speed, half torque.
        assert!((motor_torque(1.0, 0.5 * W0, STALL, W0) - 0.75).abs() < 1e-12);
    }

    #[test]
    fn partial_duty_scales_the_no_load_speed_and_brakes_beyond_it() {
        assert!(motor_torque(0.5, 0.5 * W0, STALL, W0).abs() < 1e-12);
        assert!(motor_torque(0.5, W0, STALL, W0) < 0.0);
        assert!((motor_torque(0.0, 1.0, STALL, W0) + STALL / W0).abs() < 1e-12);
    }
}
