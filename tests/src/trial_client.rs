//! The test process in the evolver's place before a worker pair: a graph node in the pair's
//! namespace with its `set_genome` and `start_trial` service clients, each matched to the
//! pair's server before [`TrialClient::start`] returns, so a test's first request is not lost
//! to discovery (the faults tests, `tests/faults.rs` and `tests/faults_stale.rs`).

use graph_runtime::ros2_client::Client;
use graph_runtime::snn_msgs::{
    topics, SetGenomeRequest, SetGenomeResponse, StartTrialRequest, StartTrialResponse,
};
use graph_runtime::{GraphError, GraphNode, GraphOptions};

use crate::wait::settle;

/// A node with settled `set_genome` and `start_trial` clients.
pub struct TrialClient {
    /// The controller's `set_genome`.
    pub set_genome: Client<SetGenomeRequest, SetGenomeResponse>,
    /// The sim's `start_trial`.
    pub start_trial: Client<StartTrialRequest, StartTrialResponse>,
    // Declared after its endpoints, so it is dropped after them.
    _node: GraphNode,
}

impl TrialClient {
    /// Node `name` on `domain` in namespace `ns`; returns once both services are matched
    /// (panics, failing the test, if one is not within [`crate::graph::STARTUP`]).
    pub fn start(name: &str, domain: u16, ns: &str) -> Result<TrialClient, GraphError> {
        let opts = GraphOptions::new(name)
            .with_domain_id(Some(domain))
            .with_namespace(ns);
        let mut node = GraphNode::start(&opts)?;
        let set_genome = node.client_of(&topics::SET_GENOME)?;
        let start_trial = node.client_of(&topics::START_TRIAL)?;
        smol::block_on(async {
            settle("set_genome", || set_genome.wait_for_service(node.node())).await;
            settle("start_trial", || start_trial.wait_for_service(node.node())).await;
        });
        Ok(TrialClient {
            set_genome,
            start_trial,
            _node: node,
        })
    }
}
