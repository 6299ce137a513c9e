//! Layout (backend-independent) and drawing (generic over the plotters backend).
//!
//! [`prepare_chart`] / [`prepare_histogram`] turn the caller's description into a [`Figure`]:
//! pixel layout, axis ranges and ticks, clipped geometry in axis space, and label / legend
//! positions. [`draw_figure`] then draws a figure on any [`DrawingBackend`], so the SVG and the
//! PNG come from the same code.

use std::ops::Range;
use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::font::{ensure_font, font, text_size};
use super::key::Key;
use super::paint::{
    Fonts, Stroke, color, darker, draw_legend_sample, draw_line_px, draw_markers_px,
};
use super::scale::{self, Extent, Span, Ticks, internal_ranges, y_axis_value};
use super::{Chart, HistogramChart, MIN_SIZE_PX, PlotError, RefLine, Rgb, SeriesStyle};

/// A point in axis space.
type Pt = (f64, f64);

/// Pixel layout of a figure.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Layout {
    pub width: u32,
    pub height: u32,
    /// Height of the title strip at the top.
    pub title_h: u32,
    pub top: u32,
    pub bottom: u32,
    pub left: u32,
    pub right: u32,
    /// Height of the x-axis label area (tick labels + axis label).
    pub x_area: u32,
    /// Width of the y-axis label area.
    pub y_area: u32,
    pub tick_len: i32,
}

impl Layout {
    fn new(
        (width, height): (u32, u32),
        f: &Fonts,
        has_title: bool,
        has_x_label: bool,
        has_y_label: bool,
        y_tick_w: u32,
        key_w: u32,
    ) -> Layout {
        let s = f.s;
        let px = |v: f64| v.round().max(0.0) as u32;
        let margin = px(14.0 * s);
        let tick_len = px(5.0 * s).max(3) as i32;
        let label_dist = 2.0 * f64::from(tick_len);
        let title_h = if has_title { px(f.title * 1.9) } else { margin };
        let x_area = px(label_dist
            + f.tick
            + if has_x_label {
                10.0 * s + f.label * 1.1
            } else {
                0.0
            }
            + 2.0);
        let y_area = px(label_dist
            + f64::from(y_tick_w)
            + if has_y_label {
                12.0 * s + f.label * 1.1
            } else {
                0.0
            }
            + 2.0);
        Layout {
            width,
            height,
            title_h,
            top: px(4.0 * s),
            bottom: margin,
            left: margin,
            right: margin.max(px(f.tick * 2.2)) + key_w,
            x_area,
            y_area,
            tick_len,
        }
    }

    /// Size of the plotting area inside the axes.
    pub(crate) fn plot_px(&self) -> (u32, u32) {
        let w = self
            .width
            .saturating_sub(self.left + self.y_area + self.right);
        let h = self
            .height
            .saturating_sub(self.title_h + self.top + self.x_area + self.bottom);
        (w.max(10), h.max(10))
    }
}

/// An axis: range and ticks in axis space (log10 for a log axis).
#[derive(Debug, Clone)]
pub(crate) struct Axis {
    pub lo: f64,
    pub hi: f64,
    pub ticks: Ticks,
}

impl Axis {
    /// Fraction of the axis length from the low end (0) to the high end (1).
    fn frac(&self, v: f64) -> f64 {
        (v - self.lo) / (self.hi - self.lo)
    }

    fn label_for(&self, v: f64) -> String {
        let tol = (self.hi - self.lo) * 1e-6;
        self.ticks
            .major
            .iter()
            .zip(&self.ticks.labels)
            .find(|(t, _)| (**t - v).abs() <= tol)
            .map(|(_, l)| l.clone())
            .unwrap_or_default()
    }
}

/// plotters coordinate for an [`Axis`]: linear in axis space with our own tick positions.
struct AxisCoord {
    lo: f64,
    hi: f64,
    major: Vec<f64>,
    minor: Vec<f64>,
}

impl From<&Axis> for AxisCoord {
    fn from(a: &Axis) -> Self {
        AxisCoord {
            lo: a.lo,
            hi: a.hi,
            major: a.ticks.major.clone(),
            minor: a.ticks.minor.clone(),
        }
    }
}

impl Ranged for AxisCoord {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        let t = (value - self.lo) / (self.hi - self.lo);
        let p = f64::from(limit.0) + t * f64::from(limit.1 - limit.0);
        if p.is_finite() {
            p.clamp(-1e7, 1e7).round() as i32
        } else {
            limit.0
        }
    }

    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.minor.clone()
        } else {
            self.major.clone()
        }
    }

    fn range(&self) -> Range<f64> {
        self.lo..self.hi
    }
}

/// A series reduced to what is visible, in axis space.
#[derive(Debug, Clone)]
pub(crate) struct SeriesItem {
    pub style: SeriesStyle,
    /// Clipped polylines (line styles only).
    pub lines: Vec<Vec<(f64, f64)>>,
    /// Points inside the plot (marker styles only).
    pub markers: Vec<(f64, f64)>,
}

/// A text label in plot pixels (top-left corner) with a light background.
#[derive(Debug, Clone)]
pub(crate) struct Label {
    pub text: String,
    pub x: i32,
    pub y: i32,
    pub w: i32,
    pub h: i32,
    pub color: Rgb,
}

/// The legend box in plot pixels.
#[derive(Debug, Clone)]
pub(crate) struct Legend {
    pub x: i32,
    pub y: i32,
    pub w: i32,
    pub h: i32,
    pub row_h: i32,
    pub pad: i32,
    pub sample_w: i32,
    pub entries: Vec<(String, SeriesStyle)>,
}

/// Everything needed to draw one figure.
#[derive(Debug, Clone)]
pub(crate) struct Figure {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub fonts: Fonts,
    pub layout: Layout,
    pub x: Axis,
    pub y: Axis,
    /// Opaque grid cells `(corner, corner, colour)` in axis space, drawn first.
    pub cells: Vec<(Pt, Pt, Rgb)>,
    /// Translucent rectangles `(corner, corner, colour)` in axis space.
    pub bands: Vec<(Pt, Pt, Rgb)>,
    /// Histogram bars `(x0, x1, count)` and their colour.
    pub bars: Vec<(f64, f64, f64)>,
    pub bar_color: Rgb,
    pub series: Vec<SeriesItem>,
    /// Dashed lines `(from, to, colour)` in axis space.
    pub ref_lines: Vec<(Pt, Pt, Rgb)>,
    pub labels: Vec<Label>,
    pub legend: Option<Legend>,
    /// The key beside the plot (grid charts), in the right margin.
    pub key: Option<Key>,
}

impl Figure {
    /// Plot-pixel position of an axis-space point.
    pub(crate) fn to_px(&self, (x, y): (f64, f64)) -> (f64, f64) {
        let (w, h) = self.layout.plot_px();
        (
            self.x.frac(x) * f64::from(w),
            (1.0 - self.y.frac(y)) * f64::from(h),
        )
    }
}

fn check_size(w: u32, h: u32) -> Result<(), PlotError> {
    if w < MIN_SIZE_PX || h < MIN_SIZE_PX || w > 20_000 || h > 20_000 {
        return Err(PlotError::InvalidSize {
            width: w,
            height: h,
        });
    }
    Ok(())
}

/// Ticks that fit the axis length without overlapping labels.
fn fit_ticks(
    lo: f64,
    hi: f64,
    len_px: u32,
    horizontal: bool,
    f: &Fonts,
    log: bool,
    min_step: f64,
) -> Ticks {
    let len = f64::from(len_px);
    let per = if horizontal { 90.0 } else { 55.0 } * f.s;
    let start = ((len / per).round() as usize).clamp(2, 10);
    let mut last = None;
    for target in (1..=start).rev() {
        let t = if log {
            scale::log_ticks(lo, hi, target)
        } else {
            scale::linear_ticks(lo, hi, target, min_step)
        };
        // Smallest gap between neighbouring ticks in pixels.
        let gap = t
            .major
            .windows(2)
            .map(|w| (w[1] - w[0]).abs() / (hi - lo) * len)
            .fold(f64::INFINITY, f64::min);
        let need = if horizontal {
            t.labels
                .iter()
                .map(|l| f64::from(text_size(l, f.tick).0))
                .fold(0.0, f64::max)
                + 1.2 * f.tick
        } else {
            2.0 * f.tick
        };
        let fits = gap >= need;
        last = Some(t);
        if fits {
            break;
        }
    }
    last.unwrap_or_else(|| scale::linear_ticks(lo, hi, 1, min_step))
}

fn max_label_w(t: &Ticks, size: f64) -> u32 {
    t.labels
        .iter()
        .map(|l| text_size(l, size).0)
        .max()
        .unwrap_or(0)
}

/// The texts around a plot, which take space in the layout.
struct Texts<'a> {
    title: &'a str,
    x_label: &'a str,
    y_label: &'a str,
}

/// An empty figure with the texts, laid out with axes for given range functions; iterates
/// because the y tick label width changes the plot width which (with an aspect constraint)
/// changes the ranges.
fn layout_axes<F>(
    w: u32,
    h: u32,
    texts: Texts<'_>,
    log_y: bool,
    y_min_step: f64,
    key_w: u32,
    mut ranges: F,
) -> Result<Figure, PlotError>
where
    F: FnMut(u32, u32) -> Result<(Span, Span), PlotError>,
{
    let fonts = Fonts::for_size(w, h);
    let mut y_tick_w = text_size("0.00", fonts.tick).0;
    let mut result = None;
    for _ in 0..4 {
        let layout = Layout::new(
            (w, h),
            &fonts,
            !texts.title.is_empty(),
            !texts.x_label.is_empty(),
            !texts.y_label.is_empty(),
            y_tick_w,
            key_w,
        );
        let (pw, ph) = layout.plot_px();
        let (xr, yr) = ranges(pw, ph)?;
        let yt = fit_ticks(yr.0, yr.1, ph, false, &fonts, log_y, y_min_step);
        let need = max_label_w(&yt, fonts.tick);
        let xt = fit_ticks(xr.0, xr.1, pw, true, &fonts, false, 0.0);
        let done = need <= y_tick_w;
        result = Some((
            layout,
            Axis {
                lo: xr.0,
                hi: xr.1,
                ticks: xt,
            },
            Axis {
                lo: yr.0,
                hi: yr.1,
                ticks: yt,
            },
        ));
        if done {
            break;
        }
        y_tick_w = need;
    }
    let (layout, x, y) = result.ok_or_else(|| PlotError::Font("layout failed".into()))?;
    Ok(Figure {
        title: texts.title.to_string(),
        x_label: texts.x_label.to_string(),
        y_label: texts.y_label.to_string(),
        fonts,
        layout,
        x,
        y,
        cells: Vec::new(),
        bands: Vec::new(),
        bars: Vec::new(),
        bar_color: Rgb::BLACK,
        series: Vec::new(),
        ref_lines: Vec::new(),
        labels: Vec::new(),
        legend: None,
        key: None,
    })
}

/// Size of the plotting area (inside the axes) that [`render`](super::render) uses for `chart`;
/// pass it to [`axis_ranges`](super::axis_ranges) to get the exact ranges drawn.
pub fn plot_area_px(chart: &Chart) -> Result<(u32, u32), PlotError> {
    Ok(prepare_chart(chart)?.layout.plot_px())
}

/// Liang–Barsky clipping of the segment `p`–`q` to the rectangle.
fn clip_segment(
    p: (f64, f64),
    q: (f64, f64),
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (q.0 - p.0, q.1 - p.1);
    let mut t0 = 0.0f64;
    let mut t1 = 1.0f64;
    for (pk, qk) in [
        (-dx, p.0 - x0),
        (dx, x1 - p.0),
        (-dy, p.1 - y0),
        (dy, y1 - p.1),
    ] {
        if pk == 0.0 {
            if qk < 0.0 {
                return None;
            }
        } else {
            let r = qk / pk;
            if pk < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
            if t0 > t1 {
                return None;
            }
        }
    }
    let a = if t0 > 0.0 {
        (p.0 + t0 * dx, p.1 + t0 * dy)
    } else {
        p
    };
    let b = if t1 < 1.0 {
        (p.0 + t1 * dx, p.1 + t1 * dy)
    } else {
        q
    };
    Some((a, b))
}

/// Visible polylines of `pts` (axis space; `None` = gap).
fn clip_polyline(
    pts: &[Option<(f64, f64)>],
    xr: (f64, f64),
    yr: (f64, f64),
) -> Vec<Vec<(f64, f64)>> {
    let mut out = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    let mut flush = |cur: &mut Vec<(f64, f64)>| {
        if cur.len() >= 2 {
            out.push(std::mem::take(cur));
        } else {
            cur.clear();
        }
    };
    for w in pts.windows(2) {
        match (w[0], w[1]) {
            (Some(p), Some(q)) => match clip_segment(p, q, xr, yr) {
                Some((a, b)) => {
                    if cur.last() != Some(&a) {
                        flush(&mut cur);
                        cur.push(a);
                    }
                    cur.push(b);
                }
                None => flush(&mut cur),
            },
            _ => flush(&mut cur),
        }
    }
    flush(&mut cur);
    out
}

fn inside(p: (f64, f64), xr: (f64, f64), yr: (f64, f64)) -> bool {
    p.0 >= xr.0 && p.0 <= xr.1 && p.1 >= yr.0 && p.1 <= yr.1
}

/// Integer-pixel rectangle `(x0, y0, x1, y1)`.
type PxRect = (i32, i32, i32, i32);

fn overlaps(a: PxRect, b: PxRect) -> bool {
    a.0 < b.2 && b.0 < a.2 && a.1 < b.3 && b.1 < a.3
}

/// Places labels at the first candidate position that overlaps nothing placed so far.
struct Placer {
    placed: Vec<PxRect>,
    w: i32,
    h: i32,
}

impl Placer {
    fn place(&mut self, w: i32, h: i32, candidates: &[(i32, i32)]) -> Option<(i32, i32)> {
        let rect = |&(x, y): &(i32, i32)| (x - 3, y - 2, x + w + 3, y + h + 2);
        let fits = |c: &(i32, i32)| {
            let r = rect(c);
            r.0 >= 0 && r.1 >= 0 && r.2 <= self.w && r.3 <= self.h
        };
        let pick = candidates
            .iter()
            .find(|c| fits(c) && !self.placed.iter().any(|p| overlaps(*p, rect(c))))
            .or_else(|| candidates.iter().find(|c| fits(c)))
            .or(candidates.first())
            .copied()?;
        self.placed.push(rect(&pick));
        Some(pick)
    }
}

/// Picks the plot corner for the legend covering the fewest samples (upper right on ties).
fn legend_position(fig: &Figure, w: i32, h: i32) -> (i32, i32) {
    let (pw, ph) = fig.layout.plot_px();
    let (pw, ph) = (pw as i32, ph as i32);
    let inset = (10.0 * fig.fonts.s).round() as i32;
    let corners = [
        (pw - inset - w, inset),
        (inset, inset),
        (pw - inset - w, ph - inset - h),
        (inset, ph - inset - h),
    ];
    let mut samples: Vec<(f64, f64)> = Vec::new();
    for s in &fig.series {
        samples.extend(s.markers.iter().map(|&p| fig.to_px(p)));
        for line in &s.lines {
            for seg in line.windows(2) {
                let (a, b) = (fig.to_px(seg[0]), fig.to_px(seg[1]));
                let len = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
                let n = (len / 6.0).ceil().clamp(1.0, 400.0) as usize;
                for i in 0..=n {
                    let t = i as f64 / n as f64;
                    samples.push((a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1)));
                }
            }
        }
    }
    for &(from, to, _) in &fig.ref_lines {
        let (a, b) = (fig.to_px(from), fig.to_px(to));
        for i in 0..=50 {
            let t = f64::from(i) / 50.0;
            samples.push((a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1)));
        }
    }
    let margin = 4.0;
    let count = |&(x, y): &(i32, i32)| {
        let (x0, y0) = (f64::from(x) - margin, f64::from(y) - margin);
        let (x1, y1) = (
            x0 + f64::from(w) + 2.0 * margin,
            y0 + f64::from(h) + 2.0 * margin,
        );
        samples
            .iter()
            .filter(|p| p.0 >= x0 && p.0 <= x1 && p.1 >= y0 && p.1 <= y1)
            .count()
    };
    let mut best = corners[0];
    let mut best_n = count(&corners[0]);
    for c in &corners[1..] {
        let n = count(c);
        if n < best_n {
            best = *c;
            best_n = n;
        }
    }
    best
}

/// Adds the legend (if any series is named) and the ref-line / band labels.
fn place_annotations(
    fig: &mut Figure,
    entries: Vec<(String, SeriesStyle)>,
    ref_labels: Vec<(f64, bool, String, Rgb)>,
    band_labels: Vec<(Pt, Pt, bool, String, Rgb)>,
) {
    let f = fig.fonts;
    let (pw, ph) = fig.layout.plot_px();
    let mut placer = Placer {
        placed: Vec::new(),
        w: pw as i32,
        h: ph as i32,
    };
    if !entries.is_empty() {
        let text_w = entries
            .iter()
            .map(|(n, _)| text_size(n, f.legend).0)
            .max()
            .unwrap_or(0) as i32;
        let pad = (9.0 * f.s).round() as i32;
        let sample_w = (32.0 * f.s).round() as i32;
        let row_h = (f.legend * 1.5).round() as i32;
        let w = pad + sample_w + pad + text_w + pad;
        let h = pad + row_h * entries.len() as i32 + pad / 2;
        let (x, y) = legend_position(fig, w, h);
        placer.placed.push((x, y, x + w, y + h));
        fig.legend = Some(Legend {
            x,
            y,
            w,
            h,
            row_h,
            pad,
            sample_w,
            entries,
        });
    }
    let gap = (7.0 * f.s).round() as i32;
    let pw = pw as i32;
    for (v, horizontal, text, color) in ref_labels {
        let (w, h) = text_size(&text, f.note);
        let (w, h) = (w as i32, h as i32);
        let candidates: Vec<(i32, i32)> = if horizontal {
            let y = fig.to_px((fig.x.lo, v)).1.round() as i32;
            vec![
                (pw - gap - w, y - gap / 2 - h),
                (pw - gap - w, y + gap),
                (gap, y - gap / 2 - h),
                (gap, y + gap),
            ]
        } else {
            let x = fig.to_px((v, fig.y.lo)).0.round() as i32;
            (0..8)
                .flat_map(|level| {
                    let y = gap + level * (h + gap);
                    [(x + gap, y), (x - gap - w, y)]
                })
                .collect()
        };
        if let Some((x, y)) = placer.place(w, h, &candidates) {
            fig.labels.push(Label {
                text,
                x,
                y,
                w,
                h,
                color,
            });
        }
    }
    for (a, b, vertical, text, color) in band_labels {
        let (w, h) = text_size(&text, f.note);
        let (w, h) = (w as i32, h as i32);
        let (pa, pb) = (fig.to_px(a), fig.to_px(b));
        let candidates: Vec<(i32, i32)> = if vertical {
            let x = pa.0.min(pb.0).round() as i32;
            (0..8)
                .map(|level| (x + gap, gap + level * (h + gap)))
                .collect()
        } else {
            let y = pa.1.min(pb.1).round() as i32;
            vec![(pw - gap - w, y + gap), (gap, y + gap)]
        };
        if let Some((x, y)) = placer.place(w, h, &candidates) {
            fig.labels.push(Label {
                text,
                x,
                y,
                w,
                h,
                color: darker(color, 0.65),
            });
        }
    }
}

/// Prepares a line / scatter chart.
pub(crate) fn prepare_chart(chart: &Chart) -> Result<Figure, PlotError> {
    prepare_chart_with_key(chart, 0)
}

/// Prepares a line / scatter chart leaving `key_w` pixels on the right for a [`Key`].
pub(crate) fn prepare_chart_with_key(chart: &Chart, key_w: u32) -> Result<Figure, PlotError> {
    ensure_font()?;
    check_size(chart.width_px, chart.height_px)?;
    let log = chart.log_y;
    let mut fig = layout_axes(
        chart.width_px,
        chart.height_px,
        Texts {
            title: &chart.title,
            x_label: &chart.x_label,
            y_label: &chart.y_label,
        },
        log,
        0.0,
        key_w,
        |w, h| internal_ranges(chart, w, h),
    )?;
    if !chart.x_tick_labels.is_empty() {
        let (lo, hi) = (fig.x.lo, fig.x.hi);
        let inside: Vec<&(f64, String)> = chart
            .x_tick_labels
            .iter()
            .filter(|(x, _)| (lo..=hi).contains(x))
            .collect();
        fig.x.ticks = scale::Ticks {
            major: inside.iter().map(|(x, _)| *x).collect(),
            labels: inside.iter().map(|(_, l)| l.clone()).collect(),
            minor: Vec::new(),
        };
    }
    let xr = (fig.x.lo, fig.x.hi);
    let yr = (fig.y.lo, fig.y.hi);

    let mut band_labels = Vec::new();
    for b in &chart.bands {
        let rect = if b.vertical {
            match (b.from.is_finite(), b.to.is_finite()) {
                (true, true) => Some((
                    (b.from.min(b.to).max(xr.0), yr.0),
                    (b.from.max(b.to).min(xr.1), yr.1),
                )),
                _ => None,
            }
        } else {
            match (y_axis_value(b.from, log), y_axis_value(b.to, log)) {
                (Some(a), Some(c)) => {
                    Some(((xr.0, a.min(c).max(yr.0)), (xr.1, a.max(c).min(yr.1))))
                }
                _ => None,
            }
        };
        if let Some((p, q)) = rect.filter(|(p, q)| p.0 < q.0 && p.1 < q.1) {
            fig.bands.push((p, q, b.color));
            if !b.label.is_empty() {
                band_labels.push(((p.0, q.1), (q.0, q.1), b.vertical, b.label.clone(), b.color));
            }
        }
    }

    let mut entries = Vec::new();
    for s in &chart.series {
        let pts: Vec<Option<(f64, f64)>> = s
            .points
            .iter()
            .map(|&(px, py)| match (px.is_finite(), y_axis_value(py, log)) {
                (true, Some(py)) => Some((px, py)),
                _ => None,
            })
            .collect();
        let lines = if s.style.stroke().is_some() {
            clip_polyline(&pts, xr, yr)
        } else {
            Vec::new()
        };
        let markers = if s.style.marks().is_some() {
            pts.iter()
                .flatten()
                .copied()
                .filter(|&p| inside(p, xr, yr))
                .collect()
        } else {
            Vec::new()
        };
        if !s.name.is_empty() {
            entries.push((s.name.clone(), s.style));
        }
        fig.series.push(SeriesItem {
            style: s.style,
            lines,
            markers,
        });
    }

    let ref_labels = add_ref_lines(&mut fig, &chart.ref_lines, log);
    place_annotations(&mut fig, entries, ref_labels, band_labels);
    Ok(fig)
}

/// Adds the reference lines that fall inside the axis ranges of `fig` (on a log y axis for
/// `log_y`); returns the labels to place: value on its axis, horizontal, text, colour.
fn add_ref_lines(
    fig: &mut Figure,
    lines: &[RefLine],
    log_y: bool,
) -> Vec<(f64, bool, String, Rgb)> {
    let (xr, yr) = ((fig.x.lo, fig.x.hi), (fig.y.lo, fig.y.hi));
    let mut labels = Vec::new();
    for r in lines {
        let v = if r.horizontal {
            y_axis_value(r.value, log_y)
        } else {
            r.value.is_finite().then_some(r.value)
        };
        let Some(v) = v else { continue };
        let (lo, hi) = if r.horizontal { yr } else { xr };
        if v < lo || v > hi {
            continue;
        }
        let (a, b) = if r.horizontal {
            ((xr.0, v), (xr.1, v))
        } else {
            ((v, yr.0), (v, yr.1))
        };
        fig.ref_lines.push((a, b, r.color));
        if !r.label.is_empty() {
            labels.push((v, r.horizontal, r.label.clone(), r.color));
        }
    }
    labels
}

/// Prepares a histogram.
pub(crate) fn prepare_histogram(hc: &HistogramChart) -> Result<Figure, PlotError> {
    ensure_font()?;
    check_size(hc.width_px, hc.height_px)?;
    let values: Vec<f64> = hc
        .values
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .collect();
    if values.is_empty() {
        return Err(PlotError::NoData {
            title: hc.title.clone(),
            reason: "no finite value".into(),
        });
    }
    let n = values.len();
    let bins = if hc.bins == 0 {
        ((n as f64).sqrt().ceil() as usize).clamp(5, 100)
    } else {
        hc.bins.min(10_000)
    };
    let (mut lo, mut hi) = values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    if hi - lo <= lo.abs().max(hi.abs()) * 1e-12 {
        let c = 0.5 * (lo + hi);
        let half = if c == 0.0 { 0.5 } else { c.abs() * scale::PAD };
        lo = c - half;
        hi = c + half;
    }
    let bw = (hi - lo) / bins as f64;
    let mut counts = vec![0u64; bins];
    for &v in &values {
        let i = (((v - lo) / bw).floor().max(0.0) as usize).min(bins - 1);
        counts[i] += 1;
    }
    let max_count = counts.iter().copied().max().unwrap_or(1).max(1) as f64;
    let mut xe = Extent::new();
    xe.add(lo);
    xe.add(hi);
    let mut y_top = max_count;
    for r in &hc.ref_lines {
        if r.horizontal {
            if r.value.is_finite() && r.value > 0.0 {
                y_top = y_top.max(r.value);
            }
        } else {
            xe.add(r.value);
        }
    }
    let xr = xe.padded(false).unwrap_or((lo, hi));
    // Head-room for labels above the tallest bar.
    let yr = (0.0, y_top * 1.12);
    let mut fig = layout_axes(
        hc.width_px,
        hc.height_px,
        Texts {
            title: &hc.title,
            x_label: &hc.x_label,
            y_label: "trials",
        },
        false,
        1.0,
        0,
        |_, _| Ok((xr, yr)),
    )?;
    fig.bars = counts
        .iter()
        .enumerate()
        .filter(|(_, c)| **c > 0)
        .map(|(i, &c)| {
            let x0 = lo + bw * i as f64;
            (x0, x0 + bw, c as f64)
        })
        .collect();
    fig.bar_color = hc.color;
    let ref_labels = add_ref_lines(&mut fig, &hc.ref_lines, false);
    // Keep labels of vertical lines clear of the bars: they go at the top, in the head-room.
    place_annotations(&mut fig, Vec::new(), ref_labels, Vec::new());
    Ok(fig)
}

/// Draws `fig` on `root`; returns the plotting area size in pixels.
pub(crate) fn draw_figure<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &Figure,
) -> Result<(u32, u32), String> {
    draw_inner(root, fig).map_err(|e| e.to_string())
}

fn draw_inner<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &Figure,
) -> Result<(u32, u32), DrawingAreaErrorKind<DB::ErrorType>> {
    let l = &fig.layout;
    let f = &fig.fonts;
    let s = f.s;
    root.fill(&WHITE)?;
    let text = |size: f64, h: HPos, v: VPos| {
        TextStyle::from(font(size))
            .color(&RGBColor(20, 20, 20))
            .pos(Pos::new(h, v))
    };
    if !fig.title.is_empty() {
        root.draw_text(
            &fig.title,
            &text(f.title, HPos::Center, VPos::Center),
            (
                (l.width / 2) as i32,
                (f64::from(l.title_h) * 0.55).round() as i32,
            ),
        )?;
    }
    let body = root.margin(l.title_h, 0, 0, 0);
    let mut chart = ChartBuilder::on(&body)
        .margin_top(l.top)
        .margin_bottom(l.bottom)
        .margin_left(l.left)
        .margin_right(l.right)
        .x_label_area_size(l.x_area)
        .y_label_area_size(l.y_area)
        .build_cartesian_2d(AxisCoord::from(&fig.x), AxisCoord::from(&fig.y))?;

    let fx = |v: &f64| fig.x.label_for(*v);
    let fy = |v: &f64| fig.y.label_for(*v);
    let tick_style = TextStyle::from(font(f.tick)).color(&RGBColor(30, 30, 30));
    let desc_style = TextStyle::from(font(f.label)).color(&RGBColor(10, 10, 10));
    {
        let mut mesh = chart.configure_mesh();
        mesh.bold_line_style(RGBColor(222, 222, 222).stroke_width(1))
            .light_line_style(RGBColor(240, 240, 240).stroke_width(1))
            .axis_style(RGBColor(0, 0, 0).stroke_width(1))
            .label_style(tick_style)
            .axis_desc_style(desc_style)
            .x_label_formatter(&fx)
            .y_label_formatter(&fy)
            .set_all_tick_mark_size(l.tick_len);
        if !fig.x_label.is_empty() {
            mesh.x_desc(fig.x_label.as_str());
        }
        if !fig.y_label.is_empty() {
            mesh.y_desc(fig.y_label.as_str());
        }
        mesh.draw()?;
    }

    chart.draw_series(
        fig.cells
            .iter()
            .map(|&(p, q, c)| Rectangle::new([p, q], color(c).filled())),
    )?;
    for &(p, q, c) in &fig.bands {
        chart.draw_series(std::iter::once(Rectangle::new(
            [p, q],
            color(c).mix(0.16).filled(),
        )))?;
    }
    if !fig.bars.is_empty() {
        let fill = color(fig.bar_color).mix(0.85).filled();
        let edge = color(darker(fig.bar_color, 0.6)).stroke_width(1);
        chart.draw_series(
            fig.bars
                .iter()
                .map(|&(x0, x1, c)| Rectangle::new([(x0, 0.0), (x1, c)], fill)),
        )?;
        chart.draw_series(
            fig.bars
                .iter()
                .map(|&(x0, x1, c)| Rectangle::new([(x0, 0.0), (x1, c)], edge)),
        )?;
    }

    let area = chart.plotting_area().strip_coord_spec();
    let (pw, ph) = area.dim_in_pixel();
    let map = |p: (f64, f64)| chart.backend_coord(&p);
    let (bx, by) = area.get_base_pixel();
    let to_local = |(x, y): (i32, i32)| (x - bx, y - by);
    let dash = (9.0 * s).round() as i32;

    for item in &fig.series {
        if let Some(stroke) = item.style.stroke() {
            for line in &item.lines {
                let px = line.iter().map(|&p| to_local(map(p))).collect();
                draw_line_px(&area, px, stroke, dash)?;
            }
        }
        if let Some(marks) = item.style.marks() {
            let px: Vec<_> = item.markers.iter().map(|&p| to_local(map(p))).collect();
            draw_markers_px(&area, &px, marks)?;
        }
    }

    for &(a, b, c) in &fig.ref_lines {
        let stroke = Stroke {
            color: c,
            width: ((1.5 * s).round() as u32).max(1),
            dashed: true,
        };
        let px = vec![to_local(map(a)), to_local(map(b))];
        draw_line_px(&area, px, stroke, dash)?;
    }

    // Frame around the plotting area (the axes draw the left and bottom edges).
    area.draw(&Rectangle::new(
        [(-1, -1), (pw as i32, ph as i32)],
        RGBColor(0, 0, 0).stroke_width(1),
    ))?;

    for lab in &fig.labels {
        area.draw(&Rectangle::new(
            [
                (lab.x - 3, lab.y - 2),
                (lab.x + lab.w + 3, lab.y + lab.h + 2),
            ],
            WHITE.mix(0.8).filled(),
        ))?;
        area.draw_text(
            &lab.text,
            &TextStyle::from(font(f.note))
                .color(&color(lab.color))
                .pos(Pos::new(HPos::Left, VPos::Top)),
            (lab.x, lab.y),
        )?;
    }

    if let Some(lg) = &fig.legend {
        area.draw(&Rectangle::new(
            [(lg.x, lg.y), (lg.x + lg.w, lg.y + lg.h)],
            WHITE.mix(0.85).filled(),
        ))?;
        area.draw(&Rectangle::new(
            [(lg.x, lg.y), (lg.x + lg.w, lg.y + lg.h)],
            RGBColor(120, 120, 120).stroke_width(1),
        ))?;
        for (i, (name, style)) in lg.entries.iter().enumerate() {
            let cy = lg.y + lg.pad + lg.row_h * i as i32 + lg.row_h / 2;
            let x0 = lg.x + lg.pad;
            let x1 = x0 + lg.sample_w;
            draw_legend_sample(&area, style, (x0, x1), cy, f, dash)?;
            area.draw_text(
                name,
                &text(f.legend, HPos::Left, VPos::Center),
                (x1 + lg.pad, cy),
            )?;
        }
    }
    if let Some(key) = &fig.key {
        key.draw(root, &fig.fonts, fig.layout.width, (by, ph), dash)?;
    }
    Ok((pw, ph))
}

/// Writes `fig` as `dir/stem.svg` and `dir/stem.png`.
pub(crate) fn write_figure(
    fig: &Figure,
    dir: &Path,
    stem: &str,
) -> Result<Vec<PathBuf>, PlotError> {
    std::fs::create_dir_all(dir).map_err(|source| PlotError::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    let size = (fig.layout.width, fig.layout.height);
    let svg_path = dir.join(format!("{stem}.svg"));
    let png_path = dir.join(format!("{stem}.png"));
    let draw_err = |path: &Path| {
        let path = path.to_path_buf();
        move |message: String| PlotError::Draw { path, message }
    };

    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        draw_figure(&root, fig).map_err(draw_err(&svg_path))?;
        root.present()
            .map_err(|e| e.to_string())
            .map_err(draw_err(&svg_path))?;
    }
    std::fs::write(&svg_path, svg).map_err(|source| PlotError::Io {
        path: svg_path.clone(),
        source,
    })?;

    {
        let root = BitMapBackend::new(&png_path, size).into_drawing_area();
        draw_figure(&root, fig).map_err(draw_err(&png_path))?;
        root.present()
            .map_err(|e| e.to_string())
            .map_err(draw_err(&png_path))?;
    }
    Ok(vec![svg_path, png_path])
}
