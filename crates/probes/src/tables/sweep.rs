//! `target sweep`: Table 1 on stdout, `table1.csv` and `landing_sites.csv`.

use marsnet_output::csv::Cell;
use marsnet_output::{CsvTable, TextTable};

use crate::sweep::{SweepResult, SweepSummary};
use crate::tables::loads;

/// Table 1 and the central landing site, as printed on stdout.
pub fn text(r: &SweepSummary) -> String {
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
            format!("{}", row.vj_cm_s),
            format!("E-{} d", row.separation_days),
            format!("{:.3}", row.min_distance_km),
            format!("{:.3}", row.max_distance_km),
            row.min_pair.join("/"),
            row.max_pair.join("/"),
        ]);
    }
    let n = &r.nominal_site;
    format!(
        "{t}central landing site (no jettison): {:.4} deg N, {:.4} deg E, impact {:.1} s after entry\n",
        n.lat_deg, n.lon_deg, n.impact_s
    )
}

/// `table1.csv`.
pub fn table1_csv(r: &SweepResult) -> CsvTable {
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

/// `landing_sites.csv`: the central site (speed 0, no separation time) and every case's sites.
pub fn sites_csv(r: &SweepResult) -> CsvTable {
    let header = [
        "vj_cm_s",
        "separation_days",
        "probe",
        "lat_deg",
        "lon_deg",
        "impact_s",
    ]
    .map(String::from);
    let mut t = CsvTable::new(header.into_iter().chain(loads::headers("")));
    let n = &r.nominal;
    let mut cells: Vec<Cell> = vec![
        0.0.into(),
        f64::NAN.into(),
        n.probe.as_str().into(),
        n.lat_deg.into(),
        n.lon_deg.into(),
        n.impact_s.into(),
    ];
    cells.extend(loads::cells(&n.loads));
    t.push(cells);
    for row in &r.rows {
        for s in &row.sites {
            let mut cells: Vec<Cell> = vec![
                row.case.vj_cm_s.into(),
                row.case.separation_days.into(),
                s.probe.as_str().into(),
                s.lat_deg.into(),
                s.lon_deg.into(),
                s.impact_s.into(),
            ];
            cells.extend(loads::cells(&s.loads));
            t.push(cells);
        }
    }
    t
}
