//! Structure-aware fuzzing of the core's file readers that the job files reach: scenario files
//! (`Scenario::from_yaml`), robot files (`Robot::from_yaml_str`), Smoothed RBA scenario files
//! (`SmoothScenario::parse`) and plan settings (`PlanSettings::from_json`, then the size check
//! `plan::limits::processing_times` on the parsed scenario). Issue 15 item 9.
//!
//! Each input starts from a valid document, parsed into a YAML tree and mutated in its structure (a value
//! replaced by an extreme number — ±1e308, 1e-300, NaN, ±inf, a 400-digit integer, −1, 0 —, a wrong type,
//! a deep nest, a long list, a key removed, renamed or added, a list item duplicated), written back, then
//! sometimes mutated as text (bytes flipped, cut, spliced, YAML tokens such as aliases inserted). Property:
//! no panic, and every error has a message that names a field or line (`Error::InvalidInput` with a field,
//! or `Error::Parse` naming the file). Seeds are fixed (ChaCha8): a failure reproduces, its input printed.
//!
//! `cargo test --test formats_fuzz` runs 500 inputs per reader; `RACINGLINE_FUZZ_INPUTS=N` sets N per
//! reader for a long run and `RACINGLINE_FUZZ_SEED=K` its chunk (benchmarks/fuzz/run.sh) (`cargo test --release --test formats_fuzz -- --nocapture` prints the counts;
//! benchmarks/RESULTS.md records the runs).

use std::panic::{catch_unwind, AssertUnwindSafe};

use racingline::kinematics::Robot;
use racingline::plan::limits::processing_times;
use racingline::plan::PlanSettings;
use racingline::smoothed::scenario::{SmoothScenario, SMOOTH_SCENARIOS};
use racingline::task::{Scenario, BUILTIN_SCENARIOS};
use racingline::Error;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_norway::{Mapping, Number, Value};

const SMALL_SCENARIO: &str = r#"name: small
robot: kr30l16
tool_length: 0.25
workpiece: {origin: [1.9, 0, 0.5], rpy_deg: [0, 0, 0]}
defaults:
  window_deg: {a: [30, 150], b: [-15, 15], c: [-5, 5]}
  tolerance: {type: disk, radius: 0.002}
tasks:
  - {name: p, kind: point, at: [0.1, 0.1, 0], normal: [0, 0, 1]}
  - {name: s, kind: segment, from: [0, 0, 0], to: [0.1, 0, 0]}
  - name: h
    kind: contour
    curve: {type: circle, center: [0, 0], radius: 0.05}
    direction: either
  - name: q
    kind: contour
    curve: {type: stadium, center: [0.2, 0], length: 0.1, width: 0.04, angle: 0.3}
"#;

const SETTINGS: &str = r#"{"strategy": "c1-c2", "metric": "time", "seed": 0, "time_limit": 30,
 "frequency": 100, "sequence": {"iterations": 20, "time_limit": null},
 "smooth": {"enabled": true, "vias": 24, "iterations": 20, "time_limit": null},
 "tasks": [{"name": "p", "speed": null, "duration": null, "dwell": 0.5, "law": {"type": "min-jerk"}},
           {"name": "s", "speed": 0.05, "duration": null, "dwell": 0, "law": {"type": "trapezoidal", "accel": 0.2, "decel": 0.2}},
           {"name": "h", "speed": null, "duration": 3, "dwell": 0, "law": {"type": "sampled", "t": [0, 0.5, 1], "s": [0, 0.5, 1]}},
           {"name": "q", "speed": 0.1, "duration": null, "dwell": 0, "law": {"type": "min-jerk"}}],
 "slow_down": 1.0}"#;

const ROBOT: &str = include_str!("data/kr30l16.yaml");

/// Inputs per reader (`RACINGLINE_FUZZ_INPUTS`, default 500).
fn inputs() -> usize {
    std::env::var("RACINGLINE_FUZZ_INPUTS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(500)
}

fn extreme(rng: &mut ChaCha8Rng) -> Value {
    let f = |x: f64| Value::Number(Number::from(x));
    match rng.random_range(0..22) {
        0 => f(1e308),
        1 => f(-1e308),
        2 => f(1e-300),
        3 => f(f64::NAN),
        4 => f(f64::INFINITY),
        5 => f(f64::NEG_INFINITY),
        6 => f(-1.0),
        7 => f(0.0),
        8 => Value::Number(Number::from(u64::MAX)),
        9 => Value::Number(Number::from(i64::MIN)),
        10 => Value::String("9".repeat(400)),
        11 => Value::String(String::new()),
        12 => Value::Null,
        13 => Value::Bool(true),
        14 => Value::Sequence(vec![]),
        15 => Value::Mapping(Mapping::new()),
        16 => f(rng.random_range(-1e6..1e6)),
        17 => f(rng.random_range(-2.0..2.0)),
        18 => Value::Number(Number::from(rng.random_range(0u64..10_000_000_000))),
        19 => Value::String("é\u{0}\u{feff}=cmd".into()),
        20 => {
            let mut v = Value::Number(Number::from(1));
            for _ in 0..rng.random_range(10..200) {
                v = Value::Sequence(vec![v]);
            }
            v
        }
        _ => Value::Sequence(vec![f(1e9); rng.random_range(0..50)]),
    }
}

const KEYS: &[&str] = &[
    "name",
    "kind",
    "at",
    "normal",
    "from",
    "to",
    "curve",
    "type",
    "radius",
    "center",
    "vertices",
    "length",
    "width",
    "angle",
    "tolerance",
    "window_deg",
    "direction",
    "robot",
    "tool_length",
    "home_deg",
    "workpiece",
    "origin",
    "rpy_deg",
    "tasks",
    "defaults",
    "opw",
    "offsets",
    "joint_limits",
    "min",
    "max",
    "speed",
    "duration",
    "dwell",
    "law",
    "vias",
    "frequency",
    "seed",
    "iterations",
    "time_limit",
    "slow_down",
    "accel",
    "decel",
    "blend",
    "t",
    "s",
    "tool_mount",
    "xyz",
    "reference",
    "corner_radius",
    "height",
];

/// One structural edit at a random node of `v`.
fn mutate_tree(v: &mut Value, rng: &mut ChaCha8Rng, depth: usize) {
    let descend = depth < 8 && rng.random_bool(0.7);
    match v {
        Value::Mapping(m) if !m.is_empty() => {
            let i = rng.random_range(0..m.len());
            let key = m.keys().nth(i).cloned().expect("index in range");
            if descend {
                if let Some(child) = m.get_mut(&key) {
                    return mutate_tree(child, rng, depth + 1);
                }
            }
            match rng.random_range(0..4) {
                0 => {
                    m.remove(&key);
                }
                1 => {
                    let k = KEYS[rng.random_range(0..KEYS.len())];
                    m.insert(Value::String(k.into()), extreme(rng));
                }
                2 => {
                    let val = m.remove(&key).expect("present");
                    let k = KEYS[rng.random_range(0..KEYS.len())];
                    m.insert(Value::String(k.into()), val);
                }
                _ => {
                    m.insert(key, extreme(rng));
                }
            }
        }
        Value::Sequence(s) if !s.is_empty() => {
            let i = rng.random_range(0..s.len());
            if descend {
                return mutate_tree(&mut s[i], rng, depth + 1);
            }
            match rng.random_range(0..4) {
                0 => {
                    s.remove(i);
                }
                1 => {
                    let item = s[i].clone();
                    let n = rng.random_range(1..40);
                    s.extend(std::iter::repeat_n(item, n));
                }
                2 => s.push(extreme(rng)),
                _ => s[i] = extreme(rng),
            }
        }
        _ => *v = extreme(rng),
    }
}

const TOKENS: &[&str] = &[
    "&a ",
    "*a",
    "!!str ",
    "!!binary ",
    "~",
    ".nan",
    "-.inf",
    "1e999",
    "\n  - ",
    ": ",
    "{",
    "}",
    "[",
    "]",
    "\"",
    "'",
    "#",
    "\t",
    "\r\n",
    "\u{feff}",
    "\u{0}",
    "é",
    "<<: *a\n",
    "? ",
    "---\n",
    "...\n",
    "%YAML 1.2\n",
];

/// Byte- and token-level edits of the written document.
fn mutate_text(text: &mut Vec<u8>, rng: &mut ChaCha8Rng) {
    for _ in 0..rng.random_range(1..4) {
        if text.is_empty() {
            text.push(b'{');
        }
        let i = rng.random_range(0..text.len());
        match rng.random_range(0..5) {
            0 => text[i] ^= 1 << rng.random_range(0..8),
            1 => text.truncate(i),
            2 => {
                let t = TOKENS[rng.random_range(0..TOKENS.len())];
                text.splice(i..i, t.bytes());
            }
            3 => {
                let j = rng
                    .random_range(i..text.len().min(i + 64) + 1)
                    .min(text.len());
                let piece: Vec<u8> = text[i..j].to_vec();
                text.splice(i..i, piece);
            }
            _ => {
                let j = rng.random_range(i..text.len() + 1);
                text.drain(i..j);
            }
        }
    }
}

/// A mutated document from `seed` (YAML text; JSON settings are YAML too).
fn input(seed: &str, rng: &mut ChaCha8Rng) -> String {
    let mut v: Value = serde_norway::from_str(seed).expect("seed parses");
    for _ in 0..rng.random_range(1..4) {
        mutate_tree(&mut v, rng, 0);
    }
    let mut text = serde_norway::to_string(&v)
        .expect("a tree writes")
        .into_bytes();
    if rng.random_bool(0.3) {
        mutate_text(&mut text, rng);
    }
    String::from_utf8_lossy(&text).into_owned()
}

/// An error must say what is wrong: a field (`InvalidInput`) or the file and line (`Parse`).
fn check_error(e: &Error, file: &str, text: &str) {
    match e {
        Error::InvalidInput { field, reason, .. } => {
            assert!(
                !field.is_empty() && !reason.is_empty(),
                "{e}\n--- input:\n{text}"
            )
        }
        Error::Parse { path, .. } => assert_eq!(path, file, "{e}\n--- input:\n{text}"),
        Error::Infeasible(m) => assert!(!m.is_empty(), "{e}"),
        Error::Io { .. } => panic!("no file is read: {e}\n--- input:\n{text}"),
        _ => {}
    }
}

/// Offset of the generator seeds (`RACINGLINE_FUZZ_SEED`, default 0): chunks of a long run with different
/// offsets fuzz different inputs.
fn seed_offset() -> u64 {
    std::env::var("RACINGLINE_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0)
}

/// Runs `read` on `n` inputs made from `seeds`; returns the number accepted.
fn fuzz(
    name: &str,
    seeds: &[&str],
    seed: u64,
    n: usize,
    json: bool,
    read: impl Fn(&str) -> Option<Error>,
) -> usize {
    let mut rng = ChaCha8Rng::seed_from_u64(seed.wrapping_add(seed_offset().wrapping_mul(1000)));
    let mut accepted = 0;
    for k in 0..n {
        let base = seeds[k % seeds.len()];
        let mut text = input(base, &mut rng);
        if json {
            if let Ok(v) = serde_norway::from_str::<serde_json::Value>(&text) {
                text = v.to_string();
            }
        }
        match catch_unwind(AssertUnwindSafe(|| read(&text))) {
            Ok(None) => accepted += 1,
            Ok(Some(_)) => {}
            Err(_) => panic!("{name}: input {k} panicked:\n{text}"),
        }
    }
    println!("{name}: {n} inputs, {accepted} accepted");
    accepted
}

#[test]
fn scenario_files() {
    let mut seeds = vec![SMALL_SCENARIO];
    seeds.extend(BUILTIN_SCENARIOS.iter().map(|(_, t)| *t));
    fuzz("scenario", &seeds, 1, inputs(), false, |text| {
        Scenario::from_yaml(text, "f.yaml")
            .err()
            .inspect(|e| check_error(e, "f.yaml", text))
    });
}

#[test]
fn robot_files() {
    fuzz("robot", &[ROBOT], 2, inputs(), false, |text| {
        Robot::from_yaml_str(text, "r.yaml", "robot")
            .err()
            .inspect(|e| check_error(e, "r.yaml", text))
    });
}

#[test]
fn smooth_scenario_files() {
    let seeds: Vec<&str> = SMOOTH_SCENARIOS.iter().map(|(_, t)| *t).collect();
    fuzz("smooth-scenario", &seeds, 3, inputs(), false, |text| {
        SmoothScenario::parse(text, "s.yaml")
            .err()
            .inspect(|e| check_error(e, "s.yaml", text))
    });
}

#[test]
fn plan_settings_and_their_sizes() {
    let sc = Scenario::from_yaml(SMALL_SCENARIO, "small.yaml").expect("the seed scenario is valid");
    fuzz("plan-settings", &[SETTINGS], 4, inputs(), true, |text| {
        let r = PlanSettings::from_json(text).and_then(|s| processing_times(&sc, &s).map(|_| ()));
        r.err().inspect(|e| match e {
            // serde's own messages name the line and column of the settings text.
            Error::InvalidInput { field, .. } if field == "settings" => {}
            other => check_error(other, "", text),
        })
    });
}
