//! Truth: the Allen–Eggers ballistic entry (H. J. Allen and A. J. Eggers, NACA Report 1381,
//! 1958), the analytic solution of a ballistic entry at constant flight-path angle γ with
//! drag only, in an exponential atmosphere ρ = ρ0 e^(−h/H):
//!
//! ```text
//!   dV/dh = ρ V / (2β |sin γ|)  ⇒  V(h) = V_E exp(−a (ρ − ρ_E) / 2),   a = H / (β |sin γ|)
//!   deceleration ρV²/(2β):  peak V_E² |sin γ| / (2eH) · e^(aρ_E) at ρ* = 1/a,
//!                           altitude h* = H ln(ρ0 H / (β |sin γ|))
//!   Sutton–Graves q̇ = k √(ρ/r_n) V³:  peak k V_E³ e^(3aρ_E/2) / √(3 a r_n e) at ρ = 1/(3a)
//!   heat load ∫q̇ dt = ∫ k √(ρ/r_n) V² dh / |sin γ|
//!                   = k V_E² e^(aρ_E) H / (|sin γ| √r_n) · √(π/a) [erf √(aρ0) − erf √(aρ_E)]
//! ```
//!
//! (ρ_E: the density at the start altitude h_E; its terms change the classic values by
//! < 1e-5 here except the heat load's lower limit, ~0.2 %, kept exact.)
//!
//! The assumptions are made to hold in marsnet's Cartesian equations: gravity off (μ = 1
//! m³/s², the smallest physical value validation allows: 1e-19 m/s² here), no planet rotation
//! (period 1e30 s), J2 = 0, and a flat planet (radius 1000 × Mars, so the local flight-path
//! angle of the straight-line path turns by < 0.003° over the entry instead of ~2°).
//! Tolerance 1 % (issue 17); the agreement is ≤ 5e-5 relative, set by the flat planet's residual
//! curvature (the path turns the local flight-path angle by ~4e-5 rad).

use marsnet_atmosphere::Exponential;
use marsnet_dynamics::loads::{FlightLoads, Heating, LoadsMeter, STANDARD_GRAVITY_M_S2};
use marsnet_dynamics::trajectory::{Landing, Tolerances, fly_to_surface_with};
use marsnet_dynamics::{Body, CartesianEom, Vehicle};
use marsnet_validation::{Check, Tolerance, verify};
use nalgebra::Vector6;

const RHO0_KG_M3: f64 = 0.0158;
const SCALE_HEIGHT_M: f64 = 11_100.0;
const BETA_KG_M2: f64 = 100.0;
const ENTRY_SPEED_M_S: f64 = 6000.0;
const ENTRY_ALTITUDE_M: f64 = 150_000.0;
const NOSE_RADIUS_M: f64 = 0.5;
const FPAS_DEG: [f64; 2] = [-30.0, -45.0];

/// The flat, gravity-free, non-rotating planet.
fn body() -> Body {
    Body {
        mu_m3_s2: 1.0,
        radius_m: 3_397_200.0 * 1000.0,
        j2: 0.0,
        rotation_period_s: 1e30,
    }
}

/// Fly the ballistic entry at `fpa_deg` to the ground and measure its loads.
fn flight_loads(fpa_deg: f64) -> FlightLoads {
    let body = body();
    body.validate().expect("a valid body");
    let atm = Exponential::new(RHO0_KG_M3, 0.0, SCALE_HEIGHT_M, None).expect("exponential");
    let eom = CartesianEom {
        body,
        vehicle: Vehicle::ballistic(BETA_KG_M2),
        atmosphere: &atm,
    };
    let (s, c) = fpa_deg.to_radians().sin_cos();
    let r = body.radius_m + ENTRY_ALTITUDE_M;
    let v = ENTRY_SPEED_M_S;
    let x0 = Vector6::new(r, 0.0, 0.0, v * s, v * c, 0.0);
    let mut meter = LoadsMeter::new(Heating::mars(NOSE_RADIUS_M));
    let tol = Tolerances::default();
    let landing = fly_to_surface_with(&eom, 0.0, x0, 1e6, &tol, |seg| meter.observe(&eom, seg))
        .expect("flies");
    assert!(matches!(landing, Landing::Impact { .. }), "{landing:?}");
    meter.finish().expect("loads")
}

/// erf by its Maclaurin series (exact to ~1e-15 for the |x| < 3 used here).
fn erf(x: f64) -> f64 {
    let (mut term, mut sum) = (x, x);
    for n in 1..80 {
        term *= -x * x / n as f64;
        sum += term / (2 * n + 1) as f64;
    }
    sum * 2.0 / std::f64::consts::PI.sqrt()
}

/// The Allen–Eggers values at `fpa_deg`.
struct Truth {
    peak_deceleration_g: f64,
    peak_altitude_km: f64,
    peak_heat_rate_w_cm2: f64,
    heat_load_j_cm2: f64,
}

fn truth(fpa_deg: f64) -> Truth {
    let s = fpa_deg.to_radians().sin().abs();
    let h = SCALE_HEIGHT_M;
    let a = h / (BETA_KG_M2 * s);
    let rho_e = RHO0_KG_M3 * (-ENTRY_ALTITUDE_M / h).exp();
    let k = Heating::mars(NOSE_RADIUS_M).k_sutton_graves;
    let v = ENTRY_SPEED_M_S;
    let e = std::f64::consts::E;
    let decel = v * v * s / (2.0 * e * h) * (a * rho_e).exp();
    let heat = k * v.powi(3) * (1.5 * a * rho_e).exp() / (3.0 * a * NOSE_RADIUS_M * e).sqrt();
    let load = k * v * v * (a * rho_e).exp() * h / (s * NOSE_RADIUS_M.sqrt())
        * (std::f64::consts::PI / a).sqrt()
        * (erf((a * RHO0_KG_M3).sqrt()) - erf((a * rho_e).sqrt()));
    Truth {
        peak_deceleration_g: decel / STANDARD_GRAVITY_M_S2,
        peak_altitude_km: h * (RHO0_KG_M3 * a).ln() / 1000.0,
        peak_heat_rate_w_cm2: heat / 1e4,
        heat_load_j_cm2: load / 1e4,
    }
}

#[test]
fn analytic_allen_eggers_peak_deceleration_and_altitude() {
    let mut checks = Vec::new();
    for fpa in FPAS_DEG {
        let (t, got) = (truth(fpa), flight_loads(fpa));
        let check = |case: String, unit, expected, got, decimals| Check {
            test: "analytic_allen_eggers_peak_deceleration_and_altitude",
            case,
            truth: "Allen–Eggers ballistic entry, exponential atmosphere (gravity, rotation, curvature off)",
            unit,
            expected,
            got,
            tolerance: Tolerance::Rel(0.01),
            decimals,
        };
        checks.push(check(
            format!("peak deceleration V²·sin|γ|/(2eH), γ = {fpa}°"),
            "g",
            t.peak_deceleration_g,
            got.peak_deceleration_g,
            3,
        ));
        checks.push(check(
            format!("altitude of peak deceleration H·ln(ρ0H/(β·sin|γ|)), γ = {fpa}°"),
            "km",
            t.peak_altitude_km,
            got.peak_deceleration_altitude_km,
            3,
        ));
    }
    verify(&checks);
}

#[test]
fn analytic_allen_eggers_sutton_graves_heat_rate_and_load() {
    let mut checks = Vec::new();
    for fpa in FPAS_DEG {
        let (t, got) = (truth(fpa), flight_loads(fpa));
        let check = |case: String, unit, expected, got| Check {
            test: "analytic_allen_eggers_sutton_graves_heat_rate_and_load",
            case,
            truth: "Sutton–Graves heating on the Allen–Eggers velocity profile (closed form)",
            unit,
            expected,
            got,
            tolerance: Tolerance::Rel(0.01),
            decimals: 2,
        };
        checks.push(check(
            format!("peak stagnation heat rate, r_n = 0.5 m, γ = {fpa}°"),
            "W/cm²",
            t.peak_heat_rate_w_cm2,
            got.peak_heat_rate_w_cm2,
        ));
        checks.push(check(
            format!("heat load ∫q̇ dt to the ground, r_n = 0.5 m, γ = {fpa}°"),
            "J/cm²",
            t.heat_load_j_cm2,
            got.heat_load_j_cm2,
        ));
    }
    verify(&checks);
}
