//! The per-tick workspace of the dynamic model and the torque queries of (53) and
//! Algorithm 1.

use super::DynamicsError;
use super::compliance::{Compliance, StanceForces, cartesian_stiffness, compliant_forces};
use super::euler::EulerMap;
use super::model::DynamicsModel;
use super::rnea::leg_transforms;
use super::rnea::{body_generalized_force, chain_transforms, foot_and_jacobian, inverse_dynamics};
use super::state::State;
use super::support::{contact_force, gram_term, loaded_leg_torques, solve_gram};
use crate::leg::{JointAngles, LegId, PerLeg};
use nalgebra::{Matrix3, Matrix6, SVector, Vector3, Vector6};

/// Constrained actuator torques of (53) for one choice of stance flags ip.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConstrainedTorques {
    /// τ = τ_a + (−A_c⁺ B_c)ᵀ τ_b (53): the 18 actuator torques (N·m, leg-major, about each
    /// joint's +axis, applied by the servo to its child link).
    pub tau: SVector<f64, 18>,
    /// (A_c⁺)ᵀ τ_b per leg: the minimum-norm force of the ground on each stance foot (N,
    /// world axes); zero for swing legs. The feet push on the ground with the opposite force.
    pub contact_forces: PerLeg<Vector3<f64>>,
}

/// Preallocated workspace and results of the dynamic model for one state (the *Data* half of
/// the Model/Data split).
///
/// [`DynamicsData::update`] evaluates τ_a, τ_b of (56)-(57) and caches everything (53) needs
/// that does not depend on the stance flags: the body wrench, the body-frame feet and foot
/// Jacobians, and each leg's term of A_cᵀA_c. [`DynamicsData::torques`] then evaluates (53)
/// for any ip, and [`DynamicsData::touchdown`] the hypothetical "leg i grounded now" of
/// Algorithm 1, each for the price of a 6×6 Cholesky solve. Nothing allocates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DynamicsData {
    tau_a: SVector<f64, 18>,
    tau_b: Vector6<f64>,
    wrench: Vector6<f64>,
    rotation: Matrix3<f64>,
    position: Vector3<f64>,
    feet: PerLeg<Vector3<f64>>,
    jacobians: PerLeg<Matrix3<f64>>,
    gram: PerLeg<Matrix6<f64>>,
    joint_angles: SVector<f64, 18>,
    joint_rates: SVector<f64, 18>,
}

impl DynamicsData {
    /// A workspace for `model`, holding the results of the all-zero state (body at the world
    /// origin, legs stretched horizontally, at rest) until the first [`DynamicsData::update`].
    pub fn new(model: &DynamicsModel) -> Self {
        let mut data = DynamicsData {
            tau_a: SVector::zeros(),
            tau_b: Vector6::zeros(),
            wrench: Vector6::zeros(),
            rotation: Matrix3::identity(),
            position: Vector3::zeros(),
            feet: PerLeg([Vector3::zeros(); 6]),
            jacobians: PerLeg([Matrix3::zeros(); 6]),
            gram: PerLeg([Matrix6::zeros(); 6]),
            joint_angles: SVector::zeros(),
            joint_rates: SVector::zeros(),
        };
        // The zero state of a validated model with finite gravity cannot overflow.
        let _ = data.evaluate(model, &State::default());
        data
    }

    /// Evaluates τ_a and τ_b of (56)-(57) for `state` and caches the stance-independent parts
    /// of (53). On error the previous results are kept.
    ///
    /// # Errors
    /// [`DynamicsError::NonFinite`] naming the first NaN or infinite input, or
    /// [`DynamicsError::Overflow`] if a finite but huge input overflowed a result.
    pub fn update(&mut self, model: &DynamicsModel, state: &State) -> Result<(), DynamicsError> {
        state.check_finite()?;
        self.evaluate(model, state)
    }

    fn evaluate(&mut self, model: &DynamicsModel, state: &State) -> Result<(), DynamicsError> {
        let eta = state.body.q.fixed_rows::<3>(3).into_owned();
        let euler = EulerMap::new(&eta);
        let chains = chain_transforms(model, state);
        let (tau_a, w) = inverse_dynamics(model, state, &euler, &chains);
        let tau_b = body_generalized_force(&euler, &w);
        if !tau_a.iter().all(|v| v.is_finite()) {
            return Err(DynamicsError::Overflow { field: "tau_a" });
        }
        if !tau_b.iter().all(|v| v.is_finite()) {
            return Err(DynamicsError::Overflow { field: "tau_b" });
        }
        self.tau_a = tau_a;
        self.tau_b = tau_b;
        self.wrench = Vector6::new(w.lin.x, w.lin.y, w.lin.z, w.ang.x, w.ang.y, w.ang.z);
        self.rotation = euler.rotation;
        self.position = state.body.q.fixed_rows::<3>(0).into_owned();
        self.joint_angles = state.joints.q;
        self.joint_rates = state.joints.qd;
        for leg in LegId::ALL {
            let (foot, jacobian) = foot_and_jacobian(&chains[leg], model.leg(leg).tibia_length);
            self.feet[leg] = foot;
            self.jacobians[leg] = jacobian;
            self.gram[leg] = gram_term(&foot);
        }
        Ok(())
    }

    /// τ_a of (56): generalised forces of the 18 joint coordinates of the unconstrained robot
    /// (N·m, leg-major).
    #[inline]
    pub fn tau_a(&self) -> &SVector<f64, 18> {
        &self.tau_a
    }

    /// τ_b of (57): generalised forces of X_b = [x, y, z, rot_x, rot_y, rot_z] of the
    /// unconstrained robot (N along world x, y, z; N·m conjugate to the plain Euler-angle
    /// rates).
    #[inline]
    pub fn tau_b(&self) -> &Vector6<f64> {
        &self.tau_b
    }

    /// The wrench W = Ψ⁻ᵀ τ_b the body needs, [force; moment about the body origin], in body
    /// coordinates (N, N·m): what the free-flyer joint of a floating-base RNEA reports.
    #[inline]
    pub fn body_wrench(&self) -> &Vector6<f64> {
        &self.wrench
    }

    /// Body-frame foot positions of the evaluated state (m).
    #[inline]
    pub fn feet(&self) -> &PerLeg<Vector3<f64>> {
        &self.feet
    }

    /// The joint angles X_a of the evaluated state (rad, leg-major).
    #[inline]
    pub fn joint_angles(&self) -> &SVector<f64, 18> {
        &self.joint_angles
    }

    /// The joint rates Ẋ_a of the evaluated state (rad/s, leg-major).
    #[inline]
    pub fn joint_rates(&self) -> &SVector<f64, 18> {
        &self.joint_rates
    }

    /// The body's orientation R (body to world) of the evaluated state.
    #[inline]
    pub fn rotation(&self) -> &Matrix3<f64> {
        &self.rotation
    }

    /// Body-frame foot Jacobians ∂p/∂[θ, φ, ψ] of the evaluated state (m/rad).
    #[inline]
    pub fn jacobians(&self) -> &PerLeg<Matrix3<f64>> {
        &self.jacobians
    }

    /// The spring deflection of `leg` for the compliant model ([`Compliance::deflection`]):
    /// the foot pinned at `pin` (world, m) seen from the evaluated body pose, minus the foot
    /// the commanded joint angles `commanded` (rad) would reach, FK (38)-(40) (m, body frame).
    pub fn pin_deflection(
        &self,
        model: &DynamicsModel,
        leg: LegId,
        commanded: &JointAngles,
        pin: &Vector3<f64>,
    ) -> Vector3<f64> {
        let q = Vector3::new(commanded.theta, commanded.phi, commanded.psi);
        let joints = leg_transforms(model, leg, &q);
        let (goal, _) = foot_and_jacobian(&joints, model.leg(leg).tibia_length);
        self.rotation.tr_mul(&(pin - self.position)) - goal
    }

    /// The compliant model's inputs for feet pinned at `pins` (world, m; `None`: unknown)
    /// with the servos commanded to `commanded` (rad; `None`: unknown) and joint stiffness
    /// `stiffness` (N·m/rad): each leg with both a pin and a command gets its
    /// [`DynamicsData::pin_deflection`], the others none; the commands are kept for
    /// [`StanceForces::Deflection`].
    pub fn pinned_compliance(
        &self,
        model: &DynamicsModel,
        stiffness: Vector3<f64>,
        commanded: Option<&PerLeg<JointAngles>>,
        pins: &PerLeg<Option<Vector3<f64>>>,
    ) -> Compliance {
        let mut c = Compliance {
            stiffness,
            commanded: commanded.copied(),
            ..Compliance::default()
        };
        if let Some(q) = commanded {
            for leg in LegId::ALL {
                if let Some(pin) = &pins[leg] {
                    c.deflection[leg] = self.pin_deflection(model, leg, &q[leg], pin);
                }
            }
        }
        c
    }

    /// The actuator torques with the compliant stance-force model ([`Compliance`],
    /// `dynamics/compliance.rs`) for stance flags `ip`: τ_l = τ_a,l − J_lᵀ f_l with the
    /// compliance-energy forces f_l in place of (53)'s minimum-norm ones. With no leg in
    /// stance, τ = τ_a.
    ///
    /// # Errors
    /// [`DynamicsError::InvalidCompliance`] for a bad stiffness or deflection,
    /// [`DynamicsError::SingularLeg`] for a stance leg at a kinematic singularity (its
    /// stiffness is unbounded), and the errors of [`DynamicsData::torques`].
    pub fn compliant_torques(
        &self,
        ip: &PerLeg<bool>,
        compliance: &Compliance,
    ) -> Result<ConstrainedTorques, DynamicsError> {
        compliance.validate()?;
        if ip.0.iter().all(|&s| !s) {
            return self.torques(ip);
        }
        let mut stiffness = PerLeg([Matrix3::zeros(); 6]);
        let mut preload = PerLeg([Vector3::zeros(); 6]);
        for (leg, &s) in ip.iter() {
            if s {
                let k = cartesian_stiffness(leg, &self.jacobians[leg], &compliance.stiffness)?;
                preload[leg] = k * compliance.deflection[leg];
                stiffness[leg] = k;
            }
        }
        let forces = compliant_forces(ip, &self.feet, &stiffness, &preload, &self.wrench)?;
        self.loaded(ip, &forces)
    }

    /// The actuator torques for stance flags `ip` with the stance-force model `forces`:
    /// [`DynamicsData::torques`] for [`StanceForces::Paper`] (`compliance` unused),
    /// [`DynamicsData::compliant_torques`] for [`StanceForces::Compliant`],
    /// [`DynamicsData::deflection_torques`] for [`StanceForces::Deflection`].
    ///
    /// # Errors
    /// Those of the chosen model.
    pub fn stance_torques(
        &self,
        ip: &PerLeg<bool>,
        forces: StanceForces,
        compliance: &Compliance,
    ) -> Result<ConstrainedTorques, DynamicsError> {
        match forces {
            StanceForces::Paper => self.torques(ip),
            StanceForces::Compliant => self.compliant_torques(ip, compliance),
            StanceForces::Deflection => self.deflection_torques(ip, compliance),
        }
    }

    /// Algorithm 1, lines 5-7, with the stance-force model `forces`: the torques if `leg`
    /// touched down now. [`DynamicsData::touchdown`] for [`StanceForces::Paper`],
    /// [`DynamicsData::compliant_torques`] with `leg` added to `ip` for
    /// [`StanceForces::Compliant`], [`DynamicsData::deflection_touchdown`] for
    /// [`StanceForces::Deflection`].
    ///
    /// # Errors
    /// Those of the chosen model.
    pub fn stance_touchdown(
        &self,
        ip: &PerLeg<bool>,
        leg: LegId,
        forces: StanceForces,
        compliance: &Compliance,
    ) -> Result<ConstrainedTorques, DynamicsError> {
        let mut with = *ip;
        with[leg] = true;
        match forces {
            StanceForces::Paper => self.touchdown(ip, leg),
            StanceForces::Compliant => self.compliant_torques(&with, compliance),
            StanceForces::Deflection => self.deflection_touchdown(ip, leg, compliance),
        }
    }

    /// The constrained actuator torques of (53) for stance flags `ip` (49)-(50).
    ///
    /// With no leg in stance the body is free and τ = τ_a.
    ///
    /// # Errors
    /// [`DynamicsError::TooFewStanceLegs`] for one or two stance legs, and
    /// [`DynamicsError::DegenerateSupport`] for collinear stance feet: then A_c has rank below
    /// 6 and A_c⁺ of (53) does not exist. A singular stance leg (B_{c,l} singular) is no error
    /// here: (53) never inverts B_c; the force component that leg cannot feel gives it no
    /// torque.
    pub fn torques(&self, ip: &PerLeg<bool>) -> Result<ConstrainedTorques, DynamicsError> {
        let count = ip.0.iter().filter(|&&s| s).count();
        if count == 0 {
            return Ok(ConstrainedTorques {
                tau: self.tau_a,
                contact_forces: PerLeg([Vector3::zeros(); 6]),
            });
        }
        if count < 3 {
            return Err(DynamicsError::TooFewStanceLegs { count });
        }
        let mut g = Matrix6::zeros();
        for (leg, &s) in ip.iter() {
            if s {
                g += self.gram[leg];
            }
        }
        self.solve(ip, &g)
    }

    /// Algorithm 1, lines 5-7: the torques of (53) if `leg` touched down now, i.e. with
    /// ip_leg set to 1 on top of `ip`. Adds the leg's rank-3 term to A_cᵀA_c; the cached
    /// τ_a, τ_b are reused.
    ///
    /// # Errors
    /// As [`DynamicsData::torques`] for the stance set `ip` ∪ {leg}.
    pub fn touchdown(
        &self,
        ip: &PerLeg<bool>,
        leg: LegId,
    ) -> Result<ConstrainedTorques, DynamicsError> {
        let mut with = *ip;
        with[leg] = true;
        self.torques(&with)
    }

    fn solve(
        &self,
        ip: &PerLeg<bool>,
        g: &Matrix6<f64>,
    ) -> Result<ConstrainedTorques, DynamicsError> {
        let y = solve_gram(g, &self.wrench)?;
        let forces = PerLeg::from_fn(|leg| contact_force(&self.feet[leg], &y));
        self.loaded(ip, &forces)
    }

    /// τ_a with the stance legs of `ip` loaded by the body-frame foot forces `forces` (ground
    /// on foot, N): the leg rows τ_a,l − J_lᵀ f_l.
    pub(super) fn loaded(
        &self,
        ip: &PerLeg<bool>,
        forces: &PerLeg<Vector3<f64>>,
    ) -> Result<ConstrainedTorques, DynamicsError> {
        let mut tau = self.tau_a;
        let mut contact_forces = PerLeg([Vector3::zeros(); 6]);
        for (leg, &s) in ip.iter() {
            if !s {
                continue;
            }
            let f = forces[leg];
            let i = 3 * leg.index();
            let t = tau.fixed_rows::<3>(i).into_owned();
            tau.fixed_rows_mut::<3>(i)
                .copy_from(&loaded_leg_torques(&t, &self.jacobians[leg], &f));
            contact_forces[leg] = self.rotation * f;
        }
        if !tau.iter().all(|v| v.is_finite()) {
            return Err(DynamicsError::Overflow { field: "tau" });
        }
        Ok(ConstrainedTorques {
            tau,
            contact_forces,
        })
    }
}
