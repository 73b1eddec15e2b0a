//! What the runner reports while it makes a run: the [`Observer`] trait and its plain
//! implementations. (An observer sees steps; to *record* is to write a bag, which is one
//! observer, `evolver_record`'s `BagRecorder`, among others.)
//!
//! The runner ([`crate::runner`]) calls [`Observer::run_start`] once per run (the T-maze's
//! first run and each retest are separate runs) with the trial's first observation,
//! [`Observer::step`] once per robot step with an [`ObservedStep`] (the observation after the
//! move included), and [`Observer::run_end`] with the run's [`RunResult`]. What is seen at
//! the start and each [`ObservedStep`] hold everything a rosbag needs, so a bag writer is just
//! another implementation, and nothing is simulated twice.
//!
//! This module knows nothing of the runner: the runner depends on it, not the reverse.
//!
//! - [`NullObserver`]: observes nothing (the GA's evaluations);
//! - [`VecObserver`]: keeps everything in memory (tests, replay comparison);
//! - [`PathCsvWriter`]: the robot's path as CSV `step,run,phase,x,y,heading,action`
//!   (`evolver_node evaluate --path`). It writes to any `std::io::Write`; the binary opens the file.

use std::io::Write;

use serde::{Deserialize, Serialize};
use snn_arena::{Observation, Pose, SensorValues, Task, TrialProgress, WheelSpeeds};
use snn_network::network::StepReport;

use crate::EvolverError;

/// The result of one run (one trial).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunResult {
    /// Run index: 0 = first run, 1..=5 = T-maze retests.
    pub run: u32,
    /// The trial seed (§10).
    pub seed: u64,
    /// The run fitness (§6: higher is better; §7: steps used, lower is better).
    pub fitness: f64,
    /// Robot steps taken in the run (both phases).
    pub steps: u64,
    /// T-maze: R1 reached (phototaxis: false).
    pub reached_r1: bool,
    /// Phototaxis goal or T-maze R2 reached.
    pub reached_goal: bool,
    /// Steps in phase 1.
    pub steps_phase1: u64,
    /// Steps in phase 2 (T-maze only).
    pub steps_phase2: u64,
}

/// The start of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunStart {
    /// The task of the trial.
    pub task: Task,
    /// The experiment seed the trial seed was derived from (§10).
    pub experiment_seed: u64,
    /// The individual evaluated.
    pub individual: u64,
    /// The run index: 0 = first run, 1..=5 = T-maze retests (§7).
    pub run: u32,
    /// The trial seed handed to `Trial::new`.
    pub seed: u64,
}

/// One robot step of one run, as the controller saw it and as the world answered.
///
/// `sensors` and `inputs` are what the network was fed at the start of the step; `report`
/// and `wheels` what it answered; `phase` the phase the step was taken in; `observation`
/// (pose, velocity, the sensors at the new pose, the bump flags, `reversing`) and `status`
/// the trial after the move.
#[derive(Debug, Clone, PartialEq)]
pub struct ObservedStep {
    /// Run index (0 = first run, 1..=5 = retests).
    pub run: u32,
    /// Phase the step was taken in (1 or 2; phototaxis 1).
    pub phase: u8,
    /// Robot step index within the run, from 0.
    pub step: u64,
    /// Simulated time at the end of this step since the run started, ns (64 ms per step).
    pub sim_time_ns: u64,
    /// Scaled sensor values fed to the network (§5).
    pub sensors: SensorValues,
    /// The network's six inputs (§1 order).
    pub inputs: [f64; 6],
    /// The network's answer: action, output spikes, mean weight, weight changes, LRS count.
    pub report: StepReport,
    /// The wheel speeds commanded from the action (rad/s).
    pub wheels: WheelSpeeds,
    /// What the trial observes after the move (the next step's sensors).
    pub observation: Observation,
    /// Where the move ended when the trial then moved the robot (§7: the step that reaches
    /// R1, after which `observation` is at the start zone); `None`: `observation.pose`.
    pub arrival: Option<Pose>,
    /// Trial status after the step.
    pub status: TrialProgress,
}

/// A sink for what the runner does. All methods return errors so that writers can fail
/// cleanly; the runner stops at the first error.
pub trait Observer {
    /// Whether [`Observer::step`] should be called at all (lets the runner skip building
    /// observed steps nobody reads).
    fn wants_steps(&self) -> bool {
        true
    }
    /// A run starts; `first` and `status` are what its trial shows before any step (by
    /// default nothing is done: an observer of steps only need not say so).
    fn run_start(
        &mut self,
        start: &RunStart,
        first: &Observation,
        status: &TrialProgress,
    ) -> Result<(), EvolverError> {
        let _ = (start, first, status);
        Ok(())
    }
    /// One robot step was taken.
    fn step(&mut self, record: &ObservedStep) -> Result<(), EvolverError>;
    /// The run ended (by default nothing is done).
    fn run_end(&mut self, result: &RunResult) -> Result<(), EvolverError> {
        let _ = result;
        Ok(())
    }
}

/// Observes nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct NullObserver;

impl Observer for NullObserver {
    fn wants_steps(&self) -> bool {
        false
    }
    fn step(&mut self, _: &ObservedStep) -> Result<(), EvolverError> {
        Ok(())
    }
}

/// Keeps every call in memory.
#[derive(Debug, Clone, Default)]
pub struct VecObserver {
    /// Run starts, in order.
    pub starts: Vec<RunStart>,
    /// What each run's trial showed at its start (observation, status), in order.
    pub firsts: Vec<(Observation, TrialProgress)>,
    /// Observed steps, in order.
    pub steps: Vec<ObservedStep>,
    /// Run results, in order.
    pub ends: Vec<RunResult>,
}

impl Observer for VecObserver {
    fn run_start(
        &mut self,
        start: &RunStart,
        first: &Observation,
        status: &TrialProgress,
    ) -> Result<(), EvolverError> {
        self.starts.push(start.clone());
        self.firsts.push((*first, *status));
        Ok(())
    }
    fn step(&mut self, record: &ObservedStep) -> Result<(), EvolverError> {
        self.steps.push(record.clone());
        Ok(())
    }
    fn run_end(&mut self, result: &RunResult) -> Result<(), EvolverError> {
        self.ends.push(result.clone());
        Ok(())
    }
}

/// Writes the robot's path as CSV: a header `step,run,phase,x,y,heading,action`, then one
/// row per robot step with the pose the move ended at and the action taken (the T-maze
/// step that reaches R1: the arrival in R1, in phase 1; the reset to the start zone shows in
/// the next row, the first of phase 2).
///
/// ```
/// use evolver::observer::PathCsvWriter;
/// let rec = PathCsvWriter::new(Vec::new()).unwrap();
/// let bytes = rec.finish().unwrap();
/// assert_eq!(String::from_utf8(bytes).unwrap(), "step,run,phase,x,y,heading,action\n");
/// ```
#[derive(Debug)]
pub struct PathCsvWriter<W: Write> {
    out: W,
}

/// The CSV header of [`PathCsvWriter`].
pub const PATH_CSV_HEADER: &str = "step,run,phase,x,y,heading,action";

fn io_error(source: std::io::Error) -> EvolverError {
    EvolverError::Record {
        recorder: "csv path",
        path: None,
        source,
    }
}

impl<W: Write> PathCsvWriter<W> {
    /// Writes the header.
    pub fn new(mut out: W) -> Result<Self, EvolverError> {
        writeln!(out, "{PATH_CSV_HEADER}").map_err(io_error)?;
        Ok(PathCsvWriter { out })
    }

    /// Flushes and hands the writer back.
    pub fn finish(mut self) -> Result<W, EvolverError> {
        self.out.flush().map_err(io_error)?;
        Ok(self.out)
    }
}

impl<W: Write> Observer for PathCsvWriter<W> {
    fn step(&mut self, r: &ObservedStep) -> Result<(), EvolverError> {
        let pose = r.arrival.unwrap_or(r.observation.pose);
        writeln!(
            self.out,
            "{},{},{},{},{},{},{}",
            r.step,
            r.run,
            r.phase,
            pose.x,
            pose.y,
            pose.heading,
            r.report.action.as_str()
        )
        .map_err(io_error)
    }
}
