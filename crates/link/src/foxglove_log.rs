//! The `link` topics of `run.mcap` (00-product.md "MCAP / Foxglove"):
//!
//! * `/link/<asset>/margin` ([`MarginMessage`]), one message per timeline sample. Log time is
//!   simulation time: 0 at the timeline start (entry − 420 s by default); each message carries
//!   `t_since_entry_s` too, so Foxglove's Plot panel can use either.
//! * `/link/scene` (`foxglove.SceneUpdate`, t = 0): frame `mars_fixed` (IAU 2015 body-fixed,
//!   unit 1000 km): Mars (a sphere of the EDL model's body radius), the lander's track over
//!   the timeline (approach, EDL, surface), each Mars asset's track, and for Earth stations a
//!   line from the landing site toward the Earth (10 units long) at touchdown.
//! * `/log` (`foxglove.Log`): the run's summary lines.
//! * `link mc`: `/link/case` per case and `/link/<asset>/trace` ([`TraceMessage`]) per grid
//!   time; per Earth station `/link/<station>/doppler_case` ([`DopplerCaseMessage`], the case's
//!   Doppler jumps and net shift, log time 0 like `/link/case`) and `/link/<station>/doppler`
//!   ([`DopplerTraceMessage`]: the nominal and no-chute Doppler and the min / 1st / 50th /
//!   99th percentile / max over cases of the differences from both) per grid time. The drawn
//!   cases' own traces are not logged (100 cases × 1100 s × 2 stations would add ~2 MB of
//!   near-duplicate series); case_doppler.f32 holds every case's.
//!
//! Asset names become topic names with spaces as `_` (`/link/Green_Bank/margin`).

use foxglove::messages::SceneUpdate;
use marsnet_output::scene::{line_strip_entity, log_message, metadata, rgba, sphere_entity};
use marsnet_output::{McapError, McapLog};
use nalgebra::Vector3;

use crate::design::LinkDesign;
use crate::mc::case::CaseResult;
use crate::mc::doppler_results::{PercentileTraces, StationDopplerStats};
use crate::mc::results::McResults;
use crate::relay::AssetKind;

/// Scene length unit, m (1000 km).
pub const SCENE_UNIT_M: f64 = 1.0e6;
const FRAME: &str = "mars_fixed";

/// One link sample on `/link/<asset>/margin`. Without line of sight `rx_dbm` and `margin_db`
/// are NaN and `occulted` is true.
#[derive(Debug, Clone, PartialEq, foxglove::Encode)]
pub struct MarginMessage {
    /// Time since entry, s.
    pub t_since_entry_s: f64,
    /// Received power, dBm.
    pub rx_dbm: f64,
    /// Margin to the threshold, dB.
    pub margin_db: f64,
    /// Threshold, dBm.
    pub threshold_dbm: f64,
    /// Range, km.
    pub range_km: f64,
    /// Transmit cone (antenna) angle, deg.
    pub antenna_angle_deg: f64,
    /// Transmit clock angle, deg.
    pub clock_angle_deg: f64,
    /// Elevation above the lander's horizon, deg.
    pub elevation_deg: f64,
    /// Transmit gain, dBic.
    pub g_tx_dbic: f64,
    /// Receive gain, dBic.
    pub g_rx_dbic: f64,
    /// Line of sight blocked.
    pub occulted: bool,
}

/// The topic of an asset's margin series.
pub fn margin_topic(asset: &str) -> String {
    format!("/link/{}/margin", asset.replace(' ', "_"))
}

fn scaled(v: &Vector3<f64>) -> [f64; 3] {
    [v.x / SCENE_UNIT_M, v.y / SCENE_UNIT_M, v.z / SCENE_UNIT_M]
}

/// The Mars-fixed scene of a design (module docs).
pub fn scene(d: &LinkDesign) -> SceneUpdate {
    let lander: Vec<[f64; 3]> = d.lander.iter().map(|l| scaled(&l.r_fixed_m)).collect();
    let mut entities = vec![
        sphere_entity(
            FRAME,
            "mars",
            [0.0; 3],
            2.0 * d.track.edl.config.body.radius_m / SCENE_UNIT_M,
            rgba(0.8, 0.35, 0.2, 0.9),
            Vec::new(),
        ),
        line_strip_entity(
            FRAME,
            "lander/track",
            &lander,
            rgba(1.0, 1.0, 1.0, 1.0),
            metadata(&[
                (
                    "touchdown_s",
                    format!("{:.1}", d.track.edl.events.touchdown_s),
                ),
                (
                    "parachute_s",
                    format!("{:.1}", d.track.edl.events.parachute_s),
                ),
            ]),
        ),
    ];
    let site = d.lander.last().map(|l| l.r_fixed_m).unwrap_or_default();
    for (k, a) in d.assets.iter().enumerate() {
        let color = match k % 4 {
            0 => rgba(0.3, 0.9, 0.4, 1.0),
            1 => rgba(0.3, 0.6, 1.0, 1.0),
            2 => rgba(1.0, 0.8, 0.2, 1.0),
            _ => rgba(0.9, 0.4, 0.9, 1.0),
        };
        let name = format!("asset/{}", a.asset.name);
        match a.asset.kind {
            AssetKind::Station => {
                // Direction toward the Earth from the site at the end of the timeline.
                let dir = earth_direction(d, k).unwrap_or_default();
                let p0 = scaled(&site);
                let p1 = scaled(&(site + dir * 10.0 * SCENE_UNIT_M));
                entities.push(line_strip_entity(
                    FRAME,
                    name,
                    &[p0, p1],
                    color,
                    metadata(&[("kind", "station".into())]),
                ));
            }
            _ => {
                let track: Vec<[f64; 3]> = a.points.iter().map(|p| scaled(&p.r_fixed_m)).collect();
                entities.push(line_strip_entity(
                    FRAME,
                    name,
                    &track,
                    color,
                    metadata(&[(
                        "kind",
                        match a.asset.kind {
                            AssetKind::Orbiter => "orbiter",
                            _ => "flyby",
                        }
                        .into(),
                    )]),
                ));
            }
        }
    }
    SceneUpdate {
        deletions: Vec::new(),
        entities,
    }
}

/// Unit vector from the site toward station asset `k` at the last timeline sample.
fn earth_direction(d: &LinkDesign, k: usize) -> Option<Vector3<f64>> {
    let a = d.assets.get(k)?;
    let p = a.points.last()?;
    let l = d.lander.last()?;
    (p.r_fixed_m - l.r_fixed_m).try_normalize(0.0)
}

/// `link design`: the margin series per asset, the scene and the summary lines.
///
/// # Errors
/// [`McapError`].
pub fn write_design(log: &mut McapLog, d: &LinkDesign, lines: &[String]) -> Result<(), McapError> {
    let t0 = d.times_s.first().copied().unwrap_or(0.0);
    log.write("/link/scene", 0, &scene(d))?;
    for line in lines {
        log.write("/log", 0, &log_message(0, true, line.clone()))?;
    }
    // Log times must not decrease across the file: time-major, then asset.
    let topics: Vec<String> = d
        .assets
        .iter()
        .map(|a| margin_topic(&a.asset.name))
        .collect();
    for (i, t) in d.times_s.iter().enumerate() {
        let ns = ((t - t0) * 1e9).round().max(0.0) as u64;
        for (a, topic) in d.assets.iter().zip(&topics) {
            let Some(s) = a.series.get(i) else { continue };
            let msg = MarginMessage {
                t_since_entry_s: s.t_s,
                rx_dbm: s.rx_dbm().unwrap_or(f64::NAN),
                margin_db: s.margin_db().unwrap_or(f64::NAN),
                threshold_dbm: s.terms.threshold_dbm,
                range_km: s.range_m() / 1e3,
                antenna_angle_deg: s.tx_cone_deg,
                clock_angle_deg: s.tx_clock_deg,
                elevation_deg: s.elevation_deg,
                g_tx_dbic: s.terms.g_tx_dbic,
                g_rx_dbic: s.terms.g_rx_dbic,
                occulted: s.occulted,
            };
            log.write(topic, ns, &msg)?;
        }
    }
    Ok(())
}

/// One time step of an asset's Monte Carlo traces on `/link/<asset>/trace` (log time:
/// simulation time, 0 at the timeline start). "No signal" percentiles are NaN.
#[derive(Debug, Clone, PartialEq, foxglove::Encode)]
pub struct TraceMessage {
    /// Time since entry, s.
    pub t_since_entry_s: f64,
    /// 1st percentile of the minimum received power in the previous window, dBm.
    pub p1_dbm: f64,
    /// 50th percentile, dBm.
    pub p50_dbm: f64,
    /// 99th percentile, dBm.
    pub p99_dbm: f64,
    /// Worst case (1st percentile − beard), dBm.
    pub worst_dbm: f64,
    /// Threshold, dBm.
    pub threshold_dbm: f64,
}

/// One case's record on `/link/case` (log time 0; Foxglove's Plot panel plots fields against
/// `case`).
#[derive(Debug, Clone, PartialEq, foxglove::Encode)]
pub struct CaseMessage {
    /// Case index.
    pub case: u64,
    /// Parachute deploy, s since entry.
    pub parachute_s: f64,
    /// Lander separation, s.
    pub lander_separation_s: f64,
    /// Touchdown, s.
    pub touchdown_s: f64,
    /// Roll, deg (NaN: the scenario's).
    pub roll_deg: f64,
    /// Entry FPA offset, deg.
    pub dfpa_deg: f64,
}

/// One grid time of an Earth station's Monte Carlo Doppler on `/link/<station>/doppler`
/// (log time: simulation time, 0 at the timeline start), Hz, positive = approaching.
#[derive(Debug, Clone, PartialEq, foxglove::Encode)]
pub struct DopplerTraceMessage {
    /// Time since entry (emission), s.
    pub t_since_entry_s: f64,
    /// Nominal Doppler shift.
    pub nominal_hz: f64,
    /// No-chute reference Doppler shift.
    pub no_chute_hz: f64,
    /// Smallest case − nominal.
    pub vs_nominal_min_hz: f64,
    /// 1st percentile of case − nominal.
    pub vs_nominal_p1_hz: f64,
    /// Median of case − nominal.
    pub vs_nominal_p50_hz: f64,
    /// 99th percentile of case − nominal.
    pub vs_nominal_p99_hz: f64,
    /// Largest case − nominal.
    pub vs_nominal_max_hz: f64,
    /// Smallest case − no-chute.
    pub vs_no_chute_min_hz: f64,
    /// 1st percentile of case − no-chute.
    pub vs_no_chute_p1_hz: f64,
    /// Median of case − no-chute.
    pub vs_no_chute_p50_hz: f64,
    /// 99th percentile of case − no-chute.
    pub vs_no_chute_p99_hz: f64,
    /// Largest case − no-chute.
    pub vs_no_chute_max_hz: f64,
}

impl DopplerTraceMessage {
    /// Grid time `k` of `s` at `t_since_entry_s`.
    fn at(s: &StationDopplerStats, k: usize, t_since_entry_s: f64) -> Self {
        let tr = &s.traces;
        let p = |x: &PercentileTraces| [x.min[k], x.p1[k], x.p50[k], x.p99[k], x.max[k]];
        let ([n0, n1, n50, n99, n100], [r0, r1, r50, r99, r100]) =
            (p(&tr.vs_nominal), p(&tr.vs_no_chute));
        Self {
            t_since_entry_s,
            nominal_hz: tr.nominal_hz[k],
            no_chute_hz: tr.no_chute_hz[k],
            vs_nominal_min_hz: n0,
            vs_nominal_p1_hz: n1,
            vs_nominal_p50_hz: n50,
            vs_nominal_p99_hz: n99,
            vs_nominal_max_hz: n100,
            vs_no_chute_min_hz: r0,
            vs_no_chute_p1_hz: r1,
            vs_no_chute_p50_hz: r50,
            vs_no_chute_p99_hz: r99,
            vs_no_chute_max_hz: r100,
        }
    }
}

/// One case's Doppler values at an Earth station on `/link/<station>/doppler_case` (log time
/// 0), Hz.
#[derive(Debug, Clone, PartialEq, foxglove::Encode)]
pub struct DopplerCaseMessage {
    /// Case index.
    pub case: u64,
    /// Doppler shift at the case's entry.
    pub at_entry_hz: f64,
    /// Net shift entry → touchdown.
    pub net_shift_entry_to_td_hz: f64,
    /// Jump of case − no-chute across the case's deploy.
    pub chute_jump_vs_no_chute_hz: f64,
    /// Jump of case − nominal across the case's deploy.
    pub chute_jump_vs_nominal_hz: f64,
}

/// The topic of an Earth station's `link mc` Doppler series (`suffix` "doppler" or
/// "doppler_case").
pub fn doppler_topic(station: &str, suffix: &str) -> String {
    format!("/link/{}/{suffix}", station.replace(' ', "_"))
}

/// The topic of an asset's Monte Carlo traces.
pub fn trace_topic(asset: &str) -> String {
    format!("/link/{}/trace", asset.replace(' ', "_"))
}

/// `link mc`: case records at t = 0, then the traces on simulation time.
///
/// # Errors
/// [`McapError`].
pub fn write_mc(
    log: &mut McapLog,
    results: &McResults,
    cases: &[CaseResult],
    lines: &[String],
) -> Result<(), McapError> {
    for line in lines {
        log.write("/log", 0, &log_message(0, true, line.clone()))?;
    }
    for c in cases {
        log.write(
            "/link/case",
            0,
            &CaseMessage {
                case: c.case,
                parachute_s: c.events.parachute_s,
                lander_separation_s: c.events.lander_separation_s,
                touchdown_s: c.events.touchdown_s,
                roll_deg: c.draws.roll_deg.unwrap_or(f64::NAN),
                dfpa_deg: c.draws.dfpa_deg,
            },
        )?;
    }
    let stations = &results.doppler.stations;
    let case_topics: Vec<String> = stations
        .iter()
        .map(|s| doppler_topic(&s.name, "doppler_case"))
        .collect();
    for c in cases {
        for (d, topic) in c.doppler.iter().zip(&case_topics) {
            let msg = DopplerCaseMessage {
                case: c.case,
                at_entry_hz: d.at_entry_hz,
                net_shift_entry_to_td_hz: d.net_shift_entry_to_td_hz,
                chute_jump_vs_no_chute_hz: d.chute_jump_vs_no_chute_hz,
                chute_jump_vs_nominal_hz: d.chute_jump_vs_nominal_hz,
            };
            log.write(topic, 0, &msg)?;
        }
    }
    let doppler_topics: Vec<String> = stations
        .iter()
        .map(|s| doppler_topic(&s.name, "doppler"))
        .collect();
    let t0 = results.times_s.first().copied().unwrap_or(0.0);
    let topics: Vec<String> = results
        .traces
        .iter()
        .map(|t| trace_topic(&t.asset))
        .collect();
    for (i, t) in results.times_s.iter().enumerate() {
        let ns = ((t - t0) * 1e9).round().max(0.0) as u64;
        for (tr, topic) in results.traces.iter().zip(&topics) {
            let v = |x: &[Option<f64>]| x.get(i).copied().flatten().unwrap_or(f64::NAN);
            log.write(
                topic,
                ns,
                &TraceMessage {
                    t_since_entry_s: *t,
                    p1_dbm: v(&tr.p1_dbm),
                    p50_dbm: v(&tr.p50_dbm),
                    p99_dbm: v(&tr.p99_dbm),
                    worst_dbm: v(&tr.worst_dbm),
                    threshold_dbm: tr.threshold_dbm,
                },
            )?;
        }
        for (s, topic) in stations.iter().zip(&doppler_topics) {
            log.write(topic, ns, &DopplerTraceMessage::at(s, i, *t))?;
        }
    }
    Ok(())
}
