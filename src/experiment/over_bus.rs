//! The paper's experiments with the controller on a servo bus: the run loop and the
//! Dynamixel driver of `hexapod run` ([`DxlPlatform`]) talk through a pty to the AX-12A
//! emulator whose servos the scenario's rapier world moves ([`PhysicsBus`], lock step: one
//! goal SYNC_WRITE is one control period). Everything the controller knows crosses the wire
//! in register units (positions in 0.29° ticks, loads in 0.1 % of stall torque), as on the
//! robot; the metrics come from the simulated world, as in the pure simulation.
//!
//! Both start from the same spawn pose with torque on at the first tick (no safe start, so
//! the runs are comparable tick by tick).

use crate::physics_bus::{Pacing, PhysicsBus, PhysicsBusOptions};
use crate::runtime::{Observe, Truth};
use crate::scenario::BuiltScenario;
use hexapod_core::{Feedback, JointTargets, Platform};
use hexapod_dxl::bus::BusStats;
use hexapod_dxl::{DxlPlatform, Pacing as BusPacing, RobotConfig};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// Reply margin on the pty: a reply that comes is taken at once, and in lock step the first
/// READ after a goal write waits for a control period of physics (wide: a busy machine).
const REPLY_MARGIN: Duration = Duration::from_secs(10);

/// Longest wait for the bus to take a goal write (a stuck emulator is an error, not a hang).
const WRITE_TIMEOUT: Duration = Duration::from_secs(30);

/// Opening pty pairs is serialised across runs on worker threads.
static OPEN: Mutex<()> = Mutex::new(());

/// What the wire carried over a run.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct WireReport {
    /// Control ticks run.
    pub ticks: u64,
    /// Bytes on the wire per tick, both directions (mean).
    pub bytes_per_tick: f64,
    /// Retried packets over the run.
    pub retries: u64,
    /// Control ticks per wall-clock second the controller and the bus sustained, unpaced
    /// (Hz): the highest control rate this machine could have run in real time.
    pub achieved_rate: f64,
}

/// The controller's platform over the bus, with the simulated world's truth for the metrics.
pub struct OverBus {
    dxl: DxlPlatform,
    bus: PhysicsBus,
    /// Goal writes sent, each one control period of the world.
    sent: u64,
    start: BusStats,
    started: Instant,
    ticks: u64,
}

impl OverBus {
    /// Starts the physics-backed bus of `built` in lock step and opens it with the driver,
    /// unpaced.
    ///
    /// # Errors
    /// The bus or the port could not be opened, as text naming which.
    pub fn open(built: &BuiltScenario) -> Result<OverBus, String> {
        let _serial = OPEN
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        let bus = PhysicsBus::spawn(
            built,
            PhysicsBusOptions {
                pacing: Pacing::LockStep { period: None },
                ..PhysicsBusOptions::default()
            },
        )
        .map_err(|e| format!("physics bus: {e}"))?;
        let mut config = RobotConfig::phantomx(bus.port_name());
        config.bus.timeout_margin = REPLY_MARGIN;
        let mut dxl = DxlPlatform::open(config)
            .map_err(|e| format!("driver: {e}"))?
            .with_pacing(BusPacing::Unpaced);
        let start = dxl.bus().stats();
        Ok(OverBus {
            dxl,
            bus,
            sent: 0,
            start,
            started: Instant::now(),
            ticks: 0,
        })
    }

    /// Ends the bus and reports what the wire carried.
    pub fn finish(mut self) -> WireReport {
        let wall = self.started.elapsed().as_secs_f64();
        let used = self.dxl.bus().stats().since(&self.start);
        let ticks = self.ticks.max(1) as f64;
        let report = WireReport {
            ticks: self.ticks,
            bytes_per_tick: (used.tx_bytes + used.rx_bytes) as f64 / ticks,
            retries: used.retries,
            achieved_rate: if wall > 0.0 { ticks / wall } else { 0.0 },
        };
        drop(self.dxl);
        // The world's own metrics are not needed: the run loop computed them from the truth.
        let _ = self.bus.finish();
        report
    }
}

impl Platform for OverBus {
    type Error = String;

    fn read(&mut self) -> Result<Feedback, String> {
        self.dxl.read().map_err(|e| e.to_string())
    }

    /// Sends the targets, then waits until the world has run the period they start
    /// (lock step): the truth after `advance` is the world at the end of this tick.
    fn write(&mut self, targets: &JointTargets) -> Result<(), String> {
        self.dxl.write(targets).map_err(|e| e.to_string())?;
        if targets.enabled.iter().any(|&on| on) {
            self.sent += 1;
        }
        let asked = Instant::now();
        while self.bus.state().goal_writes < self.sent {
            if asked.elapsed() > WRITE_TIMEOUT {
                return Err(format!(
                    "the physics bus took no goal write within {} s",
                    WRITE_TIMEOUT.as_secs()
                ));
            }
            std::thread::yield_now();
        }
        self.ticks += 1;
        Ok(())
    }

    fn advance(&mut self, dt: f64) -> Result<(), String> {
        self.dxl.advance(dt).map_err(|e| e.to_string())
    }
}

impl Observe for OverBus {
    fn truth(&self) -> Option<Truth> {
        Some(self.bus.state().truth)
    }

    fn fault(&self) -> Option<String> {
        Observe::fault(&self.dxl)
    }
}
