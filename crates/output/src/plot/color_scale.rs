//! Colour scales: a linear ramp of colour stops over a value range ([`ColorScale`], e.g.
//! [`VIRIDIS`]), used by the grid chart's cells and by the colour bar of its key.

use super::Rgb;

/// A linear colour ramp from `lo` to `hi`.
#[derive(Debug, Clone, PartialEq)]
pub struct ColorScale {
    /// Value of the first stop.
    pub lo: f64,
    /// Value of the last stop.
    pub hi: f64,
    /// Colours, evenly spaced from `lo` to `hi` (at least one); values outside are clamped.
    pub stops: Vec<Rgb>,
    /// Colour-bar label, with units, e.g. "margin \[dB\]".
    pub label: String,
    /// Colour of cells without a value.
    pub missing: Rgb,
    /// Key entry for `missing` (empty = none), e.g. "no coverage".
    pub missing_label: String,
}

/// Nine stops of matplotlib's perceptually uniform "viridis" map (dark blue → yellow).
pub const VIRIDIS: [Rgb; 9] = [
    Rgb(68, 1, 84),
    Rgb(71, 45, 123),
    Rgb(59, 82, 139),
    Rgb(44, 114, 142),
    Rgb(33, 145, 140),
    Rgb(40, 174, 128),
    Rgb(94, 201, 98),
    Rgb(173, 220, 48),
    Rgb(253, 231, 37),
];

impl ColorScale {
    /// [`VIRIDIS`] from `lo` to `hi`; missing values light grey, not in the key.
    pub fn viridis(lo: f64, hi: f64, label: impl Into<String>) -> ColorScale {
        ColorScale {
            lo,
            hi,
            stops: VIRIDIS.to_vec(),
            label: label.into(),
            missing: Rgb(220, 220, 220),
            missing_label: String::new(),
        }
    }

    /// The colour of `v` (clamped to the ramp; `missing` if not finite or without stops).
    pub fn color(&self, v: f64) -> Rgb {
        let n = self.stops.len();
        if !v.is_finite() || n == 0 {
            return self.missing;
        }
        let span = self.hi - self.lo;
        let t = if span.is_finite() && span > 0.0 {
            ((v - self.lo) / span).clamp(0.0, 1.0)
        } else {
            0.5
        };
        if n == 1 {
            return self.stops[0];
        }
        let pos = t * (n - 1) as f64;
        let k = (pos.floor() as usize).min(n - 2);
        let f = pos - k as f64;
        let (a, b) = (self.stops[k], self.stops[k + 1]);
        let mix = |p: u8, q: u8| (f64::from(p) + f * (f64::from(q) - f64::from(p))).round() as u8;
        Rgb(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
    }
}
