//! Unit tests of `readings.rs`.

use super::*;
use crate::tests::run;

#[test]
fn the_screen_csv_reads_back_one_line_per_reading() {
    let csv = "reading,task,synapse,screened,repeats,gen0_best_mean,gen0_best_se,gen0_mean_mean,gen0_mean_se,share_holding,paper_gen0_best,distance\n\
        \"spec\",phototaxis,unipolar,true,3,8786.6,1,1,1,1,10000,0.527\n\
        \"spec\",tmaze,constant,true,3,6044,1,1,1,1,8000,0.527\n\
        \"lowlow=keep\",phototaxis,unipolar,true,3,5931,1,1,1,1,10000,0.19\n";
    let lines = parse_screen_csv(csv).unwrap();
    assert_eq!(lines.len(), 2);
    assert_eq!(lines[0].reading, "spec");
    assert_eq!(lines[0].best[0], 8786.6);
    assert_eq!(lines[0].best[5], 6044.0);
    assert_eq!((lines[1].distance, lines[1].repeats), (0.19, 3));
    assert!(parse_screen_csv("reading,task\n").is_err());
}

/// A made-up study where unipolar solves in 10 generations and the others in 40 (both
/// tasks): the headline holds; the table and the conclusion say so, and a study with
/// fewer runs than planned is marked preliminary.
#[test]
fn a_study_where_unipolar_solves_first_has_the_headline_hold() {
    let mut runs = Vec::new();
    for task in [Task::Phototaxis, Task::TMaze] {
        for synapse in [
            SynapseType::Unipolar,
            SynapseType::Bipolar,
            SynapseType::Constant,
        ] {
            for repeat in 0..5u32 {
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
    };
    let (held, of) = headline_holds(&claim_verdicts(&runs, &synapses));
    assert_eq!((held, of), (4, 4));
    let md = markdown(&[study], None);
    assert!(md.contains("the headline **holds**"), "{md}");
    assert!(md.contains("preliminary: 30 of 180 runs"), "{md}");
    assert!(
        md.contains("| **T1 P Gens. to solve: U > B** | **holds** (t = "),
        "{md}"
    );
    assert!(md.contains("30 of 180 (not finished)"), "{md}");
}
