//! Seeded mutation fuzzing of the instance readers, runnable with plain `cargo test` (the cargo-fuzz
//! targets in `crates/racingline/fuzz/` need a nightly toolchain and run for minutes; this runs in CI).
//!
//! Inputs are the bundled benchmark files and a few hand-made edge cases, mutated by stacking byte- and
//! token-level edits (bit flips, random bytes, format tokens such as `nan`, `//Depot is`, `\r\n`, range
//! deletion and duplication, splicing with another seed, truncation). Every input goes through the same
//! property check as the fuzz targets (`fuzz/src/check.rs`): no panic, every error an `Error::Parse` with
//! a line inside the input that names the file, every accepted instance valid and round-tripping through
//! JSON. Seeds are fixed (ChaCha8), so a failure reproduces; its input is printed.

#[path = "../fuzz/src/check.rs"]
mod check;

use check::{check_text_reader, Reader};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::Path;

/// Mutated inputs per reader.
const ITERATIONS: usize = 20_000;

const TOKENS: &[&str] = &[
    "ellipse",
    "//",
    "//Depot is 1, 2, 3",
    "//Depot: ",
    ", ",
    "\r\n",
    "\n",
    " ",
    "\t",
    "nan",
    "NaN",
    "inf",
    "-inf",
    "1e309",
    "-0",
    "0",
    "1e-320",
    "-1",
    ".",
    "e",
    "+",
    "\u{feff}",
    "\u{0}",
    "é",
    "{",
    "}",
    "[",
    "]",
    ":",
    "\"",
    "kind:",
    "\"kind\"",
    "disk",
    "ellipse",
    "point",
    "polygon",
    "name:",
    "dim: 3",
    "depot: 0",
    "regions:",
    "reference: ",
    "center: [0, 0]",
    "radius: 1",
    "- ",
    ".nan",
    ".inf",
    "&a ",
    "*a",
    "!!str ",
    "~",
    "null",
    "18446744073709551616",
];

fn instances(dir: &str, ext: &str, max_len: usize) -> Vec<Vec<u8>> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../benchmarks/instances")
        .join(dir);
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == ext))
        .collect();
    files.sort();
    files
        .into_iter()
        .map(|p| std::fs::read(p).unwrap())
        .filter(|b| b.len() <= max_len)
        .collect()
}

fn mutate(rng: &mut ChaCha8Rng, seeds: &[Vec<u8>], input: &mut Vec<u8>) {
    for _ in 0..rng.random_range(1..=4) {
        let n = input.len();
        let at = rng.random_range(0..=n);
        match rng.random_range(0..8) {
            0 if n > 0 => input[at.min(n - 1)] ^= 1 << rng.random_range(0..8),
            1 if n > 0 => input[at.min(n - 1)] = rng.random(),
            2 | 3 => {
                let t = TOKENS[rng.random_range(0..TOKENS.len())].as_bytes();
                input.splice(at..at, t.iter().copied());
            }
            4 => {
                let end = (at + rng.random_range(1..=16)).min(n);
                input.drain(at..end);
            }
            5 => {
                let end = (at + rng.random_range(1..=64)).min(n);
                let copy = input[at..end].to_vec();
                let to = rng.random_range(0..=n);
                input.splice(to..to, copy);
            }
            6 => {
                let other = &seeds[rng.random_range(0..seeds.len())];
                let from = rng.random_range(0..=other.len());
                input.truncate(at);
                input.extend_from_slice(&other[from..]);
            }
            _ => input.truncate(at),
        }
    }
}

/// Runs `ITERATIONS` mutated seeds through `readers`; returns how many inputs the first reader accepted.
fn fuzz(readers: &[Reader], seeds: &[Vec<u8>], seed: u64) -> usize {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut accepted = 0;
    for s in seeds {
        readers.iter().for_each(|&r| check_text_reader(r, s));
    }
    for i in 0..ITERATIONS {
        let mut input = seeds[rng.random_range(0..seeds.len())].clone();
        mutate(&mut rng, seeds, &mut input);
        for &r in readers {
            let outcome = std::panic::catch_unwind(|| check_text_reader(r, &input));
            if let Err(panic) = outcome {
                eprintln!(
                    "{r:?}, iteration {i} of seed {seed}: input {:?}",
                    String::from_utf8_lossy(&input)
                );
                std::panic::resume_unwind(panic);
            }
        }
        let text = String::from_utf8_lossy(&input);
        if racingline::io::parse_instance(&text, "x", readers[0].format()).is_ok() {
            accepted += 1;
        }
    }
    accepted
}

/// Mutations must leave some inputs valid, or the test would only exercise the first error path.
fn assert_mix(name: &str, accepted: usize) {
    eprintln!("{name}: {accepted} of {ITERATIONS} mutated inputs accepted");
    assert!(
        (ITERATIONS / 1000..ITERATIONS * 99 / 100).contains(&accepted),
        "{name}: {accepted} accepted"
    );
}

#[test]
fn gentilini_reader_keeps_its_properties_on_mutated_input() {
    let mut seeds = instances("gentilini", "dat", usize::MAX);
    seeds.extend(
        [
            "",
            "ellipse",
            "ellipse\n1 2 3 4",
            "ellipse\r\n\r\n-0 0 1e-300 1e300\r\n",
        ]
        .map(|s| s.as_bytes().to_vec()),
    );
    assert_mix("gentilini", fuzz(&[Reader::Gentilini], &seeds, 1));
}

#[test]
fn mennell_reader_keeps_its_properties_on_mutated_input() {
    let mut seeds = instances("mennell", "cetsp", 4_000);
    seeds.extend(
        [
            "//Depot: 0, 0, 0\n1 2 3 4 5",
            "1 1 0 1 1\n//Depot is 1e300, -1e300, 0\n",
            "//depot:1,2,3\n0 0 0 1e-300 0",
        ]
        .map(|s| s.as_bytes().to_vec()),
    );
    assert_mix("mennell", fuzz(&[Reader::Mennell], &seeds, 2));
}

#[test]
fn instance_readers_keep_their_properties_on_mutated_input() {
    let examples =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../benchmarks/instances/examples");
    let yaml = std::fs::read(examples.join("mixed.yaml")).unwrap();
    let json = br#"{"name": "j", "dim": 3, "depot": 1, "reference": 2.5, "regions": [
  {"kind": "ellipse", "center": [0, 0], "a": 1, "b": 2, "angle": 0.5},
  {"kind": "point", "at": [1, 2, 3], "dim": 3},
  {"kind": "disk", "center": [3, 0], "radius": 1}
]}"#
    .to_vec();
    let small_yaml =
        b"name: y\ndim: 2\nregions:\n  - {kind: disk, center: [0, 0], radius: 1}\n".to_vec();
    let json_seeds = [json.clone(), b"{}".to_vec()];
    assert_mix("json", fuzz(&[Reader::Json, Reader::Yaml], &json_seeds, 3));
    assert_mix(
        "yaml",
        fuzz(&[Reader::Yaml, Reader::Json], &[yaml, small_yaml, json], 4),
    );
}
