//! Doppler predicts: the one-way Doppler shift of the lander's UHF carrier at each Earth
//! station and each relay (Wallace et al., "radio telescopes" section and Figs. 17–19; issue 17).
//!
//! # Model
//!
//! All positions and velocities are heliocentric ICRF (m, m/s), times TDB s past J2000 (the
//! timeline is the spacecraft's emission time t, seconds since entry, TDB t_E + t).
//!
//! * **Lander** at emission time t: Mars's heliocentric state from the ephemeris plus the
//!   lander's Mars-centred state rotated to ICRF, x_icrf = M x_in with M =
//!   [`crate::edl::inertial_to_icrf`] (the EDL's inertial frame is the Mars body-fixed frame at
//!   entry). The Mars-centred inertial state x_in(t): before entry the entry state on the
//!   two-body conic (as [`crate::track`]); during EDL the samples' inertial position and
//!   velocity, joined by cubic Hermite interpolation (so the velocity is the derivative of
//!   the position to the interpolation error, ≲ 1 m per 1 s sample); after touchdown (or, for
//!   the no-chute reference, impact) at rest on the rotating planet, v = ω × r.
//! * **Receivers** at reception time t_r: an Earth station at the Earth's heliocentric state
//!   plus its geocentric position ([`marsnet_linkbudget::earth::station_icrf`]) and velocity
//!   ω_⊕ p̂ × r_geo (ω_⊕ = 2π · 1.00273781191135448 / 86400 s, the Earth Rotation Angle's
//!   rate; p̂ the ITRF pole in ICRF; precession's rate, 1e-12 rad/s, neglected); an orbiter or
//!   flyby at Mars's heliocentric state plus its Mars-centred ICRF state (whose velocity is
//!   its position's derivative, [`marsnet_linkbudget::assets::orbiter`]).
//! * **Light time** (forward): the signal emitted at t from r_t is received at t_r = t + τ
//!   with c τ = |r_r(t + τ) − r_t(t)|, solved by fixed-point iteration to 1e-11 s (each step
//!   gains a factor |v_r|/c ≈ 1e-4; five to six steps). Heliocentric rather than barycentric
//!   (a uniform frame velocity w changes the shift by O(w v/c²): 4e-12 for the Sun's 12 m/s).
//! * **Doppler** (classical one-way, exact for that light-time model): with n̂ the unit
//!   vector from r_t(t) to r_r(t_r), differentiating c (t_r − t) = |r_r(t_r) − r_t(t)| gives
//!
//!   f_r / f_t = dt / dt_r = (1 − n̂·v_r/c) / (1 − n̂·v_t/c),
//!
//!   so Δf = f_r − f_t = f_t (n̂·v_t − n̂·v_r) / (c − n̂·v_t): **positive when the two
//!   approach** (Δf > 0 ⇔ the range shrinks). Equivalently Δf = −f_t ρ̇(t_r)/c exactly, for
//!   the one-way range ρ = c τ taken as a function of the reception time (what
//!   `tests/doppler.rs` checks by finite differences); as a function of the emission time
//!   Δf = −f_t ρ̇_e/(c + ρ̇_e), which differs by O((ρ̇/c)²) (≈ 0.4 Hz at 10 km/s).
//! * **Neglected** (all ≲ 2 Hz at 401.6 MHz, against the ~6 kHz net shift and the ~200 Hz
//!   parachute jump): special- and general-relativistic clock rates, the factor
//!   1 + [(U_r − U_t) + (v_r² − v_t²)/2]/c² with U the Newtonian potentials (Sun: Earth at
//!   1 AU vs Mars at 1.4 AU, 3.5e-9 ≈ 1.4 Hz; planets ≤ 0.3 Hz; heliocentric speeds 30 vs
//!   26 km/s, 1.2e-9 ≈ 0.5 Hz, of which the lander's EDL speed change moves ≤ 0.7 Hz from entry
//!   to touchdown); the Shapiro delay's rate; tropospheric and ionospheric (and Mars plasma)
//!   phase-path rates; the transmitter's oscillator drift (f_t is the nominal carrier).
//!
//! Carrier: `doppler.carrier_hz` (InSight 401.586 MHz; the link budget's
//! `transmitter.frequency_hz` is the channel's nominal 401.6 MHz).
//!
//! # Products (`link design`)
//!
//! Per asset, Δf on the timeline grid for the nominal trajectory and for the no-chute
//! reference ([`crate::edl::fly_no_chute`]: the parachute never deployed); at the events: Δf at
//! entry, parachute deploy and touchdown, the net shift entry → touchdown, the difference
//! D(t) = Δf_nominal − Δf_no-chute at touchdown and at deploy + w, and its jump across deploy
//! D(t_chute + w) − D(t_chute − w) (w = `doppler.jump_window_s`; D = 0 before deploy, so the
//! jump is D(t_chute + w)).
//!
//! # `link mc`
//!
//! [`crate::mc::doppler`] evaluates the same paths for every case with the receivers
//! tabulated once ([`ReceiverTable`], [`one_way_tabulated`]): the same light-time iteration
//! and Doppler formula, the receiver's state interpolated instead of recomputed (≤ 1e-8 Hz).

use marsnet_dynamics::conics::propagate_kepler;
use marsnet_dynamics::ephemeris::Body as Planet;
use marsnet_dynamics::ephemeris::{Ephemeris, EphemerisError};
use marsnet_dynamics::frames::fixed_to_inertial;
use marsnet_linkbudget::budget::SPEED_OF_LIGHT_M_S;
use marsnet_linkbudget::earth::{self, EarthError};
use nalgebra::{Matrix3, Vector3, Vector6};
use rayon::prelude::*;

use crate::edl::{EdlTrajectory, inertial_to_icrf};
use crate::relay::{AssetGeometry, AssetKind, RelayAsset};
use crate::scenario::DopplerConfig;

/// The Earth Rotation Angle's rate, rad per (UT1 ≈ TDB) second.
pub const EARTH_ROTATION_RATE_RAD_S: f64 =
    std::f64::consts::TAU * 1.002_737_811_911_354_5 / 86_400.0;

/// Convergence tolerance of the forward light time, s.
const LIGHT_TIME_TOL_S: f64 = 1e-11;

/// Most light-time iterations.
const LIGHT_TIME_MAX_ITER: usize = 30;

/// The rounding floor of the light-time iteration, s (0.3 m of range): an iteration whose
/// change stops shrinking while below it has converged as far as the epochs allow. TDB seconds
/// of 2018 (~6e8 s) carry steps of 1.2e-7 s, and the receiver's state at `t + τ` then settles
/// into a cycle of ±1e-11 s (seen for MRO at a mean anomaly at entry of 60°, E+608 s).
const LIGHT_TIME_FLOOR_S: f64 = 1e-9;

/// Failure of a Doppler computation.
#[derive(Debug, thiserror::Error)]
pub enum DopplerError {
    /// Ephemeris.
    #[error("ephemeris")]
    Ephemeris(#[from] EphemerisError),
    /// Earth orientation.
    #[error("Earth orientation")]
    Earth(#[from] EarthError),
    /// The forward light time did not converge.
    #[error("light time from t = {t_s} s since entry did not converge")]
    LightTime {
        /// Emission time, s since entry.
        t_s: f64,
    },
    /// A station index past the tabulated Earth stations.
    #[error("no Earth station {index} in the Doppler set-up")]
    NoStation {
        /// The index asked for.
        index: usize,
    },
}

/// A heliocentric ICRF state: position (m) and velocity (m/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HelioState {
    /// Position, m.
    pub r_m: Vector3<f64>,
    /// Velocity, m/s.
    pub v_m_s: Vector3<f64>,
}

/// The lander as an emitter: its heliocentric state at any time since entry (module docs).
#[derive(Debug, Clone)]
pub struct LanderEmitter<'a> {
    edl: &'a EdlTrajectory,
    entry_inertial: Vector6<f64>,
    to_icrf: Matrix3<f64>,
    entry_tdb_s: f64,
}

impl<'a> LanderEmitter<'a> {
    /// The emitter of an EDL trajectory entering at `entry_tdb_s`.
    pub fn new(edl: &'a EdlTrajectory, entry_tdb_s: f64) -> Self {
        Self {
            edl,
            entry_inertial: edl.config.entry.inertial_state(&edl.config.body),
            to_icrf: inertial_to_icrf(entry_tdb_s),
            entry_tdb_s,
        }
    }

    /// Entry epoch, TDB s past J2000.
    pub fn entry_tdb_s(&self) -> f64 {
        self.entry_tdb_s
    }

    /// Mars-centred state in the EDL inertial frame at `t_s` since entry (module docs).
    pub fn inertial_state(&self, t_s: f64) -> Vector6<f64> {
        let edl = self.edl;
        let td = edl.events.touchdown_s;
        if t_s < 0.0 {
            return propagate_kepler(edl.config.body.mu_m3_s2, &self.entry_inertial, t_s);
        }
        if t_s > td {
            let r = edl
                .samples
                .last()
                .map_or_else(Vector3::zeros, |s| s.r_fixed_m);
            return fixed_to_inertial(&edl.config.body, t_s, &r, &Vector3::zeros());
        }
        let (a, b, _) = edl.bracket(t_s);
        let (r, v) = hermite(
            (a.t_s, &a.r_inertial_m, &a.v_inertial_m_s),
            (b.t_s, &b.r_inertial_m, &b.v_inertial_m_s),
            t_s,
        );
        Vector6::new(r.x, r.y, r.z, v.x, v.y, v.z)
    }

    /// Heliocentric ICRF state at `t_s` since entry.
    ///
    /// # Errors
    /// [`DopplerError::Ephemeris`].
    pub fn state_helio(&self, eph: &dyn Ephemeris, t_s: f64) -> Result<HelioState, DopplerError> {
        let mars = eph.state_icrf(Planet::Mars, self.entry_tdb_s + t_s)?;
        let x = self.inertial_state(t_s);
        Ok(HelioState {
            r_m: mars.fixed_rows::<3>(0) + self.to_icrf * x.fixed_rows::<3>(0),
            v_m_s: mars.fixed_rows::<3>(3) + self.to_icrf * x.fixed_rows::<3>(3),
        })
    }
}

/// Cubic Hermite interpolation of position and velocity between two samples (the first
/// sample's state when they coincide).
fn hermite(
    (t0, r0, v0): (f64, &Vector3<f64>, &Vector3<f64>),
    (t1, r1, v1): (f64, &Vector3<f64>, &Vector3<f64>),
    t: f64,
) -> (Vector3<f64>, Vector3<f64>) {
    let h = t1 - t0;
    if h <= 0.0 {
        return (*r0, *v0);
    }
    let s = ((t - t0) / h).clamp(0.0, 1.0);
    let (s2, s3) = (s * s, s * s * s);
    let r = r0 * (2.0 * s3 - 3.0 * s2 + 1.0)
        + v0 * (h * (s3 - 2.0 * s2 + s))
        + r1 * (-2.0 * s3 + 3.0 * s2)
        + v1 * (h * (s3 - s2));
    let v = (r0 - r1) * ((6.0 * s2 - 6.0 * s) / h)
        + v0 * (3.0 * s2 - 4.0 * s + 1.0)
        + v1 * (3.0 * s2 - 2.0 * s);
    (r, v)
}

/// A receiver's heliocentric ICRF state at `tdb_s` (module docs).
///
/// # Errors
/// Ephemeris and Earth-orientation failures.
pub fn receiver_state_helio(
    geometry: &AssetGeometry,
    eph: &dyn Ephemeris,
    tdb_s: f64,
) -> Result<HelioState, DopplerError> {
    let around_mars = |x: Vector6<f64>| -> Result<HelioState, DopplerError> {
        let mars = eph.state_icrf(Planet::Mars, tdb_s)?;
        let s = mars + x;
        Ok(HelioState {
            r_m: s.fixed_rows::<3>(0).into(),
            v_m_s: s.fixed_rows::<3>(3).into(),
        })
    };
    match geometry {
        AssetGeometry::Orbiter(o) => around_mars(o.state_icrf(tdb_s)),
        AssetGeometry::Flyby { conic, .. } => around_mars(conic.state_icrf(tdb_s)),
        AssetGeometry::Station { station, .. } => {
            let e = eph.state_icrf(Planet::Earth, tdb_s)?;
            let r_itrf = earth::geodetic_to_itrf(
                station.lat_deg.to_radians(),
                station.lon_deg.to_radians(),
                station.height_m,
            );
            let m = earth::itrf_to_icrf(tdb_s)?;
            let geo = m * r_itrf;
            let omega = m * Vector3::z() * EARTH_ROTATION_RATE_RAD_S;
            Ok(HelioState {
                r_m: e.fixed_rows::<3>(0) + geo,
                v_m_s: e.fixed_rows::<3>(3) + omega.cross(&geo),
            })
        }
    }
}

/// One signal path: emitted by the lander at `t_s`, received at `t_s + light_time_s`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OneWay {
    /// Emission time, s since entry.
    pub t_s: f64,
    /// Light time τ, s.
    pub light_time_s: f64,
    /// Unit vector from the emission point to the reception point.
    pub n_hat: Vector3<f64>,
    /// Transmitter (lander) heliocentric velocity at emission, m/s.
    pub v_tx_m_s: Vector3<f64>,
    /// Receiver heliocentric velocity at reception, m/s.
    pub v_rx_m_s: Vector3<f64>,
}

impl OneWay {
    /// f_r / f_t − 1 (module docs: (n̂·v_t − n̂·v_r)/(c − n̂·v_t)).
    pub fn fractional_shift(&self) -> f64 {
        fractional_shift(&self.n_hat, &self.v_tx_m_s, &self.v_rx_m_s)
    }

    /// Δf = f_r − f_t for the carrier `carrier_hz`, Hz (positive = approaching).
    pub fn shift_hz(&self, carrier_hz: f64) -> f64 {
        carrier_hz * self.fractional_shift()
    }
}

/// f_r / f_t − 1 = (n̂·v_t − n̂·v_r)/(c − n̂·v_t) for a signal along the unit vector `n_hat`
/// from a transmitter with velocity `v_tx` to a receiver with velocity `v_rx` (m/s).
pub fn fractional_shift(n_hat: &Vector3<f64>, v_tx: &Vector3<f64>, v_rx: &Vector3<f64>) -> f64 {
    let nt = n_hat.dot(v_tx);
    (nt - n_hat.dot(v_rx)) / (SPEED_OF_LIGHT_M_S - nt)
}

/// The path from the lander at `t_s` to the receiver `geometry` (forward light time).
///
/// # Errors
/// [`DopplerError`].
pub fn one_way(
    lander: &LanderEmitter<'_>,
    geometry: &AssetGeometry,
    eph: &dyn Ephemeris,
    t_s: f64,
) -> Result<OneWay, DopplerError> {
    let tx = lander.state_helio(eph, t_s)?;
    let t_emit = lander.entry_tdb_s() + t_s;
    forward_light_time(&tx, (t_s, t_emit), 0.0, |tdb| {
        receiver_state_helio(geometry, eph, tdb)
    })
}

/// The forward light time from the transmitter state `tx` emitted at `t_emit_tdb_s` (`t_s`
/// since entry) to the receiver whose heliocentric state at a TDB epoch is `rx_at`: c τ =
/// |r_r(t + τ) − r_t(t)| by fixed-point iteration from `tau_s` to [`LIGHT_TIME_TOL_S`] (each
/// step gains a factor |v_r|/c ≈ 1e-4).
fn forward_light_time(
    tx: &HelioState,
    (t_s, t_emit_tdb_s): (f64, f64),
    mut tau_s: f64,
    rx_at: impl Fn(f64) -> Result<HelioState, DopplerError>,
) -> Result<OneWay, DopplerError> {
    let mut last_change = f64::INFINITY;
    for _ in 0..LIGHT_TIME_MAX_ITER {
        let rx = rx_at(t_emit_tdb_s + tau_s)?;
        let los = rx.r_m - tx.r_m;
        let next = los.norm() / SPEED_OF_LIGHT_M_S;
        let change = next - tau_s;
        tau_s = next;
        // Converged, or stopped shrinking at the rounding floor (a contraction's changes fall
        // by ~v/c each step, so this never ends an iteration that is still converging).
        let at_floor = change.abs() < LIGHT_TIME_FLOOR_S && change.abs() >= last_change.abs();
        last_change = change;
        if change.abs() < LIGHT_TIME_TOL_S || at_floor {
            return Ok(OneWay {
                t_s,
                light_time_s: tau_s,
                n_hat: los.normalize(),
                v_tx_m_s: tx.v_m_s,
                v_rx_m_s: rx.v_m_s,
            });
        }
    }
    Err(DopplerError::LightTime { t_s })
}

/// Δf (Hz) at the receiver `geometry` of the lander's carrier emitted at each of `times_s`.
///
/// # Errors
/// [`DopplerError`].
pub fn shifts_hz(
    lander: &LanderEmitter<'_>,
    geometry: &AssetGeometry,
    eph: &dyn Ephemeris,
    carrier_hz: f64,
    times_s: &[f64],
) -> Result<Vec<f64>, DopplerError> {
    times_s
        .iter()
        .map(|&t| Ok(one_way(lander, geometry, eph, t)?.shift_hz(carrier_hz)))
        .collect()
}

/// A receiver's heliocentric states tabulated on a uniform TDB grid, for evaluating many
/// signal paths to the same receiver (the `link mc` cases): cubic Hermite interpolation of the
/// exact states ([`receiver_state_helio`]) at the nodes, the exact state outside the table.
///
/// Interpolation error: a cubic Hermite piece of width h has position error ≤ h⁴ max|r⁗|/384
/// and velocity error ≲ h³ max|r⁗|/72. For an Earth station the largest fourth derivative is
/// the rotation's ω⁴ R ≈ (7.29e-5 rad/s)⁴ · 6.4e6 m ≈ 1.8e-10 m/s⁴ (the Earth's orbit
/// contributes 1e-20), so at h = [`RECEIVER_TABLE_STEP_S`] = 10 s: ≤ 5e-9 m and ≲ 3e-9 m/s,
/// 4e-9 Hz at 401.6 MHz; f64 rounding of heliocentric positions (1.5e11 m) adds ~2e-5 m and
/// ~4e-6 m/s to the interpolated velocity (5e-6 Hz).
#[derive(Debug, Clone)]
pub struct ReceiverTable {
    geometry: AssetGeometry,
    t0_tdb_s: f64,
    step_s: f64,
    nodes: Vec<HelioState>,
}

/// Node spacing of a [`ReceiverTable`], s.
pub const RECEIVER_TABLE_STEP_S: f64 = 10.0;

impl ReceiverTable {
    /// The states of `geometry` every [`RECEIVER_TABLE_STEP_S`] over [`t0_tdb_s`, `t1_tdb_s`]
    /// (TDB s past J2000; at least two nodes).
    ///
    /// # Errors
    /// Ephemeris and Earth-orientation failures at a node.
    pub fn new(
        geometry: &AssetGeometry,
        eph: &dyn Ephemeris,
        t0_tdb_s: f64,
        t1_tdb_s: f64,
    ) -> Result<Self, DopplerError> {
        let step_s = RECEIVER_TABLE_STEP_S;
        let n = (((t1_tdb_s - t0_tdb_s) / step_s).ceil().max(1.0) as usize) + 1;
        let nodes = (0..n)
            .map(|k| receiver_state_helio(geometry, eph, t0_tdb_s + step_s * k as f64))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Self {
            geometry: geometry.clone(),
            t0_tdb_s,
            step_s,
            nodes,
        })
    }

    /// The receiver's heliocentric state at `tdb_s`: interpolated inside the table, exact
    /// outside.
    ///
    /// # Errors
    /// Outside the table: ephemeris and Earth-orientation failures.
    pub fn state(&self, eph: &dyn Ephemeris, tdb_s: f64) -> Result<HelioState, DopplerError> {
        let x = (tdb_s - self.t0_tdb_s) / self.step_s;
        let last = self.nodes.len() - 1;
        if !(x >= 0.0 && x <= last as f64) {
            return receiver_state_helio(&self.geometry, eph, tdb_s);
        }
        let i = (x.floor() as usize).min(last - 1);
        let (a, b) = (&self.nodes[i], &self.nodes[i + 1]);
        let t0 = self.t0_tdb_s + self.step_s * i as f64;
        // Hermite in the time offset from the first node (full TDB seconds would lose digits).
        let (r_m, v_m_s) = hermite(
            (0.0, &a.r_m, &a.v_m_s),
            (self.step_s, &b.r_m, &b.v_m_s),
            tdb_s - t0,
        );
        Ok(HelioState { r_m, v_m_s })
    }
}

/// The path from a transmitter at heliocentric state `tx` emitting at `t_emit_tdb_s` to the
/// tabulated receiver `rx`: the forward light time by the same fixed-point iteration as
/// [`one_way`] (to 1e-11 s), started from `tau_guess_s` (e.g. a reference trajectory's light
/// time at that time: each step gains a factor |v_r|/c ≈ 1e-4, so two or three steps).
/// `times` = (`t_s`, `t_emit_tdb_s`): the emission time since entry that the result carries,
/// and as a TDB epoch.
///
/// # Errors
/// [`DopplerError::LightTime`]; the receiver's failures outside its table.
pub fn one_way_tabulated(
    tx: &HelioState,
    rx: &ReceiverTable,
    eph: &dyn Ephemeris,
    times: (f64, f64),
    tau_guess_s: f64,
) -> Result<OneWay, DopplerError> {
    forward_light_time(tx, times, tau_guess_s, |tdb| rx.state(eph, tdb))
}

/// One asset's Doppler values at the events (module docs, "Products"), Hz.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct DopplerEvents {
    /// Nominal Δf at entry.
    pub at_entry_hz: f64,
    /// Nominal Δf at parachute deploy.
    pub at_parachute_hz: f64,
    /// Nominal Δf at touchdown.
    pub at_touchdown_hz: f64,
    /// Nominal Δf(touchdown) − Δf(entry).
    pub net_shift_entry_to_td_hz: f64,
    /// Nominal − no-chute at deploy + w.
    pub no_chute_difference_after_deploy_hz: f64,
    /// Jump of nominal − no-chute across deploy: D(t_chute + w) − D(t_chute − w).
    pub chute_jump_vs_no_chute_hz: f64,
    /// Nominal − no-chute at the nominal touchdown.
    pub no_chute_difference_at_td_hz: f64,
}

/// One asset's Doppler predicts.
#[derive(Debug, Clone, PartialEq)]
pub struct AssetDoppler {
    /// Asset name.
    pub name: String,
    /// Asset kind.
    pub kind: AssetKind,
    /// Nominal Δf on the timeline grid, Hz.
    pub nominal_hz: Vec<f64>,
    /// No-chute reference Δf on the timeline grid, Hz.
    pub no_chute_hz: Vec<f64>,
    /// Nominal one-way light time on the grid, s.
    pub light_time_s: Vec<f64>,
    /// Values at the events.
    pub events: DopplerEvents,
}

impl AssetDoppler {
    /// D(t) = nominal − no-chute on the grid, Hz (Fig. 19's reference curve).
    pub fn no_chute_difference_hz(&self) -> Vec<f64> {
        self.nominal_hz
            .iter()
            .zip(&self.no_chute_hz)
            .map(|(n, r)| n - r)
            .collect()
    }
}

/// The Doppler predicts of a design.
#[derive(Debug, Clone)]
pub struct DopplerDesign {
    /// Carrier, Hz.
    pub carrier_hz: f64,
    /// Jump half-window w, s.
    pub jump_window_s: f64,
    /// The no-chute reference trajectory.
    pub no_chute: EdlTrajectory,
    /// Timeline grid (emission time, s since entry).
    pub times_s: Vec<f64>,
    /// Per asset, in the design's asset order.
    pub assets: Vec<AssetDoppler>,
}

/// One asset's row of summary.json `results.doppler`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct DopplerRow {
    /// Asset name.
    pub name: String,
    /// The values at the events, Hz.
    #[serde(flatten)]
    pub events: DopplerEvents,
}

/// summary.json `results.doppler`: the Earth stations (`stations`, the contract) and
/// the Mars relays (`relays`), in the design's asset order.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct DopplerSummary {
    /// Carrier, Hz.
    pub carrier_hz: f64,
    /// Jump half-window w, s.
    pub jump_window_s: f64,
    /// No-chute reference impact, s since entry.
    pub no_chute_impact_s: f64,
    /// No-chute reference impact speed (planet-relative), m/s.
    pub no_chute_impact_speed_m_s: f64,
    /// Earth stations.
    pub stations: Vec<DopplerRow>,
    /// Orbiters and flybys.
    pub relays: Vec<DopplerRow>,
}

impl DopplerSummary {
    /// The report line: per Earth station the net shift entry → touchdown and the deploy jump
    /// against the no-chute reference, and the reference's impact.
    pub fn report_line(&self) -> String {
        let stations: Vec<String> = self
            .stations
            .iter()
            .map(|r| {
                format!(
                    "{} net entry->TD {:+.0} Hz, chute jump vs no-chute {:+.0} Hz",
                    r.name, r.events.net_shift_entry_to_td_hz, r.events.chute_jump_vs_no_chute_hz
                )
            })
            .collect();
        format!(
            "Doppler {:.3} MHz [Figs. 17-19]: {}; no-chute reference hits the ground at E+{:.1} s, {:.0} m/s",
            self.carrier_hz / 1e6,
            stations.join("; "),
            self.no_chute_impact_s,
            self.no_chute_impact_speed_m_s
        )
    }
}

impl DopplerDesign {
    /// The summary.json `results.doppler` block.
    pub fn summary(&self) -> DopplerSummary {
        let rows = |station: bool| {
            self.assets
                .iter()
                .filter(|a| (a.kind == AssetKind::Station) == station)
                .map(|a| DopplerRow {
                    name: a.name.clone(),
                    events: a.events,
                })
                .collect()
        };
        DopplerSummary {
            carrier_hz: self.carrier_hz,
            jump_window_s: self.jump_window_s,
            no_chute_impact_s: self.no_chute.events.touchdown_s,
            no_chute_impact_speed_m_s: self.no_chute.touchdown_speed_m_s,
            stations: rows(true),
            relays: rows(false),
        }
    }
}

/// What the predicts are made from.
#[derive(Clone, Copy)]
pub struct DopplerInputs<'a> {
    /// Ephemeris.
    pub eph: &'a dyn Ephemeris,
    /// Entry epoch, TDB s past J2000.
    pub entry_tdb_s: f64,
    /// The nominal trajectory.
    pub nominal: &'a EdlTrajectory,
    /// The no-chute reference.
    pub no_chute: &'a EdlTrajectory,
}

/// The Doppler predicts of `assets` on `times_s` (module docs, "Products").
///
/// # Errors
/// [`DopplerError`].
pub fn design_doppler(
    cfg: &DopplerConfig,
    inputs: DopplerInputs<'_>,
    assets: &[&RelayAsset],
    times_s: &[f64],
) -> Result<DopplerDesign, DopplerError> {
    let (eph, entry) = (inputs.eph, inputs.entry_tdb_s);
    let nom = LanderEmitter::new(inputs.nominal, entry);
    let refr = LanderEmitter::new(inputs.no_chute, entry);
    let f = cfg.carrier_hz;
    let ev = inputs.nominal.events;
    let (tc, td, w) = (ev.parachute_s, ev.touchdown_s, cfg.jump_window_s);
    let per_asset = assets
        .par_iter()
        .map(|a| -> Result<AssetDoppler, DopplerError> {
            let g = &a.geometry;
            let paths: Vec<OneWay> = times_s
                .iter()
                .map(|&t| one_way(&nom, g, eph, t))
                .collect::<Result<_, _>>()?;
            let nominal_at =
                |t: f64| Ok::<f64, DopplerError>(one_way(&nom, g, eph, t)?.shift_hz(f));
            let diff_at = |t: f64| {
                Ok::<f64, DopplerError>(nominal_at(t)? - one_way(&refr, g, eph, t)?.shift_hz(f))
            };
            let (at_entry, at_td) = (nominal_at(0.0)?, nominal_at(td)?);
            let after = diff_at(tc + w)?;
            let events = DopplerEvents {
                at_entry_hz: at_entry,
                at_parachute_hz: nominal_at(tc)?,
                at_touchdown_hz: at_td,
                net_shift_entry_to_td_hz: at_td - at_entry,
                no_chute_difference_after_deploy_hz: after,
                chute_jump_vs_no_chute_hz: after - diff_at(tc - w)?,
                no_chute_difference_at_td_hz: diff_at(td)?,
            };
            Ok(AssetDoppler {
                name: a.name.clone(),
                kind: a.kind,
                nominal_hz: paths.iter().map(|p| p.shift_hz(f)).collect(),
                no_chute_hz: shifts_hz(&refr, g, eph, f, times_s)?,
                light_time_s: paths.iter().map(|p| p.light_time_s).collect(),
                events,
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(DopplerDesign {
        carrier_hz: f,
        jump_window_s: w,
        no_chute: inputs.no_chute.clone(),
        times_s: times_s.to_vec(),
        assets: per_asset,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Hand case: a receiver receding at 10 km/s along the line of sight from a transmitter at
    /// rest: f_r/f_t − 1 = −v/c exactly (−3.3356409519815205e-5); the transmitter approaching
    /// at 10 km/s toward a receiver at rest: 1/(1 − v/c) − 1 = v/(c − v); motion across the
    /// line of sight: no first-order shift (exactly 0 in this classical formula).
    #[test]
    fn hand_case_known_velocities() {
        let c = SPEED_OF_LIGHT_M_S;
        let n = Vector3::x();
        let v = 1.0e4;
        let recede = fractional_shift(&n, &Vector3::zeros(), &Vector3::new(v, 0.0, 0.0));
        println!(
            "receding receiver: expected {:.16e} got {recede:.16e}",
            -v / c
        );
        assert!((recede + v / c).abs() < 1e-20);
        let approach = fractional_shift(&n, &Vector3::new(v, 0.0, 0.0), &Vector3::zeros());
        println!(
            "approaching transmitter: expected {:.16e} got {approach:.16e}",
            v / (c - v)
        );
        assert!((approach - v / (c - v)).abs() < 1e-20);
        let f = 401.586e6 * approach;
        println!("at 401.586 MHz: {f:.4} Hz (expected +13395.9139 Hz, positive = approaching)");
        assert!((f - 13_395.913_9).abs() < 1e-3);
        let across = fractional_shift(&n, &Vector3::new(0.0, v, 0.0), &Vector3::new(0.0, 0.0, v));
        assert_eq!(across, 0.0);
    }

    /// The Hermite join reproduces the sample states at the nodes and a uniformly accelerated
    /// motion exactly between them (truth: r = r0 + v0 t + a t²/2 is cubic).
    #[test]
    fn hermite_exact_for_constant_acceleration() {
        let a = Vector3::new(-30.0, 4.0, 1.0);
        let (r0, v0) = (
            Vector3::new(1.0e6, 2.0e5, 0.0),
            Vector3::new(-5000.0, 300.0, 10.0),
        );
        let at = |t: f64| (r0 + v0 * t + a * (0.5 * t * t), v0 + a * t);
        let (r1, v1) = at(1.0);
        let (r, v) = hermite((0.0, &r0, &v0), (1.0, &r1, &v1), 0.3);
        let (re, ve) = at(0.3);
        assert!((r - re).norm() < 1e-8 && (v - ve).norm() < 1e-9);
    }
}
