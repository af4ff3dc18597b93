//! The moves of the local search — 2-opt and Or-opt (segments of 1..=`max_segment` regions, inserted in
//! both orientations) over neighbour lists with don't-look bits — and the segment-swap kick (a local
//! double bridge).

use super::state::{Path, State};
use crate::tpp::Constrict;
use crate::tspn::neighbours::{BoundingSpheres, NeighbourLists};
use crate::tspn::Budget;
use rand::Rng;
use std::collections::VecDeque;

/// The local search: a queue of regions whose don't-look bit is off.
pub(crate) struct LocalSearch<'n> {
    pub nb: &'n NeighbourLists,
    /// Lower bounds on new edges: a move whose removed edges cannot pay for them is not evaluated.
    pub lb: &'n BoundingSpheres,
    pub max_segment: usize,
    /// A move is applied when its gain exceeds this (length unit).
    pub min_gain: f64,
    queue: VecDeque<usize>,
    queued: Vec<bool>,
    touched: Vec<usize>,
    paths: Vec<Path>,
    /// Scratch list of the strip candidates.
    candidates: Vec<usize>,
    /// Moves applied.
    pub moves: usize,
    /// Rounds of local search, strip and repair in [`LocalSearch::descend`].
    pub rounds: usize,
    /// Regions stripped (attached) and re-inserted by the overlap exploitation.
    pub stripped: usize,
    pub reinserted: usize,
}

impl<'n> LocalSearch<'n> {
    pub fn new(
        nb: &'n NeighbourLists,
        lb: &'n BoundingSpheres,
        max_segment: usize,
        min_gain: f64,
    ) -> Self {
        let n = nb.len();
        LocalSearch {
            nb,
            lb,
            max_segment: max_segment.max(1),
            min_gain,
            queue: VecDeque::with_capacity(n),
            queued: vec![false; n],
            touched: Vec::new(),
            paths: Vec::with_capacity(4),
            candidates: Vec::new(),
            moves: 0,
            stripped: 0,
            reinserted: 0,
            rounds: 4,
        }
    }

    /// Turns the don't-look bit of `r` off.
    pub fn push(&mut self, r: usize) {
        if !self.queued[r] {
            self.queued[r] = true;
            self.queue.push_back(r);
        }
    }

    /// Clears the queue (after a revert the queued regions refer to a discarded tour).
    pub fn clear(&mut self) {
        while let Some(r) = self.queue.pop_front() {
            self.queued[r] = false;
        }
    }

    /// Runs until no region has its don't-look bit off (a local optimum) or the budget expires.
    /// Returns false when interrupted by the budget.
    pub fn run<C: Constrict>(&mut self, st: &mut State<'_, C>, budget: &Budget) -> bool {
        let mut polls = 0u32;
        while let Some(a) = self.queue.pop_front() {
            self.queued[a] = false;
            if !st.in_tour[a] {
                continue;
            }
            polls += 1;
            if polls % 64 == 0 && budget.expired() {
                return false;
            }
            if self.improve(st, a) {
                // Regions whose edges changed get their bit turned off (the moving one included).
                self.push(a);
                for i in 0..self.touched.len() {
                    let r = self.touched[i];
                    self.push(r);
                }
            }
        }
        true
    }

    fn try_apply<C: Constrict>(&mut self, st: &mut State<'_, C>) -> bool {
        let gain = st.evaluate(&self.paths, &[]);
        if gain > self.min_gain {
            st.apply(&self.paths, &[], gain, &mut self.touched);
            self.moves += 1;
            true
        } else {
            false
        }
    }

    /// First improving 2-opt or Or-opt move around region `a`; applied. Returns whether one was found.
    fn improve<C: Constrict>(&mut self, st: &mut State<'_, C>, a: usize) -> bool {
        let n = st.n;
        if n < 5 {
            return false;
        }
        let nb = self.nb;
        // 2-opt, both tour directions: remove (a, b) and (c, d), add (a, c) and (b, d).
        for fwd in [true, false] {
            let b = if fwd { st.succ(a) } else { st.pred(a) };
            let g1 = st.edge(a, b);
            for e in &nb[a] {
                if e.dist >= g1 {
                    break;
                }
                let c = e.region;
                if !st.in_tour[c] {
                    continue;
                }
                let d = if fwd { st.succ(c) } else { st.pred(c) };
                if c == b || d == a {
                    continue;
                }
                if g1 + st.edge(c, d) - e.dist - self.lb.lower_bound(b, d) <= self.min_gain {
                    continue;
                }
                self.paths.clear();
                if fwd {
                    // a -> c, c ..back.. b, b -> d, d .. a
                    self.paths.push(Path::tour(st.pos[b], st.pos[c], true));
                    self.paths.push(Path::tour(st.pos[d], st.pos[a], false));
                } else {
                    // a .. d, d -> b, b ..back.. c, c -> a
                    self.paths.push(Path::tour(st.pos[a], st.pos[d], false));
                    self.paths.push(Path::tour(st.pos[c], st.pos[b], true));
                }
                if self.try_apply(st) {
                    return true;
                }
            }
        }
        // Or-opt: a segment of k regions with `a` at one end, moved next to a neighbour of one of its ends.
        for k in 1..=self.max_segment.min(n - 3) {
            for a_first in [true, false] {
                if k == 1 && !a_first {
                    continue;
                }
                let i = if a_first {
                    st.pos[a]
                } else {
                    (st.pos[a] + n + 1 - k) % n
                };
                let j = (i + k - 1) % n;
                let (s1, sk) = (st.order[i], st.order[j]);
                let p = st.order[(i + n - 1) % n];
                let q = st.order[(j + 1) % n];
                let g_rem = st.edge(p, s1) + st.edge(sk, q) - st.edge(p, q);
                if g_rem <= self.min_gain {
                    continue;
                }
                let in_seg = |st: &State<'_, C>, r: usize| (st.pos[r] + n - i) % n < k;
                for x_first in [true, false] {
                    if k == 1 && !x_first {
                        continue;
                    }
                    let x = if x_first { s1 } else { sk };
                    for e in &nb[x] {
                        if e.dist >= g_rem {
                            break;
                        }
                        let c = e.region;
                        if !st.in_tour[c] || in_seg(st, c) {
                            continue;
                        }
                        // Insert between (c, succ c) with x next to c, or between (pred c, c).
                        for c_before in [true, false] {
                            let (u, v) = if c_before {
                                (c, st.succ(c))
                            } else {
                                (st.pred(c), c)
                            };
                            if in_seg(st, u) || in_seg(st, v) {
                                continue;
                            }
                            let y = if x == s1 { sk } else { s1 };
                            let far = if c_before { v } else { u };
                            let bound =
                                g_rem + st.edge(u, v) - e.dist - self.lb.lower_bound(y, far);
                            if bound <= self.min_gain {
                                continue;
                            }
                            // Forward orientation puts s1 after u.
                            let x_after_u = c_before;
                            let rev = x_after_u != x_first;
                            self.paths.clear();
                            self.paths.push(Path::tour(st.pos[q], st.pos[u], false));
                            self.paths.push(Path::tour(i, j, rev));
                            self.paths.push(Path::tour(st.pos[v], st.pos[p], false));
                            if self.try_apply(st) {
                                return true;
                            }
                        }
                    }
                }
            }
        }
        false
    }

    /// The kick: two adjacent segments of random lengths (1..=`max_len`) swap places (a double bridge
    /// whose four cut points lie close together on the tour). The moved regions and the cut neighbours
    /// get their don't-look bits turned off.
    pub fn kick<C: Constrict, G: Rng>(
        &mut self,
        st: &mut State<'_, C>,
        rng: &mut G,
        max_len: usize,
        log_uniform: bool,
    ) {
        let n = st.n;
        if n < 5 {
            return;
        }
        let cap = max_len.max(1).min((n - 1) / 2);
        // Uniform in 1..=cap, or log-uniform (as many kicks of 1-2 regions as of 30-60).
        let draw = |rng: &mut G, cap: usize| -> usize {
            if log_uniform {
                let x: f64 = rng.random_range(0.0..((cap + 1) as f64).ln());
                (x.exp() as usize).clamp(1, cap)
            } else {
                rng.random_range(1..=cap)
            }
        };
        let lb = draw(rng, cap);
        let lc = draw(rng, cap.min(n - 1 - lb));
        let p1 = rng.random_range(0..n);
        let b0 = (p1 + 1) % n;
        let c0 = (p1 + 1 + lb) % n;
        let d0 = (p1 + 1 + lb + lc) % n;
        self.paths.clear();
        self.paths.push(Path::tour(c0, (d0 + n - 1) % n, false));
        self.paths.push(Path::tour(b0, (c0 + n - 1) % n, false));
        self.paths.push(Path::tour(d0, p1, false));
        let gain = st.evaluate(&self.paths, &[]);
        st.apply(&self.paths, &[], gain, &mut self.touched);
        for i in 0..self.touched.len() {
            let r = self.touched[i];
            self.push(r);
        }
    }

    /// The ruin-and-recreate kick: a random region and up to `size - 1` of its neighbours leave the tour
    /// (each removal re-constricts the regions around the gap), then re-enter in random order, each at the
    /// best of the edges next to its neighbours (evaluated with local re-constriction, so an edge that
    /// already crosses the region costs nothing). After Schrimpf et al., "Record breaking optimization
    /// results using the ruin and recreate principle" (2000).
    pub fn ruin_recreate<C: Constrict, G: Rng>(
        &mut self,
        st: &mut State<'_, C>,
        rng: &mut G,
        size: usize,
    ) {
        let n = st.n;
        if n < 8 {
            return;
        }
        let nb = self.nb;
        let x = st.order[rng.random_range(0..n)];
        let want = rng.random_range(2..=size.max(2)).min(n - 4);
        let mut ruin = vec![x];
        for e in &nb[x] {
            if ruin.len() >= want {
                break;
            }
            if st.in_tour[e.region] {
                ruin.push(e.region);
            }
        }
        for &r in &ruin {
            let (p, q) = (st.pred(r), st.succ(r));
            self.paths.clear();
            self.paths.push(Path::tour(st.pos[q], st.pos[p], false));
            let gain = st.evaluate(&self.paths, &[r]);
            st.apply(&self.paths, &[r], gain, &mut self.touched);
            for i in 0..self.touched.len() {
                let t = self.touched[i];
                self.push(t);
            }
        }
        // Random re-insertion order (Fisher–Yates).
        for i in (1..ruin.len()).rev() {
            ruin.swap(i, rng.random_range(0..=i));
        }
        for &r in &ruin {
            self.insert_best(st, r, None);
        }
    }

    /// Inserts region `r` (not in the tour) at the best of the edges next to its neighbours in the tour
    /// (and `hint`'s edge), evaluated with local re-constriction; the touched regions are queued.
    fn insert_best<C: Constrict>(&mut self, st: &mut State<'_, C>, r: usize, hint: Option<usize>) {
        let nb = self.nb;
        let mut best: Option<(f64, usize)> = None;
        let hint = hint.filter(|&u| st.in_tour[u]).into_iter();
        let cands = hint.chain(nb[r].iter().map(|e| e.region).filter(|&c| st.in_tour[c]));
        let mut cands: Vec<usize> = cands.collect();
        if cands.is_empty() {
            // Every neighbour is out of the tour: try every tour edge.
            cands.extend_from_slice(&st.order);
        }
        for c in cands {
            for u in [c, st.pred(c)] {
                if best.is_some_and(|(_, b)| b == u) {
                    continue;
                }
                self.paths.clear();
                self.paths
                    .push(Path::tour(st.pos[st.succ(u)], st.pos[u], false));
                self.paths.push(Path::region(r));
                let g = st.evaluate(&self.paths, &[]);
                if best.map_or(true, |(bg, _)| g > bg) {
                    best = Some((g, u));
                }
            }
        }
        let u = best.map_or(st.order[0], |(_, u)| u);
        self.paths.clear();
        self.paths
            .push(Path::tour(st.pos[st.succ(u)], st.pos[u], false));
        self.paths.push(Path::region(r));
        let g = st.evaluate(&self.paths, &[]);
        st.apply(&self.paths, &[], g, &mut self.touched);
        for i in 0..self.touched.len() {
            let t = self.touched[i];
            self.push(t);
        }
    }

    /// Overlap exploitation, step 1: every tour region that the segment between its two neighbours
    /// passes through leaves the tour and becomes *attached* (it is visited at no cost). The search then
    /// moves only the regions that shape the tour. Returns whether any region left.
    pub fn strip<C: Constrict>(&mut self, st: &mut State<'_, C>) -> bool {
        // Candidates: the regions whose placement or tour neighbours changed since the last strip, and
        // their tour neighbours (whose edge without them changed); all regions the first time.
        let mut changed = std::mem::take(&mut self.candidates);
        st.take_changed(&mut changed);
        let mut snapshot = Vec::with_capacity(3 * changed.len());
        for &r in &changed {
            if st.in_tour[r] {
                snapshot.extend([st.pred(r), r, st.succ(r)]);
            }
        }
        self.candidates = changed;
        snapshot.sort_unstable_by_key(|&r| st.pos[r]);
        snapshot.dedup();
        let mut any = false;
        for r in snapshot {
            if st.n <= 5 {
                break;
            }
            if !st.in_tour[r] {
                continue;
            }
            let (p, q) = (st.pred(r), st.succ(r));
            st.in_tour[r] = false;
            // The edge (p, q) as it would be after the removal, with the current points.
            let (a, b) = (&st.place[p], &st.place[q]);
            let cand = st.step.constrict(r, a, b, &st.place[r], st.mu);
            st.constrictions += 1;
            let detour = st.step.cost(a, &cand) + st.step.cost(&cand, b) - st.step.cost(a, b);
            st.in_tour[r] = true;
            if detour > st.cover_tol {
                continue;
            }
            self.paths.clear();
            self.paths.push(Path::tour(st.pos[q], st.pos[p], false));
            let gain = st.evaluate(&self.paths, &[r]);
            st.apply(&self.paths, &[r], gain, &mut self.touched);
            st.place[r] = cand;
            st.cover[r] = p;
            any = true;
            self.stripped += 1;
            for i in 0..self.touched.len() {
                let t = self.touched[i];
                self.push(t);
            }
        }
        any
    }

    /// Overlap exploitation, step 2: every attached region that no tour edge near it passes through any
    /// more is inserted back (at its best edge). Returns whether any was inserted. On return every attached
    /// region is covered by an edge.
    pub fn repair<C: Constrict>(&mut self, st: &mut State<'_, C>) -> bool {
        let nb = self.nb;
        let mut inserted = false;
        loop {
            let mut changed = false;
            for r in 0..st.in_tour.len() {
                if st.in_tour[r] {
                    continue;
                }
                let u = st.cover[r];
                // Only where the tour changed: the covering edge (u, succ u) is as it was checked last
                // when neither end is dirty.
                if st.in_tour[u] && !st.dirty(u) && !st.dirty(st.succ(u)) {
                    continue;
                }
                if st.in_tour[u] && st.edge_covers(r, u) {
                    continue;
                }
                let mut found = false;
                for e in &nb[r] {
                    let c = e.region;
                    if !st.in_tour[c] {
                        continue;
                    }
                    let pc = st.pred(c);
                    if st.edge_covers(r, c) {
                        st.cover[r] = c;
                        found = true;
                        break;
                    }
                    if st.edge_covers(r, pc) {
                        st.cover[r] = pc;
                        found = true;
                        break;
                    }
                }
                if !found {
                    self.insert_best(st, r, Some(u));
                    self.reinserted += 1;
                    changed = true;
                    inserted = true;
                }
            }
            if !changed {
                break;
            }
        }
        st.repaired();
        inserted
    }

    /// Puts every attached region back into the tour (at its covering edge, at no cost up to the
    /// tolerance), so the tour visits every region again.
    pub fn reinsert_all<C: Constrict>(&mut self, st: &mut State<'_, C>) {
        for r in 0..st.in_tour.len() {
            if !st.in_tour[r] {
                let hint = st.cover[r];
                self.insert_best(st, r, Some(hint));
            }
        }
        self.clear();
    }

    /// The local search with overlap exploitation: run to a local optimum, strip the regions the tour
    /// passes through anyway, repair coverage, and repeat while that changes the tour (at most 4 rounds).
    /// On a true return every region is in the tour or covered. False when the budget ran out.
    pub fn descend<C: Constrict>(
        &mut self,
        st: &mut State<'_, C>,
        budget: &Budget,
        overlap: bool,
    ) -> bool {
        if !overlap {
            return self.run(st, budget);
        }
        for _ in 0..self.rounds {
            if !self.run(st, budget) {
                return false;
            }
            let stripped = self.strip(st);
            let inserted = self.repair(st);
            if !stripped && !inserted {
                break;
            }
        }
        true
    }
}
