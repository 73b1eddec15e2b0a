//! `evolver_graph`: the evolver's ROS 2 graph backend. An [`Evaluator`] that makes every run over the ROS 2
//! graph, through `arena_sim` + `snn_controller` worker pairs in their own namespaces
//! (`/w0`, `/w1`, …, INTERFACES.md). The §6/§7 logic (which runs, which seeds, retests,
//! the kept-state rule, combining run fitnesses, "solved" under the reading) and the retry
//! policy are the evaluation seam's, `evolver::evaluation::evaluate`; only "make one run"
//! differs ([`runs::WorkerRuns`]), so a graph evaluation equals the in-process one bit for
//! bit under any reading (the simulator runs lock-step; fitness travels as float64; the
//! nodes get the reading's options with each run).
//!
//! A batch is spread over the workers, one thread each; results come back in job order.
//! A stalled run (a killed controller) is waited out and made again (the seam's policy,
//! with the worker's timeouts); a failed run is `EvolverError::Run` with the worker's
//! [`AttemptError`] as its source.
//!
//! This is the one evolver crate that is not pure: it talks DDS through `graph_runtime`.
//! What it does NOT know: the GA (it is one [`Evaluator`] among others), the report, the
//! command line and its options, progress bars. Recording from the graph writes through
//! `evolver_record`'s bag writer; replay's `--publish` is [`play`].

pub mod play;
pub mod record;
pub mod runs;
pub mod tap;
pub mod worker;

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use graph_runtime::GraphOptions;
use snn_arena::Task;

use evolver::evaluation::{evaluate, Evaluation, Plan};
use evolver::evaluator::{Evaluator, Job};
use evolver::reading::Reading;
use evolver::EvolverError;
pub use record::{record_bag, RecordStop};
pub use runs::WorkerRuns;
use runs::BACKEND;
pub use tap::Tap;
pub use worker::{AttemptError, ConnectError, Timeouts, Worker};

/// Evaluates over the graph through one or more worker pairs.
///
/// ```no_run
/// use evolver::evaluator::Evaluator;
/// use evolver_graph::{GraphEvaluator, Timeouts};
/// # let genome: snn_network::genome::Genome = unimplemented!();
/// let opts = graph_runtime::GraphOptions::new("evolver").with_domain_id(Some(7));
/// let mut graph = GraphEvaluator::connect(&opts, &["/w0".into(), "/w1".into()], Timeouts::default())
///     .unwrap()
///     .with_reading("lowlow=stop".parse().unwrap());
/// let eval = graph.evaluate(&genome, snn_arena::Task::TMaze, 1, 0).unwrap();
/// ```
pub struct GraphEvaluator {
    workers: Vec<Worker>,
    reading: Reading,
}

impl GraphEvaluator {
    /// Connects to the pairs in `namespaces` (waits until their services are reachable,
    /// at most `timeouts.reachable` for each). A pair that is not reachable in time is left
    /// out with a warning and the others evaluate everything (which pair makes a run
    /// changes no result); only when none is reachable is it an error, naming each pair's
    /// reason. (A pair whose participant rustdds 0.15.1 deadlocked while it discovered the
    /// evolver's is such a pair: docs/model-notes/graph.md, "Two rustdds deadlocks".) When
    /// the evolver's own side of a pair cannot be made (its participant: options, keystore),
    /// that is an error at once: it would be the same for every pair.
    pub fn connect(
        base: &GraphOptions,
        namespaces: &[String],
        timeouts: Timeouts,
    ) -> Result<GraphEvaluator, EvolverError> {
        let backend_error = |message: String| EvolverError::Backend {
            backend: BACKEND,
            individual: 0,
            message,
        };
        if namespaces.is_empty() {
            return Err(backend_error("no worker namespaces given".into()));
        }
        let (mut workers, mut unreachable) = (Vec::new(), Vec::new());
        for ns in namespaces {
            match Worker::connect(base, ns, timeouts) {
                Ok(worker) => workers.push(worker),
                Err(ConnectError::Unreachable { source, .. }) => {
                    tracing::warn!(worker = %ns, reason = %source, "worker pair not reachable: evolving without it");
                    unreachable.push(format!("worker {ns}: {source}"));
                }
                Err(e @ ConnectError::Start { .. }) => return Err(backend_error(e.to_string())),
            }
        }
        if workers.is_empty() {
            return Err(backend_error(format!(
                "no worker pair is reachable: {}",
                unreachable.join("; ")
            )));
        }
        Ok(GraphEvaluator {
            workers,
            reading: Reading::spec(),
        })
    }

    /// Evaluates under `reading` (MODEL.md's, `spec`, unless set): the nodes get its
    /// (low, low) mapping and arena options with every run, and the retests and "solved"
    /// follow it as in process.
    pub fn with_reading(mut self, reading: Reading) -> GraphEvaluator {
        self.reading = reading;
        self
    }

    /// Runs made again after a failure, over all workers.
    pub fn reruns(&self) -> u64 {
        self.workers.iter().map(|w| w.reruns).sum()
    }
}

fn evaluate_on(
    worker: &mut Worker,
    job: &Job<'_>,
    task: Task,
    seed: u64,
    reading: &Reading,
) -> Result<Evaluation, EvolverError> {
    let (genome, individual) = (job.genome, job.individual);
    genome
        .validate(reading.network.sites)
        .map_err(|source| EvolverError::Genome { individual, source })?;
    let plan = Plan::new(task, seed, individual)
        .under(reading)
        .with_cutoff(job.cutoff);
    // The nodes build the network under the evaluation's device draws.
    let reading = plan.reading_with_devices();
    evaluate(&plan, &mut WorkerRuns::new(worker, genome, &reading))
}

impl Evaluator for GraphEvaluator {
    fn name(&self) -> &'static str {
        BACKEND
    }

    /// With the job's cutoff, as in process: the pair's simulator stops the run at the
    /// step the in-process cutoff would ([`WorkerRuns`]).
    fn evaluate_job(
        &mut self,
        job: &Job<'_>,
        task: Task,
        experiment_seed: u64,
    ) -> Result<Evaluation, EvolverError> {
        evaluate_on(
            &mut self.workers[0],
            job,
            task,
            experiment_seed,
            &self.reading,
        )
    }

    fn evaluate_batch(
        &mut self,
        jobs: &[Job<'_>],
        task: Task,
        experiment_seed: u64,
    ) -> Result<Vec<Evaluation>, EvolverError> {
        let next = AtomicUsize::new(0);
        let reading = &self.reading;
        let results: Vec<Mutex<Option<Result<Evaluation, EvolverError>>>> =
            jobs.iter().map(|_| Mutex::new(None)).collect();
        std::thread::scope(|scope| {
            for worker in &mut self.workers {
                let (next, results) = (&next, &results);
                scope.spawn(move || loop {
                    let k = next.fetch_add(1, Ordering::SeqCst);
                    let Some(job) = jobs.get(k) else { break };
                    let r = evaluate_on(worker, job, task, experiment_seed, reading);
                    let failed = r.is_err();
                    if let Ok(mut slot) = results[k].lock() {
                        *slot = Some(r);
                    }
                    if failed {
                        break;
                    }
                });
            }
        });
        results
            .into_iter()
            .zip(jobs)
            .map(|(slot, job)| {
                slot.into_inner().ok().flatten().unwrap_or_else(|| {
                    Err(EvolverError::Backend {
                        backend: BACKEND,
                        individual: job.individual,
                        message: "no worker left to run it".into(),
                    })
                })
            })
            .collect()
    }
}
