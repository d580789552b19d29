//! Touchdown detection scored as a classifier against the simulator's truth.
//!
//! **Samples.** One per leg per control tick while the leg is in the touchdown-decision
//! window: the lowering half of its swing (gait progress ≥ [`WINDOW_START`], where §IV says
//! both hanging and overstepping happen; the closed loop's searching and holding also happen
//! there, the gait waiting) and the tick it lands (enters stance).
//!
//! **Prediction.** Whether the controller treats the foot as grounded after the tick: its
//! contact estimate (`ControllerData::touching`). The closed loop's is the hold, except a
//! held foot measured above its hold point by more than `TouchdownConfig::arrival_band`
//! (also in the tick the gait lands it), and a lowering foot struck this tick by an upright
//! load over `TouchdownConfig::impact_threshold` or a horizontal one over
//! `TouchdownConfig::side_force`; the stock controller's is its landing (it senses nothing:
//! its touchdown is the schedule's). The holds themselves (`FootContact::Held`, what the motion
//! follows) are scored too (`RunTrace::hold_score`).
//!
//! **Truth.** Whether the ground carries the foot at the instant of the measurement the tick
//! decided on (the state after the previous tick's physics step): the simulator's foot
//! contact (`runtime::Truth::contact`) with a positive normal force
//! (`runtime::Truth::normal_force`). The contact flag alone is geometric: it is set as soon as
//! the foot sphere comes within 1 mm of a surface, before the surface pushes on it, so a foot
//! hovering that close (a lagging servo creeping onto its goal covers that millimetre in up to
//! a tick) would count as touched down although no sensor on the robot, load or position,
//! can tell it from a foot in the air. Touchdown is the ground starting to carry the foot.
//! A leg can also be carried by a link: a shin on an obstacle's edge while the foot hangs
//! beside it. The foot is then free (a declared contact is false), but the load a controller
//! senses is real, so those false contacts are counted apart.
//!
//! **Support truth.** Beside that foot truth, the same decisions are scored against whether
//! the environment carries the leg (`RunTrace::support_score`): its foot loaded or a link
//! touching, and the total contact force on foot and links pointing more up than sideways.
//! That is what a load sensor can tell; which link touched, and whether the face pushing is
//! level or steep, it cannot. The foot truth stays the primary score.
//!
//! Per tick: accuracy = (TP + TN) / samples, false-contact rate = FP / (FP + TN) (ticks
//! declared grounded while the foot is free, over the free ticks), missed-contact rate =
//! FN / (TP + FN). Per touchdown event (one window): the first tick of true contact and the
//! first tick declared grounded; the latency is their difference in ticks (negative: declared
//! before the foot touched). An event is *missed* when the foot touched in the window but
//! the controller only took it as grounded at the landing without sensing it (every stock
//! touchdown), and *false* when it was declared grounded while the foot had not touched.
//!
//! **Causes.** The wrong samples are also counted by cause, so that what a load sensor at
//! the control rate cannot see is told from what the controller gets wrong: false contacts
//! with a link touching, and missed contacts whose contact force pointed more sideways than
//! up (a foot against an obstacle's side: the simulator's contact has a positive normal
//! force, but it does not carry the foot), after a release, in a contact's first tick (the
//! measurement is then at most one control period into the contact, whose load may still
//! be building), or later.

use serde::Serialize;

/// Swing progress from which a leg is in the decision window: the lowering half.
pub const WINDOW_START: f64 = 0.5;

/// One leg's sample in one tick.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct DetectionSample {
    /// The leg is in the decision window this tick.
    pub window: bool,
    /// This tick the leg landed (entered stance): the window's last sample.
    pub landed: bool,
    /// The controller treats the foot as grounded after this tick: its contact estimate
    /// (`ControllerData::touching`; the stock controller's is its landing).
    pub declared: bool,
    /// The declaration came from sensing (the closed loop's estimate), not from the landing.
    pub sensed: bool,
    /// The closed loop holds the leg after this tick (`FootContact::Held`): the decision
    /// the motion follows, which waits for the plain test where the estimate may not.
    pub held: bool,
    /// The simulator's foot contact at the instant of the tick's measurement.
    pub contact: bool,
    /// A link of the leg (coxa, femur or tibia, not the foot) touched the environment at
    /// that instant.
    pub link: bool,
    /// The contact force on the foot pointed more sideways than up then (horizontal part
    /// larger than the vertical one): the foot pressed against an obstacle's side or edge.
    pub sideways: bool,
    /// The support truth at that instant: the environment carries the leg, by its foot or a
    /// link, the total contact force on them pointing more up than sideways.
    pub support: bool,
}

/// The classifier's score over runs: per-tick confusion counts and per-event latencies.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct DetectionScore {
    /// Window samples (leg-ticks).
    pub samples: u64,
    /// Declared grounded, in contact.
    pub true_contact: u64,
    /// Declared free, free.
    pub true_free: u64,
    /// Declared grounded, free (false contact).
    pub false_contact: u64,
    /// Declared free, in contact (missed contact).
    pub missed_contact: u64,
    /// False contacts while a link of the leg touched the environment: the foot was free
    /// but the leg was loaded, through its shin or thigh.
    pub false_contact_link: u64,
    /// Missed contacts whose contact force pointed more sideways than up
    /// ([`DetectionSample::sideways`]): a foot against an obstacle's side, whose load is not
    /// support.
    pub missed_sideways: u64,
    /// Other missed contacts in the first tick of a contact (the window's previous sample
    /// was free): the measurement shows a contact at most one control period old.
    pub missed_onset: u64,
    /// Other missed contacts after the controller had sensed the foot in this window and
    /// released it (its support gave way, or seemed to).
    pub missed_after_release: u64,
    /// Touchdown events (windows that ended in a landing).
    pub events: u64,
    /// Events in which the foot touched within the window.
    pub touched: u64,
    /// Events with a latency (touched and declared grounded).
    pub timed: u64,
    /// Sum of the latencies (ticks).
    pub latency_sum: i64,
    /// Largest latency (ticks).
    pub latency_max: i64,
    /// Events declared grounded before the foot touched, or without touching at all.
    pub false_events: u64,
    /// Events touched in the window but taken as grounded only at the landing, unsensed.
    pub missed_events: u64,
}

impl DetectionScore {
    /// Scores one leg's samples `samples` (in tick order) and adds them.
    pub fn add_leg(&mut self, samples: &[DetectionSample]) {
        let mut window: Vec<DetectionSample> = Vec::new();
        for s in samples {
            if !s.window {
                window.clear();
                continue;
            }
            self.samples += 1;
            match (s.declared, s.contact) {
                (true, true) => self.true_contact += 1,
                (false, false) => self.true_free += 1,
                (true, false) => {
                    self.false_contact += 1;
                    self.false_contact_link += u64::from(s.link);
                }
                (false, true) => {
                    self.missed_contact += 1;
                    if s.sideways {
                        self.missed_sideways += 1;
                    } else if window.iter().any(|w| w.sensed) {
                        self.missed_after_release += 1;
                    } else if window.last().is_none_or(|w| !w.contact) {
                        self.missed_onset += 1;
                    }
                }
            }
            window.push(*s);
            if s.landed {
                self.event(&window);
                window.clear();
            }
        }
    }

    /// Scores one window ending in a landing.
    fn event(&mut self, w: &[DetectionSample]) {
        self.events += 1;
        let touch = w.iter().position(|s| s.contact);
        let declare = w.iter().position(|s| s.declared);
        let sensed = w.iter().any(|s| s.sensed);
        if touch.is_some() {
            self.touched += 1;
            if !sensed {
                self.missed_events += 1;
            }
        }
        match (touch, declare) {
            (Some(t), Some(d)) => {
                let latency = d as i64 - t as i64;
                self.latency_sum += latency;
                self.latency_max = if self.timed == 0 {
                    latency
                } else {
                    self.latency_max.max(latency)
                };
                self.timed += 1;
                if latency < 0 {
                    self.false_events += 1;
                }
            }
            (None, Some(_)) => self.false_events += 1,
            _ => {}
        }
    }

    /// Adds another score.
    pub fn merge(&mut self, o: &DetectionScore) {
        if o.timed > 0 {
            self.latency_max = if self.timed == 0 {
                o.latency_max
            } else {
                self.latency_max.max(o.latency_max)
            };
        }
        self.samples += o.samples;
        self.true_contact += o.true_contact;
        self.true_free += o.true_free;
        self.false_contact += o.false_contact;
        self.missed_contact += o.missed_contact;
        self.false_contact_link += o.false_contact_link;
        self.missed_sideways += o.missed_sideways;
        self.missed_onset += o.missed_onset;
        self.missed_after_release += o.missed_after_release;
        self.events += o.events;
        self.touched += o.touched;
        self.timed += o.timed;
        self.latency_sum += o.latency_sum;
        self.false_events += o.false_events;
        self.missed_events += o.missed_events;
    }

    /// (TP + TN) / samples (0 without samples).
    pub fn accuracy(&self) -> f64 {
        ratio(self.true_contact + self.true_free, self.samples)
    }

    /// FP / (FP + TN): free ticks declared grounded.
    pub fn false_contact_rate(&self) -> f64 {
        ratio(self.false_contact, self.false_contact + self.true_free)
    }

    /// The share of the false contacts in which a link of the leg touched the environment
    /// (0 without false contacts).
    pub fn false_contact_link_share(&self) -> f64 {
        ratio(self.false_contact_link, self.false_contact)
    }

    /// FN / (TP + FN): contact ticks not (yet) declared.
    pub fn missed_contact_rate(&self) -> f64 {
        ratio(self.missed_contact, self.missed_contact + self.true_contact)
    }

    /// Missed contacts of none of the named causes (sideways, onset, after a release): a
    /// contact that had lasted a tick or more, never yet sensed in its window.
    pub fn missed_later(&self) -> u64 {
        self.missed_contact - self.missed_sideways - self.missed_onset - self.missed_after_release
    }

    /// Mean latency from true contact to declaration over the timed events (ticks).
    pub fn mean_latency(&self) -> f64 {
        if self.timed == 0 {
            0.0
        } else {
            self.latency_sum as f64 / self.timed as f64
        }
    }
}

fn ratio(a: u64, b: u64) -> f64 {
    if b == 0 { 0.0 } else { a as f64 / b as f64 }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A window of `n` ticks: contact from tick `touch` on, declared from `declare` on
    /// (sensed unless it is the landing), landing at the last tick; then one tick off.
    fn window(n: usize, touch: Option<usize>, declare: usize) -> Vec<DetectionSample> {
        let mut v: Vec<DetectionSample> = (0..n)
            .map(|k| DetectionSample {
                window: true,
                landed: k == n - 1,
                declared: k >= declare,
                sensed: k >= declare && declare < n - 1,
                held: k >= declare && declare < n - 1,
                contact: touch.is_some_and(|t| k >= t),
                link: false,
                sideways: false,
                support: touch.is_some_and(|t| k >= t),
            })
            .collect();
        v.push(DetectionSample::default());
        v
    }

    #[test]
    fn a_late_sensed_touchdown_counts_its_latency_and_missed_ticks() {
        let mut s = DetectionScore::default();
        // Touch at tick 3, declared at 5, land at 7: ticks 3, 4 missed, 0..3 free, 5..8 hit.
        s.add_leg(&window(8, Some(3), 5));
        assert_eq!(s.samples, 8);
        assert_eq!((s.true_free, s.missed_contact, s.true_contact), (3, 2, 3));
        assert_eq!(s.false_contact, 0);
        assert_eq!((s.events, s.touched, s.timed), (1, 1, 1));
        assert_eq!(s.mean_latency(), 2.0);
        assert_eq!(s.latency_max, 2);
        assert_eq!((s.missed_events, s.false_events), (0, 0));
        assert!((s.accuracy() - 6.0 / 8.0).abs() < 1e-12);
        assert!((s.missed_contact_rate() - 2.0 / 5.0).abs() < 1e-12);
        assert_eq!(s.false_contact_rate(), 0.0);
    }

    #[test]
    fn early_declarations_hanging_and_unsensed_landings() {
        let mut s = DetectionScore::default();
        // Declared at 2 but contact only at 4: two false-contact ticks, latency −2.
        let mut leg = window(6, Some(4), 2);
        // A hanging foot: the schedule lands it, it never touches (stock).
        leg.extend(window(5, None, 4));
        // An overstep the stock controller does not sense: contact at 1, landing at 4.
        leg.extend(window(5, Some(1), 4));
        s.add_leg(&leg);
        assert_eq!(s.events, 3);
        assert_eq!(s.touched, 2);
        assert_eq!(s.timed, 2);
        assert_eq!(s.latency_sum, -2 + 3);
        assert_eq!(s.latency_max, 3);
        assert_eq!(s.false_events, 2); // the early one and the hanging one
        assert_eq!(s.missed_events, 1); // the overstep, landed unsensed
        assert_eq!(s.false_contact, 2 + 1);
        assert_eq!(s.missed_contact, 3);
        assert!((s.false_contact_rate() - 3.0 / (3.0 + s.true_free as f64)).abs() < 1e-12);
    }

    #[test]
    fn false_contacts_through_a_link_are_counted_apart() {
        // Declared at 2, contact at 4: ticks 2 and 3 are false contacts, the shin touching
        // in tick 2; in tick 1 it touches too, but nothing is declared there.
        let mut leg = window(6, Some(4), 2);
        leg[1].link = true;
        leg[2].link = true;
        let mut s = DetectionScore::default();
        s.add_leg(&leg);
        assert_eq!((s.false_contact, s.false_contact_link), (2, 1));
        assert_eq!(s.false_contact_link_share(), 0.5);
        let mut m = s;
        m.merge(&s);
        assert_eq!((m.false_contact, m.false_contact_link), (4, 2));
        assert_eq!(DetectionScore::default().false_contact_link_share(), 0.0);
    }

    #[test]
    fn missed_contacts_are_split_by_cause() {
        // Touch at 1, declared at 4: tick 1 is the onset, 2 sideways, 3 a later tick.
        let mut leg = window(6, Some(1), 4);
        leg[2].sideways = true;
        // Touch at 1, sensed at 2, released at 3 (declared again at 5): 3 and 4 missed
        // after the release, though 3 is also sideways (sideways comes first).
        let mut released = window(7, Some(1), 2);
        released[3].declared = false;
        released[3].sensed = false;
        released[3].sideways = true;
        released[4].declared = false;
        released[4].sensed = false;
        leg.extend(released);
        let mut s = DetectionScore::default();
        s.add_leg(&leg);
        assert_eq!(s.missed_contact, 3 + 1 + 2);
        assert_eq!(
            (s.missed_sideways, s.missed_onset, s.missed_after_release),
            (2, 2, 1)
        );
        assert_eq!(s.missed_later(), 1);
        let mut m = s;
        m.merge(&s);
        assert_eq!(
            (m.missed_sideways, m.missed_onset, m.missed_after_release),
            (4, 4, 2)
        );
        assert_eq!(m.missed_later(), 2);
    }

    #[test]
    fn perfect_detection_and_merging() {
        let mut a = DetectionScore::default();
        a.add_leg(&window(6, Some(3), 3));
        assert_eq!(a.accuracy(), 1.0);
        assert_eq!(a.mean_latency(), 0.0);
        let mut b = DetectionScore::default();
        b.add_leg(&window(4, Some(1), 2));
        let mut m = a;
        m.merge(&b);
        assert_eq!(m.samples, 10);
        assert_eq!(m.events, 2);
        assert_eq!(m.latency_max, 1);
        assert!((m.mean_latency() - 0.5).abs() < 1e-12);
        // An unfinished window (run ended) counts its ticks but no event.
        let mut c = DetectionScore::default();
        c.add_leg(&window(4, Some(1), 2)[..2]);
        assert_eq!((c.samples, c.events), (2, 0));
    }
}
