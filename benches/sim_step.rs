//! The simulator's cost: one 1 kHz physics step (servo model + rapier) and one 50 Hz control
//! tick (terrain fit, controller, then the tick's 20 physics steps) of the PhantomX walking
//! the `flat_walk` (half-space ground) and `sine_terrain` (heightfield) scenarios, plus the
//! `stairs` scenario (half-space and boxes). The robot walks steadily (timing starts 2 s into
//! the scenario, 1 s into the walk) and is rebuilt, untimed, before it walks off the terrain.
//! A step's time × 1000 is the wall time per simulated second: 50 µs per step is 20× real
//! time.

use criterion::{Criterion, criterion_group, criterion_main};
use hexapod::core::{Command, Controller, ControllerData, Platform, TickInput, Twist};
use hexapod::scenario::{BuiltScenario, Scenario};
use hexapod_sim::SimPlatform;
use std::path::Path;
use std::time::{Duration, Instant};

/// A robot walking a scenario, one control tick at a time (the run loop's tick, without
/// metrics or log).
struct Walker<'a> {
    built: &'a BuiltScenario,
    platform: SimPlatform,
    controller: Controller,
    data: ControllerData,
    ticks: u64,
}

const CONTROL_DT: f64 = 0.02;
/// Where timing starts and the robot is rebuilt (s of scenario time).
const WARM: f64 = 2.0;
const REBUILD: f64 = 8.0;

impl<'a> Walker<'a> {
    fn new(built: &'a BuiltScenario) -> Walker<'a> {
        let model = &built.model;
        let controller = built.controller().expect("controller");
        let stand = Command {
            twist: Twist::default(),
            ..built.walk
        };
        let data = controller.init(&stand, &built.believed).expect("init");
        let platform = SimPlatform::new(model, &built.sim, &built.scene).expect("sim");
        let mut w = Walker {
            built,
            platform,
            controller,
            data,
            ticks: 0,
        };
        while w.time() < WARM {
            w.control();
            w.platform.advance(CONTROL_DT).expect("advance");
        }
        w
    }

    fn time(&self) -> f64 {
        self.ticks as f64 * CONTROL_DT
    }

    /// The control half of a tick: read, controller (with its terrain fit), write.
    fn control(&mut self) {
        let b = self.built;
        let feedback = self.platform.read().expect("read");
        let walking = self.time() >= b.scenario.command.start;
        let stand = Command {
            twist: Twist::default(),
            ..b.walk
        };
        let command = if walking { &b.walk } else { &stand };
        let targets = self
            .controller
            .tick(
                &mut self.data,
                &TickInput {
                    command,
                    feedback: &feedback,
                    terrain: &b.believed,
                    dt: CONTROL_DT,
                },
            )
            .expect("tick");
        self.platform.write(&targets).expect("write");
        self.ticks += 1;
    }
}

fn load(name: &str) -> BuiltScenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("scenarios/{name}.toml"));
    Scenario::load(&path)
        .and_then(|s| s.build())
        .expect("scenario")
}

fn bench_scenario(c: &mut Criterion, name: &str) {
    let built = load(name);
    let steps_per_tick = (CONTROL_DT * built.sim.physics_rate).round() as u64;
    let mut walker = Walker::new(&built);
    let fresh = |w: &mut Walker<'_>| {
        if w.time() > REBUILD {
            *w = Walker::new(w.built);
        }
    };
    c.bench_function(&format!("sim_step/physics_step/{name}"), |b| {
        b.iter_custom(|iters| {
            let mut total = Duration::ZERO;
            let mut done = 0;
            while done < iters {
                fresh(&mut walker);
                walker.control();
                for _ in 0..steps_per_tick {
                    let t0 = Instant::now();
                    walker.platform.step().expect("step");
                    total += t0.elapsed();
                }
                // Keep the platform's clock in step with the physics just run.
                walker.platform.advance(CONTROL_DT).expect("advance");
                done += steps_per_tick;
            }
            total.mul_f64(iters as f64 / done as f64)
        });
    });
    c.bench_function(&format!("sim_step/control_tick/{name}"), |b| {
        b.iter_custom(|iters| {
            let mut total = Duration::ZERO;
            for _ in 0..iters {
                fresh(&mut walker);
                let t0 = Instant::now();
                walker.control();
                walker.platform.advance(CONTROL_DT).expect("advance");
                total += t0.elapsed();
            }
            total
        });
    });
}

fn benches(c: &mut Criterion) {
    for name in ["flat_walk", "sine_terrain", "stairs"] {
        bench_scenario(c, name);
    }
}

criterion_group! {
    name = sim;
    config = Criterion::default().sample_size(20).measurement_time(Duration::from_secs(4));
    targets = benches
}
criterion_main!(sim);
