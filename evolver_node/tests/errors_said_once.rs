//! Errors are said once (STYLE.md §5): no error's message repeats its source's, so a chain
//! printed with anyhow's `{:#}` (what `evolver_node` prints) or `error::Chain` names each
//! cause once. Real errors of each error type the evolver CLI reports, made by doing what
//! makes them: a cut bag, a missing file, bad CDR, a bad genome.

use std::error::Error;

use evolver::error::Chain;
use evolver::EvolverError;
use evolver_record::replay::{RecordedEvaluation, ReplayError};
use snn_network::genome::Genome;
use snn_network::genome::SiteRule;

/// Each link's message must not contain the next one's; returns the chain as printed.
fn said_once(e: &(dyn Error + 'static)) -> String {
    let mut cur: &(dyn Error + 'static) = e;
    while let Some(next) = cur.source() {
        let (outer, inner) = (cur.to_string(), next.to_string());
        assert!(
            !outer.contains(&inner),
            "`{outer}` repeats its source `{inner}`"
        );
        cur = next;
    }
    Chain(e).to_string()
}

#[test]
fn a_cut_bag_names_its_file_and_says_the_cause_once() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("cut");
    std::fs::create_dir(&dir).unwrap();
    let shipped = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../bags/tmaze_unipolar/tmaze_unipolar_0.mcap");
    let bytes = std::fs::read(shipped).unwrap();
    std::fs::write(dir.join("cut_0.mcap"), &bytes[..bytes.len() / 2]).unwrap();
    let e = RecordedEvaluation::load(&dir).unwrap_err();
    let text = said_once(&e);
    assert_eq!(text.matches("Bad magic number").count(), 1, "{text}");
    assert!(text.contains("cut_0.mcap"), "{text}");
    assert_eq!(text, format!("{:#}", anyhow::Error::new(e)));
}

#[test]
fn every_error_type_of_the_cli_says_each_cause_once() {
    let missing = RecordedEvaluation::load("/nonexistent/bag".as_ref()).unwrap_err();
    let text = said_once(&missing);
    assert!(
        text.contains("/nonexistent/bag") && text.contains("No such file"),
        "{text}"
    );

    let cdr = snn_msgs::cdr::from_cdr::<snn_msgs::TrialStatus>(&[0, 1, 0, 0, 7]).unwrap_err();
    assert!(said_once(&cdr).contains("TrialStatus"));

    let genome = Genome::from_json("{", SiteRule::NoIo).unwrap_err();
    let e = EvolverError::Genome {
        individual: 3,
        source: genome,
    };
    let text = said_once(&e);
    assert!(
        text.starts_with("invalid genome for individual 3: genome is not valid JSON"),
        "{text}"
    );
    let replay = ReplayError::Run(e);
    said_once(&replay);

    let io = std::io::Error::other(snn_bag::BagError::NoMcapFile { dir: "/x".into() });
    let e = EvolverError::Record {
        recorder: "bag",
        path: Some("/x".into()),
        source: io,
    };
    assert_eq!(
        said_once(&e),
        "recorder bag failed to write /x: no .mcap file in bag folder /x"
    );
}
