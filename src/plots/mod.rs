//! Figures of each run, drawn with `marsnet_output::plot` into `plots/` of the output
//! directory (SVG and PNG): [`target`] (Albert & Schaub), [`tcm`] (Raofi), [`link`] and
//! [`link_mc`] (Wallace et al.).

pub mod link;
pub mod link_mc;
pub mod target;
pub mod tcm;

use std::path::Path;

use marsnet_output::plot::{
    self, Chart, HistogramChart, Marker, PlotError, Rgb, Series, SeriesStyle,
};

/// Draw a chart; a chart with nothing to draw (e.g. a study switched off in the scenario) is
/// skipped rather than failing the run.
pub fn render(chart: &Chart, dir: &Path, stem: &str) -> Result<(), PlotError> {
    match plot::render(chart, dir, stem) {
        Ok(_) | Err(PlotError::NoData { .. }) => Ok(()),
        Err(e) => Err(e),
    }
}

/// Draw a histogram; one with nothing to draw is skipped like an empty chart.
pub fn render_histogram(h: &HistogramChart, dir: &Path, stem: &str) -> Result<(), PlotError> {
    match plot::render_histogram(h, dir, stem) {
        Ok(_) | Err(PlotError::NoData { .. }) => Ok(()),
        Err(e) => Err(e),
    }
}

const STAR: Rgb = Rgb(240, 190, 0);

/// Yellow star markers, e.g. for targets and aimpoints.
pub fn star(name: &str, pts: Vec<(f64, f64)>) -> Series {
    Series {
        name: name.into(),
        points: pts,
        style: SeriesStyle::Markers {
            color: STAR,
            size: 9,
            marker: Marker::Star,
            filled: true,
        },
    }
}
