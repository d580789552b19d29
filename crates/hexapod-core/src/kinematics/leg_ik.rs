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

/// Knee angle ψ of eq (7) for a femur-to-foot distance `im`, in the half-angle form
/// tan(ψ/2) = √((l_f + l_t + im)(l_f + l_t − im) / ((l_t + im − l_f)(l_f + im − l_t))),
/// which equals π − acos((l_f² + l_t² − im²) / (2 l_f l_t)) but keeps full precision at
/// full stretch (ψ → 0) and full fold (ψ → π), where acos loses half the digits.
fn knee_angle(lf: f64, lt: f64, im: f64) -> f64 {
    let stretch = ((lf + lt) - im).max(0.0);
    let fold_a = ((lt - lf) + im).max(0.0);
    let fold_b = ((lf - lt) + im).max(0.0);
    2.0 * math::atan2(
        math::sqrt((lf + lt + im) * stretch),
        math::sqrt(fold_a * fold_b),
    )
}

/// Joint angles for a body-frame foot target (m), without checking joint limits.
///
/// The target is expressed in the leg frame by eq (2), then
/// - (3) trueX = √(x² + y²) − l_c, (4) im = √(trueX² + z²),
/// - (5) θ = −atan2(y, x) − ε, wrapped to (−π, π] (the paper's atan is ambiguous for the
///   rear and left legs),
/// - (7) ψ = π − acos((l_f² + l_t² − im²) / (2 l_f l_t)), evaluated by `knee_angle`,
/// - (6) φ = π/2 − atan2(trueX, z) − acos((l_f² + im² − l_t²) / (2 im l_f)), where the acos
///   (the angle between the femur and the femur-to-foot line) is evaluated as
///   atan2(l_t sin ψ, l_f + l_t cos ψ) of the solved knee: the same angle of the same
///   triangle, consistent with ψ to rounding even at full stretch,
///
/// which is the knee-up solution (ψ ∈ [0, π]) the paper and NUKE use.
///
/// A foot tucked behind the coxa axis (towards the body) is reached either by turning the
/// coxa by π (the paper's formula) or by keeping the coxa and folding the femur back
/// (trueX = −√(x² + y²) − l_c). The first is used unless its θ leaves the coxa limits while
/// the second's θ is within them and the second is reachable.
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
    let theta = math::wrap_angle(-math::atan2(p.y, p.x) - leg.epsilon); // (5)
    let paper = solve_leg_plane(leg, &p, theta, radius);
    let coxa = leg.limit(Joint::Coxa);
    let flipped = math::wrap_angle(theta + PI);
    if !coxa.contains(theta)
        && coxa.contains(flipped)
        && let Ok(q) = solve_leg_plane(leg, &p, flipped, -radius)
    {
        return Ok(q);
    }
    paper
}

/// Eqs (3), (4), (6), (7) for a chosen coxa angle `theta` and the signed horizontal distance
/// of the target from the coxa axis along the coxa direction (leg frame point `p`).
fn solve_leg_plane(
    leg: &LegModel,
    p: &Vector3<f64>,
    theta: f64,
    signed_radius: f64,
) -> Result<JointAngles, IkError> {
    let true_x = signed_radius - leg.coxa_length; // (3)
    let im = math::hypot(true_x, p.z); // (4)
    let (lf, lt) = (leg.femur_length, leg.tibia_length);
    let (min, max) = (leg.min_reach(), leg.max_reach());
    if im > max + REACH_TOLERANCE || im < min - REACH_TOLERANCE || im <= 0.0 {
        return Err(IkError::OutOfReach {
            leg: leg.id,
            distance: im,
            min,
            max,
        });
    }
    let psi = knee_angle(lf, lt, im); // (7)
    let (s, c) = math::sin_cos(psi);
    let femur_to_line = math::atan2(lt * s, lf + lt * c);
    let phi = math::wrap_angle(FRAC_PI_2 - math::atan2(true_x, p.z) - femur_to_line); // (6)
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn knee_angle_equals_the_papers_acos_form() {
        let (lf, lt) = (0.066, 0.133);
        for k in 0..=100 {
            let im = (lt - lf) + (lf + lt - (lt - lf)) * f64::from(k) / 100.0;
            let paper =
                PI - math::acos(((lf * lf + lt * lt - im * im) / (2.0 * lf * lt)).clamp(-1.0, 1.0));
            assert!((knee_angle(lf, lt, im) - paper).abs() < 2e-8, "im={im}");
        }
        assert!(knee_angle(lf, lt, lf + lt).abs() < 1e-15);
        assert!((knee_angle(lf, lt, lt - lf) - PI).abs() < 1e-15);
    }
}
