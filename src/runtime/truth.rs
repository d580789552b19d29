//! What a platform can tell about the robot beyond the controller's feedback: ground truth
//! in the simulator, nothing on hardware.

use hexapod_core::{Isometry3, Vector3};
use hexapod_dxl::DxlPlatform;
use hexapod_dxl::config::joint_name;
use hexapod_dxl::platform::JointFault;
use hexapod_dxl::protocol1::ErrorBits;
use hexapod_sim::SimPlatform;

/// The true state of the robot (world frame), for metrics and logs only.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Truth {
    /// Pose of `base_link`.
    pub body: Isometry3<f64>,
    /// Foot positions (m).
    pub feet: [Vector3<f64>; 6],
    /// Whether each foot touches the ground or an obstacle.
    pub contact: [bool; 6],
    /// Whether the body itself touches the ground or an obstacle.
    pub body_contact: bool,
    /// Torque each servo applies (N·m), leg-major.
    pub motor_torque: [f64; 18],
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
}

impl Observe for SimPlatform {
    fn truth(&self) -> Option<Truth> {
        let w = self.world();
        let feet = w.feet();
        Some(Truth {
            body: w.body_pose().isometry,
            feet: feet.0.map(|f| f.position),
            contact: feet.0.map(|f| f.in_contact),
            body_contact: w.body_in_contact(),
            motor_torque: self.motor_torques(),
        })
    }
}

/// Hardware knows no truth. It asks to stop when a servo reports an alarm (overload,
/// overheating, input voltage, dynamixel-ax12a.md §8.4) or stops answering; the angle-limit
/// alarm is left out, since targets are clamped into the configured limits before sending.
impl Observe for DxlPlatform {
    fn truth(&self) -> Option<Truth> {
        None
    }

    fn fault(&self) -> Option<String> {
        let mut reasons = Vec::new();
        for (k, (alarms, fault)) in self.alarms().iter().zip(self.faults()).enumerate() {
            let serious = ErrorBits(alarms.0 & !ErrorBits::ANGLE_LIMIT).alarms();
            if !serious.is_empty() {
                let names: Vec<&str> = serious.names().collect();
                reasons.push(format!("{}: alarm {}", joint_name(k), names.join("+")));
            }
            if let Some(f) = fault {
                reasons.push(format!("{}: {}", joint_name(k), describe(f)));
            }
        }
        (!reasons.is_empty()).then(|| reasons.join("; "))
    }
}

fn describe(f: &JointFault) -> String {
    match f {
        JointFault::Timeout => "no reply (lost servo)".to_owned(),
        JointFault::Checksum => "corrupted replies (ID collision?)".to_owned(),
        JointFault::WrongId { received } => format!("reply from ID {received}"),
        JointFault::ReplyLength => "reply of the wrong length".to_owned(),
        JointFault::Refused(bits) => {
            let names: Vec<&str> = bits.names().collect();
            format!("refused the read ({})", names.join("+"))
        }
    }
}
