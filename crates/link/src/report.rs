//! The human reports of `link design` and `link mc` (stdout), and their summary lines (the
//! `/log` topic of run.mcap), formed from the typed results only.

use marsnet_output::TextTable;

use crate::design::EVENT_KEYS;
use crate::mc::results::McResults;
use crate::scenario::{ApproachModel, EntrySource, LinkScenario};
use crate::summary::{DesignSummary, EventLink};
use marsnet_dynamics::arrival::EpochMode;

/// A value with `digits` decimals, `occ` without line of sight.
fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or_else(|| "occ".to_string(), |x| format!("{x:.digits$}"))
}

/// Which approach the run used: the arrival chain's launch, transfer, asymptote, aimpoint,
/// entry and site miss, or the stand-in entry state.
fn arrival_line(r: &DesignSummary) -> String {
    match &r.arrival {
        Some(a) => format!(
            "arrival chain ({} approach): launch {}, C3 {:.3} km2/s2, v_inf {:.4} km/s, incoming asymptote RA {:.2} deg Dec {:.2} deg; aimpoint |B| {:.1} km at {:.2} deg (B.R {:.1}, B.T {:.1} km); entry {} ({} epoch, {:+.1} s from the scenario's), FPA {:.3} deg; touchdown {:.4} N {:.4} E, {:.2} m from the site ({} iterations, {} EDL flights)",
            match a.approach {
                ApproachModel::Lambert => "Lambert",
                ApproachModel::NBody => "n-body",
            },
            a.launch_epoch_utc,
            a.c3_km2_s2,
            a.vinf_km_s,
            a.asymptote_ra_deg,
            a.asymptote_dec_deg,
            a.b_km,
            a.b_angle_deg,
            a.b_dot_r_km,
            a.b_dot_t_km,
            a.entry_epoch_utc,
            match a.entry_epoch {
                EpochMode::Free => "solved",
                EpochMode::Fixed => "fixed",
            },
            a.entry_epoch_shift_s,
            a.entry_fpa_deg,
            a.touchdown_lat_deg,
            a.touchdown_lon_deg,
            a.site_miss_m,
            a.iterations,
            a.flights
        ),
        None => {
            "arrival: the stand-in entry state of [edl.entry] (arrival.entry_state = \"scenario\")"
                .to_string()
        }
    }
}

/// The summary lines of `link design`: entry, events, approach, phasing window, flyby map,
/// roll sweep per Mars asset, sub-Mars point.
pub fn design_lines(sc: &LinkScenario, r: &DesignSummary) -> Vec<String> {
    let ev = &r.events_s;
    let c = &r.context;
    let mut lines = vec![
        format!(
            "entry {} at {:.4} N {:.4} E (solved for the site {:.3} N {:.3} E: miss {}), speed {:.0} m/s, FPA {:.2} deg, heading {:.1} deg",
            c.entry_epoch_utc,
            c.entry_lat_deg,
            c.entry_lon_deg,
            sc.mission.site_lat_deg,
            sc.mission.site_lon_deg,
            c.landing_site_miss_m
                .map_or("not solved".to_string(), |m| format!("{m:.1} m")),
            c.entry_speed_m_s,
            c.entry_fpa_deg,
            c.entry_heading_deg
        ),
        format!(
            "events, s since entry: parachute {:.1}, heat shield {:.1}, legs {:.1}, lander separation {:.1}, touchdown {:.1} ({})",
            ev.parachute,
            ev.heatshield,
            ev.legs,
            ev.lander_separation,
            ev.touchdown,
            c.touchdown_epoch_utc
        ),
        arrival_line(r),
        format!(
            "approach: v_inf {:.3} km/s from the entry state{}; lander B.R {:.0} km, B.T {:.0} km",
            c.lander_vinf_km_s,
            match (c.lambert_vinf_km_s, c.lambert_vinf_angle_deg) {
                (Some(v), Some(a)) =>
                    format!(" (Lambert launch -> entry: {v:.3} km/s, {a:.2} deg apart)"),
                _ => String::new(),
            },
            c.lander_b_km.0,
            c.lander_b_km.1
        ),
        match &r.mro_window {
            Some(m) => {
                let w = &m.window;
                format!(
                    "{} phasing window [Fig. 6]: mean anomaly at entry {:.2} to {:.2} deg ({:.2} deg wide); timing margin +/-{:.2} deg ({} s): target {:.2} to {:.2} deg, middle {:.2} deg (scenario uses {:.2})",
                    m.orbiter,
                    w.min_deg,
                    w.max_deg,
                    w.width_deg,
                    w.margin_deg,
                    sc.phasing.timing_margin_s,
                    w.target_min_deg,
                    w.target_max_deg,
                    w.middle_deg,
                    sc.orbiters
                        .iter()
                        .find(|o| o.name == m.orbiter)
                        .map_or(f64::NAN, |o| o.mean_anomaly_at_entry_deg)
                )
            }
            None => format!(
                "{} phasing window: none in {:.1}..{:.1} deg",
                sc.phasing.orbiter,
                sc.phasing.mean_anomaly_min_deg,
                sc.phasing.mean_anomaly_max_deg
            ),
        },
        format!(
            "{} target map [Fig. 7] (periapsis E+{:.0} s, {} x {} targets): {}",
            sc.marco_map.flyby,
            c.marco_periapsis_after_entry_s,
            c.marco_grid.0,
            c.marco_grid.1,
            r.marco_best
                .iter()
                .map(|b| format!(
                    "best {} B.R {:.0} km B.T {:.0} km min margin {:.2} dB",
                    b.name, b.b_r_km, b.b_t_km, b.min_margin_db
                ))
                .collect::<Vec<_>>()
                .join("; ")
        ),
    ];
    for s in &r.roll_sweep {
        lines.push(format!(
            "roll sweep {}: min margin parachute -> separation {} dB at roll {:.0} deg (best roll {:.1} dB); below threshold for {:.0} % of rolls",
            s.asset,
            opt(s.worst_margin_under_chute_db, 1),
            s.worst_roll_deg,
            s.best_margin_under_chute_db.unwrap_or(f64::NEG_INFINITY),
            100.0 * s.share_below_threshold_under_chute
        ));
    }
    lines.push(r.doppler.report_line());
    lines.push(crate::loads::report_line("nominal", &r.loads));
    lines.push(crate::loads::report_line(
        "no-chute reference",
        &r.no_chute_loads,
    ));
    if let (Some(a), Some(b)) = (r.sub_mars_point.first(), r.sub_mars_point.last()) {
        lines.push(format!(
            "sub-Mars point: {:.2} N {:.2} E at {} to {:.2} N {:.2} E at {} (Earth reception times)",
            a.lat_deg, a.lon_deg, a.epoch_utc, b.lat_deg, b.lon_deg, b.epoch_utc
        ));
    }
    lines
}

/// The stdout report of `link design`: the summary lines, the link at the events and the DTE
/// table (Wallace Table 1 columns).
pub fn design_report(sc: &LinkScenario, r: &DesignSummary) -> String {
    let mut t = TextTable::new(
        "Link at the events  [margin dB / range km / antenna angle deg / elevation deg; occ = no line of sight]",
        ["asset", "threshold dBm"]
            .into_iter()
            .map(String::from)
            .chain(EVENT_KEYS.iter().map(|k| k.to_string()))
            .collect::<Vec<_>>(),
    );
    for a in &r.assets {
        let mut row = vec![a.name.clone(), format!("{:.1}", a.threshold_dbm)];
        let e = &a.events;
        let cells: [&EventLink; 5] = [
            &e.entry,
            &e.parachute,
            &e.lander_separation,
            &e.td_plus_1min,
            &e.td_plus_5min,
        ];
        for s in cells {
            row.push(format!(
                "{} / {:.0} / {:.1} / {:.1}",
                opt(s.margin_db, 1),
                s.range_km,
                s.antenna_angle_deg,
                s.elevation_deg
            ));
        }
        t.push(row);
    }
    let per_date = match r.context.entry_state {
        EntrySource::Chain => "each launch date's own approach and EDL on the site",
        EntrySource::Scenario => "the stand-in EDL shifted to each entry epoch",
    };
    let mut dte = TextTable::new(
        format!("Direct-to-Earth geometry per launch date  [Wallace Table 1 columns; {per_date}]"),
        [
            "launch",
            "entry (UTC)",
            "antenna angle at entry, deg",
            "elevation at landing, deg",
            "at landing + 60 s, deg",
            "to 0 deg elevation, min",
            "entry FPA, deg",
            "v_inf, km/s",
        ],
    );
    for d in &r.dte {
        dte.push([
            d.launch_date.clone(),
            d.entry_epoch_utc.clone(),
            format!("{:.2}", d.antenna_angle_at_entry_deg),
            format!("{:.2}", d.earth_elevation_landing_deg),
            format!("{:.2}", d.earth_elevation_landing_plus_60s_deg),
            d.minutes_to_earth_set
                .map_or("> search".to_string(), |m| format!("{m:.1}")),
            format!("{:.3}", d.entry_fpa_deg),
            format!("{:.4}", d.vinf_km_s),
        ]);
    }
    let band = &sc.phasing.node_band_h;
    let band_label = match band.as_slice() {
        [lo, hi] => format!("width at node {} / {}", hhmm(*lo), hhmm(*hi)),
        _ => "width at the node band".to_string(),
    };
    let node = sc
        .orbiters
        .iter()
        .find(|o| o.name == sc.phasing.orbiter)
        .map_or(String::new(), |o| {
            format!(", ascending node {}", hhmm(o.ltan_h))
        });
    let mut mro = TextTable::new(
        format!(
            "{} geometry per launch date at the phasing-window middle  [Wallace Table 2 columns{node}]",
            sc.phasing.orbiter
        ),
        [
            "launch".to_string(),
            "window, deg".into(),
            "antenna angle at entry, deg".into(),
            "elevation at landing, deg".into(),
            "at landing + 60 s, deg".into(),
            "to 0 deg elevation, min".into(),
            band_label,
        ],
    );
    let f2 = |v: Option<f64>| v.map_or("-".to_string(), |x| format!("{x:.2}"));
    for m in &r.mro_table {
        mro.push([
            m.launch_date.clone(),
            format!("{:.2}", m.window_width_deg),
            f2(m.antenna_angle_at_entry_deg),
            f2(m.elevation_landing_deg),
            f2(m.elevation_landing_plus_60s_deg),
            m.minutes_to_set
                .map_or("> search".to_string(), |x| format!("{x:.1}")),
            m.window_width_band_deg
                .iter()
                .map(|w| format!("{w:.2}"))
                .collect::<Vec<_>>()
                .join(" / "),
        ]);
    }
    let mut text = design_lines(sc, r).join("\n");
    text.push_str("\n\n");
    text.push_str(&t.to_string());
    text.push('\n');
    text.push_str(&dte.to_string());
    text.push('\n');
    text.push_str(&mro.to_string());
    text
}

/// Hours as `HH:MM`.
fn hhmm(h: f64) -> String {
    let m = (h * 60.0).round() as i64;
    format!("{:02}:{:02}", m.div_euclid(60), m.rem_euclid(60))
}

/// Table 3 rows: metric key and label.
const MC_ROWS: [(&str, &str); 7] = [
    ("link_at_entry_db", "Link at entry interface, dB"),
    ("link_at_parachute_db", "Link at chute deploy, dB"),
    (
        "link_at_lander_separation_db",
        "Link at lander separation, dB",
    ),
    ("link_at_td_plus_1min_db", "Link at touchdown + 1 min, dB"),
    ("link_at_td_plus_5min_db", "Link at touchdown + 5 min, dB"),
    (
        "min_elevation_td_to_td_plus_1min_deg",
        "Min elevation TD to TD + 1 min, deg",
    ),
    (
        "min_elevation_td_to_td_plus_5min_deg",
        "Min elevation TD to TD + 5 min, deg",
    ),
];

/// The first line of the `link mc` report: cases, seed and event-time percentiles (also the
/// `/log` line of run.mcap).
pub fn mc_headline(r: &McResults) -> String {
    let e = &r.event_times;
    format!(
        "{} cases, seed {}; event times, s since entry (1st / 50th / 99th percentile): parachute {:.1} / {:.1} / {:.1}, lander separation {:.1} / {:.1} / {:.1}, touchdown {:.1} / {:.1} / {:.1}",
        r.cases,
        r.seed,
        e.parachute.p1_s,
        e.parachute.p50_s,
        e.parachute.p99_s,
        e.lander_separation.p1_s,
        e.lander_separation.p50_s,
        e.lander_separation.p99_s,
        e.touchdown.p1_s,
        e.touchdown.p50_s,
        e.touchdown.p99_s
    )
}

/// The stdout report of `link mc`: the headline, Table 3 and the worst-case time below
/// threshold per asset.
pub fn mc_report(r: &McResults) -> String {
    let mut text = mc_headline(r);
    text.push_str("\n\n");
    let assets: Vec<&str> = r.below_threshold.iter().map(|b| b.asset.as_str()).collect();
    let mut t = TextTable::new(
        "Margin to requirement: 1st percentile minus beard, dB; minimum elevation, deg (1st percentile)  [Wallace Table 3]",
        std::iter::once("metric")
            .chain(assets.iter().copied())
            .map(String::from)
            .collect::<Vec<_>>(),
    );
    for (key, label) in MC_ROWS {
        let mut row = vec![label.to_string()];
        for a in &assets {
            let v = r
                .metrics
                .iter()
                .find(|m| m.asset == *a && m.metric == key)
                .and_then(|m| m.value);
            row.push(opt(v, 1));
        }
        t.push(row);
    }
    text.push_str(&t.to_string());
    let below: Vec<String> = r
        .below_threshold
        .iter()
        .map(|b| format!("{} {} s", b.asset, b.worst_below_threshold_s))
        .collect();
    text.push_str(&format!(
        "\nworst case (1st percentile - beard) below threshold, seconds of the timeline: {}\n",
        below.join(", ")
    ));
    text.push_str(&mc_doppler_line(r));
    text.push('\n');
    if let Some(l) = &r.loads {
        text.push_str(&crate::loads::stats_report_line(l));
        text.push('\n');
    }
    text
}

/// The Doppler line of the `link mc` report: per Earth station min / median / max over cases
/// of the net shift entry → touchdown and of the deploy jumps against the no-chute reference
/// (Wallace et al.: "a minimum +200 Hz jump") and against the nominal.
pub fn mc_doppler_line(r: &McResults) -> String {
    let d = &r.doppler;
    let three = |s: &crate::mc::doppler_results::Spread| {
        format!("{:+.0} / {:+.0} / {:+.0}", s.min, s.p50, s.max)
    };
    let stations: Vec<String> = d
        .stations
        .iter()
        .map(|s| {
            format!(
                "{}: net entry->TD {} Hz, chute jump vs no-chute {} Hz, vs nominal {} Hz",
                s.name,
                three(&s.net_shift_entry_to_td_hz),
                three(&s.chute_jump_vs_no_chute_hz),
                three(&s.chute_jump_vs_nominal_hz)
            )
        })
        .collect();
    format!(
        "Doppler {:.3} MHz, min / median / max over cases [Figs. 17-19]: {}",
        d.carrier_hz / 1e6,
        stations.join("; ")
    )
}
