//! Mars as data: every Mars constant of marsnet, in one place, with the source of each value.
//!
//! The analyses reproduce papers that use different constants, so Mars comes in named *sets*
//! ([`MarsConstants`]); a scenario carries the numbers of the set it uses (visible in the
//! resolved `config.toml`), and the code defaults are these constants, never literals.
//!
//! | set ([`MarsConstants::name`]) | μ, km³/s² | R, km | J2 | rotation | used by |
//! |---|---|---|---|---|---|
//! | [`ALBERT_SCHAUB`] `albert-schaub-2022` | 43 050 | 3397.2 | 0.001964 | 1.02595675 d | `target` (`[mars]`), default [`Body`] |
//! | [`INSIGHT_EDL`] `iau2015-edl` | 42 828.37 | 3396.19 | 1.9555e-3 | IAU 2015 W rate | `link` EDL (`[edl.body]`) |
//! | [`NSSDC_ORBITER`] `nssdc-iau2015` | 42 828.37 | 3396.19 | 1960.45e-6 | IAU 2015 W rate | `link` relay orbiter (secular J2) |
//!
//! Single values shared by several models (the IAU 2015 radii and rotation, the Mars system
//! GM, the orbital period) are the `pub const`s below; the sets are built from them.
//!
//! Sources:
//! * Albert & Schaub (2022), Section II, after Vallado, *Fundamentals of Astrodynamics and
//!   Applications*, 4th ed., App. D (the probe-network paper's own constants).
//! * IAU WGCCRE 2015: Archinal et al., *Celest. Mech. Dyn. Astr.* 130:22 (2018), Table 5 (radii)
//!   and Table 2 (prime meridian rate W = 350.891982443297°/day), as in NAIF `pck00011.tpc`.
//! * GM of the Mars system 42 828.37 km³/s²: the value of `20-tcm.md` "Constants" (Mars system,
//!   JPL) and of `30-link.md`; the NASA/NSSDC Mars fact sheet gives 0.042828 × 10⁶ km³/s².
//! * J2 = 1960.45 × 10⁻⁶: NASA/NSSDC Mars fact sheet. J2 = 1.9555e-3: `30-link.md` ("standard
//!   values"; the repository does not record the gravity field it was taken from).
//! * Sidereal orbital period 686.98 d and mean radius 3389.5 km: NASA/NSSDC Mars fact sheet
//!   (the mean radius is also IAU 2015 Table 5).
//!
//! SI units throughout.

use crate::body::Body;
use crate::time::SECONDS_PER_DAY;

/// IAU 2015 Mars equatorial radius, m (Archinal et al. 2018, Table 5; pck00011 `BODY499_RADII`).
pub const IAU2015_EQUATORIAL_RADIUS_M: f64 = 3_396_190.0;

/// IAU 2015 Mars polar radius (mean of north 3373.19 km and south 3379.21 km), m
/// (Archinal et al. 2018, Table 5).
pub const IAU2015_POLAR_RADIUS_M: f64 = 3_376_200.0;

/// Mars mean (volumetric) radius, m (Archinal et al. 2018, Table 5; NSSDC fact sheet).
pub const IAU2015_MEAN_RADIUS_M: f64 = 3_389_500.0;

/// IAU 2015 rate of the Mars prime meridian W (secular part), deg/day (Archinal et al. 2018,
/// Table 2; pck00011 `BODY499_PM`).
pub const IAU2015_ROTATION_DEG_PER_DAY: f64 = 350.891_982_443_297;

/// Sidereal rotation period at the IAU 2015 rate, 360° / W-rate days (= 88 642.66 s), s.
pub const IAU2015_ROTATION_PERIOD_S: f64 = 360.0 / IAU2015_ROTATION_DEG_PER_DAY * SECONDS_PER_DAY;

/// Gravitational parameter of the Mars system, m³/s² (42 828.37 km³/s²; `20-tcm.md`, JPL).
pub const GM_MARS_SYSTEM_M3_S2: f64 = 42_828.37e9;

/// Sidereal orbital period of Mars about the Sun, days (NSSDC fact sheet).
pub const SIDEREAL_ORBIT_PERIOD_DAYS: f64 = 686.98;

/// One named, sourced set of Mars constants for a rotating oblate planet.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MarsConstants {
    /// Short name of the set (kebab-case), e.g. for a report.
    pub name: &'static str,
    /// Where the values come from.
    pub source: &'static str,
    /// Gravitational parameter μ, m³/s².
    pub mu_m3_s2: f64,
    /// Equatorial reference radius (the J2 reference and the sphere of altitudes), m.
    pub radius_m: f64,
    /// Second zonal harmonic J2 (unnormalised), referred to `radius_m`.
    pub j2: f64,
    /// Sidereal rotation period, s.
    pub rotation_period_s: f64,
}

impl MarsConstants {
    /// The set as a [`Body`] (μ, R, J2, rotation).
    pub const fn body(&self) -> Body {
        Body {
            mu_m3_s2: self.mu_m3_s2,
            radius_m: self.radius_m,
            j2: self.j2,
            rotation_period_s: self.rotation_period_s,
        }
    }
}

/// Albert & Schaub (2022), Section II (after Vallado 4th ed., App. D): μ = 4.305e4 km³/s²,
/// R = 3397.2 km, J2 = 0.001964, rotation period 1.02595675 days. The `target` analysis and the
/// default [`Body`].
pub const ALBERT_SCHAUB: MarsConstants = MarsConstants {
    name: "albert-schaub-2022",
    source: "Albert & Schaub (2022) Sec. II, after Vallado 4th ed. App. D",
    mu_m3_s2: 4.305e13,
    radius_m: 3_397_200.0,
    j2: 0.001964,
    rotation_period_s: 1.025_956_75 * SECONDS_PER_DAY,
};

/// The InSight EDL model (`30-link.md`): μ = 42 828.37 km³/s², the IAU 2015 equatorial radius
/// 3396.19 km, J2 = 1.9555e-3, sidereal rotation at the IAU 2015 rate.
pub const INSIGHT_EDL: MarsConstants = MarsConstants {
    name: "iau2015-edl",
    source: "30-link.md: GM 42828.37 km3/s2, IAU 2015 radius and rotation, J2 1.9555e-3",
    mu_m3_s2: GM_MARS_SYSTEM_M3_S2,
    radius_m: IAU2015_EQUATORIAL_RADIUS_M,
    j2: 1.9555e-3,
    rotation_period_s: IAU2015_ROTATION_PERIOD_S,
};

/// The relay orbiter's secular-J2 model: μ = 42 828.37 km³/s², J2 = 1960.45e-6 (NSSDC Mars fact
/// sheet) referred to the IAU 2015 equatorial radius 3396.19 km; IAU 2015 rotation.
pub const NSSDC_ORBITER: MarsConstants = MarsConstants {
    name: "nssdc-iau2015",
    source: "NASA/NSSDC Mars fact sheet GM and J2 1960.45e-6, IAU 2015 radius and rotation",
    mu_m3_s2: GM_MARS_SYSTEM_M3_S2,
    radius_m: IAU2015_EQUATORIAL_RADIUS_M,
    j2: 1960.45e-6,
    rotation_period_s: IAU2015_ROTATION_PERIOD_S,
};

/// Every named set.
pub const SETS: [&MarsConstants; 3] = [&ALBERT_SCHAUB, &INSIGHT_EDL, &NSSDC_ORBITER];

/// The set called `name` ([`MarsConstants::name`]), if any.
pub fn set(name: &str) -> Option<&'static MarsConstants> {
    SETS.iter().copied().find(|s| s.name == name)
}

impl Body {
    /// Mars with the constants of Albert & Schaub (2022), Section II ([`ALBERT_SCHAUB`]).
    pub const fn mars_albert_schaub() -> Self {
        ALBERT_SCHAUB.body()
    }
}

impl Default for Body {
    /// [`ALBERT_SCHAUB`].
    fn default() -> Self {
        Self::mars_albert_schaub()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sets_have_distinct_names_and_physical_values() {
        for (i, s) in SETS.iter().enumerate() {
            assert_eq!(set(s.name), Some(*s));
            assert!(SETS[..i].iter().all(|t| t.name != s.name), "{}", s.name);
            assert!(s.body().validate().is_ok(), "{}", s.name);
        }
        assert_eq!(set("no-such-set"), None);
    }

    /// The values the analyses have always used (their outputs are pinned to these bits).
    #[test]
    fn values_as_published() {
        assert_eq!(ALBERT_SCHAUB.rotation_period_s, 1.025_956_75 * 86_400.0);
        assert_eq!(INSIGHT_EDL.mu_m3_s2, 42_828.37e9);
        assert_eq!(
            INSIGHT_EDL.rotation_period_s,
            360.0 / 350.891_982_443_297 * 86_400.0
        );
        assert!((INSIGHT_EDL.rotation_period_s - 88_642.66).abs() < 0.01);
        assert_eq!(NSSDC_ORBITER.j2, 1.96045e-3);
    }
}
