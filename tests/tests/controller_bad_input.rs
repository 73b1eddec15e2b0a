//! Bad input over the wire (INTERFACES.md `set_genome`, `sensor_frame`): a running
//! `snn_controller` refuses malformed JSON, a synapse type other than the one requested, a
//! 1.5 MB genome and a non-finite weight (`1e999`), each with a message, and keeps its old
//! genome — a lock-step T-maze run made after the refusals equals the in-process run of the old
//! genome (MODEL.md §7: steps, fitness, final pose bit for bit). A 10 MB request sent by another
//! participant just before holds none of this up (reliable delivery waits in order per writer
//! only), and is never acted on (refused by size if it arrived before its sender left). A sensor frame with NaN and
//! out-of-range readings is answered (inputs clamped to [0, 1], §1) with what the in-process
//! network computes from the clamped inputs, and the node keeps running.
//!
//! Real processes inside a loopback-only namespace; the test process is the graph client.

use std::time::{Duration, Instant};

use evolver::observer::{RunStart, VecObserver};
use evolver::runner::run_trial;
use futures::StreamExt;
use graph_runtime::service::{call_idempotent, Resend};
use graph_runtime::{GraphNode, GraphOptions};
use graph_tests::graph::vector;
use graph_tests::graph::{line_with, pair, STARTUP};
use graph_tests::wait::{settle, within};
use graph_tests::{domains, require_loopback_netns};
use snn_arena::{ArenaReading, Task};
use snn_msgs::{topics, SensorFrame, SetGenomeRequest, StartTrialRequest};
use snn_network::controller::Controller;
use snn_network::genome::Genome;
use snn_network::genome::SiteRule;

const NS: &str = "/w0";
/// A service call's limit, copies sent again included (graph_runtime::service::Resend): a
/// bound on liveness, not a speed. At load 10-12 the 1.5 MB request's first copy once took
/// 10.5 s to arrive while the 10 MB request's fragments were being repaired.
const CALL: Duration = Duration::from_secs(30);

#[test]
fn bad_genomes_and_bad_readings_are_refused_or_clamped_and_the_old_genome_keeps_running() {
    if let Err(e) = require_loopback_netns() {
        panic!("{e}");
    }
    let (sim, mut ctl) = pair(
        domains::BAD_INPUT,
        NS,
        &["--topics", "frame"],
        &["--topics", "frame"],
    )
    .unwrap();
    let opts = GraphOptions::new("bad_input_test")
        .with_domain_id(Some(domains::BAD_INPUT))
        .with_namespace(NS);
    let mut node = GraphNode::start(&opts).unwrap();
    let set_genome = node.client_of(&topics::SET_GENOME).unwrap();
    let start_trial = node.client_of(&topics::START_TRIAL).unwrap();
    let frames = node.publish_to(&topics::SENSOR_FRAME).unwrap();
    let answers = node.subscribe_to(&topics::WHEEL_CMD).unwrap();
    // Anyone else on the graph: the oversized request comes from its own participant.
    let mut intruder = GraphNode::start(
        &GraphOptions::new("intruder")
            .with_domain_id(Some(domains::BAD_INPUT))
            .with_namespace(NS),
    )
    .unwrap();
    let intruder_set_genome = intruder.client_of(&topics::SET_GENOME).unwrap();

    let old = vector("1-unipolar.genome.json");
    let genome = Genome::from_json(&old, SiteRule::NoIo).unwrap();
    let request = |json: &str, synapse: &str| SetGenomeRequest {
        genome_json: json.to_owned(),
        synapse_type: synapse.to_owned(),
        low_low: String::new(),
        reading: String::new(),
        for_trial: false,
        trial_id: 0,
    };
    // Every call below is idempotent (a refusal, or the same genome again): sent again while
    // unanswered, as the evolver does (graph_runtime::service).
    let call = |client, req: SetGenomeRequest| {
        let n = req.genome_json.len();
        let t = Instant::now();
        let resp = smol::block_on(call_idempotent(
            client,
            "set_genome",
            &req,
            Resend::within(CALL),
        ))
        .unwrap_or_else(|e| panic!("{n} bytes: {e}"));
        eprintln!("set_genome of {n} bytes answered in {:?}", t.elapsed());
        resp
    };
    smol::block_on(async {
        settle("set_genome", || set_genome.wait_for_service(node.node())).await;
        settle("start_trial", || start_trial.wait_for_service(node.node())).await;
        settle("the intruder's set_genome", || {
            intruder_set_genome.wait_for_service(intruder.node())
        })
        .await;
    });
    let accepted = call(&set_genome, request(&old, "unipolar"));
    assert!(accepted.accepted, "{accepted:?}");

    // 10 MB, ten times MAX_GENOME_JSON_BYTES, sent once by the intruder and not awaited. It is
    // larger than the socket holds at once, so rustdds repairs its fragments for tens of seconds
    // (graph_runtime::service); that must hold back nobody else's requests. The node refuses
    // it by size when it arrives (checked at the end if it has by then).
    let huge = format!("{}{}", old, " ".repeat(10 << 20));
    let huge_id =
        smol::block_on(intruder_set_genome.async_send_request(request(&huge, "unipolar")))
            .expect("the 10 MB request is written");
    let huge_sent = Instant::now();

    // 1e999 overflows f64 (a parser would make it +inf: refused as out of range). 1.5 MB, over
    // the 1 MiB limit too but within one socket buffer, arrives at once and is refused by size.
    let first_weight = format!("\"weight\": {}", genome.connections[0].weight);
    assert!(
        old.contains(&first_weight),
        "the vector's first weight is written as {first_weight}"
    );
    let big = format!("{}{}", old, " ".repeat(3 << 19));
    let bad = [
        (
            request("{\"version\": 1, \"synapse\": ", "unipolar"),
            "not valid JSON",
        ),
        (request(&old, "bipolar"), "synapse type is unipolar"),
        (request(&big, "unipolar"), "bytes"),
        (
            request(
                &old.replacen(&first_weight, "\"weight\": 1e999", 1),
                "unipolar",
            ),
            "out of range",
        ),
    ];
    for (req, says) in bad {
        let resp = call(&set_genome, req);
        assert!(!resp.accepted, "{says}: accepted");
        assert!(
            resp.message.contains(says),
            "refused with {:?}, expected it to say {says:?}",
            resp.message
        );
    }
    // The intruder gives up and leaves the graph, its 10 MB request maybe still in repair (the
    // repair traffic would slow the lock-step run below). Refused if it arrived, never acted on
    // either way: the run below is the old genome's.
    match smol::block_on(within(
        Duration::from_millis(100),
        intruder_set_genome.async_receive_response(huge_id),
    )) {
        Some(Ok(resp)) => {
            assert!(
                !resp.accepted && resp.message.contains("bytes"),
                "10 MB: {resp:?}"
            );
            eprintln!(
                "the 10 MB request was refused within {:?}",
                huge_sent.elapsed()
            );
        }
        Some(Err(e)) => panic!("reading the answer to the 10 MB request: {e:?}"),
        None => eprintln!(
            "the 10 MB request had no answer {:?} after it was sent",
            huge_sent.elapsed()
        ),
    }
    drop(intruder_set_genome);
    drop(intruder);
    smol::block_on(async {
        // The old genome still runs: one lock-step run through the sim equals the in-process run.
        let seed = 77;
        let req = StartTrialRequest {
            task: "tmaze".into(),
            seed,
            trial_id: 1,
            mode: "lockstep".into(),
            reading: String::new(),
            phases: String::new(),
            cutoff: String::new(),
        };
        let resp = within(CALL, start_trial.async_call_service(req))
            .await
            .expect("start_trial answered")
            .unwrap();
        assert!(resp.accepted, "{resp:?}");
    });
    let end = line_with(
        &sim,
        "trial_end",
        Duration::from_secs(120),
        "the sim's trial_end line",
    )
    .unwrap();
    let mut net = Controller::new(&genome, snn_network::action::LowLow::Forward);
    let start = RunStart {
        task: Task::TMaze,
        experiment_seed: 0,
        individual: 0,
        run: 0,
        seed: 77,
    };
    let mut rec = VecObserver::default();
    let local = run_trial(&mut net, &start, ArenaReading::spec(), &mut rec, |_| None)
        .unwrap()
        .0;
    let pose = rec.steps.last().unwrap().observation.pose;
    assert_eq!(end["steps"].as_u64(), Some(local.steps));
    assert_eq!(
        end["fitness"].as_f64().map(f64::to_bits),
        Some(local.fitness.to_bits())
    );
    let got = [
        end["x"].as_f64().unwrap(),
        end["y"].as_f64().unwrap(),
        end["heading"].as_f64().unwrap(),
    ];
    assert_eq!(
        got.map(f64::to_bits),
        [pose.x, pose.y, pose.heading].map(f64::to_bits),
        "final pose {got:?} vs {pose:?}"
    );

    // NaN and out-of-range readings: clamped (NaN → 0, §1 range [0, 1]), answered, no crash.
    // Its stamp (copied into the answer) tells its wheel_cmd from the trial's, still queued.
    let mut frame = SensorFrame {
        step: 0,
        trial_id: 4242,
        light: [f64::NAN, 1.5, 0.25],
        ir: [-3.0, f64::INFINITY, 0.5],
        ..SensorFrame::default()
    };
    frame.header.stamp.sec = 4242;
    let step = Controller::new(&genome, snn_network::action::LowLow::Forward)
        .step(&[0.0, 1.0, 0.25, 0.0, 1.0, 0.5]);
    let (report, (left, right)) = (step.report, step.wheels);
    let resp = call(&set_genome, request(&old, "unipolar"));
    assert!(resp.accepted, "{resp:?}");
    smol::block_on(async {
        let n = node.node();
        settle("sensor_frame subscriber", || {
            frames.wait_for_subscription(n)
        })
        .await;
        let mut stream = Box::pin(answers.async_stream());
        let deadline = Instant::now() + STARTUP;
        // Sent again until answered: a volatile writer may drop what it sends before the
        // reader matched it; the controller answers a repeated (trial id, step) from its cache.
        let cmd = loop {
            frames.publish(frame.clone()).unwrap();
            match within(Duration::from_millis(300), stream.select_next_some()).await {
                Some(Ok((cmd, _))) if cmd.header.stamp == frame.header.stamp => break cmd,
                Some(Ok(_)) => continue,
                _ => assert!(Instant::now() < deadline, "no wheel_cmd for the NaN frame"),
            }
        };
        assert_eq!(
            (cmd.step, cmd.left, cmd.right, cmd.action.as_str()),
            (0, left, right, report.action.as_str())
        );
    });
    assert!(
        ctl.wait(Duration::from_millis(100)).is_err(),
        "the controller is still running"
    );
    ctl.signal("TERM").unwrap();
    assert!(ctl.wait(Duration::from_secs(10)).unwrap().success());
    let _ = sim.signal("TERM");
}
