//! The control tick allocates nothing: a counting global allocator sees zero allocations
//! during thousands of ticks (walking, posing, switching gaits, IK failures).
#![allow(unsafe_code)] // the counting allocator below; test-only

use hexapod_core::command::CommandLimits;
use hexapod_core::terrain::Sine;
use hexapod_core::touchdown::TouchdownConfig;
use hexapod_core::{
    Command, Controller, ControllerConfig, Feedback, GaitKind, HexapodModel, TickInput, Twist,
};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// Only the thread running the ticks counts: the test harness's own threads allocate
    /// at times of their own (output capture, timing), which made the count flaky.
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}

// SAFETY: forwards to the system allocator unchanged, only counting calls.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.try_with(Cell::get).unwrap_or(false) {
            ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        }
        // SAFETY: the caller's layout contract is passed through.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: ptr came from System.alloc with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn the_control_tick_does_not_allocate() {
    let limits = CommandLimits {
        max_body_offset: hexapod_core::Vector3::new(0.03, 0.03, 0.3),
        ..CommandLimits::default()
    };
    // Stock, and closed loop (Algorithm 1) with feedback whose loads never show contact:
    // every lowering leg searches to the depth limit; with every stance-force model.
    for forces in hexapod_core::dynamics::StanceForces::ALL {
        let touchdown = TouchdownConfig {
            stance_forces: forces,
            ..TouchdownConfig::default()
        };
        run_without_allocating(limits, Some(touchdown));
    }
    run_without_allocating(limits, None);
}

fn run_without_allocating(limits: CommandLimits, touchdown: Option<TouchdownConfig>) {
    let model = HexapodModel::phantomx();
    let controller = Controller::new(
        &model,
        ControllerConfig {
            limits,
            touchdown,
            ..ControllerConfig::default()
        },
    )
    .unwrap();
    // Uneven ground: the terrain fit iterates every tick.
    let terrain = Sine::default();
    let mut data = controller.init(&Command::default(), &terrain).unwrap();
    let mut feedback = Feedback {
        valid: [true; 18],
        ..Feedback::default()
    };
    let commands = [
        (GaitKind::Tripod, Twist::new(0.05, 0.01, 0.2), 0.0),
        (GaitKind::Ripple, Twist::new(0.03, 0.0, -0.3), 0.02),
        (GaitKind::Wave, Twist::new(0.0, 0.0, 0.0), 0.25), // out of reach: IK failures
    ];
    let mut ik_failures = 0;
    let mut fit_iterations = 0;
    let mut compliant_ticks = 0;
    let mut deflection_ticks = 0;
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    COUNTING.with(|c| c.set(true));
    for (gait, twist, z) in commands {
        let mut cmd = Command {
            twist,
            gait: gait.gait(),
            ..Command::default()
        };
        cmd.pose.position.z = z;
        for _ in 0..1000 {
            let input = TickInput {
                command: &cmd,
                feedback: &feedback,
                terrain: &terrain,
                dt: 0.005,
            };
            let ticked = controller.tick(&mut data, &input);
            fit_iterations += u64::from(data.fit_report().iterations);
            // The compliant model beside (53) (what Fig. 12 evaluates each tick).
            compliant_ticks += usize::from(data.compliant_torques().is_some());
            deflection_ticks += usize::from(data.deflection_torques().is_some());
            feedback.position = data.targets().position;
            ik_failures += usize::from(data.any_ik_error());
            if ticked.is_err() {
                COUNTING.with(|c| c.set(false));
                panic!("tick failed: {ticked:?}");
            }
        }
    }
    COUNTING.with(|c| c.set(false));
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    assert_eq!(after - before, 0, "allocations during 3000 ticks");
    assert!(ik_failures > 0, "the IK failure path was exercised");
    assert!(
        compliant_ticks > 1000,
        "the compliant model ran: {compliant_ticks}"
    );
    assert!(
        deflection_ticks > 1000,
        "the deflection model ran: {deflection_ticks}"
    );
    assert!(
        fit_iterations > 3000,
        "the terrain fit iterated: {fit_iterations}"
    );
    if let Some(closed_loop) = data.closed_loop() {
        let counts = closed_loop.counts();
        assert!(counts.steps > 0 && counts.not_found > 0, "{counts:?}");
    }
}
