//! The summary's figures (SVG, with the command line's plot helpers): per numeric varied
//! field, the share of runs that fell, the mean largest tilt and the oversteps per run
//! against its values, one curve per series value (e.g. per controller).

use super::summary::{AxisTable, Summary};
use crate::cli::plot::{Line, Panel, plot_panels};
use plotters::style::RGBColor;
use std::path::{Path, PathBuf};

/// Curve colours, in series order.
const COLORS: [RGBColor; 6] = [
    RGBColor(200, 30, 30),
    RGBColor(30, 80, 200),
    RGBColor(20, 140, 60),
    RGBColor(160, 90, 0),
    RGBColor(120, 40, 160),
    RGBColor(0, 0, 0),
];

/// The figure file of a field: `by_<field>.svg`, the path's punctuation as `_`.
pub fn file_name(field: &str) -> String {
    let stem: String = field
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    format!("by_{}.svg", stem.trim_matches('_'))
}

fn panels(summary: &Summary, table: &AxisTable) -> Vec<Panel> {
    let mut series: Vec<Option<serde_json::Value>> = Vec::new();
    for l in &table.lines {
        if !series.contains(&l.series) {
            series.push(l.series.clone());
        }
    }
    let curves = |f: &dyn Fn(&super::summary::GroupStats) -> f64| {
        series
            .iter()
            .enumerate()
            .map(|(k, s)| Line {
                label: match s {
                    Some(serde_json::Value::String(v)) => v.clone(),
                    Some(v) => v.to_string(),
                    None => "all runs".to_owned(),
                },
                color: COLORS[k % COLORS.len()],
                points: table
                    .lines
                    .iter()
                    .filter(|l| l.series == *s && l.stats.runs > l.stats.failed)
                    .filter_map(|l| Some((l.value.as_f64()?, f(&l.stats))))
                    .collect(),
            })
            .collect()
    };
    let by = |what: &str| match &summary.series {
        Some(s) => format!("{what} by {s}"),
        None => what.to_owned(),
    };
    let x_desc = table.field.clone();
    vec![
        Panel {
            title: by(&format!("{}: runs that fell", summary.name)),
            x_desc: x_desc.clone(),
            y_desc: "%".to_owned(),
            lines: curves(&|s| 100.0 * s.fall_rate()),
            markers: Vec::new(),
        },
        Panel {
            title: by("largest body tilt, mean over runs"),
            x_desc: x_desc.clone(),
            y_desc: "deg".to_owned(),
            lines: curves(&|s| s.tilt_max_mean.to_degrees()),
            markers: Vec::new(),
        },
        Panel {
            title: by("oversteps per run"),
            x_desc,
            y_desc: "events".to_owned(),
            lines: curves(&|s| s.oversteps_mean),
            markers: Vec::new(),
        },
    ]
}

/// Writes one figure per numeric table of `summary` into `dir`; their paths.
///
/// # Errors
/// The drawing backend's error, naming the file.
pub fn write(summary: &Summary, dir: &Path) -> Result<Vec<PathBuf>, String> {
    let mut files = Vec::new();
    for t in summary.tables.iter().filter(|t| t.numeric) {
        let path = dir.join(file_name(&t.field));
        plot_panels(&path, &panels(summary, t), 280)
            .map_err(|e| format!("{}: {e}", path.display()))?;
        files.push(path);
    }
    Ok(files)
}
