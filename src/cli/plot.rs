//! Time-series plots of a run (SVG, plotters).

use crate::runtime::TickView;
use plotters::prelude::*;
use std::path::Path;

/// Per-tick body state collected during a run: time (s), roll and pitch (rad), height (m).
#[derive(Debug, Default, Clone)]
pub struct Series {
    /// Time (s).
    pub time: Vec<f64>,
    /// True body roll (rad).
    pub roll: Vec<f64>,
    /// True body pitch (rad).
    pub pitch: Vec<f64>,
    /// True body height (m).
    pub height: Vec<f64>,
    /// Planned body height (m).
    pub planned_height: Vec<f64>,
}

impl Series {
    /// Appends a tick (ticks without ground truth are skipped).
    pub fn push(&mut self, v: &TickView<'_>) {
        if let Some(t) = v.truth {
            let (r, p, _) = t.body.rotation.euler_angles();
            self.time.push(v.time);
            self.roll.push(r);
            self.pitch.push(p);
            self.height.push(t.body.translation.vector.z);
            self.planned_height
                .push(v.data.locomotion().t_gb().translation.vector.z);
        }
    }

    /// Writes body roll/pitch (deg) and height (mm) over time to an SVG.
    ///
    /// # Errors
    /// The drawing backend's error as text.
    pub fn plot_body(&self, path: &Path, title: &str) -> Result<(), String> {
        let root = SVGBackend::new(path, (900, 600)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let (top, bottom) = root.split_vertically(300);
        let t_max = self.time.last().copied().unwrap_or(1.0).max(1e-3);
        let deg: Vec<(f64, f64, f64)> = self
            .time
            .iter()
            .zip(self.roll.iter().zip(&self.pitch))
            .map(|(t, (r, p))| (*t, r.to_degrees(), p.to_degrees()))
            .collect();
        let a_max = deg
            .iter()
            .map(|(_, r, p)| r.abs().max(p.abs()))
            .fold(1.0_f64, f64::max);
        let mut c = ChartBuilder::on(&top)
            .caption(format!("{title}: body roll and pitch"), ("sans-serif", 18))
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(50)
            .build_cartesian_2d(0.0..t_max, -a_max * 1.1..a_max * 1.1)
            .map_err(|e| e.to_string())?;
        c.configure_mesh()
            .x_desc("t (s)")
            .y_desc("deg")
            .draw()
            .map_err(|e| e.to_string())?;
        c.draw_series(LineSeries::new(deg.iter().map(|(t, r, _)| (*t, *r)), &RED))
            .map_err(|e| e.to_string())?
            .label("roll")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED));
        c.draw_series(LineSeries::new(deg.iter().map(|(t, _, p)| (*t, *p)), &BLUE))
            .map_err(|e| e.to_string())?
            .label("pitch")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE));
        c.configure_series_labels()
            .border_style(BLACK)
            .draw()
            .map_err(|e| e.to_string())?;
        let mm: Vec<(f64, f64, f64)> = self
            .time
            .iter()
            .zip(self.height.iter().zip(&self.planned_height))
            .map(|(t, (h, p))| (*t, h * 1e3, p * 1e3))
            .collect();
        let lo = mm
            .iter()
            .map(|v| v.1.min(v.2))
            .fold(f64::INFINITY, f64::min);
        let hi = mm
            .iter()
            .map(|v| v.1.max(v.2))
            .fold(f64::NEG_INFINITY, f64::max);
        let (lo, hi) = if lo.is_finite() {
            (lo - 5.0, hi + 5.0)
        } else {
            (0.0, 1.0)
        };
        let mut c = ChartBuilder::on(&bottom)
            .caption("body height", ("sans-serif", 18))
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(50)
            .build_cartesian_2d(0.0..t_max, lo..hi)
            .map_err(|e| e.to_string())?;
        c.configure_mesh()
            .x_desc("t (s)")
            .y_desc("mm")
            .draw()
            .map_err(|e| e.to_string())?;
        c.draw_series(LineSeries::new(mm.iter().map(|(t, h, _)| (*t, *h)), &BLACK))
            .map_err(|e| e.to_string())?
            .label("true")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
        c.draw_series(LineSeries::new(mm.iter().map(|(t, _, p)| (*t, *p)), &GREEN))
            .map_err(|e| e.to_string())?
            .label("planned")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], GREEN));
        c.configure_series_labels()
            .border_style(BLACK)
            .draw()
            .map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())
    }
}
