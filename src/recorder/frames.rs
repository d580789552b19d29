//! Frame transforms for `/tf`: the world pose of the body and each leg's joint chain.

use foxglove::messages::{FrameTransform, FrameTransforms, Quaternion, Timestamp, Vector3};
use hexapod_core::{HexapodModel, Isometry3, JointAngles, LegId, PerLeg};

/// A Foxglove timestamp of `t` nanoseconds since the start of the run.
pub fn stamp(t: u64) -> Timestamp {
    // u32 seconds cover 136 years of run time.
    Timestamp::new((t / 1_000_000_000) as u32, (t % 1_000_000_000) as u32)
}

fn transform(stamp: Timestamp, parent: &str, child: &str, pose: &Isometry3<f64>) -> FrameTransform {
    let t = pose.translation.vector;
    let r = pose.rotation;
    FrameTransform {
        timestamp: Some(stamp),
        parent_frame_id: parent.to_owned(),
        child_frame_id: child.to_owned(),
        translation: Some(Vector3 {
            x: t.x,
            y: t.y,
            z: t.z,
        }),
        rotation: Some(Quaternion {
            x: r.i,
            y: r.j,
            z: r.k,
            w: r.w,
        }),
    }
}

/// `world → base_link`, then for every leg `base_link → <leg>_coxa_link → <leg>_femur_link →
/// <leg>_tibia_link → <leg>_foot`, the URDF's link frames, from the joint frames (38)-(40)
/// at joint angles `q`.
pub fn transforms(
    model: &HexapodModel,
    body: &Isometry3<f64>,
    q: &PerLeg<JointAngles>,
    stamp: Timestamp,
) -> FrameTransforms {
    let mut out = Vec::with_capacity(1 + 4 * 6);
    out.push(transform(stamp, "world", "base_link", body));
    for leg in LegId::ALL {
        let f = model.leg_frames(leg, &q[leg]);
        let n = leg.name();
        let (coxa, femur, tibia) = (
            format!("{n}_coxa_link"),
            format!("{n}_femur_link"),
            format!("{n}_tibia_link"),
        );
        let foot = Isometry3::translation(model.leg(leg).tibia_length, 0.0, 0.0);
        out.push(transform(stamp, "base_link", &coxa, &f.coxa));
        out.push(transform(
            stamp,
            &coxa,
            &femur,
            &(f.coxa.inverse() * f.femur),
        ));
        out.push(transform(
            stamp,
            &femur,
            &tibia,
            &(f.femur.inverse() * f.tibia),
        ));
        out.push(transform(stamp, &tibia, &format!("{n}_foot"), &foot));
    }
    FrameTransforms { transforms: out }
}
