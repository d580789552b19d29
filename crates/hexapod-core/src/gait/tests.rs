//! Tests of the gait tables and the gait engine.

use super::*;
use crate::leg::{LegId, PerLeg};
use LegId::*;

fn swinging_at(g: &Gait, step: usize) -> [bool; 6] {
    LegId::ALL.map(|l| g.swings_at_step(l, step))
}

fn set(legs: &[LegId]) -> [bool; 6] {
    LegId::ALL.map(|l| legs.contains(&l))
}

#[test]
fn built_in_gaits_pass_validation() {
    for kind in GaitKind::ALL {
        let g = kind.gait();
        assert_eq!(Gait::new(*g.table()), Ok(g), "{kind}");
        assert_eq!(kind.name().parse::<GaitKind>(), Ok(kind));
    }
    // One spelling per gait: the serde (kebab-case) name only.
    for other in ["ripple_smooth", "RIPPLE-SMOOTH", " tripod"] {
        assert_eq!(other.parse::<GaitKind>(), Err(ParseGaitError), "{other}");
    }
    assert!("gallop".parse::<GaitKind>().is_err());
}

#[test]
fn nuke_tables_steps_push_steps_transition_times_and_cycles() {
    // (gait, steps in cycle, push steps, transition time, cycle time), NUKE's table (vanadiumlabs/pypose, tools/models/core/gaits.h).
    let table = [
        (GaitKind::Ripple, 12, 10, 0.098, 1.176),
        (GaitKind::RippleSmooth, 24, 20, 0.065, 1.56),
        (GaitKind::Amble, 6, 4, 0.098, 0.588),
        (GaitKind::AmbleSmooth, 12, 8, 0.065, 0.78),
        (GaitKind::Tripod, 4, 2, 0.098, 0.392),
        (GaitKind::Wave, 24, 20, 0.065, 1.56),
    ];
    for (kind, steps, push, tran, cycle) in table {
        let g = kind.gait();
        assert_eq!(g.steps(), steps, "{kind}");
        assert!((g.transition_time() - tran).abs() < 1e-15, "{kind}");
        assert!((g.cycle_time() - cycle).abs() < 1e-12, "{kind}");
        for leg in LegId::ALL {
            assert_eq!(
                usize::from(g.swing_window(leg).length),
                steps - push,
                "{kind} {leg}"
            );
            let duty = push as f64 / steps as f64;
            assert!((g.duty_factor(leg) - duty).abs() < 1e-15, "{kind} {leg}");
            assert!((g.push_time(leg) - push as f64 * tran).abs() < 1e-12);
        }
    }
}

#[test]
fn a_changed_transition_time_scales_every_duration_and_keeps_the_pattern() {
    let tripod = GaitKind::Tripod.gait();
    let slow = tripod.with_transition_time(0.15).unwrap();
    assert_eq!(slow.transition_time(), 0.15);
    assert!((slow.cycle_time() - 0.6).abs() < 1e-15);
    assert!((slow.max_time_step() - 0.15).abs() < 1e-15);
    for leg in LegId::ALL {
        assert!((slow.swing_time(leg) - 0.3).abs() < 1e-15, "{leg}");
        assert!((slow.push_time(leg) - 0.3).abs() < 1e-15, "{leg}");
        assert_eq!(slow.swing_window(leg), tripod.swing_window(leg), "{leg}");
    }
    assert_eq!(tripod.with_step_time(None), Ok(tripod));
    assert_eq!(tripod.with_step_time(Some(0.15)), Ok(slow));
    for bad in [0.0, -0.098, f64::NAN, f64::INFINITY] {
        assert!(
            matches!(
                tripod.with_transition_time(bad),
                Err(GaitError::TransitionTime { .. })
            ),
            "{bad}"
        );
    }
}

#[test]
fn leg_start_steps_and_phase_offsets_are_nukes() {
    let starts: [(GaitKind, [(LegId, u16); 6]); 5] = [
        (
            GaitKind::Ripple,
            [(RF, 0), (LR, 2), (LM, 4), (LF, 6), (RR, 8), (RM, 10)],
        ),
        (
            GaitKind::RippleSmooth,
            [(RF, 0), (LR, 4), (LM, 8), (LF, 12), (RR, 16), (RM, 20)],
        ),
        (
            GaitKind::Amble,
            [(RF, 0), (LR, 0), (LF, 2), (RR, 2), (RM, 4), (LM, 4)],
        ),
        (
            GaitKind::AmbleSmooth,
            [(RF, 0), (LR, 0), (LF, 4), (RR, 4), (RM, 8), (LM, 8)],
        ),
        (
            GaitKind::Tripod,
            [(RF, 0), (LM, 0), (RR, 0), (LF, 2), (RM, 2), (LR, 2)],
        ),
    ];
    for (kind, legs) in starts {
        let g = kind.gait();
        for (leg, start) in legs {
            assert_eq!(g.swing_window(leg).start, start, "{kind} {leg}");
            let offset = f64::from(start) / g.steps() as f64;
            assert!((g.phase_offset(leg) - offset).abs() < 1e-15);
        }
    }
    // Ripple: 1/6 of a cycle between successive legs, in the order RF LR LM LF RR RM.
    let r = GaitKind::Ripple.gait();
    let order = [RF, LR, LM, LF, RR, RM];
    for w in order.windows(2) {
        let d = (r.phase_offset(w[1]) - r.phase_offset(w[0]) + 1.0) % 1.0;
        assert!((d - 1.0 / 6.0).abs() < 1e-15);
    }
}

#[test]
fn tripod_groups_are_exactly_lf_rm_lr_and_rf_lm_rr() {
    let g = GaitKind::Tripod.gait();
    for step in 0..2 {
        assert_eq!(swinging_at(&g, step), set(&[RF, LM, RR]), "step {step}");
    }
    for step in 2..4 {
        assert_eq!(swinging_at(&g, step), set(&[LF, RM, LR]), "step {step}");
    }
}

#[test]
fn nukes_tripod_bug_is_rejected_by_validation() {
    // gaits.h sets gaitLegNo[RIGHT_REAR] twice (0, then 2) and leaves RIGHT_MIDDLE at 0.
    let mut t = *GaitKind::Tripod.gait().table();
    t.swing[RM].start = 0;
    t.swing[RR].start = 2;
    assert_eq!(
        Gait::new(t),
        Err(GaitError::AdjacentSwing {
            step: 0,
            a: LM,
            b: RM
        })
    );
}

#[test]
fn stable_gaits_keep_at_least_three_feet_down_on_both_sides() {
    let min_down = [
        (GaitKind::Ripple, 5),
        (GaitKind::RippleSmooth, 5),
        (GaitKind::Amble, 4),
        (GaitKind::AmbleSmooth, 4),
        (GaitKind::Tripod, 3),
        (GaitKind::Wave, 5),
    ];
    for (kind, expected) in min_down {
        let g = kind.gait();
        assert!(g.table().statically_stable);
        let min = (0..g.steps()).map(|k| g.feet_down_at_step(k)).min();
        assert_eq!(min, Some(expected), "{kind}");
        for k in 0..g.steps() {
            let s = swinging_at(&g, k);
            assert!(
                s[..3].contains(&false) && s[3..].contains(&false),
                "{kind} step {k}"
            );
        }
        // Each leg swings in exactly one run per cycle.
        for leg in LegId::ALL {
            let runs = (0..g.steps())
                .filter(|&k| g.swings_at_step(leg, k) && !g.swings_at_step(leg, k + g.steps() - 1))
                .count();
            assert_eq!(runs, 1, "{kind} {leg}");
        }
        assert!(g.is_safe_boundary(0), "{kind}");
    }
}

#[test]
fn amble_is_the_only_built_in_that_lets_neighbours_swing_together() {
    let g = GaitKind::Amble.gait();
    assert_eq!(swinging_at(&g, 4), set(&[LM, RM]));
    let mut t = *g.table();
    t.allow_together = LegPairs::EMPTY;
    assert_eq!(
        Gait::new(t),
        Err(GaitError::AdjacentSwing {
            step: 4,
            a: LM,
            b: RM
        })
    );
}

#[test]
fn invalid_tables_are_rejected_naming_the_problem() {
    let base = *GaitKind::Ripple.gait().table();
    let check = |f: &dyn Fn(&mut GaitTable), e: GaitError| {
        let mut t = base;
        f(&mut t);
        assert_eq!(Gait::new(t), Err(e));
    };
    check(
        &|t| t.transition_time = -0.1,
        GaitError::TransitionTime { value: -0.1 },
    );
    check(
        &|t| t.steps = 1,
        GaitError::Steps {
            value: 1,
            max: MAX_STEPS,
        },
    );
    check(
        &|t| t.swing[LR].start = 12,
        GaitError::SwingStart {
            leg: LR,
            start: 12,
            steps: 12,
        },
    );
    check(
        &|t| t.swing[RM].length = 0,
        GaitError::NeverSwings { leg: RM },
    );
    check(
        &|t| t.swing[LF].length = 12,
        GaitError::NeverPushes { leg: LF },
    );
    check(
        &|t| t.allow_together = LegPairs::EMPTY.with(LF, RR),
        GaitError::NotAdjacent { a: LF, b: RR },
    );
    // Everything up at step 0 except LF, LM: 2 feet down.
    check(
        &|t| {
            for leg in [LR, RF, RM, RR] {
                t.swing[leg] = SwingWindow {
                    start: 0,
                    length: 2,
                };
            }
        },
        GaitError::TooFewFeetDown { step: 0, down: 2 },
    );
    // The three left legs up together, the right ones down.
    check(
        &|t| {
            for leg in [LF, LM, LR] {
                t.swing[leg] = SwingWindow {
                    start: 6,
                    length: 2,
                };
            }
            t.allow_together = LegPairs::EMPTY.with(LF, LM).with(LM, LR);
        },
        GaitError::OneSided {
            step: 6,
            side: "left",
        },
    );
    // A statically unstable table is fine if it does not claim stability.
    let mut t = base;
    for leg in [LR, RF, RM, RR] {
        t.swing[leg] = SwingWindow {
            start: 0,
            length: 2,
        };
    }
    t.allow_together = LegPairs::EMPTY.with(RF, RM).with(RM, RR).with(LR, RR);
    t.statically_stable = false;
    assert!(Gait::new(t).is_ok());
}

/// Runs the engine for `ticks` ticks of `dt`, recording (time, legs) after each tick.
fn run_engine(
    engine: &mut GaitEngine,
    gait: &Gait,
    moving: impl Fn(f64) -> bool,
    ticks: usize,
    dt: f64,
    mut on_tick: impl FnMut(f64, &GaitEngine, &LegEvents),
) {
    for i in 0..ticks {
        let t = (i + 1) as f64 * dt;
        let ev = engine.advance(dt, moving(t), gait, 0.03);
        on_tick(t, engine, &ev);
    }
}

#[test]
fn every_leg_swings_once_per_cycle_for_the_swing_time_at_any_rate() {
    for kind in GaitKind::ALL {
        let g = kind.gait();
        let mut lift_times_by_rate = [[0.0f64; 6]; 3];
        for (r, dt) in [0.01, 0.0071, g.max_time_step()].into_iter().enumerate() {
            let mut e = GaitEngine::new(g);
            let cycles = 3.0;
            let ticks = (cycles * g.cycle_time() / dt) as usize;
            let mut lifts: PerLeg<usize> = PerLeg([0; 6]);
            let mut first_lift = [f64::NAN; 6];
            let mut swing_start = [0.0f64; 6];
            run_engine(
                &mut e,
                &g,
                |_| true,
                ticks,
                dt,
                |t, e, ev| {
                    let down = LegId::ALL.iter().filter(|&&l| !e.leg(l).is_swing()).count();
                    assert!(down >= 3, "{kind}: {down} down at {t}");
                    for leg in LegId::ALL {
                        if ev.lift_off[leg] {
                            lifts[leg] += 1;
                            let LegPhase::Swing(s) = e.leg(leg) else {
                                panic!("lifted leg not swinging")
                            };
                            swing_start[leg.index()] = t - s.elapsed;
                            if first_lift[leg.index()].is_nan() {
                                first_lift[leg.index()] = t - s.elapsed;
                            }
                        }
                        if let Some(since) = ev.touchdown[leg] {
                            let swung = t - since - swing_start[leg.index()];
                            assert!(
                                (swung - g.swing_time(leg)).abs() < 1e-9,
                                "{kind} {leg} dt {dt} t {t} swung {swung}"
                            );
                        }
                    }
                },
            );
            for leg in LegId::ALL {
                assert!(
                    (3..=4).contains(&lifts[leg]),
                    "{kind} {leg}: {} lifts in 3 cycles",
                    lifts[leg]
                );
            }
            lift_times_by_rate[r] = first_lift;
        }
        // Lift-off instants are independent of the control rate: phase offset × cycle.
        for leg in LegId::ALL {
            let expected = g.phase_offset(leg) * g.cycle_time();
            for rate in &lift_times_by_rate {
                assert!(
                    (rate[leg.index()] - expected).abs() < 1e-9,
                    "{kind} {leg} {rate:?} {expected}"
                );
            }
        }
    }
}

#[test]
fn stopping_lands_every_leg_once_within_one_cycle_then_stands() {
    for kind in GaitKind::ALL {
        let g = kind.gait();
        let dt = 0.01;
        let stop_at = 2.37 * g.cycle_time();
        let mut e = GaitEngine::new(g);
        let mut lifts_after_stop = [0usize; 6];
        let mut stood_at = None;
        let ticks = (5.0 * g.cycle_time() / dt) as usize;
        run_engine(
            &mut e,
            &g,
            |t| t < stop_at,
            ticks,
            dt,
            |t, e, ev| {
                if t >= stop_at {
                    for leg in LegId::ALL {
                        lifts_after_stop[leg.index()] += usize::from(ev.lift_off[leg]);
                    }
                    if e.mode() == GaitMode::Standing && stood_at.is_none() {
                        stood_at = Some(t);
                    }
                }
            },
        );
        let stood = stood_at.expect("the engine stops");
        assert!(
            stood - stop_at <= g.cycle_time() + g.max_time_step(),
            "{kind}"
        );
        assert!(
            lifts_after_stop.iter().all(|&n| n <= 1),
            "{kind}: {lifts_after_stop:?}"
        );
        assert!(LegId::ALL.iter().all(|&l| !e.leg(l).is_swing()));
    }
}

#[test]
fn gait_switches_only_at_a_safe_phase() {
    let dt = 0.01;
    for (from, to) in [
        (GaitKind::Tripod, GaitKind::Ripple),
        (GaitKind::Ripple, GaitKind::Amble),
        (GaitKind::AmbleSmooth, GaitKind::Tripod),
        (GaitKind::Wave, GaitKind::RippleSmooth),
    ] {
        let (a, b) = (from.gait(), to.gait());
        let mut e = GaitEngine::new(a);
        for i in 0..400 {
            let requested = if i < 73 { a } else { b };
            let before = *e.gait();
            let ev = e.advance(dt, true, &requested, 0.03);
            let swinging = LegId::ALL.map(|l| e.leg(l).is_swing());
            if *e.gait() != before {
                // Only legs that just landed or were down may change role at the switch:
                // nobody is cut mid-swing (events would report a negative time).
                for leg in LegId::ALL {
                    if let Some(since) = ev.touchdown[leg] {
                        assert!(since >= -1e-9, "{from}->{to}: {leg} cut short by {since}");
                    }
                }
            }
            // Neighbours never swing together unless the active gait allows it.
            let g = e.gait();
            for x in LegId::ALL {
                for y in x.neighbours().into_iter().flatten() {
                    if swinging[x.index()] && swinging[y.index()] {
                        assert!(
                            g.table().allow_together.contains(x, y),
                            "{from}->{to} {x} {y} tick {i} {:?} {:?}",
                            e.legs(),
                            ev
                        );
                    }
                }
            }
            assert!(swinging.iter().filter(|&&s| !s).count() >= 3);
        }
        assert_eq!(*e.gait(), b, "{from}->{to} switched");
    }
}

#[test]
fn switching_while_standing_is_immediate_and_start_is_at_a_safe_boundary() {
    let mut e = GaitEngine::new(GaitKind::Ripple.gait());
    let t = GaitKind::Tripod.gait();
    let ev = e.advance(0.01, false, &t, 0.03);
    assert_eq!(*e.gait(), t);
    assert_eq!(e.mode(), GaitMode::Standing);
    assert_eq!(ev, LegEvents::default());
    let ev = e.advance(0.01, true, &t, 0.03);
    assert_eq!(e.mode(), GaitMode::Walking);
    assert_eq!(ev.lift_off.0, set(&[RF, LM, RR]));
    let LegPhase::Swing(s) = e.leg(RF) else {
        panic!()
    };
    assert!((s.elapsed - 0.01).abs() < 1e-15 && (s.duration - 0.196).abs() < 1e-15);
    assert_eq!(s.part(), SwingPart::Lifting);
}
