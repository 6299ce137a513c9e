//! Truth: two independent entry codes flying the default probe's nominal entry (cerberus-network:
//! β = 10 kg/m², L/D = 0, nose radius 0.31 m, entry interface to the ground) with the marsnet
//! model, output committed as `scripts/crosscheck/loads_reference.json`:
//!
//! * **scipy DOP853** (`scripts/crosscheck/loads_crosscheck.py`, sharing no code with the Rust):
//!   rtol 1e-12, one atmosphere-table interval at a time; peaks at roots of their analytic time
//!   derivatives or on a table node, state re-integrated on true steps; heat load by adaptive
//!   quadrature (and, as a check, as a 7th ODE state: 9e-14 apart). Converged: rtol 1e-13 moves
//!   every value by ≤ 1.1e-10 relative.
//! * **AMAT 2.3.0** (Girija et al. 2021; `scripts/crosscheck/loads_amat.py`): Vinh's spherical
//!   equations (LSODA, tol 1e-12) configured with the same planet, log-linear table, vehicle and
//!   entry state; its Sutton–Graves constant 1.8980e-4 rescaled to marsnet's 1.9027e-4. Its one
//!   model difference, a `cos γ + 1e-2` regularisation in the heading equation, changes the loads
//!   by ≤ 4.2e-8 (measured by AMAT re-run with the exact equation, `heading_regularisation_effect_rel`);
//!   its peaks are taken on a 1e-5 s grid, its heat load by trapezoid on a 0.01 s grid to the last
//!   grid point above the ground (7e-6 J/cm² short). AMAT and scipy agree to ≤ 3.4e-8.
//!
//! Tolerances, from marsnet's numerics (never from the observed gap):
//!
//! * **Peaks on a table node.** The dynamic-pressure (and so deceleration) peak sits on the 45 km
//!   node, a slope kink of the log-linear table: the value falls off linearly, at
//!   |d ln q/dt| ≤ 5.8e-3 /s (the reference's one-sided derivatives). marsnet's golden-section
//!   refinement stops at a bracket of [`PEAK_TIME_TOL_S`] = 1 ms, so its peak can be low by
//!   |d ln q/dt| · 1 ms = 5.8e-6 relative, its time off by 1 ms and its altitude by |ḣ| · 1 ms.
//! * **A smooth peak** (heat rate, 50.7 km): the value error is second order,
//!   ½ |d² ln q̇/dt²| · (1 ms)² = 2.4e-9.
//! * **Integration.** A radial position error δh changes ρ by δh · |d ln ρ/dh| (≤ 1.62e-4 /m in
//!   the table): δh = 1 cm at the default tolerances (rtol 1e-9, atol 1 mm; landing sites within
//!   6.5 cm of rtol 1e-13 after 0.8–3.1 day flights, this flight is 403 s) is 1.6e-6 in q and
//!   0.8e-6 in q̇ ∝ √ρ; δh = 1 mm at rtol 1e-12 (sites within 4 mm after days) is 1.6e-7. Time
//!   errors are ≤ 1e-4 s (impact time within 1e-5 s).
//! * **Heat load.** The meter integrates q̇ from its step-end samples: Simpson on pairs of steps,
//!   the trapezoid rule on a step whose neighbour is more than twice as long or short. Its error is
//!   at most that of the trapezoid rule on every step, computed here on marsnet's own dense output
//!   (step-end trapezoid minus a 2048-point Simpson resampling of every step, no reference
//!   involved), rounded up to one significant digit; the resampled integral itself is compared to
//!   the reference at the integration budget.
//! * **AMAT** adds its own budget: the regularisation effect, its 1e-5 s peak grid (value falls
//!   by |d ln q/dt| · 1e-5 s, time off by 1e-5 s) and for the heat load its grid tail and
//!   trapezoid error h² |d² ln q̇/dt²| / 12 at h = 0.01 s.

mod common;

use marsnet_dynamics::CartesianEom;
use marsnet_dynamics::loads::{FlightLoads, PEAK_TIME_TOL_S, sample};
use marsnet_dynamics::trajectory::fly_to_surface_with;
use marsnet_probes::delivery::{Delivery, Outcome};
use marsnet_probes::{Models, TargetScenario};
use marsnet_validation::{Check, Tolerance, verify};
use serde_json::Value;

const REFERENCE: &str = include_str!("../../../scripts/crosscheck/loads_reference.json");

const TRUTH_SCIPY: &str = "scipy DOP853 cross-check (scripts/crosscheck/loads_crosscheck.py)";
const TRUTH_AMAT: &str =
    "AMAT 2.3.0 entry code (Girija et al. 2021; scripts/crosscheck/loads_amat.py)";

/// Radial position error budgets, m (see the module docs).
const RADIAL_ERROR_DEFAULT_M: f64 = 0.01;
const RADIAL_ERROR_TIGHT_M: f64 = 0.001;
/// Peak-time error budget of the integration, s.
const TIME_ERROR_S: f64 = 1e-4;
/// AMAT's peak grid and heat-load grid, s (loads_amat.py FINE_DT_S, DT_S).
const AMAT_PEAK_GRID_S: f64 = 1e-5;
const AMAT_OUTPUT_GRID_S: f64 = 0.01;
/// Resampling points per step for the heat-load quadrature bound (even: Simpson).
const RESAMPLE: usize = 2048;

#[test]
fn crosscheck_python_loads_scipy_dop853_default_tolerances() {
    let sc = common::cerberus();
    compare(Run {
        test: "crosscheck_python_loads_scipy_dop853_default_tolerances",
        scenario: &sc,
        truth_of: Truth::Scipy,
        radial_error_m: RADIAL_ERROR_DEFAULT_M,
    });
}

#[test]
fn crosscheck_python_loads_scipy_dop853_tight_tolerances() {
    compare(Run {
        test: "crosscheck_python_loads_scipy_dop853_tight_tolerances",
        scenario: &tight(),
        truth_of: Truth::Scipy,
        radial_error_m: RADIAL_ERROR_TIGHT_M,
    });
}

#[test]
fn crosscheck_amat_loads_tight_tolerances() {
    compare(Run {
        test: "crosscheck_amat_loads_tight_tolerances",
        scenario: &tight(),
        truth_of: Truth::Amat,
        radial_error_m: RADIAL_ERROR_TIGHT_M,
    });
}

/// The default scenario at the tolerances of the sweep cross-check's tight run.
fn tight() -> TargetScenario {
    let mut sc = common::cerberus();
    sc.integrator.rtol = 1e-12;
    sc.integrator.atol_position_m = 1e-5;
    sc.integrator.atol_velocity_m_s = 1e-8;
    sc
}

#[derive(Clone, Copy, PartialEq)]
enum Truth {
    Scipy,
    Amat,
}

/// A number at `path` (keys) in the reference.
fn num(v: &Value, path: &[&str]) -> f64 {
    path.iter()
        .fold(v, |v, k| &v[*k])
        .as_f64()
        .unwrap_or_else(|| panic!("reference has no number at {path:?}"))
}

/// `x` rounded up to `digits` significant digits (a readable computed tolerance).
fn ceil_sig(x: f64, digits: i32) -> f64 {
    let scale = 10f64.powi(digits - 1 - x.log10().floor() as i32);
    (x * scale).ceil() / scale
}

/// The nominal entry's loads as `target` flies it.
fn marsnet_loads(models: &Models) -> FlightLoads {
    let d = Delivery::new(models);
    match d.fly(0.0, d.entry_state()).expect("flies") {
        Outcome::Landed { loads, .. } => loads,
        Outcome::Missed { .. } => panic!("the nominal entry missed"),
    }
}

/// The heat load of the same flight from marsnet's dense output, J/cm²: (step-end trapezoid,
/// 2048-point Simpson resampling of every step).
fn heat_load_quadratures(models: &Models) -> (f64, f64) {
    let eom = CartesianEom {
        body: models.body,
        vehicle: models.probe,
        atmosphere: models.atmosphere.as_ref(),
    };
    let x0 = models.entry.to_inertial(&models.body, 0.0);
    let (mut trapezoid, mut resampled) = (0.0, 0.0);
    fly_to_surface_with(
        &eom,
        0.0,
        x0,
        models.max_flight_s,
        &models.tolerances,
        |seg| {
            let (a, b) = (seg.t_start(), seg.t_end());
            let q = |t: f64| {
                sample(&eom, &models.probe_heating, t, &seg.eval(t))
                    .expect("loads sample")
                    .heat_rate_w_m2
            };
            if b <= a {
                return;
            }
            let h = (b - a) / RESAMPLE as f64;
            let (qa, qb) = (q(a), q(b));
            let inner: f64 = (1..RESAMPLE)
                .map(|i| q(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 })
                .sum();
            trapezoid += 0.5 * (b - a) * (qa + qb);
            resampled += (qa + qb + inner) * h / 3.0;
        },
    )
    .expect("flies");
    (trapezoid / 1e4, resampled / 1e4)
}

/// One cross-check run: the harness test name, the scenario flown, the truth compared with
/// and the radial position error allowed for the integration (m).
struct Run<'s> {
    test: &'static str,
    scenario: &'s TargetScenario,
    truth_of: Truth,
    radial_error_m: f64,
}

fn compare(run: Run<'_>) {
    let Run {
        test,
        scenario: sc,
        truth_of,
        radial_error_m,
    } = run;
    let reference: Value = serde_json::from_str(REFERENCE).expect("reference JSON");
    let scipy = &reference["scipy_dop853"];
    let models = sc.models().expect("models");
    let got = marsnet_loads(&models);
    let (trapezoid, resampled) = heat_load_quadratures(&models);

    // marsnet's numerics (module docs).
    let q_peak = &scipy["peak_dynamic_pressure_detail"];
    let falloff = num(q_peak, &["dlog_dt_before_per_s"])
        .abs()
        .max(num(q_peak, &["dlog_dt_after_per_s"]).abs());
    let curvature = num(scipy, &["peak_heat_rate_detail", "d2log_dt2_per_s2"]).abs();
    let density = radial_error_m * num(&reference, &["max_abs_dlnrho_dh_below_entry_per_m"]);
    let kink_rel = falloff * PEAK_TIME_TOL_S + density;
    let smooth_rel = 0.5 * curvature * PEAK_TIME_TOL_S.powi(2) + 0.5 * density;
    let time_s = PEAK_TIME_TOL_S + TIME_ERROR_S;
    let alt_km = num(q_peak, &["hdot_m_s"]).abs() * time_s / 1000.0;
    let q_ref = num(scipy, &["heat_load_j_cm2"]);
    let quadrature_rel = ((trapezoid - resampled) / q_ref).abs();
    let heat_load_rel = quadrature_rel + 0.5 * density;

    // The truth and its own budget.
    let (truth, src, extra) = match truth_of {
        Truth::Scipy => (TRUTH_SCIPY, scipy, Extra::default()),
        Truth::Amat => {
            let amat = &reference["amat"];
            let reg = &amat["heading_regularisation_effect_rel"];
            let reg_of = |k: &str| num(reg, &[k]).abs();
            let tail = num(
                &reference,
                &["heat_load_after_last_0p01s_grid_point_j_cm2", "value"],
            );
            (
                TRUTH_AMAT,
                &amat["as_shipped"],
                Extra {
                    kink_rel: reg_of("peak_dynamic_pressure_pa") + falloff * AMAT_PEAK_GRID_S,
                    smooth_rel: reg_of("peak_heat_rate_w_cm2")
                        + 0.5 * curvature * AMAT_PEAK_GRID_S.powi(2),
                    heat_load_rel: reg_of("heat_load_j_cm2")
                        + tail / q_ref
                        + AMAT_OUTPUT_GRID_S.powi(2) * curvature / 12.0,
                    time_s: AMAT_PEAK_GRID_S,
                },
            )
        }
    };
    let rel = |r: f64| Tolerance::Rel(ceil_sig(r, 2));
    let abs = |a: f64| Tolerance::Abs(ceil_sig(a, 2));
    let expected = |k: &str| num(src, &[k]);
    let check = |case: &str, unit, expected, got, tolerance, decimals| Check {
        test,
        case: case.to_string(),
        truth,
        unit,
        expected,
        got,
        tolerance,
        decimals,
    };
    println!(
        "{test}: budgets kink {kink_rel:.2e}, smooth {smooth_rel:.2e}, heat load {heat_load_rel:.2e} \
         (all-trapezoid bound {quadrature_rel:.2e}), time {time_s:.1e} s, altitude {alt_km:.2e} km; \
         truth extra {:.2e} / {:.2e} / {:.2e} / {:.1e} s",
        extra.kink_rel, extra.smooth_rel, extra.heat_load_rel, extra.time_s
    );
    let mut checks = vec![
        check(
            "peak deceleration (on the 45 km table node)",
            "g",
            expected("peak_deceleration_g"),
            got.peak_deceleration_g,
            rel(kink_rel + extra.kink_rel),
            6,
        ),
        check(
            "time of peak deceleration",
            "s",
            expected("peak_deceleration_time_s"),
            got.peak_deceleration_time_s,
            abs(time_s + extra.time_s),
            4,
        ),
        check(
            "altitude of peak deceleration",
            "km",
            expected("peak_deceleration_altitude_km"),
            got.peak_deceleration_altitude_km,
            abs(alt_km + num(q_peak, &["hdot_m_s"]).abs() * extra.time_s / 1000.0),
            5,
        ),
        check(
            "peak dynamic pressure",
            "Pa",
            expected("peak_dynamic_pressure_pa"),
            got.peak_dynamic_pressure_pa,
            rel(kink_rel + extra.kink_rel),
            4,
        ),
        check(
            "peak Sutton–Graves heat rate (k = 1.9027e-4, r_n = 0.31 m)",
            "W/cm²",
            expected("peak_heat_rate_w_cm2"),
            got.peak_heat_rate_w_cm2,
            rel(smooth_rel + extra.smooth_rel),
            6,
        ),
        check(
            "time of peak heat rate",
            "s",
            expected("peak_heat_rate_time_s"),
            got.peak_heat_rate_time_s,
            abs(time_s + extra.time_s),
            4,
        ),
        check(
            "heat load ∫q̇ dt, entry to ground",
            "J/cm²",
            expected("heat_load_j_cm2"),
            got.heat_load_j_cm2,
            rel(heat_load_rel + extra.heat_load_rel),
            3,
        ),
    ];
    if truth_of == Truth::Scipy {
        checks.push(check(
            "heat load, marsnet dense output resampled (2048-point Simpson per step)",
            "J/cm²",
            expected("heat_load_j_cm2"),
            resampled,
            rel(0.5 * density),
            4,
        ));
    }
    verify(&checks);
}

/// What the truth adds to the tolerance budget (0 for scipy: converged to 1e-10).
#[derive(Default)]
struct Extra {
    kink_rel: f64,
    smooth_rel: f64,
    heat_load_rel: f64,
    time_s: f64,
}
