//! A stance-force model beyond the paper: compliant, position-controlled legs whose feet are
//! pinned where they touched down.
//!
//! (53) resolves the statically indeterminate support (18 force components, 6 equilibrium
//! equations) by the minimum norm of the contact forces. Real and simulated feet instead
//! hold whatever forces their legs' springs build up: every servo is a position controller
//! of stiffness k_j (N·m/rad, [`crate::servo::ax12::position_stiffness`]), so leg l is a
//! Cartesian spring K_l = J_l⁻ᵀ diag(k) J_l⁻¹ (N/m, body frame) between its commanded foot
//! FK(q_cmd) and the point p_l where friction pins the foot. Its force on the foot at the
//! believed body pose is f⁰_l = K_l d_l with the deflection d_l = p_l − FK(q_cmd) (body
//! frame); the body then settles by a small rigid displacement δ (Ā_l δ at foot l) until
//! the legs carry it:
//!
//! f_l = f⁰_l + K_l Ā_l λ,  (Σ_stance Ā_lᵀ K_l Ā_l) λ = W − Σ_stance Ā_lᵀ f⁰_l,
//!
//! with Ā_l = [1 | −r̂_l] and W the body wrench of (53) ([`super::support`]). These are
//! exactly the forces that minimise the compliance energy Σ (f_l − f⁰_l)ᵀ K_l⁻¹ (f_l − f⁰_l)
//! subject to the equilibrium (53) enforces, Σ Ā_lᵀ f_l = W: the statically indeterminate
//! problem made determinate by the stiffness (Castigliano). With K_l = c·1 for every leg and
//! no deflection they are (53)'s minimum-norm forces; with the joint stiffness they carry
//! the friction a sagging, springy leg presses into the ground even without deflection
//! data (a vertical sag of a leg with a non-diagonal K_l pushes sideways too).

use super::DynamicsError;
use crate::leg::{JointAngles, LegId, PerLeg};
use crate::servo::ax12::{self, ServoLaw};
use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

/// Which model resolves the statically indeterminate stance forces of (53).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum StanceForces {
    /// The paper's (53): the minimum-norm contact forces (A_c⁺)ᵀ τ_b, no friction.
    #[default]
    Paper,
    /// Compliant legs with pinned feet ([`Compliance`]): the compliance-energy solution.
    Compliant,
    /// Every servo's own torque law at its measured deflection: the AX-12A compliance law of
    /// goal − measured angle on the motor's speed–torque line ([`crate::servo::ax12::ServoLaw`],
    /// `dynamics/deflection.rs`), and the stance forces those torques imply.
    Deflection,
}

impl StanceForces {
    /// Every model, the default first.
    pub const ALL: [StanceForces; 3] = [
        StanceForces::Paper,
        StanceForces::Compliant,
        StanceForces::Deflection,
    ];

    /// The model's name in files and on the command line: `paper`, `compliant` or
    /// `deflection`.
    pub const fn name(self) -> &'static str {
        match self {
            StanceForces::Paper => "paper",
            StanceForces::Compliant => "compliant",
            StanceForces::Deflection => "deflection",
        }
    }

    /// The model named `name` (see [`Self::name`]).
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.name() == name)
    }
}

impl core::fmt::Display for StanceForces {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

/// The inputs of the stance-force models beyond the state: for [`StanceForces::Compliant`]
/// the servos' stiffness and each stance leg's spring deflection, for
/// [`StanceForces::Deflection`] the goals the servos track and their torque law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Compliance {
    /// Joint stiffness k of the coxa, femur and tibia servos (N·m/rad, > 0), the same on
    /// every leg: [`crate::servo::ax12::FACTORY_STIFFNESS`] (9.17 N·m/rad) for AX-12As at
    /// their factory Compliance Slope.
    pub stiffness: Vector3<f64>,
    /// Per leg, the pinned foot minus the commanded foot FK(q_cmd) at the evaluated body pose
    /// (m, body frame; [`super::DynamicsData::pin_deflection`]). Zero (the default) when the
    /// touchdown point or the command is unknown: the spring then only shares the load.
    /// Ignored for legs not in stance.
    pub deflection: PerLeg<Vector3<f64>>,
    /// The goal angles the servos track (rad), `None` if unknown: [`StanceForces::Deflection`]
    /// needs them.
    pub commanded: Option<PerLeg<JointAngles>>,
    /// The servos' torque law (the AX-12A factory control table by default), for
    /// [`StanceForces::Deflection`].
    pub servo: ServoLaw,
}

impl Default for Compliance {
    /// AX-12A servos at the factory slope, no deflection.
    fn default() -> Self {
        Compliance::uniform(ax12::FACTORY_STIFFNESS)
    }
}

impl Compliance {
    /// Every joint of stiffness `k` (N·m/rad), no deflection.
    pub fn uniform(k: f64) -> Self {
        Compliance {
            stiffness: Vector3::repeat(k),
            deflection: PerLeg([Vector3::zeros(); 6]),
            commanded: None,
            servo: ServoLaw::FACTORY,
        }
    }

    /// Checks the stiffness (finite, positive), the deflections and the goals (finite).
    ///
    /// # Errors
    /// [`DynamicsError::InvalidCompliance`] naming the field (`stiffness`,
    /// `deflection.<leg>` or `commanded`) and the component.
    pub fn validate(&self) -> Result<(), DynamicsError> {
        for (index, &value) in self.stiffness.iter().enumerate() {
            if !(value.is_finite() && value > 0.0) {
                return Err(DynamicsError::InvalidCompliance {
                    field: "stiffness",
                    index,
                    value,
                });
            }
        }
        for leg in LegId::ALL {
            if let Some((index, &value)) = self.deflection[leg]
                .iter()
                .enumerate()
                .find(|(_, v)| !v.is_finite())
            {
                return Err(DynamicsError::InvalidCompliance {
                    field: DEFLECTION_FIELDS[leg.index()],
                    index,
                    value,
                });
            }
        }
        if let Some(q) = &self.commanded
            && let Some((index, value)) = (0..18)
                .map(|k| (k, q[LegId::ALL[k / 3]].to_array()[k % 3]))
                .find(|(_, v)| !v.is_finite())
        {
            return Err(DynamicsError::InvalidCompliance {
                field: "commanded",
                index,
                value,
            });
        }
        Ok(())
    }
}

/// Error field names of the per-leg deflections, in leg order.
const DEFLECTION_FIELDS: [&str; 6] = [
    "deflection.lf",
    "deflection.lm",
    "deflection.lr",
    "deflection.rf",
    "deflection.rm",
    "deflection.rr",
];

/// The Cartesian stiffness K = J⁻ᵀ diag(k) J⁻¹ (N/m) of a leg with foot Jacobian `jacobian`
/// (m/rad) and joint stiffness `k` (N·m/rad).
///
/// # Errors
/// [`DynamicsError::SingularLeg`] when J is singular (a stretched or folded leg is rigid
/// along some direction, so its stiffness is unbounded there).
pub fn cartesian_stiffness(
    leg: LegId,
    jacobian: &Matrix3<f64>,
    k: &Vector3<f64>,
) -> Result<Matrix3<f64>, DynamicsError> {
    let inv = regular_inverse(leg, jacobian)?;
    Ok(inv.transpose() * Matrix3::from_diagonal(k) * inv)
}

/// J⁻¹ of the foot Jacobian `jacobian` of `leg` (rad/m).
///
/// # Errors
/// [`DynamicsError::SingularLeg`] when |det J| is below [`super::SINGULAR_LEG_TOLERANCE`]
/// ‖J‖³ (a stretched or folded leg), or NaN.
pub(super) fn regular_inverse(
    leg: LegId,
    jacobian: &Matrix3<f64>,
) -> Result<Matrix3<f64>, DynamicsError> {
    let det = jacobian.determinant();
    let norm = jacobian.norm();
    let singular = DynamicsError::SingularLeg { leg, det };
    // A NaN determinant is singular too.
    let regular = det.abs() > super::SINGULAR_LEG_TOLERANCE * norm * norm * norm;
    if !regular {
        return Err(singular);
    }
    jacobian.try_inverse().ok_or(singular)
}

/// Leg l's term Ā_lᵀ K_l Ā_l of Σ Ā_lᵀ K_l Ā_l for a body-frame foot at `r` (m) with Cartesian
/// stiffness `k` (N/m): [[K, −K r̂], [r̂ K, −r̂ K r̂]].
pub fn weighted_gram_term(r: &Vector3<f64>, k: &Matrix3<f64>) -> Matrix6<f64> {
    let rh = r.cross_matrix();
    let mut g = Matrix6::zeros();
    g.fixed_view_mut::<3, 3>(0, 0).copy_from(k);
    g.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-k * rh));
    g.fixed_view_mut::<3, 3>(3, 0).copy_from(&(rh * k));
    g.fixed_view_mut::<3, 3>(3, 3).copy_from(&(-rh * k * rh));
    g
}

/// Ā_lᵀ f = [f; r × f]: the wrench about the body origin of a force `f` on a foot at `r`.
#[inline]
pub fn foot_wrench(r: &Vector3<f64>, f: &Vector3<f64>) -> Vector6<f64> {
    let m = r.cross(f);
    Vector6::new(f.x, f.y, f.z, m.x, m.y, m.z)
}

/// The compliance-energy stance forces (body frame, ground on foot, N) of the legs in
/// `stance` with body-frame feet `feet` (m), Cartesian stiffness `stiffness` (N/m) and
/// preloads f⁰ = `preload` (N), carrying the body wrench `wrench` (the module equation).
/// Legs not in stance get zero.
///
/// # Errors
/// [`DynamicsError::TooFewStanceLegs`] below three stance legs and
/// [`DynamicsError::DegenerateSupport`] when the weighted Gram matrix is rank deficient
/// (collinear feet), as (53).
pub fn compliant_forces(
    stance: &PerLeg<bool>,
    feet: &PerLeg<Vector3<f64>>,
    stiffness: &PerLeg<Matrix3<f64>>,
    preload: &PerLeg<Vector3<f64>>,
    wrench: &Vector6<f64>,
) -> Result<PerLeg<Vector3<f64>>, DynamicsError> {
    let count = stance.0.iter().filter(|&&s| s).count();
    if count < 3 {
        return Err(DynamicsError::TooFewStanceLegs { count });
    }
    let mut g = Matrix6::zeros();
    let mut rhs = *wrench;
    for (leg, &s) in stance.iter() {
        if s {
            g += weighted_gram_term(&feet[leg], &stiffness[leg]);
            rhs -= foot_wrench(&feet[leg], &preload[leg]);
        }
    }
    let lambda = super::support::solve_gram(&g, &rhs)?;
    Ok(PerLeg::from_fn(|leg| {
        if stance[leg] {
            let motion = super::support::contact_force(&feet[leg], &lambda);
            preload[leg] + stiffness[leg] * motion
        } else {
            Vector3::zeros()
        }
    }))
}
