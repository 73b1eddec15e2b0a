//! What the `arena_sim` node knows between events, and its reactions, free of DDS so they
//! are unit-tested here (as the controller's `node/state.rs`): an [`Input`] (a decoded
//! request or message, or a timer's tick) goes in, the core is called ([`Trial::step`], the
//! library's [`sensor_messages`] and [`LiveView`]), and a [`Reaction`] comes out: the
//! service reply, the messages to publish with their topics and stamps, and the JSON lines
//! for stdout. The node loop (`super`) only decodes, publishes and prints; it holds every
//! publisher, this state none.

use std::str::FromStr;
use std::time::Instant;

use snn_arena::live_view::LiveView;
use snn_arena::messages::sensor_messages;
use snn_arena::{ArenaReading, Task, Trial, TrialPhases, WheelSpeeds, ROBOT_STEP_SECONDS};
use snn_msgs::units::wheels_from_twist;
use snn_msgs::{
    Bumper, Clock, Illuminance, MarkerArray, Odometry, Path, Range, SensorFrame, StartTrialRequest,
    StartTrialResponse, TFMessage, TrialStatus, Twist, WheelCommand, TRIAL_CUT_FRAME,
};

use super::stats::{rss_kib, Samples};
use super::{Mode, SimSettings, TopicSet};

/// Nanoseconds of sim time per robot step (64 ms).
pub const STEP_NS: u64 = (ROBOT_STEP_SECONDS * 1e9 + 0.5) as u64;

/// Frame set: trial_status goes out at step 0, at a phase switch, at the end, and every this
/// many steps between (so a subscriber sees progress; the evolver's stall limit is seconds).
pub const FRAME_STATUS_EVERY: u64 = 64;

/// What the node reacts to, decoded (the loop's own events, shutdown and a lost participant,
/// are not the state's).
#[derive(Debug, Clone)]
pub enum Input {
    /// A `start_trial` request.
    StartTrial(StartTrialRequest),
    /// A `wheel_cmd` from the controller.
    Wheels(WheelCommand),
    /// A `cmd_vel` (realtime: the latest command, as wheel speeds).
    CmdVel(Twist),
    /// Realtime: the step timer woke up.
    Period,
    /// Lock-step: time to look whether the frame sent last is overdue.
    ResendCheck,
}

/// One message to publish, on the topic its variant names (`ps`/`ls`: the sensor's index in
/// `topics::IR_TOPICS`/`topics::LIGHT_TOPICS`).
// Built once per message and published at once; boxing the big ones would add an allocation
// per message on the node's hot path for no gain.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
pub enum Message {
    /// `ps0/2/5`.
    Range(usize, Range),
    /// `ls0/2/5`.
    Illuminance(usize, Illuminance),
    /// `bumper`.
    Bumper(Bumper),
    /// `sensor_frame`.
    Frame(SensorFrame),
    /// `odom`.
    Odom(Odometry),
    /// `clock`.
    Clock(Clock),
    /// `trial_status`.
    Status(TrialStatus),
    /// `tf`.
    Tf(TFMessage),
    /// `tf_static`.
    TfStatic(TFMessage),
    /// `arena_markers`.
    Markers(MarkerArray),
    /// `path`.
    Path(Path),
}

/// A message and its stamp (sim time, ns).
#[derive(Debug, Clone)]
pub struct Stamped {
    /// The message.
    pub message: Message,
    /// Its sim time, ns.
    pub stamp_ns: u64,
}

/// What one [`Input`] made: sent in this order (the reply before step 0's messages, so a
/// client that sees step 0 has its reply), then the lines printed.
#[derive(Debug, Default)]
pub struct Reaction {
    /// The `start_trial` reply.
    pub reply: Option<StartTrialResponse>,
    /// The messages to publish, in order (a step's `trial_status` last).
    pub publish: Vec<Stamped>,
    /// JSON lines for stdout (`trial_start`, `trial_end`).
    pub lines: Vec<serde_json::Value>,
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
    /// The run's cutoff threshold (`StartTrialRequest::cutoff`), if it has one.
    cutoff: Option<f64>,
}

/// The node's state between events.
pub struct SimState {
    settings: SimSettings,
    running: Option<Running>,
    latest: WheelSpeeds,
    /// Frame set: the phase of the last trial_status sent.
    status_phase: u8,
    latency_us: Samples,
    period_us: Samples,
    last_tick: Option<Instant>,
    trials: u64,
    steps: u64,
    resends: u64,
    realtime_steps: u64,
    missed: u64,
}

impl SimState {
    /// No trial yet.
    pub fn new(settings: SimSettings) -> SimState {
        SimState {
            settings,
            running: None,
            latest: WheelSpeeds::default(),
            status_phase: 0,
            latency_us: Samples::default(),
            period_us: Samples::default(),
            last_tick: None,
            trials: 0,
            steps: 0,
            resends: 0,
            realtime_steps: 0,
            missed: 0,
        }
    }

    /// The node's settings.
    pub fn settings(&self) -> &SimSettings {
        &self.settings
    }

    /// What `input`, arriving at `now`, makes.
    pub fn react(&mut self, input: Input, now: Instant) -> Reaction {
        let mut out = Reaction::default();
        match input {
            Input::StartTrial(req) => {
                out.reply = Some(self.start(&req, now, &mut out));
                if let Some(r) = &mut self.running {
                    let set = self.settings.topics;
                    out.publish = step_messages(r, set, &mut self.status_phase, None);
                }
            }
            Input::Wheels(cmd) => self.on_wheels(cmd, now, &mut out),
            Input::CmdVel(t) => {
                let (left, right) = wheels_from_twist(t.linear.x, t.angular.z);
                self.latest = WheelSpeeds::new(left, right);
            }
            Input::Period => self.on_period(now, &mut out),
            Input::ResendCheck => self.on_resend_check(now, &mut out),
        }
        out
    }

    /// Decodes a start request into a fresh trial (or says why not).
    fn start(
        &mut self,
        req: &StartTrialRequest,
        now: Instant,
        out: &mut Reaction,
    ) -> StartTrialResponse {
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
        let cutoff = match req.cutoff.as_str() {
            "" => None,
            text => match text.parse::<f64>() {
                Ok(x) if !x.is_nan() => Some(x),
                _ => {
                    return refuse(format!(
                        "cutoff `{text}` is not a float64 (\"\" runs the trial to its end)"
                    ))
                }
            },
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
            sent_at: now,
            resends: 0,
            live,
            answered: false,
            missed: 0,
            cutoff,
        });
        self.trials += 1;
        let mode_name = format!("{mode:?}").to_lowercase();
        let mut line = serde_json::json!({"trial_start": {"trial_id": req.trial_id, "task": task.as_str(), "seed": req.seed,
            "mode": mode_name}});
        if reading != ArenaReading::spec() {
            line["trial_start"]["reading"] = reading.to_string().into();
        }
        if phases != TrialPhases::Whole {
            line["trial_start"]["phases"] = phases.name().into();
        }
        if let Some(x) = cutoff {
            line["trial_start"]["cutoff"] = x.into();
        }
        out.lines.push(line);
        StartTrialResponse {
            accepted: true,
            message: format!(
                "trial {} started: {} seed {} {mode_name}, reading {reading}",
                req.trial_id,
                task.as_str(),
                req.seed,
            ),
            start_x: pose.x,
            start_y: pose.y,
            start_theta: pose.heading,
        }
    }

    fn on_wheels(&mut self, cmd: WheelCommand, now: Instant, out: &mut Reaction) {
        let Some(r) = &mut self.running else {
            return;
        };
        let answers_current = cmd.step == r.trial.observation().step;
        let wheels = WheelSpeeds::new(cmd.left, cmd.right);
        match r.mode {
            Mode::Lockstep if answers_current => self.advance(wheels, now, out),
            Mode::Lockstep => {
                tracing::debug!(
                    got = cmd.step,
                    want = r.trial.observation().step,
                    "wheel_cmd for another step ignored"
                );
            }
            Mode::Realtime => {
                if answers_current && !r.answered {
                    r.answered = true;
                    self.latency_us
                        .push(now.saturating_duration_since(r.sent_at).as_secs_f64() * 1e6);
                }
                self.latest = wheels;
            }
        }
    }

    fn on_period(&mut self, at: Instant, out: &mut Reaction) {
        let Some(r) = self.running.as_mut().filter(|r| r.mode == Mode::Realtime) else {
            return;
        };
        self.realtime_steps += 1;
        if !r.answered {
            r.missed += 1;
            self.missed += 1;
        }
        if let Some(last) = self.last_tick {
            self.period_us
                .push(at.saturating_duration_since(last).as_secs_f64() * 1e6);
        }
        self.last_tick = Some(at);
        self.advance(self.latest, at, out);
    }

    fn on_resend_check(&mut self, now: Instant, out: &mut Reaction) {
        let Some(r) = &mut self.running else {
            return;
        };
        if r.mode == Mode::Lockstep
            && now.saturating_duration_since(r.sent_at) >= self.settings.resend
        {
            tracing::info!(
                trial_id = r.id,
                step = r.trial.observation().step,
                "no wheel_cmd yet: sending the frame again"
            );
            let obs = r.trial.observation();
            let stamp_ns = obs.step * STEP_NS;
            let m = sensor_messages(obs, &r.trial.status(), r.id, stamp_ns);
            out.publish.push(Stamped {
                message: Message::Frame(m.sensor_frame),
                stamp_ns,
            });
            r.sent_at = now;
            r.resends += 1;
            self.resends += 1;
        }
    }

    /// One robot step with `wheels`, then the next step's messages (or the end's: the
    /// trial's, or its cutoff's, after a step that did not end it but whose fitness bound is
    /// strictly worse than the cutoff's threshold, as the evolver's in-process runs stop).
    fn advance(&mut self, wheels: WheelSpeeds, now: Instant, out: &mut Reaction) {
        let Some(r) = &mut self.running else {
            return;
        };
        r.trial.step(wheels);
        self.steps += 1;
        let cut = match r.cutoff {
            Some(x) if !r.trial.is_done() && r.trial.bound_is_worse(x) => {
                Some(r.trial.fitness_bound())
            }
            _ => None,
        };
        out.publish = step_messages(r, self.settings.topics, &mut self.status_phase, cut);
        r.sent_at = now;
        r.answered = false;
        if let Some(bound) = cut {
            let mut line = trial_end(r);
            line["trial_end"]["cut_at_bound"] = bound.into();
            out.lines.push(line);
            self.running = None;
        } else if r.trial.is_done() {
            if r.missed > 0 {
                tracing::warn!(
                    trial_id = r.id,
                    missed = r.missed,
                    steps = r.trial.observation().step,
                    "realtime trial: steps taken with the previous command (their wheel_cmd was late or lost)"
                );
            }
            out.lines.push(trial_end(r));
            self.running = None;
        }
    }

    /// The `{"summary":…}` line printed at exit; `rebuilds`: participants replaced.
    pub fn summary(&self, rebuilds: u64) -> serde_json::Value {
        serde_json::json!({"summary": {
            "trials": self.trials, "steps": self.steps, "resends": self.resends,
            "realtime": {
                "steps": self.realtime_steps, "missed_steps": self.missed,
                "answer_latency_us": self.latency_us.figures(),
                "step_period_us": self.period_us.figures(),
            },
            "participant_rebuilds": rebuilds,
            "rss_kib": rss_kib(),
        }})
    }
}

/// The messages of the current step of `r`'s trial: its sensors (unless the trial is over),
/// pose, clock, the run's live view (fed every step; with every topic only) and status (the
/// status last, so a subscriber that sees `done` has seen the rest). With the frame set,
/// `status_phase` is the phase of the last status sent. `cut`: the trial ends here at its
/// cutoff with this fitness bound (no sensors; the status `done`, its frame id
/// [`TRIAL_CUT_FRAME`] and the bound).
fn step_messages(
    r: &mut Running,
    set: TopicSet,
    status_phase: &mut u8,
    cut: Option<f64>,
) -> Vec<Stamped> {
    let trial = &r.trial;
    let obs = trial.observation();
    let status = trial.status();
    let stamp_ns = obs.step * STEP_NS;
    let mut m = sensor_messages(obs, &status, r.id, stamp_ns);
    let ended = trial.is_done() || cut.is_some();
    if let Some(bound) = cut {
        m.trial_status.done = true;
        // Display: the shortest text that parses back to the same float64
        m.trial_status.header.frame_id = format!("{TRIAL_CUT_FRAME}{bound}");
    }
    let mut out = Vec::with_capacity(16);
    let mut push = |message| out.push(Stamped { message, stamp_ns });
    if set == TopicSet::All {
        push(Message::Clock(m.clock));
        push(Message::Odom(m.odom));
        let view = r.live.observe(obs, &status, stamp_ns);
        push(Message::Tf(view.tf));
        if let Some(mounts) = view.tf_static {
            push(Message::TfStatic(mounts));
        }
        if let Some(markers) = view.markers {
            push(Message::Markers(markers));
        }
        if let Some(path) = view.path {
            push(Message::Path(path));
        }
    }
    if !ended {
        if set == TopicSet::All {
            for (k, (range, lux)) in m.ps.into_iter().zip(m.ls).enumerate() {
                push(Message::Range(k, range));
                push(Message::Illuminance(k, lux));
            }
            push(Message::Bumper(m.bumper));
        }
        push(Message::Frame(m.sensor_frame));
    }
    // With every topic, a status per step (INTERFACES.md). With the frame set only what a
    // client needs: the first phase-2 status (its step = steps in phase 1), the final one,
    // and a heartbeat: one DDS write fewer per step.
    let wanted = set == TopicSet::All
        || obs.step == 0
        || obs.phase != *status_phase
        || ended
        || obs.step.is_multiple_of(FRAME_STATUS_EVERY);
    if wanted {
        *status_phase = obs.phase;
        push(Message::Status(m.trial_status));
    }
    out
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

#[cfg(test)]
mod tests;
