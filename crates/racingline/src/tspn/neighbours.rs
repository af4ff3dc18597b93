//! Candidate neighbour lists for the local search of [`super::ils`]: for every region, the `k` regions
//! nearest to it by region distance (the distance between the two point sets, 0 when they overlap).
//!
//! The candidates are found on a uniform grid over the region centres (about two centres per cell, rings
//! searched outward), then ranked by an approximate region distance: a few alternating projections between
//! the two regions (exact in the limit for convex regions; for disks with equal radii the ranking equals
//! the ranking by centre distance). No k-d tree dependency is needed for the sizes of this field.

use crate::budget::Budget;
use crate::geometry::{Point, Region};

/// One entry of a neighbour list: the region and its (approximate) distance, a lower-bound-like estimate
/// of the cost of an edge between the two regions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Neighbour {
    /// Region index.
    pub region: usize,
    /// Approximate region-to-region distance (length unit), ascending along a list.
    pub dist: f64,
}

/// Neighbour lists: `lists[r]` holds the `k` regions nearest to `r`, ascending by distance.
pub type NeighbourLists = Vec<Vec<Neighbour>>;

/// Bounding spheres of the regions: a cheap lower bound on the cost of any edge between two regions,
/// used to skip moves that cannot gain. An empty set (no spheres) bounds nothing.
#[derive(Debug, Clone, Default)]
pub struct BoundingSpheres {
    centres: Vec<Point>,
    radius: Vec<f64>,
    /// Region distances of the pairs in the neighbour lists, row-major `n × n` (0 = unknown); empty
    /// unless [`BoundingSpheres::tighten`] ran.
    pairs: Vec<f64>,
}

impl BoundingSpheres {
    /// The smallest sphere around each region's centre that holds its bounding box.
    pub fn new<R: Region>(regions: &[R]) -> Self {
        let centres: Vec<Point> = regions.iter().map(|r| r.center()).collect();
        let radius = regions
            .iter()
            .zip(&centres)
            .map(|(r, c)| {
                let b = r.bbox();
                (b.max - c).abs().sup(&(c - b.min).abs()).norm()
            })
            .collect();
        BoundingSpheres {
            centres,
            radius,
            pairs: Vec::new(),
        }
    }
    /// Adds the list distances as bounds (up to [`TIGHTEN_UP_TO`] regions; larger instances keep the
    /// spheres only). The list distance is the approximate region distance of [`region_distance`], the
    /// same estimate the local search already trusts when it stops scanning a list.
    pub fn tighten(&mut self, nb: &NeighbourLists) {
        let n = self.centres.len();
        if n > TIGHTEN_UP_TO || nb.len() != n {
            return;
        }
        self.pairs = vec![0.0; n * n];
        for (i, list) in nb.iter().enumerate() {
            for e in list {
                self.pairs[i * n + e.region] = e.dist;
                self.pairs[e.region * n + i] = e.dist;
            }
        }
    }
    /// No bound (every edge may cost 0), for constricting steps without a Euclidean embedding.
    pub fn none() -> Self {
        BoundingSpheres::default()
    }
    /// A lower bound on the distance between regions `i` and `j` (0 without spheres).
    #[inline]
    pub fn lower_bound(&self, i: usize, j: usize) -> f64 {
        if self.centres.is_empty() {
            return 0.0;
        }
        let sphere =
            ((self.centres[i] - self.centres[j]).norm() - self.radius[i] - self.radius[j]).max(0.0);
        match self.pairs.get(i * self.centres.len() + j) {
            Some(&d) => sphere.max(d),
            None => sphere,
        }
    }
}

/// [`BoundingSpheres::tighten`] keeps an `n × n` table up to this many regions.
pub const TIGHTEN_UP_TO: usize = 64;

/// A uniform grid over points (2-D or 3-D; degenerate axes get one cell).
struct Grid {
    min: Point,
    h: f64,
    dims: [usize; 3],
    cells: Vec<Vec<usize>>,
}

impl Grid {
    fn new(points: &[Point]) -> Self {
        let mut min = points[0];
        let mut max = points[0];
        for p in points {
            min = min.inf(p);
            max = max.sup(p);
        }
        let ext = max - min;
        let live: Vec<f64> = (0..3)
            .map(|i| ext[i])
            .filter(|&e| e > 1e-12 * (1.0 + max.amax()))
            .collect();
        let cells_wanted = (points.len() as f64 / 2.0).max(1.0);
        let h = if live.is_empty() {
            1.0
        } else {
            let vol: f64 = live.iter().product();
            (vol / cells_wanted)
                .powf(1.0 / live.len() as f64)
                .max(1e-12)
        };
        let mut dims = [1usize; 3];
        for i in 0..3 {
            dims[i] = ((ext[i] / h).floor() as usize + 1).min(1 << 12);
        }
        let mut cells = vec![Vec::new(); dims[0] * dims[1] * dims[2]];
        let mut g = Grid {
            min,
            h,
            dims,
            cells: Vec::new(),
        };
        for (i, p) in points.iter().enumerate() {
            cells[g.index(g.cell(p))].push(i);
        }
        g.cells = cells;
        g
    }
    fn cell(&self, p: &Point) -> [usize; 3] {
        let mut c = [0usize; 3];
        for i in 0..3 {
            c[i] =
                (((p[i] - self.min[i]) / self.h).floor().max(0.0) as usize).min(self.dims[i] - 1);
        }
        c
    }
    fn index(&self, c: [usize; 3]) -> usize {
        (c[2] * self.dims[1] + c[1]) * self.dims[0] + c[0]
    }
    /// Pushes the points in the cells at Chebyshev distance exactly `ring` from `c`; false when the ring
    /// lies entirely outside the grid.
    fn ring(&self, c: [usize; 3], ring: usize, out: &mut Vec<usize>) -> bool {
        let r = ring as isize;
        let mut any = false;
        let lo = |i: usize| (c[i] as isize - r).max(0);
        let hi = |i: usize| (c[i] as isize + r).min(self.dims[i] as isize - 1);
        for z in lo(2)..=hi(2) {
            for y in lo(1)..=hi(1) {
                for x in lo(0)..=hi(0) {
                    let d = (x - c[0] as isize)
                        .abs()
                        .max((y - c[1] as isize).abs())
                        .max((z - c[2] as isize).abs());
                    if d != r {
                        continue;
                    }
                    any = true;
                    out.extend_from_slice(
                        &self.cells[self.index([x as usize, y as usize, z as usize])],
                    );
                }
            }
        }
        any
    }
}

/// Approximate distance between two regions: alternating projections started at `b`'s centre.
pub fn region_distance<R: Region>(a: &R, b: &R) -> f64 {
    let mut q = b.center();
    let mut p = a.closest_point(&q);
    for _ in 0..3 {
        let q2 = b.closest_point(&p);
        let p2 = a.closest_point(&q2);
        let done = (q2 - q).norm() + (p2 - p).norm() <= 1e-12 * (1.0 + p.amax());
        q = q2;
        p = p2;
        if done {
            break;
        }
    }
    (p - q).norm()
}

/// The `k` nearest regions of every region (fewer when there are fewer regions).
///
/// Candidates: the `3k` regions with the nearest centres (grid search), then every region whose bounding
/// sphere could still be closer; ranked by [`region_distance`].
pub fn neighbour_lists<R: Region + Sync>(regions: &[R], k: usize) -> NeighbourLists {
    neighbour_lists_within(regions, k, &Budget::unlimited())
}

/// [`neighbour_lists`] on two threads, stopped by `budget`: once it is spent, the regions not reached yet
/// get empty lists (the search, out of time too, then leaves them where they are). 10⁵ regions take
/// seconds, so a time limit of a few seconds must be able to cut this short.
pub fn neighbour_lists_within<R: Region + Sync>(
    regions: &[R],
    k: usize,
    budget: &Budget,
) -> NeighbourLists {
    let n = regions.len();
    if n == 0 {
        return Vec::new();
    }
    let k = k.min(n - 1);
    let centres: Vec<Point> = regions.iter().map(|r| r.center()).collect();
    // Bounding-sphere radius around the centre.
    let radius: Vec<f64> = regions
        .iter()
        .zip(&centres)
        .map(|(r, c)| {
            let b = r.bbox();
            let corner = (b.max - c).abs().sup(&(c - b.min).abs());
            corner.norm()
        })
        .collect();
    let rmax = radius.iter().cloned().fold(0.0, f64::max);
    let grid = Grid::new(&centres);
    let ctx = ListContext {
        regions,
        centres: &centres,
        radius: &radius,
        rmax,
        grid: &grid,
        k,
        pool: (3 * k).max(k + 4).min(n - 1),
    };
    let half = n.div_ceil(2);
    if n < 2000 {
        return ctx.lists(0..n, budget);
    }
    let (mut a, b) = std::thread::scope(|sc| {
        let h = sc.spawn(|| ctx.lists(half..n, budget));
        let a = ctx.lists(0..half, budget);
        (a, h.join().expect("neighbour-list thread panicked"))
    });
    a.extend(b);
    a
}

/// What the neighbour-list threads share.
struct ListContext<'a, R> {
    regions: &'a [R],
    centres: &'a [Point],
    radius: &'a [f64],
    rmax: f64,
    grid: &'a Grid,
    k: usize,
    pool: usize,
}

impl<R: Region> ListContext<'_, R> {
    /// The lists of the regions in `range`, empty from the moment `budget` is spent.
    fn lists(&self, range: std::ops::Range<usize>, budget: &Budget) -> NeighbourLists {
        let mut out = Vec::with_capacity(range.len());
        let mut cand = Vec::new();
        let mut spent = false;
        for i in range {
            if i % 256 == 0 && !spent {
                spent = budget.expired();
            }
            out.push(if spent {
                Vec::new()
            } else {
                self.list(i, &mut cand)
            });
        }
        out
    }

    /// The list of region `i` (`cand`: a reused buffer).
    fn list(&self, i: usize, cand: &mut Vec<usize>) -> Vec<Neighbour> {
        let (regions, centres, radius, rmax, grid, k, pool) = (
            self.regions,
            self.centres,
            self.radius,
            self.rmax,
            self.grid,
            self.k,
            self.pool,
        );
        cand.clear();
        let c = grid.cell(&centres[i]);
        let mut ring = 0;
        // Rings until `pool` candidates lie within the searched radius, plus the bounding-sphere margin.
        loop {
            let inside = grid.ring(c, ring, cand);
            let reach = ring as f64 * grid.h;
            let enough = cand
                .iter()
                .filter(|&&j| j != i && (centres[j] - centres[i]).norm() <= reach)
                .count();
            if !inside
                || (enough >= pool && reach >= pool_radius(centres, i, cand, pool) + 2.0 * rmax)
            {
                break;
            }
            ring += 1;
        }
        let mut scored: Vec<(f64, usize)> = cand
            .iter()
            .filter(|&&j| j != i)
            .map(|&j| ((centres[j] - centres[i]).norm() - radius[i] - radius[j], j))
            .collect();
        scored.sort_by(|a, b| a.0.total_cmp(&b.0));
        // Exact-ish distance for the most promising candidates.
        let take = scored.len().min(pool.max(2 * k));
        // Ties (overlapping regions are all at distance 0) go to the nearer centre.
        let mut nb: Vec<(Neighbour, f64)> = scored[..take]
            .iter()
            .map(|&(_, j)| {
                let d = region_distance(&regions[i], &regions[j]);
                (
                    Neighbour { region: j, dist: d },
                    (centres[j] - centres[i]).norm(),
                )
            })
            .collect();
        nb.sort_by(|a, b| {
            a.0.dist
                .total_cmp(&b.0.dist)
                .then(a.1.total_cmp(&b.1))
                .then(a.0.region.cmp(&b.0.region))
        });
        nb.truncate(k);
        nb.into_iter().map(|x| x.0).collect()
    }
}

/// Centre distance of the `pool`-th nearest candidate of `i`.
fn pool_radius(centres: &[Point], i: usize, cand: &[usize], pool: usize) -> f64 {
    let mut d: Vec<f64> = cand
        .iter()
        .filter(|&&j| j != i)
        .map(|&j| (centres[j] - centres[i]).norm())
        .collect();
    if pool == 0 {
        return 0.0;
    }
    if d.len() < pool {
        return f64::INFINITY;
    }
    let (_, x, _) = d.select_nth_unstable_by(pool - 1, |a, b| a.total_cmp(b));
    *x
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Disk, Shape};

    #[test]
    fn lists_match_brute_force_on_equal_disks() {
        let regions: Vec<Shape> = (0..60)
            .map(|i| {
                let x = ((i * 37) % 101) as f64;
                let y = ((i * 53) % 97) as f64;
                Shape::Disk(Disk::new(x, y, 2.0))
            })
            .collect();
        let lists = neighbour_lists(&regions, 6);
        for (i, nb) in lists.iter().enumerate() {
            let mut brute: Vec<(f64, usize)> = (0..60)
                .filter(|&j| j != i)
                .map(|j| (region_distance(&regions[i], &regions[j]), j))
                .collect();
            brute.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            let got: Vec<f64> = nb.iter().map(|x| x.dist).collect();
            let want: Vec<f64> = brute[..6].iter().map(|x| x.0).collect();
            for (g, w) in got.iter().zip(&want) {
                assert!((g - w).abs() < 1e-9, "region {i}: {got:?} vs {want:?}");
            }
        }
    }

    #[test]
    fn overlapping_disks_are_at_distance_zero() {
        let a = Shape::Disk(Disk::new(0.0, 0.0, 2.0));
        let b = Shape::Disk(Disk::new(3.0, 0.0, 2.0));
        let c = Shape::Disk(Disk::new(10.0, 0.0, 2.0));
        assert!(region_distance(&a, &b) < 1e-12);
        assert!((region_distance(&a, &c) - 6.0).abs() < 1e-9);
    }
}
