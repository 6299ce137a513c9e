//! `marsnet target sweep|design|mc` on the engine: one [`marsnet_engine::Study`] per
//! subcommand. Each names its run, computes its design, trials and typed results from the
//! analysis modules and writes its files through the [`crate::tables`], [`crate::plots`] and
//! [`crate::foxglove_log`] sinks.

pub mod design;
pub mod mc;
pub mod sweep;

pub use design::Design;
pub use mc::{Mc, McDesign};
pub use sweep::Sweep;
