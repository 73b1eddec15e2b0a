//! Conformance with the spec vectors (MODEL.md §1–§4): for each case in
//! `network/tests/vectors/` (a copy of the project's shared spec vectors), the binary's `simulate` output
//! must match `*.expected.csv`: mean_weight within 1e-9, every other column exactly.

use std::path::{Path, PathBuf};
use std::process::Command;

// The plain reference (the network crate's); this file uses its robot steps only.
#[allow(dead_code)]
#[path = "../network/tests/reference/mod.rs"]
mod reference;

use snn_network::genome::Genome;
use snn_network::genome::SiteRule;
use snn_network::reading::NetworkReading;
use snn_network::simulate::{format_reports, parse_inputs, simulate, OUTPUT_HEADER};

fn vectors() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("network/tests/vectors");
    let mut cases: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.to_string_lossy().ends_with(".genome.json"))
        .map(|p| PathBuf::from(p.to_string_lossy().trim_end_matches(".genome.json")))
        .collect();
    cases.sort();
    assert!(cases.len() >= 4, "vectors missing in {}", dir.display());
    cases
}

fn file(case: &Path, suffix: &str) -> String {
    let path = format!("{}{suffix}", case.display());
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// Compares two output tables: mean_weight (column 4) within 1e-9, the rest exactly.
fn assert_same_table(case: &Path, got: &str, expected: &str) {
    let (got, expected): (Vec<&str>, Vec<&str>) =
        (got.lines().collect(), expected.lines().collect());
    assert_eq!(got.len(), expected.len(), "{}: row count", case.display());
    assert_eq!(got[0], OUTPUT_HEADER);
    assert_eq!(expected[0], OUTPUT_HEADER);
    for (row, (g, e)) in got.iter().zip(&expected).enumerate().skip(1) {
        let (g, e): (Vec<&str>, Vec<&str>) = (g.split(',').collect(), e.split(',').collect());
        assert_eq!(g.len(), 6);
        for col in [0, 1, 2, 3, 5] {
            assert_eq!(
                g[col],
                e[col],
                "{} row {row} column {col}: {g:?} vs {e:?}",
                case.display()
            );
        }
        let (gw, ew): (f64, f64) = (g[4].parse().unwrap(), e[4].parse().unwrap());
        assert!(
            (gw - ew).abs() <= 1e-9,
            "{} row {row} mean_weight {gw} vs {ew}",
            case.display()
        );
    }
}

#[test]
fn vectors_match_as_library_calls() {
    for case in vectors() {
        let genome = Genome::from_json(&file(&case, ".genome.json"), SiteRule::NoIo).unwrap();
        let inputs = parse_inputs(&file(&case, ".inputs.csv")).unwrap();
        let reports = simulate(&genome, NetworkReading::spec(), &inputs).unwrap();
        assert_same_table(
            &case,
            &format_reports(&reports),
            &file(&case, ".expected.csv"),
        );
    }
}

#[test]
fn vectors_match_through_the_binary() {
    for case in vectors() {
        let out = Command::new(env!("CARGO_BIN_EXE_snn_controller_node"))
            .arg("simulate")
            .arg("--genome")
            .arg(format!("{}.genome.json", case.display()))
            .arg("--inputs")
            .arg(format!("{}.inputs.csv", case.display()))
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}: {}",
            case.display(),
            String::from_utf8_lossy(&out.stderr)
        );
        let stdout = String::from_utf8(out.stdout).unwrap();
        assert_same_table(&case, &stdout, &file(&case, ".expected.csv"));
    }
}

/// `simulate --reading R` follows the readings of §3.1 and §3.5 to the bit: the binary's
/// table for each vector's genome and inputs under `input=mean-in`, `input=mean-arrived`
/// and `coincidence=consecutive` (alone and combined) is the plain reference's under the
/// same reading, and each reading changes at least one vector's table.
#[test]
fn simulate_under_network_readings_is_the_reference() {
    for text in [
        "input=mean-in",
        "input=mean-arrived",
        "coincidence=consecutive",
        "input=mean-in,coincidence=consecutive",
    ] {
        let reading: NetworkReading = text.parse().unwrap();
        let mut changed = false;
        for case in vectors() {
            let genome = Genome::from_json(&file(&case, ".genome.json"), SiteRule::NoIo).unwrap();
            let inputs = parse_inputs(&file(&case, ".inputs.csv")).unwrap();
            let mut slow = reference::Reference::with_reading(&genome, reading);
            let want = format_reports(
                &inputs
                    .iter()
                    .map(|r| slow.robot_step(r))
                    .collect::<Vec<_>>(),
            );
            let out = Command::new(env!("CARGO_BIN_EXE_snn_controller_node"))
                .arg("simulate")
                .arg("--genome")
                .arg(format!("{}.genome.json", case.display()))
                .arg("--inputs")
                .arg(format!("{}.inputs.csv", case.display()))
                .args(["--reading", text])
                .output()
                .unwrap();
            assert!(
                out.status.success(),
                "{text}: {}",
                String::from_utf8_lossy(&out.stderr)
            );
            let got = String::from_utf8(out.stdout).unwrap();
            assert_eq!(got, want, "{text}, {}", case.display());
            let mut spec = reference::Reference::with_reading(&genome, NetworkReading::spec());
            changed |= got
                != format_reports(
                    &inputs
                        .iter()
                        .map(|r| spec.robot_step(r))
                        .collect::<Vec<_>>(),
                );
        }
        assert!(changed, "{text} changes no vector's table");
    }
}
