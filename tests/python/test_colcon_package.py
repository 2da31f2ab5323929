"""The ROS 2 package riskmerge, built by colcon (issue 16, item 2).

The root package of the Cargo workspace is the ROS 2 package `riskmerge` (package.xml, build
type ament_cargo): colcon with colcon-ros-cargo runs cargo-ament-build, which builds it and
installs every binary of the package into lib/riskmerge/, package.xml, config/ and launch/
into share/riskmerge/, and the ament index entries. This test runs `colcon build` for it
here (no ROS 2 needed: colcon and the plugins come from .venv, tests/python/requirements.txt;
in a pseudo terminal, see run_in_terminal) and checks what it installed against the ROS 2
conventions, with ROS 2's own code where this machine has it:

- the ament index: the marker share/ament_index/resource_index/packages/riskmerge, read by
  ament_index_python (../shared/tools/ros2_launch/src, what `ros2 run`, `ros2 launch` and
  `$(find-pkg-share)` use) through the AMENT_PREFIX_PATH that install/setup.sh sets;
- `ros2 run riskmerge EXE`: the executables of lib/riskmerge/ as ros2pkg lists them (every
  executable file below it), exactly the suite's node binaries and the riskmerge CLI, each
  answering --help (a node: `NAME: ...`), each the very file cargo built in the debug target
  dir (the colcon build reuses the test run's build instead of building anew: its
  build base is a link to that target dir, and its cargo arguments are those of tests/run.sh,
  so cargo finds everything fresh);
- share/riskmerge/: package.xml, every file of config/ unchanged, the launch files, each
  found once by name as `ros2 launch riskmerge FILE` looks it up;
- colcon finds one package in the repository (every other workspace member has a
  COLCON_IGNORE), with no error from its Cargo workspace plugin.

The launch_ros form (launch/*.launch.xml, `<node pkg="riskmerge" exec=...>`) cannot run here
(launch_ros needs rclpy). ROS 2's launch library reads it through launch_ros_capture.launch.py
(that file says what of launch_ros it stands in for): every node's `exec` must be an
executable of the installed package, every `<param from>` of `$(find-pkg-share riskmerge)` a
file of the installed share dir, and for each set of launch arguments the nodes, their
names, parameter files and values (in order) and remaps must equal the argv the
`<executable>` form (launch-scripts/*.launch.xml, run here with stand-in executables that
only exit) gives the nodes for the same arguments. end_with_sim_bridge.launch.py, which ends
that form's launch with sim_bridge, runs here on both distros.

Needs `cargo build --workspace --bins --examples` in the target dir of RISKMERGE_BIN_DIR
(tests/run.sh) and ../shared/tools/ros2_launch (or ROS2_LAUNCH).
"""

from __future__ import annotations

import filecmp
import json
import os
import select
import shutil
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
BIN_DIR = Path(os.environ.get('RISKMERGE_BIN_DIR') or REPO / 'target' / 'debug')
TOOL = Path(os.environ.get('ROS2_LAUNCH')
            or REPO.parent / 'shared' / 'tools' / 'ros2_launch' / 'ros2-launch')
AMENT_INDEX_PYTHON = TOOL.parent / 'src' / 'ament_index_python'
VENV_BIN = Path(sys.executable).parent
CAPTURE = Path(__file__).resolve().parent / 'launch_ros_capture.launch.py'
PKG = 'riskmerge'
# The node executables (test_node_help.py's list) and the CLI that gap50 / gap85 need.
NODES = ['sim_bridge', 'perception', 'risk_assessment', 'planner', 'controller', 'recorder',
         'fault_injector', 'autoware_adapter', 'live_view']
EXECUTABLES = sorted(NODES + ['riskmerge'])
# What tests/run.sh builds: the same cargo arguments find every artifact fresh.
CARGO_ARGS = ['--workspace', '--bins', '--examples']
LAUNCH_FILES = ['merge.launch.xml', 'lane_change.launch.xml']
DISTROS = ['humble', 'jazzy']


def colcon_env(tmp: Path) -> dict[str, str]:
    e = dict(os.environ)
    # cargo-ament-build (a dependency of colcon-ros-cargo) is installed into .venv/bin.
    e['PATH'] = f'{VENV_BIN}{os.pathsep}{e.get("PATH", "")}'
    e.pop('AMENT_PREFIX_PATH', None)
    e.pop('COLCON_PREFIX_PATH', None)
    e['COLCON_HOME'] = str(tmp / 'colcon_home')  # no user defaults
    return e


def run(cmd: list[str], *, env: dict[str, str], cwd: Path, timeout: float
        ) -> subprocess.CompletedProcess:
    return subprocess.run(cmd, env=env, cwd=cwd, capture_output=True, text=True,
                          timeout=timeout)


def run_in_terminal(cmd: list[str], *, env: dict[str, str], cwd: Path, timeout: float
                    ) -> tuple[int, str]:
    """CMD with a pseudo terminal as its stdout and stderr: its exit status and output.

    colcon build must run in a terminal here. Outside one, colcon-core (0.21.3) reads each
    line a command prints through asyncio's stream reader, whose line limit is 64 KiB, and
    colcon-cargo's `cargo metadata --no-deps` of this workspace is one line of about 76 KB:
    the line is dropped and the build fails with a JSONDecodeError. In a terminal colcon
    reads the command's own pseudo terminal without that limit (README.md says so too).
    """
    master, slave = os.openpty()
    try:
        proc = subprocess.Popen(cmd, env=env, cwd=cwd, stdin=subprocess.DEVNULL,
                                stdout=slave, stderr=slave)
    finally:
        os.close(slave)
    chunks = []
    deadline = time.monotonic() + timeout
    try:
        while True:
            if time.monotonic() > deadline:
                proc.kill()
                raise AssertionError(f'{cmd} did not end within {timeout} s: '
                                     + b''.join(chunks).decode(errors='replace')[-3000:])
            ready, _, _ = select.select([master], [], [], 1.0)
            if ready:
                try:
                    data = os.read(master, 65536)
                except OSError:  # EIO: every writer closed the terminal
                    break
                if not data:
                    break
                chunks.append(data)
    finally:
        os.close(master)
    return proc.wait(timeout=60), b''.join(chunks).decode(errors='replace')


@pytest.fixture(scope='module')
def colcon() -> Path:
    exe = VENV_BIN / 'colcon'
    if not exe.is_file():
        pytest.fail(f'{exe} missing: tests/python/setup-venv.sh installs colcon '
                    '(tests/python/requirements.txt)')
    return exe


@pytest.fixture(scope='module')
def installed(colcon: Path, tmp_path_factory) -> dict:
    """`colcon build` of the package riskmerge into a fresh install base."""
    if BIN_DIR.name != 'debug' or not all((BIN_DIR / n).is_file() for n in EXECUTABLES):
        pytest.fail(f'{BIN_DIR}: expected the debug binaries {EXECUTABLES} '
                    '(cargo build --workspace --bins --examples)')
    target = BIN_DIR.parent
    ws = tmp_path_factory.mktemp('colcon_ws')
    build_base, install_base = ws / 'build', ws / 'install'
    build_base.mkdir()
    # colcon builds a package in BUILD_BASE/<package>, cargo-ament-build passes that to cargo
    # as --target-dir and installs the binaries from it: a link to the existing target dir.
    (build_base / PKG).symlink_to(target, target_is_directory=True)
    # colcon writes its command environment and result into the build base (the target dir
    # here): removed again, unless they were there before.
    written = [target / f for f in ('colcon_command_prefix_build.sh',
                                    'colcon_command_prefix_build.sh.env', 'colcon_build.rc')]
    existed = [f.exists() for f in written]
    cmd = [str(colcon), '--log-base', str(ws / 'log'), 'build', '--base-paths', str(REPO),
           '--packages-select', PKG, '--build-base', str(build_base),
           '--install-base', str(install_base),
           # not every command's output on the console (`cargo metadata` is 76 KB)
           '--event-handlers', 'console_direct-',
           # colcon's --cargo-args takes arguments that look like options with a blank first
           '--cargo-args', *[' ' + a for a in CARGO_ARGS]]
    start, started = time.monotonic(), time.time()
    try:
        rc, out = run_in_terminal(cmd, env=colcon_env(ws), cwd=ws, timeout=1800)
    finally:
        for f, was in zip(written, existed):
            if not was:
                f.unlink(missing_ok=True)
    took = time.monotonic() - start
    print(f'colcon build {PKG}: {took:.1f} s')
    assert rc == 0, (out[-3000:], _tail(ws / 'log' / 'latest_build' / PKG / 'stdout_stderr.log'))
    assert f'Finished <<< {PKG}' in out, out[-3000:]
    assert 'ERROR' not in out, out[-3000:]
    # When each binary in the target dir was linked (cargo hard-links it from deps/).
    linked = {n: (target / 'debug' / n).stat().st_mtime for n in EXECUTABLES}
    return {'ws': ws, 'install': install_base, 'prefix': install_base / PKG, 'took': took,
            'target': target, 'started': started, 'linked': linked}


def _tail(path: Path, n: int = 40) -> str:
    try:
        return '\n'.join(path.read_text(errors='replace').splitlines()[-n:])
    except OSError:
        return ''


@pytest.fixture(scope='module')
def ament_index(installed: dict):
    """ament_index_python, with AMENT_PREFIX_PATH as `. install/setup.sh` sets it."""
    p = subprocess.run(['sh', '-c', '. ./setup.sh && printf %s "$AMENT_PREFIX_PATH"'],
                       cwd=installed['install'], capture_output=True, text=True, timeout=60,
                       env={k: v for k, v in colcon_env(installed['ws']).items()
                            if k != 'AMENT_PREFIX_PATH'})
    assert p.returncode == 0, p.stderr
    prefix_path = p.stdout
    assert str(installed['prefix']) in prefix_path.split(os.pathsep), prefix_path
    if not (AMENT_INDEX_PYTHON / 'ament_index_python').is_dir():
        pytest.fail(f'{AMENT_INDEX_PYTHON} missing (ROS 2\'s ament_index_python, beside '
                    'ros2-launch: ../shared/tools/ros2_launch; or set ROS2_LAUNCH)')
    sys.path.insert(0, str(AMENT_INDEX_PYTHON))
    old = os.environ.get('AMENT_PREFIX_PATH')
    os.environ['AMENT_PREFIX_PATH'] = prefix_path
    try:
        import ament_index_python.packages as packages
        yield packages
    finally:
        sys.path.remove(str(AMENT_INDEX_PYTHON))
        if old is None:
            os.environ.pop('AMENT_PREFIX_PATH', None)
        else:
            os.environ['AMENT_PREFIX_PATH'] = old


def test_colcon_finds_one_package(colcon: Path, tmp_path: Path):
    p = run([str(colcon), '--log-base', str(tmp_path / 'log'), 'list', '--base-paths',
             str(REPO)], env=colcon_env(tmp_path), cwd=tmp_path, timeout=120)
    assert p.returncode == 0, p.stderr
    assert p.stdout.splitlines() == [f'{PKG}\t{REPO}\t(ament_cargo)'], p.stdout
    # colcon-cargo's workspace plugin fails on a member pattern "." (logged, not fatal).
    assert 'ERROR' not in p.stderr and 'Traceback' not in p.stderr, p.stderr


def test_the_ament_index_has_the_package(installed: dict, ament_index):
    prefix = installed['prefix']
    marker = prefix / 'share' / 'ament_index' / 'resource_index' / 'packages' / PKG
    assert marker.is_file()
    assert ament_index.get_package_prefix(PKG) == str(prefix)
    share = Path(ament_index.get_package_share_directory(PKG))
    assert share == prefix / 'share' / PKG
    assert PKG in ament_index.get_packages_with_prefixes()
    # package.xml: the one of the repository, naming the package and its build type.
    assert filecmp.cmp(share / 'package.xml', REPO / 'package.xml', shallow=False)
    manifest = ET.parse(share / 'package.xml').getroot()
    assert manifest.get('format') == '3'
    assert manifest.findtext('name') == PKG
    assert manifest.findtext('export/build_type') == 'ament_cargo'


def executable_paths(prefix: Path) -> list[Path]:
    """ros2pkg's get_executable_paths: every executable file below PREFIX/lib/PKG."""
    found = []
    for dirpath, dirnames, filenames in os.walk(prefix / 'lib' / PKG):
        dirnames[:] = sorted(d for d in dirnames if not d.startswith('.'))
        found += [Path(dirpath) / f for f in sorted(filenames)
                  if os.access(Path(dirpath) / f, os.X_OK)]
    return found


def test_ros2_run_finds_every_node(installed: dict, ament_index):
    prefix = Path(ament_index.get_package_prefix(PKG))
    paths = executable_paths(prefix)
    assert sorted(p.name for p in paths) == EXECUTABLES, paths
    env = dict(os.environ, ROS_DOMAIN_ID='not-a-domain')  # a node that started would exit 2
    for path in paths:
        assert path.parent == prefix / 'lib' / PKG, path
        # The build of the test run itself, not one of its own.
        assert filecmp.cmp(path, installed['target'] / 'debug' / path.name, shallow=False), path
        p = subprocess.run([str(path), '--help'], env=env, capture_output=True, text=True,
                           timeout=30)
        assert p.returncode == 0, (path, p.returncode, p.stderr[-2000:])
        if path.name in NODES:
            assert p.stdout.startswith(f'{path.name}: '), p.stdout[:300]
        else:
            assert 'Usage: riskmerge' in p.stdout, p.stdout[:300]


# The node binaries that must not link the simulator nor the harness (docs/architecture.md);
# sim_bridge does, and shows the check finds them.
NO_SIMULATOR = ['perception', 'risk_assessment', 'planner', 'controller', 'recorder',
                'autoware_adapter', 'live_view']
SIMULATOR_CRATES = [b'riskmerge_sim_bridge', b'riskmerge_run', b'riskmerge_experiment']


def test_no_node_binary_links_the_simulator(installed: dict):
    # Every function of a crate linked in is named after the crate (symbols, debug info).
    lib = installed['prefix'] / 'lib' / PKG
    assert b'riskmerge_sim_bridge' in (lib / 'sim_bridge').read_bytes()
    for name in NO_SIMULATOR:
        data = (lib / name).read_bytes()
        assert [c for c in SIMULATOR_CRATES if c in data] == [], name


def test_share_has_config_and_launch_files(installed: dict, ament_index):
    share = Path(ament_index.get_package_share_directory(PKG))
    shipped = sorted(p.relative_to(REPO) for p in (REPO / 'config').rglob('*') if p.is_file())
    assert shipped
    for rel in shipped:
        assert filecmp.cmp(share / rel, REPO / rel, shallow=False), rel
    for name in LAUNCH_FILES + ['end_with_sim_bridge.launch.py']:
        assert filecmp.cmp(share / 'launch' / name, REPO / 'launch' / name, shallow=False)
    # `ros2 launch riskmerge FILE`: FILE is looked up by name anywhere in the share dir and
    # must be found exactly once.
    for name in LAUNCH_FILES:
        found = [Path(d) / name for d, _, files in os.walk(share) if name in files]
        assert found == [share / 'launch' / name], found


def test_the_colcon_build_reused_the_debug_build(installed: dict):
    # cargo found every binary fresh: none was linked anew during the colcon build (the time
    # it took says nothing when another cargo held the target dir's lock meanwhile).
    relinked = {n: t for n, t in installed['linked'].items() if t >= installed['started']}
    assert not relinked, (f'cargo rebuilt {sorted(relinked)} in the colcon build '
                          f'({installed["took"]:.0f} s): the cargo arguments {CARGO_ARGS} '
                          'must be those the binaries were built with')


# -- the launch_ros form ------------------------------------------------------------------

def launch_env(tmp: Path, prefix_path: str | None = None) -> dict[str, str]:
    e = dict(os.environ)
    e['ROS_LOG_DIR'] = str(tmp / 'ros_log')
    e.pop('AMENT_PREFIX_PATH', None)
    if prefix_path is not None:
        e['AMENT_PREFIX_PATH'] = prefix_path
    return e


@pytest.fixture(scope='module')
def ros2_launch(tmp_path_factory) -> Path:
    """ros2-launch, with both distros' venvs built (the first call builds one)."""
    if not os.access(TOOL, os.X_OK):
        pytest.fail(f'{TOOL} not found: ROS 2\'s launch library runner '
                    '(../shared/tools/ros2_launch; or set ROS2_LAUNCH)')
    tmp = tmp_path_factory.mktemp('ros2_launch')
    empty = tmp / 'empty.launch.xml'
    empty.write_text('<launch/>\n')
    for distro in DISTROS:
        p = run([str(TOOL), distro, str(empty)], env=launch_env(tmp), cwd=tmp, timeout=900)
        assert p.returncode == 0, (distro, p.stdout[-2000:], p.stderr[-3000:])
    return TOOL


@pytest.mark.parametrize('file', LAUNCH_FILES)
def test_launch_ros_files_include_the_end_handler(file: str):
    includes = [e.get('file') for e in ET.parse(REPO / 'launch' / file).getroot()
                if e.tag == 'include']
    assert includes == ['$(dirname)/end_with_sim_bridge.launch.py'], includes


@pytest.mark.parametrize('distro', DISTROS)
def test_end_with_sim_bridge_ends_the_launch(distro: str, ros2_launch: Path, tmp_path: Path):
    launch = tmp_path / 'two.launch.xml'
    launch.write_text(
        '<launch>\n'
        '  <executable cmd="sleep 60" name="other"/>\n'
        '  <executable cmd="sleep 1" name="sim_bridge"/>\n'
        f'  <include file="{REPO / "launch" / "end_with_sim_bridge.launch.py"}"/>\n'
        '</launch>\n')
    start = time.monotonic()
    p = run([str(ros2_launch), distro, str(launch)], env=launch_env(tmp_path), cwd=tmp_path,
            timeout=60)
    took = time.monotonic() - start
    out = p.stdout + p.stderr
    assert p.returncode == 0, out[-3000:]
    assert "sending signal 'SIGINT' to process[other-" in out, out[-3000:]
    assert took < 30, (took, out[-3000:])


# Launch arguments of both forms, per launch file: the defaults and other values.
CASES = [
    ('merge.launch.xml', {}),
    ('merge.launch.xml', {'condition': 'congested', 'strategy': 'ttc', 'seed': '7',
                          'sensor_seed': '5', 'clock_mode': 'realtime',
                          'perception': 'sensors', 'backend': 'sumo', 'record': 'false'}),
    ('merge.launch.xml', {'strategy': 'gap50', 'gaps_file': 'GAPS'}),
    ('lane_change.launch.xml', {}),
    ('lane_change.launch.xml', {'condition': 'uncongested', 'strategy': 'ttc', 'seed': '4',
                                'perception': 'sensors'}),
    ('merge.launch.xml', {'namespace': '/av1', 'perception': 'sensors'}),
    ('lane_change.launch.xml', {'namespace': '/av2'}),
]


def executable_form(case: tuple[str, dict], tmp: Path, ros2_launch: Path) -> dict[str, dict]:
    """Per node, what launch-scripts/FILE gives it: executable, name, parameters, remaps."""
    file, args = case
    bins = tmp / 'bin'
    bins.mkdir()
    for n in EXECUTABLES:  # stand-ins: the launch writes each node's argv before starting it
        (bins / n).write_text('#!/bin/sh\nexit 0\n')
        (bins / n).chmod(0o755)
    log_dir = tmp / 'logs'
    cmd = [str(ros2_launch), 'jazzy', str(REPO / 'launch-scripts' / file),
           f'bin_dir:={bins}', f'log_dir:={log_dir}', 'output:=own_log', 'timeout:=60']
    cmd += [f'{k}:={v}' for k, v in args.items()]
    p = run(cmd, env=launch_env(tmp), cwd=tmp, timeout=120)
    assert p.returncode == 0, (p.stdout[-2000:], p.stderr[-3000:])
    nodes = {}
    for f in sorted(log_dir.glob('*.args')):
        argv = f.read_bytes().decode().split('\0')[:-1]
        exe = 'fault_injector' if f.stem.startswith('fault_injector') else f.stem
        nodes[f.stem] = {'exec': exe, **ros_args(argv, REPO)}
    return nodes


def ros_args(argv: list[str], root: Path) -> dict:
    """--ros-args ARGV as (files relative to ROOT/, values) in order, node name, namespace,
    remaps."""
    assert argv and argv[0] == '--ros-args', argv
    params, remaps, name, ns = [], [], None, None
    it = iter(argv[1:])
    for a in it:
        value = next(it)
        if a == '--params-file':
            params.append(['file', relative(value, root)])
        elif a == '-p':
            k, v = value.split(':=', 1)
            params.append(['param', k, v])
        elif a == '-r':
            k, v = value.split(':=', 1)
            if k == '__node':
                name = v
            elif k == '__ns':
                ns = v
            else:
                remaps.append([k, v])
        else:
            raise AssertionError(f'unexpected argument {a} in {argv}')
    return {'params': params, 'remaps': remaps, 'name': name, 'ns': ns}


def relative(path: str, root: Path) -> str:
    p = Path(path)
    return str(p.relative_to(root)) if p.is_relative_to(root) else path


def launch_ros_form(case: tuple[str, dict], distro: str, share: Path, prefix_path: str,
                    tmp: Path, ros2_launch: Path) -> list[dict]:
    file, args = case
    out = tmp / f'{distro}.json'
    cmd = [str(ros2_launch), distro, str(CAPTURE), f'capture_file:={share / "launch" / file}',
           f'capture_out:={out}'] + [f'{k}:={v}' for k, v in args.items()]
    p = run(cmd, env=launch_env(tmp, prefix_path), cwd=tmp, timeout=120)
    assert p.returncode == 0, (distro, p.stdout[-2000:], p.stderr[-3000:])
    return json.loads(out.read_text())


def ns_of(node: dict):
    """The namespace launch_ros gives a captured node, None for the root namespace."""
    return None if node['ns'] in (None, '/') else node['ns']


@pytest.mark.parametrize('case', CASES, ids=lambda c: f'{c[0]}-{"-".join(c[1]) or "defaults"}')
def test_launch_ros_form_equals_executable_form(case, installed: dict, ament_index,
                                                ros2_launch: Path, tmp_path: Path):
    file, args = case
    if args.get('gaps_file') == 'GAPS':
        gaps = tmp_path / 'critical_gaps.param.yaml'
        gaps.write_text('planner:\n  ros__parameters: {}\n')
        args = {**args, 'gaps_file': str(gaps)}
    case = (file, args)
    prefix = Path(ament_index.get_package_prefix(PKG))
    share = Path(ament_index.get_package_share_directory(PKG))
    (tmp_path / 'exec').mkdir()
    want = executable_form(case, tmp_path / 'exec', ros2_launch)
    assert {'sim_bridge', 'risk_assessment', 'planner', 'controller'} <= set(want), want
    assert ('perception' in want) == (args.get('perception', 'sensors') == 'sensors')
    assert ('recorder' in want) == (args.get('record', 'true') == 'true')

    for distro in DISTROS:
        (tmp_path / distro).mkdir()
        nodes = launch_ros_form(case, distro, share, os.environ['AMENT_PREFIX_PATH'],
                                tmp_path / distro, ros2_launch)
        got = {}
        for n in nodes:
            assert n['pkg'] == PKG, n
            # exec: an executable the package installs (what launch_ros would run).
            assert n['resolved'] == str(prefix / 'lib' / PKG / n['exec']), n
            assert n['resolved'] in map(str, executable_paths(prefix)), n
            for kind, *rest in n['params']:
                if kind == 'file' and Path(rest[0]).is_relative_to(share):
                    assert Path(rest[0]).is_file(), (n['name'], rest[0])
            if n['exec'] == 'sim_bridge':
                # the process name end_with_sim_bridge.launch.py ends the launch on
                assert n['exec_name'] == 'sim_bridge', n
            assert n['name'] not in got, ('two nodes named', n['name'])
            got[n['name']] = {
                'exec': n['exec'],
                'params': [[k, relative(r[0], share)] if k == 'file' else [k, *r]
                           for k, *r in n['params']],
                # launch_ros passes the namespace as -r __ns:=NS, the root one as
                # __ns:=/ (the default), and there the remap /clock -> clock resolves to
                # /clock: both what no argument gives.
                'remaps': [r for r in n['remaps']
                           if not (ns_of(n) is None and r == ['/clock', 'clock'])],
                # launch_ros passes name as -r __node:=NAME; without it the node's own name
                'name': n['name'],
                'ns': ns_of(n),
            }
        for n in want.values():
            n['name'] = n['name'] or n['exec']
        assert sorted(got) == sorted(w['name'] for w in want.values()), (distro, got, want)
        by_name = {w['name']: w for w in want.values()}
        for name, g in got.items():
            assert g == by_name[name], (distro, name, g, by_name[name])
