//! A real trial bag written by the project, read by independent Python readers
//! (docs/model-notes/bags.md, "The rosbag2 MCAP layout"): rosbags' AnyReader deserialises
//! every message, mcap + mcap_ros2 decode every message from the bag's own schema text with
//! CRCs validated, through the zstd-compressed chunks. What they print (poses from odom,
//! commands from wheel_cmd and cmd_vel, fitness from trial_status) must equal what the trial
//! produced (VecObserver), bit for bit. Needs `.venv` from `scripts/python-env.sh`: without it
//! the test fails.

use std::path::{Path, PathBuf};
use std::process::Command;

use evolver::evaluation::Plan;
use evolver::observer::RunResult;
use evolver::observer::{ObservedStep, Observer, RunStart, VecObserver};
use evolver::runner::evaluate_in_process;
use evolver::seeds::experiment_rng;
use evolver::EvolverError;
use evolver_record::bag_recorder::{BagRecorder, EvaluationInfo};
use serde_json::Value;
use snn_arena::live_view::live_view_due;
use snn_arena::{Observation, Task, TrialProgress};
use snn_network::genome::SynapseType;
use snn_network::messages::controller_messages;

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

/// Feeds one evaluation to two recorders.
struct Tee<'a>(&'a mut dyn Observer, &'a mut dyn Observer);
impl Observer for Tee<'_> {
    fn run_start(
        &mut self,
        s: &RunStart,
        first: &Observation,
        status: &TrialProgress,
    ) -> Result<(), EvolverError> {
        self.0.run_start(s, first, status)?;
        self.1.run_start(s, first, status)
    }
    fn step(&mut self, r: &ObservedStep) -> Result<(), EvolverError> {
        self.0.step(r)?;
        self.1.step(r)
    }
    fn run_end(&mut self, r: &RunResult) -> Result<(), EvolverError> {
        self.0.run_end(r)?;
        self.1.run_end(r)
    }
}

const STEP_NS: u64 = 64_000_000;

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// A random unipolar T-maze controller that misses R1 (one run of 4000 steps, §7), seed 9,
/// individual 1: both readers see 12·4000 + 4 + 3·4000 messages plus the live view's latched
/// and periodic ones in zstd chunks; odometry k + 1 is the pose after step k, wheel_cmd and
/// cmd_vel k are step k's command, stamped k·64 ms; the final trial_status is done with the
/// run fitness 8000, which the metadata repeats. The live view: `/tf` the odometry's pose
/// each observation (`odom` → `base_link`), `/tf_static` the six sensor frames once,
/// `/arena_markers` and `/path` at the steps `live_view_due` names, the path ending at the
/// robot and the markers' text saying the step.
#[test]
fn trial_bag_reads_back_in_rosbags_and_mcap_ros2_as_the_trial_ran() {
    let genome = evolver::mutation::random_genome(
        SynapseType::Unipolar,
        snn_network::genome::SiteRule::NoIo,
        &mut experiment_rng(4),
    );
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("trial");
    let info = EvaluationInfo {
        task: Task::TMaze,
        genome: genome.clone(),
        experiment_seed: 9,
        individual: 1,
        source: "test".into(),
        reading: evolver::reading::Reading::spec(),
        wear: None,
    };
    let mut bag = BagRecorder::create(&dir, info).unwrap();
    let mut vec = VecObserver::default();
    let plan = Plan::new(Task::TMaze, 9, 1);
    let eval = evaluate_in_process(&genome, &plan, &mut Tee(&mut vec, &mut bag)).unwrap();
    bag.finish().unwrap();
    let n = vec.steps.len();
    assert_eq!((eval.runs.len(), n, eval.fitness), (1, 4000, 8000.0));

    let out = Command::new(python())
        .arg(workspace().join("tests/python/trial_values.py"))
        .arg(&dir)
        .arg(snn_msgs::ROS_DISTRO)
        .arg(workspace().join("msgs"))
        .output()
        .expect("python starts");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "trial_values.py failed:\n{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report: Value = serde_json::from_str(stdout.trim()).unwrap();
    assert_eq!(report["chunk_compression"], serde_json::json!(["zstd"]));
    assert_eq!(
        report["metadata"]["trial"]["fitness"]
            .as_str()
            .unwrap()
            .parse::<f64>()
            .unwrap(),
        eval.fitness
    );

    // Phase 1 throughout (R1 missed): due at 0, every 16 steps and at the end.
    let due: Vec<u64> = (0..=n as u64)
        .filter(|&k| live_view_due(k, false, k == n as u64))
        .collect();
    for reader in ["rosbags", "mcap_ros2"] {
        let v = &report[reader];
        // 12 simulator topics per answered observation (tf the twelfth), 4 (odom, clock,
        // status, tf) on the final one, 3 controller topics per answer, and the live view's
        // sparse ones: the mounts once, markers and path when due.
        let count = (12 * n + 4 + 3 * n + 1 + 2 * due.len()) as u64;
        assert_eq!(
            (v["count"].as_u64(), v["message_count"].as_u64()),
            (Some(count), Some(count)),
            "{reader}"
        );
        assert_eq!(
            v["topics"]["/odom"].as_u64(),
            Some(n as u64 + 1),
            "{reader}"
        );
        let (odom, wheel, twist) = (
            v["odom"].as_array().unwrap(),
            v["wheel_cmd"].as_array().unwrap(),
            v["cmd_vel"].as_array().unwrap(),
        );
        for (k, r) in vec.steps.iter().enumerate() {
            let t = k as u64 * STEP_NS;
            let o = &odom[k + 1];
            assert_eq!(
                (o[0].as_u64(), f(&o[1]), f(&o[2])),
                (
                    Some(t + STEP_NS),
                    r.observation.pose.x,
                    r.observation.pose.y
                ),
                "{reader} odom {k}"
            );
            let w = &wheel[k];
            let cmd = (
                w[0].as_u64(),
                w[1].as_u64(),
                f(&w[2]),
                f(&w[3]),
                w[4].as_str(),
            );
            assert_eq!(
                cmd,
                (
                    Some(t),
                    Some(k as u64),
                    r.wheels.left,
                    r.wheels.right,
                    Some(r.report.action.as_str())
                ),
                "{reader} wheel_cmd {k}"
            );
            let c =
                controller_messages(&r.report, r.step, (r.wheels.left, r.wheels.right), t).cmd_vel;
            let tw = &twist[k];
            assert_eq!(
                (tw[0].as_u64(), f(&tw[1]), f(&tw[2])),
                (Some(t), c.linear.x, c.angular.z),
                "{reader} cmd_vel {k}"
            );
        }
        let status = v["status"].as_array().unwrap();
        let last = status.last().unwrap();
        assert_eq!(
            (
                last[1].as_u64(),
                last[2].as_u64(),
                f(&last[4]),
                last[5].as_bool()
            ),
            (Some(0), Some(n as u64), eval.runs[0].fitness, Some(true)),
            "{reader}"
        );
        assert!(
            status[..status.len() - 1].iter().all(|s| s[5] == false),
            "{reader}: done before the end"
        );
        live_view_as_recorded(reader, v, odom, &due);
    }
}

/// What [`trial_bag_reads_back_in_rosbags_and_mcap_ros2_as_the_trial_ran`] checks of the live
/// view one reader decoded (`odom` its odometry, `due` the steps markers and path are sent).
fn live_view_as_recorded(reader: &str, v: &Value, odom: &[Value], due: &[u64]) {
    let tf = v["tf"].as_array().unwrap();
    assert_eq!(tf.len(), odom.len(), "{reader}: a tf per odometry");
    for (k, (t, o)) in tf.iter().zip(odom).enumerate() {
        assert_eq!(
            (
                t[0].as_u64(),
                t[1].as_str(),
                t[2].as_str(),
                f(&t[3]),
                f(&t[4])
            ),
            (
                o[0].as_u64(),
                Some("odom"),
                Some("base_link"),
                f(&o[1]),
                f(&o[2])
            ),
            "{reader} tf {k}"
        );
        assert_eq!(
            (f(&t[5]), f(&t[6])),
            (f(&o[3]), f(&o[4])),
            "{reader} tf {k} rotation"
        );
    }
    let mounts = v["tf_static"].as_array().unwrap();
    let children: Vec<&str> = mounts.iter().map(|m| m[2].as_str().unwrap()).collect();
    assert_eq!(
        children,
        ["ps0", "ps2", "ps5", "ls0", "ls2", "ls5"],
        "{reader}"
    );
    assert!(
        mounts
            .iter()
            .all(|m| m[0].as_u64() == Some(0) && m[1] == "base_link"),
        "{reader}: {mounts:?}"
    );
    // ps0 sits 30 mm ahead, 10 mm right of the centre (MODEL.md §5's table).
    assert_eq!(
        (f(&mounts[0][3]), f(&mounts[0][4])),
        (0.030, -0.010),
        "{reader}"
    );
    let times: Vec<u64> = due.iter().map(|k| k * STEP_NS).collect();
    let markers = v["markers"].as_array().unwrap();
    let path = v["path"].as_array().unwrap();
    let at = |list: &[Value]| {
        list.iter()
            .map(|m| m[0].as_u64().unwrap())
            .collect::<Vec<_>>()
    };
    assert_eq!(at(markers), times, "{reader}: markers when due");
    assert_eq!(at(path), times, "{reader}: path when due");
    for m in markers {
        let ns: Vec<&str> = m[1]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s[0].as_str().unwrap())
            .collect();
        assert_eq!(
            ns,
            ["walls", "bulb", "robot", "zones", "zones", "labels", "labels", "trial"],
            "{reader}"
        );
    }
    let last = markers.last().unwrap();
    let text = last[2].as_str().unwrap();
    assert!(
        text.contains("trial 0")
            && text.contains(&format!("step {}", due.last().unwrap()))
            && text.contains("(done)"),
        "{reader}: {text}"
    );
    let (end, pose) = (path.last().unwrap(), odom.last().unwrap());
    assert_eq!(
        (end[1].as_str(), f(&end[3]), f(&end[4])),
        (Some("odom"), f(&pose[1]), f(&pose[2])),
        "{reader}: the path ends at the robot"
    );
}
