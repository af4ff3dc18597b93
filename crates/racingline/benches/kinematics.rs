//! IK and FK calls per second for the `kr30l16` preset (robot-model issue; results in
//! benchmarks/RESULTS.md, section "Robot model"). Run: `cargo bench -p racingline --bench kinematics`.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use racingline::kinematics::{preset, Joints, Metric};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const N: usize = 1000;

fn random_configurations(n: usize) -> Vec<Joints> {
    let robot = preset("kr30l16").unwrap();
    let (lo, hi) = (robot.spec().min, robot.spec().max);
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    (0..n)
        .map(|_| std::array::from_fn(|i| rng.random_range(lo[i]..=hi[i])))
        .collect()
}

fn kinematics(c: &mut Criterion) {
    let robot = preset("kr30l16").unwrap();
    let qs = random_configurations(N);
    let poses: Vec<_> = qs.iter().map(|q| robot.fk(q)).collect();

    let mut g = c.benchmark_group("kr30l16");
    g.throughput(Throughput::Elements(N as u64));
    g.bench_function("fk_x1000", |b| {
        b.iter(|| {
            for q in &qs {
                black_box(robot.fk(black_box(q)));
            }
        })
    });
    g.bench_function("ik_x1000", |b| {
        b.iter(|| {
            let mut count = 0;
            for pose in &poses {
                count += robot.ik(black_box(pose)).len();
            }
            black_box(count)
        })
    });
    g.bench_function("ptp_time_x1000", |b| {
        b.iter_batched(
            || qs.clone(),
            |qs| {
                let t: f64 = qs
                    .windows(2)
                    .map(|w| robot.metric(&Metric::PtpTime, &w[0], &w[1]))
                    .sum();
                black_box(t)
            },
            BatchSize::SmallInput,
        )
    });
    g.finish();
}

criterion_group!(benches, kinematics);
criterion_main!(benches);
