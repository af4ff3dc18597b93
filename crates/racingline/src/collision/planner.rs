//! Collision-free supporting motions: bidirectional RRT-Connect (Kuffner and LaValle, ICRA 2000) in joint
//! space within the joint limits, with lazy certification (as in Bohlin and Kavraki's lazy PRM, ICRA 2000,
//! and LaValle's LazyRRT): tree edges are screened by boolean configuration checks spaced
//! [`SCREEN_SPACING`] apart; when the trees meet, only the edges of that path go to the certified motion
//! check, and an edge that fails it is cut from its tree with everything grown beyond it, and the search
//! goes on. Smoothing (Geraerts and Overmars 2007: greedy and random shortcuts between points on the
//! path) runs first with screened shortcuts, and only the smoothed path's segments are certified; should
//! one fail, the trees' path is certified (cutting a failing edge as above) and smoothed again with every
//! shortcut certified. A returned path is therefore free on every straight segment between its waypoints
//! (each segment passed the certified check), not only at its samples.
//! Seeded and deterministic per seed: the same model, request and seed give the same path, unless the
//! time budget cuts the search. Distances are the displacement bound `Σ_j R_j |Δq_j|` of the motion
//! check (m), so a step means the same workspace motion for the base joint as for the wrist.
//!
//! Dissertation Section 3.1.2: collision-free path planning (PRM, RRT/BiRRT), smoothing, then a velocity
//! profile ([`crate::motion::path`]).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::{CollisionModel, Contact, Mode, MotionContact};

#[path = "planner_shortcut.rs"]
mod shortcut;
use crate::budget::{Budget, Termination, Work};
use crate::kinematics::Joints;
use shortcut::{certify_path, joined, smooth};

/// Planner settings.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannerSettings {
    /// Random seed (the path is a function of it).
    pub seed: u64,
    /// Longest tree edge, m of displacement bound (default 0.4).
    pub step: f64,
    /// Most tree extensions before giving up (default 20 000).
    pub max_iterations: usize,
    /// Random shortcut attempts after a path is found (default 60).
    pub shortcuts: usize,
}

impl Default for PlannerSettings {
    fn default() -> Self {
        PlannerSettings {
            seed: 1,
            step: 0.4,
            max_iterations: 20_000,
            shortcuts: 60,
        }
    }
}

/// A collision-free path.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannedPath {
    /// Waypoints from start to goal (at least the two ends); each straight segment passed the motion check.
    pub waypoints: Vec<Joints>,
    /// Certified lower bound on the clearance along the whole path, m.
    pub clearance: f64,
    /// `Converged` when found (the search ends with the path).
    pub termination: Termination,
    /// Tree extensions (iterations) and edge screenings (evaluations).
    pub work: Work,
    /// The checks the search made (speed-independent cost figures).
    pub checks: PlanChecks,
}

/// How many checks a plan made.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct PlanChecks {
    /// Boolean configuration checks ([`CollisionModel::collides`]) of the screening.
    pub configurations: usize,
    /// Certified motion checks ([`CollisionModel::check_motion`]) of tree edges and shortcuts.
    pub certified: usize,
    /// Configurations the certified checks queried (distance queries of the advancement).
    pub certified_samples: usize,
    /// Tree edges cut because the certified check refused them.
    pub cut_edges: usize,
}

/// Why no path was found.
#[derive(Debug, Clone, PartialEq)]
pub enum PlanFailure {
    /// The start configuration is not free.
    StartInCollision(Contact),
    /// The goal configuration is not free.
    GoalInCollision(Contact),
    /// A start or goal joint lies outside the limits (joint index, value).
    OutsideLimits(usize, f64),
    /// The search ran out of iterations, time or was stopped.
    NotFound {
        /// Where the straight motion collides (the best-known obstruction).
        direct: MotionContact,
        /// The smallest gap left between the two trees, m of displacement bound.
        gap: f64,
        /// Time limit, stop request or iteration limit.
        termination: Termination,
        /// Work done.
        work: Work,
    },
}

impl std::fmt::Display for PlanFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PlanFailure::StartInCollision(c) => write!(f, "the start collides: {} with {}", c.a, c.b),
            PlanFailure::GoalInCollision(c) => write!(f, "the goal collides: {} with {}", c.a, c.b),
            PlanFailure::OutsideLimits(j, v) => write!(f, "joint {} at {v} rad is outside its limits", j + 1),
            PlanFailure::NotFound { direct, gap, termination, .. } => write!(
                f,
                "no collision-free path ({termination}); the straight motion hits {} with {} at {:.0} % \
                 (distance {:.4} m); the trees stayed {gap:.3} m apart — raise the time limit, lower the \
                 margin or move the obstacle",
                direct.contact.a,
                direct.contact.b,
                100.0 * direct.fraction,
                direct.contact.distance
            ),
        }
    }
}

/// Spacing of the screening samples of an edge, m of displacement bound (see `Search::screened`). On the
/// benchmark shelf (10 pairs) 0.05 m took 28 123 boolean checks and 14 630 certified queries, 584 M
/// instructions; 0.1 m 17 490, 17 220 and 522 M.
const SCREEN_SPACING: f64 = 0.1;

/// A waypoint with the certified clearance of the segment into it (`None`: screened only; the first
/// waypoint's: infinite).
type Waypoint = (Joints, Option<f64>);

/// A search tree; a node's edge is the straight motion from its parent. Parents precede their children.
struct Tree {
    nodes: Vec<Joints>,
    parent: Vec<usize>,
    /// The certified clearance of the edge from the parent (`None`: screened only).
    clearance: Vec<Option<f64>>,
    /// Cut from the tree (an edge on the way from the root failed the certified check).
    dead: Vec<bool>,
}

impl Tree {
    fn new(root: Joints) -> Tree {
        Tree {
            nodes: vec![root],
            parent: vec![usize::MAX],
            clearance: vec![Some(f64::INFINITY)],
            dead: vec![false],
        }
    }

    fn push(&mut self, q: Joints, parent: usize) -> usize {
        self.nodes.push(q);
        self.parent.push(parent);
        self.clearance.push(None);
        self.dead.push(false);
        self.nodes.len() - 1
    }

    fn nearest(&self, q: &Joints, d: &impl Fn(&Joints, &Joints) -> f64) -> (usize, f64) {
        let mut best = (0, f64::INFINITY);
        for (i, n) in self.nodes.iter().enumerate() {
            if self.dead[i] {
                continue;
            }
            let x = d(n, q);
            if x < best.1 {
                best = (i, x);
            }
        }
        best
    }

    /// Cuts node `i` and every node grown from it.
    fn cut(&mut self, i: usize) {
        self.dead[i] = true;
        for k in i + 1..self.nodes.len() {
            if self.parent[k] != usize::MAX && self.dead[self.parent[k]] {
                self.dead[k] = true;
            }
        }
    }

    /// The nodes from the root to `i`.
    fn chain(&self, mut i: usize) -> Vec<usize> {
        let mut out = Vec::new();
        while i != usize::MAX {
            out.push(i);
            i = self.parent[i];
        }
        out.reverse();
        out
    }

    /// Certifies the uncertified edges from the root to `i` as one polyline (the certified check of
    /// sampled paths, which queries each waypoint once and needs no further query on a piece whose ends
    /// leave enough slack); `false` (and the first failing edge cut with its subtree) when one collides.
    fn certify(&mut self, i: usize, search: &mut Search) -> bool {
        let chain = self.chain(i);
        let Some(first) = chain.iter().position(|&n| self.clearance[n].is_none()) else {
            return true;
        };
        let run: Vec<Joints> = chain[first - 1..].iter().map(|&n| self.nodes[n]).collect();
        search.checks.certified += 1;
        let samples = &mut search.checks.certified_samples;
        match search
            .model
            .check_samples_counted(&run, search.mode, samples)
        {
            Ok(c) => {
                for &n in &chain[first..] {
                    self.clearance[n] = Some(c);
                }
                true
            }
            Err(e) => {
                // The pieces before the failing one are free with the margin (the check's guarantee).
                let m = search.model.settings.margin;
                for &n in &chain[first..first + e.sample] {
                    self.clearance[n] = Some(m);
                }
                search.checks.cut_edges += 1;
                self.cut(chain[first + e.sample]);
                false
            }
        }
    }

    /// The nodes from the root to `i` with the clearance of the edge into each (the root's: infinite).
    fn path_from_root(&self, i: usize) -> Vec<Waypoint> {
        self.chain(i)
            .into_iter()
            .map(|n| (self.nodes[n], self.clearance[n]))
            .collect()
    }
}

enum Grow {
    Reached(usize),
    Advanced(usize),
    Trapped,
}

struct Search<'a> {
    model: &'a CollisionModel,
    mode: Mode,
    settings: &'a PlannerSettings,
    work: Work,
    checks: PlanChecks,
    /// Shortcuts are screened only (certified after smoothing, see [`finish`]).
    lazy: bool,
}

impl Search<'_> {
    fn dist(&self, a: &Joints, b: &Joints) -> f64 {
        self.model.displacement_bound(a, b)
    }

    /// One boolean configuration check (counted).
    fn collides(&mut self, q: &Joints) -> bool {
        self.checks.configurations += 1;
        self.model.collides(q, self.mode)
    }

    /// The certified check of `a → b` (counted): its certified clearance, `None` when not free.
    fn certified(&mut self, a: &Joints, b: &Joints) -> Option<f64> {
        self.checks.certified += 1;
        let s = &mut self.checks.certified_samples;
        self.model.check_motion_counted(a, b, self.mode, s).ok()
    }

    /// The certified clearance of the straight motion `a → b` when it is free: screened first
    /// ([`Search::screened`]), then the certified check decides.
    fn free_edge(&mut self, a: &Joints, b: &Joints) -> Option<f64> {
        if !self.screened(a, b) {
            return None;
        }
        self.certified(a, b)
    }

    /// A shortcut `a → b`: `None` when refuted; `Some(c)` when free, `c` its certified clearance, or
    /// `Some(None)` when only screened (lazy smoothing).
    fn shortcut_edge(&mut self, a: &Joints, b: &Joints) -> Option<Option<f64>> {
        if !self.screened(a, b) {
            return None;
        }
        if self.lazy {
            return Some(None);
        }
        self.certified(a, b).map(Some)
    }

    /// The screening of `a → b`: boolean checks of `b` and of samples [`SCREEN_SPACING`] apart, coarse
    /// to fine (a colliding edge is usually refuted by an early sample). `false` proves the edge
    /// colliding; `true` does not prove it free (the certified check does).
    fn screened(&mut self, a: &Joints, b: &Joints) -> bool {
        self.work.evaluations += 1;
        if self.collides(b) {
            return false;
        }
        let n = (self.dist(a, b) / SCREEN_SPACING).ceil() as usize;
        // Coarse to fine (the middle first, then the quarters, ...): a colliding edge is usually refuted
        // by an early sample. The same samples as in order, so the same verdict.
        let mut s = if n > 1 {
            1 << (usize::BITS - 1 - (n - 1).leading_zeros())
        } else {
            0
        };
        while s > 0 {
            for k in (s..n).step_by(2 * s) {
                let t = k as f64 / n as f64;
                let q: Joints = std::array::from_fn(|j| a[j] + t * (b[j] - a[j]));
                if self.collides(&q) {
                    return false;
                }
            }
            s /= 2;
        }
        true
    }

    /// One RRT extension of `tree` towards `target`, at most `step` long; the new edge is screened only
    /// (certified when it lies on a path that joins the trees).
    fn extend(&mut self, tree: &mut Tree, target: &Joints) -> Grow {
        let d = |a: &Joints, b: &Joints| self.dist(a, b);
        let (near, dn) = tree.nearest(target, &d);
        let from = tree.nodes[near];
        let reach = dn <= self.settings.step;
        let new: Joints = if reach {
            *target
        } else {
            let s = self.settings.step / dn;
            std::array::from_fn(|j| from[j] + s * (target[j] - from[j]))
        };
        if !self.screened(&from, &new) {
            return Grow::Trapped;
        }
        let id = tree.push(new, near);
        if reach {
            Grow::Reached(id)
        } else {
            Grow::Advanced(id)
        }
    }

    /// Extends `tree` towards `target` until it gets there or is blocked.
    fn connect(&mut self, tree: &mut Tree, target: &Joints) -> Option<usize> {
        loop {
            match self.extend(tree, target) {
                Grow::Reached(i) => return Some(i),
                Grow::Advanced(_) => continue,
                Grow::Trapped => return None,
            }
        }
    }
}

/// A collision-free path from `start` to `goal` within `[lo, hi]` (module docs); `mode` is the checking
/// mode of every edge (supporting motions: [`Mode::Supporting`]).
#[allow(clippy::too_many_arguments)]
pub fn plan(
    model: &CollisionModel,
    start: &Joints,
    goal: &Joints,
    lo: &Joints,
    hi: &Joints,
    mode: Mode,
    settings: &PlannerSettings,
    budget: &Budget,
) -> Result<PlannedPath, PlanFailure> {
    for (j, q) in [start, goal].iter().flat_map(|q| q.iter().enumerate()) {
        if !(lo[j]..=hi[j]).contains(q) {
            return Err(PlanFailure::OutsideLimits(j, *q));
        }
    }
    if let Some(c) = model.check(start, mode) {
        return Err(PlanFailure::StartInCollision(c));
    }
    if let Some(c) = model.check(goal, mode) {
        return Err(PlanFailure::GoalInCollision(c));
    }
    let mut search = Search {
        model,
        mode,
        settings,
        work: Work::default(),
        checks: PlanChecks::default(),
        lazy: false,
    };
    if let Some(c) = search.free_edge(start, goal) {
        return Ok(finish(
            &mut search,
            vec![(*start, Some(f64::INFINITY)), (*goal, Some(c))],
        ));
    }
    let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
    let (mut a, mut b) = (Tree::new(*start), Tree::new(*goal));
    let mut a_is_start = true;
    let mut gap = search.dist(start, goal);
    let mut stop = Termination::IterationLimit;
    while search.work.iterations < settings.max_iterations {
        if let Some(t) = budget.reason() {
            stop = t;
            break;
        }
        search.work.iterations += 1;
        let target: Joints = std::array::from_fn(|j| rng.random_range(lo[j]..=hi[j]));
        let new = match search.extend(&mut a, &target) {
            Grow::Trapped => None,
            Grow::Reached(i) | Grow::Advanced(i) => Some(i),
        };
        if let Some(i) = new {
            let q = a.nodes[i];
            let d = |x: &Joints, y: &Joints| search.dist(x, y);
            gap = gap.min(b.nearest(&q, &d).1);
            if let Some(k) = search.connect(&mut b, &q) {
                // Lazy certification: first the smoothed path only (its shortcuts screened), then,
                // should a segment of it fail, the trees' path (cutting a failing edge) and smoothing
                // with every shortcut certified.
                let mut out = joined(&a, i, &b, k, a_is_start);
                search.lazy = true;
                smooth(&mut search, &mut out, &mut rng);
                search.lazy = false;
                if certify_path(&mut search, &mut out) {
                    return Ok(finish(&mut search, out));
                }
                if a.certify(i, &mut search) && b.certify(k, &mut search) {
                    let mut out = joined(&a, i, &b, k, a_is_start);
                    smooth(&mut search, &mut out, &mut rng);
                    return Ok(finish(&mut search, out));
                }
            }
        }
        std::mem::swap(&mut a, &mut b);
        a_is_start = !a_is_start;
    }
    // The straight motion's obstruction (the screening refuted it, so the certified check does too).
    let direct = model
        .check_motion(start, goal, mode)
        .err()
        .unwrap_or_else(|| MotionContact {
            fraction: 0.0,
            q: *start,
            contact: Contact {
                a: String::new(),
                b: String::new(),
                distance: 0.0,
            },
        });
    Err(PlanFailure::NotFound {
        direct,
        gap,
        termination: stop,
        work: search.work,
    })
}

/// The planned path from certified waypoints: its clearance the smallest of its segments'.
fn finish(search: &mut Search, out: Vec<Waypoint>) -> PlannedPath {
    let clearance = out
        .iter()
        .skip(1)
        .map(|w| w.1.unwrap_or(0.0))
        .fold(f64::INFINITY, f64::min);
    PlannedPath {
        waypoints: out.into_iter().map(|w| w.0).collect(),
        clearance,
        termination: Termination::Converged,
        work: search.work,
        checks: search.checks,
    }
}
