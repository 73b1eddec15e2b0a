//! The graph under faults (issue 32), with the injectors of `scripts/faults/` (`graph_tests::
//! faults`): 5 % of the test domain's UDP datagrams dropped at random for the whole run, a
//! controller killed (SIGKILL) mid-trial and started again, and a sim frozen (SIGSTOP) for
//! longer than the evolver's stall limit. `evolve --backend graph` over two pairs still writes
//! the in-process generations.csv byte for byte. A realtime trial under 1 % loss goes on
//! answering, and the steps it took without their answer (a frozen controller's) are counted
//! and reported in the sim's `trial_end` and summary, not passed over. A frozen node, once
//! continued, replaces the DDS participant that rustdds 0.15.1 lost to the stop
//! (`GraphNode::lost`; docs/model-notes/graph.md, "Faults").
//!
//! Real processes inside a loopback-only namespace (the injectors refuse to run elsewhere);
//! needs the workspace binaries built and iptables installed (scripts/test.sh installs it).

use std::path::{Path, PathBuf};
use std::time::Duration;

use graph_runtime::service::{call_idempotent, Resend};
use graph_tests::faults::{Freeze, Loss};
use graph_tests::graph::{
    assert_same_generations, bin as built, controller, line_with, pair, strings, trial_starts,
    vector, SMALL_EVOLVE,
};
use graph_tests::trial_client::TrialClient;
use graph_tests::wait::within;
use graph_tests::{domains, require_loopback_netns, watchdog, Proc};
use snn_msgs::{SetGenomeRequest, StartTrialRequest};

/// Longer than any run of these tests: the loss undoes itself even if a test hangs.
const LOSS_LIMIT: Duration = Duration::from_secs(900);

fn bin(name: &str) -> PathBuf {
    built(name).unwrap_or_else(|e| panic!("{e}"))
}

/// Reads `sim`'s lines until its `count`-th `trial_start` from now.
fn wait_trial_starts(sim: &Proc, count: usize) {
    trial_starts(sim, count, Duration::from_secs(120)).unwrap();
}

#[test]
fn an_evolution_under_loss_with_a_kill_and_a_freeze_writes_the_in_process_generations() {
    if let Err(e) = require_loopback_netns() {
        panic!("{e}");
    }
    let domain = domains::FAULTS_EVOLVE;
    let frame = ["--topics", "frame"];
    let (sim0, ctl0) = pair(domain, "/w0", &frame, &frame).unwrap();
    let (sim1, _ctl1) = pair(domain, "/w1", &frame, &frame).unwrap();
    let dir = std::env::temp_dir().join(format!("graph-faults-{}", std::process::id()));
    let (local, graph) = (dir.join("local"), dir.join("graph"));
    evolve_in_process(&local);

    let loss = Loss::start(5.0, domain, LOSS_LIMIT).unwrap();
    let mut args = strings(SMALL_EVOLVE);
    args.extend(strings(&[
        "--out",
        &graph.display().to_string(),
        "--backend",
        "graph",
        "--workers",
        "/w0,/w1",
        "--domain-id",
        &domain.to_string(),
    ]));
    let mut evolver = Proc::spawn("evolver_node", &bin("evolver_node"), &args, &[]).unwrap();

    // /w0's controller killed 20 ms into its 3rd trial (a lock-step T-maze run is hundreds of
    // steps) and started again; then /w1's sim frozen 4 s (over the 3 s stall limit) in its
    // 4th trial from then.
    wait_trial_starts(&sim0, 3);
    std::thread::sleep(Duration::from_millis(20));
    drop(ctl0);
    let _ctl0 = controller(domain, "/w0", &frame).unwrap();
    wait_trial_starts(&sim1, 4);
    Freeze::start(sim1.pid(), 4.0).unwrap().wait(4.0).unwrap();

    // As long as the binary's watchdog allows (GRAPH_TESTS_LIMIT_S), no fixed limit of its own:
    // at load 25–40 on 2 cores this evolution ran past 600 s while still progressing; a hang
    // is the watchdog's to diagnose (every thread's backtrace).
    let exit = evolver.wait(watchdog::limit()).unwrap();
    let dropped = loss.stop().unwrap();
    assert!(exit.success(), "graph evolve failed: {exit}");
    assert!(dropped > 0, "the loss rule dropped no datagram");
    assert_same_generations(&local, &graph);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_evolution_whose_evolver_is_frozen_replaces_its_participants_and_writes_the_in_process_generations(
) {
    if let Err(e) = require_loopback_netns() {
        panic!("{e}");
    }
    let domain = domains::FAULTS_EVOLVER;
    let frame = ["--topics", "frame"];
    let (sim, _ctl) = pair(domain, "/w0", &frame, &frame).unwrap();
    let dir = std::env::temp_dir().join(format!("graph-faults-evolver-{}", std::process::id()));
    let (local, graph) = (dir.join("local"), dir.join("graph"));
    evolve_in_process(&local);

    let mut args = strings(SMALL_EVOLVE);
    args.extend(strings(&[
        "--out",
        &graph.display().to_string(),
        "--backend",
        "graph",
        "--workers",
        "/w0",
        "--domain-id",
        &domain.to_string(),
    ]));
    std::fs::create_dir_all(&dir).unwrap();
    let log_path = dir.join("evolver.log");
    let log = std::fs::File::create(&log_path).unwrap();
    let mut evolver =
        Proc::spawn_with_stderr("evolver_node", &bin("evolver_node"), &args, &[], log.into())
            .unwrap();
    // The evolver frozen 2 s in the pair's 3rd trial: every one of its participants (one per
    // worker pair) ends its loops when continued.
    wait_trial_starts(&sim, 3);
    Freeze::start(evolver.pid(), 2.0)
        .unwrap()
        .wait(2.0)
        .unwrap();

    // As long as the binary's watchdog allows (GRAPH_TESTS_LIMIT_S), no fixed limit of its own:
    // at load 25–40 on 2 cores this evolution ran past 600 s while still progressing; a hang
    // is the watchdog's to diagnose (every thread's backtrace).
    let exit = evolver.wait(watchdog::limit()).unwrap();
    let log = std::fs::read_to_string(&log_path).unwrap();
    assert!(exit.success(), "graph evolve failed: {exit}\n{log}");
    assert!(
        log.contains("the evolver's DDS participant stopped"),
        "the freeze did not stop the evolver's participant, or it was not replaced:\n{log}"
    );
    assert_same_generations(&local, &graph);
    let _ = std::fs::remove_dir_all(&dir);
}

fn evolve_in_process(out: &Path) {
    let mut args = strings(SMALL_EVOLVE);
    args.extend(strings(&["--out", &out.display().to_string()]));
    let status = std::process::Command::new(bin("evolver_node"))
        .args(&args)
        .status()
        .expect("run evolver_node");
    assert!(status.success(), "in-process evolve failed");
}

#[test]
fn a_realtime_trial_under_loss_keeps_answering_and_reports_its_missed_steps() {
    if let Err(e) = require_loopback_netns() {
        panic!("{e}");
    }
    let domain = domains::FAULTS_REALTIME;
    let ns = "/rt";
    let frame = ["--topics", "frame"];
    let (sim, ctl) = pair(domain, ns, &frame, &frame).unwrap();
    let client = TrialClient::start("realtime_test", domain, ns).unwrap();
    let set_genome = &client.set_genome;
    let loss = Loss::start(1.0, domain, LOSS_LIMIT).unwrap();
    let call = Resend::within(Duration::from_secs(30));
    let genome = SetGenomeRequest {
        genome_json: vector("1-unipolar.genome.json"),
        synapse_type: "unipolar".into(),
        low_low: String::new(),
        reading: String::new(),
        for_trial: false,
        trial_id: 0,
    };
    let r = smol::block_on(call_idempotent(set_genome, "set_genome", &genome, call)).unwrap();
    assert!(r.accepted, "{r:?}");
    let start = StartTrialRequest {
        task: "tmaze".into(),
        seed: 1,
        trial_id: 1,
        mode: "realtime".into(),
        reading: String::new(),
        phases: String::new(),
        cutoff: String::new(),
    };
    let r = smol::block_on(within(
        Duration::from_secs(30),
        client.start_trial.async_call_service(start),
    ))
    .expect("start_trial answered")
    .unwrap();
    assert!(r.accepted, "{r:?}");

    // 3 s of 64 ms steps, the controller frozen 1 s (about 15 steps without an answer), 3 s.
    std::thread::sleep(Duration::from_secs(3));
    Freeze::start(ctl.pid(), 1.0).unwrap().wait(1.0).unwrap();
    std::thread::sleep(Duration::from_secs(3));
    sim.signal("TERM").unwrap();
    let summary = line_with(&sim, "summary", Duration::from_secs(20), "the summary").unwrap();
    let dropped = loss.stop().unwrap();
    let rt = &summary["realtime"];
    eprintln!("realtime under 1 % loss ({dropped} datagrams dropped): {rt}");
    let steps = rt["steps"].as_u64().expect("steps in the summary");
    let missed = rt["missed_steps"].as_u64().expect("missed_steps reported");
    let answered = rt["answer_latency_us"]["n"].as_u64().unwrap();
    assert!(steps >= 40, "only {steps} realtime steps in 7 s: {rt}");
    // Each step is answered before its tick or missed; the last may be answered after it.
    assert!(
        answered + missed == steps || answered + missed == steps + 1,
        "{answered} answered + {missed} missed != {steps} steps: {rt}"
    );
    assert!(
        missed >= 5,
        "the 1 s freeze made fewer than 5 missed steps: {rt}"
    );
    assert!(
        answered >= steps / 2,
        "fewer than half the steps answered under 1 % loss: {rt}"
    );
}
