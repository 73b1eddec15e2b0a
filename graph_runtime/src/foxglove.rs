//! The Foxglove live sink (feature `foxglove`): a Foxglove WebSocket server, from the
//! `foxglove` crate, that serves ROS 2 messages as the bags hold them: a channel per topic
//! with message encoding `cdr`, schema encoding `ros2msg`, the bag's schema name (the ROS
//! type) and schema text, each message's CDR bytes (encapsulation header included) and its
//! stamp (sim time, ns) as the message time. `arena_sim_node --foxglove` logs every message it
//! publishes to one; `evolver_node replay BAG --foxglove` plays a bag's messages to one at
//! their recorded timing. Foxglove (the app, or Studio) connects to `ws://HOST:PORT`.
//!
//! **Two subprotocol names.** The crate's server negotiates only `foxglove.sdk.v1` (and
//! `foxglove.sdk.v1.1`); older clients (Foxglove Studio 1.48, the npm `@foxglove/ws-protocol`
//! 0.8 client) offer only `foxglove.websocket.v1`, the same protocol under its old name, and
//! would get HTTP 400. So the sink's public port is a small bridge ([`FoxgloveSink::start`]):
//! it reads each connection's HTTP upgrade request, renames an offered
//! `foxglove.websocket.v1` (when no `foxglove.sdk.v1*` is offered) to `foxglove.sdk.v1`, hands
//! the connection to the crate's server on an ephemeral 127.0.0.1 port, renames the answer's
//! protocol back, then copies bytes both ways untouched.
//!
//! **Latched topics.** The protocol has no durability: a client gets what is logged after it
//! subscribed. For a channel made `latched` (the transient-local topics: `tf_static`,
//! `arena_markers`), the sink keeps the last message and sends it to each new
//! subscriber at once, as a transient-local DDS writer with keep-last 1 does, so a viewer
//! that joins a running trial still resolves the sensor frames and draws the arena.
//!
//! **Loopback.** [`FoxgloveAddress`] (`[HOST:]PORT`) binds 127.0.0.1 when no host is given, and
//! [`FoxgloveAddress::resolve`] refuses a host that is not a loopback address unless the
//! caller says it means it (`--foxglove-remote`): the sink has no authentication.

use std::collections::{BTreeMap, HashMap};
use std::io;
use std::net::{SocketAddr, TcpListener, TcpStream, ToSocketAddrs};
use std::str::FromStr;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::thread;
use std::time::{Duration, Instant};

use foxglove::websocket::{ChannelView, Client, ServerListener};
use foxglove::{
    ChannelBuilder, ChannelId, Context, PartialMetadata, RawChannel, Schema, WebSocketServer,
};
use snn_msgs::{cdr, RosMessage};

mod bridge;
use bridge::bridge;
pub use bridge::rename_offer;

/// The subprotocol the `foxglove` crate's server negotiates.
pub const SDK_SUBPROTOCOL: &str = "foxglove.sdk.v1";
/// The same protocol's older name, the only one Foxglove Studio 1.48 and the npm
/// `@foxglove/ws-protocol` 0.8 client offer; the bridge serves it (module docs).
pub const LEGACY_SUBPROTOCOL: &str = "foxglove.websocket.v1";
/// Message encoding of every channel.
pub const MESSAGE_ENCODING: &str = "cdr";
/// Schema encoding of every channel (rosbag2's MCAP schemas).
pub const SCHEMA_ENCODING: &str = "ros2msg";
/// The port of `--foxglove` when only a host is meant: Foxglove's usual 8765.
pub const DEFAULT_PORT: u16 = 8765;
/// How long a player keeps the sink after its last message: the server drops what its
/// clients' queues still hold when it stops, and a client that keeps up has them in well
/// under this.
pub const DRAIN: Duration = Duration::from_secs(1);
/// Messages the crate's server queues for a client before it drops the oldest (the crate's
/// default, a few seconds of a trial's topics at robot speed).
pub const BACKLOG: usize = 1024;
/// The largest factor [`FoxgloveSink::start_at_rate`] scales [`BACKLOG`] by.
const MAX_BACKLOG_SCALE: f64 = 64.0;
/// Largest HTTP upgrade request or answer head the bridge reads.
const MAX_HEAD: usize = 16 * 1024;

/// Why the sink could not start or a channel could not be made.
#[derive(Debug, thiserror::Error)]
pub enum FoxgloveError {
    /// `--foxglove` is not `[HOST:]PORT`.
    #[error("--foxglove wants [HOST:]PORT (e.g. 8765 or 127.0.0.1:8765), not {0:?}")]
    BadAddress(String),
    /// The host does not resolve.
    #[error("--foxglove host {host:?}: {source}")]
    Resolve {
        /// The host given.
        host: String,
        /// The resolver's error.
        source: io::Error,
    },
    /// A host that is not a loopback address, without the caller's consent.
    #[error(
        "--foxglove {host}: {addr} is not a loopback address, and the Foxglove sink has no \
         authentication; give --foxglove-remote as well to serve it there"
    )]
    NotLoopback {
        /// The host given.
        host: String,
        /// What it resolved to.
        addr: SocketAddr,
    },
    /// Binding the port failed.
    #[error("Foxglove sink: cannot listen on {addr}: {source}")]
    Bind {
        /// The address.
        addr: SocketAddr,
        /// The OS error.
        source: io::Error,
    },
    /// The foxglove crate refused (its server, or a channel).
    #[error("Foxglove sink: {0}")]
    Foxglove(#[from] foxglove::FoxgloveError),
    /// A message did not encode.
    #[error("Foxglove sink: encoding a message on {topic}: {reason}")]
    Encode {
        /// The topic.
        topic: String,
        /// What went wrong.
        reason: String,
    },
}

/// `--foxglove [HOST:]PORT`: where the sink listens. `8765` is `127.0.0.1:8765`; a host may be
/// a name, an IPv4 address or a bracketed IPv6 one (`[::1]:8765`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FoxgloveAddress {
    /// The host, `127.0.0.1` when none was given.
    pub host: String,
    /// The port (0: any free one, printed at start).
    pub port: u16,
}

impl FromStr for FoxgloveAddress {
    type Err = FoxgloveError;
    fn from_str(s: &str) -> Result<Self, FoxgloveError> {
        let bad = || FoxgloveError::BadAddress(s.to_string());
        let (host, port) = match s.rsplit_once(':') {
            // a bare IPv6 address without brackets or port is not taken for HOST:PORT
            Some((h, _)) if h.contains(':') && !(h.starts_with('[') && h.ends_with(']')) => {
                return Err(bad())
            }
            Some((h, p)) => (h.trim_start_matches('[').trim_end_matches(']'), p),
            None => ("127.0.0.1", s),
        };
        if host.is_empty() {
            return Err(bad());
        }
        let port = port.parse::<u16>().map_err(|_| bad())?;
        Ok(FoxgloveAddress {
            host: host.to_string(),
            port,
        })
    }
}

impl FoxgloveAddress {
    /// The socket address to bind: the host's first address, refused when it is not a
    /// loopback one unless `allow_remote`.
    pub fn resolve(&self, allow_remote: bool) -> Result<SocketAddr, FoxgloveError> {
        let addr = (self.host.as_str(), self.port)
            .to_socket_addrs()
            .map_err(|source| FoxgloveError::Resolve {
                host: self.host.clone(),
                source,
            })?
            .next()
            .ok_or_else(|| FoxgloveError::Resolve {
                host: self.host.clone(),
                source: io::Error::new(io::ErrorKind::NotFound, "no address"),
            })?;
        if !addr.ip().is_loopback() && !allow_remote {
            return Err(FoxgloveError::NotLoopback {
                host: self.host.clone(),
                addr,
            });
        }
        Ok(addr)
    }
}

/// The last message of a latched channel: its bytes and time.
type Latch = Arc<Mutex<Option<(Vec<u8>, u64)>>>;

/// Counts subscriptions, so a player can wait for its first viewer, and sends a latched
/// channel's last message to each new subscriber.
#[derive(Default)]
struct Subscriptions {
    count: Mutex<u64>,
    changed: Condvar,
    latched: Mutex<HashMap<ChannelId, (Arc<RawChannel>, Latch)>>,
}

impl ServerListener for Subscriptions {
    fn on_subscribe(&self, client: Client, channel: ChannelView) {
        let latched = lock(&self.latched).get(&channel.id()).cloned();
        if let Some((raw, latch)) = latched {
            if let Some((data, time)) = lock(&latch).as_ref() {
                raw.log_with_meta_to_sink(
                    data,
                    PartialMetadata {
                        log_time: Some(*time),
                    },
                    client.sink_id(),
                );
            }
        }
        *lock(&self.count) += 1;
        self.changed.notify_all();
    }
}

/// A lock, also when another thread panicked while holding it (the data stays usable).
fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// A running Foxglove sink (module docs). Dropping it stops the server and the bridge.
pub struct FoxgloveSink {
    context: Arc<Context>,
    server: Option<foxglove::WebSocketServerHandle>,
    address: SocketAddr,
    subscriptions: Arc<Subscriptions>,
    stop: Arc<AtomicBool>,
}

impl std::fmt::Debug for FoxgloveSink {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FoxgloveSink")
            .field("address", &self.address)
            .finish_non_exhaustive()
    }
}

/// One topic of a [`FoxgloveSink`].
#[derive(Clone)]
pub struct SinkChannel {
    raw: Arc<RawChannel>,
    latch: Option<Latch>,
}

impl std::fmt::Debug for SinkChannel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SinkChannel")
            .field("topic", &self.raw.topic())
            .field("latched", &self.latch.is_some())
            .finish()
    }
}

impl SinkChannel {
    /// Sends a message's CDR bytes (with their encapsulation header) stamped `time_ns`; a
    /// latched channel also keeps it for later subscribers.
    pub fn log_cdr(&self, data: &[u8], time_ns: u64) {
        if let Some(latch) = &self.latch {
            *lock(latch) = Some((data.to_vec(), time_ns));
        }
        self.raw.log_with_meta(
            data,
            PartialMetadata {
                log_time: Some(time_ns),
            },
        );
    }

    /// Encodes `msg` as the bag writer does ([`snn_msgs::cdr::to_cdr`]) and sends it stamped
    /// `time_ns`. Nothing is encoded while no client subscribes, unless the channel is latched.
    pub fn log<T: RosMessage>(&self, msg: &T, time_ns: u64) -> Result<(), FoxgloveError> {
        if !self.raw.has_sinks() && self.latch.is_none() {
            return Ok(());
        }
        let data = cdr::to_cdr(msg).map_err(|e| FoxgloveError::Encode {
            topic: self.raw.topic().to_string(),
            reason: e.to_string(),
        })?;
        self.log_cdr(&data, time_ns);
        Ok(())
    }

    /// Sends a message of any of the topic table's types, encoded as the bag writer does
    /// ([`snn_msgs::AnyMessage::to_cdr`]), stamped `time_ns`; as [`SinkChannel::log`], nothing
    /// is encoded while no client subscribes, unless the channel is latched.
    pub fn log_any(&self, msg: &snn_msgs::AnyMessage, time_ns: u64) -> Result<(), FoxgloveError> {
        if !self.raw.has_sinks() && self.latch.is_none() {
            return Ok(());
        }
        let data = msg.to_cdr().map_err(|e| FoxgloveError::Encode {
            topic: self.raw.topic().to_string(),
            reason: e.to_string(),
        })?;
        self.log_cdr(&data, time_ns);
        Ok(())
    }

    /// The channel's topic.
    pub fn topic(&self) -> &str {
        self.raw.topic()
    }
}

impl FoxgloveSink {
    /// Starts the crate's server on an ephemeral 127.0.0.1 port and the bridge on `addr`
    /// (module docs), named `name` in the server info.
    pub fn start(addr: SocketAddr, name: &str) -> Result<FoxgloveSink, FoxgloveError> {
        FoxgloveSink::start_with_backlog(addr, name, BACKLOG)
    }

    /// [`FoxgloveSink::start`] for a player that sends its messages `rate` times faster than
    /// recorded: each client's queue holds [`BACKLOG`] × `rate` messages (at most 64 times,
    /// at least once), so that a viewer that falls behind has the same seconds of slack
    /// before messages are dropped at any rate.
    pub fn start_at_rate(
        addr: SocketAddr,
        name: &str,
        rate: f64,
    ) -> Result<FoxgloveSink, FoxgloveError> {
        let scale = if rate.is_finite() {
            rate.clamp(1.0, MAX_BACKLOG_SCALE)
        } else {
            1.0
        };
        FoxgloveSink::start_with_backlog(addr, name, (BACKLOG as f64 * scale).ceil() as usize)
    }

    fn start_with_backlog(
        addr: SocketAddr,
        name: &str,
        backlog: usize,
    ) -> Result<FoxgloveSink, FoxgloveError> {
        let listener =
            TcpListener::bind(addr).map_err(|source| FoxgloveError::Bind { addr, source })?;
        let address = listener
            .local_addr()
            .map_err(|source| FoxgloveError::Bind { addr, source })?;
        let context = Context::new();
        let subscriptions = Arc::new(Subscriptions::default());
        let server = WebSocketServer::new()
            .name(name)
            .bind("127.0.0.1", 0)
            .context(&context)
            .supported_encodings([MESSAGE_ENCODING])
            .message_backlog_size(backlog)
            .listener(subscriptions.clone())
            .start_blocking()?;
        let inner = SocketAddr::from(([127, 0, 0, 1], server.port()));
        let stop = Arc::new(AtomicBool::new(false));
        let stop_bridge = stop.clone();
        thread::Builder::new()
            .name("foxglove-bridge".into())
            .spawn(move || {
                for client in listener.incoming() {
                    if stop_bridge.load(Ordering::Relaxed) {
                        break;
                    }
                    let Ok(client) = client else { continue };
                    let _ = thread::Builder::new()
                        .name("foxglove-conn".into())
                        .spawn(move || {
                            if let Err(e) = bridge(client, inner) {
                                tracing::debug!("Foxglove bridge connection: {e}");
                            }
                        });
                }
            })
            .map_err(|source| FoxgloveError::Bind { addr, source })?;
        Ok(FoxgloveSink {
            context,
            server: Some(server),
            address,
            subscriptions,
            stop,
        })
    }

    /// Where clients connect (the port is the real one when 0 was asked for).
    pub fn address(&self) -> SocketAddr {
        self.address
    }

    /// A channel for `topic` (absolute) of ROS type `ros_type` with `schema_text`, the
    /// `ros2msg` text a bag holds for it; `latched`: its last message goes to each new
    /// subscriber (module docs).
    pub fn channel(
        &self,
        topic: &str,
        ros_type: &str,
        schema_text: &str,
        metadata: BTreeMap<String, String>,
        latched: bool,
    ) -> Result<SinkChannel, FoxgloveError> {
        let raw = ChannelBuilder::new(topic)
            .context(&self.context)
            .message_encoding(MESSAGE_ENCODING)
            .schema(Schema::new(
                ros_type,
                SCHEMA_ENCODING,
                schema_text.as_bytes().to_vec(),
            ))
            .metadata(metadata)
            .build_raw()?;
        let latch = latched.then(Latch::default);
        if let Some(latch) = &latch {
            lock(&self.subscriptions.latched).insert(raw.id(), (raw.clone(), latch.clone()));
        }
        Ok(SinkChannel { raw, latch })
    }

    /// A channel for `topic` (absolute) of type `T`, with the schema text and type hash the
    /// bag writer gives it ([`RosMessage::schema_text`], [`snn_msgs::TypeInfo::type_hash`]),
    /// latched when `qos` is transient-local.
    pub fn channel_for<T: RosMessage>(
        &self,
        topic: &str,
        qos: &snn_msgs::Qos,
    ) -> Result<SinkChannel, FoxgloveError> {
        let hash = T::INFO.type_hash().unwrap_or_default();
        self.channel(
            topic,
            T::ROS_TYPE,
            &T::schema_text(),
            BTreeMap::from([("topic_type_hash".to_string(), hash)]),
            qos.durability == snn_msgs::topics::Durability::TransientLocal,
        )
    }

    /// Waits until some client has subscribed to some channel, at most `limit` (forever with
    /// `None`); whether one did.
    pub fn wait_for_subscriber(&self, limit: Option<Duration>) -> bool {
        let deadline = limit.map(|l| Instant::now() + l);
        let mut count = lock(&self.subscriptions.count);
        while *count == 0 {
            let wait = match deadline {
                Some(d) => match d.checked_duration_since(Instant::now()) {
                    Some(w) if !w.is_zero() => w,
                    _ => return false,
                },
                None => Duration::from_secs(3600),
            };
            count = self
                .subscriptions
                .changed
                .wait_timeout(count, wait)
                .unwrap_or_else(|e| e.into_inner())
                .0;
        }
        true
    }

    /// Connected clients now.
    pub fn client_count(&self) -> usize {
        self.server.as_ref().map_or(0, |s| s.client_count())
    }
}

impl Drop for FoxgloveSink {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        // wakes the bridge's accept so that it sees the flag
        let _ = TcpStream::connect_timeout(&self.address, Duration::from_millis(100));
        if let Some(server) = self.server.take() {
            server.stop().detach_all();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn addresses_default_to_loopback_and_refuse_others_without_consent() {
        let a: FoxgloveAddress = "8765".parse().unwrap();
        assert_eq!((a.host.as_str(), a.port), ("127.0.0.1", 8765));
        assert!(a.resolve(false).unwrap().ip().is_loopback());
        let b: FoxgloveAddress = "[::1]:9000".parse().unwrap();
        assert_eq!((b.host.as_str(), b.port), ("::1", 9000));
        let c: FoxgloveAddress = "0.0.0.0:8765".parse().unwrap();
        assert!(matches!(
            c.resolve(false),
            Err(FoxgloveError::NotLoopback { .. })
        ));
        assert_eq!(c.resolve(true).unwrap().port(), 8765);
        for bad in ["", "x", ":80", "host:", "1:2:3", "70000"] {
            assert!(bad.parse::<FoxgloveAddress>().is_err(), "{bad}");
        }
    }

    #[test]
    fn only_a_legacy_only_offer_is_renamed() {
        let req =
            "GET / HTTP/1.1\r\nHost: x\r\nsec-websocket-protocol: foxglove.websocket.v1\r\n\r\n";
        let (out, legacy) = rename_offer(req);
        assert!(legacy);
        assert!(out.contains("sec-websocket-protocol: foxglove.sdk.v1\r\n"));
        assert!(out.ends_with("\r\n\r\n"));
        let both = "GET / HTTP/1.1\r\nSec-WebSocket-Protocol: foxglove.websocket.v1, foxglove.sdk.v1\r\n\r\n";
        assert_eq!(rename_offer(both), (both.to_string(), false));
        let none = "GET / HTTP/1.1\r\nHost: x\r\n\r\n";
        assert_eq!(rename_offer(none), (none.to_string(), false));
    }
}
