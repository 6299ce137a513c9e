//! Errors of the `target` analysis.

use marsnet_atmosphere::AtmosphereError;
use marsnet_dynamics::trajectory::TrajectoryError;

/// Why a `target` computation failed.
#[derive(Debug, thiserror::Error)]
pub enum TargetError {
    /// The atmosphere could not be built.
    #[error("building the atmosphere model")]
    Atmosphere(#[from] AtmosphereError),
    /// The density dispersion's ensembles or KL model could not be loaded.
    #[error("loading the density dispersion")]
    Dispersion(#[from] marsnet_atmosphere::DispersionError),
    /// A propagation failed.
    #[error("{what}")]
    Propagation {
        /// Which trajectory.
        what: String,
        /// The cause (boxed: trajectory errors carry the integrator's state).
        #[source]
        source: Box<TrajectoryError>,
    },
    /// The entry loads of a flight could not be measured.
    #[error("{what}: measuring the entry loads")]
    Loads {
        /// Which trajectory.
        what: String,
        /// The cause (a density lookup).
        #[source]
        source: Box<marsnet_dynamics::EomError>,
    },
    /// The carrier state has no RTN frame (rectilinear motion).
    #[error("carrier state at t = {t_s} s has no RTN frame (position parallel to velocity)")]
    DegenerateRtn {
        /// Time, s.
        t_s: f64,
    },
    /// A probe that must land missed the planet.
    #[error(
        "{what}: the probe misses the planet (periapsis altitude {periapsis_altitude_km:.1} km)"
    )]
    Missed {
        /// Which probe.
        what: String,
        /// Periapsis altitude, km.
        periapsis_altitude_km: f64,
    },
    /// J Jᵀ is singular: no least-norm jettison exists.
    #[error("the landing-coordinate Jacobian at t = {t_s:.0} s is singular (det(J Jᵀ) = {det:e})")]
    SingularJacobian {
        /// Jettison time, s.
        t_s: f64,
        /// det(J Jᵀ).
        det: f64,
    },
    /// |Vj| never equals the common speed inside the jettison-time bracket.
    #[error(
        "pair {pair}: |Vj| does not reach {speed_m_s} m/s between E-{lo_days} and E-{hi_days} days (|Vj| ranges {min_m_s:.4} to {max_m_s:.4} m/s)"
    )]
    NoRoot {
        /// Pair name.
        pair: String,
        /// The common speed, m/s.
        speed_m_s: f64,
        /// Bracket, days.
        lo_days: f64,
        /// Bracket, days.
        hi_days: f64,
        /// Smallest |Vj| seen.
        min_m_s: f64,
        /// Largest |Vj| seen.
        max_m_s: f64,
    },
    /// The jettison-time root solve failed.
    #[error("pair {pair}: solving for the jettison time")]
    RootSolve {
        /// Pair name.
        pair: String,
        /// The cause.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// Density dispersions were asked for without a tabulated nominal atmosphere.
    #[error(
        "density dispersions need a tabulated nominal atmosphere (atmosphere.model = \"table\")"
    )]
    NoNominalTable,
    /// The variance decomposition was asked of one shard of a run.
    #[error(
        "the variance decomposition (mc.decompose_trials = {decompose_trials}) runs only unsharded; set it to 0 for --shard runs"
    )]
    DecompositionSharded {
        /// `mc.decompose_trials`.
        decompose_trials: usize,
    },
}
