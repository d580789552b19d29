//! Sweeps: spec expansion (grid, list, random draws reproducible by seed), bad specs refused
//! naming the field, resume after a kill, rows independent of the worker count, the
//! summary's numbers.

use hexapod::sweep::{self, Row, RowLog, Summary, SweepPlan};
use serde_json::{Map, Value, json};
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

/// A short walk (0.8 s: 0.2 s standing, then tripod at 50 mm/s) past a 20 mm block.
const BASE: &str = r#"
name = "sweep_walk"
duration = 0.8
seed = 1
[command]
vx = 0.05
start = 0.2
[[obstacles]]
center = [0.2, 0.0, 0.01]
size = [0.1, 0.3, 0.02]
hidden_from_controller = true
"#;

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("hexapod-sweep-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The plan of `spec` (TOML text; `scenario = "base.toml"` is [`BASE`]) in `dir`.
fn plan(dir: &Path, spec: &str) -> Result<SweepPlan, String> {
    std::fs::write(dir.join("base.toml"), BASE).unwrap();
    let path = dir.join("spec.toml");
    std::fs::write(&path, spec).unwrap();
    SweepPlan::load(&path).map_err(|e| e.to_string())
}

fn params(p: &SweepPlan) -> Vec<Vec<(String, toml::Value)>> {
    p.runs
        .iter()
        .map(|r| {
            r.params
                .iter()
                .map(|(f, v)| (f.to_string(), v.clone()))
                .collect()
        })
        .collect()
}

const FOUR_RUNS: &str = r#"
scenario = "base.toml"
[[axis]]
field = "controller.mode"
values = ["stock", "closed_loop"]
[[axis]]
field = "seed"
range = [3, 4]
"#;

#[test]
fn grid_list_and_range_expand_in_order_last_axis_fastest() {
    let dir = temp("grid");
    let p = plan(
        &dir,
        r#"
scenario = "base.toml"
[set]
duration = 0.5
"controller.touchdown.step" = 0.02
[[axis]]
field = "obstacles[0].size[2]"
linspace = [0.01, 0.03]
steps = 3
with = { "obstacles[0].center[2]" = [0.005, 0.01, 0.015] }
[[axis]]
field = "seed"
range = [1, 5]
step = 2
"#,
    )
    .unwrap();
    assert_eq!(p.runs.len(), 9);
    let f = |v: f64| toml::Value::Float(v);
    let i = toml::Value::Integer;
    let got = params(&p);
    assert_eq!(
        got[0],
        vec![
            ("obstacles[0].size[2]".to_owned(), f(0.01)),
            ("obstacles[0].center[2]".to_owned(), f(0.005)),
            ("seed".to_owned(), i(1)),
        ]
    );
    assert_eq!(got[1][2].1, i(3));
    assert_eq!(got[2][2].1, i(5));
    // 0.02 exactly, not 0.019999999999999997.
    assert_eq!(got[4][0].1, f(0.02));
    assert_eq!(got[8][1].1, f(0.015));
    // The values reach the scenario the parser reads.
    let s = p.runs[4].scenario().unwrap();
    assert_eq!(s.obstacles[0].size[2], 0.02);
    assert_eq!(s.obstacles[0].center[2], 0.01);
    assert_eq!(s.seed, 3);
    assert_eq!(s.duration, 0.5);
    assert_eq!(s.controller.touchdown.unwrap().step, 0.02);
    assert_eq!(p.runs[4].seed, 3);
    // Keys are distinct and stable.
    let again = plan(
        &dir,
        &std::fs::read_to_string(dir.join("spec.toml")).unwrap(),
    )
    .unwrap();
    let keys: Vec<&str> = p.runs.iter().map(|r| r.key.as_str()).collect();
    assert_eq!(
        keys,
        again
            .runs
            .iter()
            .map(|r| r.key.as_str())
            .collect::<Vec<_>>()
    );
    let mut unique = keys.clone();
    unique.sort_unstable();
    unique.dedup();
    assert_eq!(unique.len(), 9);
}

#[test]
fn random_draws_are_reproducible_by_seed_and_within_range() {
    let dir = temp("random");
    let spec = |seed: u64| {
        format!(
            "scenario = \"base.toml\"\nseed = {seed}\n[[axis]]\nfield = \"conditions.drift_velocity[0]\"\n\
             uniform = [-0.002, 0.002]\ndraws = 6\n[[axis]]\nfield = \"controller.terrain_offset\"\n\
             uniform = [0.0, 0.01]\ndraws = 2\n"
        )
    };
    // drift_velocity needs its two elements in the base.
    std::fs::write(
        dir.join("base.toml"),
        format!("{BASE}\n[conditions]\ndrift_velocity = [0.0, 0.0]\n"),
    )
    .unwrap();
    let load = |seed| {
        std::fs::write(dir.join("spec.toml"), spec(seed)).unwrap();
        SweepPlan::load(&dir.join("spec.toml")).unwrap()
    };
    let a = load(7);
    let b = load(7);
    let c = load(8);
    assert_eq!(a.runs.len(), 12);
    assert_eq!(params(&a), params(&b));
    assert_ne!(params(&a), params(&c));
    let drift: Vec<f64> = a.axes[0]
        .values
        .iter()
        .map(|v| v.as_float().unwrap())
        .collect();
    assert!(
        drift.iter().all(|v| (-0.002..0.002).contains(v)),
        "{drift:?}"
    );
    let mut distinct = drift.clone();
    distinct.dedup();
    assert_eq!(distinct.len(), 6);
    let s = a.runs[3].scenario().unwrap();
    assert_eq!(s.conditions.drift_velocity[0], drift[1]);
}

#[test]
fn bad_specs_are_refused_naming_the_field() {
    let dir = temp("bad");
    let axis = |body: &str| format!("scenario = \"base.toml\"\n[[axis]]\n{body}\n");
    let cases = [
        // An unknown scenario field: the scenario parser's error, with the axis.
        (
            axis("field = \"obstacles[0].hieght\"\nvalues = [0.01]"),
            vec!["obstacles[0].hieght = 0.01", "unknown field `hieght`"],
        ),
        (
            axis("field = \"controler.mode\"\nvalues = [\"stock\"]"),
            vec!["controler.mode", "unknown field `controler`"],
        ),
        // An index past the end of the array.
        (
            axis("field = \"obstacles[3].size[2]\"\nvalues = [0.01]"),
            vec!["field `obstacles[3].size[2]`: index 3 out of range: `obstacles` has 1 element"],
        ),
        // A value of the wrong type.
        (
            axis("field = \"obstacles[0].size[2]\"\nvalues = [\"tall\"]"),
            vec!["obstacles[0].size[2] = \"tall\"", "invalid type"],
        ),
        (
            axis("field = \"seed\"\nvalues = [1.5]"),
            vec!["seed = 1.5", "invalid type"],
        ),
        // Out of the scenario's range.
        (
            axis("field = \"duration\"\nvalues = [-1.0]"),
            vec!["duration = -1.0", "`duration`", "must be positive"],
        ),
        // An empty axis.
        (
            axis("field = \"seed\"\nvalues = []"),
            vec!["`axis[0]` (field `seed`): has no values"],
        ),
        (
            axis("field = \"seed\"\nlinspace = [0.0, 1.0]\nsteps = 0"),
            vec!["`axis[0]` (field `seed`)", "`steps` = 0"],
        ),
        (
            axis("field = \"seed\"\nrange = [5, 1]"),
            vec!["`axis[0]` (field `seed`)", "first <= last"],
        ),
        (
            axis("field = \"seed\""),
            vec!["`axis[0]` (field `seed`)", "exactly one of"],
        ),
        (
            axis(
                "field = \"obstacles[0].size[2]\"\nvalues = [0.01, 0.02]\nwith = { \"obstacles[0].center[2]\" = [0.005] }",
            ),
            vec![
                "`axis[0].with.\"obstacles[0].center[2]\"`",
                "array of 2 values",
            ],
        ),
        (
            axis("field = \"obstacles..size\"\nvalues = [1]"),
            vec!["`axis[0].field`", "field path `obstacles..size`"],
        ),
        (
            format!(
                "{}[[axis]]\nfield = \"seed\"\nvalues = [2]\n",
                axis("field = \"seed\"\nvalues = [1]")
            ),
            vec!["`axis[1]`: field `seed` is varied twice"],
        ),
        (
            axis("field = \"seed\"\nvalues = [1]\ncount = 3"),
            vec!["unknown field `count`"],
        ),
        (
            "scenario = \"no_such_scenario\"\n".to_owned(),
            vec!["no_such_scenario", "no shipped scenario"],
        ),
    ];
    for (spec, needles) in cases {
        let e = plan(&dir, &spec).unwrap_err();
        for n in needles {
            assert!(e.contains(n), "error for\n{spec}\nis `{e}`, without `{n}`");
        }
    }
}

fn rows_text(dir: &Path) -> String {
    std::fs::read_to_string(dir.join(sweep::rows::ROWS_FILE)).unwrap()
}

#[test]
fn a_killed_sweep_resumes_where_it_stopped_and_rows_do_not_depend_on_jobs() {
    let dir = temp("resume");
    let p = plan(&dir, FOUR_RUNS).unwrap();
    let never = AtomicBool::new(false);
    let whole = dir.join("whole");
    let o = sweep::run_local(&p, &whole, 1, &never, &|_, _| {}).unwrap();
    assert_eq!((o.runs, o.resumed, o.ran, o.interrupted), (4, 0, 4, false));
    let done = sweep::finish(&p, &whole).unwrap();
    assert_eq!(done.rows.len(), 4);
    assert!(
        done.rows
            .iter()
            .all(|r| r.error.is_none() && r.metric("distance").unwrap() > 0.0)
    );

    // Two workers: the same rows (the file order may differ; the CSV is in run order).
    let two = dir.join("two");
    sweep::run_local(&p, &two, 2, &never, &|_, _| {}).unwrap();
    sweep::finish(&p, &two).unwrap();
    let csv = |d: &Path| std::fs::read_to_string(d.join(sweep::rows::CSV_FILE)).unwrap();
    assert_eq!(csv(&whole), csv(&two));

    // A kill after two rows and half of the third.
    let killed = dir.join("killed");
    std::fs::create_dir_all(&killed).unwrap();
    let text = rows_text(&whole);
    let lines: Vec<&str> = text.lines().collect();
    let partial = format!(
        "{}\n{}\n{}",
        lines[0],
        lines[1],
        &lines[2][..lines[2].len() / 2]
    );
    std::fs::write(killed.join(sweep::rows::ROWS_FILE), partial).unwrap();
    let o = sweep::run_local(&p, &killed, 2, &never, &|_, _| {}).unwrap();
    assert_eq!((o.resumed, o.ran, o.interrupted), (2, 2, false));
    let text = rows_text(&killed);
    assert_eq!(text.lines().count(), 4, "{text}");
    assert!(text.ends_with('\n'));
    sweep::finish(&p, &killed).unwrap();
    assert_eq!(csv(&whole), csv(&killed));

    // Nothing is left to run; an interrupt before the start runs nothing and writes nothing.
    let o = sweep::run_local(&p, &killed, 2, &never, &|_, _| {}).unwrap();
    assert_eq!((o.resumed, o.ran), (4, 0));
    let fresh = dir.join("interrupted");
    let o = sweep::run_local(&p, &fresh, 2, &AtomicBool::new(true), &|_, _| {}).unwrap();
    assert_eq!((o.ran, o.interrupted), (0, true));
    assert_eq!(rows_text(&fresh), "");

    // A changed spec (another seed range) is refused on these rows, naming the run.
    let changed = plan(&dir, &FOUR_RUNS.replace("[3, 4]", "[3, 5]")).unwrap();
    let e = RowLog::open(&changed, &whole).unwrap_err().to_string();
    // Runs 0 and 1 (stock, seeds 3 and 4) are the same in both; run 2 is not.
    assert!(
        e.contains("rows.jsonl: line 3: run 2 has key")
            && e.contains("the spec or its base scenario changed"),
        "{e}"
    );
    let e = sweep::finish(&changed, &whole).unwrap_err().to_string();
    assert!(e.contains("changed"), "{e}");
    // So is a line that is not a row.
    std::fs::write(fresh.join(sweep::rows::ROWS_FILE), "{\"run\": 0}\n").unwrap();
    let e = RowLog::open(&p, &fresh).unwrap_err().to_string();
    assert!(e.contains("line 1: not a row"), "{e}");
}

#[test]
fn a_run_payload_gives_the_same_row_as_the_run() {
    let dir = temp("payload");
    let p = plan(&dir, FOUR_RUNS).unwrap();
    let run = &p.runs[3];
    let back = sweep::SweepRun::from_payload(&run.to_payload()).unwrap();
    assert_eq!(back.key, run.key);
    assert_eq!(back.params, run.params);
    let never = AtomicBool::new(false);
    let a = sweep::run_row(run, &never).unwrap();
    let b = sweep::run_row(&back, &never).unwrap();
    assert_eq!(a.to_line(), b.to_line());
    assert!(!a.to_line().contains("real_time_factor"));
    assert!(
        sweep::SweepRun::from_payload("{}")
            .unwrap_err()
            .contains("not a sweep run payload")
    );
}

/// A row of `run` with the given falls, tilt (rad) and oversteps.
fn row(run: usize, mode: &str, height: f64, falls: u32, tilt: f64, oversteps: u32) -> Row {
    let mut params = Map::new();
    params.insert("controller.mode".into(), json!(mode));
    params.insert("obstacles[0].size[2]".into(), json!(height));
    let metrics = json!({"falls": falls, "tilt_max": tilt, "oversteps": oversteps,
        "hanging_legs": 1, "distance_ratio": 0.5});
    Row {
        run,
        key: String::new(),
        seed: 1,
        params,
        metrics: match metrics {
            Value::Object(m) => Some(m),
            _ => None,
        },
        error: None,
    }
}

#[test]
fn summary_pools_runs_per_value_and_controller() {
    let dir = temp("summary");
    let p = plan(
        &dir,
        "scenario = \"base.toml\"\n[[axis]]\nfield = \"controller.mode\"\nvalues = [\"stock\", \"closed_loop\"]\n\
         [[axis]]\nfield = \"obstacles[0].size[2]\"\nvalues = [0.01, 0.03]\n[[axis]]\nfield = \"seed\"\nrange = [1, 2]\n",
    )
    .unwrap();
    let mut rows = vec![
        row(0, "stock", 0.01, 0, 0.1, 2),
        row(1, "stock", 0.01, 0, 0.3, 4),
        row(2, "stock", 0.03, 2, 0.6, 6),
        row(3, "stock", 0.03, 0, 0.2, 0),
        row(4, "closed_loop", 0.01, 0, 0.1, 0),
        row(5, "closed_loop", 0.01, 0, 0.1, 0),
        row(6, "closed_loop", 0.03, 0, 0.2, 1),
    ];
    let mut failed = row(7, "closed_loop", 0.03, 0, 0.0, 0);
    failed.metrics = None;
    failed.error = Some("simulator: blew up".into());
    rows.push(failed);
    let s = Summary::of(&p, &rows);
    assert_eq!(s.series.as_deref(), Some("controller.mode"));
    // One table: the height (the seed is the replicate, the mode the series).
    assert_eq!(s.tables.len(), 1);
    let t = &s.tables[0];
    assert_eq!(
        (t.field.as_str(), t.numeric, t.lines.len()),
        ("obstacles[0].size[2]", true, 4)
    );
    let stock_high = &t.lines[2];
    assert_eq!(
        (stock_high.value.clone(), stock_high.series.clone()),
        (json!(0.03), Some(json!("stock")))
    );
    let st = stock_high.stats;
    assert_eq!((st.runs, st.failed, st.fell), (2, 0, 1));
    assert!((st.fall_rate() - 0.5).abs() < 1e-12);
    assert!((st.falls_mean - 1.0).abs() < 1e-12);
    assert!((st.tilt_max_mean - 0.4).abs() < 1e-12 && st.tilt_max_worst == 0.6);
    assert!((st.oversteps_mean - 3.0).abs() < 1e-12);
    let cl_high = t.lines[3].stats;
    assert_eq!((cl_high.runs, cl_high.failed, cl_high.fell), (2, 1, 0));
    assert!((cl_high.tilt_max_mean - 0.2).abs() < 1e-12);
    let overall_stock = s.overall[0].stats;
    assert_eq!((overall_stock.runs, overall_stock.fell), (4, 1));
    assert!((overall_stock.oversteps_mean - 3.0).abs() < 1e-12);
    let md = s.markdown();
    assert!(md.contains("8 of 8 runs have a row."), "{md}");
    assert!(md.contains("## By `obstacles[0].size[2]`"), "{md}");
    assert!(
        md.contains(
            "| 0.03 | stock | 2 | 0 | 1 (50 %) | 1.00 | 22.92° | 34.38° | 3.00 | 1.00 | 0.500 |"
        ),
        "{md}"
    );
    assert!(
        md.contains("| 0.03 | closed_loop | 2 | 1 | 0 (0 %) |"),
        "{md}"
    );
    let unfinished = Summary::of(&p, &rows[..3]).markdown();
    assert!(
        unfinished.contains("3 of 8 runs have a row (the sweep is unfinished"),
        "{unfinished}"
    );
}

/// The plan of `scenarios/sweeps/<name>.toml`.
fn shipped_sweep(name: &str) -> SweepPlan {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/sweeps");
    SweepPlan::load(&dir.join(format!("{name}.toml"))).unwrap()
}

#[test]
fn the_shipped_example_sweep_is_a_thousand_valid_runs() {
    let p = shipped_sweep("obstacle_height");
    assert_eq!(p.runs.len(), 1000);
    let last = p.runs[999].scenario().unwrap();
    assert_eq!(
        last.controller.mode,
        hexapod::scenario::ControllerMode::ClosedLoop
    );
    assert_eq!(
        (last.obstacles[0].size[2], last.obstacles[0].center[2]),
        (0.05, 0.025)
    );
    assert_eq!(
        (last.obstacles[0].center[0], last.seed, last.duration),
        (0.46, 20, 9.0)
    );
}

#[test]
fn the_shipped_cadence_sweep_varies_the_gait_step_time() {
    let p = shipped_sweep("cadence");
    assert_eq!(p.runs.len(), 100);
    for run in &p.runs {
        run.scenario().unwrap().build().unwrap();
    }
    let last = p.runs[99].scenario().unwrap().build().unwrap();
    assert_eq!(
        last.scenario.controller.mode,
        hexapod::scenario::ControllerMode::ClosedLoop
    );
    assert_eq!(last.walk.gait.transition_time(), 0.196);
    assert_eq!(last.scenario.seed, 10);
}
