//! Shortcut smoothing of the planner's paths (Geraerts and Overmars 2007): greedy jumps to the farthest
//! reachable waypoint and random shortcuts between points on segments, screened or certified as the
//! search asks (`Search::lazy`), the certification of a smoothed path's screened segments, and the
//! path joined from the two trees.

use rand::Rng;
use rand_chacha::ChaCha8Rng;

use super::{Search, Tree, Waypoint};
use crate::kinematics::Joints;

/// Shortcut smoothing: greedy, random, greedy.
pub(super) fn smooth(search: &mut Search, path: &mut Vec<Waypoint>, rng: &mut ChaCha8Rng) {
    shortcut_greedy(search, path);
    for _ in 0..search.settings.shortcuts {
        shortcut_random(search, path, rng);
    }
    shortcut_greedy(search, path);
}

/// Certifies the segments of `path` that were only screened; `false` when one is not free.
pub(super) fn certify_path(search: &mut Search, path: &mut [Waypoint]) -> bool {
    for k in 1..path.len() {
        if path[k].1.is_none() {
            match search.certified(&path[k - 1].0, &path[k].0) {
                Some(c) => path[k].1 = Some(c),
                None => return false,
            }
        }
    }
    true
}

/// From each waypoint, jump to the farthest later waypoint reachable in a straight line.
fn shortcut_greedy(search: &mut Search, path: &mut Vec<Waypoint>) {
    let mut out = vec![path[0]];
    let mut i = 0;
    while i + 1 < path.len() {
        let mut j = path.len() - 1;
        let mut c = None;
        while j > i + 1 {
            c = search.shortcut_edge(&path[i].0, &path[j].0);
            if c.is_some() {
                break;
            }
            j -= 1;
        }
        // The segment i → i + 1 keeps its clearance.
        out.push((path[j].0, c.unwrap_or(path[j].1)));
        i = j;
    }
    *path = out;
}

/// Joins two random points on the path (on segments, not only at waypoints) when the straight motion
/// between them is free and shorter.
fn shortcut_random(search: &mut Search, path: &mut Vec<Waypoint>, rng: &mut ChaCha8Rng) {
    if path.len() < 3 {
        return;
    }
    let n = path.len() - 1;
    let (mut s1, mut s2) = (rng.random_range(0..n), rng.random_range(0..n));
    if s1 > s2 {
        std::mem::swap(&mut s1, &mut s2);
    }
    if s1 == s2 {
        return;
    }
    let (t1, t2): (f64, f64) = (rng.random(), rng.random());
    let lerp = |a: &Joints, b: &Joints, t: f64| -> Joints {
        std::array::from_fn(|j| a[j] + t * (b[j] - a[j]))
    };
    let p1 = lerp(&path[s1].0, &path[s1 + 1].0, t1);
    let p2 = lerp(&path[s2].0, &path[s2 + 1].0, t2);
    let old: f64 = search.dist(&p1, &path[s1 + 1].0)
        + path[s1 + 1..=s2]
            .windows(2)
            .map(|w| search.dist(&w[0].0, &w[1].0))
            .sum::<f64>()
        + search.dist(&path[s2].0, &p2);
    if search.dist(&p1, &p2) >= old - 1e-9 {
        return;
    }
    let Some(c) = search.shortcut_edge(&p1, &p2) else {
        return;
    };
    // p1 and p2 lie on segments of the path, so the pieces path[s1]→p1 and p2→path[s2+1] keep those
    // segments' clearances (a piece of a certified segment is free with at least its bound).
    let mut out: Vec<Waypoint> = path[..=s1].to_vec();
    out.extend([(p1, path[s1 + 1].1), (p2, c)]);
    out.push((path[s2 + 1].0, path[s2 + 1].1));
    out.extend_from_slice(&path[s2 + 2..]);
    *path = out;
}

/// The path from the start to the goal through the trees `a` (to node `i`) and `b` (to node `k`, the
/// same configuration), each waypoint with the clearance of the tree edge into it.
pub(super) fn joined(a: &Tree, i: usize, b: &Tree, k: usize, a_is_start: bool) -> Vec<Waypoint> {
    let mut path = a.path_from_root(i);
    // b's path runs goal-wards: each edge's clearance moves to the node before it.
    let tail = b.path_from_root(k);
    let mut c_next = tail.last().and_then(|x| x.1);
    for w in tail.iter().rev().skip(1) {
        path.push((w.0, c_next));
        c_next = w.1;
    }
    if a_is_start {
        path
    } else {
        reversed(path)
    }
}

/// The path walked the other way: each waypoint keeps the clearance of the segment into it.
fn reversed(path: Vec<Waypoint>) -> Vec<Waypoint> {
    let n = path.len();
    (0..n)
        .map(|i| {
            let c = if i == 0 {
                Some(f64::INFINITY)
            } else {
                path[n - i].1
            };
            (path[n - 1 - i].0, c)
        })
        .collect()
}
