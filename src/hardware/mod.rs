//! A session on a real PhantomX (or the emulator of `hexapod dxl emulate`): the controller
//! and run loop of the simulator ([`crate::runtime::run`]) driving the robot on its
//! Dynamixel bus, between a stand-up and a sit-down. `hexapod run` calls [`run_hardware`]
//! and prints its [`HardwareReport`].
//!
//! Sequence (the start and stop of NUKE and hexapod_ros: move from the read pose to the
//! stance, sit down and torque off at the end):
//! 1. open the bus and ping every servo ([`DxlPlatform::check_servos`]) before the log
//!    directory is created or anything moves (a port that is not this robot's bus, e.g.
//!    `/dev/null`, fails here; missing servos run the reset-to-ID-1 check and the error
//!    names the lost joints);
//! 2. safe start ([`DxlPlatform::safe_start`]): read the present pose, then move to the
//!    model's neutral stance along a smoothstep;
//! 3. the run loop with the walking command; with a duration the robot is told to stop at
//!    that time and the loop runs one more gait cycle so every foot is set down;
//! 4. the loop ends at the duration, on the stop flag (Ctrl-C), or when the fault policy
//!    ([`hexapod_dxl::fault`]) names a servo: an alarm (overload, overheating, input
//!    voltage) at once, a servo that stops answering after
//!    [`FaultPolicy::missed_reads`](hexapod_dxl::FaultPolicy) consecutive missed reads; the
//!    fault is logged (MCAP `/log`) and reported naming the servo's ID and joint;
//! 5. the stop of the fault policy ([`DxlPlatform::stop_run`]): sit down, torque off on all
//!    18, read back; after a fault at a bounded joint speed.
//!
//! Targets clamped into the joint limits are counted per joint and reported (never silent).
//! The MCAP log is the simulator's, with the controller's body estimate as the body pose
//! (hardware has no ground truth).
//!
//! [`DxlPlatform::check_servos`]: hexapod_dxl::DxlPlatform::check_servos
//! [`DxlPlatform::safe_start`]: hexapod_dxl::DxlPlatform::safe_start
//! [`DxlPlatform::stop_run`]: hexapod_dxl::DxlPlatform::stop_run

mod error;
mod metered;
mod report;
mod session;

pub use error::HardwareError;
pub use report::{FaultyServo, HardwareReport, JointClamps, ResetServoReport, TickTraffic};
pub use session::{
    HardwareRun, MAX_CONTROL_RATE, MAX_POSE_TIME, SIT_HEIGHT, run_hardware, sitting_pose,
};
