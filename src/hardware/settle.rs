//! The first half of every stop: the controller, commanded to stand (zero twist), finishes
//! the swings in progress until every leg is in stance, bounded by one gait cycle and
//! [`SETTLE_MARGIN`]; the sit-down follows. After a fault the feet are set down only if the
//! legs that must move still have working servos ([`settle_refusal`]).

use super::metered::Metered;
use super::report::SettleReport;
use crate::runtime::{Run, RunError, TickView};
use foxglove::messages::log::Level;
use hexapod_core::gait::GaitMode;
use hexapod_core::{ControllerData, LegId};
use hexapod_dxl::ServoFault;
use hexapod_dxl::config::joint_name;
use hexapod_dxl::platform::JointFault;

/// Time allowed beyond one gait cycle for the last swings to end (s).
pub const SETTLE_MARGIN: f64 = 0.5;

/// Why the feet must not be set down after `faulty` servos ended the run, if they must not:
/// a servo that missed its last read (its leg cannot be trusted to move or hold), or a
/// faulty servo on a leg in swing (that foot cannot be set down). `None`: the faulty servos
/// are all on legs in stance, which the controller holds while the others land.
pub fn settle_refusal(
    faulty: &[ServoFault],
    reads: &[Option<JointFault>; 18],
    data: &ControllerData,
) -> Option<String> {
    if let Some(k) = reads.iter().position(Option::is_some) {
        return Some(format!("{} does not answer", joint_name(k)));
    }
    faulty
        .iter()
        .find(|f| LegId::from_index(f.joint / 3).is_some_and(|l| data.leg_phase(l).is_swing()))
        .map(|f| {
            format!(
                "faulty servo {} ({}) is on a swinging leg",
                f.id,
                joint_name(f.joint)
            )
        })
}

/// Sets every foot down: ticks `run` with the standing command until the gait is standing
/// (all feet down) or `max_ticks` have passed, showing each tick to `observe`, and logs the
/// outcome (MCAP `/log`). The stop flag is not polled: the settle is bounded, and a second
/// signal ends the process.
///
/// # Errors
/// A failing tick ([`RunError`]).
pub(super) fn set_feet_down(
    run: &mut Run<Metered>,
    max_ticks: u64,
    observe: &mut impl FnMut(&TickView<'_>),
) -> Result<SettleReport, RunError> {
    let faulty = run.platform_mut().inner.servo_faults().to_vec();
    if !faulty.is_empty() {
        let reads = *run.platform_mut().inner.faults();
        if let Some(reason) = settle_refusal(&faulty, &reads, run.data()) {
            run.event(
                Level::Warning,
                &format!("stop: feet not set down before sitting: {reason}"),
            );
            return Ok(SettleReport {
                ticks: 0,
                standing: false,
                skipped: Some(reason),
            });
        }
        run.platform_mut().acknowledge_faults();
    }
    let start = run.ticks_done();
    run.stop_walking(max_ticks);
    let standing = loop {
        if run.data().gait_mode() == GaitMode::Standing {
            break true;
        }
        match run.step()? {
            Some(v) => observe(&v),
            None => break false,
        }
    };
    let ticks = run.ticks_done() - start;
    if standing {
        run.event(
            Level::Info,
            &format!("stop: every leg in stance after {ticks} ticks; sitting down"),
        );
    } else {
        let swinging: Vec<&str> = LegId::ALL
            .into_iter()
            .filter(|&l| run.data().leg_phase(l).is_swing())
            .map(LegId::name)
            .collect();
        run.event(
            Level::Warning,
            &format!(
                "stop: legs still swinging after {ticks} ticks ({}); sitting down",
                swinging.join(", ")
            ),
        );
    }
    Ok(SettleReport {
        ticks,
        standing,
        skipped: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use hexapod_core::gait::GaitKind;
    use hexapod_core::terrain::Flat;
    use hexapod_core::{
        Command, Controller, ControllerConfig, Feedback, HexapodModel, TickInput, Twist,
    };
    use hexapod_dxl::fault::FaultKind;
    use hexapod_dxl::protocol1::ErrorBits;

    /// A tripod walk ticked until some legs swing.
    fn mid_stride() -> ControllerData {
        let model = HexapodModel::phantomx();
        let controller = Controller::new(&model, ControllerConfig::default()).unwrap();
        let ground = Flat::default();
        let command = Command {
            twist: Twist::new(0.04, 0.0, 0.0),
            gait: GaitKind::Tripod.gait(),
            ..Command::default()
        };
        let mut data = controller.init(&command, &ground).unwrap();
        for _ in 0..5 {
            let feedback = Feedback {
                position: data.joints().to_array(),
                ..Feedback::default()
            };
            let input = TickInput {
                command: &command,
                feedback: &feedback,
                terrain: &ground,
                dt: 0.02,
            };
            controller.tick(&mut data, &input).unwrap();
        }
        data
    }

    fn alarm_on(joint: usize) -> ServoFault {
        ServoFault {
            joint,
            id: 1,
            kind: FaultKind::Alarm(ErrorBits(ErrorBits::OVERHEATING)),
        }
    }

    #[test]
    fn feet_are_set_down_only_if_no_faulty_servo_must_move_and_all_answer() {
        let data = mid_stride();
        let (swinging, standing): (Vec<LegId>, Vec<LegId>) = LegId::ALL
            .into_iter()
            .partition(|&l| data.leg_phase(l).is_swing());
        assert_eq!(
            (swinging.len(), standing.len()),
            (3, 3),
            "a tripod mid-stride"
        );
        let ok = [None; 18];
        // A faulty femur on a leg in stance: the swinging legs still land.
        let femur = |l: LegId| 3 * l.index() + 1;
        assert_eq!(
            settle_refusal(&[alarm_on(femur(standing[0]))], &ok, &data),
            None
        );
        // On a swinging leg: that foot cannot be set down.
        let why = settle_refusal(&[alarm_on(femur(swinging[0]))], &ok, &data).unwrap();
        assert!(why.contains("is on a swinging leg"), "{why}");
        assert!(why.contains(&joint_name(femur(swinging[0]))), "{why}");
        // A servo that missed its read, wherever it is.
        let mut missed = ok;
        missed[femur(standing[1])] = Some(JointFault::Timeout);
        let why = settle_refusal(&[alarm_on(femur(standing[0]))], &missed, &data).unwrap();
        assert_eq!(
            why,
            format!("{} does not answer", joint_name(femur(standing[1])))
        );
    }
}
