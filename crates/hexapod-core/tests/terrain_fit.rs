//! Terrain fit (paper §II-B): plane recovery, monotone cost, robustness on discontinuous
//! terrain, and agreement of the two solvers.

use hexapod_core::terrain::{Block, Boxes, Ramp, Sine, Steps, Terrain, TerrainModel};
use hexapod_core::terrain_fit::{
    COST_FLOOR, COST_ROUNDING, FastParams, FitMode, FitStatus, PaperParams, Solver, TerrainFit,
    TerrainPose, TrPose,
};
use hexapod_core::{HexapodModel, PerLeg, Vector2, Vector3};

/// h = h0 + p·x + q·y.
struct Plane {
    h0: f64,
    p: f64,
    q: f64,
}

impl Terrain for Plane {
    fn height(&self, x: f64, y: f64) -> f64 {
        self.h0 + self.p * x + self.q * y
    }
    fn gradient(&self, _x: f64, _y: f64) -> Vector2<f64> {
        Vector2::new(self.p, self.q)
    }
}

/// The pose that lays the body plane parallel to `plane` at `tr`: the body z axis is the
/// plane normal, (sin α cos β, −sin β, cos α cos β) = (−p', −q', 1)/N in the T_tr frame.
fn plane_pose(plane: &Plane, tr: &TrPose) -> TerrainPose {
    let (s, c) = tr.yaw.sin_cos();
    let p = plane.p * c + plane.q * s;
    let q = -plane.p * s + plane.q * c;
    let n = (1.0 + p * p + q * q).sqrt();
    TerrainPose {
        dz: plane.height(tr.x, tr.y),
        alpha: (-p).atan(),
        beta: (q / n).asin(),
    }
}

/// A deterministic pseudo-random sequence in [0, 1).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }
}

fn fast() -> Solver {
    Solver::Fast(FastParams::default())
}

/// The paper's iteration with a weight on a that makes its height step Newton-like
/// (1/(2·6)), the multipliers frozen at 0 (their descent, eq 34 applied to λ, drifts away
/// from the saddle point once the tolerance is tight) and a tight tol, so that it converges
/// to its fixed point.
fn paper_tight() -> Solver {
    Solver::Paper(PaperParams {
        weight_height: 1.0 / 12.0,
        weight_multiplier: 0.0,
        tol_height: 1e-12,
        tol_trig: 1e-10,
        tol_multiplier: 1e-12,
        max_iterations: 5000,
        ..PaperParams::default()
    })
}

fn model_fit(mode: FitMode, solver: Solver) -> TerrainFit {
    TerrainFit::for_model(&HexapodModel::phantomx(), mode, solver).unwrap()
}

#[test]
fn recovers_pitch_roll_and_height_of_any_plane() {
    let mut rng = Lcg(7);
    for case in 0..200 {
        let slope = rng.range(0.0, 0.7); // up to 35°
        let dir = rng.range(-3.2, 3.2);
        let plane = Plane {
            h0: rng.range(-0.2, 0.2),
            p: slope.tan() * dir.cos(),
            q: slope.tan() * dir.sin(),
        };
        let tr = TrPose {
            x: rng.range(-1.0, 1.0),
            y: rng.range(-1.0, 1.0),
            yaw: rng.range(-3.2, 3.2),
            height: 0.1,
        };
        let want = plane_pose(&plane, &tr);
        let mut fit = model_fit(FitMode::Full, fast());
        let r = fit.solve(&plane, &tr);
        assert_eq!(r.status, FitStatus::Converged, "case {case}: {r:?}");
        let got = r.pose;
        assert!(
            (got.alpha - want.alpha).abs() < 1e-6 && (got.beta - want.beta).abs() < 1e-6,
            "case {case}: pitch/roll {got:?} vs {want:?}"
        );
        assert!(
            (got.dz - want.dz).abs() < 1e-6,
            "case {case}: height {got:?} vs {want:?}"
        );
        assert!(r.cost < 1e-12, "case {case}: residual cost {}", r.cost);
        // The tilt of the body equals the plane's slope.
        assert!((got.tilt() - slope).abs() < 1e-6, "case {case}");
    }
}

#[test]
fn height_only_mode_keeps_the_body_horizontal() {
    let plane = Plane {
        h0: 0.03,
        p: 0.3,
        q: -0.2,
    };
    let tr = TrPose {
        x: 0.4,
        y: 0.1,
        yaw: 0.5,
        height: 0.1,
    };
    for solver in [fast(), paper_tight()] {
        let mut fit = model_fit(FitMode::HeightOnly, solver);
        let r = fit.solve(&plane, &tr);
        assert_eq!(r.status, FitStatus::Converged, "{}", solver.name());
        assert_eq!((r.pose.alpha, r.pose.beta), (0.0, 0.0));
        // Shoulders are symmetric about the body origin: the mean ground height under them
        // is the plane's height under the origin.
        assert!(
            (r.pose.dz - plane.height(0.4, 0.1)).abs() < 1e-9,
            "{}: {r:?}",
            solver.name()
        );
    }
    let mut off = model_fit(FitMode::Off, fast());
    let r = off.solve(&plane, &tr);
    assert_eq!(
        (r.pose, r.iterations, r.status),
        (TerrainPose::IDENTITY, 0, FitStatus::Converged)
    );
}

fn terrains() -> Vec<TerrainModel> {
    vec![
        TerrainModel::Sine(Sine::default()),
        TerrainModel::Ramp(Ramp::new(0.35, [0.1, 0.0], 0.3, 0.0).unwrap()),
        TerrainModel::Steps(Steps::new([0.0, 0.0], 0.2, 0.04, 0.1, 5, 0.0).unwrap()),
        TerrainModel::Boxes(
            Boxes::new(
                0.0,
                vec![
                    Block {
                        center: [0.1, 0.05],
                        size: [0.15, 0.3],
                        yaw: 0.3,
                        top: 0.05,
                    },
                    Block {
                        center: [-0.15, -0.1],
                        size: [0.1, 0.1],
                        yaw: 0.0,
                        top: -0.03,
                    },
                ],
            )
            .unwrap(),
        ),
    ]
}

#[test]
fn cost_never_increases_from_the_starting_pose() {
    let mut rng = Lcg(11);
    for terrain in terrains() {
        for solver in [fast(), Solver::Paper(PaperParams::default()), paper_tight()] {
            for mode in [FitMode::Full, FitMode::HeightOnly] {
                for _ in 0..40 {
                    let mut fit = model_fit(mode, solver);
                    let start = TerrainPose {
                        dz: rng.range(-0.1, 0.1),
                        alpha: if mode == FitMode::Full {
                            rng.range(-0.4, 0.4)
                        } else {
                            0.0
                        },
                        beta: if mode == FitMode::Full {
                            rng.range(-0.4, 0.4)
                        } else {
                            0.0
                        },
                    };
                    fit.reset(start);
                    let tr = TrPose {
                        x: rng.range(-0.3, 0.3),
                        y: rng.range(-0.3, 0.3),
                        yaw: rng.range(-3.0, 3.0),
                        height: 0.1,
                    };
                    let r = fit.solve(&terrain, &tr);
                    let used = fit.cost(&terrain, &tr, &r.pose);
                    assert!((r.start_cost - fit.cost(&terrain, &tr, &start)).abs() < 1e-15);
                    assert!(
                        used <= r.start_cost * (1.0 + COST_ROUNDING) + COST_FLOOR,
                        "{terrain:?} {} {mode:?}: cost {used} > start {}",
                        solver.name(),
                        r.start_cost
                    );
                    if r.converged() {
                        assert_eq!(r.pose, r.solved);
                    } else {
                        assert_eq!(r.pose, start, "a failed solve keeps the last good pose");
                    }
                }
            }
        }
    }
}

/// A straight walk at 0.05 m/s and 50 Hz; returns (converged count, max |angle|, dz range).
fn walk(
    terrain: &dyn Terrain,
    solver: Solver,
    ticks: usize,
    heading: f64,
) -> (usize, f64, f64, f64) {
    let mut fit = model_fit(FitMode::Full, solver);
    let (mut ok, mut max_angle, mut lo, mut hi) = (0, 0.0f64, f64::INFINITY, f64::NEG_INFINITY);
    for k in 0..ticks {
        let s = -0.3 + 0.001 * k as f64;
        let tr = TrPose {
            x: s * heading.cos(),
            y: s * heading.sin(),
            yaw: heading,
            height: 0.1,
        };
        let r = fit.solve(terrain, &tr);
        assert!(r.pose.is_finite() && r.cost.is_finite() || !r.converged());
        ok += usize::from(r.converged());
        max_angle = max_angle.max(r.pose.alpha.abs()).max(r.pose.beta.abs());
        lo = lo.min(r.pose.dz);
        hi = hi.max(r.pose.dz);
    }
    (ok, max_angle, lo, hi)
}

#[test]
fn steps_and_boxes_do_not_diverge() {
    for terrain in &terrains()[2..] {
        for solver in [fast(), Solver::Paper(PaperParams::default())] {
            let (ok, max_angle, lo, hi) = walk(terrain, solver, 600, 0.2);
            // The pose stays within the terrain's height range and a plausible tilt.
            assert!(
                max_angle < 0.6,
                "{terrain:?} {}: angle {max_angle}",
                solver.name()
            );
            assert!(
                lo > -0.05 && hi < 0.25,
                "{terrain:?} {}: dz {lo} .. {hi}",
                solver.name()
            );
            assert!(ok > 0, "{}", solver.name());
        }
        // The fast solver converges on almost every tick even across edges.
        let (ok, ..) = walk(terrain, fast(), 600, 0.2);
        assert!(ok >= 590, "{terrain:?}: fast converged on {ok}/600 ticks");
    }
}

#[test]
fn solvers_agree_where_both_converge_on_planes() {
    let mut rng = Lcg(3);
    for case in 0..20 {
        let slope = rng.range(0.0, 0.5);
        let dir = rng.range(-3.2, 3.2);
        let plane = Plane {
            h0: rng.range(-0.05, 0.05),
            p: slope.tan() * dir.cos(),
            q: slope.tan() * dir.sin(),
        };
        let tr = TrPose {
            x: rng.range(-0.5, 0.5),
            y: rng.range(-0.5, 0.5),
            yaw: rng.range(-3.2, 3.2),
            height: 0.1,
        };
        let mut f = model_fit(FitMode::Full, fast());
        let a = f.solve(&plane, &tr);
        // The paper's solve restarts from the previous pose through eq (25); repeated at the
        // same place it reaches its fixed point.
        let mut p = model_fit(FitMode::Full, paper_tight());
        let mut b = p.solve(&plane, &tr);
        for _ in 0..200 {
            b = p.solve(&plane, &tr);
        }
        assert!(a.converged() && b.converged(), "case {case}");
        let (x, y) = (a.pose, b.pose);
        assert!(
            (x.alpha - y.alpha).abs() < 1e-6
                && (x.beta - y.beta).abs() < 1e-6
                && (x.dz - y.dz).abs() < 1e-6,
            "case {case}: fast {x:?} paper {y:?}"
        );
    }
}

#[test]
fn fast_solver_reaches_a_lower_cost_than_the_paper_on_the_sine() {
    // On curved terrain the paper's gradient (27)-(31) omits ∇h, so its fixed point is not
    // the minimiser of (24); the fast solver's is (locally).
    let sine = Sine::default();
    let mut f = model_fit(FitMode::Full, fast());
    let mut p = model_fit(FitMode::Full, paper_tight());
    let mut both = 0;
    for k in 0..300 {
        let tr = TrPose {
            x: 0.001 * k as f64,
            y: 0.0005 * k as f64,
            yaw: 0.3,
            height: 0.1,
        };
        let a = f.solve(&sine, &tr);
        let b = p.solve(&sine, &tr);
        assert!(a.converged(), "tick {k}: {a:?}");
        if b.converged() {
            both += 1;
            assert!(
                a.cost <= b.cost * (1.0 + 1e-9),
                "tick {k}: fast {} paper {}",
                a.cost,
                b.cost
            );
        }
    }
    assert!(both > 250, "paper converged on {both} ticks");
}

#[test]
fn rejects_bad_parameters() {
    let sh = HexapodModel::phantomx().shoulders();
    let bad = Solver::Fast(FastParams {
        tol_angle: 0.0,
        ..FastParams::default()
    });
    assert!(TerrainFit::new(&sh, FitMode::Full, bad).is_err());
    let mut nan = sh;
    nan.0[3] = Vector3::new(f64::NAN, 0.0, 0.0);
    assert!(TerrainFit::new(&nan, FitMode::Full, fast()).is_err());
    let _ = PerLeg::from_fn(|_| 0.0);
}

#[test]
fn non_finite_terrain_is_flagged_and_the_pose_kept() {
    struct Hole;
    impl Terrain for Hole {
        fn height(&self, x: f64, _y: f64) -> f64 {
            if x > 0.5 { f64::NAN } else { 0.01 }
        }
        fn gradient(&self, _x: f64, _y: f64) -> Vector2<f64> {
            Vector2::zeros()
        }
    }
    for solver in [fast(), Solver::Paper(PaperParams::default())] {
        let mut fit = model_fit(FitMode::Full, solver);
        let tr = |x| TrPose {
            x,
            y: 0.0,
            yaw: 0.0,
            height: 0.1,
        };
        let good = fit.solve(&Hole, &tr(0.0));
        assert!(good.converged());
        let r = fit.solve(&Hole, &tr(1.0));
        assert_ne!(r.status, FitStatus::Converged, "{}", solver.name());
        assert_eq!(r.pose, good.pose);
        assert_eq!(fit.pose(), good.pose);
    }
}
