//! `target design`: Table 2 and the design notes on stdout; `table2.csv`, `fig3_demo.csv`,
//! `fig4_linearity.csv` and `fig6_curves.csv`.

use std::fmt::Write as _;

use marsnet_output::{CsvTable, TextTable};

use crate::design::Refined;
use crate::design_report::{DesignReport, DesignSummary, LinearityAt};
use crate::tables::loads;

/// `header` followed by the load columns of each tag in `tags` (`plus`, `minus`, or `""`).
fn with_load_columns<const N: usize>(header: [&str; N], tags: &[&str]) -> Vec<String> {
    let mut h: Vec<String> = header.map(String::from).into();
    for tag in tags {
        h.extend(loads::headers(tag));
    }
    h
}

/// Table 2 and the notes (central site, Newton refinement, Figs. 3 and 4), as printed on
/// stdout.
pub fn text(r: &DesignSummary) -> String {
    let mut t = TextTable::new(
        format!(
            "Network design, common jettison speed {} m/s  [Albert & Schaub Table 2]",
            r.vj_m_s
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
    for p in &r.pairs {
        let refined = match (&p.probes[0].refined, &p.probes[1].refined) {
            (Some(a), Some(b)) => format!("{:.2} / {:.2}", a.error_m, b.error_m),
            _ => "-".into(),
        };
        t.push([
            p.name.clone(),
            format!("{:.3}", p.downrange_km),
            format!("{:.3}", p.crossrange_km),
            format!("{:.4}", p.vj_hat.r),
            format!("{:.4}", p.vj_hat.theta),
            format!("{:.4}", p.vj_hat.h),
            format!("{:.4}", p.jettison_days),
            format!("{:.3} / {:.3}", p.errors_km[0], p.errors_km[1]),
            refined,
        ]);
    }
    let mut s = t.to_string();
    s.push_str(&notes(r));
    s
}

fn at_text(at: &Option<LinearityAt>) -> String {
    match at {
        Some(a) if a.missed => "miss".to_string(),
        Some(a) => format!("{:.2} km", a.error_km),
        None => "-".into(),
    }
}

fn notes(r: &DesignSummary) -> String {
    let mut s = String::new();
    let c = &r.central_site;
    let _ = writeln!(
        s,
        "central landing site {:.4} deg N, {:.4} deg E; downrange azimuth {:.2} deg",
        c.lat_deg, c.lon_deg, r.downrange_azimuth_deg
    );
    for p in &r.pairs {
        for pr in &p.probes {
            if let Some(f) = &pr.refined {
                let _ = writeln!(
                    s,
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
    let _ = writeln!(
        s,
        "Fig. 3 linearized targeting demo: max error {:.3} km over {} targets",
        r.demo.max_error_km,
        r.demo.cases.len()
    );
    for l in &r.linearity_limits {
        let _ = writeln!(
            s,
            "Fig. 4 linearity, {}: error {} at 1 deg, {} at 3 deg; first miss at {}{}",
            l.direction,
            at_text(&l.at_1_deg),
            at_text(&l.at_3_deg),
            match l.first_miss_deg {
                Some(m) => format!("{m} deg"),
                None => "none in range".into(),
            },
            match l.first_skip_deg {
                Some(skip) => format!(" (skip-out and re-entry from {skip} deg)"),
                None => String::new(),
            }
        );
    }
    s
}

/// `table2.csv`.
pub fn table2_csv(r: &DesignReport) -> CsvTable {
    let mut t = CsvTable::new(with_load_columns(
        [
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
        ],
        &["plus", "minus"],
    ));
    for p in &r.network.pairs {
        let rf = |k: usize, f: fn(&Refined) -> f64| {
            p.probes[k].refined.as_ref().map(f).unwrap_or(f64::NAN)
        };
        let mut cells: Vec<marsnet_output::csv::Cell> = vec![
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
        ];
        cells.extend(loads::cells(&p.probes[0].loads));
        cells.extend(loads::cells(&p.probes[1].loads));
        t.push(cells);
    }
    t
}

/// `fig3_demo.csv`.
pub fn demo_csv(r: &DesignReport) -> CsvTable {
    let mut t = CsvTable::new(with_load_columns(
        [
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
        ],
        &[""],
    ));
    for c in &r.demo.cases {
        let mut cells: Vec<marsnet_output::csv::Cell> = vec![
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
        ];
        cells.extend(loads::cells(&c.loads));
        t.push(cells);
    }
    t
}

/// `fig4_linearity.csv`.
pub fn linearity_csv(r: &DesignReport) -> CsvTable {
    let mut t = CsvTable::new(with_load_columns(
        [
            "direction",
            "offset_deg",
            "error_deg",
            "error_km",
            "vj_m_s",
            "missed",
            "skips",
        ],
        &[""],
    ));
    for l in &r.linearity {
        let mut cells: Vec<marsnet_output::csv::Cell> = vec![
            l.direction.into(),
            l.offset_deg.into(),
            l.error_deg.into(),
            l.error_km.into(),
            l.vj_m_s.into(),
            l.missed.into(),
            (l.skips as i64).into(),
        ];
        cells.extend(loads::cells(&l.loads));
        t.push(cells);
    }
    t
}

/// `fig6_curves.csv`.
pub fn curves_csv(r: &DesignReport) -> CsvTable {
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
