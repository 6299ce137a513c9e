//! The Wallace et al. figures of each run, drawn with `marsnet_output::plot` into `plots/` of
//! the output folder: [`design`] (received power and margins over the EDL timeline, the
//! phasing map Fig. 6, the flyby target map Fig. 7, the Doppler predicts [`doppler`]) and
//! [`mc`] (Figs. 11–13) and [`mc_doppler`] (Figs. 17–19).

pub mod design;
pub mod doppler;
pub mod launch_period;
pub mod mc;
pub mod mc_doppler;
