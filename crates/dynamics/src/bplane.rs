//! B-plane targeting parameters (Kizner) of a planet-centred hyperbola, entry flight-path angle
//! and impact radius.
//!
//! # Model
//!
//! W. Kizner, "A method of describing miss distances for lunar and interplanetary
//! trajectories", JPL External Publication 674 (1959) / *Planetary and Space Science* 7 (1961):
//! the approach is described by the osculating two-body hyperbola's incoming asymptote and the
//! "B vector" from the planet's centre to where that asymptote pierces the plane normal to it.
//! With r, v the planet-centred state, h = r × v, the eccentricity vector
//! e = ((v² − μ/r) r − (r·v) v)/μ (e = |e| > 1), and P̂ = e/e, Q̂ = ĥ × P̂:
//!
//! * v∞ = √(v² − 2μ/r), a = −μ/v∞² (energy must be positive: else [`BPlaneError::NotHyperbolic`]);
//! * Ŝ = P̂/e + √(1 − 1/e²) Q̂, the incoming asymptote (the velocity direction as t → −∞;
//!   true anomaly −ν∞ with cos ν∞ = −1/e);
//! * T̂ = Ŝ × N̂/|Ŝ × N̂| (N̂ a reference pole, here the Mars pole of date from
//!   [`crate::mars_orientation::mean_pole_unit_icrf`]), R̂ = Ŝ × T̂;
//! * B = b (Ŝ × ĥ) with b = h/v∞ = |a|√(e² − 1) (since h = v∞ B × Ŝ on the asymptote);
//!   B·T, B·R its components; θ = atan2(B·R, B·T), measured from T̂ toward R̂.
//!
//! **LTOF.** The time target used here is the time of flight from the current state to
//! periapsis (closest approach) on the osculating hyperbola,
//! t_p − t = −(e sinh H − H)/n, n = √(μ/|a|³) = v∞³/μ, sinh H = (r·v)/(e √(μ|a|)).
//! It is positive before periapsis; for two-body motion t + LTOF (the periapsis epoch) is
//! conserved, which is what makes it a target alongside B·R and B·T (its variations are the
//! linearized time dispersion σLTOF in target space). The "straight-line" definition
//! −(r·Ŝ)/v∞ (time to the B-plane moving along the asymptote at v∞) is not used: it is not a
//! two-body constant (it drifts logarithmically).
//!
//! **Entry flight-path angle.** Angular momentum and energy at the entry radius r_E give
//! B = r_E v_E cos γ_E / v∞ with v_E² = v∞² + 2μ/r_E; γ_E < 0 on the way in
//! ([`entry_fpa_rad`]; inverse [`b_from_entry_fpa_m`]).
//!
//! **Impact radius.** The largest |B| that still reaches radius r (grazing, periapsis = r):
//! B_imp = r √(1 + 2μ/(r v∞²)) ([`impact_radius_m`]).
//!
//! SI units: m, m/s, s, rad, m³/s².

use nalgebra::{Vector3, Vector6};

/// Errors of the B-plane computations.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum BPlaneError {
    /// The state is not hyperbolic (specific energy ≤ 0).
    #[error("state is not hyperbolic: specific energy {energy_j_kg} J/kg")]
    NotHyperbolic {
        /// Specific orbital energy, J/kg (m²/s²).
        energy_j_kg: f64,
    },
    /// Zero position, rectilinear motion (h = 0), non-finite input or μ ≤ 0.
    #[error("degenerate state: {reason}")]
    Degenerate {
        /// What is degenerate.
        reason: &'static str,
    },
    /// The reference pole is parallel to the incoming asymptote, so T̂ is undefined.
    #[error("reference pole is parallel to the incoming asymptote")]
    PoleAlongAsymptote,
    /// The hyperbola does not reach the requested radius (|B| above the impact radius).
    #[error("|B| = {b_m} m exceeds the largest value reaching the radius, {b_max_m} m")]
    MissesRadius {
        /// The given |B|, m.
        b_m: f64,
        /// The largest |B| that reaches the radius, m.
        b_max_m: f64,
    },
}

/// B-plane description of a hyperbolic approach.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BPlane {
    /// Hyperbolic excess speed v∞, m/s.
    pub vinf_m_s: f64,
    /// Incoming asymptote unit vector Ŝ.
    pub s_hat: Vector3<f64>,
    /// T̂ = Ŝ × N̂/|Ŝ × N̂|.
    pub t_hat: Vector3<f64>,
    /// R̂ = Ŝ × T̂.
    pub r_hat: Vector3<f64>,
    /// B vector, m.
    pub b_vec_m: Vector3<f64>,
    /// B·R, m.
    pub b_dot_r_m: f64,
    /// B·T, m.
    pub b_dot_t_m: f64,
    /// |B|, m.
    pub b_mag_m: f64,
    /// Angle of B from T̂ toward R̂, rad, (−π, π].
    pub theta_rad: f64,
    /// Linearized time of flight: time from the state to periapsis on the osculating
    /// hyperbola, s (positive before periapsis; see the module docs).
    pub ltof_s: f64,
    /// Eccentricity.
    pub e: f64,
    /// Semi-major axis, m (negative).
    pub a_m: f64,
    /// Periapsis radius, m.
    pub periapsis_radius_m: f64,
}

/// B-plane parameters of a planet-centred state `x` (m, m/s; same inertial frame as `pole`)
/// with gravitational parameter `mu` (m³/s²) and reference pole `pole` (need not be unit).
pub fn bplane(mu: f64, x: &Vector6<f64>, pole: &Vector3<f64>) -> Result<BPlane, BPlaneError> {
    if !mu.is_finite()
        || mu <= 0.0
        || x.iter().any(|c| !c.is_finite())
        || pole.iter().any(|c| !c.is_finite())
    {
        return Err(BPlaneError::Degenerate {
            reason: "non-finite input or mu <= 0",
        });
    }
    let r = Vector3::new(x[0], x[1], x[2]);
    let v = Vector3::new(x[3], x[4], x[5]);
    let rn = r.norm();
    if rn == 0.0 {
        return Err(BPlaneError::Degenerate {
            reason: "zero position",
        });
    }
    let v2 = v.norm_squared();
    let energy = v2 / 2.0 - mu / rn;
    if energy <= 0.0 {
        return Err(BPlaneError::NotHyperbolic {
            energy_j_kg: energy,
        });
    }
    let h = r.cross(&v);
    let hn = h.norm();
    if hn <= 1e-12 * rn * v2.sqrt() {
        return Err(BPlaneError::Degenerate {
            reason: "rectilinear motion (zero angular momentum)",
        });
    }
    let h_hat = h / hn;
    let vinf = (2.0 * energy).sqrt();
    let a = -mu / (vinf * vinf);
    let ev = ((v2 - mu / rn) * r - r.dot(&v) * v) / mu;
    let e = ev.norm();
    let p_hat = ev / e;
    let q_hat = h_hat.cross(&p_hat);
    let s_hat = p_hat / e + (1.0 - 1.0 / (e * e)).sqrt() * q_hat;

    let (t_hat, r_hat) = axes(&s_hat, pole)?;
    let b_mag = hn / vinf;
    let b_vec = b_mag * s_hat.cross(&h_hat);
    let b_dot_t = b_vec.dot(&t_hat);
    let b_dot_r = b_vec.dot(&r_hat);

    let sinh_h = r.dot(&v) / (e * (mu * (-a)).sqrt());
    let hyp_anom = sinh_h.asinh();
    let n = vinf.powi(3) / mu;
    let ltof = -(e * sinh_h - hyp_anom) / n;

    Ok(BPlane {
        vinf_m_s: vinf,
        s_hat,
        t_hat,
        r_hat,
        b_vec_m: b_vec,
        b_dot_r_m: b_dot_r,
        b_dot_t_m: b_dot_t,
        b_mag_m: b_mag,
        theta_rad: b_dot_r.atan2(b_dot_t),
        ltof_s: ltof,
        e,
        a_m: a,
        periapsis_radius_m: -a * (e - 1.0),
    })
}

/// The B-plane axes of an incoming asymptote `s_hat` (unit) against the reference pole `pole`
/// (need not be unit): T̂ = Ŝ × N̂/|Ŝ × N̂|, R̂ = Ŝ × T̂, returned as (T̂, R̂).
///
/// # Errors
/// [`BPlaneError::PoleAlongAsymptote`] when |Ŝ × N̂| ≤ 1e-12 |N̂|.
pub fn axes(
    s_hat: &Vector3<f64>,
    pole: &Vector3<f64>,
) -> Result<(Vector3<f64>, Vector3<f64>), BPlaneError> {
    let sxn = s_hat.cross(pole);
    let sxn_norm = sxn.norm();
    if sxn_norm <= 1e-12 * pole.norm() {
        return Err(BPlaneError::PoleAlongAsymptote);
    }
    let t_hat = sxn / sxn_norm;
    Ok((t_hat, s_hat.cross(&t_hat)))
}

/// The hyperbola of an incoming asymptote Ŝ, a B vector and v∞ (the inverse of [`bplane`]):
/// |a| = μ/v∞², e = √(1 + (B/|a|)²), ĥ = B̂ × Ŝ, P̂ = Ŝ/e − √(1 − 1/e²) ĥ × Ŝ, Q̂ = ĥ × P̂.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AsymptoteHyperbola {
    /// |a| = μ/v∞², m.
    pub a_abs_m: f64,
    /// Eccentricity (> 1).
    pub e: f64,
    /// Orbit normal ĥ.
    pub h_hat: Vector3<f64>,
    /// Periapsis direction P̂ (unit to rounding).
    pub p_hat: Vector3<f64>,
    /// Q̂ = ĥ × P̂.
    pub q_hat: Vector3<f64>,
}

impl AsymptoteHyperbola {
    /// The hyperbola of `s_hat` (unit), `b_vec_m` (|B| > 0, ⟂ Ŝ) and `vinf_m_s` about a body
    /// of gravitational parameter `mu`. The caller checks the inputs' domain.
    pub fn new(mu: f64, s_hat: &Vector3<f64>, b_vec_m: &Vector3<f64>, vinf_m_s: f64) -> Self {
        let b = b_vec_m.norm();
        let h_hat = (b_vec_m / b).cross(s_hat).normalize();
        let a = mu / (vinf_m_s * vinf_m_s);
        let e = (1.0 + (b / a).powi(2)).sqrt();
        let p_hat = s_hat / e - (1.0 - 1.0 / (e * e)).sqrt() * h_hat.cross(s_hat);
        Self {
            a_abs_m: a,
            e,
            h_hat,
            p_hat,
            q_hat: h_hat.cross(&p_hat),
        }
    }
}

/// Entry flight-path angle γ_E (rad, ≤ 0, inbound) at radius `r_entry_m` of a hyperbola with
/// |B| = `b_m` and excess speed `vinf_m_s`: cos γ_E = B v∞/(r_E v_E), v_E² = v∞² + 2μ/r_E.
pub fn entry_fpa_rad(b_m: f64, vinf_m_s: f64, r_entry_m: f64, mu: f64) -> Result<f64, BPlaneError> {
    if !(b_m >= 0.0 && vinf_m_s > 0.0 && r_entry_m > 0.0 && mu > 0.0) {
        return Err(BPlaneError::Degenerate {
            reason: "need b >= 0, vinf > 0, r_entry > 0, mu > 0",
        });
    }
    let v_e = (vinf_m_s * vinf_m_s + 2.0 * mu / r_entry_m).sqrt();
    let cos_g = b_m * vinf_m_s / (r_entry_m * v_e);
    if cos_g > 1.0 {
        return Err(BPlaneError::MissesRadius {
            b_m,
            b_max_m: impact_radius_m(r_entry_m, vinf_m_s, mu),
        });
    }
    Ok(-cos_g.acos())
}

/// |B| (m) giving entry flight-path angle `fpa_rad` at radius `r_entry_m`:
/// B = r_E v_E cos γ_E / v∞ (the sign of γ_E is irrelevant).
pub fn b_from_entry_fpa_m(fpa_rad: f64, vinf_m_s: f64, r_entry_m: f64, mu: f64) -> f64 {
    let v_e = (vinf_m_s * vinf_m_s + 2.0 * mu / r_entry_m).sqrt();
    r_entry_m * v_e * fpa_rad.cos() / vinf_m_s
}

/// Unit vector of the outgoing asymptote of the hyperbola through the state `x` (m, m/s)
/// about a body with `mu`: Ŝ_out = −P̂/e + √(1 − 1/e²) Q̂ (P̂ periapsis direction, Q̂ = ĥ × P̂),
/// e.g. the launch asymptote whose declination and right ascension are DLA and RLA.
///
/// # Errors
/// As [`bplane`] for states that are not hyperbolic or are degenerate.
pub fn outgoing_asymptote_unit(mu: f64, x: &Vector6<f64>) -> Result<Vector3<f64>, BPlaneError> {
    // Reuse the validation of `bplane` (any pole not along the asymptote will do).
    let r = Vector3::new(x[0], x[1], x[2]);
    let v = Vector3::new(x[3], x[4], x[5]);
    let pole = r.cross(&v);
    let bp = bplane(mu, x, &(pole + r.normalize() * pole.norm()))?;
    let h_hat = pole.normalize();
    let rn = r.norm();
    let ev = ((v.norm_squared() - mu / rn) * r - r.dot(&v) * v) / mu;
    let p_hat = ev / bp.e;
    let q_hat = h_hat.cross(&p_hat);
    Ok(-p_hat / bp.e + (1.0 - 1.0 / (bp.e * bp.e)).sqrt() * q_hat)
}

/// The inbound two-body state (m, m/s) at radius `r_m` of the hyperbola with incoming
/// asymptote `s_hat`, B vector `b_vec_m` and excess speed `vinf_m_s` — the inverse of
/// [`bplane`] on the inbound leg (e.g. the entry point of an aimpoint).
///
/// With a = μ/v∞², e = √(1 + (B/a)²), ĥ = B̂ × Ŝ: the periapsis direction is
/// P̂ = Ŝ/e − √(1 − 1/e²) ĥ × Ŝ (Ŝ = P̂/e + √(1 − 1/e²) Q̂, Q̂ = ĥ × P̂), p = a(e² − 1),
/// ν = −acos((p/r − 1)/e) (inbound), r = r(cos ν P̂ + sin ν Q̂),
/// v = √(μ/p)(−sin ν P̂ + (e + cos ν) Q̂).
///
/// # Errors
/// [`BPlaneError::MissesRadius`] when |B| is above the impact radius of `r_m`;
/// [`BPlaneError::Degenerate`] for B = 0 or non-positive inputs.
pub fn inbound_state_at_radius(
    mu: f64,
    s_hat: &Vector3<f64>,
    b_vec_m: &Vector3<f64>,
    vinf_m_s: f64,
    r_m: f64,
) -> Result<Vector6<f64>, BPlaneError> {
    let b = b_vec_m.norm();
    if !(b > 0.0 && vinf_m_s > 0.0 && r_m > 0.0 && mu > 0.0) {
        return Err(BPlaneError::Degenerate {
            reason: "need |B| > 0, vinf > 0, r > 0, mu > 0",
        });
    }
    let b_imp = impact_radius_m(r_m, vinf_m_s, mu);
    if b > b_imp {
        return Err(BPlaneError::MissesRadius {
            b_m: b,
            b_max_m: b_imp,
        });
    }
    let AsymptoteHyperbola {
        a_abs_m: a,
        e,
        p_hat,
        q_hat,
        ..
    } = AsymptoteHyperbola::new(mu, &s_hat.normalize(), b_vec_m, vinf_m_s);
    let p = a * (e * e - 1.0);
    let nu = -((p / r_m - 1.0) / e).clamp(-1.0, 1.0).acos();
    let (sn, cn) = nu.sin_cos();
    let r = r_m * (cn * p_hat + sn * q_hat);
    let v = (mu / p).sqrt() * (-sn * p_hat + (e + cn) * q_hat);
    Ok(Vector6::new(r.x, r.y, r.z, v.x, v.y, v.z))
}

/// Impact radius B_imp = r √(1 + 2μ/(r v∞²)), m: hyperbolas with |B| < B_imp reach radius r.
pub fn impact_radius_m(r_m: f64, vinf_m_s: f64, mu: f64) -> f64 {
    r_m * (1.0 + 2.0 * mu / (r_m * vinf_m_s * vinf_m_s)).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::conics::{Elements, propagate_kepler, state_from_elements};

    const MU_MARS: f64 = crate::mars::GM_MARS_SYSTEM_M3_S2;

    /// Truth: far out on the outbound leg (analytic Kepler propagation), the velocity direction
    /// converges to the outgoing asymptote.
    #[test]
    fn outgoing_asymptote_is_the_far_outbound_velocity_direction() {
        let el = Elements {
            a_m: -8.0e6,
            e: 1.6,
            i_rad: 0.4,
            raan_rad: 1.0,
            argp_rad: 0.3,
            nu_rad: -0.5,
        };
        let x = state_from_elements(MU_MARS, &el);
        let s = outgoing_asymptote_unit(MU_MARS, &x).expect("hyperbola");
        let far = propagate_kepler(MU_MARS, &x, 1.0e9);
        let v = Vector3::new(far[3], far[4], far[5]).normalize();
        let ang = s.dot(&v).clamp(-1.0, 1.0).acos();
        println!("angle between asymptote and velocity after 1e9 s: {ang:.3e} rad");
        assert!(ang < 1e-4, "{ang}");
    }

    /// Truth: the inbound state of an arbitrary hyperbola is recovered from its own B-plane.
    #[test]
    fn inbound_state_at_radius_inverts_bplane() {
        for (i, (r, v)) in [
            ([3_522_200.0, 1.0e5, -2.0e5], [-1800.0, -4700.0, 2200.0]),
            ([-2.0e6, 2.5e6, 1.2e6], [3500.0, -2800.0, -3300.0]),
        ]
        .into_iter()
        .enumerate()
        {
            let x = Vector6::new(r[0], r[1], r[2], v[0], v[1], v[2]);
            let rv = Vector3::new(r[0], r[1], r[2]);
            let vv = Vector3::new(v[0], v[1], v[2]);
            assert!(rv.dot(&vv) < 0.0, "case {i} must be inbound");
            let bp = bplane(MU_MARS, &x, &Vector3::z()).expect("hyperbola");
            let got =
                inbound_state_at_radius(MU_MARS, &bp.s_hat, &bp.b_vec_m, bp.vinf_m_s, rv.norm())
                    .expect("reaches r");
            let dr = (got.fixed_rows::<3>(0) - rv).norm();
            let dv = (got.fixed_rows::<3>(3) - vv).norm();
            println!("case {i}: position error {dr:.3e} m, velocity error {dv:.3e} m/s");
            assert!(dr < 1e-3 && dv < 1e-6, "case {i}: {dr} m, {dv} m/s");
        }
    }

    fn hyperbola(i_rad: f64, nu_rad: f64) -> (Elements, Vector6<f64>) {
        let el = Elements {
            a_m: -4.0e6,
            e: 1.9,
            i_rad,
            raan_rad: 1.1,
            argp_rad: 0.7,
            nu_rad,
        };
        (el, state_from_elements(MU_MARS, &el))
    }

    #[test]
    fn magnitude_vinf_and_ltof_from_elements() {
        let (el, x) = hyperbola(0.6, -1.8);
        let bp = bplane(MU_MARS, &x, &Vector3::z()).expect("hyperbolic");
        let b_exp = -el.a_m * (el.e * el.e - 1.0).sqrt();
        let vinf_exp = (MU_MARS / -el.a_m).sqrt();
        // Time to periapsis from the hyperbolic anomaly of ν.
        let e = el.e;
        let ha = 2.0 * (((e - 1.0) / (e + 1.0)).sqrt() * (el.nu_rad / 2.0).tan()).atanh();
        let ltof_exp = -(e * ha.sinh() - ha) / (MU_MARS / (-el.a_m).powi(3)).sqrt();
        println!("|B| expected {b_exp:.6} m, got {:.6} m", bp.b_mag_m);
        println!(
            "vinf expected {vinf_exp:.9} m/s, got {:.9} m/s",
            bp.vinf_m_s
        );
        println!("LTOF expected {ltof_exp:.6} s, got {:.6} s", bp.ltof_s);
        println!(
            "r_p expected {:.6} m, got {:.6} m",
            -el.a_m * (e - 1.0),
            bp.periapsis_radius_m
        );
        assert!((bp.b_mag_m / b_exp - 1.0).abs() < 1e-12);
        assert!((bp.vinf_m_s / vinf_exp - 1.0).abs() < 1e-12);
        assert!((bp.ltof_s / ltof_exp - 1.0).abs() < 1e-10 && bp.ltof_s > 0.0);
        assert!((bp.e - e).abs() < 1e-12);
        let bb = (bp.b_dot_r_m.powi(2) + bp.b_dot_t_m.powi(2)).sqrt();
        assert!((bb / bp.b_mag_m - 1.0).abs() < 1e-12);
        // Frame orthonormality and B ⟂ Ŝ.
        assert!((bp.s_hat.dot(&bp.t_hat)).abs() < 1e-14);
        assert!((bp.r_hat.norm() - 1.0).abs() < 1e-14);
        assert!((bp.b_vec_m.dot(&bp.s_hat)).abs() < 1e-6);
        // Ŝ is the limit of the velocity direction far out on the inbound leg.
        let far = propagate_kepler(MU_MARS, &x, -2.0e7);
        let vfar = Vector3::new(far[3], far[4], far[5]).normalize();
        println!(
            "angle(Ŝ, v at t − 2e7 s) = {:.2e} rad",
            vfar.cross(&bp.s_hat).norm()
        );
        assert!(vfar.cross(&bp.s_hat).norm() < 1e-3);
        // Impact radius of the periapsis equals |B|.
        let bimp = impact_radius_m(bp.periapsis_radius_m, bp.vinf_m_s, MU_MARS);
        println!("B_imp(r_p) = {bimp:.6} m vs |B| {:.6} m", bp.b_mag_m);
        assert!((bimp / bp.b_mag_m - 1.0).abs() < 1e-12);
    }

    #[test]
    fn angle_for_known_geometry() {
        let pole = Vector3::z();
        // Equatorial prograde: B along +T̂ (θ = 0); retrograde: θ = 180°; polar: θ = ±90°.
        for (i_deg, theta_exp) in [(0.0, Some(0.0)), (180.0, Some(180.0)), (90.0, None)] {
            let (_, x) = hyperbola(f64::to_radians(i_deg), -1.8);
            let bp = bplane(MU_MARS, &x, &pole).expect("hyperbolic");
            let th = bp.theta_rad.to_degrees();
            println!(
                "i = {i_deg} deg: theta = {th:.9} deg (B·T {:.3}, B·R {:.3})",
                bp.b_dot_t_m, bp.b_dot_r_m
            );
            match theta_exp {
                Some(t) => assert!((th.abs() - t).abs() < 1e-9),
                None => assert!((th.abs() - 90.0).abs() < 1e-9),
            }
        }
        // General inclination: B·T = b cos i / cos δ_S.
        let i = 0.6_f64;
        let (_, x) = hyperbola(i, -1.8);
        let bp = bplane(MU_MARS, &x, &pole).expect("hyperbolic");
        let cos_dec_s = (1.0 - bp.s_hat.z.powi(2)).sqrt();
        let bt_exp = bp.b_mag_m * i.cos() / cos_dec_s;
        println!(
            "i = 0.6 rad: B·T expected {bt_exp:.6} m, got {:.6} m",
            bp.b_dot_t_m
        );
        assert!((bp.b_dot_t_m / bt_exp - 1.0).abs() < 1e-12);
    }

    #[test]
    fn conserved_under_two_body_propagation() {
        let (_, x) = hyperbola(0.6, -2.0);
        let pole = Vector3::new(0.3, -0.2, 0.9);
        let b0 = bplane(MU_MARS, &x, &pole).expect("hyperbolic");
        for dt in [-3.0e5, -4.0e4, 1.0e3, 0.9 * b0.ltof_s, 2.0 * b0.ltof_s] {
            let x1 = propagate_kepler(MU_MARS, &x, dt);
            let b1 = bplane(MU_MARS, &x1, &pole).expect("hyperbolic");
            let d_br = (b1.b_dot_r_m - b0.b_dot_r_m).abs();
            let d_bt = (b1.b_dot_t_m - b0.b_dot_t_m).abs();
            let d_tp = (b1.ltof_s + dt - b0.ltof_s).abs();
            println!(
                "dt {dt:10.1} s: ΔB·R {d_br:.2e} m, ΔB·T {d_bt:.2e} m, Δ(t+LTOF) {d_tp:.2e} s, Δvinf {:.2e}",
                (b1.vinf_m_s - b0.vinf_m_s).abs()
            );
            assert!(d_br < 1e-8 * b0.b_mag_m && d_bt < 1e-8 * b0.b_mag_m);
            assert!(d_tp < 1e-6 * b0.ltof_s.abs().max(1.0));
            assert!((b1.vinf_m_s / b0.vinf_m_s - 1.0).abs() < 1e-10);
        }
    }

    #[test]
    fn entry_fpa_round_trip_and_against_conic() {
        let r_e = 3522.2e3;
        let vinf = 3.3e3;
        for g_deg in [-5.0, -12.5, -30.0, -89.0] {
            let b = b_from_entry_fpa_m(f64::to_radians(g_deg), vinf, r_e, MU_MARS);
            let g = entry_fpa_rad(b, vinf, r_e, MU_MARS)
                .expect("reaches")
                .to_degrees();
            println!(
                "gamma {g_deg} deg -> |B| {:.3} km -> gamma {g:.12} deg",
                b / 1e3
            );
            assert!((g - g_deg).abs() < 1e-9);
        }
        // Against the actual state at r_E on a hyperbola.
        let (el, x) = hyperbola(0.6, -1.8);
        let bp = bplane(MU_MARS, &x, &Vector3::z()).expect("hyperbolic");
        let p = el.a_m * (1.0 - el.e * el.e);
        let r_entry = 1.2 * bp.periapsis_radius_m;
        let nu_e = -((p / r_entry - 1.0) / el.e).acos();
        let xe = state_from_elements(MU_MARS, &Elements { nu_rad: nu_e, ..el });
        let (re, ve) = (
            xe.fixed_rows::<3>(0).into_owned(),
            xe.fixed_rows::<3>(3).into_owned(),
        );
        let g_true = (re.dot(&ve) / (re.norm() * ve.norm())).asin();
        let g = entry_fpa_rad(bp.b_mag_m, bp.vinf_m_s, r_entry, MU_MARS).expect("reaches");
        println!(
            "FPA at r_E: from state {:.12} deg, from |B| {:.12} deg",
            g_true.to_degrees(),
            g.to_degrees()
        );
        assert!((g - g_true).abs() < 1e-10);
        let e = entry_fpa_rad(
            1.01 * impact_radius_m(r_e, vinf, MU_MARS),
            vinf,
            r_e,
            MU_MARS,
        );
        println!("above impact radius: {e:?}");
        assert!(matches!(e, Err(BPlaneError::MissesRadius { .. })));
    }

    #[test]
    fn errors() {
        let elliptic = Vector6::new(4.0e6, 0.0, 0.0, 0.0, 3.0e3, 0.5e3);
        let e = bplane(MU_MARS, &elliptic, &Vector3::z());
        println!("elliptic: {e:?}");
        assert!(matches!(e, Err(BPlaneError::NotHyperbolic { .. })));
        let radial = Vector6::new(4.0e6, 0.0, 0.0, -8.0e3, 0.0, 0.0);
        assert!(matches!(
            bplane(MU_MARS, &radial, &Vector3::z()),
            Err(BPlaneError::Degenerate { .. })
        ));
        let (_, x) = hyperbola(0.6, -1.8);
        let s = bplane(MU_MARS, &x, &Vector3::z())
            .expect("hyperbolic")
            .s_hat;
        assert!(matches!(
            bplane(MU_MARS, &x, &s),
            Err(BPlaneError::PoleAlongAsymptote)
        ));
    }
}
