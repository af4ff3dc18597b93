#[path = "../tests/common/cover.rs"]
mod cover;
use racingline::kinematics::Metric;
use racingline::plan::plan;
use racingline::strategy::Strategy;
fn main() {
    let sc = cover::cover();
    let mut settings = cover::quick(Strategy::C1C2, Metric::PtpTime);
    if let Some(it) = std::env::args().nth(1) { settings.smooth.iterations = Some(it.parse().unwrap()); }
    let p = plan(&sc, &settings, None, |_| {}).unwrap_or_else(|e| { println!("ERR {e}"); std::process::exit(1) });
    for t in &p.tasks {
        if let Some(e) = &t.effective {
            println!("{}: {} {} init {:.1} final {:.1} it {} ev {} dev {:?}", sc.tasks[t.task].name, e.motion.name(), e.status, e.initial_max_jerk, e.final_max_jerk, e.iterations, e.work.evaluations, e.max_deviation);
        }
    }
    for n in &p.notes { println!("note: {n}"); }
    println!("verify: {:?}", racingline::verify::check_plan(&sc, &p).map(|s| format!("{s:?}")));
}
