//! Trial messages: where they go ([`MessageSink`]: a bag or memory) and the [`Observer`]
//! that turns the runner's reports into exactly the messages the nodes publish
//! ([`TrialMessages`]); see the [`super`] module docs for the timing.

use snn_arena::live_view::{LiveMessages, LiveView};
use snn_arena::messages::{sensor_messages, SimMessages};
use snn_arena::{ArenaReading, Observation, TrialProgress};
use snn_msgs::{topics, AnyMessage};
use snn_network::messages::{controller_messages, ControllerMessages};

use evolver::observer::{ObservedStep, Observer, RunResult, RunStart};
use evolver::runner::ROBOT_STEP_NS;
use evolver::EvolverError;

/// Where trial messages go. `topic` is the relative name of the topic table
/// (`snn_msgs::topics`), `log_time_ns` the sim time the message belongs to.
pub trait MessageSink {
    /// Takes one message.
    fn message(
        &mut self,
        topic: &'static str,
        log_time_ns: u64,
        msg: AnyMessage,
    ) -> Result<(), EvolverError>;
}

/// Keeps messages in memory, in arrival order.
#[derive(Debug, Default, Clone)]
pub struct VecSink {
    /// `(topic, log time, message)`.
    pub messages: Vec<(&'static str, u64, AnyMessage)>,
}

impl MessageSink for VecSink {
    fn message(
        &mut self,
        topic: &'static str,
        log_time_ns: u64,
        msg: AnyMessage,
    ) -> Result<(), EvolverError> {
        self.messages.push((topic, log_time_ns, msg));
        Ok(())
    }
}

/// The simulator's topics of every observation, in the order [`emit_sim`] writes them. The
/// final observation of a run (`done`) has no sensor topics: the lock-step node publishes
/// only odom, clock, the final status and tf then (nothing is left to answer). The live
/// view's other topics come after these when due ([`LIVE_VIEW_TOPICS`]).
pub fn sim_topics(done: bool) -> &'static [&'static str] {
    const ALL: [&str; 12] = [
        topics::IR_TOPICS[0].name(),
        topics::IR_TOPICS[1].name(),
        topics::IR_TOPICS[2].name(),
        topics::LIGHT_TOPICS[0].name(),
        topics::LIGHT_TOPICS[1].name(),
        topics::LIGHT_TOPICS[2].name(),
        topics::BUMPER.name(),
        topics::SENSOR_FRAME.name(),
        topics::ODOM.name(),
        topics::CLOCK.name(),
        topics::TRIAL_STATUS.name(),
        topics::TF.name(),
    ];
    if done {
        &ALL[8..]
    } else {
        &ALL
    }
}

/// The live view's topics that a run does not send every step, in the order [`emit_sim`]
/// writes them after [`sim_topics`]: `tf_static` at the run's first observation,
/// `arena_markers` and `path` when `snn_arena::live_view::live_view_due`.
pub const LIVE_VIEW_TOPICS: [&str; 3] = [
    topics::TF_STATIC.name(),
    topics::ARENA_MARKERS.name(),
    topics::PATH.name(),
];

/// The controller's topics of one answer, in the order [`emit_controller`] writes them.
pub const CONTROLLER_TOPICS: [&str; 3] = [
    topics::WHEEL_CMD.name(),
    topics::CMD_VEL.name(),
    topics::NETWORK_ACTIVITY.name(),
];

/// Writes the simulator's messages of one observation in [`sim_topics`] order (`done`: the
/// run's final observation, without sensor topics), then the live view's others that are
/// due, in [`LIVE_VIEW_TOPICS`] order.
pub fn emit_sim(
    sink: &mut dyn MessageSink,
    m: SimMessages,
    live: LiveMessages,
    t: u64,
    done: bool,
) -> Result<(), EvolverError> {
    let [ps0, ps2, ps5] = m.ps;
    let [ls0, ls2, ls5] = m.ls;
    let all: [AnyMessage; 12] = [
        ps0.into(),
        ps2.into(),
        ps5.into(),
        ls0.into(),
        ls2.into(),
        ls5.into(),
        m.bumper.into(),
        m.sensor_frame.into(),
        m.odom.into(),
        m.clock.into(),
        m.trial_status.into(),
        live.tf.into(),
    ];
    let names = sim_topics(done);
    for (name, msg) in names.iter().zip(all.into_iter().skip(12 - names.len())) {
        sink.message(name, t, msg)?;
    }
    let due = [
        live.tf_static.map(AnyMessage::from),
        live.markers.map(AnyMessage::from),
        live.path.map(AnyMessage::from),
    ];
    for (name, msg) in LIVE_VIEW_TOPICS.iter().zip(due) {
        if let Some(msg) = msg {
            sink.message(name, t, msg)?;
        }
    }
    Ok(())
}

/// Writes the controller's messages of one answer in [`CONTROLLER_TOPICS`] order.
pub fn emit_controller(
    sink: &mut dyn MessageSink,
    m: ControllerMessages,
    t: u64,
) -> Result<(), EvolverError> {
    let all: [AnyMessage; 3] = [
        m.wheel_cmd.into(),
        m.cmd_vel.into(),
        m.network_activity.into(),
    ];
    for (name, msg) in CONTROLLER_TOPICS.iter().zip(all) {
        sink.message(name, t, msg)?;
    }
    Ok(())
}

pub(super) fn mismatch(what: String) -> EvolverError {
    EvolverError::Mismatch { what }
}

/// One finished run as the messages placed it in time.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSpan {
    /// The run's result.
    pub result: RunResult,
    /// Log time of its first observation, ns.
    pub start_ns: u64,
}

/// The run a recording was stopped in: what of it the messages hold.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PartialRun {
    /// Run index.
    pub run: u32,
    /// Its trial seed.
    pub seed: u64,
    /// Robot steps recorded (answered observations).
    pub steps: u64,
    /// Log time of its first observation, ns.
    pub start_ns: u64,
}

/// An [`Observer`] that emits the nodes' messages into a [`MessageSink`] (see module docs).
pub struct TrialMessages<S: MessageSink> {
    sink: S,
    /// The arena reading the runs are made under (for the live view's markers).
    arena: ArenaReading,
    /// The live view of the run under way.
    live: Option<LiveView>,
    /// The trial id (= run index) of the run under way.
    trial_id: Option<u32>,
    next_start_ns: u64,
    start_ns: u64,
    runs: Vec<RunSpan>,
    current: Option<PartialRun>,
}

impl<S: MessageSink> TrialMessages<S> {
    /// Emits into `sink` the messages of runs made under `arena`; the first run starts at
    /// sim time 0.
    pub fn new(sink: S, arena: ArenaReading) -> Self {
        TrialMessages {
            sink,
            arena,
            live: None,
            trial_id: None,
            next_start_ns: 0,
            start_ns: 0,
            runs: Vec::new(),
            current: None,
        }
    }
    /// The run started and not yet ended, if any (a recording stopped inside it).
    pub fn current_run(&self) -> Option<&PartialRun> {
        self.current.as_ref()
    }
    /// The runs finished so far.
    pub fn runs(&self) -> &[RunSpan] {
        &self.runs
    }
    /// The sink, e.g. to finish it.
    pub fn into_parts(self) -> (S, Vec<RunSpan>) {
        (self.sink, self.runs)
    }
    fn publish_observation(
        &mut self,
        obs: &Observation,
        status: &TrialProgress,
    ) -> Result<(), EvolverError> {
        let Some(id) = self.trial_id else {
            return Err(mismatch("a step came before run_start".into()));
        };
        let Some(live) = self.live.as_mut() else {
            return Err(mismatch("a step came before run_start".into()));
        };
        let stamp = obs.step * ROBOT_STEP_NS;
        let m = sensor_messages(obs, status, id, stamp);
        let view = live.observe(obs, status, stamp);
        emit_sim(&mut self.sink, m, view, self.start_ns + stamp, status.done)
    }
}

impl<S: MessageSink> Observer for TrialMessages<S> {
    fn run_start(
        &mut self,
        start: &RunStart,
        first: &Observation,
        status: &TrialProgress,
    ) -> Result<(), EvolverError> {
        self.start_ns = self.next_start_ns;
        self.trial_id = Some(start.run);
        self.live = Some(LiveView::start(start.task, &self.arena, start.run));
        self.current = Some(PartialRun {
            run: start.run,
            seed: start.seed,
            steps: 0,
            start_ns: self.start_ns,
        });
        self.publish_observation(first, status)
    }

    fn step(&mut self, r: &ObservedStep) -> Result<(), EvolverError> {
        if self.trial_id != Some(r.run) {
            return Err(mismatch(format!(
                "run {} step {}: a step outside its run",
                r.run, r.step
            )));
        }
        let stamp = r.step * ROBOT_STEP_NS;
        let wheels = (r.wheels.left, r.wheels.right);
        emit_controller(
            &mut self.sink,
            controller_messages(&r.report, r.step, wheels, stamp),
            self.start_ns + stamp,
        )?;
        if let Some(c) = &mut self.current {
            c.steps = r.step + 1;
        }
        self.publish_observation(&r.observation, &r.status)
    }

    fn run_end(&mut self, result: &RunResult) -> Result<(), EvolverError> {
        self.runs.push(RunSpan {
            result: result.clone(),
            start_ns: self.start_ns,
        });
        self.next_start_ns = self.start_ns + (result.steps + 1) * ROBOT_STEP_NS;
        self.trial_id = None;
        self.live = None;
        self.current = None;
        Ok(())
    }
}
