//! `hexapod gait` and user gait tables: trajectories written as CSV / JSON lines, TOML gaits
//! validated with errors that name the problem.

use hexapod::core::gait::{GaitFileError, GaitKind, gait_from_toml_str};
use serde_json::Value;
use std::process::{Command, Output};

fn hexapod(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_hexapod"))
        .args(args)
        .output()
        .expect("hexapod runs")
}

/// The message of the JSON error `hexapod args` fails with.
fn error_message(args: &[&str]) -> String {
    let out = hexapod(args);
    assert!(!out.status.success(), "{args:?} succeeded");
    let err: Value = serde_json::from_slice(&out.stdout).unwrap();
    err["error"]["message"].as_str().unwrap().to_owned()
}

const RIPPLE: &str = r#"
name = "my-ripple"
transition_time = 0.098
[pattern]
lf = "......SS...."
lm = "....SS......"
lr = "..SS........"
rf = "SS.........."
rm = "..........SS"
rr = "........SS.."
"#;

#[test]
fn a_toml_ripple_equals_nukes_ripple() {
    let g = gait_from_toml_str(RIPPLE).unwrap();
    assert_eq!(g.name, "my-ripple");
    assert_eq!(g.gait, GaitKind::Ripple.gait());
    // A wrapping swing run is one run: the same table one step later, RM wrapping.
    let shifted = r#"
name = "shifted"
transition_time = 0.098
[pattern]
lf = ".......SS..."
lm = ".....SS....."
lr = "...SS......."
rf = ".SS........."
rm = "S..........S"
rr = ".........SS."
"#;
    let g = gait_from_toml_str(shifted).unwrap().gait;
    assert_eq!(g.swing_window(hexapod::core::LegId::RM).start, 11);
    assert_eq!(g.swing_window(hexapod::core::LegId::RM).length, 2);
}

fn invalid(text: &str) -> String {
    match gait_from_toml_str(text) {
        Err(e) => e.to_string(),
        Ok(g) => panic!("accepted: {g:?}"),
    }
}

#[test]
fn invalid_user_gaits_are_rejected_naming_the_problem() {
    let cases: [(&str, &str, &str); 9] = [
        (
            "lm = \"....SS......\"",
            "lm = \"....SS...S..\"",
            "lm: the leg swings 2 separate times",
        ),
        (
            "lm = \"....SS......\"",
            "lm = \"............\"",
            "lm: the leg never swings",
        ),
        (
            "lm = \"....SS......\"",
            "lm = \"SSSSSSSSSSSS\"",
            "lm: the leg swings for the whole cycle",
        ),
        (
            "lm = \"....SS......\"",
            "lm = \"....SS.....\"",
            "pattern.lm: 11 steps, but pattern.lf has 12",
        ),
        (
            "lm = \"....SS......\"",
            "lm = \"....SX......\"",
            "pattern.lm: character 'X' at step 5",
        ),
        // LM swinging with LF (its neighbour) at steps 6-7.
        (
            "lm = \"....SS......\"",
            "lm = \"......SS....\"",
            "step 6: adjacent legs lf and lm swing together",
        ),
        (
            "transition_time = 0.098",
            "transition_time = 0",
            "transition_time: 0 s must be finite and positive",
        ),
        (
            "name = \"my-ripple\"",
            "name = \"my-ripple\"\nallow_together = [[\"lf\", \"rr\"]]",
            "lf and rr are not adjacent",
        ),
        (
            "name = \"my-ripple\"",
            "name = \"my-ripple\"\nspeed = 3",
            "unknown field `speed`",
        ),
    ];
    for (from, to, expected) in cases {
        let text = RIPPLE.replace(from, to);
        let msg = invalid(&text);
        assert!(msg.contains(expected), "{to}: `{msg}` lacks `{expected}`");
    }
    // Too few feet down: four legs up at steps 0-1 (all allowed to be together).
    let four_up = r#"
name = "bad"
transition_time = 0.1
allow_together = [["rf", "rm"], ["rm", "rr"], ["lr", "rr"]]
[pattern]
lf = "....SS"
lm = "..SS.."
lr = "SS...."
rf = "SS...."
rm = "SS...."
rr = "SS...."
"#;
    let msg = invalid(four_up);
    assert!(
        msg.contains("gait `bad`: step 0: only 2 feet are down"),
        "{msg}"
    );
    assert!(matches!(
        gait_from_toml_str(four_up),
        Err(GaitFileError::Invalid { .. })
    ));
    // Declared unstable, the same table is accepted.
    let unstable = four_up.replace(
        "allow_together",
        "statically_stable = false\nallow_together",
    );
    assert!(gait_from_toml_str(&unstable).is_ok());
}

#[test]
fn gait_writes_json_lines_with_tripod_groups_and_fixed_stance_feet() {
    let out = hexapod(&[
        "gait",
        "--gait",
        "tripod",
        "--vx",
        "0.05",
        "--duration",
        "2",
        "--format",
        "jsonl",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let lines: Vec<Value> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 201);
    let group_a = ["rf", "lm", "rr"];
    let mut prev: Option<&Value> = None;
    for l in &lines {
        let legs = l["legs"].as_array().unwrap();
        let swinging: Vec<&str> = legs
            .iter()
            .filter(|x| x["phase"] != "stance")
            .map(|x| x["leg"].as_str().unwrap())
            .collect();
        let in_a = swinging.iter().filter(|n| group_a.contains(n)).count();
        assert!(
            in_a == 0 || in_a == swinging.len(),
            "mixed groups: {swinging:?}"
        );
        if let Some(p) = prev {
            for (a, b) in p["legs"].as_array().unwrap().iter().zip(legs) {
                if a["phase"] == "stance" && b["phase"] == "stance" {
                    for k in 0..3 {
                        let d = a["foot_world"][k].as_f64().unwrap()
                            - b["foot_world"][k].as_f64().unwrap();
                        assert!(d.abs() < 1e-9, "stance foot moved {d}");
                    }
                }
            }
        }
        prev = Some(l);
    }
    let last = lines.last().unwrap();
    let x = last["body"]["position"][0].as_f64().unwrap();
    // 190 ticks at 0.05 m/s after a 10-tick ramp at 0.5 m/s² (5, 10, ..., 50 mm/s).
    assert!(
        (x - (190.0 * 0.05 + 55.0 * 0.005) * 0.01).abs() < 1e-12,
        "{x}"
    );
}

#[test]
fn gait_csv_on_the_sine_has_a_header_and_one_row_per_tick() {
    let dir = std::env::temp_dir().join(format!("hexapod-gait-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("walk.csv");
    let out = hexapod(&[
        "gait",
        "--gait",
        "ripple",
        "--vx",
        "0.03",
        "--yaw-rate",
        "0.2",
        "--duration",
        "1",
        "--rate",
        "50",
        "--terrain",
        "sine",
        "--out",
        path.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&path).unwrap();
    let mut rows = text.lines();
    let header: Vec<&str> = rows.next().unwrap().split(',').collect();
    assert_eq!(header.len(), 9 + 6 * 11);
    assert_eq!(header[9], "lf_phase");
    let rows: Vec<&str> = rows.collect();
    assert_eq!(rows.len(), 51);
    for r in &rows {
        assert_eq!(r.split(',').count(), header.len());
    }
    // With the height-only terrain fit (eq 58) the body rides the terrain, level.
    let out = hexapod(&[
        "gait",
        "--vx",
        "0.05",
        "--duration",
        "2",
        "--terrain",
        "sine",
        "--terrain-fit",
        "height_only",
        "--out",
        path.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&path).unwrap();
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(1)
        .map(|r| {
            r.split(',')
                .map(|v| v.parse().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    let z: Vec<f64> = rows.iter().map(|r| r[5]).collect();
    let (lo, hi) = z
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &v| (a.min(v), b.max(v)));
    assert!(hi - lo > 0.001, "body z {lo} .. {hi} follows the terrain");
    assert!(
        rows.iter()
            .all(|r| r[6].abs() < 1e-12 && r[7].abs() < 1e-12),
        "level body"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn gait_errors_are_clear() {
    let dir = std::env::temp_dir().join(format!("hexapod-gait-err-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bad.toml");
    std::fs::write(
        &path,
        RIPPLE.replace("lm = \"....SS......\"", "lm = \"SS..SS......\""),
    )
    .unwrap();
    let out = hexapod(&[
        "gait",
        "--gait-file",
        path.to_str().unwrap(),
        "--vx",
        "0.05",
    ]);
    assert!(!out.status.success());
    let err: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(err["error"]["kind"], "invalid_gait");
    let msg = err["error"]["message"].as_str().unwrap();
    assert!(msg.contains("lm: the leg swings 2 separate times"), "{msg}");
    std::fs::remove_dir_all(&dir).unwrap();

    let msg = error_message(&["gait", "--rate", "5", "--vx", "0.05"]);
    assert!(msg.contains("too slow for gait `tripod`"), "{msg}");
}

#[test]
fn the_step_time_sets_the_cadence_of_the_gait() {
    // RF's lift-offs, in ticks at 100 Hz: a tripod cycle is four steps.
    let lift_offs = |extra: &[&str]| -> Vec<usize> {
        let mut args = vec![
            "gait",
            "--vx",
            "0.05",
            "--duration",
            "3",
            "--format",
            "jsonl",
        ];
        args.extend_from_slice(extra);
        let out = hexapod(&args);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let swinging: Vec<bool> = String::from_utf8_lossy(&out.stdout)
            .lines()
            .map(|l| {
                let v: Value = serde_json::from_str(l).unwrap();
                v["legs"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .any(|x| x["leg"] == "rf" && x["phase"] != "stance")
            })
            .collect();
        (1..swinging.len())
            .filter(|&k| swinging[k] && !swinging[k - 1])
            .collect()
    };
    let nuke = lift_offs(&[]);
    let slow = lift_offs(&["--step-time", "0.15"]);
    assert!((39..=40).contains(&(nuke[2] - nuke[1])), "{nuke:?}");
    assert_eq!(slow[2] - slow[1], 60, "{slow:?}");

    let msg = error_message(&["gait", "--vx", "0.05", "--step-time", "0"]);
    assert!(
        msg.contains("--step-time 0 s: must be finite and positive"),
        "{msg}"
    );
    // 5 ms steps make 10 ms swings: too short for two ticks at 100 Hz.
    let msg = error_message(&["gait", "--vx", "0.05", "--step-time", "0.005"]);
    assert!(msg.contains("too slow for gait `tripod`"), "{msg}");
}
