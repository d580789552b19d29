//! `docs/results.md` and its figures: the metrics tables per experiment and controller, the
//! per-seed tables, the femur traces (Fig. 16), the body inclination through the ramp
//! interface (Fig. 8) and model vs simulated torques (Fig. 12).

use super::{MODES, PaperConfig, PaperResults, RunRecord, Stat};
use crate::cli::plot::{Line, Panel, plot_panels};
use crate::scenario::{ConditionsSpec, ControllerMode};
use hexapod_core::LegId;
use hexapod_core::terrain::TerrainDesc;
use plotters::style::RGBColor;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Stock controller colour (the paper's blue).
const STOCK: RGBColor = RGBColor(31, 119, 180);
/// Closed-loop colour (the paper's red).
const CLOSED: RGBColor = RGBColor(214, 39, 40);
/// Colour of the compliant stance-force model in Fig. 12.
const COMPLIANT: RGBColor = RGBColor(44, 160, 44);
/// Colour of the servo-deflection model in Fig. 12.
const DEFLECTION: RGBColor = RGBColor(148, 103, 189);

/// The files a report consists of.
#[derive(Debug, Clone, PartialEq)]
pub struct ReportFiles {
    /// The Markdown report.
    pub markdown: PathBuf,
    /// The figures (SVG).
    pub figures: Vec<PathBuf>,
}

/// Figure file names, relative to the report's directory.
const FIG16: &str = "results/fig16_femur.svg";
const FIG8: &str = "results/fig8_ramp_inclination.svg";
const FIG12: &str = "results/fig12_torques.svg";

fn color(mode: ControllerMode) -> RGBColor {
    match mode {
        ControllerMode::Stock => STOCK,
        ControllerMode::ClosedLoop => CLOSED,
    }
}

fn label(mode: ControllerMode) -> &'static str {
    match mode {
        ControllerMode::Stock => "stock (open loop)",
        ControllerMode::ClosedLoop => "closed loop (Algorithm 1)",
    }
}

/// The run of experiment `name` with `mode` and the first seed (the one the figures show).
fn figure_run<'a>(
    results: &'a PaperResults,
    name: &str,
    mode: ControllerMode,
) -> Option<&'a RunRecord> {
    let e = results.experiments.iter().position(|(n, _)| n == name)?;
    let seed = *results.seeds.first()?;
    results
        .runs
        .iter()
        .find(|r| r.experiment == e && r.mode == mode && r.seed == seed)
}

/// Start line x of a ramp terrain along world x (m), if the scenario has one.
fn ramp_start(config: &PaperConfig, name: &str) -> Option<f64> {
    let e = config.experiments.iter().find(|e| e.name == name)?;
    match &e.scenario.terrain {
        TerrainDesc::Ramp(r) => Some(r.start[0]),
        _ => None,
    }
}

fn femur_figure(results: &PaperResults) -> Vec<Panel> {
    [LegId::RF, LegId::RM]
        .into_iter()
        .map(|leg| Panel {
            title: format!(
                "obstacle course, seed {}: {} femur angle",
                results.seeds.first().copied().unwrap_or(0),
                leg.name().to_uppercase()
            ),
            x_desc: "t (s)".to_owned(),
            y_desc: "femur angle (deg)".to_owned(),
            lines: MODES
                .iter()
                .filter_map(|&mode| {
                    let r = figure_run(results, "obstacle", mode)?;
                    Some(Line {
                        label: label(mode).to_owned(),
                        color: color(mode),
                        points: r
                            .trace
                            .time
                            .iter()
                            .zip(&r.trace.femur)
                            .map(|(t, f)| (*t, f[leg.index()].to_degrees()))
                            .collect(),
                    })
                })
                .collect(),
            markers: Vec::new(),
        })
        .collect()
}

fn ramp_figure(results: &PaperResults, marker: Option<f64>) -> Vec<Panel> {
    let angle = |name: &'static str, pick: fn(&super::RunTrace, usize) -> f64| Panel {
        title: format!(
            "ramp climb, seed {}: body {name} through the interface (dashed: ramp start)",
            results.seeds.first().copied().unwrap_or(0)
        ),
        x_desc: "true body x (mm)".to_owned(),
        y_desc: format!("{name} (deg)"),
        lines: MODES
            .iter()
            .filter_map(|&mode| {
                let r = figure_run(results, "ramp", mode)?;
                Some(Line {
                    label: label(mode).to_owned(),
                    color: color(mode),
                    points: (0..r.trace.time.len())
                        .map(|k| (r.trace.body_x[k] * 1e3, pick(&r.trace, k).to_degrees()))
                        .collect(),
                })
            })
            .collect(),
        markers: marker.map(|x| x * 1e3).into_iter().collect(),
    };
    vec![
        angle("pitch", |t, k| t.pitch[k]),
        angle("roll", |t, k| t.roll[k]),
        angle("tilt", |t, k| t.tilt[k]),
    ]
}

fn torque_figure(results: &PaperResults) -> Vec<Panel> {
    let c = &results.torque;
    ["coxa", "femur", "tibia"]
        .iter()
        .enumerate()
        .map(|(j, joint)| Panel {
            title: format!(
                "flat walk: right-front {joint} torque (RMS error: (53) {:.3}, compliant {:.3}, \
                 deflection {:.3} N·m)",
                c.paper.rms_error[j], c.compliant.rms_error[j], c.deflection.rms_error[j]
            ),
            x_desc: "t (s)".to_owned(),
            y_desc: "torque (N·m)".to_owned(),
            lines: vec![
                Line {
                    label: "simulated (servo output)".to_owned(),
                    color: STOCK,
                    points: c.time.iter().zip(&c.sim).map(|(t, s)| (*t, s[j])).collect(),
                },
                Line {
                    label: "dynamic model (53)".to_owned(),
                    color: CLOSED,
                    points: c
                        .time
                        .iter()
                        .zip(&c.model)
                        .map(|(t, m)| (*t, m[j]))
                        .collect(),
                },
                Line {
                    label: "compliant legs, pinned feet".to_owned(),
                    color: COMPLIANT,
                    points: c
                        .time
                        .iter()
                        .zip(&c.compliant_model)
                        .map(|(t, m)| (*t, m[j]))
                        .collect(),
                },
                Line {
                    label: "servo law at the measured deflection".to_owned(),
                    color: DEFLECTION,
                    points: c
                        .time
                        .iter()
                        .zip(&c.deflection_model)
                        .map(|(t, m)| (*t, m[j]))
                        .collect(),
                },
            ],
            markers: Vec::new(),
        })
        .collect()
}

/// Writes `results.md` and the figures under `dir`.
///
/// # Errors
/// A message naming the file that could not be written.
pub fn write(
    results: &PaperResults,
    config: &PaperConfig,
    dir: &Path,
) -> Result<ReportFiles, String> {
    std::fs::create_dir_all(dir.join("results")).map_err(|e| format!("{}: {e}", dir.display()))?;
    let figures = [
        (FIG16, femur_figure(results)),
        (FIG8, ramp_figure(results, ramp_start(config, "ramp"))),
        (FIG12, torque_figure(results)),
    ];
    let mut paths = Vec::new();
    for (name, panels) in &figures {
        let path = dir.join(name);
        plot_panels(&path, panels, 280).map_err(|e| format!("{}: {e}", path.display()))?;
        paths.push(path);
    }
    let markdown = dir.join("results.md");
    std::fs::write(&markdown, self::markdown(results, config))
        .map_err(|e| format!("{}: {e}", markdown.display()))?;
    Ok(ReportFiles {
        markdown,
        figures: paths,
    })
}

/// `HeightOnly` → `height_only` (the scenario file's spelling of a unit enum's Debug name).
fn snake_case(name: &str) -> String {
    let mut out = String::new();
    for (k, c) in name.chars().enumerate() {
        if c.is_uppercase() && k > 0 {
            out.push('_');
        }
        out.extend(c.to_lowercase());
    }
    out
}

/// The non-zero entries of a `[conditions]` table, in words (SI units).
fn describe_conditions(c: &ConditionsSpec) -> String {
    let mut parts = Vec::new();
    if c.drift_velocity != [0.0, 0.0] {
        parts.push(format!("drift_velocity = {:?} m/s", c.drift_velocity));
    }
    for (name, v, unit) in [
        ("drift_yaw_rate", c.drift_yaw_rate, "rad/s"),
        ("ramp_start_error", c.ramp_start_error, "m"),
        ("ramp_angle_error", c.ramp_angle_error, "rad"),
    ] {
        if v != 0.0 {
            parts.push(format!("{name} = {v} {unit}"));
        }
    }
    let r = &c.random;
    for (name, v, unit) in [
        ("drift_speed", r.drift_speed, "m/s"),
        ("drift_heading", r.drift_heading, "rad"),
        ("drift_yaw_rate", r.drift_yaw_rate, "rad/s"),
        ("terrain_offset", r.terrain_offset, "m"),
        ("ramp_start_error", r.ramp_start_error, "m"),
        ("ramp_angle_error", r.ramp_angle_error, "rad"),
        ("obstacle_shift_x", r.obstacle_shift_x, "m"),
        ("obstacle_shift_y", r.obstacle_shift_y, "m"),
    ] {
        if v != [0.0, 0.0] {
            parts.push(format!(
                "{name} uniform in [{:.4}, {:.4}] {unit}",
                v[0], v[1]
            ));
        }
    }
    if parts.is_empty() {
        "none".to_owned()
    } else {
        parts.join(", ")
    }
}

fn deg(v: f64) -> f64 {
    v.to_degrees()
}

/// One summary row: the metric's mean and worst for both controllers.
fn row(out: &mut String, name: &str, stats: [Stat; 2], scale: f64, digits: usize) {
    let _ = writeln!(
        out,
        "| {name} | {:.digits$} | {:.digits$} | {:.digits$} | {:.digits$} |",
        stats[0].mean * scale,
        stats[0].worst * scale,
        stats[1].mean * scale,
        stats[1].worst * scale,
    );
}

/// The Markdown text of the report.
pub fn markdown(results: &PaperResults, config: &PaperConfig) -> String {
    let mut out = String::new();
    let seeds = &results.seeds;
    let _ = writeln!(
        out,
        "# Results: the paper's experiments in simulation\n\n\
         Generated by `hexapod experiment paper --seeds {n}{bus} --out docs` (seeds {first}..={last}); do not \
         edit by hand. Each experiment runs with the stock open-loop controller (NUKE-like, \
         feet go to the planned endpoints) and with the closed loop of Algorithm 1 (§IV: \
         lowering legs stop at sensed touchdown, keep lowering until they find the ground). \
         The seed draws the adverse conditions of the run (odometry drift, obstacle position; \
         `[conditions]` in the scenario) and the servo load noise, so every seed is a different \
         run; both controllers see the same conditions for a seed. A run ends when the body has \
         passed the experiment's goal (the traversal is complete; both controllers are compared \
         over the same path) or at the time limit. Simulator: rapier, 1 kHz \
         physics, AX-12A servo model, 50 Hz control (`hexapod-sim`).\n",
        n = seeds.len(),
        bus = if config.over_bus { " --over-bus" } else { "" },
        first = seeds.first().copied().unwrap_or(0),
        last = seeds.last().copied().unwrap_or(0),
    );
    let _ = writeln!(
        out,
        "Metrics (`hexapod::runtime::Metrics`, from the simulator's truth): **falls** (tilt over \
         30° or body contact), **tilt** of the body z axis from vertical (max and RMS over the \
         run), **hanging legs** (a touchdown after which the foot is not on the ground one tick \
         into its push), **oversteps** (swings in which the foot is pushed more than 5 mm into \
         the ground), touchdowns, planar **distance** travelled and commanded. Per run; mean \
         and worst over the seeds (worst: largest, smallest for distances).\n"
    );
    for (e, (name, title)) in results.experiments.iter().enumerate() {
        let spec = config.experiments.iter().find(|x| &x.name == name);
        let _ = writeln!(out, "## {title}\n");
        if let Some(x) = spec {
            let s = &x.scenario;
            let _ = writeln!(
                out,
                "Scenario `{}` ({}): {:.0} s, {} gait at {:.0} mm/s, terrain fit `{}`. \
                 Conditions: {}.\n",
                s.name,
                s.description,
                config.duration.unwrap_or(s.duration),
                s.command.gait.name(),
                s.command.vx * 1e3,
                snake_case(&format!("{:?}", s.controller.terrain_fit)),
                describe_conditions(&s.conditions),
            );
        }
        let sums: Vec<_> = MODES
            .iter()
            .filter_map(|m| {
                results
                    .summaries
                    .iter()
                    .find(|s| s.experiment == e && s.mode == *m)
            })
            .collect();
        if let [st, cl] = sums[..] {
            let _ = writeln!(
                out,
                "| metric (per run) | stock mean | stock worst | closed loop mean | closed loop worst |\n\
                 |---|---|---|---|---|"
            );
            row(&mut out, "falls", [st.falls, cl.falls], 1.0, 1);
            row(
                &mut out,
                "tilt max (deg)",
                [st.tilt_max, cl.tilt_max],
                deg(1.0),
                2,
            );
            row(
                &mut out,
                "tilt RMS (deg)",
                [st.tilt_rms, cl.tilt_rms],
                deg(1.0),
                2,
            );
            row(
                &mut out,
                "hanging legs",
                [st.hanging_legs, cl.hanging_legs],
                1.0,
                1,
            );
            row(&mut out, "oversteps", [st.oversteps, cl.oversteps], 1.0, 1);
            row(
                &mut out,
                "touchdowns",
                [st.touchdowns, cl.touchdowns],
                1.0,
                1,
            );
            row(
                &mut out,
                "distance travelled (mm)",
                [st.distance, cl.distance],
                1e3,
                1,
            );
            row(
                &mut out,
                "distance commanded (mm)",
                [st.commanded_distance, cl.commanded_distance],
                1e3,
                1,
            );
            row(
                &mut out,
                "travelled / commanded",
                [st.distance_ratio, cl.distance_ratio],
                1.0,
                3,
            );
            if let Some(goal) = spec.and_then(|x| x.goal_x) {
                let _ = writeln!(
                    out,
                    "| traversal completed (body past x = {:.0} mm) | {} of {} | | {} of {} | |",
                    goal * 1e3,
                    st.completed,
                    st.runs,
                    cl.completed,
                    cl.runs
                );
                let time = |s: &super::ExperimentSummary| {
                    if s.completed == 0 {
                        "— | —".to_owned()
                    } else {
                        format!("{:.1} | {:.1}", s.time_to_goal.mean, s.time_to_goal.worst)
                    }
                };
                let _ = writeln!(
                    out,
                    "| time to the goal (s) | {} | {} |",
                    time(st),
                    time(cl)
                );
            }
            out.push('\n');
        }
        let _ = writeln!(
            out,
            "Per seed (drift: speed of the estimate error in mm/s and its heading in degrees; \
             yaw drift in deg/s; obstacle shift in mm; the last three columns are the closed \
             loop's touchdown events, zero for stock):\n\n\
             | seed | drift | yaw drift | obstacle shift | controller | falls | tilt max (deg) | \
             tilt RMS (deg) | hanging legs | oversteps | touchdowns | distance (mm) | \
             travelled / commanded | goal at (s) | sensed early / on time / late | lowering steps | \
             not found / stalled |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
        );
        for r in results.runs.iter().filter(|r| r.experiment == e) {
            let c = &r.conditions;
            let m = &r.metrics;
            let v = c.drift_velocity;
            let _ = writeln!(
                out,
                "| {} | {:.2} @ {:.0}° | {:.3} | ({:.0}, {:.0}) | {} | {} | {:.2} | {:.2} | {} | {} | {} | {:.1} | {:.3} | {} | {} / {} / {} | {} | {} / {} |",
                r.seed,
                v[0].hypot(v[1]) * 1e3,
                v[1].atan2(v[0]).to_degrees(),
                c.drift_yaw_rate.to_degrees(),
                c.obstacle_shift[0] * 1e3,
                c.obstacle_shift[1] * 1e3,
                r.mode.name(),
                m.falls,
                deg(m.tilt_max),
                deg(r.tilt_rms),
                m.hanging_legs,
                m.oversteps,
                m.touchdowns,
                m.distance * 1e3,
                m.distance_ratio,
                r.time_to_goal
                    .map_or("not reached".to_owned(), |t| format!("{t:.1}")),
                r.touchdown.early,
                r.touchdown.on_time,
                r.touchdown.late,
                r.touchdown.steps,
                r.touchdown.not_found,
                r.touchdown.stalled,
            );
        }
        out.push('\n');
        over_bus_table(&mut out, results, e);
    }
    detection_table(&mut out, results);
    let t = &results.torque;
    let _ = writeln!(
        out,
        "## Model vs simulated torques (§III-B, Fig. 12)\n\n\
         Flat walk (`{}`, stock controller, seed {}): the dynamic model's torques for the \
         controller's stance set, evaluated each tick for the measured state, against the \
         simulated servos' output torque at the same instant, right-front leg, {} samples from \
         the walk command on, with three stance-force models \
         (`hexapod_core::dynamics::StanceForces`). **(53)**, the paper's: the statically \
         indeterminate stance resolved by minimum-norm contact forces, without friction. \
         **Compliant** (beyond the paper, `dynamics/compliance.rs`): every servo a spring of \
         {:.2} N·m/rad (the AX-12A's compliance slope 32: 1.5 N·m over 32 ticks), each stance \
         foot pinned where its goal put it as it landed and deflected by how the goals moved \
         since, the forces of least compliance energy that carry the body; it predicts the \
         friction the springy legs lock into the feet, which loads the tibia most (its lever \
         arm is the leg's height; `tests/standing_torque.rs`). (53) and compliant use the \
         controller's stance set and no joint accelerations, so the swing phases, lift-off and \
         the landing ticks (a foot that touched before the schedule's stance) bound their \
         correlation. **Deflection** (beyond the paper, `dynamics/deflection.rs`): every \
         servo's own torque law, the AX-12A compliance law (margin 1 tick, slope 32, punch 32: \
         the factory control table) of its goal minus its measured angle in ticks on the motor's \
         speed–torque line (1.5 N·m stall, 59 rpm no load: the e-Manual), minus its back-EMF \
         braking of the measured speed; it follows lift-off and landing as the deflection builds \
         up and the swing's accelerations the 1 kHz servo loop imposes. It estimates the torque \
         from the servo's state (the deflection the measured angles show) rather than \
         predicting it from the dynamics; its residual is the goal's rounding, the speed's \
         resolution and the 1 ms the servo's drive is held.\n\n\
         | joint | RMS simulated torque (N·m) | RMS error (53) (N·m) | RMS error compliant (N·m) | RMS error deflection (N·m) | correlation (53) | correlation compliant | correlation deflection |\n|---|---|---|---|---|---|---|---|",
        config.walk.name,
        config.walk.seed,
        t.samples,
        hexapod_core::servo::ax12::FACTORY_STIFFNESS
    );
    for (j, joint) in ["coxa", "femur", "tibia"].iter().enumerate() {
        let _ = writeln!(
            out,
            "| RF {joint} | {:.3} | {:.3} | {:.3} | {:.3} | {:.2} | {:.2} | {:.2} |",
            t.sim_rms[j],
            t.paper.rms_error[j],
            t.compliant.rms_error[j],
            t.deflection.rms_error[j],
            t.paper.correlation[j],
            t.compliant.correlation[j],
            t.deflection.correlation[j]
        );
    }
    out.push('\n');
    let _ = writeln!(
        out,
        "## Figures\n\n\
         Right-front and right-middle femur angle on the obstacle course, stock (blue) vs closed \
         loop (red), first seed (the paper's Fig. 16):\n\n![Fig. 16]({FIG16})\n\n\
         Body inclination through the ramp interface, stock vs closed loop, first seed (the \
         paper's Fig. 8 and §V-B):\n\n![Fig. 8]({FIG8})\n\n\
         Model vs simulated torques of the right-front leg during the flat walk (the paper's \
         Fig. 12):\n\n![Fig. 12]({FIG12})\n"
    );
    out.push_str(&acceptance(results));
    out
}

/// Touchdown detection as a classifier against the simulator's truth, per experiment and
/// controller ([`super::DetectionScore`]).
fn detection_table(out: &mut String, results: &PaperResults) {
    let _ = writeln!(
        out,
        "## Touchdown detection against the simulator's truth\n\n\
         Each leg's touchdown decision scored as a classifier (`src/experiment/detection.rs`), \
         over all seeds. A sample is one leg in one control tick of its decision window: the \
         lowering half of its swing (progress ≥ {:.1}; the closed loop's searching and holding \
         happen there too) and the tick it lands. The prediction is whether the controller \
         treats the foot as grounded after the tick (closed loop: its contact estimate, also in \
         the tick the gait lands the leg, which is the hold except that one tick of strong \
         upright load says a lowering foot touches before the hold is decided, a horizontal load over the side force says \
         it touches an obstacle's side, and a held foot measured more than the arrival band \
         above its hold point does not yet touch; stock: from the scheduled landing on, it \
         senses nothing). The truth is whether the ground carries the foot (the simulator's foot \
         contact with a positive normal force; within 1 mm of a surface but unloaded is not \
         touched down) at the instant of the measurement the tick decided on. Accuracy = correct samples / samples; false-contact rate = free \
         samples declared grounded / free samples; missed-contact rate = contact samples not \
         yet declared / contact samples; *a link touched*: the share of the false contacts in \
         which a coxa, femur or tibia of the leg touched the terrain or an obstacle (the foot \
         free, the leg loaded through its shin or thigh). Per touchdown (one window): latency = first tick \
         declared grounded − first tick of true contact (ticks at the control rate; negative: \
         declared before the foot touched; the mean is over the touchdowns declared in their \
         window); *false* touchdowns were declared before the foot \
         touched (or it never did: a hanging landing), *missed* ones touched but were only \
         taken as grounded at the landing, unsensed.\n\n\
         | experiment | controller | samples | accuracy | false-contact rate | a link touched | missed-contact rate | touchdowns | touched in window | mean latency (ticks) | max latency (ticks) | false touchdowns | missed touchdowns |\n\
         |---|---|---|---|---|---|---|---|---|---|---|---|---|",
        super::WINDOW_START
    );
    detection_rows(out, results, |s| {
        let d = &s.detection;
        format!(
            "{} | {:.2} % | {:.1} % | {:.0} % | {:.1} % | {} | {} | {:.2} | {} | {} | {}",
            d.samples,
            100.0 * d.accuracy(),
            100.0 * d.false_contact_rate(),
            100.0 * d.false_contact_link_share(),
            100.0 * d.missed_contact_rate(),
            d.events,
            d.touched,
            d.mean_latency(),
            d.latency_max,
            d.false_events,
            d.missed_events,
        )
    });
    let _ = writeln!(
        out,
        "\nThe wrong samples by cause (counts over all seeds). False contacts: *a link touched* \
         (the leg loaded through its shin or thigh, the foot free) or *other*. Missed contacts, \
         each counted under the first cause that applies: *sideways*, the contact force on the \
         foot pointed more sideways than up (a foot against an obstacle's side or edge: the \
         load a leg senses there is not support); *after a release*, the controller had sensed \
         the foot in this window and released it; *first tick*, the first tick of a contact, \
         whose measurement shows a contact at most one control period old; *later*, a contact \
         that had lasted a tick or more without being sensed.\n\n\
         | experiment | controller | wrong samples | false: a link touched | false: other | missed: sideways | missed: after a release | missed: first tick | missed: later |\n\
         |---|---|---|---|---|---|---|---|---|"
    );
    detection_rows(out, results, |s| {
        let d = &s.detection;
        format!(
            "{} | {} | {} | {} | {} | {} | {}",
            d.false_contact + d.missed_contact,
            d.false_contact_link,
            d.false_contact - d.false_contact_link,
            d.missed_sideways,
            d.missed_after_release,
            d.missed_onset,
            d.missed_later(),
        )
    });
    brief_score_table(
        out,
        results,
        "The same decisions against the *support truth*: whether the environment carries the \
         leg, by its foot or by a link, at the same instant (the foot loaded or a coxa, femur \
         or tibia touching, and the total contact force on foot and links pointing more up \
         than sideways). A load sensor tells a leg carried from one in the air, but not by \
         which of its links nor against which face: a foot pressed against an obstacle's side \
         is in contact yet not carried, and a shin resting on an edge carries the leg while \
         its foot hangs. This table is beside the one above, not in its place.",
        |s| &s.support_detection,
    );
    brief_score_table(
        out,
        results,
        "The holds against the foot truth: the closed loop's decision to stop the leg \
         (`FootContact::Held`), which the motion follows, as the prediction instead of the \
         contact estimate. It waits for the plain test where the estimate takes one tick of \
         strong upright load (a foot held on an edge at its first tick slides off in stance), \
         and it holds a leg whose shin carries it while its foot hangs.",
        |s| &s.hold_detection,
    );
    out.push('\n');
}

/// A paragraph `intro`, then per experiment and controller the accuracy, error rates, wrong
/// samples and mean latency of the score `pick` takes from its summary.
fn brief_score_table(
    out: &mut String,
    results: &PaperResults,
    intro: &str,
    pick: impl Fn(&super::ExperimentSummary) -> &super::DetectionScore,
) {
    let _ = writeln!(
        out,
        "\n{intro}\n\n\
         | experiment | controller | accuracy | false-contact rate | missed-contact rate | wrong samples | mean latency (ticks) |\n\
         |---|---|---|---|---|---|---|"
    );
    detection_rows(out, results, |s| {
        let d = pick(s);
        format!(
            "{:.2} % | {:.1} % | {:.1} % | {} | {:.2}",
            100.0 * d.accuracy(),
            100.0 * d.false_contact_rate(),
            100.0 * d.missed_contact_rate(),
            d.false_contact + d.missed_contact,
            d.mean_latency(),
        )
    });
}

/// One table row per experiment and controller: their names, then `cells` of its summary's
/// detection scores.
fn detection_rows(
    out: &mut String,
    results: &PaperResults,
    cells: impl Fn(&super::ExperimentSummary) -> String,
) {
    for s in &results.summaries {
        let _ = writeln!(
            out,
            "| {} | {} | {} |",
            results.experiments[s.experiment].0,
            s.mode.name(),
            cells(s)
        );
    }
}

/// The closed loop over the servo bus beside the pure simulation, per seed, for experiment
/// `e` (nothing without runs over the bus).
fn over_bus_table(out: &mut String, results: &PaperResults, e: usize) {
    let runs: Vec<_> = results
        .over_bus
        .iter()
        .filter(|r| r.experiment == e)
        .collect();
    if runs.is_empty() {
        return;
    }
    let _ = writeln!(
        out,
        "Closed loop over the servo bus (`--over-bus`): the Dynamixel driver of `hexapod run` \
         talks through a pty to the AX-12A bus emulator whose servos the scenario's world moves \
         (lock step: each goal SYNC_WRITE is one control period; everything the controller \
         knows crossed the wire in register units), against the pure simulation of the same \
         seed. Bytes are both directions per tick. The control rate the driver and the bus \
         sustained depends on the machine, so it is not in this file: `--json` gives it per \
         run (`over_bus[].wire.achieved_rate`, ticks per wall-clock second, unpaced).\n\n\
         | seed | tilt max (deg) sim / bus | falls sim / bus | hanging legs sim / bus | \
         oversteps sim / bus | touchdowns sim / bus | goal at (s) sim / bus | bytes per tick |\n\
         |---|---|---|---|---|---|---|---|"
    );
    let goal = |t: Option<f64>| t.map_or("not reached".to_owned(), |t| format!("{t:.1}"));
    for bus in runs {
        let Some(sim) = results
            .runs
            .iter()
            .find(|r| r.experiment == e && r.mode == bus.mode && r.seed == bus.seed)
        else {
            continue;
        };
        let (b, s) = (&bus.metrics, &sim.metrics);
        let wire = bus.wire.unwrap_or_default();
        let _ = writeln!(
            out,
            "| {} | {:.2} / {:.2} | {} / {} | {} / {} | {} / {} | {} / {} | {} / {} | {:.1} |",
            bus.seed,
            deg(s.tilt_max),
            deg(b.tilt_max),
            s.falls,
            b.falls,
            s.hanging_legs,
            b.hanging_legs,
            s.oversteps,
            b.oversteps,
            s.touchdowns,
            b.touchdowns,
            goal(sim.time_to_goal),
            goal(bus.time_to_goal),
            wire.bytes_per_tick,
        );
    }
    out.push('\n');
}

/// The acceptance checks of the reproduction (closed loop against stock on each course),
/// computed from the runs.
fn acceptance(results: &PaperResults) -> String {
    let mut out = String::from("## Acceptance\n\n");
    for (e, (_, title)) in results.experiments.iter().enumerate() {
        let runs = |mode| {
            results
                .runs
                .iter()
                .filter(move |r| r.experiment == e && r.mode == mode)
        };
        let closed_falls: u32 = runs(ControllerMode::ClosedLoop)
            .map(|r| r.metrics.falls)
            .sum();
        let stock_worst = runs(ControllerMode::Stock)
            .map(|r| r.metrics.tilt_max)
            .fold(0.0, f64::max);
        let closed_worst = runs(ControllerMode::ClosedLoop)
            .map(|r| r.metrics.tilt_max)
            .fold(0.0, f64::max);
        let lower_each = results.seeds.iter().all(|&seed| {
            let pick = |mode| {
                runs(mode)
                    .find(|r| r.seed == seed)
                    .map_or(f64::NAN, |r| r.metrics.tilt_max)
            };
            pick(ControllerMode::ClosedLoop) < pick(ControllerMode::Stock)
        });
        let stock_over: u32 = runs(ControllerMode::Stock)
            .map(|r| r.metrics.oversteps)
            .sum();
        let stock_hang: u32 = runs(ControllerMode::Stock)
            .map(|r| r.metrics.hanging_legs)
            .sum();
        let closed_over: u32 = runs(ControllerMode::ClosedLoop)
            .map(|r| r.metrics.oversteps)
            .sum();
        let closed_hang: u32 = runs(ControllerMode::ClosedLoop)
            .map(|r| r.metrics.hanging_legs)
            .sum();
        let yes = |b: bool| if b { "yes" } else { "**no**" };
        let _ = writeln!(
            out,
            "- {title}: closed-loop falls over all seeds: {closed_falls} (zero: {}); worst max \
             tilt stock {:.2}° vs closed loop {:.2}° (lower: {}); closed loop lower than stock \
             in every seed: {}; stock failure modes over all seeds: {stock_over} oversteps, \
             {stock_hang} hanging legs (closed loop: {closed_over}, {closed_hang}).",
            yes(closed_falls == 0),
            deg(stock_worst),
            deg(closed_worst),
            yes(closed_worst < stock_worst),
            yes(lower_each),
        );
    }
    out
}
