//! Issue 14: a reply that a server writes before it has matched the client's reply reader still
//! reaches the client (graph_runtime::qos::service_reply).
//!
//! The race made deterministic: a raw DDS client (rustdds, the Enhanced service mapping's
//! topics and types) sends a `set_genome` request, waits until the controller's request reader
//! has acknowledged it and the controller has had time to answer, and only then creates its
//! reply reader. With a volatile reply writer that answer is a GAP for the late reader and never
//! arrives; a transient-local one sends it when the reader matches. The reply carries the
//! request's sample identity (how ros2-client's clients match replies to requests).
//!
//! Real processes inside a loopback-only namespace.

use std::time::{Duration, Instant};

use graph_runtime::rustdds::dds::statusevents::{DataWriterStatus, StatusEvented};
use graph_runtime::rustdds::no_key::{DataReader, DataWriter};
use graph_runtime::rustdds::{
    CDRDeserializerAdapter, CDRSerializerAdapter, QosPolicies, TopicKind,
};
use graph_runtime::{participant, qos, GraphOptions};
use graph_tests::graph::controller;
use graph_tests::graph::vector;
use graph_tests::{domains, require_loopback_netns};
use snn_msgs::{SetGenomeRequest, SetGenomeResponse};

const NS: &str = "/race";

#[test]
fn a_reply_written_before_the_client_reply_reader_matched_still_arrives() {
    if let Err(e) = require_loopback_netns() {
        panic!("{e}");
    }
    let _ctl = controller(domains::REPLY_RACE, NS, &["--topics", "frame"]).unwrap();
    let dp =
        participant(&GraphOptions::new("raw_client").with_domain_id(Some(domains::REPLY_RACE)))
            .unwrap();
    // The client side of rclcpp's services default: reliable, volatile, keep-last 10.
    let client_qos: QosPolicies = (&qos::service()).into();
    let request_topic = dp
        .create_topic(
            format!("rq{NS}/snn_controller/set_genomeRequest"),
            "snn_msgs::srv::dds_::SetGenome_Request_".into(),
            &client_qos,
            TopicKind::NoKey,
        )
        .unwrap();
    let reply_topic = dp
        .create_topic(
            format!("rr{NS}/snn_controller/set_genomeReply"),
            "snn_msgs::srv::dds_::SetGenome_Response_".into(),
            &client_qos,
            TopicKind::NoKey,
        )
        .unwrap();
    let publisher = dp.create_publisher(&client_qos).unwrap();
    let subscriber = dp.create_subscriber(&client_qos).unwrap();
    let writer: DataWriter<SetGenomeRequest, CDRSerializerAdapter<SetGenomeRequest>> = publisher
        .create_datawriter_no_key(&request_topic, None)
        .unwrap();

    let deadline = Instant::now() + Duration::from_secs(30);
    loop {
        match writer.try_recv_status() {
            Some(DataWriterStatus::PublicationMatched { .. }) => break,
            Some(_) => continue,
            None => {
                assert!(
                    Instant::now() < deadline,
                    "the controller's request reader was not found"
                );
                std::thread::sleep(Duration::from_millis(20));
            }
        }
    }
    let request = SetGenomeRequest {
        genome_json: vector("1-unipolar.genome.json"),
        synapse_type: "unipolar".into(),
        low_low: String::new(),
        reading: String::new(),
        for_trial: false,
        trial_id: 0,
    };
    let identity = writer
        .write_with_options(request, Default::default())
        .unwrap();
    assert!(
        writer
            .wait_for_acknowledgments(Duration::from_secs(30))
            .unwrap(),
        "the controller acknowledged the request"
    );
    // The controller answers an acknowledged request within a millisecond or so.
    std::thread::sleep(Duration::from_millis(500));

    let mut reader: DataReader<SetGenomeResponse, CDRDeserializerAdapter<SetGenomeResponse>> =
        subscriber
            .create_datareader_no_key(&reply_topic, None)
            .unwrap();
    let deadline = Instant::now() + Duration::from_secs(10);
    let reply = loop {
        if let Some(sample) = reader.take_next_sample().unwrap() {
            let ours = sample.sample_info().related_sample_identity() == Some(identity);
            if ours {
                break sample.into_value();
            }
        }
        assert!(
            Instant::now() < deadline,
            "no reply to a request answered before the reply reader existed"
        );
        std::thread::sleep(Duration::from_millis(20));
    };
    assert!(reply.accepted, "{reply:?}");
}
