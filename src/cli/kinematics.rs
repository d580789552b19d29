//! `hexapod kinematics fk|ik`: leg forward and inverse kinematics from the command line.

use super::{CliError, common, output};
use clap::{Args, Subcommand};
use hexapod_core::{HexapodModel, IkError, JointAngles, LegId, Vector3};
use serde::Deserialize;
use serde_json::{Value, json};
use std::path::PathBuf;

/// Leg kinematics subcommands.
#[derive(Debug, Subcommand)]
pub enum KinematicsCommand {
    /// Foot position (body frame, m) from joint angles (rad), eqs (38)-(40).
    Fk(FkArgs),
    /// Joint angles (rad) from a foot position (body frame, m), eqs (2)-(7).
    Ik(IkArgs),
    /// The neutral stance: every foot (body frame, m) and its joint angles (rad).
    Stance {
        /// Robot description to use instead of the built-in PhantomX Mark II.
        #[arg(long, value_name = "PATH")]
        urdf: Option<PathBuf>,
    },
}

/// Options shared by `fk` and `ik`.
#[derive(Debug, Args)]
pub struct Common {
    /// Robot description to use instead of the built-in PhantomX Mark II.
    #[arg(long, value_name = "PATH")]
    pub urdf: Option<PathBuf>,
    /// Read JSON lines from stdin (`{"leg": "lf", "joints"|"foot": [a, b, c]}`) and write one
    /// JSON line per input line; exits non-zero if any line failed.
    #[arg(long)]
    pub batch: bool,
}

/// `kinematics fk` arguments.
#[derive(Debug, Args)]
pub struct FkArgs {
    /// Leg: lf, lm, lr, rf, rm or rr.
    #[arg(long, required_unless_present = "batch")]
    pub leg: Option<LegId>,
    /// Joint angles THETA,PHI,PSI (rad).
    #[arg(
        long,
        value_name = "THETA,PHI,PSI",
        allow_hyphen_values = true,
        required_unless_present = "batch"
    )]
    pub joints: Option<String>,
    /// Model and batch options.
    #[command(flatten)]
    pub common: Common,
}

/// `kinematics ik` arguments.
#[derive(Debug, Args)]
pub struct IkArgs {
    /// Leg: lf, lm, lr, rf, rm or rr.
    #[arg(long, required_unless_present = "batch")]
    pub leg: Option<LegId>,
    /// Foot position X,Y,Z in the body frame (m).
    #[arg(
        long,
        value_name = "X,Y,Z",
        allow_hyphen_values = true,
        required_unless_present = "batch"
    )]
    pub foot: Option<String>,
    /// Model and batch options.
    #[command(flatten)]
    pub common: Common,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FkLine {
    leg: LegId,
    joints: [f64; 3],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct IkLine {
    leg: LegId,
    foot: [f64; 3],
}

/// JSON error of an inverse-kinematics failure, with the numbers that explain it.
pub fn ik_error(e: &IkError) -> CliError {
    let details = match *e {
        IkError::OutOfReach {
            leg,
            distance,
            min,
            max,
        } => json!({"leg": leg.name(), "distance": distance, "min": min, "max": max}),
        IkError::Singular { leg, radius } => json!({"leg": leg.name(), "radius": radius}),
        IkError::JointLimit {
            leg,
            joint,
            value,
            lower,
            upper,
        } => json!({"leg": leg.name(), "joint": joint.name(), "value": value,
                   "lower": lower, "upper": upper}),
        IkError::NonFinite { leg } => json!({"leg": leg.name()}),
    };
    CliError::new(e.kind(), e.to_string()).with_details(details)
}

fn fk_json(model: &HexapodModel, leg: LegId, joints: [f64; 3]) -> Result<Value, CliError> {
    if !joints.iter().all(|v| v.is_finite()) {
        return Err(CliError::invalid(format!(
            "joints {joints:?} must be finite"
        )));
    }
    let p = model.leg_fk(leg, &JointAngles::from_array(joints));
    Ok(json!({"leg": leg.name(), "joints": joints, "foot": [p.x, p.y, p.z]}))
}

fn ik_json(model: &HexapodModel, leg: LegId, foot: [f64; 3]) -> Result<Value, CliError> {
    let q = model
        .leg_ik(leg, &Vector3::from(foot))
        .map_err(|e| ik_error(&e))?;
    Ok(json!({"leg": leg.name(), "foot": foot, "joints": q.to_array()}))
}

/// Runs a kinematics subcommand.
///
/// # Errors
/// Invalid arguments, an unreadable or invalid URDF, or an IK failure.
pub fn run(cmd: KinematicsCommand) -> Result<(), CliError> {
    match cmd {
        KinematicsCommand::Fk(a) => {
            let model = common::load_model(a.common.urdf.as_deref())?;
            if a.common.batch {
                return common::json_lines(|l: FkLine| fk_json(&model, l.leg, l.joints));
            }
            let (leg, joints) = (a.leg, a.joints.as_deref());
            let (Some(leg), Some(joints)) = (leg, joints) else {
                return Err(CliError::invalid("--leg and --joints are required"));
            };
            output::line(fk_json(
                &model,
                leg,
                common::parse_vec3("--joints", joints)?,
            )?)
        }
        KinematicsCommand::Stance { urdf } => {
            let model = common::load_model(urdf.as_deref())?;
            let q = model.neutral_joints();
            for leg in LegId::ALL {
                let p = model.neutral_foot(leg);
                output::line(
                    json!({"leg": leg.name(), "foot": [p.x, p.y, p.z], "joints": q[leg].to_array()}),
                )?;
            }
            Ok(())
        }
        KinematicsCommand::Ik(a) => {
            let model = common::load_model(a.common.urdf.as_deref())?;
            if a.common.batch {
                return common::json_lines(|l: IkLine| ik_json(&model, l.leg, l.foot));
            }
            let (Some(leg), Some(foot)) = (a.leg, a.foot.as_deref()) else {
                return Err(CliError::invalid("--leg and --foot are required"));
            };
            output::line(ik_json(&model, leg, common::parse_vec3("--foot", foot)?)?)
        }
    }
}
