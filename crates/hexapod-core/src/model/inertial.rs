//! Rigid-body inertial parameters (URDF `<inertial>`).

use nalgebra::{Matrix3, Vector3};

/// Mass, centre of mass and rotational inertia of one rigid link.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertial {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass in the link frame (m): r_g of eq (55).
    pub com: Vector3<f64>,
    /// Inertia tensor about the centre of mass, in link-frame axes (kg·m²): M of eq (54).
    pub inertia: Matrix3<f64>,
}

impl Inertial {
    /// A solid box of `mass` (kg) and edge lengths `size` (m, along the link axes), centred on
    /// `com`: I = m/12 · diag(b² + c², a² + c², a² + b²).
    pub fn solid_box(mass: f64, com: Vector3<f64>, size: Vector3<f64>) -> Self {
        let (a, b, c) = (size.x, size.y, size.z);
        let k = mass / 12.0;
        Inertial {
            mass,
            com,
            inertia: Matrix3::from_diagonal(&Vector3::new(
                k * (b * b + c * c),
                k * (a * a + c * c),
                k * (a * a + b * b),
            )),
        }
    }

    /// Inertia about the link-frame origin (parallel-axis theorem), kg·m².
    pub fn inertia_about_origin(&self) -> Matrix3<f64> {
        let c = self.com;
        self.inertia + self.mass * (Matrix3::identity() * c.norm_squared() - c * c.transpose())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parallel_axis_of_a_point_mass() {
        let p = Inertial {
            mass: 2.0,
            com: Vector3::new(0.0, 3.0, 0.0),
            inertia: Matrix3::zeros(),
        };
        let i = p.inertia_about_origin();
        assert!((i[(0, 0)] - 18.0).abs() < 1e-12);
        assert!(i[(1, 1)].abs() < 1e-12);
        assert!((i[(2, 2)] - 18.0).abs() < 1e-12);
    }

    #[test]
    fn solid_box_matches_textbook() {
        let b = Inertial::solid_box(12.0, Vector3::zeros(), Vector3::new(1.0, 2.0, 3.0));
        assert!((b.inertia[(0, 0)] - 13.0).abs() < 1e-12);
        assert!((b.inertia[(1, 1)] - 10.0).abs() < 1e-12);
        assert!((b.inertia[(2, 2)] - 5.0).abs() < 1e-12);
    }
}
