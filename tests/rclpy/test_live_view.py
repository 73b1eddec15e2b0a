"""The live view as RViz or Foxglove reads it, with real rclpy: a lock-step trial's `/tf`
(odom -> base_link), the sensors' mounts on the latched `/tf_static`, the latched arena
markers and the run's path. No tf2 library is on the Python package registry for Jazzy, so
the transform is looked up as tf2's buffer does: the dynamic and static transforms by child
frame, chained from a Range message's frame to `odom` at the message's stamp. Under a
namespace the pair keeps its own tree (`/w0/tf`, frames unprefixed)."""

import math

from geometry_msgs.msg import Quaternion
from nav_msgs.msg import Odometry, Path
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import Range
from snn_msgs.msg import TrialStatus
from snn_msgs.srv import SetGenome, StartTrial
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import Marker, MarkerArray

from conftest import ROOT, STARTUP_S, genome_text

# MODEL.md §5: the IR sensor at e-puck position 0 sits 30 mm ahead and 10 mm right of the
# centre, its axis 17.2 degrees right of the heading.
PS0_MOUNT = (0.030, -0.010, math.radians(-17.2))
SENSOR_FRAMES = ["ps0", "ps2", "ps5", "ls0", "ls2", "ls5"]
# tf2_ros' listener QoS: /tf reliable volatile depth 100, /tf_static reliable transient-local.
TF_QOS = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
LATCHED_QOS = QoSProfile(
    depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL
)


def yaw(q: Quaternion) -> float:
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def stamp_ns(stamp) -> int:
    return stamp.sec * 1_000_000_000 + stamp.nanosec


class TfBuffer:
    """What tf2's buffer keeps, for a planar tree: per child frame its parent and, by stamp,
    (x, y, yaw); static transforms hold at every stamp."""

    def __init__(self):
        self.dynamic = {}
        self.static = {}

    def add(self, message, static):
        for t in message.transforms:
            v, q = t.transform.translation, t.transform.rotation
            entry = (t.header.frame_id, (v.x, v.y, yaw(q)))
            if static:
                self.static[t.child_frame_id] = entry
            else:
                self.dynamic.setdefault(t.child_frame_id, {})[stamp_ns(t.header.stamp)] = entry

    def lookup(self, target, source, at_ns):
        """`source`'s origin and x axis in `target` at `at_ns`: (x, y, yaw), or None when the
        chain does not resolve (tf2's lookup_transform(target, source, time))."""
        x, y, th = 0.0, 0.0, 0.0
        frame = source
        while frame != target:
            if frame in self.static:
                parent, (px, py, pth) = self.static[frame]
            elif at_ns in self.dynamic.get(frame, {}):
                parent, (px, py, pth) = self.dynamic[frame][at_ns]
            else:
                return None
            x, y = px + math.cos(pth) * x - math.sin(pth) * y, py + math.sin(pth) * x + math.cos(pth) * y
            th += pth
            frame = parent
        return x, y, th


def start_lockstep_trial(ros, task, seed, trial_id):
    set_genome = ros.node.create_client(SetGenome, "/snn_controller/set_genome")
    start_trial = ros.node.create_client(StartTrial, "/arena_sim/start_trial")
    request = SetGenome.Request()
    request.genome_json = genome_text("phototaxis-unipolar-solver.genome.json")
    request.synapse_type = "unipolar"
    assert ros.call(set_genome, request).accepted
    request = StartTrial.Request()
    request.task = task
    request.seed = seed
    request.trial_id = trial_id
    request.mode = "lockstep"
    answer = ros.call(start_trial, request)
    assert answer.accepted, answer


def test_tf_resolves_the_range_frames_and_markers_and_path_follow_the_trial(ros, start_node):
    start_node("arena_sim_node")
    start_node("snn_controller_node", "run")
    buffer = TfBuffer()
    odom, ranges, paths, statuses = {}, [], [], []
    ros.node.create_subscription(TFMessage, "/tf", lambda m: buffer.add(m, False), TF_QOS)
    ros.node.create_subscription(
        Odometry, "/odom", lambda m: odom.__setitem__(stamp_ns(m.header.stamp), m), 1000
    )
    ros.node.create_subscription(Range, "/ps0", ranges.append, 1000)
    ros.node.create_subscription(Path, "/path", paths.append, 100)
    ros.node.create_subscription(TrialStatus, "/trial_status", statuses.append, 1000)
    for topic in ("/tf", "/odom", "/ps0", "/path", "/trial_status"):
        ros.spin_until(lambda: ros.node.count_publishers(topic) > 0, STARTUP_S, f"{topic} matched")
    start_lockstep_trial(ros, "phototaxis", 3, 5)
    # about 17 000 callbacks (4236 steps of /tf, /odom, /ps0, /trial_status): more than 120 s
    # of rclpy at a load of 45
    ros.spin_until(lambda: any(s.done for s in statuses), 300.0, "the trial's end")
    # Under load rclpy takes what DDS already holds for seconds after it came: wait for the
    # final step's odometry and path (the path's current pose is the step's), not a time.
    end_ns = stamp_ns(statuses[-1].header.stamp)
    ros.spin_until(
        lambda: end_ns in odom and paths and stamp_ns(paths[-1].poses[-1].header.stamp) == end_ns,
        60.0,
        "the final step's /odom and /path",
    )

    # Latched: a viewer that joins after the trial still gets the mounts and the markers.
    markers = []
    ros.node.create_subscription(
        TFMessage, "/tf_static", lambda m: buffer.add(m, True), LATCHED_QOS
    )
    ros.node.create_subscription(MarkerArray, "/arena_markers", markers.append, LATCHED_QOS)
    ros.spin_until(
        lambda: set(SENSOR_FRAMES) <= buffer.static.keys() and markers,
        STARTUP_S,
        "the latched /tf_static and /arena_markers",
    )
    assert {buffer.static[f][0] for f in SENSOR_FRAMES} == {"base_link"}
    # rustdds 0.15.1 gives a late reader more of the history than keep-last 1 (54 of a trial's
    # arrays, oldest first, were seen here); the last to arrive is the newest, the final
    # step's. Wait for it, not a time (2 s was not enough at a load of 40).
    final_step = f"step {statuses[-1].step} "
    ros.spin_until(
        lambda: final_step in next(m.text for m in markers[-1].markers if m.ns == "trial"),
        60.0,
        "the final step's /arena_markers",
    )

    # Every Range frame resolves to odom at its stamp: the sensor where the robot's pose and
    # the mount put it.
    resolved = 0
    for r in ranges:
        at = stamp_ns(r.header.stamp)
        # A reader that falls behind loses what a keep-last writer overwrote: look up what
        # arrived, as a viewer does.
        if at not in odom or at not in buffer.dynamic.get("base_link", {}):
            continue
        got = buffer.lookup("odom", r.header.frame_id, at)
        assert got is not None, f"{r.header.frame_id} at {at} does not resolve"
        p = odom[at].pose.pose
        heading = yaw(p.orientation)
        mx, my, axis = PS0_MOUNT
        want = (
            p.position.x + math.cos(heading) * mx - math.sin(heading) * my,
            p.position.y + math.sin(heading) * mx + math.cos(heading) * my,
            heading + axis,
        )
        assert all(abs(a - b) < 1e-9 for a, b in zip(got, want)), (at, got, want)
        resolved += 1
    assert resolved >= 50, f"only {resolved} ps0 readings with their odometry"

    # The markers: the phototaxis arena, bulb at (1, 1), the goal, the final text.
    final = markers[-1].markers
    by_ns = {m.ns: m for m in final}
    assert {"walls", "bulb", "zones", "robot", "labels", "trial"} <= by_ns.keys(), by_ns.keys()
    assert by_ns["walls"].type == Marker.LINE_LIST and by_ns["walls"].header.frame_id == "odom"
    assert len(by_ns["walls"].points) == 16  # the outer square and the box: 8 walls
    bulb = by_ns["bulb"].pose.position
    assert (bulb.x, bulb.y) == (1.0, 1.0)
    assert by_ns["robot"].header.frame_id == "base_link"
    last = statuses[-1]
    assert f"trial 5  phase 1  step {last.step}  fitness {last.fitness:.1f}" in by_ns["trial"].text

    # The path: frame odom, ending where the robot ended.
    assert paths and all(p.header.frame_id == "odom" for p in paths)
    end = paths[-1].poses[-1]
    final_odom = odom[stamp_ns(end.header.stamp)].pose.pose.position
    assert (end.pose.position.x, end.pose.position.y) == (final_odom.x, final_odom.y)
    counts = [len(p.poses) for p in paths]
    assert counts == sorted(counts), counts


def test_a_namespaced_pair_keeps_its_own_tree(ros, start_node):
    start_node("arena_sim_node", "--ros-args", "-r", "__ns:=/w0")
    wanted = {
        "/w0/tf": "tf2_msgs/msg/TFMessage",
        "/w0/tf_static": "tf2_msgs/msg/TFMessage",
        "/w0/arena_markers": "visualization_msgs/msg/MarkerArray",
        "/w0/path": "nav_msgs/msg/Path",
    }

    def seen():
        return dict(ros.node.get_topic_names_and_types())

    ros.spin_until(lambda: wanted.keys() <= seen().keys(), STARTUP_S, "the namespaced live view")
    for name, type_name in wanted.items():
        assert seen()[name] == [type_name], name
    assert "/tf" not in seen()


def test_replay_publishes_the_shipped_bags_live_view(ros, start_node):
    """`evolver_node replay --publish` plays the bag's live view as `ros2 bag play` would:
    rclpy sees the sensors' mounts, the transforms, the markers and the path of the shipped
    T-maze run, ending where the run ended (step 2739, R2 reached)."""
    got = {"tf": [], "tf_static": [], "arena_markers": [], "path": []}
    types = {"tf": TFMessage, "tf_static": TFMessage, "arena_markers": MarkerArray, "path": Path}
    for name, kind in types.items():
        qos = QoSProfile(
            depth=5000,
            reliability=ReliabilityPolicy.RELIABLE,
            durability=(
                DurabilityPolicy.TRANSIENT_LOCAL
                if name in ("tf_static", "arena_markers")
                else DurabilityPolicy.VOLATILE
            ),
        )
        ros.node.create_subscription(kind, f"/{name}", got[name].append, qos)
    bag = ROOT / "bags" / "tmaze_unipolar"
    player = start_node(
        "evolver_node", "replay", bag, "--publish", "--rate", "10",
        "--topics", ",".join(types), "--wait-for-subscribers", "60", ready=False,
    )
    ros.spin_until(lambda: player.proc.poll() is not None, 120.0, "the replay's end")
    assert player.exit_code(5) == 0, player.stderr()
    # Under load rclpy takes what DDS already holds for seconds after it came: wait for the
    # run's last /tf (step 2739) and final markers, not a time.
    last_ns = 2739 * 64_000_000
    ros.spin_until(
        lambda: any(stamp_ns(t.header.stamp) == last_ns for m in got["tf"][-1:] for t in m.transforms)
        and got["arena_markers"] and "(done)" in got["arena_markers"][-1].markers[-1].text
        and got["path"] and stamp_ns(got["path"][-1].poses[-1].header.stamp) == last_ns,
        60.0,
        "the replay's last /tf, /arena_markers and /path",
    )
    mounts = {t.child_frame_id: t.header.frame_id for m in got["tf_static"] for t in m.transforms}
    assert mounts == {f: "base_link" for f in SENSOR_FRAMES}, mounts
    transforms = [t for m in got["tf"] for t in m.transforms]
    # 2740 sent, one a step. /tf is keep-last 100 (tf2_ros' broadcaster, and the bag's offered
    # QoS, which `ros2 bag play` uses too): a reader that falls more than 100 behind the
    # reliable writer may lose older ones, so the count is not asserted. What arrives is in
    # order, one per step, ending with the run's last step.
    steps = [stamp_ns(t.header.stamp) // 64_000_000 for t in transforms]
    assert all(stamp_ns(t.header.stamp) % 64_000_000 == 0 for t in transforms)
    assert steps == sorted(set(steps)) and steps[-1] == 2739, (len(steps), steps[-5:])
    assert {(t.header.frame_id, t.child_frame_id) for t in transforms} == {("odom", "base_link")}
    text = got["arena_markers"][-1].markers[-1].text
    assert "tmaze trial 0  phase 2  step 2739" in text and "(done)" in text, text
    end = got["path"][-1].poses[-1].pose.position
    last = transforms[-1].transform.translation
    assert (end.x, end.y) == (last.x, last.y)
