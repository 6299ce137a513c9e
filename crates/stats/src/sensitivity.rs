//! Variance-based (Sobol) sensitivity indices from pick-freeze samples.
//!
//! # Sampling scheme (Saltelli et al. 2010)
//!
//! Let the model output be `Y = f(X_1, …, X_d)` with independent inputs
//! (dispersion sources) `X_k`. Draw two independent `N × d` sample matrices
//! `A` and `B` (row `j` = one input point). `AB_i` is `A` with its column
//! `i` replaced by column `i` of `B` ("pick" `X_i` from `B`, "freeze" the
//! others at `A`). The estimators take the model outputs on the rows:
//!
//! ```text
//! f_A[j] = f(A_j),   f_B[j] = f(B_j),   f_ABi[j] = f((AB_i)_j),   j = 0..N
//! ```
//!
//! With [`TrialStream`](crate::TrialStream) this needs no stored matrices:
//! draw source `k` of point `j` from `TrialStream::substream(seed, j, k)` for
//! `A` and from `TrialStream::substream(seed, j, d + k)` for `B`; a run of
//! `AB_i` uses the `B` stream for source `i` and the `A` streams for all
//! others (each source's draws stay fixed when the others change).
//! The cost is `N · (d + 2)` model runs for all first-order and total
//! indices.
//!
//! # Estimators
//!
//! * First order, `S_i = V[E(Y | X_i)] / V(Y)` — Saltelli et al. (2010),
//!   Table 2 (b), [`first_order_saltelli`]:
//!
//!   ```text
//!   S_i = (1/N) Σ_j f_B[j] · (f_ABi[j] − f_A[j])  /  V
//!   V   = variance (divisor 2N) of the 2N pooled values f_A ∪ f_B
//!   ```
//!
//! * Total effect, `S_Ti = E[V(Y | X_~i)] / V(Y)` — Jansen (1999), Saltelli
//!   et al. (2010) Table 2 (f), [`total_effect_jansen`]:
//!
//!   ```text
//!   S_Ti = (1/(2N)) Σ_j (f_A[j] − f_ABi[j])²  /  V_A
//!   V_A  = variance (divisor N) of f_A alone
//!   ```
//!
//!   (`f_B` is not an input, so `V_A` estimates `V(Y)` from `f_A`; this
//!   differs from the pooled `V` of `S_i` by sampling error only.)
//!
//! Both are consistent estimators; sampling error decreases as `1/√N`.
//! `S_i ≤ S_Ti`, `Σ S_i ≤ 1`; `1 − Σ S_i` measures interactions. Estimates
//! can fall slightly outside `[0, 1]` and are returned unclamped.
//!
//! References: A. Saltelli, P. Annoni, I. Azzini, F. Campolongo, M. Ratto,
//! S. Tarantola, "Variance based sensitivity analysis of model output.
//! Design and estimator for the total sensitivity index", Comput. Phys.
//! Commun. 181 (2010) 259–270. M. J. W. Jansen, "Analysis of variance
//! designs for model output", Comput. Phys. Commun. 117 (1999) 35–43.

use crate::error::StatsError;

/// Population mean and variance (divisor `n`) of the concatenation of
/// `parts` (two-pass). Requires validated, non-empty input.
fn pooled_variance(parts: &[&[f64]]) -> f64 {
    let n: usize = parts.iter().map(|p| p.len()).sum();
    let nf = n as f64;
    let mean = parts.iter().flat_map(|p| p.iter()).sum::<f64>() / nf;
    parts
        .iter()
        .flat_map(|p| p.iter())
        .map(|&y| (y - mean) * (y - mean))
        .sum::<f64>()
        / nf
}

/// Checks `N ≥ 2` values in `first`, equal lengths and finiteness of every
/// slice (in order).
fn check(first: &[f64], others: &[(&'static str, &[f64])]) -> Result<(), StatsError> {
    if first.len() < 2 {
        return Err(StatsError::TooFewValues {
            needed: 2,
            got: first.len(),
        });
    }
    for &(what, s) in others {
        if s.len() != first.len() {
            return Err(StatsError::LengthMismatch {
                what,
                expected: first.len(),
                got: s.len(),
            });
        }
    }
    crate::sample::validate(first)?;
    for &(_, s) in others {
        crate::sample::validate(s)?;
    }
    Ok(())
}

/// First-order Sobol index `S_i` by the Saltelli et al. (2010) estimator
/// `mean(f_B · (f_ABi − f_A)) / V`, `V` the variance (divisor `2N`) of
/// `f_A` and `f_B` pooled. See the [module docs](self) for `A`, `B`,
/// `AB_i`.
///
/// # Errors
///
/// [`StatsError::TooFewValues`] for `N < 2`; [`StatsError::LengthMismatch`]
/// unless all three slices have length `N`; [`StatsError::NonFinite`]
/// (index into the first offending slice, checked in the order `f_a`,
/// `f_b`, `f_ab`); [`StatsError::ZeroVariance`] if `V = 0`.
pub fn first_order_saltelli(f_a: &[f64], f_b: &[f64], f_ab: &[f64]) -> Result<f64, StatsError> {
    check(f_a, &[("f_b", f_b), ("f_ab", f_ab)])?;
    let v = pooled_variance(&[f_a, f_b]);
    if v.is_nan() || v <= 0.0 {
        return Err(StatsError::ZeroVariance {
            what: "pooled f_a, f_b",
        });
    }
    let n = f_a.len() as f64;
    let sum: f64 = f_b
        .iter()
        .zip(f_ab.iter().zip(f_a))
        .map(|(&b, (&ab, &a))| b * (ab - a))
        .sum();
    Ok(sum / n / v)
}

/// Total-effect Sobol index `S_Ti` by Jansen's estimator
/// `mean((f_A − f_ABi)²) / (2·V_A)`, `V_A` the variance (divisor `N`) of
/// `f_A`. See the [module docs](self).
///
/// # Errors
///
/// [`StatsError::TooFewValues`] for `N < 2`; [`StatsError::LengthMismatch`]
/// unless `f_ab.len() = f_a.len()`; [`StatsError::NonFinite`] (in `f_a`,
/// then `f_ab`); [`StatsError::ZeroVariance`] if `V_A = 0`.
pub fn total_effect_jansen(f_a: &[f64], f_ab: &[f64]) -> Result<f64, StatsError> {
    check(f_a, &[("f_ab", f_ab)])?;
    let v = pooled_variance(&[f_a]);
    if v.is_nan() || v <= 0.0 {
        return Err(StatsError::ZeroVariance { what: "f_a" });
    }
    let n = f_a.len() as f64;
    let sum: f64 = f_a
        .iter()
        .zip(f_ab)
        .map(|(&a, &ab)| (a - ab) * (a - ab))
        .sum();
    Ok(sum / n / (2.0 * v))
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use std::f64::consts::PI;

    use super::*;
    use crate::stream::TrialStream;

    /// Pick-freeze outputs `(f_A, f_B, [f_AB_i])` for a model of `d` inputs,
    /// input `k` of point `j` drawn by `draw` from
    /// `substream(seed, j, k)` (A) or `substream(seed, j, d + k)` (B).
    #[allow(clippy::type_complexity)]
    fn pick_freeze(
        seed: u64,
        n: u64,
        d: u32,
        draw: impl Fn(&mut TrialStream) -> f64,
        model: impl Fn(&[f64]) -> f64,
    ) -> (Vec<f64>, Vec<f64>, Vec<Vec<f64>>) {
        let point = |j: u64, from_b: &dyn Fn(u32) -> bool| -> f64 {
            let x: Vec<f64> = (0..d)
                .map(|k| {
                    let source = if from_b(k) { d + k } else { k };
                    draw(&mut TrialStream::substream(seed, j, source))
                })
                .collect();
            model(&x)
        };
        let f_a = (0..n).map(|j| point(j, &|_| false)).collect();
        let f_b = (0..n).map(|j| point(j, &|_| true)).collect();
        let f_ab = (0..d)
            .map(|i| (0..n).map(|j| point(j, &|k| k == i)).collect())
            .collect();
        (f_a, f_b, f_ab)
    }

    #[test]
    fn ishigami() {
        // f = sin x1 + a sin² x2 + b x3⁴ sin x1, X_k ~ U(−π, π).
        // V = a²/8 + bπ⁴/5 + b²π⁸/18 + 1/2, V1 = (1 + bπ⁴/5)²/2, V2 = a²/8,
        // V3 = 0, V13 = 8b²π⁸/225; S_T1 = (V1 + V13)/V, S_T2 = S2, S_T3 = V13/V.
        let (a, b) = (7.0, 0.1);
        let pi4 = PI.powi(4);
        let v = a * a / 8.0 + b * pi4 / 5.0 + b * b * pi4 * pi4 / 18.0 + 0.5;
        let v1 = 0.5 * (1.0 + b * pi4 / 5.0).powi(2);
        let v2 = a * a / 8.0;
        let v13 = 8.0 * b * b * pi4 * pi4 / 225.0;
        let s = [v1 / v, v2 / v, 0.0];
        let st = [(v1 + v13) / v, v2 / v, v13 / v];
        println!("analytic S = {s:.4?} (literature 0.3139, 0.4424, 0), S_T = {st:.4?}");
        assert!((s[0] - 0.3139).abs() < 5e-5 && (s[1] - 0.4424).abs() < 5e-5);

        let model = |x: &[f64]| x[0].sin() + a * x[1].sin().powi(2) + b * x[2].powi(4) * x[0].sin();
        let (f_a, f_b, f_ab) = pick_freeze(2010, 20_000, 3, |r| r.uniform_range(-PI, PI), model);
        for i in 0..3 {
            let got = first_order_saltelli(&f_a, &f_b, &f_ab[i]).unwrap();
            let got_t = total_effect_jansen(&f_a, &f_ab[i]).unwrap();
            println!(
                "Ishigami X{}: S expected {:.4} ± 0.03, got {got:.4}; S_T expected {:.4} ± 0.03, got {got_t:.4}",
                i + 1,
                s[i],
                st[i]
            );
            assert!((got - s[i]).abs() < 0.03, "S{}", i + 1);
            assert!((got_t - st[i]).abs() < 0.03, "S_T{}", i + 1);
        }
    }

    #[test]
    fn linear_model() {
        // Y = Σ c_i X_i, X_i ~ N(0, 1) independent: S_i = S_Ti = c_i²/Σc².
        // Tolerance 5 standard errors, SE estimated from the data as
        // sd(f_B·(f_ABi − f_A))/(V·√N) and sd((f_A − f_ABi)²)/(2V·√N)
        // (delta method, V treated as exact).
        let c = [1.0, 2.0, 3.0, 0.5];
        let sum_c2: f64 = c.iter().map(|x| x * x).sum();
        let model = |x: &[f64]| x.iter().zip(&c).map(|(x, c)| c * x).sum::<f64>();
        let n = 20_000;
        let (f_a, f_b, f_ab) = pick_freeze(7, n, 4, TrialStream::standard_normal, model);
        let sd = |v: &[f64]| {
            let m = v.iter().sum::<f64>() / v.len() as f64;
            (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len() as f64 - 1.0)).sqrt()
        };
        let v = pooled_variance(&[&f_a, &f_b]);
        let va = pooled_variance(&[&f_a]);
        for (i, ci) in c.iter().enumerate() {
            let expected = ci * ci / sum_c2;
            let terms: Vec<f64> = (0..f_a.len())
                .map(|j| f_b[j] * (f_ab[i][j] - f_a[j]))
                .collect();
            let se = sd(&terms) / v / (n as f64).sqrt();
            let got = first_order_saltelli(&f_a, &f_b, &f_ab[i]).unwrap();
            println!(
                "linear S{i}: expected {expected:.4} ± {:.4} (5 SE), got {got:.4}",
                5.0 * se
            );
            assert!((got - expected).abs() < 5.0 * se);
            let terms: Vec<f64> = (0..f_a.len())
                .map(|j| (f_a[j] - f_ab[i][j]).powi(2))
                .collect();
            let se = sd(&terms) / (2.0 * va) / (n as f64).sqrt();
            let got = total_effect_jansen(&f_a, &f_ab[i]).unwrap();
            println!(
                "linear S_T{i}: expected {expected:.4} ± {:.4} (5 SE), got {got:.4}",
                5.0 * se
            );
            assert!((got - expected).abs() < 5.0 * se);
        }
    }

    #[test]
    fn exact_small_case() {
        // Hand-computed: f_A = [1, 3], f_B = [2, 4], f_AB = [2, 3].
        // Pooled {1, 3, 2, 4}: mean 2.5, V = (2.25 + 0.25 + 0.25 + 2.25)/4 = 1.25.
        // S = ((2·(2−1) + 4·(3−3))/2)/1.25 = 1/1.25 = 0.8.
        // V_A = var{1, 3} = 1; S_T = ((1−2)² + 0)/2 / (2·1) = 0.25.
        let s = first_order_saltelli(&[1.0, 3.0], &[2.0, 4.0], &[2.0, 3.0]).unwrap();
        let st = total_effect_jansen(&[1.0, 3.0], &[2.0, 3.0]).unwrap();
        println!("small case: expected S = 0.8, S_T = 0.25, got {s}, {st}");
        assert!((s - 0.8).abs() < 1e-15 && (st - 0.25).abs() < 1e-15);
    }

    #[test]
    fn errors() {
        let e = first_order_saltelli(&[1.0], &[1.0], &[1.0]).unwrap_err();
        assert!(
            matches!(e, StatsError::TooFewValues { needed: 2, got: 1 }),
            "got {e:?}"
        );
        let e = first_order_saltelli(&[1.0, 2.0], &[1.0], &[1.0, 2.0]).unwrap_err();
        assert!(
            e.to_string().contains("f_b has length 1, expected 2"),
            "got {e}"
        );
        let e = total_effect_jansen(&[1.0, 2.0], &[1.0, 2.0, 3.0]).unwrap_err();
        assert!(e.to_string().contains("f_ab has length 3"), "got {e}");
        let e = first_order_saltelli(&[1.0, 1.0], &[1.0, 1.0], &[1.0, 2.0]).unwrap_err();
        assert!(matches!(e, StatsError::ZeroVariance { .. }), "got {e:?}");
        let e = total_effect_jansen(&[2.0, 2.0], &[1.0, 2.0]).unwrap_err();
        assert!(e.to_string().contains("zero variance"), "got {e}");
        let e = total_effect_jansen(&[2.0, 1.0], &[1.0, f64::NAN]).unwrap_err();
        assert!(
            matches!(e, StatsError::NonFinite { index: 1, .. }),
            "got {e:?}"
        );
    }
}
