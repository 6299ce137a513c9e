//! Tabulated density profile with log-linear interpolation.
//!
//! A [`DensityTable`] holds nodes `(h_i, ρ_i[, T_i])`, `i = 0 … n−1`, `n ≥ 2`, with strictly
//! increasing geometric altitudes `h_i` (m, above the reference sphere), densities `ρ_i > 0`
//! (kg/m³) and optional temperatures `T_i > 0` (K). Inside the table (`h_i ≤ h ≤ h_{i+1}`):
//!
//! ```text
//! ln ρ(h) = ln ρ_i + (h − h_i)/(h_{i+1} − h_i) · (ln ρ_{i+1} − ln ρ_i)
//! T(h)    = T_i    + (h − h_i)/(h_{i+1} − h_i) · (T_{i+1}    − T_i)
//! ```
//!
//! i.e. density is piecewise exponential (exact for an isothermal layer, `ρ ∝ exp(−h/H)`) and
//! temperature piecewise linear. The midpoint density is the geometric mean `√(ρ_i ρ_{i+1})`.
//! Exactly at a node the stored `ρ_i` is returned bit for bit; exactly at the top altitude the top
//! value is returned ("above" means strictly greater). Outside the table the [`RangePolicy`]
//! decides (see [`crate::policy`]); temperature is clamped to the end values.
//!
//! For speed `ln ρ_i` and the per-segment slopes `(ln ρ_{i+1} − ln ρ_i)/(h_{i+1} − h_i)` are
//! stored at construction. The segment is found in O(1) on a uniform grid — detected when every
//! node satisfies `|h_k − (h_0 + k·Δ)| ≤ 10⁻⁹·Δ`, `Δ = (h_{n−1} − h_0)/(n − 1)` — by
//! `i = ⌊(h − h_0)/Δ⌋` corrected by at most one node against the stored altitudes (so the result
//! is bit-identical to a binary search), and otherwise by binary search (`partition_point`).
//! [`Atmosphere::density_kg_m3`] does not allocate on success.

use std::fmt;

use crate::error::AtmosphereError;
use crate::grid::Grid;
use crate::model::Atmosphere;
use crate::policy::{AbovePolicy, BelowPolicy, RangePolicy};
use crate::rows::Rows;

/// Origin name used for tables built from in-memory vectors.
pub const IN_MEMORY_ORIGIN: &str = "in-memory table";

/// Tabulated density (and optionally temperature) versus altitude, log-linearly interpolated.
#[derive(Clone)]
pub struct DensityTable {
    origin: String,
    altitudes_m: Vec<f64>,
    densities_kg_m3: Vec<f64>,
    ln_densities: Vec<f64>,
    /// `d ln ρ / dh` per segment, 1/m (`n − 1` entries).
    slopes_per_m: Vec<f64>,
    temperatures_k: Option<Vec<f64>>,
    grid: Grid,
    bottom_m: f64,
    top_m: f64,
    policy: RangePolicy,
}

impl fmt::Debug for DensityTable {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("DensityTable")
            .field("origin", &self.origin)
            .field("rows", &self.altitudes_m.len())
            .field("bottom_m", &self.bottom_m)
            .field("top_m", &self.top_m)
            .field("uniform_grid", &self.is_uniform_grid())
            .field("has_temperature", &self.temperatures_k.is_some())
            .field("policy", &self.policy)
            .finish()
    }
}

impl DensityTable {
    /// Builds a table from columns (altitude m, density kg/m³, optional temperature K).
    ///
    /// Requires at least 2 rows, equal column lengths, finite values, strictly increasing
    /// altitudes, and positive densities and temperatures. Errors name the row index.
    pub fn new(
        altitudes_m: Vec<f64>,
        densities_kg_m3: Vec<f64>,
        temperatures_k: Option<Vec<f64>>,
        policy: RangePolicy,
    ) -> Result<Self, AtmosphereError> {
        Self::build(
            &Rows::in_memory(IN_MEMORY_ORIGIN),
            altitudes_m,
            densities_kg_m3,
            temperatures_k,
            policy,
        )
    }

    /// Validating constructor shared by all readers.
    pub(crate) fn build(
        rows: &Rows<'_>,
        altitudes_m: Vec<f64>,
        densities_kg_m3: Vec<f64>,
        temperatures_k: Option<Vec<f64>>,
        policy: RangePolicy,
    ) -> Result<Self, AtmosphereError> {
        let origin = rows.origin;
        let n = altitudes_m.len();
        let mismatch = |other: &'static str, other_len: usize| AtmosphereError::LengthMismatch {
            origin: origin.to_owned(),
            altitudes: n,
            other,
            other_len,
        };
        if densities_kg_m3.len() != n {
            return Err(mismatch("density_kg_m3", densities_kg_m3.len()));
        }
        if let Some(t) = &temperatures_k
            && t.len() != n
        {
            return Err(mismatch("temperature_k", t.len()));
        }
        if n < 2 {
            return Err(AtmosphereError::TooFewRows {
                origin: origin.to_owned(),
                rows: n,
            });
        }

        for i in 0..n {
            let (h, rho) = (altitudes_m[i], densities_kg_m3[i]);
            let temp = temperatures_k.as_ref().map(|t| t[i]);
            let non_finite = |column: &'static str, value: f64| rows.non_finite(i, column, value);
            if !h.is_finite() {
                return Err(non_finite("altitude_m", h));
            }
            if !rho.is_finite() {
                return Err(non_finite("density_kg_m3", rho));
            }
            if let Some(t) = temp
                && !t.is_finite()
            {
                return Err(non_finite("temperature_k", t));
            }
            rows.check_increasing(&altitudes_m, i)?;
            if rho <= 0.0 {
                return Err(AtmosphereError::NonPositiveDensity {
                    origin: origin.to_owned(),
                    location: rows.location(i),
                    altitude_m: h,
                    density_kg_m3: rho,
                });
            }
            if let Some(t) = temp
                && t <= 0.0
            {
                return Err(AtmosphereError::NonPositiveTemperature {
                    origin: origin.to_owned(),
                    location: rows.location(i),
                    temperature_k: t,
                });
            }
        }

        let ln_densities: Vec<f64> = densities_kg_m3.iter().map(|r| r.ln()).collect();
        let slopes_per_m = altitudes_m
            .windows(2)
            .zip(ln_densities.windows(2))
            .map(|(h, l)| (l[1] - l[0]) / (h[1] - h[0]))
            .collect();
        let grid = Grid::detect(&altitudes_m);
        Ok(Self {
            origin: origin.to_owned(),
            bottom_m: altitudes_m[0],
            top_m: altitudes_m[n - 1],
            altitudes_m,
            densities_kg_m3,
            ln_densities,
            slopes_per_m,
            temperatures_k,
            grid,
            policy,
        })
    }

    /// Node altitudes, m (strictly increasing).
    pub fn altitudes_m(&self) -> &[f64] {
        &self.altitudes_m
    }

    /// Node densities, kg/m³.
    pub fn densities_kg_m3(&self) -> &[f64] {
        &self.densities_kg_m3
    }

    /// Node temperatures, K, if the table has them.
    pub fn temperatures_k(&self) -> Option<&[f64]> {
        self.temperatures_k.as_deref()
    }

    /// Number of nodes (at least 2).
    pub fn row_count(&self) -> usize {
        self.altitudes_m.len()
    }

    /// Lowest table altitude, m.
    pub fn bottom_altitude_m(&self) -> f64 {
        self.bottom_m
    }

    /// Highest table altitude, m.
    pub fn top_altitude_m(&self) -> f64 {
        self.top_m
    }

    /// Where the table came from (file path, `embedded:<name>` or `in-memory table`).
    pub fn origin(&self) -> &str {
        &self.origin
    }

    /// Whether the O(1) uniform-grid lookup is in use.
    pub fn is_uniform_grid(&self) -> bool {
        matches!(self.grid, Grid::Uniform { .. })
    }

    /// Temperature at `altitude_m`, K: linear interpolation between nodes, clamped to the end
    /// values outside the table. `None` if the table has no temperature column or the altitude
    /// is not finite.
    pub fn temperature_k(&self, altitude_m: f64) -> Option<f64> {
        let t = self.temperatures_k.as_deref()?;
        let h = altitude_m;
        if !h.is_finite() {
            return None;
        }
        let n = t.len();
        if h <= self.bottom_m {
            return t.first().copied();
        }
        if h >= self.top_m {
            return t.last().copied();
        }
        let i = self.grid.segment(&self.altitudes_m, h);
        let (h0, h1) = (self.altitudes_m[i], self.altitudes_m[i + 1]);
        let f = (h - h0) / (h1 - h0);
        debug_assert!(i + 1 < n);
        Some(t[i] + f * (t[i + 1] - t[i]))
    }

    /// The out-of-range policy.
    pub fn policy(&self) -> RangePolicy {
        self.policy
    }

    /// The same table with another out-of-range policy.
    #[must_use]
    pub fn with_policy(mut self, policy: RangePolicy) -> Self {
        self.policy = policy;
        self
    }

    /// A new table on the same grid with `ρ_i' = ρ_i · factor(h_i)` (temperatures unchanged).
    ///
    /// `factor` must be finite and positive at every node; the origin gains a ` (scaled)` suffix.
    pub fn scaled_by(&self, factor: impl Fn(f64) -> f64) -> Result<Self, AtmosphereError> {
        let origin = format!("{} (scaled)", self.origin);
        let mut densities = Vec::with_capacity(self.densities_kg_m3.len());
        for (&h, &rho) in self.altitudes_m.iter().zip(&self.densities_kg_m3) {
            let f = factor(h);
            if !(f.is_finite() && f > 0.0) {
                return Err(AtmosphereError::InvalidScaleFactor {
                    origin,
                    altitude_m: h,
                    factor: f,
                });
            }
            densities.push(rho * f);
        }
        Self::build(
            &Rows::in_memory(&origin),
            self.altitudes_m.clone(),
            densities,
            self.temperatures_k.clone(),
            self.policy,
        )
    }

    fn out_of_range(&self, altitude_m: f64, side: &'static str) -> AtmosphereError {
        AtmosphereError::OutOfRange {
            origin: self.origin.clone(),
            altitude_m,
            side,
            bottom_m: self.bottom_m,
            top_m: self.top_m,
        }
    }

    /// Density with an explicit segment lookup (tests compare the two lookups).
    #[inline]
    fn density_with(&self, h: f64, grid: Grid) -> Result<f64, AtmosphereError> {
        if !h.is_finite() {
            return Err(AtmosphereError::NonFiniteAltitude { altitude_m: h });
        }
        if h > self.top_m {
            return match self.policy.above {
                AbovePolicy::Zero => Ok(0.0),
                AbovePolicy::Clamp => Ok(self.densities_kg_m3[self.densities_kg_m3.len() - 1]),
                AbovePolicy::Error => Err(self.out_of_range(h, "above")),
            };
        }
        if h < self.bottom_m {
            return match self.policy.below {
                BelowPolicy::Clamp => Ok(self.densities_kg_m3[0]),
                BelowPolicy::Extrapolate => {
                    let rho =
                        (self.ln_densities[0] + (h - self.bottom_m) * self.slopes_per_m[0]).exp();
                    if rho.is_finite() {
                        Ok(rho)
                    } else {
                        Err(AtmosphereError::ExtrapolationOverflow {
                            origin: self.origin.clone(),
                            altitude_m: h,
                            bottom_m: self.bottom_m,
                        })
                    }
                }
                BelowPolicy::Error => Err(self.out_of_range(h, "below")),
            };
        }
        if h == self.top_m {
            return Ok(self.densities_kg_m3[self.densities_kg_m3.len() - 1]);
        }
        let i = grid.segment(&self.altitudes_m, h);
        let dh = h - self.altitudes_m[i];
        if dh == 0.0 {
            return Ok(self.densities_kg_m3[i]);
        }
        Ok((self.ln_densities[i] + dh * self.slopes_per_m[i]).exp())
    }
}

impl Atmosphere for DensityTable {
    #[inline]
    fn density_kg_m3(&self, altitude_m: f64) -> Result<f64, AtmosphereError> {
        self.density_with(altitude_m, self.grid)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::assert_contains;

    fn rel(a: f64, b: f64) -> f64 {
        ((a - b) / b).abs()
    }

    fn density(t: &DensityTable, h: f64) -> f64 {
        t.density_kg_m3(h)
            .unwrap_or_else(|e| panic!("density at {h} m failed: {e}"))
    }

    fn table(alts: &[f64], rhos: &[f64], policy: RangePolicy) -> DensityTable {
        DensityTable::new(alts.to_vec(), rhos.to_vec(), None, policy)
            .unwrap_or_else(|e| panic!("table construction failed: {e}"))
    }

    fn err_msg(r: Result<DensityTable, AtmosphereError>) -> String {
        match r {
            Ok(t) => panic!("expected an error, got {t:?}"),
            Err(e) => e.to_string(),
        }
    }

    /// Straightforward reference: linear scan, interpolation by fraction, computed from ρ.
    fn brute_force(alts: &[f64], rhos: &[f64], h: f64) -> f64 {
        let n = alts.len();
        let mut i = 0;
        while i + 2 < n && h >= alts[i + 1] {
            i += 1;
        }
        let f = (h - alts[i]) / (alts[i + 1] - alts[i]);
        (rhos[i].ln() + f * (rhos[i + 1].ln() - rhos[i].ln())).exp()
    }

    const ALTS: [f64; 5] = [0.0, 1000.0, 2000.0, 3000.0, 4000.0];
    const RHOS: [f64; 5] = [2.0e-2, 1.5e-2, 9.0e-3, 7.0e-3, 3.0e-3];

    #[test]
    fn exact_at_nodes_and_geometric_mean_at_midpoints() {
        let t = table(&ALTS, &RHOS, RangePolicy::default());
        for (h, rho) in ALTS.iter().zip(RHOS) {
            let got = density(&t, *h);
            assert_eq!(got, rho, "at node {h} m: expected {rho}, got {got}");
        }
        for i in 0..ALTS.len() - 1 {
            let h = 0.5 * (ALTS[i] + ALTS[i + 1]);
            let expected = (RHOS[i] * RHOS[i + 1]).sqrt();
            let got = density(&t, h);
            assert!(
                rel(got, expected) < 1e-14,
                "at midpoint {h} m: expected {expected}, got {got}"
            );
        }
    }

    #[test]
    fn reproduces_an_exponential_profile_between_nodes() {
        let (rho0, scale_height) = (1.2e-2, 11_100.0);
        let exact = |h: f64| rho0 * (-h / scale_height).exp();
        let alts: Vec<f64> = (0..=200).map(|k| f64::from(k) * 1000.0).collect();
        let rhos: Vec<f64> = alts.iter().map(|&h| exact(h)).collect();
        let t = table(&alts, &rhos, RangePolicy::default());
        assert!(t.is_uniform_grid(), "expected a uniform grid");
        for k in 0..20_000 {
            let h = f64::from(k) * 10.0 + 3.7;
            let (expected, got) = (exact(h), density(&t, h));
            assert!(
                rel(got, expected) < 1e-12,
                "at {h} m: expected {expected}, got {got} (rel {})",
                rel(got, expected)
            );
        }
    }

    #[test]
    fn uniform_fast_path_equals_binary_search_and_brute_force() {
        let alts: Vec<f64> = (0..=100).map(|k| f64::from(k) * 500.0).collect();
        let rhos: Vec<f64> = alts
            .iter()
            .enumerate()
            .map(|(k, &h)| 1.5e-2 * (-h / 9000.0).exp() * (1.0 + 0.03 * (k as f64).sin()))
            .collect();
        let uniform = table(&alts, &rhos, RangePolicy::default());
        assert!(uniform.is_uniform_grid(), "expected uniform grid");

        let mut perturbed_alts = alts.clone();
        perturbed_alts[37] += 0.25;
        let non_uniform = table(&perturbed_alts, &rhos, RangePolicy::default());
        assert!(
            !non_uniform.is_uniform_grid(),
            "expected non-uniform grid after perturbing one node"
        );

        let top = alts[alts.len() - 1];
        let mut queries: Vec<f64> = (0..=50_000)
            .map(|k| f64::from(k) * top / 50_000.0)
            .collect();
        queries.extend(alts.iter().copied());
        queries.extend(perturbed_alts.iter().copied());
        queries.extend(alts.iter().flat_map(|&h| [h - 1e-9, h + 1e-9]));
        queries.retain(|&h| (0.0..=top).contains(&h));

        for &h in &queries {
            let fast = density(&uniform, h);
            let slow = uniform
                .density_with(h, Grid::NonUniform)
                .unwrap_or_else(|e| panic!("binary path failed at {h}: {e}"));
            assert_eq!(
                fast.to_bits(),
                slow.to_bits(),
                "at {h} m: binary search gives {slow}, uniform path gives {fast}"
            );
            for (t, a) in [(&uniform, &alts), (&non_uniform, &perturbed_alts)] {
                let expected = brute_force(a, &rhos, h);
                let got = density(t, h);
                assert!(
                    rel(got, expected) < 1e-13,
                    "at {h} m ({}): brute force gives {expected}, table gives {got}",
                    if t.is_uniform_grid() {
                        "uniform"
                    } else {
                        "non-uniform"
                    }
                );
            }
        }
    }

    #[test]
    fn range_policies_at_and_beyond_both_ends() {
        use AbovePolicy as A;
        use BelowPolicy as B;
        let extrapolated = (RHOS[0].ln() - 0.5 * (RHOS[1].ln() - RHOS[0].ln())).exp();
        /// (above, below, query altitude m, density and relative tolerance, or message parts).
        type Case = (A, B, f64, Result<(f64, f64), &'static [&'static str]>);
        let cases: [Case; 11] = [
            (A::Zero, B::Clamp, 4001.0, Ok((0.0, 0.0))),
            (A::Zero, B::Clamp, 4000.0, Ok((RHOS[4], 0.0))),
            (A::Clamp, B::Clamp, 4000.0 + 1.0e6, Ok((RHOS[4], 0.0))),
            (A::Error, B::Clamp, 4000.0, Ok((RHOS[4], 0.0))),
            (
                A::Error,
                B::Clamp,
                4001.0,
                Err(&["4001", "above", "[0, 4000]"]),
            ),
            (A::Zero, B::Clamp, -500.0, Ok((RHOS[0], 0.0))),
            (A::Zero, B::Extrapolate, -500.0, Ok((extrapolated, 1e-14))),
            (A::Zero, B::Extrapolate, 0.0, Ok((RHOS[0], 0.0))),
            (
                A::Zero,
                B::Extrapolate,
                -1.0e300,
                Err(&["non-finite", "below its bottom"]),
            ),
            (A::Zero, B::Error, 0.0, Ok((RHOS[0], 0.0))),
            (
                A::Zero,
                B::Error,
                -1.0,
                Err(&["-1 m", "below", "[0, 4000]"]),
            ),
        ];
        for (above, below, h, want) in cases {
            let t = table(&ALTS, &RHOS, RangePolicy::new(above, below));
            match (t.density_kg_m3(h), want) {
                (Ok(got), Ok((expected, tolerance))) => assert!(
                    got == expected || rel(got, expected) < tolerance,
                    "{above:?}/{below:?} at {h} m: expected {expected}, got {got}"
                ),
                (Err(e), Err(parts)) => assert_contains(&e.to_string(), parts),
                (got, want) => {
                    panic!("{above:?}/{below:?} at {h} m: expected {want:?}, got {got:?}")
                }
            }
        }
    }

    #[test]
    fn non_finite_queries_are_errors() {
        let t = table(&ALTS, &RHOS, RangePolicy::default());
        for h in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            match t.density_kg_m3(h) {
                Ok(v) => panic!("query {h}: expected an error, got {v}"),
                Err(e) => assert_contains(&e.to_string(), &["not a finite number"]),
            }
        }
    }

    #[test]
    fn construction_errors_name_the_row() {
        let p = RangePolicy::default();
        let msg = err_msg(DensityTable::new(vec![0.0], vec![1.0], None, p));
        assert_contains(&msg, &["at least 2", "found 1"]);

        let msg = err_msg(DensityTable::new(vec![0.0, 1.0], vec![1.0], None, p));
        assert_contains(&msg, &["2 altitudes", "1 values", "density_kg_m3"]);

        let msg = err_msg(DensityTable::new(
            vec![0.0, 1.0],
            vec![1.0, 0.5],
            Some(vec![200.0]),
            p,
        ));
        assert_contains(&msg, &["temperature_k"]);

        let msg = err_msg(DensityTable::new(
            vec![0.0, 10.0, 10.0],
            vec![1.0, 0.5, 0.2],
            None,
            p,
        ));
        assert_contains(
            &msg,
            &[
                "row index 2",
                "altitude 10 m",
                "previous row's altitude 10 m",
            ],
        );

        let msg = err_msg(DensityTable::new(
            vec![0.0, 10.0, 5.0],
            vec![1.0, 0.5, 0.2],
            None,
            p,
        ));
        assert_contains(&msg, &["row index 2", "5 m", "10 m", "strictly increasing"]);

        let msg = err_msg(DensityTable::new(vec![0.0, 10.0], vec![1.0, 0.0], None, p));
        assert_contains(&msg, &["row index 1", "density 0", "> 0", "ln rho"]);

        let msg = err_msg(DensityTable::new(vec![0.0, 10.0], vec![-1.0, 0.5], None, p));
        assert_contains(&msg, &["row index 0", "density -1"]);

        let msg = err_msg(DensityTable::new(
            vec![0.0, f64::NAN],
            vec![1.0, 0.5],
            None,
            p,
        ));
        assert_contains(&msg, &["row index 1", "`altitude_m` is NaN", "finite"]);

        let msg = err_msg(DensityTable::new(
            vec![0.0, 1.0],
            vec![1.0, f64::INFINITY],
            None,
            p,
        ));
        assert_contains(&msg, &["row index 1", "`density_kg_m3` is inf"]);

        let msg = err_msg(DensityTable::new(
            vec![0.0, 1.0],
            vec![1.0, 0.5],
            Some(vec![200.0, f64::NAN]),
            p,
        ));
        assert_contains(&msg, &["row index 1", "`temperature_k` is NaN"]);

        let msg = err_msg(DensityTable::new(
            vec![0.0, 1.0],
            vec![1.0, 0.5],
            Some(vec![200.0, -3.0]),
            p,
        ));
        assert_contains(&msg, &["row index 1", "temperature -3 K"]);
    }

    #[test]
    fn temperature_is_linear_and_clamped() {
        let t = DensityTable::new(
            vec![0.0, 1000.0, 3000.0],
            vec![1.0e-2, 5.0e-3, 1.0e-3],
            Some(vec![210.0, 200.0, 180.0]),
            RangePolicy::default(),
        )
        .unwrap_or_else(|e| panic!("{e}"));
        for (h, expected) in [
            (-10.0, 210.0),
            (0.0, 210.0),
            (500.0, 205.0),
            (1000.0, 200.0),
            (2000.0, 190.0),
            (3000.0, 180.0),
            (1.0e6, 180.0),
        ] {
            let got = t.temperature_k(h);
            assert_eq!(
                got,
                Some(expected),
                "T({h}): expected {expected}, got {got:?}"
            );
        }
        let got = t.temperature_k(f64::NAN);
        assert_eq!(got, None, "T(NaN): expected None, got {got:?}");
        let no_temp = table(&ALTS, &RHOS, RangePolicy::default());
        let got = no_temp.temperature_k(100.0);
        assert_eq!(
            got, None,
            "no temperature column: expected None, got {got:?}"
        );
    }

    #[test]
    fn scaled_by_multiplies_nodes_and_keeps_grid() {
        let t = table(&ALTS, &RHOS, RangePolicy::STRICT);
        let s = t
            .scaled_by(|h| 1.0 + h / 4000.0)
            .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(s.altitudes_m(), t.altitudes_m(), "grid changed");
        assert_eq!(s.policy(), RangePolicy::STRICT, "policy changed");
        for (i, &h) in ALTS.iter().enumerate() {
            let expected = RHOS[i] * (1.0 + h / 4000.0);
            let got = s.densities_kg_m3()[i];
            assert_eq!(got, expected, "node {h} m: expected {expected}, got {got}");
        }
        for bad in [0.0, -1.0, f64::NAN] {
            match t.scaled_by(|_| bad) {
                Ok(_) => panic!("factor {bad}: expected an error"),
                Err(e) => assert_contains(&e.to_string(), &["factor", "altitude 0 m", "> 0"]),
            }
        }
    }

    #[test]
    fn policy_accessors() {
        let t = table(&ALTS, &RHOS, RangePolicy::default());
        assert_eq!(t.policy(), RangePolicy::default(), "default policy");
        let t = t.with_policy(RangePolicy::STRICT);
        assert_eq!(t.policy(), RangePolicy::STRICT, "with_policy");
        assert_eq!(t.bottom_altitude_m(), 0.0, "bottom");
        assert_eq!(t.top_altitude_m(), 4000.0, "top");
        assert_eq!(t.row_count(), 5, "rows");
        let dbg = format!("{t:?}");
        assert_contains(&dbg, &["in-memory table", "rows: 5"]);
    }
}
