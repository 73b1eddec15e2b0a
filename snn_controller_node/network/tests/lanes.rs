//! The lane kernel (`network::lanes`) against the plain reference of MODEL.md §3–§4
//! (`tests/reference/`) and the scalar `Network`, lane by lane, bit for bit: random
//! genomes of every synapse type and size in the same lanes, every network reading, lanes
//! refilled and reset at different times, bipolar weights at their clamps, and the
//! inputs at the edges of IEEE arithmetic (NaN, ±0, ±∞, the threshold ± 1 ulp).

mod genomes;
mod reference;

use genomes::{network_reading, nodes, random_genome};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use reference::Reference;
use snn_network::genome::{Genome, SiteRule, SynapseType};
use snn_network::network::lanes::{bucket, LaneNetworks, LaneRefusal, LANES};
use snn_network::network::Network;
use snn_network::reading::NetworkReading;

/// One lane's network beside its reference and its scalar network.
struct Lane {
    genome: Genome,
    reference: Reference,
    scalar: Network,
}

impl Lane {
    fn new(genome: Genome, reading: NetworkReading) -> Lane {
        Lane {
            reference: Reference::with_reading(&genome, reading),
            scalar: Network::with_reading(&genome, reading),
            genome,
        }
    }
}

/// Steps `lanes` and every lane's reference and scalar network on `rows` (lane l on
/// `rows[r][l]`), one robot step at a time, and checks the counts, membranes, LS and
/// weights of every lane after each.
fn check_lanes(
    lanes: &mut LaneNetworks<LANES>,
    models: &mut [Lane; LANES],
    rows: &[[[f64; 6]; LANES]],
) -> Result<(), TestCaseError> {
    for (step, row) in rows.iter().enumerate() {
        let counts = lanes.robot_step(row);
        for (l, model) in models.iter_mut().enumerate() {
            let r = model.reference.robot_step(&row[l]);
            let s = model.scalar.robot_step_counts(&row[l]);
            prop_assert_eq!(counts[l], s, "lane {} robot step {}: scalar", l, step);
            let lane = (
                counts[l].action,
                counts[l].output_spikes,
                counts[l].weight_changes,
            );
            prop_assert_eq!(
                lane,
                (r.action, r.output_spikes, r.weight_changes),
                "lane {} robot step {}",
                l,
                step
            );
            let h = model.genome.hidden.len();
            let m: Vec<u64> = nodes(h)
                .map(|n| lanes.membrane(l, n).unwrap().to_bits())
                .collect();
            let rm: Vec<u64> = model
                .reference
                .membranes()
                .iter()
                .map(|m| m.to_bits())
                .collect();
            prop_assert_eq!(m, rm, "lane {} membranes after robot step {}", l, step);
            let ls: Vec<u8> = nodes(h).map(|n| lanes.ls(l, n).unwrap()).collect();
            prop_assert_eq!(
                &ls[..],
                model.reference.ls(),
                "lane {} LS, step {}",
                l,
                step
            );
            let w: Vec<u64> = lanes.weights(l).iter().map(|w| w.to_bits()).collect();
            let rw: Vec<u64> = model
                .reference
                .weights()
                .iter()
                .map(|w| w.to_bits())
                .collect();
            prop_assert_eq!(w, rw, "lane {} weights after robot step {}", l, step);
        }
    }
    Ok(())
}

/// `LANES` genomes of `synapse` type with the given hidden sizes, loaded into lanes of
/// the bucket of the largest.
fn loaded(
    seed: u64,
    synapse: SynapseType,
    reading: NetworkReading,
    hidden: [usize; LANES],
    density: [f64; LANES],
) -> (LaneNetworks<LANES>, [Lane; LANES]) {
    let capacity = bucket(*hidden.iter().max().unwrap()).unwrap();
    let mut lanes = LaneNetworks::<LANES>::new(synapse, capacity, reading);
    let models = std::array::from_fn(|l| {
        let g = random_genome(
            seed ^ l as u64,
            synapse,
            hidden[l],
            density[l],
            reading.sites,
        );
        lanes.load(l, &g).unwrap();
        Lane::new(g, reading)
    });
    (lanes, models)
}

fn synapse_type() -> impl Strategy<Value = SynapseType> {
    prop_oneof![
        Just(SynapseType::Unipolar),
        Just(SynapseType::Bipolar),
        Just(SynapseType::Constant)
    ]
}

fn rows(count: usize) -> impl Strategy<Value = Vec<[[f64; 6]; LANES]>> {
    let value = prop_oneof![Just(0.0), Just(1.0), 0.0..=1.0f64];
    let row = proptest::array::uniform6(value);
    proptest::collection::vec(proptest::array::uniform4(row), 1..count)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    /// Four networks of different sizes (one bucket, the largest's) and densities in one
    /// lane set, under MODEL.md's reading.
    #[test]
    fn lanes_equal_the_reference(
        seed in any::<u64>(),
        synapse in synapse_type(),
        hidden in proptest::array::uniform4(1usize..=14),
        density in proptest::array::uniform4(0.0..=1.0f64),
        rows in rows(10),
    ) {
        let (mut lanes, mut models) = loaded(seed, synapse, NetworkReading::spec(), hidden, density);
        check_lanes(&mut lanes, &mut models, &rows)?;
    }

    /// Under every reading of §1, §3.1 and §3.5, up to the 32-neuron bucket.
    #[test]
    fn lanes_equal_the_reference_under_network_readings(
        seed in any::<u64>(),
        synapse in synapse_type(),
        reading in network_reading(),
        hidden in proptest::array::uniform4(1usize..=30),
        density in proptest::array::uniform4(0.0..=1.0f64),
        rows in rows(6),
    ) {
        let (mut lanes, mut models) = loaded(seed, synapse, reading, hidden, density);
        check_lanes(&mut lanes, &mut models, &rows)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 6, ..ProptestConfig::default() })]

    /// The largest bucket: delays up to 63 in the ring, sparse.
    #[test]
    fn lanes_equal_the_reference_in_the_largest_bucket(
        seed in any::<u64>(),
        synapse in synapse_type(),
        hidden in proptest::array::uniform4(40usize..=64),
        rows in rows(3),
    ) {
        let (mut lanes, mut models) = loaded(seed, synapse, NetworkReading::spec(), hidden, [0.05; 4]);
        check_lanes(&mut lanes, &mut models, &rows)?;
    }

    /// Lanes refilled and reset at different times, as an evaluator does when trials of
    /// different lengths end: each lane's network steps as a fresh one from its load or
    /// reset on, whatever the other lanes are doing.
    #[test]
    fn lanes_refilled_at_different_times_step_as_fresh_networks(
        seed in any::<u64>(),
        synapse in synapse_type(),
        events in proptest::collection::vec((0usize..LANES, any::<bool>(), 1usize..=12), 1..6),
        rows in rows(5),
    ) {
        let reading = NetworkReading::spec();
        let (mut lanes, mut models) = loaded(seed, synapse, reading, [3, 12, 7, 1], [0.5; 4]);
        for (k, &(lane, reload, hidden)) in events.iter().enumerate() {
            check_lanes(&mut lanes, &mut models, &rows)?;
            if reload {
                let g = random_genome(seed.wrapping_add(k as u64), synapse, hidden, 0.6, reading.sites);
                lanes.load(lane, &g).unwrap();
                models[lane] = Lane::new(g, reading);
            } else {
                lanes.reset(lane);
                models[lane] = Lane::new(models[lane].genome.clone(), reading);
            }
        }
        check_lanes(&mut lanes, &mut models, &rows)?;
    }
}

/// Bipolar weights driven to both bounds in every lane: 400 robot steps of random inputs
/// take weights from 0.5 to exactly 1.0 and exactly 0.0 (§3.5's clamp), each lane equal
/// to its reference at every step; each lane is checked to have reached a bound, and the
/// lanes both.
#[test]
fn bipolar_weights_at_their_bounds_step_as_the_reference_in_every_lane() {
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    let reading = NetworkReading::spec();
    let (mut lanes, mut models) = loaded(0, SynapseType::Bipolar, reading, [9, 9, 7, 11], [0.6; 4]);
    let rows: Vec<[[f64; 6]; LANES]> = (0..400)
        .map(|_| std::array::from_fn(|_| std::array::from_fn(|_| rng.random())))
        .collect();
    check_lanes(&mut lanes, &mut models, &rows).unwrap();
    let bounds: Vec<[bool; 2]> = (0..LANES)
        .map(|l| {
            [
                lanes.weights(l).contains(&0.0),
                lanes.weights(l).contains(&1.0),
            ]
        })
        .collect();
    assert!(
        bounds.iter().all(|b| b[0] || b[1]),
        "every lane at a bound: {bounds:?}"
    );
    assert!(
        bounds.iter().any(|b| b[0]) && bounds.iter().any(|b| b[1]),
        "{bounds:?}"
    );
}

/// Inputs at the edges: NaN (m becomes 0, as `max` takes it), ±∞, ±0, the smallest
/// subnormal, and inputs whose first membrane is the threshold exactly and 1 ulp either
/// side (m = s + 0.3 at the first step; spikes only above θ).
#[test]
fn ieee_edge_inputs_step_as_the_reference_in_every_lane() {
    let ulp = |x: f64, up: bool| f64::from_bits(if up { x.to_bits() + 1 } else { x.to_bits() - 1 });
    let first_membrane = |s: f64| 0.0 + ((s + 0.3) - 0.05 * 0.0);
    let mut theta_input = 0.3f64;
    while first_membrane(theta_input) < 0.6 {
        theta_input = ulp(theta_input, true);
    }
    while first_membrane(theta_input) > 0.6 {
        theta_input = ulp(theta_input, false);
    }
    let edges = [
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        0.0,
        -0.0,
        f64::from_bits(1),
        -f64::from_bits(1),
        theta_input,
        ulp(theta_input, true),
        ulp(theta_input, false),
        1.0,
        -0.3,
    ];
    let mut firsts = [false; 3];
    for x in [theta_input, ulp(theta_input, true), ulp(theta_input, false)] {
        let v = first_membrane(x);
        firsts[(v > 0.6) as usize + (v == 0.6) as usize * 2] = true;
    }
    assert_eq!(firsts, [true; 3], "below, above and at θ are all tried");
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for synapse in SynapseType::ALL {
        for reading in [
            "spec",
            "input=mean-arrived",
            "input=mean-in,coincidence=consecutive",
        ] {
            let reading: NetworkReading = reading.parse().unwrap();
            let (mut lanes, mut models) = loaded(21, synapse, reading, [4, 9, 2, 12], [0.7; 4]);
            let rows: Vec<[[f64; 6]; LANES]> = (0..40)
                .map(|_| {
                    std::array::from_fn(|_| {
                        std::array::from_fn(|_| edges[rng.random_range(0..edges.len())])
                    })
                })
                .collect();
            check_lanes(&mut lanes, &mut models, &rows).unwrap();
        }
    }
}

/// A constant network whose weights sit on the edges too: 0.0 from an inhibitory neuron
/// (a −0.0 term), and weights that put a hidden neuron's input at θ − a exactly.
#[test]
fn signed_zero_and_threshold_weights_step_as_the_reference() {
    let reading = NetworkReading::spec();
    let mut g = random_genome(8, SynapseType::Constant, 6, 0.8, SiteRule::NoIo);
    for (k, c) in g.connections.iter_mut().enumerate() {
        c.weight = [0.0, 0.3, 0.6 - 0.3, 1.0, 0.05][k % 5];
    }
    g.hidden[0].excitatory = false;
    g.hidden[3].excitatory = false;
    let mut lanes = LaneNetworks::<LANES>::new(SynapseType::Constant, 8, reading);
    let mut models = std::array::from_fn(|_| Lane::new(g.clone(), reading));
    for l in 0..LANES {
        lanes.load(l, &g).unwrap();
    }
    let rows: Vec<[[f64; 6]; LANES]> = (0..30)
        .map(|r| std::array::from_fn(|l| std::array::from_fn(|k| ((r + l + k) % 3) as f64 * 0.5)))
        .collect();
    check_lanes(&mut lanes, &mut models, &rows).unwrap();
}

/// What the lanes refuse, and the bucket a genome takes.
#[test]
fn lanes_refuse_what_they_do_not_hold() {
    assert_eq!(bucket(1), Some(4));
    assert_eq!(bucket(9), Some(12));
    assert_eq!(bucket(64), Some(64));
    assert_eq!(bucket(65), None);
    let mut lanes = LaneNetworks::<LANES>::new(SynapseType::Unipolar, 8, NetworkReading::spec());
    let wide = random_genome(1, SynapseType::Unipolar, 9, 0.3, SiteRule::NoIo);
    assert_eq!(
        lanes.load(0, &wide),
        Err(LaneRefusal::TooWide {
            hidden: 9,
            capacity: 8
        })
    );
    let bipolar = random_genome(1, SynapseType::Bipolar, 3, 0.3, SiteRule::NoIo);
    assert!(matches!(
        lanes.load(0, &bipolar),
        Err(LaneRefusal::Synapse { .. })
    ));
    let io = random_genome(1, SynapseType::Unipolar, 3, 1.0, SiteRule::Io);
    assert!(matches!(lanes.load(0, &io), Err(LaneRefusal::Invalid(_))));
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, ..ProptestConfig::default() })]

    /// Device models run on the device kernel only: lanes under a reading with any model
    /// on refuse every genome, naming the models; with every model off (a seed alone
    /// changes nothing) they take it.
    #[test]
    fn lanes_refuse_device_models(device in genomes::device_reading(), seed in any::<u64>()) {
        let reading = NetworkReading { device, ..NetworkReading::spec() };
        let mut lanes = LaneNetworks::<LANES>::new(SynapseType::Unipolar, 8, reading);
        let g = random_genome(seed, SynapseType::Unipolar, 3, 0.5, SiteRule::NoIo);
        match lanes.load(0, &g) {
            Err(LaneRefusal::Devices { device: text }) => {
                prop_assert!(!device.models_off());
                prop_assert_eq!(text, device.to_string());
            }
            other => {
                prop_assert!(device.models_off());
                prop_assert_eq!(other, Ok(()));
            }
        }
    }
}
