//! Joint TCM-1/TCM-2/TCM-3 design with a radially biased TCM-2 aimpoint (Raofi, Phoenix 2007:
//! for the close of the launch period "TCM-2 is biased ~500 km radially away from Mars" to meet
//! the non-nominal impact probability requirement, and "TCMs 1, 2 and 3 are optimized together
//! so the total ΔV is minimized"), plus the receding-horizon TCM-2/TCM-3 problem solved again at
//! TCM-2.
//!
//! # Problem
//!
//! A velocity change Δv at TCM-k moves the target-space miss y = (B·R, B·T, t) by K_k Δv
//! (K_k 3×3 invertible; rows in m per m/s, m per m/s, s per m/s, badly scaled: ~1e8 and
//! ~1e3..1e5). The radial bias is a unit direction c in target space (normally
//! (B̂_R, B̂_T, 0), the aimpoint's radial B direction) and a distance r [m].
//!
//! **At TCM-1** (miss m1 seen at TCM-1, final aimpoint offset o3, usually 0): TCM-1 aims at b1,
//! TCM-2 at b2, TCM-3 at o3,
//!
//! * ΔV1 = K1⁻¹(b1 − m1),  ΔV2 = K2⁻¹(b2 − b1),  ΔV3 = K3⁻¹(o3 − b2),
//! * minimise f = |ΔV1| + |ΔV2| + |ΔV3| over b1, b2 ∈ R³ subject to cᵀb2 ≥ r
//!   (no constraint when the bias is `None`).
//!
//! **At TCM-2** (miss m2 seen at TCM-2): minimise |K2⁻¹(b2 − m2)| + |K3⁻¹(o3 − b2)| over b2
//! subject to cᵀb2 ≥ r. Unconstrained this is the 2-TCM problem of `joint.rs` with
//! K1 → K2, K2 → K3, m1 → m2, o2 → o3.
//!
//! # Velocity-space form
//!
//! Both problems are solved in velocity space (m/s, well scaled). At TCM-1 put
//! x = (u2, u3) = (ΔV2, ΔV3) ∈ R⁶, so b2 = o3 − K3u3, b1 = b2 − K2u2 and
//!
//! > ΔV1 = d − G x,  d = K1⁻¹(o3 − m1),  G = [P Q],  P = K1⁻¹K2,  Q = K1⁻¹K3,
//! > f(x) = |d − Gx| + |u2| + |u3|,
//! > cᵀb2 ≥ r  ⇔  âᵀx ≤ β,  â = (0, K3ᵀc)/|K3ᵀc|,  β = (cᵀo3 − r)/|K3ᵀc|  (m/s).
//!
//! At TCM-2 the same form holds with x = u3 = ΔV3 ∈ R³, d = K2⁻¹(o3 − m2), G = R = K2⁻¹K3,
//! â = K3ᵀc/|K3ᵀc|. Generically: f(x) = |d − Gx| + Σ_j |x_j| (x_j the 3-blocks of x) with one
//! optional half-space âᵀx ≤ β. f is convex (a sum of norms of affine maps) and the stacked
//! map x ↦ (Gx, x) has full column rank, so f is coercive and a minimiser exists.
//!
//! # Dual and certificate
//!
//! With |z| = max_{|w|≤1} wᵀz, for feasible x and any |w1| ≤ 1, |w_j| ≤ 1, λ ≥ 0:
//! f(x) ≥ w1ᵀ(d − Gx) + Σ_j w_jᵀx_j + λ(âᵀx − β). The right side is independent of x iff
//! w_j = [Gᵀw1 − λâ]_j (block j) for every j, and then equals w1ᵀd − λβ. Hence the dual
//!
//! > max  w1ᵀd − λβ  s.t.  |w1| ≤ 1,  |[Gᵀw1 − λâ]_j| ≤ 1 ∀j,  λ ≥ 0
//!
//! (4 unknowns; without the bias λ = 0). The constraints are positively homogeneous in
//! (w1, λ), so any candidate (w1, λ) with λ ≥ 0 is made feasible by dividing by
//! s = max(1, |w1|, max_j |[Gᵀw1 − λâ]_j|), giving the certified lower bound
//! L = (w1ᵀd − λβ)/s ≤ min f. The upper bound U is f at the best (feasible) iterate. Strong
//! duality holds (Slater: the half-space has an interior), so U − L → 0 is attainable.
//!
//! # Method: primal log-barrier with the epigraph variables eliminated
//!
//! The SOCP min Σ t_i, |z_i| ≤ t_i, âᵀx ≤ β has the self-concordant barrier
//! −Σ ln(t_i² − |z_i|²) − ln(β − âᵀx) (degree ν = 2·(number of norms) + 1). Minimising
//! t − μ ln(t² − |z|²) over t in closed form (t = μ + √(μ² + |z|²)) leaves the smooth
//! convex surrogate h_μ(z) = t − μ ln(2μt) of |z|, with
//!
//! > ∇h_μ(z) = z/t  (|·| < 1),   ∇²h_μ(z) = I/t − zzᵀ/(t²s),  s = √(μ² + |z|²)
//!
//! (eigenvalues 1/t across z, μ/(ts) along z: positive definite). Partial minimisation keeps
//! self-concordance, so F_μ(x) = (1/μ)[h_μ(d − Gx) + Σ_j h_μ(x_j)] − ln(β − âᵀx) is
//! self-concordant and the damped Newton method (step 1/(1 + δ), δ the Newton decrement,
//! full steps once δ ≤ 1/4) converges globally, stays strictly feasible and needs no
//! active-set logic: kinks (a ΔV exactly zero, "all at one TCM") and an active bias are just
//! points where |z_i| ~ μ or the slack ~ μ/λ. The barrier's own dual point is exactly the
//! candidate of the certificate: w1 = ∇h_μ(d − Gx), λ = μ/(β − âᵀx); on the central path
//! the gap is ≤ νμ and the scaling s → 1.
//!
//! Path following, in units normalised by the cost S of a strictly feasible start (x = 0, or
//! x = (β − τ)â with τ = 0.1(|β| + |d|) when x = 0 is not strictly feasible): μ0 = 0.1,
//! centre until δ² ≤ `CENTER_TOL`, then μ ← μ/`KAPPA`. At every Newton iterate the
//! certificate (U, L) is updated and the solve stops as soon as
//!
//! * (U − L)/U ≤ `GAP_TOL` = 1e-9, or
//! * U − L is below the round-off floor of evaluating f (64 ε (|d| + ‖G‖|x| + |x|)).
//!
//! If μ falls below `MU_MIN` or `MAX_ITERATIONS` Newton steps are used first, the result is
//! still returned when its certified gap is ≤ `REQUIRED_GAP` = 1e-6 (the requirement), and
//! [`Joint3Error::NoConvergence`] otherwise — never an uncertified answer.
//!
//! **Snapping.** The barrier leaves vanishing ΔVs at size ~μ. Before returning, every ΔV
//! smaller than `SNAP`·U is tried at exactly zero (x_j = 0, or ΔV1 = 0 by solving
//! G_j x_j = d − Σ_{i≠j} G_i x_i for the largest block j, G_j = P, Q resp. R), keeping
//! feasibility;
//! the snapped point is kept when its f is still certified within the tolerance by the same
//! L. Snapped corners are reported exactly: ΔV3 = 0 ⇒ b2 = o3; ΔV2 = 0 ⇒ b1 = b2;
//! ΔV1 = 0 ⇒ b1 = m1 (at TCM-2: ΔV2 = 0 ⇒ b2 = m2).
//!
//! Inverses are taken of the equilibrated matrices (rows, then columns, scaled by exact powers
//! of two) so that the singularity test is independent of the units: K is
//! [`Joint3Error::Singular`] when σ_min/σ_max of the equilibrated matrix is below 1e-12.
//!
//! Closed-form example (used in the tests): with K2 = c2 K1 and K3 = c3 K1 (no bias),
//! f = |d − c2u2 − c3u3| + |u2| + |u3| ≥ |d|/max(1, c2, c3), attained by correcting everything
//! at the TCM with the largest c (TCM-1 if all c ≤ 1). With K_k = κ_k K, m1 = o3 = 0 and a bias
//! r > 0 the optimum is (r/|Kᵀc|)(1/max(κ1, κ2) + 1/κ3).

use crate::equilibrate::{InverseError, equilibrated_inverse};
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

/// Target certified relative duality gap (U − L)/U.
const GAP_TOL: f64 = 1e-9;
/// Gap accepted when the path-following stops early (μ floor or iteration cap).
const REQUIRED_GAP: f64 = 1e-6;
/// Initial barrier parameter (normalised units, f(start) = 1).
const MU0: f64 = 0.1;
/// Barrier parameter reduction factor per centring.
const KAPPA: f64 = 50.0;
/// Smallest barrier parameter (normalised units).
const MU_MIN: f64 = 1e-16;
/// Squared Newton decrement δ² below which an iterate counts as centred.
const CENTER_TOL: f64 = 1e-2;
/// Squared Newton decrement below which Newton has converged to round-off at the last μ.
const CONVERGED_DEC2: f64 = 1e-24;
/// The last μ satisfies `NU_MARGIN`·ν·μ ≤ `GAP_TOL`·U (ν the barrier degree).
const NU_MARGIN: f64 = 4.0;
/// Cap on Newton steps per solve.
const MAX_ITERATIONS: usize = 200;
/// Maximum number of step halvings (floating-point safeguard of the damped Newton step).
const MAX_HALVINGS: usize = 40;
/// A ΔV below this fraction of the total is tried at exactly zero.
const SNAP: f64 = 1e-6;

/// Why the joint three-TCM optimisation could not be set up or solved.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum Joint3Error {
    /// A target-space sensitivity matrix K is singular (or numerically so after equilibration).
    #[error("a TCM target-space sensitivity matrix is singular")]
    Singular,
    /// An input (K, m, o3, bias) or an intermediate result is not finite.
    #[error("non-finite input or intermediate result in the joint TCM optimisation")]
    NonFinite,
    /// The radial bias direction is zero.
    #[error("the radial bias direction is the zero vector")]
    InvalidBias,
    /// The certified relative duality gap could not be brought below 1e-6.
    #[error(
        "joint TCM optimisation did not converge: certified relative gap {gap:e} after {iterations} Newton steps"
    )]
    NoConvergence {
        /// Certified relative gap (U − L)/U reached.
        gap: f64,
        /// Newton steps used.
        iterations: usize,
    },
}

impl From<InverseError> for Joint3Error {
    fn from(e: InverseError) -> Self {
        match e {
            InverseError::Singular => Self::Singular,
            InverseError::NonFinite => Self::NonFinite,
        }
    }
}

/// The optimal TCM-1/TCM-2/TCM-3 plan designed at TCM-1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Joint3Solution {
    /// Target TCM-1 aims at (m, m, s).
    pub b1: Vector3<f64>,
    /// Target TCM-2 aims at (m, m, s); satisfies cᵀb2 ≥ r (to round-off) under a bias.
    pub b2: Vector3<f64>,
    /// TCM-1 velocity change K1⁻¹(b1 − m1), m/s.
    pub dv1: Vector3<f64>,
    /// TCM-2 velocity change K2⁻¹(b2 − b1), m/s.
    pub dv2: Vector3<f64>,
    /// TCM-3 velocity change K3⁻¹(o3 − b2), m/s.
    pub dv3: Vector3<f64>,
    /// |dv1| + |dv2| + |dv3|, m/s.
    pub total_m_s: f64,
    /// Certified lower bound on the optimal total, m/s (≤ `total_m_s`).
    pub lower_bound_m_s: f64,
    /// Newton steps used.
    pub iterations: usize,
}

/// The optimal TCM-2/TCM-3 plan designed at TCM-2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Joint2Solution {
    /// Target TCM-2 aims at (m, m, s); satisfies cᵀb2 ≥ r (to round-off) under a bias.
    pub b2: Vector3<f64>,
    /// TCM-2 velocity change K2⁻¹(b2 − m2), m/s.
    pub dv2: Vector3<f64>,
    /// TCM-3 velocity change K3⁻¹(o3 − b2), m/s.
    pub dv3: Vector3<f64>,
    /// |dv2| + |dv3|, m/s.
    pub total_m_s: f64,
    /// Certified lower bound on the optimal total, m/s (≤ `total_m_s`).
    pub lower_bound_m_s: f64,
    /// Newton steps used.
    pub iterations: usize,
}

fn finite<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> bool {
    m.iter().all(|x| x.is_finite())
}

/// h_μ(z) = t − μ ln(2μt), t = μ + √(μ² + |z|²): the barrier surrogate of |z|.
fn h_mu(z: &Vector3<f64>, mu: f64) -> f64 {
    let t = mu + (mu * mu + z.norm_squared()).sqrt();
    t - mu * (2.0 * mu * t).ln()
}

/// ∇h_μ(z) = z/t and ∇²h_μ(z) = I/t − zzᵀ/(t²s).
fn h_mu_derivatives(z: &Vector3<f64>, mu: f64) -> (Vector3<f64>, Matrix3<f64>) {
    let s = (mu * mu + z.norm_squared()).sqrt();
    let t = mu + s;
    let (it, k) = (1.0 / t, 1.0 / (t * t * s));
    let hess = Matrix3::from_fn(|r, c| if r == c { it } else { 0.0 } - z[r] * z[c] * k);
    (z * it, hess)
}

/// Solve A y = b for symmetric positive definite A (plain Cholesky, lower triangle of A);
/// `None` if A is not numerically positive definite.
fn cholesky_solve<const N: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SVector<f64, N>,
) -> Option<SVector<f64, N>> {
    let mut l = [[0.0; N]; N];
    for j in 0..N {
        let s = a[(j, j)] - l[j][..j].iter().map(|v| v * v).sum::<f64>();
        if s.is_nan() || s <= 0.0 {
            return None;
        }
        let ljj = s.sqrt();
        l[j][j] = ljj;
        for i in j + 1..N {
            let dot: f64 = l[i][..j].iter().zip(&l[j][..j]).map(|(p, q)| p * q).sum();
            l[i][j] = (a[(i, j)] - dot) / ljj;
        }
    }
    let mut y = [0.0; N];
    for i in 0..N {
        let dot: f64 = l[i][..i].iter().zip(&y[..i]).map(|(p, q)| p * q).sum();
        y[i] = (b[i] - dot) / l[i][i];
    }
    for i in (0..N).rev() {
        let dot: f64 = (i + 1..N).map(|k| l[k][i] * y[k]).sum();
        y[i] = (y[i] - dot) / l[i][i];
    }
    Some(SVector::from(y))
}

/// Result of the generic velocity-space solve (normalised units undone).
#[derive(Debug, Clone, Copy)]
struct CoreOut<const N: usize> {
    x: SVector<f64, N>,
    lower: f64,
    iterations: usize,
    /// ΔV of the first TCM (d − Gx) snapped to exactly zero.
    first_zero: bool,
}

/// Newton system of μF_μ at one point (internal).
struct NewtonSystem<const N: usize> {
    grad: SVector<f64, N>,
    hess: SMatrix<f64, N, N>,
    w1: Vector3<f64>,
    h1: Matrix3<f64>,
    lam: f64,
    lam_curv: f64,
}

/// min |d − Gx| + Σ_j |x_j| s.t. âᵀx ≤ β over x ∈ R^N (N = 3·blocks); see the module docs.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Core<const N: usize> {
    g: SMatrix<f64, 3, N>,
    g_t: SMatrix<f64, N, 3>,
    /// Inverses of the 3×3 blocks of G (P⁻¹, Q⁻¹ or R⁻¹; unused entries zero).
    g_inv: [Matrix3<f64>; 2],
    /// Unit constraint normal â (None: unconstrained).
    a: Option<SVector<f64, N>>,
    g_norm: f64,
}

impl<const N: usize> Core<N> {
    const BLOCKS: usize = N / 3;

    fn new(
        g: SMatrix<f64, 3, N>,
        g_inv: [Matrix3<f64>; 2],
        a: Option<SVector<f64, N>>,
    ) -> Result<Self, Joint3Error> {
        if !finite(&g) || g_inv.iter().any(|m| !finite(m)) || a.is_some_and(|a| !finite(&a)) {
            return Err(Joint3Error::NonFinite);
        }
        Ok(Self {
            g,
            g_t: g.transpose(),
            g_inv,
            a,
            g_norm: g.norm(),
        })
    }

    fn block(x: &SVector<f64, N>, j: usize) -> Vector3<f64> {
        x.fixed_rows::<3>(3 * j).into_owned()
    }

    fn feasible(&self, x: &SVector<f64, N>, beta: f64) -> bool {
        self.a.is_none_or(|a| a.dot(x) <= beta)
    }

    fn f(&self, x: &SVector<f64, N>, d: &Vector3<f64>) -> f64 {
        let mut v = (d - self.g * x).norm();
        for j in 0..Self::BLOCKS {
            v += Self::block(x, j).norm();
        }
        v
    }

    /// μ·F_μ(x) (the barrier objective times μ); +∞ outside the half-space.
    fn barrier(&self, x: &SVector<f64, N>, d: &Vector3<f64>, beta: f64, mu: f64) -> f64 {
        let mut v = h_mu(&(d - self.g * x), mu);
        for j in 0..Self::BLOCKS {
            v += h_mu(&Self::block(x, j), mu);
        }
        if let Some(a) = &self.a {
            let slack = beta - a.dot(x);
            if slack.is_nan() || slack <= 0.0 {
                return f64::INFINITY;
            }
            v -= mu * slack.ln();
        }
        v
    }

    /// Gradient and Hessian of μF_μ at x, with the barrier's dual point (w1, λ).
    ///
    /// Kept out of line on purpose: with rustc 1.95 / nalgebra 0.35 in release mode, inlining
    /// this assembly into [`Core::solve`] produced a wrong (indefinite) Hessian on some inputs
    /// (not reproducible in debug builds; the certificate turned it into `NoConvergence`).
    #[inline(never)]
    fn newton_system(
        &self,
        x: &SVector<f64, N>,
        d: &Vector3<f64>,
        beta: f64,
        mu: f64,
    ) -> NewtonSystem<N> {
        let z1 = d - self.g * x;
        let (w1, h1) = h_mu_derivatives(&z1, mu);
        let mut grad = -(self.g_t * w1);
        let mut hess = self.g_t * h1 * self.g;
        for j in 0..Self::BLOCKS {
            let (wj, hj) = h_mu_derivatives(&Self::block(x, j), mu);
            for r in 0..3 {
                grad[3 * j + r] += wj[r];
                for c in 0..3 {
                    hess[(3 * j + r, 3 * j + c)] += hj[(r, c)];
                }
            }
        }
        let (mut lam, mut lam_curv) = (0.0, 0.0);
        if let Some(a) = &self.a {
            let slack = beta - a.dot(x);
            lam = mu / slack;
            lam_curv = lam / slack;
            grad += a * lam;
            hess += a * a.transpose() * lam_curv;
        }
        NewtonSystem {
            grad,
            hess,
            w1,
            h1,
            lam,
            lam_curv,
        }
    }

    /// Certified lower bound from a dual candidate (w1, λ ≥ 0), scaled to feasibility.
    fn lower_bound(&self, w1: &Vector3<f64>, lam: f64, d: &Vector3<f64>, beta: f64) -> f64 {
        let mut v = self.g_t * w1;
        let mut value = w1.dot(d);
        if let Some(a) = &self.a {
            v -= a * lam;
            value -= lam * beta;
        }
        let mut s = w1.norm().max(1.0);
        for j in 0..Self::BLOCKS {
            s = s.max(Self::block(&v, j).norm());
        }
        value / s
    }

    /// Absolute round-off level of f at x (normalised units).
    fn noise(&self, x: &SVector<f64, N>, d: &Vector3<f64>) -> f64 {
        64.0 * f64::EPSILON * (d.norm() + (self.g_norm + 1.0) * x.norm())
    }

    fn solve(&self, d: &Vector3<f64>, beta: f64) -> Result<CoreOut<N>, Joint3Error> {
        let zero = CoreOut {
            x: SVector::zeros(),
            lower: 0.0,
            iterations: 0,
            first_zero: false,
        };
        let dn = d.norm();
        let (x_start, scale) = match &self.a {
            None => (SVector::zeros(), dn),
            Some(a) => {
                let tau = 0.1 * (beta.abs() + dn);
                if tau == 0.0 {
                    return Ok(zero); // d = 0 and β = 0: x = 0 is feasible and costs nothing
                }
                let x = if beta >= tau {
                    SVector::zeros()
                } else {
                    a * (beta - tau)
                };
                (x, self.f(&x, d))
            }
        };
        if !scale.is_finite() || !beta.is_finite() {
            return Err(Joint3Error::NonFinite);
        }
        if scale == 0.0 {
            return Ok(zero); // d = 0 and x = 0 feasible
        }
        let d = d / scale;
        let beta = beta / scale;
        let mut x = x_start / scale;
        let mut mu = MU0;
        let mut upper = f64::INFINITY;
        let mut lower = f64::NEG_INFINITY;
        let mut x_best = x;
        let mut iterations = 0;
        let mut bar = self.barrier(&x, &d, beta, mu);
        // Barrier degree ν: 2 per norm, 1 for the half-space.
        let nu = (2 * (Self::BLOCKS + 1) + usize::from(self.a.is_some())) as f64;
        'path: while mu >= MU_MIN && iterations < MAX_ITERATIONS {
            // μ small enough that the central-path gap νμ is well inside the tolerance: no
            // further μ reduction, Newton runs to (quadratic) convergence instead.
            let last = NU_MARGIN * nu * mu <= GAP_TOL * upper.min(1.0);
            loop {
                // Derivatives of μF_μ and the barrier's dual point at x.
                let sys = self.newton_system(&x, &d, beta, mu);
                let (grad, hess, w1, h1, lam, lam_curv) =
                    (sys.grad, sys.hess, sys.w1, sys.h1, sys.lam, sys.lam_curv);
                // Certificate: U from f at x, L from the dual point.
                let fx = self.f(&x, &d);
                if fx < upper {
                    upper = fx;
                    x_best = x;
                }
                lower = lower.max(self.lower_bound(&w1, lam, &d, beta));
                // Newton direction on F_μ.
                let step = cholesky_solve(&hess, &grad).map(|p| -p);
                let dec2 = step.map_or(f64::NAN, |p| -grad.dot(&p) / mu);
                if let Some(p) = step.filter(finite) {
                    // Newton-corrected dual point (exactly stationary for the linearised
                    // optimality conditions; off-centre error second order in the step).
                    let w1c = w1 - h1 * (self.g * p);
                    let lamc = self
                        .a
                        .map_or(0.0, |a| (lam + lam_curv * a.dot(&p)).max(0.0));
                    lower = lower.max(self.lower_bound(&w1c, lamc, &d, beta));
                }
                if upper - lower <= (GAP_TOL * upper).max(self.noise(&x_best, &d)) {
                    break 'path;
                }
                if iterations >= MAX_ITERATIONS {
                    break 'path;
                }
                let Some(p) = step else {
                    break 'path;
                };
                if !dec2.is_finite() || !finite(&p) {
                    break 'path;
                }
                if dec2 <= CENTER_TOL && !last || dec2 <= CONVERGED_DEC2 {
                    break; // centred (or converged at the last μ): next μ
                }
                let dec = dec2.sqrt();
                let mut alpha = if dec > 0.25 { 1.0 / (1.0 + dec) } else { 1.0 };
                let tol = 4.0 * f64::EPSILON * (bar.abs() + 1.0);
                let mut moved = false;
                for _ in 0..MAX_HALVINGS {
                    let xt = x + p * alpha;
                    let bt = self.barrier(&xt, &d, beta, mu);
                    if bt <= bar + tol {
                        x = xt;
                        bar = bt;
                        moved = true;
                        break;
                    }
                    alpha *= 0.5;
                }
                iterations += 1;
                if !moved {
                    break; // round-off: cannot improve at this μ
                }
            }
            // Next μ: a factor KAPPA down, but not below what the gap target needs.
            let target = GAP_TOL * upper.min(1.0) / (NU_MARGIN * nu);
            mu = if last {
                mu / KAPPA
            } else {
                (mu / KAPPA).max(target)
            };
            bar = self.barrier(&x, &d, beta, mu);
        }

        // Snap vanishing ΔVs to exactly zero when still certified.
        let mut first_zero = false;
        let accept = |fx: f64, xs: &SVector<f64, N>, upper: f64| {
            fx - lower <= (GAP_TOL * fx).max(self.noise(xs, &d)) || fx <= upper
        };
        for j in 0..Self::BLOCKS {
            if Self::block(&x_best, j).norm() <= SNAP * upper {
                let mut xs = x_best;
                for r in 0..3 {
                    xs[3 * j + r] = 0.0;
                }
                let fs = self.f(&xs, &d);
                if self.feasible(&xs, beta) && accept(fs, &xs, upper) {
                    x_best = xs;
                    upper = fs;
                }
            }
        }
        if (d - self.g * x_best).norm() <= SNAP * upper {
            // ΔV1 = 0: solve G_j x_j = d − Σ_{i≠j} G_i x_i for the largest block j.
            let mut jm = 0;
            for j in 1..Self::BLOCKS {
                if Self::block(&x_best, j).norm() > Self::block(&x_best, jm).norm() {
                    jm = j;
                }
            }
            let mut rest = d;
            for j in (0..Self::BLOCKS).filter(|&j| j != jm) {
                rest -= self.g.fixed_columns::<3>(3 * j) * Self::block(&x_best, j);
            }
            let mut xs = x_best;
            let xj = self.g_inv[jm] * rest;
            for r in 0..3 {
                xs[3 * jm + r] = xj[r];
            }
            let mut fs = 0.0;
            for j in 0..Self::BLOCKS {
                fs += Self::block(&xs, j).norm();
            }
            if self.feasible(&xs, beta) && accept(fs, &xs, upper) {
                x_best = xs;
                upper = fs;
                first_zero = true;
            }
        }

        if !upper.is_finite() || !finite(&x_best) {
            return Err(Joint3Error::NonFinite);
        }
        let gap_abs = (upper - lower).max(0.0);
        let rel_gap = if upper > 0.0 { gap_abs / upper } else { 0.0 };
        if rel_gap > REQUIRED_GAP && gap_abs > self.noise(&x_best, &d) {
            return Err(Joint3Error::NoConvergence {
                gap: rel_gap,
                iterations,
            });
        }
        Ok(CoreOut {
            x: x_best * scale,
            lower: lower.min(upper) * scale,
            iterations,
            first_zero,
        })
    }
}

/// The radial bias cᵀb2 ≥ r.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Bias {
    /// Unit direction c.
    c: Vector3<f64>,
    r: f64,
    /// |K3ᵀc|, m per m/s.
    a_norm: f64,
}

/// The joint three-TCM optimiser for one (K1, K2, K3, bias) set: all matrix work is done once
/// in [`Joint3::new`]; the solves are allocation-free (fixed-size `nalgebra` types only).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Joint3 {
    k1_inv: Matrix3<f64>,
    k2_inv: Matrix3<f64>,
    k2: Matrix3<f64>,
    k3: Matrix3<f64>,
    /// P = K1⁻¹K2.
    p: Matrix3<f64>,
    /// Q = K1⁻¹K3.
    q: Matrix3<f64>,
    /// R = K2⁻¹K3.
    r: Matrix3<f64>,
    bias: Option<Bias>,
    three: Core<6>,
    two: Core<3>,
}

impl Joint3 {
    /// Precompute the inverses and products for (K1, K2, K3) and the optional radial bias
    /// (c, r): TCM-2's aimpoint must satisfy cᵀb2 ≥ r (c is normalised here; r in metres).
    ///
    /// # Errors
    /// [`Joint3Error::NonFinite`] for a non-finite entry, [`Joint3Error::Singular`] when a K
    /// is (numerically) singular, [`Joint3Error::InvalidBias`] for c = 0.
    pub fn new(
        k1: &Matrix3<f64>,
        k2: &Matrix3<f64>,
        k3: &Matrix3<f64>,
        radial: Option<(Vector3<f64>, f64)>,
    ) -> Result<Self, Joint3Error> {
        let k1_inv = equilibrated_inverse(k1)?;
        let k2_inv = equilibrated_inverse(k2)?;
        let k3_inv = equilibrated_inverse(k3)?;
        let p = k1_inv * k2;
        let q = k1_inv * k3;
        let r = k2_inv * k3;
        let bias = match radial {
            None => None,
            Some((c, r)) => {
                if !finite(&c) || !r.is_finite() {
                    return Err(Joint3Error::NonFinite);
                }
                let n = c.norm();
                if n == 0.0 {
                    return Err(Joint3Error::InvalidBias);
                }
                let c = c / n;
                let a_norm = (k3.transpose() * c).norm();
                if !a_norm.is_finite() || a_norm == 0.0 {
                    return Err(Joint3Error::NonFinite);
                }
                Some(Bias { c, r, a_norm })
            }
        };
        let a3 = bias.map(|b| k3.transpose() * b.c / b.a_norm);
        let a6 = a3.map(|a| {
            let mut v = SVector::<f64, 6>::zeros();
            v.fixed_rows_mut::<3>(3).copy_from(&a);
            v
        });
        let mut g6 = SMatrix::<f64, 3, 6>::zeros();
        g6.fixed_columns_mut::<3>(0).copy_from(&p);
        g6.fixed_columns_mut::<3>(3).copy_from(&q);
        // P⁻¹ = K2⁻¹K1, Q⁻¹ = K3⁻¹K1, R⁻¹ = K3⁻¹K2.
        let three = Core::new(g6, [k2_inv * k1, k3_inv * k1], a6)?;
        let two = Core::new(r, [k3_inv * k2, Matrix3::zeros()], a3)?;
        Ok(Self {
            k1_inv,
            k2_inv,
            k2: *k2,
            k3: *k3,
            p,
            q,
            r,
            bias,
            three,
            two,
        })
    }

    /// β = (cᵀo3 − r)/|K3ᵀc| (m/s), 0 without a bias (unused then).
    fn beta(&self, o3: &Vector3<f64>) -> f64 {
        self.bias.map_or(0.0, |b| (b.c.dot(o3) - b.r) / b.a_norm)
    }

    /// Joint TCM-1/2/3 plan at TCM-1 for the miss `m1` seen at TCM-1 and the final aimpoint
    /// offset `o3` (target units m, m, s). See the module docs for the method.
    ///
    /// # Errors
    /// [`Joint3Error::NonFinite`] for non-finite inputs or intermediates,
    /// [`Joint3Error::NoConvergence`] if the certified gap stays above 1e-6.
    pub fn solve_at_tcm1(
        &self,
        m1: &Vector3<f64>,
        o3: &Vector3<f64>,
    ) -> Result<Joint3Solution, Joint3Error> {
        if !finite(m1) || !finite(o3) {
            return Err(Joint3Error::NonFinite);
        }
        let d = self.k1_inv * (o3 - m1);
        if !finite(&d) {
            return Err(Joint3Error::NonFinite);
        }
        let out = self.three.solve(&d, self.beta(o3))?;
        let u2: Vector3<f64> = out.x.fixed_rows::<3>(0).into_owned();
        let u3: Vector3<f64> = out.x.fixed_rows::<3>(3).into_owned();
        let b2 = o3 - self.k3 * u3;
        let (b1, dv1) = if out.first_zero {
            (*m1, Vector3::zeros())
        } else {
            (b2 - self.k2 * u2, d - self.p * u2 - self.q * u3)
        };
        let total = dv1.norm() + u2.norm() + u3.norm();
        if !finite(&b1) || !finite(&b2) || !total.is_finite() {
            return Err(Joint3Error::NonFinite);
        }
        Ok(Joint3Solution {
            b1,
            b2,
            dv1,
            dv2: u2,
            dv3: u3,
            total_m_s: total,
            lower_bound_m_s: out.lower.min(total),
            iterations: out.iterations,
        })
    }

    /// Receding-horizon TCM-2/3 plan at TCM-2 for the miss `m2` seen at TCM-2 and the final
    /// aimpoint offset `o3`, with the same bias on b2. Without a bias this is the 2-TCM
    /// problem of `joint.rs` with (K1, K2) → (K2, K3).
    ///
    /// # Errors
    /// As [`Joint3::solve_at_tcm1`].
    pub fn solve_at_tcm2(
        &self,
        m2: &Vector3<f64>,
        o3: &Vector3<f64>,
    ) -> Result<Joint2Solution, Joint3Error> {
        if !finite(m2) || !finite(o3) {
            return Err(Joint3Error::NonFinite);
        }
        let e = self.k2_inv * (o3 - m2);
        if !finite(&e) {
            return Err(Joint3Error::NonFinite);
        }
        let out = self.two.solve(&e, self.beta(o3))?;
        let u3 = out.x;
        let (b2, dv2) = if out.first_zero {
            (*m2, Vector3::zeros())
        } else {
            (o3 - self.k3 * u3, e - self.r * u3)
        };
        let total = dv2.norm() + u3.norm();
        if !finite(&b2) || !total.is_finite() {
            return Err(Joint3Error::NonFinite);
        }
        Ok(Joint2Solution {
            b2,
            dv2,
            dv3: u3,
            total_m_s: total,
            lower_bound_m_s: out.lower.min(total),
            iterations: out.iterations,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::test_rng::Rng;

    impl Rng {
        /// Well-conditioned core Q1 diag(σ) Q2, σ ∈ [10^-0.75, 10^0.75].
        fn conditioned_core(&mut self) -> Matrix3<f64> {
            let s = Vector3::new(
                10f64.powf(self.range(-0.75, 0.75)),
                10f64.powf(self.range(-0.75, 0.75)),
                10f64.powf(self.range(-0.75, 0.75)),
            );
            self.rotation() * Matrix3::from_diagonal(&s) * self.rotation()
        }
        /// Target-space row scaling: ≈1, or like B ~1e8 m and time ~1e4 s per m/s.
        fn target_row_scale(&mut self, bad: bool) -> Matrix3<f64> {
            if bad {
                Matrix3::from_diagonal(&Vector3::new(
                    1e8 * 10f64.powf(self.range(-0.5, 0.5)),
                    1e8 * 10f64.powf(self.range(-0.5, 0.5)),
                    1e4 * 10f64.powf(self.range(-1.0, 1.0)),
                ))
            } else {
                Matrix3::identity()
            }
        }
        /// (K1, K2, K3) in common target units; `mode` steers towards corner optima:
        /// 0 independent, 1 TCM-2 weak (ΔV2 = 0), 2 TCM-1 weak (ΔV1 = 0), 3 TCM-3 weak
        /// (ΔV3 = 0 unless the bias needs it), 4 perturbed copies of one K.
        fn triple(&mut self, bad: bool, mode: usize) -> [Matrix3<f64>; 3] {
            let s = self.target_row_scale(bad);
            let mut k = [0; 3].map(|_| self.conditioned_core() * 10f64.powf(self.range(-0.7, 0.7)));
            let near = |rng: &mut Self, m: &Matrix3<f64>, c: f64| {
                let e = rng.range(0.0, 0.2);
                m * (Matrix3::identity() + rng.gauss33() * e) * c
            };
            match mode {
                1 => k[1] = near(self, &k[0], 0.3),
                2 => k[0] = near(self, &k[1], 0.2),
                3 => k[2] = near(self, &k[0], 0.2),
                4 => {
                    let c = [self.range(0.5, 2.0), self.range(0.5, 2.0)];
                    k[1] = near(self, &k[0], c[0]);
                    k[2] = near(self, &k[0], c[1]);
                }
                _ => {}
            }
            k.map(|m| s * m)
        }
        fn miss(&mut self, bad: bool) -> Vector3<f64> {
            let scale = if bad {
                Vector3::new(1e6, 1e6, 30.0)
            } else {
                Vector3::new(1.0, 1.0, 1.0)
            } * 10f64.powf(self.range(-1.0, 1.0));
            self.gauss3().component_mul(&scale)
        }
        /// A radial bias (c, r): c in the B-plane when `bad`, r up to twice the miss size.
        fn bias(&mut self, bad: bool, m: &Vector3<f64>) -> Option<(Vector3<f64>, f64)> {
            if self.uniform() < 0.25 {
                return None;
            }
            let c = if bad {
                let th = self.range(0.0, std::f64::consts::TAU);
                Vector3::new(th.cos(), th.sin(), 0.0)
            } else {
                self.gauss3().normalize()
            };
            let size = if bad { m.xy().norm() } else { m.norm() };
            Some((c, self.range(0.0, 2.0) * size))
        }
    }

    /// A convex function with a subgradient oracle: x ↦ (f(x), g ∈ ∂f(x)).
    type Oracle<'a, const N: usize> = &'a dyn Fn(&SVector<f64, N>) -> (f64, SVector<f64, N>);

    /// Independent reference: deep-cut ellipsoid method on a convex f with subgradient oracle
    /// `fg`, optional half-space aᵀx ≤ b, optimum known inside the ball |x| ≤ `radius`.
    /// Returns (best feasible f, certified lower bound f(x_k) − √(gᵀEg)).
    fn ellipsoid<const N: usize>(
        fg: Oracle<'_, N>,
        cons: Option<(SVector<f64, N>, f64)>,
        radius: f64,
    ) -> (f64, f64) {
        let n = N as f64;
        let mut x = SVector::<f64, N>::zeros();
        let mut e = SMatrix::<f64, N, N>::identity() * (radius * radius);
        let (mut upper, mut lower) = (f64::INFINITY, f64::NEG_INFINITY);
        for _ in 0..40_000 {
            let (g, h, fx) = match cons {
                Some((a, b)) if a.dot(&x) > b => (a, a.dot(&x) - b, None),
                _ => {
                    let (fx, g) = fg(&x);
                    upper = upper.min(fx);
                    (g, fx - upper, Some(fx))
                }
            };
            let eg = e * g;
            let geg = g.dot(&eg);
            if geg.is_nan() || geg <= 0.0 {
                if let Some(fx) = fx {
                    lower = lower.max(fx.min(upper)); // zero subgradient: optimal
                }
                break;
            }
            let sq = geg.sqrt();
            if let Some(fx) = fx {
                lower = lower.max(fx - sq);
            }
            if upper - lower <= 1e-13 * upper {
                break;
            }
            let alpha = (h / sq).min(0.9);
            let egt = eg / sq;
            x -= egt * ((1.0 + n * alpha) / (n + 1.0));
            let sigma = 2.0 * (1.0 + n * alpha) / ((n + 1.0) * (1.0 + alpha));
            e = (e - egt * egt.transpose() * sigma)
                * (n * n * (1.0 - alpha * alpha) / (n * n - 1.0));
            e = (e + e.transpose()) * 0.5;
        }
        (upper, lower)
    }

    fn unit_or_zero(v: &Vector3<f64>) -> Vector3<f64> {
        let n = v.norm();
        if n > 0.0 { v / n } else { Vector3::zeros() }
    }

    /// Reference for the TCM-1 problem, computed with LU solves of the raw K (independent of
    /// the solver's equilibrated inverses): (U_ref, L_ref).
    fn reference3(
        k: &[Matrix3<f64>; 3],
        bias: Option<(Vector3<f64>, f64)>,
        m1: &Vector3<f64>,
        o3: &Vector3<f64>,
    ) -> (f64, f64) {
        let lu1 = k[0].lu();
        let p = lu1.solve(&k[1]).expect("K1");
        let q = lu1.solve(&k[2]).expect("K1");
        let fg = |x: &SVector<f64, 6>| {
            let u2: Vector3<f64> = x.fixed_rows::<3>(0).into_owned();
            let u3: Vector3<f64> = x.fixed_rows::<3>(3).into_owned();
            let dv1 = lu1.solve(&(o3 - k[2] * u3 - k[1] * u2 - m1)).expect("K1");
            let w = unit_or_zero(&dv1);
            let mut g = SVector::<f64, 6>::zeros();
            g.fixed_rows_mut::<3>(0)
                .copy_from(&(-(p.transpose() * w) + unit_or_zero(&u2)));
            g.fixed_rows_mut::<3>(3)
                .copy_from(&(-(q.transpose() * w) + unit_or_zero(&u3)));
            (dv1.norm() + u2.norm() + u3.norm(), g)
        };
        let cons = bias.map(|(c, r)| {
            let c = c.normalize();
            let mut a = SVector::<f64, 6>::zeros();
            a.fixed_rows_mut::<3>(3).copy_from(&(k[2].transpose() * c));
            (a, c.dot(o3) - r)
        });
        // A feasible point: u2 = 0, u3 = 0 or the minimum-norm u3 on the bias plane.
        let mut xf = SVector::<f64, 6>::zeros();
        if let Some((a, b)) = cons
            && b < 0.0
        {
            xf = a * (b / a.norm_squared());
        }
        let radius = 1.01 * fg(&xf).0;
        ellipsoid(&fg, cons, radius)
    }

    /// Reference for the TCM-2 problem (same construction in R³).
    fn reference2(
        k2: &Matrix3<f64>,
        k3: &Matrix3<f64>,
        bias: Option<(Vector3<f64>, f64)>,
        m2: &Vector3<f64>,
        o3: &Vector3<f64>,
    ) -> (f64, f64) {
        let lu2 = k2.lu();
        let r = lu2.solve(k3).expect("K2");
        let fg = |u3: &SVector<f64, 3>| {
            let dv2 = lu2.solve(&(o3 - k3 * u3 - m2)).expect("K2");
            let g = -(r.transpose() * unit_or_zero(&dv2)) + unit_or_zero(u3);
            (dv2.norm() + u3.norm(), g)
        };
        let cons = bias.map(|(c, r)| {
            let c = c.normalize();
            (k3.transpose() * c, c.dot(o3) - r)
        });
        let mut xf = Vector3::zeros();
        if let Some((a, b)) = cons
            && b < 0.0
        {
            xf = a * (b / a.norm_squared());
        }
        let radius = 1.01 * fg(&xf).0;
        ellipsoid(&fg, cons, radius)
    }

    /// f recomputed from the returned aimpoints with LU solves of the raw K.
    fn f3_from_b(
        k: &[Matrix3<f64>; 3],
        m1: &Vector3<f64>,
        o3: &Vector3<f64>,
        s: &Joint3Solution,
    ) -> f64 {
        let dv1 = k[0].lu().solve(&(s.b1 - m1)).expect("K1");
        let dv2 = k[1].lu().solve(&(s.b2 - s.b1)).expect("K2");
        let dv3 = k[2].lu().solve(&(o3 - s.b2)).expect("K3");
        dv1.norm() + dv2.norm() + dv3.norm()
    }

    /// Bias margin cᵀb2 − r and its round-off scale.
    fn margin(bias: Option<(Vector3<f64>, f64)>, b2: &Vector3<f64>) -> Option<(f64, f64)> {
        bias.map(|(c, r)| {
            let c = c.normalize();
            (c.dot(b2) - r, 1e-9 * (b2.norm() + r.abs()) + 1e-12)
        })
    }

    #[derive(Default, Debug)]
    struct Stats {
        n: usize,
        max_excess: f64,
        min_excess: f64,
        max_ref_gap: f64,
        max_gap: f64,
        n_gap_1e9: usize,
        active: usize,
        inactive: usize,
        unbiased: usize,
        zero: [usize; 3],
        max_it: usize,
    }

    impl Stats {
        fn new() -> Self {
            Self {
                min_excess: f64::INFINITY,
                max_excess: f64::NEG_INFINITY,
                ..Default::default()
            }
        }
        /// Record and check one solve against its reference (U_ref, L_ref).
        fn check(&mut self, name: &str, total: f64, lower: f64, it: usize, refr: (f64, f64)) {
            let (u_ref, l_ref) = refr;
            let excess = (total - u_ref) / u_ref;
            let gap = (total - lower) / total;
            self.n += 1;
            self.max_excess = self.max_excess.max(excess);
            self.min_excess = self.min_excess.min(excess);
            self.max_ref_gap = self.max_ref_gap.max((u_ref - l_ref) / u_ref);
            self.max_gap = self.max_gap.max(gap);
            self.n_gap_1e9 += usize::from(gap <= 1e-9);
            self.max_it = self.max_it.max(it);
            assert!(
                total <= u_ref * (1.0 + 1e-6),
                "{name}: expected f ≤ reference {u_ref:.15e} (1 + 1e-6), got {total:.15e}"
            );
            assert!(
                total >= l_ref * (1.0 - 1e-9),
                "{name}: expected f ≥ reference lower bound {l_ref:.15e}, got {total:.15e}"
            );
            assert!(
                lower <= u_ref * (1.0 + 1e-12) && lower <= total,
                "{name}: expected certificate L ≤ min(U_ref {u_ref:e}, f {total:e}), got {lower:e}"
            );
            assert!(
                gap <= 1e-6,
                "{name}: expected certified gap ≤ 1e-6, got {gap:e}"
            );
        }
        fn bias(&mut self, m: Option<(f64, f64)>, name: &str) {
            match m {
                None => self.unbiased += 1,
                Some((marg, tol)) => {
                    assert!(
                        marg >= -tol,
                        "{name}: expected cᵀb2 − r ≥ −{tol:e} (round-off), got {marg:e}"
                    );
                    if marg <= 1e3 * tol {
                        self.active += 1;
                    } else {
                        self.inactive += 1;
                    }
                }
            }
        }
    }

    fn is_zero(v: &Vector3<f64>, total: f64) -> bool {
        v.norm() <= 1e-9 * total
    }

    #[test]
    fn ellipsoid_reference_random_cases_tcm1_and_tcm2() {
        let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
        let mut s3 = Stats::new();
        let mut s2 = Stats::new();
        for case in 0..300 {
            let bad = rng.uniform() < 0.7;
            let mode = case % 5;
            let k = rng.triple(bad, mode);
            let m1 = rng.miss(bad);
            let o3 = if rng.uniform() < 0.7 {
                Vector3::zeros()
            } else {
                rng.miss(bad) * 0.1
            };
            let bias = rng.bias(bad, &m1);
            let opt = Joint3::new(&k[0], &k[1], &k[2], bias).expect("invertible");
            let name = format!("case {case} mode {mode} bad {bad} bias {}", bias.is_some());
            let s = opt.solve_at_tcm1(&m1, &o3).expect("solve_at_tcm1");
            let refr = reference3(&k, bias, &m1, &o3);
            s3.check(&name, s.total_m_s, s.lower_bound_m_s, s.iterations, refr);
            s3.bias(margin(bias, &s.b2), &name);
            for (i, dv) in [s.dv1, s.dv2, s.dv3].iter().enumerate() {
                s3.zero[i] += usize::from(is_zero(dv, s.total_m_s));
            }
            let fb = f3_from_b(&k, &m1, &o3, &s);
            assert!(
                (fb - s.total_m_s).abs() <= 1e-8 * s.total_m_s,
                "{name}: expected f from b1, b2 = {fb:.15e}, got total {:.15e}",
                s.total_m_s
            );
            // Receding horizon at TCM-2 with a miss of the same size.
            let m2 = rng.miss(bad);
            let t = opt.solve_at_tcm2(&m2, &o3).expect("solve_at_tcm2");
            let refr = reference2(&k[1], &k[2], bias, &m2, &o3);
            s2.check(
                &format!("{name} (TCM-2)"),
                t.total_m_s,
                t.lower_bound_m_s,
                t.iterations,
                refr,
            );
            s2.bias(margin(bias, &t.b2), &name);
            s2.zero[1] += usize::from(is_zero(&t.dv2, t.total_m_s));
            s2.zero[2] += usize::from(is_zero(&t.dv3, t.total_m_s));
        }
        for (what, st) in [("TCM-1 (3 TCMs)", &s3), ("TCM-2 (2 TCMs)", &s2)] {
            println!(
                "ellipsoid reference, {what}: {} cases; expected (f − U_ref)/U_ref ≤ 1e-6, got range \
                 [{:.3e}, {:.3e}] (reference's own certified gap ≤ {:.3e}); certified gap max {:.3e}, \
                 ≤ 1e-9 in {}/{}; bias active {}, inactive {}, none {}; zero ΔV1/ΔV2/ΔV3 {:?}; max Newton steps {}",
                st.n,
                st.min_excess,
                st.max_excess,
                st.max_ref_gap,
                st.max_gap,
                st.n_gap_1e9,
                st.n,
                st.active,
                st.inactive,
                st.unbiased,
                st.zero,
                st.max_it
            );
            assert!(st.active > 0 && st.inactive > 0 && st.unbiased > 0);
        }
        assert!(
            s3.zero.iter().all(|&z| z > 0),
            "all three corner kinds at TCM-1"
        );
        assert!(
            s2.zero[1] > 0 && s2.zero[2] > 0,
            "both corner kinds at TCM-2"
        );
    }

    #[test]
    fn two_tcm_limit_when_tcm3_is_expensive_matches_ellipsoid_and_2tcm_solver() {
        // K3 = 1e-4 × K: TCM-3 costs 1e4 times more per unit target change, so ΔV3 = 0 and the
        // 3-TCM problem is the 2-TCM problem |K1⁻¹(b − m1)| + |K2⁻¹(o3 − b)| of joint.rs.
        let mut rng = Rng(0xD1B5_4A32_D192_ED03);
        let (mut worst_ref, mut worst_two): (f64, f64) = (f64::NEG_INFINITY, 0.0);
        let n = 200;
        for case in 0..n {
            let bad = rng.uniform() < 0.7;
            let [k1, k2, k3] = rng.triple(bad, case % 5);
            let k3 = k3 * 1e-4;
            let m1 = rng.miss(bad);
            let o3 = if case % 3 == 0 {
                rng.miss(bad) * 0.1
            } else {
                Vector3::zeros()
            };
            let s = Joint3::new(&k1, &k2, &k3, None)
                .expect("invertible")
                .solve_at_tcm1(&m1, &o3)
                .expect("solve_at_tcm1");
            // The same 2-TCM problem through the TCM-2 solver with (K2, K3) := (K1, K2).
            let t = Joint3::new(&k1, &k1, &k2, None)
                .expect("invertible")
                .solve_at_tcm2(&m1, &o3)
                .expect("solve_at_tcm2");
            let (u_ref, l_ref) = reference2(&k1, &k2, None, &m1, &o3);
            println!(
                "2-TCM limit case {case}: expected f = {u_ref:.12e} (ellipsoid, 2-TCM), got 3-TCM {:.12e}, 2-TCM solver {:.12e}",
                s.total_m_s, t.total_m_s
            );
            assert_eq!(s.dv3, Vector3::zeros(), "case {case}: expected ΔV3 = 0");
            assert_eq!(s.b2, o3, "case {case}: expected b2 = o3");
            assert!(s.total_m_s <= u_ref * (1.0 + 1e-6) && s.total_m_s >= l_ref * (1.0 - 1e-9));
            worst_ref = worst_ref.max((s.total_m_s - u_ref) / u_ref);
            let rel = (s.total_m_s - t.total_m_s).abs() / t.total_m_s;
            worst_two = worst_two.max(rel);
            assert!(
                rel <= 2e-9,
                "case {case}: expected 3-TCM = 2-TCM {:.15e}, got {:.15e}",
                t.total_m_s,
                s.total_m_s
            );
        }
        println!(
            "2-TCM limit ({n} cases): expected (f − U_ref)/U_ref ≤ 1e-6, got max {worst_ref:.3e}; \
             |f_3TCM − f_2TCM|/f expected ≤ 2e-9, got max {worst_two:.3e}"
        );
    }

    #[test]
    fn analytic_scalar_multiples_of_one_k() {
        let mut rng = Rng(7);
        let k = Matrix3::from_diagonal(&Vector3::new(2.3e8, 0.7e8, 4.1e3)) * rng.conditioned_core();
        let m1 = Vector3::new(3.0e6, -1.2e6, 40.0);
        let o3 = Vector3::new(1.0e5, 2.0e5, -3.0);
        let d = k.lu().solve(&(o3 - m1)).expect("K").norm();
        // (a) No bias, K2 = c2 K1, K3 = c3 K1: f* = |d|/max(1, c2, c3), all at the best TCM.
        for (c2, c3) in [(0.5, 0.3), (2.0, 0.5), (0.5, 3.0), (2.0, 3.0), (0.999, 0.2)] {
            let s = Joint3::new(&k, &(k * c2), &(k * c3), None)
                .expect("invertible")
                .solve_at_tcm1(&m1, &o3)
                .expect("solve");
            let c_max: f64 = 1f64.max(c2).max(c3);
            let expected = d / c_max;
            println!(
                "analytic c2 = {c2}, c3 = {c3}: expected {expected:.12e}, got {:.12e} ({} it)",
                s.total_m_s, s.iterations
            );
            assert!((s.total_m_s - expected).abs() <= 1e-9 * expected);
            let zeros = [s.dv1, s.dv2, s.dv3].map(|v| v == Vector3::zeros());
            let best = if c_max == 1.0 {
                0
            } else if c_max == c2 {
                1
            } else {
                2
            };
            for (i, z) in zeros.iter().enumerate() {
                assert_eq!(
                    *z,
                    i != best,
                    "c2 = {c2}, c3 = {c3}: ΔV{} zero = {z}",
                    i + 1
                );
            }
        }
        // (b) Bias, K_k = κ_k K, m1 = o3 = 0: f* = (r/|Kᵀc|)(1/max(κ1, κ2) + 1/κ3), and at
        // TCM-2 (m2 = 0): (r/|Kᵀc|)(1/κ2 + 1/κ3).
        let c = Vector3::new(0.6, 0.8, 0.0);
        let r = 5e5;
        let z = Vector3::zeros();
        let base = r / (k.transpose() * c).norm();
        for (k1s, k2s, k3s) in [
            (1.0, 0.5, 0.3),
            (0.5, 1.0, 2.0),
            (1.0, 1.0, 1.0),
            (0.2, 3.0, 0.7),
        ] {
            let opt = Joint3::new(&(k * k1s), &(k * k2s), &(k * k3s), Some((c, r))).expect("ok");
            let s = opt.solve_at_tcm1(&z, &z).expect("solve");
            let expected = base * (1.0 / f64::max(k1s, k2s) + 1.0 / k3s);
            let t = opt.solve_at_tcm2(&z, &z).expect("solve");
            let expected2 = base * (1.0 / k2s + 1.0 / k3s);
            println!(
                "analytic bias κ = ({k1s}, {k2s}, {k3s}): expected {expected:.12e} / {expected2:.12e}, \
                 got {:.12e} / {:.12e}; cᵀb2 − r = {:e} m",
                s.total_m_s,
                t.total_m_s,
                c.dot(&s.b2) - r
            );
            assert!((s.total_m_s - expected).abs() <= 1e-9 * expected);
            assert!((t.total_m_s - expected2).abs() <= 1e-9 * expected2);
            assert!(c.dot(&s.b2) - r >= -1e-6 && c.dot(&t.b2) - r >= -1e-6);
        }
        // (c) The joint.rs example at TCM-2, K3 = c K2, no bias: f* = |K2⁻¹(o3 − m2)|/max(1, c).
        for cc in [0.1, 0.5, 0.999, 1.001, 2.0, 10.0] {
            let t = Joint3::new(&k, &k, &(k * cc), None)
                .expect("ok")
                .solve_at_tcm2(&m1, &o3)
                .expect("solve");
            let expected = d / cc.max(1.0);
            println!(
                "analytic TCM-2 c = {cc}: expected {expected:.12e}, got {:.12e}",
                t.total_m_s
            );
            assert!((t.total_m_s - expected).abs() <= 1e-9 * expected);
            if cc < 1.0 {
                assert_eq!(t.b2, o3);
            } else {
                assert_eq!(t.b2, m1);
            }
        }
    }

    #[test]
    fn duality_certificate_brackets_the_optimum() {
        // L ≤ f* ≤ f with f* bracketed independently by the ellipsoid method [L_ref, U_ref].
        let mut rng = Rng(0x2545_F491_4F6C_DD1D);
        let n = 200;
        let (mut max_gap, mut max_l_over_uref): (f64, f64) = (0.0, f64::NEG_INFINITY);
        for case in 0..n {
            let bad = rng.uniform() < 0.7;
            let k = rng.triple(bad, case % 5);
            let m1 = rng.miss(bad);
            let bias = rng.bias(bad, &m1);
            let z = Vector3::zeros();
            let s = Joint3::new(&k[0], &k[1], &k[2], bias)
                .expect("ok")
                .solve_at_tcm1(&m1, &z)
                .expect("solve");
            let (u_ref, l_ref) = reference3(&k, bias, &m1, &z);
            let gap = (s.total_m_s - s.lower_bound_m_s) / s.total_m_s;
            max_gap = max_gap.max(gap);
            max_l_over_uref = max_l_over_uref.max((s.lower_bound_m_s - u_ref) / u_ref);
            assert!(
                s.lower_bound_m_s <= u_ref * (1.0 + 1e-12) && l_ref <= s.total_m_s * (1.0 + 1e-12),
                "case {case}: expected L {:e} ≤ U_ref {u_ref:e} and L_ref {l_ref:e} ≤ f {:e}",
                s.lower_bound_m_s,
                s.total_m_s
            );
            assert!(gap <= 1e-9 || s.total_m_s - s.lower_bound_m_s <= 1e-12 * s.total_m_s.max(1.0));
        }
        println!(
            "certificate ({n} cases): expected L ≤ U_ref, got max (L − U_ref)/U_ref = {max_l_over_uref:.3e}; \
             expected (f − L)/f ≤ 1e-9, got max {max_gap:.3e}"
        );
    }

    #[test]
    fn errors_and_degenerate_inputs() {
        let k = Matrix3::new(1e8, 2e7, -3e7, -4e7, 9e7, 1e7, 300.0, -800.0, 1200.0);
        let c = Vector3::new(1.0, 0.0, 0.0);
        let zero_row = Matrix3::new(1e8, 2e7, -3e7, 0.0, 0.0, 0.0, 300.0, -800.0, 1200.0);
        let mut nan = k;
        nan[(1, 2)] = f64::NAN;
        let cases = [
            (
                "singular K2",
                Joint3::new(&k, &zero_row, &k, None).err(),
                Some(Joint3Error::Singular),
            ),
            (
                "NaN K3",
                Joint3::new(&k, &k, &nan, None).err(),
                Some(Joint3Error::NonFinite),
            ),
            (
                "zero c",
                Joint3::new(&k, &k, &k, Some((Vector3::zeros(), 1.0))).err(),
                Some(Joint3Error::InvalidBias),
            ),
            (
                "regular",
                Joint3::new(&k, &(k * 0.5), &(k * 0.2), Some((c, 1e5))).err(),
                None,
            ),
        ];
        for (name, got, expected) in cases {
            println!("{name}: expected {expected:?}, got {got:?}");
            assert_eq!(got, expected, "{name}");
        }
        let opt = Joint3::new(&k, &(k * 0.5), &(k * 0.2), Some((c, 0.0))).expect("ok");
        let z = Vector3::zeros();
        let s = opt.solve_at_tcm1(&z, &z).expect("zero miss, r = 0");
        println!("zero miss, r = 0: expected total 0, got {}", s.total_m_s);
        assert_eq!(s.total_m_s, 0.0);
        assert_eq!(
            opt.solve_at_tcm1(&Vector3::new(f64::NAN, 0.0, 0.0), &z)
                .err(),
            Some(Joint3Error::NonFinite)
        );
        assert_eq!(
            opt.solve_at_tcm2(&z, &Vector3::new(0.0, f64::INFINITY, 0.0))
                .err(),
            Some(Joint3Error::NonFinite)
        );
    }

    /// 5000 approach-like samples, each solved at TCM-1 and at TCM-2, all converge (their time
    /// is the `tcm_mc_one_sample` benchmark's, not a test's).
    #[test]
    fn five_thousand_samples_solve_at_tcm1_and_tcm2() {
        let mut rng = Rng(0x1234_5678_9ABC_DEF1);
        // Approach-like: the B-plane authority per m/s shrinks from TCM-1 to TCM-3; 500 km bias.
        let mut work = Vec::new();
        for _ in 0..10 {
            let s = rng.target_row_scale(true);
            let k1 = s * rng.conditioned_core();
            let k2 = k1 * (Matrix3::identity() + rng.gauss33() * 0.1) * 0.5;
            let k3 = k1 * (Matrix3::identity() + rng.gauss33() * 0.1) * 0.1;
            let th = rng.range(0.0, std::f64::consts::TAU);
            let c = Vector3::new(th.cos(), th.sin(), 0.0);
            let opt = Joint3::new(&k1, &k2, &k3, Some((c, 5e5))).expect("ok");
            let samples: Vec<_> = (0..500)
                .map(|_| (rng.miss(true), rng.miss(true) * 0.3))
                .collect();
            work.push((opt, samples));
        }
        let (mut checksum, mut iters, mut max_it) = (0.0, 0usize, 0usize);
        for (opt, samples) in &work {
            for (m1, m2) in samples {
                let z = Vector3::zeros();
                let s = opt.solve_at_tcm1(m1, &z).expect("solve_at_tcm1");
                let t = opt.solve_at_tcm2(m2, &z).expect("solve_at_tcm2");
                checksum += s.total_m_s + t.total_m_s;
                iters += s.iterations + t.iterations;
                max_it = max_it.max(s.iterations).max(t.iterations);
            }
        }
        println!(
            "5000 samples × 2 solves: mean {:.1} Newton steps, max {max_it}; checksum {checksum:e}",
            iters as f64 / 10000.0
        );
        assert!(checksum.is_finite(), "every total is finite");
    }
}
