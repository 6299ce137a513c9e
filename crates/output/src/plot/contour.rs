//! Contour lines of a gridded field by marching squares.
//!
//! The field is sampled at the nodes `(x[i], y[j])` of a rectilinear grid, row-major
//! (`values[j * x.len() + i]`). Each grid square whose four corners have finite values is cut
//! where the level crosses its edges (linear interpolation along the edge); a square with all
//! four edges crossed (a saddle) is resolved by the mean of its corners. Segments are joined
//! through the edge they share, so a contour that closes inside the grid comes back as a closed
//! polyline (first point = last point) and one that leaves the grid or meets missing data ends
//! there.

use std::collections::HashMap;

/// An edge of the node grid: `(horizontal, i, j)`; a horizontal edge joins nodes `(i, j)` and
/// `(i + 1, j)`, a vertical one `(i, j)` and `(i, j + 1)`.
type Edge = (bool, usize, usize);

/// The contour polylines of `values` at `level` (module docs), in data units.
///
/// Nodes with `None` or a non-finite value leave the four squares around them out. Returns no
/// line if the sizes do not match (`values.len() != x.len() * y.len()`), the grid has fewer
/// than 2 × 2 nodes, or `level` is not finite.
pub fn contour_lines(
    x: &[f64],
    y: &[f64],
    values: &[Option<f64>],
    level: f64,
) -> Vec<Vec<(f64, f64)>> {
    let (nx, ny) = (x.len(), y.len());
    if nx < 2 || ny < 2 || values.len() != nx * ny || !level.is_finite() {
        return Vec::new();
    }
    let at = |i: usize, j: usize| values[j * nx + i].filter(|v| v.is_finite());
    let mut segments: Vec<(Edge, Edge)> = Vec::new();
    for j in 0..ny - 1 {
        for i in 0..nx - 1 {
            let (Some(a), Some(b), Some(c), Some(d)) =
                (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1))
            else {
                continue;
            };
            square_segments(i, j, [a, b, c, d], level, &mut segments);
        }
    }
    let point = |(horizontal, i, j): Edge| -> (f64, f64) {
        let (i1, j1) = if horizontal { (i + 1, j) } else { (i, j + 1) };
        let (v0, v1) = (at(i, j).unwrap_or(level), at(i1, j1).unwrap_or(level));
        let t = if v1 == v0 {
            0.5
        } else {
            ((level - v0) / (v1 - v0)).clamp(0.0, 1.0)
        };
        (x[i] + t * (x[i1] - x[i]), y[j] + t * (y[j1] - y[j]))
    };
    join(&segments)
        .into_iter()
        .map(|edges| edges.into_iter().map(point).collect())
        .collect()
}

/// The segments of square `(i, j)` with corner values `[a, b, c, d]` (counter-clockwise from
/// the lower left).
fn square_segments(i: usize, j: usize, v: [f64; 4], level: f64, out: &mut Vec<(Edge, Edge)>) {
    let above = v.map(|x| x >= level);
    // Edges between consecutive corners: bottom (a-b), right (b-c), top (d-c), left (a-d).
    let edges: [Edge; 4] = [
        (true, i, j),
        (false, i + 1, j),
        (true, i, j + 1),
        (false, i, j),
    ];
    let crossed: Vec<usize> = (0..4).filter(|&k| above[k] != above[(k + 1) % 4]).collect();
    match crossed.len() {
        2 => out.push((edges[crossed[0]], edges[crossed[1]])),
        4 => {
            // Saddle: the corners on the other side of the centre get a segment each, across
            // their two edges (corner k lies between edges k − 1 and k).
            let centre_above = v.iter().sum::<f64>() / 4.0 >= level;
            for k in 0..4 {
                if above[k] != centre_above {
                    out.push((edges[(k + 3) % 4], edges[k]));
                }
            }
        }
        _ => {}
    }
}

/// Joins segments sharing an edge into chains of edges.
fn join(segments: &[(Edge, Edge)]) -> Vec<Vec<Edge>> {
    let mut by_edge: HashMap<Edge, Vec<usize>> = HashMap::new();
    for (k, &(p, q)) in segments.iter().enumerate() {
        by_edge.entry(p).or_default().push(k);
        by_edge.entry(q).or_default().push(k);
    }
    let mut used = vec![false; segments.len()];
    // The unused segment at `edge` other than `from`, and its far end.
    let next = |edge: Edge, used: &[bool]| -> Option<(usize, Edge)> {
        by_edge.get(&edge)?.iter().find(|&&k| !used[k]).map(|&k| {
            let (p, q) = segments[k];
            (k, if p == edge { q } else { p })
        })
    };
    let mut chains = Vec::new();
    for start in 0..segments.len() {
        if used[start] {
            continue;
        }
        used[start] = true;
        let (p, q) = segments[start];
        let mut forward = vec![p, q];
        let mut end = q;
        while let Some((k, far)) = next(end, &used) {
            used[k] = true;
            forward.push(far);
            end = far;
        }
        let closed = forward.len() > 2 && forward.last() == forward.first();
        if !closed {
            let mut backward = Vec::new();
            let mut end = p;
            while let Some((k, far)) = next(end, &used) {
                used[k] = true;
                backward.push(far);
                end = far;
            }
            backward.reverse();
            backward.extend(forward);
            forward = backward;
        }
        chains.push(forward);
    }
    chains
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    fn axis(lo: f64, hi: f64, n: usize) -> Vec<f64> {
        (0..n)
            .map(|k| lo + (hi - lo) * k as f64 / (n - 1) as f64)
            .collect()
    }

    fn field(x: &[f64], y: &[f64], f: impl Fn(f64, f64) -> f64) -> Vec<Option<f64>> {
        y.iter()
            .flat_map(|&yy| x.iter().map(move |&xx| (xx, yy)))
            .map(|(xx, yy)| Some(f(xx, yy)))
            .collect()
    }

    /// Shoelace area of a closed polyline.
    fn area(p: &[(f64, f64)]) -> f64 {
        0.5 * p
            .windows(2)
            .map(|w| w[0].0 * w[1].1 - w[1].0 * w[0].1)
            .sum::<f64>()
            .abs()
    }

    /// On the cone r = √(x² + y²) the contour at level L is one closed circle of radius L:
    /// every vertex within the linear-interpolation error (about h² / (8 L) for step h) of
    /// radius L, and the enclosed area within 1 % of π L² (an inscribed polygon of a few dozen
    /// vertices; at L = 1.3 it is 0.75 % short).
    #[test]
    fn cone_contours_are_circles() {
        let x = axis(-10.0, 10.0, 81);
        let y = axis(-10.0, 10.0, 81);
        let h = x[1] - x[0];
        let v = field(&x, &y, f64::hypot);
        for level in [1.3, 2.0, 5.0, 7.5, 9.2] {
            let lines = contour_lines(&x, &y, &v, level);
            assert_eq!(lines.len(), 1, "level {level}: {} lines", lines.len());
            let line = &lines[0];
            assert_eq!(line.first(), line.last(), "level {level} not closed");
            let worst = line
                .iter()
                .map(|&(a, b)| (a.hypot(b) - level).abs())
                .fold(0.0, f64::max);
            println!(
                "level {level}: {} vertices, radius error {worst:.2e}",
                line.len()
            );
            assert!(worst < h * h / level, "level {level}: error {worst}");
            let a = area(line);
            let truth = std::f64::consts::PI * level * level;
            assert!(
                (a / truth - 1.0).abs() < 1e-2,
                "level {level}: area {a} vs {truth}"
            );
        }
        // A level above the field's maximum at the corners (10√2) has no contour; one between
        // the edge (10) and the corner leaves the grid: four open arcs, one per corner.
        assert!(contour_lines(&x, &y, &v, 15.0).is_empty());
        let arcs = contour_lines(&x, &y, &v, 12.0);
        assert_eq!(arcs.len(), 4);
        assert!(arcs.iter().all(|l| l.first() != l.last()));
    }

    /// Missing nodes cut the contour: a circle through a missing node opens into one arc.
    #[test]
    fn missing_values_break_lines() {
        let x = axis(-5.0, 5.0, 41);
        let y = axis(-5.0, 5.0, 41);
        let mut v = field(&x, &y, f64::hypot);
        // The node (3, 0) lies on the circle of radius 3.
        let i = x.iter().position(|&a| (a - 3.0).abs() < 1e-9).unwrap();
        let j = y.iter().position(|&b| b.abs() < 1e-9).unwrap();
        v[j * x.len() + i] = None;
        let lines = contour_lines(&x, &y, &v, 3.0);
        assert_eq!(lines.len(), 1);
        assert_ne!(lines[0].first(), lines[0].last());
        // No line for mismatched sizes or a non-finite level.
        assert!(contour_lines(&x, &y[1..], &v, 3.0).is_empty());
        assert!(contour_lines(&x, &y, &v, f64::NAN).is_empty());
    }

    /// A saddle square (corners 1, 0, 1, 0 counter-clockwise from the lower left) is split by
    /// the centre value 0.5: at level 0.5 the centre counts as high, so the two low corners are
    /// cut off; at 0.6 it is low and the two high corners are.
    #[test]
    fn saddle_is_resolved_by_the_centre() {
        let (x, y) = ([0.0, 1.0], [0.0, 1.0]);
        let v = [Some(1.0), Some(0.0), Some(0.0), Some(1.0)];
        let mut low = contour_lines(&x, &y, &v, 0.5);
        low.sort_by(|a, b| (a[0].1 + a[1].1).total_cmp(&(b[0].1 + b[1].1)));
        assert_eq!(low.len(), 2);
        // Around the low corner (1, 0): bottom midpoint to right midpoint.
        let mut l0 = low[0].clone();
        l0.sort_by(|a, b| a.0.total_cmp(&b.0));
        assert_eq!(l0, vec![(0.5, 0.0), (1.0, 0.5)]);
        let mut high = contour_lines(&x, &y, &v, 0.6);
        assert_eq!(high.len(), 2);
        // Each segment cuts off a high corner: (0, 0) or (1, 1), at 0.4 along its edges.
        high.sort_by(|a, b| (a[0].0 + a[0].1).total_cmp(&(b[0].0 + b[0].1)));
        for (line, corner) in high.iter().zip([(0.0, 0.0), (1.0, 1.0)]) {
            for p in line {
                let d = (p.0 - corner.0).abs() + (p.1 - corner.1).abs();
                assert!((d - 0.4).abs() < 1e-12, "{p:?} from {corner:?}");
            }
        }
    }
}
