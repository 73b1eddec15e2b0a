//! Publishing one robot step of a [`Trial`] on the sim's topics. The messages themselves come
//! from the library's [`snn_arena::messages::sensor_messages`] and its run's
//! [`LiveView`] (one encoding for the node and the in-process bag recorder); this file only
//! chooses topics and publishes: on DDS, and with `--foxglove` also to the Foxglove live sink
//! (`graph_runtime::foxglove`), every message on the same topic, stamped with its sim time.

use graph_runtime::foxglove::{FoxgloveSink, SinkChannel};
use graph_runtime::publish_or_drop;
use graph_runtime::GraphNode;
use ros2_client::{Message, Publisher};
use snn_arena::live_view::LiveView;
use snn_arena::messages::sensor_messages;
use snn_arena::{Trial, ROBOT_STEP_SECONDS};
use snn_msgs::{topics, RosMessage, Topic};
use snn_msgs::{
    Bumper, Clock, Illuminance, MarkerArray, Odometry, Path, Range, SensorFrame, TFMessage,
    TrialStatus,
};

/// Nanoseconds of sim time per robot step (64 ms).
pub const STEP_NS: u64 = (ROBOT_STEP_SECONDS * 1e9 + 0.5) as u64;

/// Which topics a step is published on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum TopicSet {
    /// Every sim topic of INTERFACES.md (ps*, ls*, bumper, sensor_frame, odom, clock,
    /// trial_status, and the live view: tf, tf_static, arena_markers, path).
    All,
    /// Only sensor_frame, and trial_status at step 0, a phase switch, the end and every
    /// [`FRAME_STATUS_EVERY`] steps (the lock-step minimum; faster).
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
    set: TopicSet,
    /// Frame set: the phase of the last trial_status sent (see [`Outputs::step`]).
    status_phase: std::cell::Cell<u8>,
}

/// Frame set: trial_status goes out at step 0, at a phase switch, at the end, and every this
/// many steps between (so a subscriber sees progress; the evolver's stall limit is seconds).
pub const FRAME_STATUS_EVERY: u64 = 64;

impl Outputs {
    /// Creates every publisher on `node`, and a channel of `fox` for each.
    pub fn new(
        node: &mut GraphNode,
        set: TopicSet,
        fox: Option<&FoxgloveSink>,
    ) -> anyhow::Result<Outputs> {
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
            set,
            status_phase: std::cell::Cell::new(0),
        })
    }

    /// Replaces every DDS publisher with one on `node` (a new participant, after the old one
    /// stopped); the Foxglove channels and the frame set's status phase stay.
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

    /// Publishes the current step of `trial`: its sensors (unless the trial is over), pose,
    /// clock, the run's live view (`live`, fed every step; with every topic only) and status
    /// (the status last, so a subscriber that sees `done` has seen the rest).
    pub fn step(&self, trial_id: u32, trial: &Trial, live: &mut LiveView) -> anyhow::Result<()> {
        let obs = trial.observation();
        let status = trial.status();
        let stamp = obs.step * STEP_NS;
        let m = sensor_messages(obs, &status, trial_id, stamp);
        if self.set == TopicSet::All {
            self.clock.send(m.clock, stamp)?;
            self.odom.send(m.odom, stamp)?;
            let view = live.observe(obs, &status, stamp);
            self.tf.send(view.tf, stamp)?;
            if let Some(mounts) = view.tf_static {
                self.tf_static.send(mounts, stamp)?;
            }
            if let Some(markers) = view.markers {
                self.markers.send(markers, stamp)?;
            }
            if let Some(path) = view.path {
                self.path.send(path, stamp)?;
            }
        }
        if !trial.is_done() {
            if self.set == TopicSet::All {
                for (k, (range, lux)) in m.ps.into_iter().zip(m.ls).enumerate() {
                    self.ps[k].send(range, stamp)?;
                    self.ls[k].send(lux, stamp)?;
                }
                self.bumper.send(m.bumper, stamp)?;
            }
            self.frame.send(m.sensor_frame, stamp)?;
        }
        // With every topic, a status per step (INTERFACES.md). With the frame set only what a
        // client needs: the first phase-2 status (its step = steps in phase 1), the final one,
        // and a heartbeat: one DDS write fewer per step.
        let wanted = self.set == TopicSet::All
            || obs.step == 0
            || obs.phase != self.status_phase.get()
            || trial.is_done()
            || obs.step.is_multiple_of(FRAME_STATUS_EVERY);
        if wanted {
            self.status_phase.set(obs.phase);
            self.status.send(m.trial_status, stamp)?;
        }
        Ok(())
    }

    /// Re-sends the sensor frame of the current step (lock-step, answer overdue).
    pub fn resend_frame(&self, trial_id: u32, trial: &Trial) -> anyhow::Result<()> {
        let obs = trial.observation();
        let m = sensor_messages(obs, &trial.status(), trial_id, obs.step * STEP_NS);
        self.frame.send(m.sensor_frame, obs.step * STEP_NS)
    }
}
