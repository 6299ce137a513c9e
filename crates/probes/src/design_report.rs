//! Everything `target design` computes — the network (Section V, Table 2, Fig. 6), the Fig. 3
//! demonstration and the Fig. 4 linearity study — and its typed `summary.json` results,
//! including the limits of linearized targeting read off Fig. 4 (first miss, first skip, the
//! errors at 1° and 3°).

use serde::Serialize;

use crate::central::SiteSummary;
use crate::delivery::Delivery;
use crate::demo::DemoResult;
use crate::design::{CurvePoint, DesignResult, ProbeDesign};
use crate::error::TargetError;
use crate::linearity::LinearityPoint;
use crate::scenario::{DesignConfig, Models};

/// Everything `target design` computes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignReport {
    /// The network (Table 2, Fig. 6).
    pub network: DesignResult,
    /// Fig. 3.
    pub demo: DemoResult,
    /// Fig. 4.
    pub linearity: Vec<LinearityPoint>,
}

/// Run the network design, the Fig. 3 demonstration and the Fig. 4 linearity study, all with
/// the design tolerances (`design.rtol`, ...).
///
/// # Errors
/// The first failing propagation, root solve or singular Jacobian.
pub fn report(models: &Models, cfg: &DesignConfig) -> Result<DesignReport, TargetError> {
    let d = Delivery::new(models).with_tolerances(cfg.tolerances(&models.tolerances));
    let (network, (demo, linearity)) = rayon::join(
        || crate::design::run(&d, cfg),
        || {
            rayon::join(
                || crate::demo::run(&d, cfg),
                || crate::linearity::run(&d, cfg),
            )
        },
    );
    Ok(DesignReport {
        network: network?,
        demo: demo?,
        linearity: linearity?,
    })
}

/// A unit jettison direction in the carrier's RTN frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RtnUnit {
    /// V̂_j · r̂.
    pub r: f64,
    /// V̂_j · θ̂.
    pub theta: f64,
    /// V̂_j · ĥ.
    pub h: f64,
}

/// One pair of the network in `summary.json` (a Table 2 row, its probes and Fig. 6 curve).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PairSummary {
    /// Pair name.
    pub name: String,
    /// Downrange target of the `+` probe, km.
    pub downrange_km: f64,
    /// Crossrange target of the `+` probe (positive left), km.
    pub crossrange_km: f64,
    /// Jettison time, days before entry.
    pub jettison_days: f64,
    /// Jettison speed of the linear design, m/s.
    pub vj_m_s: f64,
    /// Unit jettison direction of the `+` probe.
    pub vj_hat: RtnUnit,
    /// Errors to target of the `+` and `−` probes, km.
    pub errors_km: [f64; 2],
    /// The `+` and `−` probes (with their Newton refinement, if run).
    pub probes: [ProbeDesign; 2],
    /// Fig. 6 curve.
    pub curve: Vec<CurvePoint>,
}

/// A Fig. 4 point at a given offset: whether the probe missed, and its error to target.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LinearityAt {
    /// The probe missed the planet.
    pub missed: bool,
    /// Error to target, km (NaN, written null, if missed).
    pub error_km: f64,
}

/// The limits of linearized targeting along one direction of Fig. 4.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinearityLimits {
    /// `downrange` or `crossrange`.
    pub direction: &'static str,
    /// Smallest offset whose probe missed the planet, deg (`None`: none in range).
    pub first_miss_deg: Option<f64>,
    /// Smallest offset whose probe skipped out and re-entered, deg (`None`: none).
    pub first_skip_deg: Option<f64>,
    /// The point at 1° offset (`None`: not on the study's grid).
    pub at_1_deg: Option<LinearityAt>,
    /// The point at 3° offset (`None`: not on the study's grid).
    pub at_3_deg: Option<LinearityAt>,
}

/// The directions of the Fig. 4 study.
pub const LINEARITY_DIRECTIONS: [&str; 2] = ["downrange", "crossrange"];

fn min_offset(points: &[LinearityPoint], dir: &str, f: fn(&LinearityPoint) -> bool) -> Option<f64> {
    let m = points
        .iter()
        .filter(|l| l.direction == dir && f(l))
        .map(|l| l.offset_deg)
        .fold(f64::INFINITY, f64::min);
    m.is_finite().then_some(m)
}

impl LinearityLimits {
    /// The limits along `direction` of the study's `points`.
    pub fn of(points: &[LinearityPoint], direction: &'static str) -> Self {
        let at = |deg: f64| {
            points
                .iter()
                .find(|l| l.direction == direction && (l.offset_deg - deg).abs() < 1e-9)
                .map(|l| LinearityAt {
                    missed: l.missed,
                    error_km: l.error_km,
                })
        };
        Self {
            direction,
            first_miss_deg: min_offset(points, direction, |l| l.missed),
            first_skip_deg: min_offset(points, direction, |l| l.skips > 0),
            at_1_deg: at(1.0),
            at_3_deg: at(3.0),
        }
    }
}

/// The `results` of `summary.json` for `target design` (10-target.md contract:
/// `central_site`, `vj_m_s`, `pairs: [{name, downrange_km, crossrange_km, jettison_days,
/// vj_hat: {r, theta, h}, errors_km: [plus, minus]}]`, `demo: {max_error_km, cases}`,
/// `linearity: [{offset_deg, direction, error_km, vj_m_s, missed}]`), plus the refinement, the
/// Fig. 6 curves and the Fig. 4 limits.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignSummary {
    /// The central landing site.
    pub central_site: SiteSummary,
    /// Downrange azimuth, deg from north.
    pub downrange_azimuth_deg: f64,
    /// The common jettison speed, m/s.
    pub vj_m_s: f64,
    /// The pairs in scenario order.
    pub pairs: Vec<PairSummary>,
    /// Fig. 3.
    pub demo: DemoResult,
    /// Fig. 4 (errors of missed points are NaN, written null).
    pub linearity: Vec<LinearityPoint>,
    /// Fig. 4 limits, per direction (downrange, crossrange).
    pub linearity_limits: Vec<LinearityLimits>,
}

impl DesignSummary {
    /// The summary of a design run.
    pub fn of(r: &DesignReport) -> Self {
        let n = &r.network;
        Self {
            central_site: SiteSummary {
                lat_deg: n.central_lat_deg,
                lon_deg: n.central_lon_deg,
                impact_s: n.central_impact_s,
                loads: n.central_loads,
            },
            downrange_azimuth_deg: n.downrange_azimuth_deg,
            vj_m_s: n.vj_m_s,
            pairs: n
                .pairs
                .iter()
                .map(|p| PairSummary {
                    name: p.name.clone(),
                    downrange_km: p.downrange_km,
                    crossrange_km: p.crossrange_km,
                    jettison_days: p.jettison_days,
                    vj_m_s: p.vj_m_s,
                    vj_hat: RtnUnit {
                        r: p.vj_hat_rtn[0],
                        theta: p.vj_hat_rtn[1],
                        h: p.vj_hat_rtn[2],
                    },
                    errors_km: [p.probes[0].error_km, p.probes[1].error_km],
                    probes: p.probes.clone(),
                    curve: p.curve.clone(),
                })
                .collect(),
            demo: r.demo.clone(),
            linearity: r.linearity.clone(),
            linearity_limits: LINEARITY_DIRECTIONS
                .iter()
                .map(|d| LinearityLimits::of(&r.linearity, d))
                .collect(),
        }
    }
}
