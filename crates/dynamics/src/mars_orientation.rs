//! Mars orientation: IAU 2015 pole and prime meridian, ICRF → Mars body-fixed rotation and the
//! pole of the Mars mean equator of date (the N̂ of the B-plane T axis).
//!
//! # Model
//!
//! IAU WGCCRE 2015 (Archinal et al., "Report of the IAU Working Group on Cartographic
//! Coordinates and Rotational Elements: 2015", *Celest. Mech. Dyn. Astr.* 130:22, 2018, Table 2,
//! Mars after Kuchynka et al. 2014), as carried in NAIF's `pck00011.tpc`
//! (`BODY499_POLE_RA`, `BODY499_POLE_DEC`, `BODY499_PM`, `BODY499_NUT_PREC_RA/DEC/PM` with the
//! Mars entries 11–26 of `BODY4_NUT_PREC_ANGLES`), all angles in degrees:
//!
//! * α0 = 317.269202 − 0.10927547 T + Σ_k a_k sin(θ_k),
//! * δ0 = 54.432516 − 0.05827105 T + Σ_k d_k cos(θ_k),
//! * W = 176.049863 + 350.891982443297 d + Σ_k w_k sin(θ_k),
//!
//! with θ_k = A_k + B_k T, T Julian centuries (36525 d) and d days (86400 s) of TDB from J2000
//! (JD 2451545.0 TDB). The coefficients are in [`RA_TERMS`], [`DEC_TERMS`] and [`PM_TERMS`].
//! At J2000 the model gives α0 = 317.680854°, δ0 = 52.886439° (the secular part alone is
//! 0.41° / 1.55° away, so the periodic terms are not optional).
//!
//! The rotation from ICRF to body-fixed is R = R3(W) R1(90° − δ0) R3(90° + α0) with R1, R3 the
//! *frame* (passive) rotations, R3(θ) = [[c, s, 0], [−s, c, 0], [0, 0, 1]] (Archinal et al.
//! 2018 §2; the same as SPICE's IAU_MARS).
//!
//! # Mean equator of date
//!
//! The long-period terms (rate 0.5042615°/century, period ≈ 71 400 yr) are part of Mars's
//! precession; the others (periods of ½–1 Mars year, amplitudes ≤ 0.00024°) are its nutation.
//! [`mean_pole_unit_icrf`] is the pole of the mean equator of date: the secular part plus the
//! long-period terms only. [`pole_unit_icrf`] includes every term (true equator of date); the
//! two differ by < 5e-6 rad.
//!
//! Input epochs are TDB seconds past J2000 (2000-01-01T12:00:00 TDB).

use crate::mars::IAU2015_ROTATION_DEG_PER_DAY;
use nalgebra::{Matrix3, Vector3};

/// One periodic term: (amplitude °, θ at J2000 °, θ rate °/Julian century).
pub type PeriodicTerm = (f64, f64, f64);

/// Right-ascension terms a_k sin θ_k (pck00011 `BODY499_NUT_PREC_RA` entries 11–15).
pub const RA_TERMS: [PeriodicTerm; 5] = [
    (0.000068, 198.991226, 19139.4819985),
    (0.000238, 226.292679, 38280.8511281),
    (0.000052, 249.663391, 57420.7251593),
    (0.000009, 266.183510, 76560.6367950),
    (0.419057, 79.398797, 0.5042615),
];

/// Declination terms d_k cos θ_k (pck00011 `BODY499_NUT_PREC_DEC` entries 16–20).
pub const DEC_TERMS: [PeriodicTerm; 5] = [
    (0.000051, 122.433576, 19139.9407476),
    (0.000141, 43.058401, 38280.8753272),
    (0.000031, 57.663379, 57420.7517205),
    (0.000005, 79.476401, 76560.6495004),
    (1.591274, 166.325722, 0.5042615),
];

/// Prime-meridian terms w_k sin θ_k (pck00011 `BODY499_NUT_PREC_PM` entries 21–26).
pub const PM_TERMS: [PeriodicTerm; 6] = [
    (0.000145, 129.071773, 19140.0328244),
    (0.000157, 36.352167, 38281.0473591),
    (0.000040, 56.668646, 57420.9295360),
    (0.000001, 67.364003, 76560.2552215),
    (0.000001, 104.792680, 95700.4387578),
    (0.584542, 95.391654, 0.5042615),
];

/// Rate of the long-period (precession) terms, °/century: terms with this rate are kept in the
/// mean pole.
const LONG_PERIOD_RATE: f64 = 0.5042615;

/// Seconds per Julian century.
const S_PER_CENTURY: f64 = 36525.0 * 86400.0;

fn sum_terms(terms: &[PeriodicTerm], t_cy: f64, f: fn(f64) -> f64, long_only: bool) -> f64 {
    terms
        .iter()
        .filter(|(_, _, rate)| !long_only || *rate == LONG_PERIOD_RATE)
        .map(|&(amp, a0, rate)| amp * f((a0 + rate * t_cy).to_radians()))
        .sum()
}

fn pole_deg(tdb_s: f64, long_only: bool) -> (f64, f64) {
    let t = tdb_s / S_PER_CENTURY;
    let alpha = 317.269202 - 0.10927547 * t + sum_terms(&RA_TERMS, t, f64::sin, long_only);
    let delta = 54.432516 - 0.05827105 * t + sum_terms(&DEC_TERMS, t, f64::cos, long_only);
    (alpha, delta)
}

fn unit_from_radec(alpha: f64, delta: f64) -> Vector3<f64> {
    let (sa, ca) = alpha.sin_cos();
    let (sd, cd) = delta.sin_cos();
    Vector3::new(cd * ca, cd * sa, sd)
}

/// Secular part only of the IAU 2015 pole (α0, δ0), rad — for comparison; use [`pole_icrf`].
pub fn pole_icrf_secular(tdb_s: f64) -> (f64, f64) {
    let t = tdb_s / S_PER_CENTURY;
    (
        (317.269202 - 0.10927547 * t).to_radians(),
        (54.432516 - 0.05827105 * t).to_radians(),
    )
}

/// IAU 2015 Mars north pole (α0, δ0) in ICRF, rad, with all periodic terms.
pub fn pole_icrf(tdb_s: f64) -> (f64, f64) {
    let (a, d) = pole_deg(tdb_s, false);
    (a.to_radians(), d.to_radians())
}

/// Unit vector of the IAU 2015 Mars pole (true equator of date) in ICRF.
pub fn pole_unit_icrf(tdb_s: f64) -> Vector3<f64> {
    let (a, d) = pole_icrf(tdb_s);
    unit_from_radec(a, d)
}

/// Unit vector (ICRF) of the pole of the Mars mean equator of date: secular plus long-period
/// terms (see the module docs). This is the N̂ for the B-plane T̂ axis.
pub fn mean_pole_unit_icrf(tdb_s: f64) -> Vector3<f64> {
    let (a, d) = pole_deg(tdb_s, true);
    unit_from_radec(a.to_radians(), d.to_radians())
}

/// IAU 2015 prime meridian angle W, rad, reduced to [0, 2π).
pub fn prime_meridian_rad(tdb_s: f64) -> f64 {
    let d = tdb_s / 86400.0;
    let t = tdb_s / S_PER_CENTURY;
    // Reduce the large linear term first to keep precision.
    let w = (176.049863 + (IAU2015_ROTATION_DEG_PER_DAY * d).rem_euclid(360.0))
        + sum_terms(&PM_TERMS, t, f64::sin, false);
    w.rem_euclid(360.0).to_radians()
}

/// Mars rotation rate dW/dt, rad/s (secular part).
pub const ROTATION_RATE_RAD_S: f64 =
    IAU2015_ROTATION_DEG_PER_DAY / 86400.0 * std::f64::consts::PI / 180.0;

/// Frame (passive) rotation about x.
fn r1(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, s, 0.0, -s, c)
}

/// Frame (passive) rotation about z.
fn r3(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0)
}

/// Rotation matrix from ICRF to Mars IAU 2015 body-fixed: x_bf = R x_icrf,
/// R = R3(W) R1(90° − δ0) R3(90° + α0).
pub fn icrf_to_body_fixed(tdb_s: f64) -> Matrix3<f64> {
    let (a, d) = pole_icrf(tdb_s);
    let w = prime_meridian_rad(tdb_s);
    let half_pi = std::f64::consts::FRAC_PI_2;
    r3(w) * r1(half_pi - d) * r3(half_pi + a)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pole_at_j2000() {
        let (a, d) = pole_icrf(0.0);
        let (a, d) = (a.to_degrees(), d.to_degrees());
        let (a_exp, d_exp) = (317.68085, 52.88644);
        let (sa, sd) = pole_icrf_secular(0.0);
        println!(
            "alpha0 expected {a_exp} deg, got {a:.6} deg (diff {:.2e})",
            a - a_exp
        );
        println!(
            "delta0 expected {d_exp} deg, got {d:.6} deg (diff {:.2e})",
            d - d_exp
        );
        println!(
            "secular only: alpha0 {:.6}, delta0 {:.6}; W(0) = {:.6} deg",
            sa.to_degrees(),
            sd.to_degrees(),
            prime_meridian_rad(0.0).to_degrees()
        );
        assert!((a - a_exp).abs() < 1e-4);
        assert!((d - d_exp).abs() < 1e-4);
        // The 2009 model's pole (317.68143, 52.88650) differs by a few 1e-4 deg only.
        assert!((a - 317.68143).abs() < 2e-3 && (d - 52.88650).abs() < 2e-3);
        let mean = mean_pole_unit_icrf(0.0);
        let truep = pole_unit_icrf(0.0);
        let sep = mean.cross(&truep).norm();
        println!("mean vs true pole at J2000: {sep:.2e} rad");
        assert!(sep < 5e-6);
    }

    #[test]
    fn rotation_orthonormal_and_pole_maps_to_z() {
        for tdb_s in [-3.0e8, 0.0, 2.5e8, 9.6e8] {
            let r = icrf_to_body_fixed(tdb_s);
            let err = (r * r.transpose() - Matrix3::identity()).amax();
            let det = r.determinant();
            let z = r * pole_unit_icrf(tdb_s);
            println!("t {tdb_s:e}: |RRᵀ − I| {err:.1e}, det {det:.15}, R·N̂ {z:?}");
            assert!(err < 1e-14 && (det - 1.0).abs() < 1e-14);
            assert!((z - Vector3::z()).amax() < 1e-14);
        }
    }

    #[test]
    fn rotation_sense_is_eastward() {
        let t0 = 2.5e8;
        let dt = 60.0;
        let w0 = prime_meridian_rad(t0);
        let w1 = prime_meridian_rad(t0 + dt);
        let dw = (w1 - w0).rem_euclid(std::f64::consts::TAU);
        println!(
            "dW over {dt} s: {dw:.6e} rad (expected {:.6e})",
            ROTATION_RATE_RAD_S * dt
        );
        assert!((dw / (ROTATION_RATE_RAD_S * dt) - 1.0).abs() < 1e-6);
        // A body-fixed point on the equator, seen in ICRF.
        let p0 = icrf_to_body_fixed(t0).transpose() * Vector3::x();
        let p1 = icrf_to_body_fixed(t0 + dt).transpose() * Vector3::x();
        let east = pole_unit_icrf(t0).cross(&p0);
        let along = (p1 - p0).dot(&east) / (ROTATION_RATE_RAD_S * dt);
        println!("eastward displacement / (ω dt) = {along:.9}");
        assert!((along - 1.0).abs() < 1e-4);
    }
}
