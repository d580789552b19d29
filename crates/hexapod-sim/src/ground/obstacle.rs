//! Box obstacles (the paper's Fig. 14 block).

use crate::error::SimError;
use serde::{Deserialize, Serialize};

/// A fixed box in the world. `hidden_from_controller` marks the paper's software-invisible
/// obstacle (Fig. 14): the physics has it, the controller's terrain model must not. The flag
/// is only data here; whoever builds the controller's terrain honours it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Obstacle {
    /// World position of the box centre (m).
    pub center: [f64; 3],
    /// Edge lengths along the box's own x, y, z axes (m).
    pub size: [f64; 3],
    /// Rotation about world z (rad).
    #[serde(default)]
    pub yaw: f64,
    /// True if the controller is not told about this box.
    #[serde(default)]
    pub hidden_from_controller: bool,
}

impl Obstacle {
    /// A box of `size` (m) resting on height `ground` with its centre above (x, y).
    pub fn on_ground(x: f64, y: f64, ground: f64, size: [f64; 3]) -> Obstacle {
        Obstacle {
            center: [x, y, ground + 0.5 * size[2]],
            size,
            yaw: 0.0,
            hidden_from_controller: false,
        }
    }

    /// The same box, hidden from the controller.
    pub fn hidden(mut self) -> Obstacle {
        self.hidden_from_controller = true;
        self
    }

    /// Checks that the centre and yaw are finite and the edges positive.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] naming the bad field.
    pub fn validate(&self) -> Result<(), SimError> {
        const CENTER: [&str; 3] = [
            "obstacle.center[0]",
            "obstacle.center[1]",
            "obstacle.center[2]",
        ];
        const SIZE: [&str; 3] = ["obstacle.size[0]", "obstacle.size[1]", "obstacle.size[2]"];
        for i in 0..3 {
            if !self.center[i].is_finite() {
                return Err(SimError::InvalidParameter {
                    name: CENTER[i],
                    value: self.center[i],
                    reason: "must be finite",
                });
            }
            if !(self.size[i].is_finite() && self.size[i] > 0.0) {
                return Err(SimError::InvalidParameter {
                    name: SIZE[i],
                    value: self.size[i],
                    reason: "must be > 0",
                });
            }
        }
        if !self.yaw.is_finite() {
            return Err(SimError::InvalidParameter {
                name: "obstacle.yaw",
                value: self.yaw,
                reason: "must be finite",
            });
        }
        Ok(())
    }
}
