//! Statistics of the entry loads of many flights (the Monte Carlo summaries of `target mc` and
//! `link mc`): one [`Summary`] per load over the flights, pooled.

use marsnet_stats::Summary;
use serde::Serialize;

use super::FlightLoads;

/// Statistics (mean, p99, max, …; [`Summary`]) of each entry load over a set of flights.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LoadsStats {
    /// Flights summarised.
    pub flights: usize,
    /// Peak deceleration, Earth g.
    pub peak_deceleration_g: Summary,
    /// Time of the peak deceleration, s on the flights' time axis.
    pub peak_deceleration_time_s: Summary,
    /// Altitude of the peak deceleration, km.
    pub peak_deceleration_altitude_km: Summary,
    /// Peak dynamic pressure, Pa.
    pub peak_dynamic_pressure_pa: Summary,
    /// Peak stagnation-point heat rate, W/cm².
    pub peak_heat_rate_w_cm2: Summary,
    /// Stagnation-point heat load, J/cm².
    pub heat_load_j_cm2: Summary,
}

impl LoadsStats {
    /// The statistics of `flights` (`None` without any, or with a non-finite load: a flight
    /// that did not come down has [`FlightLoads::UNAVAILABLE`] and belongs elsewhere).
    pub fn of<'f>(flights: impl IntoIterator<Item = &'f FlightLoads>) -> Option<Self> {
        let flights: Vec<&FlightLoads> = flights.into_iter().collect();
        let stat = |f: fn(&FlightLoads) -> f64| -> Option<Summary> {
            let v: Vec<f64> = flights.iter().map(|l| f(l)).collect();
            Summary::from_values(&v).ok()
        };
        Some(Self {
            flights: flights.len(),
            peak_deceleration_g: stat(|l| l.peak_deceleration_g)?,
            peak_deceleration_time_s: stat(|l| l.peak_deceleration_time_s)?,
            peak_deceleration_altitude_km: stat(|l| l.peak_deceleration_altitude_km)?,
            peak_dynamic_pressure_pa: stat(|l| l.peak_dynamic_pressure_pa)?,
            peak_heat_rate_w_cm2: stat(|l| l.peak_heat_rate_w_cm2)?,
            heat_load_j_cm2: stat(|l| l.heat_load_j_cm2)?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The statistics of known values, and `None` for none or a NaN (a missed flight).
    #[test]
    fn statistics_of_known_flights() {
        let flight = |g: f64| FlightLoads {
            peak_deceleration_g: g,
            peak_deceleration_time_s: 10.0 * g,
            peak_deceleration_altitude_km: 40.0,
            peak_dynamic_pressure_pa: 100.0 * g,
            peak_dynamic_pressure_time_s: 10.0 * g,
            peak_heat_rate_w_cm2: 2.0 * g,
            peak_heat_rate_time_s: 9.0 * g,
            heat_load_j_cm2: 50.0 * g,
        };
        let flights: Vec<FlightLoads> = [1.0, 2.0, 3.0, 6.0].map(flight).to_vec();
        let s = LoadsStats::of(&flights).expect("finite flights");
        println!(
            "expected 4 flights, mean 3 g, max 6 g; got {} flights, mean {} g, max {} g",
            s.flights, s.peak_deceleration_g.mean, s.peak_deceleration_g.max
        );
        assert_eq!(s.flights, 4);
        assert_eq!(s.peak_deceleration_g.mean, 3.0);
        assert_eq!(s.peak_deceleration_g.max, 6.0);
        assert_eq!(s.heat_load_j_cm2.max, 300.0);
        assert_eq!(s.peak_deceleration_time_s.min, 10.0);
        assert!(LoadsStats::of(&[]).is_none());
        assert!(LoadsStats::of(&[flight(1.0), FlightLoads::UNAVAILABLE]).is_none());
    }

    /// The columns are the serialized field names, in the same order as the values.
    #[test]
    fn columns_are_the_summary_keys_in_value_order() {
        let l = FlightLoads {
            peak_deceleration_g: 1.0,
            peak_deceleration_time_s: 2.0,
            peak_deceleration_altitude_km: 3.0,
            peak_dynamic_pressure_pa: 4.0,
            peak_dynamic_pressure_time_s: 5.0,
            peak_heat_rate_w_cm2: 6.0,
            peak_heat_rate_time_s: 7.0,
            heat_load_j_cm2: 8.0,
        };
        let json = serde_json::to_value(l).expect("serializes");
        for ((q, u), v) in FlightLoads::COLUMNS.iter().zip(l.values()) {
            let key = format!("{q}_{u}");
            assert_eq!(json[&key], serde_json::json!(v), "column {key}");
        }
    }
}
