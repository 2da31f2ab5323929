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
- The suite recorded (launch-scripts/merge.sh, every node its own process, lockstep): the
  bag, bare .mcap and directory, decodes completely with mcap-ros2-support and rosbags
  (hashes checked); per topic the recorder's count equals what the suite published (steps + 1
  per-step messages, the summary's events) and every DDS writer's samples are there from
  sequence number 1 with no gap; the recorded Surroundings played (`bag play --clock`) into a
  fresh `risk_assessment` give byte-identical MergeRisk, and `bag rerisk` finds no
  difference; a real-time 50 Hz run and a raw-sensor run are recorded with nothing lost;
  so is a real-time sensors-mode run beside a second publisher adding at least the suite's
  own message rate, on a machine loaded with two busy processes per core.
- bags/samples/: each sample bag is <= 3 MB, complete, described by its README, and the risk
  model still reproduces its posteriors (`bag rerisk`).

Binaries are looked up in $RISKMERGE_BIN_DIR, then $CARGO_TARGET_DIR/debug, then
<repo>/target/debug (`cargo build --workspace --bins`).
"""

from __future__ import annotations

import json
import os
import re
import signal
import sys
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


def played_span(bag: Path) -> int:
    """Receive-time span (ns) of the /risk/merge and /clock messages of `bag`."""
    with open(mcap_file(bag), 'rb') as f:
        times = [m.log_time for _, _, m in
                 make_reader(f).iter_messages(topics=['/risk/merge', '/clock'])]
    return max(times) - min(times)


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
        # The talker exits right after its last publish (it does not wait for the reader's
        # acknowledgement), so a last sample lost on the wire is never repaired: only that
        # one may be missing.
        assert ks in (list(range(ks[0], published)), list(range(ks[0], published - 1))), (
            name, ks[:5], ks[-5:], published)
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
    # The recorder's own /diagnostics are in the bag (written directly: RustDDS does not
    # deliver a participant's own samples), about one per second of the run.
    own = [s for m in decode_with_mcap_ros2(mcap_file(bag)).get('/diagnostics', [])
           for s in m.status if s.name == 'recorder: recording']
    assert len(own) >= 2, final['counts']
    assert all(s.hardware_id == 'recorder' for s in own)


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
    original = {f.name: f.read_bytes() for f in bag.iterdir()}
    # By default a new directory: the original is not touched, and not overwritten twice.
    subprocess.run([riskmerge, 'bag', 'recover', bag], check=True, capture_output=True)
    assert {f.name: f.read_bytes() for f in bag.iterdir()} == original
    new = tmp_path / 'k9.recovered'
    assert (new / 'metadata.yaml').is_file()
    again = subprocess.run([riskmerge, 'bag', 'recover', bag], capture_output=True, text=True)
    assert again.returncode == 2 and 'exists already' in again.stderr, again.stderr
    fresh = json.loads(subprocess.run([riskmerge, 'bag', 'info', '--json', new],
                                      check=True, capture_output=True, text=True).stdout)
    assert fresh['finished'] is True and fresh['has_footer'] is True
    assert {t['topic']: t['count'] for t in fresh['topics']} == counts
    # --in-place replaces the original.
    subprocess.run([riskmerge, 'bag', 'recover', '--in-place', bag], check=True,
                   capture_output=True)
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


def test_hostile_bags_are_clear_errors(tmp_path: Path) -> None:
    riskmerge = binary('riskmerge')
    # 20 bytes: the magic, then a record claiming 2^64-1 bytes. A clear error, exit 2.
    huge = tmp_path / 'huge.mcap'
    huge.write_bytes(b'\x89MCAP0\r\n' + b'\x05' + (2**64 - 1).to_bytes(8, 'little') + b'\0\0\0')
    for args in (['info'], ['export', '--topic', '/a']):
        r = subprocess.run([riskmerge, 'bag', *args[:1], huge, *args[1:]], capture_output=True,
                           text=True, timeout=60)
        assert r.returncode == 2, (args, r.returncode, r.stderr)
        assert 'huge.mcap: offset 8' in r.stderr and 'claims 18446744073709551615 bytes' in r.stderr, r.stderr
    # A chunk (within the file) above --max-record-bytes.
    bag, _ = write_samples(tmp_path, 'file')
    r = subprocess.run([riskmerge, 'bag', 'info', '--max-record-bytes', '100', bag],
                       capture_output=True, text=True, timeout=60)
    assert 'above the limit of 100' in r.stdout + r.stderr, (r.stdout, r.stderr)
    # metadata.yaml naming a file outside the directory.
    d = tmp_path / 'evil'
    d.mkdir()
    (d / 'metadata.yaml').write_text(
        'rosbag2_bagfile_information:\n  relative_file_paths:\n    - "../samples.mcap"\n')
    r = subprocess.run([riskmerge, 'bag', 'info', d], capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and '`..` leaves the bag directory' in r.stderr, r.stderr


def is_root() -> bool:
    return os.geteuid() == 0


def test_full_disk_stops_the_recorder_with_exit_3(tmp_path: Path) -> None:
    """On a small tmpfs the recorder runs out of space: it stops on its own with exit 3
    (not 1), says so, and what it wrote is recoverable. Root is needed to mount; CI is root,
    so there this is a failure, not a skip."""
    if not is_root():
        pytest.skip('needs root to mount a tmpfs')
    mnt = tmp_path / 'small'
    mnt.mkdir()
    subprocess.run(['mount', '-t', 'tmpfs', '-o', 'size=2m', 'tmpfs', mnt], check=True)
    try:
        # Leave ~160 KB: a few seconds of the talker at 50 Hz.
        (mnt / 'filler').write_bytes(b'\0' * (2 * 1024 * 1024 - 160 * 1024))
        env = dds_env(tmp_path)
        rec = subprocess.Popen(
            [binary('recorder'), '--ros-args', '-p', f'output_dir:={mnt}',
             '-p', 'bag_name:=full', '-p', 'chunk_interval_s:=0.2', '-p', 'compression:=none'],
            env=env, stdout=subprocess.PIPE, stderr=(tmp_path / 'full.rec.log').open('w'),
            text=True)
        talk = start_talker(tmp_path, env, 'full')
        try:
            out, _ = rec.communicate(timeout=60)
        finally:
            for p in (talk, rec):
                if p.poll() is None:
                    p.kill()
                    p.wait()
        log = (tmp_path / 'full.rec.log').read_text()
        assert rec.returncode == 3, (rec.returncode, log[-2000:])
        assert 'disk full' in log, log[-2000:]
        # What it wrote: recovered elsewhere, a run of consecutive cycles.
        out_dir = tmp_path / 'full.recovered'
        subprocess.run([binary('riskmerge'), 'bag', 'recover', mnt / 'full', '-o', out_dir],
                       check=True, capture_output=True, timeout=60)
        merge, _clock = recorded_cycles(out_dir)
        assert len(merge) > 10, merge
        assert merge == list(range(merge[0], merge[0] + len(merge)))
    finally:
        subprocess.run(['umount', '-l', mnt], check=False)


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
    # The timing of the played topics only: each bag also holds its recorder's own
    # /diagnostics, which span the recorder's whole life, not the replay.
    ratio = played_span(tmp_path / 'replay') / played_span(tmp_path / 'orig')
    assert 0.4 < ratio < 0.6, ratio
    assert all(t['reliable'] for t in infos[1]['topics'])


# ---------------------------------------------------------------------------------------
# The whole suite recorded: launch-scripts/merge.sh (every node its own process, recorder
# included), then the bag read back, counted against what was published, and replayed.

MERGE = REPO / 'launch-scripts' / 'merge.sh'
# One short lockstep merge (the AV merges ~10 s after it appears; about 500 steps).
RUN = ['--condition', 'congested', '--seed', '1', '--warm-up', '20', '--duration', '40']
# Topics sim_bridge publishes once per step (steps 0..=steps), and those the other nodes
# publish once per input of such a step (risk, planner, controller): in lockstep each has
# steps + 1 messages, plus at most one per resent step (a step unanswered for resend_s wall
# seconds is published again, and answered again from the nodes' caches).
PER_STEP = ['/clock', '/sim/ground_truth', '/perception/surroundings', '/risk/merge',
            '/planner/state', '/control/command', '/odom']
# sim_bridge's /tf is per step too, but a TFMessage has no header (its transforms carry the
# stamps); /tf_static is written once (transient local).
PER_STEP_TF = '/tf'


def suite_env(domain_offset: int = 0) -> dict[str, str]:
    env = dds_env(Path('.'))
    env['ROS_DOMAIN_ID'] = str(int(env['ROS_DOMAIN_ID']) + domain_offset)
    env['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    env.pop('ROS_LOCALHOST_ONLY', None)
    env.pop('ROS_STATIC_PEERS', None)
    env['RISKMERGE_BIN_DIR'] = str(binary('sim_bridge').parent)
    return env


def run_recorded_merge(out: Path, name: str, form: str, clock: str, domain_offset: int,
                       extra: tuple[str, ...] = ()) -> dict:
    """Runs merge.sh with the recorder; returns summary, recorder report and bag path. Each
    run gets its own domain (`domain_offset`): a previous run's participants stay in DDS
    discovery until their leases expire, and their readers would count as subscribers."""
    for n in ('sim_bridge', 'risk_assessment', 'planner', 'controller', 'recorder'):
        binary(n)  # fail early, naming what is missing
    logs = out / f'{name}.logs'
    p = subprocess.run([MERGE, '--no-build', '--clock', clock, *RUN, *extra, '--bag-dir', out,
                        '--bag-name', name, '--bag-form', form, '--log-dir', logs],
                       env=suite_env(domain_offset), capture_output=True, text=True, timeout=300,
                       start_new_session=True)
    assert p.returncode == 0, p.stdout + p.stderr
    summary = json.loads(next(ln for ln in p.stdout.splitlines()
                              if ln.startswith('summary: '))[len('summary: '):])
    bag_line = [ln for ln in p.stdout.splitlines() if ln.startswith('bag: ')]
    report = json.loads((logs / 'recorder.out').read_text().strip().splitlines()[-1])
    bag = Path(report['bag'])
    assert bag_line == [f'bag: {bag}'], p.stdout
    assert bag == (out / (f'{name}.mcap' if form == 'file' else name))
    return {'summary': summary, 'report': report, 'bag': bag, 'logs': logs}


@pytest.fixture(scope='module')
def suite_bag(request, tmp_path_factory) -> dict:
    """One recorded lockstep merge per bag form (`request.param`), shared by the tests."""
    out = tmp_path_factory.mktemp(f'suite_{request.param}')
    offset = {'directory': 2, 'file': 3}[request.param]
    return run_recorded_merge(out, 'merge', request.param, 'lockstep', offset) | {
        'form': request.param}


def check_bare_with_rosbags(path: Path) -> Counter:
    """rosbags reads a bare .mcap (AnyReader decodes every message with the schemas in the
    file); it takes no type hash from a bare file, so the channels' `topic_type_hash` is
    compared here with rosbags' RIHS01 of the .msg files."""
    store = msg_typestore()
    with path.open('rb') as f:
        summary = make_reader(f).get_summary()
    for channel in summary.channels.values():
        schema = summary.schemas[channel.schema_id]
        assert channel.metadata['topic_type_hash'] == store.hash_rihs01(schema.name), channel.topic
    counts: Counter = Counter()
    with AnyReader([path]) as reader:
        for conn, _timestamp, raw in reader.messages():
            reader.deserialize(raw, conn.msgtype)
            counts[conn.topic] += 1
    return counts


def stamps_of(bag: Path, topic: str) -> list[int]:
    """The header stamps (ns) of `topic`'s messages in the bag, in log order (/clock: its
    clock field)."""
    from mcap_ros2.reader import read_ros2_messages
    files = sorted(bag.glob('*.mcap')) if bag.is_dir() else [bag]
    out = []
    for f in files:
        for m in read_ros2_messages(str(f), topics=[topic]):
            t = m.ros_msg.clock if topic == '/clock' else m.ros_msg.header.stamp
            out.append(t.sec * 1_000_000_000 + t.nanosec)
    return out


def trailing_holds(bag: Path) -> int:
    """The /control/command messages after the last step's own: stamped like the last one,
    straight wheels, braking at the controller's fail-safe deceleration."""
    from mcap_ros2.reader import read_ros2_messages
    files = sorted(bag.glob('*.mcap')) if bag.is_dir() else [bag]
    cmds = [m.ros_msg for f in files for m in read_ros2_messages(str(f), topics=['/control/command'])]
    if not cmds:
        return 0
    last = max((c.header.stamp.sec, c.header.stamp.nanosec) for c in cmds)
    at_last = [c for c in cmds if (c.header.stamp.sec, c.header.stamp.nanosec) == last]
    holds = [c for c in at_last[1:] if c.drive.steering_angle == 0.0 and c.drive.acceleration < 0]
    return len(holds)


# In real time the launcher stops every node (SIGINT) as soon as sim_bridge has ended, while
# the last step's messages may still be on their way down the pipeline (perception → risk →
# planner → controller, each on its own schedule): a node may be stopped before it answered
# the last step or two. That is the end of the run, not a loss; a message missing anywhere
# else is. The cut allowed, in sim time:
REALTIME_TAIL_S = 0.25
# In sensors mode the pipeline starts with perception's first Surroundings, which needs every
# sensor stream it reads (best effort in real time) heard once: on a loaded machine that can
# be a step or three after sim_bridge's first (one CI-like run here: 20.06 s for a first step
# of 20.00 s). That is the start of the run, not a loss: the writers' sequence numbers, from
# 1 with no gap, say the recorder has every sample perception wrote. The start allowed:
REALTIME_HEAD_S = 0.25


def assert_every_step_in_order(bag: Path, topic: str, clock: list[int],
                               late_start: bool = False) -> None:
    """Real time: `topic`'s distinct stamps, in log order, are the sim steps from the first
    one on with none missing (the trailing fail-safe holds of the controller aside), cut at
    most REALTIME_TAIL_S before the last step; with `late_start`, beginning at most
    REALTIME_HEAD_S after the first step."""
    stamps = stamps_of(bag, topic)
    if topic == '/control/command':
        stamps = stamps[:len(stamps) - trailing_holds(bag)]
    assert stamps, topic
    start = clock.index(stamps[0]) if late_start and stamps[0] in clock else 0
    head_s = (clock[start] - clock[0]) / 1e9
    assert head_s <= REALTIME_HEAD_S, (topic, head_s)
    assert stamps == clock[start:start + len(stamps)], (topic, start, len(stamps), len(clock))
    cut_s = (clock[-1] - stamps[-1]) / 1e9
    assert cut_s <= REALTIME_TAIL_S, (topic, cut_s, len(stamps), len(clock))


def assert_nothing_lost(report: dict, summary: dict) -> None:
    """Recorder counts against what the suite published (see PER_STEP) and against the DDS
    writers' own sequence numbers (every writer's samples 1..last, none missing). In real
    time, per step: every step in order up to the end of the run (see REALTIME_TAIL_S)."""
    steps, events, resends = summary['steps'], summary['events'], summary['resends']
    counts, writers = report['counts'], report['writers']
    assert report['gaps'] == 0, writers
    for topic, spans in writers.items():
        for w in spans:
            assert w['gaps'] == 0, (topic, w)
    realtime = summary['clock_mode'] == 'realtime'
    bag = Path(report['bag'])
    clock = stamps_of(bag, '/clock') if realtime else []
    if realtime:
        # sim_bridge's own topics: every step, 0..=steps, none cut.
        assert len(clock) == steps + 1 and clock == sorted(set(clock)), (len(clock), steps)
    # Sensors mode: perception, not sim_bridge, writes /perception/surroundings.
    sensors = any(t.startswith('/sensors/') and n > 0 for t, n in counts.items())
    for topic in PER_STEP + [PER_STEP_TF]:
        n = counts[topic]
        if realtime:
            if topic != PER_STEP_TF:
                own = topic in ('/clock', '/sim/ground_truth', '/odom')  # sim_bridge's
                assert_every_step_in_order(bag, topic, clock, late_start=sensors and not own)
            if topic in ('/clock', '/sim/ground_truth', '/odom', PER_STEP_TF):
                assert n == steps + 1, (topic, n, steps)
        elif resends == 0:
            assert n == steps + 1, (topic, n, steps)
        else:
            assert steps + 1 <= n <= steps + 1 + resends, (topic, n, steps, resends)
        [w] = writers[topic]
        assert (w['first'], w['last'], w['received']) == (1, n, n), (topic, w)
    assert counts['/tf_static'] == 1
    [w] = writers['/tf_static']
    assert (w['first'], w['last'], w['received']) == (1, 1, 1), w
    assert counts['/planner/events'] == events
    assert counts['/sim/events'] == 2  # scenario start and end
    [w] = writers['/sim/events']
    assert (w['first'], w['last']) == (1, 2)


BOTH_FORMS = pytest.mark.parametrize('suite_bag', ['directory', 'file'], indirect=True)


@BOTH_FORMS
def test_suite_bag_decodes_completely(suite_bag: dict) -> None:
    bag, report = suite_bag['bag'], suite_bag['report']
    decoded = decode_with_mcap_ros2(mcap_file(bag))  # every message, schemas from the file
    recorded = {t: n for t, n in report['counts'].items() if n > 0}
    assert {t: len(v) for t, v in decoded.items()} == recorded
    if suite_bag['form'] == 'directory':
        assert (bag / 'metadata.yaml').is_file()
        assert dict(check_with_rosbags(bag)) == recorded
    else:
        assert bag.is_file() and bag.suffix == '.mcap'
        assert dict(check_bare_with_rosbags(bag)) == recorded
    info = json.loads(subprocess.run([binary('riskmerge'), 'bag', 'info', '--json', bag],
                                     check=True, capture_output=True, text=True).stdout)
    assert info['finished'] is True and info['form'] == suite_bag['form']
    assert {t['topic']: t['count'] for t in info['topics']} == report['counts']
    # Log times are sim time (use_sim_time): the first /clock of the run is the warm-up end.
    clock = decoded['/clock']
    assert clock[0].clock.sec == 20 and clock[0].clock.nanosec == 0
    assert info['start_ns'] == 20_000_000_000
    # Contents: one MergeRisk per Surroundings, same stamps, in order.
    def stamps(msgs: list) -> list[tuple[int, int]]:
        return [(m.header.stamp.sec, m.header.stamp.nanosec) for m in msgs]

    assert stamps(decoded['/risk/merge']) == stamps(decoded['/perception/surroundings'])
    assert any(m.state == 3 for m in decoded['/planner/state'])  # the AV merged


@BOTH_FORMS
def test_suite_bag_counts_equal_published(suite_bag: dict) -> None:
    s = suite_bag['summary']
    assert s['clock_mode'] == 'lockstep' and s['completed_run'] is True
    assert s['steps'] > 300
    assert_nothing_lost(suite_bag['report'], s)
    log = (suite_bag['logs'] / 'recorder.log').read_text()
    for topic in PER_STEP:
        n = suite_bag['report']['counts'][topic]
        assert f'recorded {n} message(s) on {topic} (1 writer(s); 0 lost' in log


def raw_messages(bag: Path, topic: str) -> list[bytes]:
    with mcap_file(bag).open('rb') as f:
        return [m.data for _s, c, m in make_reader(f).iter_messages(topics=[topic])
                if c.topic == topic]


@pytest.mark.parametrize('suite_bag', ['directory'], indirect=True)
def test_play_into_fresh_risk_assessment_reproduces_posteriors(suite_bag: dict,
                                                                tmp_path: Path) -> None:
    """The recorded Surroundings played into a new risk_assessment process: the MergeRisk it
    publishes are byte-for-byte the recorded ones, and `bag rerisk` finds no difference.
    The player waits for both readers of the topic (risk_assessment and the recorder)."""
    bag = suite_bag['bag']
    env = suite_env(domain_offset=6)  # a domain no other test of this module uses
    cfg = REPO / 'config'
    risk = subprocess.Popen(
        [binary('risk_assessment'), '--ros-args', '--params-file', cfg / 'suite.param.yaml',
         '--params-file', cfg / 'risk_assessment.param.yaml'],
        env=env, stdout=subprocess.DEVNULL, stderr=(tmp_path / 'risk.log').open('w'))
    rec = None
    try:
        rec = subprocess.Popen(
            [binary('recorder'), '--ros-args', '-p', f'output_dir:={tmp_path}',
             '-p', 'bag_name:=replay', '-p', 'use_sim_time:=true'],
            env=env, stdout=subprocess.PIPE, stderr=(tmp_path / 'rec.log').open('w'), text=True)
        assert rec.stdout.readline().startswith('bag: ')
        play = subprocess.run(
            [binary('riskmerge'), 'bag', 'play', bag, '--topics', '/perception/surroundings',
             '--clock', '--rate', '5', '--wait-subscribers', '2', '--delay', '0.5'],
            env=env, capture_output=True, text=True, timeout=120)
        assert play.returncode == 0, play.stderr
        time.sleep(0.5)
        for p in (risk, rec):
            p.send_signal(signal.SIGINT)
        assert risk.wait(timeout=20) == 0, (tmp_path / 'risk.log').read_text()[-2000:]
        out, _ = rec.communicate(timeout=30)
        assert rec.returncode == 0, (tmp_path / 'rec.log').read_text()[-2000:]
    finally:
        for p in (risk, rec):
            if p is not None and p.poll() is None:
                p.kill()
    played = json.loads(play.stdout.strip().splitlines()[-1])
    n = suite_bag['report']['counts']['/perception/surroundings']
    assert played == {'played': {'/perception/surroundings': n}, 'failures': 0}
    report = json.loads(out.strip().splitlines()[-1])
    assert report['gaps'] == 0
    original = raw_messages(bag, '/risk/merge')
    fresh = raw_messages(tmp_path / 'replay', '/risk/merge')
    assert len(original) == n and len(fresh) == n, (len(original), len(fresh), n)
    for k, (a, b) in enumerate(zip(original, fresh)):
        assert a == b, f'MergeRisk #{k} differs'
    # The offline re-run agrees on both bags: zero differences, every message matched.
    for b in (bag, tmp_path / 'replay'):
        r = subprocess.run([binary('riskmerge'), 'bag', 'rerisk', b],
                           check=True, capture_output=True, text=True, timeout=120)
        lines = r.stdout.strip().splitlines()
        result = json.loads(lines[-1])
        assert len(lines) == 1, lines[:10]  # no difference printed
        assert result['differing'] == 0 and result['unmatched'] == 0, result
        assert result['compared'] == n == result['recorded_risk_messages'], result


def test_realtime_50hz_run_recorded_without_drops(tmp_path: Path) -> None:
    """A real-time run (50 Hz, every topic): the recorder keeps up, nothing lost."""
    r = run_recorded_merge(tmp_path, 'rt', 'directory', 'realtime', 4)
    s = r['summary']
    assert s['clock_mode'] == 'realtime' and s['completed_run'] is True
    assert 0.9 < s['real_time_factor'] < 1.1, s['real_time_factor']
    assert_nothing_lost(r['report'], s)
    assert dict(check_with_rosbags(r['bag'])) == {
        t: n for t, n in r['report']['counts'].items() if n > 0}


SENSOR_TOPICS = ['/sensors/camera_left/lane_marking', '/sensors/camera_right/lane_marking',
                 '/sensors/radar_front/tracks', '/sensors/radar_rear/tracks',
                 '/sensors/radar_left/tracks', '/sensors/radar_right/tracks',
                 '/sensors/gps/fix', '/odom']


def test_sensor_perception_run_records_every_topic_from_its_first_sample(tmp_path: Path) -> None:
    """With the perception node and raw sensors, every topic of the run is in the bag, and
    every writer's samples are there from its first (sequence number 1), none missing.
    (/diagnostics is the exception allowed: nodes publish it once at start-up, volatile,
    possibly before the recorder has matched them.)"""
    r = run_recorded_merge(tmp_path, 'sensors', 'directory', 'lockstep', 5,
                           ('--perception', 'sensors'))
    s, report = r['summary'], r['report']
    assert_nothing_lost(report, s)
    for topic in SENSOR_TOPICS:
        assert report['counts'][topic] > 50, (topic, report['counts'])
    for topic, spans in report['writers'].items():
        if topic == '/diagnostics':
            continue
        for w in spans:
            assert w['first'] == 1 and w['gaps'] == 0, (topic, w)
    assert dict(check_with_rosbags(r['bag'])) == {
        t: n for t, n in report['counts'].items() if n > 0}


# ---------------------------------------------------------------------------------------
# bags/samples/ (launch-scripts/make_sample_bags.sh): small, complete, and golden for the
# risk model.

SAMPLES = REPO / 'bags' / 'samples'
SAMPLE_NAMES = ['merge_uncongested', 'merge_near_congested', 'merge_congested', 'lane_change']


@pytest.mark.parametrize('name', SAMPLE_NAMES)
def test_sample_bag_is_small_complete_and_rerisk_clean(name: str) -> None:
    """Sensors-mode runs (issue 20 item 2): every topic, the raw sensors and the scene
    included (risk_assessment writes /risk/merge every step in the lane change too)."""
    bag = SAMPLES / name
    regen = 'regenerate with launch-scripts/make_sample_bags.sh'
    assert (bag / 'metadata.yaml').is_file(), f'{bag} missing; {regen}'
    size = sum(p.stat().st_size for p in bag.iterdir())
    assert size <= 3 * 1024 * 1024, (name, size)
    counts = dict(check_with_rosbags(bag))
    for topic in PER_STEP:
        assert counts[topic] > 300, (topic, counts)
    for topic in SENSOR_TOPICS + ['/scene/markers']:
        assert counts[topic] > 50, (topic, counts)
    assert counts['/scene/road'] == 1 and counts['/tf_static'] == 1
    assert counts['/sim/events'] == 2
    readme = (SAMPLES / 'README.md').read_text()
    section = readme.split(f'## `{name}/`', 1)[1].split('\n## ', 1)[0]
    for topic, n in counts.items():
        assert f'| `{topic}` |' in section and section.count(f'| {n} |') >= 1, (name, topic)
    r = subprocess.run([binary('riskmerge'), 'bag', 'rerisk', bag],
                       check=True, capture_output=True, text=True, timeout=120)
    result = json.loads(r.stdout.strip().splitlines()[-1])
    assert result['differing'] == 0 and result['unmatched'] == 0, (
        f'the risk model no longer reproduces {name}: {r.stdout[-3000:]}; if intended, {regen}')
    assert result['compared'] == counts['/risk/merge']


def cpu_seconds(pid: int) -> float:
    """User + system CPU time of process `pid` so far (Linux /proc)."""
    fields = Path(f'/proc/{pid}/stat').read_text().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


def test_recording_loses_nothing_at_twice_the_rate_on_a_loaded_machine(tmp_path: Path) -> None:
    """A real-time sensors-mode run recorded while a second publisher (`riskmerge_ros_demo
    talk` every 1 ms on /flood/*, reliable writers deep enough for a stalled reader) adds at
    least as many messages per second as the suite itself publishes, and two busy processes per
    core load the machine: every DDS writer's samples are in the bag with no gap in its
    sequence numbers, and the suite's per-step topics hold every step."""
    offset = 7  # a domain no other test of this module uses
    env = suite_env(offset)
    spinners = [subprocess.Popen([sys.executable, '-c', 'while True: pass'])
                for _ in range(2 * (os.cpu_count() or 1))]
    flood_env = env | {'RUST_LOG': 'warn'}  # no log line (and /rosout message) per cycle
    flood = subprocess.Popen(
        [binary('riskmerge_ros_demo'), 'talk', '--period-ms', '1', '--depth', '5000',
         '--ros-args', '-r', '/clock:=/flood/clock', '-r', '/risk/merge:=/flood/risk/merge',
         '-r', '/diagnostics:=/flood/diagnostics'],
        env=flood_env, stdout=subprocess.DEVNULL,
        stderr=(tmp_path / 'flood.log').open('w'))
    try:
        t0 = time.monotonic()
        r = run_recorded_merge(tmp_path, 'load', 'directory', 'realtime', offset,
                               ('--perception', 'sensors'))
        wall = time.monotonic() - t0
        busy = sum(cpu_seconds(p.pid) for p in spinners)
    finally:
        for p in spinners:
            p.kill()
        flood.send_signal(signal.SIGINT)
        try:
            flood.wait(timeout=20)
        except subprocess.TimeoutExpired:
            flood.kill()
    s, report = r['summary'], r['report']
    # The machine was loaded: the spinners took a large share of every core's time beside
    # the run (with the suite's own use and anything else running, their fair share is less
    # than all of it).
    assert busy >= 0.4 * wall * (os.cpu_count() or 1), (busy, wall)
    # Nothing lost: every writer of every topic from its first recorded sample on, no gap;
    # the suite's per-step topics hold every step.
    for topic, spans in report['writers'].items():
        for w in spans:
            assert w['gaps'] == 0 and w['received'] == w['last'] - w['first'] + 1, (topic, w)
    assert_nothing_lost(report, s)
    # The rate was at least twice the suite's: the flood's topics carried as many messages
    # per second of the run as all the suite's topics together.
    counts = report['counts']
    flood_n = sum(n for t, n in counts.items() if t.startswith('/flood/'))
    suite_n = sum(n for t, n in counts.items() if not t.startswith('/flood/'))
    assert counts.get('/flood/risk/merge', 0) > 0, counts
    assert flood_n >= suite_n, (flood_n, suite_n, counts)
