//! IK and FK throughput of the `kr30l16` preset without criterion, for a CPU-time cross-check of the
//! benchmark on a busy machine: `cargo run --release -p racingline --example kinematics_throughput -- ik 1000000`
//! under `time` (user seconds / calls = CPU time per call). Modes: `ik`, `fk`.

use racingline::kinematics::{preset, Joints};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mode = args.get(1).map_or("ik", String::as_str).to_string();
    let calls: usize = args
        .get(2)
        .and_then(|s| s.parse().ok())
        .unwrap_or(1_000_000);
    let robot = preset("kr30l16").expect("preset");
    let s = robot.spec();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let qs: Vec<Joints> = (0..1000)
        .map(|_| std::array::from_fn(|i| rng.random_range(s.min[i]..=s.max[i])))
        .collect();
    let poses: Vec<_> = qs.iter().map(|q| robot.fk(q)).collect();
    let start = Instant::now();
    let mut count = 0usize;
    for k in 0..calls {
        if mode == "fk" {
            count += usize::from(std::hint::black_box(robot.fk(&qs[k % 1000])).translation.x > 0.0);
        } else {
            count += robot.ik(std::hint::black_box(&poses[k % 1000])).len();
        }
    }
    let secs = start.elapsed().as_secs_f64();
    println!(
        "{mode}: {calls} calls in {secs:.3} s wall = {:.0} calls/s ({count})",
        calls as f64 / secs
    );
}
