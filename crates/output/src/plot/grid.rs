//! Grid charts (heat maps): a rectilinear grid of cells coloured by class or by value, with
//! contour lines, overlays (series, reference lines) and a key beside the plot.
//!
//! The grid is given by its cell centres `x` (columns) and `y` (rows), both strictly
//! increasing; cell data are row-major, `y.len()` rows of `x.len()` cells. A cell spans half
//! way to its neighbours (the outer cells as far out as inwards), and the axes span exactly the
//! cells (an [`Aspect`] constraint may widen one of them). Contours are traced through the cell
//! centres ([`contour_lines`]) and optionally labelled in-line.
//!
//! The key, in a margin right of the plot, holds the colour bar of a [`ColorScale`], the
//! swatches of [`GridChart::swatches`], the missing-value colour and every named contour set and
//! series, so the map itself stays unobstructed.

use std::path::{Path, PathBuf};

use super::color_scale::ColorScale;
use super::contour::contour_lines;
use super::draw::{self, Figure, Label};
use super::font::{ensure_font, text_size};
use super::key::{Key, KeySample};
use super::paint::{Fonts, darker};
use super::{Aspect, Chart, PlotError, RefLine, Rgb, Series, SeriesStyle};

/// What colours the cells.
#[derive(Debug, Clone, PartialEq)]
pub enum GridCells {
    /// One colour per cell, row-major; `None` leaves the cell blank (white).
    Colors(Vec<Option<Rgb>>),
    /// One value per cell, row-major, coloured by `scale` (with a colour bar in the key);
    /// `None` or non-finite: the scale's `missing` colour.
    Values {
        /// Cell values.
        values: Vec<Option<f64>>,
        /// Colour ramp.
        scale: ColorScale,
    },
}

/// Contour lines of a field on the grid's cell centres.
#[derive(Debug, Clone, PartialEq)]
pub struct Contours {
    /// Key entry (empty = not in the key), e.g. "slant range, every 500 km".
    pub name: String,
    /// Field values, row-major like the cells; `None` = no data (the lines break there).
    pub values: Vec<Option<f64>>,
    /// Levels to draw.
    pub levels: Vec<f64>,
    /// Line colour.
    pub color: Rgb,
    /// Line width, pixels.
    pub width: u32,
    /// Dashed lines.
    pub dashed: bool,
    /// Label each line in-line with its level and `unit` (where there is room).
    pub labels: bool,
    /// Unit appended to the in-line labels, e.g. " km" (include the space).
    pub unit: String,
}

impl Contours {
    /// Solid 1-px labelled lines at `levels`.
    pub fn new(
        name: impl Into<String>,
        values: Vec<Option<f64>>,
        levels: Vec<f64>,
        color: Rgb,
        unit: impl Into<String>,
    ) -> Contours {
        Contours {
            name: name.into(),
            values,
            levels,
            color,
            width: 1,
            dashed: false,
            labels: true,
            unit: unit.into(),
        }
    }
}

/// A grid chart (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct GridChart {
    /// Title on top (empty = none).
    pub title: String,
    /// x-axis label, with units.
    pub x_label: String,
    /// y-axis label, with units.
    pub y_label: String,
    /// Column (cell-centre) x values, strictly increasing.
    pub x: Vec<f64>,
    /// Row (cell-centre) y values, strictly increasing.
    pub y: Vec<f64>,
    /// Cell colours.
    pub cells: GridCells,
    /// Contour sets, drawn over the cells in order.
    pub contours: Vec<Contours>,
    /// Overlays drawn over the contours; named ones are listed in the key.
    pub series: Vec<Series>,
    /// Dashed reference lines (labelled in the plot).
    pub ref_lines: Vec<RefLine>,
    /// Colour swatches listed first in the key, e.g. the classes of `GridCells::Colors`.
    pub swatches: Vec<(String, Rgb)>,
    /// Aspect constraint.
    pub aspect: Aspect,
    /// Image width in pixels (the key takes part of it).
    pub width_px: u32,
    /// Image height in pixels.
    pub height_px: u32,
}

impl Default for GridChart {
    fn default() -> Self {
        GridChart {
            title: String::new(),
            x_label: String::new(),
            y_label: String::new(),
            x: Vec::new(),
            y: Vec::new(),
            cells: GridCells::Colors(Vec::new()),
            contours: Vec::new(),
            series: Vec::new(),
            ref_lines: Vec::new(),
            swatches: Vec::new(),
            aspect: Aspect::Auto,
            width_px: 1100,
            height_px: 700,
        }
    }
}

/// Renders `g` to `dir/stem.svg` and `dir/stem.png` (creating `dir`), returning both paths.
///
/// # Errors
/// [`PlotError::NoData`] for a grid without cells, [`PlotError::InvalidGrid`] for axes that are
/// not finite and strictly increasing or data whose size does not match them, and the errors
/// of [`render`](super::render).
pub fn render_grid(g: &GridChart, dir: &Path, stem: &str) -> Result<Vec<PathBuf>, PlotError> {
    let figure = prepare_grid(g)?;
    draw::write_figure(&figure, dir, stem)
}

/// Cell edges of increasing centres: half way between neighbours, the outer ones mirrored.
fn edges(c: &[f64]) -> Vec<f64> {
    match c {
        [] => Vec::new(),
        [only] => vec![only - 0.5, only + 0.5],
        _ => {
            let n = c.len();
            let mut e = Vec::with_capacity(n + 1);
            e.push(c[0] - 0.5 * (c[1] - c[0]));
            e.extend(c.windows(2).map(|w| 0.5 * (w[0] + w[1])));
            e.push(c[n - 1] + 0.5 * (c[n - 1] - c[n - 2]));
            e
        }
    }
}

fn check_grid(g: &GridChart) -> Result<(), PlotError> {
    let invalid = |reason: String| PlotError::InvalidGrid {
        title: g.title.clone(),
        reason,
    };
    if g.x.is_empty() || g.y.is_empty() {
        return Err(PlotError::NoData {
            title: g.title.clone(),
            reason: "the grid has no cells".into(),
        });
    }
    for (name, axis) in [("x", &g.x), ("y", &g.y)] {
        if axis.iter().any(|v| !v.is_finite()) || axis.windows(2).any(|w| w[1] <= w[0]) {
            return Err(invalid(format!(
                "the {name} cell centres are not finite and strictly increasing"
            )));
        }
    }
    let n = g.x.len() * g.y.len();
    let cells = match &g.cells {
        GridCells::Colors(c) => c.len(),
        GridCells::Values { values, scale } => {
            if scale.stops.is_empty() {
                return Err(invalid("the colour scale has no stops".into()));
            }
            values.len()
        }
    };
    if cells != n {
        return Err(invalid(format!(
            "{cells} cells for {} × {} centres",
            g.y.len(),
            g.x.len()
        )));
    }
    if let Some(c) = g.contours.iter().find(|c| c.values.len() != n) {
        return Err(invalid(format!(
            "contour set \"{}\" has {} values for {n} cells",
            c.name,
            c.values.len()
        )));
    }
    Ok(())
}

/// A cell rectangle: two corners (data units) and its colour.
type CellRect = ((f64, f64), (f64, f64), Rgb);

/// A contour polyline (data units) with its label text and colour.
type LabelledLine = (Vec<(f64, f64)>, String, Rgb);

/// The cell rectangles, merging runs of equal colour along each row.
fn cell_rects(g: &GridChart, xe: &[f64], ye: &[f64]) -> Vec<CellRect> {
    let nx = g.x.len();
    let color_of = |k: usize| -> Option<Rgb> {
        match &g.cells {
            GridCells::Colors(c) => c[k],
            GridCells::Values { values, scale } => Some(
                values[k]
                    .filter(|v| v.is_finite())
                    .map_or(scale.missing, |v| scale.color(v)),
            ),
        }
    };
    let mut rects = Vec::new();
    for j in 0..g.y.len() {
        let mut i = 0;
        while i < nx {
            let c = color_of(j * nx + i);
            let mut end = i + 1;
            while end < nx && color_of(j * nx + end) == c {
                end += 1;
            }
            if let Some(c) = c {
                rects.push(((xe[i], ye[j]), (xe[end], ye[j + 1]), c));
            }
            i = end;
        }
    }
    rects
}

/// A contour level as label text: integers without decimals, a typographic minus.
fn level_text(v: f64, unit: &str) -> String {
    let s = if (v - v.round()).abs() < 1e-9 * v.abs().max(1.0) {
        format!("{v:.0}")
    } else {
        format!("{v}")
    };
    format!("{}{unit}", s.replace('-', "\u{2212}"))
}

/// Key entries: swatches, the missing colour, named contour sets and series.
fn key_entries(g: &GridChart) -> Vec<(String, KeySample)> {
    let mut entries: Vec<(String, KeySample)> = g
        .swatches
        .iter()
        .map(|(n, c)| (n.clone(), KeySample::Swatch(*c)))
        .collect();
    if let GridCells::Values { scale, .. } = &g.cells
        && !scale.missing_label.is_empty()
    {
        entries.push((
            scale.missing_label.clone(),
            KeySample::Swatch(scale.missing),
        ));
    }
    for c in g.contours.iter().filter(|c| !c.name.is_empty()) {
        entries.push((c.name.clone(), KeySample::Series(contour_style(c))));
    }
    for s in g.series.iter().filter(|s| !s.name.is_empty()) {
        entries.push((s.name.clone(), KeySample::Series(s.style)));
    }
    entries
}

fn contour_style(c: &Contours) -> SeriesStyle {
    SeriesStyle::Line {
        color: c.color,
        width: c.width,
        dashed: c.dashed,
    }
}

/// Prepares a grid chart: the cells, contours and overlays become a [`Figure`] drawn by the
/// line-chart code, with a [`Key`] in the reserved right margin.
pub(crate) fn prepare_grid(g: &GridChart) -> Result<Figure, PlotError> {
    // The key is measured before the chart is prepared: the font must be there already.
    ensure_font()?;
    check_grid(g)?;
    let (xe, ye) = (edges(&g.x), edges(&g.y));
    let (x0, x1) = (xe[0], xe[xe.len() - 1]);
    let (y0, y1) = (ye[0], ye[ye.len() - 1]);

    // Contour polylines with their labels.
    let mut lines: Vec<LabelledLine> = Vec::new();
    let mut series: Vec<Series> = Vec::new();
    for c in &g.contours {
        for &level in &c.levels {
            for line in contour_lines(&g.x, &g.y, &c.values, level) {
                if c.labels {
                    lines.push((line.clone(), level_text(level, &c.unit), c.color));
                }
                series.push(Series {
                    name: String::new(),
                    points: line,
                    style: contour_style(c),
                });
            }
        }
    }
    // Overlays without names: the key lists them instead of an in-plot legend.
    series.extend(g.series.iter().map(|s| Series {
        name: String::new(),
        ..s.clone()
    }));
    // A single-point line draws nothing but makes the ranges valid when nothing else is
    // drawn (the ranges themselves are explicit).
    series.push(Series::line(
        "",
        vec![(0.5 * (x0 + x1), 0.5 * (y0 + y1))],
        Rgb::BLACK,
    ));
    let proxy = Chart {
        title: g.title.clone(),
        x_label: g.x_label.clone(),
        y_label: g.y_label.clone(),
        series,
        aspect: g.aspect,
        x_range: Some((x0, x1)),
        y_range: Some((y0, y1)),
        ref_lines: g.ref_lines.clone(),
        bands: Vec::new(),
        log_y: false,
        x_tick_labels: Vec::new(),
        width_px: g.width_px,
        height_px: g.height_px,
    };
    let fonts = Fonts::for_size(g.width_px, g.height_px);
    let scale = match &g.cells {
        GridCells::Values { scale, .. } => Some(scale),
        GridCells::Colors(_) => None,
    };
    let n_contour_series = proxy.series.len() - g.series.len() - 1;
    let mut key = Key::new(key_entries(g), scale, &fonts);
    let mut fig = draw::prepare_chart_with_key(&proxy, key.width)?;
    fig.cells = cell_rects(g, &xe, &ye);
    key.fit_bar(fig.layout.plot_px().1, &fonts);
    fig.key = Some(key);
    let obstacles = overlay_pixels(&fig, n_contour_series);
    place_contour_labels(&mut fig, &lines, &obstacles);
    Ok(fig)
}

/// Plot pixels the contour labels keep clear of, with a halo: the overlays' lines (every 3 px)
/// and markers (as large as a star of their size), and the reference lines; `skip` = the
/// contour series before the overlays.
fn overlay_pixels(fig: &Figure, skip: usize) -> Vec<(f64, f64, f64)> {
    let mut out = Vec::new();
    let mut sample = |a: (f64, f64), b: (f64, f64), halo: f64| {
        let n = ((b.0 - a.0).hypot(b.1 - a.1) / 3.0)
            .ceil()
            .clamp(1.0, 5000.0) as usize;
        for k in 0..=n {
            let t = k as f64 / n as f64;
            out.push((a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1), halo));
        }
    };
    for item in fig.series.iter().skip(skip) {
        for line in &item.lines {
            for seg in line.windows(2) {
                sample(fig.to_px(seg[0]), fig.to_px(seg[1]), 1.0);
            }
        }
        let halo = match item.style {
            SeriesStyle::Markers { size, .. } | SeriesStyle::LineMarkers { size, .. } => {
                // Stars reach 1.6 × size.
                1.6 * f64::from(size) + 3.0
            }
            SeriesStyle::Line { .. } => 0.0,
        };
        for &p in &item.markers {
            let q = fig.to_px(p);
            sample(q, q, halo);
        }
    }
    for &(a, b, _) in &fig.ref_lines {
        sample(fig.to_px(a), fig.to_px(b), 1.0);
    }
    out
}

/// In-line contour labels: one per line long enough, at the first of a few positions along it
/// that keeps clear of the plot edge, the overlays (`obstacles`: x, y, halo in plot pixels) and
/// the labels placed so far.
fn place_contour_labels(fig: &mut Figure, lines: &[LabelledLine], obstacles: &[(f64, f64, f64)]) {
    let (pw, ph) = fig.layout.plot_px();
    let (pw, ph) = (f64::from(pw), f64::from(ph));
    for (line, text, color) in lines {
        let (w, h) = text_size(text, fig.fonts.note);
        let (w, h) = (f64::from(w), f64::from(h));
        let px: Vec<(f64, f64)> = line.iter().map(|&p| fig.to_px(p)).collect();
        let mut cum = vec![0.0];
        for s in px.windows(2) {
            let d = (s[1].0 - s[0].0).hypot(s[1].1 - s[0].1);
            cum.push(cum[cum.len() - 1] + d);
        }
        let total = cum[cum.len() - 1];
        if total < 2.5 * w {
            continue;
        }
        let at = |s: f64| -> (f64, f64) {
            let k = cum.partition_point(|&c| c < s).clamp(1, px.len() - 1);
            let (a, b) = (px[k - 1], px[k]);
            let seg = cum[k] - cum[k - 1];
            let t = if seg > 0.0 {
                (s - cum[k - 1]) / seg
            } else {
                0.0
            };
            (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1))
        };
        let taken = |r: (f64, f64, f64, f64), fig: &Figure| {
            let legend = fig.legend.as_ref().map(|l| {
                (
                    f64::from(l.x),
                    f64::from(l.y),
                    f64::from(l.x + l.w),
                    f64::from(l.y + l.h),
                )
            });
            fig.labels
                .iter()
                .map(|l| {
                    (
                        f64::from(l.x) - 3.0,
                        f64::from(l.y) - 2.0,
                        f64::from(l.x + l.w) + 3.0,
                        f64::from(l.y + l.h) + 2.0,
                    )
                })
                .chain(legend)
                .any(|o| r.0 < o.2 && o.0 < r.2 && r.1 < o.3 && o.1 < r.3)
        };
        for frac in [0.5, 0.4, 0.6, 0.3, 0.7, 0.2, 0.8, 0.1, 0.9] {
            let (cx, cy) = at(frac * total);
            let (x, y) = (cx - 0.5 * w, cy - 0.5 * h);
            let r = (x - 3.0, y - 2.0, x + w + 3.0, y + h + 2.0);
            let blocked = obstacles.iter().any(|&(ox, oy, halo)| {
                ox + halo > r.0 && ox - halo < r.2 && oy + halo > r.1 && oy - halo < r.3
            });
            if r.0 < 0.0 || r.1 < 0.0 || r.2 > pw || r.3 > ph || blocked || taken(r, fig) {
                continue;
            }
            fig.labels.push(Label {
                text: text.clone(),
                x: x.round() as i32,
                y: y.round() as i32,
                w: w as i32,
                h: h as i32,
                color: darker(*color, 0.8),
            });
            break;
        }
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::plot::fixtures::cone;
    use crate::plot::tests::assert_svg_mentions;
    use crate::plot::{PALETTE, VIRIDIS};

    #[test]
    fn value_grid_renders_svg_and_png() {
        let dir = tempfile::tempdir().unwrap();
        let files = render_grid(&cone(), dir.path(), "cone").unwrap();
        assert_eq!(files.len(), 2);
        let svg = std::fs::read_to_string(&files[0]).unwrap();
        assert_svg_mentions(
            &svg,
            &[
                "Cone",
                "x [km]",
                "r [km]",
                "no value",
                "r every 3 km",
                "6 km",
                "centre",
            ],
        );
        let png = std::fs::read(&files[1]).unwrap();
        assert!(png.starts_with(b"\x89PNG"));
        let fig = prepare_grid(&cone()).unwrap();
        // The key's width is reserved on the right and no legend covers the map.
        assert!(fig.legend.is_none());
        assert!(fig.layout.right >= fig.key.as_ref().unwrap().width);
        // Three closed circles, each labelled.
        assert_eq!(
            fig.labels
                .iter()
                .filter(|l| l.text.ends_with(" km") && !l.text.starts_with('y'))
                .count(),
            3
        );
    }

    #[test]
    fn class_grid_merges_runs() {
        let g = GridChart {
            title: "classes".into(),
            x: vec![0.0, 1.0, 2.0, 3.0],
            y: vec![10.0, 20.0],
            cells: GridCells::Colors(vec![
                Some(PALETTE[0]),
                Some(PALETTE[0]),
                None,
                Some(PALETTE[1]),
                Some(PALETTE[2]),
                Some(PALETTE[2]),
                Some(PALETTE[2]),
                Some(PALETTE[2]),
            ]),
            swatches: vec![("a".into(), PALETTE[0]), ("b".into(), PALETTE[1])],
            ..GridChart::default()
        };
        let fig = prepare_grid(&g).unwrap();
        assert_eq!(
            fig.cells,
            vec![
                ((-0.5, 5.0), (1.5, 15.0), PALETTE[0]),
                ((2.5, 5.0), (3.5, 15.0), PALETTE[1]),
                ((-0.5, 15.0), (3.5, 25.0), PALETTE[2]),
            ]
        );
        assert_eq!(
            (fig.x.lo, fig.x.hi, fig.y.lo, fig.y.hi),
            (-0.5, 3.5, 5.0, 25.0)
        );
        let dir = tempfile::tempdir().unwrap();
        let files = render_grid(&g, dir.path(), "classes").unwrap();
        assert!(files.iter().all(|f| f.exists()));
    }

    #[test]
    fn empty_and_invalid_grids() {
        let dir = tempfile::tempdir().unwrap();
        assert!(matches!(
            render_grid(&GridChart::default(), dir.path(), "empty"),
            Err(PlotError::NoData { .. })
        ));
        let mut g = cone();
        g.y.truncate(10);
        assert!(matches!(
            render_grid(&g, dir.path(), "short"),
            Err(PlotError::InvalidGrid { .. })
        ));
        let mut g = cone();
        g.x.reverse();
        assert!(matches!(
            render_grid(&g, dir.path(), "reversed"),
            Err(PlotError::InvalidGrid { .. })
        ));
        let mut g = cone();
        g.contours[0].values.pop();
        assert!(matches!(
            render_grid(&g, dir.path(), "contour"),
            Err(PlotError::InvalidGrid { .. })
        ));
        assert!(!dir.path().join("empty.svg").exists());
    }

    #[test]
    fn color_scale_interpolates_and_clamps() {
        let s = ColorScale::viridis(0.0, 8.0, "");
        assert_eq!(s.color(0.0), VIRIDIS[0]);
        assert_eq!(s.color(8.0), VIRIDIS[8]);
        assert_eq!(s.color(-3.0), VIRIDIS[0]);
        assert_eq!(s.color(100.0), VIRIDIS[8]);
        assert_eq!(s.color(3.0), VIRIDIS[3]);
        let mid = s.color(0.5);
        assert_eq!(mid, Rgb(70, 23, 104));
        assert_eq!(s.color(f64::NAN), s.missing);
        assert_eq!(edges(&[1.0, 2.0, 4.0]), vec![0.5, 1.5, 3.0, 5.0]);
        assert_eq!(level_text(-3.0, " dB"), "\u{2212}3 dB");
        assert_eq!(level_text(2.5, ""), "2.5");
    }
}
