"""The launch script as a process supervisor (issue 17, item 7):

- a `kill -9` of the launcher leaves no node behind: every node runs with
  PR_SET_PDEATHSIG (setpriv), so the kernel ends them with the launcher and none is left
  orphaned to answer the next lockstep run on the same domain;
- a bag name is passed to the recorder as one argument, never evaluated by the shell, also
  when the recorder is respawned (`--respawn`): a name with `$(...)` and spaces runs nothing;
- `--respawn` backs off and stops at `--respawn-limit`.

Needs `cargo build -p riskmerge --bins` (RISKMERGE_BIN_DIR).
"""

from __future__ import annotations

import os
import signal
import subprocess
import time
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
LAUNCH = REPO / 'launch-scripts' / 'merge.sh'


def env_for(tmp_path: Path) -> dict[str, str]:
    env = dict(os.environ)
    env['ROS_DOMAIN_ID'] = str(150 + os.getpid() % 60)
    bin_dir = os.environ.get('RISKMERGE_BIN_DIR') or str(REPO / 'target' / 'debug')
    env['RISKMERGE_BIN_DIR'] = bin_dir
    for n in ('sim_bridge', 'recorder', 'planner'):
        if not (Path(bin_dir) / n).is_file():
            pytest.fail(f'{bin_dir}/{n} missing: cargo build --workspace --bins')
    return env


def alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    # A zombie is dead for our purpose.
    try:
        return Path(f'/proc/{pid}/stat').read_text().split(') ')[1][0] != 'Z'
    except (FileNotFoundError, IndexError):
        return False


def node_pids(log_dir: Path) -> dict[int, str]:
    f = log_dir / 'pids'
    if not f.exists():
        return {}
    out = {}
    for line in f.read_text().splitlines():
        pid, name = line.split(maxsplit=1)
        out[int(pid)] = name
    return out


def test_kill_9_of_the_launcher_leaves_no_node(tmp_path: Path) -> None:
    log_dir = tmp_path / 'logs'
    marker = tmp_path / 'pwned'
    # A bag name that would run a command if the shell evaluated it (relative to the
    # launcher's working directory: a bag name holds no '/', the recorder refuses one).
    name = 'a b$(touch pwned)'
    launcher = subprocess.Popen(
        [LAUNCH, '--no-build', '--log-dir', log_dir, '--bag-dir', tmp_path, '--bag-name', name,
         '--clock', 'realtime', '--timeout', '300', '--duration', '120'],
        cwd=tmp_path, env=env_for(tmp_path), stdout=subprocess.DEVNULL,
        stderr=(tmp_path / 'launcher.log').open('w'), start_new_session=True)
    pids: dict[int, str] = {}
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            pids = node_pids(log_dir)
            if len(pids) >= 5 and 'sim_bridge' in pids.values():
                break
            time.sleep(0.2)
        assert 'sim_bridge' in pids.values(), ((tmp_path / 'launcher.log').read_text(), pids)
        time.sleep(3.0)  # running: discovery done, steps going
        assert all(alive(p) for p in pids), {p: n for p, n in pids.items() if not alive(p)}
        launcher.send_signal(signal.SIGKILL)
        launcher.wait(timeout=10)
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline and any(alive(p) for p in pids):
            time.sleep(0.1)
        left = {p: n for p, n in pids.items() if alive(p)}
        assert not left, f'nodes outlived the launcher: {left}'
    finally:
        for p in pids:
            if alive(p):
                os.kill(p, signal.SIGKILL)
        if launcher.poll() is None:
            launcher.kill()
    assert not marker.exists(), 'the bag name was evaluated by the shell'
    # The bag got the name verbatim (the recorder had TERM and finished it).
    assert (tmp_path / name).is_dir(), sorted(p.name for p in tmp_path.iterdir())


def test_respawn_backs_off_and_stops_at_its_limit(tmp_path: Path) -> None:
    # A planner that cannot start (its parameter file does not exist) exits at once each
    # time: respawned twice, after 0.5 s then 1 s, then the run ends with status 1. The
    # file name holds `$(...)`: respawning never lets the shell evaluate it.
    log_dir = tmp_path / 'logs'
    marker = tmp_path / 'pwned'
    start = time.monotonic()
    r = subprocess.run(
        [LAUNCH, '--no-build', '--no-record', '--log-dir', log_dir,
         # One word (no blank: --node-args splits on blanks) the shell would evaluate.
         '--node-args', 'planner', f'--params-file /nonexistent/$(touch${{IFS}}{marker}).yaml',
         '--respawn', '--respawn-delay', '0.5', '--respawn-limit', '2', '--timeout', '300'],
        env=env_for(tmp_path), capture_output=True, text=True, timeout=360)
    took = time.monotonic() - start
    assert 'respawning planner (1) in 0.5 s' in r.stderr, r.stderr
    assert 'respawning planner (2) in 1 s' in r.stderr, r.stderr
    assert 'respawning planner (3)' not in r.stderr, r.stderr
    assert 'not respawning planner: restarted 2 time(s) already' in r.stderr, r.stderr
    assert 'planner is down for good' in r.stderr, r.stderr
    assert r.returncode == 1, (r.returncode, r.stderr[-3000:])
    assert took >= 1.5
    assert not marker.exists(), 'an argument was evaluated by the shell'
    # The planner's log names the file verbatim.
    assert f'$(touch${{IFS}}{marker}).yaml' in (log_dir / 'planner.log').read_text()


def test_lockstep_refuses_to_start_beside_foreign_writers(tmp_path: Path) -> None:
    # A foreign participant (an orphaned controller of an earlier run, say) already writes
    # /control/command on the domain: the lockstep run must not start, and says why.
    import test_dds_interop as dds
    from cyclonedds.domain import DomainParticipant
    from cyclonedds.pub import DataWriter
    from cyclonedds.topic import Topic

    env = env_for(tmp_path)
    dp = DomainParticipant(int(env['ROS_DOMAIN_ID']))
    ack = dds.TYPES['ackermann_msgs/AckermannDriveStamped']
    writer = DataWriter(dp, Topic(dp, 'rt/control/command', ack), qos=dds.RELIABLE)
    try:
        r = subprocess.run(
            [LAUNCH, '--no-build', '--no-record', '--log-dir', tmp_path / 'logs',
             '--clock', 'lockstep', '--timeout', '120'],
            env=env, capture_output=True, text=True, timeout=180)
    finally:
        del writer, dp
    assert r.returncode != 0, r.stdout[-2000:]
    log = (tmp_path / 'logs' / 'sim_bridge.log').read_text()
    assert 'foreign writers on this domain: /control/command (2 writer(s), expected 1)' in log, \
        log[-2000:]
    assert 'summary:' not in r.stdout or '"steps":0' in r.stdout, r.stdout[-2000:]
