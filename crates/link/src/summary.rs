//! The `results` of summary.json for `link design` (30-link.md "summary.json results keys").

use marsnet_dynamics::loads::FlightLoads;
use marsnet_dynamics::time::format_utc;
use serde::Serialize;

use crate::design::{EVENT_KEYS, LinkDesign};
use crate::dte::{DteRow, SubMarsRow};
use crate::marco_map::BestTarget;
use crate::relay::{AssetKind, LinkSample};

/// `events_s`: event times since entry, s.
#[derive(Debug, Clone, Serialize)]
pub struct EventsSummary {
    /// Entry interface (0).
    pub entry: f64,
    /// Parachute deploy.
    pub parachute: f64,
    /// Heat-shield jettison.
    pub heatshield: f64,
    /// Leg deploy.
    pub legs: f64,
    /// Lander separation.
    pub lander_separation: f64,
    /// Touchdown.
    pub touchdown: f64,
}

/// The link at one event. `rx_dbm`/`margin_db` are null without line of sight.
#[derive(Debug, Clone, Serialize)]
pub struct EventLink {
    /// Received power, dBm.
    pub rx_dbm: Option<f64>,
    /// Margin to the asset's threshold, dB.
    pub margin_db: Option<f64>,
    /// Range, km.
    pub range_km: f64,
    /// Antenna (transmit cone) angle at the lander, deg.
    pub antenna_angle_deg: f64,
    /// Elevation above the lander's horizon, deg.
    pub elevation_deg: f64,
    /// Line of sight blocked (Mars, or Mars below the station's mask).
    pub occulted: bool,
}

impl From<&LinkSample> for EventLink {
    fn from(s: &LinkSample) -> Self {
        Self {
            rx_dbm: s.rx_dbm(),
            margin_db: s.margin_db(),
            range_km: s.range_m() / 1e3,
            antenna_angle_deg: s.tx_cone_deg,
            elevation_deg: s.elevation_deg,
            occulted: s.occulted,
        }
    }
}

/// The five events of one asset.
#[derive(Debug, Clone, Serialize)]
pub struct AssetEvents {
    /// Entry interface.
    pub entry: EventLink,
    /// Parachute deploy.
    pub parachute: EventLink,
    /// Lander separation.
    pub lander_separation: EventLink,
    /// Touchdown + 1 min.
    pub td_plus_1min: EventLink,
    /// Touchdown + 5 min.
    pub td_plus_5min: EventLink,
}

/// One asset.
#[derive(Debug, Clone, Serialize)]
pub struct AssetSummary {
    /// Name.
    pub name: String,
    /// Kind.
    pub kind: AssetKind,
    /// Threshold, dBm.
    pub threshold_dbm: f64,
    /// Values at the events.
    pub events: AssetEvents,
    /// Seconds of the relay window (relay start → touchdown + after) with margin ≥ 0.
    pub relay_window_s_above_threshold: f64,
    /// Seconds of the relay window in all.
    pub relay_window_s: f64,
}

/// `mro_window`: the phased orbiter and its window (`min_deg`, `max_deg`, `width_deg`, the
/// timing margin and the targetable range).
#[derive(Debug, Clone, Serialize)]
pub struct WindowSummary {
    /// The phased orbiter.
    pub orbiter: String,
    /// The window.
    #[serde(flatten)]
    pub window: crate::phasing::PhasingWindow,
}

/// Context beside the contract keys.
#[derive(Debug, Clone, Serialize)]
pub struct Context {
    /// Where the entry state came from: `chain` or `scenario`.
    pub entry_state: crate::scenario::EntrySource,
    /// Entry epoch, UTC.
    pub entry_epoch_utc: String,
    /// Touchdown epoch, UTC (spacecraft time).
    pub touchdown_epoch_utc: String,
    /// Entry point (after landing-site targeting): latitude, deg.
    pub entry_lat_deg: f64,
    /// Entry point longitude, deg.
    pub entry_lon_deg: f64,
    /// Entry speed (planet-relative), m/s.
    pub entry_speed_m_s: f64,
    /// Entry flight-path angle, deg.
    pub entry_fpa_deg: f64,
    /// Entry heading, deg.
    pub entry_heading_deg: f64,
    /// Touchdown miss from the site, m (null if the entry was not solved for the site; the
    /// arrival chain's miss with the chain).
    pub landing_site_miss_m: Option<f64>,
    /// The lander's v∞ from its entry state, km/s.
    pub lander_vinf_km_s: f64,
    /// Lambert (launch → entry) arrival v∞, km/s.
    pub lambert_vinf_km_s: Option<f64>,
    /// Angle between the two v∞ directions, deg.
    pub lambert_vinf_angle_deg: Option<f64>,
    /// The lander's B·R, B·T in the flyby B-plane, km.
    pub lander_b_km: (f64, f64),
    /// Phasing-map grid (rows × columns).
    pub phasing_grid: (usize, usize),
    /// Flyby-map grid (B·R × B·T points).
    pub marco_grid: (usize, usize),
    /// Flyby-map periapsis epoch, s after entry.
    pub marco_periapsis_after_entry_s: f64,
}

/// One asset's roll sweep, summarised.
#[derive(Debug, Clone, Serialize)]
pub struct RollSummary {
    /// Asset.
    pub asset: String,
    /// Worst minimum margin under the chute over the rolls swept, dB (null: occulted).
    pub worst_margin_under_chute_db: Option<f64>,
    /// The roll giving it, deg.
    pub worst_roll_deg: f64,
    /// Best minimum margin under the chute over the rolls swept, dB (null: occulted at every
    /// roll).
    pub best_margin_under_chute_db: Option<f64>,
    /// Share of the rolls with a minimum margin under the chute below 0 dB.
    pub share_below_threshold_under_chute: f64,
}

/// summary.json `results` of `link design`.
#[derive(Debug, Clone, Serialize)]
pub struct DesignSummary {
    /// Event times, s since entry.
    pub events_s: EventsSummary,
    /// Entry loads of the nominal flight ([`crate::loads`]).
    pub loads: FlightLoads,
    /// Entry loads of the no-chute reference (ballistic to impact).
    pub no_chute_loads: FlightLoads,
    /// Per asset.
    pub assets: Vec<AssetSummary>,
    /// DTE geometry table (Table 1), one row per launch date.
    pub dte: Vec<DteRow>,
    /// The phased orbiter's geometry (Table 2), one row per launch date.
    pub mro_table: Vec<crate::launch_period::MroRow>,
    /// The run's arrival (null with the stand-in entry state; then `context` gives the entry
    /// state's own v∞ and the Lambert one).
    pub arrival: Option<crate::arrival::ArrivalSummary>,
    /// Each launch date's arrival (empty with the stand-in entry state).
    pub launch_period: Vec<crate::arrival::ArrivalSummary>,
    /// Sub-Mars point.
    pub sub_mars_point: Vec<SubMarsRow>,
    /// Phasing window (null if none).
    pub mro_window: Option<WindowSummary>,
    /// Best flyby targets.
    pub marco_best: Vec<BestTarget>,
    /// Roll sensitivity per Mars asset: worst roll and share of rolls below threshold.
    pub roll_sweep: Vec<RollSummary>,
    /// Doppler predicts per Earth station and relay.
    pub doppler: crate::doppler::DopplerSummary,
    /// Context.
    pub context: Context,
}

/// The summary of a design; `relay_start_s` is the start of the 8 kb/s window.
pub fn design_summary(d: &LinkDesign, relay_start_s: f64) -> DesignSummary {
    let ev = d.track.edl.events;
    let assets = d
        .assets
        .iter()
        .map(|a| {
            let e: Vec<EventLink> = a.at_events.iter().map(EventLink::from).collect();
            let dt = d.times_s.get(1).map_or(1.0, |t1| t1 - d.times_s[0]);
            let window: Vec<&LinkSample> =
                a.series.iter().filter(|s| s.t_s >= relay_start_s).collect();
            let above = window
                .iter()
                .filter(|s| s.margin_db().is_some_and(|m| m >= 0.0))
                .count();
            debug_assert_eq!(e.len(), EVENT_KEYS.len());
            AssetSummary {
                name: a.asset.name.clone(),
                kind: a.asset.kind,
                threshold_dbm: a.asset.params.threshold_dbm,
                events: AssetEvents {
                    entry: e[0].clone(),
                    parachute: e[1].clone(),
                    lander_separation: e[2].clone(),
                    td_plus_1min: e[3].clone(),
                    td_plus_5min: e[4].clone(),
                },
                relay_window_s_above_threshold: above as f64 * dt,
                relay_window_s: window.len() as f64 * dt,
            }
        })
        .collect();
    let entry = &d.track.edl.config.entry;
    DesignSummary {
        events_s: EventsSummary {
            entry: ev.entry_s,
            parachute: ev.parachute_s,
            heatshield: ev.heatshield_s,
            legs: ev.legs_s,
            lander_separation: ev.lander_separation_s,
            touchdown: ev.touchdown_s,
        },
        loads: d.track.edl.loads,
        no_chute_loads: d.doppler.no_chute.loads,
        assets,
        dte: d.dte.clone(),
        mro_table: d.mro_table.clone(),
        arrival: d.arrival.as_ref().map(crate::arrival::ArrivalSummary::of),
        launch_period: d.launch_period.clone(),
        sub_mars_point: d.sub_mars.clone(),
        mro_window: d.phasing.window.map(|w| WindowSummary {
            orbiter: d.phasing.orbiter.clone(),
            window: w,
        }),
        marco_best: d.marco.best.clone(),
        roll_sweep: d.roll_sweep.iter().map(roll_summary).collect(),
        doppler: d.doppler.summary(),
        context: Context {
            entry_state: if d.arrival.is_some() {
                crate::scenario::EntrySource::Chain
            } else {
                crate::scenario::EntrySource::Scenario
            },
            entry_epoch_utc: format_utc(d.entry_tdb_s),
            touchdown_epoch_utc: format_utc(d.entry_tdb_s + ev.touchdown_s),
            entry_lat_deg: entry.interface.lat_deg,
            entry_lon_deg: entry.interface.lon_deg,
            entry_speed_m_s: entry.interface.speed_m_s,
            entry_fpa_deg: entry.interface.fpa_deg,
            entry_heading_deg: entry.interface.heading_deg,
            landing_site_miss_m: d
                .site_solution
                .map(|s| s.0)
                .or(d.arrival.as_ref().map(|a| a.solution.miss_m)),
            lander_vinf_km_s: d.approach.vinf_icrf_m_s.norm() / 1e3,
            lambert_vinf_km_s: d.lambert_vinf_icrf_m_s.map(|v| v.norm() / 1e3),
            lambert_vinf_angle_deg: d
                .lambert_vinf_icrf_m_s
                .map(|v| v.angle(&d.approach.vinf_icrf_m_s).to_degrees()),
            lander_b_km: d.marco.lander_b_km,
            phasing_grid: (d.phasing.mean_anomaly_deg.len(), d.phasing.times_s.len()),
            marco_grid: (d.marco.b_r_km.len(), d.marco.b_t_km.len()),
            marco_periapsis_after_entry_s: d.marco.periapsis_after_entry_s,
        },
    }
}

/// The summary of one roll sweep.
pub fn roll_summary(r: &crate::design::RollSweep) -> RollSummary {
    let key = |v: &Option<f64>| v.unwrap_or(f64::NEG_INFINITY);
    let (k, worst) = r
        .min_margin_under_chute_db
        .iter()
        .enumerate()
        .min_by(|a, b| key(a.1).total_cmp(&key(b.1)))
        .map_or((0, None), |(k, v)| (k, *v));
    let below = r
        .min_margin_under_chute_db
        .iter()
        .filter(|v| v.is_none_or(|m| m < 0.0))
        .count();
    RollSummary {
        asset: r.asset.clone(),
        worst_margin_under_chute_db: worst,
        worst_roll_deg: r.roll_deg.get(k).copied().unwrap_or(0.0),
        best_margin_under_chute_db: r
            .min_margin_under_chute_db
            .iter()
            .flatten()
            .copied()
            .reduce(f64::max),
        share_below_threshold_under_chute: below as f64 / r.roll_deg.len().max(1) as f64,
    }
}
