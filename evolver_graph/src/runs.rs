//! A worker pair as the evaluation seam's [`RunMaker`]: each run of an evaluation made over
//! the graph ([`WorkerRuns`]), so a graph evaluation is `evolver::evaluation::evaluate`'s,
//! as an in-process one is, and equals it bit for bit under any reading.
//!
//! The retry policy is the seam's; what the worker adds is what only it knows: which of its
//! failures a new attempt may mend ([`AttemptError::retryable`]), how many attempts
//! ([`Timeouts::attempts`](crate::Timeouts)), how long to keep waiting past them for a pair
//! that comes back ([`Timeouts::reachable`](crate::Timeouts) since the run's first failure:
//! a killed controller's reader stays matched until its participant lease ends, 50 s with
//! rustdds, and until then a restarted controller gets no frame), how long an attempt waits
//! for a status (longer with each failed attempt of the run:
//! [`Timeouts::stall_of_attempt`](crate::Timeouts::stall_of_attempt)), and waiting until the
//! pair is reachable again before the next attempt.

use std::time::Instant;

use evolver::evaluation::{NetworkStart, RunFailure, RunMade, RunMaker, RunOrder};
use evolver::reading::Reading;
use evolver::EvolverError;
use snn_network::genome::Genome;

use crate::worker::{AttemptError, Worker};

/// The backend's name in errors and logs.
pub(crate) const BACKEND: &str = "graph";

/// The error of run `order` on the pair in `namespace`, typed: `source` is the
/// [`AttemptError`].
pub(crate) fn run_error(namespace: &str, order: &RunOrder<'_>, e: AttemptError) -> RunFailure {
    RunFailure {
        retryable: e.retryable(),
        error: EvolverError::Run {
            backend: BACKEND,
            place: format!("worker {namespace}"),
            individual: order.start.individual,
            run: order.start.run,
            source: Box::new(e),
        },
    }
}

/// The runs of one genome's evaluation, made by one worker pair under one reading.
pub struct WorkerRuns<'w> {
    worker: &'w mut Worker,
    genome: &'w Genome,
    genome_json: String,
    reading: &'w Reading,
    first_failure: Option<Instant>,
    /// Attempts of the current run that failed: the next one's stall limit grows with them
    /// ([`Timeouts::stall_of_attempt`](crate::Timeouts::stall_of_attempt)).
    failed_attempts: u32,
}

impl<'w> WorkerRuns<'w> {
    /// The maker of `genome`'s runs on `worker` under `reading` (`genome` valid: the caller
    /// validated it).
    pub fn new(worker: &'w mut Worker, genome: &'w Genome, reading: &'w Reading) -> WorkerRuns<'w> {
        WorkerRuns {
            worker,
            genome,
            genome_json: genome.to_json(),
            reading,
            first_failure: None,
            failed_attempts: 0,
        }
    }
}

impl RunMaker for WorkerRuns<'_> {
    /// set_genome (which resets the network; skipped for a run from a carried network
    /// state), start_trial in lock-step taking the order's phases and its run's cutoff
    /// ([`RunOrder::run_threshold`]: the simulator stops the run after the robot step at
    /// which the in-process maker's [`RunOrder::stops`] would), `trial_status` until done.
    fn make(&mut self, order: &RunOrder<'_>) -> Result<RunMade, RunFailure> {
        if let Err(e) = self.worker.renew_if_lost() {
            return Err(run_error(self.worker.namespace(), order, e));
        }
        let load = (order.network == NetworkStart::Fresh).then_some(self.genome_json.as_str());
        let cutoff = order.run_threshold();
        let stall = self
            .worker
            .timeouts()
            .stall_of_attempt(self.failed_attempts.saturating_add(1));
        let attempt = self.worker.attempt(
            load,
            self.genome,
            &order.start,
            order.phases,
            cutoff,
            self.reading,
            stall,
        );
        let ended = match smol::block_on(attempt) {
            Ok(ended) => ended,
            Err(e) => return Err(run_error(self.worker.namespace(), order, e)),
        };
        self.first_failure = None;
        self.failed_attempts = 0;
        let cut = match ended.cut {
            None => None,
            Some(run) => match order.bound_from_run(run, ended.phase) {
                Some(bound) => Some(bound),
                None => {
                    let e = AttemptError::Refused {
                        service: "start_trial",
                        message: format!("the trial was cut at bound {run} without a cutoff"),
                    };
                    return Err(run_error(self.worker.namespace(), order, e));
                }
            },
        };
        Ok(RunMade {
            result: ended.result,
            cut,
        })
    }

    fn attempts(&self) -> u32 {
        self.worker.timeouts().attempts
    }

    fn waiting(&mut self) -> bool {
        let since = *self.first_failure.get_or_insert_with(Instant::now);
        since.elapsed() < self.worker.timeouts().reachable
    }

    fn recover(
        &mut self,
        failure: &EvolverError,
        order: &RunOrder<'_>,
    ) -> Result<(), EvolverError> {
        self.first_failure.get_or_insert_with(Instant::now);
        self.failed_attempts = self.failed_attempts.saturating_add(1);
        tracing::warn!(worker = %self.worker.namespace(), individual = order.start.individual, run = order.start.run, error = %evolver::error::Chain(failure),
            "run failed: waiting for the worker pair, then making the run again");
        self.worker.reruns += 1;
        self.worker
            .renew_if_lost()
            .map_err(|e| run_error(self.worker.namespace(), order, e).error)?;
        smol::block_on(self.worker.reachable())
            .map_err(|e| run_error(self.worker.namespace(), order, e).error)
    }

    fn restart(&mut self, failure: EvolverError) -> Result<(), EvolverError> {
        tracing::warn!(worker = %self.worker.namespace(), error = %evolver::error::Chain(&failure),
            "a kept-state retest failed: making the evaluation again from run 0");
        self.worker.reruns += 1;
        self.first_failure = None;
        self.failed_attempts = 0;
        Ok(())
    }
}
