//! The AX-12A's register units and every conversion between raw values and SI (AX-12A
//! e-Manual, control table). [`Unit`] is the conversion a register declares
//! ([`super::Register::unit`]); the functions below are its common cases by name.

use super::{NO_LOAD_SPEED, STALL_TORQUE};
use crate::math::round;
use core::f64::consts::PI;

/// Position ticks at the centre of the range (150°): servo angle 0.
pub const CENTRE_TICKS: u16 = 512;
/// Largest position (ticks, 10 bits).
pub const MAX_TICKS: u16 = 1023;
/// Radians per position tick: 300° over 1024 ticks = 0.0051133 rad (the mapping of
/// Phoenix, rustypot and NUKE, 195.5696 ticks/rad).
pub const RAD_PER_TICK: f64 = 300.0 / 1024.0 * PI / 180.0;
/// rad/s per Moving/Present Speed unit: 0.111 rpm = 0.011624 rad/s (AX-12A e-Manual, Moving Speed).
pub const RAD_S_PER_SPEED_UNIT: f64 = 0.111 * 2.0 * PI / 60.0;
/// Direction bit of Present Speed and Present Load (bit 10; set = CW).
pub const DIRECTION_BIT: u16 = 0x400;
/// Magnitude mask of Present Speed and Present Load (bits 0-9); also full scale of the
/// torque registers (1023 = 100 % of the maximum torque).
pub const MAGNITUDE_MASK: u16 = 0x3FF;

/// A value that has no raw representation, or a raw value outside its register.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum UnitError {
    /// The value is NaN or infinite.
    #[error("{register} {value} is not finite")]
    NotFinite {
        /// The register (snake_case name) the value was meant for.
        register: &'static str,
        /// The value.
        value: f64,
    },
    /// The value rounds to a raw value outside the register's range.
    #[error("{register} {value} is outside [{min}, {max}]")]
    OutOfRange {
        /// The register (snake_case name).
        register: &'static str,
        /// The value (SI units of the register).
        value: f64,
        /// Smallest accepted value.
        min: f64,
        /// Largest accepted value.
        max: f64,
    },
    /// A raw value outside what the register holds.
    #[error("{register} raw value {raw} is outside [{min}, {max}]")]
    RawOutOfRange {
        /// The register (snake_case name).
        register: &'static str,
        /// The raw value.
        raw: u16,
        /// Smallest raw value.
        min: u16,
        /// Largest raw value.
        max: u16,
    },
}

/// How a register's raw value maps to SI.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unit {
    /// No physical unit (IDs, flags, bit masks, compliance ticks and slopes): SI = raw.
    Raw,
    /// Servo angle (rad, CCW positive): (raw − 512) · 300°/1024.
    Position,
    /// Speed magnitude (rad/s): raw · 0.111 rpm; raw 0 means "maximum, no speed control".
    MovingSpeed,
    /// Signed speed (rad/s): magnitude · 0.111 rpm, bit 10 set = CW (negative).
    PresentSpeed,
    /// Signed torque (N·m): magnitude/1023 of [`STALL_TORQUE`], bit 10 set = CW. ROBOTIS
    /// warns the load is inferred, not measured (AX-12A e-Manual, Present Load).
    PresentLoad,
    /// Fraction of the maximum torque: raw/1023 (about 0.1 % per unit).
    TorqueRatio,
    /// Volts: 0.1 V per unit.
    Decivolt,
    /// Degrees Celsius: 1 per unit.
    Celsius,
    /// Seconds: 2 µs per unit (Return Delay Time).
    ReturnDelay,
    /// Bits per second: 2 000 000 / (raw + 1).
    Baud,
}

impl Unit {
    /// True for the bit-10 direction encodings (Present Speed, Present Load).
    pub const fn is_signed(self) -> bool {
        matches!(self, Unit::PresentSpeed | Unit::PresentLoad)
    }

    /// The SI value of a continuous raw value `raw` (the signed magnitude for the bit-10
    /// encodings).
    pub fn si_of(self, raw: f64) -> f64 {
        match self {
            Unit::Raw | Unit::Celsius => raw,
            Unit::Position => (raw - f64::from(CENTRE_TICKS)) * RAD_PER_TICK,
            Unit::MovingSpeed | Unit::PresentSpeed => raw * RAD_S_PER_SPEED_UNIT,
            Unit::PresentLoad => raw / f64::from(MAGNITUDE_MASK) * STALL_TORQUE,
            Unit::TorqueRatio => raw / f64::from(MAGNITUDE_MASK),
            Unit::Decivolt => raw * 0.1,
            Unit::ReturnDelay => raw * 2e-6,
            Unit::Baud => 2_000_000.0 / (raw + 1.0),
        }
    }

    /// The continuous raw value (not rounded; signed magnitude for the bit-10 encodings) of
    /// the SI value `si`: the inverse of [`Unit::si_of`].
    pub fn raw_of(self, si: f64) -> f64 {
        match self {
            Unit::Raw | Unit::Celsius => si,
            Unit::Position => f64::from(CENTRE_TICKS) + si / RAD_PER_TICK,
            Unit::MovingSpeed | Unit::PresentSpeed => si / RAD_S_PER_SPEED_UNIT,
            Unit::PresentLoad => si / STALL_TORQUE * f64::from(MAGNITUDE_MASK),
            Unit::TorqueRatio => si * f64::from(MAGNITUDE_MASK),
            Unit::Decivolt => si / 0.1,
            Unit::ReturnDelay => si / 2e-6,
            Unit::Baud => 2_000_000.0 / si - 1.0,
        }
    }
}

/// Servo angle (rad, CCW positive, 0 at tick 512) of a position reading.
pub fn ticks_to_rad(ticks: u16) -> f64 {
    Unit::Position.si_of(f64::from(ticks))
}

/// Servo angle in (fractional) ticks: the inverse of [`ticks_to_rad`] without rounding.
pub fn rad_to_ticks_f64(angle: f64) -> f64 {
    Unit::Position.raw_of(angle)
}

/// The nearest Goal Position tick for servo angle `angle` (rad, 0 at tick 512).
///
/// # Errors
/// A non-finite angle, or one that rounds outside 0..=1023.
pub fn rad_to_ticks(angle: f64) -> Result<u16, UnitError> {
    super::GOAL_POSITION.to_raw(angle)
}

/// The position tick a potentiometer reads at `angle` (rad): the nearest tick, saturated at
/// the ends of the 300° range (a physical sensor cannot report more).
pub fn sense_ticks(angle: f64) -> u16 {
    round(rad_to_ticks_f64(angle)).clamp(0.0, f64::from(MAX_TICKS)) as u16
}

/// Signed magnitude of a bit-10 direction value: bit 10 set (CW) is negative.
pub fn signed_from_direction(raw: u16) -> i16 {
    let m = (raw & MAGNITUDE_MASK) as i16;
    if raw & DIRECTION_BIT != 0 { -m } else { m }
}

/// Bit-10 direction encoding of a signed magnitude (|value| saturates at 1023).
pub fn direction_from_signed(value: i16) -> u16 {
    let m = value.unsigned_abs().min(MAGNITUDE_MASK);
    if value < 0 { m | DIRECTION_BIT } else { m }
}

/// Bit-10 direction encoding of a signed value in register units: rounded to the nearest
/// unit, the magnitude saturated at 1023 (what the servo reports beyond its field).
pub fn direction_word(units: f64) -> u16 {
    let mag = round(units.abs()).min(f64::from(MAGNITUDE_MASK)) as u16;
    if units < 0.0 && mag > 0 {
        mag | DIRECTION_BIT
    } else {
        mag
    }
}

/// Present Speed (38) as an angular velocity (rad/s, CCW positive).
pub fn present_speed_to_rad_s(raw: u16) -> f64 {
    Unit::PresentSpeed.si_of(f64::from(signed_from_direction(raw)))
}

/// Present Speed (38) word of a joint velocity (rad/s): saturated at 1023 units, as the
/// servo reports it.
pub fn rad_s_to_present_speed(velocity: f64) -> u16 {
    direction_word(Unit::PresentSpeed.raw_of(velocity))
}

/// Moving Speed (32) for a speed magnitude (rad/s): 0 keeps the AX meaning "maximum, no speed
/// control"; any positive speed maps to the nearest unit but at least 1, so it never becomes
/// "maximum".
///
/// # Errors
/// A negative, non-finite or too large speed (one that rounds above 1023 units = 11.9 rad/s).
pub fn rad_s_to_moving_speed(speed: f64) -> Result<u16, UnitError> {
    super::MOVING_SPEED.to_raw(speed)
}

/// The speed limit (rad/s) a Moving Speed (32) value sets; 0 means the motor's no-load speed
/// [`NO_LOAD_SPEED`], and no setting exceeds it (AX-12A e-Manual, Moving Speed).
pub fn moving_speed_limit(raw: u16) -> f64 {
    let m = raw & MAGNITUDE_MASK;
    if m == 0 {
        NO_LOAD_SPEED
    } else {
        Unit::MovingSpeed.si_of(f64::from(m)).min(NO_LOAD_SPEED)
    }
}

/// Present Load (40) as a signed fraction of the maximum torque (−1..1, CCW positive).
pub fn load_fraction(raw: u16) -> f64 {
    f64::from(signed_from_direction(raw)) / f64::from(MAGNITUDE_MASK)
}

/// Present Load (40) word of a signed fraction of the maximum torque: 1023 = 100 %, the
/// magnitude saturated at 1023, as the servo reports it.
pub fn fraction_to_present_load(fraction: f64) -> u16 {
    direction_word(fraction * f64::from(MAGNITUDE_MASK))
}

/// Present Load (40) as a rough joint torque (N·m, CCW positive): the fraction times
/// [`STALL_TORQUE`]. ROBOTIS warns the load is inferred, not measured (AX-12A e-Manual, Present Load).
pub fn load_to_torque(raw: u16) -> f64 {
    load_fraction(raw) * STALL_TORQUE
}

/// Present Voltage (42) in volts.
pub fn voltage(raw: u8) -> f64 {
    Unit::Decivolt.si_of(f64::from(raw))
}

/// Return Delay Time (5) in seconds (2 µs per unit).
pub fn return_delay(raw: u8) -> f64 {
    Unit::ReturnDelay.si_of(f64::from(raw))
}
