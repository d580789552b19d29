//! Scalar math that works with `std` or with `libm` (no_std).
//!
//! `f64::sin` and friends are inherent methods only when `std` is linked; these wrappers go
//! through nalgebra's scalar traits, which use `std` or `libm` as the features select.

use nalgebra::{ComplexField, RealField};

/// Sine of `x` (radians).
#[inline]
pub fn sin(x: f64) -> f64 {
    ComplexField::sin(x)
}

/// Cosine of `x` (radians).
#[inline]
pub fn cos(x: f64) -> f64 {
    ComplexField::cos(x)
}

/// Sine and cosine of `x` (radians).
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    ComplexField::sin_cos(x)
}

/// Square root of `x`.
#[inline]
pub fn sqrt(x: f64) -> f64 {
    ComplexField::sqrt(x)
}

/// Arc cosine of `x` (radians, in [0, π]).
#[inline]
pub fn acos(x: f64) -> f64 {
    ComplexField::acos(x)
}

/// Four-quadrant arc tangent of `y / x` (radians, in (−π, π]).
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    RealField::atan2(y, x)
}

/// Euclidean length of the 2-D vector (x, y) without undue overflow or underflow: finite
/// for every finite (x, y) whose length is below `f64::MAX` (a plain `sqrt(x² + y²)` is
/// infinite from |x| ≈ 1.3e154 on).
#[inline]
pub fn hypot(x: f64, y: f64) -> f64 {
    ComplexField::hypot(x, y)
}

/// `x` rounded to the nearest integer, halves away from zero.
#[inline]
pub fn round(x: f64) -> f64 {
    ComplexField::round(x)
}

/// Wraps an angle to (−π, π].
#[inline]
pub fn wrap_angle(a: f64) -> f64 {
    use core::f64::consts::{PI, TAU};
    let mut w = a % TAU;
    if w > PI {
        w -= TAU;
    } else if w <= -PI {
        w += TAU;
    }
    w
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::PI;

    #[test]
    fn wrap_angle_maps_into_half_open_interval() {
        assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(-PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(0.5) - 0.5).abs() < 1e-15);
        assert!((wrap_angle(-7.0) - (-7.0 + 2.0 * PI)).abs() < 1e-12);
    }

    #[test]
    fn trig_wrappers_agree_with_identities() {
        for i in -20..20 {
            let x = f64::from(i) * 0.37;
            let (s, c) = sin_cos(x);
            assert!((s - sin(x)).abs() < 1e-15 && (c - cos(x)).abs() < 1e-15);
            assert!((s * s + c * c - 1.0).abs() < 1e-15);
            assert!((atan2(s, c) - wrap_angle(x)).abs() < 1e-12);
        }
        assert!((acos(0.0) - PI / 2.0).abs() < 1e-15);
        assert!((sqrt(2.0) * sqrt(2.0) - 2.0).abs() < 1e-15);
    }
}
