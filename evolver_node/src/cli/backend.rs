//! `--backend` and its graph options: where `evaluate`, `record` and `evolve` make their
//! evaluations (in process, in lanes, or over the ROS 2 graph's worker pairs), and the one
//! pair a recording is made from.

use clap::Args;
use evolver::evaluator::{Evaluator, InProcess};
use evolver::reading::Reading;

/// Where evaluations run: `--backend inprocess` (default), `--backend lanes` (in process, in
/// the lane kernel), or `--backend graph` over the ROS 2
/// graph's worker pairs (`--workers /w0,/w1`, graph options as every node takes them).
#[derive(Debug, Clone, Args)]
pub struct BackendArgs {
    /// Evaluation backend: inprocess, graph or lanes.
    #[arg(long, value_enum, default_value_t = Backend::Inprocess)]
    pub backend: Backend,
    /// Graph: namespaces of the arena_sim + snn_controller worker pairs, comma separated
    /// (a pair not reachable within --reachable-s at the start is left out, with a warning).
    #[arg(long, value_delimiter = ',', default_value = "/")]
    pub workers: Vec<String>,
    /// Graph options (domain id, discovery, service mapping).
    #[command(flatten)]
    pub graph: graph_runtime::cli::GraphArgs,
    /// Graph: the worker pair that recordings (`--record`) are made from, whose nodes run with
    /// `--topics all` (default: the first of --workers). With one of its own, the pairs that
    /// evolve may carry only the lock-step topics (`--topics frame`, faster).
    #[arg(long)]
    pub record_worker: Option<String>,
    /// Graph: seconds without progress of a run before it is made again.
    #[arg(long, default_value_t = 3.0, value_parser = graph_runtime::cli::timeout_seconds)]
    pub stall_s: f64,
    /// Graph: seconds to wait for a worker pair to be reachable (at start, after a failure).
    #[arg(long, default_value_t = 60.0, value_parser = graph_runtime::cli::timeout_seconds)]
    pub reachable_s: f64,
}

/// The evaluation backends.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Backend {
    /// In this process, batches in parallel (rayon).
    Inprocess,
    /// Over the ROS 2 graph (arena_sim + snn_controller pairs, lock-step).
    Graph,
    /// In this process, in the lane kernel's lanes (`evolver::lanes`; the same results).
    Lanes,
}

impl BackendArgs {
    /// The graph options and worker timeouts of `--backend graph` (logging to stderr set up).
    fn graph_setup(
        &self,
    ) -> anyhow::Result<(graph_runtime::GraphOptions, evolver_graph::Timeouts)> {
        graph_runtime::init_logging(None);
        let env = graph_runtime::EnvSettings::from_process()?;
        let opts = self
            .graph
            .apply(graph_runtime::GraphOptions::new("evolver").with_env(&env));
        let secs = std::time::Duration::from_secs_f64;
        let timeouts = evolver_graph::Timeouts {
            stall: secs(self.stall_s),
            reachable: secs(self.reachable_s),
            ..evolver_graph::Timeouts::default()
        };
        Ok((opts, timeouts))
    }

    /// The chosen evaluator under `reading` (graph: connected to every worker pair).
    pub fn evaluator(&self, reading: &Reading) -> anyhow::Result<Box<dyn Evaluator>> {
        match self.backend {
            Backend::Inprocess => Ok(Box::new(InProcess::new(*reading))),
            Backend::Lanes => Ok(Box::new(evolver::lanes::LaneEvaluator::new(*reading))),
            Backend::Graph => {
                let (opts, timeouts) = self.graph_setup()?;
                Ok(Box::new(
                    evolver_graph::GraphEvaluator::connect(&opts, &self.workers, timeouts)?
                        .with_reading(*reading),
                ))
            }
        }
    }

    /// The worker pair recordings are made from (`--record-worker`, else the first of
    /// `--workers`), connected as node `node_name` (graph recording uses one pair).
    pub fn recording_worker(&self, node_name: &str) -> anyhow::Result<evolver_graph::Worker> {
        let (mut opts, timeouts) = self.graph_setup()?;
        opts.name = node_name.to_owned();
        let first = self.workers.first().map_or("/", String::as_str);
        let ns = self.record_worker.as_deref().unwrap_or(first);
        evolver_graph::Worker::connect(&opts, ns, timeouts).map_err(anyhow::Error::msg)
    }
}
