//! Gaits as step tables (the shape of NUKE's `gaits.h`, vanadiumlabs/pypose) and their
//! validation.
//!
//! A cycle has `steps` steps of `transition_time` seconds. Each leg swings during one
//! contiguous, possibly wrapping, window of steps and pushes during the rest. The engine runs
//! the table in continuous time ([`super::GaitEngine`]): the steps fix *when* legs lift and
//! land, not how often the controller ticks.

use super::GaitError;
use crate::leg::{LegId, PerLeg};

/// The largest number of steps per cycle a table may have.
pub const MAX_STEPS: usize = 1024;

/// The steps during which one leg swings: `start`, `start + 1`, ..., `start + length − 1`,
/// modulo the steps of the cycle (NUKE's `gaitLegNo` is `start`; `length` is steps in cycle
/// minus push steps).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SwingWindow {
    /// First swing step (0-based).
    pub start: u16,
    /// Number of swing steps.
    pub length: u16,
}

/// A set of unordered leg pairs (the adjacent pairs a gait lets swing together).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LegPairs(u64);

impl LegPairs {
    /// The empty set.
    pub const EMPTY: LegPairs = LegPairs(0);

    /// This set with the pair {a, b} added.
    #[must_use]
    pub const fn with(self, a: LegId, b: LegId) -> LegPairs {
        let bits =
            (1u64 << (a as usize * 6 + b as usize)) | (1u64 << (b as usize * 6 + a as usize));
        LegPairs(self.0 | bits)
    }

    /// True if {a, b} is in the set.
    pub const fn contains(self, a: LegId, b: LegId) -> bool {
        self.0 & (1u64 << (a as usize * 6 + b as usize)) != 0
    }

    /// The pairs (a, b) with a < b in leg order.
    pub fn iter(self) -> impl Iterator<Item = (LegId, LegId)> {
        LegId::ALL.into_iter().flat_map(move |a| {
            LegId::ALL
                .into_iter()
                .filter(move |&b| a <= b && self.contains(a, b))
                .map(move |b| (a, b))
        })
    }
}

/// An unvalidated gait table. [`Gait::new`] checks it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GaitTable {
    /// Steps per cycle (NUKE `stepsInCycle`).
    pub steps: usize,
    /// Duration of one step (s) (NUKE `tranTime`, there in ms).
    pub transition_time: f64,
    /// The swing window of each leg.
    pub swing: PerLeg<SwingWindow>,
    /// Whether the gait claims static stability: then at least three feet, on both sides,
    /// must be down at every step.
    pub statically_stable: bool,
    /// Adjacent leg pairs ([`LegId::neighbours`]) allowed to swing at the same time.
    pub allow_together: LegPairs,
}

/// A validated gait: every leg swings exactly once per cycle, a statically stable gait keeps
/// at least three feet (on both sides) down, and adjacent legs swing together only where
/// the table allows it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gait {
    table: GaitTable,
}

impl Gait {
    /// Validates `table`.
    ///
    /// # Errors
    /// The first problem found, in the order: transition time, steps, each leg's window (leg
    /// order), `allow_together` entries, then step by step: feet down, sides, adjacent swings.
    pub fn new(table: GaitTable) -> Result<Gait, GaitError> {
        validate(&table)?;
        Ok(Gait { table })
    }

    /// A table known to be valid (the built-in gaits, checked by tests).
    pub(super) const fn new_unchecked(table: GaitTable) -> Gait {
        Gait { table }
    }

    /// The table.
    pub fn table(&self) -> &GaitTable {
        &self.table
    }

    /// Steps per cycle.
    pub fn steps(&self) -> usize {
        self.table.steps
    }

    /// Duration of one step (s).
    pub fn transition_time(&self) -> f64 {
        self.table.transition_time
    }

    /// The same table with each step lasting `transition_time` seconds (NUKE's `tranTime`,
    /// which its Commander speed control also changes): a longer step means a slower
    /// cadence, longer strides at the same body speed and slower swings, ones the servos
    /// follow more closely.
    ///
    /// # Errors
    /// [`GaitError::TransitionTime`] unless `transition_time` is finite and positive.
    pub fn with_transition_time(&self, transition_time: f64) -> Result<Gait, GaitError> {
        Gait::new(GaitTable {
            transition_time,
            ..self.table
        })
    }

    /// [`Gait::with_transition_time`] if `step_time` is given, else the gait itself: the
    /// optional `step_time` of commands and scenario files.
    ///
    /// # Errors
    /// [`GaitError::TransitionTime`] for a `step_time` that is not finite and positive.
    pub fn with_step_time(&self, step_time: Option<f64>) -> Result<Gait, GaitError> {
        step_time.map_or(Ok(*self), |t| self.with_transition_time(t))
    }

    /// Duration of one cycle: steps × transition time (s).
    pub fn cycle_time(&self) -> f64 {
        self.table.steps as f64 * self.table.transition_time
    }

    /// The swing window of `leg`.
    pub fn swing_window(&self, leg: LegId) -> SwingWindow {
        self.table.swing[leg]
    }

    /// How long `leg` swings each cycle (s).
    pub fn swing_time(&self, leg: LegId) -> f64 {
        f64::from(self.table.swing[leg].length) * self.table.transition_time
    }

    /// How long `leg` pushes each cycle (s): NUKE's push steps × transition time.
    pub fn push_time(&self, leg: LegId) -> f64 {
        self.cycle_time() - self.swing_time(leg)
    }

    /// The longest push of any leg (s).
    pub fn longest_push_time(&self) -> f64 {
        LegId::ALL
            .into_iter()
            .map(|l| self.push_time(l))
            .fold(0.0, f64::max)
    }

    /// Duty factor of `leg`: the fraction of the cycle its foot is down.
    pub fn duty_factor(&self, leg: LegId) -> f64 {
        1.0 - f64::from(self.table.swing[leg].length) / self.table.steps as f64
    }

    /// Phase offset of `leg`: the fraction of the cycle at which its swing starts, in [0, 1).
    pub fn phase_offset(&self, leg: LegId) -> f64 {
        f64::from(self.table.swing[leg].start) / self.table.steps as f64
    }

    /// True if `leg` swings during step `step` (taken modulo the cycle).
    pub fn swings_at_step(&self, leg: LegId, step: usize) -> bool {
        let n = self.table.steps;
        let w = self.table.swing[leg];
        (step % n + n - usize::from(w.start)) % n < usize::from(w.length)
    }

    /// Number of feet down during step `step`.
    pub fn feet_down_at_step(&self, step: usize) -> usize {
        LegId::ALL
            .into_iter()
            .filter(|&l| !self.swings_at_step(l, step))
            .count()
    }

    /// True if at the boundary before step `step` no leg is in the middle of its swing: legs
    /// either land or lift there. All feet are then down for an instant, so the engine may
    /// switch to another gait there.
    pub fn is_safe_boundary(&self, step: usize) -> bool {
        let n = self.table.steps;
        LegId::ALL.into_iter().all(|l| {
            let w = self.table.swing[l];
            let into = (step % n + n - usize::from(w.start)) % n;
            into == 0 || into >= usize::from(w.length)
        })
    }

    /// The first step boundary at which [`Gait::is_safe_boundary`] holds, if any.
    pub fn first_safe_boundary(&self) -> Option<usize> {
        (0..self.table.steps).find(|&k| self.is_safe_boundary(k))
    }

    /// The longest control time step (s) the engine accepts with this gait: half the
    /// shortest swing or push of any leg, so every swing and push spans at least two ticks
    /// and no lift-off or touchdown can be skipped.
    pub fn max_time_step(&self) -> f64 {
        0.5 * LegId::ALL
            .into_iter()
            .map(|l| self.swing_time(l).min(self.push_time(l)))
            .fold(f64::INFINITY, f64::min)
    }
}

fn validate(t: &GaitTable) -> Result<(), GaitError> {
    if !(t.transition_time.is_finite() && t.transition_time > 0.0) {
        return Err(GaitError::TransitionTime {
            value: t.transition_time,
        });
    }
    if !(2..=MAX_STEPS).contains(&t.steps) {
        return Err(GaitError::Steps {
            value: t.steps,
            max: MAX_STEPS,
        });
    }
    for (leg, w) in t.swing.iter() {
        if usize::from(w.start) >= t.steps {
            return Err(GaitError::SwingStart {
                leg,
                start: usize::from(w.start),
                steps: t.steps,
            });
        }
        if w.length == 0 {
            return Err(GaitError::NeverSwings { leg });
        }
        if usize::from(w.length) >= t.steps {
            return Err(GaitError::NeverPushes { leg });
        }
    }
    for (a, b) in t.allow_together.iter() {
        if !a.neighbours().contains(&Some(b)) {
            return Err(GaitError::NotAdjacent { a, b });
        }
    }
    let gait = Gait { table: *t };
    for step in 0..t.steps {
        let swinging = |l: LegId| gait.swings_at_step(l, step);
        if t.statically_stable {
            let down = gait.feet_down_at_step(step);
            if down < 3 {
                return Err(GaitError::TooFewFeetDown { step, down });
            }
            for (side, left) in [("left", true), ("right", false)] {
                if LegId::ALL
                    .into_iter()
                    .filter(|l| l.is_left() == left)
                    .all(swinging)
                {
                    return Err(GaitError::OneSided { step, side });
                }
            }
        }
        for a in LegId::ALL.into_iter().filter(|&l| swinging(l)) {
            for b in a.neighbours().into_iter().flatten() {
                if a < b && swinging(b) && !t.allow_together.contains(a, b) {
                    return Err(GaitError::AdjacentSwing { step, a, b });
                }
            }
        }
    }
    Ok(())
}
