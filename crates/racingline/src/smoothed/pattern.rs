//! The pattern-search stage of the Smoothed RBA (Algorithm 6.1, lines 4–15): one visit of a via point.
//!
//! At via `j` every free variable `v` (tip offset in the disk, angles a, b, c, tool length) is polled at
//! `±h_v`, for the via alone and for a block of `2·BLOCK + 1` vias around it with tapered weights (the
//! "tuples of via points" suggested in Chapter 8), so that neighbouring vias can lean or turn coherently.
//! The polls of one visit are evaluated on the workers' threads ([`super::on_workers`]); the best
//! improving poll is taken if it stays resolved at twice the search frequency ([`resolved`]), up to
//! [`super::SmoothSettings::moves_per_visit`] moves per visit; otherwise that via's steps halve.

use super::search::Search;
use super::start::{search_key, GUARD_SCALE, INFEASIBLE_SCALE};
use super::task::ViaVars;
use super::trajectory::{ik_nearest, Evaluator};
use super::{on_workers, Worker};
use crate::kinematics::Joints;
use crate::Result;

/// Half-width of the via blocks that the pattern search also moves together (tapered weights).
pub const BLOCK: usize = 3;

/// Largest relative rise of the maximal jerk allowed when an accepted path is resampled at twice the
/// search frequency.
pub const RESOLVED_RTOL: f64 = 0.02;

/// The best poll: `((max jerk, L8), candidate index)`.
type PollBest = Option<((f64, f64), usize)>;

/// A candidate move: new variables and configuration of one or several vias.
type Move = Vec<(usize, ViaVars, Joints)>;

/// Whether `(max, l8)` improves on `cur`: a lower maximum, or the same maximum and a lower L8 norm (the
/// maximum is never allowed to grow).
pub(super) fn better(c: (f64, f64), cur: (f64, f64)) -> bool {
    c.0 < cur.0 * (1.0 - 1e-9) || (c.0 <= cur.0 && c.1 < cur.1 * (1.0 - 1e-6))
}

/// Whether the path through `q` with search key `key` keeps its feasibility and its maximal jerk (within
/// [`RESOLVED_RTOL`]) at the doubled frequency of `fine`: no narrow jerk peak hides between the samples
/// (measured: without this check the C-arm with the optimised law reached 0.400 rad/s³ at 500 Hz and
/// 0.698 at 1000 Hz). Paths of the repair phase (limit-ratio keys) are not checked.
pub(super) fn resolved(fine: &mut Evaluator, q: &[Joints], key: (f64, f64)) -> Result<bool> {
    if key.0 >= INFEASIBLE_SCALE {
        return Ok(true);
    }
    let e = fine.evaluate(q)?;
    Ok(e.feasible() && e.max_jerk <= key.0 * (1.0 + RESOLVED_RTOL))
}

/// Visits via `j`: up to `moves_per_visit` accepted moves, halving its steps when no poll improves.
/// Returns whether any of its steps was still above the minimum (the via was active).
pub(super) fn visit(s: &mut Search<'_>, j: usize) -> Result<bool> {
    let ranges = s.vias[j].ranges();
    let min_step = s.settings.min_step;
    let mut active = false;
    for _ in 0..s.settings.moves_per_visit {
        let h = s.steps[j];
        if (0..6).all(|v| ranges[v] == 0.0 || h[v] < min_step * ranges[v]) {
            break;
        }
        active = true;
        // While the path is outside the guard (repair), polls outside it are graded, not rejected.
        let graded = s.cost.0 >= GUARD_SCALE;
        for w in s.workers.iter_mut() {
            w.0.set_graded(graded);
        }
        let cands = candidates(s, j, &h);
        let best = poll(&mut s.workers, &s.q_via, &cands)?;
        let accept = match best {
            Some((c, i)) if better(c, s.cost) => {
                let mut q_try = s.q_via.clone();
                for &(k, _, q) in &cands[i] {
                    q_try[k] = q;
                }
                resolved(&mut s.fine, &q_try, c)?
            }
            _ => false,
        };
        match best {
            Some((c, i)) if accept => {
                s.cost = c;
                for &(k, x, q) in &cands[i] {
                    s.xs[k] = x;
                    s.q_via[k] = q;
                    for w in s.workers.iter_mut() {
                        w.1[k] = q;
                    }
                }
            }
            _ => {
                s.steps[j] = h.map(|x| 0.5 * x);
                break;
            }
        }
    }
    Ok(active)
}

/// The polls of via `j` at steps `h`: every free variable at `±h`, alone and as a tapered block; a move
/// that leaves a neighbourhood or has no IK near the current configuration is dropped.
fn candidates(s: &Search<'_>, j: usize, h: &ViaVars) -> Vec<Move> {
    let ranges = s.vias[j].ranges();
    let m = s.vias.len() - 1;
    let closed = s.task.is_closed();
    let mut cands: Vec<Move> = Vec::with_capacity(24);
    for v in 0..6 {
        if ranges[v] == 0.0 || h[v] < s.settings.min_step * ranges[v] {
            continue;
        }
        for sgn in [-1.0, 1.0] {
            for block in [0, BLOCK] {
                let lo = j.saturating_sub(block).max(s.first_free);
                let hi = (j + block).min(s.last_free);
                let mut mv: Move = Vec::with_capacity(hi - lo + 2);
                let ok = (lo..=hi).all(|i| {
                    let w = 1.0 - (i as f64 - j as f64).abs() / (block as f64 + 1.0);
                    let mut x = s.xs[i];
                    x[v] += sgn * w * h[v];
                    if !s.vias[i].contains(&x) {
                        return false;
                    }
                    let Some(q) = ik_nearest(s.robot, &s.vias[i].pose(&x), &s.q_via[i], 0.5) else {
                        return false;
                    };
                    mv.push((i, x, q));
                    if i == 0 && closed {
                        // The exit via of a closed contour mirrors a free entry via.
                        match ik_nearest(s.robot, &s.vias[m].pose(&x), &s.q_via[m], 0.5) {
                            Some(q) => mv.push((m, x, q)),
                            None => return false,
                        }
                    }
                    true
                });
                if ok && !mv.is_empty() {
                    cands.push(mv);
                }
            }
        }
    }
    cands
}

/// Evaluates the candidate moves on the workers; the best `((max, l8), index)`.
fn poll(workers: &mut [Worker], q_via: &[Joints], cands: &[Move]) -> Result<PollBest> {
    if cands.is_empty() {
        return Ok(None);
    }
    let results = on_workers(workers, cands.len(), |w, lo, chunk| -> Result<PollBest> {
        let mut best: PollBest = None;
        for (i, c) in cands.iter().enumerate().skip(lo).take(chunk) {
            for &(k, _, q) in c {
                w.1[k] = q;
            }
            let e = w.0.evaluate(&w.1)?;
            for &(k, _, _) in c {
                w.1[k] = q_via[k];
            }
            let key = search_key(&e);
            if key.0.is_finite() && best.map_or(true, |(b, _)| better(key, b)) {
                best = Some((key, i));
            }
        }
        Ok(best)
    });
    let mut best: PollBest = None;
    for r in results {
        if let Some((c, i)) = r? {
            if best.map_or(true, |(b, _)| better(c, b)) {
                best = Some((c, i));
            }
        }
    }
    Ok(best)
}
