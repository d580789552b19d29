//! Algorithm 1 of the paper (§IV) as a type of its own: [`ClosedLoop`] holds the settings
//! (immutable), [`ClosedLoopData`] the state between ticks (the Model/Data split of the
//! controller). [`crate::Controller::tick`] runs it once per tick, after the model-torque
//! estimate and before the gait advances; the stock controller has neither.

use super::{
    Evidence, FootContact, Hypotheses, LegTouchdown, TouchdownConfig, TouchdownConfigError,
    TouchdownCounts, correspondence,
};
use crate::command::CommandLimits;
use crate::dynamics::{Compliance, ConstrainedTorques, DynamicsData, DynamicsError, StanceForces};
use crate::gait::{GaitEngine, LegPhase, Swing};
use crate::leg::{JointAngles, LegId, PerLeg};
use crate::locomotion::{FootMode, Locomotion};
use crate::math;
use crate::model::HexapodModel;
use crate::platform::{Feedback, JointTargets};
use crate::terrain::{Displaced, Terrain};
use nalgebra::{Matrix2, Matrix3, Point3, Vector2, Vector3};

/// Algorithm 1's settings: touchdown sensed from the servos' load (§IV). Immutable; its
/// state lives in [`ClosedLoopData`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClosedLoop {
    config: TouchdownConfig,
}

/// Algorithm 1's state between ticks: each leg's contact state, the event counts and the
/// ground the feet sensed (part of [`crate::ControllerData`] when the closed loop runs).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ClosedLoopData {
    legs: PerLeg<LegTouchdown>,
    counts: TouchdownCounts,
    waiting: bool,
    /// How long the gait has waited in the current wait (s; 0 when not waiting, infinite
    /// once a leg is lowered more than half a step below its planned touchdown in it).
    waited: f64,
    ground_offset: f64,
    ground_shift: Vector2<f64>,
    ground_yaw: f64,
}

/// The parts of the controller's tick that Algorithm 1 reads, and the transform chain whose
/// swing endpoints it overrides.
pub(crate) struct Tick<'a> {
    /// The robot.
    pub model: &'a HexapodModel,
    /// This tick's measurement.
    pub feedback: &'a Feedback,
    /// The time step (s).
    pub dt: f64,
    /// The gait engine before this tick's advance (which legs swing, and how far).
    pub gait: &'a GaitEngine,
    /// The transform chain of the last tick (T_gb, endpoints).
    pub chain: &'a mut Locomotion,
    /// The last commanded joint angles (rad).
    pub joints: &'a PerLeg<JointAngles>,
    /// The last joint targets.
    pub targets: &'a JointTargets,
    /// The dynamic model's workspace at the estimated state (τ_a, τ_b of (56)-(57)).
    pub dynamics: &'a DynamicsData,
    /// True if the estimate produced the model torques (53) this tick.
    pub have_model: bool,
    /// The stance set the estimate used (ip of (49)-(50)).
    pub ip: &'a PerLeg<bool>,
}

impl ClosedLoop {
    /// The closed loop with `config`.
    ///
    /// # Errors
    /// [`TouchdownConfigError`] naming the setting out of range.
    pub fn new(config: TouchdownConfig) -> Result<Self, TouchdownConfigError> {
        config.validate()?;
        Ok(ClosedLoop { config })
    }

    /// The settings.
    pub fn config(&self) -> &TouchdownConfig {
        &self.config
    }

    /// The state at the start: every leg in stance, nothing sensed yet.
    pub fn init(&self) -> ClosedLoopData {
        ClosedLoopData::default()
    }

    /// One tick of Algorithm 1 on the believed terrain `terrain`: the touchdown logic of
    /// every swinging leg (lines 3-18), then the sensed ground is followed (step 6 of
    /// [`crate::touchdown`]) at the body's speed limits of `limits`. Returns true if a leg
    /// searches for the ground below its planned touchdown: the gait waits this tick.
    pub(crate) fn step<T: Terrain + ?Sized>(
        &self,
        data: &mut ClosedLoopData,
        tick: &mut Tick<'_>,
        terrain: &T,
        limits: &CommandLimits,
    ) -> bool {
        let believed = data.believed_ground(terrain);
        data.waiting = self.sense(data, tick, &believed);
        // The body walks on only through a wait at the planned touchdowns (the servo lag and
        // the decision), not through a search below them (deeper than the half step within
        // which a contact counts as on the believed ground): there the ground is not where
        // it was believed, and the body stops as in the paper.
        let tolerance = 0.5 * self.config.step;
        let below = data.legs.0.iter().any(
            |l| matches!(l.contact, FootContact::Searching { depth, .. } if depth > tolerance),
        );
        data.waited = match (data.waiting, below) {
            (false, _) => 0.0,
            (true, false) => data.waited + tick.dt,
            (true, true) => f64::INFINITY,
        };
        // Follow the sensed ground at the body's speed limit, first where it is (the
        // believed terrain's misplacement), then how high: the body keeps SP_z above the
        // ground the feet stand on, and swings plan their touchdowns on it.
        let max = limits.max_body_speed * tick.dt;
        let turn = limits.max_body_rate * tick.dt;
        if let Some((shift, yaw)) = ground_shift_step(data, tick, terrain, max, turn) {
            data.ground_shift += shift;
            data.ground_yaw += yaw;
        }
        let shifted = Displaced {
            dz: 0.0,
            ..data.believed_ground(terrain)
        };
        if let Some(target) = sensed_ground_offset(tick, &shifted) {
            data.ground_offset += (target - data.ground_offset).clamp(-max, max);
        }
        data.waiting
    }

    /// Algorithm 1, lines 3-18, for every swinging leg, before the gait advances. Returns
    /// true if a leg is searching for the ground below its planned touchdown: the gait must
    /// then wait (not advance) in this tick.
    fn sense<T: Terrain + ?Sized>(
        &self,
        data: &mut ClosedLoopData,
        tick: &mut Tick<'_>,
        terrain: &T,
    ) -> bool {
        let config = &self.config;
        let have_model = tick.have_model;
        let mut waiting = false;
        for leg in LegId::ALL {
            let swing = match tick.gait.leg(leg) {
                LegPhase::Stance => {
                    data.legs[leg] = Default::default();
                    continue;
                }
                LegPhase::Swing(s) => s,
            };
            let state = &mut data.legs[leg];
            state.struck = false;
            state.arriving = false;
            let held = state.contact == FootContact::Held;
            if !held
                && (!have_model
                    || !leg_valid(tick.feedback, leg)
                    || swing.progress() < config.start_progress)
            {
                state.contact = FootContact::Swing;
                state.evidence = Default::default();
                continue;
            }
            let i = 3 * leg.index();
            let Ok(touchdown) = hypothesis(tick, leg, config.stance_forces) else {
                if !held {
                    state.contact = FootContact::Swing;
                }
                continue;
            };
            let q = measured_angles(tick.feedback, leg);
            let hypotheses = Hypotheses {
                swing: tick.dynamics.tau_a().fixed_rows::<3>(i).into_owned(),
                contact: touchdown.tau.fixed_rows::<3>(i).into_owned(),
                support: touchdown.contact_forces[leg].z,
                jacobian: tick.model.leg_jacobian(leg, &q),
                up: tick
                    .chain
                    .t_gb()
                    .rotation
                    .inverse_transform_vector(&Vector3::z()),
            };
            let sensed = Vector3::from_column_slice(&tick.feedback.load[i..i + 3]);
            state.evidence = correspondence(&sensed, &hypotheses, config);
            if held {
                if let FootMode::Held(goal) = tick.chain.foot_mode(leg) {
                    let (_, sensed) = self.sensed_ground(terrain, tick, leg);
                    data.legs[leg].arriving = self.arriving(sensed, goal.z);
                }
                let state = &mut data.legs[leg];
                // A held foot that loses its support before the gait lands it (it slid off an
                // edge it was stopped on): the test that declared it, with the hypotheses
                // swapped, releases it, and it lowers again.
                let lost = Evidence {
                    llr: -state.evidence.llr,
                    ..state.evidence
                };
                // Once per swing: a foot that slid off an edge finds lower ground, and its
                // next contact is final. Two feet sharing the load could otherwise release
                // each other in turn, the gait waiting for one of them for ever.
                let (h, n) = state.declared_by;
                if have_model
                    && !state.released
                    && leg_valid(tick.feedback, leg)
                    && state.release.update_with(&lost, h, n)
                {
                    state.trigger.reset();
                    state.release.reset();
                    data.counts.released += 1;
                    state.released = true;
                    if ends_this_tick(&swing, tick.dt) {
                        // The swing is over: search from the planned touchdown at once, so
                        // the gait does not land the leg before it is found.
                        start_search(state, tick.chain, leg);
                        waiting = true;
                    } else {
                        state.contact = FootContact::Lowering;
                        tick.chain.set_foot_mode(leg, FootMode::Planned);
                    }
                }
                continue;
            }
            // Where contact is expected (at the planned touchdown, the foot measured near the
            // believed ground, on a slope too) the ground threshold's one tick may decide;
            // a searching foot seated on level believed ground, the seat threshold's.
            // Where the foot is then held is the hold's own rule (`on_belief`).
            let (at_planned, searching) = match state.contact {
                FootContact::Searching { depth, .. } => (depth == 0.0, true),
                _ => (false, false),
            };
            let ground = ((at_planned && config.ground_threshold.is_some())
                || (searching && config.seat_threshold.is_some()))
            .then(|| self.sensed_ground(terrain, tick, leg));
            let sensed = ground.and_then(|(_, g)| g);
            let plain = (config.threshold, config.min_ticks);
            let test = match (sensed, config.ground_threshold) {
                (Some(g), Some(h)) if at_planned && g.expected(config) => (h, 1),
                _ => plain,
            };
            let fired = state.trigger.update_with(&state.evidence, test.0, test.1);
            let seated = match (sensed, config.seat_threshold) {
                (Some(g), Some(t)) => g.seated(config) && state.evidence.llr >= t,
                _ => false,
            };
            // The estimate: a strike, upright; or a push sideways (an obstacle's side).
            let e = &state.evidence;
            state.struck = config
                .impact_threshold
                .is_some_and(|t| e.llr >= t && e.upright())
                || config.side_force.is_some_and(|f| e.tangential > f);
            if fired || seated {
                match state.contact {
                    FootContact::Searching { depth, .. } if depth > 0.0 => data.counts.late += 1,
                    FootContact::Searching { .. } => data.counts.on_time += 1,
                    _ => data.counts.early += 1,
                }
                let ground = ground.unwrap_or_else(|| self.sensed_ground(terrain, tick, leg));
                // A seated foot's one tick was mostly the prior: only the plain evidence
                // releases it.
                self.hold(data, tick, leg, ground, if fired { test } else { plain });
                continue;
            }
            // Not in contact (yet). Searching below the planned touchdown, or about to reach it?
            let (depth, target) = match state.contact {
                FootContact::Searching { depth, target } => (depth, target),
                _ if ends_this_tick(&swing, tick.dt) => {
                    start_search(state, tick.chain, leg);
                    waiting = true;
                    continue;
                }
                _ => {
                    state.contact = FootContact::Lowering;
                    continue;
                }
            };
            waiting = true;
            if depth < target {
                // Ramping down to the current step's depth.
                let depth = (depth + config.search_speed * tick.dt).min(target);
                state.contact = FootContact::Searching { depth, target };
                tick.chain.set_foot_mode(leg, FootMode::Lowered(depth));
                continue;
            }
            state.dwell += tick.dt;
            let dwell = state.dwell;
            let stopped = self.leg_stopped(tick, leg);
            if !stopped && dwell < config.step_timeout {
                continue;
            }
            if !stopped {
                data.counts.stalled += 1;
                let ground = self.sensed_ground(terrain, tick, leg);
                self.hold(data, tick, leg, ground, plain);
                waiting = false;
                continue;
            }
            let next = target + config.step;
            if next > config.max_depth + 1e-12 {
                data.counts.not_found += 1;
                let ground = self.sensed_ground(terrain, tick, leg);
                self.hold(data, tick, leg, ground, plain);
                waiting = false;
                continue;
            }
            let state = &mut data.legs[leg];
            state.contact = FootContact::Searching {
                depth,
                target: next,
            };
            state.dwell = 0.0;
            data.counts.steps += 1;
        }
        if let Some(leash) = config.leash {
            for leg in LegId::ALL {
                let lowering = matches!(
                    data.legs[leg].contact,
                    FootContact::Lowering | FootContact::Searching { .. }
                );
                if lowering && leg_valid(tick.feedback, leg) {
                    let foot = tick.model.leg_fk(leg, &measured_angles(tick.feedback, leg));
                    let z = (tick.chain.t_gb() * Point3::from(foot)).z;
                    tick.chain.set_foot_floor(leg, z - leash);
                }
            }
        }
        waiting
    }

    /// Algorithm 1, lines 9-11: stop `leg`, with `ground` its measured foot and the ground it
    /// shows ([`Self::sensed_ground`]) and `declared_by` the test (threshold, fewest ticks)
    /// that decided, which also releases it. Its endpoint is re-read by FK (38)-(40) of the
    /// measured angles, placed in the world by the body pose the measurement belongs to: that
    /// is where the foot touched the ground ([`crate::touchdown::LegTouchdown::contact_point`]).
    /// The foot is then held fixed in the world at that horizontal position. Its goal height:
    /// a loaded servo sits behind its goal by the compliance deflection, so a goal at the
    /// measured height would unload the leg, and since every touchdown re-bases a foot the
    /// body would sink by that deflection step after step. So the sensed ground height is the
    /// measured height lowered by the sag the stance legs show ([`stance_sag`]). If that is
    /// within half a lowering step (`step / 2`; where `terrain` slopes,
    /// [`TouchdownConfig::slope_snap`]; above level ground, [`TouchdownConfig::snap_above`])
    /// of the believed ground (the planned
    /// touchdown height at that point), the model was right and the foot is held on the
    /// believed ground, which re-anchors the belief to the plan at every such touchdown (as the
    /// stock controller does); otherwise it is held on the sensed ground. The test is on
    /// height, not on time: the servos lag their goals by up to ~30 mm at the end of a 0.2 s
    /// swing, so a foot stopped on a 30 mm block may be sensed after its planned touchdown
    /// time, and a searching foot is sensed a few ticks after it touched while its goal kept
    /// lowering (the sensed height, not that goal, is where the ground is).
    ///
    /// Why not a test on time, measured in the simulator (`hexapod experiment paper`, 10 seeds):
    /// a time-based rule holds such feet 30 mm low on the block and lets the belief run away by
    /// 90 mm (max tilt 4.48° against 2.19° with this rule); on the ramp with perfect terrain
    /// knowledge it leaves searching feet 1-3 mm below the ground and tilts the body 1.9°
    /// (against 1.0°).
    fn hold(
        &self,
        data: &mut ClosedLoopData,
        tick: &mut Tick<'_>,
        leg: LegId,
        (measured, sensed): (Point3<f64>, Option<SensedGround>),
        declared_by: (f64, u32),
    ) {
        let z = match sensed {
            Some(g) if g.on_belief(&self.config) => g.believed,
            Some(g) => g.height,
            None => tick.chain.foot_world(leg).z,
        };
        data.legs[leg].arriving = self.arriving(sensed, z);
        data.legs[leg].contact_point = Some(measured);
        data.legs[leg].declared_by = declared_by;
        let held = Point3::new(measured.x, measured.y, z);
        tick.chain.set_foot_mode(leg, FootMode::Held(held));
        data.legs[leg].contact = FootContact::Held;
    }

    /// Whether a held foot whose ground `sensed` shows is still above its hold point at
    /// height `hold` (m, world z) by more than [`TouchdownConfig::arrival_band`]
    /// ([`super::LegTouchdown::arriving`]); false without a sag estimate.
    fn arriving(&self, sensed: Option<SensedGround>, hold: f64) -> bool {
        sensed.is_some_and(|g| g.height > hold + self.config.arrival_band)
    }

    /// Where `leg`'s foot is (FK (38)-(40) of the measured angles, in the world by T_gb) and
    /// the ground height it shows if it is touching there: its height lowered by the stance
    /// legs' compliance sag, beside the believed ground `terrain` under it. `None` without a
    /// sag estimate.
    fn sensed_ground<T: Terrain + ?Sized>(
        &self,
        terrain: &T,
        tick: &Tick<'_>,
        leg: LegId,
    ) -> (Point3<f64>, Option<SensedGround>) {
        let foot = tick.model.leg_fk(leg, &measured_angles(tick.feedback, leg));
        let measured: Point3<f64> = tick.chain.t_gb() * Point3::from(foot);
        let sensed = stance_sag(tick).map(|sag| {
            let (believed, slope) = terrain.height_gradient(measured.x, measured.y);
            SensedGround {
                height: measured.z - sag,
                believed,
                slope: slope.norm(),
            }
        });
        (measured, sensed)
    }

    /// Algorithm 1, line 13 (`is_motors_stop`): all three joints of `leg` slower than
    /// `stop_speed` and within `stop_error` of their last targets.
    fn leg_stopped(&self, tick: &Tick<'_>, leg: LegId) -> bool {
        let i = 3 * leg.index();
        (i..i + 3).all(|k| {
            tick.feedback.velocity[k].abs() < self.config.stop_speed
                && (tick.feedback.position[k] - tick.targets.position[k]).abs()
                    < self.config.stop_error
        })
    }
}

impl ClosedLoopData {
    /// The state of `leg`: contact state and last evidence.
    pub fn leg(&self, leg: LegId) -> &LegTouchdown {
        &self.legs[leg]
    }

    /// The event counts since the start.
    pub fn counts(&self) -> &TouchdownCounts {
        &self.counts
    }

    /// True if in the last tick the gait waited for a leg lowering below its planned
    /// touchdown (Algorithm 1, line 14).
    pub fn waiting(&self) -> bool {
        self.waiting
    }

    /// True if in the last tick the gait waited ([`Self::waiting`]) but the body kept
    /// walking: no waiting leg has been lowered more than half a [`TouchdownConfig::step`]
    /// below its planned touchdown in this wait and the wait is not yet
    /// [`TouchdownConfig::wait_walk`] long.
    pub fn walking(&self, config: &TouchdownConfig) -> bool {
        self.waiting && self.waited <= config.wait_walk + 1e-9
    }

    /// Which legs the closed loop holds on the ground before the gait lands them: they
    /// carry the body with the stance legs (ip of (49)-(50)).
    pub fn held(&self) -> PerLeg<bool> {
        PerLeg::from_fn(|leg| self.legs[leg].contact == FootContact::Held)
    }

    /// The height offset of the sensed ground from the believed terrain that the closed loop
    /// plans with (m, world z): the body is kept SP_z above the believed terrain raised by
    /// it, and swing touchdowns are planned on it.
    pub fn ground_offset(&self) -> f64 {
        self.ground_offset
    }

    /// How far (m, world x, y) the closed loop has sensed the believed terrain to be
    /// misplaced, with [`Self::ground_yaw`]: it plans on the terrain looked up at
    /// R(ground_yaw) p + ground_shift (terrain-aided odometry, learnt where the terrain
    /// slopes; step 6 of [`crate::touchdown`]). Zero on flat terrain.
    pub fn ground_shift(&self) -> Vector2<f64> {
        self.ground_shift
    }

    /// The rotation (rad, about world z through the world origin) of the believed terrain's
    /// misplacement; see [`Self::ground_shift`].
    pub fn ground_yaw(&self) -> f64 {
        self.ground_yaw
    }

    /// The ground the closed loop plans on: `terrain` moved by [`Self::ground_yaw`] and
    /// [`Self::ground_shift`] and raised by [`Self::ground_offset`].
    pub fn believed_ground<'a, T: Terrain + ?Sized>(&self, terrain: &'a T) -> Displaced<'a, T> {
        Displaced {
            terrain,
            dz: self.ground_offset,
            shift: self.ground_shift,
            yaw: self.ground_yaw,
        }
    }
}

/// Algorithm 1, lines 5-7: the torques if `leg` touched down now, with the stance-force
/// model `forces`. The compliant model shares the load by the AX-12A springs alone: the
/// tested foot has just touched, so the stance feet's pins say nothing about the share it
/// will take (with them, a foot that touched a tick ago carries nothing yet). The deflection
/// model gives the leg what the other legs' servos, tracking the last goals, leave of
/// the body's load.
fn hypothesis(
    tick: &Tick<'_>,
    leg: LegId,
    forces: StanceForces,
) -> Result<ConstrainedTorques, DynamicsError> {
    match forces {
        StanceForces::Paper => tick.dynamics.touchdown(tick.ip, leg),
        StanceForces::Compliant => {
            let mut with = *tick.ip;
            with[leg] = true;
            tick.dynamics
                .compliant_torques(&with, &Compliance::default())
        }
        StanceForces::Deflection => {
            let servos = Compliance {
                commanded: Some(*tick.joints),
                ..Compliance::default()
            };
            tick.dynamics.deflection_touchdown(tick.ip, leg, &servos)
        }
    }
}

/// The ground a measured foot shows if it touches, beside the believed one (world z).
#[derive(Clone, Copy, Debug, PartialEq)]
struct SensedGround {
    /// The foot's measured height lowered by the stance legs' compliance sag (m).
    height: f64,
    /// The believed ground's height under the foot (m).
    believed: f64,
    /// The believed ground's gradient norm there (rise over run).
    slope: f64,
}

impl SensedGround {
    /// Whether the sensed ground is the believed one
    /// ([`TouchdownConfig::holds_on_belief`]).
    fn on_belief(&self, config: &TouchdownConfig) -> bool {
        config.holds_on_belief(self.height - self.believed, self.slope)
    }

    /// Whether contact was expected where the ground was sensed
    /// ([`TouchdownConfig::expects_contact`]).
    fn expected(&self, config: &TouchdownConfig) -> bool {
        config.expects_contact(self.height - self.believed)
    }

    /// Whether a searching foot is seated on the believed ground
    /// ([`TouchdownConfig::seated`]).
    fn seated(&self, config: &TouchdownConfig) -> bool {
        config.seated(self.height - self.believed, self.slope)
    }
}

/// True if `swing` ends within this tick of `dt` seconds: its planned touchdown is due.
fn ends_this_tick(swing: &Swing, dt: f64) -> bool {
    swing.remaining() <= dt + 1e-9
}

/// Algorithm 1, line 14, from the planned touchdown: `leg` (state `state`) searches at depth
/// 0, its endpoint at the planned touchdown, and the gait waits for it.
fn start_search(state: &mut LegTouchdown, chain: &mut Locomotion, leg: LegId) {
    state.contact = FootContact::Searching {
        depth: 0.0,
        target: 0.0,
    };
    state.dwell = 0.0;
    chain.set_foot_mode(leg, FootMode::Lowered(0.0));
}

/// True if all three joints of `leg` were read in this tick.
fn leg_valid(feedback: &Feedback, leg: LegId) -> bool {
    let i = 3 * leg.index();
    feedback.valid[i..i + 3].iter().all(|&v| v)
}

/// How far the feet of the loaded stance legs sit above their goals (m, world z, mean over
/// the stance legs with valid feedback): FK of the commanded minus FK of the measured
/// angles. `None` without such a leg.
fn stance_sag(tick: &Tick<'_>) -> Option<f64> {
    let r = tick.chain.t_gb().rotation;
    let mut sum = 0.0;
    let mut n = 0.0;
    for leg in LegId::ALL {
        if tick.gait.leg(leg).is_swing() || !leg_valid(tick.feedback, leg) {
            continue;
        }
        let goal = tick.model.leg_fk(leg, &tick.joints[leg]);
        let actual = tick.model.leg_fk(leg, &measured_angles(tick.feedback, leg));
        sum += (r * (actual - goal)).z;
        n += 1.0;
    }
    (n > 0.0).then(|| sum / n)
}

/// The world endpoints of the legs in stance (the gait's stance set): where the closed loop
/// put the feet that carry the body (m).
fn stance_feet<'a>(tick: &'a Tick<'_>) -> impl Iterator<Item = Point3<f64>> + 'a {
    LegId::ALL
        .into_iter()
        .filter(|&leg| !tick.gait.leg(leg).is_swing())
        .map(|leg| tick.chain.foot_world(leg))
}

/// The height offset of the ground under the stance feet from the believed terrain (m): the
/// median over the stance legs of (foot z − h(foot x, foot y)), world frame. With the stock
/// controller the stance feet stand where planned and it is 0; the closed loop puts them
/// where the ground was sensed. The median ignores one foot on an unmodelled obstacle and
/// follows an offset all the feet share (terrain mismodelling, a body that rode up).
/// `None` with no stance leg.
fn sensed_ground_offset<T: Terrain + ?Sized>(tick: &Tick<'_>, terrain: &T) -> Option<f64> {
    let mut offsets = [0.0; 6];
    let mut n = 0;
    for p in stance_feet(tick) {
        offsets[n] = p.z - terrain.height(p.x, p.y);
        n += 1;
    }
    let v = &mut offsets[..n];
    v.sort_unstable_by(f64::total_cmp);
    match n {
        0 => None,
        _ if n % 2 == 1 => Some(v[n / 2]),
        _ => Some(0.5 * (v[n / 2 - 1] + v[n / 2])),
    }
}

/// Prior weight of [`ground_shift_step`]'s normal equations for the shift (dimensionless,
/// as a sum of squared slopes): a misplacement is only learnt from feet on slopes of a few
/// degrees or more (three feet on a 10° ramp weigh 0.09). The yaw's prior is this times
/// the square of [`SHIFT_YAW_LEVER`].
const SHIFT_PRIOR: f64 = 0.02;

/// Lever (m) that scales the yaw's prior to the shift's: a yaw is weighed like the shift it
/// makes 0.5 m away, about three times a foot's distance from the stance feet's centroid,
/// so three feet cannot fit a yaw to their touchdown noise. Measured on the paper's ramp
/// (10 seeds, max tilt mean / worst): 0.15 m 0.94° / 1.25°, 0.3 m 0.81° / 1.17°,
/// 0.5 m 0.80° / 1.13°, 1 m 0.86° / 1.39°.
const SHIFT_YAW_LEVER: f64 = 0.5;

/// Residual scale of [`ground_shift_step`]'s Cauchy weights (m): a foot 10 mm off the
/// believed ground counts half, one 30 mm off (on an unmodelled block) a tenth.
const SHIFT_RESIDUAL_SCALE: f64 = 0.01;

/// One Gauss-Newton step for the planar misplacement of the believed terrain (shift in m,
/// world x, y, and yaw in rad; the [`crate::terrain::Displaced`] lookup of
/// [`ClosedLoopData::believed_ground`]): terrain-aided odometry from the feet. A drifting odometry (the
/// paper's "desync between expected and actual motion", §IV) or a misplaced map puts the
/// believed terrain's features (a ramp's start line) elsewhere than the feet find them;
/// the height offset alone cannot express that, and the feet then meet ground that is off
/// by a different amount under each of them, which tilts the body.
///
/// Residuals r_i = z_i − h(q_i) − ground_offset over the stance feet p_i, with
/// q_i = R(yaw) p_i + shift; Jacobian J_i = [g_i; g_iᵀ R′(yaw)(p_i − c)] with g_i the
/// terrain gradient at q_i and c the feet's centroid (the yaw is solved about c, where it
/// is decoupled from the shift). The step solves (Σ w_i J_i J_iᵀ + prior) δ = Σ w_i J_i r_i with Cauchy weights
/// w_i = 1 / (1 + (r_i / SHIFT_RESIDUAL_SCALE)²), is limited to `max_step` (m) at c and
/// `max_turn` (rad), and is returned as (Δshift, Δyaw) about the world origin. On flat
/// ground (g = 0) it is zero; on a uniform slope a shift along it and a height offset are
/// the same thing and the median offset takes it; where the slope changes under the feet
/// (a ramp's start line) the shift is observable, and the yaw from feet at different
/// distances along the slope. `None` with no stance leg.
fn ground_shift_step<T: Terrain + ?Sized>(
    data: &ClosedLoopData,
    tick: &Tick<'_>,
    terrain: &T,
    max_step: f64,
    max_turn: f64,
) -> Option<(Vector2<f64>, f64)> {
    let lookup = data.believed_ground(terrain);
    let (sn, cs) = math::sin_cos(data.ground_yaw);
    let r_prime = Matrix2::new(-sn, -cs, cs, -sn);
    let (mut c, mut n) = (Vector2::zeros(), 0.0);
    for p in stance_feet(tick) {
        c += p.xy().coords;
        n += 1.0;
    }
    if n == 0.0 {
        return None;
    }
    c /= n;
    let lever2 = SHIFT_YAW_LEVER * SHIFT_YAW_LEVER;
    let mut a = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, lever2)) * SHIFT_PRIOR;
    let mut b = Vector3::zeros();
    for p in stance_feet(tick) {
        let q = lookup.moved(p.x, p.y);
        let (h, g) = terrain.height_gradient(q.x, q.y);
        let r = p.z - h - data.ground_offset;
        let u = r / SHIFT_RESIDUAL_SCALE;
        let w = 1.0 / (1.0 + u * u);
        let j = Vector3::new(g.x, g.y, g.dot(&(r_prime * (p.xy().coords - c))));
        a += j * j.transpose() * w;
        b += j * (r * w);
    }
    // A is symmetric positive definite (the prior), so the inverse exists.
    let d = a.try_inverse().map_or_else(Vector3::zeros, |inv| inv * b);
    let mut at_c = Vector2::new(d.x, d.y);
    if at_c.norm() > max_step {
        at_c *= max_step / at_c.norm();
    }
    let turn = d.z.clamp(-max_turn, max_turn);
    Some((at_c - r_prime * c * turn, turn))
}

/// The measured angles of `leg` (rad).
fn measured_angles(feedback: &Feedback, leg: LegId) -> JointAngles {
    let i = 3 * leg.index();
    JointAngles::new(
        feedback.position[i],
        feedback.position[i + 1],
        feedback.position[i + 2],
    )
}
