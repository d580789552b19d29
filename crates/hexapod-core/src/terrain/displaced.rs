//! A terrain displaced horizontally and vertically.

use super::Terrain;
use nalgebra::Vector2;

/// `terrain` looked up `shift` further along and raised by `dz` (m, world frame):
/// h'(x, y) = h(x + shift_x, y + shift_y) + dz, with the gradient of h at the shifted point.
/// The closed loop plans on the believed terrain corrected by what its feet sensed: the
/// height offset ([`crate::ControllerData::ground_offset`]) and the horizontal misplacement
/// ([`crate::ControllerData::ground_shift`]).
#[derive(Clone, Copy, Debug)]
pub struct Displaced<'a, T: Terrain + ?Sized> {
    /// The terrain.
    pub terrain: &'a T,
    /// The vertical shift (m).
    pub dz: f64,
    /// The horizontal shift (m): the terrain is looked up at (x, y) + shift.
    pub shift: Vector2<f64>,
}

impl<T: Terrain + ?Sized> Terrain for Displaced<'_, T> {
    #[inline]
    fn height(&self, x: f64, y: f64) -> f64 {
        self.terrain.height(x + self.shift.x, y + self.shift.y) + self.dz
    }
    #[inline]
    fn gradient(&self, x: f64, y: f64) -> Vector2<f64> {
        self.terrain.gradient(x + self.shift.x, y + self.shift.y)
    }
    #[inline]
    fn height_gradient(&self, x: f64, y: f64) -> (f64, Vector2<f64>) {
        let (h, g) = self
            .terrain
            .height_gradient(x + self.shift.x, y + self.shift.y);
        (h + self.dz, g)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::terrain::Sine;

    #[test]
    fn shifts_the_lookup_and_raises_the_height() {
        let s = Sine::default();
        let d = Displaced {
            terrain: &s,
            dz: -0.012,
            shift: Vector2::new(0.03, -0.02),
        };
        for (x, y) in [(0.0, 0.0), (0.13, -0.4), (1.0, 2.0)] {
            let (xs, ys) = (x + 0.03, y - 0.02);
            assert!((d.height(x, y) - (s.height(xs, ys) - 0.012)).abs() < 1e-15);
            assert_eq!(d.gradient(x, y), s.gradient(xs, ys));
            let (h, g) = d.height_gradient(x, y);
            assert!((h - d.height(x, y)).abs() < 1e-15);
            assert_eq!(g, s.gradient(xs, ys));
        }
    }
}
