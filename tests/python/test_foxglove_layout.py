"""config/foxglove/riskmerge_layout.json names only topics and fields that exist.

Every message path of the layout (Plot / StateTransitions `paths[].value`, RawMessages
`topicPath`) is resolved here without any riskmerge code: the topic's type comes from the
doc comment of its constant in crates/node/src/topics.rs (`/// ... (\\`pkg/Type\\`)`), and
the fields from the .msg files in msgs/ (nested types, arrays with `[:]`/`[i]` and
`{field==value}` filters included). Plotted paths must end on a number or a bool. The
layout's mosaic tree must name exactly the panels it configures. The 3D panel's topics (the
keys of its `topics`) resolve the same way, and it follows the AV (`base_link`).

Against the committed sample bags (bags/samples/, launch-scripts/make_sample_bags.sh), read
with PyPI `mcap` + `mcap-ros2-support` (no riskmerge code): every topic the layout names is
in each bag with the type topics.rs states, and the scene decodes with sane values — every
marker in frame `map`, which the bag's /tf (and /tf_static) connect to the followed frame;
`/scene/markers` starts with DELETEALL, has unique (ns, id) pairs; the AV's box is where
/odom puts the AV at the same stamp, every vehicle's box is where /sim/ground_truth puts
that vehicle, with its length and width; the road's lines lie on the lane boundaries.
"""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
LAYOUT = REPO / 'config' / 'foxglove' / 'riskmerge_layout.json'
TOPICS_RS = REPO / 'crates' / 'node' / 'src' / 'topics.rs'
MSGS = REPO / 'msgs'

NUMERIC = {'bool', 'byte', 'char', 'int8', 'uint8', 'int16', 'uint16', 'int32', 'uint32',
           'int64', 'uint64', 'float32', 'float64'}
PRIMITIVE = NUMERIC | {'string', 'wstring'}


def suite_topics() -> dict[str, str]:
    """Topic name (in the root namespace) -> `pkg/msg/Type`, from topics.rs (type named in
    the constant's doc)."""
    text = TOPICS_RS.read_text()
    out: dict[str, str] = {}
    pattern = re.compile(r'((?:^///.*\n)+)pub const \w+: &str = "([^"]+)";', re.M)
    for doc, topic in pattern.findall(text):
        m = re.search(r'`(\w+)/(\w+)`', doc)
        if m:
            # As resolved in the root namespace (the pipeline's names are relative).
            name = topic if topic.startswith('/') else f'/{topic}'
            out[name] = f'{m.group(1)}/msg/{m.group(2)}'
    return out


def msg_path(type_name: str) -> Path:
    pkg, _, name = type_name.split('/')
    own = MSGS / 'msg' / f'{name}.msg'
    if pkg == 'riskmerge_msgs':
        return own
    return MSGS / 'std' / pkg / 'msg' / f'{name}.msg'


def fields_of(type_name: str) -> dict[str, tuple[str, bool]]:
    """Field name -> (element type, is_array) of a message type, from its .msg file."""
    pkg = type_name.split('/')[0]
    path = msg_path(type_name)
    assert path.is_file(), f'{type_name}: no {path}'
    out: dict[str, tuple[str, bool]] = {}
    for raw in path.read_text().splitlines():
        line = raw.split('#', 1)[0].strip()
        if not line:
            continue
        typ, name = line.split()[:2]
        if '=' in line[len(typ):]:
            continue  # a constant (`uint8 SIDE_LEAD=0`)
        array = '[' in typ
        base = typ.split('[', 1)[0].split('<=', 1)[0]
        if base not in PRIMITIVE:
            if '/' in base:
                p, t = base.split('/')
                base = f'{p}/msg/{t}'
            else:
                base = f'{pkg}/msg/{base}'
        out[name] = (base, array)
    return out


SEGMENT = re.compile(r'^(\w+)((?:\[[^\]]*\])?)((?:\{[^}]*\})?)$')


def resolve(path: str, topics: dict[str, str]) -> str:
    """The element type a Foxglove message path ends on; fails on any unknown part."""
    topic, _, rest = path.partition('.')
    assert topic in topics, f'{path}: topic {topic} is not a suite topic ({sorted(topics)})'
    typ = topics[topic]
    if not rest:
        return typ
    for seg in rest.split('.'):
        m = SEGMENT.match(seg)
        assert m, f'{path}: cannot parse `{seg}`'
        name, index, filt = m.groups()
        assert typ not in PRIMITIVE, f'{path}: `{name}` below the primitive {typ}'
        fields = fields_of(typ)
        assert name in fields, f'{path}: {typ} has no field `{name}` ({sorted(fields)})'
        typ, array = fields[name]
        assert bool(index) == array, f'{path}: `{name}` array={array} but index={index!r}'
        if filt:
            key = re.match(r'\{(\w+)==[^}]+\}', filt)
            assert key, f'{path}: filter {filt}'
            assert key.group(1) in fields_of(typ), f'{path}: filter field {key.group(1)}'
    return typ


def layout_paths(layout: dict) -> list[tuple[str, str, str]]:
    """(panel id, path, kind) for every message path of the layout (a 3D panel's topics are
    paths without fields)."""
    out = []
    for panel, cfg in layout['configById'].items():
        kind = panel.split('!')[0]
        for p in cfg.get('paths', []):
            out.append((panel, p['value'], kind))
        if 'topicPath' in cfg:
            out.append((panel, cfg['topicPath'], kind))
        if kind == '3D':
            out.extend((panel, topic, kind) for topic in cfg.get('topics', {}))
    return out


def layout_topics(layout: dict) -> set[str]:
    """Every topic the layout names (the part of each path before the first field)."""
    return {path.split('.', 1)[0] for _, path, _ in layout_paths(layout)}


def mosaic_leaves(node) -> list[str]:
    if isinstance(node, str):
        return [node]
    assert node['direction'] in ('row', 'column')
    return mosaic_leaves(node['first']) + mosaic_leaves(node['second'])


def test_topics_rs_types_are_found() -> None:
    topics = suite_topics()
    # The constants this layout relies on, with the types their docs state.
    assert topics['/risk/merge'] == 'riskmerge_msgs/msg/MergeRisk'
    assert topics['/planner/state'] == 'riskmerge_msgs/msg/PlannerState'
    assert topics['/control/command'] == 'ackermann_msgs/msg/AckermannDriveStamped'
    for t in topics.values():
        assert msg_path(t).is_file(), t


def test_resolver_rejects_wrong_paths() -> None:
    topics = suite_topics()
    for bad in ['/risk/merge.lead.posteriors', '/risk/nothing.lead', '/sim/ground_truth.vehicles.x_m',
                '/risk/merge.lead[0].gap_m', '/risk/merge.threshold.x',
                '/sim/ground_truth.vehicles[:]{nope==1}.x_m']:
        with pytest.raises(AssertionError):
            resolve(bad, topics)
    assert resolve('/sim/ground_truth.vehicles[0].lane', topics) == 'int32'
    assert resolve('/sim/ground_truth.header.stamp.sec', topics) == 'int32'


def test_every_layout_path_names_a_real_topic_and_field() -> None:
    layout = json.loads(LAYOUT.read_text())
    topics = suite_topics()
    paths = layout_paths(layout)
    assert len(paths) >= 10
    for panel, path, kind in paths:
        end = resolve(path, topics)
        if kind in ('Plot', 'StateTransitions'):
            assert end in NUMERIC, f'{panel}: {path} ends on {end}, not a number'
    for p in layout['configById']['Plot!riskposteriors']['paths']:
        assert p['timestampMethod'] in ('receiveTime', 'headerStamp')
    plotted = {p for _, p, _ in paths}
    # What the issue asks the layout to show: posteriors, gaps, FSM state, speed.
    for needed in ['/risk/merge.lead.posterior', '/risk/merge.lag.posterior',
                   '/risk/merge.lead.gap_m', '/risk/merge.lag.gap_m', '/planner/state.state',
                   '/perception/surroundings.ego_speed_mps']:
        assert needed in plotted, needed


def test_mosaic_names_exactly_the_configured_panels() -> None:
    layout = json.loads(LAYOUT.read_text())
    leaves = mosaic_leaves(layout['layout'])
    assert sorted(leaves) == sorted(layout['configById'])
    assert len(set(leaves)) == len(leaves)


MARKER_ARRAY = 'visualization_msgs/msg/MarkerArray'
SCENE_TOPICS = ['/scene/road', '/scene/markers']


def test_3d_panel_follows_the_av_and_shows_the_scene() -> None:
    layout = json.loads(LAYOUT.read_text())
    topics = suite_topics()
    panels = [p for p in layout['configById'] if p.split('!')[0] == '3D']
    assert panels == ['3D!scene']
    cfg = layout['configById']['3D!scene']
    assert cfg['followTf'] == 'base_link'
    assert cfg['followMode'] in ('follow-pose', 'follow-position')
    shown = {t for t, v in cfg['topics'].items() if v.get('visible', True)}
    assert set(SCENE_TOPICS) | {'/tf'} <= shown
    for t in SCENE_TOPICS:
        assert resolve(t, topics) == MARKER_ARRAY
    assert resolve('/tf', topics) == 'tf2_msgs/msg/TFMessage'
    # MarkerArray resolves down to its leaves in the .msg files (Marker's own package's
    # unqualified types included).
    assert resolve('/scene/markers.markers[:].pose.position.x', topics) == 'float64'
    assert resolve('/scene/markers.markers[:].mesh_file.filename', topics) == 'string'
    assert resolve('/scene/markers.markers[:].texture.header.frame_id', topics) == 'string'
    # Beside the plots: the mosaic's top split has the 3D panel on one side, the plots on
    # the other.
    top = layout['layout']
    assert top['direction'] == 'row'
    sides = [mosaic_leaves(top['first']), mosaic_leaves(top['second'])]
    assert ['3D!scene'] in sides
    other = sides[1] if sides[0] == ['3D!scene'] else sides[0]
    assert 'Plot!riskposteriors' in other


SAMPLES = REPO / 'bags' / 'samples'


def sample_bags() -> list[Path]:
    return sorted(p for p in SAMPLES.iterdir() if (p / 'metadata.yaml').is_file())


def read_bag(bag: Path, wanted: set[str]) -> tuple[dict[str, str], dict[str, list]]:
    """(topic -> type of every channel, topic -> decoded messages of `wanted`), by PyPI mcap
    and mcap-ros2-support from the schemas in the file."""
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    [path] = sorted(bag.glob('*.mcap'))
    with path.open('rb') as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        summary = reader.get_summary()
        assert summary is not None, bag
        types = {c.topic: summary.schemas[c.schema_id].name for c in summary.channels.values()}
        decoded: dict[str, list] = {t: [] for t in wanted}
        for _schema, channel, _message, msg in reader.iter_decoded_messages(topics=list(wanted)):
            decoded[channel.topic].append(msg)
    return types, decoded


def stamp_ns(header) -> int:
    return header.stamp.sec * 1_000_000_000 + header.stamp.nanosec


def yaw(q) -> float:
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


@pytest.fixture(scope='module', params=[p.name for p in sample_bags()] or ['none'])
def sample(request):
    bag = SAMPLES / request.param
    if not (bag / 'metadata.yaml').is_file():
        pytest.fail(f'no sample bags in {SAMPLES}; run launch-scripts/make_sample_bags.sh')
    wanted = {'/scene/road', '/scene/markers', '/tf', '/tf_static', '/odom', '/sim/ground_truth'}
    types, decoded = read_bag(bag, wanted)
    return bag, types, decoded


def test_every_layout_topic_is_in_the_sample_bag_with_its_type(sample) -> None:
    bag, types, decoded = sample
    topics = suite_topics()
    for topic in sorted(layout_topics(json.loads(LAYOUT.read_text()))):
        assert topic in types, f'{bag.name}: {topic} not recorded ({sorted(types)})'
        assert types[topic] == topics[topic], (bag.name, topic, types[topic])
    for topic in SCENE_TOPICS:
        assert decoded[topic], (bag.name, topic)


def tf_edges(decoded: dict[str, list]) -> set[tuple[str, str]]:
    return {(t.header.frame_id, t.child_frame_id)
            for topic in ('/tf', '/tf_static') for m in decoded[topic] for t in m.transforms}


def test_scene_markers_are_in_map_and_map_reaches_the_followed_frame(sample) -> None:
    bag, _types, decoded = sample
    edges = tf_edges(decoded)
    frames = {a for a, _ in edges} | {b for _, b in edges}
    # A tree: every frame but the root has one parent; the root is map.
    parents: dict[str, str] = {}
    for parent, child in edges:
        assert parents.setdefault(child, parent) == parent, (bag.name, child)
    roots = frames - set(parents)
    assert roots == {'map'}, (bag.name, roots)
    followed = json.loads(LAYOUT.read_text())['configById']['3D!scene']['followTf']
    chain = [followed]
    while chain[-1] in parents:
        chain.append(parents[chain[-1]])
    assert chain == ['base_link', 'odom', 'map'], chain
    for topic in SCENE_TOPICS:
        for m in decoded[topic]:
            for mk in m.markers:
                assert mk.header.frame_id == 'map', (bag.name, topic, mk.ns, mk.id)
    # Every /scene/markers stamp has a /tf at or before it (Foxglove needs one to draw it).
    first_tf = min(stamp_ns(t.header) for m in decoded['/tf'] for t in m.transforms)
    assert all(stamp_ns(mk.header) >= first_tf
               for m in decoded['/scene/markers'] for mk in m.markers)


def finite(*values: float) -> bool:
    return all(math.isfinite(v) for v in values)


def test_scene_markers_sit_on_the_vehicles(sample) -> None:
    bag, _types, decoded = sample
    odom = {stamp_ns(o.header): o for o in decoded['/odom']}
    truth = {stamp_ns(t.header): t for t in decoded['/sim/ground_truth']}
    arrays = decoded['/scene/markers']
    # 10 Hz of a 50 Hz run (the default scene.rate_hz): about one array per five steps.
    assert 0.15 < len(arrays) / len(truth) < 0.25, (len(arrays), len(truth))
    checked_av = checked = 0
    for arr in arrays:
        assert arr.markers[0].action == 3, bag.name  # DELETEALL first
        keys = [(mk.ns, mk.id) for mk in arr.markers[1:]]
        assert len(keys) == len(set(keys)), bag.name
        assert {ns for ns, _ in keys} <= {'vehicles', 'av', 'risk'}
        t = stamp_ns(arr.markers[0].header)
        assert all(stamp_ns(mk.header) == t for mk in arr.markers)
        state = truth[t]  # a ground-truth message of the same step
        by_id = {v.id: v for v in state.vehicles}
        for mk in arr.markers[1:]:
            p, q = mk.pose.position, mk.pose.orientation
            assert finite(p.x, p.y, p.z, q.x, q.y, q.z, q.w, mk.scale.x, mk.scale.y, mk.scale.z)
            if mk.ns == 'risk':
                assert mk.type == 9 and mk.text, mk  # TEXT_VIEW_FACING
                continue
            assert mk.type == 1, mk  # CUBE
            v = by_id[mk.id]
            assert v.is_av == (mk.ns == 'av')
            assert abs(p.x - v.x_m) < 1e-6 and abs(p.y - v.y_m) < 1e-6, (mk.id, p, v)
            assert abs(mk.scale.x - v.length_m) < 1e-6 and abs(mk.scale.y - v.width_m) < 1e-6
            assert abs(math.remainder(yaw(q) - v.heading_rad, math.tau)) < 1e-6
            checked += 1
            if mk.ns == 'av' and t in odom:
                o = odom[t].pose.pose
                assert math.hypot(p.x - o.position.x, p.y - o.position.y) < 0.05, (t, p, o)
                checked_av += 1
        # Every vehicle of the step has its box.
        assert {mk.id for mk in arr.markers if mk.ns in ('vehicles', 'av')} == set(by_id)
    assert checked_av >= 0.9 * len(arrays) and checked > 10 * len(arrays), (checked_av, checked)
    texts = [mk.text for arr in arrays for mk in arr.markers if mk.ns == 'risk' and mk.id == 0]
    assert any('posterior' in x or 't1 risk' in x for x in texts), texts[:3]


def test_scene_road_lines_are_on_the_lane_boundaries(sample) -> None:
    bag, _types, decoded = sample
    [road] = decoded['/scene/road']  # once, transient local
    lines = [mk for mk in road.markers if mk.type in (4, 5)]  # LINE_STRIP, LINE_LIST
    assert lines and all(mk.ns == 'lanes' for mk in road.markers)
    # Lane centres at k * 3.7 m (config/map/*.param.yaml): boundaries at (k + 0.5) * 3.7 m,
    # or across the road (x constant: the merge lane's end).
    width = 3.7
    for mk in lines:
        ys = {round(pt.y, 9) for pt in mk.points}
        xs = {round(pt.x, 9) for pt in mk.points}
        if len(ys) == 1:
            k = ys.pop() / width - 0.5
            assert abs(k - round(k)) < 1e-9 and -1 <= round(k) <= 3, (bag.name, mk.id, k)
        else:
            assert len(xs) == 1, (bag.name, mk.id)


def test_scene_topics_are_recorded_with_their_qos(sample) -> None:
    """The recorder took /scene/road as offered (reliable, transient local: published once)
    and /scene/markers (reliable, volatile): rosbag2's metadata.yaml, read with PyYAML."""
    import yaml

    bag, _types, _decoded = sample
    meta = yaml.safe_load((bag / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    offered = {t['topic_metadata']['name']: t['topic_metadata']['offered_qos_profiles']
               for t in meta['topics_with_message_count']}
    for topic, durability in (('/scene/road', 1), ('/scene/markers', 2)):
        profiles = offered[topic]
        profiles = yaml.safe_load(profiles) if isinstance(profiles, str) else profiles
        assert len(profiles) == 1, (topic, profiles)
        assert profiles[0]['reliability'] == 1 and profiles[0]['durability'] == durability, (
            topic, profiles)
