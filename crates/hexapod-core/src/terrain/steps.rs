//! A staircase.

use super::{Terrain, TerrainError, finite, heading, positive};
use nalgebra::Vector2;

/// A staircase of `count` equal steps: flat at `base` before the start line, then each tread
/// of depth `run` is `rise` higher than the previous one (negative `rise` goes down), and the
/// top tread extends forever.
///
/// With s = (p − start)·u along the heading u of `direction`, the number of risers passed is
/// n = clamp(⌊s/run⌋ + 1, 0, count) for s ≥ 0 and 0 for s < 0; h = base + n·rise.
/// The riser k (k = 0 .. count−1) stands at s = k·run; a point exactly on it belongs to the
/// upper tread. h is piecewise constant, so the gradient is zero everywhere (one-sided
/// value from the tread the point belongs to).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Steps {
    /// A world point (x, y) on the first riser (m).
    pub start: [f64; 2],
    /// Heading of the climbing direction, normal to the risers (rad from world +x).
    pub direction: f64,
    /// Height of each riser (m); negative for a descending staircase.
    pub rise: f64,
    /// Depth of each tread (m), > 0.
    pub run: f64,
    /// Number of risers (≥ 1).
    pub count: u32,
    /// Height before the first riser (m).
    #[cfg_attr(feature = "serde", serde(default))]
    pub base: f64,
}

impl Steps {
    /// A validated staircase.
    ///
    /// # Errors
    /// [`TerrainError`] for a non-finite parameter, a non-positive run or a zero count.
    pub fn new(
        start: [f64; 2],
        direction: f64,
        rise: f64,
        run: f64,
        count: u32,
        base: f64,
    ) -> Result<Self, TerrainError> {
        let s = Steps {
            start,
            direction,
            rise,
            run,
            count,
            base,
        };
        s.validate()?;
        Ok(s)
    }

    /// Checks the parameters (struct literals are not checked).
    ///
    /// # Errors
    /// As [`Steps::new`].
    pub fn validate(&self) -> Result<(), TerrainError> {
        finite("start.x", self.start[0])?;
        finite("start.y", self.start[1])?;
        finite("direction", self.direction)?;
        finite("rise", self.rise)?;
        positive("run", self.run)?;
        positive("count", f64::from(self.count))?;
        finite("base", self.base)?;
        Ok(())
    }

    /// Number of risers passed at (x, y).
    #[inline]
    fn risers(&self, x: f64, y: f64) -> u32 {
        let u = heading(self.direction);
        let s = (x - self.start[0]) * u.x + (y - self.start[1]) * u.y;
        if s < 0.0 {
            return 0;
        }
        // s ≥ 0: truncation is ⌊s/run⌋; `as` saturates for huge s.
        let k = (s / self.run) as u64;
        k.saturating_add(1).min(u64::from(self.count)) as u32
    }
}

impl Terrain for Steps {
    #[inline]
    fn height(&self, x: f64, y: f64) -> f64 {
        self.base + f64::from(self.risers(x, y)) * self.rise
    }

    #[inline]
    fn gradient(&self, _x: f64, _y: f64) -> Vector2<f64> {
        Vector2::zeros()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn treads_and_risers() {
        // A run of 0.25 m keeps the riser positions exact in binary.
        let s = Steps::new([1.0, 0.0], 0.0, 0.03, 0.25, 3, 0.01).unwrap();
        let h = |x| s.height(x, 5.0);
        assert!((h(0.99) - 0.01).abs() < 1e-15);
        assert!(
            (h(1.0) - 0.04).abs() < 1e-15,
            "a riser belongs to the upper tread"
        );
        assert!((h(1.24) - 0.04).abs() < 1e-15);
        assert!((h(1.25) - 0.07).abs() < 1e-15);
        assert!((h(1.55) - 0.10).abs() < 1e-15);
        assert!((h(100.0) - 0.10).abs() < 1e-15, "top tread extends");
        assert!(s.gradient(1.0, 0.0).norm() < 1e-15);
    }

    #[test]
    fn direction_rotates_the_stairs() {
        let s = Steps::new([0.0, 0.0], core::f64::consts::FRAC_PI_2, -0.05, 0.1, 2, 0.0).unwrap();
        assert!((s.height(3.0, 0.15) + 0.10).abs() < 1e-15);
        assert!((s.height(3.0, 0.05) + 0.05).abs() < 1e-15);
        assert!(s.height(3.0, -0.05).abs() < 1e-15);
    }

    #[test]
    fn rejects_bad_parameters() {
        assert!(matches!(
            Steps::new([0.0; 2], 0.0, 0.1, 0.0, 1, 0.0),
            Err(TerrainError::NotPositive { name: "run", .. })
        ));
        assert!(matches!(
            Steps::new([0.0; 2], 0.0, 0.1, 0.1, 0, 0.0),
            Err(TerrainError::NotPositive { name: "count", .. })
        ));
    }
}
