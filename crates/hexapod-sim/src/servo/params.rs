//! Parameters of the AX-12A servo model, with their sources. All are overridable (serde,
//! unknown fields rejected); [`ServoParams::default`] is the AX-12A at 12 V with its factory
//! control-table values.

use crate::error::SimError;
use hexapod_core::servo::ax12;
use serde::{Deserialize, Serialize};

/// Parameters of one AX-12A. Register-valued fields take raw control-table values (the
/// units the servo itself uses), physical ones SI units.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ServoParams {
    /// Stall torque at full duty (N·m): 1.5 N·m at 12 V (AX-12A e-Manual).
    pub stall_torque: f64,
    /// No-load speed at full duty (rad/s): 59 rpm = 6.178 rad/s at 12 V (AX-12A e-Manual).
    pub no_load_speed: f64,
    /// CW Compliance Margin (register 26, ticks): dead band for errors towards CW. Default 1.
    pub cw_compliance_margin: u8,
    /// CCW Compliance Margin (register 27, ticks). Default 1.
    pub ccw_compliance_margin: u8,
    /// CW Compliance Slope (register 28, raw 1..=254; quantised to 7 steps). Default 32.
    pub cw_compliance_slope: u8,
    /// CCW Compliance Slope (register 29). Default 32.
    pub ccw_compliance_slope: u8,
    /// Punch (register 48, 0x20..=0x3FF, ~0.1 % of max torque per unit): the drive applied
    /// at the edge of the margin. Default 32.
    pub punch: u16,
    /// Torque Limit (register 34, 0..=1023, ~0.1 % per unit): cap on the drive duty. Default
    /// 1023 (= Max Torque). Overload shutdown forces it to 0.
    pub torque_limit: u16,
    /// Alarm Shutdown mask (register 18). Only bit 0x20 (overload) is modelled; the factory
    /// value 0x24 includes it.
    pub alarm_shutdown: u8,
    /// Standard deviation of the Present Load noise (register units, 1 = 0.1 % of max
    /// torque). \[assumption\] ROBOTIS says the value is "inferred from internal output value,
    /// not a torque sensor" (AX-12A e-Manual, Present Load) and gives no noise figure; 10 units = 1 %.
    pub load_noise_std: f64,
    /// Output torque fraction of the torque-limited stall torque above which the servo counts
    /// as overloaded. \[assumption\] ROBOTIS: "the current load cannot be controlled with the set
    /// torque" (Protocol 1.0); modelled as holding ≥ 95 % of the available torque.
    pub overload_fraction: f64,
    /// How long (s) the overload must last before the shutdown. \[assumption\] no source; 1 s.
    pub overload_time: f64,
    /// Period of the servo's internal control loop (s): 1 ms (1 kHz, Xevelabs USB2AX protocol notes); the drive is
    /// held between updates.
    pub control_period: f64,
}

impl Default for ServoParams {
    fn default() -> Self {
        ServoParams {
            stall_torque: ax12::STALL_TORQUE,
            no_load_speed: ax12::NO_LOAD_SPEED,
            cw_compliance_margin: 1,
            ccw_compliance_margin: 1,
            cw_compliance_slope: 32,
            ccw_compliance_slope: 32,
            punch: 32,
            torque_limit: 1023,
            alarm_shutdown: 0x24,
            load_noise_std: 10.0,
            overload_fraction: 0.95,
            overload_time: 1.0,
            control_period: 1.0e-3,
        }
    }
}

fn check(ok: bool, name: &'static str, value: f64, reason: &'static str) -> Result<(), SimError> {
    if ok {
        Ok(())
    } else {
        Err(SimError::InvalidParameter {
            name,
            value,
            reason,
        })
    }
}

impl ServoParams {
    /// Checks every field against its valid range.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] naming the first bad field (`servo.<field>`).
    pub fn validate(&self) -> Result<(), SimError> {
        let pos = |v: f64| v.is_finite() && v > 0.0;
        let nonneg = |v: f64| v.is_finite() && v >= 0.0;
        check(
            pos(self.stall_torque),
            "servo.stall_torque",
            self.stall_torque,
            "must be > 0",
        )?;
        check(
            pos(self.no_load_speed),
            "servo.no_load_speed",
            self.no_load_speed,
            "must be > 0",
        )?;
        check(
            ax12::CW_COMPLIANCE_MARGIN.accepts(self.cw_compliance_margin.into()),
            "servo.cw_compliance_margin",
            f64::from(self.cw_compliance_margin),
            "must be 0..=254",
        )?;
        check(
            ax12::CCW_COMPLIANCE_MARGIN.accepts(self.ccw_compliance_margin.into()),
            "servo.ccw_compliance_margin",
            f64::from(self.ccw_compliance_margin),
            "must be 0..=254",
        )?;
        check(
            ax12::CW_COMPLIANCE_SLOPE.accepts(self.cw_compliance_slope.into()),
            "servo.cw_compliance_slope",
            f64::from(self.cw_compliance_slope),
            "must be 1..=254",
        )?;
        check(
            ax12::CCW_COMPLIANCE_SLOPE.accepts(self.ccw_compliance_slope.into()),
            "servo.ccw_compliance_slope",
            f64::from(self.ccw_compliance_slope),
            "must be 1..=254",
        )?;
        check(
            ax12::PUNCH.accepts(self.punch),
            "servo.punch",
            f64::from(self.punch),
            "must be 32..=1023",
        )?;
        check(
            ax12::TORQUE_LIMIT.accepts(self.torque_limit),
            "servo.torque_limit",
            f64::from(self.torque_limit),
            "must be 0..=1023",
        )?;
        check(
            ax12::ALARM_SHUTDOWN.accepts(self.alarm_shutdown.into()),
            "servo.alarm_shutdown",
            f64::from(self.alarm_shutdown),
            "must be 0..=127",
        )?;
        check(
            nonneg(self.load_noise_std),
            "servo.load_noise_std",
            self.load_noise_std,
            "must be >= 0",
        )?;
        check(
            self.overload_fraction.is_finite()
                && self.overload_fraction > 0.0
                && self.overload_fraction <= 1.0,
            "servo.overload_fraction",
            self.overload_fraction,
            "must be in (0, 1]",
        )?;
        check(
            pos(self.overload_time),
            "servo.overload_time",
            self.overload_time,
            "must be > 0",
        )?;
        check(
            pos(self.control_period),
            "servo.control_period",
            self.control_period,
            "must be > 0",
        )?;
        Ok(())
    }

    /// Back-EMF damping of the linear speed–torque curve, c = τ_stall/ω₀ (N·m·s/rad).
    pub fn back_emf_damping(&self) -> f64 {
        self.stall_torque / self.no_load_speed
    }
}

#[cfg(test)]
// Exact comparisons: the expected values are exact by construction.
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_from_the_datasheet() {
        let p = ServoParams::default();
        p.validate().expect("defaults validate");
        assert_eq!(p.stall_torque, 1.5);
        assert!((p.no_load_speed - 6.178_465_552_059_927).abs() < 1e-12);
        assert!((p.back_emf_damping() - 1.5 / 6.178_465_552_059_927).abs() < 1e-12);
    }

    #[test]
    fn bad_fields_are_named() {
        let p = ServoParams {
            cw_compliance_slope: 0,
            ..ServoParams::default()
        };
        match p.validate() {
            Err(SimError::InvalidParameter { name, value, .. }) => {
                assert_eq!(name, "servo.cw_compliance_slope");
                assert_eq!(value, 0.0);
            }
            other => panic!("{other:?}"),
        }
        let p = ServoParams {
            stall_torque: f64::NAN,
            ..ServoParams::default()
        };
        assert!(matches!(
            p.validate(),
            Err(SimError::InvalidParameter {
                name: "servo.stall_torque",
                ..
            })
        ));
    }

    #[test]
    fn toml_overrides_and_rejects_unknown_fields() {
        let p: ServoParams = toml::from_str("punch = 64\ncw_compliance_slope = 16").unwrap();
        assert_eq!(p.punch, 64);
        assert_eq!(p.cw_compliance_slope, 16);
        assert_eq!(p.ccw_compliance_slope, 32);
        let e = toml::from_str::<ServoParams>("puhch = 64").unwrap_err();
        assert!(e.to_string().contains("puhch"), "{e}");
    }
}
