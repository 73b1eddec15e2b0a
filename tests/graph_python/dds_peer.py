#!/usr/bin/env python3
"""A non-Rust DDS peer (Eclipse Cyclone DDS, the stack under rmw_cyclonedds) acting as a robot
towards a Rust node in standard mode: it publishes sensor_msgs/Range on rt/ps0 and expects a
geometry_msgs/Twist on rt/cmd_vel for each one (graph_runtime's `pong --relay` answers
linear.x = range, angular.z = header.stamp.sec).

Types match by DDS type name (pkg::msg::dds_::Type_), fields in ROS 2 order, XCDR1. QoS:
reliable, volatile, keep-last 10 on both topics, as INTERFACES.md sets for the Rust side.
Discovery: loopback only, no multicast, unicast peer 127.0.0.1. Cyclone still sends a multicast
probe at start-up, so run this only inside a loopback-only namespace (scripts/in-netns.sh).

Prints one JSON line with what it saw and how long it took; exit 0 only if every answer matched.
Usage: dds_peer.py --domain 46 [--count 20] [--timeout 20]

Robot mode (`--robot`): a whole e-puck towards `snn_controller_node run --input standard` in
namespace NS: publishes the six sensor topics with their ROS 2 DDS names (rt/NS/ps0, ps2, ps5 as
sensor_msgs/Range in metres, rt/NS/ls0, ls2, ls5 as sensor_msgs/Illuminance in lux), the same
readings (--ranges, --lux) every 20 ms, and records every geometry_msgs/Twist on rt/NS/cmd_vel
and the step of every snn_msgs/NetworkActivity on rt/NS/network_activity. Prints
{"matched": ms} once every endpoint matched (the test then loads a genome, so the network's
first step comes after the match), then {"cmd_vel": [[linear.x, angular.z], ...], "steps": [...]}
once --count commands came.
Usage: dds_peer.py --robot --domain 64 --namespace w0 --ranges 0.02,nan,5 --lux 100,2000,0 [--count 40]

Intruder mode (`--intruder`): a participant without DDS Security credentials in namespace NS,
as rclpy on rmw_cyclonedds would be, for --seconds: it calls set_genome with --genome (the
rmw_cyclonedds request layout: 8 bytes of client GUID and the sequence number before the
request, on rq/NS/snn_controller/set_genomeRequest; replies on
rr/NS/snn_controller/set_genomeReply), publishes snn_msgs/SensorFrame on rt/NS/sensor_frame
(trial id and header.stamp.sec 4242, so an answer to it is known by its stamp), and forges
snn_msgs/WheelCommand on rt/NS/wheel_cmd and geometry_msgs/Twist on rt/NS/cmd_vel for every
step number. Prints one JSON line: the most endpoints of other participants each of its
writers and readers ever matched, the set_genome replies it got, and how many wheel_cmd
answers to its own frames it saw.
Usage: dds_peer.py --intruder --domain 105 --namespace w0 --genome G.json [--seconds 4]
"""

import argparse
import json
import os
import struct
import sys
import time
from dataclasses import dataclass

CYCLONE_CONFIG = """<CycloneDDS><Domain id="any">
  <General><Interfaces><NetworkInterface name="lo"/></Interfaces><AllowMulticast>false</AllowMulticast></General>
  <Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>30</MaxAutoParticipantIndex>
    <Peers><Peer address="127.0.0.1"/></Peers></Discovery>
</Domain></CycloneDDS>"""
os.environ["CYCLONEDDS_URI"] = CYCLONE_CONFIG

# Imported after CYCLONEDDS_URI is set: the library reads it when the first entity is created.
from cyclonedds.core import Qos, Policy  # noqa: E402
from cyclonedds.domain import DomainParticipant  # noqa: E402
from cyclonedds.idl import IdlStruct  # noqa: E402
from cyclonedds.internal import InvalidSample  # noqa: E402
import cyclonedds.idl.types as t  # noqa: E402
from cyclonedds.pub import DataWriter  # noqa: E402
from cyclonedds.sub import DataReader  # noqa: E402
from cyclonedds.topic import Topic  # noqa: E402
from cyclonedds.util import duration  # noqa: E402


@dataclass
class Time(IdlStruct, typename="builtin_interfaces::msg::dds_::Time_"):
    sec: t.int32
    nanosec: t.uint32


@dataclass
class Header(IdlStruct, typename="std_msgs::msg::dds_::Header_"):
    stamp: Time
    frame_id: str


@dataclass
class Range(IdlStruct, typename="sensor_msgs::msg::dds_::Range_"):
    """sensor_msgs/msg/Range of Iron/Jazzy (with variance)."""
    header: Header
    radiation_type: t.uint8
    field_of_view: t.float32
    min_range: t.float32
    max_range: t.float32
    range: t.float32
    variance: t.float32


@dataclass
class Vector3(IdlStruct, typename="geometry_msgs::msg::dds_::Vector3_"):
    x: t.float64
    y: t.float64
    z: t.float64


@dataclass
class Twist(IdlStruct, typename="geometry_msgs::msg::dds_::Twist_"):
    linear: Vector3
    angular: Vector3


@dataclass
class Illuminance(IdlStruct, typename="sensor_msgs::msg::dds_::Illuminance_"):
    header: Header
    illuminance: t.float64
    variance: t.float64


@dataclass
class NetworkActivity(IdlStruct, typename="snn_msgs::msg::dds_::NetworkActivity_"):
    header: Header
    step: t.uint64
    output_spikes: t.array[t.uint32, 2]
    mean_weight: t.float64
    weight_changes: t.uint32
    lrs_synapses: t.uint32


@dataclass
class SensorFrame(IdlStruct, typename="snn_msgs::msg::dds_::SensorFrame_"):
    header: Header
    step: t.uint64
    trial_id: t.uint32
    phase: t.uint8
    light: t.array[t.float64, 3]
    ir: t.array[t.float64, 3]
    bump_left: bool
    bump_right: bool


@dataclass
class WheelCommand(IdlStruct, typename="snn_msgs::msg::dds_::WheelCommand_"):
    header: Header
    step: t.uint64
    left: t.float64
    right: t.float64
    action: str


@dataclass
class SetGenomeRequest(IdlStruct, typename="snn_msgs::srv::dds_::SetGenome_Request_"):
    """rmw_cyclonedds' request header (the client GUID's last 8 bytes, the sequence number as
    high and low halves), then snn_msgs/srv/SetGenome's request."""
    client_guid: t.array[t.uint8, 8]
    sequence_high: t.int32
    sequence_low: t.uint32
    genome_json: str
    synapse_type: str
    low_low: str
    reading: str
    # no trial named (issue 32's trial identity): frames of any trial are stepped
    for_trial: bool
    trial_id: t.uint32


@dataclass
class SetGenomeReply(IdlStruct, typename="snn_msgs::srv::dds_::SetGenome_Response_"):
    client_guid: t.array[t.uint8, 8]
    sequence_high: t.int32
    sequence_low: t.uint32
    accepted: bool
    message: str
    genome_id: str


RESEND_S = 0.2
INTRUDER_STAMP = 4242


def data(samples):
    """The samples that carry data: a reader also takes metadata-only samples (InvalidSample,
    e.g. when a writer's liveliness changes or it goes away), which have no fields."""
    return [s for s in samples if not isinstance(s, InvalidSample)]


def as_float32(x):
    return struct.unpack("<f", struct.pack("<f", x))[0]


def wait_until(predicate, deadline):
    while time.monotonic() < deadline:
        if predicate():
            return True
        time.sleep(0.005)
    return False


def floats(text):
    return [float(v) for v in text.split(",")]


def robot(args, qos):
    """The robot mode (see the module doc)."""
    ns = args.namespace.strip("/")
    deadline = time.monotonic() + args.timeout
    start = time.monotonic()
    dp = DomainParticipant(args.domain)
    ranges, lux = floats(args.ranges), floats(args.lux)
    ps = [(DataWriter(dp, Topic(dp, f"rt/{ns}/ps{k}", Range), qos=qos), k) for k in (0, 2, 5)]
    ls = [(DataWriter(dp, Topic(dp, f"rt/{ns}/ls{k}", Illuminance), qos=qos), k) for k in (0, 2, 5)]
    cmd = DataReader(dp, Topic(dp, f"rt/{ns}/cmd_vel", Twist), qos=qos)
    act = DataReader(dp, Topic(dp, f"rt/{ns}/network_activity", NetworkActivity), qos=qos)
    writers = [w for w, _ in ps + ls]
    matched = wait_until(lambda: all(w.get_publication_matched_status().current_count > 0 for w in writers)
                         and cmd.get_subscription_matched_status().current_count > 0
                         and act.get_subscription_matched_status().current_count > 0, deadline)
    if not matched:
        print(json.dumps({"error": "the controller's endpoints did not all match"}), flush=True)
        return 2
    print(json.dumps({"matched": round((time.monotonic() - start) * 1e3, 1)}), flush=True)
    commands, steps = [], []
    stamp = 0
    while len(commands) < args.count and time.monotonic() < deadline:
        stamp += 1
        for (w, k), r in zip(ps, ranges):
            w.write(Range(Header(Time(stamp, 0), f"ps{k}"), 1, 0.26, 0.005, 0.07, r, 0.0))
        for (w, k), v in zip(ls, lux):
            w.write(Illuminance(Header(Time(stamp, 0), f"ls{k}"), v, 0.0))
        t_end = time.monotonic() + 0.02
        while time.monotonic() < t_end:
            commands.extend([tw.linear.x, tw.angular.z] for tw in data(cmd.take(N=64)))
            steps.extend(a.step for a in data(act.take(N=64)))
            time.sleep(0.002)
    print(json.dumps({"cmd_vel": commands[:args.count], "steps": steps}), flush=True)
    return 0 if len(commands) >= args.count else 1


def intruder(args, qos):
    """The intruder mode (see the module doc)."""
    ns = args.namespace.strip("/")
    genome = open(args.genome, encoding="utf-8").read()
    # Its own wheel_cmd writer and reader must not match each other: only other participants
    # count in "matched".
    qos = Qos(*qos, Policy.IgnoreLocal.Participant)
    dp = DomainParticipant(args.domain)
    frames = DataWriter(dp, Topic(dp, f"rt/{ns}/sensor_frame", SensorFrame), qos=qos)
    wheels = DataWriter(dp, Topic(dp, f"rt/{ns}/wheel_cmd", WheelCommand), qos=qos)
    twists = DataWriter(dp, Topic(dp, f"rt/{ns}/cmd_vel", Twist), qos=qos)
    requests = DataWriter(dp, Topic(dp, f"rq/{ns}/snn_controller/set_genomeRequest", SetGenomeRequest), qos=qos)
    replies = DataReader(dp, Topic(dp, f"rr/{ns}/snn_controller/set_genomeReply", SetGenomeReply), qos=qos)
    answers = DataReader(dp, Topic(dp, f"rt/{ns}/wheel_cmd", WheelCommand), qos=qos)
    writers = {"sensor_frame": frames, "wheel_cmd": wheels, "cmd_vel": twists, "set_genome_request": requests}
    readers = {"set_genome_reply": replies, "wheel_cmd": answers}
    matched = {f"writer {k}": 0 for k in writers} | {f"reader {k}": 0 for k in readers}
    guid = list(os.getpid().to_bytes(4, "little") + b"intr")
    got_replies, answered_frames, sent = [], 0, {"frames": 0, "wheel_cmd": 0, "cmd_vel": 0, "set_genome": 0}
    step, seq = 0, 0
    start = time.monotonic()
    next_request = start
    while time.monotonic() - start < args.seconds:
        for k, w in writers.items():
            matched[f"writer {k}"] = max(matched[f"writer {k}"], w.get_publication_matched_status().current_count)
        for k, r in readers.items():
            matched[f"reader {k}"] = max(matched[f"reader {k}"], r.get_subscription_matched_status().current_count)
        stamp = Header(Time(INTRUDER_STAMP, 0), "intruder")
        frames.write(SensorFrame(stamp, step, INTRUDER_STAMP, 0, [0.5, 0.5, 0.5], [0.1, 0.1, 0.1], False, False))
        wheels.write(WheelCommand(Header(Time(0, 0), ""), step, 1.0, -1.0, "forged"))
        twists.write(Twist(Vector3(0.0, 0.0, 0.0), Vector3(0.0, 0.0, 3.0)))
        sent["frames"] += 1
        sent["wheel_cmd"] += 1
        sent["cmd_vel"] += 1
        if time.monotonic() >= next_request:
            seq += 1
            requests.write(SetGenomeRequest(guid, 0, seq, genome, args.synapse, "", "", False, 0))
            sent["set_genome"] += 1
            next_request = time.monotonic() + 0.2
        for r in data(replies.take(N=16)):
            got_replies.append({"accepted": bool(r.accepted), "message": r.message})
        answered_frames += sum(1 for a in data(answers.take(N=64)) if a.header.stamp.sec == INTRUDER_STAMP)
        step = (step + 1) % 4000
        time.sleep(0.002)
    report = {"seconds": args.seconds, "sent": sent, "matched": matched, "set_genome_replies": got_replies,
              "frames_answered": answered_frames}
    print(json.dumps(report), flush=True)
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--domain", type=int, required=True)
    ap.add_argument("--count", type=int, default=20)
    ap.add_argument("--timeout", type=float, default=20.0)
    ap.add_argument("--robot", action="store_true", help="robot mode against a standard-mode controller")
    ap.add_argument("--intruder", action="store_true", help="an uncredentialed participant against a worker pair")
    ap.add_argument("--genome", help="intruder: the genome JSON file its set_genome sends")
    ap.add_argument("--synapse", default="unipolar", help="intruder: set_genome's synapse_type")
    ap.add_argument("--seconds", type=float, default=4.0, help="intruder: how long it sends")
    ap.add_argument("--namespace", default="/")
    ap.add_argument("--ranges", default="0.02,0.05,0.07", help="ps0,ps2,ps5 in metres")
    ap.add_argument("--lux", default="100,200,300", help="ls0,ls2,ls5 in lux")
    args = ap.parse_args()

    qos = Qos(Policy.Reliability.Reliable(duration(milliseconds=100)), Policy.Durability.Volatile,
              Policy.History.KeepLast(10))
    if args.robot:
        return robot(args, qos)
    if args.intruder:
        if not args.genome:
            ap.error("--intruder needs --genome")
        return intruder(args, qos)
    start = time.monotonic()
    deadline = start + args.timeout
    dp = DomainParticipant(args.domain)
    writer = DataWriter(dp, Topic(dp, "rt/ps0", Range), qos=qos)
    reader = DataReader(dp, Topic(dp, "rt/cmd_vel", Twist), qos=qos)
    matched = wait_until(lambda: writer.get_publication_matched_status().current_count > 0
                         and reader.get_subscription_matched_status().current_count > 0, deadline)
    matched_ms = (time.monotonic() - start) * 1e3
    if not matched:
        print(json.dumps({"error": "no Rust peer matched rt/ps0 and rt/cmd_vel", "after_ms": matched_ms}))
        return 2

    # Matching is per direction: our reader may see the Rust writer before that writer has
    # matched our reader, and a volatile writer drops what it publishes before the match. So a
    # reading without its answer is sent again after RESEND_S; answers carry stamp.sec (= i),
    # so late duplicates are recognised and skipped.
    answers, mismatches, rtts, resends = 0, [], [], 0
    for i in range(1, args.count + 1):
        value = 0.01 * i
        sample = Range(Header(Time(i, 0), "ps0"), 1, 0.26, 0.005, 0.07, value, 0.0)
        first_sent = time.monotonic()
        sent = first_sent - RESEND_S
        got = None
        while got is None and time.monotonic() < deadline:
            if time.monotonic() - sent >= RESEND_S:
                if sent > first_sent - RESEND_S:
                    resends += 1
                writer.write(sample)
                sent = time.monotonic()
            for twist in data(reader.take(N=10)):
                if twist.angular.z == float(i):
                    got = twist
            if got is None:
                time.sleep(0.0002)
        if got is None:
            break
        rtts.append((time.monotonic() - sent) * 1e3)
        answers += 1
        # range travels as float32; the Rust side widens it to float64 exactly
        if got.linear.x != as_float32(value):
            mismatches.append({"sent": i, "got_x": got.linear.x})
    rtts.sort()
    report = {"matched_ms": round(matched_ms, 1), "sent": args.count, "answers": answers, "resends": resends,
              "mismatches": mismatches,
              "rtt_ms_p50": round(rtts[len(rtts) // 2], 3) if rtts else None}
    print(json.dumps(report))
    return 0 if answers == args.count and not mismatches else 1


if __name__ == "__main__":
    sys.exit(main())
