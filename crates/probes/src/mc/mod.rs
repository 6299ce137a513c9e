//! `target mc`: Monte Carlo of the delivered network (Albert & Schaub Section VI, Tables 3–4,
//! Figs. 7–8).
//!
//! Each trial draws (Table 3), from its own random streams derived from (seed, trial index):
//!
//! * once per trial, shared by every probe: the atmospheric density profile (a Mars-GRAM
//!   Monte Carlo perturbation applied to the nominal table, a Karhunen–Loève synthesis, or
//!   none), the entry flight-path angle γ0 ~ N(γ0, (0.2°/3)²) and entry speed
//!   V0 ~ N(V0, (2 m/s / 3)²);
//! * per probe: β ~ U(β(1 − 5 %), β(1 + 5 %)) and jettison speed ~ U(V_j(1 − 10 %),
//!   V_j(1 + 10 %)).
//!
//! The dispersed entry state is back-propagated to each pair's jettison time; each probe is
//! jettisoned along the design's unit vector expressed in the *dispersed* carrier's RTN frame
//! (direction nominal, as in the paper) and flown to impact. The network metrics of
//! [`crate::network::network_errors`] (Eqs. 9–10) compare the trial's sites with the nominal
//! network: the same trial function run with every dispersion switched off, so an undispersed
//! trial has ε_c = ε_s = 0 exactly.
//!
//! Trials whose probes miss the planet, or whose propagation fails, are recorded with that
//! status, counted and excluded from the statistics — never dropped silently.
//!
//! Beyond the paper, `mc.carrier_recoil` makes the jettisons happen in time order on one
//! carrier whose velocity each unbalanced pair changes by −m_p (V_j+ + V_j−)/m_c (see
//! [`trial::McSetup`]).
//!
//! The run itself is [`crate::study::Mc`] on the engine: its design step designs the
//! network, builds the [`McSetup`] and flies the nominal network; a trial is [`trial_record`].

pub mod decompose;
pub mod draws;
pub mod record;
pub mod results;
pub mod trial;

pub use draws::{Draws, Source};
pub use record::{TrialRecord, TrialStatus};
pub use results::{McResults, TargetMcResults, results};
pub use trial::{McSetup, NetworkProbe, trial_record};
