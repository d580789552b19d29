//! `/terrain`: h(x, y) sampled into a Foxglove grid with a FLOAT32 `elevation` field.

use super::frames::stamp;
use foxglove::messages::{
    Grid, PackedElementField, Pose, Quaternion, Vector2, Vector3, packed_element_field,
};
use hexapod_core::Terrain;

/// Samples `terrain` at the cell centres of the rectangle `[min, max]` (world x, y, m) with
/// square cells of `cell` m; row-major, x along columns, y along rows, little-endian f32.
pub fn elevation_grid(
    terrain: &dyn Terrain,
    min: [f64; 2],
    max: [f64; 2],
    cell: f64,
    t: u64,
) -> Grid {
    let cell = if cell.is_finite() && cell > 0.0 {
        cell
    } else {
        0.01
    };
    let cols = (((max[0] - min[0]) / cell).ceil().max(1.0)) as u32;
    let rows = (((max[1] - min[1]) / cell).ceil().max(1.0)) as u32;
    let mut data = Vec::with_capacity((cols * rows * 4) as usize);
    for r in 0..rows {
        for c in 0..cols {
            let x = min[0] + (f64::from(c) + 0.5) * cell;
            let y = min[1] + (f64::from(r) + 0.5) * cell;
            data.extend_from_slice(&(terrain.height(x, y) as f32).to_le_bytes());
        }
    }
    Grid {
        timestamp: Some(stamp(t)),
        frame_id: "world".to_owned(),
        pose: Some(Pose {
            position: Some(Vector3 {
                x: min[0],
                y: min[1],
                z: 0.0,
            }),
            orientation: Some(Quaternion {
                x: 0.0,
                y: 0.0,
                z: 0.0,
                w: 1.0,
            }),
        }),
        column_count: cols,
        cell_size: Some(Vector2 { x: cell, y: cell }),
        row_stride: cols * 4,
        cell_stride: 4,
        fields: vec![PackedElementField {
            name: "elevation".to_owned(),
            offset: 0,
            r#type: packed_element_field::NumericType::Float32 as i32,
        }],
        data: data.into(),
    }
}
