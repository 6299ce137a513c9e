//! `marsnet link ...`: glue between the CLI and the `marsnet-link` library.

use marsnet_link::design::{self, EVENT_KEYS, LinkDesign};
use marsnet_link::phasing::PhasingMap;
use marsnet_link::relay::AssetKind;
use marsnet_link::scenario::LinkScenario;
use marsnet_link::summary::design_summary;
use marsnet_output::{CsvTable, TextTable};

use crate::cli::{LinkCommand, LinkMcArgs, RunArgs};
use crate::exit::Failure;
use crate::run::start;
use crate::ui::Ui;

/// Dispatch a `link` subcommand.
pub fn run(cmd: &LinkCommand, ui: &Ui) -> Result<(), Failure> {
    match cmd {
        LinkCommand::Design(args) => design_cmd(args, ui),
        LinkCommand::Mc(args) => mc_cmd(args, ui),
    }
}

fn design_cmd(args: &RunArgs, ui: &Ui) -> Result<(), Failure> {
    let run = start::<LinkScenario>("link", "design", args)?;
    let sc = &run.loaded.scenario;
    ui.note(format!(
        "link design: scenario {}, entry {}, {} assets, phasing map {} x {}, flyby map {} x {}",
        run.loaded.name,
        sc.mission.entry_utc,
        sc.asset_names().len(),
        sc.phasing.rows,
        sc.phasing.columns,
        sc.marco_map.points,
        sc.marco_map.points
    ));
    let d = design::run(sc).map_err(|e| Failure::Analysis(e.into()))?;
    let out = &run.out;
    let csv = |name: &str, t: &CsvTable| out.write_csv(name, t).map_err(anyhow::Error::from);
    csv("events.csv", &events_csv(&d))?;
    csv("links.csv", &links_csv(&d))?;
    csv("dte.csv", &dte_csv(&d))?;
    csv("sub_mars_point.csv", &sub_mars_csv(&d))?;
    csv("phasing_map.csv", &phasing_csv(&d.phasing))?;
    csv("marco_map.csv", &marco_csv(&d))?;
    let report = report_text(sc, &d);
    let mut log = run.open_mcap(None)?;
    marsnet_link::foxglove_log::write_design(&mut log, &d, &report.summary_lines)
        .map_err(anyhow::Error::from)?;
    log.finish().map_err(anyhow::Error::from)?;
    crate::plots::link::design(&out.path().join("plots"), &d).map_err(anyhow::Error::from)?;
    print!("{}", report.text);
    let summary = design_summary(&d, sc.timeline.relay_start_s);
    let dir = run.finish(None, &summary)?;
    ui.note(format!("wrote {}", dir.display()));
    ui.report_files(&dir);
    Ok(())
}

struct Report {
    text: String,
    summary_lines: Vec<String>,
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or_else(|| "occ".to_string(), |x| format!("{x:.digits$}"))
}

fn report_text(sc: &LinkScenario, d: &LinkDesign) -> Report {
    let ev = d.track.edl.events;
    let e = &d.track.edl.config.entry;
    let mut lines = vec![
        format!(
            "entry {} at {:.4} N {:.4} E (solved for the site {:.3} N {:.3} E: miss {}), speed {:.0} m/s, FPA {:.2} deg, heading {:.1} deg",
            marsnet_dynamics::time::format_utc(d.entry_tdb_s),
            e.lat_deg,
            e.lon_deg,
            sc.mission.site_lat_deg,
            sc.mission.site_lon_deg,
            d.site_solution
                .map_or("not solved".to_string(), |s| format!("{:.1} m", s.0)),
            e.speed_m_s,
            e.fpa_deg,
            e.heading_deg
        ),
        format!(
            "events, s since entry: parachute {:.1}, heat shield {:.1}, legs {:.1}, lander separation {:.1}, touchdown {:.1} ({})",
            ev.parachute_s,
            ev.heatshield_s,
            ev.legs_s,
            ev.lander_separation_s,
            ev.touchdown_s,
            marsnet_dynamics::time::format_utc(d.entry_tdb_s + ev.touchdown_s)
        ),
        format!(
            "approach: v_inf {:.3} km/s from the entry state{}; lander B.R {:.0} km, B.T {:.0} km",
            d.approach.vinf_icrf_m_s.norm() / 1e3,
            d.lambert_vinf_icrf_m_s.map_or(String::new(), |v| format!(
                " (Lambert launch -> entry: {:.3} km/s, {:.2} deg apart)",
                v.norm() / 1e3,
                v.angle(&d.approach.vinf_icrf_m_s).to_degrees()
            )),
            d.approach.b_r_m / 1e3,
            d.approach.b_t_m / 1e3
        ),
        match &d.phasing.window {
            Some(w) => format!(
                "{} phasing window [Fig. 6]: mean anomaly at entry {:.2} to {:.2} deg ({:.2} deg wide); timing margin +/-{:.2} deg ({} s): target {:.2} to {:.2} deg, middle {:.2} deg (scenario uses {:.2})",
                d.phasing.orbiter,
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
                    .find(|o| o.name == d.phasing.orbiter)
                    .map_or(f64::NAN, |o| o.mean_anomaly_at_entry_deg)
            ),
            None => format!(
                "{} phasing window: none in {:.1}..{:.1} deg",
                d.phasing.orbiter, sc.phasing.mean_anomaly_min_deg, sc.phasing.mean_anomaly_max_deg
            ),
        },
        format!(
            "{} target map [Fig. 7] (periapsis E+{:.0} s, {} x {} targets): {}",
            d.marco.flyby,
            d.marco.periapsis_after_entry_s,
            d.marco.b_r_km.len(),
            d.marco.b_t_km.len(),
            d.marco
                .best
                .iter()
                .map(|b| format!(
                    "best {} B.R {:.0} km B.T {:.0} km min margin {:.2} dB",
                    b.name, b.b_r_km, b.b_t_km, b.min_margin_db
                ))
                .collect::<Vec<_>>()
                .join("; ")
        ),
    ];
    let mut t = TextTable::new(
        "Link at the events  [margin dB / range km / antenna angle deg / elevation deg; occ = no line of sight]",
        ["asset", "threshold dBm"]
            .into_iter()
            .map(String::from)
            .chain(EVENT_KEYS.iter().map(|k| k.to_string()))
            .collect::<Vec<_>>(),
    );
    for a in &d.assets {
        let mut row = vec![
            a.asset.name.clone(),
            format!("{:.1}", a.asset.params.threshold_dbm),
        ];
        for s in &a.at_events {
            row.push(format!(
                "{} / {:.0} / {:.1} / {:.1}",
                opt(s.margin_db(), 1),
                s.range_m() / 1e3,
                s.tx_cone_deg,
                s.elevation_deg
            ));
        }
        t.push(row);
    }
    let mut dte = TextTable::new(
        "Direct-to-Earth geometry per launch date  [Wallace Table 1 columns; the nominal EDL shifted to each entry epoch]",
        [
            "launch",
            "entry (UTC)",
            "antenna angle at entry, deg",
            "elevation at landing, deg",
            "at landing + 60 s, deg",
            "to 0 deg elevation, min",
        ],
    );
    for r in &d.dte {
        dte.push([
            r.launch_date.clone(),
            r.entry_epoch_utc.clone(),
            format!("{:.2}", r.antenna_angle_at_entry_deg),
            format!("{:.2}", r.earth_elevation_landing_deg),
            format!("{:.2}", r.earth_elevation_landing_plus_60s_deg),
            r.minutes_to_earth_set
                .map_or("> search".to_string(), |m| format!("{m:.1}")),
        ]);
    }
    for r in &d.roll_sweep {
        let s = marsnet_link::summary::roll_summary(r);
        let best = r
            .min_margin_under_chute_db
            .iter()
            .filter_map(|v| *v)
            .fold(f64::NEG_INFINITY, f64::max);
        lines.push(format!(
            "roll sweep {}: min margin parachute -> separation {} dB at roll {:.0} deg (best roll {:.1} dB); below threshold for {:.0} % of rolls",
            r.asset,
            opt(s.worst_margin_under_chute_db, 1),
            s.worst_roll_deg,
            best,
            100.0 * s.share_below_threshold_under_chute
        ));
    }
    if let (Some(a), Some(b)) = (d.sub_mars.first(), d.sub_mars.last()) {
        lines.push(format!(
            "sub-Mars point: {:.2} N {:.2} E at {} to {:.2} N {:.2} E at {} (Earth reception times)",
            a.lat_deg, a.lon_deg, a.epoch_utc, b.lat_deg, b.lon_deg, b.epoch_utc
        ));
    }
    let mut text = lines.join("\n");
    text.push_str("\n\n");
    text.push_str(&t.to_string());
    text.push('\n');
    text.push_str(&dte.to_string());
    Report {
        text,
        summary_lines: lines,
    }
}

fn events_csv(d: &LinkDesign) -> CsvTable {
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

fn links_csv(d: &LinkDesign) -> CsvTable {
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
                    marsnet_link::edl::Antenna::BackshellWpa => "wpa",
                    marsnet_link::edl::Antenna::LanderHelix => "helix",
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

fn dte_csv(d: &LinkDesign) -> CsvTable {
    let mut t = CsvTable::new([
        "launch_date",
        "entry_epoch_utc",
        "antenna_angle_at_entry_deg",
        "earth_elevation_landing_deg",
        "earth_elevation_landing_plus_60s_deg",
        "minutes_to_earth_set",
    ]);
    for r in &d.dte {
        t.push(vec![
            r.launch_date.as_str().into(),
            r.entry_epoch_utc.as_str().into(),
            r.antenna_angle_at_entry_deg.into(),
            r.earth_elevation_landing_deg.into(),
            r.earth_elevation_landing_plus_60s_deg.into(),
            r.minutes_to_earth_set.unwrap_or(f64::NAN).into(),
        ]);
    }
    t
}

fn sub_mars_csv(d: &LinkDesign) -> CsvTable {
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

fn phasing_csv(p: &PhasingMap) -> CsvTable {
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

fn marco_csv(d: &LinkDesign) -> CsvTable {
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

fn mc_cmd(args: &LinkMcArgs, ui: &Ui) -> Result<(), Failure> {
    let shard = args.shard.unwrap_or_else(marsnet_stats::Shard::whole);
    let run_args = crate::run::mc_run_args(
        &args.run,
        &[
            ("mc.cases", args.cases.map(|t| t.to_string())),
            ("mc.seed", args.seed.map(|s| s.to_string())),
        ],
        shard,
        "link-mc",
    )?;
    let run = start::<LinkScenario>("link", "mc", &run_args)?;
    let sc = &run.loaded.scenario;
    let cases = shard.trials(sc.mc.cases as u64);
    if cases.is_empty() {
        return Err(Failure::Input(anyhow::anyhow!(
            "shard {shard} of {} cases holds no case",
            sc.mc.cases
        )));
    }
    ui.note(format!(
        "link mc: scenario {}, {} cases{}, seed {}, atmosphere {:?}",
        run.loaded.name,
        sc.mc.cases,
        if shard == marsnet_stats::Shard::whole() {
            String::new()
        } else {
            format!(" (shard {shard})")
        },
        sc.mc.seed,
        sc.mc.atmosphere
    ));
    let (eph, entry) = design::ephemeris(sc).map_err(|e| Failure::Input(e.into()))?;
    let d = design::run_with(sc, &eph, entry).map_err(|e| Failure::Analysis(e.into()))?;
    let progress = marsnet_stats::ProgressOptions {
        enabled: !ui.quiet,
        label: "cases".into(),
    };
    let ep = marsnet_link::relay::Epoch {
        eph: &eph,
        entry_tdb_s: entry,
    };
    let records = marsnet_link::mc::run_cases(sc, &d, ep, &cases, &progress)
        .map_err(|e| Failure::Analysis(e.into()))?;
    let results = marsnet_link::mc::results_of(sc, &d, &records);
    let mut value = mc_summary(sc, &results)?;
    crate::run::mark_shard(&mut value, shard, sc.mc.cases);
    let text = mc_text(&results);
    let log = run.open_mcap(Some(sc.mc.seed))?;
    write_mc_outputs(&run.out, log, sc, &d, &results, &records, &text)?;
    print!("{text}");
    let seed = sc.mc.seed;
    let dir = run.finish(Some(seed), &value)?;
    ui.note(format!("wrote {}", dir.display()));
    ui.report_files(&dir);
    Ok(())
}

/// summary.json `results` of `link mc` (30-link.md: `cases`, `metrics`).
pub fn mc_summary(
    sc: &LinkScenario,
    r: &marsnet_link::mc::results::McResults,
) -> Result<serde_json::Value, Failure> {
    Ok(serde_json::json!({
        "cases": r.cases,
        "seed": r.seed,
        "metrics": r.metrics,
        "event_times_s": r.event_times,
        "beard_db": {"wpa": sc.mc.beard_wpa_db, "helix": sc.mc.beard_helix_db},
        "window_s": sc.mc.window_s,
        "thresholds_dbm": r.traces.iter().map(|t| (t.asset.clone(), t.threshold_dbm)).collect::<std::collections::BTreeMap<_, _>>(),
    }))
}

/// The text report of `link mc`.
pub fn mc_text(r: &marsnet_link::mc::results::McResults) -> String {
    let e = &r.event_times;
    let mut text = format!(
        "{} cases, seed {}; event times, s since entry (1st / 50th / 99th percentile): parachute {:.1} / {:.1} / {:.1}, lander separation {:.1} / {:.1} / {:.1}, touchdown {:.1} / {:.1} / {:.1}\n\n",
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
    );
    let assets: Vec<String> = r.traces.iter().map(|t| t.asset.clone()).collect();
    let mut t = TextTable::new(
        "Margin to requirement: 1st percentile minus beard, dB; minimum elevation, deg (1st percentile)  [Wallace Table 3]",
        std::iter::once("metric".to_string())
            .chain(assets.iter().cloned())
            .collect::<Vec<_>>(),
    );
    let rows = [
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
    for (key, label) in rows {
        let mut row = vec![label.to_string()];
        for a in &assets {
            let v = r
                .metrics
                .iter()
                .find(|m| &m.asset == a && m.metric == key)
                .and_then(|m| m.value);
            row.push(opt(v, 1));
        }
        t.push(row);
    }
    text.push_str(&t.to_string());
    let mut below = Vec::new();
    for tr in &r.traces {
        let n = tr
            .worst_dbm
            .iter()
            .zip(&r.times_s)
            .filter(|(w, _)| w.is_none_or(|w| w < tr.threshold_dbm))
            .count();
        below.push(format!("{} {} s", tr.asset, n));
    }
    text.push_str(&format!(
        "\nworst case (1st percentile - beard) below threshold, seconds of the timeline: {}\n",
        below.join(", ")
    ));
    text
}

/// The files of a `link mc` run (shared with `marsnet merge`).
pub fn write_mc_outputs(
    out: &marsnet_output::OutputDir,
    mut log: marsnet_output::McapLog,
    sc: &LinkScenario,
    d: &LinkDesign,
    r: &marsnet_link::mc::results::McResults,
    records: &[marsnet_link::mc::case::CaseResult],
    text: &str,
) -> Result<(), Failure> {
    let names: Vec<String> = d.assets.iter().map(|a| a.asset.name.clone()).collect();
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
            let v = |x: &[Option<f64>]| x[i].unwrap_or(f64::NAN);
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
    out.write_csv("traces.csv", &traces)
        .map_err(anyhow::Error::from)?;
    let mut metrics = CsvTable::new(["asset", "metric", "value"]);
    for m in &r.metrics {
        metrics.push(vec![
            m.asset.as_str().into(),
            m.metric.as_str().into(),
            m.value.unwrap_or(f64::NAN).into(),
        ]);
    }
    out.write_csv("metrics.csv", &metrics)
        .map_err(anyhow::Error::from)?;
    let (no, nf) = (sc.orbiters.len(), sc.flybys.len());
    out.write_bytes(
        "cases.csv",
        marsnet_link::mc::record::to_csv(&names, no, nf, records).as_bytes(),
    )
    .map_err(anyhow::Error::from)?;
    out.write_bytes(
        "case_traces.f32",
        &marsnet_link::mc::record::traces_bytes(records),
    )
    .map_err(anyhow::Error::from)?;
    let lines: Vec<String> = text.lines().take(1).map(String::from).collect();
    marsnet_link::foxglove_log::write_mc(&mut log, r, records, &lines)
        .map_err(anyhow::Error::from)?;
    log.finish().map_err(anyhow::Error::from)?;
    crate::plots::link_mc::mc(&out.path().join("plots"), r).map_err(anyhow::Error::from)?;
    Ok(())
}
