//! [`DxlPlatform`]: the `hexapod_core::Platform` of a PhantomX on an AX-12A bus (or its
//! emulator).
//!
//! One control tick on the wire (10 bits per byte at the baud rate): [`Platform::write`] sends one
//! SYNC_WRITE of goal position + moving speed (address 30, 4 bytes per servo: 8 + 18·5 = 98
//! bytes) and [`Platform::read`] one READ of addresses 36-41 per servo (8 + 12 bytes each):
//! 458 bytes, 4.58 ms of wire time at 1 Mbps. Torque Enable is written only when a joint's
//! `enabled` flag changes.
//!
//! Model joint angles map to servo angles through the configuration's offsets and directions
//! ([`crate::config::JointConfig`]); every tick-to-radian conversion is in [`crate::ax12`].

use crate::ax12::{self, RawFeedback, UnitError};
use crate::bus::{Bus, BusError};
use crate::config::{RobotConfig, joint_name};
use crate::fault::{FaultPolicy, ServoFault, ServoWatch};
use crate::protocol1::ErrorBits;
use hexapod_core::{Feedback, JointTargets, Platform};
use std::time::{Duration, Instant};

/// A platform failure.
#[derive(Debug, thiserror::Error)]
pub enum PlatformError {
    /// The bus failed in a way that is not a single lost servo (port error, refusal of a
    /// broadcast, ...).
    #[error(transparent)]
    Bus(#[from] BusError),
    /// A joint target has no servo representation.
    #[error("joint {joint}: {source}")]
    Target {
        /// The joint (`lf.coxa`, ...).
        joint: String,
        /// Why.
        source: UnitError,
    },
    /// Servos that must answer did not.
    #[error("servos not answering: {}", joints.join(", "))]
    MissingServos {
        /// The joints whose servos did not answer.
        joints: Vec<String>,
    },
    /// An invalid argument (duration, rate, time step).
    #[error("{name} = {value} is invalid: {expected}")]
    Argument {
        /// The argument.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What is allowed.
        expected: &'static str,
    },
}

/// Why a joint's reading is missing from a tick.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointFault {
    /// No reply.
    Timeout,
    /// Only corrupted replies (e.g. two servos with the same ID).
    Checksum,
    /// A reply from another ID.
    WrongId {
        /// The ID that answered.
        received: u8,
    },
    /// A reply of the wrong length.
    ReplyLength,
    /// The servo refused the READ.
    Refused(ErrorBits),
}

/// A target moved into the joint limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Clamp {
    /// 18-vector index of the joint.
    pub joint: usize,
    /// Requested angle (rad).
    pub requested: f64,
    /// Angle sent (rad).
    pub applied: f64,
}

/// A servo that came back with the factory ID 1 (a RESET or a brown-out sets ID 1, which is why the
/// LF coxa is renumbered 19; Phoenix `OPT_CHECK_SERVO_RESET`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ResetServo {
    /// Joints whose configured servo no longer answers (one of them was reset).
    pub lost: Vec<String>,
    /// True if ID 1 is also a configured servo and the two now collide.
    pub collision: bool,
}

/// The outcome of [`DxlPlatform::safe_stop`].
#[derive(Clone, Debug, PartialEq)]
pub struct StopReport {
    /// Joints whose Torque Enable read back 0.
    pub torque_off: usize,
    /// Joints whose torque state could not be confirmed.
    pub unconfirmed: Vec<String>,
}

/// How [`Platform::advance`] keeps time.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Pacing {
    /// Sleep until each tick's wall-clock deadline; a missed one is an overrun (a real robot).
    #[default]
    RealTime,
    /// Never sleep: the next tick starts as soon as the last one ends. Only for lock-step
    /// emulators that advance their simulated time by one control period per goal
    /// SYNC_WRITE and reply at once; a real robot would be driven as fast as the bus allows.
    Unpaced,
}

/// The PhantomX on a Dynamixel bus.
pub struct DxlPlatform {
    bus: Bus,
    config: RobotConfig,
    start: Instant,
    deadline: Option<Instant>,
    torque: [Option<bool>; 18],
    last_goal: Option<[f64; 18]>,
    alarms: [ErrorBits; 18],
    faults: [Option<JointFault>; 18],
    watch: ServoWatch,
    clamps: Vec<Clamp>,
    goals: [(u8, [u8; 4]); 18],
    flags: [(u8, [u8; 1]); 18],
    overruns: u64,
    pacing: Pacing,
}

impl DxlPlatform {
    /// A platform on `bus` with `config`. Nothing is sent until the first read or write.
    pub fn new(bus: Bus, config: RobotConfig) -> Self {
        let watch = ServoWatch::new(FaultPolicy::default(), config.ids());
        DxlPlatform {
            bus,
            config,
            start: Instant::now(),
            deadline: None,
            torque: [None; 18],
            last_goal: None,
            alarms: [ErrorBits(0); 18],
            faults: [None; 18],
            watch,
            clamps: Vec::with_capacity(18),
            goals: [(0, [0; 4]); 18],
            flags: [(0, [0]); 18],
            overruns: 0,
            pacing: Pacing::default(),
        }
    }

    /// Replaces the pacing ([`Pacing::RealTime`] until then).
    pub fn with_pacing(mut self, pacing: Pacing) -> Self {
        self.pacing = pacing;
        self
    }

    /// The pacing.
    pub fn pacing(&self) -> Pacing {
        self.pacing
    }

    /// Opens the configured port.
    ///
    /// # Errors
    /// The port cannot be opened.
    pub fn open(config: RobotConfig) -> Result<Self, PlatformError> {
        let bus = Bus::open(&config.port, config.bus_options())?;
        Ok(DxlPlatform::new(bus, config))
    }

    /// The bus (for counters or direct access).
    pub fn bus(&mut self) -> &mut Bus {
        &mut self.bus
    }

    /// The configuration.
    pub fn config(&self) -> &RobotConfig {
        &self.config
    }

    /// Alarm bits (overload, overheating, voltage, angle limit) of each joint's last reply.
    pub fn alarms(&self) -> &[ErrorBits; 18] {
        &self.alarms
    }

    /// Why each joint's last reading failed, if it did.
    pub fn faults(&self) -> &[Option<JointFault>; 18] {
        &self.faults
    }

    /// Replaces the fault policy ([`FaultPolicy::default`] until then).
    pub fn with_fault_policy(mut self, policy: FaultPolicy) -> Self {
        self.watch = ServoWatch::new(policy, self.config.ids());
        self
    }

    /// The fault policy.
    pub fn fault_policy(&self) -> &FaultPolicy {
        self.watch.policy()
    }

    /// The faults that end the run after the last [`Platform::read`], by the fault policy
    /// (empty: carry on).
    pub fn servo_faults(&self) -> &[ServoFault] {
        self.watch.faults()
    }

    /// Consecutive missed reads of each joint's servo.
    pub fn missed_reads(&self) -> &[u32; 18] {
        self.watch.misses()
    }

    /// Targets clamped into the joint limits by the last [`Platform::write`].
    pub fn clamps(&self) -> &[Clamp] {
        &self.clamps
    }

    /// How many [`Platform::advance`] calls found their deadline already passed (always 0
    /// under [`Pacing::Unpaced`]).
    pub fn overruns(&self) -> u64 {
        self.overruns
    }

    /// Checks for a servo that reset to the factory ID 1. If ID 1 is not configured (the
    /// common LF coxa 1 → 19 change), an answer from ID 1 is the evidence; if it is, a
    /// corrupted READ from ID 1 while another servo is lost is (two servos answering).
    ///
    /// # Errors
    /// A port failure.
    pub fn detect_reset_servo(&mut self) -> Result<Option<ResetServo>, PlatformError> {
        let ids = self.config.ids();
        let mut lost = Vec::new();
        for (k, &id) in ids.iter().enumerate() {
            match self.bus.ping(id) {
                Ok(_) => {}
                Err(e) if e.is_communication() => lost.push(joint_name(k)),
                Err(e) => return Err(e.into()),
            }
        }
        if !ids.contains(&1) {
            return match self.bus.ping(1) {
                Ok(_) => Ok(Some(ResetServo {
                    lost,
                    collision: false,
                })),
                Err(e) if e.is_communication() => Ok(None),
                Err(e) => Err(e.into()),
            };
        }
        if lost.is_empty() {
            return Ok(None);
        }
        let mut b = [0u8; 2];
        match self.bus.read(1, ax12::PRESENT_POSITION.address, &mut b) {
            Err(
                BusError::Checksum { .. } | BusError::WrongId { .. } | BusError::ReplyLength { .. },
            ) => Ok(Some(ResetServo {
                lost,
                collision: true,
            })),
            Ok(_) | Err(BusError::Timeout { .. }) => Ok(None),
            Err(e) => Err(e.into()),
        }
    }

    /// Pings every configured servo, without moving any: the check that the port is a
    /// Dynamixel bus with this robot on it.
    ///
    /// # Errors
    /// [`PlatformError::MissingServos`] naming the joints whose servos do not answer (all
    /// 18 on a port that is not a bus), or a port failure.
    pub fn check_servos(&mut self) -> Result<(), PlatformError> {
        let mut missing = Vec::new();
        for (k, &id) in self.config.ids().iter().enumerate() {
            match self.bus.ping(id) {
                Ok(_) => {}
                Err(e) if e.is_communication() => missing.push(joint_name(k)),
                Err(e) => return Err(e.into()),
            }
        }
        if missing.is_empty() {
            Ok(())
        } else {
            Err(PlatformError::MissingServos { joints: missing })
        }
    }

    /// Sets Torque Enable of the joints in `which` to `on` with one SYNC_WRITE.
    fn write_torque(&mut self, which: &[bool; 18], on: bool) -> Result<(), PlatformError> {
        let mut n = 0;
        for (k, jc) in self.config.joints.iter().enumerate() {
            if which[k] {
                self.flags[n] = (jc.id, [u8::from(on)]);
                n += 1;
            }
        }
        if n > 0 {
            self.bus
                .sync_write(ax12::TORQUE_ENABLE.address, &self.flags[..n])?;
            for (t, _) in self.torque.iter_mut().zip(which).filter(|(_, w)| **w) {
                *t = Some(on);
            }
        }
        Ok(())
    }

    /// Safe start: reads the present pose (every servo must answer), holds it with torque on,
    /// then moves to `standing` (model joint angles, rad) along a smoothstep in `duration`
    /// seconds at `rate` Hz, and waits until the servos have got there ([`SETTLE_TIME`]).
    /// Returns the feedback at the end.
    ///
    /// # Errors
    /// Missing servos, invalid duration or rate, or a bus failure.
    pub fn safe_start(
        &mut self,
        standing: &[f64; 18],
        duration: f64,
        rate: f64,
    ) -> Result<Feedback, PlatformError> {
        let present = self.read()?;
        let missing: Vec<String> = (0..18)
            .filter(|&k| !present.valid[k])
            .map(joint_name)
            .collect();
        if !missing.is_empty() {
            return Err(PlatformError::MissingServos { joints: missing });
        }
        let from: [f64; 18] = core::array::from_fn(|k| {
            let j = &self.config.joints[k];
            present.position[k].clamp(j.min, j.max)
        });
        self.interpolate(&from, standing, duration, rate, MAX_WAYPOINT_SPEED)?;
        self.settle(standing, rate)
    }

    /// Safe stop: moves from the last commanded pose (or the present one) to `sit` (model
    /// joint angles, rad) in `duration` seconds at `rate` Hz, then switches every servo's
    /// torque off and reads Torque Enable back.
    ///
    /// # Errors
    /// Invalid duration or rate, or a bus failure other than a lost servo.
    pub fn safe_stop(
        &mut self,
        sit: &[f64; 18],
        duration: f64,
        rate: f64,
    ) -> Result<StopReport, PlatformError> {
        let from = self.stop_start()?;
        self.stop_along(&from, sit, duration, rate, MAX_WAYPOINT_SPEED)
    }

    /// The stop after a fault ([`crate::fault`]): as [`DxlPlatform::safe_stop`], with every
    /// joint's speed bounded by the policy's [`FaultPolicy::sit_speed`]: the sit lasts
    /// `duration`, or longer if the largest joint travel needs it (the smoothstep's peak
    /// speed is 1.5 × travel / time). Servos that no longer answer are commanded too (one
    /// that still hears sits with the others) and are reported unconfirmed.
    ///
    /// # Errors
    /// As [`DxlPlatform::safe_stop`].
    pub fn fault_stop(
        &mut self,
        sit: &[f64; 18],
        duration: f64,
        rate: f64,
    ) -> Result<StopReport, PlatformError> {
        let from = self.stop_start()?;
        let speed = self.watch.policy().sit_speed;
        check_positive("sit_speed", speed)?;
        let duration = duration.max(fault_sit_time(&from, sit, speed));
        self.stop_along(&from, sit, duration, rate, speed)
    }

    fn stop_start(&mut self) -> Result<[f64; 18], PlatformError> {
        Ok(match self.last_goal {
            Some(g) => g,
            None => self.read()?.position,
        })
    }

    fn stop_along(
        &mut self,
        from: &[f64; 18],
        sit: &[f64; 18],
        duration: f64,
        rate: f64,
        max_speed: f64,
    ) -> Result<StopReport, PlatformError> {
        self.interpolate(from, sit, duration, rate, max_speed)?;
        // The servos catch up with the last waypoint before they go limp.
        self.settle(sit, rate)?;
        self.write_torque(&[true; 18], false)?;
        let mut report = StopReport {
            torque_off: 0,
            unconfirmed: Vec::new(),
        };
        for (k, jc) in self.config.joints.iter().enumerate() {
            match self.bus.read_u8(jc.id, ax12::TORQUE_ENABLE.address) {
                Ok(0) => report.torque_off += 1,
                Ok(_) => report.unconfirmed.push(joint_name(k)),
                Err(e) if e.is_communication() => report.unconfirmed.push(joint_name(k)),
                Err(e) => return Err(e.into()),
            }
        }
        Ok(report)
    }

    /// Reads every tick at `rate` Hz until each answering servo is at `goal` (within
    /// [`GOAL_TOLERANCE`]) or has stopped short of it (|speed| ≤ [`STOPPED_SPEED`]: held
    /// by a load), for at most [`SETTLE_TIME`] of ticks. Counted in ticks, not by a deadline,
    /// so a late process still gives a lagging servo the whole time. Returns the last feedback.
    fn settle(&mut self, goal: &[f64; 18], rate: f64) -> Result<Feedback, PlatformError> {
        let ticks = (SETTLE_TIME * rate).ceil().max(1.0) as usize;
        let mut fb = self.read()?;
        for _ in 0..ticks {
            let arrived = (0..18).all(|k| {
                !fb.valid[k]
                    || (fb.position[k] - goal[k]).abs() <= GOAL_TOLERANCE
                    || fb.velocity[k].abs() <= STOPPED_SPEED
            });
            if arrived {
                break;
            }
            self.advance(1.0 / rate)?;
            fb = self.read()?;
        }
        Ok(fb)
    }

    /// Commands `from` → `to` along the smoothstep s ↦ 3s² − 2s³ in ⌈duration·rate⌉ ticks.
    /// Each waypoint's moving speed is twice the speed that reaches it in one tick (so a
    /// lagging servo catches up), at least [`MIN_WAYPOINT_SPEED`], at most `max_speed`
    /// (rad/s).
    fn interpolate(
        &mut self,
        from: &[f64; 18],
        to: &[f64; 18],
        duration: f64,
        rate: f64,
        max_speed: f64,
    ) -> Result<(), PlatformError> {
        check_positive("duration", duration)?;
        check_positive("rate", rate)?;
        let steps = (duration * rate).ceil().max(1.0) as usize;
        let dt = 1.0 / rate;
        let max_speed = max_speed.clamp(MIN_WAYPOINT_SPEED, MAX_WAYPOINT_SPEED);
        // The first waypoint holds `from`; a servo still lagging behind it catches up at
        // `max_speed`, not at the AX's unlimited speed 0.
        let mut targets = JointTargets {
            position: *from,
            speed: [max_speed; 18],
            ..JointTargets::default()
        };
        self.write(&targets)?;
        let mut prev = *from;
        for i in 1..=steps {
            let s = i as f64 / steps as f64;
            let w = s * s * (3.0 - 2.0 * s);
            for k in 0..18 {
                let q = from[k] + (to[k] - from[k]) * w;
                targets.position[k] = q;
                // Never 0, which means "maximum speed" on the AX.
                targets.speed[k] =
                    (2.0 * (q - prev[k]).abs() / dt).clamp(MIN_WAYPOINT_SPEED, max_speed);
                prev[k] = q;
            }
            self.write(&targets)?;
            self.advance(dt)?;
        }
        Ok(())
    }
}

/// Lowest moving speed of an interpolation waypoint (rad/s).
pub const MIN_WAYPOINT_SPEED: f64 = 0.3;
/// Highest moving speed of an interpolation waypoint: Moving Speed 1023 (rad/s).
pub const MAX_WAYPOINT_SPEED: f64 = 1023.0 * ax12::RAD_S_PER_SPEED_UNIT;

/// The time (s) a smoothstep from `from` to `to` needs so that no joint exceeds `speed`
/// (rad/s): its peak speed is 1.5 × travel / time.
pub fn fault_sit_time(from: &[f64; 18], to: &[f64; 18], speed: f64) -> f64 {
    let travel = from
        .iter()
        .zip(to)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    1.5 * travel / speed
}
/// The longest wait for the servos to reach the standing pose after a safe start, or the
/// sitting pose before torque goes off (s): a servo lagging 0.15 rad behind its last
/// waypoint catches up at [`MIN_WAYPOINT_SPEED`] in this time.
pub const SETTLE_TIME: f64 = 0.5;

/// How close a settled servo is to its goal (rad): two position ticks, the AX-12A's
/// compliance margin (1 tick) plus one for the reading.
pub const GOAL_TOLERANCE: f64 = 2.0 * ax12::RAD_PER_TICK;

/// Below this speed a servo short of its goal has stopped (rad/s): held by a load, it will
/// not get closer by waiting. Well under [`MIN_WAYPOINT_SPEED`], at which a lagging servo
/// still moves.
pub const STOPPED_SPEED: f64 = 0.05;

fn check_positive(name: &'static str, value: f64) -> Result<(), PlatformError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(PlatformError::Argument {
            name,
            value,
            expected: "a finite number > 0",
        })
    }
}

impl Platform for DxlPlatform {
    type Error = PlatformError;

    /// One READ of addresses 36-41 per servo; `time` is when the reads began. A servo that
    /// does not answer (or answers corrupted, or refuses) is reported in `valid` and
    /// [`DxlPlatform::faults`]; only a port failure is an error. A servo that failed in the
    /// previous tick is tried once, without retries, so a lost servo costs one timeout per
    /// tick instead of `retries + 1`.
    fn read(&mut self) -> Result<Feedback, PlatformError> {
        let mut fb = Feedback {
            time: self.start.elapsed().as_secs_f64(),
            ..Feedback::default()
        };
        let mut buf = [0u8; ax12::FEEDBACK_LEN as usize];
        let retries = self.bus.options().retries;
        for (k, jc) in self.config.joints.iter().enumerate() {
            self.bus
                .set_retries(if self.faults[k].is_some() { 0 } else { retries });
            let reply = self.bus.read(jc.id, ax12::FEEDBACK_ADDRESS, &mut buf);
            self.bus.set_retries(retries);
            match reply {
                Ok(alarms) => {
                    let raw = RawFeedback::from_bytes(buf);
                    fb.position[k] = jc.joint_angle(ax12::ticks_to_rad(raw.position));
                    fb.velocity[k] = jc.direction * ax12::present_speed_to_rad_s(raw.speed);
                    fb.load[k] = jc.direction * ax12::load_to_torque(raw.load);
                    fb.valid[k] = true;
                    self.alarms[k] = alarms;
                    self.faults[k] = None;
                }
                Err(e) => {
                    self.faults[k] = Some(match e {
                        BusError::Timeout { .. } => JointFault::Timeout,
                        BusError::Checksum { .. } => JointFault::Checksum,
                        BusError::WrongId { received, .. } => JointFault::WrongId { received },
                        BusError::ReplyLength { .. } => JointFault::ReplyLength,
                        BusError::Status {
                            refusals, alarms, ..
                        } => {
                            self.alarms[k] = alarms;
                            JointFault::Refused(refusals)
                        }
                        other => return Err(other.into()),
                    });
                }
            }
        }
        self.watch.observe(&self.alarms, &self.faults);
        Ok(fb)
    }

    /// Clamps each target into the joint limits (reported by [`DxlPlatform::clamps`]),
    /// switches torque where `enabled` changed, and sends one SYNC_WRITE of goal position
    /// and moving speed for the enabled joints. Nothing is sent if any target is invalid.
    fn write(&mut self, targets: &JointTargets) -> Result<(), PlatformError> {
        self.clamps.clear();
        let mut n = 0;
        let mut goal = [0.0; 18];
        for (k, jc) in self.config.joints.iter().enumerate() {
            let target = |source| PlatformError::Target {
                joint: joint_name(k),
                source,
            };
            let q = targets.position[k];
            if !q.is_finite() {
                return Err(target(UnitError::NotFinite {
                    register: ax12::GOAL_POSITION.name,
                    value: q,
                }));
            }
            let applied = q.clamp(jc.min, jc.max);
            if applied.to_bits() != q.to_bits() {
                self.clamps.push(Clamp {
                    joint: k,
                    requested: q,
                    applied,
                });
            }
            goal[k] = applied;
            let ticks = ax12::rad_to_ticks(jc.servo_angle(applied)).map_err(target)?;
            let speed = ax12::rad_s_to_moving_speed(targets.speed[k]).map_err(target)?;
            if targets.enabled[k] {
                let (t, s) = (ticks.to_le_bytes(), speed.to_le_bytes());
                self.goals[n] = (jc.id, [t[0], t[1], s[0], s[1]]);
                n += 1;
            }
        }
        let turn_off: [bool; 18] =
            core::array::from_fn(|k| !targets.enabled[k] && self.torque[k] != Some(false));
        let turn_on: [bool; 18] =
            core::array::from_fn(|k| targets.enabled[k] && self.torque[k] != Some(true));
        self.write_torque(&turn_off, false)?;
        if n > 0 {
            self.bus
                .sync_write(ax12::GOAL_POSITION.address, &self.goals[..n])?;
        }
        self.write_torque(&turn_on, true)?;
        self.last_goal = Some(goal);
        Ok(())
    }

    /// Sleeps until the next tick deadline (`dt` after the previous one); a missed deadline
    /// is counted ([`DxlPlatform::overruns`]) and the schedule restarts from now. Returns at
    /// once under [`Pacing::Unpaced`] (no deadline, no overrun).
    fn advance(&mut self, dt: f64) -> Result<(), PlatformError> {
        check_positive("dt", dt)?;
        if self.pacing == Pacing::Unpaced {
            return Ok(());
        }
        let step = Duration::from_secs_f64(dt);
        let now = Instant::now();
        let deadline = self.deadline.map_or(now + step, |d| d + step);
        if deadline > now {
            std::thread::sleep(deadline - now);
            self.deadline = Some(deadline);
        } else {
            self.overruns += 1;
            self.deadline = Some(now);
        }
        Ok(())
    }
}
