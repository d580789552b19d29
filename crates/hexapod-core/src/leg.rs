//! Leg and joint identities, and per-leg containers, in the order of the conventions:
//! LF, LM, LR, RF, RM, RR; coxa (θ), femur (φ), tibia (ψ).

use core::fmt;
use core::ops::{Index, IndexMut};
use core::str::FromStr;

/// One of the six legs, in the fixed order LF, LM, LR, RF, RM, RR (indices 0..5).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum LegId {
    /// Left front.
    LF = 0,
    /// Left middle.
    LM = 1,
    /// Left rear.
    LR = 2,
    /// Right front.
    RF = 3,
    /// Right middle.
    RM = 4,
    /// Right rear.
    RR = 5,
}

impl LegId {
    /// All legs in index order.
    pub const ALL: [LegId; 6] = [
        LegId::LF,
        LegId::LM,
        LegId::LR,
        LegId::RF,
        LegId::RM,
        LegId::RR,
    ];

    /// Index 0..5 of this leg in every per-leg array and 18-vector.
    #[inline]
    pub const fn index(self) -> usize {
        self as usize
    }

    /// The leg at `index` (0..5), or `None`.
    pub const fn from_index(index: usize) -> Option<LegId> {
        if index < 6 {
            Some(LegId::ALL[index])
        } else {
            None
        }
    }

    /// Lower-case name used as the URDF prefix (`lf`, `lm`, ...).
    pub const fn name(self) -> &'static str {
        match self {
            LegId::LF => "lf",
            LegId::LM => "lm",
            LegId::LR => "lr",
            LegId::RF => "rf",
            LegId::RM => "rm",
            LegId::RR => "rr",
        }
    }

    /// True for the left legs (LF, LM, LR).
    pub const fn is_left(self) -> bool {
        (self as usize) < 3
    }

    /// The legs beside this one on the same side and across the body (front-front,
    /// middle-middle, rear-rear): the legs whose simultaneous swing the gait validation
    /// treats as adjacent.
    pub const fn neighbours(self) -> [Option<LegId>; 3] {
        use LegId::*;
        match self {
            LF => [Some(LM), Some(RF), None],
            LM => [Some(LF), Some(LR), Some(RM)],
            LR => [Some(LM), Some(RR), None],
            RF => [Some(RM), Some(LF), None],
            RM => [Some(RF), Some(RR), Some(LM)],
            RR => [Some(RM), Some(LR), None],
        }
    }
}

impl fmt::Display for LegId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Error of parsing a [`LegId`] or [`Joint`] from text.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown {what}: expected one of {expected}")]
pub struct ParseNameError {
    /// What was being parsed ("leg" or "joint").
    pub what: &'static str,
    /// The accepted names.
    pub expected: &'static str,
}

impl FromStr for LegId {
    type Err = ParseNameError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        LegId::ALL
            .into_iter()
            .find(|l| s.eq_ignore_ascii_case(l.name()))
            .ok_or(ParseNameError {
                what: "leg",
                expected: "lf, lm, lr, rf, rm, rr",
            })
    }
}

/// One of the three joints of a leg.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum Joint {
    /// Coxa, angle θ about the body z axis.
    Coxa = 0,
    /// Femur, angle φ (positive turns the femur down).
    Femur = 1,
    /// Tibia, angle ψ relative to the femur (positive bends the tibia down).
    Tibia = 2,
}

impl Joint {
    /// All joints in leg order.
    pub const ALL: [Joint; 3] = [Joint::Coxa, Joint::Femur, Joint::Tibia];

    /// Index 0..2 within a leg.
    #[inline]
    pub const fn index(self) -> usize {
        self as usize
    }

    /// Lower-case name used in URDF joint names (`coxa`, `femur`, `tibia`).
    pub const fn name(self) -> &'static str {
        match self {
            Joint::Coxa => "coxa",
            Joint::Femur => "femur",
            Joint::Tibia => "tibia",
        }
    }
}

impl fmt::Display for Joint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Joint {
    type Err = ParseNameError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Joint::ALL
            .into_iter()
            .find(|j| s.eq_ignore_ascii_case(j.name()))
            .ok_or(ParseNameError {
                what: "joint",
                expected: "coxa, femur, tibia",
            })
    }
}

/// The three joint angles of one leg (radians), eq (36): X_a,l = [θ, φ, ψ].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JointAngles {
    /// Coxa angle θ (rad), relative to the mount angle ε.
    pub theta: f64,
    /// Femur angle φ (rad), zero with the femur horizontal, positive down.
    pub phi: f64,
    /// Tibia angle ψ (rad), zero with the tibia in line with the femur, positive down.
    pub psi: f64,
}

impl JointAngles {
    /// Angles from θ, φ, ψ (rad).
    pub const fn new(theta: f64, phi: f64, psi: f64) -> Self {
        JointAngles { theta, phi, psi }
    }

    /// As an array [θ, φ, ψ].
    pub const fn to_array(self) -> [f64; 3] {
        [self.theta, self.phi, self.psi]
    }

    /// From an array [θ, φ, ψ].
    pub const fn from_array(a: [f64; 3]) -> Self {
        JointAngles::new(a[0], a[1], a[2])
    }

    /// The angle of `joint`.
    pub const fn get(self, joint: Joint) -> f64 {
        match joint {
            Joint::Coxa => self.theta,
            Joint::Femur => self.phi,
            Joint::Tibia => self.psi,
        }
    }

    /// True if all three angles are finite.
    pub fn is_finite(self) -> bool {
        self.theta.is_finite() && self.phi.is_finite() && self.psi.is_finite()
    }
}

/// One value per leg, indexed by [`LegId`] (order LF, LM, LR, RF, RM, RR).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PerLeg<T>(pub [T; 6]);

impl<T> PerLeg<T> {
    /// Builds the container by calling `f` for each leg in order.
    pub fn from_fn(mut f: impl FnMut(LegId) -> T) -> Self {
        PerLeg(core::array::from_fn(|i| f(LegId::ALL[i])))
    }

    /// Maps every element.
    pub fn map<U>(self, f: impl FnMut(T) -> U) -> PerLeg<U> {
        PerLeg(self.0.map(f))
    }

    /// Iterates over (leg, value) pairs in leg order.
    pub fn iter(&self) -> impl Iterator<Item = (LegId, &T)> {
        LegId::ALL.into_iter().zip(self.0.iter())
    }

    /// Iterates mutably over (leg, value) pairs in leg order.
    pub fn iter_mut(&mut self) -> impl Iterator<Item = (LegId, &mut T)> {
        LegId::ALL.into_iter().zip(self.0.iter_mut())
    }
}

impl<T> Index<LegId> for PerLeg<T> {
    type Output = T;
    #[inline]
    fn index(&self, leg: LegId) -> &T {
        &self.0[leg.index()]
    }
}

impl<T> IndexMut<LegId> for PerLeg<T> {
    #[inline]
    fn index_mut(&mut self, leg: LegId) -> &mut T {
        &mut self.0[leg.index()]
    }
}

impl PerLeg<JointAngles> {
    /// The 18-vector of joint angles, leg-major: [θ_LF, φ_LF, ψ_LF, θ_LM, ...] (rad).
    pub fn to_array(&self) -> [f64; 18] {
        core::array::from_fn(|k| self.0[k / 3].to_array()[k % 3])
    }

    /// From a leg-major 18-vector (rad).
    pub fn from_array(q: &[f64; 18]) -> Self {
        PerLeg::from_fn(|leg| {
            let i = 3 * leg.index();
            JointAngles::new(q[i], q[i + 1], q[i + 2])
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn leg_order_and_names_follow_the_conventions() {
        let names: [&str; 6] = LegId::ALL.map(LegId::name);
        assert_eq!(names, ["lf", "lm", "lr", "rf", "rm", "rr"]);
        for (i, leg) in LegId::ALL.into_iter().enumerate() {
            assert_eq!(leg.index(), i);
            assert_eq!(LegId::from_index(i), Some(leg));
            assert_eq!(leg.name().parse::<LegId>(), Ok(leg));
        }
        assert_eq!(LegId::from_index(6), None);
        assert!("xx".parse::<LegId>().is_err());
        assert_eq!("RF".parse::<LegId>(), Ok(LegId::RF));
    }

    #[test]
    fn eighteen_vector_is_leg_major() {
        let q: [f64; 18] = core::array::from_fn(|k| k as f64);
        let legs = PerLeg::from_array(&q);
        assert_eq!(legs[LegId::LM], JointAngles::new(3.0, 4.0, 5.0));
        assert_eq!(legs[LegId::RR].psi, 17.0);
        assert_eq!(legs.to_array(), q);
    }

    #[test]
    fn neighbours_are_symmetric() {
        for leg in LegId::ALL {
            for n in leg.neighbours().into_iter().flatten() {
                assert!(n.neighbours().contains(&Some(leg)), "{leg} - {n}");
            }
        }
    }
}
