//! Reproduces Tables 7.1 / 7.3 of the dissertation from Rust (no Python needed).
//!
//! `cargo run --release --example tspn_table -- gentilini|mennell [ALGORITHM ...] [--reps N] [--time-limit S]`
//! Prints one line per instance and algorithm (length, deviation from the reference, time per solve,
//! feasibility) and a summary per algorithm. Times are the mean of `--reps` solves (default 20 for
//! Gentilini, 1 for Mennell).
use racingline::io::{read_gentilini_optima, read_instance, read_mennell_best_known};
use racingline::tspn::{solve, verify_tour, SolveSettings};
use std::path::PathBuf;

fn main() {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let mut take = |flag: &str| -> Option<String> {
        let i = args.iter().position(|a| a == flag)?;
        let v = args.get(i + 1).cloned();
        args.drain(i..(i + 2).min(args.len()));
        v
    };
    let reps: Option<usize> = take("--reps").map(|v| v.parse().expect("--reps N"));
    let time_limit: Option<f64> = take("--time-limit").map(|v| v.parse().expect("--time-limit S"));
    let only: Option<String> = take("--only");
    let set = args.first().cloned().unwrap_or_else(|| "gentilini".into());
    let mut algs: Vec<String> = args.iter().skip(1).cloned().collect();
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../benchmarks/instances")
        .join(&set);
    // (instance, reference values...)
    let mut rows: Vec<(String, Vec<f64>)> = Vec::new();
    let ext;
    if set == "gentilini" {
        ext = "dat";
        for (name, o) in read_gentilini_optima(&root.join("optima.csv")).unwrap() {
            rows.push((name, vec![o.optimal_length]));
        }
        rows.sort_by_key(|(n, _)| {
            let s = n.trim_start_matches("tspn2DE");
            let (a, b) = s.split_once('_').unwrap();
            (a.parse::<u32>().unwrap(), b.parse::<u32>().unwrap())
        });
        if algs.is_empty() {
            algs = racingline::tspn::ALGORITHM_NAMES
                .iter()
                .map(|s| s.to_string())
                .collect();
        }
    } else {
        ext = "cetsp";
        for (name, b) in read_mennell_best_known(&root.join("best_known.csv")).unwrap() {
            rows.push((name, vec![b.thesis_reference_value, b.best_known_value]));
        }
        if algs.is_empty() {
            algs = vec!["cih".into(), "cih+2impr".into()];
        }
    }
    let reps = reps.unwrap_or(if set == "gentilini" { 20 } else { 1 });
    for alg in &algs {
        let mut devs: Vec<Vec<f64>> = Vec::new();
        let mut times = Vec::new();
        for (name, refs) in &rows {
            if let Some(o) = &only {
                if !name.contains(o.as_str()) {
                    continue;
                }
            }
            let inst = read_instance(&root.join(format!("{name}.{ext}"))).unwrap();
            let s = SolveSettings {
                algorithm: alg.parse().unwrap(),
                time_limit,
                random_pick: std::env::var("RP").ok().map(|v| v == "1"),
                trial_eps: std::env::var("TE").ok().map(|v| v.parse().unwrap()),
                seed: std::env::var("SEED").ok().map_or(0, |v| v.parse().unwrap()),
                ..Default::default()
            };
            let mut res = None;
            let t0 = std::time::Instant::now();
            for _ in 0..reps {
                res = Some(solve(&inst.regions, &s).unwrap());
            }
            let t = t0.elapsed().as_secs_f64() / reps as f64;
            let r = res.unwrap();
            let feasible = verify_tour(&inst.regions, &r.order, &r.points, r.length);
            let d: Vec<f64> = refs.iter().map(|v| 100.0 * (r.length - v) / v).collect();
            let ds: Vec<String> = d.iter().map(|x| format!("{x:8.3}%")).collect();
            if std::env::var("COUNTS").is_ok() {
                eprintln!("{:?}", r.counts);
            }
            println!(
                "{alg:14} {name:20} n={:4} len {:10.4} dev {} t {:12.6} s {:?} {}",
                inst.regions.len(),
                r.length,
                ds.join(" "),
                t,
                r.status,
                if feasible.is_ok() {
                    "feasible".to_string()
                } else {
                    format!("INFEASIBLE {feasible:?}")
                }
            );
            devs.push(d);
            times.push(t);
        }
        let k = times.len() as f64;
        for c in 0..devs.first().map_or(0, |d| d.len()) {
            let mean = devs.iter().map(|d| d[c]).sum::<f64>() / k;
            let max = devs.iter().map(|d| d[c]).fold(f64::NEG_INFINITY, f64::max);
            println!("== {alg} reference {c}: mean dev {mean:.4}% max {max:.4}%");
        }
        println!(
            "== {alg}: mean time {:.4} ms over {} instances",
            1e3 * times.iter().sum::<f64>() / k,
            times.len()
        );
    }
}
