//! `target mc`: Table 4 and the variance decomposition on stdout; `trials.csv`,
//! `nominal_network.csv` and `decomposition.csv`.

use marsnet_output::{CsvTable, TextTable};
use marsnet_stats::Summary;

use crate::mc::decompose::Decomposition;
use crate::mc::record::{TrialRecord, to_csv};
use marsnet_dynamics::loads::LoadsStats;

use crate::mc::results::{NominalSite, TargetMcResults};
use crate::tables::loads;

/// Table 4, the entry-load statistics (probes of nose radius `nose_radius_m`) and the
/// decomposition, when run, as printed on stdout.
pub fn text(results: &TargetMcResults, seed: u64, nose_radius_m: f64) -> String {
    let r = &results.stats;
    let c = &r.counts;
    let mut t = TextTable::new(
        format!(
            "Network delivery Monte Carlo: {} trials (ok {}, missed {}, failed {}), seed {seed}  [Albert & Schaub Table 4]",
            r.trials, c.ok, c.missed, c.failed
        ),
        ["parameter", "mean", "min", "max", "3 sigma", "p50", "p99"],
    );
    for (s, label) in [
        (&r.center_error_km, "center error, km"),
        (&r.shape_error_km, "shape error, km"),
        (&r.min_separation_km, "min separation, km"),
        (&r.max_separation_km, "max separation, km"),
        (&r.avg_separation_km, "avg separation, km"),
    ] {
        // A statistic that is absent or not finite (written null) prints as "-".
        let f = |k: fn(&Summary) -> f64| {
            s.as_ref()
                .map(k)
                .filter(|v| v.is_finite())
                .map(|v| format!("{v:.3}"))
                .unwrap_or_else(|| "-".into())
        };
        t.push([
            label.to_string(),
            f(|s| s.mean),
            f(|s| s.min),
            f(|s| s.max),
            f(|s| s.three_sigma),
            f(|s| s.p50),
            f(|s| s.p99),
        ]);
    }
    let mut s = t.to_string();
    if let Some(w) = &r.worst_shape_trial {
        s.push_str(&format!(
            "worst shape: trial {} with shape error {:.3} km, center error {:.3} km\n",
            w.trial, w.shape_error_km, w.center_error_km
        ));
    }
    if let Some(l) = &r.loads {
        s.push_str(&loads_stats_text(l, nose_radius_m));
    }
    if let Some(d) = &results.decomposition {
        s.push_str(&decomposition_text(d));
    }
    s
}

fn decomposition_text(d: &Decomposition) -> String {
    let mut t = TextTable::new(
        format!(
            "Which dispersion drives the network error: {} samples per run (Sobol on {}); all sources: sigma(center) {:.3} km, sigma(shape) {:.3} km",
            d.samples, d.sobol_samples, d.all_center_sigma_km, d.all_shape_sigma_km
        ),
        [
            "source",
            "center: sigma alone, km",
            "share",
            "S1",
            "ST",
            "shape: sigma alone, km",
            "share",
            "S1",
            "ST",
        ],
    );
    for s in &d.sources {
        let center = share_cells(
            s.oat_center_sigma_km,
            s.oat_center_share,
            s.sobol_center_s1,
            s.sobol_center_st,
        );
        let shape = share_cells(
            s.oat_shape_sigma_km,
            s.oat_shape_share,
            s.sobol_shape_s1,
            s.sobol_shape_st,
        );
        t.push(
            std::iter::once(s.name.to_string())
                .chain(center)
                .chain(shape),
        );
    }
    t.to_string()
}

/// One error's columns of the decomposition table: σ with the source alone (km, 3 decimals),
/// its share and the Sobol indices S1 and ST (2 decimals).
fn share_cells(sigma_alone_km: f64, share: f64, s1: f64, st: f64) -> [String; 4] {
    [
        format!("{sigma_alone_km:.3}"),
        format!("{share:.2}"),
        format!("{s1:.2}"),
        format!("{st:.2}"),
    ]
}

/// `trials.csv`: one row per trial, probes in network order.
pub fn trials_csv(probes: &[String], records: &[TrialRecord]) -> String {
    to_csv(probes, records)
}

/// `nominal_network.csv`.
pub fn nominal_csv(nominal: &[NominalSite]) -> CsvTable {
    let header = ["probe", "lat_deg", "lon_deg"].map(String::from);
    let mut t = CsvTable::new(header.into_iter().chain(loads::headers("")));
    for s in nominal {
        let mut cells = vec![s.probe.as_str().into(), s.lat_deg.into(), s.lon_deg.into()];
        cells.extend(loads::cells(&s.loads));
        t.push(cells);
    }
    t
}

/// `decomposition.csv`.
pub fn decomposition_csv(d: &Decomposition) -> CsvTable {
    let mut t = CsvTable::new([
        "source",
        "oat_center_sigma_km",
        "oat_center_share",
        "sobol_center_s1",
        "sobol_center_st",
        "oat_shape_sigma_km",
        "oat_shape_share",
        "sobol_shape_s1",
        "sobol_shape_st",
    ]);
    for s in &d.sources {
        t.push(vec![
            s.name.into(),
            s.oat_center_sigma_km.into(),
            s.oat_center_share.into(),
            s.sobol_center_s1.into(),
            s.sobol_center_st.into(),
            s.oat_shape_sigma_km.into(),
            s.oat_shape_share.into(),
            s.sobol_shape_s1.into(),
            s.sobol_shape_st.into(),
        ]);
    }
    t
}

/// The loads statistics of `target mc` (mean, p99, max over every probe flight of the trials
/// whose probes all landed).
/// `nose_radius_m`: the probes' Sutton–Graves nose radius, shown in the title.
fn loads_stats_text(s: &LoadsStats, nose_radius_m: f64) -> String {
    let mut t = TextTable::new(
        format!(
            "Entry loads per probe flight: {} flights, Sutton-Graves nose radius {nose_radius_m} m",
            s.flights
        ),
        ["load", "mean", "p99", "max"],
    );
    let rows: [(&Summary, &str, usize); 5] = [
        (&s.peak_deceleration_g, "peak deceleration, g", 2),
        (
            &s.peak_deceleration_altitude_km,
            "altitude of peak deceleration, km",
            2,
        ),
        (&s.peak_dynamic_pressure_pa, "peak dynamic pressure, Pa", 1),
        (&s.peak_heat_rate_w_cm2, "peak heat rate, W/cm2", 3),
        (&s.heat_load_j_cm2, "heat load, J/cm2", 2),
    ];
    for (v, label, d) in rows {
        t.push([
            label.to_string(),
            format!("{:.d$}", v.mean),
            format!("{:.d$}", v.p99),
            format!("{:.d$}", v.max),
        ]);
    }
    t.to_string()
}
