//! Heliocentric n-body motion of a spacecraft and its state transition matrix.
//!
//! In ICRF/EME2000 axes, heliocentric (the Sun at the origin, which is not inertial), with
//! point masses for the Sun and the perturbing bodies p at ephemeris positions r_p(t):
//!
//! ```text
//!   r̈ = −μ_S r/|r|³ + Σ_p μ_p [ (r_p − r)/|r_p − r|³ − r_p/|r_p|³ ]
//! ```
//!
//! (the last term is the indirect acceleration of the Sun by the planet; e.g. Vallado,
//! *Fundamentals of Astrodynamics*, 4th ed., Eq. 8-34). The variational equations give the
//! state transition matrix Φ(t, t0) = ∂x(t)/∂x(t0):
//!
//! ```text
//!   Φ̇ = A(t) Φ,   A = [[0, I], [G, 0]],
//!   G = ∂r̈/∂r = Σ_b μ_b (3 d_b d_bᵀ/|d_b|⁵ − I/|d_b|³),  d_b = r − r_b  (b = Sun and planets)
//! ```
//!
//! The indirect terms do not depend on r and drop out of G. [`NBody`] integrates the 6-D state,
//! [`NBodyStm`] the 42-D state [r, v, vec(Φ)] (Φ column-major). Time is TDB seconds past J2000.

use nalgebra::{Matrix3, Matrix6, SVector, Vector3, Vector6};

use crate::ephemeris::{Body, Ephemeris, EphemerisError};
use crate::integrator::OdeSystem;

/// The attracting bodies: the Sun's μ and the perturbers with theirs (m³/s²).
#[derive(Clone)]
pub struct NBody<'e> {
    /// Planet positions.
    pub ephemeris: &'e dyn Ephemeris,
    /// μ of the Sun, m³/s².
    pub mu_sun_m3_s2: f64,
    /// Perturbing bodies and their μ, m³/s².
    pub perturbers: Vec<(Body, f64)>,
}

impl std::fmt::Debug for NBody<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("NBody")
            .field("mu_sun_m3_s2", &self.mu_sun_m3_s2)
            .field("perturbers", &self.perturbers)
            .finish()
    }
}

impl NBody<'_> {
    /// Acceleration and its gradient G = ∂a/∂r at heliocentric position `r` and time `t`.
    pub fn acceleration_and_gradient(
        &self,
        t: f64,
        r: &Vector3<f64>,
        want_gradient: bool,
    ) -> Result<(Vector3<f64>, Matrix3<f64>), EphemerisError> {
        let attract = |mu: f64, d: Vector3<f64>| -> (Vector3<f64>, Matrix3<f64>) {
            let d2 = d.norm_squared();
            let dn = d2.sqrt();
            let d3 = d2 * dn;
            let a = -d * (mu / d3);
            let g = if want_gradient {
                (d * d.transpose()) * (3.0 * mu / (d3 * d2)) - Matrix3::identity() * (mu / d3)
            } else {
                Matrix3::zeros()
            };
            (a, g)
        };
        let (mut a, mut g) = attract(self.mu_sun_m3_s2, *r);
        for &(body, mu) in &self.perturbers {
            let rp = self.ephemeris.position_icrf(body, t)?;
            let (ap, gp) = attract(mu, r - rp);
            a += ap;
            g += gp;
            // Indirect term: the Sun's acceleration toward the planet.
            a -= rp * (mu / rp.norm().powi(3));
        }
        Ok((a, g))
    }
}

impl OdeSystem<6> for NBody<'_> {
    type Error = EphemerisError;

    fn derivative(&self, t: f64, y: &Vector6<f64>) -> Result<Vector6<f64>, EphemerisError> {
        let r = Vector3::new(y[0], y[1], y[2]);
        let (a, _) = self.acceleration_and_gradient(t, &r, false)?;
        Ok(Vector6::new(y[3], y[4], y[5], a.x, a.y, a.z))
    }
}

/// The 42-D state [r, v, vec(Φ)] of [`NBodyStm`].
pub type StmState = SVector<f64, 42>;

/// n-body motion with the variational equations for Φ(t, t0).
#[derive(Debug, Clone)]
pub struct NBodyStm<'e>(pub NBody<'e>);

/// Pack a state and a transition matrix into a 42-D vector (Φ column-major).
pub fn pack(x: &Vector6<f64>, phi: &Matrix6<f64>) -> StmState {
    let mut y = StmState::zeros();
    y.fixed_rows_mut::<6>(0).copy_from(x);
    for (k, v) in phi.iter().enumerate() {
        y[6 + k] = *v;
    }
    y
}

/// Unpack a 42-D vector into the state and Φ.
pub fn unpack(y: &StmState) -> (Vector6<f64>, Matrix6<f64>) {
    let x = Vector6::from_iterator(y.iter().take(6).copied());
    let phi = Matrix6::from_iterator(y.iter().skip(6).copied());
    (x, phi)
}

impl OdeSystem<42> for NBodyStm<'_> {
    type Error = EphemerisError;

    fn derivative(&self, t: f64, y: &StmState) -> Result<StmState, EphemerisError> {
        let r = Vector3::new(y[0], y[1], y[2]);
        let (a, g) = self.0.acceleration_and_gradient(t, &r, true)?;
        let (_, phi) = unpack(y);
        // Φ̇ = A Φ with A = [[0, I], [G, 0]]: top rows = bottom rows of Φ, bottom = G · top rows.
        let top = phi.fixed_rows::<3>(0).into_owned();
        let bottom = phi.fixed_rows::<3>(3).into_owned();
        let mut dphi = Matrix6::zeros();
        dphi.fixed_rows_mut::<3>(0).copy_from(&bottom);
        dphi.fixed_rows_mut::<3>(3).copy_from(&(g * top));
        Ok(pack(&Vector6::new(y[3], y[4], y[5], a.x, a.y, a.z), &dphi))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ephemeris::Vsop87Ephemeris;
    use crate::integrator::{Options, integrate};

    /// Position step of the finite differences, m. The differences' own error scales as 1/h
    /// (integration noise: 1e-5 at 100 m, 5e-7 at 1 km, 5e-8 at 10 km), not as h², so a
    /// 10 km step is the most accurate reference here.
    const H_POS: f64 = 1.0e4;
    const MU_SUN: f64 = 1.327_124_400_18e20;
    const MU_MARS: f64 = crate::mars::GM_MARS_SYSTEM_M3_S2;
    const MU_EARTH: f64 = 3.986_004_418e14;

    fn model(e: &Vsop87Ephemeris) -> NBody<'_> {
        NBody {
            ephemeris: e,
            mu_sun_m3_s2: MU_SUN,
            perturbers: vec![(Body::Earth, MU_EARTH), (Body::Mars, MU_MARS)],
        }
    }

    fn start() -> Vector6<f64> {
        // A heliocentric transfer-like state at 2007-09 (t ≈ 2.4e8 s past J2000).
        Vector6::new(1.3e11, 6.0e10, 2.5e10, -1.4e4, 2.6e4, 1.1e4)
    }

    /// Truth: central finite differences of the 6-D propagation.
    #[test]
    fn finite_differences_stm_columns_within_1e_6_relative() {
        let e = Vsop87Ephemeris::new();
        let nb = model(&e);
        let (t0, t1) = (2.4e8, 2.4e8 + 60.0 * 86_400.0);
        let x0 = start();
        let tight = Options::<6>::new(1e-12, 1e-3);
        let prop = |x: Vector6<f64>| {
            integrate(&nb, t0, x, t1, &tight, &[], |_| {})
                .expect("propagates")
                .y
        };
        let y = integrate(
            &NBodyStm(nb.clone()),
            t0,
            pack(&x0, &Matrix6::identity()),
            t1,
            &Options::<42>::new(1e-12, 1e-6),
            &[],
            |_| {},
        )
        .expect("propagates");
        let (x1, phi) = unpack(&y.y);
        let x_plain = prop(x0);
        assert!(
            (x1 - x_plain).fixed_rows::<3>(0).norm() < 1.0,
            "state part of the STM run differs"
        );
        for k in 0..6 {
            let h = if k < 3 { H_POS } else { 1.0e-2 };
            let mut xp = x0;
            let mut xm = x0;
            xp[k] += h;
            xm[k] -= h;
            let fd = (prop(xp) - prop(xm)) / (2.0 * h);
            let col = phi.column(k).into_owned();
            let rel = (fd - col).norm() / col.norm();
            println!("STM column {k}: relative difference to central differences {rel:.2e}");
            assert!(rel < 1e-6, "column {k}: {rel}");
        }
    }
}
