//! Launch-vehicle probability of command shutdown (PCS): the injection velocity deficit of an
//! upper stage that depletes before its commanded cutoff (Raofi 2007, "Injection covariance
//! matrices" and Table 9: "ΔV Probability Estimates for Different PCS Levels").
//!
//! # Model (a documented stand-in)
//!
//! The paper's injection covariance matrices describe a commanded shutdown (PCS 100 %: the FOM);
//! with probability 1 − PCS the second stage depletes first and the injection falls short by a
//! velocity deficit read from the launch provider's deficit tables, which are not public. The
//! stand-in derives the deficit from the same premise that defines PCS: the stage's ΔV
//! capability C is Gaussian about its mean with σ_C (`injection.capability_sigma_m_s`), and the
//! propellant is loaded so that P(C ≥ required) = PCS, i.e. the requirement sits
//! z_P = Φ⁻¹(PCS) standard deviations below the mean capability. With Z = (C − mean)/σ_C a
//! sample depletes when Z < −z_P, and then falls short by
//!
//! > Δv_p = σ_C (−z_P − Z),  drawn as Z = Φ⁻¹(u) for u < 1 − PCS (−z_P = Φ⁻¹(1 − PCS))
//!
//! with u ~ U(0, 1) from the sample's own launch-vehicle stream (`TrialStream::substream(seed,
//! sample, 1)`), so the ICM, OD and execution draws of every sample stay the same for every
//! PCS (common random numbers across a PCS trade). Lower PCS makes depletion both more likely
//! and, on average, deeper (E[Δv_p | depletion] = σ_C (φ(z_P)/(1 − PCS) − z_P): 0.30 σ_C at
//! 99.7 %, 0.42 σ_C at 95 %).
//!
//! # Mapping to the trajectory
//!
//! The deficit is a shortfall of the speed at perigee (r_p = R_⊕ + `injection.perigee_altitude_km`,
//! v_p² = C3 + 2μ_⊕/r_p). Energy ε = v²/2 − μ_⊕/r is what the shortfall changes
//! (δε = v_p δv_p), so at the pseudo-injection state of the nominal (Earth-relative speed
//! v_s, [`crate::nominal`]) the same energy change is a speed change δv_s = (v_p/v_s) δv_p along
//! the Earth-relative velocity (≈ 2.2 for PHX Open). The deviation at the B-plane evaluation
//! epoch is δX = −Φ(t_eval, t0)[:, v] v̂_s (v_p/v_s) Δv_p, added to the ICM deviation; TCM-1 and
//! the later TCMs correct it like any injection error. Left out: the turn of the departure
//! asymptote that a lower perigee speed also causes (it depends on the parking-orbit geometry,
//! which no scenario describes).

use nalgebra::{Vector3, Vector6};

use marsnet_stats::normal_quantile;

use crate::design::TcmDesign;
use crate::scenario::InjectionConfig;

/// Equatorial radius of the Earth, m (WGS-84), for the perigee radius.
pub const EARTH_RADIUS_M: f64 = 6_378_137.0;

/// The sub-stream source of a sample's launch-vehicle draw.
pub const SHUTDOWN_SOURCE: u32 = 1;

/// The smallest uniform used for the deficit draw (keeps Φ⁻¹(u) finite: Z ≥ −8.2).
const U_FLOOR: f64 = f64::EPSILON / 2.0;

/// The command-shutdown model of one scenario and design (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shutdown {
    /// 1 − PCS.
    pub depletion_probability: f64,
    /// σ_C, m/s.
    pub capability_sigma_m_s: f64,
    /// −z_P = Φ⁻¹(1 − PCS), the capability (in σ_C from the mean) that just meets the requirement.
    z_required: f64,
    /// v_p / v_s, the perigee-to-start speed-change ratio.
    pub start_per_perigee: f64,
    /// δX at t_eval per m/s of perigee deficit.
    pub dx_per_m_s: Vector6<f64>,
}

impl Shutdown {
    /// The model of `inj` on the design `d` (μ_⊕ in m³/s²); `None` at PCS 100 % or σ_C = 0 (no
    /// deficit is ever drawn) or a start state at rest relative to the Earth.
    pub fn new(inj: &InjectionConfig, d: &TcmDesign, mu_earth_m3_s2: f64) -> Option<Self> {
        let depletion = 1.0 - inj.pcs;
        if depletion <= 0.0 || inj.capability_sigma_m_s <= 0.0 {
            return None;
        }
        let v_rel: Vector3<f64> = d.start_earth_relative.fixed_rows::<3>(3).into_owned();
        let v_s = v_rel.norm();
        if v_s <= 0.0 {
            return None;
        }
        let r_p = EARTH_RADIUS_M + inj.perigee_altitude_km * 1e3;
        let v_p = (d.c3_m2_s2 + 2.0 * mu_earth_m3_s2 / r_p).sqrt();
        let ratio = v_p / v_s;
        let phi_v = d.phi_eval_start.fixed_view::<6, 3>(0, 3);
        Some(Self {
            depletion_probability: depletion,
            capability_sigma_m_s: inj.capability_sigma_m_s,
            z_required: normal_quantile(depletion),
            start_per_perigee: ratio,
            dx_per_m_s: -(phi_v * (v_rel / v_s)) * ratio,
        })
    }

    /// The perigee velocity deficit for the sample's uniform `u` in [0, 1), m/s (0 when the stage
    /// shuts down on command, u ≥ 1 − PCS).
    pub fn deficit_m_s(&self, u: f64) -> f64 {
        if u >= self.depletion_probability {
            return 0.0;
        }
        let z = normal_quantile(u.max(U_FLOOR));
        (self.capability_sigma_m_s * (self.z_required - z)).max(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model(pcs: f64, sigma: f64) -> Shutdown {
        Shutdown {
            depletion_probability: 1.0 - pcs,
            capability_sigma_m_s: sigma,
            z_required: normal_quantile(1.0 - pcs),
            start_per_perigee: 1.0,
            dx_per_m_s: Vector6::zeros(),
        }
    }

    /// Truth: the truncated-normal tail. With u uniform, the deficit is zero with probability
    /// PCS, and given depletion its mean is σ (φ(z_P)/(1 − PCS) − z_P) (the mean excess of a
    /// standard normal beyond z_P), checked by a midpoint rule over u ∈ (0, 1 − PCS).
    #[test]
    fn deficit_is_the_gaussian_capability_tail_mean_excess_analytic() {
        for pcs in [0.997, 0.99, 0.95] {
            let m = model(pcs, 10.0);
            assert_eq!(m.deficit_m_s(1.0 - pcs), 0.0);
            assert_eq!(m.deficit_m_s(0.5), 0.0);
            let n = 200_000;
            let q = 1.0 - pcs;
            let mean = (0..n)
                .map(|k| m.deficit_m_s((k as f64 + 0.5) / n as f64 * q))
                .sum::<f64>()
                / n as f64;
            let z = normal_quantile(pcs);
            let phi = (-0.5 * z * z).exp() / (2.0 * std::f64::consts::PI).sqrt();
            let want = 10.0 * (phi / q - z);
            println!(
                "PCS {pcs}: mean deficit given depletion expected {want:.6} m/s, got {mean:.6}"
            );
            assert!((mean - want).abs() < 2e-3 * want, "{mean} vs {want}");
            assert!(m.deficit_m_s(0.0).is_finite() && m.deficit_m_s(0.0) < 10.0 * (8.3 - z));
        }
    }
}
