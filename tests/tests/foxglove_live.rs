//! Issue 28, `evolver_node evolve --live [HOST:]PORT`: the best controller so far re-run
//! beside the evolution, streamed through the Foxglove sink, seen by the official npm client
//! `@foxglove/ws-protocol` (tests/foxglove/client.mjs, offering only the old subprotocol name
//! `foxglove.websocket.v1` as Foxglove Studio 1.48 does), end to end:
//!
//! - every topic of a bag is advertised, with the bag's encodings, ROS types and schema texts,
//!   and the client's own CDR reader finds `odom` → `base_link` in `/tf` and the six sensor
//!   mounts in `/tf_static`;
//! - **which best the viewer sees**: the evolution logs each best it hands over and each run
//!   the player starts, in one order (`live: best individual I (generation G)`, `live:
//!   individual I run R starts`). The handovers are exactly the improvements the
//!   `--record improvements` bags were recorded for, in order; every run start names the
//!   individual handed over last; and the viewer's messages, split into runs at each
//!   `/tf_static` (a run's first observation), are, run by run and topic by topic, the bytes
//!   and relative times of run R of that individual's bag: the viewer saw exactly the
//!   messages of the individual that was the best when each run started, and no other. The
//!   re-run plays at `--live-rate 30` (a phototaxis run at robot speed lasts up to 8.5 min);
//!   the client subscribes to the live view's topics, `/cmd_vel`, `/ps0` and `/trial_status`
//!   (seven of the eighteen; all of them at this rate would be 15 messages a step);
//! - the evolution's files (every file of the run folder, the bags' included) are
//!   byte-identical to those of the same run without `--live`.
//!
//! How many runs the viewer sees, and of which bests, depends on how fast the GA runs beside
//! the player; the checks hold for any interleaving (the test prints what it saw). Needs
//! `scripts/foxglove-env.sh` (the npm client) and the workspace binaries built. The viewer is
//! waited for before generation 0 (`--live-wait`), so it sees every run.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::Stdio;
use std::time::Duration;

use graph_tests::foxglove::{
    assert_channel, assert_tf_frames, recorded_messages, report, served_url, start_recording_client,
};
use graph_tests::graph::{bin, evolver};
use graph_tests::Proc;

/// The topics the viewer subscribes to.
const WANTED: [&str; 7] = [
    "/tf",
    "/tf_static",
    "/arena_markers",
    "/path",
    "/cmd_vel",
    "/ps0",
    "/trial_status",
];

/// A phototaxis evolution that records each new best, as `evolve` arguments.
fn small(out: &Path) -> Vec<String> {
    [
        "evolve",
        "--task",
        "phototaxis",
        "--synapse",
        "unipolar",
        "--population",
        "10",
        "--generations",
        "150",
        "--seed",
        "5",
        "--record",
        "improvements",
        "--out",
        out.to_str().unwrap(),
    ]
    .map(String::from)
    .to_vec()
}

/// One run's messages: by topic, `(time from the run's start, bytes)` in order.
type Run = BTreeMap<String, Vec<(u64, Vec<u8>)>>;

/// `(topic, time, bytes)` of `WANTED` topics split into runs: a run starts at each
/// `/tf_static`'s time and holds every message from that time to the next run's start.
fn runs(messages: &[(String, u64, Vec<u8>)]) -> Vec<Run> {
    let starts: Vec<u64> = messages
        .iter()
        .filter(|(t, _, _)| t == "/tf_static")
        .map(|(_, time, _)| *time)
        .collect();
    let mut runs = vec![Run::new(); starts.len()];
    for (topic, time, data) in messages {
        if !WANTED.contains(&topic.as_str()) {
            continue;
        }
        let k = starts.partition_point(|s| s <= time);
        assert!(
            k > 0,
            "{topic} at {time} comes before the first run's start"
        );
        runs[k - 1]
            .entry(topic.clone())
            .or_default()
            .push((time - starts[k - 1], data.clone()));
    }
    runs
}

/// What the evolution logged, in order.
#[derive(Debug, Clone, PartialEq)]
enum Event {
    /// `live: best individual I (generation G)`.
    Best { individual: u64, generation: u64 },
    /// `live: individual I run R starts`.
    Run { individual: u64, run: usize },
}

fn events(log: &str) -> Vec<Event> {
    let number = |s: &str| {
        s.trim_matches(|c: char| !c.is_ascii_digit())
            .parse()
            .unwrap()
    };
    log.lines()
        .filter_map(|line| {
            let w: Vec<&str> = line.split_whitespace().collect();
            match w.as_slice() {
                ["live:", "best", "individual", i, "(generation", g] => Some(Event::Best {
                    individual: number(i),
                    generation: number(g),
                }),
                ["live:", "individual", i, "run", r, "starts"] => Some(Event::Run {
                    individual: number(i),
                    run: r.parse().unwrap(),
                }),
                _ => None,
            }
        })
        .collect()
}

/// Every file under `dir`, by path relative to it, with its bytes.
fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut all = BTreeMap::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        for entry in std::fs::read_dir(&d).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                todo.push(path);
            } else {
                let name = path.strip_prefix(dir).unwrap().display().to_string();
                all.insert(name, std::fs::read(&path).unwrap());
            }
        }
    }
    all
}

fn bag_runs(bag: &Path) -> Vec<Run> {
    let reader = snn_bag::BagReader::open(bag).unwrap();
    let messages: Vec<(String, u64, Vec<u8>)> = reader
        .messages()
        .unwrap()
        .map(|m| {
            let m = m.unwrap();
            (m.topic, m.log_time, m.data)
        })
        .collect();
    runs(&messages)
}

fn shape(run: &Run) -> Vec<(&str, usize)> {
    run.iter().map(|(t, m)| (t.as_str(), m.len())).collect()
}

#[test]
fn the_viewer_sees_run_by_run_the_best_at_each_run_start_and_the_results_stay_the_same() {
    let tmp = tempfile::tempdir().unwrap();
    let plain = tmp.path().join("plain");
    let args = small(&plain);
    evolver(&args.iter().map(String::as_str).collect::<Vec<_>>());

    let live = tmp.path().join("live");
    let mut args = small(&live);
    args.extend(
        [
            "--live",
            "127.0.0.1:0",
            "--live-wait",
            "120",
            "--live-rate",
            "30",
        ]
        .map(String::from),
    );
    let log = tmp.path().join("live.log");
    let stderr = Stdio::from(std::fs::File::create(&log).unwrap());
    // the sink's crate says at info level when it drops a slow client's messages
    let env = [("RUST_LOG", "warn,foxglove=info")];
    let exe = bin("evolver_node").unwrap();
    let mut evolve = Proc::spawn_with_stderr("evolve --live", &exe, &args, &env, stderr).unwrap();
    let url = served_url(&log, &mut evolve);
    assert!(url.starts_with("ws://127.0.0.1:"), "{url}");

    let wanted: Vec<String> = WANTED.map(String::from).to_vec();
    let received = tmp.path().join("received.jsonl");
    let client = start_recording_client(&url, "foxglove.websocket.v1", &wanted, 900, &received);
    let status = evolve.wait(Duration::from_secs(900)).unwrap();
    let text = std::fs::read_to_string(&log).unwrap_or_default();
    assert!(status.success(), "evolve --live failed ({status}): {text}");
    let report = report(client, 60);
    assert_eq!(report["protocol"], "foxglove.websocket.v1", "bridged");
    assert_eq!(report["server"], "evolver_node evolve --live");
    assert!(text.contains("live: a viewer subscribed"), "{text}");
    assert!(
        !text.contains("outbox for client"),
        "the sink dropped messages of a slow viewer: {text}"
    );

    // the channels are a bag's topics, as the bag holds them
    let bags = live.join("bags");
    let mut bag_names: Vec<String> = std::fs::read_dir(&bags)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    bag_names.sort();
    let reader = snn_bag::BagReader::open(bags.join(&bag_names[0])).unwrap();
    let topics = reader.topics();
    assert_eq!(
        report["channels"].as_array().unwrap().len(),
        topics.len(),
        "every topic of a bag: {report}"
    );
    for t in &topics {
        assert_channel(&report, &t.name, &t.ros_type, &t.schema_text);
    }
    assert_tf_frames(&report, "/tf", 1, "odom", "base_link");
    assert_tf_frames(&report, "/tf_static", 6, "base_link", "ps0");

    // the bests handed over are the improvements recorded, in order
    let events = events(&text);
    let bests: Vec<String> = events
        .iter()
        .filter_map(|e| match e {
            Event::Best {
                individual,
                generation,
            } => Some(format!("gen{generation:05}_ind{individual}")),
            Event::Run { .. } => None,
        })
        .collect();
    assert_eq!(bests, bag_names, "the handovers are the improvements");
    // every run start plays the best handed over last
    let mut best = None;
    let mut played = Vec::new();
    for e in &events {
        match *e {
            Event::Best { individual, .. } => best = Some(individual),
            Event::Run { individual, run } => {
                assert_eq!(Some(individual), best, "run {run} started: {events:?}");
                played.push((individual, run));
            }
        }
    }
    // the viewer's runs are those runs of those individuals' bags, message for message
    let messages: Vec<(String, u64, Vec<u8>)> = recorded_messages(&received)
        .into_iter()
        .map(|m| (m.topic, m.time, m.data))
        .collect();
    let seen = runs(&messages);
    eprintln!(
        "the viewer saw {} runs (individual, run): {played:?}; {} bests handed over",
        seen.len(),
        bests.len()
    );
    assert!(!played.is_empty(), "no run played: {text}");
    assert_eq!(seen.len(), played.len(), "runs seen vs started: {played:?}");
    let mut recorded: BTreeMap<u64, Vec<Run>> = BTreeMap::new();
    for (k, (&(individual, run), seen)) in played.iter().zip(&seen).enumerate() {
        let runs = recorded.entry(individual).or_insert_with(|| {
            let name = bag_names
                .iter()
                .find(|n| n.ends_with(&format!("_ind{individual}")))
                .unwrap_or_else(|| panic!("no bag of individual {individual}: {bag_names:?}"));
            bag_runs(&bags.join(name))
        });
        let want = &runs[run];
        assert_eq!(
            shape(seen),
            shape(want),
            "run {k} seen (individual {individual} run {run}): messages by topic"
        );
        for (topic, messages) in want {
            assert!(
                seen[topic] == *messages,
                "run {k} seen (individual {individual} run {run}): {topic} differs from the bag"
            );
        }
    }

    // the evolution is the same with and without --live, file for file
    let (a, b) = (files(&plain), files(&live));
    assert_eq!(
        a.keys().collect::<Vec<_>>(),
        b.keys().collect::<Vec<_>>(),
        "the files written"
    );
    for (name, bytes) in &a {
        assert!(b[name] == *bytes, "{name} differs with --live");
    }
}

/// `--live` refuses a host that is not a loopback address without `--live-remote`, and a
/// `--live-rate` that is not a positive number, before anything is written.
#[test]
fn evolve_live_is_loopback_only_unless_asked_and_its_rate_positive() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("o");
    for (extra, says) in [
        (["--live", "0.0.0.0:0"].as_slice(), "--live-remote"),
        (
            ["--live", "0", "--live-rate", "0"].as_slice(),
            "--live-rate",
        ),
        (
            ["--live", "0", "--live-rate", "inf"].as_slice(),
            "--live-rate",
        ),
    ] {
        let mut args = small(&out);
        args.extend(extra.iter().map(|s| s.to_string()));
        let run = std::process::Command::new(bin("evolver_node").unwrap())
            .args(&args)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&run.stderr);
        assert!(!run.status.success(), "{extra:?}: {err}");
        assert!(err.contains(says), "{extra:?}: {err}");
        assert!(!out.join("generations.csv").exists(), "{extra:?}");
    }
}
