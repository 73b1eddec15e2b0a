//! Where evaluations run: the [`Evaluator`] trait the GA calls, and the in-process backend.
//!
//! An evaluation is a pure function of (genome, task, experiment seed, individual id) (§10),
//! so a backend may run a batch in any order or in parallel; it must return the results in
//! job order. [`InProcess`] runs a batch on rayon's thread pool, or one job after another
//! ([`InProcess::serial`], for one GA per core); results do not depend on the number of
//! threads. The graph backend is `evolver_graph`'s. Each evaluation of a backend is the
//! [`crate::evaluation`] seam's, with its runs made where the backend makes them.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use rayon::prelude::*;
use snn_arena::Task;
use snn_network::genome::Genome;

use crate::cutoff::Cutoff;
use crate::evaluation::{Evaluation, Plan};
use crate::observer::NullObserver;
use crate::reading::Reading;
use crate::runner::evaluate_in_process;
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
/// (`RAYON_NUM_THREADS` sets its size) or, [`InProcess::serial`], one job after another.
/// With a stop flag ([`InProcess::with_stop`]) every evaluation asked for once it is set
/// fails with [`EvolverError::Stopped`], so that a run stops within one evaluation (the
/// first generation alone is a population of evaluations).
///
/// ```
/// use std::sync::{atomic::{AtomicBool, Ordering}, Arc};
/// use evolver::evaluator::{Evaluator, InProcess};
/// use evolver::{mutation::random_genome, reading::Reading, seeds::experiment_rng};
/// use snn_network::genome::{SiteRule, SynapseType};
/// let stop = Arc::new(AtomicBool::new(false));
/// let mut e = InProcess::new(Reading::spec()).serial().with_stop(Arc::clone(&stop));
/// let genome = random_genome(SynapseType::Constant, SiteRule::NoIo, &mut experiment_rng(1));
/// let eval = e.evaluate(&genome, snn_arena::Task::TMaze, 1, 0).unwrap();
/// assert!(eval.runs.len() == 1 || eval.runs.len() == 6);
/// stop.store(true, Ordering::SeqCst);
/// let stopped = e.evaluate(&genome, snn_arena::Task::TMaze, 1, 0);
/// assert!(matches!(stopped, Err(evolver::EvolverError::Stopped { .. })));
/// ```
#[derive(Debug, Clone)]
pub struct InProcess {
    /// The reading every evaluation follows.
    pub reading: Reading,
    parallel: bool,
    stop: Option<Arc<AtomicBool>>,
}

impl InProcess {
    /// The in-process backend under `reading`, batches in parallel, never stopped.
    pub fn new(reading: Reading) -> InProcess {
        InProcess {
            reading,
            parallel: true,
            stop: None,
        }
    }

    /// Batches one job after another in the calling thread, so that N runs on N threads do
    /// not oversubscribe (the same results).
    pub fn serial(self) -> InProcess {
        InProcess {
            parallel: false,
            ..self
        }
    }

    /// Evaluations fail with [`EvolverError::Stopped`] once `stop` is set.
    pub fn with_stop(self, stop: Arc<AtomicBool>) -> InProcess {
        InProcess {
            stop: Some(stop),
            ..self
        }
    }

    /// A job evaluated in this process, stopped at its cutoff.
    fn evaluate_here(
        &self,
        job: &Job<'_>,
        task: Task,
        experiment_seed: u64,
    ) -> Result<Evaluation, EvolverError> {
        if self.stop.as_ref().is_some_and(|s| s.load(Ordering::SeqCst)) {
            return Err(EvolverError::Stopped { what: "evaluation" });
        }
        let plan = Plan::new(task, experiment_seed, job.individual)
            .under(&self.reading)
            .with_cutoff(job.cutoff);
        evaluate_in_process(job.genome, &plan, &mut NullObserver)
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
        self.evaluate_here(job, task, experiment_seed)
    }

    fn evaluate_batch(
        &mut self,
        jobs: &[Job<'_>],
        task: Task,
        experiment_seed: u64,
    ) -> Result<Vec<Evaluation>, EvolverError> {
        let one = |j| self.evaluate_here(j, task, experiment_seed);
        match self.parallel {
            true => jobs.par_iter().map(one).collect(),
            false => jobs.iter().map(one).collect(),
        }
    }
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
