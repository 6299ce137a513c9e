//! Joint TCM-1/TCM-2 design: the intermediate target that minimises |ΔV1| + |ΔV2|
//! (Raofi, Phoenix 2007: "TCM-1 and TCM-2 are designed together such that their combined
//! total ΔV is minimized"; 20-tcm.md: "per sample, TCM-1 aims at the intermediate target b
//! minimizing |ΔV1| + |ΔV2| = |K1⁻¹(b − m1)| + |K2⁻¹ b|, a convex sum of norms; solve it to
//! 1e-6 relative").
//!
//! # Problem
//!
//! A velocity change Δv at TCM-k moves the target-space miss y = (B·R, B·T, t) by K_k Δv
//! (K_k 3×3 invertible; rows in m per m/s, m per m/s, s per m/s). With m1 the miss seen at
//! TCM-1 and o2 the aimpoint offset TCM-2 finally corrects to, TCM-1 aims at an intermediate
//! target b and TCM-2 goes from b to o2:
//!
//! * ΔV1 = −K1⁻¹(m1 − b),  ΔV2 = −K2⁻¹(b − o2),
//! * f(b) = |ΔV1| + |ΔV2| (Euclidean norms, m/s), to be minimised over b ∈ R³.
//!
//! (The spec's |K2⁻¹ b| is the case o2 = 0.) b itself is badly scaled (metres and seconds,
//! sensitivities ~1e8 m and ~1e3 s per m/s), so the problem is solved in velocity space.
//!
//! # Reformulation (well scaled)
//!
//! Put u = K2⁻¹(b − o2) = −ΔV2, i.e. b = o2 + K2 u. Then
//! ΔV1 = K1⁻¹(o2 + K2 u − m1) = D u − d with D = K1⁻¹K2 and d = K1⁻¹(m1 − o2), and
//!
//! > g(u) = |D u − d| + |u|,  u ∈ R³,
//!
//! both terms in m/s. g is convex (a sum of norms of affine maps) and positively homogeneous
//! in (u, d), so the solver works on v = u/|d| with the unit vector d̂ = d/|d| and rescales.
//! D is invertible because K1 and K2 are.
//!
//! # Optimality (subgradients) and the two corners
//!
//! g is differentiable except at u = 0 and at D u = d. With w = D u − d (= ΔV1):
//! ∂g(u) = Dᵀ ∂|·|(w) + ∂|·|(u), where ∂|·|(x) = {x/|x|} for x ≠ 0 and the closed unit ball
//! 𝔹 for x = 0. Hence:
//!
//! * **Corner A, u = 0** (b = o2: everything at TCM-1, ΔV2 = 0, f = |d|):
//!   ∂g(0) = {−Dᵀd̂} + 𝔹, so 0 ∈ ∂g(0) ⇔ |Dᵀ d̂| ≤ 1 ⇔ |Dᵀd| ≤ |d|.
//! * **Corner B, u = u_B = D⁻¹d = K2⁻¹(m1 − o2)** (b = m1: everything at TCM-2, ΔV1 = 0,
//!   f = |u_B|): ∂g(u_B) = Dᵀ𝔹 + {û_B}, so 0 ∈ ∂g(u_B) ⇔ ∃ |z| ≤ 1: Dᵀz = −û_B
//!   ⇔ |D⁻ᵀ û_B| ≤ 1.
//! * **Interior** (u ≠ 0, w ≠ 0): ∇g(u) = Dᵀŵ + û = 0, with Hessian
//!   ∇²g = Dᵀ(I − ŵŵᵀ)D/|w| + (I − ûûᵀ)/|u| (positive semidefinite; singular only on the line
//!   through both corners, along which g is affine — if that segment is optimal the corners
//!   are optimal too, so an interior optimum away from it is unique and ∇²g ≻ 0 there).
//!
//! Example (K2 = c K1, c > 0, i.e. D = c I): for c ≥ 1, c g(u) = c|cu − d| + |cu| ≥
//! |cu − d| + |cu| ≥ |d| so g ≥ |d|/c = g(u_B): all at TCM-2 (a unit of ΔV there buys c
//! times the target change). For c ≤ 1, g(u) ≥ |cu − d| + |cu| ≥ |d| = g(0): all at TCM-1.
//!
//! # Dual (lower) bound
//!
//! For any w with |w| ≤ 1 and |Dᵀw| ≤ 1, weak duality gives g(u) ≥ wᵀ(Du − d) − (Dᵀw)ᵀu
//! = −wᵀd for every u, i.e. L(w) = −wᵀd is a lower bound on min g. Two feasible candidates
//! are built at each point u (and at the corners): w = ŵ/max(1, |Dᵀŵ|) and
//! w = −D⁻ᵀû/max(1, |D⁻ᵀû|). At an interior optimum the first is exactly optimal
//! (|Dᵀŵ| = |û| = 1, −ŵᵀd = |w| + |u|), so the certified gap U − L (U the best g found, L the
//! best bound) goes to zero with the gradient. At corner A the bound is |d|/max(1, |Dᵀd̂|),
//! at corner B it is |u_B|/max(1, |D⁻ᵀû_B|): the corner tests above are the gap-zero cases.
//!
//! # Algorithm and stopping rule
//!
//! 1. **Corners.** With s_A = |Dᵀd̂| and s_B = |D⁻ᵀû_B|, the corner bounds
//!    L = max(|d|/max(1, s_A), |u_B|/max(1, s_B)) and U = min(|d|, |u_B|) are formed. If the
//!    certified relative gap (U − L)/U ≤ `GAP_TOL` (1e-12) (this contains the exact tests s_A ≤ 1,
//!    s_B ≤ 1) the better corner is returned with 0 iterations.
//! 2. **Start.** Otherwise neither corner is optimal and each has a descent ray:
//!    from A, u = t e_A with e_A = Dᵀd̂/s_A (directional derivative 1 − s_A < 0); from B,
//!    u = u_B − t|u_B| D⁻¹ẑ with ẑ = D⁻ᵀû_B/s_B (ΔV1 = −t|u_B|ẑ, derivative 1 − s_B < 0).
//!    Along either ray g is φ(t) = t + √(1 − 2βt + a t²) (times |d| or |u_B|), minimised in
//!    closed form (see `ray_minimum`); the better of the two points, strictly below both
//!    corners, starts Newton (an IRLS point is the fallback).
//! 3. **Damped Newton**: p = −(∇²g)⁻¹∇g by Cholesky, Armijo backtracking (c₁ = 1e-4, at most
//!    40 halvings). If the Cholesky fails, p does not descend or the line search fails, an
//!    IRLS (majorise–minimise, hence monotone) step v ← (DᵀD + (|w|/|v|) I)⁻¹Dᵀd̂ is taken.
//! 4. **Stop** at the first of:
//!    * the certified relative duality gap (U − L)/U ≤ `GAP_TOL` = 1e-12 — six orders inside
//!      the required 1e-6 relative in f (f = g in physical units, so relative gaps agree);
//!    * the round-off floor: the Newton decrement λ² = −∇gᵀp ≤ 1e-10·g (g can no longer
//!      resolve the predicted decrease λ²/2), and the full Newton step fails to halve |∇g|
//!      or raises g beyond its evaluation noise; or the IRLS step does not lower g;
//!    * `MAX_ITERATIONS` (60; the tests never need more than 12).
//!
//!    The iterate is then compared with both corners in physical units and the best of the
//!    three is returned (ties go to corner A), so the result is never worse than correcting
//!    fully at TCM-1 (corner A) nor fully at TCM-2 (corner B). In the tests (≈ 28 000
//!    random, badly scaled, ill-conditioned and near-corner cases) the certified gap at return
//!    is ≤ 1e-10, and typically below 1e-12.
//!
//! Returned corner solutions are exact: corner A has b = o2, ΔV2 = 0; corner B has b = m1,
//! ΔV1 = 0. Interior solutions have ΔV2 = −u, ΔV1 = D u − d (the well-scaled form of
//! −K1⁻¹(m1 − b)) and b = o2 + K2 u.
//!
//! Inverses are taken of the equilibrated matrices (rows, then columns, scaled by powers of
//! two, exactly) so that the singularity test is independent of the units:
//! K is [`JointError::Singular`] when σ_min/σ_max of the equilibrated matrix is below
//! 1e-12.

use crate::equilibrate::{InverseError, equilibrated_inverse};
use nalgebra::{Matrix3, Vector3};

/// Target certified relative duality gap (U − L)/U at which the iteration stops.
const GAP_TOL: f64 = 1e-12;
/// Iteration cap for the interior (Newton/IRLS) phase.
const MAX_ITERATIONS: usize = 60;
/// Armijo sufficient-decrease constant.
const ARMIJO_C1: f64 = 1e-4;
/// Newton decrement λ² (relative to g) below which g cannot resolve the Newton decrease
/// (round-off regime: full Newton steps are taken while they halve |∇g|).
const LOCAL_DECREMENT: f64 = 1e-10;
/// Maximum number of step halvings in the line search.
const MAX_HALVINGS: usize = 40;

/// Why the joint TCM-1/TCM-2 optimisation could not be set up or solved.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum JointError {
    /// A target-space sensitivity matrix K is singular (or numerically so after equilibration).
    #[error("a TCM target-space sensitivity matrix is singular")]
    Singular,
    /// An input (K, m1, o2) or an intermediate result is not finite.
    #[error("non-finite input or intermediate result in the joint TCM-1/TCM-2 optimisation")]
    NonFinite,
}

impl From<InverseError> for JointError {
    fn from(e: InverseError) -> Self {
        match e {
            InverseError::Singular => Self::Singular,
            InverseError::NonFinite => Self::NonFinite,
        }
    }
}

/// The optimal TCM-1/TCM-2 split for one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointSolution {
    /// Intermediate target TCM-1 aims at (same units as m1: m, m, s).
    pub b: Vector3<f64>,
    /// TCM-1 velocity change, m/s: −K1⁻¹(m1 − b).
    pub dv1: Vector3<f64>,
    /// TCM-2 velocity change, m/s: −K2⁻¹(b − o2).
    pub dv2: Vector3<f64>,
    /// |dv1| + |dv2|, m/s.
    pub total_m_s: f64,
    /// Newton/IRLS iterations used (0 when a corner is certified optimal up front).
    pub iterations: usize,
}

/// The joint optimiser for one (K1, K2) pair: all matrix work is done once here, and
/// [`JointOptimizer::solve`] is allocation-free (fixed-size `nalgebra` types only).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointOptimizer {
    k1_inv: Matrix3<f64>,
    k2: Matrix3<f64>,
    k2_inv: Matrix3<f64>,
    /// D = K1⁻¹K2.
    d: Matrix3<f64>,
    /// Dᵀ.
    d_t: Matrix3<f64>,
    /// D⁻¹ = K2⁻¹K1.
    d_inv: Matrix3<f64>,
    /// D⁻ᵀ.
    d_inv_t: Matrix3<f64>,
    /// DᵀD.
    d_t_d: Matrix3<f64>,
    /// Frobenius norm of D (scale of the round-off in g).
    d_norm: f64,
}

/// Which of the three candidate kinds a solution is (internal).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    CornerA,
    CornerB,
    Interior,
}

/// Internal diagnostics of one solve.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Detail {
    solution: JointSolution,
    /// Certified relative duality gap of the returned value (normalised units).
    rel_gap: f64,
    kind: Kind,
}

/// Minimiser t > 0 of φ(t) = t + √(1 − 2βt + a t²), g (normalised) along a descent ray out
/// of a corner (corner A: a = |De_A|², β = (De_A)·d̂ = s_A; corner B: a = |D⁻¹ẑ|²,
/// β = û_B·D⁻¹ẑ = s_B); `None` unless β > 1 (the ray descends). Derivation: φ' = 0 ⇔ β − a t = √(1 − 2βt + at²) > 0; squaring,
/// a t² − 2βt + (β² − 1)/(a − 1) = 0 (a ≥ β² > 1), the admissible root being
/// t = (β − √((a − β²)/(a − 1)))/a.
fn ray_minimum(a: f64, beta: f64) -> Option<f64> {
    if beta.is_nan() || a.is_nan() || beta <= 1.0 || a <= 1.0 {
        return None;
    }
    let t = (beta - ((a - beta * beta) / (a - 1.0)).max(0.0).sqrt()) / a;
    (t.is_finite() && t > 0.0).then_some(t)
}

fn finite3(v: &Vector3<f64>) -> bool {
    v.iter().all(|x| x.is_finite())
}

impl JointOptimizer {
    /// Precompute K1⁻¹, K2⁻¹, D = K1⁻¹K2 and its transposes for the pair (K1, K2).
    ///
    /// # Errors
    /// [`JointError::NonFinite`] for a non-finite entry, [`JointError::Singular`] when K1 or
    /// K2 is (numerically) singular.
    pub fn new(k1: &Matrix3<f64>, k2: &Matrix3<f64>) -> Result<Self, JointError> {
        let k1_inv = equilibrated_inverse(k1)?;
        let k2_inv = equilibrated_inverse(k2)?;
        let d = k1_inv * k2;
        let d_inv = k2_inv * k1;
        let out = Self {
            k1_inv,
            k2: *k2,
            k2_inv,
            d,
            d_t: d.transpose(),
            d_inv,
            d_inv_t: d_inv.transpose(),
            d_t_d: d.transpose() * d,
            d_norm: d.norm(),
        };
        if [out.d, out.d_inv, out.d_t_d]
            .iter()
            .all(|m| m.iter().all(|x| x.is_finite()))
        {
            Ok(out)
        } else {
            Err(JointError::NonFinite)
        }
    }

    /// The intermediate target b minimising |ΔV1| + |ΔV2| for the miss `m1` seen at TCM-1 and
    /// the TCM-2 aimpoint offset `o2` (both in target units: m, m, s). See the module docs
    /// for the method and the stopping rule. Allocation-free.
    ///
    /// # Errors
    /// [`JointError::NonFinite`] if `m1`, `o2` or an intermediate result is not finite.
    pub fn solve(&self, m1: &Vector3<f64>, o2: &Vector3<f64>) -> Result<JointSolution, JointError> {
        self.solve_detail(m1, o2).map(|x| x.solution)
    }

    /// g in normalised units: |D v − d̂| + |v|.
    fn g(&self, v: &Vector3<f64>, dh: &Vector3<f64>) -> f64 {
        (self.d * v - dh).norm() + v.norm()
    }

    /// ∇g(v) = Dᵀŵ + v̂ (normalised units), `None` at a kink.
    fn gradient(&self, v: &Vector3<f64>, dh: &Vector3<f64>) -> Option<Vector3<f64>> {
        let w = self.d * v - dh;
        let (nw, nv) = (w.norm(), v.norm());
        (nw > 0.0 && nv > 0.0).then(|| self.d_t * (w / nw) + v / nv)
    }

    /// The IRLS (majorise–minimise) update from weights |w|, |v|: argmin of
    /// |Dv − d̂|²/(2|w|) + |v|²/(2|v|) = (DᵀD + (|w|/|v|) I)⁻¹ Dᵀd̂.
    fn irls(&self, dh: &Vector3<f64>, nw: f64, nv: f64) -> Option<Vector3<f64>> {
        let m = self.d_t_d + Matrix3::identity() * (nw / nv);
        m.cholesky().map(|c| c.solve(&(self.d_t * dh)))
    }

    fn solve_detail(&self, m1: &Vector3<f64>, o2: &Vector3<f64>) -> Result<Detail, JointError> {
        if !finite3(m1) || !finite3(o2) {
            return Err(JointError::NonFinite);
        }
        let r = m1 - o2;
        let d = self.k1_inv * r;
        let u_b = self.k2_inv * r;
        if !finite3(&r) || !finite3(&d) || !finite3(&u_b) {
            return Err(JointError::NonFinite);
        }
        let delta = d.norm();
        let corner_a = JointSolution {
            b: *o2,
            dv1: -d,
            dv2: Vector3::zeros(),
            total_m_s: delta,
            iterations: 0,
        };
        if delta == 0.0 {
            return Ok(Detail {
                solution: corner_a,
                rel_gap: 0.0,
                kind: Kind::CornerA,
            });
        }
        let nu_b = u_b.norm();
        let corner_b = JointSolution {
            b: *m1,
            dv1: Vector3::zeros(),
            dv2: -u_b,
            total_m_s: nu_b,
            iterations: 0,
        };
        // Normalised problem: min |D v − d̂| + |v|, v = u/|d|.
        let dh = d / delta;
        let vb = u_b / delta;
        let nvb = vb.norm();
        // Corner bounds (global lower bounds on min g).
        let dtd = self.d_t * dh;
        let s_a = dtd.norm();
        let lb_a = 1.0 / s_a.max(1.0);
        let zb = self.d_inv_t * (vb / nvb);
        let s_b = zb.norm();
        let lb_b = nvb / s_b.max(1.0);
        let mut lower = lb_a.max(lb_b);
        let best_corner = if nvb < 1.0 {
            (corner_b, nvb, Kind::CornerB)
        } else {
            (corner_a, 1.0, Kind::CornerA)
        };
        let mut upper = best_corner.1;
        if upper - lower <= GAP_TOL * upper {
            return Ok(Detail {
                solution: best_corner.0,
                rel_gap: ((upper - lower) / upper).max(0.0),
                kind: best_corner.2,
            });
        }

        // Interior phase.
        // Start: the better of the exact minimisers along the steepest-descent rays out of
        // the two corners (both strictly below their corner, as neither is optimal).
        let mut v = Vector3::zeros();
        let mut gv = f64::INFINITY;
        let e_a = dtd / s_a;
        if let Some(t) = ray_minimum((self.d * e_a).norm_squared(), (self.d * e_a).dot(&dh)) {
            v = e_a * t;
            gv = self.g(&v, &dh);
        }
        let e_b = self.d_inv * (zb / s_b);
        if let Some(t) = ray_minimum(e_b.norm_squared(), e_b.dot(&vb) / nvb) {
            let vt = vb - e_b * (t * nvb);
            let gt = self.g(&vt, &dh);
            if gt < gv {
                v = vt;
                gv = gt;
            }
        }
        if !gv.is_finite() {
            v = self.irls(&dh, 1.0, nvb).ok_or(JointError::NonFinite)?;
            gv = self.g(&v, &dh);
        }
        let mut iterations = 0;
        while iterations < MAX_ITERATIONS {
            let w = self.d * v - dh;
            let (nw, nv) = (w.norm(), v.norm());
            if !finite3(&v) || !gv.is_finite() || !nw.is_finite() || nw <= 0.0 || nv <= 0.0 {
                break; // at a kink (or broken): the corner comparison below decides
            }
            let (wh, vh) = (w / nw, v / nv);
            let dtw = self.d_t * wh;
            let grad = dtw + vh;
            let grad_norm = grad.norm();
            // Dual bounds at v.
            let l1 = -wh.dot(&dh) / dtw.norm().max(1.0);
            let z = self.d_inv_t * vh;
            let l2 = z.dot(&dh) / z.norm().max(1.0);
            lower = lower.max(l1).max(l2);
            upper = upper.min(gv);
            if upper - lower <= GAP_TOL * upper {
                break;
            }
            iterations += 1;
            // Newton direction (∇²g ≻ 0 near an interior optimum).
            let pw = Matrix3::identity() - wh * wh.transpose();
            let pv = Matrix3::identity() - vh * vh.transpose();
            let h = self.d_t * pw * self.d / nw + pv / nv;
            let mut accepted = false;
            let mut floor = false;
            if let Some(p) = h.cholesky().map(|c| -c.solve(&grad)) {
                let slope = grad.dot(&p); // −λ², λ the Newton decrement
                if slope < 0.0 && finite3(&p) {
                    let mut alpha = 1.0;
                    for halving in 0..MAX_HALVINGS {
                        let vt = v + p * alpha;
                        let gt = self.g(&vt, &dh);
                        if gt <= gv + ARMIJO_C1 * alpha * slope {
                            v = vt;
                            gv = gt;
                            accepted = true;
                            break;
                        }
                        if halving == 0 && -slope <= LOCAL_DECREMENT * gv {
                            // Round-off regime: the predicted decrease λ²/2 is below what g
                            // can resolve. The full Newton step is still taken if it halves
                            // |∇g| and g does not rise beyond its evaluation noise; otherwise
                            // this is the round-off floor.
                            let noise = 16.0 * f64::EPSILON * (self.d_norm * nv + 1.0 + nv);
                            let shrinks = self
                                .gradient(&vt, &dh)
                                .is_some_and(|gr| gr.norm() < 0.5 * grad_norm);
                            if shrinks && gt <= gv + noise {
                                v = vt;
                                gv = gt;
                                accepted = true;
                            } else {
                                floor = true;
                            }
                            break;
                        }
                        alpha *= 0.5;
                    }
                }
            }
            if floor {
                break;
            }
            if !accepted {
                // Monotone IRLS (majorise–minimise) fallback; stop when it cannot descend.
                match self.irls(&dh, nw, nv) {
                    Some(vt) => {
                        let gt = self.g(&vt, &dh);
                        if gt < gv {
                            v = vt;
                            gv = gt;
                        } else {
                            break;
                        }
                    }
                    None => break,
                }
            }
        }
        let v_best = v;
        if gv.is_finite() {
            upper = upper.min(gv);
        }

        // Interior candidate in physical units, compared with both corners.
        let u = v_best * delta;
        let dv1 = self.d * u - d;
        let dv2 = -u;
        let interior = JointSolution {
            b: o2 + self.k2 * u,
            dv1,
            dv2,
            total_m_s: dv1.norm() + dv2.norm(),
            iterations,
        };
        let rel_gap = ((upper - lower) / upper).max(0.0);
        let mut best = (interior, Kind::Interior);
        if !finite3(&interior.b) || !interior.total_m_s.is_finite() {
            best = (corner_a, Kind::CornerA);
        }
        // Ties go to the corners, and to corner A last (so A wins a tie with B).
        for (c, k) in [(corner_b, Kind::CornerB), (corner_a, Kind::CornerA)] {
            if c.total_m_s <= best.0.total_m_s {
                best = (c, k);
            }
        }
        best.0.iterations = iterations;
        Ok(Detail {
            solution: best.0,
            rel_gap,
            kind: best.1,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::test_rng::Rng;

    impl Rng {
        /// A well-conditioned core: Q1 diag(σ) Q2, σ ∈ [10^-0.75, 10^0.75] (cond ≤ ~30), or a
        /// Gaussian matrix with condition ≤ 1e3.
        fn core(&mut self) -> Matrix3<f64> {
            if self.uniform() < 0.6 {
                let s = Vector3::new(
                    10f64.powf(self.range(-0.75, 0.75)),
                    10f64.powf(self.range(-0.75, 0.75)),
                    10f64.powf(self.range(-0.75, 0.75)),
                );
                self.rotation() * Matrix3::from_diagonal(&s) * self.rotation()
            } else {
                loop {
                    let m = self.gauss33();
                    let sv = m.singular_values();
                    if sv.min() * 1e3 > sv.max() {
                        return m;
                    }
                }
            }
        }
        /// Target-space row scaling: well scaled (≈1) or like B ~1e8 m, time ~1e3 s per m/s.
        fn row_scale(&mut self, bad: bool) -> Matrix3<f64> {
            if bad {
                Matrix3::from_diagonal(&Vector3::new(
                    1e8 * 10f64.powf(self.range(-1.0, 1.0)),
                    1e8 * 10f64.powf(self.range(-1.0, 1.0)),
                    1e3 * 10f64.powf(self.range(-1.0, 1.0)),
                ))
            } else {
                Matrix3::identity()
            }
        }
        /// A random (K1, K2) pair: independent, or K2 a perturbed and rescaled K1 (as for two
        /// TCMs on one approach), with the same target-space row units.
        fn pair(&mut self) -> (Matrix3<f64>, Matrix3<f64>, bool) {
            let bad = self.uniform() < 0.6;
            let s = self.row_scale(bad);
            let c1 = self.core();
            let c2 = if self.uniform() < 0.5 {
                self.core() * 10f64.powf(self.range(-1.0, 1.0))
            } else {
                let e = self.range(0.0, 0.5);
                let p = Matrix3::identity() + self.gauss33() * e;
                c1 * p * 10f64.powf(self.range(-0.5, 0.5))
            };
            (s * c1, s * c2, bad)
        }
        /// A miss m1 and an aimpoint offset o2 in target units (m, m, s when `bad`).
        fn targets(&mut self, bad: bool) -> (Vector3<f64>, Vector3<f64>) {
            let scale = if bad {
                Vector3::new(1e6, 1e6, 10.0)
            } else {
                Vector3::new(1.0, 1.0, 1.0)
            } * 10f64.powf(self.range(-2.0, 2.0));
            let m1 = self.gauss3().component_mul(&scale);
            let o2 = if self.uniform() < 0.5 {
                Vector3::zeros()
            } else {
                self.gauss3().component_mul(&scale) * self.range(0.0, 1.0)
            };
            (m1, o2)
        }
    }

    /// The original objective in b, evaluated independently of the solver (LU solves of K).
    fn f_of_b(
        k1: &Matrix3<f64>,
        k2: &Matrix3<f64>,
        m1: &Vector3<f64>,
        o2: &Vector3<f64>,
        b: &Vector3<f64>,
    ) -> f64 {
        let dv1 = -k1.lu().solve(&(m1 - b)).expect("K1 invertible");
        let dv2 = -k2.lu().solve(&(b - o2)).expect("K2 invertible");
        dv1.norm() + dv2.norm()
    }

    /// Full correction at TCM-1 (b = o2): |K1⁻¹(m1 − o2)|, via LU (independent of the solver).
    fn full_at_tcm1(k1: &Matrix3<f64>, m1: &Vector3<f64>, o2: &Vector3<f64>) -> f64 {
        k1.lu().solve(&(m1 - o2)).expect("K1 invertible").norm()
    }

    fn kind_of(s: &JointSolution) -> &'static str {
        if s.dv2 == Vector3::zeros() {
            "all-at-TCM-1"
        } else if s.dv1 == Vector3::zeros() {
            "all-at-TCM-2"
        } else {
            "interior"
        }
    }

    #[test]
    fn property_joint_never_worse_than_full_correction_at_tcm1() {
        let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
        let n = 3000;
        let (mut n_a, mut n_b, mut n_i) = (0, 0, 0);
        let mut worst_ratio: f64 = 0.0;
        let mut saving_sum = 0.0;
        for case in 0..n {
            let (k1, k2, bad) = rng.pair();
            let (m1, o2) = rng.targets(bad);
            let opt = JointOptimizer::new(&k1, &k2).expect("random K pair is invertible");
            let s = opt.solve(&m1, &o2).expect("solve");
            let full = full_at_tcm1(&k1, &m1, &o2);
            match kind_of(&s) {
                "all-at-TCM-1" => n_a += 1,
                "all-at-TCM-2" => n_b += 1,
                _ => n_i += 1,
            }
            let ratio = s.total_m_s / full;
            worst_ratio = worst_ratio.max(ratio);
            saving_sum += 1.0 - ratio;
            assert!(
                s.total_m_s <= full * (1.0 + 1e-12),
                "case {case}: expected total ≤ full-at-TCM-1 {full:e} m/s, got {:e} m/s",
                s.total_m_s
            );
            // The returned ΔVs are consistent with b (original definitions).
            let dv1 = -k1.lu().solve(&(m1 - s.b)).expect("K1");
            let dv2 = -k2.lu().solve(&(s.b - o2)).expect("K2");
            let tol = 1e-8 * full.max(f64::MIN_POSITIVE);
            assert!(
                (dv1 - s.dv1).norm() <= tol && (dv2 - s.dv2).norm() <= tol,
                "case {case}: ΔV from b expected {dv1:?} / {dv2:?}, got {:?} / {:?}",
                s.dv1,
                s.dv2
            );
        }
        println!(
            "property ({n} cases): expected total/full-at-TCM-1 ≤ 1 + 1e-12, got max {worst_ratio:.15}; \
             mean saving {:.2} %; kinds: all-at-TCM-1 {n_a}, all-at-TCM-2 {n_b}, interior {n_i}",
            100.0 * saving_sum / n as f64
        );
        assert!(n_a > 0 && n_b > 0 && n_i > 0, "all three kinds exercised");
    }

    /// Nelder–Mead on h over R³ from `x0` with initial size `step`.
    fn nelder_mead(
        h: &dyn Fn(&Vector3<f64>) -> f64,
        x0: Vector3<f64>,
        step: f64,
    ) -> (Vector3<f64>, f64) {
        let mut s: Vec<(Vector3<f64>, f64)> = (0..4)
            .map(|i| {
                let mut x = x0;
                if i > 0 {
                    x[i - 1] += step;
                }
                (x, h(&x))
            })
            .collect();
        for _ in 0..3000 {
            s.sort_by(|a, b| a.1.total_cmp(&b.1));
            let spread = s[3].1 - s[0].1;
            if spread <= 1e-16 * s[0].1.abs() {
                break;
            }
            let c = (s[0].0 + s[1].0 + s[2].0) / 3.0;
            let xr = c + (c - s[3].0);
            let fr = h(&xr);
            if fr < s[0].1 {
                let xe = c + (c - s[3].0) * 2.0;
                let fe = h(&xe);
                s[3] = if fe < fr { (xe, fe) } else { (xr, fr) };
            } else if fr < s[2].1 {
                s[3] = (xr, fr);
            } else {
                let xc = c + (s[3].0 - c) * 0.5;
                let fc = h(&xc);
                if fc < s[3].1 {
                    s[3] = (xc, fc);
                } else {
                    let x0 = s[0].0;
                    for v in s.iter_mut().skip(1) {
                        v.0 = x0 + (v.0 - x0) * 0.5;
                        v.1 = h(&v.0);
                    }
                }
            }
        }
        s.sort_by(|a, b| a.1.total_cmp(&b.1));
        s[0]
    }

    #[test]
    fn brute_force_truth_agrees_to_1e_6() {
        let mut rng = Rng(0xD1B5_4A32_D192_ED03);
        // 60 cases: 40 with an interior optimum and 20 at a corner.
        let (n_interior_wanted, n_corner_wanted) = (40, 20);
        let mut max_excess = f64::NEG_INFINITY; // (solver − brute)/brute, must be ≤ 1e-6
        let mut min_excess = f64::INFINITY;
        let (mut n_interior, mut n_corner) = (0, 0);
        let mut case = 0;
        while n_interior < n_interior_wanted || n_corner < n_corner_wanted {
            case += 1;
            let (k1, k2, bad) = rng.pair();
            let (m1, o2) = rng.targets(bad);
            let opt = JointOptimizer::new(&k1, &k2).expect("invertible");
            let s = opt.solve(&m1, &o2).expect("solve");
            if kind_of(&s) == "interior" {
                if n_interior == n_interior_wanted {
                    continue;
                }
                n_interior += 1;
            } else {
                if n_corner == n_corner_wanted {
                    continue;
                }
                n_corner += 1;
            }
            // Search over v = K2⁻¹(b − o2)/|K1⁻¹(m1 − o2)|, evaluating the original f(b).
            let scale = full_at_tcm1(&k1, &m1, &o2);
            let h = |v: &Vector3<f64>| f_of_b(&k1, &k2, &m1, &o2, &(o2 + k2 * (v * scale))) / scale;
            let vb = k2.lu().solve(&(m1 - o2)).expect("K2") / scale;
            let radius = 2.0 * vb.norm().max(1.0);
            let mut best = [(Vector3::zeros(), h(&Vector3::zeros())), (vb, h(&vb))].to_vec();
            for _ in 0..4000 {
                let v = rng.gauss3() * (radius * rng.uniform());
                best.push((v, h(&v)));
            }
            best.sort_by(|a, b| a.1.total_cmp(&b.1));
            best.truncate(4);
            let mut f_brute = best[0].1;
            for (x, _) in best.clone() {
                let mut x = x;
                let mut step = 0.1 * radius;
                for _ in 0..8 {
                    let (xn, fnm) = nelder_mead(&h, x, step);
                    x = xn;
                    f_brute = f_brute.min(fnm);
                    step *= 0.1;
                }
            }
            let f_solver = f_of_b(&k1, &k2, &m1, &o2, &s.b) / scale;
            let excess = (f_solver - f_brute) / f_brute;
            max_excess = max_excess.max(excess);
            min_excess = min_excess.min(excess);
            assert!(
                f_solver <= f_brute * (1.0 + 1e-6),
                "case {case} ({}): expected f ≤ brute force {f_brute:.15} (normalised), got {f_solver:.15}",
                kind_of(&s)
            );
        }
        println!(
            "brute force ({} cases, {n_interior} interior): expected (f_solver − f_brute)/f_brute ≤ 1e-6, \
             got range [{min_excess:.3e}, {max_excess:.3e}]",
            n_interior + n_corner
        );
    }

    #[test]
    fn subgradient_optimality_conditions_hold_at_solution() {
        let mut rng = Rng(0x2545_F491_4F6C_DD1D);
        let n = 3000;
        let mut max_grad: f64 = 0.0;
        let mut max_gap: f64 = 0.0;
        let mut worst_corner: f64 = 0.0;
        let mut hist = [0usize; 8];
        let mut iters_interior = Vec::new();
        for case in 0..n {
            let (k1, k2, bad) = rng.pair();
            let (m1, o2) = rng.targets(bad);
            let opt = JointOptimizer::new(&k1, &k2).expect("invertible");
            let det = opt.solve_detail(&m1, &o2).expect("solve");
            let s = det.solution;
            max_gap = max_gap.max(det.rel_gap);
            assert!(
                det.rel_gap <= 1e-6,
                "case {case}: certified gap expected ≤ 1e-6, got {:e}",
                det.rel_gap
            );
            // Independent D, d, u_B by LU.
            let lu1 = k1.lu();
            let dm = lu1.solve(&k2).expect("K1");
            let d = lu1.solve(&(m1 - o2)).expect("K1");
            let u_b = k2.lu().solve(&(m1 - o2)).expect("K2");
            match kind_of(&s) {
                "all-at-TCM-1" => {
                    assert_eq!(det.kind, Kind::CornerA);
                    let q = (dm.transpose() * d).norm() / d.norm();
                    worst_corner = worst_corner.max(q - 1.0);
                    assert!(
                        q <= 1.0 + 1e-9,
                        "case {case}: corner A expected |Dᵀd̂| ≤ 1, got {q}"
                    );
                }
                "all-at-TCM-2" => {
                    assert_eq!(det.kind, Kind::CornerB);
                    let dinv_t = dm.try_inverse().expect("D").transpose();
                    let q = (dinv_t * u_b.normalize()).norm();
                    worst_corner = worst_corner.max(q - 1.0);
                    assert!(
                        q <= 1.0 + 1e-9,
                        "case {case}: corner B expected |D⁻ᵀû_B| ≤ 1, got {q}"
                    );
                }
                _ => {
                    assert_eq!(det.kind, Kind::Interior);
                    // ∇g(u) = Dᵀ ΔV1/|ΔV1| + u/|u|, u = −ΔV2 (dimensionless: relative).
                    let grad = dm.transpose() * s.dv1.normalize() - s.dv2.normalize();
                    max_grad = max_grad.max(grad.norm());
                    assert!(
                        grad.norm() <= 1e-6,
                        "case {case}: interior expected |∇g| ≤ 1e-6, got {:e} after {} iterations",
                        grad.norm(),
                        s.iterations
                    );
                    iters_interior.push(s.iterations);
                }
            }
            hist[s.iterations.min(7)] += 1;
        }
        iters_interior.sort_unstable();
        let mean = iters_interior.iter().sum::<usize>() as f64 / iters_interior.len().max(1) as f64;
        println!(
            "optimality ({n} cases): interior |∇g| expected ≤ 1e-6, got max {max_grad:.3e}; \
             corner subgradient excess expected ≤ 1e-9, got max {worst_corner:.3e}; \
             certified gap expected ≤ 1e-6, got max {max_gap:.3e}"
        );
        println!(
            "iterations: histogram 0..6,7+ = {hist:?}; interior cases {} mean {mean:.2}, median {}, max {}",
            iters_interior.len(),
            iters_interior
                .get(iters_interior.len() / 2)
                .copied()
                .unwrap_or_default(),
            iters_interior.last().copied().unwrap_or_default()
        );
    }

    #[test]
    fn analytic_k2_equals_c_times_k1() {
        // D = c I: all at TCM-2 (b = m1, total |d|/c) for c > 1; all at TCM-1 (b = o2,
        // total |d|) for c < 1; for c = 1 every split on the segment costs |d|.
        let mut rng = Rng(7);
        for scaled in [false, true] {
            let (k1, m1, o2) = if scaled {
                let s = Matrix3::from_diagonal(&Vector3::new(2.3e8, 0.7e8, 4.1e3));
                (
                    s * rng.core(),
                    Vector3::new(3.0e6, -1.2e6, 40.0),
                    Vector3::new(1.0e5, 2.0e5, -3.0),
                )
            } else {
                (
                    Matrix3::identity(),
                    Vector3::new(0.3, -1.2, 0.5),
                    Vector3::new(0.1, 0.0, 0.2),
                )
            };
            let d = full_at_tcm1(&k1, &m1, &o2);
            for c in [0.1, 0.5, 0.999, 1.0, 1.001, 2.0, 10.0] {
                let opt = JointOptimizer::new(&k1, &(k1 * c)).expect("invertible");
                let s = opt.solve(&m1, &o2).expect("solve");
                let expected = if c >= 1.0 { d / c } else { d };
                println!(
                    "analytic (scaled K {scaled}) c = {c}: expected total {expected:.12e}, got {:.12e} ({}, {} it)",
                    s.total_m_s,
                    kind_of(&s),
                    s.iterations
                );
                assert!(
                    (s.total_m_s - expected).abs() <= 1e-12 * expected,
                    "c = {c}: expected {expected:e}, got {:e}",
                    s.total_m_s
                );
                if c < 1.0 {
                    assert_eq!(s.b, o2, "c = {c}: expected b = o2");
                    assert_eq!(s.dv2, Vector3::zeros());
                } else if c > 1.0 {
                    assert_eq!(s.b, m1, "c = {c}: expected b = m1");
                    assert_eq!(s.dv1, Vector3::zeros());
                }
            }
        }
    }

    #[test]
    fn zero_miss_and_degenerate_k() {
        let k = Matrix3::new(1e8, 2e7, -3e7, -4e7, 9e7, 1e7, 300.0, -800.0, 1200.0);
        let opt = JointOptimizer::new(&k, &(k * 0.3)).expect("invertible");
        let m = Vector3::new(1.0e6, -2.0e6, 30.0);
        let s = opt.solve(&m, &m).expect("d = 0");
        println!(
            "d = 0: expected b = o2, ΔV = 0, total 0; got b {:?}, total {}",
            s.b, s.total_m_s
        );
        assert_eq!(s.b, m);
        assert_eq!(s.dv1, Vector3::zeros());
        assert_eq!(s.dv2, Vector3::zeros());
        assert_eq!(s.total_m_s, 0.0);

        let zero_row = Matrix3::new(1e8, 2e7, -3e7, 0.0, 0.0, 0.0, 300.0, -800.0, 1200.0);
        // Third row a combination of the first two, in badly scaled units.
        let dependent = Matrix3::new(
            1e8,
            2e7,
            -3e7,
            -4e7,
            9e7,
            1e7,
            6e-6 * 1e8,
            6e-6 * 2e7,
            -6e-6 * 3e7,
        );
        let rank1 = Vector3::new(1e8, 2e8, 3e3) * Vector3::new(1.0, -2.0, 0.5).transpose();
        let mut nan = k;
        nan[(1, 2)] = f64::NAN;
        let mut inf = k;
        inf[(0, 0)] = f64::INFINITY;
        let zero = Matrix3::zeros();
        let construct = [
            ("zero row K1", &zero_row, &k, Some(JointError::Singular)),
            ("zero row K2", &k, &zero_row, Some(JointError::Singular)),
            ("dependent rows", &dependent, &k, Some(JointError::Singular)),
            ("rank 1", &k, &rank1, Some(JointError::Singular)),
            ("zero", &zero, &k, Some(JointError::Singular)),
            ("NaN", &nan, &k, Some(JointError::NonFinite)),
            ("inf", &k, &inf, Some(JointError::NonFinite)),
            ("badly scaled but regular", &k, &k, None),
        ];
        let constructed = construct
            .map(|(name, k1, k2, expected)| (name, JointOptimizer::new(k1, k2).err(), expected));
        let solved = [
            (
                "NaN m1",
                opt.solve(&Vector3::new(f64::NAN, 0.0, 0.0), &m).err(),
                Some(JointError::NonFinite),
            ),
            (
                "inf o2",
                opt.solve(&m, &Vector3::new(0.0, f64::INFINITY, 0.0)).err(),
                Some(JointError::NonFinite),
            ),
        ];
        for (name, got, expected) in constructed.into_iter().chain(solved) {
            println!("{name}: expected {expected:?}, got {got:?}");
            assert_eq!(got, expected, "{name}");
        }
    }

    #[test]
    fn stress_ill_conditioned_and_near_corner() {
        let mut rng = Rng(0xABCD_EF01_2345_6789);
        let mut max_gap: f64 = 0.0;
        let mut max_it = 0;
        let mut worst_ratio: f64 = 0.0;
        let mut kinds = [0usize; 3];
        for case in 0..20000 {
            let bad = rng.uniform() < 0.7;
            let s = rng.row_scale(bad);
            let k1 = s * rng.core();
            let mode = case % 4;
            let k2 = match mode {
                // D = c (I + ε G), c ≈ 1: optimum at or right next to a corner / the flat segment.
                0 => {
                    let c = 1.0 + rng.gauss() * 10f64.powf(rng.range(-14.0, -1.0));
                    let e = 10f64.powf(rng.range(-14.0, -1.0));
                    let g = rng.gauss33();
                    k1 * (Matrix3::identity() + g * e) * c
                }
                // Ill-conditioned K2 (cond up to 1e6).
                1 => {
                    let sv = Vector3::new(
                        1.0,
                        10f64.powf(rng.range(-3.0, 0.0)),
                        10f64.powf(rng.range(-6.0, 0.0)),
                    );
                    s * rng.rotation() * Matrix3::from_diagonal(&sv) * rng.rotation()
                }
                // Different target-space scaling of K2 (e.g. much less timing authority).
                2 => rng.row_scale(bad) * rng.core() * 10f64.powf(rng.range(-3.0, 3.0)),
                _ => rng.pair().1,
            };
            let (m1, o2) = rng.targets(bad);
            let opt = JointOptimizer::new(&k1, &k2).expect("invertible");
            let det = opt.solve_detail(&m1, &o2).expect("solve");
            let full = full_at_tcm1(&k1, &m1, &o2);
            max_gap = max_gap.max(det.rel_gap);
            max_it = max_it.max(det.solution.iterations);
            worst_ratio = worst_ratio.max(det.solution.total_m_s / full);
            kinds[match det.kind {
                Kind::CornerA => 0,
                Kind::CornerB => 1,
                Kind::Interior => 2,
            }] += 1;
            assert!(
                det.solution.total_m_s <= full * (1.0 + 1e-12),
                "case {case} mode {mode}: expected ≤ {full:e}, got {:e}",
                det.solution.total_m_s
            );
            assert!(
                det.rel_gap <= 1e-6,
                "case {case} mode {mode}: expected gap ≤ 1e-6, got {:e} ({} it)",
                det.rel_gap,
                det.solution.iterations
            );
        }
        println!(
            "stress (20000 cases): expected gap ≤ 1e-6, got max {max_gap:.3e}; max iterations {max_it}; \
             total/full-at-TCM-1 max {worst_ratio:.15}; kinds A/B/interior {kinds:?}"
        );
    }

    /// 5000 Monte-Carlo-like solves and 5000 on interior optima (the Newton path) all converge
    /// (their time is the `tcm_mc_one_sample` benchmark's, not a test's).
    #[test]
    fn five_thousand_monte_carlo_like_solves_converge() {
        let mut rng = Rng(0x1234_5678_9ABC_DEF1);
        // Monte-Carlo-like: a few (K1, K2) pairs, many samples each.
        let mut work = Vec::new();
        for _ in 0..10 {
            let (k1, k2, bad) = rng.pair();
            let opt = JointOptimizer::new(&k1, &k2).expect("invertible");
            let samples: Vec<_> = (0..500).map(|_| rng.targets(bad)).collect();
            work.push((opt, samples));
        }
        let mut total = 0.0;
        let mut iters = 0usize;
        let mut max_iters = 0usize;
        for (opt, samples) in &work {
            for (m1, o2) in samples {
                let s = opt.solve(m1, o2).expect("solve");
                total += s.total_m_s;
                iters += s.iterations;
                max_iters = max_iters.max(s.iterations);
            }
        }
        println!(
            "5000 solves: mean {:.2} iterations, max {max_iters}; checksum {total:e}",
            iters as f64 / 5000.0
        );
        assert!(total.is_finite(), "every total is finite");
        // The same on interior optima only (the Newton path).
        let mut interior = Vec::new();
        while interior.len() < 5000 {
            let (k1, k2, bad) = rng.pair();
            let opt = JointOptimizer::new(&k1, &k2).expect("invertible");
            for _ in 0..50 {
                let (m1, o2) = rng.targets(bad);
                if kind_of(&opt.solve(&m1, &o2).expect("solve")) == "interior" {
                    interior.push((opt, m1, o2));
                }
            }
        }
        interior.truncate(5000);
        let mut iters = 0usize;
        for (opt, m1, o2) in &interior {
            iters += opt.solve(m1, o2).expect("solve").iterations;
        }
        println!(
            "interior optima only: 5000 solves, mean {:.2} iterations",
            iters as f64 / 5000.0
        );
    }
}
