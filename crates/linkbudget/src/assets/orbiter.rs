//! A relay orbiter from mean elements with secular J2 drift (MRO-like).
//!
//! # Model
//!
//! **Frame.** Elements are referred to a Mars-equator frame ([`MarsEquatorFrame`]): z is the
//! pole of the Mars *mean* equator at a chosen epoch (IAU 2015,
//! [`marsnet_dynamics::mars_orientation::mean_pole_unit_icrf`]), x is the ascending node of that
//! equator on the ICRF equator, x̂ = ẑ_ICRF × N̂ / |…| (the IAU convention: the node at right
//! ascension α₀ + 90°, where the prime meridian angle W is counted from), ŷ = N̂ × x̂. The
//! frame is inertial (the pole is frozen at its epoch). [`MarsEquatorFrame::j2000`] is "Mars
//! mean equator and IAU vector of J2000"; [`MarsEquatorFrame::of_date`] uses the pole of date
//! (the IAU pole moves by ≈ 0.1°/century, so the two differ by ≈ 0.02° in 2018; pick of-date
//! for J2 physics at the epoch of a study, J2000 for a fixed reference). The mean pole differs
//! from the true pole (with nutation) by < 5e-6 rad.
//!
//! **Secular J2** (Vallado, *Fundamentals of Astrodynamics and Applications*, 4th ed., §9.6,
//! Eqs. 9-41 for the first-order secular rates), with n = √(μ/a³), p = a(1 − e²) and R the J2
//! reference radius:
//!
//! * Ω̇ = −(3/2) n J2 (R/p)² cos i,
//! * ω̇ = (3/4) n J2 (R/p)² (5 cos² i − 1),
//! * Ṁ = n + (3/4) n J2 (R/p)² √(1 − e²) (3 cos² i − 1).
//!
//! a, e, i are constant. At time t the angles advance linearly from the epoch, Kepler's
//! equation M = E − e sin E is solved ([`marsnet_dynamics::conics::solve_kepler`]), ν =
//! 2 atan2(√(1 + e) sin(E/2), √(1 − e) cos(E/2)), and the state follows from the classical
//! elements ([`marsnet_dynamics::conics::state_from_elements`], which is regular for e = 0 and
//! i = 0) in the Mars-equator frame, then rotated to ICRF, and to IAU body-fixed with
//! [`marsnet_dynamics::mars_orientation::icrf_to_body_fixed`].
//!
//! **Velocity.** The velocity returned is the time derivative of the model position, so range
//! rates (Doppler) computed from it agree with differences of the positions. Since
//! r = R3(Ω) R1(i) R3(ω) r_pf(M) with a, e, i constant and r_pf depending on M only:
//! v = (Ṁ/n) v_K + ω̇ ĥ × r + Ω̇ ẑ × r, with v_K the Keplerian velocity of the elements
//! (`state_from_elements`) and ĥ the orbit normal. It differs from v_K by O(J2 n R²/a) ≈ a few
//! m/s for MRO; with J2 = 0 it is v_K exactly.
//!
//! The mean elements are used *as* osculating elements: the short-period J2 terms are left
//! out, an error of order J2 R²/a ≈ 6 km in position at MRO's altitude (≈ 0.02 dB at a
//! 1000 km relay range) and ≈ 10 m/s in velocity. For the relay geometry of an EDL (minutes),
//! the along-track phase — set by the mean anomaly at the entry epoch ([`Orbiter::phased_at`])
//! — is what matters.
//!
//! **Sun-synchronous orbits.** Mars's mean motion about the Sun is 2π / 686.98 d ≈ 1.0586e-7
//! rad/s ([`MARS_SUN_SYNCHRONOUS_RATE_RAD_S`]); Ω̇ equals it for cos i = −Ω̇_ss / ((3/2) n J2
//! (R/p)²) ([`sun_synchronous_inclination_rad`]), i ≈ 92.6° for MRO. The node's local solar
//! time ([`raan_for_local_time`]): the ascending node lies (LTAN − 12 h) × 15°/h east (counter-
//! clockwise about the pole) of the Sun's direction projected on the Mars equator. Given the
//! *true* Sun direction this is local *true* solar time; Mars's equation of time reaches
//! ≈ ±50 min (≈ ±12° of node), so for local *mean* solar time pass the direction of the
//! fictitious mean Sun (or correct the LTAN by the equation of time).
//!
//! **MRO stand-in** ([`mro_standin`]): public values of the MRO primary science orbit —
//! periapsis/apoapsis altitudes ≈ 255 × 320 km above the Mars mean radius 3389.5 km
//! (r_p = 3644.5 km, r_a = 3709.5 km, a = 3677.0 km, e = 0.008839), periapsis over the south
//! pole (ω = 270°), ascending node at 15:00 local solar time, inclination from the
//! sun-synchronous condition (≈ 92.6°). Its argument of periapsis is *frozen* (MRO flies a
//! J3-frozen orbit; with J2 alone ω would drift ≈ −5.6°/day), see [`Orbiter::with_frozen_argp`].
//! Gravity: [`OrbiterGravity::mars`] (μ = 42 828.37 km³/s², J2 = 1960.45e-6 at R = 3396.19 km;
//! NASA/NSSDC Mars fact sheet, IAU 2015 equatorial radius: the set
//! [`marsnet_dynamics::mars::NSSDC_ORBITER`]).
//!
//! SI units: m, s, rad (hours only where the name says `_hours`).

use marsnet_dynamics::conics::{Elements, solve_kepler, state_from_elements};
use marsnet_dynamics::mars::{self, MarsConstants};
use marsnet_dynamics::mars_orientation::{
    ROTATION_RATE_RAD_S, icrf_to_body_fixed, mean_pole_unit_icrf,
};
use marsnet_dynamics::time::SECONDS_PER_DAY;
use nalgebra::{Matrix3, Vector3, Vector6};
use serde::{Deserialize, Serialize};
use std::f64::consts::{PI, TAU};

/// Mars's mean motion about the Sun, 2π / (686.98 d), rad/s: the nodal rate of a
/// sun-synchronous Mars orbit ([`mars::SIDEREAL_ORBIT_PERIOD_DAYS`]).
pub const MARS_SUN_SYNCHRONOUS_RATE_RAD_S: f64 =
    TAU / (mars::SIDEREAL_ORBIT_PERIOD_DAYS * SECONDS_PER_DAY);

/// Mars mean (volumetric) radius, m ([`mars::IAU2015_MEAN_RADIUS_M`]), the reference of the
/// MRO stand-in altitudes.
pub const MARS_MEAN_RADIUS_M: f64 = mars::IAU2015_MEAN_RADIUS_M;

/// Errors of the orbiter model.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum OrbiterError {
    /// An element or constant is outside its domain.
    #[error("invalid {name} = {value}: {reason}")]
    Invalid {
        /// Which quantity.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The domain.
        reason: &'static str,
    },
    /// The Sun direction has no projection on the Mars equator (or is zero / not finite).
    #[error("the Sun direction has no usable projection on the Mars equator")]
    SunAlongPole,
    /// No inclination makes the orbit sun-synchronous (|cos i| would exceed 1).
    #[error("no sun-synchronous inclination: cos i would be {cos_i}")]
    NoSunSynchronousInclination {
        /// The required cos i.
        cos_i: f64,
    },
}

/// An inertial Mars-equator frame: z = pole of the Mars mean equator at `pole_epoch_tdb_s`,
/// x = its ascending node on the ICRF equator (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MarsEquatorFrame {
    /// Epoch of the pole, TDB seconds past J2000.
    pub pole_epoch_tdb_s: f64,
}

impl MarsEquatorFrame {
    /// Mars mean equator and IAU vector of J2000.
    pub fn j2000() -> Self {
        Self {
            pole_epoch_tdb_s: 0.0,
        }
    }

    /// Mars mean equator and IAU vector of date `tdb_s`.
    pub fn of_date(tdb_s: f64) -> Self {
        Self {
            pole_epoch_tdb_s: tdb_s,
        }
    }

    /// Rotation matrix frame → ICRF (columns: x̂, ŷ, ẑ of the frame in ICRF):
    /// v_icrf = M v_frame.
    pub fn to_icrf(&self) -> Matrix3<f64> {
        let pole = mean_pole_unit_icrf(self.pole_epoch_tdb_s);
        // The Mars pole is 37° from the ICRF pole, so the cross product is well conditioned.
        let x = Vector3::z().cross(&pole).normalize();
        let y = pole.cross(&x);
        Matrix3::from_columns(&[x, y, pole])
    }

    /// Rotation matrix ICRF → frame (the transpose of [`Self::to_icrf`]).
    pub fn from_icrf(&self) -> Matrix3<f64> {
        self.to_icrf().transpose()
    }
}

/// Gravity constants of the orbiter model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OrbiterGravity {
    /// Gravitational parameter μ, m³/s².
    pub mu_m3_s2: f64,
    /// Second zonal harmonic J2 (unnormalised), referred to `j2_radius_m`.
    pub j2: f64,
    /// Reference radius of J2, m.
    pub j2_radius_m: f64,
}

impl OrbiterGravity {
    /// The μ, J2 and J2 reference radius of a named Mars set.
    pub const fn of(set: &MarsConstants) -> Self {
        Self {
            mu_m3_s2: set.mu_m3_s2,
            j2: set.j2,
            j2_radius_m: set.radius_m,
        }
    }

    /// Mars: μ = 42 828.37 km³/s², J2 = 1960.45e-6 at R = 3396.19 km
    /// ([`mars::NSSDC_ORBITER`]; module docs).
    pub const fn mars() -> Self {
        Self::of(&mars::NSSDC_ORBITER)
    }
}

/// Mean classical elements at an epoch, in a [`MarsEquatorFrame`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MeanElements {
    /// Semi-major axis, m.
    pub a_m: f64,
    /// Eccentricity, [0, 1).
    pub e: f64,
    /// Inclination to the Mars equator, rad.
    pub i_rad: f64,
    /// Right ascension of the ascending node Ω from the frame's x axis, rad.
    pub raan_rad: f64,
    /// Argument of periapsis ω, rad.
    pub argp_rad: f64,
    /// Mean anomaly M at the epoch, rad.
    pub mean_anomaly_rad: f64,
    /// Epoch, TDB seconds past J2000.
    pub epoch_tdb_s: f64,
}

/// Secular rates of the angles, rad/s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SecularRates {
    /// Ω̇, rad/s.
    pub raan_rad_s: f64,
    /// ω̇, rad/s.
    pub argp_rad_s: f64,
    /// Ṁ (including the J2 term), rad/s.
    pub mean_anomaly_rad_s: f64,
}

/// Secular J2 rates of (a, e, i) with `gravity` (module docs).
///
/// # Errors
/// [`OrbiterError::Invalid`] for a ≤ 0, e outside [0, 1), μ ≤ 0, R ≤ 0 or non-finite input.
pub fn secular_rates(
    a_m: f64,
    e: f64,
    i_rad: f64,
    gravity: &OrbiterGravity,
) -> Result<SecularRates, OrbiterError> {
    check(
        "a_m",
        a_m,
        a_m > 0.0,
        "semi-major axis must be positive and finite",
    )?;
    check(
        "e",
        e,
        (0.0..1.0).contains(&e),
        "eccentricity must be in [0, 1)",
    )?;
    check("i_rad", i_rad, true, "inclination must be finite")?;
    check(
        "mu_m3_s2",
        gravity.mu_m3_s2,
        gravity.mu_m3_s2 > 0.0,
        "mu must be positive and finite",
    )?;
    check("j2", gravity.j2, true, "J2 must be finite")?;
    check(
        "j2_radius_m",
        gravity.j2_radius_m,
        gravity.j2_radius_m > 0.0,
        "J2 reference radius must be positive and finite",
    )?;
    let n = (gravity.mu_m3_s2 / a_m.powi(3)).sqrt();
    let p = a_m * (1.0 - e * e);
    let k = n * gravity.j2 * (gravity.j2_radius_m / p).powi(2);
    let ci = i_rad.cos();
    Ok(SecularRates {
        raan_rad_s: -1.5 * k * ci,
        argp_rad_s: 0.75 * k * (5.0 * ci * ci - 1.0),
        mean_anomaly_rad_s: n + 0.75 * k * (1.0 - e * e).sqrt() * (3.0 * ci * ci - 1.0),
    })
}

fn check(
    name: &'static str,
    value: f64,
    ok: bool,
    reason: &'static str,
) -> Result<(), OrbiterError> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(OrbiterError::Invalid {
            name,
            value,
            reason,
        })
    }
}

/// An orbiter on mean elements with secular J2 drift (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Orbiter {
    elements: MeanElements,
    gravity: OrbiterGravity,
    frame: MarsEquatorFrame,
    rates: SecularRates,
    to_icrf: Matrix3<f64>,
}

impl Orbiter {
    /// An orbiter with mean `elements` in `frame` under `gravity`.
    ///
    /// # Errors
    /// [`OrbiterError::Invalid`] for a ≤ 0, e ∉ [0, 1), non-finite angles, epoch or frame
    /// epoch, μ ≤ 0, R ≤ 0.
    pub fn new(
        elements: MeanElements,
        gravity: OrbiterGravity,
        frame: MarsEquatorFrame,
    ) -> Result<Self, OrbiterError> {
        let rates = secular_rates(elements.a_m, elements.e, elements.i_rad, &gravity)?;
        for (name, v) in [
            ("raan_rad", elements.raan_rad),
            ("argp_rad", elements.argp_rad),
            ("mean_anomaly_rad", elements.mean_anomaly_rad),
            ("epoch_tdb_s", elements.epoch_tdb_s),
            ("pole_epoch_tdb_s", frame.pole_epoch_tdb_s),
        ] {
            check(name, v, true, "must be finite")?;
        }
        Ok(Self {
            elements,
            gravity,
            frame,
            rates,
            to_icrf: frame.to_icrf(),
        })
    }

    /// The mean elements at their epoch.
    pub fn elements(&self) -> &MeanElements {
        &self.elements
    }

    /// The gravity constants.
    pub fn gravity(&self) -> &OrbiterGravity {
        &self.gravity
    }

    /// The reference frame of the elements.
    pub fn frame(&self) -> &MarsEquatorFrame {
        &self.frame
    }

    /// The secular rates in use (J2, or with ω̇ = 0 after [`Self::with_frozen_argp`]).
    pub fn secular_rates(&self) -> &SecularRates {
        &self.rates
    }

    /// The same orbiter with the argument of periapsis frozen (ω̇ = 0), as for a J3-frozen
    /// orbit such as MRO's; Ω̇ and Ṁ keep their J2 values.
    pub fn with_frozen_argp(mut self) -> Self {
        self.rates.argp_rad_s = 0.0;
        self
    }

    /// Nodal period 2π/(ω̇ + Ṁ), s (time between ascending-node crossings).
    pub fn nodal_period_s(&self) -> f64 {
        TAU / (self.rates.argp_rad_s + self.rates.mean_anomaly_rad_s)
    }

    /// Mean elements at `tdb_s` (angles advanced by the secular rates, wrapped to [0, 2π)).
    pub fn mean_elements_at(&self, tdb_s: f64) -> MeanElements {
        let dt = tdb_s - self.elements.epoch_tdb_s;
        let el = &self.elements;
        MeanElements {
            raan_rad: (el.raan_rad + self.rates.raan_rad_s * dt).rem_euclid(TAU),
            argp_rad: (el.argp_rad + self.rates.argp_rad_s * dt).rem_euclid(TAU),
            mean_anomaly_rad: (el.mean_anomaly_rad + self.rates.mean_anomaly_rad_s * dt)
                .rem_euclid(TAU),
            epoch_tdb_s: tdb_s,
            ..*el
        }
    }

    /// The same orbit plane and shape, re-phased along track: the returned orbiter has mean
    /// anomaly `mean_anomaly_rad` at `epoch_tdb_s` (e.g. the entry epoch — the phasing variable
    /// of an MRO phasing map), with Ω and ω first advanced to that epoch by the secular rates.
    ///
    /// # Errors
    /// [`OrbiterError::Invalid`] for non-finite input.
    pub fn phased_at(&self, mean_anomaly_rad: f64, epoch_tdb_s: f64) -> Result<Self, OrbiterError> {
        check("mean_anomaly_rad", mean_anomaly_rad, true, "must be finite")?;
        check("epoch_tdb_s", epoch_tdb_s, true, "must be finite")?;
        let mut el = self.mean_elements_at(epoch_tdb_s);
        el.mean_anomaly_rad = mean_anomaly_rad;
        Ok(Self {
            elements: el,
            ..*self
        })
    }

    /// Classical (osculating = mean, module docs) elements at `tdb_s`, with true anomaly.
    pub fn elements_at(&self, tdb_s: f64) -> Elements {
        let m = self.mean_elements_at(tdb_s);
        let e = m.e;
        let ea = solve_kepler(m.mean_anomaly_rad, e);
        let half = 0.5 * ea;
        let nu = 2.0 * ((1.0 + e).sqrt() * half.sin()).atan2((1.0 - e).sqrt() * half.cos());
        Elements {
            a_m: m.a_m,
            e,
            i_rad: m.i_rad,
            raan_rad: m.raan_rad,
            argp_rad: m.argp_rad,
            nu_rad: nu.rem_euclid(TAU),
        }
    }

    /// State [r (m); v (m/s)] in the Mars-equator frame at `tdb_s`. The velocity is the time
    /// derivative of the model position, v = (Ṁ/n) v_K + ω̇ ĥ × r + Ω̇ ẑ × r (module docs).
    pub fn state_frame(&self, tdb_s: f64) -> Vector6<f64> {
        let el = self.elements_at(tdb_s);
        let mu = self.gravity.mu_m3_s2;
        let x = state_from_elements(mu, &el);
        let r = Vector3::new(x[0], x[1], x[2]);
        let v_k = Vector3::new(x[3], x[4], x[5]);
        let n = (mu / el.a_m.powi(3)).sqrt();
        let h_hat = r.cross(&v_k).normalize();
        let v = v_k * (self.rates.mean_anomaly_rad_s / n)
            + h_hat.cross(&r) * self.rates.argp_rad_s
            + Vector3::z().cross(&r) * self.rates.raan_rad_s;
        Vector6::new(r.x, r.y, r.z, v.x, v.y, v.z)
    }

    /// Mars-centred ICRF state [r (m); v (m/s)] at `tdb_s`.
    pub fn state_icrf(&self, tdb_s: f64) -> Vector6<f64> {
        let x = self.state_frame(tdb_s);
        let r = self.to_icrf * x.fixed_rows::<3>(0);
        let v = self.to_icrf * x.fixed_rows::<3>(3);
        Vector6::new(r.x, r.y, r.z, v.x, v.y, v.z)
    }

    /// Position in the IAU 2015 Mars body-fixed frame at `tdb_s`, m.
    pub fn position_body_fixed_m(&self, tdb_s: f64) -> Vector3<f64> {
        let x = self.state_icrf(tdb_s);
        icrf_to_body_fixed(tdb_s) * x.fixed_rows::<3>(0)
    }

    /// Body-fixed state at `tdb_s`: position (m) and velocity relative to the rotating planet
    /// (m/s), v_bf = R v_icrf − ω × r_bf with ω = [`ROTATION_RATE_RAD_S`] ẑ_bf (the pole's own
    /// motion, ≈ 1e-11 rad/s, is neglected).
    pub fn state_body_fixed(&self, tdb_s: f64) -> Vector6<f64> {
        let x = self.state_icrf(tdb_s);
        let rot = icrf_to_body_fixed(tdb_s);
        let r = rot * x.fixed_rows::<3>(0);
        let v = rot * x.fixed_rows::<3>(3) - Vector3::new(0.0, 0.0, ROTATION_RATE_RAD_S).cross(&r);
        Vector6::new(r.x, r.y, r.z, v.x, v.y, v.z)
    }
}

/// RAAN (rad, [0, 2π), in `frame`) of an orbit whose ascending node is at local solar time
/// `ltan_hours`: the Sun direction `sun_icrf` (from Mars to the Sun, any length) projected on
/// the Mars equator, rotated east by (LTAN − 12 h) × 15°/h (module docs: true vs mean solar
/// time).
///
/// # Errors
/// [`OrbiterError::SunAlongPole`] when the projection vanishes or the input is not finite;
/// [`OrbiterError::Invalid`] for a non-finite `ltan_hours`.
pub fn raan_for_local_time(
    ltan_hours: f64,
    sun_icrf: &Vector3<f64>,
    frame: &MarsEquatorFrame,
) -> Result<f64, OrbiterError> {
    check("ltan_hours", ltan_hours, true, "must be finite")?;
    let s = frame.from_icrf() * sun_icrf;
    let horiz = s.x.hypot(s.y);
    if !(horiz.is_finite() && horiz > 1e-12 * s.norm()) {
        return Err(OrbiterError::SunAlongPole);
    }
    let sun_ra = s.y.atan2(s.x);
    Ok((sun_ra + (ltan_hours - 12.0) * PI / 12.0).rem_euclid(TAU))
}

/// Mars's equation of time EOT = LTST − LMST in degrees (divide by 15 for hours) at `tdb_s`
/// (TDB ≈ TT seconds past J2000), after Allison & McEwen (2000), "A post-Pathfinder evaluation
/// of areocentric solar coordinates…", Planet. Space Sci. 48, 215 (the Mars24 algorithm):
///
/// * Δt = JD_TT − 2451545.0 days; M = 19.3871° + 0.52402073° Δt (B-1);
///   α_FMS = 270.3871° + 0.524038496° Δt (B-2);
/// * PBS = Σ A_i cos(0.985626° Δt / τ_i + φ_i) over the seven planetary perturbations (B-3);
/// * ν − M = (10.691 + 3.0e-7 Δt) sin M + 0.623 sin 2M + 0.050 sin 3M + 0.005 sin 4M
///   + 0.0005 sin 5M + PBS (B-4); L_s = α_FMS + (ν − M) (B-5);
/// * EOT = 2.861 sin 2L_s − 0.071 sin 4L_s + 0.002 sin 6L_s − (ν − M) (C-1).
///
/// Use it to turn a node local *mean* solar time into the local *true* solar time that
/// [`raan_for_local_time`] takes with the true Sun: LTST = LMST + EOT/15.
pub fn mars_equation_of_time_deg(tdb_s: f64) -> f64 {
    let (eot, _) = mars_solar_longitude(tdb_s);
    eot
}

/// (EOT, L_s) in degrees at `tdb_s` ([`mars_equation_of_time_deg`]).
pub fn mars_solar_longitude(tdb_s: f64) -> (f64, f64) {
    const PBS: [(f64, f64, f64); 7] = [
        (0.0071, 2.2353, 49.409),
        (0.0057, 2.7543, 168.173),
        (0.0039, 1.1177, 191.837),
        (0.0037, 15.7866, 21.736),
        (0.0021, 2.1354, 15.704),
        (0.0020, 2.4694, 95.528),
        (0.0018, 32.8493, 49.095),
    ];
    let dt = tdb_s / 86_400.0;
    let m = (19.3871 + 0.524_020_73 * dt).to_radians();
    let a_fms = 270.3871 + 0.524_038_496 * dt;
    let pbs: f64 = PBS
        .iter()
        .map(|(a, tau, phi)| a * (0.985_626 * dt / tau + phi).to_radians().cos())
        .sum();
    let nu_m = (10.691 + 3.0e-7 * dt) * m.sin()
        + 0.623 * (2.0 * m).sin()
        + 0.050 * (3.0 * m).sin()
        + 0.005 * (4.0 * m).sin()
        + 0.0005 * (5.0 * m).sin()
        + pbs;
    let ls = (a_fms + nu_m).rem_euclid(360.0);
    let l = ls.to_radians();
    let eot = 2.861 * (2.0 * l).sin() - 0.071 * (4.0 * l).sin() + 0.002 * (6.0 * l).sin() - nu_m;
    (eot, ls)
}

/// Inclination (rad, > 90°) that makes Ω̇ equal `rate_rad_s` (e.g.
/// [`MARS_SUN_SYNCHRONOUS_RATE_RAD_S`]) for semi-major axis `a_m` and eccentricity `e`:
/// cos i = −Ω̇ / ((3/2) n J2 (R/p)²).
///
/// # Errors
/// [`OrbiterError::Invalid`] as [`secular_rates`];
/// [`OrbiterError::NoSunSynchronousInclination`] when |cos i| > 1.
pub fn sun_synchronous_inclination_rad(
    a_m: f64,
    e: f64,
    gravity: &OrbiterGravity,
    rate_rad_s: f64,
) -> Result<f64, OrbiterError> {
    check("rate_rad_s", rate_rad_s, true, "must be finite")?;
    // Ω̇ = −(3/2) k cos i: the coefficient k is −(2/3) Ω̇ at i = 0.
    let k = -secular_rates(a_m, e, 0.0, gravity)?.raan_rad_s;
    let cos_i = -rate_rad_s / k;
    if !(-1.0..=1.0).contains(&cos_i) {
        return Err(OrbiterError::NoSunSynchronousInclination { cos_i });
    }
    Ok(cos_i.acos())
}

/// MRO stand-in (module docs): 255 × 320 km altitudes above the mean radius 3389.5 km,
/// sun-synchronous inclination (≈ 92.6°), ω = 270° (periapsis over the south pole, frozen),
/// ascending node at local solar time 15:00 for the Sun direction `sun_icrf` (Mars → Sun) at
/// `epoch_tdb_s`, mean anomaly 0 at the epoch (re-phase with [`Orbiter::phased_at`]); elements
/// in the Mars mean equator of date `epoch_tdb_s`, [`OrbiterGravity::mars`].
///
/// # Errors
/// As [`raan_for_local_time`] and [`Orbiter::new`].
pub fn mro_standin(epoch_tdb_s: f64, sun_icrf: &Vector3<f64>) -> Result<Orbiter, OrbiterError> {
    let gravity = OrbiterGravity::mars();
    let frame = MarsEquatorFrame::of_date(epoch_tdb_s);
    let r_p = MARS_MEAN_RADIUS_M + 255e3;
    let r_a = MARS_MEAN_RADIUS_M + 320e3;
    let a = 0.5 * (r_p + r_a);
    let e = (r_a - r_p) / (r_a + r_p);
    let i = sun_synchronous_inclination_rad(a, e, &gravity, MARS_SUN_SYNCHRONOUS_RATE_RAD_S)?;
    let raan = raan_for_local_time(15.0, sun_icrf, &frame)?;
    Ok(Orbiter::new(
        MeanElements {
            a_m: a,
            e,
            i_rad: i,
            raan_rad: raan,
            argp_rad: 1.5 * PI,
            mean_anomaly_rad: 0.0,
            epoch_tdb_s,
        },
        gravity,
        frame,
    )?
    .with_frozen_argp())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Allison & McEwen (2000) / Mars24 worked example, 2000-01-06 00:00 UTC
    /// (JD_TT 2451549.50074): L_s = 277.18758°, ν − M = 4.44193°, EOT = −5.18560° (values as
    /// published with the Mars24 algorithm; EOT here is re-evaluated from those L_s and ν − M:
    /// 2.861 sin 2L_s − 0.071 sin 4L_s + 0.002 sin 6L_s − (ν − M)).
    #[test]
    fn equation_of_time_mars24_example() {
        let tdb = 4.50074 * 86_400.0;
        let (eot, ls) = mars_solar_longitude(tdb);
        let ls_ref: f64 = 277.18758;
        let l = ls_ref.to_radians();
        let eot_ref =
            2.861 * (2.0 * l).sin() - 0.071 * (4.0 * l).sin() + 0.002 * (6.0 * l).sin() - 4.44193;
        println!("Ls: expected {ls_ref}, got {ls:.5}; EOT: expected {eot_ref:.5}, got {eot:.5}");
        assert!((ls - ls_ref).abs() < 2e-4);
        assert!((eot - eot_ref).abs() < 2e-4);
    }
    use marsnet_dynamics::conics::propagate_kepler;
    use marsnet_dynamics::mars_orientation::prime_meridian_rad;

    fn generic() -> MeanElements {
        MeanElements {
            a_m: 3.9e6,
            e: 0.12,
            i_rad: 1.1,
            raan_rad: 0.8,
            argp_rad: 2.3,
            mean_anomaly_rad: 0.4,
            epoch_tdb_s: 5.9e8,
        }
    }

    /// J2 rates vs the formulas evaluated by hand (independently, in double precision outside
    /// this code) for a = 3900 km, e = 0.12, i = 1.1 rad with μ = 42 828.37e9 m³/s²,
    /// J2 = 1960.45e-6, R = 3396.19 km:
    /// n = √(μ/a³) = 8.497 063 473e-4 rad/s; p = a(1 − e²) = 3 843 840 m;
    /// (R/p)² = 0.780 644 590; k = n J2 (R/p)² = 1.300 403 072e-6 rad/s; cos i = 0.453 596 121;
    /// Ω̇ = −1.5 k cos i = −8.847 866 848e-7 rad/s;
    /// ω̇ = 0.75 k (5 cos² i − 1) = 2.803 721 709e-8 rad/s;
    /// Ṁ = n + 0.75 k √(1 − e²)(3 cos² i − 1) = n − 3.706 010 954e-7 = 8.493 357 462e-4 rad/s.
    #[test]
    fn j2_rates_by_hand() {
        let g = OrbiterGravity::mars();
        let el = generic();
        let r = secular_rates(el.a_m, el.e, el.i_rad, &g).expect("valid");
        let (raan, argp, mdot) = (-8.847_866_848e-7, 2.803_721_709e-8, 8.493_357_462e-4);
        println!("raan rate: hand {raan:.9e}, code {:.9e}", r.raan_rad_s);
        println!("argp rate: hand {argp:.9e}, code {:.9e}", r.argp_rad_s);
        println!(
            "M rate:    hand {mdot:.9e}, code {:.9e}",
            r.mean_anomaly_rad_s
        );
        assert!((r.raan_rad_s / raan - 1.0).abs() < 1e-9);
        assert!((r.argp_rad_s / argp - 1.0).abs() < 1e-8);
        assert!((r.mean_anomaly_rad_s / mdot - 1.0).abs() < 1e-9);
        // Signs: prograde (i < 90°) nodes regress; ω advances below the critical 63.4°.
        assert!(r.raan_rad_s < 0.0 && r.argp_rad_s > 0.0);
        // The critical inclination freezes ω; i = 90° freezes Ω.
        let crit = (1.0_f64 / 5.0).sqrt().acos();
        let rc = secular_rates(el.a_m, el.e, crit, &g).expect("valid");
        let rp = secular_rates(el.a_m, el.e, PI / 2.0, &g).expect("valid");
        println!(
            "critical inclination: argp rate {:.1e}; polar: raan rate {:.1e}",
            rc.argp_rad_s, rp.raan_rad_s
        );
        assert!(rc.argp_rad_s.abs() < 1e-20 && rp.raan_rad_s.abs() < 1e-20);
    }

    /// With J2 = 0 the model is two-body: positions match conics::propagate_kepler to 1e-6 m.
    #[test]
    fn j2_zero_matches_kepler() {
        let g = OrbiterGravity {
            j2: 0.0,
            ..OrbiterGravity::mars()
        };
        let el = generic();
        let orb = Orbiter::new(el, g, MarsEquatorFrame::of_date(el.epoch_tdb_s)).expect("valid");
        let x0 = orb.state_icrf(el.epoch_tdb_s);
        let mut worst: f64 = 0.0;
        for dt in [-86_400.0, -3000.0, 1.0, 600.0, 7_000.0, 86_400.0, 3.0e5] {
            let truth = propagate_kepler(g.mu_m3_s2, &x0, dt);
            let got = orb.state_icrf(el.epoch_tdb_s + dt);
            let dr = (truth.fixed_rows::<3>(0) - got.fixed_rows::<3>(0)).norm();
            let dv = (truth.fixed_rows::<3>(3) - got.fixed_rows::<3>(3)).norm();
            println!("dt {dt:9.1} s: |Δr| {dr:.2e} m, |Δv| {dv:.2e} m/s");
            worst = worst.max(dr);
            assert!(dr < 1e-6 && dv < 1e-9, "dt {dt}: {dr} m {dv} m/s");
        }
        println!("worst position difference {worst:.2e} m (tolerance 1e-6 m)");
    }

    /// MRO-like elements give Ω̇ within a few percent of the Mars sun-synchronous rate.
    #[test]
    fn mro_like_is_sun_synchronous() {
        let g = OrbiterGravity::mars();
        let a = MARS_MEAN_RADIUS_M + 287.5e3;
        let e = 32.5e3 / a;
        let r = secular_rates(a, e, 92.6_f64.to_radians(), &g).expect("valid");
        let ss = MARS_SUN_SYNCHRONOUS_RATE_RAD_S;
        println!(
            "i = 92.6 deg: raan rate {:.5e} rad/s vs sun-synchronous {ss:.5e} ({:+.2}%)",
            r.raan_rad_s,
            100.0 * (r.raan_rad_s / ss - 1.0)
        );
        assert!((ss - 1.059e-7).abs() < 1e-10);
        assert!((r.raan_rad_s / ss - 1.0).abs() < 0.03);
        let i_ss = sun_synchronous_inclination_rad(a, e, &g, ss).expect("exists");
        println!(
            "exact sun-synchronous inclination {:.4} deg",
            i_ss.to_degrees()
        );
        assert!((i_ss.to_degrees() - 92.6).abs() < 0.1);
        let r2 = secular_rates(a, e, i_ss, &g).expect("valid");
        assert!((r2.raan_rad_s / ss - 1.0).abs() < 1e-12);
        // Far too high an orbit cannot be sun-synchronous with J2 alone.
        assert!(matches!(
            sun_synchronous_inclination_rad(3.0e7, 0.0, &g, ss),
            Err(OrbiterError::NoSunSynchronousInclination { .. })
        ));
    }

    /// The frame's x axis is the IAU node: ICRF → body-fixed composed with frame → ICRF is a
    /// pure rotation about z by the prime meridian angle W (to the mean/true pole difference).
    #[test]
    fn frame_is_iau_node_and_pole() {
        let t = 5.96e8;
        let f = MarsEquatorFrame::of_date(t);
        let m = icrf_to_body_fixed(t) * f.to_icrf();
        let w = prime_meridian_rad(t);
        let (s, c) = w.sin_cos();
        let rz = Matrix3::new(c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0);
        let err = (m - rz).amax();
        println!("|R_bf · M_frame→icrf − R3(W)| = {err:.2e}");
        assert!(err < 1e-5);
        let o = f.to_icrf();
        assert!((o * o.transpose() - Matrix3::identity()).amax() < 1e-15);
        // J2000 and of-date frames differ by ~0.02 deg in 2018.
        let d = (MarsEquatorFrame::j2000().to_icrf().column(2) - o.column(2)).norm();
        println!("J2000 vs 2018 pole: {:.4} deg", d.to_degrees());
        assert!(d.to_degrees() < 0.05);
    }

    /// LTAN: Sun along the frame x axis → node at 0 for 12 h, 45° east at 15 h, 270° at 06 h;
    /// and an MRO stand-in has its ascending node (the state where z crosses 0 upward) 45° east
    /// of the Sun's projection.
    #[test]
    fn raan_local_time_and_mro() {
        let f = MarsEquatorFrame::of_date(5.96e8);
        let sun_x = f.to_icrf() * Vector3::new(2.3e11, 0.0, 5.0e10);
        for (lt, exp) in [(12.0, 0.0), (15.0, 45.0), (6.0, 270.0), (0.0, 180.0)] {
            let r = raan_for_local_time(lt, &sun_x, &f)
                .expect("ok")
                .to_degrees();
            println!("LTAN {lt} h: RAAN {r:.9} deg (exp {exp})");
            assert!(((r - exp + 180.0).rem_euclid(360.0) - 180.0).abs() < 1e-9);
        }
        assert!(matches!(
            raan_for_local_time(15.0, &(f.to_icrf() * Vector3::z()), &f),
            Err(OrbiterError::SunAlongPole)
        ));
        let sun = f.to_icrf() * Vector3::new(-1.0, 1.0, 0.3);
        let mro = mro_standin(5.96e8, &sun).expect("mro");
        let el = mro.elements();
        println!(
            "MRO stand-in: a {:.1} km, e {:.6}, i {:.4} deg, RAAN {:.4} deg, nodal period {:.2} min",
            el.a_m / 1e3,
            el.e,
            el.i_rad.to_degrees(),
            el.raan_rad.to_degrees(),
            mro.nodal_period_s() / 60.0
        );
        // Ascending node = argument of latitude 0: M such that ν = −ω = 90°.
        let u0 = TAU - el.argp_rad; // ν at the node
        let e = el.e;
        let ea =
            2.0 * ((1.0 - e).sqrt() * (u0 / 2.0).sin()).atan2((1.0 + e).sqrt() * (u0 / 2.0).cos());
        let m_node = ea - e * ea.sin();
        let node = mro
            .phased_at(m_node, 5.96e8)
            .expect("phase")
            .state_frame(5.96e8);
        println!(
            "state at the node: z {:.3e} m, vz {:.1} m/s",
            node[2], node[5]
        );
        assert!(node[2].abs() < 1e-6 && node[5] > 0.0);
        let sun_f = f.from_icrf() * sun;
        let ang = (node[1].atan2(node[0]) - sun_f.y.atan2(sun_f.x)).to_degrees();
        let ang = (ang + 180.0).rem_euclid(360.0) - 180.0;
        println!("node east of the Sun: {ang:.9} deg (exp 45 = 3 h × 15°/h)");
        assert!((ang - 45.0).abs() < 1e-9);
        // Periapsis over the south pole.
        let peri = mro
            .phased_at(0.0, 5.96e8)
            .expect("phase")
            .state_frame(5.96e8);
        let lat = (peri[2] / peri.fixed_rows::<3>(0).norm())
            .asin()
            .to_degrees();
        println!(
            "periapsis latitude {lat:.3} deg, radius {:.1} km",
            peri.fixed_rows::<3>(0).norm() / 1e3
        );
        assert!(lat < -87.0);
        assert!((peri.fixed_rows::<3>(0).norm() - (MARS_MEAN_RADIUS_M + 255e3)).abs() < 1e-3);
    }

    /// Phasing: the re-phased orbiter has the requested mean anomaly at the new epoch, the same
    /// plane as the original propagated there, and ω, Ω advanced by the rates.
    #[test]
    fn phasing_and_body_fixed() {
        let g = OrbiterGravity::mars();
        let el = generic();
        let orb = Orbiter::new(el, g, MarsEquatorFrame::j2000()).expect("valid");
        let t_entry = el.epoch_tdb_s + 2.0e5;
        let ph = orb.phased_at(1.234, t_entry).expect("phase");
        let m = ph.mean_elements_at(t_entry);
        let m0 = orb.mean_elements_at(t_entry);
        assert!((m.mean_anomaly_rad - 1.234).abs() < 1e-15);
        assert!(
            (m.raan_rad - m0.raan_rad).abs() < 1e-12 && (m.argp_rad - m0.argp_rad).abs() < 1e-12
        );
        let dt = 2.0e5;
        let exp_raan = (el.raan_rad + orb.secular_rates().raan_rad_s * dt).rem_euclid(TAU);
        assert!((m0.raan_rad - exp_raan).abs() < 1e-12);
        // Same plane later on: the orbit normals (from the Keplerian velocity of the elements;
        // the returned velocity has an out-of-plane Ω̇ ẑ × r part) agree.
        let h = |o: &Orbiter, t: f64| {
            let x = state_from_elements(g.mu_m3_s2, &o.elements_at(t));
            Vector3::new(x[0], x[1], x[2])
                .cross(&Vector3::new(x[3], x[4], x[5]))
                .normalize()
        };
        let t = t_entry + 5000.0;
        assert!((h(&ph, t) - h(&orb, t)).norm() < 1e-12);
        // Body-fixed: the relative velocity is the finite difference of body-fixed positions.
        // (Step 0.5 s: near t = 6e8 s an f64 TDB epoch resolves only ~1.2e-7 s (≈ 0.4 mm along
        // track) and the IAU W is evaluated in degrees of a ~2e6° argument (~1e-11 rad ≈
        // 3e-5 m), so a 0.01 s difference would amplify that jitter to mm/s.)
        let x = ph.state_body_fixed(t);
        let d = 0.5;
        let fd = (ph.position_body_fixed_m(t + d) - ph.position_body_fixed_m(t - d)) / (2.0 * d);
        let err = (fd - x.fixed_rows::<3>(3)).norm();
        println!("body-fixed velocity vs finite difference: {err:.2e} m/s");
        assert!(err < 1e-3);
        // Frame velocity = derivative of the frame position (with the J2 drift), and its
        // difference from the Keplerian velocity of the elements is a few m/s. (Near t = 0:
        // absolute TDB seconds ~6e8 resolve only ~1e-7 s, too coarse for a finite difference.)
        let o0 = Orbiter::new(
            MeanElements {
                epoch_tdb_s: 0.0,
                ..el
            },
            g,
            MarsEquatorFrame::j2000(),
        )
        .expect("valid");
        let t0 = 5000.0;
        let pos = |t: f64| o0.state_frame(t).fixed_rows::<3>(0).into_owned();
        let d = 0.01;
        let fd = (pos(t0 + d) - pos(t0 - d)) / (2.0 * d);
        let xf = o0.state_frame(t0);
        let err = (fd - xf.fixed_rows::<3>(3)).norm();
        let kep = state_from_elements(g.mu_m3_s2, &o0.elements_at(t0));
        let dk = (kep - xf).fixed_rows::<3>(3).norm();
        println!("frame velocity vs finite difference: {err:.2e} m/s; vs Keplerian {dk:.3} m/s");
        assert!(err < 1e-5 && dk > 0.1 && dk < 10.0);
        assert!(Orbiter::new(MeanElements { e: 1.0, ..el }, g, MarsEquatorFrame::j2000()).is_err());
        assert!(
            Orbiter::new(
                MeanElements { a_m: -1.0, ..el },
                g,
                MarsEquatorFrame::j2000()
            )
            .is_err()
        );
        assert!(orb.phased_at(f64::NAN, 0.0).is_err());
    }
}
