"""Cross-checks riskmerge_msgs against PyPI rosbags (and mcap-ros2-support).

The Rust tool `riskmerge-msg-samples` prints, per generated type and sample, the type name,
RIHS01 hash, ros2msg schema text, the sample value as JSON and its CDR bytes. Here the types
are registered with rosbags from the very same .msg files (`get_types_from_msg`), and:

- our RIHS01 hashes equal rosbags' for every type, and the copies of the standard packages
  in msgs/std have the field lists and hashes of rosbags' ROS 2 Jazzy store;
- rosbags serialises the JSON value to exactly our CDR bytes, and decodes our bytes back to
  the same value;
- the schema text starts with the type's .msg file verbatim, has rosbag2's delimiter blocks,
  is self-contained (rosbags parses it alone to the same hash) and lets mcap-ros2-support
  decode our bytes.

Run after `cargo build -p riskmerge_msgs --bins`; the binary is looked up in
$RISKMERGE_BIN_DIR, then $CARGO_TARGET_DIR/debug, then <repo>/target/debug.
"""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest
from rosbags.interfaces import Nodetype
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

REPO = Path(__file__).resolve().parents[2]
MSGS = REPO / 'msgs'
BIN_NAME = 'riskmerge-msg-samples'
DELIMITER = '=' * 80

DTYPES = {
    'bool': np.bool_,
    'byte': np.uint8,
    'char': np.uint8,
    'int8': np.int8,
    'uint8': np.uint8,
    'int16': np.int16,
    'uint16': np.uint16,
    'int32': np.int32,
    'uint32': np.uint32,
    'int64': np.int64,
    'uint64': np.uint64,
    'float32': np.float32,
    'float64': np.float64,
}


def find_binary() -> Path:
    candidates = []
    if os.environ.get('RISKMERGE_BIN_DIR'):
        candidates.append(Path(os.environ['RISKMERGE_BIN_DIR']) / BIN_NAME)
    if os.environ.get('CARGO_TARGET_DIR'):
        candidates.append(Path(os.environ['CARGO_TARGET_DIR']) / 'debug' / BIN_NAME)
    candidates.append(REPO / 'target' / 'debug' / BIN_NAME)
    for path in candidates:
        if path.is_file():
            return path
    pytest.fail(
        f'{BIN_NAME} not found (looked at {", ".join(map(str, candidates))}); '
        'run `cargo build -p riskmerge_msgs --bins` first',
    )


TESTDATA = MSGS / 'rust' / 'testdata'


def msg_files(test_types: bool = False) -> dict[str, Path]:
    """Every .msg file the crate is generated from, keyed by `pkg/msg/Type`; with
    `test_types`, the test-only package of msgs/rust/testdata instead of riskmerge_msgs."""
    if test_types:
        files = {
            f'{p.parent.parent.name}/msg/{p.stem}': p
            for p in sorted(TESTDATA.glob('*/msg/*.msg'))
        }
    else:
        files = {f'riskmerge_msgs/msg/{p.stem}': p for p in sorted((MSGS / 'msg').glob('*.msg'))}
    for p in sorted((MSGS / 'std').glob('*/msg/*.msg')):
        files[f'{p.parent.parent.name}/msg/{p.stem}'] = p
    return files


def run_samples(*args: str) -> list[dict]:
    out = subprocess.run(
        [str(find_binary()), '--seeds', '1,2,6', *args],
        check=True,
        capture_output=True,
        text=True,
        timeout=60,
    )
    lines = [json.loads(line) for line in out.stdout.splitlines() if line.strip()]
    assert lines, 'no samples printed'
    return lines


def make_store(files: dict[str, Path]):
    """A typestore holding exactly `files` (registered from the .msg text)."""
    ts = get_typestore(Stores.EMPTY)
    types = {}
    for name, path in files.items():
        types.update(get_types_from_msg(path.read_text(encoding='utf-8'), name))
    ts.register(types)
    return ts


@pytest.fixture(scope='module', params=['suite', 'test-types'])
def kind(request) -> str:
    """`suite`: the real messages; `test-types`: msgs/rust/testdata (bounded strings and
    sequences, defaults, an empty message, long arrays, keyword field names)."""
    return request.param


@pytest.fixture(scope='module')
def samples(kind) -> list[dict]:
    return run_samples('--test-types') if kind == 'test-types' else run_samples()


@pytest.fixture(scope='module')
def files(kind) -> dict[str, Path]:
    return msg_files(test_types=kind == 'test-types')


@pytest.fixture(scope='module')
def store(files):
    return make_store(files)


def to_rosbags(ts, typename: str, value: dict):
    _, fields = ts.fielddefs[typename]
    kwargs = {name: convert(ts, desc, value[name]) for name, desc in fields}
    assert set(value) == {name for name, _ in fields}, f'{typename}: field sets differ'
    return ts.types[typename](**kwargs)


def convert(ts, desc, value):
    kind, rest = desc
    if kind == Nodetype.BASE:
        # rosbags packs `byte` as signed int8; ROS 2 (IDL octet) and our Rust u8 are
        # unsigned. Same bits either way.
        return value - 256 if rest[0] == 'byte' and value > 127 else value
    if kind == Nodetype.NAME:
        return to_rosbags(ts, rest, value)
    (sub_kind, sub_rest), _size = rest
    if sub_kind == Nodetype.BASE and sub_rest[0] != 'string':
        return np.array(value, dtype=DTYPES[sub_rest[0]])
    return [convert(ts, (sub_kind, sub_rest), v) for v in value]


def from_rosbags(ts, typename: str, msg) -> dict:
    """A rosbags message of `typename` as plain JSON-like data (the inverse of to_rosbags)."""
    _, fields = ts.fielddefs[typename]
    return {name: unconvert(ts, desc, getattr(msg, name)) for name, desc in fields}


def unconvert(ts, desc, value):
    kind, rest = desc
    if kind == Nodetype.BASE:
        return value + 256 if rest[0] == 'byte' and value < 0 else value
    if kind == Nodetype.NAME:
        return from_rosbags(ts, rest, value)
    if isinstance(value, np.ndarray):
        return value.tolist()
    (sub_kind, sub_rest), _size = rest
    return [unconvert(ts, (sub_kind, sub_rest), v) for v in value]


def test_every_msg_file_is_generated(samples, files):
    generated = {s['type_name'] for s in samples}
    assert generated == set(files)
    for s in samples:
        pkg, _, name = s['type_name'].split('/')
        assert s['dds_type_name'] == f'{pkg}::msg::dds_::{name}_'


def test_std_copies_match_ros2_jazzy():
    store = make_store(msg_files())
    jazzy = get_typestore(Stores.ROS2_JAZZY)
    std_names = [n for n in msg_files() if not n.startswith('riskmerge_msgs/')]
    # Only radar_msgs, ackermann_msgs and Autoware's packages (copied verbatim from upstream)
    # are not in the store.
    missing = {n for n in std_names if n not in jazzy.fielddefs}
    assert {n.split('/')[0] for n in missing} <= {'radar_msgs', 'ackermann_msgs', *AUTOWARE}
    assert len(std_names) - len(missing) >= 25
    # The ego state and frames (issue 16 item 5) are among the types checked here.
    # The geometry_msgs Autoware's messages need are Jazzy's too (issue 16 item 6).
    for name in ('geometry_msgs/msg/AccelWithCovariance',
                 'geometry_msgs/msg/AccelWithCovarianceStamped', 'geometry_msgs/msg/Polygon',
                 'geometry_msgs/msg/Point32',
                 'nav_msgs/msg/Odometry', 'tf2_msgs/msg/TFMessage',
                 'geometry_msgs/msg/PoseWithCovariance', 'geometry_msgs/msg/TwistWithCovariance',
                 'geometry_msgs/msg/Transform', 'geometry_msgs/msg/TransformStamped',
                 # The scene markers (issue 20 item 2), verbatim from ros2/common_interfaces.
                 'visualization_msgs/msg/Marker', 'visualization_msgs/msg/MarkerArray',
                 'visualization_msgs/msg/MeshFile', 'visualization_msgs/msg/UVCoordinate',
                 'std_msgs/msg/ColorRGBA', 'sensor_msgs/msg/CompressedImage'):
        assert name in std_names and name not in missing, name
    for name in std_names:
        if name in missing:
            continue
        assert store.fielddefs[name][1] == jazzy.fielddefs[name][1], name
        ours_consts = {(c[0], c[2]) for c in store.fielddefs[name][0]}
        assert ours_consts == {(c[0], c[2]) for c in jazzy.fielddefs[name][0]}, name
        assert store.hash_rihs01(name) == jazzy.hash_rihs01(name), name


# Autoware's interfaces (issue 16 item 6): verbatim copies of autowarefoundation/autoware_msgs
# at this commit (also named in msgs/README.md). rosbags has no Autoware store, so their
# hashes are checked against rosbags' computation from the same files
# (test_hashes_match_rosbags, test_cdr_bytes_match_rosbags), and their field lists here
# against the upstream files' (restated by hand from that commit).
AUTOWARE = ('autoware_perception_msgs', 'autoware_control_msgs')
AUTOWARE_COMMIT = '7025d8f7df0ead43037d86f8a4ffda8b397d0293'
AUTOWARE_FIELDS = {
    'autoware_perception_msgs/msg/PredictedObjects': ['header', 'objects'],
    'autoware_perception_msgs/msg/PredictedObject': [
        'object_id', 'existence_probability', 'classification', 'kinematics', 'shape'],
    'autoware_perception_msgs/msg/PredictedObjectKinematics': [
        'initial_pose_with_covariance', 'initial_twist_with_covariance',
        'initial_acceleration_with_covariance', 'predicted_paths'],
    'autoware_perception_msgs/msg/PredictedPath': ['path', 'time_step', 'confidence'],
    'autoware_perception_msgs/msg/ObjectClassification': ['label', 'probability'],
    'autoware_perception_msgs/msg/Shape': ['type', 'footprint', 'dimensions'],
    'autoware_control_msgs/msg/Control': ['stamp', 'control_time', 'lateral', 'longitudinal'],
    'autoware_control_msgs/msg/Lateral': [
        'stamp', 'control_time', 'steering_tire_angle', 'steering_tire_rotation_rate',
        'is_defined_steering_tire_rotation_rate'],
    'autoware_control_msgs/msg/Longitudinal': [
        'stamp', 'control_time', 'velocity', 'acceleration', 'jerk', 'is_defined_acceleration',
        'is_defined_jerk'],
}


def test_autoware_types_are_generated_with_their_upstream_fields():
    by_name = {s['type_name']: s for s in run_samples()}
    files = msg_files()
    store = make_store(files)
    ours = {n for n in files if n.split('/')[0] in AUTOWARE}
    assert ours == set(AUTOWARE_FIELDS)
    for name, fields in AUTOWARE_FIELDS.items():
        assert [f for f, _ in store.fielddefs[name][1]] == fields, name
        assert by_name[name]['type_hash'] == store.hash_rihs01(name), name
        assert by_name[name]['dds_type_name'] == name.replace('/msg/', '::msg::dds_::') + '_'
    consts = {c[0]: c[2] for c in store.fielddefs['autoware_perception_msgs/msg/Shape'][0]}
    assert consts == {'BOUNDING_BOX': 0, 'CYLINDER': 1, 'POLYGON': 2}
    labels = store.fielddefs['autoware_perception_msgs/msg/ObjectClassification'][0]
    assert {c[0]: c[2] for c in labels}['CAR'] == 1 and len(labels) == 12
    assert AUTOWARE_COMMIT in (MSGS / 'README.md').read_text(encoding='utf-8')


def test_hashes_match_rosbags(samples, store):
    for s in samples:
        assert s['type_hash'] == store.hash_rihs01(s['type_name']), s['type_name']


def test_cdr_bytes_match_rosbags(samples, store):
    for s in samples:
        name = s['type_name']
        msg = to_rosbags(store, name, s['sample'])
        theirs = bytes(store.serialize_cdr(msg, name))
        ours = bytes.fromhex(s['cdr_hex'])
        assert ours[:4] == b'\x00\x01\x00\x00', name
        assert theirs == ours, f'{name} seed {s["seed"]}:\n ours   {ours.hex()}\n theirs {theirs.hex()}'


def test_rosbags_decodes_our_bytes(samples, store):
    for s in samples:
        name = s['type_name']
        decoded = store.deserialize_cdr(bytes.fromhex(s['cdr_hex']), name)
        assert from_rosbags(store, name, decoded) == s['sample'], name


def test_schema_text_has_rosbag2_form(samples, files):
    for s in samples:
        name = s['type_name']
        text = s['schema_text']
        own = files[name].read_text(encoding='utf-8')
        assert text.startswith(own), name
        blocks = text[len(own) :].split('\n' + DELIMITER + '\nMSG: ')
        assert blocks[0] == '', name
        seen = set()
        for block in blocks[1:]:
            dep, _, body = block.partition('\n')
            pkg, dep_type = dep.split('/')  # rosbag2 spells dependencies `pkg/Type`
            assert dep not in seen, f'{name}: {dep} written twice'
            seen.add(dep)
            dep_text = files[f'{pkg}/msg/{dep_type}'].read_text(encoding='utf-8')
            assert body.startswith(dep_text), f'{name}: block {dep}'


def test_schema_text_is_self_contained(samples):
    for s in samples:
        name = s['type_name']
        ts = get_typestore(Stores.EMPTY)
        ts.register(get_types_from_msg(s['schema_text'], name))
        assert ts.hash_rihs01(name) == s['type_hash'], name


def test_mcap_ros2_decodes_with_schema(samples):
    from mcap_ros2._dynamic import generate_dynamic

    for s in samples:
        name = s['type_name']
        decoders = generate_dynamic(name, s['schema_text'])
        decoded = decoders[name](bytes.fromhex(s['cdr_hex']))
        assert mcap_plain(decoded) == without_placeholder(s['sample']), name


def without_placeholder(value):
    """mcap-ros2-support reads the placeholder byte of a field-less message but does not
    show it as a field."""
    if isinstance(value, dict):
        return {
            k: without_placeholder(v)
            for k, v in value.items()
            if k != 'structure_needs_at_least_one_member'
        }
    if isinstance(value, list):
        return [without_placeholder(v) for v in value]
    return value


def mcap_plain(obj):
    if isinstance(obj, (list, tuple)):
        return [mcap_plain(v) for v in obj]
    if isinstance(obj, (bytes, bytearray)):
        return list(obj)
    if hasattr(obj, '__slots__'):
        return {k: mcap_plain(getattr(obj, k)) for k in obj.__slots__}
    return obj


def test_custom_constants_are_in_the_schema():
    """Enum constants of the custom messages survive into the recorded schema."""
    by_name = {s['type_name']: s for s in run_samples()}
    merge = by_name['riskmerge_msgs/msg/SideRisk']['schema_text']
    assert 'uint8 SIDE_LAG=1' in merge
    lcr = by_name['riskmerge_msgs/msg/LaneChangeRisk']['schema_text']
    assert 'uint8 STAGE_MANEUVERING=3' in lcr
    assert f'{DELIMITER}\nMSG: riskmerge_msgs/RiskOptimum\n' in lcr
    assert f'{DELIMITER}\nMSG: builtin_interfaces/Time\n' in lcr


MSGGEN_BIN = 'riskmerge-msggen'


def find_msggen() -> Path:
    binary = find_binary().parent / MSGGEN_BIN
    if not binary.is_file():
        pytest.fail(f'{binary} not found; run `cargo build -p riskmerge_msggen --bins` first')
    return binary


def test_msggen_tool_agrees_with_the_crate():
    """The riskmerge-msggen CLI prints the same hashes and schemas as the generated crate."""
    out = subprocess.run(
        [str(find_msggen()), '--tree', str(TESTDATA), '--tree', str(MSGS / 'std')],
        check=True,
        capture_output=True,
        text=True,
        timeout=60,
    )
    tool = {d['type_name']: d for d in map(json.loads, out.stdout.splitlines())}
    crate = {s['type_name']: s for s in run_samples('--test-types')}
    assert set(tool) == set(crate)
    for name, d in tool.items():
        assert d['type_hash'] == crate[name]['type_hash'], name
        assert d['schema_text'] == crate[name]['schema_text'], name


def test_msggen_reports_file_and_line(tmp_path):
    pkg = tmp_path / 'bad_msgs' / 'msg'
    pkg.mkdir(parents=True)
    (pkg / 'Bad.msg').write_text('float64 ok\nfloat64[<=x] broken\n', encoding='utf-8')
    out = subprocess.run(
        [str(find_msggen()), '--tree', str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert out.returncode != 0
    assert f'{pkg / "Bad.msg"}:2: invalid array size `x`' in out.stderr
