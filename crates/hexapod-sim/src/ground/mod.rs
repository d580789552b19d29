//! What the robot stands on: the ground (flat, or a heightfield sampled from any
//! [`hexapod_core::Terrain`]) and box obstacles, some of them hidden from the controller.

mod heightfield;
mod obstacle;

pub use heightfield::{HeightGrid, Rect};
pub use obstacle::Obstacle;

use crate::error::SimError;
use hexapod_core::Terrain;

/// The ground collider.
#[derive(Clone, Debug, PartialEq)]
pub enum Ground {
    /// A horizontal plane at `height` (m): an exact half-space, the fast path.
    Flat {
        /// Ground height (m).
        height: f64,
    },
    /// A heightfield: any terrain (ramps, sinusoids, steps, heightmaps) sampled on a grid.
    Heightfield(HeightGrid),
}

impl Ground {
    /// Flat ground at `height` (m).
    pub fn flat(height: f64) -> Ground {
        Ground::Flat { height }
    }

    /// `terrain` sampled over `rect` every `resolution` metres (see [`HeightGrid::sample`]).
    ///
    /// # Errors
    /// As [`HeightGrid::sample`].
    pub fn from_terrain(
        terrain: &dyn Terrain,
        rect: Rect,
        resolution: f64,
    ) -> Result<Ground, SimError> {
        HeightGrid::sample(terrain, rect, resolution).map(Ground::Heightfield)
    }

    /// Ground height at world (x, y) (m), as the collider has it (the triangulated surface for
    /// a heightfield; the edge value outside its rectangle).
    pub fn height_at(&self, x: f64, y: f64) -> f64 {
        match self {
            Ground::Flat { height } => *height,
            Ground::Heightfield(grid) => grid.height_at(x, y),
        }
    }
}

/// Everything in the world that is not the robot.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// The ground.
    pub ground: Ground,
    /// Box obstacles standing on (or in) the ground.
    pub obstacles: Vec<Obstacle>,
}

impl Scene {
    /// Flat ground at height 0 and nothing on it.
    pub fn flat() -> Scene {
        Scene {
            ground: Ground::flat(0.0),
            obstacles: Vec::new(),
        }
    }

    /// The obstacles the controller's terrain model may know about (those not
    /// `hidden_from_controller`).
    pub fn visible_obstacles(&self) -> impl Iterator<Item = &Obstacle> {
        self.obstacles.iter().filter(|o| !o.hidden_from_controller)
    }
}
