//! Gates maneuver-execution-error model with the Phoenix values of Raofi, Table 2.
//!
//! # Sources
//!
//! * C. R. Gates, *A Simplified Model of Midcourse Maneuver Execution Errors*, JPL Technical
//!   Report 32-504 (1963): four independent, zero-mean Gaussian error sources — a fixed and a
//!   proportional (to |ΔV|) magnitude error along the burn, and a fixed and a proportional
//!   pointing error across it.
//! * Raofi, Phoenix 2007 flight path control analysis, Table 2 (maneuver execution errors,
//!   all 3σ):
//!
//!   | source | 3σ value |
//!   |---|---|
//!   | fixed magnitude `f_m` | 0.02 m/s |
//!   | proportional magnitude `p_m` | 2 % of \|ΔV\| |
//!   | fixed pointing `f_p` | 0.003 m/s per transverse axis |
//!   | proportional pointing `p_p` ("total") | 2 % for 0.04 < dV < 0.3; (8/1.2 · dV) % for 0.3 < dV < 1.5; 10 % for 1.5 < dV < 5; (−8/15 · dV + 12.667) % for 5 < dV < 20; 2 % above 20 (dV in m/s) |
//!
//! # Interpretations made here
//!
//! * **Proportional pointing as knots.** The band formula is exactly the piecewise-linear
//!   interpolation through the knots (0.3, 2), (1.5, 10), (5, 10), (20, 2) ([dV m/s, %]);
//!   the model stores these knots ([`GatesModel::proportional_pointing_knots`], editable)
//!   and interpolates linearly between them, holding the first/last percent constant
//!   outside (so 2 % also below the paper's lowest band edge 0.04 m/s, where the table is
//!   silent). The paper's constant 12.667 is a rounded 38/3, so at 20 m/s its formula gives
//!   2.00033 % where the knot gives 2 % (and 7.33367 % vs 7.33333 % at 10 m/s).
//! * **Fixed magnitude above 5 m/s.** The table carries a "*" in the fixed-magnitude column
//!   above 5 m/s whose footnote is lost; this model keeps 0.02 m/s for every |ΔV|.
//! * **Pointing, [`PointingInterpretation`].** `total-split` (default): the "total"
//!   proportional pointing 3σ value p_p·|ΔV| is the RSS over the two transverse axes, so
//!   each axis gets p_p·|ΔV|/√2. `per-axis`: each transverse axis gets p_p·|ΔV|. The fixed
//!   pointing `f_p` is per axis in both cases.
//!
//! # Model
//!
//! Maneuver frame: ẑ = ΔV/|ΔV|. The helper axis **a** is the inertial unit axis least
//! aligned with ẑ (smallest |ẑᵢ|; the first such axis on ties), so |a·ẑ| ≤ 1/√3 and the
//! construction is well-conditioned for every direction; x̂ = (a − (a·ẑ)ẑ)/|a − (a·ẑ)ẑ|,
//! ŷ = ẑ × x̂ (right-handed x̂, ŷ, ẑ). The covariance does not depend on this choice.
//!
//! 1σ values (the 3σ table entries combined by RSS and divided by 3):
//!
//! ```text
//! σ_m = sqrt(f_m² + (p_m |ΔV|)²) / 3                       (along ẑ)
//! σ_p = sqrt(f_p² + (p_p(|ΔV|) |ΔV| s)²) / 3               (each of x̂, ŷ)
//! s   = 1/√2 (total-split) or 1 (per-axis)
//! ```
//!
//! with p_m, p_p as fractions (percent / 100). The executed maneuver is ΔV + e,
//!
//! ```text
//! e = σ_m n_z ẑ + σ_p (n_x x̂ + n_y ŷ),     n_x, n_y, n_z ~ N(0, 1) independent,
//! C = E[e eᵀ] = σ_m² ẑẑᵀ + σ_p² (I − ẑẑᵀ)   (inertial frame).
//! ```
//!
//! A zero commanded ΔV is not executed, so it has no error: [`GatesModel::covariance`] and
//! [`GatesModel::error`] return zero and [`GatesModel::sample`] returns the zero vector
//! for |ΔV| = 0 (it still consumes its three normals, keeping streams aligned).
//! [`GatesModel::sigmas_1sigma`] is the plain formula.

use marsnet_scenario::{Checks, Invalid, Rule, check_field};
use marsnet_stats::TrialStream;
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

/// How the "total" proportional pointing 3σ value of Raofi Table 2 is split over the two
/// transverse axes of the maneuver frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum PointingInterpretation {
    /// `total-split`: p_p·|ΔV| is the RSS over both transverse axes, each axis gets
    /// p_p·|ΔV|/√2 (3σ).
    #[default]
    TotalSplit,
    /// `per-axis`: each transverse axis gets p_p·|ΔV| (3σ).
    PerAxis,
}

/// The Gates execution-error model (3σ inputs; defaults are Raofi Table 2). See the
/// [module docs](self) for the equations.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GatesModel {
    /// Fixed magnitude error f_m, 3σ, m/s (all |ΔV|).
    pub fixed_magnitude_3sigma_m_s: f64,
    /// Proportional magnitude error p_m, 3σ, percent of |ΔV|.
    pub proportional_magnitude_3sigma_percent: f64,
    /// Fixed pointing error f_p, 3σ, m/s per transverse axis.
    pub fixed_pointing_3sigma_m_s: f64,
    /// Proportional pointing error p_p("total"), 3σ, as knots `[dV m/s, percent]` with dV
    /// strictly increasing; linear in between, constant outside.
    pub proportional_pointing_knots: Vec<[f64; 2]>,
    /// How the total proportional pointing is split over the transverse axes.
    pub pointing: PointingInterpretation,
}

impl Default for GatesModel {
    /// Raofi Table 2.
    fn default() -> Self {
        Self {
            fixed_magnitude_3sigma_m_s: 0.02,
            proportional_magnitude_3sigma_percent: 2.0,
            fixed_pointing_3sigma_m_s: 0.003,
            proportional_pointing_knots: vec![[0.3, 2.0], [1.5, 10.0], [5.0, 10.0], [20.0, 2.0]],
            pointing: PointingInterpretation::TotalSplit,
        }
    }
}

/// Unit transverse axes (x̂, ŷ) completing the unit vector `z` (see the module docs).
fn transverse_axes(z: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let mut k = 0;
    for i in 1..3 {
        if z[i].abs() < z[k].abs() {
            k = i;
        }
    }
    let mut a = Vector3::zeros();
    a[k] = 1.0;
    let x = (a - z * z[k]).normalize();
    let y = z.cross(&x);
    (x, y)
}

impl GatesModel {
    /// Proportional pointing error p_p("total"), 3σ, percent, at |ΔV| = `dv_m_s`: linear
    /// interpolation in the knots, constant outside them. NaN when there are no knots
    /// ([`validate`](Self::validate) rejects that).
    pub fn proportional_pointing_3sigma_percent(&self, dv_m_s: f64) -> f64 {
        let k = &self.proportional_pointing_knots;
        let (Some(first), Some(last)) = (k.first(), k.last()) else {
            return f64::NAN;
        };
        if dv_m_s <= first[0] {
            return first[1];
        }
        if dv_m_s >= last[0] {
            return last[1];
        }
        for w in k.windows(2) {
            let ([x0, y0], [x1, y1]) = (w[0], w[1]);
            if dv_m_s <= x1 {
                return y0 + (y1 - y0) * (dv_m_s - x0) / (x1 - x0);
            }
        }
        // Only reachable with NaN input or unsorted knots.
        f64::NAN
    }

    /// 1σ errors `(σ_m along the burn, σ_p per transverse axis)`, m/s, at |ΔV| = `dv_m_s`
    /// (the formula; it does not special-case |ΔV| = 0).
    pub fn sigmas_1sigma(&self, dv_m_s: f64) -> (f64, f64) {
        let dv = dv_m_s.abs();
        let prop_m = self.proportional_magnitude_3sigma_percent / 100.0 * dv;
        let sigma_m = self.fixed_magnitude_3sigma_m_s.hypot(prop_m) / 3.0;
        let s = match self.pointing {
            PointingInterpretation::TotalSplit => std::f64::consts::FRAC_1_SQRT_2,
            PointingInterpretation::PerAxis => 1.0,
        };
        let prop_p = self.proportional_pointing_3sigma_percent(dv) / 100.0 * dv * s;
        let sigma_p = self.fixed_pointing_3sigma_m_s.hypot(prop_p) / 3.0;
        (sigma_m, sigma_p)
    }

    /// Inertial-frame covariance C = σ_m² ẑẑᵀ + σ_p² (I − ẑẑᵀ) of the execution error of
    /// the commanded `dv` (m/s), m²/s²; zero for |ΔV| = 0.
    pub fn covariance(&self, dv: &Vector3<f64>) -> Matrix3<f64> {
        let n = dv.norm();
        if n == 0.0 {
            return Matrix3::zeros();
        }
        let z = dv / n;
        let (sm, sp) = self.sigmas_1sigma(n);
        let zz = z * z.transpose();
        zz * (sm * sm) + (Matrix3::identity() - zz) * (sp * sp)
    }

    /// Execution error e = σ_m n_z ẑ + σ_p (n_x x̂ + n_y ŷ), m/s, of the commanded `dv`
    /// given three standard normals `[n_x, n_y, n_z]`; zero for |ΔV| = 0.
    pub fn error(&self, dv: &Vector3<f64>, normals: [f64; 3]) -> Vector3<f64> {
        let n = dv.norm();
        if n == 0.0 {
            return Vector3::zeros();
        }
        let z = dv / n;
        let (x, y) = transverse_axes(&z);
        let (sm, sp) = self.sigmas_1sigma(n);
        z * (sm * normals[2]) + (x * normals[0] + y * normals[1]) * sp
    }

    /// Executed ΔV = `dv` + e, m/s, drawing n_x, n_y, n_z (in that order) by
    /// [`TrialStream::standard_normal`]. For |ΔV| = 0 returns zero, but still draws the
    /// three normals, so the stream position after a maneuver never depends on its size.
    pub fn sample(&self, dv: &Vector3<f64>, stream: &mut TrialStream) -> Vector3<f64> {
        let nx = stream.standard_normal();
        let ny = stream.standard_normal();
        let nz = stream.standard_normal();
        dv + self.error(dv, [nx, ny, nz])
    }

    /// Appends every problem to `out`, keys `{prefix}.<field>` (knots:
    /// `{prefix}.proportional_pointing_knots` or `…knots[i]`). Requires finite non-negative
    /// 3σ values and at least one knot, each with dV ≥ 0 strictly increasing and a finite
    /// percent ≥ 0.
    pub fn validate(&self, prefix: &str, out: &mut Vec<Invalid>) {
        let mut c = Checks::at(out, prefix);
        let sigma = Rule::non_negative("finite and >= 0");
        check_field!(c, self.fixed_magnitude_3sigma_m_s, sigma);
        check_field!(c, self.proportional_magnitude_3sigma_percent, sigma);
        check_field!(c, self.fixed_pointing_3sigma_m_s, sigma);
        let knots = &self.proportional_pointing_knots;
        if knots.is_empty() {
            let message = "must hold at least one [dv_m_s, percent] knot";
            c.push("proportional_pointing_knots", message);
            return;
        }
        for (i, &[dv, pct]) in knots.iter().enumerate() {
            let k = format!("proportional_pointing_knots[{i}]");
            match i.checked_sub(1).map(|j| knots[j][0]) {
                Some(prev) => {
                    let allowed = format!("a finite dv_m_s > the previous knot's {prev}");
                    c.require(&k, dv, dv > prev, &allowed);
                }
                None => c.require(&k, dv, dv >= 0.0, "a finite dv_m_s >= 0"),
            }
            c.require(&k, pct, pct >= 0.0, "a finite percent >= 0");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use marsnet_validation::{Check, Tolerance, verify};
    use nalgebra::SymmetricEigen;

    /// Raofi Table 2, proportional pointing ("total") band formula, written out.
    fn paper_band_percent(dv: f64) -> f64 {
        if dv <= 0.3 {
            2.0
        } else if dv <= 1.5 {
            8.0 / 1.2 * dv
        } else if dv <= 5.0 {
            10.0
        } else if dv <= 20.0 {
            -8.0 / 15.0 * dv + 12.667
        } else {
            2.0
        }
    }

    #[test]
    fn paper_table2_pointing_band_values() {
        let m = GatesModel::default();
        // (dV, expected percent from the band formula, tolerance)
        let cases = [
            (0.1, 2.0, 1e-12),
            (0.3, 2.0, 1e-12),
            (1.0, 8.0 / 1.2 * 1.0, 1e-12),
            (1.5, 10.0, 1e-12),
            (3.0, 10.0, 1e-12),
            (5.0, 10.0, 1e-12),
            // 12.667 is the paper's rounding of 38/3: 1e-3 tolerance on this band.
            (10.0, -8.0 / 15.0 * 10.0 + 12.667, 1e-3),
            (20.0, 2.0, 1e-12),
            (30.0, 2.0, 1e-12),
        ];
        let check = |case: String, truth, expected, got, tol| Check {
            test: "paper_table2_pointing_band_values",
            case,
            truth,
            unit: "%",
            expected,
            got,
            tolerance: Tolerance::Abs(tol),
            decimals: 6,
        };
        let mut checks = Vec::new();
        for (dv, expected, tol) in cases {
            let got = m.proportional_pointing_3sigma_percent(dv);
            println!("dV = {dv:>5} m/s: expected {expected:.6} %, got {got:.6} % (tol {tol:e})");
            checks.push(check(
                format!("3σ proportional pointing at {dv} m/s"),
                "Raofi Table 2 band formula",
                expected,
                got,
                tol,
            ));
        }
        // At 20 m/s the paper's formula gives 2.00033 %, the knot gives 2 %.
        let f20 = -8.0 / 15.0 * 20.0 + 12.667;
        let got = m.proportional_pointing_3sigma_percent(20.0);
        println!("dV = 20 m/s: paper formula {f20:.6} %, knot interpolation {got:.6} % (tol 1e-3)");
        checks.push(check(
            "3σ proportional pointing at 20 m/s, the paper's formula".into(),
            "Raofi Table 2 formula (12.667 rounded)",
            f20,
            got,
            1e-3,
        ));
        // Band interiors on a fine grid, 0.04 .. 40 m/s.
        let mut worst: f64 = 0.0;
        for i in 0..=4000 {
            let dv = 0.04 + i as f64 * 0.01;
            worst = worst
                .max((m.proportional_pointing_3sigma_percent(dv) - paper_band_percent(dv)).abs());
        }
        println!("grid 0.04..40.04 m/s: worst |knots - band formula| = {worst:.2e} % (tol 1e-3)");
        checks.push(check(
            "worst difference of the knots from the band formula, 0.04…40.04 m/s".into(),
            "Raofi Table 2 band formula",
            0.0,
            worst,
            1e-3,
        ));
        verify(&checks);
    }

    /// Sample statistics of the execution error of `dv`: 1e5 draws, draw `i` from
    /// `TrialStream::new(seed, i)`. Compared in the maneuver frame (x̂, ŷ, ẑ), where the
    /// model's components are independent, against `covariance()` rotated into that frame.
    /// Returns the worst relative variance deviation and the harness checks of the mean,
    /// the variances and the correlations.
    fn check_sampling(model: &GatesModel, dv: Vector3<f64>, seed: u64) -> (f64, Vec<Check>) {
        const N: u64 = 100_000;
        let nf = N as f64;
        let n_dv = dv.norm();
        let z = dv / n_dv;
        let (x, y) = transverse_axes(&z);
        let r = Matrix3::from_columns(&[x, y, z]);
        // The model covariance in the maneuver frame: diagonal (sigma_p^2, sigma_p^2, sigma_m^2).
        let c_frame = r.transpose() * model.covariance(&dv) * r;
        let (sm, sp) = model.sigmas_1sigma(n_dv);
        for (k, s) in [sp, sp, sm].into_iter().enumerate() {
            assert!((c_frame[(k, k)] - s * s).abs() <= 1e-12 * s * s);
            for j in 0..3 {
                if j != k {
                    assert!(c_frame[(k, j)].abs() <= 1e-15 * c_frame.max());
                }
            }
        }
        let mut sum_exec = Vector3::<f64>::zeros();
        let mut frame = Vec::with_capacity(N as usize);
        for i in 0..N {
            let mut s = TrialStream::new(seed, i);
            let exec = model.sample(&dv, &mut s);
            sum_exec += exec;
            let e = exec - dv;
            frame.push([e.dot(&x), e.dot(&y), e.dot(&z)]);
        }
        let mean_exec = sum_exec / nf;
        let mut mean = [0.0; 3];
        for e in &frame {
            for k in 0..3 {
                mean[k] += e[k] / nf;
            }
        }
        let mut cov = [[0.0; 3]; 3];
        for e in &frame {
            for a in 0..3 {
                for b in 0..3 {
                    cov[a][b] += (e[a] - mean[a]) * (e[b] - mean[b]) / (nf - 1.0);
                }
            }
        }
        println!(
            "|dV| = {n_dv} m/s, {:?}, seed {seed}: sigma_m = {sm:.6e}, sigma_p = {sp:.6e} m/s",
            model.pointing
        );
        // (a) Spec acceptance: |mean(executed) - dV| within 1 % of |dV|.
        let dmean = (mean_exec - dv).norm();
        println!(
            "  mean: |mean(exec) - dV| = {dmean:.3e} m/s, expected <= 1 % |dV| = {:.3e}",
            0.01 * n_dv
        );
        let case = |what: String| format!("ΔV {n_dv:.1} m/s, {:?}: {what}", model.pointing);
        let check = |case, unit, expected: f64, got, tolerance, scale: f64| Check {
            test: "sampling_1e5_draws_mean_and_covariance_within_1_percent",
            case,
            truth: "the Gates model's covariance (1e5 draws)",
            unit,
            expected,
            got,
            tolerance,
            decimals: significant_decimals(scale),
        };
        let mut checks = vec![check(
            case("‖mean(executed) − ΔV‖".into()),
            "m/s",
            0.0,
            dmean,
            Tolerance::Abs(0.01 * n_dv),
            0.01 * n_dv,
        )];
        // (b) Sharper: each maneuver-frame component of the mean error within 4 standard
        // errors sigma_k / sqrt(N) (1 % of |dV| is 30..3000 SE here, so (a) alone is weak).
        for k in 0..3 {
            let se = c_frame[(k, k)].sqrt() / nf.sqrt();
            println!(
                "  mean[{}]: expected 0 +- {:.3e} (4 SE), got {:+.3e} ({:+.2} SE)",
                ["x", "y", "z"][k],
                4.0 * se,
                mean[k],
                mean[k] / se
            );
            assert!(mean[k].abs() <= 4.0 * se);
        }
        // (c) Spec acceptance: variances within 1 % relative. The SE of a variance estimate
        // is sqrt(2/N) = 0.45 %, so 1 % is 2.2 SE per component.
        let mut worst: f64 = 0.0;
        for k in 0..3 {
            let expected = c_frame[(k, k)];
            let rel = cov[k][k] / expected - 1.0;
            worst = worst.max(rel.abs());
            checks.push(check(
                case(format!("var[{}]", ["x", "y", "z"][k])),
                "m²/s²",
                expected,
                cov[k][k],
                Tolerance::Rel(0.01),
                expected,
            ));
            println!(
                "  var[{}]: expected {expected:.6e}, got {:.6e}, rel {:+.3} % ({:+.2} SE)",
                ["x", "y", "z"][k],
                cov[k][k],
                100.0 * rel,
                rel / (2.0 / nf).sqrt()
            );
        }
        // (d) Correlations within 0.01 absolute (SE 1/sqrt(N) = 0.0032).
        for (a, b) in [(0, 1), (0, 2), (1, 2)] {
            let rho = cov[a][b] / (cov[a][a] * cov[b][b]).sqrt();
            println!(
                "  corr[{}{}]: expected 0 +- 0.01, got {rho:+.5}",
                ["x", "y", "z"][a],
                ["x", "y", "z"][b]
            );
            checks.push(check(
                case(format!(
                    "corr[{}{}]",
                    ["x", "y", "z"][a],
                    ["x", "y", "z"][b]
                )),
                "",
                0.0,
                rho,
                Tolerance::Abs(0.01),
                0.01,
            ));
        }
        println!(
            "  worst variance deviation {:.3} % (expected <= 1 %)",
            100.0 * worst
        );
        (worst, checks)
    }

    /// Decimals that show four significant digits of a value of size `scale`.
    fn significant_decimals(scale: f64) -> usize {
        (3.0 - scale.abs().log10().floor()).max(0.0) as usize
    }

    #[test]
    fn sampling_1e5_draws_mean_and_covariance_within_1_percent() {
        // One fixed seed for every case (common random numbers, draw i from stream
        // (SEED, i)): the maneuver-frame errors divided by their sigmas are then the same
        // normals in every case, so the variance ratios repeat across cases by design.
        const SEED: u64 = 2007;
        let dvs = [
            Vector3::new(1.0, -2.0, 0.5).normalize() * 0.2,
            Vector3::new(0.3, 0.4, -1.2).normalize() * 3.0,
            Vector3::new(-12.0, 0.0, 0.0),
            Vector3::new(2.0, 1.0, 3.0).normalize() * 40.0,
        ];
        let mut worst: f64 = 0.0;
        let mut checks = Vec::new();
        for pointing in [
            PointingInterpretation::TotalSplit,
            PointingInterpretation::PerAxis,
        ] {
            let model = GatesModel {
                pointing,
                ..GatesModel::default()
            };
            for dv in dvs {
                let (w, c) = check_sampling(&model, dv, SEED);
                worst = worst.max(w);
                checks.extend(c);
            }
        }
        println!("all cases: worst variance deviation {:.3} %", 100.0 * worst);
        verify(&checks);
    }

    #[test]
    fn frame_error_and_covariance_well_defined_for_every_direction() {
        let m = GatesModel::default();
        let mut dirs = Vec::new();
        for k in 0..3 {
            for sign in [1.0, -1.0] {
                let mut d = Vector3::zeros();
                d[k] = sign;
                dirs.push(d);
            }
        }
        dirs.push(Vector3::new(1.0, 1.0, 1.0).normalize());
        dirs.push(Vector3::new(-0.3, 0.9, 1e-9).normalize());
        for mag in [0.1, 3.0, 12.0] {
            let (sm, sp) = m.sigmas_1sigma(mag);
            for d in &dirs {
                let dv = d * mag;
                let z = dv / mag;
                // error with normals (0, 0, 1) is sigma_m z.
                let e = m.error(&dv, [0.0, 0.0, 1.0]);
                let dev = (e - z * sm).norm();
                assert!(dev <= 1e-15 * sm.max(1.0), "{d:?}: {e:?} vs {:?}", z * sm);
                // transverse normals give errors orthogonal to z, of length sigma_p.
                for nn in [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]] {
                    let e = m.error(&dv, nn);
                    assert!(e.iter().all(|v| v.is_finite()));
                    assert!(e.dot(&z).abs() <= 1e-15);
                    assert!((e.norm() - sp).abs() <= 1e-15);
                }
                let ex = m.error(&dv, [1.0, 0.0, 0.0]);
                let ey = m.error(&dv, [0.0, 1.0, 0.0]);
                assert!(ex.dot(&ey).abs() <= 1e-18);
                // covariance symmetric PSD with eigenvalues sigma_m^2, sigma_p^2, sigma_p^2.
                let c = m.covariance(&dv);
                assert!(c.iter().all(|v| v.is_finite()));
                assert!((c - c.transpose()).abs().max() <= 0.0);
                let mut ev: Vec<f64> = SymmetricEigen::new(c).eigenvalues.iter().copied().collect();
                ev.sort_by(f64::total_cmp);
                let mut expected = [sm * sm, sp * sp, sp * sp];
                expected.sort_by(f64::total_cmp);
                for (g, x) in ev.iter().zip(expected) {
                    assert!(*g >= 0.0 || g.abs() <= 1e-18);
                    assert!((g - x).abs() <= 1e-12 * x, "{d:?}: eig {g} vs {x}");
                }
                assert!(((z.transpose() * c * z)[0] - sm * sm).abs() <= 1e-12 * sm * sm);
            }
            println!(
                "|dV| = {mag}: sigma_m^2 = {:.6e}, sigma_p^2 = {:.6e}; {} directions OK",
                sm * sm,
                sp * sp,
                dirs.len()
            );
        }
        // Zero commanded dV: no error.
        let zero = Vector3::zeros();
        assert_eq!(m.covariance(&zero), Matrix3::zeros());
        assert_eq!(m.error(&zero, [1.0, 2.0, 3.0]), zero);
        let mut s = TrialStream::new(1, 0);
        assert_eq!(m.sample(&zero, &mut s), zero);
        // ... and consumes three normals like any other maneuver.
        let mut t = TrialStream::new(1, 0);
        for _ in 0..3 {
            t.standard_normal();
        }
        assert_eq!(s.standard_normal(), t.standard_normal());
    }

    #[test]
    fn module_equations_sigmas_and_per_axis_twice_total_split() {
        let split = GatesModel::default();
        let per_axis = GatesModel {
            pointing: PointingInterpretation::PerAxis,
            ..GatesModel::default()
        };
        let fixed_var = (0.003_f64 / 3.0).powi(2);
        for dv in [0.1, 1.0, 3.0, 12.0, 40.0] {
            let (sm_a, sp_a) = split.sigmas_1sigma(dv);
            let (sm_b, sp_b) = per_axis.sigmas_1sigma(dv);
            assert_eq!(sm_a, sm_b);
            let expected_m = (0.02_f64.powi(2) + (0.02 * dv).powi(2)).sqrt() / 3.0;
            assert!((sm_a - expected_m).abs() <= 1e-15);
            let prop_split = sp_a * sp_a - fixed_var;
            let prop_per = sp_b * sp_b - fixed_var;
            println!(
                "dV = {dv}: per-axis prop. pointing var {prop_per:.6e}, expected 2 x total-split = {:.6e}",
                2.0 * prop_split
            );
            assert!((prop_per - 2.0 * prop_split).abs() <= 1e-12 * prop_per);
        }
    }

    #[test]
    fn validate_rejects_bad_knots_with_their_keys() {
        let mut out = Vec::new();
        GatesModel::default().validate("gates", &mut out);
        assert!(out.is_empty(), "{out:?}");

        let keys = |m: GatesModel| {
            let mut out = Vec::new();
            m.validate("gates", &mut out);
            for i in &out {
                println!("  {}: {}", i.key, i.message);
            }
            out.into_iter().map(|i| i.key).collect::<Vec<_>>()
        };
        let base = GatesModel::default;
        let cases: Vec<(&str, GatesModel, Vec<&str>)> = vec![
            (
                "empty",
                GatesModel {
                    proportional_pointing_knots: vec![],
                    ..base()
                },
                vec!["gates.proportional_pointing_knots"],
            ),
            (
                "non-increasing",
                GatesModel {
                    proportional_pointing_knots: vec![[0.3, 2.0], [1.5, 10.0], [1.5, 10.0]],
                    ..base()
                },
                vec!["gates.proportional_pointing_knots[2]"],
            ),
            (
                "decreasing",
                GatesModel {
                    proportional_pointing_knots: vec![[5.0, 2.0], [1.0, 10.0]],
                    ..base()
                },
                vec!["gates.proportional_pointing_knots[1]"],
            ),
            (
                "negative dv",
                GatesModel {
                    proportional_pointing_knots: vec![[-0.1, 2.0], [1.0, 10.0]],
                    ..base()
                },
                vec!["gates.proportional_pointing_knots[0]"],
            ),
            (
                "negative percent",
                GatesModel {
                    proportional_pointing_knots: vec![[0.3, 2.0], [1.0, -1.0]],
                    ..base()
                },
                vec!["gates.proportional_pointing_knots[1]"],
            ),
            (
                "NaN percent",
                GatesModel {
                    proportional_pointing_knots: vec![[0.3, f64::NAN]],
                    ..base()
                },
                vec!["gates.proportional_pointing_knots[0]"],
            ),
            (
                "negative fixed magnitude, infinite pointing",
                GatesModel {
                    fixed_magnitude_3sigma_m_s: -0.02,
                    fixed_pointing_3sigma_m_s: f64::INFINITY,
                    ..base()
                },
                vec![
                    "gates.fixed_magnitude_3sigma_m_s",
                    "gates.fixed_pointing_3sigma_m_s",
                ],
            ),
            (
                "NaN proportional magnitude",
                GatesModel {
                    proportional_magnitude_3sigma_percent: f64::NAN,
                    ..base()
                },
                vec!["gates.proportional_magnitude_3sigma_percent"],
            ),
        ];
        for (name, model, expected) in cases {
            println!("{name}: expected keys {expected:?}");
            let got = keys(model);
            println!("{name}: got keys {got:?}");
            assert_eq!(got, expected, "{name}");
        }
    }

    #[test]
    fn serde_pointing_names_are_kebab_case() {
        use serde::de::IntoDeserializer;
        use serde::de::value::{Error, StrDeserializer};
        for (name, expected) in [
            ("total-split", PointingInterpretation::TotalSplit),
            ("per-axis", PointingInterpretation::PerAxis),
        ] {
            let d: StrDeserializer<'_, Error> = name.into_deserializer();
            let got = PointingInterpretation::deserialize(d).expect("kebab-case name parses");
            println!("{name}: expected {expected:?}, got {got:?}");
            assert_eq!(got, expected);
        }
        assert_eq!(
            PointingInterpretation::default(),
            PointingInterpretation::TotalSplit
        );
    }
}
