//! Construction of the rapier world: links, joints, colliders, the ground and obstacles.

use super::convert::{pose_to_rapier, to_rapier};
use crate::config::SimConfig;
use crate::ground::{Ground, HeightGrid, Obstacle, Solid};
use hexapod_core::{Inertial, Isometry3, Joint, LegModel, UnitQuaternion, Vector3};
use rapier3d::math::{Pose, Rotation, Vector};
use rapier3d::parry::utils::Array2;
use rapier3d::prelude::{
    ColliderBuilder, ColliderHandle, GenericJoint, GenericJointBuilder, Group, InteractionGroups,
    InteractionTestMode, JointAxesMask, JointAxis, MassProperties, PhysicsWorld, RigidBodyBuilder,
    RigidBodyHandle,
};

/// Collision group of every robot collider.
const ROBOT: Group = Group::GROUP_1;
/// Collision group of the ground's colliders, unless the ground is flat.
const GROUND: Group = Group::GROUP_2;
/// Collision group of the obstacles' colliders.
const OBSTACLE: Group = Group::GROUP_3;
/// Collision group of flat ground.
const FLAT_GROUND: Group = Group::GROUP_4;

/// Which part of the robot a collider belongs to, for its collision filter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RobotPart {
    /// The body box and the foot spheres: they touch the ground and the obstacles.
    BodyOrFoot,
    /// A coxa, femur or tibia capsule: it touches the obstacles and any ground but flat
    /// ground, which it touches only if `CollisionGeometry::links_touch_flat_ground`.
    Link,
}

/// The robot touches only the environment (no self-collisions); links touch flat ground
/// only if `links_touch_flat_ground`.
pub fn robot_groups(part: RobotPart, links_touch_flat_ground: bool) -> InteractionGroups {
    let filter = match part {
        RobotPart::Link if !links_touch_flat_ground => GROUND | OBSTACLE,
        _ => GROUND | OBSTACLE | FLAT_GROUND,
    };
    InteractionGroups::new(ROBOT, filter, InteractionTestMode::And)
}

/// The ground and obstacles touch only the robot.
fn environment_groups(membership: Group) -> InteractionGroups {
    InteractionGroups::new(membership, ROBOT, InteractionTestMode::And)
}

/// Rapier mass properties of a link's inertia (CoM and tensor in the link frame).
pub fn mass_properties(inertial: &Inertial) -> MassProperties {
    let i = &inertial.inertia;
    let m = rapier3d::math::Matrix::from_cols(
        Vector::new(i[(0, 0)] as f32, i[(1, 0)] as f32, i[(2, 0)] as f32),
        Vector::new(i[(0, 1)] as f32, i[(1, 1)] as f32, i[(2, 1)] as f32),
        Vector::new(i[(0, 2)] as f32, i[(1, 2)] as f32, i[(2, 2)] as f32),
    );
    MassProperties::with_inertia_matrix(to_rapier(&inertial.com), inertial.mass as f32, m)
}

/// A dynamic rigid body for a link at `pose` with the link's inertia, never sleeping. The
/// rigid body's own frame sits at `offset` (m, link frame) from the link frame, the inertia
/// is re-expressed about it.
pub fn link_body(
    world: &mut PhysicsWorld,
    pose: &Isometry3<f64>,
    inertial: &Inertial,
    offset: &Vector3<f64>,
) -> RigidBodyHandle {
    let shifted = Inertial {
        com: inertial.com - offset,
        ..*inertial
    };
    let rb = RigidBodyBuilder::dynamic()
        .pose(pose_to_rapier(
            &(pose * Isometry3::translation(offset.x, offset.y, offset.z)),
        ))
        .additional_mass_properties(mass_properties(&shifted))
        .can_sleep(false)
        .build();
    world.bodies.insert(rb)
}

/// Where the body's rigid-body frame sits in `base_link` (m): at its centre of mass, since
/// the body is the root of the robot's multibody.
///
/// Rapier 0.36.1 integrates a multibody's free root by adding its generalised linear
/// velocity, which its dynamics treat as the velocity of the root's centre of mass, to the
/// root's frame origin (`MultibodyJoint::integrate`, no `shift23` on the root). A root frame
/// away from its CoM would move the whole robot by ω × r·h each step (with the coxa as root
/// and its CoM 40 mm out, stance feet slid backwards ~15 mm/s); at the CoM that lever arm is
/// zero. Child links are exact whatever their CoM (the recursion carries `shift02`/`shift23`),
/// so their frames stay at their link frames.
pub fn root_offset(body: &Inertial) -> Vector3<f64> {
    body.com
}

/// The local joint axis of `joint` in its child link frame: +z for the coxa (eq 38), +y for
/// the femur and tibia (eqs 39-40).
pub fn joint_axis(joint: Joint) -> Vector3<f64> {
    match joint {
        Joint::Coxa => Vector3::z(),
        _ => Vector3::y(),
    }
}

/// Rotation taking the joint frame's x axis (rapier's revolute axis, `AngX`) onto `axis`.
fn x_to(axis: &Vector3<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::rotation_between(&Vector3::x(), axis).unwrap_or_else(UnitQuaternion::identity)
}

/// The revolute joint of `joint` of `leg`: frame 1 at the link origin in the parent
/// (mount yawed by ε for the coxa, (l_c, 0, 0) and (l_f, 0, 0) for the femur and tibia),
/// frame 2 at the child origin, free about the joint axis, limited as the model says. Both
/// frames are expressed in the rigid bodies' frames, which sit `parent_offset` and
/// `child_offset` (m) from their link frames ([`body_offset`]).
pub fn revolute(
    leg: &LegModel,
    joint: Joint,
    parent_offset: &Vector3<f64>,
    child_offset: &Vector3<f64>,
) -> GenericJoint {
    let origin = match joint {
        Joint::Coxa => Isometry3::from_parts(
            leg.mount.into(),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), leg.epsilon),
        ),
        Joint::Femur => Isometry3::translation(leg.coxa_length, 0.0, 0.0),
        Joint::Tibia => Isometry3::translation(leg.femur_length, 0.0, 0.0),
    };
    let align = x_to(&joint_axis(joint));
    let frame1 = Isometry3::from_parts((-parent_offset).into(), UnitQuaternion::identity())
        * origin
        * Isometry3::from_parts(Vector3::zeros().into(), align);
    let frame2 = Isometry3::from_parts((-child_offset).into(), align);
    let limit = leg.limit(joint);
    GenericJointBuilder::new(JointAxesMask::LOCKED_REVOLUTE_AXES)
        .local_frame1(pose_to_rapier(&frame1))
        .local_frame2(pose_to_rapier(&frame2))
        .limits(JointAxis::AngX, [limit.lower as f32, limit.upper as f32])
        .contacts_enabled(false)
        .build()
}

/// Attaches a robot collider to `body`.
pub fn robot_collider(
    world: &mut PhysicsWorld,
    body: RigidBodyHandle,
    builder: ColliderBuilder,
    part: RobotPart,
    config: &SimConfig,
) -> ColliderHandle {
    let c = builder
        .density(0.0)
        .friction(config.contact.friction as f32)
        .restitution(config.contact.restitution as f32)
        .collision_groups(robot_groups(part, config.geometry.links_touch_flat_ground))
        .build();
    world
        .colliders
        .insert_with_parent(c, body, &mut world.bodies)
}

/// A capsule along the link x axis from `x0` to `x1` (m) of radius `r`, on a rigid body whose
/// frame sits `offset` (m) from the link frame.
pub fn capsule_x(x0: f64, x1: f64, r: f64, offset: &Vector3<f64>) -> ColliderBuilder {
    ColliderBuilder::capsule_from_endpoints(
        Vector::new(x0 as f32, 0.0, 0.0),
        Vector::new(x1.max(x0) as f32, 0.0, 0.0),
        r as f32,
    )
    .translation(to_rapier(&-offset))
}

fn environment(builder: ColliderBuilder, membership: Group, config: &SimConfig) -> ColliderBuilder {
    builder
        .friction(config.contact.friction as f32)
        .restitution(config.contact.restitution as f32)
        .collision_groups(environment_groups(membership))
}

/// Inserts the ground colliders (fixed, no body): one per piece of a [`Ground::Solids`].
pub fn insert_ground(
    world: &mut PhysicsWorld,
    ground: &Ground,
    config: &SimConfig,
) -> Vec<ColliderHandle> {
    let (builders, group) = match ground {
        Ground::Flat { height } => (
            vec![half_space(&Vector3::new(0.0, 0.0, *height), &Vector3::z())],
            FLAT_GROUND,
        ),
        Ground::Solids(pieces) => (
            pieces
                .iter()
                .map(|p| match p {
                    Solid::HalfSpace { point, normal } => half_space(point, normal),
                    Solid::Box(o) => cuboid(o),
                })
                .collect(),
            GROUND,
        ),
        Ground::Heightfield(grid) => (vec![heightfield(grid)], GROUND),
    };
    builders
        .into_iter()
        .map(|b| {
            world
                .colliders
                .insert(environment(b, group, config).build())
        })
        .collect()
}

/// The half-space below the plane through `point` with the upward unit `normal`.
fn half_space(point: &Vector3<f64>, normal: &Vector3<f64>) -> ColliderBuilder {
    ColliderBuilder::halfspace(rapier3d::na::Unit::new_unchecked(to_rapier(
        &normal.normalize(),
    )))
    .translation(to_rapier(point))
}

/// The cuboid of a box.
fn cuboid(o: &Obstacle) -> ColliderBuilder {
    let [sx, sy, sz] = o.size;
    ColliderBuilder::cuboid(0.5 * sx as f32, 0.5 * sy as f32, 0.5 * sz as f32).position(
        Pose::from_parts(
            Vector::new(o.center[0] as f32, o.center[1] as f32, o.center[2] as f32),
            Rotation::from_rotation_z(o.yaw as f32),
        ),
    )
}

/// The heightfield collider of `grid`. Parry's heightfield is y-up with rows along its local
/// z; a +90° rotation about x maps local y to world z and local z to world −y, so row r holds
/// world y = y_max − r·dy.
fn heightfield(grid: &HeightGrid) -> ColliderBuilder {
    let (nx, ny) = grid.dims();
    let rect = grid.rect();
    let mut data = Vec::with_capacity(nx * ny);
    // Array2 is column-major: index r + c·nrows, rows = local z (world −y), columns = x.
    for c in 0..nx {
        for r in 0..ny {
            data.push(grid.get(c, ny - 1 - r) as f32);
        }
    }
    let heights = Array2::new(ny, nx, data);
    let size = rect.max - rect.min;
    let centre = 0.5 * (rect.max + rect.min);
    let scale = Vector::new(size.x as f32, 1.0, size.y as f32);
    ColliderBuilder::heightfield(heights, scale).position(Pose::from_parts(
        Vector::new(centre.x as f32, centre.y as f32, 0.0),
        Rotation::from_rotation_x(core::f32::consts::FRAC_PI_2),
    ))
}

/// Inserts a box obstacle (fixed, no body).
pub fn insert_obstacle(
    world: &mut PhysicsWorld,
    o: &Obstacle,
    config: &SimConfig,
) -> ColliderHandle {
    world
        .colliders
        .insert(environment(cuboid(o), OBSTACLE, config).build())
}
