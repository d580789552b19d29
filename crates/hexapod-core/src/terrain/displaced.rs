//! A terrain displaced by a planar rigid motion and a height offset.

use super::Terrain;
use nalgebra::{Matrix2, Vector2};

/// `terrain` looked up at a rigidly moved point and raised by `dz` (m, rad; world frame):
/// h'(p) = h(R(yaw) p + shift) + dz for p = (x, y), with R(yaw) the planar rotation; its
/// gradient is R(yaw)ᵀ ∇h at the moved point. The closed loop plans on the believed terrain
/// corrected by what its feet sensed: the height offset
/// ([`crate::touchdown::ClosedLoopData::ground_offset`]) and the planar misplacement
/// ([`crate::touchdown::ClosedLoopData::ground_shift`], [`crate::touchdown::ClosedLoopData::ground_yaw`]).
#[derive(Clone, Copy, Debug)]
pub struct Displaced<'a, T: Terrain + ?Sized> {
    /// The terrain.
    pub terrain: &'a T,
    /// The vertical shift (m).
    pub dz: f64,
    /// The horizontal shift (m), applied after the rotation.
    pub shift: Vector2<f64>,
    /// The rotation about world z (rad), about the world origin.
    pub yaw: f64,
}

impl<T: Terrain + ?Sized> Displaced<'_, T> {
    /// R(yaw).
    fn rotation(&self) -> Matrix2<f64> {
        let (s, c) = crate::math::sin_cos(self.yaw);
        Matrix2::new(c, -s, s, c)
    }

    /// Where (x, y) is looked up in `terrain` (m).
    pub fn moved(&self, x: f64, y: f64) -> Vector2<f64> {
        self.rotation() * Vector2::new(x, y) + self.shift
    }
}

impl<T: Terrain + ?Sized> Terrain for Displaced<'_, T> {
    #[inline]
    fn height(&self, x: f64, y: f64) -> f64 {
        let q = self.moved(x, y);
        self.terrain.height(q.x, q.y) + self.dz
    }
    #[inline]
    fn gradient(&self, x: f64, y: f64) -> Vector2<f64> {
        let q = self.moved(x, y);
        self.rotation().transpose() * self.terrain.gradient(q.x, q.y)
    }
    #[inline]
    fn height_gradient(&self, x: f64, y: f64) -> (f64, Vector2<f64>) {
        let q = self.moved(x, y);
        let (h, g) = self.terrain.height_gradient(q.x, q.y);
        (h + self.dz, self.rotation().transpose() * g)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::terrain::Sine;

    #[test]
    fn moves_the_lookup_and_raises_the_height() {
        let s = Sine::default();
        let d = Displaced {
            terrain: &s,
            dz: -0.012,
            shift: Vector2::new(0.03, -0.02),
            yaw: 0.3,
        };
        let (sn, cs) = 0.3f64.sin_cos();
        for (x, y) in [(0.0, 0.0), (0.13, -0.4), (1.0, 2.0)] {
            let (xs, ys) = (cs * x - sn * y + 0.03, sn * x + cs * y - 0.02);
            assert!((d.height(x, y) - (s.height(xs, ys) - 0.012)).abs() < 1e-15);
            let (h, g) = d.height_gradient(x, y);
            assert!((h - d.height(x, y)).abs() < 1e-15);
            assert_eq!(g, d.gradient(x, y));
            // The gradient is that of h' itself: central differences.
            let e = 1e-6;
            let fd = Vector2::new(
                (d.height(x + e, y) - d.height(x - e, y)) / (2.0 * e),
                (d.height(x, y + e) - d.height(x, y - e)) / (2.0 * e),
            );
            assert!((g - fd).norm() < 1e-7, "{g:?} vs {fd:?}");
        }
    }
}
