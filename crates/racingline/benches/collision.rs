//! Collision-check throughput (issue 13, "Speed of checks") on the benchmark cell
//! `benchmarks/collision/kr30_boxes_mesh.json` (KR 30 L16 link model, 0.25 m × 12 mm tool, 20 boxes and a
//! closed 10 000-triangle torus). Run on an idle machine, one core:
//! `taskset -c 0 cargo bench -p racingline --bench collision`. Prints, per group, the time per 1000 calls:
//! - `check/random_x1000`: boolean checks of random configurations (target ≥ 2·10⁵/s: ≤ 5 ms per 1000);
//! - `check/near_torus_x1000`: configurations with a solid within 5 cm of the torus (target ≤ 20 µs each:
//!   ≤ 20 ms per 1000);
//! - `clearance/random_x1000`, `clearance/near_torus_x1000`: exact clearance with the closest pair;
//! - `motion/near_x100`: certified motion checks of 100 motions starting near obstacles.
//!
//! Fixed work for instruction counts (repeatable on a loaded machine): with `COLLISION_WORK` set to
//! `random`, `near`, `near_check` (`check`: the first pair with its distance), `clearance`, `motion` or
//! `planner` (and `COLLISION_N`, the number of calls or of
//! planner pairs) the binary runs that work once in [`measured`] and prints its verdicts instead of
//! benchmarking; count with
//! `valgrind --tool=callgrind --collect-atstart=no --toggle-collect='*measured*' target/release/deps/collision-HASH`
//! (benchmarks/collision/README.md).

use std::hint::black_box;
use std::path::{Path, PathBuf};

use criterion::{criterion_group, Criterion, Throughput};
use nalgebra::Isometry3;
use racingline::budget::Budget;
use racingline::collision::planner::{plan, PlannerSettings};
use racingline::collision::{CollisionModel, CollisionSettings, LinkModel, Mode, Solid, ToolBody};
use racingline::kinematics::{preset, Joints};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The benchmark cell file (`make_cells.py`'s format) as a collision model and its joint limits.
fn load_cell(file: &str) -> (CollisionModel, Joints, Joints) {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../benchmarks/collision");
    let cell: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join(file)).unwrap()).unwrap();
    let robot = preset(cell["robot"].as_str().unwrap()).unwrap();
    let num = |v: &serde_json::Value| v.as_f64().unwrap();
    let obstacles: Vec<Solid> = cell["obstacles"]
        .as_array()
        .unwrap()
        .iter()
        .map(|o| {
            let xyz: Vec<f64> = o["xyz"].as_array().unwrap().iter().map(num).collect();
            let shape = match o.get("box") {
                Some(b) => {
                    let s: Vec<f64> = b.as_array().unwrap().iter().map(num).collect();
                    racingline::collision::Shape::Box {
                        size: [s[0], s[1], s[2]],
                    }
                }
                None => racingline::io::stl::read_stl(
                    &dir.join(Path::new(o["stl"].as_str().unwrap())),
                    1.0,
                )
                .unwrap(),
            };
            Solid::new(
                o["name"].as_str().unwrap(),
                shape,
                Isometry3::translation(xyz[0], xyz[1], xyz[2]),
            )
        })
        .collect();
    let tool = ToolBody::new(num(&cell["tool"]["length"]), num(&cell["tool"]["radius"]));
    let model = CollisionModel::new(
        robot.chain(),
        robot.spec().base,
        &LinkModel::for_robot(&robot).unwrap(),
        Some(&tool),
        &obstacles,
        None,
        CollisionSettings::default(),
    )
    .unwrap();
    let (lo, hi) = (robot.spec().min, robot.spec().max);
    (model, lo, hi)
}

fn random_q(rng: &mut ChaCha8Rng, lo: &Joints, hi: &Joints) -> Joints {
    std::array::from_fn(|j| rng.random_range(lo[j].max(-3.14)..hi[j].min(3.14)))
}

/// `n` random configurations with the closest solid of the cell `obstacle` within `within` m.
fn near(
    model: &CollisionModel,
    lo: &Joints,
    hi: &Joints,
    obstacle: &str,
    within: f64,
    n: usize,
) -> Vec<Joints> {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut out = Vec::new();
    while out.len() < n {
        let q = random_q(&mut rng, lo, hi);
        let c = model.clearance(&q, Mode::Supporting);
        if c.b == obstacle && c.distance < within {
            out.push(q);
        }
    }
    out
}

/// `n` motions starting 0–10 cm beyond the margin, each joint moving up to 0.4 rad.
fn near_motions(
    model: &CollisionModel,
    lo: &Joints,
    hi: &Joints,
    n: usize,
) -> Vec<(Joints, Joints)> {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let mut motions = Vec::new();
    while motions.len() < n {
        let q0 = random_q(&mut rng, lo, hi);
        let d = model.clearance(&q0, Mode::Supporting).distance;
        if d > 0.005 && d < 0.1 {
            let q1: Joints =
                std::array::from_fn(|j| (q0[j] + rng.random_range(-0.4..0.4)).clamp(lo[j], hi[j]));
            motions.push((q0, q1));
        }
    }
    motions
}

fn checks(c: &mut Criterion) {
    let (model, lo, hi) = load_cell("kr30_boxes_mesh.json");
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let random: Vec<Joints> = (0..1000).map(|_| random_q(&mut rng, &lo, &hi)).collect();
    let torus = near(&model, &lo, &hi, "torus", 0.05, 1000);
    let mut g = c.benchmark_group("check");
    g.throughput(Throughput::Elements(1000));
    for (name, qs) in [("random_x1000", &random), ("near_torus_x1000", &torus)] {
        g.bench_function(name, |b| {
            b.iter(|| {
                qs.iter()
                    .filter(|q| model.collides(black_box(q), Mode::Supporting))
                    .count()
            })
        });
    }
    g.finish();
    let mut g = c.benchmark_group("clearance");
    g.throughput(Throughput::Elements(1000));
    for (name, qs) in [("random_x1000", &random), ("near_torus_x1000", &torus)] {
        g.bench_function(name, |b| {
            b.iter(|| {
                qs.iter()
                    .map(|q| model.clearance(black_box(q), Mode::Supporting).distance)
                    .sum::<f64>()
            })
        });
    }
    g.finish();
    let motions = near_motions(&model, &lo, &hi, 100);
    let mut g = c.benchmark_group("motion");
    g.throughput(Throughput::Elements(100));
    g.sample_size(10);
    g.bench_function("near_x100", |b| {
        b.iter(|| {
            motions
                .iter()
                .filter(|(a, q)| {
                    model
                        .check_motion(black_box(a), q, Mode::Supporting)
                        .is_ok()
                })
                .count()
        })
    });
    g.finish();
}

/// Start/goal pairs on the shelf cell as `bench_planner.py` draws them (both at least 1 mm beyond the
/// margin, the straight motion colliding), from this crate's generator.
fn planner_pairs(
    model: &CollisionModel,
    limits: (&Joints, &Joints),
    n: usize,
) -> Vec<(Joints, Joints)> {
    let (lo, hi) = limits;
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut free = || loop {
        let q = random_q(&mut rng, lo, hi);
        if model.clearance(&q, Mode::Supporting).distance >= 0.006 {
            return q;
        }
    };
    let mut out = Vec::new();
    while out.len() < n {
        let (a, b) = (free(), free());
        if model.check_motion(&a, &b, Mode::Supporting).is_err() {
            out.push((a, b));
        }
    }
    out
}

/// What one fixed-work run computes: verdicts and work counts, printed so that runs can be compared.
#[derive(Debug, Default)]
struct Outcome {
    hits: usize,
    sum: f64,
    iterations: usize,
    evaluations: usize,
    configurations: usize,
    certified: usize,
    certified_samples: usize,
    cut_edges: usize,
}

/// The measured work (callgrind's `--toggle-collect='*measured*'`); setup stays outside.
#[inline(never)]
fn measured(
    work: &str,
    model: &CollisionModel,
    qs: &[Joints],
    pairs: &[(Joints, Joints)],
    lo: &Joints,
    hi: &Joints,
) -> Outcome {
    let mut o = Outcome::default();
    match work {
        "near_check" => {
            o.hits = qs
                .iter()
                .filter(|q| model.check(black_box(q), Mode::Supporting).is_some())
                .count()
        }
        "random" | "near" => {
            o.hits = qs
                .iter()
                .filter(|q| model.collides(black_box(q), Mode::Supporting))
                .count()
        }
        "clearance" => {
            o.sum = qs
                .iter()
                .map(|q| model.clearance(black_box(q), Mode::Supporting).distance)
                .sum()
        }
        "motion" => {
            for (a, b) in pairs {
                match model.check_motion(black_box(a), b, Mode::Supporting) {
                    Ok(c) => o.sum += c,
                    Err(_) => o.hits += 1,
                }
            }
        }
        _ => {
            let settings = PlannerSettings::default();
            for (i, (a, b)) in pairs.iter().enumerate() {
                let s = PlannerSettings {
                    seed: i as u64 + 1,
                    ..settings.clone()
                };
                match plan(
                    model,
                    a,
                    b,
                    lo,
                    hi,
                    Mode::Supporting,
                    &s,
                    &Budget::unlimited(),
                ) {
                    Ok(p) => {
                        o.hits += 1;
                        o.iterations += p.work.iterations;
                        o.evaluations += p.work.evaluations;
                        o.configurations += p.checks.configurations;
                        o.certified += p.checks.certified;
                        o.certified_samples += p.checks.certified_samples;
                        o.cut_edges += p.checks.cut_edges;
                        o.sum += p
                            .waypoints
                            .windows(2)
                            .map(|w| model.displacement_bound(&w[0], &w[1]))
                            .sum::<f64>();
                    }
                    Err(e) => eprintln!("pair {i}: {e}"),
                }
            }
        }
    }
    o
}

/// Runs the fixed work named by `COLLISION_WORK` (module docs).
fn fixed_work(work: &str) {
    let n: usize = std::env::var("COLLISION_N")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1000);
    let cell = if work == "planner" {
        "kr30_shelf.json"
    } else {
        "kr30_boxes_mesh.json"
    };
    let (model, lo, hi) = load_cell(cell);
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let (mut qs, mut pairs) = (Vec::new(), Vec::new());
    match work {
        "random" | "clearance" => qs = (0..n).map(|_| random_q(&mut rng, &lo, &hi)).collect(),
        "near" | "near_check" => qs = near(&model, &lo, &hi, "torus", 0.05, n),
        "motion" => pairs = near_motions(&model, &lo, &hi, n),
        "planner" => pairs = planner_pairs(&model, (&lo, &hi), n),
        _ => panic!(
            "COLLISION_WORK: unknown work {work:?} (random, near, near_check, clearance, motion, planner)"
        ),
    }
    let o = measured(work, &model, &qs, &pairs, &lo, &hi);
    println!("{work} n={n}: {o:?}");
}

fn main() {
    if let Ok(work) = std::env::var("COLLISION_WORK") {
        fixed_work(&work);
        return;
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}

criterion_group!(benches, checks);
