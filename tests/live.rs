//! The live view and teleop end to end: a simulated run served over the Foxglove WebSocket
//! protocol, read and driven by a plain WebSocket client speaking the protocol
//! (<https://github.com/foxglove/foxglove-sdk/blob/main/docs/spec.md>: JSON `advertise` and
//! `subscribe`, binary `messageData` frames of opcode 1, client publishing of opcode 1).
//! Every wait ends on message contents (run time in the stamps), with a generous wall-clock
//! bound only so that a broken server fails instead of hanging.

use foxglove::Decode;
use foxglove::messages::{FrameTransforms, Log};
use hexapod::cli::live::{LiveArgs, TeleopSource};
use hexapod::cli::sim::{LiveRun, simulate_with};
use hexapod::recorder::DEFAULT_MAX_BYTES;
use hexapod::scenario::Scenario;
use serde_json::{Value, json};
use std::collections::HashMap;
use std::net::{SocketAddr, TcpStream};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, mpsc};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};
use tungstenite::client::IntoClientRequest;
use tungstenite::{Message, WebSocket};

/// Wall-clock bound of any wait (a failure guard, never a pass condition).
const PATIENCE: Duration = Duration::from_secs(240);

struct LiveSim {
    addr: SocketAddr,
    log: std::path::PathBuf,
    stop: Arc<AtomicBool>,
    run: JoinHandle<bool>,
}

impl LiveSim {
    /// Starts `flat_walk` served on a free loopback port in a thread.
    fn start(name: &str, teleop: Option<TeleopSource>, speed: f64) -> LiveSim {
        let built = Scenario::open("flat_walk").unwrap().build().unwrap();
        let dir = std::env::temp_dir().join(format!("hexapod-live-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let live = LiveRun {
            args: LiveArgs {
                live: true,
                live_addr: "127.0.0.1:0".to_owned(),
                teleop,
            },
            speed,
        };
        let stop = Arc::new(AtomicBool::new(false));
        let (tx, rx) = mpsc::channel();
        let flag = Arc::clone(&stop);
        let log = dir.join("live.mcap");
        let log_path = log.clone();
        let run = std::thread::spawn(move || {
            let r = simulate_with(
                &built,
                &log,
                DEFAULT_MAX_BYTES,
                Some(&live),
                &flag,
                |addr| tx.send(addr).unwrap(),
                |_| {},
            );
            r.map(|o| o.interrupted).unwrap()
        });
        let addr = rx.recv_timeout(PATIENCE).expect("the server starts");
        LiveSim {
            addr,
            log: log_path,
            stop,
            run,
        }
    }

    fn end(self) -> bool {
        self.stop.store(true, Ordering::Relaxed);
        self.run.join().expect("the run ends without panicking")
    }
}

/// A Foxglove WebSocket client: channels by topic, subscriptions by id.
struct Client {
    ws: WebSocket<TcpStream>,
    channels: HashMap<String, u64>,
    subscriptions: HashMap<u32, String>,
}

impl Client {
    fn connect(addr: SocketAddr) -> Client {
        let stream = TcpStream::connect(addr).unwrap();
        stream.set_read_timeout(Some(PATIENCE)).unwrap();
        let mut req = format!("ws://{addr}").into_client_request().unwrap();
        req.headers_mut()
            .insert("Sec-WebSocket-Protocol", "foxglove.sdk.v1".parse().unwrap());
        let (ws, _) = tungstenite::client(req, stream).expect("handshake");
        Client {
            ws,
            channels: HashMap::new(),
            subscriptions: HashMap::new(),
        }
    }

    fn send_json(&mut self, v: Value) {
        self.ws.send(Message::text(v.to_string())).unwrap();
    }

    /// Waits until `topic` is advertised, then subscribes to it.
    fn subscribe(&mut self, topic: &str) {
        let start = Instant::now();
        while !self.channels.contains_key(topic) {
            assert!(start.elapsed() < PATIENCE, "{topic} never advertised");
            self.next();
        }
        let id = self.subscriptions.len() as u32 + 1;
        self.subscriptions.insert(id, topic.to_owned());
        let channel = self.channels[topic];
        self.send_json(
            json!({"op": "subscribe", "subscriptions": [{"id": id, "channelId": channel}]}),
        );
    }

    /// The next frame: advertisements are recorded; a message is returned as (topic, payload).
    fn next(&mut self) -> Option<(String, Vec<u8>)> {
        match self.ws.read() {
            Ok(Message::Text(t)) => {
                let v: Value = serde_json::from_str(t.as_str()).unwrap();
                if v["op"] == "advertise" {
                    for c in v["channels"].as_array().unwrap() {
                        let topic = c["topic"].as_str().unwrap().to_owned();
                        self.channels.insert(topic, c["id"].as_u64().unwrap());
                    }
                }
                None
            }
            // Opcode 2 is the server's time (the Time capability).
            Ok(Message::Binary(b)) if b[0] == 2 => None,
            Ok(Message::Binary(b)) => {
                assert_eq!(b[0], 1, "messageData opcode");
                let sub = u32::from_le_bytes(b[1..5].try_into().unwrap());
                let topic = self.subscriptions[&sub].clone();
                Some((topic, b[13..].to_vec()))
            }
            Ok(_) => None,
            Err(tungstenite::Error::Io(e))
                if matches!(
                    e.kind(),
                    std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut
                ) =>
            {
                None
            }
            Err(e) => panic!("websocket: {e}"),
        }
    }
}

/// Run time (s) and body yaw (rad) of a `/tf` message's `world → base_link`.
fn body_yaw(payload: &[u8]) -> (f64, f64) {
    let tf = FrameTransforms::decode(payload).expect("/tf decodes as foxglove.FrameTransforms");
    let body = tf
        .transforms
        .iter()
        .find(|t| t.parent_frame_id == "world" && t.child_frame_id == "base_link")
        .expect("world -> base_link");
    let stamp = body.timestamp.unwrap();
    let q = body.rotation.unwrap();
    let yaw = (2.0 * (q.w * q.z + q.x * q.y)).atan2(1.0 - 2.0 * (q.y * q.y + q.z * q.z));
    (f64::from(stamp.sec()) + f64::from(stamp.nsec()) * 1e-9, yaw)
}

#[test]
fn a_client_subscribes_decodes_tf_and_sees_run_time_advance() {
    let sim = LiveSim::start("view", None, 4.0);
    assert!(sim.addr.ip().is_loopback(), "{}", sim.addr);
    assert_ne!(sim.addr.port(), 0);
    let mut c = Client::connect(sim.addr);
    c.subscribe("/tf");
    c.subscribe("/robot_description");
    for topic in ["/joint_states", "/terrain", "/markers", "/legs", "/log"] {
        let start = Instant::now();
        while !c.channels.contains_key(topic) {
            assert!(start.elapsed() < PATIENCE, "{topic} not served");
            c.next();
        }
    }
    let mut times = Vec::new();
    let mut urdf = None;
    let start = Instant::now();
    while times.len() < 20 || urdf.is_none() {
        assert!(start.elapsed() < PATIENCE, "{} /tf messages", times.len());
        match c.next() {
            Some((t, p)) if t == "/tf" => times.push(body_yaw(&p).0),
            Some((t, p)) if t == "/robot_description" => {
                let v: Value = serde_json::from_slice(&p).unwrap();
                urdf = Some(v["data"].as_str().unwrap().to_owned());
            }
            _ => {}
        }
    }
    assert!(times.windows(2).all(|w| w[1] > w[0]), "{times:?}");
    assert!(times[19] - times[0] >= 19.0 * 0.02 - 1e-9, "{times:?}");
    assert!(urdf.unwrap().contains("lf_coxa_joint"));
    let log = sim.log.clone();
    assert!(sim.end(), "stopped by the flag");
    // The server's channels are the log's (which writes a channel with its first message:
    // this run logged no event on /log), the robot description included.
    let bytes = std::fs::read(&log).unwrap();
    let summary = mcap::read::Summary::read(&bytes).unwrap().unwrap();
    let mut logged: Vec<String> = summary.channels.values().map(|c| c.topic.clone()).collect();
    let mut served: Vec<String> = c.channels.keys().cloned().collect();
    logged.sort();
    served.sort();
    assert!(
        logged.iter().all(|t| served.contains(t)),
        "{logged:?} vs {served:?}"
    );
    let recorder = [
        "/joint_states",
        "/legs",
        "/log",
        "/markers",
        "/robot_description",
        "/terrain",
        "/tf",
    ];
    assert_eq!(served, recorder);
}

#[test]
fn a_published_turn_turns_the_body_and_the_deadman_stops_it() {
    let sim = LiveSim::start("teleop", Some(TeleopSource::Foxglove), 1.0);
    let mut c = Client::connect(sim.addr);
    c.subscribe("/tf");
    c.subscribe("/log");
    c.send_json(json!({"op": "advertise", "channels": [{
        "id": 7, "topic": "/cmd_vel", "encoding": "json", "schemaName": "geometry_msgs/Twist"
    }]}));
    let turn = json!({"linear": {"x": 0.0, "y": 0.0, "z": 0.0}, "angular": {"x": 0.0, "y": 0.0, "z": 0.5}});
    let mut frame = vec![1u8];
    frame.extend_from_slice(&7u32.to_le_bytes());
    frame.extend_from_slice(turn.to_string().as_bytes());
    // Publish at about 20 Hz (reads time out after 50 ms) until the body has turned.
    c.ws.get_mut()
        .set_read_timeout(Some(Duration::from_millis(50)))
        .unwrap();
    let mut first = None;
    let mut last_sent = Instant::now() - Duration::from_secs(1);
    let start = Instant::now();
    loop {
        assert!(start.elapsed() < PATIENCE, "the body did not turn");
        if last_sent.elapsed() >= Duration::from_millis(50) {
            c.ws.send(Message::binary(frame.clone())).unwrap();
            last_sent = Instant::now();
        }
        if let Some((t, p)) = c.next()
            && t == "/tf"
        {
            let (_, yaw) = body_yaw(&p);
            let yaw0 = *first.get_or_insert(yaw);
            assert!(yaw - yaw0 > -0.02, "turned the wrong way: {yaw0} -> {yaw}");
            if yaw - yaw0 > 0.2 {
                break;
            }
        }
    }
    // Silence: the deadman stops the turn (its /log event), and the yaw stays.
    let mut deadman = None;
    let mut yaws = Vec::new();
    loop {
        assert!(start.elapsed() < PATIENCE, "no deadman stop");
        match c.next() {
            Some((t, p)) if t == "/log" => {
                let log = Log::decode(p.as_slice()).unwrap();
                if log.message.contains("deadman") {
                    let s = log.timestamp.unwrap();
                    deadman = Some(f64::from(s.sec()) + f64::from(s.nsec()) * 1e-9);
                }
            }
            Some((t, p)) if t == "/tf" => {
                let (time, yaw) = body_yaw(&p);
                if let Some(d) = deadman {
                    if time > d + 0.5 {
                        yaws.push(yaw);
                    }
                    if time > d + 1.5 {
                        break;
                    }
                }
            }
            _ => {}
        }
    }
    let (a, b) = (yaws[0], yaws[yaws.len() - 1]);
    assert!(
        (b - a).abs() < 0.02,
        "still turning after the deadman: {a} -> {b} over 1 s"
    );
    assert!(sim.end());
}

#[test]
fn a_bad_live_address_is_a_clear_error() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_hexapod"))
        .args([
            "sim",
            "flat_walk",
            "--live",
            "--live-addr",
            "localhost:80",
            "--quiet",
        ])
        .args([
            "--out",
            std::env::temp_dir()
                .join("hexapod-live-bad")
                .to_str()
                .unwrap(),
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("--live-addr `localhost:80` is invalid") && stderr.contains("IP:PORT"),
        "{stderr}"
    );
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_hexapod"))
        .args(["sim", "flat_walk", "--live-addr", "127.0.0.1:0"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2), "--live-addr needs --live");
    // Checked before the run: a pace out of range, the keyboard without a terminal.
    for (args, needle) in [
        (&["--speed", "0"][..], "--speed = 0 is invalid"),
        (&["--teleop", "keyboard"][..], "needs a terminal on stdin"),
    ] {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_hexapod"))
            .args(["sim", "flat_walk", "--live", "--quiet"])
            .args(args)
            .stdin(std::process::Stdio::null())
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{stderr}");
        assert!(stderr.contains(needle), "{stderr}");
    }
}

/// The shipped layout drives the server's teleop topic within the gait's limits and shows
/// the topics the server offers.
#[test]
fn the_shipped_layout_matches_the_server() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/docs/foxglove/hexapod_layout.json"
    );
    let layout: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let teleop = &layout["configById"]["Teleop!hexapod"];
    assert_eq!(teleop["topic"], hexapod::recorder::live::TELEOP_TOPIC);
    let limits = hexapod::core::CommandLimits::default();
    for (button, limit) in [
        ("upButton", limits.max_speed),
        ("downButton", limits.max_speed),
        ("leftButton", limits.max_yaw_rate),
        ("rightButton", limits.max_yaw_rate),
    ] {
        let v = teleop[button]["value"].as_f64().unwrap();
        assert!(v != 0.0 && v.abs() <= limit, "{button} = {v}");
    }
    let topics = layout["configById"]["3D!hexapod"]["topics"]
        .as_object()
        .unwrap();
    for t in [
        hexapod::recorder::live::ROBOT_DESCRIPTION_TOPIC,
        "/tf",
        "/markers",
        "/terrain",
    ] {
        assert_eq!(topics[t]["visible"], true, "{t}");
    }
}

/// `hexapod run --live --teleop foxglove` on the emulated bus: the CLI's live wiring on a
/// robot session; a published turn turns the body (the controller's estimate, the log's
/// body pose on hardware), and the stop flag ends the session with the usual sit-down.
#[test]
fn run_on_the_emulator_is_served_live_and_driven() {
    use hexapod::core::Twist;
    use hexapod::hardware::{HardwareRun, RunPlan, Walk, run_hardware_with};
    use hexapod_dxl::{Emulator, EmulatorHandle, EmulatorOptions, RobotConfig};

    let emu = EmulatorHandle::spawn(Emulator::phantomx(EmulatorOptions::default())).unwrap();
    let mut config = RobotConfig::phantomx(emu.port_name());
    config.bus.timeout_margin = Duration::from_secs(10);
    let dir = std::env::temp_dir().join(format!("hexapod-live-run-{}", std::process::id()));
    let run = HardwareRun {
        stand_time: 1.0,
        sit_time: 1.0,
        ..HardwareRun::new(
            config,
            RunPlan::Walk(Walk::tripod(Twist::default(), None)),
            dir.join("run.mcap"),
        )
    };
    let args = LiveArgs {
        live: true,
        live_addr: "127.0.0.1:0".to_owned(),
        teleop: Some(TeleopSource::Foxglove),
    };
    let stop = AtomicBool::new(false);
    // A failing assertion must still end the session, or the scope would wait for it.
    struct StopOnDrop<'a>(&'a AtomicBool);
    impl Drop for StopOnDrop<'_> {
        fn drop(&mut self) {
            self.0.store(true, Ordering::Relaxed);
        }
    }
    let (tx, rx) = mpsc::channel();
    let report = std::thread::scope(|s| {
        let _stop_on_drop = StopOnDrop(&stop);
        let session = s.spawn(|| {
            let mut live = None;
            let report = run_hardware_with(
                &run,
                &stop,
                |rec, limits, walk| {
                    let (session, teleop) = hexapod::cli::live::start(&args, rec, *limits, walk)
                        .map_err(|e| e.message)?;
                    tx.send(session.addr).unwrap();
                    live = Some(session);
                    Ok(teleop)
                },
                |_| {},
            );
            drop(live);
            report
        });
        let addr = rx.recv_timeout(PATIENCE).expect("served");
        assert!(addr.ip().is_loopback());
        let mut c = Client::connect(addr);
        c.subscribe("/tf");
        c.send_json(json!({"op": "advertise", "channels": [{
            "id": 3, "topic": "/cmd_vel", "encoding": "json", "schemaName": "geometry_msgs/Twist"
        }]}));
        let mut frame = vec![1u8];
        frame.extend_from_slice(&3u32.to_le_bytes());
        frame.extend_from_slice(
            br#"{"linear":{"x":0,"y":0,"z":0},"angular":{"x":0,"y":0,"z":0.5}}"#,
        );
        c.ws.get_mut()
            .set_read_timeout(Some(Duration::from_millis(50)))
            .unwrap();
        let (mut first, mut turned) = (None, 0.0);
        let mut last_sent = Instant::now() - Duration::from_secs(1);
        let start = Instant::now();
        while turned < 0.15 {
            assert!(start.elapsed() < PATIENCE, "turned {turned} rad");
            if last_sent.elapsed() >= Duration::from_millis(50) {
                c.ws.send(Message::binary(frame.clone())).unwrap();
                last_sent = Instant::now();
            }
            if let Some((t, p)) = c.next()
                && t == "/tf"
            {
                let yaw = body_yaw(&p).1;
                turned = yaw - *first.get_or_insert(yaw);
            }
        }
        stop.store(true, Ordering::Relaxed);
        session.join().unwrap()
    })
    .expect("the session ends cleanly");
    assert_eq!(report.stopped_by, "interrupt");
    assert_eq!(report.torque_off, 18, "{report:?}");
}
