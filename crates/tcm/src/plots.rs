//! The Raofi figures of each `tcm` run, drawn with `marsnet_output::plot` into `plots/` of the
//! output folder (SVG and PNG): Fig. 7 of `tcm design`, the ΔV histograms and B-plane
//! scatters of `tcm mc`, and the Table 7 budget of `tcm budget`.

use std::path::Path;

use marsnet_output::plot::{
    Aspect, Chart, HistogramChart, Marker, PlotError, RefLine, Rgb, Series,
    render_histogram_nonempty as render_histogram, render_nonempty as render,
};
use nalgebra::Matrix2;

use crate::budget::BudgetResults;
use crate::design::TcmDesign;
use crate::mc::record::SampleRecord;
use crate::mc::results::{Delivery, McResults};
use crate::scenario::column_prefix;

/// Points of the k-σ ellipse of a (B·R, B·T) covariance centred at (B·T, B·R) = `c`, in
/// (B·T, B·R) plot coordinates, 1000 km.
fn ellipse_points(c: (f64, f64), p_rt: &Matrix2<f64>, k: f64) -> Vec<(f64, f64)> {
    let e = p_rt.symmetric_eigen();
    (0..=180)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / 180.0;
            let (s, co) = a.sin_cos();
            let v = e.eigenvectors.column(0) * (k * e.eigenvalues[0].max(0.0).sqrt() * co)
                + e.eigenvectors.column(1) * (k * e.eigenvalues[1].max(0.0).sqrt() * s);
            // v is (ΔB·R, ΔB·T).
            ((c.0 + v[1]) / 1e6, (c.1 + v[0]) / 1e6)
        })
        .collect()
}

fn circle(r: f64) -> Vec<(f64, f64)> {
    (0..=180)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / 180.0;
            (r * a.cos() / 1e6, r * a.sin() / 1e6)
        })
        .collect()
}

/// Fig. 7: the B-plane of the design — aimpoint, biased injection aimpoint, the 1σ and 3σ
/// injection ellipses about it, and the impact circle (100 km altitude).
///
/// # Errors
/// [`PlotError`] when a figure cannot be written.
pub fn design(dir: &Path, d: &TcmDesign) -> Result<(), PlotError> {
    let bias = (d.bias.target.y, d.bias.target.x);
    let aim = (d.nominal.target.y / 1e6, d.nominal.target.x / 1e6);
    let chart = Chart {
        title: "Mars B-plane: aimpoint, biased aimpoint, injection dispersion  [Raofi Fig. 7]"
            .into(),
        x_label: "B.T, 1000 km".into(),
        y_label: "B.R, 1000 km (R points south of the Mars equator)".into(),
        series: vec![
            Series::line(
                "injection 1-sigma ellipse",
                ellipse_points(bias, &d.fom.p_b, 1.0),
                Rgb(40, 110, 200),
            ),
            Series::line(
                "injection 3-sigma ellipse",
                ellipse_points(bias, &d.fom.p_b, 3.0),
                Rgb(150, 180, 230),
            ),
            Series::line(
                format!("impact circle, {:.0} km", d.bias.impact_radius_m / 1e3),
                circle(d.bias.impact_radius_m),
                Rgb(200, 60, 40),
            ),
            Series::markers(
                format!(
                    "biased aimpoint (P impact {:.3e})",
                    d.bias.impact_probability
                ),
                vec![(bias.0 / 1e6, bias.1 / 1e6)],
                Rgb(40, 110, 200),
                Marker::Square,
            ),
            Series::star("entry aimpoint", vec![aim]),
        ],
        aspect: Aspect::Equal,
        ..Chart::default()
    };
    let mut chart = chart;
    if let Some(s) = &d.selection {
        let mut pts: Vec<(f64, f64)> = s.contour.iter().map(|b| (b.y / 1e6, b.x / 1e6)).collect();
        pts.extend(pts.first().copied());
        chart.series.insert(
            2,
            Series::line(
                format!("impact probability {:.1e} contour", s.probability),
                pts,
                Rgb(120, 60, 160),
            ),
        );
        let b = s.contour[s.selected];
        chart.series.push(Series::markers(
            format!("least-dV point on it ({:.2} m/s)", s.removal_dv_m_s),
            vec![(b.y / 1e6, b.x / 1e6)],
            Rgb(120, 60, 160),
            Marker::Triangle,
        ));
    }
    render(&chart, dir, "bplane")
}

/// 1σ/3σ ellipse points of a delivery (km), centred at `c` (B·T, B·R), in (B·T, B·R) km.
fn delivery_ellipse(c: (f64, f64), d: &Delivery, k: f64) -> Vec<(f64, f64)> {
    let cov = d.rho * d.sigma_b_r_km * d.sigma_b_t_km;
    let p = Matrix2::new(d.sigma_b_r_km.powi(2), cov, cov, d.sigma_b_t_km.powi(2));
    // ellipse_points works in m and returns 1000 km; scale in and out.
    ellipse_points((c.0 * 1e3, c.1 * 1e3), &(p * 1e6), k)
        .into_iter()
        .map(|(x, y)| (x * 1e3, y * 1e3))
        .collect()
}

/// Figures of `tcm mc`: ΔV histograms per TCM and of the total (`dv_<tcm>`, `dv_total`, with
/// the 99th percentile marked), and the B-plane after each TCM (`bplane_<tcm>`: samples, the
/// Monte Carlo 1σ and 3σ ellipses and mean, LinCov's 3σ ellipse and mean, the aimpoint; km).
///
/// # Errors
/// [`PlotError`] when a figure cannot be written.
pub fn mc(dir: &Path, r: &McResults, records: &[SampleRecord]) -> Result<(), PlotError> {
    let ctx = &r.context;
    for (k, t) in r.tcms.iter().enumerate() {
        let values: Vec<f64> = records.iter().map(|s| s.tcms[k].dv_mag_m_s()).collect();
        render_histogram(
            &HistogramChart {
                title: format!(
                    "{} ({}) dV over {} samples  [Raofi Table 6]",
                    t.name,
                    t.location,
                    values.len()
                ),
                x_label: "commanded dV, m/s".into(),
                values,
                bins: 50,
                color: Rgb::palette(k),
                ref_lines: vec![RefLine::vertical(
                    t.dv_m_s.p99,
                    format!("99 %: {:.2} m/s", t.dv_m_s.p99),
                    Rgb(200, 60, 40),
                )],
                ..HistogramChart::default()
            },
            dir,
            &format!("dv_{}", column_prefix(&t.name)),
        )?;
        let aim = (ctx.aimpoint_b_t_km, ctx.aimpoint_b_r_km);
        let m = &t.delivery;
        let centre = (aim.0 + m.mean_b_t_km, aim.1 + m.mean_b_r_km);
        let pts: Vec<(f64, f64)> = records
            .iter()
            .map(|s| (aim.0 + s.tcms[k].delivery[1], aim.1 + s.tcms[k].delivery[0]))
            .collect();
        let l = &t.lincov;
        let lin_centre = (aim.0 + l.mean_b_t_km, aim.1 + l.mean_b_r_km);
        let mut series = vec![
            Series::markers("samples", pts, Rgb(150, 150, 150), Marker::Circle),
            Series::line(
                "Monte Carlo 1-sigma",
                delivery_ellipse(centre, m, 1.0),
                Rgb(40, 110, 200),
            ),
            Series::line(
                "Monte Carlo 3-sigma",
                delivery_ellipse(centre, m, 3.0),
                Rgb(40, 110, 200),
            ),
            Series::line(
                "LinCov 3-sigma",
                delivery_ellipse(lin_centre, l, 3.0),
                Rgb(230, 140, 20),
            ),
            Series::star("aimpoint", vec![aim]),
            Series::markers(
                format!(
                    "Monte Carlo mean: {:+.2} km B.R, {:+.2} km B.T off the aimpoint",
                    m.mean_b_r_km, m.mean_b_t_km
                ),
                vec![centre],
                Rgb(40, 110, 200),
                Marker::Cross,
            ),
            Series::markers(
                format!(
                    "LinCov mean: {:+.2} km B.R, {:+.2} km B.T",
                    l.mean_b_r_km, l.mean_b_t_km
                ),
                vec![lin_centre],
                Rgb(230, 140, 20),
                Marker::Square,
            ),
        ];
        if 3.0 * m.smaa_km > 0.2 * ctx.impact_radius_km {
            series.push(Series::line(
                format!("impact circle, {:.0} km", ctx.impact_radius_km),
                circle(ctx.impact_radius_km * 1e3)
                    .into_iter()
                    .map(|(x, y)| (x * 1e3, y * 1e3))
                    .collect(),
                Rgb(200, 60, 40),
            ));
        }
        render(
            &Chart {
                title: format!(
                    "B-plane after {} ({})  [Raofi Table 10]",
                    t.name, t.location
                ),
                x_label: "B.T, km".into(),
                y_label: "B.R, km".into(),
                series,
                aspect: Aspect::Equal,
                ..Chart::default()
            },
            dir,
            &format!("bplane_{}", column_prefix(&t.name)),
        )?;
    }
    let totals: Vec<f64> = records.iter().map(SampleRecord::total_dv_m_s).collect();
    let p99 = r.total_dv_m_s.p99;
    render_histogram(
        &HistogramChart {
            title: format!("Total dV over {} samples  [Raofi Tables 6-7]", totals.len()),
            x_label: "sum of commanded dV, m/s".into(),
            values: totals,
            bins: 60,
            color: Rgb::palette(0),
            ref_lines: vec![RefLine::vertical(
                p99,
                format!("99 %: {p99:.2} m/s"),
                Rgb(200, 60, 40),
            )],
            ..HistogramChart::default()
        },
        dir,
        "dv_total",
    )
}

/// `tcm budget`'s figure (Table 7): per trajectory the ΔV99 of `tcm mc` (circles) and the
/// total with the line items (stars), against the allocation (dashed).
///
/// # Errors
/// A figure that cannot be written.
pub fn budget(dir: &Path, r: &BudgetResults) -> Result<(), PlotError> {
    let at = |f: &dyn Fn(&crate::budget::Column) -> f64| -> Vec<(f64, f64)> {
        r.trajectories
            .iter()
            .enumerate()
            .map(|(i, c)| (i as f64, f(c)))
            .collect()
    };
    let series = vec![
        Series::markers(
            "mission total dV99 (tcm mc)",
            at(&|c| c.cbe_dv99_m_s),
            Rgb::palette(0),
            Marker::Circle,
        ),
        Series::markers(
            "total dV99 with the line items",
            at(&|c| c.total_dv99_m_s),
            Rgb::palette(1),
            Marker::Star,
        ),
    ];
    let hi = r
        .trajectories
        .iter()
        .map(|c| c.total_dv99_m_s)
        .fold(r.allocation_m_s, f64::max);
    let lo = r
        .trajectories
        .iter()
        .map(|c| c.cbe_dv99_m_s)
        .fold(hi, f64::min);
    let n = r.trajectories.len() as f64;
    render(
        &Chart {
            title: "TCM total dV budget  [Raofi Table 7]".into(),
            x_label: "trajectory".into(),
            y_label: "dV at 99 % probability, m/s".into(),
            series,
            ref_lines: vec![RefLine::horizontal(
                r.allocation_m_s,
                format!("allocation {:.0} m/s", r.allocation_m_s),
                Rgb(200, 60, 40),
            )],
            x_range: Some((-0.5, n - 0.5)),
            y_range: Some(((lo - 3.0).max(0.0), hi + 2.0)),
            x_tick_labels: r
                .trajectories
                .iter()
                .enumerate()
                .map(|(i, c)| {
                    // A file trajectory is labelled by its stem (paths are long).
                    let name = Path::new(&c.trajectory)
                        .file_stem()
                        .map_or_else(|| c.trajectory.clone(), |s| s.to_string_lossy().into());
                    (i as f64, name)
                })
                .collect(),
            ..Chart::default()
        },
        dir,
        "budget",
    )
    .map(|_| ())
}
