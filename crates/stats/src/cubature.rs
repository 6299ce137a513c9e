//! Gauss–Hermite quadrature for expectations over Gaussians (a deterministic alternative to
//! sampling, e.g. in a linear covariance analysis).
//!
//! Probabilists' rule: E[f(Z)] ≈ Σ wᵢ f(xᵢ), Z ~ N(0, 1), exact for polynomials of degree
//! ≤ 2n − 1. Nodes and weights by Golub–Welsch: the nodes are the eigenvalues of the symmetric
//! tridiagonal Jacobi matrix J (J_{k,k+1} = √k), the weights the squared first components of its
//! normalised eigenvectors. Multi-dimensional: the tensor product over independent axes,
//! E[f(μ + S z)] with S a square root of the covariance.
//!
//! Gauss–Legendre on [0, 1] (the same Golub–Welsch construction, J_{k,k+1} = k/√(4k² − 1),
//! weights the squared first eigenvector components, halved to [0, 1]), exact for polynomials
//! of degree ≤ 2n − 1; and a rule over the unit ball, ∫_{|u|<1} h(u) du ≈ Σ wᵢ h(uᵢ), as the
//! product u = ρ (√(1 − t²) cos φ, √(1 − t²) sin φ, t) with Gauss–Legendre in ρ (weight ρ²
//! folded in) and t = cos θ, and the trapezoid (exact for trigonometric polynomials) in φ.

use nalgebra::{DMatrix, Vector3};

/// Nodes and weights (summing to 1) of the n-point probabilists' Gauss–Hermite rule.
pub fn gauss_hermite(n: usize) -> (Vec<f64>, Vec<f64>) {
    if n == 0 {
        return (Vec::new(), Vec::new());
    }
    let mut j = DMatrix::<f64>::zeros(n, n);
    for k in 1..n {
        let b = (k as f64).sqrt();
        j[(k - 1, k)] = b;
        j[(k, k - 1)] = b;
    }
    let eig = j.symmetric_eigen();
    let mut pairs: Vec<(f64, f64)> = (0..n)
        .map(|i| (eig.eigenvalues[i], eig.eigenvectors[(0, i)].powi(2)))
        .collect();
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    pairs.into_iter().unzip()
}

/// Nodes and weights (summing to 1) of the n-point Gauss–Legendre rule on [0, 1].
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    if n == 0 {
        return (Vec::new(), Vec::new());
    }
    let mut j = DMatrix::<f64>::zeros(n, n);
    for k in 1..n {
        let kf = k as f64;
        let b = kf / (4.0 * kf * kf - 1.0).sqrt();
        j[(k - 1, k)] = b;
        j[(k, k - 1)] = b;
    }
    let eig = j.symmetric_eigen();
    let mut pairs: Vec<(f64, f64)> = (0..n)
        .map(|i| {
            (
                0.5 * (eig.eigenvalues[i] + 1.0),
                eig.eigenvectors[(0, i)].powi(2),
            )
        })
        .collect();
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    pairs.into_iter().unzip()
}

/// Points and weights (summing to the volume 4π/3) of a product rule over the unit ball:
/// `radial` Gauss–Legendre points in ρ, `polar` in cos θ, `azimuthal` equally spaced in φ.
pub fn unit_ball(radial: usize, polar: usize, azimuthal: usize) -> Vec<(Vector3<f64>, f64)> {
    let (rho, w_rho) = gauss_legendre(radial);
    let (t, w_t) = gauss_legendre(polar);
    let mut out = Vec::with_capacity(radial * polar * azimuthal);
    let dphi = std::f64::consts::TAU / azimuthal.max(1) as f64;
    for (r, wr) in rho.iter().zip(&w_rho) {
        for (t01, wt) in t.iter().zip(&w_t) {
            let c = 2.0 * t01 - 1.0;
            let s = (1.0 - c * c).max(0.0).sqrt();
            for j in 0..azimuthal {
                let phi = (j as f64 + 0.5) * dphi;
                let u = Vector3::new(s * phi.cos(), s * phi.sin(), c) * *r;
                out.push((u, wr * r * r * 2.0 * wt * dphi));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Truth: ∫₀¹ x^k dx = 1/(k + 1), exact for k ≤ 2n − 1.
    #[test]
    fn gauss_legendre_integrates_monomials_exactly() {
        let (x, w) = gauss_legendre(5);
        for k in 0..10 {
            let want = 1.0 / (k as f64 + 1.0);
            let got: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(k)).sum();
            println!("int x^{k} expected {want}, got {got}");
            assert!((got - want).abs() < 1e-14, "k = {k}: {got}");
        }
    }

    /// Truth: over the unit ball, ∫ 1 = 4π/3, ∫ x² = 4π/15, ∫ x⁴ = 4π/35, ∫ x²y² = 4π/105,
    /// ∫ x = 0.
    #[test]
    fn unit_ball_rule_reproduces_ball_moments() {
        let pts = unit_ball(4, 4, 8);
        let pi = std::f64::consts::PI;
        let m = |f: &dyn Fn(&Vector3<f64>) -> f64| pts.iter().map(|(u, w)| w * f(u)).sum::<f64>();
        for (what, want, got) in [
            ("1", 4.0 * pi / 3.0, m(&|_| 1.0)),
            ("x", 0.0, m(&|u| u.x)),
            ("z^2", 4.0 * pi / 15.0, m(&|u| u.z * u.z)),
            ("x^2", 4.0 * pi / 15.0, m(&|u| u.x * u.x)),
            ("z^4", 4.0 * pi / 35.0, m(&|u| u.z.powi(4))),
            ("x^2 y^2", 4.0 * pi / 105.0, m(&|u| u.x * u.x * u.y * u.y)),
        ] {
            println!("ball int {what}: expected {want:.15}, got {got:.15}");
            assert!((got - want).abs() < 1e-13, "{what}: {got}");
        }
    }

    /// Truth: the moments of N(0, 1): E[Z^2k] = (2k − 1)!!, odd moments 0.
    #[test]
    fn gauss_hermite_reproduces_normal_moments() {
        let (x, w) = gauss_hermite(7);
        for (k, want) in [
            (0, 1.0),
            (1, 0.0),
            (2, 1.0),
            (4, 3.0),
            (6, 15.0),
            (8, 105.0),
            (12, 10395.0),
        ] {
            let got: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(k)).sum();
            println!("E[Z^{k}] expected {want}, got {got}");
            assert!((got - want).abs() < 1e-9 * want.max(1.0), "k = {k}: {got}");
        }
    }
}
