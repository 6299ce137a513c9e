//! Per-case files of `link mc`, so shards can be merged into the unsharded result exactly.
//!
//! * `cases.csv`: one row per case — its draws, event times, the received power at its events
//!   per asset (empty: no line of sight) and its minimum elevations. Numbers are written in
//!   Rust's shortest round-trip form, so reading them back gives the same `f64`.
//! * `case_traces.f32`: the trailing-minimum received-power series, little-endian `f32`, after
//!   a 20-byte header: the magic `MNLT0001`, then `u32` cases, assets, times; data in the order
//!   case (as in cases.csv) → asset → time.

use std::fmt::Write as _;

use super::case::CaseResult;
use super::draws::{AtmosphereDraw, CaseDraws, FlybyDraw};
use crate::edl::EdlEvents;

const MAGIC: &[u8; 8] = b"MNLT0001";
const EVENTS: [&str; 5] = [
    "entry",
    "parachute",
    "lander_separation",
    "td_plus_1min",
    "td_plus_5min",
];

/// Column-name prefix of an asset (lower-case alphanumerics).
pub fn slug(name: &str) -> String {
    name.chars()
        .filter(char::is_ascii_alphanumeric)
        .map(|c| c.to_ascii_lowercase())
        .collect()
}

fn num(v: f64) -> String {
    if v.is_nan() {
        String::new()
    } else {
        format!("{v}")
    }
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
            num(e.parachute_s),
            num(e.heatshield_s),
            num(e.legs_s),
            num(e.lander_separation_s),
            num(e.touchdown_s),
            atm,
            num(d.dfpa_deg),
            num(d.dheading_deg),
            num(d.dspeed_m_s),
            num(d.dt_entry_s),
            num(d.aeroshell_cd_factor),
            num(d.parachute_cd_factor),
            num(d.trigger_factor),
            d.roll_deg.map_or(String::new(), num),
            num(d.wrist_amplitude_deg),
            d.wrist_phase_deg.map_or(String::new(), num),
        ];
        row.extend(d.orbiter_dt_s.iter().map(|&v| num(v)));
        for f in &d.flyby {
            row.extend([num(f.db_r_km), num(f.db_t_km), num(f.dt_s)]);
        }
        for k in 0..names.len() {
            row.extend(
                c.at_events_dbm[k]
                    .iter()
                    .map(|v| v.map_or(String::new(), num)),
            );
            row.push(num(c.min_elevation_1min_deg[k]));
            row.push(num(c.min_elevation_5min_deg[k]));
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

/// Read cases.csv and case_traces.f32 back (`source` names them in errors).
///
/// # Errors
/// A message naming the file, line/column or what is inconsistent.
pub fn read(
    csv_text: &str,
    traces: &[u8],
    names: &[String],
    orbiters: usize,
    flybys: usize,
    source: &str,
) -> Result<Vec<CaseResult>, String> {
    let mut lines = csv_text.lines();
    let header = lines.next().ok_or(format!("{source}/cases.csv: empty"))?;
    let want = csv_header(names, orbiters, flybys).join(",");
    if header != want {
        return Err(format!(
            "{source}/cases.csv: header does not match this scenario's assets"
        ));
    }
    if traces.len() < 20 || &traces[..8] != MAGIC {
        return Err(format!(
            "{source}/case_traces.f32: not a marsnet trace file"
        ));
    }
    let u = |i: usize| {
        u32::from_le_bytes([traces[i], traces[i + 1], traces[i + 2], traces[i + 3]]) as usize
    };
    let (nc, na, nt) = (u(8), u(12), u(16));
    if traces.len() != 20 + 4 * nc * na * nt || na != names.len() {
        return Err(format!(
            "{source}/case_traces.f32: size does not match its header"
        ));
    }
    let mut out = Vec::new();
    for (li, line) in lines.enumerate() {
        let f: Vec<&str> = line.split(',').collect();
        let at = |i: usize| -> Result<f64, String> {
            let s = f
                .get(i)
                .ok_or(format!("{source}/cases.csv line {}: short row", li + 2))?;
            if s.is_empty() {
                Ok(f64::NAN)
            } else {
                s.parse::<f64>().map_err(|e| {
                    format!("{source}/cases.csv line {} column {}: {e}", li + 2, i + 1)
                })
            }
        };
        let opt = |i: usize| at(i).map(|v| (!v.is_nan()).then_some(v));
        let case: u64 = f[0]
            .parse()
            .map_err(|e| format!("{source}/cases.csv line {}: case: {e}", li + 2))?;
        let atmosphere = match f.get(6).copied().unwrap_or("") {
            "nominal" => AtmosphereDraw::Nominal,
            "kl" => AtmosphereDraw::Kl(Vec::new()),
            s => AtmosphereDraw::Profile(
                s.strip_prefix("profile-")
                    .and_then(|k| k.parse().ok())
                    .ok_or(format!(
                        "{source}/cases.csv line {}: atmosphere `{s}`",
                        li + 2
                    ))?,
            ),
        };
        let mut i = 17;
        let mut orbiter_dt_s = Vec::new();
        for _ in 0..orbiters {
            orbiter_dt_s.push(at(i)?);
            i += 1;
        }
        let mut flyby = Vec::new();
        for _ in 0..flybys {
            flyby.push(FlybyDraw {
                db_r_km: at(i)?,
                db_t_km: at(i + 1)?,
                dt_s: at(i + 2)?,
            });
            i += 3;
        }
        let mut at_events_dbm = Vec::new();
        let (mut e1, mut e5) = (Vec::new(), Vec::new());
        for _ in names {
            let mut a = [None; 5];
            for (j, slot) in a.iter_mut().enumerate() {
                *slot = opt(i + j)?;
            }
            at_events_dbm.push(a);
            e1.push(at(i + 5)?);
            e5.push(at(i + 6)?);
            i += 7;
        }
        let k = out.len();
        if k >= nc {
            return Err(format!("{source}: more rows in cases.csv than traces"));
        }
        let min_rx_dbm = (0..na)
            .map(|a| {
                (0..nt)
                    .map(|t| {
                        let o = 20 + 4 * ((k * na + a) * nt + t);
                        f32::from_le_bytes([traces[o], traces[o + 1], traces[o + 2], traces[o + 3]])
                    })
                    .collect()
            })
            .collect();
        out.push(CaseResult {
            case,
            draws: CaseDraws {
                atmosphere,
                dfpa_deg: at(7)?,
                dheading_deg: at(8)?,
                dspeed_m_s: at(9)?,
                dt_entry_s: at(10)?,
                aeroshell_cd_factor: at(11)?,
                parachute_cd_factor: at(12)?,
                trigger_factor: at(13)?,
                roll_deg: opt(14)?,
                wrist_amplitude_deg: at(15)?,
                wrist_phase_deg: opt(16)?,
                orbiter_dt_s,
                flyby,
            },
            events: EdlEvents {
                entry_s: 0.0,
                parachute_s: at(1)?,
                heatshield_s: at(2)?,
                legs_s: at(3)?,
                lander_separation_s: at(4)?,
                touchdown_s: at(5)?,
            },
            min_rx_dbm,
            at_events_dbm,
            min_elevation_1min_deg: e1,
            min_elevation_5min_deg: e5,
        });
    }
    if out.len() != nc {
        return Err(format!(
            "{source}: {} rows in cases.csv, {nc} cases in case_traces.f32",
            out.len()
        ));
    }
    Ok(out)
}
