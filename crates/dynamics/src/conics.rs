//! Two-body conics: classical elements ↔ state, and analytic Kepler propagation.
//!
//! Used as the analytic truth for the integrator (Vallado, *Fundamentals of Astrodynamics*,
//! 4th ed., Algorithms 9–10 (RV2COE/COE2RV) and Kepler's equation M = E − e sin E for ellipses,
//! M = e sinh H − H for hyperbolas, solved by Newton iteration to machine precision).

use nalgebra::{Matrix3, Vector3, Vector6};

/// Classical orbital elements (non-circular, non-equatorial general case; angles in radians).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Elements {
    /// Semi-major axis, m (negative for hyperbolas).
    pub a_m: f64,
    /// Eccentricity.
    pub e: f64,
    /// Inclination, rad.
    pub i_rad: f64,
    /// Right ascension of the ascending node Ω, rad.
    pub raan_rad: f64,
    /// Argument of periapsis ω, rad.
    pub argp_rad: f64,
    /// True anomaly ν, rad.
    pub nu_rad: f64,
}

fn perifocal_to_inertial(el: &Elements) -> Matrix3<f64> {
    crate::frames::rot_z(el.raan_rad) * rot_x(el.i_rad) * crate::frames::rot_z(el.argp_rad)
}

fn rot_x(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

/// Inertial state from elements.
pub fn state_from_elements(mu: f64, el: &Elements) -> Vector6<f64> {
    let p = el.a_m * (1.0 - el.e * el.e);
    let (s, c) = el.nu_rad.sin_cos();
    let r = p / (1.0 + el.e * c);
    let rp = Vector3::new(r * c, r * s, 0.0);
    let vp = Vector3::new(-s, el.e + c, 0.0) * (mu / p).sqrt();
    let q = perifocal_to_inertial(el);
    let (ri, vi) = (q * rp, q * vp);
    Vector6::new(ri.x, ri.y, ri.z, vi.x, vi.y, vi.z)
}

/// Elements from an inertial state (general case: e > 0, i > 0).
pub fn elements_from_state(mu: f64, x: &Vector6<f64>) -> Elements {
    let r = Vector3::new(x[0], x[1], x[2]);
    let v = Vector3::new(x[3], x[4], x[5]);
    let h = r.cross(&v);
    let n = Vector3::z().cross(&h);
    let rn = r.norm();
    let ev = ((v.norm_squared() - mu / rn) * r - r.dot(&v) * v) / mu;
    let e = ev.norm();
    let energy = v.norm_squared() / 2.0 - mu / rn;
    let a = -mu / (2.0 * energy);
    let i = (h.z / h.norm()).clamp(-1.0, 1.0).acos();
    let mut raan = n.y.atan2(n.x);
    if raan < 0.0 {
        raan += std::f64::consts::TAU;
    }
    let mut argp = (n.dot(&ev) / (n.norm() * e)).clamp(-1.0, 1.0).acos();
    if ev.z < 0.0 {
        argp = std::f64::consts::TAU - argp;
    }
    let mut nu = (ev.dot(&r) / (e * rn)).clamp(-1.0, 1.0).acos();
    if r.dot(&v) < 0.0 {
        nu = std::f64::consts::TAU - nu;
    }
    Elements {
        a_m: a,
        e,
        i_rad: i,
        raan_rad: raan,
        argp_rad: argp,
        nu_rad: nu,
    }
}

/// Solve Kepler's equation for the eccentric (e < 1) or hyperbolic (e > 1) anomaly.
pub fn solve_kepler(mean_anomaly: f64, e: f64) -> f64 {
    if e < 1.0 {
        let m = mean_anomaly.rem_euclid(std::f64::consts::TAU);
        let mut ea = if e > 0.8 { std::f64::consts::PI } else { m };
        for _ in 0..50 {
            let d = (ea - e * ea.sin() - m) / (1.0 - e * ea.cos());
            ea -= d;
            if d.abs() < 1e-15 {
                break;
            }
        }
        ea + (mean_anomaly - m)
    } else {
        let m = mean_anomaly;
        let mut ha = (m / e).asinh();
        for _ in 0..100 {
            let d = (e * ha.sinh() - ha - m) / (e * ha.cosh() - 1.0);
            ha -= d;
            if d.abs() < 1e-15 * ha.abs().max(1.0) {
                break;
            }
        }
        ha
    }
}

/// Propagate a two-body state analytically by `dt_s` seconds.
pub fn propagate_kepler(mu: f64, x0: &Vector6<f64>, dt_s: f64) -> Vector6<f64> {
    let mut el = elements_from_state(mu, x0);
    let e = el.e;
    if e < 1.0 {
        let n = (mu / el.a_m.powi(3)).sqrt();
        let ea0 = 2.0 * (((1.0 - e) / (1.0 + e)).sqrt() * (el.nu_rad / 2.0).tan()).atan();
        let m0 = ea0 - e * ea0.sin();
        let ea = solve_kepler(m0 + n * dt_s, e);
        el.nu_rad = 2.0 * (((1.0 + e) / (1.0 - e)).sqrt() * (ea / 2.0).tan()).atan();
    } else {
        let n = (mu / (-el.a_m).powi(3)).sqrt();
        let nu = crate::sphere::wrap_pi(el.nu_rad);
        let ha0 = 2.0 * (((e - 1.0) / (e + 1.0)).sqrt() * (nu / 2.0).tan()).atanh();
        let m0 = e * ha0.sinh() - ha0;
        let ha = solve_kepler(m0 + n * dt_s, e);
        el.nu_rad = 2.0 * (((e + 1.0) / (e - 1.0)).sqrt() * (ha / 2.0).tanh()).atan();
    }
    state_from_elements(mu, &el)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn elements_roundtrip() {
        let mu = crate::mars::ALBERT_SCHAUB.mu_m3_s2;
        for el in [
            Elements {
                a_m: 8.0e6,
                e: 0.3,
                i_rad: 0.7,
                raan_rad: 1.1,
                argp_rad: 2.2,
                nu_rad: 0.4,
            },
            Elements {
                a_m: -5.0e6,
                e: 1.8,
                i_rad: 2.0,
                raan_rad: 4.0,
                argp_rad: 0.3,
                nu_rad: 5.9,
            },
        ] {
            let x = state_from_elements(mu, &el);
            let back = elements_from_state(mu, &x);
            let y = state_from_elements(mu, &back);
            let err = (x - y).norm() / x.norm();
            assert!(err < 1e-12, "roundtrip error {err} for {el:?} -> {back:?}");
        }
    }

    #[test]
    fn analytic_kepler_full_period_returns() {
        let mu = crate::mars::ALBERT_SCHAUB.mu_m3_s2;
        let el = Elements {
            a_m: 9.0e6,
            e: 0.4,
            i_rad: 0.5,
            raan_rad: 0.2,
            argp_rad: 1.0,
            nu_rad: 2.0,
        };
        let x0 = state_from_elements(mu, &el);
        let period = std::f64::consts::TAU * (el.a_m.powi(3) / mu).sqrt();
        let x1 = propagate_kepler(mu, &x0, 3.0 * period);
        let err = (x1 - x0).fixed_rows::<3>(0).norm();
        assert!(err < 1e-4, "position after 3 periods differs by {err} m");
    }
}
