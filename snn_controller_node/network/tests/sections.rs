//! Hand-worked checks of MODEL.md §2–§4, one small network each. Neuron baseline with
//! no input: m = 0.3, 0.585, 0.85575 → spikes at steps 2, 5, 8, … (a = 0.3, b = 0.05).

use snn_network::action::Action;
use snn_network::genome::{Genome, NodeRef, NodeRef::*, SiteRule};
use snn_network::network::Network;

/// A genome of `synapse` type; `hidden` is a string of 'e'/'i'; connections as
/// (from, to, weight).
fn genome(synapse: &str, hidden: &str, connections: &[(&str, &str, f64)]) -> Genome {
    let hidden: Vec<String> = hidden
        .chars()
        .map(|c| format!(r#"{{"excitatory":{}}}"#, c == 'e'))
        .collect();
    let conns: Vec<String> = connections
        .iter()
        .map(|(f, t, w)| format!(r#"{{"from":"{f}","to":"{t}","weight":{w}}}"#))
        .collect();
    Genome::from_json(
        &format!(
            r#"{{"version":1,"synapse":"{synapse}","hidden":[{}],"connections":[{}],
            "rates":{{"mu":0,"tau":0,"omega":0,"psi":0}}}}"#,
            hidden.join(","),
            conns.join(",")
        ),
        SiteRule::NoIo,
    )
    .unwrap()
}

fn inputs(s0: f64) -> [f64; 6] {
    [s0, 0.0, 0.0, 0.0, 0.0, 0.0]
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-12
}

/// §3.2–§3.3: m ← m + ((I + a) − b·m), clamp at 0, spike above 0.6 and reset to c = 0.
/// i0 (s0 = 1) spikes at every step; h0 (inhibitory) spikes at step 1 on i0's spike;
/// h1 gets −1 at step 2: 0.585 + ((−1 + 0.3) − 0.02925) < 0 → clamped to 0, no spike.
#[test]
fn section3_2_3_membrane_update_clamp_threshold_reset() {
    let g = genome("constant", "ie", &[("i0", "h0", 1.0), ("h0", "h1", 1.0)]);
    let mut net = Network::new(&g);
    net.processing_step(&inputs(1.0));
    assert_eq!(net.membrane(Input(0)), Some(0.0)); // 1.3 > 0.6: spiked, reset
    assert_eq!(net.ls(Input(0)), Some(2));
    assert!(close(net.membrane(Hidden(0)).unwrap(), 0.3));
    net.processing_step(&inputs(1.0));
    assert_eq!(net.membrane(Hidden(0)), Some(0.0)); // 0.3 + (1.3 − 0.015) = 1.585: spiked
    assert_eq!(net.ls(Hidden(0)), Some(2));
    assert!(close(net.membrane(Hidden(1)).unwrap(), 0.585));
    net.processing_step(&inputs(1.0));
    assert_eq!(net.membrane(Hidden(1)), Some(0.0));
    assert_eq!(net.ls(Hidden(1)), Some(0), "clamped, not spiked");
    // Output o0 untouched: baseline 0.3, 0.585, spike at step 2.
    assert_eq!(net.ls(Output(0)), Some(2));
}

/// §3.4: hidden→hidden delay |pos_i − pos_j|. h0 (inhibitory, driven by i0) spikes at
/// steps 1, 2, 3, …; its spikes reach h1 (d = 1) from step 2 and h3 (d = 3) from step 4.
#[test]
fn section3_4_hidden_to_hidden_delays() {
    let g = genome(
        "constant",
        "ieee",
        &[("i0", "h0", 1.0), ("h0", "h1", 1.0), ("h0", "h3", 1.0)],
    );
    let mut net = Network::new(&g);
    let mut h1 = Vec::new();
    let mut h3 = Vec::new();
    for _ in 0..6 {
        net.processing_step(&inputs(1.0));
        h1.push((net.membrane(Hidden(1)).unwrap(), net.ls(Hidden(1)).unwrap()));
        h3.push((net.membrane(Hidden(3)).unwrap(), net.ls(Hidden(3)).unwrap()));
    }
    // h1: clamped from step 2 on, never spikes.
    assert!(close(h1[1].0, 0.585));
    assert_eq!(&h1[2..], &[(0.0, 0), (0.0, 0), (0.0, 0), (0.0, 0)]);
    // h3: baseline spike at step 2, 0.3 at step 3 (nothing arrived yet), clamped at 4, 5.
    assert_eq!(h3[2], (0.0, 2));
    assert!(close(h3[3].0, 0.3));
    assert_eq!(&h3[4..], &[(0.0, 0), (0.0, 0)]);
}

/// §3.4: spikes in flight carry over robot steps. h0 (inhibitory, d = 8 to h8) spikes
/// at steps 1..=21 while i0 is driven in the first robot step; h8 is clamped to 0 at
/// steps 21..=29 by spikes sent before the boundary, and is back to 0.3 at step 30.
#[test]
fn section3_4_spikes_in_flight_carry_over_robot_steps() {
    let g = genome(
        "constant",
        "ieeeeeeee",
        &[("i0", "h0", 1.0), ("h0", "h8", 1.0)],
    );
    let mut net = Network::new(&g);
    net.robot_step(&inputs(1.0));
    assert_eq!(net.steps(), 21);
    for step in 21..=29 {
        net.processing_step(&inputs(0.0));
        assert_eq!(net.membrane(Hidden(8)), Some(0.0), "step {step}");
        assert_eq!(net.ls(Hidden(8)), Some(0), "step {step}");
    }
    net.processing_step(&inputs(0.0));
    assert!(close(net.membrane(Hidden(8)).unwrap(), 0.3));
}

/// §3.5: coincidence ⇔ LS_i + LS_j > 4. i0 (s0 = 0) spikes at 2, 5, 8; h0 at its
/// baseline step 2 (same step: +1), at 3 on i0's spike (next step: +1), 6, 9. At step
/// 5 i0 spikes two steps after h0 (3 + 1 = 4: no coincidence). S_c after steps 0..9:
#[test]
fn section3_5_coincidence_same_and_next_step_not_two_apart() {
    let g = genome("unipolar", "e", &[("i0", "h0", 0.5)]);
    let mut net = Network::new(&g);
    let mut counts = Vec::new();
    for _ in 0..10 {
        net.processing_step(&inputs(0.0));
        counts.push(net.coincidence_count(Input(0), Hidden(0)).unwrap());
    }
    assert_eq!(counts, [0, 0, 1, 2, 1, 0, 1, 0, 0, 1]);
}

/// §3.5 unipolar: with s0 = 1 both spike at every step from step 1, so S_c = 1, 2, 3 and
/// at step 4 it reaches S_n = 4: w 0.9 → 0.1, S_c ← 0. The spike sent at step 4 is
/// read at 0.1 on arrival (h0: 0.4, no spike), yet i0 at 5 and h0 at 4 coincide;
/// S_c climbs 1, 2, 3 and at step 8 toggles back to 0.9.
#[test]
fn section3_5_unipolar_toggle_after_s_n_coincidences() {
    let g = genome("unipolar", "e", &[("i0", "h0", 0.5)]);
    let mut net = Network::new(&g);
    let mut trace = Vec::new();
    for _ in 0..9 {
        let (_, changes) = net.processing_step(&inputs(1.0));
        trace.push((
            net.coincidence_count(Input(0), Hidden(0)).unwrap(),
            net.weight(Input(0), Hidden(0)).unwrap(),
            changes,
        ));
    }
    assert_eq!(
        trace,
        [
            (0, 0.9, 0),
            (1, 0.9, 0),
            (2, 0.9, 0),
            (3, 0.9, 0),
            (0, 0.1, 1),
            (1, 0.1, 0),
            (2, 0.1, 0),
            (3, 0.1, 0),
            (0, 0.9, 1)
        ]
    );
}

/// §3.5 bipolar: i0 (s0 = 0) and h0 spike together at step 2 (equal LS: no change);
/// h0 spikes at 3 after i0 at 2 (LS_j > LS_i: +Δw), again at 6 and 9.
#[test]
fn section3_5_bipolar_potentiation_and_equal_ls() {
    let g = genome("bipolar", "e", &[("i0", "h0", 0.5)]);
    let mut net = Network::new(&g);
    let mut w = Vec::new();
    for _ in 0..7 {
        net.processing_step(&inputs(0.0));
        w.push(net.weight(Input(0), Hidden(0)).unwrap());
    }
    assert_eq!(&w[..3], &[0.5, 0.5, 0.5]);
    assert_eq!(w[3], 0.5 + 0.001);
    assert_eq!(&w[4..6], &[w[3], w[3]]);
    assert_eq!(w[6], 0.5 + 0.001 + 0.001);
}

/// §3.5 bipolar: h0 (inhibitory, baseline spikes 2, 5) → h1, with h1 driven by i0
/// (s0 = 0.2: i0 spikes at 1, 3, 5; h1 at 2 and 4). Step 2: both spike (equal, no
/// change); step 5: h0 spikes after h1's spike at 4 (LS_i > LS_j): −Δw.
#[test]
fn section3_5_bipolar_depression() {
    let g = genome("bipolar", "ie", &[("i0", "h1", 0.5), ("h0", "h1", 0.5)]);
    let mut net = Network::new(&g);
    let mut w = Vec::new();
    for _ in 0..6 {
        net.processing_step(&inputs(0.2));
        w.push(net.weight(Hidden(0), Hidden(1)).unwrap());
    }
    assert_eq!(&w[..5], &[0.5; 5]);
    assert_eq!(w[5], 0.5 - 0.001);
}

/// §3.5 bipolar clamp: potentiation every third step drives w to exactly 1.0, where
/// further +Δw changes nothing and is not counted.
#[test]
fn section3_5_bipolar_clamp_at_one() {
    let g = genome("bipolar", "e", &[("i0", "h0", 0.5)]);
    let mut net = Network::new(&g);
    for _ in 0..3 * 520 {
        net.processing_step(&inputs(0.0));
    }
    assert_eq!(net.weight(Input(0), Hidden(0)), Some(1.0));
    let changes: u32 = (0..30).map(|_| net.processing_step(&inputs(0.0)).1).sum();
    assert_eq!(changes, 0);
    assert_eq!(net.weight(Input(0), Hidden(0)), Some(1.0));
}

/// §2: trial-start weights (unipolar 0.9, bipolar 0.5, constant the genome's) and
/// constant weights never change.
#[test]
fn section2_trial_start_weights_and_constant_never_changes() {
    let conns = [("i0", "h0", 0.25), ("h0", "h1", 0.75), ("h1", "o0", 0.125)];
    for (synapse, expected) in [
        ("unipolar", [0.9; 3]),
        ("bipolar", [0.5; 3]),
        ("constant", [0.25, 0.75, 0.125]),
    ] {
        let mut net = Network::new(&genome(synapse, "ee", &conns));
        let w = |net: &Network| {
            [
                net.weight(Input(0), Hidden(0)),
                net.weight(Hidden(0), Hidden(1)),
                net.weight(Hidden(1), Output(0)),
            ]
        };
        assert_eq!(w(&net), expected.map(Some), "{synapse}");
        for k in 0..50 {
            let report = net.robot_step(&inputs(k as f64 / 50.0));
            if synapse == "constant" {
                assert_eq!(report.weight_changes, 0);
                assert_eq!(report.mean_weight, (0.125 + 0.25 + 0.75) / 3.0);
                assert_eq!(report.lrs_synapses, 1);
            }
        }
        net.reset();
        assert_eq!(w(&net), expected.map(Some), "{synapse} after reset");
    }
}

/// §4: outputs with no input spike 7 times in 21 steps (low, low → forward); o0 driven
/// through h0 spikes at steps 2..=20, 19 times (high, low → left); mirrored → right.
#[test]
fn section4_output_cases_from_spike_counts() {
    let idle = Network::new(&genome("constant", "e", &[])).robot_step(&inputs(1.0));
    assert_eq!((idle.output_spikes, idle.action), ([7, 7], Action::Forward));
    assert_eq!(idle.mean_weight, 0.0);
    let left = Network::new(&genome(
        "constant",
        "e",
        &[("i0", "h0", 1.0), ("h0", "o0", 1.0)],
    ))
    .robot_step(&inputs(1.0));
    assert_eq!((left.output_spikes, left.action), ([19, 7], Action::Left));
    let right = Network::new(&genome(
        "constant",
        "e",
        &[("i0", "h0", 1.0), ("h0", "o1", 1.0)],
    ))
    .robot_step(&inputs(1.0));
    assert_eq!(
        (right.output_spikes, right.action),
        ([7, 19], Action::Right)
    );
    let both = Network::new(&genome(
        "constant",
        "e",
        &[("i0", "h0", 1.0), ("h0", "o0", 1.0), ("h0", "o1", 1.0)],
    ))
    .robot_step(&inputs(1.0));
    assert_eq!(
        (both.output_spikes, both.action),
        ([19, 19], Action::Forward)
    );
}

/// §3: a robot step is 21 processing steps with the same inputs.
#[test]
fn section4_robot_step_is_21_processing_steps() {
    let g = genome(
        "unipolar",
        "eie",
        &[
            ("i0", "h0", 1.0),
            ("h0", "h2", 1.0),
            ("h2", "h1", 1.0),
            ("h1", "o1", 1.0),
            ("i3", "h2", 1.0),
        ],
    );
    let (mut a, mut b) = (Network::new(&g), Network::new(&g));
    let row = [0.9, 0.0, 0.0, 0.4, 0.0, 0.0];
    let report = a.robot_step(&row);
    let spikes: u32 = (0..21)
        .map(|_| u32::from(b.processing_step(&row).0[1]))
        .sum();
    assert_eq!(report.output_spikes[1], spikes);
    let refs: Vec<NodeRef> = vec![
        Input(0),
        Hidden(0),
        Hidden(1),
        Hidden(2),
        Output(0),
        Output(1),
    ];
    for r in refs {
        assert_eq!(a.membrane(r), b.membrane(r));
    }
}

/// The `input` readings of §3.1 (`mean-in`, `mean-arrived`): h0 has four incoming constant
/// synapses of weight 0.01; i0 and i1 (s = 1) spike at every step from step 0, i2 and i3
/// (s = 0) first at step 2, so at step 1 two of the four arrive: I = 0.02 (MODEL.md's sum),
/// 0.02 / 4 (`mean-in`) or 0.02 / 2 (`mean-arrived`). From m = 0.3 after step 0, step 1
/// gives 0.3 + ((0.02 + 0.3) − 0.015) = 0.605 > 0.6 (a spike, m = 0), 0.59 and 0.595.
#[test]
fn section3_1_input_readings_divide_the_ordered_sum_once() {
    use snn_network::network::{A, B};
    use snn_network::reading::{InputRule, NetworkReading};
    let conns: Vec<(&str, &str, f64)> = ["i0", "i1", "i2", "i3"]
        .iter()
        .map(|i| (*i, "h0", 0.01))
        .chain([("h0", "o0", 0.5)])
        .collect();
    let g = genome("constant", "e", &conns);
    let s = [1.0, 1.0, 0.0, 0.0, 0.0, 0.0];
    let sum = 0.0 + 0.01 + 0.01;
    let after = |i: f64| 0.3 + ((i + A) - B * 0.3);
    for (input, want) in [
        (InputRule::Sum, 0.0),
        (InputRule::MeanIn, after(sum / 4.0)),
        (InputRule::MeanArrived, after(sum / 2.0)),
    ] {
        let reading = NetworkReading {
            input,
            ..NetworkReading::spec()
        };
        let mut net = Network::with_reading(&g, reading);
        net.processing_step(&s);
        assert_eq!(net.membrane(Hidden(0)), Some(0.3), "{input}");
        net.processing_step(&s);
        let m = net.membrane(Hidden(0)).unwrap();
        assert_eq!(m.to_bits(), want.to_bits(), "{input}: {m} against {want}");
    }
    assert!(after(sum) > 0.6 && after(sum / 2.0) < 0.6);
}

/// The `coincidence` reading of §3.5: i0 (s = 1) spikes at every step, and h0, driven by it
/// (0.9 in the LRS), at every step from step 1. Under MODEL.md's LS_i + LS_j > 4, 3 + 3 at
/// steps 1–4 is a coincidence each time: S_c reaches S_n = 4 and i0 → h0 switches to the HRS
/// at step 4. Under `consecutive` (LS_i + LS_j = 5 only) spikes at the same step are none:
/// S_c stays 0 and the synapse stays in the LRS.
#[test]
fn section3_5_consecutive_coincidences_leave_out_same_step_spikes() {
    use snn_network::reading::{CoincidenceRule, NetworkReading};
    let g = genome("unipolar", "e", &[("i0", "h0", 0.5), ("h0", "o0", 0.5)]);
    for (coincidence, counts, weight) in [
        (CoincidenceRule::Any, [0, 1, 2, 3, 0], 0.1),
        (CoincidenceRule::Consecutive, [0, 0, 0, 0, 0], 0.9),
    ] {
        let reading = NetworkReading {
            coincidence,
            ..NetworkReading::spec()
        };
        let mut net = Network::with_reading(&g, reading);
        let mut seen = Vec::new();
        for _ in 0..5 {
            net.processing_step(&inputs(1.0));
            seen.push(net.coincidence_count(Input(0), Hidden(0)).unwrap());
        }
        assert_eq!(seen, counts, "{coincidence}: S_c after steps 0–4");
        assert_eq!(
            net.weight(Input(0), Hidden(0)),
            Some(weight),
            "{coincidence}"
        );
    }
}

/// §1 under `sites=io`, §3.4: an input→output spike takes one step, as input→hidden and
/// hidden→output ones do. i0 (s0 = 1) spikes at step 0; o0, whose only synapse is i0→o0
/// (constant, w = 1), has its baseline 0.3 after step 0 and takes I = 1 at step 1:
/// 0.3 + ((1 + 0.3) − 0.015) = 1.585 > 0.6, a spike, a step before the baseline's (o1's)
/// at step 2. Under MODEL.md's `sites=no-io` the same genome is refused, and a network of
/// it built under `spec` has no synapse.
#[test]
fn section1_sites_io_input_to_output_delay_is_one_step() {
    use snn_network::reading::NetworkReading;
    let text = r#"{"version":1,"synapse":"constant","hidden":[{"excitatory":true}],
        "connections":[{"from":"i0","to":"o0","weight":1}],
        "rates":{"mu":0,"tau":0,"omega":0,"psi":0}}"#;
    let e = Genome::from_json(text, SiteRule::NoIo)
        .unwrap_err()
        .to_string();
    assert!(e.contains("sites=io"), "{e}");
    let g = Genome::from_json(text, SiteRule::Io).unwrap();
    let io: NetworkReading = "sites=io".parse().unwrap();
    let mut net = Network::with_reading(&g, io);
    assert_eq!(net.synapse_count(), 1);
    let (spikes, _) = net.processing_step(&inputs(1.0));
    assert_eq!(spikes, [false, false]);
    assert_eq!(net.ls(Input(0)), Some(2));
    assert!(
        close(net.membrane(Output(0)).unwrap(), 0.3),
        "not arrived at step 0"
    );
    let (spikes, _) = net.processing_step(&inputs(1.0));
    assert_eq!(spikes, [true, false], "arrived at step 1: 1.585 > 0.6");
    assert_eq!(net.membrane(Output(0)), Some(0.0));
    assert!(close(net.membrane(Output(1)).unwrap(), 0.585));
    let (spikes, _) = net.processing_step(&inputs(1.0));
    assert!(spikes[1], "o1's baseline spike at step 2");
    assert_eq!(
        Network::with_reading(&g, NetworkReading::spec()).synapse_count(),
        0
    );
}
