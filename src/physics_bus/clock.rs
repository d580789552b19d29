//! How simulated time advances on the physics-backed bus: with the wall clock, or one
//! control period per goal SYNC_WRITE. Either way the world moves in whole physics steps.

/// How the bus advances simulated time.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Pacing {
    /// The simulation follows the wall-clock time between packets, in whole physics steps
    /// (the remainder is kept for the next packet). At most one control period is simulated
    /// per call of the emulator, so a machine too slow for real time runs the world slower
    /// instead of in bursts.
    #[default]
    RealTime,
    /// Deterministic: every goal-position SYNC_WRITE advances the simulation by exactly one
    /// control period, and nothing else does; replies are immediate (no modelled bus time).
    LockStep {
        /// The control period (s); `None`: the scenario's `1 / controller.control_rate`. It
        /// must be a whole number of physics steps.
        period: Option<f64>,
    },
}

/// Physics steps due, from elapsed time or from goal writes.
#[derive(Clone, Copy, Debug)]
pub(super) struct Clock {
    /// Physics step (s).
    h: f64,
    /// Physics steps per control period.
    period_steps: u64,
    lock_step: bool,
    /// Wall time not yet simulated (s, real-time mode), below one physics step.
    remainder: f64,
}

impl Clock {
    /// A clock of physics step `h` (s) and control period `period_steps` steps.
    pub(super) fn new(h: f64, period_steps: u64, lock_step: bool) -> Self {
        Clock {
            h,
            period_steps,
            lock_step,
            remainder: 0.0,
        }
    }

    /// Physics steps per control period.
    pub(super) fn period_steps(&self) -> u64 {
        self.period_steps
    }

    /// Steps due after `dt` seconds of wall time (0 in lock-step mode): whole steps, the
    /// remainder kept, at most one control period (the excess is dropped).
    pub(super) fn elapsed(&mut self, dt: f64) -> u64 {
        if self.lock_step || !(dt.is_finite() && dt > 0.0) {
            return 0;
        }
        let t = self.remainder + dt;
        let n = (t / self.h).floor();
        if n >= self.period_steps as f64 {
            self.remainder = 0.0;
            return self.period_steps;
        }
        self.remainder = t - n * self.h;
        n as u64
    }

    /// Steps due for one goal SYNC_WRITE (0 in real-time mode).
    pub(super) fn goal_write(&self) -> u64 {
        if self.lock_step { self.period_steps } else { 0 }
    }
}

/// The control period of `pacing` in whole physics steps of `h` (s), or why there is none.
pub(super) fn period_steps(period: f64, h: f64) -> Result<u64, String> {
    if !(period.is_finite() && period > 0.0) {
        return Err(format!(
            "control period {period} s must be a finite time > 0"
        ));
    }
    let n = (period / h).round();
    if n < 1.0 || (n * h - period).abs() > 1e-9 * period {
        return Err(format!(
            "control period {period} s is not a whole number of physics steps of {h} s"
        ));
    }
    Ok(n as u64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn real_time_keeps_the_remainder_and_caps_at_one_period() {
        let mut c = Clock::new(0.001, 20, false);
        assert_eq!(c.elapsed(0.0025), 2);
        assert_eq!(c.elapsed(0.0006), 1); // 0.5 ms left over + 0.6 ms
        assert_eq!(c.elapsed(1.0), 20);
        assert_eq!(c.goal_write(), 0);
    }

    #[test]
    fn lock_step_advances_only_on_goal_writes() {
        let mut c = Clock::new(0.001, 20, true);
        assert_eq!(c.elapsed(5.0), 0);
        assert_eq!(c.goal_write(), 20);
    }

    #[test]
    fn a_period_must_be_whole_physics_steps() {
        assert_eq!(period_steps(0.02, 0.001), Ok(20));
        let e = period_steps(0.0155, 0.001).unwrap_err();
        assert!(e.contains("whole number of physics steps"), "{e}");
        assert!(period_steps(0.0, 0.001).is_err());
    }
}
