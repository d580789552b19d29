//! Closed-loop touchdown sensing, paper §IV and Algorithm 1: legs that sense the ground by
//! comparing the dynamic model's torques with the servos' sensed load, so that they neither
//! hang (terrain lower than believed) nor overstep (terrain higher than believed).
//!
//! # What [`ClosedLoop`] does each tick (with `ControllerConfig::touchdown = Some(..)`)
//! 1. **Estimate** (Algorithm 1, line 1): X_a from the measured joint angles and rates,
//!    X_b from the controller's own body pose T_gb (no IMU: the paper builds X_b "from
//!    Q_body,i"), its rate by finite difference; τ_a, τ_b (56)-(57) by
//!    [`crate::dynamics::DynamicsData::update`].
//! 2. **Test** (lines 3-8), for every leg in the lowering part of its swing
//!    (progress ≥ [`TouchdownConfig::start_progress`]): the hypothetical touchdown of (53)
//!    with ip_leg = 1 ([`crate::dynamics::DynamicsData::touchdown`]; or, with
//!    [`TouchdownConfig::stance_forces`] `compliant`, the share the AX-12A springs give the
//!    leg, [`crate::dynamics::DynamicsData::compliant_torques`]) and the swing torques
//!    τ_a are the two hypotheses ([`Hypotheses`]); [`correspondence`] scores the sensed load
//!    against them (a log-likelihood ratio) and a [`ContactTrigger`] (Page's CUSUM with
//!    [`TouchdownConfig::threshold`], each tick clipped so that at least
//!    [`TouchdownConfig::min_ticks`] are needed) turns the scores into a decision. Where
//!    contact is expected (a foot waiting at its planned touchdown and measured near the
//!    believed ground, [`TouchdownConfig::expects_contact`]) the lower
//!    [`TouchdownConfig::ground_threshold`] lets one tick decide. A searching foot seated
//!    on level believed ground ([`TouchdownConfig::seated`]: it stopped where the plan
//!    expects the ground, within a millimetre) is declared in one tick unless its load
//!    speaks against it ([`TouchdownConfig::seat_threshold`], a negative log-likelihood
//!    ratio: the prior favours contact there), and only the plain test releases it.
//! 3. **Stop** (lines 9-12): on contact the leg's endpoint becomes FK of its measured angles
//!    (38)-(40), placed in the world by T_gb (the contact point); the foot stays there (as a
//!    pushing foot does) until the gait lands it, and the push starts from there. Its goal
//!    height is the contact point's lowered by the compliance sag the stance legs show; a
//!    contact within half a [`TouchdownConfig::step`] of the believed ground (above level
//!    ground, within [`TouchdownConfig::snap_above`]: mostly a shin on an edge) is held on the
//!    believed ground (judged by height, not time: the servos lag; the controller's `hold`
//!    documents why); where the believed ground slopes, only one within
//!    [`TouchdownConfig::slope_snap`] (there a small height error is a misplaced terrain,
//!    which step 6 learns only from feet held where they were sensed). This is the
//!    overstepping case: the foot stops on the unmodelled obstacle. With
//!    [`TouchdownConfig::leash`] a lowering goal may lead the measured foot down by at most
//!    the leash, so that a foot stopped early is not pushed past the ground meanwhile.
//! 4. **Lower** (lines 13-14): a leg whose swing is over without contact does not land.
//!    The gait waits (its clock and the body stand still; with
//!    [`TouchdownConfig::wait_walk`] the body walks on through the first part of a wait
//!    at the planned touchdowns) while the foot is lowered below
//!    its planned touchdown by [`TouchdownConfig::step`] (a ramp at
//!    [`TouchdownConfig::search_speed`]) each time the leg has stopped
//!    (joint speeds under [`TouchdownConfig::stop_speed`], position errors under
//!    [`TouchdownConfig::stop_error`]), until contact is sensed, down to
//!    [`TouchdownConfig::max_depth`]. This is the hanging case. A leg that stalls (neither
//!    stops nor senses contact within [`TouchdownConfig::step_timeout`]) is taken as in
//!    contact; a leg that reaches the depth limit lands where it is. Both are counted
//!    ([`TouchdownCounts`]).
//!
//!    The gait itself walks at a pace its servos follow: with
//!    [`TouchdownConfig::vertical_speed`] its step is lengthened so that a swing rises and
//!    falls no faster than that (the body keeps the commanded speed, so the strides grow),
//!    and with [`TouchdownConfig::catch_up`] the time it stood still waiting is made up by
//!    longer strides afterwards, so the body walks the commanded distance.
//! 5. **Release**: a held foot keeps being tested until the gait lands it; if the evidence
//!    turns against contact (the CUSUM that declared it, with the hypotheses swapped), its
//!    support gave way (it was stopped on an edge and slid off) and it is released to lower
//!    again: along its planned swing, or, if the swing is over, searching from the planned
//!    touchdown at once, so that the gait never lands a released foot unsupported. A
//!    foot is released at most once per swing: its next contact is final, so that two feet
//!    sharing the load cannot release each other in turn while the gait waits.
//! 6. **Follow the ground**: the believed terrain is raised by the median height of the
//!    stance feet above it ([`ClosedLoopData::ground_offset`], followed at the body speed
//!    limit); the controller's terrain fit Q_ter then keeps the body SP_z above that ground,
//!    and swings plan their touchdowns on it.
//!    Re-reading each touchdown by FK re-bases the feet; without this the body would ride
//!    up or sink with the sensing errors step after step, and a terrain mismodelled by a
//!    constant offset would make every touchdown a search. The median ignores one foot on
//!    an obstacle. Where the believed terrain slopes, the feet also tell where it really is:
//!    a drifting odometry or a misplaced map puts a ramp's start elsewhere than the feet
//!    find it, so the ground is off by a different amount under each foot, which no height
//!    offset can express and which tilts the body. A Gauss-Newton step per tick on the
//!    stance feet's residuals, with a prior and robust weights, learns that planar
//!    misplacement ([`ClosedLoopData::ground_shift`] and
//!    [`ClosedLoopData::ground_yaw`], terrain-aided odometry; zero on flat terrain),
//!    and everything is planned on the moved terrain ([`crate::terrain::Displaced`],
//!    [`ClosedLoopData::believed_ground`]). Measured on the paper's ramp (10 seeds,
//!    `docs/results.md`): max tilt mean / worst 0.80° / 1.13° with it, 1.77° / 2.18° without,
//!    2.00° / 2.51° for stock.
//!
//! 7. **Estimate**: beside the contact state the motion follows, each leg carries the
//!    estimate that its foot touches ([`LegTouchdown::touching`]), which is what a log, a
//!    state estimator or `hexapod experiment paper`'s detection score reads. It is the hold,
//!    except that (a) one tick of upright load over
//!    [`TouchdownConfig::impact_threshold`] says a lowering foot touches before the plain
//!    test holds it (holding on that tick costs tilt: a foot that struck an edge slides off
//!    in stance), (b) a horizontal load over [`TouchdownConfig::side_force`] says a foot
//!    touches an obstacle's side, which the hold must not take for ground, and (c) a held
//!    foot measured more than [`TouchdownConfig::arrival_band`] above its hold point does
//!    not touch yet (mostly a shin on an edge carries the leg while the foot hangs beside it).
//!
//! A leg whose feedback is invalid in a tick (lost servo) is not tested: it swings and lands
//! open loop, as the stock controller does.
//!
//! # The correspondence test and its parameters
//! The paper leaves the "sensible correspondence" of line 8 open (§IV names no test). A foot
//! force f changes the servo torques of its leg by −Jᵀf, so the sensed torques minus the
//! swing torques estimate the force the ground exerts on the foot. Its tangential part is
//! friction, which the minimum-norm forces of (53) do not predict (in the simulator a
//! standing PhantomX locks in ~1.4 N of inward friction per foot, enough to flip the sign
//! of the tibia torque), so it is left free; the test compares the supporting (vertical)
//! part with 0 (swing) and with the share (53) predicts (contact). Per joint j the sensed
//! load is the true torque plus Gaussian noise of variance σ_j² = σ_load² + (ε·|τ_j|)²:
//! σ_load ([`TouchdownConfig::load_noise`]) is the reading noise of Present Load, ε
//! ([`TouchdownConfig::model_error`]) the relative error of the model (friction, backlash,
//! inertia). The log-likelihood ratio llr of "touched down" against "in the air" is
//! positive exactly when the foot carries more than half its predicted support
//! ([`Evidence::load_fraction`]). CUSUM accumulates llr over ticks, floored at zero, and
//! declares contact above the threshold h: a firm contact within `min_ticks` ticks, a soft
//! one over several, and a noisy tick neither triggers nor resets it. The clip matters on
//! the real servo and in the simulator alike: a lowering leg that brakes hard shows a load
//! spike (the model has no joint accelerations) that one tick can mistake for contact.
//!
//! Tuning: run `cargo run --release --example touchdown_probe -- <scenario> <leg>` (it prints
//! llr, the load fraction and the separation of the hypotheses per tick) on flat ground.
//! In the air llr should stay well below 0 and at touchdown jump above h. σ_load sets how
//! strongly one reading counts: too small and noise alone climbs over h (false touchdowns
//! in mid-air), too large and contact is declared late (feet pressed deeper, the gait
//! waits longer). h trades the delay for false alarms (for independent ticks, ln of the
//! mean time between false alarms in ticks is about h). A separation below ~2 means the
//! leg cannot feel its share of the weight (a stretched leg): it is not decided by this
//! leg's test but by the search depth limit.
//!
//! The model torques are those of point feet at the foot-frame origin; a spherical foot
//! touches one radius lower. For the nearly vertical contact forces of a walking robot the
//! moment arm about the (horizontal) femur and tibia axes is the same, so the difference is
//! neglected.

mod closed_loop;
mod config;
mod correspondence;
mod leg_state;

pub(crate) use closed_loop::Tick;
pub use closed_loop::{ClosedLoop, ClosedLoopData};
pub use config::{SLOPE_SNAP_GRADIENT, TouchdownConfig, TouchdownConfigError};
pub use correspondence::{ContactTrigger, Evidence, Hypotheses, correspondence};
pub use leg_state::{FootContact, LegTouchdown, TouchdownCounts};
