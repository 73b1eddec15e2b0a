//! What drives the random networks of generation 0 (MODEL.md §4, §9).
//!
//! Phototaxis is solved at generation 0 in most repeats here. Some of the random networks
//! already reach the goal. The question is how, and the answer shows which decision is
//! responsible. §4 maps the two outputs' states to an action, and it maps (low, low), the
//! pair the paper leaves out, to forward. [`OutputMixRecorder`] counts the robot steps of
//! each output pair. [`Gen0Sample`] adds the counts up over the re-created generation 0 of
//! some repeats (the same genomes and trial seeds as the GA's, via
//! [`evolver::ga::initial_genomes`]), for the solvers and the other networks apart.
//!
//! ```
//! use evolver_report::gen0::{OutputMix, OutputPair};
//! let mut mix = OutputMix::default();
//! mix.count([3, 12]);
//! mix.count([0, 0]);
//! assert_eq!(mix.of(OutputPair::LowHigh), 1);
//! assert_eq!(mix.share(OutputPair::LowLow), 0.5);
//! ```

use snn_arena::Task;
use snn_network::action::LowLow;
use snn_network::genome::Genome;
use snn_network::network::HIGH_SPIKES;

use evolver::evaluation::{Evaluation, Plan};
use evolver::observer::{NullObserver, ObservedStep, Observer};
use evolver::reading::Reading;
use evolver::runner::evaluate_in_process;
use evolver::EvolverError;

/// The states of the two outputs in one robot step (high = at least
/// [`HIGH_SPIKES`] spikes in its 21 processing steps), and so the §4 action.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum OutputPair {
    /// Neither output high: forward by §4's decision.
    LowLow,
    /// Both high: forward.
    HighHigh,
    /// o0 high only: left.
    HighLow,
    /// o1 high only: right.
    LowHigh,
}

impl OutputPair {
    /// Every pair, in the report's column order.
    pub const ALL: [OutputPair; 4] = [
        OutputPair::LowLow,
        OutputPair::HighHigh,
        OutputPair::HighLow,
        OutputPair::LowHigh,
    ];

    /// The pair of a step's output spike counts.
    pub fn of(output_spikes: [u32; 2]) -> OutputPair {
        match (
            output_spikes[0] >= HIGH_SPIKES,
            output_spikes[1] >= HIGH_SPIKES,
        ) {
            (false, false) => OutputPair::LowLow,
            (true, true) => OutputPair::HighHigh,
            (true, false) => OutputPair::HighLow,
            (false, true) => OutputPair::LowHigh,
        }
    }

    /// The report's column heading.
    pub fn label(self) -> &'static str {
        match self {
            OutputPair::LowLow => "(low, low) → forward",
            OutputPair::HighHigh => "(high, high) → forward",
            OutputPair::HighLow => "(high, low) → left",
            OutputPair::LowHigh => "(low, high) → right",
        }
    }

    /// The key in summary.json.
    pub fn key(self) -> &'static str {
        match self {
            OutputPair::LowLow => "low_low",
            OutputPair::HighHigh => "high_high",
            OutputPair::HighLow => "high_low",
            OutputPair::LowHigh => "low_high",
        }
    }

    fn index(self) -> usize {
        self as usize
    }
}

/// Robot steps per [`OutputPair`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct OutputMix {
    steps: [u64; 4],
}

impl OutputMix {
    /// Counts one robot step.
    pub fn count(&mut self, output_spikes: [u32; 2]) {
        self.steps[OutputPair::of(output_spikes).index()] += 1;
    }

    /// Adds another mix.
    pub fn merge(&mut self, other: &OutputMix) {
        for (a, b) in self.steps.iter_mut().zip(other.steps) {
            *a += b;
        }
    }

    /// Steps with `pair`.
    pub fn of(&self, pair: OutputPair) -> u64 {
        self.steps[pair.index()]
    }

    /// All steps.
    pub fn total(&self) -> u64 {
        self.steps.iter().sum()
    }

    /// The share of steps with `pair` (0 with no steps).
    pub fn share(&self, pair: OutputPair) -> f64 {
        match self.total() {
            0 => 0.0,
            n => self.of(pair) as f64 / n as f64,
        }
    }
}

/// Counts the output pairs of every robot step of an evaluation.
#[derive(Debug, Clone, Default)]
pub struct OutputMixRecorder {
    /// The steps so far.
    pub mix: OutputMix,
}

impl Observer for OutputMixRecorder {
    fn step(&mut self, record: &ObservedStep) -> Result<(), EvolverError> {
        self.mix.count(record.report.output_spikes);
        Ok(())
    }
}

/// Readings of (low, low) other than §4's "forward", for counterfactual re-runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum LowLowReading {
    /// Both wheels stop.
    Stop,
    /// The previous robot step's wheel speeds again (stopped before the first action).
    KeepPrevious,
}

impl LowLowReading {
    /// Both readings, in the report's column order.
    pub const ALL: [LowLowReading; 2] = [LowLowReading::Stop, LowLowReading::KeepPrevious];

    /// The report's column heading.
    pub fn label(self) -> &'static str {
        match self {
            LowLowReading::Stop => "(low, low) → stop",
            LowLowReading::KeepPrevious => "(low, low) → keep the previous action",
        }
    }

    /// The key in summary.json.
    pub fn key(self) -> &'static str {
        match self {
            LowLowReading::Stop => "stop",
            LowLowReading::KeepPrevious => "keep_previous",
        }
    }

    fn index(self) -> usize {
        self as usize
    }

    /// The reading this is: `lowlow=stop` or `lowlow=keep` ([`LowLow`]).
    pub fn reading(self) -> Reading {
        let low_low = match self {
            LowLowReading::Stop => LowLow::Stop,
            LowLowReading::KeepPrevious => LowLow::Keep,
        };
        Reading {
            low_low,
            ..Reading::spec()
        }
    }

    /// Evaluates `genome` on phototaxis exactly as the GA does (same trial seeds, §6),
    /// except that a robot step whose outputs are both low is driven by this reading.
    pub fn evaluate(
        self,
        genome: &Genome,
        experiment_seed: u64,
        individual: u64,
    ) -> Result<Evaluation, EvolverError> {
        evaluate_in_process(
            genome,
            &Plan::new(Task::Phototaxis, experiment_seed, individual).under(&self.reading()),
            &mut NullObserver,
        )
    }
}

/// Random networks of generation 0, their solvers and the output pairs they drove with.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Gen0Sample {
    /// Repeats whose generation 0 was re-created.
    pub repeats: usize,
    /// Networks evaluated.
    pub networks: usize,
    /// Networks that solved the task.
    pub solvers: usize,
    /// Steps of the solvers.
    pub solver_mix: OutputMix,
    /// Steps of the others.
    pub other_mix: OutputMix,
    /// Per [`LowLowReading`]: the solvers that still solve when re-run with it.
    pub still_solved: [usize; 2],
    /// Per [`LowLowReading`]: the networks (solvers or not) that solve when re-run with it.
    pub solved_under: [usize; 2],
}

impl Gen0Sample {
    /// Adds one network's evaluation and its steps; `under` says per [`LowLowReading`]
    /// whether its counterfactual re-run solved.
    pub fn add(&mut self, evaluation: &Evaluation, mix: &OutputMix, under: [bool; 2]) {
        self.networks += 1;
        for reading in LowLowReading::ALL {
            let solved = usize::from(under[reading.index()]);
            self.solved_under[reading.index()] += solved;
            if evaluation.solved {
                self.still_solved[reading.index()] += solved;
            }
        }
        if evaluation.solved {
            self.solvers += 1;
            self.solver_mix.merge(mix);
        } else {
            self.other_mix.merge(mix);
        }
    }

    /// Networks that solve under `reading`.
    pub fn solved_under(&self, reading: LowLowReading) -> usize {
        self.solved_under[reading.index()]
    }

    /// Solvers that still solve under `reading`.
    pub fn still_solved(&self, reading: LowLowReading) -> usize {
        self.still_solved[reading.index()]
    }

    /// Adds another sample.
    pub fn merge(&mut self, other: &Gen0Sample) {
        self.repeats += other.repeats;
        self.networks += other.networks;
        self.solvers += other.solvers;
        self.solver_mix.merge(&other.solver_mix);
        self.other_mix.merge(&other.other_mix);
        for k in 0..LowLowReading::ALL.len() {
            self.still_solved[k] += other.still_solved[k];
            self.solved_under[k] += other.solved_under[k];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use snn_arena::Task;
    use snn_network::genome::{SiteRule, SynapseType};

    use evolver::evaluation::Plan;
    use evolver::ga::initial_genomes;
    use evolver::runner::evaluate_in_process;

    #[test]
    fn the_pair_follows_section_4_threshold() {
        assert_eq!(OutputPair::of([10, 10]), OutputPair::LowLow);
        assert_eq!(OutputPair::of([11, 21]), OutputPair::HighHigh);
        assert_eq!(OutputPair::of([11, 10]), OutputPair::HighLow);
        assert_eq!(OutputPair::of([0, 11]), OutputPair::LowHigh);
    }

    /// A network without connections never has a high output (an unconnected neuron
    /// spikes every third step, 7 of 21): §4 drives it forward, "stop" and "keep the
    /// previous action" (stopped at the start) leave it where it started for all 8000 steps.
    #[test]
    fn a_silent_network_moves_only_under_section_4() {
        let genome = Genome::from_json(
            r#"{"version":1,"synapse":"constant","hidden":[{"excitatory":true}],
            "connections":[],"rates":{"mu":0,"tau":0,"omega":0,"psi":0}}"#,
            SiteRule::NoIo,
        )
        .unwrap();
        let mut mix = OutputMixRecorder::default();
        let forward =
            evaluate_in_process(&genome, &Plan::new(Task::Phototaxis, 3, 0), &mut mix).unwrap();
        assert_eq!(mix.mix.share(OutputPair::LowLow), 1.0);
        let stop = LowLowReading::Stop.evaluate(&genome, 3, 0).unwrap();
        let keep = LowLowReading::KeepPrevious.evaluate(&genome, 3, 0).unwrap();
        assert_eq!(stop, keep);
        assert!(!stop.solved);
        assert_eq!(stop.runs[0].steps, 8000);
        assert_ne!(stop.fitness, forward.fitness);
    }

    #[test]
    fn a_recorded_evaluation_counts_every_step_once() {
        let (genomes, _) = initial_genomes(SynapseType::Constant, SiteRule::NoIo, 2, 7);
        let mut sample = Gen0Sample::default();
        let mut steps = 0;
        for (k, g) in genomes.iter().enumerate() {
            let mut rec = OutputMixRecorder::default();
            let e = evaluate_in_process(g, &Plan::new(Task::Phototaxis, 7, k as u64), &mut rec)
                .unwrap();
            assert_eq!(rec.mix.total(), e.steps());
            steps += e.steps();
            sample.add(&e, &rec.mix, [e.solved, e.solved]);
        }
        assert_eq!(sample.networks, 2);
        assert_eq!(sample.solver_mix.total() + sample.other_mix.total(), steps);
        let shares: f64 = OutputPair::ALL
            .iter()
            .map(|&p| sample.other_mix.share(p) + sample.solver_mix.share(p))
            .sum();
        let groups = [sample.solver_mix, sample.other_mix]
            .iter()
            .filter(|m| m.total() > 0)
            .count();
        assert!((shares - groups as f64).abs() < 1e-12);
    }
}
