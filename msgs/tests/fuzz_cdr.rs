//! A fuzzed wire: the CDR decoding of every message and service type the nodes accept
//! (`snn_msgs::cdr::from_cdr`, the same `cdr_encoding` deserializer ros2-client/rustdds run
//! on a DDS sample, with the byte order its encapsulation header names). Inputs: arbitrary
//! bytes, and mutations (bit flips, huge length prefixes written at aligned offsets,
//! truncation, appended bytes) of valid encodings of every type and of the committed corpus
//! `tests/fuzz/cdr_corpus.txt`. Properties, for every type and input:
//! - decoding never panics;
//! - it allocates at most a few times the input's size (counting global allocator): a length
//!   prefix is checked against the bytes present before anything is allocated — a 4 GB
//!   prefix is refused with an error after allocating almost nothing;
//! - what decodes re-encodes to bytes that decode to the same bytes again (a fixed point).
//!
//! `cdr_encoding` 0.11 pre-allocates nothing by a length prefix (strings are sliced from the
//! input after a bounds check; its sequences give serde no size hint), so no guard is
//! needed in this crate: this test is what shows it, and would catch a change of library.
//! Case counts: `FUZZ_CASES` (default 4000 per strategy); printed per type. proptest keeps
//! failing inputs in `fuzz_cdr.proptest-regressions` and replays them first.
//! The test is alone in its binary, so the allocation counts are its own.

use std::alloc::System;
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;

use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence, TestRunner};
use snn_msgs::*;
use stats_alloc::{Region, StatsAlloc, INSTRUMENTED_SYSTEM};

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

/// Allowed allocation of one decode: the decoded strings (at most the input) plus the
/// error's boxed text and a little slack.
fn alloc_limit(input: usize) -> usize {
    2 * input + 1024
}

#[derive(Default, Debug)]
struct Counts {
    accepted: u64,
    refused: u64,
    max_alloc: usize,
}

/// Decodes `bytes` as `T` (checking the properties of the module docs); `true` if accepted.
fn one<T: RosMessage>(bytes: &[u8], counts: &Mutex<BTreeMap<&'static str, Counts>>) -> bool {
    let region = Region::new(GLOBAL);
    let decoded = cdr::from_cdr::<T>(bytes);
    let allocated = region.change().bytes_allocated;
    assert!(
        allocated <= alloc_limit(bytes.len()),
        "{} allocated {allocated} bytes decoding {} bytes: {bytes:02x?}",
        T::ROS_TYPE,
        bytes.len()
    );
    let ok = decoded.is_ok();
    if let Ok(msg) = decoded {
        let again = cdr::to_cdr(&msg).expect("a decoded value encodes");
        let back: T = cdr::from_cdr(&again).expect("its own encoding decodes");
        assert_eq!(
            cdr::to_cdr(&back).unwrap(),
            again,
            "{}: re-encoding is not a fixed point",
            T::ROS_TYPE
        );
    }
    let mut c = counts.lock().unwrap();
    let e = c.entry(T::ROS_TYPE).or_default();
    if ok {
        e.accepted += 1;
    } else {
        e.refused += 1;
    }
    e.max_alloc = e.max_alloc.max(allocated);
    ok
}

macro_rules! every_type {
    ($bytes:expr, $counts:expr; $($t:ty),* $(,)?) => {{
        let mut accepted = 0;
        $( accepted += usize::from(one::<$t>($bytes, $counts)); )*
        accepted
    }};
}

/// Decodes `bytes` as every type the nodes (and the evolver's graph recorder) accept.
fn decode_as_every_type(bytes: &[u8], counts: &Mutex<BTreeMap<&'static str, Counts>>) -> usize {
    every_type!(bytes, counts;
        // topics
        SensorFrame, Range, Illuminance, Bumper, WheelCommand, Twist, Odometry, Clock,
        TrialStatus, NetworkActivity,
        // service requests and responses
        SetGenomeRequest, SetGenomeResponse, StartTrialRequest, StartTrialResponse,
        TriggerRequest, TriggerResponse,
        // the parts, on their own
        Header, Time, Vector3, Point, Quaternion, Pose, PoseWithCovariance,
        TwistWithCovariance,
    )
}

fn hex(line: &str) -> Vec<u8> {
    (0..line.len())
        .step_by(2)
        .map(|i| u8::from_str_radix(&line[i..i + 2], 16).expect("corpus is hex"))
        .collect()
}

/// Valid encodings of every type (default and filled-in values) plus the committed corpus.
fn seeds() -> Vec<Vec<u8>> {
    let header = Header {
        stamp: Time { sec: 3, nanosec: 4 },
        frame_id: "base_link".into(),
    };
    let mut out: Vec<Vec<u8>> = vec![
        cdr::to_cdr(&SensorFrame {
            header: header.clone(),
            step: 9,
            trial_id: 2,
            phase: 1,
            light: [0.1, 0.2, 0.3],
            ir: [0.4, 0.5, 0.6],
            bump_left: true,
            bump_right: false,
        })
        .unwrap(),
        cdr::to_cdr(&TrialStatus {
            header: header.clone(),
            task: "tmaze".into(),
            done: true,
            ..TrialStatus::default()
        })
        .unwrap(),
        cdr::to_cdr(&SetGenomeRequest {
            genome_json: "{\"version\":1}".into(),
            synapse_type: "unipolar".into(),
            low_low: "keep".into(),
            reading: "input=mean-in".into(),
            for_trial: true,
            trial_id: 7,
        })
        .unwrap(),
        cdr::to_cdr(&SetGenomeResponse {
            accepted: true,
            message: "ok".into(),
            genome_id: "g1".into(),
        })
        .unwrap(),
        cdr::to_cdr(&StartTrialRequest {
            task: "phototaxis".into(),
            seed: 7,
            trial_id: 1,
            mode: "lockstep".into(),
            reading: "light=unoccluded".into(),
            phases: "phase2".into(),
            cutoff: "1234.5".into(),
        })
        .unwrap(),
        cdr::to_cdr(&StartTrialResponse {
            accepted: true,
            message: "go".into(),
            ..StartTrialResponse::default()
        })
        .unwrap(),
        cdr::to_cdr(&TriggerResponse {
            success: true,
            message: "reset".into(),
        })
        .unwrap(),
        cdr::to_cdr(&Odometry {
            header: header.clone(),
            child_frame_id: "odom".into(),
            ..Odometry::default()
        })
        .unwrap(),
        cdr::to_cdr(&Range {
            header: header.clone(),
            ..Range::default()
        })
        .unwrap(),
        cdr::to_cdr(&Illuminance {
            header,
            ..Illuminance::default()
        })
        .unwrap(),
        cdr::to_cdr(&WheelCommand::default()).unwrap(),
        cdr::to_cdr(&NetworkActivity::default()).unwrap(),
        cdr::to_cdr(&Bumper::default()).unwrap(),
        cdr::to_cdr(&Twist::default()).unwrap(),
        cdr::to_cdr(&Clock::default()).unwrap(),
        cdr::to_cdr(&TriggerRequest::default()).unwrap(),
    ];
    macro_rules! defaults {
        ($($t:ty),*) => { $( out.push(cdr::to_cdr(&<$t>::default()).unwrap()); )* };
    }
    defaults!(
        Header,
        Time,
        Vector3,
        Point,
        Quaternion,
        Pose,
        PoseWithCovariance,
        TwistWithCovariance,
        SetGenomeRequest,
        StartTrialRequest,
        SensorFrame,
        Range,
        Illuminance,
        Odometry,
        TrialStatus,
        SetGenomeResponse,
        StartTrialResponse,
        TriggerResponse
    );
    let corpus = include_str!("fuzz/cdr_corpus.txt");
    out.extend(
        corpus
            .lines()
            .map(str::trim)
            .filter(|l| !l.is_empty() && !l.starts_with('#'))
            .map(hex),
    );
    out
}

/// One change to a seed.
#[derive(Debug, Clone)]
enum Mutation {
    Flip {
        at: usize,
        bit: u8,
    },
    /// A u32 written little-endian at an aligned offset of the body (where lengths sit).
    Length {
        at: usize,
        value: u32,
    },
    Truncate {
        at: usize,
    },
    Append(Vec<u8>),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let lengths = prop_oneof![
        Just(u32::MAX),
        Just(0x8000_0000u32),
        Just(0x7fff_ffffu32),
        Just(0u32),
        Just(1u32),
        0u32..4096,
    ];
    prop_oneof![
        (any::<usize>(), 0u8..8).prop_map(|(at, bit)| Mutation::Flip { at, bit }),
        (any::<usize>(), lengths).prop_map(|(at, value)| Mutation::Length { at, value }),
        any::<usize>().prop_map(|at| Mutation::Truncate { at }),
        proptest::collection::vec(any::<u8>(), 1..16).prop_map(Mutation::Append),
    ]
}

fn apply(mut bytes: Vec<u8>, mutations: &[Mutation]) -> Vec<u8> {
    for m in mutations {
        let n = bytes.len();
        match m {
            Mutation::Flip { at, bit } if n > 0 => bytes[at % n] ^= 1 << bit,
            Mutation::Length { at, value } if n >= 8 => {
                let slots = (n - 4) / 4; // aligned u32 slots after the 4-byte header
                let off = 4 + (at % slots) * 4;
                bytes[off..off + 4].copy_from_slice(&value.to_le_bytes());
            }
            Mutation::Truncate { at } if n > 0 => bytes.truncate(at % n),
            Mutation::Append(tail) => bytes.extend_from_slice(tail),
            _ => {}
        }
    }
    bytes
}

fn cases() -> u32 {
    std::env::var("FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(4000)
}

fn runner() -> TestRunner {
    TestRunner::new(Config {
        cases: cases(),
        failure_persistence: Some(Box::new(FileFailurePersistence::SourceParallel(
            "proptest-regressions",
        ))),
        source_file: Some(file!()),
        ..Config::default()
    })
}

#[test]
fn fuzz_cdr_decoding_of_every_accepted_type() {
    // The counter is live: a 1 MiB buffer made inside a region is seen by it (so the zero
    // and near-zero figures printed below are measurements, not a dead counter).
    let region = Region::new(GLOBAL);
    drop(std::hint::black_box(Vec::<u8>::with_capacity(1 << 20)));
    assert!(region.change().bytes_allocated >= 1 << 20);

    let counts = Mutex::new(BTreeMap::new());
    let seeds = seeds();

    // 1. The seeds themselves: every valid encoding decodes as its own type at least.
    for s in &seeds {
        decode_as_every_type(s, &counts);
    }
    // 2. A 4 GB length prefix at the first string of each type with one is refused, with
    //    almost nothing allocated (checked inside `one`).
    let huge: Vec<u8> = [0, 1, 0, 0, 0xff, 0xff, 0xff, 0xff].to_vec();
    assert!(cdr::from_cdr::<SetGenomeRequest>(&huge).is_err());
    let stamped_huge = hex("000100000100000002000000ffffffff");
    assert!(cdr::from_cdr::<SensorFrame>(&stamped_huge).is_err());

    // 3. Mutated seeds.
    let strategy = (0..seeds.len(), proptest::collection::vec(mutation(), 1..6));
    let mutated = AtomicU64::new(0);
    runner()
        .run(&strategy, |(i, ms)| {
            decode_as_every_type(&apply(seeds[i].clone(), &ms), &counts);
            mutated.fetch_add(1, Ordering::Relaxed);
            Ok(())
        })
        .unwrap();
    // 4. Arbitrary bytes behind a valid header, and arbitrary bytes.
    let arbitrary = AtomicU64::new(0);
    let strategy = (
        any::<bool>(),
        proptest::collection::vec(any::<u8>(), 0..300),
    );
    runner()
        .run(&strategy, |(with_header, body)| {
            let bytes = if with_header {
                [&cdr::CDR_LE_HEADER[..], &body].concat()
            } else {
                body
            };
            decode_as_every_type(&bytes, &counts);
            arbitrary.fetch_add(1, Ordering::Relaxed);
            Ok(())
        })
        .unwrap();

    let counts = counts.into_inner().unwrap();
    let (mutated, arbitrary) = (mutated.into_inner(), arbitrary.into_inner());
    println!(
        "fuzz_cdr: {} seeds, {mutated} mutated and {arbitrary} arbitrary inputs, each decoded as {} types",
        seeds.len(),
        counts.len()
    );
    for (t, c) in &counts {
        println!(
            "  {t:<36} accepted {:>6} refused {:>6} max allocation {:>5} bytes",
            c.accepted, c.refused, c.max_alloc
        );
        assert!(c.accepted > 0, "{t}: nothing decoded, the seeds miss it");
    }
}
