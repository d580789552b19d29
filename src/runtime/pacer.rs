//! Pacing a simulated run against the wall clock (live view and teleop).

use std::time::{Duration, Instant};

/// The fastest pacing factor `--speed` accepts (a hundred times real time).
pub const MAX_SPEED: f64 = 100.0;

/// The most wall time a paced run makes up after falling behind (a slow tick); beyond it
/// the schedule slips, so a machine too slow for the pace runs slower instead of in bursts.
pub const MAX_CATCH_UP: Duration = Duration::from_millis(100);

/// Holds a simulation to `speed` × real time: run time t (s) is reached no earlier than
/// t / `speed` of wall time after the start (the start slips by any lag beyond
/// [`MAX_CATCH_UP`]).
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
    pub fn wait(&mut self, time: f64) {
        let sleep = self.schedule(time, Instant::now());
        if !sleep.is_zero() {
            std::thread::sleep(sleep);
        }
    }

    /// How long to sleep at wall time `now` before run time `time` is due; a lag beyond
    /// [`MAX_CATCH_UP`] moves the start instead.
    fn schedule(&mut self, time: f64, now: Instant) -> Duration {
        let due = self.start + self.due(time);
        if due > now {
            return due - now;
        }
        let lag = now - due;
        if lag > MAX_CATCH_UP {
            self.start += lag - MAX_CATCH_UP;
        }
        Duration::ZERO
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
    fn a_lag_is_made_up_only_up_to_the_catch_up_limit() {
        let mut p = Pacer::new(1.0).unwrap();
        let t0 = p.start;
        assert_eq!(p.schedule(0.5, t0), Duration::from_millis(500));
        // 50 ms late: made up (no sleep, the schedule stays).
        assert_eq!(
            p.schedule(1.0, t0 + Duration::from_millis(1050)),
            Duration::ZERO
        );
        assert_eq!(p.start, t0);
        // 1 s late: the start slips by all but the catch-up limit.
        assert_eq!(p.schedule(1.0, t0 + Duration::from_secs(2)), Duration::ZERO);
        assert_eq!(p.start, t0 + Duration::from_millis(900));
        assert_eq!(
            p.schedule(1.2, t0 + Duration::from_secs(2)),
            Duration::from_millis(100)
        );
    }

    #[test]
    fn bad_speeds_are_errors_naming_the_flag() {
        for s in [0.0, -1.0, f64::NAN, f64::INFINITY, 101.0] {
            let e = Pacer::new(s).unwrap_err();
            assert!(e.contains("--speed"), "{e}");
        }
    }
}
