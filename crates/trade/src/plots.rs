//! The trade's figures: each metric against the varied key (one key), a heat map over two
//! numeric keys, or lines against the last key, one per value of the others. A key whose
//! values are not numbers is a categorical axis labelled with its values.

use std::path::Path;

use marsnet_output::plot::{
    Chart, ColorScale, GridCells, GridChart, Marker, PlotError, Rgb, Series, render_grid,
};
use serde_json::Value;

use crate::results::{PointOut, TradeResults};

/// At most this many lines in one figure (the others are left to trade.csv).
const MAX_LINES: usize = 12;

/// A key's axis: the x coordinate of each value, the axis label, and tick labels for a
/// categorical axis (empty for a numeric one).
type KeyAxis = (Vec<f64>, String, Vec<(f64, String)>);

/// The tick text of a categorical value: a string without its quotes (`(none)` when empty),
/// anything else as TOML/JSON prints it.
fn category(v: &Value) -> String {
    match v.as_str() {
        Some("") => "(none)".to_string(),
        Some(s) => s.to_string(),
        None => v.to_string(),
    }
}

/// The axis of a key: the numbers themselves; for text values with one number each
/// (`"L+5d"`), those numbers; otherwise the value's index, labelled with the value.
fn axis(key: &str, values: &[Value]) -> KeyAxis {
    if let Some(x) = values
        .iter()
        .map(Value::as_f64)
        .collect::<Option<Vec<f64>>>()
    {
        return (x, key.to_string(), Vec::new());
    }
    let one_number = |v: &Value| -> Option<f64> {
        let s = v.as_str()?;
        let groups: Vec<&str> = s
            .split(|c: char| !(c.is_ascii_digit() || c == '.'))
            .filter(|g| !g.is_empty())
            .collect();
        match groups.as_slice() {
            [g] => g.parse().ok(),
            _ => None,
        }
    };
    if let Some(x) = values.iter().map(one_number).collect::<Option<Vec<f64>>>() {
        let mut sorted = x.clone();
        sorted.sort_by(f64::total_cmp);
        sorted.dedup();
        if sorted.len() == x.len() {
            let examples: Vec<String> = values.iter().take(2).map(|v| v.to_string()).collect();
            return (
                x,
                format!("{key} (the number in {} …)", examples.join(", ")),
                Vec::new(),
            );
        }
    }
    let x: Vec<f64> = (0..values.len()).map(|i| i as f64).collect();
    let ticks = x
        .iter()
        .zip(values)
        .map(|(x, v)| (*x, category(v)))
        .collect();
    (x, key.to_string(), ticks)
}

fn strictly_increasing(x: &[f64]) -> bool {
    x.windows(2).all(|w| w[0] < w[1]) && x.iter().all(|v| v.is_finite())
}

/// A metric's plot-file stem part: lower-case letters and digits, `_` for anything else.
pub(crate) fn slug(metric: &str) -> String {
    metric
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '_'
            }
        })
        .collect::<String>()
        .trim_matches('_')
        .to_string()
}

/// Every figure of `r` into `dir`.
///
/// # Errors
/// A figure that cannot be written.
pub fn write(dir: &Path, r: &TradeResults) -> Result<(), PlotError> {
    let n = r.parameters.len();
    let Some(last) = r.parameters.last() else {
        return Ok(());
    };
    let (x_last, x_label, x_ticks) = axis(&last.key, &last.values);
    let nl = last.values.len();
    // The points by grid index (a shard holds only some of them: the others are not drawn).
    let total: usize = r.parameters.iter().map(|p| p.values.len()).product();
    let mut at: Vec<Option<&PointOut>> = vec![None; total];
    for p in &r.points {
        if let Some(slot) = usize::try_from(p.index).ok().and_then(|i| at.get_mut(i)) {
            *slot = Some(p);
        }
    }
    for m in &r.metrics {
        let value = |p: usize| {
            at[p]
                .and_then(|q| q.metrics[m].as_f64())
                .unwrap_or(f64::NAN)
        };
        let stem = format!("trade_{}", slug(m));
        let title = format!("{}: {m}", r.command);
        if n == 2 {
            let first = &r.parameters[0];
            let (y, y_label, y_ticks) = axis(&first.key, &first.values);
            if strictly_increasing(&x_last)
                && x_ticks.is_empty()
                && y_ticks.is_empty()
                && strictly_increasing(&y)
                && x_last.len() > 1
                && y.len() > 1
            {
                let values: Vec<Option<f64>> = (0..total)
                    .map(|p| Some(value(p)).filter(|v| v.is_finite()))
                    .collect();
                let finite: Vec<f64> = values.iter().flatten().copied().collect();
                let lo = finite.iter().copied().fold(f64::INFINITY, f64::min);
                let hi = finite.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                let (lo, hi) = if lo < hi {
                    (lo, hi)
                } else {
                    (lo - 0.5, lo + 0.5)
                };
                let g = GridChart {
                    title,
                    x_label: x_label.clone(),
                    y_label,
                    x: x_last.clone(),
                    y,
                    cells: GridCells::Values {
                        values,
                        scale: ColorScale::viridis(lo, hi, m.clone()),
                    },
                    ..GridChart::default()
                };
                render_grid(&g, dir, &stem)?;
                continue;
            }
        }
        // Lines against the last key, one per combination of the others.
        let groups = total / nl.max(1);
        let series = (0..groups.min(MAX_LINES))
            .flat_map(|g| {
                let pts: Vec<(f64, f64)> = (0..nl)
                    .map(|i| (x_last[i], value(g * nl + i)))
                    .filter(|(_, y)| y.is_finite())
                    .collect();
                let name = match at[g * nl] {
                    Some(p0) if n > 1 => r.parameters[..n - 1]
                        .iter()
                        .map(|q| format!("{}={}", q.key, p0.values[&q.key]))
                        .collect::<Vec<_>>()
                        .join(", "),
                    _ => m.clone(),
                };
                let color = Rgb::palette(g);
                [
                    Series::line(name, pts.clone(), color),
                    Series::markers("", pts, color, Marker::Circle),
                ]
            })
            .collect();
        let chart = Chart {
            title,
            x_label: x_label.clone(),
            y_label: m.clone(),
            series,
            x_tick_labels: x_ticks.clone(),
            ..Chart::default()
        };
        marsnet_output::plot::render_nonempty(&chart, dir, &stem)?;
    }
    Ok(())
}
