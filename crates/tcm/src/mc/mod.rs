//! `tcm mc`: the statistical ΔV and delivery Monte Carlo through the TCM schedule (Raofi
//! Tables 6, 10, 11; 20-tcm.md "Statistical model").
//!
//! * [`record`] — per-sample records (serde: the unit that shards are merged from).
//! * [`results`] — the statistics, recomputable from the records (merging shards).
//!
//! Each sample runs the linear chain of [`crate::chain`] (target space, one sample at a time);
//! the nominal and its STMs come from [`crate::design`] once; each sample is a handful of
//! 3 × 3 and 6 × 3 products. Every sample draws from its own stream
//! `TrialStream::new(seed, sample)` (and, when PCS < 1, one uniform from
//! `TrialStream::substream(seed, sample, 1)` for the launch vehicle) and the runner keeps sample
//! order, so results are identical for any thread count and any sharding.

pub mod record;
pub mod results;

use marsnet_stats::{ProgressOptions, StatsError, TrialStream, run_trials};

use crate::chain::{Chain, ChainError, SampleError};
use crate::design::TcmDesign;
use crate::lincov;
use crate::scenario::TcmScenario;
use crate::shutdown::SHUTDOWN_SOURCE;
use record::{SampleRecord, TcmRecord};
use results::{Delivery, McContext, McResults, RetargetInfo};

/// Why `tcm mc` failed.
#[derive(Debug, thiserror::Error)]
pub enum McError {
    /// Setting up the chain.
    #[error("setting up the TCM chain")]
    Chain(#[from] ChainError),
    /// A sample failed (a joint optimization).
    #[error("a sample of the TCM chain")]
    Sample(#[from] SampleError),
    /// Statistics.
    #[error("statistics")]
    Stats(#[from] StatsError),
}

/// A finished run.
#[derive(Debug, Clone)]
pub struct McRun {
    /// The chain.
    pub chain: Chain,
    /// Per-sample records in sample order.
    pub records: Vec<SampleRecord>,
    /// Statistics.
    pub results: McResults,
}

/// The context of the statistics: deterministic chain, LinCov, Table 11 inputs.
///
/// # Errors
/// [`McError`] when the deterministic chain or a LinCov ellipse fails.
pub fn context(sc: &TcmScenario, d: &TcmDesign, chain: &Chain) -> Result<McContext, McError> {
    let mut det = Vec::new();
    chain.run(None, 0.0, &mut det)?;
    let lin = lincov::run(chain)?;
    let lincov = lin
        .iter()
        .map(|r| {
            let mut c = r.cov;
            for i in 0..3 {
                for j in 0..3 {
                    let s = if i < 2 { 1e-3 } else { 1.0 } * if j < 2 { 1e-3 } else { 1.0 };
                    c[(i, j)] *= s;
                }
            }
            Delivery::from_moments(
                [r.mean.x / 1e3, r.mean.y / 1e3, r.mean.z],
                &c,
                r.mean_fpa_rad.to_degrees(),
                r.sigma_fpa_rad.to_degrees(),
            )
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(McContext {
        names: d.tcms.iter().map(|t| t.name.clone()).collect(),
        locations: sc.tcms.iter().map(|t| t.time.clone()).collect(),
        aimpoint_b_r_km: d.nominal.target.x / 1e3,
        aimpoint_b_t_km: d.nominal.target.y / 1e3,
        impact_radius_km: d.bias.impact_radius_m / 1e3,
        nominal_fpa_deg: d.entry_fpa_rad.to_degrees(),
        corridor_center_deg: sc.aimpoint.entry_fpa_deg,
        corridor_half_width_deg: sc.aimpoint.corridor_half_width_deg,
        injection_impact_probability: d.bias.impact_probability,
        q_launch: sc.mc.q_launch,
        q_injection: sc.mc.q_injection,
        q_next: sc.tcms.iter().map(|t| t.q_next).collect(),
        deterministic_dv_m_s: det.iter().map(|o| o.dv_m_s.norm()).collect(),
        lincov,
        joint_tcm12: chain.joint.is_some() || chain.joint3.is_some(),
        joint_tcm3: chain.joint3.is_some(),
        samples_total: sc.mc.samples,
        dv_allocation_m_s: sc.mc.dv_allocation_m_s,
        pcs: sc.injection.pcs,
        capability_sigma_m_s: sc.injection.capability_sigma_m_s,
        retarget: d.mc_retarget.as_ref().map(|r| RetargetInfo {
            tcm: r.tcm.clone(),
            lat_deg: r.site.lat_deg(),
            lon_deg: r.site.lon_rad.to_degrees(),
            dv_m_s: r.dv_m_s.norm(),
            linear_dv_m_s: r.linear_dv_m_s.norm(),
            entry_shift_s: r.solution.entry_tdb_s - d.nominal.entry_tdb_s,
        }),
    })
}

/// One sample.
///
/// # Errors
/// [`SampleError`] when a joint optimization fails for this sample.
pub fn sample(chain: &Chain, seed: u64, i: u64) -> Result<SampleRecord, SampleError> {
    let mut s = TrialStream::new(seed, i);
    let deficit = chain.shutdown.as_ref().map_or(0.0, |sh| {
        sh.deficit_m_s(TrialStream::substream(seed, i, SHUTDOWN_SOURCE).uniform())
    });
    let mut out = Vec::with_capacity(chain.tcms.len());
    chain.run(Some(&mut s), deficit, &mut out)?;
    Ok(SampleRecord {
        sample: i,
        tcms: out.iter().map(TcmRecord::from).collect(),
        injection_deficit_m_s: deficit,
    })
}

/// Run the samples `trials` (all of them, or one shard's) in one call: chain, context,
/// samples on rayon (progress per `progress`), statistics.
///
/// # Errors
/// [`McError`].
pub fn run(
    sc: &TcmScenario,
    d: &TcmDesign,
    trials: &[u64],
    progress: &ProgressOptions,
) -> Result<McRun, McError> {
    let chain = Chain::new(sc, d)?;
    let ctx = context(sc, d, &chain)?;
    let seed = sc.mc.seed;
    let records = run_trials(trials, progress, |i| sample(&chain, seed, i))?;
    let results = results::results(&ctx, &records)?;
    Ok(McRun {
        chain,
        records,
        results,
    })
}
