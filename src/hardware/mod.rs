//! A session on a real PhantomX (or the emulator of `hexapod dxl emulate`): the controller
//! and run loop of the simulator ([`crate::runtime::run`]) driving the robot on its
//! Dynamixel bus, between a stand-up and a sit-down. `hexapod run` calls [`run_hardware`]
//! and prints its [`HardwareReport`].
//!
//! Sequence (the start and stop of NUKE and hexapod_ros: move from the read pose to the
//! stance, set the feet down, sit down and torque off at the end):
//! 1. the plan ([`RunPlan`]: a walk from the command line, or a scenario's command,
//!    controller and robot) becomes the run's parts, and the controller its initial stance
//!    on the believed terrain, before the bus is touched;
//! 2. open the bus and ping every servo ([`DxlPlatform::check_servos`]) before the log
//!    directory is created or anything moves (a port that is not this robot's bus, e.g.
//!    `/dev/null`, fails here; missing servos run the reset-to-ID-1 check and the error
//!    names the lost joints);
//! 3. safe start ([`DxlPlatform::safe_start`]): read the present pose, then move to the
//!    controller's initial joint targets along a smoothstep (on flat ground the neutral
//!    stance; on a believed ramp the feet already stand on it);
//! 4. the run loop ([`crate::runtime::Run`]) with the walking command, paced by the wall
//!    clock or unpaced for lock-step emulators ([`Pacing`](hexapod_dxl::Pacing));
//! 5. the loop ends at the duration, on the stop flag (Ctrl-C), or when the fault policy
//!    ([`hexapod_dxl::fault`]) names a servo: an alarm (overload, overheating, input
//!    voltage) at once, a servo that stops answering after
//!    [`FaultPolicy::missed_reads`](hexapod_dxl::FaultPolicy) consecutive missed reads; the
//!    fault is logged (MCAP `/log`) and reported naming the servo's ID and joint;
//! 6. the feet are set down ([`settle`]): the controller, told to stand, finishes its
//!    swings until every leg is in stance (at most one gait cycle and
//!    [`SETTLE_MARGIN`]); after a fault only if no faulty servo is on a swinging leg and
//!    every servo still answers;
//! 7. the stop of the fault policy ([`DxlPlatform::stop_run`]): sit down, torque off on all
//!    18, read back; after a fault at a bounded joint speed.
//!
//! Targets clamped into the joint limits are counted per joint, reported, and logged as MCAP
//! `/log` warnings when a joint starts being clamped (never silent).
//! The MCAP log is the simulator's, with the controller's body estimate as the body pose
//! (hardware has no ground truth).
//!
//! [`DxlPlatform::check_servos`]: hexapod_dxl::DxlPlatform::check_servos
//! [`DxlPlatform::safe_start`]: hexapod_dxl::DxlPlatform::safe_start
//! [`DxlPlatform::stop_run`]: hexapod_dxl::DxlPlatform::stop_run

mod error;
mod metered;
mod plan;
mod report;
mod session;
pub mod settle;

pub use error::HardwareError;
pub use plan::{DEFAULT_CONTROL_RATE, RunPlan, Walk};
pub use report::{
    FaultyServo, HardwareReport, JointClamps, ResetServoReport, SettleReport, TickTraffic,
};
pub use session::{
    HardwareRun, MAX_CONTROL_RATE, MAX_POSE_TIME, POSE_TIME, SIT_HEIGHT, run_hardware,
    run_hardware_with, sitting_pose, stand_up_target,
};
pub use settle::SETTLE_MARGIN;
