//! Where evaluations run: the [`Evaluator`] trait the GA calls, and the in-process backend.
//!
//! An evaluation is a pure function of (genome, task, experiment seed, individual id) (§10),
//! so a backend may run a batch in any order or in parallel; it must return the results in
//! job order. [`InProcess`] runs a batch on rayon's thread pool; results do not depend on
//! the number of threads. A later backend can run the same trials over the ROS graph.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use arena_sim_node::Task;
use rayon::prelude::*;
use snn_controller_node::genome::Genome;

use crate::cutoff::Cutoff;
use crate::reading::Reading;
use crate::recorder::NullRecorder;
use crate::runner::{evaluate_until, Evaluation};
use crate::EvolverError;

/// One evaluation to make.
#[derive(Debug, Clone, Copy)]
pub struct Job<'a> {
    /// The genome.
    pub genome: &'a Genome,
    /// The individual's id (feeds the trial seeds).
    pub individual: u64,
    /// A GA child's cutoff: the evaluation may stop once it cannot reach it (it is then
    /// [`Evaluation::cut_short`]), or run in full: the GA's run is the same either way.
    /// `None`: in full.
    pub cutoff: Option<Cutoff>,
}

impl<'a> Job<'a> {
    /// A job evaluated in full.
    pub fn new(genome: &'a Genome, individual: u64) -> Job<'a> {
        Job {
            genome,
            individual,
            cutoff: None,
        }
    }
}

/// A backend that evaluates controllers.
pub trait Evaluator {
    /// A short name for logs and summaries ("in-process", "graph", …).
    fn name(&self) -> &'static str;

    /// Evaluates one job: in full, or stopped at its cutoff (a backend may also ignore
    /// the cutoff and evaluate in full).
    fn evaluate_job(
        &mut self,
        job: &Job<'_>,
        task: Task,
        experiment_seed: u64,
    ) -> Result<Evaluation, EvolverError>;

    /// Evaluates one controller in full.
    fn evaluate(
        &mut self,
        genome: &Genome,
        task: Task,
        experiment_seed: u64,
        individual: u64,
    ) -> Result<Evaluation, EvolverError> {
        self.evaluate_job(&Job::new(genome, individual), task, experiment_seed)
    }

    /// Evaluates a batch; the result `k` belongs to `jobs[k]`. The default runs the jobs
    /// one after the other.
    fn evaluate_batch(
        &mut self,
        jobs: &[Job<'_>],
        task: Task,
        experiment_seed: u64,
    ) -> Result<Vec<Evaluation>, EvolverError> {
        jobs.iter()
            .map(|j| self.evaluate_job(j, task, experiment_seed))
            .collect()
    }
}

/// Evaluates in this process under a reading, batches in parallel on rayon's global pool
/// (`RAYON_NUM_THREADS` sets its size).
///
/// ```no_run
/// use evolver::evaluator::{Evaluator, InProcess};
/// use evolver::reading::Reading;
/// # let genome: snn_controller_node::genome::Genome = unimplemented!();
/// let eval = InProcess::new(Reading::spec())
///     .evaluate(&genome, arena_sim_node::Task::TMaze, 1, 0)
///     .unwrap();
/// assert!(eval.runs.len() == 1 || eval.runs.len() == 6);
/// ```
#[derive(Debug, Clone, Copy)]
pub struct InProcess {
    /// The reading every evaluation follows.
    pub reading: Reading,
}

impl InProcess {
    /// The in-process backend under `reading`.
    pub fn new(reading: Reading) -> InProcess {
        InProcess { reading }
    }
}

impl Evaluator for InProcess {
    fn name(&self) -> &'static str {
        "in-process"
    }

    fn evaluate_job(
        &mut self,
        job: &Job<'_>,
        task: Task,
        experiment_seed: u64,
    ) -> Result<Evaluation, EvolverError> {
        evaluate_here(job, task, experiment_seed, &self.reading)
    }

    fn evaluate_batch(
        &mut self,
        jobs: &[Job<'_>],
        task: Task,
        experiment_seed: u64,
    ) -> Result<Vec<Evaluation>, EvolverError> {
        jobs.par_iter()
            .map(|j| evaluate_here(j, task, experiment_seed, &self.reading))
            .collect()
    }
}

/// A job evaluated in this process, stopped at its cutoff.
fn evaluate_here(
    job: &Job<'_>,
    task: Task,
    experiment_seed: u64,
    reading: &Reading,
) -> Result<Evaluation, EvolverError> {
    let (genome, individual, cutoff) = (job.genome, job.individual, job.cutoff);
    evaluate_until(
        genome,
        task,
        experiment_seed,
        individual,
        cutoff,
        reading,
        &mut NullRecorder,
    )
}

/// A boxed backend is a backend, so a command can choose one at run time.
impl<E: Evaluator + ?Sized> Evaluator for Box<E> {
    fn name(&self) -> &'static str {
        (**self).name()
    }
    fn evaluate_job(
        &mut self,
        job: &Job<'_>,
        task: Task,
        experiment_seed: u64,
    ) -> Result<Evaluation, EvolverError> {
        (**self).evaluate_job(job, task, experiment_seed)
    }
    fn evaluate_batch(
        &mut self,
        jobs: &[Job<'_>],
        task: Task,
        experiment_seed: u64,
    ) -> Result<Vec<Evaluation>, EvolverError> {
        (**self).evaluate_batch(jobs, task, experiment_seed)
    }
}

/// An evaluator that fails with [`EvolverError::Stopped`] once `stop` is set, so that a run
/// stops within one evaluation (the first generation alone is a population of evaluations).
/// Until then it is `inner`, evaluation for evaluation.
///
/// ```
/// use std::sync::{atomic::{AtomicBool, Ordering}, Arc};
/// use evolver::evaluator::{Evaluator, InProcess, StopOnFlag};
/// use evolver::{mutation::random_genome, seeds::experiment_rng};
/// use snn_controller_node::genome::SynapseType;
/// let stop = Arc::new(AtomicBool::new(false));
/// let mut e = StopOnFlag::new(InProcess::new(evolver::reading::Reading::spec()), Arc::clone(&stop));
/// let genome = random_genome(SynapseType::Constant, &mut experiment_rng(1));
/// assert!(e.evaluate(&genome, arena_sim_node::Task::Phototaxis, 1, 0).is_ok());
/// stop.store(true, Ordering::SeqCst);
/// let stopped = e.evaluate(&genome, arena_sim_node::Task::Phototaxis, 1, 0);
/// assert!(matches!(stopped, Err(evolver::EvolverError::Stopped { .. })));
/// ```
#[derive(Debug)]
pub struct StopOnFlag<E> {
    inner: E,
    stop: Arc<AtomicBool>,
}

impl<E> StopOnFlag<E> {
    /// Wraps `inner`; evaluations fail once `stop` is set.
    pub fn new(inner: E, stop: Arc<AtomicBool>) -> StopOnFlag<E> {
        StopOnFlag { inner, stop }
    }
}

impl<E: Evaluator> Evaluator for StopOnFlag<E> {
    fn name(&self) -> &'static str {
        self.inner.name()
    }

    fn evaluate_job(
        &mut self,
        job: &Job<'_>,
        task: Task,
        experiment_seed: u64,
    ) -> Result<Evaluation, EvolverError> {
        if self.stop.load(Ordering::SeqCst) {
            return Err(EvolverError::Stopped { what: "evaluation" });
        }
        self.inner.evaluate_job(job, task, experiment_seed)
    }
}
