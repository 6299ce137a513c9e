#![allow(clippy::unwrap_used)]

use plotters::prelude::*;

use super::draw::{draw_figure, prepare_chart};
use super::fixtures::{Rng, line_chart};
use super::scale::{format_linear, linear_ticks, log_ticks, nice_step};
use super::*;

fn check_outputs(files: &[std::path::PathBuf], title: &str) {
    assert_eq!(files.len(), 2);
    assert_eq!(files[0].extension().unwrap(), "svg");
    assert_eq!(files[1].extension().unwrap(), "png");
    let svg = std::fs::read_to_string(&files[0]).unwrap();
    assert!(
        svg.trim_start().starts_with("<svg"),
        "{}",
        &svg[..80.min(svg.len())]
    );
    assert!(svg.contains(title), "SVG lacks the title {title:?}");
    assert!(svg.contains(FONT_FAMILY));
    let png = std::fs::read(&files[1]).unwrap();
    assert!(png.len() > 1000);
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
}

/// Asserts that `svg` contains each of `texts`.
pub(super) fn assert_svg_mentions(svg: &str, texts: &[&str]) {
    for text in texts {
        assert!(svg.contains(text), "SVG lacks {text:?}");
    }
}

#[test]
fn line_chart_with_ref_line_and_band() {
    let dir = tempfile::tempdir().unwrap();
    let files = render(&line_chart(), dir.path(), "speeds").unwrap();
    check_outputs(&files, "Probe speeds");
    let svg = std::fs::read_to_string(&files[0]).unwrap();
    assert_svg_mentions(
        &svg,
        &[
            "probe A",
            "probe B",
            "common speed 0.1 m/s",
            "entry",
            "time [s]",
        ],
    );
    let fig = prepare_chart(&line_chart()).unwrap();
    assert!(fig.legend.is_some());
    assert_eq!(fig.labels.len(), 2);
    // The ref line at 0.1 and the band are inside the ranges.
    assert!(fig.y.lo < 0.1 && fig.x.lo <= 40.0 && fig.x.hi >= 55.0);
}

fn lat_lon_chart(lat0: f64) -> Chart {
    let mut rng = Rng(7);
    let pts: Vec<(f64, f64)> = (0..500)
        .map(|_| {
            (
                137.0 + 3.0 * rng.uniform(),
                lat0 - 1.0 + 2.0 * rng.uniform(),
            )
        })
        .collect();
    Chart {
        title: "Landing sites".into(),
        x_label: "longitude [deg E]".into(),
        y_label: "latitude [deg N]".into(),
        series: vec![Series::markers("sites", pts, PALETTE[0], Marker::Circle)],
        aspect: Aspect::LatLon { lat0_deg: lat0 },
        ..Chart::default()
    }
}

#[test]
fn lat_lon_ranges_have_cos_lat0_aspect() {
    for lat0 in [0.0, -4.5, 60.0] {
        let chart = lat_lon_chart(lat0);
        for (w, h) in [(600u32, 400u32), (400, 600), (750, 520)] {
            let r = axis_ranges(&chart, w, h).unwrap();
            let k = lat0.to_radians().cos();
            let px_per_lon = f64::from(w) / (r.x.1 - r.x.0);
            let px_per_lat = f64::from(h) / (r.y.1 - r.y.0);
            assert!(
                (px_per_lon / px_per_lat - k).abs() < 1e-9,
                "lat0 {lat0}: {px_per_lon} vs {px_per_lat}"
            );
            // Only widened, never cropped: the data stay inside.
            for &(x, y) in &chart.series[0].points {
                assert!(x > r.x.0 && x < r.x.1 && y > r.y.0 && y < r.y.1);
            }
        }
    }
    // The area the renderer really draws into is the one `plot_area_px` reports.
    let chart = lat_lon_chart(60.0);
    let fig = prepare_chart(&chart).unwrap();
    let mut svg = String::new();
    let drawn = {
        let root = SVGBackend::with_string(&mut svg, (900, 650)).into_drawing_area();
        draw_figure(&root, &fig).unwrap()
    };
    assert_eq!(drawn, plot_area_px(&chart).unwrap());
    let r = axis_ranges(&chart, drawn.0, drawn.1).unwrap();
    assert_eq!((fig.x.lo, fig.x.hi), r.x);
    assert_eq!((fig.y.lo, fig.y.hi), r.y);

    let dir = tempfile::tempdir().unwrap();
    let files = render(&chart, dir.path(), "map").unwrap();
    check_outputs(&files, "Landing sites");
}

#[test]
fn equal_aspect_pads_the_shorter_axis() {
    let chart = Chart {
        series: vec![Series::line("", vec![(0.0, 0.0), (10.0, 1.0)], PALETTE[0])],
        aspect: Aspect::Equal,
        ..Chart::default()
    };
    let r = axis_ranges(&chart, 500, 500).unwrap();
    assert!(((r.x.1 - r.x.0) - (r.y.1 - r.y.0)).abs() < 1e-9);
    assert!((r.x.0 + 0.5).abs() < 1e-9 && (r.x.1 - 10.5).abs() < 1e-9);
    assert!((0.5 * (r.y.0 + r.y.1) - 0.5).abs() < 1e-9);
}

#[test]
fn histogram_renders() {
    let mut rng = Rng(3);
    let h = HistogramChart {
        title: "Miss distance".into(),
        x_label: "miss [km]".into(),
        values: (0..2000).map(|_| 10.0 + 2.0 * rng.normal()).collect(),
        bins: 40,
        ref_lines: vec![RefLine::vertical(14.0, "requirement 14 km", PALETTE[3])],
        ..HistogramChart::default()
    };
    let dir = tempfile::tempdir().unwrap();
    let files = render_histogram(&h, dir.path(), "hist").unwrap();
    check_outputs(&files, "Miss distance");
    let svg = std::fs::read_to_string(&files[0]).unwrap();
    assert!(svg.contains("trials") && svg.contains("requirement 14 km"));
}

#[test]
fn degenerate_inputs() {
    let dir = tempfile::tempdir().unwrap();
    // A single point: both ranges widened about it.
    let one = Chart {
        title: "one point".into(),
        series: vec![Series::markers(
            "p",
            vec![(5.0, 0.0)],
            PALETTE[2],
            Marker::Star,
        )],
        ..Chart::default()
    };
    let r = axis_ranges(&one, 700, 500).unwrap();
    assert!(r.x.0 < 5.0 && r.x.1 > 5.0 && r.y.0 < 0.0 && r.y.1 > 0.0);
    assert!((r.y.0 + 1.0).abs() < 1e-12 && (r.x.1 - 5.25).abs() < 1e-12);
    check_outputs(&render(&one, dir.path(), "one").unwrap(), "one point");

    // All-equal y values and non-finite points mixed in.
    let flat = Chart {
        title: "flat".into(),
        series: vec![Series::line(
            "",
            vec![
                (0.0, 3.0),
                (f64::NAN, 3.0),
                (1.0, 3.0),
                (2.0, f64::INFINITY),
                (3.0, 3.0),
            ],
            PALETTE[0],
        )],
        ..Chart::default()
    };
    let r = axis_ranges(&flat, 700, 500).unwrap();
    assert!(r.y.0 < 3.0 && r.y.1 > 3.0);
    check_outputs(&render(&flat, dir.path(), "flat").unwrap(), "flat");

    // Nothing drawable.
    let empty = Chart::default();
    assert!(matches!(
        render(&empty, dir.path(), "empty"),
        Err(PlotError::NoData { .. })
    ));
    let nan = Chart {
        series: vec![Series::line("x", vec![(f64::NAN, 1.0)], PALETTE[0])],
        ..Chart::default()
    };
    assert!(matches!(
        render(&nan, dir.path(), "nan"),
        Err(PlotError::NoData { .. })
    ));
    let neg_log = Chart {
        series: vec![Series::line("x", vec![(0.0, -1.0), (1.0, 0.0)], PALETTE[0])],
        log_y: true,
        ..Chart::default()
    };
    assert!(matches!(
        render(&neg_log, dir.path(), "neglog"),
        Err(PlotError::NoData { .. })
    ));
    assert!(matches!(
        render_histogram(&HistogramChart::default(), dir.path(), "h0"),
        Err(PlotError::NoData { .. })
    ));
    assert!(matches!(
        render(
            &Chart {
                width_px: 0,
                ..one.clone()
            },
            dir.path(),
            "zero"
        ),
        Err(PlotError::InvalidSize { .. })
    ));
    // All-equal histogram values.
    let same = HistogramChart {
        title: "same".into(),
        values: vec![2.5; 100],
        ..HistogramChart::default()
    };
    check_outputs(
        &render_histogram(&same, dir.path(), "same").unwrap(),
        "same",
    );
    // Explicit but reversed / zero-width ranges.
    let fixed = Chart {
        x_range: Some((10.0, 0.0)),
        y_range: Some((1.0, 1.0)),
        ..one.clone()
    };
    let r = axis_ranges(&fixed, 700, 500).unwrap();
    assert_eq!(r.x, (0.0, 10.0));
    assert!(r.y.0 < 1.0 && r.y.1 > 1.0);
}

#[test]
fn io_error_names_the_path() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("not-a-dir");
    std::fs::write(&file, "x").unwrap();
    let err = render(&line_chart(), &file, "x").unwrap_err();
    assert!(matches!(err, PlotError::Io { .. }));
    assert!(err.to_string().contains("not-a-dir"), "{err}");
}

#[test]
fn lines_are_clipped_to_explicit_ranges() {
    let chart = Chart {
        series: vec![Series::line(
            "",
            vec![(-10.0, -10.0), (0.5, 0.5), (10.0, 10.0), (20.0, 0.5)],
            PALETTE[0],
        )],
        x_range: Some((0.0, 1.0)),
        y_range: Some((0.0, 1.0)),
        ..Chart::default()
    };
    let fig = prepare_chart(&chart).unwrap();
    let lines = &fig.series[0].lines;
    assert_eq!(lines.len(), 1);
    assert_eq!(lines[0], vec![(0.0, 0.0), (0.5, 0.5), (1.0, 1.0)]);
}

#[test]
fn legend_avoids_the_data() {
    // Data crowd the upper right; the legend goes to another corner.
    let pts: Vec<(f64, f64)> = (0..400)
        .map(|i| {
            let t = f64::from(i) / 400.0;
            (0.6 + 0.4 * t, 0.6 + 0.4 * ((t * 37.0).sin() * 0.5 + 0.5))
        })
        .chain([(0.0, 0.0)])
        .collect();
    let chart = Chart {
        series: vec![Series::markers("crowd", pts, PALETTE[0], Marker::Circle)],
        ..Chart::default()
    };
    let fig = prepare_chart(&chart).unwrap();
    let lg = fig.legend.unwrap();
    let (pw, _) = plot_area_px(&chart).unwrap();
    assert!(lg.x < pw as i32 / 2, "legend at x {}", lg.x);
    // Unnamed series → no legend.
    let fig = prepare_chart(&lat_lon_chart(0.0)).unwrap();
    assert!(fig.legend.is_some());
    let mut c = lat_lon_chart(0.0);
    c.series[0].name.clear();
    assert!(prepare_chart(&c).unwrap().legend.is_none());
}

#[test]
fn ticks_are_nice() {
    assert_eq!(nice_step(10.0, 5), 2.0);
    assert_eq!(nice_step(0.7, 7), 0.1);
    assert_eq!(nice_step(3.0, 1), 5.0);
    let t = linear_ticks(-0.27, 0.33, 6, 0.0);
    assert_eq!(t.labels, ["−0.2", "−0.1", "0", "0.1", "0.2", "0.3"]);
    assert_eq!(format_linear(&[0.0, 2e6, 4e6], 2e6), ["0", "2e6", "4e6"]);
    assert_eq!(format_linear(&[1.0e-5, 1.5e-5], 5e-6), ["1.0e−5", "1.5e−5"]);
    let t = log_ticks(-6.2, 1.3, 8);
    assert!(t.labels.contains(&"10⁻⁶".to_string()) || t.labels.contains(&"10⁻⁵".to_string()));
    assert!(t.labels.contains(&"1".to_string()));
    let t = log_ticks(0.0, 0.9, 5);
    assert_eq!(t.labels, ["1", "2", "5"]);
    // Integer steps for counts.
    let t = linear_ticks(0.0, 3.3, 10, 1.0);
    assert_eq!(t.labels, ["0", "1", "2", "3"]);
}

#[test]
fn log_chart_renders() {
    let chart = Chart {
        title: "Decay".into(),
        y_label: "error [m]".into(),
        series: vec![Series::line(
            "err",
            (0..100)
                .map(|i| (f64::from(i), 1e3 * (-f64::from(i) / 8.0).exp()))
                .collect(),
            PALETTE[4],
        )],
        log_y: true,
        ..Chart::default()
    };
    let r = axis_ranges(&chart, 700, 500).unwrap();
    assert!(r.y.0 > 0.0 && r.y.0 < 1e3 * (-99.0f64 / 8.0).exp() && r.y.1 > 1e3);
    let dir = tempfile::tempdir().unwrap();
    check_outputs(&render(&chart, dir.path(), "log").unwrap(), "Decay");
}

/// 30 000 markers render (their time is the `plot_30000_markers` benchmark's).
#[test]
fn thirty_thousand_markers_render() {
    let dir = tempfile::tempdir().unwrap();
    check_outputs(
        &render(&many_markers(), dir.path(), "many").unwrap(),
        "many",
    );
}

/// A scatter of 30 000 markers (`benches/plot.rs` draws the same kind).
fn many_markers() -> Chart {
    let mut rng = Rng(11);
    let pts: Vec<(f64, f64)> = (0..30_000).map(|_| (rng.normal(), rng.normal())).collect();
    Chart {
        title: "many".into(),
        series: vec![Series::markers("cloud", pts, PALETTE[0], Marker::Circle)],
        aspect: Aspect::Equal,
        ..Chart::default()
    }
}

/// Wide lines are split at near-reversals (plotters strokes a wide path as one polygon whose
/// inner corner at a reversal spikes far off the line).
#[test]
fn wide_lines_split_at_sharp_turns() {
    use super::paint::split_sharp_turns;
    // The pixel path of a margin series that dropped 30 dB in one step (seen in a PNG).
    let p = vec![(419, 138), (420, 138), (420, 137), (421, 378), (422, 378)];
    let pieces = split_sharp_turns(p);
    assert_eq!(
        pieces,
        vec![
            vec![(419, 138), (420, 138), (420, 137)],
            vec![(420, 137), (421, 378), (422, 378)],
        ]
    );
    // Gentle turns and duplicates: one piece, duplicates dropped.
    let q = split_sharp_turns(vec![(0, 0), (10, 0), (10, 0), (20, 5), (30, 20)]);
    assert_eq!(q, vec![vec![(0, 0), (10, 0), (20, 5), (30, 20)]]);

    // No ink of a noisy wide line outside the plot area of the bitmap.
    let mut rng = Rng(17);
    let pts: Vec<(f64, f64)> = (0..3000)
        .map(|i| {
            (
                f64::from(i),
                if rng.uniform() < 0.02 {
                    -30.0
                } else {
                    rng.normal()
                },
            )
        })
        .collect();
    let chart = Chart {
        series: vec![Series::line("", pts, Rgb(255, 0, 255))],
        ..Chart::default()
    };
    let fig = prepare_chart(&chart).unwrap();
    let (w, h) = (fig.layout.width, fig.layout.height);
    let mut buf = vec![0u8; (w * h * 3) as usize];
    let (pw, ph) = {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        draw_figure(&root, &fig).unwrap()
    };
    let l = &fig.layout;
    let (x0, y0) = (l.left + l.y_area, l.title_h + l.top);
    let mut outside = 0;
    for y in 0..h {
        for x in 0..w {
            let k = ((y * w + x) * 3) as usize;
            let magenta = buf[k] > 200 && buf[k + 1] < 60 && buf[k + 2] > 200;
            let inside = x + 2 >= x0 && x <= x0 + pw + 2 && y + 2 >= y0 && y <= y0 + ph + 2;
            if magenta && !inside {
                outside += 1;
            }
        }
    }
    assert_eq!(outside, 0, "{outside} line pixels outside the plot");
}
