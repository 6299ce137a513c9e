//! The Wallace Figs. 11–13 of each `link mc` run: per asset, the 1st/50th/99th percentile of
//! the minimum received power in the previous window, the worst case (1st percentile − beard),
//! the threshold, and the 1st–99th percentile bands of parachute deploy and lander separation.

use std::path::Path;

use marsnet_output::plot::{
    Band, Chart, PlotError, RefLine, Rgb, Series, render_nonempty as render,
};

use crate::mc::record::slug;
use crate::mc::results::{EventPercentiles, McResults};

/// Consecutive `Some` runs of a trace as line pieces (no signal breaks the line).
fn pieces(times: &[f64], v: &[Option<f64>]) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur = Vec::new();
    for (t, x) in times.iter().zip(v) {
        match x {
            Some(x) => cur.push((*t, *x)),
            None if !cur.is_empty() => out.push(std::mem::take(&mut cur)),
            None => {}
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

/// The 1st–99th percentile band of an event's time over the cases, labelled `<name> 1-99 %`.
pub fn event_band(e: &EventPercentiles, name: &str, color: Rgb) -> Band {
    Band::vertical(e.p1_s, e.p99_s, format!("{name} 1-99 %"), color)
}

/// One figure per asset, `mc_<asset>.{svg,png}`.
///
/// # Errors
/// [`PlotError`] from drawing or writing a figure (a figure with nothing to draw is skipped).
pub fn mc(dir: &Path, r: &McResults) -> Result<(), PlotError> {
    let e = &r.event_times;
    for tr in &r.traces {
        let mut series = Vec::new();
        for (name, v, color) in [
            ("99th percentile", &tr.p99_dbm, Rgb(120, 170, 230)),
            ("50th percentile", &tr.p50_dbm, Rgb(30, 90, 200)),
            ("1st percentile", &tr.p1_dbm, Rgb(230, 120, 30)),
            (
                "worst case (1st percentile - beard)",
                &tr.worst_dbm,
                Rgb(140, 40, 170),
            ),
        ] {
            for (k, p) in pieces(&r.times_s, v).into_iter().enumerate() {
                series.push(Series::line(
                    if k == 0 {
                        name.to_string()
                    } else {
                        String::new()
                    },
                    p,
                    color,
                ));
            }
        }
        let chart = Chart {
            title: format!(
                "{}: min received power in previous window, {} cases [Wallace Figs. 11-13]",
                tr.asset, r.cases
            ),
            x_label: "time since entry, s".into(),
            y_label: "received power, dBm".into(),
            series,
            ref_lines: vec![RefLine::horizontal(
                tr.threshold_dbm,
                format!("threshold {:.0} dBm", tr.threshold_dbm),
                Rgb(200, 30, 30),
            )],
            bands: vec![
                event_band(&e.parachute, "PD", Rgb(60, 60, 60)),
                event_band(&e.lander_separation, "LS", Rgb(40, 160, 60)),
            ],
            ..Chart::default()
        };
        render(&chart, dir, &format!("mc_{}", slug(&tr.asset)))?;
    }
    Ok(())
}
