//! Scenarios: TOML descriptions of a simulated run (robot, terrain, obstacles, command,
//! controller options, simulator settings, seed), read with serde and `deny_unknown_fields`.
//!
//! ```toml
//! name = "flat_walk"
//! description = "Tripod walk on flat ground"
//! duration = 10.0          # s
//! seed = 1
//!
//! [command]
//! gait = "tripod"          # ripple, ripple-smooth, amble, amble-smooth, tripod, wave
//! vx = 0.05                # m/s, body frame
//! vy = 0.0                 # m/s
//! yaw_rate = 0.0           # rad/s
//! lift_height = 0.03       # m
//! start = 1.0              # s standing before walking
//! # step_time = 0.098      # s per gait step (NUKE's tranTime), the gait's own if absent
//!
//! [terrain]                # what the physics has (see hexapod_core::terrain::TerrainDesc)
//! type = "flat"
//!
//! [controller]
//! mode = "stock"           # stock (open loop, NUKE-like) or closed_loop (Algorithm 1)
//! control_rate = 50.0      # Hz
//! terrain_fit = "full"     # full (eq 19), height_only (eq 58) or off
//! # terrain = { type = "flat" }   # what the controller believes, if not the real terrain
//! # terrain_offset = 0.0          # m, added to the believed terrain (mismodelling)
//!
//! [controller.touchdown]   # closed-loop settings (hexapod_core::touchdown::TouchdownConfig);
//! step = 0.01              # its defaults if absent; ignored by the stock controller
//!
//! [[obstacles]]            # boxes in the physics; hidden ones are unknown to the controller
//! center = [0.4, 0.0, 0.015]
//! size = [0.1, 0.3, 0.03]
//! hidden_from_controller = true
//!
//! [sim]                    # hexapod_sim::SimConfig (physics_rate, contact, servo, ...)
//! physics_rate = 1000.0
//!
//! [conditions]             # odometry drift and terrain mismodelling (see `conditions`)
//! drift_velocity = [0.0, 0.0]   # m/s, estimated minus true body position per second
//! drift_yaw_rate = 0.0          # rad/s
//! [conditions.random]      # per-seed draws, e.g. the drift direction or obstacle position
//! drift_speed = [0.0, 0.002]
//! drift_heading = [-3.1416, 3.1416]
//! ```

mod build;
pub mod conditions;
mod log;
mod shipped;
mod spec;

pub use build::{BuiltScenario, ControllerTerrain, PHANTOMX_URDF};
pub use conditions::{Conditions, ConditionsSpec};
pub use shipped::{SHIPPED, shipped, shipped_names};
pub use spec::{
    CommandSpec, ControllerMode, ControllerSpec, FitSolverSpec, GroundSpec, MAX_DURATION,
    MAX_NAME_LEN, Scenario, name_problem,
};

use std::path::{Path, PathBuf};

/// The largest scenario file read (bytes): 1 MiB, a hundred times the largest shipped one.
pub const MAX_SCENARIO_BYTES: u64 = 1 << 20;

/// Why a scenario could not be loaded or built.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("scenario {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// The TOML is malformed or a field is missing, unknown or of the wrong type; the message
    /// names the field and the line.
    #[error("scenario {path}: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// The parser's message, with the field path and position.
        message: String,
    },
    /// A value is out of its range.
    #[error("scenario {path}: `{field}` = {value}: {reason}")]
    Invalid {
        /// The file.
        path: PathBuf,
        /// Dotted field path.
        field: String,
        /// The value.
        value: String,
        /// What is expected.
        reason: String,
    },
    /// Neither a scenario file nor the name of a shipped scenario.
    #[error(
        "scenario `{arg}`: no such file, and no shipped scenario of that name (shipped: {available})"
    )]
    Unknown {
        /// What was asked for.
        arg: String,
        /// The shipped scenario names, comma-separated.
        available: String,
    },
    /// The terrain description could not be built.
    #[error("scenario {path}: `{field}`: {message}")]
    Terrain {
        /// The file.
        path: PathBuf,
        /// Which terrain (`terrain` or `controller.terrain`).
        field: &'static str,
        /// What is wrong.
        message: String,
    },
}

impl ScenarioError {
    /// What kind of problem it is, one word: `io`, `parse`, `invalid`, `terrain` or
    /// `unknown` (the CLI's JSON error `details.problem`, Python's `ScenarioError.kind`).
    pub fn kind(&self) -> &'static str {
        match self {
            ScenarioError::Io { .. } => "io",
            ScenarioError::Parse { .. } => "parse",
            ScenarioError::Invalid { .. } => "invalid",
            ScenarioError::Unknown { .. } => "unknown",
            ScenarioError::Terrain { .. } => "terrain",
        }
    }
}

impl Scenario {
    /// Reads and validates a scenario file. Relative paths inside it (heightmaps) are
    /// resolved against its directory.
    ///
    /// # Errors
    /// [`ScenarioError`] naming the file and the field.
    pub fn load(path: impl AsRef<Path>) -> Result<Scenario, ScenarioError> {
        let path = path.as_ref();
        let io = |source| ScenarioError::Io {
            path: path.to_path_buf(),
            source,
        };
        // Bounded: a device such as /dev/zero or a runaway file is an error, not a hang.
        let text =
            hexapod_core::input_file::read_text_limited(path, MAX_SCENARIO_BYTES).map_err(io)?;
        Scenario::from_toml(&text, path)
    }

    /// Parses and validates scenario text; `path` names it in errors and anchors relative
    /// paths.
    ///
    /// # Errors
    /// [`ScenarioError::Parse`] or [`ScenarioError::Invalid`].
    pub fn from_toml(text: &str, path: &Path) -> Result<Scenario, ScenarioError> {
        let mut s = Scenario::parsed(toml::from_str(text), path)?;
        s.text = text.to_owned();
        Ok(s)
    }

    /// Validates a scenario given as a TOML table (built in code, e.g. from a Python dict);
    /// `path` names it in errors and anchors relative paths. Errors name the field path
    /// (``in `command` ``) instead of a line.
    ///
    /// # Errors
    /// [`ScenarioError::Parse`] or [`ScenarioError::Invalid`].
    pub fn from_table(table: toml::Table, path: &Path) -> Result<Scenario, ScenarioError> {
        Scenario::parsed(table.try_into(), path)
    }

    fn parsed(
        parsed: Result<Scenario, toml::de::Error>,
        path: &Path,
    ) -> Result<Scenario, ScenarioError> {
        let mut s = parsed.map_err(|e| ScenarioError::Parse {
            path: path.to_path_buf(),
            message: e.to_string().trim_end().to_owned(),
        })?;
        s.source = path.to_path_buf();
        s.validate()?;
        Ok(s)
    }
}
