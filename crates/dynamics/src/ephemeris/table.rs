//! Tabulated ephemeris: another [`Ephemeris`] sampled on a uniform grid, interpolated by cubic
//! Hermite polynomials.
//!
//! # Model
//!
//! Nodes every `step_s` over `[t0_s, t1_s]` hold the source's state (position and velocity);
//! between nodes each component is the cubic Hermite polynomial matching both positions and
//! both velocities, and the velocity is its derivative. The position error is
//! ≤ h⁴/384 · |d⁴r/dt⁴|: for the Earth (r ω⁴ ≈ 2.4e-16 m/s⁴ from the orbit, about as much again
//! from the monthly wobble about the Earth–Moon barycentre) that is ≈ 4 m at h = 0.5 day,
//! i.e. far below VSOP87's own tens of km. The unit tests measure it.
//!
//! # Why
//!
//! A VSOP87 state costs hundreds of µs (thousands of series terms, three evaluations); an
//! interpolated one costs well under a µs. Build one table per trajectory span (a 300-day
//! cruise at 0.5-day steps is 600 nodes per body) and hand it to the propagator. The table is
//! immutable, so it is `Send + Sync` and can be shared across threads.

use nalgebra::Vector6;
use rayon::prelude::*;

use super::{Body, Ephemeris, EphemerisError, sun_or_bad_epoch, within_span};

/// An [`Ephemeris`] interpolated from nodes of another one.
#[derive(Debug, Clone)]
pub struct TabulatedEphemeris {
    t0_s: f64,
    step_s: f64,
    t1_s: f64,
    bodies: Vec<(Body, Vec<Vector6<f64>>)>,
}

impl TabulatedEphemeris {
    /// Samples `source` for `bodies` every `step_s` seconds from `t0_s` until the first node at
    /// or after `t1_s` (TDB seconds past J2000). [`Body::Sun`] needs no nodes and is always
    /// available (zero).
    ///
    /// # Errors
    /// Any error of `source` at a node; [`EphemerisError::InvalidTable`] if `t0_s`, `t1_s` or
    /// `step_s` is not finite, `step_s` ≤ 0, or `t1_s` < `t0_s`.
    pub fn new<E: Ephemeris + ?Sized>(
        source: &E,
        bodies: &[Body],
        t0_s: f64,
        t1_s: f64,
        step_s: f64,
    ) -> Result<Self, EphemerisError> {
        let ok = t0_s.is_finite() && t1_s.is_finite() && step_s.is_finite();
        if !ok || step_s <= 0.0 || t1_s < t0_s {
            return Err(EphemerisError::InvalidTable { t0_s, t1_s, step_s });
        }
        // At least two nodes, covering t1_s.
        let intervals = (((t1_s - t0_s) / step_s).ceil().max(1.0)) as usize;
        let mut table = Vec::new();
        for &body in bodies {
            if body == Body::Sun || table.iter().any(|(b, _)| *b == body) {
                continue;
            }
            // Nodes are independent: sampled in parallel (rayon keeps their order, so the
            // table is identical for any thread count).
            let nodes = (0..=intervals)
                .into_par_iter()
                .map(|i| source.state_icrf(body, t0_s + step_s * i as f64))
                .collect::<Result<Vec<_>, _>>()?;
            table.push((body, nodes));
        }
        Ok(Self {
            t0_s,
            step_s,
            t1_s: t0_s + step_s * intervals as f64,
            bodies: table,
        })
    }

    /// Covered span `(start, end)`, TDB seconds past J2000.
    #[must_use]
    pub fn span_s(&self) -> (f64, f64) {
        (self.t0_s, self.t1_s)
    }

    /// Node spacing, s.
    #[must_use]
    pub fn step_s(&self) -> f64 {
        self.step_s
    }
}

impl Ephemeris for TabulatedEphemeris {
    fn state_icrf(&self, body: Body, tdb_s: f64) -> Result<Vector6<f64>, EphemerisError> {
        if let Some(origin) = sun_or_bad_epoch(body, tdb_s)? {
            return Ok(origin);
        }
        let nodes = self
            .bodies
            .iter()
            .find(|(b, _)| *b == body)
            .map(|(_, n)| n)
            .ok_or(EphemerisError::BodyNotAvailable { body })?;
        within_span(body, tdb_s, (self.t0_s, self.t1_s))?;
        let h = self.step_s;
        let x = (tdb_s - self.t0_s) / h;
        let i = (x.floor() as usize).min(nodes.len() - 2);
        let tau = x - i as f64;
        let (a, b) = (&nodes[i], &nodes[i + 1]);
        let t2 = tau * tau;
        let t3 = t2 * tau;
        let (h00, h10, h01, h11) = (
            2.0 * t3 - 3.0 * t2 + 1.0,
            t3 - 2.0 * t2 + tau,
            -2.0 * t3 + 3.0 * t2,
            t3 - t2,
        );
        let (d00, d10, d01, d11) = (
            6.0 * t2 - 6.0 * tau,
            3.0 * t2 - 4.0 * tau + 1.0,
            -6.0 * t2 + 6.0 * tau,
            3.0 * t2 - 2.0 * tau,
        );
        let mut out = Vector6::zeros();
        for k in 0..3 {
            let (p0, v0, p1, v1) = (a[k], a[k + 3], b[k], b[k + 3]);
            out[k] = h00 * p0 + h10 * h * v0 + h01 * p1 + h11 * h * v1;
            out[k + 3] = (d00 * p0 + d01 * p1) / h + d10 * v0 + d11 * v1;
        }
        Ok(out)
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::ephemeris::Vsop87Ephemeris;

    #[test]
    fn interpolation_error_at_half_day_nodes() {
        let src = Vsop87Ephemeris::new();
        let (t0, t1, step) = (2.3e8, 2.3e8 + 60.0 * 86_400.0, 43_200.0);
        let tab = TabulatedEphemeris::new(&src, &[Body::Earth, Body::Mars], t0, t1, step).unwrap();
        let (mut worst_r, mut worst_v): (f64, f64) = (0.0, 0.0);
        for body in [Body::Earth, Body::Mars] {
            for k in 0..200 {
                let t = t0 + (t1 - t0) * (f64::from(k) + 0.37) / 200.0;
                let d = tab.state_icrf(body, t).unwrap() - src.state_icrf(body, t).unwrap();
                worst_r = worst_r.max(d.fixed_rows::<3>(0).norm());
                worst_v = worst_v.max(d.fixed_rows::<3>(3).norm());
            }
        }
        println!("tabulated (0.5 day) vs VSOP87: worst {worst_r:.3} m, {worst_v:.2e} m/s");
        assert!(
            worst_r < 20.0 && worst_v < 1e-3,
            "{worst_r} m, {worst_v} m/s"
        );
        // Nodes are exact.
        let d = tab.state_icrf(Body::Mars, t0 + 3.0 * step).unwrap()
            - src.state_icrf(Body::Mars, t0 + 3.0 * step).unwrap();
        assert!(d.norm() < 1e-6);
    }

    #[test]
    fn span_body_and_sun() {
        let src = Vsop87Ephemeris::new();
        let tab = TabulatedEphemeris::new(&src, &[Body::Earth], 0.0, 1.0e5, 4.0e4).unwrap();
        assert_eq!(tab.span_s(), (0.0, 1.2e5));
        assert!(tab.state_icrf(Body::Earth, 1.2e5).is_ok());
        assert!(matches!(
            tab.state_icrf(Body::Earth, 1.3e5),
            Err(EphemerisError::OutOfRange { .. })
        ));
        assert!(matches!(
            tab.state_icrf(Body::Mars, 1.0),
            Err(EphemerisError::BodyNotAvailable { body: Body::Mars })
        ));
        assert_eq!(tab.state_icrf(Body::Sun, -1e9).unwrap(), Vector6::zeros());
        assert!(matches!(
            TabulatedEphemeris::new(&src, &[Body::Earth], 1.0, 0.0, 1.0),
            Err(EphemerisError::InvalidTable { .. })
        ));
    }
}
