"""Reads a bag written by snn_bag with two independent readers and compares every message,
metadata record and attachment with the values the Rust test expected.

usage: check_bag.py BAG_DIR EXPECTED_JSON DISTRO MSGS_DIR
  rosbags AnyReader on the folder (metadata.yaml) and on the bare .mcap, typestore of DISTRO;
  mcap + mcap_ros2 DecoderFactory with validate_crcs=True (decodes from the bag's schema text).
Prints one line per check; exits non-zero with the differences when anything disagrees."""

import json
import sys
from pathlib import Path

from rosmsg_plain import differences, plain, typestore


def check_rosbags(source, expected, store, problems, label):
    from rosbags.highlevel import AnyReader
    with AnyReader([source], default_typestore=store) as reader:
        conns = {c.topic: c for c in reader.connections}
        for item in expected['messages']:
            conn = conns.get(item['topic'])
            if conn is None:
                problems.append(f'{label}: no connection for {item["topic"]}')
            elif conn.msgtype != item['type']:
                problems.append(f'{label}: {item["topic"]} has type {conn.msgtype}, expected {item["type"]}')
        got = []
        for conn, timestamp, raw in reader.messages():
            msg = reader.deserialize(raw, conn.msgtype)
            got.append((conn.topic, conn.msgtype, timestamp, plain(msg)))
        compare(label, expected['messages'], got, problems)
        if label == 'rosbags folder':
            if reader.message_count != len(expected['messages']):
                problems.append(f'{label}: message_count {reader.message_count}')
            for conn in reader.connections:
                qos = [{'history': q.history.value, 'depth': q.depth, 'reliability': q.reliability.value,
                        'durability': q.durability.value, 'liveliness': q.liveliness.value}
                       for q in conn.ext.offered_qos_profiles]
                if qos != [expected['qos'][conn.topic]]:
                    problems.append(f'{label}: {conn.topic} qos {qos!r} != {expected["qos"][conn.topic]!r}')
                if conn.ext.serialization_format != 'cdr':
                    problems.append(f'{label}: {conn.topic} serialization {conn.ext.serialization_format}')
            if (reader.start_time, reader.end_time) != (expected['start_ns'], expected['end_ns'] + 1):
                problems.append(f'{label}: time range {reader.start_time}..{reader.end_time}')


def compare(label, expected, got, problems):
    if len(got) != len(expected):
        problems.append(f'{label}: {len(got)} messages, expected {len(expected)}')
    for want, (topic, msgtype, timestamp, value) in zip(expected, got):
        where = f'{label} {topic}@{timestamp}'
        if (topic, msgtype, timestamp) != (want['topic'], want['type'], want['log_time']):
            problems.append(f'{where}: expected {want["topic"]} {want["type"]}@{want["log_time"]}')
        problems.extend(f'{where}: {d}' for d in differences(want['value'], value))
    print(f'{label}: {len(got)} messages compared')


def check_mcap(mcap_path, expected, problems):
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory
    with open(mcap_path, 'rb') as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()], validate_crcs=True)
        header = reader.get_header()
        if header.profile != 'ros2':
            problems.append(f'mcap: profile {header.profile!r}')
        got = []
        for schema, channel, message, decoded in reader.iter_decoded_messages(log_time_order=False):
            if schema.encoding != 'ros2msg' or channel.message_encoding != 'cdr':
                problems.append(f'mcap: {channel.topic} encodings {schema.encoding}/{channel.message_encoding}')
            for key in ('offered_qos_profiles', 'topic_type_hash'):
                if key not in channel.metadata:
                    problems.append(f'mcap: {channel.topic} lacks channel metadata {key}')
            got.append((channel.topic, schema.name, message.log_time, plain(decoded)))
        compare('mcap_ros2', expected['messages'], got, problems)
        summary = reader.get_summary()
        if summary.statistics.message_count != len(expected['messages']):
            problems.append(f'mcap: statistics count {summary.statistics.message_count}')
        metadata = {m.name: dict(m.metadata) for m in reader.iter_metadata()}
        for name, values in expected['metadata'].items():
            if metadata.get(name) != values:
                problems.append(f'mcap: metadata {name} = {metadata.get(name)!r}, expected {values!r}')
        if 'rosbag2' not in metadata:
            problems.append('mcap: no rosbag2 metadata record')
        attachments = {a.name: (a.media_type, bytes(a.data)) for a in reader.iter_attachments()}
        for name, (media_type, text) in expected['attachments'].items():
            if attachments.get(name) != (media_type, text.encode()):
                problems.append(f'mcap: attachment {name} = {attachments.get(name)!r}')
        print(f'mcap: metadata {sorted(metadata)}, attachments {sorted(attachments)}')


def main():
    bag_dir, expected_path, distro, msgs_dir = Path(sys.argv[1]), Path(sys.argv[2]), sys.argv[3], Path(sys.argv[4])
    expected = json.loads(expected_path.read_text())
    store = typestore(distro, msgs_dir)
    problems = []
    mcap_files = sorted(bag_dir.glob('*.mcap'))
    if len(mcap_files) != 1:
        problems.append(f'bag folder holds {mcap_files}')
    else:
        check_rosbags(bag_dir, expected, store, problems, 'rosbags folder')
        check_rosbags(mcap_files[0], expected, store, problems, 'rosbags bare mcap')
        check_mcap(mcap_files[0], expected, problems)
    for p in problems:
        print('MISMATCH', p)
    sys.exit(1 if problems else 0)


if __name__ == '__main__':
    main()
