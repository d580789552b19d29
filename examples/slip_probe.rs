//! Per physics step, for every stance foot in contact: tangential vs normal contact force and
//! the velocity of the foot sphere's centre and of its material contact point (centre velocity
//! plus ω × (−r·z): zero when the sphere rolls without sliding). Prints statistics at the end.
//! `cargo run --release --example slip_probe -- scenarios/flat_walk.toml [per-step-leg]`

use hexapod::core::{Feedback, JointTargets, LegId, Platform, Vector3};
use hexapod::runtime::{Observe, RunParts, Truth};
use hexapod::scenario::Scenario;
use hexapod_core::{Controller, ControllerConfig, Isometry3};
use hexapod_sim::SimPlatform;
use std::sync::atomic::AtomicBool;

struct Probe {
    inner: SimPlatform,
    last: Option<[Isometry3<f64>; 6]>,
    print_leg: Option<usize>,
    // Accumulators over stance-in-contact samples.
    n: u64,
    centre_speed: f64,
    point_speed: f64,
    ratio_max: f64,
    ratio_sum: f64,
    ratio_over: u64,
    solver_speed: f64,
    walking: bool,
    /// Per leg: (start position, start time) of the current loaded contact.
    stance_start: [Option<(Vector3<f64>, f64)>; 6],
    /// Last loaded-contact sample per leg.
    stance_last: [Option<(Vector3<f64>, f64)>; 6],
    net_slip: f64,
    net_time: f64,
    worst_creep: f64,
}

impl Probe {
    fn close_stance(&mut self, i: usize) {
        if let (Some((p0, t0)), Some((p1, t1))) = (self.stance_start[i], self.stance_last[i]) {
            // The landing window was skipped: measure from 30 ms in.
            let _ = t0;
            let d = (p1 - p0).xy().norm();
            let t = t1 - t0 - 0.03;
            if t > 0.1 {
                self.net_slip += d;
                self.net_time += t;
                self.worst_creep = self.worst_creep.max(d / t);
            }
        }
        self.stance_start[i] = None;
        self.stance_last[i] = None;
    }

    fn sample(&mut self) {
        let w = self.inner.world();
        let now = w.time();
        let h = w.physics_dt();
        let poses = w.robot_poses();
        let feet = w.feet();
        let tib: [Isometry3<f64>; 6] = core::array::from_fn(|l| poses.legs.0[l][3]);
        if let Some(last) = self.last {
            for leg in LegId::ALL {
                let i = leg.index();
                let f = feet[leg];
                if !f.in_contact || f.normal_force < 0.5 {
                    self.close_stance(i);
                    continue;
                }
                if self.walking {
                    // Skip the first 30 ms of a contact (landing).
                    match self.stance_start[i] {
                        None => self.stance_start[i] = Some((f.position, now)),
                        Some((_, t0)) if now - t0 < 0.03 => {
                            // Keep re-anchoring until the landing window is over.
                            self.stance_start[i] = Some((f.position, t0));
                        }
                        _ => self.stance_last[i] = Some((f.position, now)),
                    }
                }
                let v = (tib[i].translation.vector - last[i].translation.vector) / h;
                let dr = tib[i].rotation * last[i].rotation.inverse();
                let omega = dr.scaled_axis() / h;
                let r = 0.008;
                let vp = v + omega.cross(&Vector3::new(0.0, 0.0, -r));
                let vs = f.slip_velocity;
                if self.walking {
                    self.solver_speed += vs.xy().norm();
                }
                let ft = (f.force.x * f.force.x + f.force.y * f.force.y).sqrt();
                let ratio = ft / f.normal_force;
                if self.walking {
                    self.n += 1;
                    self.centre_speed += v.xy().norm();
                    self.point_speed += vp.xy().norm();
                    self.ratio_sum += ratio;
                    self.ratio_max = self.ratio_max.max(ratio);
                    if ratio > 0.75 {
                        self.ratio_over += 1;
                    }
                }
                if Some(i) == self.print_leg {
                    println!(
                        "{:7.3} N {:6.2} Ft {:6.3} ({:6.3},{:6.3}) ratio {:5.3} vc {:7.2} {:7.2} vp {:7.2} {:7.2} vs {:7.2} {:7.2} mm/s",
                        now,
                        f.normal_force,
                        ft,
                        f.force.x,
                        f.force.y,
                        ratio,
                        v.x * 1e3,
                        v.y * 1e3,
                        vp.x * 1e3,
                        vp.y * 1e3,
                        vs.x * 1e3,
                        vs.y * 1e3
                    );
                }
            }
        }
        self.last = Some(tib);
    }
}

impl Platform for Probe {
    type Error = hexapod_sim::SimError;
    fn read(&mut self) -> Result<Feedback, Self::Error> {
        self.inner.read()
    }
    fn write(&mut self, t: &JointTargets) -> Result<(), Self::Error> {
        self.inner.write(t)
    }
    fn advance(&mut self, dt: f64) -> Result<(), Self::Error> {
        let h = self.inner.world().physics_dt();
        let n = (dt / h).round() as usize;
        for _ in 0..n {
            self.inner.advance(h)?;
            self.sample();
        }
        Ok(())
    }
}

impl Observe for Probe {
    fn truth(&self) -> Option<Truth> {
        self.inner.truth()
    }
}

fn main() {
    let mut args = std::env::args().skip(1);
    let path = args
        .next()
        .unwrap_or_else(|| "scenarios/flat_walk.toml".to_owned());
    let print_leg = args
        .next()
        .map(|s| s.parse::<LegId>().expect("leg").index());
    let built = Scenario::load(&path)
        .and_then(|s| s.build())
        .expect("scenario");
    let s = &built.scenario;
    let inner = SimPlatform::new(&built.model, &built.sim, &built.scene).expect("sim");
    let probe = Probe {
        inner,
        last: None,
        print_leg,
        n: 0,
        centre_speed: 0.0,
        point_speed: 0.0,
        ratio_max: 0.0,
        ratio_sum: 0.0,
        ratio_over: 0,
        solver_speed: 0.0,
        walking: false,
        stance_start: [None; 6],
        stance_last: [None; 6],
        net_slip: 0.0,
        net_time: 0.0,
        worst_creep: 0.0,
    };
    let controller = Controller::new(
        &built.model,
        ControllerConfig {
            start: [built.sim.spawn.x, built.sim.spawn.y],
            terrain_fit: built.fit,
            ..ControllerConfig::default()
        },
    )
    .expect("controller");
    let stop = AtomicBool::new(false);
    let start = s.command.start;
    let mut probe = Some(probe);
    // The run loop owns the platform: the gate counts only from 0.5 s after the walk starts.
    let parts = RunParts {
        controller,
        believed: std::sync::Arc::new(built.believed.clone()),
        walk: built.walk,
        start,
        stop: s.command.stop,
        duration: s.duration,
        control_rate: s.controller.control_rate,
        drift: built.drift,
        platform: WalkGate {
            probe: probe.take().unwrap(),
            start: start + 0.5,
        },
        recorder: None,
    };
    let out = hexapod::runtime::run(parts, &stop, |_| {}).expect("run");
    let mut p = out.platform.probe;
    for i in 0..6 {
        p.close_stance(i);
    }
    let n = p.n.max(1) as f64;
    let m = &out.metrics;
    println!(
        "ratio {:.3} slip {:.1} mm rtf {:.2} | stance samples {} | centre speed {:.2} mm/s, contact point speed {:.2} mm/s, end-of-step slip velocity {:.2} mm/s | Ft/N mean {:.3} max {:.3} over0.75 {:.4}",
        m.distance_ratio,
        m.foot_slip * 1e3,
        m.real_time_factor,
        p.n,
        p.centre_speed / n * 1e3,
        p.point_speed / n * 1e3,
        p.solver_speed / n * 1e3,
        p.ratio_sum / n,
        p.ratio_max,
        p.ratio_over as f64 / n
    );
    println!(
        "net stance creep {:.3} mm/s (over {:.1} foot-s), worst stance {:.3} mm/s",
        p.net_slip / p.net_time.max(1e-9) * 1e3,
        p.net_time,
        p.worst_creep * 1e3
    );
}

struct WalkGate {
    probe: Probe,
    start: f64,
}

impl Platform for WalkGate {
    type Error = hexapod_sim::SimError;
    fn read(&mut self) -> Result<Feedback, Self::Error> {
        self.probe.read()
    }
    fn write(&mut self, t: &JointTargets) -> Result<(), Self::Error> {
        self.probe.write(t)
    }
    fn advance(&mut self, dt: f64) -> Result<(), Self::Error> {
        self.probe.walking = self.probe.inner.time() >= self.start;
        self.probe.advance(dt)
    }
}

impl Observe for WalkGate {
    fn truth(&self) -> Option<Truth> {
        self.probe.truth()
    }
}
