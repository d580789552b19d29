//! Pacing a simulated run against the wall clock (live view and teleop).

use std::time::{Duration, Instant};

/// The fastest pacing factor `--speed` accepts (a hundred times real time).
pub const MAX_SPEED: f64 = 100.0;

/// Holds a simulation to `speed` × real time: run time t (s) is reached no earlier than
/// t / `speed` of wall time after the start. A simulation slower than that is not held.
#[derive(Debug, Clone, Copy)]
pub struct Pacer {
    start: Instant,
    speed: f64,
}

impl Pacer {
    /// Starts pacing now at `speed` (1 = real time, 2 = twice as fast).
    ///
    /// # Errors
    /// A speed that is not finite, or not in (0, [`MAX_SPEED`]], naming it.
    pub fn new(speed: f64) -> Result<Pacer, String> {
        if !(speed.is_finite() && speed > 0.0 && speed <= MAX_SPEED) {
            return Err(format!(
                "--speed = {speed} is invalid: expected a finite factor > 0 and at most {MAX_SPEED}"
            ));
        }
        Ok(Pacer {
            start: Instant::now(),
            speed,
        })
    }

    /// Counts run time from now on (run time 0 is due now).
    pub fn restart(&mut self) {
        self.start = Instant::now();
    }

    /// The pacing factor.
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// Wall time from the start at which run time `time` (s) is due.
    pub fn due(&self, time: f64) -> Duration {
        Duration::from_secs_f64((time / self.speed).max(0.0))
    }

    /// Sleeps until run time `time` (s) is due.
    pub fn wait(&self, time: f64) {
        let due = self.start + self.due(time);
        let now = Instant::now();
        if due > now {
            std::thread::sleep(due - now);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn run_time_is_due_at_time_over_speed() {
        let p = Pacer::new(2.0).unwrap();
        assert_eq!(p.due(3.0), Duration::from_millis(1500));
        assert_eq!(Pacer::new(0.5).unwrap().due(1.0), Duration::from_secs(2));
    }

    #[test]
    fn bad_speeds_are_errors_naming_the_flag() {
        for s in [0.0, -1.0, f64::NAN, f64::INFINITY, 101.0] {
            let e = Pacer::new(s).unwrap_err();
            assert!(e.contains("--speed"), "{e}");
        }
    }
}
