//! A terrain raised (or lowered) by a constant.

use super::Terrain;
use nalgebra::Vector2;

/// `terrain` shifted vertically by `dz` (m): h'(x, y) = h(x, y) + dz, same gradient. The
/// closed loop plans on the believed terrain corrected by the height offset it has sensed
/// ([`crate::ControllerData::ground_offset`]).
#[derive(Clone, Copy, Debug)]
pub struct Raised<'a, T: Terrain + ?Sized> {
    /// The terrain.
    pub terrain: &'a T,
    /// The vertical shift (m).
    pub dz: f64,
}

impl<T: Terrain + ?Sized> Terrain for Raised<'_, T> {
    #[inline]
    fn height(&self, x: f64, y: f64) -> f64 {
        self.terrain.height(x, y) + self.dz
    }
    #[inline]
    fn gradient(&self, x: f64, y: f64) -> Vector2<f64> {
        self.terrain.gradient(x, y)
    }
    #[inline]
    fn height_gradient(&self, x: f64, y: f64) -> (f64, Vector2<f64>) {
        let (h, g) = self.terrain.height_gradient(x, y);
        (h + self.dz, g)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::terrain::Sine;

    #[test]
    fn shifts_the_height_and_keeps_the_gradient() {
        let s = Sine::default();
        let r = Raised {
            terrain: &s,
            dz: -0.012,
        };
        for (x, y) in [(0.0, 0.0), (0.13, -0.4), (1.0, 2.0)] {
            assert!((r.height(x, y) - (s.height(x, y) - 0.012)).abs() < 1e-15);
            assert_eq!(r.gradient(x, y), s.gradient(x, y));
            let (h, g) = r.height_gradient(x, y);
            assert!((h - r.height(x, y)).abs() < 1e-15);
            assert_eq!(g, s.gradient(x, y));
        }
    }
}
