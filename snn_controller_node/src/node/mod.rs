//! The `snn_controller` ROS 2 node (INTERFACES.md): runs the memristive spiking network
//! (MODEL.md §1–§4) on sensor input and publishes wheel commands.
//!
//! - `frame` input mode: one `sensor_frame` per robot step → `wheel_cmd` answering that step,
//!   `cmd_vel` (§5 kinematics) and `network_activity`.
//! - `standard` input mode (a real robot): the latest `ps0/2/5` Range (m) and `ls0/2/5`
//!   Illuminance (lux), mapped back to scaled inputs by `snn_msgs::units` (the exact
//!   inverse of what the simulator publishes); a 64 ms timer runs a robot step and publishes
//!   `cmd_vel` and `network_activity`. NaN or out-of-range readings are clamped, with one
//!   warning per input. Under `use_sim_time` (a parameter, settable while the node runs) the
//!   steps run on the simulation clock (`clock`, rosgraph_msgs/msg/Clock) instead, stamped
//!   with its time ([`sim_time`]).
//! - services `snn_controller/set_genome` (snn_msgs/SetGenome) and `snn_controller/reset`
//!   (std_srvs/Trigger).
//!
//! The loop takes one [`Event`] at a time; the reactions live in [`state::NodeState`]. A DDS
//! participant that stops (rustdds 0.15.1 ends its loops after the process was stopped and
//! continued: `GraphNode::lost`) is replaced by a new one with the same endpoints; the network
//! and its genome go on (`{"participant_rebuilt":…}`, the summary's `participant_rebuilds`).

pub mod app;
pub mod sim_time;
pub mod state;

use std::time::Duration;

use futures::stream::{self, StreamExt};
use futures::FutureExt;
use graph_runtime::service::reply;
use graph_runtime::ServiceServer;
use graph_runtime::{GraphNode, GraphOptions, Shutdown};
use ros2_client::service::RmwRequestId;
use ros2_client::Publisher;

use snn_msgs::{
    topics, Clock, NetworkActivity, Qos, RosMessage, SensorFrame, SetGenomeRequest,
    SetGenomeResponse, TriggerRequest, TriggerResponse, Twist, WheelCommand,
};

use graph_runtime::publish_or_drop;
use sim_time::SimTicks;
use snn_network::messages::StandardInput;
use state::{Answer, FrameOutcome, NodeState, INPUT_TOPICS};

/// Where the network's inputs come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum InputMode {
    /// One `sensor_frame` per robot step (the simulator, lock-step or realtime).
    Frame,
    /// The six standard sensor topics and a 64 ms timer (a real robot).
    Standard,
}

/// Which topics an answer is published on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum OutputSet {
    /// wheel_cmd (frame mode), cmd_vel and network_activity (INTERFACES.md).
    All,
    /// Only what the other side needs: wheel_cmd in frame mode, cmd_vel in standard mode
    /// (the lock-step minimum; faster).
    Frame,
}

/// What the loop reacts to.
enum Event {
    Frame(SensorFrame),
    Reading(usize, f64),
    Tick,
    Clock(u64),
    SetGenome(RmwRequestId, SetGenomeRequest),
    Reset(RmwRequestId),
    Shutdown,
    Lost(String),
}

// Field order is drop order: endpoints before the node that owns their participant.
struct Outputs {
    wheel_cmd: Publisher<WheelCommand>,
    cmd_vel: Publisher<Twist>,
    activity: Publisher<NetworkActivity>,
    set: OutputSet,
}

impl Outputs {
    fn send(&self, a: Answer, frame_mode: bool) -> anyhow::Result<()> {
        let all = self.set == OutputSet::All;
        if frame_mode {
            publish_or_drop(&self.wheel_cmd, a.wheel_cmd, topics::WHEEL_CMD.name())?;
        }
        if all || !frame_mode {
            publish_or_drop(&self.cmd_vel, a.cmd_vel, topics::CMD_VEL.name())?;
        }
        if all {
            publish_or_drop(
                &self.activity,
                a.network_activity,
                topics::NETWORK_ACTIVITY.name(),
            )?;
        }
        Ok(())
    }
}

/// Warns once per input about clamped readings.
#[derive(Default)]
struct Warned([bool; 6]);

impl Warned {
    fn clamped(&mut self, name: &str, what: &dyn std::fmt::Display) {
        if let Some(k) = INPUT_TOPICS.iter().position(|n| *n == name) {
            if !self.0[k] {
                self.0[k] = true;
                tracing::warn!(input = name, "{what} (warned once per input)");
            }
        }
    }
}

/// What a node's loop keeps across participants: the network and the counts.
struct Kept {
    controller: NodeState,
    warned: Warned,
    answered: u64,
    ticks: u64,
}

/// Why [`serve`] returned.
enum Served {
    Shutdown,
    /// The participant stopped (the name of the rustdds thread that ended).
    Lost(String),
}

/// Starts the node with `controller` (maybe already holding a genome) and runs it until
/// SIGINT/SIGTERM.
///
/// A participant that stops (rustdds ends its loops after the process was stopped and
/// continued: [`GraphNode::lost`]) is replaced by a new one with the same endpoints; the
/// network, its genome and the counts go on (docs/model-notes/graph.md, "Faults").
pub fn run(
    opts: &GraphOptions,
    input: InputMode,
    set: OutputSet,
    period: Duration,
    controller: NodeState,
    shutdown: &Shutdown,
) -> anyhow::Result<()> {
    let mut kept = Kept {
        controller,
        warned: Warned::default(),
        answered: 0,
        ticks: 0,
    };
    let mut rebuilds = 0u64;
    loop {
        let node = GraphNode::start(opts)?;
        match serve(node, input, set, period, &mut kept, shutdown, rebuilds)? {
            Served::Shutdown => break,
            Served::Lost(thread) => {
                rebuilds += 1;
                tracing::warn!(
                    thread,
                    rebuilds,
                    "the DDS participant stopped (the process was stopped and continued?): \
                     building a new one"
                );
            }
        }
    }
    println!(
        "{}",
        serde_json::json!({"summary": {"frames_answered": kept.answered, "ticks": kept.ticks, "genome_id": kept.controller.genome_id(),
            "participant_rebuilds": rebuilds, "rss_kib": rss_kib()}})
    );
    Ok(())
}

/// The node on `node` until shutdown or until its participant stops; `rebuilds`: how many
/// participants stopped before this one.
fn serve(
    mut node: GraphNode,
    input: InputMode,
    set: OutputSet,
    period: Duration,
    kept: &mut Kept,
    shutdown: &Shutdown,
    rebuilds: u64,
) -> anyhow::Result<Served> {
    let Kept {
        controller,
        warned,
        answered,
        ticks,
    } = kept;
    let out = Outputs {
        wheel_cmd: node.publish_to(&topics::WHEEL_CMD)?,
        cmd_vel: node.publish_to(&topics::CMD_VEL)?,
        activity: node.publish_to(&topics::NETWORK_ACTIVITY)?,
        set,
    };
    let set_genome: ServiceServer<SetGenomeRequest, SetGenomeResponse> =
        node.serve(&topics::SET_GENOME)?;
    let reset: ServiceServer<TriggerRequest, TriggerResponse> = node.serve(&topics::RESET)?;
    let frames = node.subscribe_to(&topics::SENSOR_FRAME)?;
    let lights = [
        node.subscribe_to(&topics::LS0)?,
        node.subscribe_to(&topics::LS2)?,
        node.subscribe_to(&topics::LS5)?,
    ];
    let ranges = [
        node.subscribe_to(&topics::PS0)?,
        node.subscribe_to(&topics::PS2)?,
        node.subscribe_to(&topics::PS5)?,
    ];
    // Standard mode only (a robot's clock): frame mode is stepped by its frames, and the
    // lock-step sim's clock would only cost decoding here.
    let clock = match input {
        InputMode::Standard => Some(node.subscription::<Clock>(
            topics::CLOCK.name(),
            Clock::PACKAGE,
            Clock::NAME,
            &Qos::CLOCK_SUBSCRIPTION.into(),
        )?),
        InputMode::Frame => None,
    };
    let name = node.node().fully_qualified_name();
    if rebuilds == 0 {
        println!(
            "{}",
            serde_json::json!({"ready": name, "domain_id": node.context().domain_id(),
                "input": format!("{input:?}").to_lowercase(), "genome_id": controller.genome_id()})
        );
    } else {
        println!(
            "{}",
            serde_json::json!({"participant_rebuilt": name, "rebuilds": rebuilds, "genome_id": controller.genome_id()})
        );
    }
    let served = smol::block_on(async {
        // Each standard reading becomes (input index in §1 order, physical value).
        let light_streams = lights.iter().enumerate().map(|(k, s)| {
            s.async_stream()
                .map(move |r| r.map(|(m, _)| (k, m.illuminance)))
                .boxed()
        });
        let range_streams = ranges.iter().enumerate().map(|(k, s)| {
            s.async_stream()
                .map(move |r| r.map(|(m, _)| (3 + k, f64::from(m.range))))
                .boxed()
        });
        let mut readings = stream::select_all(light_streams.chain(range_streams));
        let mut frames = Box::pin(frames.async_stream());
        let mut genomes = Box::pin(set_genome.receive_request_stream());
        let mut resets = Box::pin(reset.receive_request_stream());
        let mut clock = clock.as_ref().map(|c| Box::pin(c.async_stream()));
        let mut sim_ticks = SimTicks::new(u64::try_from(period.as_nanos()).unwrap_or(u64::MAX));
        let mut timer = smol::Timer::interval(period);
        let mut stop = Box::pin(shutdown.wait().fuse());
        let mut lost = Box::pin(node.lost().fuse());
        let standard = input == InputMode::Standard;
        let served = loop {
            let event = futures::select! {
                f = frames.select_next_some() => match f {
                    Ok((frame, _)) => Event::Frame(frame),
                    Err(e) => { tracing::warn!(error = ?e, "undecodable sensor_frame"); continue }
                },
                r = readings.select_next_some() => match r {
                    Ok((k, v)) => Event::Reading(k, v),
                    Err(e) => { tracing::warn!(error = ?e, "undecodable sensor message"); continue }
                },
                _ = timer.next().fuse() => Event::Tick,
                c = next_clock(&mut clock).fuse() => match c {
                    Ok((c, _)) => Event::Clock(c.clock.to_nanos()),
                    Err(e) => { tracing::warn!(error = ?e, "undecodable clock"); continue }
                },
                q = genomes.select_next_some() => match q {
                    Ok((id, req)) => Event::SetGenome(id, req),
                    Err(e) => { tracing::warn!(error = ?e, "undecodable set_genome request"); continue }
                },
                q = resets.select_next_some() => match q {
                    Ok((id, _)) => Event::Reset(id),
                    Err(e) => { tracing::warn!(error = ?e, "undecodable reset request"); continue }
                },
                () = stop => Event::Shutdown,
                thread = lost => Event::Lost(thread),
            };
            match event {
                Event::Shutdown => break Served::Shutdown,
                Event::Lost(thread) => break Served::Lost(thread),
                Event::Frame(frame) if !standard => match controller.on_frame(&frame) {
                    FrameOutcome::Answered(answer, clamped) => {
                        clamped.iter().for_each(|name| {
                            warned.clamped(name, &"reading NaN or outside [0, 1]: clamped")
                        });
                        out.send(answer, true)?;
                        *answered += 1;
                    }
                    FrameOutcome::NoGenome => tracing::warn!(
                        step = frame.step,
                        "sensor_frame before any genome: not answered"
                    ),
                    FrameOutcome::LateDuplicate => tracing::info!(
                        trial_id = frame.trial_id,
                        step = frame.step,
                        "sensor_frame of the trial that ran before set_genome/reset (a late \
                         re-send or step of it): dropped (a new trial needs a new trial_id)"
                    ),
                    FrameOutcome::NotItsTrial => tracing::info!(
                        trial_id = frame.trial_id,
                        step = frame.step,
                        "sensor_frame that does not go on from the trial set_genome named (a \
                         trial given up, or its trial started again): dropped"
                    ),
                },
                Event::Frame(_) => {}
                Event::Reading(k, v) if standard => controller.on_reading(k, v),
                Event::Reading(..) => {}
                Event::Tick if standard && !use_sim_time(&node) => {
                    *ticks += 1;
                    robot_step(controller, &out, warned, now_ns())?;
                }
                Event::Tick => {}
                Event::Clock(t) if use_sim_time(&node) && sim_ticks.on_clock(t) => {
                    *ticks += 1;
                    robot_step(controller, &out, warned, t)?;
                }
                Event::Clock(_) => {}
                Event::SetGenome(id, req) => {
                    let response = controller.set_genome(&req);
                    if !response.accepted {
                        tracing::warn!(message = %response.message, "set_genome refused");
                    }
                    reply(&set_genome, "set_genome", id, response).await;
                }
                Event::Reset(id) => {
                    let response = match controller.reset() {
                        Ok(message) => TriggerResponse {
                            success: true,
                            message,
                        },
                        Err(message) => TriggerResponse {
                            success: false,
                            message,
                        },
                    };
                    reply(&reset, "reset", id, response).await;
                }
            }
        };
        anyhow::Ok(served)
    })?;
    drop((frames, lights, ranges, clock, set_genome, reset, out));
    drop(node);
    Ok(served)
}

/// Standard mode: one robot step on the latest readings, stamped `stamp_ns`, published.
fn robot_step(
    controller: &mut NodeState,
    out: &Outputs,
    warned: &mut Warned,
    stamp_ns: u64,
) -> anyhow::Result<()> {
    if let Some((answer, warnings)) = controller.on_tick(stamp_ns) {
        for w in &warnings {
            warned.clamped(input_name(w.input), w);
        }
        out.send(answer, false)?;
    }
    Ok(())
}

/// The node's `use_sim_time` now (ros2-client's parameter: `ros2 param set` changes it).
fn use_sim_time(node: &GraphNode) -> bool {
    matches!(
        node.node().get_parameter(graph_runtime::USE_SIM_TIME),
        Some(ros2_client::ParameterValue::Boolean(true))
    )
}

/// The next clock message, or never (frame mode has no clock subscription).
async fn next_clock<S>(clock: &mut Option<std::pin::Pin<Box<S>>>) -> S::Item
where
    S: futures::Stream,
{
    match clock {
        Some(stream) => match stream.next().await {
            Some(item) => item,
            None => std::future::pending().await,
        },
        None => std::future::pending().await,
    }
}

fn input_name(input: StandardInput) -> &'static str {
    match input {
        StandardInput::Light(k) => INPUT_TOPICS[usize::from(k.min(2))],
        StandardInput::Ir(k) => INPUT_TOPICS[3 + usize::from(k.min(2))],
    }
}

/// Wall-clock time for standard-mode headers (a real robot's stamps are wall time), ns.
fn now_ns() -> u64 {
    let since = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap_or_default();
    u64::try_from(since.as_nanos()).unwrap_or(u64::MAX)
}

/// VmRSS of this process in KiB (Linux).
fn rss_kib() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/self/status").ok()?;
    text.lines()
        .find(|l| l.starts_with("VmRSS:"))?
        .split_whitespace()
        .nth(1)?
        .parse()
        .ok()
}
