//! The fault policy of a running robot: when a servo's state or silence must end the gait,
//! and how the others are then brought down.
//!
//! - A servo alarm (overload, overheating, input voltage: the status packet's error bits 5,
//!   2, 0, ROBOTIS e-Manual Protocol 1.0, "Status Packet") ends the run at the first reply
//!   that carries it. The angle-limit alarm does not: targets are clamped into the configured
//!   limits before they are sent.
//! - A servo that misses [`FaultPolicy::missed_reads`] consecutive feedback reads (each read
//!   is already retried by the bus the first time) is lost and ends the run; a single miss
//!   (a corrupted reply on a noisy bus, a late reply on a loaded host) does not.
//! - After the run ends on a fault the other servos sit down ([`FaultPolicy::sit_speed`]
//!   bounds every joint's speed, so the sit takes longer for a robot far from sitting) and
//!   then go limp: [`crate::DxlPlatform::fault_stop`]; after any other end the robot sits
//!   down at the usual speed ([`crate::DxlPlatform::safe_stop`]). A servo that missed the
//!   last read may have been reset to ID 1, which is then checked
//!   ([`crate::DxlPlatform::detect_reset_servo`]). [`crate::DxlPlatform::stop_run`] does all
//!   of this.

use crate::config::{PHANTOMX_IDS, joint_name};
use crate::platform::{DxlPlatform, JointFault, PlatformError, ResetServo, StopReport};
use crate::protocol1::ErrorBits;
use core::fmt;

/// How a run reacts to faulty servos.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FaultPolicy {
    /// Consecutive missed feedback reads after which a servo counts as lost (≥ 1).
    pub missed_reads: u32,
    /// Largest joint speed while the remaining servos sit down after a fault (rad/s).
    pub sit_speed: f64,
}

impl Default for FaultPolicy {
    /// 3 missed reads (60 ms at 50 Hz), sitting at ≤ 1 rad/s (a sixth of the AX-12A's
    /// 59 rpm no-load speed).
    fn default() -> Self {
        FaultPolicy {
            missed_reads: 3,
            sit_speed: 1.0,
        }
    }
}

/// Why a run must stop: one servo, its joint, and what happened.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ServoFault {
    /// 18-vector index of the joint (leg-major: LF, LM, LR, RF, RM, RR × coxa, femur, tibia).
    pub joint: usize,
    /// The servo's ID.
    pub id: u8,
    /// What the servo did.
    pub kind: FaultKind,
}

/// What a faulty servo did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FaultKind {
    /// It reported alarm bits (overload, overheating, input voltage).
    Alarm(ErrorBits),
    /// Its feedback read failed `misses` times in a row; `last` is the last failure.
    Lost {
        /// Consecutive missed reads.
        misses: u32,
        /// How the last read failed.
        last: JointFault,
    },
}

impl fmt::Display for ServoFault {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "servo {} ({}): ", self.id, joint_name(self.joint))?;
        match self.kind {
            FaultKind::Alarm(bits) => {
                let names: Vec<&str> = bits.names().collect();
                write!(f, "alarm {}", names.join("+"))
            }
            FaultKind::Lost { misses, last } => {
                write!(f, "{misses} consecutive missed reads, last: ")?;
                match last {
                    JointFault::Timeout => f.write_str("no reply (lost servo)"),
                    JointFault::Checksum => f.write_str("corrupted replies (ID collision?)"),
                    JointFault::WrongId { received } => write!(f, "reply from ID {received}"),
                    JointFault::ReplyLength => f.write_str("reply of the wrong length"),
                    JointFault::Refused(bits) => {
                        let names: Vec<&str> = bits.names().collect();
                        write!(f, "refused the read ({})", names.join("+"))
                    }
                }
            }
        }
    }
}

/// Counts each servo's consecutive missed reads and applies a [`FaultPolicy`].
#[derive(Clone, Debug)]
pub struct ServoWatch {
    policy: FaultPolicy,
    ids: [u8; 18],
    misses: [u32; 18],
    faults: Vec<ServoFault>,
}

impl ServoWatch {
    /// A watch over the servos `ids` (leg-major).
    pub fn new(policy: FaultPolicy, ids: [u8; 18]) -> Self {
        ServoWatch {
            policy,
            ids,
            misses: [0; 18],
            // An alarm and a loss per joint at most: observing never allocates.
            faults: Vec::with_capacity(36),
        }
    }

    /// The policy.
    pub fn policy(&self) -> &FaultPolicy {
        &self.policy
    }

    /// Takes one read's outcome per joint: its alarm bits and whether (and how) it failed.
    /// Returns the faults that now end the run, in joint order (empty: carry on).
    pub fn observe(
        &mut self,
        alarms: &[ErrorBits; 18],
        faults: &[Option<JointFault>; 18],
    ) -> &[ServoFault] {
        self.faults.clear();
        for k in 0..18 {
            let id = self.ids[k];
            let serious = ErrorBits(alarms[k].0 & !ErrorBits::ANGLE_LIMIT).alarms();
            if !serious.is_empty() {
                self.faults.push(ServoFault {
                    joint: k,
                    id,
                    kind: FaultKind::Alarm(serious),
                });
            }
            match faults[k] {
                None => self.misses[k] = 0,
                Some(last) => {
                    self.misses[k] = self.misses[k].saturating_add(1);
                    if self.misses[k] >= self.policy.missed_reads.max(1) {
                        self.faults.push(ServoFault {
                            joint: k,
                            id,
                            kind: FaultKind::Lost {
                                misses: self.misses[k],
                                last,
                            },
                        });
                    }
                }
            }
        }
        &self.faults
    }

    /// The faults of the last [`ServoWatch::observe`].
    pub fn faults(&self) -> &[ServoFault] {
        &self.faults
    }

    /// Consecutive missed reads of each joint's servo so far.
    pub fn misses(&self) -> &[u32; 18] {
        &self.misses
    }
}

impl Default for ServoWatch {
    /// The default policy over the stock PhantomX IDs.
    fn default() -> Self {
        ServoWatch::new(FaultPolicy::default(), PHANTOMX_IDS)
    }
}

/// How [`DxlPlatform::stop_run`] brought the robot down.
#[derive(Clone, Debug, PartialEq)]
pub struct RunStop {
    /// The faults that ended the run, in joint order (empty: it ended otherwise).
    pub faulty: Vec<ServoFault>,
    /// The sit-down and torque-off.
    pub stop: StopReport,
    /// A servo found reset to ID 1 (checked only when a servo missed the last read).
    pub reset_servo: Option<ResetServo>,
}

impl DxlPlatform {
    /// Ends a run by the fault policy: after servo faults [`DxlPlatform::fault_stop`], the
    /// bounded-speed sit, otherwise [`DxlPlatform::safe_stop`], to `sit` (model joint angles,
    /// rad) in `duration` seconds at `rate` Hz; then, if a servo missed the last read, the
    /// reset-to-ID-1 check.
    ///
    /// # Errors
    /// As [`DxlPlatform::safe_stop`] and [`DxlPlatform::detect_reset_servo`].
    pub fn stop_run(
        &mut self,
        sit: &[f64; 18],
        duration: f64,
        rate: f64,
    ) -> Result<RunStop, PlatformError> {
        let faulty = self.servo_faults().to_vec();
        let lost = self.faults().iter().any(Option::is_some);
        let stop = if faulty.is_empty() {
            self.safe_stop(sit, duration, rate)
        } else {
            self.fault_stop(sit, duration, rate)
        }?;
        let reset_servo = if lost {
            self.detect_reset_servo()?
        } else {
            None
        };
        Ok(RunStop {
            faulty,
            stop,
            reset_servo,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_lost_servo_counts_only_after_consecutive_misses_and_alarms_count_at_once() {
        let mut w = ServoWatch::default();
        let ok = [None; 18];
        let mut miss = [None; 18];
        miss[13] = Some(JointFault::Timeout);
        let quiet = [ErrorBits(0); 18];
        assert!(w.observe(&quiet, &miss).is_empty());
        assert!(w.observe(&quiet, &ok).is_empty(), "a miss is forgiven");
        assert!(w.observe(&quiet, &miss).is_empty());
        assert!(w.observe(&quiet, &miss).is_empty());
        let f = w.observe(&quiet, &miss).to_vec();
        assert_eq!(f.len(), 1);
        assert_eq!((f[0].joint, f[0].id), (13, 16));
        assert_eq!(
            f[0].to_string(),
            "servo 16 (rm.femur): 3 consecutive missed reads, last: no reply (lost servo)"
        );
        let mut hot = quiet;
        hot[2] = ErrorBits(ErrorBits::OVERHEATING | ErrorBits::ANGLE_LIMIT);
        let f = w.observe(&hot, &ok).to_vec();
        assert_eq!(f[0].to_string(), "servo 5 (lf.tibia): alarm overheating");
        hot[2] = ErrorBits(ErrorBits::ANGLE_LIMIT);
        assert!(
            w.observe(&hot, &ok).is_empty(),
            "angle limit is not a fault"
        );
    }
}
