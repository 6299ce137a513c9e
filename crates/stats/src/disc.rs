//! Probability mass of a 2-D Gaussian inside a disc (e.g. the impact circle in the B-plane).
//!
//! P = ∫∫_{|x − c| ≤ R} N(x; m, Σ) dx. In whitened coordinates z = L⁻¹(x − m) (Σ = L Lᵀ) the
//! Gaussian is standard and the radial integral along a ray from the mean is analytic: the mass
//! between whitened radii a < b in an angular element dφ is (e^{−a²/2} − e^{−b²/2}) dφ/2π. A
//! ray from m in direction w (unit, original coordinates) meets the circle at distances
//! t± = s ± √(R² − d² + s²) (d_c = c − m, s = d_c·w, d = |d_c|); whitened radii are q t± with
//! q = |L⁻¹w|, and dφ/dψ = det(L⁻¹)/q² for w = (cos ψ, sin ψ). So
//!
//! P = (1/2π) ∫ (e^{−(q t₋⁺)²/2} − e^{−(q t₊)²/2}) det(L⁻¹)/q² dψ,  t₋⁺ = max(t₋, 0),
//!
//! over all ψ when the mean is inside the disc (smooth and periodic: trapezoidal rule,
//! exponentially convergent), or over the rays that hit it, ψ₀ ± asin(R/d), when it is
//! outside (Gauss–Legendre after ψ = ψ₀ + α sin θ, which removes the square-root endpoints).
//! Deterministic, accurate for Gaussians much smaller or much larger than the disc, no
//! sampling: a quadrature, as the TCM analysis requires for impact probabilities.
//!
//! # Thin and singular covariances
//!
//! Σ may be singular: the sample covariance of two points is rank 1, of identical points zero.
//! Σ is accepted when it is positive semi-definite within rounding (the check and the
//! principal axes of [`CovarianceEllipse::from_covariance`]: minor eigenvalue
//! λ₂ ≥ −1e-12 (σx² + σy²), clamped at 0). With σ₁ ≥ σ₂ the semi-axes and u, v the major and
//! minor unit axes:
//!
//! * σ₁ = 0, a point mass at m: P = 1 if |m − c| < R, else 0.
//! * σ₂ ≤ 0.1 σ₁ ([`THIN_RATIO`]) or Σ singular, a thin Gaussian: the ray integral above
//!   needs ever more nodes as σ₂/σ₁ → 0 (its integrand is a spike of width ~σ₂/σ₁ in ψ; with
//!   the rules above it loses digits below σ₂/σ₁ ≈ 0.03 for a mean outside the disc and
//!   ≈ 0.003 inside, and L⁻¹ does not exist at σ₂ = 0). The disc is integrated across the
//!   minor axis instead. With x = m + a u + b v and d_c = s_u u + s_v v, the line at minor
//!   offset b meets the disc for |a − s_u| ≤ h(b) = √(R² − (b − s_v)²), where the major-axis
//!   variable has the exact mass Φ((s_u + h)/σ₁) − Φ((s_u − h)/σ₁), so
//!
//!   P = ∫ φ(β) [Φ((s_u + h(σ₂β))/σ₁) − Φ((s_u − h(σ₂β))/σ₁)] dβ
//!
//!   over the β with |σ₂β − s_v| < R and |β| ≤ 10 (the mass beyond is 1.5e-23), by 256-point
//!   Gauss–Legendre. At σ₂ = 0 (rank 1) P is the bracket at β = 0: the mass of a 1-D Gaussian
//!   on the chord. Accuracy: that of [`normal_cdf`], ~1e-7 relative.

use nalgebra::{Matrix2, Vector2};

use crate::ellipse::CovarianceEllipse;
use crate::error::StatsError;
use crate::normal::normal_cdf;

/// Minor/major semi-axis ratio σ₂/σ₁ at and below which a Gaussian is integrated as thin
/// (across its minor axis); above it, by the ray integral. Both agree to the accuracy of
/// [`normal_cdf`] (~1e-7 relative) at this ratio, where the ray integral still has all its
/// digits (the module docs say where it loses them).
pub const THIN_RATIO: f64 = 0.1;

/// Half width, in minor-axis σ, of the band a thin Gaussian is integrated over.
const THIN_BAND_SIGMAS: f64 = 10.0;

/// Gauss–Legendre nodes and weights on [−1, 1].
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    for i in 0..n.div_ceil(2) {
        // Initial guess (Tricomi) then Newton on P_n.
        let mut z = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 0.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, z);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * z * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            let pn = if n == 0 {
                1.0
            } else if n == 1 {
                z
            } else {
                p1
            };
            let pn1 = if n == 1 { 1.0 } else { p0 };
            dp = n as f64 * (z * pn - pn1) / (z * z - 1.0);
            let dz = pn / dp;
            z -= dz;
            if dz.abs() < 1e-16 {
                break;
            }
        }
        x[i] = -z;
        x[n - 1 - i] = z;
        let wi = 2.0 / ((1.0 - z * z) * dp * dp);
        w[i] = wi;
        w[n - 1 - i] = wi;
    }
    (x, w)
}

/// The 256-point Gauss–Legendre rule, computed once.
fn legendre_256() -> &'static (Vec<f64>, Vec<f64>) {
    static RULE: std::sync::OnceLock<(Vec<f64>, Vec<f64>)> = std::sync::OnceLock::new();
    RULE.get_or_init(|| gauss_legendre(256))
}

/// Probability that x ~ N(mean, cov) lies within `radius` of `center`; `cov` may be singular
/// (see [Thin and singular covariances](self#thin-and-singular-covariances)).
///
/// # Errors
/// [`StatsError::NonFinite`] for a non-finite input or a negative radius;
/// [`StatsError::NotPositiveSemiDefinite`] with the minor eigenvalue of `cov` if it is below
/// −1e-12 · trace.
pub fn gaussian_disc_probability(
    mean: &Vector2<f64>,
    cov: &Matrix2<f64>,
    center: &Vector2<f64>,
    radius: f64,
) -> Result<f64, StatsError> {
    if !(radius.is_finite() && radius >= 0.0)
        || mean
            .iter()
            .chain(center.iter())
            .chain(cov.iter())
            .any(|v| !v.is_finite())
    {
        return Err(StatsError::NonFinite {
            index: 0,
            value: radius,
        });
    }
    let axes = CovarianceEllipse::from_covariance(cov[(0, 0)], cov[(1, 0)], cov[(1, 1)])?;
    if radius == 0.0 {
        return Ok(0.0);
    }
    let offset = center - mean;
    let det = cov.determinant();
    Ok(
        match cov.cholesky().filter(|_| det > 0.0 && cov[(0, 0)] > 0.0) {
            Some(chol) if axes.semi_minor > THIN_RATIO * axes.semi_major => {
                ray_disc_probability(&chol.l(), &offset, radius)
            }
            _ => thin_disc_probability(&axes, &offset, radius),
        },
    )
}

/// The ray integral of the [module docs](self) for a Gaussian that is not thin: `l` the
/// Cholesky factor of Σ, disc centre at `dc` from the mean, `radius > 0`.
fn ray_disc_probability(l: &Matrix2<f64>, dc: &Vector2<f64>, radius: f64) -> f64 {
    let linv = Matrix2::new(
        1.0 / l[(0, 0)],
        0.0,
        -l[(1, 0)] / (l[(0, 0)] * l[(1, 1)]),
        1.0 / l[(1, 1)],
    );
    let det_linv = 1.0 / (l[(0, 0)] * l[(1, 1)]);
    let d = dc.norm();
    let r2 = radius * radius;
    let f = |psi: f64| -> f64 {
        let w = Vector2::new(psi.cos(), psi.sin());
        let q2 = (linv * w).norm_squared();
        let s = dc.dot(&w);
        let disc = r2 - d * d + s * s;
        if disc <= 0.0 {
            return 0.0;
        }
        let sq = disc.sqrt();
        let (t_near, t_far) = ((s - sq).max(0.0), s + sq);
        if t_far <= 0.0 {
            return 0.0;
        }
        ((-0.5 * q2 * t_near * t_near).exp() - (-0.5 * q2 * t_far * t_far).exp()) * det_linv / q2
    };
    let total = if d < radius {
        let n = 4096;
        let h = std::f64::consts::TAU / n as f64;
        (0..n).map(|k| f(k as f64 * h)).sum::<f64>() * h
    } else {
        let psi0 = dc.y.atan2(dc.x);
        let alpha = (radius / d).clamp(-1.0, 1.0).asin();
        let (nodes, weights) = legendre_256();
        let (nodes, weights) = (nodes.as_slice(), weights.as_slice());
        let half_pi = std::f64::consts::FRAC_PI_2;
        nodes
            .iter()
            .zip(weights)
            .map(|(x, w)| {
                let th = half_pi * x;
                w * f(psi0 + alpha * th.sin()) * alpha * th.cos() * half_pi
            })
            .sum::<f64>()
    };
    (total / std::f64::consts::TAU).clamp(0.0, 1.0)
}

/// P for a thin or singular Gaussian with principal `axes`, disc centre at `offset` from the
/// mean, `radius > 0`: the integral across the minor axis of the [module
/// docs](self#thin-and-singular-covariances).
fn thin_disc_probability(axes: &CovarianceEllipse, offset: &Vector2<f64>, radius: f64) -> f64 {
    let (s1, s2) = (axes.semi_major, axes.semi_minor);
    if s1 == 0.0 {
        return f64::from(u8::from(offset.norm() < radius));
    }
    let (sin, cos) = axes.orientation_rad.sin_cos();
    let s_u = offset.x * cos + offset.y * sin;
    let s_v = offset.y * cos - offset.x * sin;
    // Mass along the major axis of the chord at minor offset b (0 off the disc).
    let chord = |b: f64| {
        let (near, far) = (radius - (b - s_v), radius + (b - s_v));
        if near <= 0.0 || far <= 0.0 {
            return 0.0;
        }
        segment_mass(
            (s_u - (near * far).sqrt()) / s1,
            (s_u + (near * far).sqrt()) / s1,
        )
    };
    if s2 == 0.0 {
        return chord(0.0);
    }
    let lo = ((s_v - radius) / s2).max(-THIN_BAND_SIGMAS);
    let hi = ((s_v + radius) / s2).min(THIN_BAND_SIGMAS);
    if lo >= hi {
        return 0.0;
    }
    let (mid, half) = (0.5 * (hi + lo), 0.5 * (hi - lo));
    let (nodes, weights) = legendre_256();
    let density = |beta: f64| (-0.5 * beta * beta).exp() / (std::f64::consts::TAU).sqrt();
    let total: f64 = nodes
        .iter()
        .zip(weights)
        .map(|(x, w)| {
            let beta = mid + half * x;
            w * density(beta) * chord(s2 * beta)
        })
        .sum();
    (total * half).clamp(0.0, 1.0)
}

/// Φ(hi) − Φ(lo) for lo ≤ hi, from the nearer tail so that a mass far out in the upper tail
/// keeps its digits.
fn segment_mass(lo: f64, hi: f64) -> f64 {
    if lo > 0.0 {
        normal_cdf(-lo) - normal_cdf(-hi)
    } else {
        normal_cdf(hi) - normal_cdf(lo)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_legendre_integrates_polynomials_exactly() {
        let (x, w) = gauss_legendre(10);
        let sum: f64 = w.iter().sum();
        assert!((sum - 2.0).abs() < 1e-14, "weights sum {sum}");
        let i18: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(18)).sum();
        assert!(
            (i18 - 2.0 / 19.0).abs() < 1e-14,
            "x^18: expected {} got {i18}",
            2.0 / 19.0
        );
    }

    #[test]
    fn analytic_rayleigh_disc_about_the_mean() {
        // Isotropic, centred: P = 1 − exp(−R²/(2σ²)).
        let s = 3.0;
        for r in [0.5, 3.0, 9.0] {
            let p = gaussian_disc_probability(
                &Vector2::zeros(),
                &(Matrix2::identity() * s * s),
                &Vector2::zeros(),
                r,
            )
            .expect("p");
            let exact = 1.0 - (-r * r / (2.0 * s * s)).exp();
            assert!(
                (p - exact).abs() < 1e-12,
                "R = {r}: expected {exact} got {p}"
            );
        }
    }

    /// Truth: a brute-force midpoint sum over ±8σ around the mean of a Gaussian much smaller
    /// than the disc, near its edge (a delivery ellipse of a late TCM against the impact
    /// circle), and the complementary case of a Gaussian much larger than the disc.
    #[test]
    fn brute_force_grid_for_narrow_gaussian_at_the_edge_and_wide_one_over_it() {
        let grid =
            |mean: Vector2<f64>, cov: Matrix2<f64>, r: f64, lo: Vector2<f64>, hi: Vector2<f64>| {
                let inv = cov.try_inverse().expect("inverse");
                let norm = 1.0 / (std::f64::consts::TAU * cov.determinant().sqrt());
                let n = 2000;
                let h = (hi - lo) / n as f64;
                let mut sum = 0.0;
                for i in 0..n {
                    for j in 0..n {
                        let x = lo + Vector2::new((i as f64 + 0.5) * h.x, (j as f64 + 0.5) * h.y);
                        if x.norm() <= r {
                            let d = x - mean;
                            sum += (-0.5 * d.dot(&(inv * d))).exp();
                        }
                    }
                }
                norm * sum * h.x * h.y
            };
        // Narrow: σ ≈ 37 km, 145 km inside a 7452 km circle (outside mass ~1e-4).
        let cov = Matrix2::new(37.0f64.powi(2), 300.0, 300.0, 36.0f64.powi(2));
        let mean = Vector2::new(-6807.5, -2654.8);
        let box_ = |m: Vector2<f64>| {
            (
                m - Vector2::new(300.0, 300.0),
                m + Vector2::new(300.0, 300.0),
            )
        };
        for (inside_km, tol) in [(0.0, 2e-3), (145.0, 2e-2)] {
            let r = mean.norm() + inside_km;
            let p = gaussian_disc_probability(&mean, &cov, &Vector2::zeros(), r).expect("p");
            let (lo, hi) = box_(mean);
            let g = grid(mean, cov, r, lo, hi);
            println!(
                "narrow, mean {inside_km} km inside: outside mass expected {:.6e}, got {:.6e}",
                1.0 - g,
                1.0 - p
            );
            assert!(
                ((1.0 - p) - (1.0 - g)).abs() < tol * (1.0 - g),
                "{p} vs {g}"
            );
        }
        // Wide: σ ≈ 9000 × 4000 km over the 7452 km circle, mean 3000 km off centre.
        let cov = Matrix2::new(8.1e7, 1.5e7, 1.5e7, 1.6e7);
        let mean = Vector2::new(3000.0, -1000.0);
        let p = gaussian_disc_probability(&mean, &cov, &Vector2::zeros(), 7451.8).expect("p");
        let g = grid(
            mean,
            cov,
            7451.8,
            Vector2::new(-7451.8, -7451.8),
            Vector2::new(7451.8, 7451.8),
        );
        println!("wide: expected {g:.6}, got {p:.6}");
        assert!((p - g).abs() < 1e-5, "{p} vs {g}");
    }

    /// Truth: a brute-force midpoint sum over a 1500 × 1500 grid covering the disc (an
    /// independent method; its own error is ~1e-5 relative here).
    #[test]
    fn brute_force_grid_sum_for_a_disc_far_from_a_correlated_mean() {
        let cov = Matrix2::new(4.0e10, 1.0e10, 1.0e10, 1.0e10);
        let mean = Vector2::new(-7.0e4, -4.3e5);
        let r = 7.4e3;
        let p = gaussian_disc_probability(&mean, &cov, &Vector2::zeros(), r).expect("p");
        let inv = cov.try_inverse().expect("inverse");
        let norm = 1.0 / (std::f64::consts::TAU * cov.determinant().sqrt());
        let n = 1500;
        let h = 2.0 * r / n as f64;
        let mut sum = 0.0;
        for i in 0..n {
            for j in 0..n {
                let x = Vector2::new(-r + (i as f64 + 0.5) * h, -r + (j as f64 + 0.5) * h);
                if x.norm() <= r {
                    let d = x - mean;
                    sum += (-0.5 * d.dot(&(inv * d))).exp();
                }
            }
        }
        let grid = norm * sum * h * h;
        assert!((p / grid - 1.0).abs() < 1e-3, "expected {grid} got {p}");
        // A zero covariance is a point mass at the mean, far outside the disc here.
        let point = gaussian_disc_probability(&mean, &Matrix2::zeros(), &Vector2::zeros(), r);
        assert_eq!(point, Ok(0.0));
    }

    /// The covariance with semi-axes `s1 ≥ s2` and the major axis at `angle` from +x.
    fn rotated(s1: f64, s2: f64, angle: f64) -> Matrix2<f64> {
        let (sin, cos) = angle.sin_cos();
        let rot = Matrix2::new(cos, -sin, sin, cos);
        let c = rot * Matrix2::new(s1 * s1, 0.0, 0.0, s2 * s2) * rot.transpose();
        (c + c.transpose()) * 0.5
    }

    /// The absolute accuracy of [`principal_grid`] where a mass is tiny: the rounding of its
    /// sums.
    const GRID_FLOOR: f64 = 1e-12;

    /// Truth for a thin Gaussian: a midpoint sum over ±8σ on both principal axes
    /// (x = mean + a u + b v; 20000 cells along the major axis, where the circle cuts the
    /// Gaussian, 400 along the minor), independent of the quadrature.
    fn principal_grid(mean: Vector2<f64>, s1: f64, s2: f64, angle: f64, r: f64) -> f64 {
        let (sin, cos) = angle.sin_cos();
        let (u, v) = (Vector2::new(cos, sin), Vector2::new(-sin, cos));
        let (na, nb) = (20_000, 400);
        let (ha, hb) = (16.0 / na as f64, 16.0 / nb as f64);
        let phi = |z: f64| (-0.5 * z * z).exp() / std::f64::consts::TAU.sqrt();
        let mid = |i: usize, h: f64| -8.0 + (i as f64 + 0.5) * h;
        (0..nb)
            .map(|j| {
                let zb = mid(j, hb);
                let row: f64 = (0..na)
                    .map(|i| mid(i, ha))
                    .filter(|&za| (mean + u * (s1 * za) + v * (s2 * zb)).norm() <= r)
                    .map(phi)
                    .sum();
                row * phi(zb)
            })
            .sum::<f64>()
            * ha
            * hb
    }

    /// Truth: [`principal_grid`]. Thin Gaussians (σ₂/σ₁ = 1e-2, 1e-4), where the ray integral
    /// no longer converges: a narrow one just inside the edge of a 7452 km circle, the same
    /// just outside it, and one longer than the circle through it. The smaller of the masses
    /// inside and outside is compared, within `tol` relative (the grid's own error) or
    /// [`GRID_FLOOR`].
    #[test]
    fn thin_gaussians_against_a_principal_axis_grid() {
        let r = 7452.0;
        let edge = Vector2::new(-6807.5, -2654.8).normalize();
        for (label, s1, mean, tol) in [
            ("narrow 145 km inside", 37.0, edge * (r - 145.0), 5e-3),
            ("narrow 30 km outside", 37.0, edge * (r + 30.0), 2e-3),
            (
                "long, through the circle",
                20_000.0,
                Vector2::new(3000.0, -1000.0),
                2e-3,
            ),
        ] {
            for ratio in [1e-2, 1e-4] {
                for angle in [0.0, 0.4, 1.2, 2.0] {
                    let cov = rotated(s1, s1 * ratio, angle);
                    let p =
                        gaussian_disc_probability(&mean, &cov, &Vector2::zeros(), r).expect("p");
                    let g = principal_grid(mean, s1, s1 * ratio, angle, r);
                    let (got, want) = if g > 0.5 { (1.0 - p, 1.0 - g) } else { (p, g) };
                    println!(
                        "{label}, ratio {ratio:e}, angle {angle}: expected {want:.6e}, got {got:.6e}"
                    );
                    assert!(
                        (got - want).abs() <= tol * want + GRID_FLOOR,
                        "{got} vs {want}"
                    );
                }
            }
        }
    }

    /// Truth: a rank-1 Gaussian is a 1-D Gaussian on the line through the mean along its axis;
    /// its mass on the chord by a midpoint sum along the line. The rank-1 covariance is the
    /// sample covariance of two points (what `tcm mc --samples 2` forms, rounding included);
    /// before the fix it failed with "most negative eigenvalue 0e0 < -0e0". Thin Gaussians
    /// converge to it as σ₂ → 0.
    #[test]
    fn rank_one_sample_covariance_of_two_points_is_the_chord_mass() {
        let r = 7452.0;
        let (x1, x2) = (
            Vector2::new(-6950.3, -2101.7),
            Vector2::new(-6710.9, -2399.2),
        );
        let mean = (x1 + x2) / 2.0;
        let cov = [x1, x2].iter().fold(Matrix2::zeros(), |c, x| {
            c + (x - mean) * (x - mean).transpose()
        });
        let p = gaussian_disc_probability(&mean, &cov, &Vector2::zeros(), r).expect("rank 1");
        let (axis, sigma) = ((x2 - x1).normalize(), cov.trace().sqrt());
        let n = 1_000_000;
        let h = 16.0 / n as f64;
        let line: f64 = (0..n)
            .map(|i| -8.0 + (i as f64 + 0.5) * h)
            .filter(|t| (mean + axis * (sigma * t)).norm() <= r)
            .map(|t| (-0.5 * t * t).exp() / std::f64::consts::TAU.sqrt() * h)
            .sum();
        println!("rank 1: expected {line:.9}, got {p:.9}");
        assert!((p - line).abs() < 1e-6, "{p} vs {line}");
        let angle = axis.y.atan2(axis.x);
        for ratio in [1e-3, 1e-6, 1e-9] {
            let thin = gaussian_disc_probability(
                &mean,
                &rotated(sigma, sigma * ratio, angle),
                &Vector2::zeros(),
                r,
            )
            .expect("thin");
            println!("ratio {ratio:e}: {thin:.9} (rank 1: {p:.9})");
            assert!((thin - p).abs() < ratio, "{thin} vs {p}");
        }
    }

    /// The two integrals meet at [`THIN_RATIO`]: just above it (ray integral) and just below it
    /// (integral across the minor axis) P agrees to the accuracy of Φ, mean inside and outside.
    #[test]
    fn ray_and_thin_integrals_agree_at_the_switch() {
        let r = 7452.0;
        for mean in [
            Vector2::new(3000.0, -1000.0),
            Vector2::new(-6900.0, -2900.0),
        ] {
            for angle in [0.0, 0.7, 2.5] {
                let p = |ratio: f64| {
                    gaussian_disc_probability(
                        &mean,
                        &rotated(900.0, 900.0 * ratio, angle),
                        &Vector2::zeros(),
                        r,
                    )
                    .expect("p")
                };
                let (ray, thin) = (p(THIN_RATIO * (1.0 + 1e-12)), p(THIN_RATIO));
                let small = ray.min(1.0 - ray);
                println!("mean {mean:?}, angle {angle}: ray {ray:.12e}, thin {thin:.12e}");
                assert!((ray - thin).abs() < 5e-7 * small, "{ray} vs {thin}");
            }
        }
    }

    /// A point mass (zero covariance) is inside or outside; an indefinite covariance is refused
    /// naming its negative eigenvalue and the tolerance 1e-12 · trace.
    #[test]
    fn point_mass_and_indefinite_covariance() {
        let zero = Matrix2::zeros();
        let at = |x: f64| {
            gaussian_disc_probability(&Vector2::new(x, 0.0), &zero, &Vector2::zeros(), 1.0)
        };
        assert_eq!((at(0.5), at(1.5)), (Ok(1.0), Ok(0.0)));
        let e = gaussian_disc_probability(
            &Vector2::zeros(),
            &Matrix2::new(1.0, 2.0, 2.0, 1.0),
            &Vector2::zeros(),
            1.0,
        )
        .expect_err("indefinite");
        println!("indefinite: {e}");
        assert_eq!(
            e,
            StatsError::NotPositiveSemiDefinite {
                min_eigenvalue: -1.0,
                tolerance: 2e-12
            }
        );
    }
}
