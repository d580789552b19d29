//! The full state X = [X_a; X_b] of (52) with its first and second time derivatives.

use super::DynamicsError;
use crate::leg::{JointAngles, LegId, PerLeg};
use nalgebra::{SVector, Vector3, Vector6};

/// Positions, velocities and accelerations of `N` generalised coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motion<const N: usize> {
    /// Coordinates.
    pub q: SVector<f64, N>,
    /// Their time derivatives.
    pub qd: SVector<f64, N>,
    /// Their second time derivatives.
    pub qdd: SVector<f64, N>,
}

impl<const N: usize> Default for Motion<N> {
    /// All zero.
    fn default() -> Self {
        Motion::at_rest(SVector::zeros())
    }
}

impl<const N: usize> Motion<N> {
    /// At rest at `q`: zero velocity and acceleration.
    pub fn at_rest(q: SVector<f64, N>) -> Self {
        Motion {
            q,
            qd: SVector::zeros(),
            qdd: SVector::zeros(),
        }
    }

    /// Checks that every entry is finite; `name` is `body` or `joints` in the error.
    fn check(&self, name: [&'static str; 3]) -> Result<(), DynamicsError> {
        for (field, v) in name.into_iter().zip([&self.q, &self.qd, &self.qdd]) {
            if let Some((index, &value)) = v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
                return Err(DynamicsError::NonFinite {
                    field,
                    index,
                    value,
                });
            }
        }
        Ok(())
    }
}

/// The full state of the robot, eq (52): X = [X_a; X_b] with Ẋ and Ẍ.
///
/// - `body`: X_b of (35) = [x, y, z, rot_x, rot_y, rot_z]: the world position of the body
///   frame origin (m) and the Euler angles of R = Rz(rot_z)·Ry(rot_y)·Rx(rot_x) (rad, eq 8);
///   `qd`, `qdd` are the plain time derivatives of those six numbers (m/s, rad/s, ...).
/// - `joints`: X_a of (37), leg-major [θ, φ, ψ] per leg in the order LF, LM, LR, RF, RM, RR
///   (rad, rad/s, rad/s²).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct State {
    /// Body coordinates X_b (35) and their derivatives.
    pub body: Motion<6>,
    /// Joint coordinates X_a (37) and their derivatives.
    pub joints: Motion<18>,
}

impl State {
    /// A state at rest: body at `body_q`, joints at `joints`, all rates zero.
    pub fn at_rest(body_q: Vector6<f64>, joints: &PerLeg<JointAngles>) -> Self {
        State {
            body: Motion::at_rest(body_q),
            joints: Motion::at_rest(SVector::from(joints.to_array())),
        }
    }

    /// Joint angles of `leg` (rad).
    #[inline]
    pub fn leg_angles(&self, leg: LegId) -> JointAngles {
        let i = 3 * leg.index();
        let q = &self.joints.q;
        JointAngles::new(q[i], q[i + 1], q[i + 2])
    }

    /// Rates [θ̇, φ̇, ψ̇] of `leg` (rad/s).
    #[inline]
    pub fn leg_rates(&self, leg: LegId) -> Vector3<f64> {
        self.joints.qd.fixed_rows::<3>(3 * leg.index()).into_owned()
    }

    /// Checks that every coordinate, rate and acceleration is finite.
    ///
    /// # Errors
    /// [`DynamicsError::NonFinite`] naming the first offending entry.
    pub fn check_finite(&self) -> Result<(), DynamicsError> {
        self.body.check(["body.q", "body.qd", "body.qdd"])?;
        self.joints.check(["joints.q", "joints.qd", "joints.qdd"])
    }
}
