//! Adaptive explicit Runge–Kutta integration with dense output and event location.
//!
//! The integrator is the Dormand–Prince 5(4) pair ([`tableau`]) with the step-size controller of
//! Hairer, Nørsett & Wanner (*Solving ODEs I*, §II.4, Eq. 4.13 with the PI stabilisation of
//! §IV.2): the local error estimate of a step of size h is
//!
//! ```text
//!   err = sqrt( (1/N) Σ_i ( e_i / (atol_i + rtol · max(|y0_i|, |y1_i|)) )² ),
//!   e   = h Σ_j (b_j − b̂_j) k_j,
//! ```
//!
//! a step is accepted when err ≤ 1, and the next step is
//! `h · clamp(safety · err^(−α) · err_prev^β, fac_min, fac_max)` with α = 0.2 − 0.75 β, β = 0.04.
//! Time may run forward or backward (the sign of `t_end − t0`).
//!
//! Between accepted steps the solution is available as a 4th-order continuous extension
//! ([`DenseSegment`]). Events g(t, y) = 0 are detected by a sign change over a step and located
//! on the dense output with the Illinois (modified regula falsi) method to a time tolerance
//! (default 1 µs, well inside the 1 ms requirement). A terminal event ends the integration with
//! the state interpolated at the event.
//!
//! Nothing is allocated per step: stages are fixed-size `nalgebra` vectors on the stack. The
//! only allocation is the (usually empty) list of event hits, and whatever an observer does.

pub mod tableau;

mod dopri5;
mod events;

pub use dopri5::{DenseSegment, IntegrationError, OptionName, Options, Solution, integrate};
pub use events::{Direction, Event, EventHit};

use nalgebra::SVector;

/// A first-order system of ordinary differential equations y' = f(t, y) of fixed dimension N.
pub trait OdeSystem<const N: usize> {
    /// The model's own error (e.g. an atmosphere lookup out of range).
    type Error: std::error::Error + Send + Sync + 'static;

    /// The derivative f(t, y).
    fn derivative(&self, t: f64, y: &SVector<f64, N>) -> Result<SVector<f64, N>, Self::Error>;
}

#[cfg(test)]
mod tests;
