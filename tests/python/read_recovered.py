"""Reads a bag recovered by `evolver_node bag reindex` with the two independent readers and
prints, as JSON, what each saw: message count, per-topic counts, first and last log time,
the `trial` metadata record, the sum of the decoded `trial_status.step` fields (so that every
message is decoded, not only counted).

usage: read_recovered.py BAG_DIR DISTRO MSGS_DIR
  rosbags AnyReader on the folder (metadata.yaml) and on the bare .mcap;
  mcap + mcap_ros2 DecoderFactory with validate_crcs=True (decodes from the schema text)."""

import json
import sys
from collections import Counter
from pathlib import Path

from rosmsg_plain import typestore


def summary(items):
    counts = Counter(topic for topic, _, _ in items)
    times = [t for _, t, _ in items]
    return {
        'message_count': len(items),
        'topics': dict(sorted(counts.items())),
        'first_ns': min(times) if times else None,
        'last_ns': max(times) if times else None,
        'status_step_sum': sum(step for _, _, step in items if step is not None),
    }


def with_rosbags(source, store):
    from rosbags.highlevel import AnyReader
    with AnyReader([source], default_typestore=store) as reader:
        items = []
        for conn, timestamp, raw in reader.messages():
            msg = reader.deserialize(raw, conn.msgtype)
            step = int(msg.step) if conn.msgtype == 'snn_msgs/msg/TrialStatus' else None
            items.append((conn.topic, timestamp, step))
        out = summary(items)
        out['header_message_count'] = reader.message_count
        return out


def with_mcap(path):
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory
    with open(path, 'rb') as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()], validate_crcs=True)
        items = []
        for schema, channel, message, decoded in reader.iter_decoded_messages(log_time_order=False):
            step = int(decoded.step) if schema.name == 'snn_msgs/msg/TrialStatus' else None
            items.append((channel.topic, message.log_time, step))
        out = summary(items)
        out['statistics_message_count'] = reader.get_summary().statistics.message_count
        out['trial'] = {m.name: dict(m.metadata) for m in reader.iter_metadata()}.get('trial')
        return out


def main():
    bag, distro, msgs_dir = Path(sys.argv[1]), sys.argv[2], Path(sys.argv[3])
    store = typestore(distro, msgs_dir)
    mcaps = sorted(bag.glob('*.mcap'))
    if len(mcaps) != 1:
        sys.exit(f'expected one .mcap in {bag}, found {mcaps}')
    print(json.dumps({
        'rosbags_folder': with_rosbags(bag, store),
        'rosbags_mcap': with_rosbags(mcaps[0], store),
        'mcap_ros2': with_mcap(mcaps[0]),
    }))


if __name__ == '__main__':
    main()
