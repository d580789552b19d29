//! Inverse kinematics of one leg, eqs (2)-(7).

use super::{IkError, body_to_leg};
use crate::leg::{Joint, JointAngles};
use crate::math;
use crate::model::LegModel;
use core::f64::consts::{FRAC_PI_2, PI};
use nalgebra::Vector3;

/// How far (m) a target may lie outside the reachable shell and still be solved, as the
/// nearest point on the shell. It only absorbs rounding (targets produced by FK at full
/// stretch): anything farther is [`IkError::OutOfReach`], never a silent clamp.
pub const REACH_TOLERANCE: f64 = 1e-9;

/// Joint angles for a body-frame foot target (m), without checking joint limits.
///
/// The target is expressed in the leg frame by eq (2), then
/// - (3) trueX = √(x² + y²) − l_c, (4) im = √(trueX² + z²),
/// - (5) θ = −atan2(y, x) − ε, wrapped to (−π, π] (the paper's atan is ambiguous for the
///   rear and left legs),
/// - (6) φ = π/2 − atan2(trueX, z) − acos((l_f² + im² − l_t²) / (2 im l_f)),
/// - (7) ψ = π − acos((l_f² + l_t² − im²) / (2 l_f l_t)),
///
/// which is the knee-up solution (ψ ∈ [0, π]) the paper and NUKE use.
///
/// # Errors
/// [`IkError::NonFinite`], [`IkError::Singular`] (target on the coxa axis) or
/// [`IkError::OutOfReach`] (farther than [`REACH_TOLERANCE`] outside the shell
/// |l_f − l_t| ≤ im ≤ l_f + l_t).
pub fn leg_ik_unchecked(leg: &LegModel, foot: &Vector3<f64>) -> Result<JointAngles, IkError> {
    let id = leg.id;
    if !foot.iter().all(|v| v.is_finite()) {
        return Err(IkError::NonFinite { leg: id });
    }
    let p = body_to_leg(leg, foot);
    let radius = math::hypot(p.x, p.y);
    if radius <= REACH_TOLERANCE {
        return Err(IkError::Singular { leg: id, radius });
    }
    let true_x = radius - leg.coxa_length; // (3)
    let im = math::hypot(true_x, p.z); // (4)
    let (lf, lt) = (leg.femur_length, leg.tibia_length);
    let (min, max) = (leg.min_reach(), leg.max_reach());
    if im > max + REACH_TOLERANCE || im < min - REACH_TOLERANCE || im <= 0.0 {
        return Err(IkError::OutOfReach {
            leg: id,
            distance: im,
            min,
            max,
        });
    }
    let clamp = |c: f64| c.clamp(-1.0, 1.0); // only rounding is left to absorb here
    let theta = math::wrap_angle(-math::atan2(p.y, p.x) - leg.epsilon); // (5)
    let phi = math::wrap_angle(
        FRAC_PI_2
            - math::atan2(true_x, p.z)
            - math::acos(clamp((lf * lf + im * im - lt * lt) / (2.0 * im * lf))),
    ); // (6)
    let psi = PI - math::acos(clamp((lf * lf + lt * lt - im * im) / (2.0 * lf * lt))); // (7)
    Ok(JointAngles::new(theta, phi, psi))
}

/// Joint angles for a body-frame foot target (m), eqs (2)-(7), within the joint limits.
///
/// # Errors
/// Those of [`leg_ik_unchecked`], and [`IkError::JointLimit`] naming the first joint
/// (coxa, femur, tibia) whose solution angle lies outside its limits.
pub fn leg_ik(leg: &LegModel, foot: &Vector3<f64>) -> Result<JointAngles, IkError> {
    let q = leg_ik_unchecked(leg, foot)?;
    for joint in Joint::ALL {
        let value = q.get(joint);
        let lim = leg.limit(joint);
        if !lim.contains(value) {
            return Err(IkError::JointLimit {
                leg: leg.id,
                joint,
                value,
                lower: lim.lower,
                upper: lim.upper,
            });
        }
    }
    Ok(q)
}
