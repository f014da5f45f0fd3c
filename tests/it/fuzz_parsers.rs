//! A bounded mutation run of the parsers' fuzz target (`fuzz/src/lib.rs`, the body of the
//! cargo-fuzz target `parsers`), so that `cargo test` fuzzes on stable Rust and without
//! instrumenting the dependencies.
//!
//! This is not coverage-guided: it mutates the seed files (the bad-input corpus and the shipped
//! gear, campaign and cases files) at random, byte flips, deletions, duplications, splices and
//! tokens such as `nan` or `1e999`, from a fixed seed, for `TOUCHDOWN_FUZZ_SECONDS` (default 30)
//! seconds. A panic, a broken promise of a parser, or one input that takes more than
//! `SLOW_INPUT_S` fails the test; the input is saved under `target/fuzz-failures/` to replay with
//! `cargo fuzz run parsers FILE` (see the README, Tests).

#[path = "../../fuzz/src/lib.rs"]
mod target;

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};

/// Seed of the mutations (a failure names its iteration).
const SEED: u64 = 20261212;
/// Longest time one input may take, s: more is a hang to report.
const SLOW_INPUT_S: f64 = 5.0;
/// Largest mutated input, bytes (libFuzzer's default `-max_len` is 4096).
const MAX_LEN: usize = 8192;
/// Fragments that parsers must refuse or read right, inserted by the mutator.
const TOKENS: [&str; 26] = [
    "nan",
    "inf",
    "-inf",
    "1e999",
    "-1",
    "0",
    "0.0",
    "=",
    "\"",
    "'",
    "[",
    "]",
    "{",
    "}",
    "\n",
    ",",
    "#",
    "in^2",
    "psi",
    "lb/ft^2",
    "_m2",
    "^-9",
    "dist = \"grid\", min = 0, max = 1, count = 999999",
    "[[tire.loading]]",
    "case_id",
    "\u{feff}",
];

/// Numbers that a mutant puts in place of one in the text.
const NUMBERS: [&str; 12] = ["0", "-0.5", "1", "2.5", "1e-300", "1e300", "nan", "-inf", "3e9", "0.999", "60", "-1"];

/// The files of `dirs` (relative to the package), sorted.
fn files(dirs: &[&str]) -> Vec<Vec<u8>> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files: Vec<PathBuf> = dirs
        .iter()
        .flat_map(|d| std::fs::read_dir(root.join(d)).unwrap().map(|e| e.unwrap().path()))
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    files.iter().map(|p| std::fs::read(p).unwrap()).collect()
}

/// A random number below `n` (0 for `n` = 0).
fn below(rng: &mut ChaCha8Rng, n: usize) -> usize {
    (rng.next_u64() % n.max(1) as u64) as usize
}

/// One to three random edits of `input`, with `other` as the source of splices.
fn mutate(rng: &mut ChaCha8Rng, input: &mut Vec<u8>, other: &[u8]) {
    for _ in 0..1 + below(rng, 3) {
        let at = below(rng, input.len() + 1);
        match below(rng, 8) {
            0 if at < input.len() => input[at] ^= 1 << below(rng, 8),
            1 if at < input.len() => input[at] = b"0-.e\"=[]{}\n,#"[below(rng, 13)],
            2 => {
                let end = (at + below(rng, 16)).min(input.len());
                input.drain(at..end);
            }
            3 => {
                let start = below(rng, input.len());
                let chunk: Vec<u8> = input[start..(start + below(rng, 64)).min(input.len())].to_vec();
                input.splice(at..at, chunk);
            }
            4 => {
                let start = below(rng, other.len());
                let chunk = &other[start..(start + below(rng, 128)).min(other.len())];
                input.splice(at..at, chunk.iter().copied());
            }
            5 => {
                let token = TOKENS[below(rng, TOKENS.len())];
                input.splice(at..at, token.bytes());
            }
            // The syntax stays valid and a value changes: reaches the readers' range checks.
            _ => {
                let Some(start) = (at..input.len()).find(|&i| input[i].is_ascii_digit()) else { continue };
                let end = (start..input.len()).find(|&i| !b"0123456789.e-+".contains(&input[i])).unwrap_or(input.len());
                input.splice(start..end, NUMBERS[below(rng, NUMBERS.len())].bytes());
            }
        }
    }
    input.truncate(MAX_LEN);
}

/// Saves a failing input and returns its path.
fn save(input: &[u8], iteration: u64) -> PathBuf {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/fuzz-failures");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("parsers-seed{SEED}-iteration{iteration}"));
    std::fs::write(&path, input).unwrap();
    path
}

#[test]
fn mutated_inputs_never_panic_or_hang() {
    let seconds: f64 = std::env::var("TOUCHDOWN_FUZZ_SECONDS").ok().and_then(|s| s.parse().ok()).unwrap_or(30.0);
    let budget = Duration::from_secs_f64(seconds);
    // Valid files (the shipped ones) and invalid ones (the corpus), mutated half and half.
    let valid = files(&["campaigns", "campaigns/gears"]);
    let invalid = files(&["tests/bad_input/gears", "tests/bad_input/campaigns", "tests/bad_input/cases"]);
    assert!(valid.len() >= 8 && invalid.len() >= 100, "{} and {} seed files", valid.len(), invalid.len());
    let seeds: Vec<&Vec<u8>> = valid.iter().chain(&invalid).collect();
    let mut rng = ChaCha8Rng::seed_from_u64(SEED);
    let started = Instant::now();
    let mut iterations = 0u64;
    // The seeds themselves first, then mutants of them until the time is up.
    while iterations < seeds.len() as u64 || started.elapsed() < budget {
        let mut input = seeds[iterations as usize % seeds.len()].clone();
        if iterations >= seeds.len() as u64 {
            let pool = if rng.next_u64() % 2 == 0 { &valid } else { &invalid };
            input = pool[below(&mut rng, pool.len())].clone();
            let other = seeds[below(&mut rng, seeds.len())];
            mutate(&mut rng, &mut input, other);
        }
        let t0 = Instant::now();
        let outcome = catch_unwind(AssertUnwindSafe(|| target::parse_everything(&input)));
        let took = t0.elapsed().as_secs_f64();
        if outcome.is_err() || took > SLOW_INPUT_S {
            let path = save(&input, iterations);
            let what = if outcome.is_err() { "panicked (see above)".to_string() } else { format!("took {took:.1} s") };
            panic!("iteration {iterations}: the input {} {what}", path.display());
        }
        iterations += 1;
    }
    let _ = std::fs::remove_dir_all(target::scratch_root());
    eprintln!("{iterations} inputs in {:.1} s", started.elapsed().as_secs_f64());
}
