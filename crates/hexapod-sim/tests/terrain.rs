//! Ground colliders from `hexapod_core::Terrain`, obstacles, and standing on a slope.

mod common;

use common::{run, standing};
use hexapod_core::{Terrain, Vector2};
use hexapod_sim::world::GRAVITY;
use hexapod_sim::{Ground, HeightGrid, Obstacle, Rect, Scene, SimConfig, SimWorld};

/// h = a·x + b·y + c: triangulation-exact, and asymmetric so a flipped axis shows.
struct Plane {
    a: f64,
    b: f64,
    c: f64,
}

impl Terrain for Plane {
    fn height(&self, x: f64, y: f64) -> f64 {
        self.a * x + self.b * y + self.c
    }
    fn gradient(&self, _x: f64, _y: f64) -> Vector2<f64> {
        Vector2::new(self.a, self.b)
    }
}

/// h = A sin(2πx/λ) cos(2πy/λ).
struct Bumps;

impl Terrain for Bumps {
    fn height(&self, x: f64, y: f64) -> f64 {
        let k = core::f64::consts::TAU / 0.4;
        0.02 * (k * x).sin() * (k * y).cos()
    }
    fn gradient(&self, x: f64, y: f64) -> Vector2<f64> {
        let k = core::f64::consts::TAU / 0.4;
        Vector2::new(
            0.02 * k * (k * x).cos() * (k * y).cos(),
            -0.02 * k * (k * x).sin() * (k * y).sin(),
        )
    }
}

fn world_on(ground: Ground, obstacles: Vec<Obstacle>) -> SimWorld {
    let scene = Scene { ground, obstacles };
    let config = SimConfig::default();
    let mut w = SimWorld::new(&hexapod_core::HexapodModel::phantomx(), &config, &scene).unwrap();
    w.step(&[Default::default(); 18]).unwrap();
    w
}

/// Probe points, several on cell edges and corners of the 5 cm grid.
const PROBES: [(f64, f64); 8] = [
    (0.5, 0.0),
    (0.0, -0.5),
    (0.9, 0.1),
    (-0.8, 0.7),
    (0.33, -0.61),
    (-0.45, -0.2),
    (1.1, 0.0),
    (0.05, 0.8),
];

#[test]
fn heightfield_collider_reproduces_the_terrain() {
    let plane = Plane {
        a: 0.1,
        b: -0.05,
        c: 0.02,
    };
    let rect = Rect::new(-1.2, -1.0, 1.3, 1.0);
    let w = world_on(Ground::from_terrain(&plane, rect, 0.05).unwrap(), vec![]);
    for (x, y) in PROBES {
        let h = w.surface_height(x, y).expect("ground below");
        assert!(
            (h - plane.height(x, y)).abs() < 2e-5,
            "({x}, {y}): {h} vs {}",
            plane.height(x, y)
        );
    }
    // Outside the sampled rectangle there is no ground.
    assert_eq!(w.surface_height(2.0, 0.0), None);

    // Curved terrain: within the triangulation error of 1 cm cells (|∇²h|·dx²/8 ≈ 0.6 mm).
    let grid = HeightGrid::sample(&Bumps, rect, 0.01).unwrap();
    let w = world_on(Ground::Heightfield(grid), vec![]);
    for (x, y) in PROBES {
        let h = w.surface_height(x, y).unwrap();
        assert!(
            (h - Bumps.height(x, y)).abs() < 6e-4,
            "({x}, {y}): {h} vs {}",
            Bumps.height(x, y)
        );
    }
}

#[test]
fn ramps_and_stairs_are_exact_convex_pieces() {
    use hexapod_core::terrain::{Ramp, Steps, TerrainModel};
    let rect = Rect::new(-0.5, -0.6, 1.6, 0.6);
    let ramp = Ramp::new(10f64.to_radians(), [0.35, 0.0], 0.0, 0.0).unwrap();
    let stairs = Steps::new([0.35, 0.0], 0.0, 0.02, 0.15, 3, 0.0).unwrap();
    for terrain in [TerrainModel::Ramp(ramp), TerrainModel::Steps(stairs)] {
        let ground = Ground::for_terrain(&terrain, rect, 0.01).unwrap();
        assert!(matches!(ground, Ground::Solids(_)), "{ground:?}");
        let w = world_on(ground, vec![]);
        // Either side of the crease and of every riser, 1 mm away: no cell-wide smoothing.
        for x in [-0.3, 0.349, 0.351, 0.499, 0.501, 0.649, 0.651, 0.9, 1.5] {
            for y in [-0.3, 0.0, 0.55] {
                let h = w.surface_height(x, y).expect("ground below");
                let want = terrain.height(x, y);
                assert!((h - want).abs() < 1e-5, "({x}, {y}): {h} vs {want}");
            }
        }
    }
    // A descending ramp is no union of half-spaces: it is sampled.
    let down = Ramp::new(-0.1, [0.0, 0.0], 0.0, 0.0).unwrap();
    let g = Ground::for_terrain(&TerrainModel::Ramp(down), rect, 0.05).unwrap();
    assert!(matches!(g, Ground::Heightfield(_)));
}

#[test]
fn sine_heightfield_stays_within_its_interpolation_bound() {
    use hexapod_core::terrain::{Sine, TerrainModel};
    // The sine_terrain scenario's surface: h = A (sin(x/λ) + cos(y/λ)), |∇²h|₂ ≤ κ = A/λ².
    let (a, lambda, d) = (0.015, 0.1, 0.02);
    let sine = TerrainModel::Sine(Sine::new(a, lambda).unwrap());
    let rect = Rect::new(-0.6, -0.6, 1.4, 0.6);
    let ground = Ground::for_terrain(&sine, rect, d).unwrap();
    let Ground::Heightfield(grid) = &ground else {
        panic!("sine must be a heightfield");
    };
    let s = grid.spacing();
    let bound = HeightGrid::interpolation_bound(a / (lambda * lambda), s.x, s.y);
    assert!((bound - 0.15e-3).abs() < 0.01e-3, "bound {bound}");
    let w = world_on(ground, vec![]);
    let mut worst = 0.0f64;
    for i in 0..200 {
        for j in 0..20 {
            let (x, y) = (
                -0.5 + 1.8 * f64::from(i) / 199.0,
                -0.5 + f64::from(j) / 19.0,
            );
            let h = w.surface_height(x, y).expect("ground below");
            worst = worst.max((h - sine.height(x, y)).abs());
        }
    }
    // f32 heights add ~1 µm; the bound is attained to within a factor 2 (it is sharp for
    // the worst cell).
    assert!(worst < bound + 2e-6, "worst {worst} vs bound {bound}");
    assert!(worst > 0.4 * bound, "worst {worst} vs bound {bound}");
}

#[test]
fn obstacles_are_in_the_physics_whether_hidden_or_not() {
    let block = Obstacle::on_ground(0.5, 0.0, 0.0, [0.1, 0.2, 0.03]).hidden();
    let visible = Obstacle {
        yaw: 0.5,
        ..Obstacle::on_ground(-0.5, 0.3, 0.0, [0.1, 0.1, 0.05])
    };
    let scene = Scene {
        ground: Ground::flat(0.0),
        obstacles: vec![block, visible],
    };
    assert_eq!(
        scene.visible_obstacles().copied().collect::<Vec<_>>(),
        vec![visible]
    );
    let w = world_on(scene.ground.clone(), scene.obstacles.clone());
    let top = w.surface_height(0.52, 0.09).unwrap();
    assert!((top - 0.03).abs() < 1e-6, "{top}");
    assert!((w.surface_height(-0.5, 0.3).unwrap() - 0.05).abs() < 1e-6);
    assert!(w.surface_height(0.5, 0.15).unwrap().abs() < 1e-6); // beside the block
    let bad = Obstacle::on_ground(0.0, 0.0, 0.0, [0.1, -0.1, 0.1]);
    assert!(matches!(
        SimWorld::new(
            &hexapod_core::HexapodModel::phantomx(),
            &SimConfig::default(),
            &Scene {
                ground: Ground::flat(0.0),
                obstacles: vec![bad]
            }
        ),
        Err(hexapod_sim::SimError::InvalidParameter {
            name: "obstacle.size[1]",
            ..
        })
    ));
}

#[test]
fn stands_on_raised_flat_ground() {
    let scene = Scene {
        ground: Ground::flat(0.05),
        obstacles: vec![],
    };
    let (model, mut sim) = standing(&SimConfig::default(), &scene);
    run(&mut sim, 0.5);
    let z = sim.world().body_pose().x_b[2];
    let expected = 0.05 + model.stance().body_height + 0.008;
    assert!((z - expected).abs() < 0.002, "{z} vs {expected}");
}

#[test]
fn friction_holds_the_robot_on_a_ramp() {
    // A 5° ramp up along x, through the heightfield path: statics requires the contact
    // forces (normal and friction together) to sum to exactly the weight, straight up.
    let slope = 5f64.to_radians().tan();
    let ramp = Plane {
        a: slope,
        b: 0.0,
        c: 0.0,
    };
    let ground = Ground::from_terrain(&ramp, Rect::new(-0.6, -0.6, 0.6, 0.6), 0.1).unwrap();
    let (_, mut sim) = standing(
        &SimConfig::default(),
        &Scene {
            ground,
            obstacles: vec![],
        },
    );
    run(&mut sim, 1.5);
    let before = sim.world().feet();
    let mut total = nalgebra::Vector3::zeros();
    let n = 500;
    for _ in 0..n {
        sim.step().unwrap();
        total += sim
            .world()
            .feet()
            .0
            .iter()
            .map(|f| f.force)
            .sum::<nalgebra::Vector3<f64>>()
            / f64::from(n);
    }
    let weight = sim.world().total_mass() * GRAVITY;
    assert!(
        (total.z - weight).abs() < 0.02 * weight,
        "Σ Fz {} vs {weight}",
        total.z
    );
    assert!(
        total.xy().norm() < 0.02 * weight,
        "net horizontal {:?}",
        total.xy()
    );
    let after = sim.world().feet();
    for ((leg, a), b) in after.iter().zip(before.0.iter()) {
        assert!(a.in_contact, "{leg}");
        // Over 0.5 s (well inside the bound with the default 4 PGS sweeps).
        let slip = (a.position - b.position).norm();
        assert!(slip < 2e-4, "{leg} slipped {slip}");
    }
    // The body pitches with the ramp (nose up = negative rot_y).
    let pitch = sim.world().body_pose().pitch();
    assert!(pitch < -0.04 && pitch > -0.13, "pitch {pitch}");
}
