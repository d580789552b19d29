//! Aggregates over seeds: the mean and the worst value of each metric.

use super::RunRecord;
use crate::scenario::ControllerMode;
use serde::Serialize;

/// Mean and worst of one metric over the seeds.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Stat {
    /// Mean over the seeds.
    pub mean: f64,
    /// Worst over the seeds (largest, or smallest for distances).
    pub worst: f64,
}

/// Which end of a metric is bad.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Aggregate {
    /// Larger is worse (falls, tilt, hanging legs, oversteps).
    Max,
    /// Smaller is worse (distance travelled).
    Min,
}

impl Stat {
    /// The statistic of `values` (0 for none), `worst` by `aggregate`.
    pub fn of(values: impl IntoIterator<Item = f64>, aggregate: Aggregate) -> Stat {
        let v: Vec<f64> = values.into_iter().collect();
        if v.is_empty() {
            return Stat::default();
        }
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        let worst = match aggregate {
            Aggregate::Max => v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            Aggregate::Min => v.iter().copied().fold(f64::INFINITY, f64::min),
        };
        Stat { mean, worst }
    }
}

/// One experiment with one controller over all seeds. Angles in rad, lengths in m.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExperimentSummary {
    /// Index of the experiment.
    pub experiment: usize,
    /// The controller.
    pub mode: ControllerMode,
    /// Runs aggregated (the seeds).
    pub runs: usize,
    /// Fall events per run.
    pub falls: Stat,
    /// Largest tilt of the body from horizontal per run (rad).
    pub tilt_max: Stat,
    /// RMS tilt per run (rad).
    pub tilt_rms: Stat,
    /// Legs found hanging at push start per run.
    pub hanging_legs: Stat,
    /// Overstep events per run.
    pub oversteps: Stat,
    /// Touchdowns per run.
    pub touchdowns: Stat,
    /// Planar distance travelled per run (m).
    pub distance: Stat,
    /// Planar distance commanded per run (m).
    pub commanded_distance: Stat,
    /// Travelled over commanded.
    pub distance_ratio: Stat,
    /// Runs whose body passed the experiment's goal (the traversal completed).
    pub completed: usize,
    /// Time to the goal over the runs that reached it (s; worst: longest).
    pub time_to_goal: Stat,
    /// Touchdown detection over all the runs ([`super::DetectionScore`]), foot truth.
    pub detection: super::DetectionScore,
    /// The same against the support truth.
    pub support_detection: super::DetectionScore,
    /// The holds against the foot truth.
    pub hold_detection: super::DetectionScore,
}

impl ExperimentSummary {
    /// The summary of `runs` (all of experiment `experiment` with `mode`).
    pub fn of(experiment: usize, mode: ControllerMode, runs: &[&RunRecord]) -> Self {
        let stat = |f: &dyn Fn(&RunRecord) -> f64, a| Stat::of(runs.iter().map(|r| f(r)), a);
        use Aggregate::{Max, Min};
        ExperimentSummary {
            experiment,
            mode,
            runs: runs.len(),
            falls: stat(&|r| f64::from(r.metrics.falls), Max),
            tilt_max: stat(&|r| r.metrics.tilt_max, Max),
            tilt_rms: stat(&|r| r.tilt_rms, Max),
            hanging_legs: stat(&|r| f64::from(r.metrics.hanging_legs), Max),
            oversteps: stat(&|r| f64::from(r.metrics.oversteps), Max),
            touchdowns: stat(&|r| f64::from(r.metrics.touchdowns), Max),
            distance: stat(&|r| r.metrics.distance, Min),
            commanded_distance: stat(&|r| r.metrics.commanded_distance, Min),
            distance_ratio: stat(&|r| r.metrics.distance_ratio, Min),
            completed: runs.iter().filter(|r| r.time_to_goal.is_some()).count(),
            time_to_goal: Stat::of(runs.iter().filter_map(|r| r.time_to_goal), Max),
            detection: merged(runs, |r| &r.detection),
            support_detection: merged(runs, |r| &r.support_detection),
            hold_detection: merged(runs, |r| &r.hold_detection),
        }
    }
}

/// The detection scores `score` picks from `runs`, merged.
fn merged(
    runs: &[&RunRecord],
    score: impl Fn(&RunRecord) -> &super::DetectionScore,
) -> super::DetectionScore {
    runs.iter()
        .fold(super::DetectionScore::default(), |mut d, r| {
            d.merge(score(r));
            d
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_and_worst_by_direction() {
        let s = Stat::of([1.0, 4.0, 1.0], Aggregate::Max);
        assert_eq!(
            s,
            Stat {
                mean: 2.0,
                worst: 4.0
            }
        );
        let s = Stat::of([0.9, 0.5, 1.0], Aggregate::Min);
        assert!((s.mean - 0.8).abs() < 1e-15 && s.worst == 0.5);
        assert_eq!(Stat::of([], Aggregate::Max), Stat::default());
    }
}
