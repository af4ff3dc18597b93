//! [`SerialChain`]: a serial chain of revolute joints, each a fixed origin transform followed by a
//! rotation about a unit axis — the URDF model of a kinematic chain. Forward kinematics is the product of
//! the joint transforms, written here from that definition alone: it shares no code with the analytic OPW
//! solver, so it serves as the second, independent FK wherever one is needed (the plan verifier, the OPW
//! detection of URDF chains, link poses for the collision model).
//!
//! [`SerialChain::from_opw`] builds the chain of an OPW robot from its seven lengths, offsets and signs
//! (Brandstötter, Angerer and Hofbaur 2014, Fig. 1: at θ = 0 the arm stands upright; axes 2, 3 and 5 are
//! parallel to the base y axis, axes 1, 4 and 6 to z; axis 2 sits at `(a1, b, c1)`, axis 3 `c2` above it,
//! the forearm is offset by `a2` along x and reaches the wrist centre after `c3`, the flange `c4` beyond).

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};

use super::{Joints, RobotSpec, UrParameters};

/// One revolute joint: the joint frame is `parent · origin · Rot(axis, sign · q − offset)`.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainJoint {
    /// The joint frame at zero angle, in the previous link's frame.
    pub origin: Isometry3<f64>,
    /// The rotation axis in the joint frame.
    pub axis: Unit<Vector3<f64>>,
    /// Model angle per controller angle: −1 or +1.
    pub sign: f64,
    /// Model angle at controller angle 0, rad (subtracted).
    pub offset: f64,
}

/// A 6-revolute serial chain from the base frame to the flange (`tool0`).
#[derive(Debug, Clone, PartialEq)]
pub struct SerialChain {
    /// The six joints, base to wrist.
    pub joints: [ChainJoint; 6],
    /// The flange (`tool0`) in the frame of the last joint.
    pub tip: Isometry3<f64>,
}

impl SerialChain {
    /// The chain of an OPW robot (base frame to `tool0`; the robot's base and tool are not included).
    pub fn from_opw(spec: &RobotSpec) -> SerialChain {
        let g = &spec.opw;
        let (y, z) = (Vector3::y_axis(), Vector3::z_axis());
        let at = |x: f64, yy: f64, zz: f64| {
            Isometry3::from_parts(Translation3::new(x, yy, zz), UnitQuaternion::identity())
        };
        let origins = [
            (at(0.0, 0.0, 0.0), z),
            (at(g.a1, g.b, g.c1), y),
            (at(0.0, 0.0, g.c2), y),
            (at(g.a2, 0.0, 0.0), z),
            (at(0.0, 0.0, g.c3), y),
            (at(0.0, 0.0, 0.0), z),
        ];
        let joints = std::array::from_fn(|i| ChainJoint {
            origin: origins[i].0,
            axis: origins[i].1,
            sign: f64::from(spec.sign_corrections[i]),
            offset: spec.offsets[i],
        });
        SerialChain {
            joints,
            tip: at(0.0, 0.0, g.c4),
        }
    }

    /// The chain of a Universal Robots arm from its DH table ([`UrParameters::dh`]): joint `i + 1` sits at
    /// `Tz(d_i) Tx(a_i) Rx(α_i)` in the frame of joint `i` and turns about its z axis; the flange (`tool0`)
    /// is `Tz(d6)` beyond joint 6. Controller angles are the DH angles (no offsets or sign corrections).
    pub fn from_ur(ur: &UrParameters) -> SerialChain {
        let dh = ur.dh();
        let link = |(d, a, alpha): (f64, f64, f64)| {
            Isometry3::from_parts(Translation3::new(0.0, 0.0, d), UnitQuaternion::identity())
                * Isometry3::from_parts(
                    Translation3::new(a, 0.0, 0.0),
                    UnitQuaternion::from_axis_angle(&Vector3::x_axis(), alpha),
                )
        };
        let joints = std::array::from_fn(|i| ChainJoint {
            origin: if i == 0 {
                Isometry3::identity()
            } else {
                link(dh[i - 1])
            },
            axis: Vector3::z_axis(),
            sign: 1.0,
            offset: 0.0,
        });
        SerialChain {
            joints,
            tip: link(dh[5]),
        }
    }

    /// The frames of the six joints (after their rotation) and of the flange, base frame.
    pub fn frames(&self, q: &Joints) -> [Isometry3<f64>; 7] {
        let mut out = [Isometry3::identity(); 7];
        let mut pose = Isometry3::identity();
        for (i, j) in self.joints.iter().enumerate() {
            let angle = j.sign * q[i] - j.offset;
            pose = pose * j.origin * UnitQuaternion::from_axis_angle(&j.axis, angle);
            out[i] = pose;
        }
        out[6] = pose * self.tip;
        out
    }

    /// The flange (`tool0`) pose in the base frame.
    pub fn fk(&self, q: &Joints) -> Isometry3<f64> {
        self.frames(q)[6]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::{preset, PRESET_NAMES};
    use rand::{Rng, SeedableRng};

    #[test]
    fn opw_chain_equals_the_analytic_fk_on_every_preset() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        for name in PRESET_NAMES {
            let robot = preset(name).unwrap();
            // from_opw for the OPW presets, from_ur for the UR ones.
            let chain = robot.chain();
            let base = robot.spec().base;
            let flange = robot.spec().flange.in_tool0();
            let mut worst = (0.0f64, 0.0f64);
            for _ in 0..2000 {
                let q: Joints = std::array::from_fn(|i| {
                    let (lo, hi) = (robot.spec().min[i], robot.spec().max[i]);
                    rng.random_range(lo.max(-7.0)..=hi.min(7.0))
                });
                let want = robot.fk_flange(&q);
                let got = base * chain.fk(&q) * flange;
                worst.0 = worst
                    .0
                    .max((want.translation.vector - got.translation.vector).norm());
                worst.1 = worst.1.max(want.rotation.angle_to(&got.rotation));
            }
            assert!(
                worst.0 < 1e-9 && worst.1 < 1e-9,
                "{name}: chain FK off by {worst:?}"
            );
        }
    }
}
