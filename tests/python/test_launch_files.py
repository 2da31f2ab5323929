"""The launch files under ROS 2's own launch library (issue 16, item 1).

`launch-scripts/merge.launch.xml` and `lane_change.launch.xml` run with `ros2-launch humble`
and `ros2-launch jazzy` (../shared/tools/ros2_launch: the `launch` and `launch_xml` packages
of those distros, the code behind `ros2 launch`), in lockstep, and must:

- start the very nodes merge.sh / lane_change.sh start, each with the same argv (perception
  and the recorder included);
- print the same summary as the shell launcher for the same seed (lockstep is
  deterministic: every field but the wall-clock ones is equal);
- end by themselves when sim_bridge ends (exit status 0, every other node stopped by the
  launch), leaving no node process behind;
- record a bag;
- exit non-zero when a node is down for good, never letting a shell evaluate an argument,
  and leave nothing behind after Ctrl-C.

The first call of ros2-launch per distro builds its venv under ~/.cache/ros2_launch
($ROS2_LAUNCH_CACHE), installing lark and PyYAML from PyPI: the `ros2_launch` fixture does
that first, with its own time limit. ROS2_LAUNCH names the tool if it is not at
../shared/tools/ros2_launch/ros2-launch beside the repository.

Needs `cargo build --workspace --bins` (RISKMERGE_BIN_DIR).
"""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import time
from pathlib import Path
from typing import Any

import pytest
from mcap.reader import make_reader

REPO = Path(__file__).resolve().parents[2]
SCRIPTS = REPO / 'launch-scripts'
BIN_DIR = Path(os.environ.get('RISKMERGE_BIN_DIR') or REPO / 'target' / 'debug')
TOOL = Path(os.environ.get('ROS2_LAUNCH')
            or REPO.parent / 'shared' / 'tools' / 'ros2_launch' / 'ros2-launch')
# Its own range of domains (the other DDS tests use 100..230).
DOMAIN_ID = 60 + os.getpid() % 40
DISTROS = ['humble', 'jazzy']
# Wall-clock fields of the summary: the only ones two lockstep runs may differ in.
WALL_CLOCK = {'wall_s', 'real_time_factor'}
# A short lockstep run of each scenario (a few seconds of wall time).
MERGE = {'seed': '3', 'warm_up': '20', 'duration': '40', 'perception': 'sensors'}
LANE_CHANGE = {'seed': '1', 'warm_up': '20', 'duration': '30'}
SHELL_OPTION = {'seed': '--seed', 'warm_up': '--warm-up', 'duration': '--duration',
                'perception': '--perception', 'namespace': '--namespace',
                'live_port': '--live-port'}
# The merge with the whole suite in a namespace (launch argument namespace:=/av1).
NAMESPACED = {**MERGE, 'perception': 'ground-truth', 'namespace': '/av1'}
# The merge with the live view (launch arguments live:=true live_port:=0, merge.sh --live
# --live-port 0: any free port).
LIVE = {**MERGE, 'live': 'true', 'live_port': '0'}


def env(tmp_path: Path) -> dict[str, str]:
    e = dict(os.environ)
    e['ROS_DOMAIN_ID'] = str(DOMAIN_ID)
    e['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    e['RISKMERGE_BIN_DIR'] = str(BIN_DIR)
    e['ROS_LOG_DIR'] = str(tmp_path / 'ros_log')  # launch's own log, not ~/.ros/log
    e.pop('ROS_LOCALHOST_ONLY', None)
    e.pop('ROS_STATIC_PEERS', None)
    return e


def alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    try:  # a zombie is dead for our purpose
        return Path(f'/proc/{pid}/stat').read_text().split(') ')[1][0] != 'Z'
    except (FileNotFoundError, IndexError):
        return False


def summary_of(stdout: str) -> dict[str, Any]:
    lines = [ln for ln in stdout.splitlines() if ln.startswith('summary: ')]
    assert len(lines) == 1, stdout[-3000:]
    return json.loads(lines[0][len('summary: '):])


def line_of(stdout: str, prefix: str) -> str:
    lines = [ln[len(prefix):] for ln in stdout.splitlines() if ln.startswith(prefix)]
    assert len(lines) == 1, (prefix, stdout[-3000:])
    return lines[0]


def pids_of(log_dir: Path) -> list[tuple[int, str]]:
    return [(int(p), n) for p, n in
            (ln.split(maxsplit=1) for ln in (log_dir / 'pids').read_text().splitlines())]


def argv_of(log_dir: Path, node: str) -> list[str]:
    return (log_dir / f'{node}.args').read_bytes().decode().split('\0')[:-1]


def bag_counts(bag: Path) -> dict[str, int]:
    """Messages per topic of a recorded bag (directory form: NAME/NAME_0.mcap)."""
    assert (bag / 'metadata.yaml').is_file(), sorted(bag.iterdir())
    files = sorted(bag.glob('*.mcap'))
    assert len(files) == 1, files
    with files[0].open('rb') as f:
        summary = make_reader(f).get_summary()
    assert summary is not None and summary.statistics is not None
    counts = summary.statistics.channel_message_counts
    return {ch.topic: counts.get(cid, 0) for cid, ch in summary.channels.items()}


@pytest.fixture(scope='module', autouse=True)
def binaries():
    missing = [n for n in ('sim_bridge', 'perception', 'risk_assessment', 'planner',
                           'controller', 'recorder') if not (BIN_DIR / n).is_file()]
    if missing:
        pytest.fail(f'missing {missing} in {BIN_DIR}: cargo build --workspace --bins')


@pytest.fixture(scope='module')
def ros2_launch(tmp_path_factory) -> dict[str, float]:
    """Makes sure both distros' venvs exist (the first call builds them); their build times."""
    if not os.access(TOOL, os.X_OK):
        pytest.fail(f'{TOOL} not found: ROS 2\'s launch library runner '
                    '(../shared/tools/ros2_launch; or set ROS2_LAUNCH)')
    tmp = tmp_path_factory.mktemp('ros2_launch')
    empty = tmp / 'empty.launch.xml'
    empty.write_text('<launch/>\n')
    took = {}
    for distro in DISTROS:
        start = time.monotonic()
        r = subprocess.run([str(TOOL), distro, str(empty)], env=env(tmp), capture_output=True,
                           text=True, timeout=900)
        assert r.returncode == 0, (distro, r.stdout[-2000:], r.stderr[-3000:])
        took[distro] = time.monotonic() - start
    return took


def run_shell(script: str, opts: dict[str, str], tmp_path: Path) -> dict[str, Any]:
    """The shell launcher's run: its summary, log dir and bag."""
    log_dir = tmp_path / 'logs'
    args = [str(SCRIPTS / script), '--no-build', '--clock', 'lockstep', '--timeout', '300',
            '--log-dir', str(log_dir), '--bag-dir', str(tmp_path / 'bags'),
            '--bag-name', 'shell']
    for k, v in opts.items():
        if k == 'live':
            args += ['--live'] if v == 'true' else []
        else:
            args += [SHELL_OPTION[k], v]
    p = subprocess.run(args, env=env(tmp_path), capture_output=True, text=True, timeout=360,
                       start_new_session=True)
    assert p.returncode == 0, p.stdout[-2000:] + p.stderr[-3000:]
    return {'summary': summary_of(p.stdout), 'log_dir': log_dir,
            'bag': Path(line_of(p.stdout, 'bag: '))}


def run_launch(distro: str, launch_file: str, opts: dict[str, str], tmp_path: Path,
               timeout: float = 300) -> tuple[subprocess.CompletedProcess, float]:
    args = [str(TOOL), distro, str(SCRIPTS / launch_file), 'clock_mode:=lockstep']
    args += [f'{k}:={v}' for k, v in opts.items()]
    start = time.monotonic()
    p = subprocess.run(args, env=env(tmp_path), capture_output=True, text=True,
                       timeout=timeout, start_new_session=True)
    return p, time.monotonic() - start


@pytest.fixture(scope='module')
def merge_sh(tmp_path_factory) -> dict[str, Any]:
    return run_shell('merge.sh', MERGE, tmp_path_factory.mktemp('merge_sh'))


@pytest.fixture(scope='module')
def namespaced_sh(tmp_path_factory) -> dict[str, Any]:
    return run_shell('merge.sh', NAMESPACED, tmp_path_factory.mktemp('namespaced_sh'))


@pytest.fixture(scope='module')
def live_sh(tmp_path_factory) -> dict[str, Any]:
    return run_shell('merge.sh', LIVE, tmp_path_factory.mktemp('live_sh'))


@pytest.fixture(scope='module')
def lane_change_sh(tmp_path_factory) -> dict[str, Any]:
    return run_shell('lane_change.sh', LANE_CHANGE, tmp_path_factory.mktemp('lane_change_sh'))


def check_like_shell(distro: str, launch_file: str, opts: dict[str, str], shell: dict[str, Any],
                     tmp_path: Path) -> None:
    log_dir = tmp_path / 'logs'
    p, took = run_launch(distro, launch_file, {
        **opts, 'log_dir': str(log_dir), 'bag_dir': str(tmp_path / 'bags'),
        'bag_name': 'launch', 'output': 'own_log'}, tmp_path)
    out = p.stdout + p.stderr
    # Ended by itself, status 0 (nothing here signals it): sim_bridge ended the launch.
    assert p.returncode == 0, (p.returncode, out[-4000:])
    print(f'{distro} {launch_file}: {took:.1f} s')

    # The same summary as the shell launcher's for the same seed.
    got, want = summary_of(p.stdout), shell['summary']
    assert got['clock_mode'] == 'lockstep' and got['completed_run'] is True, got
    assert got['steps'] > 100 and got['events'] >= 1, got
    assert set(got) == set(want), set(got) ^ set(want)
    diff = {k: (got[k], want[k]) for k in set(got) - WALL_CLOCK if got[k] != want[k]}
    assert not diff, diff

    # The same nodes, each with the same argv (the recorder's bag dir and name aside).
    pids = pids_of(log_dir)
    names = sorted(n for _, n in pids)
    assert names == sorted(n for _, n in pids_of(shell['log_dir'])), names
    assert 'sim_bridge' in names and 'recorder' in names
    if opts.get('perception') == 'sensors':
        assert 'perception' in names
    assert ('live_view' in names) == (opts.get('live') == 'true'), names
    if opts.get('live') == 'true':
        # The bound address, printed by the launch as by merge.sh (any free port here).
        url = line_of(p.stdout, 'live: ')
        assert re.fullmatch(r'ws://127\.0\.0\.1:[1-9][0-9]*', url), url
        assert (log_dir / 'live_view.out').read_text().startswith(f'live: {url}\n')
    for n in names:
        mine, theirs = argv_of(log_dir, n), argv_of(shell['log_dir'], n)
        if n == 'recorder':
            mine = [a.replace(str(tmp_path), 'T').replace('bag_name:=launch', 'bag_name:=N')
                    for a in mine]
            theirs = [a.replace(str(shell['log_dir'].parent), 'T')
                      .replace('bag_name:=shell', 'bag_name:=N') for a in theirs]
        assert mine == theirs, (n, mine, theirs)
    # sim_bridge ended first; launch then stopped (SIGINT) every other node, none is left.
    for n in names:
        if n != 'sim_bridge':
            assert f"sending signal 'SIGINT' to process[{n}-" in out, (n, out[-3000:])
            log = (log_dir / f'{n}.log').read_text()
            assert 'stopping' in log or 'finished' in log, (n, log[-2000:])
    assert not [(pid, n) for pid, n in pids if alive(pid)]

    # A bag was recorded: the topics of the shell launcher's bag, and as many messages on
    # each topic the lockstep steps publish (/diagnostics and /rosout go by wall time).
    bag = Path(line_of(p.stdout, 'bag: '))
    assert bag == tmp_path / 'bags' / 'launch', bag
    counts, theirs = bag_counts(bag), bag_counts(shell['bag'])
    assert set(counts) == set(theirs), set(counts) ^ set(theirs)
    stepped = set(counts) - {'/diagnostics', '/rosout'}
    assert {t: counts[t] for t in stepped} == {t: theirs[t] for t in stepped}, (counts, theirs)
    ns = opts.get('namespace', '')
    assert counts[f'{ns}/clock'] >= got['steps'] and counts[f'{ns}/risk/merge'] > 0, counts
    assert all(t.startswith(f'{ns}/') for t in counts), sorted(counts)
    assert line_of(p.stdout, 'logs: ') == str(log_dir)


@pytest.mark.parametrize('distro', DISTROS)
def test_merge_launch_equals_merge_sh(distro: str, ros2_launch, merge_sh, tmp_path: Path):
    check_like_shell(distro, 'merge.launch.xml', MERGE, merge_sh, tmp_path)


@pytest.mark.parametrize('distro', DISTROS)
def test_namespaced_merge_launch_equals_merge_sh(distro: str, ros2_launch, namespaced_sh,
                                                 tmp_path: Path):
    """namespace:=/av1 moves the whole suite as merge.sh --namespace /av1 does: the same
    argv for every node (-r __ns:=/av1, /clock remapped), the same summary, a bag of /av1's
    topics only."""
    check_like_shell(distro, 'merge.launch.xml', NAMESPACED, namespaced_sh, tmp_path)
    assert '-r' in argv_of(namespaced_sh['log_dir'], 'planner')
    assert '__ns:=/av1' in argv_of(namespaced_sh['log_dir'], 'planner')


def test_live_merge_launch_equals_merge_sh(ros2_launch, live_sh, tmp_path: Path):
    """live:=true starts the live view as merge.sh --live does: the same argv for it and for
    sim_bridge (-p live:=true), the same summary and bag (the live view changes no step), and
    the `live: ws://...` line. One distro: the live view adds nothing distro-specific."""
    check_like_shell('jazzy', 'merge.launch.xml', LIVE, live_sh, tmp_path)
    sim = argv_of(live_sh['log_dir'], 'sim_bridge')
    assert 'live:=true' in sim, sim
    assert 'port:=0' in argv_of(live_sh['log_dir'], 'live_view')


@pytest.mark.parametrize('distro', DISTROS)
def test_lane_change_launch_equals_lane_change_sh(distro: str, ros2_launch, lane_change_sh,
                                                  tmp_path: Path):
    check_like_shell(distro, 'lane_change.launch.xml', LANE_CHANGE, lane_change_sh, tmp_path)


@pytest.mark.parametrize('distro', DISTROS)
def test_node_down_for_good_fails_the_launch(distro: str, ros2_launch, tmp_path: Path):
    # A planner that cannot start (its parameter file does not exist) exits at once each
    # time: respawned twice, after 0.5 s then 1 s, then the launch ends with status 1. The
    # file name holds `$(...)` (one word: planner_args is split on blanks): it reaches the
    # planner verbatim and runs nothing.
    log_dir = tmp_path / 'logs'
    marker = tmp_path / 'pwned'
    bad = f'/nonexistent/$(touch${{IFS}}{marker}).yaml'
    p, took = run_launch(distro, 'merge.launch.xml', {
        'record': 'false', 'log_dir': str(log_dir), 'output': 'own_log',
        'planner_args': f'--params-file {bad}', 'respawn': 'true', 'respawn_delay': '0.5',
        'respawn_limit': '2'}, tmp_path, timeout=120)
    err = p.stderr
    assert 'respawning planner (1) in 0.5 s' in err, err[-3000:]
    assert 'respawning planner (2) in 1 s' in err, err[-3000:]
    assert 'respawning planner (3)' not in err, err[-3000:]
    assert 'not respawning planner: restarted 2 time(s) already' in err, err[-3000:]
    assert 'planner is down for good' in err, err[-3000:]
    assert p.returncode == 1, (p.returncode, p.stdout[-3000:], err[-3000:])
    assert 'summary: ' not in p.stdout
    assert took >= 1.5
    assert not marker.exists(), 'an argument was evaluated by a shell'
    assert bad in (log_dir / 'planner.log').read_text()
    pids = pids_of(log_dir)
    assert [n for _, n in pids].count('planner') == 3, pids
    assert not [(pid, n) for pid, n in pids if alive(pid)]


def test_ctrl_c_ends_the_launch_and_every_node(ros2_launch, tmp_path: Path):
    # Ctrl-C in a terminal signals the whole process group: launch and nodes.
    log_dir = tmp_path / 'logs'
    p = subprocess.Popen(
        [str(TOOL), 'humble', str(SCRIPTS / 'lane_change.launch.xml'), 'clock_mode:=realtime',
         'warm_up:=20', 'seed:=3', f'log_dir:={log_dir}', f'bag_dir:={tmp_path / "bags"}',
         'output:=own_log'],
        env=env(tmp_path), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        start_new_session=True)
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and p.poll() is None:
            log = log_dir / 'sim_bridge.log'
            if log.exists() and 'waiting for the other nodes' in log.read_text():
                break
            time.sleep(0.1)
        time.sleep(1.0)
        assert p.poll() is None, p.communicate()
        os.killpg(p.pid, signal.SIGINT)
        out, err = p.communicate(timeout=60)
    finally:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGKILL)
            p.communicate(timeout=10)
    assert p.returncode == 1, (p.returncode, out[-3000:], err[-3000:])
    assert 'interrupted before sim_bridge ended' in out + err
    assert 'summary: ' not in out
    pids = pids_of(log_dir)
    # The default perception: from the simulated sensors, the perception node in the loop.
    assert sorted(n for _, n in pids) == ['controller', 'perception', 'planner', 'recorder',
                                          'risk_assessment', 'sim_bridge']
    assert not [(pid, n) for pid, n in pids if alive(pid)]
    # The recorder was stopped, not killed: its bag is finished.
    assert (tmp_path / 'bags').is_dir() and list((tmp_path / 'bags').glob('*/metadata.yaml'))
