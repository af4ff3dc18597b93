//! The certified check of sampled trajectories against dense sampling of their polylines.

use rand::{Rng, SeedableRng};

use super::tests::{cluttered_cell, model_with};
use super::*;
use crate::kinematics::{preset, Joints};

/// A random walk of `n` samples from a free `q0`, steps up to `step` rad per joint.
fn walk(rng: &mut rand_chacha::ChaCha8Rng, q0: Joints, n: usize, step: f64) -> Vec<Joints> {
    let mut out = vec![q0];
    let mut v: Joints = std::array::from_fn(|_| rng.random_range(-step..step));
    for _ in 1..n {
        let last = *out.last().unwrap();
        for x in v.iter_mut() {
            *x = (*x + rng.random_range(-0.3 * step..0.3 * step)).clamp(-step, step);
        }
        out.push(std::array::from_fn(|j| last[j] + v[j]));
    }
    out
}

#[test]
fn the_sampled_check_misses_nothing_on_the_polyline() {
    let model = model_with(&cluttered_cell(), None, Some(0.0));
    let robot = preset("kr30l16").unwrap();
    let (lo, hi) = (robot.spec().min, robot.spec().max);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let (mut free, mut hits, mut tried) = (0, 0, 0);
    while tried < 60 {
        let q0: Joints = std::array::from_fn(|j| rng.random_range(lo[j].max(-2.0)..hi[j].min(2.0)));
        if model.check(&q0, Mode::Processing).is_some() {
            continue;
        }
        tried += 1;
        let qs = walk(&mut rng, q0, 40, 0.03);
        let verdict = model.check_samples(&qs, Mode::Processing);
        // Reference: every piece sampled every 1 mm of its displacement bound.
        let mut first_hit = None;
        let mut min_clear = f64::INFINITY;
        'pieces: for k in 0..qs.len() - 1 {
            let n = (model.displacement_bound(&qs[k], &qs[k + 1]) / 0.001)
                .ceil()
                .max(1.0) as usize;
            for i in 0..=n {
                let t = i as f64 / n as f64;
                let q: Joints = std::array::from_fn(|j| qs[k][j] + t * (qs[k + 1][j] - qs[k][j]));
                if model.check(&q, Mode::Processing).is_some() {
                    first_hit = Some(k as f64 + t);
                    break 'pieces;
                }
                if i % 5 == 0 {
                    min_clear = min_clear.min(model.clearance(&q, Mode::Processing).distance);
                }
            }
        }
        match verdict {
            Ok(bound) => {
                free += 1;
                assert!(
                    first_hit.is_none(),
                    "missed a collision on piece {first_hit:?}"
                );
                assert!(bound >= model.settings().margin && bound <= min_clear + 1e-9);
            }
            Err(c) => {
                hits += usize::from(first_hit.is_some());
                // The first refusal is never after the first contact dense sampling finds.
                if let Some(at) = first_hit {
                    let refused = c.sample as f64 + c.contact.fraction;
                    assert!(refused <= at + 1e-9, "{refused} after {at}");
                }
                assert!(
                    c.contact.contact.distance
                        < model.settings().margin + 2.0 * MOTION_TOLERANCE + 1e-9
                );
            }
        }
    }
    assert!(
        free > 10 && hits > 10,
        "too few informative walks: {free} free, {hits} hits"
    );
}

#[test]
fn samples_on_one_segment_agree_with_the_motion_check() {
    let model = model_with(&cluttered_cell(), None, Some(0.0));
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(8);
    let (mut agree, mut tried) = (0, 0);
    while tried < 40 {
        let q0: Joints = std::array::from_fn(|_| rng.random_range(-1.5..1.5));
        let q1: Joints = std::array::from_fn(|j| q0[j] + rng.random_range(-0.6..0.6));
        if model.check(&q0, Mode::Supporting).is_some() {
            continue;
        }
        tried += 1;
        let qs: Vec<Joints> = (0..=25)
            .map(|i| {
                let t = i as f64 / 25.0;
                std::array::from_fn(|j| q0[j] + t * (q1[j] - q0[j]))
            })
            .collect();
        let a = model.check_motion(&q0, &q1, Mode::Supporting).is_ok();
        let b = model.check_samples(&qs, Mode::Supporting).is_ok();
        // Both are certified: a sampled "free" is a motion-check "free" up to the grazing tolerance.
        if b {
            assert!(
                a || model
                    .check_motion(&q0, &q1, Mode::Supporting)
                    .unwrap_err()
                    .contact
                    .distance
                    >= model.settings().margin - 1e-9
            );
        }
        agree += usize::from(a == b);
    }
    assert!(agree >= 30, "{agree} of 40 agree");
}

/// Points on the surface of `shape` in its frame (corners, rims, caps, vertices): the points whose
/// motion the certified check's per-solid bounds must cover.
fn surface_points(shape: &Shape) -> Vec<nalgebra::Point3<f64>> {
    use nalgebra::Point3;
    let ring = |r: f64, z: f64| -> Vec<Point3<f64>> {
        (0..8)
            .map(|k| {
                let a = k as f64 * std::f64::consts::FRAC_PI_4;
                Point3::new(r * a.cos(), r * a.sin(), z)
            })
            .collect()
    };
    match shape {
        Shape::Box { size } => (0..8)
            .map(|k| {
                let s = |i: usize| if k >> i & 1 == 1 { 0.5 } else { -0.5 };
                Point3::new(s(0) * size[0], s(1) * size[1], s(2) * size[2])
            })
            .collect(),
        Shape::Cylinder { radius, length } => [ring(*radius, length / 2.0), ring(*radius, -length / 2.0)].concat(),
        Shape::Capsule { radius, length } => {
            let h = length / 2.0;
            let mut p = [ring(*radius, h), ring(*radius, -h)].concat();
            p.extend([Point3::new(0.0, 0.0, h + radius), Point3::new(0.0, 0.0, -h - radius)]);
            p
        }
        Shape::Sphere { radius } => [ring(*radius, 0.0), vec![Point3::new(0.0, 0.0, *radius)]].concat(),
        Shape::Convex { points } => points.clone(),
        Shape::Mesh { vertices, .. } => vertices.clone(),
    }
}

#[test]
fn per_solid_motion_bounds_cover_every_point_of_each_solid() {
    // The certified check steps by each solid's own bound from the current sample
    // (`motion.rs`, `Group::moved`); here the solids are posed from the model's public `solids` at the
    // sample and further along the segment, and every surface point must have moved no farther.
    let model = model_with(&cluttered_cell(), None, Some(0.0));
    let robot = preset("kr30l16").unwrap();
    let (lo, hi) = (robot.spec().min, robot.spec().max);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(17);
    let n = model.moving_count(Mode::Supporting);
    let mut tight = 0usize;
    for _ in 0..300 {
        let q0: Joints = std::array::from_fn(|j| rng.random_range(lo[j].max(-3.0)..hi[j].min(3.0)));
        let q1: Joints = std::array::from_fn(|j| q0[j] + rng.random_range(-1.5..1.5));
        let t = rng.random_range(0.0..1.0);
        let groups = model.groups_at(&q0, &q1, Mode::Supporting, t);
        assert_eq!(groups.len(), n);
        let at = |u: f64| -> Joints { std::array::from_fn(|j| q0[j] + u * (q1[j] - q0[j])) };
        let before = model.solids(&at(t), Mode::Supporting);
        for tau in [1e-3, 0.05, 0.2, 1.0 - t] {
            let after = model.solids(&at(t + tau), Mode::Supporting);
            for (k, g) in groups.iter().enumerate() {
                let (a, b) = (&before[before.len() - n + k], &after[after.len() - n + k]);
                let moved = surface_points(&a.shape)
                    .iter()
                    .map(|p| (b.pose * p - a.pose * p).norm())
                    .fold(0.0, f64::max);
                let bound = g.moved(tau);
                assert!(moved <= bound + 1e-12, "{}: moved {moved} > bound {bound} over {tau}", a.name);
                // The axis-distance bound is below the whole-segment one somewhere (it is the point).
                tight += usize::from(g.lin * tau + 0.5 * g.grow * tau * tau < g.rate * tau);
            }
        }
    }
    assert!(tight > 0);
}
