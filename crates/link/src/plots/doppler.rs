//! The Doppler predicts of `link design` (Wallace et al. Figs. 17 and 19, nominal only):
//! `doppler_earth` (Δf at every Earth station, nominal solid and no-chute reference dashed),
//! `doppler_relays` (the same for the orbiters and flybys) and `doppler_no_chute_difference`
//! (nominal − no-chute for every asset: zero until parachute deploy, then the deploy jump).
//! x: spacecraft (emission) time since entry, from 60 s before entry to 60 s after touchdown;
//! vertical lines at entry, parachute deploy, the no-chute impact and touchdown.

use std::path::Path;

use marsnet_output::plot::{Chart, PlotError, RefLine, Rgb, Series, SeriesStyle, render_nonempty};

use crate::design::LinkDesign;
use crate::relay::AssetKind;

/// Colour of the event lines.
const EVENT: Rgb = Rgb(80, 80, 80);

/// Margin of the plotted window before entry and after touchdown, s.
const PAD_S: f64 = 60.0;

/// The three figures (module docs) into `dir`; a figure with no asset is skipped.
///
/// # Errors
/// [`PlotError`].
pub fn doppler(dir: &Path, d: &LinkDesign) -> Result<(), PlotError> {
    let p = &d.doppler;
    let td = d.track.edl.events.touchdown_s;
    let window = (-PAD_S, td + PAD_S);
    let inside: Vec<usize> = (0..p.times_s.len())
        .filter(|&k| (window.0..=window.1).contains(&p.times_s[k]))
        .collect();
    let pts = |v: &[f64], scale: f64| -> Vec<(f64, f64)> {
        inside
            .iter()
            .map(|&k| (p.times_s[k], v[k] * scale))
            .collect()
    };
    let traces = |station: bool| -> Vec<Series> {
        let chosen = p
            .assets
            .iter()
            .filter(|a| (a.kind == AssetKind::Station) == station);
        chosen
            .enumerate()
            .flat_map(|(i, a)| {
                let color = Rgb::palette(i);
                [
                    Series::line(
                        format!("{} nominal", a.name),
                        pts(&a.nominal_hz, 1e-3),
                        color,
                    ),
                    dashed(
                        format!("{} no chute", a.name),
                        pts(&a.no_chute_hz, 1e-3),
                        color,
                    ),
                ]
            })
            .collect()
    };
    let chart = |title: &str, y_label: &str, series: Vec<Series>| Chart {
        title: title.into(),
        x_label: "spacecraft time since entry [s]".into(),
        y_label: y_label.into(),
        series,
        x_range: Some(window),
        ref_lines: event_lines(d),
        ..Chart::default()
    };
    let f_mhz = p.carrier_hz / 1e6;
    render_nonempty(
        &chart(
            &format!(
                "DTE Doppler shift of the {f_mhz:.3} MHz carrier (cf. Fig. 17; + = approaching)"
            ),
            "Doppler shift [kHz]",
            traces(true),
        ),
        dir,
        "doppler_earth",
    )?;
    render_nonempty(
        &chart(
            &format!("Relay Doppler shift of the {f_mhz:.3} MHz carrier (+ = approaching)"),
            "Doppler shift [kHz]",
            traces(false),
        ),
        dir,
        "doppler_relays",
    )?;
    let diffs = p
        .assets
        .iter()
        .enumerate()
        .map(|(i, a)| {
            let d = a.no_chute_difference_hz();
            Series::line(a.name.clone(), pts(&d, 1.0), Rgb::palette(i))
        })
        .collect();
    render_nonempty(
        &chart(
            "Doppler difference from the no-chute trajectory (cf. Fig. 19, nominal)",
            "nominal − no-chute [Hz]",
            diffs,
        ),
        dir,
        "doppler_no_chute_difference",
    )
}

/// A dashed 2-px line.
fn dashed(name: String, points: Vec<(f64, f64)>, color: Rgb) -> Series {
    Series {
        name,
        points,
        style: SeriesStyle::Line {
            color,
            width: 2,
            dashed: true,
        },
    }
}

/// Entry, parachute deploy, no-chute impact and touchdown.
fn event_lines(d: &LinkDesign) -> Vec<RefLine> {
    let ev = &d.track.edl.events;
    [
        (0.0, "entry"),
        (ev.parachute_s, "parachute"),
        (d.doppler.no_chute.events.touchdown_s, "no-chute impact"),
        (ev.touchdown_s, "touchdown"),
    ]
    .into_iter()
    .map(|(t, name)| RefLine::vertical(t, name, EVENT))
    .collect()
}
