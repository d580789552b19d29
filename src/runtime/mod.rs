//! The run loop: one loop that joins a controller, a platform and a recorder, for every
//! platform (the simulator, the emulated Dynamixel bus, a real robot, the kinematic
//! playback of `hexapod gait`).
//!
//! Each control tick: [`Platform::read`](hexapod_core::Platform::read) →
//! [`Controller::tick`](hexapod_core::Controller::tick) (which runs the terrain fit and
//! Algorithm 1 itself) → `write` → `advance` → metrics and log. The control rate is the loop's; the simulator integrates its physics
//! at its own rate inside `advance`.

mod drift;
mod kinematic;
mod metrics;
mod pacer;
mod parallel;
mod run_loop;
pub mod teleop;
mod truth;

pub use drift::{DriftOffset, DriftedTerrain, OdometryDrift};
pub use kinematic::KinematicPlatform;
pub use metrics::{FALL_AIRBORNE, FALL_TILT, Metrics, MetricsReport};
pub use pacer::{MAX_CATCH_UP, MAX_SPEED, Pacer};
pub use parallel::{run_parallel, worker_count};
pub use run_loop::{Run, RunError, RunOutcome, RunParts, SharedTerrain, TickView, run};
pub use truth::{Observe, Truth};
