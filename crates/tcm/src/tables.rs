//! The CSV tables of `tcm design` (tcms.csv, trajectory.csv) and `tcm mc` (samples.csv).
//!
//! Every number is written in Rust's shortest round-trip form ([`marsnet_output::CsvTable`]).

use marsnet_output::CsvTable;
use marsnet_output::csv::Cell;

use crate::budget::BudgetResults;
use crate::design::TcmDesign;
use crate::mc::record::SampleRecord;
use crate::scenario::column_prefix;
use crate::summary::DesignSummary;

/// `tcms.csv`: per TCM its schedule entry, epoch and K matrix (rows B·R, B·T in km per m/s,
/// TCA in s per m/s).
pub fn tcms_csv(r: &DesignSummary) -> CsvTable {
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
    for tcm in &r.tcms {
        let mut row: Vec<Cell> = vec![
            tcm.name.as_str().into(),
            tcm.time.as_str().into(),
            tcm.epoch_utc.as_str().into(),
            tcm.days_after_launch.into(),
        ];
        row.extend(tcm.k_matrix.iter().flatten().map(|&k| Cell::from(k)));
        t.push(row);
    }
    t
}

/// `trajectory.csv`: the sampled nominal (heliocentric ICRF, km) by days after launch.
pub fn trajectory_csv(d: &TcmDesign) -> CsvTable {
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

/// Per-TCM columns of samples.csv, after the TCM's [`column_prefix`].
const FIELDS: [&str; 10] = [
    "dv_x_m_s",
    "dv_y_m_s",
    "dv_z_m_s",
    "exec_x_m_s",
    "exec_y_m_s",
    "exec_z_m_s",
    "db_r_km",
    "db_t_km",
    "dtca_s",
    "dfpa_deg",
];

/// `samples.csv` of the TCMs `names`: per sample the commanded and executed ΔV and the
/// delivery after each TCM, and the total ΔV.
pub fn samples_csv(names: &[String], records: &[SampleRecord]) -> CsvTable {
    let mut h = vec!["sample".to_string()];
    for n in names {
        let p = column_prefix(n);
        h.extend(FIELDS.iter().map(|f| format!("{p}_{f}")));
    }
    h.push("total_dv_m_s".into());
    h.push("injection_deficit_m_s".into());
    let mut t = CsvTable::new(h);
    for r in records {
        let mut row: Vec<Cell> = vec![Cell::Int(r.sample as i64)];
        for m in &r.tcms {
            for v in m.dv_m_s.iter().chain(&m.executed_m_s).chain(&m.delivery) {
                row.push((*v).into());
            }
            row.push(m.dfpa_deg.into());
        }
        row.push(r.total_dv_m_s().into());
        row.push(r.injection_deficit_m_s.into());
        t.push(row);
    }
    t
}

/// `budget.csv`: Table 7, one row per trajectory (dV in m/s; a missing line item is empty).
pub fn budget_csv(r: &BudgetResults) -> CsvTable {
    let mut t = CsvTable::new([
        "trajectory",
        "launch_utc",
        "entry_utc",
        "first_tcm_time",
        "samples",
        "seed",
        "cbe_dv99_m_s",
        "retarget",
        "retarget_dv99_m_s",
        "retarget_cost_m_s",
        "delayed",
        "delayed_dv99_m_s",
        "delayed_cost_m_s",
        "design_margin_m_s",
        "total_dv99_m_s",
        "allocation_m_s",
        "margin_m_s",
    ]);
    for c in &r.trajectories {
        let mut row: Vec<Cell> = vec![
            Cell::Text(c.trajectory.clone()),
            Cell::Text(c.launch_utc.clone()),
            Cell::Text(c.entry_utc.clone()),
            Cell::Text(c.first_tcm_time.clone()),
            c.samples.into(),
            Cell::Int(i64::try_from(c.seed).unwrap_or(i64::MAX)),
            c.cbe_dv99_m_s.into(),
        ];
        for item in [&c.retarget, &c.delayed] {
            match item {
                Some(i) => row.extend([
                    Cell::Text(i.what.clone()),
                    i.variant_dv99_m_s.into(),
                    i.cost_m_s.into(),
                ]),
                None => row.extend([Cell::Text(String::new()), f64::NAN.into(), f64::NAN.into()]),
            }
        }
        row.extend([
            c.design_margin_m_s.into(),
            c.total_dv99_m_s.into(),
            c.allocation_m_s.into(),
            c.margin_m_s.into(),
        ]);
        t.push(row);
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mc::record::TcmRecord;

    #[test]
    fn samples_csv_names_columns_by_tcm_prefix() {
        let names = vec!["TCM-1".to_string(), "TCM-6X".to_string()];
        let rec = SampleRecord {
            sample: 3,
            tcms: vec![
                TcmRecord {
                    dv_m_s: [0.1, -1.0 / 3.0, 1e-17],
                    executed_m_s: [0.0; 3],
                    delivery: [1234.5678901234, -0.1, 3.0e-5],
                    dfpa_deg: -1.0 / 7.0,
                };
                2
            ],
            injection_deficit_m_s: 0.0,
        };
        let text = samples_csv(&names, &[rec]).to_csv_string();
        assert!(text.starts_with("sample,tcm1_dv_x_m_s"));
        assert!(text.contains("tcm6x_dfpa_deg,total_dv_m_s,injection_deficit_m_s\n3,0.1,"));
    }
}
