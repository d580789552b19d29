//! Algorithm 1 against a synthetic plant: joints track their targets exactly, except that a
//! foot cannot go below the true ground; the sensed loads are the dynamic model's (53)
//! torques for the feet that touch it. The controller believes the ground is flat at z = 0.
//! The closed loop must stop a foot on ground that is higher than believed (overstep case)
//! and lower a foot to ground that is lower (hanging case); the stock controller must do
//! neither.

use hexapod_core::dynamics::{DynamicsData, DynamicsModel, State};
use hexapod_core::gait::LegPhase;
use hexapod_core::terrain::{Block, Boxes, Flat, Ramp};
use hexapod_core::touchdown::{ClosedLoopData, FootContact, TouchdownConfig, TouchdownCounts};
use hexapod_core::{
    Command, Controller, ControllerConfig, ControllerData, Feedback, GaitKind, HexapodModel,
    JointAngles, LegId, PerLeg, Point3, Terrain, TickInput, Twist,
};
use nalgebra::{Vector2, Vector3, Vector6};

const DT: f64 = 0.02;

/// The plant's reading after the targets of the last tick: each foot where its target
/// puts it, or on the true ground if that is higher; loads from (53) with the touching feet.
fn plant(model: &HexapodModel, data: &ControllerData, ground: &dyn Terrain) -> Feedback {
    plant_at(model, data, ground, *data.joints())
}

/// [`plant`] with the joints at `q` instead of at their targets (a plant that lags).
fn plant_at(
    model: &HexapodModel,
    data: &ControllerData,
    ground: &dyn Terrain,
    mut q: PerLeg<JointAngles>,
) -> Feedback {
    let t_gb = data.locomotion().t_gb();
    let mut fb = Feedback {
        valid: [true; 18],
        ..Feedback::default()
    };
    let mut touching = PerLeg([false; 6]);
    for leg in LegId::ALL {
        let mut p = t_gb * Point3::from(model.leg_fk(leg, &q[leg]));
        let h = ground.height(p.x, p.y);
        if p.z <= h + 1e-9 {
            touching[leg] = true;
            p.z = h;
            q[leg] = model
                .leg_ik(leg, &t_gb.inverse_transform_point(&p).coords)
                .unwrap();
        }
    }
    fb.position = q.to_array();
    let (rx, ry, rz) = t_gb.rotation.euler_angles();
    let x = t_gb.translation.vector;
    let dm = DynamicsModel::new(model);
    let mut dyn_data = DynamicsData::new(&dm);
    dyn_data
        .update(
            &dm,
            &State::at_rest(Vector6::new(x.x, x.y, x.z, rx, ry, rz), &q),
        )
        .unwrap();
    let tau = dyn_data
        .torques(&touching)
        .map_or(*dyn_data.tau_a(), |t| t.tau);
    fb.load.copy_from_slice(tau.as_slice());
    fb
}

struct Run {
    data: ControllerData,
    /// Lowest commanded world z of the watched leg's foot in the lowering half of its
    /// swings (m).
    lowest_goal: f64,
    /// Lowest and highest goal z of the watched leg while the closed loop held it (m).
    held: [f64; 2],
    /// Ticks in which the gait waited.
    waiting: u32,
}

/// Walks 3 s of tripod at 0.04 m/s on `ground`, believing it flat; watches `watch`'s goals
/// in the lowering half of its swings while they are at least 15 mm past world x = `from`.
fn walk(touchdown: Option<TouchdownConfig>, ground: &dyn Terrain, watch: LegId, from: f64) -> Run {
    walk_with(touchdown, &|m, d| plant(m, d, ground), watch, from)
}

/// [`walk`] with the feedback made by `sense` from the controller's data.
fn walk_with(
    touchdown: Option<TouchdownConfig>,
    sense: &dyn Fn(&HexapodModel, &ControllerData) -> Feedback,
    watch: LegId,
    from: f64,
) -> Run {
    walk_believing(touchdown, &Flat::default(), sense, watch, from)
}

/// The PhantomX, its controller with `touchdown` (None: stock), and the walk command: tripod
/// at 40 mm/s forward.
fn tripod_walker(touchdown: Option<TouchdownConfig>) -> (HexapodModel, Controller, Command) {
    let model = HexapodModel::phantomx();
    let controller = Controller::new(
        &model,
        ControllerConfig {
            touchdown,
            ..ControllerConfig::default()
        },
    )
    .unwrap();
    let cmd = Command {
        twist: Twist::new(0.04, 0.0, 0.0),
        gait: GaitKind::Tripod.gait(),
        ..Command::default()
    };
    (model, controller, cmd)
}

/// [`walk_with`] believing the ground is `believed`.
fn walk_believing(
    touchdown: Option<TouchdownConfig>,
    believed: &dyn Terrain,
    sense: &dyn Fn(&HexapodModel, &ControllerData) -> Feedback,
    watch: LegId,
    from: f64,
) -> Run {
    let seconds = 3.0;
    let (model, controller, cmd) = tripod_walker(touchdown);
    let mut data = controller.init(&cmd, believed).unwrap();
    let mut lowest_goal = f64::INFINITY;
    let mut waiting = 0;
    let mut held = [f64::INFINITY, f64::NEG_INFINITY];
    for _ in 0..(seconds / DT).round() as usize {
        let feedback = sense(&model, &data);
        controller
            .tick(
                &mut data,
                &TickInput {
                    command: &cmd,
                    feedback: &feedback,
                    terrain: believed,
                    dt: DT,
                },
            )
            .unwrap();
        waiting += u32::from(data.waiting());
        let p = data.locomotion().foot_world(watch);
        if contact(&data, watch) == FootContact::Held && p.x > from + 0.015 {
            held = [held[0].min(p.z), held[1].max(p.z)];
        }
        let goal = data.locomotion().foot_world(watch);
        if let LegPhase::Swing(s) = data.leg_phase(watch)
            && s.progress() >= 0.5
            && goal.x > from + 0.015
        {
            lowest_goal = lowest_goal.min(goal.z);
        }
    }
    Run {
        data,
        lowest_goal,
        held,
        waiting,
    }
}

/// A strip of ground at height `top` (m) from `behind` m behind the right-front foot's
/// neutral endpoint to 0.5 m ahead of it, 0.1 m wide; flat at 0 elsewhere. Returns the strip
/// and its rear edge x (m).
fn strip_under_rf(top: f64, behind: f64) -> (Boxes, f64) {
    let from = HexapodModel::phantomx().neutral_foot(LegId::RF).x - behind;
    let strip = strip_under(LegId::RF, top, behind);
    (Boxes::new(0.0, vec![strip]).unwrap(), from)
}

/// A 0.1 m wide strip with its top at `top` (m) under `leg`'s path: from `behind` (m) behind
/// its neutral foot to 0.5 m past it.
fn strip_under(leg: LegId, top: f64, behind: f64) -> Block {
    let foot = HexapodModel::phantomx().neutral_foot(leg);
    let from = foot.x - behind;
    let length = foot.x + 0.5 - from;
    Block {
        center: [from + 0.5 * length, foot.y],
        size: [length, 0.1],
        yaw: 0.0,
        top,
    }
}

/// `base` with the footprint of `strip` moved up by `dz` (m).
struct StripOn<'a> {
    base: &'a dyn Terrain,
    strip: Block,
    dz: f64,
}

impl Terrain for StripOn<'_> {
    fn height(&self, x: f64, y: f64) -> f64 {
        let on = self.strip.contains(x, y);
        self.base.height(x, y) + if on { self.dz } else { 0.0 }
    }

    fn gradient(&self, x: f64, y: f64) -> Vector2<f64> {
        self.base.gradient(x, y)
    }
}

/// The closed loop's state of `leg` (stance for the stock controller).
fn contact(data: &ControllerData, leg: LegId) -> FootContact {
    data.closed_loop()
        .map_or(FootContact::Stance, |c| c.leg(leg).contact)
}

/// The closed loop's counts (all zero for the stock controller).
fn counts_of(run: &Run) -> TouchdownCounts {
    run.data
        .closed_loop()
        .map(|c| *c.counts())
        .unwrap_or_default()
}

/// The closed loop's data (panics for the stock controller).
fn closed(run: &Run) -> &ClosedLoopData {
    run.data.closed_loop().expect("the closed loop runs")
}

fn body_height(run: &Run) -> f64 {
    run.data.locomotion().t_gb().translation.vector.z
}

#[test]
fn a_foot_stops_on_ground_higher_than_believed() {
    // A 20 mm slab under the whole walk ahead of the right-front foot's start.
    let (slab, from) = strip_under_rf(0.02, -0.01);
    let closed = walk(Some(TouchdownConfig::default()), &slab, LegId::RF, from);
    let stock = walk(None, &slab, LegId::RF, from);
    let counts = counts_of(&closed);
    assert!(counts.early >= 1, "{counts:?}");
    // Stopped on the slab: once contact was sensed the goal was the FK-measured contact point
    // (this plant tracks exactly: no compliance sag), not the deeper planned touchdown.
    let [lo, hi] = closed.held;
    assert!(
        (lo - 0.02).abs() < 1e-6 && (hi - 0.02).abs() < 1e-6,
        "held at {lo}..{hi}"
    );
    let contact = self::closed(&closed).leg(LegId::RF).contact_point;
    assert!(
        contact.is_none_or(|p| (p.z - 0.02).abs() < 1e-6),
        "{contact:?}"
    );
    // The stock controller drives the foot to the believed ground, 20 mm into the slab.
    assert!(
        stock.lowest_goal < 0.001,
        "stock lowest goal {}",
        stock.lowest_goal
    );
    assert_eq!(counts_of(&stock).early, 0);
}

/// The right-front leg's closed-loop state after every tick of [`walk`] on `ground`:
/// whether the controller estimated it touching (`ControllerData::touching`), and its
/// contact state.
fn rf_estimates(config: TouchdownConfig, ground: &dyn Terrain) -> Vec<(bool, FootContact)> {
    rf_estimates_with(config, &|m, d| plant(m, d, ground)).0
}

/// [`rf_estimates`] with the feedback made by `sense`, and the closed loop's counts.
fn rf_estimates_with(
    config: TouchdownConfig,
    sense: &dyn Fn(&HexapodModel, &ControllerData) -> Feedback,
) -> (Vec<(bool, FootContact)>, TouchdownCounts) {
    let states = std::cell::RefCell::new(Vec::new());
    let record = |m: &HexapodModel, d: &ControllerData| {
        states
            .borrow_mut()
            .push((d.touching(LegId::RF), contact(d, LegId::RF)));
        sense(m, d)
    };
    let run = walk_with(Some(config), &record, LegId::RF, -1.0);
    (states.into_inner(), counts_of(&run))
}

/// A foot that strikes ground higher than believed loads its servos at once: the contact
/// estimate says so in that tick, while the hold waits the plain test's second tick (a
/// strike on an edge would slide off). Without the impact test the estimate is the hold.
#[test]
fn a_struck_foot_is_estimated_touching_a_tick_before_it_is_held() {
    let (slab, _) = strip_under_rf(0.02, -0.01);
    let lowering = |c: FootContact| matches!(c, FootContact::Lowering);
    let early = |config| {
        let states = rf_estimates(config, &slab);
        let onsets: Vec<usize> = (1..states.len())
            .filter(|&k| states[k].1 == FootContact::Held && lowering(states[k - 1].1))
            .collect();
        assert!(onsets.len() >= 3, "{} holds from lowering", onsets.len());
        onsets.iter().filter(|&&k| states[k - 1].0).count()
    };
    assert_eq!(
        TouchdownConfig::default().impact_threshold,
        Some(TouchdownConfig::default().threshold)
    );
    // This plant's loads are the model's, a full share: llr ≈ 7.3 a tick. The simulated
    // strike's impact loads its servos two to five times that.
    let config = TouchdownConfig {
        impact_threshold: Some(6.0),
        ..TouchdownConfig::default()
    };
    // Every hold from lowering on the slab was estimated touching in the tick before it.
    let held = rf_estimates(config, &slab)
        .windows(2)
        .filter(|w| w[1].1 == FootContact::Held && lowering(w[0].1))
        .count();
    assert_eq!(early(config), held);
    let off = TouchdownConfig {
        impact_threshold: None,
        ..config
    };
    assert_eq!(early(off), 0);
}

/// A lowering foot pushed 3 N backwards (against an obstacle's face) is estimated
/// touching, but never held: its load carries nothing, and the hold is for ground.
#[test]
fn a_foot_pressed_sideways_touches_but_is_not_held() {
    let run = |config: TouchdownConfig| {
        rf_estimates_with(config, &|m, d| {
            let mut fb = plant(m, d, &Flat::default());
            if contact(d, LegId::RF) == FootContact::Lowering {
                let i = 3 * LegId::RF.index();
                let q = JointAngles::new(fb.position[i], fb.position[i + 1], fb.position[i + 2]);
                let push = m.leg_jacobian(LegId::RF, &q).transpose() * Vector3::new(-3.0, 0.0, 0.0);
                for k in 0..3 {
                    fb.load[i + k] -= push[k];
                }
            }
            fb
        })
    };
    let (states, counts) = run(TouchdownConfig::default());
    assert_eq!(counts.early, 0, "{counts:?}");
    let lowering: Vec<bool> = states
        .windows(2)
        .filter(|w| w[0].1 == FootContact::Lowering && w[1].1 == FootContact::Lowering)
        .map(|w| w[1].0)
        .collect();
    assert!(lowering.len() >= 10, "{} lowering ticks", lowering.len());
    assert!(lowering.iter().all(|&t| t));
    let off = TouchdownConfig {
        side_force: None,
        ..TouchdownConfig::default()
    };
    let (states, _) = run(off);
    assert!(states.iter().all(|s| s.1 != FootContact::Lowering || !s.0));
}

/// A leg carried 7 mm above level believed ground (a shin on an edge the foot hangs
/// beside) is held on the believed ground, and while its foot is measured there, 7 mm
/// above its hold point, it is estimated not touching, also in the tick the gait lands it;
/// 2 mm up it is within the arrival band and touches. In stance every foot touches.
#[test]
fn a_held_foot_measured_above_its_hold_point_is_not_touching() {
    let touching_while_held = |height| {
        let (strip, _) = strip_under_rf(height, 0.1);
        let states = rf_estimates(TouchdownConfig::default(), &strip);
        let held: Vec<bool> = states
            .iter()
            .filter(|s| s.1 == FootContact::Held)
            .map(|s| s.0)
            .collect();
        assert!(held.len() >= 5, "{} held ticks", held.len());
        held.iter().filter(|&&t| t).count() as f64 / held.len() as f64
    };
    assert_eq!(touching_while_held(0.007), 0.0);
    let (strip, _) = strip_under_rf(0.007, 0.1);
    let states = rf_estimates(TouchdownConfig::default(), &strip);
    assert!(states.iter().all(|s| s.1 != FootContact::Stance || s.0));
    assert_eq!(touching_while_held(0.002), 1.0);
}

#[test]
fn a_lagging_foot_sensed_after_its_planned_touchdown_is_held_where_it_touched() {
    // Joints that reach their targets three ticks late (60 ms, like loaded AX-12As at the
    // end of a 0.2 s swing): the foot meets a 12 mm slab after its planned touchdown time,
    // while its goal is already on the believed ground. It must be held on the slab (the
    // ground is judged by height, not by time), not pushed 12 mm into it.
    let (slab, from) = strip_under_rf(0.012, -0.01);
    let history = std::cell::RefCell::new(std::collections::VecDeque::new());
    let sense = |m: &HexapodModel, d: &ControllerData| {
        let mut h = history.borrow_mut();
        h.push_back(*d.joints());
        let q = if h.len() > 3 {
            h.pop_front().unwrap()
        } else {
            h[0]
        };
        plant_at(m, d, &slab, q)
    };
    let run = walk_with(Some(TouchdownConfig::default()), &sense, LegId::RF, from);
    let counts = counts_of(&run);
    assert!(counts.on_time + counts.late >= 1, "{counts:?}");
    let [lo, hi] = run.held;
    assert!(
        (lo - 0.012).abs() < 1.5e-3 && (hi - 0.012).abs() < 1.5e-3,
        "held at {lo}..{hi}"
    );
}

#[test]
fn a_foot_is_lowered_to_ground_lower_than_believed() {
    // The ground is 25 mm lower everywhere the right-front foot can step after its first
    // lift-off: a pit under its swing targets.
    let (pit, from) = strip_under_rf(-0.025, 0.02);
    let config = TouchdownConfig::default();
    let closed = walk(Some(config), &pit, LegId::RF, from);
    let counts = counts_of(&closed);
    // Three 10 mm steps reach the pit floor; the gait waited meanwhile.
    assert!(counts.late >= 1 && counts.steps >= 3, "{counts:?}");
    assert!(closed.waiting > 0);
    assert!(
        closed.lowest_goal < -0.025 + 1e-3,
        "lowest goal {}",
        closed.lowest_goal
    );
    assert!(closed.lowest_goal > -0.025 - config.search_speed * DT - 1e-3);
    // Where the leg was stopped, the foot is on the pit floor.
    let stock = walk(None, &pit, LegId::RF, from);
    assert!(
        stock.lowest_goal > -1e-9,
        "stock never lowers below the believed ground"
    );
    assert_eq!(counts_of(&stock), Default::default());
    // The body stays where planned in both.
    assert!((body_height(&closed) - body_height(&stock)).abs() < 1e-9);
}

#[test]
fn ground_out_of_reach_ends_the_search_at_the_depth_limit() {
    let (cliff, from) = strip_under_rf(-0.5, 0.02);
    let config = TouchdownConfig {
        max_depth: 0.03,
        ..TouchdownConfig::default()
    };
    let run = walk(Some(config), &cliff, LegId::RF, from);
    let counts = counts_of(&run);
    assert!(counts.not_found >= 1, "{counts:?}");
    assert!(run.lowest_goal > -0.03 - 1e-9 && run.lowest_goal < -0.03 + 1e-3);
    // The gait went on: the leg swung again after giving up.
    assert!(run.data.gait().phase().is_finite());
}

#[test]
fn on_flat_ground_every_touchdown_is_sensed_where_planned() {
    let run = walk(
        Some(TouchdownConfig::default()),
        &Flat::default(),
        LegId::RF,
        3.0,
    );
    let counts = counts_of(&run);
    assert_eq!(counts.early, 0, "{counts:?}");
    assert_eq!(counts.late, 0, "{counts:?}");
    assert!(counts.on_time >= 12, "{counts:?}");
    assert!(run.lowest_goal > -1e-9);
    for leg in LegId::ALL {
        if let LegPhase::Stance = run.data.leg_phase(leg) {
            assert_eq!(contact(&run.data, leg), FootContact::Stance);
        }
    }
    assert!(run.data.model_torques().is_some());
}

/// Where contact is expected (a foot waiting at its planned touchdown) a lower CUSUM
/// threshold, one tick of evidence, decides sooner: the gait waits fewer ticks on flat
/// ground, and every touchdown is still sensed on time, none early. (Without the seat
/// test, which on this plant's exact flat ground decides as soon.)
#[test]
fn a_ground_threshold_shortens_the_wait_at_the_planned_touchdown() {
    let quick = TouchdownConfig {
        seat_threshold: None,
        ..TouchdownConfig::default()
    };
    let slow = TouchdownConfig {
        ground_threshold: None,
        ..quick
    };
    let slow = walk(Some(slow), &Flat::default(), LegId::RF, 3.0);
    let run = walk(Some(quick), &Flat::default(), LegId::RF, 3.0);
    let counts = counts_of(&run);
    assert_eq!((counts.early, counts.late), (0, 0), "{counts:?}");
    assert!(counts.on_time >= counts_of(&slow).on_time, "{counts:?}");
    assert!(
        run.waiting < slow.waiting,
        "waited {} ticks, {} without the ground threshold",
        run.waiting,
        slow.waiting
    );
}

/// Ticks the right-front foot searched at its planned touchdown per touchdown, walking with
/// `config` on flat ground except that, while it searches or is held, something `height`
/// (m) above the believed ground carries it (as the edge of an obstacle carries a shin).
fn searching_ticks_per_touchdown(config: TouchdownConfig, height: f64) -> f64 {
    shin_walk(config, height).0
}

/// [`searching_ticks_per_touchdown`], and the lowest and highest goal z (m) of the held foot.
fn shin_walk(config: TouchdownConfig, height: f64) -> (f64, [f64; 2]) {
    let (strip, _) = strip_under_rf(height, 0.1);
    let flat = Flat::default();
    let (holds, counts) = carried_walk(config, &flat, &strip, &flat);
    assert_eq!(counts.early, 0, "{counts:?}");
    assert!(holds.len() >= 5, "{} holds", holds.len());
    let searched: u32 = holds.iter().map(|h| h.searched).sum();
    let held = holds
        .iter()
        .fold([f64::INFINITY, f64::NEG_INFINITY], |[lo, hi], h| {
            [lo.min(h.above[0]), hi.max(h.above[1])]
        });
    (f64::from(searched) / holds.len() as f64, held)
}

/// One hold of the right-front foot in [`carried_walk`].
struct Hold {
    /// Ticks it searched at its planned touchdown before the hold.
    searched: u32,
    /// Lowest and highest height (m) of its goal above the believed ground while held.
    above: [f64; 2],
}

/// Walks with `config` believing `believed`, which is the true ground except that, while
/// the right-front foot searches or is held, `carrier` carries it, and while it swings,
/// `approach` does. Returns the right-front foot's holds in order, and the closed loop's
/// counts.
fn carried_walk(
    config: TouchdownConfig,
    believed: &dyn Terrain,
    carrier: &dyn Terrain,
    approach: &dyn Terrain,
) -> (Vec<Hold>, TouchdownCounts) {
    carried_walk_sharing(config, believed, carrier, approach, 1.0)
}

/// [`carried_walk`] with the right-front leg's sensed load, while it searches, only `share`
/// of the way from its swing torques to its touchdown torques (a foot that touches before
/// the ground carries it).
fn carried_walk_sharing(
    config: TouchdownConfig,
    believed: &dyn Terrain,
    carrier: &dyn Terrain,
    approach: &dyn Terrain,
    share: f64,
) -> (Vec<Hold>, TouchdownCounts) {
    let holds = std::cell::RefCell::new(Vec::<Hold>::new());
    let searched = std::cell::Cell::new(0u32);
    let was_held = std::cell::Cell::new(false);
    let sense = |m: &HexapodModel, d: &ControllerData| {
        let c = contact(d, LegId::RF);
        let held = c == FootContact::Held;
        if matches!(c, FootContact::Searching { .. }) {
            searched.set(searched.get() + 1);
        }
        if held {
            let g = d.locomotion().foot_world(LegId::RF);
            let above = g.z - believed.height(g.x, g.y);
            let mut holds = holds.borrow_mut();
            if !was_held.get() {
                holds.push(Hold {
                    searched: searched.replace(0),
                    above: [above; 2],
                });
            }
            let last = holds.last_mut().expect("a hold");
            last.above = [last.above[0].min(above), last.above[1].max(above)];
        }
        was_held.set(held);
        let ground = match c {
            FootContact::Held | FootContact::Searching { .. } => carrier,
            FootContact::Swing | FootContact::Lowering => approach,
            FootContact::Stance => believed,
        };
        let mut feedback = plant(m, d, ground);
        if matches!(c, FootContact::Searching { .. }) {
            // No foot touches 1 m down: the loads are the swing torques.
            let free = plant(m, d, &Flat { height: -1.0 });
            let i = 3 * LegId::RF.index();
            for k in i..i + 3 {
                feedback.load[k] = free.load[k] + share * (feedback.load[k] - free.load[k]);
            }
        }
        feedback
    };
    let run = walk_believing(Some(config), believed, &sense, LegId::RF, -1.0);
    (holds.into_inner(), counts_of(&run))
}

/// On a slope, contact is expected in the level-ground band: a foot carried 3 mm above the
/// believed 10° ramp at its planned touchdown (more than `slope_snap`, 1 mm) is decided in
/// one tick, and held where it was sensed, not on the believed ground. (The first
/// touchdown: later ones follow the terrain-aided odometry, which learns from it.)
#[test]
fn on_a_slope_a_foot_near_the_believed_ground_is_decided_in_one_tick() {
    let angle = 10f64.to_radians();
    let believed = Ramp::new(angle, [-0.5, 0.0], 0.0, 0.0).unwrap();
    let strip = |dz| StripOn {
        base: &believed,
        strip: strip_under(LegId::RF, 0.0, 0.1),
        dz,
    };
    // The foot meets nothing before its planned touchdown; there the ground is 3 mm up.
    let (raised, sunk) = (strip(0.003), strip(-0.01));
    let first = |config| {
        let (holds, _) = carried_walk(config, &believed, &raised, &sunk);
        holds.into_iter().next().expect("the foot is held")
    };
    let quick = first(TouchdownConfig::default());
    assert_eq!(quick.searched, 1);
    // Held on the raised ground (this plant has no compliance sag).
    let [lo, hi] = quick.above;
    assert!(
        (lo - 0.003).abs() < 1e-4 && (hi - 0.003).abs() < 1e-4,
        "held {lo}..{hi} above the believed ground"
    );
    let slow = first(TouchdownConfig {
        ground_threshold: None,
        ..TouchdownConfig::default()
    });
    assert!(slow.searched >= 2, "{} ticks", slow.searched);
}

/// A searching foot seated on level believed ground whose load shows only a third of its
/// share (it touches, but the ground does not carry it yet) is declared in the first tick
/// with the seat threshold. Without it neither the ground threshold nor the plain test
/// sees contact in such a load, and the leg, unable to go lower, stalls. Where the believed
/// ground slopes, the seat test does not apply.
#[test]
fn a_foot_seated_on_level_ground_is_declared_before_its_load_shows() {
    let seat = TouchdownConfig::default();
    assert_eq!(seat.seat_threshold, Some(-5.0));
    let off = TouchdownConfig {
        seat_threshold: None,
        ..seat
    };
    let flat = Flat::default();
    let walk = |config, believed: &dyn Terrain| {
        carried_walk_sharing(config, believed, believed, believed, 1.0 / 3.0)
    };
    let (holds, counts) = walk(seat, &flat);
    assert!(holds.len() >= 5, "{} holds", holds.len());
    assert!(holds.iter().all(|h| h.searched == 1), "{counts:?}");
    assert_eq!((counts.stalled, counts.early, counts.late), (0, 0, 0));
    assert_eq!(counts.released, 0, "{counts:?}");
    let (holds, counts) = walk(off, &flat);
    assert!(counts.stalled >= 1, "{counts:?}");
    assert!(holds.iter().all(|h| h.searched >= 10), "{counts:?}");
    // A believed 10° ramp that is the true ground: the same foot is not seated on it.
    let ramp = Ramp::new(10f64.to_radians(), [-0.5, 0.0], 0.0, 0.0).unwrap();
    let (_, counts) = walk(seat, &ramp);
    assert!(counts.stalled >= 1, "{counts:?}");
}

/// A foot stopped less than `snap_above` above level believed ground (a shin on an edge the
/// foot hangs beside) is held on the believed ground, so the leg presses on as a stock leg
/// would; without `snap_above`, 7 mm is more than half a step, and it is held where it was
/// sensed (this plant has no compliance sag).
#[test]
fn a_foot_stopped_a_little_above_level_ground_is_held_on_it() {
    let (_, [lo, hi]) = shin_walk(TouchdownConfig::default(), 0.007);
    assert!(lo.abs() < 1e-9 && hi.abs() < 1e-9, "held at {lo}..{hi}");
    let symmetric = TouchdownConfig {
        snap_above: None,
        ..TouchdownConfig::default()
    };
    let (_, [lo, hi]) = shin_walk(symmetric, 0.007);
    assert!(
        (lo - 0.007).abs() < 1e-6 && (hi - 0.007).abs() < 1e-6,
        "held at {lo}..{hi}"
    );
}

/// The one-tick decision of the ground threshold is for a foot measured on the believed
/// ground; a foot loaded while its measured height is off it (farther than the snap
/// tolerance) is decided by the longer test.
#[test]
fn a_foot_loaded_off_the_believed_ground_needs_the_longer_evidence() {
    let quick = TouchdownConfig::default();
    let slow = TouchdownConfig {
        ground_threshold: None,
        ..quick
    };
    assert!(quick.ground_threshold.is_some());
    // 2 mm up: within the 5 mm tolerance, one tick decides.
    let near = searching_ticks_per_touchdown(quick, 0.002);
    assert!(
        near < searching_ticks_per_touchdown(slow, 0.002),
        "{near} ticks per touchdown"
    );
    assert!((near - 1.0).abs() < 1e-9, "{near} ticks per touchdown");
    // 12 mm up: more than `snap_above` (10 mm) above level ground, so off the believed
    // ground: the longer test decides, two ticks or more (with the one-tick decision there
    // it would be 1). 8 mm up is off it only without `snap_above` (half a step below and
    // above).
    let off = searching_ticks_per_touchdown(quick, 0.012);
    assert!(off >= 2.0, "{off} ticks per touchdown");
    let symmetric = TouchdownConfig {
        snap_above: None,
        ..quick
    };
    let off = searching_ticks_per_touchdown(symmetric, 0.008);
    assert!(off >= 2.0, "{off} ticks per touchdown");
    let near = searching_ticks_per_touchdown(quick, 0.008);
    assert!((near - 1.0).abs() < 1e-9, "{near} ticks per touchdown");
}

#[test]
fn invalid_feedback_lands_open_loop() {
    // No joint reading is valid: the closed loop cannot sense, so every leg lands where
    // planned and the gait never waits.
    let run = walk_with(
        Some(TouchdownConfig::default()),
        &|_, _| Feedback::default(),
        LegId::RF,
        -1.0,
    );
    assert_eq!(run.waiting, 0);
    assert!(run.data.model_torques().is_none());
    assert_eq!(counts_of(&run), Default::default());
    assert!(run.lowest_goal > -1e-9);
}

/// The whole ground `depth` (m) lower than the believed flat ground (a mismodelled height;
/// the one block, far away, is level with it).
fn lower_everywhere(depth: f64) -> Boxes {
    Boxes::new(
        -depth,
        vec![Block {
            center: [5.0, 5.0],
            size: [0.1, 0.1],
            yaw: 0.0,
            top: -depth,
        }],
    )
    .unwrap()
}

#[test]
fn ground_lower_everywhere_is_followed_by_the_body() {
    // The whole ground is 20 mm lower than believed (a mismodelled height). The first
    // touchdowns are found by lowering; the sensed offset then carries the body down and the
    // later touchdowns land where planned.
    let ground = lower_everywhere(0.02);
    let early = walk(Some(TouchdownConfig::default()), &ground, LegId::RF, -1.0);
    let offset = closed(&early).ground_offset();
    assert!((offset + 0.02).abs() < 2e-3, "ground offset {offset}");
    let stock = walk(None, &ground, LegId::RF, -1.0);
    assert!(stock.data.closed_loop().is_none());
    // The planned body came down with the ground.
    let drop = body_height(&stock) - body_height(&early);
    assert!((drop - 0.02).abs() < 2e-3, "body lowered by {drop}");
    let counts = counts_of(&early);
    assert!(counts.late >= 1 && counts.on_time >= 6, "{counts:?}");
}

#[test]
fn a_held_foot_whose_support_gives_way_is_released_and_lowered() {
    // A slab under the right-front foot that collapses (becomes flat ground) as soon as the
    // foot is held on it: the foot must be released and lowered to the ground instead of
    // hanging where the slab was.
    let (slab, from) = strip_under_rf(0.025, -0.01);
    let flat = Flat::default();
    let held_ticks = std::cell::Cell::new(0u32);
    let sense = |m: &HexapodModel, d: &ControllerData| {
        if contact(d, LegId::RF) == FootContact::Held {
            held_ticks.set(held_ticks.get() + 1);
        }
        let ground: &dyn Terrain = if held_ticks.get() > 0 { &flat } else { &slab };
        plant(m, d, ground)
    };
    // The two-tick test everywhere: the one-tick decisions of the ground threshold land the
    // other legs of the tripod at once, so the gait would land the foot on the vanished slab
    // before two ticks of evidence release it.
    let config = TouchdownConfig {
        ground_threshold: None,
        ..TouchdownConfig::default()
    };
    let run = walk_with(Some(config), &sense, LegId::RF, from);
    let counts = counts_of(&run);
    assert!(counts.released >= 1, "{counts:?}");
    // Lowered to the flat ground after the release.
    assert!(run.lowest_goal < 0.002, "lowest goal {}", run.lowest_goal);
}

#[test]
fn a_foot_is_released_at_most_once_per_swing() {
    // A slab under the right-front foot that is there only while the foot is not held: every
    // hold loses it, every release brings it back. LM, of the same tripod, searches a 40 mm
    // pit, so the gait waits after RF's swings. Released each time, RF would be held and let
    // go again and again while the gait waits (two such feet can wait for each other for
    // ever); its second contact in a swing is final.
    let (pit, slab) = (
        strip_under(LegId::LM, -0.04, 0.01),
        strip_under(LegId::RF, 0.025, -0.01),
    );
    let (with_slab, without) = (
        Boxes::new(0.0, vec![pit, slab]).unwrap(),
        Boxes::new(0.0, vec![pit]).unwrap(),
    );
    let sense = |m: &HexapodModel, d: &ControllerData| {
        let held = contact(d, LegId::RF) == FootContact::Held;
        let ground: &dyn Terrain = if held { &without } else { &with_slab };
        plant(m, d, ground)
    };
    let config = TouchdownConfig {
        ground_threshold: None,
        ..TouchdownConfig::default()
    };
    let run = walk_with(Some(config), &sense, LegId::RF, -1.0);
    let counts = counts_of(&run);
    // 3 s of walking hold at most 8 RF swings.
    assert!((1..=8).contains(&counts.released), "{counts:?}");
}

/// Ground flat at z = 0 but for 5 mm pits along the paths of LM and RR (the other legs of
/// RF's tripod) and, if `rf_pit`, a 10 mm pit along RF's.
fn tripod_pits(rf_pit: bool) -> Boxes {
    let mut blocks = vec![
        strip_under(LegId::LM, -0.005, 0.01),
        strip_under(LegId::RR, -0.005, 0.01),
    ];
    if rf_pit {
        blocks.push(strip_under(LegId::RF, -0.01, 0.01));
    }
    Boxes::new(0.0, blocks).unwrap()
}

/// A foot held at its planned touchdown whose ground gives way in the very tick the gait
/// stops waiting for the other feet of its tripod must search from there at once: released
/// into its planned swing, the gait would land it on the believed ground in that tick,
/// 10 mm above the pit.
#[test]
fn a_foot_released_after_its_swing_ended_searches_before_it_lands() {
    let (before, after) = (tripod_pits(false), tripod_pits(true));
    let collapsed = std::cell::Cell::new(false);
    let lm_down = std::cell::Cell::new(0u32);
    let landed_at = std::cell::Cell::new(None);
    let sense = |m: &HexapodModel, d: &ControllerData| {
        let lm_goal = d.locomotion().foot_world(LegId::LM).z;
        let lm_searching = matches!(contact(d, LegId::LM), FootContact::Searching { .. });
        // LM's (and RR's) goal has been on its pit's floor for a tick: its second tick of
        // evidence, the one that holds it, is the next one; RF's ground gives way then.
        lm_down.set(if lm_searching && lm_goal <= -0.005 + 1e-9 {
            lm_down.get() + 1
        } else {
            0
        });
        if !collapsed.get() && contact(d, LegId::RF) == FootContact::Held && lm_down.get() == 2 {
            collapsed.set(true);
        }
        let released = d.closed_loop().is_some_and(|c| c.counts().released > 0);
        if released && landed_at.get().is_none() && d.leg_phase(LegId::RF) == LegPhase::Stance {
            landed_at.set(Some(d.locomotion().foot_world(LegId::RF).z));
        }
        let ground: &dyn Terrain = if collapsed.get() { &after } else { &before };
        plant(m, d, ground)
    };
    let run = walk_with(Some(TouchdownConfig::default()), &sense, LegId::RF, -1.0);
    let counts = counts_of(&run);
    assert!(collapsed.get() && counts.released >= 1, "{counts:?}");
    let z = landed_at.get().expect("the foot landed after its release");
    assert!(
        z < -0.009,
        "landed with its goal at z = {z} m over the pit at -0.01 m"
    );
}

#[test]
fn a_misplaced_ramp_is_found_where_the_feet_meet_it() {
    // The controller believes a 10° ramp starts 50 mm before it really does (drifted
    // odometry, a misplaced map). The front feet cross the real start line; from the feet
    // on both sides of it the closed loop learns the misplacement (terrain-aided odometry)
    // and ends planning on ground that matches the real one under every stance foot.
    let angle = 10f64.to_radians();
    let rf = HexapodModel::phantomx().neutral_foot(LegId::RF);
    let start = rf.x + 0.03;
    let truth = Ramp::new(angle, [start, 0.0], 0.0, 0.0).unwrap();
    let believed = Ramp::new(angle, [start - 0.05, 0.0], 0.0, 0.0).unwrap();
    let run = walk_believing(
        Some(TouchdownConfig::default()),
        &believed,
        &|m, d| plant(m, d, &truth),
        LegId::RF,
        -1.0,
    );
    let ground = run.data.believed_ground(&believed);
    for leg in LegId::ALL {
        if let LegPhase::Stance = run.data.leg_phase(leg) {
            let p = run.data.locomotion().foot_world(leg);
            let error = ground.height(p.x, p.y) - truth.height(p.x, p.y);
            assert!(
                error.abs() < 3e-3,
                "{leg:?}: believed ground off by {error}"
            );
        }
    }
    // The start line is where the feet found it: across the walk's width the believed
    // ground rises from 30 mm before the real start line to 40 mm past it as the real one
    // does (7.1 mm; believing the map, 12.3 mm). A spurious yaw would tilt that line.
    // Measured: rise errors 0.4-1.1 mm, yaw 0.020 rad.
    let rise = |t: &dyn Terrain, y: f64| t.height(start + 0.04, y) - t.height(start - 0.03, y);
    for y in [-0.1, 0.0, 0.1] {
        let error = rise(&ground, y) - rise(&truth, y);
        assert!(error.abs() < 2e-3, "at y = {y}: rise off by {error}");
        let map = rise(&believed, y) - rise(&truth, y);
        assert!(map > 5e-3, "the map itself is off by {map}");
    }
    let yaw = closed(&run).ground_yaw();
    assert!(yaw.abs() < 0.03, "yaw {yaw}");
    // The stock controller learns nothing.
    let stock = walk_believing(
        None,
        &believed,
        &|m, d| plant(m, d, &truth),
        LegId::RF,
        -1.0,
    );
    assert!(stock.data.closed_loop().is_none());
    let plain = stock.data.believed_ground(&believed);
    assert_eq!(
        (plain.dz, plain.shift, plain.yaw),
        (0.0, nalgebra::Vector2::zeros(), 0.0)
    );
}

/// What a walk on `ground` (believed flat) did while the gait waited for a leg.
struct WaitWalk {
    /// Ticks in which the gait waited.
    waiting: u32,
    /// How far the planned body moved (m, world x) in them, in all.
    walked: f64,
    /// The most it moved in one wait (m).
    longest: f64,
    /// How far it moved while a leg searched below its planned touchdown (m).
    walked_searching_below: f64,
    /// How far a foot lowered from its planned touchdown moved horizontally between ticks
    /// at most (m, world).
    lowered_foot_moved: f64,
}

fn wait_walk(wait: f64, ground: &dyn Terrain) -> WaitWalk {
    let (model, controller, cmd) = tripod_walker(Some(TouchdownConfig {
        wait_walk: wait,
        ..TouchdownConfig::default()
    }));
    let flat = Flat::default();
    let mut data = controller.init(&cmd, &flat).unwrap();
    let mut w = WaitWalk {
        waiting: 0,
        walked: 0.0,
        longest: 0.0,
        walked_searching_below: 0.0,
        lowered_foot_moved: 0.0,
    };
    let mut this_wait = 0.0;
    let mut lowered: PerLeg<Option<Point3<f64>>> = PerLeg([None; 6]);
    for _ in 0..150 {
        let feedback = plant(&model, &data, ground);
        let x = data.locomotion().t_tr().translation.vector.x;
        controller
            .tick(
                &mut data,
                &TickInput {
                    command: &cmd,
                    feedback: &feedback,
                    terrain: &flat,
                    dt: DT,
                },
            )
            .unwrap();
        let dx = data.locomotion().t_tr().translation.vector.x - x;
        let below = LegId::ALL.into_iter().any(|leg| {
            matches!(contact(&data, leg), FootContact::Searching { depth, .. } if depth > 0.005)
        });
        if data.waiting() {
            w.waiting += 1;
            w.walked += dx;
            this_wait += dx;
            w.longest = w.longest.max(this_wait);
            if below {
                w.walked_searching_below += dx.abs();
            }
        } else {
            this_wait = 0.0;
        }
        for leg in LegId::ALL {
            let p = data.locomotion().foot_world(leg);
            let searching = matches!(contact(&data, leg), FootContact::Searching { .. });
            if let (true, Some(q)) = (searching, lowered[leg]) {
                w.lowered_foot_moved = w.lowered_foot_moved.max((p.xy() - q.xy()).norm());
            }
            lowered[leg] = searching.then_some(p);
        }
    }
    w
}

/// With `wait_walk` the body walks on while the gait waits at the planned touchdowns (on
/// flat ground the decision takes a tick or two), for at most `wait_walk` per wait, and the
/// waiting feet stay where they were to land; without it the body stands still.
#[test]
fn the_body_walks_on_through_a_short_wait_at_the_planned_touchdown() {
    let still = wait_walk(0.0, &Flat::default());
    assert!(still.waiting > 0, "the gait never waited");
    assert_eq!(still.walked, 0.0);
    let wait = 0.1;
    let run = wait_walk(wait, &Flat::default());
    assert!(run.waiting > 0, "the gait never waited");
    // Every waiting tick within the budget walks a tick at 0.04 m/s.
    assert!(
        run.walked > 0.5 * 0.04 * DT * f64::from(run.waiting),
        "{}",
        run.walked
    );
    assert!(run.longest <= 0.04 * (wait + DT) + 1e-9, "{}", run.longest);
    assert!(run.lowered_foot_moved < 1e-9, "{}", run.lowered_foot_moved);
}

/// A search more than half a step below the planned touchdown (the ground lower than
/// believed) stops the body, as in the paper, whatever `wait_walk` allows; the lowered foot
/// stays over its planned touchdown point.
#[test]
fn a_search_below_the_planned_touchdown_stops_the_body() {
    let lower = lower_everywhere(0.02);
    let run = wait_walk(10.0, &lower);
    assert!(run.waiting > 0, "the gait never waited");
    assert_eq!(run.walked_searching_below, 0.0);
    assert!(run.lowered_foot_moved < 1e-9, "{}", run.lowered_foot_moved);
}

/// How far the believed ground is from the true one under the stance feet at the end of a
/// walk on a 10° slope that is `low` m lower than believed everywhere (the map misplaced
/// along the slope), and the counts of the closed loop with `slope_snap`.
fn walk_on_a_low_slope(low: f64, slope_snap: Option<f64>) -> (f64, TouchdownCounts) {
    let angle = 10f64.to_radians();
    let truth = Ramp::new(angle, [-0.5, 0.0], 0.0, 0.0).unwrap();
    let believed = Ramp::new(angle, [-0.5 - low / angle.tan(), 0.0], 0.0, 0.0).unwrap();
    let config = TouchdownConfig {
        slope_snap,
        ..TouchdownConfig::default()
    };
    let run = walk_believing(
        Some(config),
        &believed,
        &|m, d| plant(m, d, &truth),
        LegId::RF,
        -1.0,
    );
    let ground = run.data.believed_ground(&believed);
    let mut worst: f64 = 0.0;
    for leg in LegId::ALL {
        if let LegPhase::Stance = run.data.leg_phase(leg) {
            let p = run.data.locomotion().foot_world(leg);
            worst = worst.max((ground.height(p.x, p.y) - truth.height(p.x, p.y)).abs());
        }
    }
    (worst, counts_of(&run))
}

/// On a slope, a touchdown sensed 3 mm below the believed ground is held where it was
/// sensed with `slope_snap` = 1 mm: the belief learns the misplacement and the later
/// touchdowns are on time. Held on the believed ground (within half a step, the level-ground
/// rule), the belief never learns it and every touchdown searches.
#[test]
fn on_a_slope_a_small_height_error_is_learnt_from_the_sensed_touchdowns() {
    let (error, counts) = walk_on_a_low_slope(0.003, Some(0.001));
    // Measured: 0 mm off, 3 searches (the first touchdowns on the slope) of 36.
    assert!(error < 1e-4, "believed ground off by {error}");
    assert!(counts.late <= 3, "{counts:?}");
    // Measured: 3.0 mm off, every one of the 27 touchdowns searched.
    let (error, snapped) = walk_on_a_low_slope(0.003, None);
    assert!(
        (error - 0.003).abs() < 1e-4,
        "believed ground off by {error}"
    );
    assert!(snapped.late >= 20 && snapped.on_time == 0, "{snapped:?}");
}

/// With a leash the goal of a foot stopped by ground higher than believed never leads it
/// down by more than the leash; without one it plunges below the slab's top while the test
/// decides (the overstepping that `oversteps` counts in the simulator).
#[test]
fn a_leash_keeps_a_stopped_foot_from_being_pushed_past_the_ground() {
    let (slab, from) = strip_under_rf(0.02, -0.01);
    let leash = 0.004;
    let config = TouchdownConfig {
        leash: Some(leash),
        ..TouchdownConfig::default()
    };
    let run = walk(Some(config), &slab, LegId::RF, from);
    let unleashed = TouchdownConfig {
        leash: None,
        ..TouchdownConfig::default()
    };
    let free = walk(Some(unleashed), &slab, LegId::RF, from);
    // Measured: lowest goal 16.0 mm with the leash, 1.7 mm without.
    assert!(
        run.lowest_goal >= 0.02 - leash - 1e-9,
        "{}",
        run.lowest_goal
    );
    assert!(free.lowest_goal < 0.005, "{}", free.lowest_goal);
    // Still stopped on the slab.
    let [lo, hi] = run.held;
    assert!(
        (lo - 0.02).abs() < 1e-6 && (hi - 0.02).abs() < 1e-6,
        "held at {lo}..{hi}"
    );
}

/// In 3 s of the tripod walker on flat ground with `config`: how far the planned body
/// walked (m, world x), how far the (rate-limited) command asked it to (m, ∫ v_x dt), and the
/// ticks in which its gait waited.
fn planned_walk(config: TouchdownConfig) -> (f64, f64, u32) {
    let (model, controller, cmd) = tripod_walker(Some(config));
    let flat = Flat::default();
    let mut data = controller.init(&cmd, &flat).unwrap();
    let x0 = data.locomotion().t_tr().translation.vector.x;
    let (mut commanded, mut waiting) = (0.0, 0);
    for _ in 0..150 {
        let feedback = plant(&model, &data, &flat);
        let input = TickInput {
            command: &cmd,
            feedback: &feedback,
            terrain: &flat,
            dt: DT,
        };
        controller.tick(&mut data, &input).unwrap();
        commanded += data.twist().vx * DT;
        waiting += u32::from(data.waiting());
    }
    let walked = data.locomotion().t_tr().translation.vector.x - x0;
    (walked, commanded, waiting)
}

/// The gait waits at touchdowns (the decision takes a tick or two), and the body makes the
/// time up afterwards: it walks the commanded distance (to within what the last wait still
/// owes), where without catch-up it falls short by the commanded speed times the wait.
#[test]
fn the_body_makes_up_the_time_its_gait_waited() {
    let (caught_up, commanded, waited) = planned_walk(TouchdownConfig::default());
    assert!(waited > 0, "the gait never waited");
    // The walker's waits last a few ticks; the last may be unpaid when the walk ends.
    let last_wait = 0.04 * 4.0 * DT;
    assert!(
        caught_up <= commanded + 1e-9 && caught_up >= commanded - last_wait,
        "walked {caught_up} m of {commanded}"
    );
    let (lost, commanded, waited) = planned_walk(TouchdownConfig {
        catch_up: 0.0,
        ..TouchdownConfig::default()
    });
    assert!(waited > 0, "the gait never waited");
    let short = 0.04 * DT * f64::from(waited);
    assert!(
        (lost - (commanded - short)).abs() < 1e-9,
        "walked {lost} m, expected {commanded} − {short}"
    );
}
