//! The immutable inputs of the dynamic model, derived once from a [`HexapodModel`].

use super::spatial::RigidInertia;
use crate::leg::{LegId, PerLeg};
use crate::model::{HexapodModel, LegModel};

/// Standard gravity (m/s²), acting along −z of the world frame (conventions; eq 55).
pub const STANDARD_GRAVITY: f64 = 9.81;

/// Geometry and inertia the recursive Newton-Euler algorithm reads: the legs' frames of
/// (38)-(40), every link's inertia about its joint-frame origin (from the URDF `<inertial>`
/// of [`HexapodModel`]) and the gravity magnitude.
///
/// This is the *Model* half of the dynamics' Model/Data split; the per-tick results live in
/// [`super::DynamicsData`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DynamicsModel {
    legs: PerLeg<LegModel>,
    body: RigidInertia,
    links: PerLeg<[RigidInertia; 3]>,
    gravity: f64,
}

impl DynamicsModel {
    /// The dynamics of `model` under [`STANDARD_GRAVITY`].
    pub fn new(model: &HexapodModel) -> Self {
        DynamicsModel {
            legs: *model.legs(),
            body: RigidInertia::from_inertial(model.body()),
            links: model
                .legs()
                .map(|l| l.links.map(|i| RigidInertia::from_inertial(&i))),
            gravity: STANDARD_GRAVITY,
        }
    }

    /// The same robot under gravity of magnitude `gravity` (m/s², along world −z); 0 turns
    /// the potential (55) off.
    pub fn with_gravity(mut self, gravity: f64) -> Self {
        self.gravity = gravity;
        self
    }

    /// Gravity magnitude (m/s²), acting along world −z.
    #[inline]
    pub fn gravity(&self) -> f64 {
        self.gravity
    }

    /// Geometry of `leg`.
    #[inline]
    pub fn leg(&self, leg: LegId) -> &LegModel {
        &self.legs[leg]
    }

    /// Inertia of the body about the body-frame origin.
    #[inline]
    pub(crate) fn body_inertia(&self) -> &RigidInertia {
        &self.body
    }

    /// Inertia of the coxa, femur and tibia links of `leg` about their joint-frame origins.
    #[inline]
    pub(crate) fn link_inertias(&self, leg: LegId) -> &[RigidInertia; 3] {
        &self.links[leg]
    }
}
