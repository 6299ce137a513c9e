//! The independent range-rate truth of the Doppler tests: the one-way light-time range ρ(T) =
//! c (T − t_e(T)) as a function of the reception time T, with t_e solved backwards from
//! positions only, differentiated by a five-point central difference (Δf = −f ρ̇/c).

use marsnet_dynamics::ephemeris::Ephemeris;
use marsnet_link::doppler::{LanderEmitter, receiver_state_helio};
use marsnet_link::relay::RelayAsset;
use marsnet_linkbudget::budget::SPEED_OF_LIGHT_M_S;

/// Emission time t_e (s since entry) of the signal received at `t_rx_s` (s since entry) by
/// `asset`: t_e = T − |r_r(T) − r_t(t_e)|/c by fixed-point iteration, positions only.
pub fn emission_time(
    lander: &LanderEmitter<'_>,
    asset: &RelayAsset,
    eph: &dyn Ephemeris,
    t_rx_s: f64,
) -> f64 {
    let entry = lander.entry_tdb_s();
    let rx = receiver_state_helio(&asset.geometry, eph, entry + t_rx_s)
        .unwrap()
        .r_m;
    let mut t_e = t_rx_s;
    for _ in 0..40 {
        let tx = lander.state_helio(eph, t_e).unwrap().r_m;
        let next = t_rx_s - (rx - tx).norm() / SPEED_OF_LIGHT_M_S;
        let done = (next - t_e).abs() < 1e-13;
        t_e = next;
        if done {
            break;
        }
    }
    t_e
}

/// −f ρ̇(T)/c by the five-point stencil [8 (ρ(T+h) − ρ(T−h)) − (ρ(T+2h) − ρ(T−2h))]/(12 h),
/// exact for a cubic in T (the lander's Hermite pieces; h keeps the stencil inside one).
pub fn fd_shift_hz(
    lander: &LanderEmitter<'_>,
    asset: &RelayAsset,
    eph: &dyn Ephemeris,
    t_rx_s: f64,
    carrier_hz: f64,
) -> f64 {
    let h = 0.2;
    let rho = |dt: f64| {
        let t = t_rx_s + dt;
        SPEED_OF_LIGHT_M_S * (t - emission_time(lander, asset, eph, t))
    };
    let rate = (8.0 * (rho(h) - rho(-h)) - (rho(2.0 * h) - rho(-2.0 * h))) / (12.0 * h);
    -carrier_hz * rate / SPEED_OF_LIGHT_M_S
}
