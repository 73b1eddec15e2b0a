//! [`Tap`]: subscriptions to every topic of a worker pair's namespace, each typed by the topic
//! table and seen as one stream of [`AnyMessage`]s, for recording a trial from the graph
//! ([`crate::record`]).

use std::time::{Duration, Instant};

use futures::future::LocalBoxFuture;
use futures::stream::{self, LocalBoxStream};
use futures::{FutureExt, StreamExt};
use graph_runtime::{GraphError, GraphNode};
use ros2_client::{Message, Node, QosProfile, Subscription};
use snn_msgs::topics::{self, TableMessage, TopicVisitor};
use snn_msgs::{AnyMessage, Topic};

use crate::worker::{settle, AttemptError};

/// Reader history of a tap's subscriptions: a run's messages wait here until the recorder
/// reads them, so it must not overflow while the recorder is not scheduled.
const TAP_DEPTH: usize = 4096;

/// One tapped topic, whatever its type.
trait Tapped {
    fn name(&self) -> &'static str;
    fn messages(&self) -> LocalBoxStream<'_, AnyMessage>;
    fn drain(&self) -> usize;
    fn matched<'a>(&'a self, node: &'a Node) -> LocalBoxFuture<'a, ()>;
}

struct TapTopic<T: Message> {
    name: &'static str,
    sub: Subscription<T>,
}

impl<T: TableMessage> Tapped for TapTopic<T> {
    fn name(&self) -> &'static str {
        self.name
    }
    fn messages(&self) -> LocalBoxStream<'_, AnyMessage> {
        self.sub
            .async_stream()
            .filter_map(|r| futures::future::ready(r.ok().map(|(m, _)| m.into())))
            .boxed_local()
    }
    fn drain(&self) -> usize {
        let mut n = 0;
        while let Ok(Some(_)) = self.sub.take() {
            n += 1;
        }
        n
    }
    fn matched<'a>(&'a self, node: &'a Node) -> LocalBoxFuture<'a, ()> {
        self.sub.wait_for_publisher(node).boxed_local()
    }
}

fn tap<T: TableMessage>(
    node: &mut GraphNode,
    topic: &Topic<T>,
) -> Result<Box<dyn Tapped>, GraphError> {
    let qos = QosProfile::from(topic.qos())
        .history(ros2_client::qos::History::KeepLast { depth: TAP_DEPTH });
    let sub = node.subscription::<T>(topic.name(), T::PACKAGE, T::NAME, &qos)?;
    Ok(Box::new(TapTopic {
        name: topic.name(),
        sub,
    }))
}

/// Subscriptions to every topic a lock-step trial publishes (INTERFACES.md), in one
/// namespace, with the topics' own QoS and a deep reader history.
pub struct Tap {
    topics: Vec<Box<dyn Tapped>>,
}

impl Tap {
    /// Subscribes `node` to every topic of the table.
    pub fn subscribe(node: &mut GraphNode) -> Result<Tap, GraphError> {
        struct Subscribe<'a> {
            node: &'a mut GraphNode,
            topics: Vec<Box<dyn Tapped>>,
        }
        impl TopicVisitor for Subscribe<'_> {
            type Error = GraphError;
            fn visit<T: TableMessage>(&mut self, topic: Topic<T>) -> Result<(), GraphError> {
                self.topics.push(tap(self.node, &topic)?);
                Ok(())
            }
        }
        let mut visit = Subscribe {
            node,
            topics: Vec::new(),
        };
        topics::visit_topics(&mut visit)?;
        Ok(Tap {
            topics: visit.topics,
        })
    }

    /// Waits until every topic has a matched publisher (the sim with `--topics all` and
    /// the controller), up to `limit`.
    pub async fn matched(&self, node: &Node, limit: Duration) -> Result<(), AttemptError> {
        let deadline = Instant::now() + limit;
        for t in &self.topics {
            settle(deadline, limit, "a publisher", || t.matched(node))
                .await
                .map_err(|_| AttemptError::NoPublisher {
                    topic: t.name(),
                    seconds: limit.as_secs_f64(),
                })?;
        }
        Ok(())
    }

    /// Drops every subscription (before the participant they are on is replaced).
    pub fn close(&mut self) {
        self.topics.clear();
    }

    /// Discards whatever is queued (leftovers of earlier trials); returns how many.
    pub fn drain(&self) -> usize {
        self.topics.iter().map(|t| t.drain()).sum()
    }

    /// Every tapped message as it arrives, with its topic's name.
    pub(crate) fn messages(&self) -> LocalBoxStream<'_, (&'static str, AnyMessage)> {
        stream::select_all(self.topics.iter().map(|t| {
            let name = t.name();
            t.messages().map(move |m| (name, m))
        }))
        .boxed_local()
    }
}
