//! The closed loop's pace: a cadence its servos can follow, and the time lost waiting at
//! touchdowns made up by longer strides, so that the body keeps the commanded speed.
//!
//! Algorithm 1 senses a touchdown by the load it puts on a servo that follows its goal. An
//! AX-12A does not follow NUKE's 98 ms tripod: the foot comes down 40 mm in 98 ms, its goal
//! up to 0.63 m/s against 0.3-0.4 m/s for the servo, so a foot meets an unknown obstacle with
//! its goal already ~10 mm below it (an overstep before any test can decide) and ends the
//! swing ~2 mm up, which the gait waits for. [`paced_gait`] lengthens the step (never
//! shortens it) so that a swing rises and falls no faster than
//! [`TouchdownConfig::vertical_speed`]; the command's body speed is kept, so the strides
//! grow. [`catch_up`] then makes up the time the gait stood still at touchdowns.

use crate::command::Twist;
use crate::gait::Gait;
use crate::leg::LegId;
use crate::touchdown::TouchdownConfig;

/// The gait the closed loop walks when `requested` is commanded with swings of `lift` m: its
/// step lengthened so that the lifting and the lowering halves of its shortest swing last at
/// least `lift / vertical_speed` each, or `requested` itself if it is slow enough already
/// (or pacing is off, or `lift` is not a usable height: the command check reports that).
pub(super) fn paced_gait(requested: &Gait, lift: f64, config: &TouchdownConfig) -> Gait {
    let Some(speed) = config.vertical_speed else {
        return *requested;
    };
    let steps = LegId::ALL
        .into_iter()
        .map(|leg| requested.swing_window(leg).length)
        .min()
        .map_or(0.0, f64::from);
    let needed = 2.0 * lift / (steps * speed);
    if needed.is_finite() && needed > requested.transition_time() {
        requested.with_transition_time(needed).unwrap_or(*requested)
    } else {
        *requested
    }
}

/// The twist the body walks at this tick, and the time it is behind its command afterwards.
///
/// `behind` (s) is the time the gait has stood still at touchdowns while a motion was
/// commanded; `waiting` whether it stands still in this tick. While it waits, `behind` grows
/// by `dt`, up to one gait cycle of `cycle_time` s (a longer wait, a foot searching a pit, is
/// not made up); otherwise the body walks `twist` × (1 + r), with r at most `share`
/// ([`TouchdownConfig::catch_up`]) and within the stride budget, of which the command uses
/// the fraction `stride` ([`crate::command::CommandLimits::stride_share`]), until `behind` is paid. A zero
/// command, or a zero `share`, clears it: a stop is not followed by a sprint.
pub(super) fn catch_up(
    behind: &mut f64,
    twist: &Twist,
    waiting: bool,
    cycle_time: f64,
    stride: f64,
    share: f64,
    dt: f64,
) -> Twist {
    if twist.is_zero() || share <= 0.0 {
        *behind = 0.0;
        return *twist;
    }
    if waiting {
        *behind = (*behind + dt).min(cycle_time);
        return *twist;
    }
    let room = if stride > 0.0 {
        1.0 / stride - 1.0
    } else {
        0.0
    };
    let r = (*behind / dt).min(share).min(room).max(0.0);
    *behind -= r * dt;
    Twist::new(
        twist.vx * (1.0 + r),
        twist.vy * (1.0 + r),
        twist.yaw_rate * (1.0 + r),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gait::GaitKind;

    fn paced(lift: f64, vertical_speed: Option<f64>, gait: GaitKind) -> Gait {
        let config = TouchdownConfig {
            vertical_speed,
            ..TouchdownConfig::default()
        };
        paced_gait(&gait.gait(), lift, &config)
    }

    #[test]
    fn a_swing_too_fast_for_the_vertical_speed_is_lengthened_to_it() {
        // NUKE's tripod swings 2 steps of 98 ms: a 40 mm lift in 98 ms, 0.41 m/s. At
        // 0.27 m/s each half needs 0.04 / 0.27 = 148 ms.
        let g = paced(0.04, Some(0.27), GaitKind::Tripod);
        assert!((g.transition_time() - 0.04 / 0.27).abs() < 1e-12);
        for leg in LegId::ALL {
            assert!((0.5 * g.swing_time(leg) * 0.27 - 0.04).abs() < 1e-12);
        }
        assert_eq!(g.steps(), GaitKind::Tripod.gait().steps());
        // The smooth ripple swings 4 steps of 65 ms: 130 ms per half, 0.31 m/s at 40 mm.
        let g = paced(0.04, Some(0.27), GaitKind::RippleSmooth);
        assert!((g.transition_time() - 0.5 * 0.04 / 0.27).abs() < 1e-12);
    }

    #[test]
    fn a_slow_enough_swing_or_pacing_off_keeps_the_commanded_gait() {
        let tripod = GaitKind::Tripod.gait();
        // 20 mm in 98 ms is 0.20 m/s.
        assert_eq!(paced(0.02, Some(0.27), GaitKind::Tripod), tripod);
        assert_eq!(paced(0.04, None, GaitKind::Tripod), tripod);
        assert_eq!(paced(0.0, Some(0.27), GaitKind::Tripod), tripod);
        assert_eq!(paced(f64::NAN, Some(0.27), GaitKind::Tripod), tripod);
    }

    #[test]
    fn time_lost_waiting_is_made_up_and_no_more() {
        let twist = Twist::new(0.04, 0.0, 0.1);
        let dt = 0.02;
        let mut behind = 0.0;
        // Three ticks waiting, then walking: the extra walked equals the time lost.
        let mut walked = 0.0;
        for _ in 0..3 {
            let t = catch_up(&mut behind, &twist, true, 0.4, 0.25, 1.0, dt);
            assert_eq!(t, twist);
        }
        assert!((behind - 0.06).abs() < 1e-12);
        for _ in 0..10 {
            let t = catch_up(&mut behind, &twist, false, 0.4, 0.25, 1.0, dt);
            assert!(t.vx <= 2.0 * twist.vx + 1e-12 && t.vx >= twist.vx);
            assert!((t.yaw_rate / t.vx - twist.yaw_rate / twist.vx).abs() < 1e-9);
            walked += t.vx * dt;
        }
        assert!(behind.abs() < 1e-12, "{behind}");
        assert!(
            (walked - twist.vx * (10.0 + 3.0) * dt).abs() < 1e-12,
            "{walked}"
        );
    }

    #[test]
    fn catching_up_stays_in_the_stride_budget_the_cycle_and_stops_with_the_command() {
        let twist = Twist::new(0.04, 0.0, 0.0);
        let dt = 0.02;
        // A command using 80 % of the stride budget may speed up by 25 % only.
        let mut behind = 0.1;
        let t = catch_up(&mut behind, &twist, false, 0.4, 0.8, 1.0, dt);
        assert!((t.vx - 0.04 * 1.25).abs() < 1e-12, "{}", t.vx);
        assert!((behind - (0.1 - 0.25 * dt)).abs() < 1e-12);
        // A long wait makes up one cycle at most.
        let mut behind = 0.0;
        for _ in 0..100 {
            catch_up(&mut behind, &twist, true, 0.4, 0.25, 1.0, dt);
        }
        assert_eq!(behind, 0.4);
        // A zero command, or catch-up off, forgets it.
        let stop = catch_up(&mut behind, &Twist::default(), false, 0.4, 0.0, 1.0, dt);
        assert_eq!((stop, behind), (Twist::default(), 0.0));
        let mut behind = 0.3;
        assert_eq!(
            catch_up(&mut behind, &twist, false, 0.4, 0.25, 0.0, dt),
            twist
        );
        assert_eq!(behind, 0.0);
    }
}
