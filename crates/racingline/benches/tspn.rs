//! Criterion benchmarks of the sequencing component: one group per function × instance size.
//!
//! `cargo bench -p racingline --bench tspn`
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use racingline::io::read_instance;
use racingline::tpp::{mrba, Euclidean, RbaSettings, Tour};
use racingline::tspn::{solve, SolveSettings};
use std::hint::black_box;
use std::path::PathBuf;

fn instance(rel: &str) -> Vec<racingline::geometry::Shape> {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../benchmarks/instances")
        .join(rel);
    read_instance(&p).expect("bundled instance").regions
}

fn bench_mrba(c: &mut Criterion) {
    let mut g = c.benchmark_group("mrba");
    for rel in [
        "gentilini/tspn2DE16_1.dat",
        "mennell/bubbles3.cetsp",
        "mennell/bubbles9.cetsp",
    ] {
        let regions = instance(rel);
        let step = Euclidean::new(&regions);
        // A good order (from CIH) with the points reset to the centres: mRBA does the whole placement.
        let order = solve(
            &regions,
            &SolveSettings {
                algorithm: "cih".parse().unwrap(),
                ..Default::default()
            },
        )
        .unwrap()
        .order;
        let settings = RbaSettings::new(1e-4, 1e-4);
        g.bench_with_input(
            BenchmarkId::from_parameter(regions.len()),
            &order,
            |b, order| {
                b.iter(|| {
                    let mut t = Tour::from_order(&step, order.clone());
                    black_box(mrba(&step, &mut t, &settings).cost)
                })
            },
        );
    }
    g.finish();
}

fn bench_solve(c: &mut Criterion) {
    for (alg, rels) in [
        (
            "cih",
            &["gentilini/tspn2DE16_1.dat", "mennell/bubbles3.cetsp"][..],
        ),
        (
            "cih+c3opt",
            &["gentilini/tspn2DE8_1.dat", "gentilini/tspn2DE16_1.dat"][..],
        ),
    ] {
        let mut g = c.benchmark_group(alg);
        g.sample_size(20);
        for rel in rels {
            let regions = instance(rel);
            let s = SolveSettings {
                algorithm: alg.parse().unwrap(),
                ..Default::default()
            };
            g.bench_with_input(
                BenchmarkId::from_parameter(regions.len()),
                &regions,
                |b, r| b.iter(|| black_box(solve(r, &s).unwrap().length)),
            );
        }
        g.finish();
    }
}

criterion_group!(benches, bench_mrba, bench_solve);
criterion_main!(benches);
