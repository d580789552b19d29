//! A base plane with rectangular blocks (obstacles) and pits.

use super::{Terrain, TerrainError};
use crate::math;
use alloc::vec::Vec;
use nalgebra::Vector2;

/// One rectangular block: a vertical prism whose top is at world height `top`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Block {
    /// Centre of the footprint, world (x, y) (m).
    pub center: [f64; 2],
    /// Footprint lengths along the block's own x and y axes (m), > 0.
    pub size: [f64; 2],
    /// Heading of the block's x axis (rad from world +x).
    #[cfg_attr(feature = "serde", serde(default))]
    pub yaw: f64,
    /// World height of the top face (m); below the base plane it is a pit.
    pub top: f64,
}

impl Block {
    /// Whether world (x, y) lies in the closed footprint.
    #[inline]
    pub fn contains(&self, x: f64, y: f64) -> bool {
        let (s, c) = math::sin_cos(self.yaw);
        let (dx, dy) = (x - self.center[0], y - self.center[1]);
        let (lx, ly) = (c * dx + s * dy, -s * dx + c * dy);
        lx.abs() <= 0.5 * self.size[0] && ly.abs() <= 0.5 * self.size[1]
    }
}

/// Rectangular blocks on a horizontal base plane: h is the highest `top` among the blocks
/// whose closed footprint contains (x, y), or `base` where none does.
///
/// h is piecewise constant, so the gradient is zero everywhere; footprint edges belong to
/// the block (one-sided value from its flat top).
#[derive(Clone, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Boxes {
    /// Height of the base plane (m).
    #[cfg_attr(feature = "serde", serde(default))]
    pub base: f64,
    /// The blocks.
    pub blocks: Vec<Block>,
}

impl Boxes {
    /// Validated blocks on a base plane.
    ///
    /// # Errors
    /// [`TerrainError`] naming the first block with a non-finite value or non-positive size.
    pub fn new(base: f64, blocks: Vec<Block>) -> Result<Self, TerrainError> {
        let b = Boxes { base, blocks };
        b.validate()?;
        Ok(b)
    }

    /// Checks the parameters (struct literals are not checked).
    ///
    /// # Errors
    /// As [`Boxes::new`].
    pub fn validate(&self) -> Result<(), TerrainError> {
        super::finite("base", self.base)?;
        for (index, b) in self.blocks.iter().enumerate() {
            let err = |name, value| TerrainError::Block { index, name, value };
            let finite = [
                ("center.x", b.center[0]),
                ("center.y", b.center[1]),
                ("yaw", b.yaw),
                ("top", b.top),
            ];
            if let Some(&(n, v)) = finite.iter().find(|(_, v)| !v.is_finite()) {
                return Err(err(n, v));
            }
            for (n, v) in [("size.x", b.size[0]), ("size.y", b.size[1])] {
                if !(v.is_finite() && v > 0.0) {
                    return Err(err(n, v));
                }
            }
        }
        Ok(())
    }
}

impl Terrain for Boxes {
    fn height(&self, x: f64, y: f64) -> f64 {
        self.blocks
            .iter()
            .filter(|b| b.contains(x, y))
            .map(|b| b.top)
            .reduce(f64::max)
            .unwrap_or(self.base)
    }

    #[inline]
    fn gradient(&self, _x: f64, _y: f64) -> Vector2<f64> {
        Vector2::zeros()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::vec;

    fn scene() -> Boxes {
        Boxes::new(
            0.01,
            vec![
                Block {
                    center: [1.0, 0.0],
                    size: [0.4, 0.2],
                    yaw: 0.0,
                    top: 0.05,
                },
                Block {
                    center: [1.0, 0.0],
                    size: [0.1, 0.1],
                    yaw: core::f64::consts::FRAC_PI_4,
                    top: 0.08,
                },
                Block {
                    center: [-1.0, 0.0],
                    size: [0.2, 0.2],
                    yaw: 0.0,
                    top: -0.04,
                },
            ],
        )
        .unwrap()
    }

    #[test]
    fn highest_block_wins_edges_belong_to_block() {
        let b = scene();
        assert!((b.height(0.0, 0.0) - 0.01).abs() < 1e-15);
        assert!((b.height(1.15, 0.05) - 0.05).abs() < 1e-15);
        assert!(
            (b.height(1.2, 0.1) - 0.05).abs() < 1e-15,
            "closed footprint"
        );
        assert!((b.height(1.0, 0.0) - 0.08).abs() < 1e-15);
        // The 45°-rotated block covers (1.06, 0) (local (0.042, -0.042)) but not (1.0, 0.075)
        // (local (0.053, 0.053)).
        assert!((b.height(1.06, 0.0) - 0.08).abs() < 1e-15);
        assert!((b.height(1.0, 0.075) - 0.05).abs() < 1e-15);
        assert!((b.height(-1.0, 0.05) + 0.04).abs() < 1e-15, "pit");
        assert!(b.gradient(1.0, 0.0).norm() < 1e-15);
    }

    #[test]
    fn names_the_bad_block() {
        let mut blocks = scene().blocks;
        blocks[2].size[1] = 0.0;
        assert_eq!(
            Boxes::new(0.0, blocks),
            Err(TerrainError::Block {
                index: 2,
                name: "size.y",
                value: 0.0
            })
        );
    }
}
