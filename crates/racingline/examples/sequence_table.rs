//! Table 7.4 of the dissertation for the built-in scenarios: `c1`, `c1-c2`, `c1+c2` with both metrics.
//!
//! `cargo run --release --example sequence_table [-- [--fast] [--metric=cspace|time] SCENARIO [STRATEGY...]]`
//! (`--fast`: `c1+c2` with the coarse stage accuracies of `Coarsening::FAST` instead of full accuracy;
//! `SCENARIO` may be `NAME-solids`, collision checking on: `task/scenario_solids.rs`, `collision_table`).
//! Besides the costs and the wall time it prints the work: Stage 3 evaluations (one IK call each) and
//! full trackings, which do not depend on the machine's load.
#[path = "common/table_args.rs"]
mod table_args;

use racingline::strategy::{
    parse_metric, sequence, verify_sequence, Coarsening, SequenceSettings, Strategy,
};
use racingline::task::Scenario;

fn main() -> racingline::Result<()> {
    let table_args::TableArgs {
        fast,
        metrics,
        scenarios,
        strategies,
    } = table_args::table_args()?;
    for name in &scenarios {
        let sc = Scenario::builtin(name)?;
        for metric in &metrics {
            println!("{name}, minimising {metric}:");
            println!(
                "  {:<7} {:>10} {:>9} {:>11} {:>9} {:>6} {:>6} {:>9} {:>7} check",
                "strategy",
                "cart. m",
                "time s",
                "cspace rad",
                "calc s",
                "iters",
                "rej.",
                "stage3",
                "tracks"
            );
            for &st in &strategies {
                let mut settings = SequenceSettings::new(st, parse_metric(metric)?);
                if fast {
                    settings.coarsening = Coarsening::FAST;
                }
                let r = sequence(&sc, &settings, None)?;
                let ok = match verify_sequence(&sc, &r) {
                    Ok(()) => "ok".to_string(),
                    Err(e) => e,
                };
                println!(
                    "  {:<7} {:>10.3} {:>9.3} {:>11.3} {:>9.2} {:>6} {:>6} {:>9} {:>7} {}",
                    st.name(),
                    r.costs.cartesian_m,
                    r.costs.time_s,
                    r.costs.cspace_rad,
                    r.seconds,
                    r.history.len().saturating_sub(1),
                    r.counts.rejected,
                    r.counts.configurations,
                    r.counts.trackings,
                    ok
                );
                if std::env::var("RL_DEBUG").is_ok() {
                    let h: Vec<String> = r.history.iter().map(|c| format!("{c:.4}")).collect();
                    println!("    history {}", h.join(" "));
                    println!("    counts {:?}", r.counts);
                    println!("    order {:?}", r.order);
                }
                if let (Strategy::C1, Some(l)) = (st, r.c1_layered) {
                    println!(
                        "  {:<7} {:>10.3} {:>9.3} {:>11.3}   (c1 entries, layered-graph configurations)",
                        "c1+lg", l.cartesian_m, l.time_s, l.cspace_rad
                    );
                }
            }
        }
    }
    Ok(())
}
