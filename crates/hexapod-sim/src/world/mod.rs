//! The rapier world: the robot as one reduced-coordinate multibody (the body its free root,
//! 18 revolute joints; see the crate docs for why), the ground and obstacles.
//!
//! [`SimWorld`] is pure physics: it takes one [`Drive`] per joint each step (an explicit
//! joint torque plus an implicit joint damping, which is how the servo model acts) and
//! reports joint states and ground truth. The servos live in [`crate::SimPlatform`].

mod build;
mod convert;
pub mod truth;

use crate::config::SimConfig;
use crate::error::SimError;
use crate::ground::Scene;
use crate::servo::Drive;
use convert::{pose_to_na, to_na, to_rapier};
use hexapod_core::{HexapodModel, Isometry3, Joint, LegId, PerLeg, Vector3};
use rapier3d::dynamics::{IntegrationParameters, SpringCoefficients};
use rapier3d::math::Vector;
use rapier3d::prelude::{
    ColliderBuilder, ColliderHandle, JointAxesMask, JointAxis, JointLimits, MultibodyIndex,
    MultibodyJoint, PhysicsWorld, Ray, RigidBodyHandle,
};
use truth::{BodyPose, BodyVelocity, FootState, RobotPoses, euler_rates};

/// Contact points closer than this (m) count as touching.
const TOUCH_DISTANCE: f32 = 1e-3;

/// Gravity (m/s²), world −z: the core's standard gravity.
pub use hexapod_core::dynamics::STANDARD_GRAVITY as GRAVITY;

/// The simulated robot and its environment.
pub struct SimWorld {
    physics: PhysicsWorld,
    dt: f64,
    steps: u64,
    body: RigidBodyHandle,
    /// Where the body's rigid-body frame sits in `base_link` (m), see `build::root_offset`.
    body_offset: Vector3<f64>,
    /// Coxa, femur, tibia bodies per leg (rigid-body frames at the link frames).
    links: PerLeg<[RigidBodyHandle; 3]>,
    /// The robot's multibody: the body as free root (6 DOF), then the 18 joints.
    multibody: MultibodyIndex,
    /// Multibody link ids of the coxa, femur and tibia links.
    leg_links: PerLeg<[usize; 3]>,
    /// Generalised-coordinate indices of the coxa, femur and tibia joints.
    leg_dofs: PerLeg<[usize; 3]>,
    body_collider: ColliderHandle,
    link_colliders: PerLeg<[ColliderHandle; 3]>,
    foot_colliders: PerLeg<ColliderHandle>,
    /// Ground and obstacle colliders.
    environment: Vec<ColliderHandle>,
    tibia_lengths: PerLeg<f64>,
    /// Foot sphere radius (m).
    foot_radius: f64,
    total_mass: f64,
}

impl SimWorld {
    /// Builds the world: `model`'s body and 18 links (masses, CoMs, inertias of the model,
    /// revolute joints with the model's limits, one multibody rooted at the body), spawned per `config.spawn` with the neutral joint angles, plus `scene`'s
    /// ground and obstacles.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] if `config` or an obstacle does not validate.
    pub fn new(model: &HexapodModel, config: &SimConfig, scene: &Scene) -> Result<Self, SimError> {
        config.validate()?;
        scene.ground.validate()?;
        for o in &scene.obstacles {
            o.validate()?;
        }
        let mut physics = PhysicsWorld::new();
        physics.gravity = Vector::new(0.0, 0.0, -GRAVITY as f32);
        physics.integration_parameters = integration_parameters(config);

        let q0 = model.neutral_joints();
        let spawn = spawn_pose(model, config, scene, &q0);
        let body_offset = build::root_offset(model.body());
        let body = build::link_body(&mut physics, &spawn, model.body(), &body_offset);
        let g = &config.geometry;
        let [hx, hy, hz] = g.body_half_extents;
        let body_collider = build::robot_collider(
            &mut physics,
            body,
            ColliderBuilder::cuboid(hx as f32, hy as f32, hz as f32)
                .translation(to_rapier(&-body_offset)),
            build::RobotPart::BodyOrFoot,
            config,
        );

        let mut links = PerLeg([[body; 3]; 6]);
        let mut link_colliders = PerLeg([[body_collider; 3]; 6]);
        let mut foot_colliders = PerLeg([body_collider; 6]);
        let mut leg_handles = Vec::with_capacity(6);
        let zero = Vector3::zeros();
        for leg in LegId::ALL {
            let lm = model.leg(leg);
            let frames = model.leg_frames(leg, &q0[leg]);
            let poses = [frames.coxa, frames.femur, frames.tibia].map(|f| spawn * f);
            let lengths = [
                lm.coxa_length,
                lm.femur_length,
                lm.tibia_length - g.tibia_clearance,
            ];
            let radii = [g.coxa_radius, g.femur_radius, g.tibia_radius];
            let mut parent = body;
            let mut parent_offset = body_offset;
            let mut handles = [None; 3];
            for joint in Joint::ALL {
                let j = joint.index();
                let child = build::link_body(&mut physics, &poses[j], &lm.links[j], &zero);
                link_colliders[leg][j] = build::robot_collider(
                    &mut physics,
                    child,
                    build::capsule_x(0.0, lengths[j], radii[j], &zero),
                    build::RobotPart::Link,
                    config,
                );
                let revolute = build::revolute(lm, joint, &parent_offset, &zero);
                handles[j] = physics
                    .multibody_joints
                    .insert(parent, child, revolute, true);
                links[leg][j] = child;
                parent = child;
                parent_offset = zero;
            }
            leg_handles.push(handles);
            foot_colliders[leg] =
                build::robot_collider(
                    &mut physics,
                    parent,
                    ColliderBuilder::ball(g.foot_radius as f32)
                        .translation(to_rapier(&Vector3::new(lm.tibia_length, 0.0, 0.0))),
                    build::RobotPart::BodyOrFoot,
                    config,
                );
        }
        let mut environment = build::insert_ground(&mut physics, &scene.ground, config);
        for o in &scene.obstacles {
            environment.push(build::insert_obstacle(&mut physics, o, config));
        }

        let not_built = |leg: LegId| SimError::InvalidParameter {
            name: "model",
            value: leg.index() as f64,
            reason: "the leg's joints could not join the body's multibody",
        };
        let multibody = physics
            .multibody_joints
            .rigid_body_link(body)
            .map(|l| l.multibody)
            .ok_or(not_built(LegId::LF))?;
        let mut leg_links = PerLeg([[0; 3]; 6]);
        let mut leg_dofs = PerLeg([[0; 3]; 6]);
        for leg in LegId::ALL {
            for (k, h) in leg_handles[leg.index()].iter().enumerate() {
                let mbs = &physics.multibody_joints;
                let (mb, link_id) = h
                    .and_then(|h| mbs.get(h))
                    .filter(|_| {
                        mbs.rigid_body_link(links[leg][k])
                            .is_some_and(|l| l.multibody == multibody)
                    })
                    .ok_or(not_built(leg))?;
                leg_links[leg][k] = link_id;
                leg_dofs[leg][k] = mb.link(link_id).map_or(0, |l| l.assembly_id());
            }
        }
        if let Some(mb) = physics.multibody_joints.get_multibody_mut(multibody) {
            mb.set_mass_matrix_refresh(config.mass_matrix_refresh as u32);
        }
        let mut world = SimWorld {
            physics,
            dt: config.physics_dt(),
            steps: 0,
            body,
            body_offset,
            links,
            multibody,
            leg_links,
            leg_dofs,
            body_collider,
            link_colliders,
            foot_colliders,
            environment,
            tibia_lengths: model.legs().map(|l| l.tibia_length),
            foot_radius: config.geometry.foot_radius,
            total_mass: model.total_mass(),
        };
        world.set_initial_state(&q0);
        Ok(world)
    }

    /// Puts the joints at `q` (rad; the links were spawned at their angles, the multibody
    /// starts at zero coordinates) and clears rapier's default multibody damping.
    fn set_initial_state(&mut self, q: &PerLeg<hexapod_core::JointAngles>) {
        let bodies = &mut self.physics.bodies;
        let Some(mb) = self
            .physics
            .multibody_joints
            .get_multibody_mut(self.multibody)
        else {
            return;
        };
        let mut disp = vec![0.0f32; mb.ndofs()];
        for leg in LegId::ALL {
            let dofs = self.leg_dofs[leg];
            disp[dofs[0]] = q[leg].theta as f32;
            disp[dofs[1]] = q[leg].phi as f32;
            disp[dofs[2]] = q[leg].psi as f32;
        }
        mb.damping_mut().fill(0.0);
        mb.apply_displacements(&disp);
        mb.forward_kinematics(bodies, true);
        mb.update_rigid_bodies(bodies, true);
    }

    /// Physics step h (s).
    pub fn physics_dt(&self) -> f64 {
        self.dt
    }

    /// Simulated time (s): steps × h.
    pub fn time(&self) -> f64 {
        self.steps as f64 * self.dt
    }

    /// Number of physics steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Total robot mass (kg).
    pub fn total_mass(&self) -> f64 {
        self.total_mass
    }

    /// True joint angles (rad), leg-major, in the model's convention (eqs 38-40).
    pub fn joint_positions(&self) -> [f64; 18] {
        let mut q = [0.0; 18];
        if let Some(mb) = self.physics.multibody_joints.get_multibody(self.multibody) {
            for leg in LegId::ALL {
                for k in 0..3 {
                    q[3 * leg.index() + k] = mb
                        .link(self.leg_links[leg][k])
                        .map_or(0.0, |l| f64::from(l.joint().coords()[3]));
                }
            }
        }
        q
    }

    /// True joint velocities (rad/s), leg-major.
    pub fn joint_velocities(&self) -> [f64; 18] {
        let mut v = [0.0; 18];
        if let Some(mb) = self.physics.multibody_joints.get_multibody(self.multibody) {
            let gv = mb.generalized_velocity();
            for leg in LegId::ALL {
                for k in 0..3 {
                    v[3 * leg.index() + k] = f64::from(gv[self.leg_dofs[leg][k]]);
                }
            }
        }
        v
    }

    /// Advances the physics by one step h with `drives` (leg-major) acting on the joints:
    /// each joint gets the torque pair ±τ·axis on its child and parent links (an exact
    /// generalised force on that joint alone) and its implicit damping coefficient.
    ///
    /// # Errors
    /// [`SimError::Diverged`] if the body state becomes non-finite.
    pub fn step(&mut self, drives: &[Drive; 18]) -> Result<(), SimError> {
        let bodies = &mut self.physics.bodies;
        bodies[self.body].reset_torques(false);
        for leg in LegId::ALL {
            for h in self.links[leg] {
                bodies[h].reset_torques(false);
            }
        }
        for leg in LegId::ALL {
            let mut parent = self.body;
            for joint in Joint::ALL {
                let child = self.links[leg][joint.index()];
                let d = drives[3 * leg.index() + joint.index()];
                let axis = bodies[child].rotation() * to_rapier(&build::joint_axis(joint));
                let t = axis * d.torque as f32;
                bodies[child].add_torque(t, false);
                bodies[parent].add_torque(-t, false);
                parent = child;
            }
        }
        if let Some(mb) = self
            .physics
            .multibody_joints
            .get_multibody_mut(self.multibody)
        {
            mb.damping_mut().fill(0.0);
            for leg in LegId::ALL {
                for k in 0..3 {
                    mb.damping_mut()[self.leg_dofs[leg][k]] =
                        drives[3 * leg.index() + k].damping as f32;
                    if let Some(link) = mb.link_mut(self.leg_links[leg][k]) {
                        gate_limit(&mut link.joint);
                    }
                }
            }
        }
        self.physics.step();
        self.steps += 1;
        let p = self.physics.bodies[self.body].translation();
        if !(p.is_finite() && self.physics.bodies[self.body].linvel().is_finite()) {
            return Err(SimError::Diverged {
                time: self.time(),
                what: "body pose",
            });
        }
        Ok(())
    }

    /// Pose of the body (`base_link`) in the world.
    pub fn body_pose(&self) -> BodyPose {
        BodyPose::from_isometry(self.base_link())
    }

    /// World pose of `base_link`, whose rigid-body frame sits at its CoM.
    fn base_link(&self) -> Isometry3<f64> {
        let o = self.body_offset;
        pose_to_na(self.physics.bodies[self.body].position())
            * Isometry3::translation(-o.x, -o.y, -o.z)
    }

    /// Velocity of the body origin and the body's angular velocity, world frame, with Ẋ_b.
    pub fn body_velocity(&self) -> BodyVelocity {
        let rb = &self.physics.bodies[self.body];
        let omega = to_na(rb.angvel());
        let com = to_na(rb.center_of_mass());
        let pose = self.body_pose();
        let origin = pose.isometry.translation.vector;
        let linear = to_na(rb.linvel()) + omega.cross(&(origin - com));
        let x_b_dot = euler_rates(pose.x_b[3], pose.x_b[4], pose.x_b[5], &omega)
            .map(|r| [linear.x, linear.y, linear.z, r.x, r.y, r.z]);
        BodyVelocity {
            linear,
            angular: omega,
            x_b_dot,
        }
    }

    /// World poses of the body, the 18 links and the 6 foot frames.
    pub fn robot_poses(&self) -> RobotPoses {
        let bodies = &self.physics.bodies;
        RobotPoses {
            body: self.base_link(),
            legs: PerLeg::from_fn(|leg| {
                let [c, f, t] =
                    core::array::from_fn(|j| pose_to_na(bodies[self.links[leg][j]].position()));
                let foot = t * Isometry3::translation(self.tibia_lengths[leg], 0.0, 0.0);
                [c, f, t, foot]
            }),
        }
    }

    /// Ground truth of every foot: position, contact and contact force.
    pub fn feet(&self) -> PerLeg<FootState> {
        let poses = self.robot_poses();
        PerLeg::from_fn(|leg| {
            let (force, normal_force, in_contact) = self.contact_force(self.foot_colliders[leg]);
            let tibia = &self.physics.bodies[self.links[leg][2]];
            let centre = poses.legs[leg][3].translation.vector;
            let omega = to_na(tibia.angvel());
            let lowest = centre - Vector3::z() * self.foot_radius;
            let com = to_na(tibia.center_of_mass());
            FootState {
                position: centre,
                in_contact,
                force,
                normal_force,
                slip_velocity: to_na(tibia.linvel()) + omega.cross(&(lowest - com)),
            }
        })
    }

    /// True if the body box touches the ground or an obstacle (a fall criterion).
    pub fn body_in_contact(&self) -> bool {
        self.contact_force(self.body_collider).2
    }

    /// Per leg, whether the coxa, femur and tibia capsules touch the environment (a leg
    /// striking an obstacle with something other than its foot).
    pub fn link_contacts(&self) -> PerLeg<[bool; 3]> {
        PerLeg::from_fn(|leg| self.link_colliders[leg].map(|c| self.contact_force(c).2))
    }

    /// Per leg, the total contact force the ground and obstacles exert on its coxa, femur
    /// and tibia capsules, normal plus friction (N, world; zero where none touches), and
    /// whether any of them touches ([`Self::link_contacts`]): a shin resting on an
    /// obstacle's edge carries the leg upwards, one against its side pushes it sideways.
    pub fn link_forces(&self) -> PerLeg<(Vector3<f64>, bool)> {
        PerLeg::from_fn(|leg| {
            self.link_colliders[leg]
                .iter()
                .map(|c| self.contact_force(*c))
                .fold(
                    (Vector3::zeros(), false),
                    |(f, any), (force, _, touching)| (f + force, any || touching),
                )
        })
    }

    /// Height (m) of the highest environment surface (ground or obstacle, hidden or not)
    /// under world (x, y), probed by a vertical ray from 10 m; `None` if nothing is there.
    pub fn surface_height(&self, x: f64, y: f64) -> Option<f64> {
        // Each environment shape is tested directly (a handful of colliders), which needs no
        // broad-phase state. Parry's heightfield ray test is not watertight for a vertical
        // ray through a cell edge or corner, so a miss is retried 10 µm off each diagonal
        // (a height error of slope × 10 µm).
        const TOP: f32 = 10.0;
        const NUDGE: f64 = 1e-5;
        let probe = |x: f64, y: f64| {
            let ray = Ray::new(Vector::new(x as f32, y as f32, TOP), Vector::NEG_Z);
            self.environment
                .iter()
                .filter_map(|h| {
                    let c = &self.physics.colliders[*h];
                    c.shape().cast_ray(c.position(), &ray, 2.0 * TOP, true)
                })
                .reduce(f32::min)
        };
        probe(x, y)
            .or_else(|| {
                [(1.0, 1.0), (-1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)]
                    .into_iter()
                    .filter_map(|(sx, sy)| probe(x + sx * NUDGE, y + sy * NUDGE))
                    .reduce(f32::min)
            })
            .map(|toi| f64::from(TOP - toi))
    }

    /// Contact force on `collider` from the environment (N, world), the sum of the normal
    /// magnitudes (N), and whether any contact point lies within [`TOUCH_DISTANCE`].
    fn contact_force(&self, collider: ColliderHandle) -> (Vector3<f64>, f64, bool) {
        let mut force = Vector::ZERO;
        let mut normal = 0.0f32;
        let mut touching = false;
        for pair in self.physics.narrow_phase.contact_pairs_with(collider) {
            // Impulses act on collider1 along −normal (the normal points from 1 to 2).
            let sign = if pair.collider1 == collider {
                -1.0
            } else {
                1.0
            };
            for m in pair.solver_manifolds() {
                for p in &m.points {
                    touching |= p.dist <= TOUCH_DISTANCE;
                    normal += p.data.impulse;
                    force +=
                        (m.data.normal * p.data.impulse - p.data.warmstart_tangent_world) * sign;
                }
            }
        }
        let inv_dt = 1.0 / self.dt;
        (to_na(force) * inv_dt, f64::from(normal) * inv_dt, touching)
    }
}

/// A joint limit gets a solver row only within this angle (rad) of the joint's position: far
/// more than a joint turns in one step (~6 mrad at the servos' 59 rpm and 1 kHz).
const LIMIT_MARGIN: f32 = 0.05;

/// Whether a joint at `angle` (rad) is within [`LIMIT_MARGIN`] of, or past, its limits
/// `min`..`max`. Rapier builds a solver row for every limited axis, but a row whose joint
/// lies inside its limits has zero impulse bounds and applies nothing: leaving it out
/// changes no result and saves its mass-matrix solve and its solver sweeps (18 of a walking
/// step's ~80 rows).
fn near_limit(angle: f32, min: f32, max: f32) -> bool {
    angle < min + LIMIT_MARGIN || angle > max - LIMIT_MARGIN
}

/// Enables the limit of the revolute multibody `joint` only near or past it ([`near_limit`]).
fn gate_limit(joint: &mut MultibodyJoint) {
    let axis = JointAxis::AngX as usize;
    let JointLimits { min, max, .. } = joint.data.limits[axis];
    let near = near_limit(joint.coords()[axis], min, max);
    joint.data.limit_axes.set(JointAxesMask::ANG_X, near);
}

fn integration_parameters(config: &SimConfig) -> IntegrationParameters {
    let mut p = IntegrationParameters {
        dt: config.physics_dt() as f32,
        num_solver_iterations: config.solver_iterations,
        num_internal_pgs_iterations: config.pgs_iterations,
        // Recycling keeps stale contacts for up to 5 cm of drift: wrong for small feet.
        contact_recycling: false,
        // Friction also in the biased pass, the one whose velocities move the bodies:
        // solved only in the relax pass it acts after the positions were integrated, and
        // stance feet creep (flat walk: 2.7 instead of 9 mm/s mean sliding speed).
        friction_in_bias_pass: false,
        normalized_prediction_distance: config.contact.prediction_distance as f32,
        // No CCD: the fastest body, a swinging foot (at most ~1.3 m/s: the servos' 59 rpm
        // no-load speed on a ~0.2 m lever), moves at most 1.3 mm per step, inside the
        // prediction distance and the foot radius; the per-body fast-motion test costs ~1 %.
        max_ccd_substeps: 0,
        ..IntegrationParameters::default()
    };
    let soft = SpringCoefficients::new(
        config.contact.natural_frequency as f32,
        config.contact.damping_ratio as f32,
    );
    p.contact_softness = soft;
    p.static_contact_softness = soft;
    p
}

/// The spawn pose of the body: level, at `config.spawn` (x, y, yaw), high enough that the
/// lowest neutral foot sphere is `clearance` above the highest ground under the feet.
fn spawn_pose(
    model: &HexapodModel,
    config: &SimConfig,
    scene: &Scene,
    q0: &PerLeg<hexapod_core::JointAngles>,
) -> Isometry3<f64> {
    let s = &config.spawn;
    let yawed = Isometry3::new(Vector3::new(s.x, s.y, 0.0), Vector3::z() * s.yaw);
    let mut z = f64::NEG_INFINITY;
    for leg in LegId::ALL {
        let foot = yawed * nalgebra::Point3::from(model.leg_fk(leg, &q0[leg]));
        let ground = scene.ground.height_at(foot.x, foot.y);
        z = z.max(ground - foot.z);
    }
    Isometry3::new(
        Vector3::new(s.x, s.y, z + config.geometry.foot_radius + s.clearance),
        Vector3::z() * s.yaw,
    )
}

#[cfg(test)]
// Exact comparisons: structural zeros are exact.
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;

    /// The robot is one multibody, the body its free root; each link's body Jacobian is
    /// non-zero only on the root's 6 dofs and its own leg's dofs up to itself, the support
    /// the vendored rapier restricts its per-link algebra to.
    #[test]
    fn each_link_moves_with_the_root_and_its_own_chain_only() {
        let model = HexapodModel::phantomx();
        let mut world = SimWorld::new(&model, &SimConfig::default(), &Scene::flat()).unwrap();
        world.step(&[Drive::default(); 18]).unwrap();
        let mb = world
            .physics
            .multibody_joints
            .get_multibody(world.multibody)
            .unwrap();
        assert_eq!(mb.ndofs(), 24);
        assert_eq!(mb.num_links(), 19);
        for leg in LegId::ALL {
            for k in 0..3 {
                let jac = mb.body_jacobian(world.leg_links[leg][k]);
                let chain = &world.leg_dofs[leg][..=k];
                for c in 0..24 {
                    let column_norm = jac.column(c).norm();
                    if c < 6 || chain.contains(&c) {
                        assert!(column_norm > 1e-3, "{leg} link {k}: dof {c} moves nothing");
                    } else {
                        assert_eq!(column_norm, 0.0, "{leg} link {k}: dof {c} off its chain");
                    }
                }
            }
        }
    }
}
