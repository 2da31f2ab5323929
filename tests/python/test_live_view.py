"""The live view (issue 20, item 3): the suite's topics over the Foxglove WebSocket protocol.

A client written here from the protocol's specification (the Foxglove WebSocket protocol,
which the Foxglove SDK negotiates as `foxglove.sdk.v1` — foxglove.websocket.v1 under its new
name, the one current Foxglove apps, Lichtblick and foxglove_bridge 3 use: JSON text frames `serverInfo`, `advertise`, `subscribe`; binary `messageData` frames, opcode 1, then
the subscription id as u32 LE, the log time as u64 LE and the payload) connects to the
`live_view` node and decodes what it receives with mcap-ros2-support's deserializer, built
from the `ros2msg` schema text the server advertised. The oracle is independent of the live
node: the bag the recorder wrote of the same run, read with the `mcap` package (every
forwarded payload must be byte-equal to the recorded sample of the same header stamp, and
decode to the same values), and, for the hostile cases, the bytes of a bag played into the
graph with `riskmerge bag play`.

- `test_live_view_serves_the_run_as_the_bag_holds_it`: merge.sh in lockstep with
  `--live --live-port 0`; a client subscribed to `/risk/merge` while a second client that
  subscribed to every channel never reads (a stuck viewer must delay nobody).
- `test_bad_clients_and_bad_samples_do_not_stop_the_node`: malformed and unknown client
  operations, a connection dropped mid-handshake, and malformed samples (a truncated
  `/risk/merge` and `/clock`); the node keeps serving, forwards the samples unchanged, and
  stops cleanly on SIGINT.

Uses DDS domains 230-232. Needs `cargo build --workspace --bins` (RISKMERGE_BIN_DIR).
"""

from __future__ import annotations

import asyncio
import json
import os
import re
import signal
import socket
import struct
import subprocess
import time
from pathlib import Path
from typing import Any

import pytest
import websockets
from mcap.reader import make_reader
from mcap.writer import Writer
from mcap_ros2._dynamic import generate_dynamic

REPO = Path(__file__).resolve().parents[2]
BIN_DIR = Path(os.environ.get('RISKMERGE_BIN_DIR') or REPO / 'target' / 'debug')
# 230-232: the brief's 233-239 do not exist (RTPS port 7400 + 250 * domain must fit in 16
# bits, so every node refuses a domain above 232); these are free but for one other test.
DOMAIN_ID = 230 + os.getpid() % 3
# The protocol's name since the SDK (foxglove_bridge 3.x): foxglove.websocket.v1 renamed, the
# frames unchanged. `foxglove.sdk.v1.1` (advertisements referring to a schema table) is not
# offered: a v1 client gets every schema inline.
SUBPROTOCOL = 'foxglove.sdk.v1'
OLD_SUBPROTOCOL = 'foxglove.websocket.v1'
MESSAGE_DATA = 0x01
TIME = 0x02
MERGE_RISK = 'riskmerge_msgs/msg/MergeRisk'
SAMPLE_BAG = REPO / 'bags' / 'samples' / 'merge_congested'


def env() -> dict[str, str]:
    e = dict(os.environ)
    e['ROS_DOMAIN_ID'] = str(DOMAIN_ID)
    e['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    e['RISKMERGE_BIN_DIR'] = str(BIN_DIR)
    e.pop('ROS_LOCALHOST_ONLY', None)
    e.pop('ROS_STATIC_PEERS', None)
    return e


@pytest.fixture(scope='module', autouse=True)
def binaries():
    missing = [n for n in ('sim_bridge', 'risk_assessment', 'planner', 'controller', 'recorder',
                           'live_view', 'riskmerge') if not (BIN_DIR / n).is_file()]
    if missing:
        pytest.fail(f'missing {missing} in {BIN_DIR}: cargo build --workspace --bins')


def read_line(proc: subprocess.Popen, prefix: str, timeout: float) -> str:
    """The first stdout line of `proc` starting with `prefix` (within `timeout` s)."""
    deadline = time.monotonic() + timeout
    seen = []
    while time.monotonic() < deadline:
        line = proc.stdout.readline()
        if not line:
            if proc.poll() is not None:
                break
            continue
        seen.append(line)
        if line.startswith(prefix):
            return line[len(prefix):].strip()
    raise AssertionError(f'no {prefix!r} line; stdout: {"".join(seen)[-2000:]}')


def parse_message_data(frame: bytes) -> tuple[int, int, bytes]:
    """(subscription id, log time ns, payload) of a binary messageData frame."""
    assert frame[0] == MESSAGE_DATA, frame[:1]
    sub, log_time = struct.unpack_from('<IQ', frame, 1)
    return sub, log_time, frame[13:]


class Client:
    """A foxglove.websocket.v1 client: serverInfo, advertise, subscribe, messageData."""

    def __init__(self, ws):
        self.ws = ws
        self.server_info: dict[str, Any] | None = None
        self.channels: dict[int, dict[str, Any]] = {}   # channel id -> advertised channel
        self.subscriptions: dict[int, int] = {}         # subscription id -> channel id
        self.messages: dict[str, list[tuple[int, bytes]]] = {}
        self.times: list[int] = []

    async def handle(self, frame) -> None:
        if isinstance(frame, str):
            msg = json.loads(frame)
            if msg['op'] == 'serverInfo':
                self.server_info = msg
            elif msg['op'] == 'advertise':
                for ch in msg['channels']:
                    self.channels[ch['id']] = ch
            elif msg['op'] == 'unadvertise':
                for cid in msg['channelIds']:
                    self.channels.pop(cid, None)
            return
        if frame[0] == MESSAGE_DATA:
            sub, log_time, payload = parse_message_data(frame)
            topic = self.channels[self.subscriptions[sub]]['topic']
            self.messages.setdefault(topic, []).append((log_time, payload))
        elif frame[0] == TIME:
            self.times.append(struct.unpack_from('<Q', frame, 1)[0])

    async def subscribe(self, topics: set[str] | None) -> list[str]:
        """Subscribes to the advertised channels of `topics` (None: all) not subscribed yet."""
        done = set(self.subscriptions.values())
        new = [cid for cid, ch in self.channels.items()
               if cid not in done and (topics is None or ch['topic'] in topics)]
        if not new:
            return []
        subs = []
        for cid in new:
            sid = len(self.subscriptions) + 1
            self.subscriptions[sid] = cid
            subs.append({'id': sid, 'channelId': cid})
        await self.ws.send(json.dumps({'op': 'subscribe', 'subscriptions': subs}))
        return [self.channels[c]['topic'] for c in new]


def channel_of(client: Client, topic: str) -> dict[str, Any]:
    chans = [ch for ch in client.channels.values() if ch['topic'] == topic]
    assert len(chans) == 1, (topic, sorted(ch['topic'] for ch in client.channels.values()))
    return chans[0]


def bag_messages(bag: Path, topic: str) -> tuple[list[tuple[int, bytes]], str]:
    """(log time, raw CDR) of every message on `topic` of a bag (file or directory) in file
    order, and the topic's schema text."""
    files = [bag] if bag.suffix == '.mcap' else sorted(bag.glob('*.mcap'))
    assert len(files) == 1, files
    out, schema_text = [], None
    with files[0].open('rb') as f:
        for schema, channel, message in make_reader(f).iter_messages(topics=[topic]):
            out.append((message.log_time, message.data))
            schema_text = schema.data.decode()
    assert schema_text is not None, (bag, topic)
    return out, schema_text


def stamp_of(decoded) -> tuple[int, int]:
    return decoded.header.stamp.sec, decoded.header.stamp.nanosec


# ---------------------------------------------------------------------------------------------
def test_live_view_serves_the_run_as_the_bag_holds_it(tmp_path: Path):
    log_dir = tmp_path / 'logs'
    started = time.monotonic()
    suite = subprocess.Popen(
        [str(REPO / 'launch-scripts' / 'merge.sh'), '--no-build', '--clock', 'lockstep',
         '--seed', '3', '--warm-up', '20', '--duration', '30', '--timeout', '120',
         '--live', '--live-port', '0', '--log-dir', str(log_dir),
         '--bag-dir', str(tmp_path / 'bags'), '--bag-name', 'live'],
        env=env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        start_new_session=True)
    try:
        url = read_line(suite, 'live: ', 30)
        assert re.fullmatch(r'ws://127\.0\.0\.1:\d+', url), url
        assert not url.endswith(':0') and not url.endswith(':8765'), url

        async def watch() -> tuple[Client, Client]:
            async with websockets.connect(url, subprotocols=[SUBPROTOCOL],
                                          max_size=1 << 24) as ws, \
                    websockets.connect(url, subprotocols=[SUBPROTOCOL], max_size=1 << 24,
                                       max_queue=1) as stuck_ws:
                assert ws.subprotocol == SUBPROTOCOL
                good, stuck = Client(ws), Client(stuck_ws)
                stuck_reads = 0
                while True:
                    try:
                        frame = await asyncio.wait_for(ws.recv(), timeout=60)
                    except websockets.ConnectionClosed:
                        return good, stuck
                    await good.handle(frame)
                    await good.subscribe({'/risk/merge'})
                    # The stuck client reads its serverInfo and a few advertisements,
                    # subscribes to everything, then never reads again.
                    while stuck_reads < 3:
                        try:
                            f = await asyncio.wait_for(stuck_ws.recv(), timeout=0.01)
                        except (asyncio.TimeoutError, websockets.ConnectionClosed):
                            break
                        await stuck.handle(f)
                        stuck_reads += 1
                        await stuck.subscribe(None)

        good, stuck = asyncio.run(watch())
        out, err = suite.communicate(timeout=120)
    finally:
        if suite.poll() is None:
            os.killpg(suite.pid, signal.SIGKILL)
            suite.communicate(timeout=10)
    took = time.monotonic() - started
    assert suite.returncode == 0, (suite.returncode, out[-2000:], err[-3000:])
    print(f'suite with live view: {took:.1f} s')
    assert stuck.subscriptions, 'the stuck client subscribed to nothing'

    # serverInfo: the node's name, sim time offered (use_sim_time), and the time messages
    # the server sent follow /clock.
    info = good.server_info
    assert info is not None and info['name'] == 'riskmerge live_view', info
    assert 'time' in info['capabilities'], info
    assert good.times, 'no time message'

    # The channel: cdr, ros2msg, the ROS 2 names, the recorder's schema text.
    bag = Path(next(ln[len('bag: '):] for ln in out.splitlines() if ln.startswith('bag: ')))
    recorded, schema_text = bag_messages(bag, '/risk/merge')
    ch = channel_of(good, '/risk/merge')
    assert ch['encoding'] == 'cdr' and ch['schemaEncoding'] == 'ros2msg', ch
    assert ch['schemaName'] == MERGE_RISK, ch
    assert ch['schema'] == schema_text
    # Every other topic of the bag was advertised too, under the bag's type names.
    advertised = {c['topic'] for c in good.channels.values()}
    with next(bag.glob('*.mcap')).open('rb') as f:
        summary = make_reader(f).get_summary()
    bag_topics = {c.topic for c in summary.channels.values()}
    assert bag_topics - {'/diagnostics', '/rosout'} <= advertised, bag_topics - advertised

    live = good.messages.get('/risk/merge', [])
    assert len(live) >= 100, len(live)
    decode = generate_dynamic(ch['schemaName'], ch['schema'])[ch['schemaName']]
    bag_decode = generate_dynamic(MERGE_RISK, schema_text)[MERGE_RISK]
    by_stamp = {}
    for log_time, data in recorded:
        by_stamp[stamp_of(bag_decode(data))] = (log_time, data)
    stamps = []
    for log_time, payload in live:
        m = decode(payload)
        st = stamp_of(m)
        stamps.append(st)
        assert st in by_stamp, st
        bag_log_time, bag_data = by_stamp[st]
        # Forwarded unchanged: the recorded sample, byte for byte.
        assert payload == bag_data, st
        # Sane values, as the decoder read them from the advertised schema.
        for side in (m.lead, m.lag):
            assert 0.0 <= side.posterior <= 1.0 and 0.0 <= side.prior <= 1.0, side
        assert m.threshold == pytest.approx(0.5)
        assert m.safe_to_merge == (m.lead.posterior < m.threshold
                                   and m.lag.posterior < m.threshold), m
        # Log time: sim time (the last /clock heard, which may be a step behind the
        # stamp in lockstep), as the recorder gives it, within a few steps.
        stamp_ns = st[0] * 1_000_000_000 + st[1]
        assert abs(log_time - stamp_ns) <= 500_000_000, (st, log_time)
        assert abs(log_time - bag_log_time) <= 200_000_000, (st, log_time, bag_log_time)
    # In order, none twice, and every recorded sample between the first and the last one
    # received reached the reading client (the stuck one cost it nothing).
    assert stamps == sorted(stamps) and len(set(stamps)) == len(stamps)
    cycles = [decode(p).cycle for _, p in live]
    assert cycles == sorted(cycles)
    span = [s for s in by_stamp if stamps[0] <= s <= stamps[-1]]
    assert sorted(span) == stamps, (len(span), len(stamps))
    assert good.times[-1] >= live[-1][0] - 500_000_000

    # The node's own account at SIGINT: what it took and that it stopped cleanly.
    node_out = (log_dir / 'live_view.out').read_text().splitlines()
    assert node_out[0] == f'live: {url}', node_out[:1]
    final = json.loads(node_out[-1])
    assert final['received']['/risk/merge'] >= len(live), final
    assert 'stopping' in (log_dir / 'live_view.log').read_text()


# ---------------------------------------------------------------------------------------------
def crafted_bag(path: Path) -> list[bytes]:
    """A bag of /risk/merge and /clock samples, some malformed, as `bag play` publishes them;
    returns the /risk/merge payloads in order."""
    recorded, schema_text = bag_messages(SAMPLE_BAG, '/risk/merge')
    clocks, clock_schema = bag_messages(SAMPLE_BAG, '/clock')
    good = [d for _, d in recorded[:20]]
    # Truncated samples of whole 4-byte words: RTPS carries a payload padded to 4 bytes (a
    # reader cannot tell padding from data), so only those arrive byte-exact.
    risk = good[:5] + [good[5][:12], b'\x00\x01\x00\x00'] + good[5:]
    with path.open('wb') as f:
        w = Writer(f)
        w.start(profile='ros2', library='test_live_view')
        rs = w.register_schema(MERGE_RISK, 'ros2msg', schema_text.encode())
        cs = w.register_schema('rosgraph_msgs/msg/Clock', 'ros2msg', clock_schema.encode())
        qos = ('- history: 1\n  depth: 64\n  reliability: 1\n  durability: 2\n')
        rc = w.register_channel('/risk/merge', 'cdr', rs, {'offered_qos_profiles': qos})
        cc = w.register_channel('/clock', 'cdr', cs, {'offered_qos_profiles': qos})
        t = clocks[0][0]
        for i, d in enumerate(risk):
            # A truncated /clock beside each malformed /risk/merge, a good one otherwise.
            c = clocks[i][1] if len(d) > 20 else clocks[i][1][:6]
            w.add_message(cc, log_time=t, publish_time=t, data=c, sequence=i)
            w.add_message(rc, log_time=t, publish_time=t, data=d, sequence=i)
            t += 20_000_000
        w.finish()
    return risk


def test_bad_clients_and_bad_samples_do_not_stop_the_node(tmp_path: Path):
    started = time.monotonic()
    # Its log to a file, as the launchers keep it (the SDK logs a client's invalid frame
    # whole: a pipe nobody reads would block the server's writer thread).
    log = tmp_path / 'live_view.log'
    node = subprocess.Popen(
        [str(BIN_DIR / 'live_view'), '--ros-args', '--params-file',
         str(REPO / 'config' / 'live_view.param.yaml'), '-p', 'port:=0',
         '-p', 'discovery_period_s:=0.1'],
        env=env(), stdout=subprocess.PIPE, stderr=log.open('w'), text=True,
        start_new_session=True)
    player = None
    try:
        url = read_line(node, 'live: ', 20)
        port = int(url.rsplit(':', 1)[1])

        async def misbehave() -> None:
            # No subprotocol, or only the protocol's old name: refused (HTTP 400), the
            # server stays up.
            for offered in [None, [OLD_SUBPROTOCOL]]:
                with pytest.raises(websockets.InvalidStatus) as refused:
                    async with websockets.connect(url, subprotocols=offered) as ws:
                        await asyncio.wait_for(ws.recv(), timeout=2)
                assert refused.value.response.status_code == 400
            async with websockets.connect(url, subprotocols=[SUBPROTOCOL]) as ws:
                info = json.loads(await ws.recv())
                assert info['op'] == 'serverInfo', info
                for bad in ['not json', '{"op": "nope"}', '[1, 2, 3]', '{"op": "subscribe"}',
                            '{"op": "subscribe", "subscriptions": [{"id": 1, "channelId": 999}]}',
                            '{"op": "unsubscribe", "subscriptionIds": [77]}',
                            '{"op": "subscribe", "subscriptions": [{"id": -1, "channelId": "x"}]}',
                            '"' + 'x' * 100_000 + '"']:
                    await ws.send(bad)
                for frame in [b'', b'\xff', b'\x01\x00', b'\x02' + b'\x00' * 64]:
                    await ws.send(frame)
                # The server may close this connection; anything else it sends is JSON
                # status or binary.
                try:
                    while True:
                        await asyncio.wait_for(ws.recv(), timeout=0.5)
                except (asyncio.TimeoutError, websockets.ConnectionClosed):
                    pass

        asyncio.run(misbehave())
        # A connection dropped in the middle of its handshake.
        with socket.create_connection(('127.0.0.1', port), timeout=5) as s:
            s.sendall(b'GET / HTTP/1.1\r\nHost: x\r\nUpgrade: websocket\r\n')
        assert node.poll() is None, log.read_text()[-3000:]

        # A well-behaved client still gets everything, the malformed samples unchanged.
        bag = tmp_path / 'crafted.mcap'
        sent = crafted_bag(bag)

        async def watch() -> Client:
            nonlocal player
            async with websockets.connect(url, subprotocols=[SUBPROTOCOL]) as ws:
                c = Client(ws)
                player = subprocess.Popen(
                    [str(BIN_DIR / 'riskmerge'), 'bag', 'play', str(bag),
                     '--wait-subscribers', '1', '--wait-timeout', '15', '--delay', '1',
                     '--rate', '5'],
                    env=env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
                deadline = time.monotonic() + 20
                while len(c.messages.get('/risk/merge', [])) < len(sent):
                    left = deadline - time.monotonic()
                    assert left > 0, (len(c.messages.get('/risk/merge', [])), len(sent))
                    try:
                        frame = await asyncio.wait_for(ws.recv(), timeout=left)
                    except asyncio.TimeoutError:
                        continue
                    await c.handle(frame)
                    await c.subscribe({'/risk/merge'})
                return c

        c = asyncio.run(watch())
        assert [d for _, d in c.messages['/risk/merge']] == sent
        ch = channel_of(c, '/risk/merge')
        assert ch['schemaName'] == MERGE_RISK and ch['encoding'] == 'cdr'
        assert player.wait(timeout=30) == 0, player.communicate()
        assert node.poll() is None

        node.send_signal(signal.SIGINT)
        out, _ = node.communicate(timeout=20)
        err = log.read_text()
    finally:
        for p in (node, player):
            if p is not None and p.poll() is None:
                p.kill()
                p.communicate(timeout=10)
    assert node.returncode == 0, (node.returncode, err[-3000:])
    assert '/clock: undecodable sample' in err, err[-3000:]
    assert 'panicked' not in err, err[-3000:]
    final = json.loads(out.strip().splitlines()[-1])
    assert final['received']['/risk/merge'] == len(sent), final
    assert final['dropped'] == 0, final
    print(f'hostile clients and samples: {time.monotonic() - started:.1f} s')
