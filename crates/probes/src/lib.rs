//! `marsnet target`: delivery of a network of small ballistic probes from one carrier
//! (Albert & Schaub, "Co-Delivery of Multiple Small Probes to the Martian Surface").
//!
//! * [`scenario`] — the scenario file (`cerberus-network` by default) and its models.
//! * [`delivery`] — carrier back-propagation, impulsive jettison in RTN, flight to the surface.
//! * [`network`] — pairwise distances of landing sites.
//! * [`sweep`] — Table 1 / Figs. 1–2: ±along-track and ±cross-track jettisons.
//! * [`downrange`] — targets as downrange/crossrange offsets from the central site.
//! * [`targeting`] — the landing-coordinate Jacobian and least-norm jettison (Eqs. 4–8).
//! * [`demo`], [`linearity`] — Figs. 3 and 4: linearized targeting and its limits.
//! * [`design`] — Section V: common-speed network design (Fig. 6, Table 2).
//! * [`central`] — the central landing site and its downrange frame (shared by the above).
//! * [`design_report`] — everything `target design` computes and its typed results.
//! * [`mc`] — Section VI: Monte Carlo of the delivered network (Tables 3–4, Figs. 7–8).
//! * [`study`] — `target sweep|design|mc` as [`marsnet_engine::Study`] impls.
//! * [`tables`], [`plots`], [`foxglove_log`] — the text and CSV tables, the figures and the
//!   `run.mcap` topics of each run, from its typed results.

pub mod central;
pub mod delivery;
pub mod demo;
pub mod design;
pub mod design_report;
pub mod downrange;
pub mod error;
pub mod foxglove_log;
pub mod linearity;
pub mod mc;
pub mod network;
pub mod plots;
pub mod scenario;
pub mod study;
pub mod sweep;
pub mod tables;
pub mod targeting;

pub use error::TargetError;
pub use scenario::{Models, TargetScenario};
