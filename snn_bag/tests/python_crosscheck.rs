//! Cross-checks against independent Python readers (docs/model-notes/bags.md, "The rosbag2
//! MCAP layout"): a bag holding every message type is read by rosbags (AnyReader, folder and
//! bare .mcap) and by mcap + mcap_ros2 (CRCs validated, decoded from the bag's schema text);
//! CDR bytes of every type equal rosbags' own `serialize_cdr`. Needs `.venv` from
//! `scripts/python-env.sh`: without it these tests fail.

mod common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::json;
use snn_bag::BagWriter;
use snn_msgs::*;

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("crate sits in the workspace")
        .to_path_buf()
}

fn python() -> PathBuf {
    let python = workspace().join(".venv/bin/python");
    assert!(
        python.exists(),
        "{} is missing: run scripts/python-env.sh to create the Python virtualenv these cross-checks need",
        python.display()
    );
    python
}

fn run_python(script: &str, args: &[&Path]) -> String {
    let out = Command::new(python())
        .arg(workspace().join("tests/python").join(script))
        .args(args)
        .arg(ROS_DISTRO)
        .arg(workspace().join("msgs"))
        .output()
        .expect("python starts");
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "{script} failed ({}):\n{stdout}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    stdout
}

#[test]
fn every_message_type_reads_back_in_rosbags_and_mcap_ros2() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("crosscheck");
    let mut bag = BagWriter::create(&dir).unwrap();
    let samples = common::samples();
    let mut messages = Vec::new();
    let mut qos = BTreeMap::new();
    for (i, (topic, msg)) in samples.iter().enumerate() {
        common::write_any(&mut bag, topic, common::log_time(i), msg).unwrap();
        messages.push(json!({
            "topic": topic, "type": msg.ros_type(), "log_time": common::log_time(i),
            "value": common::to_json(msg),
        }));
        // rmw enum values: KEEP_LAST = 1, RELIABLE = 1, VOLATILE = 2, AUTOMATIC = 1.
        qos.insert(
            topic.clone(),
            json!({"history": 1, "depth": 10, "reliability": 1, "durability": 2, "liveliness": 1}),
        );
    }
    let trial = BTreeMap::from([
        ("task".to_string(), "tmaze".to_string()),
        ("seed".to_string(), "18446744073709551615".to_string()),
        ("fitness".to_string(), "0.8751".to_string()),
    ]);
    bag.add_metadata("trial", trial.clone()).unwrap();
    let genome = "{\"version\": 1, \"hidden\": []}\n";
    bag.add_attachment("genome.json", "application/json", genome.as_bytes())
        .unwrap();
    bag.finish().unwrap();

    let expected = json!({
        "messages": messages,
        "qos": qos,
        "start_ns": common::log_time(0),
        "end_ns": common::log_time(samples.len() - 1),
        "metadata": { "trial": trial },
        "attachments": { "genome.json": ["application/json", genome] },
    });
    let expected_path = tmp.path().join("expected.json");
    std::fs::write(
        &expected_path,
        serde_json::to_string_pretty(&expected).unwrap(),
    )
    .unwrap();
    let report = run_python("check_bag.py", &[&dir, &expected_path]);
    assert!(
        report.contains(&format!(
            "rosbags folder: {} messages compared",
            samples.len()
        )),
        "{report}"
    );
    assert!(
        report.contains(&format!("mcap_ros2: {} messages compared", samples.len())),
        "{report}"
    );
}

#[test]
fn cdr_bytes_equal_rosbags_serialize_cdr() {
    let samples = common::samples();
    let mut values: Vec<serde_json::Value> = samples
        .iter()
        .map(|(_, m)| json!({ "type": m.ros_type(), "value": common::to_json(m) }))
        .collect();
    let mut ours: Vec<Vec<u8>> = samples.iter().map(|(_, m)| m.to_cdr().unwrap()).collect();
    // Service halves are not bag messages but travel as CDR too.
    let trigger_req = TriggerRequest::default();
    let trigger_resp = TriggerResponse {
        success: false,
        message: "no genome".into(),
    };
    let set_req = SetGenomeRequest {
        genome_json: "{\"a\": 1}".into(),
        synapse_type: "unipolar".into(),
        low_low: "keep".into(),
        reading: "input=mean-in".into(),
        for_trial: true,
        trial_id: 3,
    };
    let set_resp = SetGenomeResponse {
        accepted: true,
        message: String::new(),
        genome_id: "g-42".into(),
    };
    let start_req = StartTrialRequest {
        task: "phototaxis".into(),
        seed: 1 << 63,
        trial_id: 9,
        mode: "lockstep".into(),
        reading: "light=unoccluded,bump=refuse".into(),
        phases: "phase1".into(),
        cutoff: "0.1".into(),
    };
    let start_resp = StartTrialResponse {
        accepted: true,
        message: "ok".into(),
        start_x: 0.1,
        start_y: -0.25,
        start_theta: 3.0,
    };
    push_all(&mut values, &mut ours, &trigger_req);
    push_all(&mut values, &mut ours, &trigger_resp);
    push_all(&mut values, &mut ours, &set_req);
    push_all(&mut values, &mut ours, &set_resp);
    push_all(&mut values, &mut ours, &start_req);
    push_all(&mut values, &mut ours, &start_resp);
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("values.json");
    std::fs::write(&path, serde_json::to_string(&values).unwrap()).unwrap();
    let theirs: Vec<String> =
        serde_json::from_str(run_python("cdr_hex.py", &[&path]).trim()).unwrap();
    assert_eq!(theirs.len(), ours.len());
    for ((value, ours), theirs) in values.iter().zip(&ours).zip(&theirs) {
        assert_eq!(&hex(ours), theirs, "CDR of {}", value["type"]);
    }
}

fn push_all<T: RosMessage>(values: &mut Vec<serde_json::Value>, ours: &mut Vec<Vec<u8>>, msg: &T) {
    values.push(json!({ "type": T::ROS_TYPE, "value": serde_json::to_value(msg).unwrap() }));
    ours.push(cdr::to_cdr(msg).unwrap());
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}
