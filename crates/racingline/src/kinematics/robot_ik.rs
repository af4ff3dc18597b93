//! Inverse kinematics of [`Robot`]: the analytic solver's solutions, each re-checked by forward kinematics,
//! with the ±2π variants of every joint whose range allows them.

use std::f64::consts::TAU;

use nalgebra::{Isometry3, Matrix3};

use super::{
    rotation_angle, IkSolution, Robot, IK_POSITION_TOLERANCE, IK_ROTATION_TOLERANCE,
    LIMIT_TOLERANCE,
};
use crate::kinematics::branch::Branch;
use crate::kinematics::recheck::{Memo, Target};
use crate::kinematics::solver::Solutions;
use crate::kinematics::Joints;

impl Robot {
    /// Every joint vector within the limits whose TCP is at `pose` (world frame), including the ±2π
    /// variants of joints whose range allows them; empty if the pose is unreachable. Sorted by branch,
    /// then by joint values. At a singular pose the family of solutions is represented by a few members.
    pub fn ik(&self, pose: &Isometry3<f64>) -> Vec<IkSolution> {
        self.ik_tool0(&(self.base_inverse * pose * self.tcp_tool0))
    }

    /// As [`Robot::ik`] for a flange pose (world frame), ignoring the tool.
    pub fn ik_flange(&self, pose: &Isometry3<f64>) -> Vec<IkSolution> {
        self.ik_tool0(&(self.base_inverse * pose * self.tool0_flange.inverse()))
    }

    fn ik_tool0(&self, tool0: &Isometry3<f64>) -> Vec<IkSolution> {
        let mut exact = Vec::with_capacity(8);
        self.push_exact(tool0, &mut exact, true);
        // Every joint is finite here (both re-checks refuse NaN), so the order is total.
        let order = |a: &IkSolution, b: &IkSolution| {
            a.branch
                .cmp(&b.branch)
                .then_with(|| a.q.partial_cmp(&b.q).expect("finite joints"))
        };
        exact.sort_unstable_by(order);
        // The turn choices of every exact solution (on the stack for the usual ≤ 8), then the variants in
        // one allocation of the exact size.
        let mut stack = [TurnChoices::EMPTY; 8];
        let mut heap = Vec::new();
        let turns: &mut [TurnChoices] = if exact.len() <= stack.len() {
            &mut stack[..exact.len()]
        } else {
            heap.resize(exact.len(), TurnChoices::EMPTY);
            &mut heap
        };
        let mut total = 0;
        for (s, c) in exact.iter().zip(turns.iter_mut()) {
            if self.turn_choices(&s.q, c) {
                total += c.variants();
            }
        }
        let mut out = Vec::with_capacity(total);
        for (s, c) in exact.iter().zip(turns.iter()) {
            if c.n[0] > 0 {
                push_turn_variants(s, c, (&self.spec.min, &self.spec.max), &mut out);
            }
        }
        // The variants of one solution come out in lexicographic order and the solutions are sorted by
        // branch, so the list is sorted unless two solutions share a branch (their variants then
        // interleave): only then is it sorted again.
        if exact.windows(2).any(|w| w[0].branch == w[1].branch) {
            out.sort_unstable_by(order);
        }
        out
    }

    /// Pushes the exact candidates of `tool0` (without repeats: OPW's closed form gives a stretched
    /// arm's elbow pair once; UR's are distinct). The candidates are not exact at every pose (OPW: unchecked closed form; UR: ~1e-6 of the
    /// robot size near its singularities): OPW candidates are re-checked by recheck.rs (a flipped-wrist
    /// twin without its own re-check when `twins` is set and its primary passes with a margin,
    /// [`super::recheck::Errors::twin_passes`]), the others by the solver's own FK.
    pub(crate) fn push_exact(
        &self,
        tool0: &Isometry3<f64>,
        out: &mut Vec<IkSolution>,
        twins: bool,
    ) {
        let target = Target::new(tool0);
        let mut memo = Memo::default();
        let (pt, rt) = (IK_POSITION_TOLERANCE, IK_ROTATION_TOLERANCE);
        let mut push = |q: &Joints, branch: Branch| out.push(IkSolution { q: *q, branch });
        match (&self.recheck, self.solver.inverse(tool0)) {
            (Some(r), Solutions::Fixed(c)) => {
                // OpwInverse::solve gives each arm solution's two wrists one after the other.
                for pair in c.as_slice().chunks_exact(2) {
                    let (errors, branch) = r.errors(&pair[0], &target, &mut memo);
                    if errors.within(pt, rt) {
                        push(&pair[0], branch);
                    }
                    if twins && errors.twin_passes(pt, rt) {
                        push(&pair[1], r.twin_branch(&pair[1], branch, &mut memo));
                    } else if let Some(b) = r.check(&pair[1], &target, pt, rt, &mut memo) {
                        push(&pair[1], b);
                    }
                }
            }
            (_, solutions) => {
                let m = tool0.rotation.to_rotation_matrix().into_inner();
                for q in solutions.as_slice() {
                    if self.exact_by_fk(q, tool0, &m) {
                        push(q, self.branch(q));
                    }
                }
            }
        }
    }

    /// Whether the solver's FK of `q` reproduces `tool0` (rotation matrix `m`) within the IK tolerances.
    fn exact_by_fk(&self, q: &Joints, tool0: &Isometry3<f64>, m: &Matrix3<f64>) -> bool {
        let p = &tool0.translation.vector;
        if let Some(ok) =
            self.solver
                .reproduces(q, m, p, IK_POSITION_TOLERANCE, IK_ROTATION_TOLERANCE)
        {
            return ok;
        }
        self.solver.forward(q).is_some_and(|check| {
            (check.translation.vector - p).norm() <= IK_POSITION_TOLERANCE
                && rotation_angle(&check.rotation, &tool0.rotation) <= IK_ROTATION_TOLERANCE
        })
    }

    /// Fills `choices` with, per joint, the turns `k` whose values `q_i + 2πk` are within the limits (at
    /// most 5, ascending from `choices.k[i]`); `false` (and `choices.n[0] == 0`) when a joint has none.
    fn turn_choices(&self, q: &Joints, choices: &mut TurnChoices) -> bool {
        choices.n[0] = 0;
        for i in 0..6 {
            let (lo, hi) = (
                self.spec.min[i] - LIMIT_TOLERANCE,
                self.spec.max[i] + LIMIT_TOLERANCE,
            );
            let at = |k: i32| turned(q[i], k);
            // `at` is monotone in k (floating-point products and sums are), so the k whose value is in
            // [lo, hi] form one run: find its first k from a truncated estimate (off by at most one),
            // then count up.
            let mut k = ((lo - q[i]) * (1.0 / TAU)) as i32;
            while at(k) < lo {
                k += 1;
            }
            while at(k - 1) >= lo {
                k -= 1;
            }
            let mut n = 0;
            while n < 5 && at(k + i32::from(n)) <= hi {
                n += 1;
            }
            if n == 0 {
                choices.n[0] = 0;
                return false;
            }
            (choices.k[i], choices.n[i]) = (k, n);
        }
        true
    }
}

/// `q + 2πk`.
#[inline]
fn turned(q: f64, k: i32) -> f64 {
    q + f64::from(k) * TAU
}

/// Per joint of one exact solution: the first turn `k` within the limits and how many follow (`n`).
#[derive(Debug, Clone, Copy)]
struct TurnChoices {
    k: [i32; 6],
    n: [u8; 6],
}

impl TurnChoices {
    const EMPTY: TurnChoices = TurnChoices {
        k: [0; 6],
        n: [0; 6],
    };

    /// The number of combinations (one value per joint).
    fn variants(&self) -> usize {
        self.n.iter().map(|&n| usize::from(n)).product()
    }
}

/// Pushes every combination of the turns `choices` of `exact` (one value per joint) with its branch, as
/// an odometer over joints 1–5 with the last joint fastest: each joint's values ascend, so the variants
/// come out in lexicographic order. Each odometer step changes only the joints that turn over, in a copy
/// of the previous variant; the last joint's values are then appended in one run. A value within
/// LIMIT_TOLERANCE outside a limit is put on it (it moves the pose by ~1e-12 m): every configuration IK
/// returns is then within the limits exactly, as the exporters and the verifier check them.
fn push_turn_variants(
    exact: &IkSolution,
    choices: &TurnChoices,
    (min, max): (&Joints, &Joints),
    out: &mut Vec<IkSolution>,
) {
    let mut values = [[0.0; 5]; 6];
    for i in 0..6 {
        for j in 0..choices.n[i] {
            values[i][usize::from(j)] =
                turned(exact.q[i], choices.k[i] + i32::from(j)).clamp(min[i], max[i]);
        }
    }
    let last = &values[5][..usize::from(choices.n[5])];
    let mut idx = [0u8; 5];
    let mut cur = IkSolution {
        q: std::array::from_fn(|i| values[i][0]),
        branch: exact.branch,
    };
    loop {
        out.extend(last.iter().map(|&v| {
            let mut s = cur;
            s.q[5] = v;
            s
        }));
        let mut i = 5;
        loop {
            if i == 0 {
                return;
            }
            i -= 1;
            idx[i] += 1;
            if idx[i] < choices.n[i] {
                cur.q[i] = values[i][usize::from(idx[i])];
                break;
            }
            idx[i] = 0;
            cur.q[i] = values[i][0];
        }
    }
}
