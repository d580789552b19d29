//! Simulation configuration: physics rate, contact model, collision geometry, spawn pose,
//! seed and servo parameters. Serde-able (unknown fields rejected) so scenarios can override
//! any of it.

use crate::error::SimError;
use crate::servo::ServoParams;
use serde::{Deserialize, Serialize};

/// The physics rates the simulator accepts (Hz).
pub const PHYSICS_RATES: core::ops::RangeInclusive<f64> = 10.0..=100_000.0;

/// Everything about a simulation run that is not the robot model or the scene.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimConfig {
    /// Physics rate (Hz): 1 kHz by default, the AX-12A's own control rate (Xevelabs USB2AX protocol notes).
    pub physics_rate: f64,
    /// Rapier solver iterations per physics step: each is a substep, and rebuilds the
    /// robot's multibody mass matrix (the dominant cost).
    pub solver_iterations: usize,
    /// Projected Gauss–Seidel sweeps per solver iteration: cheap, they tighten the contact
    /// and joint-limit constraints (friction holding on slopes).
    pub pgs_iterations: usize,
    /// Physics steps for which the robot's multibody mass matrix and its factorisation are
    /// reused (1: rebuilt every step, as stock rapier does). The matrix follows the robot's
    /// configuration, which moves by ~1 mrad per step; a change of a servo's damping rebuilds
    /// it at once. 8 (8 ms at 1 kHz) keeps every scenario's metrics within the spread of
    /// floating-point rounding (see `docs/simulator-speed.md`).
    pub mass_matrix_refresh: usize,
    /// Robot-environment contact model.
    pub contact: ContactParams,
    /// Collision shapes of the robot.
    pub geometry: CollisionGeometry,
    /// Where the robot starts.
    pub spawn: Spawn,
    /// Seed of every random draw (sensor noise): same seed, bit-identical run.
    pub seed: u64,
    /// Parameters of all 18 servos.
    pub servo: ServoParams,
}

impl Default for SimConfig {
    fn default() -> Self {
        SimConfig {
            physics_rate: 1000.0,
            solver_iterations: 1,
            pgs_iterations: 4,
            mass_matrix_refresh: 8,
            contact: ContactParams::default(),
            geometry: CollisionGeometry::default(),
            spawn: Spawn::default(),
            seed: 0,
            servo: ServoParams::default(),
        }
    }
}

/// Contact between the robot and the ground or obstacles.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ContactParams {
    /// Coulomb friction coefficient μ. \[assumption\] 0.8: rubber-tipped feet on a hard floor.
    pub friction: f64,
    /// Restitution (0: no bounce).
    pub restitution: f64,
    /// Natural frequency (Hz) of rapier's contact regularisation against fixed bodies: how
    /// fast penetration is corrected. Higher is stiffer; it must stay well below the physics
    /// rate.
    pub natural_frequency: f64,
    /// Damping ratio of the contact regularisation.
    pub damping_ratio: f64,
    /// Distance (m) below which rapier generates (predictive) contact points between two
    /// shapes. 2 mm: more than a foot can move in one 1 kHz step (at most ~1.3 mm, the
    /// servos' no-load speed on the leg's lever), so no touchdown is missed, and a tenth of
    /// rapier's 20 mm default, which is sized for metre-scale bodies: at 20 mm every
    /// heightfield triangle within 2.5 foot radii of a foot became a contact constraint
    /// (crate docs, "Speed").
    pub prediction_distance: f64,
}

impl Default for ContactParams {
    fn default() -> Self {
        ContactParams {
            friction: 0.8,
            restitution: 0.0,
            natural_frequency: 60.0,
            damping_ratio: 10.0,
            prediction_distance: 0.002,
        }
    }
}

/// Collision primitives of the robot, in the link frames of eqs (38)-(40).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CollisionGeometry {
    /// Foot sphere radius (m), centred on the foot endpoint: 8 mm as in
    /// `robots/phantomx_mk2.urdf`. The paper's kinematics put the endpoint on the ground, the
    /// sphere puts it one radius above: the body stands `foot_radius` higher than
    /// `Stance::body_height`.
    pub foot_radius: f64,
    /// Half extents (m) of the body box centred on `base_link`: the URDF's 260 × 150 × 45 mm.
    pub body_half_extents: [f64; 3],
    /// Radius (m) of the coxa capsule along its link x axis.
    pub coxa_radius: f64,
    /// Radius (m) of the femur capsule.
    pub femur_radius: f64,
    /// Radius (m) of the tibia capsule.
    pub tibia_radius: f64,
    /// Gap (m) between the tibia capsule's end and the foot endpoint, so that only the foot
    /// sphere touches flat ground.
    pub tibia_clearance: f64,
    /// Whether the link capsules collide with flat ground. Off by default: on a plane a coxa
    /// or femur capsule can only reach the ground after the body box has (a fall), and the
    /// tibia capsule only with the tibia within 5° of horizontal, a collapsed stance; the
    /// 18 capsule-plane pairs cost ~4 % of a step. Links always collide with obstacles and
    /// with any other ground (a tibia can strike a step's edge).
    pub links_touch_flat_ground: bool,
}

impl Default for CollisionGeometry {
    fn default() -> Self {
        CollisionGeometry {
            foot_radius: 0.008,
            body_half_extents: [0.13, 0.075, 0.0225],
            coxa_radius: 0.017,
            femur_radius: 0.017,
            tibia_radius: 0.010,
            tibia_clearance: 0.025,
            links_touch_flat_ground: false,
        }
    }
}

/// Initial pose: the robot starts with its neutral joint angles, level, yawed by `yaw`, its
/// feet `clearance` above the highest ground under them, at rest.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Spawn {
    /// World x of the body origin (m).
    pub x: f64,
    /// World y of the body origin (m).
    pub y: f64,
    /// Heading rot_z (rad).
    pub yaw: f64,
    /// Gap (m) between the lowest foot sphere and the ground at the start.
    pub clearance: f64,
}

impl Default for Spawn {
    fn default() -> Self {
        Spawn {
            x: 0.0,
            y: 0.0,
            yaw: 0.0,
            clearance: 0.002,
        }
    }
}

fn check(ok: bool, name: &'static str, value: f64, reason: &'static str) -> Result<(), SimError> {
    if ok {
        Ok(())
    } else {
        Err(SimError::InvalidParameter {
            name,
            value,
            reason,
        })
    }
}

impl SimConfig {
    /// Physics step h = 1/physics_rate (s).
    pub fn physics_dt(&self) -> f64 {
        1.0 / self.physics_rate
    }

    /// Checks every field.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] naming the first bad field.
    pub fn validate(&self) -> Result<(), SimError> {
        let pos = |v: f64| v.is_finite() && v > 0.0;
        let nonneg = |v: f64| v.is_finite() && v >= 0.0;
        check(
            PHYSICS_RATES.contains(&self.physics_rate),
            "physics_rate",
            self.physics_rate,
            "must be 10..=100000 Hz",
        )?;
        check(
            (1..=100).contains(&self.solver_iterations),
            "solver_iterations",
            self.solver_iterations as f64,
            "must be 1..=100",
        )?;
        check(
            (1..=100).contains(&self.pgs_iterations),
            "pgs_iterations",
            self.pgs_iterations as f64,
            "must be 1..=100",
        )?;
        check(
            (1..=100).contains(&self.mass_matrix_refresh),
            "mass_matrix_refresh",
            self.mass_matrix_refresh as f64,
            "must be 1..=100 steps",
        )?;
        let c = &self.contact;
        check(
            nonneg(c.friction),
            "contact.friction",
            c.friction,
            "must be >= 0",
        )?;
        check(
            nonneg(c.restitution) && c.restitution <= 1.0,
            "contact.restitution",
            c.restitution,
            "must be in [0, 1]",
        )?;
        check(
            pos(c.natural_frequency) && c.natural_frequency < 0.5 * self.physics_rate,
            "contact.natural_frequency",
            c.natural_frequency,
            "must be > 0 and below half the physics rate",
        )?;
        check(
            nonneg(c.damping_ratio),
            "contact.damping_ratio",
            c.damping_ratio,
            "must be >= 0",
        )?;
        check(
            pos(c.prediction_distance),
            "contact.prediction_distance",
            c.prediction_distance,
            "must be > 0",
        )?;
        let g = &self.geometry;
        check(
            pos(g.foot_radius),
            "geometry.foot_radius",
            g.foot_radius,
            "must be > 0",
        )?;
        for (i, name) in [
            "geometry.body_half_extents[0]",
            "geometry.body_half_extents[1]",
            "geometry.body_half_extents[2]",
        ]
        .into_iter()
        .enumerate()
        {
            check(
                pos(g.body_half_extents[i]),
                name,
                g.body_half_extents[i],
                "must be > 0",
            )?;
        }
        check(
            pos(g.coxa_radius),
            "geometry.coxa_radius",
            g.coxa_radius,
            "must be > 0",
        )?;
        check(
            pos(g.femur_radius),
            "geometry.femur_radius",
            g.femur_radius,
            "must be > 0",
        )?;
        check(
            pos(g.tibia_radius),
            "geometry.tibia_radius",
            g.tibia_radius,
            "must be > 0",
        )?;
        check(
            nonneg(g.tibia_clearance),
            "geometry.tibia_clearance",
            g.tibia_clearance,
            "must be >= 0",
        )?;
        let s = &self.spawn;
        check(s.x.is_finite(), "spawn.x", s.x, "must be finite")?;
        check(s.y.is_finite(), "spawn.y", s.y, "must be finite")?;
        check(s.yaw.is_finite(), "spawn.yaw", s.yaw, "must be finite")?;
        check(
            nonneg(s.clearance),
            "spawn.clearance",
            s.clearance,
            "must be >= 0",
        )?;
        self.servo.validate()
    }
}

#[cfg(test)]
// Exact comparisons: the expected values are exact by construction.
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;

    #[test]
    fn defaults_validate_and_bad_values_are_named() {
        SimConfig::default().validate().unwrap();
        let mut c = SimConfig::default();
        c.contact.natural_frequency = 600.0;
        assert!(matches!(
            c.validate(),
            Err(SimError::InvalidParameter {
                name: "contact.natural_frequency",
                ..
            })
        ));
        let c = SimConfig {
            mass_matrix_refresh: 0,
            ..SimConfig::default()
        };
        assert!(matches!(
            c.validate(),
            Err(SimError::InvalidParameter {
                name: "mass_matrix_refresh",
                ..
            })
        ));
        let mut c = SimConfig::default();
        c.servo.punch = 5;
        assert!(matches!(
            c.validate(),
            Err(SimError::InvalidParameter {
                name: "servo.punch",
                ..
            })
        ));
    }

    #[test]
    fn toml_names_the_unknown_field_path() {
        let c: SimConfig = toml::from_str("physics_rate = 2000.0\n[servo]\npunch = 40").unwrap();
        assert_eq!(c.physics_rate, 2000.0);
        assert_eq!(c.servo.punch, 40);
        let e = toml::from_str::<SimConfig>("[contact]\nfriction = 1.0\nfrictoin = 2.0")
            .unwrap_err()
            .to_string();
        assert!(e.contains("frictoin"), "{e}");
    }
}
