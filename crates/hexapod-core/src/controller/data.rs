//! The controller's per-tick data: all state between ticks, preallocated.

use crate::command::{BodyPose, CommandState, Saturation, Twist};
use crate::dynamics::{Compliance, ConstrainedTorques, DynamicsData};
use crate::gait::{GaitEngine, GaitMode, LegPhase};
use crate::kinematics::IkError;
use crate::leg::{JointAngles, LegId, PerLeg};
use crate::locomotion::Locomotion;
use crate::platform::JointTargets;
use crate::terrain::{Displaced, Terrain};
use crate::terrain_fit::{FitReport, TerrainFit};
use crate::touchdown::ClosedLoopData;
use nalgebra::{Vector2, Vector3, Vector6};

/// Everything that changes from tick to tick (the *Data* of the Model/Data split). Built by
/// [`super::Controller::init`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControllerData {
    /// The fingerprint of the controller this data was made for ([`super::check`]).
    pub(super) made_for: u64,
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
    /// The stance set ip of the last estimate.
    pub(super) stance: PerLeg<bool>,
    /// Where each leg of `stance` is pinned (world, m; FK of its commanded angles placed by
    /// T_gb at its first stance tick); `None` off the ground.
    pub(super) pins: PerLeg<Option<Vector3<f64>>>,
    /// The compliant stance-force model's inputs of the last estimate: AX-12A stiffness, and
    /// the deflections of `pins` from the commanded feet.
    pub(super) compliance: Compliance,
    /// X_b of the previous tick, for the body rate.
    pub(super) body_prev: Vector6<f64>,
    /// How long the gait has stood still at touchdowns under a motion command, not yet made
    /// up by longer strides (s; the closed loop's catch-up).
    pub(super) behind: f64,

    /// The terrain fit with its warm start (eqs 19-34).
    pub(super) fit: TerrainFit,
    /// The last tick's fit.
    pub(super) fit_report: FitReport,
    /// Algorithm 1's state; `None` for the stock controller.
    pub(super) closed_loop: Option<ClosedLoopData>,
}

impl ControllerData {
    /// Controller time: the sum of the accepted time steps (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The commanded twist as saturated and rate-limited: what the body is asked to walk on
    /// average. The closed loop walks up to (1 + `catch_up`) times it while it makes up a
    /// wait ([`Self::time_behind`]).
    pub fn twist(&self) -> &Twist {
        &self.command.twist
    }

    /// How far the body is behind its command (s of commanded motion): the time the closed
    /// loop's gait stood still at touchdowns, not yet made up by longer strides
    /// ([`crate::touchdown::TouchdownConfig::catch_up`]); 0 for the stock controller.
    pub fn time_behind(&self) -> f64 {
        self.behind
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

    /// The controller's estimate that `leg`'s foot touches the environment: the closed
    /// loop's ([`crate::touchdown::LegTouchdown::touching`]) for a swinging or held leg, also
    /// in the tick the gait lands a held one (a foot still arriving at its hold point
    /// hangs); else the gait's stance (the stock controller senses nothing, and a leg the
    /// closed loop did not test lands open loop).
    pub fn touching(&self, leg: LegId) -> bool {
        let stance = !self.leg_phase(leg).is_swing();
        match self.closed_loop().map(|c| c.leg(leg)) {
            Some(l) if !stance || l.contact == crate::touchdown::FootContact::Held => l.touching(),
            _ => stance,
        }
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

    /// The dynamic model's workspace at the last tick's estimated state (τ_a, τ_b of
    /// (56)-(57), feet and Jacobians): any stance-force model can be evaluated on it.
    pub fn dynamics(&self) -> &DynamicsData {
        &self.dynamics
    }

    /// The stance set ip (49)-(50) of the last estimate: stance legs and held legs.
    pub fn stance_set(&self) -> &PerLeg<bool> {
        &self.stance
    }

    /// Where the legs of [`Self::stance_set`] are pinned (world, m, the controller's frame):
    /// FK (38)-(40) of the commanded angles placed by the body pose T_gb at each leg's first
    /// tick in the stance set, where its goal put the foot as it landed; `None` for legs off
    /// the ground. (FK of the measured angles at that tick was tried: the landing foot still
    /// lags its goal there, and the Fig. 12 torques got worse, tibia RMS error 0.083 against
    /// 0.072 N·m.)
    pub fn touchdown_points(&self) -> &PerLeg<Option<Vector3<f64>>> {
        &self.pins
    }

    /// The compliant stance-force model's inputs at the last estimate
    /// ([`crate::dynamics::Compliance`]): AX-12A stiffness at the factory slope and each
    /// stance leg's deflection, its pin ([`Self::touchdown_points`]) minus the foot its
    /// commanded angles (the goals the servos tracked) reach: how far the goals moved the
    /// feet against the ground since they landed.
    pub fn compliance(&self) -> &Compliance {
        &self.compliance
    }

    /// The torques of the compliant stance-force model
    /// ([`crate::dynamics::DynamicsData::compliant_torques`]) at the last estimated state for
    /// [`Self::stance_set`] and [`Self::compliance`], beside the paper's
    /// [`Self::model_torques`]. `None` when the feedback was invalid or the model failed.
    pub fn compliant_torques(&self) -> Option<ConstrainedTorques> {
        self.model_torques?;
        self.dynamics
            .compliant_torques(&self.stance, &self.compliance)
            .ok()
    }

    /// The torques of the servo-deflection model
    /// ([`crate::dynamics::DynamicsData::deflection_torques`]) at the last estimated state:
    /// each servo's torque law at the goal it tracked (the last commanded angles) and its
    /// measured angle and speed, with the forces it shows for [`Self::stance_set`]. `None`
    /// when the feedback was invalid or the model failed.
    pub fn deflection_torques(&self) -> Option<ConstrainedTorques> {
        self.model_torques?;
        self.dynamics
            .deflection_torques(&self.stance, &self.compliance)
            .ok()
    }

    /// The terrain fit of the last tick (eqs 19-34): Q_ter = `pose.q_ter()` at the gait
    /// frame T_tr of that tick on the believed ground ([`Self::believed_ground`]), with its
    /// iterations and status. A fit that did not converge left the last good pose in use.
    pub fn fit_report(&self) -> &FitReport {
        &self.fit_report
    }

    /// Algorithm 1's state (contact states, event counts, the sensed ground); `None` for
    /// the stock controller.
    pub fn closed_loop(&self) -> Option<&ClosedLoopData> {
        self.closed_loop.as_ref()
    }

    /// True if in the last tick the gait waited for a leg lowering below its planned
    /// touchdown (Algorithm 1, line 14); never with the stock controller.
    pub fn waiting(&self) -> bool {
        self.closed_loop
            .as_ref()
            .is_some_and(ClosedLoopData::waiting)
    }

    /// The ground the controller plans on: `terrain` as given, corrected by what the closed
    /// loop sensed ([`ClosedLoopData::believed_ground`]: moved by its ground shift and yaw,
    /// raised by its ground offset); `terrain` itself for the stock controller.
    pub fn believed_ground<'a, T: Terrain + ?Sized>(&self, terrain: &'a T) -> Displaced<'a, T> {
        match &self.closed_loop {
            Some(c) => c.believed_ground(terrain),
            None => Displaced {
                terrain,
                dz: 0.0,
                shift: Vector2::zeros(),
                yaw: 0.0,
            },
        }
    }

    /// The joint targets of the last tick.
    pub fn targets(&self) -> &JointTargets {
        &self.targets
    }
}
