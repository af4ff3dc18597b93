//! Scale benchmark of `racingline` (issue 16): length, time and peak memory at a series of time limits.
//!
//! ```text
//! cargo run --release -p racingline --example tspn_scale -- FILE|--disks N [--limits 1,3,10] [--algorithm A]
//! ```
//!
//! `FILE` is any instance `read_instance` reads (e.g. `../shared/bench-data/cetsp/scale/usa13509.cetsp`);
//! `--disks N` makes N seeded random disks in a square (the stop-at-the-limit check of 10⁵ disks). One
//! independent solve per limit; each line: limit, wall seconds, status, length, and the process's peak
//! resident memory so far (VmHWM from /proc/self/status, Linux).

use racingline::geometry::{Disk, Shape};
use racingline::io::read_instance;
use racingline::tspn::{solve, verify_tour, SolveSettings};
use rand::{Rng, SeedableRng};
use std::time::Instant;

fn peak_mib() -> String {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|kb| kb.parse::<f64>().ok())
        })
        .map_or_else(|| "?".into(), |kb| format!("{:.0}", kb / 1024.0))
}

fn random_disks(n: usize) -> Vec<Shape> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(16);
    let side = (n as f64).sqrt() * 10.0;
    (0..n)
        .map(|_| {
            let (x, y) = (rng.random_range(0.0..side), rng.random_range(0.0..side));
            Shape::Disk(Disk::new(x, y, rng.random_range(0.0..5.0)))
        })
        .collect()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut limits = vec![1.0, 3.0, 10.0];
    let mut algorithm = "racingline".to_string();
    let mut regions = None;
    let mut i = 0;
    while i < args.len() {
        match args[i].as_str() {
            "--limits" => {
                i += 1;
                limits = args[i]
                    .split(',')
                    .map(|s| s.parse())
                    .collect::<Result<_, _>>()?;
            }
            "--algorithm" => {
                i += 1;
                algorithm = args[i].clone();
            }
            "--disks" => {
                i += 1;
                regions = Some(random_disks(args[i].parse()?));
            }
            file => regions = Some(read_instance(std::path::Path::new(file))?.regions),
        }
        i += 1;
    }
    let regions =
        regions.ok_or("usage: tspn_scale FILE|--disks N [--limits 1,3,10] [--algorithm A]")?;
    println!("regions {}  algorithm {algorithm}", regions.len());
    println!("limit_s  wall_s  status      length            feasible  peak_MiB");
    for limit in limits {
        let s = SolveSettings {
            algorithm: algorithm.parse()?,
            time_limit: Some(limit),
            ..Default::default()
        };
        let t0 = Instant::now();
        let r = solve(&regions, &s)?;
        let wall = t0.elapsed().as_secs_f64();
        let ok = verify_tour(&regions, &r.order, &r.points, r.length).is_ok();
        println!(
            "{limit:<8} {wall:<7.2} {:<11} {:<17.6} {ok:<9} {}",
            r.status.name(),
            r.length,
            peak_mib()
        );
    }
    Ok(())
}
