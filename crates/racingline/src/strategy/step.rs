//! Component2's optimisation of one entry as the constricting step of CIH (the `c1+c2` strategy).

use crate::geometry::Point;
use crate::kinematics::metrics::cspace_distance;
use crate::nested::layered::layered_configurations;
use crate::nested::stages::{local_cost, optimize_neighborhood, optimize_pose};
use crate::nested::{Deadline, NestedCounts, Problem};
use crate::task::{EntryPoint, Scenario};
use crate::tpp::Constrict;
use crate::{Error, Result};
use std::sync::atomic::AtomicBool;
use std::sync::Mutex;

/// Factors on the stage accuracies of CIH's trial insertions (`mu` at or above [`TRIAL_MU`]) and of its
/// kept insertions and closing sweeps; `1` is full accuracy, the dissertation's C1+C2 (the default).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coarsening {
    /// Factor for the trial insertions.
    pub trial: f64,
    /// Factor for the kept insertions and closing sweeps.
    pub kept: f64,
}

impl Coarsening {
    /// Full accuracy everywhere.
    pub const FULL: Coarsening = Coarsening {
        trial: 1.0,
        kept: 1.0,
    };
    /// The earlier setting that fitted 120 s: trials 100×, kept insertions 20× coarser.
    pub const FAST: Coarsening = Coarsening {
        trial: 100.0,
        kept: 20.0,
    };
}
/// The placement accuracy CIH's trial insertions pass; below it `constrict` runs at full accuracy.
pub const TRIAL_MU: f64 = 1e-2;

/// A [`Constrict`] whose placements are entry points (with configurations) and whose edge cost is the
/// robot metric from one entry's exit configuration to the next entry's configuration. `constrict` runs
/// Stage 2 at the current `k` and then Stage 1 between the two neighbours, keeping the entry unless the
/// result is cheaper and verified by full tracking. A call with `mu >= TRIAL_MU` (CIH's trial insertions)
/// runs the stages with the trial accuracies of its [`Coarsening`] and checks improvements by coarse
/// tracking only (their placements are reverted); the other calls run at the kept accuracies with full
/// tracking, and the Nested RBA polish that closes `c1+c2` refines at full accuracy. The default is full
/// accuracy everywhere ([`Coarsening::FULL`]); the figures below are of [`Coarsening::FAST`]. Measured
/// on the dashboard casing, C-space metric: full accuracy everywhere took over three CPU minutes; 20× in
/// the trials with full tracking 86 s CPU (7.181 rad); 100× / 20× with coarse trial checks 31 s CPU
/// (6.892 rad). With the time metric the coarser setting ends 4 % higher (5.708 against 5.492 s).
#[derive(Debug)]
pub struct NestedStep<'a> {
    problem: &'a Problem<'a>,
    /// The problem at the trial accuracies, for CIH's trial insertions.
    trial: Problem<'a>,
    /// The kept accuracies with full verification, for CIH's kept insertions and its closing sweeps (the
    /// Nested RBA polish refines at full accuracy).
    kept: Problem<'a>,
    starts: Vec<EntryPoint>,
    /// Whether independent trials run two at a time ([`crate::nested::NestedSettings::parallel`] of the problem).
    two_threads: bool,
    deadline: Deadline<'a>,
    counts: Mutex<NestedCounts>,
}

impl<'a> NestedStep<'a> {
    /// The step for `problem`; start placements are reachable entries of every task.
    pub fn new(
        s: &Scenario,
        problem: &'a Problem<'a>,
        coarsening: Coarsening,
        stop: Option<&'a AtomicBool>,
    ) -> Result<Self> {
        let starts = (0..s.tasks.len())
            .map(|i| {
                s.reachable_entry(i).ok_or_else(|| {
                    Error::Infeasible(format!("task {i} ({}) is unreachable", s.tasks[i].name))
                })
            })
            .collect::<Result<Vec<_>>>()?;
        let coarse = |f: f64| {
            let mut p = problem.clone();
            p.settings.k_accuracy *= f;
            p.settings.angle_accuracy *= f;
            p.settings.position_accuracy *= f;
            p
        };
        let kept = coarse(coarsening.kept);
        let mut trial = coarse(coarsening.trial);
        // Trial placements are checked by coarse tracking; a trial tour that is kept is checked in full.
        trial.settings.coarse_verify = true;
        // Trials run two at a time instead of Stage 1's two neighbours (`strategy/insertion.rs`).
        let two_threads = problem.settings.parallel;
        trial.settings.parallel = false;
        Ok(NestedStep {
            problem,
            trial,
            kept,
            starts,
            two_threads,
            deadline: Deadline::new(problem.settings.time_limit, stop),
            counts: Mutex::new(NestedCounts::default()),
        })
    }
    /// The layered graph's configurations for the whole tour `places` (Section 5.3.2) at the trial or the
    /// kept accuracies (a trial checks the chosen configurations by coarse tracking), with the tour's cost.
    pub fn layered(&self, places: &[EntryPoint], trial: bool) -> Option<(Vec<EntryPoint>, f64)> {
        let p = if trial { &self.trial } else { &self.kept };
        let mut c = NestedCounts::default();
        let r = layered_configurations(p, places, &mut c);
        self.counts.lock().expect("counts").add(&c);
        r
    }
    /// Whether `ep` passes the full check of a returned entry (tracking and the problem's filter).
    pub fn verified(&self, ep: &EntryPoint) -> bool {
        let mut c = NestedCounts::default();
        let ok = self.kept.verify(ep, &mut c);
        self.counts.lock().expect("counts").add(&c);
        ok
    }
    /// Whether independent trials run two at a time.
    pub fn two_threads(&self) -> bool {
        self.two_threads
    }
    /// The work done so far.
    pub fn counts(&self) -> NestedCounts {
        *self.counts.lock().expect("counts")
    }
}

impl Constrict for NestedStep<'_> {
    type Place = EntryPoint;
    fn len(&self) -> usize {
        self.starts.len()
    }
    fn start(&self, region: usize) -> EntryPoint {
        self.starts[region].clone()
    }
    fn position(&self, place: &EntryPoint) -> Point {
        place.point(&self.problem.tasks[place.task])
    }
    fn cost(&self, a: &EntryPoint, b: &EntryPoint) -> f64 {
        self.problem.edge(a, b)
    }
    fn constrict(
        &self,
        _region: usize,
        prev: &EntryPoint,
        next: &EntryPoint,
        current: &EntryPoint,
        mu: f64,
    ) -> EntryPoint {
        let (Some(pe), Some(nq)) = (prev.q_exit, next.q) else {
            return current.clone();
        };
        if self.deadline.expired() {
            return current.clone();
        }
        let p = if mu >= TRIAL_MU {
            &self.trial
        } else {
            &self.kept
        };
        let mut c = NestedCounts::default();
        let mut best = current.clone();
        let mut cost = local_cost(p, current, &pe, &nq) + p.penalty_of(current);
        let (e, ce) = optimize_pose(p, current, &pe, &nq, &mut c);
        if ce < cost && p.verify(&e, &mut c) {
            let ce = ce + p.penalty_of(&e);
            if ce < cost {
                best = e;
                cost = ce;
            }
        }
        if let Some((e, ce)) = optimize_neighborhood(p, &best, &pe, &nq, &self.deadline, &mut c) {
            if ce < cost {
                best = e;
            }
        }
        self.counts.lock().expect("counts").add(&c);
        best
    }
    fn moved(&self, a: &EntryPoint, b: &EntryPoint) -> f64 {
        match (a.q, b.q) {
            (Some(x), Some(y)) => cspace_distance(&x, &y),
            _ => f64::INFINITY,
        }
    }
}
