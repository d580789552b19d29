//! The AX-12A control table: each register declared once, with its address, size, access,
//! area, range, factory value and unit (AX-12A e-Manual, control table; ranges from the AX-12
//! manual, p. 18), and the typed conversions [`Register::to_raw`] / [`Register::from_raw`].

use super::baud::register_of_baud;
use super::units::{DIRECTION_BIT, MAGNITUDE_MASK, MAX_TICKS, Unit, UnitError};
use crate::math::round;

/// Whether a register can be written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Access {
    /// Read only.
    Read,
    /// Read and write.
    ReadWrite,
}

/// Where a register lives.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Area {
    /// Persistent; ~6 ms per byte written of servo silence afterwards (USB2AX notes).
    Eeprom,
    /// Reset at power-on.
    Ram,
}

/// One entry of the control table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Register {
    /// Start address.
    pub address: u8,
    /// Size in bytes (1 or 2; 2-byte values are little-endian).
    pub size: u8,
    /// snake_case name, as used on the command line.
    pub name: &'static str,
    /// Read only or read/write.
    pub access: Access,
    /// EEPROM or RAM.
    pub area: Area,
    /// Inclusive write range (raw), for writable registers (AX-12 manual, p. 18).
    pub range: (u16, u16),
    /// Factory value of the AX-12A (AX-12A e-Manual), if it has a fixed one.
    pub default: Option<u16>,
    /// How the raw value maps to SI.
    pub unit: Unit,
}

impl Register {
    /// True if `value` is inside the write range.
    pub const fn accepts(&self, value: u16) -> bool {
        value >= self.range.0 && value <= self.range.1
    }

    /// Inclusive range of raw values the register holds: the write range of a writable
    /// register; of a read-only one, its field (10 bits for Present Position, 11 for the
    /// bit-10 direction words, else the whole byte or word).
    pub const fn values(&self) -> (u16, u16) {
        match (self.access, self.unit) {
            (Access::ReadWrite, _) => self.range,
            (Access::Read, Unit::Position) => (0, MAX_TICKS),
            (Access::Read, Unit::PresentSpeed | Unit::PresentLoad) => {
                (0, DIRECTION_BIT | MAGNITUDE_MASK)
            }
            (Access::Read, _) if self.size == 1 => (0, u8::MAX as u16),
            (Access::Read, _) => (0, u16::MAX),
        }
    }

    /// The SI values that round into [`Register::values`]: from half a unit below the
    /// lowest raw value to half a unit above the highest (0 at the low end of Moving Speed,
    /// ±1023.5 units for the direction words).
    pub fn si_range(&self) -> (f64, f64) {
        let (lo, hi) = self.values();
        let (lo, hi) = (f64::from(lo), f64::from(hi));
        let half = f64::from(MAGNITUDE_MASK) + 0.5;
        let (a, b) = match self.unit {
            _ if self.unit.is_signed() => (-half, half),
            Unit::MovingSpeed => (0.0, hi + 0.5),
            _ => (lo - 0.5, hi + 0.5),
        };
        let (a, b) = (self.unit.si_of(a), self.unit.si_of(b));
        (a.min(b), a.max(b))
    }

    /// The SI value of the raw value `raw` (the unit's [`Unit::si_of`]; bit 10 gives the
    /// sign of the direction words).
    ///
    /// # Errors
    /// [`UnitError::RawOutOfRange`] naming the register if `raw` is outside
    /// [`Register::values`].
    pub fn from_raw(&self, raw: u16) -> Result<f64, UnitError> {
        let (min, max) = self.values();
        if raw < min || raw > max {
            return Err(UnitError::RawOutOfRange {
                register: self.name,
                raw,
                min,
                max,
            });
        }
        Ok(if self.unit.is_signed() {
            self.unit
                .si_of(f64::from(super::units::signed_from_direction(raw)))
        } else {
            self.unit.si_of(f64::from(raw))
        })
    }

    /// The raw value nearest the SI value `si`. Never clamps: a value that rounds outside
    /// [`Register::values`] is an error. Two documented rules of the AX: Moving Speed 0 means
    /// "maximum, no speed control", so a positive speed maps to at least 1 unit; Baud Rate
    /// takes the nearest standard value within 3 % ([`register_of_baud`]).
    ///
    /// # Errors
    /// [`UnitError::NotFinite`] or [`UnitError::OutOfRange`], naming the register and the
    /// value.
    pub fn to_raw(&self, si: f64) -> Result<u16, UnitError> {
        if !si.is_finite() {
            return Err(UnitError::NotFinite {
                register: self.name,
                value: si,
            });
        }
        let out_of_range = || {
            let (min, max) = self.si_range();
            UnitError::OutOfRange {
                register: self.name,
                value: si,
                min,
                max,
            }
        };
        let (lo, hi) = self.values();
        match self.unit {
            Unit::Baud => {
                if !(1.0..=f64::from(u32::MAX)).contains(&si) {
                    return Err(out_of_range());
                }
                register_of_baud(round(si) as u32).map(u16::from)
            }
            Unit::MovingSpeed if si == 0.0 => Ok(0),
            Unit::MovingSpeed if si < 0.0 => Err(out_of_range()),
            Unit::MovingSpeed => {
                let units = round(self.unit.raw_of(si)).max(1.0);
                if units > f64::from(hi) {
                    return Err(out_of_range());
                }
                Ok(units as u16)
            }
            _ if self.unit.is_signed() => {
                let units = self.unit.raw_of(si);
                let mag = round(units.abs());
                if mag > f64::from(MAGNITUDE_MASK) {
                    return Err(out_of_range());
                }
                let mag = mag as u16;
                Ok(if units < 0.0 && mag > 0 {
                    mag | DIRECTION_BIT
                } else {
                    mag
                })
            }
            _ => {
                let raw = round(self.unit.raw_of(si));
                if !(f64::from(lo)..=f64::from(hi)).contains(&raw) {
                    return Err(out_of_range());
                }
                Ok(raw as u16)
            }
        }
    }
}

macro_rules! registers {
    ($($(#[$doc:meta])* $konst:ident = ($addr:expr, $size:expr, $name:expr, $acc:ident, $area:ident, $lo:expr, $hi:expr, $def:expr, $unit:ident);)*) => {
        $( $(#[$doc])* pub const $konst: Register = Register {
            address: $addr, size: $size, name: $name, access: Access::$acc, area: Area::$area,
            range: ($lo, $hi), default: $def, unit: Unit::$unit,
        }; )*
        /// Every register, in address order.
        pub const CONTROL_TABLE: &[Register] = &[$($konst),*];
    };
}

registers! {
    /// Model Number (0, 2 bytes): 12 for the AX-12A.
    MODEL_NUMBER = (0, 2, "model_number", Read, Eeprom, 0, 0, Some(12), Raw);
    /// Firmware Version (2).
    FIRMWARE_VERSION = (2, 1, "firmware_version", Read, Eeprom, 0, 0, None, Raw);
    /// ID (3): 0..=253.
    ID = (3, 1, "id", ReadWrite, Eeprom, 0, 253, Some(1), Raw);
    /// Baud Rate (4): bps = 2 000 000 / (value + 1).
    BAUD_RATE = (4, 1, "baud_rate", ReadWrite, Eeprom, 0, 254, Some(1), Baud);
    /// Return Delay Time (5): 2 µs per unit.
    RETURN_DELAY_TIME = (5, 1, "return_delay_time", ReadWrite, Eeprom, 0, 254, Some(250), ReturnDelay);
    /// CW Angle Limit (6, 2 bytes): minimum goal position (ticks).
    CW_ANGLE_LIMIT = (6, 2, "cw_angle_limit", ReadWrite, Eeprom, 0, 1023, Some(0), Position);
    /// CCW Angle Limit (8, 2 bytes): maximum goal position (ticks).
    CCW_ANGLE_LIMIT = (8, 2, "ccw_angle_limit", ReadWrite, Eeprom, 0, 1023, Some(1023), Position);
    /// Temperature Limit (11): °C.
    TEMPERATURE_LIMIT = (11, 1, "temperature_limit", ReadWrite, Eeprom, 0, 150, Some(70), Celsius);
    /// Min Voltage Limit (12): 0.1 V per unit.
    MIN_VOLTAGE_LIMIT = (12, 1, "min_voltage_limit", ReadWrite, Eeprom, 50, 250, Some(60), Decivolt);
    /// Max Voltage Limit (13): 0.1 V per unit.
    MAX_VOLTAGE_LIMIT = (13, 1, "max_voltage_limit", ReadWrite, Eeprom, 50, 250, Some(140), Decivolt);
    /// Max Torque (14, 2 bytes): ~0.1 % per unit, copied to Torque Limit at power-on.
    MAX_TORQUE = (14, 2, "max_torque", ReadWrite, Eeprom, 0, 1023, Some(1023), TorqueRatio);
    /// Status Return Level (16): 0 PING only, 1 PING + READ, 2 all.
    STATUS_RETURN_LEVEL = (16, 1, "status_return_level", ReadWrite, Eeprom, 0, 2, Some(2), Raw);
    /// Alarm LED (17): error-bit mask.
    ALARM_LED = (17, 1, "alarm_led", ReadWrite, Eeprom, 0, 127, Some(36), Raw);
    /// Alarm Shutdown (18): error-bit mask forcing Torque Limit to 0.
    ALARM_SHUTDOWN = (18, 1, "alarm_shutdown", ReadWrite, Eeprom, 0, 127, Some(36), Raw);
    /// Torque Enable (24): 0 free, 1 torque on.
    TORQUE_ENABLE = (24, 1, "torque_enable", ReadWrite, Ram, 0, 1, Some(0), Raw);
    /// LED (25).
    LED = (25, 1, "led", ReadWrite, Ram, 0, 1, Some(0), Raw);
    /// CW Compliance Margin (26): ticks of position error.
    CW_COMPLIANCE_MARGIN = (26, 1, "cw_compliance_margin", ReadWrite, Ram, 0, 254, Some(1), Raw);
    /// CCW Compliance Margin (27): ticks of position error.
    CCW_COMPLIANCE_MARGIN = (27, 1, "ccw_compliance_margin", ReadWrite, Ram, 0, 254, Some(1), Raw);
    /// CW Compliance Slope (28): quantised to 7 steps by the firmware.
    CW_COMPLIANCE_SLOPE = (28, 1, "cw_compliance_slope", ReadWrite, Ram, 1, 254, Some(32), Raw);
    /// CCW Compliance Slope (29).
    CCW_COMPLIANCE_SLOPE = (29, 1, "ccw_compliance_slope", ReadWrite, Ram, 1, 254, Some(32), Raw);
    /// Goal Position (30, 2 bytes): ticks, 512 = centre.
    GOAL_POSITION = (30, 2, "goal_position", ReadWrite, Ram, 0, 1023, None, Position);
    /// Moving Speed (32, 2 bytes): ~0.111 rpm per unit, 0 = maximum (joint mode).
    MOVING_SPEED = (32, 2, "moving_speed", ReadWrite, Ram, 0, 1023, Some(0), MovingSpeed);
    /// Torque Limit (34, 2 bytes): ~0.1 % per unit.
    TORQUE_LIMIT = (34, 2, "torque_limit", ReadWrite, Ram, 0, 1023, None, TorqueRatio);
    /// Present Position (36, 2 bytes): ticks.
    PRESENT_POSITION = (36, 2, "present_position", Read, Ram, 0, 0, None, Position);
    /// Present Speed (38, 2 bytes): magnitude bits 0-9, bit 10 = CW.
    PRESENT_SPEED = (38, 2, "present_speed", Read, Ram, 0, 0, None, PresentSpeed);
    /// Present Load (40, 2 bytes): magnitude bits 0-9, bit 10 = CW.
    PRESENT_LOAD = (40, 2, "present_load", Read, Ram, 0, 0, None, PresentLoad);
    /// Present Voltage (42): 0.1 V per unit.
    PRESENT_VOLTAGE = (42, 1, "present_voltage", Read, Ram, 0, 0, None, Decivolt);
    /// Present Temperature (43): °C.
    PRESENT_TEMPERATURE = (43, 1, "present_temperature", Read, Ram, 0, 0, None, Celsius);
    /// Registered (44): 1 while a REG_WRITE is pending.
    REGISTERED = (44, 1, "registered", Read, Ram, 0, 0, Some(0), Raw);
    /// Moving (46): 1 while a goal-position motion is in progress.
    MOVING = (46, 1, "moving", Read, Ram, 0, 0, Some(0), Raw);
    /// Lock (47): 1 locks all but addresses 24-35 until power-off.
    LOCK = (47, 1, "lock", ReadWrite, Ram, 0, 1, Some(0), Raw);
    /// Punch (48, 2 bytes): minimum drive current near the goal, ~0.1 % per unit.
    PUNCH = (48, 2, "punch", ReadWrite, Ram, 0x20, 0x3FF, Some(32), TorqueRatio);
}

/// Size of the control table (bytes, addresses 0..=49).
pub const TABLE_LEN: usize = 50;
/// First byte of the per-tick feedback block: Present Position.
pub const FEEDBACK_ADDRESS: u8 = PRESENT_POSITION.address;
/// Length of the per-tick feedback block: position, speed, load (addresses 36-41).
pub const FEEDBACK_LEN: u8 = 6;

/// The register called `name` (snake_case, e.g. `goal_position`).
pub fn register_by_name(name: &str) -> Option<&'static Register> {
    CONTROL_TABLE.iter().find(|r| r.name == name)
}

/// The register starting at `address`.
pub fn register_at(address: u8) -> Option<&'static Register> {
    CONTROL_TABLE.iter().find(|r| r.address == address)
}

/// The raw per-tick feedback block (addresses 36-41).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RawFeedback {
    /// Present Position (ticks).
    pub position: u16,
    /// Present Speed (bit-10 direction).
    pub speed: u16,
    /// Present Load (bit-10 direction).
    pub load: u16,
}

impl RawFeedback {
    /// Decodes the 6 little-endian bytes read from address 36.
    pub fn from_bytes(b: [u8; 6]) -> Self {
        RawFeedback {
            position: u16::from_le_bytes([b[0], b[1]]),
            speed: u16::from_le_bytes([b[2], b[3]]),
            load: u16::from_le_bytes([b[4], b[5]]),
        }
    }
}
