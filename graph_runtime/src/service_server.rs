//! Service servers whose replies wait until the asking client can take them.
//!
//! A reply written before the server's reply writer matched the client's reply reader reaches
//! a *transient-local* reader late (the writer is transient-local, [`crate::qos::service_reply`])
//! but never a *volatile* one on Cyclone DDS, and rmw_cyclonedds' clients read replies
//! volatile (the services' default QoS). Cyclone takes nothing from a writer before that
//! writer's first HEARTBEAT reached it, and then starts its volatile readers after the
//! heartbeat's last sequence number (`handle_Heartbeat`: at the first heartbeat of a proxy
//! writer, everything up to `lastseq` is a gap). rustdds heartbeats a newly matched reader at
//! once, but a Cyclone client that has not yet discovered the writer drops that heartbeat, and
//! the client sends its request as soon as *it* has matched the server. So the first reply to
//! a client was lost whenever it went out before a later heartbeat had reached the client
//! (docs/model-notes/graph.md, "The Cyclone first reply"). [`ServiceServer`] therefore waits,
//! before a reply, until the client's reply reader is matched (as rmw_cyclonedds' own servers
//! do); under the Cyclone mapping it waits [`FIRST_REPLY_SETTLE`] more before the first reply
//! to each client: a matched reader that has not acknowledged is heartbeaten every
//! [`crate::qos::REPAIR_HEARTBEAT`], and the client discovered the writer before it sent the
//! request, so one of those heartbeats reaches it first, and the reply comes after it.
//!
//! The match is known from the node's graph events: ros2-client's spinner reports each remote
//! reader a writer of this participant matched (`GraphEvent::EntityDeclared` of a
//! subscription named `guid:<GUID>`), which [`ReaderMatches`] follows on a thread of its own;
//! the reader's topic comes from the participant's discovery data. The asking client is known
//! by the first 8 bytes of its request's writer GUID (the Cyclone mapping's request carries
//! only those of the writer's GUID; they are the participant's, or on Cyclone DDS and Fast DDS
//! the process').

use std::collections::HashSet;
use std::ops::Deref;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use ros2_client::graph::{EntityKind, GraphEvent};
use ros2_client::service::RmwRequestId;
use ros2_client::{Message, Node, NodeEvent, Server};
use rustdds::{DomainParticipant, GUID};

/// How long a reply waits at most for the client's reply reader to be matched (rmw_cyclonedds
/// waits 100 ms). After it the reply is written anyway: a transient-local reader that matches
/// later still gets it, and the client's next copy of the request is answered.
pub const REPLY_MATCH_WAIT: Duration = Duration::from_millis(250);

/// Under the Cyclone mapping, how long the first reply to a client waits after its reader
/// matched: many [`crate::qos::REPAIR_HEARTBEAT`]s, so that a heartbeat of the reply writer
/// reached the client first (module docs).
pub const FIRST_REPLY_SETTLE: Duration = Duration::from_millis(100);

/// How often a waiting reply looks at the matches again.
const MATCH_POLL: Duration = Duration::from_millis(2);

/// Clients whose reader did not match within [`REPLY_MATCH_WAIT`] are not waited for again
/// (a participant that only writes requests must not hold the node up on each); the set is
/// emptied when it holds this many. So is the set of clients answered.
const CLIENTS_MAX: usize = 1024;

/// The remote readers that writers of one participant have matched, as ros2-client's
/// spinner reports them.
pub(crate) struct ReaderMatches {
    matched: Mutex<HashSet<String>>,
    given_up: Mutex<HashSet<[u8; 8]>>,
}

impl ReaderMatches {
    /// Starts following `node`'s graph events (the node's spinner must run); `None` when
    /// the node has no spinner or the thread cannot start.
    pub(crate) fn follow(node: &Node) -> Option<Arc<ReaderMatches>> {
        let events = node.status_receiver()?;
        let matches = Arc::new(ReaderMatches {
            matched: Mutex::new(HashSet::new()),
            given_up: Mutex::new(HashSet::new()),
        });
        let follower = Arc::clone(&matches);
        // Ends when the channel closes: when the node and its spinner are gone.
        std::thread::Builder::new()
            .name("reader matches".into())
            .spawn(move || {
                smol::block_on(async move {
                    while let Ok(event) = events.recv().await {
                        follower.note(event);
                    }
                })
            })
            .map_err(|e| tracing::warn!(error = %e, "no thread to follow reader matches"))
            .ok()?;
        Some(matches)
    }

    fn note(&self, event: NodeEvent) {
        let mut matched = self.matched.lock().expect("reader matches");
        match event {
            NodeEvent::Graph(GraphEvent::EntityDeclared(e))
                if e.kind == EntityKind::Subscription =>
            {
                matched.insert(e.node_name);
            }
            NodeEvent::Graph(GraphEvent::EntityUndeclared(e))
                if e.kind == EntityKind::Subscription =>
            {
                matched.remove(&e.node_name);
            }
            _ => {}
        }
    }

    fn is_matched(&self, reader: GUID) -> bool {
        // The spinner names a matched reader `guid:{GUID:?}` (ros2-client's `guid_entity`).
        let name = format!("guid:{reader:?}");
        self.matched.lock().expect("reader matches").contains(&name)
    }
}

/// A ros2-client [`Server`] (reached through `Deref`) whose [`reply`](ServiceServer::reply)
/// waits, up to [`REPLY_MATCH_WAIT`], until the asking client's reply reader is matched.
pub struct ServiceServer<Req: Message, Resp: Message> {
    server: Server<Req, Resp>,
    reply_topic: String,
    matches: Option<Arc<ReaderMatches>>,
    participant: DomainParticipant,
    /// Under the Cyclone mapping: the clients answered so far (their first reply settled).
    answered: Option<Mutex<HashSet<[u8; 8]>>>,
}

impl<Req: Message, Resp: Message> Deref for ServiceServer<Req, Resp> {
    type Target = Server<Req, Resp>;
    fn deref(&self) -> &Server<Req, Resp> {
        &self.server
    }
}

impl<Req, Resp> ServiceServer<Req, Resp>
where
    Req: Message + 'static,
    Resp: Message + 'static,
{
    pub(crate) fn new(
        server: Server<Req, Resp>,
        reply_topic: String,
        matches: Option<Arc<ReaderMatches>>,
        participant: DomainParticipant,
        cyclone: bool,
    ) -> Self {
        ServiceServer {
            server,
            reply_topic,
            matches,
            participant,
            answered: cyclone.then(|| Mutex::new(HashSet::new())),
        }
    }

    /// The DDS topic the replies are written on (`rr/<service>Reply`).
    pub fn reply_topic(&self) -> &str {
        &self.reply_topic
    }

    /// Whether a reader of the client that sent request `id` is matched to the reply writer.
    pub fn client_reader_matched(&self, id: &RmwRequestId) -> bool {
        let Some(matches) = &self.matches else {
            return true;
        };
        let client = client_key(id);
        self.participant.discovered_readers().iter().any(|r| {
            let guid = r.reader_proxy.remote_reader_guid;
            r.subscription_topic_data.topic_name() == &self.reply_topic
                && guid.to_bytes()[..8] == client
                && matches.is_matched(guid)
        })
    }

    /// Waits until the reply to request `id` can be taken (module docs): until
    /// [`client_reader_matched`](Self::client_reader_matched), at most [`REPLY_MATCH_WAIT`]
    /// (and not at all for a client that once did not match in time), then, under the Cyclone
    /// mapping and before a client's first reply, [`FIRST_REPLY_SETTLE`]. Whether the reader
    /// matched.
    pub async fn wait_for_client_reader(&self, id: &RmwRequestId) -> bool {
        let Some(matches) = &self.matches else {
            return true;
        };
        let client = client_key(id);
        if matches.given_up.lock().expect("given up").contains(&client) {
            return false;
        }
        let deadline = Instant::now() + REPLY_MATCH_WAIT;
        while !self.client_reader_matched(id) {
            if Instant::now() >= deadline {
                insert_bounded(&matches.given_up, client);
                return false;
            }
            smol::Timer::after(MATCH_POLL).await;
        }
        if let Some(answered) = &self.answered {
            if !answered.lock().expect("answered").contains(&client) {
                smol::Timer::after(FIRST_REPLY_SETTLE).await;
                insert_bounded(answered, client);
            }
        }
        true
    }
}

fn insert_bounded(set: &Mutex<HashSet<[u8; 8]>>, client: [u8; 8]) {
    let mut set = set.lock().expect("client set");
    if set.len() >= CLIENTS_MAX {
        set.clear();
    }
    set.insert(client);
}

/// The first 8 bytes of the asking client's GUID as ros2-client gives it: the request
/// writer's GUID under the Enhanced mapping; under the Cyclone mapping its first 8 bytes are
/// the request writer's and the rest is the header's client id, so only these 8 are kept.
fn client_key(id: &RmwRequestId) -> [u8; 8] {
    let bytes = id.writer_gid.to_bytes16();
    let mut key = [0; 8];
    key.copy_from_slice(&bytes[..8]);
    key
}
