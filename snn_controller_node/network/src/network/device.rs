//! The device kernel: MODEL.md §3 with the device models of
//! [`crate::reading::device::DeviceReading`], one synapse at a time. A network whose
//! reading has any device model on runs here (chosen automatically, `Kernel::new`); the
//! others never do. It is plain rather than fast: every synapse keeps its own weight,
//! counter, threshold and device values, and spikes in flight are a ring of per-neuron
//! spike flags. The reference kernel (`tests/reference/`) is proven equal to it, and with
//! every model at zero it equals MODEL.md's kernels bit for bit (`tests/devices.rs`).
//!
//! The draws ([`Device::draw`], [`c2c_factor`]) are the models' definition, shared with the
//! reference: each device site (pre, post) has ChaCha8 streams of its own under the
//! reading's `device-seed`, so a device's values depend on its site alone, not on which
//! other synapses exist nor on the order a kernel visits them.

use rand::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::input::membrane_step;
use super::topology::Topology;
use super::{BIPOLAR_START, DELTA_W, LS_ON_SPIKE, THETA_LS, UNIPOLAR_HRS, UNIPOLAR_LRS};
use crate::genome::{SynapseType, INPUTS, OUTPUTS};
use crate::reading::device::{DeviceReading, SwitchThreshold};
use crate::reading::{CoincidenceRule, InputRule};

/// Whether a device is stuck, and where.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stuck {
    /// It switches and steps.
    No,
    /// In the LRS (unipolar) or at its upper bound (bipolar).
    High,
    /// In the HRS (unipolar) or at 0 (bipolar).
    Low,
}

/// One device's drawn values (device-to-device variation, faults, S_n).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Device {
    /// Unipolar: the weight in the HRS and in the LRS (0.1 and 0.9 nominal).
    pub hrs: f64,
    /// See `hrs`.
    pub lrs: f64,
    /// Bipolar: the upper bound (1 nominal; the lower is 0) and the step Δw (0.001).
    pub high: f64,
    /// See `high`.
    pub delta: f64,
    /// A stuck-at fault.
    pub stuck: Stuck,
    /// Unipolar: the switch threshold S_n.
    pub s_n: u8,
}

/// A uniform draw in [0, 1) from the top 53 bits of the next word pair.
fn uniform(rng: &mut ChaCha8Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// A standard normal draw (Box–Muller, its cosine half), from two words pairs.
fn normal(rng: &mut ChaCha8Rng) -> f64 {
    let (u1, u2) = (uniform(rng), uniform(rng));
    (-2.0 * (1.0 - u1).ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// The stream of device site (pre, post) (neuron indices: inputs 0–5, hidden by
/// position, outputs), or its cycle-to-cycle stream.
fn site_rng(seed: u64, pre: usize, post: usize, cycles: bool) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream((u64::from(cycles) << 63) | (pre as u64) << 32 | post as u64);
    rng
}

impl Device {
    /// The device at site (pre, post) under `reading`: its stream gives, in this order,
    /// two normals z₁ z₂, then u_stuck and u_sn. Unipolar: LRS 0.9·e^{σz₁}, HRS 0.1·e^{σz₂};
    /// bipolar: upper bound e^{σz₁}, Δw 0.001·e^{σz₂} (σ = `d2d`). Stuck high if u_stuck <
    /// `stuck-lrs`, low if below `stuck-lrs` + `stuck-hrs`. S_n fixed, or lo + ⌊u_sn·n⌋ over
    /// the n values of lo..=hi.
    pub fn draw(reading: &DeviceReading, pre: usize, post: usize) -> Device {
        let mut rng = site_rng(reading.seed, pre, post, false);
        let sigma = reading.d2d.get();
        let (z1, z2) = (normal(&mut rng), normal(&mut rng));
        let spread = |nominal: f64, z: f64| match sigma {
            0.0 => nominal,
            _ => nominal * (sigma * z).exp(),
        };
        let u_stuck = uniform(&mut rng);
        let stuck = if u_stuck < reading.stuck_lrs.get() {
            Stuck::High
        } else if u_stuck < reading.stuck_lrs.get() + reading.stuck_hrs.get() {
            Stuck::Low
        } else {
            Stuck::No
        };
        let u_sn = uniform(&mut rng);
        let s_n = match reading.sn {
            SwitchThreshold::Fixed(n) => n,
            SwitchThreshold::Drawn(lo, hi) => {
                let n = f64::from(hi - lo + 1);
                lo + ((u_sn * n) as u8).min(hi - lo)
            }
        };
        Device {
            lrs: spread(UNIPOLAR_LRS, z1),
            hrs: spread(UNIPOLAR_HRS, z2),
            high: spread(1.0, z1),
            delta: spread(DELTA_W, z2),
            stuck,
            s_n,
        }
    }

    /// The bipolar trial-start weight: the middle of the device's range (MODEL.md's 0.5
    /// for the nominal device), its bound when stuck; under `levels` the level
    /// ⌊(L − 1)/2⌋ (or L − 1, 0 when stuck) and its weight.
    pub fn bipolar_start(&self, levels: Option<u32>) -> (f64, u32) {
        match (levels, self.stuck) {
            (None, Stuck::No) => (BIPOLAR_START * self.high, 0),
            (None, Stuck::High) => (self.high, 0),
            (None, Stuck::Low) => (0.0, 0),
            (Some(l), stuck) => {
                let k = match stuck {
                    Stuck::No => (l - 1) / 2,
                    Stuck::High => l - 1,
                    Stuck::Low => 0,
                };
                (self.level_weight(l, k), k)
            }
        }
    }

    /// The weight of level k of L: upper bound × k / (L − 1).
    pub fn level_weight(&self, levels: u32, k: u32) -> f64 {
        self.high * (f64::from(k) / f64::from(levels - 1))
    }
}

/// Cycle-to-cycle variation: the factor e^{σz} of event `event` (0, 1, …: the device's
/// switches, or its bipolar steps taken, before this one) of the device at (pre, post),
/// z the event's normal (words 4·event.. of the site's cycle stream); 1 when σ = 0.
pub fn c2c_factor(reading: &DeviceReading, pre: usize, post: usize, event: u64) -> f64 {
    let sigma = reading.c2c.get();
    if sigma == 0.0 {
        return 1.0;
    }
    let mut rng = site_rng(reading.seed, pre, post, true);
    rng.set_word_pos(4 * u128::from(event));
    (sigma * normal(&mut rng)).exp()
}

/// The device kernel's state.
#[derive(Debug, Clone)]
pub(super) struct State {
    /// Processing steps done since the trial start.
    pub t: u64,
    inputs: [f64; INPUTS],
    m: Vec<f64>,
    /// Step of each neuron's last spike (`u64::MAX`: never).
    last: Vec<u64>,
    /// `fired[slot · neurons + k]`: neuron k spiked at step slot (mod the ring).
    fired: Vec<bool>,
    /// The inputs of this step (kept to spare an allocation per step).
    current: Vec<f64>,
    devices: Vec<Device>,
    /// Per synapse: weight, S_c, in the LRS (unipolar), level (bipolar under `levels`),
    /// events so far (unipolar switches, bipolar steps taken: the c2c index).
    w: Vec<f64>,
    sc: Vec<u8>,
    lrs: Vec<bool>,
    level: Vec<u32>,
    events: Vec<u64>,
    /// Per synapse, its weight changes since the network was built (its wear: a reset of
    /// the state does not renew the device, [`State::keep_wear`]).
    changes: Vec<u64>,
}

impl State {
    /// Trial-start state: every device drawn, weights per §2 and the devices.
    pub fn new(topo: &Topology) -> State {
        let d = &topo.reading.device;
        let devices: Vec<Device> = (topo.pre.iter().zip(&topo.post))
            .map(|(&pre, &post)| Device::draw(d, pre as usize, post as usize))
            .collect();
        let (mut w, mut level) = (Vec::new(), Vec::new());
        for (dev, &g) in devices.iter().zip(&topo.genome_weight) {
            let (weight, k) = match topo.synapse {
                SynapseType::Constant => (g, 0),
                SynapseType::Unipolar if dev.stuck == Stuck::Low => (dev.hrs, 0),
                SynapseType::Unipolar => (dev.lrs, 0),
                SynapseType::Bipolar => dev.bipolar_start(d.levels),
            };
            w.push(weight);
            level.push(k);
        }
        let n = topo.synapses();
        State {
            t: 0,
            inputs: [0.0; INPUTS],
            m: vec![0.0; topo.neurons],
            last: vec![u64::MAX; topo.neurons],
            fired: vec![false; topo.ring * topo.neurons],
            current: vec![0.0; topo.neurons],
            lrs: devices.iter().map(|d| d.stuck != Stuck::Low).collect(),
            devices,
            w,
            sc: vec![0; n],
            level,
            events: vec![0; n],
            changes: vec![0; n],
        }
    }

    /// §3.1 for input neurons: I_k = s_k.
    pub fn set_inputs(&mut self, inputs: &[f64; 6]) {
        self.inputs = *inputs;
    }

    /// `steps` processing steps; returns the spike counts of o0, o1 and the number of
    /// weight changes.
    pub fn run(&mut self, topo: &Topology, steps: u32) -> ([u32; 2], u32) {
        let (mut spikes, mut changes) = ([0u32; 2], 0);
        for _ in 0..steps {
            let (s, c) = self.step(topo);
            spikes[0] += u32::from(s[0]);
            spikes[1] += u32::from(s[1]);
            changes += c;
        }
        (spikes, changes)
    }

    /// LS of neuron k after this step's spikes, before the decay: 3, 2, 1 for a spike
    /// now, one and two steps ago.
    fn ls_now(&self, k: usize) -> u8 {
        match self.last[k] {
            u64::MAX => 0,
            last => LS_ON_SPIKE.saturating_sub((self.t - last).min(255) as u8),
        }
    }

    fn step(&mut self, topo: &Topology) -> ([bool; 2], u32) {
        let (t, n) = (self.t, topo.neurons);
        let ring = topo.ring as u64;
        // §3.1 Input (the sums before any neuron moves: every delay is ≥ 1).
        let mut current = std::mem::take(&mut self.current);
        current[..INPUTS].copy_from_slice(&self.inputs);
        for (k, span) in topo.spans.iter().enumerate().skip(INPUTS) {
            let (mut sum, mut arrived) = (0.0, 0u32);
            for s in span.lo as usize..(span.lo + span.len) as usize {
                let d = u64::from(topo.delay[s]);
                let pre = topo.pre[s] as usize;
                if t >= d && self.fired[((t - d) % ring) as usize * n + pre] {
                    sum += topo.sign[s] * self.w[s];
                    arrived += 1;
                }
            }
            current[k] = match topo.reading.input {
                InputRule::Sum => sum,
                InputRule::MeanIn if span.len == 0 => 0.0,
                InputRule::MeanIn => sum / f64::from(span.len),
                InputRule::MeanArrived if arrived == 0 => 0.0,
                InputRule::MeanArrived => sum / f64::from(arrived),
            };
        }
        // §3.2–§3.4 Membrane, spike, send.
        let slot = (t % ring) as usize * n;
        for (k, &input) in current.iter().enumerate() {
            let spiked = membrane_step(&mut self.m[k], input);
            self.fired[slot + k] = spiked;
            if spiked {
                self.last[k] = t;
            }
        }
        self.current = current;
        // §3.5 Plasticity, under the devices.
        let changes = match topo.synapse {
            SynapseType::Constant => 0,
            kind => (0..topo.synapses())
                .map(|s| {
                    let changed = self.plasticity(topo, kind, s);
                    self.changes[s] += u64::from(changed);
                    u32::from(changed)
                })
                .sum(),
        };
        self.t += 1;
        let first_output = n - OUTPUTS;
        (
            [
                self.last[first_output] == t,
                self.last[first_output + 1] == t,
            ],
            changes,
        )
    }

    /// §3.5 for synapse s; whether its weight changed.
    fn plasticity(&mut self, topo: &Topology, kind: SynapseType, s: usize) -> bool {
        let (pre, post) = (topo.pre[s] as usize, topo.post[s] as usize);
        let (li, lj) = (self.ls_now(pre), self.ls_now(post));
        let coincidence = match topo.reading.coincidence {
            CoincidenceRule::Any => li + lj > THETA_LS,
            CoincidenceRule::Consecutive => li + lj == THETA_LS + 1,
        };
        let d = &topo.reading.device;
        let dev = self.devices[s];
        if kind == SynapseType::Unipolar {
            self.sc[s] = if coincidence {
                self.sc[s] + 1
            } else {
                self.sc[s].saturating_sub(1)
            };
            if self.sc[s] < dev.s_n {
                return false;
            }
            self.sc[s] = 0;
            if dev.stuck != Stuck::No {
                return false;
            }
            self.lrs[s] = !self.lrs[s];
            let state = if self.lrs[s] { dev.lrs } else { dev.hrs };
            self.w[s] = state * c2c_factor(d, pre, post, self.events[s]);
            self.events[s] += 1;
            return true;
        }
        if !coincidence || li == lj || dev.stuck != Stuck::No {
            return false;
        }
        let up = lj > li;
        let old = self.w[s];
        if let Some(levels) = d.levels {
            let k = self.level[s];
            let next = if up {
                (k + 1).min(levels - 1)
            } else {
                k.saturating_sub(1)
            };
            self.level[s] = next;
            self.w[s] = dev.level_weight(levels, next);
            return next != k;
        }
        let delta = dev.delta * c2c_factor(d, pre, post, self.events[s]);
        self.events[s] += 1;
        self.w[s] = if up {
            let x = old + delta;
            if x < dev.high {
                x
            } else {
                dev.high
            }
        } else {
            let x = old - delta;
            if x > 0.0 {
                x
            } else {
                0.0
            }
        };
        self.w[s] != old
    }

    /// Per synapse, its weight changes since the network was built.
    pub fn wear(&self) -> &[u64] {
        &self.changes
    }

    /// Carries `old`'s wear into this (trial-start) state: the same devices, reset.
    pub fn keep_wear(&mut self, old: State) {
        self.changes = old.changes;
    }

    /// Weight of synapse `s` now.
    pub fn weight(&self, s: usize) -> f64 {
        self.w[s]
    }

    /// (mean weight in storage order, synapses with w > 0.5).
    pub fn weight_stats(&self) -> (f64, u32) {
        let n = self.w.len();
        if n == 0 {
            return (0.0, 0);
        }
        let sum = self.w.iter().fold(0.0, |sum, w| sum + w);
        let lrs = self.w.iter().filter(|&&w| w > 0.5).count();
        (sum / n as f64, lrs as u32)
    }

    /// LS of neuron `k` after the last step's decay.
    pub fn ls(&self, k: usize) -> u8 {
        match self.last[k] {
            u64::MAX => 0,
            last => 2u64.saturating_sub(self.t - 1 - last) as u8,
        }
    }

    /// Membrane potential of neuron `k`.
    pub fn membrane(&self, k: usize) -> f64 {
        self.m[k]
    }

    /// Unipolar S_c of synapse `s` (0 for the other types).
    pub fn counter(&self, s: usize) -> u8 {
        self.sc[s]
    }
}
