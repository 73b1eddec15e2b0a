//! The kernels the study bench compares: the reference is always [`Kernel::Today`], the
//! network and the evaluation exactly as the GA makes them today (`Network::new`'s own
//! choice of kernel, `evolver::runner::evaluate_in_process`), kept as the baseline a new
//! kernel or evaluator is measured against in the same invocation. A candidate (a lane
//! evaluator, say) is added here as one more variant: its network in [`Kernel::network`],
//! its evaluations of a cell in [`Kernel::evaluate`].

use evolver::evaluation::{evaluate, Evaluation};
use evolver::observer::NullObserver;
use evolver::runner::{evaluate_in_process, InProcessRuns};
use snn_network::controller::Controller;
use snn_network::network::Network;
use snn_network::reading::NetworkReading;

use crate::subjects::Subject;

/// A way to step networks and make evaluations.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kernel {
    /// `Network::new` (it picks the neuron-major kernel for constant networks of ≤ 64
    /// neurons, the general one otherwise) and `evaluate_in_process`: the reference.
    Today,
    /// The general (synapse-bitset) kernel for every network (`Network::new_wide`).
    Wide,
    /// The neuron-major kernel for every network of ≤ 64 neurons (`Network::new_small`).
    Small,
    /// The lane kernel (`network::lanes`, 4 networks a step): trials by the lane evaluator
    /// (`evolver::lanes`, a cell's subjects as one batch), the network part replayed in
    /// lanes (`lane_replay.rs`).
    Lanes,
    /// The device kernel (`network/device.rs`, one synapse at a time, which a network with
    /// a device model takes) with every device model off (`Network::new_device`): what a
    /// study under device models or counting wear pays, on the same work.
    Device,
}

impl Kernel {
    /// `today`, `wide` or `small`.
    pub fn parse(name: &str) -> Kernel {
        match name {
            "today" | "" => Kernel::Today,
            "wide" => Kernel::Wide,
            "small" => Kernel::Small,
            "lanes" => Kernel::Lanes,
            "device" => Kernel::Device,
            other => {
                panic!("SNN_BENCH_KERNEL={other}: expected today, wide, small, lanes or device")
            }
        }
    }

    /// The name `parse` takes.
    pub fn name(self) -> &'static str {
        match self {
            Kernel::Today => "today",
            Kernel::Wide => "wide",
            Kernel::Small => "small",
            Kernel::Lanes => "lanes",
            Kernel::Device => "device",
        }
    }

    /// `subject`'s network in its trial-start state, under the subject's reading.
    pub fn network(self, subject: &Subject) -> Network {
        let reading = subject.plan.reading.controller().network;
        if self != Kernel::Today {
            assert_eq!(
                reading,
                NetworkReading::spec(),
                "{}: wide, small and device read spec only",
                subject.label
            );
        }
        match self {
            Kernel::Today => Network::with_reading(&subject.genome, reading),
            Kernel::Wide => Network::new_wide(&subject.genome, reading),
            Kernel::Small => Network::new_small(&subject.genome, reading),
            Kernel::Device => Network::new_device(&subject.genome, reading),
            Kernel::Lanes => panic!("lanes step no single network"),
        }
    }

    /// `subject`'s evaluation, in full, as its plan says.
    pub fn evaluate(self, subject: &Subject) -> Evaluation {
        let made = match self {
            Kernel::Today => evaluate_in_process(&subject.genome, &subject.plan, &mut NullObserver),
            _ => {
                let low_low = subject.plan.reading.controller().low_low;
                let mut recorder = NullObserver;
                let mut runs = InProcessRuns::with_controller(
                    Controller::with_network(self.network(subject), low_low),
                    subject.plan.reading.arena,
                    &mut recorder,
                );
                evaluate(&subject.plan, &mut runs)
            }
        };
        made.unwrap_or_else(|e| panic!("{}: {e}", subject.label))
    }

    /// Every subject's evaluation, in full: one by one, or for [`Kernel::Lanes`] as one batch
    /// of the lane evaluator.
    pub fn evaluate_all(self, subjects: &[Subject]) -> Vec<Evaluation> {
        if self != Kernel::Lanes {
            return subjects.iter().map(|s| self.evaluate(s)).collect();
        }
        let items: Vec<_> = subjects.iter().map(|s| (&s.genome, s.plan)).collect();
        let made = evolver::lanes::evaluate_plans(&items, None);
        let named = made.into_iter().zip(subjects);
        named
            .map(|(m, s)| m.unwrap_or_else(|e| panic!("{}: {e}", s.label)))
            .collect()
    }
}
