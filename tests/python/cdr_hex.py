"""Serialises messages with rosbags' own serialize_cdr, for comparison with snn_msgs' bytes.

usage: cdr_hex.py VALUES_JSON DISTRO MSGS_DIR
VALUES_JSON is a list of {"type": ROS type name, "value": plain message}; prints a JSON list
of hex strings (encapsulation header included), in the same order."""

import json
import sys
from pathlib import Path

from rosmsg_plain import build, typestore


def main():
    values = json.loads(Path(sys.argv[1]).read_text())
    store = typestore(sys.argv[2], Path(sys.argv[3]))
    out = []
    for item in values:
        msg = build(store, item['type'], item['value'])
        out.append(bytes(store.serialize_cdr(msg, item['type'])).hex())
    print(json.dumps(out))


if __name__ == '__main__':
    main()
