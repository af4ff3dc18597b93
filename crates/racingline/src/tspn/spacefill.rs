//! A first tour in O(n log n) for large instances: the regions' start positions in the order of a Hilbert
//! curve over their bounding box (Platzman and Bartholdi, "Spacefilling curves and the planar travelling
//! salesman problem", J. ACM 36(4), 1989: about 25 % above the optimal TSP tour on uniform points).
//!
//! CIH (Algorithm 4.3) tries every insertion position of every region, O(n²) trial constrictions: about
//! 1.5 s at 3 000 regions and minutes at 13 509 (usa13509). From [`SPACEFILL_FROM`] regions on, `solve`
//! starts `racingline` from this order instead (and CIH falls back to it when its budget runs out with
//! too much left to insert cheaply); the iterated local search then does the improving.
//! 3-D instances use the curve of the two coordinates with the largest extent, ordered along the third
//! within a cell — enough for a start tour.

use crate::geometry::Point;

/// From this many regions on `racingline` starts from the Hilbert order instead of CIH.
pub const SPACEFILL_FROM: usize = 3000;

/// Order of the Hilbert curve (2^16 × 2^16 cells).
const LEVELS: u32 = 16;

/// The largest cell coordinate.
const MAX_CELL: u32 = (1 << LEVELS) - 1;

/// Index of cell (x, y) along the Hilbert curve of side `2^LEVELS`.
fn hilbert_index(mut x: u32, mut y: u32) -> u64 {
    let mut d: u64 = 0;
    let mut s: u32 = 1 << (LEVELS - 1);
    while s > 0 {
        let rx = u32::from(x & s > 0);
        let ry = u32::from(y & s > 0);
        d += u64::from(s) * u64::from(s) * u64::from((3 * rx) ^ ry);
        // Rotate the quadrant.
        if ry == 0 {
            if rx == 1 {
                x = MAX_CELL - x;
                y = MAX_CELL - y;
            }
            std::mem::swap(&mut x, &mut y);
        }
        s >>= 1;
    }
    d
}

/// The indices of `points` in Hilbert-curve order (ties, i.e. the same cell, by the remaining coordinate
/// and then by index, so the order is deterministic).
pub fn hilbert_order(points: &[Point]) -> Vec<usize> {
    let n = points.len();
    if n == 0 {
        return Vec::new();
    }
    let (mut lo, mut hi) = (points[0], points[0]);
    for p in points {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    let ext = hi - lo;
    // The two axes of largest extent span the curve.
    let mut axes = [0usize, 1, 2];
    axes.sort_by(|&a, &b| ext[b].total_cmp(&ext[a]));
    let (u, v, w) = (axes[0], axes[1], axes[2]);
    let side = ext[u].max(ext[v]).max(1e-300);
    let cells = f64::from(MAX_CELL);
    let cell = |p: &Point, k: usize| (((p[k] - lo[k]) / side * cells).round() as u32).min(MAX_CELL);
    let mut keyed: Vec<(u64, f64, usize)> = points
        .iter()
        .enumerate()
        .map(|(i, p)| (hilbert_index(cell(p, u), cell(p, v)), p[w], i))
        .collect();
    keyed.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)).then(a.2.cmp(&b.2)));
    keyed.into_iter().map(|k| k.2).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::closed_length;

    #[test]
    fn hilbert_index_visits_every_cell_once_and_steps_to_a_neighbour() {
        // On the finest 2^16 grid, the first 4^4 indices cover a 16 x 16 block, each step one cell.
        let mut cells: Vec<(u64, u32, u32)> = (0..16u32)
            .flat_map(|x| (0..16u32).map(move |y| (hilbert_index(x, y), x, y)))
            .collect();
        cells.sort();
        for (k, w) in cells.windows(2).enumerate() {
            assert_eq!(w[0].0 + 1, w[1].0, "indices not consecutive at {k}");
            let step = w[0].1.abs_diff(w[1].1) + w[0].2.abs_diff(w[1].2);
            assert_eq!(step, 1, "{:?} -> {:?}", w[0], w[1]);
        }
    }

    #[test]
    fn order_is_a_permutation_and_much_shorter_than_random() {
        let pts: Vec<Point> = (0..2000u64)
            .map(|i| {
                let h = i.wrapping_mul(0x9E37_79B9_7F4A_7C15);
                Point::new((h >> 40) as f64, ((h >> 16) & 0xFF_FFFF) as f64, 0.0)
            })
            .collect();
        let order = hilbert_order(&pts);
        let mut seen = order.clone();
        seen.sort();
        assert_eq!(seen, (0..2000).collect::<Vec<_>>());
        let curve = closed_length(&order.iter().map(|&i| pts[i]).collect::<Vec<_>>());
        let file = closed_length(&pts);
        assert!(curve < 0.1 * file, "{curve} vs {file}");
    }
}
