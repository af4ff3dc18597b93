//! Table 7.4 of the dissertation with collision checking on (issue 13): `c1`, `c1-c2`, `c1+c2` with both
//! metrics on each built-in scenario as built in (no solids) and as `NAME-solids` (its workpiece's body and
//! the floor, besides the robot's links and the tool body: `task/scenario_solids.rs`), side by side.
//!
//! `cargo run --release --example collision_table [-- [--fast] [--metric=cspace|time] [SCENARIO [STRATEGY...]]]`
//! (`--fast`: `c1+c2` with `Coarsening::FAST`, as `sequence_table`).
//!
//! Per strategy, one row without and one with solids: the three costs (the supporting cost the metric
//! minimises, the Cartesian length), the work (Stage 3 evaluations, full trackings: they do not depend on
//! the machine's load), how many IK solutions the collision filter was asked about (every `Cell::ik`
//! call: the baseline, Component2's stages and the trackings; two threads may solve one pose twice, so
//! this varies by a few per million between runs) and how many distinct configurations it removed,
//! `verify_sequence`, and the
//! re-check of every chosen entry and exit configuration — both runs' — against the solids by
//! `verify::sampled` (1 mm sampling, distances of its own; processing mode, as the filter) with the tool
//! tip of the model's posed solids against the OPW FK. Then whether the order and the entries changed, and
//! which tasks' entries did; and the configurations the filter removed, re-checked the same way and
//! counted by their closest pair (what the solids took away). Wall seconds are printed (`calc s`) but are not figures on a loaded machine.
#[path = "common/table_args.rs"]
mod table_args;

use racingline::collision::{CollisionModel, Mode};
use racingline::strategy::{
    parse_metric, sequence, verify_sequence, Coarsening, SequenceResult, SequenceSettings, Strategy,
};
use racingline::task::{collision_model, FilterCounts, Scenario};
use racingline::verify::sampled::{sampled_clearance, tip_of, SampledVerdict};

/// Sampling of the re-check, m.
const SPACING: f64 = 0.001;

/// The re-check of a result's entry and exit configurations: how many are free, the closest one, the
/// first that is not free, the largest tip difference.
struct Recheck {
    free: usize,
    total: usize,
    closest: Option<(f64, String)>,
    not_free: Vec<String>,
    tip_error: f64,
}

fn recheck(sc: &Scenario, model: &CollisionModel, r: &SequenceResult) -> Result<Recheck, String> {
    let mut out = Recheck {
        free: 0,
        total: 0,
        closest: None,
        not_free: Vec::new(),
        tip_error: 0.0,
    };
    for e in &r.entries {
        for (which, q) in [("q", &e.q), ("q_exit", &e.q_exit)] {
            let s = sampled_clearance(model, q, Mode::Processing, SPACING)?;
            let name = &sc.tasks[e.task].name;
            let what = format!(
                "{:.1} mm {}/{} ({name} {which})",
                1e3 * s.upper,
                s.pair[0],
                s.pair[1]
            );
            out.total += 1;
            match s.verdict {
                SampledVerdict::Free => out.free += 1,
                v => out.not_free.push(format!("{v:?}: {what}")),
            }
            if out.closest.as_ref().is_none_or(|(d, _)| s.upper < *d) {
                out.closest = Some((s.upper, what));
            }
            let tip = tip_of(model, q).ok_or("the model has no tool tip")?;
            out.tip_error = out.tip_error.max((tip.coords - sc.cell.tip(q)).norm());
        }
    }
    Ok(out)
}

fn recheck_text(c: &Result<Recheck, String>) -> String {
    match c {
        Err(e) => format!("recheck failed: {e}"),
        Ok(c) => {
            let mut s = format!("{}/{} free", c.free, c.total);
            if let Some((_, what)) = &c.closest {
                s += &format!(", closest {what}");
            }
            for n in &c.not_free {
                s += &format!("; {n}");
            }
            s + &format!("; tip vs OPW {:.0e} m", c.tip_error)
        }
    }
}

/// What the filter removed, re-checked: the count per closest pair and how many the re-check does not
/// find in collision.
fn removed_text(model: &CollisionModel, refused: &[racingline::kinematics::Joints]) -> String {
    let mut by_pair: std::collections::BTreeMap<String, usize> = Default::default();
    let mut not_colliding = Vec::new();
    for q in refused {
        match sampled_clearance(model, q, Mode::Processing, SPACING) {
            Ok(s) => {
                *by_pair
                    .entry(format!("{}/{}", s.pair[0], s.pair[1]))
                    .or_default() += 1;
                if s.verdict != SampledVerdict::Collides {
                    not_colliding.push(format!("{:?} {:.2} mm", s.verdict, 1e3 * s.upper));
                }
            }
            Err(e) => not_colliding.push(e),
        }
    }
    let mut pairs: Vec<(String, usize)> = by_pair.into_iter().collect();
    pairs.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
    let list: Vec<String> = pairs.iter().map(|(p, n)| format!("{p} {n}")).collect();
    let verdict = if not_colliding.is_empty() {
        format!("all {} collide", refused.len())
    } else {
        format!(
            "NOT in collision by the re-check: {}",
            not_colliding.join(", ")
        )
    };
    format!(
        "removed, by closest pair (re-check): {}; {verdict}",
        list.join(", ")
    )
}

/// The tasks whose entry (k, direction, q to 1e-9) differs between `a` and `b`.
fn changed(sc: &Scenario, a: &SequenceResult, b: &SequenceResult) -> Vec<String> {
    let mut out = Vec::new();
    for e in &a.entries {
        let f = b
            .entries
            .iter()
            .find(|f| f.task == e.task)
            .expect("same tasks");
        let same = (e.k - f.k).abs() < 1e-9
            && e.direction == f.direction
            && (0..6).all(|i| (e.q[i] - f.q[i]).abs() < 1e-9);
        if !same {
            out.push(sc.tasks[e.task].name.clone());
        }
    }
    out
}

fn row(
    label: &str,
    r: &SequenceResult,
    filter: Option<(usize, usize, usize)>,
    check: &str,
    re: &str,
) {
    let (asked, removed) = filter.map_or(("-".into(), "-".into()), |(a, _, b)| {
        (a.to_string(), b.to_string())
    });
    println!(
        "  {:<7} {:<7} {:>8.3} {:>8.3} {:>10.3} {:>8.2} {:>8} {:>7} {:>9} {:>8} {check}; {re}",
        r.strategy.name(),
        label,
        r.costs.cartesian_m,
        r.costs.time_s,
        r.costs.cspace_rad,
        r.seconds,
        r.counts.configurations,
        r.counts.trackings,
        asked,
        removed,
    );
}

fn check_text(sc: &Scenario, r: &SequenceResult) -> String {
    match verify_sequence(sc, r) {
        Ok(()) => "check ok".into(),
        Err(e) => format!("check FAILED: {e}"),
    }
}

fn table(
    name: &str,
    metrics: &[String],
    strategies: &[Strategy],
    fast: bool,
) -> racingline::Result<()> {
    let plain = Scenario::builtin(name)?;
    let mut solid = Scenario::builtin(&format!("{name}-solids"))?;
    let counts: std::sync::Arc<FilterCounts> =
        solid.cell.count_filter().expect("a cell with solids");
    // The re-check's own model, built afresh from the solids (not the filter's instance).
    let model = collision_model(&solid.cell, &solid.solids)?;
    for metric in metrics {
        println!("{name}, minimising {metric}; without solids vs {name}-solids:");
        println!(
            "  {:<7} {:<7} {:>8} {:>8} {:>10} {:>8} {:>8} {:>7} {:>9} {:>8} check; recheck",
            "strategy",
            "solids",
            "cart. m",
            "time s",
            "cspace rad",
            "calc s",
            "stage3",
            "tracks",
            "IK asked",
            "removed"
        );
        for &st in strategies {
            let mut settings = SequenceSettings::new(st, parse_metric(metric)?);
            if fast {
                settings.coarsening = Coarsening::FAST;
            }
            let a = sequence(&plain, &settings, None)?;
            counts.reset();
            let b = sequence(&solid, &settings, None)?;
            let filter = counts.get();
            let refused = counts.refused();
            let (ca, cb) = (check_text(&plain, &a), check_text(&solid, &b));
            row(
                "without",
                &a,
                None,
                &ca,
                &recheck_text(&recheck(&plain, &model, &a)),
            );
            row(
                "with",
                &b,
                Some(filter),
                &cb,
                &recheck_text(&recheck(&solid, &model, &b)),
            );
            let moved = changed(&plain, &a, &b);
            println!(
                "  {:<7} same order: {}; same entries: {}",
                "",
                if a.order == b.order { "yes" } else { "no" },
                if moved.is_empty() {
                    "yes".to_string()
                } else {
                    format!(
                        "no ({} of {}: {})",
                        moved.len(),
                        a.entries.len(),
                        moved.join(", ")
                    )
                }
            );
            if !refused.is_empty() {
                println!("  {:<7} {}", "", removed_text(&model, &refused));
            }
        }
    }
    Ok(())
}

fn main() {
    if let Err(e) = run() {
        eprintln!("collision_table: {e}");
        std::process::exit(2);
    }
}

fn run() -> racingline::Result<()> {
    let a = table_args::table_args()?;
    for name in &a.scenarios {
        table(name, &a.metrics, &a.strategies, a.fast)?;
    }
    Ok(())
}
