//! The simulated robot behind the emulated servos: each servo's control table drives its
//! joint's simulated AX-12A, and what the simulated servo senses is written back into the
//! control table, through the robot configuration's IDs, directions and offsets (the inverse
//! of what `DxlPlatform` applies, so a client sees what a real robot would report).

use super::clock::Clock;
use crate::recorder::{Recorder, Snapshot};
use crate::runtime::{Metrics, Truth};
use hexapod_core::{Feedback, JointTargets, Platform};
use hexapod_dxl::ax12;
use hexapod_dxl::config::{JointConfig, joint_name};
use hexapod_dxl::emulator::{EmulatedServo, Plant};
use hexapod_dxl::protocol1::{ErrorBits, Frame, Instruction};
use hexapod_sim::SimPlatform;
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::Instant;

/// The world and its bookkeeping, shared by the emulator's plant and the bus handle.
pub(super) struct World {
    pub(super) sim: SimPlatform,
    joints: [JointConfig; 18],
    clock: Clock,
    /// Stall torque of the simulated servos (N·m): Present Load full scale.
    stall_torque: f64,
    /// The targets last applied (model joint angles).
    targets: JointTargets,
    /// Torque Limit (raw) last given to each simulated servo.
    torque_limit: [u16; 18],
    /// Alarm bits last copied from each simulated servo.
    alarm: [u8; 18],
    pub(super) metrics: Metrics,
    pub(super) recorder: Option<Recorder>,
    /// Physics steps since the last observation (metrics, log).
    since_observed: u64,
    /// Goal SYNC_WRITEs received.
    pub(super) goal_writes: u64,
    /// When a servo's torque first went on: the world is still until then.
    pub(super) engaged: Option<Instant>,
    /// True once every servo's torque is off again after it was on.
    pub(super) released: bool,
    /// The first failure (diverged physics, a target the simulator refuses); the world stops.
    pub(super) failure: Option<String>,
}

impl World {
    /// The world of `sim` behind servos of `joints`, stepping by `clock`.
    pub(super) fn new(
        sim: SimPlatform,
        joints: [JointConfig; 18],
        clock: Clock,
        stall_torque: f64,
        recorder: Option<Recorder>,
    ) -> Self {
        let torque_limit = core::array::from_fn(|k| sim.servo(k).map_or(0, |s| s.torque_limit()));
        World {
            sim,
            joints,
            clock,
            stall_torque,
            targets: JointTargets::default(),
            torque_limit,
            alarm: [0; 18],
            metrics: Metrics::default(),
            recorder,
            since_observed: 0,
            goal_writes: 0,
            engaged: None,
            released: false,
            failure: None,
        }
    }

    /// The servo of joint `k` among `servos` (a servo unplugged by a fault is absent).
    fn servo<'a>(
        &self,
        servos: &'a mut [EmulatedServo],
        k: usize,
    ) -> Option<&'a mut EmulatedServo> {
        let id = self.joints[k].id;
        servos.iter_mut().find(|s| s.id() == id)
    }

    /// Copies each servo's goal, moving speed, torque enable, torque limit and compliance
    /// into its simulated servo, in model joint terms.
    fn apply(&mut self, servos: &mut [EmulatedServo]) -> Result<(), String> {
        for k in 0..18 {
            let jc = self.joints[k];
            let Some(s) = self.servo(servos, k) else {
                continue;
            };
            let angle = ax12::GOAL_POSITION
                .from_raw(s.goal())
                .map_err(|e| format!("{}: {e}", joint_name(k)))?;
            let speed = ax12::MOVING_SPEED
                .from_raw(s.get(&ax12::MOVING_SPEED))
                .map_err(|e| format!("{}: {e}", joint_name(k)))?;
            self.targets.position[k] = jc.joint_angle(angle);
            self.targets.speed[k] = speed;
            self.targets.enabled[k] = s.get(&ax12::TORQUE_ENABLE) != 0;
            let limit = s.get(&ax12::TORQUE_LIMIT);
            // The servo's CW side is the joint's negative side unless the direction is reversed.
            let (cw, ccw) = if jc.direction < 0.0 { (1, 0) } else { (0, 1) };
            let margin = [
                s.get(&ax12::CW_COMPLIANCE_MARGIN) as u8,
                s.get(&ax12::CCW_COMPLIANCE_MARGIN) as u8,
            ];
            let slope = [
                s.get(&ax12::CW_COMPLIANCE_SLOPE) as u8,
                s.get(&ax12::CCW_COMPLIANCE_SLOPE) as u8,
            ];
            let punch = s.get(&ax12::PUNCH);
            let sim = self
                .sim
                .servo_mut(k)
                .ok_or_else(|| format!("{}: no simulated servo", joint_name(k)))?;
            sim.set_compliance([margin[cw], margin[ccw]], [slope[cw], slope[ccw]], punch)
                .map_err(|e| format!("{}: {e}", joint_name(k)))?;
            if limit != self.torque_limit[k] {
                sim.set_torque_limit(limit);
                self.torque_limit[k] = limit;
            }
        }
        self.sim
            .write(&self.targets)
            .map_err(|e| format!("joint targets: {e}"))
    }

    /// Writes what each simulated servo senses into its emulated servo: Present Position,
    /// Speed and Load (the simulated motor torque, with the simulator's seeded noise) in the
    /// servo's own direction and offset, and the simulated alarms.
    fn write_back(&mut self, servos: &mut [EmulatedServo]) -> Result<(), String> {
        let fb = self.sim.read().map_err(|e| format!("feedback: {e}"))?;
        self.write_feedback(&fb, servos);
        Ok(())
    }

    /// [`Self::write_back`] of a reading already taken (each reading draws the simulator's
    /// load noise once, as one read of the pure simulation does).
    fn write_feedback(&mut self, fb: &Feedback, servos: &mut [EmulatedServo]) {
        for k in 0..18 {
            let jc = self.joints[k];
            let alarm = self.sim.servo(k).map_or(0, |s| s.alarm());
            let stall = self.stall_torque;
            let changed = alarm != self.alarm[k];
            self.alarm[k] = alarm;
            let Some(s) = self.servo(servos, k) else {
                continue;
            };
            let ticks = ax12::rad_to_ticks_f64(jc.servo_angle(fb.position[k]));
            s.set_motion(ticks, jc.direction * fb.velocity[k] / ax12::RAD_PER_TICK);
            s.set_external_load(Some(jc.direction * fb.load[k] / stall));
            if changed {
                s.inject_alarm(ErrorBits(alarm));
            }
            self.torque_limit[k] = s.get(&ax12::TORQUE_LIMIT);
        }
    }

    /// Runs `n` physics steps with the servos' targets, observing every control period, and
    /// writes the result back. A failure stops the world.
    fn advance(&mut self, servos: &mut [EmulatedServo], n: u64) {
        if n == 0 || self.failure.is_some() {
            return;
        }
        if let Err(e) = self.advance_inner(servos, n) {
            let time = self.sim.time();
            self.failure = Some(format!("simulation at t = {time:.3} s: {e}"));
        }
    }

    fn advance_inner(&mut self, servos: &mut [EmulatedServo], n: u64) -> Result<(), String> {
        self.apply(servos)?;
        for _ in 0..n {
            self.sim.step().map_err(|e| e.to_string())?;
            self.since_observed += 1;
            if self.since_observed == self.clock.period_steps() {
                self.since_observed = 0;
                self.observe();
            }
        }
        self.write_back(servos)
    }

    /// One control period of metrics and log, from the truth and the simulated servos'
    /// noise-free registers (the log's sensed torque is the motor torque).
    fn observe(&mut self) {
        let t = Truth::of_sim(&self.sim);
        let dt = self.clock.period_steps() as f64 * self.sim.world().physics_dt();
        // The metrics cover the client's drive: a released robot slumps unpowered (the
        // world goes on, the log shows it), which is not a fall.
        if !self.released {
            self.metrics.update_world(&t, dt);
        }
        let Some(rec) = self.recorder.as_mut() else {
            return;
        };
        let mut measured = [0.0; 18];
        let mut velocity = [0.0; 18];
        for (k, s) in (0..18).filter_map(|k| self.sim.servo(k).map(|s| (k, s))) {
            measured[k] = ax12::ticks_to_rad(s.present_position());
            velocity[k] = ax12::present_speed_to_rad_s(s.present_speed());
        }
        rec.record(&Snapshot {
            time: self.sim.time(),
            body: t.body,
            commanded: self.targets.position,
            measured,
            posed: None,
            velocity,
            sensed_torque: t.motor_torque,
            model_torque: None,
            phase: [0.0; 6],
            swing: [false; 6],
            lowering: [false; 6],
            contact: t.contact,
            touching: [false; 6],
        });
    }

    /// Notes the first torque on and the final release.
    fn watch_torque(&mut self, servos: &mut [EmulatedServo]) {
        let on = (0..18).any(|k| {
            self.servo(servos, k)
                .is_some_and(|s| s.get(&ax12::TORQUE_ENABLE) != 0)
        });
        if on && self.engaged.is_none() {
            self.engaged = Some(Instant::now());
        }
        self.released = self.engaged.is_some() && !on;
    }
}

/// The emulator's plant: the shared world.
pub(super) struct PhysicsPlant(pub(super) Arc<Mutex<World>>);

/// Locks the world (a panic elsewhere leaves it usable for the report).
pub(super) fn lock(world: &Mutex<World>) -> MutexGuard<'_, World> {
    world.lock().unwrap_or_else(|p| p.into_inner())
}

impl Plant for PhysicsPlant {
    fn step(&mut self, servos: &mut [EmulatedServo], dt: f64) {
        let mut w = lock(&self.0);
        w.watch_torque(servos);
        // Still until the client first switches a servo on, as a robot set down powered off.
        let n = w.clock.elapsed(dt);
        if w.engaged.is_some() {
            w.advance(servos, n);
        }
    }

    fn after_instruction(&mut self, frame: &Frame, servos: &mut [EmulatedServo]) {
        let mut w = lock(&self.0);
        w.watch_torque(servos);
        let goal_write = frame.instruction() == Some(Instruction::SyncWrite)
            && frame.params().first() == Some(&ax12::GOAL_POSITION.address);
        if goal_write {
            w.goal_writes += 1;
            let n = w.clock.goal_write();
            w.advance(servos, n);
        }
    }
}

/// Initial control tables: every servo at rest at its joint's simulated present position
/// (Goal Position there too, as at power-on), torque off.
pub(super) fn initial_servos(world: &mut World) -> Result<Vec<EmulatedServo>, String> {
    let fb = world.sim.read().map_err(|e| format!("feedback: {e}"))?;
    let mut servos: Vec<EmulatedServo> = world
        .joints
        .iter()
        .zip(fb.position)
        .map(|(j, q)| EmulatedServo::new(j.id, ax12::sense_ticks(j.servo_angle(q))))
        .collect();
    world.write_feedback(&fb, &mut servos);
    Ok(servos)
}
