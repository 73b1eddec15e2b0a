//! One worker of the graph backend: an `arena_sim` + `snn_controller` pair in one namespace,
//! driven through their services and the `trial_status` topic. A run is set_genome (which
//! also resets the network) → start_trial (lock-step) → `trial_status` until `done`.
//!
//! Readings: the (low, low) mapping travels in `SetGenome.low_low`, the network's options
//! (§3.1, §3.5) in `SetGenome.reading`, the arena's in `StartTrial.reading`. A T-maze retest under `retests=kept-state` skips set_genome, so the
//! controller's network goes on from where the previous run left it (a new trial id starts
//! a fresh wheel mapping there, as a new run does in process).
//!
//! Recovery: when a run stalls (no status of the trial for `stall` — a controller was killed,
//! say), the evaluation seam's retry policy has the worker wait for the pair to be reachable
//! again (a restarted process) and make the same run again from the start
//! ([`crate::runs::WorkerRuns`]): same genome, same seed ⇒ the same result as an undisturbed
//! run.

use std::time::{Duration, Instant};

use futures::{FutureExt, StreamExt};
use graph_runtime::service::{call_idempotent, CallError, Resend};
use graph_runtime::{GraphNode, GraphOptions};
use ros2_client::{Client, Subscription};
use snn_msgs::{
    topics, SetGenomeRequest, SetGenomeResponse, StartTrialRequest, StartTrialResponse,
    TrialStatus, TRIAL_CUT_FRAME,
};
use snn_network::genome::{Genome, MAX_GENOME_JSON_BYTES};

use evolver::evaluation::RunPhases;
use evolver::observer::{RunResult, RunStart};
use evolver::reading::Reading;
pub use evolver_record::run_status::run_result;

mod error;
pub use error::{AttemptError, ConnectError};

/// Timeouts of a worker.
#[derive(Debug, Clone, Copy)]
pub struct Timeouts {
    /// Waiting for the pair's services at start and after a failure.
    pub reachable: Duration,
    /// One service call.
    pub call: Duration,
    /// No `trial_status` of the running trial for this long ⇒ the run failed (the first
    /// attempt of a run; attempt k of an evolution's run waits k times as long:
    /// [`Timeouts::stall_of_attempt`]).
    pub stall: Duration,
    /// Attempts of one run before the evaluation fails.
    pub attempts: u32,
}

impl Timeouts {
    /// The stall limit of attempt `attempt` (1 for the first) of a run: `attempt` × `stall`.
    /// A pair that is only slow (a loaded machine, a burst of loss) gets longer each time
    /// instead of the same limit five times over; a killed node still costs one `stall`.
    pub fn stall_of_attempt(&self, attempt: u32) -> Duration {
        self.stall.saturating_mul(attempt.max(1))
    }
}

impl Default for Timeouts {
    fn default() -> Self {
        Timeouts {
            reachable: Duration::from_secs(60),
            call: Duration::from_secs(2),
            stall: Duration::from_secs(3),
            attempts: 5,
        }
    }
}

/// How a run over the graph ended: its result (an unfinished run's when it was cut), the
/// phase it ended in, and the run's fitness bound if the simulator stopped it at its cutoff.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct TrialEnd {
    pub(crate) result: RunResult,
    pub(crate) phase: u8,
    pub(crate) cut: Option<f64>,
}

// Field order is drop order: endpoints before the node that owns their participant.
/// A worker pair's client side.
pub struct Worker {
    set_genome: Client<SetGenomeRequest, SetGenomeResponse>,
    start_trial: Client<StartTrialRequest, StartTrialResponse>,
    status: Subscription<TrialStatus>,
    namespace: String,
    timeouts: Timeouts,
    next_trial_id: u32,
    /// Runs that had to be made again (a stalled or unreachable pair).
    pub reruns: u64,
    node: GraphNode,
    /// The options the node was started with (a new participant is started with them).
    opts: GraphOptions,
}

pub(crate) async fn within<T>(
    limit: Duration,
    what: &'static str,
    fut: impl std::future::Future<Output = T>,
) -> Result<T, AttemptError> {
    futures::select! {
        v = fut.fuse() => Ok(v),
        _ = FutureExt::fuse(smol::Timer::after(limit)) => Err(AttemptError::Timeout { what, seconds: limit.as_secs_f64() }),
    }
}

/// How often a wait for a match is made afresh (see [`settle`]).
const RECHECK: Duration = Duration::from_millis(250);

/// Waits until `wait()` resolves, making the wait afresh every [`RECHECK`] until `deadline`.
///
/// ros2-client's `wait_for_service` / `wait_for_publisher` look at the match table once, then
/// only re-check it when a graph event arrives on a channel of 8 that drops what does not fit.
/// When a burst of discovery events (every endpoint of two new nodes) comes while the waiting
/// thread is not scheduled, the one event that mattered can be dropped and the wait never
/// ends, although the match exists: that was the 60 s "worker pair" flake of the lock-step
/// test. A fresh wait reads the table again, so a missed event costs at most [`RECHECK`].
pub(crate) async fn settle<F: std::future::Future<Output = ()>>(
    deadline: Instant,
    limit: Duration,
    what: &'static str,
    wait: impl Fn() -> F,
) -> Result<(), AttemptError> {
    loop {
        let left = deadline.saturating_duration_since(Instant::now());
        if left.is_zero() {
            return Err(AttemptError::Timeout {
                what,
                seconds: limit.as_secs_f64(),
            });
        }
        if within(left.min(RECHECK), what, wait()).await.is_ok() {
            return Ok(());
        }
    }
}

/// A worker's node and endpoints on a new participant.
#[allow(clippy::type_complexity)]
fn endpoints(
    opts: &GraphOptions,
) -> Result<
    (
        GraphNode,
        Client<SetGenomeRequest, SetGenomeResponse>,
        Client<StartTrialRequest, StartTrialResponse>,
        Subscription<TrialStatus>,
    ),
    graph_runtime::GraphError,
> {
    let mut node = GraphNode::start(opts)?;
    let set_genome = node.client_of(&topics::SET_GENOME)?;
    let start_trial = node.client_of(&topics::START_TRIAL)?;
    let status = node.subscribe_to(&topics::TRIAL_STATUS)?;
    Ok((node, set_genome, start_trial, status))
}

impl Worker {
    /// The client side of the pair in `namespace` (node `evolver` there), its services found.
    pub fn connect(
        base: &GraphOptions,
        namespace: &str,
        timeouts: Timeouts,
    ) -> Result<Worker, ConnectError> {
        let start_error = |e: graph_runtime::GraphError| ConnectError::Start {
            namespace: namespace.to_owned(),
            reason: e.to_string(),
        };
        let opts = base.clone().with_namespace(namespace);
        let (node, set_genome, start_trial, status) = endpoints(&opts).map_err(start_error)?;
        let worker = Worker {
            set_genome,
            start_trial,
            status,
            namespace: namespace.to_owned(),
            timeouts,
            next_trial_id: 0,
            reruns: 0,
            node,
            opts,
        };
        smol::block_on(worker.reachable()).map_err(|source| ConnectError::Unreachable {
            namespace: namespace.to_owned(),
            source,
        })?;
        Ok(worker)
    }

    /// If this side's DDS participant has stopped (rustdds ends its loops after the process
    /// was stopped and continued: [`GraphNode::participant_lost`]), a new one with the same
    /// endpoints; the trial ids and counts go on. A no-op while it runs.
    pub(crate) fn renew_if_lost(&mut self) -> Result<(), AttemptError> {
        let Some(thread) = self.node.participant_lost() else {
            return Ok(());
        };
        tracing::warn!(worker = %self.namespace, thread,
            "the evolver's DDS participant stopped (the process was stopped and continued?): \
             building a new one");
        let dds = |e: graph_runtime::GraphError| AttemptError::Dds {
            what: "a new participant",
            reason: e.to_string(),
        };
        let (node, set_genome, start_trial, status) = endpoints(&self.opts).map_err(dds)?;
        // endpoints before the node that owns their participant
        self.set_genome = set_genome;
        self.start_trial = start_trial;
        self.status = status;
        self.node = node;
        Ok(())
    }

    /// The worker's namespace.
    pub fn namespace(&self) -> &str {
        &self.namespace
    }

    /// The worker's timeouts.
    pub fn timeouts(&self) -> Timeouts {
        self.timeouts
    }

    pub(crate) fn graph_node(&self) -> &GraphNode {
        &self.node
    }

    pub(crate) fn graph_node_mut(&mut self) -> &mut GraphNode {
        &mut self.node
    }

    /// Waits until the pair's services and status publisher are matched (at most
    /// `reachable`).
    pub(crate) async fn reachable(&self) -> Result<(), AttemptError> {
        let (node, limit) = (self.node.node(), self.timeouts.reachable);
        let deadline = Instant::now() + limit;
        settle(deadline, limit, "set_genome service", || {
            self.set_genome.wait_for_service(node)
        })
        .await?;
        settle(deadline, limit, "start_trial service", || {
            self.start_trial.wait_for_service(node)
        })
        .await?;
        settle(deadline, limit, "trial_status publisher", || {
            self.status.wait_for_publisher(node)
        })
        .await?;
        Ok(())
    }

    /// Starts run `start` of `genome` as trial `trial_id` under `reading`: set_genome for
    /// trial `trial_id` (which also resets the network; skipped when `genome_json` is `None`,
    /// the network going on as it is: the controller takes the next trial id after the one
    /// it was loaded for), then start_trial in lock-step, stopped at the run's `cutoff`
    /// threshold if one is given.
    #[allow(clippy::too_many_arguments)]
    pub(crate) async fn begin(
        &self,
        genome_json: Option<&str>,
        genome: &Genome,
        start: &RunStart,
        phases: RunPhases,
        cutoff: Option<f64>,
        trial_id: u32,
        reading: &Reading,
    ) -> Result<(), AttemptError> {
        if let Some(json) = genome_json {
            self.load(json, genome, trial_id, reading).await?;
        }
        self.start(start, phases, cutoff, trial_id, reading).await
    }

    /// set_genome with the reading's (low, low) mapping and network options, for trial
    /// `trial_id`: the controller steps only that trial's frames (and the retests' that go on
    /// from it), so a frame of an attempt given up before, whose start_trial the sim serves
    /// late, never steps the network loaded for this one (docs/model-notes/graph.md, "Trial
    /// identity").
    async fn load(
        &self,
        genome_json: &str,
        genome: &Genome,
        trial_id: u32,
        reading: &Reading,
    ) -> Result<(), AttemptError> {
        let call = self.timeouts.call;
        let req = SetGenomeRequest {
            genome_json: genome_json.to_owned(),
            synapse_type: genome.synapse.as_str().to_owned(),
            low_low: reading.low_low.to_string(),
            reading: reading.network.to_string(),
            for_trial: true,
            trial_id,
        };
        if req.genome_json.len() > MAX_GENOME_JSON_BYTES {
            return Err(AttemptError::Refused {
                service: "set_genome",
                message: format!(
                    "the genome JSON is {} bytes, over the {MAX_GENOME_JSON_BYTES} the controller accepts: not sent",
                    req.genome_json.len()
                ),
            });
        }
        // Sent again while unanswered: a reply written before the controller matched this
        // client's reply reader is lost for good (graph_runtime::service), and set_genome with
        // the same genome means the same twice.
        let resp = call_idempotent(&self.set_genome, "set_genome", &req, Resend::within(call))
            .await
            .map_err(|e| match e {
                CallError::Unanswered { .. } => AttemptError::Timeout {
                    what: "set_genome",
                    seconds: call.as_secs_f64(),
                },
                CallError::Dds { reason, .. } => AttemptError::Dds {
                    what: "set_genome",
                    reason,
                },
            })?;
        if !resp.accepted {
            return Err(AttemptError::Refused {
                service: "set_genome",
                message: resp.message,
            });
        }
        Ok(())
    }

    /// start_trial in lock-step with the reading's arena options, taking `phases`, with the
    /// run's `cutoff` threshold (`StartTrialRequest::cutoff`) if one is given.
    async fn start(
        &self,
        start: &RunStart,
        phases: RunPhases,
        cutoff: Option<f64>,
        trial_id: u32,
        reading: &Reading,
    ) -> Result<(), AttemptError> {
        let call = self.timeouts.call;
        let req = StartTrialRequest {
            task: start.task.as_str().into(),
            seed: start.seed,
            trial_id,
            mode: "lockstep".into(),
            reading: reading.arena.to_string(),
            phases: match phases {
                RunPhases::Whole => String::new(),
                other => other.name().to_owned(),
            },
            // Display is the shortest text that parses back to the same float64
            cutoff: cutoff.map(|x| x.to_string()).unwrap_or_default(),
        };
        let resp = within(
            call,
            "start_trial",
            self.start_trial.async_call_service(req),
        )
        .await?
        .map_err(|e| AttemptError::Dds {
            what: "start_trial",
            reason: format!("{e:?}"),
        })?;
        if !resp.accepted {
            return Err(AttemptError::Refused {
                service: "start_trial",
                message: resp.message,
            });
        }
        Ok(())
    }

    /// One attempt at run `start`: a new trial id, [`Worker::begin`], then `trial_status`
    /// until done (no status of the trial for `stall`: a timeout). With a `cutoff`
    /// threshold the simulator may end the trial early: its last status says so
    /// ([`TRIAL_CUT_FRAME`]) and [`TrialEnd::cut`] holds the run's bound there.
    #[allow(clippy::too_many_arguments)]
    pub(crate) async fn attempt(
        &mut self,
        genome_json: Option<&str>,
        genome: &Genome,
        start: &RunStart,
        phases: RunPhases,
        cutoff: Option<f64>,
        reading: &Reading,
        stall: Duration,
    ) -> Result<TrialEnd, AttemptError> {
        self.next_trial_id = self.next_trial_id.wrapping_add(1);
        let trial_id = self.next_trial_id;
        let mut statuses = Box::pin(self.status.async_stream());
        self.begin(
            genome_json,
            genome,
            start,
            phases,
            cutoff,
            trial_id,
            reading,
        )
        .await?;
        let mut phase2_from = None;
        let mut last_seen = Instant::now();
        loop {
            let left = stall.saturating_sub(last_seen.elapsed());
            let next = within(
                left,
                "trial_status of the running trial",
                statuses.select_next_some(),
            )
            .await?;
            let Ok((status, _)) = next else { continue };
            if status.trial_id != trial_id {
                continue;
            }
            last_seen = Instant::now();
            if status.phase == 2 && phase2_from.is_none() {
                phase2_from = Some(status.step);
            }
            if status.done {
                let result = run_result(start, phases, &status, phase2_from).ok_or(
                    AttemptError::Timeout {
                        what: "the phase-switch status (missed: the run is made again)",
                        seconds: 0.0,
                    },
                )?;
                let cut = match status.header.frame_id.strip_prefix(TRIAL_CUT_FRAME) {
                    None => None,
                    Some(text) => Some(text.parse::<f64>().map_err(|_| AttemptError::Refused {
                        service: topics::TRIAL_STATUS.name(),
                        message: format!("a cut trial's bound `{text}` is not a float64"),
                    })?),
                };
                return Ok(TrialEnd {
                    result,
                    phase: status.phase,
                    cut,
                });
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_stall_limit_grows_with_the_attempts_of_a_run() {
        let t = Timeouts::default();
        let limits: Vec<_> = (0..=5).map(|k| t.stall_of_attempt(k).as_secs()).collect();
        assert_eq!(limits, [3, 3, 6, 9, 12, 15]);
    }
}
