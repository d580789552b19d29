//! The transform chain (8)-(18) through the controller tick: stance feet fixed in the world
//! (eq 15), swing feet landing on h(x, y) (eq 17), the body following the commanded twist,
//! smooth start and stop, gait switching, rate independence and IK failure handling.

use hexapod_core::command::CommandLimits;
use hexapod_core::gait::{GaitMode, LegPhase};
use hexapod_core::locomotion::gait_increment;
use hexapod_core::terrain::{Flat, Terrain};
use hexapod_core::terrain_fit::{FitConfig, FitMode, TerrainPose};
use hexapod_core::{
    Command, Controller, ControllerConfig, ControllerData, ControllerError, Feedback, GaitKind,
    HexapodModel, Isometry3, LegId, Point3, Twist, UnitQuaternion, Vector2, Vector3,
};

/// The paper's sinusoid h = A (sin(x / L) + cos(y / L)) (Fig. 6 uses A = 50 mm,
/// L = 100 mm), written here independently of `terrain::Sine` so these tests check the chain
/// and not the terrain module.
struct Sine {
    amplitude: f64,
    length: f64,
}

impl Terrain for Sine {
    fn height(&self, x: f64, y: f64) -> f64 {
        self.amplitude * ((x / self.length).sin() + (y / self.length).cos())
    }
    fn gradient(&self, x: f64, y: f64) -> Vector2<f64> {
        let k = self.amplitude / self.length;
        Vector2::new(k * (x / self.length).cos(), -k * (y / self.length).sin())
    }
}

/// A gentle sinusoid the PhantomX reaches without terrain compensation (Q_ter = I).
const GENTLE: Sine = Sine {
    amplitude: 0.012,
    length: 0.1,
};

/// One recorded tick.
#[derive(Clone, Copy)]
struct Sample {
    t: f64,
    t_tr: Isometry3<f64>,
    feet: [Point3<f64>; 6],
    phases: [LegPhase; 6],
    mode: GaitMode,
    ik_failed: bool,
    /// The tick's terrain fit (Q_ter).
    q_ter: TerrainPose,
}

struct Run {
    controller: Controller,
    data: ControllerData,
}

impl Run {
    /// A stock controller on `terrain` with the terrain fit `fit` (`Off`: Q_ter = I).
    fn new<T: Terrain>(terrain: &T, limits: CommandLimits, fit: FitMode) -> Run {
        let model = HexapodModel::phantomx();
        let controller = Controller::new(
            &model,
            ControllerConfig {
                limits,
                start: [0.03, -0.02],
                terrain_fit: FitConfig {
                    mode: fit,
                    ..FitConfig::default()
                },
                touchdown: None,
            },
        )
        .unwrap();
        let data = controller.init(&Command::default(), terrain).unwrap();
        Run { controller, data }
    }

    fn sample(&self) -> Sample {
        let c = self.data.locomotion();
        Sample {
            t: self.data.time(),
            t_tr: *c.t_tr(),
            feet: LegId::ALL.map(|l| c.foot_world(l)),
            phases: LegId::ALL.map(|l| self.data.leg_phase(l)),
            mode: self.data.gait_mode(),
            ik_failed: self.data.any_ik_error(),
            q_ter: self.data.fit_report().pose,
        }
    }

    /// Runs `ticks` ticks of `dt`; `command(t)` gives the command at the time t reached by
    /// the tick.
    fn run<T: Terrain>(
        &mut self,
        terrain: &T,
        ticks: usize,
        dt: f64,
        command: impl Fn(f64) -> Command,
    ) -> Vec<Sample> {
        let mut out = vec![self.sample()];
        let feedback = Feedback::default();
        for _ in 0..ticks {
            let t = self.data.time() + dt;
            let cmd = command(t);
            let input = hexapod_core::TickInput {
                command: &cmd,
                feedback: &feedback,
                terrain,
                dt,
            };
            self.controller.tick(&mut self.data, &input).unwrap();
            out.push(self.sample());
        }
        out
    }
}

fn walk(twist: Twist, gait: GaitKind) -> impl Fn(f64) -> Command {
    move |_| Command {
        twist,
        gait: gait.gait(),
        ..Command::default()
    }
}

/// The largest movement of a stance foot in the world over its whole stance (m).
fn stance_drift(samples: &[Sample]) -> f64 {
    let mut worst: f64 = 0.0;
    for leg in 0..6 {
        let mut anchor: Option<Point3<f64>> = None;
        for s in samples {
            match s.phases[leg] {
                LegPhase::Stance => {
                    let a = *anchor.get_or_insert(s.feet[leg]);
                    worst = worst.max((s.feet[leg] - a).norm());
                }
                LegPhase::Swing(_) => anchor = None,
            }
        }
    }
    worst
}

const COMMANDS: [(&str, Twist); 3] = [
    ("translation", Twist::new(0.05, 0.02, 0.0)),
    ("rotation", Twist::new(0.0, 0.0, 0.4)),
    ("combined", Twist::new(0.04, -0.03, 0.3)),
];

fn assert_stance_fixed<T: Terrain>(terrain: &T, name: &str, fit: FitMode) {
    for gait in [GaitKind::Tripod, GaitKind::Ripple, GaitKind::Amble] {
        for (what, twist) in COMMANDS {
            let mut run = Run::new(terrain, CommandLimits::default(), fit);
            let cycles = 4.0;
            let dt = 0.01;
            let ticks = (cycles * gait.gait().cycle_time() / dt).ceil() as usize;
            let s = run.run(terrain, ticks, dt, walk(twist, gait));
            let drift = stance_drift(&s);
            assert!(
                drift < 1e-9,
                "{name} {gait} {what}: stance drift {drift:e} m"
            );
            // Every leg swung: the test covers full cycles, not a standing robot.
            for leg in 0..6 {
                assert!(
                    s.iter().any(|x| x.phases[leg].is_swing()),
                    "{gait} {what} {leg}"
                );
            }
            if name == "flat" {
                assert!(s.iter().all(|x| !x.ik_failed), "{gait} {what}: IK failed");
            }
        }
    }
}

#[test]
fn eq15_stance_feet_stay_fixed_in_the_world_on_flat_ground() {
    assert_stance_fixed(&Flat::default(), "flat", FitMode::Off);
}

#[test]
fn eq15_stance_feet_stay_fixed_in_the_world_on_the_sinusoid() {
    assert_stance_fixed(&GENTLE, "sine", FitMode::Off);
    assert_stance_fixed(&GENTLE, "sine, fitted", FitMode::Full);
}

#[test]
fn eq14_15_stance_feet_stay_fixed_while_q_ter_and_the_body_pose_change() {
    // The terrain fit changes Q_ter at every tick as the body walks over the sinusoid.
    let terrain = GENTLE;
    let mut run = Run::new(&terrain, CommandLimits::default(), FitMode::Full);
    let cmd = |t: f64| {
        let mut c = walk(Twist::new(0.03, 0.01, 0.2), GaitKind::Tripod)(t);
        c.pose.position = Vector3::new(0.01 * t.sin(), -0.01, 0.005 * (2.0 * t).cos());
        c.pose.roll = 0.05 * t.sin();
        c.pose.pitch = -0.04;
        c.pose.yaw = 0.06 * (0.5 * t).sin();
        c
    };
    let s = run.run(&terrain, 400, 0.01, cmd);
    let drift = stance_drift(&s);
    assert!(drift < 1e-9, "stance drift {drift:e} m");
    let spread = |f: fn(&TerrainPose) -> f64| {
        let v = s.iter().map(|x| f(&x.q_ter));
        v.clone().fold(f64::NEG_INFINITY, f64::max) - v.fold(f64::INFINITY, f64::min)
    };
    let (dz, alpha, beta) = (spread(|p| p.dz), spread(|p| p.alpha), spread(|p| p.beta));
    assert!(
        dz > 1e-3 && alpha > 0.01 && beta > 0.01,
        "Q_ter varied by δz {dz}, α {alpha}, β {beta}"
    );
}

#[test]
fn eq17_swing_feet_touch_down_on_the_terrain() {
    let terrain = GENTLE;
    for gait in [GaitKind::Tripod, GaitKind::RippleSmooth] {
        for (what, twist) in COMMANDS {
            for fit in [FitMode::Off, FitMode::Full] {
                let mut run = Run::new(&terrain, CommandLimits::default(), fit);
                let s = run.run(&terrain, 500, 0.01, walk(twist, gait));
                let mut touchdowns = 0;
                for w in s.windows(2) {
                    for leg in 0..6 {
                        let p = w[1].feet[leg];
                        let above = p.z - terrain.height(p.x, p.y);
                        match (w[0].phases[leg], w[1].phases[leg]) {
                            (LegPhase::Swing(_), LegPhase::Stance) => {
                                touchdowns += 1;
                                assert!(above.abs() < 1e-12, "{gait} {what}: {above:e} m");
                            }
                            (_, LegPhase::Swing(sw)) => {
                                // Above the ground by the lift profile, eq (17).
                                let z_gait = sw.lift_height
                                    * hexapod_core::gait::lift_profile(sw.progress());
                                assert!((above - z_gait).abs() < 1e-12, "{gait} {what}");
                            }
                            _ => {}
                        }
                    }
                }
                assert!(touchdowns >= 12, "{gait} {what}: {touchdowns} touchdowns");
            }
        }
    }
}

#[test]
fn the_body_follows_the_commanded_twist_over_many_cycles() {
    let terrain = Flat::default();
    for (what, twist) in COMMANDS {
        let mut run = Run::new(&terrain, CommandLimits::default(), FitMode::Off);
        let dt = 0.01;
        let s = run.run(&terrain, 2000, dt, walk(twist, GaitKind::Tripod));
        // After the acceleration ramp (< 1 s) the twist is executed exactly: the gait frame
        // moves by the exponential of the twist.
        let (a, b) = (&s[100], &s[2000]);
        let d = gait_increment(&twist, b.t - a.t);
        let expected = a.t_tr
            * Isometry3::from_parts(
                Vector3::new(d.x, d.y, 0.0).into(),
                UnitQuaternion::from_axis_angle(&Vector3::z_axis(), d.rot_z),
            );
        let err = (b.t_tr.translation.vector - expected.translation.vector).norm();
        let rot_err = b.t_tr.rotation.angle_to(&expected.rotation);
        assert!(
            err < 1e-9 && rot_err < 1e-9,
            "{what}: {err:e} m, {rot_err:e} rad"
        );
        // Body velocity from differences of T_gb (= T_tr here), in the body frame.
        for w in s[100..].windows(2) {
            let rel = w[0].t_tr.inverse() * w[1].t_tr;
            let v = rel.translation.vector / dt;
            let omega = rel.rotation.scaled_axis().z / dt;
            let tol = 0.5 * twist.yaw_rate.abs() * dt * (twist.vx.hypot(twist.vy)) + 1e-12;
            assert!(
                (v.x - twist.vx).abs() <= tol && (v.y - twist.vy).abs() <= tol,
                "{what}"
            );
            assert!((omega - twist.yaw_rate).abs() < 1e-9, "{what}");
        }
        // The feet kept up: every stance is centred on the neutral endpoint in the gait frame.
        let model = HexapodModel::phantomx();
        for leg in LegId::ALL {
            let i = leg.index();
            let mut td: Option<Vector3<f64>> = None;
            for w in s[150..].windows(2) {
                let local = (w[1].t_tr.inverse() * w[1].feet[i]).coords;
                match (w[0].phases[i], w[1].phases[i]) {
                    (LegPhase::Swing(_), LegPhase::Stance) => td = Some(local),
                    (LegPhase::Stance, LegPhase::Swing(_)) => {
                        let prev = (w[0].t_tr.inverse() * w[0].feet[i]).coords;
                        if let Some(td) = td {
                            let mid = 0.5 * (td + prev);
                            let off = (mid - model.neutral_foot(leg)).xy().norm();
                            assert!(
                                off < 0.06 * dt,
                                "{what} {leg}: stance centred {off:e} m off"
                            );
                        }
                    }
                    _ => {}
                }
            }
        }
    }
}

#[test]
fn stopping_puts_every_foot_down_re_centred_within_one_extra_cycle() {
    let terrain = Flat::default();
    let model = HexapodModel::phantomx();
    for gait in [GaitKind::Tripod, GaitKind::Ripple, GaitKind::AmbleSmooth] {
        let mut run = Run::new(&terrain, CommandLimits::default(), FitMode::Off);
        let stop = 3.0;
        let cmd = move |t: f64| {
            let v = if t < stop { 0.06 } else { 0.0 };
            walk(Twist::new(v, 0.0, 0.3 * v / 0.06), gait)(t)
        };
        let dt = 0.01;
        let cycle = gait.gait().cycle_time();
        let s = run.run(
            &terrain,
            ((stop + 2.0 * cycle + 1.0) / dt) as usize,
            dt,
            cmd,
        );
        // The twist ramps down at the acceleration limit (0.3 rad/s at 3 rad/s²: 0.1 s), then
        // one extra cycle, then standing.
        let stood = s
            .iter()
            .find(|x| x.t > stop && x.mode == GaitMode::Standing)
            .expect("stops");
        assert!(
            stood.t <= stop + 0.13 + cycle + dt,
            "{gait}: stood at {}",
            stood.t
        );
        let last = s.last().unwrap();
        assert_eq!(last.mode, GaitMode::Standing);
        for leg in LegId::ALL {
            let local = (last.t_tr.inverse() * last.feet[leg.index()]).coords;
            let off = (local - model.neutral_foot(leg)).norm();
            assert!(off < 1e-9, "{gait} {leg}: {off:e} m from neutral");
        }
        assert!(stance_drift(&s) < 1e-9);
        // Starting again works from the standing state.
        let s2 = run.run(&terrain, 100, dt, walk(Twist::new(0.05, 0.0, 0.0), gait));
        assert!(s2.iter().any(|x| x.phases.iter().any(LegPhase::is_swing)));
        assert!(stance_drift(&s2) < 1e-9);
    }
}

/// Largest world displacement of any foot between ticks, divided by dt (m/s).
fn max_foot_speed(s: &[Sample]) -> f64 {
    s.windows(2)
        .flat_map(|w| (0..6).map(move |l| (w[1].feet[l] - w[0].feet[l]).norm() / (w[1].t - w[0].t)))
        .fold(0.0, f64::max)
}

#[test]
fn feet_move_without_jumps_through_start_stop_and_gait_switches() {
    let terrain = GENTLE;
    let mut run = Run::new(&terrain, CommandLimits::default(), FitMode::Off);
    let cmd = |t: f64| {
        let (gait, v) = match t {
            t if t < 2.0 => (GaitKind::Tripod, 0.06),
            t if t < 4.0 => (GaitKind::Ripple, 0.04),
            t if t < 5.0 => (GaitKind::Amble, 0.05),
            t if t < 7.0 => (GaitKind::Wave, 0.03),
            _ => (GaitKind::Tripod, 0.0),
        };
        walk(Twist::new(v, 0.2 * v, 2.0 * v), gait)(t)
    };
    let s = run.run(&terrain, 1800, 0.005, cmd);
    assert!(stance_drift(&s) < 1e-9);
    // Peak swing speeds reach ~0.7 m/s horizontally (a long ripple push after a switch
    // from tripod) and ~0.45 m/s vertically at 30 mm lift; a jump of 1 cm in one 5 ms tick
    // would be 2 m/s.
    let v = max_foot_speed(&s);
    assert!(v < 1.2, "a foot jumped: {v} m/s");
    assert!(s.iter().all(|x| !x.ik_failed), "IK failed");
    assert_eq!(s.last().unwrap().mode, GaitMode::Standing);
    // Touchdowns are soft: the last swing tick before each touchdown moves slowly upwards or
    // downwards, and so does the first.
    for w in s.windows(3) {
        for leg in 0..6 {
            if w[1].phases[leg].is_swing() && !w[2].phases[leg].is_swing() {
                let vz = (w[2].feet[leg].z - w[1].feet[leg].z) / 0.005;
                let h = |p: &Point3<f64>| terrain.height(p.x, p.y);
                let vz_rel = vz - (h(&w[2].feet[leg]) - h(&w[1].feet[leg])) / 0.005;
                assert!(vz_rel.abs() < 0.01, "touchdown at {vz_rel} m/s");
            }
        }
    }
}

#[test]
fn the_trajectory_does_not_depend_on_the_control_rate() {
    let terrain = GENTLE;
    let limits = CommandLimits {
        max_acceleration: 1e6,
        max_yaw_acceleration: 1e6,
        ..CommandLimits::default()
    };
    // Within the stride budget even while the gait settles, so no limit switches at a
    // tick-quantised instant.
    let twist = Twist::new(0.02, 0.01, 0.05);
    let runs: Vec<Vec<Sample>> = [0.01f64, 0.004, 0.0125]
        .into_iter()
        .map(|dt| {
            let mut r = Run::new(&terrain, limits, FitMode::Off);
            r.run(
                &terrain,
                (2.0 / dt).round() as usize,
                dt,
                walk(twist, GaitKind::Ripple),
            )
        })
        .collect();
    let at = |s: &[Sample], t: f64| *s.iter().find(|x| (x.t - t).abs() < 1e-9).unwrap();
    for t in [0.5, 1.0, 1.5, 2.0] {
        let a = at(&runs[0], t);
        for other in &runs[1..] {
            let b = at(other, t);
            let d = (a.t_tr.translation.vector - b.t_tr.translation.vector).norm();
            assert!(d < 1e-9, "T_tr at {t}: {d:e}");
            for leg in 0..6 {
                let d = (a.feet[leg] - b.feet[leg]).norm();
                assert!(d < 1e-9, "foot {leg} at {t}: {d:e} m");
            }
        }
    }
}

#[test]
fn ik_failures_keep_the_last_valid_targets_and_are_reported() {
    let terrain = Flat::default();
    let limits = CommandLimits {
        max_body_offset: Vector3::new(0.03, 0.03, 0.3),
        ..CommandLimits::default()
    };
    let mut run = Run::new(&terrain, limits, FitMode::Off);
    let raise = |t: f64| {
        let mut c = Command::default();
        c.pose.position.z = if t < 2.5 { 0.25 } else { 0.0 };
        c
    };
    let feedback = Feedback::default();
    let mut failed_at = None;
    for i in 0..500 {
        let t = run.data.time() + 0.01;
        let cmd = raise(t);
        let before = *run.data.targets();
        let input = hexapod_core::TickInput {
            command: &cmd,
            feedback: &feedback,
            terrain: &terrain,
            dt: 0.01,
        };
        let targets = run
            .controller
            .tick(&mut run.data, &input)
            .expect("IK failures are not tick errors");
        for leg in LegId::ALL {
            if run.data.ik_error(leg).is_some() {
                failed_at.get_or_insert(i);
                let k = 3 * leg.index();
                assert_eq!(targets.position[k..k + 3], before.position[k..k + 3]);
                assert_eq!(run.data.joints()[leg].to_array(), before.position[k..k + 3]);
            }
        }
        assert!(targets.position.iter().all(|v| v.is_finite()));
    }
    let failed_at = failed_at.expect("raising the body 0.25 m is out of reach");
    // At 0.1 m/s the body passes the reach of the legs (≈ 0.18 m extra height) in < 2 s.
    assert!(failed_at < 200, "failed at tick {failed_at}");
    // Back down, everything is reachable again and the flags are cleared.
    assert!(!run.data.any_ik_error());
}

#[test]
fn bad_time_steps_commands_and_foreign_data_are_refused_without_changing_state() {
    let terrain = Flat::default();
    let mut run = Run::new(&terrain, CommandLimits::default(), FitMode::Off);
    let cmd = walk(Twist::new(0.05, 0.0, 0.0), GaitKind::Tripod)(0.0);
    let feedback = Feedback::default();
    let max = GaitKind::Tripod.gait().max_time_step();
    for dt in [0.0, -0.01, f64::NAN, max * 1.01] {
        let before = run.data;
        let input = hexapod_core::TickInput {
            command: &cmd,
            feedback: &feedback,
            terrain: &terrain,
            dt,
        };
        let e = run.controller.tick(&mut run.data, &input).unwrap_err();
        assert!(
            matches!(e, ControllerError::TimeStep { max: m, .. } if m == max),
            "{e}"
        );
        assert!(before == run.data, "state changed on a refused tick");
    }
    let mut nan = cmd;
    nan.twist.vy = f64::INFINITY;
    let input = hexapod_core::TickInput {
        command: &nan,
        feedback: &feedback,
        terrain: &terrain,
        dt: 0.01,
    };
    let before = run.data;
    let e = run.controller.tick(&mut run.data, &input).unwrap_err();
    assert_eq!(e.to_string(), "command twist.vy = inf is not finite");
    assert!(before == run.data, "state changed on a refused command");
    // Data made by another controller (here: another terrain fit) is refused, as
    // Pinocchio's model.check(data) would; the same settings give the same fingerprint.
    let other = Run::new(&terrain, CommandLimits::default(), FitMode::Full);
    let twin = Run::new(&terrain, CommandLimits::default(), FitMode::Off);
    let mut foreign = other.data;
    let input = hexapod_core::TickInput {
        command: &cmd,
        feedback: &feedback,
        terrain: &terrain,
        dt: 0.01,
    };
    let e = run.controller.tick(&mut foreign, &input).unwrap_err();
    assert!(matches!(e, ControllerError::DataMismatch { .. }), "{e}");
    assert!(e.to_string().contains("made for another controller"), "{e}");
    assert!(foreign == other.data, "foreign data changed");
    let mut own = twin.data;
    run.controller
        .tick(&mut own, &input)
        .expect("equal settings, equal fingerprint");
}

#[test]
fn limits_keep_every_gait_reachable() {
    // Commands far beyond the limits, saturated by the speed, yaw-rate and stride limits:
    // in every direction, with and without turning, no foot leaves the workspace.
    let terrain = Flat::default();
    for gait in GaitKind::ALL {
        for k in 0..8 {
            let a = f64::from(k) * core::f64::consts::FRAC_PI_4;
            for yaw_rate in [-3.0, 0.0, 3.0] {
                let twist = Twist::new(0.5 * a.cos(), 0.5 * a.sin(), yaw_rate);
                let mut run = Run::new(&terrain, CommandLimits::default(), FitMode::Off);
                let ticks = ((2.0 * gait.gait().cycle_time() + 0.5) / 0.02) as usize;
                let s = run.run(&terrain, ticks, 0.02, walk(twist, gait));
                assert!(run.data.saturation().any());
                assert!(
                    s.iter().all(|x| !x.ik_failed),
                    "{gait} at {twist:?}: IK failed"
                );
            }
        }
    }
    // Pure yaw at the limit.
    let mut run = Run::new(&terrain, CommandLimits::default(), FitMode::Off);
    let s = run.run(
        &terrain,
        300,
        0.01,
        walk(Twist::new(0.0, 0.0, 9.0), GaitKind::Tripod),
    );
    assert!(s.iter().all(|x| !x.ik_failed));
    assert!((run.data.twist().yaw_rate - 0.8).abs() < 1e-12);
}

#[test]
fn joint_speed_targets_reach_the_new_angles_in_one_tick() {
    let terrain = Flat::default();
    let mut run = Run::new(&terrain, CommandLimits::default(), FitMode::Off);
    run.run(
        &terrain,
        50,
        0.01,
        walk(Twist::new(0.05, 0.0, 0.1), GaitKind::Tripod),
    );
    let before = *run.data.targets();
    run.run(
        &terrain,
        1,
        0.01,
        walk(Twist::new(0.05, 0.0, 0.1), GaitKind::Tripod),
    );
    let after = run.data.targets();
    for k in 0..18 {
        let expected = (after.position[k] - before.position[k]).abs() / 0.01;
        assert!((after.speed[k] - expected).abs() < 1e-12, "joint {k}");
    }
    assert!(after.speed.iter().any(|&v| v > 0.01), "the legs move");
}
