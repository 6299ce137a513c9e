//! Antenna boresight and clock reference along the EDL trajectory (module docs, "Attitude").

use marsnet_dynamics::frames::{local_une, rot_z};
use marsnet_dynamics::mars_orientation::icrf_to_body_fixed;
use nalgebra::{Matrix3, Vector3};

use super::{EdlError, EdlTrajectory};

/// Which antenna is active.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Antenna {
    /// Backshell wrap-around patch antenna (entry and parachute).
    BackshellWpa,
    /// Lander deck helix (after lander separation).
    LanderHelix,
}

/// Boresight and clock reference at one time: unit vectors in the planet-fixed and inertial
/// frames (the inertial frame of [`marsnet_dynamics::frames`], aligned with planet-fixed at entry;
/// see [`inertial_to_icrf`] for ICRF).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Attitude {
    /// Time since entry, s.
    pub t_s: f64,
    /// Active antenna.
    pub antenna: Antenna,
    /// Boresight, planet-fixed.
    pub boresight_fixed: Vector3<f64>,
    /// Clock reference (⟂ boresight), planet-fixed.
    pub clock_ref_fixed: Vector3<f64>,
    /// Boresight, inertial.
    pub boresight_inertial: Vector3<f64>,
    /// Clock reference, inertial.
    pub clock_ref_inertial: Vector3<f64>,
    /// Wrist tilt θ(t) applied from −v_rel, rad (0 outside the parachute phase).
    pub wrist_tilt_rad: f64,
}

/// Rotation from the EDL inertial frame to ICRF, for an entry epoch `entry_tdb_s` (TDB seconds
/// past J2000): x_icrf = M x_inertial with M = R_IAU(t_entry)ᵀ. Exact at entry if the body rotates
/// at the IAU rate; the pole's motion over the ~6 min of EDL is neglected.
pub fn inertial_to_icrf(entry_tdb_s: f64) -> Matrix3<f64> {
    icrf_to_body_fixed(entry_tdb_s).transpose()
}

/// Clock reference ⟂ `b`: local north projected on the plane ⟂ `b` (east if `b` is along north),
/// rotated about `b` by `roll_rad`.
fn clock_reference(
    b: &Vector3<f64>,
    north: &Vector3<f64>,
    east: &Vector3<f64>,
    roll: f64,
) -> Vector3<f64> {
    let project = |a: &Vector3<f64>| (a - b * a.dot(b)).try_normalize(1e-9);
    let c = project(north)
        .or_else(|| project(east))
        .unwrap_or_else(|| b.cross(&Vector3::z()));
    let (s, co) = roll.sin_cos();
    c * co + b.cross(&c) * s
}

impl EdlTrajectory {
    /// Boresight and clock reference at `t_s` seconds since entry. The planet-fixed position and
    /// planet-relative velocity are interpolated linearly between output samples; the attitude
    /// is then exact for that interpolated state.
    pub fn boresight_at(&self, t_s: f64) -> Result<Attitude, EdlError> {
        let s = &self.samples;
        let (first, last) = match (s.first(), s.last()) {
            (Some(a), Some(b)) => (a.t_s, b.t_s),
            _ => {
                return Err(EdlError::TimeOutOfRange {
                    t_s,
                    start_s: 0.0,
                    end_s: 0.0,
                });
            }
        };
        if !(t_s >= first && t_s <= last) {
            return Err(EdlError::TimeOutOfRange {
                t_s,
                start_s: first,
                end_s: last,
            });
        }
        // t_s is within the samples, so the clamp of the fraction is a no-op.
        let (a, b, f) = self.bracket(t_s);
        let r = a.r_fixed_m + (b.r_fixed_m - a.r_fixed_m) * f;
        let v = a.v_fixed_m_s + (b.v_fixed_m_s - a.v_fixed_m_s) * f;
        Ok(self.attitude_from_fixed(t_s, &r, &v))
    }

    /// Attitude for a planet-fixed position `r` and planet-relative velocity `v` at `t_s`.
    pub fn attitude_from_fixed(&self, t_s: f64, r: &Vector3<f64>, v: &Vector3<f64>) -> Attitude {
        let cfg = &self.config.attitude;
        let ev = &self.events;
        let lat = (r.z / r.norm()).clamp(-1.0, 1.0).asin();
        let lon = r.y.atan2(r.x);
        let (up, north, east) = local_une(lat, lon);
        let (antenna, b, c, tilt) = if t_s >= ev.lander_separation_s {
            (Antenna::LanderHelix, up, north, 0.0)
        } else {
            let b0 = -v.try_normalize(0.0).unwrap_or(up);
            let c0 = clock_reference(&b0, &north, &east, cfg.roll_deg.to_radians());
            if t_s >= ev.parachute_s {
                let phase = std::f64::consts::TAU * (t_s - ev.parachute_s) / cfg.wrist_period_s
                    + cfg.wrist_phase_deg.to_radians();
                let th = cfg.wrist_amplitude_deg.to_radians() * phase.sin();
                let (st, ct) = th.sin_cos();
                (
                    Antenna::BackshellWpa,
                    b0 * ct + c0 * st,
                    c0 * ct - b0 * st,
                    th,
                )
            } else {
                (Antenna::BackshellWpa, b0, c0, 0.0)
            }
        };
        let rot = rot_z(self.config.body.rotation_rate_rad_s() * t_s);
        Attitude {
            t_s,
            antenna,
            boresight_fixed: b,
            clock_ref_fixed: c,
            boresight_inertial: rot * b,
            clock_ref_inertial: rot * c,
            wrist_tilt_rad: tilt,
        }
    }
}
