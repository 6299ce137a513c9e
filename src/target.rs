//! `marsnet target ...`: glue between the CLI and the `marsnet-probes` library.

use marsnet_output::csv::Cell;
use marsnet_output::{CsvTable, TextTable};
use marsnet_probes::TargetScenario;
use marsnet_probes::design::{self, DesignReport};
use marsnet_probes::sweep::{self, SweepResult};

use crate::cli::{McArgs, RunArgs, TargetCommand};
use crate::exit::Failure;
use crate::run::start;
use crate::ui::Ui;

/// Dispatch a `target` subcommand.
pub fn run(cmd: &TargetCommand, ui: &Ui) -> Result<(), Failure> {
    match cmd {
        TargetCommand::Sweep(args) => sweep_cmd(args, ui),
        TargetCommand::Design(args) => design_cmd(args, ui),
        TargetCommand::Mc(args) => mc_cmd(args, ui),
    }
}

fn sweep_cmd(args: &RunArgs, ui: &Ui) -> Result<(), Failure> {
    let run = start::<TargetScenario>("target", "sweep", args)?;
    let sc = &run.loaded.scenario;
    let models = sc.models().map_err(|e| Failure::Input(e.into()))?;
    ui.note(format!(
        "target sweep: scenario {}, {} cases x 4 probes",
        run.loaded.name,
        sweep::cases(&sc.sweep).len()
    ));
    let result = sweep::run(&models, &sc.sweep).map_err(|e| Failure::Analysis(e.into()))?;
    run.out
        .write_csv("table1.csv", &table1_csv(&result))
        .map_err(anyhow::Error::from)?;
    run.out
        .write_csv("landing_sites.csv", &sites_csv(&result))
        .map_err(anyhow::Error::from)?;
    let mut log = run.open_mcap(None)?;
    let (days, cm_s) = result
        .rows
        .first()
        .map(|r| (r.case.separation_days, r.case.vj_cm_s))
        .unwrap_or((1.0, 10.0));
    marsnet_probes::foxglove_log::write_sweep(&mut log, &models, &result, days, cm_s)
        .map_err(anyhow::Error::from)?;
    log.finish().map_err(anyhow::Error::from)?;
    crate::plots::target::sweep(
        &run.out.path().join("plots"),
        &result,
        sc.sweep.speeds_separation_days,
        sc.sweep.separations_speed_cm_s,
    )
    .map_err(anyhow::Error::from)?;
    print!("{}", table1_text(&result));
    println!(
        "central landing site (no jettison): {:.4} deg N, {:.4} deg E, impact {:.1} s after entry",
        result.nominal.lat_deg, result.nominal.lon_deg, result.nominal.impact_s
    );
    let dir = run.finish(None, &sweep::summary_results(&result))?;
    ui.note(format!("wrote {}", dir.display()));
    ui.report_files(&dir);
    Ok(())
}

fn table1_text(r: &SweepResult) -> TextTable {
    let mut t = TextTable::new(
        "Landing-site distances, four probes jettisoned along +/-theta (along-track) and +/-h (cross-track)  [Albert & Schaub Table 1]",
        [
            "Vj, cm/s",
            "separation",
            "min distance, km",
            "max distance, km",
            "closest",
            "farthest",
        ],
    );
    for row in &r.rows {
        t.push([
            format!("{}", row.case.vj_cm_s),
            format!("E-{} d", row.case.separation_days),
            format!("{:.3}", row.min_distance_km),
            format!("{:.3}", row.max_distance_km),
            row.min_pair.join("/"),
            row.max_pair.join("/"),
        ]);
    }
    t
}

fn table1_csv(r: &SweepResult) -> CsvTable {
    let mut t = CsvTable::new([
        "vj_cm_s",
        "separation_days",
        "min_distance_km",
        "max_distance_km",
        "min_pair",
        "max_pair",
    ]);
    for row in &r.rows {
        t.push(vec![
            row.case.vj_cm_s.into(),
            row.case.separation_days.into(),
            row.min_distance_km.into(),
            row.max_distance_km.into(),
            row.min_pair.join("/").into(),
            row.max_pair.join("/").into(),
        ]);
    }
    t
}

fn sites_csv(r: &SweepResult) -> CsvTable {
    let mut t = CsvTable::new([
        "vj_cm_s",
        "separation_days",
        "probe",
        "lat_deg",
        "lon_deg",
        "impact_s",
    ]);
    let n = &r.nominal;
    t.push(vec![
        0.0.into(),
        f64::NAN.into(),
        n.probe.as_str().into(),
        n.lat_deg.into(),
        n.lon_deg.into(),
        n.impact_s.into(),
    ]);
    for row in &r.rows {
        for s in &row.sites {
            let cells: Vec<Cell> = vec![
                row.case.vj_cm_s.into(),
                row.case.separation_days.into(),
                s.probe.as_str().into(),
                s.lat_deg.into(),
                s.lon_deg.into(),
                s.impact_s.into(),
            ];
            t.push(cells);
        }
    }
    t
}

fn design_cmd(args: &RunArgs, ui: &Ui) -> Result<(), Failure> {
    let run = start::<TargetScenario>("target", "design", args)?;
    let sc = &run.loaded.scenario;
    let models = sc.models().map_err(|e| Failure::Input(e.into()))?;
    let cfg = &sc.design;
    ui.note(format!(
        "target design: scenario {}, {} pairs, {} jettison times per curve, V_j = {} m/s",
        run.loaded.name,
        cfg.pairs.len(),
        cfg.curve_points,
        cfg.jettison_speed_m_s
    ));
    let report = design::report(&models, cfg).map_err(|e| Failure::Analysis(e.into()))?;
    let out = &run.out;
    out.write_csv("table2.csv", &table2_csv(&report))
        .map_err(anyhow::Error::from)?;
    out.write_csv("fig3_demo.csv", &demo_csv(&report))
        .map_err(anyhow::Error::from)?;
    out.write_csv("fig4_linearity.csv", &linearity_csv(&report))
        .map_err(anyhow::Error::from)?;
    out.write_csv("fig6_curves.csv", &curves_csv(&report))
        .map_err(anyhow::Error::from)?;
    let mut log = run.open_mcap(None)?;
    let dd = marsnet_probes::delivery::Delivery::new(&models)
        .with_tolerances(cfg.tolerances(&models.tolerances));
    marsnet_probes::foxglove_log::write_design(&mut log, &dd, &report.network)
        .map_err(anyhow::Error::from)?;
    log.finish().map_err(anyhow::Error::from)?;
    crate::plots::target::design(
        &run.out.path().join("plots"),
        &report,
        cfg.jettison_speed_m_s,
    )
    .map_err(anyhow::Error::from)?;
    print!("{}", table2_text(&report));
    print_design_notes(&report);
    let dir = run.finish(None, &design::summary_results(&report))?;
    ui.note(format!("wrote {}", dir.display()));
    ui.report_files(&dir);
    Ok(())
}

fn table2_text(r: &DesignReport) -> TextTable {
    let mut t = TextTable::new(
        format!(
            "Network design, common jettison speed {} m/s  [Albert & Schaub Table 2]",
            r.network.vj_m_s
        ),
        [
            "pair",
            "downrange, km",
            "crossrange, km",
            "Vj.r",
            "Vj.theta",
            "Vj.h",
            "t_j, days",
            "errors (+/-), km",
            "refined (+/-), m",
        ],
    );
    for p in &r.network.pairs {
        let refined = match (&p.probes[0].refined, &p.probes[1].refined) {
            (Some(a), Some(b)) => format!("{:.2} / {:.2}", a.error_m, b.error_m),
            _ => "-".into(),
        };
        t.push([
            p.name.clone(),
            format!("{:.3}", p.downrange_km),
            format!("{:.3}", p.crossrange_km),
            format!("{:.4}", p.vj_hat_rtn[0]),
            format!("{:.4}", p.vj_hat_rtn[1]),
            format!("{:.4}", p.vj_hat_rtn[2]),
            format!("{:.4}", p.jettison_days),
            format!("{:.3} / {:.3}", p.probes[0].error_km, p.probes[1].error_km),
            refined,
        ]);
    }
    t
}

fn print_design_notes(r: &DesignReport) {
    let n = &r.network;
    println!(
        "central landing site {:.4} deg N, {:.4} deg E; downrange azimuth {:.2} deg",
        n.central_lat_deg, n.central_lon_deg, n.downrange_azimuth_deg
    );
    for p in &n.pairs {
        for pr in &p.probes {
            if let Some(f) = &pr.refined {
                println!(
                    "  Newton refinement {:>3}: |Vj| {:.5} m/s, RTN ({:+.5}, {:+.5}, {:+.5}) m/s, error {:.3} m after {} propagations{}",
                    pr.name,
                    f.vj_m_s,
                    f.vj_rtn_m_s[0],
                    f.vj_rtn_m_s[1],
                    f.vj_rtn_m_s[2],
                    f.error_m,
                    f.iterations,
                    if f.converged { "" } else { " (NOT converged)" }
                );
            }
        }
    }
    println!(
        "Fig. 3 linearized targeting demo: max error {:.3} km over {} targets",
        r.demo.max_error_km,
        r.demo.cases.len()
    );
    let first_miss = |dir: &str| {
        r.linearity
            .iter()
            .filter(|l| l.direction == dir && l.missed)
            .map(|l| l.offset_deg)
            .fold(f64::INFINITY, f64::min)
    };
    let at = |dir: &str, deg: f64| {
        r.linearity
            .iter()
            .find(|l| l.direction == dir && (l.offset_deg - deg).abs() < 1e-9)
            .map(|l| {
                if l.missed {
                    "miss".to_string()
                } else {
                    format!("{:.2} km", l.error_km)
                }
            })
            .unwrap_or_else(|| "-".into())
    };
    for dir in ["downrange", "crossrange"] {
        let m = first_miss(dir);
        let skip = r
            .linearity
            .iter()
            .filter(|l| l.direction == dir && l.skips > 0)
            .map(|l| l.offset_deg)
            .fold(f64::INFINITY, f64::min);
        println!(
            "Fig. 4 linearity, {dir}: error {} at 1 deg, {} at 3 deg; first miss at {}{}",
            at(dir, 1.0),
            at(dir, 3.0),
            if m.is_finite() {
                format!("{m} deg")
            } else {
                "none in range".into()
            },
            if skip.is_finite() {
                format!(" (skip-out and re-entry from {skip} deg)")
            } else {
                String::new()
            }
        );
    }
}

fn table2_csv(r: &DesignReport) -> CsvTable {
    let mut t = CsvTable::new([
        "pair",
        "downrange_km",
        "crossrange_km",
        "vj_hat_r",
        "vj_hat_theta",
        "vj_hat_h",
        "jettison_days",
        "vj_m_s",
        "error_plus_km",
        "error_minus_km",
        "refined_vj_plus_m_s",
        "refined_vj_minus_m_s",
        "refined_error_plus_m",
        "refined_error_minus_m",
    ]);
    for p in &r.network.pairs {
        let rf = |k: usize, f: fn(&design::Refined) -> f64| {
            p.probes[k].refined.as_ref().map(f).unwrap_or(f64::NAN)
        };
        t.push(vec![
            p.name.as_str().into(),
            p.downrange_km.into(),
            p.crossrange_km.into(),
            p.vj_hat_rtn[0].into(),
            p.vj_hat_rtn[1].into(),
            p.vj_hat_rtn[2].into(),
            p.jettison_days.into(),
            p.vj_m_s.into(),
            p.probes[0].error_km.into(),
            p.probes[1].error_km.into(),
            rf(0, |x| x.vj_m_s).into(),
            rf(1, |x| x.vj_m_s).into(),
            rf(0, |x| x.error_m).into(),
            rf(1, |x| x.error_m).into(),
        ]);
    }
    t
}

fn demo_csv(r: &DesignReport) -> CsvTable {
    let mut t = CsvTable::new([
        "heading_deg",
        "offset_angle_deg",
        "target_dlon_deg",
        "target_dlat_deg",
        "achieved_dlon_deg",
        "achieved_dlat_deg",
        "error_km",
        "error_downrange_km",
        "error_crossrange_km",
        "vj_m_s",
        "vj_r_m_s",
        "vj_theta_m_s",
        "vj_h_m_s",
    ]);
    for c in &r.demo.cases {
        t.push(vec![
            c.heading_deg.into(),
            c.offset_angle_deg.into(),
            c.target_offset_deg[0].into(),
            c.target_offset_deg[1].into(),
            c.achieved_offset_deg[0].into(),
            c.achieved_offset_deg[1].into(),
            c.error_km.into(),
            c.error_downrange_km.into(),
            c.error_crossrange_km.into(),
            c.vj_m_s.into(),
            c.vj_rtn_m_s[0].into(),
            c.vj_rtn_m_s[1].into(),
            c.vj_rtn_m_s[2].into(),
        ]);
    }
    t
}

fn linearity_csv(r: &DesignReport) -> CsvTable {
    let mut t = CsvTable::new([
        "direction",
        "offset_deg",
        "error_deg",
        "error_km",
        "vj_m_s",
        "missed",
        "skips",
    ]);
    for l in &r.linearity {
        t.push(vec![
            l.direction.into(),
            l.offset_deg.into(),
            l.error_deg.into(),
            l.error_km.into(),
            l.vj_m_s.into(),
            l.missed.into(),
            (l.skips as i64).into(),
        ]);
    }
    t
}

fn curves_csv(r: &DesignReport) -> CsvTable {
    let mut t = CsvTable::new(["pair", "jettison_days", "vj_m_s"]);
    for p in &r.network.pairs {
        for c in &p.curve {
            t.push(vec![
                p.name.as_str().into(),
                c.jettison_days.into(),
                c.vj_m_s.into(),
            ]);
        }
    }
    t
}

fn mc_cmd(args: &McArgs, ui: &Ui) -> Result<(), Failure> {
    let shard = args.shard.unwrap_or_else(marsnet_stats::Shard::whole);
    let run_args = crate::run::mc_run_args(
        &args.run,
        &[
            ("mc.trials", args.trials.map(|t| t.to_string())),
            ("mc.seed", args.seed.map(|s| s.to_string())),
        ],
        shard,
        "target-mc",
    )?;
    let run = start::<TargetScenario>("target", "mc", &run_args)?;
    let sc = &run.loaded.scenario;
    if shard != marsnet_stats::Shard::whole() && sc.mc.decompose_trials > 0 {
        return Err(Failure::Input(anyhow::anyhow!(
            "the variance decomposition (mc.decompose_trials = {}) runs only unsharded; set it to 0 for --shard runs",
            sc.mc.decompose_trials
        )));
    }
    let models = sc.models().map_err(|e| Failure::Input(e.into()))?;
    ui.note(format!(
        "target mc: scenario {}, {} trials{} x {} probes, seed {}, atmosphere dispersion {}",
        run.loaded.name,
        sc.mc.trials,
        if shard == marsnet_stats::Shard::whole() {
            String::new()
        } else {
            format!(" (shard {shard})")
        },
        2 * sc.design.pairs.len(),
        sc.mc.seed,
        format!("{:?}", sc.mc.atmosphere).to_lowercase()
    ));
    let progress = marsnet_stats::ProgressOptions {
        enabled: !ui.quiet,
        label: "trials".into(),
    };
    let mc = marsnet_probes::mc::run(&models, sc, shard, &progress)
        .map_err(|e| Failure::Analysis(e.into()))?;
    let network = serde_json::to_value(&mc.design).map_err(anyhow::Error::from)?;
    let mut results = mc_results_json(&mc.nominal, &mc.records, &network)?;
    crate::run::mark_shard(&mut results, shard, sc.mc.trials);
    write_mc_files(&run.out, &mc.probes, &mc.nominal, &mc.records).map_err(anyhow::Error::from)?;
    let seed = sc.mc.seed;
    let mut log = run.open_mcap(Some(seed))?;
    let dd = marsnet_probes::delivery::Delivery::new(&models)
        .with_tolerances(sc.design.tolerances(&models.tolerances));
    marsnet_probes::foxglove_log::write_mc(&mut log, &dd, &mc).map_err(anyhow::Error::from)?;
    log.finish().map_err(anyhow::Error::from)?;
    crate::plots::target::mc(&run.out.path().join("plots"), &mc).map_err(anyhow::Error::from)?;
    print!("{}", mc_text(&results, seed));
    if let Some(dec) = &mc.decomposition {
        print!("{}", decomposition_text(dec));
        run.out
            .write_csv("decomposition.csv", &decomposition_csv(dec))
            .map_err(anyhow::Error::from)?;
        if let Some(obj) = results.as_object_mut() {
            obj.insert(
                "decomposition".into(),
                serde_json::to_value(dec).map_err(anyhow::Error::from)?,
            );
        }
    }
    let dir = run.finish(Some(seed), &results)?;
    ui.note(format!("wrote {}", dir.display()));
    ui.report_files(&dir);
    Ok(())
}

/// The `results` of `target mc` (shared with `marsnet merge`).
pub fn mc_results_json(
    nominal: &[marsnet_probes::mc::results::NominalSite],
    records: &[marsnet_probes::mc::TrialRecord],
    network: &serde_json::Value,
) -> anyhow::Result<serde_json::Value> {
    let mut v = serde_json::to_value(marsnet_probes::mc::results(nominal, records))?;
    if let Some(obj) = v.as_object_mut() {
        obj.insert("network".into(), network.clone());
    }
    Ok(v)
}

/// `trials.csv` and `nominal_network.csv` (shared with `marsnet merge`).
pub fn write_mc_files(
    out: &marsnet_output::OutputDir,
    probes: &[String],
    nominal: &[marsnet_probes::mc::results::NominalSite],
    records: &[marsnet_probes::mc::TrialRecord],
) -> Result<(), marsnet_output::OutputError> {
    out.write_bytes(
        "trials.csv",
        marsnet_probes::mc::record::to_csv(probes, records).as_bytes(),
    )?;
    let mut t = CsvTable::new(["probe", "lat_deg", "lon_deg"]);
    for s in nominal {
        t.push(vec![
            s.probe.as_str().into(),
            s.lat_deg.into(),
            s.lon_deg.into(),
        ]);
    }
    out.write_csv("nominal_network.csv", &t)
}

/// The Table 4 layout of `target mc` results (shared with `marsnet merge`).
pub fn mc_text(results: &serde_json::Value, seed: u64) -> String {
    let c = &results["counts"];
    let mut t = TextTable::new(
        format!(
            "Network delivery Monte Carlo: {} trials (ok {}, missed {}, failed {}), seed {seed}  [Albert & Schaub Table 4]",
            results["trials"], c["ok"], c["missed"], c["failed"]
        ),
        ["parameter", "mean", "min", "max", "3 sigma", "p50", "p99"],
    );
    for (key, label) in [
        ("center_error_km", "center error, km"),
        ("shape_error_km", "shape error, km"),
        ("min_separation_km", "min separation, km"),
        ("max_separation_km", "max separation, km"),
        ("avg_separation_km", "avg separation, km"),
    ] {
        let s = &results[key];
        let f = |k: &str| {
            s[k].as_f64()
                .map(|v| format!("{v:.3}"))
                .unwrap_or_else(|| "-".into())
        };
        t.push([
            label.to_string(),
            f("mean"),
            f("min"),
            f("max"),
            f("three_sigma"),
            f("p50"),
            f("p99"),
        ]);
    }
    let mut s = t.to_string();
    if let Some(w) = results["worst_shape_trial"].as_object() {
        s.push_str(&format!(
            "worst shape: trial {} with shape error {:.3} km, center error {:.3} km\n",
            w["trial"],
            w["shape_error_km"].as_f64().unwrap_or(f64::NAN),
            w["center_error_km"].as_f64().unwrap_or(f64::NAN)
        ));
    }
    s
}

fn decomposition_text(d: &marsnet_probes::mc::decompose::Decomposition) -> String {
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
        t.push([
            s.name.to_string(),
            format!("{:.3}", s.oat_center_sigma_km),
            format!("{:.2}", s.oat_center_share),
            format!("{:.2}", s.sobol_center_s1),
            format!("{:.2}", s.sobol_center_st),
            format!("{:.3}", s.oat_shape_sigma_km),
            format!("{:.2}", s.oat_shape_share),
            format!("{:.2}", s.sobol_shape_s1),
            format!("{:.2}", s.sobol_shape_st),
        ]);
    }
    t.to_string()
}

fn decomposition_csv(d: &marsnet_probes::mc::decompose::Decomposition) -> CsvTable {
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
