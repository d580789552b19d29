//! A flat floor meeting an inclined plane at a straight line (paper Figs. 7-8, 15).

use super::{Terrain, TerrainError, finite, heading};
use crate::math;
use nalgebra::Vector2;

/// Flat at height `base` up to the start line, then rising at `angle` along `direction`.
///
/// With u = (cos direction, sin direction) and s = (p − start)·u the signed distance past
/// the start line, h = base + tan(angle)·max(s, 0). A negative angle makes a downhill ramp.
/// h is continuous; its gradient jumps at the line. Points with s ≤ 0 belong to the flat
/// piece (zero gradient), points with s > 0 to the ramp (gradient tan(angle)·u).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Ramp {
    /// Inclination of the ramp (rad), in (−π/2, π/2); positive rises along `direction`.
    pub angle: f64,
    /// A world point (x, y) on the start line (m).
    pub start: [f64; 2],
    /// Heading of the uphill direction, normal to the start line (rad from world +x).
    pub direction: f64,
    /// Height of the flat part (m).
    #[cfg_attr(feature = "serde", serde(default))]
    pub base: f64,
}

impl Ramp {
    /// A validated ramp.
    ///
    /// # Errors
    /// [`TerrainError`] for a non-finite parameter or an angle outside (−π/2, π/2).
    pub fn new(
        angle: f64,
        start: [f64; 2],
        direction: f64,
        base: f64,
    ) -> Result<Self, TerrainError> {
        let r = Ramp {
            angle,
            start,
            direction,
            base,
        };
        r.validate()?;
        Ok(r)
    }

    /// Checks the parameters (struct literals are not checked).
    ///
    /// # Errors
    /// As [`Ramp::new`].
    pub fn validate(&self) -> Result<(), TerrainError> {
        if self.angle.is_nan() || self.angle.abs() >= core::f64::consts::FRAC_PI_2 {
            return Err(TerrainError::RampAngle { value: self.angle });
        }
        finite("start.x", self.start[0])?;
        finite("start.y", self.start[1])?;
        finite("direction", self.direction)?;
        finite("base", self.base)?;
        Ok(())
    }

    /// Slope tan(angle) and the uphill unit vector u.
    #[inline]
    fn slope_dir(&self) -> (f64, Vector2<f64>) {
        let (s, c) = math::sin_cos(self.angle);
        (s / c, heading(self.direction))
    }

    /// Signed distance s of (x, y) past the start line along u (m).
    #[inline]
    fn past(&self, u: &Vector2<f64>, x: f64, y: f64) -> f64 {
        (x - self.start[0]) * u.x + (y - self.start[1]) * u.y
    }
}

impl Terrain for Ramp {
    #[inline]
    fn height(&self, x: f64, y: f64) -> f64 {
        self.height_gradient(x, y).0
    }

    #[inline]
    fn gradient(&self, x: f64, y: f64) -> Vector2<f64> {
        self.height_gradient(x, y).1
    }

    #[inline]
    fn height_gradient(&self, x: f64, y: f64) -> (f64, Vector2<f64>) {
        let (k, u) = self.slope_dir();
        let s = self.past(&u, x, y);
        if s > 0.0 {
            (self.base + k * s, u * k)
        } else {
            (self.base, Vector2::zeros())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::terrain::test_util::assert_gradient_fd;

    #[test]
    fn heights_on_both_sides() {
        let r = Ramp::new(0.3, [1.0, 0.0], 0.0, 0.02).unwrap();
        assert!((r.height(0.5, 7.0) - 0.02).abs() < 1e-15);
        assert!((r.height(1.5, -3.0) - (0.02 + 0.5 * 0.3f64.tan())).abs() < 1e-15);
        // The start line itself is flat-side.
        assert!(r.gradient(1.0, 0.0).norm() < 1e-15);
    }

    #[test]
    fn oblique_ramp_gradient_matches_finite_differences() {
        let r = Ramp::new(-0.4, [0.2, -0.1], 2.0, 0.0).unwrap();
        let u = heading(2.0);
        for i in 1..8 {
            let d = f64::from(i) * 0.1;
            // Away from the line on both sides.
            assert_gradient_fd(&r, 0.2 + u.x * d, -0.1 + u.y * d, 1e-7);
            assert_gradient_fd(&r, 0.2 - u.x * d, -0.1 - u.y * d, 1e-7);
        }
        let g = r.gradient(0.2 + u.x, -0.1 + u.y);
        assert!((g.norm() - 0.4f64.tan()).abs() < 1e-12);
    }

    #[test]
    fn rejects_vertical_ramp() {
        assert_eq!(
            Ramp::new(core::f64::consts::FRAC_PI_2, [0.0; 2], 0.0, 0.0),
            Err(TerrainError::RampAngle {
                value: core::f64::consts::FRAC_PI_2
            })
        );
        assert!(Ramp::new(0.1, [f64::INFINITY, 0.0], 0.0, 0.0).is_err());
    }
}
