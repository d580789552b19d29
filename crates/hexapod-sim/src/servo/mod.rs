//! The Dynamixel AX-12A servo model (ROBOTIS e-Manual, AX-12A,
//! <https://emanual.robotis.com/docs/en/dxl/ax/ax-12a/>; the motor law is an assumption).
//!
//! Each physics step the servo reads the true joint angle and velocity, quantises the angle
//! as its potentiometer does (10 bits over 300°), and every `control_period` (1 ms, its
//! internal 1 kHz loop: Xevelabs USB2AX protocol notes,
//! <http://xevelabs.com/doku.php?id=product:usb2ax:dynamixel_protocol_notes>) recomputes a drive duty from the compliance law
//! ([`compliance::compliance_duty`]) against a speed-limited setpoint. The joint then receives
//!
//! τ = τ_stall · (d − ω/ω₀)  ([`motor::motor_torque`]),
//!
//! the explicit part τ_stall·d as a joint torque and the back-EMF part −(τ_stall/ω₀)·ω as an
//! implicit joint damping (stable at any link inertia). After the step the servo records the
//! output torque it produced; Present Load reports it as a fraction of the stall torque with
//! seeded noise, and a sustained overload trips the shutdown.
//!
//! Model choices \[assumption\], documented because ROBOTIS does not publish the control law
//! (e-Manual; ROBOTIS forum, "Torque control in AX-12A",
//! <https://forum.robotis.com/t/torque-control-in-ax-12a/995>):
//! - Moving Speed ≠ 0: the compliance law tracks a setpoint that moves towards Goal Position
//!   at the Moving Speed; 0 means the setpoint jumps to the goal (no speed control).
//! - Torque Limit caps the duty, so a lower limit scales the whole speed–torque line.
//! - Torque off: the motor coasts (no drive, no back-EMF braking). Overload shutdown sets
//!   Torque Limit to 0: zero duty with the bridge still driving, so back-EMF braking stays.
//! - Present Load is the output torque (drive minus back-EMF), i.e. the motor current, over
//!   the stall torque.

pub mod compliance;
pub mod motor;
mod params;

pub use params::ServoParams;

use crate::rng::SplitMix64;
use compliance::{ComplianceSide, compliance_duty, slope_steps};
use hexapod_core::servo::ax12::{self, RAD_PER_TICK, RAD_S_PER_SPEED_UNIT};

/// Full scale of Present Load, Torque Limit and Punch: 1023 = 100 % of the maximum torque.
const FULL_SCALE: f64 = ax12::MAGNITUDE_MASK as f64;

/// Overload bit of the error byte and the Alarm Shutdown mask (ROBOTIS e-Manual, Protocol 1.0).
pub const OVERLOAD_BIT: u8 = 0x20;

/// What the servo applies to its joint during the next physics step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Drive {
    /// Explicit joint torque τ_stall·d (N·m), positive in the joint's positive direction.
    pub torque: f64,
    /// Implicit viscous coefficient (N·m·s/rad): the back-EMF damping τ_stall/ω₀ while the
    /// bridge drives, 0 while coasting.
    pub damping: f64,
}

/// One simulated AX-12A: its RAM registers and the internal controller state.
#[derive(Clone, Debug, PartialEq)]
pub struct Ax12 {
    params: ServoParams,
    goal_position: u16,
    moving_speed: u16,
    torque_enabled: bool,
    torque_limit: u16,
    alarm: u8,
    /// Speed-limited setpoint the compliance law tracks (ticks, continuous).
    setpoint: f64,
    /// Drive duty held between control updates (signed fraction).
    duty: f64,
    /// Time until the next control update is due (s); ≤ 0 means due.
    until_update: f64,
    /// How long the output has been overloaded (s).
    overloaded_for: f64,
    present_position: u16,
    velocity: f64,
    output_torque: f64,
}

impl Ax12 {
    /// A powered servo holding its present position `angle` (rad), with Goal Position = Present
    /// Position as at power-on, Moving Speed 0 and the Torque Limit of `params`.
    ///
    /// # Errors
    /// [`crate::SimError::InvalidParameter`] if `params` do not validate.
    pub fn new(params: ServoParams, angle: f64) -> Result<Self, crate::SimError> {
        params.validate()?;
        let present = ax12::sense_ticks(angle);
        Ok(Ax12 {
            params,
            goal_position: present,
            moving_speed: 0,
            torque_enabled: true,
            torque_limit: params.torque_limit,
            alarm: 0,
            setpoint: f64::from(present),
            duty: 0.0,
            until_update: 0.0,
            overloaded_for: 0.0,
            present_position: present,
            velocity: 0.0,
            output_torque: 0.0,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &ServoParams {
        &self.params
    }

    /// Writes Goal Position (register 30, ticks 0..=1023; larger values saturate at 1023).
    pub fn set_goal_position(&mut self, ticks: u16) {
        self.goal_position = ticks.min(ax12::MAX_TICKS);
    }

    /// Goal Position (ticks).
    pub fn goal_position(&self) -> u16 {
        self.goal_position
    }

    /// Writes Moving Speed (register 32, joint mode 0..=1023; 0 = no speed control).
    pub fn set_moving_speed(&mut self, register: u16) {
        self.moving_speed = register.min(ax12::MAGNITUDE_MASK);
    }

    /// Moving Speed (register value).
    pub fn moving_speed(&self) -> u16 {
        self.moving_speed
    }

    /// Writes Torque Enable (register 24). Switching on restarts the setpoint at the present
    /// position, so a speed-limited move starts from where the joint is.
    pub fn set_torque_enabled(&mut self, enabled: bool) {
        if enabled && !self.torque_enabled {
            self.setpoint = f64::from(self.present_position);
        }
        self.torque_enabled = enabled;
    }

    /// Torque Enable.
    pub fn torque_enabled(&self) -> bool {
        self.torque_enabled
    }

    /// Writes Torque Limit (register 34, 0..=1023): the recovery from a shutdown (e-Manual, Torque Limit) also
    /// clears the overload alarm.
    pub fn set_torque_limit(&mut self, register: u16) {
        self.torque_limit = register.min(ax12::MAGNITUDE_MASK);
        self.alarm &= !OVERLOAD_BIT;
        self.overloaded_for = 0.0;
    }

    /// Writes the compliance registers: CW/CCW Compliance Margin (26, 27, ticks), CW/CCW
    /// Compliance Slope (28, 29) and Punch (48), as a bus client does at run time. Values
    /// outside their register ranges are refused with the register named, nothing changed.
    ///
    /// # Errors
    /// [`crate::SimError::InvalidParameter`] naming the first bad register.
    pub fn set_compliance(
        &mut self,
        margin: [u8; 2],
        slope: [u8; 2],
        punch: u16,
    ) -> Result<(), crate::SimError> {
        let params = ServoParams {
            cw_compliance_margin: margin[0],
            ccw_compliance_margin: margin[1],
            cw_compliance_slope: slope[0],
            ccw_compliance_slope: slope[1],
            punch,
            ..self.params
        };
        params.validate()?;
        self.params = params;
        Ok(())
    }

    /// Torque Limit (register value; 0 after a shutdown).
    pub fn torque_limit(&self) -> u16 {
        self.torque_limit
    }

    /// Alarm bits of the error byte (only [`OVERLOAD_BIT`] is modelled).
    pub fn alarm(&self) -> u8 {
        self.alarm
    }

    /// True if an overload shutdown forced Torque Limit to 0.
    pub fn is_shut_down(&self) -> bool {
        self.alarm & OVERLOAD_BIT != 0 && self.params.alarm_shutdown & OVERLOAD_BIT != 0
    }

    /// Present Position (register 36, ticks): the quantised joint angle.
    pub fn present_position(&self) -> u16 {
        self.present_position
    }

    /// Present Speed (register 38): the joint velocity in 0.111 rpm units with the CW bit.
    pub fn present_speed(&self) -> u16 {
        ax12::rad_s_to_present_speed(self.velocity)
    }

    /// Present Load (register 40): the output torque over the stall torque with seeded
    /// Gaussian noise of `load_noise_std` units, 10 bits plus the CW bit.
    pub fn present_load(&self, rng: &mut SplitMix64) -> u16 {
        let noise = self.params.load_noise_std * rng.normal();
        let units = self.output_torque / self.params.stall_torque * FULL_SCALE + noise;
        ax12::fraction_to_present_load(units / FULL_SCALE)
    }

    /// The torque (N·m) the motor applied to the joint in the last physics step (noise-free
    /// ground truth of what Present Load estimates).
    pub fn output_torque(&self) -> f64 {
        self.output_torque
    }

    /// The drive duty currently held (signed fraction of full drive).
    pub fn duty(&self) -> f64 {
        self.duty
    }

    /// The setpoint the compliance law tracks (ticks).
    pub fn setpoint(&self) -> f64 {
        self.setpoint
    }

    /// Runs the servo before a physics step of `dt` seconds at joint angle `angle` (rad) and
    /// velocity `velocity` (rad/s): senses, updates the controller when its period is due,
    /// and returns the drive for the step.
    pub fn control(&mut self, dt: f64, angle: f64, velocity: f64) -> Drive {
        self.present_position = ax12::sense_ticks(angle);
        self.velocity = velocity;
        let period = self.params.control_period;
        if self.until_update <= 1e-9 * period {
            let mut elapsed = 0.0;
            while self.until_update <= 1e-9 * period {
                self.until_update += period;
                elapsed += period;
            }
            self.update_setpoint(elapsed);
            self.duty = self.compute_duty();
        }
        self.until_update -= dt;
        self.drive()
    }

    /// Records the state after the physics step of `dt` seconds: the new angle and velocity,
    /// the output torque τ = τ_stall·d − c·ω⁺ (the implicit damping acts on the end-of-step
    /// velocity) and the overload timer.
    pub fn observe(&mut self, dt: f64, angle: f64, velocity: f64) {
        self.present_position = ax12::sense_ticks(angle);
        self.velocity = velocity;
        let drive = self.drive();
        self.output_torque = drive.torque - drive.damping * velocity;
        let available = self.params.stall_torque * f64::from(self.torque_limit) / FULL_SCALE;
        let overloaded = self.torque_enabled
            && self.torque_limit > 0
            && self.output_torque.abs() >= self.params.overload_fraction * available;
        self.overloaded_for = if overloaded {
            self.overloaded_for + dt
        } else {
            0.0
        };
        if self.overloaded_for >= self.params.overload_time {
            self.alarm |= OVERLOAD_BIT;
            if self.params.alarm_shutdown & OVERLOAD_BIT != 0 {
                self.torque_limit = 0;
                self.duty = 0.0;
            }
            self.overloaded_for = 0.0;
        }
    }

    fn drive(&self) -> Drive {
        if !self.torque_enabled {
            return Drive::default();
        }
        Drive {
            torque: self.params.stall_torque * self.duty,
            damping: self.params.back_emf_damping(),
        }
    }

    /// Moves the setpoint towards the goal by at most Moving Speed × `elapsed`.
    fn update_setpoint(&mut self, elapsed: f64) {
        let goal = f64::from(self.goal_position);
        if self.moving_speed == 0 || !self.torque_enabled {
            self.setpoint = if self.torque_enabled {
                goal
            } else {
                f64::from(self.present_position)
            };
            return;
        }
        let step = f64::from(self.moving_speed) * RAD_S_PER_SPEED_UNIT / RAD_PER_TICK * elapsed;
        let gap = goal - self.setpoint;
        self.setpoint += gap.clamp(-step, step);
    }

    fn compute_duty(&self) -> f64 {
        if !self.torque_enabled {
            return 0.0;
        }
        let p = &self.params;
        let side = |margin: u8, slope: u8| ComplianceSide {
            margin: f64::from(margin),
            slope: slope_steps(slope),
        };
        compliance_duty(
            self.setpoint - f64::from(self.present_position),
            side(p.cw_compliance_margin, p.cw_compliance_slope),
            side(p.ccw_compliance_margin, p.ccw_compliance_slope),
            f64::from(p.punch) / FULL_SCALE,
            f64::from(self.torque_limit) / FULL_SCALE,
        )
    }
}

#[cfg(test)]
mod tests;
