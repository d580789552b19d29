//! Teleop: a live velocity command that replaces the scenario's command schedule.
//!
//! Sources (the Foxglove Teleop panel through the live server, the keyboard, a gamepad) hand
//! their latest twist to a [`TeleopSender`]; the run loop polls its [`Teleop`] once per
//! control tick. The command is clamped by the gait's command limits
//! ([`hexapod_core::CommandLimits`]: speed, yaw rate and stride for the gait's push time),
//! and a deadman stops the robot when no message came for [`DEADMAN_TIMEOUT`].
//!
//! The deadman runs on the run's own clock: a message is stamped with the run time of the
//! first tick that sees it, and the command drops to zero once the run time is
//! [`DEADMAN_TIMEOUT`] past that stamp. In a live run paced at `--speed F` this is
//! 0.5 s / F of wall time; unpaced it is ticks, so the behaviour is deterministic in the
//! order of messages and ticks.

use hexapod_core::command::CommandState;
use hexapod_core::{Command, CommandLimits, Twist};
use std::sync::{Arc, Mutex, PoisonError};

/// Run time without a teleop message after which the command is zero (s).
pub const DEADMAN_TIMEOUT: f64 = 0.5;

/// The latest message of any source.
#[derive(Debug, Default)]
struct Inbox {
    twist: Twist,
    /// Messages accepted so far (a change tells the loop a new one came).
    count: u64,
    /// The first refused message, not yet reported.
    refused: Option<String>,
}

/// The sending side, cloned into every source (thread-safe).
#[derive(Debug, Clone, Default)]
pub struct TeleopSender(Arc<Mutex<Inbox>>);

impl TeleopSender {
    /// Hands over a twist (m/s, m/s, rad/s in the body frame: x forward, y left, yaw
    /// counter-clockwise). A non-finite component is refused: the message is dropped (the
    /// deadman still counts from the last good one) and reported once on the run's `/log`.
    pub fn send(&self, twist: Twist) {
        let mut inbox = self.0.lock().unwrap_or_else(PoisonError::into_inner);
        if [twist.vx, twist.vy, twist.yaw_rate]
            .iter()
            .all(|v| v.is_finite())
        {
            inbox.twist = twist;
            inbox.count += 1;
        } else {
            let message = format!("teleop: refused a non-finite command {twist:?}");
            inbox.refused.get_or_insert(message);
        }
    }

    /// Reports a message that could not be read (bad JSON, wrong schema) once on `/log`.
    pub fn refuse(&self, message: String) {
        let mut inbox = self.0.lock().unwrap_or_else(PoisonError::into_inner);
        inbox.refused.get_or_insert(message);
    }
}

/// What one poll of [`Teleop`] gives the run loop.
#[derive(Debug, Clone, PartialEq)]
pub struct TeleopPoll {
    /// The twist to walk with: the latest message within the limits, or zero.
    pub twist: Twist,
    /// Events for the run's `/log` (warnings): the first clamp, a deadman stop, a refused
    /// message.
    pub events: Vec<String>,
}

/// The receiving side, polled by the run loop each tick.
#[derive(Debug)]
pub struct Teleop {
    inbox: Arc<Mutex<Inbox>>,
    limits: CommandLimits,
    push_time: f64,
    seen: u64,
    /// Run time of the tick that first saw the latest message (s).
    stamp: Option<f64>,
    latest: Twist,
    clamp_reported: bool,
    /// True while the deadman holds the robot (reported once per stop).
    stopped: bool,
}

impl Teleop {
    /// A teleop command source for walking `walk`'s gait within `limits` (the controller's),
    /// with the sender its sources write to.
    pub fn new(limits: CommandLimits, walk: &Command) -> (Teleop, TeleopSender) {
        let sender = TeleopSender::default();
        let teleop = Teleop {
            inbox: Arc::clone(&sender.0),
            limits,
            push_time: walk.gait.longest_push_time(),
            seen: 0,
            stamp: None,
            latest: Twist::default(),
            clamp_reported: false,
            stopped: true,
        };
        (teleop, sender)
    }

    /// The command at run time `time` (s): the latest twist clamped by the limits, or zero
    /// before the first message and [`DEADMAN_TIMEOUT`] after the last.
    pub fn poll(&mut self, time: f64) -> TeleopPoll {
        let mut events = Vec::new();
        {
            let mut inbox = self.inbox.lock().unwrap_or_else(PoisonError::into_inner);
            if inbox.count != self.seen {
                self.seen = inbox.count;
                self.stamp = Some(time);
                self.latest = inbox.twist;
            }
            events.extend(inbox.refused.take());
        }
        let fresh = self.stamp.is_some_and(|s| time - s < DEADMAN_TIMEOUT);
        if !fresh {
            if !self.stopped && self.stamp.is_some() {
                events.push(format!(
                    "teleop: no command for {DEADMAN_TIMEOUT} s (deadman): stop"
                ));
            }
            self.stopped = true;
            return TeleopPoll {
                twist: Twist::default(),
                events,
            };
        }
        self.stopped = false;
        let (twist, clamped) = clamp(&self.latest, &self.limits, self.push_time);
        if clamped && !self.clamp_reported {
            self.clamp_reported = true;
            let t = &self.latest;
            events.push(format!(
                "teleop: command (vx {:.3} m/s, vy {:.3} m/s, yaw rate {:.3} rad/s) clamped by \
                 the gait's command limits (max_speed {} m/s, max_yaw_rate {} rad/s, max_stride \
                 {} m and {} rad per {:.3} s push) to ({:.3}, {:.3}, {:.3}); reported once",
                t.vx,
                t.vy,
                t.yaw_rate,
                self.limits.max_speed,
                self.limits.max_yaw_rate,
                self.limits.max_stride,
                self.limits.max_stride_angle,
                self.push_time,
                twist.vx,
                twist.vy,
                twist.yaw_rate
            ));
        }
        TeleopPoll { twist, events }
    }
}

/// `twist` saturated by `limits` for pushes of `push_time` s (what the controller's
/// [`CommandState`] would do without its acceleration limit), and whether it had to be.
pub fn clamp(twist: &Twist, limits: &CommandLimits, push_time: f64) -> (Twist, bool) {
    let mut probe = CommandState::default();
    let command = Command {
        twist: *twist,
        ..Command::default()
    };
    // An unbounded time step lifts the acceleration limit: the saturated target itself.
    match probe.update(&command, limits, push_time, f64::INFINITY) {
        Ok(()) => (
            probe.twist,
            probe.saturation.speed || probe.saturation.yaw_rate || probe.saturation.stride,
        ),
        Err(_) => (Twist::default(), true),
    }
}

/// A `geometry_msgs/Twist` in JSON (what Foxglove's Teleop panel publishes: `linear.x`,
/// `linear.y` in m/s, `angular.z` in rad/s; other components are ignored, missing ones are
/// zero) as a body-frame [`Twist`].
///
/// # Errors
/// A message that is not JSON, or whose components are not numbers, naming the field.
pub fn twist_from_json(payload: &[u8]) -> Result<Twist, String> {
    let v: serde_json::Value =
        serde_json::from_slice(payload).map_err(|e| format!("not JSON: {e}"))?;
    let field = |group: &str, axis: &str| -> Result<f64, String> {
        match v.get(group).and_then(|g| g.get(axis)) {
            None => Ok(0.0),
            Some(x) => x
                .as_f64()
                .ok_or_else(|| format!("{group}.{axis} = {x} is not a number")),
        }
    };
    if !v.is_object() {
        return Err(format!("expected a geometry_msgs/Twist object, got {v}"));
    }
    Ok(Twist::new(
        field("linear", "x")?,
        field("linear", "y")?,
        field("angular", "z")?,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn teleop() -> (Teleop, TeleopSender) {
        Teleop::new(CommandLimits::default(), &Command::default())
    }

    #[test]
    fn no_message_is_a_stop() {
        let (mut t, _tx) = teleop();
        let p = t.poll(0.0);
        assert_eq!(p.twist, Twist::default());
        assert!(p.events.is_empty(), "{:?}", p.events);
    }

    #[test]
    fn the_deadman_stops_half_a_second_of_run_time_after_the_last_message() {
        let (mut t, tx) = teleop();
        tx.send(Twist::new(0.02, 0.0, 0.1));
        assert_eq!(t.poll(1.0).twist, Twist::new(0.02, 0.0, 0.1));
        assert_eq!(t.poll(1.48).twist, Twist::new(0.02, 0.0, 0.1));
        let stop = t.poll(1.5);
        assert_eq!(stop.twist, Twist::default());
        assert_eq!(stop.events.len(), 1);
        assert!(stop.events[0].contains("deadman"), "{:?}", stop.events);
        // Reported once per stop; a new message walks again.
        assert!(t.poll(1.6).events.is_empty());
        tx.send(Twist::new(0.0, 0.0, -0.2));
        assert_eq!(t.poll(1.7).twist, Twist::new(0.0, 0.0, -0.2));
    }

    #[test]
    fn commands_beyond_the_gait_limits_are_clamped_and_reported_once() {
        let (mut t, tx) = teleop();
        let limits = CommandLimits::default();
        tx.send(Twist::new(0.0, 0.0, 5.0));
        let p = t.poll(0.0);
        assert!(p.twist.yaw_rate > 0.0);
        assert!(p.twist.yaw_rate <= limits.max_yaw_rate, "{:?}", p.twist);
        assert_eq!(p.events.len(), 1, "{:?}", p.events);
        assert!(p.events[0].contains("clamped"), "{:?}", p.events);
        tx.send(Twist::new(1.0, 0.0, 0.0));
        let p = t.poll(0.1);
        let (expected, clamped) = clamp(&Twist::new(1.0, 0.0, 0.0), &limits, 0.0);
        assert!(clamped);
        assert!(
            p.twist.vx > 0.0 && p.twist.vx <= limits.max_speed,
            "{:?}",
            p.twist
        );
        assert_eq!(p.twist.vy, 0.0);
        assert!(expected.vx >= p.twist.vx, "the stride limit only lowers it");
        assert!(p.events.is_empty(), "reported once: {:?}", p.events);
        // Within the limits nothing changes.
        let (ok, clamped) = clamp(&Twist::new(0.03, -0.01, 0.1), &limits, 0.5);
        assert_eq!((ok, clamped), (Twist::new(0.03, -0.01, 0.1), false));
    }

    #[test]
    fn non_finite_commands_are_refused_and_reported() {
        let (mut t, tx) = teleop();
        tx.send(Twist::new(f64::NAN, 0.0, 0.0));
        let p = t.poll(0.0);
        assert_eq!(p.twist, Twist::default());
        assert!(p.events[0].contains("non-finite"), "{:?}", p.events);
    }

    #[test]
    fn foxglove_teleop_twist_json_is_read() {
        let msg = br#"{"linear":{"x":0.05,"y":-0.01,"z":0},"angular":{"x":0,"y":0,"z":0.3}}"#;
        assert_eq!(twist_from_json(msg), Ok(Twist::new(0.05, -0.01, 0.3)));
        assert_eq!(twist_from_json(b"{}"), Ok(Twist::default()));
        let e = twist_from_json(br#"{"angular":{"z":"fast"}}"#).unwrap_err();
        assert!(e.contains("angular.z"), "{e}");
        assert!(twist_from_json(b"[1]").is_err());
        assert!(twist_from_json(b"nope").unwrap_err().contains("not JSON"));
    }
}
