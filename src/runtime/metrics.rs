//! Run metrics from the true state: distance, body tilt, height tracking, foot
//! slip, falls, hanging legs at push start, overstep events, real-time factor.

use super::Truth;
use hexapod_core::{ControllerData, LegId, Vector3};
use serde::Serialize;

/// Tilt beyond which the robot has fallen (rad): 30°.
pub const FALL_TILT: f64 = std::f64::consts::PI / 6.0;
/// Time without any contact (no foot and not the body on the ground or an obstacle) after
/// which the robot has fallen (s): nothing holds it, as when it walks off the supporting
/// ground. A walking gait always has feet down; a free fall of 0.25 s drops 0.31 m.
pub const FALL_AIRBORNE: f64 = 0.25;
/// A swing foot in contact while its commanded position is this far (m) below the true foot
/// is being pushed into the ground: an overstep. Both are taken relative to the body (the
/// command in the controller's body frame, the true foot in the true body frame) and the
/// depth along world vertical, so an error in the controller's estimate of where the body is
/// (odometry, its sensed-ground offset) does not count as pushing.
pub const OVERSTEP_DEPTH: f64 = 0.005;

/// The summary of a run. Angles in rad, lengths in m, times in s.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct MetricsReport {
    /// Simulated (or run) time (s).
    pub duration: f64,
    /// Planar distance the body travelled (m).
    pub distance: f64,
    /// Planar distance the command asked for (m): ∫|v_cmd| dt of the rate-limited command.
    pub commanded_distance: f64,
    /// distance / commanded_distance (1 is perfect; NaN-free: 0 if nothing was commanded).
    pub distance_ratio: f64,
    /// RMS body roll (rad).
    pub roll_rms: f64,
    /// Largest |roll| (rad).
    pub roll_max: f64,
    /// RMS body pitch (rad).
    pub pitch_rms: f64,
    /// Largest |pitch| (rad).
    pub pitch_max: f64,
    /// Largest tilt of the body z axis from vertical (rad).
    pub tilt_max: f64,
    /// RMS of true minus planned body height (m).
    pub height_error_rms: f64,
    /// Largest |true − planned body height| (m).
    pub height_error_max: f64,
    /// Horizontal sliding of stance feet in contact, summed over feet (m).
    pub foot_slip: f64,
    /// Fall events: tilt over 30°, body-ground contact, or no contact at all for
    /// [`FALL_AIRBORNE`] (left the supporting ground).
    pub falls: u32,
    /// Touchdowns after which the foot was not on the ground at the start of its push.
    pub hanging_legs: u32,
    /// Swings in which the foot was pushed into the ground (overstep).
    pub oversteps: u32,
    /// Touchdowns counted.
    pub touchdowns: u32,
    /// Ticks whose IK failed for some leg (targets held).
    pub ik_failures: u32,
    /// Terrain-fit solves that did not converge.
    pub fit_failures: u32,
    /// Simulated time over wall-clock time.
    pub real_time_factor: f64,
}

/// Accumulates [`MetricsReport`] tick by tick.
#[derive(Debug, Clone, Default)]
pub struct Metrics {
    report: MetricsReport,
    ticks: u64,
    roll_sq: f64,
    pitch_sq: f64,
    height_sq: f64,
    start: Option<Vector3<f64>>,
    last: Option<Truth>,
    was_swing: [bool; 6],
    pending_touchdown: [bool; 6],
    overstepping: [bool; 6],
    fallen: bool,
    airborne: f64,
}

impl Metrics {
    /// Adds one tick: the truth after it, the controller's data, the tick length (s).
    pub fn update(&mut self, truth: &Truth, data: &ControllerData, dt: f64) {
        self.update_body(truth, dt);
        let r = &mut self.report;
        let dz = truth.body.translation.vector.z - data.locomotion().t_gb().translation.vector.z;
        self.height_sq += dz * dz;
        r.height_error_max = r.height_error_max.max(dz.abs());
        let tw = data.twist();
        r.commanded_distance += tw.vx.hypot(tw.vy) * dt;
        if data.any_ik_error() {
            r.ik_failures += 1;
        }
        let mut stance = [false; 6];
        for leg in LegId::ALL {
            let i = leg.index();
            let swing = data.leg_phase(leg).is_swing();
            if self.pending_touchdown[i] {
                self.pending_touchdown[i] = false;
                if !truth.contact[i] {
                    r.hanging_legs += 1;
                }
            }
            if self.was_swing[i] && !swing {
                r.touchdowns += 1;
                // Judge one tick into the push, when the servos have had a tick to land it.
                self.pending_touchdown[i] = true;
            }
            if swing && !self.was_swing[i] {
                self.overstepping[i] = false;
            }
            if swing && truth.contact[i] {
                let commanded = data.locomotion().feet()[leg];
                let actual = truth
                    .body
                    .inverse_transform_point(&truth.feet[i].into())
                    .coords;
                let depth = (truth.body.rotation * (actual - commanded)).z;
                if depth > OVERSTEP_DEPTH && !self.overstepping[i] {
                    self.overstepping[i] = true;
                    r.oversteps += 1;
                }
            }
            stance[i] = !swing && !self.was_swing[i];
            self.was_swing[i] = swing;
        }
        for i in (0..6).filter(|&i| stance[i]) {
            self.add_slip(truth, i);
        }
        self.last = Some(*truth);
    }

    /// Adds one tick of the true state alone, for a world whose controller runs elsewhere
    /// (a client of the physics-backed servo bus): the body, distance and fall metrics; what
    /// needs the controller's plan (height error, commanded distance, touchdowns, oversteps,
    /// IK and fit failures) stays 0. Foot slip counts every foot in contact at both ends of
    /// the tick (a foot on the ground is in stance).
    pub fn update_world(&mut self, truth: &Truth, dt: f64) {
        self.update_body(truth, dt);
        for i in 0..6 {
            self.add_slip(truth, i);
        }
        self.last = Some(*truth);
    }

    /// The metrics of the body alone: duration, roll, pitch, tilt, distance, falls.
    fn update_body(&mut self, truth: &Truth, dt: f64) {
        self.ticks += 1;
        let r = &mut self.report;
        r.duration += dt;
        let (roll, pitch, _) = truth.body.rotation.euler_angles();
        self.roll_sq += roll * roll;
        self.pitch_sq += pitch * pitch;
        r.roll_max = r.roll_max.max(roll.abs());
        r.pitch_max = r.pitch_max.max(pitch.abs());
        let up = truth.body.rotation * Vector3::z();
        let tilt = up.z.clamp(-1.0, 1.0).acos();
        r.tilt_max = r.tilt_max.max(tilt);
        let p = truth.body.translation.vector;
        let start = *self.start.get_or_insert(p);
        r.distance = (p.x - start.x).hypot(p.y - start.y);
        let supported = truth.body_contact || truth.contact.iter().any(|c| *c);
        self.airborne = if supported { 0.0 } else { self.airborne + dt };
        let fallen = tilt > FALL_TILT || truth.body_contact || self.airborne >= FALL_AIRBORNE;
        if fallen && !self.fallen {
            r.falls += 1;
        }
        self.fallen = fallen;
    }

    /// Adds the horizontal sliding of foot `i` since the last tick if it touched the ground
    /// at both ends.
    fn add_slip(&mut self, truth: &Truth, i: usize) {
        if let Some(last) = &self.last
            && truth.contact[i]
            && last.contact[i]
        {
            let d = truth.feet[i] - last.feet[i];
            self.report.foot_slip += d.x.hypot(d.y);
        }
    }

    /// Counts a terrain-fit solve that did not converge.
    pub fn fit_failed(&mut self) {
        self.report.fit_failures += 1;
    }

    /// The report, with the real-time factor from the wall-clock time of the run (s).
    pub fn report(&self, wall_time: f64) -> MetricsReport {
        let mut r = self.report.clone();
        let n = self.ticks.max(1) as f64;
        r.roll_rms = (self.roll_sq / n).sqrt();
        r.pitch_rms = (self.pitch_sq / n).sqrt();
        r.height_error_rms = (self.height_sq / n).sqrt();
        r.distance_ratio = if r.commanded_distance > 0.0 {
            r.distance / r.commanded_distance
        } else {
            0.0
        };
        r.real_time_factor = if wall_time > 0.0 {
            r.duration / wall_time
        } else {
            0.0
        };
        r
    }
}

impl MetricsReport {
    /// The report as an aligned two-column text table (lengths in mm, angles in degrees).
    pub fn table(&self) -> String {
        let deg = f64::to_degrees;
        let mm = |m: f64| m * 1e3;
        let rows: Vec<(&str, String)> = vec![
            ("duration", format!("{:.2} s", self.duration)),
            ("distance travelled", format!("{:.1} mm", mm(self.distance))),
            (
                "distance commanded",
                format!("{:.1} mm", mm(self.commanded_distance)),
            ),
            (
                "travelled / commanded",
                format!("{:.3}", self.distance_ratio),
            ),
            (
                "roll RMS / max",
                format!("{:.2} / {:.2} deg", deg(self.roll_rms), deg(self.roll_max)),
            ),
            (
                "pitch RMS / max",
                format!(
                    "{:.2} / {:.2} deg",
                    deg(self.pitch_rms),
                    deg(self.pitch_max)
                ),
            ),
            ("tilt max", format!("{:.2} deg", deg(self.tilt_max))),
            (
                "body height error RMS / max",
                format!(
                    "{:.1} / {:.1} mm",
                    mm(self.height_error_rms),
                    mm(self.height_error_max)
                ),
            ),
            (
                "foot slip (all feet)",
                format!("{:.1} mm", mm(self.foot_slip)),
            ),
            ("falls", self.falls.to_string()),
            (
                "legs hanging at push start",
                format!("{} of {} touchdowns", self.hanging_legs, self.touchdowns),
            ),
            ("overstep events", self.oversteps.to_string()),
            ("IK failures (ticks)", self.ik_failures.to_string()),
            ("terrain-fit failures", self.fit_failures.to_string()),
            ("real-time factor", format!("{:.1}x", self.real_time_factor)),
        ];
        let width = rows.iter().map(|(k, _)| k.len()).max().unwrap_or(0);
        rows.iter()
            .map(|(k, v)| format!("{k:<width$}  {v}\n"))
            .collect()
    }
}
