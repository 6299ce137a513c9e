//! Entry loads of a flight: peak deceleration, peak dynamic pressure, peak stagnation-point
//! heat rate and the integrated heat load, measured on the dense output of the Cartesian
//! equations of motion ([`crate::eom::CartesianEom`]).
//!
//! # Model
//!
//! At a state (r, v) of the flight, with the atmosphere-relative velocity v_rel = v − ω × r
//! (co-rotating atmosphere), V = |v_rel|, h = |r| − R and ρ = ρ(h):
//!
//! ```text
//!   dynamic pressure    q  = ½ ρ V²                                   (Pa)
//!   deceleration        a  = |a_aero| / g0 = (q/β) √(1 + (L/D)²) / g0  (Earth g, g0 = 9.80665 m/s²)
//!   heat rate           q̇  = k √(ρ / r_n) V³                          (W/m², reported in W/cm²)
//!   heat load           Q  = ∫ q̇ dt                                   (J/m², reported in J/cm²)
//! ```
//!
//! * a is the magnitude of the aerodynamic acceleration of [`CartesianEom::aero_acceleration`]:
//!   drag D = ρV²/(2β) along −v̂_rel plus lift D·(L/D) perpendicular to it (Albert & Schaub
//!   Eq. 13), so |a_aero| = D √(1 + (L/D)²) — and just D when the lift direction is undefined
//!   (vertical flight), exactly as the equations of motion apply it. g0 is the standard
//!   gravity of the CGPM (1901), the unit entry loads are quoted in.
//! * q̇ is the Sutton–Graves stagnation-point convective heat rate (K. Sutton and R. A. Graves,
//!   "A General Stagnation-Point Convective-Heating Equation for Arbitrary Gas Mixtures",
//!   NASA TR R-376, 1971), cold wall, with r_n the vehicle's nose radius (a vehicle input).
//!   The constant k depends only on the gas mixture; for Mars (CO₂/N₂) the value used here is
//!   [`SUTTON_GRAVES_K_MARS`] = 1.9027e-4 kg^0.5/m (SI: ρ in kg/m³, r_n in m, V in m/s, q̇ in
//!   W/m²), the value commonly quoted from that report for Mars entry. It could not be checked
//!   against the report itself here; AMAT (Girija et al. 2021, `vehicle.py`, qStagConvective)
//!   uses 1.8980e-4 for Mars, 0.25 % lower — that spread is the constant's uncertainty at this
//!   level. Radiative heating is not modelled (small at Mars entry speeds below ~7 km/s).
//!
//! # Numerics
//!
//! [`LoadsMeter::observe`] takes each accepted step's [`DenseSegment`] (the 4th-order continuous
//! extension of Dormand–Prince) and samples the loads at the step's end (the start is the
//! previous step's end, reused). [`LoadsMeter::observe_recorded`] is the fast path: the flight
//! is integrated with [`RecordingEom`], which keeps the flight conditions (altitude, ρ, V,
//! whether lift acted) of its latest evaluation; after a whole accepted step that evaluation
//! was the FSAL stage at the step's end, so the end sample costs a few multiplications and
//! no atmosphere lookup (measured on `target mc`, one thread, against the binary without loads: +7.1 % instructions per
//! trial under callgrind, +3.7 % user time, the median of six paired runs of 2000 trials; the
//! plain path cost +15 % per flight).
//! The plain path evaluates the dense output and the density at the step end. Either way the
//! first sample of an integration and the end of a step cut by a terminal event are evaluated
//! directly. Nothing is allocated per step.
//! Steps with zero density at both ends are skipped: between two periapsis events a
//! step's radius is monotonic, so a step whose both ends are above a zero-density top is
//! entirely in vacuum.
//!
//! * **Heat load**: Simpson's rule for irregular spacing on each pair of consecutive steps (the
//!   parabola through three step-end samples), the trapezoid rule for a step left over or next
//!   to one more than twice as long or short. Measured: 2e-6 relative to a 4096-point-per-step
//!   resampling of the dense output (unit test, exponential atmosphere, 12° entry) and ≤ 5e-5
//!   relative to the analytic Allen–Eggers heat load (validation test, limited there by the
//!   residual curvature of its flat planet). On a log-linear table the density has a slope
//!   kink at each node, which lowers the rule's order locally.
//! * **Peaks**: the largest step-end sample brackets the peak between its neighbouring samples
//!   (the steps either side of it, at most two segments, kept by value while the load rises);
//!   [`LoadsMeter::finish`] refines it by golden-section search on the dense output inside the
//!   bracket to [`PEAK_TIME_TOL_S`] in time. Near a smooth peak the value's error is second
//!   order in the time error (f(t*) − f(t) ≈ ½|f''|(t − t*)²): measured within 1e-7 of the
//!   maximum of a 4096-point-per-step resampling, peak time within [`PEAK_TIME_TOL_S`]. A
//!   peak at a kink (a table node) or at the end of the flight (impact while still
//!   decelerating) is found there. With one vehicle the deceleration is q·√(1 + (L/D)²)/(β g0),
//!   so it peaks with q and shares its refinement; once a second vehicle flies (a phase
//!   change) it is tracked on its own.
//!
//! A flight may be made of several integrations (a skip, parachute phases with another
//! vehicle): pass each integration's segments with the equations of motion that flew them.
//! The peaks and the heat load then cover the whole flight.

mod stats;

pub use stats::LoadsStats;

use nalgebra::{Vector3, Vector6};
use serde::{Deserialize, Serialize};

use crate::eom::{CartesianEom, Conditions, EomError, RecordingEom};
use crate::frames::CartesianState;
use crate::integrator::DenseSegment;
use crate::trajectory::{Landing, Tolerances, TrajectoryError, fly_to_surface_with};
use crate::vehicle::Vehicle;

/// Standard gravity g0, m/s² (the unit of deceleration loads).
pub const STANDARD_GRAVITY_M_S2: f64 = 9.80665;

/// Sutton–Graves constant k for a Mars (CO₂/N₂) atmosphere, kg^0.5/m (SI units; see the
/// module docs for the source and its uncertainty).
pub const SUTTON_GRAVES_K_MARS: f64 = 1.9027e-4;

/// Time tolerance of the golden-section refinement of a peak, s.
pub const PEAK_TIME_TOL_S: f64 = 1e-3;

/// Square metres per square centimetre (W/m² → W/cm², J/m² → J/cm²).
const CM2_PER_M2: f64 = 1e4;

/// The vehicle's stagnation-point heating: Sutton–Graves with a nose radius.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Heating {
    /// Nose radius r_n, m.
    pub nose_radius_m: f64,
    /// Sutton–Graves constant k, kg^0.5/m.
    pub k_sutton_graves: f64,
}

impl Heating {
    /// Sutton–Graves for Mars ([`SUTTON_GRAVES_K_MARS`]) with nose radius `nose_radius_m`.
    pub fn mars(nose_radius_m: f64) -> Self {
        Self {
            nose_radius_m,
            k_sutton_graves: SUTTON_GRAVES_K_MARS,
        }
    }

    /// Stagnation-point heat rate k √(ρ/r_n) V³, W/m².
    #[inline]
    pub fn heat_rate_w_m2(&self, rho_kg_m3: f64, speed_m_s: f64) -> f64 {
        self.k_sutton_graves
            * (rho_kg_m3 / self.nose_radius_m).sqrt()
            * speed_m_s
            * speed_m_s
            * speed_m_s
    }
}

/// The loads at one instant of a flight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadSample {
    /// Time, s.
    pub t_s: f64,
    /// Altitude above the reference sphere, m.
    pub altitude_m: f64,
    /// Density, kg/m³.
    pub rho_kg_m3: f64,
    /// Aerodynamic deceleration, Earth g.
    pub deceleration_g: f64,
    /// Dynamic pressure ½ρV², Pa.
    pub dynamic_pressure_pa: f64,
    /// Sutton–Graves stagnation-point heat rate, W/m².
    pub heat_rate_w_m2: f64,
}

impl LoadSample {
    /// No load: zero density at time `t_s` and altitude `altitude_m`.
    fn vacuum(t_s: f64, altitude_m: f64) -> Self {
        Self {
            t_s,
            altitude_m,
            rho_kg_m3: 0.0,
            deceleration_g: 0.0,
            dynamic_pressure_pa: 0.0,
            heat_rate_w_m2: 0.0,
        }
    }
}

/// The loads at time `t_s` and inertial state `y` of a flight with equations `eom`.
///
/// # Errors
/// The atmosphere's error for the altitude of `y`.
#[inline]
pub fn sample(
    eom: &CartesianEom<'_>,
    heating: &Heating,
    t_s: f64,
    y: &Vector6<f64>,
) -> Result<LoadSample, EomError> {
    sample_boxed(eom, heating, t_s, y).map_err(|e| *e)
}

/// [`sample`] with a boxed error: a small `Result` for the per-step hot path.
#[inline]
fn sample_boxed(
    eom: &CartesianEom<'_>,
    heating: &Heating,
    t_s: f64,
    y: &Vector6<f64>,
) -> Result<LoadSample, Box<EomError>> {
    let r = Vector3::new(y[0], y[1], y[2]);
    let altitude_m = r.norm() - eom.body.radius_m;
    let rho = eom
        .atmosphere
        .density_kg_m3(altitude_m)
        .map_err(|source| Box::new(EomError::Atmosphere { altitude_m, source }))?;
    if rho == 0.0 {
        return Ok(LoadSample::vacuum(t_s, altitude_m));
    }
    let v_rel = relative_velocity(eom, y);
    let speed2 = v_rel.norm_squared();
    let q = 0.5 * rho * speed2;
    Ok(LoadSample {
        t_s,
        altitude_m,
        rho_kg_m3: rho,
        deceleration_g: q / eom.vehicle.beta_kg_m2 * lift_factor(&eom.vehicle, &v_rel, &r)
            / STANDARD_GRAVITY_M_S2,
        dynamic_pressure_pa: q,
        heat_rate_w_m2: heating.heat_rate_w_m2(rho, speed2.sqrt()),
    })
}

/// The loads at time `t_s` from the flight conditions `c` of an evaluation of the equations
/// `eom` ([`RecordingEom::latest`]): the same formulas as [`sample`], no atmosphere lookup.
#[inline]
fn sample_from_conditions(
    eom: &CartesianEom<'_>,
    heating: &Heating,
    t_s: f64,
    c: &Conditions,
) -> LoadSample {
    if c.rho_kg_m3 == 0.0 {
        return LoadSample::vacuum(t_s, c.altitude_m);
    }
    let v = c.speed_m_s;
    let q = 0.5 * c.rho_kg_m3 * (v * v);
    let lift = if c.lift_applied {
        let ld = eom.vehicle.lift_to_drag;
        (1.0 + ld * ld).sqrt()
    } else {
        1.0
    };
    LoadSample {
        t_s,
        altitude_m: c.altitude_m,
        rho_kg_m3: c.rho_kg_m3,
        deceleration_g: q / eom.vehicle.beta_kg_m2 * lift / STANDARD_GRAVITY_M_S2,
        dynamic_pressure_pa: q,
        heat_rate_w_m2: heating.heat_rate_w_m2(c.rho_kg_m3, v),
    }
}

/// The atmosphere-relative velocity v − ω × r of state `y` (co-rotating atmosphere).
#[inline]
fn relative_velocity(eom: &CartesianEom<'_>, y: &Vector6<f64>) -> Vector3<f64> {
    let w = eom.body.rotation_rate_rad_s();
    Vector3::new(y[3] + w * y[1], y[4] - w * y[0], y[5])
}

/// |a_aero| / D: √(1 + (L/D)²) when the equations of motion apply lift (L/D ≠ 0 and a defined
/// lift direction, v_rel × r ≠ 0), else 1.
#[inline]
fn lift_factor(vehicle: &Vehicle, v_rel: &Vector3<f64>, r: &Vector3<f64>) -> f64 {
    let ld = vehicle.lift_to_drag;
    if ld != 0.0 && v_rel.cross(r).norm_squared() > 0.0 {
        (1.0 + ld * ld).sqrt()
    } else {
        1.0
    }
}

/// The loads of a whole flight (`summary.json` keys; units in the names). Peak times are on
/// the flight's time axis; with no atmosphere met, every value is 0 and every time NaN.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FlightLoads {
    /// Peak aerodynamic deceleration, Earth g.
    pub peak_deceleration_g: f64,
    /// Time of the peak deceleration, s.
    pub peak_deceleration_time_s: f64,
    /// Altitude of the peak deceleration, km.
    pub peak_deceleration_altitude_km: f64,
    /// Peak dynamic pressure, Pa.
    pub peak_dynamic_pressure_pa: f64,
    /// Time of the peak dynamic pressure, s.
    pub peak_dynamic_pressure_time_s: f64,
    /// Peak Sutton–Graves stagnation-point heat rate, W/cm².
    pub peak_heat_rate_w_cm2: f64,
    /// Time of the peak heat rate, s.
    pub peak_heat_rate_time_s: f64,
    /// Integrated stagnation-point heat load ∫q̇ dt, J/cm².
    pub heat_load_j_cm2: f64,
}

impl FlightLoads {
    /// The fields as (quantity, unit), in declaration order: each field, and its column in
    /// the CSVs, is named `quantity_unit` (the `summary.json` key).
    pub const COLUMNS: [(&'static str, &'static str); 8] = [
        ("peak_deceleration", "g"),
        ("peak_deceleration_time", "s"),
        ("peak_deceleration_altitude", "km"),
        ("peak_dynamic_pressure", "pa"),
        ("peak_dynamic_pressure_time", "s"),
        ("peak_heat_rate", "w_cm2"),
        ("peak_heat_rate_time", "s"),
        ("heat_load", "j_cm2"),
    ];

    /// The values in [`Self::COLUMNS`] order.
    pub fn values(&self) -> [f64; 8] {
        [
            self.peak_deceleration_g,
            self.peak_deceleration_time_s,
            self.peak_deceleration_altitude_km,
            self.peak_dynamic_pressure_pa,
            self.peak_dynamic_pressure_time_s,
            self.peak_heat_rate_w_cm2,
            self.peak_heat_rate_time_s,
            self.heat_load_j_cm2,
        ]
    }

    /// Every value NaN: the loads of a flight that did not come down (a miss), so that a table
    /// of flights keeps one shape (NaN is written as null in JSON, empty in CSV).
    pub const UNAVAILABLE: Self = Self {
        peak_deceleration_g: f64::NAN,
        peak_deceleration_time_s: f64::NAN,
        peak_deceleration_altitude_km: f64::NAN,
        peak_dynamic_pressure_pa: f64::NAN,
        peak_dynamic_pressure_time_s: f64::NAN,
        peak_heat_rate_w_cm2: f64::NAN,
        peak_heat_rate_time_s: f64::NAN,
        heat_load_j_cm2: f64::NAN,
    };
}

/// The three peaked quantities.
#[derive(Debug, Clone, Copy)]
enum Quantity {
    Deceleration,
    DynamicPressure,
    HeatRate,
}

impl Quantity {
    #[inline]
    fn of(self, s: &LoadSample) -> f64 {
        match self {
            Quantity::Deceleration => s.deceleration_g,
            Quantity::DynamicPressure => s.dynamic_pressure_pa,
            Quantity::HeatRate => s.heat_rate_w_m2,
        }
    }
}

/// A step of the flight as the refinement needs it: its dense output and its equations.
#[derive(Debug, Clone, Copy)]
struct Piece<'a> {
    seg: DenseSegment<6>,
    eom: CartesianEom<'a>,
}

/// The step being observed, copied into a [`Piece`] only when a bracket needs it.
#[derive(Debug, Clone, Copy)]
struct Current<'s, 'a> {
    seg: &'s DenseSegment<6>,
    eom: &'s CartesianEom<'a>,
}

impl<'a> Current<'_, 'a> {
    fn piece(&self) -> Piece<'a> {
        Piece {
            seg: *self.seg,
            eom: *self.eom,
        }
    }
}

/// The largest sample of one quantity so far and the bracket around it.
#[derive(Debug, Clone, Copy)]
struct Peak<'a> {
    quantity: Quantity,
    best: Option<LoadSample>,
    /// Bracket [lo, hi] of the peak, s.
    lo: f64,
    hi: f64,
    /// The steps of the bracket (the second when it spans two).
    first: Option<Piece<'a>>,
    second: Option<Piece<'a>>,
    /// The best sample is the end of the latest step: its bracket (and the copy of its
    /// steps) waits for the next step. While a load rises, nothing is copied.
    rising: bool,
}

impl<'a> Peak<'a> {
    fn new(quantity: Quantity) -> Self {
        Self {
            quantity,
            best: None,
            lo: f64::NAN,
            hi: f64::NAN,
            first: None,
            second: None,
            rising: false,
        }
    }

    #[inline]
    fn beats(&self, s: &LoadSample) -> bool {
        let v = self.quantity.of(s);
        v > 0.0 && self.best.is_none_or(|b| v > self.quantity.of(&b))
    }

    /// Close a rising bracket at the end of step `prev` (the flight, a phase or the
    /// atmosphere ended there).
    fn settle(&mut self, prev: Option<&Piece<'a>>) {
        if self.rising {
            self.rising = false;
            self.set_bracket(prev, None);
        }
    }

    fn set_bracket(&mut self, first: Option<&Piece<'a>>, second: Option<&Piece<'a>>) {
        self.first = first.copied();
        self.second = second.copied();
        self.lo = first.map_or(f64::NAN, |p| p.seg.t_start());
        self.hi = second.or(first).map_or(f64::NAN, |p| p.seg.t_end());
    }

    /// A new step `piece` after `prev` (continuing it when `continues`), with samples at its
    /// start (new unless it continues: else it is `prev`'s end) and end.
    #[inline]
    fn step(
        &mut self,
        prev: Option<&Piece<'a>>,
        piece: &Current<'_, 'a>,
        s0: &LoadSample,
        s1: &LoadSample,
        continues: bool,
    ) {
        if !continues {
            self.settle(prev);
            if self.beats(s0) {
                self.best = Some(*s0);
                self.set_bracket(Some(&piece.piece()), None);
            }
        }
        if self.beats(s1) {
            self.best = Some(*s1);
            self.rising = true;
        } else if self.rising {
            // The peak is at prev's end: bracketed by prev and this step.
            self.rising = false;
            self.set_bracket(prev, Some(&piece.piece()));
        }
    }

    /// Whether `other`'s best sample and bracket are this peak's.
    fn same_bracket(&self, other: &Peak<'_>) -> bool {
        let t = |p: &Peak<'_>| p.best.map(|b| b.t_s);
        t(self).is_some() && t(self) == t(other) && self.lo == other.lo && self.hi == other.hi
    }

    /// The refined peak: golden-section search of the dense output over the bracket.
    fn refine(&self, heating: &Heating) -> Result<Option<LoadSample>, EomError> {
        let (Some(best), Some(first)) = (self.best, self.first) else {
            return Ok(None);
        };
        let at = |t: f64| -> Result<LoadSample, EomError> {
            let p = match self.second {
                Some(second) if t > first.seg.t_end() => second,
                _ => first,
            };
            sample(&p.eom, heating, t, &p.seg.eval(t))
        };
        let f = |s: &LoadSample| self.quantity.of(s);
        const INV_PHI: f64 = 0.618_033_988_749_894_9;
        let (mut a, mut b) = (self.lo, self.hi);
        let mut c = b - INV_PHI * (b - a);
        let mut d = a + INV_PHI * (b - a);
        let (mut sc, mut sd) = (at(c)?, at(d)?);
        let mut top = best;
        while b - a > PEAK_TIME_TOL_S {
            if f(&sc) >= f(&sd) {
                b = d;
                d = c;
                sd = sc;
                c = b - INV_PHI * (b - a);
                sc = at(c)?;
            } else {
                a = c;
                c = d;
                sc = sd;
                d = a + INV_PHI * (b - a);
                sd = at(d)?;
            }
        }
        for s in [sc, sd] {
            if f(&s) > f(&top) {
                top = s;
            }
        }
        Ok(Some(top))
    }
}

/// The heat load ∫q̇ dt from the step-end samples: Simpson's rule for irregular spacing on
/// each pair of consecutive steps (the parabola through three samples, exact for cubics on
/// equal steps), the trapezoid rule on a step left over or next to a step more than twice
/// as long or short (where the parabola's weights lose their positivity).
#[derive(Debug, Clone, Copy, Default)]
struct HeatLoad {
    total_j_m2: f64,
    /// The first step of a pair not yet integrated: (t0, q̇0, t1, q̇1).
    pending: Option<(f64, f64, f64, f64)>,
}

impl HeatLoad {
    /// The step from sample `a` to sample `b` (continuing the pending step, if any).
    fn push(&mut self, a: &LoadSample, b: &LoadSample) {
        let (t1, f1, t2, f2) = (a.t_s, a.heat_rate_w_m2, b.t_s, b.heat_rate_w_m2);
        match self.pending.take() {
            Some((t0, f0, tp, _)) if tp == t1 => {
                let (h0, h1) = (t1 - t0, t2 - t1);
                // h1/h0 = p/h0² and h0/h1 = p/h1² both in (0, 2], without a division (either
                // direction of integration).
                let p = h0 * h1;
                if p > 0.0 && p <= 2.0 * h0 * h0 && p <= 2.0 * h1 * h1 {
                    // (h0 + h1)/6 · [(2 − h1/h0) f0 + (h0 + h1)²/(h0 h1) f1 + (2 − h0/h1) f2],
                    // over the common denominator h0 h1.
                    let sum = h0 + h1;
                    self.total_j_m2 += sum / (6.0 * p)
                        * ((2.0 * h0 - h1) * h1 * f0 + sum * sum * f1 + (2.0 * h1 - h0) * h0 * f2);
                } else {
                    self.total_j_m2 += 0.5 * h0 * (f0 + f1);
                    self.pending = Some((t1, f1, t2, f2));
                }
            }
            Some((t0, f0, t1p, f1p)) => {
                self.total_j_m2 += 0.5 * (t1p - t0) * (f0 + f1p);
                self.pending = Some((t1, f1, t2, f2));
            }
            None => self.pending = Some((t1, f1, t2, f2)),
        }
    }

    /// Integrate a pending step by the trapezoid rule (the flight, or a phase, ended).
    fn close(&mut self) {
        if let Some((t0, f0, t1, f1)) = self.pending.take() {
            self.total_j_m2 += 0.5 * (t1 - t0) * (f0 + f1);
        }
    }
}

/// Accumulates the loads of a flight step by step (see the module docs); call
/// [`LoadsMeter::observe`] from the integrator's observer, then [`LoadsMeter::finish`].
///
/// ```text
/// let mut meter = LoadsMeter::new(Heating::mars(nose_radius_m));
/// let landing = fly_to_surface_with(&eom, t0, x0, t_limit, &tol, |seg| meter.observe(&eom, seg))?;
/// let loads = meter.finish()?;
/// ```
#[derive(Debug)]
pub struct LoadsMeter<'a> {
    heating: Heating,
    /// The first sampling error; later steps are ignored and [`LoadsMeter::finish`] returns it.
    error: Option<Box<EomError>>,
    /// The last step's end sample and the vehicle that flew it.
    last: Option<LoadSample>,
    last_vehicle: Option<Vehicle>,
    /// The last step, when it was in the atmosphere.
    prev: Option<Piece<'a>>,
    heat: HeatLoad,
    /// Deceleration, dynamic pressure and heat-rate peaks. With one vehicle the deceleration
    /// is q·√(1 + (L/D)²)/(β g0), peaking with q: its peak is tracked (from a copy of q's) only
    /// once a second vehicle flies (a phase change).
    peaks: [Peak<'a>; 3],
    /// The vehicle of the first step, while every step has been flown by it.
    vehicle: Option<Vehicle>,
    /// Two or more vehicles have flown.
    many_vehicles: bool,
}

impl<'a> LoadsMeter<'a> {
    /// A meter for a vehicle with stagnation-point heating `heating`.
    pub fn new(heating: Heating) -> Self {
        Self {
            heating,
            error: None,
            last: None,
            last_vehicle: None,
            prev: None,
            heat: HeatLoad::default(),
            peaks: [
                Peak::new(Quantity::Deceleration),
                Peak::new(Quantity::DynamicPressure),
                Peak::new(Quantity::HeatRate),
            ],
            vehicle: None,
            many_vehicles: false,
        }
    }

    /// Take one accepted step `seg` flown with `eom`. A sampling error (the atmosphere's, at
    /// an altitude the equations of motion met first unless another atmosphere flew the step)
    /// is kept for [`LoadsMeter::finish`].
    pub fn observe(&mut self, eom: &CartesianEom<'a>, seg: &DenseSegment<6>) {
        if self.error.is_none()
            && let Err(e) = self.take(eom, seg, None)
        {
            self.error = Some(e);
        }
    }

    /// [`Self::observe`] for a step flown by `rec` (the faster path: the step's end sample
    /// comes from the conditions `rec` recorded at the end of a whole step, see the module
    /// docs).
    pub fn observe_recorded(&mut self, rec: &RecordingEom<'_, 'a>, seg: &DenseSegment<6>) {
        let end = seg.is_whole().then(|| rec.latest());
        if self.error.is_none()
            && let Err(e) = self.take(rec.eom, seg, end)
        {
            self.error = Some(e);
        }
    }

    fn take(
        &mut self,
        eom: &CartesianEom<'a>,
        seg: &DenseSegment<6>,
        end: Option<Conditions>,
    ) -> Result<(), Box<EomError>> {
        let (t0, t1) = (seg.t_start(), seg.t_end());
        if t1 == t0 {
            return Ok(());
        }
        let continued = match self.last {
            Some(s) if s.t_s == t0 && self.last_vehicle == Some(eom.vehicle) => Some(s),
            _ => None,
        };
        let continues = continued.is_some();
        let s0 = match continued {
            Some(s) => s,
            None => {
                self.heat.close();
                self.note_vehicle(&eom.vehicle);
                self.last_vehicle = Some(eom.vehicle);
                sample_boxed(eom, &self.heating, t0, &seg.y_start())?
            }
        };
        let s1 = match end {
            Some(c) => sample_from_conditions(eom, &self.heating, t1, &c),
            None => sample_boxed(eom, &self.heating, t1, &seg.y_end())?,
        };
        self.last = Some(s1);
        if s0.rho_kg_m3 == 0.0 && s1.rho_kg_m3 == 0.0 {
            self.heat.close();
            let prev = self.prev.take();
            self.peaks.iter_mut().for_each(|p| p.settle(prev.as_ref()));
            return Ok(());
        }
        self.heat.push(&s0, &s1);
        let first = if self.many_vehicles { 0 } else { 1 };
        // Most steps: the flight continues, no peak is rising (no step kept) and none is
        // beaten; then Peak::step would change nothing.
        if continues && self.prev.is_none() && !self.peaks[first..].iter().any(|p| p.beats(&s1)) {
            return Ok(());
        }
        let current = Current { seg, eom };
        for p in &mut self.peaks[first..] {
            p.step(self.prev.as_ref(), &current, &s0, &s1, continues);
        }
        // Only a rising peak needs this step later (to bracket it with the next one).
        if !self.peaks.iter().any(|p| p.rising) {
            self.prev = None;
        } else if let Some(prev) = &mut self.prev {
            prev.seg = *seg;
            prev.eom = *eom;
        } else {
            self.prev = Some(current.piece());
        }
        Ok(())
    }

    /// Track the deceleration peak on its own from the first step of a second vehicle.
    fn note_vehicle(&mut self, v: &Vehicle) {
        match self.vehicle {
            None if !self.many_vehicles => self.vehicle = Some(*v),
            Some(first) if first != *v => {
                self.vehicle = None;
                self.many_vehicles = true;
                self.peaks[0] = Peak {
                    quantity: Quantity::Deceleration,
                    ..self.peaks[1]
                };
            }
            _ => {}
        }
    }

    /// The loads of the flight so far, peaks refined on the dense output.
    ///
    /// # Errors
    /// The first atmosphere error met while sampling.
    pub fn finish(self) -> Result<FlightLoads, EomError> {
        if let Some(e) = self.error {
            return Err(*e);
        }
        let mut heat_load = self.heat;
        heat_load.close();
        let mut peaks = self.peaks;
        peaks.iter_mut().for_each(|p| p.settle(self.prev.as_ref()));
        let [decel, q, heat] = &peaks;
        let q_peak = q.refine(&self.heating)?;
        // One vehicle over a bracket: deceleration is q·√(1 + (L/D)²)/(β g0), so a deceleration
        // peak bracketed like the dynamic-pressure peak is at the same time.
        let decel = if !self.many_vehicles || decel.same_bracket(q) {
            q_peak
        } else {
            decel.refine(&self.heating)?
        };
        let q = q_peak;
        let heat = heat.refine(&self.heating)?;
        let value = |s: Option<LoadSample>, f: fn(&LoadSample) -> f64| s.as_ref().map_or(0.0, f);
        let time = |s: Option<LoadSample>| s.map_or(f64::NAN, |s| s.t_s);
        Ok(FlightLoads {
            peak_deceleration_g: value(decel, |s| s.deceleration_g),
            peak_deceleration_time_s: time(decel),
            peak_deceleration_altitude_km: decel.map_or(f64::NAN, |s| s.altitude_m / 1000.0),
            peak_dynamic_pressure_pa: value(q, |s| s.dynamic_pressure_pa),
            peak_dynamic_pressure_time_s: time(q),
            peak_heat_rate_w_cm2: value(heat, |s| s.heat_rate_w_m2) / CM2_PER_M2,
            peak_heat_rate_time_s: time(heat),
            heat_load_j_cm2: heat_load.total_j_m2 / CM2_PER_M2,
        })
    }
}

/// [`fly_to_surface_with`] measuring the flight's entry loads with `meter` (the fast path of
/// [`LoadsMeter::observe_recorded`]: the equations record their flight conditions, so the
/// meter evaluates no atmosphere of its own). The trajectory is bit for bit that of
/// [`fly_to_surface_with`].
pub fn fly_to_surface_metered<'a>(
    eom: &CartesianEom<'a>,
    t0_s: f64,
    x0: CartesianState,
    t_limit_s: f64,
    tol: &Tolerances,
    meter: &mut LoadsMeter<'a>,
) -> Result<Landing, TrajectoryError> {
    let rec = RecordingEom::new(eom);
    fly_to_surface_with(&rec, t0_s, x0, t_limit_s, tol, |seg| {
        meter.observe_recorded(&rec, seg)
    })
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::body::Body;
    use crate::integrator::{DenseSegment, integrate};
    use crate::trajectory::Tolerances;
    use marsnet_atmosphere::Exponential;

    fn eom(atm: &Exponential, ld: f64) -> CartesianEom<'_> {
        CartesianEom {
            body: Body::mars_albert_schaub(),
            vehicle: Vehicle {
                beta_kg_m2: 50.0,
                lift_to_drag: ld,
                bank_rad: 0.3,
            },
            atmosphere: atm,
        }
    }

    fn entry(body: &Body) -> Vector6<f64> {
        let r = body.radius_m + 40_000.0;
        Vector6::new(r, 0.0, 0.0, -2000.0, 4000.0, 500.0)
    }

    /// The entry interface of the flights below: 125 km, 6 km/s, γ = −12°, heading 80°.
    fn interface(body: &Body) -> Vector6<f64> {
        crate::frames::PlanetRelative {
            lat_rad: 0.1,
            lon_rad: 0.2,
            altitude_m: 125_000.0,
            speed_m_s: 6000.0,
            fpa_rad: -12f64.to_radians(),
            heading_rad: 80f64.to_radians(),
        }
        .to_inertial(body, 0.0)
    }

    #[test]
    fn deceleration_is_the_aero_acceleration_of_the_equations() {
        let atm = Exponential::new(0.0158, 0.0, 11_100.0, None).unwrap();
        for ld in [0.0, 0.25] {
            let e = eom(&atm, ld);
            let y = entry(&e.body);
            let s = sample(&e, &Heating::mars(0.5), 0.0, &y).unwrap();
            let r = Vector3::new(y[0], y[1], y[2]);
            let v = Vector3::new(y[3], y[4], y[5]);
            let a = e.aero_acceleration(&r, &v).unwrap().norm() / STANDARD_GRAVITY_M_S2;
            println!("L/D {ld}: expected {a} g, got {} g", s.deceleration_g);
            assert!((s.deceleration_g - a).abs() <= 1e-12 * a);
        }
    }

    /// The recorded path (conditions of the equations' own FSAL evaluation) gives the loads
    /// of the plain path (dense output and density at each step end), and flies the same
    /// trajectory bit for bit; with lift (L/D 0.25) and without.
    #[test]
    fn recorded_conditions_give_the_loads_of_direct_sampling() {
        let atm = Exponential::new(0.0158, 0.0, 11_100.0, Some(125_000.0)).unwrap();
        for ld in [0.0, 0.25] {
            let e = eom(&atm, ld);
            let x0 = interface(&e.body);
            let heating = Heating::mars(0.5);
            let tol = Tolerances::default().options();
            let mut plain = LoadsMeter::new(heating);
            let a = integrate(&e, 0.0, x0, 300.0, &tol, &[], |s| plain.observe(&e, s)).unwrap();
            let rec = RecordingEom::new(&e);
            let mut recorded = LoadsMeter::new(heating);
            let b = integrate(&rec, 0.0, x0, 300.0, &tol, &[], |s| {
                recorded.observe_recorded(&rec, s)
            })
            .unwrap();
            assert_eq!(a.y, b.y, "L/D {ld}: the recording changed the trajectory");
            assert_eq!(a.steps_accepted, b.steps_accepted);
            let (p, r) = (plain.finish().unwrap(), recorded.finish().unwrap());
            let pairs = [
                (
                    "peak deceleration",
                    p.peak_deceleration_g,
                    r.peak_deceleration_g,
                ),
                (
                    "peak q",
                    p.peak_dynamic_pressure_pa,
                    r.peak_dynamic_pressure_pa,
                ),
                (
                    "peak heat rate",
                    p.peak_heat_rate_w_cm2,
                    r.peak_heat_rate_w_cm2,
                ),
                ("heat load", p.heat_load_j_cm2, r.heat_load_j_cm2),
                (
                    "peak q time",
                    p.peak_dynamic_pressure_time_s,
                    r.peak_dynamic_pressure_time_s,
                ),
            ];
            for (what, expected, got) in pairs {
                println!("L/D {ld} {what}: direct sampling {expected}, recorded {got}");
                assert!(expected > 0.0);
                assert!(
                    ((got - expected) / expected).abs() <= 1e-12,
                    "L/D {ld} {what}: expected {expected}, got {got}"
                );
            }
        }
    }

    /// Peaks refined on the dense output equal the maxima of a dense resampling (4096 points
    /// per step), and the Simpson heat load equals a 4096-point-per-step trapezoid sum.
    #[test]
    fn peaks_and_heat_load_match_dense_resampling() {
        let atm = Exponential::new(0.0158, 0.0, 11_100.0, Some(125_000.0)).unwrap();
        let e = eom(&atm, 0.0);
        let x0 = interface(&e.body);
        let heating = Heating::mars(0.5);
        let mut meter = LoadsMeter::new(heating);
        let mut segs: Vec<DenseSegment<6>> = Vec::new();
        integrate(
            &e,
            0.0,
            x0,
            300.0,
            &Tolerances::default().options(),
            &[],
            |s| {
                meter.observe(&e, s);
                segs.push(*s);
            },
        )
        .unwrap();
        let loads = meter.finish().unwrap();
        let (mut max_g, mut max_q, mut load) = (0.0f64, 0.0f64, 0.0);
        for s in &segs {
            let n = 4096;
            let mut prev: Option<LoadSample> = None;
            for k in 0..=n {
                let t = s.t_start() + (s.t_end() - s.t_start()) * k as f64 / n as f64;
                let x = sample(&e, &heating, t, &s.eval(t)).unwrap();
                max_g = max_g.max(x.deceleration_g);
                max_q = max_q.max(x.heat_rate_w_m2 / 1e4);
                if let Some(p) = prev {
                    load += 0.5 * (t - p.t_s) * (x.heat_rate_w_m2 + p.heat_rate_w_m2) / 1e4;
                }
                prev = Some(x);
            }
        }
        println!(
            "peak g: expected {max_g} got {}; peak heat rate: expected {max_q} got {}; heat load: expected {load} got {}",
            loads.peak_deceleration_g, loads.peak_heat_rate_w_cm2, loads.heat_load_j_cm2
        );
        assert!(loads.peak_deceleration_g >= max_g * (1.0 - 1e-9));
        assert!((loads.peak_deceleration_g - max_g).abs() <= 1e-7 * max_g);
        assert!((loads.peak_heat_rate_w_cm2 - max_q).abs() <= 1e-7 * max_q);
        assert!((loads.heat_load_j_cm2 - load).abs() <= 1e-5 * load);
        // Constant β and L/D: deceleration is q/β, so both peak at the same time.
        let dt = (loads.peak_deceleration_time_s - loads.peak_dynamic_pressure_time_s).abs();
        assert!(dt <= 2.0 * PEAK_TIME_TOL_S, "peak times differ by {dt} s");
    }

    /// Two phases (a "parachute": β drops tenfold at t = 110 s, after the q peak at 101.5 s): the deceleration peak is the
    /// second phase's, not at the dynamic-pressure peak; both match a dense resampling with each
    /// phase's equations.
    #[test]
    fn phases_with_two_vehicles_track_deceleration_on_its_own() {
        let atm = Exponential::new(0.0158, 0.0, 11_100.0, Some(125_000.0)).unwrap();
        let e1 = eom(&atm, 0.0);
        let e2 = CartesianEom {
            vehicle: Vehicle::ballistic(5.0),
            ..e1
        };
        let x0 = interface(&e1.body);
        let heating = Heating::mars(0.5);
        let mut meter = LoadsMeter::new(heating);
        let opts = Tolerances::default().options();
        let (mut max_g, mut max_q) = (0.0f64, 0.0f64);
        let mut resample = |e: &CartesianEom<'_>, s: &DenseSegment<6>| {
            for k in 0..=512 {
                let t = s.t_start() + (s.t_end() - s.t_start()) * k as f64 / 512.0;
                let x = sample(e, &heating, t, &s.eval(t)).unwrap();
                max_g = max_g.max(x.deceleration_g);
                max_q = max_q.max(x.dynamic_pressure_pa);
            }
        };
        let mut segs1 = Vec::new();
        let mid = integrate(&e1, 0.0, x0, 110.0, &opts, &[], |s| {
            meter.observe(&e1, s);
            segs1.push(*s);
        })
        .unwrap();
        let mut segs2 = Vec::new();
        integrate(&e2, 110.0, mid.y, 250.0, &opts, &[], |s| {
            meter.observe(&e2, s);
            segs2.push(*s);
        })
        .unwrap();
        segs1.iter().for_each(|s| resample(&e1, s));
        segs2.iter().for_each(|s| resample(&e2, s));
        let l = meter.finish().unwrap();
        println!(
            "peak g: expected {max_g} got {} at {} s; peak q: expected {max_q} got {} at {} s",
            l.peak_deceleration_g,
            l.peak_deceleration_time_s,
            l.peak_dynamic_pressure_pa,
            l.peak_dynamic_pressure_time_s
        );
        assert!((l.peak_deceleration_g - max_g).abs() <= 1e-7 * max_g);
        assert!((l.peak_dynamic_pressure_pa - max_q).abs() <= 1e-7 * max_q);
        assert!(l.peak_deceleration_time_s >= 110.0 && l.peak_dynamic_pressure_time_s < 110.0);
    }

    #[test]
    fn no_atmosphere_gives_zero_loads() {
        let atm = marsnet_atmosphere::Vacuum;
        let e = CartesianEom {
            body: Body::mars_albert_schaub(),
            vehicle: Vehicle::ballistic(10.0),
            atmosphere: &atm,
        };
        let mut meter = LoadsMeter::new(Heating::mars(0.5));
        let x0 = entry(&e.body);
        integrate(
            &e,
            0.0,
            x0,
            10.0,
            &Tolerances::default().options(),
            &[],
            |s| {
                meter.observe(&e, s);
            },
        )
        .unwrap();
        let l = meter.finish().unwrap();
        assert_eq!(l.peak_deceleration_g, 0.0);
        assert_eq!(l.heat_load_j_cm2, 0.0);
        assert!(l.peak_heat_rate_time_s.is_nan());
    }
}
