//! Why a gait table was rejected.

use crate::leg::LegId;

/// A gait table that is not a valid gait. Every variant names the field or leg and step at
/// fault; field paths are those of the TOML form (`GaitSpec`, features `alloc` + `serde`).
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GaitError {
    /// `transition_time` is not a finite positive number of seconds.
    #[error("transition_time: {value} s must be finite and positive")]
    TransitionTime {
        /// The value given (s).
        value: f64,
    },
    /// The number of steps per cycle is outside 2 ..= [`super::MAX_STEPS`].
    #[error("steps per cycle: {value} is outside 2 ..= {max}")]
    Steps {
        /// The value given.
        value: usize,
        /// The largest accepted value.
        max: usize,
    },
    /// A leg's pattern has another length than the others (TOML form).
    #[error("pattern.{leg}: {length} steps, but pattern.lf has {expected}")]
    PatternLength {
        /// Leg.
        leg: LegId,
        /// Its pattern length.
        length: usize,
        /// The length of the first pattern.
        expected: usize,
    },
    /// A pattern character is neither `S` (swing) nor `.` (push) (TOML form).
    #[error(
        "pattern.{leg}: character {found:?} at step {step} is neither 'S' (swing) nor '.' (push)"
    )]
    PatternCharacter {
        /// Leg.
        leg: LegId,
        /// Step index (0-based).
        step: usize,
        /// The character found.
        found: char,
    },
    /// A swing window starts outside the cycle.
    #[error("{leg}: swing start step {start} is not below the {steps} steps of the cycle")]
    SwingStart {
        /// Leg.
        leg: LegId,
        /// Start step given.
        start: usize,
        /// Steps per cycle.
        steps: usize,
    },
    /// A leg never swings: it could never be placed again.
    #[error("{leg}: the leg never swings (every leg must swing exactly once per cycle)")]
    NeverSwings {
        /// Leg.
        leg: LegId,
    },
    /// A leg swings in more than one separate run per cycle.
    #[error(
        "{leg}: the leg swings {runs} separate times per cycle (every leg must swing exactly once)"
    )]
    SwingsMoreThanOnce {
        /// Leg.
        leg: LegId,
        /// Number of separate swing runs found.
        runs: usize,
    },
    /// A leg swings for the whole cycle: it never pushes.
    #[error("{leg}: the leg swings for the whole cycle and never pushes")]
    NeverPushes {
        /// Leg.
        leg: LegId,
    },
    /// A statically stable gait lifts so many legs that fewer than three feet are down.
    #[error("step {step}: only {down} feet are down, a statically stable gait needs at least 3")]
    TooFewFeetDown {
        /// Step index (0-based).
        step: usize,
        /// Feet down at that step.
        down: usize,
    },
    /// A statically stable gait leaves one side of the body with no foot down.
    #[error("step {step}: no foot is down on the {side} side, a statically stable gait needs both")]
    OneSided {
        /// Step index (0-based).
        step: usize,
        /// "left" or "right".
        side: &'static str,
    },
    /// Two adjacent legs ([`LegId::neighbours`]) swing together and the gait does not allow it.
    #[error(
        "step {step}: adjacent legs {a} and {b} swing together (list them in allow_together if intended)"
    )]
    AdjacentSwing {
        /// Step index (0-based).
        step: usize,
        /// First leg.
        a: LegId,
        /// Second leg.
        b: LegId,
    },
    /// `allow_together` names two legs that are not neighbours (or a leg with itself), so the
    /// entry would have no effect: most likely a typo.
    #[error("allow_together: {a} and {b} are not adjacent legs, the entry has no effect")]
    NotAdjacent {
        /// First leg.
        a: LegId,
        /// Second leg.
        b: LegId,
    },
}
