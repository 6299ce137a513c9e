//! `target design`: a network of probe pairs with one common jettison speed (Albert & Schaub
//! Section V, Fig. 6, Table 2).
//!
//! For a pair with target offset (d, c) from the central landing site (the second probe of
//! the pair at (−d, −c)):
//!
//! 1. |V_j(t_j)| vs jettison time (Fig. 6): at each t_j of a grid over the bracket, the carrier
//!    is back-propagated to t_j, the Jacobian J(t_j) evaluated (see [`crate::targeting`]) and
//!    V_j = Jᵀ(JJᵀ)⁻¹Δx for the pair's offset Δx.
//! 2. The jettison time solves |V_j(t_j)| = V_common (default 0.1 m/s): the first sign change
//!    of |V_j| − V_common along the grid, from the bracket's entry-side end, refined by Brent's
//!    method to `root_tol_s`. No sign change is a typed error (no root in the bracket).
//! 3. Verification: the `+` probe flies with +V_j, the `−` probe with −V_j (a balanced pair);
//!    each one's error to target is the great-circle distance from its achieved site.
//! 4. Optional Newton refinement (beyond the paper): per probe, at the same t_j, the chord
//!    iteration V ← V + Jᵀ(JJᵀ)⁻¹ (x_target − x(V)) on full propagations until the probe lands
//!    within `refine_tol_m`; the refined pair is no longer exactly balanced, and its speeds are
//!    reported beside the linear design.
//!
//! Table 2 reports the unit jettison direction in the carrier's RTN frame (V̂_j·r̂, V̂_j·θ̂,
//! V̂_j·ĥ), t_j and both errors.

use marsnet_dynamics::body::SECONDS_PER_DAY;
use marsnet_dynamics::loads::FlightLoads;
use marsnet_dynamics::roots::brent;
use marsnet_dynamics::sphere::{LatLon, distance_m};
use nalgebra::{Vector2, Vector3};
use rayon::prelude::*;
use serde::Serialize;

use crate::central::central;
use crate::delivery::{Carrier, Delivery};
use crate::downrange::DownrangeFrame;
use crate::error::TargetError;
use crate::scenario::{DesignConfig, PairConfig};
use crate::targeting::{Jacobian, landing_site, offset};

/// Carrier and Jacobian at one jettison time.
#[derive(Debug, Clone, Copy)]
pub struct Linearization {
    /// Jettison time, days before entry.
    pub jettison_days: f64,
    /// The Jacobian (holds the carrier).
    pub jacobian: Jacobian,
}

impl Linearization {
    /// Back-propagate to `jettison_days` before entry and evaluate J there.
    pub fn at(
        d: &Delivery<'_>,
        cfg: &DesignConfig,
        jettison_days: f64,
    ) -> Result<Self, TargetError> {
        let carrier = d.carrier(-jettison_days * SECONDS_PER_DAY)?;
        Ok(Self {
            jettison_days,
            jacobian: Jacobian::evaluate(d, &carrier, cfg.jacobian_step_m_s, cfg.differencing)?,
        })
    }

    /// Least-norm inertial V_j that moves the landing site to `target`, m/s.
    pub fn vj_to(&self, target: LatLon) -> Result<Vector3<f64>, TargetError> {
        self.jacobian
            .least_norm(&offset(self.jacobian.nominal, target))
    }

    /// The carrier.
    pub fn carrier(&self) -> &Carrier {
        &self.jacobian.carrier
    }
}

/// One point of a Fig. 6 curve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CurvePoint {
    /// Jettison time, days before entry.
    pub jettison_days: f64,
    /// Required |V_j|, m/s.
    pub vj_m_s: f64,
}

/// Newton refinement of one probe.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Refined {
    /// Refined jettison velocity in the carrier's RTN frame (r, θ, h), m/s.
    pub vj_rtn_m_s: [f64; 3],
    /// Its magnitude, m/s.
    pub vj_m_s: f64,
    /// Remaining error to target, m.
    pub error_m: f64,
    /// Propagations used.
    pub iterations: usize,
    /// Whether the tolerance was reached.
    pub converged: bool,
}

/// One probe of a pair.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ProbeDesign {
    /// `A` or `-A`.
    pub name: String,
    /// Target latitude, deg.
    pub target_lat_deg: f64,
    /// Target longitude, deg.
    pub target_lon_deg: f64,
    /// Achieved latitude with the linear design, deg.
    pub lat_deg: f64,
    /// Achieved longitude with the linear design, deg.
    pub lon_deg: f64,
    /// Error to target of the linear design, km.
    pub error_km: f64,
    /// Newton refinement, if run.
    pub refined: Option<Refined>,
    /// Entry loads of the linear design's flight.
    #[serde(flatten)]
    pub loads: FlightLoads,
}

/// One designed pair (a Table 2 row).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PairDesign {
    /// Pair name.
    pub name: String,
    /// Downrange target of the `+` probe, km.
    pub downrange_km: f64,
    /// Crossrange target of the `+` probe (positive left), km.
    pub crossrange_km: f64,
    /// Jettison time, days before entry.
    pub jettison_days: f64,
    /// Jettison speed of the linear design, m/s (the common speed, to the root tolerance).
    pub vj_m_s: f64,
    /// Unit jettison direction of the `+` probe in RTN (r, θ, h).
    pub vj_hat_rtn: [f64; 3],
    /// The `+` and `−` probes.
    pub probes: [ProbeDesign; 2],
    /// Fig. 6 curve.
    pub curve: Vec<CurvePoint>,
}

/// The designed network.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignResult {
    /// Central landing site, deg.
    pub central_lat_deg: f64,
    /// Central landing site, deg.
    pub central_lon_deg: f64,
    /// Impact time of the central trajectory, s.
    pub central_impact_s: f64,
    /// Entry loads of the central trajectory.
    pub central_loads: FlightLoads,
    /// Downrange azimuth, deg from north.
    pub downrange_azimuth_deg: f64,
    /// The common jettison speed, m/s.
    pub vj_m_s: f64,
    /// Pairs in scenario order.
    pub pairs: Vec<PairDesign>,
}

fn pair_targets(frame: &DownrangeFrame, p: &PairConfig) -> [LatLon; 2] {
    [
        frame.at_distances(p.downrange_km * 1000.0, p.crossrange_km * 1000.0),
        frame.at_distances(-p.downrange_km * 1000.0, -p.crossrange_km * 1000.0),
    ]
}

/// Chord-Newton refinement of one probe toward `target`, starting from inertial `vj`.
pub fn refine(
    d: &Delivery<'_>,
    lin: &Linearization,
    target: LatLon,
    vj: Vector3<f64>,
    tol_m: f64,
    max_iterations: usize,
    what: &str,
) -> Result<(Vector3<f64>, f64, usize, bool), TargetError> {
    let pinv = lin.jacobian.pseudo_inverse()?;
    let r = d.models().body.radius_m;
    let mut v = vj;
    let mut site = landing_site(d, lin.carrier(), &v, what)?;
    let mut err = distance_m(site, target, r);
    let mut n = 1;
    while err > tol_m && n <= max_iterations {
        let dx: Vector2<f64> = offset(site, target);
        v += pinv * dx;
        site = landing_site(d, lin.carrier(), &v, what)?;
        err = distance_m(site, target, r);
        n += 1;
    }
    Ok((v, err, n, err <= tol_m))
}

/// Design the network of `cfg.pairs`.
pub fn run(d: &Delivery<'_>, cfg: &DesignConfig) -> Result<DesignResult, TargetError> {
    let c = central(d, cfg.downrange)?;
    let frame = c.frame;
    let [lo, hi] = cfg.bracket_days;
    let n = cfg.curve_points;
    let grid: Vec<f64> = (0..n)
        .map(|k| lo + (hi - lo) * k as f64 / (n - 1) as f64)
        .collect();
    let lins: Vec<Linearization> = grid
        .par_iter()
        .map(|&t| Linearization::at(d, cfg, t))
        .collect::<Result<_, _>>()?;
    let r_m = d.models().body.radius_m;
    let v0 = cfg.jettison_speed_m_s;
    let pairs = cfg
        .pairs
        .par_iter()
        .map(|p| -> Result<PairDesign, TargetError> {
            let targets = pair_targets(&frame, p);
            let curve: Vec<CurvePoint> = lins
                .iter()
                .map(|l| {
                    Ok(CurvePoint {
                        jettison_days: l.jettison_days,
                        vj_m_s: l.vj_to(targets[0])?.norm(),
                    })
                })
                .collect::<Result<_, TargetError>>()?;
            let k = curve
                .windows(2)
                .position(|w| (w[0].vj_m_s - v0).signum() != (w[1].vj_m_s - v0).signum())
                .ok_or_else(|| TargetError::NoRoot {
                    pair: p.name.clone(),
                    speed_m_s: v0,
                    lo_days: lo,
                    hi_days: hi,
                    min_m_s: curve.iter().map(|c| c.vj_m_s).fold(f64::INFINITY, f64::min),
                    max_m_s: curve.iter().map(|c| c.vj_m_s).fold(0.0, f64::max),
                })?;
            let f = |t: f64| -> Result<f64, TargetError> {
                Ok(Linearization::at(d, cfg, t)?.vj_to(targets[0])?.norm() - v0)
            };
            let t_star = brent(
                f,
                curve[k].jettison_days,
                curve[k + 1].jettison_days,
                Some((curve[k].vj_m_s - v0, curve[k + 1].vj_m_s - v0)),
                cfg.root_tol_s / SECONDS_PER_DAY,
                100,
            )
            .map_err(|e| match e {
                marsnet_dynamics::roots::RootError::Function { source, .. } => source,
                other => TargetError::RootSolve {
                    pair: p.name.clone(),
                    source: Box::new(other),
                },
            })?;
            let lin = Linearization::at(d, cfg, t_star)?;
            let vj = lin.vj_to(targets[0])?;
            let probe =
                |s: f64, target: LatLon, name: String| -> Result<ProbeDesign, TargetError> {
                    let v = vj * s;
                    let (site, loads) = d.jettison_inertial(lin.carrier(), &v)?.landed(&name)?;
                    let refined = if cfg.refine {
                        let (vr, err, iters, ok) = refine(
                            d,
                            &lin,
                            target,
                            v,
                            cfg.refine_tol_m,
                            cfg.refine_max_iterations,
                            &name,
                        )?;
                        let rtn = lin.carrier().rtn.components(&vr);
                        Some(Refined {
                            vj_rtn_m_s: [rtn.x, rtn.y, rtn.z],
                            vj_m_s: vr.norm(),
                            error_m: err,
                            iterations: iters,
                            converged: ok,
                        })
                    } else {
                        None
                    };
                    Ok(ProbeDesign {
                        name,
                        target_lat_deg: target.lat_deg(),
                        target_lon_deg: target.lon_deg(),
                        lat_deg: site.lat_deg(),
                        lon_deg: site.lon_deg(),
                        error_km: distance_m(site, target, r_m) / 1000.0,
                        refined,
                        loads,
                    })
                };
            let (plus, minus) = rayon::join(
                || probe(1.0, targets[0], p.name.clone()),
                || probe(-1.0, targets[1], format!("-{}", p.name)),
            );
            let hat = lin.carrier().rtn.components(&(vj / vj.norm()));
            Ok(PairDesign {
                name: p.name.clone(),
                downrange_km: p.downrange_km,
                crossrange_km: p.crossrange_km,
                jettison_days: t_star,
                vj_m_s: vj.norm(),
                vj_hat_rtn: [hat.x, hat.y, hat.z],
                probes: [plus?, minus?],
                curve,
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(DesignResult {
        central_lat_deg: frame.center.lat_deg(),
        central_lon_deg: frame.center.lon_deg(),
        central_impact_s: c.impact_s,
        central_loads: c.loads,
        downrange_azimuth_deg: frame.azimuth_rad.to_degrees(),
        vj_m_s: v0,
        pairs,
    })
}
