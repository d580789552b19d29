//! Servo model tests against the AX-12A's published numbers (ROBOTIS e-Manual, AX-12A).

// Exact comparisons: zero drive and held values are exact by construction.
#![allow(clippy::float_cmp)]

use super::*;

/// A joint of inertia `inertia` (kg·m²) driven by the servo and an external torque,
/// integrated like the physics engine does: implicit damping, semi-implicit Euler.
struct Bench {
    servo: Ax12,
    inertia: f64,
    angle: f64,
    velocity: f64,
}

impl Bench {
    fn new(params: ServoParams) -> Self {
        // About a leg's inertia about its coxa axis (kg·m²).
        let inertia = 2e-3;
        Bench {
            servo: Ax12::new(params, 0.0).unwrap(),
            inertia,
            angle: 0.0,
            velocity: 0.0,
        }
    }

    fn run(&mut self, seconds: f64, external: f64) {
        let dt = 1e-3;
        for _ in 0..(seconds / dt).round() as usize {
            let d = self.servo.control(dt, self.angle, self.velocity);
            self.velocity = (self.inertia * self.velocity + dt * (d.torque + external))
                / (self.inertia + dt * d.damping);
            self.angle += dt * self.velocity;
            self.servo.observe(dt, self.angle, self.velocity);
        }
    }
}

fn quiet() -> ServoParams {
    ServoParams {
        load_noise_std: 0.0,
        ..ServoParams::default()
    }
}

#[test]
fn holds_position_without_drive_inside_the_margin() {
    let mut s = Ax12::new(quiet(), 0.0).unwrap();
    // Goal one tick away: inside the default margin of 1, no drive.
    s.set_goal_position(513);
    let d = s.control(1e-3, 0.0, 0.0);
    assert_eq!(d.torque, 0.0);
    // Two ticks: punch + (2 − 1)/32 of full drive, CCW.
    s.set_goal_position(514);
    let d = s.control(1e-3, 0.0, 0.0);
    let expected = 1.5 * (32.0 / 1023.0 + 1.0 / 32.0);
    assert!((d.torque - expected).abs() < 1e-12, "{}", d.torque);
    assert!((d.damping - 1.5 / 6.178_465_552_059_927).abs() < 1e-12);
    // The potentiometer quantises: 0.4 tick of true error is no error.
    s.set_goal_position(512);
    let d = s.control(1e-3, 0.4 * RAD_PER_TICK, 0.0);
    assert_eq!(d.torque, 0.0);
}

#[test]
fn unloaded_joint_reaches_the_no_load_speed() {
    // Moving Speed 0 and a far goal: full duty, terminal speed ω₀ = 59 rpm.
    let mut b = Bench::new(quiet());
    b.servo.set_goal_position(1000);
    b.run(0.2, 0.0);
    assert!(
        (b.velocity - 6.178_465_552_059_927).abs() < 0.01,
        "{}",
        b.velocity
    );
    assert!((b.servo.duty() - 1.0).abs() < 1e-12);
    // Output torque at no-load speed is ~0.
    assert!(b.servo.output_torque().abs() < 0.01);
}

#[test]
fn stalled_joint_produces_the_stall_torque() {
    // An external torque slightly above stall holds the joint still against full drive:
    // the motor outputs its 1.5 N·m and the joint creeps backwards only slowly.
    let mut b = Bench::new(ServoParams {
        overload_time: 100.0,
        ..quiet()
    });
    b.servo.set_goal_position(1000);
    b.run(0.5, -1.5);
    assert!(b.velocity.abs() < 1e-6, "{}", b.velocity);
    assert!((b.servo.output_torque() - 1.5).abs() < 1e-4);
    // Present Load reads 100 % CCW.
    let mut rng = SplitMix64::new(0);
    assert_eq!(b.servo.present_load(&mut rng), 1023);
}

#[test]
fn moving_speed_limits_the_joint_speed() {
    let mut b = Bench::new(quiet());
    b.servo.set_moving_speed(200); // 200 × 0.111 rpm = 2.325 rad/s
    b.servo.set_goal_position(900);
    b.run(0.3, 0.0);
    let expected = 200.0 * RAD_S_PER_SPEED_UNIT;
    assert!(
        (b.velocity - expected).abs() < 0.02 * expected,
        "{}",
        b.velocity
    );
    // And it stops at the goal, within the compliance margin plus quantisation.
    b.run(2.0, 0.0);
    let ticks = ax12::rad_to_ticks_f64(b.angle);
    assert!((ticks - 900.0).abs() <= 1.5, "{ticks}");
    assert!(b.velocity.abs() < 1e-3);
}

#[test]
fn static_load_sag_follows_the_compliance_slope() {
    // Holding 0.3 N·m (20 % of stall) with slope 32, margin 1, punch 32: the joint sags until
    // punch + (|e| − 1)/32 = 0.2, i.e. |e| = 1 + 32·(0.2 − 32/1023) ≈ 6.4 ticks; the
    // quantised position makes it settle on a tick that delivers at least the load.
    // The joint may dither across that tick boundary (as a real AX-12A buzzes), so the
    // torque is checked on average.
    let mut b = Bench::new(quiet());
    b.run(1.0, -0.3);
    let (mut torque, mut load, mut sag) = (0.0, 0.0, 0.0);
    let mut rng = SplitMix64::new(0);
    let n = 1000;
    for _ in 0..n {
        b.run(1e-3, -0.3);
        torque += b.servo.output_torque() / f64::from(n);
        load += ax12::load_fraction(b.servo.present_load(&mut rng)) * 1.5 / f64::from(n);
        sag += (512.0 - ax12::rad_to_ticks_f64(b.angle)) / f64::from(n);
    }
    assert!((6.0..=7.5).contains(&sag), "sag {sag} ticks");
    assert!((torque - 0.3).abs() < 1e-3, "{torque}");
    assert!((load - 0.3).abs() <= 1.5 / 1023.0, "{load}");
}

#[test]
fn present_load_noise_is_seeded_with_the_given_spread() {
    let mut s = Ax12::new(ServoParams::default(), 0.0).unwrap();
    s.output_torque = 0.75; // 50 %: 511.5 units
    let sample = |seed: u64| {
        let mut rng = SplitMix64::new(seed);
        (0..20_000)
            .map(|_| f64::from(s.present_load(&mut rng) & 0x3FF))
            .collect::<Vec<_>>()
    };
    let a = sample(7);
    assert_eq!(a, sample(7));
    assert_ne!(a, sample(8));
    let mean = a.iter().sum::<f64>() / a.len() as f64;
    let var = a.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / a.len() as f64;
    assert!((mean - 511.5).abs() < 0.3, "{mean}");
    // σ = 10 units plus the rounding's 1/12.
    assert!(
        (var.sqrt() - (100.0f64 + 1.0 / 12.0).sqrt()).abs() < 0.3,
        "{}",
        var.sqrt()
    );
}

#[test]
fn sustained_overload_shuts_the_servo_down_and_torque_limit_recovers_it() {
    let params = quiet();
    let mut b = Bench::new(params);
    b.servo.set_goal_position(700);
    // 2 N·m against a 1.5 N·m servo: saturated; after overload_time the shutdown trips.
    b.run(params.overload_time * 0.9, -2.0);
    assert_eq!(b.servo.alarm(), 0);
    b.run(params.overload_time * 0.2, -2.0);
    assert_eq!(b.servo.alarm(), OVERLOAD_BIT);
    assert!(b.servo.is_shut_down());
    assert_eq!(b.servo.torque_limit(), 0);
    assert_eq!(b.servo.duty(), 0.0);
    // With Torque Limit 0 the joint is driven by the load, braked by back-EMF only.
    b.run(0.2, -0.1);
    assert!(b.velocity < 0.0);
    assert!(b.servo.output_torque() > 0.0); // braking opposes the motion
    b.servo.set_torque_limit(1023);
    assert_eq!(b.servo.alarm(), 0);
    assert!(!b.servo.is_shut_down());
}

#[test]
fn torque_off_coasts() {
    let mut s = Ax12::new(quiet(), 0.0).unwrap();
    s.set_goal_position(800);
    s.set_torque_enabled(false);
    assert_eq!(s.control(1e-3, 0.0, 1.0), Drive::default());
    s.set_torque_enabled(true);
    assert!(s.control(1e-3, 0.0, 0.0).torque > 0.0);
}

#[test]
fn control_runs_at_its_own_period() {
    // With a 2 kHz caller the duty is recomputed every other call (1 kHz internal loop).
    let mut s = Ax12::new(quiet(), 0.0).unwrap();
    s.set_goal_position(600);
    let first = s.control(5e-4, 0.0, 0.0);
    assert!(first.torque > 0.0);
    s.set_goal_position(512);
    assert_eq!(s.control(5e-4, 0.0, 0.0), first); // held
    assert_eq!(s.control(5e-4, 0.0, 0.0).torque, 0.0); // updated
}

/// A stiffer compliance slope holds an external load with less sag; a slope outside its
/// register range is refused, naming it, and changes nothing.
#[test]
fn compliance_written_at_run_time_changes_the_sag() {
    let sag = |slope: u8| {
        let mut b = Bench::new(ServoParams::default());
        b.servo.set_compliance([1, 1], [slope, slope], 32).unwrap();
        b.run(1.0, 0.3);
        b.angle.abs()
    };
    let (soft, stiff) = (sag(128), sag(8));
    assert!(
        stiff < 0.5 * soft,
        "slope 8: {stiff} rad, slope 128: {soft} rad"
    );
    let mut s = Ax12::new(ServoParams::default(), 0.0).unwrap();
    let e = s.set_compliance([1, 1], [0, 32], 32).unwrap_err();
    assert!(e.to_string().contains("cw_compliance_slope"), "{e}");
    assert_eq!(s.params().cw_compliance_slope, 32);
}

/// The torque model's servo law (`hexapod_core::servo::ax12::ServoLaw`, which the
/// `deflection` stance-force model evaluates) is this servo's output torque: for goals and
/// angles on and off the tick grid, inside the dead band, on the slope and saturated, at
/// rest and moving either way.
#[test]
fn core_servo_law_is_the_output_torque() {
    let law = ax12::ServoLaw::FACTORY;
    let dt = 1e-3;
    for goal_ticks in [512.0, 513.0, 515.4, 530.0, 498.0, 700.0, 300.0] {
        for (angle_ticks, velocity) in [(512.0, 0.0), (511.6, 1.5), (520.2, -2.0), (505.0, 4.0)] {
            let angle = ax12::ticks_to_rad(0) + angle_ticks * RAD_PER_TICK;
            let goal = ax12::ticks_to_rad(0) + goal_ticks * RAD_PER_TICK;
            let mut s = Ax12::new(quiet(), angle).unwrap();
            s.set_goal_position(ax12::rad_to_ticks(goal).unwrap());
            s.control(dt, angle, velocity);
            s.observe(dt, angle, velocity);
            let model = law.torque(goal, angle, velocity);
            assert!(
                (s.output_torque() - model).abs() < 1e-12,
                "goal {goal_ticks}, angle {angle_ticks}, speed {velocity}: sim {} model {model}",
                s.output_torque()
            );
        }
    }
}
