//! `/markers`: feet, the support polygon and obstacles as a Foxglove scene update.

use foxglove::messages::{
    Color, CubePrimitive, LinePrimitive, Point3, Pose, Quaternion, SceneEntity, SceneUpdate,
    SpherePrimitive, Timestamp, Vector3 as FgVector3, line_primitive,
};
use hexapod_core::{HexapodModel, Isometry3, JointAngles, LegId, PerLeg, Vector3};

/// The feet in the world (m): the body pose applied to each leg's FK (38)-(40) as a point,
/// so that the body's translation counts, not only its rotation.
pub fn world_feet(
    model: &HexapodModel,
    body: &Isometry3<f64>,
    q: &PerLeg<JointAngles>,
) -> [Vector3<f64>; 6] {
    core::array::from_fn(|i| {
        let leg = LegId::ALL[i];
        body.transform_point(&model.leg_fk(leg, &q[leg]).into())
            .coords
    })
}

/// A box drawn in the scene: its world pose (centre), edge lengths (m), and whether the
/// controller's terrain model knows it (hidden obstacles are drawn red).
#[derive(Debug, Clone, PartialEq)]
pub struct ObstacleMarker {
    /// World pose of the box centre.
    pub pose: Isometry3<f64>,
    /// Edge lengths along the box axes (m).
    pub size: Vector3<f64>,
    /// True if the controller does not know about it (the paper's "invisible" obstacle).
    pub hidden: bool,
}

fn color(r: f64, g: f64, b: f64, a: f64) -> Option<Color> {
    Some(Color { r, g, b, a })
}

fn pose(p: &Isometry3<f64>) -> Option<Pose> {
    let t = p.translation.vector;
    let r = p.rotation;
    Some(Pose {
        position: Some(FgVector3 {
            x: t.x,
            y: t.y,
            z: t.z,
        }),
        orientation: Some(Quaternion {
            x: r.i,
            y: r.j,
            z: r.k,
            w: r.w,
        }),
    })
}

fn entity(id: &str, stamp: Timestamp) -> SceneEntity {
    SceneEntity {
        timestamp: Some(stamp),
        frame_id: "world".to_owned(),
        id: id.to_owned(),
        ..SceneEntity::default()
    }
}

/// The stance feet in counter-clockwise order about their centroid (the support polygon).
pub fn support_polygon(feet: &[Vector3<f64>; 6], contact: &[bool; 6]) -> Vec<Vector3<f64>> {
    let mut pts: Vec<Vector3<f64>> = feet
        .iter()
        .zip(contact)
        .filter(|(_, c)| **c)
        .map(|(p, _)| *p)
        .collect();
    if pts.is_empty() {
        return pts;
    }
    let c = pts.iter().sum::<Vector3<f64>>() / pts.len() as f64;
    pts.sort_by(|a, b| {
        let ta = (a.y - c.y).atan2(a.x - c.x);
        let tb = (b.y - c.y).atan2(b.x - c.x);
        ta.total_cmp(&tb)
    });
    pts
}

/// Feet as spheres (green in contact, grey otherwise), the support polygon as a closed line,
/// and the obstacles as cubes.
pub fn update(
    feet: &[Vector3<f64>; 6],
    contact: &[bool; 6],
    obstacles: &[ObstacleMarker],
    stamp: Timestamp,
) -> SceneUpdate {
    let mut feet_entity = entity("feet", stamp);
    for (p, c) in feet.iter().zip(contact) {
        feet_entity.spheres.push(SpherePrimitive {
            pose: pose(&Isometry3::translation(p.x, p.y, p.z)),
            size: Some(FgVector3 {
                x: 0.016,
                y: 0.016,
                z: 0.016,
            }),
            color: if *c {
                color(0.1, 0.8, 0.2, 1.0)
            } else {
                color(0.6, 0.6, 0.6, 1.0)
            },
        });
    }
    let mut polygon = entity("support_polygon", stamp);
    let pts = support_polygon(feet, contact);
    if pts.len() >= 2 {
        polygon.lines.push(LinePrimitive {
            r#type: line_primitive::Type::LineLoop as i32,
            pose: pose(&Isometry3::identity()),
            thickness: 0.004,
            scale_invariant: false,
            points: pts
                .iter()
                .map(|p| Point3 {
                    x: p.x,
                    y: p.y,
                    z: p.z,
                })
                .collect(),
            color: color(0.2, 0.4, 1.0, 1.0),
            colors: Vec::new(),
            indices: Vec::new(),
        });
    }
    let mut boxes = entity("obstacles", stamp);
    for o in obstacles {
        boxes.cubes.push(CubePrimitive {
            pose: pose(&o.pose),
            size: Some(FgVector3 {
                x: o.size.x,
                y: o.size.y,
                z: o.size.z,
            }),
            color: if o.hidden {
                color(0.9, 0.2, 0.2, 0.7)
            } else {
                color(0.5, 0.5, 0.55, 0.7)
            },
        });
    }
    SceneUpdate {
        deletions: Vec::new(),
        entities: vec![feet_entity, polygon, boxes],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Away from the origin the body's translation must reach the markers (it once did not:
    /// `Isometry3 * Vector3` only rotates).
    #[test]
    fn feet_are_placed_by_the_whole_body_pose() {
        let model = HexapodModel::phantomx();
        let q = model.neutral_joints();
        let body = Isometry3::new(Vector3::new(0.45, -0.2, 0.1), Vector3::new(0.0, 0.0, 0.3));
        let feet = world_feet(&model, &body, &q);
        for leg in LegId::ALL {
            let local = model.leg_fk(leg, &q[leg]);
            let expected = body.rotation * local + body.translation.vector;
            assert!((feet[leg.index()] - expected).norm() < 1e-12, "{leg:?}");
        }
        // Standing at the origin, level: the feet are the body-frame FK points.
        let home = world_feet(&model, &Isometry3::identity(), &q);
        assert!((home[0] - model.leg_fk(LegId::LF, &q[LegId::LF])).norm() < 1e-15);
    }
}
