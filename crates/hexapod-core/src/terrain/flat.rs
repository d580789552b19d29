//! Flat ground.

use super::Terrain;
use nalgebra::Vector2;

/// Horizontal ground at a constant height (m).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Flat {
    /// Ground height (m).
    pub height: f64,
}

impl Terrain for Flat {
    fn height(&self, _x: f64, _y: f64) -> f64 {
        self.height
    }
    fn gradient(&self, _x: f64, _y: f64) -> Vector2<f64> {
        Vector2::zeros()
    }
}
