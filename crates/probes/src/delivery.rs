//! From the central entry state to landing sites: back-propagate the carrier, jettison a probe,
//! fly it to the surface.
//!
//! Albert & Schaub Section III: the entry state (t = 0) is propagated backward to the jettison
//! time t_j < 0; the probe's inertial velocity becomes v_carrier + V_j (impulsive jettison,
//! V_j given in the carrier's RTN frame of Eqs. 1–3); the probe is propagated forward to surface
//! impact. The landing site is the planet-fixed geocentric latitude and east longitude at the
//! impact time (the planet has turned by ω·t_impact since t = 0, when the inertial and fixed
//! frames coincide).
//!
//! Every flight to the surface also measures its entry loads ([`marsnet_dynamics::loads`]:
//! peak deceleration, dynamic pressure, Sutton–Graves heat rate with the probe's nose radius,
//! heat load) on the integrator's dense output, without changing the trajectory — except the
//! flights of a [`Delivery::without_loads`] (finite-difference Jacobians, Newton iterations:
//! flights whose only product is a landing site), which skip that cost.

use marsnet_atmosphere::Vacuum;
use marsnet_dynamics::frames::{CartesianState, inertial_to_fixed};
use marsnet_dynamics::loads::{FlightLoads, LoadsMeter, fly_to_surface_metered};
use marsnet_dynamics::sphere::LatLon;
use marsnet_dynamics::trajectory::{Landing, Tolerances, fly_to_surface_with, propagate_to};
use marsnet_dynamics::{CartesianEom, PlanetRelative, Rtn, Vehicle};
use nalgebra::Vector3;

use crate::error::TargetError;
use crate::scenario::Models;

/// Where a probe came down.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Outcome {
    /// Surface impact.
    Landed {
        /// Impact time, s after entry of the central trajectory.
        t_s: f64,
        /// Landing site.
        site: LatLon,
        /// Azimuth of the planet-relative ground track at impact, rad from north, clockwise.
        ground_track_rad: f64,
        /// Atmospheric skips (periapsis passages) before impact.
        skips: u32,
        /// Entry loads of the flight ([`FlightLoads::UNAVAILABLE`] for a delivery
        /// [`Delivery::without_loads`]).
        loads: FlightLoads,
    },
    /// Missed the planet (periapsis above the surface).
    Missed {
        /// Periapsis altitude, m.
        periapsis_altitude_m: f64,
    },
}

impl Outcome {
    /// The landing site, or the error saying `what` missed.
    pub fn site(&self, what: impl Into<String>) -> Result<LatLon, TargetError> {
        self.landed(what).map(|(site, _)| site)
    }

    /// The landing site and the flight's entry loads, or the error saying `what` missed.
    pub fn landed(&self, what: impl Into<String>) -> Result<(LatLon, FlightLoads), TargetError> {
        match *self {
            Outcome::Landed { site, loads, .. } => Ok((site, loads)),
            Outcome::Missed {
                periapsis_altitude_m,
            } => Err(TargetError::Missed {
                what: what.into(),
                periapsis_altitude_km: periapsis_altitude_m / 1000.0,
            }),
        }
    }
}

/// `state` after an impulsive velocity change `dv_m_s` (inertial).
fn with_velocity_change(state: &CartesianState, dv_m_s: &Vector3<f64>) -> CartesianState {
    let mut x = *state;
    x[3] += dv_m_s.x;
    x[4] += dv_m_s.y;
    x[5] += dv_m_s.z;
    x
}

/// The carrier at a jettison time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Carrier {
    /// Time, s (negative: before entry).
    pub t_s: f64,
    /// Inertial state.
    pub state: CartesianState,
    /// Its RTN frame.
    pub rtn: Rtn,
}

/// The delivery problem of one scenario.
#[derive(Debug, Clone, Copy)]
pub struct Delivery<'m> {
    models: &'m Models,
    entry: PlanetRelative,
    probe: Vehicle,
    tolerances: Tolerances,
    /// Measure the entry loads of each flight.
    measure_loads: bool,
}

impl<'m> Delivery<'m> {
    /// Wrap the scenario's models (central entry state from the scenario).
    pub fn new(models: &'m Models) -> Self {
        Self {
            models,
            entry: models.entry,
            probe: models.probe,
            tolerances: models.tolerances,
            measure_loads: true,
        }
    }

    /// The same problem flown without measuring entry loads (for flights whose only product
    /// is the landing site).
    pub fn without_loads(&self) -> Self {
        Self {
            measure_loads: false,
            ..*self
        }
    }

    /// The same problem with another central entry state (e.g. a due-North carrier).
    pub fn with_entry(&self, entry: PlanetRelative) -> Self {
        Self { entry, ..*self }
    }

    /// The same problem with other probe aerodynamics (e.g. a dispersed β).
    pub fn with_probe(&self, probe: Vehicle) -> Self {
        Self { probe, ..*self }
    }

    /// The same problem propagated with other integrator tolerances.
    pub fn with_tolerances(&self, tolerances: Tolerances) -> Self {
        Self {
            tolerances,
            ..*self
        }
    }

    /// The central entry state.
    pub fn entry(&self) -> PlanetRelative {
        self.entry
    }

    /// The models.
    pub fn models(&self) -> &'m Models {
        self.models
    }

    /// Inertial state at entry (t = 0).
    pub fn entry_state(&self) -> CartesianState {
        self.entry.to_inertial(&self.models.body, 0.0)
    }

    fn probe_eom(&self) -> CartesianEom<'m> {
        CartesianEom {
            body: self.models.body,
            vehicle: self.probe,
            atmosphere: self.models.atmosphere.as_ref(),
        }
    }

    /// The carrier's equations of motion (the `carrier.backprop` choice).
    fn carrier_eom(&self) -> CartesianEom<'m> {
        let m = self.models;
        match m.backprop {
            Some(vehicle) => CartesianEom {
                body: m.body,
                vehicle,
                atmosphere: m.atmosphere.as_ref(),
            },
            None => CartesianEom {
                body: m.body,
                vehicle: m.probe,
                atmosphere: &Vacuum,
            },
        }
    }

    /// Back-propagate the entry state `x_entry` (at t = 0) to `t_s` and form the RTN frame.
    pub fn carrier_from(&self, x_entry: CartesianState, t_s: f64) -> Result<Carrier, TargetError> {
        let state = propagate_to(&self.carrier_eom(), 0.0, x_entry, t_s, &self.tolerances)
            .map_err(|source| TargetError::Propagation {
                what: format!("back-propagating the carrier to t = {:.0} s", t_s),
                source: Box::new(source),
            })?;
        let rtn = Rtn::from_inertial(&state).ok_or(TargetError::DegenerateRtn { t_s })?;
        Ok(Carrier { t_s, state, rtn })
    }

    /// The carrier after an impulsive velocity change `dv_m_s` at `from.t_s` (e.g. the recoil of
    /// a jettison), coasted forward to `t_s`.
    pub fn coast_carrier(
        &self,
        from: &Carrier,
        dv_m_s: &Vector3<f64>,
        t_s: f64,
    ) -> Result<Carrier, TargetError> {
        let x = with_velocity_change(&from.state, dv_m_s);
        let state = propagate_to(&self.carrier_eom(), from.t_s, x, t_s, &self.tolerances).map_err(
            |source| TargetError::Propagation {
                what: format!("coasting the carrier to t = {:.0} s", t_s),
                source: Box::new(source),
            },
        )?;
        let rtn = Rtn::from_inertial(&state).ok_or(TargetError::DegenerateRtn { t_s })?;
        Ok(Carrier { t_s, state, rtn })
    }

    /// The nominal carrier at `t_s`.
    pub fn carrier(&self, t_s: f64) -> Result<Carrier, TargetError> {
        self.carrier_from(self.entry_state(), t_s)
    }

    /// Fly a probe from `(t_s, state)` to the surface, measuring its entry loads.
    pub fn fly(&self, t_s: f64, state: CartesianState) -> Result<Outcome, TargetError> {
        let m = self.models;
        let what = || format!("flying a probe from t = {:.0} s to the surface", t_s);
        let eom = self.probe_eom();
        let t_limit = t_s + m.max_flight_s;
        let mut meter = self.measure_loads.then(|| LoadsMeter::new(m.probe_heating));
        let landing = match &mut meter {
            Some(meter) => {
                fly_to_surface_metered(&eom, t_s, state, t_limit, &self.tolerances, meter)
            }
            None => fly_to_surface_with(&eom, t_s, state, t_limit, &self.tolerances, |_| {}),
        }
        .map_err(|source| TargetError::Propagation {
            what: what(),
            source: Box::new(source),
        })?;
        Ok(match landing {
            Landing::Impact { t_s, state, skips } => {
                let loads = match meter {
                    Some(meter) => meter.finish().map_err(|source| TargetError::Loads {
                        what: what(),
                        source: Box::new(source),
                    })?,
                    None => FlightLoads::UNAVAILABLE,
                };
                let (r_f, v_f) = inertial_to_fixed(&m.body, t_s, &state);
                let p = PlanetRelative::from_fixed(&m.body, &r_f, &v_f);
                Outcome::Landed {
                    t_s,
                    site: LatLon {
                        lat_rad: p.lat_rad,
                        lon_rad: p.lon_rad,
                    },
                    ground_track_rad: p.heading_rad,
                    skips,
                    loads,
                }
            }
            Landing::Miss {
                periapsis_altitude_m,
                ..
            } => Outcome::Missed {
                periapsis_altitude_m,
            },
        })
    }

    /// Jettison a probe from `carrier` with inertial jettison velocity `vj_m_s` and fly it.
    pub fn jettison_inertial(
        &self,
        carrier: &Carrier,
        vj_m_s: &Vector3<f64>,
    ) -> Result<Outcome, TargetError> {
        let x = with_velocity_change(&carrier.state, vj_m_s);
        self.fly(carrier.t_s, x)
    }

    /// The trajectory of a probe jettisoned from `carrier` with inertial `vj_m_s`, as
    /// planet-fixed positions in km at the end of every accepted integration step (for the 3-D
    /// scene); starts at the jettison point.
    pub fn trajectory_fixed_km(
        &self,
        carrier: &Carrier,
        vj_m_s: &Vector3<f64>,
    ) -> Result<Vec<[f64; 3]>, TargetError> {
        let m = self.models;
        let x = with_velocity_change(&carrier.state, vj_m_s);
        let fixed_km = |t: f64, y: &CartesianState| {
            let (r, _) = inertial_to_fixed(&m.body, t, y);
            [r.x / 1000.0, r.y / 1000.0, r.z / 1000.0]
        };
        let mut pts = vec![fixed_km(carrier.t_s, &x)];
        fly_to_surface_with(
            &self.probe_eom(),
            carrier.t_s,
            x,
            carrier.t_s + m.max_flight_s,
            &self.tolerances,
            |seg| pts.push(fixed_km(seg.t_end(), &seg.y_end())),
        )
        .map_err(|source| TargetError::Propagation {
            what: "sampling a probe trajectory".into(),
            source: Box::new(source),
        })?;
        Ok(pts)
    }

    /// Jettison with RTN components (v·r̂, v·θ̂, v·ĥ) in m/s.
    pub fn jettison_rtn(
        &self,
        carrier: &Carrier,
        vj_rtn_m_s: &Vector3<f64>,
    ) -> Result<Outcome, TargetError> {
        self.jettison_inertial(carrier, &carrier.rtn.to_inertial(vj_rtn_m_s))
    }
}
