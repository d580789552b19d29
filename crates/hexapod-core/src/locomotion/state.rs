//! The state of the transform chain between ticks: T_tr, T_gb and the six endpoints.

use super::chain;
use super::planar::{PlanarDisplacement, gait_increment, swing_displacement};
use crate::command::{BodyPose, Twist};
use crate::gait::{Gait, LegEvents, LegPhase, lift_profile, travel_profile};
use crate::leg::{LegId, PerLeg};
use crate::model::HexapodModel;
use crate::terrain::Terrain;
use nalgebra::{Isometry3, Point3, Vector3};

/// What one tick of the chain needs besides its own state.
#[derive(Clone, Copy, Debug)]
pub struct ChainInput<'a, T: Terrain + ?Sized> {
    /// Q_tr,i of this tick as a planar displacement (eqs 10-12).
    pub increment: PlanarDisplacement,
    /// The executed twist, used to predict where swinging feet will land.
    pub twist: Twist,
    /// Q_ter,i (identity on flat ground), eq (8).
    pub q_ter: &'a Isometry3<f64>,
    /// The user-imposed body pose of this tick, eqs (8), (13).
    pub pose: &'a BodyPose,
    /// The active gait (the push times of legs lifting off now set their strides).
    pub gait: &'a Gait,
    /// Leg roles after this tick's gait advance.
    pub legs: &'a PerLeg<LegPhase>,
    /// This tick's lift-offs and touchdowns.
    pub events: &'a LegEvents,
    /// Elevation h(x, y) for eq (17).
    pub terrain: &'a T,
}

/// How the chain places a swinging foot: as planned by (16)-(17), or as the closed loop of
/// Algorithm 1 overrides it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum FootMode {
    /// The swing trajectory of (16)-(17).
    #[default]
    Planned,
    /// Stopped at this world point (m), where contact was sensed (Algorithm 1, lines 9-11):
    /// the foot stays there, as a pushing foot does, until the gait lands it.
    Held(Point3<f64>),
    /// At the planned touchdown point lowered by this much (m, ≥ 0) along world −z
    /// (Algorithm 1, line 14). Its horizontal position is taken when the mode is first set
    /// and stays fixed in the world (the body may walk on while the gait waits for the leg);
    /// its height follows the terrain there.
    Lowered(f64),
}

/// T_tr, T_gb and the endpoints of the six legs (part of the controller's per-tick `Data`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Locomotion {
    t_tr: Isometry3<f64>,
    t_gb: Isometry3<f64>,
    feet: PerLeg<Vector3<f64>>,
    lift_off: PerLeg<Point3<f64>>,
    /// Push time (s) of the gait each leg lifted off under: its touchdown target centres
    /// that push on the neutral endpoint, even if the gait is switched before it lands.
    push_time: PerLeg<f64>,
    /// The model's neutral endpoints x_neu, y_neu, z_neu of eq (16) (body frame, m), cached.
    neutral: PerLeg<Vector3<f64>>,
    /// Closed-loop overrides of the swing trajectory; reset at lift-off and touchdown.
    modes: PerLeg<FootMode>,
    /// The world point over which a [`FootMode::Lowered`] leg is lowered (m): its planned
    /// touchdown when the mode was set; `None` in the other modes.
    lowered_from: PerLeg<Option<Point3<f64>>>,
    /// The lowest world z (m) a swinging foot's goal may take in the next
    /// [`Locomotion::step`] (the closed loop's leash); cleared by it.
    floor: PerLeg<Option<f64>>,
}

impl Locomotion {
    /// The chain at the starting position: T_tr,0 = T_gb,0 of eq (1) with SP = (x, y, SP_z),
    /// SP_z the stance body height above z = 0, and T_gb,0 = T_tr,0 · Q_ter,0 (eq 8 with the
    /// body pose at zero); each foot is placed on the terrain under its neutral endpoint
    /// (eq 17 with z_gait = 0, then eq 18). On flat ground at height 0 with Q_ter,0 = I the
    /// feet are the neutral endpoints.
    pub fn new<T: Terrain + ?Sized>(
        model: &HexapodModel,
        x: f64,
        y: f64,
        q_ter: &Isometry3<f64>,
        terrain: &T,
    ) -> Self {
        let t_tr = chain::start_transform(&Vector3::new(x, y, model.stance().body_height));
        let t_gb = chain::global_body(&t_tr, q_ter, &Isometry3::identity());
        let feet = PerLeg::from_fn(|leg| {
            let p = t_gb * Point3::from(model.neutral_foot(leg));
            chain::world_to_body(&t_gb, &chain::terrain_correction(&p, 0.0, terrain))
        });
        Locomotion {
            t_tr,
            t_gb,
            feet,
            lift_off: PerLeg::from_fn(|leg| t_gb * Point3::from(feet[leg])),
            push_time: PerLeg([0.0; 6]),
            neutral: model.neutral_feet(),
            modes: PerLeg([FootMode::Planned; 6]),
            lowered_from: PerLeg([None; 6]),
            floor: PerLeg([None; 6]),
        }
    }

    /// T_tr,i+1 = T_tr,i · Q_tr,i+1 (eqs 9-12): the gait frame the next [`Self::step`] with
    /// `increment` moves to. The controller fits Q_ter (19)-(34) there before the step.
    pub fn next_t_tr(&self, increment: &PlanarDisplacement) -> Isometry3<f64> {
        chain::accumulate_gait(&self.t_tr, &chain::gait_step(increment))
    }

    /// T_tr,i: the gait frame (world), eq (9).
    pub fn t_tr(&self) -> &Isometry3<f64> {
        &self.t_tr
    }

    /// T_gb,i: the body pose (world), eq (8).
    pub fn t_gb(&self) -> &Isometry3<f64> {
        &self.t_gb
    }

    /// The six endpoints in the body frame (m): the inputs of leg IK.
    pub fn feet(&self) -> &PerLeg<Vector3<f64>> {
        &self.feet
    }

    /// The endpoint of `leg` in the world frame (m).
    pub fn foot_world(&self, leg: LegId) -> Point3<f64> {
        self.t_gb * Point3::from(self.feet[leg])
    }

    /// Replaces the body-frame endpoint of `leg` (m): the hook for closed-loop corrections
    /// (Algorithm 1 lowers a swinging foot and re-reads it by FK).
    pub fn set_foot(&mut self, leg: LegId, foot: Vector3<f64>) {
        self.feet[leg] = foot;
    }

    /// How the swing of `leg` is placed.
    pub fn foot_mode(&self, leg: LegId) -> FootMode {
        self.modes[leg]
    }

    /// Overrides the swing of `leg` from the next [`Locomotion::step`] on, until the leg
    /// lifts off or lands (closed loop, Algorithm 1). A stance leg ignores it.
    pub fn set_foot_mode(&mut self, leg: LegId, mode: FootMode) {
        self.modes[leg] = mode;
    }

    /// Keeps the goal of swinging `leg` at or above world height `z` (m) in the next
    /// [`Locomotion::step`] only (a held foot ignores it): the closed loop's leash
    /// (`TouchdownConfig::leash`), which lets a lowering goal lead the measured foot down
    /// by a bounded distance.
    pub fn set_foot_floor(&mut self, leg: LegId, z: f64) {
        self.floor[leg] = Some(z);
    }

    /// The world point where the planned swing of `leg` ends (m): the touchdown target of
    /// (16) on the terrain (17) with z_gait = 0, for the twist of `input` with no swing time
    /// left.
    pub fn planned_touchdown<T: Terrain + ?Sized>(
        &self,
        leg: LegId,
        input: &ChainInput<'_, T>,
    ) -> Point3<f64> {
        self.swing_point(leg, input, 1.0, 0.0, 0.0)
    }

    /// One tick of the chain: T_tr (9)-(12), T_gb (8), Q_body (14); pushing legs by (15),
    /// swinging legs by (16)-(17), then (18). A swinging leg in a [`FootMode`] other than
    /// `Planned` is placed as that mode says.
    pub fn step<T: Terrain + ?Sized>(&mut self, input: &ChainInput<'_, T>) {
        let t_gb_prev = self.t_gb;
        self.t_tr = self.next_t_tr(&input.increment);
        let pose = chain::body_pose_transform(input.pose);
        self.t_gb = chain::global_body(&self.t_tr, input.q_ter, &pose);
        let q_body = chain::body_motion(&t_gb_prev, &self.t_gb);
        for leg in LegId::ALL {
            if input.events.lift_off[leg] {
                self.lift_off[leg] = t_gb_prev * Point3::from(self.feet[leg]);
                self.push_time[leg] = input.gait.push_time(leg);
                self.modes[leg] = FootMode::Planned;
            }
            let landing = input.events.touchdown[leg].is_some();
            let swinging = input.legs[leg].is_swing();
            let overridden = match self.modes[leg] {
                FootMode::Held(p) if swinging || landing => Some(p),
                FootMode::Lowered(depth) if swinging || landing => {
                    let origin = match self.lowered_from[leg] {
                        Some(p) => p,
                        None => self.planned_touchdown(leg, input),
                    };
                    self.lowered_from[leg] = Some(origin);
                    let ground = chain::terrain_correction(&origin, 0.0, input.terrain);
                    Some(ground - Vector3::z() * depth)
                }
                _ => None,
            };
            if !matches!(self.modes[leg], FootMode::Lowered(_)) || landing || !swinging {
                self.lowered_from[leg] = None;
            }
            if landing || !swinging {
                self.modes[leg] = FootMode::Planned;
            }
            let floor = match self.modes[leg] {
                FootMode::Held(_) => None,
                _ => self.floor[leg].filter(|_| swinging),
            };
            self.floor[leg] = None;
            if let Some(mut p) = overridden {
                if let Some(z) = floor {
                    p.z = p.z.max(z);
                }
                self.feet[leg] = chain::world_to_body(&self.t_gb, &p);
                continue;
            }
            self.feet[leg] = match (input.legs[leg], input.events.touchdown[leg]) {
                (LegPhase::Stance, Some(since)) => {
                    let p = self.swing_point(leg, input, 1.0, -since, 0.0);
                    chain::world_to_body(&self.t_gb, &p)
                }
                (LegPhase::Stance, None) => chain::push_endpoint(&q_body, &self.feet[leg]),
                (LegPhase::Swing(s), _) => {
                    let mut p =
                        self.swing_point(leg, input, s.progress(), s.remaining(), s.lift_height);
                    if let Some(z) = floor {
                        p.z = p.z.max(z);
                    }
                    chain::world_to_body(&self.t_gb, &p)
                }
            };
        }
    }

    /// World position of a swinging foot at progress `tau` with `t_rem` seconds to
    /// touchdown: the touchdown target by eq (16) is the neutral endpoint displaced by the
    /// gait motion over t_rem plus half the push that follows (so, under a steady command,
    /// the push is centred on the neutral endpoint); the foot travels from its lift-off point to that target by
    /// [`travel_profile`] and is lifted by `lift` · [`lift_profile`] above the terrain, eq (17),
    /// plus the lift-off point's own height above the terrain, faded out by the travel.
    fn swing_point<T: Terrain + ?Sized>(
        &self,
        leg: LegId,
        input: &ChainInput<'_, T>,
        tau: f64,
        t_rem: f64,
        lift: f64,
    ) -> Point3<f64> {
        let ahead = gait_increment(&input.twist, t_rem + 0.5 * self.push_time[leg]);
        let (rot_z_gait, x_gait, y_gait) = swing_displacement(&ahead);
        let target = chain::swing_endpoint(
            &self.t_tr,
            input.q_ter,
            rot_z_gait,
            &Vector3::new(x_gait, y_gait, 0.0),
            &self.neutral[leg],
        );
        let start = self.lift_off[leg];
        let travel = travel_profile(tau);
        let p = start + (target - start) * travel;
        // A foot that lifts off away from the believed terrain (the closed loop stopped it on
        // an unmodelled obstacle or lowered it into a dip) starts from where it stands: that
        // offset fades out as the foot travels, so the touchdown target stays on the terrain.
        let offset = start.z - input.terrain.height(start.x, start.y);
        let z_gait = lift * lift_profile(tau) + offset * (1.0 - travel);
        chain::terrain_correction(&p, z_gait, input.terrain)
    }
}
