//! Landing targets relative to the central landing site.
//!
//! A target is given as downrange/crossrange distances (d, c) or as an angular offset (δ along
//! direction α from downrange). Downrange is the azimuth A at the central site: by default the
//! nominal entry heading ψ0 (Albert & Schaub, Section V: "the downrange direction projected onto
//! the surface"; this reproduces the paper), or optionally the azimuth of the central
//! trajectory's planet-relative ground track at impact. Crossrange is positive to the **left**
//! of downrange (azimuth A − 90°).
//!
//! Two placements:
//!
//! * **Distances** (the network, Table 2) are placed polar on the sphere: the target lies at
//!   central angle δ = √(d² + c²)/R from the centre along azimuth A − β, with β = atan2(c, d) the
//!   direction measured from downrange toward the left (so pair B at (14.823, 14.823) km is
//!   "offset in a direction 45° from the downrange vector", as in the paper), and the downrange
//!   and crossrange values are distances along the surface.
//! * **Angular offsets** (Figs. 3–4) are placed in the local tangent plane of the landing
//!   coordinates: an offset δ along direction α from downrange is Δφ = δ cos(A − α),
//!   Δθ = δ sin(A − α)/cos φ0. This is linear in δ — the paper notes that in Fig. 4 the required
//!   |V_j| "increase\[s\] exactly linearly and the jettison directions are constant", which holds
//!   only for targets on a straight line in (θ, φ) — and equals the polar placement to first
//!   order in δ.
//!
//! Offsets in landing coordinates are Δx = (Δθ, Δφ) = (Δlon, Δlat), longitude difference
//! wrapped to (−π, π].

use marsnet_dynamics::sphere::{LatLon, azimuth_rad, central_angle_rad, destination, wrap_pi};
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

/// How the downrange azimuth at the central site is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DownrangeAxis {
    /// The nominal entry heading ψ0 (the paper's convention).
    EntryHeading,
    /// The planet-relative ground-track azimuth of the central trajectory at impact.
    GroundTrack,
}

/// The central landing site and its downrange axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DownrangeFrame {
    /// Central landing site.
    pub center: LatLon,
    /// Downrange azimuth from north, clockwise, rad.
    pub azimuth_rad: f64,
    /// Sphere radius for distances, m.
    pub radius_m: f64,
}

impl DownrangeFrame {
    /// The site at angular offset `angle_rad` along direction `alpha_rad` from downrange
    /// (positive toward the left, i.e. counter-clockwise seen from above).
    pub fn at_angle(&self, alpha_rad: f64, angle_rad: f64) -> LatLon {
        destination(self.center, self.azimuth_rad - alpha_rad, angle_rad)
    }

    /// The site at angular offset `angle_rad` along direction `alpha_rad` from downrange,
    /// placed linearly in the local tangent plane of (θ, φ) (see the module docs).
    pub fn at_angle_linear(&self, alpha_rad: f64, angle_rad: f64) -> LatLon {
        let az = self.azimuth_rad - alpha_rad;
        self.site_at_offset(&Vector2::new(
            angle_rad * az.sin() / self.center.lat_rad.cos(),
            angle_rad * az.cos(),
        ))
    }

    /// The site at downrange `d_m` and crossrange `c_m` (positive left).
    pub fn at_distances(&self, d_m: f64, c_m: f64) -> LatLon {
        self.at_angle(c_m.atan2(d_m), d_m.hypot(c_m) / self.radius_m)
    }

    /// Downrange and crossrange distances (polar inverse of [`Self::at_distances`]), m.
    pub fn distances_of(&self, p: LatLon) -> (f64, f64) {
        let ang = central_angle_rad(self.center, p);
        if ang == 0.0 {
            return (0.0, 0.0);
        }
        let beta = self.azimuth_rad - azimuth_rad(self.center, p);
        let r = ang * self.radius_m;
        (r * beta.cos(), r * beta.sin())
    }

    /// Landing-coordinate offset Δx = (Δθ, Δφ) of `p` from the centre, rad.
    pub fn offset_of(&self, p: LatLon) -> Vector2<f64> {
        Vector2::new(
            wrap_pi(p.lon_rad - self.center.lon_rad),
            p.lat_rad - self.center.lat_rad,
        )
    }

    /// The site at landing-coordinate offset Δx from the centre.
    pub fn site_at_offset(&self, dx: &Vector2<f64>) -> LatLon {
        LatLon {
            lat_rad: self.center.lat_rad + dx.y,
            lon_rad: self.center.lon_rad + dx.x,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame() -> DownrangeFrame {
        DownrangeFrame {
            center: LatLon::from_deg(9.19, 161.62),
            azimuth_rad: 80f64.to_radians(),
            radius_m: 3_397_200.0,
        }
    }

    #[test]
    fn distances_round_trip_and_left_is_positive() {
        let f = frame();
        for (d, c) in [
            (59_292.0, 0.0),
            (14_823.0, 14_823.0),
            (14_823.0, -8_558.0),
            (-3000.0, 500.0),
        ] {
            let p = f.at_distances(d, c);
            let (d2, c2) = f.distances_of(p);
            assert!(
                (d - d2).abs() < 1e-6 && (c - c2).abs() < 1e-6,
                "({d}, {c}) -> ({d2}, {c2})"
            );
        }
        // Heading 80° (east-ish): left of downrange is north-ish, so +crossrange raises latitude.
        let p = f.at_distances(0.0, 10_000.0);
        assert!(
            p.lat_rad > f.center.lat_rad,
            "left of an eastward track must be north"
        );
        // Pair A at 1° downrange: 59.292 km = R·1°.
        let a = f.at_distances(59_292.0, 0.0);
        let ang = central_angle_rad(f.center, a).to_degrees();
        assert!((ang - 1.0).abs() < 1e-4, "expected 1 deg got {ang}");
    }

    #[test]
    fn linear_placement_is_linear_and_matches_polar_to_first_order() {
        let f = frame();
        for alpha in [0.0_f64, 90.0, 200.0] {
            let a = alpha.to_radians();
            let o1 = f.offset_of(f.at_angle_linear(a, 0.01));
            let o3 = f.offset_of(f.at_angle_linear(a, 0.03));
            assert!((o3 - o1 * 3.0).norm() < 1e-15, "not linear at {alpha}");
            let tiny = 1e-5;
            let p = f.at_angle_linear(a, tiny);
            let q = f.at_angle(a, tiny);
            let d = central_angle_rad(p, q);
            assert!(d < 1e-9 * tiny * 1e3, "first-order mismatch {d} at {alpha}");
        }
    }
}
