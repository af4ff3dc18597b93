//! Planner tests: paths in a shelf cell re-checked by an independent computation (link solids posed here
//! from the chain's frames, capsules as sampled balls, exact point-to-box distances), determinism per seed.

use nalgebra::{Isometry3, Point3, Vector3};
use rand::{Rng, SeedableRng};

use super::planner::{plan, PlannerSettings};
use super::*;
use crate::budget::Budget;
use crate::kinematics::chain::SerialChain;
use crate::kinematics::{preset, Joints};

/// A shelf in front of the robot: two boards and a divider, plus a post (all boxes: centre, half sizes).
pub(super) fn shelf_boxes() -> Vec<(Point3<f64>, Vector3<f64>)> {
    vec![
        (Point3::new(1.7, 0.0, 0.6), Vector3::new(0.25, 0.7, 0.02)),
        (Point3::new(1.7, 0.0, 1.2), Vector3::new(0.25, 0.7, 0.02)),
        (Point3::new(1.7, 0.0, 0.9), Vector3::new(0.25, 0.02, 0.3)),
        (Point3::new(1.95, 0.0, 0.9), Vector3::new(0.02, 0.7, 0.9)),
        (Point3::new(0.9, 1.0, 0.8), Vector3::new(0.1, 0.1, 0.8)),
    ]
}

fn solids(boxes: &[(Point3<f64>, Vector3<f64>)]) -> Vec<Solid> {
    boxes
        .iter()
        .enumerate()
        .map(|(i, (c, h))| {
            Solid::new(
                format!("box{i}"),
                Shape::Box {
                    size: [2.0 * h.x, 2.0 * h.y, 2.0 * h.z],
                },
                Isometry3::translation(c.x, c.y, c.z),
            )
        })
        .collect()
}

fn point_box(p: &Point3<f64>, c: &Point3<f64>, h: &Vector3<f64>) -> f64 {
    let d = (p - c).abs() - h;
    d.map(|x| x.max(0.0)).norm()
}

/// Balls covering a capsule-shaped link solid (capsule, sphere; a cylinder by its enclosing capsule).
fn balls(s: &Solid, frame: &Isometry3<f64>) -> Vec<(Point3<f64>, f64)> {
    let (r, len) = match s.shape {
        Shape::Capsule { radius, length } => (radius, length),
        Shape::Sphere { radius } => (radius, 0.0),
        Shape::Cylinder { radius, length } => (radius, length),
        _ => return Vec::new(),
    };
    let n = (len / 0.002).ceil().max(1.0) as usize;
    (0..=n)
        .map(|k| {
            let z = -len / 2.0 + len * k as f64 / n as f64;
            (frame * s.pose * Point3::new(0.0, 0.0, z), r)
        })
        .collect()
}

/// The smallest distance from the robot's moving link solids and its tool (a capsule from the flange to
/// the tip) to the boxes and the floor, by this test's own geometry.
fn independent_clearance(
    chain: &SerialChain,
    links: &LinkModel,
    tool: &ToolBody,
    q: &Joints,
) -> f64 {
    let f = chain.frames(q);
    let mut bs = Vec::new();
    for (i, ls) in links.links.iter().enumerate().skip(1) {
        for s in ls {
            bs.extend(balls(s, &f[i - 1]));
        }
    }
    let shaft = Solid::capsule_between(
        "t",
        Point3::new(0.0, 0.0, tool.radius),
        Point3::new(0.0, 0.0, tool.length - tool.radius),
        tool.radius,
    );
    bs.extend(balls(&shaft, &f[6]));
    let boxes = shelf_boxes();
    bs.iter()
        .map(|(p, r)| {
            let b = boxes
                .iter()
                .map(|(c, h)| point_box(p, c, h))
                .fold(f64::INFINITY, f64::min);
            b.min(p.z) - r
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn planned_paths_pass_an_independent_recheck_and_repeat_per_seed() {
    let robot = preset("kr30l16").unwrap();
    let chain = SerialChain::from_opw(robot.spec());
    let links = LinkModel::preset("kr30l16").unwrap();
    let tool = ToolBody {
        tip_length: 0.25,
        ..ToolBody::new(0.25, 0.012)
    };
    let model = CollisionModel::new(
        chain.clone(),
        Isometry3::identity(),
        &links,
        Some(&tool),
        &solids(&shelf_boxes()),
        None,
        CollisionSettings::default(),
    )
    .unwrap();
    let (lo, hi) = (robot.spec().min, robot.spec().max);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let mut free = || loop {
        let q: Joints = std::array::from_fn(|j| rng.random_range(lo[j].max(-2.5)..hi[j].min(2.5)));
        if model.check(&q, Mode::Supporting).is_none() {
            return q;
        }
    };
    let (mut planned, mut detours) = (0, 0);
    for _ in 0..6 {
        // Pairs whose straight motion collides: the planner must find a detour.
        let (a, b) = loop {
            let (a, b) = (free(), free());
            if model.check_motion(&a, &b, Mode::Supporting).is_err() {
                break (a, b);
            }
        };
        let settings = PlannerSettings::default();
        let p = plan(
            &model,
            &a,
            &b,
            &lo,
            &hi,
            Mode::Supporting,
            &settings,
            &Budget::unlimited(),
        )
        .unwrap_or_else(|e| panic!("{e}"));
        planned += 1;
        detours += usize::from(p.waypoints.len() > 2);
        assert_eq!((p.waypoints[0], *p.waypoints.last().unwrap()), (a, b));
        assert!(p.clearance >= 0.005, "{}", p.clearance);
        // Independent re-check: 0.5 mrad joint steps; the sampled balls may sit 1 mm inside the capsules'
        // surface between samples, the path keeps the 5 mm margin, so > 3.5 mm is required.
        for w in p.waypoints.windows(2) {
            let n = (w[0]
                .iter()
                .zip(&w[1])
                .map(|(x, y)| (y - x).abs())
                .fold(0.0, f64::max)
                / 5e-4)
                .ceil() as usize;
            for k in 0..=n.max(1) {
                let t = k as f64 / n.max(1) as f64;
                let q: Joints = std::array::from_fn(|j| w[0][j] + t * (w[1][j] - w[0][j]));
                let c = independent_clearance(&chain, &links, &tool, &q);
                assert!(c > 0.0035, "path leaves the margin at {q:?}: {c}");
            }
        }
        // Same seed, same path.
        let again = plan(
            &model,
            &a,
            &b,
            &lo,
            &hi,
            Mode::Supporting,
            &settings,
            &Budget::unlimited(),
        )
        .unwrap();
        assert_eq!(again.waypoints, p.waypoints);
    }
    assert_eq!(planned, 6);
    assert_eq!(detours, 6, "every pair needs a detour");
}

#[test]
fn failures_are_typed() {
    let robot = preset("kr30l16").unwrap();
    let chain = SerialChain::from_opw(robot.spec());
    let wall = Solid::new(
        "wall",
        Shape::Box {
            size: [0.1, 6.0, 6.0],
        },
        Isometry3::translation(2.6, 0.0, 1.0),
    );
    let post = |y: f64| {
        Solid::new(
            "post",
            Shape::Box {
                size: [0.3, 0.3, 6.0],
            },
            Isometry3::translation(0.0, y, 1.0),
        )
    };
    let model = CollisionModel::new(
        chain,
        Isometry3::identity(),
        &LinkModel::preset("kr30l16").unwrap(),
        None,
        &[wall, post(1.6), post(-1.6)],
        None,
        CollisionSettings::default(),
    )
    .unwrap();
    let (lo, hi) = (robot.spec().min, robot.spec().max);
    let s = PlannerSettings {
        max_iterations: 50,
        ..Default::default()
    };
    let inside: Joints = [0.0, -0.2, 0.0, 0.0, 0.0, 0.0];
    let e = plan(
        &model,
        &inside,
        &inside,
        &lo,
        &hi,
        Mode::Supporting,
        &s,
        &Budget::unlimited(),
    )
    .unwrap_err();
    assert!(
        matches!(&e, planner::PlanFailure::StartInCollision(c) if c.b == "wall"),
        "{e}"
    );
    let out: Joints = [9.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let e = plan(
        &model,
        &out,
        &inside,
        &lo,
        &hi,
        Mode::Supporting,
        &s,
        &Budget::unlimited(),
    )
    .unwrap_err();
    assert!(
        matches!(e, planner::PlanFailure::OutsideLimits(0, _)),
        "{e}"
    );
    // In front of and behind the wall: no path through it; reported with the obstruction and the budget.
    let front: Joints = [0.0, -1.57, 1.57, 0.0, 0.5, 0.0];
    let back: Joints = [3.1, -1.57, 1.57, 0.0, 0.5, 0.0];
    let stop = std::sync::atomic::AtomicBool::new(true);
    let e = plan(
        &model,
        &front,
        &back,
        &lo,
        &hi,
        Mode::Supporting,
        &s,
        &Budget::new(None, Some(&stop)),
    );
    match e {
        Ok(p) => assert!(p.waypoints.len() > 2, "a detour around the wall"),
        Err(planner::PlanFailure::NotFound {
            termination,
            direct,
            ..
        }) => {
            assert_eq!(termination, crate::budget::Termination::Interrupted);
            assert!(!direct.contact.a.is_empty(), "{direct:?}");
        }
        Err(e) => panic!("{e}"),
    }
}
