//! The constrained torques of (53), τ = τ_a + (−A_c⁺ B_c)ᵀ τ_b, exploiting the structure of
//! A_c and B_c.
//!
//! With A_{c,l} = R Ā_l Ψ, Ā_l = [1 | −r̂_l] (r_l the body-frame foot) and B_{c,l} = R J_l
//! (J_l the body-frame foot Jacobian), the left pseudo-inverse A_c⁺ = (A_cᵀA_c)⁻¹A_cᵀ of the
//! stacked stance rows gives, exactly,
//!
//! (−A_c⁺ B_c)ᵀ τ_b = −B_cᵀ A_c (A_cᵀA_c)⁻¹ τ_b, and per stance leg −J_lᵀ f_l with
//! f_l = Ā_l G⁻¹ W,  G = Σ_stance Ā_lᵀ Ā_l,  W = Ψ⁻ᵀ τ_b,
//!
//! where W is the body wrench of the recursion (body frame) and f_l the body-frame force the
//! ground applies to foot l: (A_c⁺)ᵀ τ_b stacks R f_l, the minimum-norm contact forces that
//! hold the body (Σ f_l = W_lin, Σ r_l × f_l = W_ang). R and Ψ cancel: the solution needs
//! only a 6×6 Cholesky factorisation of G, itself a sum of rank-3 terms, one per stance leg.
//! Touching a leg down (Algorithm 1, line 5) adds its term.

use super::DynamicsError;
use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

/// A_cᵀA_c is rank deficient when a Cholesky pivot falls below this fraction of its diagonal
/// entry (then at least one body motion leaves every stance foot at rest).
pub const PIVOT_TOLERANCE: f64 = 1e-10;

/// Leg l's term Ā_lᵀ Ā_l of G = A_cᵀA_c in body-twist coordinates, for a body-frame foot at
/// `r` (m): [[1, −r̂], [r̂, −r̂ r̂]].
pub fn gram_term(r: &Vector3<f64>) -> Matrix6<f64> {
    let rh = r.cross_matrix();
    let mut g = Matrix6::zeros();
    g.fixed_view_mut::<3, 3>(0, 0).fill_with_identity();
    g.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-rh));
    g.fixed_view_mut::<3, 3>(3, 0).copy_from(&rh);
    g.fixed_view_mut::<3, 3>(3, 3).copy_from(&(-rh * rh));
    g
}

/// Solves G y = W by Cholesky, refusing a rank-deficient G.
///
/// # Errors
/// [`DynamicsError::DegenerateSupport`] if a pivot is below [`PIVOT_TOLERANCE`] times its
/// diagonal entry.
pub fn solve_gram(g: &Matrix6<f64>, w: &Vector6<f64>) -> Result<Vector6<f64>, DynamicsError> {
    // Cholesky G = L Lᵀ, column by column, with the pivot test on the way.
    let mut l = Matrix6::<f64>::zeros();
    for j in 0..6 {
        let mut d = g[(j, j)];
        for k in 0..j {
            d -= l[(j, k)] * l[(j, k)];
        }
        let ratio = d / g[(j, j)];
        if !(ratio > PIVOT_TOLERANCE) {
            return Err(DynamicsError::DegenerateSupport {
                pivot: ratio,
                tolerance: PIVOT_TOLERANCE,
            });
        }
        let ljj = crate::math::sqrt(d);
        l[(j, j)] = ljj;
        for i in (j + 1)..6 {
            let mut s = g[(i, j)];
            for k in 0..j {
                s -= l[(i, k)] * l[(j, k)];
            }
            l[(i, j)] = s / ljj;
        }
    }
    // Forward and back substitution.
    let mut y = *w;
    for i in 0..6 {
        for k in 0..i {
            y[i] -= l[(i, k)] * y[k];
        }
        y[i] /= l[(i, i)];
    }
    for i in (0..6).rev() {
        for k in (i + 1)..6 {
            y[i] -= l[(k, i)] * y[k];
        }
        y[i] /= l[(i, i)];
    }
    Ok(y)
}

/// Body-frame force f_l = Ā_l y = y_lin + y_ang × r of the ground on a foot at `r` (N), for
/// the solution `y` = G⁻¹ W.
#[inline]
pub fn contact_force(r: &Vector3<f64>, y: &Vector6<f64>) -> Vector3<f64> {
    let lin = Vector3::new(y[0], y[1], y[2]);
    let ang = Vector3::new(y[3], y[4], y[5]);
    lin + ang.cross(r)
}

/// Leg torques with the foot loaded by `force` (body frame, ground on foot): τ_a,l − J_lᵀ f_l,
/// the leg's rows of (53).
#[inline]
pub fn loaded_leg_torques(
    tau_a: &Vector3<f64>,
    jacobian: &Matrix3<f64>,
    force: &Vector3<f64>,
) -> Vector3<f64> {
    tau_a - jacobian.tr_mul(force)
}
