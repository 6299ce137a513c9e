//! Publication-style figures: line / scatter charts and histograms, written as SVG and PNG.
//!
//! The charts are generic (they know nothing about Mars). A [`Chart`] holds [`Series`] of
//! `(x, y)` points with a [`SeriesStyle`], optional dashed [`RefLine`]s and translucent
//! [`Band`]s; [`render`] writes `dir/stem.svg` and `dir/stem.png`, both drawn by the same
//! function (generic over the plotters backend), so they match. [`render_histogram`] does the same
//! for a [`HistogramChart`].
//!
//! * Text uses the bundled DejaVu Sans ([`FONT_FAMILY`], `configs/fonts/`), compiled in, so no
//!   system fonts are needed at run time.
//! * Axis ranges come from the data, reference lines and bands with 5 % padding, unless given
//!   explicitly; a degenerate (zero-width) range is widened; non-finite points are skipped (and
//!   non-positive y on a log axis). [`axis_ranges`] is the pure range computation.
//! * [`Aspect::Equal`] and [`Aspect::LatLon`] widen the shorter axis range so the figure is to
//!   scale; the data are never distorted.
//! * A legend (semi-opaque, in the plot corner covering the fewest data points, upper right
//!   preferred) lists the series with a non-empty name.
//! * [`GridChart`] / [`render_grid`]: heat maps — cells coloured by class or through a
//!   [`ColorScale`], [`Contours`] traced by marching squares ([`contour_lines`]), overlays, and
//!   a key (colour bar, swatches, named lines) beside the plot.
//!
//! ```no_run
//! use marsnet_output::plot::{render, Chart, RefLine, Rgb, Series, PALETTE};
//! let chart = Chart {
//!     title: "Probe speed".into(),
//!     x_label: "time [s]".into(),
//!     y_label: "speed [m/s]".into(),
//!     series: vec![Series::line("probe 1", vec![(0.0, 1.0), (1.0, 0.5)], PALETTE[0])],
//!     ref_lines: vec![RefLine::horizontal(0.1, "common speed 0.1 m/s", Rgb(90, 90, 90))],
//!     ..Chart::default()
//! };
//! let files = render(&chart, std::path::Path::new("out"), "speed")?;
//! # Ok::<(), marsnet_output::plot::PlotError>(())
//! ```

use std::path::{Path, PathBuf};

mod color_scale;
mod contour;
mod draw;
#[cfg(test)]
#[path = "../../examples/common/mod.rs"]
mod fixtures;
mod font;
mod grid;
mod key;
mod paint;
mod scale;
#[cfg(test)]
mod tests;

pub use color_scale::{ColorScale, VIRIDIS};
pub use contour::contour_lines;
pub use draw::plot_area_px;
pub use font::FONT_FAMILY;
pub use grid::{Contours, GridCells, GridChart, render_grid};
pub use scale::{AxisRanges, axis_ranges};

/// An sRGB colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Rgb(pub u8, pub u8, pub u8);

impl Rgb {
    /// Black.
    pub const BLACK: Rgb = Rgb(0, 0, 0);
    /// Mid grey, e.g. for reference lines.
    pub const GREY: Rgb = Rgb(110, 110, 110);

    /// The `i`-th colour of [`PALETTE`], cycling.
    pub fn palette(i: usize) -> Rgb {
        PALETTE[i % PALETTE.len()]
    }
}

/// Eight mutually distinguishable colours (the "tab10" set: blue, orange, green, red, purple,
/// brown, pink, olive).
pub const PALETTE: [Rgb; 8] = [
    Rgb(31, 119, 180),
    Rgb(255, 127, 14),
    Rgb(44, 160, 44),
    Rgb(214, 39, 40),
    Rgb(148, 103, 189),
    Rgb(140, 86, 75),
    Rgb(227, 119, 194),
    Rgb(188, 189, 34),
];

/// Marker shape for point series.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Marker {
    /// Circle of radius `size`.
    Circle,
    /// Diagonal cross ("×") of half-width `size`.
    Cross,
    /// Square of half-side `size`.
    Square,
    /// Upward triangle.
    Triangle,
    /// Five-pointed star, a little larger than the other markers of the same size.
    Star,
}

/// How a series is drawn. Widths and sizes are in pixels (size ≈ marker radius).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SeriesStyle {
    /// Polyline through the points (broken at non-finite points).
    Line {
        /// Line colour.
        color: Rgb,
        /// Stroke width in pixels.
        width: u32,
        /// Dashed instead of solid.
        dashed: bool,
    },
    /// One marker per point.
    Markers {
        /// Marker colour.
        color: Rgb,
        /// Marker size (≈ radius) in pixels.
        size: u32,
        /// Marker shape.
        marker: Marker,
        /// Filled or outlined.
        filled: bool,
    },
    /// Polyline with a filled marker at every point.
    LineMarkers {
        /// Line and marker colour.
        color: Rgb,
        /// Stroke width in pixels.
        width: u32,
        /// Marker size (≈ radius) in pixels.
        size: u32,
        /// Marker shape.
        marker: Marker,
    },
}

/// One data series.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Name shown in the legend (empty = not in the legend).
    pub name: String,
    /// `(x, y)` points in data units; non-finite points are skipped.
    pub points: Vec<(f64, f64)>,
    /// How the series is drawn.
    pub style: SeriesStyle,
}

impl Series {
    /// Yellow star markers, e.g. for targets and aimpoints.
    pub fn star(name: impl Into<String>, points: Vec<(f64, f64)>) -> Series {
        Series {
            name: name.into(),
            points,
            style: SeriesStyle::Markers {
                color: Rgb(240, 190, 0),
                size: 9,
                marker: Marker::Star,
                filled: true,
            },
        }
    }

    /// A solid 2-px line.
    pub fn line(name: impl Into<String>, points: Vec<(f64, f64)>, color: Rgb) -> Series {
        Series {
            name: name.into(),
            points,
            style: SeriesStyle::Line {
                color,
                width: 2,
                dashed: false,
            },
        }
    }

    /// Filled markers of size 3.
    pub fn markers(
        name: impl Into<String>,
        points: Vec<(f64, f64)>,
        color: Rgb,
        marker: Marker,
    ) -> Series {
        Series {
            name: name.into(),
            points,
            style: SeriesStyle::Markers {
                color,
                size: 3,
                marker,
                filled: true,
            },
        }
    }
}

/// How the axis ranges relate to each other.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Aspect {
    /// Each axis fits its own data.
    Auto,
    /// One unit of x spans the same length as one unit of y.
    Equal,
    /// x = longitude \[deg\], y = latitude \[deg\]: one degree of longitude is drawn `cos(lat0)` as
    /// long as one degree of latitude (a local map to scale).
    LatLon {
        /// Reference latitude in degrees (typically the map centre).
        lat0_deg: f64,
    },
}

/// A dashed reference line across the plot with a small label.
#[derive(Debug, Clone, PartialEq)]
pub struct RefLine {
    /// Position: a y value if `horizontal`, else an x value.
    pub value: f64,
    /// Label drawn next to the line (empty = none), e.g. "common speed 0.1 m/s".
    pub label: String,
    /// Line and label colour.
    pub color: Rgb,
    /// Horizontal (constant y) or vertical (constant x).
    pub horizontal: bool,
}

impl RefLine {
    /// A horizontal line at `y`.
    pub fn horizontal(y: f64, label: impl Into<String>, color: Rgb) -> RefLine {
        RefLine {
            value: y,
            label: label.into(),
            color,
            horizontal: true,
        }
    }

    /// A vertical line at `x`.
    pub fn vertical(x: f64, label: impl Into<String>, color: Rgb) -> RefLine {
        RefLine {
            value: x,
            label: label.into(),
            color,
            horizontal: false,
        }
    }
}

/// A translucent span across the plot, e.g. an event-time band.
#[derive(Debug, Clone, PartialEq)]
pub struct Band {
    /// One edge (x if `vertical`, else y).
    pub from: f64,
    /// The other edge.
    pub to: f64,
    /// Label drawn at the top (vertical) or right end (horizontal) of the band (empty = none).
    pub label: String,
    /// Fill colour (drawn translucent).
    pub color: Rgb,
    /// Vertical band (an x interval over the full height) or horizontal (a y interval).
    pub vertical: bool,
}

impl Band {
    /// A vertical band over `from..to` on the x axis.
    pub fn vertical(from: f64, to: f64, label: impl Into<String>, color: Rgb) -> Band {
        Band {
            from,
            to,
            label: label.into(),
            color,
            vertical: true,
        }
    }
}

/// A line / scatter chart.
#[derive(Debug, Clone, PartialEq)]
pub struct Chart {
    /// Title on top (empty = none).
    pub title: String,
    /// x-axis label, with units, e.g. "time \[s\]".
    pub x_label: String,
    /// y-axis label, with units.
    pub y_label: String,
    /// The data series, drawn in order (later on top).
    pub series: Vec<Series>,
    /// Aspect constraint (ignored when `log_y`).
    pub aspect: Aspect,
    /// Fixed x range; `None` = from the data with 5 % padding. An aspect constraint may widen it.
    pub x_range: Option<(f64, f64)>,
    /// Fixed y range; `None` = from the data with 5 % padding. An aspect constraint may widen it.
    pub y_range: Option<(f64, f64)>,
    /// Dashed reference lines.
    pub ref_lines: Vec<RefLine>,
    /// Translucent bands, drawn under the series.
    pub bands: Vec<Band>,
    /// Logarithmic y axis (points with y ≤ 0 are skipped).
    pub log_y: bool,
    /// Categorical x axis: these labels at these x positions replace the numeric ticks
    /// (empty = numeric ticks).
    pub x_tick_labels: Vec<(f64, String)>,
    /// Image width in pixels (the SVG uses the same user units).
    pub width_px: u32,
    /// Image height in pixels.
    pub height_px: u32,
}

impl Default for Chart {
    fn default() -> Self {
        Chart {
            title: String::new(),
            x_label: String::new(),
            y_label: String::new(),
            series: Vec::new(),
            aspect: Aspect::Auto,
            x_range: None,
            y_range: None,
            ref_lines: Vec::new(),
            bands: Vec::new(),
            log_y: false,
            x_tick_labels: Vec::new(),
            width_px: 900,
            height_px: 650,
        }
    }
}

/// A histogram of values; the y axis counts "trials".
#[derive(Debug, Clone, PartialEq)]
pub struct HistogramChart {
    /// Title on top (empty = none).
    pub title: String,
    /// x-axis label, with units.
    pub x_label: String,
    /// The values; non-finite ones are skipped.
    pub values: Vec<f64>,
    /// Number of equal-width bins between the smallest and largest value; 0 = automatic
    /// (√n, clamped to 5..=100).
    pub bins: usize,
    /// Bar colour.
    pub color: Rgb,
    /// Dashed reference lines (vertical ones mark x values, e.g. a requirement).
    pub ref_lines: Vec<RefLine>,
    /// Image width in pixels.
    pub width_px: u32,
    /// Image height in pixels.
    pub height_px: u32,
}

impl Default for HistogramChart {
    fn default() -> Self {
        HistogramChart {
            title: String::new(),
            x_label: String::new(),
            values: Vec::new(),
            bins: 0,
            color: PALETTE[0],
            ref_lines: Vec::new(),
            width_px: 900,
            height_px: 650,
        }
    }
}

/// Smallest accepted image width and height in pixels.
pub const MIN_SIZE_PX: u32 = 100;

/// Why a figure could not be written.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// Nothing at all can be drawn (no series, or no finite point).
    #[error("nothing to plot in \"{title}\": {reason}")]
    NoData {
        /// The chart's title.
        title: String,
        /// What is missing.
        reason: String,
    },
    /// A [`GridChart`] whose axes are not finite and strictly increasing, or whose cell or
    /// contour data do not match its axes.
    #[error("invalid grid in \"{title}\": {reason}")]
    InvalidGrid {
        /// The chart's title.
        title: String,
        /// What is wrong.
        reason: String,
    },
    /// Width or height below [`MIN_SIZE_PX`] or above 20 000.
    #[error("invalid figure size {width}x{height} px (minimum {MIN_SIZE_PX}x{MIN_SIZE_PX})")]
    InvalidSize {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
    },
    /// Creating the directory or writing a file failed.
    #[error("cannot write {}: {source}", path.display())]
    Io {
        /// The directory or file.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// plotters failed while drawing or encoding.
    #[error("drawing {} failed: {message}", path.display())]
    Draw {
        /// The file being drawn.
        path: PathBuf,
        /// plotters' error message.
        message: String,
    },
    /// The bundled font could not be registered.
    #[error("font: {0}")]
    Font(String),
}

/// Renders `chart` to `dir/stem.svg` and `dir/stem.png` (creating `dir`), returning both paths.
pub fn render(chart: &Chart, dir: &Path, stem: &str) -> Result<Vec<PathBuf>, PlotError> {
    let figure = draw::prepare_chart(chart)?;
    draw::write_figure(&figure, dir, stem)
}

/// Renders `h` to `dir/stem.svg` and `dir/stem.png` (creating `dir`), returning both paths.
pub fn render_histogram(
    h: &HistogramChart,
    dir: &Path,
    stem: &str,
) -> Result<Vec<PathBuf>, PlotError> {
    let figure = draw::prepare_histogram(h)?;
    draw::write_figure(&figure, dir, stem)
}

/// [`render`], but a chart with nothing to draw (e.g. a study switched off in the scenario) is
/// skipped rather than failing the run.
pub fn render_nonempty(chart: &Chart, dir: &Path, stem: &str) -> Result<(), PlotError> {
    match render(chart, dir, stem) {
        Ok(_) | Err(PlotError::NoData { .. }) => Ok(()),
        Err(e) => Err(e),
    }
}

/// [`render_histogram`], but a histogram with nothing to draw is skipped like an empty chart.
pub fn render_histogram_nonempty(
    h: &HistogramChart,
    dir: &Path,
    stem: &str,
) -> Result<(), PlotError> {
    match render_histogram(h, dir, stem) {
        Ok(_) | Err(PlotError::NoData { .. }) => Ok(()),
        Err(e) => Err(e),
    }
}
