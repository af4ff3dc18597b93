//! The sampled re-check against the collision model's own distances on random configurations of the
//! plastic cover with its board and the floor, and against hand-computed cases.

use super::*;
use crate::collision::Solid;
use crate::task::Scenario;
use nalgebra::Isometry3;
use rand::{Rng, SeedableRng};

#[test]
fn the_bounds_hold_the_models_clearance_and_the_verdicts_agree() {
    let sc = Scenario::builtin("plastic-cover-solids").unwrap();
    let model = crate::task::collision_model(&sc.cell, &sc.solids).unwrap();
    let (lo, hi) = (sc.cell.robot().spec().min, sc.cell.robot().spec().max);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(13);
    let (mut free, mut hit, mut above) = (0, 0, 0.0f64);
    for _ in 0..150 {
        let q: Joints = std::array::from_fn(|j| rng.random_range(lo[j].max(-3.1)..hi[j].min(3.1)));
        for mode in [Mode::Processing, Mode::Supporting] {
            let s = sampled_clearance(&model, &q, mode, 0.002).unwrap();
            let c = model.clearance(&q, mode);
            // The model's distances of the flange cylinder are the library's GJK, which stops at an upper
            // bound: measured up to 11 µm above the sampled upper bound (link4 / link6).
            assert!(
                s.lower <= c.distance + 1e-9 && c.distance <= s.upper.max(0.0) + 5e-5,
                "{q:?} {mode:?}: {s:?} vs {c:?}"
            );
            above = above.max(c.distance - s.upper.max(0.0));
            match s.verdict {
                SampledVerdict::Free => free += 1,
                SampledVerdict::Collides => hit += 1,
                SampledVerdict::Undecided => continue,
            }
            assert_eq!(
                model.collides(&q, mode),
                s.verdict == SampledVerdict::Collides,
                "{q:?} {mode:?}: {s:?}"
            );
        }
        let tip = tip_of(&model, &q).unwrap();
        assert!((tip.coords - sc.cell.tip(&q)).norm() < 1e-9, "{q:?}");
    }
    assert!(free > 30 && hit > 30, "{free} free, {hit} in collision");
    println!("{free} free, {hit} in collision; the model's clearance at most {above:.1e} m above the sampled upper bound");
    assert_eq!(
        sampled_clearance(&model, &sc.cell.home, Mode::Processing, 0.0).unwrap_err(),
        "spacing = 0: must be a positive length in m"
    );
}

#[test]
fn hand_computed_distances_and_containment() {
    let at = |x: f64, y: f64, z: f64| Isometry3::translation(x, y, z);
    let cyl = Solid::new(
        "c",
        Shape::Cylinder {
            radius: 0.1,
            length: 0.2,
        },
        at(0.0, 0.0, 0.0),
    );
    let bx = Solid::new(
        "b",
        Shape::Box {
            size: [0.2, 0.4, 0.6],
        },
        at(1.0, 0.0, 0.0),
    );
    assert!(
        (distance_to(&cyl, &Point3::new(0.4, 0.0, 0.3)).unwrap() - 0.3f64.hypot(0.2)).abs() < 1e-12
    );
    assert_eq!(
        distance_to(&cyl, &Point3::new(0.05, 0.0, 0.05)).unwrap(),
        0.0
    );
    assert!(
        (distance_to(&bx, &Point3::new(1.5, 0.5, 0.0)).unwrap() - 0.4f64.hypot(0.3)).abs() < 1e-12
    );
    // Every surface sample of the box lies on its surface and within `cover` of every surface point.
    let (pts, r, cover) = samples(&bx, 0.05).unwrap();
    assert_eq!((r, cover), (0.0, 0.05));
    assert!(pts
        .iter()
        .all(|p| distance_to(&bx, &(bx.pose * p)).unwrap() < 1e-12));
    let probe = Point3::new(0.1, 0.123, -0.271);
    let nearest = pts
        .iter()
        .map(|p| (p - probe).norm())
        .fold(f64::INFINITY, f64::min);
    assert!(nearest <= cover, "{nearest}");
    let mesh = Solid::new(
        "m",
        Shape::Convex {
            points: vec![Point3::origin(); 4],
        },
        at(0.0, 0.0, 0.0),
    );
    assert_eq!(
        samples(&mesh, 0.01).unwrap_err(),
        "m: convex solids are not re-checked by sampling"
    );
}
