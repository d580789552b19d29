//! Tests of the dynamic model: each names the equation it checks and asserts numbers that a
//! wrong formula would change.

mod compliance;
mod constraints;
mod deflection;
mod degenerate;
mod fixed_base;
mod identities;
mod invariance;
mod lagrangian;
mod statics;

use super::{DynamicsData, DynamicsModel, Motion, State};
use crate::leg::PerLeg;
use crate::model::HexapodModel;
use nalgebra::{SVector, Vector6};

/// A small deterministic generator (SplitMix64) for random states.
pub(super) struct Rng(u64);

impl Rng {
    pub(super) fn new(seed: u64) -> Self {
        Rng(seed)
    }

    /// Uniform in [−1, 1).
    pub(super) fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }

    pub(super) fn vector<const N: usize>(&mut self, scale: f64) -> SVector<f64, N> {
        SVector::from_fn(|_, _| scale * self.unit())
    }
}

pub(super) fn robot() -> HexapodModel {
    HexapodModel::phantomx()
}

/// A random state: joints within ±0.6 rad of the neutral stance, body tilted up to ±0.5 rad,
/// anywhere within ±1 m, rates and accelerations of walking magnitude and more.
pub(super) fn random_state(model: &HexapodModel, rng: &mut Rng) -> State {
    let neutral = SVector::<f64, 18>::from(model.neutral_joints().to_array());
    let mut body_q: Vector6<f64> = rng.vector(0.5);
    body_q[0] *= 2.0;
    body_q[1] *= 2.0;
    body_q[5] *= 6.0; // any yaw
    State {
        body: Motion {
            q: body_q,
            qd: rng.vector(1.0),
            qdd: rng.vector(4.0),
        },
        joints: Motion {
            q: neutral + rng.vector(0.6),
            qd: rng.vector(2.0),
            qdd: rng.vector(8.0),
        },
    }
}

/// The neutral stance at rest, body at `body_q`.
pub(super) fn neutral_at_rest(model: &HexapodModel, body_q: Vector6<f64>) -> State {
    State::at_rest(body_q, &model.neutral_joints())
}

pub(super) fn evaluate(model: &HexapodModel, state: &State) -> DynamicsData {
    let dm = DynamicsModel::new(model);
    let mut data = DynamicsData::new(&dm);
    data.update(&dm, state).expect("finite state");
    data
}

pub(super) fn stance(legs: [usize; 6]) -> PerLeg<bool> {
    PerLeg(legs.map(|s| s != 0))
}

/// The tripod LF, LR, RM and its complement.
pub(super) const TRIPOD_A: [usize; 6] = [1, 0, 1, 0, 1, 0];
pub(super) const TRIPOD_B: [usize; 6] = [0, 1, 0, 1, 0, 1];

/// Largest absolute entry.
pub(super) fn max_abs<const N: usize>(v: &SVector<f64, N>) -> f64 {
    v.amax()
}
