//! A bounded memo of the IK solutions of the goal poses Stage 3 meets (issue 17: IK was 74 % of the
//! instructions of C1→C2 on the dashboard casing, and 23 % of its 4·10⁵ IK calls repeated a pose already
//! solved, bit for bit: the pattern search's step back to its centre, the main loop's re-evaluation of an
//! entry that did not move).
//!
//! The key is the goal pose's bits, so a hit returns exactly what [`Cell::ik`] would compute: results are
//! identical with and without the memo, on one thread or two (Stage 1's parallel neighbours share it).
//! When it holds [`CAPACITY`] solutions (~15 MB; a UR pose has hundreds, an OPW pose ~16) it is emptied and
//! starts again (the repeats are recent poses).

use std::collections::HashMap;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

use nalgebra::Isometry3;

use crate::kinematics::IkSolution;
use crate::task::Cell;

/// Solutions (56 bytes each) plus poses held before the memo is emptied.
pub(crate) const CAPACITY: usize = 1 << 18;

/// The memo; shared by reference between Stage 1's threads.
#[derive(Debug, Default)]
pub(crate) struct IkCache {
    map: Mutex<Memo>,
    hits: AtomicUsize,
    misses: AtomicUsize,
}

/// The poses' solutions and how many solutions that is.
#[derive(Debug, Default)]
struct Memo {
    poses: HashMap<[u64; 7], Arc<[IkSolution]>>,
    held: usize,
}

/// A clone is an empty memo (a cloned [`super::Problem`] may be given another cell).
impl Clone for IkCache {
    fn clone(&self) -> Self {
        IkCache::default()
    }
}

fn key(pose: &Isometry3<f64>) -> [u64; 7] {
    let t = pose.translation.vector;
    let r = pose.rotation.coords;
    [t.x, t.y, t.z, r.x, r.y, r.z, r.w].map(f64::to_bits)
}

impl IkCache {
    /// [`Cell::ik`] of `goal` (a flange pose), from the memo when this pose was solved before.
    pub(crate) fn solutions(&self, cell: &Cell, goal: &Isometry3<f64>) -> Arc<[IkSolution]> {
        let k = key(goal);
        // A poisoned lock only means another thread panicked while holding it; the map is still whole.
        if let Some(s) = self
            .map
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .poses
            .get(&k)
        {
            self.hits.fetch_add(1, Ordering::Relaxed);
            return Arc::clone(s);
        }
        self.misses.fetch_add(1, Ordering::Relaxed);
        let s: Arc<[IkSolution]> = cell.ik(goal).into();
        let mut memo = self.map.lock().unwrap_or_else(|e| e.into_inner());
        // A pose counts one more than its solutions, so that unreachable poses are bounded too.
        if memo.held + s.len() + 1 > CAPACITY {
            memo.poses.clear();
            memo.held = 0;
        }
        if memo.poses.insert(k, Arc::clone(&s)).is_none() {
            memo.held += s.len() + 1;
        }
        s
    }

    /// Lookups answered from the memo and lookups solved afresh.
    pub(crate) fn stats(&self) -> (usize, usize) {
        (
            self.hits.load(Ordering::Relaxed),
            self.misses.load(Ordering::Relaxed),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::{preset, Joints};
    use rand::{Rng, SeedableRng};

    fn poses(cell: &Cell, n: usize, seed: u64) -> Vec<Isometry3<f64>> {
        let s = cell.robot().spec();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        (0..n)
            .map(|_| {
                let q: Joints = std::array::from_fn(|i| rng.random_range(s.min[i]..=s.max[i]));
                cell.flange(&q)
            })
            .collect()
    }

    #[test]
    fn a_repeated_pose_is_answered_from_the_memo_with_the_same_solutions() {
        let robot = preset("kr30l16").unwrap();
        let cell = Cell::new(&robot, 0.25, [0.0, -1.5, 1.5, 0.0, 0.5, 0.0]).unwrap();
        let cache = IkCache::default();
        let ps = poses(&cell, 60, 5);
        let mut total = 0;
        for _ in 0..2 {
            for p in &ps {
                let s = cache.solutions(&cell, p);
                assert_eq!(&*s, &cell.ik(p)[..]);
                total += s.len();
            }
        }
        assert!(total > 2 * 60, "{total} solutions: the poses are reachable");
        assert_eq!(cache.stats(), (60, 60));
        // A clone starts empty.
        assert_eq!(cache.clone().stats(), (0, 0));
    }

    #[test]
    fn the_memo_empties_itself_when_full() {
        let robot = preset("kr30l16").unwrap();
        let cell = Cell::new(&robot, 0.25, [0.0, -1.5, 1.5, 0.0, 0.5, 0.0]).unwrap();
        let cache = IkCache::default();
        // Enough poses to pass CAPACITY solutions (each pose has at most 8 · 5⁶ of them, ~16 here).
        let ps = poses(&cell, CAPACITY / 4, 9);
        let (mut emptied, mut last) = (0, 0);
        for p in &ps {
            let n = cache.solutions(&cell, p).len();
            let memo = cache.map.lock().unwrap();
            assert!(memo.held <= CAPACITY);
            if memo.held < last {
                emptied += 1;
                assert_eq!(memo.held, n + 1, "emptied, then this pose");
            }
            last = memo.held;
        }
        assert!(emptied >= 1, "never emptied");
        let memo = cache.map.lock().unwrap();
        let counted: usize = memo.poses.values().map(|s| s.len() + 1).sum();
        assert_eq!(memo.held, counted);
        drop(memo);
        // The first pose was dropped: solving it again is a miss, with the same result.
        assert_eq!(&*cache.solutions(&cell, &ps[0]), &cell.ik(&ps[0])[..]);
        assert_eq!(cache.stats(), (0, CAPACITY / 4 + 1));
    }
}
