//! The controller's per-tick data: all state between ticks, preallocated.

use crate::command::{BodyPose, CommandState, Saturation, Twist};
use crate::gait::{GaitEngine, GaitMode, LegPhase};
use crate::kinematics::IkError;
use crate::leg::{JointAngles, LegId, PerLeg};
use crate::locomotion::Locomotion;
use crate::platform::JointTargets;

/// Everything that changes from tick to tick (the *Data* of the Model/Data split). Built by
/// [`super::Controller::init`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControllerData {
    pub(super) time: f64,
    pub(super) command: CommandState,
    pub(super) gait: GaitEngine,
    pub(super) chain: Locomotion,
    pub(super) joints: PerLeg<JointAngles>,
    pub(super) ik_errors: PerLeg<Option<IkError>>,
    pub(super) targets: JointTargets,
}

impl ControllerData {
    /// Controller time: the sum of the accepted time steps (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The executed (saturated, rate-limited) twist.
    pub fn twist(&self) -> &Twist {
        &self.command.twist
    }

    /// The executed body pose.
    pub fn body_pose(&self) -> &BodyPose {
        &self.command.pose
    }

    /// Which command parts the last tick saturated.
    pub fn saturation(&self) -> &Saturation {
        &self.command.saturation
    }

    /// The gait engine (active gait, phase, mode).
    pub fn gait(&self) -> &GaitEngine {
        &self.gait
    }

    /// The gait mode.
    pub fn gait_mode(&self) -> GaitMode {
        self.gait.mode()
    }

    /// The role of `leg`: stance, or swing with its progress and lifting/lowering part.
    pub fn leg_phase(&self, leg: LegId) -> LegPhase {
        self.gait.leg(leg)
    }

    /// The transform chain: T_tr, T_gb, body- and world-frame endpoints.
    pub fn locomotion(&self) -> &Locomotion {
        &self.chain
    }

    /// Mutable access to the chain, for closed-loop corrections of the endpoints between
    /// ticks (Algorithm 1).
    pub fn locomotion_mut(&mut self) -> &mut Locomotion {
        &mut self.chain
    }

    /// The last valid joint angles of each leg (rad).
    pub fn joints(&self) -> &PerLeg<JointAngles> {
        &self.joints
    }

    /// The IK failure of `leg` in the last tick, if any: its targets were then kept from the
    /// last tick in which it succeeded.
    pub fn ik_error(&self, leg: LegId) -> Option<IkError> {
        self.ik_errors[leg]
    }

    /// True if any leg's IK failed in the last tick.
    pub fn any_ik_error(&self) -> bool {
        self.ik_errors.0.iter().any(Option::is_some)
    }

    /// The joint targets of the last tick.
    pub fn targets(&self) -> &JointTargets {
        &self.targets
    }
}
