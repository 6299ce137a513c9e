//! The `tcm` topics of `run.mcap` (00-product.md "MCAP / Foxglove"):
//!
//! * `/tcm/scene` (`foxglove.SceneUpdate`, t = 0): frame `icrf_sun` (heliocentric ICRF, unit
//!   10⁶ km): the Sun, the nominal transfer, the Earth's and Mars's paths over the flight, the
//!   Earth at launch and Mars at arrival (enlarged), and one marker per TCM (name and epoch in
//!   its metadata).
//! * `/log` (`foxglove.Log`): the run's summary lines (`tcm budget`: its Table 7).

use foxglove::messages::SceneUpdate;
use marsnet_dynamics::ephemeris::{Body, Ephemeris, EphemerisError};
use marsnet_dynamics::time::format_utc;
use marsnet_output::scene::{line_strip_entity, log_message, metadata, rgba, sphere_entity};
use marsnet_output::{McapError, McapLog};

use crate::design::TcmDesign;
use crate::mc::record::SampleRecord;
use crate::mc::results::McResults;
use crate::scenario::column_prefix;

/// Scene length unit, m (10⁶ km).
pub const SCENE_UNIT_M: f64 = 1.0e9;
const FRAME: &str = "icrf_sun";

/// Failure writing the tcm topics.
#[derive(Debug, thiserror::Error)]
pub enum LogError {
    /// The MCAP writer failed.
    #[error(transparent)]
    Mcap(#[from] McapError),
    /// Ephemeris lookup for the planets' paths failed.
    #[error("ephemeris for the scene")]
    Ephemeris(#[from] EphemerisError),
}

fn scaled(v: &nalgebra::Vector3<f64>) -> [f64; 3] {
    [v.x / SCENE_UNIT_M, v.y / SCENE_UNIT_M, v.z / SCENE_UNIT_M]
}

/// The heliocentric scene of a design.
///
/// # Errors
/// [`EphemerisError`] when a planet's path cannot be looked up.
pub fn scene(d: &TcmDesign, eph: &dyn Ephemeris) -> Result<SceneUpdate, EphemerisError> {
    let sc_path: Vec<[f64; 3]> = d.path.iter().map(|(_, r)| scaled(r)).collect();
    let (t0, t1) = (
        d.nominal.t0_tdb_s,
        d.path.last().map_or(d.nominal.t0_tdb_s, |p| p.0),
    );
    let n = 200;
    let planet = |b: Body| -> Result<Vec<[f64; 3]>, EphemerisError> {
        (0..=n)
            .map(|i| {
                let t = t0 + (t1 - t0) * i as f64 / n as f64;
                eph.state_icrf(b, t)
                    .map(|x| scaled(&x.fixed_rows::<3>(0).into_owned()))
            })
            .collect()
    };
    let earth = planet(Body::Earth)?;
    let mars = planet(Body::Mars)?;
    let mut entities = vec![
        sphere_entity(
            FRAME,
            "sun",
            [0.0; 3],
            1.39,
            rgba(1.0, 0.85, 0.2, 1.0),
            Vec::new(),
        ),
        line_strip_entity(
            FRAME,
            "trajectory/nominal",
            &sc_path,
            rgba(0.9, 0.9, 0.9, 1.0),
            metadata(&[("c3_km2_s2", format!("{:.3}", d.c3_m2_s2 / 1e6))]),
        ),
        line_strip_entity(
            FRAME,
            "path/earth",
            &earth,
            rgba(0.2, 0.5, 0.95, 0.8),
            Vec::new(),
        ),
        line_strip_entity(
            FRAME,
            "path/mars",
            &mars,
            rgba(0.8, 0.35, 0.2, 0.8),
            Vec::new(),
        ),
    ];
    if let (Some(e), Some(m)) = (earth.first(), mars.last()) {
        entities.push(sphere_entity(
            FRAME,
            "earth/launch",
            *e,
            3.0,
            rgba(0.2, 0.5, 0.95, 1.0),
            metadata(&[("epoch_utc", format_utc(d.launch_tdb_s))]),
        ));
        entities.push(sphere_entity(
            FRAME,
            "mars/arrival",
            *m,
            3.0,
            rgba(0.8, 0.35, 0.2, 1.0),
            metadata(&[("epoch_utc", format_utc(d.nominal.entry_tdb_s))]),
        ));
    }
    for tcm in &d.tcms {
        let r = tcm.state.fixed_rows::<3>(0).into_owned();
        entities.push(sphere_entity(
            FRAME,
            format!("tcm/{}", tcm.name),
            scaled(&r),
            1.5,
            rgba(0.3, 0.9, 0.4, 1.0),
            metadata(&[
                ("name", tcm.name.clone()),
                ("epoch_utc", format_utc(tcm.epoch_tdb_s)),
            ]),
        ));
    }
    Ok(SceneUpdate {
        deletions: Vec::new(),
        entities,
    })
}

/// `tcm design`: the scene at t = 0 and the summary lines on `/log`.
///
/// # Errors
/// [`LogError`].
pub fn write_design(
    log: &mut McapLog,
    d: &TcmDesign,
    eph: &dyn Ephemeris,
    lines: &[String],
) -> Result<(), LogError> {
    log.write("/tcm/scene", 0, &scene(d, eph)?)?;
    for line in lines {
        log.write("/log", 0, &log_message(0, true, line.clone()))?;
    }
    Ok(())
}

/// `tcm budget`: the report's lines (Table 7) on `/log`.
///
/// # Errors
/// A message that cannot be written.
pub fn write_budget(log: &mut McapLog, lines: &[String]) -> Result<(), LogError> {
    for line in lines {
        log.write("/log", 0, &log_message(0, true, line.clone()))?;
    }
    Ok(())
}

/// marsnet's per-sample record on `/tcm/sample`.
#[derive(Debug, Clone, PartialEq, foxglove::Encode)]
pub struct SampleMessage {
    /// Sample index.
    pub sample: u64,
    /// Σ |ΔV_k|, m/s.
    pub total_dv_m_s: f64,
}

/// One sample's B-plane point after one TCM, on `/tcm/bplane/<tcm>` (x–y plot in Foxglove's
/// Plot panel: `b_t_km` against `b_r_km`).
#[derive(Debug, Clone, PartialEq, foxglove::Encode)]
pub struct BPlaneMessage {
    /// Sample index.
    pub sample: u64,
    /// TCM name.
    pub tcm: String,
    /// |commanded ΔV| of this TCM, m/s.
    pub dv_m_s: f64,
    /// B·R after the TCM, km.
    pub b_r_km: f64,
    /// B·T after the TCM, km.
    pub b_t_km: f64,
    /// TCA deviation after the TCM, s.
    pub dtca_s: f64,
    /// Entry flight-path angle after the TCM, deg.
    pub fpa_deg: f64,
}

/// `/tcm/bplane/<prefix>` topic of a TCM.
pub fn bplane_topic(name: &str) -> String {
    format!("/tcm/bplane/{}", column_prefix(name))
}

/// `tcm mc`: per sample (log_time = sample index × 1 s) `/tcm/sample` and one
/// `/tcm/bplane/<tcm>` point per TCM; summary lines on `/log` at the end.
///
/// # Errors
/// [`LogError`].
pub fn write_mc(
    log: &mut McapLog,
    results: &McResults,
    records: &[SampleRecord],
    lines: &[String],
) -> Result<(), LogError> {
    let ctx = &results.context;
    let topics: Vec<String> = ctx.names.iter().map(|n| bplane_topic(n)).collect();
    let mut last = 0;
    for r in records {
        let t = r.sample * marsnet_output::scene::NS_PER_S;
        last = t;
        log.write(
            "/tcm/sample",
            t,
            &SampleMessage {
                sample: r.sample,
                total_dv_m_s: r.total_dv_m_s(),
            },
        )?;
        for ((m, topic), name) in r.tcms.iter().zip(&topics).zip(&ctx.names) {
            log.write(
                topic,
                t,
                &BPlaneMessage {
                    sample: r.sample,
                    tcm: name.clone(),
                    dv_m_s: m.dv_mag_m_s(),
                    b_r_km: ctx.aimpoint_b_r_km + m.delivery[0],
                    b_t_km: ctx.aimpoint_b_t_km + m.delivery[1],
                    dtca_s: m.delivery[2],
                    fpa_deg: ctx.nominal_fpa_deg + m.dfpa_deg,
                },
            )?;
        }
    }
    for line in lines {
        log.write("/log", last, &log_message(last, true, line.clone()))?;
    }
    Ok(())
}
