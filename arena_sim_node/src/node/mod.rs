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
//! The loop takes one [`Event`] at a time (STYLE.md: no logic in stream closures). Stdout
//! carries JSON lines: `{"ready":…}` once the endpoints exist, `{"trial_start":…}` per accepted
//! start_trial, `{"trial_end":…}` per finished trial (fitness, steps, final pose, f64 printed round-trip exact), `{"summary":…}` at exit.
//!
//! A DDS participant that stops (rustdds 0.15.1 ends its loops after the process was stopped
//! and continued: `GraphNode::lost`) is replaced by a new one with the same endpoints, and the
//! running trial goes on (its frame re-sent after `--resend-ms`); `{"participant_rebuilt":…}`
//! says so, the summary counts `participant_rebuilds` (docs/model-notes/graph.md, "Faults").

pub mod app;
mod publish;
mod stats;

use std::str::FromStr;
use std::time::{Duration, Instant};

use futures::{FutureExt, StreamExt};
use graph_runtime::service::reply;
use graph_runtime::{GraphNode, GraphOptions, Shutdown};
use ros2_client::service::RmwRequestId;
use ros2_client::Server;
use snn_arena::live_view::LiveView;
use snn_arena::{ArenaReading, Task, Trial, TrialPhases, WheelSpeeds};
use snn_msgs::units::wheels_from_twist;
use snn_msgs::{topics, StartTrialRequest, StartTrialResponse, Twist, WheelCommand};

use graph_runtime::foxglove::FoxgloveSink;
use publish::Outputs;
pub use publish::TopicSet;
use stats::Samples;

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

/// What the loop reacts to.
enum Event {
    StartTrial(RmwRequestId, StartTrialRequest),
    Wheels(WheelCommand),
    CmdVel(Twist),
    Period(Instant),
    ResendCheck,
    Shutdown,
    Lost(String),
}

/// The running trial.
struct Running {
    trial: Trial,
    id: u32,
    seed: u64,
    mode: Mode,
    sent_at: Instant,
    resends: u64,
    live: LiveView,
    /// Realtime: whether the step last sent has had its wheel_cmd.
    answered: bool,
    /// Realtime: ticks that found their step unanswered.
    missed: u64,
}

// Field order is drop order: endpoints before the node that owns their participant.
struct Sim {
    out: Outputs,
    settings: SimSettings,
    running: Option<Running>,
    latest: WheelSpeeds,
    latency_us: Samples,
    period_us: Samples,
    last_tick: Option<Instant>,
    trials: u64,
    steps: u64,
    resends: u64,
    realtime_steps: u64,
    missed: u64,
    /// Participants that stopped and were replaced.
    rebuilds: u64,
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
    let out = Outputs::new(&mut node, settings.topics, fox)?;
    let mut sim = Sim {
        out,
        settings,
        running: None,
        latest: WheelSpeeds::default(),
        latency_us: Samples::default(),
        period_us: Samples::default(),
        last_tick: None,
        trials: 0,
        steps: 0,
        resends: 0,
        realtime_steps: 0,
        missed: 0,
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
    println!("{}", sim.summary());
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
    let server: Server<StartTrialRequest, StartTrialResponse> = node.serve(&topics::START_TRIAL)?;
    let node = &*node;
    let served = smol::block_on(async {
        let mut wheels = Box::pin(wheel_in.async_stream());
        let mut twists = Box::pin(twist_in.async_stream());
        let mut requests = Box::pin(server.receive_request_stream());
        let mut period = smol::Timer::interval(sim.settings.period);
        let mut resend = smol::Timer::interval(sim.settings.resend / 2);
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
                    Ok((cmd, _)) => Event::Wheels(cmd),
                    Err(e) => { tracing::warn!(error = ?e, "undecodable wheel_cmd"); continue }
                },
                t = twists.select_next_some() => match t {
                    Ok((twist, _)) => Event::CmdVel(twist),
                    Err(e) => { tracing::warn!(error = ?e, "undecodable cmd_vel"); continue }
                },
                r = requests.select_next_some() => match r {
                    Ok((id, req)) => Event::StartTrial(id, req),
                    Err(e) => { tracing::warn!(error = ?e, "undecodable start_trial request"); continue }
                },
                // the wake-up time, not the timer's deadline: the period figures measure jitter
                _ = period.next().fuse() => Event::Period(Instant::now()),
                _ = resend.next().fuse() => Event::ResendCheck,
                () = stop => Event::Shutdown,
                thread = lost => Event::Lost(thread),
            };
            match event {
                Event::Shutdown => break Ok(Served::Shutdown),
                Event::Lost(thread) => break Ok(Served::Lost(thread)),
                Event::StartTrial(id, req) => {
                    let response = sim.start(&req);
                    reply(&server, "start_trial", id, response).await;
                    sim.publish_first_step()?;
                }
                other => sim.handle(other)?,
            }
        }
    });
    drop((wheel_in, twist_in, server));
    served
}

impl Sim {
    fn handle(&mut self, event: Event) -> anyhow::Result<()> {
        match event {
            Event::Wheels(cmd) => self.on_wheels(cmd)?,
            Event::CmdVel(t) => {
                let (left, right) = wheels_from_twist(t.linear.x, t.angular.z);
                self.latest = WheelSpeeds::new(left, right);
            }
            Event::Period(at) => self.on_period(at)?,
            Event::ResendCheck => self.on_resend_check()?,
            Event::StartTrial(..) | Event::Shutdown | Event::Lost(_) => {}
        }
        Ok(())
    }

    /// After a start reply: step 0 goes out.
    fn publish_first_step(&mut self) -> anyhow::Result<()> {
        if let Some(r) = &mut self.running {
            self.out.step(r.id, &r.trial, &mut r.live)?;
            r.sent_at = Instant::now();
        }
        Ok(())
    }

    /// Decodes a start request into a fresh trial (or says why not).
    fn start(&mut self, req: &StartTrialRequest) -> StartTrialResponse {
        let refuse = |message: String| {
            tracing::warn!(%message, "start_trial refused");
            StartTrialResponse {
                accepted: false,
                message,
                ..StartTrialResponse::default()
            }
        };
        let task = match Task::from_str(&req.task) {
            Ok(t) => t,
            Err(e) => return refuse(e.to_string()),
        };
        let mode = if req.mode.is_empty() {
            Ok(self.settings.default_mode)
        } else {
            Mode::from_str(&req.mode)
        };
        let mode = match mode {
            Ok(m) => m,
            Err(e) => return refuse(e),
        };
        let reading: ArenaReading = match req.reading.parse() {
            Ok(r) => r,
            Err(e) => return refuse(e.to_string()),
        };
        let phases = match TrialPhases::from_name(&req.phases) {
            Ok(p) if p.fits(task) => p,
            Ok(p) => {
                return refuse(format!(
                    "a {task} trial takes whole phases, not `{}`",
                    p.name()
                ))
            }
            Err(e) => return refuse(e),
        };
        if let Some(old) = self.running.take() {
            tracing::warn!(
                trial_id = old.id,
                step = old.trial.observation().step,
                "trial replaced before it ended"
            );
        }
        let trial = Trial::with_phases(task, req.seed, reading, phases);
        let live = LiveView::start(task, trial.reading(), req.trial_id);
        let pose = trial.observation().pose;
        self.latest = WheelSpeeds::default();
        self.last_tick = None;
        self.running = Some(Running {
            trial,
            id: req.trial_id,
            seed: req.seed,
            mode,
            sent_at: Instant::now(),
            resends: 0,
            live,
            answered: false,
            missed: 0,
        });
        self.trials += 1;
        let mut line = serde_json::json!({"trial_start": {"trial_id": req.trial_id, "task": task.as_str(), "seed": req.seed,
            "mode": format!("{mode:?}").to_lowercase()}});
        if reading != ArenaReading::spec() {
            line["trial_start"]["reading"] = reading.to_string().into();
        }
        if phases != TrialPhases::Whole {
            line["trial_start"]["phases"] = phases.name().into();
        }
        println!("{line}");
        StartTrialResponse {
            accepted: true,
            message: format!(
                "trial {} started: {} seed {} {}, reading {reading}",
                req.trial_id,
                task.as_str(),
                req.seed,
                format!("{mode:?}").to_lowercase(),
            ),
            start_x: pose.x,
            start_y: pose.y,
            start_theta: pose.heading,
        }
    }

    fn on_wheels(&mut self, cmd: WheelCommand) -> anyhow::Result<()> {
        let Some(r) = &mut self.running else {
            return Ok(());
        };
        let answers_current = cmd.step == r.trial.observation().step;
        let wheels = WheelSpeeds::new(cmd.left, cmd.right);
        match r.mode {
            Mode::Lockstep if answers_current => self.advance(wheels),
            Mode::Lockstep => {
                tracing::debug!(
                    got = cmd.step,
                    want = r.trial.observation().step,
                    "wheel_cmd for another step ignored"
                );
                Ok(())
            }
            Mode::Realtime => {
                if answers_current && !r.answered {
                    r.answered = true;
                    self.latency_us
                        .push(r.sent_at.elapsed().as_secs_f64() * 1e6);
                }
                self.latest = wheels;
                Ok(())
            }
        }
    }

    fn on_period(&mut self, at: Instant) -> anyhow::Result<()> {
        let Some(r) = self.running.as_mut().filter(|r| r.mode == Mode::Realtime) else {
            return Ok(());
        };
        self.realtime_steps += 1;
        if !r.answered {
            r.missed += 1;
            self.missed += 1;
        }
        if let Some(last) = self.last_tick {
            self.period_us
                .push(at.duration_since(last).as_secs_f64() * 1e6);
        }
        self.last_tick = Some(at);
        self.advance(self.latest)
    }

    fn on_resend_check(&mut self) -> anyhow::Result<()> {
        let Some(r) = &mut self.running else {
            return Ok(());
        };
        if r.mode == Mode::Lockstep && r.sent_at.elapsed() >= self.settings.resend {
            tracing::info!(
                trial_id = r.id,
                step = r.trial.observation().step,
                "no wheel_cmd yet: sending the frame again"
            );
            self.out.resend_frame(r.id, &r.trial)?;
            r.sent_at = Instant::now();
            r.resends += 1;
            self.resends += 1;
        }
        Ok(())
    }

    /// One robot step with `wheels`, then publish the next step (or the end).
    fn advance(&mut self, wheels: WheelSpeeds) -> anyhow::Result<()> {
        let Some(r) = &mut self.running else {
            return Ok(());
        };
        r.trial.step(wheels);
        self.steps += 1;
        self.out.step(r.id, &r.trial, &mut r.live)?;
        r.sent_at = Instant::now();
        r.answered = false;
        if r.trial.is_done() {
            if r.missed > 0 {
                tracing::warn!(
                    trial_id = r.id,
                    missed = r.missed,
                    steps = r.trial.observation().step,
                    "realtime trial: steps taken with the previous command (their wheel_cmd was late or lost)"
                );
            }
            let line = trial_end(r);
            println!("{line}");
            self.running = None;
        }
        Ok(())
    }

    fn summary(&self) -> serde_json::Value {
        serde_json::json!({"summary": {
            "trials": self.trials, "steps": self.steps, "resends": self.resends,
            "realtime": {
                "steps": self.realtime_steps, "missed_steps": self.missed,
                "answer_latency_us": self.latency_us.figures(),
                "step_period_us": self.period_us.figures(),
            },
            "participant_rebuilds": self.rebuilds,
            "rss_kib": stats::rss_kib(),
        }})
    }
}

fn trial_end(r: &Running) -> serde_json::Value {
    let s = r.trial.status();
    let pose = r.trial.observation().pose;
    serde_json::json!({"trial_end": {
        "trial_id": r.id, "task": s.task.as_str(), "seed": r.seed, "fitness": s.fitness, "steps": s.step,
        "reached_r1": s.reached_r1, "reached_goal": s.reached_goal,
        "steps_phase1": s.steps_phase1, "steps_phase2": s.steps_phase2,
        "x": pose.x, "y": pose.y, "heading": pose.heading, "resends": r.resends, "missed_steps": r.missed,
    }})
}
