//! Universal Robots IK throughput and URDF loading (issue 14). Run on an idle machine:
//! `cargo bench -p racingline --bench robots`. Prints, per group, the time per 1000 calls; calls per
//! second = 1000 / time. Targets: `ur10e/solver_ik_x1000` (the closed-form solver alone, up to 8
//! solutions) and `ur10e/robot_ik_x1000` (with the shared post-processing: FK re-check, limits and the
//! ±2π variants, 512 solutions per pose on a UR whose joints span ±360°) — target ≥ 5·10⁵ calls/s on one
//! core; `urdf/kr150r3100_2_with_meshes` — target ≤ 100 ms per load.

use std::hint::black_box;
use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use racingline::kinematics::urdf::UrdfOptions;
use racingline::kinematics::{preset, Joints, KinematicModel, Robot};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const N: usize = 1000;

fn ur_ik(c: &mut Criterion) {
    let robot = preset("ur10e").unwrap();
    let KinematicModel::Ur(ur) = robot.spec().kinematics else {
        unreachable!()
    };
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let qs: Vec<Joints> = (0..N)
        .map(|_| std::array::from_fn(|_| rng.random_range(-3.1..3.1)))
        .collect();
    let poses: Vec<_> = qs.iter().map(|q| robot.fk_flange(q)).collect();
    let mut g = c.benchmark_group("ur10e");
    g.throughput(Throughput::Elements(N as u64));
    g.bench_function("solver_ik_x1000", |b| {
        let mut out = Vec::with_capacity(8);
        b.iter(|| {
            let mut count = 0;
            for pose in &poses {
                out.clear();
                ur.inverse_into(black_box(pose), &mut out);
                count += out.len();
            }
            black_box(count)
        })
    });
    g.bench_function("robot_ik_x1000", |b| {
        b.iter(|| {
            let mut count = 0;
            for pose in &poses {
                count += robot.ik_flange(black_box(pose)).len();
            }
            black_box(count)
        })
    });
    g.finish();
}

fn urdf_load(c: &mut Criterion) {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/robots");
    let options = UrdfOptions {
        package_path: vec![data.join("kuka_experimental")],
        ..UrdfOptions::default()
    };
    let path = data.join("kr150r3100_2.urdf");
    let mut g = c.benchmark_group("urdf");
    g.sample_size(20);
    g.bench_function("kr150r3100_2_with_meshes", |b| {
        b.iter(|| {
            let robot = Robot::from_urdf(&path, &options).unwrap();
            let links = robot.spec().urdf.as_ref().unwrap().link_model().unwrap();
            black_box(links)
        })
    });
    g.finish();
}

criterion_group!(benches, ur_ik, urdf_load);
criterion_main!(benches);
