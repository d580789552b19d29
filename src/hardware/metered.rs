//! [`Metered`]: the robot's platform with per-tick accounting of clamps and bus traffic, the
//! clamps it logs, and the faults the session has acknowledged.

use super::{JointClamps, TickTraffic};
use crate::runtime::{Observe, Truth};
use hexapod_core::{Feedback, JointTargets, Platform};
use hexapod_dxl::bus::{BusStats, wire_time};
use hexapod_dxl::config::joint_name;
use hexapod_dxl::{DxlPlatform, PlatformError};
use std::time::Instant;

/// [`DxlPlatform`] with per-tick accounting: clamped targets per joint and bus bytes from the
/// start of each read to the end of the following write.
pub(super) struct Metered {
    pub(super) inner: DxlPlatform,
    clamps: [(u64, f64); 18],
    mark: BusStats,
    read_start: Instant,
    io_time: f64,
    traffic: TickTraffic,
    bytes: u64,
    packets: u64,
    /// Joints clamped by the last write.
    clamped: [bool; 18],
    /// Joints newly clamped by the last write, with |requested − applied| (rad).
    newly_clamped: Vec<(usize, f64)>,
    /// Joints whose servo faults no longer end the run ([`Metered::acknowledge_faults`]).
    acknowledged: Vec<usize>,
    /// The start of the first and of the last read.
    first_read: Option<Instant>,
}

impl Metered {
    pub(super) fn new(inner: DxlPlatform) -> Self {
        Metered {
            inner,
            clamps: [(0, 0.0); 18],
            mark: BusStats::default(),
            read_start: Instant::now(),
            io_time: 0.0,
            traffic: TickTraffic {
                min_bytes: u64::MAX,
                ..TickTraffic::default()
            },
            bytes: 0,
            packets: 0,
            clamped: [false; 18],
            newly_clamped: Vec::new(),
            acknowledged: Vec::new(),
            first_read: None,
        }
    }

    /// Stops the present servo faults from ending the run (the session sets the feet down
    /// after one); a fault of another servo still does.
    pub(super) fn acknowledge_faults(&mut self) {
        self.acknowledged = self.inner.servo_faults().iter().map(|f| f.joint).collect();
    }

    /// The joints whose targets were clamped, with how often and by how much at worst.
    pub(super) fn clamps(&self) -> Vec<JointClamps> {
        self.clamps
            .iter()
            .enumerate()
            .filter(|(_, (n, _))| *n > 0)
            .map(|(k, &(count, worst))| JointClamps {
                joint: joint_name(k),
                count,
                worst,
            })
            .collect()
    }

    /// The bus traffic per tick so far.
    pub(super) fn traffic(&self) -> TickTraffic {
        let mut t = self.traffic;
        let n = t.ticks.max(1) as f64;
        t.mean_bytes = self.bytes as f64 / n;
        t.mean_packets = self.packets as f64 / n;
        t.mean_io_time = self.io_time / n;
        if t.ticks == 0 {
            t.min_bytes = 0;
        }
        let per_byte = wire_time(1, self.inner.config().baud).as_secs_f64();
        t.wire_time = t.mean_bytes * per_byte;
        let span = self
            .first_read
            .map_or(0.0, |f| (self.read_start - f).as_secs_f64());
        if t.ticks > 1 && span > 0.0 {
            t.achieved_rate = (t.ticks - 1) as f64 / span;
        }
        t
    }
}

impl Platform for Metered {
    type Error = PlatformError;

    fn read(&mut self) -> Result<Feedback, PlatformError> {
        self.mark = self.inner.bus().stats();
        self.read_start = Instant::now();
        self.first_read.get_or_insert(self.read_start);
        self.inner.read()
    }

    fn write(&mut self, targets: &JointTargets) -> Result<(), PlatformError> {
        self.inner.write(targets)?;
        let mut clamped = [false; 18];
        self.newly_clamped.clear();
        for c in self.inner.clamps() {
            let by = (c.requested - c.applied).abs();
            let (count, worst) = &mut self.clamps[c.joint];
            *count += 1;
            *worst = worst.max(by);
            clamped[c.joint] = true;
            if !self.clamped[c.joint] {
                self.newly_clamped.push((c.joint, by));
            }
        }
        self.clamped = clamped;
        let tick = self.inner.bus().stats().since(&self.mark);
        let io = self.read_start.elapsed().as_secs_f64();
        self.io_time += io;
        let t = &mut self.traffic;
        t.ticks += 1;
        t.max_io_time = t.max_io_time.max(io);
        t.max_bytes = t.max_bytes.max(tick.bytes());
        t.min_bytes = t.min_bytes.min(tick.bytes());
        t.retries += tick.retries;
        self.bytes += tick.bytes();
        self.packets += tick.packets;
        Ok(())
    }

    fn advance(&mut self, dt: f64) -> Result<(), PlatformError> {
        self.inner.advance(dt)
    }
}

impl Observe for Metered {
    fn truth(&self) -> Option<Truth> {
        self.inner.truth()
    }

    /// The platform's faults, unless every faulty servo has been acknowledged.
    fn fault(&self) -> Option<String> {
        let faults = self.inner.servo_faults();
        faults
            .iter()
            .any(|f| !self.acknowledged.contains(&f.joint))
            .then(|| self.inner.fault())
            .flatten()
    }

    /// The joints whose targets started being clamped into their limits with this write
    /// (one event per episode, not per tick).
    fn warning(&self) -> Option<String> {
        (!self.newly_clamped.is_empty()).then(|| {
            let joints: Vec<String> = self
                .newly_clamped
                .iter()
                .map(|&(k, by)| format!("{} by {by:.4} rad", joint_name(k)))
                .collect();
            format!(
                "targets clamped into the joint limits: {}",
                joints.join(", ")
            )
        })
    }
}
