"""REP-2016 type hashes in the bags, equal to those colcon's build of msgs/ generates (issue 28).

For the shipped bag (bags/tmaze_unipolar) and a bag the release ``evolver_node record`` writes
now, every topic's type hash, as metadata.yaml states it (``type_description_hash``, read with
PyYAML) and as its MCAP channel carries it (``topic_type_hash``, read with the ``mcap``
package's reader), equals the ``hash_string`` the rosidl generator wrote for the topic's type
in ``share/<package>/msg/<Type>.json``, looked up on AMENT_PREFIX_PATH as rclpy finds its
types: the colcon-built snn_msgs and tf2_msgs, and the Jazzy wheels' standard interfaces.
Nothing here reads the bag with the project's own code, nor hashes anything itself.
(Discovery carries no type hash: docs/model-notes/graph.md, "Type hashes (REP-2016)".)
"""

import json
import os
import pathlib
import subprocess

import yaml
from mcap.reader import make_reader

from conftest import ROOT, binary, GENOMES

SHIPPED = ROOT / "bags" / "tmaze_unipolar"


def generated_hash(ros_type):
    """The rosidl generator's hash of ``pkg/msg/Type``, from the first prefix that has it."""
    package, kind, name = ros_type.split("/")
    for prefix in os.environ["AMENT_PREFIX_PATH"].split(os.pathsep):
        path = pathlib.Path(prefix) / "share" / package / kind / f"{name}.json"
        if path.is_file():
            description = json.loads(path.read_text())
            for entry in description["type_hashes"]:
                if entry["type_name"] == ros_type:
                    return entry["hash_string"]
            raise AssertionError(f"{path} has no hash of {ros_type}")
    raise AssertionError(f"no generated type description of {ros_type} on AMENT_PREFIX_PATH")


def bag_hashes(bag):
    """``{topic: (type, metadata.yaml's hash, the MCAP channel's hash)}`` of the bag folder."""
    info = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    stated = {
        t["topic_metadata"]["name"]: (
            t["topic_metadata"]["type"],
            t["topic_metadata"].get("type_description_hash"),
        )
        for t in info["topics_with_message_count"]
    }
    channels = {}
    for file in info["relative_file_paths"]:
        with open(bag / file, "rb") as f:
            summary = make_reader(f).get_summary()
        for channel in summary.channels.values():
            channels[channel.topic] = channel.metadata.get("topic_type_hash")
    assert set(channels) == set(stated), (sorted(channels), sorted(stated))
    return {topic: (ros_type, h, channels[topic]) for topic, (ros_type, h) in stated.items()}


def check(bag):
    hashes = bag_hashes(bag)
    assert len(hashes) >= 18, sorted(hashes)
    types = set()
    for topic, (ros_type, in_yaml, in_mcap) in sorted(hashes.items()):
        want = generated_hash(ros_type)
        assert want.startswith("RIHS01_"), (ros_type, want)
        assert in_yaml == want, f"{bag.name} {topic} ({ros_type}): metadata.yaml {in_yaml}"
        assert in_mcap == want, f"{bag.name} {topic} ({ros_type}): MCAP channel {in_mcap}"
        types.add(ros_type)
    # the project's own types and the live view's are among them
    for ros_type in ("snn_msgs/msg/SensorFrame", "tf2_msgs/msg/TFMessage",
                     "visualization_msgs/msg/MarkerArray", "rosgraph_msgs/msg/Clock"):
        assert ros_type in types, sorted(types)


def test_the_shipped_bag_carries_the_generators_type_hashes():
    check(SHIPPED)


def test_a_bag_recorded_now_carries_the_generators_type_hashes(tmp_path):
    bag = tmp_path / "phototaxis"
    subprocess.run(
        [binary("evolver_node"), "record", "--task", "phototaxis",
         "--genome", GENOMES / "phototaxis-unipolar-solver.genome.json",
         "--seed", "1", bag],
        check=True, timeout=300, capture_output=True,
    )
    check(bag)
