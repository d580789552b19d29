//! The run recorder: one MCAP file per run that Foxglove and Rerun can open.
//!
//! Protobuf-encoded Foxglove schemas (<https://docs.foxglove.dev/docs/sdk/schemas>; protobuf because
//! Rerun decodes only that, <https://rerun.io/docs/reference/mcap>), all stamped
//! with the run's time (s since start, as nanoseconds):
//!
//! | topic | schema | content |
//! |---|---|---|
//! | `/tf` | `foxglove.FrameTransforms` | `world → base_link`, and every leg's `base_link → coxa → femur → tibia → foot` from FK (38)-(40) of the joints at that time (the simulator's with its true body; on hardware the measured ones with the controller's body estimate) |
//! | `/joint_states` | `foxglove.JointStates` | per joint: measured position, velocity and sensed torque (`<leg>_<joint>_joint`); commanded position and model torque (`<leg>_<joint>_joint/command`) |
//! | `/terrain` | `foxglove.Grid` | FLOAT32 `elevation` sampled from h(x, y), once |
//! | `/markers` | `foxglove.SceneUpdate` | feet at the `/tf` foot frames (green in contact, grey in swing; on hardware the controller's stance legs), the support polygon of the stance feet, obstacles |
//! | `/legs` | `hexapod.LegStates` | per leg: gait phase, swing/stance, lowering, contact, the controller's contact estimate |
//! | `/log` | `foxglove.Log` | controller and run-loop events |
//!
//! One more channel, `/robot_description` (`std_msgs/String` in JSON, `data` = the URDF, once
//! at time 0), is what Foxglove's 3D panel loads as the robot model: JSON because that is the
//! encoding Foxglove reads for a `std_msgs/String` outside ROS. The URDF is also attached
//! (`robot.urdf`) for other readers, and the run description is a `run` metadata record.
//! [`Recorder::finish`] writes the summary and footer; dropping a recorder finishes it too
//! (so an error or Ctrl-C that unwinds the run loop still leaves a valid file).
//!
//! Crash safety: a chunk is closed and handed to the OS at least every [`FLUSH_INTERVAL`]
//! of log or wall time, and then synced to the disk in the background, so a killed process
//! (or a robot losing power) loses about that much; `hexapod log recover` rewrites what is left
//! with a summary. The log-size budget ([`DEFAULT_MAX_BYTES`], [`Recorder::set_max_bytes`])
//! stops a run before a runaway duration fills the disk.

mod description;
mod disk_sync;
mod frames;
pub mod live;
mod log_file;
pub mod recover;
mod scene;
mod terrain_grid;

pub use description::{ROBOT_DESCRIPTION_SCHEMA, ROBOT_DESCRIPTION_TOPIC};
pub use scene::ObstacleMarker;

use disk_sync::DiskSync;
use foxglove::messages::{FrameTransforms, Grid, JointState, JointStates, Log, SceneUpdate};
use foxglove::{Channel, ChannelBuilder, Context, McapAttachment, McapWriter, McapWriterHandle};
use hexapod_core::{HexapodModel, Isometry3, Joint, JointAngles, LegId, PerLeg, Terrain};
use log_file::LogFile;
use std::borrow::Cow;
use std::collections::BTreeMap;
use std::fs::File;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, OnceLock};
use std::time::{Duration, Instant};

/// The longest span of log time (and of wall time) one chunk of the log covers before it is
/// closed and written through to the file: what a killed run loses at most (plus the sync).
pub const FLUSH_INTERVAL: Duration = Duration::from_secs(1);

/// The default log-size budget (bytes, 2 GiB). A run writes about 64 kB per second of log at
/// 50 Hz control, so this holds over nine hours (more than a battery lasts, and still hours
/// at a few times the rate), yet a runaway duration stops long before it fills a disk; it
/// also stays below FAT32's 4 GiB file limit (SD cards, USB sticks).
pub const DEFAULT_MAX_BYTES: u64 = 2 << 30;

/// Why recording failed.
#[derive(Debug, thiserror::Error)]
pub enum RecorderError {
    /// The MCAP file could not be created, written or finished.
    #[error("MCAP log {path}: {message}")]
    Mcap {
        /// The log file.
        path: PathBuf,
        /// What the writer reported.
        message: String,
    },
    /// The log reached its size budget: the run is stopped and the log finished.
    #[error(
        "MCAP log {path}: reached the log-size budget of {limit} bytes (--max-log-bytes) at \
         t = {time:.3} s; the run was stopped and the log finished"
    )]
    Budget {
        /// The log file.
        path: PathBuf,
        /// The budget (bytes).
        limit: u64,
        /// Log time of the last record (s).
        time: f64,
    },
    /// The live server could not start (address in use, not an address of this machine).
    #[error("live view on {addr}: {message}")]
    Live {
        /// The address asked for.
        addr: std::net::SocketAddr,
        /// What the server reported.
        message: String,
    },
}

/// The state of one leg for the `/legs` topic.
#[derive(Debug, Clone, Default, foxglove::Encode)]
pub struct LegState {
    /// Leg name (`lf`, ...).
    pub name: String,
    /// Gait phase in [0, 1).
    pub phase: f64,
    /// True while the leg swings.
    pub swing: bool,
    /// True during the lowering part of the swing (where Algorithm 1 acts).
    pub lowering: bool,
    /// True while the foot touches the ground: simulated, or on hardware the controller's
    /// stance (the leg does not swing).
    pub contact: bool,
    /// The controller's estimate that the foot touches (`ControllerData::touching`).
    pub touching: bool,
}

/// All six legs, the `hexapod.LegStates` message.
#[derive(Debug, Clone, Default, foxglove::Encode)]
pub struct LegStates {
    /// Legs in the order LF, LM, LR, RF, RM, RR.
    pub legs: Vec<LegState>,
}

/// Everything recorded at one control tick. Joint vectors are leg-major 18-vectors (rad,
/// rad/s, N·m); poses and points are in the world frame (m).
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    /// Time since the start of the run (s).
    pub time: f64,
    /// Pose of `base_link` in the world (simulator ground truth or the controller's estimate).
    pub body: Isometry3<f64>,
    /// Commanded joint positions (rad).
    pub commanded: [f64; 18],
    /// Measured joint positions (rad).
    pub measured: [f64; 18],
    /// The joint positions (rad) that go with `body` in `/tf` and `/markers`, if not
    /// `measured`: the simulator's, taken with its true body (the measurement a tick
    /// consumed was read a tick before), so the drawn feet are the true ones.
    pub posed: Option<[f64; 18]>,
    /// Measured joint velocities (rad/s).
    pub velocity: [f64; 18],
    /// Sensed joint torques (N·m), e.g. the AX-12A Present Load converted.
    pub sensed_torque: [f64; 18],
    /// Torques predicted by the dynamic model (N·m), when computed.
    pub model_torque: Option<[f64; 18]>,
    /// Gait phase of each leg in [0, 1).
    pub phase: [f64; 6],
    /// Whether each leg swings.
    pub swing: [bool; 6],
    /// Whether each leg is in the lowering part of its swing.
    pub lowering: [bool; 6],
    /// Whether each foot touches the ground: the simulator's truth, or on hardware (no
    /// truth) the controller's stance set.
    pub contact: [bool; 6],
    /// The controller's estimate that each foot touches (`ControllerData::touching`); false
    /// where no controller runs.
    pub touching: [bool; 6],
}

fn nanos(t: f64) -> u64 {
    // Run time is non-negative and far below 584 years.
    (t.max(0.0) * 1e9).round() as u64
}

/// An open MCAP log of one run.
pub struct Recorder {
    path: PathBuf,
    model: HexapodModel,
    writer: Option<McapWriterHandle<LogFile>>,
    /// Syncs flushed chunks to the disk.
    sync: DiskSync,
    /// Bytes handed to the file so far.
    size: Arc<AtomicU64>,
    max_bytes: u64,
    /// Log time (ns) and wall time of the last chunk flush.
    flushed_at: (u64, Instant),
    /// The first flush failure.
    failure: Option<String>,
    /// Channels and the writer only hold weak references to their context.
    _context: Arc<Context>,
    tf: Channel<FrameTransforms>,
    joint_states: Channel<JointStates>,
    terrain: Arc<Channel<Grid>>,
    /// The terrain grid once logged (sent again to live clients that subscribe later).
    grid: Arc<OnceLock<Grid>>,
    /// The robot description on `/robot_description` (logged once; sent again to live
    /// clients that subscribe later).
    #[cfg_attr(not(feature = "live"), allow(dead_code))]
    description: Arc<description::Description>,
    #[cfg(feature = "live")]
    live: Option<live::LiveServer>,
    markers: Channel<SceneUpdate>,
    legs: Channel<LegStates>,
    log: Channel<Log>,
    obstacles: Vec<ObstacleMarker>,
    joint_names: Vec<String>,
    messages: u64,
    last_time: u64,
}

impl Recorder {
    /// Creates (or overwrites) the log at `path`, attaches `urdf` (the robot description text) and writes
    /// `metadata` (scenario, seed, options, version) as the `run` record.
    ///
    /// # Errors
    /// [`RecorderError::Mcap`] if the file cannot be created or written.
    pub fn create(
        path: impl AsRef<Path>,
        model: &HexapodModel,
        urdf: &str,
        metadata: BTreeMap<String, String>,
    ) -> Result<Recorder, RecorderError> {
        let path = path.as_ref().to_path_buf();
        let err = |e: foxglove::FoxgloveError| RecorderError::Mcap {
            path: path.clone(),
            message: e.to_string(),
        };
        let io_err = |e: std::io::Error| RecorderError::Mcap {
            path: path.clone(),
            message: e.to_string(),
        };
        let file = File::create(&path).map_err(io_err)?;
        let sync =
            DiskSync::start(file.try_clone().map_err(io_err)?, FLUSH_INTERVAL).map_err(io_err)?;
        let file = LogFile::new(file);
        let size = file.size();
        let ctx = Context::new();
        let writer = McapWriter::new().context(&ctx).create(file).map_err(err)?;
        writer
            .attach(&McapAttachment {
                log_time: 0,
                create_time: 0,
                name: "robot.urdf".to_owned(),
                media_type: "application/xml".to_owned(),
                data: Cow::Borrowed(urdf.as_bytes()),
            })
            .map_err(err)?;
        writer.write_metadata("run", metadata).map_err(err)?;
        let description = description::Description::new(&ctx, urdf).map_err(err)?;
        description.log(None);
        let joint_names = LegId::ALL
            .iter()
            .flat_map(|l| Joint::ALL.map(|j| format!("{}_{}_joint", l.name(), j.name())))
            .collect();
        Ok(Recorder {
            tf: channel(&ctx, "/tf"),
            joint_states: channel(&ctx, "/joint_states"),
            terrain: Arc::new(channel(&ctx, "/terrain")),
            grid: Arc::new(OnceLock::new()),
            description: Arc::new(description),
            #[cfg(feature = "live")]
            live: None,
            markers: channel(&ctx, "/markers"),
            legs: channel(&ctx, "/legs"),
            log: channel(&ctx, "/log"),
            path,
            model: model.clone(),
            writer: Some(writer),
            sync,
            size,
            max_bytes: DEFAULT_MAX_BYTES,
            flushed_at: (0, Instant::now()),
            failure: None,
            _context: ctx,
            obstacles: Vec::new(),
            joint_names,
            messages: 1,
            last_time: 0,
        })
    }

    /// The log file's path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Messages logged so far.
    pub fn message_count(&self) -> u64 {
        self.messages
    }

    /// Sets the log-size budget (bytes; default [`DEFAULT_MAX_BYTES`]): once the file holds
    /// this much, [`Recorder::check`] fails. The finished file is then larger by at most the
    /// open chunk ([`FLUSH_INTERVAL`] of log) and the summary.
    pub fn set_max_bytes(&mut self, limit: u64) {
        self.max_bytes = limit;
    }

    /// Bytes written to the file so far (the open chunk's compressed part included).
    pub fn bytes_written(&self) -> u64 {
        self.size.load(Ordering::Relaxed)
    }

    /// `Ok` while the log can go on: the run loop asks after every tick.
    ///
    /// # Errors
    /// [`RecorderError::Budget`] once the budget is reached; [`RecorderError::Mcap`] if a
    /// chunk could not be written or synced.
    pub fn check(&self) -> Result<(), RecorderError> {
        if let Some(message) = self.failure.clone().or_else(|| self.sync.failure()) {
            return Err(RecorderError::Mcap {
                path: self.path.clone(),
                message,
            });
        }
        if self.bytes_written() >= self.max_bytes {
            return Err(RecorderError::Budget {
                path: self.path.clone(),
                limit: self.max_bytes,
                time: self.last_time as f64 * 1e-9,
            });
        }
        Ok(())
    }

    /// Closes the open chunk and writes it through to the file once it spans
    /// [`FLUSH_INTERVAL`] of log time (`t`, ns) or of wall time, then asks for a sync to the
    /// disk (in the background; a faster-than-real-time simulation gets fewer syncs than
    /// flushes, as a pending request covers the later flushes).
    fn flush_if_due(&mut self, t: u64) {
        let (log_at, wall_at) = self.flushed_at;
        let interval = FLUSH_INTERVAL.as_nanos() as u64;
        if t.saturating_sub(log_at) < interval && wall_at.elapsed() < FLUSH_INTERVAL {
            return;
        }
        self.flushed_at = (t, Instant::now());
        let Some(writer) = &self.writer else { return };
        match writer.flush() {
            Ok(()) => self.sync.request(),
            Err(e) => {
                self.failure.get_or_insert(e.to_string());
            }
        }
    }

    /// Samples `terrain` over the rectangle `[min, max]` (world x, y in m) every `cell` m
    /// and logs it once as the `/terrain` grid.
    pub fn record_terrain(
        &mut self,
        terrain: &dyn Terrain,
        min: [f64; 2],
        max: [f64; 2],
        cell: f64,
    ) {
        let grid = terrain_grid::elevation_grid(terrain, min, max, cell, nanos(0.0));
        self.terrain.log_with_time(&grid, nanos(0.0));
        // Kept for live clients that subscribe later (the first grid of a run).
        let _ = self.grid.set(grid);
        self.messages += 1;
    }

    /// Serves the log's channels live on `addr` (Foxglove WebSocket protocol,
    /// [`live`]); clients publishing `geometry_msgs/Twist` on [`live::TELEOP_TOPIC`] feed
    /// `teleop` if given. The server stops when the recorder is finished or dropped.
    ///
    /// # Errors
    /// [`RecorderError::Live`] if the server cannot listen there.
    #[cfg(feature = "live")]
    pub fn serve(
        &mut self,
        addr: std::net::SocketAddr,
        teleop: Option<crate::runtime::teleop::TeleopSender>,
    ) -> Result<std::net::SocketAddr, RecorderError> {
        let server = live::LiveServer::start(
            &self._context,
            addr,
            Arc::clone(&self.description),
            Arc::clone(&self.terrain),
            Arc::clone(&self.grid),
            teleop,
        )?;
        let addr = server.addr();
        self.live = Some(server);
        Ok(addr)
    }

    /// The address of the live server, if [`Recorder::serve`] started one.
    #[cfg(feature = "live")]
    pub fn live_addr(&self) -> Option<std::net::SocketAddr> {
        self.live.as_ref().map(live::LiveServer::addr)
    }

    /// Sets the obstacles drawn in every `/markers` update (world frame).
    pub fn set_obstacles(&mut self, obstacles: Vec<ObstacleMarker>) {
        self.obstacles = obstacles;
    }

    /// Logs a text event on `/log` at run time `time` (s).
    pub fn event(&mut self, time: f64, level: foxglove::messages::log::Level, message: &str) {
        let t = nanos(time).max(self.last_time);
        let msg = Log {
            timestamp: Some(frames::stamp(t)),
            level: level as i32,
            message: message.to_owned(),
            name: "hexapod".to_owned(),
            file: String::new(),
            line: 0,
        };
        self.log.log_with_time(&msg, t);
        self.messages += 1;
    }

    /// Logs one control tick on `/tf`, `/joint_states`, `/markers` and `/legs`. Times are made
    /// monotonic (a snapshot older than the previous one is stamped with the previous time).
    pub fn record(&mut self, s: &Snapshot) {
        let t = nanos(s.time).max(self.last_time);
        self.last_time = t;
        let stamp = frames::stamp(t);
        let q = PerLeg::<JointAngles>::from_array(s.posed.as_ref().unwrap_or(&s.measured));
        self.tf
            .log_with_time(&frames::transforms(&self.model, &s.body, &q, stamp), t);
        let mut joints = Vec::with_capacity(36);
        for (k, name) in self.joint_names.iter().enumerate() {
            joints.push(JointState {
                name: name.clone(),
                position: Some(s.measured[k]),
                velocity: Some(s.velocity[k]),
                acceleration: None,
                effort: Some(s.sensed_torque[k]),
            });
        }
        for (k, name) in self.joint_names.iter().enumerate() {
            joints.push(JointState {
                name: format!("{name}/command"),
                position: Some(s.commanded[k]),
                velocity: None,
                acceleration: None,
                effort: s.model_torque.map(|m| m[k]),
            });
        }
        self.joint_states.log_with_time(
            &JointStates {
                timestamp: Some(stamp),
                joints,
            },
            t,
        );
        let feet = scene::world_feet(&self.model, &s.body, &q);
        self.markers
            .log_with_time(&scene::update(&feet, &s.contact, &self.obstacles, stamp), t);
        let legs = LegStates {
            legs: LegId::ALL
                .iter()
                .map(|l| LegState {
                    name: l.name().to_owned(),
                    phase: s.phase[l.index()],
                    swing: s.swing[l.index()],
                    lowering: s.lowering[l.index()],
                    contact: s.contact[l.index()],
                    touching: s.touching[l.index()],
                })
                .collect(),
        };
        self.legs.log_with_time(&legs, t);
        self.messages += 4;
        #[cfg(feature = "live")]
        if let Some(live) = &self.live {
            live.time(t);
        }
        self.flush_if_due(t);
    }

    /// Writes the summary and footer and closes the file.
    ///
    /// # Errors
    /// [`RecorderError::Mcap`] if the final writes fail.
    pub fn finish(mut self) -> Result<PathBuf, RecorderError> {
        self.close()?;
        Ok(self.path.clone())
    }

    fn close(&mut self) -> Result<(), RecorderError> {
        #[cfg(feature = "live")]
        drop(self.live.take());
        match self.writer.take() {
            Some(w) => w.close().map(|_| ()).map_err(|e| RecorderError::Mcap {
                path: self.path.clone(),
                message: e.to_string(),
            }),
            None => Ok(()),
        }
    }
}

impl Drop for Recorder {
    fn drop(&mut self) {
        if let Err(e) = self.close() {
            eprintln!("hexapod: {e}");
        }
    }
}

fn channel<T: foxglove::Encode>(ctx: &Arc<Context>, topic: &str) -> Channel<T> {
    ChannelBuilder::new(topic).context(ctx).build::<T>()
}
