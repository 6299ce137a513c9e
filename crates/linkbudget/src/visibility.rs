//! Geometric visibility: occultation of a line of sight by the Mars spheroid, cone/clock angles
//! in an antenna frame, elevation above the local horizontal, the geodetic vertical of an oblate
//! spheroid, and the windows during which a sampled quantity stays above a threshold (passes
//! above an elevation mask).
//!
//! # Model
//!
//! All positions are Mars-centred, in metres, in a frame whose z axis is the spin axis (the IAU
//! body-fixed frame of [`marsnet_dynamics::mars_orientation::icrf_to_body_fixed`], or any
//! inertial frame with z along the pole — occultation by a spheroid of revolution only needs z
//! along the symmetry axis).
//!
//! **Occultation** ([`occulted_by_ellipsoid`]). The spheroid x²/a² + y²/a² + z²/c² = 1
//! (a equatorial, c polar radius; IAU 2015 Mars: a = 3396.19 km, c = 3376.20 km, Archinal et
//! al. 2018 Table 5) becomes the sphere |q| = a under the affine map q = (x, y, z·a/c). Straight
//! segments map to straight segments, so the segment p₁p₂ meets the spheroid iff the mapped
//! segment q(t) = q₁ + t(q₂ − q₁), t ∈ [0, 1], meets the sphere: with d = q₂ − q₁ the closest
//! point is at t* = clamp(−q₁·d/|d|², 0, 1) and the segment is occulted iff
//! |q(t*)| < a − ε with ε = [`SURFACE_TOLERANCE_M`] = 1 m. The tolerance is what keeps a lander
//! *on* the surface from being occulted by its own surface point: from a surface point the
//! segment is declared occulted only where it dips more than 1 m (in the mapped coordinates,
//! i.e. within a factor a/c ≈ 1.006 of metres) below the surface. A chord that leaves the
//! surface point at elevation −e penetrates to a depth ≈ a e²/2 for long chords, so a target
//! less than √(2ε/a) ≈ 0.044° below the horizon still counts as visible — far inside any real
//! elevation mask. Endpoints deeper than ε below the reference surface are always occulted; for
//! a site below the reference spheroid (InSight's Elysium Planitia site is ≈ 2.6 km below the
//! MOLA areoid), test against the spheroid through the site, [`spheroid_through_point`].
//!
//! **Cone and clock** ([`cone_clock_deg`]). With b̂ the unit boresight, cone = atan2(|b̂ × d|,
//! b̂·d) ∈ [0°, 180°]. Project d and the clock reference r on the plane ⟂ b̂:
//! x̂ = (r − (r·b̂)b̂)/|…|, ŷ = b̂ × x̂ (so x̂, ŷ, b̂ is right-handed); clock =
//! atan2(d·ŷ, d·x̂) ∈ [0°, 360°), i.e. measured from the clock reference, right-handed about
//! b̂ (counter-clockwise as seen from a point on the boresight in front of the antenna, looking
//! back at it).
//!
//! **Elevation** ([`elevation_deg`]). With ℓ = target − site and û the unit local vertical,
//! el = atan2(ℓ·û, |ℓ − (ℓ·û)û|) (atan2 instead of asin for accuracy near ±90°).
//!
//! **Geodetic vertical** ([`geodetic_up_oblate`]). The outward normal of the spheroid at the
//! foot of the normal through the point: in the meridian plane (ρ = √(x² + y²), z) the surface
//! point is (a cos β, c sin β) (β the parametric latitude) and the normal condition
//! (P − S)·tangent = 0 reads f(β) = −aρ sin β + cz cos β + (a² − c²) sin β cos β = 0, solved by
//! Newton from β₀ = atan2(a z, c ρ) (the exact root for a point on the surface). The normal is
//! along (cos β / a, sin β / c) in (ρ, z), i.e. geodetic latitude φ = atan2(a sin β, c cos β)
//! and û = (cos φ cos λ, cos φ sin λ, sin φ). For a point on the surface this is the gradient
//! direction (x/a², y/a², z/c²). (Standard geodesy: e.g. Vallado, *Fundamentals of
//! Astrodynamics*, 4th ed., §3.2; the parametric formulation avoids the pole singularity of the
//! usual height iteration.)
//!
//! **Windows** ([`windows_above`]). A function of time f(t) is sampled at a fixed step; each
//! sign change of f − threshold between samples is refined with Brent's method
//! ([`marsnet_dynamics::roots::brent`]) to [`CROSSING_TOL_S`]. Intervals shorter than the step
//! that start and end between two samples are missed: choose the step well below the shortest
//! window of interest.
//!
//! SI units (m, s); angles in degrees where the name says `_deg`.

use marsnet_dynamics::mars;
use marsnet_dynamics::roots::{RootError, brent};
use nalgebra::Vector3;

/// Depth (m, in the mapped sphere coordinates) by which a segment must pass below the
/// reference surface to count as occulted (see the module docs).
pub const SURFACE_TOLERANCE_M: f64 = 1.0;

/// IAU 2015 Mars equatorial radius, m ([`marsnet_dynamics::mars`]; Archinal et al. 2018, Table 5).
pub const MARS_EQUATORIAL_RADIUS_M: f64 = mars::IAU2015_EQUATORIAL_RADIUS_M;

/// IAU 2015 Mars polar radius (mean of north 3373.19 km and south 3379.21 km), m
/// ([`marsnet_dynamics::mars`]; Archinal et al. 2018, Table 5).
pub const MARS_POLAR_RADIUS_M: f64 = mars::IAU2015_POLAR_RADIUS_M;

/// Time tolerance of the window-edge refinement in [`windows_above`], s.
pub const CROSSING_TOL_S: f64 = 1e-9;

/// Errors of the visibility computations.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum VisibilityError {
    /// A direction vector is zero or not finite.
    #[error("degenerate geometry: {reason}")]
    Degenerate {
        /// What is degenerate.
        reason: &'static str,
    },
    /// The sampling interval or step is not usable.
    #[error("bad sampling: t0 = {t0_s} s, t1 = {t1_s} s, step = {step_s} s")]
    BadSampling {
        /// Start, s.
        t0_s: f64,
        /// End, s.
        t1_s: f64,
        /// Step, s.
        step_s: f64,
    },
    /// The sampled function returned a non-finite value.
    #[error("the sampled function is not finite at t = {t_s} s")]
    NonFinite {
        /// Where.
        t_s: f64,
    },
    /// The edge refinement failed (should not happen for a bracketed continuous function).
    #[error("window edge refinement failed near t = {t_s} s")]
    Refinement {
        /// Start of the bracketing step, s.
        t_s: f64,
    },
}

/// Does the segment p1–p2 (Mars-centred, m, z along the pole) pass through the oblate spheroid
/// x²/a² + y²/a² + z²/c² < 1 by more than [`SURFACE_TOLERANCE_M`]? See the module docs for the
/// tolerance (a lander on the surface is not occulted by its own surface point).
///
/// `a_eq_m` and `c_pol_m` must be positive; for non-finite input every comparison is false and
/// the answer is `false` (not occulted).
pub fn occulted_by_ellipsoid(
    p1: &Vector3<f64>,
    p2: &Vector3<f64>,
    a_eq_m: f64,
    c_pol_m: f64,
) -> bool {
    let k = a_eq_m / c_pol_m;
    let q1 = Vector3::new(p1.x, p1.y, p1.z * k);
    let q2 = Vector3::new(p2.x, p2.y, p2.z * k);
    let d = q2 - q1;
    let dd = d.norm_squared();
    let t = if dd > 0.0 {
        (-q1.dot(&d) / dd).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let closest = q1 + d * t;
    closest.norm() < a_eq_m - SURFACE_TOLERANCE_M
}

/// The spheroid (a', c') = s·(a, c) similar to (a, c) that passes through `p` (Mars-centred,
/// m): s = √(x²/a² + y²/a² + z²/c²). Use it to test a site below (or above) the reference
/// spheroid against a surface through the site itself.
pub fn spheroid_through_point(p: &Vector3<f64>, a_eq_m: f64, c_pol_m: f64) -> (f64, f64) {
    let s = ((p.x * p.x + p.y * p.y) / (a_eq_m * a_eq_m) + p.z * p.z / (c_pol_m * c_pol_m)).sqrt();
    (s * a_eq_m, s * c_pol_m)
}

/// Cone and clock angles (degrees) of `dir` in the antenna frame of `boresight` with clock
/// reference `clock_ref` (see the module docs): cone ∈ [0, 180], clock ∈ [0, 360), measured
/// from the projection of `clock_ref`, right-handed about the boresight.
///
/// Degenerate input does not panic: a zero boresight or direction gives NaN for both angles,
/// a clock reference along the boresight gives a NaN clock, and a direction along the
/// boresight (cone 0° or 180°) gives clock 0. Use [`try_cone_clock_deg`] to get an error
/// instead.
pub fn cone_clock_deg(
    boresight: &Vector3<f64>,
    clock_ref: &Vector3<f64>,
    dir: &Vector3<f64>,
) -> (f64, f64) {
    if dir.norm() == 0.0 || boresight.norm() == 0.0 {
        return (f64::NAN, f64::NAN);
    }
    let b = boresight.normalize();
    let cone = b.cross(dir).norm().atan2(b.dot(dir)).to_degrees();
    let x_hat = (clock_ref - b * clock_ref.dot(&b)).normalize();
    let y_hat = b.cross(&x_hat);
    let dp = dir - b * dir.dot(&b);
    let clock = if dp.norm() <= 1e-15 * dir.norm() {
        0.0
    } else {
        dp.dot(&y_hat)
            .atan2(dp.dot(&x_hat))
            .to_degrees()
            .rem_euclid(360.0)
    };
    // rem_euclid can round a tiny negative angle up to exactly 360.
    (cone, if clock >= 360.0 { 0.0 } else { clock })
}

/// [`cone_clock_deg`] with the degenerate cases as errors: zero/non-finite vectors and a clock
/// reference (anti)parallel to the boresight (|x̂ residual| ≤ 1e-12 |r|).
///
/// # Errors
/// [`VisibilityError::Degenerate`].
pub fn try_cone_clock_deg(
    boresight: &Vector3<f64>,
    clock_ref: &Vector3<f64>,
    dir: &Vector3<f64>,
) -> Result<(f64, f64), VisibilityError> {
    let finite = |v: &Vector3<f64>| v.iter().all(|c| c.is_finite());
    if !(finite(boresight) && finite(clock_ref) && finite(dir)) {
        return Err(VisibilityError::Degenerate {
            reason: "non-finite vector",
        });
    }
    if boresight.norm() == 0.0 || dir.norm() == 0.0 {
        return Err(VisibilityError::Degenerate {
            reason: "zero boresight or direction",
        });
    }
    let b = boresight.normalize();
    if (clock_ref - b * clock_ref.dot(&b)).norm() <= 1e-12 * clock_ref.norm() {
        return Err(VisibilityError::Degenerate {
            reason: "clock reference along the boresight (or zero)",
        });
    }
    Ok(cone_clock_deg(boresight, clock_ref, dir))
}

/// Elevation (degrees, [−90, 90]) of `target_m` above the plane through `site_m` normal to the
/// local vertical `up` (need not be unit; e.g. [`geodetic_up_oblate`]). Target at the site or
/// zero `up`: NaN.
pub fn elevation_deg(site_m: &Vector3<f64>, up: &Vector3<f64>, target_m: &Vector3<f64>) -> f64 {
    let u = up.normalize();
    let los = target_m - site_m;
    if los.norm() == 0.0 {
        return f64::NAN;
    }
    let vert = los.dot(&u);
    let horiz = (los - u * vert).norm();
    vert.atan2(horiz).to_degrees()
}

/// Unit outward normal of the spheroid (a = `a_eq_m`, c = `c_pol_m`) at the foot of the normal
/// through `site_fixed` (Mars-centred body-fixed, m): the geodetic vertical (see the module
/// docs). At the centre (undefined) it returns +z; on the polar axis ±z.
pub fn geodetic_up_oblate(site_fixed: &Vector3<f64>, a_eq_m: f64, c_pol_m: f64) -> Vector3<f64> {
    let rho = site_fixed.x.hypot(site_fixed.y);
    let z = site_fixed.z.abs();
    let zsign = if site_fixed.z < 0.0 { -1.0 } else { 1.0 };
    if rho == 0.0 {
        return Vector3::new(0.0, 0.0, zsign);
    }
    let (a, c) = (a_eq_m, c_pol_m);
    let mut beta = (a * z).atan2(c * rho);
    for _ in 0..30 {
        let (s, co) = beta.sin_cos();
        let f = -a * rho * s + c * z * co + (a * a - c * c) * s * co;
        let df = -a * rho * co - c * z * s + (a * a - c * c) * (co * co - s * s);
        if df == 0.0 || !df.is_finite() {
            break;
        }
        let step = f / df;
        beta = (beta - step).clamp(0.0, std::f64::consts::FRAC_PI_2);
        if step.abs() < 1e-15 {
            break;
        }
    }
    let (s, co) = beta.sin_cos();
    let phi = (a * s).atan2(c * co);
    let (sp, cp) = phi.sin_cos();
    Vector3::new(cp * site_fixed.x / rho, cp * site_fixed.y / rho, zsign * sp)
}

/// A time interval during which a sampled function stays above a threshold.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Window {
    /// Start, s (the rising crossing, or the start of the search if already above).
    pub start_s: f64,
    /// End, s (the setting crossing, or the end of the search if still above).
    pub end_s: f64,
    /// The window was already open at the start of the search (start is not a crossing).
    pub open_at_start: bool,
    /// The window was still open at the end of the search (end is not a crossing).
    pub open_at_end: bool,
}

impl Window {
    /// Duration, s.
    pub fn duration_s(&self) -> f64 {
        self.end_s - self.start_s
    }
}

/// The windows in [t0_s, t1_s] where `f(t) > threshold`, from samples every `step_s` (the last
/// sample is at t1_s) with each crossing refined by Brent's method to [`CROSSING_TOL_S`]
/// (module docs). E.g. f = elevation of an orbiter, threshold = the elevation mask.
///
/// # Errors
/// [`VisibilityError::BadSampling`] unless t0 < t1 and step > 0 are finite;
/// [`VisibilityError::NonFinite`] when f is not finite at a sample;
/// [`VisibilityError::Refinement`] if Brent fails.
pub fn windows_above<F>(
    mut f: F,
    threshold: f64,
    t0_s: f64,
    t1_s: f64,
    step_s: f64,
) -> Result<Vec<Window>, VisibilityError>
where
    F: FnMut(f64) -> f64,
{
    if !(t0_s.is_finite() && t1_s.is_finite() && step_s.is_finite() && t0_s < t1_s && step_s > 0.0)
    {
        return Err(VisibilityError::BadSampling { t0_s, t1_s, step_s });
    }
    let mut g = |t: f64| -> Result<f64, VisibilityError> {
        let v = f(t) - threshold;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(VisibilityError::NonFinite { t_s: t })
        }
    };
    let n_steps = ((t1_s - t0_s) / step_s).ceil() as usize;
    let mut windows = Vec::new();
    let mut t_prev = t0_s;
    let mut g_prev = g(t0_s)?;
    let mut open: Option<(f64, bool)> = (g_prev > 0.0).then_some((t0_s, true));
    for k in 1..=n_steps {
        let t = if k == n_steps {
            t1_s
        } else {
            t0_s + k as f64 * step_s
        };
        let g_t = g(t)?;
        let was_above = g_prev > 0.0;
        let is_above = g_t > 0.0;
        if was_above != is_above {
            let tc = brent(&mut g, t_prev, t, Some((g_prev, g_t)), CROSSING_TOL_S, 200).map_err(
                |e| match e {
                    RootError::Function { source, .. } => source,
                    _ => VisibilityError::Refinement { t_s: t_prev },
                },
            )?;
            if is_above {
                open = Some((tc, false));
            } else if let Some((start, open_at_start)) = open.take() {
                windows.push(Window {
                    start_s: start,
                    end_s: tc,
                    open_at_start,
                    open_at_end: false,
                });
            }
        }
        t_prev = t;
        g_prev = g_t;
    }
    if let Some((start, open_at_start)) = open {
        windows.push(Window {
            start_s: start,
            end_s: t1_s,
            open_at_start,
            open_at_end: true,
        });
    }
    Ok(windows)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::assets::orbiter::{MarsEquatorFrame, MeanElements, Orbiter, OrbiterGravity};

    const R: f64 = MARS_EQUATORIAL_RADIUS_M;
    const MU: f64 = mars::GM_MARS_SYSTEM_M3_S2;

    /// Sphere R: a segment at perpendicular distance R + 0.5 m from the centre (tangent within
    /// the tolerance) is visible; at R − 2 m it is occulted; a ray through the centre is
    /// occulted; a segment 100 km clear is visible; a segment that stops short of the planet
    /// is visible.
    #[test]
    fn sphere_cases() {
        let far = 2.0e7;
        let graze = |h: f64| {
            (
                Vector3::new(-far, R + h, 0.0),
                Vector3::new(far, R + h, 0.0),
            )
        };
        let (p1, p2) = graze(0.5);
        assert!(!occulted_by_ellipsoid(&p1, &p2, R, R), "tangent + 0.5 m");
        let (p1, p2) = graze(-2.0);
        assert!(occulted_by_ellipsoid(&p1, &p2, R, R), "2 m below tangent");
        let (p1, p2) = graze(100e3);
        assert!(!occulted_by_ellipsoid(&p1, &p2, R, R), "100 km clear");
        let through = (Vector3::new(-far, 0.0, 0.0), Vector3::new(far, 0.0, 0.0));
        assert!(occulted_by_ellipsoid(&through.0, &through.1, R, R));
        // Pointing at the planet but ending 10 km above the surface: not occulted.
        let short = (
            Vector3::new(-far, 0.0, 0.0),
            Vector3::new(-R - 10e3, 0.0, 0.0),
        );
        assert!(!occulted_by_ellipsoid(&short.0, &short.1, R, R));
        // Degenerate (point) segment outside / inside.
        let p = Vector3::new(R + 1.0, 0.0, 0.0);
        assert!(!occulted_by_ellipsoid(&p, &p, R, R));
        let p = Vector3::new(R - 10.0, 0.0, 0.0);
        assert!(occulted_by_ellipsoid(&p, &p, R, R));
    }

    /// A lander on the surface sees up to the horizon and not below it: from (R, 0, 0) a target
    /// at 1000 km range at elevation +1° or 0° is visible (the closest point of the segment to
    /// the centre is the site itself, at R), at −1° occulted (the −1° ray's chord is
    /// 2R sin 1° ≈ 118.5 km long and the target at 1000 km is beyond it, so the closest point is
    /// the chord middle, R(1 − cos 1°) ≈ 517 m deep, > the 1 m tolerance).
    #[test]
    fn lander_on_surface() {
        let site = Vector3::new(R, 0.0, 0.0);
        for (el_deg, occ) in [(1.0_f64, false), (0.0, false), (-1.0, true)] {
            let el = el_deg.to_radians();
            let target = site + 1.0e6 * Vector3::new(el.sin(), el.cos(), 0.0);
            assert_eq!(occulted_by_ellipsoid(&site, &target, R, R), occ, "{el_deg}");
            assert_eq!(
                occulted_by_ellipsoid(&target, &site, R, R),
                occ,
                "{el_deg} rev"
            );
        }
        // Oblate surface point at 45° geodetic latitude, target straight up the normal.
        let (a, c) = (MARS_EQUATORIAL_RADIUS_M, MARS_POLAR_RADIUS_M);
        let beta = 0.7_f64;
        let s = Vector3::new(a * beta.cos(), 0.0, c * beta.sin());
        let up = geodetic_up_oblate(&s, a, c);
        assert!(!occulted_by_ellipsoid(&s, &(s + 4.0e5 * up), a, c));
        // A site 2.6 km below the reference spheroid is occulted by it, not by its own.
        let deep = s * (1.0 - 2600.0 / s.norm());
        let t = deep + 4.0e5 * up;
        assert!(occulted_by_ellipsoid(&deep, &t, a, c));
        let (a2, c2) = spheroid_through_point(&deep, a, c);
        println!("spheroid through the deep site: a' {a2:.3} m, c' {c2:.3} m");
        assert!(!occulted_by_ellipsoid(&deep, &t, a2, c2));
    }

    /// Oblateness (a = 3396.19 km, c = 3376.20 km, h = 3386 km between them): a line over the
    /// pole (x = 0, z = h, along y) meets the meridian section y²/a² + z²/c² = 1 only if h < c,
    /// so it clears the spheroid — but it would pierce a sphere of radius a. A line in the
    /// equatorial plane at distance h meets the equatorial section (radius a) — occulted — but
    /// would clear a sphere of radius c. Tilted case: the line z = −x + d in the meridian plane
    /// is tangent to the ellipse for d = √(a² + c²); d + 10 m clears, d − 10 m is occulted.
    #[test]
    fn oblateness_matters() {
        let (a, c) = (MARS_EQUATORIAL_RADIUS_M, MARS_POLAR_RADIUS_M);
        let h = 3_386_000.0;
        let far = 2.0e7;
        // Over the pole (x = 0, z = h): clear of the spheroid, hits the equatorial sphere.
        let p1 = Vector3::new(0.0, -far, h);
        let p2 = Vector3::new(0.0, far, h);
        assert!(!occulted_by_ellipsoid(&p1, &p2, a, c), "polar: spheroid");
        assert!(occulted_by_ellipsoid(&p1, &p2, a, a), "polar: sphere a");
        // In the equatorial plane at y = h: occulted by the spheroid, clear of sphere c.
        let p1 = Vector3::new(-far, h, 0.0);
        let p2 = Vector3::new(far, h, 0.0);
        assert!(
            occulted_by_ellipsoid(&p1, &p2, a, c),
            "equatorial: spheroid"
        );
        assert!(
            !occulted_by_ellipsoid(&p1, &p2, c, c),
            "equatorial: sphere c"
        );
        // Tilted 45° through the meridian plane: the tangent line z = −x + d to the ellipse
        // x²/a² + z²/c² = 1 has d = √(a² + c²); d ± 10 m decides.
        let d = (a * a + c * c).sqrt();
        let dir = Vector3::new(1.0, 0.0, -1.0).normalize();
        for (off, occ) in [(10.0, false), (-10.0, true)] {
            let p0 = Vector3::new(0.0, 0.0, d + off);
            assert_eq!(
                occulted_by_ellipsoid(&(p0 - far * dir), &(p0 + far * dir), a, c),
                occ,
                "tangent offset {off}"
            );
        }
    }

    #[test]
    fn cone_clock_canonical() {
        let z = Vector3::z();
        let x = Vector3::x();
        let cases = [
            (Vector3::new(0.0, 0.0, 1.0), 0.0, 0.0),
            (Vector3::new(1.0, 0.0, 0.0), 90.0, 0.0),
            (Vector3::new(0.0, 1.0, 0.0), 90.0, 90.0),
            (Vector3::new(-1.0, 0.0, 0.0), 90.0, 180.0),
            (Vector3::new(0.0, -1.0, 0.0), 90.0, 270.0),
            (Vector3::new(1.0, 1.0, 2.0_f64.sqrt()), 45.0, 45.0),
            (Vector3::new(0.0, 0.0, -3.0), 180.0, 0.0),
            (Vector3::new(1.0, -1e-14, 0.0), 90.0, 0.0),
        ];
        for (d, cone_exp, clock_exp) in cases {
            let (cone, clock) = cone_clock_deg(&z, &x, &d);
            println!(
                "dir {d:?}: cone {cone:.12} (exp {cone_exp}), clock {clock:.12} (exp {clock_exp})"
            );
            assert!((cone - cone_exp).abs() < 1e-12);
            let dc = (clock - clock_exp + 180.0).rem_euclid(360.0) - 180.0;
            assert!(dc.abs() < 1e-9 && (0.0..360.0).contains(&clock));
        }
        // The clock reference need not be ⟂ boresight; the boresight need not be unit.
        let (cone, clock) = cone_clock_deg(
            &Vector3::new(0.0, 0.0, 5.0),
            &Vector3::new(2.0, 0.0, 7.0),
            &Vector3::new(0.0, 3.0, 3.0),
        );
        assert!((cone - 45.0).abs() < 1e-12 && (clock - 90.0).abs() < 1e-12);
        // A boresight along x with clock reference y: z is at clock 90° (x̂ ŷ ẑ right-handed).
        let (cone, clock) = cone_clock_deg(&x, &Vector3::y(), &z);
        assert!((cone - 90.0).abs() < 1e-12 && (clock - 90.0).abs() < 1e-12);
        assert!(try_cone_clock_deg(&z, &Vector3::new(0.0, 0.0, 2.0), &x).is_err());
        assert!(try_cone_clock_deg(&Vector3::zeros(), &x, &x).is_err());
        assert!(cone_clock_deg(&z, &z, &x).1.is_nan());
    }

    #[test]
    fn elevation_cases() {
        let site = Vector3::new(R, 0.0, 0.0);
        let up = Vector3::x();
        let cases = [
            (site + Vector3::new(500e3, 0.0, 0.0), 90.0),
            (site + Vector3::new(0.0, 500e3, 0.0), 0.0),
            (site + Vector3::new(-1000.0, 0.0, 1000.0), -45.0),
            (site + Vector3::new(1.0, 3.0_f64.sqrt(), 0.0), 30.0),
            (-site, -90.0),
        ];
        for (t, exp) in cases {
            let el = elevation_deg(&site, &up, &t);
            println!("target {t:?}: elevation {el:.12} deg (exp {exp})");
            assert!((el - exp).abs() < 1e-9);
        }
        assert!(elevation_deg(&site, &up, &site).is_nan());
        // The up vector need not be unit.
        assert!((elevation_deg(&site, &(3.0 * up), &(site * 2.0)) - 90.0).abs() < 1e-12);
    }

    #[test]
    fn geodetic_up_cases() {
        let (a, c) = (MARS_EQUATORIAL_RADIUS_M, MARS_POLAR_RADIUS_M);
        // Surface points: normal ∝ (x/a², y/a², z/c²).
        for (beta, lon) in [
            (0.0_f64, 0.3_f64),
            (0.4, -2.0),
            (-1.2, 1.0),
            (1.5, 0.0),
            (-0.7, 3.0),
        ] {
            let s = Vector3::new(
                a * beta.cos() * lon.cos(),
                a * beta.cos() * lon.sin(),
                c * beta.sin(),
            );
            let grad = Vector3::new(s.x / (a * a), s.y / (a * a), s.z / (c * c)).normalize();
            let up = geodetic_up_oblate(&s, a, c);
            let err = (up - grad).norm();
            // Lift along the normal by 300 km and by −3 km: the same vertical.
            let up_hi = geodetic_up_oblate(&(s + 3.0e5 * grad), a, c);
            let up_lo = geodetic_up_oblate(&(s - 3.0e3 * grad), a, c);
            println!(
                "beta {beta}: |up − grad| {err:.1e}, lifted {:.1e}, lowered {:.1e}",
                (up_hi - grad).norm(),
                (up_lo - grad).norm()
            );
            assert!(err < 1e-14);
            assert!((up_hi - grad).norm() < 1e-13 && (up_lo - grad).norm() < 1e-13);
        }
        assert_eq!(
            geodetic_up_oblate(&Vector3::new(0.0, 0.0, -4e6), a, c),
            -Vector3::z()
        );
        // Sphere: the radial direction.
        let p = Vector3::new(1.0e6, -2.0e6, 3.0e6);
        assert!((geodetic_up_oblate(&p, R, R) - p.normalize()).norm() < 1e-15);
    }

    fn circular_equatorial(alt_m: f64) -> Orbiter {
        Orbiter::new(
            MeanElements {
                a_m: R + alt_m,
                e: 0.0,
                i_rad: 0.0,
                raan_rad: 0.0,
                argp_rad: 0.0,
                mean_anomaly_rad: 0.0,
                epoch_tdb_s: 0.0,
            },
            OrbiterGravity {
                mu_m3_s2: MU,
                j2: 0.0,
                j2_radius_m: R,
            },
            MarsEquatorFrame::j2000(),
        )
        .expect("valid orbiter")
    }

    /// Acceptance test: a circular-orbit overhead pass gives the analytic visibility duration
    /// within 1 s. Spherical planet R = 3396.19 km, μ = 42828.37e9 m³/s², site on the equator,
    /// circular equatorial orbit at 300 km (in the orbiter's own Mars-equator frame, used here
    /// as the inertial frame of the test planet), mask 10°:
    /// λ = acos(R cos e_min / r) − e_min, duration = 2λ/(n − ω) with ω = 0 (no rotation) or
    /// ω = Mars's IAU rate (prograde orbit: relative rate n − ω). Numerically: sample the
    /// elevation every 0.1 s, refine the crossings with Brent.
    #[test]
    fn circular_overhead_pass_duration_matches_analytic() {
        let orb = circular_equatorial(300e3);
        let r = R + 300e3;
        let n = (MU / r.powi(3)).sqrt();
        let e_min = 10.0_f64.to_radians();
        let lambda = (R * e_min.cos() / r).acos() - e_min;
        for omega in [0.0, marsnet_dynamics::mars_orientation::ROTATION_RATE_RAD_S] {
            let rel = n - omega;
            let expected = 2.0 * lambda / rel;
            // The site is on the +x axis at t = 0, the orbiter at M = 0 (also +x): start the
            // search half a relative period earlier so the pass is in the middle.
            let half = std::f64::consts::PI / rel;
            let elevation = |t: f64| {
                let site = R * Vector3::new((omega * t).cos(), (omega * t).sin(), 0.0);
                let x = orb.state_frame(t);
                let sat = Vector3::new(x[0], x[1], x[2]);
                elevation_deg(&site, &site, &sat)
            };
            let w = windows_above(elevation, 10.0, -half, half, 0.1).expect("windows");
            assert_eq!(w.len(), 1, "{w:?}");
            let got = w[0].duration_s();
            let mid = 0.5 * (w[0].start_s + w[0].end_s);
            println!(
                "omega {omega:.6e} rad/s: analytic {expected:.9} s, numerical {got:.9} s, \
                 diff {:.2e} s, pass centre {mid:.2e} s, λ {:.6} deg",
                got - expected,
                lambda.to_degrees()
            );
            assert!((got - expected).abs() < 1.0);
            assert!((got - expected).abs() < 1e-6, "should be ≪ 1 s");
            assert!(mid.abs() < 1e-6);
            assert!(!w[0].open_at_start && !w[0].open_at_end);
        }
    }

    #[test]
    fn windows_edges_and_errors() {
        // f = sin t over [0, 4π] above 0.5: windows [π/6, 5π/6] and [2π + π/6, 2π + 5π/6].
        let w =
            windows_above(f64::sin, 0.5, 0.0, 4.0 * std::f64::consts::PI, 0.05).expect("windows");
        assert_eq!(w.len(), 2);
        let pi = std::f64::consts::PI;
        assert!(
            (w[0].start_s - pi / 6.0).abs() < 1e-8 && (w[0].end_s - 5.0 * pi / 6.0).abs() < 1e-8
        );
        assert!((w[1].start_s - 13.0 * pi / 6.0).abs() < 1e-8);
        // Open at both ends.
        let w = windows_above(f64::cos, -2.0, 0.0, 1.0, 0.3).expect("windows");
        assert_eq!(w.len(), 1);
        assert!(w[0].open_at_start && w[0].open_at_end && w[0].end_s == 1.0);
        assert!(windows_above(f64::cos, 0.0, 1.0, 0.0, 0.1).is_err());
        assert!(windows_above(f64::cos, 0.0, 0.0, 1.0, 0.0).is_err());
        assert!(matches!(
            windows_above(|_| f64::NAN, 0.0, 0.0, 1.0, 0.1),
            Err(VisibilityError::NonFinite { .. })
        ));
    }
}
