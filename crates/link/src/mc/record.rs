//! The per-case files of `link mc` (user-facing tables; shards are merged from the engine's
//! records.msgpack, not from these).
//!
//! * `cases.csv`: one row per case — its draws, event times, the received power at its events
//!   per asset (empty: no line of sight) and its minimum elevations. Numbers are written in
//!   Rust's shortest round-trip form, so reading them back gives the same `f64`.
//! * `case_traces.f32`: the trailing-minimum received-power series, little-endian `f32`, after
//!   a 20-byte header: the magic `MNLT0001`, then `u32` cases, assets, times; data in the order
//!   case (as in cases.csv) → asset → time.

use std::fmt::Write as _;

use marsnet_engine::within;
use marsnet_output::csv::number_cell;

use super::case::CaseResult;
use super::draws::AtmosphereDraw;
use super::traces::NO_SIGNAL_DBM;

const MAGIC: &[u8; 8] = b"MNLT0001";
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

/// Whether a case read back from a shard is physical: event times within a day of entry,
/// received powers in [`NO_SIGNAL_DBM`, 100] dBm, minimum elevations in [−90°, 90°] (or +∞
/// when no surface sample exists).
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
    Ok(())
}

/// Column-name prefix of an asset (lower-case alphanumerics).
pub fn slug(name: &str) -> String {
    name.chars()
        .filter(char::is_ascii_alphanumeric)
        .map(|c| c.to_ascii_lowercase())
        .collect()
}

/// The cases.csv header for these assets, orbiter and flyby counts.
pub fn csv_header(names: &[String], orbiters: usize, flybys: usize) -> Vec<String> {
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
    h
}

/// cases.csv text.
pub fn to_csv(names: &[String], orbiters: usize, flybys: usize, cases: &[CaseResult]) -> String {
    let mut out = csv_header(names, orbiters, flybys).join(",");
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
        let _ = writeln!(out, "{}", row.join(","));
    }
    out
}

/// case_traces.f32 bytes.
pub fn traces_bytes(cases: &[CaseResult]) -> Vec<u8> {
    let assets = cases.first().map_or(0, |c| c.min_rx_dbm.len());
    let times = cases
        .first()
        .and_then(|c| c.min_rx_dbm.first())
        .map_or(0, Vec::len);
    let mut out = Vec::with_capacity(20 + 4 * cases.len() * assets * times);
    out.extend_from_slice(MAGIC);
    for v in [cases.len(), assets, times] {
        out.extend_from_slice(&(v as u32).to_le_bytes());
    }
    for c in cases {
        for s in &c.min_rx_dbm {
            for v in s {
                out.extend_from_slice(&v.to_le_bytes());
            }
        }
    }
    out
}
