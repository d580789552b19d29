//! What the closed loop knows about each foot, tick by tick (part of the controller's data).

use super::{ContactTrigger, Evidence};
use nalgebra::Point3;

/// The closed loop's view of one leg.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum FootContact {
    /// Foot down and pushing (or standing): the gait engine's stance.
    #[default]
    Stance,
    /// Swinging, before the tested part of the swing (or the leg's feedback is invalid:
    /// it then lands open loop, where planned).
    Swing,
    /// In the lowering part of the swing, testing every tick for contact (Algorithm 1,
    /// lines 5-8).
    Lowering,
    /// Contact sensed before the swing ended: the leg is stopped and its endpoint re-read
    /// by FK from the measured angles (lines 9-12); it waits there, fixed in the world,
    /// for the push.
    Held,
    /// The planned touchdown was reached without contact: the leg is being lowered in
    /// steps (line 14) and the gait waits.
    Searching {
        /// How far below the planned touchdown the endpoint now is (m).
        depth: f64,
        /// The depth of the current step (m): the endpoint ramps down to it, then waits for
        /// the leg to stop.
        target: f64,
    },
}

/// One leg's state in the closed loop.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LegTouchdown {
    /// Where the leg is in Algorithm 1.
    pub contact: FootContact,
    /// The last tick's evidence (zero when the leg is not tested).
    pub evidence: Evidence,
    /// Whether the last tick's evidence says that the lowering or searching foot touches
    /// before any hold: an upright load over [`super::TouchdownConfig::impact_threshold`]
    /// (the hold waits for the plain test: an edge strike slides off within a tick or two),
    /// or a horizontal one over [`super::TouchdownConfig::side_force`] (a foot pressed
    /// against an obstacle's side, which the hold must not take for ground).
    pub struck: bool,
    /// Whether the held foot is still measured more than
    /// [`super::TouchdownConfig::arrival_band`] above the point it is held at (its height
    /// less the stance legs' compliance sag): the load that stopped the leg rests elsewhere
    /// (a shin on an edge the foot hangs beside), or the foot is still coming down to the
    /// ground it was held on.
    pub arriving: bool,
    /// Where contact was sensed in this swing: FK (38)-(40) of the measured angles, in the
    /// world by the controller's body pose (m).
    pub contact_point: Option<Point3<f64>>,
    /// The evidence accumulator.
    pub(crate) trigger: ContactTrigger,
    /// The accumulator of evidence against contact while held.
    pub(crate) release: ContactTrigger,
    /// The threshold and fewest ticks of the test that declared the held contact: evidence
    /// against it as strong releases it.
    pub(crate) declared_by: (f64, u32),
    /// Time spent at the current search depth (s).
    pub(crate) dwell: f64,
    /// Whether a held contact was released in this swing (the next one is final).
    pub(crate) released: bool,
}

impl LegTouchdown {
    /// Algorithm 1's estimate that the foot touches the environment now: in stance, held
    /// and not [`Self::arriving`], or struck this tick ([`Self::struck`]). The motion follows
    /// [`Self::contact`]; this is the contact state a log or a state estimator reads.
    pub fn touching(&self) -> bool {
        match self.contact {
            FootContact::Stance => true,
            FootContact::Held => !self.arriving,
            _ => self.struck,
        }
    }
}

/// Event counts of the closed loop since the controller started.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct TouchdownCounts {
    /// Contacts sensed before the planned touchdown (the overstepping case of §IV).
    pub early: u32,
    /// Contacts sensed while lowering below the planned touchdown (the hanging case).
    pub late: u32,
    /// Contacts sensed at the planned touchdown, without lowering.
    pub on_time: u32,
    /// Lowering steps taken (Algorithm 1, line 14).
    pub steps: u32,
    /// Searches that reached `max_depth` without contact: the leg landed anyway.
    pub not_found: u32,
    /// Held feet released because their support vanished before the push (slid off).
    pub released: u32,
    /// Searches that stalled (the leg neither stopped nor sensed contact within the step
    /// timeout) and were taken as contact.
    pub stalled: u32,
}
