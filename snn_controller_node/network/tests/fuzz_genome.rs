//! A fuzzed genome JSON (what `set_genome` carries and `--genome` files hold):
//! `Genome::from_json` on arbitrary text and on mutations (spans deleted or repeated, hostile
//! tokens inserted: huge and non-finite numbers, deep nesting, lone surrogates, duplicate
//! keys) of the conformance vectors' genomes, the shipped bag's genome and the committed
//! corpus `tests/fuzz/genome_corpus.txt`. Properties for every input:
//! - no panic;
//! - allocation bounded: at most 64 × the text plus 4 MiB (the site table of the largest
//!   legal network, MAX_HIDDEN hidden neurons), and texts over MAX_GENOME_JSON_BYTES are
//!   refused having allocated almost nothing;
//! - what is accepted is valid and round-trips: `from_json(to_json(g)) == g`.
//!
//! Cases: `FUZZ_CASES` (default 4000 per strategy); the counts are printed. proptest keeps
//! failing inputs in `fuzz_genome.proptest-regressions` and replays them first. Alone in its
//! binary, so the allocation counts are its own.

use std::alloc::System;
use std::sync::atomic::{AtomicU64, Ordering};

use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence, TestRunner};
use snn_network::genome::SiteRule;
use snn_network::genome::{Genome, MAX_GENOME_JSON_BYTES};
use stats_alloc::{Region, StatsAlloc, INSTRUMENTED_SYSTEM};

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

static ACCEPTED: AtomicU64 = AtomicU64::new(0);
static REFUSED: AtomicU64 = AtomicU64::new(0);
static MAX_ALLOC: AtomicU64 = AtomicU64::new(0);

fn check(text: &str) {
    let region = Region::new(GLOBAL);
    let parsed = Genome::from_json(text, SiteRule::NoIo);
    let allocated = region.change().bytes_allocated;
    let limit = 64 * text.len() + (4 << 20);
    assert!(
        allocated <= limit,
        "{allocated} bytes allocated parsing {} bytes",
        text.len()
    );
    MAX_ALLOC.fetch_max(allocated as u64, Ordering::Relaxed);
    match parsed {
        Ok(g) => {
            ACCEPTED.fetch_add(1, Ordering::Relaxed);
            g.validate(SiteRule::NoIo)
                .expect("an accepted genome is valid");
            // Its canonical JSON (connections in canonical order, whatever order the input
            // had) loads, and writes the same text again: a fixed point. Comparing the
            // genomes themselves would also compare the input's connection order, which
            // `to_json` does not keep (the fuzzer found one: a deletion that left a
            // hidden -> hidden connection out of canonical order).
            let json = g.to_json();
            let again = Genome::from_json(&json, SiteRule::NoIo).expect("its own JSON loads");
            assert_eq!(again.to_json(), json, "round trip");
        }
        Err(_) => {
            REFUSED.fetch_add(1, Ordering::Relaxed);
        }
    }
}

fn seeds() -> Vec<String> {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
    let mut out: Vec<String> = [
        "snn_controller_node/network/tests/vectors/1-unipolar.genome.json",
        "snn_controller_node/network/tests/vectors/2-bipolar.genome.json",
        "snn_controller_node/network/tests/vectors/3-constant.genome.json",
        "snn_controller_node/network/tests/vectors/4-unipolar.genome.json",
        "bags/tmaze_unipolar_genome.json",
    ]
    .iter()
    .map(|p| std::fs::read_to_string(format!("{root}/{p}")).unwrap())
    .collect();
    out.extend(
        include_str!("fuzz/genome_corpus.txt")
            .lines()
            .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
            .map(String::from),
    );
    out
}

const TOKENS: &[&str] = &[
    "1e999",
    "-1e999",
    "NaN",
    "-0",
    "1e-400",
    "18446744073709551616",
    "0.5",
    "2",
    "-1",
    "null",
    "true",
    "\"\"",
    "\"h511\"",
    "\"i6\"",
    "\"o2\"",
    "\"\\ud800\"",
    "{",
    "}",
    "[",
    "]",
    ",",
    ":",
    "\"excitatory\":true",
    "\"weight\":",
    "\"version\":1,",
    "[[[[[[[[[[[[[[[[",
    "\u{0}",
    "é",
];

#[derive(Debug, Clone)]
enum Edit {
    Delete { at: usize, len: usize },
    Repeat { at: usize, len: usize, times: usize },
    Insert { at: usize, token: usize },
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (any::<usize>(), 1usize..40).prop_map(|(at, len)| Edit::Delete { at, len }),
        (any::<usize>(), 1usize..200, 1usize..40).prop_map(|(at, len, times)| Edit::Repeat {
            at,
            len,
            times
        }),
        (any::<usize>(), 0..TOKENS.len()).prop_map(|(at, token)| Edit::Insert { at, token }),
    ]
}

/// Applies the edits on char boundaries.
fn apply(text: &str, edits: &[Edit]) -> String {
    let mut chars: Vec<char> = text.chars().collect();
    for e in edits {
        let n = chars.len().max(1);
        match *e {
            Edit::Delete { at, len } => {
                let a = at % n;
                let b = (a + len).min(chars.len());
                if a < b {
                    chars.drain(a..b);
                }
            }
            Edit::Repeat { at, len, times } => {
                let a = at % n;
                let b = (a + len).min(chars.len());
                let span: Vec<char> = chars[a.min(b)..b].to_vec();
                for _ in 0..times {
                    chars.splice(b..b, span.iter().copied());
                }
            }
            Edit::Insert { at, token } => {
                let a = (at % n).min(chars.len());
                chars.splice(a..a, TOKENS[token].chars());
            }
        }
    }
    chars.into_iter().collect()
}

fn runner() -> TestRunner {
    let cases = std::env::var("FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(4000);
    TestRunner::new(Config {
        cases,
        failure_persistence: Some(Box::new(FileFailurePersistence::SourceParallel(
            "proptest-regressions",
        ))),
        source_file: Some(file!()),
        ..Config::default()
    })
}

#[test]
fn fuzz_genome_json() {
    let region = Region::new(GLOBAL);
    drop(std::hint::black_box(Vec::<u8>::with_capacity(1 << 20)));
    assert!(
        region.change().bytes_allocated >= 1 << 20,
        "the counter is live"
    );

    let seeds = seeds();
    for s in &seeds {
        check(s);
    }
    assert!(
        ACCEPTED.load(Ordering::Relaxed) >= 5,
        "the valid seeds load"
    );
    // Over the size limit: refused before parsing, having allocated nearly nothing.
    let big = format!("{{\"pad\":\"{}\"}}", " ".repeat(MAX_GENOME_JSON_BYTES));
    let region = Region::new(GLOBAL);
    assert!(Genome::from_json(&big, SiteRule::NoIo).is_err());
    assert!(region.change().bytes_allocated < 4096);

    let cases = runner().config().cases;
    let strategy = (0..seeds.len(), proptest::collection::vec(edit(), 1..8));
    runner()
        .run(&strategy, |(i, edits)| {
            check(&apply(&seeds[i], &edits));
            Ok(())
        })
        .unwrap();
    let strategy = ".{0,400}";
    runner()
        .run(&strategy, |text| {
            check(&text);
            Ok(())
        })
        .unwrap();
    println!(
        "fuzz_genome: {} seeds, {cases} mutated and {cases} arbitrary texts: accepted {}, refused {}, max allocation {} bytes",
        seeds.len(),
        ACCEPTED.load(Ordering::Relaxed),
        REFUSED.load(Ordering::Relaxed),
        MAX_ALLOC.load(Ordering::Relaxed)
    );
}
