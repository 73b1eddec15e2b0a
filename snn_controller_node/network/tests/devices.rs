//! The device models (`snn_network::reading::device`) on small made-up networks: each
//! option's effect where it can be seen by hand, and that with every model at zero the
//! device kernel is MODEL.md's bit for bit. That the device kernel equals the reference
//! under every option is `equivalence.rs`'s `device_kernel_equals_reference`.

use snn_network::genome::{sites, Connection, Genome, HiddenNeuron, Rates, SiteRule, SynapseType};
use snn_network::network::device::{Device, Stuck};
use snn_network::network::{Network, UNIPOLAR_HRS, UNIPOLAR_LRS};
use snn_network::reading::NetworkReading;

/// A made-up network: `hidden` excitatory hidden neurons and every MODEL.md site
/// occupied, so that it is busy: under the inputs below its synapses switch and step.
fn dense(synapse: SynapseType, hidden: usize) -> Genome {
    Genome {
        synapse,
        hidden: vec![HiddenNeuron { excitatory: true }; hidden],
        connections: sites(hidden, SiteRule::NoIo)
            .map(|(from, to)| Connection {
                from,
                to,
                weight: 0.5,
            })
            .collect(),
        rates: Rates {
            mu: 0.0,
            tau: 0.0,
            omega: 0.0,
            psi: 0.0,
        },
    }
}

/// Inputs that change from robot step to robot step (so that the network's spikes do).
fn row(r: usize) -> [f64; 6] {
    std::array::from_fn(|k| ((r * 7 + k * 3) % 5) as f64 / 4.0)
}

fn reading(text: &str) -> NetworkReading {
    text.parse().unwrap()
}

/// Every weight of every robot step of `steps`, as bits, with the changes counted.
fn run(mut net: Network, steps: usize) -> (Vec<Vec<u64>>, u32) {
    let mut changes = 0;
    let weights = (0..steps)
        .map(|r| {
            changes += net.robot_step(&row(r)).weight_changes;
            net.weights().map(|(_, _, w)| w.to_bits()).collect()
        })
        .collect();
    (weights, changes)
}

/// σ = 0 (and every other model at zero) is the option off: the device kernel, forced on
/// a reading without models, gives MODEL.md's kernels' weights, counts and reports.
#[test]
fn zero_spread_equals_the_option_off_bit_for_bit() {
    for synapse in [
        SynapseType::Unipolar,
        SynapseType::Bipolar,
        SynapseType::Constant,
    ] {
        let g = dense(synapse, 4);
        let zero = reading("d2d=0,c2c=0,stuck-lrs=0,stuck-hrs=0,sn=4,device-seed=11");
        assert!(zero.device.models_off());
        let (mut off, mut device) = (Network::new(&g), Network::new_device(&g, zero));
        let mut changes = 0;
        for r in 0..200 {
            let (a, b) = (off.robot_step(&row(r)), device.robot_step(&row(r)));
            assert_eq!(a, b, "{synapse:?} robot step {r}");
            assert_eq!(a.mean_weight.to_bits(), b.mean_weight.to_bits());
            changes += a.weight_changes;
        }
        assert_eq!(run(off, 1), run(device, 1));
        // The network is busy: the comparison saw switches and steps.
        assert!(
            synapse == SynapseType::Constant || changes > 0,
            "{synapse:?}"
        );
    }
}

/// A stuck-at-HRS unipolar synapse never conducts 0.9: with every device stuck, no
/// weight ever leaves 0.1; with a share stuck, exactly those drawn stuck stay at 0.1
/// while the others switch.
#[test]
fn a_stuck_at_hrs_synapse_never_conducts_the_lrs() {
    let g = dense(SynapseType::Unipolar, 4);
    let (weights, changes) = run(Network::with_reading(&g, reading("stuck-hrs=1")), 300);
    assert_eq!(changes, 0);
    assert!(weights
        .iter()
        .flatten()
        .all(|&w| w == UNIPOLAR_HRS.to_bits()));

    let share = reading("stuck-hrs=0.4,device-seed=3");
    let net = Network::with_reading(&g, share);
    // The stuck ones, from the model's draws at each synapse's site.
    let stuck: Vec<bool> = net
        .weights()
        .map(|(from, to, _)| {
            let (pre, post) = (index(from, 4), index(to, 4));
            Device::draw(&share.device, pre, post).stuck == Stuck::Low
        })
        .collect();
    assert!(stuck.iter().any(|&s| s) && !stuck.iter().all(|&s| s));
    let (weights, changes) = run(net, 300);
    assert!(changes > 0);
    for step in &weights {
        for (w, &s) in step.iter().zip(&stuck) {
            assert!(!s || *w == UNIPOLAR_HRS.to_bits());
        }
    }
    // And a free synapse does reach the LRS again after leaving it.
    let free_in_lrs = weights.last().unwrap().iter().zip(&stuck);
    assert!(
        free_in_lrs
            .filter(|(w, s)| !**s && **w == UNIPOLAR_LRS.to_bits())
            .count()
            > 0
    );
}

/// Neuron index of a node (inputs 0–5, hidden by position, outputs), as the draws key
/// a device's site.
fn index(node: snn_network::genome::NodeRef, hidden: usize) -> usize {
    use snn_network::genome::NodeRef;
    match node {
        NodeRef::Input(k) => k as usize,
        NodeRef::Hidden(p) => 6 + p as usize,
        NodeRef::Output(o) => 6 + hidden + o as usize,
    }
}

/// 16 levels give at most 16 distinct weights over a whole busy trial (and more than
/// one: the levels are stepped through), 0 and 1 included among the possible ones.
#[test]
fn sixteen_levels_give_at_most_sixteen_weights() {
    let g = dense(SynapseType::Bipolar, 5);
    for (levels, most) in [(16, 16), (2, 2)] {
        let (weights, changes) = run(
            Network::with_reading(&g, reading(&format!("levels={levels}"))),
            400,
        );
        let distinct: std::collections::BTreeSet<u64> = weights.into_iter().flatten().collect();
        assert!(changes > 0);
        assert!(
            distinct.len() <= most,
            "{levels} levels: {}",
            distinct.len()
        );
        assert!(distinct.len() > 1, "{levels} levels");
        for w in distinct {
            let k = f64::from_bits(w) * f64::from(levels - 1);
            assert_eq!(k, k.round(), "{} is not a level", f64::from_bits(w));
        }
    }
}

/// The same device seed gives the same draws and the same trial; another seed other
/// device values; the variation is around the nominal values.
#[test]
fn the_same_seed_gives_the_same_draws() {
    let g = dense(SynapseType::Unipolar, 4);
    let a = reading("d2d=0.2,c2c=0.1,sn=2..6,device-seed=5");
    assert_eq!(
        run(Network::with_reading(&g, a), 100),
        run(Network::with_reading(&g, a), 100)
    );
    let b = NetworkReading {
        device: snn_network::reading::DeviceReading {
            seed: 6,
            ..a.device
        },
        ..a
    };
    let start = |r| -> Vec<f64> {
        Network::with_reading(&g, r)
            .weights()
            .map(|(_, _, w)| w)
            .collect()
    };
    let (wa, wb) = (start(a), start(b));
    assert_ne!(wa, wb);
    // Lognormal around 0.9 with σ = 0.2: all within a factor e^{5σ}, median near 0.9.
    let mut sorted = wa.clone();
    sorted.sort_by(f64::total_cmp);
    let median = sorted[sorted.len() / 2];
    assert!(wa.iter().all(|w| (w / UNIPOLAR_LRS).ln().abs() < 1.0));
    assert!((median / UNIPOLAR_LRS).ln().abs() < 0.1, "median {median}");
    // A device keeps its values whatever other synapses the network has.
    let mut fewer = g.clone();
    fewer
        .connections
        .retain(|c| c.to != snn_network::genome::NodeRef::Hidden(0));
    let kept: Vec<f64> = Network::with_reading(&fewer, a)
        .weights()
        .map(|(_, _, w)| w)
        .collect();
    let kept_all: Vec<f64> = Network::with_reading(&g, a)
        .weights()
        .filter(|(_, to, _)| *to != snn_network::genome::NodeRef::Hidden(0))
        .map(|(_, _, w)| w)
        .collect();
    assert_eq!(kept, kept_all);
}

/// Per-device S_n: a fixed S_n of 2 switches sooner than MODEL.md's 4 on the same
/// inputs (more switches), and a drawn one gives each device its own in the range.
#[test]
fn switch_thresholds_fixed_and_drawn() {
    let g = dense(SynapseType::Unipolar, 4);
    let (_, at4) = run(Network::new(&g), 200);
    let (_, at2) = run(Network::with_reading(&g, reading("sn=2")), 200);
    let (_, at6) = run(Network::with_reading(&g, reading("sn=6")), 200);
    assert!(at2 > at4 && at4 > at6, "{at2} {at4} {at6}");
    let drawn = reading("sn=2..6,device-seed=1");
    let thresholds: std::collections::BTreeSet<u8> = sites(4, SiteRule::NoIo)
        .map(|(from, to)| Device::draw(&drawn.device, index(from, 4), index(to, 4)).s_n)
        .collect();
    assert_eq!(thresholds, (2..=6).collect());
}
