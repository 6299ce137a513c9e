//! The lander's position and antenna attitude over the whole relay timeline: before entry, EDL,
//! and on the surface.
//!
//! # Model
//!
//! * **Before entry** (t < 0): the entry interface state propagated backwards on the Mars
//!   two-body conic (`conics::propagate_kepler`, μ of the EDL body; drag above the 125 km
//!   interface and J2 over ≤ 7 min are neglected, ≲ 1 km). The entry vehicle is in its entry
//!   attitude from cruise-stage separation on (the paper: turn 30 s after separation at
//!   E−7 min): WPA boresight along −v_rel, the same law as [`crate::edl::attitude`] with the
//!   velocity relative to the rotating atmosphere.
//! * **EDL** (0 ≤ t ≤ touchdown): [`crate::EdlTrajectory::boresight_at`] (samples interpolated
//!   linearly; WPA with the wrist motion under the chute; lander helix to local vertical after
//!   separation).
//! * **Surface** (t > touchdown): at the touchdown point, helix along the local vertical.
//!
//! Positions are in the planet-fixed frame of the EDL model, which is the IAU 2015 Mars
//! body-fixed frame (entry longitude east of the IAU prime meridian, rotation at the IAU rate;
//! the pole's motion over minutes is neglected).

use marsnet_dynamics::conics::propagate_kepler;
use marsnet_dynamics::frames::inertial_to_fixed;
use nalgebra::{Vector3, Vector6};

use crate::edl::{Antenna, EdlError, EdlTrajectory};

/// Where the lander is and how its active antenna points at one time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LanderState {
    /// Time since entry, s.
    pub t_s: f64,
    /// Position, Mars body-fixed, m.
    pub r_fixed_m: Vector3<f64>,
    /// Active antenna.
    pub antenna: Antenna,
    /// Boresight, body-fixed unit vector.
    pub boresight: Vector3<f64>,
    /// Clock reference, body-fixed unit vector ⟂ boresight.
    pub clock_ref: Vector3<f64>,
}

/// The lander over the timeline (module docs).
#[derive(Debug, Clone)]
pub struct LanderTrack {
    /// The EDL trajectory.
    pub edl: EdlTrajectory,
    entry_inertial: Vector6<f64>,
}

impl LanderTrack {
    /// The track of an EDL trajectory.
    pub fn new(edl: EdlTrajectory) -> Self {
        let x = edl.config.entry.inertial_state(&edl.config.body);
        Self {
            edl,
            entry_inertial: x,
        }
    }

    /// Touchdown, s since entry.
    pub fn touchdown_s(&self) -> f64 {
        self.edl.events.touchdown_s
    }

    /// The lander at `t_s` (any time: before entry, EDL, surface).
    ///
    /// # Errors
    /// Only for a non-finite `t_s`.
    pub fn state_at(&self, t_s: f64) -> Result<LanderState, EdlError> {
        if !t_s.is_finite() {
            return Err(EdlError::TimeOutOfRange {
                t_s,
                start_s: f64::NEG_INFINITY,
                end_s: f64::INFINITY,
            });
        }
        let body = &self.edl.config.body;
        let td = self.touchdown_s();
        let att = if t_s < 0.0 {
            let x = propagate_kepler(body.mu_m3_s2, &self.entry_inertial, t_s);
            let (r, v) = inertial_to_fixed(body, t_s, &x);
            let a = self.edl.attitude_from_fixed(t_s, &r, &v);
            return Ok(LanderState {
                t_s,
                r_fixed_m: r,
                antenna: a.antenna,
                boresight: a.boresight_fixed,
                clock_ref: a.clock_ref_fixed,
            });
        } else {
            self.edl.boresight_at(t_s.min(td))?
        };
        let r = self.position_fixed_edl(t_s.min(td));
        Ok(LanderState {
            t_s,
            r_fixed_m: r,
            antenna: att.antenna,
            boresight: att.boresight_fixed,
            clock_ref: att.clock_ref_fixed,
        })
    }

    /// Position on the EDL samples (linear), body-fixed, m; `t_s` within [0, touchdown].
    fn position_fixed_edl(&self, t_s: f64) -> Vector3<f64> {
        let (a, b, f) = self.edl.bracket(t_s);
        a.r_fixed_m + (b.r_fixed_m - a.r_fixed_m) * f
    }

    /// The states on a time grid.
    ///
    /// # Errors
    /// As [`Self::state_at`].
    pub fn states(&self, times_s: &[f64]) -> Result<Vec<LanderState>, EdlError> {
        times_s.iter().map(|&t| self.state_at(t)).collect()
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::edl::{EdlConfig, fly_edl, nominal_atmosphere};

    fn track() -> LanderTrack {
        let table = nominal_atmosphere().unwrap();
        LanderTrack::new(fly_edl(&EdlConfig::insight(), &table).unwrap())
    }

    /// Continuity at entry: the backward conic and the EDL samples meet (truth: the same
    /// state, so the position jump over ±1 ms is the speed × 2 ms ≈ 11 m).
    #[test]
    fn continuous_at_entry_and_touchdown() {
        let tr = track();
        let a = tr.state_at(-1e-3).unwrap();
        let b = tr.state_at(1e-3).unwrap();
        let jump = (a.r_fixed_m - b.r_fixed_m).norm();
        println!("entry: |dr| over 2 ms = {jump:.3} m (expected ≈ 11 m)");
        assert!(jump < 15.0);
        assert!((a.boresight - b.boresight).norm() < 1e-3);
        let td = tr.touchdown_s();
        let c = tr.state_at(td).unwrap();
        let d = tr.state_at(td + 100.0).unwrap();
        assert_eq!(c.r_fixed_m, d.r_fixed_m);
        assert_eq!(d.antenna, Antenna::LanderHelix);
        // Helix up: boresight along the radius.
        let up = d.r_fixed_m.normalize();
        assert!((d.boresight - up).norm() < 1e-12);
    }

    /// Before entry the altitude rises backwards in time at about the entry descent rate
    /// (truth: v sin γ ≈ 5.5 km/s × sin 12° ≈ 1.14 km/s near the interface).
    #[test]
    fn pre_entry_climbs_backwards() {
        let tr = track();
        let r0 = tr.state_at(0.0).unwrap().r_fixed_m.norm();
        let r1 = tr.state_at(-10.0).unwrap().r_fixed_m.norm();
        let rate = (r1 - r0) / 10.0;
        println!("pre-entry radial rate {rate:.1} m/s (expected ≈ 1140)");
        assert!((1000.0..1300.0).contains(&rate));
        let far = tr.state_at(-420.0).unwrap();
        assert_eq!(far.antenna, Antenna::BackshellWpa);
    }
}
