//! Spatial (6-D) motion and force vectors as pairs of 3-vectors, the rigid-body inertia and
//! the joint transforms of (38)-(40), for the recursive Newton-Euler algorithm.
//!
//! Notation of Featherstone, *Rigid Body Dynamics Algorithms* (2008), ch. 2: a motion vector
//! is (ω, v) with v the velocity of the body-fixed point at the coordinate origin; a force
//! vector is (n, f) with n the moment about that origin. Both are expressed in the
//! coordinates of the link's own frame.

use crate::math;
use crate::model::Inertial;
use nalgebra::{Matrix3, Vector3};

/// A spatial motion vector (twist or spatial acceleration) in link coordinates.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Twist {
    /// Angular part ω (rad/s) or α (rad/s²).
    pub ang: Vector3<f64>,
    /// Linear part: velocity (m/s) or spatial acceleration (m/s²) of the point at the origin.
    pub lin: Vector3<f64>,
}

/// A spatial force vector in link coordinates.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Wrench {
    /// Moment about the frame origin (N·m).
    pub ang: Vector3<f64>,
    /// Force (N).
    pub lin: Vector3<f64>,
}

/// Mass, first moment and rotational inertia about the frame origin of one rigid link.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidInertia {
    /// Mass m (kg).
    pub mass: f64,
    /// First moment h = m c (kg·m), c the centre of mass in link coordinates.
    pub first_moment: Vector3<f64>,
    /// Rotational inertia about the frame origin, I_c + m(|c|² 1 − c cᵀ) (kg·m²).
    pub inertia_origin: Matrix3<f64>,
}

impl RigidInertia {
    /// From URDF-style parameters (inertia about the centre of mass, in link axes).
    pub fn from_inertial(i: &Inertial) -> Self {
        RigidInertia {
            mass: i.mass,
            first_moment: i.com * i.mass,
            inertia_origin: i.inertia_about_origin(),
        }
    }

    /// Newton-Euler equation of one body: the wrench f = I a + v ×* I v (about the frame
    /// origin) that gives twist `v` the spatial acceleration `a`.
    #[inline]
    pub fn wrench(&self, v: &Twist, a: &Twist) -> Wrench {
        let (m, h, io) = (self.mass, &self.first_moment, &self.inertia_origin);
        // Spatial momentum I v: n = I_o ω + h × v, p = m v + ω × h.
        let n = io * v.ang + h.cross(&v.lin);
        let p = v.lin * m + v.ang.cross(h);
        Wrench {
            ang: io * a.ang + h.cross(&a.lin) + v.ang.cross(&n) + v.lin.cross(&p),
            lin: a.lin * m + a.ang.cross(h) + v.ang.cross(&p),
        }
    }
}

/// Axis of a revolute joint in its own frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Axis {
    /// +y (femur, tibia: eqs 39-40).
    Y,
    /// +z (coxa: eq 38).
    Z,
}

/// The parent-to-child transform of one revolute joint: the child frame sits at `offset`
/// (parent coordinates) rotated by `angle` about `axis`. These are T_bodycoxa (38),
/// T_coxafemur (39) and T_femurtibia (40) in the form the recursion needs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointTransform {
    axis: Axis,
    cos: f64,
    sin: f64,
    offset: Vector3<f64>,
}

impl JointTransform {
    /// Child frame at `offset` (m, parent coordinates), rotated by `angle` (rad) about `axis`.
    #[inline]
    pub fn new(axis: Axis, angle: f64, offset: Vector3<f64>) -> Self {
        let (sin, cos) = math::sin_cos(angle);
        JointTransform {
            axis,
            cos,
            sin,
            offset,
        }
    }

    /// The joint axis as a unit vector of the child frame.
    #[inline]
    pub fn axis(&self) -> Vector3<f64> {
        match self.axis {
            Axis::Y => Vector3::y(),
            Axis::Z => Vector3::z(),
        }
    }

    /// Rotation matrix of the child frame in parent coordinates.
    #[cfg(test)]
    pub fn rotation(&self) -> Matrix3<f64> {
        let (c, s) = (self.cos, self.sin);
        match self.axis {
            Axis::Y => Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c),
            Axis::Z => Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0),
        }
    }

    /// The child frame origin in parent coordinates (m).
    #[cfg(test)]
    pub fn offset(&self) -> Vector3<f64> {
        self.offset
    }

    /// Parent coordinates of a vector into child coordinates: Rᵀ u.
    #[inline]
    fn to_child(&self, u: &Vector3<f64>) -> Vector3<f64> {
        let (c, s) = (self.cos, self.sin);
        match self.axis {
            Axis::Y => Vector3::new(c * u.x - s * u.z, u.y, s * u.x + c * u.z),
            Axis::Z => Vector3::new(c * u.x + s * u.y, -s * u.x + c * u.y, u.z),
        }
    }

    /// Child coordinates of a vector into parent coordinates: R u.
    #[inline]
    fn to_parent(&self, u: &Vector3<f64>) -> Vector3<f64> {
        let (c, s) = (self.cos, self.sin);
        match self.axis {
            Axis::Y => Vector3::new(c * u.x + s * u.z, u.y, -s * u.x + c * u.z),
            Axis::Z => Vector3::new(c * u.x - s * u.y, s * u.x + c * u.y, u.z),
        }
    }

    /// A parent motion vector in child coordinates (ω' = Rᵀω, v' = Rᵀ(v + ω × offset)).
    #[inline]
    pub fn motion_to_child(&self, m: &Twist) -> Twist {
        Twist {
            ang: self.to_child(&m.ang),
            lin: self.to_child(&(m.lin + m.ang.cross(&self.offset))),
        }
    }

    /// A child force vector in parent coordinates (f' = R f, n' = R n + offset × f').
    #[inline]
    pub fn force_to_parent(&self, f: &Wrench) -> Wrench {
        let lin = self.to_parent(&f.lin);
        Wrench {
            ang: self.to_parent(&f.ang) + self.offset.cross(&lin),
            lin,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn specialised_rotations_agree_with_the_matrix() {
        let u = Vector3::new(0.3, -1.2, 0.7);
        for axis in [Axis::Y, Axis::Z] {
            let t = JointTransform::new(axis, 0.83, Vector3::new(0.1, 0.2, -0.3));
            let r = t.rotation();
            assert!((t.to_parent(&u) - r * u).norm() < 1e-15);
            assert!((t.to_child(&u) - r.transpose() * u).norm() < 1e-15);
            assert!(
                (r * t.axis()
                    - r.column(match axis {
                        Axis::Y => 1,
                        Axis::Z => 2,
                    }))
                .norm()
                    < 1e-15
            );
        }
    }

    /// Power is frame independent: (X m)·(X* f) = m·f for the child and parent pair.
    #[test]
    fn motion_and_force_transforms_are_dual() {
        let t = JointTransform::new(Axis::Y, -0.4, Vector3::new(0.05, -0.02, 0.01));
        let m = Twist {
            ang: Vector3::new(0.1, 0.7, -0.2),
            lin: Vector3::new(-0.5, 0.3, 0.9),
        };
        let f = Wrench {
            ang: Vector3::new(0.4, -0.1, 0.25),
            lin: Vector3::new(1.5, -2.0, 0.6),
        };
        let mc = t.motion_to_child(&m);
        let fp = t.force_to_parent(&f);
        let child_power = mc.ang.dot(&f.ang) + mc.lin.dot(&f.lin);
        let parent_power = m.ang.dot(&fp.ang) + m.lin.dot(&fp.lin);
        assert!((child_power - parent_power).abs() < 1e-14);
    }

    /// For a body at rest, f = I a: the force is m·(acceleration of the centre of mass) and
    /// the moment about the origin is I_o α + c × m a.
    #[test]
    fn wrench_of_a_point_mass() {
        let i = RigidInertia::from_inertial(&Inertial {
            mass: 2.0,
            com: Vector3::new(0.0, 0.5, 0.0),
            inertia: Matrix3::zeros(),
        });
        // Spinning about z at ω = 3 rad/s with the origin fixed: centripetal force m ω² r
        // towards the origin.
        let v = Twist {
            ang: Vector3::new(0.0, 0.0, 3.0),
            lin: Vector3::zeros(),
        };
        let w = i.wrench(&v, &Twist::default());
        assert!((w.lin - Vector3::new(0.0, -2.0 * 9.0 * 0.5, 0.0)).norm() < 1e-14);
        assert!(w.ang.norm() < 1e-14);
    }
}
