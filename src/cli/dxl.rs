//! `hexapod dxl scan|ping|read|write|torque|set-id|monitor|emulate|timing`: the Dynamixel AX-12A bus
//! from the command line (hexapod-dxl, which cites its sources). Output is JSON.

use super::CliError;
use clap::{Args, Subcommand, ValueEnum};
use hexapod_core::Platform;
use hexapod_dxl::bus::{Bus, BusError, BusOptions};
use hexapod_dxl::config::{ConfigError, PHANTOMX_IDS, RobotConfig, joint_name};
use hexapod_dxl::emulator::{EmulatedServo, Emulator, EmulatorHandle, EmulatorOptions};
use hexapod_dxl::platform::{DxlPlatform, PlatformError};
use hexapod_dxl::protocol1::{BROADCAST_ID, ErrorBits, MAX_ID};
use hexapod_dxl::{ax12, calibration::CalibrationError};
use serde_json::{Value, json};
use std::io::Write;
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// Dynamixel bus subcommands.
#[derive(Debug, Subcommand)]
pub enum DxlCommand {
    /// Find servos by pinging IDs one at a time (PING + READ of the model number).
    Scan(ScanArgs),
    /// PING one servo and read its model number.
    Ping(IdArgs),
    /// Read a register (by name) or a raw address range.
    Read(ReadArgs),
    /// Write a register (by name), checked against its write range.
    Write(WriteArgs),
    /// Switch torque on or off (one servo, or all by broadcast).
    Torque(TorqueArgs),
    /// Change a servo's ID (refuses if the new ID already answers).
    SetId(SetIdArgs),
    /// Print joint feedback (model angles, rad) from a robot config, one JSON line per tick.
    Monitor(MonitorArgs),
    /// Start an AX-12A emulator on a pseudo-terminal and print its port path.
    Emulate(EmulateArgs),
    /// The bytes and modelled bus time of one PhantomX control tick (no bus needed).
    Timing(super::dxl_timing::TimingArgs),
}

/// Port options shared by the bus subcommands.
#[derive(Debug, Args)]
pub struct PortArgs {
    /// Serial port (e.g. /dev/ttyUSB0, or the path printed by `hexapod dxl emulate`).
    #[arg(long)]
    pub port: String,
    /// Line rate (bps).
    #[arg(long, default_value_t = 1_000_000)]
    pub baud: u32,
    /// Margin added to every reply timeout (ms); raise it for USB adapters with a 16 ms
    /// latency timer.
    #[arg(long, default_value_t = 10.0)]
    pub margin_ms: f64,
    /// Retries of a failed transaction.
    #[arg(long, default_value_t = 2)]
    pub retries: u8,
}

/// `dxl scan` arguments.
#[derive(Debug, Args)]
pub struct ScanArgs {
    /// Port options.
    #[command(flatten)]
    pub port: PortArgs,
    /// First ID to try.
    #[arg(long, default_value_t = 0)]
    pub first: u8,
    /// Last ID to try (at most 253).
    #[arg(long, default_value_t = 253)]
    pub last: u8,
    /// Try every standard AX-12A rate (1 M, 500 k, 400 k, 250 k, 200 k, 117 647, 57 600,
    /// 19 200, 9 600 bps) instead of --baud: finds servos whose baud was changed. Use
    /// --retries 0 to make it quick.
    #[arg(long)]
    pub sweep: bool,
}

/// Arguments naming one servo.
#[derive(Debug, Args)]
pub struct IdArgs {
    /// Port options.
    #[command(flatten)]
    pub port: PortArgs,
    /// Servo ID (0..=253).
    #[arg(long)]
    pub id: u8,
}

/// `dxl read` arguments.
#[derive(Debug, Args)]
pub struct ReadArgs {
    /// Port and servo.
    #[command(flatten)]
    pub servo: IdArgs,
    /// Register name (e.g. present_position); see the AX-12A control table.
    #[arg(long, conflicts_with = "address")]
    pub register: Option<String>,
    /// Raw start address (with --length).
    #[arg(long, requires = "length")]
    pub address: Option<u8>,
    /// Raw byte count.
    #[arg(long)]
    pub length: Option<u8>,
}

/// `dxl write` arguments.
#[derive(Debug, Args)]
pub struct WriteArgs {
    /// Port and servo (0..=253, or 254 for broadcast).
    #[command(flatten)]
    pub servo: IdArgs,
    /// Register name (e.g. goal_position).
    #[arg(long)]
    pub register: String,
    /// Raw value.
    #[arg(long)]
    pub value: u16,
}

/// On or off.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum OnOff {
    /// Torque on.
    On,
    /// Torque off.
    Off,
}

/// `dxl torque` arguments.
#[derive(Debug, Args)]
pub struct TorqueArgs {
    /// Port options.
    #[command(flatten)]
    pub port: PortArgs,
    /// Servo ID; omitted: all servos (broadcast, no reply).
    #[arg(long)]
    pub id: Option<u8>,
    /// on or off.
    pub state: OnOff,
}

/// `dxl set-id` arguments.
#[derive(Debug, Args)]
pub struct SetIdArgs {
    /// Port and current ID.
    #[command(flatten)]
    pub servo: IdArgs,
    /// New ID (0..=253).
    #[arg(long)]
    pub new: u8,
}

/// `dxl monitor` arguments.
#[derive(Debug, Args)]
pub struct MonitorArgs {
    /// Robot config (TOML).
    #[arg(long)]
    pub config: PathBuf,
    /// Override the config's port.
    #[arg(long)]
    pub port: Option<String>,
    /// Readings per second.
    #[arg(long, default_value_t = 10.0)]
    pub rate: f64,
    /// Stop after this many readings (default: run until interrupted).
    #[arg(long)]
    pub count: Option<u64>,
}

/// `dxl emulate` arguments.
#[derive(Debug, Args)]
pub struct EmulateArgs {
    /// Modelled line rate (bps); the servos are set to it.
    #[arg(long, default_value_t = 1_000_000)]
    pub baud: u32,
    /// Servo IDs, comma-separated (default: the 18 stock PhantomX IDs).
    #[arg(long, value_delimiter = ',')]
    pub ids: Option<Vec<u8>>,
    /// Return Delay Time of every servo (raw, 2 µs per unit; factory 250).
    #[arg(long, default_value_t = 250)]
    pub return_delay: u8,
    /// Stop after this many seconds (default: run until interrupted).
    #[arg(long)]
    pub seconds: Option<f64>,
    /// Move the servos by the simulated world of this scenario (file, or the name of a
    /// shipped one) instead of a first-order lag; the run ends when the client switches
    /// every servo off (or on a signal) and writes metrics.json and an MCAP log.
    #[arg(long, value_name = "NAME|FILE", conflicts_with = "ids")]
    pub scenario: Option<String>,
    /// With --scenario: the seed, overriding the scenario's.
    #[arg(long, requires = "scenario")]
    pub seed: Option<u64>,
    /// With --scenario: directory for metrics.json and the MCAP log; default `out/<name>-bus`.
    #[arg(long, value_name = "DIR", requires = "scenario")]
    pub out: Option<PathBuf>,
    /// With --scenario: advance the world by one control period per goal SYNC_WRITE instead
    /// of by the wall clock (deterministic; replies at once).
    #[arg(long, requires = "scenario")]
    pub lock_step: bool,
    /// With --lock-step: the control period (s); default 1 / the scenario's control rate.
    #[arg(long, value_name = "SECONDS", requires = "lock_step")]
    pub period: Option<f64>,
    /// With --scenario: the robot config whose servo IDs, directions and offsets the bus
    /// answers with (default: the stock, uncalibrated PhantomX).
    #[arg(long, value_name = "FILE", requires = "scenario")]
    pub config: Option<PathBuf>,
}

/// A bus error as a CLI error naming the servo.
pub fn bus_error(e: &BusError) -> CliError {
    let mut details = json!({ "servo": e.id() });
    if let BusError::Status {
        refusals, alarms, ..
    } = e
    {
        details["refusals"] = json!(names(*refusals));
        details["alarms"] = json!(names(*alarms));
    }
    CliError::new(e.kind(), e.to_string()).with_details(details)
}

/// A configuration error as a CLI error (with the field path when known).
pub fn config_error(e: &ConfigError) -> CliError {
    let err = CliError::new("config", e.to_string());
    match e {
        ConfigError::Invalid { field, .. } => err.with_details(json!({ "field": field })),
        _ => err,
    }
}

/// A platform error as a CLI error.
pub fn platform_error(e: &PlatformError) -> CliError {
    match e {
        PlatformError::Bus(b) => bus_error(b),
        PlatformError::MissingServos { joints } => {
            CliError::new("missing_servos", e.to_string()).with_details(json!({ "joints": joints }))
        }
        _ => CliError::invalid(e.to_string()),
    }
}

/// A calibration error as a CLI error.
pub fn calibration_error(e: &CalibrationError) -> CliError {
    match e {
        CalibrationError::Bus(b) => bus_error(b),
        _ => CliError::new("calibration", e.to_string()),
    }
}

fn names(bits: ErrorBits) -> Vec<&'static str> {
    bits.names().collect()
}

fn options(p: &PortArgs) -> Result<BusOptions, CliError> {
    if !(p.margin_ms.is_finite() && (0.0..=1000.0).contains(&p.margin_ms)) {
        return Err(CliError::invalid(format!(
            "--margin-ms {} must be within [0, 1000]",
            p.margin_ms
        )));
    }
    Ok(BusOptions {
        baud: p.baud,
        margin: Duration::from_secs_f64(p.margin_ms * 1e-3),
        retries: p.retries,
        ..BusOptions::default()
    })
}

/// Opens the bus described by `p`.
///
/// # Errors
/// Invalid options or an unopenable port.
pub fn open_bus(p: &PortArgs) -> Result<Bus, CliError> {
    Bus::open(&p.port, options(p)?).map_err(|e| bus_error(&e))
}

fn check_id(id: u8, what: &str) -> Result<(), CliError> {
    if id > MAX_ID {
        return Err(CliError::invalid(format!(
            "{what} {id} is not a servo ID (0..=253)"
        )));
    }
    Ok(())
}

fn register(name: &str) -> Result<&'static ax12::Register, CliError> {
    ax12::register_by_name(name).ok_or_else(|| {
        let all: Vec<&str> = ax12::CONTROL_TABLE.iter().map(|r| r.name).collect();
        CliError::invalid(format!(
            "unknown register `{name}`; known: {}",
            all.join(", ")
        ))
    })
}

/// The SI reading of a register value, where the register has a unit.
fn si(reg: &ax12::Register, raw: u16) -> Value {
    use ax12::*;
    let r = reg.address;
    if r == PRESENT_POSITION.address || r == GOAL_POSITION.address {
        json!({"value": ticks_to_rad(raw), "unit": "rad"})
    } else if r == PRESENT_SPEED.address {
        json!({"value": present_speed_to_rad_s(raw), "unit": "rad/s"})
    } else if r == MOVING_SPEED.address {
        json!({"value": moving_speed_limit(raw), "unit": "rad/s"})
    } else if r == PRESENT_LOAD.address {
        json!({"value": load_to_torque(raw), "unit": "N·m"})
    } else if r == PRESENT_VOLTAGE.address {
        json!({"value": voltage(raw as u8), "unit": "V"})
    } else if r == RETURN_DELAY_TIME.address {
        json!({"value": return_delay(raw as u8), "unit": "s"})
    } else if r == BAUD_RATE.address {
        json!({"value": baud_of_register(raw as u8), "unit": "bps"})
    } else {
        Value::Null
    }
}

/// Runs a dxl subcommand, printing to stdout.
///
/// # Errors
/// Invalid arguments or a bus failure naming the servo.
pub fn run(cmd: DxlCommand) -> Result<(), CliError> {
    run_to(cmd, &mut std::io::stdout().lock())
}

/// Runs a dxl subcommand, printing to `out`.
///
/// # Errors
/// Invalid arguments or a bus failure naming the servo.
pub fn run_to(cmd: DxlCommand, out: &mut dyn Write) -> Result<(), CliError> {
    match cmd {
        DxlCommand::Scan(a) => {
            check_id(a.last, "--last")?;
            if a.first > a.last {
                return Err(CliError::invalid(format!(
                    "--first {} is above --last {}",
                    a.first, a.last
                )));
            }
            let mut bus = open_bus(&a.port)?;
            let bauds: Vec<u32> = if a.sweep {
                ax12::STANDARD_BAUDS.iter().map(|&(_, bps)| bps).collect()
            } else {
                vec![a.port.baud]
            };
            let found = bus
                .sweep(&bauds, a.first..=a.last)
                .map_err(|e| bus_error(&e))?;
            let servos: Vec<Value> = found
                .iter()
                .map(|f| json!({"id": f.id, "model": f.model, "baud": f.baud}))
                .collect();
            writeln!(out, "{}", json!({ "servos": servos }))?;
        }
        DxlCommand::Ping(a) => {
            check_id(a.id, "--id")?;
            let mut bus = open_bus(&a.port)?;
            let alarms = bus.ping(a.id).map_err(|e| bus_error(&e))?;
            let model = bus
                .read_u16(a.id, ax12::MODEL_NUMBER.address)
                .map_err(|e| bus_error(&e))?;
            writeln!(
                out,
                "{}",
                json!({"id": a.id, "model": model, "alarms": names(alarms)})
            )?;
        }
        DxlCommand::Read(a) => {
            check_id(a.servo.id, "--id")?;
            let mut bus = open_bus(&a.servo.port)?;
            let id = a.servo.id;
            let v = match (a.register, a.address, a.length) {
                (Some(name), _, _) => {
                    let reg = register(&name)?;
                    let raw = bus.read_register(id, reg).map_err(|e| bus_error(&e))?;
                    json!({"id": id, "register": reg.name, "address": reg.address,
                           "value": raw, "si": si(reg, raw)})
                }
                (None, Some(address), Some(length)) => {
                    let mut b = vec![0u8; usize::from(length)];
                    bus.read(id, address, &mut b).map_err(|e| bus_error(&e))?;
                    json!({"id": id, "address": address, "bytes": b})
                }
                _ => {
                    return Err(CliError::invalid(
                        "give --register NAME, or --address A --length N",
                    ));
                }
            };
            writeln!(out, "{v}")?;
        }
        DxlCommand::Write(a) => {
            let id = a.servo.id;
            if id != BROADCAST_ID {
                check_id(id, "--id")?;
            }
            let reg = register(&a.register)?;
            let mut bus = open_bus(&a.servo.port)?;
            let alarms = bus
                .write_register(id, reg, a.value)
                .map_err(|e| bus_error(&e))?;
            writeln!(
                out,
                "{}",
                json!({"id": id, "register": reg.name, "value": a.value, "alarms": names(alarms)})
            )?;
        }
        DxlCommand::Torque(a) => {
            let id = a.id.unwrap_or(BROADCAST_ID);
            if id != BROADCAST_ID {
                check_id(id, "--id")?;
            }
            let mut bus = open_bus(&a.port)?;
            let on = a.state == OnOff::On;
            bus.write_register(id, &ax12::TORQUE_ENABLE, u16::from(on))
                .map_err(|e| bus_error(&e))?;
            let target = if id == BROADCAST_ID {
                json!("all")
            } else {
                json!(id)
            };
            writeln!(out, "{}", json!({"id": target, "torque": on}))?;
        }
        DxlCommand::SetId(a) => {
            let (old, new) = (a.servo.id, a.new);
            check_id(old, "--id")?;
            check_id(new, "--new")?;
            let mut bus = open_bus(&a.servo.port)?;
            bus.ping(old).map_err(|e| bus_error(&e))?;
            match bus.ping(new) {
                Err(e) if e.is_communication() => {}
                Ok(_) => {
                    return Err(CliError::new(
                        "id_in_use",
                        format!("id {new} already answers; refusing to create a duplicate"),
                    )
                    .with_details(json!({"servo": new})));
                }
                Err(e) => return Err(bus_error(&e)),
            }
            bus.write_register(old, &ax12::ID, u16::from(new))
                .map_err(|e| bus_error(&e))?;
            let model = bus.model_number(new).map_err(|e| bus_error(&e))?;
            writeln!(out, "{}", json!({"old": old, "new": new, "model": model}))?;
        }
        DxlCommand::Monitor(a) => monitor(a, out)?,
        DxlCommand::Emulate(a) => emulate(a, out)?,
        DxlCommand::Timing(a) => super::dxl_timing::run(&a, out)?,
    }
    Ok(())
}

fn monitor(a: MonitorArgs, out: &mut dyn Write) -> Result<(), CliError> {
    if !(a.rate.is_finite() && a.rate > 0.0) {
        return Err(CliError::invalid(format!("--rate {} must be > 0", a.rate)));
    }
    let mut config = RobotConfig::from_file(&a.config).map_err(|e| config_error(&e))?;
    if let Some(p) = a.port {
        config.port = p;
    }
    let mut platform = DxlPlatform::open(config).map_err(|e| platform_error(&e))?;
    let mut n = 0u64;
    let interrupt = super::interrupt::install();
    while a.count.is_none_or(|c| n < c) && interrupt.raised().is_none() {
        let fb = platform.read().map_err(|e| platform_error(&e))?;
        let lost: Vec<String> = (0..18).filter(|&k| !fb.valid[k]).map(joint_name).collect();
        let alarms: Vec<Value> = platform
            .alarms()
            .iter()
            .enumerate()
            .filter(|(_, b)| !b.is_empty())
            .map(|(k, b)| json!({"joint": joint_name(k), "alarms": names(*b)}))
            .collect();
        writeln!(
            out,
            "{}",
            json!({"time": fb.time, "position": fb.position.to_vec(),
                   "velocity": fb.velocity.to_vec(), "load": fb.load.to_vec(),
                   "lost": lost, "alarms": alarms})
        )?;
        out.flush()?;
        n += 1;
        if a.count.is_none_or(|c| n < c) {
            platform
                .advance(1.0 / a.rate)
                .map_err(|e| platform_error(&e))?;
        }
    }
    interrupt.check()
}

fn emulate(a: EmulateArgs, out: &mut dyn Write) -> Result<(), CliError> {
    if a.scenario.is_some() {
        return super::physics_bus::emulate(a, out);
    }
    let reg =
        ax12::register_of_baud(a.baud).map_err(|e| CliError::invalid(format!("--baud: {e}")))?;
    let ids = a.ids.unwrap_or_else(|| PHANTOMX_IDS.to_vec());
    for (k, id) in ids.iter().enumerate() {
        check_id(*id, "--ids")?;
        if ids[..k].contains(id) {
            return Err(CliError::invalid(format!("--ids lists {id} twice")));
        }
    }
    if let Some(s) = a.seconds
        && !(s.is_finite() && s > 0.0)
    {
        return Err(CliError::invalid(format!("--seconds {s} must be > 0")));
    }
    let servos = ids
        .iter()
        .map(|&id| {
            let mut s = EmulatedServo::new(id, ax12::CENTRE_TICKS);
            s.configure(ax12::BAUD_RATE, u16::from(reg));
            s.configure(ax12::RETURN_DELAY_TIME, u16::from(a.return_delay));
            s
        })
        .collect();
    let options = EmulatorOptions {
        baud: a.baud,
        ..EmulatorOptions::default()
    };
    let handle = EmulatorHandle::spawn(Emulator::new(servos, options))?;
    writeln!(
        out,
        "{}",
        json!({"port": handle.port_name(), "baud": a.baud, "ids": ids})
    )?;
    out.flush()?;
    let start = Instant::now();
    let interrupt = super::interrupt::install();
    while a.seconds.is_none_or(|s| start.elapsed().as_secs_f64() < s)
        && interrupt.raised().is_none()
    {
        std::thread::sleep(Duration::from_millis(20));
    }
    let st = handle.stats();
    writeln!(
        out,
        "{}",
        json!({"instructions": st.instructions, "rx_bytes": st.rx_bytes,
               "tx_bytes": st.tx_bytes, "wire_time": st.wire_time.as_secs_f64()})
    )?;
    interrupt.check()
}

/// Serialises the CLI tests that use pty pairs (not thread-safe: serialport's own tests serialise them).
#[cfg(test)]
pub(crate) fn pty_test_lock() -> std::sync::MutexGuard<'static, ()> {
    static PTY: std::sync::Mutex<()> = std::sync::Mutex::new(());
    PTY.lock().unwrap_or_else(|p| p.into_inner())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn port_args(port: &str) -> PortArgs {
        PortArgs {
            port: port.to_owned(),
            baud: 1_000_000,
            // Wide: a reply that comes is taken at once; a loaded machine can delay one.
            margin_ms: 500.0,
            retries: 1,
        }
    }

    fn run_json(cmd: DxlCommand) -> Result<Vec<Value>, CliError> {
        let mut out = Vec::new();
        run_to(cmd, &mut out)?;
        Ok(String::from_utf8(out)
            .unwrap()
            .lines()
            .map(|l| serde_json::from_str(l).unwrap())
            .collect())
    }

    // One test drives every bus subcommand against one emulator: pty pairs are not
    // thread-safe, so the CLI tests share a single test function.
    #[test]
    fn bus_subcommands_against_the_emulator() {
        let _g = pty_test_lock();
        let servos = vec![EmulatedServo::new(3, 512), EmulatedServo::new(8, 512)];
        let h = EmulatorHandle::spawn(Emulator::new(servos, EmulatorOptions::default())).unwrap();
        let p = h.port_name().to_owned();
        let v = run_json(DxlCommand::Scan(ScanArgs {
            port: port_args(&p),
            first: 0,
            last: 10,
            sweep: false,
        }))
        .unwrap();
        assert_eq!(
            v[0],
            json!({"servos": [{"id": 3, "model": 12, "baud": 1_000_000},
                              {"id": 8, "model": 12, "baud": 1_000_000}]})
        );
        let id = |id| IdArgs {
            port: port_args(&p),
            id,
        };
        let v = run_json(DxlCommand::Write(WriteArgs {
            servo: id(3),
            register: "goal_position".into(),
            value: 612,
        }))
        .unwrap();
        assert_eq!(v[0]["value"], 612);
        let v = run_json(DxlCommand::Read(ReadArgs {
            servo: id(3),
            register: Some("goal_position".into()),
            address: None,
            length: None,
        }))
        .unwrap();
        assert_eq!(v[0]["value"], 612);
        let rad = v[0]["si"]["value"].as_f64().unwrap();
        assert!((rad - 100.0 * ax12::RAD_PER_TICK).abs() < 1e-12);
        let e = run_json(DxlCommand::Ping(id(5))).unwrap_err();
        assert_eq!((e.kind, e.details["servo"].clone()), ("timeout", json!(5)));
        let e = run_json(DxlCommand::Write(WriteArgs {
            servo: id(3),
            register: "goal_positon".into(),
            value: 1,
        }))
        .unwrap_err();
        assert!(e.message.contains("goal_positon"), "{}", e.message);
        // set-id refuses a duplicate, then moves 8 -> 9.
        let e = run_json(DxlCommand::SetId(SetIdArgs {
            servo: id(8),
            new: 3,
        }))
        .unwrap_err();
        assert_eq!(e.kind, "id_in_use");
        let v = run_json(DxlCommand::SetId(SetIdArgs {
            servo: id(8),
            new: 9,
        }))
        .unwrap();
        assert_eq!(v[0], json!({"old": 8, "new": 9, "model": 12}));
        run_json(DxlCommand::Torque(TorqueArgs {
            port: port_args(&p),
            id: None,
            state: OnOff::Off,
        }))
        .unwrap();
        // A broadcast is not answered; the emulator executes packets in order, so once a
        // later PING is answered the broadcast was executed.
        run_json(DxlCommand::Ping(id(3))).unwrap();
        assert!(h.lock().servos().iter().all(|s| !s.torque_on()));
        drop(h);

        // monitor: the stock robot through a config file.
        let h = EmulatorHandle::spawn(Emulator::phantomx(EmulatorOptions::default())).unwrap();
        let dir = std::env::temp_dir().join(format!("hexapod-dxl-cli-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let cfg = dir.join("robot.toml");
        std::fs::write(
            &cfg,
            format!(
                "port = \"{}\"\n[bus]\ntimeout_margin_ms = 500.0\n",
                h.port_name()
            ),
        )
        .unwrap();
        h.lock().remove_servo(16);
        let v = run_json(DxlCommand::Monitor(MonitorArgs {
            config: cfg.clone(),
            port: None,
            rate: 50.0,
            count: Some(2),
        }))
        .unwrap();
        assert_eq!(v.len(), 2);
        assert_eq!(v[1]["lost"], json!(["rm.femur"]));
        assert_eq!(v[1]["position"].as_array().unwrap().len(), 18);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_sweep_finds_servos_left_at_other_bauds() {
        let _g = pty_test_lock();
        // Servos as a broadcast baud write may leave them: 1 Mbps, 57 600, 117 647, and one
        // at a non-standard rate (register 2: 666 667 bps) that no sweep rate reaches.
        let servos = [(3, 1), (8, 34), (11, 16), (12, 2)]
            .map(|(id, reg)| {
                let mut s = EmulatedServo::new(id, 512);
                s.configure(ax12::BAUD_RATE, reg);
                s
            })
            .to_vec();
        let h = EmulatorHandle::spawn(Emulator::new(servos, EmulatorOptions::default())).unwrap();
        let scan = |sweep| {
            run_json(DxlCommand::Scan(ScanArgs {
                // Every absent (ID, baud) costs two margins: 100 ms keeps the sweep short, and
                // a present servo must miss both attempts to be lost.
                port: PortArgs {
                    margin_ms: 100.0,
                    retries: 1,
                    ..port_args(h.port_name())
                },
                first: 3,
                last: 12,
                sweep,
            }))
            .unwrap()
        };
        assert_eq!(
            scan(false)[0],
            json!({"servos": [{"id": 3, "model": 12, "baud": 1_000_000}]})
        );
        assert_eq!(
            scan(true)[0],
            json!({"servos": [{"id": 3, "model": 12, "baud": 1_000_000},
                              {"id": 11, "model": 12, "baud": 117_647},
                              {"id": 8, "model": 12, "baud": 57_600}]})
        );
    }

    #[test]
    fn arguments_are_checked_before_the_port_is_opened() {
        let e = run_json(DxlCommand::Scan(ScanArgs {
            port: port_args("/nonexistent"),
            first: 0,
            last: 254,
            sweep: true,
        }))
        .unwrap_err();
        assert!(e.message.contains("--last 254"), "{}", e.message);
        let e = run_json(DxlCommand::Emulate(EmulateArgs {
            baud: 1_000_000,
            ids: Some(vec![1, 1]),
            return_delay: 0,
            seconds: Some(0.1),
            scenario: None,
            seed: None,
            out: None,
            lock_step: false,
            period: None,
            config: None,
        }))
        .unwrap_err();
        assert!(e.message.contains("twice"), "{}", e.message);
    }
}
