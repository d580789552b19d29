//! Terrain elevation h(x, y) (paper eq 17 and §II-B): the trait every terrain implements,
//! and the terrain types.

mod flat;

pub use flat::Flat;

use nalgebra::Vector2;

/// An elevation function h(x, y) over the world plane (z up), in metres.
pub trait Terrain {
    /// Height h(x, y) of the ground at world (x, y) (m).
    fn height(&self, x: f64, y: f64) -> f64;

    /// Gradient (∂h/∂x, ∂h/∂y) at world (x, y) (dimensionless). Where h is not
    /// differentiable (steps, box edges) it is the one-sided value documented by the type.
    fn gradient(&self, x: f64, y: f64) -> Vector2<f64>;
}

impl<T: Terrain + ?Sized> Terrain for &T {
    fn height(&self, x: f64, y: f64) -> f64 {
        (**self).height(x, y)
    }
    fn gradient(&self, x: f64, y: f64) -> Vector2<f64> {
        (**self).gradient(x, y)
    }
}
