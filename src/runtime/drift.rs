//! Odometry drift (paper §IV, §V-B): the controller's estimate of where the body is drifts
//! away from where it truly is, so every terrain lookup it makes lands on the wrong spot of
//! its terrain map.
//!
//! The controller dead-reckons its position from the commanded twist; the robot it drives
//! is in the true world. Let the estimate be off by a rigid planar motion that grows with
//! time: at time t the controller believes a true world point p to be at
//!
//! p_est = c + R(δψ(t))·(p − c) + d(t),  d(t) = v·s,  δψ(t) = ω·s,  s = max(0, t − t₀),
//!
//! with c the pivot (the start position), v the drift velocity (m/s, world axes), ω the
//! heading drift rate (rad/s) and t₀ the time the drift starts to accumulate (the start of
//! the walk). Looking up its terrain map h_map at the estimate, the controller effectively
//! plans on the drifted terrain
//!
//! h_drift(p) = h_map(p_est(p)),  ∇h_drift(p) = R(δψ)ᵀ·∇h_map(p_est(p)),
//!
//! which is [`DriftedTerrain`]. Features of the map therefore appear shifted by −d(t): with
//! d pointing forward the controller expects a ramp early (legs left hanging on the flat
//! part before it), with d pointing backward it expects it late (legs pushed into the ramp:
//! overstepping). The run loop rebuilds the wrapper every tick from
//! [`OdometryDrift::offset`].

use hexapod_core::{Terrain, Vector2};

/// How the controller's position estimate drifts from the truth, growing with time.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct OdometryDrift {
    /// Drift velocity v: rate of change of estimated minus true body position (m/s, world
    /// x and y).
    pub velocity: [f64; 2],
    /// Heading drift rate ω: rate of change of estimated minus true yaw (rad/s).
    pub yaw_rate: f64,
    /// Pivot c of the heading error: the world point (x, y) the estimate turns about (m),
    /// the start position.
    pub pivot: [f64; 2],
    /// Time t₀ from which the drift accumulates (s).
    pub since: f64,
}

impl OdometryDrift {
    /// True if the drift never moves the estimate (zero velocity and yaw rate).
    pub fn is_zero(&self) -> bool {
        self.velocity == [0.0, 0.0] && self.yaw_rate == 0.0
    }

    /// The accumulated estimate error at time `t` (s).
    pub fn offset(&self, t: f64) -> DriftOffset {
        let s = (t - self.since).max(0.0);
        DriftOffset {
            shift: [self.velocity[0] * s, self.velocity[1] * s],
            yaw: self.yaw_rate * s,
            pivot: self.pivot,
        }
    }
}

/// The estimate error at one instant: p_est = pivot + R(yaw)·(p − pivot) + shift.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DriftOffset {
    /// d: estimated minus true position (m, world x and y).
    pub shift: [f64; 2],
    /// δψ: estimated minus true heading (rad).
    pub yaw: f64,
    /// c: the point the heading error turns about (m, world x and y).
    pub pivot: [f64; 2],
}

impl DriftOffset {
    /// Where the controller believes the true world point (x, y) is (m).
    pub fn estimated(&self, x: f64, y: f64) -> [f64; 2] {
        let (s, c) = self.yaw.sin_cos();
        let (dx, dy) = (x - self.pivot[0], y - self.pivot[1]);
        [
            self.pivot[0] + c * dx - s * dy + self.shift[0],
            self.pivot[1] + s * dx + c * dy + self.shift[1],
        ]
    }
}

/// The terrain the controller effectively plans on when its position estimate is off by
/// `offset`: its terrain map looked up at the estimated position, h_map(p_est(p)).
#[derive(Clone, Copy)]
pub struct DriftedTerrain<'a> {
    /// The controller's terrain map (world coordinates as the controller believes them).
    pub map: &'a dyn Terrain,
    /// The estimate error now.
    pub offset: DriftOffset,
}

impl<'a> DriftedTerrain<'a> {
    /// `map` as the controller sees it at time `t` (s) under `drift`.
    pub fn at(map: &'a dyn Terrain, drift: &OdometryDrift, t: f64) -> Self {
        DriftedTerrain {
            map,
            offset: drift.offset(t),
        }
    }
}

impl Terrain for DriftedTerrain<'_> {
    fn height(&self, x: f64, y: f64) -> f64 {
        let [u, v] = self.offset.estimated(x, y);
        self.map.height(u, v)
    }

    fn gradient(&self, x: f64, y: f64) -> Vector2<f64> {
        let [u, v] = self.offset.estimated(x, y);
        let g = self.map.gradient(u, v);
        // ∇h_drift = R(δψ)ᵀ ∇h_map (chain rule through p_est = c + R (p − c) + d).
        let (s, c) = self.offset.yaw.sin_cos();
        Vector2::new(c * g.x + s * g.y, -s * g.x + c * g.y)
    }

    fn height_gradient(&self, x: f64, y: f64) -> (f64, Vector2<f64>) {
        let [u, v] = self.offset.estimated(x, y);
        let (h, g) = self.map.height_gradient(u, v);
        let (s, c) = self.offset.yaw.sin_cos();
        (h, Vector2::new(c * g.x + s * g.y, -s * g.x + c * g.y))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use hexapod_core::terrain::{Ramp, Sine};

    fn ramp() -> Ramp {
        Ramp::new(0.2, [0.4, 0.0], 0.0, 0.0).unwrap()
    }

    #[test]
    fn no_drift_before_it_starts_and_linear_growth_after() {
        let d = OdometryDrift {
            velocity: [0.002, -0.001],
            yaw_rate: 0.01,
            pivot: [0.1, 0.2],
            since: 1.0,
        };
        assert_eq!(d.offset(0.5).shift, [0.0, 0.0]);
        assert_eq!(d.offset(0.5).yaw, 0.0);
        let o = d.offset(5.0);
        assert!((o.shift[0] - 0.008).abs() < 1e-15);
        assert!((o.shift[1] + 0.004).abs() < 1e-15);
        assert!((o.yaw - 0.04).abs() < 1e-15);
        assert!(OdometryDrift::default().is_zero() && !d.is_zero());
    }

    #[test]
    fn a_forward_drift_moves_the_ramp_back_by_exactly_the_drift() {
        let map = ramp();
        let t = DriftedTerrain {
            map: &map,
            offset: DriftOffset {
                shift: [0.05, 0.0],
                yaw: 0.0,
                pivot: [0.0, 0.0],
            },
        };
        // The controller thinks it is 50 mm further on: the ramp starts 50 mm early.
        let tan = 0.2f64.tan();
        for x in [0.0, 0.34, 0.36, 0.5, 1.0] {
            let expected = tan * (x + 0.05 - 0.4f64).max(0.0);
            assert!((t.height(x, 0.3) - expected).abs() < 1e-15, "x = {x}");
        }
        assert_eq!(t.gradient(0.34, 0.0), Vector2::zeros());
        assert!((t.gradient(0.36, 0.0).x - tan).abs() < 1e-15);
    }

    #[test]
    fn the_heading_error_turns_the_map_about_the_pivot() {
        let map = ramp();
        let yaw = 0.1f64;
        let t = DriftedTerrain {
            map: &map,
            offset: DriftOffset {
                shift: [0.0, 0.0],
                yaw,
                pivot: [0.0, 0.0],
            },
        };
        // The pivot is fixed; a point at distance r along the true x axis is believed at
        // heading yaw: (r cos yaw, r sin yaw).
        assert!((t.height(0.0, 0.0) - map.height(0.0, 0.0)).abs() < 1e-15);
        let r = 0.8;
        let expected = map.height(r * yaw.cos(), r * yaw.sin());
        assert!((t.height(r, 0.0) - expected).abs() < 1e-15);
        // The believed ramp's uphill direction is turned by −yaw in true coordinates.
        let g = t.gradient(r, 0.0);
        let tan = 0.2f64.tan();
        assert!((g.x - tan * yaw.cos()).abs() < 1e-15);
        assert!((g.y + tan * yaw.sin()).abs() < 1e-15);
    }

    #[test]
    fn gradient_matches_finite_differences_of_the_drifted_height() {
        let map = Sine::new(0.015, 0.1).unwrap();
        let t = DriftedTerrain {
            map: &map,
            offset: DriftOffset {
                shift: [0.03, -0.02],
                yaw: 0.3,
                pivot: [0.2, -0.1],
            },
        };
        let e = 1e-6;
        for (x, y) in [(0.0, 0.0), (0.37, -0.21), (1.3, 0.4)] {
            let g = t.gradient(x, y);
            let gx = (t.height(x + e, y) - t.height(x - e, y)) / (2.0 * e);
            let gy = (t.height(x, y + e) - t.height(x, y - e)) / (2.0 * e);
            assert!((g.x - gx).abs() < 1e-7 && (g.y - gy).abs() < 1e-7, "{g:?}");
            let (h, g2) = t.height_gradient(x, y);
            assert_eq!(h, t.height(x, y));
            assert_eq!(g2, g);
        }
    }
}
