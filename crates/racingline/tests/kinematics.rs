//! Acceptance tests of the robot model (robot-model issue): IK round trips on 10 000 random configurations
//! per preset, an independent product-of-exponentials FK, golden data from the C++ opw_kinematics,
//! singular and unreachable poses, PTP-time cases computed by hand, metric properties.
//!
//! Tolerances: FK(IK(pose)) = pose to 1e-9 m and 1e-9 rad; the generating configuration is found to
//! 1e-7 rad per joint; the product-of-exponentials model agrees to 1e-9.

use std::f64::consts::{FRAC_PI_2, PI};

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use racingline::kinematics::{
    preset, rotation_angle, Joints, KinematicModel, Metric, Robot, RobotSpec, PRESET_NAMES,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const POSE_TOL: f64 = 1e-9;
const JOINT_TOL: f64 = 1e-7;

fn pose_error(a: &Isometry3<f64>, b: &Isometry3<f64>) -> (f64, f64) {
    (
        (a.translation.vector - b.translation.vector).norm(),
        rotation_angle(&a.rotation, &b.rotation),
    )
}

fn random_q(robot: &Robot, rng: &mut ChaCha8Rng) -> Joints {
    let s = robot.spec();
    std::array::from_fn(|i| rng.random_range(s.min[i]..=s.max[i]))
}

fn max_abs_diff(a: &Joints, b: &Joints) -> f64 {
    (0..6).map(|i| (a[i] - b[i]).abs()).fold(0.0, f64::max)
}

/// The acceptance round trip for one robot: every solution is exact and within limits, and the set
/// contains the generating configuration with the same branch. Returns the worst errors seen.
fn round_trip(robot: &Robot, n: usize, seed: u64) -> (f64, f64, f64) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (mut worst_pos, mut worst_rot, mut worst_q) = (0.0f64, 0.0f64, 0.0f64);
    for k in 0..n {
        let q = random_q(robot, &mut rng);
        let pose = robot.fk(&q);
        let sols = robot.ik(&pose);
        assert!(
            !sols.is_empty(),
            "{}: no solution for case {k}, q = {q:?}",
            robot.name()
        );
        for s in &sols {
            assert!(
                robot.within_limits(&s.q),
                "{}: case {k}: {:?} outside the limits",
                robot.name(),
                s.q
            );
            let (dp, dr) = pose_error(&robot.fk(&s.q), &pose);
            assert!(
                dp <= POSE_TOL && dr <= POSE_TOL,
                "{}: case {k}: error {dp} m, {dr} rad",
                robot.name()
            );
            assert_eq!(s.branch, robot.branch(&s.q));
            worst_pos = worst_pos.max(dp);
            worst_rot = worst_rot.max(dr);
        }
        let best = sols
            .iter()
            .min_by(|a, b| max_abs_diff(&a.q, &q).total_cmp(&max_abs_diff(&b.q, &q)))
            .unwrap();
        let d = max_abs_diff(&best.q, &q);
        assert!(
            d <= JOINT_TOL,
            "{}: case {k}: generating q {q:?} not found (closest {d} rad)",
            robot.name()
        );
        assert_eq!(best.branch, robot.branch(&q));
        worst_q = worst_q.max(d);
    }
    (worst_pos, worst_rot, worst_q)
}

#[test]
fn ik_round_trip_10000_random_configurations_per_preset() {
    for (seed, name) in PRESET_NAMES.iter().enumerate() {
        let robot = preset(name).unwrap();
        let (p, r, q) = round_trip(&robot, 10_000, seed as u64);
        println!(
            "{name}: worst FK(IK) error {p:.2e} m, {r:.2e} rad; generating q found to {q:.2e} rad"
        );
    }
}

#[test]
fn ik_round_trip_with_base_and_tool() {
    let base = Isometry3::from_parts(
        Translation3::new(1.0, -0.5, 0.3),
        UnitQuaternion::from_euler_angles(0.1, -0.2, 2.5),
    );
    let tool = Isometry3::from_parts(
        Translation3::new(0.05, 0.02, 0.25),
        UnitQuaternion::from_euler_angles(0.0, FRAC_PI_2, 0.3),
    );
    let robot = preset("kr30l16")
        .unwrap()
        .with_base(base)
        .unwrap()
        .with_tool(tool)
        .unwrap();
    round_trip(&robot, 2000, 99);
    // The TCP is the flange composed with the tool.
    let q = [0.3, -1.2, 1.4, 0.5, 0.7, -0.2];
    let (dp, dr) = pose_error(&robot.fk(&q), &(robot.fk_flange(&q) * tool));
    assert!(dp < 1e-14 && dr < 1e-14);
    assert!(robot
        .ik_flange(&robot.fk_flange(&q))
        .iter()
        .any(|s| max_abs_diff(&s.q, &q) < JOINT_TOL));
}

/// Independent model of the KR 30 L16 (issue text): product of exponentials in the base frame, KUKA's
/// flange frame (tests/common/second_check.rs, which the plan tests' second check poses the arm with).
#[allow(dead_code)]
#[path = "common/second_check.rs"]
mod second_check;
use second_check::poe_kr30l16_flange;

#[test]
fn kr30l16_fk_agrees_with_product_of_exponentials() {
    let robot = preset("kr30l16").unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut worst = (0.0f64, 0.0f64);
    for k in 0..10_000 {
        // within the limits for the first half, anywhere in [−2π, 2π] for the rest
        let q = if k < 5000 {
            random_q(&robot, &mut rng)
        } else {
            std::array::from_fn(|_| rng.random_range(-2.0 * PI..2.0 * PI))
        };
        let (dp, dr) = pose_error(&robot.fk_flange(&q), &poe_kr30l16_flange(&q));
        assert!(dp <= 1e-9 && dr <= 1e-9, "q = {q:?}: {dp} m, {dr} rad");
        worst = (worst.0.max(dp), worst.1.max(dr));
    }
    println!(
        "kr30l16 FK vs product of exponentials: worst {:.2e} m, {:.2e} rad",
        worst.0, worst.1
    );
    // The ROS-Industrial tool0 is the flange turned +90° about its y axis: z of tool0 = x of the flange.
    let tool0 = robot
        .with_tool(Isometry3::rotation(Vector3::y() * FRAC_PI_2))
        .unwrap();
    let q = [0.0, -FRAC_PI_2, FRAC_PI_2, 0.0, 0.0, 0.0];
    let tcp = tool0.fk(&q);
    assert!(
        (tcp.rotation * Vector3::z() - robot.fk_flange(&q).rotation * Vector3::x()).norm() < 1e-15
    );
}

#[derive(serde::Deserialize)]
struct Golden {
    cases: Vec<GoldenCase>,
}
#[derive(serde::Deserialize)]
struct GoldenCase {
    id: usize,
    parameters: String,
    joints: Joints,
    pose: GoldenPose,
    solutions: Vec<Joints>,
}
#[derive(serde::Deserialize)]
struct GoldenPose {
    translation: [f64; 3],
    quaternion: [f64; 4],
}

/// A preset without its limits (the golden configurations ignore them) and with TCP = ROS `tool0`.
fn unlimited_tool0(name: &str) -> Robot {
    let r = preset(name).unwrap();
    let spec = RobotSpec {
        min: [-PI; 6],
        max: [PI; 6],
        tool: r.spec().flange.in_tool0().inverse(),
        ..r.spec().clone()
    };
    Robot::new(spec).unwrap()
}

#[test]
fn golden_data_of_the_cpp_opw_kinematics() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/opw_golden.yaml"
    ))
    .unwrap();
    let golden: Golden = serde_norway::from_str(&text).unwrap();
    assert_eq!(golden.cases.len(), 24);
    for c in &golden.cases {
        let robot = unlimited_tool0(if c.parameters == "Irb2400_10" {
            "irb2400"
        } else {
            "kr6r700sixx"
        });
        let [x, y, z, w] = c.pose.quaternion;
        let pose = Isometry3::from_parts(
            Translation3::new(
                c.pose.translation[0],
                c.pose.translation[1],
                c.pose.translation[2],
            ),
            UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z)),
        );
        let (dp, dr) = pose_error(&robot.fk(&c.joints.map(f64::to_radians)), &pose);
        assert!(
            dp < 1e-12 && dr < 1e-12,
            "case {}: FK differs by {dp} m, {dr} rad",
            c.id
        );
        let sols = robot.ik(&pose);
        assert_eq!(sols.len(), 8, "case {}", c.id);
        for reference in &c.solutions {
            let reference = reference.map(f64::to_radians);
            let found = sols
                .iter()
                .any(|s| max_abs_diff(&s.q, &reference) < 2e-6_f64.to_radians());
            assert!(
                found,
                "case {}: reference solution {reference:?} missing",
                c.id
            );
        }
    }
}

#[test]
fn turn_variants_of_a4_and_a6_are_all_returned() {
    let robot = preset("kr30l16").unwrap();
    let q = [
        0.2,
        -1.0,
        1.2,
        100f64.to_radians(),
        0.6,
        (-200f64).to_radians(),
    ];
    let sols = robot.ik(&robot.fk(&q));
    let same_arm: Vec<_> = sols
        .iter()
        .filter(|s| {
            max_abs_diff(&s.q, &q).min(10.0) < 7.0
                && (s.q[0] - q[0]).abs() < 1e-9
                && (s.q[4] - q[4]).abs() < 1e-9
        })
        .collect();
    // A4 ∈ {100°, −260°}, A6 ∈ {−200°, 160°}: four joint vectors for this branch.
    assert_eq!(same_arm.len(), 4, "{same_arm:?}");
    let deg = |s: &&racingline::kinematics::IkSolution| {
        (s.q[3].to_degrees().round(), s.q[5].to_degrees().round())
    };
    let mut pairs: Vec<_> = same_arm.iter().map(deg).collect();
    pairs.sort_by(|a, b| a.partial_cmp(b).unwrap());
    assert_eq!(
        pairs,
        vec![
            (-260.0, -200.0),
            (-260.0, 160.0),
            (100.0, -200.0),
            (100.0, 160.0)
        ]
    );
}

fn assert_sane(robot: &Robot, pose: &Isometry3<f64>, what: &str) -> usize {
    let sols = robot.ik(pose);
    for s in &sols {
        assert!(
            s.q.iter().all(|x| x.is_finite()),
            "{what}: NaN in {:?}",
            s.q
        );
        assert!(robot.within_limits(&s.q), "{what}");
        let (dp, dr) = pose_error(&robot.fk(&s.q), pose);
        assert!(dp <= POSE_TOL && dr <= POSE_TOL, "{what}: {dp} m, {dr} rad");
    }
    sols.len()
}

#[test]
fn wrist_singularity_a5_zero() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for name in PRESET_NAMES {
        let robot = preset(name).unwrap();
        for _ in 0..500 {
            let mut q = random_q(&robot, &mut rng);
            q[4] = 0.0;
            let n = assert_sane(&robot, &robot.fk(&q), "A5 = 0");
            if robot.spec().kinematics != KinematicModel::Opw {
                // On a UR arm axes 2, 3, 4 and 6 are parallel at A5 = 0: the solver returns the members
                // of the family on a θ6 grid that the arm reaches, which may miss a narrow family (known
                // limitation, docs/robots.md); every solution returned is exact (assert_sane).
                continue;
            }
            assert!(n > 0, "{name}: no solution at A5 = 0, q = {q:?}");
            // The arm joints of the generating configuration are among the solutions.
            let sols = robot.ik(&robot.fk(&q));
            assert!(
                sols.iter()
                    .any(|s| (0..3).all(|i| (s.q[i] - q[i]).abs() < JOINT_TOL)),
                "{name}: {q:?}"
            );
        }
    }
}

#[test]
fn shoulder_singularity_wrist_centre_on_axis_1() {
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    let robot = preset("kr30l16").unwrap();
    let o = robot.spec().opw;
    let (psi3, kappa) = (o.a2.atan2(o.c3), o.a2.hypot(o.c3));
    let mut found = 0;
    for _ in 0..500 {
        let mut q = random_q(&robot, &mut rng);
        // model θ2 = A2 + π/2; choose θ3 so that c2 sin θ2 + κ sin(θ2 + θ3 + ψ3) + a1 = 0
        let theta2 = q[1] + FRAC_PI_2;
        let s = -(o.a1 + o.c2 * theta2.sin()) / kappa;
        if s.abs() > 1.0 {
            continue;
        }
        q[2] = s.asin() - theta2 - psi3;
        if !robot.within_limits(&q) {
            continue;
        }
        let flange = robot.fk_flange(&q);
        let wrist = flange.translation.vector - flange.rotation * Vector3::x() * o.c4;
        assert!(
            wrist.xy().norm() < 1e-12,
            "wrist centre {wrist:?} not on axis 1"
        );
        found += 1;
        assert!(
            assert_sane(&robot, &robot.fk(&q), "shoulder singularity") > 0,
            "{q:?}"
        );
    }
    assert!(found > 50, "only {found} shoulder-singular samples");
}

#[test]
fn unreachable_and_non_finite_poses_give_no_solution() {
    for name in PRESET_NAMES {
        let robot = preset(name).unwrap();
        for p in [[10.0, 0.0, 0.0], [0.0, 0.0, 50.0], [-3.0, 4.0, -20.0]] {
            let pose = Isometry3::translation(p[0], p[1], p[2]);
            assert!(robot.ik(&pose).is_empty(), "{name}: {p:?}");
        }
        let nan = Isometry3::translation(f64::NAN, 0.0, 1.0);
        assert!(robot.ik(&nan).is_empty());
        assert!(robot.fk(&[f64::NAN; 6]).translation.vector.x.is_nan());
    }
    // Stretched arm just beyond reach: nothing; poses the arm cannot reach within its limits: nothing.
    let robot = preset("kr30l16").unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    for _ in 0..2000 {
        let p: [f64; 3] = std::array::from_fn(|_| rng.random_range(-4.0..4.0));
        let r = UnitQuaternion::from_euler_angles(
            rng.random_range(-PI..PI),
            rng.random_range(-1.5..1.5),
            rng.random_range(-PI..PI),
        );
        assert_sane(
            &robot,
            &Isometry3::from_parts(Translation3::new(p[0], p[1], p[2]), r),
            "random pose",
        );
    }
}

#[test]
fn ptp_time_hand_computed_cases() {
    use racingline::kinematics::metrics::{ptp_joint_time, ptp_time, ptp_time_synchronised};
    // Triangular: d = 1 ≤ v²/a = 4/4 = 1: T = 2 sqrt(d/a) = 2 sqrt(1/4) = 1.
    assert_eq!(ptp_joint_time(1.0, 2.0, 4.0), 1.0);
    assert_eq!(ptp_joint_time(-0.25, 2.0, 4.0), 0.5);
    // Trapezoidal: d = 3 > v²/a = 1/2: T = d/v + v/a = 3 + 0.5.
    assert_eq!(ptp_joint_time(3.0, 1.0, 2.0), 3.5);
    // Both formulas meet at d = v²/a: 2 sqrt(v²/a²) = 2v/a = v/a + v/a.
    assert!((ptp_joint_time(0.25 + 1e-12, 1.0, 4.0) - 0.5).abs() < 1e-11);
    // The segment time is the slowest joint.
    let (v, a) = (
        [2.0, 1.0, 1.0, 1.0, 1.0, 1.0],
        [4.0, 2.0, 1.0, 1.0, 1.0, 1.0],
    );
    let q0 = [0.0; 6];
    assert_eq!(ptp_time(&q0, &[1.0, 3.0, 0.0, 0.0, 0.0, 0.0], &v, &a), 3.5);
    assert_eq!(ptp_time(&q0, &[1.0, 0.0, 0.0, 0.0, 0.0, 0.0], &v, &a), 1.0);
    // KR 30 L16, A1 by 0.5 rad: v²/a = 1.74²/4.36 = 0.69440 > 0.5 → 2 sqrt(0.5/4.36) = 2 · 0.3386427 = 0.6772855
    let robot = preset("kr30l16").unwrap();
    let t = robot.ptp_time(&q0, &[0.5, 0.0, 0.0, 0.0, 0.0, 0.0]);
    assert!((t - 0.677_285_5).abs() < 1e-7, "{t}");
    // A6 by 3 rad: v²/a = 4.34²/17.45 = 1.0794 < 3 → 3/4.34 + 4.34/17.45 = 0.691244 + 0.248711 = 0.939955...
    let t = robot.ptp_time(&q0, &[0.0, 0.0, 0.0, 0.0, 0.0, 3.0]);
    assert!(
        (t - (3.0 / 4.34 + 4.34 / 17.45)).abs() < 1e-15 && (t - 0.939_955_5).abs() < 1e-6,
        "{t}"
    );
    // Synchronised: joint 1 d = 1, v = 1, a = 1 (alone: 2 s); joint 2 d = 1, v = 0.5, a = 10 (alone: 2.05 s).
    // Shared profile: V = min(1, 0.5) = 0.5, A = min(1, 10) = 1, V²/A = 0.25 < 1 → 1/0.5 + 0.5/1 = 2.5 s.
    let (v, a) = (
        [1.0, 0.5, 1.0, 1.0, 1.0, 1.0],
        [1.0, 10.0, 1.0, 1.0, 1.0, 1.0],
    );
    let q1 = [1.0, 1.0, 0.0, 0.0, 0.0, 0.0];
    assert!((ptp_time(&q0, &q1, &v, &a) - 2.05).abs() < 1e-15);
    assert_eq!(ptp_time_synchronised(&q0, &q1, &v, &a), 2.5);
    assert_eq!(ptp_time_synchronised(&q0, &q0, &v, &a), 0.0);
}

#[test]
fn metrics_are_symmetric_and_zero_on_identical_configurations() {
    let robot = preset("kr30l16").unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let metrics = [
        Metric::CSpaceDistance,
        Metric::WeightedCSpaceDistance([2.0, 1.0, 1.0, 0.5, 0.5, 0.0]),
        Metric::PtpTime,
        Metric::PtpTimeSynchronised,
    ];
    for _ in 0..1000 {
        let (a, b) = (random_q(&robot, &mut rng), random_q(&robot, &mut rng));
        for m in &metrics {
            assert_eq!(robot.metric(m, &a, &b), robot.metric(m, &b, &a), "{m:?}");
            assert_eq!(robot.metric(m, &a, &a), 0.0, "{m:?}");
            assert!(robot.metric(m, &a, &b) >= 0.0);
        }
        assert!(robot.ptp_time_synchronised(&a, &b) >= robot.ptp_time(&a, &b) - 1e-12);
        let d: f64 = (0..6).map(|i| (a[i] - b[i]).powi(2)).sum::<f64>().sqrt();
        assert!((robot.cspace_distance(&a, &b) - d).abs() < 1e-15);
    }
}

/// The stick model's wrist centre is `c4` behind the flange along axis 6 (the solver's FK), the TCP and
/// flange points are FK's, and the lengths between the arm's joints are the OPW lengths, for every preset
/// and a moved base.
#[test]
fn link_points_agree_with_forward_kinematics() {
    let base = Isometry3::from_parts(
        Translation3::new(0.4, -0.3, 0.2),
        UnitQuaternion::from_euler_angles(0.0, 0.0, 0.7),
    );
    for (seed, name) in PRESET_NAMES.iter().enumerate() {
        let robot = preset(name).unwrap().with_base(base).unwrap();
        let g = robot.spec().opw;
        let mut rng = ChaCha8Rng::seed_from_u64(seed as u64 + 500);
        for _ in 0..200 {
            let q = random_q(&robot, &mut rng);
            let p = robot.link_points(&q);
            let tool0 = robot.fk_flange(&q) * robot.spec().flange.in_tool0().inverse();
            let axis6 = tool0.rotation * Vector3::z();
            let wrist = tool0.translation.vector - g.c4 * axis6;
            assert!((p[6].coords - robot.fk_flange(&q).translation.vector).norm() < 1e-12);
            assert!((p[7].coords - robot.fk(&q).translation.vector).norm() < 1e-12);
            assert!((p[0].coords - base.translation.vector).norm() < 1e-12);
            if robot.spec().kinematics != KinematicModel::Opw {
                // The wrist centre and the OPW lengths exist on OPW arms only (UR arms: tests/ur_kinematics.rs).
                continue;
            }
            assert!(
                (p[5].coords - wrist).norm() < 1e-9,
                "{name}: wrist {:?} vs {:?}",
                p[5],
                wrist
            );
            assert!(((p[1] - p[0]).norm() - g.c1).abs() < 1e-12);
            assert!(((p[3] - p[2]).norm() - g.c2).abs() < 1e-12);
            assert!(((p[4] - p[3]).norm() - g.a2.abs()).abs() < 1e-12);
            assert!(((p[5] - p[4]).norm() - g.c3).abs() < 1e-12);
        }
    }
}
