//! The sinusoidal terrain of the paper's Fig. 6.

use super::{Terrain, TerrainError, finite, positive};
use crate::math;
use nalgebra::Vector2;

/// h(x, y) = A·(sin(x/λ) + cos(y/λ)): the paper's Fig. 6 terrain with A = 50 mm and
/// λ = 100 mm (§II-B). λ is the length the argument is divided by, so the spatial period is
/// 2πλ (≈ 0.628 m by default). Smooth everywhere.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct Sine {
    /// Amplitude A (m).
    pub amplitude: f64,
    /// Wavelength parameter λ (m): the divisor of x and y inside sin and cos.
    pub wavelength: f64,
}

impl Default for Sine {
    /// The paper's terrain: A = 0.05 m, λ = 0.1 m.
    fn default() -> Self {
        Sine {
            amplitude: 0.05,
            wavelength: 0.1,
        }
    }
}

impl Sine {
    /// A validated sinusoid.
    ///
    /// # Errors
    /// [`TerrainError`] if the amplitude is not finite or the wavelength not positive.
    pub fn new(amplitude: f64, wavelength: f64) -> Result<Self, TerrainError> {
        let s = Sine {
            amplitude,
            wavelength,
        };
        s.validate()?;
        Ok(s)
    }

    /// Checks the parameters (struct literals are not checked).
    ///
    /// # Errors
    /// As [`Sine::new`].
    pub fn validate(&self) -> Result<(), TerrainError> {
        finite("amplitude", self.amplitude)?;
        positive("wavelength", self.wavelength)?;
        Ok(())
    }
}

impl Terrain for Sine {
    #[inline]
    fn height(&self, x: f64, y: f64) -> f64 {
        self.amplitude * (math::sin(x / self.wavelength) + math::cos(y / self.wavelength))
    }

    #[inline]
    fn gradient(&self, x: f64, y: f64) -> Vector2<f64> {
        self.height_gradient(x, y).1
    }

    #[inline]
    fn height_gradient(&self, x: f64, y: f64) -> (f64, Vector2<f64>) {
        let (sx, cx) = math::sin_cos(x / self.wavelength);
        let (sy, cy) = math::sin_cos(y / self.wavelength);
        let k = self.amplitude / self.wavelength;
        (self.amplitude * (sx + cy), Vector2::new(k * cx, -k * sy))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::terrain::test_util::assert_gradient_fd;

    #[test]
    fn paper_values() {
        let s = Sine::default();
        // h(0, 0) = A·(0 + 1); h(λπ/2, λπ) = A·(1 − 1).
        assert!((s.height(0.0, 0.0) - 0.05).abs() < 1e-15);
        let l = 0.1 * core::f64::consts::PI;
        assert!(s.height(l / 2.0, l).abs() < 1e-15);
        assert!((s.height(l / 2.0, 0.0) - 0.1).abs() < 1e-15);
    }

    #[test]
    fn gradient_matches_finite_differences() {
        let s = Sine::new(0.03, 0.07).unwrap();
        for i in -10..10 {
            let x = f64::from(i) * 0.037;
            let y = f64::from(i) * -0.051 + 0.2;
            assert_gradient_fd(&s, x, y, 1e-7);
        }
    }

    #[test]
    fn rejects_bad_parameters() {
        assert_eq!(
            Sine::new(0.05, 0.0),
            Err(TerrainError::NotPositive {
                name: "wavelength",
                value: 0.0
            })
        );
        assert!(matches!(
            Sine::new(f64::NAN, 0.1),
            Err(TerrainError::NotFinite {
                name: "amplitude",
                ..
            })
        ));
    }
}
