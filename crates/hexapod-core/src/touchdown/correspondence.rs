//! The torque correspondence test of Algorithm 1, line 8: does the sensed load of a lowering
//! leg look like the model's "this leg has touched down" torques or like its swing torques?

use super::TouchdownConfig;
use nalgebra::Vector3;

/// The evidence one tick gives about one lowering leg.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Evidence {
    /// Log-likelihood ratio ln p(τ_s | contact) − ln p(τ_s | swing) of the sensed torques τ_s
    /// under the two hypotheses (dimensionless): > 0 favours contact.
    pub llr: f64,
    /// Least-squares estimate of the share of its contact load the leg carries: 0 for the
    /// swing torques, 1 for the touchdown torques (dimensionless).
    pub load_fraction: f64,
    /// How far apart the hypotheses are in units of the noise, √(Δᵀ Σ⁻¹ Δ): below ~2 the
    /// test cannot tell them apart (dimensionless).
    pub separation: f64,
}

/// The normalised-residual test between the two torque hypotheses of one leg (N·m, about
/// each joint's +axis, coxa, femur, tibia):
///
/// - `swing`: the model torques with the leg in the air, the leg's rows of τ_a (56);
/// - `contact`: the leg's rows of (53) with ip_leg = 1 (Algorithm 1, lines 5-7);
/// - `sensed`: the servos' load τ_s.
///
/// Noise model: per joint j, τ_s,j = τ_j + n_j with independent Gaussian n_j of variance
/// σ_j² = σ_load² + (ε · max(|swing_j|, |contact_j|))², σ_load = `config.load_noise`,
/// ε = `config.model_error`. With Δ = contact − swing, r = sensed − swing and W = Σ⁻¹:
///
/// - llr = rᵀWΔ − ½ ΔᵀWΔ = ½ (‖r‖²_W − ‖r − Δ‖²_W), the log-likelihood ratio;
/// - load_fraction = rᵀWΔ / ΔᵀWΔ; then llr = ΔᵀWΔ (load_fraction − ½), so llr > 0 exactly
///   when the leg carries more than half the load the model predicts for it;
/// - separation = √(ΔᵀWΔ).
pub fn correspondence(
    sensed: &Vector3<f64>,
    swing: &Vector3<f64>,
    contact: &Vector3<f64>,
    config: &TouchdownConfig,
) -> Evidence {
    let mut s = 0.0;
    let mut rwd = 0.0;
    for j in 0..3 {
        let scale = config.model_error * swing[j].abs().max(contact[j].abs());
        let w = 1.0 / (config.load_noise * config.load_noise + scale * scale);
        let d = contact[j] - swing[j];
        s += w * d * d;
        rwd += w * (sensed[j] - swing[j]) * d;
    }
    if !(s > 0.0 && s.is_finite() && rwd.is_finite()) {
        // Identical hypotheses (or a non-finite reading): no evidence either way.
        return Evidence::default();
    }
    Evidence {
        llr: rwd - 0.5 * s,
        load_fraction: rwd / s,
        separation: crate::math::sqrt(s),
    }
}

/// A Schmitt trigger on the log-likelihood ratio: evidence accumulates on ticks with
/// llr > `enter`, is kept while `exit` ≤ llr ≤ `enter`, and resets when llr < `exit`; contact
/// is declared after `confirm_ticks` ticks of evidence.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ContactTrigger {
    count: u32,
}

impl ContactTrigger {
    /// Feeds one tick's evidence; true once contact is declared.
    pub fn update(&mut self, evidence: &Evidence, config: &TouchdownConfig) -> bool {
        if evidence.llr > config.enter {
            self.count = self.count.saturating_add(1);
        } else if evidence.llr < config.exit {
            self.count = 0;
        }
        self.count >= config.confirm_ticks
    }

    /// Ticks of evidence so far.
    pub fn count(&self) -> u32 {
        self.count
    }

    /// Forgets the evidence (at lift-off).
    pub fn reset(&mut self) {
        self.count = 0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn config() -> TouchdownConfig {
        TouchdownConfig::default()
    }

    #[test]
    fn the_hypotheses_themselves_give_the_extreme_fractions() {
        let swing = Vector3::new(0.01, 0.05, 0.02);
        let contact = Vector3::new(0.0, 0.45, -0.30);
        let c = config();
        let at_swing = correspondence(&swing, &swing, &contact, &c);
        let at_contact = correspondence(&contact, &swing, &contact, &c);
        assert!(at_swing.load_fraction.abs() < 1e-12);
        assert!((at_contact.load_fraction - 1.0).abs() < 1e-12);
        // Symmetric: the ratio at the contact torques is minus the ratio at the swing torques.
        assert!((at_contact.llr + at_swing.llr).abs() < 1e-9);
        assert!(at_contact.llr > c.enter);
        // Halfway is the decision boundary.
        let half = (swing + contact) * 0.5;
        assert!(correspondence(&half, &swing, &contact, &c).llr.abs() < 1e-9);
    }

    #[test]
    fn the_ratio_is_the_gaussian_log_likelihood_ratio() {
        let c = config();
        let swing: Vector3<f64> = Vector3::new(0.02, 0.1, 0.05);
        let contact: Vector3<f64> = Vector3::new(-0.05, 0.4, -0.2);
        let sensed = Vector3::new(0.01, 0.3, -0.1);
        let log_p = |mean: &Vector3<f64>| -> f64 {
            (0..3)
                .map(|j| {
                    let scale = c.model_error * swing[j].abs().max(contact[j].abs());
                    let var = c.load_noise * c.load_noise + scale * scale;
                    -0.5 * (sensed[j] - mean[j]).powi(2) / var
                })
                .sum()
        };
        let e = correspondence(&sensed, &swing, &contact, &c);
        assert!((e.llr - (log_p(&contact) - log_p(&swing))).abs() < 1e-9);
        assert!(e.separation > 2.0);
    }

    #[test]
    fn identical_hypotheses_give_no_evidence() {
        let v = Vector3::new(0.1, 0.2, 0.3);
        let e = correspondence(&Vector3::new(1.0, 1.0, 1.0), &v, &v, &config());
        assert_eq!(e, Evidence::default());
        let nan = correspondence(&Vector3::new(f64::NAN, 0.0, 0.0), &v, &(v * 2.0), &config());
        assert_eq!(nan, Evidence::default());
    }

    #[test]
    fn the_trigger_has_hysteresis() {
        let c = TouchdownConfig {
            enter: 4.0,
            exit: 0.0,
            confirm_ticks: 3,
            ..config()
        };
        let e = |llr| Evidence {
            llr,
            ..Evidence::default()
        };
        let mut t = ContactTrigger::default();
        assert!(!t.update(&e(5.0), &c));
        assert!(!t.update(&e(2.0), &c)); // between the thresholds: kept, not counted
        assert_eq!(t.count(), 1);
        assert!(!t.update(&e(5.0), &c));
        assert!(t.update(&e(5.0), &c));
        t.reset();
        assert!(!t.update(&e(5.0), &c));
        assert!(!t.update(&e(-1.0), &c)); // below exit: reset
        assert_eq!(t.count(), 0);
    }
}
