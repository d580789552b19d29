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

/// One curve of a [`Panel`]: a legend label, a colour and (x, y) points.
#[derive(Debug, Clone)]
pub struct Line {
    /// Legend label.
    pub label: String,
    /// Colour.
    pub color: RGBColor,
    /// Points (x, y), in drawing units (the caller converts to mm, deg, ...).
    pub points: Vec<(f64, f64)>,
}

/// One chart of a stacked figure.
#[derive(Debug, Clone, Default)]
pub struct Panel {
    /// Caption.
    pub title: String,
    /// x-axis description with its unit.
    pub x_desc: String,
    /// y-axis description with its unit.
    pub y_desc: String,
    /// The curves.
    pub lines: Vec<Line>,
    /// x positions of dashed vertical markers (e.g. the ramp's start line).
    pub markers: Vec<f64>,
}

impl Panel {
    /// The (x, y) bounds of the curves and markers, padded by 5 % (1 unit if flat).
    fn bounds(&self) -> ((f64, f64), (f64, f64)) {
        let pts = self.lines.iter().flat_map(|l| l.points.iter());
        let finite = |v: &f64| v.is_finite();
        let xs = pts
            .clone()
            .map(|p| p.0)
            .chain(self.markers.iter().copied())
            .filter(finite);
        let ys = pts.map(|p| p.1).filter(finite);
        let range = |it: &mut dyn Iterator<Item = f64>| {
            let (lo, hi) = it.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
            if !lo.is_finite() {
                return (0.0, 1.0);
            }
            let pad = if hi > lo { 0.05 * (hi - lo) } else { 1.0 };
            (lo - pad, hi + pad)
        };
        (range(&mut xs.into_iter()), range(&mut ys.into_iter()))
    }
}

/// Writes `panels` stacked vertically into one SVG of width 900 px, `height` px per panel.
///
/// # Errors
/// The drawing backend's error as text.
pub fn plot_panels(path: &Path, panels: &[Panel], height: u32) -> Result<(), String> {
    let n = panels.len().max(1);
    let root = SVGBackend::new(path, (900, height * n as u32)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    for (area, panel) in root.split_evenly((n, 1)).iter().zip(panels) {
        let ((x0, x1), (y0, y1)) = panel.bounds();
        let mut c = ChartBuilder::on(area)
            .caption(&panel.title, ("sans-serif", 18))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(55)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| e.to_string())?;
        c.configure_mesh()
            .x_desc(panel.x_desc.as_str())
            .y_desc(panel.y_desc.as_str())
            .draw()
            .map_err(|e| e.to_string())?;
        for &m in &panel.markers {
            let dashes = (0..40).map(|k| {
                let f = |k: f64| y0 + (y1 - y0) * k / 40.0;
                PathElement::new(vec![(m, f(k as f64)), (m, f(k as f64 + 0.5))], BLACK)
            });
            c.draw_series(dashes).map_err(|e| e.to_string())?;
        }
        for line in &panel.lines {
            let color = line.color;
            c.draw_series(LineSeries::new(line.points.iter().copied(), color))
                .map_err(|e| e.to_string())?
                .label(line.label.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
        }
        c.configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|e| e.to_string())?;
    }
    root.present().map_err(|e| e.to_string())
}
