//! `racingline` at a fixed work budget (issue 16's quality study): deterministic, so variants of the
//! solver can be compared on a loaded machine.
//!
//! ```text
//! cargo run --release -p racingline --example tspn_work -- [--work N] [--seeds 0,1] [--algorithm A]
//!     [--tune key=value,...] [--trace] FILE...
//! ```
//!
//! `--work N`: point constrictions per search thread ([`SolveSettings::work`]; default 2·10⁶; `none`: the
//! default stopping rule). One line
//! per instance and seed, tab-separated: file, algorithm, seed, work, length, constrictions, feasible.
//! `--tune`: the study knobs ([`IlsTuning`], [`SolveSettings::tuning`]; a bad knob is an error naming it);
//! `--trace`: stage seconds and search counters on stderr ([`SolveSettings::trace`]). No time is printed
//! on stdout: the figure is the length at equal work.

use racingline::io::read_instance;
use racingline::tspn::{solve, verify_tour, IlsTuning, SolveSettings};

fn main() -> std::process::ExitCode {
    match run() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("tspn_work: {e}");
            std::process::ExitCode::FAILURE
        }
    }
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut work: Option<u64> = Some(2_000_000);
    let mut seeds = vec![0u64];
    let mut algorithm = "racingline".to_string();
    let mut tuning = IlsTuning::default();
    let mut trace = false;
    let mut files = Vec::new();
    let mut i = 0;
    while i < args.len() {
        let value = || {
            args.get(i + 1)
                .cloned()
                .ok_or(format!("{}: needs a value", args[i]))
        };
        match args[i].as_str() {
            "--work" => {
                work = Some(value()?)
                    .filter(|v| v != "none")
                    .map(|v| v.parse())
                    .transpose()?
            }
            "--seeds" => {
                seeds = value()?
                    .split(',')
                    .map(|s| s.parse())
                    .collect::<Result<_, _>>()?
            }
            "--algorithm" => algorithm = value()?,
            "--tune" => tuning = value()?.parse()?,
            "--trace" => {
                trace = true;
                i += 1;
                continue;
            }
            f => {
                files.push(f.to_string());
                i += 1;
                continue;
            }
        }
        i += 2;
    }
    for f in &files {
        let inst = read_instance(std::path::Path::new(f))?;
        for &seed in &seeds {
            let s = SolveSettings {
                algorithm: algorithm.parse()?,
                seed,
                work,
                tuning: tuning.clone(),
                trace,
                ..Default::default()
            };
            let r = solve(&inst.regions, &s)?;
            let ok = verify_tour(&inst.regions, &r.order, &r.points, r.length).is_ok();
            println!(
                "{f}\t{algorithm}\t{seed}\t{work:?}\t{:.6}\t{}\t{ok}",
                r.length, r.counts.constrictions
            );
        }
    }
    Ok(())
}
