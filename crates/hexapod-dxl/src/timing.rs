//! [`TickTiming`]: the modelled bus time of one control tick of [`crate::DxlPlatform`], from
//! the packets it sends: one goal SYNC_WRITE and one feedback READ per servo, each READ
//! answered after the servo's firmware latency and Return Delay Time.
//!
//! The packet lengths come from the [`crate::protocol1`] encoder itself, so the model follows
//! whatever the platform sends; the wire time is [`wire_time`] (10 bits per byte).

use crate::ax12;
use crate::bus::wire_time;
use crate::config::PHANTOMX_IDS;
use crate::protocol1::{self, PACKET_OVERHEAD};

/// Firmware reply latency of an AX-12A READ before its Return Delay Time (s): 22 µs (USB2AX
/// notes; the emulator's default `firmware_latency`).
pub const READ_FIRMWARE_LATENCY: f64 = 22e-6;

/// The factory Return Delay Time (raw): 250, i.e. 500 µs.
pub const FACTORY_RETURN_DELAY: u8 = 250;

/// Bytes and modelled bus time of one control tick.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct TickTiming {
    /// Line rate (bps).
    pub baud: u32,
    /// Every servo's Return Delay Time (s).
    pub return_delay: f64,
    /// Servos on the bus.
    pub servos: usize,
    /// The goal SYNC_WRITE (goal position + moving speed of every servo), bytes.
    pub write_bytes: usize,
    /// One feedback READ request (addresses 36-41), bytes.
    pub read_bytes: usize,
    /// One feedback status reply, bytes.
    pub reply_bytes: usize,
    /// All bytes of the tick, both directions.
    pub bytes: usize,
    /// Their wire time at `baud` (s).
    pub wire_time: f64,
    /// The servos' reply delays: `servos` × (firmware latency + Return Delay Time) (s).
    pub reply_delay: f64,
    /// Wire time plus reply delays: the bus time of one tick (s).
    pub bus_time: f64,
    /// The fastest control rate the bus allows, 1 / `bus_time` (Hz).
    pub max_rate: f64,
}

impl TickTiming {
    /// The tick of the 18-servo PhantomX at `baud` with every servo's Return Delay Time
    /// `return_delay` (raw, 2 µs per unit).
    pub fn phantomx(baud: u32, return_delay: u8) -> TickTiming {
        let goals = PHANTOMX_IDS.map(|id| (id, [0u8; 4]));
        // The encoder accepts these by construction (distinct valid IDs, 90 parameter bytes).
        let write_bytes =
            protocol1::sync_write(ax12::GOAL_POSITION.address, &goals).map_or(0, |p| p.len());
        let read_bytes =
            protocol1::read(PHANTOMX_IDS[0], ax12::FEEDBACK_ADDRESS, ax12::FEEDBACK_LEN)
                .map_or(0, |p| p.len());
        let reply_bytes = PACKET_OVERHEAD + usize::from(ax12::FEEDBACK_LEN);
        let servos = PHANTOMX_IDS.len();
        let bytes = write_bytes + servos * (read_bytes + reply_bytes);
        let wire = wire_time(bytes, baud).as_secs_f64();
        let rdt = ax12::return_delay(return_delay);
        let reply_delay = servos as f64 * (READ_FIRMWARE_LATENCY + rdt);
        let bus_time = wire + reply_delay;
        TickTiming {
            baud,
            return_delay: rdt,
            servos,
            write_bytes,
            read_bytes,
            reply_bytes,
            bytes,
            wire_time: wire,
            reply_delay,
            bus_time,
            max_rate: 1.0 / bus_time,
        }
    }

    /// The share of a control period at `rate` (Hz) the bus is busy (1 = no time left).
    pub fn load_at(&self, rate: f64) -> f64 {
        self.bus_time * rate
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// By hand: SYNC_WRITE = 4 header/ID/length + instruction + address + entry length +
    /// 18 × (ID + 4 data) + checksum = 98; READ = 6 overhead + address + length = 8; status =
    /// 6 overhead + 6 data = 12; 98 + 18 × 20 = 458 bytes = 4580 bit times = 4.58 ms at
    /// 1 Mbps. Replies: 18 × 22 µs = 0.396 ms at RDT 0 (4.976 ms, 201.0 Hz), 18 × 522 µs =
    /// 9.396 ms at the factory RDT 250 (13.976 ms, 71.55 Hz).
    #[test]
    fn the_phantomx_tick_matches_the_hand_count() {
        let t = TickTiming::phantomx(1_000_000, 0);
        assert_eq!((t.write_bytes, t.read_bytes, t.reply_bytes), (98, 8, 12));
        assert_eq!(t.bytes, 458);
        assert!((t.wire_time - 4.58e-3).abs() < 1e-12, "{}", t.wire_time);
        assert!((t.reply_delay - 0.396e-3).abs() < 1e-12);
        assert!((t.bus_time - 4.976e-3).abs() < 1e-12);
        assert!((t.max_rate - 1.0 / 4.976e-3).abs() < 1e-9);
        let f = TickTiming::phantomx(1_000_000, FACTORY_RETURN_DELAY);
        assert!((f.return_delay - 500e-6).abs() < 1e-15);
        assert_eq!(f.bytes, 458);
        assert!((f.bus_time - 13.976e-3).abs() < 1e-12, "{}", f.bus_time);
        assert!((f.load_at(50.0) - 0.6988).abs() < 1e-9);
        // At 57 600 bps the same bytes take 79.5 ms: too slow for 50 Hz.
        let slow = TickTiming::phantomx(57_600, 0);
        assert!((slow.wire_time - 4580.0 / 57_600.0).abs() < 1e-9);
        assert!(slow.load_at(50.0) > 1.0);
    }
}
