"""Shared helpers of the Python cross-checks: plain values of decoded messages, and rosbags
message objects built from plain values (the JSON the Rust tests write)."""

import dataclasses
import math

import numpy as np
from rosbags.typesys import Stores, get_typestore, get_types_from_msg
from rosbags.interfaces import Nodetype

NUMPY = {
    'bool': np.bool_, 'byte': np.uint8, 'char': np.uint8, 'int8': np.int8, 'uint8': np.uint8,
    'int16': np.int16, 'uint16': np.uint16, 'int32': np.int32, 'uint32': np.uint32,
    'int64': np.int64, 'uint64': np.uint64, 'float32': np.float32, 'float64': np.float64,
}

STORES = {'jazzy': Stores.ROS2_JAZZY, 'humble': Stores.ROS2_HUMBLE}


def parse(text, name):
    """Types of one .msg text under `name` (rosbags would file srv halves under pkg/srv/msg/)."""
    parsed = get_types_from_msg(text, name)
    return {name: value for value in parsed.values()}


def typestore(distro, msgs_dir):
    """The rosbags store of `distro` plus snn_msgs (from the package's .msg/.srv files) and
    std_srvs/Trigger, which rosbags' stores lack."""
    store = get_typestore(STORES[distro])
    types = {}
    for path in sorted((msgs_dir / 'msg').glob('*.msg')):
        types.update(parse(path.read_text(), f'snn_msgs/msg/{path.stem}'))
    for path in sorted((msgs_dir / 'srv').glob('*.srv')):
        request, response = path.read_text().split('\n---\n')
        types.update(parse(request, f'snn_msgs/srv/{path.stem}_Request'))
        types.update(parse(response, f'snn_msgs/srv/{path.stem}_Response'))
    types.update(parse('uint8 structure_needs_at_least_one_member',
                                    'std_srvs/srv/Trigger_Request'))
    types.update(parse('bool success\nstring message', 'std_srvs/srv/Trigger_Response'))
    store.register(types)
    return store


def is_field(name):
    """Message classes also list `__msgtype__` and the constants (upper case) as members."""
    return not name.startswith('_') and not name.isupper()


def plain(value):
    """Decoded message (rosbags dataclass or mcap_ros2 object) -> dicts, lists and scalars."""
    if dataclasses.is_dataclass(value):
        names = [f.name for f in dataclasses.fields(value) if is_field(f.name)]
        return {name: plain(getattr(value, name)) for name in names}
    if hasattr(value, '__slots__') and not isinstance(value, (str, bytes)):
        names = [n for n in value.__slots__ if is_field(n)]
        return {name: plain(getattr(value, name)) for name in names}
    if isinstance(value, np.ndarray):
        return [plain(v) for v in value.tolist()]
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if isinstance(value, (bytes, bytearray)):
        return list(value)
    if isinstance(value, np.generic):
        return value.item()
    return value


def build(store, typename, values):
    """rosbags message object of `typename` from plain `values`."""
    cls = store.types[typename]
    _, fields = store.fielddefs[typename]
    kwargs = {}
    for name, (nodetype, desc) in fields:
        value = values[name]
        if nodetype == Nodetype.NAME:
            kwargs[name] = build(store, desc, value)
        elif nodetype == Nodetype.BASE:
            kwargs[name] = value
        else:
            (sub_type, sub_desc), _length = desc
            if sub_type == Nodetype.NAME:
                kwargs[name] = [build(store, sub_desc, v) for v in value]
            elif sub_desc[0] in NUMPY:
                kwargs[name] = np.array(value, dtype=NUMPY[sub_desc[0]])
            else:
                kwargs[name] = list(value)
    return cls(**kwargs)


def differences(expected, actual, path='msg'):
    """Where `actual` differs from `expected` (exact, floats compared as numbers)."""
    if isinstance(expected, dict):
        if not isinstance(actual, dict) or set(expected) != set(actual):
            return [f'{path}: fields {sorted(actual) if isinstance(actual, dict) else actual!r} != {sorted(expected)}']
        out = []
        for key in expected:
            out += differences(expected[key], actual[key], f'{path}.{key}')
        return out
    if isinstance(expected, list):
        if not isinstance(actual, list) or len(expected) != len(actual):
            return [f'{path}: {actual!r} != {expected!r}']
        out = []
        for i, (e, a) in enumerate(zip(expected, actual)):
            out += differences(e, a, f'{path}[{i}]')
        return out
    if isinstance(expected, float) or isinstance(actual, float):
        same = isinstance(actual, (int, float)) and not isinstance(actual, bool) and (
            expected == actual or (math.isnan(expected) and math.isnan(actual)))
        return [] if same else [f'{path}: {actual!r} != {expected!r}']
    return [] if expected == actual and type(expected) is type(actual) else [f'{path}: {actual!r} != {expected!r}']
