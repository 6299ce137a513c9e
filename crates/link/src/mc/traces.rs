//! Percentile traces of the received power (paper Figs. 11–13).
//!
//! * [`trailing_min`]: the minimum over the previous window, `m_k = min(x_{k−w+1} … x_k)`
//!   (w samples, fewer at the start), in O(n) with a monotone deque.
//! * [`percentile_traces`]: at each grid time, the 1st, 50th and 99th percentiles (Hyndman &
//!   Fan type 7, [`marsnet_stats::percentiles`]) of the cases' trailing minima, and the worst
//!   case = 1st percentile − beard (WPA beard before the median lander separation, helix beard
//!   after). Times where the percentile is "no signal" ([`NO_SIGNAL_DBM`]) are `None`.

use std::collections::VecDeque;

use serde::Serialize;

/// Received power used for "no line of sight" in the traces, dBm (it stands for −∞).
pub const NO_SIGNAL_DBM: f64 = -300.0;

/// Minimum over the trailing window of `window` samples (including the current one).
pub fn trailing_min(x: &[f64], window: usize) -> Vec<f64> {
    let w = window.max(1);
    let mut q: VecDeque<usize> = VecDeque::with_capacity(w + 1);
    let mut out = Vec::with_capacity(x.len());
    for (i, &v) in x.iter().enumerate() {
        while q.back().is_some_and(|&j| x[j] >= v) {
            q.pop_back();
        }
        q.push_back(i);
        while q.front().is_some_and(|&j| j + w <= i) {
            q.pop_front();
        }
        out.push(q.front().map_or(v, |&j| x[j]));
    }
    out
}

/// One asset's traces.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AssetTraces {
    /// Asset.
    pub asset: String,
    /// Threshold, dBm.
    pub threshold_dbm: f64,
    /// 1st percentile, dBm.
    pub p1_dbm: Vec<Option<f64>>,
    /// 50th percentile, dBm.
    pub p50_dbm: Vec<Option<f64>>,
    /// 99th percentile, dBm.
    pub p99_dbm: Vec<Option<f64>>,
    /// 1st percentile minus the beard, dBm.
    pub worst_dbm: Vec<Option<f64>>,
}

/// Percentiles `ps` of `col` with "no signal" ([`NO_SIGNAL_DBM`]) ranked below every signal
/// (it stands for −∞): a percentile whose type-7 rank h = (n − 1) p/100 touches a no-signal
/// order statistic (⌊h⌋ < count of no-signal values, or ⌈h⌉ when interpolating) is `None`;
/// otherwise the type-7 value of the sorted column.
pub fn percentiles_with_no_signal(col: &mut [f64], ps: &[f64]) -> Vec<Option<f64>> {
    col.sort_by(f64::total_cmp);
    let n = col.len();
    let floor = col
        .iter()
        .take_while(|&&v| v <= NO_SIGNAL_DBM + 1.0)
        .count();
    ps.iter()
        .map(|&p| {
            if n == 0 {
                return None;
            }
            let h = (n - 1) as f64 * p / 100.0;
            if (h.floor() as usize) < floor {
                return None;
            }
            marsnet_stats::percentile(col, p).ok()
        })
        .collect()
}

/// Percentile traces of one asset from the cases' trailing minima `series[case][time]`; the
/// beard switches from `beard_wpa_db` to `beard_helix_db` at `switch_s` (times `times_s`).
#[allow(clippy::too_many_arguments)]
pub fn percentile_traces(
    asset: &str,
    threshold_dbm: f64,
    series: &[&[f32]],
    times_s: &[f64],
    switch_s: f64,
    beard_wpa_db: f64,
    beard_helix_db: f64,
) -> AssetTraces {
    let n = times_s.len();
    let mut t = AssetTraces {
        asset: asset.into(),
        threshold_dbm,
        p1_dbm: Vec::with_capacity(n),
        p50_dbm: Vec::with_capacity(n),
        p99_dbm: Vec::with_capacity(n),
        worst_dbm: Vec::with_capacity(n),
    };
    let mut col = Vec::with_capacity(series.len());
    for (k, &ts) in times_s.iter().enumerate() {
        col.clear();
        col.extend(series.iter().map(|s| f64::from(s[k])));
        let p = percentiles_with_no_signal(&mut col, &[1.0, 50.0, 99.0]);
        let (p1, p50, p99) = match p.as_slice() {
            [a, b, c] => (*a, *b, *c),
            _ => (None, None, None),
        };
        let beard = if ts < switch_s {
            beard_wpa_db
        } else {
            beard_helix_db
        };
        t.p1_dbm.push(p1);
        t.p50_dbm.push(p50);
        t.p99_dbm.push(p99);
        t.worst_dbm.push(p1.map(|v| v - beard));
    }
    t
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    /// Trailing minimum on constructed series (truth: brute force over every window).
    #[test]
    fn trailing_min_matches_brute_force() {
        let x: Vec<f64> = (0..200)
            .map(|i| ((i * 37 % 101) as f64 - 50.0) * if i % 7 == 0 { -1.0 } else { 1.0 })
            .collect();
        for w in [1, 2, 10, 11, 250] {
            let got = trailing_min(&x, w);
            for i in 0..x.len() {
                let lo = (i + 1).saturating_sub(w);
                let brute = x[lo..=i].iter().copied().fold(f64::INFINITY, f64::min);
                assert_eq!(got[i], brute, "w {w} i {i}");
            }
        }
        // A single dip of one sample shows for exactly `w` samples.
        let mut y = vec![0.0; 30];
        y[5] = -10.0;
        let m = trailing_min(&y, 10);
        let dipped: Vec<usize> = (0..30).filter(|&i| m[i] < 0.0).collect();
        assert_eq!(dipped, (5..15).collect::<Vec<_>>());
    }

    /// Percentile traces of known distributions: at each time the cases are a permutation of
    /// 0..=100 (type-7 percentiles exactly 1, 50, 99), and normal samples (p1 within 3 standard
    /// errors of μ − 2.326σ).
    #[test]
    fn percentiles_of_known_distributions() {
        let cases: Vec<Vec<f32>> = (0..=100)
            .map(|c| vec![((c * 37) % 101) as f32 - 120.0; 3])
            .collect();
        let refs: Vec<&[f32]> = cases.iter().map(|v| v.as_slice()).collect();
        let t = percentile_traces("x", -125.0, &refs, &[0.0, 1.0, 2.0], 1.5, 5.3, 3.7);
        println!(
            "p1 expected -119 got {:?}; p50 expected -70 got {:?}",
            t.p1_dbm[0], t.p50_dbm[0]
        );
        assert_eq!(t.p1_dbm[0], Some(-119.0));
        assert_eq!(t.p50_dbm[0], Some(-70.0));
        assert_eq!(t.p99_dbm[0], Some(-21.0));
        assert!((t.worst_dbm[0].unwrap() - (-124.3)).abs() < 1e-9);
        assert!((t.worst_dbm[2].unwrap() - (-122.7)).abs() < 1e-9);
        // Normal(−110, 2) from a fixed stream, 20 000 cases.
        let mut s = marsnet_stats::TrialStream::new(7, 0);
        let normal: Vec<Vec<f32>> = (0..20_000)
            .map(|_| vec![s.normal(-110.0, 2.0) as f32])
            .collect();
        let refs: Vec<&[f32]> = normal.iter().map(|v| v.as_slice()).collect();
        let t = percentile_traces("n", -125.0, &refs, &[0.0], 1.0, 0.0, 0.0);
        let expected = -110.0 - 2.0 * 2.326_348;
        // Standard error of the 1 % quantile: √(p(1−p)/n)/φ(z) σ = 0.0703/0.02665·2/√… ≈ 0.053.
        let se = (0.01f64 * 0.99 / 20_000.0).sqrt() / 0.026_652 * 2.0;
        let got = t.p1_dbm[0].unwrap();
        println!("normal p1: expected {expected:.3} +/- {se:.3}, got {got:.3}");
        assert!((got - expected).abs() < 3.0 * se);
        // No signal ranks lowest: with 3 of 10 cases without signal the 1st percentile is
        // None, the median the type-7 median of the rest.
        let mut mixed: Vec<f64> = (0..10)
            .map(|i| {
                if i < 3 {
                    NO_SIGNAL_DBM
                } else {
                    -100.0 - i as f64
                }
            })
            .collect();
        let p = percentiles_with_no_signal(&mut mixed, &[1.0, 22.0, 50.0]);
        println!("mixed: {p:?}");
        assert_eq!(p[0], None);
        assert_eq!(p[1], None); // h = 1.98: touches order statistic 1 (no signal)
        // Sorted: 3 × no signal, −109, −108, −107, … ; h = 4.5 lies between −108 and −107.
        assert_eq!(p[2], Some(-107.5));
        // No signal stays None.
        let none: Vec<Vec<f32>> = (0..10).map(|_| vec![NO_SIGNAL_DBM as f32]).collect();
        let refs: Vec<&[f32]> = none.iter().map(|v| v.as_slice()).collect();
        assert_eq!(
            percentile_traces("o", 0.0, &refs, &[0.0], 1.0, 0.0, 0.0).p50_dbm[0],
            None
        );
    }
}
