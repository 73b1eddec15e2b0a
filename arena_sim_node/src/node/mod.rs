//! The `arena_sim` ROS 2 node (INTERFACES.md): serves `arena_sim/start_trial`, publishes each
//! robot step of the running [`Trial`] on every sim topic, and moves the robot with the
//! controller's commands, in one of two stepping modes:
//!
//! - `lockstep`: step k's sensors go out, the node waits for the `wheel_cmd` answering step k
//!   (matched by step index, others ignored), then `Trial::step`. If no answer comes within
//!   `--resend-ms` the sensor frame is sent again (a volatile writer may drop what it sends
//!   before it has matched the reader, docs/model-notes/graph.md problem 6; the controller
//!   answers a repeated frame from its cache without stepping its network again).
//!   Deterministic: same genome + seed ⇒ the same trajectory as in process, bit for bit.
//! - `realtime`: a 64 ms wall-clock timer steps the trial with the latest `wheel_cmd` or
//!   `cmd_vel` received; answer latency (wheel_cmd for the latest step) and tick jitter are
//!   measured and printed in the summary line. A tick that finds the step it sent a period
//!   ago unanswered (lost or late on the way) steps with the previous command: a *missed*
//!   step, counted per trial (`trial_end`'s `missed_steps`, with a warning) and in the summary.
//!
//! The loop takes one [`Event`] at a time (STYLE.md: no logic in stream closures) and hands
//! it, decoded, to [`state::SimState`] (the reactions, DDS-free and unit-tested there), then
//! sends the reply, publishes what the reaction says (`publish`) and prints its lines. Stdout
//! carries JSON lines: `{"ready":…}` once the endpoints exist, `{"trial_start":…}` per accepted
//! start_trial, `{"trial_end":…}` per finished trial (fitness, steps, final pose, f64 printed round-trip exact), `{"summary":…}` at exit.
//!
//! A DDS participant that stops (rustdds 0.15.1 ends its loops after the process was stopped
//! and continued: `GraphNode::lost`) is replaced by a new one with the same endpoints, and the
//! running trial goes on (its frame re-sent after `--resend-ms`); `{"participant_rebuilt":…}`
//! says so, the summary counts `participant_rebuilds` (docs/model-notes/graph.md, "Faults").

pub mod app;
mod publish;
mod state;
mod stats;

use std::str::FromStr;
use std::time::{Duration, Instant};

use futures::{FutureExt, StreamExt};
use graph_runtime::foxglove::FoxgloveSink;
use graph_runtime::service::reply;
use graph_runtime::ServiceServer;
use graph_runtime::{GraphNode, GraphOptions, Shutdown};
use ros2_client::service::RmwRequestId;
use snn_msgs::{topics, StartTrialRequest, StartTrialResponse};

use publish::Outputs;
pub use publish::TopicSet;
use state::{Input, Reaction, SimState};

/// How the simulator advances a trial.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Mode {
    /// Wait for the command answering each step.
    Lockstep,
    /// One step every 64 ms of wall time with the latest command.
    Realtime,
}

impl FromStr for Mode {
    type Err = String;
    fn from_str(s: &str) -> Result<Mode, String> {
        match s {
            "lockstep" => Ok(Mode::Lockstep),
            "realtime" => Ok(Mode::Realtime),
            other => Err(format!("unknown mode {other:?}: expected \"lockstep\" or \"realtime\" (or empty for the node's default)")),
        }
    }
}

/// Settings of a running sim node.
#[derive(Debug, Clone)]
pub struct SimSettings {
    /// Mode of a trial whose start request leaves `mode` empty.
    pub default_mode: Mode,
    /// Lock-step: re-send a frame whose answer is this overdue.
    pub resend: Duration,
    /// Realtime: the step period (64 ms).
    pub period: Duration,
    /// Which topics each step is published on.
    pub topics: TopicSet,
}

/// What the loop reacts to: a decoded input for the state, a start request with the id its
/// reply goes to, or the loop's own ends.
enum Event {
    StartTrial(RmwRequestId, StartTrialRequest),
    Input(Input, Instant),
    Shutdown,
    Lost(String),
}

// Field order is drop order: endpoints before the node that owns their participant.
struct Sim {
    out: Outputs,
    state: SimState,
    /// Participants that stopped and were replaced.
    rebuilds: u64,
}

impl Sim {
    /// Publishes what `reaction` says (its reply is the caller's) and prints its lines.
    fn emit(&self, reaction: Reaction) -> anyhow::Result<()> {
        for stamped in reaction.publish {
            self.out.send(stamped)?;
        }
        for line in reaction.lines {
            println!("{line}");
        }
        Ok(())
    }
}

/// Starts the node and runs it until SIGINT/SIGTERM; with `fox` (`--foxglove`), every message
/// it publishes also goes to that Foxglove sink.
pub fn run(
    opts: &GraphOptions,
    settings: SimSettings,
    fox: Option<&FoxgloveSink>,
    shutdown: &Shutdown,
) -> anyhow::Result<()> {
    let mut node = GraphNode::start(opts)?;
    let out = Outputs::new(&mut node, fox)?;
    let mut sim = Sim {
        out,
        state: SimState::new(settings),
        rebuilds: 0,
    };
    println!(
        "{}",
        serde_json::json!({"ready": node.node().fully_qualified_name(), "domain_id": node.context().domain_id()})
    );
    while let Served::Lost(thread) = serve(&mut node, &mut sim, shutdown)? {
        sim.rebuilds += 1;
        tracing::warn!(
            thread,
            rebuilds = sim.rebuilds,
            "the DDS participant stopped (the process was stopped and continued?): building a \
             new one; the running trial goes on"
        );
        let mut fresh = GraphNode::start(opts)?;
        sim.out.renew(&mut fresh)?;
        node = fresh;
        println!(
            "{}",
            serde_json::json!({"participant_rebuilt": node.node().fully_qualified_name(), "rebuilds": sim.rebuilds})
        );
    }
    println!("{}", sim.state.summary(sim.rebuilds));
    drop(sim);
    drop(node);
    Ok(())
}

/// Why [`serve`] returned.
enum Served {
    Shutdown,
    /// The participant stopped (the name of the rustdds thread that ended).
    Lost(String),
}

/// The node's loop on `node`'s endpoints until shutdown or until its participant stops.
fn serve(node: &mut GraphNode, sim: &mut Sim, shutdown: &Shutdown) -> anyhow::Result<Served> {
    let wheel_in = node.subscribe_to(&topics::WHEEL_CMD)?;
    let twist_in = node.subscribe_to(&topics::CMD_VEL)?;
    let server: ServiceServer<StartTrialRequest, StartTrialResponse> =
        node.serve(&topics::START_TRIAL)?;
    let node = &*node;
    let served = smol::block_on(async {
        let mut wheels = Box::pin(wheel_in.async_stream());
        let mut twists = Box::pin(twist_in.async_stream());
        let mut requests = Box::pin(server.receive_request_stream());
        let mut period = smol::Timer::interval(sim.state.settings().period);
        let mut resend = smol::Timer::interval(sim.state.settings().resend / 2);
        let mut stop = Box::pin(shutdown.wait().fuse());
        let mut lost = Box::pin(node.lost().fuse());
        loop {
            // Biased, in this order: a wheel_cmd that is already waiting is taken before a
            // start_trial request. After a stall the evolver makes the run again; the
            // controller's answer to the given-up trial's frame was sent before its
            // set_genome reply, so it is usually here before the new start_trial, and taken
            // first it can no longer be mistaken for the new trial's answer to the same step
            // (`wheel_cmd` has no trial id; docs/model-notes/graph.md).
            let event = futures::select_biased! {
                w = wheels.select_next_some() => match w {
                    Ok((cmd, _)) => Event::Input(Input::Wheels(cmd), Instant::now()),
                    Err(e) => { tracing::warn!(error = ?e, "undecodable wheel_cmd"); continue }
                },
                t = twists.select_next_some() => match t {
                    Ok((twist, _)) => Event::Input(Input::CmdVel(twist), Instant::now()),
                    Err(e) => { tracing::warn!(error = ?e, "undecodable cmd_vel"); continue }
                },
                r = requests.select_next_some() => match r {
                    Ok((id, req)) => Event::StartTrial(id, req),
                    Err(e) => { tracing::warn!(error = ?e, "undecodable start_trial request"); continue }
                },
                // the wake-up time, not the timer's deadline: the period figures measure jitter
                _ = period.next().fuse() => Event::Input(Input::Period, Instant::now()),
                _ = resend.next().fuse() => Event::Input(Input::ResendCheck, Instant::now()),
                () = stop => Event::Shutdown,
                thread = lost => Event::Lost(thread),
            };
            match event {
                Event::Shutdown => break Ok(Served::Shutdown),
                Event::Lost(thread) => break Ok(Served::Lost(thread)),
                Event::StartTrial(id, req) => {
                    let mut reaction = sim.state.react(Input::StartTrial(req), Instant::now());
                    if let Some(response) = reaction.reply.take() {
                        reply(&server, "start_trial", id, response).await;
                    }
                    sim.emit(reaction)?;
                }
                Event::Input(input, at) => {
                    let reaction = sim.state.react(input, at);
                    sim.emit(reaction)?;
                }
            }
        }
    });
    drop((wheel_in, twist_in, server));
    served
}
