//! Plot rendering hot path: a scatter of 30 000 markers (a Monte Carlo's landing sites or
//! B-plane points) to SVG and PNG. Target: well under 1 s on 2 cores.

#[path = "../examples/common/mod.rs"]
mod fixtures;

use criterion::{Criterion, criterion_group, criterion_main};
use fixtures::Rng;
use marsnet_output::plot::{Aspect, Chart, Marker, PALETTE, Series, render};
use std::hint::black_box;

fn benches(c: &mut Criterion) {
    let mut rng = Rng(11);
    let pts: Vec<(f64, f64)> = (0..30_000).map(|_| (rng.normal(), rng.normal())).collect();
    let chart = Chart {
        title: "many".into(),
        series: vec![Series::markers("cloud", pts, PALETTE[0], Marker::Circle)],
        aspect: Aspect::Equal,
        ..Chart::default()
    };
    let dir = tempfile::tempdir().expect("tempdir");
    c.bench_function("plot_30000_markers_svg_and_png", |b| {
        b.iter(|| render(black_box(&chart), dir.path(), "many").expect("render"))
    });
}

criterion_group! {
    name = plot;
    config = Criterion::default().sample_size(10);
    targets = benches
}
criterion_main!(plot);
