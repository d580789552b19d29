//! `hexapod dynamics torques`: the constrained actuator torques of paper eq (53) for a full
//! state X = [X_a; X_b] (52) and stance flags ip (49)-(50).

use super::{CliError, common, output};
use clap::{Args, Subcommand};
use hexapod_core::dynamics::{
    DynamicsData, DynamicsError, DynamicsModel, Motion, StanceForces, State,
};
use hexapod_core::servo::ax12::FACTORY_STIFFNESS;
use hexapod_core::{JointAngles, LegId, PerLeg};
use nalgebra::{SVector, Vector3};
use serde_json::{Map, Value, json};
use std::path::PathBuf;

/// Dynamics subcommands.
#[derive(Debug, Subcommand)]
pub enum DynamicsCommand {
    /// Actuator torques τ (N·m) of eq (53), with τ_a, τ_b of (56)-(57).
    ///
    /// The state file is `{"body": {"q": [6], "qd": [6], "qdd": [6]}, "joints": {"q": [18],
    /// "qd": [18], "qdd": [18]}, "stance": [6 booleans]}`: body [x, y, z, rot_x, rot_y, rot_z]
    /// (m, rad; R = Rz·Ry·Rx) and their plain time derivatives, joints leg-major
    /// [θ, φ, ψ] in the order lf, lm, lr, rf, rm, rr, stance ip_i in the same leg order.
    /// Optional: `commanded` (18 numbers: the servos' goal angles, rad; required by `deflection`),
    /// `touchdown` (6 points or null) and `stiffness` (3 numbers) (the compliant model's). Prints `{"tau": [18 numbers], "tau_a": [18 numbers], "tau_b": [6 numbers]}` (τ_b: N along world x, y, z and
    /// N·m conjugate to the Euler-angle rates).
    Torques(TorquesArgs),
}

/// `dynamics torques` arguments.
#[derive(Debug, Args)]
pub struct TorquesArgs {
    /// JSON file with the state and stance flags.
    #[arg(long, value_name = "PATH", required_unless_present = "batch")]
    pub state: Option<PathBuf>,
    /// Robot description to use instead of the built-in PhantomX Mark II.
    #[arg(long, value_name = "PATH")]
    pub urdf: Option<PathBuf>,
    /// Read one state object per line from stdin and write one JSON line per input line;
    /// exits non-zero if any line failed.
    #[arg(long, conflicts_with = "state")]
    pub batch: bool,
    /// Stance-force model: `paper` (eq 53, minimum-norm contact forces; the default),
    /// `compliant` (servo springs, feet pinned at touchdown, least compliance energy) or
    /// `deflection` (each servo's AX-12A torque law at its `commanded` goal, required, and
    /// its measured angle and speed).
    #[arg(long, value_name = "MODEL", default_value = "paper", value_parser = stance_forces)]
    pub stance_forces: StanceForces,
}

/// Parses a `--stance-forces` value.
fn stance_forces(name: &str) -> Result<StanceForces, String> {
    StanceForces::from_name(name).ok_or_else(|| {
        let names: Vec<&str> = StanceForces::ALL.iter().map(|m| m.name()).collect();
        format!(
            "unknown stance-force model `{name}`, expected one of {}",
            names.join(", ")
        )
    })
}

/// The optional inputs of the compliant stance-force model in a state document.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CompliantInputs {
    /// `commanded`: the servos' goal angles (rad), if given.
    pub commanded: Option<PerLeg<JointAngles>>,
    /// `touchdown`: where each stance foot is pinned (world, m), if known.
    pub touchdown: PerLeg<Option<Vector3<f64>>>,
    /// `stiffness`: coxa, femur, tibia servo stiffness (N·m/rad).
    pub stiffness: Vector3<f64>,
}

impl Default for CompliantInputs {
    fn default() -> Self {
        CompliantInputs {
            commanded: None,
            touchdown: PerLeg::default(),
            stiffness: Vector3::repeat(FACTORY_STIFFNESS),
        }
    }
}

/// JSON error of a dynamics failure, with the numbers that explain it.
pub fn dynamics_error(e: &DynamicsError) -> CliError {
    let details = match *e {
        DynamicsError::NonFinite {
            field,
            index,
            value,
        } => json!({"field": field, "index": index, "value": value.to_string()}),
        DynamicsError::Overflow { field } => json!({"field": field}),
        DynamicsError::TooFewStanceLegs { count } => json!({"stance_legs": count}),
        DynamicsError::DegenerateSupport { pivot, tolerance } => {
            json!({"pivot": pivot, "tolerance": tolerance})
        }
        DynamicsError::SingularLeg { leg, det } => json!({"leg": leg.name(), "det": det}),
        DynamicsError::GimbalLock { rot_y } => json!({"rot_y": rot_y}),
        DynamicsError::InvalidCompliance {
            field,
            index,
            value,
        } => json!({"field": field, "index": index, "value": value.to_string()}),
        DynamicsError::MissingInput { field, model } => json!({"field": field, "model": model}),
        _ => Value::Null,
    };
    CliError::new(e.kind(), e.to_string()).with_details(details)
}

/// The object at `path`, refusing keys other than `keys`.
fn object<'a>(v: &'a Value, path: &str, keys: &[&str]) -> Result<&'a Map<String, Value>, CliError> {
    let obj = v
        .as_object()
        .ok_or_else(|| CliError::invalid(format!("{path}: expected an object")))?;
    if let Some(k) = obj.keys().find(|k| !keys.contains(&k.as_str())) {
        return Err(CliError::invalid(format!(
            "{path}: unknown field `{k}`, expected one of {}",
            keys.join(", ")
        )));
    }
    Ok(obj)
}

fn field<'a>(obj: &'a Map<String, Value>, path: &str, key: &str) -> Result<&'a Value, CliError> {
    obj.get(key)
        .ok_or_else(|| CliError::invalid(format!("{path}: missing field `{key}`")))
}

/// `N` numbers at `path`. Non-finite values cannot be written in JSON, so all are finite.
fn numbers<const N: usize>(v: &Value, path: &str) -> Result<SVector<f64, N>, CliError> {
    let a = v
        .as_array()
        .filter(|a| a.len() == N)
        .ok_or_else(|| CliError::invalid(format!("{path}: expected an array of {N} numbers")))?;
    let mut out = SVector::<f64, N>::zeros();
    for (i, x) in a.iter().enumerate() {
        out[i] = x
            .as_f64()
            .ok_or_else(|| CliError::invalid(format!("{path}[{i}]: `{x}` is not a number")))?;
    }
    Ok(out)
}

fn motion<const N: usize>(v: &Value, path: &str) -> Result<Motion<N>, CliError> {
    let obj = object(v, path, &["q", "qd", "qdd"])?;
    let get = |k: &str| numbers::<N>(field(obj, path, k)?, &format!("{path}.{k}"));
    Ok(Motion {
        q: get("q")?,
        qd: get("qd")?,
        qdd: get("qdd")?,
    })
}

/// Parses a state document: the state (52) and the stance flags (49)-(50); the compliant
/// model's optional fields are checked and dropped ([`parse_document`] keeps them).
///
/// # Errors
/// A malformed document, naming the field path (`body.qd`, `stance[3]`, ...).
pub fn parse_state(v: &Value) -> Result<(State, PerLeg<bool>), CliError> {
    parse_document(v).map(|(state, ip, _)| (state, ip))
}

/// The state document's keys.
const KEYS: [&str; 6] = [
    "body",
    "joints",
    "stance",
    "commanded",
    "touchdown",
    "stiffness",
];

/// Parses a state document with the compliant model's optional fields `commanded`,
/// `touchdown` and `stiffness`.
///
/// # Errors
/// A malformed document, naming the field path (`touchdown[2]`, `stiffness[0]`, ...).
pub fn parse_document(v: &Value) -> Result<(State, PerLeg<bool>, CompliantInputs), CliError> {
    let obj = object(v, "state", &KEYS)?;
    let mut inputs = CompliantInputs::default();
    if let Some(c) = obj.get("commanded") {
        let q = numbers::<18>(c, "commanded")?;
        inputs.commanded = Some(PerLeg::from_fn(|leg| {
            let i = 3 * leg.index();
            JointAngles::new(q[i], q[i + 1], q[i + 2])
        }));
    }
    if let Some(t) = obj.get("touchdown") {
        let items = t.as_array().filter(|a| a.len() == 6).ok_or_else(|| {
            CliError::invalid("touchdown: expected an array of 6 points [x, y, z] or null")
        })?;
        for (leg, p) in LegId::ALL.into_iter().zip(items) {
            if !p.is_null() {
                inputs.touchdown[leg] =
                    Some(numbers::<3>(p, &format!("touchdown[{}]", leg.index()))?);
            }
        }
    }
    if let Some(k) = obj.get("stiffness") {
        inputs.stiffness = numbers::<3>(k, "stiffness")?;
        if let Some(j) = inputs.stiffness.iter().position(|&x| x <= 0.0) {
            return Err(CliError::invalid(format!(
                "stiffness[{j}]: {} N·m/rad must be > 0",
                inputs.stiffness[j]
            )));
        }
    }
    let state = State {
        body: motion::<6>(field(obj, "state", "body")?, "body")?,
        joints: motion::<18>(field(obj, "state", "joints")?, "joints")?,
    };
    let flags = field(obj, "state", "stance")?
        .as_array()
        .filter(|a| a.len() == 6)
        .ok_or_else(|| CliError::invalid("stance: expected an array of 6 booleans"))?;
    let mut ip = PerLeg([false; 6]);
    for (leg, f) in LegId::ALL.into_iter().zip(flags) {
        ip[leg] = f.as_bool().ok_or_else(|| {
            CliError::invalid(format!(
                "stance[{}] ({leg}): `{f}` is not a boolean",
                leg.index()
            ))
        })?;
    }
    Ok((state, ip, inputs))
}

/// Parses a state document from JSON text (see [`parse_state`]).
///
/// # Errors
/// Text that is not JSON, or a malformed document naming the field path.
pub fn parse_state_str(text: &str) -> Result<(State, PerLeg<bool>), CliError> {
    let doc: Value = serde_json::from_str(text).map_err(|e| CliError::invalid(e.to_string()))?;
    parse_state(&doc)
}

/// Evaluates one state document with the stance-force model `forces`.
fn torques_json(
    model: &DynamicsModel,
    data: &mut DynamicsData,
    forces: StanceForces,
    doc: &Value,
) -> Result<Value, CliError> {
    evaluate(model, data, forces, parse_document(doc)?)
}

/// Evaluates a parsed document with the stance-force model `forces`.
fn evaluate(
    model: &DynamicsModel,
    data: &mut DynamicsData,
    forces: StanceForces,
    (state, ip, inputs): (State, PerLeg<bool>, CompliantInputs),
) -> Result<Value, CliError> {
    data.update(model, &state).map_err(|e| dynamics_error(&e))?;
    let compliance = data.pinned_compliance(
        model,
        inputs.stiffness,
        inputs.commanded.as_ref(),
        &inputs.touchdown,
    );
    let out = data
        .stance_torques(&ip, forces, &compliance)
        .map_err(|e| dynamics_error(&e))?;
    let list = |v: &[f64]| v.to_vec();
    let contact: Vec<[f64; 3]> = out
        .contact_forces
        .0
        .iter()
        .map(|f| [f.x, f.y, f.z])
        .collect();
    Ok(json!({
        "tau": list(out.tau.as_slice()),
        "tau_a": list(data.tau_a().as_slice()),
        "tau_b": list(data.tau_b().as_slice()),
        "contact_forces": contact,
        "stance_forces": forces.name(),
    }))
}

/// Runs a dynamics subcommand.
///
/// # Errors
/// An unreadable or invalid URDF or state file, or a state the model cannot evaluate.
pub fn run(cmd: DynamicsCommand) -> Result<(), CliError> {
    let DynamicsCommand::Torques(a) = cmd;
    let robot = common::load_model(a.urdf.as_deref())?;
    let model = DynamicsModel::new(&robot);
    let mut data = DynamicsData::new(&model);
    if a.batch {
        return common::json_lines(|doc: Value| {
            torques_json(&model, &mut data, a.stance_forces, &doc)
        });
    }
    let Some(path) = a.state else {
        return Err(CliError::invalid("--state is required without --batch"));
    };
    let text = super::files::read_text(&path)?;
    let doc: Value = serde_json::from_str(&text)
        .map_err(|e| CliError::invalid(format!("{}: {e}", path.display())))?;
    let parsed = parse_document(&doc)
        .map_err(|e| CliError::invalid(format!("{}: {}", path.display(), e.message)))?;
    output::line(evaluate(&model, &mut data, a.stance_forces, parsed)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use hexapod_core::HexapodModel;

    fn document(stance: [bool; 6]) -> Value {
        let q = HexapodModel::phantomx().neutral_joints().to_array();
        json!({
            "body": {"q": [0.1, -0.2, 0.1, 0.05, -0.1, 0.7], "qd": [0.1, 0.0, 0.0, 0.2, 0.0, 0.3],
                     "qdd": [0.0, 1.0, 0.0, 0.0, 0.5, 0.0]},
            "joints": {"q": q, "qd": vec![0.3; 18], "qdd": vec![-1.0; 18]},
            "stance": stance,
        })
    }

    #[test]
    fn output_is_the_core_result() {
        let robot = HexapodModel::phantomx();
        let model = DynamicsModel::new(&robot);
        let mut data = DynamicsData::new(&model);
        let doc = document([true, false, true, false, true, false]);
        let out = torques_json(&model, &mut data, StanceForces::Paper, &doc).expect("valid");
        let (state, ip) = parse_state(&doc).expect("valid");
        assert!((state.body.q[5] - 0.7).abs() < 1e-15);
        assert!((state.joints.qdd[17] + 1.0).abs() < 1e-15);
        let mut d = DynamicsData::new(&model);
        d.update(&model, &state).expect("finite");
        let tau = d.torques(&ip).expect("tripod").tau;
        let printed: Vec<f64> = serde_json::from_value(out["tau"].clone()).expect("numbers");
        assert_eq!(printed.as_slice(), tau.as_slice());
        assert_eq!(out["tau_b"].as_array().map(Vec::len), Some(6));
        assert_eq!(out["tau_a"].as_array().map(Vec::len), Some(18));
    }

    /// `compliant` is the core's compliant model with the document's pins, commands and
    /// stiffness; without them it still differs from (53) (the springs share the load).
    #[test]
    fn compliant_model_reads_the_optional_fields() {
        let robot = HexapodModel::phantomx();
        let model = DynamicsModel::new(&robot);
        let mut data = DynamicsData::new(&model);
        let mut doc = document([true, false, true, false, true, false]);
        let paper = torques_json(&model, &mut data, StanceForces::Paper, &doc).expect("valid");
        let bare = torques_json(&model, &mut data, StanceForces::Compliant, &doc).expect("valid");
        assert_eq!(bare["stance_forces"], json!("compliant"));
        assert_ne!(paper["tau"], bare["tau"]);
        let q = robot.neutral_joints().to_array();
        let mut commanded = q;
        commanded[1] += 0.05;
        doc["commanded"] = json!(commanded);
        doc["touchdown"] = json!([
            [0.2, 0.1, 0.0],
            null,
            [-0.2, 0.1, 0.0],
            null,
            [0.0, -0.2, 0.0],
            null
        ]);
        doc["stiffness"] = json!([5.0, 9.0, 12.0]);
        let out = torques_json(&model, &mut data, StanceForces::Compliant, &doc).expect("valid");
        let (state, ip, inputs) = parse_document(&doc).expect("valid");
        let mut d = DynamicsData::new(&model);
        d.update(&model, &state).expect("finite");
        let c = d.pinned_compliance(
            &model,
            inputs.stiffness,
            inputs.commanded.as_ref(),
            &inputs.touchdown,
        );
        assert!(c.deflection[LegId::LF].norm() > 1e-3);
        assert_eq!(c.deflection[LegId::LM], Vector3::zeros());
        let tau = d.compliant_torques(&ip, &c).expect("tripod").tau;
        let printed: Vec<f64> = serde_json::from_value(out["tau"].clone()).expect("numbers");
        assert_eq!(printed.as_slice(), tau.as_slice());
        assert_ne!(out["tau"], bare["tau"]);
        // The paper's model ignores them.
        let p2 = torques_json(&model, &mut data, StanceForces::Paper, &doc).expect("valid");
        assert_eq!(p2["tau"], paper["tau"]);
        // Bad optional fields name themselves.
        doc["touchdown"][4] = json!([0.0, 1.0]);
        let e = parse_document(&doc).expect_err("short point");
        assert!(e.message.starts_with("touchdown[4]:"), "{}", e.message);
        doc["touchdown"][4] = json!(null);
        doc["stiffness"] = json!([5.0, 0.0, 1.0]);
        let e = parse_document(&doc).expect_err("zero stiffness");
        assert!(e.message.starts_with("stiffness[1]"), "{}", e.message);
        assert!(
            stance_forces("min-norm")
                .unwrap_err()
                .contains("paper, compliant, deflection")
        );
    }

    #[test]
    fn malformed_documents_name_the_field() {
        let mut doc = document([true; 6]);
        doc["joints"]["qd"] = json!(vec![0.0; 17]);
        let e = parse_state(&doc).expect_err("short");
        assert!(e.message.starts_with("joints.qd:"), "{}", e.message);
        let mut doc = document([true; 6]);
        doc["stance"][2] = json!(1);
        let e = parse_state(&doc).expect_err("not a bool");
        assert!(e.message.starts_with("stance[2] (lr)"), "{}", e.message);
        let mut doc = document([true; 6]);
        doc["extra"] = json!(0);
        assert!(parse_state(&doc).is_err());
    }

    #[test]
    fn model_errors_become_json_kinds() {
        let robot = HexapodModel::phantomx();
        let model = DynamicsModel::new(&robot);
        let mut data = DynamicsData::new(&model);
        let doc = document([true, true, false, false, false, false]);
        let e = torques_json(&model, &mut data, StanceForces::Paper, &doc).expect_err("two legs");
        assert_eq!(e.kind, "too_few_stance_legs");
        assert_eq!(e.to_json()["error"]["stance_legs"], json!(2));
        // The deflection model needs the servos' goals.
        let doc = document([true, false, true, false, true, false]);
        let e =
            torques_json(&model, &mut data, StanceForces::Deflection, &doc).expect_err("no goals");
        assert_eq!(e.kind, "missing_input");
        assert_eq!(e.to_json()["error"]["field"], json!("commanded"));
        assert_eq!(e.to_json()["error"]["model"], json!("deflection"));
    }
}
