//! Geometry of a set of landing sites: pairwise great-circle distances (Albert & Schaub
//! Section III, Table 1: minimum and maximum distance between any two landing sites).

use marsnet_dynamics::sphere::{LatLon, distance_m};

/// Distance between sites `i` and `j` (i < j), m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairDistance {
    /// First site.
    pub i: usize,
    /// Second site.
    pub j: usize,
    /// Great-circle distance, m.
    pub distance_m: f64,
}

/// All N(N−1)/2 pairwise distances, in the order (0,1), (0,2), …, (N−2,N−1).
pub fn pairwise_distances(sites: &[LatLon], radius_m: f64) -> Vec<PairDistance> {
    let mut out = Vec::with_capacity(sites.len() * sites.len().saturating_sub(1) / 2);
    for i in 0..sites.len() {
        for j in i + 1..sites.len() {
            out.push(PairDistance {
                i,
                j,
                distance_m: distance_m(sites[i], sites[j], radius_m),
            });
        }
    }
    out
}

/// The closest and farthest pairs (`None` for fewer than two sites).
pub fn extreme_pairs(sites: &[LatLon], radius_m: f64) -> Option<(PairDistance, PairDistance)> {
    let d = pairwise_distances(sites, radius_m);
    let min = d
        .iter()
        .copied()
        .min_by(|a, b| a.distance_m.total_cmp(&b.distance_m))?;
    let max = d
        .iter()
        .copied()
        .max_by(|a, b| a.distance_m.total_cmp(&b.distance_m))?;
    Some((min, max))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn analytic_equator_points() {
        let r = 1000.0;
        let s = [
            LatLon::from_deg(0.0, 0.0),
            LatLon::from_deg(0.0, 1.0),
            LatLon::from_deg(0.0, 3.0),
        ];
        let d = pairwise_distances(&s, r);
        assert_eq!(d.len(), 3);
        let (min, max) = extreme_pairs(&s, r).expect("three sites");
        let deg = 1f64.to_radians() * r;
        assert!(
            (min.distance_m - deg).abs() < 1e-9,
            "min: expected {deg} got {}",
            min.distance_m
        );
        assert!(
            (max.distance_m - 3.0 * deg).abs() < 1e-9,
            "max: expected {} got {}",
            3.0 * deg,
            max.distance_m
        );
        assert_eq!((min.i, min.j, max.i, max.j), (0, 1, 0, 2));
    }
}

/// Network error metrics of one delivered network against the nominal one (Albert & Schaub
/// Section VI, Eqs. 9–10).
///
/// * Center error, Eq. 9: ε_c = √((θ̄* − θ̄)² + (φ̄* − φ̄)²) with θ̄, φ̄ the mean longitude and
///   latitude of the N landing sites (radians, as in the paper: longitude differences are not
///   scaled by cos φ), converted to distance by multiplying by R.
/// * Shape error, Eq. 10: ε_s = √(Σ_i (δ*_i − δ_i)²) / N over the d = N(N−1)/2 pairwise
///   great-circle distances δ_i of the actual and δ*_i of the nominal sites.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NetworkErrors {
    /// ε_c, m.
    pub center_error_m: f64,
    /// ε_s, m.
    pub shape_error_m: f64,
    /// Smallest pairwise distance, m.
    pub min_separation_m: f64,
    /// Largest pairwise distance, m.
    pub max_separation_m: f64,
    /// Mean pairwise distance, m.
    pub avg_separation_m: f64,
}

fn mean_lat_lon(sites: &[LatLon]) -> (f64, f64) {
    // Longitudes are unwrapped about the first site so a network straddling ±180° averages
    // correctly.
    let lon0 = sites[0].lon_rad;
    let n = sites.len() as f64;
    let (mut slat, mut slon) = (0.0, 0.0);
    for s in sites {
        slat += s.lat_rad;
        slon += lon0 + marsnet_dynamics::sphere::wrap_pi(s.lon_rad - lon0);
    }
    (slat / n, slon / n)
}

/// Eqs. 9–10 for `actual` against `nominal` (same probe order, at least two sites).
pub fn network_errors(
    nominal: &[LatLon],
    actual: &[LatLon],
    radius_m: f64,
) -> Option<NetworkErrors> {
    if nominal.len() != actual.len() || actual.len() < 2 {
        return None;
    }
    let (lat_n, lon_n) = mean_lat_lon(nominal);
    let (lat_a, lon_a) = mean_lat_lon(actual);
    let dlon = marsnet_dynamics::sphere::wrap_pi(lon_n - lon_a);
    let center = dlon.hypot(lat_n - lat_a) * radius_m;
    let dn = pairwise_distances(nominal, radius_m);
    let da = pairwise_distances(actual, radius_m);
    let ss: f64 = dn
        .iter()
        .zip(&da)
        .map(|(a, b)| (a.distance_m - b.distance_m).powi(2))
        .sum();
    let n = actual.len() as f64;
    let min = da
        .iter()
        .map(|p| p.distance_m)
        .fold(f64::INFINITY, f64::min);
    let max = da.iter().map(|p| p.distance_m).fold(0.0, f64::max);
    let avg = da.iter().map(|p| p.distance_m).sum::<f64>() / da.len() as f64;
    Some(NetworkErrors {
        center_error_m: center,
        shape_error_m: ss.sqrt() / n,
        min_separation_m: min,
        max_separation_m: max,
        avg_separation_m: avg,
    })
}

#[cfg(test)]
mod metric_tests {
    use super::*;

    /// Paper Fig. 7: a shifted copy has ε_s = 0 and ε_c = the shift; a shrunken copy about the
    /// same centre has ε_c = 0.
    #[test]
    fn paper_fig7_shifted_and_shrunken_networks() {
        let r = 3_397_200.0;
        let base = [(0.0, 0.0), (0.0, 1.0), (1.0, 0.0), (1.0, 1.0)];
        let nominal: Vec<LatLon> = base.iter().map(|&(a, b)| LatLon::from_deg(a, b)).collect();
        // Shift in longitude only on the equator band: distances change slightly with latitude
        // on a sphere, so use a pure longitude shift, which preserves every distance exactly.
        let shifted: Vec<LatLon> = base
            .iter()
            .map(|&(a, b)| LatLon::from_deg(a, b + 0.5))
            .collect();
        let e = network_errors(&nominal, &shifted, r).expect("errors");
        let expected = 0.5f64.to_radians() * r;
        assert!(
            (e.center_error_m - expected).abs() < 1e-6,
            "expected {expected} got {}",
            e.center_error_m
        );
        assert!(e.shape_error_m < 1e-6, "expected 0 got {}", e.shape_error_m);
        let shrunk: Vec<LatLon> = base
            .iter()
            .map(|&(a, b)| LatLon::from_deg(0.5 + (a - 0.5) * 0.5, 0.5 + (b - 0.5) * 0.5))
            .collect();
        let e = network_errors(&nominal, &shrunk, r).expect("errors");
        assert!(
            e.center_error_m < 1e-6,
            "expected 0 got {}",
            e.center_error_m
        );
        // ε_s by hand: every distance halves (to first order), so ε_s = √(Σ (δ/2)²)/N.
        let d = pairwise_distances(&nominal, r);
        let hand = (d.iter().map(|p| (p.distance_m * 0.5).powi(2)).sum::<f64>()).sqrt() / 4.0;
        assert!(
            (e.shape_error_m - hand).abs() / hand < 1e-3,
            "expected {hand} got {}",
            e.shape_error_m
        );
    }
}
