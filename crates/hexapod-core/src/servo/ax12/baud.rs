//! The Baud Rate register (address 4): bps = 2 000 000 / (value + 1) (AX-12A e-Manual,
//! "Baud Rate (4)").

use super::units::UnitError;
use crate::math::round;

/// The bit rate (bps) of a Baud Rate (4) register value: 2 000 000 / (value + 1).
pub fn baud_of_register(value: u8) -> f64 {
    2_000_000.0 / (f64::from(value) + 1.0)
}

/// The Baud Rate (4) value whose rate is nearest `bps`.
///
/// # Errors
/// No value within the 3 % UART tolerance (AX-12A e-Manual, Baud Rate), or above the AX's 1 Mbps.
pub fn register_of_baud(bps: u32) -> Result<u8, UnitError> {
    let want = f64::from(bps);
    let v = (round(2_000_000.0 / want) - 1.0).clamp(1.0, 254.0) as u8;
    let err = (baud_of_register(v) - want).abs() / want;
    if err > 0.03 || want > 1_000_000.0 {
        return Err(UnitError::OutOfRange {
            register: "baud_rate",
            value: want,
            min: baud_of_register(254),
            max: 1_000_000.0,
        });
    }
    Ok(v)
}

/// The AX-12A's standard rates: (Baud Rate register value, nominal bps), fastest first
/// (AX-12A e-Manual, "Baud Rate (4)", <https://emanual.robotis.com/docs/en/dxl/ax/ax-12a/>).
/// Each register value is within 3 % of its nominal rate (117 647 is 2 Mbps / 17 exactly;
/// 115 200 bps hosts reach it at 2.1 %), and no two rates are within 3 % of each other.
pub const STANDARD_BAUDS: [(u8, u32); 9] = [
    (1, 1_000_000),
    (3, 500_000),
    (4, 400_000),
    (7, 250_000),
    (9, 200_000),
    (16, 117_647),
    (34, 57_600),
    (103, 19_200),
    (207, 9_600),
];
