//! `marsnet tcm`: the Phoenix 2007 flight-path-control analysis of Raofi — statistical
//! trajectory-correction-maneuver ΔV and delivery accuracy for a Mars lander.
//!
//! * [`scenario`] — the inputs (dates, constants, aimpoint, injection ellipse, bias, TCM
//!   schedule, Gates model, Monte Carlo settings).
//! * [`edl`] — the scenario's EDL vehicle and the chain B-plane → entry state → landing site.
//! * [`nominal`] — n-body propagation with STMs, B-plane targets, differential correction.
//! * [`design`] — nominal, K matrices, bias and its removal, aimpoint contour, FOM.
//! * [`gates`] — the Gates maneuver-execution-error model (Table 2).
//! * [`equilibrate`] — the inverse of a badly scaled K for the joint optimizers.
//! * [`joint`] — TCM-1/TCM-2 joint ΔV optimization.
//! * [`joint3`] — TCM-1/2/3 joint ΔV optimization with a radially biased TCM-2 aimpoint.
//! * [`covariance`] — user 6 × 6 injection and OD covariances (RTN or EME2000).
//! * [`retarget`] — the deterministic ΔV at a TCM that moves the aimpoint to another site.
//! * [`shutdown`] — the launch vehicle's probability of command shutdown: injection deficits.
//! * [`chain`] — the linear TCM chain built from a design, shared by:
//!   [`mc`] (`tcm mc`: per-sample records, Tables 6/10/11) and [`lincov`] (the linear
//!   covariance analysis of the same chain).
//! * [`budget`] — `tcm budget`: the mission ΔV budget (Table 7) from variant Monte Carlos.
//! * [`selection`] — the statistical aimpoint selection (Monte Carlo ΔV99 of contour points)
//!   and the whole `tcm design`.
//! * [`summary`] — the results of `tcm design`; [`report`], [`tables`], [`plots`],
//!   [`foxglove_log`] — the report, CSV tables, figures and MCAP topics, from typed results.
//! * [`study`] — `tcm design` and `tcm mc` on the engine ([`marsnet_engine::Study`]).
//!
//! Module layering (each imports only modules before it; none imports one that imports it
//! back): covariance, gates, equilibrate → joint, joint3 → scenario → edl → nominal → design → retarget, shutdown → chain → lincov → mc → budget →
//! selection → summary → report, tables, plots, foxglove_log → study.

pub mod budget;
pub mod chain;
pub mod covariance;
pub mod design;
pub mod edl;
pub mod equilibrate;
pub mod foxglove_log;
pub mod gates;
pub mod joint;
pub mod joint3;
pub mod lincov;
pub mod mc;
pub use marsnet_dynamics::arrival::nbody as nominal;
pub mod plots;
pub mod report;
pub mod retarget;
pub mod scenario;
pub mod selection;
pub mod shutdown;
pub mod study;
pub mod summary;
pub mod tables;
#[cfg(test)]
mod test_rng;
