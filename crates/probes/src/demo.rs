//! The Fig. 3 demonstration of linearized targeting (Albert & Schaub Section IV).
//!
//! For each demonstration carrier (the central entry state with entry heading 90°, due East,
//! and 0°, due North), the Jacobian is computed once at the jettison time (E−1 day), targets
//! are placed on a circle of radius 0.5° about that carrier's central landing site (in the
//! local tangent plane, see [`crate::downrange`]) at offset angles α_k = 360°·k/n from
//! downrange (positive toward the left), each target's
//! least-norm V_j (Eq. 7) is applied, and the probe is flown to the surface. Reported per
//! target: achieved vs target site, the error (great-circle distance) and its downrange and
//! crossrange components (achieved minus target), and |V_j| vs α (Fig. 3b).

use marsnet_dynamics::body::SECONDS_PER_DAY;
use marsnet_dynamics::sphere::distance_m;
use rayon::prelude::*;
use serde::Serialize;

use crate::central::central;
use crate::delivery::Delivery;
use crate::error::TargetError;
use crate::scenario::DesignConfig;
use crate::targeting::{Jacobian, offset};

/// One target of the demonstration.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DemoCase {
    /// Carrier entry heading, deg.
    pub heading_deg: f64,
    /// Offset direction from downrange (positive left), deg.
    pub offset_angle_deg: f64,
    /// Target latitude, deg.
    pub target_lat_deg: f64,
    /// Target longitude, deg.
    pub target_lon_deg: f64,
    /// Target offset from the central site (Δlon, Δlat), deg.
    pub target_offset_deg: [f64; 2],
    /// Achieved latitude, deg (NaN if missed).
    pub lat_deg: f64,
    /// Achieved longitude, deg (NaN if missed).
    pub lon_deg: f64,
    /// Achieved offset from the central site (Δlon, Δlat), deg.
    pub achieved_offset_deg: [f64; 2],
    /// Error to target, km.
    pub error_km: f64,
    /// Downrange component of achieved − target, km.
    pub error_downrange_km: f64,
    /// Crossrange component of achieved − target (positive left), km.
    pub error_crossrange_km: f64,
    /// Required |V_j|, m/s.
    pub vj_m_s: f64,
    /// V_j in the carrier's RTN frame (r, θ, h), m/s.
    pub vj_rtn_m_s: [f64; 3],
    /// Entry loads of the flight.
    #[serde(flatten)]
    pub loads: marsnet_dynamics::loads::FlightLoads,
}

/// The demonstration for all carriers.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DemoResult {
    /// Largest error over all cases, km.
    pub max_error_km: f64,
    /// Every case, carrier by carrier.
    pub cases: Vec<DemoCase>,
}

/// Run the Fig. 3 demonstration.
pub fn run(base: &Delivery<'_>, cfg: &DesignConfig) -> Result<DemoResult, TargetError> {
    let models = base.models();
    let demo = &cfg.demo;
    let per_carrier = demo
        .headings_deg
        .par_iter()
        .map(|&heading_deg| -> Result<Vec<DemoCase>, TargetError> {
            let mut entry = base.entry();
            entry.heading_rad = heading_deg.to_radians();
            let d = base.with_entry(entry);
            let c = central(&d, cfg.downrange)?;
            let carrier = d.carrier(-demo.separation_days * SECONDS_PER_DAY)?;
            let jac = Jacobian::evaluate(&d, &carrier, cfg.jacobian_step_m_s, cfg.differencing)?;
            let pinv = jac.pseudo_inverse()?;
            let r = models.body.radius_m;
            (0..demo.targets)
                .into_par_iter()
                .map(|k| {
                    let alpha = 360.0 * k as f64 / demo.targets as f64;
                    let target = c
                        .frame
                        .at_angle_linear(alpha.to_radians(), demo.radius_deg.to_radians());
                    let vj = pinv * offset(jac.nominal, target);
                    let what =
                        format!("demonstration probe at {alpha} deg, heading {heading_deg} deg");
                    let (site, loads) = d.jettison_inertial(&carrier, &vj)?.landed(what)?;
                    let (dt, ct) = c.frame.distances_of(target);
                    let (da, ca) = c.frame.distances_of(site);
                    let to = offset(c.frame.center, target);
                    let ao = offset(c.frame.center, site);
                    let rtn = carrier.rtn.components(&vj);
                    Ok(DemoCase {
                        heading_deg,
                        offset_angle_deg: alpha,
                        target_lat_deg: target.lat_deg(),
                        target_lon_deg: target.lon_deg(),
                        target_offset_deg: [to.x.to_degrees(), to.y.to_degrees()],
                        lat_deg: site.lat_deg(),
                        lon_deg: site.lon_deg(),
                        achieved_offset_deg: [ao.x.to_degrees(), ao.y.to_degrees()],
                        error_km: distance_m(site, target, r) / 1000.0,
                        error_downrange_km: (da - dt) / 1000.0,
                        error_crossrange_km: (ca - ct) / 1000.0,
                        vj_m_s: vj.norm(),
                        vj_rtn_m_s: [rtn.x, rtn.y, rtn.z],
                        loads,
                    })
                })
                .collect()
        })
        .collect::<Result<Vec<_>, _>>()?;
    let cases: Vec<DemoCase> = per_carrier.into_iter().flatten().collect();
    let max_error_km = cases.iter().map(|c| c.error_km).fold(0.0, f64::max);
    Ok(DemoResult {
        max_error_km,
        cases,
    })
}
