//! The controller's per-tick data: all state between ticks, preallocated.

use crate::command::{BodyPose, CommandState, Saturation, Twist};
use crate::dynamics::{ConstrainedTorques, DynamicsData};
use crate::gait::{GaitEngine, GaitMode, LegPhase};
use crate::kinematics::IkError;
use crate::leg::{JointAngles, LegId, PerLeg};
use crate::locomotion::Locomotion;
use crate::platform::JointTargets;
use crate::terrain::{Displaced, Terrain};
use crate::touchdown::{LegTouchdown, TouchdownCounts};
use nalgebra::{Vector2, Vector6};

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
    /// The dynamic model's workspace for the estimated state (Algorithm 1, line 1).
    pub(super) dynamics: DynamicsData,
    /// (53) for the believed stance set, if the last tick's feedback allowed it.
    pub(super) model_torques: Option<ConstrainedTorques>,
    /// X_b of the previous tick, for the body rate.
    pub(super) body_prev: Vector6<f64>,

    /// The closed loop's per-leg state (stays at its default with the stock controller).
    pub(super) touchdown: PerLeg<LegTouchdown>,
    /// The closed loop's event counts.
    pub(super) counts: TouchdownCounts,
    /// True if the last tick's gait waited for a searching leg.
    pub(super) waiting: bool,
    /// The sensed ground height offset the closed loop plans with (m).
    pub(super) ground_offset: f64,
    /// The sensed planar misplacement of the believed terrain: shift (m) and yaw (rad).
    pub(super) ground_shift: Vector2<f64>,
    pub(super) ground_yaw: f64,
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

    /// The dynamic model's torques (53) at the last tick's estimated state (measured joints,
    /// the controller's body pose) for the stance set the controller believes in (stance legs
    /// and legs the closed loop holds on the ground): τ (N·m, leg-major) and the
    /// minimum-norm contact forces (N, world). Computed with the stock controller too;
    /// `None` when the feedback had an invalid joint or the stance set is degenerate (fewer
    /// than three legs, collinear feet).
    pub fn model_torques(&self) -> Option<&ConstrainedTorques> {
        self.model_torques.as_ref()
    }

    /// The closed loop's state of `leg` (Algorithm 1): contact state and last evidence.
    /// Always the default ([`crate::touchdown::FootContact::Stance`], no evidence) with the
    /// stock controller.
    pub fn touchdown(&self, leg: LegId) -> &LegTouchdown {
        &self.touchdown[leg]
    }

    /// The closed loop's event counts since the start.
    pub fn touchdown_counts(&self) -> &TouchdownCounts {
        &self.counts
    }

    /// True if in the last tick the gait waited for a leg lowering below its planned
    /// touchdown (Algorithm 1, line 14).
    pub fn waiting(&self) -> bool {
        self.waiting
    }

    /// The height offset of the sensed ground from the believed terrain that the closed loop
    /// plans with (m, world z): the body is kept SP_z above the believed terrain raised by
    /// it, and swing touchdowns are planned on it. Always 0 with the stock controller.
    pub fn ground_offset(&self) -> f64 {
        self.ground_offset
    }

    /// How far (m, world x, y) the closed loop has sensed the believed terrain to be
    /// misplaced, with [`Self::ground_yaw`]: it plans on the terrain looked up at
    /// R(ground_yaw) p + ground_shift (terrain-aided odometry, learnt where the terrain
    /// slopes; see `hexapod_core::touchdown`, step 6). Always zero with the stock controller
    /// and on flat terrain.
    pub fn ground_shift(&self) -> Vector2<f64> {
        self.ground_shift
    }

    /// The rotation (rad, about world z through the world origin) of the believed terrain's
    /// misplacement; see [`Self::ground_shift`].
    pub fn ground_yaw(&self) -> f64 {
        self.ground_yaw
    }

    /// The ground the closed loop plans on: `terrain` moved by [`Self::ground_yaw`] and
    /// [`Self::ground_shift`] and raised by [`Self::ground_offset`] (`terrain` itself for
    /// the stock controller).
    pub fn believed_ground<'a, T: Terrain + ?Sized>(&self, terrain: &'a T) -> Displaced<'a, T> {
        Displaced {
            terrain,
            dz: self.ground_offset,
            shift: self.ground_shift,
            yaw: self.ground_yaw,
        }
    }

    /// The joint targets of the last tick.
    pub fn targets(&self) -> &JointTargets {
        &self.targets
    }
}
