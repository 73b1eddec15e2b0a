//! Part 2 of the study bench: the network alone, stepped on the inputs it saw in real
//! trials. The set-up makes each subject's evaluation once (the GA's, in process) and
//! records, per run, whether the network started fresh or carried its state, the six inputs
//! of every robot step and what the network answered; the measured loop then steps a fresh
//! network of the same genome over those inputs, run by run, with `robot_step_counts` (what
//! an unrecorded trial calls), and nothing else. Replayed, the network does exactly the work
//! it did in the trial: the set-up checks every robot step's action, output spikes and
//! weight changes against the recording, for the reference and the candidate kernel.

use std::hint::black_box;

use evolver::evaluation::{evaluate, NetworkStart, RunFailure, RunMade, RunMaker, RunOrder};
use evolver::observer::{ObservedStep, Observer, RunStart};
use evolver::runner::InProcessRuns;
use evolver::EvolverError;
use snn_arena::{Observation, TrialProgress};
use snn_network::genome::SynapseType;
use snn_network::network::{Network, StepCounts};

use crate::clock::{timed, Tally};
use crate::kernel::Kernel;
use crate::lane_replay;
use crate::subjects::{Cell, Subject};

/// One run's recording.
#[derive(Debug, Clone)]
pub struct Run {
    pub start: NetworkStart,
    pub inputs: Vec<[f64; 6]>,
    pub answers: Vec<StepCounts>,
}

/// A subject's evaluation as the network saw it.
#[derive(Debug, Clone)]
pub struct Recorded {
    pub subject: Subject,
    pub runs: Vec<Run>,
}

impl Recorded {
    /// Robot steps over every run.
    pub fn steps(&self) -> u64 {
        self.runs.iter().map(|r| r.inputs.len() as u64).sum()
    }

    /// Weight changes (unipolar toggles, bipolar moves) summed over every robot step.
    pub fn changes(&self) -> u64 {
        self.answers().map(|a| u64::from(a.weight_changes)).sum()
    }

    /// Output spikes (o0 + o1, at most 42 a robot step) summed over every robot step.
    pub fn output_spikes(&self) -> u64 {
        self.answers()
            .map(|a| u64::from(a.output_spikes[0] + a.output_spikes[1]))
            .sum()
    }

    fn answers(&self) -> impl Iterator<Item = &StepCounts> {
        self.runs.iter().flat_map(|r| &r.answers)
    }
}

/// The recorder: each run's inputs and answers.
#[derive(Default)]
struct Tape {
    runs: Vec<(Vec<[f64; 6]>, Vec<StepCounts>)>,
}

impl Observer for Tape {
    fn run_start(
        &mut self,
        _: &RunStart,
        _: &Observation,
        _: &TrialProgress,
    ) -> Result<(), EvolverError> {
        self.runs.push(Default::default());
        Ok(())
    }

    fn step(&mut self, record: &ObservedStep) -> Result<(), EvolverError> {
        let run = self.runs.last_mut().expect("a step before its run's start");
        let r = record.report;
        run.0.push(record.inputs);
        run.1.push(StepCounts {
            action: r.action,
            output_spikes: r.output_spikes,
            weight_changes: r.weight_changes,
        });
        Ok(())
    }
}

/// The in-process runs, each run's network start noted.
struct Starts<'r> {
    runs: InProcessRuns<'r>,
    starts: Vec<NetworkStart>,
}

impl RunMaker for Starts<'_> {
    fn make(&mut self, order: &RunOrder<'_>) -> Result<RunMade, RunFailure> {
        self.starts.push(order.network);
        self.runs.make(order)
    }
}

/// Records `subject`'s evaluation (the GA's, in process).
pub fn record(subject: &Subject) -> Recorded {
    let mut tape = Tape::default();
    let starts = {
        let runs = InProcessRuns::new(&subject.genome, &subject.plan, &mut tape)
            .unwrap_or_else(|e| panic!("{}: {e}", subject.label));
        let mut made = Starts {
            runs,
            starts: Vec::new(),
        };
        evaluate(&subject.plan, &mut made).unwrap_or_else(|e| panic!("{}: {e}", subject.label));
        made.starts
    };
    assert_eq!(starts.len(), tape.runs.len(), "{}", subject.label);
    let runs = starts
        .into_iter()
        .zip(tape.runs)
        .map(|(start, (inputs, answers))| Run {
            start,
            inputs,
            answers,
        })
        .collect();
    Recorded {
        subject: subject.clone(),
        runs,
    }
}

/// Steps `network` over the recording, run by run; `check` compares every answer with the
/// recorded one. Returns a sum of the answers (so the loop cannot be optimised away).
fn replay(network: &mut Network, recorded: &Recorded, check: bool) -> u64 {
    let mut sum = 0u64;
    network.reset();
    for run in &recorded.runs {
        if run.start == NetworkStart::Fresh {
            network.reset();
        }
        for (k, inputs) in run.inputs.iter().enumerate() {
            let answer = network.robot_step_counts(black_box(inputs));
            if check {
                assert_eq!(
                    answer, run.answers[k],
                    "{}: robot step {k} replayed differently",
                    recorded.subject.label
                );
            }
            sum += u64::from(answer.output_spikes[0]) + u64::from(answer.weight_changes);
        }
    }
    sum
}

/// One group's figures (a cell, or a synapse type over both tasks).
#[derive(Debug, Clone)]
pub struct NetworkFigures {
    /// `<task>/<synapse>` or `all/<synapse>`.
    pub group: String,
    /// Genomes replayed.
    pub genomes: usize,
    /// Weight changes per robot step in the recorded trials.
    pub changes_per_step: f64,
    /// Output spikes (o0 + o1, of 42) per robot step in the recorded trials.
    pub spikes_per_step: f64,
    /// Reference and candidate; `units` = robot steps of one pass.
    pub tally: Tally,
}

/// Records every cell's subjects (the set-up), checks both kernels' replays, then `rounds`
/// rounds of `passes` replays per kernel and cell, their order swapped every round.
pub fn measure(cells: &[Cell], candidate: Kernel, rounds: u32, passes: u64) -> Vec<NetworkFigures> {
    let recorded: Vec<Vec<Recorded>> = cells
        .iter()
        .map(|c| c.subjects.iter().map(record).collect())
        .collect();
    let mut out = Vec::new();
    for (cell, recs) in cells.iter().zip(&recorded) {
        let nets = |k: Kernel| -> Vec<Network> {
            let mut nets: Vec<Network> = recs.iter().map(|r| k.network(&r.subject)).collect();
            for (n, r) in nets.iter_mut().zip(recs) {
                replay(n, r, true);
            }
            nets
        };
        let lanes = candidate == Kernel::Lanes;
        let (mut reference, mut cand) = (
            nets(Kernel::Today),
            match lanes {
                true => Vec::new(),
                false => nets(candidate),
            },
        );
        if lanes {
            lane_replay::replay(recs, true);
        }
        let mut tally = Tally {
            units: recs.iter().map(Recorded::steps).sum(),
            ..Tally::default()
        };
        let go = |nets: &mut Vec<Network>| {
            timed(|| {
                for _ in 0..passes {
                    for (n, r) in nets.iter_mut().zip(recs) {
                        black_box(replay(n, r, false));
                    }
                }
            })
            .1
        };
        let go_lanes = || {
            timed(|| {
                for _ in 0..passes {
                    black_box(lane_replay::replay(recs, false));
                }
            })
            .1
        };
        let go_cand = |cand: &mut Vec<Network>| match lanes {
            true => go_lanes(),
            false => go(cand),
        };
        for round in 0..rounds {
            let (r_ns, c_ns) = match round % 2 {
                0 => {
                    let r = go(&mut reference);
                    (r, go_cand(&mut cand))
                }
                _ => {
                    let c = go_cand(&mut cand);
                    (go(&mut reference), c)
                }
            };
            tally.add(passes, r_ns, c_ns);
        }
        out.push(figures(cell.name(), recs, tally));
    }
    for synapse in SynapseType::ALL {
        let idx: Vec<usize> = (0..cells.len())
            .filter(|&i| cells[i].synapse == synapse)
            .collect();
        let recs: Vec<Recorded> = idx.iter().flat_map(|&i| recorded[i].clone()).collect();
        let mut tally = Tally::default();
        for &i in &idx {
            let t = &out[i].tally;
            tally.units += t.units;
            tally.reference_ns += t.reference_ns;
            tally.candidate_ns += t.candidate_ns;
            tally.passes = t.passes;
        }
        // Pooled rounds' ratios are not kept: the cells' own spread is printed.
        tally.ratios = idx
            .iter()
            .flat_map(|&i| out[i].tally.ratios.clone())
            .collect();
        out.push(figures(format!("all/{synapse}"), &recs, tally));
    }
    out
}

fn figures(group: String, recs: &[Recorded], tally: Tally) -> NetworkFigures {
    let steps: u64 = recs.iter().map(Recorded::steps).sum();
    let per = |x: u64| x as f64 / steps.max(1) as f64;
    NetworkFigures {
        group,
        genomes: recs.len(),
        changes_per_step: per(recs.iter().map(Recorded::changes).sum()),
        spikes_per_step: per(recs.iter().map(Recorded::output_spikes).sum()),
        tally,
    }
}
