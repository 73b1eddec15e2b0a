//! Tests of the replication plan (MODEL.md §9 design, §10 seeds).

use super::*;
use crate::evaluator::{Evaluator, InProcess, Job};
use crate::mutation::random_genome;
use crate::reading::Reading;
use crate::seeds::experiment_rng;
use snn_network::genome::SiteRule;

/// §9: the paper's design is 30 repeats × 3 synapse types × 2 tasks = 180 runs, with
/// 1000 phototaxis and 500 T-maze generations and population 100.
#[test]
fn paper_plan_is_the_section_9_design() {
    let plan = ReplicationConfig::paper(7).plan();
    assert_eq!(plan.len(), 180);
    let photo = plan.iter().filter(|r| r.task == Task::Phototaxis).count();
    assert_eq!(photo, 90);
    assert!(plan.iter().all(|r| r.ga.population == 100));
    assert!(plan.iter().all(|r| r.ga.generations
        == if r.task == Task::Phototaxis {
            1000
        } else {
            500
        }));
    // 180 distinct names and 180 distinct seeds.
    let names: std::collections::BTreeSet<_> = plan.iter().map(RunSpec::name).collect();
    let seeds: std::collections::BTreeSet<_> = plan.iter().map(|r| r.ga.seed).collect();
    assert_eq!((names.len(), seeds.len()), (180, 180));
    // 100 + 2 · 1000 evaluations for a phototaxis run.
    assert_eq!(plan[0].evaluations(), 2100);
}

/// The order is repeat-major: the first six runs are repeat 0 of every cell.
#[test]
fn plan_is_repeat_major() {
    let plan = ReplicationConfig::paper(7).plan();
    let first: Vec<String> = plan[..6].iter().map(RunSpec::name).collect();
    assert_eq!(
        first,
        [
            "phototaxis-unipolar-00",
            "phototaxis-bipolar-00",
            "phototaxis-constant-00",
            "tmaze-unipolar-00",
            "tmaze-bipolar-00",
            "tmaze-constant-00"
        ]
    );
    assert!(plan[6..].iter().all(|r| r.repeat >= 1));
    assert_eq!(plan[179].name(), "tmaze-constant-29");
}

/// §10: the run seed is the four-stage SplitMix64 composition, worked from its definition;
/// it depends on the run's own coordinates only, not on which other runs are planned.
#[test]
fn run_seed_is_the_documented_mix() {
    let expected = splitmix64(splitmix64(splitmix64(splitmix64(3) ^ 1) ^ 2) ^ 4);
    assert_eq!(run_seed(3, Task::TMaze, SynapseType::Constant, 4), expected);
    assert_eq!(
        run_seed(0, Task::Phototaxis, SynapseType::Unipolar, 0),
        splitmix64(splitmix64(splitmix64(splitmix64(0))))
    );
    let only_tmaze = ReplicationConfig {
        tasks: vec!["tmaze".into()],
        ..ReplicationConfig::paper(3)
    };
    let run = only_tmaze
        .plan()
        .into_iter()
        .find(|r| r.synapse == SynapseType::Constant && r.repeat == 4)
        .unwrap();
    assert_eq!(run.ga.seed, expected);
}

#[test]
fn bad_configs_are_refused_with_the_field_named() {
    let field = |c: ReplicationConfig| match c.validate() {
        Err(EvolverError::Config { field, .. }) => field,
        Err(EvolverError::Parse { what, .. }) => what,
        other => panic!("{other:?}"),
    };
    let base = ReplicationConfig::quick(1);
    assert!(base.validate().is_ok());
    assert_eq!(
        field(ReplicationConfig {
            tasks: vec!["maze".into()],
            ..base.clone()
        }),
        "task"
    );
    assert_eq!(
        field(ReplicationConfig {
            tasks: vec![],
            ..base.clone()
        }),
        "tasks"
    );
    assert_eq!(
        field(ReplicationConfig {
            tasks: vec!["tmaze".into(), "tmaze".into()],
            ..base.clone()
        }),
        "tasks"
    );
    assert_eq!(
        field(ReplicationConfig {
            synapses: vec![],
            ..base.clone()
        }),
        "synapses"
    );
    assert_eq!(
        field(ReplicationConfig {
            repeats: 0,
            ..base.clone()
        }),
        "repeats"
    );
    assert_eq!(
        field(ReplicationConfig {
            population: 1,
            ..base.clone()
        }),
        "population"
    );
}

/// The manifest round-trips through JSON unchanged (resume compares it field by field).
#[test]
fn manifest_round_trips() {
    let c = ReplicationConfig::quick(5);
    let text = serde_json::to_string(&c).unwrap();
    assert!(
        text.contains("\"synapses\":[\"unipolar\",\"bipolar\",\"constant\"]"),
        "{text}"
    );
    assert_eq!(serde_json::from_str::<ReplicationConfig>(&text).unwrap(), c);
}

/// §10: the serial in-process evaluator (one GA per core) gives the same evaluations as the
/// rayon one.
#[test]
fn serial_evaluator_agrees_with_the_parallel_one() {
    let mut rng = experiment_rng(2);
    let genomes: Vec<_> = (0..3)
        .map(|_| random_genome(SynapseType::Bipolar, SiteRule::NoIo, &mut rng))
        .collect();
    let jobs: Vec<Job<'_>> = genomes
        .iter()
        .enumerate()
        .map(|(k, genome)| Job::new(genome, k as u64))
        .collect();
    let a = InProcess::new(Reading::spec())
        .evaluate_batch(&jobs, Task::Phototaxis, 9)
        .unwrap();
    let b = InProcess::new(Reading::spec())
        .serial()
        .evaluate_batch(&jobs, Task::Phototaxis, 9)
        .unwrap();
    assert_eq!(a, b);
    assert!(a.iter().map(|e| e.steps()).sum::<u64>() >= 3);
}
