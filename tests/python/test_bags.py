"""Bags written by riskmerge_recorder, read by independent decoders.

- `riskmerge-bag-samples` writes sample messages of every generated type (bare .mcap and
  rosbag2 directory); PyPI `mcap-ros2-support` decodes every message from the schemas in the
  file and the values equal `riskmerge-msg-samples`' JSON of the same samples; PyPI `rosbags`
  (AnyReader, which checks each recorded RIHS01 hash against the schema it parses) reads the
  directory, and a typestore built from the .msg files has the recorded hashes; counts per
  topic equal what was written.
- Live: `riskmerge_ros_demo talk` and `recorder` run as processes on a private
  ROS_DOMAIN_ID; after SIGINT to both, the bag holds every /risk/merge and /clock sample the
  talker published from the first one the recorder received on, none missing, none extra.
- kill -9: the recorder is killed mid-run; `riskmerge bag info` reads the truncated bag,
  `riskmerge bag recover` makes it a finished one that rosbags opens, and at most the chunk
  interval (plus the poll latency) of data before the kill is lost.

Binaries are looked up in $RISKMERGE_BIN_DIR, then $CARGO_TARGET_DIR/debug, then
<repo>/target/debug (`cargo build --workspace --bins`).
"""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import time
from collections import Counter
from pathlib import Path

import numpy as np
import pytest
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from rosbags.highlevel import AnyReader
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

REPO = Path(__file__).resolve().parents[2]
MSGS = REPO / 'msgs'


def binary(name: str) -> Path:
    candidates = []
    if os.environ.get('RISKMERGE_BIN_DIR'):
        candidates.append(Path(os.environ['RISKMERGE_BIN_DIR']) / name)
    if os.environ.get('CARGO_TARGET_DIR'):
        candidates.append(Path(os.environ['CARGO_TARGET_DIR']) / 'debug' / name)
    candidates.append(REPO / 'target' / 'debug' / name)
    for path in candidates:
        if path.is_file():
            return path
    pytest.fail(f'{name} not found (looked at {", ".join(map(str, candidates))}); '
                'run `cargo build --workspace --bins` first')


def write_samples(tmp_path: Path, form: str) -> tuple[Path, dict[str, int]]:
    out = subprocess.run(
        [binary('riskmerge-bag-samples'), tmp_path / 'samples.mcap', '--form', form,
         '--seeds', '3'],
        check=True, capture_output=True, text=True, timeout=60,
    )
    line = json.loads(out.stdout.strip().splitlines()[-1])
    return Path(line['bag']), line['counts']


def sample_values() -> dict[str, list[object]]:
    """Seeds 0..2 of every type as JSON, from riskmerge-msg-samples (same Sample impl)."""
    out = subprocess.run(
        [binary('riskmerge-msg-samples'), '--seeds', '0,1,2'],
        check=True, capture_output=True, text=True, timeout=60,
    )
    values: dict[str, list[object]] = {}
    for line in out.stdout.splitlines():
        rec = json.loads(line)
        values.setdefault(rec['type_name'], []).append(rec['sample'])
    return values


def same(decoded: object, expected: object, where: str) -> None:
    """Deep comparison of a decoded message (attributes) with its JSON value."""
    if isinstance(expected, dict):
        for key, value in expected.items():
            same(getattr(decoded, key), value, f'{where}.{key}')
    elif isinstance(expected, list):
        items = list(decoded)  # lists, numpy arrays, bytes
        assert len(items) == len(expected), where
        for i, (d, e) in enumerate(zip(items, expected)):
            same(d, e, f'{where}[{i}]')
    elif isinstance(expected, float):
        # f32 fields: compare at f32 precision (JSON holds the f32's shortest form).
        d = float(decoded)
        assert d == expected or np.float32(d) == np.float32(expected), f'{where}: {d} != {expected}'
    elif isinstance(expected, bool):
        assert bool(decoded) == expected, where
    else:
        assert decoded == expected, f'{where}: {decoded!r} != {expected!r}'


def mcap_file(bag: Path) -> Path:
    return bag if bag.is_file() else sorted(bag.glob('*.mcap'))[0]


def decode_with_mcap_ros2(path: Path) -> dict[str, list[object]]:
    by_topic: dict[str, list[object]] = {}
    with path.open('rb') as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        header = reader.get_header()
        assert header.profile == 'ros2'
        summary = reader.get_summary()
        assert summary is not None and summary.statistics is not None
        for schema in summary.schemas.values():
            assert schema.encoding == 'ros2msg'
        for channel in summary.channels.values():
            assert channel.message_encoding == 'cdr'
            assert channel.metadata['topic_type_hash'].startswith('RIHS01_')
            assert 'offered_qos_profiles' in channel.metadata
        for _schema, channel, _message, decoded in reader.iter_decoded_messages():
            by_topic.setdefault(channel.topic, []).append(decoded)
        assert summary.statistics.message_count == sum(len(v) for v in by_topic.values())
    return by_topic


def msg_typestore():
    """rosbags typestore from the .msg files the Rust types are generated from."""
    typs = {}
    for path in sorted(MSGS.glob('msg/*.msg')):
        typs.update(get_types_from_msg(path.read_text(), f'riskmerge_msgs/msg/{path.stem}'))
    for path in sorted(MSGS.glob('std/*/msg/*.msg')):
        pkg = path.parent.parent.name
        typs.update(get_types_from_msg(path.read_text(), f'{pkg}/msg/{path.stem}'))
    store = get_typestore(Stores.EMPTY)
    store.register(typs)
    return store


def check_with_rosbags(bag_dir: Path) -> Counter:
    store = msg_typestore()
    counts: Counter = Counter()
    with AnyReader([bag_dir]) as reader:  # raises on a hash mismatch
        for conn in reader.connections:
            assert conn.digest == store.hash_rihs01(conn.msgtype), conn.topic
        for conn, _timestamp, raw in reader.messages():
            reader.deserialize(raw, conn.msgtype)
            counts[conn.topic] += 1
    return counts


@pytest.mark.parametrize('form', ['file', 'directory'])
def test_sample_bag_decodes_with_mcap_ros2_support(tmp_path: Path, form: str) -> None:
    bag, counts = write_samples(tmp_path, form)
    decoded = decode_with_mcap_ros2(mcap_file(bag))
    assert {t: len(v) for t, v in decoded.items()} == counts
    values = sample_values()
    for type_name, samples in values.items():
        pkg, _, name = type_name.split('/')
        topic = f'/samples/{pkg}/{name}'
        assert len(decoded[topic]) == len(samples) == 3, topic
        for k, (got, want) in enumerate(zip(decoded[topic], samples)):
            same(got, want, f'{topic}#{k}')


def test_sample_bag_directory_reads_with_rosbags(tmp_path: Path) -> None:
    bag, counts = write_samples(tmp_path, 'directory')
    assert (bag / 'metadata.yaml').is_file()
    assert dict(check_with_rosbags(bag)) == counts


# ---------------------------------------------------------------------------------------
# Live recording over DDS.

def dds_env(tmp_path: Path) -> dict[str, str]:
    env = dict(os.environ)
    env['ROS_DOMAIN_ID'] = str(100 + os.getpid() % 100)
    env.setdefault('RUST_LOG', 'info')
    return env


def start_recorder(tmp_path: Path, env: dict[str, str], name: str) -> subprocess.Popen:
    rec = subprocess.Popen(
        [binary('recorder'), '--ros-args', '-p', f'output_dir:={tmp_path}',
         '-p', f'bag_name:={name}', '-p', 'chunk_interval_s:=0.2'],
        env=env, stdout=subprocess.PIPE, stderr=(tmp_path / f'{name}.rec.log').open('w'),
        text=True,
    )
    first = rec.stdout.readline()
    assert first.startswith('bag: '), first
    return rec


def start_talker(tmp_path: Path, env: dict[str, str], name: str) -> subprocess.Popen:
    return subprocess.Popen(
        [binary('riskmerge_ros_demo'), 'talk', '--period-ms', '20'],
        env=env, stdout=subprocess.DEVNULL,
        stderr=(tmp_path / f'{name}.talk.log').open('w'), text=True,
    )


def talker_cycles(tmp_path: Path, name: str) -> int:
    """Cycles published so far: the highest `demo_talker cycle k` logged, plus one."""
    text = (tmp_path / f'{name}.talk.log').read_text()
    ks = [int(m) for m in re.findall(r'demo_talker cycle (\d+)', text)]
    return max(ks) + 1 if ks else 0


def recorded_cycles(bag: Path) -> tuple[list[int], list[int]]:
    decoded = decode_with_mcap_ros2(mcap_file(bag))
    merge = [m.cycle for m in decoded.get('/risk/merge', [])]
    clock = [round((m.clock.sec + m.clock.nanosec * 1e-9 - 1000.0) / 0.1)
             for m in decoded.get('/clock', [])]
    return merge, clock


def test_live_recording_loses_nothing(tmp_path: Path) -> None:
    env = dds_env(tmp_path)
    rec = start_recorder(tmp_path, env, 'live')
    talk = start_talker(tmp_path, env, 'live')
    try:
        time.sleep(3.0)
        talk.send_signal(signal.SIGINT)
        assert talk.wait(timeout=20) == 0
        time.sleep(0.5)
        rec.send_signal(signal.SIGINT)
        out, _ = rec.communicate(timeout=30)
        assert rec.returncode == 0, (tmp_path / 'live.rec.log').read_text()
    finally:
        for p in (talk, rec):
            if p.poll() is None:
                p.kill()
    published = talker_cycles(tmp_path, 'live')
    log = (tmp_path / 'live.talk.log').read_text()
    assert f'stopping after {published} cycles' in log
    final = json.loads(out.strip().splitlines()[-1])
    bag = Path(final['bag'])
    merge, clock = recorded_cycles(bag)
    for name, ks in (('/risk/merge', merge), ('/clock', clock)):
        assert ks, f'nothing recorded on {name}'
        # Everything from the first received sample to the last published one, in order.
        assert ks == list(range(ks[0], published)), (name, ks[:5], ks[-5:], published)
        # Discovery takes a moment; the recorder must be listening within ~1 s.
        assert ks[0] < 50, (name, ks[0])
        assert final['counts'][name] == len(ks)
    # The recorder's counts, `bag info` and rosbags agree.
    info = json.loads(subprocess.run([binary('riskmerge'), 'bag', 'info', '--json', bag],
                                     check=True, capture_output=True, text=True).stdout)
    assert info['finished'] is True
    assert {t['topic']: t['count'] for t in info['topics']} == final['counts']
    assert dict(check_with_rosbags(bag)) == final['counts']
    merge_topic = next(t for t in info['topics'] if t['topic'] == '/risk/merge')
    assert merge_topic['reliable'] is True  # the talker offers reliable (qos::state)


def test_kill9_then_info_and_recover(tmp_path: Path) -> None:
    env = dds_env(tmp_path)
    rec = start_recorder(tmp_path, env, 'k9')
    talk = start_talker(tmp_path, env, 'k9')
    try:
        time.sleep(3.0)
        rec.send_signal(signal.SIGKILL)
        rec.wait(timeout=10)
        at_kill = talker_cycles(tmp_path, 'k9')
        talk.send_signal(signal.SIGINT)
        talk.wait(timeout=20)
    finally:
        for p in (talk, rec):
            if p.poll() is None:
                p.kill()
    bag = tmp_path / 'k9'
    assert not (bag / 'metadata.yaml').exists()  # written only by a clean stop
    riskmerge = binary('riskmerge')
    info = json.loads(subprocess.run([riskmerge, 'bag', 'info', '--json', bag],
                                     check=True, capture_output=True, text=True).stdout)
    assert info['finished'] is False and info['has_footer'] is False
    counts = {t['topic']: t['count'] for t in info['topics']}
    assert counts.get('/risk/merge', 0) > 0
    subprocess.run([riskmerge, 'bag', 'recover', bag], check=True, capture_output=True)
    after = json.loads(subprocess.run([riskmerge, 'bag', 'info', '--json', bag],
                                      check=True, capture_output=True, text=True).stdout)
    assert after['finished'] is True and after['has_footer'] is True
    assert {t['topic']: t['count'] for t in after['topics']} == counts
    assert dict(check_with_rosbags(bag)) == counts
    merge, _clock = recorded_cycles(bag)
    assert merge == list(range(merge[0], merge[0] + len(merge)))
    # Lost at most the 0.2 s chunk interval (10 cycles of 20 ms) plus slack for the poll
    # loop and the time between the kill and reading the talker's log.
    assert merge[-1] >= at_kill - 1 - 25, (merge[-1], at_kill)


def test_play_republishes_with_timing_and_qos(tmp_path: Path) -> None:
    """A recorded bag played at --rate 2 into a second recorder: same messages, same bytes
    decoded, half the duration, the recorded reliability offered."""
    env = dds_env(tmp_path)
    rec = start_recorder(tmp_path, env, 'orig')
    talk = start_talker(tmp_path, env, 'orig')
    try:
        time.sleep(2.0)
        talk.send_signal(signal.SIGINT)
        talk.wait(timeout=20)
        time.sleep(0.3)
        rec.send_signal(signal.SIGINT)
        rec.communicate(timeout=30)
        assert rec.returncode == 0
        env2 = dict(env)
        env2['ROS_DOMAIN_ID'] = str(int(env['ROS_DOMAIN_ID']) + 1)
        rec2 = start_recorder(tmp_path, env2, 'replay')
        play = subprocess.run(
            [binary('riskmerge'), 'bag', 'play', tmp_path / 'orig', '--rate', '2',
             '--topics', '/risk/merge', '/clock'],
            env=env2, capture_output=True, text=True, timeout=60,
        )
        assert play.returncode == 0, play.stderr
        time.sleep(0.3)
        rec2.send_signal(signal.SIGINT)
        rec2.communicate(timeout=30)
    finally:
        for p in (talk, rec):
            if p.poll() is None:
                p.kill()
        if 'rec2' in locals() and rec2.poll() is None:
            rec2.kill()
    played = json.loads(play.stdout.strip().splitlines()[-1])['played']
    orig_merge, orig_clock = recorded_cycles(tmp_path / 'orig')
    new_merge, new_clock = recorded_cycles(tmp_path / 'replay')
    assert played == {'/risk/merge': len(orig_merge), '/clock': len(orig_clock)}
    assert new_merge == orig_merge and new_clock == orig_clock
    riskmerge = binary('riskmerge')
    infos = [json.loads(subprocess.run([riskmerge, 'bag', 'info', '--json', tmp_path / n],
                                       check=True, capture_output=True, text=True).stdout)
             for n in ('orig', 'replay')]
    ratio = infos[1]['duration_ns'] / infos[0]['duration_ns']
    assert 0.4 < ratio < 0.6, ratio
    assert all(t['reliable'] for t in infos[1]['topics'])
