//! [`HardwareReport`]: what a hardware session did, for the user and for `report.json`.

use hexapod_dxl::platform::ResetServo;
use serde::Serialize;
use std::path::PathBuf;

/// How often one joint's target was clamped into its limits.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct JointClamps {
    /// The joint (`lf.coxa`, ...).
    pub joint: String,
    /// Ticks in which its target was clamped.
    pub count: u64,
    /// Largest |requested − applied| (rad).
    pub worst: f64,
}

/// Bus traffic per control tick (one read + one write), as the host counted it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct TickTraffic {
    /// Ticks counted.
    pub ticks: u64,
    /// Mean bytes per tick, both directions.
    pub mean_bytes: f64,
    /// Most bytes in one tick.
    pub max_bytes: u64,
    /// Fewest bytes in one tick.
    pub min_bytes: u64,
    /// Packets per tick (mean, retries included).
    pub mean_packets: f64,
    /// Retried transactions in all ticks.
    pub retries: u64,
    /// Wire time of the mean bytes at the line baud, 10 bits per byte (s).
    pub wire_time: f64,
    /// Mean wall-clock time from the start of a read to the end of the write (s): wire
    /// time plus servo reply delays plus host and adapter latency.
    pub mean_io_time: f64,
    /// Longest such time (s).
    pub max_io_time: f64,
    /// Control rate achieved: ticks per second between the first and last read (Hz; 0
    /// with fewer than two ticks). Unpaced, as fast as the bus and the host allow.
    pub achieved_rate: f64,
}

/// The first half of the stop: the feet set down before the sit ([`super::settle`]).
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize)]
pub struct SettleReport {
    /// Control ticks run with the standing command after the walk ended.
    pub ticks: u64,
    /// True if every leg was in stance before the sit-down began.
    pub standing: bool,
    /// Why the feet were not set down (after a fault), if they were not.
    pub skipped: Option<String>,
}

/// The outcome of a hardware run.
#[derive(Clone, Debug, Serialize)]
pub struct HardwareReport {
    /// Control ticks run by the loop.
    pub ticks: u64,
    /// Run time of the loop (s).
    pub duration: f64,
    /// Why the loop ended: `duration`, `interrupt` or `fault`.
    pub stopped_by: &'static str,
    /// The scenario run (`hexapod run --scenario`), if any.
    pub scenario: Option<String>,
    /// The controller: `stock` or `closed_loop`.
    pub controller: &'static str,
    /// The pacing: `real_time` or `unpaced` (lock-step emulators).
    pub pacing: &'static str,
    /// The feet set down before the sit.
    pub settle: SettleReport,
    /// The platform's fault, if one ended the run.
    pub fault: Option<String>,
    /// The servos whose fault ended the run ([`hexapod_dxl::fault`]); the others then sat
    /// down at a bounded speed ([`hexapod_dxl::DxlPlatform::fault_stop`]).
    pub faulty_servos: Vec<FaultyServo>,
    /// Largest |measured − stand-up target| joint angle after the safe start (rad). The
    /// target is the controller's initial stance on the believed terrain.
    pub stand_error: f64,
    /// Largest |stand-up target − neutral stance| joint angle (rad): how far the believed
    /// terrain moves the initial stance from the flat one.
    pub stand_offset: f64,
    /// Largest |first loop target − stand-up target| joint angle (rad), from a standing
    /// tick: the step the controller's first tick asks of the stood-up robot.
    pub first_step: f64,
    /// Joints whose targets were clamped (only those clamped at least once).
    pub clamps: Vec<JointClamps>,
    /// Per-tick bus traffic.
    pub traffic: TickTraffic,
    /// Ticks whose deadline had already passed.
    pub overruns: u64,
    /// Ticks in which some leg's IK failed (targets held).
    pub ik_failures: u32,
    /// Joints with torque off read back after the safe stop, and those unconfirmed.
    pub torque_off: usize,
    /// Joints whose torque state could not be read back.
    pub torque_unconfirmed: Vec<String>,
    /// A servo found reset to ID 1 (checked when a servo was lost).
    pub reset_servo: Option<ResetServoReport>,
    /// The MCAP log.
    pub log: PathBuf,
}

/// A servo named by the fault policy.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct FaultyServo {
    /// Its ID.
    pub id: u8,
    /// Its joint (`rm.femur`, ...).
    pub joint: String,
}

/// [`ResetServo`] for the report.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct ResetServoReport {
    /// Joints whose configured servo no longer answers.
    pub lost: Vec<String>,
    /// True if ID 1 is also configured and the two now collide.
    pub collision: bool,
}

impl From<ResetServo> for ResetServoReport {
    fn from(r: ResetServo) -> Self {
        ResetServoReport {
            lost: r.lost,
            collision: r.collision,
        }
    }
}
