//! Built-in robots. Each preset states where its numbers come from; all use the manufacturer's joint
//! convention (the controller's axis values), base frame on the floor below axis 1, no tool.
//!
//! | name | robot | OPW geometry | limits and speeds | accelerations |
//! |---|---|---|---|---|
//! | `kr30l16` | KUKA KR 30 L16 | robot-model issue (KUKA data) | issue; Table 7.5 of the dissertation | Table 7.5 |
//! | `kr6r700sixx` | KUKA KR 6 R700 sixx | ROS-Industrial `kuka_kr6_support/config/opw_parameters_kr6r700sixx.yaml` | `kuka_kr6_support/urdf/kr6r700sixx_macro.xacro` | assumed |
//! | `kr10r1420` | KUKA KR 10 R1420 | `kuka_kr10_support/config/opw_parameters_kr10r1420.yaml` | `kuka_kr10_support/urdf/kr10r1420_macro.xacro` | assumed |
//! | `kr150r3100-2` | KUKA KR 150 R3100-2 | `kuka_kr150_support/config/opw_parameters_kr150r3100_2.yaml` | `kuka_kr150_support/urdf/kr150r3100_2_macro.xacro` | assumed |
//! | `irb2400` | ABB IRB 2400/10 | opw_kinematics' test parameters for the IRB 2400 (also `rs-opw-kinematics`' `irb2400_10`) | ROS-Industrial `abb_irb2400_support` URDF (ABB product specification) | assumed |
//! | `ur3e`, `ur5e`, `ur10e`, `ur16e` | Universal Robots e-Series | DH table of Universal Robots' support article "DH parameters for calculations of kinematics and dynamics" ([`super::ur`]) | ±360° on every joint (e-Series user manuals, technical specifications); speeds of the technical specifications, as in `Universal_Robots_ROS2_Description/config/<model>/joint_limits.yaml` | assumed |
//!
//! UR presets: base frame = the controller's `base` (the URDF's `base_link` turned by π about z), flange =
//! the controller's tool flange (`tool0`, [`FlangeFrame::Ros`]), joint values = DH angles. Speeds: UR3e
//! 180°/s on joints 1–3 and 360°/s on the wrists; UR5e 180°/s on every joint; UR10e and UR16e 120°/s on
//! joints 1–2 and 180°/s on joints 3–6.
//!
//! The KUKA files are from ROS-Industrial's `kuka_experimental` repository; copies of the three KUKA URDF
//! macros ship in `rs-opw-kinematics`' test data, against which the limits and speeds here were checked.
//! The IRB 2400 limits and speeds were transcribed from the ROS-Industrial URDF without such a copy at hand:
//! check them against the controller before relying on them.
//! Manufacturers do not publish joint accelerations; "assumed" means a_i = 2.5 s⁻¹ · v_i, the ratio of
//! Table 7.5 for the KR 30 L16's axis 1 (4.36 / 1.74). Override them in a robot file for real cycle times.
//!
//! KUKA presets use KUKA's flange frame ([`FlangeFrame::Kuka`], x out of the flange); the ABB preset uses
//! `tool0` ([`FlangeFrame::Ros`], which is also ABB's).

use std::f64::consts::FRAC_PI_2;

use nalgebra::Isometry3;

use super::{FlangeFrame, Joints, KinematicModel, OpwParameters, Robot, RobotSpec, UrParameters};
use crate::{Error, Result};

/// Names accepted by [`preset`] (case, spaces, `-`, `_` and `/` are ignored when matching).
pub const PRESET_NAMES: [&str; 9] = [
    "kr30l16",
    "kr6r700sixx",
    "kr10r1420",
    "kr150r3100-2",
    "irb2400",
    "ur3e",
    "ur5e",
    "ur10e",
    "ur16e",
];

const KUKA_OFFSETS: Joints = [0.0, -FRAC_PI_2, 0.0, 0.0, 0.0, 0.0];
const KUKA_SIGNS: [i8; 6] = [-1, 1, 1, -1, 1, -1];

/// The built-in robot `name` (see [`PRESET_NAMES`]).
pub fn preset(name: &str) -> Result<Robot> {
    let key: String = name
        .chars()
        .filter(|c| c.is_alphanumeric())
        .flat_map(char::to_lowercase)
        .collect();
    let spec = match key.as_str() {
        "kr30l16" => kr30l16(),
        "kr6r700sixx" => kuka(
            "KUKA KR 6 R700 sixx",
            [0.025, -0.035, 0.0, 0.400, 0.315, 0.365, 0.080],
            [
                (-170.0, 170.0),
                (-190.0, 45.0),
                (-120.0, 156.0),
                (-185.0, 185.0),
                (-120.0, 120.0),
                (-350.0, 350.0),
            ],
            [360.0, 300.0, 360.0, 381.0, 388.0, 615.0],
        ),
        "kr10r1420" => kuka(
            "KUKA KR 10 R1420",
            [0.150, -0.020, 0.0, 0.450, 0.610, 0.660, 0.080],
            [
                (-170.0, 170.0),
                (-185.0, 65.0),
                (-137.0, 163.0),
                (-185.0, 185.0),
                (-120.0, 120.0),
                (-350.0, 350.0),
            ],
            [220.0, 210.0, 270.0, 381.0, 311.0, 492.0],
        ),
        "kr150r31002" => kuka(
            "KUKA KR 150 R3100-2",
            [0.330, -0.115, 0.0, 0.645, 1.350, 1.420, 0.215],
            [
                (-185.0, 185.0),
                (-140.0, -5.0),
                (-120.0, 168.0),
                (-350.0, 350.0),
                (-125.0, 125.0),
                (-350.0, 350.0),
            ],
            [105.0, 107.0, 114.0, 190.0, 180.0, 260.0],
        ),
        "irb2400" | "irb240010" => spec_deg(
            "ABB IRB 2400/10",
            [0.100, -0.135, 0.0, 0.615, 0.705, 0.755, 0.085],
            [0.0, 0.0, -FRAC_PI_2, 0.0, 0.0, 0.0],
            [1; 6],
            FlangeFrame::Ros,
            [
                (-180.0, 180.0),
                (-100.0, 110.0),
                (-60.0, 65.0),
                (-200.0, 200.0),
                (-120.0, 120.0),
                (-400.0, 400.0),
            ],
            [150.0, 150.0, 150.0, 360.0, 360.0, 450.0],
        ),
        "ur3e" => ur(
            "Universal Robots UR3e",
            [0.15185, -0.24355, -0.2132, 0.13105, 0.08535, 0.0921],
            [180.0, 180.0, 180.0, 360.0, 360.0, 360.0],
        ),
        "ur5e" => ur(
            "Universal Robots UR5e",
            [0.1625, -0.425, -0.3922, 0.1333, 0.0997, 0.0996],
            [180.0; 6],
        ),
        "ur10e" => ur(
            "Universal Robots UR10e",
            [0.1807, -0.6127, -0.57155, 0.17415, 0.11985, 0.11655],
            [120.0, 120.0, 180.0, 180.0, 180.0, 180.0],
        ),
        "ur16e" => ur(
            "Universal Robots UR16e",
            [0.1807, -0.4784, -0.36, 0.17415, 0.11985, 0.11655],
            [120.0, 120.0, 180.0, 180.0, 180.0, 180.0],
        ),
        _ => {
            return Err(Error::invalid(
                "robot",
                None,
                name,
                format!(
                    "unknown preset; known: {}, or give a robot file (.yaml)",
                    PRESET_NAMES.join(", ")
                ),
            ))
        }
    };
    Robot::new(spec)
}

/// KUKA KR 30 L16, exactly as specified in the robot-model issue (Table 7.5 for velocity and
/// acceleration).
fn kr30l16() -> RobotSpec {
    let deg = |d: f64| d.to_radians();
    RobotSpec {
        name: "KUKA KR 30 L16".into(),
        kinematics: KinematicModel::Opw,
        opw: OpwParameters {
            a1: 0.350,
            a2: -0.145,
            b: 0.0,
            c1: 0.815,
            c2: 1.200,
            c3: 1.545,
            c4: 0.158,
        },
        offsets: KUKA_OFFSETS,
        sign_corrections: KUKA_SIGNS,
        flange: FlangeFrame::Kuka,
        min: [
            deg(-185.0),
            deg(-135.0),
            deg(-120.0),
            deg(-350.0),
            deg(-130.0),
            deg(-350.0),
        ],
        max: [
            deg(185.0),
            deg(35.0),
            deg(158.0),
            deg(350.0),
            deg(130.0),
            deg(350.0),
        ],
        max_velocity: [1.74, 1.39, 1.39, 4.01, 2.87, 4.34],
        max_acceleration: [4.36, 4.36, 4.36, 8.72, 8.72, 17.45],
        base: Isometry3::identity(),
        tool: Isometry3::identity(),
        urdf: None,
    }
}

fn kuka(name: &str, opw: [f64; 7], limits_deg: [(f64, f64); 6], velocity_deg: Joints) -> RobotSpec {
    spec_deg(
        name,
        opw,
        KUKA_OFFSETS,
        KUKA_SIGNS,
        FlangeFrame::Kuka,
        limits_deg,
        velocity_deg,
    )
}

/// A UR e-Series arm: DH lengths `[d1, a2, a3, d4, d5, d6]`, ±360° on every joint, speeds in °/s.
fn ur(name: &str, dh: [f64; 6], velocity_deg: Joints) -> RobotSpec {
    let [d1, a2, a3, d4, d5, d6] = dh;
    let mut spec = spec_deg(
        name,
        [0.0; 7],
        [0.0; 6],
        [1; 6],
        FlangeFrame::Ros,
        [(-360.0, 360.0); 6],
        velocity_deg,
    );
    spec.kinematics = KinematicModel::Ur(UrParameters {
        d1,
        a2,
        a3,
        d4,
        d5,
        d6,
    });
    spec
}

fn spec_deg(
    name: &str,
    opw: [f64; 7],
    offsets: Joints,
    sign_corrections: [i8; 6],
    flange: FlangeFrame,
    limits_deg: [(f64, f64); 6],
    velocity_deg: Joints,
) -> RobotSpec {
    let [a1, a2, b, c1, c2, c3, c4] = opw;
    let max_velocity = velocity_deg.map(f64::to_radians);
    RobotSpec {
        name: name.into(),
        kinematics: KinematicModel::Opw,
        opw: OpwParameters {
            a1,
            a2,
            b,
            c1,
            c2,
            c3,
            c4,
        },
        offsets,
        sign_corrections,
        flange,
        min: limits_deg.map(|(lo, _)| lo.to_radians()),
        max: limits_deg.map(|(_, hi)| hi.to_radians()),
        max_velocity,
        max_acceleration: max_velocity.map(|v| 2.5 * v),
        base: Isometry3::identity(),
        tool: Isometry3::identity(),
        urdf: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_preset_builds_and_names_are_forgiving() {
        for name in PRESET_NAMES {
            assert!(preset(name).is_ok(), "{name}");
        }
        assert_eq!(preset("KR 30 L16").unwrap().name(), "KUKA KR 30 L16");
        assert_eq!(
            preset("KR150_R3100-2").unwrap().name(),
            "KUKA KR 150 R3100-2"
        );
    }

    #[test]
    fn unknown_preset_lists_the_known_ones() {
        let e = preset("kr1000").unwrap_err().to_string();
        assert!(
            e.starts_with("robot: kr1000: unknown preset; known: kr30l16, "),
            "{e}"
        );
    }

    #[test]
    fn kr30l16_has_the_issue_parameters() {
        let r = preset("kr30l16").unwrap();
        let s = r.spec();
        assert_eq!(
            (s.opw.a1, s.opw.a2, s.opw.c3, s.opw.c4),
            (0.350, -0.145, 1.545, 0.158)
        );
        assert_eq!(s.max_acceleration[5], 17.45);
        assert!(
            (s.min[1].to_degrees() + 135.0).abs() < 1e-12
                && (s.max[2].to_degrees() - 158.0).abs() < 1e-12
        );
    }
}
