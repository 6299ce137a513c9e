//! The human reports of `tcm design`, `tcm mc` and `tcm budget` (stdout, and the `/log` lines
//! of run.mcap), formatted from the typed results only: every number and verdict printed is a
//! field of [`DesignSummary`], [`McResults`] or [`BudgetResults`].

use marsnet_output::TextTable;

use crate::budget::{BudgetResults, LineItem};

use crate::mc::results::{Delivery, McResults};
use crate::summary::DesignSummary;

/// The report of `tcm design`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DesignReport {
    /// Everything printed on stdout: the summary lines and the K table.
    pub text: String,
    /// The summary lines (also logged on `/log` of run.mcap).
    pub summary_lines: Vec<String>,
}

/// The Table 4 / Table 5 summary lines and the table of K matrices.
pub fn design(r: &DesignSummary) -> DesignReport {
    let a = &r.aimpoint;
    let b = &r.bias;
    let lines = vec![
        format!(
            "launch {}  C3 {:.3} km2/s2 (Lambert first guess {:.3})  DLA {:.3} deg  RLA {:.3} deg",
            r.launch_utc, r.c3_km2_s2, r.lambert_c3_km2_s2, r.dla_deg, r.rla_deg
        ),
        format!(
            "arrival: v_inf {:.4} km/s, entry {} (L+{:.2} d), TCA {}, entry FPA {:.4} deg at r = {:.1} km, entry latitude {:.3} deg",
            r.vinf_arrival_km_s,
            a.entry_epoch_utc,
            a.entry_days_after_launch,
            a.tca_utc,
            r.entry_fpa_deg,
            a.entry_radius_km,
            a.entry_latitude_deg
        ),
        format!(
            "aimpoint: B.R {:.3} km, B.T {:.3} km, |B| {:.3} km, angle {:.3} deg  ({} Newton iterations)",
            a.b_r_km, a.b_t_km, a.b_mag_km, a.bplane_angle_deg, r.iterations
        ),
        landing_line(r),
        format!(
            "biased injection aimpoint [Table 5]: B.R {:.0} km, B.T {:.0} km, TCA {}; impact probability {:.4e} (Table 5: {:.4e}), impact radius {:.1} km",
            b.b_r_km,
            b.b_t_km,
            b.tca_utc,
            b.impact_probability,
            b.reference_impact_probability,
            b.impact_radius_km
        ),
        format!(
            "bias removal at {}: {:.3} m/s (three targets), {:.3} m/s (time free); linear estimates {:.3} / {:.3} m/s",
            b.removal_tcm,
            b.removal_dv_m_s,
            b.removal_dv_two_targets_m_s,
            b.linear_removal_dv_m_s,
            b.linear_removal_dv_two_targets_m_s
        ),
        match &r.bias_selection {
            Some(s) => format!(
                "aimpoint selection on the {:.1e} impact-probability contour ({} points, time free): least dV at B.R {:.0} km, B.T {:.0} km: {:.3} m/s linear, {:.3} m/s nonlinear (Table 5 point: {:.3} / {:.3} m/s)",
                s.probability,
                s.contour.len(),
                s.selected.b_r_km,
                s.selected.b_t_km,
                s.selected.linear_removal_dv_m_s,
                s.removal_dv_m_s,
                b.linear_removal_dv_two_targets_m_s,
                b.removal_dv_two_targets_m_s
            ),
            None => "aimpoint selection: off (bias.selection_points = 0)".to_string(),
        },
        match r
            .bias_selection
            .as_ref()
            .and_then(|s| s.statistical.as_ref())
        {
            Some(st) => format!(
                "statistical selection ({} contour points, {} samples each): least total dV99 {:.3} m/s at B.R {:.0} km, B.T {:.0} km (range {:.3}-{:.3} m/s)",
                st.candidates.len(),
                st.samples,
                st.total_dv99_min_m_s,
                st.best.b_r_km,
                st.best.b_t_km,
                st.total_dv99_min_m_s,
                st.total_dv99_max_m_s
            ),
            None => "statistical aimpoint selection: off (bias.selection_statistical_points = 0)"
                .to_string(),
        },
        format!(
            "injection FOM {:.3} m/s; implied sigma LTOF {:.3} d (Table 4: {:.3} d); 180 deg transfer angle at {}",
            r.fom_m_s,
            r.sigma_ltof_days,
            r.reference_sigma_ltof_days,
            r.transfer_180_days_after_launch
                .map_or("(not crossed)".to_string(), |t| format!("L+{t:.1} d"))
        ),
    ];
    let mut t = TextTable::new(
        "TCM target-space partials K = d(B.R, B.T, TCA)/dv  [km/(m/s), km/(m/s), s/(m/s)]",
        ["TCM", "time", "epoch (UTC)", "row", "dv_x", "dv_y", "dv_z"],
    );
    for tcm in &r.tcms {
        for (i, row) in ["B.R", "B.T", "TCA"].iter().enumerate() {
            let first = |s: &str| if i == 0 { s.to_string() } else { String::new() };
            let k = &tcm.k_matrix[i];
            t.push([
                first(&tcm.name),
                first(&tcm.time),
                first(&tcm.epoch_utc),
                (*row).to_string(),
                format!("{:.4e}", k[0]),
                format!("{:.4e}", k[1]),
                format!("{:.4e}", k[2]),
            ]);
        }
    }
    let mut text = lines.join("\n");
    text.push_str("\n\n");
    text.push_str(&t.to_string());
    DesignReport {
        text,
        summary_lines: lines,
    }
}

/// The landing line: the aimpoint mode and where the scenario's EDL lands.
fn landing_line(r: &DesignSummary) -> String {
    let l = &r.landing;
    let mode = match (&l.site, l.site_epoch) {
        (Some(s), Some(epoch)) => format!(
            "site {:.4} deg N {:.4} deg E (entry epoch {epoch})",
            s.lat_deg, s.lon_deg
        ),
        _ => l.aimpoint_mode.to_string(),
    };
    let outcome = match (&l.touchdown, l.miss_m) {
        (Some(t), Some(miss)) => format!(
            "lands at {:.4} deg N {:.4} deg E, {miss:.2} m from the site",
            t.lat_deg, t.lon_deg
        ),
        (Some(t), None) => format!("lands at {:.4} deg N {:.4} deg E", t.lat_deg, t.lon_deg),
        _ => format!("does not land ({})", l.error.as_deref().unwrap_or("?")),
    };
    format!(
        "landing: aimpoint {mode}; EDL (beta {:.1} kg/m2, {}) from entry {} at angle {:.3} deg {outcome}",
        l.ballistic_coefficient_kg_m2, l.atmosphere, l.entry_epoch_utc, l.bplane_angle_deg
    )
}

/// σγ_E of a delivery, or `n/a` where the results say the linearised angle means nothing.
fn fmt_fpa(d: &Delivery, valid: bool) -> String {
    if valid {
        format!("{:.3}", d.sigma_fpa_deg)
    } else {
        "n/a".into()
    }
}

/// A Table 6 row: event, location, the ΔV statistics (deterministic, mean, 1σ, 99 %; m/s, 3
/// decimals) and the executed share.
fn dv_row(event: &str, location: &str, dv_m_s: [f64; 4], executed: String) -> [String; 7] {
    let [deterministic, mean, sigma, p99] = dv_m_s.map(|v| format!("{v:.3}"));
    [
        event.to_string(),
        location.to_string(),
        deterministic,
        mean,
        sigma,
        p99,
        executed,
    ]
}

/// Table 11 cells: P(i), Q(i+1) and P(i) · Q(i+1), 3 decimals in scientific notation.
fn nnip_cells(p: f64, q: f64, pq: f64) -> [String; 3] {
    [p, q, pq].map(|v| format!("{v:.3e}"))
}

/// The Table 6 / Table 10 / Table 11 report of a `tcm mc` run with seed `seed`.
pub fn mc(r: &McResults, seed: u64) -> String {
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
        let dv = &t.dv_m_s;
        t6.push(dv_row(
            &t.name,
            &t.location,
            [dv.deterministic, dv.mean, dv.sigma, dv.p99],
            format!("{:.1} %", 100.0 * t.executed_fraction),
        ));
    }
    let tot = &r.total_dv_m_s;
    let total_dv = [tot.deterministic, tot.mean, tot.sigma, tot.p99];
    t6.push(dv_row("Total", "", total_dv, String::new()));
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
            fmt_fpa(m, t.sigma_fpa_valid),
            format!("| {}", g(l.sigma_b_r_km)),
            g(l.sigma_b_t_km),
            g(l.sigma_ltof_s),
            fmt_fpa(l, t.lincov_sigma_fpa_valid),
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
    for (name, e) in [("Launch", &r.launch), ("Injection", &r.injection)] {
        let [p, q, pq] = nnip_cells(e.impact_probability, e.q_next, e.nnip);
        t11.push([name.to_string(), String::new(), p, q, pq, String::new()]);
    }
    for t in &r.tcms {
        let [p, q, pq] = nnip_cells(t.impact_probability, t.q_next, t.nnip);
        let fraction = format!("{:.4}", t.impact_fraction);
        t11.push([t.name.clone(), t.location.clone(), p, q, pq, fraction]);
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
            if r.nnip_met { "met" } else { "NOT met" }
        ),
    ]);
    let joint = if ctx.joint_tcm3 {
        "\nTCM-1 and TCM-2 aim at the plan minimizing |dV1| + |dV2| + |dV3| with TCM-2's aimpoint at least mc.tcm2_radial_bias_km radially away (TCMs 1-3 optimized together); LinCov takes the moments of the same plans.\n"
    } else if ctx.joint_tcm12 {
        "\nTCM-1 aims at the intermediate target minimizing |dV1| + |dV2| (joint optimization); LinCov takes the moments of the same plan.\n"
    } else {
        "\n"
    };
    let mut extra = format!(
        "total dV within the {:.1} m/s allocation: {:.2} % of the samples\n",
        tot.allocation_m_s,
        100.0 * tot.within_allocation
    );
    if let Some(rt) = &ctx.retarget {
        extra.push_str(&format!(
            "landing site retargeted at {} to {:.2} deg N, {:.2} deg E: deterministic dV {:.3} m/s (nonlinear; linear estimate {:.3} m/s), entry epoch shift {:+.1} s\n",
            rt.tcm, rt.lat_deg, rt.lon_deg, rt.dv_m_s, rt.linear_dv_m_s, rt.entry_shift_s
        ));
    }
    let lv = &r.launch_vehicle;
    if lv.pcs < 1.0 {
        extra.push_str(&format!(
            "launch vehicle: PCS {:.2} %, {} of {} samples depleted ({:.2} %), perigee velocity deficit mean {:.2} m/s, max {:.2} m/s (stand-in: Gaussian stage capability, 1-sigma {:.1} m/s)\n",
            100.0 * lv.pcs,
            lv.depleted_samples,
            r.samples,
            100.0 * lv.depleted_fraction,
            lv.mean_deficit_m_s,
            lv.max_deficit_m_s,
            lv.capability_sigma_m_s
        ));
    }
    format!(
        "{t6}total dV percentiles, m/s: {}\n{extra}{joint}\n{t10}\n{t11}",
        pct.join("  ")
    )
}

/// The report of `tcm budget`: Table 7 with one column per trajectory.
pub fn budget(r: &BudgetResults) -> String {
    let mut header = vec!["item".to_string()];
    header.extend(r.trajectories.iter().map(|c| c.trajectory.clone()));
    let mut t = TextTable::new(
        "TCM total dV budget, m/s  [Raofi Table 7; dV99 = total dV at 99 % probability; line items = variant dV99 - base dV99, at least 0]",
        header,
    );
    let row = |label: &str, f: &dyn Fn(&crate::budget::Column) -> String| {
        let mut cells = vec![label.to_string()];
        cells.extend(r.trajectories.iter().map(f));
        cells
    };
    let item = |i: &Option<LineItem>| {
        i.as_ref().map_or("-".to_string(), |i| {
            format!("{:.2} ({:+.2})", i.cost_m_s, i.difference_m_s)
        })
    };
    let what = |f: &dyn Fn(&crate::budget::Column) -> &Option<LineItem>, none: &str| {
        r.trajectories
            .iter()
            .find_map(|c| f(c).as_ref().map(|i| i.what.clone()))
            .unwrap_or_else(|| none.to_string())
    };
    t.push(row("launch", &|c| c.launch_utc[..10].to_string()));
    t.push(row("entry", &|c| c.entry_utc[..10].to_string()));
    t.push(row("TCM-1", &|c| c.first_tcm_time.clone()));
    t.push(row("mission total dV99 (CBE, tcm mc)", &|c| {
        format!("{:.2}", c.cbe_dv99_m_s)
    }));
    let retarget = what(&|c| &c.retarget, "landing site retargeting");
    t.push(row(&retarget, &|c| item(&c.retarget)));
    let delayed = what(&|c| &c.delayed, "final TCM delayed");
    t.push(row(&delayed, &|c| item(&c.delayed)));
    t.push(row("mission design margin", &|c| {
        format!("{:.2}", c.design_margin_m_s)
    }));
    t.push(row("total dV99", &|c| format!("{:.2}", c.total_dv99_m_s)));
    t.push(row(
        &format!("margin relative to {:.0} m/s", r.allocation_m_s),
        &|c| format!("{:.2}", c.margin_m_s),
    ));
    format!(
        "{t}mission requirement (the most demanding trajectory, {}): {:.2} m/s; margin against the {:.1} m/s allocation: {:.2} m/s\n",
        r.requirement_trajectory, r.requirement_dv99_m_s, r.allocation_m_s, r.margin_m_s
    )
}
