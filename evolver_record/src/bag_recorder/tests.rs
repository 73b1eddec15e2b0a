//! The recorder emits exactly what the nodes would publish, for every step of every run,
//! and a bag of it reads back with its metadata and genome.

use super::*;
use evolver::evaluation::Plan;
use evolver::observer::VecObserver;
use evolver::runner::evaluate_in_process;
use evolver::seeds::experiment_rng;
use snn_arena::{ArenaReading, Task};
use snn_msgs::AnyMessage;
use snn_network::genome::{Genome, SiteRule, SynapseType};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

fn genome(seed: u64) -> Genome {
    evolver::mutation::random_genome(
        SynapseType::Unipolar,
        SiteRule::NoIo,
        &mut experiment_rng(seed),
    )
}

/// Two recorders on one evaluation: a tee so the same run feeds both.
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

/// One T-maze evaluation (random genome, no R1: one run of 4000 steps, §7) recorded to a
/// bag: per run of N steps there are N + 1 observations × 11 sim messages and N answers × 3;
/// stamps k · 64 ms; the frame fed at step k holds record k's inputs; the odometry after
/// step k is record k's pose; the commands are record k's; the last status is done with
/// the run fitness 8000; the metadata and the genome attachment make the bag self-contained.
#[test]
fn bag_holds_every_step_record_and_is_self_contained() {
    let g = genome(4);
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("trial");
    let info = EvaluationInfo {
        task: Task::TMaze,
        genome: g.clone(),
        experiment_seed: 9,
        individual: 1,
        source: "test".into(),
        reading: evolver::reading::Reading::spec(),
        wear: None,
    };
    let mut rec = BagRecorder::create(&dir, info).unwrap();
    assert!(tmp.path().join("trial.partial").is_dir());
    let mut vec = VecObserver::default();
    let eval = evaluate_in_process(
        &g,
        &Plan::new(Task::TMaze, 9, 1),
        &mut Tee(&mut vec, &mut rec),
    )
    .unwrap();
    assert_eq!(
        (eval.runs.len(), eval.fitness),
        (1, 8000.0),
        "pick a genome that misses R1"
    );
    let summary = rec.finish().unwrap();
    assert!(!tmp.path().join("trial.partial").exists());
    let reader = snn_bag::BagReader::open(&summary.dir).unwrap();
    assert_eq!(reader.topics().len(), 18);
    let n = eval.runs[0].steps;
    // 12 simulator topics per answered observation (tf the twelfth), odom + clock + status
    // + tf on the final one (no sensors once the trial is over, as the node publishes), 3
    // per answer; the sensors' mounts once, markers and path every 16 steps (n = 4000
    // falls on one) and at step 0.
    assert_eq!(n, 4000);
    assert_eq!(
        reader.message_count(),
        12 * n + 4 + 3 * n + 1 + 2 * (n / 16 + 1)
    );
    let all: Vec<_> = reader.messages().unwrap().map(|m| m.unwrap()).collect();
    let of = |topic: &str| all.iter().filter(|m| m.topic == topic).collect::<Vec<_>>();
    let frames = of("/sensor_frame");
    let odoms = of("/odom");
    let cmds = of("/wheel_cmd");
    assert_eq!((frames.len(), cmds.len()), (n as usize, n as usize));
    assert_eq!(odoms.len(), n as usize + 1);
    for (k, r) in vec.steps.iter().enumerate() {
        let f: snn_msgs::SensorFrame = frames[k].decode().unwrap();
        assert_eq!(
            (frames[k].log_time, f.step, f.network_inputs()),
            (k as u64 * 64_000_000, k as u64, r.inputs)
        );
        let o: snn_msgs::Odometry = odoms[k + 1].decode().unwrap();
        assert_eq!(
            (o.pose.pose.position.x, o.pose.pose.position.y),
            (r.observation.pose.x, r.observation.pose.y)
        );
        let c: snn_msgs::WheelCommand = cmds[k].decode().unwrap();
        assert_eq!(
            (cmds[k].log_time, c.left, c.right, c.action.as_str()),
            (
                k as u64 * 64_000_000,
                r.wheels.left,
                r.wheels.right,
                r.report.action.as_str()
            )
        );
    }
    let last: snn_msgs::TrialStatus = of("/trial_status").last().unwrap().decode().unwrap();
    assert!(last.done && !last.reached_r1);
    assert_eq!(last.fitness, 8000.0);
    let meta = reader.metadata().unwrap();
    assert_eq!(
        meta["trial"]["fitness"].parse::<f64>().unwrap(),
        eval.fitness
    );
    assert_eq!(meta["trial"]["synapse"], "unipolar");
    assert_eq!(meta["runs"]["0.steps"], n.to_string());
    let att = reader.attachments().unwrap();
    let genome_att = att.iter().find(|a| a.name == GENOME_ATTACHMENT).unwrap();
    assert_eq!(
        Genome::from_json(
            std::str::from_utf8(&genome_att.data).unwrap(),
            SiteRule::NoIo
        )
        .unwrap(),
        g
    );
}

/// Runs follow each other in sim time: run r + 1 starts one tick after run r's final
/// observation (here run 0 ends after 2 steps: observations at 0, 64, 128 ms, run 1 at
/// 192 ms), and trial_id is the run index (§7 retests).
#[test]
fn runs_follow_each_other_in_sim_time() {
    let mut msgs = TrialMessages::new(VecSink::default(), ArenaReading::spec());
    let start = |run| RunStart {
        task: Task::TMaze,
        experiment_seed: 1,
        individual: 0,
        run,
        seed: 40 + u64::from(run),
    };
    let first = |run: u32| snn_arena::Trial::new(Task::TMaze, 40 + u64::from(run));
    let t = first(0);
    msgs.run_start(&start(0), t.observation(), &t.status())
        .unwrap();
    let result = RunResult {
        run: 0,
        seed: 40,
        fitness: 8000.0,
        steps: 2,
        reached_r1: false,
        reached_goal: false,
        steps_phase1: 2,
        steps_phase2: 0,
    };
    msgs.run_end(&result).unwrap();
    let t = first(1);
    msgs.run_start(&start(1), t.observation(), &t.status())
        .unwrap();
    let (sink, runs) = msgs.into_parts();
    assert_eq!(runs[0].start_ns, 0);
    let frames: Vec<_> = sink
        .messages
        .iter()
        .filter_map(|(_, t, m)| {
            if let AnyMessage::SensorFrame(f) = m {
                Some((*t, f.trial_id))
            } else {
                None
            }
        })
        .collect();
    assert_eq!(frames, [(0, 0), (192_000_000, 1)]);
}

/// A message on a topic of another type is refused, not written.
#[test]
fn wrong_type_for_a_topic_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let mut bag = EvaluationBag::create(&tmp.path().join("b"), "/").unwrap();
    let err = bag
        .message("odom", 0, snn_msgs::Clock::default().into())
        .unwrap_err();
    let text = evolver::error::Chain(&err).to_string();
    assert!(
        text.contains("rosgraph_msgs/msg/Clock is not the type of topic odom"),
        "{text}"
    );
}

/// Sets `flag` when step `at` comes (stands in for the signal handler).
struct StopAt(u64, Arc<AtomicBool>);
impl Observer for StopAt {
    fn run_start(
        &mut self,
        _: &RunStart,
        _: &Observation,
        _: &TrialProgress,
    ) -> Result<(), EvolverError> {
        Ok(())
    }
    fn step(&mut self, r: &ObservedStep) -> Result<(), EvolverError> {
        if r.step == self.0 {
            self.1.store(true, Ordering::SeqCst);
        }
        Ok(())
    }
    fn run_end(&mut self, _: &RunResult) -> Result<(), EvolverError> {
        Ok(())
    }
}

/// A stop request at step 100 of run 0: the recorder refuses step 100, the runner stops with
/// the stop error, and `finish_stopped` completes a valid bag of the 100 answered steps
/// (observations 0..=100: 12 · 101 + 3 · 100 messages, the sensors' mounts once, markers and
/// path at steps 0, 16, …, 96), marked `complete = false`,
/// `stopped_by = SIGINT`, with run 0 counted as partial (100 steps, start 0); its replay
/// check compares the prefix and says identical.
#[test]
fn a_stopped_recording_is_a_valid_bag_marked_incomplete() {
    let g = genome(4);
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("stopped");
    let info = EvaluationInfo {
        task: Task::TMaze,
        genome: g.clone(),
        experiment_seed: 9,
        individual: 1,
        source: "test".into(),
        reading: evolver::reading::Reading::spec(),
        wear: None,
    };
    let flag = Arc::new(AtomicBool::new(false));
    let mut rec = BagRecorder::create(&dir, info)
        .unwrap()
        .with_stop(Arc::clone(&flag));
    let err = evaluate_in_process(
        &g,
        &Plan::new(Task::TMaze, 9, 1),
        &mut Tee(&mut StopAt(100, flag), &mut rec),
    )
    .unwrap_err();
    assert!(matches!(err, EvolverError::Stopped { .. }), "{err}");
    let summary = rec.finish_stopped("SIGINT").unwrap();
    assert_eq!(summary.message_count, 12 * 101 + 3 * 100 + 1 + 2 * 7);
    let meta = snn_bag::BagReader::open(&summary.dir)
        .unwrap()
        .metadata()
        .unwrap();
    assert_eq!(
        (
            meta["trial"]["complete"].as_str(),
            meta["trial"]["stopped_by"].as_str()
        ),
        ("false", "SIGINT")
    );
    assert_eq!(
        (
            meta["trial"]["runs"].as_str(),
            meta["trial"]["fitness"].as_str()
        ),
        ("1", "NaN")
    );
    assert_eq!(
        (
            meta["runs"]["0.steps"].as_str(),
            meta["runs"]["0.complete"].as_str(),
            meta["runs"]["0.start_ns"].as_str()
        ),
        ("100", "false", "0")
    );
    let bag = crate::replay::RecordedEvaluation::load(&summary.dir).unwrap();
    assert!(!bag.complete);
    assert_eq!(
        crate::replay::check(&bag).unwrap(),
        crate::replay::Outcome::Identical {
            compared: summary.message_count as usize
        }
    );
}

/// A trial bag declares every topic of the table (INTERFACES.md), with its type, each once:
/// `EvaluationBag::create` lists its channels by hand, so this holds it to the table.
#[test]
fn a_trial_bag_holds_every_topic_of_the_table() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("bag");
    EvaluationBag::create(&dir, "/robot")
        .unwrap()
        .finish()
        .unwrap();
    let mut found: Vec<(String, String)> = snn_bag::BagReader::open(&dir)
        .unwrap()
        .topics()
        .into_iter()
        .map(|t| (t.name, t.ros_type))
        .collect();
    let mut table: Vec<(String, String)> = snn_msgs::topics::TOPIC_TABLE
        .iter()
        .map(|e| (format!("/robot/{}", e.name), e.ros_type.to_string()))
        .collect();
    found.sort();
    table.sort();
    assert_eq!(found, table);
}
