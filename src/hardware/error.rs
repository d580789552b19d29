//! [`HardwareError`]: why a hardware session failed.

use super::ResetServoReport;
use crate::recorder::RecorderError;
use crate::runtime::RunError;
use crate::scenario::ScenarioError;
use hexapod_core::{ControllerError, ModelError};
use hexapod_dxl::PlatformError;
use std::path::PathBuf;

/// Why [`run_hardware`](super::run_hardware) failed.
#[derive(Debug, thiserror::Error)]
pub enum HardwareError {
    /// A [`HardwareRun`](super::HardwareRun) setting out of its range (checked before the bus
    /// is touched).
    #[error("{field} = {value} is invalid: expected {expected}")]
    Setting {
        /// The field (`control_rate`, `stand_time`, `sit_time`, `duration`).
        field: &'static str,
        /// Its value.
        value: f64,
        /// What is allowed.
        expected: String,
    },
    /// The sitting pose at `sit_height` is out of reach.
    #[error("sit_height = {height} m: {source}")]
    SitHeight {
        /// The body height asked for (m).
        height: f64,
        /// Why the model refused it.
        #[source]
        source: ModelError,
    },
    /// The scenario could not be built (its URDF, terrains or controller settings).
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// The robot description could not be read or is not a valid hexapod.
    #[error("--urdf {}: {message}", path.display())]
    Urdf {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The controller (or its terrain fit) could not be built.
    #[error(transparent)]
    Controller(#[from] ControllerError),
    /// Servos did not answer when the bus was checked or during the safe start; the robot
    /// did not walk.
    #[error("{source}")]
    MissingServos {
        /// The platform's error ([`PlatformError::MissingServos`]).
        source: PlatformError,
        /// A servo found reset to ID 1, the usual reason (`None`: none found or the check
        /// failed).
        reset_servo: Option<ResetServoReport>,
    },
    /// The port or bus failed before or after the run (opening it, the safe start, the
    /// sit-down).
    #[error(transparent)]
    Platform(#[from] PlatformError),
    /// The log's directory could not be created.
    #[error("{}: {source}", path.display())]
    LogDir {
        /// The directory.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The log could not be created.
    #[error(transparent)]
    Log(#[from] RecorderError),
    /// The run loop failed; the robot was sat down on a fresh connection where one opened.
    #[error(transparent)]
    Run(#[from] RunError),
    /// The live view or its teleop source could not start (the robot was sat down).
    #[error("live view: {0}")]
    Live(String),
}
