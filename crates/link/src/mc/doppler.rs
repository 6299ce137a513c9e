//! The Doppler predicts of `link mc` (Wallace et al., radio telescopes, Figs. 17–19; issue 17):
//! per case and Earth station, the one-way Doppler shift of the lander's carrier on the common
//! time grid, its difference from the nominal and from the no-chute reference, the jumps of
//! those differences across the case's parachute deploy and the net shift entry → touchdown.
//!
//! # Model
//!
//! The one-way light-time Doppler of [`crate::doppler`] (positive = approaching), per case:
//!
//! * **Emitter**: the case's dispersed EDL, entering at the case's epoch t_E + Δt_E (the EDL
//!   relative to the surface is unchanged, as in [`super::case`], so the lander's inertial
//!   frame is the Mars body-fixed frame at t_E + Δt_E and Mars's heliocentric state is taken
//!   at t_E + Δt_E + t): [`LanderEmitter::new`]`(edl, t_E + Δt_E)`, exactly as `link design`.
//!   The grid t is the case's own time since its entry (as the link traces).
//! * **Receivers**: each Earth station tabulated once in [`McDoppler::new`] on a 10 s TDB grid
//!   covering every reception time a case can have ([`ReceiverTable`]: Hermite-interpolated
//!   exact states, error ≤ 1e-8 Hz; exact states outside the table).
//! * **Light time**: the fixed-point iteration of [`crate::doppler::one_way`] to 1e-11 s,
//!   started from the nominal's light time at that grid time plus the case's offset at the
//!   previous one, so one or two steps converge. The result is the same path as the design's
//!   full computation up to the table's interpolation (checked in `tests/doppler_mc.rs`).
//! * **References** (one per run, from the design's nominal run on the same grid): the nominal
//!   Δf_nom(t) and the no-chute reference Δf_ref(t) ([`crate::edl::fly_no_chute`]), both by the
//!   design's full path ([`crate::doppler::design_doppler`]). Off the grid (at the case's own
//!   deploy ± w) they are evaluated here by the tabulated path.
//!
//! # Products per case and station
//!
//! * `vs_nominal_hz`: Δf_case(t) − Δf_nom(t) on the grid, stored as `f32` (|difference| ≲ 2 kHz:
//!   ≤ 1.2e-4 Hz rounding); the trace is Δf_nom + it and the difference from the no-chute
//!   reference is it + (Δf_nom − Δf_ref).
//! * `chute_jump_vs_no_chute_hz`: D(t_c + w) − D(t_c − w), D = Δf_case − Δf_ref, t_c the case's
//!   deploy, w = `doppler.jump_window_s` (the design's `chute_jump_vs_no_chute_hz` for the
//!   nominal case, where D(t_c − w) = 0).
//! * `chute_jump_vs_nominal_hz`: the same with D = Δf_case − Δf_nom (Fig. 18: either sign, or
//!   none when the case deploys with the nominal).
//! * `net_shift_entry_to_td_hz`: Δf_case(t_TD) − Δf_case(0) at the case's touchdown.
//!
//! Cost: one emitter state per grid time (shared by the stations) and two or three Hermite
//! receiver states per station and time; no allocation per sample.

use marsnet_dynamics::ephemeris::Ephemeris;
use serde::{Deserialize, Serialize};

use crate::design::LinkDesign;
use crate::doppler::{DopplerError, HelioState, LanderEmitter, ReceiverTable, one_way_tabulated};
use crate::edl::EdlTrajectory;
use crate::relay::AssetKind;

/// One station's Doppler values of one case (module docs), Hz.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StationCaseDoppler {
    /// Δf_case − Δf_nom on the timeline grid, Hz (`f32`, as case_doppler.f32 stores it).
    pub vs_nominal_hz: Vec<f32>,
    /// Δf_case at the case's entry.
    pub at_entry_hz: f64,
    /// Δf_case(touchdown) − Δf_case(entry).
    pub net_shift_entry_to_td_hz: f64,
    /// Jump of Δf_case − Δf_ref across the case's deploy (± w).
    pub chute_jump_vs_no_chute_hz: f64,
    /// Jump of Δf_case − Δf_nom across the case's deploy (± w).
    pub chute_jump_vs_nominal_hz: f64,
}

/// One Earth station's share of the set-up: its tabulated states and the references.
#[derive(Debug, Clone)]
pub struct StationReference {
    /// Station name.
    pub name: String,
    /// Index of the station among the design's assets.
    pub asset: usize,
    /// Tabulated heliocentric states.
    table: ReceiverTable,
    /// Nominal Δf on the grid (the design's full path), Hz.
    pub nominal_hz: Vec<f64>,
    /// No-chute reference Δf on the grid, Hz.
    pub no_chute_hz: Vec<f64>,
    /// Nominal light time on the grid, s.
    light_time_s: Vec<f64>,
}

/// What every case's Doppler shares (module docs): carrier, window, grid, station tables and
/// the nominal and no-chute references.
#[derive(Debug, Clone)]
pub struct McDoppler {
    /// Carrier, Hz.
    pub carrier_hz: f64,
    /// Jump half-window w, s.
    pub jump_window_s: f64,
    /// Timeline grid (emission time since entry), s.
    pub times_s: Vec<f64>,
    /// The Earth stations in the design's asset order.
    pub stations: Vec<StationReference>,
}

impl McDoppler {
    /// The set-up from the nominal `design` (its Doppler predicts give the references) on
    /// `eph`; the station tables cover the grid's reception times widened by `pad_s` on each
    /// side (the cases' entry-time offsets and event shifts).
    ///
    /// # Errors
    /// [`DopplerError`] from tabulating a station.
    pub fn new(design: &LinkDesign, eph: &dyn Ephemeris, pad_s: f64) -> Result<Self, DopplerError> {
        let p = &design.doppler;
        let entry = design.entry_tdb_s;
        let (t_first, t_last) = (
            p.times_s.first().copied().unwrap_or(0.0),
            p.times_s.last().copied().unwrap_or(0.0),
        );
        let stations = p
            .assets
            .iter()
            .enumerate()
            .filter(|(_, a)| a.kind == AssetKind::Station)
            .map(|(k, a)| {
                let (lo, hi) = a
                    .light_time_s
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| {
                        (lo.min(x), hi.max(x))
                    });
                let (lo, hi) = if lo <= hi { (lo, hi) } else { (0.0, 0.0) };
                let geometry = &design.assets[k].asset.geometry;
                let t0 = entry + t_first + lo - pad_s;
                let t1 = entry + t_last + hi + pad_s;
                Ok(StationReference {
                    name: a.name.clone(),
                    asset: k,
                    table: ReceiverTable::new(geometry, eph, t0, t1)?,
                    nominal_hz: a.nominal_hz.clone(),
                    no_chute_hz: a.no_chute_hz.clone(),
                    light_time_s: a.light_time_s.clone(),
                })
            })
            .collect::<Result<Vec<_>, DopplerError>>()?;
        Ok(Self {
            carrier_hz: p.carrier_hz,
            jump_window_s: p.jump_window_s,
            times_s: p.times_s.clone(),
            stations,
        })
    }

    /// The nominal light time at the grid time nearest below `t_s` (a starting guess).
    fn guess(&self, s: &StationReference, t_s: f64) -> f64 {
        let i = self
            .times_s
            .partition_point(|&x| x <= t_s)
            .saturating_sub(1)
            .min(s.light_time_s.len().saturating_sub(1));
        s.light_time_s.get(i).copied().unwrap_or(0.0)
    }

    /// Δf (Hz) at the `station`-th Earth station of the emitter `e` at `t_s` since its entry,
    /// by the tabulated path (what the case's event values use).
    ///
    /// # Errors
    /// [`DopplerError`]; [`DopplerError::NoStation`] for an index past the stations.
    pub fn shift_hz(
        &self,
        eph: &dyn Ephemeris,
        e: &LanderEmitter<'_>,
        station: usize,
        t_s: f64,
    ) -> Result<f64, DopplerError> {
        let s = self
            .stations
            .get(station)
            .ok_or(DopplerError::NoStation { index: station })?;
        self.shift_at(eph, e, s, t_s)
    }

    /// Δf (Hz) of `e` at `t_s` since its entry at station `s`.
    fn shift_at(
        &self,
        eph: &dyn Ephemeris,
        e: &LanderEmitter<'_>,
        s: &StationReference,
        t_s: f64,
    ) -> Result<f64, DopplerError> {
        let tx = e.state_helio(eph, t_s)?;
        let t_emit = e.entry_tdb_s() + t_s;
        let path = one_way_tabulated(&tx, &s.table, eph, (t_s, t_emit), self.guess(s, t_s))?;
        Ok(path.shift_hz(self.carrier_hz))
    }

    /// The Doppler products of one case (module docs): `edl` the case's trajectory entering at
    /// `case_entry_tdb_s` (t_E + Δt_E); `nominal` and `no_chute` the references entering at
    /// the nominal epoch `entry_tdb_s`.
    ///
    /// # Errors
    /// [`DopplerError`].
    pub fn case(
        &self,
        eph: &dyn Ephemeris,
        refs: References<'_>,
        edl: &EdlTrajectory,
        case_entry_tdb_s: f64,
    ) -> Result<Vec<StationCaseDoppler>, DopplerError> {
        let case = LanderEmitter::new(edl, case_entry_tdb_s);
        let nominal = LanderEmitter::new(refs.nominal, refs.entry_tdb_s);
        let no_chute = LanderEmitter::new(refs.no_chute, refs.entry_tdb_s);
        let tx: Vec<HelioState> = self
            .times_s
            .iter()
            .map(|&t| case.state_helio(eph, t))
            .collect::<Result<_, _>>()?;
        let ev = edl.events;
        let (tc, w) = (ev.parachute_s, self.jump_window_s);
        let f = self.carrier_hz;
        self.stations
            .iter()
            .map(|s| {
                let mut vs_nominal_hz = Vec::with_capacity(self.times_s.len());
                let mut offset = 0.0;
                for (k, (&t, x)) in self.times_s.iter().zip(&tx).enumerate() {
                    let t_emit = case_entry_tdb_s + t;
                    let guess = s.light_time_s[k] + offset;
                    let path = one_way_tabulated(x, &s.table, eph, (t, t_emit), guess)?;
                    offset = path.light_time_s - s.light_time_s[k];
                    vs_nominal_hz.push((path.shift_hz(f) - s.nominal_hz[k]) as f32);
                }
                let at = |e: &LanderEmitter<'_>, t: f64| self.shift_at(eph, e, s, t);
                let (before, after) = (at(&case, tc - w)?, at(&case, tc + w)?);
                let jump_against = |r: &LanderEmitter<'_>| -> Result<f64, DopplerError> {
                    Ok((after - at(r, tc + w)?) - (before - at(r, tc - w)?))
                };
                let at_entry_hz = at(&case, 0.0)?;
                Ok(StationCaseDoppler {
                    vs_nominal_hz,
                    at_entry_hz,
                    net_shift_entry_to_td_hz: at(&case, ev.touchdown_s)? - at_entry_hz,
                    chute_jump_vs_no_chute_hz: jump_against(&no_chute)?,
                    chute_jump_vs_nominal_hz: jump_against(&nominal)?,
                })
            })
            .collect()
    }
}

/// The reference trajectories of a run and their entry epoch.
#[derive(Clone, Copy)]
pub struct References<'a> {
    /// The nominal EDL.
    pub nominal: &'a EdlTrajectory,
    /// The no-chute reference.
    pub no_chute: &'a EdlTrajectory,
    /// Nominal entry epoch, TDB s past J2000.
    pub entry_tdb_s: f64,
}

impl<'a> References<'a> {
    /// The references of a design.
    pub fn of(design: &'a LinkDesign) -> Self {
        Self {
            nominal: &design.track.edl,
            no_chute: &design.doppler.no_chute,
            entry_tdb_s: design.entry_tdb_s,
        }
    }
}
