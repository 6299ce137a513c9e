//! The EDL trajectory, event sequence and antenna attitude of an InSight-like lander.
//!
//! # Model
//!
//! Sources: Wallace et al., "EDL Communications for the 2018 InSight Mars Lander" (event
//! sequence, antennas); public InSight facts (entry 2018-11-26 ~19:39:03 UTC spacecraft time,
//! touchdown 19:44:52 UTC ≈ E+349 s; entry radius 3522.2 km, inertial flight-path angle ≈ −12°,
//! inertial speed ≈ 5.5 km/s; site 4.502° N, 135.623° E; entry mass 608 kg; 2.64 m 70°
//! sphere-cone; 11.8 m disk-gap-band parachute; heat shield off 15 s after deploy, legs 10 s
//! later, lander separation 41 s before touchdown, touchdown ≈ 2.4 m/s).
//!
//! The vehicle is a point mass in the inertial Cartesian equations of
//! [`marsnet_dynamics::eom::CartesianEom`] (J2 gravity, drag on v_rel = v − ω × r, no lift),
//! integrated by DOPRI5 with events ([`marsnet_dynamics::integrator`]). Time is seconds since
//! entry (t = 0). The inertial frame is the one of [`marsnet_dynamics::frames`]: aligned with
//! planet-fixed at entry ([`attitude::inertial_to_icrf`] turns it into ICRF).
//!
//! 1. **Hypersonic entry**, t ∈ [0, t_chute]: β = m/(C_D A), A = π D²/4 of the aeroshell.
//! 2. **Parachute deploy** at the first falling zero of g = q − q* of a trigger quantity q
//!    ([`ParachuteTrigger`]: Mach = V_rel/a(h), planet-relative speed, or dynamic pressure
//!    ½ρV_rel²), located on the dense output by the integrator's event finder (1 µs). The chute
//!    is fully open at once (no inflation transient). Under it β = m/(C_D,chute A_chute +
//!    (C_D A)_capsule).
//! 3. **Heat-shield jettison** at t_chute + 15 s (configurable): the mass drops by the
//!    heat-shield mass, the drag area is kept.
//! 4. **Leg deploy** 10 s later: an event time only.
//! 5. **Lander separation** at the first falling crossing of a height z_sep above the
//!    landing-site surface (surface altitude above the reference sphere is an input; the whole
//!    planet is taken at that altitude).
//! 6. **Powered descent** (kinematic, not integrated): with descent rate w_s, horizontal speed
//!    u_s and height z_s at separation, a braking segment with constant vertical and horizontal
//!    decelerations brings the descent rate to the touchdown speed v_td and the horizontal
//!    speed to 0 at the constant-velocity height z_cv, lasting T_b = 2 (z_s − z_cv)/(w_s + v_td);
//!    then a constant-velocity vertical segment of z_cv / v_td. So, by this model's definition,
//!    touchdown − separation = 2 (z_s − z_cv)/(w_s + v_td) + z_cv/v_td. The horizontal path
//!    is a great circle along the separation heading. The default z_sep = 1010 m gives ≈ 41 s (descent rate ≈ 58 m/s at separation).
//!
//! The **no-chute reference** ([`fly_no_chute`], Wallace et al. Fig. 19) is phase 1 flown with
//! the impact as its only event: the aeroshell's β all the way to the surface.
//!
//! The speed of sound is a = √(γ R T(h)), γ = 1.29, R = 191.8 J/(kg K), with T from the
//! density table's temperature column (Mars-GRAM 2010 nominal has one); a table without it uses
//! a constant (230 m/s by default).
//!
//! ## Stand-in parameters (not tuned to match the flight)
//!
//! Hypersonic C_D = 1.65 (middle of 1.6–1.7); chute C_D = 0.6; capsule drag area under the
//! chute = the aeroshell area with C_D = 1 (5.47 m²); trigger Mach 1.7 (InSight: Mach/velocity
//! trigger around Mach 1.6–1.7); heat-shield mass 75 kg (InSight's is not in the sources
//! used); entry heading 80° (eastward approach; the published number is not used); surface
//! altitude −2.6 km (the site's MOLA elevation, applied to the reference sphere); z_cv = 20 m;
//! default entry point 2.4536° N, 124.1155° E (from [`solve_for_landing_site`] to the site).
//!
//! # Attitude
//!
//! * Before parachute deploy the backshell wrap-around patch antenna boresight b₀ = −v̂_rel;
//!   the clock reference c₀ is local north projected on the plane ⟂ b₀ (east if b₀ ∥ north),
//!   rotated about b₀ by the (uncontrolled, constant) roll angle.
//! * Under the parachute (deploy to separation) the wrist/pendulum stand-in tilts b₀ toward c₀
//!   by θ(t) = A sin(2π (t − t_chute)/P + φ): b = b₀ cos θ + c₀ sin θ, c = c₀ cos θ − b₀ sin θ
//!   (defaults A = 11°, P = 10 s, φ = 0; stand-ins).
//! * After lander separation the lander deck helix boresight is the local vertical (up); its
//!   clock reference is local north.

pub mod attitude;
pub mod config;
pub mod landing;
pub mod sequence;

#[cfg(test)]
mod tests;

use marsnet_atmosphere::{
    AbovePolicy, AtmosphereError, BelowPolicy, DensityTable, MARSGRAM2010_NOMINAL, RangePolicy,
};
use marsnet_dynamics::eom::EomError;
use marsnet_dynamics::integrator::IntegrationError;
use marsnet_dynamics::loads::FlightLoads;
use marsnet_dynamics::sphere::LatLon;
use nalgebra::Vector3;

pub use attitude::{Antenna, Attitude, inertial_to_icrf};
pub use config::{
    Aeroshell, AttitudeConfig, EdlConfig, EdlConfigError, EntryState, Parachute, ParachuteTrigger,
    PoweredDescent, Sequence, SpeedOfSound, VelocityFrame, mars_edl_body,
};
pub use landing::{EdlLander, LandingSiteOptions, LandingSiteSolution, solve_for_landing_site};
pub use sequence::{fly_edl, fly_no_chute};

/// Failure of an EDL computation.
#[derive(Debug, thiserror::Error)]
pub enum EdlError {
    /// An input is not physical.
    #[error("invalid EDL configuration: {0}")]
    InvalidConfig(EdlConfigError),
    /// The integrator (or the equations of motion) failed.
    #[error("EDL integration failed")]
    Integration(#[from] IntegrationError<EomError>),
    /// The atmosphere failed outside the integration.
    #[error("atmosphere")]
    Atmosphere(#[from] AtmosphereError),
    /// Surface reached, or time limit, before the parachute trigger.
    #[error("no parachute deploy: integration ended at t = {t_s:.3} s without the trigger")]
    NoParachuteDeploy {
        /// End of the entry phase, s.
        t_s: f64,
    },
    /// Surface reached, or time limit, before the separation height.
    #[error("no lander separation: integration ended at t = {t_s:.3} s")]
    NoSeparation {
        /// End of the parachute phase, s.
        t_s: f64,
    },
    /// No-chute reference: time limit before the surface.
    #[error("no impact: the no-chute flight ended at t = {t_s:.3} s above the surface")]
    NoImpact {
        /// End of the flight, s.
        t_s: f64,
    },
    /// Events out of their order.
    #[error("EDL events out of order: {0}")]
    SequenceOrder(String),
    /// The powered-descent model cannot start from the separation state.
    #[error("powered descent: {0}")]
    PoweredDescent(String),
    /// A time outside the sampled series.
    #[error("t = {t_s} s outside the trajectory [{start_s}, {end_s}] s")]
    TimeOutOfRange {
        /// Requested time, s.
        t_s: f64,
        /// First sample, s.
        start_s: f64,
        /// Last sample, s.
        end_s: f64,
    },
    /// The entry loads of the flight (an atmosphere failure while sampling them).
    #[error("entry loads")]
    Loads(#[source] EomError),
    /// Landing-site targeting did not converge.
    #[error("landing site not reached after {iterations} iterations (miss {miss_m:.1} m)")]
    LandingSiteNotConverged {
        /// Iterations taken.
        iterations: usize,
        /// Last miss distance, m.
        miss_m: f64,
    },
}

/// EDL phase of a sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Hypersonic entry (aeroshell).
    Entry,
    /// Under the parachute (before and after heat-shield jettison).
    Parachute,
    /// Kinematic powered descent after lander separation.
    PoweredDescent,
}

/// Event times, s since entry.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EdlEvents {
    /// Entry interface (0).
    pub entry_s: f64,
    /// Parachute deploy (trigger event).
    pub parachute_s: f64,
    /// Heat-shield jettison.
    pub heatshield_s: f64,
    /// Leg deploy.
    pub legs_s: f64,
    /// Lander separation.
    pub lander_separation_s: f64,
    /// Touchdown.
    pub touchdown_s: f64,
}

/// One output sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EdlSample {
    /// Time since entry, s.
    pub t_s: f64,
    /// Phase.
    pub phase: Phase,
    /// Inertial position, m.
    pub r_inertial_m: Vector3<f64>,
    /// Inertial velocity, m/s.
    pub v_inertial_m_s: Vector3<f64>,
    /// Planet-fixed position, m.
    pub r_fixed_m: Vector3<f64>,
    /// Planet-relative (atmosphere-relative) velocity in planet-fixed axes, m/s.
    pub v_fixed_m_s: Vector3<f64>,
    /// Geocentric latitude, rad.
    pub lat_rad: f64,
    /// East longitude, rad.
    pub lon_rad: f64,
    /// Altitude above the reference sphere, m.
    pub altitude_m: f64,
    /// Height above the landing-site surface, m.
    pub height_above_surface_m: f64,
    /// Planet-relative speed, m/s.
    pub speed_m_s: f64,
    /// Mach number.
    pub mach: f64,
    /// Dynamic pressure, Pa.
    pub dynamic_pressure_pa: f64,
    /// Planet-relative flight-path angle, rad.
    pub fpa_rad: f64,
}

/// An EDL trajectory: its inputs, event times and sampled series.
#[derive(Debug, Clone)]
pub struct EdlTrajectory {
    /// The inputs.
    pub config: EdlConfig,
    /// Event times since entry.
    pub events: EdlEvents,
    /// Samples every `config.output_step_s` from 0, plus a last one at touchdown.
    pub samples: Vec<EdlSample>,
    /// Touchdown point (geocentric latitude, east longitude).
    pub touchdown: LatLon,
    /// Touchdown speed, m/s.
    pub touchdown_speed_m_s: f64,
    /// Entry loads over the integrated phases (entry, parachute with and without the heat
    /// shield; the kinematic powered descent has no aerodynamic load): peak deceleration,
    /// dynamic pressure and Sutton–Graves heat rate with the aeroshell's nose radius, heat load.
    pub loads: FlightLoads,
}

impl EdlTrajectory {
    /// The samples around `t_s` and the fraction of the way from the first to the second,
    /// clamped to [0, 1] (the last two samples past the end; 0 between equal times). Needs at
    /// least one sample.
    pub(crate) fn bracket(&self, t_s: f64) -> (&EdlSample, &EdlSample, f64) {
        let s = &self.samples;
        let i = s
            .partition_point(|x| x.t_s <= t_s)
            .saturating_sub(1)
            .min(s.len().saturating_sub(2));
        let (a, b) = (&s[i], &s[(i + 1).min(s.len() - 1)]);
        let f = if b.t_s > a.t_s {
            ((t_s - a.t_s) / (b.t_s - a.t_s)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (a, b, f)
    }
}

/// The embedded Mars-GRAM 2010 nominal table (with temperature), zero density above 200 km and
/// log-linear extrapolation below 0 km (the surface stand-in is at −2.6 km).
pub fn nominal_atmosphere() -> Result<DensityTable, AtmosphereError> {
    DensityTable::embedded(
        MARSGRAM2010_NOMINAL,
        RangePolicy::new(AbovePolicy::Zero, BelowPolicy::Extrapolate),
    )
}
