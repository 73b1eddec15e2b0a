//! Issue 32's wrong evaluation without an error, made deterministic: a `start_trial` that an
//! attempt gave up on is served by the sim after the next attempt's `set_genome` (the soak's
//! sim was frozen with both requests queued). The sim serves the stale request, then the new
//! one; the stale trial's step-0 frame reaches the controller, loaded afresh for the next
//! attempt. Without trial identity the controller stepped that frame and the next trial ran
//! on a network one step ahead: another fitness, no error anywhere. With `set_genome` naming
//! its trial (`SetGenome.for_trial`), the frame is dropped and the trial equals the in-process
//! one bit for bit (docs/model-notes/graph.md, "Trial identity").
//!
//! The sim is made deaf, not frozen: every datagram to its unicast ports is dropped for a
//! while (`graph_tests::faults::Block`, `scripts/faults/block.sh`), so both requests wait in
//! the client's writer and are repaired, in order, when the block ends. A SIGSTOP would end
//! rustdds' loops and the sim would build a new participant that never sees them.
//!
//! Real processes inside a loopback-only namespace; needs the workspace binaries built and
//! iptables installed (scripts/test.sh installs it).

use std::time::Duration;

use evolver::observer::{RunStart, VecObserver};
use evolver::runner::run_trial;
use graph_runtime::service::{call_idempotent, Resend};
use graph_tests::faults::Block;
use graph_tests::graph::{line_with, pair, vector};
use graph_tests::trial_client::TrialClient;
use graph_tests::wait::within;
use graph_tests::{domains, require_loopback_netns};
use snn_arena::{ArenaReading, Task};
use snn_msgs::{SetGenomeRequest, StartTrialRequest};
use snn_network::controller::Controller;
use snn_network::genome::{Genome, SiteRule};

const NS: &str = "/stale";
const SEED: u64 = 77;
/// Longer than the test: the block undoes itself even if the test hangs.
const BLOCK_LIMIT: Duration = Duration::from_secs(120);
const CALL: Duration = Duration::from_secs(30);

fn start(trial_id: u32) -> StartTrialRequest {
    StartTrialRequest {
        task: "tmaze".into(),
        seed: SEED,
        trial_id,
        mode: "lockstep".into(),
        reading: String::new(),
        phases: String::new(),
        cutoff: String::new(),
    }
}

#[test]
fn a_start_trial_served_after_the_next_attempts_set_genome_does_not_step_its_network() {
    if let Err(e) = require_loopback_netns() {
        panic!("{e}");
    }
    let domain = domains::FAULTS_STALE;
    let frame = ["--topics", "frame"];
    let (sim, _ctl) = pair(domain, NS, &frame, &frame).unwrap();
    let client = TrialClient::start("stale_test", domain, NS).unwrap();
    let (set_genome, start_trial) = (&client.set_genome, &client.start_trial);
    let json = vector("1-unipolar.genome.json");
    let load = |trial_id: u32| {
        let req = SetGenomeRequest {
            genome_json: json.clone(),
            synapse_type: "unipolar".into(),
            low_low: String::new(),
            reading: String::new(),
            for_trial: true,
            trial_id,
        };
        let r = smol::block_on(call_idempotent(
            set_genome,
            "set_genome",
            &req,
            Resend::within(CALL),
        ))
        .unwrap();
        assert!(r.accepted, "{r:?}");
    };

    // Attempt 1: the genome for trial 1, then its start_trial to a sim that hears nothing;
    // its reply is never awaited (the worker's call would time out and give up).
    load(1);
    let block = Block::start(sim.pid(), domain, BLOCK_LIMIT).unwrap();
    smol::block_on(start_trial.async_send_request(start(1))).expect("start_trial 1 written");
    // Attempt 2: the genome again, for trial 2 (the controller answers), and its start_trial.
    load(2);
    let id2 =
        smol::block_on(start_trial.async_send_request(start(2))).expect("start_trial 2 written");
    std::thread::sleep(Duration::from_millis(300));
    let dropped = block.stop().unwrap();
    assert!(
        dropped > 0,
        "the block dropped nothing: the requests were not held"
    );

    // The sim serves both, in order: trial 1 (replaced at once), then trial 2.
    let first = line_with(&sim, "trial_start", CALL, "the stale trial's start").unwrap();
    assert_eq!(first["trial_id"], 1, "{first}");
    let second = line_with(&sim, "trial_start", CALL, "the next trial's start").unwrap();
    assert_eq!(second["trial_id"], 2, "{second}");
    let resp = smol::block_on(within(CALL, start_trial.async_receive_response(id2)))
        .expect("start_trial 2 answered")
        .unwrap();
    assert!(resp.accepted, "{resp:?}");
    let end = line_with(&sim, "trial_end", Duration::from_secs(300), "trial 2's end").unwrap();
    assert_eq!(end["trial_id"], 2, "{end}");

    let genome = Genome::from_json(&json, SiteRule::NoIo).unwrap();
    let mut net = Controller::new(&genome, snn_network::action::LowLow::Forward);
    let run = RunStart {
        task: Task::TMaze,
        experiment_seed: 0,
        individual: 0,
        run: 0,
        seed: SEED,
    };
    let mut rec = VecObserver::default();
    let local = run_trial(&mut net, &run, ArenaReading::spec(), &mut rec, |_| None)
        .unwrap()
        .0;
    let pose = rec.steps.last().unwrap().observation.pose;
    let got = [
        end["x"].as_f64().unwrap(),
        end["y"].as_f64().unwrap(),
        end["heading"].as_f64().unwrap(),
    ];
    assert_eq!(
        (
            end["steps"].as_u64(),
            end["fitness"].as_f64().map(f64::to_bits)
        ),
        (Some(local.steps), Some(local.fitness.to_bits())),
        "trial 2 over the graph {end} against in process: {} steps, fitness {}",
        local.steps,
        local.fitness
    );
    assert_eq!(
        got.map(f64::to_bits),
        [pose.x, pose.y, pose.heading].map(f64::to_bits),
        "final pose {got:?} vs {pose:?}"
    );
}
