//! Linear covariance analysis of the TCM chain (20-tcm.md "Outputs": the cross-check of the
//! Monte Carlo delivery table), on the same matrices as [`crate::chain`].
//!
//! Mean μ and covariance P of δX (at t_eval) are propagated through the chain:
//! * injection: μ = δX_bias, P = Φ₁ (K⁺ P_B K⁺ᵀ + σ_nc² n̂n̂ᵀ) Φ₁ᵀ (or Φ(t_eval, t0) P0 Φᵀ for
//!   a user injection covariance); a retargeting at TCM-k adds its δX_ret to μ before TCM-k
//!   ([`crate::chain`]); the launch-vehicle depletion (non-Gaussian) is not in LinCov;
//! * TCM-k: ΔV = G(M_k δX + n − o) (M_k the TCM's target rows), so with A = I + Φ_k G M_k,
//!   μ⁺ = A μ − Φ_k G o, P⁺ = A P Aᵀ + Φ_k G P_od Gᵀ Φ_kᵀ + Φ_k E[e eᵀ] Φ_kᵀ;
//!   E[e eᵀ] = E[C_Gates(ΔV)] over ΔV ~ N(G(Mμ − o), G(M P Mᵀ + P_od)Gᵀ), evaluated by a 7³-point
//!   Gauss–Hermite rule ([`marsnet_stats::cubature`]) — the Gates covariance depends on |ΔV|
//!   and its direction, so a single "spherical" execution error (the paper's covariance
//!   analysis) is not assumed.
//! * Delivery after TCM-k: M μ⁺, M P⁺ Mᵀ; σγ = √(g P⁺ gᵀ).
//!
//! Not linear, hence not modelled here: the TCM-1/TCM-2 joint optimization (LinCov corrects
//! fully at TCM-1) and the minimum-burn threshold. With the joint optimization on, the Monte
//! Carlo's TCM-1 row (the intermediate target) differs from LinCov by design; from TCM-2 on the
//! rows compare.

use marsnet_stats::cubature::gauss_hermite;
use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

use crate::chain::Chain;
use crate::covariance::psd_sqrt3;

/// Gauss–Hermite points per axis for E[C_Gates(ΔV)].
pub const GH_POINTS: usize = 21;

/// LinCov result after one TCM.
#[derive(Debug, Clone, PartialEq)]
pub struct LinCovRow {
    /// Mean delivery δy (m, m, s).
    pub mean: Vector3<f64>,
    /// Delivery covariance (m², m², s²).
    pub cov: Matrix3<f64>,
    /// Mean entry flight-path angle deviation, rad.
    pub mean_fpa_rad: f64,
    /// σ of the entry flight-path angle, rad.
    pub sigma_fpa_rad: f64,
    /// Mean commanded ΔV, m/s.
    pub dv_mean: Vector3<f64>,
    /// Covariance of the commanded ΔV, (m/s)².
    pub dv_cov: Matrix3<f64>,
}

/// Run the covariance analysis.
pub fn run(chain: &Chain) -> Vec<LinCovRow> {
    let (nodes, weights) = gauss_hermite(GH_POINTS);
    let mut mu: Vector6<f64> = chain.bias_dx;
    let mut p: Matrix6<f64> = chain.injection_covariance();
    let mut rows = Vec::with_capacity(chain.tcms.len());
    for (k, t) in chain.tcms.iter().enumerate() {
        if let Some((kr, dxr)) = &chain.retarget
            && *kr == k
        {
            mu += dxr;
        }
        let g = t.gain;
        let dv_mean = g * (t.m * mu - t.offset);
        let dv_cov = g * (t.m * p * t.m.transpose() + t.od_cov) * g.transpose();
        let s = psd_sqrt3(&dv_cov);
        let mut exec = Matrix3::zeros();
        for (a, wa) in nodes.iter().zip(&weights) {
            for (b, wb) in nodes.iter().zip(&weights) {
                for (c, wc) in nodes.iter().zip(&weights) {
                    let dv = dv_mean + s * Vector3::new(*a, *b, *c);
                    if dv.norm() >= chain.min_burn_m_s {
                        exec += chain.gates.covariance(&dv) * (wa * wb * wc);
                    }
                }
            }
        }
        let a = Matrix6::identity() + t.phi_v * g * t.m;
        mu = a * mu - t.phi_v * (g * t.offset);
        p = a * p * a.transpose()
            + t.phi_v * (g * t.od_cov * g.transpose() + exec) * t.phi_v.transpose();
        p = (p + p.transpose()) * 0.5;
        rows.push(LinCovRow {
            mean: chain.m * mu,
            cov: chain.m * p * chain.m.transpose(),
            mean_fpa_rad: (chain.g * mu)[(0, 0)],
            sigma_fpa_rad: (chain.g * p * chain.g.transpose())[(0, 0)].max(0.0).sqrt(),
            dv_mean,
            dv_cov,
        });
    }
    rows
}
