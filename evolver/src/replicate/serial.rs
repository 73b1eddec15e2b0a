//! Evaluators for whole-run parallelism: one GA per core, each evaluating one controller at a
//! time, and a wrapper that counts the robot steps the evaluations took.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

use arena_sim_node::Task;

use crate::evaluator::{Evaluator, InProcess, Job};
use crate::reading::Reading;
use crate::runner::Evaluation;
use crate::EvolverError;

/// Evaluates in this thread, one job after the other. Same results as
/// [`crate::evaluator::InProcess`] (evaluations are pure functions of their inputs, §10),
/// without handing batches to rayon, so that N runs on N threads do not oversubscribe.
///
/// ```
/// use evolver::evaluator::Evaluator;
/// use evolver::reading::Reading;
/// use evolver::replicate::SerialEvaluator;
/// assert_eq!(SerialEvaluator::new(Reading::spec()).name(), "in-process");
/// ```
#[derive(Debug, Clone, Copy)]
pub struct SerialEvaluator {
    /// The reading every evaluation follows.
    pub reading: Reading,
}

impl SerialEvaluator {
    /// The serial backend under `reading`.
    pub fn new(reading: Reading) -> SerialEvaluator {
        SerialEvaluator { reading }
    }
}

impl Evaluator for SerialEvaluator {
    /// The same name as the in-process backend: it is the same computation.
    fn name(&self) -> &'static str {
        "in-process"
    }

    fn evaluate_job(
        &mut self,
        job: &Job<'_>,
        task: Task,
        experiment_seed: u64,
    ) -> Result<Evaluation, EvolverError> {
        // One evaluation is the in-process backend's; only batches differ (serial here).
        InProcess::new(self.reading).evaluate_job(job, task, experiment_seed)
    }
}

/// Robot steps and evaluations counted by a [`CountingEvaluator`]; shared, so the counts
/// can be read while the GA owns the evaluator.
#[derive(Debug, Default)]
pub struct Counts {
    robot_steps: AtomicU64,
    evaluations: AtomicU64,
}

impl Counts {
    /// Robot steps over all evaluations so far (all runs, both phases).
    pub fn robot_steps(&self) -> u64 {
        self.robot_steps.load(Ordering::Relaxed)
    }
    /// Evaluations so far.
    pub fn evaluations(&self) -> u64 {
        self.evaluations.load(Ordering::Relaxed)
    }
    fn add(&self, evaluations: &[Evaluation]) {
        let steps: u64 = evaluations.iter().map(Evaluation::steps).sum();
        self.robot_steps.fetch_add(steps, Ordering::Relaxed);
        self.evaluations
            .fetch_add(evaluations.len() as u64, Ordering::Relaxed);
    }
}

/// Wraps an evaluator and adds up the robot steps and evaluations it made.
#[derive(Debug, Default)]
pub struct CountingEvaluator<E> {
    inner: E,
    counts: Arc<Counts>,
}

impl<E> CountingEvaluator<E> {
    /// Wraps `inner` with zero counts.
    pub fn new(inner: E) -> Self {
        CountingEvaluator {
            inner,
            counts: Arc::default(),
        }
    }
    /// A handle on the counts (stays valid after the evaluator moved into a GA).
    pub fn counts(&self) -> Arc<Counts> {
        Arc::clone(&self.counts)
    }
}

impl<E: Evaluator> Evaluator for CountingEvaluator<E> {
    fn name(&self) -> &'static str {
        self.inner.name()
    }

    fn evaluate_job(
        &mut self,
        job: &Job<'_>,
        task: Task,
        experiment_seed: u64,
    ) -> Result<Evaluation, EvolverError> {
        let e = self.inner.evaluate_job(job, task, experiment_seed)?;
        self.counts.add(std::slice::from_ref(&e));
        Ok(e)
    }

    fn evaluate_batch(
        &mut self,
        jobs: &[Job<'_>],
        task: Task,
        experiment_seed: u64,
    ) -> Result<Vec<Evaluation>, EvolverError> {
        let all = self.inner.evaluate_batch(jobs, task, experiment_seed)?;
        self.counts.add(&all);
        Ok(all)
    }
}
