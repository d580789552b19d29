//! The paper's solver: steepest descent on the Lagrangian of the shoulder cost,
//! eqs (26)-(34), kept as the reference.
//!
//! The unknowns are X = (a, b, c, d, e, λ₁, λ₂): the five of eq (25), moved independently,
//! and the multipliers of the constraints c² + e² = 1, b² + d² = 1 (eq 26). Each iteration
//! evaluates h at the current shoulder points and takes X ← X − Weight·∇L (eq 34); as in the
//! paper, ∇L (eqs 27-33) treats h as constant (no terrain gradient). The iteration stops
//! when ‖X_it − X_it−1‖ ≤ tol.
//!
//! # Units
//! The paper gives Weight = 1e-5 and tol = 0.01 with lengths in millimetres, and the
//! iteration is not unit-invariant: X mixes a length (a), pure numbers (b..e) and areas
//! (λ, the unit of f). The SI parameters of [`PaperParams`] reproduce the millimetre
//! iteration step for step: with ℓ = 1 mm = 1e-3 m,
//! - the step weight on a is 1e-5 (dimensionless), on b..e 1e-5/ℓ² = 10 m⁻², on λ
//!   1e-5·ℓ² = 1e-11 m²;
//! - the stopping norm is √((Δa/τ_a)² + Σ(Δb..e/τ)² + Σ(Δλ/τ_λ)²) ≤ 1 with
//!   τ_a = 0.01·ℓ = 1e-5 m, τ = 0.01, τ_λ = 0.01·ℓ² = 1e-8 m².

use super::FitMode;
use super::cost::residual;
use super::pose::{TerrainPose, TrFrame, Trig};
use crate::math;
use crate::terrain::Terrain;
use nalgebra::Vector3;

/// Weight and tol of eq (34) in SI units (see the module docs for the conversion).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct PaperParams {
    /// Weight on the a = δz component of ∇L (dimensionless); paper: 1e-5.
    pub weight_height: f64,
    /// Weight on the b, c, d, e components (m⁻²); paper: 1e-5 mm⁻² = 10 m⁻².
    pub weight_trig: f64,
    /// Weight on the λ₁, λ₂ components (m²); paper: 1e-5 mm² = 1e-11 m².
    pub weight_multiplier: f64,
    /// tol on the a step (m); paper: 0.01 mm = 1e-5 m.
    pub tol_height: f64,
    /// tol on the b..e steps (dimensionless); paper: 0.01.
    pub tol_trig: f64,
    /// tol on the λ steps (m²); paper: 0.01 mm² = 1e-8 m².
    pub tol_multiplier: f64,
    /// Iteration cap before the solve is reported as not converged.
    pub max_iterations: u32,
}

impl Default for PaperParams {
    /// The paper's Weight = 1e-5 and tol = 0.01 (mm units) in SI, at most 1000 iterations.
    fn default() -> Self {
        PaperParams::from_length_unit(1e-5, 0.01, 1e-3)
    }
}

impl PaperParams {
    /// The parameters for a Weight and tol stated with lengths in `unit` metres (the paper:
    /// `unit` = 1e-3).
    pub fn from_length_unit(weight: f64, tol: f64, unit: f64) -> Self {
        PaperParams {
            weight_height: weight,
            weight_trig: weight / (unit * unit),
            weight_multiplier: weight * unit * unit,
            tol_height: tol * unit,
            tol_trig: tol,
            tol_multiplier: tol * unit * unit,
            max_iterations: 1000,
        }
    }

    /// The named parameters, for validation.
    pub(crate) fn fields(&self) -> [(&'static str, f64); 6] {
        [
            ("weight_height", self.weight_height),
            ("weight_trig", self.weight_trig),
            ("weight_multiplier", self.weight_multiplier),
            ("tol_height", self.tol_height),
            ("tol_trig", self.tol_trig),
            ("tol_multiplier", self.tol_multiplier),
        ]
    }
}

/// The unknowns X of eq (34).
#[derive(Clone, Copy, Debug, PartialEq)]
struct State {
    t: Trig,
    lambda: [f64; 2],
}

/// The residuals ε_j of eq (24) at the current unknowns (h evaluated at the current
/// shoulder points).
#[inline]
fn residuals<T: Terrain + ?Sized>(
    terrain: &T,
    frame: &TrFrame,
    t: &Trig,
    shoulders: &[Vector3<f64>; 6],
) -> [f64; 6] {
    core::array::from_fn(|j| residual(terrain, frame, t, &shoulders[j]))
}

#[cfg_attr(not(test), allow(dead_code))]
/// The Lagrangian L = f + λ₁(c² + e² − 1) + λ₂(b² + d² − 1), eq (26), from the residuals.
pub(crate) fn lagrangian(eps: &[f64; 6], t: &Trig, lambda: &[f64; 2]) -> f64 {
    eps.iter().map(|e| e * e).sum::<f64>() + lambda[0] * dl_dlambda1(t) + lambda[1] * dl_dlambda2(t)
}

/// ∂L/∂a = Σ 2ε_j, eq (27).
#[inline]
fn dl_da(eps: &[f64; 6]) -> f64 {
    eps.iter().map(|e| 2.0 * e).sum()
}

/// ∂L/∂b = Σ 2ε_j·(−x_j) + 2λ₂·b, eq (28).
#[inline]
fn dl_db(eps: &[f64; 6], p: &[Vector3<f64>; 6], t: &Trig, lambda: &[f64; 2]) -> f64 {
    eps.iter().zip(p).map(|(e, p)| 2.0 * e * -p.x).sum::<f64>() + 2.0 * lambda[1] * t.b
}

/// ∂L/∂c = Σ 2ε_j·(z_j·d) + 2λ₁·c, eq (29).
#[inline]
fn dl_dc(eps: &[f64; 6], p: &[Vector3<f64>; 6], t: &Trig, lambda: &[f64; 2]) -> f64 {
    eps.iter()
        .zip(p)
        .map(|(e, p)| 2.0 * e * p.z * t.d)
        .sum::<f64>()
        + 2.0 * lambda[0] * t.c
}

/// ∂L/∂d = Σ 2ε_j·(z_j·c + y_j·e) + 2λ₂·d, eq (30).
#[inline]
fn dl_dd(eps: &[f64; 6], p: &[Vector3<f64>; 6], t: &Trig, lambda: &[f64; 2]) -> f64 {
    eps.iter()
        .zip(p)
        .map(|(e, p)| 2.0 * e * (p.z * t.c + p.y * t.e))
        .sum::<f64>()
        + 2.0 * lambda[1] * t.d
}

/// ∂L/∂e = Σ 2ε_j·(y_j·d) + 2λ₁·e, eq (31).
#[inline]
fn dl_de(eps: &[f64; 6], p: &[Vector3<f64>; 6], t: &Trig, lambda: &[f64; 2]) -> f64 {
    eps.iter()
        .zip(p)
        .map(|(e, p)| 2.0 * e * p.y * t.d)
        .sum::<f64>()
        + 2.0 * lambda[0] * t.e
}

/// ∂L/∂λ₁ = c² + e² − 1, eq (32).
#[inline]
fn dl_dlambda1(t: &Trig) -> f64 {
    t.c * t.c + t.e * t.e - 1.0
}

/// ∂L/∂λ₂ = b² + d² − 1, eq (33).
#[inline]
fn dl_dlambda2(t: &Trig) -> f64 {
    t.b * t.b + t.d * t.d - 1.0
}

/// ∇L, eqs (27)-(33), ordered (a, b, c, d, e, λ₁, λ₂).
fn lagrangian_gradient(eps: &[f64; 6], p: &[Vector3<f64>; 6], s: &State) -> [f64; 7] {
    let (t, l) = (&s.t, &s.lambda);
    [
        dl_da(eps),
        dl_db(eps, p, t, l),
        dl_dc(eps, p, t, l),
        dl_dd(eps, p, t, l),
        dl_de(eps, p, t, l),
        dl_dlambda1(t),
        dl_dlambda2(t),
    ]
}

/// One steepest-descent step X_it+1 = X_it − ∇L(X_it)·Weight, eq (34), with the per-block
/// SI weights; returns the step's stopping norm (≤ 1 means ‖ΔX‖ ≤ tol).
fn steepest_descent_step(s: &mut State, grad: &[f64; 7], prm: &PaperParams, mode: FitMode) -> f64 {
    let da = -prm.weight_height * grad[0];
    s.t.a += da;
    let mut n = sq(da / prm.tol_height);
    if mode == FitMode::Full {
        let trig = [&mut s.t.b, &mut s.t.c, &mut s.t.d, &mut s.t.e];
        for (x, g) in trig.into_iter().zip(&grad[1..5]) {
            let dx = -prm.weight_trig * g;
            *x += dx;
            n += sq(dx / prm.tol_trig);
        }
        for (x, g) in s.lambda.iter_mut().zip(&grad[5..7]) {
            let dx = -prm.weight_multiplier * g;
            *x += dx;
            n += sq(dx / prm.tol_multiplier);
        }
    }
    crate::math::sqrt(n)
}

/// The pose read back from the unknowns, which the descent moves off the constraints of
/// eq (26): α = asin(b) and β = asin(d·e / cos α). This keeps the two combinations the
/// shoulder heights of eq (24) depend on when z_j = 0, b and d·e (the paper does not say
/// how it reads the angles; atan2(b, d) would discard the fitted b when d has not moved).
/// The next solve restarts from this pose through eq (25), which restores the constraints.
fn pose_from_unknowns(t: &Trig) -> TerrainPose {
    let sin_alpha = t.b.clamp(-1.0, 1.0);
    let cos_alpha = math::sqrt(1.0 - sin_alpha * sin_alpha);
    let sin_beta = (t.d * t.e / cos_alpha).clamp(-1.0, 1.0);
    TerrainPose {
        dz: t.a,
        alpha: asin(sin_alpha),
        beta: asin(sin_beta),
    }
}

/// Arc sine of x ∈ [−1, 1] (rad).
#[inline]
fn asin(x: f64) -> f64 {
    math::atan2(x, math::sqrt(1.0 - x * x))
}

/// x².
#[inline]
fn sq(x: f64) -> f64 {
    x * x
}

/// What a paper solve ended with.
pub(crate) struct PaperOutcome {
    pub pose: TerrainPose,
    pub iterations: u32,
    pub converged: bool,
}

/// Runs eq (34) from `start` (multipliers `lambda`, updated in place) until the stopping
/// condition or the iteration cap. In [`FitMode::HeightOnly`] only a moves (eq 58).
pub(crate) fn solve<T: Terrain + ?Sized>(
    terrain: &T,
    frame: &TrFrame,
    shoulders: &[Vector3<f64>; 6],
    start: &TerrainPose,
    lambda: &mut [f64; 2],
    prm: &PaperParams,
    mode: FitMode,
) -> PaperOutcome {
    let mut s = State {
        t: Trig::from_pose(start),
        lambda: *lambda,
    };
    if mode == FitMode::HeightOnly {
        s.t = Trig::from_pose(&TerrainPose {
            dz: start.dz,
            ..TerrainPose::IDENTITY
        });
    }
    let mut iterations = 0;
    let mut converged = false;
    while iterations < prm.max_iterations {
        iterations += 1;
        let eps = residuals(terrain, frame, &s.t, shoulders);
        let grad = lagrangian_gradient(&eps, shoulders, &s);
        let norm = steepest_descent_step(&mut s, &grad, prm, mode);
        if !norm.is_finite() {
            break;
        }
        if norm <= 1.0 {
            converged = true;
            break;
        }
    }
    if mode == FitMode::Full {
        *lambda = s.lambda;
    }
    PaperOutcome {
        pose: pose_from_unknowns(&s.t),
        iterations,
        converged,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::terrain::Flat;

    fn shoulders() -> [Vector3<f64>; 6] {
        [
            Vector3::new(0.12, 0.06, 0.01),
            Vector3::new(0.0, 0.1, -0.02),
            Vector3::new(-0.12, 0.06, 0.0),
            Vector3::new(0.12, -0.06, 0.03),
            Vector3::new(0.0, -0.1, 0.0),
            Vector3::new(-0.12, -0.06, 0.01),
        ]
    }

    /// Eqs (27)-(33) are the partial derivatives of eq (26) with h held constant.
    #[test]
    fn gradient_is_the_derivative_of_the_lagrangian() {
        let terrain = Flat { height: 0.013 };
        let frame = TrFrame::from(&super::super::TrPose {
            x: 0.1,
            y: 0.2,
            yaw: 0.4,
            height: 0.1,
        });
        let p = shoulders();
        // Off the constraint manifold on purpose.
        let s = State {
            t: Trig {
                a: 0.01,
                b: 0.2,
                c: 0.9,
                d: 1.05,
                e: -0.1,
            },
            lambda: [0.003, -0.002],
        };
        let l = |s: &State| lagrangian(&residuals(&terrain, &frame, &s.t, &p), &s.t, &s.lambda);
        let g = lagrangian_gradient(&residuals(&terrain, &frame, &s.t, &p), &p, &s);
        let h = 1e-6;
        for (k, gk) in g.iter().enumerate() {
            let bump = |d: f64| {
                let mut s2 = s;
                match k {
                    0 => s2.t.a += d,
                    1 => s2.t.b += d,
                    2 => s2.t.c += d,
                    3 => s2.t.d += d,
                    4 => s2.t.e += d,
                    5 => s2.lambda[0] += d,
                    _ => s2.lambda[1] += d,
                }
                l(&s2)
            };
            let fd = (bump(h) - bump(-h)) / (2.0 * h);
            assert!((gk - fd).abs() < 1e-9, "component {k}: {gk} vs {fd}");
        }
    }

    /// The SI parameters run the millimetre iteration of the paper step for step.
    #[test]
    fn si_parameters_reproduce_the_millimetre_iteration() {
        let mm = |v: Vector3<f64>| v * 1e3;
        let p = shoulders();
        let p_mm = p.map(mm);
        let ramp = crate::terrain::Ramp::new(0.2, [0.0, 0.0], 0.5, 0.0).unwrap();
        struct Scaled(crate::terrain::Ramp);
        impl Terrain for Scaled {
            fn height(&self, x: f64, y: f64) -> f64 {
                self.0.height(x * 1e-3, y * 1e-3) * 1e3
            }
            fn gradient(&self, x: f64, y: f64) -> nalgebra::Vector2<f64> {
                self.0.gradient(x * 1e-3, y * 1e-3)
            }
        }
        let tr = super::super::TrPose {
            x: 0.3,
            y: 0.1,
            yaw: 0.3,
            height: 0.1,
        };
        let tr_mm = super::super::TrPose {
            x: 300.0,
            y: 100.0,
            height: 100.0,
            ..tr
        };
        let start = TerrainPose {
            dz: 0.05,
            alpha: 0.0,
            beta: 0.0,
        };
        let start_mm = TerrainPose { dz: 50.0, ..start };
        let si = PaperParams::default();
        let mm_prm = PaperParams::from_length_unit(1e-5, 0.01, 1.0);
        let (mut l_si, mut l_mm) = ([0.0; 2], [0.0; 2]);
        let a = solve(
            &ramp,
            &TrFrame::from(&tr),
            &p,
            &start,
            &mut l_si,
            &si,
            FitMode::Full,
        );
        let b = solve(
            &Scaled(ramp),
            &TrFrame::from(&tr_mm),
            &p_mm,
            &start_mm,
            &mut l_mm,
            &mm_prm,
            FitMode::Full,
        );
        assert_eq!(a.iterations, b.iterations);
        assert!(a.iterations > 1);
        assert!((a.pose.dz * 1e3 - b.pose.dz).abs() < 1e-9);
        assert!((a.pose.alpha - b.pose.alpha).abs() < 1e-12);
        assert!((a.pose.beta - b.pose.beta).abs() < 1e-12);
        assert!((l_si[0] * 1e6 - l_mm[0]).abs() < 1e-9 * (1.0 + l_mm[0].abs()));
    }
}
