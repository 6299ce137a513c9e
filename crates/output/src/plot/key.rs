//! The key of a grid chart, in the margin right of the plot: entries (colour swatches and
//! series samples) from the top of the plot down, then the colour bar of the value scale down to
//! the plot's bottom edge, with ticks and a rotated label.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontTransform;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::color_scale::ColorScale;
use super::font::{font, text_size};
use super::paint::{DrawResult, Fonts, color, draw_legend_sample};
use super::scale::{Ticks, linear_ticks};
use super::{Rgb, SeriesStyle};

/// The sample drawn left of a key entry.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum KeySample {
    /// A filled colour box.
    Swatch(Rgb),
    /// A series' legend sample (line and/or marker).
    Series(SeriesStyle),
}

/// The colour bar with its ticks (chosen for the final bar height).
#[derive(Debug, Clone)]
pub(crate) struct ColorBar {
    scale: ColorScale,
    ticks: Ticks,
}

/// The key (module docs) with its pixel metrics.
#[derive(Debug, Clone)]
pub(crate) struct Key {
    /// Width reserved right of the plot, pixels (including the gaps on both sides).
    pub width: u32,
    entries: Vec<(String, KeySample)>,
    bar: Option<ColorBar>,
    gap: i32,
    pad: i32,
    row_h: i32,
    sample_w: i32,
    bar_w: i32,
    tick_len: i32,
}

fn px(v: f64) -> i32 {
    v.round() as i32
}

fn bar_ticks(scale: &ColorScale, target: usize) -> Ticks {
    let (lo, hi) = bar_range(scale);
    linear_ticks(lo, hi, target, 0.0)
}

/// The scale's range, widened if degenerate.
fn bar_range(scale: &ColorScale) -> (f64, f64) {
    let (lo, hi) = (scale.lo.min(scale.hi), scale.lo.max(scale.hi));
    if hi > lo && lo.is_finite() && hi.is_finite() {
        (lo, hi)
    } else if lo.is_finite() {
        (lo - 0.5, lo + 0.5)
    } else {
        (0.0, 1.0)
    }
}

impl Key {
    /// The key for `entries` and an optional colour bar of `scale`, sized for fonts `f`.
    pub(crate) fn new(
        entries: Vec<(String, KeySample)>,
        scale: Option<&ColorScale>,
        f: &Fonts,
    ) -> Key {
        let s = f.s;
        let (gap, pad) = (px(16.0 * s), px(9.0 * s));
        let (sample_w, bar_w, tick_len) = (px(32.0 * s), px(22.0 * s), px(5.0 * s).max(3));
        let text_w = entries
            .iter()
            .map(|(n, _)| text_size(n, f.legend).0)
            .max()
            .unwrap_or(0) as i32;
        let entries_w = if entries.is_empty() {
            0
        } else {
            sample_w + pad + text_w
        };
        let bar_total = scale.map_or(0, |sc| {
            let tick_w = (2..=8)
                .flat_map(|t| bar_ticks(sc, t).labels)
                .map(|l| text_size(&l, f.tick).0)
                .max()
                .unwrap_or(0) as i32;
            let label_h = text_size(&sc.label, f.label).1 as i32;
            bar_w + tick_len + 4 + tick_w + gap / 2 + label_h
        });
        let right = px(14.0 * s);
        Key {
            width: (gap + entries_w.max(bar_total) + right).max(0) as u32,
            entries,
            bar: scale.map(|sc| ColorBar {
                scale: sc.clone(),
                ticks: bar_ticks(sc, 5),
            }),
            gap,
            pad,
            row_h: px(f.legend * 1.5),
            sample_w,
            bar_w,
            tick_len,
        }
    }

    /// Height of the entry rows (with the gap below them when a bar follows).
    fn entries_h(&self) -> i32 {
        let n = self.entries.len() as i32;
        self.row_h * n + if n > 0 { self.row_h / 2 } else { 0 }
    }

    /// Chooses the colour-bar ticks for a plot `plot_h` pixels high.
    pub(crate) fn fit_bar(&mut self, plot_h: u32, f: &Fonts) {
        let bar_h = (plot_h as i32 - self.entries_h()).max(1);
        let target = ((f64::from(bar_h) / (50.0 * f.s)).round() as usize).clamp(2, 8);
        if let Some(bar) = &mut self.bar {
            bar.ticks = bar_ticks(&bar.scale, target);
        }
    }

    /// Draws the key on `root` (a figure `figure_width_px` wide, fonts `f`) beside the plot
    /// whose area spans the root pixel rows `by..by + ph`.
    pub(crate) fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        f: &Fonts,
        figure_width_px: u32,
        (by, ph): (i32, u32),
        dash: i32,
    ) -> DrawResult<DB::ErrorType> {
        let x0 = figure_width_px as i32 - self.width as i32 + self.gap;
        let x1 = x0 + self.sample_w;
        let ink = RGBColor(20, 20, 20);
        let text = |size: f64, h: HPos| {
            TextStyle::from(font(size))
                .color(&ink)
                .pos(Pos::new(h, VPos::Center))
        };
        for (i, (name, sample)) in self.entries.iter().enumerate() {
            let cy = by + self.row_h * i as i32 + self.row_h / 2;
            match sample {
                KeySample::Swatch(c) => {
                    let h = px(f64::from(self.row_h) * 0.34);
                    let rect = [(x0, cy - h), (x1, cy + h)];
                    root.draw(&Rectangle::new(rect, color(*c).filled()))?;
                    root.draw(&Rectangle::new(rect, RGBColor(90, 90, 90).stroke_width(1)))?;
                }
                KeySample::Series(style) => {
                    draw_legend_sample(root, style, (x0, x1), cy, f, dash)?;
                }
            }
            root.draw_text(name, &text(f.legend, HPos::Left), (x1 + self.pad, cy))?;
        }
        let Some(bar) = &self.bar else {
            return Ok(());
        };
        let top = by + self.entries_h();
        let bottom = by + ph as i32;
        if bottom - top < 2 {
            return Ok(());
        }
        let (lo, hi) = bar_range(&bar.scale);
        let xb = x0 + self.bar_w;
        for y in top..bottom {
            let t = (f64::from(bottom - y) - 0.5) / f64::from(bottom - top);
            let c = bar.scale.color(lo + t * (hi - lo));
            root.draw(&Rectangle::new([(x0, y), (xb, y + 1)], color(c).filled()))?;
        }
        root.draw(&Rectangle::new(
            [(x0, top), (xb, bottom)],
            RGBColor(0, 0, 0).stroke_width(1),
        ))?;
        let mut tick_w = 0;
        for (v, label) in bar.ticks.major.iter().zip(&bar.ticks.labels) {
            let y = bottom - px((v - lo) / (hi - lo) * f64::from(bottom - top));
            root.draw(&PathElement::new(
                vec![(xb, y), (xb + self.tick_len, y)],
                RGBColor(0, 0, 0).stroke_width(1),
            ))?;
            root.draw_text(
                label,
                &text(f.tick, HPos::Left),
                (xb + self.tick_len + 4, y),
            )?;
            tick_w = tick_w.max(text_size(label, f.tick).0 as i32);
        }
        if !bar.scale.label.is_empty() {
            // Shrunk to the bar's height if longer.
            let (label_w, label_h) = text_size(&bar.scale.label, f.label);
            let size = f.label * (f64::from(bottom - top) / f64::from(label_w.max(1))).min(1.0);
            let label_h = (f64::from(label_h) * size / f.label).round() as i32;
            let style = TextStyle::from(font(size))
                .color(&RGBColor(10, 10, 10))
                .transform(FontTransform::Rotate270)
                .pos(Pos::new(HPos::Center, VPos::Center));
            root.draw_text(
                &bar.scale.label,
                &style,
                (
                    xb + self.tick_len + 4 + tick_w + self.gap / 2 + label_h / 2,
                    (top + bottom) / 2,
                ),
            )?;
        }
        Ok(())
    }
}
