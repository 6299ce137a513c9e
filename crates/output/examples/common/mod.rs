//! Figure data shared by the examples and the plot module's tests: deterministic random
//! numbers, a two-series line chart with a reference line and a band, and a cone on a grid.
//! The tests include this file (`#[path]` in `src/plot/mod.rs`); each example uses part of it.
#![allow(dead_code)]

use marsnet_output::plot::{
    Aspect, Band, Chart, ColorScale, Contours, GridCells, GridChart, Marker, PALETTE, RefLine, Rgb,
    Series, SeriesStyle,
};

/// Deterministic pseudo-random numbers (xorshift) for test data.
pub struct Rng(pub u64);

impl Rng {
    pub fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    pub fn normal(&mut self) -> f64 {
        let u = self.uniform().max(1e-300);
        let v = self.uniform();
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}

/// Two probe speeds over time, a reference line and an entry band.
pub fn line_chart() -> Chart {
    let a: Vec<(f64, f64)> = (0..200)
        .map(|i| {
            let t = f64::from(i) * 0.5;
            (t, 1.0 + (t / 15.0).sin() * 0.8)
        })
        .collect();
    let b: Vec<(f64, f64)> = (0..=20)
        .map(|i| {
            let t = f64::from(i) * 5.0;
            (t, 0.6 * (-t / 40.0).exp())
        })
        .collect();
    Chart {
        title: "Probe speeds".into(),
        x_label: "time [s]".into(),
        y_label: "speed [m/s]".into(),
        series: vec![
            Series::line("probe A", a, PALETTE[0]),
            Series {
                name: "probe B".into(),
                points: b,
                style: SeriesStyle::LineMarkers {
                    color: PALETTE[1],
                    width: 2,
                    size: 3,
                    marker: Marker::Square,
                },
            },
        ],
        ref_lines: vec![RefLine::horizontal(0.1, "common speed 0.1 m/s", Rgb::GREY)],
        bands: vec![Band::vertical(40.0, 55.0, "entry", PALETTE[3])],
        ..Chart::default()
    }
}

/// r = √(x² + y²) on a 41 × 41 grid (beyond 12 km missing), contours every 3 km.
pub fn cone() -> GridChart {
    let axis: Vec<f64> = (0..41).map(|k| -10.0 + 0.5 * f64::from(k)).collect();
    let values: Vec<Option<f64>> = axis
        .iter()
        .flat_map(|&y| axis.iter().map(move |&x| x.hypot(y)))
        .map(|r| (r < 12.0).then_some(r))
        .collect();
    GridChart {
        title: "Cone".into(),
        x_label: "x [km]".into(),
        y_label: "y [km]".into(),
        x: axis.clone(),
        y: axis,
        cells: GridCells::Values {
            values: values.clone(),
            scale: ColorScale {
                missing_label: "no value".into(),
                ..ColorScale::viridis(0.0, 12.0, "r [km]")
            },
        },
        contours: vec![Contours::new(
            "r every 3 km",
            values,
            vec![3.0, 6.0, 9.0],
            Rgb::BLACK,
            " km",
        )],
        series: vec![Series::markers(
            "centre",
            vec![(0.0, 0.0)],
            PALETTE[3],
            Marker::Star,
        )],
        ref_lines: vec![RefLine::horizontal(5.0, "y = 5 km", Rgb::GREY)],
        aspect: Aspect::Equal,
        ..GridChart::default()
    }
}
