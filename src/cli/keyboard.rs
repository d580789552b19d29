//! Keyboard teleop (`--teleop keyboard`): keys in the terminal set a latched twist, re-sent
//! every [`RESEND`] until changed; space stops. Ctrl-C still interrupts the run (raw mode
//! swallows the signal, so the key raises it).
//!
//! | keys | effect |
//! |---|---|
//! | ↑ / W, ↓ / S | forward speed ± [`SPEED_STEP`] |
//! | A, D | leftward speed ± [`SPEED_STEP`] |
//! | ← / Q, → / E | yaw rate (counter-clockwise) ± [`YAW_STEP`] |
//! | space | stop (zero twist) |
//!
//! The latched twist is capped at the controller's speed and yaw-rate limits, so holding a
//! key does not wind it up beyond them. The deadman then catches a keyboard that went away.

use super::CliError;
use crate::runtime::teleop::TeleopSender;
use crossterm::event::{self, Event, KeyCode, KeyEventKind, KeyModifiers};
use hexapod_core::{CommandLimits, Twist};
use std::io::IsTerminal;
use std::time::Duration;

/// Step of the forward and leftward speed per key press (m/s).
pub const SPEED_STEP: f64 = 0.02;
/// Step of the yaw rate per key press (rad/s).
pub const YAW_STEP: f64 = 0.1;
/// How often the latched twist is sent again (well within the deadman's 0.5 s).
pub const RESEND: Duration = Duration::from_millis(100);

/// Puts the terminal back into cooked mode when dropped.
pub struct RawMode(());

impl Drop for RawMode {
    fn drop(&mut self) {
        let _ = crossterm::terminal::disable_raw_mode();
    }
}

/// The twist after key `code` (with `modifiers`), capped at `limits`; `None` for keys that
/// do nothing.
pub fn apply_key(twist: Twist, code: KeyCode, limits: &CommandLimits) -> Option<Twist> {
    let (mut vx, mut vy, mut w) = (twist.vx, twist.vy, twist.yaw_rate);
    match code {
        KeyCode::Up | KeyCode::Char('w' | 'W') => vx += SPEED_STEP,
        KeyCode::Down | KeyCode::Char('s' | 'S') => vx -= SPEED_STEP,
        KeyCode::Char('a' | 'A') => vy += SPEED_STEP,
        KeyCode::Char('d' | 'D') => vy -= SPEED_STEP,
        KeyCode::Left | KeyCode::Char('q' | 'Q') => w += YAW_STEP,
        KeyCode::Right | KeyCode::Char('e' | 'E') => w -= YAW_STEP,
        KeyCode::Char(' ') => return Some(Twist::default()),
        _ => return None,
    }
    let speed = vx.hypot(vy);
    if speed > limits.max_speed {
        vx *= limits.max_speed / speed;
        vy *= limits.max_speed / speed;
    }
    let w = w.clamp(-limits.max_yaw_rate, limits.max_yaw_rate);
    Some(Twist::new(vx, vy, w))
}

/// Starts reading keys from the terminal into `tx` (a background thread); the terminal is
/// in raw mode until the returned guard is dropped.
///
/// # Errors
/// Stdin is not a terminal, or raw mode cannot be set.
pub fn start(tx: TeleopSender, limits: CommandLimits) -> Result<RawMode, CliError> {
    if !std::io::stdin().is_terminal() {
        return Err(CliError::invalid(
            "--teleop keyboard needs a terminal on stdin (use --teleop foxglove or gamepad)",
        ));
    }
    crossterm::terminal::enable_raw_mode()
        .map_err(|e| CliError::new("io", format!("--teleop keyboard: raw mode: {e}")))?;
    let guard = RawMode(());
    std::thread::spawn(move || {
        let mut twist = Twist::default();
        loop {
            match event::poll(RESEND) {
                Ok(true) => match event::read() {
                    Ok(Event::Key(k)) if k.kind != KeyEventKind::Release => {
                        if k.modifiers.contains(KeyModifiers::CONTROL)
                            && matches!(k.code, KeyCode::Char('c' | 'C'))
                        {
                            let _ = signal_hook::low_level::raise(signal_hook::consts::SIGINT);
                            return;
                        }
                        if let Some(t) = apply_key(twist, k.code, &limits) {
                            twist = t;
                        }
                    }
                    Ok(_) => {}
                    Err(_) => return,
                },
                Ok(false) => {}
                Err(_) => return,
            }
            tx.send(twist);
        }
    });
    Ok(guard)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_step_the_twist_within_the_limits_and_space_stops() {
        let limits = CommandLimits::default();
        let mut t = Twist::default();
        for _ in 0..100 {
            t = apply_key(t, KeyCode::Char('w'), &limits).unwrap();
        }
        assert!((t.vx - limits.max_speed).abs() < 1e-12, "{t:?}");
        t = apply_key(t, KeyCode::Left, &limits).unwrap();
        assert!((t.yaw_rate - YAW_STEP).abs() < 1e-12);
        t = apply_key(t, KeyCode::Char('e'), &limits).unwrap();
        t = apply_key(t, KeyCode::Char('e'), &limits).unwrap();
        assert!((t.yaw_rate + YAW_STEP).abs() < 1e-12);
        assert_eq!(apply_key(t, KeyCode::Char('x'), &limits), None);
        assert_eq!(
            apply_key(t, KeyCode::Char(' '), &limits),
            Some(Twist::default())
        );
    }
}
