//! The MCAP recorder: topics, schemas, counts, monotonic time, attachment and metadata, and a
//! valid file when the recorder is dropped without `finish` (error or Ctrl-C unwinding).

use hexapod::core::terrain::Flat;
use hexapod::core::{HexapodModel, Isometry3, Vector3};
use hexapod::recorder::{
    ObstacleMarker, ROBOT_DESCRIPTION_SCHEMA, ROBOT_DESCRIPTION_TOPIC, Recorder, Snapshot,
};
use std::collections::{BTreeMap, HashMap};

const URDF: &str = include_str!("../robots/phantomx_mk2.urdf");

fn snapshot(model: &HexapodModel, k: u32) -> Snapshot {
    let t = f64::from(k) * 0.02;
    let q = model.neutral_joints().to_array();
    Snapshot {
        time: t,
        body: Isometry3::translation(0.05 * t, 0.0, 0.1),
        commanded: q,
        measured: q,
        posed: None,
        velocity: [0.0; 18],
        sensed_torque: [0.1; 18],
        model_torque: Some([0.11; 18]),
        phase: [t % 1.0; 6],
        swing: [k.is_multiple_of(2), false, true, false, true, false],
        lowering: [false; 6],
        contact: [true, true, false, true, false, true],
        touching: [true, true, false, false, false, true],
    }
}

fn write_log(path: &std::path::Path, ticks: u32, finish: bool) {
    let model = HexapodModel::phantomx();
    let meta = BTreeMap::from([("scenario".to_owned(), "test".to_owned())]);
    let mut rec = Recorder::create(path, &model, URDF, meta).expect("create log");
    rec.record_terrain(&Flat { height: 0.0 }, [-0.5, -0.5], [0.5, 0.5], 0.05);
    rec.set_obstacles(vec![ObstacleMarker {
        pose: Isometry3::translation(0.3, 0.0, 0.02),
        size: Vector3::new(0.1, 0.2, 0.04),
        hidden: true,
    }]);
    rec.event(0.0, foxglove::messages::log::Level::Info, "start");
    for k in 0..ticks {
        rec.record(&snapshot(&model, k));
    }
    assert_eq!(rec.message_count(), 3 + 4 * u64::from(ticks));
    if finish {
        rec.finish().expect("finish");
    }
}

fn check(path: &std::path::Path, ticks: usize) {
    let bytes = std::fs::read(path).expect("log exists");
    let summary = mcap::read::Summary::read(&bytes)
        .expect("summary")
        .expect("has summary");
    let mut topics: HashMap<String, String> = HashMap::new();
    for c in summary.channels.values() {
        let schema = c.schema.as_ref().expect("schema");
        // Protobuf for Rerun; the robot description is JSON, as Foxglove reads a
        // `std_msgs/String` outside ROS.
        let encoding = if c.topic == ROBOT_DESCRIPTION_TOPIC {
            ("jsonschema", "json")
        } else {
            ("protobuf", "protobuf")
        };
        assert_eq!(
            (schema.encoding.as_str(), c.message_encoding.as_str()),
            encoding,
            "{}",
            c.topic
        );
        topics.insert(c.topic.clone(), schema.name.clone());
    }
    for (topic, schema) in [
        ("/tf", "foxglove.FrameTransforms"),
        ("/joint_states", "foxglove.JointStates"),
        ("/terrain", "foxglove.Grid"),
        ("/markers", "foxglove.SceneUpdate"),
        ("/log", "foxglove.Log"),
        (ROBOT_DESCRIPTION_TOPIC, ROBOT_DESCRIPTION_SCHEMA),
    ] {
        assert_eq!(
            topics.get(topic).map(String::as_str),
            Some(schema),
            "{topic}"
        );
    }
    assert!(topics.contains_key("/legs"));
    let mut counts: HashMap<String, usize> = HashMap::new();
    let mut last: HashMap<String, u64> = HashMap::new();
    for m in mcap::MessageStream::new(&bytes).expect("stream") {
        let m = m.expect("message");
        let topic = m.channel.topic.clone();
        if topic == ROBOT_DESCRIPTION_TOPIC {
            let v: serde_json::Value = serde_json::from_slice(&m.data).expect("description JSON");
            assert_eq!(
                v["data"].as_str(),
                Some(URDF),
                "the description is the URDF"
            );
            assert_eq!(m.log_time, 0);
        }
        let prev = last.insert(topic.clone(), m.log_time).unwrap_or(0);
        assert!(m.log_time >= prev, "{topic}: time went back");
        *counts.entry(topic).or_default() += 1;
    }
    assert_eq!(counts["/tf"], ticks);
    assert_eq!(counts["/joint_states"], ticks);
    assert_eq!(counts["/markers"], ticks);
    assert_eq!(counts["/terrain"], 1);
    assert_eq!(counts[ROBOT_DESCRIPTION_TOPIC], 1);
    assert_eq!(summary.attachment_indexes.len(), 1);
    assert_eq!(summary.attachment_indexes[0].name, "robot.urdf");
    assert_eq!(summary.metadata_indexes.len(), 1);
    assert_eq!(last["/tf"], (ticks as u64 - 1) * 20_000_000);
}

#[test]
fn finished_log_has_every_topic_in_order() {
    let dir = std::env::temp_dir().join(format!("hexapod-rec-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("run.mcap");
    write_log(&path, 50, true);
    check(&path, 50);
}

#[test]
fn dropped_recorder_still_leaves_a_valid_file() {
    let dir = std::env::temp_dir().join(format!("hexapod-rec-drop-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("run.mcap");
    write_log(&path, 10, false);
    check(&path, 10);
}

#[test]
fn unwritable_path_is_an_error_naming_it() {
    let model = HexapodModel::phantomx();
    let err = Recorder::create("/nonexistent-dir/run.mcap", &model, URDF, BTreeMap::new())
        .err()
        .expect("must fail");
    assert!(
        err.to_string().contains("/nonexistent-dir/run.mcap"),
        "{err}"
    );
}
