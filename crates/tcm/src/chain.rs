//! The linear TCM chain in target space (20-tcm.md "Statistical model"), one sample at a time;
//! shared by the Monte Carlo ([`crate::mc`], sampled) and LinCov ([`crate::lincov`], its
//! covariances), so neither imports the other.
//!
//! State: δX, the deviation from the nominal at the B-plane evaluation epoch t_eval (6-D,
//! heliocentric ICRF); its target miss δy = M δX = (δB·R, δB·T, δTCA) and entry flight-path
//! angle deviation δγ = g δX. A velocity change Δv at TCM-k adds Φ_k Δv, Φ_k = Φ(t_eval, t_k)[:, v]
//! (so K_k = M Φ_k).
//!
//! 1. Injection: δB ~ N(0, P_B) (Table 4 ellipse) mapped into TCM-1's critical plane,
//!    δv = K⁺ δB + σ_nc n̂ z (K⁺ = K₂ᵀ(K₂K₂ᵀ)⁻¹, n̂ the null direction of K₂); δX = Φ₁ δv.
//!    The planetary-protection bias enters as the velocity offset at TCM-1 that the nonlinear
//!    removal maneuver of `tcm design` cancels: δX_bias = −Φ₁ ΔV_removal. (The linear image of
//!    the Table 5 offset itself, K₁⁻¹Δy, is 3.4× too large for Open because TCA is nonlinear
//!    in B over 430 000 km; the removal ΔV of the nonlinear design is the truth to carry.)
//! 2. At TCM-k: knowledge error n_k ~ N(0, P_od,k) (σB·R, σB·T, ρ; σt independent); estimate
//!    ŷ = M_k δX + n_k (M_k = M for B-plane targets, M_E of [`TcmDesign::m_entry`] for entry
//!    targets, whose aimpoint |B| follows v∞ to hold γ_E); commanded ΔV_k = G_k (ŷ − o_k) with G_k = −K_k⁻¹ (three targets) or
//!    −K₂ᵀ(K₂K₂ᵀ)⁻¹ on the B rows (two targets); o_k the target offset (TCM-2's optional radial
//!    bias along the aimpoint's B̂, else 0).
//! 3. TCM-1/TCM-2 joint optimization (when on): TCM-1 aims at the intermediate target b that
//!    minimises |ΔV₁| + |ΔV₂| for the estimated miss ([`crate::joint`]).
//!    With TCM-3 added (`mc.joint_tcm3`, [`crate::joint3`]): at TCM-1 the plan over TCMs 1–3
//!    that minimises |ΔV₁| + |ΔV₂| + |ΔV₃| with TCM-2's aimpoint b₂ at least r radially away
//!    (ĉᵀb₂ ≥ r, ĉ = (B̂·R̂, B̂·T̂, 0) of the aimpoint, r = `mc.tcm2_radial_bias_km` when > 0,
//!    else no constraint); at TCM-2 the TCM-2/3 plan for the miss seen then, same constraint;
//!    TCM-3 then targets the aimpoint. The plans use the B-plane partials M Φ_k of all three
//!    TCMs (also when TCM-3 flies entry targets, whose |B| row differs by the v∞ term only).
//! 4. |ΔV_k| below the minimum burn: not executed (zero, no execution error). Otherwise the
//!    executed ΔV is ΔV_k + e, e from the Gates model ([`crate::gates`]); δX += Φ_k (ΔV_k + e).
//! 5. After each TCM: the delivery δy, δγ.
//!
//! Alternatives (20-tcm.md): a 6 × 6 injection covariance P0 at the start state
//! (δX = Φ(t_eval, t0) S0 z) instead of the ellipse, and per TCM a 6 × 6 OD state covariance
//! P_k (n = M_k Φ(t_eval, t_k) S_k z) instead of the target-space σ's ([`crate::covariance`]).
//!
//! Landing-site retargeting at TCM-k (`[mc.retarget]`, [`crate::retarget::mc_case`]): from
//! TCM-k on the reference is the retargeted trajectory, so the spacecraft arrives at TCM-k
//! off it by δX_ret, which TCM-k corrects with the rest. The retargeted trajectory's STMs and
//! partials are taken equal to the nominal's (linear).
//! * A TCM that corrects it alone: δX_ret = −Φ_k ΔV_ret, ΔV_ret the nonlinear retargeting, so
//!   the deterministic TCM-k commands exactly ΔV_ret (G_k M_k Φ_k = −I).
//! * The first TCM of a joint plan (TCM-1 with the joint optimization; TCM-1 or TCM-2 of the
//!   TCMs 1–3 plan): δX_ret = −Φ_k K_k⁻¹ Δy, whose target-space miss M δX_ret = −Δy is the new
//!   site's targets on the nominal approach minus the nominal's ([`crate::design::Retarget`]
//!   `offset`). The plan splits a miss between TCMs; what it must see is the miss itself, and
//!   the image K_k ΔV_ret of a single-impulse retargeting is not that miss when the single
//!   impulse is far from linear (PHX Close at ±93° from TCM-1, near the 180° transfer angle:
//!   82.8 m/s nonlinear against 87.7 m/s linear). Checked against an independent nonlinear
//!   optimum of the TCM-1/TCM-2 pair (`crates/tcm/tests/crosscheck_python_retarget.rs`).
//!
//! Launch-vehicle depletion ([`crate::shutdown`], when PCS < 1): the sample's perigee deficit
//! Δv_p (drawn by the caller from its own sub-stream) adds δX_deficit = Δv_p · dx_per_m_s to
//! the injection deviation.
//!
//! Random draws per sample, in this order from the sample's own stream
//! `TrialStream::new(seed, sample)`: 3 normals for the injection (6 with a covariance), then
//! per TCM 3 for the OD error (6 with a state covariance) and 3 for the execution error (always drawn, so a sample's stream never depends on
//! whether a burn was skipped).

use marsnet_stats::TrialStream;
use nalgebra::{Matrix2, Matrix3, Matrix3x2, Matrix6x3, RowVector6, Vector2, Vector3, Vector6};

use crate::covariance::{psd_sqrt3, psd_sqrt6};
use crate::design::TcmDesign;
use crate::gates::GatesModel;
use crate::joint::{JointError, JointOptimizer};
use crate::joint3::{Joint3, Joint3Error};
use crate::nominal::{critical_plane, guidance_gain};
use crate::scenario::{Targets, TcmScenario};
use crate::shutdown::Shutdown;

/// Why the chain cannot be set up.
#[derive(Debug, thiserror::Error)]
pub enum ChainError {
    /// A TCM's partials cannot be inverted.
    #[error("{tcm}: the target-space partials K are singular for {targets} targets")]
    Singular {
        /// TCM name.
        tcm: String,
        /// "three" or "two".
        targets: &'static str,
    },
    /// A covariance is not positive semi-definite.
    #[error("{what}: covariance is not positive semi-definite")]
    Covariance {
        /// Which.
        what: String,
    },
    /// The joint optimizer rejected K₁, K₂.
    #[error("TCM-1/TCM-2 joint optimization")]
    Joint(#[from] JointError),
    /// The TCM-1/2/3 optimizer rejected K₁, K₂, K₃ or the bias.
    #[error("TCM-1/2/3 joint optimization")]
    Joint3(#[from] Joint3Error),
    /// `[mc.retarget]` is on but the design has no retargeting.
    #[error("landing-site retargeting")]
    Retarget(#[from] RetargetMissing),
    /// No TCM.
    #[error("the schedule has no TCM")]
    Empty,
}

/// The retargeting of `[mc.retarget]` was not computed into the design
/// ([`crate::retarget::mc_case`]).
#[derive(Debug, thiserror::Error)]
#[error(
    "mc.retarget names {tcm} but the design carries no retargeting (compute it with retarget::mc_case)"
)]
pub struct RetargetMissing {
    /// The TCM named.
    pub tcm: String,
}

/// Why one sample of the chain failed.
#[derive(Debug, thiserror::Error)]
pub enum SampleError {
    /// The TCM-1/TCM-2 joint optimization.
    #[error("TCM-1/TCM-2 joint optimization")]
    Joint(#[from] JointError),
    /// The TCM-1/2/3 joint optimization.
    #[error("TCM-1/2/3 joint optimization")]
    Joint3(#[from] Joint3Error),
}

/// One TCM of the chain, precomputed.
#[derive(Debug, Clone)]
pub struct ChainTcm {
    /// Name.
    pub name: String,
    /// Φ(t_eval, t_k)[:, v].
    pub phi_v: Matrix6x3<f64>,
    /// Target rows of this TCM: M (B-plane targets) or M_E (entry targets).
    pub m: nalgebra::Matrix3x6<f64>,
    /// K_k = M_k Φ_k.
    pub k: Matrix3<f64>,
    /// Guidance gain G_k (ΔV = G_k (ŷ − o_k)).
    pub gain: Matrix3<f64>,
    /// Lower-triangular factor of the OD knowledge covariance (m, m, s) — target-space σ's.
    pub od_factor: Matrix3<f64>,
    /// OD knowledge from a 6 × 6 state covariance: n = od_state_map z, z ~ N(0, I₆)
    /// (od_state_map = M_k Φ(t_eval, t_k) S_k); replaces `od_factor` when present.
    pub od_state_map: Option<nalgebra::Matrix3x6<f64>>,
    /// OD knowledge covariance.
    pub od_cov: Matrix3<f64>,
    /// Target offset o_k (m, m, s).
    pub offset: Vector3<f64>,
}

/// The whole chain, computed once from the design (the nominal and its STMs).
#[derive(Debug, Clone)]
pub struct Chain {
    /// M = ∂y/∂x at t_eval.
    pub m: nalgebra::Matrix3x6<f64>,
    /// g = ∂γ_E/∂x at t_eval.
    pub g: RowVector6<f64>,
    /// TCMs in order.
    pub tcms: Vec<ChainTcm>,
    /// Bias deviation δX_bias.
    pub bias_dx: Vector6<f64>,
    /// Injection: K⁺ (3 × 2).
    pub k_plus: Matrix3x2<f64>,
    /// Injection: factor of P_B (B·R, B·T).
    pub p_b_factor: Matrix2<f64>,
    /// Injection: non-critical direction n̂ × σ_nc.
    pub noncritical: Vector3<f64>,
    /// Injection from a 6 × 6 covariance instead: δX = Φ(t_eval, t0) S0 z, z ~ N(0, I₆).
    pub injection_map6: Option<nalgebra::Matrix6<f64>>,
    /// Joint optimizer of TCM-1/TCM-2, when on.
    pub joint: Option<JointOptimizer>,
    /// Joint optimizer of TCMs 1–3, when on (replaces `joint` in the chain).
    pub joint3: Option<Joint3>,
    /// Gates model.
    pub gates: GatesModel,
    /// Minimum burn, m/s.
    pub min_burn_m_s: f64,
    /// The launch vehicle's command-shutdown model, when PCS < 1.
    pub shutdown: Option<Shutdown>,
    /// Landing-site retargeting (`[mc.retarget]`): the TCM index k and the deviation from the
    /// retargeted trajectory that the spacecraft carries into TCM-k, −Φ_k ΔV_retarget.
    pub retarget: Option<(usize, Vector6<f64>)>,
}

/// One TCM's outcome in one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TcmOutcome {
    /// Commanded ΔV (zero when below the minimum burn), m/s.
    pub dv_m_s: Vector3<f64>,
    /// Executed ΔV, m/s.
    pub executed_m_s: Vector3<f64>,
    /// Delivery after the TCM: δB·R, δB·T (m), δTCA (s).
    pub delivery: Vector3<f64>,
    /// Entry flight-path angle deviation after the TCM, rad.
    pub dfpa_rad: f64,
}

/// A square root of a 3 × 3 covariance that must be positive semi-definite (eigenvalues
/// ≥ −1e-12 × trace), tolerating zero variances.
fn psd_factor(c: &Matrix3<f64>) -> Option<Matrix3<f64>> {
    let min = c.symmetric_eigen().eigenvalues.min();
    (min >= -1e-12 * c.trace().abs().max(1e-300)).then(|| psd_sqrt3(c))
}

/// OD covariance in target space from σB·R, σB·T (m), ρ, σt (s).
pub fn od_covariance(sr: f64, st: f64, rho: f64, sltof: f64) -> Matrix3<f64> {
    Matrix3::new(
        sr * sr,
        rho * sr * st,
        0.0,
        rho * sr * st,
        st * st,
        0.0,
        0.0,
        0.0,
        sltof * sltof,
    )
}

impl Chain {
    /// Set up from the scenario and its design.
    pub fn new(sc: &TcmScenario, d: &TcmDesign) -> Result<Self, ChainError> {
        let first = d.tcms.first().ok_or(ChainError::Empty)?;
        let aim_b = Vector2::new(d.nominal.target.x, d.nominal.target.y);
        let b_hat = aim_b / aim_b.norm();
        let mut tcms = Vec::with_capacity(d.tcms.len());
        for (k, (p, c)) in d.tcms.iter().zip(&sc.tcms).enumerate() {
            let phi_v: Matrix6x3<f64> = p.phi_to_eval.fixed_view::<6, 3>(0, 3).into_owned();
            let m = if c.targets == Targets::Entry {
                d.m_entry
            } else {
                d.m
            };
            let k_mat = m * phi_v;
            let g = guidance_gain(&k_mat, c.targets).ok_or_else(|| ChainError::Singular {
                tcm: p.name.clone(),
                targets: match c.targets {
                    Targets::Three => "three",
                    Targets::Two => "two",
                    Targets::Entry => "entry",
                },
            })?;
            let od_state_map = match &c.od.covariance {
                None => None,
                Some(cov) => {
                    let pk = cov
                        .icrf_si(&p.state)
                        .ok_or_else(|| ChainError::Covariance {
                            what: format!("{} OD state covariance", p.name),
                        })?;
                    Some(m * p.phi_to_eval * psd_sqrt6(&pk))
                }
            };
            let od_cov = match &od_state_map {
                Some(map) => map * map.transpose(),
                None => od_covariance(
                    c.od.sigma_b_r_km * 1e3,
                    c.od.sigma_b_t_km * 1e3,
                    c.od.rho,
                    c.od.sigma_ltof_s,
                ),
            };
            let od_factor = psd_factor(&od_cov).ok_or_else(|| ChainError::Covariance {
                what: format!("{} OD knowledge", p.name),
            })?;
            let r = if k == 1 {
                sc.mc.tcm2_radial_bias_km * 1e3
            } else {
                0.0
            };
            tcms.push(ChainTcm {
                name: p.name.clone(),
                phi_v,
                m,
                k: k_mat,
                gain: g,
                od_factor,
                od_state_map,
                od_cov,
                offset: Vector3::new(r * b_hat.x, r * b_hat.y, 0.0),
            });
        }
        let (k_plus, n) = critical_plane(&first.k).ok_or_else(|| ChainError::Singular {
            tcm: first.name.clone(),
            targets: "two",
        })?;
        let p_b_factor = d
            .fom
            .p_b
            .cholesky()
            .ok_or_else(|| ChainError::Covariance {
                what: "injection B-plane ellipse".into(),
            })?
            .l();
        let joint = if sc.mc.joint_tcm12 && tcms.len() >= 2 {
            Some(JointOptimizer::new(&tcms[0].k, &tcms[1].k)?)
        } else {
            None
        };
        let joint3 = if sc.mc.joint_tcm12 && sc.mc.joint_tcm3 && tcms.len() >= 3 {
            let plan_k = |t: &ChainTcm| d.m * t.phi_v;
            let r = sc.mc.tcm2_radial_bias_km * 1e3;
            let radial = (r > 0.0).then(|| (Vector3::new(b_hat.x, b_hat.y, 0.0), r));
            Some(Joint3::new(
                &plan_k(&tcms[0]),
                &plan_k(&tcms[1]),
                &plan_k(&tcms[2]),
                radial,
            )?)
        } else {
            None
        };
        let bias_dx = -(tcms[0].phi_v * d.bias.removal_dv3_m_s);
        let retarget = if sc.mc.retarget.is_off() {
            None
        } else {
            let r = d.mc_retarget.as_ref().ok_or_else(|| RetargetMissing {
                tcm: sc.mc.retarget.tcm.clone(),
            })?;
            let k = tcms
                .iter()
                .position(|t| t.name == r.tcm)
                .ok_or_else(|| RetargetMissing { tcm: r.tcm.clone() })?;
            // A TCM of a joint plan gets the retargeting as the target-space miss Δy (the
            // module docs); a TCM correcting it alone, as its nonlinear ΔV.
            let in_plan = match k {
                0 => joint.is_some() || joint3.is_some(),
                1 => joint3.is_some(),
                _ => false,
            };
            let dv = if in_plan { r.linear_dv_m_s } else { r.dv_m_s };
            Some((k, -(tcms[k].phi_v * dv)))
        };
        Ok(Self {
            m: d.m,
            g: d.g_fpa,
            tcms,
            bias_dx,
            k_plus,
            p_b_factor,
            noncritical: n * sc.injection.noncritical_sigma_m_s,
            injection_map6: d
                .injection_cov_icrf
                .as_ref()
                .map(|p0| d.phi_eval_start * psd_sqrt6(p0)),
            joint,
            joint3,
            gates: sc.gates.clone(),
            min_burn_m_s: sc.mc.min_burn_m_s,
            shutdown: Shutdown::new(&sc.injection, d, crate::design::mu_m3_s2(sc)[1]),
            retarget,
        })
    }

    /// Injection deviation (with the bias) for standard normals `z` (the first 3 for the
    /// ellipse model, all 6 for a covariance).
    pub fn injection(&self, z: [f64; 6]) -> Vector6<f64> {
        if let Some(map) = &self.injection_map6 {
            return self.bias_dx + map * Vector6::from(z);
        }
        let db = self.p_b_factor * Vector2::new(z[0], z[1]);
        let dv = self.k_plus * db + self.noncritical * z[2];
        self.bias_dx + self.tcms[0].phi_v * dv
    }

    /// Injection covariance of δX at t_eval (bias excluded).
    pub fn injection_covariance(&self) -> nalgebra::Matrix6<f64> {
        match &self.injection_map6 {
            Some(map) => map * map.transpose(),
            None => {
                let p_b = self.p_b_factor * self.p_b_factor.transpose();
                let p_v = self.k_plus * p_b * self.k_plus.transpose()
                    + self.noncritical * self.noncritical.transpose();
                self.tcms[0].phi_v * p_v * self.tcms[0].phi_v.transpose()
            }
        }
    }

    /// The guidance law: the ΔV that TCM `k` (schedule index) commands for the estimated miss
    /// `estimate` = ŷ_k (m, m, s) — the joint plans at TCM-1 (and TCM-2 with TCMs 1–3 joint),
    /// G_k(ŷ − o_k) otherwise, zero below the minimum burn (module docs, steps 2–4). The Monte
    /// Carlo flies it on each sample's estimate; LinCov takes its moments over the estimate's
    /// distribution ([`crate::lincov`]), so the two model one guidance.
    ///
    /// # Errors
    /// [`SampleError`] when a joint optimization fails for this estimate.
    ///
    /// # Panics
    /// Never for `k` within the schedule; `k` past it panics (an internal index).
    pub fn command(&self, k: usize, estimate: &Vector3<f64>) -> Result<Vector3<f64>, SampleError> {
        let t = &self.tcms[k];
        let final_offset = Vector3::zeros();
        let dv = match (&self.joint3, &self.joint, k) {
            (Some(j), _, 0) => j.solve_at_tcm1(estimate, &final_offset)?.dv1,
            (Some(j), _, 1) => j.solve_at_tcm2(estimate, &final_offset)?.dv2,
            (None, Some(j), 0) => j.solve(estimate, &self.tcms[1].offset)?.dv1,
            _ => t.gain * (estimate - t.offset),
        };
        Ok(if dv.norm() < self.min_burn_m_s {
            Vector3::zeros()
        } else {
            dv
        })
    }

    /// The gain G_k and offset o_k when TCM `k` flies the linear law G_k(ŷ − o_k) (up to the
    /// minimum burn), `None` where a joint plan commands it.
    pub fn linear_law(&self, k: usize) -> Option<(Matrix3<f64>, Vector3<f64>)> {
        let joint = match k {
            0 => self.joint.is_some() || self.joint3.is_some(),
            1 => self.joint3.is_some(),
            _ => false,
        };
        let t = self.tcms.get(k)?;
        (!joint).then_some((t.gain, t.offset))
    }

    /// Run one sample with the perigee velocity deficit `deficit_m_s` (0 for a commanded
    /// shutdown; used only with a [`Shutdown`] model); `stream = None` runs the deterministic
    /// chain (no injection, OD or execution errors — the bias only).
    pub fn run(
        &self,
        mut stream: Option<&mut TrialStream>,
        deficit_m_s: f64,
        out: &mut Vec<TcmOutcome>,
    ) -> Result<(), SampleError> {
        out.clear();
        let normals = |s: &mut Option<&mut TrialStream>, n: usize| -> [f64; 6] {
            let mut z = [0.0; 6];
            if let Some(s) = s {
                for v in z.iter_mut().take(n) {
                    *v = s.standard_normal();
                }
            }
            z
        };
        let n_inj = if self.injection_map6.is_some() { 6 } else { 3 };
        let mut dx = self.injection(normals(&mut stream, n_inj));
        if let Some(sh) = &self.shutdown
            && deficit_m_s != 0.0
        {
            dx += sh.dx_per_m_s * deficit_m_s;
        }
        for (k, t) in self.tcms.iter().enumerate() {
            if let Some((kr, dxr)) = &self.retarget
                && *kr == k
            {
                dx += dxr;
            }
            let knowledge = match &t.od_state_map {
                Some(map) => map * Vector6::from(normals(&mut stream, 6)),
                None => {
                    let z = normals(&mut stream, 3);
                    t.od_factor * Vector3::new(z[0], z[1], z[2])
                }
            };
            let dv = self.command(k, &(t.m * dx + knowledge))?;
            let z3 = normals(&mut stream, 3);
            let ze = [z3[0], z3[1], z3[2]];
            let executed = if dv == Vector3::zeros() {
                dv
            } else if stream.is_some() {
                dv + self.gates.error(&dv, ze)
            } else {
                dv
            };
            dx += t.phi_v * executed;
            out.push(TcmOutcome {
                dv_m_s: dv,
                executed_m_s: executed,
                delivery: self.m * dx,
                dfpa_rad: (self.g * dx)[(0, 0)],
            });
        }
        Ok(())
    }
}
