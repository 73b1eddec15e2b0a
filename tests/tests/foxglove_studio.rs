//! Issue 28: Foxglove Studio 1.48 itself, in headless Chromium, looked at as a person would.
//! `tests/foxglove/studio/` holds the page around the prebuilt app library
//! `@foxglove/studio-base` 1.48.0 (index.html, main.js), its static server (serve.mjs) and the
//! driver (drive.mjs: puppeteer-core over the DevTools protocol with the system's Chromium);
//! `scripts/foxglove-studio-env.sh` installs them into `.foxglove-env/studio/`.
//!
//! - **Live**: `arena_sim_node --foxglove` and `snn_controller_node run --genome` (the shipped
//!   bag's genome) in the root namespace; a T-maze trial started over DDS in real time. Studio
//!   connects through its deep link; its WebSocket player offers only `foxglove.websocket.v1`
//!   and is served through the sink's bridge.
//! - **The shipped bag**: `bags/tmaze_unipolar/tmaze_unipolar_0.mcap`, opened as a remote
//!   file from the page's own server.
//!
//! Each time, with the layout bags/foxglove_layout.json: the data source sidebar lists
//! `/tf`, `/tf_static`, `/arena_markers` and `/path` with their types and messages received,
//! its Problems tab says "No problems found", the 3D panel's settings list the eight frames
//! of the tree (odom, base_link and the six sensors) and flag no error, and the page logged
//! no error. The live screenshot is written to `$FOXGLOVE_STUDIO_SCREENSHOT` when set
//! (docs/images/foxglove-live.png was made so).
//!
//! Skips, saying why, only when the set-up script recorded that it could not install
//! (`.foxglove-env/studio/UNAVAILABLE`); fails when the set-up was not run. Everything, the
//! browser too, runs inside the loopback-only namespace of the test run.

use std::path::{Path, PathBuf};
use std::time::Duration;

use graph_runtime::service::{call_idempotent, Resend};
use graph_runtime::{GraphNode, GraphOptions};
use graph_tests::foxglove::{served_url, spawn_logged};
use graph_tests::graph::{bin, graph_args, node, strings, workspace};
use graph_tests::wait::settle;
use graph_tests::{domains, require_loopback_netns, Proc};
use serde_json::Value;
use snn_msgs::StartTrialRequest;

/// How long one look at Studio may take (the app is a 56 MB bundle; a loaded 2-core machine
/// takes about a minute to start it).
const LOOK_S: u64 = 360;

/// The installed packages' folder, or `None` when the set-up could not install them (then
/// the test says so and skips).
fn studio_env() -> Option<PathBuf> {
    let dir = workspace().join(".foxglove-env/studio");
    if let Ok(reason) = std::fs::read_to_string(dir.join("UNAVAILABLE")) {
        eprintln!(
            "SKIPPED: Foxglove Studio is not installed here: {}",
            reason.trim()
        );
        return None;
    }
    let modules = dir.join("node_modules");
    assert!(
        modules
            .join("@foxglove/studio-base/assets/index.js")
            .is_file(),
        "{} missing: run scripts/foxglove-studio-env.sh first",
        modules.display()
    );
    Some(modules)
}

/// The page's server (serve.mjs), and its URL.
fn serve(modules: &Path) -> (Proc, String) {
    let root = workspace();
    let args = strings(&[
        root.join("tests/foxglove/studio/serve.mjs")
            .to_str()
            .unwrap(),
        modules.to_str().unwrap(),
        "0",
    ]);
    let server = Proc::spawn("serve.mjs", &PathBuf::from("node"), &args, &[]).unwrap();
    let line = server
        .json_line(Duration::from_secs(30), "the page server's port")
        .unwrap();
    let url = format!("http://127.0.0.1:{}/", line["port"]);
    (server, url)
}

/// One browser at a time: the two tests' looks share two cores.
static ONE_BROWSER: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// drive.mjs's report of one look at Studio (`mode` live or file), with a screenshot.
fn look(modules: &Path, page: &str, mode: &str, arg: &str, shot: &Path) -> Value {
    let _one = ONE_BROWSER.lock().unwrap_or_else(|e| e.into_inner());
    let root = workspace();
    let args = strings(&[
        root.join("tests/foxglove/studio/drive.mjs")
            .to_str()
            .unwrap(),
        modules.to_str().unwrap(),
        page,
        mode,
        arg,
        shot.to_str().unwrap(),
        &LOOK_S.to_string(),
    ]);
    let mut driver = Proc::spawn("drive.mjs", &PathBuf::from("node"), &args, &[]).unwrap();
    let report = driver
        .json_line(Duration::from_secs(LOOK_S + 60), "Studio's report")
        .unwrap();
    let status = driver.wait(Duration::from_secs(30)).unwrap();
    assert!(status.success(), "drive.mjs failed ({status}): {report}");
    report
}

/// What a person checks: the topics listed and received, no problems, the frames resolved, no
/// error flagged or logged, a screenshot taken.
fn assert_shows_the_arena(report: &Value, shot: &Path) {
    let topics = report["topics"].as_array().expect("topics");
    for (topic, ros_type) in [
        ("/tf", "tf2_msgs/msg/TFMessage"),
        ("/tf_static", "tf2_msgs/msg/TFMessage"),
        ("/arena_markers", "visualization_msgs/msg/MarkerArray"),
        ("/path", "nav_msgs/msg/Path"),
    ] {
        let t = topics
            .iter()
            .find(|t| t["topic"] == topic)
            .unwrap_or_else(|| panic!("{topic} not listed: {report}"));
        assert_eq!(t["type"], ros_type, "{topic}");
        let count: u64 = t["count"]
            .as_str()
            .unwrap_or("")
            .replace(',', "")
            .parse()
            .unwrap_or_else(|_| panic!("{topic}: no message received: {t}"));
        assert!(count > 0, "{topic}: {t}");
    }
    let problems = report["problems_tab"].as_str().unwrap_or("");
    assert!(problems.contains("No problems found"), "{problems}");
    // the Transforms section as a tree: each frame indented (two no-break spaces a level)
    // under its parent, so odom → base_link → the six sensors is resolved
    let frames: Vec<(usize, &str)> = report["frames"]
        .as_array()
        .expect("frames")
        .iter()
        .filter_map(Value::as_str)
        .map(|row| {
            let name = row.trim_start_matches(['\u{a0}', ' ']);
            ((row.chars().count() - name.chars().count()) / 2, name)
        })
        .collect();
    assert!(frames.contains(&(0, "odom")), "{frames:?} in {report}");
    assert!(frames.contains(&(1, "base_link")), "{frames:?}");
    for sensor in ["ps0", "ps2", "ps5", "ls0", "ls2", "ls5"] {
        assert!(frames.contains(&(2, sensor)), "frame {sensor}: {frames:?}");
    }
    assert!(
        report["settings"]
            .as_str()
            .unwrap_or("")
            .contains("Display frame\nodom"),
        "{report}"
    );
    assert_eq!(
        report["error_icons"], 0,
        "the 3D panel flags an error: {report}"
    );
    assert_eq!(
        report["errors"],
        serde_json::json!([]),
        "the page logged errors"
    );
    assert!(
        std::fs::metadata(shot).unwrap().len() > 10_000,
        "screenshot"
    );
}

#[test]
fn studio_opens_the_shipped_bag() {
    let Some(modules) = studio_env() else { return };
    let (_server, page) = serve(&modules);
    let tmp = tempfile::tempdir().unwrap();
    let shot = tmp.path().join("bag.png");
    let bag = format!("{page}bags/tmaze_unipolar/tmaze_unipolar_0.mcap");
    let report = look(&modules, &page, "file", &bag, &shot);
    assert_shows_the_arena(&report, &shot);
    // the whole bag: the 2739 steps of its runs
    let tf = report["topics"]
        .as_array()
        .unwrap()
        .iter()
        .find(|t| t["topic"] == "/tf")
        .unwrap();
    let recorded = snn_bag::BagReader::open(workspace().join("bags/tmaze_unipolar"))
        .unwrap()
        .messages()
        .unwrap()
        .filter(|m| m.as_ref().unwrap().topic == "/tf")
        .count();
    assert_eq!(
        tf["count"].as_str().unwrap().replace(',', ""),
        recorded.to_string(),
        "every /tf message of the bag"
    );
}

#[test]
fn studio_shows_a_live_arena_sim_trial() {
    if let Err(e) = require_loopback_netns() {
        panic!("{e}");
    }
    let Some(modules) = studio_env() else { return };
    let root = workspace();
    let tmp = tempfile::tempdir().unwrap();
    let log = tmp.path().join("arena.log");
    let mut args = strings(&["--foxglove", "0"]);
    args.extend(graph_args(domains::STUDIO, "/"));
    let mut sim = spawn_logged(
        "arena_sim_node --foxglove",
        &bin("arena_sim_node").unwrap(),
        &args,
        &log,
    );
    let ws = served_url(&log, &mut sim);
    sim.json_line(Duration::from_secs(30), "the sim's ready line")
        .unwrap();
    let genome = root.join("bags/tmaze_unipolar_genome.json");
    let mut ctl_args = strings(&["run", "--genome", genome.to_str().unwrap()]);
    ctl_args.extend(graph_args(domains::STUDIO, "/"));
    let ctl = node("snn_controller_node", &ctl_args).unwrap();

    // a real-time T-maze trial (64 ms a step, about three minutes): Studio joins it running
    let opts = GraphOptions::new("studio_test").with_domain_id(Some(domains::STUDIO));
    let mut client = GraphNode::start(&opts).unwrap();
    let start = client.client_of(&snn_msgs::topics::START_TRIAL).unwrap();
    let request = StartTrialRequest {
        trial_id: 0,
        task: "tmaze".into(),
        seed: 3,
        mode: "realtime".into(),
        ..StartTrialRequest::default()
    };
    let answer = smol::block_on(async {
        // made again: ros2-client's match wait can miss an event and then waits forever
        settle("start_trial", || start.wait_for_service(client.node())).await;
        call_idempotent(
            &start,
            "start_trial",
            &request,
            Resend::within(Duration::from_secs(30)),
        )
        .await
    })
    .unwrap();
    assert!(answer.accepted, "{answer:?}");

    let (_server, page) = serve(&modules);
    let shot = std::env::var_os("FOXGLOVE_STUDIO_SCREENSHOT")
        .map(PathBuf::from)
        .unwrap_or_else(|| tmp.path().join("live.png"));
    let report = look(&modules, &page, "live", &ws, &shot);
    assert_shows_the_arena(&report, &shot);
    let source = report["source"].to_string();
    assert!(
        source.contains("127.0.0.1"),
        "connected to the sink: {source}"
    );
    drop(ctl);
    drop(sim);
}
