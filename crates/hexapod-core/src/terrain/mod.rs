//! Terrain elevation h(x, y) (paper eq 17 and §II-B): the trait every terrain implements,
//! and the terrain types.
//!
//! | type | h(x, y) | needs |
//! |---|---|---|
//! | [`Flat`] | constant | |
//! | [`Ramp`] | flat, then an inclined plane past a start line | |
//! | [`Sine`] | A·(sin(x/λ) + cos(y/λ)), the terrain of the paper's Fig. 6 | |
//! | [`Steps`] | a staircase of equal treads | |
//! | [`Boxes`] | a base plane with rectangular blocks or pits | `alloc` |
//! | [`HeightGrid`] | bilinear interpolation of a regular grid | `alloc` |
//!
//! Heightmap files (CSV, 16-bit grayscale PNG) load into a [`HeightGrid`] with `std`
//! ([`HeightGrid::from_csv_file`], [`HeightGrid::from_png_file`]). [`TerrainModel`] holds
//! any of the types; with the `serde` feature `TerrainDesc` describes one in TOML or JSON.
//!
//! Gradient convention at discontinuities (step edges, block edges, the ramp's start line):
//! every point belongs to exactly one smooth piece, stated by each type, and
//! [`Terrain::gradient`] is the gradient of that piece, i.e. the one-sided limit from
//! inside it. Flat pieces therefore report a zero gradient right up to their edge.

#[cfg(feature = "alloc")]
mod boxes;
mod displaced;
mod error;
mod flat;
#[cfg(feature = "alloc")]
mod grid;
#[cfg(feature = "std")]
mod heightmap_file;
#[cfg(feature = "alloc")]
mod model;
mod ramp;
mod sine;
mod steps;

#[cfg(feature = "alloc")]
pub use boxes::{Block, Boxes};
pub use displaced::Displaced;
pub use error::TerrainError;
pub use flat::Flat;
#[cfg(feature = "alloc")]
pub use grid::{HeightGrid, RowOrder};
#[cfg(feature = "std")]
pub use heightmap_file::{HeightmapError, HeightmapErrorKind, HeightmapSpec};
#[cfg(feature = "alloc")]
pub use model::TerrainModel;
#[cfg(all(feature = "std", feature = "serde"))]
pub use model::desc::{HeightmapDesc, HeightmapFormat};
#[cfg(all(feature = "alloc", feature = "serde"))]
pub use model::{
    TerrainDesc,
    desc::{FlatDesc, TerrainDescError},
};
pub use ramp::Ramp;
pub use sine::Sine;
pub use steps::Steps;

use nalgebra::{Vector2, Vector3};

/// An elevation function h(x, y) over the world plane (z up), in metres.
pub trait Terrain {
    /// Height h(x, y) of the ground at world (x, y) (m).
    fn height(&self, x: f64, y: f64) -> f64;

    /// Gradient (∂h/∂x, ∂h/∂y) at world (x, y) (dimensionless). Where h is not
    /// differentiable (steps, box edges) it is the one-sided value documented by the type.
    fn gradient(&self, x: f64, y: f64) -> Vector2<f64>;

    /// Height and gradient together, `(h, ∇h)`; types override it when both share work
    /// (e.g. the sines and cosines of [`Sine`]).
    #[inline]
    fn height_gradient(&self, x: f64, y: f64) -> (f64, Vector2<f64>) {
        (self.height(x, y), self.gradient(x, y))
    }

    /// Upward unit normal (−∂h/∂x, −∂h/∂y, 1)/‖·‖ of the ground at world (x, y).
    #[inline]
    fn normal(&self, x: f64, y: f64) -> Vector3<f64> {
        let g = self.gradient(x, y);
        Vector3::new(-g.x, -g.y, 1.0).normalize()
    }
}

impl<T: Terrain + ?Sized> Terrain for &T {
    #[inline]
    fn height(&self, x: f64, y: f64) -> f64 {
        (**self).height(x, y)
    }
    #[inline]
    fn gradient(&self, x: f64, y: f64) -> Vector2<f64> {
        (**self).gradient(x, y)
    }
    #[inline]
    fn height_gradient(&self, x: f64, y: f64) -> (f64, Vector2<f64>) {
        (**self).height_gradient(x, y)
    }
}

/// Checks that `value` is finite; `name` names the parameter in the error.
pub(crate) fn finite(name: &'static str, value: f64) -> Result<f64, TerrainError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(TerrainError::NotFinite { name, value })
    }
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64, TerrainError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(TerrainError::NotPositive { name, value })
    }
}

/// Unit vector of the heading `direction` (rad from world +x, counter-clockwise).
#[inline]
pub(crate) fn heading(direction: f64) -> Vector2<f64> {
    let (s, c) = crate::math::sin_cos(direction);
    Vector2::new(c, s)
}

#[cfg(test)]
pub(crate) mod test_util {
    //! Finite-difference check shared by the terrain tests.
    use super::Terrain;

    /// Asserts that `t.gradient` matches central differences of `t.height` at (x, y) and
    /// that `height_gradient` agrees with the separate calls.
    pub fn assert_gradient_fd<T: Terrain>(t: &T, x: f64, y: f64, tol: f64) {
        let d = 1e-6;
        let gx = (t.height(x + d, y) - t.height(x - d, y)) / (2.0 * d);
        let gy = (t.height(x, y + d) - t.height(x, y - d)) / (2.0 * d);
        let g = t.gradient(x, y);
        assert!(
            (g.x - gx).abs() < tol && (g.y - gy).abs() < tol,
            "gradient at ({x}, {y}): analytic {g:?}, finite differences ({gx}, {gy})"
        );
        let (h, g2) = t.height_gradient(x, y);
        assert!((h - t.height(x, y)).abs() < 1e-15 && (g2 - g).norm() < 1e-15);
    }
}
