//! The CSV tables of `link design` and `link mc` (30-link.md outputs), one builder per file,
//! from the design and the typed results.

use marsnet_output::CsvTable;

use crate::design::{EVENT_KEYS, LinkDesign};
use crate::edl::Antenna;
use crate::mc::results::McResults;
use crate::phasing::PhasingMap;
use crate::relay::AssetKind;

/// events.csv: per asset, the link at the events of [`EVENT_KEYS`].
pub fn events_csv(d: &LinkDesign) -> CsvTable {
    let mut t = CsvTable::new([
        "asset",
        "event",
        "t_since_entry_s",
        "rx_dbm",
        "margin_db",
        "range_km",
        "antenna_angle_deg",
        "clock_angle_deg",
        "elevation_deg",
        "occulted",
    ]);
    for a in &d.assets {
        for ((k, s), te) in EVENT_KEYS.iter().zip(&a.at_events).zip(d.event_times_s) {
            t.push(vec![
                a.asset.name.as_str().into(),
                (*k).into(),
                te.into(),
                s.rx_dbm().unwrap_or(f64::NAN).into(),
                s.margin_db().unwrap_or(f64::NAN).into(),
                (s.range_m() / 1e3).into(),
                s.tx_cone_deg.into(),
                s.tx_clock_deg.into(),
                s.elevation_deg.into(),
                s.occulted.into(),
            ]);
        }
    }
    t
}

/// links.csv: per asset, the link on the timeline grid with the terms of the link equation.
pub fn links_csv(d: &LinkDesign) -> CsvTable {
    let mut t = CsvTable::new([
        "asset",
        "t_since_entry_s",
        "antenna",
        "rx_dbm",
        "margin_db",
        "occulted",
        "range_km",
        "antenna_angle_deg",
        "clock_angle_deg",
        "rx_cone_deg",
        "elevation_deg",
        "station_mars_elevation_deg",
        "eirp_dbm",
        "g_tx_dbic",
        "g_rx_dbic",
        "free_space_loss_db",
        "plasma_loss_db",
        "link_equation_rx_dbm",
    ]);
    for a in &d.assets {
        for s in &a.series {
            t.push(vec![
                a.asset.name.as_str().into(),
                s.t_s.into(),
                match s.antenna {
                    Antenna::BackshellWpa => "wpa",
                    Antenna::LanderHelix => "helix",
                }
                .into(),
                s.rx_dbm().unwrap_or(f64::NAN).into(),
                s.margin_db().unwrap_or(f64::NAN).into(),
                s.occulted.into(),
                (s.range_m() / 1e3).into(),
                s.tx_cone_deg.into(),
                s.tx_clock_deg.into(),
                s.rx_cone_deg.into(),
                s.elevation_deg.into(),
                if a.asset.kind == AssetKind::Station {
                    s.station_elevation_deg
                } else {
                    f64::NAN
                }
                .into(),
                s.terms.eirp_dbm.into(),
                s.terms.g_tx_dbic.into(),
                s.terms.g_rx_dbic.into(),
                s.terms.free_space_loss_db.into(),
                s.terms.plasma_loss_db.into(),
                s.terms.rx_dbm.into(),
            ]);
        }
    }
    t
}

/// doppler.csv: per asset, the Doppler shift of the lander's carrier on the timeline grid
/// (emission time), nominal and no-chute reference, Hz (positive = approaching).
pub fn doppler_csv(d: &LinkDesign) -> CsvTable {
    let mut t = CsvTable::new([
        "asset",
        "t_since_entry_s",
        "nominal_hz",
        "no_chute_hz",
        "nominal_minus_no_chute_hz",
        "light_time_s",
    ]);
    let p = &d.doppler;
    for a in &p.assets {
        for (k, &time) in p.times_s.iter().enumerate() {
            let (nom, refr) = (a.nominal_hz[k], a.no_chute_hz[k]);
            t.push(vec![
                a.name.as_str().into(),
                time.into(),
                nom.into(),
                refr.into(),
                (nom - refr).into(),
                a.light_time_s[k].into(),
            ]);
        }
    }
    t
}

/// dte.csv: the direct-to-Earth geometry per launch date (Wallace Table 1 columns).
pub fn dte_csv(d: &LinkDesign) -> CsvTable {
    let mut t = CsvTable::new([
        "launch_date",
        "entry_epoch_utc",
        "antenna_angle_at_entry_deg",
        "earth_elevation_landing_deg",
        "earth_elevation_landing_plus_60s_deg",
        "minutes_to_earth_set",
        "entry_fpa_deg",
        "vinf_km_s",
    ]);
    for r in &d.dte {
        t.push(vec![
            r.launch_date.as_str().into(),
            r.entry_epoch_utc.as_str().into(),
            r.antenna_angle_at_entry_deg.into(),
            r.earth_elevation_landing_deg.into(),
            r.earth_elevation_landing_plus_60s_deg.into(),
            r.minutes_to_earth_set.unwrap_or(f64::NAN).into(),
            r.entry_fpa_deg.into(),
            r.vinf_km_s.into(),
        ]);
    }
    t
}

/// mro_table.csv: the phased orbiter's geometry per launch date at the window middle (Wallace
/// Table 2 columns) and the window width at the ends of the node-time band.
pub fn mro_csv(d: &LinkDesign) -> CsvTable {
    let mut t = CsvTable::new([
        "launch_date",
        "window_width_deg",
        "window_min_deg",
        "window_max_deg",
        "antenna_angle_at_entry_deg",
        "elevation_landing_deg",
        "elevation_landing_plus_60s_deg",
        "minutes_to_set",
        "window_width_at_node_band_low_deg",
        "window_width_at_node_band_high_deg",
    ]);
    let nan = |v: Option<f64>| v.unwrap_or(f64::NAN);
    for r in &d.mro_table {
        let band = |k: usize| r.window_width_band_deg.get(k).copied().unwrap_or(f64::NAN);
        t.push(vec![
            r.launch_date.as_str().into(),
            r.window_width_deg.into(),
            nan(r.window_min_deg).into(),
            nan(r.window_max_deg).into(),
            nan(r.antenna_angle_at_entry_deg).into(),
            nan(r.elevation_landing_deg).into(),
            nan(r.elevation_landing_plus_60s_deg).into(),
            nan(r.minutes_to_set).into(),
            band(0).into(),
            band(1).into(),
        ]);
    }
    t
}

/// launch_period.csv: each launch date's arrival (Lambert approach, aimpoint, entry, site
/// miss); no rows with the stand-in entry state.
pub fn launch_period_csv(d: &LinkDesign) -> CsvTable {
    let mut t = CsvTable::new([
        "launch_epoch_utc",
        "entry_epoch_utc",
        "entry_epoch_shift_s",
        "c3_km2_s2",
        "vinf_km_s",
        "asymptote_ra_deg",
        "asymptote_dec_deg",
        "b_km",
        "b_angle_deg",
        "b_dot_r_km",
        "b_dot_t_km",
        "entry_fpa_deg",
        "touchdown_lat_deg",
        "touchdown_lon_deg",
        "site_miss_m",
    ]);
    for a in &d.launch_period {
        t.push(vec![
            a.launch_epoch_utc.as_str().into(),
            a.entry_epoch_utc.as_str().into(),
            a.entry_epoch_shift_s.into(),
            a.c3_km2_s2.into(),
            a.vinf_km_s.into(),
            a.asymptote_ra_deg.into(),
            a.asymptote_dec_deg.into(),
            a.b_km.into(),
            a.b_angle_deg.into(),
            a.b_dot_r_km.into(),
            a.b_dot_t_km.into(),
            a.entry_fpa_deg.into(),
            a.touchdown_lat_deg.into(),
            a.touchdown_lon_deg.into(),
            a.site_miss_m.into(),
        ]);
    }
    t
}

/// sub_mars_point.csv: the sub-Mars point at Earth reception times.
pub fn sub_mars_csv(d: &LinkDesign) -> CsvTable {
    let mut t = CsvTable::new([
        "epoch_utc",
        "spacecraft_t_since_entry_s",
        "lat_deg",
        "lon_deg",
    ]);
    for r in &d.sub_mars {
        t.push(vec![
            r.epoch_utc.as_str().into(),
            r.spacecraft_t_s.into(),
            r.lat_deg.into(),
            r.lon_deg.into(),
        ]);
    }
    t
}

/// phasing_map.csv: the phasing map cells (Wallace Fig. 6).
pub fn phasing_csv(p: &PhasingMap) -> CsvTable {
    let mut t = CsvTable::new([
        "mean_anomaly_at_entry_deg",
        "t_since_entry_s",
        "range_km",
        "antenna_angle_deg",
        "elevation_deg",
        "class_code",
        "row_meets_guidelines",
    ]);
    let nc = p.times_s.len();
    for (i, m) in p.mean_anomaly_deg.iter().enumerate() {
        for (j, tt) in p.times_s.iter().enumerate() {
            let k = i * nc + j;
            t.push(vec![
                (*m).into(),
                (*tt).into(),
                p.range_km[k].into(),
                p.antenna_angle_deg[k].into(),
                p.elevation_deg[k].into(),
                usize::from(p.class[k].code()).into(),
                p.row_ok[i].into(),
            ]);
        }
    }
    t
}

/// marco_map.csv: the flyby target map cells (Wallace Fig. 7).
pub fn marco_csv(d: &LinkDesign) -> CsvTable {
    let m = &d.marco;
    let mut t = CsvTable::new(["b_r_km", "b_t_km", "min_margin_db"]);
    let nc = m.b_t_km.len();
    for (i, r) in m.b_r_km.iter().enumerate() {
        for (j, bt) in m.b_t_km.iter().enumerate() {
            t.push(vec![
                (*r).into(),
                (*bt).into(),
                m.min_margin_db[i * nc + j].unwrap_or(f64::NAN).into(),
            ]);
        }
    }
    t
}

/// traces.csv: per asset and grid time, the percentile traces of the minimum received power
/// in the previous window, the worst case and the threshold.
pub fn traces_csv(r: &McResults) -> CsvTable {
    let mut traces = CsvTable::new([
        "asset",
        "t_since_entry_s",
        "p1_dbm",
        "p50_dbm",
        "p99_dbm",
        "worst_dbm",
        "threshold_dbm",
    ]);
    for tr in &r.traces {
        for (i, t) in r.times_s.iter().enumerate() {
            let v = |x: &[Option<f64>]| x.get(i).copied().flatten().unwrap_or(f64::NAN);
            traces.push(vec![
                tr.asset.as_str().into(),
                (*t).into(),
                v(&tr.p1_dbm).into(),
                v(&tr.p50_dbm).into(),
                v(&tr.p99_dbm).into(),
                v(&tr.worst_dbm).into(),
                tr.threshold_dbm.into(),
            ]);
        }
    }
    traces
}

/// metrics.csv: the Table 3 cells.
pub fn metrics_csv(r: &McResults) -> CsvTable {
    let mut metrics = CsvTable::new(["asset", "metric", "value"]);
    for m in &r.metrics {
        metrics.push(vec![
            m.asset.as_str().into(),
            m.metric.as_str().into(),
            m.value.unwrap_or(f64::NAN).into(),
        ]);
    }
    metrics
}

/// doppler_traces.csv (`link mc`): per Earth station and grid time, the nominal and no-chute
/// Doppler shifts and the percentiles over cases of each case's difference from both, Hz.
pub fn mc_doppler_csv(r: &McResults) -> CsvTable {
    let mut header = vec![
        "station".to_string(),
        "t_since_entry_s".into(),
        "nominal_hz".into(),
        "no_chute_hz".into(),
    ];
    for against in ["vs_nominal", "vs_no_chute"] {
        for p in ["min", "p1", "p50", "p99", "max"] {
            header.push(format!("{against}_{p}_hz"));
        }
    }
    let mut t = CsvTable::new(header);
    for s in &r.doppler.stations {
        let tr = &s.traces;
        for (k, &time) in r.times_s.iter().enumerate() {
            let mut row = vec![
                s.name.as_str().into(),
                time.into(),
                tr.nominal_hz[k].into(),
                tr.no_chute_hz[k].into(),
            ];
            for p in [&tr.vs_nominal, &tr.vs_no_chute] {
                row.extend([p.min[k], p.p1[k], p.p50[k], p.p99[k], p.max[k]].map(Into::into));
            }
            t.push(row);
        }
    }
    t
}

/// loads.csv (`link design`): the entry loads of the nominal flight and of the no-chute
/// reference ([`marsnet_dynamics::loads::FlightLoads::COLUMNS`]).
pub fn loads_csv(d: &LinkDesign) -> CsvTable {
    let mut t = CsvTable::new(std::iter::once("flight".to_string()).chain(crate::loads::headers()));
    for (name, l) in [
        ("nominal", &d.track.edl.loads),
        ("no_chute", &d.doppler.no_chute.loads),
    ] {
        let mut row = vec![name.into()];
        row.extend(l.values().map(Into::into));
        t.push(row);
    }
    t
}
