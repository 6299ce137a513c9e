//! Statistics of a `tcm mc` run from its per-sample records (so a merge of shards recomputes
//! exactly the same numbers): Table 6 (ΔV), Table 10 (delivery after each TCM, with LinCov
//! beside it) and Table 11 (non-nominal impact).
//!
//! * ΔV per TCM: |commanded ΔV| (zero when below the minimum burn, counted as zero): mean,
//!   sample σ (n − 1), 99th percentile (type 7); the per-sample total Σ_k |ΔV_k| likewise with
//!   p90…p99. "Deterministic" is the chain run without injection, OD or execution errors (the
//!   bias removal, split between TCM-1 and TCM-2 when they are optimized jointly).
//! * Delivery after TCM-k: sample covariance of (B·R, B·T), σ_t, ρ, the 1σ ellipse (semi-axes
//!   and orientation θ from T̂ toward R̂), σγ_E.
//! * P(i), Table 11: the impact probability after maneuver i — the mass of the Gaussian with
//!   the delivery's sample mean and covariance (B-plane, about Mars's centre) inside the impact
//!   circle B_imp (quadrature, as the paper's "using mean delivery and sigmas"); after the last
//!   TCM, the probability that γ_E leaves the corridor (Gaussian, sample mean and σ). The
//!   sample fractions are reported beside. Injection: the design's biased-aimpoint probability.
//!   NNIP = Σ P(i) Q(i+1) against the 1e-2 requirement ([`NNIP_REQUIREMENT`]).

use marsnet_stats::{
    CovarianceEllipse, StatsError, Summary, gaussian_disc_probability, normal_outside, percentiles,
};
use nalgebra::{Matrix2, Vector2};
use serde::{Deserialize, Serialize};

use super::record::SampleRecord;

/// Delivery statistics after one TCM (Table 10 columns).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Delivery {
    /// σ B·R, km.
    pub sigma_b_r_km: f64,
    /// σ B·T, km.
    pub sigma_b_t_km: f64,
    /// Correlation of B·R and B·T.
    pub rho: f64,
    /// σ of the time target (TCA), s.
    pub sigma_ltof_s: f64,
    /// 1σ ellipse semi-major axis, km.
    pub smaa_km: f64,
    /// 1σ ellipse semi-minor axis, km.
    pub smia_km: f64,
    /// Orientation of the semi-major axis from T̂ toward R̂, deg.
    pub theta_deg: f64,
    /// σ of the entry flight-path angle, deg.
    pub sigma_fpa_deg: f64,
    /// Mean δB·R from the aimpoint, km.
    pub mean_b_r_km: f64,
    /// Mean δB·T from the aimpoint, km.
    pub mean_b_t_km: f64,
    /// Mean δTCA, s.
    pub mean_dtca_s: f64,
    /// Mean δγ_E, deg.
    pub mean_dfpa_deg: f64,
}

impl Delivery {
    /// From means and a (B·R, B·T, t) covariance in km, km, s and σγ in deg.
    pub fn from_moments(
        mean: [f64; 3],
        cov: &nalgebra::Matrix3<f64>,
        mean_fpa_deg: f64,
        sigma_fpa_deg: f64,
    ) -> Result<Self, StatsError> {
        let (sr, st) = (cov[(0, 0)].sqrt(), cov[(1, 1)].sqrt());
        let e = CovarianceEllipse::from_covariance(cov[(1, 1)], cov[(0, 1)], cov[(0, 0)])?;
        Ok(Self {
            sigma_b_r_km: sr,
            sigma_b_t_km: st,
            // Clamped: for a singular covariance (two samples) rounding can leave |ρ| a few
            // ulp above 1.
            rho: if sr > 0.0 && st > 0.0 {
                (cov[(0, 1)] / (sr * st)).clamp(-1.0, 1.0)
            } else {
                0.0
            },
            sigma_ltof_s: cov[(2, 2)].sqrt(),
            smaa_km: e.semi_major,
            smia_km: e.semi_minor,
            theta_deg: e.orientation_rad.to_degrees(),
            sigma_fpa_deg,
            mean_b_r_km: mean[0],
            mean_b_t_km: mean[1],
            mean_dtca_s: mean[2],
            mean_dfpa_deg: mean_fpa_deg,
        })
    }
}

/// What the statistics need besides the records, from the design (in summary.json beside
/// the statistics; the report, the figures and run.mcap read the aimpoint, impact radius and
/// corridor from here).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct McContext {
    /// TCM names.
    pub names: Vec<String>,
    /// TCM schedule entries (`L+10d`, …).
    pub locations: Vec<String>,
    /// Aimpoint B·R, km.
    pub aimpoint_b_r_km: f64,
    /// Aimpoint B·T, km.
    pub aimpoint_b_t_km: f64,
    /// Impact-circle radius (100 km altitude), km.
    pub impact_radius_km: f64,
    /// γ_E of the nominal, deg.
    pub nominal_fpa_deg: f64,
    /// Corridor centre, deg.
    pub corridor_center_deg: f64,
    /// Corridor half width, deg.
    pub corridor_half_width_deg: f64,
    /// Impact probability of the biased injection aimpoint (Table 5 quantity).
    pub injection_impact_probability: f64,
    /// Q at launch.
    pub q_launch: f64,
    /// Q after injection (TCM-1 not executed).
    pub q_injection: f64,
    /// Q(i+1) per TCM.
    pub q_next: Vec<f64>,
    /// Deterministic ΔV per TCM, m/s.
    pub deterministic_dv_m_s: Vec<f64>,
    /// LinCov delivery per TCM.
    pub lincov: Vec<Delivery>,
    /// TCM-1/TCM-2 joint optimization on.
    pub joint_tcm12: bool,
    /// TCM-3 added to the joint optimization (TCMs 1–3, [`crate::joint3`]).
    pub joint_tcm3: bool,
    /// Samples of the whole run (all shards).
    pub samples_total: usize,
    /// The ΔV allocation, m/s (`mc.dv_allocation_m_s`).
    pub dv_allocation_m_s: f64,
    /// Probability of command shutdown (`injection.pcs`).
    pub pcs: f64,
    /// 1σ of the upper stage's ΔV capability, m/s (`injection.capability_sigma_m_s`).
    pub capability_sigma_m_s: f64,
    /// The landing-site retargeting every sample flies (`[mc.retarget]`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub retarget: Option<RetargetInfo>,
}

/// The retargeting of `[mc.retarget]` (its deterministic part; [`crate::retarget`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RetargetInfo {
    /// The TCM.
    pub tcm: String,
    /// New site latitude, deg.
    pub lat_deg: f64,
    /// New site east longitude, deg.
    pub lon_deg: f64,
    /// |ΔV| of the nonlinear retargeting alone (no errors), m/s.
    pub dv_m_s: f64,
    /// |K⁻¹Δy|, the linear estimate with the TCM's B-plane partials, m/s.
    pub linear_dv_m_s: f64,
    /// Entry epoch shift of the new aimpoint, s.
    pub entry_shift_s: f64,
}

/// The launch vehicle's command shutdown in the samples ([`crate::shutdown`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LaunchVehicle {
    /// Probability of command shutdown, the input.
    pub pcs: f64,
    /// 1σ of the stage's ΔV capability, m/s (the stand-in deficit model's σ).
    pub capability_sigma_m_s: f64,
    /// Samples whose upper stage depleted (deficit > 0).
    pub depleted_samples: usize,
    /// Their fraction of the samples (≈ 1 − PCS).
    pub depleted_fraction: f64,
    /// Mean perigee velocity deficit of the depleted samples, m/s (0 when none).
    pub mean_deficit_m_s: f64,
    /// Largest deficit, m/s.
    pub max_deficit_m_s: f64,
}

/// ΔV statistics of one TCM, m/s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DvStats {
    /// Bias removal without errors.
    pub deterministic: f64,
    /// Mean.
    pub mean: f64,
    /// Sample σ.
    pub sigma: f64,
    /// 99th percentile.
    pub p99: f64,
}

/// One TCM row.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TcmStats {
    /// Name.
    pub name: String,
    /// Schedule entry.
    pub location: String,
    /// ΔV statistics.
    pub dv_m_s: DvStats,
    /// Fraction of samples where the burn was executed (≥ minimum burn).
    pub executed_fraction: f64,
    /// Delivery after this TCM (Monte Carlo).
    pub delivery: Delivery,
    /// Delivery after this TCM (LinCov).
    pub lincov: Delivery,
    /// Whether the Monte Carlo σγ_E means something: the 3σ delivery ellipse fits inside the
    /// impact circle (3 SMAA < impact radius); the paper prints N/A for TCM-1 and TCM-2, the
    /// report prints `n/a` when false.
    pub sigma_fpa_valid: bool,
    /// The same for the LinCov delivery.
    pub lincov_sigma_fpa_valid: bool,
    /// P(i): impact probability after this TCM (last TCM: outside the entry corridor).
    pub impact_probability: f64,
    /// The sample fraction of the same event.
    pub impact_fraction: f64,
    /// Q(i+1).
    pub q_next: f64,
    /// P(i) · Q(i+1).
    pub nnip: f64,
}

/// A Table 11 row before the first TCM.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EventNnip {
    /// P(i).
    pub impact_probability: f64,
    /// Q(i+1).
    pub q_next: f64,
    /// P · Q.
    pub nnip: f64,
}

/// Statistics of the per-sample total ΔV, m/s.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TotalStats {
    /// Σ deterministic.
    pub deterministic: f64,
    /// Mean.
    pub mean: f64,
    /// Sample σ.
    pub sigma: f64,
    /// 90th percentile.
    pub p90: f64,
    /// 95th percentile.
    pub p95: f64,
    /// 99th percentile.
    pub p99: f64,
    /// [p, value] for p = 90…99.
    pub percentiles: Vec<[f64; 2]>,
    /// The allocation, m/s (`mc.dv_allocation_m_s`, 56 m/s for PHX).
    pub allocation_m_s: f64,
    /// The fraction of samples whose total ΔV is within the allocation (Raofi Table 8's
    /// "probability that 56 m/s is sufficient").
    pub within_allocation: f64,
}

/// `results` of `tcm mc`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct McResults {
    /// Samples in these statistics.
    pub samples: usize,
    /// Launch row of Table 11.
    pub launch: EventNnip,
    /// Injection row of Table 11.
    pub injection: EventNnip,
    /// Per TCM.
    pub tcms: Vec<TcmStats>,
    /// Total ΔV.
    pub total_dv_m_s: TotalStats,
    /// Command shutdown and injection deficits.
    pub launch_vehicle: LaunchVehicle,
    /// Σ P(i) Q(i+1).
    pub nnip_total: f64,
    /// Planetary-protection requirement on the total.
    pub nnip_requirement: f64,
    /// Whether the total meets it (`nnip_total <= nnip_requirement`).
    pub nnip_met: bool,
    /// Inputs of the statistics.
    pub context: McContext,
}

/// The planetary-protection requirement on the total non-nominal impact probability (Raofi
/// Table 11).
pub const NNIP_REQUIREMENT: f64 = 1e-2;

/// Delivery statistics of column `k` of the records.
fn delivery_of(records: &[SampleRecord], k: usize) -> Result<Delivery, StatsError> {
    let n = records.len() as f64;
    let mut mean = [0.0; 4];
    for r in records {
        let t = &r.tcms[k];
        for (m, v) in mean.iter_mut().zip(t.delivery.iter().chain([&t.dfpa_deg])) {
            *m += v / n;
        }
    }
    let mut cov = nalgebra::Matrix4::<f64>::zeros();
    for r in records {
        let t = &r.tcms[k];
        let d = nalgebra::Vector4::new(
            t.delivery[0] - mean[0],
            t.delivery[1] - mean[1],
            t.delivery[2] - mean[2],
            t.dfpa_deg - mean[3],
        );
        cov += d * d.transpose();
    }
    cov /= (n - 1.0).max(1.0);
    Delivery::from_moments(
        [mean[0], mean[1], mean[2]],
        &cov.fixed_view::<3, 3>(0, 0).into_owned(),
        mean[3],
        cov[(3, 3)].sqrt(),
    )
}

/// Compute the statistics. Every statistic is defined from one record on: σ's of one record
/// are 0 ([`Summary`]'s convention) and its delivery a point mass; the sample covariance of
/// two is singular (rank 1: ρ = ±1, a zero minor axis), which the ellipse and the impact
/// probability take. A run has at least 2 samples (`mc.samples`); one record is what a
/// shard's own preview may hold.
///
/// # Errors
/// [`StatsError::Empty`] without records; [`StatsError::NonFinite`] or
/// [`StatsError::NonFiniteEntry`] for a non-finite record.
pub fn results(ctx: &McContext, records: &[SampleRecord]) -> Result<McResults, StatsError> {
    if records.is_empty() {
        return Err(StatsError::Empty);
    }
    let n = records.len();
    let last = ctx.names.len().saturating_sub(1);
    let mut tcms = Vec::with_capacity(ctx.names.len());
    for k in 0..ctx.names.len() {
        let mags: Vec<f64> = records.iter().map(|r| r.tcms[k].dv_mag_m_s()).collect();
        let s = Summary::from_values(&mags)?;
        let delivery = delivery_of(records, k)?;
        let (p, frac) = if k == last {
            let mu = ctx.nominal_fpa_deg - ctx.corridor_center_deg + delivery.mean_dfpa_deg;
            let w = ctx.corridor_half_width_deg;
            let p = if delivery.sigma_fpa_deg > 0.0 {
                normal_outside(mu, delivery.sigma_fpa_deg, -w, w)
            } else {
                f64::from(u8::from(mu.abs() > w))
            };
            let outside = records
                .iter()
                .filter(|r| {
                    (ctx.nominal_fpa_deg - ctx.corridor_center_deg + r.tcms[k].dfpa_deg).abs() > w
                })
                .count();
            (p, outside as f64 / n as f64)
        } else {
            let c = Matrix2::new(
                delivery.sigma_b_r_km.powi(2),
                delivery.rho * delivery.sigma_b_r_km * delivery.sigma_b_t_km,
                delivery.rho * delivery.sigma_b_r_km * delivery.sigma_b_t_km,
                delivery.sigma_b_t_km.powi(2),
            );
            let mean = Vector2::new(
                ctx.aimpoint_b_r_km + delivery.mean_b_r_km,
                ctx.aimpoint_b_t_km + delivery.mean_b_t_km,
            );
            let p = gaussian_disc_probability(&mean, &c, &Vector2::zeros(), ctx.impact_radius_km)?;
            let inside = records
                .iter()
                .filter(|r| {
                    let br = ctx.aimpoint_b_r_km + r.tcms[k].delivery[0];
                    let bt = ctx.aimpoint_b_t_km + r.tcms[k].delivery[1];
                    br.hypot(bt) < ctx.impact_radius_km
                })
                .count();
            (p, inside as f64 / n as f64)
        };
        let q = ctx.q_next.get(k).copied().unwrap_or(0.0);
        let lincov = ctx.lincov.get(k).copied().unwrap_or(delivery);
        let fpa_valid = |d: &Delivery| 3.0 * d.smaa_km < ctx.impact_radius_km;
        tcms.push(TcmStats {
            name: ctx.names[k].clone(),
            location: ctx.locations.get(k).cloned().unwrap_or_default(),
            dv_m_s: DvStats {
                deterministic: ctx.deterministic_dv_m_s.get(k).copied().unwrap_or(f64::NAN),
                mean: s.mean,
                sigma: s.std_dev,
                p99: s.p99,
            },
            executed_fraction: mags.iter().filter(|&&m| m > 0.0).count() as f64 / n as f64,
            delivery,
            lincov,
            sigma_fpa_valid: fpa_valid(&delivery),
            lincov_sigma_fpa_valid: fpa_valid(&lincov),
            impact_probability: p,
            impact_fraction: frac,
            q_next: q,
            nnip: p * q,
        });
    }
    let totals: Vec<f64> = records.iter().map(SampleRecord::total_dv_m_s).collect();
    let s = Summary::from_values(&totals)?;
    let ps: Vec<f64> = (90..=99).map(f64::from).collect();
    let pv = percentiles(&totals, &ps)?;
    let injection = EventNnip {
        impact_probability: ctx.injection_impact_probability,
        q_next: ctx.q_injection,
        nnip: ctx.injection_impact_probability * ctx.q_injection,
    };
    let launch = EventNnip {
        impact_probability: 0.0,
        q_next: ctx.q_launch,
        nnip: 0.0,
    };
    let nnip_total = launch.nnip + injection.nnip + tcms.iter().map(|t| t.nnip).sum::<f64>();
    let deficits: Vec<f64> = records
        .iter()
        .map(|r| r.injection_deficit_m_s)
        .filter(|&d| d > 0.0)
        .collect();
    let launch_vehicle = LaunchVehicle {
        pcs: ctx.pcs,
        capability_sigma_m_s: ctx.capability_sigma_m_s,
        depleted_samples: deficits.len(),
        depleted_fraction: deficits.len() as f64 / n.max(1) as f64,
        // (An empty f64 sum is −0.0.)
        mean_deficit_m_s: if deficits.is_empty() {
            0.0
        } else {
            deficits.iter().sum::<f64>() / deficits.len() as f64
        },
        max_deficit_m_s: deficits.iter().copied().fold(0.0, f64::max),
    };
    Ok(McResults {
        samples: n,
        launch,
        injection,
        total_dv_m_s: TotalStats {
            deterministic: ctx.deterministic_dv_m_s.iter().sum(),
            mean: s.mean,
            sigma: s.std_dev,
            p90: pv[0],
            p95: pv[5],
            p99: pv[9],
            percentiles: ps.iter().zip(&pv).map(|(p, v)| [*p, *v]).collect(),
            allocation_m_s: ctx.dv_allocation_m_s,
            within_allocation: totals
                .iter()
                .filter(|&&t| t <= ctx.dv_allocation_m_s)
                .count() as f64
                / totals.len().max(1) as f64,
        },
        launch_vehicle,
        tcms,
        nnip_total,
        nnip_requirement: NNIP_REQUIREMENT,
        nnip_met: nnip_total <= NNIP_REQUIREMENT,
        context: ctx.clone(),
    })
}
