//! Table 7.1's CIH→C3-Opt at the dissertation's accuracies (issue 17): CIH with ε = μ = 0.01, then C3-Opt
//! with ε = μ = 20 (Section 7.1.2: "The C3-Opt was executed with the following parameters: ε=20 and
//! μ=20"), against racingline's `cih+c3opt` default (ε = μ = 1e-4 × the bounding-box diagonal in both),
//! each finished by the fine mRBA polish that `solve` applies. Deviation from Gentilini's optima.
//!
//! ```text
//! cargo run --release -p racingline --example c3opt_accuracy -- benchmarks/instances/gentilini
//! ```

use racingline::geometry::closed_length;
use racingline::io::{read_gentilini_optima, read_instance};
use racingline::tpp::{mrba, Euclidean, RbaSettings};
use racingline::tspn::{c3opt, cih, instance_scale, Budget, C3OptSettings, CihSettings, Counts};
use rand::SeedableRng;
use std::path::Path;

fn run(regions: &[racingline::geometry::Shape], cih_acc: f64, c3_acc: f64, scale: f64) -> f64 {
    let step = Euclidean::new(regions);
    let budget = Budget::unlimited();
    let mut counts = Counts::default();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0);
    let s = CihSettings {
        rba: RbaSettings::new(cih_acc, cih_acc),
        trial: RbaSettings::new(50.0 * cih_acc, cih_acc),
        random_pick: false,
    };
    let t = cih(&step, &s, &mut rng, &budget, &mut counts);
    let c = C3OptSettings {
        rba: RbaSettings::new(c3_acc, c3_acc),
        mu: c3_acc,
    };
    let mut t = c3opt(&step, t, &c, &budget, &mut counts);
    mrba(
        &step,
        &mut t,
        &RbaSettings::new(1e-10 * scale, 1e-10 * scale),
    );
    closed_length(&t.places)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::args()
        .nth(1)
        .unwrap_or("benchmarks/instances/gentilini".into());
    let dir = Path::new(&dir);
    let optima = read_gentilini_optima(&dir.join("optima.csv"))?;
    println!(
        "instance       optimum   default_dev%  eps=mu=20_dev%  (CIH at 0.01 in the second column)"
    );
    let (mut sum_a, mut sum_b, mut max_a, mut max_b) = (0.0, 0.0, 0.0f64, 0.0f64);
    for (name, opt) in &optima {
        let inst = read_instance(&dir.join(format!("{name}.dat")))?;
        let scale = instance_scale(&inst.regions);
        let a = run(&inst.regions, 1e-4 * scale, 1e-4 * scale, scale);
        let b = run(&inst.regions, 0.01, 20.0, scale);
        let dev = |l: f64| 100.0 * (l - opt.optimal_length) / opt.optimal_length;
        let (da, db) = (dev(a), dev(b));
        println!("{name:<14} {:<9.3} {da:<13.4} {db:<.4}", opt.optimal_length);
        sum_a += da;
        sum_b += db;
        max_a = max_a.max(da);
        max_b = max_b.max(db);
    }
    let n = optima.len() as f64;
    println!(
        "mean           {:<9} {:<13.4} {:.4}",
        "",
        sum_a / n,
        sum_b / n
    );
    println!("max            {:<9} {max_a:<13.4} {max_b:.4}", "");
    Ok(())
}
