//! What the trial runner reports while it runs: the [`Recorder`] trait and its plain
//! implementations.
//!
//! The runner ([`crate::runner`]) calls [`Recorder::run_start`] once per run (the T-maze's
//! first run and each retest are separate runs), [`Recorder::step`] once per robot step with
//! a [`StepRecord`], and [`Recorder::run_end`] with the run's result. A [`StepRecord`] holds
//! everything a rosbag needs, so a bag writer is just another implementation.
//!
//! - [`NullRecorder`]: records nothing (the GA's evaluations);
//! - [`VecRecorder`]: keeps everything in memory (tests, replay comparison);
//! - [`CsvPathRecorder`]: the robot's path as CSV `step,run,phase,x,y,heading,action`
//!   (`evolver_node trial --path`). It writes to any `std::io::Write`; the binary opens the file.

use std::io::Write;

use arena_sim_node::{Pose, SensorReadings, Task, TrialStatus, WheelSpeeds};
use snn_controller_node::network::StepReport;

use crate::runner::RunResult;
use crate::EvolverError;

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
/// and `wheels` what it answered; `phase` the phase the step was taken in; `pose`,
/// `velocity`, the bump flags, `reversing` and `status` the state after the move.
#[derive(Debug, Clone, PartialEq)]
pub struct StepRecord {
    /// Run index (0 = first run, 1..=5 = retests).
    pub run: u32,
    /// Phase the step was taken in (1 or 2; phototaxis 1).
    pub phase: u8,
    /// Robot step index within the run, from 0.
    pub step: u64,
    /// Simulated time at the end of this step since the run started, ns (64 ms per step).
    pub sim_time_ns: u64,
    /// Scaled sensor readings fed to the network (§5).
    pub sensors: SensorReadings,
    /// The network's six inputs (§1 order).
    pub inputs: [f64; 6],
    /// The network's answer: action, output spikes, mean weight, weight changes, LRS count.
    pub report: StepReport,
    /// The wheel speeds commanded from the action (rad/s).
    pub wheels: WheelSpeeds,
    /// Pose after the move.
    pub pose: Pose,
    /// (linear m/s, angular rad/s) after the move.
    pub velocity: (f64, f64),
    /// Left bump sensor after the move.
    pub bump_left: bool,
    /// Right bump sensor after the move.
    pub bump_right: bool,
    /// Whether the robot is in its post-bump reverse (§5).
    pub reversing: bool,
    /// Trial status after the step.
    pub status: TrialStatus,
}

/// A sink for what the runner does. All methods return errors so that writers can fail
/// cleanly; the runner stops at the first error.
pub trait Recorder {
    /// Whether [`Recorder::step`] should be called at all (lets the runner skip building
    /// step records nobody reads).
    fn wants_steps(&self) -> bool {
        true
    }
    /// A run starts.
    fn run_start(&mut self, start: &RunStart) -> Result<(), EvolverError>;
    /// One robot step was taken.
    fn step(&mut self, record: &StepRecord) -> Result<(), EvolverError>;
    /// The run ended.
    fn run_end(&mut self, result: &RunResult) -> Result<(), EvolverError>;
}

/// Records nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct NullRecorder;

impl Recorder for NullRecorder {
    fn wants_steps(&self) -> bool {
        false
    }
    fn run_start(&mut self, _: &RunStart) -> Result<(), EvolverError> {
        Ok(())
    }
    fn step(&mut self, _: &StepRecord) -> Result<(), EvolverError> {
        Ok(())
    }
    fn run_end(&mut self, _: &RunResult) -> Result<(), EvolverError> {
        Ok(())
    }
}

/// Keeps every call in memory.
#[derive(Debug, Clone, Default)]
pub struct VecRecorder {
    /// Run starts, in order.
    pub starts: Vec<RunStart>,
    /// Step records, in order.
    pub steps: Vec<StepRecord>,
    /// Run results, in order.
    pub ends: Vec<RunResult>,
}

impl Recorder for VecRecorder {
    fn run_start(&mut self, start: &RunStart) -> Result<(), EvolverError> {
        self.starts.push(start.clone());
        Ok(())
    }
    fn step(&mut self, record: &StepRecord) -> Result<(), EvolverError> {
        self.steps.push(record.clone());
        Ok(())
    }
    fn run_end(&mut self, result: &RunResult) -> Result<(), EvolverError> {
        self.ends.push(result.clone());
        Ok(())
    }
}

/// Writes the robot's path as CSV: a header `step,run,phase,x,y,heading,action`, then one
/// row per robot step with the pose after the move and the action taken.
///
/// ```
/// use evolver_node::recorder::CsvPathRecorder;
/// let rec = CsvPathRecorder::new(Vec::new()).unwrap();
/// let bytes = rec.finish().unwrap();
/// assert_eq!(String::from_utf8(bytes).unwrap(), "step,run,phase,x,y,heading,action\n");
/// ```
#[derive(Debug)]
pub struct CsvPathRecorder<W: Write> {
    out: W,
}

/// The CSV header of [`CsvPathRecorder`].
pub const PATH_CSV_HEADER: &str = "step,run,phase,x,y,heading,action";

fn io_error(source: std::io::Error) -> EvolverError {
    EvolverError::Record {
        recorder: "csv path",
        path: None,
        source,
    }
}

impl<W: Write> CsvPathRecorder<W> {
    /// Writes the header.
    pub fn new(mut out: W) -> Result<Self, EvolverError> {
        writeln!(out, "{PATH_CSV_HEADER}").map_err(io_error)?;
        Ok(CsvPathRecorder { out })
    }

    /// Flushes and hands the writer back.
    pub fn finish(mut self) -> Result<W, EvolverError> {
        self.out.flush().map_err(io_error)?;
        Ok(self.out)
    }
}

impl<W: Write> Recorder for CsvPathRecorder<W> {
    fn run_start(&mut self, _: &RunStart) -> Result<(), EvolverError> {
        Ok(())
    }
    fn step(&mut self, r: &StepRecord) -> Result<(), EvolverError> {
        writeln!(
            self.out,
            "{},{},{},{},{},{},{}",
            r.step,
            r.run,
            r.phase,
            r.pose.x,
            r.pose.y,
            r.pose.heading,
            r.report.action.as_str()
        )
        .map_err(io_error)
    }
    fn run_end(&mut self, _: &RunResult) -> Result<(), EvolverError> {
        Ok(())
    }
}
