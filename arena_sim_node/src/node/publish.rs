//! The sim's publishers, and publishing what the state's reaction says. The messages and
//! which topics a step goes out on are [`super::state`]'s (the library's
//! `snn_arena::messages::sensor_messages` and its run's `LiveView`: one encoding for the node
//! and the in-process bag recorder); this file only holds the endpoints and publishes: on
//! DDS, and with `--foxglove` also to the Foxglove live sink (`graph_runtime::foxglove`),
//! every message on the same topic, stamped with its sim time.

use graph_runtime::foxglove::{FoxgloveSink, SinkChannel};
use graph_runtime::publish_or_drop;
use graph_runtime::GraphNode;
use ros2_client::{Message, Publisher};
use snn_msgs::{topics, RosMessage, Topic};
use snn_msgs::{
    Bumper, Clock, Illuminance, MarkerArray, Odometry, Path, Range, SensorFrame, TFMessage,
    TrialStatus,
};

use super::state::{Message as Out, Stamped};

/// Which topics a step is published on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum TopicSet {
    /// Every sim topic of INTERFACES.md (ps*, ls*, bumper, sensor_frame, odom, clock,
    /// trial_status, and the live view: tf, tf_static, arena_markers, path).
    All,
    /// Only sensor_frame, and trial_status at step 0, a phase switch, the end and every
    /// [`super::state::FRAME_STATUS_EVERY`] steps (the lock-step minimum; faster).
    Frame,
}

/// One topic's outputs: its DDS publisher and, with `--foxglove`, its sink channel.
pub struct Output<T: Message> {
    dds: Publisher<T>,
    fox: Option<SinkChannel>,
    /// The topic's relative name, for the log when a message is dropped.
    name: &'static str,
}

impl<T: Message + RosMessage> Output<T> {
    fn new(
        node: &mut GraphNode,
        topic: &Topic<T>,
        fox: Option<&FoxgloveSink>,
    ) -> anyhow::Result<Output<T>> {
        let fox = match fox {
            Some(sink) => {
                let name = node.name(topic.name())?.to_string();
                Some(sink.channel_for::<T>(&name, &topic.qos())?)
            }
            None => None,
        };
        Ok(Output {
            dds: node.publish_to(topic)?,
            fox,
            name: topic.name(),
        })
    }

    /// A new DDS publisher on `node` (a new participant's); the sink channel stays.
    fn renew(&mut self, node: &mut GraphNode, topic: &Topic<T>) -> anyhow::Result<()> {
        self.dds = node.publish_to(topic)?;
        Ok(())
    }

    /// Publishes `msg` (stamped `stamp_ns`, sim time) on DDS and to the sink.
    fn send(&self, msg: T, stamp_ns: u64) -> anyhow::Result<()> {
        if let Some(fox) = &self.fox {
            fox.log(&msg, stamp_ns)?;
        }
        Ok(publish_or_drop(&self.dds, msg, self.name)?)
    }
}

/// The sim's publishers. Fields drop before the node that owns their participant.
pub struct Outputs {
    ps: [Output<Range>; 3],
    ls: [Output<Illuminance>; 3],
    bumper: Output<Bumper>,
    frame: Output<SensorFrame>,
    odom: Output<Odometry>,
    clock: Output<Clock>,
    status: Output<TrialStatus>,
    tf: Output<TFMessage>,
    tf_static: Output<TFMessage>,
    markers: Output<MarkerArray>,
    path: Output<Path>,
}

impl Outputs {
    /// Creates every publisher on `node`, and a channel of `fox` for each.
    pub fn new(node: &mut GraphNode, fox: Option<&FoxgloveSink>) -> anyhow::Result<Outputs> {
        let ps = [
            Output::new(node, &topics::PS0, fox)?,
            Output::new(node, &topics::PS2, fox)?,
            Output::new(node, &topics::PS5, fox)?,
        ];
        let ls = [
            Output::new(node, &topics::LS0, fox)?,
            Output::new(node, &topics::LS2, fox)?,
            Output::new(node, &topics::LS5, fox)?,
        ];
        Ok(Outputs {
            ps,
            ls,
            bumper: Output::new(node, &topics::BUMPER, fox)?,
            frame: Output::new(node, &topics::SENSOR_FRAME, fox)?,
            odom: Output::new(node, &topics::ODOM, fox)?,
            clock: Output::new(node, &topics::CLOCK, fox)?,
            status: Output::new(node, &topics::TRIAL_STATUS, fox)?,
            tf: Output::new(node, &topics::TF, fox)?,
            tf_static: Output::new(node, &topics::TF_STATIC, fox)?,
            markers: Output::new(node, &topics::ARENA_MARKERS, fox)?,
            path: Output::new(node, &topics::PATH, fox)?,
        })
    }

    /// Replaces every DDS publisher with one on `node` (a new participant, after the old one
    /// stopped); the Foxglove channels stay.
    pub fn renew(&mut self, node: &mut GraphNode) -> anyhow::Result<()> {
        for (output, topic) in self
            .ps
            .iter_mut()
            .zip([&topics::PS0, &topics::PS2, &topics::PS5])
        {
            output.renew(node, topic)?;
        }
        for (output, topic) in self
            .ls
            .iter_mut()
            .zip([&topics::LS0, &topics::LS2, &topics::LS5])
        {
            output.renew(node, topic)?;
        }
        self.bumper.renew(node, &topics::BUMPER)?;
        self.frame.renew(node, &topics::SENSOR_FRAME)?;
        self.odom.renew(node, &topics::ODOM)?;
        self.clock.renew(node, &topics::CLOCK)?;
        self.status.renew(node, &topics::TRIAL_STATUS)?;
        self.tf.renew(node, &topics::TF)?;
        self.tf_static.renew(node, &topics::TF_STATIC)?;
        self.markers.renew(node, &topics::ARENA_MARKERS)?;
        self.path.renew(node, &topics::PATH)?;
        Ok(())
    }

    /// Publishes one message of a reaction on its topic.
    pub fn send(&self, stamped: Stamped) -> anyhow::Result<()> {
        let t = stamped.stamp_ns;
        match stamped.message {
            Out::Range(k, m) => self.ps[k].send(m, t),
            Out::Illuminance(k, m) => self.ls[k].send(m, t),
            Out::Bumper(m) => self.bumper.send(m, t),
            Out::Frame(m) => self.frame.send(m, t),
            Out::Odom(m) => self.odom.send(m, t),
            Out::Clock(m) => self.clock.send(m, t),
            Out::Status(m) => self.status.send(m, t),
            Out::Tf(m) => self.tf.send(m, t),
            Out::TfStatic(m) => self.tf_static.send(m, t),
            Out::Markers(m) => self.markers.send(m, t),
            Out::Path(m) => self.path.send(m, t),
        }
    }
}
