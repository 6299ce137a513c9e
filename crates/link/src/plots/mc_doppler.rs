//! The Doppler figures of `link mc` (Wallace et al. Figs. 17–19), one set per Earth station
//! (the paper shows the DTE predicts of one telescope; the stations' differences from the
//! nominal are nearly the same, their absolute shifts differ by the stations' rotation):
//!
//! * `mc_doppler_<station>` (Fig. 17): the Doppler shift of the first `doppler.cases_drawn`
//!   cases (blue) and the nominal (red), kHz;
//! * `mc_doppler_<station>_vs_nominal` (Fig. 18): the cases' difference from the nominal, Hz;
//! * `mc_doppler_<station>_vs_no_chute` (Fig. 19): the cases' difference from the no-chute
//!   reference (blue) and the nominal's (red), Hz.
//!
//! x: each case's own time since its entry (emission), from 60 s before entry to 60 s after
//! the latest drawn touchdown; bands: the 1st–99th percentile of parachute deploy and of
//! touchdown over all cases; a line at the no-chute reference's impact.

use std::path::Path;

use marsnet_output::plot::{Band, Chart, PlotError, RefLine, Rgb, Series, SeriesStyle, render};

use super::mc::event_band;
use crate::design::LinkDesign;
use crate::mc::case::CaseResult;
use crate::mc::doppler_results::StationDopplerStats;
use crate::mc::record::slug;
use crate::mc::results::McResults;

/// The cases' colour (the paper's blue).
const CASE: Rgb = Rgb(70, 110, 225);
/// The reference's colour (the paper's red).
const REFERENCE: Rgb = Rgb(215, 30, 30);
/// Margin of the plotted window before entry and after the latest touchdown, s.
const PAD_S: f64 = 60.0;

/// What the three figures of a station plot: y per case (from the case's difference from the
/// nominal at grid index k) and the red reference, and the labels.
struct Figure<'a> {
    stem: String,
    title: String,
    y_label: &'a str,
    case_y: Box<dyn Fn(usize, f64) -> f64 + 'a>,
    reference: (String, Vec<f64>),
}

/// Every station's three figures (module docs) into `dir`.
///
/// # Errors
/// [`PlotError`].
pub fn mc_doppler(
    dir: &Path,
    r: &McResults,
    design: &LinkDesign,
    cases: &[CaseResult],
) -> Result<(), PlotError> {
    let drawn = &cases[..r.doppler.cases_drawn.min(cases.len())];
    let td = drawn
        .iter()
        .map(|c| c.events.touchdown_s)
        .fold(design.track.edl.events.touchdown_s, f64::max);
    let window = (-PAD_S, td + PAD_S);
    let inside: Vec<usize> = (0..r.times_s.len())
        .filter(|&k| (window.0..=window.1).contains(&r.times_s[k]))
        .collect();
    for (k, s) in r.doppler.stations.iter().enumerate() {
        for fig in figures(s, drawn.len()) {
            let mut series: Vec<Series> = drawn
                .iter()
                .enumerate()
                .filter_map(|(i, c)| {
                    let d = &c.doppler.get(k)?.vs_nominal_hz;
                    let points = inside
                        .iter()
                        .filter_map(|&j| {
                            Some((r.times_s[j], (fig.case_y)(j, f64::from(*d.get(j)?))))
                        })
                        .collect();
                    let name = if i == 0 {
                        format!("{} cases", drawn.len())
                    } else {
                        String::new()
                    };
                    Some(thin(name, points))
                })
                .collect();
            let (name, y) = &fig.reference;
            let points = inside.iter().map(|&j| (r.times_s[j], y[j])).collect();
            series.push(Series::line(name.clone(), points, REFERENCE));
            let chart = Chart {
                title: fig.title.clone(),
                x_label: "spacecraft time since entry [s]".into(),
                y_label: fig.y_label.into(),
                series,
                x_range: Some(window),
                ref_lines: vec![RefLine::vertical(
                    design.doppler.no_chute.events.touchdown_s,
                    "no-chute impact",
                    Rgb(80, 80, 80),
                )],
                bands: event_bands(r),
                ..Chart::default()
            };
            render(&chart, dir, &fig.stem)?;
        }
    }
    Ok(())
}

/// The three figures of station `s` with `n` cases drawn.
fn figures(s: &StationDopplerStats, n: usize) -> Vec<Figure<'_>> {
    let tr = &s.traces;
    let stem = format!("mc_doppler_{}", slug(&s.name));
    let zero = vec![0.0; tr.nominal_hz.len()];
    vec![
        Figure {
            stem: stem.clone(),
            title: format!(
                "{}: DTE Doppler shift, {n} cases, nominal red [Wallace Fig. 17]",
                s.name
            ),
            y_label: "Doppler shift [kHz] (+ = approaching)",
            case_y: Box::new(move |j, d| (tr.nominal_hz[j] + d) * 1e-3),
            reference: (
                "nominal".into(),
                tr.nominal_hz.iter().map(|v| v * 1e-3).collect(),
            ),
        },
        Figure {
            stem: format!("{stem}_vs_nominal"),
            title: format!(
                "{}: Doppler difference from nominal, {n} cases [Wallace Fig. 18]",
                s.name
            ),
            y_label: "case − nominal [Hz]",
            case_y: Box::new(|_, d| d),
            reference: ("nominal".into(), zero),
        },
        Figure {
            stem: format!("{stem}_vs_no_chute"),
            title: format!(
                "{}: Doppler difference from no-chute, {n} cases [Wallace Fig. 19]",
                s.name
            ),
            y_label: "case − no-chute [Hz]",
            case_y: Box::new(move |j, d| d + tr.nominal_minus_no_chute_hz[j]),
            reference: ("nominal".into(), tr.nominal_minus_no_chute_hz.clone()),
        },
    ]
}

/// A solid 1-px line.
fn thin(name: String, points: Vec<(f64, f64)>) -> Series {
    Series {
        name,
        points,
        style: SeriesStyle::Line {
            color: CASE,
            width: 1,
            dashed: false,
        },
    }
}

/// The 1st–99th percentile bands of parachute deploy and touchdown.
fn event_bands(r: &McResults) -> Vec<Band> {
    let e = &r.event_times;
    vec![
        event_band(&e.parachute, "PD", Rgb(60, 60, 60)),
        event_band(&e.touchdown, "TD", Rgb(40, 160, 60)),
    ]
}
