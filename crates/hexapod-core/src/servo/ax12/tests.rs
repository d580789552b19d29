//! Golden values of the AX-12A e-Manual, round trips and range errors of every conversion.

// Exact values are the point of these tests (e.g. tick 512 is exactly 0 rad).
#![allow(clippy::float_cmp)]

use super::*;
use std::string::ToString;

#[test]
fn position_golden_values_of_the_manual() {
    // 0..1023 over 300°, 512 = centre: 0.0051133 rad per tick (NUKE: 195.5696 ticks/rad).
    assert!((RAD_PER_TICK - 0.005_113_3).abs() < 1e-7);
    assert!((1.0 / RAD_PER_TICK - 195.5696).abs() < 1e-3);
    assert_eq!(GOAL_POSITION.from_raw(512), Ok(0.0));
    assert_eq!(GOAL_POSITION.to_raw(0.0), Ok(512));
    let top = 150.0_f64.to_radians() - RAD_PER_TICK; // +150° − one tick
    assert!((PRESENT_POSITION.from_raw(1023).unwrap() - top).abs() < 1e-12);
    assert_eq!(GOAL_POSITION.to_raw(top), Ok(1023));
    assert!((ticks_to_rad(0) + 150.0_f64.to_radians()).abs() < 1e-12);
    assert_eq!(rad_to_ticks(-150.0_f64.to_radians()), Ok(0));
}

#[test]
fn position_rounds_to_the_nearest_tick_and_round_trips() {
    assert_eq!(rad_to_ticks(0.49 * RAD_PER_TICK), Ok(512));
    assert_eq!(rad_to_ticks(0.51 * RAD_PER_TICK), Ok(513));
    assert_eq!(rad_to_ticks(-1.51 * RAD_PER_TICK), Ok(510));
    for t in 0..=MAX_TICKS {
        assert_eq!(rad_to_ticks(ticks_to_rad(t)), Ok(t), "tick {t}");
        assert_eq!(sense_ticks(ticks_to_rad(t)), t, "tick {t}");
        assert_eq!(
            GOAL_POSITION.to_raw(GOAL_POSITION.from_raw(t).unwrap()),
            Ok(t)
        );
    }
}

#[test]
fn position_out_of_range_names_the_register_and_the_value() {
    let (min, max) = GOAL_POSITION.si_range();
    assert_eq!(max, 511.5 * RAD_PER_TICK);
    assert_eq!(min, -512.5 * RAD_PER_TICK);
    let e = rad_to_ticks(2.7).unwrap_err();
    assert_eq!(
        e,
        UnitError::OutOfRange {
            register: "goal_position",
            value: 2.7,
            min,
            max,
        }
    );
    assert!(
        e.to_string().starts_with("goal_position 2.7 is outside ["),
        "{e}"
    );
    assert_eq!(rad_to_ticks(max + 1e-9).map_err(|_| ()), Err(()));
    assert_eq!(rad_to_ticks(max - 1e-9), Ok(1023));
    assert_eq!(
        rad_to_ticks(f64::NAN).unwrap_err().to_string(),
        "goal_position NaN is not finite"
    );
    assert_eq!(
        PRESENT_POSITION.from_raw(1024),
        Err(UnitError::RawOutOfRange {
            register: "present_position",
            raw: 1024,
            min: 0,
            max: 1023,
        })
    );
    // The potentiometer model saturates (a sensor reports no more than its range).
    assert_eq!(sense_ticks(4.0), 1023);
    assert_eq!(sense_ticks(-4.0), 0);
}

#[test]
fn speed_golden_values_of_the_manual() {
    // 1 unit = 0.111 rpm; bit 10 = CW.
    let rpm = |rad_s: f64| rad_s * 60.0 / core::f64::consts::TAU;
    assert!((rpm(MOVING_SPEED.from_raw(1).unwrap()) - 0.111).abs() < 1e-12);
    assert!((RAD_S_PER_SPEED_UNIT - 0.011_624).abs() < 1e-6);
    assert!((rpm(PRESENT_SPEED.from_raw(0x400 | 100).unwrap()) + 11.1).abs() < 1e-9);
    assert_eq!(
        PRESENT_SPEED.to_raw(-100.0 * RAD_S_PER_SPEED_UNIT),
        Ok(0x400 | 100)
    );
    assert_eq!(rad_s_to_present_speed(100.0 * RAD_S_PER_SPEED_UNIT), 100);
    assert_eq!(
        present_speed_to_rad_s(0x800 | 5),
        5.0 * RAD_S_PER_SPEED_UNIT
    ); // bit 11 is no sign
    // The reported speed saturates at the field; a commanded one does not.
    assert_eq!(rad_s_to_present_speed(-1e3), 0x400 | 1023);
    assert!(matches!(
        PRESENT_SPEED.to_raw(1e3),
        Err(UnitError::OutOfRange {
            register: "present_speed",
            ..
        })
    ));
    for raw in 0..2048u16 {
        if raw == 0x400 {
            continue; // "−0" encodes as 0
        }
        assert_eq!(rad_s_to_present_speed(present_speed_to_rad_s(raw)), raw);
        assert_eq!(
            PRESENT_SPEED.to_raw(PRESENT_SPEED.from_raw(raw).unwrap()),
            Ok(raw)
        );
    }
}

#[test]
fn moving_speed_keeps_zero_as_maximum_and_never_rounds_to_it() {
    assert_eq!(rad_s_to_moving_speed(0.0), Ok(0));
    assert_eq!(rad_s_to_moving_speed(1e-6), Ok(1));
    assert_eq!(rad_s_to_moving_speed(1.0), Ok(86)); // 1 / 0.011624 = 86.03
    assert_eq!(
        rad_s_to_moving_speed(1023.0 * RAD_S_PER_SPEED_UNIT),
        Ok(1023)
    );
    assert_eq!(rad_s_to_moving_speed(11.89), Ok(1023));
    let (min, max) = MOVING_SPEED.si_range();
    assert_eq!((min, max), (0.0, 1023.5 * RAD_S_PER_SPEED_UNIT));
    assert_eq!(
        rad_s_to_moving_speed(12.0),
        Err(UnitError::OutOfRange {
            register: "moving_speed",
            value: 12.0,
            min,
            max,
        })
    );
    assert!(rad_s_to_moving_speed(-0.1).is_err());
    assert!(matches!(
        rad_s_to_moving_speed(f64::INFINITY),
        Err(UnitError::NotFinite {
            register: "moving_speed",
            ..
        })
    ));
    for raw in 1..=1023u16 {
        let s = MOVING_SPEED.from_raw(raw).unwrap();
        assert_eq!(rad_s_to_moving_speed(s), Ok(raw));
    }
    assert_eq!(moving_speed_limit(0), NO_LOAD_SPEED);
    assert_eq!(moving_speed_limit(1023), NO_LOAD_SPEED);
    assert_eq!(moving_speed_limit(86), 86.0 * RAD_S_PER_SPEED_UNIT);
}

#[test]
fn load_golden_values_of_the_manual() {
    // 0..1023 = % of max torque CCW, 1024.. CW: 1024 + 512 is 50 % CW.
    let cw_half = PRESENT_LOAD.from_raw(1024 + 512).unwrap();
    assert!((cw_half + 0.75).abs() <= STALL_TORQUE / 1023.0, "{cw_half}");
    assert_eq!(PRESENT_LOAD.to_raw(-0.75), Ok(1024 + 512)); // 511.5 rounds away from zero
    assert_eq!(PRESENT_LOAD.to_raw(STALL_TORQUE), Ok(1023));
    assert_eq!(load_to_torque(1023), STALL_TORQUE);
    assert_eq!(load_fraction(0x400 | 1023), -1.0);
    assert_eq!(fraction_to_present_load(-0.25), 0x400 | 256);
    // The reported load saturates at the field; a converted torque does not.
    assert_eq!(fraction_to_present_load(2.0), 1023);
    assert!(matches!(
        PRESENT_LOAD.to_raw(2.0 * STALL_TORQUE),
        Err(UnitError::OutOfRange {
            register: "present_load",
            ..
        })
    ));
    assert!(PRESENT_LOAD.from_raw(2048).is_err());
    for raw in 0..2048u16 {
        if raw == 0x400 {
            continue;
        }
        assert_eq!(fraction_to_present_load(load_fraction(raw)), raw);
        assert_eq!(PRESENT_LOAD.to_raw(load_to_torque(raw)), Ok(raw));
    }
}

#[test]
fn motor_constants_of_the_manual() {
    assert_eq!(STALL_TORQUE, 1.5);
    let rpm = NO_LOAD_SPEED * 60.0 / core::f64::consts::TAU;
    assert!((rpm - 59.0).abs() < 1e-12);
    assert!((NO_LOAD_SPEED - 6.178_465_552_059_927).abs() < 1e-12);
}

#[test]
fn other_units_and_their_ranges() {
    assert!((voltage(111) - 11.1).abs() < 1e-12);
    assert_eq!(MAX_VOLTAGE_LIMIT.to_raw(14.0), Ok(140));
    assert!(MIN_VOLTAGE_LIMIT.to_raw(4.0).is_err()); // below 50 = 5 V
    assert!((return_delay(250) - 500e-6).abs() < 1e-18);
    assert_eq!(RETURN_DELAY_TIME.to_raw(500e-6), Ok(250));
    assert_eq!(TORQUE_LIMIT.to_raw(1.0), Ok(1023));
    assert!(PUNCH.to_raw(0.0).is_err()); // below 0x20
    assert_eq!(BAUD_RATE.to_raw(57_600.0), Ok(34));
    assert!(BAUD_RATE.to_raw(700_000.0).is_err());
    assert_eq!(ID.to_raw(254.0).map_err(|_| ()), Err(()));
    assert_eq!(
        TEMPERATURE_LIMIT
            .from_raw(70)
            .and_then(|c| TEMPERATURE_LIMIT.to_raw(c)),
        Ok(70)
    );
}

#[test]
fn baud_table_of_the_reference() {
    assert_eq!(baud_of_register(1), 1_000_000.0);
    assert_eq!(register_of_baud(1_000_000), Ok(1));
    assert_eq!(register_of_baud(57_600), Ok(34));
    assert_eq!(register_of_baud(115_200), Ok(16));
    assert_eq!(register_of_baud(9_600), Ok(207));
    assert!(register_of_baud(2_000_000).is_err());
    assert!(register_of_baud(700_000).is_err());
    for (reg, bps) in STANDARD_BAUDS {
        assert_eq!(register_of_baud(bps), Ok(reg), "{bps}");
    }
    for w in STANDARD_BAUDS.windows(2) {
        assert!(f64::from(w[1].1) < 0.97 * f64::from(w[0].1), "{w:?}");
    }
}

#[test]
fn control_table_is_ordered_and_without_overlap() {
    for w in CONTROL_TABLE.windows(2) {
        assert!(w[0].address + w[0].size <= w[1].address, "{w:?}");
    }
    let last = CONTROL_TABLE.last().unwrap();
    assert_eq!(usize::from(last.address + last.size), TABLE_LEN);
    assert_eq!(register_by_name("present_load"), Some(&PRESENT_LOAD));
    assert_eq!(register_at(30), Some(&GOAL_POSITION));
    for r in CONTROL_TABLE {
        if let Some(d) = r.default {
            assert!(r.values().0 <= d && d <= r.values().1, "{}", r.name);
        }
    }
}
