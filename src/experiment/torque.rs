//! Dynamic model validation (paper §III-B, Fig. 12): the model's torques against the
//! simulated servo torques of the right-front leg during a flat walk, with the three
//! stance-force models: the paper's minimum-norm (53), the compliant legs with pinned feet
//! and the servos' torque law at their measured deflection
//! (`hexapod_core::dynamics::StanceForces`).

use super::RunTrace;
use serde::Serialize;

/// How well one model's torques follow the simulated ones, per joint (coxa, femur, tibia).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct ModelFit {
    /// RMS of model minus simulated torque per joint (N·m).
    pub rms_error: [f64; 3],
    /// Correlation coefficient of model and simulated torque per joint.
    pub correlation: [f64; 3],
}

/// Model vs simulated torques of the right-front leg (coxa, femur, tibia), paired at the
/// same instant: the models evaluated for the state measured at the start of a control tick,
/// the simulator's servo output torque at that instant.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct TorqueComparison {
    /// Sample times (s), from the walk command's start on.
    #[serde(skip)]
    pub time: Vec<f64>,
    /// The paper's (53) torques (N·m).
    #[serde(skip)]
    pub model: Vec<[f64; 3]>,
    /// The compliant model's torques (N·m).
    #[serde(skip)]
    pub compliant_model: Vec<[f64; 3]>,
    /// The servo-deflection model's torques (N·m).
    #[serde(skip)]
    pub deflection_model: Vec<[f64; 3]>,
    /// Simulated torques (N·m).
    #[serde(skip)]
    pub sim: Vec<[f64; 3]>,
    /// Samples compared: ticks with every model's and the simulated torques.
    pub samples: usize,
    /// RMS of the simulated torque per joint (N·m), the scale of the errors.
    pub sim_rms: [f64; 3],
    /// The paper's minimum-norm (53).
    pub paper: ModelFit,
    /// The compliant legs with pinned feet.
    pub compliant: ModelFit,
    /// The servos' torque law at their measured deflection.
    pub deflection: ModelFit,
}

impl TorqueComparison {
    /// The comparison over the ticks of `trace` from `start` (s) on that have every model's
    /// and the simulated torques.
    ///
    /// # Errors
    /// A message if fewer than two ticks have them (the controller computed no model torques).
    pub fn from_trace(trace: &RunTrace, start: f64) -> Result<TorqueComparison, String> {
        let mut c = TorqueComparison::default();
        for (k, &t) in trace.time.iter().enumerate() {
            let get = |v: &Vec<Option<[f64; 3]>>| v.get(k).copied().flatten();
            if let (true, Some(m), Some(cm), Some(dm), Some(s)) = (
                t >= start,
                get(&trace.rf_model_torque),
                get(&trace.rf_compliant_torque),
                get(&trace.rf_deflection_torque),
                get(&trace.rf_sim_torque),
            ) {
                c.time.push(t);
                c.model.push(m);
                c.compliant_model.push(cm);
                c.deflection_model.push(dm);
                c.sim.push(s);
            }
        }
        c.samples = c.time.len();
        if c.samples < 2 {
            return Err(format!(
                "torque walk: {} ticks with model and simulated torques after t = {start} s \
                 (does the controller compute model torques?)",
                c.samples
            ));
        }
        let n = c.samples as f64;
        for j in 0..3 {
            let s: Vec<f64> = c.sim.iter().map(|v| v[j]).collect();
            c.sim_rms[j] = (s.iter().map(|v| v * v).sum::<f64>() / n).sqrt();
            for (fit, model) in [
                (&mut c.paper, &c.model),
                (&mut c.compliant, &c.compliant_model),
                (&mut c.deflection, &c.deflection_model),
            ] {
                let m: Vec<f64> = model.iter().map(|v| v[j]).collect();
                let err: f64 = m.iter().zip(&s).map(|(a, b)| (a - b).powi(2)).sum();
                fit.rms_error[j] = (err / n).sqrt();
                fit.correlation[j] = correlation(&m, &s);
            }
        }
        Ok(c)
    }
}

/// Pearson's correlation coefficient of two equally long series (0 if either is constant).
fn correlation(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        sab += (x - ma) * (y - mb);
        saa += (x - ma).powi(2);
        sbb += (y - mb).powi(2);
    }
    if saa > 0.0 && sbb > 0.0 {
        sab / (saa * sbb).sqrt()
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rms_error_and_correlation_of_known_series() {
        let n = 100;
        let mut trace = RunTrace::default();
        for k in 0..n {
            let t = k as f64 * 0.02;
            let s = (t * 3.0).sin();
            trace.time.push(t);
            // Paper = sim + 0.1 on every joint, compliant = −sim, deflection = 3 sim; the
            // first sample is before the start.
            trace.rf_sim_torque.push(Some([s, 2.0 * s, -s]));
            trace
                .rf_model_torque
                .push(Some([s + 0.1, 2.0 * s + 0.1, -s + 0.1]));
            trace.rf_compliant_torque.push(Some([-s, -2.0 * s, s]));
            trace
                .rf_deflection_torque
                .push(Some([3.0 * s, 6.0 * s, -3.0 * s]));
        }
        trace.rf_model_torque[5] = None;
        trace.rf_compliant_torque[7] = None;
        trace.rf_deflection_torque[9] = None;
        let c = TorqueComparison::from_trace(&trace, 0.01).unwrap();
        assert_eq!(c.samples, n - 4);
        for j in 0..3 {
            assert!((c.paper.rms_error[j] - 0.1).abs() < 1e-12);
            assert!((c.paper.correlation[j] - 1.0).abs() < 1e-12);
            assert!((c.compliant.rms_error[j] - 2.0 * c.sim_rms[j]).abs() < 1e-12);
            assert!((c.compliant.correlation[j] + 1.0).abs() < 1e-12);
            assert!((c.deflection.rms_error[j] - 2.0 * c.sim_rms[j]).abs() < 1e-12);
            assert!((c.deflection.correlation[j] - 1.0).abs() < 1e-12);
        }
        assert!(c.sim_rms[1] > 1.9 * c.sim_rms[0]);
    }

    #[test]
    fn no_model_torques_is_an_error() {
        let trace = RunTrace {
            time: vec![1.0, 2.0, 3.0],
            rf_sim_torque: vec![Some([0.0; 3]); 3],
            rf_model_torque: vec![None; 3],
            rf_compliant_torque: vec![Some([0.0; 3]); 3],
            rf_deflection_torque: vec![Some([0.0; 3]); 3],
            ..RunTrace::default()
        };
        let e = TorqueComparison::from_trace(&trace, 0.0).unwrap_err();
        assert!(e.contains("model torques"), "{e}");
    }
}
