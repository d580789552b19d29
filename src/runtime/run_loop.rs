//! The one run loop.

use super::teleop::Teleop;
use super::{DriftedTerrain, Metrics, MetricsReport, Observe, OdometryDrift};
use crate::recorder::{Recorder, RecorderError, Snapshot};
use hexapod_core::command::Saturation;
use hexapod_core::gait::{LegPhase, SwingPart};
use hexapod_core::{
    Command, Controller, ControllerData, ControllerError, Feedback, LegId, Platform, Terrain,
    TickInput, Twist,
};
use std::fmt::Display;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// Why a run stopped with an error. The recorder, if any, has still been finished.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The controller refused a tick or could not start.
    #[error("controller at t = {time:.3} s: {source}")]
    Controller {
        /// Run time (s).
        time: f64,
        /// The controller's error.
        #[source]
        source: ControllerError,
    },
    /// The platform failed (simulation error, bus error).
    #[error("platform at t = {time:.3} s: {message}")]
    Platform {
        /// Run time (s).
        time: f64,
        /// The platform's error.
        message: String,
    },
    /// The log could not be written.
    #[error(transparent)]
    Recorder(#[from] RecorderError),
}

impl RunError {
    /// The failing part, one word: `controller`, `platform` or `log` (the CLI's JSON error
    /// `kind`, Python's `SimulationError.part`).
    pub fn kind(&self) -> &'static str {
        match self {
            RunError::Controller { .. } => "controller",
            RunError::Platform { .. } => "platform",
            RunError::Recorder(_) => "log",
        }
    }

    /// The run time of the failure (s), where the run was ticking.
    pub fn time(&self) -> Option<f64> {
        match self {
            RunError::Controller { time, .. } | RunError::Platform { time, .. } => Some(*time),
            RunError::Recorder(_) => None,
        }
    }
}

/// The terrain a run's controller believes in, shared with whoever built it (a scenario, a
/// test) and movable to another thread with the run.
pub type SharedTerrain = Arc<dyn Terrain + Send + Sync>;

/// Everything a run joins. The run owns it (the terrain shared), so a run can be kept and
/// stepped on any thread ([`Run`] is `Send` when its platform is).
pub struct RunParts<P> {
    /// The controller (with its robot model and terrain fit).
    pub controller: Controller,
    /// What the controller believes the terrain is.
    pub believed: SharedTerrain,
    /// The walking command.
    pub walk: Command,
    /// Standing time before walking (s).
    pub start: f64,
    /// Time at which the robot is told to stop (s), if any.
    pub stop: Option<f64>,
    /// Run length (s).
    pub duration: f64,
    /// Control rate (Hz).
    pub control_rate: f64,
    /// The controller's odometry drift, applied to `believed` each tick (zero: none).
    pub drift: OdometryDrift,
    /// The platform.
    pub platform: P,
    /// The log, if one is written.
    pub recorder: Option<Recorder>,
}

/// `walk` standing still: its gait, pose and lift height, zero twist.
fn standing(walk: &Command) -> Command {
    Command {
        twist: Twist::default(),
        ..*walk
    }
}

impl<P> RunParts<P> {
    /// The controller's data a run of these parts starts from ([`Run::new`]): standing on
    /// the believed terrain at time 0. Its targets are the pose a robot must be in before
    /// the run's first tick.
    ///
    /// # Errors
    /// [`ControllerError`] if the controller cannot start.
    pub fn initial_data(&self) -> Result<ControllerData, ControllerError> {
        let now = &DriftedTerrain::at(self.believed.as_ref(), &self.drift, 0.0);
        self.controller.init(&standing(&self.walk), now)
    }
}

/// The result of a run.
pub struct RunOutcome<P> {
    /// The metrics (all zero but time and counts where the platform knows no truth).
    pub metrics: MetricsReport,
    /// The platform, for inspection after the run.
    pub platform: P,
    /// The controller's final data.
    pub data: ControllerData,
    /// The finished log.
    pub log: Option<PathBuf>,
    /// True if the run was stopped early by the stop flag (Ctrl-C).
    pub interrupted: bool,
    /// Why the platform asked the run to stop early ([`Observe::fault`]), if it did.
    pub fault: Option<String>,
    /// Control ticks run.
    pub ticks: u64,
    /// The command parts the controller saturated at its limits in any tick (the gait's
    /// speed, yaw rate and stride per push; pose and lift height): the robot executed less
    /// than it was commanded. Each part's first saturation is also a `/log` warning.
    pub saturated: Saturation,
}

/// Adds the tick's saturated command parts to `saturated`; a part saturated for the first
/// time in the run is a `/log` warning with the commanded and the executed twist.
fn report_saturation(
    saturated: &mut Saturation,
    data: &ControllerData,
    command: &Command,
    time: f64,
    recorder: Option<&mut Recorder>,
) {
    let now = *data.saturation();
    let all = saturated.union(&now);
    if all == *saturated {
        return;
    }
    if let Some(rec) = recorder {
        let parts: Vec<&str> = now
            .names()
            .filter(|n| !saturated.names().any(|m| m == *n))
            .collect();
        let (c, e) = (&command.twist, data.twist());
        let message = format!(
            "command saturated at the controller's limits ({}): commanded vx {:.3} m/s, vy \
             {:.3} m/s, yaw rate {:.3} rad/s; executing vx {:.3}, vy {:.3}, yaw rate {:.3}",
            parts.join(", "),
            c.vx,
            c.vy,
            c.yaw_rate,
            e.vx,
            e.vy,
            e.yaw_rate
        );
        rec.event(time, foxglove::messages::log::Level::Warning, &message);
    }
    *saturated = all;
}

fn leg_telemetry(data: &ControllerData) -> ([f64; 6], [bool; 6], [bool; 6]) {
    let mut phase = [0.0; 6];
    let mut swing = [false; 6];
    let mut lowering = [false; 6];
    for leg in LegId::ALL {
        if let LegPhase::Swing(s) = data.leg_phase(leg) {
            let i = leg.index();
            phase[i] = s.progress();
            swing[i] = true;
            lowering[i] = s.part() == SwingPart::Lowering;
        }
    }
    (phase, swing, lowering)
}

/// What the observer of a run sees after each tick.
pub struct TickView<'a> {
    /// Run time at the end of the tick (s).
    pub time: f64,
    /// The platform's truth, if it knows it.
    pub truth: Option<&'a super::Truth>,
    /// The feedback the tick consumed.
    pub feedback: &'a Feedback,
    /// The controller's data after the tick.
    pub data: &'a ControllerData,
    /// The dynamic model's joint torques (N·m, leg-major, eq (53)), if the loop computed
    /// them this tick.
    pub model_torque: Option<&'a [f64; 18]>,
}

/// A run in progress, one control tick per [`Run::step`]: the steppable form of [`run`]
/// (scripting, Python bindings). [`Run::finish`] ends it and finishes the log; dropping an
/// unfinished run finishes the log too (the recorder's `Drop`).
pub struct Run<P> {
    controller: Controller,
    believed: SharedTerrain,
    drift: OdometryDrift,
    walk: Command,
    stand: Command,
    start: f64,
    stop_time: Option<f64>,
    dt: f64,
    ticks: u64,
    platform: P,
    recorder: Option<Recorder>,
    data: ControllerData,
    metrics: Metrics,
    wall: Instant,
    interrupted: bool,
    fault: Option<String>,
    /// Set by a fault or an error: no more ticks.
    over: bool,
    done: u64,
    feedback: Feedback,
    truth: Option<super::Truth>,
    model_torque: Option<[f64; 18]>,
    /// The live command replacing the schedule, if any.
    teleop: Option<Teleop>,
    /// The command parts saturated so far.
    saturated: Saturation,
}

impl<P> Run<P>
where
    P: Platform + Observe,
    P::Error: Display,
{
    /// Starts a run of `parts`: the controller stands on the terrain fit of its start.
    ///
    /// # Errors
    /// [`RunError::Controller`] if the controller cannot start (the log is finished by the
    /// recorder's `Drop`).
    pub fn new(parts: RunParts<P>) -> Result<Self, RunError> {
        let data = parts
            .initial_data()
            .map_err(|source| RunError::Controller { time: 0.0, source })?;
        let RunParts {
            controller,
            believed,
            walk,
            start,
            stop: stop_time,
            duration,
            control_rate,
            drift,
            platform,
            recorder,
        } = parts;
        let dt = 1.0 / control_rate;
        let stand = standing(&walk);
        Ok(Run {
            controller,
            believed,
            drift,
            walk,
            stand,
            start,
            stop_time,
            dt,
            ticks: (duration * control_rate).round() as u64,
            platform,
            recorder,
            data,
            metrics: Metrics::default(),
            wall: Instant::now(),
            interrupted: false,
            fault: None,
            over: false,
            done: 0,
            feedback: Feedback::default(),
            truth: None,
            model_torque: None,
            teleop: None,
            saturated: Saturation::default(),
        })
    }

    /// Runs one control tick; `None` once the run is over (its duration reached, a platform
    /// fault ([`Observe::fault`]) or an earlier error).
    ///
    /// # Errors
    /// [`RunError`] naming the failing part and the time; the run is then over.
    pub fn step(&mut self) -> Result<Option<TickView<'_>>, RunError> {
        if self.is_over() {
            return Ok(None);
        }
        match self.tick() {
            Ok(true) => Ok(Some(self.view())),
            Ok(false) => Ok(None),
            Err(e) => {
                self.over = true;
                Err(e)
            }
        }
    }

    /// True once no tick is left to run.
    pub fn is_over(&self) -> bool {
        self.over || self.done >= self.ticks
    }

    /// Marks the run as stopped early (the stop flag of [`run`], Ctrl-C): no more ticks.
    pub fn interrupt(&mut self) {
        if !self.is_over() {
            self.interrupted = true;
            self.over = true;
        }
    }

    /// Ends the walk now: from the next tick on the controller is commanded to stand (zero
    /// twist), for at most `max_ticks` more ticks. Resumes a run that the stop flag or a
    /// platform fault ended ([`RunOutcome::interrupted`] and [`RunOutcome::fault`] still say
    /// why); a platform that still reports its fault ends it again at the next read.
    pub fn stop_walking(&mut self, max_ticks: u64) {
        let now = self.done as f64 * self.dt;
        self.stop_time = Some(self.stop_time.map_or(now, |s| s.min(now)));
        self.ticks = self.done + max_ticks;
        self.over = false;
    }

    /// Replaces the command schedule by `teleop`: from the next tick on the robot walks
    /// with the teleop twist (the scenario's gait, pose and lift height kept) from the start,
    /// until [`Run::stop_walking`]; zero while no fresh message is there (the deadman).
    pub fn set_teleop(&mut self, teleop: Teleop) {
        self.teleop = Some(teleop);
    }

    /// The command parts the controller saturated at its limits so far
    /// ([`RunOutcome::saturated`]).
    pub fn saturated(&self) -> Saturation {
        self.saturated
    }

    /// Logs `message` (MCAP `/log`) at the present run time, if the run keeps a log.
    pub fn event(&mut self, level: foxglove::messages::log::Level, message: &str) {
        let time = self.done as f64 * self.dt;
        if let Some(rec) = self.recorder.as_mut() {
            rec.event(time, level, message);
        }
    }

    /// Steps the run until it is over or `stop` is raised (then [`Run::interrupt`]),
    /// showing each tick to `observe`: the loop of [`run`].
    ///
    /// # Errors
    /// [`RunError`] naming the failing part and the time; the run is then over.
    pub fn drive(
        &mut self,
        stop: &AtomicBool,
        mut observe: impl FnMut(&TickView<'_>),
    ) -> Result<(), RunError> {
        loop {
            if self.is_over() {
                return Ok(());
            }
            if stop.load(Ordering::Relaxed) {
                self.interrupt();
                return Ok(());
            }
            match self.step()? {
                Some(view) => observe(&view),
                None => return Ok(()),
            }
        }
    }

    /// The platform, e.g. to inspect or reconfigure it between ticks.
    pub fn platform_mut(&mut self) -> &mut P {
        &mut self.platform
    }

    /// Control ticks run so far.
    pub fn ticks_done(&self) -> u64 {
        self.done
    }

    /// Control ticks the duration asks for.
    pub fn ticks_total(&self) -> u64 {
        self.ticks
    }

    /// The controller's data now: after the last tick, or the initial stance before the
    /// first.
    pub fn data(&self) -> &ControllerData {
        &self.data
    }

    /// The metrics so far.
    pub fn metrics(&self) -> MetricsReport {
        self.metrics.report(self.wall.elapsed().as_secs_f64())
    }

    fn view(&self) -> TickView<'_> {
        TickView {
            time: self.done as f64 * self.dt,
            truth: self.truth.as_ref(),
            feedback: &self.feedback,
            data: &self.data,
            model_torque: self.model_torque.as_ref(),
        }
    }

    /// One tick: `Ok(false)` if the platform asked to stop instead.
    fn tick(&mut self) -> Result<bool, RunError> {
        let Run {
            controller,
            believed,
            drift,
            walk,
            stand,
            start,
            stop_time,
            dt,
            platform,
            recorder,
            data,
            metrics,
            fault,
            over,
            done,
            teleop,
            saturated,
            ..
        } = self;
        let (believed, dt, k) = (believed.as_ref(), *dt, *done);
        let platform_err = |time: f64, e: P::Error| RunError::Platform {
            time,
            message: e.to_string(),
        };
        let time = k as f64 * dt;
        let believed = &DriftedTerrain::at(believed, drift, time);
        let feedback: Feedback = platform.read().map_err(|e| platform_err(time, e))?;
        if let Some(reason) = platform.fault() {
            if let Some(rec) = recorder.as_mut() {
                let level = foxglove::messages::log::Level::Error;
                rec.event(time, level, &format!("platform fault: {reason}"));
            }
            *fault = Some(reason);
            *over = true;
            return Ok(false);
        }
        let live;
        let command = match teleop {
            Some(teleop) if stop_time.is_none_or(|s| time < s) => {
                let poll = teleop.poll(time);
                if let Some(rec) = recorder.as_mut() {
                    for e in &poll.events {
                        rec.event(time, foxglove::messages::log::Level::Warning, e);
                    }
                }
                live = Command {
                    twist: poll.twist,
                    ..*walk
                };
                &live
            }
            _ if time >= *start && stop_time.is_none_or(|s| time < s) => &*walk,
            _ => &*stand,
        };
        let targets = controller
            .tick(
                data,
                &TickInput {
                    command,
                    feedback: &feedback,
                    terrain: believed,
                    dt,
                },
            )
            .map_err(|source| RunError::Controller { time, source })?;
        report_saturation(saturated, data, command, time, recorder.as_mut());
        if !data.fit_report().converged() {
            metrics.fit_failed();
        }
        platform
            .write(&targets)
            .map_err(|e| platform_err(time, e))?;
        if let (Some(warning), Some(rec)) = (platform.warning(), recorder.as_mut()) {
            rec.event(time, foxglove::messages::log::Level::Warning, &warning);
        }
        platform.advance(dt).map_err(|e| platform_err(time, e))?;
        let truth = platform.truth();
        if let Some(t) = &truth {
            metrics.update(t, data, dt);
        }
        // The dynamic model's joint torques (53) at the feedback this tick consumed, for the
        // stance set the controller believed in (both controllers compute them).
        let model_torque: Option<[f64; 18]> = data.model_torques().map(|m| {
            let mut tau = [0.0; 18];
            tau.copy_from_slice(m.tau.as_slice());
            tau
        });
        if let Some(rec) = recorder.as_mut() {
            let (phase, swing, lowering) = leg_telemetry(data);
            rec.record(&Snapshot {
                time: time + dt,
                body: truth.map_or(*data.locomotion().t_gb(), |t| t.body),
                commanded: targets.position,
                measured: feedback.position,
                posed: truth.map(|t| t.joints),
                velocity: feedback.velocity,
                sensed_torque: feedback.load,
                model_torque,
                phase,
                swing,
                lowering,
                // Without a truth (hardware), the feet the controller stands on.
                contact: truth.map_or(swing.map(|s| !s), |t| t.contact),
                touching: LegId::ALL.map(|leg| data.touching(leg)),
            });
        }
        *done = k + 1;
        self.feedback = feedback;
        self.truth = truth;
        self.model_torque = model_torque;
        // The log-size budget (or a failed chunk write) ends the run; the log is finished.
        if let Some(rec) = &self.recorder {
            rec.check()?;
        }
        Ok(true)
    }

    /// Ends the run: finishes the log and reports.
    ///
    /// # Errors
    /// [`RunError::Recorder`] if the log cannot be finished.
    pub fn finish(self) -> Result<RunOutcome<P>, RunError> {
        let log = match self.recorder {
            Some(rec) => Some(rec.finish()?),
            None => None,
        };
        Ok(RunOutcome {
            metrics: self.metrics.report(self.wall.elapsed().as_secs_f64()),
            platform: self.platform,
            data: self.data,
            log,
            interrupted: self.interrupted,
            fault: self.fault,
            ticks: self.done,
            saturated: self.saturated,
        })
    }
}

/// Runs `parts` for its duration (or until `stop` is raised, or the platform reports a
/// fault after a read: [`Observe::fault`]), showing each tick to `observe` (progress bars,
/// time series). The log is finished on every exit path. The loop over [`Run::step`].
///
/// # Errors
/// [`RunError`] naming the failing part and the time.
pub fn run<P>(
    parts: RunParts<P>,
    stop: &AtomicBool,
    observe: impl FnMut(&TickView<'_>),
) -> Result<RunOutcome<P>, RunError>
where
    P: Platform + Observe,
    P::Error: Display,
{
    let mut run = Run::new(parts)?;
    let result = run.drive(stop, observe);
    let outcome = run.finish()?;
    result.map(|()| outcome)
}

#[cfg(test)]
mod tests {
    use super::{Run, RunError};
    use hexapod_core::ControllerError;

    /// The failing part and time the CLI and Python report come from the error itself.
    #[test]
    fn a_run_error_names_its_part_and_time() {
        let controller = RunError::Controller {
            time: 1.25,
            source: ControllerError::TimeStep { dt: 0.0, max: 0.1 },
        };
        let platform = RunError::Platform {
            time: 2.5,
            message: "bus".to_owned(),
        };
        assert_eq!(
            (controller.kind(), controller.time()),
            ("controller", Some(1.25))
        );
        assert_eq!((platform.kind(), platform.time()), ("platform", Some(2.5)));
        assert!(
            controller
                .to_string()
                .starts_with("controller at t = 1.250 s")
        );
    }

    /// A run moves between threads with its platform (Python steps it with the GIL
    /// released): this compiles only if `Run<P>` is `Send` for every `Send` platform.
    #[test]
    fn a_run_is_send_when_its_platform_is() {
        fn send<T: Send>() {}
        fn check<P: Send>() {
            send::<Run<P>>();
        }
        check::<()>();
    }
}
