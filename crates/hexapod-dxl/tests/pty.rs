//! The bus, the platform and the calibration steps against the AX-12A emulator on a
//! pseudo-terminal, and the bus against scripted (misbehaving) servos.
//!
//! pty pairs are not thread-safe (serialport 4.10.1's own tests, `tests/test_tty.rs`): every
//! test holds [`PTY`] for its whole run, so they execute one at a time.

// Parallel 18-vectors (targets, feedback, config) are compared index by index.
#![allow(clippy::needless_range_loop)]

use hexapod_core::{Joint, JointTargets, LegId, Platform};
use hexapod_dxl::ax12;
use hexapod_dxl::bus::{Bus, BusError, BusOptions, StatusReturnLevel, wire_time};
use hexapod_dxl::calibration;
use hexapod_dxl::config::{RobotConfig, joint_index};
use hexapod_dxl::emulator::{EmulatedServo, Emulator, EmulatorHandle, EmulatorOptions};
use hexapod_dxl::platform::{DxlPlatform, GOAL_TOLERANCE, JointFault, PlatformError};
use hexapod_dxl::protocol1::{self, BROADCAST_ID, ErrorBits};
use serialport::{SerialPort, TTYPort};
use std::io::{Read, Write};
use std::sync::Mutex;
use std::time::{Duration, Instant};

static PTY: Mutex<()> = Mutex::new(());

fn serial() -> std::sync::MutexGuard<'static, ()> {
    PTY.lock().unwrap_or_else(|p| p.into_inner())
}

/// Margin for the reply timeout: generous, since on a shared 2-core machine a healthy reply
/// can wait a hundred milliseconds and more for a CPU (a late reply would be a retry, and the
/// exact packet counts asserted here a race); each absent servo costs three of it.
const MARGIN: Duration = Duration::from_millis(500);

fn options(baud: u32) -> BusOptions {
    BusOptions {
        baud,
        margin: MARGIN,
        retries: 2,
        ..BusOptions::default()
    }
}

fn open(handle: &EmulatorHandle, baud: u32) -> Bus {
    let port = serialport::new(handle.port_name(), baud)
        .timeout(MARGIN)
        .open()
        .expect("open the emulator's pty");
    Bus::new(port, options(baud))
}

fn single(id: u8) -> EmulatorHandle {
    EmulatorHandle::spawn(Emulator::new(
        vec![EmulatedServo::new(id, 512)],
        EmulatorOptions::default(),
    ))
    .unwrap()
}

fn phantomx(baud: u32) -> EmulatorHandle {
    let mut emu = Emulator::phantomx(EmulatorOptions {
        baud,
        ..EmulatorOptions::default()
    });
    let reg = ax12::register_of_baud(baud).unwrap();
    for id in hexapod_dxl::config::PHANTOMX_IDS {
        let s = emu.servo_mut(id).unwrap();
        // Factory servos are at 1 Mbps; put them on this line as a user would have.
        let f = frame(protocol1::write(id, ax12::BAUD_RATE.address, &[reg]).unwrap());
        s.execute(&f);
        let f = frame(protocol1::write(id, ax12::RETURN_DELAY_TIME.address, &[0]).unwrap());
        s.execute(&f);
    }
    EmulatorHandle::spawn(emu).unwrap()
}

fn frame(p: protocol1::Packet) -> protocol1::Frame {
    let mut d = protocol1::Decoder::instruction();
    p.as_bytes().iter().for_each(|&b| d.push(b));
    d.poll().unwrap().unwrap()
}

fn platform(handle: &EmulatorHandle, config: RobotConfig) -> DxlPlatform {
    let mut bus = open(handle, config.baud);
    for id in config.ids() {
        bus.set_return_delay(id, 0);
    }
    DxlPlatform::new(bus, config)
}

#[test]
fn scan_finds_the_stock_phantomx_and_absent_ids_time_out() {
    let _g = serial();
    let h = phantomx(1_000_000);
    let mut bus = open(&h, 1_000_000);
    let found = bus.scan(0..=20).unwrap();
    let mut ids: Vec<u8> = found.iter().map(|(id, _)| *id).collect();
    ids.sort_unstable();
    assert_eq!(ids, (1..=18).collect::<Vec<u8>>());
    assert!(found.iter().all(|(_, m)| *m == ax12::AX12A_MODEL_NUMBER));
    match bus.ping(42) {
        Err(BusError::Timeout {
            id: 42,
            timeout,
            attempts: 3,
        }) => {
            // PING (6) + status (6) at 1 Mbps + factory RDT 500 µs + margin.
            assert_eq!(
                timeout,
                wire_time(12, 1_000_000) + Duration::from_micros(500) + MARGIN
            );
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn write_read_reg_write_action_and_reset_behave_like_an_ax12() {
    let _g = serial();
    let h = single(7);
    let mut bus = open(&h, 1_000_000);
    bus.write_register(7, &ax12::CW_COMPLIANCE_MARGIN, 3)
        .unwrap();
    assert_eq!(
        bus.read_register(7, &ax12::CW_COMPLIANCE_MARGIN).unwrap(),
        3
    );
    // REG_WRITE is held until ACTION.
    bus.reg_write(7, ax12::LED.address, &[1]).unwrap();
    assert_eq!(bus.read_u8(7, ax12::LED.address).unwrap(), 0);
    assert_eq!(bus.read_u8(7, ax12::REGISTERED.address).unwrap(), 1);
    let before = bus.stats();
    bus.action(BROADCAST_ID).unwrap();
    assert_eq!(
        bus.stats().since(&before).rx_bytes,
        0,
        "no reply to broadcast"
    );
    assert_eq!(bus.read_u8(7, ax12::LED.address).unwrap(), 1);
    assert_eq!(bus.read_u8(7, ax12::REGISTERED.address).unwrap(), 0);
    // ACTION with nothing registered is refused with the Instruction bit.
    match bus.action(7) {
        Err(BusError::Status {
            id: 7, refusals, ..
        }) => {
            assert_eq!(refusals, ErrorBits(ErrorBits::INSTRUCTION));
        }
        other => panic!("{other:?}"),
    }
    // RESET: the servo comes back as ID 1 with factory values.
    bus.reset(7).unwrap();
    assert!(matches!(bus.ping(7), Err(BusError::Timeout { id: 7, .. })));
    assert_eq!(bus.model_number(1).unwrap(), 12);
    assert_eq!(
        bus.read_register(1, &ax12::CW_COMPLIANCE_MARGIN).unwrap(),
        1
    );
}

#[test]
fn refusals_are_errors_and_alarms_are_reported() {
    let _g = serial();
    let h = single(3);
    let mut bus = open(&h, 1_000_000);
    // Present Position is read-only; Torque Enable accepts 0..1.
    for (addr, data) in [(36u8, vec![0u8, 2]), (24, vec![2])] {
        match bus.write(3, addr, &data) {
            Err(BusError::Status {
                id: 3, refusals, ..
            }) => {
                assert_eq!(refusals, ErrorBits(ErrorBits::RANGE), "address {addr}");
            }
            other => panic!("{other:?}"),
        }
    }
    // The client-side range check refuses before sending.
    let before = bus.stats();
    assert!(matches!(
        bus.write_register(3, &ax12::GOAL_POSITION, 1024),
        Err(BusError::Range {
            id: 3,
            value: 1024,
            ..
        })
    ));
    assert_eq!(bus.stats().since(&before).packets, 0);
    // Overheating is in the default shutdown mask: the alarm is reported on every reply and
    // Torque Limit drops to 0.
    h.lock()
        .servo_mut(3)
        .unwrap()
        .inject_alarm(ErrorBits(ErrorBits::OVERHEATING));
    let mut b = [0u8; 2];
    let alarms = bus.read(3, ax12::TORQUE_LIMIT.address, &mut b).unwrap();
    assert_eq!(alarms, ErrorBits(ErrorBits::OVERHEATING));
    assert_eq!(u16::from_le_bytes(b), 0);
    // A goal outside the angle limits: executed, Angle Limit alarm, servo stays inside.
    h.lock().servo_mut(3).unwrap().inject_alarm(ErrorBits(0));
    bus.write_register(3, &ax12::CCW_ANGLE_LIMIT, 600).unwrap();
    let alarms = bus.write_register(3, &ax12::GOAL_POSITION, 700).unwrap();
    assert_eq!(alarms, ErrorBits(ErrorBits::ANGLE_LIMIT));
    assert_eq!(bus.read_register(3, &ax12::GOAL_POSITION).unwrap(), 600);
}

#[test]
fn status_return_level_is_tracked_per_servo() {
    let _g = serial();
    let h = single(4);
    let mut bus = open(&h, 1_000_000);
    bus.write_register(4, &ax12::STATUS_RETURN_LEVEL, 1)
        .unwrap();
    assert_eq!(bus.status_return_level(4), StatusReturnLevel::PingRead);
    // A WRITE is now unanswered, and the bus does not wait for it: had it waited for the
    // reply that never comes, the write would have ended in a timeout.
    let (before, sent) = (bus.stats(), h.stats().tx_bytes);
    bus.write_register(4, &ax12::LED, 1).unwrap();
    assert_eq!(bus.stats().since(&before).rx_bytes, 0);
    assert_eq!(h.stats().tx_bytes, sent, "the servo did not answer");
    assert_eq!(bus.read_u8(4, ax12::LED.address).unwrap(), 1);
    bus.write_register(4, &ax12::STATUS_RETURN_LEVEL, 0)
        .unwrap();
    assert!(matches!(
        bus.read_u8(4, ax12::LED.address),
        Err(BusError::NoReplyExpected { id: 4, .. })
    ));
    // PING is always answered.
    bus.ping(4).unwrap();
    // If the bus is told the wrong level, the missing reply is a timeout naming the servo.
    bus.set_status_return_level(4, StatusReturnLevel::All);
    assert!(matches!(
        bus.write_register(4, &ax12::LED, 0),
        Err(BusError::Timeout { id: 4, .. })
    ));
}

/// A scripted servo on a raw pty pair: answers each request with the next scripted bytes.
fn scripted(replies: Vec<Vec<u8>>) -> (Bus, std::thread::JoinHandle<usize>) {
    let (mut master, slave) = TTYPort::pair().unwrap();
    master.set_timeout(Duration::from_millis(500)).unwrap();
    let t = std::thread::spawn(move || {
        let mut d = protocol1::Decoder::instruction();
        let mut buf = [0u8; 64];
        let mut served = 0;
        'outer: for reply in replies {
            loop {
                // Wait as long as the bus takes to send the next request.
                let n = match master.read(&mut buf) {
                    Ok(n) => n,
                    Err(e) if e.kind() == std::io::ErrorKind::TimedOut => continue,
                    Err(_) => break 'outer,
                };
                buf[..n].iter().for_each(|&b| d.push(b));
                if d.poll().is_some() {
                    break;
                }
            }
            master.write_all(&reply).unwrap();
            served += 1;
        }
        // Keep the master open until the bus closes the slave: a closed master makes the
        // slave report a hang-up even with the last reply still unread.
        while let Err(e) = master.read(&mut buf) {
            if e.kind() != std::io::ErrorKind::TimedOut {
                break;
            }
        }
        served
    });
    (Bus::new(Box::new(slave), options(1_000_000)), t)
}

#[test]
fn scripted_faults_map_to_typed_errors_and_retries() {
    let _g = serial();
    let ok = protocol1::encode_status(5, ErrorBits(0), &[0x34, 0x12])
        .unwrap()
        .as_bytes()
        .to_vec();
    let from_6 = protocol1::encode_status(6, ErrorBits(0), &[0x34, 0x12])
        .unwrap()
        .as_bytes()
        .to_vec();
    let mut corrupt = ok.clone();
    corrupt[5] ^= 0x01;
    let mut noisy = vec![0x00, 0xFF, 0x17, 0xFF, 0xFF, 0xFF];
    noisy.extend_from_slice(&ok);
    let (mut bus, t) = scripted(vec![
        // 1: wrong ID three times -> WrongId.
        from_6.clone(),
        from_6.clone(),
        from_6,
        // 2: corrupted three times -> Checksum.
        corrupt.clone(),
        corrupt.clone(),
        corrupt.clone(),
        // 3: corrupted once, then good -> Ok after one retry.
        corrupt,
        ok,
        // 4: garbage before the reply -> resynchronised.
        noisy,
    ]);
    assert!(matches!(
        bus.read_u16(5, 0),
        Err(BusError::WrongId { id: 5, received: 6 })
    ));
    assert!(matches!(
        bus.read_u16(5, 0),
        Err(BusError::Checksum { id: 5, .. })
    ));
    let r0 = bus.stats().retries;
    assert_eq!(bus.read_u16(5, 0).unwrap(), 0x1234);
    assert_eq!(bus.stats().retries - r0, 1);
    assert_eq!(bus.read_u16(5, 0).unwrap(), 0x1234);
    drop(bus);
    assert_eq!(t.join().unwrap(), 9);
}

/// Bytes of one control tick (one SYNC_WRITE of position + speed, 18 READs of 36-41), and
/// the emulator's modelled wire time, equal the wire minimum (10 bits per byte at `baud`).
fn tick_bytes_at(baud: u32) -> (u64, Duration, Duration) {
    let h = phantomx(baud);
    let mut config = RobotConfig::phantomx(h.port_name());
    config.baud = baud;
    let mut p = platform(&h, config);
    let targets = JointTargets::default();
    p.write(&targets).unwrap(); // first write also switches torque on
    p.read().unwrap();
    let (bus0, emu0, t0) = (p.bus().stats(), h.stats(), Instant::now());
    p.write(&targets).unwrap();
    let fb = p.read().unwrap();
    let elapsed = t0.elapsed();
    assert!(fb.valid.iter().all(|v| *v));
    let d = p.bus().stats().since(&bus0);
    let emu = h.stats();
    assert_eq!(d.packets, 19);
    assert_eq!(d.tx_bytes, 98 + 18 * 8);
    assert_eq!(d.rx_bytes, 18 * 12);
    assert_eq!(emu.rx_bytes - emu0.rx_bytes, d.tx_bytes);
    assert_eq!(emu.tx_bytes - emu0.tx_bytes, d.rx_bytes);
    let modelled = emu.wire_time - emu0.wire_time;
    (d.bytes(), modelled, elapsed)
}

#[test]
fn bytes_and_wire_time_per_tick_are_the_minimum() {
    let _g = serial();
    for baud in [1_000_000, 57_600] {
        let (bytes, modelled, elapsed) = tick_bytes_at(baud);
        assert_eq!(bytes, 458, "baud {baud}");
        // 458 bytes · 10 bits at the line rate (1 Mbps: 4.58 ms).
        let want = wire_time(458, baud).as_secs_f64();
        assert!(
            (modelled.as_secs_f64() - want).abs() < 1e-6,
            "{modelled:?} vs {want}"
        );
        // With modelled bus time a tick cannot be faster than its wire time.
        assert!(elapsed.as_secs_f64() >= want, "{elapsed:?} < {want}");
        eprintln!(
            "tick at {baud} bps: {bytes} bytes, modelled wire {modelled:?}, wall {elapsed:?}"
        );
    }
}

/// Model angles of a standing pose and a sitting pose (rad), inside the model limits.
fn pose(coxa: f64, femur: f64, tibia: f64) -> [f64; 18] {
    core::array::from_fn(|k| [coxa, femur, tibia][k % 3])
}

#[test]
fn platform_round_trip_start_move_and_stop() {
    let _g = serial();
    let h = phantomx(1_000_000);
    let mut config = RobotConfig::phantomx(h.port_name());
    // A reversed, offset joint: RF femur.
    let rf_femur = joint_index(LegId::RF, Joint::Femur);
    config.joints[rf_femur].direction = -1.0;
    config.joints[rf_femur].offset = 0.2;
    // Start from a folded pose set by hand.
    {
        let mut emu = h.lock();
        for (k, id) in config.ids().into_iter().enumerate() {
            let servo = config.joints[k].servo_angle([0.1, -0.3, 1.2][k % 3]);
            emu.servo_mut(id)
                .unwrap()
                .set_present_position(ax12::rad_to_ticks_f64(servo));
        }
    }
    let mut p = platform(&h, config.clone());
    let fb = p.read().unwrap();
    assert!((fb.position[rf_femur] + 0.3).abs() < ax12::RAD_PER_TICK);
    let standing = pose(0.0, 0.35, 1.0);
    // Safe start returns once the servos are there, however late a loaded machine runs.
    let fb = p.safe_start(&standing, 0.4, 50.0).unwrap();
    for k in 0..18 {
        assert!(fb.valid[k]);
        assert!(
            (fb.position[k] - standing[k]).abs() <= GOAL_TOLERANCE,
            "joint {k}: {} vs {}",
            fb.position[k],
            standing[k]
        );
    }
    // The servo itself sits where the offset and direction put it (within the settle
    // tolerance of two ticks and half a tick of reading).
    let servo_ticks = h
        .lock()
        .servo(config.joints[rf_femur].id)
        .unwrap()
        .position();
    let want = ax12::rad_to_ticks_f64(0.2 - 0.35);
    assert!((servo_ticks - want).abs() < 2.5, "{servo_ticks} vs {want}");
    // A move of one joint at a set speed: the reported velocity has the model's sign.
    let mut t = JointTargets {
        position: standing,
        ..JointTargets::default()
    };
    // The move lasts 4.5 s (1.35 rad at 0.3 rad/s), so the servo is still moving when it is
    // read, however late a loaded machine reads it.
    t.position[rf_femur] = -1.0;
    t.speed[rf_femur] = 0.3;
    p.write(&t).unwrap();
    std::thread::sleep(Duration::from_millis(100));
    let mid = p.read().unwrap();
    let v = mid.velocity[rf_femur];
    assert!((v + 0.3).abs() < 0.02, "{v}");
    assert!(mid.position[rf_femur] < 0.35 && mid.position[rf_femur] > -1.0);
    // A target beyond the limit is clamped and reported, not dropped.
    let lim = config.joints[0].max;
    t.position[0] = lim + 0.5;
    p.write(&t).unwrap();
    assert_eq!(p.clamps().len(), 1);
    assert_eq!(p.clamps()[0].joint, 0);
    assert!((p.clamps()[0].applied - lim).abs() < 1e-12);
    // Safe stop: sit, torque off everywhere, confirmed by reading back.
    let sit = pose(0.0, -0.2, 1.4);
    let report = p.safe_stop(&sit, 0.3, 50.0).unwrap();
    assert_eq!(report.torque_off, 18);
    assert!(report.unconfirmed.is_empty());
    assert!(h.lock().servos().iter().all(|s| !s.torque_on()));
    let end = p.read().unwrap();
    for k in 0..18 {
        assert!((end.position[k] - sit[k]).abs() < 0.05, "joint {k}");
    }
}

#[test]
fn lost_servos_alarms_and_reset_servo_detection() {
    let _g = serial();
    let h = phantomx(1_000_000);
    let config = RobotConfig::phantomx(h.port_name());
    let mut p = platform(&h, config);
    let lr_femur = joint_index(LegId::LR, Joint::Femur); // ID 9
    let lf_tibia = joint_index(LegId::LF, Joint::Tibia); // ID 5
    h.lock()
        .servo_mut(5)
        .unwrap()
        .inject_alarm(ErrorBits(ErrorBits::OVERLOAD));
    let unplugged = h.lock().remove_servo(9).unwrap();
    let s0 = p.bus().stats();
    let fb = p.read().unwrap();
    // 17 READs + 3 attempts for the lost servo; in the next tick it is tried once.
    assert_eq!(p.bus().stats().since(&s0).packets, 20);
    let s1 = p.bus().stats();
    assert!(!p.read().unwrap().valid[lr_femur]);
    assert_eq!(p.bus().stats().since(&s1).packets, 18);
    assert_eq!(fb.valid.iter().filter(|v| !**v).count(), 1);
    assert!(!fb.valid[lr_femur]);
    assert_eq!(p.faults()[lr_femur], Some(JointFault::Timeout));
    assert_eq!(p.alarms()[lf_tibia], ErrorBits(ErrorBits::OVERLOAD));
    assert!(matches!(
        p.safe_start(&pose(0.0, 0.3, 1.0), 0.1, 50.0),
        Err(PlatformError::MissingServos { joints }) if joints == ["lr.femur"]
    ));
    // Servo 9 comes back factory-reset: ID 1, colliding with the LF coxa.
    let mut back = unplugged;
    back.execute(&frame(protocol1::reset(9).unwrap()));
    back.set_present_position(300.0); // not where the LF coxa is, so replies differ
    assert_eq!(back.id(), 1);
    h.lock().add_servo(back);
    let r = p
        .detect_reset_servo()
        .unwrap()
        .expect("reset servo detected");
    assert!(r.collision);
    assert!(r.lost.contains(&"lr.femur".to_string()), "{r:?}");
    drop(p);
    drop(h);

    // With the LF coxa moved to ID 19, a servo answering at ID 1 is the evidence.
    let mut emu = Emulator::phantomx(EmulatorOptions::default());
    emu.servo_mut(1)
        .unwrap()
        .execute(&frame(protocol1::write(1, 3, &[19]).unwrap()));
    let h = EmulatorHandle::spawn(emu).unwrap();
    let mut config = RobotConfig::phantomx(h.port_name());
    config.joints[0].id = 19;
    let mut p = platform(&h, config);
    assert_eq!(p.detect_reset_servo().unwrap(), None);
    p.bus().reset(12).unwrap();
    let r = p
        .detect_reset_servo()
        .unwrap()
        .expect("reset servo detected");
    assert_eq!((r.lost, r.collision), (vec!["rr.tibia".to_string()], false));
}

#[test]
fn calibration_captures_limits_neutral_and_directions() {
    let _g = serial();
    let h = phantomx(1_000_000);
    let base = RobotConfig::phantomx(h.port_name());
    let ids = base.ids();
    let mut bus = open(&h, 1_000_000);
    for id in ids {
        bus.set_return_delay(id, 0);
    }
    // The "user" sweeps every joint by hand: 300 -> 700 ticks, shifted per joint.
    let sweep = [300.0, 500.0, 700.0];
    let cap = calibration::capture_limits(&mut bus, &ids, |c| {
        let n = c.samples as usize;
        if let Some(ticks) = sweep.get(n - 1) {
            let mut emu = h.lock();
            for (k, id) in ids.iter().enumerate() {
                emu.servo_mut(*id)
                    .unwrap()
                    .set_present_position(ticks + k as f64);
            }
        }
        n <= sweep.len()
    })
    .unwrap();
    for k in 0..18 {
        assert_eq!(cap.range[k], Some((300 + k as u16, 700 + k as u16)));
    }
    // Neutral pose held by hand at 520 + k.
    {
        let mut emu = h.lock();
        for (k, id) in ids.iter().enumerate() {
            emu.servo_mut(*id)
                .unwrap()
                .set_present_position(520.0 + k as f64);
        }
    }
    let neutral = calibration::capture_neutral(&mut bus, &ids, 3).unwrap();
    assert_eq!(neutral, core::array::from_fn(|k| 520 + k as u16));
    // Jog: the servo turns by the commanded ticks.
    let moved = calibration::jog(&mut bus, ids[4], neutral[4], 20, Duration::from_secs(2)).unwrap();
    assert!((19..=21).contains(&moved), "{moved}");
    calibration::jog(
        &mut bus,
        ids[4],
        neutral[4] + 20,
        -20,
        Duration::from_secs(2),
    )
    .unwrap();
    // Build the config: right-side femurs reversed (as observed by the user).
    let directions: [f64; 18] =
        core::array::from_fn(|k| calibration::direction_from_jog(!(k >= 9 && k % 3 == 1)));
    let pose: [f64; 18] = core::array::from_fn(|k| calibration::NUKE_NEUTRAL_POSE[k % 3]);
    let cfg = calibration::build_config(&base, &cap, &neutral, &pose, &directions).unwrap();
    let cfg = RobotConfig::from_toml(&cfg.to_toml(), "calibrated").unwrap();
    // Reading the neutral pose through the calibrated config gives the pose's model angles.
    drop(bus);
    let mut p = platform(&h, cfg);
    {
        let mut emu = h.lock();
        for (k, id) in ids.iter().enumerate() {
            emu.servo_mut(*id)
                .unwrap()
                .set_present_position(520.0 + k as f64);
        }
    }
    let fb = p.read().unwrap();
    for k in 0..18 {
        assert!(
            (fb.position[k] - pose[k]).abs() < 1e-9,
            "joint {k}: {}",
            fb.position[k]
        );
    }
}

/// Unpaced, `advance` never waits for a deadline: an hour-long tick returns at once (paced,
/// this test would sleep for the hour) and counts no overrun.
#[test]
fn an_unpaced_platform_does_not_sleep_to_its_deadline() {
    let _g = serial();
    let h = phantomx(1_000_000);
    let mut p = platform(&h, RobotConfig::phantomx(h.port_name()))
        .with_pacing(hexapod_dxl::Pacing::Unpaced);
    assert_eq!(p.pacing(), hexapod_dxl::Pacing::Unpaced);
    for _ in 0..3 {
        p.advance(3600.0).unwrap();
    }
    assert_eq!(p.overruns(), 0);
    assert!(matches!(
        p.advance(f64::NAN),
        Err(PlatformError::Argument { name: "dt", .. })
    ));
}
