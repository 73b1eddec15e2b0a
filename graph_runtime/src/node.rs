//! Starting a node: the DDS participant (bound to 127.0.0.1 unless told otherwise), the
//! ros2-client `Context` and `Node`, and the node's spinner on its own thread.
//!
//! Every node gets its own participant: without multicast, a publisher and a subscription in
//! the same `Context` never deliver to each other (docs/model-notes/graph.md, problem 8).

use std::net::{IpAddr, Ipv4Addr};
use std::thread::JoinHandle;

use ros2_client::{
    Client, Context, Message, MessageTypeName, Name, Node, NodeName, NodeOptions, Publisher,
    QosProfile, ServiceMapping, ServiceTypeName, Subscription,
};
use rustdds::{DomainParticipant, DomainParticipantBuilder, TopicKind};
use serde::{de::DeserializeOwned, Serialize};

use crate::liveness::ParticipantThreads;
use crate::service_server::{ReaderMatches, ServiceServer};
use crate::{DiscoveryRange, GraphError, GraphOptions};

/// Creates the DDS participant for `opts`' domain and discovery range.
///
/// LOCALHOST announces and uses only 127.0.0.1 (peers on this machine find each other by
/// unicast, no multicast); SUBNET uses every interface (rustdds' default); OFF announces no
/// locator and no same-host loopback, so no peer discovers this participant.
pub fn participant(opts: &GraphOptions) -> Result<DomainParticipant, GraphError> {
    watched_participant(opts).map(|(dp, _)| dp)
}

/// [`participant`], with the rustdds threads its creation started ([`ParticipantThreads`]).
fn watched_participant(
    opts: &GraphOptions,
) -> Result<(DomainParticipant, ParticipantThreads), GraphError> {
    let (made, threads) = ParticipantThreads::created_by(|| build_participant(opts));
    Ok((made?, threads))
}

fn build_participant(opts: &GraphOptions) -> Result<DomainParticipant, GraphError> {
    let builder = DomainParticipantBuilder::new(opts.domain_id);
    let plan = opts.security.plan()?;
    if let crate::SecurityPlan::Off { warning: Some(w) } = &plan {
        tracing::warn!("{w}");
        eprintln!("warning: {w}");
    }
    let builder = match opts.discovery {
        DiscoveryRange::Localhost => builder.with_only_networks([IpAddr::V4(Ipv4Addr::LOCALHOST)]),
        DiscoveryRange::Subnet => builder,
        DiscoveryRange::Off => builder
            .with_only_networks(Vec::<IpAddr>::new())
            .same_host_loopback(false),
    };
    let secured = matches!(plan, crate::SecurityPlan::Enclave(_));
    let builder = crate::security::configure(builder, &plan, &opts.security)?;
    builder.build().map_err(|e| match &plan {
        crate::SecurityPlan::Enclave(dir) if secured => {
            let text = e.to_string();
            let file = crate::security::file_named_by(&text);
            let path = file.map_or_else(|| dir.clone(), |f| dir.join(f));
            GraphError::Security {
                reason: format!(
                    "rustdds refused {} of enclave {:?}: {text}",
                    match file {
                        Some(_) => path.display().to_string(),
                        None => format!(
                            "the files ({}) in {}",
                            crate::ENCLAVE_FILES.map(|(n, _)| n).join(", "),
                            dir.display()
                        ),
                    },
                    opts.security.enclave(),
                ),
                path: Some(path),
            }
        }
        _ => GraphError::Participant {
            domain_id: opts.domain_id,
            reason: e.to_string(),
        },
    })
}

/// Creates the ros2-client context on a fresh participant (see [`participant`]).
pub fn context(opts: &GraphOptions) -> Result<Context, GraphError> {
    Context::from_domain_participant(participant(opts)?).map_err(create_err("context"))
}

/// How often [`GraphNode::lost`] looks at the participant's threads.
pub const WATCH_PERIOD: std::time::Duration = std::time::Duration::from_millis(200);

fn create_err<E: std::fmt::Debug>(what: impl Into<String>) -> impl FnOnce(E) -> GraphError {
    let what = what.into();
    move |e| GraphError::Create {
        what,
        reason: format!("{e:?}"),
    }
}

/// A running ROS 2 node: its context, the ros2-client `Node`, and the spinner thread that
/// serves discovery, graph events, parameters and `wait_for_service`.
///
/// Names given to the `create_*` helpers are relative to the node's namespace
/// (`cmd_vel` in `/w0` is the DDS topic `rt/w0/cmd_vel`; see [`resolve_name`]) or absolute,
/// and then remapped by the node's `-r from:=to` rules ([`crate::remapped`]).
///
/// ```no_run
/// use graph_runtime::{GraphNode, GraphOptions};
/// # #[derive(Debug, serde::Serialize, serde::Deserialize)] struct Twist { x: f64 }
/// # impl ros2_client::Message for Twist {}
/// let opts = GraphOptions::new("talker").with_domain_id(Some(7));
/// let mut node = GraphNode::start(&opts).unwrap();
/// let publisher = node
///     .publisher::<Twist>("cmd_vel", "geometry_msgs", "Twist", &graph_runtime::qos::reliable(10))
///     .unwrap();
/// publisher.publish(Twist { x: 1.0 }).unwrap();
/// ```
pub struct GraphNode {
    // Always `Some` until `drop`, which drops the node first: that stops the spinner.
    node: Option<Node>,
    // Always `Some` until `drop`, which drops it last (with it, usually, the participant).
    context: Option<Context>,
    service_mapping: ServiceMapping,
    spinner: Option<JoinHandle<()>>,
    base_name: String,
    remaps: Vec<crate::Remap>,
    threads: ParticipantThreads,
    // Made with the first server: the remote readers this participant's writers matched.
    matches: Option<std::sync::Arc<ReaderMatches>>,
}

impl GraphNode {
    /// Creates participant, context and node, declares `opts.parameters`, and starts the spinner.
    pub fn start(opts: &GraphOptions) -> Result<GraphNode, GraphError> {
        let name = opts.node_name()?;
        let (participant, threads) = watched_participant(opts)?;
        if threads.count() != 2 {
            tracing::debug!(
                threads = threads.count(),
                "not the two rustdds threads a participant has on Linux: its loss is watched \
                 on those found"
            );
        }
        let context =
            Context::from_domain_participant(participant).map_err(create_err("context"))?;
        let mut node_options = NodeOptions::new().enable_rosout(true);
        for (param, value) in &opts.parameters {
            node_options = node_options.declare_parameter(param, value.clone());
        }
        if !opts.read_only.is_empty() {
            // A read-only parameter keeps the value it was declared with (the store checks
            // each declared value too: that one passes).
            let fixed: Vec<(String, ros2_client::ParameterValue)> = opts
                .read_only
                .iter()
                .filter_map(|n| Some((n.clone(), opts.parameter(n)?.clone())))
                .collect();
            node_options =
                node_options.parameter_validator(Box::new(move |name, value| {
                    match fixed.iter().find(|(n, _)| n == name) {
                        Some((_, v)) if v != value => Err(read_only_reason(name)),
                        _ => Ok(()),
                    }
                }));
        }
        let mut node = context
            .new_node(name.clone(), node_options)
            .map_err(create_err(format!("node {}", name.fully_qualified_name())))?;
        let spinner = node.spinner().map_err(create_err("spinner"))?;
        let thread_name = format!("spin {}", name.fully_qualified_name());
        // ros2-client 0.12.1's `Spinner::spin` creates its two readers (ros_discovery_info,
        // clock) in its first poll, before its first await. A topic created on this thread
        // meanwhile can deadlock a secured participant: rustdds 0.15.1's `create_topic` takes
        // the participant's lock and then the security plugins', while creating a reader
        // takes the plugins' and then the participant's (`check_create_datareader(..,
        // dp.domain_id(), ..)`). So `start` returns only after that first poll, and every
        // endpoint the caller creates comes after the spinner's
        // (docs/model-notes/graph.md, "Two rustdds deadlocks").
        let (first_polled, spinner_ready) = std::sync::mpsc::channel();
        let handle = std::thread::Builder::new()
            .name(thread_name)
            .spawn(move || {
                let spin = SignalFirstPoll::new(spinner.spin(), first_polled);
                if let Err(e) = smol::block_on(spin) {
                    tracing::error!(error = ?e, "node spinner stopped with an error");
                }
            })
            .map_err(create_err("spinner thread"))?;
        // An error means the spinner thread ended before its first poll (it logged why).
        let _ = spinner_ready.recv();
        Ok(GraphNode {
            node: Some(node),
            context: Some(context),
            service_mapping: opts.service_mapping.to_ros(),
            spinner: Some(handle),
            base_name: name.base_name().to_owned(),
            remaps: opts.remaps.clone(),
            threads,
            matches: None,
        })
    }

    /// Whether this node's DDS participant has stopped: the name of a rustdds thread of it
    /// that has ended (its event loop or its discovery loop), if one has. rustdds 0.15.1 ends
    /// them on any poll error, as Linux gives after the process was stopped and continued
    /// (crate::liveness); the participant is then gone for good, and the node needs a new
    /// one ([`GraphNode::start`] again).
    pub fn participant_lost(&self) -> Option<&str> {
        self.threads.lost()
    }

    /// Resolves once [`GraphNode::participant_lost`] says so, looked at every
    /// [`WATCH_PERIOD`] (never, where no thread could be watched).
    pub async fn lost(&self) -> String {
        loop {
            smol::Timer::after(WATCH_PERIOD).await;
            if let Some(name) = self.participant_lost() {
                return name.to_owned();
            }
        }
    }

    /// The ros2-client node (for what the helpers below do not cover).
    pub fn node(&self) -> &Node {
        self.node.as_ref().expect("node is present until drop")
    }

    /// The ros2-client node, mutably.
    pub fn node_mut(&mut self) -> &mut Node {
        self.node.as_mut().expect("node is present until drop")
    }

    /// The context (its participant is this node's own).
    pub fn context(&self) -> &Context {
        self.context
            .as_ref()
            .expect("context is present until drop")
    }

    /// The absolute name of `relative` in this node's namespace, after the node's remaps.
    pub fn name(&self, relative: &str) -> Result<Name, GraphError> {
        let namespace = self.node().namespace();
        let full = crate::remapped(&self.remaps, namespace, &self.base_name, relative);
        resolve_name(namespace, &full)
    }

    /// A publisher on topic `relative` of ROS type `package/msg/type_name`, on a topic of
    /// [`crate::qos::writer_topic`]'s window (a killed reader does not stop it).
    pub fn publisher<M: Serialize>(
        &mut self,
        relative: &str,
        package: &str,
        type_name: &str,
        qos: &QosProfile,
    ) -> Result<Publisher<M>, GraphError> {
        let name = self.name(relative)?;
        let namespace = self.node().namespace();
        let node_name =
            NodeName::new(namespace, &self.base_name).map_err(|e| GraphError::BadNodeName {
                namespace: namespace.to_owned(),
                node_name: self.base_name.clone(),
                reason: format!("{e:?}"),
            })?;
        let topic = self
            .context()
            .domain_participant()
            .create_topic(
                name.to_dds_name("rt", &node_name, ""),
                MessageTypeName::new(package, type_name).dds_msg_type(),
                &crate::qos::writer_topic(qos),
                TopicKind::NoKey,
            )
            .map_err(create_err(format!("topic {relative}")))?;
        self.node_mut()
            .create_publisher(&topic, Some(qos.clone()))
            .map_err(create_err(format!("publisher {relative}")))
    }

    /// A subscription to topic `relative` of ROS type `package/msg/type_name`.
    pub fn subscription<M: DeserializeOwned + 'static>(
        &mut self,
        relative: &str,
        package: &str,
        type_name: &str,
        qos: &QosProfile,
    ) -> Result<Subscription<M>, GraphError> {
        let topic = self.topic(relative, package, type_name, qos)?;
        self.node_mut()
            .create_subscription(&topic, Some(qos.clone()))
            .map_err(create_err(format!("subscription {relative}")))
    }

    fn topic(
        &mut self,
        relative: &str,
        package: &str,
        type_name: &str,
        qos: &QosProfile,
    ) -> Result<rustdds::Topic, GraphError> {
        let name = self.name(relative)?;
        self.node_mut()
            .create_topic(&name, MessageTypeName::new(package, type_name), qos)
            .map_err(create_err(format!("topic {relative}")))
    }

    /// A service server for `relative` of type `package/srv/type_name`, with this node's mapping;
    /// its replies are transient-local ([`crate::qos::service_reply`]), written with
    /// [`crate::qos::writer`]'s heartbeat, each once the asking client's reply reader is
    /// matched ([`ServiceServer`], [`crate::service::reply`]).
    pub fn server<Req, Resp>(
        &mut self,
        relative: &str,
        package: &str,
        type_name: &str,
    ) -> Result<ServiceServer<Req, Resp>, GraphError>
    where
        Req: Message + Clone + 'static,
        Resp: Message + 'static,
    {
        let name = self.name(relative)?;
        let mapping = self.service_mapping;
        if self.matches.is_none() {
            // Before the first server's writer exists, so that no match of it is missed.
            self.matches = ReaderMatches::follow(self.node());
        }
        // The name is absolute (`resolve_name`), so the node's name does not enter it.
        let node_name = NodeName::new(self.node().namespace(), &self.base_name)
            .map_err(create_err(format!("node name for service {relative}")))?;
        let reply_topic = name.to_dds_name("rr", &node_name, "Reply");
        let server = self
            .node_mut()
            .create_server(
                mapping,
                &name,
                &ServiceTypeName::new(package, type_name),
                crate::qos::service(),
                crate::qos::writer(&crate::qos::service_reply()),
            )
            .map_err(create_err(format!("service server {relative}")))?;
        let participant = self.context().domain_participant();
        let cyclone = matches!(mapping, ServiceMapping::Cyclone);
        Ok(ServiceServer::new(
            server,
            reply_topic,
            self.matches.clone(),
            participant,
            cyclone,
        ))
    }

    /// A service client for `relative` of type `package/srv/type_name`, with this node's mapping.
    /// Its requests are written with [`crate::qos::writer`]'s heartbeat.
    pub fn client<Req, Resp>(
        &mut self,
        relative: &str,
        package: &str,
        type_name: &str,
    ) -> Result<Client<Req, Resp>, GraphError>
    where
        Req: Message + Clone + 'static,
        Resp: Message + 'static,
    {
        let name = self.name(relative)?;
        let (qos, mapping) = (crate::qos::service(), self.service_mapping);
        self.node_mut()
            .create_client(
                mapping,
                &name,
                &ServiceTypeName::new(package, type_name),
                crate::qos::writer(&qos),
                qos,
            )
            .map_err(create_err(format!("service client {relative}")))
    }
}

/// Why `set_parameters` refused to change the read-only parameter `name`, and what to do.
fn read_only_reason(name: &str) -> String {
    format!(
        "parameter {name:?} is read-only: the node reads it once, at start \
         (restart it with --ros-args -p {name}:=VALUE)"
    )
}

/// How long dropping a [`GraphNode`] may take before it is left to finish (or not) on its own.
pub const SHUTDOWN_LIMIT: std::time::Duration = std::time::Duration::from_secs(10);

impl Drop for GraphNode {
    /// Stops the spinner (dropping the node signals it: ros2-client's `Drop for Node`), joins
    /// it and drops the context, whose participant then joins its own threads; all on a
    /// thread of its own, waited for at most [`SHUTDOWN_LIMIT`]. rustdds 0.15.1 can deadlock
    /// a secured participant's discovery and event-loop threads (the discovery thread holds
    /// the discovery database's write lock while it waits for room in the channel that the
    /// event loop, waiting for that lock, would drain: docs/model-notes/graph.md), and its
    /// drop then never returns; such a participant is left behind, with a warning, rather than
    /// hanging whoever drops it.
    fn drop(&mut self) {
        let node = self.node.take();
        let spinner = self.spinner.take();
        let context = self.context.take();
        let (done, finished) = std::sync::mpsc::channel();
        let shutdown = move || {
            drop(node);
            if let Some(handle) = spinner {
                if handle.join().is_err() {
                    tracing::error!("node spinner thread panicked");
                }
            }
            drop(context);
            let _ = done.send(());
        };
        match std::thread::Builder::new()
            .name("node shutdown".into())
            .spawn(shutdown)
        {
            Ok(_) => {
                if finished.recv_timeout(SHUTDOWN_LIMIT).is_err() {
                    tracing::warn!(
                        limit_s = SHUTDOWN_LIMIT.as_secs(),
                        "the DDS participant did not shut down in time (a rustdds deadlock); \
                         left behind"
                    );
                }
            }
            Err(e) => tracing::error!(error = %e, "no thread to shut the node down on"),
        }
    }
}

/// A future that sends one message on `signal` once its first poll has returned: to know when
/// a future has done the work before its first await (ros2-client's spinner creating its
/// readers).
struct SignalFirstPoll<F> {
    inner: std::pin::Pin<Box<F>>,
    signal: Option<std::sync::mpsc::Sender<()>>,
}

impl<F: std::future::Future> SignalFirstPoll<F> {
    fn new(inner: F, signal: std::sync::mpsc::Sender<()>) -> Self {
        SignalFirstPoll {
            inner: Box::pin(inner),
            signal: Some(signal),
        }
    }
}

impl<F: std::future::Future> std::future::Future for SignalFirstPoll<F> {
    type Output = F::Output;

    fn poll(
        mut self: std::pin::Pin<&mut Self>,
        cx: &mut std::task::Context<'_>,
    ) -> std::task::Poll<F::Output> {
        let out = self.inner.as_mut().poll(cx);
        if let Some(signal) = self.signal.take() {
            let _ = signal.send(());
        }
        out
    }
}

/// Resolves `relative` (`cmd_vel`, `snn_controller/set_genome`) against `namespace` (`/`, `/w0`)
/// into an absolute [`Name`]; an absolute name (`/clock`) stays as it is.
///
/// Always absolute, because ros2-client 0.12.1 turns a *relative* name in the root namespace
/// into `rt//cmd_vel` (it joins the namespace `/` and the name with another slash).
///
/// ```
/// let node = ros2_client::NodeName::new("/w0", "sim").unwrap();
/// let name = graph_runtime::resolve_name("/w0", "arena_sim/start_trial").unwrap();
/// assert_eq!(name.to_dds_name("rq", &node, "Request"), "rq/w0/arena_sim/start_trialRequest");
/// ```
pub fn resolve_name(namespace: &str, relative: &str) -> Result<Name, GraphError> {
    let full = crate::expand_name(namespace, relative);
    let bad = |e: ros2_client::names::NameError| GraphError::BadNodeName {
        namespace: namespace.to_owned(),
        node_name: relative.to_owned(),
        reason: format!("{e:?}"),
    };
    let (ns, base) = full.rsplit_once('/').unwrap_or(("", full.as_str()));
    Name::new(if ns.is_empty() { "/" } else { ns }, base).map_err(bad)
}

#[cfg(test)]
mod tests;
