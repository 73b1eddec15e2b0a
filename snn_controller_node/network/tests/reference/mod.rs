//! A slow, plain implementation of MODEL.md §3–§4, written straight from the text, to
//! check the fast `Network` against bit for bit. Spikes in flight are a list of
//! (arrival step, synapse) events; LS and S_c are plain integers. The readings of §3.1 and
//! §3.5 (`snn_network::reading`) are written from their definitions too: the mean
//! inputs divide today's ordered sum once, a consecutive coincidence is LS_i + LS_j = 5.
//! The device models (`snn_network::reading::device`) are written from their definitions:
//! each device's values are the model's draws (`Device::draw`, `c2c_factor`, shared with
//! the library as the definition of the models), the rules applied to them here.

use snn_network::action::Action;
use snn_network::genome::{Genome, NodeRef, SynapseType};
use snn_network::network::device::{c2c_factor, Device, Stuck};
use snn_network::network::{
    StepReport, A, B, BIPOLAR_START, C, DELTA_W, HIGH_SPIKES, LS_ON_SPIKE, M_THETA,
    STEPS_PER_ROBOT_STEP, S_N, THETA_LS, UNIPOLAR_HRS, UNIPOLAR_LRS,
};
use snn_network::reading::{CoincidenceRule, InputRule, NetworkReading};

struct Synapse {
    pre: usize,
    post: usize,
    delay: u64,
    w: f64,
    sc: u8,
    /// The device's values, its state (unipolar: in the LRS; bipolar under `levels`: its
    /// level) and its events so far (switches, bipolar steps taken).
    dev: Device,
    in_lrs: bool,
    level: u32,
    events: u64,
}

/// The reference network.
pub struct Reference {
    reading: NetworkReading,
    synapse: SynapseType,
    inhibitory: Vec<bool>,
    m: Vec<f64>,
    ls: Vec<u8>,
    /// Sorted by (post, pre): for each post, presynaptic neurons ascending.
    synapses: Vec<Synapse>,
    in_flight: Vec<(u64, usize)>,
    t: u64,
}

impl Reference {
    pub fn with_reading(g: &Genome, reading: NetworkReading) -> Reference {
        let h = g.hidden.len();
        let index = |r: NodeRef| match r {
            NodeRef::Input(k) => k as usize,
            NodeRef::Hidden(p) => 6 + p as usize,
            NodeRef::Output(o) => 6 + h + o as usize,
        };
        let devices = !reading.device.models_off();
        let mut synapses: Vec<Synapse> = g
            .connections
            .iter()
            .map(|c| {
                let (pre, post) = (index(c.from), index(c.to));
                let dev = Device::draw(&reading.device, pre, post);
                let mut level = 0;
                let w = match g.synapse {
                    SynapseType::Unipolar if !devices => UNIPOLAR_LRS,
                    SynapseType::Bipolar if !devices => BIPOLAR_START,
                    SynapseType::Constant => c.weight,
                    // A device stuck low starts (and stays) in the HRS, any other in the LRS.
                    SynapseType::Unipolar if dev.stuck == Stuck::Low => dev.hrs,
                    SynapseType::Unipolar => dev.lrs,
                    SynapseType::Bipolar => match (reading.device.levels, dev.stuck) {
                        (None, Stuck::No) => dev.high / 2.0,
                        (None, Stuck::High) => dev.high,
                        (None, Stuck::Low) => 0.0,
                        (Some(l), stuck) => {
                            level = match stuck {
                                Stuck::No => (l - 1) / 2,
                                Stuck::High => l - 1,
                                Stuck::Low => 0,
                            };
                            dev.level_weight(l, level)
                        }
                    },
                };
                Synapse {
                    pre,
                    post,
                    delay: match (c.from, c.to) {
                        (NodeRef::Hidden(a), NodeRef::Hidden(b)) => u64::from(a.abs_diff(b)),
                        _ => 1,
                    },
                    w,
                    sc: 0,
                    in_lrs: dev.stuck != Stuck::Low,
                    dev,
                    level,
                    events: 0,
                }
            })
            .collect();
        synapses.sort_by_key(|s| (s.post, s.pre));
        let n = 6 + h + 2;
        let mut inhibitory = vec![false; n];
        for (p, hn) in g.hidden.iter().enumerate() {
            inhibitory[6 + p] = !hn.excitatory;
        }
        Reference {
            reading,
            synapse: g.synapse,
            inhibitory,
            m: vec![0.0; n],
            ls: vec![0; n],
            synapses,
            in_flight: Vec::new(),
            t: 0,
        }
    }

    /// One processing step; returns (output spikes, weight changes).
    pub fn step(&mut self, inputs: &[f64; 6]) -> ([bool; 2], u32) {
        let n = self.m.len();
        let t = self.t;
        // 1. Input.
        let mut current = vec![0.0; n];
        let (mut into, mut arrived) = (vec![0u32; n], vec![0u32; n]);
        for (s, syn) in self.synapses.iter().enumerate() {
            into[syn.post] += 1;
            if self.in_flight.contains(&(t, s)) {
                let sign = if self.inhibitory[syn.pre] { -1.0 } else { 1.0 };
                current[syn.post] += syn.w * sign;
                arrived[syn.post] += 1;
            }
        }
        for k in 6..n {
            current[k] = match self.reading.input {
                InputRule::Sum => current[k],
                InputRule::MeanIn if into[k] == 0 => 0.0,
                InputRule::MeanIn => current[k] / f64::from(into[k]),
                InputRule::MeanArrived if arrived[k] == 0 => 0.0,
                InputRule::MeanArrived => current[k] / f64::from(arrived[k]),
            };
        }
        current[..6].copy_from_slice(inputs);
        self.in_flight.retain(|&(arrival, _)| arrival != t);
        // 2. Membrane, 3. Spike.
        let mut spiked = vec![false; n];
        for k in 0..n {
            self.m[k] = self.m[k] + ((current[k] + A) - B * self.m[k]);
            self.m[k] = self.m[k].max(0.0);
            if self.m[k] > M_THETA {
                spiked[k] = true;
                self.m[k] = C;
                self.ls[k] = LS_ON_SPIKE;
            }
        }
        // 4. Send.
        for (s, syn) in self.synapses.iter().enumerate() {
            if spiked[syn.pre] {
                self.in_flight.push((t + syn.delay, s));
            }
        }
        // 5. Plasticity.
        let mut changes = 0;
        let device = self.reading.device;
        let devices = !device.models_off();
        for syn in &mut self.synapses {
            let (li, lj) = (self.ls[syn.pre], self.ls[syn.post]);
            let coincidence = match self.reading.coincidence {
                CoincidenceRule::Any => li + lj > THETA_LS,
                CoincidenceRule::Consecutive => li + lj == THETA_LS + 1,
            };
            match self.synapse {
                SynapseType::Constant => {}
                SynapseType::Unipolar if devices => {
                    syn.sc = if coincidence {
                        syn.sc + 1
                    } else {
                        syn.sc.saturating_sub(1)
                    };
                    if syn.sc == syn.dev.s_n {
                        syn.sc = 0;
                        // A stuck device counts, but never switches.
                        if syn.dev.stuck == Stuck::No {
                            syn.in_lrs = !syn.in_lrs;
                            let g = if syn.in_lrs { syn.dev.lrs } else { syn.dev.hrs };
                            syn.w = g * c2c_factor(&device, syn.pre, syn.post, syn.events);
                            syn.events += 1;
                            changes += 1;
                        }
                    }
                }
                SynapseType::Bipolar if devices => {
                    if coincidence && li != lj && syn.dev.stuck == Stuck::No {
                        let up = lj > li;
                        let old = syn.w;
                        if let Some(l) = device.levels {
                            syn.level = match up {
                                true => (syn.level + 1).min(l - 1),
                                false => syn.level.saturating_sub(1),
                            };
                            syn.w = syn.dev.level_weight(l, syn.level);
                        } else {
                            let f = c2c_factor(&device, syn.pre, syn.post, syn.events);
                            syn.events += 1;
                            let step = syn.dev.delta * f;
                            syn.w = match up {
                                true => (syn.w + step).min(syn.dev.high),
                                false => (syn.w - step).max(0.0),
                            };
                        }
                        if syn.w != old {
                            changes += 1;
                        }
                    }
                }
                SynapseType::Unipolar => {
                    syn.sc = if coincidence {
                        syn.sc + 1
                    } else {
                        syn.sc.saturating_sub(1)
                    };
                    if syn.sc == S_N {
                        syn.w = if syn.w == UNIPOLAR_LRS {
                            UNIPOLAR_HRS
                        } else {
                            UNIPOLAR_LRS
                        };
                        syn.sc = 0;
                        changes += 1;
                    }
                }
                SynapseType::Bipolar => {
                    if coincidence && li != lj {
                        let delta = if lj > li { DELTA_W } else { -DELTA_W };
                        let new = (syn.w + delta).clamp(0.0, 1.0);
                        if new != syn.w {
                            changes += 1;
                        }
                        syn.w = new;
                    }
                }
            }
        }
        // 6. Decay.
        for ls in &mut self.ls {
            *ls = ls.saturating_sub(1);
        }
        self.t += 1;
        ([spiked[n - 2], spiked[n - 1]], changes)
    }

    pub fn robot_step(&mut self, inputs: &[f64; 6]) -> StepReport {
        let mut output_spikes = [0u32; 2];
        let mut weight_changes = 0;
        for _ in 0..STEPS_PER_ROBOT_STEP {
            let (spikes, changes) = self.step(inputs);
            output_spikes[0] += u32::from(spikes[0]);
            output_spikes[1] += u32::from(spikes[1]);
            weight_changes += changes;
        }
        let count = self.synapses.len();
        let mut sum = 0.0;
        for syn in &self.synapses {
            sum += syn.w;
        }
        StepReport {
            action: Action::from_outputs(
                output_spikes[0] >= HIGH_SPIKES,
                output_spikes[1] >= HIGH_SPIKES,
            ),
            output_spikes,
            mean_weight: if count == 0 { 0.0 } else { sum / count as f64 },
            weight_changes,
            lrs_synapses: self.synapses.iter().filter(|s| s.w > 0.5).count() as u32,
        }
    }

    /// Membrane potentials, neuron order inputs, hidden, outputs.
    pub fn membranes(&self) -> &[f64] {
        &self.m
    }

    /// LS after the last step's decay, neuron order inputs, hidden, outputs.
    pub fn ls(&self) -> &[u8] {
        &self.ls
    }

    /// Weights in (post, pre) order.
    pub fn weights(&self) -> Vec<f64> {
        self.synapses.iter().map(|s| s.w).collect()
    }
}
