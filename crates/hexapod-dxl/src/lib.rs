//! # hexapod-dxl
//!
//! Dynamixel AX-12A support for hexapod (sources below, cited by their names in the
//! modules):
//! - [`protocol1`]: the Protocol 1.0 codec (core only, no allocation);
//! - [`ax12`]: the AX-12A control table and every unit conversion;
//! - [`bus`]: the serial bus (timeouts, flushing, retries, Status Return Level);
//! - [`emulator`]: a virtual AX-12A bus on a pseudo-terminal;
//! - [`config`]: the robot configuration file (servo IDs, directions, offsets, limits);
//! - [`calibration`]: NUKE-style calibration steps over a bus;
//! - [`fault`]: the fault policy of a running robot (alarms, lost servos, the sit after);
//! - [`platform`]: [`DxlPlatform`], the `hexapod_core::Platform` of a real robot;
//! - [`timing`]: the bytes and modelled bus time of one control tick.
//!
//! # Sources
//! - *AX-12A e-Manual*: ROBOTIS e-Manual, AX-12A (specifications and control table),
//!   <https://emanual.robotis.com/docs/en/dxl/ax/ax-12a/>;
//! - *Protocol 1.0*: ROBOTIS e-Manual, Protocol 1.0, <https://emanual.robotis.com/docs/en/dxl/protocol1/>;
//! - *AX-12 manual*: ROBOTIS, *Dynamixel AX-12 User's Manual* (2006-06-14);
//! - *USB2AX notes*: Xevelabs, "Dynamixel protocol notes" (measured AX-12 reply latency,
//!   EEPROM write silence), <http://xevelabs.com/doku.php?id=product:usb2ax:dynamixel_protocol_notes>;
//! - *DynamixelSDK*: ROBOTIS-GIT/DynamixelSDK, `protocol1_packet_handler`,
//!   <https://github.com/ROBOTIS-GIT/DynamixelSDK>;
//! - *Phoenix*: KurtE/Arduino_Phoenix_Parts, `Phoenix/PhantomX_V2_Commander_AX12_Stock/Hex_Cfg.h`
//!   (the stock PhantomX servo IDs), <https://github.com/KurtE/Arduino_Phoenix_Parts>.
//!
//! # After a bus storm
//! What valid broadcast packets legitimately change (ROBOTIS e-Manual, Protocol 1.0,
//! <https://emanual.robotis.com/docs/en/dxl/protocol1/>, and the AX-12A control table,
//! <https://emanual.robotis.com/docs/en/dxl/ax/ax-12a/>), and what the emulator does alike:
//! - no broadcast packet is ever answered ("Status Packet will not be returned if Broadcast
//!   ID(0xFE) is used");
//! - RESET restores the factory control table of every servo on the line: ID 1, Baud Rate 1
//!   (1 Mbps), Return Delay Time 250 (500 µs), Status Return Level 2, angle limits 0-1023,
//!   torque off; all servos then share ID 1 and collide;
//! - a WRITE (or a SYNC_WRITE entry for a servo's current ID) is executed only if every byte
//!   falls in a writable register, every written value is inside its register's range and
//!   the EEPROM is not locked; otherwise nothing changes (a unicast gets the Range Error
//!   bit). A broadcast ID write gives every servo on the line that ID; a Baud Rate write
//!   moves the servo to 2 Mbps / (value + 1), where it no longer hears this line;
//! - Lock (47) = 1 refuses EEPROM writes (and RESET \[assumption\]) until power-off.
//!
//! Servos are found again by scanning every standard rate ([`ax12::STANDARD_BAUDS`] with
//! [`Bus::sweep`], `hexapod dxl scan --sweep`); one left at another Baud Rate value answers
//! only a scan at its own rate (`--baud`). Servos that share an ID answer together (the
//! emulator ANDs their replies, so identical ones look like one servo): separate them (one
//! on the bus at a time) and renumber. `tests/storm.rs` checks all of this against 6000
//! seeded broadcast packets.
//!
//! During a run the fault policy ([`fault`]) ends the gait when a servo raises an alarm or
//! misses 3 consecutive reads, sits the others down at a bounded speed and names the servo.

pub mod ax12;
pub mod bus;
pub mod calibration;
pub mod config;
pub mod emulator;
pub mod fault;
pub mod platform;
pub mod protocol1;
pub mod timing;

pub use bus::{Bus, BusError, BusOptions, BusStats};
pub use config::{ConfigError, RobotConfig};
pub use emulator::{Emulator, EmulatorHandle, EmulatorOptions};
pub use fault::{FaultPolicy, RunStop, ServoFault};
pub use platform::{DxlPlatform, Pacing, PlatformError};
