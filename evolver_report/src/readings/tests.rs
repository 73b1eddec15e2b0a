//! Unit tests of `readings.rs`.

use super::*;
use crate::tests::run;
use crate::RunData;
use evolver::reading::Reading;

/// A made-up study where unipolar solves in 10 generations and the others in 40 (both
/// tasks, 10 repeats: the fewest a gens-to-solve t-test is made on): the headline holds; the
/// table and the conclusion say so, and a study with fewer runs than planned is marked
/// preliminary.
#[test]
fn a_study_where_unipolar_solves_first_has_the_headline_hold() {
    let mut runs = Vec::new();
    for task in [Task::Phototaxis, Task::TMaze] {
        for synapse in [
            SynapseType::Unipolar,
            SynapseType::Bipolar,
            SynapseType::Constant,
        ] {
            for repeat in 0..10u32 {
                let solved = if synapse == SynapseType::Unipolar {
                    10
                } else {
                    40
                };
                runs.push(run(
                    task,
                    synapse,
                    repeat,
                    Some(solved + u64::from(repeat)),
                    5000.0,
                ));
            }
        }
    }
    let reading: Reading = "lowlow=keep".parse().unwrap();
    let synapses = [
        SynapseType::Unipolar,
        SynapseType::Bipolar,
        SynapseType::Constant,
    ];
    let study = Study {
        name: "made-up",
        reading: &reading,
        runs: &runs,
        planned: 180,
        synapses: &synapses,
        pilot: false,
    };
    let (held, of) = headline_holds(&claim_verdicts(&runs, &synapses));
    assert_eq!((held, of), (4, 4));
    let md = markdown(&[study], None, &[]);
    assert!(md.contains("the headline **holds**"), "{md}");
    assert!(md.contains("preliminary: 60 of 180 runs"), "{md}");
    assert!(
        md.contains("| **T1 P Gens. to solve: U > B** | **holds** (t = "),
        "{md}"
    );
    // Beside the t-test, the tests with every run (all solved: Fisher p = 1).
    assert!(md.contains("; every run: log-rank p = "), "{md}");
    assert!(md.contains(", Fisher p = 1.000 |"), "{md}");
    assert!(md.contains("60 of 180 (not finished)"), "{md}");
}

/// Fewer than 10 solved runs on a side: no t-test, in the claims table and the conclusion
/// ("cannot be tested (n = 2 and 6)"), with the log-rank and Fisher tests beside it.
#[test]
fn a_claim_on_too_few_solved_runs_is_not_t_tested() {
    let mut runs = Vec::new();
    for repeat in 0..30u32 {
        let unipolar = (repeat < 2).then_some(1);
        let bipolar = (repeat < 6).then_some(1);
        runs.push(run(
            Task::TMaze,
            SynapseType::Unipolar,
            repeat,
            unipolar,
            3000.0,
        ));
        runs.push(run(
            Task::TMaze,
            SynapseType::Bipolar,
            repeat,
            bipolar,
            3000.0,
        ));
    }
    let reading = Reading::spec();
    let synapses = [SynapseType::Unipolar, SynapseType::Bipolar];
    let study = Study {
        name: "few",
        reading: &reading,
        runs: &runs,
        planned: 60,
        synapses: &synapses,
        pilot: false,
    };
    let md = markdown(&[study], None, &[]);
    let row = md
        .lines()
        .find(|l| l.starts_with("| **T3 T Gens. to solve: U > B**"))
        .unwrap();
    assert!(
        row.contains(
            "| cannot be tested (n = 2 and 6); every run: log-rank p = 0.132 (B sooner), "
        ),
        "{row}"
    );
    assert!(row.contains("Fisher p = 0.254 |"), "{row}");
    assert!(
        md.contains("t-test cannot be tested (n = 2 and 6); every run: log-rank p = "),
        "{md}"
    );
}

/// Both tasks, 10 repeats of each type, each type solving at its own generation (plus the
/// repeat's index).
fn runs_solving_at(solved: impl Fn(SynapseType) -> u64) -> Vec<RunData> {
    let mut runs = Vec::new();
    for task in [Task::Phototaxis, Task::TMaze] {
        for synapse in ALL_TYPES {
            for repeat in 0..10u32 {
                let generation = solved(synapse) + u64::from(repeat);
                runs.push(run(task, synapse, repeat, Some(generation), 5000.0));
            }
        }
    }
    runs
}

const ALL_TYPES: [SynapseType; 3] = [
    SynapseType::Unipolar,
    SynapseType::Bipolar,
    SynapseType::Constant,
];

/// The conclusion's last bullet counts, over the complete studies only, where the headline
/// holds and which type the log-rank test finds sooner in each headline comparison.
#[test]
fn the_conclusion_counts_the_headline_over_the_complete_studies() {
    let unipolar_first = runs_solving_at(|s| if s == SynapseType::Unipolar { 10 } else { 40 });
    let bipolar_first = runs_solving_at(|s| match s {
        SynapseType::Bipolar => 10,
        SynapseType::Unipolar | SynapseType::Constant => 40,
    });
    let reading = Reading::spec();
    let study = |name, runs, planned| Study {
        name,
        reading: &reading,
        runs,
        planned,
        synapses: &ALL_TYPES,
        pilot: false,
    };
    // A third study, not finished, is left out of the count.
    let md = markdown(
        &[
            study("u", &unipolar_first, 60),
            study("b", &bipolar_first, 60),
            study("unfinished", &unipolar_first, 180),
        ],
        None,
        &[],
    );
    let line = md
        .lines()
        .find(|l| l.starts_with("- **Over the "))
        .unwrap_or_else(|| panic!("{md}"));
    assert!(
        line.starts_with("- **Over the 2 complete studies**: the headline holds in 1."),
        "{line}"
    );
    for expected in [
        "T1 P Gens. to solve: U > B: U sooner in 1, B sooner in 1, no difference in 0",
        "T3 T Gens. to solve: U > C: U sooner in 1, C sooner in 0, no difference in 1",
    ] {
        assert!(line.contains(expected), "{expected} in {line}");
    }
}
