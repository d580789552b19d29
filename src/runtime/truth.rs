//! What a platform can tell about the robot beyond the controller's feedback: ground truth
//! in the simulator, nothing on hardware.

use hexapod_core::{Isometry3, Vector3};
use hexapod_dxl::DxlPlatform;
use hexapod_sim::SimPlatform;

/// The true state of the robot (world frame), for metrics and logs only.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Truth {
    /// Pose of `base_link`.
    pub body: Isometry3<f64>,
    /// Foot positions (m).
    pub feet: [Vector3<f64>; 6],
    /// Whether each foot touches the ground or an obstacle (a contact point within 1 mm,
    /// `hexapod_sim` `FootState::in_contact`).
    pub contact: [bool; 6],
    /// The normal force the ground or an obstacle exerts on each foot (N): 0 for a foot
    /// that only comes within the contact distance.
    pub normal_force: [f64; 6],
    /// The total contact force the ground and obstacles exert on each foot, normal plus
    /// friction (N, world): mostly sideways for a foot against an obstacle's side.
    pub foot_force: [Vector3<f64>; 6],
    /// Whether a link of each leg (its coxa, femur or tibia capsule, not the foot) touches
    /// the ground or an obstacle (`hexapod_sim` `World::link_forces`): a shin on an
    /// obstacle's edge loads the leg while its foot is free.
    pub link_contact: [bool; 6],
    /// The total contact force the ground and obstacles exert on each leg's links (coxa,
    /// femur and tibia capsules; N, world; `hexapod_sim` `World::link_forces`): upwards for
    /// a thigh or shin resting on an edge, sideways for one against an obstacle's side.
    pub link_force: [Vector3<f64>; 6],
    /// Whether the body itself touches the ground or an obstacle.
    pub body_contact: bool,
    /// Torque each servo applies (N·m), leg-major.
    pub motor_torque: [f64; 18],
    /// Joint angles (rad, leg-major) now: the feedback a tick consumed is a tick older.
    pub joints: [f64; 18],
}

/// A platform that may know the truth, and may ask the run to stop.
pub trait Observe {
    /// The true state, if the platform knows it (the simulator does, hardware does not).
    fn truth(&self) -> Option<Truth>;

    /// Why the run must stop now, if it must (a servo alarm, a lost servo). The run loop asks
    /// after every read and ends cleanly, reporting the reason in
    /// [`RunOutcome::fault`](super::RunOutcome::fault). The simulator never asks.
    fn fault(&self) -> Option<String> {
        None
    }

    /// Something the last [`Platform::write`](hexapod_core::Platform::write) did that the
    /// log should record (targets clamped into the joint limits), if any. The run loop logs
    /// it as a warning (MCAP `/log`) after every write.
    fn warning(&self) -> Option<String> {
        None
    }
}

impl Truth {
    /// The simulated world's state now: body pose, feet, contacts, motor torques.
    pub fn of_sim(sim: &SimPlatform) -> Truth {
        let w = sim.world();
        let feet = w.feet();
        let links = w.link_forces();
        Truth {
            body: w.body_pose().isometry,
            feet: feet.0.map(|f| f.position),
            contact: feet.0.map(|f| f.in_contact),
            normal_force: feet.0.map(|f| f.normal_force),
            foot_force: feet.0.map(|f| f.force),
            link_contact: links.0.map(|(_, touching)| touching),
            link_force: links.0.map(|(force, _)| force),
            body_contact: w.body_in_contact(),
            motor_torque: sim.motor_torques(),
            joints: w.joint_positions(),
        }
    }
}

/// The simulator always knows its truth ([`Truth::of_sim`]).
impl Observe for SimPlatform {
    fn truth(&self) -> Option<Truth> {
        Some(Truth::of_sim(self))
    }
}

/// Hardware knows no truth. It asks to stop when the platform's fault policy says so
/// ([`hexapod_dxl::fault`]: a servo alarm, or a servo lost for several reads in a row).
impl Observe for DxlPlatform {
    fn truth(&self) -> Option<Truth> {
        None
    }

    fn fault(&self) -> Option<String> {
        let faults = self.servo_faults();
        (!faults.is_empty()).then(|| {
            let reasons: Vec<String> = faults.iter().map(ToString::to_string).collect();
            reasons.join("; ")
        })
    }
}
