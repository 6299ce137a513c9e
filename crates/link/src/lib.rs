//! marsnet link: EDL communications analysis after Wallace et al., "EDL Communications for the
//! 2018 InSight Mars Lander".
//!
//! * [`edl`] — the entry, descent and landing trajectory (hypersonic entry, parachute,
//!   heat-shield jettison, legs, lander separation, kinematic powered descent to touchdown),
//!   event times since entry, a sampled time series, entry-point targeting to a landing site,
//!   and the antenna attitude (backshell wrap-around patch antenna along −v_rel with a
//!   parachute wrist motion; lander helix up after separation).
//!
//! * [`track`] — the lander over the whole relay timeline (approach conic before entry, EDL,
//!   surface) with its active antenna's attitude.
//! * [`relay`] — relay assets (orbiters, flybys, Earth stations) and the lander → asset link
//!   at one time (range, cone/clock, occultation, elevation, link equation).
//! * [`dte`] — direct-to-Earth geometry per launch date (paper Table 1), sub-Mars point.
//! * [`phasing`] — the orbiter phasing map and window (paper Fig. 6).
//! * [`marco_map`] — the flyby B-plane target map and best targets (paper Fig. 7).
//! * [`design`] — `marsnet link design`: all of the above on the nominal trajectory.
//! * [`mc`] — `marsnet link mc`: the EDL Monte Carlo of the link margins (Table 3, Figs. 11–13)
//!   and of the Doppler predicts (Figs. 17–19).
//! * [`loads`] — entry loads of the EDL flights (peak deceleration, dynamic pressure,
//!   Sutton–Graves heat rate, heat load): columns, statistics, report lines.
//! * [`summary`] — the typed summary.json `results` of `link design`.
//! * [`report`], [`tables`], [`plots`], [`foxglove_log`] — the outputs (stdout report, CSV
//!   tables, figures, run.mcap topics) as functions of the design and the typed results.
//! * [`study`] — both commands as [`marsnet_engine::Study`] impls: what the binary runs.
//! * [`scenario`] — the `link` scenario (embedded `insight-2018`).
//!
//! SI units inside (m, s, rad, kg); names carry the units at the boundaries (`_deg`, `_m_s`).

pub mod arrival;
pub mod design;
pub mod doppler;
pub mod dte;
pub mod edl;
pub mod foxglove_log;
pub mod launch_period;
pub mod loads;
pub mod marco_map;
pub mod mc;
pub mod phasing;
pub mod plots;
pub mod relay;
pub mod report;
pub mod scenario;
pub mod study;
pub mod summary;
pub mod tables;
pub mod track;

pub use edl::{
    Attitude, EdlConfig, EdlError, EdlEvents, EdlSample, EdlTrajectory, LandingSiteOptions,
    LandingSiteSolution, Phase, fly_edl, fly_no_chute, solve_for_landing_site,
};
