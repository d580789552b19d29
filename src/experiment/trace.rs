//! The time series of one run that the figures and the tilt RMS need.

use super::detection::{DetectionSample, WINDOW_START};
use crate::runtime::TickView;
use hexapod_core::gait::LegPhase;
use hexapod_core::touchdown::FootContact;
use hexapod_core::{LegId, Vector3};

/// Per-tick series of one run (ticks with ground truth only).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RunTrace {
    /// Run time at the end of the tick (s).
    pub time: Vec<f64>,
    /// True body x (m, world).
    pub body_x: Vec<f64>,
    /// True body roll (rad).
    pub roll: Vec<f64>,
    /// True body pitch (rad).
    pub pitch: Vec<f64>,
    /// True tilt of the body z axis from vertical (rad).
    pub tilt: Vec<f64>,
    /// Measured femur angle φ of each leg (rad), leg order LF..RR.
    pub femur: Vec<[f64; 6]>,
    /// The dynamic model's (53) torques of the right-front leg's coxa, femur, tibia (N·m)
    /// for the state measured at the start of the tick, if the controller computed them.
    pub rf_model_torque: Vec<Option<[f64; 3]>>,
    /// The compliant stance-force model's torques of the same joints and state
    /// (`hexapod_core::ControllerData::compliant_torques`), if computed.
    pub rf_compliant_torque: Vec<Option<[f64; 3]>>,
    /// The servo-deflection model's torques of the same joints and state
    /// (`hexapod_core::ControllerData::deflection_torques`), if computed.
    pub rf_deflection_torque: Vec<Option<[f64; 3]>>,
    /// The simulated servo torques of the same joints at the same instant (N·m, platform
    /// truth), if known.
    pub rf_sim_torque: Vec<Option<[f64; 3]>>,
    /// Touchdown detection per leg (ticks after the first, whose measurement's truth is
    /// known), for [`super::DetectionScore`].
    pub detection: Vec<[DetectionSample; 6]>,
}

impl RunTrace {
    /// RMS of the tilt over the run (rad); 0 for an empty trace.
    pub fn tilt_rms(&self) -> f64 {
        if self.tilt.is_empty() {
            return 0.0;
        }
        (self.tilt.iter().map(|t| t * t).sum::<f64>() / self.tilt.len() as f64).sqrt()
    }

    /// Touchdown detection over the run, every leg ([`super::DetectionScore`]), against the
    /// foot truth ([`DetectionSample::contact`]).
    pub fn detection_score(&self) -> super::DetectionScore {
        self.score(|s| s)
    }

    /// Touchdown detection over the run against the support truth
    /// ([`DetectionSample::support`]): whether the environment carries the leg, by its foot
    /// or a link.
    pub fn support_score(&self) -> super::DetectionScore {
        self.score(|s| DetectionSample {
            contact: s.support,
            sideways: false,
            ..s
        })
    }

    /// The closed loop's holds (`FootContact::Held`, the decisions the motion follows) or
    /// the landing as the prediction, against the foot truth: the score of the contact
    /// estimate before it was told from the hold.
    pub fn hold_score(&self) -> super::DetectionScore {
        self.score(|s| DetectionSample {
            declared: s.held || s.landed,
            sensed: s.held,
            ..s
        })
    }

    /// The score of every leg's samples, each seen through `truth`.
    fn score(&self, truth: impl Fn(DetectionSample) -> DetectionSample) -> super::DetectionScore {
        let mut score = super::DetectionScore::default();
        for k in 0..6 {
            let leg: Vec<DetectionSample> = self.detection.iter().map(|s| truth(s[k])).collect();
            score.add_leg(&leg);
        }
        score
    }
}

/// Builds a [`RunTrace`] from the run loop's tick views.
#[derive(Debug, Default)]
pub struct TraceRecorder {
    trace: RunTrace,
    /// The simulated RF torques after the previous tick: the state the next tick measures.
    last_torque: Option<[f64; 3]>,
    /// The contacts after the previous tick, likewise.
    last_contact: Option<Contacts>,
    /// Which legs swung after the previous tick.
    last_swing: [bool; 6],
}

fn rf(v: &[f64; 18]) -> [f64; 3] {
    let i = 3 * LegId::RF.index();
    [v[i], v[i + 1], v[i + 2]]
}

impl TraceRecorder {
    /// Appends one tick.
    pub fn push(&mut self, v: &TickView<'_>) {
        let Some(t) = v.truth else { return };
        let tr = &mut self.trace;
        let (roll, pitch, _) = t.body.rotation.euler_angles();
        let up = t.body.rotation * Vector3::z();
        tr.time.push(v.time);
        tr.body_x.push(t.body.translation.vector.x);
        tr.roll.push(roll);
        tr.pitch.push(pitch);
        tr.tilt.push(up.z.clamp(-1.0, 1.0).acos());
        tr.femur
            .push(std::array::from_fn(|leg| v.feedback.position[3 * leg + 1]));
        tr.rf_model_torque.push(model_torque_rf(v));
        tr.rf_compliant_torque
            .push(v.data.compliant_torques().map(|t| rf(&t.tau.into())));
        tr.rf_deflection_torque
            .push(v.data.deflection_torques().map(|t| rf(&t.tau.into())));
        tr.rf_sim_torque.push(self.last_torque);
        self.last_torque = Some(rf(&t.motor_torque));
        if let Some(contacts) = &self.last_contact {
            tr.detection.push(detection(v, contacts, &self.last_swing));
        }
        self.last_contact = Some(Contacts::of(t));
        self.last_swing = std::array::from_fn(|k| v.data.leg_phase(LegId::ALL[k]).is_swing());
    }

    /// The trace.
    pub fn finish(self) -> RunTrace {
        self.trace
    }
}

/// What the truth says of each leg's contacts at one instant, for [`DetectionSample`].
#[derive(Debug, Clone, Copy)]
struct Contacts {
    /// The ground carries the foot ([`loaded`]).
    foot: [bool; 6],
    /// A link of the leg touches the environment.
    link: [bool; 6],
    /// The contact force on the foot points more sideways than up.
    sideways: [bool; 6],
    /// The environment carries the leg ([`supported`]).
    support: [bool; 6],
}

impl Contacts {
    fn of(t: &crate::runtime::Truth) -> Contacts {
        Contacts {
            foot: std::array::from_fn(|k| loaded(t, k)),
            link: t.link_contact,
            sideways: t.foot_force.map(|f| f.xy().norm() > f.z),
            support: std::array::from_fn(|k| supported(t, k)),
        }
    }
}

/// The tick's detection samples: `contacts` the truth at its measurement, `swung` which legs
/// swung after the previous tick.
fn detection(v: &TickView<'_>, contacts: &Contacts, swung: &[bool; 6]) -> [DetectionSample; 6] {
    std::array::from_fn(|k| {
        let leg = LegId::ALL[k];
        let state = v.data.closed_loop().map(|c| *c.leg(leg));
        let touching = state.is_some_and(|l| l.touching());
        let held = state.is_some_and(|l| l.contact == FootContact::Held);
        let (window, landed) = match v.data.leg_phase(leg) {
            LegPhase::Swing(s) => (s.progress() >= WINDOW_START, false),
            LegPhase::Stance => (swung[k], swung[k]),
        };
        DetectionSample {
            window,
            landed,
            declared: v.data.touching(leg),
            sensed: touching,
            held,
            contact: contacts.foot[k],
            link: contacts.link[k],
            sideways: contacts.foot[k] && contacts.sideways[k],
            support: contacts.support[k],
        }
    })
}

/// Whether the ground carries foot `k`: it is in contact and the contact pushes on it
/// ([`super::detection`]'s truth).
fn loaded(t: &crate::runtime::Truth, k: usize) -> bool {
    t.contact[k] && t.normal_force[k] > 0.0
}

/// Whether the environment carries leg `k` ([`super::detection`]'s support truth): its foot
/// is loaded ([`loaded`]) or a link touches, and the total contact force on foot and links
/// points more up than sideways (F_z > |F_h|: a surface more level than steep pushes on
/// it, for friction coefficients up to 1).
fn supported(t: &crate::runtime::Truth, k: usize) -> bool {
    let (foot, link) = (loaded(t, k), t.link_contact[k]);
    let mut f = Vector3::zeros();
    if foot {
        f += t.foot_force[k];
    }
    if link {
        f += t.link_force[k];
    }
    (foot || link) && f.z > f.xy().norm()
}

/// The model's RF torques of the tick.
fn model_torque_rf(v: &TickView<'_>) -> Option<[f64; 3]> {
    v.data.model_torques().map(|t| rf(&t.tau.into()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::runtime::Truth;
    use hexapod_core::Isometry3;

    fn truth(contact: bool, normal_force: f64) -> Truth {
        Truth {
            body: Isometry3::identity(),
            feet: [Vector3::zeros(); 6],
            contact: [contact; 6],
            normal_force: [normal_force; 6],
            foot_force: [Vector3::new(0.0, 0.0, normal_force); 6],
            link_contact: [false; 6],
            link_force: [Vector3::zeros(); 6],
            body_contact: false,
            motor_torque: [0.0; 18],
            joints: [0.0; 18],
        }
    }

    #[test]
    fn a_foot_is_touched_down_only_when_the_ground_pushes_on_it() {
        // Within the simulator's contact distance but unloaded: still in the air.
        assert!(!loaded(&truth(true, 0.0), 0));
        assert!(loaded(&truth(true, 0.3), 5));
        // No contact point, no contact (a force without one does not occur).
        assert!(!loaded(&truth(false, 0.3), 2));
    }

    #[test]
    fn a_foot_pushed_more_sideways_than_up_is_against_a_side() {
        let mut t = truth(true, 2.0);
        t.foot_force[1] = Vector3::new(1.2, -1.7, 2.0); // |F_h| ≈ 2.08 N > F_z
        t.foot_force[2] = Vector3::new(1.2, 1.5, 2.0); // |F_h| ≈ 1.92 N < F_z
        let c = Contacts::of(&t);
        assert_eq!(c.sideways, [false, true, false, false, false, false]);
        assert_eq!(c.foot, [true; 6]);
    }

    #[test]
    fn the_support_score_reads_the_support_truth() {
        // One leg's window of 3 ticks, declared from the second: its foot touches from the
        // second (foot truth: all right), but its shin carried it from the first.
        let sample = |k: usize| DetectionSample {
            window: true,
            landed: k == 2,
            declared: k >= 1,
            sensed: k == 1,
            contact: k >= 1,
            support: true,
            ..DetectionSample::default()
        };
        let mut trace = RunTrace::default();
        for k in 0..3 {
            let mut tick = [DetectionSample::default(); 6];
            tick[0] = sample(k);
            trace.detection.push(tick);
        }
        let (foot, support) = (trace.detection_score(), trace.support_score());
        assert_eq!(
            (foot.samples, foot.missed_contact, foot.accuracy()),
            (3, 0, 1.0)
        );
        assert_eq!((support.samples, support.missed_contact), (3, 1));
        assert_eq!((support.missed_onset, support.mean_latency()), (1, 1.0));
    }

    #[test]
    fn the_hold_score_reads_the_holds() {
        // One leg's window of 3 ticks, its foot touching from the second: the estimate says
        // so from the second (a strike), the hold only from the third, the landing.
        let sample = |k: usize| DetectionSample {
            window: true,
            landed: k == 2,
            declared: k >= 1,
            sensed: k == 1,
            held: false,
            contact: k >= 1,
            ..DetectionSample::default()
        };
        let mut trace = RunTrace::default();
        for k in 0..3 {
            let mut tick = [DetectionSample::default(); 6];
            tick[3] = sample(k);
            trace.detection.push(tick);
        }
        let (estimate, hold) = (trace.detection_score(), trace.hold_score());
        assert_eq!((estimate.missed_contact, estimate.mean_latency()), (0, 0.0));
        assert_eq!(
            (hold.samples, hold.missed_contact, hold.missed_onset),
            (3, 1, 1)
        );
        assert_eq!((hold.mean_latency(), hold.missed_events), (1.0, 1));
    }

    #[test]
    fn a_leg_is_supported_when_foot_and_links_are_pushed_more_up_than_sideways() {
        let mut t = truth(true, 2.0);
        // 1: the foot against a side; 2: a shin on an edge, the foot free; 3: a shin
        // against a side, the foot free; 4: a carried foot, its shin pushed sideways harder.
        t.foot_force[1] = Vector3::new(2.5, 0.0, 2.0);
        for k in 2..4 {
            t.contact[k] = false;
            t.normal_force[k] = 0.0;
            t.foot_force[k] = Vector3::zeros();
            t.link_contact[k] = true;
        }
        t.link_force[2] = Vector3::new(-1.0, 0.5, 3.0);
        t.link_force[3] = Vector3::new(3.0, 0.0, 1.0);
        t.link_contact[4] = true;
        t.link_force[4] = Vector3::new(0.0, 4.0, 0.5);
        // 5: a link force without a link contact is not counted (it does not occur).
        t.contact[5] = false;
        t.normal_force[5] = 0.0;
        t.foot_force[5] = Vector3::zeros();
        t.link_force[5] = Vector3::new(0.0, 0.0, 3.0);
        let c = Contacts::of(&t);
        assert_eq!(c.support, [true, false, true, false, false, false]);
        assert_eq!(c.foot, [true, true, false, false, true, false]);
    }
}
