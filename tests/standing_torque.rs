//! A standing robot in the simulator settles with joint torques close to the dynamic model's
//! static prediction.
//!
//! Six feet on the ground are statically indeterminate: eq (53)'s pseudo-inverse picks the
//! minimum-norm contact forces (no horizontal friction), while the settled simulation locks in
//! inward friction at each foot. The model is therefore evaluated with the contact forces the
//! simulator measured, τ = τ_a − (R J_l)ᵀ f_l per leg at the contact point (the stance-leg
//! row of (53) with its force given); the minimum-norm prediction and the simulated feet both carry the weight.

use hexapod::core::dynamics::{DynamicsData, DynamicsModel, State};
use hexapod::core::{HexapodModel, JointAngles, JointTargets, PerLeg, Platform};
use hexapod_sim::{Scene, SimConfig, SimPlatform};
use nalgebra::Vector6;

#[test]
fn standing_torques_match_the_static_model() {
    let model = HexapodModel::phantomx();
    let mut sim = SimPlatform::new(&model, &SimConfig::default(), &Scene::flat()).unwrap();
    let targets = JointTargets {
        position: model.neutral_joints().to_array(),
        ..JointTargets::default()
    };
    sim.write(&targets).unwrap();
    sim.advance(1.5).unwrap();
    // Average the servo torques over 0.5 s: the AX-12A model dithers by a tick.
    let mut tau_sim = [0.0; 18];
    let mut force = [nalgebra::Vector3::zeros(); 6];
    let n = 50;
    for _ in 0..n {
        sim.advance(0.01).unwrap();
        for (a, t) in tau_sim.iter_mut().zip(sim.motor_torques()) {
            *a += t / f64::from(n);
        }
        for (a, f) in force.iter_mut().zip(sim.world().feet().0) {
            *a += f.force / f64::from(n);
        }
    }
    let world = sim.world();
    let q = PerLeg::<JointAngles>::from_array(&world.joint_positions());
    let body = Vector6::from(world.body_pose().x_b);
    let dm = DynamicsModel::new(&model);
    let mut data = DynamicsData::new(&dm);
    data.update(&dm, &State::at_rest(body, &q)).unwrap();
    let predicted = data.torques(&PerLeg([true; 6])).unwrap();
    let r = world.body_pose().isometry.rotation;
    let mut tau_model = *data.tau_a();
    let body_iso = world.body_pose().isometry;
    let radius = SimConfig::default().geometry.foot_radius;
    for leg in hexapod::core::LegId::ALL {
        // The ground pushes at the contact point, one foot-sphere radius below the foot frame.
        let f = force[leg.index()];
        let frames = model.leg_frames(leg, &q[leg]);
        let contact =
            body_iso * nalgebra::Point3::from(frames.foot) - nalgebra::Vector3::z() * radius;
        let joints = [
            (frames.coxa, nalgebra::Vector3::z()),
            (frames.femur, nalgebra::Vector3::y()),
            (frames.tibia, nalgebra::Vector3::y()),
        ];
        for (c, (frame, axis)) in joints.iter().enumerate() {
            let origin = body_iso * nalgebra::Point3::from(frame.translation.vector);
            let axis = r * (frame.rotation * axis);
            tau_model[3 * leg.index() + c] -= axis.dot(&(contact - origin).cross(&f));
        }
    }
    // The minimum-norm prediction carries the weight exactly, and so do the simulated feet.
    let fz_model: f64 = predicted.contact_forces.0.iter().map(|f| f.z).sum();
    let fz_sim: f64 = force.iter().map(|f| f.z).sum();
    let weight = model.total_mass() * hexapod::core::dynamics::STANDARD_GRAVITY;
    assert!(
        (fz_model - weight).abs() < 1e-9 * weight,
        "{fz_model} vs {weight}"
    );
    assert!(
        (fz_sim - weight).abs() < 0.02 * weight,
        "{fz_sim} vs {weight}"
    );
    // Femur and tibia carry the weight: compare them against the largest model torque.
    let scale = (0..18)
        .filter(|k| k % 3 != 0)
        .map(|k| tau_model[k].abs())
        .fold(0.0, f64::max);
    let mut worst = 0.0f64;
    for k in (0..18).filter(|k| k % 3 != 0) {
        worst = worst.max((tau_sim[k] - tau_model[k]).abs());
    }
    eprintln!("sim   {tau_sim:.3?}\nmodel {:.3?}", tau_model.as_slice());
    assert!(
        scale > 0.05,
        "the stance loads the femur and tibia: {scale}"
    );
    assert!(
        worst <= 0.10 * scale,
        "largest femur/tibia difference {worst:.4} N·m is over 10% of {scale:.4} N·m"
    );
}

/// The compliant stance-force model predicts the settled standing torques from the model
/// alone (no measured forces): the AX-12A springs, feet pinned where the servos' goals put
/// them, sag under the weight and press the friction into the feet that (53)'s minimum norm
/// lacks. Its worst femur/tibia error is a fraction of (53)'s. No deflection is given: the
/// goals are the neutral stance and the feet stand where it put them.
#[test]
fn compliant_legs_predict_the_standing_friction() {
    use hexapod::core::dynamics::Compliance;
    let model = HexapodModel::phantomx();
    let mut sim = SimPlatform::new(&model, &SimConfig::default(), &Scene::flat()).unwrap();
    let neutral = model.neutral_joints();
    sim.write(&JointTargets {
        position: neutral.to_array(),
        ..JointTargets::default()
    })
    .unwrap();
    sim.advance(1.5).unwrap();
    let mut tau_sim = [0.0; 18];
    let n = 50;
    for _ in 0..n {
        sim.advance(0.01).unwrap();
        for (a, t) in tau_sim.iter_mut().zip(sim.motor_torques()) {
            *a += t / f64::from(n);
        }
    }
    let world = sim.world();
    let q = PerLeg::<JointAngles>::from_array(&world.joint_positions());
    let body = Vector6::from(world.body_pose().x_b);
    let dm = DynamicsModel::new(&model);
    let mut data = DynamicsData::new(&dm);
    data.update(&dm, &State::at_rest(body, &q)).unwrap();
    let ip = PerLeg([true; 6]);
    let paper = data.torques(&ip).unwrap().tau;
    let springs = data
        .compliant_torques(&ip, &Compliance::default())
        .unwrap()
        .tau;
    let worst = |tau: &nalgebra::SVector<f64, 18>| {
        (0..18)
            .filter(|k| k % 3 != 0)
            .map(|k| (tau_sim[k] - tau[k]).abs())
            .fold(0.0, f64::max)
    };
    let (e_paper, e_springs) = (worst(&paper), worst(&springs));
    eprintln!(
        "sim     {tau_sim:.3?}\n(53)    {:.3?}\nsprings {:.3?}",
        paper.as_slice(),
        springs.as_slice()
    );
    eprintln!("worst femur/tibia error: (53) {e_paper:.4} N·m, compliant {e_springs:.4} N·m");
    // Measured: (53) 0.184 N·m (the tibia's sign wrong), compliant 0.012 N·m.
    assert!(e_paper > 0.1, "{e_paper}");
    assert!(
        e_springs < 0.03 && e_springs < 0.2 * e_paper,
        "{e_springs} vs {e_paper}"
    );
}
