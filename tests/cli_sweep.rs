//! `hexapod sweep`: the files it writes, resuming, JSON errors naming the field, and Ctrl-C
//! keeping the finished rows (signalled once a row exists, polled; no timing assumption).

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const HEXAPOD: &str = env!("CARGO_BIN_EXE_hexapod");

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("hexapod-cli-sweep-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A spec of `seeds` short flat walks (0.6 s), each seed with both controllers.
fn spec(dir: &Path, seeds: u32) -> PathBuf {
    let path = dir.join("walks.toml");
    std::fs::write(
        &path,
        format!(
            "name = \"walks\"\nscenario = \"flat_walk\"\n[set]\nduration = 0.6\ncommand.start = 0.1\n\
             [[axis]]\nfield = \"command.vx\"\nvalues = [0.03, 0.05]\n\
             [[axis]]\nfield = \"seed\"\nrange = [1, {seeds}]\n"
        ),
    )
    .unwrap();
    path
}

fn hexapod(args: &[&str]) -> (i32, Value, String) {
    let out = Command::new(HEXAPOD).args(args).output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let last = stdout.lines().last().unwrap_or("null");
    (
        out.status.code().unwrap_or(-1),
        serde_json::from_str(last).unwrap_or(Value::Null),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn sweep_writes_rows_summary_and_figures_and_resumes() {
    let dir = temp("files");
    let spec = spec(&dir, 1);
    let out = dir.join("out");
    let args = [
        "sweep",
        spec.to_str().unwrap(),
        "--json",
        "--out",
        out.to_str().unwrap(),
    ];
    let (code, v, err) = hexapod(&args);
    assert_eq!(code, 0, "{err}");
    assert_eq!(
        (v["runs"].as_u64(), v["ran"].as_u64(), v["resumed"].as_u64()),
        (Some(2), Some(2), Some(0))
    );
    for f in [
        "rows.jsonl",
        "rows.csv",
        "summary.md",
        "summary.json",
        "by_command_vx.svg",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let csv = std::fs::read_to_string(out.join("rows.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 3, "{csv}");
    assert!(
        lines[0].starts_with("run,key,seed,command.vx,duration,distance,"),
        "{}",
        lines[0]
    );
    assert!(lines[1].starts_with("0,") && lines[2].starts_with("1,"));
    assert!(
        std::fs::read_to_string(out.join("by_command_vx.svg"))
            .unwrap()
            .contains("runs that fell")
    );
    let md = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(
        md.contains("## By `command.vx`") && md.contains("| 0.05 | 1 | 0 | 0 (0 %) |"),
        "{md}"
    );
    // Again: nothing to run, the same files.
    let (code, v, err) = hexapod(&args);
    assert_eq!(code, 0, "{err}");
    assert_eq!(
        (v["ran"].as_u64(), v["resumed"].as_u64()),
        (Some(0), Some(2))
    );
    assert_eq!(std::fs::read_to_string(out.join("rows.csv")).unwrap(), csv);
    // --dry-run lists the runs.
    let dry = Command::new(HEXAPOD)
        .args(["sweep", spec.to_str().unwrap(), "--dry-run"])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&dry.stdout);
    let runs: Vec<Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(runs.len(), 2);
    assert_eq!(runs[1]["params"]["command.vx"].as_f64(), Some(0.05));
}

#[test]
fn a_bad_spec_is_a_json_error_naming_the_field() {
    let dir = temp("bad");
    let spec = dir.join("bad.toml");
    std::fs::write(
        &spec,
        "scenario = \"obstacle_course\"\n[[axis]]\nfield = \"obstacles[2].size[2]\"\nvalues = [0.01]\n",
    )
    .unwrap();
    let (code, v, _) = hexapod(&[
        "sweep",
        spec.to_str().unwrap(),
        "--out",
        dir.join("o").to_str().unwrap(),
    ]);
    assert_eq!(code, 1);
    assert_eq!(v["error"]["kind"], "sweep");
    assert_eq!(v["error"]["problem"], "spec");
    let m = v["error"]["message"].as_str().unwrap();
    assert!(
        m.contains("`obstacles[2].size[2]`: index 2 out of range: `obstacles` has 1 element"),
        "{m}"
    );
    assert!(!dir.join("o").exists(), "nothing is written for a bad spec");
}

#[cfg(unix)]
#[test]
fn ctrl_c_keeps_the_finished_rows_and_the_next_start_resumes() {
    let dir = temp("interrupt");
    let spec = spec(&dir, 20);
    let out = dir.join("out");
    let rows = out.join("rows.jsonl");
    let mut child = Command::new(HEXAPOD)
        .args([
            "sweep",
            spec.to_str().unwrap(),
            "--jobs",
            "1",
            "--json",
            "--out",
        ])
        .arg(&out)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Generous: only a sweep that never writes a row fails here.
    let deadline = Instant::now() + Duration::from_secs(300);
    while std::fs::read_to_string(&rows)
        .map(|t| t.lines().count())
        .unwrap_or(0)
        == 0
    {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the sweep ended before its first row"
        );
        assert!(Instant::now() < deadline, "no row in 300 s");
        std::thread::sleep(Duration::from_millis(10));
    }
    let sent = Command::new("kill")
        .args(["-s", "INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(sent.success());
    let output = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(130), "{err}");
    let text = std::fs::read_to_string(&rows).unwrap();
    let kept = text.lines().count();
    assert!((1..40).contains(&kept), "{kept} rows");
    assert!(text.ends_with('\n'), "every kept row is whole");
    assert!(
        err.contains(&format!("{kept} of 40 runs have rows")),
        "{err}"
    );
    assert!(
        !out.join("summary.md").exists(),
        "an interrupted sweep writes no summary"
    );
    let (code, v, err) = hexapod(&[
        "sweep",
        spec.to_str().unwrap(),
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(v["resumed"].as_u64(), Some(kept as u64));
    assert_eq!(v["ran"].as_u64(), Some(40 - kept as u64));
    assert_eq!(std::fs::read_to_string(&rows).unwrap().lines().count(), 40);
}
