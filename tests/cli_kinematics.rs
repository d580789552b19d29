//! `hexapod kinematics`: JSON output equal to the library, JSON errors and exit codes; batch
//! mode survives any input line, and huge finite angles give finite feet (not `null`).

use hexapod::core::{HexapodModel, JointAngles, LegId};
use serde_json::Value;
use std::io::Write;
use std::process::{Command, Output, Stdio};

fn hexapod(args: &[&str], stdin: &[u8]) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_hexapod"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn hexapod");
    let mut pipe = child.stdin.take().expect("stdin");
    pipe.write_all(stdin).expect("write stdin");
    drop(pipe);
    child.wait_with_output().expect("hexapod runs")
}

fn json_lines(out: &Output) -> Vec<Value> {
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).expect("every stdout line is JSON"))
        .collect()
}

/// The first JSON line of a run that must have succeeded (its stderr otherwise).
fn first_success(out: &Output) -> Value {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    json_lines(out).swap_remove(0)
}

fn vec3(v: &Value) -> [f64; 3] {
    let a: Vec<f64> = v
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    [a[0], a[1], a[2]]
}

#[test]
fn fk_prints_the_library_result() {
    let out = hexapod(
        &[
            "kinematics",
            "fk",
            "--leg",
            "rr",
            "--joints",
            "0.1,-0.4,1.8",
        ],
        b"",
    );
    let v = &first_success(&out);
    let foot = HexapodModel::phantomx().leg_fk(LegId::RR, &JointAngles::new(0.1, -0.4, 1.8));
    let got = vec3(&v["foot"]);
    for k in 0..3 {
        assert!((got[k] - foot[k]).abs() < 1e-15);
    }
    assert_eq!(v["leg"], "rr");
}

#[test]
fn ik_round_trips_through_fk() {
    let out = hexapod(
        &["kinematics", "ik", "--leg", "lf", "--foot", "0.2,0.16,-0.1"],
        b"",
    );
    let q = vec3(&first_success(&out)["joints"]);
    let p = HexapodModel::phantomx().leg_fk(LegId::LF, &JointAngles::from_array(q));
    assert!((p - nalgebra::Vector3::new(0.2, 0.16, -0.1)).norm() < 1e-12);
}

#[test]
fn unreachable_target_is_a_json_error_and_non_zero_exit() {
    let out = hexapod(&["kinematics", "ik", "--leg", "lf", "--foot", "1,1,0"], b"");
    assert!(!out.status.success());
    let v = &json_lines(&out)[0]["error"];
    assert_eq!(v["kind"], "out_of_reach");
    assert_eq!(v["leg"], "lf");
    assert!(v["distance"].as_f64().unwrap() > v["max"].as_f64().unwrap());
    assert!(String::from_utf8_lossy(&out.stderr).contains("out of reach"));
}

#[test]
fn malformed_arguments_are_named() {
    let out = hexapod(
        &["kinematics", "fk", "--leg", "lf", "--joints", "0.1,abc,0"],
        b"",
    );
    assert!(!out.status.success());
    let v = &json_lines(&out)[0]["error"];
    assert_eq!(v["kind"], "invalid_input");
    assert!(v["message"].as_str().unwrap().contains("`abc`"));
    let out = hexapod(
        &["kinematics", "fk", "--leg", "xx", "--joints", "0,0,0"],
        b"",
    );
    assert!(!out.status.success(), "unknown leg must fail");
    let out = hexapod(
        &[
            "kinematics",
            "fk",
            "--leg",
            "lf",
            "--joints",
            "0,0,0",
            "--urdf",
            "/nonexistent.urdf",
        ],
        b"",
    );
    assert!(!out.status.success());
    assert_eq!(json_lines(&out)[0]["error"]["kind"], "model");
}

#[test]
fn batch_mode_answers_every_line_and_fails_if_any_did() {
    let input = "{\"leg\": \"lm\", \"foot\": [0.0, 0.24, -0.1]}\n\
                 {\"leg\": \"lm\", \"foot\": [0.0, 0.9, -0.1]}\n\
                 not json\n\
                 {\"leg\": \"rf\", \"foot\": [0.2, -0.16, -0.1]}\n";
    let out = hexapod(&["kinematics", "ik", "--batch"], input.as_bytes());
    assert!(!out.status.success());
    let lines = json_lines(&out);
    assert_eq!(lines.len(), 4);
    assert!(lines[0]["joints"].is_array());
    assert_eq!(lines[1]["error"]["kind"], "out_of_reach");
    assert_eq!(lines[2]["error"]["kind"], "invalid_input");
    assert!(
        lines[2]["error"]["message"]
            .as_str()
            .unwrap()
            .contains("line 3")
    );
    assert!(lines[3]["joints"].is_array());
    let ok = hexapod(
        &["kinematics", "fk", "--batch"],
        b"{\"leg\": \"lf\", \"joints\": [0, 0, 0]}\n",
    );
    assert!(ok.status.success());
    assert!((vec3(&json_lines(&ok)[0]["foot"])[2]).abs() < 1e-15);
}

#[test]
fn fk_batch_answers_every_line_even_invalid_utf8() {
    let mut input = Vec::new();
    input.extend(br#"{"leg": "lf", "joints": [0.1, 0.2, 0.3]}"#);
    input.extend(b"\n\xc3\x28 not utf-8\n");
    input.extend(br#"{"leg": "xx", "joints": [0, 0, 0]}"#);
    input.extend(b"\n");
    input.extend(br#"{"leg": "rr", "joints": [0.0, -0.4, 1.8]}"#);
    input.extend(b"\n");
    let out = hexapod(&["kinematics", "fk", "--batch"], &input);
    assert!(!out.status.success(), "failed lines must fail the batch");
    let lines = json_lines(&out);
    assert_eq!(lines.len(), 4, "{lines:?}");
    let model = HexapodModel::phantomx();
    let foot = model.leg_fk(LegId::LF, &JointAngles::new(0.1, 0.2, 0.3));
    assert_eq!(
        lines[0]["foot"],
        serde_json::json!([foot.x, foot.y, foot.z])
    );
    assert_eq!(lines[1]["error"]["line"], 2);
    assert_eq!(lines[1]["error"]["kind"], "invalid_input");
    assert_eq!(
        lines[1]["error"]["message"],
        "line 2: not valid UTF-8 (byte 1)"
    );
    assert_eq!(lines[2]["error"]["line"], 3);
    assert_eq!(lines[3]["leg"], "rr");
    assert!(lines[3]["foot"].is_array());
}

#[test]
fn fk_with_huge_finite_angles_prints_finite_feet() {
    let model = HexapodModel::phantomx();
    for joints in ["1e308,1e308,1e308", "-1e308,-1e308,-1e308"] {
        let out = hexapod(
            &["kinematics", "fk", "--leg", "lm", "--joints", joints],
            b"",
        );
        let v = &first_success(&out);
        let q: Vec<f64> = joints.split(',').map(|s| s.parse().unwrap()).collect();
        let foot = model.leg_fk(LegId::LM, &JointAngles::new(q[0], q[1], q[2]));
        assert!(foot.iter().all(|c| c.is_finite()), "{foot:?}");
        assert_eq!(
            v["foot"],
            serde_json::json!([foot.x, foot.y, foot.z]),
            "{v}"
        );
    }
    let out = hexapod(
        &["kinematics", "fk", "--leg", "lm", "--joints", "1e309,0,0"],
        b"",
    );
    assert!(!out.status.success());
    assert_eq!(json_lines(&out)[0]["error"]["kind"], "invalid_input");
}
