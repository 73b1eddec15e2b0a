//! What the `snn_controller` node knows between events, and its reactions, free of DDS so
//! they are unit-tested here: decode a request or message, call the core
//! (`Genome::from_json`, [`Controller::step`]), encode the answer. The node loop (`super`)
//! only moves messages.

use snn_msgs::topics;
use snn_msgs::units::Clamped;
use snn_msgs::{SensorFrame, SetGenomeRequest, SetGenomeResponse};
use snn_network::action::LowLow;
use snn_network::controller::Controller;
use snn_network::genome::{Genome, SynapseType};
use snn_network::messages::{
    controller_messages, inputs_from_standard, ControllerMessages, InputWarning,
};
use snn_network::reading::{ControllerReading, NetworkReading};

/// The loaded controller and its genome id, with the trial it is driving (frame mode: a
/// new trial id starts a new trial of the controller, [`Controller::new_trial`]; the
/// network's state is only reset by `set_genome` and `reset`).
#[derive(Debug)]
struct Loaded {
    controller: Controller,
    id: String,
    /// Frame mode: the trial the controller is driving.
    trial: Option<u32>,
    /// The trial the network was loaded for (`SetGenome.for_trial`), if the client named one.
    armed: Option<Armed>,
}

/// The trial a `set_genome` named (`for_trial`, `trial_id`) and how far the network has
/// stepped it: only frames that go on from there are stepped (see [`Armed::admits`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Armed {
    /// The trial whose frames the network steps now: the one named, or a later one that went
    /// on from it (a kept-state retest, the next trial id).
    trial: u32,
    /// The last step of `trial` stepped, if any.
    stepped: Option<u64>,
}

impl Armed {
    /// Whether the frame (`trial_id`, `step`) goes on from where the network is: the next
    /// step of the trial (step 0 first, then any later step, each once), or step 0 of the
    /// next trial id once this one has stepped (a retest that goes on with the network as it
    /// is). Everything else belongs to a trial the client gave up or to an earlier start of
    /// this one: stepping it would run the network ahead of the trial it was loaded for.
    fn admits(&self, trial_id: u32, step: u64) -> bool {
        if trial_id == self.trial {
            return match self.stepped {
                None => step == 0,
                Some(last) => step > last,
            };
        }
        self.stepped.is_some() && trial_id == self.trial.wrapping_add(1) && step == 0
    }

    /// The frame (`trial_id`, `step`), admitted, was stepped.
    fn stepped(&mut self, trial_id: u32, step: u64) {
        self.trial = trial_id;
        self.stepped = Some(step);
    }
}

/// Everything one robot step sends out (wheel_cmd, cmd_vel, network_activity).
pub type Answer = ControllerMessages;

/// What [`NodeState::on_frame`] did with a frame.
// The answer is returned by value once per frame and sent at once; boxing it would add an
// allocation per robot step on the node's hot path for no gain.
#[allow(clippy::large_enum_variant)]
#[derive(Debug)]
pub enum FrameOutcome {
    /// The frame was stepped (or was a repeat of the last one and got its answer again):
    /// send the answer; the named inputs had to be clamped.
    Answered(Answer, Vec<&'static str>),
    /// No genome is loaded yet.
    NoGenome,
    /// The frame belongs to the trial that was running before `set_genome`/`reset`: it is
    /// the last frame received then or a later one of that trial (same trial id, a step not
    /// below it). The simulator re-sent it while its answer was late, or stepped that trial
    /// once more with an answer that was on its way (it was frozen, or its controller was
    /// killed and this one started in its place), and DDS delivered the frame after the
    /// service request (another participant, so no order between them). Stepping it would
    /// run the new network one step ahead of its trial. A client gives every new trial a new
    /// trial id, and a trial starts at step 0, so a real frame of the new trial is never
    /// taken for one; should a client reuse the id and the step (a second `set_genome` or
    /// `reset` came with nothing but dropped frames in between), the frame is forgotten at
    /// that second request.
    LateDuplicate,
    /// The network was loaded for a named trial (`SetGenome.for_trial`) and this frame does
    /// not go on from where that trial is: a frame of another trial (one the client gave up:
    /// its `start_trial` was served late, after the next attempt's `set_genome`), a step of
    /// the trial that is not after the last one stepped (the trial was started again by a
    /// late request), or a trial id that is not the next one. Dropped: only the client's own
    /// trial steps the network, from step 0, each step once.
    NotItsTrial,
}

/// The names of the six standard inputs, in MODEL.md §1 order.
pub const INPUT_TOPICS: [&str; 6] = [
    topics::LIGHT_TOPICS[0].name(),
    topics::LIGHT_TOPICS[1].name(),
    topics::LIGHT_TOPICS[2].name(),
    topics::IR_TOPICS[0].name(),
    topics::IR_TOPICS[1].name(),
    topics::IR_TOPICS[2].name(),
];

/// The node's state between events.
#[derive(Debug, Default)]
pub struct NodeState {
    loaded: Option<Loaded>,
    /// (trial id, step) of the last frame answered, and the answer: a repeated frame
    /// (the sim re-sends when an answer is late) gets the same answer, the network is not
    /// stepped twice.
    last: Option<((u32, u64), Answer)>,
    /// (trial id, step) of the last frame received since the latest `set_genome` or `reset`:
    /// answered, or not for want of a genome if past step 0.
    last_seen: Option<(u32, u64)>,
    /// [`Self::last_seen`] at the latest `set_genome` or `reset`: a copy of that frame or a
    /// later one of its trial that comes after belongs to the trial that ended, and it is
    /// dropped so that it cannot step the new network (see [`FrameOutcome`]).
    retired: Option<(u32, u64)>,
    /// Frames were dropped as late re-sends since the latest `set_genome` or `reset`, and
    /// none was stepped.
    dropped_since_reset: bool,
    /// Standard mode: the latest reading of each input (§1 order; lux, then metres).
    latest: [Option<f64>; 6],
    /// Standard mode: robot steps run since the last reset.
    standard_steps: u64,
}

/// A genome id: FNV-1a (64 bit) of the genome's canonical JSON, in hex.
pub fn genome_id(genome: &Genome) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in genome.to_json().bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    format!("fnv1a64-{h:016x}")
}

/// A scaled input from the wire: NaN → 0, clamped to [0, 1]; says whether it had to.
pub fn clamp_scaled(v: f64) -> Clamped {
    if v.is_nan() {
        return Clamped {
            value: 0.0,
            clamped: true,
        };
    }
    Clamped {
        value: v.clamp(0.0, 1.0),
        clamped: !(0.0..=1.0).contains(&v),
    }
}

/// The controller's step on `inputs`, as the messages answering robot step `step`.
fn answer(controller: &mut Controller, inputs: &[f64; 6], step: u64, stamp_ns: u64) -> Answer {
    let s = controller.step(inputs);
    controller_messages(&s.report, step, s.wheels, stamp_ns)
}

impl NodeState {
    /// The id of the loaded genome, if any.
    pub fn genome_id(&self) -> Option<&str> {
        self.loaded.as_ref().map(|l| l.id.as_str())
    }

    /// `set_genome`: parse and check the genome (size, JSON, every §2 rule, non-finite
    /// weights) and that its synapse type is the one requested. Accepted → the network is
    /// replaced in its trial-start state; refused → the old genome stays, the message says why.
    pub fn set_genome(&mut self, req: &SetGenomeRequest) -> SetGenomeResponse {
        let refuse = |message: String| SetGenomeResponse {
            accepted: false,
            message,
            genome_id: String::new(),
        };
        let wanted: SynapseType = match req.synapse_type.parse() {
            Ok(t) => t,
            Err(e) => return refuse(format!("synapse_type: {e}")),
        };
        let low_low: LowLow = match req.low_low.as_str() {
            "" => LowLow::default(),
            text => match text.parse() {
                Ok(l) => l,
                Err(e) => return refuse(format!("low_low: {e}")),
            },
        };
        let network: NetworkReading = match req.reading.parse() {
            Ok(r) => r,
            Err(e) => return refuse(format!("reading: {e}")),
        };
        let genome = match Genome::from_json(&req.genome_json, network.sites) {
            Ok(g) => g,
            Err(e) => return refuse(format!("genome refused: {e}")),
        };
        if genome.synapse != wanted {
            return refuse(format!(
                "genome refused: its synapse type is {} but synapse_type {} was requested",
                genome.synapse.as_str(),
                wanted.as_str()
            ));
        }
        let id = genome_id(&genome);
        let controller = Controller::new(&genome, ControllerReading { low_low, network });
        let mut message = format!(
            "accepted: {} hidden, {} synapses, {}",
            genome.hidden_count(),
            controller.network().synapse_count(),
            wanted.as_str()
        );
        if low_low != LowLow::default() {
            message.push_str(&format!(", (low, low) → {low_low}"));
        }
        if !network.is_spec() {
            message.push_str(&format!(", reading {network}"));
        }
        self.loaded = Some(Loaded {
            controller,
            id: id.clone(),
            trial: None,
            armed: req.for_trial.then_some(Armed {
                trial: req.trial_id,
                stepped: None,
            }),
        });
        self.after_reset();
        SetGenomeResponse {
            accepted: true,
            message,
            genome_id: id,
        }
    }

    /// `reset`: the network back to its trial-start state, for any trial (a trial named by
    /// `set_genome` is forgotten: `reset` names none). Err when no genome is loaded.
    pub fn reset(&mut self) -> Result<String, String> {
        let loaded = self
            .loaded
            .as_mut()
            .ok_or_else(|| "no genome loaded: call set_genome first".to_owned())?;
        loaded.controller.reset();
        loaded.trial = None;
        loaded.armed = None;
        let id = loaded.id.clone();
        self.after_reset();
        Ok(format!("network {id} reset"))
    }

    fn after_reset(&mut self) {
        self.retired = match (self.dropped_since_reset, self.last_seen) {
            (false, Some(key)) => Some(key),
            (false, None) => self.retired,
            (true, _) => None,
        };
        self.dropped_since_reset = false;
        self.last = None;
        self.last_seen = None;
        self.standard_steps = 0;
    }

    /// Frame mode: the answer to `frame`, and which inputs had to be clamped. A frame equal
    /// in (trial id, step) to the last one gets the same answer; one of the trial that ran
    /// before `set_genome`/`reset`, at or after its last frame received then, is dropped
    /// ([`FrameOutcome::LateDuplicate`]); with a network loaded for a named trial, every
    /// frame that does not go on from that trial is ([`FrameOutcome::NotItsTrial`]).
    pub fn on_frame(&mut self, frame: &SensorFrame) -> FrameOutcome {
        let key = (frame.trial_id, frame.step);
        if let Some((k, a)) = &self.last {
            if *k == key {
                return FrameOutcome::Answered(a.clone(), Vec::new());
            }
        }
        if let Some(armed) = self.loaded.as_mut().and_then(|l| l.armed.as_mut()) {
            // The named trial decides alone: the retired key below is for clients that name
            // none (a frame of the trial before set_genome is never the named trial's next).
            if !armed.admits(frame.trial_id, frame.step) {
                return FrameOutcome::NotItsTrial;
            }
            armed.stepped(frame.trial_id, frame.step);
        } else if let Some((trial, step)) = self.retired {
            if frame.trial_id == trial && frame.step >= step {
                self.dropped_since_reset = true;
                return FrameOutcome::LateDuplicate;
            }
        }
        let Some(loaded) = self.loaded.as_mut() else {
            // Past step 0 a trial this controller has not answered is one that another drove
            // (it was killed and this one started in its place): retired at the set_genome
            // to come. Step 0 may be the start of the trial the genome is coming for.
            if frame.step > 0 {
                self.last_seen = Some(key);
            }
            return FrameOutcome::NoGenome;
        };
        self.last_seen = Some(key);
        // A frame of another trial (or an earlier step: a new trial reusing the id): every
        // late frame of the retired trial came before it (one writer's samples arrive in
        // order).
        self.retired = None;
        self.dropped_since_reset = false;
        if loaded.trial != Some(frame.trial_id) {
            loaded.controller.new_trial();
            loaded.trial = Some(frame.trial_id);
        }
        let mut inputs = frame.network_inputs();
        let mut clamped = Vec::new();
        for (k, v) in inputs.iter_mut().enumerate() {
            let c = clamp_scaled(*v);
            if c.clamped {
                clamped.push(INPUT_TOPICS[k]);
            }
            *v = c.value;
        }
        let a = answer(
            &mut loaded.controller,
            &inputs,
            frame.step,
            frame.header.stamp.to_nanos(),
        );
        self.last = Some((key, a.clone()));
        FrameOutcome::Answered(a, clamped)
    }

    /// Standard mode: the latest reading of input `index` (§1 order: ls0, ls2, ls5 in lux,
    /// ps0, ps2, ps5 in metres); mapped and checked when a step uses it.
    pub fn on_reading(&mut self, index: usize, physical: f64) {
        if let Some(slot) = self.latest.get_mut(index) {
            *slot = Some(physical);
        }
    }

    /// Standard mode, one timer tick: a robot step on the latest readings (stamped
    /// `stamp_ns`), and the readings that had to be clamped. `None` until a genome is loaded
    /// and every input has been read once.
    pub fn on_tick(&mut self, stamp_ns: u64) -> Option<(Answer, Vec<InputWarning>)> {
        let loaded = self.loaded.as_mut()?;
        let mut physical = [0.0; 6];
        for (slot, v) in self.latest.iter().zip(physical.iter_mut()) {
            *v = (*slot)?;
        }
        let lux = [physical[0], physical[1], physical[2]];
        let ranges = [physical[3], physical[4], physical[5]];
        let (inputs, warnings) = inputs_from_standard(ranges, lux);
        let a = answer(
            &mut loaded.controller,
            &inputs,
            self.standard_steps,
            stamp_ns,
        );
        self.standard_steps += 1;
        Some((a, warnings))
    }
}

#[cfg(test)]
mod tests;
