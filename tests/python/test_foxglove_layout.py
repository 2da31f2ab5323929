"""config/foxglove/riskmerge_layout.json names only topics and fields that exist.

Every message path of the layout (Plot / StateTransitions `paths[].value`, RawMessages
`topicPath`) is resolved here without any riskmerge code: the topic's type comes from the
doc comment of its constant in crates/node/src/topics.rs (`/// ... (\\`pkg/Type\\`)`), and
the fields from the .msg files in msgs/ (nested types, arrays with `[:]`/`[i]` and
`{field==value}` filters included). Plotted paths must end on a number or a bool. The
layout's mosaic tree must name exactly the panels it configures.
"""

from __future__ import annotations

import json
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
    """(panel id, path, kind) for every message path of the layout."""
    out = []
    for panel, cfg in layout['configById'].items():
        kind = panel.split('!')[0]
        for p in cfg.get('paths', []):
            out.append((panel, p['value'], kind))
        if 'topicPath' in cfg:
            out.append((panel, cfg['topicPath'], kind))
    return out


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
