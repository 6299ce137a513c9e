//! Demonstration figures for eyeballing the plot module: a local map with three marker
//! series, a line chart with a reference line and a band, a histogram, a log axis over many
//! decades and a 30 000-marker cloud, as SVG and PNG.
//!
//! `cargo run --release -p marsnet-output --example plot_demo` writes them to
//! `$PLOT_DEMO_DIR` (default `/tmp/plot-demo`) and prints the files written.

use std::path::Path;
use std::time::Instant;

mod common;

use common::{Rng, line_chart};
use marsnet_output::plot::{
    Aspect, Chart, HistogramChart, Marker, PALETTE, PlotError, RefLine, Rgb, Series, SeriesStyle,
    render, render_histogram,
};

fn main() -> Result<(), PlotError> {
    let dir = std::env::var("PLOT_DEMO_DIR").unwrap_or_else(|_| "/tmp/plot-demo".into());
    let dir = Path::new(&dir);
    let mut rng = Rng(42);
    let lat0: f64 = -4.6;
    let mut scatter = |n: usize, lon: f64, lat: f64, s: f64| -> Vec<(f64, f64)> {
        (0..n)
            .map(|_| {
                (
                    lon + s * rng.normal() / lat0.to_radians().cos(),
                    lat + s * rng.normal(),
                )
            })
            .collect()
    };
    let a = scatter(300, 137.4, -4.6, 0.25);
    let b = scatter(200, 137.9, -4.4, 0.15);
    let sites = scatter(6, 137.6, -4.5, 0.3);
    let map = Chart {
        title: "Probe landing points (local map to scale)".into(),
        x_label: "longitude [deg E]".into(),
        y_label: "latitude [deg N]".into(),
        series: vec![
            Series {
                name: "nominal".into(),
                points: a,
                style: SeriesStyle::Markers {
                    color: PALETTE[0],
                    size: 3,
                    marker: Marker::Circle,
                    filled: true,
                },
            },
            Series {
                name: "dispersed".into(),
                points: b,
                style: SeriesStyle::Markers {
                    color: PALETTE[1],
                    size: 3,
                    marker: Marker::Triangle,
                    filled: true,
                },
            },
            Series {
                name: "targets".into(),
                points: sites,
                style: SeriesStyle::Markers {
                    color: PALETTE[3],
                    size: 7,
                    marker: Marker::Star,
                    filled: true,
                },
            },
        ],
        aspect: Aspect::LatLon { lat0_deg: lat0 },
        ..Chart::default()
    };
    let t0 = Instant::now();
    eprintln!("{:?}", render(&map, dir, "map")?);
    eprintln!("{:?}", render(&line_chart(), dir, "lines")?);
    let mut rng = Rng(5);
    let h = HistogramChart {
        title: "Arrival-time error over 5000 trials".into(),
        x_label: "arrival-time error [s]".into(),
        values: (0..5000)
            .map(|_| 3.0 * rng.normal() + 0.5 * rng.uniform())
            .collect(),
        bins: 0,
        ref_lines: vec![
            RefLine::vertical(6.0, "limit +6 s", PALETTE[3]),
            RefLine::vertical(-6.0, "limit -6 s", PALETTE[3]),
        ],
        ..HistogramChart::default()
    };
    eprintln!("{:?}", render_histogram(&h, dir, "hist")?);
    eprintln!("3 demos in {:.3} s", t0.elapsed().as_secs_f64());
    // Extra checks: a log axis over many decades and a dense cloud.
    let log = Chart {
        title: "Covariance decay".into(),
        x_label: "time since TCM [h]".into(),
        y_label: "position σ [m]".into(),
        series: vec![
            Series::line(
                "along-track",
                (0..200)
                    .map(|i| {
                        (
                            f64::from(i) * 0.5,
                            3e4 * (-f64::from(i) / 12.0).exp() + 0.02,
                        )
                    })
                    .collect(),
                PALETTE[0],
            ),
            Series::line(
                "cross-track",
                (0..200)
                    .map(|i| (f64::from(i) * 0.5, 2e3 * (-f64::from(i) / 20.0).exp() + 0.5))
                    .collect(),
                PALETTE[2],
            ),
        ],
        ref_lines: vec![RefLine::horizontal(1.0, "requirement 1 m", Rgb::GREY)],
        log_y: true,
        ..Chart::default()
    };
    eprintln!("{:?}", render(&log, dir, "log")?);
    let mut rng = Rng(9);
    let cloud = Chart {
        title: "30 000 markers".into(),
        x_label: "x [km]".into(),
        y_label: "y [km]".into(),
        series: vec![Series::markers(
            "trials",
            (0..30_000)
                .map(|_| (1.0e5 + 3.0e3 * rng.normal(), 2.0e3 * rng.normal()))
                .collect(),
            PALETTE[0],
            Marker::Circle,
        )],
        aspect: Aspect::Equal,
        ..Chart::default()
    };
    eprintln!("{:?}", render(&cloud, dir, "cloud")?);
    Ok(())
}
