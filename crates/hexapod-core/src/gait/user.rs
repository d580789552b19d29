//! User-defined gaits from a table (needs `alloc` and `serde`; TOML text with `toml`).
//!
//! The TOML form draws each leg's cycle as a string, one character per step, `S` for swing
//! and `.` for push:
//!
//! ```toml
//! name = "ripple-12"
//! transition_time = 0.098      # s per step
//! statically_stable = true     # default true
//! allow_together = []          # adjacent pairs allowed to swing at once, e.g. [["lm", "rm"]]
//!
//! [pattern]
//! lf = "......SS...."
//! lm = "....SS......"
//! lr = "..SS........"
//! rf = "SS.........."
//! rm = "..........SS"
//! rr = "........SS.."
//! ```
//!
//! Each pattern must hold exactly one run of `S` (runs may wrap around the end), and the
//! result must pass [`Gait::new`].

use super::{Gait, GaitError, GaitTable, LegPairs, MAX_STEPS, SwingWindow};
use crate::leg::{LegId, PerLeg};
use alloc::string::String;
use alloc::vec::Vec;

/// The per-leg step patterns of a [`GaitSpec`].
#[derive(Clone, Debug, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct PatternSpec {
    /// Left front.
    pub lf: String,
    /// Left middle.
    pub lm: String,
    /// Left rear.
    pub lr: String,
    /// Right front.
    pub rf: String,
    /// Right middle.
    pub rm: String,
    /// Right rear.
    pub rr: String,
}

impl PatternSpec {
    fn get(&self, leg: LegId) -> &str {
        match leg {
            LegId::LF => &self.lf,
            LegId::LM => &self.lm,
            LegId::LR => &self.lr,
            LegId::RF => &self.rf,
            LegId::RM => &self.rm,
            LegId::RR => &self.rr,
        }
    }
}

fn default_true() -> bool {
    true
}

/// A user-defined gait as written in a file (see the module documentation).
#[derive(Clone, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct GaitSpec {
    /// Name of the gait.
    pub name: String,
    /// Duration of one step (s).
    pub transition_time: f64,
    /// Whether the gait must keep at least three feet, on both sides, down (default true).
    #[serde(default = "default_true")]
    pub statically_stable: bool,
    /// Adjacent leg pairs allowed to swing at the same time.
    #[serde(default)]
    pub allow_together: Vec<[LegId; 2]>,
    /// One string per leg, one character per step: `S` swing, `.` push.
    pub pattern: PatternSpec,
}

impl GaitSpec {
    /// Checks the table and builds the gait.
    ///
    /// # Errors
    /// [`GaitError`] naming the field, leg and step at fault: unequal pattern lengths, a
    /// character other than `S` and `.`, a leg that never swings, swings more than once or
    /// never pushes, and every check of [`Gait::new`].
    pub fn to_gait(&self) -> Result<Gait, GaitError> {
        let steps = self.pattern.lf.chars().count();
        let mut swing = PerLeg(
            [SwingWindow {
                start: 0,
                length: 0,
            }; 6],
        );
        for leg in LegId::ALL {
            swing[leg] = parse_pattern(leg, self.pattern.get(leg), steps)?;
        }
        let allow_together = self
            .allow_together
            .iter()
            .fold(LegPairs::EMPTY, |set, [a, b]| set.with(*a, *b));
        Gait::new(GaitTable {
            steps,
            transition_time: self.transition_time,
            swing,
            statically_stable: self.statically_stable,
            allow_together,
        })
    }
}

/// The swing window drawn by one pattern string.
fn parse_pattern(leg: LegId, pattern: &str, expected: usize) -> Result<SwingWindow, GaitError> {
    let length = pattern.chars().count();
    if length != expected {
        return Err(GaitError::PatternLength {
            leg,
            length,
            expected,
        });
    }
    if !(2..=MAX_STEPS).contains(&length) {
        return Err(GaitError::Steps {
            value: length,
            max: MAX_STEPS,
        });
    }
    let mut swings: Vec<bool> = Vec::with_capacity(length);
    for (step, c) in pattern.chars().enumerate() {
        match c {
            'S' | 's' => swings.push(true),
            '.' => swings.push(false),
            found => return Err(GaitError::PatternCharacter { leg, step, found }),
        }
    }
    let swing_steps = swings.iter().filter(|&&s| s).count();
    if swing_steps == 0 {
        return Err(GaitError::NeverSwings { leg });
    }
    if swing_steps == length {
        return Err(GaitError::NeverPushes { leg });
    }
    // A run starts where a swing step follows a push step (cyclically).
    let starts: Vec<usize> = (0..length)
        .filter(|&k| swings[k] && !swings[(k + length - 1) % length])
        .collect();
    if starts.len() != 1 {
        return Err(GaitError::SwingsMoreThanOnce {
            leg,
            runs: starts.len(),
        });
    }
    Ok(SwingWindow {
        start: starts[0] as u16,
        length: swing_steps as u16,
    })
}

/// Why a gait file was rejected.
#[cfg(feature = "toml")]
#[derive(Debug, thiserror::Error)]
pub enum GaitFileError {
    /// Not valid TOML, an unknown or missing field, or a value of the wrong type; the
    /// message gives the field path and the line.
    #[error("gait file: {0}")]
    Toml(#[from] toml::de::Error),
    /// The table parsed but is not a valid gait.
    #[error("gait `{name}`: {source}")]
    Invalid {
        /// The gait's `name`.
        name: String,
        /// What is wrong.
        source: GaitError,
    },
}

/// A named user gait read from TOML text.
#[cfg(feature = "toml")]
#[derive(Clone, Debug, PartialEq)]
pub struct NamedGait {
    /// The gait's `name`.
    pub name: String,
    /// The validated gait.
    pub gait: Gait,
}

/// Reads and validates a user gait from TOML text (see the module documentation).
///
/// # Errors
/// [`GaitFileError::Toml`] for syntax, unknown fields and types (with the field path),
/// [`GaitFileError::Invalid`] for a table that is not a valid gait.
#[cfg(feature = "toml")]
pub fn gait_from_toml_str(text: &str) -> Result<NamedGait, GaitFileError> {
    let spec: GaitSpec = toml::from_str(text)?;
    let gait = spec.to_gait().map_err(|source| GaitFileError::Invalid {
        name: spec.name.clone(),
        source,
    })?;
    Ok(NamedGait {
        name: spec.name,
        gait,
    })
}
