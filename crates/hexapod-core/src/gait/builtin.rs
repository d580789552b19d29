//! The built-in gaits: NUKE's five hexapod gaits with NUKE's own tables (vanadiumlabs/pypose,
//! tools/models/core/gaits.h), the tripod without NUKE's bug (there the TRIPOD branch sets
//! `gaitLegNo[RIGHT_REAR]` twice and never `RIGHT_MIDDLE`, so RM lifts with RF and LM),
//! and a wave gait.

use super::{Gait, GaitTable, LegPairs, SwingWindow};
use crate::leg::{LegId, PerLeg};
use core::fmt;
use core::str::FromStr;

/// NUKE's `STD_TRANSITION`, 98 ms per step (s).
pub const NUKE_STD_TRANSITION: f64 = 0.098;
/// The 65 ms per step of NUKE's smooth gaits (s).
pub const NUKE_SMOOTH_TRANSITION: f64 = 0.065;

/// One of the built-in gaits.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum GaitKind {
    /// NUKE RIPPLE: 12 steps, 10 push, 98 ms; starts RF 0, LR 2, LM 4, LF 6, RR 8, RM 10.
    Ripple,
    /// NUKE RIPPLE_SMOOTH: 24 steps, 20 push, 65 ms; starts RF 0, LR 4, LM 8, LF 12, RR 16,
    /// RM 20.
    RippleSmooth,
    /// NUKE AMBLE: 6 steps, 4 push, 98 ms; starts RF + LR 0, LF + RR 2, RM + LM 4.
    Amble,
    /// NUKE AMBLE_SMOOTH: 12 steps, 8 push, 65 ms; starts RF + LR 0, LF + RR 4, RM + LM 8.
    AmbleSmooth,
    /// NUKE TRIPOD: 4 steps, 2 push, 98 ms; RF, LM, RR start at 0 and LF, RM, LR at 2 (the
    /// assignment NUKE intends; its gaits.h sets RR twice and leaves RM at 0).
    Tripod,
    /// Wave: one leg at a time, rear to front on each side, left side first: 24 steps, 20
    /// push, 65 ms; starts LR 0, LM 4, LF 8, RR 12, RM 16, RF 20 (the leg order of Phoenix's
    /// Wave 24, KurtE/Arduino_Phoenix_Parts `APG[]`).
    Wave,
}

impl GaitKind {
    /// All built-in gaits.
    pub const ALL: [GaitKind; 6] = [
        GaitKind::Ripple,
        GaitKind::RippleSmooth,
        GaitKind::Amble,
        GaitKind::AmbleSmooth,
        GaitKind::Tripod,
        GaitKind::Wave,
    ];

    /// Kebab-case name (`ripple`, `ripple-smooth`, `amble`, `amble-smooth`, `tripod`, `wave`).
    pub const fn name(self) -> &'static str {
        match self {
            GaitKind::Ripple => "ripple",
            GaitKind::RippleSmooth => "ripple-smooth",
            GaitKind::Amble => "amble",
            GaitKind::AmbleSmooth => "amble-smooth",
            GaitKind::Tripod => "tripod",
            GaitKind::Wave => "wave",
        }
    }

    /// The gait's table, validated (a test checks every built-in against [`Gait::new`]).
    pub const fn gait(self) -> Gait {
        use LegId::*;
        let (steps, push, tran, starts, together): (usize, usize, f64, [(LegId, u16); 6], _) =
            match self {
                GaitKind::Ripple => (
                    12,
                    10,
                    NUKE_STD_TRANSITION,
                    [(RF, 0), (LR, 2), (LM, 4), (LF, 6), (RR, 8), (RM, 10)],
                    LegPairs::EMPTY,
                ),
                GaitKind::RippleSmooth => (
                    24,
                    20,
                    NUKE_SMOOTH_TRANSITION,
                    [(RF, 0), (LR, 4), (LM, 8), (LF, 12), (RR, 16), (RM, 20)],
                    LegPairs::EMPTY,
                ),
                GaitKind::Amble => (
                    6,
                    4,
                    NUKE_STD_TRANSITION,
                    [(RF, 0), (LR, 0), (LF, 2), (RR, 2), (RM, 4), (LM, 4)],
                    LegPairs::EMPTY.with(LM, RM),
                ),
                GaitKind::AmbleSmooth => (
                    12,
                    8,
                    NUKE_SMOOTH_TRANSITION,
                    [(RF, 0), (LR, 0), (LF, 4), (RR, 4), (RM, 8), (LM, 8)],
                    LegPairs::EMPTY.with(LM, RM),
                ),
                GaitKind::Tripod => (
                    4,
                    2,
                    NUKE_STD_TRANSITION,
                    [(RF, 0), (LM, 0), (RR, 0), (LF, 2), (RM, 2), (LR, 2)],
                    LegPairs::EMPTY,
                ),
                GaitKind::Wave => (
                    24,
                    20,
                    NUKE_SMOOTH_TRANSITION,
                    [(LR, 0), (LM, 4), (LF, 8), (RR, 12), (RM, 16), (RF, 20)],
                    LegPairs::EMPTY,
                ),
            };
        let mut swing = [SwingWindow {
            start: 0,
            length: 0,
        }; 6];
        let mut i = 0;
        while i < 6 {
            let (leg, start) = starts[i];
            swing[leg as usize] = SwingWindow {
                start,
                length: (steps - push) as u16,
            };
            i += 1;
        }
        Gait::new_unchecked(GaitTable {
            steps,
            transition_time: tran,
            swing: PerLeg(swing),
            statically_stable: true,
            allow_together: together,
        })
    }
}

impl fmt::Display for GaitKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Error of parsing a [`GaitKind`] name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown gait: expected one of ripple, ripple-smooth, amble, amble-smooth, tripod, wave")]
pub struct ParseGaitError;

/// Parses a gait's one spelling, its [`GaitKind::name`] (the serde spelling of scenario files
/// and Python): `ripple-smooth`, not `ripple_smooth` or `Ripple-Smooth`.
impl FromStr for GaitKind {
    type Err = ParseGaitError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        GaitKind::ALL
            .into_iter()
            .find(|g| g.name() == s)
            .ok_or(ParseGaitError)
    }
}
