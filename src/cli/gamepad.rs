//! Gamepad teleop (`--teleop gamepad`, cargo feature `gamepad`, gilrs): the left stick walks
//! (up = forward, sideways = sideways), the right stick turns (left = counter-clockwise), at
//! full deflection the controller's speed and yaw-rate limits. The sticks are sent every
//! [`PERIOD`] while a gamepad is connected; an unplugged gamepad sends nothing, so the
//! deadman stops the robot.

use super::CliError;
use crate::runtime::teleop::TeleopSender;
use gilrs::{Axis, Gilrs};
use hexapod_core::{CommandLimits, Twist};
use std::time::Duration;

/// Stick deflections below this (of full scale) count as zero.
pub const DEAD_ZONE: f64 = 0.1;
/// How often the sticks are read and sent.
pub const PERIOD: Duration = Duration::from_millis(50);

fn stick(v: f32) -> f64 {
    let v = f64::from(v).clamp(-1.0, 1.0);
    if v.abs() < DEAD_ZONE { 0.0 } else { v }
}

/// The twist of stick deflections in [-1, 1] (y up, x right), scaled to `limits`.
pub fn twist_of_sticks(left_x: f32, left_y: f32, right_x: f32, limits: &CommandLimits) -> Twist {
    Twist::new(
        stick(left_y) * limits.max_speed,
        -stick(left_x) * limits.max_speed,
        -stick(right_x) * limits.max_yaw_rate,
    )
}

/// Starts reading the first connected gamepad into `tx` (a background thread).
///
/// # Errors
/// The gamepad library cannot start (no input subsystem).
pub fn start(tx: TeleopSender, limits: CommandLimits) -> Result<(), CliError> {
    // Gilrs is not Send: it is made in its thread, which reports whether that worked.
    let (ready_tx, ready) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let mut gilrs = match Gilrs::new() {
            Ok(g) => {
                let _ = ready_tx.send(Ok(()));
                g
            }
            Err(e) => {
                let _ = ready_tx.send(Err(e.to_string()));
                return;
            }
        };
        loop {
            while gilrs.next_event().is_some() {}
            if let Some((_, pad)) = gilrs.gamepads().find(|(_, p)| p.is_connected()) {
                tx.send(twist_of_sticks(
                    pad.value(Axis::LeftStickX),
                    pad.value(Axis::LeftStickY),
                    pad.value(Axis::RightStickX),
                    &limits,
                ));
            }
            std::thread::sleep(PERIOD);
        }
    });
    match ready.recv() {
        Ok(Ok(())) => Ok(()),
        Ok(Err(e)) => Err(CliError::new("io", format!("--teleop gamepad: {e}"))),
        Err(_) => Err(CliError::new(
            "io",
            "--teleop gamepad: the gamepad thread ended",
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sticks_scale_to_the_limits_with_a_dead_zone() {
        let l = CommandLimits::default();
        assert_eq!(twist_of_sticks(0.05, -0.05, 0.0, &l), Twist::default());
        let t = twist_of_sticks(-1.0, 1.0, -1.0, &l);
        assert_eq!(t, Twist::new(l.max_speed, l.max_speed, l.max_yaw_rate));
    }
}
