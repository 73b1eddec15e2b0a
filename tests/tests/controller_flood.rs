//! A bounded flood over DDS (what `controller_bad_input.rs` does not cover: bytes that do not
//! decode at all, and many of them): from another participant, 1 200 malformed `sensor_frame`
//! samples (random bytes, valid frames cut short, a 4 GB string-length prefix in the header's
//! `frame_id`, 60 KB of noise that DDS must fragment) and 200 malformed `set_genome` requests
//! (random bytes, 4 GB length prefixes, truncated requests) plus 8 oversized ones (1.2 MB, over
//! MAX_GENOME_JSON_BYTES), interleaved with good frames from the test's own participant.
//! Every good frame is answered, with the wheel command the in-process network computes, each
//! within `ANSWER` (a liveness bound, generous for two shared cores, not a speed figure); the
//! controller then still accepts a valid genome, answers each oversized request with a refusal
//! by size, and exits cleanly on SIGTERM; its log shows the malformed samples reached it. The
//! counts and the slowest answer are printed. Bounded: a fixed count, and `FLOOD_LIMIT` in all.
//!
//! Real processes inside a loopback-only namespace; the test process is the graph client.

use std::time::{Duration, Instant};

use futures::StreamExt;
use graph_runtime::service::{call_idempotent, Resend};
use graph_runtime::{GraphNode, GraphOptions};
use graph_tests::graph::{bin, graph_args, STARTUP};
use graph_tests::wait::within;
use graph_tests::{domains, require_loopback_netns, Proc};
use serde::{Deserialize, Serialize};
use snn_msgs::{cdr, topics, RosMessage, RosService, SensorFrame, SetGenome, SetGenomeRequest};
use snn_network::action::LowLow;
use snn_network::controller::Controller;
use snn_network::genome::Genome;
use snn_network::genome::SiteRule;

const NS: &str = "/w0";
const ANSWER: Duration = Duration::from_secs(5);
const FLOOD_LIMIT: Duration = Duration::from_secs(120);
const BAD_FRAMES: usize = 1200;
const BAD_REQUESTS: usize = 200;
const OVERSIZED_REQUESTS: usize = 8;
/// A good frame after every this many bad samples.
const EVERY: usize = 40;

/// Bytes sent as they are: serialised as a CDR tuple (no length prefix), so the sample's
/// body is exactly these bytes under the DDS type of the topic it is published on.
#[derive(Debug, Clone, Deserialize)]
struct Raw(Vec<u8>);

impl Serialize for Raw {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeTuple;
        let mut t = s.serialize_tuple(self.0.len())?;
        for b in &self.0 {
            t.serialize_element(b)?;
        }
        t.end()
    }
}
impl ros2_client::Message for Raw {}

/// A small deterministic generator (xorshift), so a failure is reproducible.
struct Bytes(u64);
impl Bytes {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn vec(&mut self, len: usize) -> Vec<u8> {
        (0..len).map(|_| self.next() as u8).collect()
    }
    /// Up to `max - 1` random bytes.
    fn some(&mut self, max: u64) -> Vec<u8> {
        let len = self.below(max) as usize;
        self.vec(len)
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
}

fn body(msg: &impl RosMessage) -> Vec<u8> {
    cdr::to_cdr_body(msg).unwrap()
}

/// Malformed sample `i` of a kind chosen by `i`.
fn bad_frame(i: usize, g: &mut Bytes, valid: &[u8]) -> Vec<u8> {
    match i % 5 {
        0 => g.some(120),
        1 => valid[..g.below(valid.len() as u64) as usize].to_vec(),
        // stamp, then frame_id's length: 4 GB
        2 => [
            &[1, 0, 0, 0, 2, 0, 0, 0][..],
            &u32::MAX.to_le_bytes(),
            &g.vec(8),
        ]
        .concat(),
        3 if i % 60 == 3 => g.vec(60_000),
        _ => {
            let mut v = valid.to_vec();
            let at = g.below(v.len() as u64) as usize;
            v[at] ^= 0xff;
            v.truncate(at + 1);
            v
        }
    }
}

fn bad_request(i: usize, g: &mut Bytes, valid: &[u8]) -> Vec<u8> {
    match i % 4 {
        0 => g.some(64),
        1 => [&u32::MAX.to_le_bytes()[..], &g.some(32)].concat(),
        2 => valid[..g.below(valid.len() as u64) as usize].to_vec(),
        // genome_json fine, synapse_type's length 4 GB
        _ => {
            let json = body(&SetGenomeRequest::default());
            [&json[..4], &u32::MAX.to_le_bytes()].concat()
        }
    }
}

#[test]
fn a_flood_of_malformed_and_oversized_input_leaves_good_frames_answered() {
    if let Err(e) = require_loopback_netns() {
        panic!("{e}");
    }
    let mut args = vec!["run".to_string(), "--topics".into(), "frame".into()];
    args.extend(graph_args(domains::FLOOD, NS));
    // Its log (a warning per undecodable sample) goes to a file: what it says it received.
    let log_dir = tempfile::tempdir().unwrap();
    let log_path = log_dir.path().join("controller.log");
    let mut ctl = Proc::spawn_with_stderr(
        "snn_controller_node",
        &bin("snn_controller_node").unwrap(),
        &args,
        &[("RUST_LOG", "warn"), ("NO_COLOR", "1")],
        std::fs::File::create(&log_path).unwrap().into(),
    )
    .unwrap();
    let opts = |name| {
        GraphOptions::new(name)
            .with_domain_id(Some(domains::FLOOD))
            .with_namespace(NS)
    };
    let mut node = GraphNode::start(&opts("flood_test")).unwrap();
    let set_genome = node.client_of(&topics::SET_GENOME).unwrap();
    let frames = node.publish_to(&topics::SENSOR_FRAME).unwrap();
    let answers = node.subscribe_to(&topics::WHEEL_CMD).unwrap();
    let mut intruder = GraphNode::start(&opts("intruder")).unwrap();
    // Keep-all, so the writer drops nothing of the flood it has not delivered yet.
    let mut qos = ros2_client::QosProfile::from(topics::SENSOR_FRAME.qos());
    qos.history = ros2_client::qos::History::KeepAll;
    let raw_frames = intruder
        .publisher::<Raw>(
            topics::SENSOR_FRAME.name(),
            SensorFrame::PACKAGE,
            SensorFrame::NAME,
            &qos,
        )
        .unwrap();
    let raw_requests = intruder
        .client::<Raw, snn_msgs::SetGenomeResponse>(
            topics::SET_GENOME.name(),
            SetGenome::PACKAGE,
            SetGenome::NAME,
        )
        .unwrap();

    let json = std::fs::read_to_string(format!(
        "{}/../snn_controller_node/network/tests/vectors/1-unipolar.genome.json",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let genome = Genome::from_json(&json, SiteRule::NoIo).unwrap();
    let good_request = SetGenomeRequest {
        genome_json: json.clone(),
        synapse_type: "unipolar".into(),
        low_low: String::new(),
        reading: String::new(),
        for_trial: false,
        trial_id: 0,
    };
    let set = |req: &SetGenomeRequest| {
        smol::block_on(call_idempotent(
            &set_genome,
            "set_genome",
            req,
            Resend::within(STARTUP),
        ))
        .unwrap()
    };
    assert!(set(&good_request).accepted);

    let inputs = [0.9, 0.1, 0.4, 0.0, 0.7, 0.2];
    let step = Controller::new(&genome, LowLow::default()).step(&inputs);
    let (expected, (left, right)) = (step.report, step.wheels);
    let good = |k: u32| {
        let mut f = SensorFrame {
            trial_id: 9000 + k,
            light: [inputs[0], inputs[1], inputs[2]],
            ir: [inputs[3], inputs[4], inputs[5]],
            ..SensorFrame::default()
        };
        f.header.stamp.sec = 9000 + k as i32;
        f
    };
    let valid_frame = body(&good(0));
    let valid_request = body(&good_request);
    let oversized = SetGenomeRequest {
        genome_json: format!("{json}{}", " ".repeat(1_200_000)),
        synapse_type: "unipolar".into(),
        low_low: String::new(),
        reading: String::new(),
        for_trial: false,
        trial_id: 0,
    };

    let mut oversized_ids = Vec::new();
    let mut g = Bytes(0x9e37_79b9_7f4a_7c15);
    let started = Instant::now();
    let mut slowest = Duration::ZERO;
    let (mut sent_frames, mut sent_requests, mut answered) = (0, 0, 0u32);
    smol::block_on(async {
        let n = node.node();
        let deadline = Instant::now() + STARTUP;
        while within(Duration::from_millis(250), frames.wait_for_subscription(n))
            .await
            .is_none()
        {
            assert!(Instant::now() < deadline, "sensor_frame not matched");
        }
        let m = intruder.node();
        while within(
            Duration::from_millis(250),
            raw_frames.wait_for_subscription(m),
        )
        .await
        .is_none()
        {
            assert!(
                Instant::now() < deadline,
                "the intruder's sensor_frame not matched"
            );
        }
        while within(Duration::from_millis(250), raw_requests.wait_for_service(m))
            .await
            .is_none()
        {
            assert!(
                Instant::now() < deadline,
                "the intruder's set_genome not matched"
            );
        }
        let mut stream = Box::pin(answers.async_stream());
        let mut k = 0u32;
        let total = BAD_FRAMES + BAD_REQUESTS + OVERSIZED_REQUESTS;
        for i in 0..total {
            assert!(
                started.elapsed() < FLOOD_LIMIT,
                "flood took over {FLOOD_LIMIT:?}"
            );
            if i < BAD_FRAMES {
                raw_frames
                    .publish(Raw(bad_frame(i, &mut g, &valid_frame)))
                    .unwrap();
                sent_frames += 1;
            } else if i < BAD_FRAMES + BAD_REQUESTS {
                let req = Raw(bad_request(i, &mut g, &valid_request));
                raw_requests.async_send_request(req).await.unwrap();
                sent_requests += 1;
            } else {
                let req = Raw(body(&oversized));
                oversized_ids.push(raw_requests.async_send_request(req).await.unwrap());
                sent_requests += 1;
            }
            if i % EVERY != EVERY - 1 && i != total - 1 {
                continue;
            }
            // A good frame, sent again until answered (a volatile writer may drop a sample
            // sent before a rematch); the answer is told apart by its stamp.
            let frame = good(k);
            k += 1;
            let asked = Instant::now();
            let cmd = loop {
                frames.publish(frame.clone()).unwrap();
                match within(Duration::from_millis(300), stream.select_next_some()).await {
                    Some(Ok((cmd, _))) if cmd.header.stamp == frame.header.stamp => break cmd,
                    _ => assert!(
                        asked.elapsed() < ANSWER,
                        "good frame {k} unanswered after {ANSWER:?}, {i} bad samples in"
                    ),
                }
            };
            slowest = slowest.max(asked.elapsed());
            answered += 1;
            assert_eq!(
                (cmd.step, cmd.left, cmd.right, cmd.action.as_str()),
                (0, left, right, expected.action.as_str()),
                "good frame {k}"
            );
        }
    });
    println!(
        "flood: {sent_frames} malformed sensor frames, {sent_requests} malformed or oversized set_genome requests in {:.1} s; {answered} good frames answered, slowest in {:.0} ms",
        started.elapsed().as_secs_f64(),
        slowest.as_secs_f64() * 1e3
    );
    assert_eq!(
        answered as usize,
        (BAD_FRAMES + BAD_REQUESTS + OVERSIZED_REQUESTS).div_ceil(EVERY)
    );
    // Still in service: a valid genome is accepted, and SIGTERM ends it cleanly.
    assert!(set(&good_request).accepted);
    // The oversized requests came after the malformed ones from the same reliable writer: each
    // is answered, refused by its size.
    for id in oversized_ids {
        let resp = smol::block_on(within(STARTUP, raw_requests.async_receive_response(id)))
            .expect("an oversized request is answered")
            .unwrap();
        assert!(!resp.accepted && resp.message.contains("bytes"), "{resp:?}");
    }
    drop(raw_requests);
    drop(raw_frames);
    drop(intruder);
    assert!(
        ctl.wait(Duration::from_millis(100)).is_err(),
        "the controller is still running"
    );
    ctl.signal("TERM").unwrap();
    assert!(ctl.wait(Duration::from_secs(10)).unwrap().success());
    // What reached the controller and did not decode (its reader keeps the last 10 samples,
    // so under a flood some are dropped before it takes them: at least one of each kind).
    let log = std::fs::read_to_string(&log_path).unwrap();
    let frames_refused = log.matches("undecodable sensor_frame").count();
    let requests_refused = log.matches("undecodable set_genome request").count();
    println!(
        "flood: the controller logged {frames_refused} undecodable sensor frames and {requests_refused} undecodable set_genome requests"
    );
    assert!(
        frames_refused > 0 && requests_refused > 0,
        "the flood never reached the controller:\n{log}"
    );
    assert!(!log.contains("panicked"), "{log}");
}
