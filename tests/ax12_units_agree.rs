//! The simulator's AX-12A register units (`hexapod_sim::servo::units`) and the driver's
//! (`hexapod_dxl::ax12`) must agree word for word: the emulated bus and the physics report the
//! same joint through the same encodings.

use hexapod_dxl::ax12;
use hexapod_sim::servo::units;

#[test]
fn position_speed_and_load_words_decode_identically() {
    for raw in 0u16..=1023 {
        assert_eq!(
            units::ticks_to_angle(raw),
            ax12::ticks_to_rad(raw),
            "position {raw}"
        );
    }
    for raw in 0u16..2048 {
        let (s, d) = (units::decode_speed(raw), ax12::present_speed_to_rad_s(raw));
        assert!((s - d).abs() < 1e-12, "speed {raw}: {s} vs {d}");
        let (s, d) = (units::decode_load(raw), ax12::load_fraction(raw));
        assert!((s - d).abs() < 1e-12, "load {raw}: {s} vs {d}");
    }
}

#[test]
fn goal_position_and_moving_speed_encode_identically() {
    for k in -2000..=2000 {
        let angle = f64::from(k) * 1e-3;
        assert_eq!(
            units::angle_to_ticks(angle),
            ax12::rad_to_ticks(angle).ok(),
            "angle {angle}"
        );
    }
    for k in 0..=1190 {
        let speed = f64::from(k) * 0.01;
        assert_eq!(
            units::moving_speed_register(speed),
            ax12::rad_s_to_moving_speed(speed).ok(),
            "speed {speed}"
        );
    }
}
