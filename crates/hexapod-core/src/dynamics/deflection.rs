//! A torque model beyond the paper: each servo's own torque law at its measured deflection
//! ([`StanceForces::Deflection`]).
//!
//! A position-controlled AX-12A produces τ_j = τ_stall · d(goal_j − q_j) − (τ_stall/ω₀) · q̇_j
//! ([`ServoLaw`]): the compliance duty of the position error it reads, on the motor's
//! speed–torque line. That is the torque it applies to its link and what its Present Load
//! reports, in stance and in the air alike: in swing it is the link's inverse dynamics
//! including the accelerations the 1 kHz servo loop imposes, which no 50 Hz estimate of
//! q̈ resolves; at lift-off and landing it follows the load as the leg's deflection builds
//! up or relaxes, not the gait's schedule. A stance leg's torques then say which foot force
//! the ground applies: τ_l = τ_a,l − J_lᵀ f_l gives f_l = J_l⁻ᵀ (τ_a,l − τ_l).
//!
//! The model needs the goals the servos track ([`Compliance::commanded`]) besides the state;
//! it uses the measured angles and speeds as the servo reads them, so it estimates the
//! torques from the deflection rather than predicting them from the dynamics alone.
//!
//! In Algorithm 1 (lines 5-7, [`DynamicsData::deflection_touchdown`]) the hypothesis "leg i
//! touched down" takes the other legs' forces from their deflections and gives leg i what
//! they leave of the body wrench W: f_i minimises ‖Ā_iᵀ f_i − (W − Σ_{l≠i} Ā_lᵀ f_l)‖²,
//! (1 − r̂_i²) f_i = F_r − r_i × M_r for the residual wrench [F_r; M_r] (Ā_i = [1 | −r̂_i] as
//! in `dynamics/support.rs`). It predicts the load the leg carries now, where (53) predicts
//! the share it will carry, so a lightly touching foot gives less evidence: measured over
//! the paper's experiments (`hexapod experiment paper`, 10 seeds) it detects later than (53)
//! (obstacle: accuracy 77 % against 82 %, mean latency 2.6 against 1.9 ticks), and (53)
//! stays the default of [`crate::touchdown::TouchdownConfig::stance_forces`].

use super::compliance::{foot_wrench, regular_inverse};
use super::{Compliance, ConstrainedTorques, DynamicsData, DynamicsError, StanceForces};
use crate::leg::{JointAngles, LegId, PerLeg};
use crate::servo::ax12::ServoLaw;
use nalgebra::{Matrix3, SVector, Vector3, Vector6};

/// The torques (N·m, leg-major) of servos with torque law `law` tracking `commanded` (rad)
/// at the measured joint angles `q` (rad) and rates `qd` (rad/s).
pub fn servo_torques(
    law: &ServoLaw,
    commanded: &PerLeg<JointAngles>,
    q: &SVector<f64, 18>,
    qd: &SVector<f64, 18>,
) -> SVector<f64, 18> {
    SVector::from_fn(|k, _| {
        let goal = commanded[LegId::ALL[k / 3]].to_array()[k % 3];
        law.torque(goal, q[k], qd[k])
    })
}

/// The foot force f (body frame, N) whose wrench Āᵀ f = [f; r × f] about the body origin is
/// closest (least squares) to `wrench` for a foot at `r` (m, body frame):
/// (1 − r̂²) f = F − r × M.
pub fn closest_foot_force(r: &Vector3<f64>, wrench: &Vector6<f64>) -> Vector3<f64> {
    let rh = r.cross_matrix();
    let force = wrench.fixed_rows::<3>(0).into_owned();
    let moment = wrench.fixed_rows::<3>(3).into_owned();
    // 1 − r̂² = (1 + |r|²) 1 − r rᵀ has eigenvalues 1 and 1 + |r|²: always invertible.
    let gram = Matrix3::identity() - rh * rh;
    let rhs = force - r.cross(&moment);
    gram.cholesky()
        .map_or_else(|| Vector3::repeat(f64::NAN), |c| c.solve(&rhs))
}

impl DynamicsData {
    /// The servos' torques at their measured deflection ([`StanceForces::Deflection`],
    /// `dynamics/deflection.rs`) for the evaluated state and the goals
    /// `compliance.commanded`, every joint by `compliance.servo`; the contact forces are
    /// those the stance legs of `ip` show, R J_l⁻ᵀ (τ_a,l − τ_l) (world axes, ground on foot).
    ///
    /// # Errors
    /// [`DynamicsError::MissingInput`] without goals, [`DynamicsError::InvalidCompliance`]
    /// for non-finite inputs, [`DynamicsError::SingularLeg`] for a stance leg whose
    /// Jacobian cannot be inverted, [`DynamicsError::Overflow`] for a non-finite result.
    pub fn deflection_torques(
        &self,
        ip: &PerLeg<bool>,
        compliance: &Compliance,
    ) -> Result<ConstrainedTorques, DynamicsError> {
        let tau = self.servo_torques(compliance)?;
        let mut contact_forces = PerLeg([Vector3::zeros(); 6]);
        for (leg, &s) in ip.iter() {
            if s {
                contact_forces[leg] = self.rotation() * self.shown_force(leg, &tau)?;
            }
        }
        finite(ConstrainedTorques {
            tau,
            contact_forces,
        })
    }

    /// Algorithm 1, lines 5-7, with [`StanceForces::Deflection`]: the torques if `leg`
    /// touched down now. Every other leg carries the force its servos show (in the air:
    /// about none); `leg` carries the rest of the body wrench (the module's least-squares
    /// force) and gets the torques τ_a − Jᵀ f of that force. Rows of the other legs: their
    /// servo torques; contact forces: those of `ip` and `leg`.
    ///
    /// # Errors
    /// As [`DynamicsData::deflection_torques`].
    pub fn deflection_touchdown(
        &self,
        ip: &PerLeg<bool>,
        leg: LegId,
        compliance: &Compliance,
    ) -> Result<ConstrainedTorques, DynamicsError> {
        let servo = self.servo_torques(compliance)?;
        let mut residual = *self.body_wrench();
        let mut forces = PerLeg([Vector3::zeros(); 6]);
        for other in LegId::ALL.into_iter().filter(|&l| l != leg) {
            // Every other leg, grounded or not: a leg in the air shows (about) no force, and
            // one that landed with `leg` in the same tick (a tripod's three) shows its share.
            let f = self.shown_force(other, &servo)?;
            residual -= foot_wrench(&self.feet()[other], &f);
            if ip[other] {
                forces[other] = f;
            }
        }
        forces[leg] = closest_foot_force(&self.feet()[leg], &residual);
        let mut with = *ip;
        with[leg] = true;
        let mut out = self.loaded(&with, &forces)?;
        for (other, &s) in ip.iter() {
            if s && other != leg {
                let i = 3 * other.index();
                out.tau
                    .fixed_rows_mut::<3>(i)
                    .copy_from(&servo.fixed_rows::<3>(i));
            }
        }
        finite(out)
    }

    /// The 18 servo torques of [`DynamicsData::deflection_torques`].
    fn servo_torques(&self, compliance: &Compliance) -> Result<SVector<f64, 18>, DynamicsError> {
        compliance.validate()?;
        let commanded = compliance
            .commanded
            .as_ref()
            .ok_or(DynamicsError::MissingInput {
                field: "commanded",
                model: StanceForces::Deflection.name(),
            })?;
        Ok(servo_torques(
            &compliance.servo,
            commanded,
            self.joint_angles(),
            self.joint_rates(),
        ))
    }

    /// The body-frame foot force J⁻ᵀ (τ_a − τ) that leg `leg`'s torques `tau` (its rows of
    /// the 18) show.
    fn shown_force(
        &self,
        leg: LegId,
        tau: &SVector<f64, 18>,
    ) -> Result<Vector3<f64>, DynamicsError> {
        let i = 3 * leg.index();
        let inv = regular_inverse(leg, &self.jacobians()[leg])?;
        let residual = self.tau_a().fixed_rows::<3>(i) - tau.fixed_rows::<3>(i);
        Ok(inv.transpose() * residual)
    }
}

/// `out`, or [`DynamicsError::Overflow`] if a torque is not finite.
fn finite(out: ConstrainedTorques) -> Result<ConstrainedTorques, DynamicsError> {
    if out.tau.iter().all(|v| v.is_finite()) {
        Ok(out)
    } else {
        Err(DynamicsError::Overflow { field: "tau" })
    }
}
