//! Configuration branches of an OPW arm: which of the (up to) eight inverse-kinematics solutions a joint
//! vector is ("elbow up/down, front/overhead, flip", Section 5.3.3.3 of the dissertation).
//!
//! The branch is computed from the model angles `θ_i = q_i · sign_i − offset_i` of the OPW convention
//! (arm straight up at θ = 0, every axis turning positively about the model's base axes), so it means the
//! same thing for every robot whatever its controller's sign conventions:
//! - shoulder: [`Shoulder::Front`] when the wrist centre lies on the +x side of the frame that turns with
//!   axis 1 (KUKA's "basic area"), [`Shoulder::Back`] when it lies behind axis 1 ("overhead area");
//! - elbow: [`Elbow::Up`] when `sin(θ3 + ψ3) ≥ 0` with `ψ3 = atan2(a2, c3)`, i.e. the forearm is bent
//!   forward relative to the stretched arm — the elbow above the shoulder–wrist line in the front posture
//!   (KUKA's status bit 1 is the same test on A3); the sense is relative to the arm, so in the back posture
//!   "up" is geometrically below the line, as in every OPW/IKFast convention;
//! - wrist: [`Wrist::NoFlip`] when `sin θ5 ≥ 0`, [`Wrist::Flip`] otherwise (the flipped wrist is
//!   θ4 + π, −θ5, θ6 + π).

use std::fmt;

use super::{Joints, OpwParameters};

/// The lengths and angles the branch tests need, computed once per robot.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ArmShape {
    a1: f64,
    c2: f64,
    /// `atan2(a2, c3)`: angle of the wrist centre seen from axis 3.
    psi3: f64,
    /// `hypot(a2, c3)`: distance from axis 3 to the wrist centre.
    kappa: f64,
}

impl ArmShape {
    pub(crate) fn new(opw: &OpwParameters) -> Self {
        ArmShape {
            a1: opw.a1,
            c2: opw.c2,
            psi3: opw.a2.atan2(opw.c3),
            kappa: opw.a2.hypot(opw.c3),
        }
    }

    /// `a1`, m.
    pub(crate) fn a1(&self) -> f64 {
        self.a1
    }

    /// `c2`, m.
    pub(crate) fn c2(&self) -> f64 {
        self.c2
    }

    /// `atan2(a2, c3)`, rad.
    pub(crate) fn psi3(&self) -> f64 {
        self.psi3
    }

    /// `hypot(a2, c3)`, m.
    pub(crate) fn kappa(&self) -> f64 {
        self.kappa
    }
}

/// Side of axis 1 the wrist centre is on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Shoulder {
    /// Wrist centre in front of axis 1 (KUKA: basic area).
    Front,
    /// Wrist centre behind axis 1 (KUKA: overhead area).
    Back,
}

/// Bend of the elbow relative to the stretched arm.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Elbow {
    /// `sin(θ3 + ψ3) ≥ 0`: elbow above the shoulder–wrist line in the front posture.
    Up,
    /// `sin(θ3 + ψ3) < 0`.
    Down,
}

/// Sign of the wrist bend θ5.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Wrist {
    /// `sin θ5 ≥ 0`.
    NoFlip,
    /// `sin θ5 < 0`.
    Flip,
}

/// The configuration branch of an IK solution.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Branch {
    /// Front or back.
    pub shoulder: Shoulder,
    /// Elbow up or down.
    pub elbow: Elbow,
    /// Wrist flipped or not.
    pub wrist: Wrist,
}

impl Branch {
    /// The branch of the model angles `theta` (radians) of an arm with geometry `arm`.
    pub(crate) fn of_model_angles(theta: &Joints, arm: &ArmShape) -> Branch {
        let psi3 = arm.psi3;
        let reach =
            arm.c2 * theta[1].sin() + arm.kappa * (theta[1] + theta[2] + psi3).sin() + arm.a1;
        Branch {
            shoulder: if reach >= 0.0 {
                Shoulder::Front
            } else {
                Shoulder::Back
            },
            elbow: if (theta[2] + psi3).sin() >= 0.0 {
                Elbow::Up
            } else {
                Elbow::Down
            },
            wrist: if theta[4].sin() >= 0.0 {
                Wrist::NoFlip
            } else {
                Wrist::Flip
            },
        }
    }

    /// A number in 0..8: bit 2 = back, bit 1 = elbow down, bit 0 = wrist flip.
    pub fn index(&self) -> usize {
        (usize::from(self.shoulder == Shoulder::Back) << 2)
            | (usize::from(self.elbow == Elbow::Down) << 1)
            | usize::from(self.wrist == Wrist::Flip)
    }

    /// The branch with number `index` (the inverse of [`Branch::index`]); `None` if `index >= 8`.
    pub fn from_index(index: usize) -> Option<Branch> {
        (index < 8).then_some(Branch {
            shoulder: if index & 4 == 0 {
                Shoulder::Front
            } else {
                Shoulder::Back
            },
            elbow: if index & 2 == 0 {
                Elbow::Up
            } else {
                Elbow::Down
            },
            wrist: if index & 1 == 0 {
                Wrist::NoFlip
            } else {
                Wrist::Flip
            },
        })
    }
}

impl fmt::Display for Branch {
    /// `front/up/noflip`, `back/down/flip`, ...
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = if self.shoulder == Shoulder::Front {
            "front"
        } else {
            "back"
        };
        let e = if self.elbow == Elbow::Up {
            "up"
        } else {
            "down"
        };
        let w = if self.wrist == Wrist::NoFlip {
            "noflip"
        } else {
            "flip"
        };
        write!(f, "{s}/{e}/{w}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn index_round_trips_and_labels_are_distinct() {
        let mut labels = std::collections::HashSet::new();
        for i in 0..8 {
            let b = Branch::from_index(i).unwrap();
            assert_eq!(b.index(), i);
            labels.insert(b.to_string());
        }
        assert_eq!(labels.len(), 8);
        assert!(Branch::from_index(8).is_none());
        assert_eq!(
            Branch::from_index(0).unwrap().to_string(),
            "front/up/noflip"
        );
    }
}
