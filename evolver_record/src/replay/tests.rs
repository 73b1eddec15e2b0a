//! Replay of a freshly recorded T-maze bag (random unipolar genome that misses R1: one run of
//! 4000 steps, §7): check and drive say identical; a bag with one altered odometry message
//! is caught at that run, step, topic and field.

use super::*;
use crate::bag_recorder::{BagRecorder, EvaluationBag};
use evolver::evaluation::Plan;
use evolver::observer::Observer;
use evolver::runner::evaluate_in_process;
use evolver::seeds::experiment_rng;
use snn_arena::Task;
use snn_network::genome::{SiteRule, SynapseType};

fn record(dir: &Path) -> RecordedEvaluation {
    let genome = evolver::mutation::random_genome(
        SynapseType::Unipolar,
        SiteRule::NoIo,
        &mut experiment_rng(4),
    );
    let info = EvaluationInfo {
        task: Task::TMaze,
        genome: genome.clone(),
        experiment_seed: 9,
        individual: 1,
        source: "test".into(),
        reading: evolver::reading::Reading::spec(),
        wear: None,
    };
    let mut rec = BagRecorder::create(dir, info).unwrap();
    evaluate_in_process(
        &genome,
        &Plan::new(Task::TMaze, 9, 1),
        &mut rec as &mut dyn Observer,
    )
    .unwrap();
    rec.finish().unwrap();
    RecordedEvaluation::load(dir).unwrap()
}

/// Copies `bag` to `dir` with the odometry of run 0 step `step` moved 1 mm in x.
fn altered_copy(src: &Path, bag: &RecordedEvaluation, dir: &Path, step: u64) {
    let reader = BagReader::open(src).unwrap();
    let mut out = EvaluationBag::create(dir, "/").unwrap();
    let names: Vec<&'static str> = snn_msgs::topics::TOPIC_TABLE
        .iter()
        .map(|e| e.name)
        .collect();
    for (topic, t, m) in &bag.messages {
        let name = names
            .iter()
            .find(|n| **n == topic.as_str())
            .copied()
            .unwrap();
        let mut m = m.clone();
        if let AnyMessage::Odometry(o) = &mut m {
            if *t == step * ROBOT_STEP_NS {
                o.pose.pose.position.x += 0.001;
            }
        }
        crate::bag_recorder::MessageSink::message(&mut out, name, *t, m).unwrap();
    }
    for (name, map) in reader.metadata().unwrap() {
        if name != "rosbag2" {
            out.add_metadata(&name, map).unwrap();
        }
    }
    for a in reader.attachments().unwrap() {
        out.add_attachment(&a.name, &a.media_type, &a.data).unwrap();
    }
    out.finish().unwrap();
}

#[test]
fn check_and_drive_say_identical_and_an_altered_bag_is_caught() {
    let tmp = tempfile::tempdir().unwrap();
    let src = tmp.path().join("fresh");
    let bag = record(&src);
    assert_eq!(bag.fitness, 8000.0);
    let n = bag.messages.len();
    assert_eq!(check(&bag).unwrap(), Outcome::Identical { compared: n });
    assert_eq!(
        drive(&bag).unwrap(),
        Outcome::Identical { compared: 3 * 4000 }
    );

    let bad_dir = tmp.path().join("altered");
    altered_copy(&src, &bag, &bad_dir, 1234);
    let bad = RecordedEvaluation::load(&bad_dir).unwrap();
    let Outcome::Differs {
        run,
        step,
        difference,
    } = check(&bad).unwrap()
    else {
        panic!("not caught")
    };
    assert_eq!((run, step, difference.topic.as_str()), (0, 1234, "odom"));
    assert_eq!(difference.field, "pose.pose.position.x");
    assert_eq!(difference.log_time, 1234 * 64_000_000);
    // drive only reads frames and commands: the altered odometry does not concern it
    assert!(matches!(drive(&bad).unwrap(), Outcome::Identical { .. }));
}

/// A bag recorded with wear counted under a device model carries the `wear` record, which
/// is the in-process `evaluate_with_wear`'s of the same evaluation; check and drive rebuild
/// the evaluation's devices from the bag's seeds and say identical, and check re-counts the
/// wear and refuses a bag whose record was altered. A bag without wear has no record.
#[test]
fn a_bag_recorded_with_wear_carries_it_and_replays() {
    let tmp = tempfile::tempdir().unwrap();
    assert!(record(&tmp.path().join("plain")).wear.is_none());
    let genome = evolver::mutation::random_genome(
        SynapseType::Unipolar,
        SiteRule::NoIo,
        &mut experiment_rng(4),
    );
    let reading: evolver::reading::Reading = "stuck-hrs=0.2,d2d=0.3".parse().unwrap();
    let info = EvaluationInfo {
        task: Task::TMaze,
        genome: genome.clone(),
        experiment_seed: 9,
        individual: 1,
        source: "test".into(),
        reading,
        wear: Some(1_000),
    };
    let dir = tmp.path().join("worn");
    crate::rerun::record_in_process(info, &dir, None, crate::rerun::RecordRuns::All).unwrap();
    let bag = RecordedEvaluation::load(&dir).unwrap();
    let plan = Plan::new(Task::TMaze, 9, 1).under(&reading);
    let (eval, wear) = evolver::wear::evaluate_with_wear(&genome, &plan, 1_000).unwrap();
    assert!(wear.total > 0, "a busy network");
    assert_eq!(bag.wear.as_ref(), Some(&wear));
    assert_eq!(bag.fitness, eval.fitness);
    let n = bag.messages.len();
    assert_eq!(check(&bag).unwrap(), Outcome::Identical { compared: n });
    assert!(matches!(drive(&bag).unwrap(), Outcome::Identical { .. }));
    let mut altered = bag.clone();
    let mut counts = wear.per_synapse.clone();
    counts[0] += 1;
    altered.wear = Some(evolver::wear::Wear::from_counts(counts, 1_000));
    let e = check(&altered).unwrap_err();
    assert!(
        matches!(&e, ReplayError::Run(EvolverError::Mismatch { what }) if what.contains("wear record")),
        "{e:?}"
    );
}

/// A message missing on one side is named as missing.
#[test]
fn a_missing_message_is_reported() {
    let clock = |ns| {
        (
            "clock".to_string(),
            ns,
            AnyMessage::from(snn_msgs::Clock {
                clock: snn_msgs::Time::from_nanos(ns),
            }),
        )
    };
    let (l, d) = first_difference(&[clock(0), clock(64)], &[clock(0)]).unwrap();
    assert_eq!(
        (
            l,
            d.topic.as_str(),
            d.recorded.as_str(),
            d.replayed.as_str()
        ),
        (64, "clock", "present", "missing")
    );
    let (_, d) = first_difference(&[clock(0)], &[clock(64)]).unwrap();
    assert_eq!((d.log_time, d.recorded.as_str()), (0, "present"));
}
