//! The Albert & Schaub figures of each `target` run, drawn with `marsnet_output::plot` into
//! `plots/` of the output folder (SVG and PNG; a figure without data is skipped): Figs. 1–2
//! ([`sweep`]), Figs. 3, 4 and 6 ([`design`]), Fig. 8 and the error histograms ([`mc`]).

use std::path::Path;

use marsnet_output::plot::{
    Aspect, Chart, HistogramChart, Marker, PlotError, RefLine, Rgb, Series, SeriesStyle,
    render_histogram_nonempty as render_histogram, render_nonempty as render,
};

use crate::demo::DemoCase;
use crate::design_report::{DesignReport, LinearityLimits};
use crate::linearity::LinearityPoint;
use crate::mc::record::{TrialRecord, TrialStatus};
use crate::mc::results::NominalSite;
use crate::sweep::{SWEEP_PROBES, SweepResult, SweepRow};

fn star(name: &str, pts: Vec<(f64, f64)>) -> Series {
    Series::star(name, pts)
}

fn map(title: &str, lat0: f64, series: Vec<Series>) -> Chart {
    Chart {
        title: title.into(),
        x_label: "longitude, deg E".into(),
        y_label: "latitude, deg N".into(),
        series,
        aspect: Aspect::LatLon { lat0_deg: lat0 },
        ..Chart::default()
    }
}

/// Figs. 1–2: landing sites per case on a local map to scale.
///
/// # Errors
/// A figure that cannot be drawn or written.
pub fn sweep(
    dir: &Path,
    r: &SweepResult,
    speeds_days: f64,
    times_cm_s: f64,
) -> Result<(), PlotError> {
    let nominal = star(
        "central landing site",
        vec![(r.nominal.lon_deg, r.nominal.lat_deg)],
    );
    let markers = [
        Marker::Circle,
        Marker::Triangle,
        Marker::Square,
        Marker::Cross,
    ];
    let figure =
        |title: &str, filter: &dyn Fn(&SweepRow) -> bool, label: &dyn Fn(&SweepRow) -> String| {
            // The central site first, so the probes' sites are drawn over it.
            let mut series = vec![nominal.clone()];
            for (k, row) in r.rows.iter().filter(|r| filter(r)).enumerate() {
                series.push(Series {
                    name: label(row),
                    points: row.sites.iter().map(|s| (s.lon_deg, s.lat_deg)).collect(),
                    style: SeriesStyle::Markers {
                        color: Rgb::palette(k),
                        size: 5,
                        marker: markers[k % markers.len()],
                        filled: true,
                    },
                });
            }
            map(title, r.nominal.lat_deg, series)
        };
    let probes = SWEEP_PROBES.map(|(n, _)| n).join(", ");
    let f1 = figure(
        &format!("Fig. 1: landing sites for varying Vj, separation E-{speeds_days} d ({probes})"),
        &|row| row.case.separation_days == speeds_days,
        &|row| format!("{} cm/s", row.case.vj_cm_s),
    );
    render(&f1, dir, "fig1_sites_vs_speed")?;
    let f2 = figure(
        &format!("Fig. 2: landing sites for varying separation time, Vj = {times_cm_s} cm/s"),
        &|row| row.case.vj_cm_s == times_cm_s,
        &|row| format!("E-{} d", row.case.separation_days),
    );
    render(&f2, dir, "fig2_sites_vs_time")?;
    Ok(())
}

/// The two Fig. 3a series of a carrier: name suffix, offset (Δlon, Δlat) of a case, marker
/// size, shape and fill.
type OffsetMarkers = (&'static str, fn(&DemoCase) -> [f64; 2], u32, Marker, bool);

/// Fig. 3a: open circles at the targets, crosses at the achieved offsets.
const FIG3A_MARKERS: [OffsetMarkers; 2] = [
    ("target", |c| c.target_offset_deg, 6, Marker::Circle, false),
    (
        "achieved",
        |c| c.achieved_offset_deg,
        5,
        Marker::Cross,
        true,
    ),
];

/// Figs. 3, 4 and 6 (`limits`: the Fig. 4 first misses, per direction).
///
/// # Errors
/// A figure that cannot be drawn or written.
pub fn design(
    dir: &Path,
    r: &DesignReport,
    limits: &[LinearityLimits],
    common_speed: f64,
) -> Result<(), PlotError> {
    // Fig. 3a: targets and achieved offsets, both carriers.
    let mut headings: Vec<f64> = r.demo.cases.iter().map(|c| c.heading_deg).collect();
    headings.dedup();
    let mut s3a = Vec::new();
    let mut s3b = Vec::new();
    for (k, h) in headings.iter().enumerate() {
        let cases: Vec<_> = r
            .demo
            .cases
            .iter()
            .filter(|c| c.heading_deg == *h)
            .collect();
        let who = if *h == 90.0 {
            "due-East carrier".to_string()
        } else if *h == 0.0 {
            "due-North carrier".to_string()
        } else {
            format!("heading {h} deg")
        };
        for (j, &(what, offset, size, marker, filled)) in FIG3A_MARKERS.iter().enumerate() {
            s3a.push(Series {
                name: format!("{who}: {what}"),
                points: cases.iter().map(|c| offset(c).into()).collect(),
                style: SeriesStyle::Markers {
                    color: Rgb::palette(2 * k + j),
                    size,
                    marker,
                    filled,
                },
            });
        }
        s3b.push(Series {
            name: who,
            points: cases
                .iter()
                .map(|c| (c.offset_angle_deg, c.vj_m_s))
                .collect(),
            style: SeriesStyle::LineMarkers {
                color: Rgb::palette(2 * k),
                width: 2,
                size: 4,
                marker: Marker::Circle,
            },
        });
    }
    render(
        &Chart {
            title: format!(
                "Fig. 3a: linearized targeting, 0.5 deg circle, E-1 d (max error {:.2} km)",
                r.demo.max_error_km
            ),
            x_label: "longitude offset, deg".into(),
            y_label: "latitude offset, deg".into(),
            series: s3a,
            aspect: Aspect::Equal,
            ..Chart::default()
        },
        dir,
        "fig3a_targeting_demo",
    )?;
    render(
        &Chart {
            title: "Fig. 3b: required jettison speed vs offset direction".into(),
            x_label: "offset angle from downrange, deg".into(),
            y_label: "|Vj|, m/s".into(),
            series: s3b,
            ..Chart::default()
        },
        dir,
        "fig3b_vj_vs_angle",
    )?;
    // Fig. 4: error and |Vj| vs offset.
    let pts = |dir_name: &str, f: fn(&LinearityPoint) -> f64| -> Vec<(f64, f64)> {
        r.linearity
            .iter()
            .filter(|l| l.direction == dir_name && !l.missed)
            .map(|l| (l.offset_deg, f(l)))
            .collect()
    };
    let mut refs = Vec::new();
    for (k, l) in limits.iter().enumerate() {
        if let Some(m) = l.first_miss_deg {
            refs.push(RefLine::vertical(
                m,
                format!("{} misses from {m} deg", l.direction),
                Rgb::palette(k),
            ));
        }
    }
    render(
        &Chart {
            title: "Fig. 4a: linearized targeting error vs desired offset (E-1 d)".into(),
            x_label: "desired offset, deg".into(),
            y_label: "error to target, km".into(),
            series: vec![
                Series::line(
                    "downrange",
                    pts("downrange", |l| l.error_km),
                    Rgb::palette(0),
                ),
                Series::line(
                    "crossrange",
                    pts("crossrange", |l| l.error_km),
                    Rgb::palette(1),
                ),
            ],
            ref_lines: refs.clone(),
            log_y: true,
            ..Chart::default()
        },
        dir,
        "fig4a_error_vs_offset",
    )?;
    let vj = |d: &str| -> Vec<(f64, f64)> {
        r.linearity
            .iter()
            .filter(|l| l.direction == d)
            .map(|l| (l.offset_deg, l.vj_m_s))
            .collect()
    };
    render(
        &Chart {
            title: "Fig. 4b: required jettison speed vs desired offset (E-1 d)".into(),
            x_label: "desired offset, deg".into(),
            y_label: "|Vj|, m/s".into(),
            series: vec![
                Series::line("downrange", vj("downrange"), Rgb::palette(0)),
                Series::line("crossrange", vj("crossrange"), Rgb::palette(1)),
            ],
            ref_lines: refs,
            ..Chart::default()
        },
        dir,
        "fig4b_vj_vs_offset",
    )?;
    // Fig. 6: |Vj| vs jettison time per pair, the common speed and the solved times.
    let mut s6: Vec<Series> = r
        .network
        .pairs
        .iter()
        .enumerate()
        .map(|(k, p)| {
            Series::line(
                format!("pair {}", p.name),
                p.curve
                    .iter()
                    .map(|c| (c.jettison_days, c.vj_m_s))
                    .collect(),
                Rgb::palette(k),
            )
        })
        .collect();
    s6.push(star(
        "solved jettison times",
        r.network
            .pairs
            .iter()
            .map(|p| (p.jettison_days, p.vj_m_s))
            .collect(),
    ));
    render(
        &Chart {
            title: "Fig. 6: required |Vj| vs separation time".into(),
            x_label: "separation time before entry, days".into(),
            y_label: "|Vj|, m/s".into(),
            series: s6,
            ref_lines: vec![RefLine::horizontal(
                common_speed,
                format!("common speed {common_speed} m/s"),
                Rgb::GREY,
            )],
            log_y: true,
            ..Chart::default()
        },
        dir,
        "fig6_vj_vs_time",
    )?;
    Ok(())
}

/// Fig. 8 and the histograms of ε_c and ε_s.
///
/// # Errors
/// A figure that cannot be drawn or written.
pub fn mc(
    dir: &Path,
    probes: &[String],
    nominal: &[NominalSite],
    records: &[TrialRecord],
) -> Result<(), PlotError> {
    let ok: Vec<_> = records
        .iter()
        .filter(|r| r.status == TrialStatus::Ok)
        .collect();
    let mut series: Vec<Series> = probes
        .iter()
        .enumerate()
        .map(|(k, p)| Series {
            name: format!("probe {p}"),
            points: ok
                .iter()
                .map(|r| (r.sites_deg[k][1], r.sites_deg[k][0]))
                .collect(),
            style: SeriesStyle::Markers {
                color: Rgb::palette(k),
                size: 1,
                marker: Marker::Circle,
                filled: true,
            },
        })
        .collect();
    series.push(Series {
        name: "trial centers".into(),
        points: ok
            .iter()
            .map(|r| {
                let n = r.sites_deg.len() as f64;
                (
                    r.sites_deg.iter().map(|s| s[1]).sum::<f64>() / n,
                    r.sites_deg.iter().map(|s| s[0]).sum::<f64>() / n,
                )
            })
            .collect(),
        style: SeriesStyle::Markers {
            color: Rgb::BLACK,
            size: 1,
            marker: Marker::Cross,
            filled: true,
        },
    });
    if let Some(w) = ok
        .iter()
        .max_by(|a, b| a.shape_error_km.total_cmp(&b.shape_error_km))
    {
        series.push(Series {
            name: format!("worst shape (trial {})", w.trial),
            points: w.sites_deg.iter().map(|s| (s[1], s[0])).collect(),
            style: SeriesStyle::Markers {
                color: Rgb(120, 0, 160),
                size: 7,
                marker: Marker::Square,
                filled: false,
            },
        });
    }
    series.push(star(
        "nominal network",
        nominal.iter().map(|s| (s.lon_deg, s.lat_deg)).collect(),
    ));
    let lat0 = nominal.iter().map(|s| s.lat_deg).sum::<f64>() / nominal.len().max(1) as f64;
    render(
        &map(
            &format!(
                "Fig. 8: nominal and Monte Carlo landing sites ({} trials)",
                ok.len()
            ),
            lat0,
            series,
        ),
        dir,
        "fig8_landing_sites",
    )?;
    for (stem, label, f) in [
        (
            "hist_center_error",
            "center error, km",
            (|r: &TrialRecord| r.center_error_km) as fn(&TrialRecord) -> f64,
        ),
        ("hist_shape_error", "shape error, km", |r: &TrialRecord| {
            r.shape_error_km
        }),
    ] {
        let values: Vec<f64> = ok.iter().map(|r| f(r)).collect();
        let refs = match marsnet_stats::Summary::from_values(&values) {
            Ok(s) => vec![
                RefLine::vertical(s.mean, format!("mean {:.2}", s.mean), Rgb::GREY),
                RefLine::vertical(s.p99, format!("p99 {:.2}", s.p99), Rgb(200, 20, 20)),
            ],
            Err(_) => Vec::new(),
        };
        render_histogram(
            &HistogramChart {
                title: format!("{label} over {} trials", values.len()),
                x_label: label.into(),
                values,
                bins: 50,
                color: Rgb::palette(0),
                ref_lines: refs,
                ..HistogramChart::default()
            },
            dir,
            stem,
        )?;
    }
    Ok(())
}
