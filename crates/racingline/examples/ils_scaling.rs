//! Scaling of `racingline`'s local search (issue 7): time of one improvement pass and of one kick against n.
//!
//! `cargo run --release --example ils_scaling > benchmarks/ils_scaling.csv`
//!
//! An improvement pass is the local search from a Nearest-Neighbour tour (constricted by mRBA) with every
//! don't-look bit off, run until no improving move remains; a kick is one segment swap plus the local
//! search that repairs it (the mean over 2000 kicks). One thread. Instances: random Close-Enough TSP sets
//! (n disks of radius 5, centres uniform in a square of side 10 sqrt(n), seed 1) for n = 100 ... 1000, and
//! the bundled Mennell instances with 100 ... 1000 regions.
use racingline::geometry::{Disk, Shape};
use racingline::io::read_instance;
use racingline::tpp::{mrba, Euclidean, RbaSettings, Tour};
use racingline::tspn::ils::ils_single;
use racingline::tspn::{
    instance_scale, nearest_neighbour_order, neighbour_lists, BoundingSpheres, Budget, IlsSettings,
};
use rand::{Rng, SeedableRng};
use std::time::Instant;

fn measure(name: &str, regions: &[Shape]) {
    let n = regions.len();
    let step = Euclidean::new(regions);
    let scale = instance_scale(regions);
    let mut start = Tour::from_order(&step, nearest_neighbour_order(&step));
    mrba(
        &step,
        &mut start,
        &RbaSettings::new(1e-4 * scale, 1e-4 * scale),
    );
    let t0 = Instant::now();
    let nb = neighbour_lists(regions, 10);
    let lb = BoundingSpheres::new(regions);
    let t_nb = t0.elapsed().as_secs_f64();
    let mut s = IlsSettings::for_size(n, 1e-7 * scale, scale, 0);
    s.threads = 1;
    s.max_kicks = 0;
    let t0 = Instant::now();
    let (local, _) = ils_single(&step, &start, &nb, &lb, &s, 0, &Budget::unlimited());
    let t_pass = t0.elapsed().as_secs_f64();
    let kicks = 2000;
    s.max_kicks = kicks;
    s.stagnation = usize::MAX;
    let t0 = Instant::now();
    let (_, st) = ils_single(&step, &local, &nb, &lb, &s, 0, &Budget::unlimited());
    let t_kicks = t0.elapsed().as_secs_f64();
    // The second run also repeats the (now trivial) pass from a local optimum: subtract nothing, it is
    // one sweep of the queue.
    println!(
        "{name},{n},{t_nb:.6},{t_pass:.6},{:.9},{},{:.1}",
        t_kicks / st.kicks.max(1) as f64,
        st.kicks,
        st.evaluations as f64 / st.kicks.max(1) as f64
    );
}

fn main() {
    println!("instance,n,neighbour_lists_s,pass_s,kick_s,kicks,evaluations_per_kick");
    for n in (100..=1000).step_by(100) {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let side = 10.0 * (n as f64).sqrt();
        let regions: Vec<Shape> = (0..n)
            .map(|_| {
                Shape::Disk(Disk::new(
                    rng.random_range(0.0..side),
                    rng.random_range(0.0..side),
                    5.0,
                ))
            })
            .collect();
        measure(&format!("random{n}"), &regions);
    }
    let root =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../benchmarks/instances/mennell");
    for name in [
        "team1_100",
        "bubbles3",
        "concentricCircles5",
        "bubbles4",
        "team2_200",
        "bubbles5",
        "team3_300",
        "rotatingDiamonds4",
        "bubbles6",
        "team4_400",
        "bubbles7",
        "bubbles8",
        "team5_499",
        "team6_500",
        "bubbles9",
        "rotatingDiamonds5",
        "bonus1000",
    ] {
        let inst = read_instance(&root.join(format!("{name}.cetsp"))).unwrap();
        measure(name, &inst.regions);
    }
}
