//! Motion-law optimisation for a fixed path (case "B" of Section 7.3, after Chettibi et al.): nodes on the
//! law at equal time steps, their values improved by a pattern search minimising the maximal joint jerk;
//! the law between nodes is the clamped (rest-to-rest) C² spline of [`MotionLaw::sampled`], and a node
//! move that would make it non-monotone or the trajectory infeasible is rejected.

use std::time::Instant;

use super::trajectory::Evaluator;
use crate::kinematics::Joints;
use crate::motion::MotionLaw;
use crate::Result;

/// What the law optimisation returns.
#[derive(Debug, Clone)]
pub struct LawOptResult {
    /// The best law found (the input law if no sampled law beats it).
    pub law: MotionLaw,
    /// Cost with the input law, rad/s³.
    pub initial_max_jerk: f64,
    /// Cost with the returned law, rad/s³.
    pub final_max_jerk: f64,
    /// Cost after every sweep over the nodes.
    pub history: Vec<f64>,
    /// Wall time, s.
    pub seconds: f64,
}

/// Optimises the law of `ev` for the via configurations `q_via` with `nodes` intervals, for at most
/// `sweeps` sweeps or `time_limit` s. `ev` is left with the returned law.
pub fn optimise_law(
    ev: &mut Evaluator,
    q_via: &[Joints],
    nodes: usize,
    sweeps: usize,
    time_limit: f64,
) -> Result<LawOptResult> {
    let clock = Instant::now();
    let base = ev.law().clone();
    let initial = ev.evaluate(q_via)?.cost();
    let (t, mut s) = base.samples(nodes.max(3) + 1);
    let cost_of = |ev: &mut Evaluator, s: &[f64]| -> Result<f64> {
        match MotionLaw::sampled(&t, s, true) {
            Ok(law) => {
                ev.set_law(&law);
                Ok(ev.evaluate(q_via)?.cost())
            }
            Err(_) => Ok(f64::INFINITY),
        }
    };
    let mut cost = cost_of(ev, &s)?;
    let mut history = vec![initial.min(cost)];
    let n = s.len();
    let mut step = 0.25 / (n - 1) as f64;
    for _ in 0..sweeps {
        if clock.elapsed().as_secs_f64() > time_limit || step < 1e-6 {
            break;
        }
        let mut improved = false;
        for i in 1..n - 1 {
            for sgn in [1.0, -1.0] {
                let old = s[i];
                s[i] = old + sgn * step;
                if s[i] <= s[i - 1] || s[i] >= s[i + 1] {
                    s[i] = old;
                    continue;
                }
                let c = cost_of(ev, &s)?;
                if c < cost * (1.0 - 1e-9) {
                    cost = c;
                    improved = true;
                    break;
                }
                s[i] = old;
            }
        }
        if !improved {
            step *= 0.5;
        }
        history.push(initial.min(cost));
    }
    let (law, final_cost) = if cost < initial {
        (MotionLaw::sampled(&t, &s, true)?, cost)
    } else {
        (base, initial)
    };
    ev.set_law(&law);
    Ok(LawOptResult {
        law,
        initial_max_jerk: initial,
        final_max_jerk: final_cost,
        history,
        seconds: clock.elapsed().as_secs_f64(),
    })
}
