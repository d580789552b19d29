//! A terrain sampled on a regular grid: the heightfield collider's data, and what the run
//! loop logs as the `/terrain` grid.

use crate::error::SimError;
use hexapod_core::{Terrain, Vector2};

/// Largest number of grid samples accepted (16 M, 128 MiB of f64).
const MAX_SAMPLES: usize = 1 << 24;

/// An axis-aligned rectangle of the world plane (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rect {
    /// Lower-left corner (min x, min y).
    pub min: Vector2<f64>,
    /// Upper-right corner (max x, max y).
    pub max: Vector2<f64>,
}

impl Rect {
    /// Checks that the corners are finite and max exceeds min on both axes.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] naming the bad corner (`heightfield.rect.max.x`, ...).
    pub fn validate(&self) -> Result<(), SimError> {
        let bad = |name, value, reason| SimError::InvalidParameter {
            name,
            value,
            reason,
        };
        let corners = [
            ("heightfield.rect.min.x", self.min.x),
            ("heightfield.rect.min.y", self.min.y),
            ("heightfield.rect.max.x", self.max.x),
            ("heightfield.rect.max.y", self.max.y),
        ];
        for (name, v) in corners {
            if !v.is_finite() {
                return Err(bad(name, v, "must be finite"));
            }
        }
        let size = self.max - self.min;
        if size.x <= 0.0 {
            return Err(bad(
                "heightfield.rect.max.x",
                self.max.x,
                "must exceed min.x",
            ));
        }
        if size.y <= 0.0 {
            return Err(bad(
                "heightfield.rect.max.y",
                self.max.y,
                "must exceed min.y",
            ));
        }
        Ok(())
    }

    /// The rectangle [x0, x1] × [y0, y1].
    pub fn new(x0: f64, y0: f64, x1: f64, y1: f64) -> Rect {
        Rect {
            min: Vector2::new(x0, y0),
            max: Vector2::new(x1, y1),
        }
    }
}

/// Heights h(x, y) sampled at (x0 + i·dx, y0 + j·dy), i < nx, j < ny.
#[derive(Clone, Debug, PartialEq)]
pub struct HeightGrid {
    origin: Vector2<f64>,
    spacing: Vector2<f64>,
    nx: usize,
    ny: usize,
    /// Row-major over y: `heights[j * nx + i]`.
    heights: Vec<f64>,
}

impl HeightGrid {
    /// Samples `terrain` over `rect` with cells of at most `resolution` metres: the grid has
    /// ⌈width/resolution⌉ + 1 columns spread evenly from min x to max x (the same along y),
    /// so the rectangle's edges are sampled exactly.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] for a non-finite or empty rectangle, a non-positive
    /// resolution or more than 16 M samples; [`SimError::NonFiniteTerrain`] if the terrain
    /// returns a non-finite height.
    pub fn sample(
        terrain: &dyn Terrain,
        rect: Rect,
        resolution: f64,
    ) -> Result<HeightGrid, SimError> {
        let bad = |name, value, reason| SimError::InvalidParameter {
            name,
            value,
            reason,
        };
        if !(resolution.is_finite() && resolution > 0.0) {
            return Err(bad("heightfield.resolution", resolution, "must be > 0"));
        }
        rect.validate()?;
        let size = rect.max - rect.min;
        let cells = |len: f64| (len / resolution).ceil().max(1.0);
        let (cx, cy) = (cells(size.x), cells(size.y));
        if (cx + 1.0) * (cy + 1.0) > MAX_SAMPLES as f64 {
            return Err(bad(
                "heightfield.resolution",
                resolution,
                "gives more than 16M samples over the rectangle",
            ));
        }
        let (nx, ny) = (cx as usize + 1, cy as usize + 1);
        let spacing = Vector2::new(size.x / cx, size.y / cy);
        let mut heights = Vec::with_capacity(nx * ny);
        for j in 0..ny {
            for i in 0..nx {
                let x = rect.min.x + i as f64 * spacing.x;
                let y = rect.min.y + j as f64 * spacing.y;
                let h = terrain.height(x, y);
                if !h.is_finite() {
                    return Err(SimError::NonFiniteTerrain { x, y, value: h });
                }
                heights.push(h);
            }
        }
        Ok(HeightGrid {
            origin: rect.min,
            spacing,
            nx,
            ny,
            heights,
        })
    }

    /// Largest height error (m) of the triangulated collider against a terrain whose
    /// Hessian has spectral norm at most `curvature` (1/m), for cells `dx` × `dy` (m):
    /// κ·(dx² + dy²)/8. On a triangle, f − I f = −½ Σ λᵢ (vᵢ − x)ᵀ H (vᵢ − x), and
    /// Σ λᵢ |vᵢ − x|² ≤ R², R the circumradius, here half the cell diagonal. The paper's
    /// sinusoid with A = 15 mm, λ = 100 mm (κ = A/λ² = 1.5 /m) on 2 cm cells: 0.15 mm, below
    /// the contact's 0.1–0.4 mm penetration.
    pub fn interpolation_bound(curvature: f64, dx: f64, dy: f64) -> f64 {
        curvature * (dx * dx + dy * dy) / 8.0
    }

    /// World (x, y) of sample (0, 0) (m).
    pub fn origin(&self) -> Vector2<f64> {
        self.origin
    }

    /// Sample spacing (dx, dy) (m).
    pub fn spacing(&self) -> Vector2<f64> {
        self.spacing
    }

    /// Number of samples along x and y.
    pub fn dims(&self) -> (usize, usize) {
        (self.nx, self.ny)
    }

    /// The covered rectangle.
    pub fn rect(&self) -> Rect {
        let far = self.origin
            + Vector2::new(
                self.spacing.x * (self.nx - 1) as f64,
                self.spacing.y * (self.ny - 1) as f64,
            );
        Rect {
            min: self.origin,
            max: far,
        }
    }

    /// Height of sample (i, j) (m).
    pub fn get(&self, i: usize, j: usize) -> f64 {
        self.heights[j * self.nx + i]
    }

    /// All heights, row-major over y (`[j * nx + i]`).
    pub fn heights(&self) -> &[f64] {
        &self.heights
    }

    /// Bilinear interpolation of the samples at world (x, y), clamped to the rectangle (m).
    /// The collider triangulates each cell, so on curved terrain the two differ by at most
    /// the terrain's curvature over one cell.
    pub fn height_at(&self, x: f64, y: f64) -> f64 {
        let u = ((x - self.origin.x) / self.spacing.x).clamp(0.0, (self.nx - 1) as f64);
        let v = ((y - self.origin.y) / self.spacing.y).clamp(0.0, (self.ny - 1) as f64);
        let i = (u.floor() as usize).min(self.nx - 2);
        let j = (v.floor() as usize).min(self.ny - 2);
        let (fu, fv) = (u - i as f64, v - j as f64);
        let h00 = self.get(i, j);
        let h10 = self.get(i + 1, j);
        let h01 = self.get(i, j + 1);
        let h11 = self.get(i + 1, j + 1);
        (h00 * (1.0 - fu) + h10 * fu) * (1.0 - fv) + (h01 * (1.0 - fu) + h11 * fu) * fv
    }
}

#[cfg(test)]
// Exact comparisons: the expected values are exact by construction.
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;

    struct Plane;
    impl Terrain for Plane {
        fn height(&self, x: f64, y: f64) -> f64 {
            0.1 * x - 0.05 * y + 0.01
        }
        fn gradient(&self, _x: f64, _y: f64) -> Vector2<f64> {
            Vector2::new(0.1, -0.05)
        }
    }

    #[test]
    fn grid_covers_the_rectangle_and_interpolates_planes_exactly() {
        let g = HeightGrid::sample(&Plane, Rect::new(-1.0, -0.5, 1.0, 0.5), 0.3).unwrap();
        assert_eq!(g.dims(), (8, 5)); // ceil(2/0.3) = 7 cells, ceil(1/0.3) = 4 cells
        let r = g.rect();
        assert!((r.max.x - 1.0).abs() < 1e-12 && (r.max.y - 0.5).abs() < 1e-12);
        for (x, y) in [(0.0, 0.0), (0.33, -0.21), (-0.99, 0.49), (0.7, 0.1)] {
            assert!((g.height_at(x, y) - Plane.height(x, y)).abs() < 1e-12);
        }
        // Clamped outside.
        assert!((g.height_at(5.0, 0.0) - Plane.height(1.0, 0.0)).abs() < 1e-12);
    }

    #[test]
    fn bad_input_is_named() {
        let e = HeightGrid::sample(&Plane, Rect::new(0.0, 0.0, 1.0, 1.0), 0.0).unwrap_err();
        assert!(matches!(
            e,
            SimError::InvalidParameter {
                name: "heightfield.resolution",
                ..
            }
        ));
        let e = HeightGrid::sample(&Plane, Rect::new(1.0, 0.0, 1.0, 1.0), 0.1).unwrap_err();
        assert!(matches!(
            e,
            SimError::InvalidParameter {
                name: "heightfield.rect.max.x",
                ..
            }
        ));
        let e = HeightGrid::sample(&Plane, Rect::new(0.0, 0.0, 100.0, 100.0), 1e-3).unwrap_err();
        assert!(matches!(
            e,
            SimError::InvalidParameter {
                name: "heightfield.resolution",
                ..
            }
        ));
        struct Nan;
        impl Terrain for Nan {
            fn height(&self, x: f64, _y: f64) -> f64 {
                if x > 0.5 { f64::NAN } else { 0.0 }
            }
            fn gradient(&self, _x: f64, _y: f64) -> Vector2<f64> {
                Vector2::zeros()
            }
        }
        let e = HeightGrid::sample(&Nan, Rect::new(0.0, 0.0, 1.0, 1.0), 0.25).unwrap_err();
        assert!(matches!(e, SimError::NonFiniteTerrain { x, .. } if x == 0.75));
    }
}
