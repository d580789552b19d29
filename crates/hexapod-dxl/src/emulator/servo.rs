//! One emulated AX-12A: its control table, how it executes instruction packets, and its
//! position dynamics.
//!
//! Dynamics [assumption: ROBOTIS publishes no control law]: a
//! rate-limited first-order lag, dθ/dt = clamp((goal − θ)/τ, ±ω_max) with τ =
//! [`TIME_CONSTANT`] and ω_max the Moving Speed limit (0 = the 59 rpm no-load speed). A
//! servo without torque (Torque Enable 0, or Torque Limit forced to 0 by an alarm) holds
//! its position (no gravity in this model) unless moved by hand
//! ([`EmulatedServo::set_present_position`]). Present Load is the drive effort of a
//! compliance-slope controller: sign(e)·min(1, max(0, |e| − margin)/slope), e = goal − θ in
//! ticks, 1023 = full torque ([`ax12::fraction_to_present_load`]).

use crate::ax12::{self, Access, Register};
use crate::protocol1::{ErrorBits, Frame, Instruction};

/// Time constant τ of the position lag (s) \[assumption\].
pub const TIME_CONSTANT: f64 = 0.03;
/// Present Voltage reported (raw, 0.1 V: 11.1 V, the recommended supply, AX-12A e-Manual).
pub const SUPPLY_VOLTAGE_RAW: u8 = 111;
/// Present Temperature reported (°C) \[assumption\].
pub const TEMPERATURE: u8 = 40;

/// What a servo wants to send back after an instruction.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Reply {
    /// The ID the status packet carries (the ID before a RESET or ID write).
    pub id: u8,
    /// Error byte.
    pub error: ErrorBits,
    /// Data (READ only).
    pub data: Vec<u8>,
}

/// One emulated AX-12A.
#[derive(Clone, Debug)]
pub struct EmulatedServo {
    table: [u8; ax12::TABLE_LEN],
    /// Position (fractional ticks).
    position: f64,
    /// Velocity (ticks/s).
    velocity: f64,
    registered: Option<(u8, Vec<u8>)>,
    injected: ErrorBits,
    locked: bool,
    external_load: Option<f64>,
}

impl EmulatedServo {
    /// A factory-fresh AX-12A with ID `id`, at rest at `position` ticks, torque off.
    pub fn new(id: u8, position: u16) -> Self {
        let mut s = EmulatedServo {
            table: [0; ax12::TABLE_LEN],
            position: f64::from(position.min(ax12::MAX_TICKS)),
            velocity: 0.0,
            registered: None,
            injected: ErrorBits(0),
            locked: false,
            external_load: None,
        };
        s.factory_reset();
        s.table[usize::from(ax12::ID.address)] = id;
        s.refresh_present();
        s
    }

    /// Factory values of every register (ID 1, 1 Mbps, RDT 250, ...), RAM at power-on state.
    fn factory_reset(&mut self) {
        for r in ax12::CONTROL_TABLE {
            if let Some(v) = r.default {
                self.put(r, v);
            }
        }
        self.put(&ax12::FIRMWARE_VERSION, 24);
        self.power_on_ram();
    }

    /// RAM at its power-on state: factory values, Torque Limit = Max Torque (e-Manual:
    /// "Torque Limit ... ADD 14&15"), the goal at the present position, Lock 0.
    fn power_on_ram(&mut self) {
        for r in ax12::CONTROL_TABLE
            .iter()
            .filter(|r| r.area == ax12::Area::Ram)
        {
            if let Some(v) = r.default {
                self.put(r, v);
            }
        }
        self.put(&ax12::TORQUE_LIMIT, self.get(&ax12::MAX_TORQUE));
        self.put(&ax12::GOAL_POSITION, self.position.round() as u16);
        self.registered = None;
        self.locked = false;
        self.velocity = 0.0;
        self.refresh_present();
    }

    /// Switches the servo off and on: the EEPROM (ID, baud, limits, ...) is kept, the RAM
    /// returns to its power-on state, and Lock clears (the only way, AX-12A e-Manual "Lock").
    pub fn power_cycle(&mut self) {
        self.injected = ErrorBits(0);
        self.power_on_ram();
    }

    /// The servo's ID (address 3).
    pub fn id(&self) -> u8 {
        self.table[usize::from(ax12::ID.address)]
    }

    /// The value of `reg`.
    pub fn get(&self, reg: &Register) -> u16 {
        let a = usize::from(reg.address);
        if reg.size == 2 {
            u16::from_le_bytes([self.table[a], self.table[a + 1]])
        } else {
            u16::from(self.table[a])
        }
    }

    /// Sets `reg` to `value` directly, as if programmed earlier (e.g. an EEPROM baud or
    /// Return Delay Time); no range check.
    pub fn configure(&mut self, reg: Register, value: u16) {
        self.put(&reg, value);
        self.refresh_present();
    }

    fn put(&mut self, reg: &Register, value: u16) {
        let a = usize::from(reg.address);
        let b = value.to_le_bytes();
        self.table[a] = b[0];
        if reg.size == 2 {
            self.table[a + 1] = b[1];
        }
    }

    /// The position (fractional ticks).
    pub fn position(&self) -> f64 {
        self.position
    }

    /// Moves the horn by hand (torque should be off): sets the position, zero velocity.
    pub fn set_present_position(&mut self, ticks: f64) {
        self.position = ticks.clamp(0.0, f64::from(ax12::MAX_TICKS));
        self.velocity = 0.0;
        self.refresh_present();
    }

    /// Raises alarm bits (e.g. [`ErrorBits::OVERHEATING`]) as if the condition occurred; bits
    /// in Alarm Shutdown (18) force Torque Limit to 0 (AX-12A e-Manual, Alarm Shutdown). Clear with `ErrorBits(0)`.
    pub fn inject_alarm(&mut self, alarms: ErrorBits) {
        self.injected = alarms.alarms();
        if self.injected.0 & self.get(&ax12::ALARM_SHUTDOWN) as u8 != 0 {
            self.put(&ax12::TORQUE_LIMIT, 0);
        }
    }

    /// True if the motor produces torque.
    pub fn torque_on(&self) -> bool {
        self.get(&ax12::TORQUE_ENABLE) != 0 && self.get(&ax12::TORQUE_LIMIT) != 0
    }

    /// Goal Position (ticks) in force.
    pub fn goal(&self) -> u16 {
        self.get(&ax12::GOAL_POSITION)
    }

    /// Sets the motion computed by an external [`super::Plant`]: position (fractional ticks)
    /// and velocity (ticks/s).
    pub fn set_motion(&mut self, position: f64, velocity: f64) {
        self.position = position.clamp(0.0, f64::from(ax12::MAX_TICKS));
        self.velocity = velocity;
        self.refresh_present();
    }

    /// Makes Present Load report `fraction` (−1..1 of the maximum torque, CCW positive)
    /// instead of the compliance-slope estimate; `None` restores the estimate.
    pub fn set_external_load(&mut self, fraction: Option<f64>) {
        self.external_load = fraction.map(|f| f.clamp(-1.0, 1.0));
        self.refresh_present();
    }

    /// Advances the built-in first-order dynamics by `dt` seconds.
    pub fn step(&mut self, dt: f64) {
        if dt <= 0.0 {
            return;
        }
        if self.torque_on() {
            let goal = f64::from(self.get(&ax12::GOAL_POSITION));
            let limit =
                ax12::moving_speed_limit(self.get(&ax12::MOVING_SPEED)) / ax12::RAD_PER_TICK;
            // Exact solution of the lag over dt while unsaturated; rate-limited otherwise.
            let e = goal - self.position;
            let unsat = e * (1.0 - (-dt / TIME_CONSTANT).exp());
            let step = unsat.clamp(-limit * dt, limit * dt);
            self.position += step;
            self.velocity = step / dt;
        } else {
            self.velocity = 0.0;
        }
        self.refresh_present();
    }

    fn refresh_present(&mut self) {
        self.put(&ax12::PRESENT_POSITION, self.position.round() as u16);
        self.put(
            &ax12::PRESENT_SPEED,
            ax12::rad_s_to_present_speed(self.velocity * ax12::RAD_PER_TICK),
        );
        let load = if let Some(f) = self.external_load {
            f
        } else if self.torque_on() {
            let e = f64::from(self.get(&ax12::GOAL_POSITION)) - self.position;
            let margin = f64::from(self.get(if e >= 0.0 {
                &ax12::CCW_COMPLIANCE_MARGIN
            } else {
                &ax12::CW_COMPLIANCE_MARGIN
            }));
            let slope = f64::from(self.get(&ax12::CCW_COMPLIANCE_SLOPE).max(1));
            e.signum() * ((e.abs() - margin).max(0.0) / slope).min(1.0)
        } else {
            0.0
        };
        self.put(&ax12::PRESENT_LOAD, ax12::fraction_to_present_load(load));
        self.put(&ax12::PRESENT_VOLTAGE, u16::from(SUPPLY_VOLTAGE_RAW));
        self.put(&ax12::PRESENT_TEMPERATURE, u16::from(TEMPERATURE));
        self.put(&ax12::REGISTERED, u16::from(self.registered.is_some()));
        let goal = f64::from(self.get(&ax12::GOAL_POSITION));
        let moving = self.torque_on() && (goal - self.position).abs() > 0.5;
        self.put(&ax12::MOVING, u16::from(moving));
    }

    fn status_return_level(&self) -> u16 {
        self.get(&ax12::STATUS_RETURN_LEVEL)
    }

    fn reply(&self, id: u8, extra: ErrorBits, data: Vec<u8>) -> Reply {
        Reply {
            id,
            error: self.injected.union(extra),
            data,
        }
    }

    /// Whether the reply is due under the Status Return Level (AX-12A e-Manual) for a unicast packet.
    fn answers(&self, instruction: Option<Instruction>) -> bool {
        match instruction {
            Some(Instruction::Ping) => true,
            Some(Instruction::Read) => self.status_return_level() >= 1,
            _ => self.status_return_level() >= 2,
        }
    }

    /// Executes an instruction frame addressed to this servo (its ID or broadcast) and
    /// returns the status packet it sends, if any.
    pub fn execute(&mut self, frame: &Frame) -> Option<Reply> {
        let id = self.id();
        let broadcast = frame.id() == crate::protocol1::BROADCAST_ID;
        let instruction = frame.instruction();
        let p = frame.params();
        // The Status Return Level in force when the packet arrived decides the reply (a
        // write to address 16 or a RESET takes effect from the next packet).
        let due = !broadcast && self.answers(instruction);
        let outcome = match instruction {
            Some(Instruction::Ping) if p.is_empty() => Ok(Vec::new()),
            Some(Instruction::Read) if p.len() == 2 => self.read(p[0], p[1]),
            Some(Instruction::Write) if p.len() >= 2 => self.write(p[0], &p[1..]),
            Some(Instruction::RegWrite) if p.len() >= 2 => {
                self.check_write(p[0], &p[1..]).map(|_| {
                    self.registered = Some((p[0], p[1..].to_vec()));
                    self.refresh_present();
                    Vec::new()
                })
            }
            Some(Instruction::Action) if p.is_empty() => match self.registered.take() {
                Some((a, d)) => self.write(a, &d),
                None => Err(ErrorBits(ErrorBits::INSTRUCTION)),
            },
            // A locked servo keeps its EEPROM and its Lock until power-off (e-Manual "Lock"),
            // so RESET is refused as a locked write is [assumption: not stated by ROBOTIS].
            Some(Instruction::Reset) if p.is_empty() && self.locked => {
                Err(ErrorBits(ErrorBits::RANGE))
            }
            Some(Instruction::Reset) if p.is_empty() => {
                self.factory_reset();
                Ok(Vec::new())
            }
            Some(Instruction::SyncWrite) => {
                self.sync_write(p);
                return None;
            }
            _ => Err(ErrorBits(ErrorBits::INSTRUCTION)),
        };
        if !due {
            return None;
        }
        Some(match outcome {
            Ok(data) => self.reply(id, ErrorBits(0), data),
            Err(bits) => self.reply(id, bits, Vec::new()),
        })
    }

    fn pending_alarms(&self) -> ErrorBits {
        let goal = self.get(&ax12::GOAL_POSITION);
        let outside =
            goal < self.get(&ax12::CW_ANGLE_LIMIT) || goal > self.get(&ax12::CCW_ANGLE_LIMIT);
        ErrorBits(if outside { ErrorBits::ANGLE_LIMIT } else { 0 })
    }

    /// The servo's answer to a checksum-corrupted packet addressed to it.
    pub fn checksum_refusal(&self) -> Option<Reply> {
        (self.status_return_level() >= 2)
            .then(|| self.reply(self.id(), ErrorBits(ErrorBits::CHECKSUM), Vec::new()))
    }

    fn read(&self, address: u8, len: u8) -> Result<Vec<u8>, ErrorBits> {
        let (a, n) = (usize::from(address), usize::from(len));
        if n == 0 || a + n > ax12::TABLE_LEN {
            return Err(ErrorBits(ErrorBits::RANGE));
        }
        Ok(self.table[a..a + n].to_vec())
    }

    /// Validates a write of `data` at `address`: every byte must fall in a writable
    /// register, each written register's value in its range, and Lock respected.
    fn check_write(&self, address: u8, data: &[u8]) -> Result<(), ErrorBits> {
        let range = ErrorBits(ErrorBits::RANGE);
        let (a, n) = (usize::from(address), data.len());
        if a + n > ax12::TABLE_LEN {
            return Err(range);
        }
        let mut scratch = self.table;
        scratch[a..a + n].copy_from_slice(data);
        for r in ax12::CONTROL_TABLE {
            let (ra, rn) = (usize::from(r.address), usize::from(r.size));
            if ra + rn <= a || ra >= a + n {
                continue;
            }
            if r.access == Access::Read || (self.locked && !(24..36).contains(&ra)) {
                return Err(range);
            }
            let v = if rn == 2 {
                u16::from_le_bytes([scratch[ra], scratch[ra + 1]])
            } else {
                u16::from(scratch[ra])
            };
            if !r.accepts(v) {
                return Err(range);
            }
        }
        // Bytes that belong to no register (reserved addresses 10, 19-23, 45).
        for k in a..a + n {
            let covered = ax12::CONTROL_TABLE
                .iter()
                .any(|r| (usize::from(r.address)..usize::from(r.address + r.size)).contains(&k));
            if !covered {
                return Err(range);
            }
        }
        Ok(())
    }

    fn write(&mut self, address: u8, data: &[u8]) -> Result<Vec<u8>, ErrorBits> {
        self.check_write(address, data)?;
        let a = usize::from(address);
        self.table[a..a + data.len()].copy_from_slice(data);
        if self.get(&ax12::LOCK) == 1 {
            self.locked = true;
        }
        // A goal outside the angle limits raises the Angle Limit alarm and the servo stops
        // at the limit [assumption: Protocol 1.0 states only the alarm].
        let goal = self.get(&ax12::GOAL_POSITION);
        let (lo, hi) = (
            self.get(&ax12::CW_ANGLE_LIMIT),
            self.get(&ax12::CCW_ANGLE_LIMIT),
        );
        let alarm = self.pending_alarms();
        if !alarm.is_empty() {
            self.put(&ax12::GOAL_POSITION, goal.clamp(lo, hi.max(lo)));
        }
        // Writing the goal position turns the torque on [assumption: reported AX behaviour,
        // not in the reference; the platform never writes goals to unpowered joints].
        let touches =
            |r: &Register| a <= usize::from(r.address) && usize::from(r.address) < a + data.len();
        if touches(&ax12::GOAL_POSITION) {
            self.put(&ax12::TORQUE_ENABLE, 1);
        }
        self.refresh_present();
        // The write was executed; `Err` carries the alarm bit for the reply.
        if alarm.is_empty() {
            Ok(Vec::new())
        } else {
            Err(alarm)
        }
    }

    fn sync_write(&mut self, p: &[u8]) {
        if p.len() < 2 || p[1] == 0 {
            return;
        }
        let (address, len) = (p[0], usize::from(p[1]));
        let me = self.id();
        for entry in p[2..].chunks_exact(len + 1) {
            if entry[0] == me {
                let _ = self.write(address, &entry[1..]);
            }
        }
    }
}
