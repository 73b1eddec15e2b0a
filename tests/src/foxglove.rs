//! The Foxglove sink's test client: `tests/foxglove/client.mjs`, the official npm client
//! `@foxglove/ws-protocol` (installed by `scripts/foxglove-env.sh` into `.foxglove-env/`) on
//! Node's WebSocket, started and read by the tests (`tests/foxglove_sink.rs`,
//! `tests/foxglove_live.rs`), and the checks they share on its reports. Test helpers: each
//! panics, with what it saw, when its check fails.

use std::fs::File;
use std::path::{Path, PathBuf};
use std::process::Stdio;
use std::time::{Duration, Instant};

use serde_json::Value;

use crate::graph::workspace;
use crate::Proc;

/// `node --experimental-websocket tests/foxglove/client.mjs url protocol topics seconds`,
/// started; returns once it has subscribed to every channel (its first line).
pub fn start_client(url: &str, protocol: &str, topics: &[String], seconds: u64) -> Proc {
    start(url, protocol, topics, seconds, None)
}

/// The client started with a FILE: it subscribes to `topics` only and writes every message
/// they deliver to `file` until the server closes the connection (read it with
/// [`recorded_messages`] after [`report`]).
pub fn start_recording_client(
    url: &str,
    protocol: &str,
    topics: &[String],
    seconds: u64,
    file: &Path,
) -> Proc {
    start(url, protocol, topics, seconds, Some(file))
}

/// A message the recording client received: its topic, time and bytes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Received {
    /// The channel's topic.
    pub topic: String,
    /// The message time, ns.
    pub time: u64,
    /// The payload (CDR with its encapsulation header).
    pub data: Vec<u8>,
}

/// What [`start_recording_client`] wrote to `file`, in the order received.
pub fn recorded_messages(file: &Path) -> Vec<Received> {
    let text = std::fs::read_to_string(file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
    text.lines()
        .map(|line| {
            let m: Value = serde_json::from_str(line).unwrap_or_else(|e| panic!("{e}: {line}"));
            Received {
                topic: m["topic"].as_str().unwrap().to_string(),
                time: m["timestamp"].as_str().unwrap().parse().unwrap(),
                data: unhex(m["hex"].as_str().unwrap()),
            }
        })
        .collect()
}

fn unhex(hex: &str) -> Vec<u8> {
    (0..hex.len())
        .step_by(2)
        .map(|i| u8::from_str_radix(&hex[i..i + 2], 16).unwrap())
        .collect()
}

fn start(url: &str, protocol: &str, topics: &[String], seconds: u64, file: Option<&Path>) -> Proc {
    let root = workspace();
    let modules = root.join(".foxglove-env/node_modules");
    assert!(
        modules.join("@foxglove/ws-protocol").is_dir(),
        "{} missing: run scripts/foxglove-env.sh first",
        modules.display()
    );
    let args: Vec<String> = [
        "--experimental-websocket",
        "--no-warnings",
        root.join("tests/foxglove/client.mjs").to_str().unwrap(),
        url,
        protocol,
        &topics.join(","),
        &seconds.to_string(),
    ]
    .map(String::from)
    .to_vec();
    let mut args = args;
    args.extend(file.map(|f| f.display().to_string()));
    let modules = modules.display().to_string();
    let env = [("FOXGLOVE_NODE_MODULES", modules.as_str())];
    let node = Proc::spawn("client.mjs", &PathBuf::from("node"), &args, &env).unwrap();
    let subscribed = node
        .json_line(Duration::from_secs(60), "the client's subscriptions")
        .unwrap();
    assert!(subscribed["subscribed"].as_u64() > Some(0), "{subscribed}");
    node
}

/// The client's report (its second line); asserts that it got every topic it waited for.
pub fn report(mut node: Proc, seconds: u64) -> Value {
    let report = node
        .json_line(Duration::from_secs(seconds + 30), "the client's report")
        .unwrap();
    let status = node.wait(Duration::from_secs(10)).unwrap();
    assert!(status.success(), "the client failed ({status}): {report}");
    report
}

/// A client's report, start to end.
pub fn client(url: &str, protocol: &str, topics: &[String], seconds: u64) -> Value {
    report(start_client(url, protocol, topics, seconds), seconds)
}

/// Waits until the log file `log` says where the sink serves; its `ws://` URL.
pub fn served_url(log: &Path, proc: &mut Proc) -> String {
    let deadline = Instant::now() + Duration::from_secs(60);
    loop {
        let text = std::fs::read_to_string(log).unwrap_or_default();
        if let Some(rest) = text.split("foxglove: serving on ").nth(1) {
            return rest.lines().next().unwrap().trim().to_string();
        }
        if let Ok(status) = proc.wait(Duration::ZERO) {
            panic!("exited with {status} before serving: {text}");
        }
        assert!(Instant::now() < deadline, "no serving line: {text}");
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// The channel advertised for `topic`; asserts its encodings, schema name and text.
pub fn assert_channel(report: &Value, topic: &str, ros_type: &str, schema: &str) {
    let channels = report["channels"].as_array().expect("channels");
    let c = channels
        .iter()
        .find(|c| c["topic"] == topic)
        .unwrap_or_else(|| panic!("no channel {topic} in {channels:?}"));
    assert_eq!(c["encoding"], "cdr", "{topic}");
    assert_eq!(c["schemaEncoding"], "ros2msg", "{topic}");
    assert_eq!(c["schemaName"], ros_type, "{topic}");
    assert_eq!(c["schema"].as_str(), Some(schema), "{topic}: schema text");
}

/// The bytes and time of the client's first message on `topic`.
pub fn first(report: &Value, topic: &str) -> (Vec<u8>, u64) {
    let f = &report["first"][topic];
    let hex = f["hex"].as_str().unwrap_or_else(|| panic!("no {topic}"));
    (
        unhex(hex),
        f["timestamp"].as_str().unwrap().parse().unwrap(),
    )
}

/// The transforms' frames as the client's own CDR reader read them.
pub fn assert_tf_frames(report: &Value, topic: &str, count: u64, frame: &str, child: &str) {
    let tf = &report["first"][topic]["tf"];
    assert_eq!(tf["count"], count, "{topic}: {tf}");
    assert_eq!(tf["frame_id"], frame, "{topic}: {tf}");
    assert_eq!(tf["child_frame_id"], child, "{topic}: {tf}");
}

/// Starts `exe args` as `name` with its stderr written to the file `log`.
pub fn spawn_logged(name: &str, exe: &PathBuf, args: &[String], log: &Path) -> Proc {
    let err = File::create(log).unwrap();
    Proc::spawn_with_stderr(name, exe, args, &[], Stdio::from(err)).unwrap()
}
