//! The Fig. 4 linearity study (Albert & Schaub Section IV): how far linearized targeting can
//! be pushed.
//!
//! With the nominal carrier at E−1 day and one Jacobian, targets are placed at growing central
//! angles δ = step, 2·step, …, max along downrange (α = 0°) and crossrange (α = 90°, left) from
//! the central site; for each the least-norm V_j is applied and the probe flown. Reported: the
//! error to target (deg of central angle and km), |V_j| (exactly linear in δ by construction),
//! and whether the probe missed the planet — a miss is a result, not an error. A probe that
//! skips out of the atmosphere but stays captured comes back and lands (usually far from its
//! target); such points are reported with their number of skips.

use marsnet_dynamics::body::SECONDS_PER_DAY;
use marsnet_dynamics::sphere::{central_angle_rad, distance_m};
use rayon::prelude::*;
use serde::Serialize;

use crate::central::central;
use crate::delivery::{Delivery, Outcome};
use crate::error::TargetError;
use crate::scenario::DesignConfig;
use crate::targeting::{Jacobian, offset};
use marsnet_dynamics::loads::FlightLoads;

/// One point of the study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinearityPoint {
    /// Desired offset (central angle), deg.
    pub offset_deg: f64,
    /// `downrange` or `crossrange`.
    pub direction: &'static str,
    /// Error to target, deg of central angle (NaN if missed).
    pub error_deg: f64,
    /// Error to target, km (NaN if missed).
    pub error_km: f64,
    /// Required |V_j|, m/s.
    pub vj_m_s: f64,
    /// The probe missed the planet.
    pub missed: bool,
    /// Atmospheric skips before impact (0 for a direct entry).
    pub skips: u32,
    /// Entry loads of the flight (NaN, written null, if missed).
    #[serde(flatten)]
    pub loads: FlightLoads,
}

/// Run the Fig. 4 study.
pub fn run(d: &Delivery<'_>, cfg: &DesignConfig) -> Result<Vec<LinearityPoint>, TargetError> {
    let l = &cfg.linearity;
    let c = central(d, cfg.downrange)?;
    let carrier = d.carrier(-l.separation_days * SECONDS_PER_DAY)?;
    let jac = Jacobian::evaluate(d, &carrier, cfg.jacobian_step_m_s, cfg.differencing)?;
    let pinv = jac.pseudo_inverse()?;
    let steps = (l.max_offset_deg / l.step_deg + 1e-9).floor() as usize;
    let jobs: Vec<(&'static str, f64, f64)> = [("downrange", 0.0), ("crossrange", 90.0)]
        .iter()
        .flat_map(|&(name, alpha)| (1..=steps).map(move |k| (name, alpha, k as f64 * l.step_deg)))
        .collect();
    let r = d.models().body.radius_m;
    jobs.par_iter()
        .map(|&(direction, alpha, delta)| {
            let target = c
                .frame
                .at_angle_linear(f64::to_radians(alpha), delta.to_radians());
            let vj = pinv * offset(jac.nominal, target);
            Ok(match d.jettison_inertial(&carrier, &vj)? {
                Outcome::Landed {
                    site, skips, loads, ..
                } => LinearityPoint {
                    offset_deg: delta,
                    direction,
                    error_deg: central_angle_rad(site, target).to_degrees(),
                    error_km: distance_m(site, target, r) / 1000.0,
                    vj_m_s: vj.norm(),
                    missed: false,
                    skips,
                    loads,
                },
                Outcome::Missed { .. } => LinearityPoint {
                    offset_deg: delta,
                    direction,
                    error_deg: f64::NAN,
                    error_km: f64::NAN,
                    vj_m_s: vj.norm(),
                    missed: true,
                    skips: 0,
                    loads: FlightLoads::UNAVAILABLE,
                },
            })
        })
        .collect()
}
