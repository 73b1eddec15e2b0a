//! Issues 9 and 27: a trial under any reading is the same over the graph as in process. For
//! `spec` and every one-change alternative (`Reading::one_change_alternatives`, so a new
//! option is tested as soon as it is in the key table), `evolver_node trial
//! --reading R --backend graph` through one lock-step `arena_sim` + `snn_controller` pair
//! prints the same JSON as `evolver_node trial --reading R` in process: the (low, low)
//! mapping reaches the controller with the genome (`SetGenome.low_low`), the arena's options
//! reach the simulator with the trial (`StartTrial.reading`), and the retests and "solved"
//! follow the reading in the evolver. The test also checks that each arena and controller
//! reading changed the trial (so the reading really travelled). The sim re-sends frames
//! after 2 ms, so re-sent frames cross run boundaries.
//!
//! `GRAPH_READINGS_KEYS=retests,tmaze-fitness` (comma-separated keys) runs `spec` and only
//! the readings that change one of those keys: a new option checked without the whole list.
//!
//! Real processes, inside a loopback-only namespace (scripts/in-netns.sh); needs the workspace
//! binaries built (the release ones are used when present).

use evolver::reading::{EvaluationReading, Reading, Roulette};
use graph_tests::graph::{evolver, pair};
use graph_tests::{domains, require_loopback_netns};
use snn_arena::reading::ArenaReading;
use snn_arena::Task;

const DOMAIN: u16 = domains::READINGS;

fn genome(name: &str) -> String {
    format!("{}/genomes/{name}.genome.json", env!("CARGO_MANIFEST_DIR"))
}

/// The arguments of `trial` of `genome` on `task` (seed 1) under `reading`, in process.
fn trial_args<'a>(task: &'a str, genome: &'a str, reading: &'a str) -> [&'a str; 9] {
    [
        "trial",
        "--task",
        task,
        "--genome",
        genome,
        "--seed",
        "1",
        "--reading",
        reading,
    ]
}

/// `trial` of `genome` on `task` (seed 1) under `reading`, in process, then over the pair.
fn both(task: &str, genome: &str, reading: &str) -> (String, String) {
    let args = trial_args(task, genome, reading);
    let local = evolver(&args);
    let d = DOMAIN.to_string();
    let mut graph_args = args.to_vec();
    graph_args.extend(["--backend", "graph", "--workers", "/w0", "--domain-id", &d]);
    (local, evolver(&graph_args))
}

/// Whether `reading` is in the run: every reading, or with `GRAPH_READINGS_KEYS` set only
/// those that change one of its keys.
fn selected(reading: &Reading) -> bool {
    match std::env::var("GRAPH_READINGS_KEYS") {
        Ok(keys) => reading
            .changed_keys()
            .iter()
            .any(|k| keys.split(',').any(|wanted| wanted.trim() == k.name)),
        Err(_) => true,
    }
}

fn steps(json: &str) -> u64 {
    let v: serde_json::Value = serde_json::from_str(json).unwrap();
    v["steps"].as_u64().unwrap()
}

#[test]
fn every_reading_gives_the_same_trial_over_the_graph_as_in_process() {
    if let Err(e) = require_loopback_netns() {
        panic!("{e}");
    }
    // `--resend-ms 2`: the sim sends a frame again whenever its answer is 2 ms late, which
    // under load is many steps, so re-sends meet run boundaries. A copy of a run's last
    // frame that the controller took after the next run's set_genome (the node's select!
    // picks either when both wait) stepped the new network one step ahead; that fits the
    // one failure seen (retest 1 of the spec trial: 2835 steps over the graph, 3205 in
    // process, at load 18). The controller now drops such a copy
    // (`FrameOutcome::LateDuplicate`).
    let (_sim, _ctl) = pair(
        DOMAIN,
        "/w0",
        &["--topics", "frame", "--resend-ms", "2"],
        &["--topics", "frame"],
    )
    .unwrap();
    let solver = genome("tmaze-constant-solver");
    let (spec_local, spec_graph) = both("tmaze", &solver, "spec");
    assert_eq!(spec_graph, spec_local, "spec: graph ≠ in process");
    let spec_steps = steps(&spec_local);
    // Every one-change alternative (docs/model-notes/readings.md's table), on the T-maze
    // solver. An option that changes no generation-0 fitness (how "solved" and "gens to
    // solve" are counted, the GA's roulette) makes the same runs; every other one changes
    // the solver's trial, but for §3.5's coincidence rule, which a constant network has not
    // (it is checked on the plastic genome below), `sites`, which adds sites the solver does
    // not occupy (checked below on a genome that does), and `tmaze-fitness`, which combines
    // the same runs otherwise. The roulette is the GA's, which a trial does not have: it is
    // checked in process only (recorded, the same runs), not made again over the graph.
    for alternative in Reading::one_change_alternatives()
        .into_iter()
        .filter(selected)
    {
        let reading = alternative.to_string();
        let changes_the_trial = !alternative.gen0_tasks().is_empty()
            && !alternative
                .changed_keys()
                .iter()
                .any(|k| ["coincidence", "sites", "tmaze-fitness"].contains(&k.name));
        let trial_reading = EvaluationReading {
            roulette: Roulette::default(),
            ..alternative.evaluation
        };
        let local = if trial_reading == alternative.evaluation {
            let (local, graph) = both("tmaze", &solver, &reading);
            assert_eq!(graph, local, "{reading}: graph ≠ in process");
            local
        } else {
            evolver(&trial_args("tmaze", &solver, &reading))
        };
        assert!(
            local.contains(&format!("\"reading\": \"{reading}\"")),
            "{local}"
        );
        assert_eq!(
            steps(&local) != spec_steps,
            changes_the_trial,
            "{reading}: {} steps vs spec's {spec_steps}",
            steps(&local)
        );
    }
    // Plastic synapses carried from run to run, §3.5's coincidence rule (only plastic
    // synapses have one), and readings combined.
    let plastic = genome("tmaze-unipolar-r1");
    let (plastic_spec, _) = both("tmaze", &plastic, "spec");
    for reading in [
        "retests=kept-state",
        "retests=per-phase,tmaze-fitness=gate",
        "lowlow=keep,r1-in-phase2=ends-run",
        "coincidence=consecutive",
        "lowlow=keep,input=mean-in,coincidence=consecutive",
    ]
    .into_iter()
    .filter(|r| selected(&r.parse().unwrap()))
    {
        let (local, graph) = both("tmaze", &plastic, reading);
        assert_eq!(graph, local, "unipolar {reading}: graph ≠ in process");
        if reading.starts_with("coincidence") {
            assert_ne!(
                steps(&local),
                steps(&plastic_spec),
                "{reading} changes the trial"
            );
        }
    }
    // §1's input→output sites: a genome with three input→output connections (refused under
    // `spec`) makes the same trial over the graph as in process under `sites=io`, alone and
    // combined, so the reading reached the controller with the genome (it parsed it); and its
    // trial is not the one of the same genome without them.
    let io = genome("tmaze-unipolar-io");
    for reading in ["sites=io", "lowlow=keep,input=mean-in,sites=io"]
        .into_iter()
        .filter(|r| selected(&r.parse().unwrap()))
    {
        let (local, graph) = both("tmaze", &io, reading);
        assert_eq!(graph, local, "input→output {reading}: graph ≠ in process");
        if reading == "sites=io" {
            assert_ne!(
                steps(&local),
                steps(&plastic_spec),
                "{reading} changes the trial"
            );
        }
    }
    // The phototaxis arena under every arena reading that can change it (the §5 ones).
    let photo = genome("phototaxis-unipolar-solver");
    let arena_readings = Reading::one_change_alternatives()
        .into_iter()
        .filter(|r| r.arena != ArenaReading::spec() && r.gen0_tasks().contains(&Task::Phototaxis))
        .filter(selected);
    for reading in arena_readings.map(|r| r.to_string()) {
        let (local, graph) = both("phototaxis", &photo, &reading);
        assert_eq!(graph, local, "phototaxis {reading}: graph ≠ in process");
    }
}
