//! Pixel primitives shared by the figure, its legend and the key: font sizes for an image
//! size, colours, markers, polylines and legend samples, drawn on any plotters backend.
//!
//! Below both [`super::draw`] (the figure) and [`super::key`] (the grid chart's key), so neither
//! imports the other for these.

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

use super::{Marker, Rgb, SeriesStyle};

/// Font sizes (pixels) scaled to the image size.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Fonts {
    /// Scale factor relative to a 900 × 650 image.
    pub s: f64,
    pub title: f64,
    pub label: f64,
    pub tick: f64,
    pub legend: f64,
    pub note: f64,
}

impl Fonts {
    pub(crate) fn for_size(w: u32, h: u32) -> Fonts {
        let s = ((f64::from(w) * f64::from(h)).sqrt() / (900.0f64 * 650.0).sqrt()).clamp(0.8, 4.0);
        Fonts {
            s,
            title: 24.0 * s,
            label: 19.0 * s,
            tick: 17.0 * s,
            legend: 17.0 * s,
            note: 15.5 * s,
        }
    }
}

/// `c` with every channel scaled by `f`.
pub(crate) fn darker(c: Rgb, f: f64) -> Rgb {
    let m = |v: u8| (f64::from(v) * f).round().clamp(0.0, 255.0) as u8;
    Rgb(m(c.0), m(c.1), m(c.2))
}

/// The plotters colour of `c`.
pub(crate) fn color(c: Rgb) -> RGBColor {
    RGBColor(c.0, c.1, c.2)
}

/// Vertices of a five-pointed star of outer radius `r` about the origin.
fn star(r: f64) -> Vec<(i32, i32)> {
    (0..10)
        .map(|i| {
            let rad = if i % 2 == 0 { r } else { r * 0.45 };
            let a = -std::f64::consts::FRAC_PI_2 + f64::from(i) * std::f64::consts::PI / 5.0;
            (
                (rad * a.cos()).round() as i32,
                (rad * a.sin()).round() as i32,
            )
        })
        .collect()
}

pub(crate) type DrawResult<E> = Result<(), DrawingAreaErrorKind<E>>;

/// How a polyline is stroked.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Stroke {
    pub color: Rgb,
    /// Width in pixels.
    pub width: u32,
    pub dashed: bool,
}

/// How points are marked.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Marks {
    pub color: Rgb,
    /// Size (≈ radius) in pixels.
    pub size: u32,
    pub marker: Marker,
    pub filled: bool,
}

impl SeriesStyle {
    /// The line the style draws through the points, if any.
    pub(crate) fn stroke(&self) -> Option<Stroke> {
        match *self {
            SeriesStyle::Line {
                color,
                width,
                dashed,
            } => Some(Stroke {
                color,
                width,
                dashed,
            }),
            SeriesStyle::Markers { .. } => None,
            SeriesStyle::LineMarkers { color, width, .. } => Some(Stroke {
                color,
                width,
                dashed: false,
            }),
        }
    }

    /// The markers the style puts at the points, if any (over a line they are filled).
    pub(crate) fn marks(&self) -> Option<Marks> {
        match *self {
            SeriesStyle::Line { .. } => None,
            SeriesStyle::Markers {
                color,
                size,
                marker,
                filled,
            } => Some(Marks {
                color,
                size,
                marker,
                filled,
            }),
            SeriesStyle::LineMarkers {
                color,
                size,
                marker,
                ..
            } => Some(Marks {
                color,
                size,
                marker,
                filled: true,
            }),
        }
    }
}

/// Draws markers at pixel positions on a pixel-coordinate area.
pub(crate) fn draw_markers_px<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    pts: &[(i32, i32)],
    marks: Marks,
) -> DrawResult<DB::ErrorType> {
    let (c, filled) = (marks.color, marks.filled);
    let size = marks.size.max(1);
    let s = size as i32;
    let stroke = if size >= 4 { 2 } else { 1 };
    let style = if filled {
        color(c).filled()
    } else {
        color(c).stroke_width(stroke)
    };
    let line_style = color(c).stroke_width(stroke);
    match marks.marker {
        Marker::Circle => {
            for &p in pts {
                area.draw(&Circle::new(p, size, style))?;
            }
        }
        Marker::Cross => {
            for &p in pts {
                area.draw(&Cross::new(p, size, line_style))?;
            }
        }
        Marker::Square => {
            for &(x, y) in pts {
                area.draw(&Rectangle::new([(x - s, y - s), (x + s, y + s)], style))?;
            }
        }
        Marker::Triangle => {
            for &p in pts {
                area.draw(&TriangleMarker::new(p, size + size / 2 + 1, style))?;
            }
        }
        Marker::Star => {
            let shape = star(f64::from(size) * 1.6);
            for &(x, y) in pts {
                let v: Vec<(i32, i32)> = shape.iter().map(|&(dx, dy)| (x + dx, y + dy)).collect();
                if filled {
                    area.draw(&Polygon::new(v.clone(), style))?;
                    // Crisp outline in a darker shade so overlapping stars stay distinct.
                    let mut closed = v;
                    closed.push(closed[0]);
                    area.draw(&PathElement::new(
                        closed,
                        color(darker(c, 0.6)).stroke_width(1),
                    ))?;
                } else {
                    let mut closed = v;
                    closed.push(closed[0]);
                    area.draw(&PathElement::new(closed, line_style))?;
                }
            }
        }
    }
    Ok(())
}

/// Splits a pixel polyline (consecutive duplicates removed) where it turns by more than 100°.
///
/// plotters strokes a path wider than 1 px as one polygon offset from the line, and at a
/// near-reversal the inner offset corner lies far away from the line: a spike out of the plot
/// (plotters issue #549), common where dense data round to back-and-forth pixel steps. Pieces
/// meeting at such a turn are stroked separately; their ends overlap at the shared vertex.
pub(crate) fn split_sharp_turns(mut pts: Vec<(i32, i32)>) -> Vec<Vec<(i32, i32)>> {
    pts.dedup();
    let mut out = Vec::new();
    let mut cur: Vec<(i32, i32)> = Vec::new();
    for k in 0..pts.len() {
        cur.push(pts[k]);
        if k == 0 || k + 1 == pts.len() {
            continue;
        }
        let a = (
            f64::from(pts[k].0 - pts[k - 1].0),
            f64::from(pts[k].1 - pts[k - 1].1),
        );
        let b = (
            f64::from(pts[k + 1].0 - pts[k].0),
            f64::from(pts[k + 1].1 - pts[k].1),
        );
        let dot = a.0 * b.0 + a.1 * b.1;
        // cos(100°) ≈ −0.174
        if dot < -0.174 * a.0.hypot(a.1) * b.0.hypot(b.1) {
            out.push(std::mem::take(&mut cur));
            cur.push(pts[k]);
        }
    }
    if cur.len() >= 2 {
        out.push(cur);
    }
    out
}

/// Draws a polyline in pixel coordinates.
pub(crate) fn draw_line_px<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    pts: Vec<(i32, i32)>,
    stroke: Stroke,
    dash: i32,
) -> DrawResult<DB::ErrorType> {
    let style = color(stroke.color).stroke_width(stroke.width.max(1));
    let pieces = if stroke.width > 1 {
        split_sharp_turns(pts)
    } else {
        vec![pts]
    };
    for piece in pieces {
        if stroke.dashed {
            area.draw(&DashedPathElement::new(piece, dash, dash * 2 / 3, style))?;
        } else {
            area.draw(&PathElement::new(piece, style))?;
        }
    }
    Ok(())
}

/// Draws the legend sample of a series style between `x0` and `x1` at height `cy` (pixels of
/// `area`): its line across, its marker in the middle.
pub(crate) fn draw_legend_sample<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    style: &SeriesStyle,
    (x0, x1): (i32, i32),
    cy: i32,
    f: &Fonts,
    dash: i32,
) -> DrawResult<DB::ErrorType> {
    let stroke = style.stroke();
    if let Some(line) = stroke {
        draw_line_px(area, vec![(x0, cy), (x1, cy)], line, dash / 2 + 2)?;
    }
    if let Some(marks) = style.marks() {
        // A marker on a line may be smaller than a lone one and still be seen.
        let min = if stroke.is_some() { 2 } else { 3 };
        let size = marks.size.clamp(min, (f.legend * 0.4) as u32);
        draw_markers_px(area, &[((x0 + x1) / 2, cy)], Marks { size, ..marks })?;
    }
    Ok(())
}
