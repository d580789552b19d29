//! The AX-12A's position controller and motor as a torque law: the compliance law (margin,
//! slope, punch; ROBOTIS e-Manual, AX-12A Compliance Slope; the Dynamixel RX-64 manual's
//! example, p. 27) driving the geared motor's linear speed–torque line (stall torque and
//! no-load speed, AX-12A e-Manual). The simulator's servo runs this law
//! (`hexapod-sim`'s `servo` module); [`ServoLaw::torque`] evaluates it for a goal and a
//! measured angle and speed, the torque model of [`crate::dynamics::StanceForces::Deflection`].

use super::{
    FACTORY_COMPLIANCE_SLOPE, MAGNITUDE_MASK, NO_LOAD_SPEED, STALL_TORQUE, compliance_slope_steps,
    sense_ticks,
};

/// One side (CW or CCW) of the compliance law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ComplianceSide {
    /// Dead band half-width (ticks).
    pub margin: f64,
    /// Ramp length from the margin edge to full drive (ticks, the representative value).
    pub slope: f64,
}

/// Drive duty (fraction of full drive, signed) for a position error `error` (ticks,
/// goal − present; positive means the goal lies CCW): the saturated P-law of the e-Manual,
///
/// d = 0 for |e| ≤ margin, else d = sign(e) · min(limit, punch + (|e| − margin)/slope),
///
/// with the CCW side's margin and slope for e > 0 and the CW side's for e < 0, `punch` and
/// `limit` as fractions of full drive (register/1023).
pub fn compliance_duty(
    error: f64,
    cw: ComplianceSide,
    ccw: ComplianceSide,
    punch: f64,
    limit: f64,
) -> f64 {
    let side = if error >= 0.0 { ccw } else { cw };
    let excess = error.abs() - side.margin;
    if excess <= 0.0 {
        return 0.0;
    }
    (punch + excess / side.slope).min(limit).copysign(error)
}

/// The output torque law of one AX-12A in joint mode: τ = τ_stall · d(e) − (τ_stall/ω₀) · ω,
/// the compliance duty d of the position error e = goal − present (both in whole ticks, as
/// the servo reads its Goal Position register and its potentiometer) on the motor's
/// speed–torque line, whose back-EMF term brakes the joint speed ω.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ServoLaw {
    /// CW side of the compliance law (ticks).
    pub cw: ComplianceSide,
    /// CCW side of the compliance law (ticks).
    pub ccw: ComplianceSide,
    /// Punch: the drive at the margin's edge (fraction of full drive).
    pub punch: f64,
    /// Torque Limit: the cap on the drive (fraction of full drive).
    pub limit: f64,
    /// Stall torque at full drive (N·m).
    pub stall_torque: f64,
    /// No-load speed at full drive (rad/s).
    pub no_load_speed: f64,
}

impl ServoLaw {
    /// The factory control table (margins 1 tick, slopes 32, Punch 32, Torque Limit 1023;
    /// AX-12A e-Manual) at 12 V (1.5 N·m stall, 59 rpm no load).
    pub const FACTORY: ServoLaw = ServoLaw {
        cw: FACTORY_SIDE,
        ccw: FACTORY_SIDE,
        punch: 32.0 / MAGNITUDE_MASK as f64,
        limit: 1.0,
        stall_torque: STALL_TORQUE,
        no_load_speed: NO_LOAD_SPEED,
    };

    /// The output torque (N·m, about the joint's +axis) for the goal `goal` and the measured
    /// angle `measured` (rad, each rounded to the servo's tick as its register and
    /// potentiometer do) at joint speed `speed` (rad/s).
    pub fn torque(&self, goal: f64, measured: f64, speed: f64) -> f64 {
        let error = f64::from(sense_ticks(goal)) - f64::from(sense_ticks(measured));
        let duty = compliance_duty(error, self.cw, self.ccw, self.punch, self.limit);
        self.stall_torque * (duty - speed / self.no_load_speed)
    }
}

impl Default for ServoLaw {
    /// [`ServoLaw::FACTORY`].
    fn default() -> Self {
        ServoLaw::FACTORY
    }
}

/// The factory values of either side: margin 1 tick (registers 26, 27), slope 32 (28, 29).
const FACTORY_SIDE: ComplianceSide = ComplianceSide {
    margin: 1.0,
    slope: compliance_slope_steps(FACTORY_COMPLIANCE_SLOPE),
};

#[cfg(test)]
mod tests {
    use super::*;
    use crate::servo::ax12::{FACTORY_STIFFNESS, RAD_PER_TICK};

    /// Hand-solved: 11 ticks of error is 10 beyond the margin, d = 32/1023 + 10/32.
    #[test]
    fn torque_at_rest_is_punch_plus_the_slope() {
        let law = ServoLaw::FACTORY;
        let goal = 11.0 * RAD_PER_TICK;
        let expected = 1.5 * (32.0 / 1023.0 + 10.0 / 32.0);
        assert!((law.torque(goal, 0.0, 0.0) - expected).abs() < 1e-12);
        assert!((law.torque(0.0, goal, 0.0) + expected).abs() < 1e-12);
        // Inside the dead band nothing, and the slope is the spring of `position_stiffness`.
        assert_eq!(law.torque(RAD_PER_TICK, 0.0, 0.0), 0.0);
        let step = law.torque(12.0 * RAD_PER_TICK, 0.0, 0.0) - law.torque(goal, 0.0, 0.0);
        assert!((step / RAD_PER_TICK - FACTORY_STIFFNESS).abs() < 1e-9);
    }

    /// The back-EMF term: the no-load speed at full drive gives zero torque, and a servo at
    /// its goal brakes a moving joint by τ_stall/ω₀ per rad/s.
    #[test]
    fn speed_brakes_on_the_motor_line() {
        let law = ServoLaw::FACTORY;
        let far = 200.0 * RAD_PER_TICK;
        assert!(law.torque(far, 0.0, NO_LOAD_SPEED).abs() < 1e-12);
        assert!((law.torque(0.0, 0.0, 2.0) + 2.0 * 1.5 / NO_LOAD_SPEED).abs() < 1e-12);
        // Saturated drive: the full stall torque.
        assert!((law.torque(-far, 0.0, 0.0) + 1.5).abs() < 1e-12);
    }

    /// The angles are read in whole ticks: a goal 0.4 tick off the measured angle is no error.
    #[test]
    fn angles_are_quantised_to_ticks() {
        let law = ServoLaw::FACTORY;
        let a = 0.3 * RAD_PER_TICK;
        assert_eq!(law.torque(a + 0.4 * RAD_PER_TICK, a, 0.0), 0.0);
        let five = law.torque(5.0 * RAD_PER_TICK, 0.0, 0.0);
        assert!((law.torque(5.2 * RAD_PER_TICK, -0.3 * RAD_PER_TICK, 0.0) - five).abs() < 1e-15);
    }
}
