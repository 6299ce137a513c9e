//! A flyby spacecraft (e.g. the MarCO cubesats) on a Mars-centred hyperbola given by its
//! B-plane target.
//!
//! # Model
//!
//! Input ([`Flyby`]): the incoming asymptote velocity v∞ (ICRF, Mars-relative, m/s), the
//! B-plane target (B·R, B·T) and the periapsis epoch t_p. The B-plane axes are those of
//! [`marsnet_dynamics::bplane`] (Kizner): Ŝ = v∞/|v∞|, T̂ = Ŝ × N̂/|Ŝ × N̂| with N̂ the pole of
//! the Mars mean equator of date *at periapsis*
//! ([`marsnet_dynamics::mars_orientation::mean_pole_unit_icrf`]`(t_p)`), R̂ = Ŝ × T̂, and
//! B = (B·T) T̂ + (B·R) R̂.
//!
//! Hyperbola ([`marsnet_dynamics::bplane::AsymptoteHyperbola`], the inverse of
//! [`marsnet_dynamics::bplane::bplane`], shared with
//! [`marsnet_dynamics::bplane::inbound_state_at_radius`]): a = μ/v∞² (here positive),
//! e = √(1 + (B/a)²), r_p = a(e − 1), p = a(e² − 1); orbit normal ĥ = B̂ × Ŝ; periapsis
//! direction P̂ = Ŝ/e − √(1 − 1/e²) ĥ × Ŝ, Q̂ = ĥ × P̂. The periapsis state is
//! r = r_p P̂, v = √(μ/p)(1 + e) Q̂, and the state at t follows from analytic two-body
//! propagation ([`marsnet_dynamics::conics::propagate_kepler`]) over t − t_p.
//!
//! *Why not `inbound_state_at_radius(r_p)` directly:* at r = r_p its true anomaly
//! ν = −acos((p/r − 1)/e) evaluates acos at 1, where rounding costs ≈ 1e-8 rad, and rounding
//! of |B| against the impact radius B_imp(r_p) (equal to |B| analytically) can return a spurious
//! `MissesRadius`. *Conditioning of the propagation:* `propagate_kepler` goes through
//! `elements_from_state`, which is singular for an orbit in the ICRF equator (node undefined)
//! and loses ~1e-8 rad in acos near ν = 0. So the propagation runs in an auxiliary inertial
//! frame in which the hyperbola has generic elements (i = Ω = ω = 1 rad), from a reference state
//! at ν = 1 rad whose time from periapsis is analytic: tanh(H/2) = √((e − 1)/(e + 1)) tan(ν/2),
//! t − t_p = (e sinh H − H)/n, n = √(μ/a³) = v∞³/μ; the result is rotated back to ICRF by
//! the constant rotation that maps the auxiliary (P̂, Q̂, ĥ) onto the ICRF ones.
//!
//! SI units: m, m/s, s, m³/s².

use marsnet_dynamics::bplane::{self, AsymptoteHyperbola};
use marsnet_dynamics::conics::{Elements, propagate_kepler, state_from_elements};
use marsnet_dynamics::mars_orientation::mean_pole_unit_icrf;
use nalgebra::{Matrix3, Vector3, Vector6};

/// Errors of the flyby model.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum FlybyError {
    /// An input is outside its domain.
    #[error("invalid {name} = {value}: {reason}")]
    Invalid {
        /// Which quantity.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The domain.
        reason: &'static str,
    },
    /// The asymptote is along the Mars pole, so T̂ is undefined.
    #[error("the incoming asymptote is along the Mars pole: the B-plane T axis is undefined")]
    PoleAlongAsymptote,
}

/// A flyby on a Mars hyperbola given by its B-plane target (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Flyby {
    /// Incoming asymptote velocity v∞ (Mars-relative, ICRF), m/s.
    pub vinf_icrf_m_s: Vector3<f64>,
    /// B·R, m.
    pub b_r_m: f64,
    /// B·T, m.
    pub b_t_m: f64,
    /// Periapsis (closest approach) epoch, TDB seconds past J2000.
    pub periapsis_tdb_s: f64,
    /// Mars gravitational parameter μ, m³/s².
    pub mu_m3_s2: f64,
}

/// The hyperbola of a [`Flyby`]: geometry and a ready-to-propagate state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlybyConic {
    /// Incoming asymptote Ŝ (ICRF).
    pub s_hat: Vector3<f64>,
    /// B-plane T̂ (ICRF).
    pub t_hat: Vector3<f64>,
    /// B-plane R̂ (ICRF).
    pub r_hat: Vector3<f64>,
    /// B vector (ICRF), m.
    pub b_vec_m: Vector3<f64>,
    /// Hyperbolic excess speed, m/s.
    pub vinf_m_s: f64,
    /// |a| = μ/v∞², m.
    pub a_abs_m: f64,
    /// Eccentricity (> 1).
    pub e: f64,
    /// Periapsis radius, m.
    pub periapsis_radius_m: f64,
    /// Periapsis direction P̂ (ICRF).
    pub p_hat: Vector3<f64>,
    /// Q̂ = ĥ × P̂ (ICRF; the velocity direction at periapsis).
    pub q_hat: Vector3<f64>,
    /// Orbit normal ĥ (ICRF).
    pub h_hat: Vector3<f64>,
    /// Periapsis epoch, TDB seconds past J2000.
    pub periapsis_tdb_s: f64,
    mu_m3_s2: f64,
    /// Auxiliary → ICRF rotation.
    aux_to_icrf: Matrix3<f64>,
    /// Reference state in the auxiliary frame (ν = 1 rad).
    x_ref_aux: Vector6<f64>,
    /// Epoch of the reference state, TDB s.
    t_ref_tdb_s: f64,
}

/// Generic auxiliary-frame angles (module docs), rad.
const AUX_ANGLE_RAD: f64 = 1.0;
/// True anomaly of the auxiliary reference state, rad.
const NU_REF_RAD: f64 = 1.0;

fn check(name: &'static str, value: f64, ok: bool, reason: &'static str) -> Result<(), FlybyError> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(FlybyError::Invalid {
            name,
            value,
            reason,
        })
    }
}

impl Flyby {
    /// Check the inputs: finite, v∞ > 0, |B| > 0, μ > 0.
    ///
    /// # Errors
    /// [`FlybyError::Invalid`].
    pub fn validate(&self) -> Result<(), FlybyError> {
        let v = &self.vinf_icrf_m_s;
        for (name, c) in [("vinf_x", v.x), ("vinf_y", v.y), ("vinf_z", v.z)] {
            check(name, c, true, "must be finite")?;
        }
        check(
            "vinf_m_s",
            v.norm(),
            v.norm() > 0.0,
            "v-infinity must be > 0",
        )?;
        check("b_r_m", self.b_r_m, true, "must be finite")?;
        check("b_t_m", self.b_t_m, true, "must be finite")?;
        let b = self.b_r_m.hypot(self.b_t_m);
        check(
            "|B|",
            b,
            b > 0.0,
            "the B-plane target must be off the centre",
        )?;
        check(
            "periapsis_tdb_s",
            self.periapsis_tdb_s,
            true,
            "must be finite",
        )?;
        check(
            "mu_m3_s2",
            self.mu_m3_s2,
            self.mu_m3_s2 > 0.0,
            "mu must be > 0",
        )?;
        Ok(())
    }

    /// The hyperbola (module docs).
    ///
    /// # Errors
    /// [`FlybyError::Invalid`] from [`Self::validate`]; [`FlybyError::PoleAlongAsymptote`].
    pub fn conic(&self) -> Result<FlybyConic, FlybyError> {
        self.validate()?;
        let mu = self.mu_m3_s2;
        let vinf = self.vinf_icrf_m_s.norm();
        let s_hat = self.vinf_icrf_m_s / vinf;
        let pole = mean_pole_unit_icrf(self.periapsis_tdb_s);
        let (t_hat, r_hat) =
            bplane::axes(&s_hat, &pole).map_err(|_| FlybyError::PoleAlongAsymptote)?;
        let b_vec = self.b_t_m * t_hat + self.b_r_m * r_hat;
        let hyperbola = AsymptoteHyperbola::new(mu, &s_hat, &b_vec, vinf);
        let (a, e, h_hat) = (hyperbola.a_abs_m, hyperbola.e, hyperbola.h_hat);
        // The auxiliary-frame rotation below wants the triad orthonormal to the last bit.
        let p_hat = hyperbola.p_hat.normalize();
        let q_hat = h_hat.cross(&p_hat);

        // Auxiliary frame with generic elements; its perifocal triad.
        let aux = Elements {
            a_m: -a,
            e,
            i_rad: AUX_ANGLE_RAD,
            raan_rad: AUX_ANGLE_RAD,
            argp_rad: AUX_ANGLE_RAD,
            nu_rad: 0.0,
        };
        let xp = state_from_elements(mu, &aux);
        let pa = Vector3::new(xp[0], xp[1], xp[2]).normalize();
        let qa = Vector3::new(xp[3], xp[4], xp[5]).normalize();
        let ha = pa.cross(&qa);
        let aux_to_icrf = Matrix3::from_columns(&[p_hat, q_hat, h_hat])
            * Matrix3::from_columns(&[pa, qa, ha]).transpose();
        let x_ref_aux = state_from_elements(
            mu,
            &Elements {
                nu_rad: NU_REF_RAD,
                ..aux
            },
        );
        let hyp = 2.0 * (((e - 1.0) / (e + 1.0)).sqrt() * (0.5 * NU_REF_RAD).tan()).atanh();
        let n = (mu / a.powi(3)).sqrt();
        let t_ref = self.periapsis_tdb_s + (e * hyp.sinh() - hyp) / n;

        Ok(FlybyConic {
            s_hat,
            t_hat,
            r_hat,
            b_vec_m: b_vec,
            vinf_m_s: vinf,
            a_abs_m: a,
            e,
            periapsis_radius_m: a * (e - 1.0),
            p_hat,
            q_hat,
            h_hat,
            periapsis_tdb_s: self.periapsis_tdb_s,
            mu_m3_s2: mu,
            aux_to_icrf,
            x_ref_aux,
            t_ref_tdb_s: t_ref,
        })
    }

    /// Mars-centred ICRF state [r (m); v (m/s)] at `tdb_s` (builds the conic each call; keep a
    /// [`FlybyConic`] for many epochs).
    ///
    /// # Errors
    /// As [`Self::conic`].
    pub fn state_icrf(&self, tdb_s: f64) -> Result<Vector6<f64>, FlybyError> {
        Ok(self.conic()?.state_icrf(tdb_s))
    }
}

impl FlybyConic {
    /// The periapsis state (ICRF): r = r_p P̂, v = √(μ/p)(1 + e) Q̂.
    pub fn periapsis_state_icrf(&self) -> Vector6<f64> {
        let p = self.a_abs_m * (self.e * self.e - 1.0);
        let r = self.periapsis_radius_m * self.p_hat;
        let v = (self.mu_m3_s2 / p).sqrt() * (1.0 + self.e) * self.q_hat;
        Vector6::new(r.x, r.y, r.z, v.x, v.y, v.z)
    }

    /// Mars-centred ICRF state [r (m); v (m/s)] at `tdb_s` (two-body, module docs).
    pub fn state_icrf(&self, tdb_s: f64) -> Vector6<f64> {
        let x = propagate_kepler(self.mu_m3_s2, &self.x_ref_aux, tdb_s - self.t_ref_tdb_s);
        let r = self.aux_to_icrf * x.fixed_rows::<3>(0);
        let v = self.aux_to_icrf * x.fixed_rows::<3>(3);
        Vector6::new(r.x, r.y, r.z, v.x, v.y, v.z)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use marsnet_dynamics::bplane::{bplane, inbound_state_at_radius};

    const MU: f64 = marsnet_dynamics::mars::GM_MARS_SYSTEM_M3_S2;
    /// 2018-11-26T19:53 TDB ≈ InSight's entry, TDB s past J2000.
    const T_P: f64 = 596_534_000.0;

    fn marco_like() -> Flyby {
        Flyby {
            vinf_icrf_m_s: Vector3::new(-1900.0, 2100.0, 1300.0),
            b_r_m: -4.0e6,
            b_t_m: 8.5e6,
            periapsis_tdb_s: T_P,
            mu_m3_s2: MU,
        }
    }

    /// Round trip: bplane() of the generated state at t_p ± 1 day (and at periapsis and
    /// ± 10 min) reproduces B·R, B·T (1 m), v∞ (1e-6 m/s) and t + LTOF = t_p (1 ms), with N̂ the
    /// mean pole of date at periapsis.
    #[test]
    fn bplane_round_trip() {
        let pole = mean_pole_unit_icrf(T_P);
        for fb in [
            marco_like(),
            Flyby {
                vinf_icrf_m_s: Vector3::new(3000.0, -500.0, -2500.0),
                b_r_m: 2.0e7,
                b_t_m: -1.0e6,
                ..marco_like()
            },
        ] {
            let conic = fb.conic().expect("valid");
            println!(
                "e {:.6}, r_p {:.3} km, |B| {:.3} km",
                conic.e,
                conic.periapsis_radius_m / 1e3,
                conic.b_vec_m.norm() / 1e3
            );
            for dt in [-86_400.0, -600.0, 0.0, 600.0, 86_400.0] {
                let t = T_P + dt;
                let x = conic.state_icrf(t);
                let bp = bplane(MU, &x, &pole).expect("hyperbolic");
                let d_br = bp.b_dot_r_m - fb.b_r_m;
                let d_bt = bp.b_dot_t_m - fb.b_t_m;
                let d_v = bp.vinf_m_s - fb.vinf_icrf_m_s.norm();
                let d_tp = t + bp.ltof_s - T_P;
                let d_s = (bp.s_hat - fb.vinf_icrf_m_s.normalize()).norm();
                println!(
                    "dt {dt:9.1} s: ΔB·R {d_br:.2e} m, ΔB·T {d_bt:.2e} m, Δv∞ {d_v:.2e} m/s, \
                     Δt_p {d_tp:.2e} s, |ΔŜ| {d_s:.1e}, r {:.1} km",
                    x.fixed_rows::<3>(0).norm() / 1e3
                );
                assert!(d_br.abs() < 1.0 && d_bt.abs() < 1.0);
                assert!(d_v.abs() < 1e-6);
                assert!(d_tp.abs() < 1e-3);
                assert!(d_s < 1e-9);
            }
            // At periapsis: the state equals the closed form.
            let xp = conic.state_icrf(T_P);
            let xc = conic.periapsis_state_icrf();
            let dr = (xp - xc).fixed_rows::<3>(0).norm();
            let dv = (xp - xc).fixed_rows::<3>(3).norm();
            println!("at t_p: propagated vs closed-form periapsis: {dr:.2e} m, {dv:.2e} m/s");
            assert!(dr < 1e-3 && dv < 1e-6);
        }
    }

    /// Consistency with the existing inverse: at the inbound epoch where r = 2 r_p, the state
    /// equals bplane::inbound_state_at_radius(2 r_p) (cosh H = (1 + r/a)/e, H < 0).
    #[test]
    fn agrees_with_inbound_state_at_radius() {
        let fb = marco_like();
        let c = fb.conic().expect("valid");
        let r = 2.0 * c.periapsis_radius_m;
        let hyp = -((1.0 + r / c.a_abs_m) / c.e).acosh();
        let n = (MU / c.a_abs_m.powi(3)).sqrt();
        let t = T_P + (c.e * hyp.sinh() - hyp) / n;
        let got = c.state_icrf(t);
        let exp =
            inbound_state_at_radius(MU, &c.s_hat, &c.b_vec_m, c.vinf_m_s, r).expect("reaches");
        let dr = (got - exp).fixed_rows::<3>(0).norm();
        let dv = (got - exp).fixed_rows::<3>(3).norm();
        println!("t − t_p = {:.3} s: Δr {dr:.2e} m, Δv {dv:.2e} m/s", t - T_P);
        assert!(dr < 1e-3 && dv < 1e-6);
    }

    /// An orbit in the ICRF equator (asymptote and B in the xy plane) still propagates (the
    /// auxiliary frame keeps `elements_from_state` regular).
    #[test]
    fn icrf_equatorial_hyperbola_is_fine() {
        let pole = mean_pole_unit_icrf(T_P);
        let s = Vector3::new(1.0, 0.0, 0.0);
        let t_hat = s.cross(&pole).normalize();
        let r_hat = s.cross(&t_hat);
        // B along ŷ_ICRF (⟂ Ŝ): the orbit normal B̂ × Ŝ = −ẑ.
        let (b_t, b_r) = (9.0e6 * t_hat.y, 9.0e6 * r_hat.y);
        let fb = Flyby {
            vinf_icrf_m_s: 2500.0 * s,
            b_r_m: b_r,
            b_t_m: b_t,
            ..marco_like()
        };
        let c = fb.conic().expect("valid");
        assert!((c.h_hat + Vector3::z()).norm() < 1e-12);
        for dt in [-86_400.0, 0.0, 3600.0] {
            let x = c.state_icrf(T_P + dt);
            assert!(x.iter().all(|v| v.is_finite()), "{x:?}");
            assert!(x[2].abs() < 1e-6 * x.fixed_rows::<3>(0).norm());
            let bp = bplane(MU, &x, &pole).expect("hyperbolic");
            assert!((bp.b_dot_t_m - b_t).abs() < 1.0 && (bp.b_dot_r_m - b_r).abs() < 1.0);
            assert!((T_P + dt + bp.ltof_s - T_P).abs() < 1e-3);
        }
    }

    #[test]
    fn validation() {
        let ok = marco_like();
        assert!(ok.validate().is_ok());
        let bad = [
            Flyby {
                vinf_icrf_m_s: Vector3::zeros(),
                ..ok
            },
            Flyby {
                b_r_m: 0.0,
                b_t_m: 0.0,
                ..ok
            },
            Flyby {
                mu_m3_s2: -1.0,
                ..ok
            },
            Flyby {
                b_t_m: f64::NAN,
                ..ok
            },
        ];
        for f in bad {
            let e = f.conic();
            println!("{e:?}");
            assert!(matches!(e, Err(FlybyError::Invalid { .. })));
        }
        let along = Flyby {
            vinf_icrf_m_s: 3000.0 * mean_pole_unit_icrf(T_P),
            ..ok
        };
        assert_eq!(along.conic(), Err(FlybyError::PoleAlongAsymptote));
    }
}
