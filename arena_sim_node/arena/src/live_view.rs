//! The live view of a run: what RViz or Foxglove needs to draw it in 3-D, as standard ROS 2
//! messages (INTERFACES.md): `tf` (`odom` → `base_link`, every robot step, the pose `odom`
//! carries), `tf_static` (`base_link` → each sensor's frame, at the run's start, so the
//! `Range` and `Illuminance` frame ids resolve), `arena_markers` (walls, bulb, the task's
//! zones, the robot's body and a text with trial, phase, step and fitness) and `path` (the
//! run's trajectory in `odom`).
//!
//! One [`LiveView`] per run, fed every observation in order; like [`crate::messages`] it is
//! used by the `arena_sim` node and by the evolver's in-process bag recorder, so both hold
//! the same messages. Markers and path go out when [`live_view_due`] says (the run's first
//! and final observation, a phase switch, and every [`LIVE_VIEW_EVERY`] steps), not every
//! step: a path holding every pose so far, sent every step, would grow a bag with the square
//! of the run's length. The path keeps a pose every [`PATH_POSE_EVERY`] steps, and the
//! current one when it is sent. Pure: no DDS, no clock.
//!
//! ```
//! use snn_arena::live_view::LiveView;
//! use snn_arena::{ArenaReading, Task, Trial};
//! let trial = Trial::new(Task::TMaze, 3);
//! let mut view = LiveView::start(Task::TMaze, &ArenaReading::spec(), 0);
//! let m = view.observe(trial.observation(), &trial.status(), 0);
//! assert_eq!(m.tf.transforms[0].child_frame_id, "base_link");
//! assert_eq!(m.tf_static.unwrap().transforms.len(), 6);
//! assert!(m.markers.is_some() && m.path.is_some());
//! ```

use snn_msgs::{
    ColorRGBA, Header, Marker, MarkerArray, Path, Point, Pose as PoseMsg, PoseStamped, Quaternion,
    TFMessage, Time, Transform, TransformStamped, Vector3,
};

use crate::geometry::Arena;
use crate::messages::{BASE_FRAME, IR_FRAMES, LIGHT_FRAMES, ODOM_FRAME};
use crate::reading::ArenaReading;
use crate::robot::{Pose, BODY_RADIUS};
use crate::sensors::MOUNTS;
use crate::task::{Task, PHOTOTAXIS_GOAL};
use crate::trial::{Observation, TrialProgress};

/// Markers and path are sent every this many robot steps (≈ 1 s of sim time), besides the
/// run's first and final observation and a phase switch.
pub const LIVE_VIEW_EVERY: u64 = 16;
/// The path keeps one pose every this many robot steps (≈ 0.5 s, a few cm of travel).
pub const PATH_POSE_EVERY: u64 = 8;
/// Height of the drawn walls, m.
const WALL_HEIGHT: f64 = 0.05;

/// Whether markers and path go out at observation `step` (`phase_switched`: its phase is not
/// the one before; `done`: the run's final observation).
pub fn live_view_due(step: u64, phase_switched: bool, done: bool) -> bool {
    step == 0 || phase_switched || done || step.is_multiple_of(LIVE_VIEW_EVERY)
}

/// The live-view messages of one observation: `tf` always, the rest when due.
#[derive(Debug, Clone, PartialEq)]
pub struct LiveMessages {
    /// `tf`: `odom` → `base_link`.
    pub tf: TFMessage,
    /// `tf_static`: the sensors' mounts (the run's first observation only).
    pub tf_static: Option<TFMessage>,
    /// `arena_markers`, when [`live_view_due`].
    pub markers: Option<MarkerArray>,
    /// `path`, when [`live_view_due`].
    pub path: Option<Path>,
}

/// One run's live view (see module docs).
#[derive(Debug, Clone)]
pub struct LiveView {
    trial_id: u32,
    /// The markers that do not change during the run (walls, bulb, zones, robot body).
    scene: Vec<Marker>,
    poses: Vec<PoseStamped>,
    last_phase: Option<u8>,
}

fn header(stamp: Time, frame: &str) -> Header {
    Header {
        stamp,
        frame_id: frame.to_string(),
    }
}

fn colour(r: f32, g: f32, b: f32, a: f32) -> ColorRGBA {
    ColorRGBA { r, g, b, a }
}

fn point(x: f64, y: f64, z: f64) -> Point {
    Point { x, y, z }
}

fn pose_msg(pose: &Pose) -> PoseMsg {
    PoseMsg {
        position: point(pose.x, pose.y, 0.0),
        orientation: Quaternion::from_yaw(pose.heading),
    }
}

fn marker(ns: &str, id: i32, kind: i32, frame: &str) -> Marker {
    Marker {
        header: header(Time::default(), frame),
        ns: ns.to_string(),
        id,
        kind,
        action: Marker::ADD,
        pose: PoseMsg::default(),
        ..Marker::default()
    }
}

/// A flat translucent box over the rectangle `(x0, y0)`–`(x1, y1)`.
fn zone(id: i32, (x0, y0): (f64, f64), (x1, y1): (f64, f64)) -> Marker {
    let mut m = marker("zones", id, Marker::CUBE, ODOM_FRAME);
    m.pose.position = point((x0 + x1) / 2.0, (y0 + y1) / 2.0, 0.001);
    m.scale = Vector3 {
        x: x1 - x0,
        y: y1 - y0,
        z: 0.002,
    };
    m.color = colour(1.0, 0.85, 0.3, 0.4);
    m
}

fn label(id: i32, text: &str, x: f64, y: f64) -> Marker {
    let mut m = marker("labels", id, Marker::TEXT_VIEW_FACING, ODOM_FRAME);
    m.pose.position = point(x, y, 0.1);
    m.scale.z = 0.08;
    m.color = colour(0.1, 0.1, 0.1, 1.0);
    m.text = text.to_string();
    m
}

/// The markers of `task`'s arena under `reading` that stay for the whole run.
fn scene_markers(task: Task, reading: &ArenaReading) -> Vec<Marker> {
    let arena = Arena::for_reading(task, reading);
    let mut walls = marker("walls", 0, Marker::LINE_LIST, ODOM_FRAME);
    walls.scale.x = 0.01;
    walls.color = colour(0.2, 0.2, 0.2, 1.0);
    walls.pose.position.z = WALL_HEIGHT / 2.0;
    walls.points = arena
        .walls()
        .iter()
        .flat_map(|w| [point(w.a.x, w.a.y, 0.0), point(w.b.x, w.b.y, 0.0)])
        .collect();
    let bulb_at = arena.bulb();
    let mut bulb = marker("bulb", 0, Marker::SPHERE, ODOM_FRAME);
    bulb.pose.position = point(bulb_at.x, bulb_at.y, 0.05);
    bulb.scale = Vector3 {
        x: 0.06,
        y: 0.06,
        z: 0.06,
    };
    bulb.color = colour(1.0, 0.75, 0.0, 1.0);
    let mut body = marker("robot", 0, Marker::CYLINDER, BASE_FRAME);
    body.pose.position.z = 0.025;
    body.scale = Vector3 {
        x: 2.0 * BODY_RADIUS,
        y: 2.0 * BODY_RADIUS,
        z: 0.05,
    };
    body.color = colour(0.2, 0.5, 0.9, 0.9);
    body.frame_locked = true;
    let mut out = vec![walls, bulb, body];
    match task {
        Task::TMaze => {
            let edge = reading.reward_zone_edge();
            out.push(zone(0, (-1.0, 0.2), (-edge, 1.0)));
            out.push(zone(1, (edge, 0.2), (1.0, 1.0)));
            out.push(label(0, "R1", -(1.0 + edge) / 2.0, 0.6));
            out.push(label(1, "R2 (goal)", (1.0 + edge) / 2.0, 0.6));
        }
        Task::Phototaxis => {
            // x + y > 1.6 inside the arena: the triangle (0.6, 1), (1, 1), (1, 0.6).
            let low = PHOTOTAXIS_GOAL - 1.0;
            let mut goal = marker("zones", 0, Marker::TRIANGLE_LIST, ODOM_FRAME);
            goal.scale = Vector3 {
                x: 1.0,
                y: 1.0,
                z: 1.0,
            };
            goal.color = colour(1.0, 0.85, 0.3, 0.4);
            goal.points = vec![
                point(low, 1.0, 0.001),
                point(1.0, 1.0, 0.001),
                point(1.0, low, 0.001),
            ];
            out.push(goal);
            out.push(label(0, "goal", 0.85, 0.85));
        }
    }
    out
}

/// `base_link` → each sensor's frame (x along the sensor's axis), stamped `stamp`.
fn sensor_mounts(stamp: Time) -> TFMessage {
    let frames = IR_FRAMES
        .iter()
        .zip(MOUNTS)
        .chain(LIGHT_FRAMES.iter().zip(MOUNTS));
    TFMessage {
        transforms: frames
            .map(|(frame, m)| TransformStamped {
                header: header(stamp, BASE_FRAME),
                child_frame_id: frame.to_string(),
                transform: Transform {
                    translation: Vector3 {
                        x: m.x,
                        y: m.y,
                        z: 0.0,
                    },
                    rotation: Quaternion::from_yaw(m.axis),
                },
            })
            .collect(),
    }
}

impl LiveView {
    /// The view of run `trial_id` of `task` under `reading`.
    pub fn start(task: Task, reading: &ArenaReading, trial_id: u32) -> LiveView {
        LiveView {
            trial_id,
            scene: scene_markers(task, reading),
            poses: Vec::new(),
            last_phase: None,
        }
    }

    /// The messages of the next observation `obs` with run status `status`, stamped
    /// `stamp_ns` (sim time, ns, as [`crate::messages::sensor_messages`] stamps it).
    pub fn observe(
        &mut self,
        obs: &Observation,
        status: &TrialProgress,
        stamp_ns: u64,
    ) -> LiveMessages {
        let stamp = Time::from_nanos(stamp_ns);
        let tf = TFMessage {
            transforms: vec![TransformStamped {
                header: header(stamp, ODOM_FRAME),
                child_frame_id: BASE_FRAME.to_string(),
                transform: Transform {
                    translation: Vector3 {
                        x: obs.pose.x,
                        y: obs.pose.y,
                        z: 0.0,
                    },
                    rotation: Quaternion::from_yaw(obs.pose.heading),
                },
            }],
        };
        let first = self.last_phase.is_none();
        let switched = self.last_phase.is_some_and(|p| p != obs.phase);
        self.last_phase = Some(obs.phase);
        let here = PoseStamped {
            header: header(stamp, ODOM_FRAME),
            pose: pose_msg(&obs.pose),
        };
        let due = live_view_due(obs.step, switched, status.done);
        let on_grid = obs.step.is_multiple_of(PATH_POSE_EVERY);
        if on_grid {
            self.poses.push(here.clone());
        }
        let path = due.then(|| {
            let mut poses = self.poses.clone();
            if !on_grid {
                poses.push(here);
            }
            Path {
                header: header(stamp, ODOM_FRAME),
                poses,
            }
        });
        LiveMessages {
            tf,
            tf_static: first.then(|| sensor_mounts(stamp)),
            markers: due.then(|| self.markers(status, stamp)),
            path,
        }
    }

    /// The scene's markers stamped `stamp`, and the text of `status`.
    fn markers(&self, status: &TrialProgress, stamp: Time) -> MarkerArray {
        let mut text = label(0, "", 0.0, -1.12);
        text.ns = "trial".to_string();
        text.scale.z = 0.07;
        text.text = format!(
            "{} trial {}  phase {}  step {}  fitness {:.1}{}",
            status.task.as_str(),
            self.trial_id,
            status.phase,
            status.step,
            status.fitness,
            if status.done { "  (done)" } else { "" }
        );
        let mut markers: Vec<Marker> = self.scene.iter().cloned().chain([text]).collect();
        for m in &mut markers {
            m.header.stamp = stamp;
        }
        MarkerArray { markers }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trial::Trial;
    use crate::WheelSpeeds;

    /// A whole T-maze run: a tf per observation equal to the pose; the sensors' mounts once;
    /// markers and path exactly when due; the path's poses every 8 steps plus the current
    /// one, ending at the robot; the text follows the status.
    #[test]
    fn a_run_gives_tf_every_step_and_the_rest_when_due() {
        let mut trial = Trial::new(Task::TMaze, 11);
        let mut view = LiveView::start(Task::TMaze, &ArenaReading::spec(), 4);
        let mut seen = Vec::new();
        let mut last_phase = 1;
        loop {
            let obs = *trial.observation();
            let status = trial.status();
            let m = view.observe(&obs, &status, obs.step * 64_000_000);
            let t = &m.tf.transforms[0];
            assert_eq!(
                (t.transform.translation.x, t.transform.translation.y),
                (obs.pose.x, obs.pose.y)
            );
            assert_eq!(m.tf_static.is_some(), obs.step == 0);
            let due = live_view_due(obs.step, obs.phase != last_phase, status.done);
            last_phase = obs.phase;
            assert_eq!((m.markers.is_some(), m.path.is_some()), (due, due));
            if let Some(p) = &m.path {
                let end = p.poses.last().unwrap().pose.position;
                assert_eq!((end.x, end.y), (obs.pose.x, obs.pose.y));
                assert_eq!(
                    p.poses.len() as u64,
                    obs.step / PATH_POSE_EVERY
                        + 1
                        + u64::from(!obs.step.is_multiple_of(PATH_POSE_EVERY))
                );
                let text = m.markers.as_ref().unwrap().markers.last().unwrap();
                assert!(
                    text.text.contains(&format!("step {}", obs.step)),
                    "{}",
                    text.text
                );
                assert!(text.text.contains("trial 4"));
                seen.push(obs.step);
            }
            if trial.is_done() {
                break;
            }
            trial.step(WheelSpeeds::new(2.0, 2.6));
        }
        assert_eq!(seen[0], 0);
        assert!(seen.contains(&16) && seen.contains(&trial.observation().step));
    }

    /// The zones follow the task: R1 and R2 boxes in the T-maze's cross-bar at the reading's
    /// edge, the phototaxis goal triangle; walls as many line pairs as the arena has walls.
    #[test]
    fn the_scene_is_the_tasks_arena() {
        let tmaze = scene_markers(Task::TMaze, &ArenaReading::spec());
        let zones: Vec<&Marker> = tmaze.iter().filter(|m| m.ns == "zones").collect();
        assert_eq!(zones.len(), 2);
        assert!((zones[0].pose.position.x - (-0.9)).abs() < 1e-12);
        assert!((zones[1].scale.x - 0.2).abs() < 1e-12);
        let walls = &tmaze[0];
        let arena = Arena::for_task(Task::TMaze);
        assert_eq!(walls.points.len(), 2 * arena.walls().len());
        let photo = scene_markers(Task::Phototaxis, &ArenaReading::spec());
        let goal = photo.iter().find(|m| m.ns == "zones").unwrap();
        assert_eq!(goal.kind, Marker::TRIANGLE_LIST);
        assert!(goal
            .points
            .iter()
            .all(|p| p.x + p.y >= PHOTOTAXIS_GOAL - 1e-12));
    }
}
