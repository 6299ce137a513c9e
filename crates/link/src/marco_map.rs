//! The flyby (MarCO) B-plane target map (Wallace et al. Fig. 7) and the best targets north and
//! south of the lander's approach plane.
//!
//! # Model (the paper's "simplified link budget")
//!
//! For each B-plane target (B·R, B·T) of a grid, at the flyby's periapsis epoch, the flyby
//! hyperbola ([`crate::relay::flyby_geometry`], receive boresight re-pointed at the nominal
//! lander at the reference time) is evaluated against the *nominal* lander over the 8 kb/s
//! relay window [relay start, touchdown + after-touchdown] every `marco_map.step_s`; the map
//! value is the minimum margin. The lander gain is conservative, as the paper describes:
//!
//! * with the WPA, the roll is unknown: G(cone) = the `clock_percentile` (10 %) value of the
//!   WPA gain over clock at that cone (the paper's "10 % low value of the InSight antenna gain
//!   for the given cone angle");
//! * under the parachute (deploy to lander separation), with wrist motion up to the amplitude
//!   A: the worst of that over cones within ±A of the nominal cone;
//! * with the helix: the helix gain at the cone (its 10 % clock value if not axisymmetric).
//!
//! The conservative gain is tabulated every 0.25° of cone (clock sampled every 1°) once per
//! map. Inside the plasma window the link is lost for every target, so the window is left out
//! of the minimum (no target can change it). A target with any occultation in the relay window
//! has no minimum margin (`None`, plotted as no coverage).
//!
//! **North and south**: the lander's own approach (same v∞) has a B vector B_L; its plane is
//! the line along B_L in the B-plane. A target is north when its component along the in-plane
//! normal of B_L that points to the Mars north pole is positive (with R̂ = Ŝ × T̂ pointing south
//! of the equator, north is the side with smaller B·R for B_L ∥ T̂). The best target of each
//! side is its grid node with the largest minimum margin.

use marsnet_linkbudget::assets::flyby::Flyby;
use marsnet_linkbudget::pattern::GainPattern;
use rayon::prelude::*;
use serde::Serialize;

use crate::edl::Antenna;
use crate::relay::{
    Epoch, LanderApproach, RelayAsset, RelayError, Transmitter, flyby_geometry, occulting_spheroid,
};
use crate::scenario::{FlybyConfig, MarcoMapConfig, TimelineConfig};
use crate::track::{LanderState, LanderTrack};
use marsnet_linkbudget::budget::PlasmaWindow;
use marsnet_linkbudget::visibility::occulted_by_ellipsoid;

/// Cone step of the conservative gain tables, deg.
const CONE_STEP_DEG: f64 = 0.25;

/// A best target.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BestTarget {
    /// "north" or "south" of the lander's approach plane.
    pub name: String,
    /// B·R, km.
    pub b_r_km: f64,
    /// B·T, km.
    pub b_t_km: f64,
    /// Minimum margin over the relay window, dB.
    pub min_margin_db: f64,
}

/// The target map.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MarcoMap {
    /// The flyby whose receiver and periapsis epoch the map uses.
    pub flyby: String,
    /// Periapsis epoch, s after entry.
    pub periapsis_after_entry_s: f64,
    /// B·R axis, km.
    pub b_r_km: Vec<f64>,
    /// B·T axis, km.
    pub b_t_km: Vec<f64>,
    /// Minimum margin per node, row-major over (B·R, B·T); `None`: occulted in the window.
    pub min_margin_db: Vec<Option<f64>>,
    /// The lander's own B·R, B·T, km.
    pub lander_b_km: (f64, f64),
    /// Best targets north and south.
    pub best: Vec<BestTarget>,
}

/// Conservative transmit gain tables over cone (module docs).
#[derive(Debug, Clone)]
pub struct ConservativeGain {
    wpa: Vec<f64>,
    wpa_wrist: Vec<f64>,
    helix: Vec<f64>,
}

/// The `p`-th percentile (0..100, nearest rank on sorted samples) of the gain over clock.
fn clock_percentile(pattern: &GainPattern, cone_deg: f64, p: f64) -> f64 {
    let mut g: Vec<f64> = (0..360)
        .map(|c| pattern.gain_dbic(cone_deg, c as f64))
        .collect();
    g.sort_by(f64::total_cmp);
    let k = ((p / 100.0) * (g.len() - 1) as f64).round() as usize;
    g[k.min(g.len() - 1)]
}

impl ConservativeGain {
    /// The tables for `tx` with clock percentile `p` and wrist amplitude `wrist_deg`.
    pub fn new(tx: &Transmitter, p: f64, wrist_deg: f64) -> Self {
        let n = (180.0 / CONE_STEP_DEG).round() as usize + 1;
        let cone = |i: usize| i as f64 * CONE_STEP_DEG;
        let wpa: Vec<f64> = (0..n)
            .map(|i| clock_percentile(&tx.wpa, cone(i), p))
            .collect();
        let w = (wrist_deg.abs() / CONE_STEP_DEG).round() as usize;
        let wpa_wrist = (0..n)
            .map(|i| {
                let lo = i.saturating_sub(w);
                let hi = (i + w).min(n - 1);
                wpa[lo..=hi].iter().copied().fold(f64::INFINITY, f64::min)
            })
            .collect();
        let helix = (0..n)
            .map(|i| {
                if tx.helix.is_axisymmetric() {
                    tx.helix.gain_dbic(cone(i), 0.0)
                } else {
                    clock_percentile(&tx.helix, cone(i), p)
                }
            })
            .collect();
        Self {
            wpa,
            wpa_wrist,
            helix,
        }
    }

    /// Gain (dBic) at `cone_deg` for the antenna and phase (linear between table nodes).
    pub fn gain(&self, antenna: Antenna, under_chute: bool, cone_deg: f64) -> f64 {
        let t = match (antenna, under_chute) {
            (Antenna::LanderHelix, _) => &self.helix,
            (Antenna::BackshellWpa, true) => &self.wpa_wrist,
            (Antenna::BackshellWpa, false) => &self.wpa,
        };
        let x = (cone_deg / CONE_STEP_DEG).clamp(0.0, (t.len() - 1) as f64);
        let i = (x.floor() as usize).min(t.len() - 2);
        let f = x - i as f64;
        t[i] * (1.0 - f) + t[i + 1] * f
    }
}

/// Minimum margin over the lander states `lander` for the flyby asset `asset`, with the
/// conservative gain (module docs); `None` if occulted at any time.
fn min_margin(
    asset: &RelayAsset,
    gains: &ConservativeGain,
    ep: Epoch<'_>,
    lander: &[(LanderState, bool)],
    plasma: &PlasmaWindow,
) -> Option<f64> {
    let mut worst = f64::INFINITY;
    for (l, chute) in lander {
        if plasma.attenuation_db > 0.0 && (plasma.start_s..=plasma.end_s).contains(&l.t_s) {
            continue;
        }
        let p = asset.point_at(ep, l.t_s).ok()?;
        let (a, c) = occulting_spheroid(&l.r_fixed_m);
        if occulted_by_ellipsoid(&l.r_fixed_m, &p.r_fixed_m, a, c) {
            return None;
        }
        let los = p.r_fixed_m - l.r_fixed_m;
        let cone = l.boresight.angle(&los).to_degrees();
        let back = -los;
        let rx_cone = p.rx_boresight.angle(&back).to_degrees();
        let g_tx = gains.gain(l.antenna, *chute, cone);
        let g_rx = asset.rx_pattern.gain_dbic(rx_cone, 0.0);
        let mut params = asset.params.clone();
        params.plasma = None;
        let m = params.evaluate(los.norm(), g_tx, g_rx, l.t_s).margin_db;
        worst = worst.min(m);
    }
    Some(worst)
}

/// The target map (module docs).
///
/// # Errors
/// The track; the flyby geometry of a node is skipped (no margin) if its conic fails.
#[allow(clippy::too_many_arguments)]
pub fn marco_map(
    cfg: &MarcoMapConfig,
    flyby_cfg: &FlybyConfig,
    template: &RelayAsset,
    tx: &Transmitter,
    ep: Epoch<'_>,
    track: &LanderTrack,
    timeline: &TimelineConfig,
    approach: &LanderApproach,
    plasma: &PlasmaWindow,
) -> Result<MarcoMap, RelayError> {
    let ev = track.edl.events;
    let gains = ConservativeGain::new(
        tx,
        cfg.clock_percentile,
        if cfg.wrist_worst_case {
            track.edl.config.attitude.wrist_amplitude_deg
        } else {
            0.0
        },
    );
    let end = ev.touchdown_s + timeline.after_touchdown_s;
    let n_t = ((end - timeline.relay_start_s) / cfg.step_s).floor() as usize;
    let lander: Vec<(LanderState, bool)> = (0..=n_t)
        .map(|k| {
            let t = (timeline.relay_start_s + cfg.step_s * k as f64).min(end);
            let chute = t >= ev.parachute_s && t < ev.lander_separation_s;
            track.state_at(t).map(|s| (s, chute))
        })
        .collect::<Result<_, _>>()?;
    let np = cfg.points;
    let axis = |lo: f64, hi: f64| -> Vec<f64> {
        (0..np)
            .map(|i| lo + (hi - lo) * i as f64 / (np - 1) as f64)
            .collect()
    };
    let b_r = axis(cfg.b_r_min_km, cfg.b_r_max_km);
    let b_t = axis(cfg.b_t_min_km, cfg.b_t_max_km);
    let periapsis_tdb = ep.entry_tdb_s + flyby_cfg.periapsis_after_entry_s;
    let nodes: Vec<(f64, f64)> = b_r
        .iter()
        .flat_map(|&r| b_t.iter().map(move |&t| (r, t)))
        .collect();
    let values: Vec<Option<f64>> = nodes
        .par_iter()
        .map(|&(r, t)| {
            let flyby = Flyby {
                vinf_icrf_m_s: approach.vinf_icrf_m_s,
                b_r_m: r * 1e3,
                b_t_m: t * 1e3,
                periapsis_tdb_s: periapsis_tdb,
                mu_m3_s2: track.edl.config.body.mu_m3_s2,
            };
            let geometry = flyby_geometry(
                &template.name,
                flyby,
                ep,
                track,
                flyby_cfg.boresight_reference_s,
            )
            .ok()?;
            let asset = RelayAsset {
                geometry,
                ..template.clone()
            };
            min_margin(&asset, &gains, ep, &lander, plasma)
        })
        .collect();

    let (lr, lt) = (approach.b_r_m / 1e3, approach.b_t_m / 1e3);
    let bl = lr.hypot(lt);
    // In-plane normal of B_L in (T, R) coordinates, signed toward north (negative R).
    let (mut nt, mut nr) = (-lr / bl, lt / bl);
    if nr > 0.0 {
        nt = -nt;
        nr = -nr;
    }
    let mut best: Vec<BestTarget> = Vec::new();
    for (name, north) in [("north", true), ("south", false)] {
        let pick = nodes
            .iter()
            .zip(&values)
            .filter(|((r, t), _)| ((t * nt + r * nr) > 0.0) == north)
            .filter_map(|(n, v)| v.map(|v| (n, v)))
            .max_by(|a, b| a.1.total_cmp(&b.1));
        if let Some(((r, t), v)) = pick {
            best.push(BestTarget {
                name: name.into(),
                b_r_km: *r,
                b_t_km: *t,
                min_margin_db: v,
            });
        }
    }
    Ok(MarcoMap {
        flyby: template.name.clone(),
        periapsis_after_entry_s: flyby_cfg.periapsis_after_entry_s,
        b_r_km: b_r,
        b_t_km: b_t,
        min_margin_db: values,
        lander_b_km: (lr, lt),
        best,
    })
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    fn tx() -> Transmitter {
        let sc = crate::scenario::LinkScenario::default();
        Transmitter::from_scenario(&sc).unwrap()
    }

    /// The conservative WPA gain at the mismatch cone (45°) is the 10 % clock value: with the
    /// stand-in's three lows (0°, 120°, 240°, FWHM 15°) about 10 % of the clock circle is
    /// within ~±6° of a low, so the 10 % value lies between the deepest null (−12.4 dBic) and
    /// the unperturbed +2.90 dBic (configs/antennas/README.md; truth: the pattern's own
    /// samples, sorted by hand here).
    #[test]
    fn percentile_between_null_and_lobe() {
        let t = tx();
        let g = ConservativeGain::new(&t, 10.0, 0.0);
        let v = g.gain(Antenna::BackshellWpa, false, 45.0);
        let mut s: Vec<f64> = (0..360).map(|c| t.wpa.gain_dbic(45.0, c as f64)).collect();
        s.sort_by(f64::total_cmp);
        println!(
            "10 % at 45 deg: expected {:.3} (sorted sample 36 of 360), got {v:.3}",
            s[36]
        );
        assert!((v - s[36]).abs() < 1e-9);
        assert!(v > -12.5 && v < 2.9);
    }

    /// The wrist table is the running minimum over ±A (truth: brute force over the table).
    #[test]
    fn wrist_table_is_running_minimum() {
        let t = tx();
        let g0 = ConservativeGain::new(&t, 10.0, 0.0);
        let g = ConservativeGain::new(&t, 10.0, 11.0);
        for cone in [5.0, 30.0, 60.0, 130.0] {
            let brute = (-44..=44)
                .map(|k| g0.gain(Antenna::BackshellWpa, false, cone + k as f64 * 0.25))
                .fold(f64::INFINITY, f64::min);
            let got = g.gain(Antenna::BackshellWpa, true, cone);
            assert!((got - brute).abs() < 1e-9, "cone {cone}: {got} vs {brute}");
        }
    }
}
