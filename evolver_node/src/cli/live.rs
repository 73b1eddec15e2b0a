//! `evolve --live [HOST:]PORT`: the evolution's best controller so far, re-run in this process
//! at robot speed (64 ms of sim time a step, in real time) beside the GA, streamed to Foxglove
//! through the same sink as `arena_sim_node --foxglove` (`graph_runtime::foxglove`).
//!
//! The re-run is the trial the GA made: an evaluation is a pure function of (genome, task,
//! experiment seed, individual id) (MODEL.md §10), so the live view re-runs the best's own
//! evaluation with [`evaluate_in_process`] and turns it into the nodes' messages with the bag
//! recorder's [`TrialMessages`]: the topics, schemas and CDR bytes of a bag recorded with
//! `--record improvements` (every topic of the table under `/`). The GA never waits for it and
//! never sees it: it runs on its own thread and only reads a copy of the best genome, so the
//! evolution's results are the same with and without `--live`.
//!
//! **Switching.** After generation 0 and after every step, [`LiveView::offer`] hands over the
//! best individual when the best-so-far improved (as `--record improvements` records one: an
//! individual that only ties the best is not a new best). The player finishes the run
//! (trial) under way and starts the new best's evaluation at the next run start (also when
//! the new best came while the player was setting up the old one's evaluation, before its
//! first run); without a new best it plays the same evaluation again. **Time**: each
//! evaluation's messages keep the bag's log times, shifted so that the stream's message times
//! only grow (the next evaluation starts one step after the last message); the stamps inside
//! the messages are the bag's (sim time from each run's start). `--live-rate` divides the
//! times as `replay --rate` does. **Log**: each handover (`live: best individual ID
//! (generation G)`) and each run start (`live: individual ID run R starts`) is written to
//! stderr under the player's lock, so the log orders them as they happened. **End**: when the
//! GA is done ([`LiveView::finish`]) with a client connected, the run under way plays to its
//! end and the sink drains ([`DRAIN`]), then the process exits; with none, it exits at once.

use std::collections::HashMap;
use std::net::SocketAddr;
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::thread::JoinHandle;
use std::time::Duration;

use anyhow::{bail, Context as _};
use evolver::evaluation::Plan;
use evolver::evaluator::Evaluator;
use evolver::ga::{better, Ga, GaConfig};
use evolver::observer::{ObservedStep, Observer, RunResult, RunStart};
use evolver::reading::Reading;
use evolver::runner::{evaluate_in_process, ROBOT_STEP_NS};
use evolver::EvolverError;
use evolver_graph::play::Pacer;
use evolver_record::bag_recorder::{MessageSink, TrialMessages};
use graph_runtime::foxglove::{FoxgloveAddress, FoxgloveError, FoxgloveSink, SinkChannel, DRAIN};
use snn_arena::{Observation, Task, TrialProgress};
use snn_msgs::topics::{visit_topics, TableMessage, Topic, TopicVisitor};
use snn_msgs::AnyMessage;
use snn_network::genome::Genome;

/// `--live [HOST:]PORT` and `--live-remote`.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct LiveArgs {
    /// Watch the evolution in Foxglove: the best controller so far, re-run in this process at
    /// robot speed (64 ms a step, real time) beside the GA, served on ws://HOST:PORT with the
    /// bags' topics, schemas and CDR bytes (tf, tf_static, arena_markers, path, sensors,
    /// cmd_vel, ...). A new best is shown from its next trial start; the results are the
    /// same as without --live. HOST defaults to 127.0.0.1; a host that is not a loopback
    /// address is refused unless --live-remote is given too (no authentication). Port 0
    /// takes a free one (printed). When the GA ends with a viewer connected, the trial under
    /// way plays to its end first.
    #[arg(long, value_name = "[HOST:]PORT", value_parser = live_address)]
    pub live: Option<FoxgloveAddress>,
    /// With --live: allow a HOST that is not a loopback address (anyone who reaches it sees
    /// the messages).
    #[arg(long, requires = "live")]
    pub live_remote: bool,
    /// With --live: before generation 0, wait at most this many seconds for a viewer to
    /// subscribe (then 0.5 s more for its other subscriptions), so that it sees the evolution
    /// from its start. The results are the same either way.
    #[arg(long, value_name = "SECONDS", default_value_t = 0.0, requires = "live",
          value_parser = graph_runtime::cli::seconds_non_negative)]
    pub live_wait: f64,
    /// With --live: play the re-run this many times faster than robot speed (2: twice as
    /// fast, 0.5: half). The results are the same at any rate.
    #[arg(long, value_name = "RATE", default_value_t = 1.0, requires = "live",
          value_parser = live_rate)]
    pub live_rate: f64,
}

/// A validated `--live`: where to serve, and how long to wait for a viewer first.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LiveConfig {
    /// The sink's address.
    pub addr: SocketAddr,
    /// `--live-wait`.
    pub wait: Duration,
    /// `--live-rate`.
    pub rate: f64,
}

/// How long [`LiveView::start`] waits after the first subscription, so that a viewer's other
/// subscriptions (sent together) are in place.
const SETTLE: Duration = Duration::from_millis(500);

fn live_rate(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(r) if r.is_finite() && r > 0.0 => Ok(r),
        _ => Err(format!(
            "wants a positive number (e.g. 2 or 0.5), not {text:?}"
        )),
    }
}

fn live_address(text: &str) -> Result<FoxgloveAddress, String> {
    text.parse()
        .map_err(|_| format!("wants [HOST:]PORT (e.g. 8765 or 127.0.0.1:8765), not {text:?}"))
}

impl LiveArgs {
    /// The live view's settings, if `--live` was given (its address checked for loopback).
    pub fn config(&self) -> anyhow::Result<Option<LiveConfig>> {
        let Some(a) = &self.live else {
            return Ok(None);
        };
        let wait = Duration::from_secs_f64(self.live_wait);
        let rate = self.live_rate;
        match a.resolve(self.live_remote) {
            Ok(addr) => Ok(Some(LiveConfig { addr, wait, rate })),
            Err(FoxgloveError::NotLoopback { host, addr }) => bail!(
                "--live {host}: {addr} is not a loopback address, and the live view has no \
                 authentication; give --live-remote as well to serve it there"
            ),
            Err(e) => Err(e).context("--live"),
        }
    }
}

/// The individual the live view plays.
struct Best {
    genome: Genome,
    individual: u64,
}

/// What the GA's thread tells the player.
#[derive(Default)]
struct State {
    best: Option<Arc<Best>>,
    /// Counts the bests handed over.
    version: u64,
    /// The GA is done: finish the run under way, then stop.
    ending: bool,
    /// Stop at the next step.
    stop_now: bool,
}

#[derive(Default)]
struct Shared {
    state: Mutex<State>,
    changed: Condvar,
}

impl Shared {
    fn lock(&self) -> MutexGuard<'_, State> {
        self.state.lock().unwrap_or_else(|e| e.into_inner())
    }
}

/// The running live view (module docs). Dropping it stops the player at its next step.
pub struct LiveView {
    shared: Arc<Shared>,
    thread: Option<JoinHandle<Result<(), EvolverError>>>,
    /// The fitness of the best handed over last.
    offered: Option<f64>,
    task: Task,
    // last: the player's channels belong to it
    sink: FoxgloveSink,
}

impl LiveView {
    /// Starts the sink on `config.addr` with a channel for every topic of the table, waits for
    /// a viewer as `config.wait` says, and starts the player for the GA `ga` (which waits for
    /// its first best).
    pub fn start(config: LiveConfig, ga: &GaConfig) -> anyhow::Result<LiveView> {
        // the sink's crate logs what it drops (`RUST_LOG`)
        graph_runtime::init_logging(None);
        let sink =
            FoxgloveSink::start_at_rate(config.addr, "evolver_node evolve --live", config.rate)?;
        eprintln!("foxglove: serving on ws://{}", sink.address());
        let mut channels = Channels {
            sink: &sink,
            by_topic: HashMap::new(),
        };
        visit_topics(&mut channels)?;
        let by_topic = channels.by_topic;
        if !config.wait.is_zero() {
            if sink.wait_for_subscriber(Some(config.wait)) {
                std::thread::sleep(SETTLE);
                eprintln!("live: a viewer subscribed");
            } else {
                eprintln!("live: no viewer within {:?}; the GA starts", config.wait);
            }
        }
        let shared = Arc::new(Shared::default());
        let player = Player {
            shared: shared.clone(),
            channels: by_topic,
            task: ga.task,
            seed: ga.seed,
            reading: ga.reading,
            rate: config.rate,
        };
        let thread = std::thread::Builder::new()
            .name("live-view".into())
            .spawn(move || player.run())
            .context("starting the live view")?;
        Ok(LiveView {
            shared,
            thread: Some(thread),
            offered: None,
            task: ga.task,
            sink,
        })
    }

    /// Hands the GA's best individual to the player when the best-so-far improved (the rule
    /// by which `--record improvements` records a bag: a new individual of the same fitness
    /// is not handed over). Logged, under the player's lock, as
    /// `live: best individual ID (generation G)`.
    pub fn offer<E: Evaluator>(&mut self, ga: &Ga<E>) {
        let best = ga.best();
        let fitness = best.evaluation.fitness;
        if self.offered.is_some_and(|f| !better(self.task, fitness, f)) {
            return;
        }
        self.offered = Some(fitness);
        let mut state = self.shared.lock();
        eprintln!(
            "live: best individual {} (generation {})",
            best.id,
            ga.generation()
        );
        state.best = Some(Arc::new(Best {
            genome: best.genome.clone(),
            individual: best.id,
        }));
        state.version += 1;
        self.shared.changed.notify_all();
    }

    /// The GA is done: with a client connected, lets the run under way play to its end;
    /// then stops the player and the sink.
    pub fn finish(mut self) -> anyhow::Result<()> {
        let clients = self.sink.client_count();
        {
            let mut state = self.shared.lock();
            state.ending = true;
            state.stop_now = clients == 0;
        }
        self.shared.changed.notify_all();
        if clients > 0 {
            eprintln!("live: the evolution is done; the trial under way plays to its end");
        }
        let result = self.thread.take().map(JoinHandle::join);
        if clients > 0 {
            // the sink drops what its clients' queues still hold when it stops
            std::thread::sleep(DRAIN);
        }
        match result {
            Some(Ok(result)) => Ok(result?),
            Some(Err(_)) => bail!("the live view's player panicked"),
            None => Ok(()),
        }
    }
}

impl Drop for LiveView {
    fn drop(&mut self) {
        self.shared.lock().stop_now = true;
        self.shared.changed.notify_all();
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}

/// Makes a sink channel for every topic of the table, under `/`, as a bag names them.
struct Channels<'s> {
    sink: &'s FoxgloveSink,
    by_topic: HashMap<&'static str, SinkChannel>,
}

impl TopicVisitor for Channels<'_> {
    type Error = FoxgloveError;
    fn visit<T: TableMessage>(&mut self, topic: Topic<T>) -> Result<(), FoxgloveError> {
        let channel = self
            .sink
            .channel_for::<T>(&topic.resolve("/"), &topic.qos())?;
        self.by_topic.insert(topic.name(), channel);
        Ok(())
    }
}

/// The player's thread: re-runs the best's evaluation again and again (module docs).
struct Player {
    shared: Arc<Shared>,
    channels: HashMap<&'static str, SinkChannel>,
    task: Task,
    seed: u64,
    reading: Reading,
    rate: f64,
}

impl Player {
    fn run(self) -> Result<(), EvolverError> {
        let mut base = 0;
        loop {
            let (best, version) = {
                let mut state = self.shared.lock();
                while state.best.is_none() && !state.ending && !state.stop_now {
                    state = self
                        .shared
                        .changed
                        .wait(state)
                        .unwrap_or_else(|e| e.into_inner());
                }
                match &state.best {
                    Some(best) if !state.stop_now => (best.clone(), state.version),
                    _ => return Ok(()),
                }
            };
            let sink = LiveSink {
                channels: &self.channels,
                base,
                pacer: Pacer::start(base, self.rate).map_err(|e| live_error(e.to_string()))?,
                last: base,
            };
            let mut recorder = Switching {
                inner: TrialMessages::new(sink, self.reading.arena),
                shared: &self.shared,
                version,
                runs: 0,
            };
            let plan = Plan::new(self.task, self.seed, best.individual).under(&self.reading);
            let result = evaluate_in_process(&best.genome, &plan, &mut recorder);
            let played = recorder.runs > 0;
            let (sink, _) = recorder.inner.into_parts();
            base = sink.last + ROBOT_STEP_NS;
            match result {
                Ok(_) | Err(EvolverError::Stopped { .. }) => {}
                Err(e) => return Err(e),
            }
            // An evaluation stopped before its first run (a newer best came) played nothing:
            // the newer best's run plays even when the GA is done meanwhile.
            let state = self.shared.lock();
            if state.stop_now || (state.ending && played) {
                return Ok(());
            }
        }
    }
}

fn live_error(what: String) -> EvolverError {
    EvolverError::Record {
        recorder: "live view",
        path: None,
        source: std::io::Error::other(what),
    }
}

/// Sends each message to its topic's channel when its log time (shifted by `base`) is due.
struct LiveSink<'c> {
    channels: &'c HashMap<&'static str, SinkChannel>,
    base: u64,
    pacer: Pacer,
    /// The latest message time sent.
    last: u64,
}

impl MessageSink for LiveSink<'_> {
    fn message(
        &mut self,
        topic: &'static str,
        log_time_ns: u64,
        msg: AnyMessage,
    ) -> Result<(), EvolverError> {
        let time = self.base + log_time_ns;
        self.pacer.wait_for(time);
        self.last = self.last.max(time);
        if let Some(channel) = self.channels.get(topic) {
            channel
                .log_any(&msg, time)
                .map_err(|e| live_error(e.to_string()))?;
        }
        Ok(())
    }
}

/// [`TrialMessages`] that stops the evaluation at a run start once a new best was handed over
/// or the GA is done, and at any step once the view is stopped.
struct Switching<'s, 'c> {
    inner: TrialMessages<LiveSink<'c>>,
    shared: &'s Shared,
    version: u64,
    runs: u32,
}

fn stopped() -> EvolverError {
    EvolverError::Stopped { what: "live view" }
}

impl Observer for Switching<'_, '_> {
    fn run_start(
        &mut self,
        start: &RunStart,
        first: &Observation,
        status: &TrialProgress,
    ) -> Result<(), EvolverError> {
        {
            let state = self.shared.lock();
            // A best handed over after the player took this one stops even run 0: the player
            // reads the best, then sets the evaluation up, and a new best can come meanwhile.
            let switch = state.version != self.version || (self.runs > 0 && state.ending);
            if switch || state.stop_now {
                return Err(stopped());
            }
            // logged under the lock, so that the log orders run starts and handovers as
            // they happened
            eprintln!(
                "live: individual {} run {} starts",
                start.individual, start.run
            );
        }
        self.runs += 1;
        self.inner.run_start(start, first, status)
    }
    fn step(&mut self, record: &ObservedStep) -> Result<(), EvolverError> {
        if self.shared.lock().stop_now {
            return Err(stopped());
        }
        self.inner.step(record)
    }
    fn run_end(&mut self, result: &RunResult) -> Result<(), EvolverError> {
        self.inner.run_end(result)
    }
}

#[cfg(test)]
mod tests;
