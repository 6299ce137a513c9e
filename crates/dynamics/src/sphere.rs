//! Great-circle geometry on a sphere of radius R (landing-site distances of Albert & Schaub).
//!
//! Distance by the haversine formula, d = 2R asin √(sin²(Δφ/2) + cos φ1 cos φ2 sin²(Δλ/2)),
//! which is well conditioned for the short distances of a probe network. Initial azimuth
//! (from north, clockwise) α = atan2(sin Δλ cos φ2, cos φ1 sin φ2 − sin φ1 cos φ2 cos Δλ).
//! Destination from (φ1, λ1) along azimuth α for angular distance δ = d/R:
//! φ2 = asin(sin φ1 cos δ + cos φ1 sin δ cos α),
//! λ2 = λ1 + atan2(sin α sin δ cos φ1, cos δ − sin φ1 sin φ2).
//! All angles in radians.

/// A point on the sphere: latitude and east longitude, radians.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LatLon {
    /// Latitude, rad (north positive).
    pub lat_rad: f64,
    /// East longitude, rad.
    pub lon_rad: f64,
}

impl LatLon {
    /// From degrees.
    pub fn from_deg(lat_deg: f64, lon_deg: f64) -> Self {
        Self {
            lat_rad: lat_deg.to_radians(),
            lon_rad: lon_deg.to_radians(),
        }
    }

    /// Latitude, degrees.
    pub fn lat_deg(&self) -> f64 {
        self.lat_rad.to_degrees()
    }

    /// East longitude, degrees, wrapped to (−180°, 180°].
    pub fn lon_deg(&self) -> f64 {
        wrap_pi(self.lon_rad).to_degrees()
    }
}

/// Wrap an angle to (−π, π].
pub fn wrap_pi(a: f64) -> f64 {
    let w = a.rem_euclid(std::f64::consts::TAU);
    if w > std::f64::consts::PI {
        w - std::f64::consts::TAU
    } else {
        w
    }
}

/// Central angle between two points, rad (haversine).
pub fn central_angle_rad(a: LatLon, b: LatLon) -> f64 {
    let dlat = b.lat_rad - a.lat_rad;
    let dlon = b.lon_rad - a.lon_rad;
    let s =
        (dlat * 0.5).sin().powi(2) + a.lat_rad.cos() * b.lat_rad.cos() * (dlon * 0.5).sin().powi(2);
    2.0 * s.sqrt().min(1.0).asin()
}

/// Great-circle distance on a sphere of radius `radius_m`, m.
pub fn distance_m(a: LatLon, b: LatLon, radius_m: f64) -> f64 {
    central_angle_rad(a, b) * radius_m
}

/// Initial azimuth from `a` toward `b`, rad from north, clockwise, in (−π, π].
pub fn azimuth_rad(a: LatLon, b: LatLon) -> f64 {
    let dlon = b.lon_rad - a.lon_rad;
    (dlon.sin() * b.lat_rad.cos())
        .atan2(a.lat_rad.cos() * b.lat_rad.sin() - a.lat_rad.sin() * b.lat_rad.cos() * dlon.cos())
}

/// The point reached from `a` along azimuth `azimuth_rad` after the central angle `angle_rad`.
pub fn destination(a: LatLon, azimuth_rad: f64, angle_rad: f64) -> LatLon {
    let (sp, cp) = a.lat_rad.sin_cos();
    let (sd, cd) = angle_rad.sin_cos();
    let lat = (sp * cd + cp * sd * azimuth_rad.cos())
        .clamp(-1.0, 1.0)
        .asin();
    let lon = a.lon_rad + (azimuth_rad.sin() * sd * cp).atan2(cd - sp * lat.sin());
    LatLon {
        lat_rad: lat,
        lon_rad: lon,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn analytic_sphere_quarter_meridian_and_equator() {
        let r = crate::mars::ALBERT_SCHAUB.radius_m;
        let d = distance_m(LatLon::from_deg(0.0, 0.0), LatLon::from_deg(90.0, 0.0), r);
        let expected = std::f64::consts::FRAC_PI_2 * r;
        assert!((d - expected).abs() < 1e-6, "expected {expected} got {d}");
        let d = distance_m(LatLon::from_deg(0.0, 10.0), LatLon::from_deg(0.0, 20.0), r);
        let expected = 10f64.to_radians() * r;
        assert!((d - expected).abs() < 1e-6, "expected {expected} got {d}");
    }

    #[test]
    fn analytic_sphere_azimuths_cardinal() {
        let o = LatLon::from_deg(7.5, 151.0);
        let cases = [
            (LatLon::from_deg(8.5, 151.0), 0.0),
            (LatLon::from_deg(6.5, 151.0), 180.0),
        ];
        for (p, exp) in cases {
            let got = azimuth_rad(o, p).to_degrees().rem_euclid(360.0);
            assert!((got - exp).abs() < 1e-9, "expected {exp} got {got}");
        }
        // Due east on the equator.
        let got = azimuth_rad(LatLon::from_deg(0.0, 0.0), LatLon::from_deg(0.0, 1.0)).to_degrees();
        assert!((got - 90.0).abs() < 1e-9, "expected 90 got {got}");
    }

    #[test]
    fn destination_inverts_distance_and_azimuth() {
        let o = LatLon::from_deg(7.5, 151.0);
        for k in 0..16 {
            let az = (k as f64 * 22.5 + 3.0).to_radians();
            let ang = 0.0174 * (1.0 + k as f64 * 0.3);
            let p = destination(o, az, ang);
            let back_ang = central_angle_rad(o, p);
            let back_az = azimuth_rad(o, p);
            assert!(
                (back_ang - ang).abs() < 1e-12,
                "angle: expected {ang} got {back_ang}"
            );
            assert!(
                wrap_pi(back_az - az).abs() < 1e-10,
                "azimuth: expected {az} got {back_az}"
            );
        }
    }
}
