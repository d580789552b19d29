//! The crash safety of the recorder and `recover`: what an open recorder has put in its file
//! (a killed process leaves exactly that) is whole chunks up to about a second ago, and
//! `recover` turns any prefix of a log, or one with a damaged chunk, into a finished log of
//! the complete records before the damage.

use hexapod::core::terrain::Flat;
use hexapod::core::{HexapodModel, Isometry3};
use hexapod::recorder::recover::{Recovery, recover};
use hexapod::recorder::{Recorder, Snapshot};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

const URDF: &str = include_str!("../robots/phantomx_mk2.urdf");
/// The control period of the logs written here (s).
const DT: f64 = 0.02;

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("hexapod-recover-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn snapshot(model: &HexapodModel, k: u32) -> Snapshot {
    let q = model.neutral_joints().to_array();
    Snapshot {
        time: f64::from(k) * DT,
        body: Isometry3::translation(0.001 * f64::from(k), 0.0, 0.1),
        commanded: q,
        measured: q,
        posed: None,
        velocity: [0.0; 18],
        sensed_torque: [0.1; 18],
        model_torque: None,
        phase: [0.5; 6],
        swing: [false; 6],
        lowering: [false; 6],
        contact: [true; 6],
        touching: [true; 6],
    }
}

/// A recorder with the terrain and ticks 1..=`ticks` logged (not finished).
fn open_log(path: &Path, ticks: u32) -> Recorder {
    let model = HexapodModel::phantomx();
    let meta = BTreeMap::from([("scenario".to_owned(), "recover".to_owned())]);
    let mut rec = Recorder::create(path, &model, URDF, meta).unwrap();
    rec.record_terrain(&Flat { height: 0.0 }, [-0.5, -0.5], [0.5, 0.5], 0.05);
    for k in 1..=ticks {
        rec.record(&snapshot(&model, k));
    }
    rec
}

/// Log times (s) of the `/tf` messages of a finished log, which must have a summary.
fn tf_times(path: &Path) -> Vec<f64> {
    let bytes = std::fs::read(path).unwrap();
    mcap::read::Summary::read(&bytes)
        .expect("summary reads")
        .expect("has a summary");
    mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(|m| m.expect("message reads"))
        .filter(|m| m.channel.topic == "/tf")
        .map(|m| m.log_time as f64 * 1e-9)
        .collect()
}

fn recover_ok(input: &Path, output: &Path) -> Recovery {
    recover(input, output).unwrap_or_else(|e| panic!("recover {}: {e}", input.display()))
}

#[test]
fn an_open_log_holds_every_tick_up_to_about_a_second_ago() {
    let dir = temp_dir("open");
    let path = dir.join("run.mcap");
    let ticks = 175; // 3.5 s
    let rec = open_log(&path, ticks);
    // The file as a killed process would leave it.
    let killed = dir.join("killed.mcap");
    std::fs::copy(&path, &killed).unwrap();
    drop(rec);
    let r = recover_ok(&killed, &dir.join("recovered.mcap"));
    assert!(!r.complete);
    let times = tf_times(&dir.join("recovered.mcap"));
    let end = f64::from(ticks) * DT;
    let last = times.last().copied().unwrap_or(0.0);
    assert!(end - last <= 1.0 + DT, "{last} s of {end} s in the file");
    // Every tick up to there, none twice.
    assert_eq!(times.len(), (last / DT).round() as usize, "{times:?}");
    // The robot description and the terrain, then four channels a tick.
    assert_eq!(r.messages, 2 + 4 * times.len() as u64);
}

#[test]
fn every_prefix_of_a_log_recovers_to_a_readable_log_of_its_complete_chunks() {
    let dir = temp_dir("prefix");
    let path = dir.join("run.mcap");
    open_log(&path, 250).finish().unwrap();
    let bytes = std::fs::read(&path).unwrap();
    let whole = recover_ok(&path, &dir.join("whole.mcap"));
    assert!(whole.complete, "{whole:?}");
    assert_eq!(whole.dropped_bytes, 0);
    assert_eq!(whole.messages, 2 + 4 * 250);
    assert_eq!(tf_times(&dir.join("whole.mcap")).len(), 250);

    let cut = dir.join("cut.mcap");
    let out = dir.join("out.mcap");
    let mut previous = 0;
    let step = bytes.len() / 97;
    for n in (0..40).chain((40..bytes.len()).step_by(step)) {
        std::fs::write(&cut, &bytes[..n]).unwrap();
        let r = match recover(&cut, &out) {
            Ok(r) => r,
            // Too short for the magic and header record: not a log at all.
            Err(e) => {
                assert!(n < 100 && e.to_string().contains("not an MCAP"), "{n}: {e}");
                continue;
            }
        };
        assert_eq!(r.kept_bytes + r.dropped_bytes, n as u64);
        let tf = tf_times(&out).len();
        assert!(tf >= previous, "cut at {n}: {tf} ticks after {previous}");
        assert!(r.messages <= whole.messages);
        previous = tf;
    }
    assert!(
        previous >= 240,
        "the last cuts keep nearly everything: {previous}"
    );
}

#[test]
fn a_damaged_chunk_ends_the_recovery_and_the_chunks_before_it_are_kept() {
    let dir = temp_dir("damaged");
    let path = dir.join("run.mcap");
    open_log(&path, 250).finish().unwrap();
    let mut bytes = std::fs::read(&path).unwrap();
    // A byte in the middle of the third chunk's data flipped.
    let (start, len) = top_level_records(&bytes)
        .into_iter()
        .filter(|r| r.0 == 0x06)
        .map(|r| (r.1, r.2))
        .nth(2)
        .expect("three chunks");
    let k = start + len / 2;
    bytes[k] ^= 0x5a;
    let damaged = dir.join("damaged.mcap");
    std::fs::write(&damaged, &bytes).unwrap();
    let out = dir.join("out.mcap");
    let r = recover_ok(&damaged, &out);
    assert!(!r.complete);
    let stopped = r.stopped.clone().unwrap();
    assert!(stopped.contains("chunk at byte"), "{stopped}");
    let tf = tf_times(&out).len();
    assert!(tf > 10 && tf < 250, "{tf} ticks kept");
    assert_eq!(r.kept_bytes, start as u64 - 9, "{r:?}");
}

/// (opcode, body offset, body length) of every record outside chunks (MCAP: opcode u8,
/// length u64 LE, body), after the 8-byte magic, up to the footer.
fn top_level_records(bytes: &[u8]) -> Vec<(u8, usize, usize)> {
    let mut out = Vec::new();
    let mut at = 8;
    while at + 9 <= bytes.len() {
        let op = bytes[at];
        let len = u64::from_le_bytes(bytes[at + 1..at + 9].try_into().unwrap()) as usize;
        out.push((op, at + 9, len));
        if op == 0x02 {
            break;
        }
        at += 9 + len;
    }
    out
}
