//! The URDF `robots/phantomx_mk2.urdf` against the model: a generic chain composer walking the
//! URDF's joint transforms, the independent `k` kinematics library, the built-in default, and
//! every validation error.

use hexapod::core::{HexapodModel, JointAngles, LegId, ModelError};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;

const URDF: &str = include_str!("../robots/phantomx_mk2.urdf");
const URDF_PATH: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/robots/phantomx_mk2.urdf");

/// World (base_link) pose of `link` for the joint positions `q(joint name)`: composes, from the
/// root, each joint's origin (xyz, then rpy as Rz·Ry·Rx) and its rotation about its axis.
fn compose_chain(robot: &urdf_rs::Robot, link: &str, q: &dyn Fn(&str) -> f64) -> Isometry3<f64> {
    let mut pose = Isometry3::identity();
    let mut child = link.to_owned();
    while let Some(j) = robot.joints.iter().find(|j| j.child.link == child) {
        let [x, y, z] = j.origin.xyz.0;
        let [r, p, w] = j.origin.rpy.0;
        let origin = Isometry3::from_parts(
            Translation3::new(x, y, z),
            UnitQuaternion::from_euler_angles(r, p, w),
        );
        let motion = match j.joint_type {
            urdf_rs::JointType::Revolute => {
                let axis = nalgebra::Unit::new_normalize(Vector3::from(j.axis.xyz.0));
                Isometry3::from_parts(
                    Translation3::identity(),
                    UnitQuaternion::from_axis_angle(&axis, q(&j.name)),
                )
            }
            _ => Isometry3::identity(),
        };
        pose = origin * motion * pose;
        child = j.parent.link.clone();
    }
    assert_eq!(child, "base_link");
    pose
}

fn angle_strategy() -> impl Strategy<Value = (usize, [f64; 3])> {
    (0usize..6, -2.0f64..2.0, -2.0f64..2.0, -2.5f64..2.5).prop_map(|(l, a, b, c)| (l, [a, b, c]))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(500))]

    /// FK of the URDF (generic composer) equals the closed form (38)-(40) to 1e-12 m.
    #[test]
    fn urdf_chain_equals_closed_form_fk((leg, q) in angle_strategy()) {
        let robot = urdf_rs::read_from_string(URDF).unwrap();
        let model = HexapodModel::phantomx();
        let leg = LegId::ALL[leg];
        let name = leg.name();
        let angles = move |joint: &str| match joint.strip_prefix(name).unwrap_or("") {
            "_coxa_joint" => q[0],
            "_femur_joint" => q[1],
            "_tibia_joint" => q[2],
            _ => 0.0,
        };
        let foot = compose_chain(&robot, &format!("{name}_foot"), &angles).translation.vector;
        let closed = model.leg_fk(leg, &JointAngles::from_array(q));
        prop_assert!((foot - closed).norm() < 1e-12, "{leg}: {foot:?} vs {closed:?}");
        // The intermediate joint frames agree too (orientation included).
        let frames = model.leg_frames(leg, &JointAngles::from_array(q));
        let tibia = compose_chain(&robot, &format!("{name}_tibia_link"), &angles);
        prop_assert!((tibia.translation.vector - frames.tibia.translation.vector).norm() < 1e-12);
        prop_assert!(tibia.rotation.angle_to(&frames.tibia.rotation) < 1e-12);
    }
}

#[test]
fn independent_k_library_agrees_with_closed_form_fk() {
    let chain = k::Chain::<f64>::from_urdf_file(URDF_PATH).expect("k loads the URDF");
    let model = HexapodModel::phantomx();
    let mut max_err = 0.0f64;
    for step in 0..200 {
        let s = f64::from(step);
        let q = [
            0.9 * (0.37 * s).sin(),
            1.2 * (0.23 * s).cos(),
            1.0 + 1.2 * (0.11 * s).sin(),
        ];
        for leg in LegId::ALL {
            for (joint, v) in ["coxa", "femur", "tibia"].iter().zip(q) {
                chain
                    .find(&format!("{}_{joint}_joint", leg.name()))
                    .expect("joint in chain")
                    .set_joint_position(v)
                    .expect("within limits");
            }
        }
        chain.update_transforms();
        for leg in LegId::ALL {
            let t = chain
                .find_link(&format!("{}_foot", leg.name()))
                .expect("foot link")
                .world_transform()
                .expect("transform");
            let p = Vector3::new(
                t.translation.vector.x,
                t.translation.vector.y,
                t.translation.vector.z,
            );
            let closed = model.leg_fk(leg, &JointAngles::from_array(q));
            max_err = max_err.max((p - closed).norm());
        }
    }
    assert!(max_err < 1e-12, "max |k - closed form| = {max_err:e} m");
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * (1.0 + a.abs().max(b.abs()))
}

#[test]
fn builtin_phantomx_equals_the_urdf() {
    let from_file = HexapodModel::from_urdf_file(URDF_PATH).expect("URDF validates");
    let builtin = HexapodModel::phantomx();
    assert_eq!(from_file.stance(), builtin.stance());
    assert!(close(from_file.total_mass(), builtin.total_mass()));
    let pairs = std::iter::once((from_file.body(), builtin.body())).chain(
        LegId::ALL.into_iter().flat_map(|l| {
            from_file
                .leg(l)
                .links
                .iter()
                .zip(builtin.leg(l).links.iter())
        }),
    );
    for (a, b) in pairs {
        assert!(close(a.mass, b.mass));
        assert!(a.com.iter().zip(b.com.iter()).all(|(x, y)| close(*x, *y)));
        assert!(
            a.inertia
                .iter()
                .zip(b.inertia.iter())
                .all(|(x, y)| close(*x, *y))
        );
    }
    for leg in LegId::ALL {
        let (a, b) = (from_file.leg(leg), builtin.leg(leg));
        assert_eq!(a.id, b.id);
        for (x, y) in [
            (a.epsilon, b.epsilon),
            (a.coxa_length, b.coxa_length),
            (a.femur_length, b.femur_length),
            (a.tibia_length, b.tibia_length),
        ] {
            assert!(close(x, y), "{leg}: {x} vs {y}");
        }
        assert!((a.mount - b.mount).norm() < 1e-15);
        for (la, lb) in a.limits.iter().zip(&b.limits) {
            assert!(close(la.lower, lb.lower) && close(la.upper, lb.upper));
            assert!(close(la.velocity, lb.velocity) && close(la.effort, lb.effort));
        }
    }
}

/// The URDF with `from` replaced by `to` (exactly once).
fn edited(from: &str, to: &str) -> Result<HexapodModel, ModelError> {
    assert_eq!(
        URDF.matches(from).count(),
        1,
        "edit anchor `{from}` must be unique"
    );
    HexapodModel::from_urdf_str(&URDF.replacen(from, to, 1))
}

#[test]
fn malformed_urdf_is_a_parse_error() {
    let e = HexapodModel::from_urdf_str("<robot name=\"x\"><link name=").unwrap_err();
    assert!(matches!(e, ModelError::Urdf(_)), "{e:?}");
    let e = HexapodModel::from_urdf_file("/nonexistent/robot.urdf").unwrap_err();
    assert!(e.to_string().contains("/nonexistent/robot.urdf"), "{e}");
}

#[test]
fn missing_leg_names_its_joint() {
    let e = edited(
        "<joint name=\"rr_coxa_joint\"",
        "<joint name=\"rr_coxa_joint_renamed\"",
    )
    .unwrap_err();
    assert_eq!(e, ModelError::MissingJoint("rr_coxa_joint".into()));
    let e = edited("<link name=\"base_link\">", "<link name=\"chassis\">").unwrap_err();
    assert_eq!(e, ModelError::MissingLink("base_link".into()));
}

#[test]
fn extra_leg_is_rejected() {
    let extra = r#"<joint name="lx_coxa_joint" type="revolute">
    <parent link="base_link"/><child link="lx_coxa_link"/>
    <origin xyz="0.2 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="6" effort="1.5"/>
  </joint>
  <link name="lx_coxa_link"/>
</robot>"#;
    let e = HexapodModel::from_urdf_str(&URDF.replace("</robot>", extra)).unwrap_err();
    assert_eq!(
        e,
        ModelError::Unexpected {
            kind: "joint",
            name: "lx_coxa_joint".into()
        }
    );
}

#[test]
fn wrong_axis_type_order_and_origin_are_named() {
    let femur = "<joint name=\"lm_femur_joint\" type=\"revolute\">\n    <parent link=\"lm_coxa_link\"/>\n    <child link=\"lm_femur_link\"/>\n    <origin xyz=\"0.052 0 0\" rpy=\"0 0 0\"/>\n    <axis xyz=\"0 1 0\"/>";
    let e = edited(
        femur,
        &femur.replace("<axis xyz=\"0 1 0\"/>", "<axis xyz=\"0 -1 0\"/>"),
    )
    .unwrap_err();
    assert!(
        matches!(&e, ModelError::JointAxis { name, .. } if name == "lm_femur_joint"),
        "{e:?}"
    );
    let e = edited(
        femur,
        &femur.replace("type=\"revolute\"", "type=\"continuous\""),
    )
    .unwrap_err();
    assert!(
        matches!(&e, ModelError::JointType { name, found, .. } if name == "lm_femur_joint" && found == "continuous"),
        "{e:?}"
    );
    let e = edited(
        femur,
        &femur.replace(
            "<parent link=\"lm_coxa_link\"/>",
            "<parent link=\"base_link\"/>",
        ),
    )
    .unwrap_err();
    assert!(
        matches!(&e, ModelError::JointOrder { name, expected, .. } if name == "lm_femur_joint" && expected == "lm_coxa_link"),
        "{e:?}"
    );
    let e = edited(
        femur,
        &femur.replace("xyz=\"0.052 0 0\"", "xyz=\"0.052 0.01 0\""),
    )
    .unwrap_err();
    assert!(
        matches!(&e, ModelError::JointOrigin { name, .. } if name == "lm_femur_joint"),
        "{e:?}"
    );
}

#[test]
fn bad_inertials_and_limits_are_named() {
    let e = edited("<mass value=\"0.8\"/>", "<mass value=\"0\"/>").unwrap_err();
    assert!(
        matches!(
            e,
            ModelError::NonPositiveMass {
                link: "base_link",
                ..
            }
        ),
        "{e:?}"
    );
    let e = edited("<inertia ixx=\"0.001635\"", "<inertia ixx=\"-0.001635\"").unwrap_err();
    assert!(
        matches!(
            e,
            ModelError::InvalidInertia {
                link: "base_link",
                ..
            }
        ),
        "{e:?}"
    );
    let rm_tibia_limit = "<joint name=\"rm_tibia_joint\" type=\"revolute\">\n    <parent link=\"rm_femur_link\"/>\n    <child link=\"rm_tibia_link\"/>\n    <origin xyz=\"0.066 0 0\" rpy=\"0 0 0\"/>\n    <axis xyz=\"0 1 0\"/>\n    <limit lower=\"-0.44505895925855404\" upper=\"2.530727415391778\"";
    let e = edited(
        rm_tibia_limit,
        &rm_tibia_limit.replace(
            "lower=\"-0.44505895925855404\" upper=\"2.530727415391778\"",
            "lower=\"2.530727415391778\" upper=\"-0.44505895925855404\"",
        ),
    )
    .unwrap_err();
    assert!(
        matches!(
            e,
            ModelError::InvalidLimits {
                leg: LegId::RM,
                joint: hexapod::core::Joint::Tibia,
                ..
            }
        ),
        "{e:?}"
    );
}
