//! Linearized targeting (Albert & Schaub Section IV, Eqs. 4–8).
//!
//! Landing coordinates x = (θ, φ) (east longitude, latitude) of a probe are a function of its
//! inertial velocity V at the jettison time. About the carrier's trajectory (V* = carrier
//! velocity, V_j = V − V*):
//!
//! ```text
//!   Δx ≈ J V_j,   J = ∂(θ, φ)/∂V |*   (2×3, Eq. 6)
//!   V_j = Jᵀ (J Jᵀ)⁻¹ Δx              (least-norm solution, Eq. 7)
//! ```
//!
//! J is approximated column by column by finite differences of full propagations to impact
//! with a velocity perturbation ΔV along each inertial axis (Eq. 8: forward differences,
//! (x(V* + ΔV e_k) − x(V*))/ΔV, with ΔV = 1e-4 m/s; central differences
//! (x(V* + ΔV e_k) − x(V* − ΔV e_k))/(2ΔV) as an option). The perturbed propagations run in
//! parallel. Longitude differences are wrapped to (−π, π].

use marsnet_dynamics::sphere::{LatLon, wrap_pi};
use nalgebra::{Matrix2, Matrix2x3, Vector2, Vector3};
use rayon::prelude::*;

use crate::delivery::{Carrier, Delivery};
use crate::error::TargetError;
/// The finite-difference scheme (a scenario setting, `design.differencing`).
pub use crate::scenario::Differencing;

/// The landing-coordinate Jacobian at one jettison time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jacobian {
    /// ∂(θ, φ)/∂V, rad per m/s; columns along the inertial x, y, z axes.
    pub matrix: Matrix2x3<f64>,
    /// The landing site with no jettison (the linearization point).
    pub nominal: LatLon,
    /// The carrier it was computed from.
    pub carrier: Carrier,
}

/// Landing-coordinate offset of `p` from `from`, (Δθ, Δφ), rad.
pub fn offset(from: LatLon, p: LatLon) -> Vector2<f64> {
    Vector2::new(wrap_pi(p.lon_rad - from.lon_rad), p.lat_rad - from.lat_rad)
}

/// The landing site of a probe jettisoned from `carrier` with inertial `vj` (flown without
/// measuring its entry loads); a miss is an error naming `what`.
pub fn landing_site(
    d: &Delivery<'_>,
    carrier: &Carrier,
    vj: &Vector3<f64>,
    what: &str,
) -> Result<LatLon, TargetError> {
    d.without_loads().jettison_inertial(carrier, vj)?.site(what)
}

impl Jacobian {
    /// Evaluate J at `carrier` with perturbation `step_m_s`.
    pub fn evaluate(
        d: &Delivery<'_>,
        carrier: &Carrier,
        step_m_s: f64,
        scheme: Differencing,
    ) -> Result<Self, TargetError> {
        let signs: &[f64] = match scheme {
            Differencing::Forward => &[0.0, 1.0],
            Differencing::Central => &[-1.0, 1.0],
        };
        // Jobs: (axis, sign); the unperturbed propagation once, as axis 3.
        let mut jobs: Vec<(usize, f64)> = vec![(3, 0.0)];
        for axis in 0..3 {
            for &s in signs {
                if s != 0.0 {
                    jobs.push((axis, s));
                }
            }
        }
        let sites: Vec<LatLon> = jobs
            .par_iter()
            .map(|&(axis, s)| {
                let mut v = Vector3::zeros();
                if axis < 3 {
                    v[axis] = s * step_m_s;
                }
                landing_site(d, carrier, &v, "Jacobian perturbation")
            })
            .collect::<Result<_, _>>()?;
        let nominal = sites[0];
        let site_of = |axis: usize, s: f64| {
            jobs.iter()
                .position(|&(a, x)| a == axis && x == s)
                .map(|k| sites[k])
                .unwrap_or(nominal)
        };
        let mut m = Matrix2x3::zeros();
        for axis in 0..3 {
            let col = match scheme {
                Differencing::Forward => offset(nominal, site_of(axis, 1.0)) / step_m_s,
                Differencing::Central => {
                    (offset(nominal, site_of(axis, 1.0)) - offset(nominal, site_of(axis, -1.0)))
                        / (2.0 * step_m_s)
                }
            };
            m.set_column(axis, &col);
        }
        Ok(Self {
            matrix: m,
            nominal,
            carrier: *carrier,
        })
    }

    /// The pseudo-inverse Jᵀ(JJᵀ)⁻¹ (3×2), or a typed error when JJᵀ is singular.
    pub fn pseudo_inverse(&self) -> Result<nalgebra::Matrix3x2<f64>, TargetError> {
        let jjt: Matrix2<f64> = self.matrix * self.matrix.transpose();
        // Relative singularity test: det(JJᵀ) against the product of its diagonal.
        let scale = jjt[(0, 0)] * jjt[(1, 1)];
        let det = jjt.determinant();
        let regular = scale > 0.0 && det > 1e-12 * scale; // false for NaN too
        if !regular {
            return Err(TargetError::SingularJacobian {
                t_s: self.carrier.t_s,
                det,
            });
        }
        let inv = jjt.try_inverse().ok_or(TargetError::SingularJacobian {
            t_s: self.carrier.t_s,
            det,
        })?;
        Ok(self.matrix.transpose() * inv)
    }

    /// Least-norm inertial jettison velocity for the offset Δx (Eq. 7), m/s.
    pub fn least_norm(&self, dx: &Vector2<f64>) -> Result<Vector3<f64>, TargetError> {
        Ok(self.pseudo_inverse()? * dx)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use marsnet_dynamics::Rtn;
    use nalgebra::Vector6;

    fn with_matrix(m: Matrix2x3<f64>) -> Jacobian {
        let state = Vector6::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0);
        Jacobian {
            matrix: m,
            nominal: LatLon::from_deg(0.0, 0.0),
            carrier: Carrier {
                t_s: -86_400.0,
                state,
                rtn: Rtn::from_inertial(&state).expect("frame"),
            },
        }
    }

    #[test]
    fn least_norm_solves_and_is_orthogonal_to_the_null_space() {
        let j = with_matrix(Matrix2x3::new(1.0, 2.0, 0.5, -0.3, 0.4, 1.0));
        let dx = Vector2::new(0.01, -0.02);
        let v = j.least_norm(&dx).expect("regular");
        assert!((j.matrix * v - dx).norm() < 1e-15, "J v must equal dx");
        let null = j
            .matrix
            .row(0)
            .transpose()
            .cross(&j.matrix.row(1).transpose());
        assert!(
            v.dot(&null).abs() < 1e-15,
            "least-norm solution has no null-space part"
        );
    }

    #[test]
    fn singular_jacobian_is_a_typed_error() {
        let j = with_matrix(Matrix2x3::new(1.0, 2.0, 3.0, 2.0, 4.0, 6.0));
        let e = j.least_norm(&Vector2::new(1e-3, 0.0)).expect_err("rank 1");
        assert!(matches!(e, TargetError::SingularJacobian { .. }), "{e}");
        assert!(e.to_string().contains("singular"), "{e}");
        let z = with_matrix(Matrix2x3::zeros());
        assert!(z.pseudo_inverse().is_err());
    }
}
