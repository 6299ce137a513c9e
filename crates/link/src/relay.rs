//! Relay assets and the lander → asset link at one time.
//!
//! # Model (30-link.md "Assets", "Visibility", "Link budget")
//!
//! Geometry is evaluated in the IAU 2015 Mars body-fixed frame at t (s since entry), TDB
//! t_E + t with R(t) = [`icrf_to_body_fixed`]:
//!
//! * **Orbiter** ([`marsnet_linkbudget::assets::orbiter`]): mean elements with secular J2, a
//!   sun-synchronous frozen orbit built from periapsis/apoapsis altitudes, the ascending node's
//!   local solar time (true Sun at the entry epoch) and ω; its mean anomaly at the entry epoch
//!   is the phasing variable. Receive antenna: nadir (−r̂) helix.
//! * **Flyby** ([`marsnet_linkbudget::assets::flyby`]): the hyperbola of v∞ (the lander's own
//!   incoming asymptote by default: the spacecraft flew with it) and a B-plane target with its
//!   periapsis epoch. Receive antenna: boresight fixed in ICRF, pointed at the nominal lander
//!   at a reference time (stand-in for MarCO's Earth-pointed, fixed attitude during the relay).
//! * **Earth station** ([`marsnet_linkbudget::assets::station`]): WGS84 site, ERA rotation.
//!   The lander transmits at t; the signal is received at t + τ with τ the one-way light
//!   time from the Mars centre (the lander's offset changes τ by ≤ 11 ms, i.e. the station by
//!   ≤ 0.4 km, 3e-12 rad of direction). Receive antenna: the dish tracks Mars's centre. The
//!   link is blocked when Mars is below the station's elevation mask.
//!
//! Per time, with p the lander and q the asset (body-fixed):
//!
//! * range d = |q − p|; transmit cone/clock of q − p in the lander antenna frame
//!   ([`cone_clock_deg`]); WPA or helix gain by the active antenna;
//! * receive cone = ∠(receive boresight, p − q), axisymmetric receive patterns use it alone;
//! * occultation by the Mars spheroid (3396.19 × 3376.20 km) — for a lander below the reference
//!   spheroid the similar spheroid through the lander ([`spheroid_through_point`]), so the
//!   ground it stands on does not hide the sky;
//! * elevation of q above the lander's geodetic horizon ([`geodetic_up_oblate`]);
//! * the link equation ([`LinkParams::evaluate`]), margin to the asset's threshold.

use marsnet_dynamics::bplane::bplane;
use marsnet_dynamics::ephemeris::Body as Planet;
use marsnet_dynamics::ephemeris::{Ephemeris, EphemerisError};
use marsnet_dynamics::mars_orientation::{icrf_to_body_fixed, mean_pole_unit_icrf};
use marsnet_linkbudget::assets::flyby::{Flyby, FlybyConic, FlybyError};
use marsnet_linkbudget::assets::orbiter::{
    MARS_MEAN_RADIUS_M, MARS_SUN_SYNCHRONOUS_RATE_RAD_S, MarsEquatorFrame, MeanElements, Orbiter,
    OrbiterError, OrbiterGravity, mars_equation_of_time_deg, raan_for_local_time,
    sun_synchronous_inclination_rad,
};
use marsnet_linkbudget::assets::station::{EarthStation, StationError, solve_light_time};
use marsnet_linkbudget::budget::{LinkParams, LinkTerms};
use marsnet_linkbudget::earth::{self, EarthError};
use marsnet_linkbudget::pattern::GainPattern;
use marsnet_linkbudget::visibility::{
    MARS_EQUATORIAL_RADIUS_M, MARS_POLAR_RADIUS_M, cone_clock_deg, elevation_deg,
    geodetic_up_oblate, occulted_by_ellipsoid, spheroid_through_point,
};
use nalgebra::Vector3;
use serde::Serialize;

use crate::edl::Antenna;
use crate::scenario::{
    FlybyConfig, LinkScenario, OrbiterConfig, PatternLoadError, StationConfig, load_pattern,
};
use crate::track::{LanderState, LanderTrack};

/// Failure building or evaluating a relay asset.
#[derive(Debug, thiserror::Error)]
pub enum RelayError {
    /// Orbiter model.
    #[error("orbiter `{name}`")]
    Orbiter {
        /// Asset.
        name: String,
        /// Cause.
        #[source]
        source: OrbiterError,
    },
    /// Flyby model.
    #[error("flyby `{name}`")]
    Flyby {
        /// Asset.
        name: String,
        /// Cause.
        #[source]
        source: FlybyError,
    },
    /// Station geometry.
    #[error("station `{name}`")]
    Station {
        /// Asset.
        name: String,
        /// Cause.
        #[source]
        source: StationError,
    },
    /// Ephemeris.
    #[error("ephemeris")]
    Ephemeris(#[from] EphemerisError),
    /// Earth orientation.
    #[error("Earth orientation")]
    Earth(#[from] EarthError),
    /// Antenna pattern.
    #[error("antenna pattern")]
    Pattern(#[from] PatternLoadError),
    /// A UTC epoch of the scenario (`key` names it).
    #[error("{key}")]
    Epoch {
        /// Scenario key.
        key: &'static str,
        /// Cause.
        #[source]
        source: marsnet_dynamics::time::TimeError,
    },
    /// `orbiter_gravity` names no Mars constants set.
    #[error("orbiter_gravity: unknown Mars constants set `{0}`")]
    UnknownMarsSet(String),
    /// The asset named for the phasing map is not an orbiter.
    #[error("phasing.orbiter `{0}` is not an orbiter")]
    NotAnOrbiter(String),
    /// Lander track.
    #[error("lander track")]
    Track(#[from] crate::edl::EdlError),
}

/// Kind of asset.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum AssetKind {
    /// Mars orbiter.
    Orbiter,
    /// Flyby spacecraft.
    Flyby,
    /// Earth radio telescope.
    Station,
}

/// Where an asset is.
// A handful of assets per run: the size difference of the variants does not matter.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
pub enum AssetGeometry {
    /// An orbiter.
    Orbiter(Orbiter),
    /// A flyby with its fixed (ICRF) receive boresight.
    Flyby {
        /// The hyperbola.
        conic: FlybyConic,
        /// The input that made it.
        flyby: Flyby,
        /// Receive boresight, ICRF unit vector.
        boresight_icrf: Vector3<f64>,
    },
    /// An Earth station.
    Station {
        /// Site.
        station: EarthStation,
        /// Mars elevation mask at the station, deg.
        mask_deg: f64,
    },
}

/// A relay asset: geometry, receive antenna and link parameters.
#[derive(Debug, Clone)]
pub struct RelayAsset {
    /// Name.
    pub name: String,
    /// Kind.
    pub kind: AssetKind,
    /// Link parameters of the lander → asset link.
    pub params: LinkParams,
    /// Receive pattern.
    pub rx_pattern: GainPattern,
    /// Geometry.
    pub geometry: AssetGeometry,
}

/// The asset side at one time (independent of the lander, module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AssetPoint {
    /// Time since entry, s.
    pub t_s: f64,
    /// Asset position relative to the Mars centre, body-fixed, m (stations: at reception).
    pub r_fixed_m: Vector3<f64>,
    /// Receive boresight, body-fixed unit vector.
    pub rx_boresight: Vector3<f64>,
    /// Mars elevation at the station, deg (NaN for Mars assets).
    pub station_elevation_deg: f64,
    /// Mars below the station's mask.
    pub below_mask: bool,
}

/// The lander's two transmit antennas.
#[derive(Debug, Clone)]
pub struct Transmitter {
    /// Backshell wrap-around patch antenna.
    pub wpa: GainPattern,
    /// Lander deck helix.
    pub helix: GainPattern,
}

impl Transmitter {
    /// The patterns of the scenario.
    ///
    /// # Errors
    /// [`RelayError::Pattern`].
    pub fn from_scenario(sc: &LinkScenario) -> Result<Self, RelayError> {
        Ok(Self {
            wpa: load_pattern(&sc.transmitter.wpa_pattern)?,
            helix: load_pattern(&sc.transmitter.helix_pattern)?,
        })
    }

    /// The active pattern.
    pub fn pattern(&self, antenna: Antenna) -> &GainPattern {
        match antenna {
            Antenna::BackshellWpa => &self.wpa,
            Antenna::LanderHelix => &self.helix,
        }
    }
}

/// The link from the lander to one asset at one time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkSample {
    /// Time since entry, s.
    pub t_s: f64,
    /// Active lander antenna.
    pub antenna: Antenna,
    /// Transmit cone angle (from the lander boresight), deg.
    pub tx_cone_deg: f64,
    /// Transmit clock angle, deg.
    pub tx_clock_deg: f64,
    /// Receive cone angle (from the asset's boresight), deg.
    pub rx_cone_deg: f64,
    /// Elevation of the asset above the lander's horizon, deg.
    pub elevation_deg: f64,
    /// Mars elevation at the station, deg (NaN for Mars assets).
    pub station_elevation_deg: f64,
    /// No line of sight: Mars in the way, or Mars below the station's mask.
    pub occulted: bool,
    /// The link equation terms (computed also when occulted: the free-space value).
    pub terms: LinkTerms,
}

impl LinkSample {
    /// Received power, dBm; `None` without line of sight.
    pub fn rx_dbm(&self) -> Option<f64> {
        (!self.occulted).then_some(self.terms.rx_dbm)
    }

    /// Margin, dB; `None` without line of sight.
    pub fn margin_db(&self) -> Option<f64> {
        (!self.occulted).then_some(self.terms.margin_db)
    }

    /// Range, m.
    pub fn range_m(&self) -> f64 {
        self.terms.range_m
    }
}

/// Evaluation context: the ephemeris and the entry epoch.
#[derive(Clone, Copy)]
pub struct Epoch<'a> {
    /// Planetary ephemeris.
    pub eph: &'a dyn Ephemeris,
    /// Entry epoch, TDB seconds past J2000.
    pub entry_tdb_s: f64,
}

/// A sun-synchronous frozen orbiter of the scenario, its mean anomaly at entry set.
///
/// # Errors
/// [`RelayError::Orbiter`], [`RelayError::Ephemeris`].
pub fn build_orbiter(
    cfg: &OrbiterConfig,
    gravity: OrbiterGravity,
    ep: Epoch<'_>,
) -> Result<Orbiter, RelayError> {
    let err = |source| RelayError::Orbiter {
        name: cfg.name.clone(),
        source,
    };
    let t = ep.entry_tdb_s;
    let sun = -ep.eph.position_icrf(Planet::Mars, t)?;
    let frame = MarsEquatorFrame::of_date(t);
    let r_p = MARS_MEAN_RADIUS_M + cfg.periapsis_altitude_km * 1e3;
    let r_a = MARS_MEAN_RADIUS_M + cfg.apoapsis_altitude_km * 1e3;
    let a = 0.5 * (r_p + r_a);
    let e = (r_a - r_p) / (r_a + r_p);
    let i = sun_synchronous_inclination_rad(a, e, &gravity, MARS_SUN_SYNCHRONOUS_RATE_RAD_S)
        .map_err(err)?;
    // LTST = LMST + EOT/15 (the node's true solar time for the true Sun direction).
    let ltan_true_h = if cfg.ltan_is_mean_solar_time {
        cfg.ltan_h + mars_equation_of_time_deg(t) / 15.0
    } else {
        cfg.ltan_h
    };
    let raan = raan_for_local_time(ltan_true_h, &sun, &frame).map_err(err)?;
    Ok(Orbiter::new(
        MeanElements {
            a_m: a,
            e,
            i_rad: i,
            raan_rad: raan,
            argp_rad: cfg.argp_deg.to_radians(),
            mean_anomaly_rad: cfg.mean_anomaly_at_entry_deg.to_radians(),
            epoch_tdb_s: t,
        },
        gravity,
        frame,
    )
    .map_err(err)?
    .with_frozen_argp())
}

/// The lander's approach hyperbola in the flyby B-plane convention (T̂ ⟂ Mars mean pole):
/// the two-body conic through its entry state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LanderApproach {
    /// Incoming v∞, ICRF, m/s.
    pub vinf_icrf_m_s: Vector3<f64>,
    /// B·R, m.
    pub b_r_m: f64,
    /// B·T, m.
    pub b_t_m: f64,
    /// Periapsis epoch of the conic, TDB seconds past J2000.
    pub periapsis_tdb_s: f64,
}

/// The lander's approach conic from its entry state (EDL inertial = body-fixed at entry,
/// rotated to ICRF; [`marsnet_dynamics::bplane::bplane`] with the Mars mean pole of the
/// periapsis epoch's day, as [`Flyby`] uses).
///
/// # Errors
/// [`RelayError::Flyby`] when the entry state is not hyperbolic.
pub fn lander_approach(
    track: &LanderTrack,
    entry_tdb_s: f64,
) -> Result<LanderApproach, RelayError> {
    let body = &track.edl.config.body;
    let x = track.edl.config.entry.inertial_state(body);
    let m = icrf_to_body_fixed(entry_tdb_s).transpose();
    let r = m * x.fixed_rows::<3>(0);
    let v = m * x.fixed_rows::<3>(3);
    let xi = nalgebra::Vector6::new(r.x, r.y, r.z, v.x, v.y, v.z);
    let not_hyperbolic = |value: f64| RelayError::Flyby {
        name: "lander approach".into(),
        source: FlybyError::Invalid {
            name: "entry state",
            value,
            reason: "must be on a Mars hyperbola (positive energy)",
        },
    };
    // The pole of the periapsis epoch: iterate once (the pole moves 1e-9 rad per hour).
    let pole = mean_pole_unit_icrf(entry_tdb_s);
    let bp = bplane(body.mu_m3_s2, &xi, &pole).map_err(|_| not_hyperbolic(v.norm()))?;
    let t_p = entry_tdb_s + bp.ltof_s;
    let bp = bplane(body.mu_m3_s2, &xi, &mean_pole_unit_icrf(t_p))
        .map_err(|_| not_hyperbolic(v.norm()))?;
    Ok(LanderApproach {
        vinf_icrf_m_s: bp.s_hat * bp.vinf_m_s,
        b_r_m: bp.b_dot_r_m,
        b_t_m: bp.b_dot_t_m,
        periapsis_tdb_s: entry_tdb_s + bp.ltof_s,
    })
}

/// The orbiters' gravity: the μ, J2 and J2 radius of the scenario's `orbiter_gravity` set.
///
/// # Errors
/// [`RelayError::UnknownMarsSet`].
pub fn orbiter_gravity(sc: &LinkScenario) -> Result<OrbiterGravity, RelayError> {
    marsnet_dynamics::mars::set(&sc.orbiter_gravity)
        .map(OrbiterGravity::of)
        .ok_or_else(|| RelayError::UnknownMarsSet(sc.orbiter_gravity.clone()))
}

impl RelayAsset {
    /// An orbiter asset.
    ///
    /// # Errors
    /// As [`build_orbiter`]; the pattern.
    pub fn orbiter(
        sc: &LinkScenario,
        cfg: &OrbiterConfig,
        ep: Epoch<'_>,
    ) -> Result<Self, RelayError> {
        Ok(Self {
            name: cfg.name.clone(),
            kind: AssetKind::Orbiter,
            params: sc.link_params(&cfg.receiver),
            rx_pattern: load_pattern(&cfg.receiver.pattern)?,
            geometry: AssetGeometry::Orbiter(build_orbiter(cfg, orbiter_gravity(sc)?, ep)?),
        })
    }

    /// A flyby asset on the hyperbola of `vinf_icrf_m_s`, its boresight at the nominal lander
    /// `nominal` at `cfg.boresight_reference_s`.
    ///
    /// # Errors
    /// [`RelayError::Flyby`]; the pattern; the track.
    pub fn flyby(
        sc: &LinkScenario,
        cfg: &FlybyConfig,
        ep: Epoch<'_>,
        vinf_icrf_m_s: &Vector3<f64>,
        nominal: &LanderTrack,
    ) -> Result<Self, RelayError> {
        let flyby = Flyby {
            vinf_icrf_m_s: *vinf_icrf_m_s,
            b_r_m: cfg.b_r_km * 1e3,
            b_t_m: cfg.b_t_km * 1e3,
            periapsis_tdb_s: ep.entry_tdb_s + cfg.periapsis_after_entry_s,
            mu_m3_s2: nominal.edl.config.body.mu_m3_s2,
        };
        let geometry = flyby_geometry(&cfg.name, flyby, ep, nominal, cfg.boresight_reference_s)?;
        Ok(Self {
            name: cfg.name.clone(),
            kind: AssetKind::Flyby,
            params: sc.link_params(&cfg.receiver),
            rx_pattern: load_pattern(&cfg.receiver.pattern)?,
            geometry,
        })
    }

    /// An Earth station asset.
    ///
    /// # Errors
    /// The pattern.
    pub fn station(sc: &LinkScenario, cfg: &StationConfig) -> Result<Self, RelayError> {
        Ok(Self {
            name: cfg.name.clone(),
            kind: AssetKind::Station,
            params: sc.link_params(&cfg.receiver),
            rx_pattern: load_pattern(&cfg.receiver.pattern)?,
            geometry: AssetGeometry::Station {
                station: EarthStation::new(&cfg.name, cfg.lat_deg, cfg.lon_deg, cfg.height_m),
                mask_deg: cfg.elevation_mask_deg,
            },
        })
    }

    /// The asset side at `t_s` (module docs).
    ///
    /// # Errors
    /// Ephemeris or Earth-orientation failures (stations); never for Mars assets.
    pub fn point_at(&self, ep: Epoch<'_>, t_s: f64) -> Result<AssetPoint, RelayError> {
        let tdb = ep.entry_tdb_s + t_s;
        let rot = icrf_to_body_fixed(tdb);
        match &self.geometry {
            AssetGeometry::Orbiter(o) => {
                let x = o.state_icrf(tdb);
                let r = rot * x.fixed_rows::<3>(0);
                Ok(AssetPoint {
                    t_s,
                    r_fixed_m: r,
                    rx_boresight: -r.normalize(),
                    station_elevation_deg: f64::NAN,
                    below_mask: false,
                })
            }
            AssetGeometry::Flyby {
                conic,
                boresight_icrf,
                ..
            } => {
                let x = conic.state_icrf(tdb);
                Ok(AssetPoint {
                    t_s,
                    r_fixed_m: rot * x.fixed_rows::<3>(0),
                    rx_boresight: rot * boresight_icrf,
                    station_elevation_deg: f64::NAN,
                    below_mask: false,
                })
            }
            AssetGeometry::Station { station, mask_deg } => {
                let err = |source| RelayError::Station {
                    name: self.name.clone(),
                    source,
                };
                let mars = ep.eph.position_icrf(Planet::Mars, tdb)?;
                // Reception time t_rx = t + τ: fixed-point on τ (converges in a few steps,
                // the station moves ~30 km/s × ms per iteration change).
                let mut tau = 0.0;
                let mut st = mars;
                for _ in 0..8 {
                    let t_rx = tdb + tau;
                    st = station.position_helio_icrf_m(ep.eph, t_rx).map_err(err)?;
                    let next = (st - mars).norm() / marsnet_linkbudget::budget::SPEED_OF_LIGHT_M_S;
                    let done = (next - tau).abs() < 1e-7;
                    tau = next;
                    if done {
                        break;
                    }
                }
                let t_rx = tdb + tau;
                let earth_c = ep.eph.position_icrf(Planet::Earth, t_rx)?;
                // Mars's centre as the station sees it (the dish's pointing): light time from
                // the station at t_rx (the `mars_look` convention).
                let (_, mars_seen) =
                    solve_light_time(ep.eph, Planet::Mars, &st, t_rx).map_err(err)?;
                let (_, el) =
                    earth::topocentric_az_el(&station.geodetic(), &(mars_seen - earth_c), t_rx)?;
                let el_deg = el.to_degrees();
                let rel = rot * (st - mars);
                Ok(AssetPoint {
                    t_s,
                    r_fixed_m: rel,
                    rx_boresight: (rot * (mars_seen - st)).normalize(),
                    station_elevation_deg: el_deg,
                    below_mask: el_deg < *mask_deg,
                })
            }
        }
    }

    /// The asset side on a time grid.
    ///
    /// # Errors
    /// As [`Self::point_at`].
    pub fn points(&self, ep: Epoch<'_>, times_s: &[f64]) -> Result<Vec<AssetPoint>, RelayError> {
        times_s.iter().map(|&t| self.point_at(ep, t)).collect()
    }
}

/// The flyby geometry of `flyby` with the receive boresight at the nominal lander at `t_ref_s`.
///
/// # Errors
/// [`RelayError::Flyby`], [`RelayError::Track`].
pub fn flyby_geometry(
    name: &str,
    flyby: Flyby,
    ep: Epoch<'_>,
    nominal: &LanderTrack,
    t_ref_s: f64,
) -> Result<AssetGeometry, RelayError> {
    let conic = flyby.conic().map_err(|source| RelayError::Flyby {
        name: name.to_string(),
        source,
    })?;
    let tdb = ep.entry_tdb_s + t_ref_s;
    let rot = icrf_to_body_fixed(tdb);
    let lander_icrf = rot.transpose() * nominal.state_at(t_ref_s)?.r_fixed_m;
    let sc = conic.state_icrf(tdb);
    let b = (lander_icrf - sc.fixed_rows::<3>(0)).normalize();
    Ok(AssetGeometry::Flyby {
        conic,
        flyby,
        boresight_icrf: b,
    })
}

/// Spheroid semi-axes for occultation tests from `p` (module docs).
pub fn occulting_spheroid(p: &Vector3<f64>) -> (f64, f64) {
    let (a, c) = (MARS_EQUATORIAL_RADIUS_M, MARS_POLAR_RADIUS_M);
    let (a2, c2) = spheroid_through_point(p, a, c);
    if a2 < a { (a2, c2) } else { (a, c) }
}

/// The link from the lander state `lander` to the asset side `point` (module docs).
pub fn evaluate(
    asset: &RelayAsset,
    tx: &Transmitter,
    lander: &LanderState,
    point: &AssetPoint,
) -> LinkSample {
    let p = lander.r_fixed_m;
    let q = point.r_fixed_m;
    let los = q - p;
    let range = los.norm();
    let (cone, clock) = cone_clock_deg(&lander.boresight, &lander.clock_ref, &los);
    let g_tx = tx.pattern(lander.antenna).gain_dbic(cone, clock);
    let back = -los;
    let rx_cone = point
        .rx_boresight
        .cross(&back)
        .norm()
        .atan2(point.rx_boresight.dot(&back))
        .to_degrees();
    let g_rx = asset.rx_pattern.gain_dbic(rx_cone, 0.0);
    let (a, c) = occulting_spheroid(&p);
    let blocked = occulted_by_ellipsoid(&p, &q, a, c) || point.below_mask;
    let up = geodetic_up_oblate(&p, MARS_EQUATORIAL_RADIUS_M, MARS_POLAR_RADIUS_M);
    LinkSample {
        t_s: lander.t_s,
        antenna: lander.antenna,
        tx_cone_deg: cone,
        tx_clock_deg: clock,
        rx_cone_deg: rx_cone,
        elevation_deg: elevation_deg(&p, &up, &q),
        station_elevation_deg: point.station_elevation_deg,
        occulted: blocked,
        terms: asset.params.evaluate(range, g_tx, g_rx, lander.t_s),
    }
}

/// All relay assets of the scenario, in report order (orbiters, flybys, stations).
///
/// # Errors
/// As the constructors.
pub fn build_assets(
    sc: &LinkScenario,
    ep: Epoch<'_>,
    nominal: &LanderTrack,
    flyby_vinf_icrf_m_s: &Vector3<f64>,
) -> Result<Vec<RelayAsset>, RelayError> {
    let mut out = Vec::new();
    for o in &sc.orbiters {
        out.push(RelayAsset::orbiter(sc, o, ep)?);
    }
    for f in &sc.flybys {
        out.push(RelayAsset::flyby(sc, f, ep, flyby_vinf_icrf_m_s, nominal)?);
    }
    for s in &sc.stations {
        out.push(RelayAsset::station(sc, s)?);
    }
    Ok(out)
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::edl::{EdlConfig, fly_edl, nominal_atmosphere};
    use marsnet_linkbudget::pattern::GainPattern;

    fn flat(g: f64) -> GainPattern {
        GainPattern::axisymmetric(vec![0.0, 180.0], vec![g, g]).unwrap()
    }

    fn asset() -> RelayAsset {
        RelayAsset {
            name: "test".into(),
            kind: AssetKind::Orbiter,
            params: LinkParams {
                plasma: None,
                ..LinkParams::default()
            },
            rx_pattern: flat(5.0),
            geometry: AssetGeometry::Station {
                station: EarthStation::green_bank(),
                mask_deg: 0.0,
            },
        }
    }

    /// Hand-computed link: lander on the equator (helix up, +7 dBic everywhere in this test's
    /// flat pattern), asset 1000 km straight up, nadir boresight (+5 dBic). Truth, by hand:
    /// P_rx = 40 + 7 − 1.5 + 5 − 1.0 − 144.523657 (FSL at 401.6 MHz, 1000 km) − 0.5 − 1.0
    /// = −96.523657 dBm; margin 28.476343 dB; elevation 90°, tx and rx cone 0°.
    /// The same asset on the far side of Mars is occulted, elevation −90°.
    /// Flat patterns: WPA 3, helix 7 (dB) in every direction.
    fn flat_transmitter() -> Transmitter {
        Transmitter {
            wpa: flat(3.0),
            helix: flat(7.0),
        }
    }

    /// The lander at t = 500 s on the +x axis at radius `r`, helix pointing up (+x).
    fn helix_lander_on_x(r: f64) -> LanderState {
        LanderState {
            t_s: 500.0,
            r_fixed_m: Vector3::new(r, 0.0, 0.0),
            antenna: Antenna::LanderHelix,
            boresight: Vector3::x(),
            clock_ref: Vector3::z(),
        }
    }

    #[test]
    fn hand_computed_overhead_and_occulted() {
        let tx = flat_transmitter();
        let a = asset();
        let r = MARS_EQUATORIAL_RADIUS_M;
        let lander = helix_lander_on_x(r);
        let up = AssetPoint {
            t_s: 500.0,
            r_fixed_m: Vector3::new(r + 1.0e6, 0.0, 0.0),
            rx_boresight: -Vector3::x(),
            station_elevation_deg: f64::NAN,
            below_mask: false,
        };
        let s = evaluate(&a, &tx, &lander, &up);
        println!(
            "overhead: rx expected -96.523657 got {:.6}, margin expected 28.476343 got {:.6}",
            s.terms.rx_dbm, s.terms.margin_db
        );
        assert!((s.terms.rx_dbm + 96.523657).abs() < 1e-5);
        assert!((s.terms.margin_db - 28.476343).abs() < 1e-5);
        assert!(!s.occulted);
        assert!((s.elevation_deg - 90.0).abs() < 1e-9);
        assert!(s.tx_cone_deg.abs() < 1e-9 && s.rx_cone_deg.abs() < 1e-9);
        let far = AssetPoint {
            r_fixed_m: Vector3::new(-(r + 1.0e6), 0.0, 0.0),
            ..up
        };
        let s2 = evaluate(&a, &tx, &lander, &far);
        assert!(s2.occulted && s2.rx_dbm().is_none());
        assert!((s2.elevation_deg + 90.0).abs() < 1e-9);
        // Mars below the station's mask blocks the link too.
        let masked = AssetPoint {
            below_mask: true,
            ..up
        };
        assert!(evaluate(&a, &tx, &lander, &masked).occulted);
    }

    /// A lander standing 2.6 km below the reference spheroid still sees its zenith (the
    /// occulting spheroid passes through it) but not an asset below its horizon.
    #[test]
    fn lander_below_reference_surface_sees_the_sky() {
        let tx = flat_transmitter();
        let r = MARS_EQUATORIAL_RADIUS_M - 2600.0;
        let lander = helix_lander_on_x(r);
        let mk = |p: Vector3<f64>| AssetPoint {
            t_s: 500.0,
            r_fixed_m: p,
            rx_boresight: -p.normalize(),
            station_elevation_deg: f64::NAN,
            below_mask: false,
        };
        let a = asset();
        assert!(!evaluate(&a, &tx, &lander, &mk(Vector3::new(r + 5e5, 0.0, 0.0))).occulted);
        // 5° below the horizon, 3000 km away: occulted.
        let d = Vector3::new(-(5f64.to_radians().sin()), 5f64.to_radians().cos(), 0.0) * 3.0e6;
        let s = evaluate(&a, &tx, &lander, &mk(lander.r_fixed_m + d));
        assert!(s.occulted, "elevation {}", s.elevation_deg);
    }

    /// The flyby built from the lander's own approach conic (v∞, B·R, B·T, periapsis epoch)
    /// passes through the lander's entry state (truth: the same two-body conic).
    #[test]
    fn flyby_of_lander_approach_reproduces_entry_state() {
        let table = nominal_atmosphere().unwrap();
        let track = LanderTrack::new(fly_edl(&EdlConfig::insight(), &table).unwrap());
        let entry_tdb = 596_533_000.0;
        let ap = lander_approach(&track, entry_tdb).unwrap();
        let f = Flyby {
            vinf_icrf_m_s: ap.vinf_icrf_m_s,
            b_r_m: ap.b_r_m,
            b_t_m: ap.b_t_m,
            periapsis_tdb_s: ap.periapsis_tdb_s,
            mu_m3_s2: track.edl.config.body.mu_m3_s2,
        };
        let x = f.state_icrf(entry_tdb).unwrap();
        let body = &track.edl.config.body;
        let xi = track.edl.config.entry.inertial_state(body);
        let m = icrf_to_body_fixed(entry_tdb).transpose();
        let dr = (x.fixed_rows::<3>(0) - m * xi.fixed_rows::<3>(0)).norm();
        let dv = (x.fixed_rows::<3>(3) - m * xi.fixed_rows::<3>(3)).norm();
        println!("flyby vs lander entry state: |dr| {dr:.3e} m, |dv| {dv:.3e} m/s (expected 0)");
        assert!(dr < 1.0 && dv < 1e-3);
    }
}
