//! A virtual AX-12A bus: emulated servos answering real Protocol 1.0 packets on a
//! pseudo-terminal (`serialport::TTYPort::pair()`), with modelled bus time.
//!
//! The servos answer as AX-12A servos do (Protocol 1.0 and the AX-12A e-Manual): PING always (also the
//! PING + READ(0, 2) of the model number that DynamixelSDK sends), READ, WRITE, REG_WRITE,
//! ACTION, RESET (ID back to 1) and SYNC_WRITE; no reply to broadcast; replies limited by each
//! servo's Status Return Level; refusals (range, instruction, checksum) and alarms in the
//! error byte; a servo whose Baud Rate register does not match the line within 3 % ignores
//! the line. The line rate is the client's: on a pty the emulator reads the rate the client
//! opened the port at (the slave's termios, as a host UART sets the wire's rate), so a host
//! at the wrong baud finds no servo. Two servos answering at once collide: the emulator sends the bitwise AND of
//! their packets [assumption: a wired-AND of the bus line], which the host sees as a corrupted
//! reply.
//!
//! A pty has no wire timing, so the emulator models it: a request occupies the
//! bus for its wire time (10 bits per byte at the line baud), the servo answers after
//! [`EmulatorOptions::firmware_latency`] plus its Return Delay Time, and the reply is released
//! only once its own wire time has passed.
//!
//! Faults are injected through the servos ([`EmulatedServo::inject_alarm`],
//! [`Emulator::remove_servo`]), at a chosen packet with a [`Tap`].
//!
//! What broadcast storms do to the servos (and so to the emulated ones) is in the crate
//! docs, "After a bus storm".

mod servo;

pub use servo::{EmulatedServo, Reply, SUPPLY_VOLTAGE_RAW, TEMPERATURE, TIME_CONSTANT};

use crate::ax12;
use crate::bus::wire_time;
use crate::protocol1::{self, BROADCAST_ID, ChecksumError, Decoder, Frame};
use serialport::TTYPort;
use std::io::{self, Read, Write};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

pub use crate::config::PHANTOMX_IDS;

/// Emulator settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EmulatorOptions {
    /// The line rate (bps) until a client sets one: the rate whose wire time is modelled and
    /// that servos must match ([`Emulator::set_line_baud`]).
    pub baud: u32,
    /// Firmware reply latency before the Return Delay Time: 22 µs for READ (USB2AX notes).
    pub firmware_latency: Duration,
    /// Whether replies are held back for the modelled bus time (off: answer at once).
    pub model_bus_time: bool,
}

impl Default for EmulatorOptions {
    fn default() -> Self {
        EmulatorOptions {
            baud: 1_000_000,
            firmware_latency: Duration::from_micros(22),
            model_bus_time: true,
        }
    }
}

/// Counters of the emulated bus.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EmulatorStats {
    /// Instruction bytes received.
    pub rx_bytes: u64,
    /// Status bytes sent.
    pub tx_bytes: u64,
    /// Instruction packets decoded.
    pub instructions: u64,
    /// Replies that collided.
    pub collisions: u64,
    /// Modelled wire time of all bytes in both directions.
    pub wire_time: Duration,
    /// Modelled servo reply latency (firmware + Return Delay Time) of all replies.
    pub reply_latency: Duration,
}

/// What moves the servos between packets: the built-in [`FirstOrder`] lag, or a simulator
/// that integrates the robot and writes each servo's motion back
/// ([`EmulatedServo::set_motion`], [`EmulatedServo::set_external_load`]).
pub trait Plant: Send {
    /// Advances `servos` by `dt` seconds (their goals, speeds and torque flags are in their
    /// control tables).
    fn step(&mut self, servos: &mut [EmulatedServo], dt: f64);

    /// Called after every instruction packet has been executed (its reply already composed):
    /// for a plant whose time advances with the client's packets instead of the wall clock
    /// (one control period per goal SYNC_WRITE). Does nothing by default.
    fn after_instruction(&mut self, _frame: &Frame, _servos: &mut [EmulatedServo]) {}
}

/// The built-in servo dynamics ([`EmulatedServo::step`]).
#[derive(Clone, Copy, Debug, Default)]
pub struct FirstOrder;

impl Plant for FirstOrder {
    fn step(&mut self, servos: &mut [EmulatedServo], dt: f64) {
        for s in servos {
            s.step(dt);
        }
    }
}

/// Called after every instruction packet the emulator decoded and executed, with the servos:
/// to record the traffic, or to inject a fault at a chosen packet (unplug a servo after the
/// n-th goal SYNC_WRITE, raise an alarm).
pub type Tap = Box<dyn FnMut(&Frame, &mut Vec<EmulatedServo>) + Send>;

/// The emulated servos and the bus model, without I/O (drive it with [`Emulator::handle`]
/// or run it on a pty with [`EmulatorHandle::spawn`]).
pub struct Emulator {
    servos: Vec<EmulatedServo>,
    options: EmulatorOptions,
    line_baud: u32,
    tap: Option<Tap>,
    stats: EmulatorStats,
    last_step: Instant,
    plant: Box<dyn Plant>,
}

impl Emulator {
    /// A bus with `servos`.
    pub fn new(servos: Vec<EmulatedServo>, options: EmulatorOptions) -> Self {
        Emulator {
            servos,
            line_baud: options.baud,
            options,
            tap: None,
            stats: EmulatorStats::default(),
            last_step: Instant::now(),
            plant: Box::new(FirstOrder),
        }
    }

    /// Replaces the servo dynamics (e.g. by a simulator of the whole robot).
    pub fn with_plant(mut self, plant: Box<dyn Plant>) -> Self {
        self.plant = plant;
        self
    }

    /// Calls `tap` after every instruction packet.
    pub fn with_tap(mut self, tap: Tap) -> Self {
        self.tap = Some(tap);
        self
    }

    /// The line rate (bps) the host uses now.
    pub fn line_baud(&self) -> u32 {
        self.line_baud
    }

    /// Sets the line rate (bps), as a host does by reopening its port at another baud: only
    /// servos whose Baud Rate matches it within 3 % hear the line.
    pub fn set_line_baud(&mut self, bps: u32) {
        if bps > 0 {
            self.line_baud = bps;
        }
    }

    /// The 18 servos of a stock PhantomX ([`PHANTOMX_IDS`]), each at tick 512, torque off.
    pub fn phantomx(options: EmulatorOptions) -> Self {
        Emulator::new(
            PHANTOMX_IDS
                .iter()
                .map(|&id| EmulatedServo::new(id, ax12::CENTRE_TICKS))
                .collect(),
            options,
        )
    }

    /// The options.
    pub fn options(&self) -> &EmulatorOptions {
        &self.options
    }

    /// The counters.
    pub fn stats(&self) -> EmulatorStats {
        self.stats
    }

    /// The first servo with ID `id`.
    pub fn servo(&self, id: u8) -> Option<&EmulatedServo> {
        self.servos.iter().find(|s| s.id() == id)
    }

    /// The first servo with ID `id`, mutably.
    pub fn servo_mut(&mut self, id: u8) -> Option<&mut EmulatedServo> {
        self.servos.iter_mut().find(|s| s.id() == id)
    }

    /// All servos.
    pub fn servos(&self) -> &[EmulatedServo] {
        &self.servos
    }

    /// All servos, mutably (e.g. to power-cycle one whose ID it shares with others).
    pub fn servos_mut(&mut self) -> &mut [EmulatedServo] {
        &mut self.servos
    }

    /// Unplugs the first servo with ID `id` (a lost servo).
    pub fn remove_servo(&mut self, id: u8) -> Option<EmulatedServo> {
        let k = self.servos.iter().position(|s| s.id() == id)?;
        Some(self.servos.remove(k))
    }

    /// Plugs in a servo.
    pub fn add_servo(&mut self, servo: EmulatedServo) {
        self.servos.push(servo);
    }

    /// Advances every servo's dynamics to `now`.
    pub fn advance_to(&mut self, now: Instant) {
        let dt = now.saturating_duration_since(self.last_step).as_secs_f64();
        self.last_step = self.last_step.max(now);
        self.plant.step(&mut self.servos, dt);
    }

    fn on_line(&self, servo: &EmulatedServo) -> bool {
        let rate = ax12::baud_of_register(servo.get(&ax12::BAUD_RATE) as u8);
        let line = f64::from(self.line_baud);
        (rate - line).abs() / line <= 0.03
    }

    /// Executes one decoded instruction frame (or a corrupted one) on every addressed
    /// servo. Returns the bytes to send back (colliding replies already combined) and the
    /// replying servo's Return Delay Time (raw).
    pub fn handle(&mut self, frame: Result<&Frame, &ChecksumError>) -> Option<(Vec<u8>, u8)> {
        let on_line: Vec<bool> = self.servos.iter().map(|s| self.on_line(s)).collect();
        let mut replies: Vec<(Vec<u8>, u8)> = Vec::new();
        for (servo, on) in self.servos.iter_mut().zip(on_line) {
            if !on {
                continue;
            }
            let reply = match frame {
                Ok(f) if f.id() == servo.id() || f.id() == BROADCAST_ID => servo.execute(f),
                Err(c) if c.id == servo.id() => servo.checksum_refusal(),
                _ => None,
            };
            if let Some(r) = reply {
                let p = protocol1::encode_status(r.id, r.error, &r.data)
                    .expect("a servo's status packet is at most 56 bytes");
                replies.push((
                    p.as_bytes().to_vec(),
                    servo.get(&ax12::RETURN_DELAY_TIME) as u8,
                ));
            }
        }
        if let Ok(f) = frame {
            self.stats.instructions += 1;
            self.stats.rx_bytes += f.wire_len() as u64;
            self.plant.after_instruction(f, &mut self.servos);
            if let Some(tap) = self.tap.as_mut() {
                tap(f, &mut self.servos);
            }
        }
        let mut it = replies.into_iter();
        let mut out = it.next()?;
        for (bytes, _) in it {
            self.stats.collisions += 1;
            if bytes.len() > out.0.len() {
                out.0.resize(bytes.len(), 0xFF);
            }
            for (o, b) in out.0.iter_mut().zip(bytes) {
                *o &= b;
            }
        }
        self.stats.tx_bytes += out.0.len() as u64;
        Some(out)
    }
}

/// A running emulator on a pseudo-terminal. Clients open [`EmulatorHandle::port_name`] as an
/// ordinary serial port. Dropping the handle stops the emulator thread.
pub struct EmulatorHandle {
    shared: Arc<Mutex<Emulator>>,
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
    port_name: String,
    // Kept open so the master side never sees a hang-up between clients.
    _slave: TTYPort,
}

impl EmulatorHandle {
    /// Starts `emulator` on a new pty pair.
    ///
    /// # Errors
    /// The pty cannot be created.
    pub fn spawn(emulator: Emulator) -> io::Result<Self> {
        let (mut master, slave) = TTYPort::pair().map_err(io::Error::from)?;
        let port_name = serialport::SerialPort::name(&slave)
            .ok_or_else(|| io::Error::other("pty slave has no path"))?;
        serialport::SerialPort::set_timeout(&mut master, Duration::from_millis(2))
            .map_err(io::Error::from)?;
        let shared = Arc::new(Mutex::new(emulator));
        let stop = Arc::new(AtomicBool::new(false));
        let thread = {
            let (shared, stop) = (Arc::clone(&shared), Arc::clone(&stop));
            std::thread::Builder::new()
                .name("ax12-emulator".into())
                .spawn(move || serve(master, &shared, &stop))?
        };
        Ok(EmulatorHandle {
            shared,
            stop,
            thread: Some(thread),
            port_name,
            _slave: slave,
        })
    }

    /// The pty path a client opens (e.g. `/dev/pts/7`).
    pub fn port_name(&self) -> &str {
        &self.port_name
    }

    /// Locks the emulator (to inspect or change servos). Keep the lock short: the bus
    /// thread waits for it.
    pub fn lock(&self) -> MutexGuard<'_, Emulator> {
        self.shared.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// The counters.
    pub fn stats(&self) -> EmulatorStats {
        self.lock().stats()
    }
}

impl Drop for EmulatorHandle {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

fn serve(mut master: TTYPort, shared: &Mutex<Emulator>, stop: &AtomicBool) {
    let mut decoder = Decoder::instruction();
    let mut bus_free = Instant::now();
    let mut buf = [0u8; 256];
    while !stop.load(Ordering::Relaxed) {
        let n = match master.read(&mut buf) {
            Ok(n) => n,
            Err(e) if e.kind() == io::ErrorKind::TimedOut => 0,
            Err(_) => {
                // No client has the slave open (EIO); wait for one.
                std::thread::sleep(Duration::from_millis(2));
                0
            }
        };
        let arrival = Instant::now();
        if n == 0 {
            lock(shared).advance_to(arrival);
            continue;
        }
        for &b in &buf[..n] {
            decoder.push(b);
            while let Some(r) = decoder.poll() {
                let start = arrival.max(bus_free);
                let (reply, baud, options, request_len) = {
                    let mut emu = lock(shared);
                    if let Ok(bps) = serialport::SerialPort::baud_rate(&master) {
                        emu.set_line_baud(bps);
                    }
                    emu.advance_to(Instant::now());
                    let len = match &r {
                        Ok(f) => f.wire_len(),
                        Err(_) => protocol1::PACKET_OVERHEAD,
                    };
                    let reply = emu.handle(r.as_ref());
                    let (opt, baud) = (emu.options, emu.line_baud);
                    let wire = wire_time(len, baud)
                        + reply
                            .as_ref()
                            .map_or(Duration::ZERO, |(b, _)| wire_time(b.len(), baud));
                    emu.stats.wire_time += wire;
                    if let Some((_, rdt)) = &reply {
                        emu.stats.reply_latency += opt.firmware_latency
                            + Duration::from_secs_f64(ax12::return_delay(*rdt));
                    }
                    (reply, baud, opt, len)
                };
                let request_end = start + wire_time(request_len, baud);
                bus_free = request_end;
                if let Some((bytes, rdt)) = reply {
                    let release = request_end
                        + options.firmware_latency
                        + Duration::from_secs_f64(ax12::return_delay(rdt))
                        + wire_time(bytes.len(), baud);
                    if options.model_bus_time {
                        sleep_until(release);
                    }
                    bus_free = release;
                    let _ = master.write_all(&bytes);
                }
            }
        }
    }
}

fn lock(shared: &Mutex<Emulator>) -> MutexGuard<'_, Emulator> {
    shared.lock().unwrap_or_else(|p| p.into_inner())
}

fn sleep_until(t: Instant) {
    let now = Instant::now();
    if t > now {
        std::thread::sleep(t - now);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::protocol1::{Decoder, Frame};

    fn frame(p: protocol1::Packet) -> Frame {
        let mut d = Decoder::instruction();
        p.as_bytes().iter().for_each(|&b| d.push(b));
        d.poll().unwrap().unwrap()
    }

    /// A plant that holds every servo at its goal and reports a fixed CW load.
    struct AtGoal;
    impl Plant for AtGoal {
        fn step(&mut self, servos: &mut [EmulatedServo], _dt: f64) {
            for s in servos {
                s.set_motion(f64::from(s.goal()), 0.0);
                s.set_external_load(Some(-0.5));
            }
        }
    }

    #[test]
    fn an_external_plant_drives_the_servos() {
        let mut emu = Emulator::new(vec![EmulatedServo::new(4, 512)], EmulatorOptions::default())
            .with_plant(Box::new(AtGoal));
        let goal = frame(protocol1::write(4, 30, &700u16.to_le_bytes()).unwrap());
        assert!(emu.handle(Ok(&goal)).is_some());
        emu.advance_to(Instant::now() + Duration::from_millis(1));
        let read = frame(protocol1::read(4, 36, 6).unwrap());
        let (bytes, _) = emu.handle(Ok(&read)).unwrap();
        let raw = ax12::RawFeedback::from_bytes(bytes[5..11].try_into().unwrap());
        assert_eq!(raw.position, 700);
        assert_eq!(raw.load, 0x400 | 512, "-0.5 of 1023, CW");
    }

    #[test]
    fn colliding_replies_are_combined_and_counted() {
        let mut emu = Emulator::new(
            vec![EmulatedServo::new(1, 512), EmulatedServo::new(1, 300)],
            EmulatorOptions::default(),
        );
        let read = frame(protocol1::read(1, 36, 2).unwrap());
        let (bytes, _) = emu.handle(Ok(&read)).unwrap();
        let mut d = Decoder::status();
        bytes.iter().for_each(|&b| d.push(b));
        assert!(
            d.poll().unwrap().is_err(),
            "the combined packet fails its checksum"
        );
        assert_eq!(emu.stats().collisions, 1);
    }
}
