//! The torque correspondence test of Algorithm 1, line 8: does the sensed load of a lowering
//! leg look like the model's "this leg has touched down" torques or like its swing torques?

use super::TouchdownConfig;
use nalgebra::{Matrix3, Vector3};

/// The evidence one tick gives about one lowering leg.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Evidence {
    /// Log-likelihood ratio ln p(τ_s | contact) − ln p(τ_s | swing) of the sensed torques τ_s
    /// under the two hypotheses (dimensionless): > 0 favours contact.
    pub llr: f64,
    /// The supporting (world-vertical) force the sensed torques say the ground exerts on the
    /// foot, as a fraction of the one the model predicts for the touchdown: 0 in the air,
    /// 1 when the leg carries its predicted share (dimensionless).
    pub load_fraction: f64,
    /// How far apart the hypotheses are in units of the noise, f_pred / σ_f: below ~2 the
    /// test cannot tell them apart (dimensionless).
    pub separation: f64,
    /// The horizontal (world) part of the foot force the sensed torques say the ground
    /// exerts, |f̂ − (f̂·ẑ) ẑ| (N): friction on level support, most of the force when the
    /// foot strikes an obstacle's side or edge.
    pub tangential: f64,
    /// The supporting (world-vertical) part of that force, f̂_z (N): `load_fraction` times
    /// the predicted support.
    pub normal: f64,
}

impl Evidence {
    /// Whether the force the sensed torques show points more up than sideways
    /// (`tangential < normal`): a surface more level than steep pushes on the foot, inside
    /// a friction cone of μ = 1, not an obstacle's side or edge.
    pub fn upright(&self) -> bool {
        self.tangential < self.normal
    }
}

/// The two torque hypotheses of one lowering leg, from the dynamic model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hypotheses {
    /// The leg in the air: its rows of τ_a (56) (N·m, coxa, femur, tibia).
    pub swing: Vector3<f64>,
    /// The leg touched down: its rows of (53) with ip_leg = 1 (Algorithm 1, lines 5-7)
    /// (N·m).
    pub contact: Vector3<f64>,
    /// The supporting force (53) gives that leg's foot, along world +z (N).
    pub support: f64,
    /// The foot Jacobian ∂p/∂[θ, φ, ψ] at the measured angles (m/rad), in the frame in
    /// which `up` is given.
    pub jacobian: Matrix3<f64>,
    /// World +z in the Jacobian's frame (unit vector): `Rᵀ ẑ` for a body-frame Jacobian.
    pub up: Vector3<f64>,
}

/// The correspondence test of Algorithm 1 (line 8) for one leg: do the sensed torques
/// `sensed` (N·m) say that the ground carries the foot as the model's touchdown predicts?
///
/// A foot force f (of the ground on the foot) changes the servo torques by −Jᵀ f (the
/// stance-leg rows of (53)), so the residual r = τ_s − τ_swing estimates f̂ = −J⁻ᵀ r. The
/// pseudo-inverse of (53) gives the minimum-norm forces; the real feet also carry friction,
/// which the minimum-norm solution does not predict and which loads the tibia strongly (a
/// standing PhantomX locks in ~1.4 N of inward friction per foot). The test therefore
/// treats the tangential force as unknown and compares only the supporting component
/// f̂_z = −(J⁻¹ ẑ)ᵀ r, against 0 (swing) and f_pred = `h.support` (contact).
///
/// Noise model: per joint j, τ_s,j = τ_j + n_j with independent Gaussian n_j of variance
/// σ_j² = σ_load² + (ε · max(|swing_j|, |contact_j|))², σ_load = `config.load_noise`,
/// ε = `config.model_error`; so f̂_z has variance σ_f² = uᵀ Σ u with u = J⁻¹ ẑ. Then
///
/// - llr = (f̂_z f_pred − f_pred²/2) / σ_f², the log-likelihood ratio of the two hypotheses;
/// - load_fraction = f̂_z / f_pred, and llr > 0 exactly when it exceeds ½;
/// - separation = f_pred / σ_f;
/// - tangential = |f̂ − (f̂·ẑ) ẑ|, the horizontal force (reported; the test leaves it free);
/// - normal = f̂_z.
///
/// A singular leg (J not invertible: stretched or folded), a non-positive predicted support
/// or a non-finite reading give no evidence (all zero).
pub fn correspondence(sensed: &Vector3<f64>, h: &Hypotheses, config: &TouchdownConfig) -> Evidence {
    // Relative determinant: |det J| / ‖J‖³ is 1/…-scale for a well-conditioned leg and
    // 0 at a kinematic singularity.
    let norm = h.jacobian.norm();
    let det = h.jacobian.determinant();
    let well_conditioned = det.abs() > 1e-6 * norm * norm * norm;
    if !well_conditioned {
        return Evidence::default();
    }
    let lu = h.jacobian.lu();
    let Some(u) = lu.solve(&h.up) else {
        return Evidence::default();
    };
    let mut var = 0.0;
    let mut force = 0.0;
    for j in 0..3 {
        let scale = config.model_error * h.swing[j].abs().max(h.contact[j].abs());
        var += u[j] * u[j] * (config.load_noise * config.load_noise + scale * scale);
        force -= u[j] * (sensed[j] - h.swing[j]);
    }
    let f = h.support;
    if !(f > 0.0 && var > 0.0 && var.is_finite() && force.is_finite()) {
        return Evidence::default();
    }
    // The whole force estimate f̂ = −J⁻ᵀ r, for its horizontal part (the same factorisation).
    let tangential = lu.try_inverse().map_or(0.0, |inv| {
        let f_hat = -(inv.transpose() * (sensed - h.swing));
        (f_hat - h.up * f_hat.dot(&h.up)).norm()
    });
    Evidence {
        llr: (force * f - 0.5 * f * f) / var,
        load_fraction: force / f,
        separation: f / crate::math::sqrt(var),
        tangential,
        normal: force,
    }
}

/// Page's CUSUM test on the log-likelihood ratios of successive ticks, with each tick's
/// contribution clipped: S_k = max(0, S_(k−1) + min(llr_k, h/n)), contact declared when
/// S_k > h (`threshold`), n = `min_ticks`. Evidence for contact accumulates, evidence
/// against it drains the sum down to zero, so one noisy tick neither triggers nor resets the
/// decision (the hysteresis of the test); the clip makes a single load spike (a lowering
/// leg braking hard loads its servos much as a touchdown does) insufficient: contact needs
/// at least n consecutive ticks of evidence, more when it is weak.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactTrigger {
    sum: f64,
}

impl ContactTrigger {
    /// Feeds one tick's evidence; true once contact is declared.
    pub fn update(&mut self, evidence: &Evidence, config: &TouchdownConfig) -> bool {
        self.update_with(evidence, config.threshold, config.min_ticks)
    }

    /// Feeds one tick's evidence against threshold `threshold` with at least `min_ticks`
    /// ticks needed; true once contact is declared.
    pub fn update_with(&mut self, evidence: &Evidence, threshold: f64, min_ticks: u32) -> bool {
        let step = evidence
            .llr
            .min(threshold / f64::from(min_ticks.max(1)) * 1.0001);
        self.sum = (self.sum + step).max(0.0);
        self.sum > threshold
    }

    /// The CUSUM statistic S_k (dimensionless).
    pub fn sum(&self) -> f64 {
        self.sum
    }

    /// Forgets the evidence (at lift-off).
    pub fn reset(&mut self) {
        self.sum = 0.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn config() -> TouchdownConfig {
        TouchdownConfig::default()
    }

    /// A leg with a known Jacobian: torques of a foot force f are −Jᵀ f.
    fn hypotheses(support: f64) -> Hypotheses {
        let jacobian = Matrix3::new(0.0, 0.05, 0.13, 0.15, 0.0, 0.0, 0.0, -0.14, -0.02);
        let swing = Vector3::new(0.01, -0.05, 0.002);
        let f = Vector3::new(-1.0, 0.5, support);
        Hypotheses {
            swing,
            contact: swing - jacobian.transpose() * f,
            support,
            jacobian,
            up: Vector3::z(),
        }
    }

    #[test]
    fn the_hypotheses_themselves_give_the_extreme_fractions() {
        let h = hypotheses(4.0);
        let c = config();
        let at_swing = correspondence(&h.swing, &h, &c);
        let at_contact = correspondence(&h.contact, &h, &c);
        assert!(at_swing.load_fraction.abs() < 1e-12);
        assert!((at_contact.load_fraction - 1.0).abs() < 1e-12);
        // Symmetric: the ratio at the contact torques is minus the ratio at the swing torques.
        assert!((at_contact.llr + at_swing.llr).abs() < 1e-9);
        assert!(at_contact.llr > c.threshold);
        // Halfway is the decision boundary.
        let half = (h.swing + h.contact) * 0.5;
        assert!(correspondence(&half, &h, &c).llr.abs() < 1e-9);
    }

    #[test]
    fn tangential_force_is_a_nuisance() {
        // Any friction on top of the predicted support leaves the evidence unchanged.
        let h = hypotheses(4.0);
        let c = config();
        let friction = Vector3::new(2.0, -1.5, 0.0);
        let sensed = h.contact - h.jacobian.transpose() * friction;
        let e = correspondence(&sensed, &h, &c);
        assert!((e.load_fraction - 1.0).abs() < 1e-12);
        // ... but is measured: (−1, 0.5) of the hypothesis plus (2, −1.5), |(1, −1)| = √2 N,
        // and √1.25 N without the friction; in the air, none.
        assert!((e.tangential - 2f64.sqrt()).abs() < 1e-9);
        assert!((correspondence(&h.contact, &h, &c).tangential - 1.25f64.sqrt()).abs() < 1e-9);
        assert!(correspondence(&h.swing, &h, &c).tangential.abs() < 1e-12);
        // Horizontal is the world's: with the body pitched, "up" in the Jacobian's frame
        // tilts, and a force along that up has no horizontal part.
        let up = Vector3::new(0.3, 0.0, 1.0).normalize();
        let tilted = Hypotheses { up, ..h };
        let along_up = h.swing - h.jacobian.transpose() * (up * 5.0);
        assert!(correspondence(&along_up, &tilted, &c).tangential.abs() < 1e-9);
        // The supporting part is the normal force; a push more sideways than up (on an
        // obstacle's side) is not upright.
        assert!((e.normal - 4.0).abs() < 1e-9 && e.upright());
        let side = h.swing - h.jacobian.transpose() * Vector3::new(3.0, 0.0, 2.5);
        let e = correspondence(&side, &h, &c);
        assert!((e.normal - 2.5).abs() < 1e-9 && (e.tangential - 3.0).abs() < 1e-9);
        assert!(!e.upright());
        assert!(!correspondence(&h.swing, &h, &c).upright());
        // Twice the support: fraction 2.
        let more = h.contact - h.jacobian.transpose() * Vector3::new(0.0, 0.0, 4.0);
        assert!((correspondence(&more, &h, &c).load_fraction - 2.0).abs() < 1e-12);
    }

    #[test]
    fn the_ratio_is_the_gaussian_log_likelihood_ratio() {
        let c = config();
        let h = hypotheses(3.0);
        let sensed = h.swing + (h.contact - h.swing) * 0.8 + Vector3::new(0.01, -0.02, 0.005);
        // f̂_z is Gaussian with mean f_z and variance uᵀΣu: the log-likelihoods directly.
        let u = h.jacobian.try_inverse().unwrap() * Vector3::z();
        let var: f64 = (0..3)
            .map(|j| {
                let scale: f64 = c.model_error * h.swing[j].abs().max(h.contact[j].abs());
                u[j] * u[j] * (c.load_noise * c.load_noise + scale * scale)
            })
            .sum();
        let fz = -u.dot(&(sensed - h.swing));
        let log_p = |mean: f64| -0.5 * (fz - mean) * (fz - mean) / var;
        let e = correspondence(&sensed, &h, &c);
        assert!((e.llr - (log_p(3.0) - log_p(0.0))).abs() < 1e-9);
        assert!((e.separation - 3.0 / var.sqrt()).abs() < 1e-9);
    }

    #[test]
    fn degenerate_cases_give_no_evidence() {
        let c = config();
        let mut h = hypotheses(0.0);
        assert_eq!(correspondence(&h.contact, &h, &c), Evidence::default());
        h.support = 4.0;
        let nan = Vector3::new(f64::NAN, 0.0, 0.0);
        assert_eq!(correspondence(&nan, &h, &c), Evidence::default());
        h.jacobian = Matrix3::new(1.0, 2.0, 3.0, 2.0, 4.0, 6.0, 0.0, 0.0, 1.0);
        assert_eq!(correspondence(&h.contact, &h, &c), Evidence::default());
    }

    #[test]
    fn the_trigger_accumulates_and_drains() {
        let c = TouchdownConfig {
            threshold: 8.0,
            min_ticks: 2,
            ..config()
        };
        let e = |llr| Evidence {
            llr,
            ..Evidence::default()
        };
        let mut t = ContactTrigger::default();
        assert!(!t.update(&e(-20.0), &c));
        assert_eq!(t.sum(), 0.0); // never below zero
        assert!(!t.update(&e(3.0), &c));
        assert!(!t.update(&e(-1.0), &c)); // one tick against: drained, not reset
        assert!((t.sum() - 2.0).abs() < 1e-12);
        assert!(!t.update(&e(4.0), &c));
        assert!(t.update(&e(4.0), &c)); // 10 > 8
        t.reset();
        assert!(!t.update(&e(90.0), &c)); // a spike alone is clipped to h/2
        assert!(t.update(&e(9.0), &c)); // two strong ticks
        // A lower threshold with one tick: a single tick above it decides.
        t.reset();
        assert!(!t.update_with(&e(1.5), 2.0, 1));
        t.reset();
        assert!(t.update_with(&e(90.0), 2.0, 1));
        assert!((t.sum() - 2.0002).abs() < 1e-9); // clipped to h/1
    }
}
