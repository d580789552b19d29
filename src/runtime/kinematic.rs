//! [`KinematicPlatform`]: a robot that follows its joint targets exactly, for kinematic
//! playback of the controller (`hexapod gait`): no physics, no servo model, no truth.

use super::{Observe, Truth};
use core::convert::Infallible;
use hexapod_core::{Feedback, JointTargets, Platform};

/// Joints that are where they were last told to be: each [`Platform::advance`] moves them to
/// the last written targets. [`Platform::read`] reports those positions, the constant
/// velocity that reached them in the last advance (rad/s) and zero load (no masses). Until
/// the first targets arrive the pose is unknown and every reading is invalid.
#[derive(Clone, Debug, Default)]
pub struct KinematicPlatform {
    /// Platform time (s).
    time: f64,
    /// Joint positions (rad), once targets were written and time passed.
    position: Option<[f64; 18]>,
    /// Joint velocities over the last advance (rad/s).
    velocity: [f64; 18],
    /// The last written targets (rad).
    commanded: Option<[f64; 18]>,
}

impl Platform for KinematicPlatform {
    type Error = Infallible;

    fn read(&mut self) -> Result<Feedback, Infallible> {
        Ok(Feedback {
            time: self.time,
            position: self.position.unwrap_or([0.0; 18]),
            velocity: self.velocity,
            load: [0.0; 18],
            valid: [self.position.is_some(); 18],
        })
    }

    fn write(&mut self, targets: &JointTargets) -> Result<(), Infallible> {
        self.commanded = Some(targets.position);
        Ok(())
    }

    fn advance(&mut self, dt: f64) -> Result<(), Infallible> {
        if let Some(to) = self.commanded {
            self.velocity = match self.position {
                Some(from) => core::array::from_fn(|k| (to[k] - from[k]) / dt),
                None => [0.0; 18],
            };
            self.position = Some(to);
        }
        self.time += dt;
        Ok(())
    }
}

/// Playback knows no truth beyond the controller's own plan, and never faults.
impl Observe for KinematicPlatform {
    fn truth(&self) -> Option<Truth> {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_targets_after_time_passes_with_the_velocity_that_reached_them() {
        let mut p = KinematicPlatform::default();
        assert_eq!(
            p.read().unwrap().valid,
            [false; 18],
            "no pose before targets"
        );
        let mut t = JointTargets::default();
        t.position[4] = 0.5;
        p.write(&t).unwrap();
        assert_eq!(p.read().unwrap().valid, [false; 18], "targets take time");
        p.advance(0.01).unwrap();
        let f = p.read().unwrap();
        assert_eq!(
            (f.valid, f.position[4], f.velocity[4]),
            ([true; 18], 0.5, 0.0)
        );
        t.position[4] = 0.6;
        p.write(&t).unwrap();
        p.advance(0.01).unwrap();
        let f = p.read().unwrap();
        assert_eq!(f.position[4], 0.6);
        assert!((f.velocity[4] - 10.0).abs() < 1e-9, "{}", f.velocity[4]);
        assert!((f.time - 0.02).abs() < 1e-15 && f.load == [0.0; 18]);
    }
}
