//! The Dynamixel Protocol 1.0 bus on a serial port (`serialport`).
//!
//! Behaviour (Protocol 1.0; DynamixelSDK's `protocol1_packet_handler` for the same choices):
//! - every transaction flushes pending input first, so stale bytes never pass as a reply;
//! - the reply timeout is the wire time of the request and reply at the configured baud
//!   (10 bits per byte, 8N1), plus the servo's Return Delay Time, plus a margin;
//! - failed transactions (timeout, checksum, wrong ID) are retried a bounded number of times;
//! - no reply is awaited for broadcast packets, nor where the servo's Status Return Level
//!   says it will not answer (tracked per servo, updated by writes to address 16);
//! - replies from other IDs are skipped (DynamixelSDK behaviour) and reported as
//!   [`BusError::WrongId`] only if the right reply never came.

use crate::ax12;
use crate::protocol1::{
    self, BROADCAST_ID, ChecksumError, Decoder, EncodeError, ErrorBits, MAX_ID, Packet,
};
use serialport::{ClearBuffer, SerialPort};
use std::io::{self, Read, Write};
use std::time::{Duration, Instant};

/// Which instructions a servo answers (Status Return Level, address 16; AX-12A e-Manual).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum StatusReturnLevel {
    /// 0: only PING.
    PingOnly = 0,
    /// 1: PING and READ.
    PingRead = 1,
    /// 2: every instruction (factory default).
    All = 2,
}

impl StatusReturnLevel {
    /// The level of a raw register value (values above 2 behave as 2).
    pub fn from_raw(raw: u8) -> Self {
        match raw {
            0 => StatusReturnLevel::PingOnly,
            1 => StatusReturnLevel::PingRead,
            _ => StatusReturnLevel::All,
        }
    }
}

/// Timing and retry settings of a [`Bus`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BusOptions {
    /// Line rate (bps); must match the servos' Baud Rate register.
    pub baud: u32,
    /// Added to every computed reply timeout: USB latency, OS scheduling, firmware latency.
    pub margin: Duration,
    /// How many times a failed transaction is repeated (0 = try once).
    pub retries: u8,
    /// Silence after a write to the EEPROM area (addresses 0-23), per EEPROM byte written:
    /// the servo does not answer for ~6 ± 1 ms per byte (USB2AX notes).
    pub eeprom_quiet_per_byte: Duration,
}

impl Default for BusOptions {
    /// 1 Mbps (the AX-12A factory rate), 10 ms margin, 2 retries, 7 ms of EEPROM silence
    /// per byte. With an FTDI adapter at its default 16 ms latency timer the margin must be
    /// raised (or the timer lowered).
    fn default() -> Self {
        BusOptions {
            baud: 1_000_000,
            margin: Duration::from_millis(10),
            retries: 2,
            eeprom_quiet_per_byte: Duration::from_millis(7),
        }
    }
}

/// Counters of everything the bus did, for timing budgets and tests.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct BusStats {
    /// Bytes written to the port.
    pub tx_bytes: u64,
    /// Bytes read from the port.
    pub rx_bytes: u64,
    /// Packets sent (retries included).
    pub packets: u64,
    /// Repeated attempts.
    pub retries: u64,
}

impl BusStats {
    /// Counters accumulated since `earlier`.
    pub fn since(&self, earlier: &BusStats) -> BusStats {
        BusStats {
            tx_bytes: self.tx_bytes - earlier.tx_bytes,
            rx_bytes: self.rx_bytes - earlier.rx_bytes,
            packets: self.packets - earlier.packets,
            retries: self.retries - earlier.retries,
        }
    }

    /// Bytes in both directions.
    pub fn bytes(&self) -> u64 {
        self.tx_bytes + self.rx_bytes
    }
}

/// A servo found by [`Bus::sweep`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Found {
    /// Its ID.
    pub id: u8,
    /// Its model number (12: AX-12A).
    pub model: u16,
    /// The line rate it answered at (bps).
    pub baud: u32,
}

/// Time to transmit `bytes` at `baud` with 8N1 framing (10 bit times per byte).
pub fn wire_time(bytes: usize, baud: u32) -> Duration {
    Duration::from_secs_f64(bytes as f64 * 10.0 / f64::from(baud))
}

/// A bus failure. Every variant names the servo it concerns.
#[derive(Debug, thiserror::Error)]
pub enum BusError {
    /// No (complete) reply within the computed timeout, on every attempt.
    #[error("servo {id}: no reply within {timeout:?} ({attempts} attempts)")]
    Timeout {
        /// The addressed servo.
        id: u8,
        /// The per-attempt timeout.
        timeout: Duration,
        /// Attempts made.
        attempts: u8,
    },
    /// A reply framed correctly but failed its checksum, on every attempt.
    #[error("servo {id}: corrupted reply ({source})")]
    Checksum {
        /// The addressed servo.
        id: u8,
        /// The mismatch of the last attempt.
        source: ChecksumError,
    },
    /// Only replies from another ID arrived.
    #[error("servo {id}: reply came from id {received} instead")]
    WrongId {
        /// The addressed servo.
        id: u8,
        /// The ID that answered.
        received: u8,
    },
    /// The reply's data length differs from what was asked for.
    #[error("servo {id}: reply carries {received} data bytes, expected {expected}")]
    ReplyLength {
        /// The addressed servo.
        id: u8,
        /// Bytes expected.
        expected: usize,
        /// Bytes received.
        received: usize,
    },
    /// The servo refused the instruction (range, checksum or instruction bit).
    #[error("servo {id}: instruction refused ({refusals}); alarms: {alarms}")]
    Status {
        /// The servo.
        id: u8,
        /// The refusal bits.
        refusals: ErrorBits,
        /// The alarm bits reported with it.
        alarms: ErrorBits,
    },
    /// The servo's Status Return Level means it never answers this instruction.
    #[error("servo {id}: status return level {level:?} gives no reply to {instruction}")]
    NoReplyExpected {
        /// The servo.
        id: u8,
        /// Its level.
        level: StatusReturnLevel,
        /// The instruction.
        instruction: &'static str,
    },
    /// A packet that cannot be built (bad ID, too long, broadcast READ).
    #[error("servo {id}: {source}")]
    Encode {
        /// The addressed ID.
        id: u8,
        /// What was wrong.
        source: EncodeError,
    },
    /// A register value outside the register's write range.
    #[error("servo {id}: {register} value {value} is outside [{min}, {max}]")]
    Range {
        /// The servo.
        id: u8,
        /// The register name.
        register: &'static str,
        /// The value.
        value: u16,
        /// Lowest accepted.
        min: u16,
        /// Highest accepted.
        max: u16,
    },
    /// The serial port failed.
    #[error("servo {id}: serial port error: {source}")]
    Io {
        /// The addressed ID.
        id: u8,
        /// The I/O error.
        source: io::Error,
    },
}

impl BusError {
    /// The failure's snake_case name, the `kind` of the command line's JSON error and of the
    /// Python `ServoError`: `timeout`, `checksum`, `wrong_id`, `reply_length`, `status`,
    /// `no_reply_expected`, `io`, or `invalid_input` for a request that cannot be sent
    /// (a bad ID, a too long packet, a register value out of range).
    pub const fn kind(&self) -> &'static str {
        match self {
            BusError::Timeout { .. } => "timeout",
            BusError::Checksum { .. } => "checksum",
            BusError::WrongId { .. } => "wrong_id",
            BusError::ReplyLength { .. } => "reply_length",
            BusError::Status { .. } => "status",
            BusError::NoReplyExpected { .. } => "no_reply_expected",
            BusError::Encode { .. } | BusError::Range { .. } => "invalid_input",
            BusError::Io { .. } => "io",
        }
    }

    /// The servo this error concerns.
    pub fn id(&self) -> u8 {
        match self {
            BusError::Timeout { id, .. }
            | BusError::Checksum { id, .. }
            | BusError::WrongId { id, .. }
            | BusError::ReplyLength { id, .. }
            | BusError::Status { id, .. }
            | BusError::NoReplyExpected { id, .. }
            | BusError::Encode { id, .. }
            | BusError::Range { id, .. }
            | BusError::Io { id, .. } => *id,
        }
    }

    /// True for failures of the link (the servo may be absent), as opposed to a refusal or a
    /// misuse of the API.
    pub fn is_communication(&self) -> bool {
        matches!(
            self,
            BusError::Timeout { .. }
                | BusError::Checksum { .. }
                | BusError::WrongId { .. }
                | BusError::ReplyLength { .. }
        )
    }
}

/// A Dynamixel Protocol 1.0 bus.
pub struct Bus {
    port: Box<dyn SerialPort>,
    options: BusOptions,
    status_return_level: [StatusReturnLevel; 254],
    return_delay: [u8; 254],
    decoder: Decoder,
    stats: BusStats,
}

/// What a transaction waits for.
#[derive(Clone, Copy)]
enum Expect {
    Nothing,
    Status { data_len: usize },
}

impl Bus {
    /// A bus on an open port. Every servo is assumed to have the factory Status Return Level
    /// (2) and Return Delay Time (250 = 500 µs) until told otherwise.
    pub fn new(port: Box<dyn SerialPort>, options: BusOptions) -> Self {
        Bus {
            port,
            options,
            status_return_level: [StatusReturnLevel::All; 254],
            return_delay: [250; 254],
            decoder: Decoder::status(),
            stats: BusStats::default(),
        }
    }

    /// Opens `path` at `options.baud`, 8N1, no flow control.
    ///
    /// # Errors
    /// The port cannot be opened.
    pub fn open(path: &str, options: BusOptions) -> Result<Self, BusError> {
        let port = serialport::new(path, options.baud)
            .timeout(options.margin)
            .open()
            .map_err(|e| BusError::Io {
                id: BROADCAST_ID,
                source: io::Error::other(format!("{path}: {e}")),
            })?;
        Ok(Bus::new(port, options))
    }

    /// The options.
    pub fn options(&self) -> &BusOptions {
        &self.options
    }

    /// Sets how many times a failed transaction is repeated.
    pub fn set_retries(&mut self, retries: u8) {
        self.options.retries = retries;
    }

    /// The counters.
    pub fn stats(&self) -> BusStats {
        self.stats
    }

    /// Declares servo `id`'s Status Return Level (e.g. after reading address 16).
    pub fn set_status_return_level(&mut self, id: u8, level: StatusReturnLevel) {
        if id <= MAX_ID {
            self.status_return_level[usize::from(id)] = level;
        }
    }

    /// The Status Return Level assumed for `id`.
    pub fn status_return_level(&self, id: u8) -> StatusReturnLevel {
        self.status_return_level
            .get(usize::from(id))
            .copied()
            .unwrap_or(StatusReturnLevel::All)
    }

    /// Declares servo `id`'s Return Delay Time (raw, 2 µs per unit).
    pub fn set_return_delay(&mut self, id: u8, raw: u8) {
        if id <= MAX_ID {
            self.return_delay[usize::from(id)] = raw;
        }
    }

    /// The reply timeout for a request of `tx` bytes and a reply of `rx` bytes to `id`.
    pub fn reply_timeout(&self, id: u8, tx: usize, rx: usize) -> Duration {
        let rdt = self
            .return_delay
            .get(usize::from(id))
            .copied()
            .unwrap_or(250);
        wire_time(tx + rx, self.options.baud)
            + Duration::from_secs_f64(ax12::return_delay(rdt))
            + self.options.margin
    }

    /// PING `id`; a servo always answers PING, whatever its Status Return Level (Protocol 1.0).
    /// Returns the servo's alarm bits.
    ///
    /// # Errors
    /// Broadcast ID, communication failure or refusal.
    pub fn ping(&mut self, id: u8) -> Result<ErrorBits, BusError> {
        let p = unicast(id, protocol1::ping(id))?;
        self.transact(&p, Expect::Status { data_len: 0 }, &mut [])
    }

    /// PING followed by READ of the model number, as DynamixelSDK's `ping()` does.
    ///
    /// # Errors
    /// As [`Bus::ping`] and [`Bus::read`].
    pub fn model_number(&mut self, id: u8) -> Result<u16, BusError> {
        self.ping(id)?;
        self.read_u16(id, ax12::MODEL_NUMBER.address)
    }

    /// READ `out.len()` bytes from `address` of `id` into `out`; returns the alarm bits.
    ///
    /// # Errors
    /// Broadcast ID, Status Return Level 0, communication failure or refusal.
    pub fn read(&mut self, id: u8, address: u8, out: &mut [u8]) -> Result<ErrorBits, BusError> {
        let len = u8::try_from(out.len()).map_err(|_| BusError::Encode {
            id,
            source: EncodeError::TooLong {
                len: out.len(),
                max: protocol1::MAX_PARAMS,
            },
        })?;
        let p = unicast(id, protocol1::read(id, address, len))?;
        if self.status_return_level(id) < StatusReturnLevel::PingRead {
            return Err(BusError::NoReplyExpected {
                id,
                level: self.status_return_level(id),
                instruction: "READ",
            });
        }
        self.transact(
            &p,
            Expect::Status {
                data_len: out.len(),
            },
            out,
        )
    }

    /// READ one byte.
    ///
    /// # Errors
    /// As [`Bus::read`].
    pub fn read_u8(&mut self, id: u8, address: u8) -> Result<u8, BusError> {
        let mut b = [0u8; 1];
        self.read(id, address, &mut b)?;
        Ok(b[0])
    }

    /// READ a little-endian 16-bit value.
    ///
    /// # Errors
    /// As [`Bus::read`].
    pub fn read_u16(&mut self, id: u8, address: u8) -> Result<u16, BusError> {
        let mut b = [0u8; 2];
        self.read(id, address, &mut b)?;
        Ok(u16::from_le_bytes(b))
    }

    /// READ a register of the control table.
    ///
    /// # Errors
    /// As [`Bus::read`].
    pub fn read_register(&mut self, id: u8, reg: &ax12::Register) -> Result<u16, BusError> {
        if reg.size == 2 {
            self.read_u16(id, reg.address)
        } else {
            self.read_u8(id, reg.address).map(u16::from)
        }
    }

    /// WRITE `data` from `address` of `id` (or broadcast). Returns the alarm bits of the
    /// reply, or none if no reply is due. Writes to Return Delay Time (5) or Status Return
    /// Level (16) update the bus's per-servo tracking.
    ///
    /// # Errors
    /// Communication failure or refusal.
    pub fn write(&mut self, id: u8, address: u8, data: &[u8]) -> Result<ErrorBits, BusError> {
        let p = protocol1::write(id, address, data)
            .map_err(|source| BusError::Encode { id, source })?;
        let alarms = self.transact(&p, self.write_expect(id), &mut [])?;
        self.track_write(id, address, data);
        self.eeprom_quiet(address, data.len());
        Ok(alarms)
    }

    /// Waits out the servo's silence after a write that reached the EEPROM area.
    fn eeprom_quiet(&self, address: u8, len: usize) {
        let end = (usize::from(address) + len).min(usize::from(ax12::TORQUE_ENABLE.address));
        let eeprom_bytes = end.saturating_sub(usize::from(address));
        if eeprom_bytes > 0 {
            std::thread::sleep(self.options.eeprom_quiet_per_byte * eeprom_bytes as u32);
        }
    }

    /// WRITE a register of the control table, checking its write range first.
    ///
    /// # Errors
    /// A read-only register or out-of-range value, or as [`Bus::write`].
    pub fn write_register(
        &mut self,
        id: u8,
        reg: &ax12::Register,
        value: u16,
    ) -> Result<ErrorBits, BusError> {
        if reg.access == ax12::Access::Read || !reg.accepts(value) {
            return Err(BusError::Range {
                id,
                register: reg.name,
                value,
                min: reg.range.0,
                max: reg.range.1,
            });
        }
        if reg.size == 2 {
            self.write(id, reg.address, &value.to_le_bytes())
        } else {
            self.write(id, reg.address, &[value as u8])
        }
    }

    /// REG_WRITE `data` from `address` of `id`, executed by [`Bus::action`].
    ///
    /// # Errors
    /// Communication failure or refusal.
    pub fn reg_write(&mut self, id: u8, address: u8, data: &[u8]) -> Result<ErrorBits, BusError> {
        let p = protocol1::reg_write(id, address, data)
            .map_err(|source| BusError::Encode { id, source })?;
        self.transact(&p, self.write_expect(id), &mut [])
    }

    /// ACTION: executes registered writes. Usually broadcast (no reply).
    ///
    /// # Errors
    /// Communication failure or refusal.
    pub fn action(&mut self, id: u8) -> Result<ErrorBits, BusError> {
        let p = protocol1::action(id).map_err(|source| BusError::Encode { id, source })?;
        self.transact(&p, self.write_expect(id), &mut [])
    }

    /// RESET (factory reset) of `id`: the servo comes back as ID 1 at 1 Mbps with factory
    /// Status Return Level and Return Delay Time (Protocol 1.0, RESET).
    ///
    /// # Errors
    /// Communication failure or refusal.
    pub fn reset(&mut self, id: u8) -> Result<ErrorBits, BusError> {
        let p = protocol1::reset(id).map_err(|source| BusError::Encode { id, source })?;
        let alarms = self.transact(&p, self.write_expect(id), &mut [])?;
        self.set_status_return_level(1, StatusReturnLevel::All);
        self.set_return_delay(1, 250);
        // The factory reset rewrites the EEPROM area [assumption: the same per-byte silence
        // as a WRITE of it (USB2AX notes)].
        self.eeprom_quiet(0, usize::from(ax12::TORQUE_ENABLE.address));
        Ok(alarms)
    }

    /// SYNC_WRITE `L` bytes from `address` to each `(id, data)`; never answered (Protocol 1.0).
    ///
    /// # Errors
    /// An invalid entry, or the port failed.
    pub fn sync_write<const L: usize>(
        &mut self,
        address: u8,
        entries: &[(u8, [u8; L])],
    ) -> Result<(), BusError> {
        let p = protocol1::sync_write(address, entries).map_err(|source| BusError::Encode {
            id: BROADCAST_ID,
            source,
        })?;
        self.transact(&p, Expect::Nothing, &mut [])?;
        for (id, data) in entries {
            self.track_write(*id, address, data);
        }
        self.eeprom_quiet(address, L);
        Ok(())
    }

    /// The servos among `ids` that answer PING, with their model numbers (one ID at a time:
    /// broadcast PING is unreliable on Protocol 1.0). Servos that do not answer are
    /// skipped; any other failure is returned.
    ///
    /// # Errors
    /// A refusal or port failure.
    pub fn scan(&mut self, ids: impl IntoIterator<Item = u8>) -> Result<Vec<(u8, u16)>, BusError> {
        let mut found = Vec::new();
        for id in ids {
            match self.model_number(id) {
                Ok(model) => found.push((id, model)),
                Err(e) if e.is_communication() => {}
                Err(e) => return Err(e),
            }
        }
        Ok(found)
    }

    /// Changes the line rate (bps) of the port and of the reply timeouts.
    ///
    /// # Errors
    /// The port refuses the rate.
    pub fn set_baud(&mut self, baud: u32) -> Result<(), BusError> {
        self.port.set_baud_rate(baud).map_err(|e| BusError::Io {
            id: BROADCAST_ID,
            source: io::Error::other(format!("{baud} bps: {e}")),
        })?;
        self.options.baud = baud;
        Ok(())
    }

    /// [`Bus::scan`] at each rate of `bauds` (e.g. the nominal rates of
    /// [`ax12::STANDARD_BAUDS`]): finds servos whose Baud Rate was changed (by a broadcast
    /// write, say). The port is left at its original rate.
    ///
    /// # Errors
    /// A rate the port refuses, or as [`Bus::scan`].
    pub fn sweep(
        &mut self,
        bauds: &[u32],
        ids: impl IntoIterator<Item = u8> + Clone,
    ) -> Result<Vec<Found>, BusError> {
        let original = self.options.baud;
        let mut found = Vec::new();
        let result = bauds.iter().try_for_each(|&baud| {
            self.set_baud(baud)?;
            for (id, model) in self.scan(ids.clone())? {
                found.push(Found { id, model, baud });
            }
            Ok(())
        });
        self.set_baud(original)?;
        result.map(|()| found)
    }

    fn write_expect(&self, id: u8) -> Expect {
        if id == BROADCAST_ID || self.status_return_level(id) < StatusReturnLevel::All {
            Expect::Nothing
        } else {
            Expect::Status { data_len: 0 }
        }
    }

    /// Updates the per-servo Return Delay Time and Status Return Level after a write that
    /// covered address 5 or 16 (no allocation: this runs on every control tick).
    fn track_write(&mut self, id: u8, address: u8, data: &[u8]) {
        let at = |reg: &ax12::Register| {
            usize::from(reg.address)
                .checked_sub(usize::from(address))
                .and_then(|k| data.get(k).copied())
        };
        let (rdt, srl) = (at(&ax12::RETURN_DELAY_TIME), at(&ax12::STATUS_RETURN_LEVEL));
        if rdt.is_none() && srl.is_none() {
            return;
        }
        let ids = if id == BROADCAST_ID {
            0..=MAX_ID
        } else {
            id..=id
        };
        for i in ids {
            if let Some(raw) = rdt {
                self.set_return_delay(i, raw);
            }
            if let Some(raw) = srl {
                self.set_status_return_level(i, StatusReturnLevel::from_raw(raw));
            }
        }
    }

    /// Sends `packet` and collects its reply, with retries.
    fn transact(
        &mut self,
        packet: &Packet,
        expect: Expect,
        out: &mut [u8],
    ) -> Result<ErrorBits, BusError> {
        let id = packet.id();
        let attempts = self.options.retries.saturating_add(1);
        let mut last = None;
        for attempt in 0..attempts {
            if attempt > 0 {
                self.stats.retries += 1;
            }
            match self.attempt(packet, expect, out) {
                Ok(error) if !error.refusals().is_empty() => {
                    return Err(BusError::Status {
                        id,
                        refusals: error.refusals(),
                        alarms: error.alarms(),
                    });
                }
                Ok(error) => return Ok(error.alarms()),
                Err(e) if e.is_communication() => last = Some(e),
                Err(e) => return Err(e),
            }
        }
        Err(match last {
            Some(BusError::Timeout { id, timeout, .. }) => BusError::Timeout {
                id,
                timeout,
                attempts,
            },
            Some(e) => e,
            None => unreachable_timeout(id),
        })
    }

    fn attempt(
        &mut self,
        packet: &Packet,
        expect: Expect,
        out: &mut [u8],
    ) -> Result<ErrorBits, BusError> {
        let id = packet.id();
        let io = |source| BusError::Io { id, source };
        self.port
            .clear(ClearBuffer::Input)
            .map_err(|e| io(io::Error::from(e)))?;
        self.decoder.clear();
        let tx_time = wire_time(packet.len(), self.options.baud) + self.options.margin;
        self.port.set_timeout(tx_time).map_err(|e| io(e.into()))?;
        self.port.write_all(packet.as_bytes()).map_err(io)?;
        self.port.flush().map_err(io)?;
        self.stats.tx_bytes += packet.len() as u64;
        self.stats.packets += 1;
        let Expect::Status { data_len } = expect else {
            return Ok(ErrorBits(0));
        };
        let timeout = self.reply_timeout(id, packet.len(), data_len + protocol1::PACKET_OVERHEAD);
        let deadline = Instant::now() + timeout;
        let mut wrong_id = None;
        let mut corrupted = None;
        let mut chunk = [0u8; 64];
        loop {
            let now = Instant::now();
            if now >= deadline {
                break;
            }
            self.port
                .set_timeout(deadline - now)
                .map_err(|e| io(e.into()))?;
            let n = match self.port.read(&mut chunk) {
                Ok(n) => n,
                Err(e) if e.kind() == io::ErrorKind::TimedOut => break,
                Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
                Err(e) => return Err(io(e)),
            };
            self.stats.rx_bytes += n as u64;
            for &b in &chunk[..n] {
                self.decoder.push(b);
                while let Some(r) = self.decoder.poll() {
                    match r {
                        Ok(f) if f.id() == id => {
                            if f.params().len() != data_len {
                                return Err(BusError::ReplyLength {
                                    id,
                                    expected: data_len,
                                    received: f.params().len(),
                                });
                            }
                            out.copy_from_slice(f.params());
                            return Ok(f.error());
                        }
                        Ok(f) => wrong_id = Some(f.id()),
                        Err(c) => corrupted = Some(c),
                    }
                }
            }
        }
        Err(if let Some(source) = corrupted {
            BusError::Checksum { id, source }
        } else if let Some(received) = wrong_id {
            BusError::WrongId { id, received }
        } else {
            BusError::Timeout {
                id,
                timeout,
                attempts: 1,
            }
        })
    }
}

fn unreachable_timeout(id: u8) -> BusError {
    BusError::Timeout {
        id,
        timeout: Duration::ZERO,
        attempts: 0,
    }
}

fn unicast(id: u8, packet: Result<Packet, EncodeError>) -> Result<Packet, BusError> {
    if id == BROADCAST_ID {
        return Err(BusError::Encode {
            id,
            source: EncodeError::InvalidId { id },
        });
    }
    packet.map_err(|source| BusError::Encode { id, source })
}
