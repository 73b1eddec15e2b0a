//! What `evolver_node bag reindex` adds to a recovered trial bag: the `trial` and `runs`
//! metadata records a killed recording never wrote, rebuilt from the `trial_header` record
//! (written when the recording started, [`crate::bag_recorder::EvaluationBag::start`]) and from
//! the messages recovered. The MCAP side (what is kept, where the files go) is
//! [`snn_bag::recover`]; this module knows only what a trial bag means.
//!
//! The records say what the bag holds, never more: `complete = false`, `stopped_by =
//! "killed (recovered by bag reindex)"`, `runs = recorded_runs` = the runs with at least one
//! message, `fitness = NaN` (the evaluation's fitness needs runs the bag may lack). Per run:
//! `start_ns` (log time of its first message), `seed` is not known and left out. A run whose
//! final `trial_status` (`done`) was recovered gets `fitness`, `steps`, `reached_r1` and
//! `reached_goal` from that status; another gets `steps` = the controller answers recovered
//! and `complete = false`. `replay --check` then compares the bag with the re-run up to its
//! last message.

use std::collections::BTreeMap;

use snn_bag::recover::{Metadata, Salvage};
use snn_msgs::AnyMessage;

use evolver::trial_record::{
    RunRecord, RunsRecord, TrialHeader, TrialRecord, RUNS, TRIAL, TRIAL_HEADER,
};

/// What `stopped_by` says of a recovered bag.
pub const STOPPED_BY: &str = "killed (recovered by bag reindex)";

/// What recovery found about the trial records.
#[derive(Debug, Clone, PartialEq)]
pub enum TrialRecords {
    /// The bag has its `trial` record (the recording was finished, or stopped cleanly):
    /// nothing to add.
    Present,
    /// No `trial_header` either (or one that does not read as a [`TrialHeader`]): not a bag
    /// of this project's trial recorder (or one from before `trial_header` existed).
    /// Recovered as a plain rosbag2 bag.
    Unknown,
    /// The records to add.
    Rebuilt(Vec<Metadata>),
}

#[derive(Debug, Default)]
struct RunSeen {
    start_ns: u64,
    answers: u64,
    done: Option<snn_msgs::TrialStatus>,
}

/// The `trial` and `runs` records for the trial bag `salvage` holds (see the module docs).
/// Messages that do not decode are skipped: the MCAP side kept them, and replay names them.
pub fn trial_records(salvage: &Salvage) -> TrialRecords {
    if salvage.metadata(TRIAL).is_some() {
        return TrialRecords::Present;
    }
    let Some(Ok(header)) = salvage
        .metadata(TRIAL_HEADER)
        .map(|m| TrialHeader::from_record(TRIAL_HEADER, m))
    else {
        return TrialRecords::Unknown;
    };
    let mut runs: BTreeMap<u32, RunSeen> = BTreeMap::new();
    let mut current: Option<u32> = None;
    for msg in salvage.bag_messages() {
        let Ok(Some(any)) = msg.decode_any() else {
            continue;
        };
        // A run's observations carry its index (trial_id); its answers follow them.
        let (trial_id, done) = match any {
            AnyMessage::TrialStatus(status) => (status.trial_id, status.done.then_some(status)),
            AnyMessage::SensorFrame(frame) => (frame.trial_id, None),
            AnyMessage::WheelCommand(_) => {
                if let Some(run) = current.and_then(|r| runs.get_mut(&r)) {
                    run.answers += 1;
                }
                continue;
            }
            _ => continue,
        };
        let run = runs.entry(trial_id).or_insert_with(|| RunSeen {
            start_ns: msg.log_time,
            ..RunSeen::default()
        });
        run.start_ns = run.start_ns.min(msg.log_time);
        current = Some(trial_id);
        if done.is_some() {
            run.done = done;
        }
    }
    // Runs are recorded in order from 0: keep the unbroken prefix (a gap would be damage
    // inside the file, which salvage does not pass).
    let count = runs
        .keys()
        .enumerate()
        .take_while(|(i, r)| *i as u32 == **r)
        .count();
    let trial = TrialRecord {
        header,
        fitness: f64::NAN,
        solved: false,
        runs: count,
        recorded_runs: count,
        complete: false,
        stopped_by: Some(STOPPED_BY.to_string()),
    };
    let mut per_run = RunsRecord::default();
    for (r, seen) in runs.iter().take(count) {
        let record = match &seen.done {
            Some(s) => RunRecord {
                fitness: Some(s.fitness),
                steps: s.step,
                reached_r1: Some(s.reached_r1),
                reached_goal: Some(s.reached_goal),
                start_ns: Some(seen.start_ns),
                complete: true,
                ..RunRecord::default()
            },
            None => RunRecord {
                steps: seen.answers,
                start_ns: Some(seen.start_ns),
                complete: false,
                ..RunRecord::default()
            },
        };
        per_run.runs.insert(*r, record);
    }
    TrialRecords::Rebuilt(vec![
        Metadata {
            name: TRIAL.to_string(),
            metadata: trial.to_record(),
        },
        Metadata {
            name: RUNS.to_string(),
            metadata: per_run.to_record(),
        },
    ])
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;
    use crate::bag_recorder::{BagRecorder, EvaluationInfo};
    use evolver::observer::Observer;
    use snn_arena::Task;
    use snn_bag::recover::{locate, salvage};
    use snn_network::genome::Genome;

    /// The shipped 6-run genome, recorded whole; its MCAP file cut at 70 %: the rebuilt
    /// `runs` record gives every finished run the start, fitness, steps, R1 and goal the
    /// recorder wrote, and the run cut short its answers so far.
    #[test]
    fn rebuilt_runs_match_what_the_recorder_wrote_for_finished_runs() {
        let text = include_str!("../../bags/tmaze_unipolar_genome.json");
        let genome = Genome::from_json(text, snn_network::genome::SiteRule::NoIo).unwrap();
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("whole");
        let info = EvaluationInfo {
            task: Task::TMaze,
            genome: genome.clone(),
            experiment_seed: 1,
            individual: 324,
            source: "test".into(),
            reading: evolver::reading::Reading::spec(),
            wear: None,
        };
        let mut rec = BagRecorder::create(&dir, info).unwrap();
        evolver::runner::evaluate_in_process(
            &genome,
            &evolver::evaluation::Plan::new(Task::TMaze, 1, 324),
            &mut rec as &mut dyn Observer,
        )
        .unwrap();
        let done = rec.finish().unwrap();
        let original = snn_bag::BagReader::open(&done.dir)
            .unwrap()
            .metadata()
            .unwrap();
        let bytes = std::fs::read(&done.mcap_path).unwrap();
        let cut: &Path = &tmp.path().join("cut_0.mcap");
        std::fs::write(cut, &bytes[..bytes.len() * 7 / 10]).unwrap();
        let found = salvage(&locate(cut).unwrap().mcap_path).unwrap();
        let TrialRecords::Rebuilt(records) = trial_records(&found) else {
            panic!("the cut file lost its trial record, so it is rebuilt");
        };
        let (trial, runs) = (&records[0].metadata, &records[1].metadata);
        assert_eq!(trial["complete"], "false");
        let n: u32 = trial["recorded_runs"].parse().unwrap();
        assert!((2..6).contains(&n), "70 % of 6 runs: {n}");
        for r in 0..n {
            let key = |k: &str| format!("{r}.{k}");
            assert_eq!(
                runs[&key("start_ns")],
                original["runs"][&key("start_ns")],
                "run {r}"
            );
            if runs.contains_key(&key("complete")) {
                assert_eq!(r, n - 1, "only the last run is cut short");
                continue;
            }
            for k in ["fitness", "steps", "reached_r1", "reached_goal"] {
                assert_eq!(runs[&key(k)], original["runs"][&key(k)], "run {r} {k}");
            }
        }
    }
}
