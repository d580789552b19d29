//! `--live`, `--live-addr` and `--teleop` of `hexapod sim` and `hexapod run`: the live server
//! on the run's recorder and the teleop source feeding the run ([`crate::recorder::live`],
//! [`crate::runtime::teleop`]).

use super::CliError;
use crate::recorder::Recorder;
use crate::recorder::live::{DEFAULT_LIVE_ADDR, parse_live_addr};
use crate::runtime::teleop::Teleop;
use clap::{Args, ValueEnum};
use hexapod_core::{Command, CommandLimits};
use std::io::IsTerminal;
use std::net::SocketAddr;

/// Where teleop commands come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum TeleopSource {
    /// Foxglove's Teleop panel (client publishing of `geometry_msgs/Twist` on `/cmd_vel`).
    Foxglove,
    /// The terminal's keys (arrows / WASD / QE, space stops).
    Keyboard,
    /// A gamepad (cargo feature `gamepad`).
    Gamepad,
}

/// The live-view flags.
#[derive(Debug, Clone, Args)]
pub struct LiveArgs {
    /// Serve the run live over the Foxglove WebSocket protocol (the log's channels, the robot
    /// description), paced at real time; open it in Foxglove with "Open connection".
    #[arg(long)]
    pub live: bool,
    /// Address of the live server, IP:PORT (port 0: any free one). Loopback by default;
    /// another address exposes the run (and with --teleop foxglove, the robot) to that network.
    #[arg(long, value_name = "IP:PORT", default_value = DEFAULT_LIVE_ADDR, requires = "live")]
    pub live_addr: String,
    /// Drive the robot live from `foxglove` (its Teleop panel), `keyboard` or `gamepad`:
    /// replaces the command schedule; no command for 0.5 s stops the robot.
    #[arg(long, value_name = "SOURCE", requires = "live")]
    pub teleop: Option<TeleopSource>,
}

impl Default for LiveArgs {
    fn default() -> Self {
        LiveArgs {
            live: false,
            live_addr: DEFAULT_LIVE_ADDR.to_owned(),
            teleop: None,
        }
    }
}

impl LiveArgs {
    /// The server address, checked.
    ///
    /// # Errors
    /// A `--live-addr` that is not IP:PORT.
    pub fn addr(&self) -> Result<SocketAddr, CliError> {
        parse_live_addr(&self.live_addr).map_err(CliError::invalid)
    }

    /// Checks what can be checked before a run starts (before a robot stands up): the
    /// address, and that the teleop source can exist here.
    ///
    /// # Errors
    /// A bad address; `keyboard` without a terminal on stdin; `gamepad` or `--live` in a
    /// binary built without its feature.
    pub fn check(&self) -> Result<(), CliError> {
        if !self.live {
            return Ok(());
        }
        if !cfg!(feature = "live") {
            return Err(no_live());
        }
        self.addr()?;
        match self.teleop {
            Some(TeleopSource::Keyboard) if !std::io::stdin().is_terminal() => {
                Err(CliError::invalid(
                    "--teleop keyboard needs a terminal on stdin (use --teleop foxglove or gamepad)",
                ))
            }
            Some(TeleopSource::Gamepad) if !cfg!(feature = "gamepad") => Err(CliError::invalid(
                "--teleop gamepad: this hexapod was built without the `gamepad` feature \
                 (cargo build --features gamepad; needs libudev on Linux)",
            )),
            _ => Ok(()),
        }
    }
}

fn no_live() -> CliError {
    CliError::invalid(
        "--live: this hexapod was built without the `live` feature (cargo build --features live)",
    )
}

/// A live server and teleop source while they run.
pub struct LiveSession {
    /// The address the server listens on.
    pub addr: SocketAddr,
    #[cfg(feature = "live")]
    _keyboard: Option<super::keyboard::RawMode>,
}

/// Starts the live server of `args` on `recorder` and, with `--teleop`, its source; the
/// returned [`Teleop`] goes to the run ([`crate::runtime::Run::set_teleop`]), clamping by
/// `limits` for `walk`'s gait.
///
/// # Errors
/// A bad address, a server that cannot listen, a teleop source that cannot start, or a
/// binary built without the `live` feature.
#[cfg(feature = "live")]
pub fn start(
    args: &LiveArgs,
    recorder: &mut Recorder,
    limits: CommandLimits,
    walk: &Command,
) -> Result<(LiveSession, Option<Teleop>), CliError> {
    let addr = args.addr()?;
    let (teleop, tx) = match args.teleop {
        Some(_) => {
            let (t, tx) = Teleop::new(limits, walk);
            (Some(t), Some(tx))
        }
        None => (None, None),
    };
    let foxglove = tx
        .clone()
        .filter(|_| args.teleop == Some(TeleopSource::Foxglove));
    let addr = recorder
        .serve(addr, foxglove)
        .map_err(|e| CliError::new("live", e.to_string()))?;
    if !addr.ip().is_loopback() {
        eprintln!(
            "hexapod: warning: the live server listens on {addr}, not loopback: anyone who \
             reaches it can watch{}",
            if args.teleop == Some(TeleopSource::Foxglove) {
                " and drive the robot"
            } else {
                ""
            }
        );
    }
    let mut keyboard = None;
    match (args.teleop, tx) {
        (Some(TeleopSource::Keyboard), Some(tx)) => {
            keyboard = Some(super::keyboard::start(tx, limits)?);
        }
        (Some(TeleopSource::Gamepad), Some(tx)) => gamepad(tx, limits)?,
        _ => {}
    }
    Ok((
        LiveSession {
            addr,
            _keyboard: keyboard,
        },
        teleop,
    ))
}

#[cfg(all(feature = "live", feature = "gamepad"))]
fn gamepad(
    tx: crate::runtime::teleop::TeleopSender,
    limits: CommandLimits,
) -> Result<(), CliError> {
    super::gamepad::start(tx, limits)
}

#[cfg(all(feature = "live", not(feature = "gamepad")))]
fn gamepad(_: crate::runtime::teleop::TeleopSender, _: CommandLimits) -> Result<(), CliError> {
    LiveArgs {
        live: true,
        teleop: Some(TeleopSource::Gamepad),
        ..LiveArgs::default()
    }
    .check()
}

/// Without the `live` feature there is no server: an error naming the feature.
///
/// # Errors
/// Always.
#[cfg(not(feature = "live"))]
pub fn start(
    _: &LiveArgs,
    _: &mut Recorder,
    _: CommandLimits,
    _: &Command,
) -> Result<(LiveSession, Option<Teleop>), CliError> {
    Err(no_live())
}

/// Tells the user where to connect (stderr).
pub fn announce(addr: SocketAddr) {
    eprintln!(
        "live view: ws://{addr} (Foxglove: Open connection > Foxglove WebSocket; layout \
         docs/foxglove/hexapod_layout.json)"
    );
}
