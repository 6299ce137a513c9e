//! The per-case files of `link mc` (user-facing tables; shards are merged from the engine's
//! records.msgpack, not from these).
//!
//! * `cases.csv`: one row per case — its draws, event times, the received power at its events
//!   per asset (empty: no line of sight) and its minimum elevations. Numbers are written in
//!   Rust's shortest round-trip form, so reading them back gives the same `f64`.
//! * `case_traces.f32`: the trailing-minimum received-power series, little-endian `f32`, after
//!   a 20-byte header: the magic `MNLT0001`, then `u32` cases, assets, times; data in the order
//!   case (as in cases.csv) → asset → time.
//! * `case_doppler.f32`: each case's Doppler shift minus the nominal's at each Earth station
//!   (Hz; [`super::doppler`]), the same layout with the magic `MNLD0001` and `u32` cases,
//!   stations, times (the nominal and no-chute traces are in doppler_traces.csv).
//!
//! cases.csv appends per Earth station, after the existing columns:
//! `<station>_doppler_at_entry_hz`, `<station>_doppler_net_shift_entry_to_td_hz`,
//! `<station>_doppler_chute_jump_vs_no_chute_hz`, `<station>_doppler_chute_jump_vs_nominal_hz`;
//! then the case's entry loads ([`marsnet_dynamics::loads::FlightLoads::COLUMNS`]: `peak_deceleration_g`, …,
//! `heat_load_j_cm2`).

use std::fmt::Write as _;

use marsnet_engine::within;
use marsnet_output::csv::number_cell;

use super::case::CaseResult;
use super::draws::AtmosphereDraw;
use super::traces::NO_SIGNAL_DBM;

const MAGIC: &[u8; 8] = b"MNLT0001";
const DOPPLER_MAGIC: &[u8; 8] = b"MNLD0001";
/// The Doppler columns of cases.csv per Earth station (module docs).
const DOPPLER_COLUMNS: [&str; 4] = [
    "doppler_at_entry_hz",
    "doppler_net_shift_entry_to_td_hz",
    "doppler_chute_jump_vs_no_chute_hz",
    "doppler_chute_jump_vs_nominal_hz",
];
const EVENTS: [&str; 5] = [
    "entry",
    "parachute",
    "lander_separation",
    "td_plus_1min",
    "td_plus_5min",
];

/// Strongest received power a record may hold, dBm (10 MW: no relay link comes near it).
const MAX_RX_DBM: f64 = 100.0;
/// Latest event a record may hold, s after entry (a day; EDL takes minutes).
const MAX_EVENT_S: f64 = 86_400.0;
/// Largest Doppler value a record may hold, Hz: a 40 GHz carrier (the band's top) at 300 km/s
/// (far beyond any Earth–Mars or EDL speed) shifts by 4e7 Hz.
const MAX_DOPPLER_HZ: f64 = 4.0e7;
/// Largest entry loads a record may hold: 1000 g, 10 MPa, 1e5 W/cm², 1e7 J/cm² (orders of
/// magnitude above any planetary entry: Galileo's probe ~230 g, ~3e4 W/cm²).
const MAX_DECELERATION_G: f64 = 1000.0;
const MAX_DYNAMIC_PRESSURE_PA: f64 = 1.0e7;
const MAX_HEAT_RATE_W_CM2: f64 = 1.0e5;
const MAX_HEAT_LOAD_J_CM2: f64 = 1.0e7;

/// Whether a case read back from a shard is physical: event times within a day of entry,
/// received powers in [`NO_SIGNAL_DBM`, 100] dBm, minimum elevations in [−90°, 90°] (or +∞
/// when no surface sample exists), Doppler values finite and within ±4e7 Hz, entry loads
/// finite, non-negative and bounded.
///
/// # Errors
/// The first value out of range, with its value and the range.
pub fn check(case: &CaseResult) -> Result<(), String> {
    let e = &case.events;
    for (name, t) in [
        ("events.parachute_s", e.parachute_s),
        ("events.heatshield_s", e.heatshield_s),
        ("events.legs_s", e.legs_s),
        ("events.lander_separation_s", e.lander_separation_s),
        ("events.touchdown_s", e.touchdown_s),
    ] {
        within(name, t, 0.0, MAX_EVENT_S)?;
    }
    for (a, series) in case.min_rx_dbm.iter().enumerate() {
        for (i, &v) in series.iter().enumerate() {
            within(
                &format!("min_rx_dbm[{a}][{i}]"),
                f64::from(v),
                NO_SIGNAL_DBM,
                MAX_RX_DBM,
            )?;
        }
    }
    for (a, at) in case.at_events_dbm.iter().enumerate() {
        for (i, v) in at.iter().enumerate() {
            if let Some(v) = v {
                within(
                    &format!("at_events_dbm[{a}][{i}]"),
                    *v,
                    NO_SIGNAL_DBM,
                    MAX_RX_DBM,
                )?;
            }
        }
    }
    let elevations = [
        ("min_elevation_1min_deg", &case.min_elevation_1min_deg),
        ("min_elevation_5min_deg", &case.min_elevation_5min_deg),
    ];
    for (name, values) in elevations {
        for (a, &v) in values.iter().enumerate() {
            if v != f64::INFINITY {
                within(&format!("{name}[{a}]"), v, -90.0, 90.0)?;
            }
        }
    }
    check_doppler(case)?;
    check_loads(&case.loads)
}

/// The loads part of [`check`]: peaks and times within physical bounds.
fn check_loads(l: &marsnet_dynamics::loads::FlightLoads) -> Result<(), String> {
    for (name, v, hi) in [
        (
            "loads.peak_deceleration_g",
            l.peak_deceleration_g,
            MAX_DECELERATION_G,
        ),
        (
            "loads.peak_dynamic_pressure_pa",
            l.peak_dynamic_pressure_pa,
            MAX_DYNAMIC_PRESSURE_PA,
        ),
        (
            "loads.peak_heat_rate_w_cm2",
            l.peak_heat_rate_w_cm2,
            MAX_HEAT_RATE_W_CM2,
        ),
        (
            "loads.heat_load_j_cm2",
            l.heat_load_j_cm2,
            MAX_HEAT_LOAD_J_CM2,
        ),
        (
            "loads.peak_deceleration_time_s",
            l.peak_deceleration_time_s,
            MAX_EVENT_S,
        ),
        (
            "loads.peak_dynamic_pressure_time_s",
            l.peak_dynamic_pressure_time_s,
            MAX_EVENT_S,
        ),
        (
            "loads.peak_heat_rate_time_s",
            l.peak_heat_rate_time_s,
            MAX_EVENT_S,
        ),
    ] {
        within(name, v, 0.0, hi)?;
    }
    let altitude = l.peak_deceleration_altitude_km;
    within(
        "loads.peak_deceleration_altitude_km",
        altitude,
        -100.0,
        1000.0,
    )
}

/// The Doppler part of [`check`].
fn check_doppler(case: &CaseResult) -> Result<(), String> {
    let hz = |name: String, v: f64| within(&name, v, -MAX_DOPPLER_HZ, MAX_DOPPLER_HZ);
    for (k, s) in case.doppler.iter().enumerate() {
        for (i, &v) in s.vs_nominal_hz.iter().enumerate() {
            hz(format!("doppler[{k}].vs_nominal_hz[{i}]"), f64::from(v))?;
        }
        for (name, v) in [
            ("at_entry_hz", s.at_entry_hz),
            ("net_shift_entry_to_td_hz", s.net_shift_entry_to_td_hz),
            ("chute_jump_vs_no_chute_hz", s.chute_jump_vs_no_chute_hz),
            ("chute_jump_vs_nominal_hz", s.chute_jump_vs_nominal_hz),
        ] {
            hz(format!("doppler[{k}].{name}"), v)?;
        }
    }
    Ok(())
}

/// Column-name prefix of an asset (lower-case alphanumerics: [`marsnet_output::names::name_key`]).
pub fn slug(name: &str) -> String {
    marsnet_output::names::name_key(name)
}

/// The names of the assets (all, in scenario order) and of the Earth stations among them:
/// what names the per-asset and per-station columns.
#[derive(Debug, Clone, Copy)]
pub struct Columns<'a> {
    /// Every asset.
    pub assets: &'a [String],
    /// The Earth stations.
    pub stations: &'a [String],
    /// Orbiters.
    pub orbiters: usize,
    /// Flybys.
    pub flybys: usize,
}

/// The cases.csv header.
pub fn csv_header(cols: Columns<'_>) -> Vec<String> {
    let (names, orbiters, flybys) = (cols.assets, cols.orbiters, cols.flybys);
    let mut h: Vec<String> = [
        "case",
        "parachute_s",
        "heatshield_s",
        "legs_s",
        "lander_separation_s",
        "touchdown_s",
        "atmosphere",
        "dfpa_deg",
        "dheading_deg",
        "dspeed_m_s",
        "dt_entry_s",
        "aeroshell_cd_factor",
        "parachute_cd_factor",
        "trigger_factor",
        "roll_deg",
        "wrist_amplitude_deg",
        "wrist_phase_deg",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for i in 0..orbiters {
        h.push(format!("orbiter{i}_dt_s"));
    }
    for i in 0..flybys {
        h.push(format!("flyby{i}_db_r_km"));
        h.push(format!("flyby{i}_db_t_km"));
        h.push(format!("flyby{i}_dt_s"));
    }
    for n in names {
        let s = slug(n);
        for e in EVENTS {
            h.push(format!("{s}_rx_{e}_dbm"));
        }
        h.push(format!("{s}_min_elevation_1min_deg"));
        h.push(format!("{s}_min_elevation_5min_deg"));
    }
    for n in cols.stations {
        let s = slug(n);
        h.extend(DOPPLER_COLUMNS.iter().map(|c| format!("{s}_{c}")));
    }
    h.extend(crate::loads::headers());
    h
}

/// cases.csv text.
pub fn to_csv(cols: Columns<'_>, cases: &[CaseResult]) -> String {
    let names = cols.assets;
    let mut out = csv_header(cols).join(",");
    out.push('\n');
    for c in cases {
        let d = &c.draws;
        let e = &c.events;
        let atm = match &d.atmosphere {
            AtmosphereDraw::Nominal => "nominal".to_string(),
            AtmosphereDraw::Profile(k) => format!("profile-{k}"),
            AtmosphereDraw::Kl(_) => "kl".to_string(),
        };
        let mut row = vec![
            c.case.to_string(),
            number_cell(e.parachute_s),
            number_cell(e.heatshield_s),
            number_cell(e.legs_s),
            number_cell(e.lander_separation_s),
            number_cell(e.touchdown_s),
            atm,
            number_cell(d.dfpa_deg),
            number_cell(d.dheading_deg),
            number_cell(d.dspeed_m_s),
            number_cell(d.dt_entry_s),
            number_cell(d.aeroshell_cd_factor),
            number_cell(d.parachute_cd_factor),
            number_cell(d.trigger_factor),
            d.roll_deg.map_or(String::new(), number_cell),
            number_cell(d.wrist_amplitude_deg),
            d.wrist_phase_deg.map_or(String::new(), number_cell),
        ];
        row.extend(d.orbiter_dt_s.iter().map(|&v| number_cell(v)));
        for f in &d.flyby {
            row.extend([f.db_r_km, f.db_t_km, f.dt_s].map(number_cell));
        }
        for k in 0..names.len() {
            row.extend(
                c.at_events_dbm[k]
                    .iter()
                    .map(|v| v.map_or(String::new(), number_cell)),
            );
            row.push(number_cell(c.min_elevation_1min_deg[k]));
            row.push(number_cell(c.min_elevation_5min_deg[k]));
        }
        for s in &c.doppler {
            row.extend(
                [
                    s.at_entry_hz,
                    s.net_shift_entry_to_td_hz,
                    s.chute_jump_vs_no_chute_hz,
                    s.chute_jump_vs_nominal_hz,
                ]
                .map(number_cell),
            );
        }
        row.extend(c.loads.values().map(number_cell));
        let _ = writeln!(out, "{}", row.join(","));
    }
    out
}

/// case_traces.f32 bytes.
pub fn traces_bytes(cases: &[CaseResult]) -> Vec<u8> {
    f32_cube(MAGIC, cases, |c| {
        c.min_rx_dbm.iter().map(Vec::as_slice).collect()
    })
}

/// case_doppler.f32 bytes.
pub fn doppler_bytes(cases: &[CaseResult]) -> Vec<u8> {
    f32_cube(DOPPLER_MAGIC, cases, |c| {
        c.doppler
            .iter()
            .map(|s| s.vs_nominal_hz.as_slice())
            .collect()
    })
}

/// `magic`, `u32` cases, series per case and times (from the first case), then every case's
/// series of `series(case)` as little-endian `f32`.
fn f32_cube(
    magic: &[u8; 8],
    cases: &[CaseResult],
    series: impl Fn(&CaseResult) -> Vec<&[f32]>,
) -> Vec<u8> {
    let first = cases.first().map(&series).unwrap_or_default();
    let per_case = first.len();
    let times = first.first().map_or(0, |s| s.len());
    let mut out = Vec::with_capacity(20 + 4 * cases.len() * per_case * times);
    out.extend_from_slice(magic);
    for v in [cases.len(), per_case, times] {
        out.extend_from_slice(&(v as u32).to_le_bytes());
    }
    for c in cases {
        for s in series(c) {
            for v in s {
                out.extend_from_slice(&v.to_le_bytes());
            }
        }
    }
    out
}
