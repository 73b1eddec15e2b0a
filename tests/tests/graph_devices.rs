//! Issue 31: a trial under device models is the same over the graph as in process. For each
//! device option (variation, cycle-to-cycle spread, stuck-at faults, drawn S_n, limited
//! bipolar levels, and a study seed), `evolver_node trial --reading R --backend graph`
//! through one lock-step `arena_sim` + `snn_controller` pair prints the same JSON as
//! `evolver_node trial --reading R` in process, for two individuals (each evaluation draws
//! its own devices from its seeds, `Plan::reading_with_devices`, and the controller gets
//! them in `SetGenome.reading`). The unipolar T-maze genome reaches R1, so under `c2c` and
//! the drawn S_n the five retests run on the same devices in process (the network reset)
//! and over the graph (a new network per set_genome). The test also checks that each
//! reading changed the trial, so the options really travelled (that two evaluations draw
//! different devices is the evolver's `each_evaluation_draws_its_own_devices`).
//!
//! Real processes, inside a loopback-only namespace (scripts/in-netns.sh); needs the workspace
//! binaries built (the release ones are used when present).

use graph_tests::graph::{evolver, pair};
use graph_tests::{domains, require_loopback_netns};

const DOMAIN: u16 = domains::DEVICES;

fn genome(name: &str) -> String {
    format!("{}/genomes/{name}.genome.json", env!("CARGO_MANIFEST_DIR"))
}

/// The arguments of `trial` of `genome` on `task` (seed 1, `individual`) under `reading`.
fn trial_args<'a>(
    task: &'a str,
    genome: &'a str,
    reading: &'a str,
    individual: &'a str,
) -> [&'a str; 11] {
    [
        "trial",
        "--task",
        task,
        "--genome",
        genome,
        "--seed",
        "1",
        "--individual",
        individual,
        "--reading",
        reading,
    ]
}

/// `trial` of `genome` on `task` (seed 1, `individual`) under `reading`, in process, then
/// over the pair.
fn both(task: &str, genome: &str, reading: &str, individual: &str) -> (String, String) {
    let args = trial_args(task, genome, reading, individual);
    let local = evolver(&args);
    let d = DOMAIN.to_string();
    let mut graph_args = args.to_vec();
    graph_args.extend(["--backend", "graph", "--workers", "/w0", "--domain-id", &d]);
    (local, evolver(&graph_args))
}

/// The outcome of a trial's JSON: fitness and every run.
fn outcome(json: &str) -> (String, String) {
    let v: serde_json::Value = serde_json::from_str(json).unwrap();
    (v["fitness"].to_string(), v["runs"].to_string())
}

#[test]
fn device_models_give_the_same_trial_over_the_graph_as_in_process() {
    if let Err(e) = require_loopback_netns() {
        panic!("{e}");
    }
    let (_sim, _ctl) = pair(
        DOMAIN,
        "/w0",
        &["--topics", "frame", "--resend-ms", "2"],
        &["--topics", "frame"],
    )
    .unwrap();
    let unipolar = genome("tmaze-unipolar-r1");
    let bipolar = genome("phototaxis-bipolar");
    // (task, genome, reading, individuals over the graph). The unipolar T-maze readings
    // with c2c and drawn S_n take six runs (R1 reached), the faults one.
    let cases = [
        ("tmaze", &unipolar, "c2c=0.3", &["0", "7"][..]),
        (
            "tmaze",
            &unipolar,
            "d2d=0.1,sn=2..6,device-seed=5",
            &["0"][..],
        ),
        (
            "tmaze",
            &unipolar,
            "stuck-lrs=0.1,stuck-hrs=0.2",
            &["0"][..],
        ),
        ("phototaxis", &bipolar, "d2d=0.3", &["0", "7"][..]),
        ("phototaxis", &bipolar, "c2c=0.3,levels=16", &["0"][..]),
        ("phototaxis", &bipolar, "stuck-hrs=0.2", &["0"][..]),
    ];
    for (task, genome, reading, individuals) in cases {
        let spec = evolver(&trial_args(task, genome, "spec", "0"));
        for &individual in individuals {
            let (local, graph) = both(task, genome, reading, individual);
            assert_eq!(
                graph, local,
                "{task} {reading} individual {individual}: graph ≠ in process"
            );
            assert!(
                local.contains(&format!("\"reading\": \"{reading}\"")),
                "{local}"
            );
            if individual == "0" {
                assert_ne!(
                    outcome(&local),
                    outcome(&spec),
                    "{task} {reading} changes the trial"
                );
            }
        }
    }
}
