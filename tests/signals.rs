//! How runs end: SIGTERM, SIGHUP and SIGINT stop `hexapod sim` like Ctrl-C (status 128 +
//! signal, a finished log, the metrics written); a SIGKILLed run's log loses about a second
//! and `hexapod log recover` makes it readable; the log-size budget ends a run cleanly; a
//! closed stdout ends a command quietly.
//!
//! Runs are signalled once their log has grown (polled, with a deadline that only fails a run
//! that never writes); no assertion depends on how fast the machine is.
#![cfg(unix)]

use mcap::read::Summary;
use serde_json::Value;
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Output, Stdio};
use std::time::{Duration, Instant};

const HEXAPOD: &str = env!("CARGO_BIN_EXE_hexapod");

/// A fresh directory for one test.
fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("hexapod-signals-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A walk far longer than any test waits for.
fn long_scenario(dir: &Path) -> PathBuf {
    let path = dir.join("long.toml");
    std::fs::write(
        &path,
        "name = \"long\"\nduration = 1800.0\n[command]\nvx = 0.05\nstart = 0.5\n",
    )
    .unwrap();
    path
}

/// Starts `hexapod sim` on the long walk, writing into `dir/out`; returns the child and the
/// path of its log.
fn start_long_run(dir: &Path) -> (Child, PathBuf) {
    let scenario = long_scenario(dir);
    let out = dir.join("out");
    let child = Command::new(HEXAPOD)
        .args(["sim", scenario.to_str().unwrap(), "--json", "--out"])
        .arg(&out)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    (child, out.join("long.mcap"))
}

/// Waits until `log` holds at least `bytes` (several flushed chunks).
fn wait_for_log(child: &mut Child, log: &Path, bytes: u64) {
    // Generous: only a run that never writes its log fails here.
    let deadline = Instant::now() + Duration::from_secs(300);
    loop {
        if log.metadata().map(|m| m.len()).unwrap_or(0) >= bytes {
            return;
        }
        if let Some(status) = child.try_wait().unwrap() {
            panic!("the run ended ({status}) before its log reached {bytes} bytes");
        }
        assert!(
            Instant::now() < deadline,
            "the run wrote no {bytes}-byte log in 300 s"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn send(child: &Child, signal: &str) {
    let ok = Command::new("kill")
        .args(["-s", signal, &child.id().to_string()])
        .status()
        .unwrap()
        .success();
    assert!(ok, "kill -s {signal}");
}

/// Every message of a log as (topic, log time in s), in file order, and its summary.
fn messages(path: &Path) -> (Summary, Vec<(String, f64)>) {
    let bytes = std::fs::read(path).unwrap();
    let summary = Summary::read(&bytes)
        .expect("a readable summary")
        .expect("the log has a summary");
    let all = mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(|m| {
            let m = m.expect("every message reads");
            (m.channel.topic.clone(), m.log_time as f64 * 1e-9)
        })
        .collect();
    (summary, all)
}

/// Interrupts a run with `signal` and checks the status, the log and the metrics.
fn interrupted_run_finishes_its_log(name: &str, signal: &str, status: i32) {
    let dir = temp_dir(name);
    let (mut child, log) = start_long_run(&dir);
    wait_for_log(&mut child, &log, 150_000);
    send(&child, signal);
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(status), "{stderr}");
    assert!(stderr.contains(&format!("SIG{signal}")), "{stderr}");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let report: Value = serde_json::from_str(stdout.lines().last().unwrap()).unwrap();
    assert_eq!(report["interrupted"], true, "{report}");
    let duration = report["metrics"]["duration"].as_f64().unwrap();
    assert!(duration > 1.0 && duration < 1800.0, "{report}");
    let file: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("out/metrics.json")).unwrap())
            .unwrap();
    assert_eq!(file["interrupted"], true);
    assert_eq!(file["metrics"]["duration"], report["metrics"]["duration"]);

    let (summary, all) = messages(&log);
    let stats = summary.stats.as_ref().expect("statistics");
    assert_eq!(stats.message_count, all.len() as u64);
    let last = all.iter().map(|m| m.1).fold(0.0, f64::max);
    assert!(
        (last - duration).abs() < 0.05,
        "the log ends at {last} s, the run at {duration} s"
    );
    // Bounded chunks: none spans more than a second of log time (plus one tick).
    assert!(summary.chunk_indexes.len() > 1);
    for c in &summary.chunk_indexes {
        let span = (c.message_end_time - c.message_start_time) as f64 * 1e-9;
        assert!(span <= 1.0 + 0.021, "a chunk spans {span} s");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn sigterm_ends_a_run_with_143_a_finished_log_and_its_metrics() {
    interrupted_run_finishes_its_log("term", "TERM", 143);
}

#[test]
fn sighup_ends_a_run_with_129_a_finished_log_and_its_metrics() {
    interrupted_run_finishes_its_log("hup", "HUP", 129);
}

#[test]
fn sigint_ends_a_run_with_130_a_finished_log_and_its_metrics() {
    interrupted_run_finishes_its_log("int", "INT", 130);
}

/// The latest log time (s) of any message that can be decoded from an unfinished log,
/// including the chunk that was still open: what had reached the file.
fn last_time_written(bytes: &[u8]) -> f64 {
    let mut last = 0.0f64;
    for m in
        mcap::MessageStream::new_with_options(bytes, mcap::read::Options::IgnoreEndMagic.into())
            .unwrap()
    {
        match m {
            Ok(m) => last = last.max(m.log_time as f64 * 1e-9),
            Err(_) => break,
        }
    }
    last
}

fn recover(input: &Path, output: &Path) -> (Output, Value) {
    let out = Command::new(HEXAPOD)
        .args(["log", "recover"])
        .arg(input)
        .arg(output)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let v = serde_json::from_str(stdout.lines().last().unwrap_or("null")).unwrap_or(Value::Null);
    (out, v)
}

#[test]
fn a_killed_run_loses_about_a_second_and_log_recover_makes_it_readable() {
    let dir = temp_dir("kill");
    let (mut child, log) = start_long_run(&dir);
    wait_for_log(&mut child, &log, 250_000);
    child.kill().unwrap();
    let status: ExitStatus = child.wait().unwrap();
    assert!(!status.success());
    let bytes = std::fs::read(&log).unwrap();
    assert!(
        Summary::read(&bytes).is_err() || Summary::read(&bytes).unwrap().is_none(),
        "a killed run has no summary"
    );
    let written = last_time_written(&bytes);
    // What reached the file is whole chunks of at most a second each (and the open one).
    let mut chunks = 0;
    for r in mcap::read::LinearReader::new_with_options(
        &bytes,
        mcap::read::Options::IgnoreEndMagic.into(),
    )
    .unwrap()
    {
        match r {
            Ok(mcap::records::Record::Chunk { header, .. }) => {
                let span = (header.message_end_time - header.message_start_time) as f64 * 1e-9;
                assert!(span <= 1.0 + 0.021, "a chunk spans {span} s");
                chunks += 1;
            }
            Ok(_) => {}
            Err(_) => break,
        }
    }
    assert!(chunks > 1, "{chunks} chunks");

    let recovered = dir.join("recovered.mcap");
    let started = Instant::now();
    let (out, report) = recover(&log, &recovered);
    let took = started.elapsed();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(report["complete"], false, "{report}");
    assert_eq!(
        report["kept_bytes"].as_u64().unwrap() + report["dropped_bytes"].as_u64().unwrap(),
        bytes.len() as u64,
        "{report}"
    );
    let (summary, all) = messages(&recovered);
    assert_eq!(report["messages"].as_u64().unwrap(), all.len() as u64);
    let topics: Vec<&str> = summary
        .channels
        .values()
        .map(|c| c.topic.as_str())
        .collect();
    for t in ["/tf", "/joint_states", "/markers", "/legs", "/terrain"] {
        assert!(topics.contains(&t), "{t} in {topics:?}");
        assert!(all.iter().any(|m| m.0 == t), "messages on {t}");
    }
    assert_eq!(summary.attachment_indexes.len(), 1, "robot.urdf");
    assert_eq!(summary.attachment_indexes[0].name, "robot.urdf");
    assert!(summary.metadata_indexes.iter().any(|m| m.name == "run"));
    let last = all.iter().map(|m| m.1).fold(0.0, f64::max);
    let stopped = report["stopped"].as_str().unwrap_or("");
    eprintln!(
        "killed at {written:.3} s written, recovered to {last:.3} s; dropped {} bytes ({stopped}); \
         recover took {took:?}",
        report["dropped_bytes"]
    );
    assert!(last > 2.0, "the flushed chunks were kept: {last} s");
    assert!(
        written - last <= 1.5 && last <= written,
        "lost {:.3} s of log ({last} s recovered of {written} s written)",
        written - last
    );
    // The tf stream is whole up to there: one transform message per 20 ms tick.
    let tf = all.iter().filter(|m| m.0 == "/tf").count() as f64;
    assert!(
        (tf - last / 0.02).abs() <= 1.0,
        "{tf} /tf messages to {last} s"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn log_recover_rejects_what_is_not_an_mcap_and_refuses_to_overwrite_its_input() {
    let dir = temp_dir("recover-bad");
    let text = dir.join("notes.txt");
    std::fs::write(&text, "not a log\n").unwrap();
    let (out, v) = recover(&text, &dir.join("out.mcap"));
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(v["error"]["kind"], "invalid_input");
    let msg = v["error"]["message"].as_str().unwrap();
    assert!(
        msg.contains("notes.txt") && msg.contains("not an MCAP"),
        "{msg}"
    );

    let (out, v) = recover(&dir.join("missing.mcap"), &dir.join("out.mcap"));
    assert_eq!(out.status.code(), Some(1));
    assert!(
        v["error"]["message"]
            .as_str()
            .unwrap()
            .contains("missing.mcap")
    );

    let (out, v) = recover(&text, &text);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        v["error"]["message"]
            .as_str()
            .unwrap()
            .contains("is the input")
    );
    assert_eq!(std::fs::read_to_string(&text).unwrap(), "not a log\n");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_log_budget_ends_a_run_with_a_finished_log_and_an_error_naming_it() {
    let dir = temp_dir("budget");
    let scenario = long_scenario(&dir);
    let out_dir = dir.join("out");
    let out = Command::new(HEXAPOD)
        .args(["sim", scenario.to_str().unwrap(), "--json", "--quiet"])
        .args(["--max-log-bytes", "300000", "--out"])
        .arg(&out_dir)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let stdout = String::from_utf8_lossy(&out.stdout);
    let v: Value = serde_json::from_str(stdout.lines().last().unwrap()).unwrap();
    assert_eq!(v["error"]["kind"], "log", "{v}");
    let msg = v["error"]["message"].as_str().unwrap();
    assert!(
        msg.contains("300000 bytes")
            && msg.contains("--max-log-bytes")
            && msg.contains("long.mcap"),
        "{msg}"
    );
    let log = out_dir.join("long.mcap");
    let size = log.metadata().unwrap().len();
    let (_, all) = messages(&log);
    let last = all.iter().map(|m| m.1).fold(0.0, f64::max);
    // Past the budget by at most the open chunk (a second of log) and the summary.
    assert!((300_000..400_000).contains(&size), "{size} bytes");
    assert!(last > 1.0 && last < 60.0, "stopped at {last} s");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Reads `lines` lines of the child's stdout, closes it, and returns how the child ended.
fn close_stdout_after(mut child: Child, lines: usize) -> Output {
    let mut stdout = BufReader::new(child.stdout.take().unwrap());
    for _ in 0..lines {
        let mut line = String::new();
        assert!(stdout.read_line(&mut line).unwrap() > 0);
    }
    drop(stdout);
    child.wait_with_output().unwrap()
}

#[test]
fn a_closed_stdout_ends_gait_quietly_with_141() {
    // Megabytes of rows: far more than a pipe holds, so the writer meets the closed pipe.
    let child = Command::new(HEXAPOD)
        .args(["gait", "--vx", "0.05", "--duration", "120"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let out = close_stdout_after(child, 2);
    assert_eq!(
        out.status.code(),
        Some(141),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(String::from_utf8_lossy(&out.stderr), "");
}

#[test]
fn a_closed_stdout_ends_batch_kinematics_quietly_with_141() {
    let mut child = Command::new(HEXAPOD)
        .args(["kinematics", "fk", "--batch"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let feeder = std::thread::spawn(move || {
        let line = "{\"leg\": \"lf\", \"joints\": [0.0, -0.4, 1.8]}\n".repeat(1000);
        // The child stops reading once its stdout is closed: a failed write ends the feed.
        for _ in 0..100 {
            if stdin.write_all(line.as_bytes()).is_err() {
                break;
            }
        }
    });
    let out = close_stdout_after(child, 1);
    feeder.join().unwrap();
    assert_eq!(
        out.status.code(),
        Some(141),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(String::from_utf8_lossy(&out.stderr), "");
}

#[test]
fn a_raised_interrupt_stops_the_paper_experiments_with_no_results() {
    use hexapod::experiment::{Experiment, ExperimentError, PaperConfig, run_paper_with};
    use hexapod::scenario::Scenario;
    use std::sync::atomic::AtomicBool;
    let shipped = |name: &str| Scenario::open(name).unwrap();
    let config = PaperConfig {
        experiments: vec![Experiment {
            name: "obstacle".to_owned(),
            title: "Obstacle".to_owned(),
            scenario: shipped("paper_obstacle"),
            goal_x: Some(0.8),
            // Far longer than the test could wait: only the interrupt ends these runs.
            time_limit: Some(1800.0),
        }],
        walk: shipped("flat_walk"),
        seeds: vec![1, 2],
        threads: 2,
        duration: Some(1800.0),
        over_bus: false,
    };
    let r = run_paper_with(&config, &AtomicBool::new(true), &|_, _| {});
    assert!(
        matches!(r, Err(ExperimentError::Interrupted)),
        "{:?}",
        r.err()
    );
}
