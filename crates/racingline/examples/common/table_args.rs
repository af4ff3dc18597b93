//! The arguments of the Table 7.4 examples (`sequence_table`, `collision_table`):
//! `[--fast] [--metric=cspace|time] [SCENARIO [STRATEGY...]]`.
use racingline::strategy::Strategy;

/// What to run.
pub struct TableArgs {
    /// `c1+c2` with `Coarsening::FAST`.
    pub fast: bool,
    /// `cspace`, `time` or both.
    pub metrics: Vec<String>,
    /// The built-in scenarios (both when none is given).
    pub scenarios: Vec<String>,
    /// The strategies (all three when none is given).
    pub strategies: Vec<Strategy>,
}

/// The arguments of this process.
pub fn table_args() -> racingline::Result<TableArgs> {
    let all: Vec<String> = std::env::args().skip(1).collect();
    let fast = all.iter().any(|a| a == "--fast");
    let metrics: Vec<String> = match all.iter().find_map(|a| a.strip_prefix("--metric=")) {
        Some(m) => vec![m.to_string()],
        None => vec!["cspace".into(), "time".into()],
    };
    let args: Vec<String> = all.into_iter().filter(|a| !a.starts_with("--")).collect();
    let scenarios: Vec<String> = match args.first() {
        Some(s) => vec![s.clone()],
        None => vec!["plastic-cover".into(), "dashboard-casing".into()],
    };
    let strategies: Vec<Strategy> = if args.len() > 1 {
        args[1..]
            .iter()
            .map(|s| s.parse())
            .collect::<racingline::Result<_>>()?
    } else {
        vec![Strategy::C1, Strategy::C1C2, Strategy::C1PlusC2]
    };
    Ok(TableArgs {
        fast,
        metrics,
        scenarios,
        strategies,
    })
}
