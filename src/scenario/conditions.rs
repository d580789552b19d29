//! The paper's adverse conditions (§IV, §V) as scenario parameters: odometry drift and
//! terrain mismodelling, fixed or drawn per seed.
//!
//! ```toml
//! [conditions]
//! drift_velocity = [0.0, 0.0]  # m/s, world x, y: estimated minus true body position grows as v·t
//! drift_yaw_rate = 0.0         # rad/s: estimated minus true heading grows as ω·t
//! ramp_start_error = 0.0       # m: the believed ramp starts this far further along its direction
//! ramp_angle_error = 0.0       # rad: added to the believed ramp's angle
//!
//! [conditions.random]          # per-seed uniform draws [lo, hi], added to the values above
//! drift_speed = [0.0, 0.002]   # m/s, magnitude of an extra drift velocity ...
//! drift_heading = [-3.1416, 3.1416]  # rad from world +x, ... in this direction
//! drift_yaw_rate = [0.0, 0.0]  # rad/s
//! terrain_offset = [0.0, 0.0]  # m, added to controller.terrain_offset
//! ramp_start_error = [0.0, 0.0]  # m
//! ramp_angle_error = [0.0, 0.0]  # rad
//! obstacle_shift_x = [0.0, 0.0]  # m, moves every obstacle (the real position varies)
//! obstacle_shift_y = [0.0, 0.0]  # m
//! ```
//!
//! The drift accumulates from the start of the walk command (`command.start`) and turns the
//! estimate about the start position; the run loop applies it to the controller's terrain
//! every tick ([`crate::runtime::DriftedTerrain`]). Unmodelled obstacles are
//! `[[obstacles]]` with `hidden_from_controller = true`; a believed height error is
//! `controller.terrain_offset`. The ramp errors apply to the ramp the controller believes
//! (`controller.terrain`, or the real terrain when that is absent), which must be a ramp.
//!
//! The draws come from a SplitMix64 stream seeded by the scenario's `seed` (decorrelated from
//! the simulator's noise stream of the same seed) in the fixed order of the table above, one
//! draw per entry whether its range is empty or not: a seed always gives the same
//! conditions, and narrowing one range does not change the others.

use hexapod_sim::rng::SplitMix64;
use serde::{Deserialize, Serialize};

/// The `[conditions]` table: fixed values plus per-seed ranges.
#[derive(Debug, Clone, Copy, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConditionsSpec {
    /// Drift velocity v of the position estimate (m/s, world x and y).
    #[serde(default)]
    pub drift_velocity: [f64; 2],
    /// Heading drift rate ω of the estimate (rad/s).
    #[serde(default)]
    pub drift_yaw_rate: f64,
    /// Start-line error of the believed ramp, along its uphill direction (m).
    #[serde(default)]
    pub ramp_start_error: f64,
    /// Angle error of the believed ramp (rad).
    #[serde(default)]
    pub ramp_angle_error: f64,
    /// Per-seed ranges.
    #[serde(default)]
    pub random: RandomSpec,
}

/// Per-seed uniform ranges `[lo, hi]` (lo ≤ hi; `[x, x]` is the fixed value x).
#[derive(Debug, Clone, Copy, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RandomSpec {
    /// Magnitude of an extra drift velocity (m/s).
    #[serde(default)]
    pub drift_speed: [f64; 2],
    /// Direction of that drift velocity (rad from world +x).
    #[serde(default)]
    pub drift_heading: [f64; 2],
    /// Extra heading drift rate (rad/s).
    #[serde(default)]
    pub drift_yaw_rate: [f64; 2],
    /// Extra believed-terrain height offset (m).
    #[serde(default)]
    pub terrain_offset: [f64; 2],
    /// Extra ramp start-line error (m).
    #[serde(default)]
    pub ramp_start_error: [f64; 2],
    /// Extra ramp angle error (rad).
    #[serde(default)]
    pub ramp_angle_error: [f64; 2],
    /// Shift of every obstacle along world x (m).
    #[serde(default)]
    pub obstacle_shift_x: [f64; 2],
    /// Shift of every obstacle along world y (m).
    #[serde(default)]
    pub obstacle_shift_y: [f64; 2],
}

/// The conditions of one run: the fixed values with this seed's draws added.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Conditions {
    /// Drift velocity v (m/s, world x and y).
    pub drift_velocity: [f64; 2],
    /// Heading drift rate ω (rad/s).
    pub drift_yaw_rate: f64,
    /// Extra believed-terrain height offset (m), on top of `controller.terrain_offset`.
    pub terrain_offset: f64,
    /// Believed ramp start-line error (m).
    pub ramp_start_error: f64,
    /// Believed ramp angle error (rad).
    pub ramp_angle_error: f64,
    /// Shift of every obstacle (m, world x and y).
    pub obstacle_shift: [f64; 2],
}

/// Stream selector mixed into the seed: the ASCII of "conditio".
const STREAM: u64 = 0x636f_6e64_6974_696f;

impl ConditionsSpec {
    /// The first out-of-range entry as (dotted field path, value, what is expected).
    pub fn check(&self) -> Option<(String, f64, &'static str)> {
        let fixed = [
            ("drift_velocity", self.drift_velocity[0]),
            ("drift_velocity", self.drift_velocity[1]),
            ("drift_yaw_rate", self.drift_yaw_rate),
            ("ramp_start_error", self.ramp_start_error),
            ("ramp_angle_error", self.ramp_angle_error),
        ];
        for (name, v) in fixed {
            if !v.is_finite() {
                return Some((format!("conditions.{name}"), v, "must be finite"));
            }
        }
        let r = &self.random;
        let ranges = [
            ("drift_speed", r.drift_speed),
            ("drift_heading", r.drift_heading),
            ("drift_yaw_rate", r.drift_yaw_rate),
            ("terrain_offset", r.terrain_offset),
            ("ramp_start_error", r.ramp_start_error),
            ("ramp_angle_error", r.ramp_angle_error),
            ("obstacle_shift_x", r.obstacle_shift_x),
            ("obstacle_shift_y", r.obstacle_shift_y),
        ];
        for (name, [lo, hi]) in ranges {
            let field = format!("conditions.random.{name}");
            if !(lo.is_finite() && hi.is_finite()) {
                let bad = if lo.is_finite() { hi } else { lo };
                return Some((field, bad, "bounds must be finite"));
            }
            if lo > hi {
                return Some((field, lo, "lower bound must not exceed the upper bound"));
            }
        }
        if r.drift_speed[0] < 0.0 {
            return Some((
                "conditions.random.drift_speed".to_owned(),
                r.drift_speed[0],
                "a speed must be non-negative (m/s)",
            ));
        }
        None
    }

    /// True if a ramp error is asked for (fixed or random), so the believed terrain must be
    /// a ramp.
    pub fn needs_ramp(&self) -> bool {
        let r = &self.random;
        self.ramp_start_error != 0.0
            || self.ramp_angle_error != 0.0
            || r.ramp_start_error != [0.0, 0.0]
            || r.ramp_angle_error != [0.0, 0.0]
    }

    /// The conditions of the run with `seed`.
    pub fn draw(&self, seed: u64) -> Conditions {
        let mut rng = SplitMix64::new(seed ^ STREAM);
        let mut uniform = |[lo, hi]: [f64; 2]| {
            let u = rng.next_f64();
            if lo == hi { lo } else { lo + (hi - lo) * u }
        };
        let r = &self.random;
        let speed = uniform(r.drift_speed);
        let heading = uniform(r.drift_heading);
        let yaw_rate = uniform(r.drift_yaw_rate);
        let terrain_offset = uniform(r.terrain_offset);
        let ramp_start = uniform(r.ramp_start_error);
        let ramp_angle = uniform(r.ramp_angle_error);
        let shift_x = uniform(r.obstacle_shift_x);
        let shift_y = uniform(r.obstacle_shift_y);
        let (s, c) = heading.sin_cos();
        Conditions {
            drift_velocity: [
                self.drift_velocity[0] + speed * c,
                self.drift_velocity[1] + speed * s,
            ],
            drift_yaw_rate: self.drift_yaw_rate + yaw_rate,
            terrain_offset,
            ramp_start_error: self.ramp_start_error + ramp_start,
            ramp_angle_error: self.ramp_angle_error + ramp_angle,
            obstacle_shift: [shift_x, shift_y],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec() -> ConditionsSpec {
        ConditionsSpec {
            drift_velocity: [0.001, 0.0],
            random: RandomSpec {
                drift_speed: [0.001, 0.003],
                drift_heading: [-1.0, 1.0],
                obstacle_shift_x: [-0.02, 0.02],
                ..RandomSpec::default()
            },
            ..ConditionsSpec::default()
        }
    }

    #[test]
    fn draws_stay_in_their_ranges_and_differ_between_seeds() {
        let s = spec();
        let mut seen = Vec::new();
        for seed in 0..50 {
            let c = s.draw(seed);
            let extra = [c.drift_velocity[0] - 0.001, c.drift_velocity[1]];
            let speed = extra[0].hypot(extra[1]);
            assert!((0.001 - 1e-15..=0.003 + 1e-15).contains(&speed), "{speed}");
            let heading = extra[1].atan2(extra[0]);
            assert!((-1.0 - 1e-12..=1.0 + 1e-12).contains(&heading), "{heading}");
            assert!(c.obstacle_shift[0].abs() <= 0.02 && c.obstacle_shift[1] == 0.0);
            assert_eq!(c.drift_yaw_rate, 0.0);
            assert_eq!(c.terrain_offset, 0.0);
            seen.push(c.obstacle_shift[0]);
        }
        seen.sort_by(f64::total_cmp);
        seen.dedup();
        assert_eq!(
            seen.len(),
            50,
            "every seed draws a different obstacle shift"
        );
    }

    #[test]
    fn a_seed_always_draws_the_same_conditions() {
        assert_eq!(spec().draw(7), spec().draw(7));
        assert_ne!(spec().draw(7), spec().draw(8));
    }

    #[test]
    fn narrowing_one_range_leaves_the_other_draws_alone() {
        let mut narrow = spec();
        narrow.random.drift_speed = [0.002, 0.002];
        let (a, b) = (spec().draw(3), narrow.draw(3));
        assert_eq!(a.obstacle_shift, b.obstacle_shift);
    }

    #[test]
    fn bad_ranges_are_named() {
        let mut s = spec();
        s.random.drift_heading = [1.0, -1.0];
        assert_eq!(
            s.check().map(|c| c.0),
            Some("conditions.random.drift_heading".to_owned())
        );
        let mut s = spec();
        s.drift_yaw_rate = f64::NAN;
        assert_eq!(
            s.check().map(|c| c.0),
            Some("conditions.drift_yaw_rate".to_owned())
        );
        let mut s = spec();
        s.random.drift_speed = [-0.1, 0.0];
        assert_eq!(
            s.check().map(|c| c.0),
            Some("conditions.random.drift_speed".to_owned())
        );
        assert_eq!(spec().check(), None);
    }
}
