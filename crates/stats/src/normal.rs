//! The standard normal distribution function.
//!
//! Φ(x) = ½ erfc(−x/√2), with erfc from the Chebyshev fit of Press et al., *Numerical
//! Recipes* (2nd ed., §6.2, `erfcc`): fractional error below 1.2 × 10⁻⁷ everywhere, also deep in
//! the tails — what a probability of leaving an entry corridor (often ~10⁻¹⁰) needs.
//!
//! Φ⁻¹(p), the quantile, from P. J. Acklam's rational approximations (2003; central region
//! |p − ½| ≤ ½ − 0.02425 and the two tails q = √(−2 ln p)): relative error below 1.15 × 10⁻⁹
//! for p in (0, 1), without a refinement step (a Newton step through this erfc would add its
//! 1.2 × 10⁻⁷).

/// erfc(x), fractional error < 1.2e-7 for all x.
pub fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let poly = -z * z - 1.265_512_23
        + t * (1.000_023_68
            + t * (0.374_091_96
                + t * (0.096_784_18
                    + t * (-0.186_288_06
                        + t * (0.278_868_07
                            + t * (-1.135_203_98
                                + t * (1.488_515_87 + t * (-0.822_152_23 + t * 0.170_872_77))))))));
    let ans = t * poly.exp();
    if x >= 0.0 { ans } else { 2.0 - ans }
}

/// Φ(x) = P(Z ≤ x) for a standard normal Z.
pub fn normal_cdf(x: f64) -> f64 {
    0.5 * erfc(-x / std::f64::consts::SQRT_2)
}

/// Φ⁻¹(p): the x with P(Z ≤ x) = p (module docs); −∞ at p = 0, +∞ at p = 1, NaN outside
/// [0, 1].
pub fn normal_quantile(p: f64) -> f64 {
    const A: [f64; 6] = [
        -3.969_683_028_665_376e1,
        2.209_460_984_245_205e2,
        -2.759_285_104_469_687e2,
        1.383_577_518_672_69e2,
        -3.066_479_806_614_716e1,
        2.506_628_277_459_239,
    ];
    const B: [f64; 5] = [
        -5.447_609_879_822_406e1,
        1.615_858_368_580_409e2,
        -1.556_989_798_598_866e2,
        6.680_131_188_771_972e1,
        -1.328_068_155_288_572e1,
    ];
    const C: [f64; 6] = [
        -7.784_894_002_430_293e-3,
        -3.223_964_580_411_365e-1,
        -2.400_758_277_161_838,
        -2.549_732_539_343_734,
        4.374_664_141_464_968,
        2.938_163_982_698_783,
    ];
    const D: [f64; 4] = [
        7.784_695_709_041_462e-3,
        3.224_671_290_700_398e-1,
        2.445_134_137_142_996,
        3.754_408_661_907_416,
    ];
    const P_LOW: f64 = 0.024_25;
    if p.is_nan() || !(0.0..=1.0).contains(&p) {
        return f64::NAN;
    }
    if p == 0.0 {
        return f64::NEG_INFINITY;
    }
    if p == 1.0 {
        return f64::INFINITY;
    }
    let tail = |q: f64| {
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    };
    if p < P_LOW {
        tail((-2.0 * p.ln()).sqrt())
    } else if p > 1.0 - P_LOW {
        -tail((-2.0 * (1.0 - p).ln()).sqrt())
    } else {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    }
}

/// Probability that N(mean, sigma²) falls outside [lo, hi] (sigma > 0).
pub fn normal_outside(mean: f64, sigma: f64, lo: f64, hi: f64) -> f64 {
    normal_cdf((lo - mean) / sigma) + normal_cdf((mean - hi) / sigma)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Truth: tabulated Φ (e.g. Abramowitz & Stegun Table 26.1; R `pnorm`).
    #[test]
    fn normal_cdf_against_tabulated_values() {
        for (x, want) in [
            (0.0, 0.5),
            (-1.0, 0.158_655_253_931_457),
            (1.96, 0.975_002_104_851_780),
            (-3.0, 1.349_898_031_630_095e-3),
            (-6.0, 9.865_876_450_377e-10),
            (-9.0, 1.128_588_405_953e-19),
        ] {
            let got = normal_cdf(x);
            let rel = (got - want).abs() / want;
            println!("Phi({x}) expected {want:e}, got {got:e} (rel {rel:.1e})");
            assert!(rel < 2e-7, "Phi({x}): {got} vs {want}");
        }
        let p = normal_outside(0.0, 1.0, -1.0, 1.0);
        assert!((p - 0.317_310_507_862_914).abs() < 1e-7);
    }

    /// Truth: Python's `statistics.NormalDist().inv_cdf` (Wichura's AS 241, double precision).
    #[test]
    fn normal_quantile_against_python_inv_cdf() {
        for (p, want) in [
            (1e-15, -7.941_345_326_170_995),
            (1e-10, -6.361_340_902_404_056),
            (1e-06, -4.753_424_308_822_899),
            (0.003, -2.747_781_385_444_993),
            (0.01, -2.326_347_874_040_840_8),
            (0.02425, -1.972_961_051_311_884_5),
            (0.05, -1.644_853_626_951_472_6),
            (0.3, -0.524_400_512_708_040_7),
            (0.95, 1.644_853_626_951_471_5),
            (0.975, 1.959_963_984_540_053_6),
            (0.997, 2.747_781_385_444_991_7),
            (0.999999, 4.753_424_308_817_089),
        ] {
            let got = normal_quantile(p);
            let rel = (got - want).abs() / want.abs();
            println!("inv Phi({p}) expected {want}, got {got} (rel {rel:.1e})");
            assert!(rel < 1.2e-9, "inv Phi({p}): {got} vs {want}");
        }
        assert_eq!(normal_quantile(0.5), 0.0);
        assert_eq!(normal_quantile(0.0), f64::NEG_INFINITY);
        assert_eq!(normal_quantile(1.0), f64::INFINITY);
        assert!(normal_quantile(1.5).is_nan() && normal_quantile(f64::NAN).is_nan());
    }
}
