//! The exactness re-check of OPW IK solutions, with their configuration branch from the same sines.
//!
//! The solver crate accepts a solution whose FK is within `1e-6` of the robot's size and `1e-6` rad
//! (through `acos`, which cannot resolve angles below ~1.5e-8); racingline keeps only solutions within
//! [`super::IK_POSITION_TOLERANCE`] and [`super::IK_ROTATION_TOLERANCE`]. This module recomputes the
//! `tool0` pose of each solution from the OPW forward kinematics (Brandstötter, Angerer, Hofbaur 2014,
//! Eq. 1: the wrist centre `c = (a1 + c2 sin θ2 + c3 sin θ23 + a2 cos θ23, b, c1 + c2 cos θ2 + c3 cos θ23
//! − a2 sin θ23)` turned by θ1, the orientation `R = R_0c(θ1, θ23) · R_ce(θ4, θ5, θ6)`, the flange `c4`
//! along the tool axis) and compares it with the target as rotation matrices: for a rotation by `φ`
//! between them, `‖R − R_t‖_F = 2√2 |sin(φ/2)|`, so the angle test needs no quaternion and no `atan2`.
//! The target's matrix is formed once per IK call. It shares no code with the solver crate's FK; the
//! tests compare it with [`super::chain::SerialChain`], a third implementation.
//!
//! The branch ([`Branch`]) is computed from the same `sin θ2` and `sin θ5` and the two sums' sines,
//! by the very expressions of [`Branch::of_model_angles`], so [`super::Robot::branch`] of a returned
//! solution gives the same branch bit for bit.

use nalgebra::{Isometry3, Matrix3, Vector3};

use super::branch::{ArmShape, Branch, Elbow, Shoulder, Wrist};
use super::{Joints, OpwParameters};

/// The geometry the re-check needs, per robot.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Recheck {
    g: OpwParameters,
    signs: [f64; 6],
    offsets: Joints,
    arm: ArmShape,
}

/// Sines and cosines of the angles met so far in one IK call: the solutions of one pose share θ1 in
/// fours and (θ2, θ3) in pairs, so many calls are repeats. A slot returns the value of the very same
/// argument only (bitwise), so results are identical to computing afresh.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Memo {
    arg: [f64; 8],
    val: [(f64, f64); 8],
}

impl Default for Memo {
    fn default() -> Self {
        Memo {
            arg: [f64::NAN; 8],
            val: [(0.0, 0.0); 8],
        }
    }
}

impl Memo {
    /// `x.sin_cos()`, from slot `i` if its last argument was `x`.
    #[inline]
    fn sin_cos(&mut self, i: usize, x: f64) -> (f64, f64) {
        if self.arg[i].to_bits() != x.to_bits() {
            self.arg[i] = x;
            self.val[i] = x.sin_cos();
        }
        self.val[i]
    }

    /// `x.sin()`, from slot `i` if its last argument was `x`.
    #[inline]
    fn sin(&mut self, i: usize, x: f64) -> f64 {
        if self.arg[i].to_bits() != x.to_bits() {
            self.arg[i] = x;
            self.val[i] = (x.sin(), 0.0);
        }
        self.val[i].0
    }
}

/// A target `tool0` pose in the robot base frame as a rotation matrix and a position.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Target {
    r: Matrix3<f64>,
    p: Vector3<f64>,
}

impl Target {
    pub(crate) fn new(tool0: &Isometry3<f64>) -> Self {
        Target {
            r: *tool0.rotation.to_rotation_matrix().matrix(),
            p: tool0.translation.vector,
        }
    }
}

impl Recheck {
    pub(crate) fn new(g: &OpwParameters, offsets: &Joints, signs: &[i8; 6], arm: ArmShape) -> Self {
        Recheck {
            g: *g,
            signs: signs.map(f64::from),
            offsets: *offsets,
            arm,
        }
    }

    /// The model angles `θ_i = q_i · sign_i − offset_i` (as [`super::Robot::branch`] forms them).
    #[inline]
    fn theta(&self, q: &Joints) -> Joints {
        std::array::from_fn(|i| q[i] * self.signs[i] - self.offsets[i])
    }

    /// The `tool0` pose of `q` in the base frame: rotation matrix, position, and the branch.
    #[inline]
    pub(crate) fn pose(&self, q: &Joints, memo: &mut Memo) -> (Matrix3<f64>, Vector3<f64>, Branch) {
        let g = &self.g;
        let th = self.theta(q);
        let (s1, c1) = memo.sin_cos(0, th[0]);
        let (s2, c2) = memo.sin_cos(1, th[1]);
        let (s23, c23) = memo.sin_cos(2, th[1] + th[2]);
        let (s4, c4) = memo.sin_cos(3, th[3]);
        let (s5, c5) = memo.sin_cos(4, th[4]);
        let (s6, c6) = memo.sin_cos(5, th[5]);
        let x1 = g.a1 + g.c2 * s2 + g.c3 * s23 + g.a2 * c23;
        let z1 = g.c1 + g.c2 * c2 + g.c3 * c23 - g.a2 * s23;
        let r0c = Matrix3::new(
            c1 * c23,
            -s1,
            c1 * s23,
            s1 * c23,
            c1,
            s1 * s23,
            -s23,
            0.0,
            c23,
        );
        let rce = Matrix3::new(
            c4 * c5 * c6 - s4 * s6,
            -c4 * c5 * s6 - s4 * c6,
            c4 * s5,
            s4 * c5 * c6 + c4 * s6,
            -s4 * c5 * s6 + c4 * c6,
            s4 * s5,
            -s5 * c6,
            s5 * s6,
            c5,
        );
        let r = r0c * rce;
        let wrist = Vector3::new(x1 * c1 - g.b * s1, x1 * s1 + g.b * c1, z1);
        let p = wrist + g.c4 * r.column(2);
        // The branch, by the expressions of `Branch::of_model_angles` (same sines, same order).
        let psi3 = self.arm.psi3();
        let reach = self.arm.c2() * s2
            + self.arm.kappa() * memo.sin(6, th[1] + th[2] + psi3)
            + self.arm.a1();
        let branch = Branch {
            shoulder: if reach >= 0.0 {
                Shoulder::Front
            } else {
                Shoulder::Back
            },
            elbow: if memo.sin(7, th[2] + psi3) >= 0.0 {
                Elbow::Up
            } else {
                Elbow::Down
            },
            wrist: if s5 >= 0.0 {
                Wrist::NoFlip
            } else {
                Wrist::Flip
            },
        };
        (r, p, branch)
    }

    /// The branch of `q` if its `tool0` pose is `target` within `pos_tol` (m) and `rot_tol` (rad);
    /// `None` otherwise (also for non-finite joints).
    #[inline]
    pub(crate) fn check(
        &self,
        q: &Joints,
        target: &Target,
        pos_tol: f64,
        rot_tol: f64,
        memo: &mut Memo,
    ) -> Option<Branch> {
        let (r, p, branch) = self.pose(q, memo);
        let dp = (p - target.p).norm();
        // ‖R − R_t‖_F = 2√2 |sin(φ/2)|; φ ≤ rot_tol ⇔ ‖·‖_F ≤ 2√2 sin(rot_tol/2).
        let dr = (r - target.r).norm();
        let bound = 2.0 * std::f64::consts::SQRT_2 * (0.5 * rot_tol).sin();
        (dp <= pos_tol && dr <= bound).then_some(branch)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::chain::SerialChain;
    use crate::kinematics::presets::preset;
    use rand::{Rng, SeedableRng};

    #[test]
    fn pose_and_branch_agree_with_the_chain_and_robot_branch() {
        for name in ["kr30l16", "irb2400"] {
            let robot = preset(name).unwrap();
            let s = robot.spec();
            let chain = SerialChain::from_opw(s);
            let rc = Recheck::new(
                &s.opw,
                &s.offsets,
                &s.sign_corrections,
                ArmShape::new(&s.opw),
            );
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
            for _ in 0..500 {
                let q: Joints = std::array::from_fn(|i| rng.random_range(s.min[i]..=s.max[i]));
                let mut memo = Memo::default();
                let (r, p, b) = rc.pose(&q, &mut memo);
                // The memo returns what a fresh computation gives.
                assert_eq!(rc.pose(&q, &mut memo), rc.pose(&q, &mut Memo::default()));
                let f = chain.fk(&q);
                assert!((p - f.translation.vector).norm() < 1e-9, "{name} {q:?}");
                let rf = f.rotation.to_rotation_matrix();
                assert!((r - rf.matrix()).norm() < 1e-9, "{name} {q:?}");
                assert_eq!(b, robot.branch(&q), "{name} {q:?}");
                // The check accepts the exact pose and refuses a 1e-9 rad turn or a 1e-9 m shift.
                let exact = nalgebra::Isometry3::from_parts(
                    p.into(),
                    nalgebra::UnitQuaternion::from_matrix(&r),
                );
                assert_eq!(
                    rc.check(&q, &Target::new(&exact), 1e-10, 1e-10, &mut memo),
                    Some(b)
                );
                let turned = exact * nalgebra::UnitQuaternion::from_euler_angles(1e-9, 0.0, 0.0);
                assert_eq!(
                    rc.check(&q, &Target::new(&turned), 1e-10, 1e-10, &mut memo),
                    None
                );
                let moved = nalgebra::Translation3::new(0.0, 1e-9, 0.0) * exact;
                assert_eq!(
                    rc.check(&q, &Target::new(&moved), 1e-10, 1e-10, &mut memo),
                    None
                );
            }
        }
    }
}
