//! The EDL event sequence: three integrated phases and a kinematic powered descent.

use marsnet_atmosphere::{Atmosphere, DensityTable};
use marsnet_dynamics::frames::{fixed_to_inertial, inertial_to_fixed, local_une};
use marsnet_dynamics::integrator::{
    Direction, Event, IntegrationError, Options, Solution, integrate,
};
use marsnet_dynamics::loads::{FlightLoads, Heating, LoadsMeter};
use marsnet_dynamics::sphere::{LatLon, destination};
use marsnet_dynamics::{Body, CartesianEom, EomError, PlanetRelative, Vehicle};
use nalgebra::{SVector, Vector3, Vector6};

use super::config::{EdlConfig, ParachuteTrigger, SpeedOfSound};
use super::{EdlError, EdlEvents, EdlSample, EdlTrajectory, Phase};

/// Atmosphere-relative quantities of an inertial state (shared by events and samples).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Air<'a> {
    pub(crate) body: Body,
    pub(crate) table: &'a DensityTable,
    pub(crate) sound: SpeedOfSound,
}

impl Air<'_> {
    /// Speed of sound at `altitude_m`, m/s: √(γ R T(h)), or the constant fallback.
    pub(crate) fn speed_of_sound_m_s(&self, altitude_m: f64) -> f64 {
        match self.table.temperature_k(altitude_m) {
            Some(t) => (self.sound.gamma * self.sound.gas_constant_j_kg_k * t).sqrt(),
            None => self.sound.fallback_m_s,
        }
    }

    /// (altitude, atmosphere-relative speed) of an inertial state.
    pub(crate) fn altitude_speed(&self, y: &Vector6<f64>) -> (f64, f64) {
        let r = Vector3::new(y[0], y[1], y[2]);
        let v = Vector3::new(y[3], y[4], y[5]);
        let v_rel = v - self.body.omega_vector().cross(&r);
        (r.norm() - self.body.radius_m, v_rel.norm())
    }

    /// Mach number of an inertial state.
    pub(crate) fn mach(&self, y: &Vector6<f64>) -> f64 {
        let (h, s) = self.altitude_speed(y);
        s / self.speed_of_sound_m_s(h)
    }

    /// Dynamic pressure ½ρV², Pa. A failed density query (non-finite altitude) gives 0; the
    /// equations of motion report that failure as an error at the same state.
    pub(crate) fn dynamic_pressure_pa(&self, y: &Vector6<f64>) -> f64 {
        let (h, s) = self.altitude_speed(y);
        0.5 * self.table.density_kg_m3(h).unwrap_or(0.0) * s * s
    }

    /// The trigger function g = quantity − threshold (the deploy is its falling zero).
    pub(crate) fn trigger_g(&self, trigger: &ParachuteTrigger, y: &Vector6<f64>) -> f64 {
        match *trigger {
            ParachuteTrigger::Mach { mach } => self.mach(y) - mach,
            ParachuteTrigger::PlanetRelativeSpeed { speed_m_s } => {
                self.altitude_speed(y).1 - speed_m_s
            }
            ParachuteTrigger::DynamicPressure {
                dynamic_pressure_pa,
            } => self.dynamic_pressure_pa(y) - dynamic_pressure_pa,
        }
    }
}

/// Raw output samples (t, inertial state, phase) on the grid k·step: each grid time taken
/// once, in order.
struct Samples {
    step: f64,
    next_k: u64,
    raw: Vec<(f64, Vector6<f64>, Phase)>,
}

impl Samples {
    /// Takes the grid times up to `t_end` not yet taken, with their states from `state`.
    fn take_until(&mut self, t_end: f64, phase: Phase, state: impl Fn(f64) -> Vector6<f64>) {
        loop {
            let t = self.next_k as f64 * self.step;
            if t > t_end {
                break;
            }
            self.raw.push((t, state(t), phase));
            self.next_k += 1;
        }
    }
}

/// The integrated phases of the flight, sampled on one output grid, with the entry loads of
/// every integrated step ([`LoadsMeter`]: each phase's steps with the equations that flew
/// them).
struct Flight<'a> {
    opts: Options<6>,
    samples: Samples,
    meter: LoadsMeter<'a>,
}

impl<'a> Flight<'a> {
    /// Integrates one phase from `(t0, y0)` to `t_end` or a terminal event of `events`.
    fn fly(
        &mut self,
        eom: &CartesianEom<'a>,
        (t0, y0): (f64, Vector6<f64>),
        t_end: f64,
        events: &[Event<'_, 6>],
        phase: Phase,
    ) -> Result<Solution<6>, IntegrationError<EomError>> {
        let samples = &mut self.samples;
        let meter = &mut self.meter;
        integrate(eom, t0, y0, t_end, &self.opts, events, |seg| {
            samples.take_until(seg.t_end(), phase, |t| seg.eval(t));
            meter.observe(eom, seg);
        })
    }

    /// The output samples and the loads of the phases flown.
    fn finish(self) -> Result<(Samples, FlightLoads), EdlError> {
        let loads = self.meter.finish().map_err(EdlError::Loads)?;
        Ok((self.samples, loads))
    }
}

/// The end of a phase that must end at its first event (the parachute trigger, the separation
/// height); `missed` makes the error from the time the integration ended instead.
fn first_event_time(sol: &Solution<6>, missed: fn(f64) -> EdlError) -> Result<f64, EdlError> {
    if sol.terminated_by == Some(0) {
        Ok(sol.t)
    } else {
        Err(missed(sol.t))
    }
}

/// A terminal event at a falling zero of `g`.
fn stop_falling<'a, const N: usize>(
    name: &'static str,
    g: &'a (dyn Fn(f64, &SVector<f64, N>) -> f64 + Sync),
) -> Event<'a, N> {
    Event {
        name,
        g,
        direction: Direction::Falling,
        terminal: true,
    }
}

/// What every flight of `config` starts from: the validated inputs' atmosphere, an empty
/// output grid, the surface radius and the hypersonic (aeroshell) equations of motion.
struct Start<'a> {
    air: Air<'a>,
    flight: Flight<'a>,
    surface_r: f64,
    entry_eom: CartesianEom<'a>,
}

impl<'a> Start<'a> {
    /// The start of a flight of `config` in `table`.
    fn new(config: &EdlConfig, table: &'a DensityTable) -> Result<Self, EdlError> {
        config.validate().map_err(EdlError::InvalidConfig)?;
        let body = config.body;
        Ok(Self {
            air: Air {
                body,
                table,
                sound: config.speed_of_sound,
            },
            flight: Flight {
                opts: config.tolerances.options(),
                samples: Samples {
                    step: config.output_step_s,
                    next_k: 0,
                    raw: Vec::with_capacity(512),
                },
                meter: LoadsMeter::new(Heating::mars(config.aeroshell.nose_radius_m)),
            },
            surface_r: body.radius_m + config.sequence.surface_altitude_m,
            entry_eom: CartesianEom {
                body,
                vehicle: Vehicle::ballistic(config.aeroshell.beta_kg_m2()),
                atmosphere: table,
            },
        })
    }

    /// The impact event function: radius − surface radius.
    fn impact(&self) -> impl Fn(f64, &Vector6<f64>) -> f64 + Sync + use<> {
        let surface_r = self.surface_r;
        move |_t: f64, y: &Vector6<f64>| Vector3::new(y[0], y[1], y[2]).norm() - surface_r
    }

    /// Phase 1 (hypersonic, aeroshell β) from the entry state to `max_flight_s` or the first
    /// terminal event of `events`.
    fn fly_entry(
        &mut self,
        config: &EdlConfig,
        events: &[Event<'_, 6>],
    ) -> Result<Solution<6>, IntegrationError<EomError>> {
        let x0 = config.entry.inertial_state(&self.air.body);
        self.flight.fly(
            &self.entry_eom,
            (0.0, x0),
            config.max_flight_s,
            events,
            Phase::Entry,
        )
    }
}

/// The output samples of the raw grid states.
fn to_samples(
    air: &Air<'_>,
    surface_altitude_m: f64,
    raw: Vec<(f64, Vector6<f64>, Phase)>,
) -> Result<Vec<EdlSample>, EdlError> {
    raw.into_iter()
        .map(|(t, y, phase)| make_sample(air, surface_altitude_m, t, &y, phase))
        .collect()
}

/// The no-chute reference trajectory of `config` in `table` (Wallace et al. Fig. 19): the
/// nominal entry with the parachute never deployed, flown ballistically (the aeroshell's β
/// all the way) to impact on the surface. The same integration as [`fly_edl`]'s hypersonic
/// phase with the impact as its only event, so the two trajectories are the same up to
/// parachute deploy. Events: `touchdown_s` is the impact; parachute, heat shield, legs and
/// lander separation never happen (`f64::INFINITY`); `touchdown_speed_m_s` is the
/// planet-relative impact speed.
///
/// # Errors
/// [`EdlError::InvalidConfig`]; [`EdlError::NoImpact`] when `max_flight_s` ends the flight
/// first; integration and atmosphere failures.
pub fn fly_no_chute(config: &EdlConfig, table: &DensityTable) -> Result<EdlTrajectory, EdlError> {
    let mut start = Start::new(config, table)?;
    let impact = start.impact();
    let sol = start.fly_entry(config, &[stop_falling("impact", &impact)])?;
    let t_impact = first_event_time(&sol, |t_s| EdlError::NoImpact { t_s })?;
    let air = start.air;
    let (samples, loads) = start.flight.finish()?;
    let mut raw = samples.raw;
    if raw.last().is_none_or(|s| s.0 < t_impact) {
        raw.push((t_impact, sol.y, Phase::Entry));
    }
    let samples = to_samples(&air, config.sequence.surface_altitude_m, raw)?;
    let (r_f, v_f) = inertial_to_fixed(&air.body, t_impact, &sol.y);
    let pr = PlanetRelative::from_fixed(&air.body, &r_f, &v_f);
    let never = f64::INFINITY;
    Ok(EdlTrajectory {
        config: *config,
        events: EdlEvents {
            entry_s: 0.0,
            parachute_s: never,
            heatshield_s: never,
            legs_s: never,
            lander_separation_s: never,
            touchdown_s: t_impact,
        },
        samples,
        touchdown: LatLon {
            lat_rad: pr.lat_rad,
            lon_rad: pr.lon_rad,
        },
        touchdown_speed_m_s: pr.speed_m_s,
        loads,
    })
}

/// The entry-to-touchdown trajectory of `config` in the atmosphere `table`.
pub fn fly_edl(config: &EdlConfig, table: &DensityTable) -> Result<EdlTrajectory, EdlError> {
    let mut start = Start::new(config, table)?;
    let air = start.air;
    let body = config.body;
    let seq = &config.sequence;
    let separation_r = start.surface_r + seq.separation_height_m;

    let impact = start.impact();
    let separation =
        move |_t: f64, y: &Vector6<f64>| Vector3::new(y[0], y[1], y[2]).norm() - separation_r;
    let trigger = config.parachute.trigger;
    let deploy = move |_t: f64, y: &Vector6<f64>| air.trigger_g(&trigger, y);

    // Phase 1: hypersonic entry to the parachute trigger.
    let events = [
        stop_falling("parachute", &deploy),
        stop_falling("impact", &impact),
    ];
    let sol = start.fly_entry(config, &events)?;
    let mut flight = start.flight;
    let t_chute = first_event_time(&sol, |t_s| EdlError::NoParachuteDeploy { t_s })?;

    // Phase 2: parachute with the heat shield on, to heat-shield jettison.
    let chute_area = config.parachute.drag_area_m2();
    let chute_eom = |mass_kg: f64| CartesianEom {
        body,
        vehicle: Vehicle::ballistic(mass_kg / chute_area),
        atmosphere: table,
    };
    let stop_events = [
        stop_falling("separation", &separation),
        stop_falling("impact", &impact),
    ];
    let t_heatshield = t_chute + seq.heatshield_delay_s;
    let sol = flight.fly(
        &chute_eom(config.aeroshell.entry_mass_kg),
        (t_chute, sol.y),
        t_heatshield,
        &stop_events,
        Phase::Parachute,
    )?;
    if sol.terminated_by.is_some() {
        return Err(EdlError::SequenceOrder(format!(
            "separation height reached at t = {:.3} s, before heat-shield jettison at {t_heatshield:.3} s",
            sol.t
        )));
    }

    // Phase 3: parachute after heat-shield jettison, to the separation height.
    let sol = flight.fly(
        &chute_eom(config.aeroshell.entry_mass_kg - seq.heatshield_mass_kg),
        (t_heatshield, sol.y),
        t_heatshield + config.max_flight_s,
        &stop_events,
        Phase::Parachute,
    )?;
    let t_sep = first_event_time(&sol, |t_s| EdlError::NoSeparation { t_s })?;

    // Phase 4: kinematic powered descent (no aerodynamic load: the loads end at separation).
    let pd = PoweredDescentPath::new(config, t_sep, &sol.y)?;
    let (mut grid, loads) = flight.finish()?;
    grid.take_until(pd.t_touchdown, Phase::PoweredDescent, |t| {
        pd.inertial_state(t)
    });
    let mut raw = grid.raw;
    if raw.last().is_none_or(|s| s.0 < pd.t_touchdown) {
        raw.push((
            pd.t_touchdown,
            pd.inertial_state(pd.t_touchdown),
            Phase::PoweredDescent,
        ));
    }

    let samples = to_samples(&air, seq.surface_altitude_m, raw)?;
    let td = pd.fixed_state(pd.t_touchdown);
    let td_pr = PlanetRelative::from_fixed(&body, &td.0, &td.1);
    Ok(EdlTrajectory {
        config: *config,
        events: EdlEvents {
            entry_s: 0.0,
            parachute_s: t_chute,
            heatshield_s: t_heatshield,
            legs_s: t_heatshield + seq.legs_delay_s,
            lander_separation_s: t_sep,
            touchdown_s: pd.t_touchdown,
        },
        samples,
        touchdown: LatLon {
            lat_rad: td_pr.lat_rad,
            lon_rad: td_pr.lon_rad,
        },
        touchdown_speed_m_s: td.1.norm(),
        loads,
    })
}

/// One output sample from an inertial state.
pub(crate) fn make_sample(
    air: &Air<'_>,
    surface_altitude_m: f64,
    t: f64,
    y: &Vector6<f64>,
    phase: Phase,
) -> Result<EdlSample, EdlError> {
    let (r_f, v_f) = inertial_to_fixed(&air.body, t, y);
    let pr = PlanetRelative::from_fixed(&air.body, &r_f, &v_f);
    let rho = air.table.density_kg_m3(pr.altitude_m)?;
    Ok(EdlSample {
        t_s: t,
        phase,
        r_inertial_m: Vector3::new(y[0], y[1], y[2]),
        v_inertial_m_s: Vector3::new(y[3], y[4], y[5]),
        r_fixed_m: r_f,
        v_fixed_m_s: v_f,
        lat_rad: pr.lat_rad,
        lon_rad: pr.lon_rad,
        altitude_m: pr.altitude_m,
        height_above_surface_m: pr.altitude_m - surface_altitude_m,
        speed_m_s: pr.speed_m_s,
        mach: pr.speed_m_s / air.speed_of_sound_m_s(pr.altitude_m),
        dynamic_pressure_pa: 0.5 * rho * pr.speed_m_s * pr.speed_m_s,
        fpa_rad: pr.fpa_rad,
    })
}

/// The kinematic powered descent (module docs, "Powered descent").
#[derive(Debug, Clone, Copy)]
pub(crate) struct PoweredDescentPath {
    body: Body,
    t_sep: f64,
    t_brake: f64,
    pub(crate) t_touchdown: f64,
    start: LatLon,
    azimuth_rad: f64,
    surface_r: f64,
    z_sep: f64,
    w_sep: f64,
    u_sep: f64,
    v_td: f64,
    z_cv: f64,
}

impl PoweredDescentPath {
    pub(crate) fn new(config: &EdlConfig, t_sep: f64, y: &Vector6<f64>) -> Result<Self, EdlError> {
        let body = config.body;
        let (r_f, v_f) = inertial_to_fixed(&body, t_sep, y);
        let pr = PlanetRelative::from_fixed(&body, &r_f, &v_f);
        let (up, north, east) = local_une(pr.lat_rad, pr.lon_rad);
        let surface_r = body.radius_m + config.sequence.surface_altitude_m;
        let z_sep = r_f.norm() - surface_r;
        let w_sep = -v_f.dot(&up);
        let (vn, ve) = (v_f.dot(&north), v_f.dot(&east));
        let pd = &config.powered_descent;
        let (v_td, z_cv) = (pd.touchdown_speed_m_s, pd.constant_velocity_height_m);
        if w_sep <= 0.0 || z_sep <= z_cv {
            return Err(EdlError::PoweredDescent(format!(
                "separation with descent rate {w_sep:.3} m/s at height {z_sep:.3} m \
                 (constant-velocity height {z_cv} m)"
            )));
        }
        let t_brake = 2.0 * (z_sep - z_cv) / (w_sep + v_td);
        Ok(Self {
            body,
            t_sep,
            t_brake,
            t_touchdown: t_sep + t_brake + z_cv / v_td,
            start: LatLon {
                lat_rad: pr.lat_rad,
                lon_rad: pr.lon_rad,
            },
            azimuth_rad: ve.atan2(vn),
            surface_r,
            z_sep,
            w_sep,
            u_sep: vn.hypot(ve),
            v_td,
            z_cv,
        })
    }

    /// Planet-fixed position and velocity at time `t` (clamped to the segment).
    pub(crate) fn fixed_state(&self, t: f64) -> (Vector3<f64>, Vector3<f64>) {
        let tau = (t - self.t_sep).clamp(0.0, self.t_touchdown - self.t_sep);
        let tb = self.t_brake;
        let (z, w, s, u) = if tau <= tb {
            let dw = self.v_td - self.w_sep;
            (
                self.z_sep - self.w_sep * tau - 0.5 * dw * tau * tau / tb,
                self.w_sep + dw * tau / tb,
                self.u_sep * (tau - 0.5 * tau * tau / tb),
                self.u_sep * (1.0 - tau / tb),
            )
        } else {
            (
                (self.z_cv - self.v_td * (tau - tb)).max(0.0),
                self.v_td,
                0.5 * self.u_sep * tb,
                0.0,
            )
        };
        let p = destination(self.start, self.azimuth_rad, s / self.surface_r);
        let (up, north, east) = local_une(p.lat_rad, p.lon_rad);
        // Heading at the displaced point: the azimuth is carried over (the displacement is a
        // few hundred metres; the error is second order in it).
        let (sa, ca) = self.azimuth_rad.sin_cos();
        let horiz = north * ca + east * sa;
        (up * (self.surface_r + z), horiz * u - up * w)
    }

    /// Inertial state at time `t`.
    pub(crate) fn inertial_state(&self, t: f64) -> Vector6<f64> {
        let (r, v) = self.fixed_state(t);
        fixed_to_inertial(&self.body, t, &r, &v)
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::edl::nominal_atmosphere;

    /// The no-chute reference is the nominal hypersonic flight up to deploy (truth: the same
    /// integration without the deploy event, so the samples agree to rounding), then keeps the
    /// aeroshell's β: faster than the nominal under the chute, and it hits the ground fast
    /// (Wallace et al., Fig. 19: "several hundred meters per second"; ≈ 190 m/s with the
    /// stand-in β of 67 kg/m², the subsonic terminal speed near the surface) before the
    /// nominal touchdown.
    #[test]
    fn no_chute_matches_nominal_before_deploy_and_impacts_fast() {
        let table = nominal_atmosphere().unwrap();
        let cfg = EdlConfig::insight();
        let nom = fly_edl(&cfg, &table).unwrap();
        let ref_ = fly_no_chute(&cfg, &table).unwrap();
        let t_chute = nom.events.parachute_s;
        let mut worst = 0.0_f64;
        for (a, b) in nom.samples.iter().zip(&ref_.samples) {
            if a.t_s >= t_chute {
                break;
            }
            assert_eq!(a.t_s, b.t_s);
            worst = worst.max((a.r_inertial_m - b.r_inertial_m).norm());
        }
        println!("before deploy (t < {t_chute:.1} s): max |dr| expected 0, got {worst:.3e} m");
        assert!(worst < 1e-6);
        let after = |tr: &EdlTrajectory| {
            tr.samples
                .iter()
                .find(|s| s.t_s >= t_chute + 20.0)
                .unwrap()
                .speed_m_s
        };
        println!(
            "deploy + 20 s: nominal {:.1} m/s, no-chute {:.1} m/s",
            after(&nom),
            after(&ref_)
        );
        assert!(after(&ref_) > after(&nom) + 50.0);
        let ev = ref_.events;
        println!(
            "no-chute impact at E+{:.1} s, {:.1} m/s (nominal touchdown E+{:.1} s); expected 100-800 m/s",
            ev.touchdown_s, ref_.touchdown_speed_m_s, nom.events.touchdown_s
        );
        assert!((100.0..800.0).contains(&ref_.touchdown_speed_m_s));
        assert!(ev.touchdown_s < nom.events.touchdown_s);
        assert!(ev.parachute_s.is_infinite() && ev.lander_separation_s.is_infinite());
        let last = ref_.samples.last().unwrap();
        assert_eq!(last.t_s, ev.touchdown_s);
        assert!(last.height_above_surface_m.abs() < 1e-3);
    }
}
