//! The human tables on stdout and the CSV tables of each `target` run, as functions of the
//! typed results (and, for the CSV files, of the run's design): [`sweep`] (Table 1),
//! [`design`] (Table 2, Figs. 3, 4, 6), [`mc`] (Table 4, the variance decomposition), and the
//! entry-load columns and statistics every per-flight table shares ([`loads`]).

pub mod design;
pub mod loads;
pub mod mc;
pub mod sweep;
