//! A Dynamixel AX-12A bus with physics behind it: the emulated servos of
//! [`hexapod_dxl::emulator`] on a pseudo-terminal, moved by the rapier simulation of a
//! scenario instead of a first-order lag. A client (`hexapod run --port`, a test's
//! `DxlPlatform`) talks Protocol 1.0 to it as to the real robot.
//!
//! Each servo's Goal Position, Moving Speed, Torque Enable, Torque Limit and compliance
//! registers (margins, slopes, punch) drive its joint's simulated AX-12A
//! ([`hexapod_sim::Ax12`]); the simulated servo's Present Position, Speed and Load (the motor
//! torque, with the scenario's seeded load noise) and its overload alarm are written back.
//! Servo IDs, directions and offsets are those of a [`RobotConfig`] (default the stock
//! PhantomX), applied in reverse of what `DxlPlatform` does, so the client reads what a real
//! robot with that calibration would report. Present Voltage and Temperature are the
//! emulator's constants (the simulator models neither).
//!
//! Time ([`Pacing`]):
//! - real time (default): the world advances by the wall-clock time between packets, in
//!   whole physics steps (the remainder kept), at most one control period per packet;
//! - lock step: every goal-position SYNC_WRITE advances it by exactly one control period
//!   (default the scenario's `1 / controller.control_rate`), run at the scenario's physics
//!   rate before the next packet is read; nothing else moves it, and replies are immediate.
//!   Deterministic and as fast as the machine allows; the client's reply timeout must cover
//!   one period of physics (its first READ after a goal write waits for it).
//!
//! Either way the world stands still until the client first switches a servo's torque on
//! (a robot set down powered off), and it is observed once per control period: the truth
//! metrics ([`crate::runtime::Metrics::update_world`]) and, if asked for, an MCAP log of
//! the simulated world. [`PhysicsBus::released`] tells when the client has switched every
//! servo off again (the end of a `hexapod run`); from then on the metrics stand still (the
//! unpowered robot slumping onto its body is not a fall) while the log goes on.
//! [`PhysicsBus::finish`] reports.

mod clock;
mod world;

pub use clock::Pacing;

use crate::recorder::RecorderError;
use crate::runtime::{MetricsReport, Truth};
use crate::scenario::BuiltScenario;
use hexapod_dxl::emulator::{Emulator, EmulatorHandle, EmulatorOptions};
use hexapod_dxl::{RobotConfig, ax12};
use hexapod_sim::{SimError, SimPlatform};
use std::path::PathBuf;
use std::sync::{Arc, Mutex};
use world::{PhysicsPlant, World, lock};

/// How to serve a scenario's world on a bus.
#[derive(Clone, Debug)]
pub struct PhysicsBusOptions {
    /// How simulated time advances.
    pub pacing: Pacing,
    /// The servo IDs and calibration (directions, offsets) of the robot; its port is unused.
    pub robot: RobotConfig,
    /// The emulator's bus settings (line baud, reply latency); lock step never holds
    /// replies back for the modelled bus time.
    pub emulator: EmulatorOptions,
    /// Where to write the MCAP log of the simulated world, if anywhere.
    pub log: Option<PathBuf>,
}

impl Default for PhysicsBusOptions {
    fn default() -> Self {
        PhysicsBusOptions {
            pacing: Pacing::RealTime,
            robot: RobotConfig::phantomx(""),
            emulator: EmulatorOptions::default(),
            log: None,
        }
    }
}

/// Why the bus could not start or its world failed.
#[derive(Debug, thiserror::Error)]
pub enum PhysicsBusError {
    /// The simulator refused the scenario's robot or scene.
    #[error("simulator: {0}")]
    Sim(#[from] SimError),
    /// An option is invalid (the lock-step period).
    #[error("{0}")]
    Option(String),
    /// The pseudo-terminal could not be created.
    #[error("emulator pty: {0}")]
    Pty(#[from] std::io::Error),
    /// The log could not be created or finished.
    #[error(transparent)]
    Recorder(#[from] RecorderError),
    /// The world failed while serving (diverged physics, a goal the simulator cannot take);
    /// it stopped there.
    #[error("{0}")]
    World(String),
}

/// The world as the bus last left it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorldState {
    /// Simulated time (s).
    pub time: f64,
    /// Goal-position SYNC_WRITEs received.
    pub goal_writes: u64,
    /// Joint angles of the simulated robot (rad, model convention, leg-major).
    pub joints: [f64; 18],
    /// The true body, feet, contacts and motor torques (N·m, model convention).
    pub truth: Truth,
}

/// A running physics-backed bus. Dropping it stops the emulator (the log is finished by the
/// recorder's drop); [`PhysicsBus::finish`] stops it and reports.
pub struct PhysicsBus {
    emulator: EmulatorHandle,
    world: Arc<Mutex<World>>,
}

impl PhysicsBus {
    /// Builds the scenario's world and serves it on a new pty.
    ///
    /// # Errors
    /// The simulator refuses the scenario, the lock-step period is not a whole number of
    /// physics steps, the log cannot be created, or the pty cannot be opened.
    pub fn spawn(
        built: &BuiltScenario,
        options: PhysicsBusOptions,
    ) -> Result<PhysicsBus, PhysicsBusError> {
        let sim = SimPlatform::new(&built.model, &built.sim, &built.scene)?;
        let h = sim.world().physics_dt();
        let (period, lock_step) = match options.pacing {
            Pacing::RealTime => (None, false),
            Pacing::LockStep { period } => (period, true),
        };
        let period = period.unwrap_or(1.0 / built.scenario.controller.control_rate);
        let steps = clock::period_steps(period, h).map_err(PhysicsBusError::Option)?;
        let recorder = match &options.log {
            Some(path) => Some(built.recorder(path, &built.scenario.text)?),
            None => None,
        };
        let mut world = World::new(
            sim,
            options.robot.joints,
            clock::Clock::new(h, steps, lock_step),
            built.sim.servo.stall_torque,
            recorder,
        );
        let mut servos = world::initial_servos(&mut world).map_err(PhysicsBusError::World)?;
        let baud = options.emulator.baud;
        let register = ax12::register_of_baud(baud)
            .map_err(|e| PhysicsBusError::Option(format!("emulator baud: {e}")))?;
        for s in &mut servos {
            s.configure(ax12::BAUD_RATE, u16::from(register));
        }
        let world = Arc::new(Mutex::new(world));
        let emulator_options = EmulatorOptions {
            model_bus_time: options.emulator.model_bus_time && !lock_step,
            ..options.emulator
        };
        let emulator = Emulator::new(servos, emulator_options)
            .with_plant(Box::new(PhysicsPlant(Arc::clone(&world))));
        Ok(PhysicsBus {
            emulator: EmulatorHandle::spawn(emulator)?,
            world,
        })
    }

    /// The pty path a client opens.
    pub fn port_name(&self) -> &str {
        self.emulator.port_name()
    }

    /// The emulator (servos, counters, fault injection).
    pub fn emulator(&self) -> &EmulatorHandle {
        &self.emulator
    }

    /// True once the client has switched every servo's torque off after switching one on.
    pub fn released(&self) -> bool {
        lock(&self.world).released
    }

    /// The world now.
    pub fn state(&self) -> WorldState {
        let w = lock(&self.world);
        WorldState {
            time: w.sim.time(),
            goal_writes: w.goal_writes,
            joints: w.sim.world().joint_positions(),
            truth: Truth::of_sim(&w.sim),
        }
    }

    /// Stops the bus and reports the world's truth metrics and the finished log, if one was
    /// written. The real-time factor is over the wall time since the first torque on.
    ///
    /// # Errors
    /// [`PhysicsBusError::World`] if the world failed while serving (the log is still
    /// finished), or a log that cannot be finished.
    pub fn finish(self) -> Result<(MetricsReport, Option<PathBuf>), PhysicsBusError> {
        let PhysicsBus { emulator, world } = self;
        // Stops the emulator thread, which drops its plant's share of the world.
        drop(emulator);
        let mut w = lock(&world);
        let wall = w.engaged.map_or(0.0, |t| t.elapsed().as_secs_f64());
        let report = w.metrics.report(wall);
        let log = match w.recorder.take() {
            Some(rec) => Some(rec.finish()?),
            None => None,
        };
        match w.failure.take() {
            Some(e) => Err(PhysicsBusError::World(e)),
            None => Ok((report, log)),
        }
    }
}
