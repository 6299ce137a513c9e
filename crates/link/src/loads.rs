//! Entry loads of the link EDL flights (issue 17, item 2): the [`FlightLoads`] that
//! [`crate::edl::fly_edl`] and [`crate::edl::fly_no_chute`] measure with
//! [`marsnet_dynamics::loads::LoadsMeter`] over every integrated phase (hypersonic entry, then
//! under the parachute with and without the heat shield; the kinematic powered descent has
//! no aerodynamic load), and their outputs:
//!
//! * `link design`: summary.json `results.loads` (the nominal, beside `events_s`) and
//!   `results.no_chute_loads` (the no-chute reference), loads.csv, one report line;
//! * `link mc`: per case in cases.csv ([`FlightLoads::COLUMNS`]), the statistics over cases
//!   ([`LoadsStats`]: mean, p99, max, …; `flights` = cases) in summary.json `results.loads`,
//!   one report line.
//!
//! Heating: Sutton–Graves with the aeroshell's `edl.aeroshell.nose_radius_m` (InSight
//! 0.6638 m) and the Mars constant of [`marsnet_dynamics::loads::SUTTON_GRAVES_K_MARS`].
//! Under the parachute the deceleration includes the deploy: the chute is fully open at once
//! (no inflation transient), so the deceleration jumps at deploy to q/β of the chute system.

use marsnet_dynamics::loads::{FlightLoads, LoadsStats};
use marsnet_stats::Summary;

/// The load column names ([`FlightLoads::COLUMNS`]: the summary.json keys).
pub fn headers() -> impl Iterator<Item = String> {
    FlightLoads::COLUMNS.iter().map(|(q, u)| format!("{q}_{u}"))
}

/// The `link mc` report line: mean / p99 / max of each load over the cases.
pub fn stats_report_line(s: &LoadsStats) -> String {
    let m = |s: &Summary, d: usize| format!("{:.d$} / {:.d$} / {:.d$}", s.mean, s.p99, s.max);
    format!(
        "entry loads over {} cases (mean / p99 / max): peak deceleration {} g at {} km, peak dynamic pressure {} Pa, peak heat rate {} W/cm2, heat load {} J/cm2",
        s.flights,
        m(&s.peak_deceleration_g, 2),
        m(&s.peak_deceleration_altitude_km, 1),
        m(&s.peak_dynamic_pressure_pa, 0),
        m(&s.peak_heat_rate_w_cm2, 1),
        m(&s.heat_load_j_cm2, 0)
    )
}

/// The `link design` report line of a flight's loads (`what`: "nominal", "no-chute").
pub fn report_line(what: &str, l: &FlightLoads) -> String {
    let [g, g_t, g_km, q, q_t, heat, heat_t, load] = l.values();
    format!(
        "entry loads, {what}: peak deceleration {g:.2} g at E+{g_t:.1} s, {g_km:.1} km; peak dynamic pressure {q:.0} Pa at E+{q_t:.1} s; peak heat rate {heat:.1} W/cm2 at E+{heat_t:.1} s; heat load {load:.0} J/cm2"
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The columns name the fields in order: each header, looked up in the flight's loads
    /// serialized with their serde names, holds the value [`FlightLoads::values`] puts in its column
    /// (InSight's nominal flight, whose eight numbers all differ).
    #[test]
    #[allow(clippy::unwrap_used)]
    fn columns_follow_the_fields() {
        let edl = crate::edl::fly_edl(
            &crate::edl::EdlConfig::insight(),
            &crate::edl::nominal_atmosphere().unwrap(),
        )
        .unwrap();
        let text = toml::to_string(&edl.loads).unwrap();
        let table: toml::Table = text.parse().unwrap();
        let names: Vec<String> = headers().collect();
        assert_eq!(names.len(), table.len());
        for (name, value) in names.iter().zip(edl.loads.values()) {
            assert_eq!(table[name.as_str()].as_float(), Some(value), "{name}");
        }
    }
}
