//! `hexapod dynamics torques`: the constrained actuator torques of paper eq (53) for a full
//! state X = [X_a; X_b] (52) and stance flags ip (49)-(50).

use super::{CliError, common, output};
use clap::{Args, Subcommand};
use hexapod_core::dynamics::{DynamicsData, DynamicsError, DynamicsModel, Motion, State};
use hexapod_core::{LegId, PerLeg};
use nalgebra::SVector;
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
    /// Prints `{"tau": [18], "tau_a": [18], "tau_b": [6]}` (τ_b: N along world x, y, z and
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

/// Parses a state document: the state (52) and the stance flags (49)-(50).
///
/// # Errors
/// A malformed document, naming the field path (`body.qd`, `stance[3]`, ...).
pub fn parse_state(v: &Value) -> Result<(State, PerLeg<bool>), CliError> {
    let obj = object(v, "state", &["body", "joints", "stance"])?;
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
    Ok((state, ip))
}

/// Parses a state document from JSON text (see [`parse_state`]).
///
/// # Errors
/// Text that is not JSON, or a malformed document naming the field path.
pub fn parse_state_str(text: &str) -> Result<(State, PerLeg<bool>), CliError> {
    let doc: Value = serde_json::from_str(text).map_err(|e| CliError::invalid(e.to_string()))?;
    parse_state(&doc)
}

/// Evaluates (53) for one state document.
fn torques_json(
    model: &DynamicsModel,
    data: &mut DynamicsData,
    doc: &Value,
) -> Result<Value, CliError> {
    evaluate(model, data, parse_state(doc)?)
}

/// Evaluates (53) for a parsed state and stance flags.
fn evaluate(
    model: &DynamicsModel,
    data: &mut DynamicsData,
    (state, ip): (State, PerLeg<bool>),
) -> Result<Value, CliError> {
    data.update(model, &state).map_err(|e| dynamics_error(&e))?;
    let out = data.torques(&ip).map_err(|e| dynamics_error(&e))?;
    let list = |v: &[f64]| v.to_vec();
    Ok(json!({
        "tau": list(out.tau.as_slice()),
        "tau_a": list(data.tau_a().as_slice()),
        "tau_b": list(data.tau_b().as_slice()),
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
        return common::json_lines(|doc: Value| torques_json(&model, &mut data, &doc));
    }
    let Some(path) = a.state else {
        return Err(CliError::invalid("--state is required without --batch"));
    };
    let text = super::files::read_text(&path)?;
    let parsed = parse_state_str(&text)
        .map_err(|e| CliError::invalid(format!("{}: {}", path.display(), e.message)))?;
    output::line(evaluate(&model, &mut data, parsed)?)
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
        let out = torques_json(&model, &mut data, &doc).expect("valid");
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
        let e = torques_json(&model, &mut data, &doc).expect_err("two legs");
        assert_eq!(e.kind, "too_few_stance_legs");
        assert_eq!(e.to_json()["error"]["stance_legs"], json!(2));
    }
}
