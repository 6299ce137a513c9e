//! `marsnet tcm ...`: glue between the CLI and the `marsnet-tcm` library.

use marsnet_dynamics::time::format_utc;
use marsnet_output::{CsvTable, TextTable};
use marsnet_tcm::design::{self, TcmDesign};
use marsnet_tcm::scenario::TcmScenario;
use marsnet_tcm::summary::design_summary;

use marsnet_tcm::mc::record::{SampleRecord, to_csv};
use marsnet_tcm::mc::results::McResults;

use crate::cli::{RunArgs, TcmCommand, TcmMcArgs};
use crate::exit::Failure;
use crate::run::start;
use crate::ui::Ui;

/// Dispatch a `tcm` subcommand.
pub fn run(cmd: &TcmCommand, ui: &Ui) -> Result<(), Failure> {
    match cmd {
        TcmCommand::Design(args) => design_cmd(args, ui),
        TcmCommand::Mc(args) => mc_cmd(args, ui),
    }
}

fn design_cmd(args: &RunArgs, ui: &Ui) -> Result<(), Failure> {
    let run = start::<TcmScenario>("tcm", "design", args)?;
    let sc = &run.loaded.scenario;
    ui.note(format!(
        "tcm design: scenario {}, launch {}, arrival {}, {} TCMs",
        run.loaded.name,
        sc.trajectory.launch_utc,
        sc.trajectory.arrival_utc,
        sc.tcms.len()
    ));
    let (eph, launch, arrival) = design::ephemeris(sc).map_err(|e| Failure::Input(e.into()))?;
    let d = design::run_with(sc, &eph, launch, arrival, design::Scope::Full)
        .map_err(|e| Failure::Analysis(e.into()))?;
    run.out
        .write_csv("tcms.csv", &tcms_csv(sc, &d))
        .map_err(anyhow::Error::from)?;
    run.out
        .write_csv("trajectory.csv", &trajectory_csv(&d))
        .map_err(anyhow::Error::from)?;
    let report = report_text(sc, &d);
    let mut log = run.open_mcap(None)?;
    marsnet_tcm::foxglove_log::write_design(&mut log, &d, &eph, &report.summary_lines)
        .map_err(anyhow::Error::from)?;
    log.finish().map_err(anyhow::Error::from)?;
    crate::plots::tcm::design(&run.out.path().join("plots"), &d).map_err(anyhow::Error::from)?;
    print!("{}", report.text);
    let summary = design_summary(sc, &d);
    let dir = run.finish(None, &summary)?;
    ui.note(format!("wrote {}", dir.display()));
    ui.report_files(&dir);
    Ok(())
}

struct Report {
    text: String,
    summary_lines: Vec<String>,
}

fn report_text(sc: &TcmScenario, d: &TcmDesign) -> Report {
    let n = &d.nominal;
    let b = &d.bias;
    let days = |t: f64| (t - d.launch_tdb_s) / 86_400.0;
    let mut lines = vec![
        format!(
            "launch {}  C3 {:.3} km2/s2 (Lambert first guess {:.3})  DLA {:.3} deg  RLA {:.3} deg",
            format_utc(d.launch_tdb_s),
            d.c3_m2_s2 / 1e6,
            n.lambert_c3_m2_s2 / 1e6,
            d.dla_rad.to_degrees(),
            d.rla_rad.to_degrees()
        ),
        format!(
            "arrival: v_inf {:.4} km/s, entry {} (L+{:.2} d), TCA {}, entry FPA {:.4} deg at r = {:.1} km, entry latitude {:.3} deg",
            d.vinf_arrival_m_s / 1e3,
            format_utc(n.entry_tdb_s),
            days(n.entry_tdb_s),
            format_utc(n.achieved.z),
            d.entry_fpa_rad.to_degrees(),
            d.r_entry_m / 1e3,
            n.entry_latitude_rad.to_degrees()
        ),
        format!(
            "aimpoint: B.R {:.3} km, B.T {:.3} km, |B| {:.3} km, angle {:.3} deg  ({} Newton iterations)",
            n.target.x / 1e3,
            n.target.y / 1e3,
            n.target.fixed_rows::<2>(0).norm() / 1e3,
            d.aimpoint_angle_rad.to_degrees(),
            n.iterations
        ),
        format!(
            "biased injection aimpoint [Table 5]: B.R {:.0} km, B.T {:.0} km, TCA {}; impact probability {:.4e} (Table 5: {:.4e}), impact radius {:.1} km",
            b.target.x / 1e3,
            b.target.y / 1e3,
            format_utc(b.target.z),
            b.impact_probability,
            sc.bias.reference_impact_probability,
            b.impact_radius_m / 1e3
        ),
        format!(
            "bias removal at {}: {:.3} m/s (three targets), {:.3} m/s (time free); linear estimates {:.3} / {:.3} m/s",
            d.tcms.first().map_or("TCM-1", |t| t.name.as_str()),
            b.removal_dv3_m_s.norm(),
            b.removal_dv2_m_s.norm(),
            b.linear_dv3_m_s.norm(),
            b.linear_dv2_m_s.norm()
        ),
        match &d.selection {
            Some(s) => {
                let p = s.contour[s.selected];
                format!(
                    "aimpoint selection on the {:.1e} impact-probability contour ({} points, time free): least dV at B.R {:.0} km, B.T {:.0} km: {:.3} m/s linear, {:.3} m/s nonlinear (Table 5 point: {:.3} / {:.3} m/s)",
                    s.probability,
                    s.contour.len(),
                    p.x / 1e3,
                    p.y / 1e3,
                    s.linear_dv_m_s[s.selected],
                    s.removal_dv_m_s,
                    b.linear_dv2_m_s.norm(),
                    b.removal_dv2_m_s.norm()
                )
            }
            None => "aimpoint selection: off (bias.selection_points = 0)".to_string(),
        },
        match d
            .selection
            .as_ref()
            .and_then(|s| s.statistical.as_ref().map(|st| (s, st)))
        {
            Some((s, st)) => {
                let (lo, hi) = st
                    .total_dv99_m_s
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                        (a.min(*v), b.max(*v))
                    });
                let p = s.contour[st.best];
                format!(
                    "statistical selection ({} contour points, {} samples each): least total dV99 {:.3} m/s at B.R {:.0} km, B.T {:.0} km (range {:.3}-{:.3} m/s)",
                    st.indices.len(),
                    st.samples,
                    lo,
                    p.x / 1e3,
                    p.y / 1e3,
                    lo,
                    hi
                )
            }
            None => "statistical aimpoint selection: off (bias.selection_statistical_points = 0)"
                .to_string(),
        },
        format!(
            "injection FOM {:.3} m/s; implied sigma LTOF {:.3} d (Table 4: {:.3} d); 180 deg transfer angle at {}",
            d.fom.fom_m_s,
            d.fom.sigma_ltof_s / 86_400.0,
            sc.injection.reference_sigma_ltof_days,
            d.transfer_180_tdb_s
                .map_or("(not crossed)".to_string(), |t| format!(
                    "L+{:.1} d",
                    days(t)
                ))
        ),
    ];
    let mut t = TextTable::new(
        "TCM target-space partials K = d(B.R, B.T, TCA)/dv  [km/(m/s), km/(m/s), s/(m/s)]",
        ["TCM", "time", "epoch (UTC)", "row", "dv_x", "dv_y", "dv_z"],
    );
    for (tcm, c) in d.tcms.iter().zip(&sc.tcms) {
        for (i, row) in ["B.R", "B.T", "TCA"].iter().enumerate() {
            let s = if i < 2 { 1e3 } else { 1.0 };
            t.push([
                if i == 0 {
                    tcm.name.clone()
                } else {
                    String::new()
                },
                if i == 0 {
                    c.time.clone()
                } else {
                    String::new()
                },
                if i == 0 {
                    format_utc(tcm.epoch_tdb_s)
                } else {
                    String::new()
                },
                (*row).to_string(),
                format!("{:.4e}", tcm.k[(i, 0)] / s),
                format!("{:.4e}", tcm.k[(i, 1)] / s),
                format!("{:.4e}", tcm.k[(i, 2)] / s),
            ]);
        }
    }
    let mut text = lines.join("\n");
    text.push_str("\n\n");
    text.push_str(&t.to_string());
    lines.truncate(8);
    Report {
        text,
        summary_lines: lines,
    }
}

fn tcms_csv(sc: &TcmScenario, d: &TcmDesign) -> CsvTable {
    let mut t = CsvTable::new([
        "name",
        "time",
        "epoch_utc",
        "days_after_launch",
        "k_br_x_km_per_m_s",
        "k_br_y_km_per_m_s",
        "k_br_z_km_per_m_s",
        "k_bt_x_km_per_m_s",
        "k_bt_y_km_per_m_s",
        "k_bt_z_km_per_m_s",
        "k_tca_x_s_per_m_s",
        "k_tca_y_s_per_m_s",
        "k_tca_z_s_per_m_s",
    ]);
    for (tcm, c) in d.tcms.iter().zip(&sc.tcms) {
        let mut row = vec![
            tcm.name.as_str().into(),
            c.time.as_str().into(),
            format_utc(tcm.epoch_tdb_s).into(),
            ((tcm.epoch_tdb_s - d.launch_tdb_s) / 86_400.0).into(),
        ];
        for i in 0..3 {
            for j in 0..3 {
                row.push((tcm.k[(i, j)] / if i < 2 { 1e3 } else { 1.0 }).into());
            }
        }
        t.push(row);
    }
    t
}

fn trajectory_csv(d: &TcmDesign) -> CsvTable {
    let mut t = CsvTable::new(["days_after_launch", "x_km", "y_km", "z_km"]);
    for (time, r) in &d.path {
        t.push(vec![
            ((time - d.launch_tdb_s) / 86_400.0).into(),
            (r.x / 1e3).into(),
            (r.y / 1e3).into(),
            (r.z / 1e3).into(),
        ]);
    }
    t
}

fn mc_cmd(args: &TcmMcArgs, ui: &Ui) -> Result<(), Failure> {
    let shard = args.shard.unwrap_or_else(marsnet_stats::Shard::whole);
    let run_args = crate::run::mc_run_args(
        &args.run,
        &[
            ("mc.samples", args.samples.map(|t| t.to_string())),
            ("mc.seed", args.seed.map(|s| s.to_string())),
        ],
        shard,
        "tcm-mc",
    )?;
    let run = start::<TcmScenario>("tcm", "mc", &run_args)?;
    let sc = &run.loaded.scenario;
    let trials = shard.trials(sc.mc.samples as u64);
    if trials.len() < 2 {
        return Err(Failure::Input(anyhow::anyhow!(
            "shard {shard} of {} samples holds {} samples; at least 2 are needed",
            sc.mc.samples,
            trials.len()
        )));
    }
    ui.note(format!(
        "tcm mc: scenario {}, {} samples{}, seed {}, TCM-1/2 joint optimization {}",
        run.loaded.name,
        sc.mc.samples,
        if shard == marsnet_stats::Shard::whole() {
            String::new()
        } else {
            format!(" (shard {shard})")
        },
        sc.mc.seed,
        if sc.mc.joint_tcm12 { "on" } else { "off" }
    ));
    let (eph, launch, arrival) = design::ephemeris(sc).map_err(|e| Failure::Input(e.into()))?;
    let d = design::run_with(sc, &eph, launch, arrival, design::Scope::MonteCarlo)
        .map_err(|e| Failure::Analysis(e.into()))?;
    let progress = marsnet_stats::ProgressOptions {
        enabled: !ui.quiet,
        label: "samples".into(),
    };
    let mc = marsnet_tcm::mc::run(sc, &d, &trials, &progress)
        .map_err(|e| Failure::Analysis(e.into()))?;
    let mut results = serde_json::to_value(&mc.results).map_err(anyhow::Error::from)?;
    crate::run::mark_shard(&mut results, shard, sc.mc.samples);
    let text = mc_text(&mc.results, sc.mc.seed);
    let log = run.open_mcap(Some(sc.mc.seed))?;
    write_mc_outputs(&run.out, log, &mc.results, &mc.records, &text)?;
    print!("{text}");
    let seed = sc.mc.seed;
    let dir = run.finish(Some(seed), &results)?;
    ui.note(format!("wrote {}", dir.display()));
    ui.report_files(&dir);
    Ok(())
}

/// samples.csv, the MCAP records and the plots of a `tcm mc` run (shared with `marsnet merge`).
pub fn write_mc_outputs(
    out: &marsnet_output::OutputDir,
    mut log: marsnet_output::McapLog,
    results: &McResults,
    records: &[SampleRecord],
    text: &str,
) -> anyhow::Result<()> {
    out.write_csv("samples.csv", &to_csv(&results.context.names, records))?;
    let lines: Vec<String> = text.lines().map(str::to_string).collect();
    marsnet_tcm::foxglove_log::write_mc(&mut log, results, records, &lines)?;
    log.finish()?;
    crate::plots::tcm::mc(&out.path().join("plots"), results, records)?;
    Ok(())
}

fn fmt_fpa(d: &marsnet_tcm::mc::results::Delivery, impact_radius_km: f64) -> String {
    // A linearised entry flight-path angle means something only while the 3σ delivery
    // ellipse fits inside the impact circle (the paper prints N/A for TCM-1 and TCM-2).
    if 3.0 * d.smaa_km < impact_radius_km {
        format!("{:.3}", d.sigma_fpa_deg)
    } else {
        "n/a".into()
    }
}

/// The Table 6 / Table 10 / Table 11 report of a `tcm mc` run (shared with `marsnet merge`).
pub fn mc_text(r: &McResults, seed: u64) -> String {
    let ctx = &r.context;
    let mut t6 = TextTable::new(
        format!(
            "dV statistics, {} samples, seed {seed}  [Raofi Table 6; deterministic = bias removal without errors]",
            r.samples
        ),
        [
            "event",
            "location",
            "deterministic, m/s",
            "mean, m/s",
            "1-sigma, m/s",
            "99 %, m/s",
            "executed",
        ],
    );
    for t in &r.tcms {
        t6.push([
            t.name.clone(),
            t.location.clone(),
            format!("{:.3}", t.dv_m_s.deterministic),
            format!("{:.3}", t.dv_m_s.mean),
            format!("{:.3}", t.dv_m_s.sigma),
            format!("{:.3}", t.dv_m_s.p99),
            format!("{:.1} %", 100.0 * t.executed_fraction),
        ]);
    }
    let tot = &r.total_dv_m_s;
    t6.push([
        "Total".to_string(),
        String::new(),
        format!("{:.3}", tot.deterministic),
        format!("{:.3}", tot.mean),
        format!("{:.3}", tot.sigma),
        format!("{:.3}", tot.p99),
        String::new(),
    ]);
    let pct: Vec<String> = tot
        .percentiles
        .iter()
        .map(|[p, v]| format!("P{p:.0} {v:.2}"))
        .collect();
    let mut t10 = TextTable::new(
        "Delivery accuracy after each TCM, 1-sigma  [Raofi Table 10]  (Monte Carlo | LinCov)",
        [
            "TCM",
            "location",
            "sB.R, km",
            "sB.T, km",
            "rho",
            "sLTOF, s",
            "SMAA, km",
            "SMIA, km",
            "theta, deg",
            "sFPA, deg",
            "| LinCov sB.R",
            "sB.T",
            "sLTOF",
            "sFPA",
        ],
    );
    let g = |v: f64| {
        if v >= 100.0 {
            format!("{v:.1}")
        } else {
            format!("{v:.3}")
        }
    };
    for t in &r.tcms {
        let (m, l) = (&t.delivery, &t.lincov);
        t10.push([
            t.name.clone(),
            t.location.clone(),
            g(m.sigma_b_r_km),
            g(m.sigma_b_t_km),
            format!("{:.3}", m.rho),
            g(m.sigma_ltof_s),
            g(m.smaa_km),
            g(m.smia_km),
            format!("{:.1}", m.theta_deg),
            fmt_fpa(m, ctx.impact_radius_km),
            format!("| {}", g(l.sigma_b_r_km)),
            g(l.sigma_b_t_km),
            g(l.sigma_ltof_s),
            fmt_fpa(l, ctx.impact_radius_km),
        ]);
    }
    let mut t11 = TextTable::new(
        format!(
            "Non-nominal impact  [Raofi Table 11]: P(i) impact probability after event i (impact circle {:.1} km; after the last TCM: entry FPA outside {:.2} +/- {:.2} deg), Q(i+1) next maneuver not executed",
            ctx.impact_radius_km, ctx.corridor_center_deg, ctx.corridor_half_width_deg
        ),
        [
            "event",
            "location",
            "P(i)",
            "Q(i+1)",
            "P(i) x Q(i+1)",
            "sample fraction",
        ],
    );
    t11.push([
        "Launch".to_string(),
        String::new(),
        format!("{:.3e}", r.launch.impact_probability),
        format!("{:.3e}", r.launch.q_next),
        format!("{:.3e}", r.launch.nnip),
        String::new(),
    ]);
    t11.push([
        "Injection".to_string(),
        String::new(),
        format!("{:.3e}", r.injection.impact_probability),
        format!("{:.3e}", r.injection.q_next),
        format!("{:.3e}", r.injection.nnip),
        String::new(),
    ]);
    for t in &r.tcms {
        t11.push([
            t.name.clone(),
            t.location.clone(),
            format!("{:.3e}", t.impact_probability),
            format!("{:.3e}", t.q_next),
            format!("{:.3e}", t.nnip),
            format!("{:.4}", t.impact_fraction),
        ]);
    }
    t11.push([
        "Total".to_string(),
        String::new(),
        String::new(),
        String::new(),
        format!("{:.3e}", r.nnip_total),
        format!(
            "requirement {:.0e}: {}",
            r.nnip_requirement,
            if r.nnip_total <= r.nnip_requirement {
                "met"
            } else {
                "NOT met"
            }
        ),
    ]);
    let joint = if ctx.joint_tcm12 {
        "\nTCM-1 aims at the intermediate target minimizing |dV1| + |dV2| (joint optimization); LinCov corrects fully at TCM-1, so its TCM-1 row differs by design.\n"
    } else {
        "\n"
    };
    format!(
        "{t6}total dV percentiles, m/s: {}\n{joint}\n{t10}\n{t11}",
        pct.join("  ")
    )
}
