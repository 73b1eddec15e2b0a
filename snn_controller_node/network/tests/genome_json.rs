//! Genome JSON loading and validation (MODEL.md §1, §2, §8): every refusal names the
//! field and the value, valid genomes round-trip exactly.

use snn_network::genome::{
    Connection, Genome, GenomeError, HiddenNeuron, NodeRef, Rates, SiteRule, SynapseType,
    MAX_GENOME_JSON_BYTES, MAX_HIDDEN,
};

const VALID: &str = r#"{"version":1,"synapse":"unipolar",
 "hidden":[{"excitatory":true},{"excitatory":false},{"excitatory":true}],
 "connections":[{"from":"i0","to":"h0","weight":0.42},
                {"from":"h0","to":"h2","weight":0.1},
                {"from":"h2","to":"o1","weight":1},
                {"from":"i5","to":"h1","weight":0}],
 "rates":{"mu":0.1,"tau":0.2,"omega":0.3,"psi":0.4}}"#;

fn err(text: &str) -> GenomeError {
    Genome::from_json(text, SiteRule::NoIo).expect_err("must be refused")
}

/// Replaces exactly one occurrence, so each test changes the one thing it means to.
fn with(from: &str, to: &str) -> String {
    assert_eq!(VALID.matches(from).count(), 1, "{from}");
    VALID.replacen(from, to, 1)
}

#[test]
fn valid_genome_loads() {
    let g = Genome::from_json(VALID, SiteRule::NoIo).unwrap();
    assert_eq!(g.synapse, SynapseType::Unipolar);
    assert_eq!(
        g.hidden,
        vec![
            HiddenNeuron { excitatory: true },
            HiddenNeuron { excitatory: false },
            HiddenNeuron { excitatory: true }
        ]
    );
    assert_eq!(
        g.connections[1],
        Connection {
            from: NodeRef::Hidden(0),
            to: NodeRef::Hidden(2),
            weight: 0.1
        }
    );
    assert_eq!(
        g.rates,
        Rates {
            mu: 0.1,
            tau: 0.2,
            omega: 0.3,
            psi: 0.4
        }
    );
    assert_eq!(g.node_count(), 11);
    // §1: 6·3 + 3·2 + 2·3 = 30 sites, 4 occupied.
    assert!((g.connectivity_percent(SiteRule::NoIo) - 4.0 / 30.0 * 100.0).abs() < 1e-12);
}

#[test]
fn too_large_refused_before_parsing() {
    let text = " ".repeat(MAX_GENOME_JSON_BYTES + 1);
    assert_eq!(
        err(&text),
        GenomeError::TooLarge {
            bytes: MAX_GENOME_JSON_BYTES + 1,
            max: MAX_GENOME_JSON_BYTES
        }
    );
}

#[test]
fn malformed_json() {
    let e = err(&VALID[..VALID.len() - 3]);
    assert!(matches!(e, GenomeError::Json { .. }), "{e}");
    assert!(matches!(err(""), GenomeError::Json { line: 1, .. }));
    assert!(err("[1,2]").to_string().contains("expected a JSON object"));
}

#[test]
fn wrong_or_missing_version() {
    let e = err(&with(r#""version":1"#, r#""version":2"#));
    assert_eq!(
        e.to_string(),
        "version: found 2: expected 1 (the only genome format version)"
    );
    assert!(matches!(
        err(&with(r#""version":1"#, r#""version":"1""#)),
        GenomeError::Invalid { .. }
    ));
    let e = err(&with(r#""version":1,"#, ""));
    assert!(
        matches!(e, GenomeError::MissingField { ref field, .. } if field == "version"),
        "{e}"
    );
}

#[test]
fn unknown_synapse_type() {
    let e = err(&with(r#""unipolar""#, r#""memristor""#));
    assert_eq!(
        e.to_string(),
        r#"synapse: found "memristor": expected "unipolar", "bipolar" or "constant""#
    );
}

#[test]
fn unknown_fields_are_refused_everywhere() {
    let e = err(&with(r#""version":1,"#, r#""version":1,"extra":0,"#));
    assert_eq!(
        e,
        GenomeError::UnknownField {
            field: "extra".into(),
            expected: "version, synapse, hidden, connections, rates"
        }
    );
    let e = err(&with(
        r#"{"excitatory":false}"#,
        r#"{"excitatory":false,"bias":1}"#,
    ));
    assert!(
        e.to_string().starts_with("hidden[1].bias: unknown field"),
        "{e}"
    );
    let e = err(&with(r#""weight":0.1}"#, r#""weight":0.1,"delay":2}"#));
    assert!(
        e.to_string()
            .starts_with("connections[1].delay: unknown field"),
        "{e}"
    );
    let e = err(&with(r#""psi":0.4"#, r#""psi":0.4,"chi":0.1"#));
    assert!(e.to_string().starts_with("rates.chi: unknown field"), "{e}");
}

#[test]
fn missing_fields_are_named() {
    let e = err(&with(r#","weight":0.42"#, ""));
    assert!(
        matches!(e, GenomeError::MissingField { ref field, .. } if field == "connections[0].weight"),
        "{e}"
    );
    let e = err(&with(r#""omega":0.3,"#, ""));
    assert!(
        matches!(e, GenomeError::MissingField { ref field, .. } if field == "rates.omega"),
        "{e}"
    );
    let e = err(&with(r#"{"excitatory":false}"#, "{}"));
    assert!(
        matches!(e, GenomeError::MissingField { ref field, .. } if field == "hidden[1].excitatory"),
        "{e}"
    );
}

#[test]
fn wrong_types_are_named() {
    let e = err(&with(r#"{"excitatory":false}"#, r#"{"excitatory":0}"#));
    assert_eq!(
        e.to_string(),
        "hidden[1].excitatory: found 0: expected true or false"
    );
    let e = err(&with(r#""weight":0.42"#, r#""weight":"0.42""#));
    assert_eq!(
        e.to_string(),
        r#"connections[0].weight: found "0.42": expected a number in [0, 1]"#
    );
    assert!(err(&with(r#""rates":{"#, r#""rates":[],"x":{"#))
        .to_string()
        .starts_with("x: unknown field"));
}

#[test]
fn unparseable_reference() {
    for bad in [r#""h""#, r#""h-1""#, r#""x3""#, r#""h01""#, r#""i6""#, "3"] {
        let e = err(&with(r#""to":"h2""#, &format!(r#""to":{bad}"#)));
        assert!(
            e.to_string().starts_with("connections[1].to: found"),
            "{bad}: {e}"
        );
        assert!(e.to_string().contains(bad), "{bad}: {e}");
    }
}

#[test]
fn reference_out_of_range() {
    let e = err(&with(r#""to":"h2""#, r#""to":"h3""#));
    assert_eq!(
        e,
        GenomeError::NodeOutOfRange {
            field: "connections[1].to".into(),
            value: "h3".into(),
            hidden: 3
        }
    );
    assert_eq!(
        e.to_string(),
        "connections[1].to: `h3` does not exist: expected i0..i5, h0..h2 or o0..o1"
    );
}

#[test]
fn section1_illegal_sites_refused() {
    for (from, to, reason) in [
        ("h2", "h2", "itself"),
        ("i0", "o1", "no input→output"),
        ("o0", "h1", "output neurons send nothing"),
        ("h1", "i0", "into an input"),
        ("i1", "i0", "into an input"),
    ] {
        let e = err(&with(
            r#""from":"h0","to":"h2""#,
            &format!(r#""from":"{from}","to":"{to}""#),
        ));
        match &e {
            GenomeError::IllegalSite {
                field,
                from: f,
                to: t,
                ..
            } => {
                assert_eq!(
                    (field.as_str(), f.as_str(), t.as_str()),
                    ("connections[1]", from, to)
                );
            }
            other => panic!("{from}->{to}: {other}"),
        }
        assert!(e.to_string().contains(reason), "{e}");
    }
}

/// §1 under the reading `sites`: an input→output connection is refused under MODEL.md's
/// `no-io` (the error names the connection and the reading that allows it) and accepted
/// under `io`, where it round-trips in canonical order (after every other site) and a
/// second one at the same site is a duplicate.
#[test]
fn section1_input_to_output_only_under_sites_io() {
    let text = with(r#""from":"h0","to":"h2""#, r#""from":"i3","to":"o0""#);
    let e = err(&text);
    assert!(
        matches!(&e, GenomeError::IllegalSite { field, .. } if field == "connections[1]"),
        "{e}"
    );
    assert!(e.to_string().contains("sites=io adds them"), "{e}");
    let g = Genome::from_json(&text, SiteRule::Io).unwrap();
    assert!(g.validate(SiteRule::NoIo).is_err());
    g.validate(SiteRule::Io).unwrap();
    let back = Genome::from_json(&g.to_json(), SiteRule::Io).unwrap();
    let pairs: Vec<String> = back
        .connections
        .iter()
        .map(|c| format!("{}{}", c.from, c.to))
        .collect();
    assert_eq!(pairs, ["i0h0", "i5h1", "h2o1", "i3o0"]);
    assert!((back.connectivity_percent(SiteRule::Io) - 4.0 / 42.0 * 100.0).abs() < 1e-12);
    let twice = text.replace(r#""from":"i0","to":"h0""#, r#""from":"i3","to":"o0""#);
    assert!(matches!(
        Genome::from_json(&twice, SiteRule::Io),
        Err(GenomeError::DuplicateSite { .. })
    ));
}

#[test]
fn duplicate_site_refused() {
    let e = err(&with(
        r#""from":"i5","to":"h1""#,
        r#""from":"i0","to":"h0""#,
    ));
    assert_eq!(
        e,
        GenomeError::DuplicateSite {
            field: "connections[3]".into(),
            from: "i0".into(),
            to: "h0".into(),
            first: 0
        }
    );
}

#[test]
fn weights_and_rates_outside_unit_interval() {
    let e = err(&with(r#""weight":0.42"#, r#""weight":1.0000001"#));
    assert_eq!(
        e,
        GenomeError::OutOfRange {
            field: "connections[0].weight".into(),
            value: 1.0000001
        }
    );
    let e = err(&with(r#""weight":0.42"#, r#""weight":-0.5"#));
    assert!(
        e.to_string()
            .starts_with("connections[0].weight: -0.5 is out of range"),
        "{e}"
    );
    let e = err(&with(r#""tau":0.2"#, r#""tau":7"#));
    assert_eq!(
        e,
        GenomeError::OutOfRange {
            field: "rates.tau".into(),
            value: 7.0
        }
    );
    // JSON has no NaN or infinity; a literal too large for f64 is refused by the parser.
    assert!(matches!(
        err(&with(r#""weight":0.42"#, r#""weight":1e999"#)),
        GenomeError::Json { .. }
    ));
    assert!(matches!(
        err(&with(r#""weight":0.42"#, r#""weight":NaN"#)),
        GenomeError::Json { .. }
    ));
}

#[test]
fn non_finite_values_refused_by_validate() {
    let mut g = Genome::from_json(VALID, SiteRule::NoIo).unwrap();
    g.connections[2].weight = f64::NAN;
    assert!(
        matches!(g.validate(SiteRule::NoIo), Err(GenomeError::OutOfRange { ref field, .. }) if field == "connections[2].weight")
    );
    let mut g = Genome::from_json(VALID, SiteRule::NoIo).unwrap();
    g.rates.psi = f64::INFINITY;
    assert!(
        matches!(g.validate(SiteRule::NoIo), Err(GenomeError::OutOfRange { ref field, .. }) if field == "rates.psi")
    );
}

#[test]
fn hidden_count_limits() {
    let none = r#"{"version":1,"synapse":"bipolar","hidden":[],"connections":[],
                   "rates":{"mu":0,"tau":0,"omega":0,"psi":0}}"#;
    assert_eq!(
        err(none),
        GenomeError::HiddenCount {
            count: 0,
            max: MAX_HIDDEN
        }
    );
    let many = vec![r#"{"excitatory":true}"#; MAX_HIDDEN + 1].join(",");
    let text = none.replace(r#""hidden":[]"#, &format!(r#""hidden":[{many}]"#));
    assert_eq!(
        err(&text),
        GenomeError::HiddenCount {
            count: MAX_HIDDEN + 1,
            max: MAX_HIDDEN
        }
    );
    let exactly = vec![r#"{"excitatory":true}"#; MAX_HIDDEN].join(",");
    let text = none.replace(r#""hidden":[]"#, &format!(r#""hidden":[{exactly}]"#));
    assert_eq!(
        Genome::from_json(&text, SiteRule::NoIo)
            .unwrap()
            .hidden_count(),
        MAX_HIDDEN
    );
}

#[test]
fn to_json_round_trips_exactly_in_canonical_order() {
    let mut g = Genome::from_json(VALID, SiteRule::NoIo).unwrap();
    g.connections[0].weight = 0.1 + 0.2; // 0.30000000000000004
    g.rates.mu = 1.0 / 3.0;
    let text = g.to_json();
    let back = Genome::from_json(&text, SiteRule::NoIo).unwrap();
    assert_eq!(
        back.connections[0].weight.to_bits(),
        (0.1f64 + 0.2).to_bits()
    );
    assert_eq!(back.rates.mu.to_bits(), (1.0f64 / 3.0).to_bits());
    // canonical order: i0→h0, i5→h1, h0→h2, h2→o1
    let order: Vec<String> = back
        .connections
        .iter()
        .map(|c| format!("{}{}", c.from, c.to))
        .collect();
    assert_eq!(order, ["i0h0", "i5h1", "h0h2", "h2o1"]);
    let mut sorted = g.clone();
    sorted.sort_connections();
    assert_eq!(back, sorted);
    assert_eq!(back.to_json(), text);
    assert!(text.starts_with("{\n  \"version\": 1,"));
}

#[test]
fn serde_impls_validate_too() {
    let g: Genome = serde_json::from_str(VALID).unwrap();
    assert_eq!(serde_json::to_string_pretty(&g).unwrap(), g.to_json());
    let bad = with(r#""to":"h2""#, r#""to":"h9""#);
    let e = serde_json::from_str::<Genome>(&bad).unwrap_err();
    assert!(e.to_string().contains("connections[1].to"), "{e}");
}

#[test]
fn spec_vectors_load() {
    // The project's own conformance vectors of MODEL.md §1–§4 (docs/MODEL.md), in
    // tests/vectors/.
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/vectors");
    let mut loaded = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.to_string_lossy().ends_with(".genome.json") {
            let text = std::fs::read_to_string(&path).unwrap();
            let g = Genome::from_json(&text, SiteRule::NoIo)
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            let mut sorted = g.clone();
            sorted.sort_connections();
            assert_eq!(
                Genome::from_json(&g.to_json(), SiteRule::NoIo).unwrap(),
                sorted
            );
            loaded += 1;
        }
    }
    assert!(loaded >= 4);
}
