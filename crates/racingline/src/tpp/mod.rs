//! The Touring-a-sequence-of-Polygons Problem (TPP): for a fixed visiting order, place one point in each
//! region so the closed tour is shortest.
//!
//! - [`Constrict`] is the *constricting step* the sequencing heuristics (CIH, C3-Opt) are generic over:
//!   Component1 uses [`Euclidean`] (point constriction in the regions, Section 4.3.2.3); Component2 plugs in
//!   the Nested RBA with robot-space costs.
//! - [`rba`] holds the Rubber-Band Algorithm (Algorithm 4.2) and mRBA (RBA from given start points,
//!   Section 4.4).
//! - [`socp`] places the points exactly for a fixed order when every region is convex (a second-order
//!   cone program), to polish a tour and to measure how far RBA's placement is from optimal.

pub mod rba;
pub mod socp;

pub use rba::{mrba, rba, RbaResult, RbaSettings};

use crate::geometry::{Point, Region};

/// A constricting step: how a tour's placements are chosen and what an edge costs.
///
/// A tour is a cyclic sequence of `(region, placement)` pairs. The sequencing heuristics only ever ask
/// for start placements, edge costs and the best placement of one region between two neighbours.
pub trait Constrict: Sync {
    /// A placement of a region: a point for Component1, an entry pose with a configuration for Component2.
    type Place: Clone + Send + Sync + std::fmt::Debug;
    /// Number of regions.
    fn len(&self) -> usize;
    /// Whether there are no regions.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// A feasible start placement of `region` (its centre for Component1).
    fn start(&self, region: usize) -> Self::Place;
    /// A Euclidean position of a placement, used by geometric strategies (convex hull, nearest point).
    fn position(&self, place: &Self::Place) -> Point;
    /// Cost of the edge from `a` to `b` (Euclidean distance for Component1).
    fn cost(&self, a: &Self::Place, b: &Self::Place) -> f64;
    /// The placement of `region` that minimises `cost(prev, p) + cost(p, next)`, warm-started at `current`,
    /// with placement accuracy `mu`. Must never return a placement worse than `current` (by the accuracy).
    fn constrict(
        &self,
        region: usize,
        prev: &Self::Place,
        next: &Self::Place,
        current: &Self::Place,
        mu: f64,
    ) -> Self::Place;
    /// How far two placements of the same region are apart (Euclidean distance for Component1); mRBA
    /// revisits a region only when a neighbour moved by more than the accuracy.
    fn moved(&self, a: &Self::Place, b: &Self::Place) -> f64;
}

/// A tour: the visiting order (region indices) and one placement per visited region.
#[derive(Debug, Clone, PartialEq)]
pub struct Tour<P> {
    /// Region indices in visiting order.
    pub order: Vec<usize>,
    /// `places[i]` is the placement in region `order[i]`.
    pub places: Vec<P>,
}

impl<P: Clone> Tour<P> {
    /// An empty tour.
    pub fn new() -> Self {
        Tour {
            order: Vec::new(),
            places: Vec::new(),
        }
    }
    /// A tour visiting `order` at the start placements.
    pub fn from_order<C: Constrict<Place = P>>(step: &C, order: Vec<usize>) -> Self {
        let places = order.iter().map(|&r| step.start(r)).collect();
        Tour { order, places }
    }
    /// Number of visited regions.
    pub fn len(&self) -> usize {
        self.order.len()
    }
    /// Whether the tour visits no region.
    pub fn is_empty(&self) -> bool {
        self.order.is_empty()
    }
    /// Closed-tour cost under `step`.
    pub fn cost<C: Constrict<Place = P>>(&self, step: &C) -> f64 {
        let n = self.places.len();
        if n < 2 {
            return 0.0;
        }
        let mut s = 0.0;
        for i in 0..n {
            s += step.cost(&self.places[i], &self.places[(i + 1) % n]);
        }
        s
    }
    /// Inserts `region` with placement `place` at position `pos` (before the element now at `pos`).
    pub fn insert(&mut self, pos: usize, region: usize, place: P) {
        self.order.insert(pos, region);
        self.places.insert(pos, place);
    }
    /// Removes the element at position `pos`.
    pub fn remove(&mut self, pos: usize) -> (usize, P) {
        (self.order.remove(pos), self.places.remove(pos))
    }
}

impl<P: Clone> Default for Tour<P> {
    fn default() -> Self {
        Self::new()
    }
}

/// Component1's constricting step: points in regions, Euclidean edge costs.
#[derive(Debug, Clone, Copy)]
pub struct Euclidean<'a, R> {
    /// The regions, indexed by region number.
    pub regions: &'a [R],
}

impl<'a, R: Region + Sync> Euclidean<'a, R> {
    /// The step over `regions`.
    pub fn new(regions: &'a [R]) -> Self {
        Euclidean { regions }
    }
}

impl<R: Region + Sync> Constrict for Euclidean<'_, R> {
    type Place = Point;
    fn len(&self) -> usize {
        self.regions.len()
    }
    fn start(&self, region: usize) -> Point {
        self.regions[region].center()
    }
    fn position(&self, place: &Point) -> Point {
        *place
    }
    #[inline]
    fn cost(&self, a: &Point, b: &Point) -> f64 {
        (a - b).norm()
    }
    #[inline]
    fn constrict(
        &self,
        region: usize,
        prev: &Point,
        next: &Point,
        current: &Point,
        mu: f64,
    ) -> Point {
        self.regions[region].constrict(prev, next, current, mu)
    }
    #[inline]
    fn moved(&self, a: &Point, b: &Point) -> f64 {
        (a - b).norm()
    }
}
