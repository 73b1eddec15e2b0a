//! Recording a trial from the graph, as `ros2 bag record` would: a [`Tap`] subscribes to every
//! topic of a worker pair's namespace, the worker makes each run of the evaluation in
//! lock-step, and what arrives is written to a [`MessageSink`] (a bag).
//!
//! Each run is started with `trial_id` = its run index, as the in-process recorder numbers
//! runs ([`evolver_record::bag_recorder`] module docs), so a trial recorded here and the same trial
//! recorded in process hold the same messages (tests/tests/graph_record.rs checks it). What
//! the recorder does beyond writing what it receives, and why:
//! - **order**: DDS keeps each topic's order but not the order across topics, so a run's
//!   messages are buffered and written step by step in the simulator's, then the
//!   controller's topic order ([`evolver_record::bag_recorder::sim_topics`], [`evolver_record::bag_recorder::CONTROLLER_TOPICS`]);
//! - **log time**: a message's `header.stamp` (run time) plus the run's start on the bag's
//!   evaluation clock; `cmd_vel` (no header) takes the time of the `wheel_cmd` sent with it;
//! - **re-sends**: a lock-step frame whose answer is overdue is sent again and answered again
//!   from the controller's cache; such repeats (same step as the message before) are dropped,
//!   and the `cmd_vel` sent with a repeated `wheel_cmd` with it;
//! - **completeness**: a run is kept only when every topic holds exactly one message per
//!   step, each stamped with its step, and the live view's others ([`evolver_record::bag_recorder::LIVE_VIEW_TOPICS`]) one
//!   at each step their schedule names (a reliable keep-last-10 writer may still overwrite
//!   what a reader more than ten samples behind has not acknowledged); otherwise
//!   the run is made again. A run is a pure function of genome and seed, so the repeat
//!   yields the same messages;
//! - **a lost participant**: a recording process stopped and continued (SIGSTOP/SIGCONT,
//!   Ctrl-Z) loses its DDS participant (`graph_runtime::GraphNode::participant_lost`); the
//!   run under way then stalls and is made again, on a new participant with a new tap, as the
//!   nodes and the evolution's workers rebuild theirs (docs/model-notes/graph.md, "Faults").

use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use futures::StreamExt;
use snn_msgs::{AnyMessage, TrialStatus};
use snn_network::genome::Genome;

use super::runs::{run_error, BACKEND};
use super::tap::Tap;
use super::worker::{run_result, within, AttemptError, Worker};
use evolver::evaluation::{
    evaluate, Evaluation, NetworkStart, Plan, RunFailure, RunMade, RunMaker, RunOrder, RunPhases,
};
use evolver::observer::{RunResult, RunStart};
use evolver::reading::Reading;
use evolver::runner::ROBOT_STEP_NS;
use evolver::EvolverError;
use evolver_record::bag_recorder::{
    finish_bag, Completion, EvaluationBag, EvaluationInfo, MessageSink, RunSpan,
};
use evolver_record::rerun::{in_bag, stop_reason, RecordedBag, RecordingStop, Rerun};

mod capture;
use capture::{Capture, RunMessages};

/// How long a new tap waits for a publisher of every topic of a reachable pair.
const TAP_MATCH: Duration = Duration::from_secs(15);

/// How long to wait, after the final status, for the rest of a run's messages.
const SETTLE_AFTER_DONE: Duration = Duration::from_secs(2);

impl Worker {
    /// One attempt at recording run `start` under `reading`: drain, start the trial as
    /// `trial_id` = run index (with set_genome unless `genome_json` is `None`, a retest
    /// going on with the network's state), collect until the final status and every
    /// message of the run are in.
    async fn record_attempt(
        &self,
        tap: &Tap,
        genome_json: Option<&str>,
        genome: &Genome,
        start: &RunStart,
        phases: RunPhases,
        reading: &Reading,
    ) -> Result<(RunResult, RunMessages), AttemptError> {
        tap.drain();
        let trial_id = start.run;
        let mut incoming = tap.messages();
        self.begin(genome_json, genome, start, phases, None, trial_id, reading)
            .await?;
        let mut capture = Capture::default();
        let mut last: Option<TrialStatus> = None;
        let mut phase2_from = None;
        let mut last_seen = Instant::now();
        loop {
            let limit = if last.is_some() {
                SETTLE_AFTER_DONE
            } else {
                self.timeouts().stall
            };
            let left = limit.saturating_sub(last_seen.elapsed());
            let next = within(left, "the messages of the recorded run", incoming.next()).await;
            let (topic, msg) = match next {
                Ok(Some(m)) => m,
                Ok(None) | Err(_) => {
                    let Some(s) = &last else {
                        return Err(AttemptError::Incomplete {
                            what: "no final status".into(),
                        });
                    };
                    let silent = capture.silent_topics();
                    if !silent.is_empty() {
                        return Err(AttemptError::Silent {
                            topics: silent.join(", "),
                        });
                    }
                    return Err(AttemptError::Incomplete {
                        what: capture.assemble(s.step, trial_id).err().unwrap_or_default(),
                    });
                }
            };
            last_seen = Instant::now();
            if let AnyMessage::TrialStatus(s) = &msg {
                if s.phase == 2 && phase2_from.is_none() {
                    phase2_from = Some(s.step);
                }
                if s.done {
                    last = Some(s.clone());
                }
            }
            capture.push(topic, msg);
            if let Some(s) = last.as_ref().filter(|s| capture.may_be_complete(s.step)) {
                if let Ok(messages) = capture.assemble(s.step, trial_id) {
                    let result = run_result(start, phases, s, phase2_from).ok_or(
                        AttemptError::Incomplete {
                            what: "no phase-switch status".into(),
                        },
                    )?;
                    return Ok((result, messages));
                }
            }
        }
    }

    /// A tap on this worker's participant, every topic matched with a publisher. The pair is
    /// reachable (its services answered), so its publishers are known within a second or
    /// two; a topic without one is a sim started with `--topics frame`.
    fn open_tap(&mut self) -> Result<Tap, AttemptError> {
        let tap = Tap::subscribe(self.graph_node_mut()).map_err(|e| AttemptError::Dds {
            what: "a tap",
            reason: e.to_string(),
        })?;
        let publishers = self.timeouts().reachable.min(TAP_MATCH);
        smol::block_on(tap.matched(self.graph_node().node(), publishers))?;
        Ok(tap)
    }

    /// Records the evaluation of `genome` (task, experiment seed, individual, reading as
    /// the plan says; in full) from the graph into `sink`, one run after another, each made
    /// again until it is complete (the seam's retry policy, up to the worker's attempts; a
    /// retest under `retests=kept-state` that fails ends the recording, since the bag holds
    /// the runs before it). Returns the evaluation and each run's place on the bag's clock.
    /// With `stop` set, no further run is started; the runs done so far are kept and the
    /// error says so.
    pub fn evaluate_tapped(
        &mut self,
        genome: &Genome,
        plan: &Plan,
        sink: &mut dyn MessageSink,
        stop: Option<&AtomicBool>,
    ) -> Result<(Evaluation, Vec<RunSpan>), RecordStop> {
        let failed = |error| RecordStop::Failed {
            error,
            runs: Vec::new(),
        };
        let individual = plan.individual;
        genome
            .validate(plan.reading.network.sites)
            .map_err(|source| failed(EvolverError::Genome { individual, source }))?;
        let backend = |message: String| EvolverError::Backend {
            backend: BACKEND,
            individual,
            message,
        };
        let tap = self
            .open_tap()
            .map_err(|e| failed(backend(e.to_string())))?;
        // The controller builds the network under the evaluation's device draws.
        let reading = plan.reading_with_devices();
        let mut runs = RecordingRuns {
            worker: self,
            tap,
            genome,
            genome_json: genome.to_json(),
            reading: &reading,
            sink,
            stop,
            spans: Vec::new(),
        };
        let evaluation = evaluate(&plan.with_cutoff(None), &mut runs);
        let spans = runs.spans;
        match evaluation {
            Ok(e) => Ok((e, spans)),
            Err(EvolverError::Stopped { .. }) => Err(RecordStop::Stopped { runs: spans }),
            Err(error) => Err(RecordStop::Failed { error, runs: spans }),
        }
    }
}

/// The runs of one recording: each made by the worker and captured through the tap, then
/// written to the sink on the bag's evaluation clock.
struct RecordingRuns<'a> {
    worker: &'a mut Worker,
    /// On the worker's participant: closed and opened again when that is replaced.
    tap: Tap,
    genome: &'a Genome,
    genome_json: String,
    reading: &'a Reading,
    sink: &'a mut dyn MessageSink,
    stop: Option<&'a AtomicBool>,
    spans: Vec<RunSpan>,
}

impl RecordingRuns<'_> {
    /// If the worker's participant has stopped (this process was stopped and continued:
    /// `GraphNode::participant_lost`), the tap closed, the participant replaced
    /// ([`Worker::renew_if_lost`]), the pair awaited on the new one and a new tap opened on
    /// it, as the nodes and the evolution's workers do; the runs written so far stay in the
    /// sink. A no-op while it runs.
    fn renew_if_lost(&mut self) -> Result<(), AttemptError> {
        if self.worker.graph_node().participant_lost().is_none() {
            return Ok(());
        }
        // the tap's subscriptions before the participant they are on
        self.tap.close();
        self.worker.renew_if_lost()?;
        smol::block_on(self.worker.reachable())?;
        self.tap = self.worker.open_tap()?;
        Ok(())
    }

    /// Writes a complete run's messages to the sink after the runs before it.
    fn write(&mut self, result: &RunResult, messages: RunMessages) -> Result<(), EvolverError> {
        let start_ns = self
            .spans
            .last()
            .map_or(0, |s| s.start_ns + (s.result.steps + 1) * ROBOT_STEP_NS);
        for (k, step) in messages.sim.into_iter().enumerate() {
            let t = start_ns + k as u64 * ROBOT_STEP_NS;
            for (topic, m) in step {
                self.sink.message(topic, t, m)?;
            }
            if let Some(answer) = messages.controller.get(k) {
                for (topic, m) in answer.iter().cloned() {
                    self.sink.message(topic, t, m)?;
                }
            }
        }
        self.spans.push(RunSpan {
            result: result.clone(),
            start_ns,
        });
        Ok(())
    }
}

impl RunMaker for RecordingRuns<'_> {
    fn make(&mut self, order: &RunOrder<'_>) -> Result<RunMade, RunFailure> {
        if self.stop.is_some_and(|s| s.load(Ordering::SeqCst)) {
            return Err(EvolverError::Stopped { what: "recording" }.into());
        }
        self.renew_if_lost()
            .map_err(|e| run_error(self.worker.namespace(), order, e))?;
        let load = (order.network == NetworkStart::Fresh).then_some(self.genome_json.as_str());
        let attempt = self.worker.record_attempt(
            &self.tap,
            load,
            self.genome,
            &order.start,
            order.phases,
            self.reading,
        );
        let (result, messages) =
            smol::block_on(attempt).map_err(|e| run_error(self.worker.namespace(), order, e))?;
        self.write(&result, messages)?;
        Ok(result.into())
    }

    fn attempts(&self) -> u32 {
        self.worker.timeouts().attempts
    }

    fn recover(
        &mut self,
        failure: &EvolverError,
        order: &RunOrder<'_>,
    ) -> Result<(), EvolverError> {
        tracing::warn!(worker = %self.worker.namespace(), run = order.start.run, error = %evolver::error::Chain(failure),
            "recorded run incomplete: making it again");
        self.worker.reruns += 1;
        self.renew_if_lost()
            .map_err(|e| run_error(self.worker.namespace(), order, e).error)?;
        let reachable = self.worker.timeouts().reachable;
        smol::block_on(self.tap.matched(self.worker.graph_node().node(), reachable))
            .map_err(|e| run_error(self.worker.namespace(), order, e).error)
    }

    /// A bag cannot take back the runs written: a failed kept-state retest ends it.
    fn restart(&mut self, failure: EvolverError) -> Result<(), EvolverError> {
        Err(failure)
    }
}

/// Why [`Worker::evaluate_tapped`] ended early, with the runs recorded before it did.
#[derive(Debug)]
pub enum RecordStop {
    /// The stop flag was set between runs.
    Stopped {
        /// The runs recorded.
        runs: Vec<RunSpan>,
    },
    /// A run could not be recorded, or the sink failed.
    Failed {
        /// What went wrong.
        error: EvolverError,
        /// The runs recorded before.
        runs: Vec<RunSpan>,
    },
}

/// Records the evaluation `info` describes from `worker`'s pair into the bag folder `dir`
/// (topics under the worker's namespace; written as `<dir>.partial/` until finished, with the
/// same metadata and attachment as an in-process bag; `info.source` gets "(from the graph,
/// NAMESPACE)" appended). When `stop`'s flag is set between runs, the bag is finished with
/// the runs recorded so far, marked incomplete, and [`EvolverError::BagStopped`] says so. A
/// failed run leaves only `<dir>.partial/`.
pub fn record_bag(
    worker: &mut Worker,
    dir: &Path,
    mut info: EvaluationInfo,
    stop: Option<&dyn RecordingStop>,
) -> Result<RecordedBag, EvolverError> {
    info.source = format!("{} (from the graph, {})", info.source, worker.namespace());
    let about = |action| move |e| in_bag(action, dir, e);
    let mut bag =
        EvaluationBag::start(dir, worker.namespace(), &info).map_err(about("cannot start"))?;
    let plan = Plan::new(info.task, info.experiment_seed, info.individual).under(&info.reading);
    let recorded = worker.evaluate_tapped(
        &info.genome,
        &plan,
        &mut bag,
        stop.map(|s| s.flag().as_ref()),
    );
    let reason = || stop_reason(stop).to_string();
    let (evaluation, runs, completion) = match recorded {
        Ok((evaluation, runs)) => (Some(evaluation), runs, Completion::Complete),
        Err(RecordStop::Stopped { runs }) => (
            None,
            runs,
            Completion::Stopped {
                reason: reason(),
                partial: None,
            },
        ),
        Err(RecordStop::Failed { error, .. }) => return Err(in_bag("while recording", dir, error)),
    };
    let summary =
        finish_bag(bag, &info, &runs, &[], &completion).map_err(about("cannot finish"))?;
    match evaluation {
        Some(evaluation) => Ok(RecordedBag {
            evaluation,
            message_count: summary.message_count,
        }),
        None => Err(EvolverError::BagStopped {
            reason: reason(),
            dir: summary.dir,
            messages: summary.message_count,
        }),
    }
}

/// A worker pair as a backend that `evolve --record` re-runs evaluations on.
impl Rerun for Worker {
    fn record_bag(
        &mut self,
        info: EvaluationInfo,
        dir: &Path,
        stop: Option<&dyn RecordingStop>,
    ) -> Result<RecordedBag, EvolverError> {
        record_bag(self, dir, info, stop)
    }
    fn evolve_source(&self, mode: &str) -> String {
        format!("evolver_node evolve --backend graph --record {mode}")
    }
    fn describe(&self) -> String {
        format!("Graph({})", self.namespace())
    }
}

#[cfg(test)]
mod tests;
