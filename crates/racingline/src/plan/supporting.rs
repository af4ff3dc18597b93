//! Stage 4 of a plan: the supporting motions, checked against the cell and replaced by detours where
//! the straight PTP collides (issue 13 item 4).
//!
//! - Every supporting motion is first the synchronised PTP on the straight joint-space segment
//!   ([`crate::motion::ptp_trajectory`]: what a controller's `PTP` / `MoveAbsJ` / `movej` runs), decided by
//!   the certified motion check ([`crate::collision::CollisionModel::check_motion`], supporting mode).
//! - One that collides is replaced by a collision-free path of the planner
//!   ([`crate::collision::planner`]: seeded RRT-Connect, every edge certified, shortcut-smoothed), timed
//!   as a chain of synchronised PTPs **at rest on every via point**: each piece is again a straight
//!   joint-space segment, so the planned, the checked and the exported path are the same whatever the
//!   controller's blending (the exports command the via points as exact stops). Slower than blending
//!   through the vias, but never off the certified path.
//! - Sequencing sees the detours lazily (Saha et al.: sequence with PTP costs, plan the colliding edges,
//!   re-sequence with their true costs until the tour is stable): [`Detours::cost`] is the metric along
//!   the detour, which the cycle choice ([`super::entries::choose_cycle`]) uses for every edge planned so
//!   far, re-choosing order, entries and the opening at home until no new edge collides.

use std::collections::HashMap;

use crate::budget::Budget;
use crate::collision::planner::{self, PlannerSettings};
use crate::collision::Mode;
use crate::kinematics::{Joints, Metric, Robot};
use crate::motion::{ptp_trajectory, CspaceTrajectory};
use crate::task::Scenario;
use crate::{Error, Result};

/// Time budget of one detour search, s (within the plan's own limit).
pub const DETOUR_TIME_LIMIT: f64 = 5.0;

/// A supporting motion's path: the straight PTP, or a detour through via points.
#[derive(Debug, Clone)]
pub struct Route {
    /// The configurations it rests on, from start to goal (two for a straight PTP).
    pub waypoints: Vec<Joints>,
    /// Certified lower bound on the clearance along it, m (`None`: the cell has no collision model).
    pub clearance: Option<f64>,
}

impl Route {
    /// Whether it goes around something (more than the two ends).
    pub fn is_detour(&self) -> bool {
        self.waypoints.len() > 2
    }
    /// The via points (the waypoints without the two ends).
    pub fn vias(&self) -> &[Joints] {
        &self.waypoints[1..self.waypoints.len() - 1]
    }
    /// Its cost in `metric`: the sum over its straight pieces.
    pub fn cost(&self, robot: &Robot, metric: &Metric) -> f64 {
        self.waypoints
            .windows(2)
            .map(|w| robot.metric(metric, &w[0], &w[1]))
            .sum()
    }
    /// Its PTP time, s (the sequencing's law per piece).
    pub fn ptp_time(&self, robot: &Robot) -> f64 {
        self.waypoints
            .windows(2)
            .map(|w| robot.ptp_time(&w[0], &w[1]))
            .sum()
    }
    /// Sampled at `dt` from `dt` after its start to its end, at rest on every via point.
    pub fn trajectory(&self, robot: &Robot, dt: f64) -> CspaceTrajectory {
        let mut out = CspaceTrajectory {
            dt,
            ..Default::default()
        };
        for w in self.waypoints.windows(2) {
            let p = ptp_trajectory(robot, &w[0], &w[1], dt);
            out.q.extend(p.q);
            out.qd.extend(p.qd);
            out.qdd.extend(p.qdd);
            out.qddd.extend(p.qddd);
        }
        out
    }
}

fn key(a: &Joints, b: &Joints) -> [u64; 12] {
    std::array::from_fn(|i| if i < 6 { a[i] } else { b[i - 6] }.to_bits())
}

/// The routes found so far, per (from, to) configuration pair.
#[derive(Default)]
pub(super) struct Detours {
    routes: HashMap<[u64; 12], Route>,
}

impl Detours {
    /// The route from `a` to `b`: the straight PTP when it is free, otherwise a planned detour; an error
    /// naming `from` and `to` when none is found within the budget.
    pub fn route(
        &mut self,
        scenario: &Scenario,
        a: &Joints,
        b: &Joints,
        names: (&str, &str),
        seed: u64,
        budget: &Budget,
    ) -> Result<&Route> {
        let k = key(a, b);
        if !self.routes.contains_key(&k) {
            let r = find_route(scenario, a, b, names, seed, budget)?;
            self.routes.insert(k, r);
        }
        Ok(&self.routes[&k])
    }

    /// Whether the route from `a` to `b` is known.
    pub fn known(&self, a: &Joints, b: &Joints) -> bool {
        self.routes.contains_key(&key(a, b))
    }

    /// The route from `a` to `b` when known.
    pub fn get(&self, a: &Joints, b: &Joints) -> Option<&Route> {
        self.routes.get(&key(a, b))
    }

    /// The cost in `metric` of the route from `a` to `b` when one was found, else `None` (the caller
    /// takes the straight PTP's).
    pub fn cost(&self, robot: &Robot, metric: &Metric, a: &Joints, b: &Joints) -> Option<f64> {
        self.routes
            .get(&key(a, b))
            .filter(|r| r.is_detour())
            .map(|r| r.cost(robot, metric))
    }
}

fn find_route(
    scenario: &Scenario,
    a: &Joints,
    b: &Joints,
    (from, to): (&str, &str),
    seed: u64,
    budget: &Budget,
) -> Result<Route> {
    let Some(model) = &scenario.collision else {
        return Ok(Route {
            waypoints: vec![*a, *b],
            clearance: None,
        });
    };
    let direct = match model.check_motion(a, b, Mode::Supporting) {
        Ok(c) => {
            return Ok(Route {
                waypoints: vec![*a, *b],
                clearance: Some(c),
            })
        }
        Err(c) => c,
    };
    let spec = scenario.cell.robot().spec();
    let settings = PlannerSettings {
        seed,
        ..PlannerSettings::default()
    };
    let limit = budget.remaining().map_or(DETOUR_TIME_LIMIT, |r| {
        r.as_secs_f64().min(DETOUR_TIME_LIMIT)
    });
    let sub = budget.sub(limit);
    let (lo, hi) = (spec.min, spec.max);
    match planner::plan(model, a, b, &lo, &hi, Mode::Supporting, &settings, &sub) {
        Ok(p) => Ok(Route {
            waypoints: p.waypoints,
            clearance: Some(p.clearance),
        }),
        Err(f) => Err(Error::Infeasible(format!(
            "supporting motion {from} -> {to}: the straight PTP hits {} with {} at {:.0} %, and {f}",
            direct.contact.a,
            direct.contact.b,
            100.0 * direct.fraction
        ))),
    }
}
