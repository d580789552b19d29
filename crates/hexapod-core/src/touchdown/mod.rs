//! Closed-loop touchdown sensing, paper §IV and Algorithm 1: legs that sense the ground by
//! comparing the dynamic model's torques with the servos' sensed load, so that they neither
//! hang (terrain lower than believed) nor overstep (terrain higher than believed).
//!
//! # What the controller does each tick (with `ControllerConfig::touchdown = Some(..)`)
//! 1. **Estimate** (Algorithm 1, line 1): X_a from the measured joint angles and rates,
//!    X_b from the controller's own body pose T_gb (no IMU: the paper builds X_b "from
//!    Q_body,i"), its rate by finite difference; τ_a, τ_b (56)-(57) by
//!    [`crate::dynamics::DynamicsData::update`].
//! 2. **Test** (lines 3-8), for every leg in the lowering part of its swing
//!    (progress ≥ [`TouchdownConfig::start_progress`]): the hypothetical touchdown torques
//!    τ(ip_leg = 1) of (53) ([`crate::dynamics::DynamicsData::touchdown`]) and the swing
//!    torques τ_a are compared with the sensed load by [`correspondence`], a Gaussian
//!    log-likelihood ratio between the two hypotheses; a [`ContactTrigger`] (Schmitt trigger
//!    with [`TouchdownConfig::enter`] / [`TouchdownConfig::exit`] and
//!    [`TouchdownConfig::confirm_ticks`]) turns it into a decision.
//! 3. **Stop** (lines 9-12): on contact the leg's endpoint becomes FK of its measured angles
//!    (38)-(40), placed in the world by T_gb; the foot stays at that world point (as a
//!    pushing foot does) until the gait lands it, and the push starts from there. This is
//!    the overstepping case: the foot stops on the unmodelled obstacle.
//! 4. **Lower** (lines 13-14): a leg whose swing is over without contact does not land.
//!    The gait waits (its clock and the body stand still) while the foot is lowered below
//!    its planned touchdown by [`TouchdownConfig::step`] each time the leg has stopped
//!    (joint speeds under [`TouchdownConfig::stop_speed`], position errors under
//!    [`TouchdownConfig::stop_error`]), until contact is sensed, down to
//!    [`TouchdownConfig::max_depth`]. This is the hanging case. A leg that stalls (neither
//!    stops nor senses contact within [`TouchdownConfig::step_timeout`]) is taken as in
//!    contact; a leg that reaches the depth limit lands where it is. Both are counted
//!    ([`TouchdownCounts`]).
//!
//! A leg whose feedback is invalid in a tick (lost servo) is not tested: it swings and lands
//! open loop, as the stock controller does.
//!
//! # The correspondence test and its parameters
//! The paper leaves the "sensible correspondence" of line 8 open (reading notes). Here, per
//! joint j of the lowering leg, the sensed load is modelled as the true torque plus Gaussian
//! noise of variance σ_j² = σ_load² + (ε·|τ_j|)²: σ_load ([`TouchdownConfig::load_noise`])
//! is the reading noise of Present Load, ε ([`TouchdownConfig::model_error`]) the relative
//! error of the model (friction, backlash, inertia errors). The log-likelihood ratio of
//! "touched down" against "in the air" is then llr = ΔᵀW(r − Δ/2) with Δ the difference of
//! the two hypotheses' torques, r the sensed minus the swing torques and W = Σ⁻¹; it is
//! positive exactly when the leg carries more than half the load the model predicts for it
//! (see [`Evidence::load_fraction`]).
//!
//! Tuning: log a walk on flat ground (the MCAP `/legs` topic carries the evidence) and look
//! at llr during the lowering part. σ_load sets how strongly one reading counts: too small
//! and the noise alone crosses `enter` (false touchdowns in mid-air), too large and contact
//! is sensed late (feet pressed deeper into the ground). `enter` trades detection delay for
//! false alarms; `exit` below `enter` keeps single noisy ticks from resetting the evidence;
//! `confirm_ticks` × the control period is the shortest contact accepted. At 50 Hz the
//! defaults sense a PhantomX foot within two ticks of it taking half its share of the body
//! weight.
//!
//! The model torques are those of point feet at the foot-frame origin; a spherical foot
//! touches one radius lower. For the nearly vertical contact forces of a walking robot the
//! moment arm about the (horizontal) femur and tibia axes is the same, so the difference is
//! neglected.

mod config;
mod correspondence;
mod leg_state;

pub use config::{TouchdownConfig, TouchdownConfigError};
pub use correspondence::{ContactTrigger, Evidence, correspondence};
pub use leg_state::{FootContact, LegTouchdown, TouchdownCounts};
