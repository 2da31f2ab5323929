"""The body of merge.launch.xml and lane_change.launch.xml (the launch twin of run_suite.sh).

Not meant to be launched directly: the XML files declare the options as launch arguments
(with their defaults and docs) and include this file with every one of them. It starts every
node of the suite as its own process, ends the whole launch when sim_bridge ends and prints
the run's summary as run_suite.sh does (`summary: {...}`, `bag: ...`, `respawned: ...`,
`logs: DIR`).

Why Python and not XML alone: Humble's launch_xml has no `on_exit` on `<executable>` and no
event handlers, so the XML frontend cannot end the launch when sim_bridge exits there; an
`<executable cmd="...">` passes `$(var x)` holding blanks as one argv element (a list of
arguments cannot be put in one launch argument), `respawn_delay` only takes a literal on
Jazzy, Humble has no respawn limit, and the summary, the critical-gap pass of gap50/gap85
and the conditional arguments (duration, warm-up, faults) need logic. This file uses only the
`launch` package API that Humble and Jazzy share (ExecuteProcess with an argv list, OnProcess*
event handlers, TimerAction, Shutdown), so one file serves both.

No launch argument is ever evaluated or given to a shell: each becomes whole argv elements;
the ones that carry several arguments (`<node>_args`, `fault`) are split on blanks only, as
run_suite.sh's `read -r -a` does.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Dict, List, Optional

from launch import Action, Event, EventHandler, LaunchContext, LaunchDescription
from launch.actions import (DeclareLaunchArgument, EmitEvent, ExecuteProcess, OpaqueFunction,
                            RegisterEventHandler, Shutdown, TimerAction)
from launch.event_handlers import OnProcessExit, OnProcessIO, OnProcessStart, OnShutdown

# Every launch argument the XML files pass (no defaults here: the XML files hold them).
ARGUMENTS = [
    'scenario', 'root', 'bin_dir', 'condition', 'strategy', 'seed', 'sensor_seed', 'clock_mode',
    'perception', 'backend', 'duration', 'warm_up', 'timeout', 'record', 'live', 'live_port',
    'bag_dir', 'bag_name',
    'bag_form', 'log_dir', 'domain', 'namespace', 'rt_priority', 'respawn', 'respawn_delay', 'respawn_limit',
    'gaps_file', 'fault', 'output',
    'sim_bridge_args', 'perception_args', 'risk_assessment_args', 'planner_args',
    'controller_args', 'recorder_args', 'live_view_args',
]
NODES = ['sim_bridge', 'perception', 'risk_assessment', 'planner', 'controller', 'recorder',
         'live_view']


class RunFailed(RuntimeError):
    """The run did not end as it should; launch logs the message and exits with status 1."""


def _bool(name: str, value: str) -> bool:
    v = value.strip().lower()
    if v in ('true', '1', 'yes', 'on'):
        return True
    if v in ('false', '0', 'no', 'off'):
        return False
    raise ValueError(f'launch argument {name} must be true or false, got {value!r}')


def _number(name: str, value: str, kind=float):
    try:
        x = kind(value)
    except ValueError:
        raise ValueError(f'launch argument {name} must be a number, got {value!r}') from None
    if x < 0:
        raise ValueError(f'launch argument {name} must not be negative, got {value!r}')
    return x


def _eprint(*a) -> None:
    print(*a, file=sys.stderr, flush=True)


def _tail(path: Path, n: int = 5) -> str:
    try:
        return '\n'.join(path.read_text(errors='replace').splitlines()[-n:])
    except OSError:
        return ''


def _works(cmd: List[str]) -> bool:
    try:
        return subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                              timeout=10).returncode == 0
    except (OSError, subprocess.SubprocessError):
        return False


class RunOver(Event):
    """Every process of the run has exited (emitted once, after the summary was printed).

    Its one handler raises RunFailed when the run failed: an exception in an event handler is
    the only way a launch file has to make `ros2 launch` exit non-zero (launch logs "Caught
    exception in launch: <reason>" and returns 1). A dedicated event, so that raising skips
    no other handler.
    """

    name = 'riskmerge.RunOver'

    def __init__(self, failure: Optional[str]) -> None:
        super().__init__()
        self.failure = failure


def _raise_failure(context: LaunchContext):
    failure = context.locals.event.failure
    if failure:
        raise RunFailed(failure)


class Suite:
    """One run: the node processes, their logs and pids, respawns, the end of the run."""

    def __init__(self, context: LaunchContext) -> None:
        cfg = {n: context.launch_configurations.get(n) for n in ARGUMENTS}
        missing = [n for n, v in cfg.items() if v is None]
        if missing:
            raise ValueError('riskmerge_suite.launch.py is included by merge.launch.xml and '
                             f'lane_change.launch.xml; launch one of those (missing {missing})')
        self.cfg = cfg
        self.scenario = cfg['scenario']
        if self.scenario not in ('merge', 'lane-change'):
            raise ValueError(f'unknown scenario {self.scenario}')
        self.clock = cfg['clock_mode']
        if self.clock not in ('lockstep', 'realtime'):
            raise ValueError('launch argument clock_mode must be lockstep or realtime')
        self.namespace = cfg['namespace']
        if self.namespace and not re.fullmatch(r'(/[A-Za-z_][A-Za-z0-9_]*)+', self.namespace):
            raise ValueError('launch argument namespace must be a ROS namespace like /av1 '
                             f'(got {self.namespace!r})')
        self.backend = cfg['backend']
        if self.backend not in ('builtin', 'sumo'):
            raise ValueError('launch argument backend must be builtin or sumo')
        self.output = cfg['output']
        if self.output not in ('log', 'screen', 'both', 'own_log', 'full'):
            raise ValueError('launch argument output must be log, screen, both, own_log or full')
        self.root = Path(cfg['root']).resolve()
        bin_dir = cfg['bin_dir'] or os.environ.get('RISKMERGE_BIN_DIR') or str(
            Path(os.environ.get('CARGO_TARGET_DIR') or self.root / 'target') / 'debug')
        self.bin = Path(bin_dir)
        self.record = _bool('record', cfg['record'])
        self.live_view = _bool('live', cfg['live'])
        self.live_port = _number('live_port', cfg['live_port'], int)
        if self.live_port > 65535:
            raise ValueError('launch argument live_port must be a TCP port 0..65535, got '
                             f'{cfg["live_port"]!r}')
        self.live_printed = False
        self.respawn = _bool('respawn', cfg['respawn'])
        self.respawn_delay = _number('respawn_delay', cfg['respawn_delay'])
        self.respawn_limit = _number('respawn_limit', cfg['respawn_limit'], int)
        self.timeout = _number('timeout', cfg['timeout'])
        rt_priority = _number('rt_priority', cfg['rt_priority'], int)
        for n in ('duration', 'warm_up', 'seed', 'sensor_seed'):
            if cfg[n]:
                _number(n, cfg[n])
        self.perception = cfg['perception']
        self.faults = [f.split() for f in cfg['fault'].split(';') if f.strip()]

        self.nodes = ['sim_bridge', 'risk_assessment', 'planner', 'controller']
        if self.perception == 'sensors':
            self.nodes.append('perception')
        if self.faults and not os.access(self.bin / 'fault_injector', os.X_OK):
            raise ValueError(f'missing binary {self.bin}/fault_injector '
                             '(cargo build --workspace --bins)')
        for n in self.nodes:
            if not os.access(self.bin / n, os.X_OK):
                raise ValueError(f'missing binary {self.bin}/{n} (cargo build --workspace --bins)')
        if self.live_view and not os.access(self.bin / 'live_view', os.X_OK):
            raise ValueError(f'missing binary {self.bin}/live_view (cargo build --workspace --bins)')
        if self.record and not os.access(self.bin / 'recorder', os.X_OK):
            _eprint(f'note: {self.bin}/recorder not built; running without recording')
            self.record = False

        self.log_dir = Path(cfg['log_dir']) if cfg['log_dir'] else Path(
            tempfile.mkdtemp(prefix='riskmerge_run.', dir=os.environ.get('TMPDIR') or '/tmp'))
        self.log_dir.mkdir(parents=True, exist_ok=True)
        self.env: Dict[str, str] = {}
        if cfg['domain']:
            self.env['ROS_DOMAIN_ID'] = str(_number('domain', cfg['domain'], int))

        # Real time: SCHED_FIFO for every node, sim_bridge (the clock) one above (run_suite.sh).
        self.rt: List[str] = []
        self.rt_priority = rt_priority
        if self.clock == 'realtime' and rt_priority != 0:
            chrt = shutil.which('chrt')
            if chrt and _works([chrt, '-f', str(rt_priority + 1), 'true']):
                self.rt = [chrt, '-f', str(rt_priority)]
            else:
                _eprint(f'note: cannot run SCHED_FIFO priority {rt_priority} (chrt missing or '
                        'not permitted); real-time mode uses the normal scheduler and may miss '
                        'steps on a loaded machine')
        # PR_SET_PDEATHSIG: a launch killed with -9 takes its nodes with it (run_suite.sh).
        setpriv = shutil.which('setpriv')
        self.pdeath: List[str] = []
        if setpriv and _works([setpriv, '--pdeathsig', 'KILL', 'true']):
            self.pdeath = [setpriv, '--pdeathsig']
        else:
            _eprint('note: setpriv --pdeathsig unavailable; nodes outlive a launch killed with -9')

        self.base_args: Dict[str, List[str]] = {}
        self.names: Dict[int, str] = {}   # id(ExecuteProcess) -> node name
        self.actions: List[ExecuteProcess] = []  # held, so that no other action reuses an id
        self.live: Dict[int, int] = {}    # id(ExecuteProcess) -> pid, started and not exited
        self.files: Dict[str, object] = {}
        self.respawns: Dict[str, int] = {}
        self.stopping = False   # no respawn, no failure check: the run is ending
        self.ended = False      # sim_bridge ended by itself
        self.status = 0         # sim_bridge's exit status
        self.failure: Optional[str] = None
        self.done = False

    # -- the nodes' arguments (run_suite.sh, every node only its own parameters) ------------
    def own_args(self, gaps_file: Optional[str]) -> None:
        c, cfg = self.cfg, self.root / 'config'
        if self.scenario == 'merge':
            map_file, planner_scenario, target_lane = cfg / 'map/merge.param.yaml', 'merge', '1'
            strategy_key, lanes = 'merge.strategy', []
        else:
            # The lane change starts in sim_bridge's ego.lane_change_lane (2) and changes into
            # the road's highest lane (map.highest_lane, 3); the planner's defaults are 1 -> 2.
            map_file, planner_scenario, target_lane = (cfg / 'map/lane_change.param.yaml',
                                                       'lane_change', '3')
            strategy_key = 'lane_change.strategy'
            lanes = ['-p', 'lane_change.origin_lane:=2', '-p', 'lane_change.target_lane:=3']
        # The whole suite in a namespace: every node's own relative names move, and its
        # /clock is its own simulator's (merge.sh --namespace passes the same).
        ns = (['-r', f'__ns:={self.namespace}', '-r', f'/clock:={self.namespace}/clock']
              if self.namespace else [])
        common = ['--ros-args', '--params-file', str(cfg / 'suite.param.yaml'),
                  '-p', f'suite.clock_mode:={self.clock}', *ns]
        sim = ['--params-file', str(cfg / 'sim_bridge.param.yaml'), '--params-file', str(map_file),
               '-p', f'kind:={self.scenario}', '-p', f'condition:={c["condition"]}',
               '-p', f'strategy:={c["strategy"]}', '-p', f'seed:={c["seed"]}',
               '-p', f'sensor_seed:={c["sensor_seed"]}', '-p', f'perception:={self.perception}',
               '-p', f'record:={"true" if self.record else "false"}',
               '-p', f'backend:={self.backend}']
        if self.live_view:
            sim += ['-p', 'live:=true']
        if c['duration']:
            sim += ['-p', f'max_run_s:={c["duration"]}']
        if c['warm_up']:
            sim += ['-p', f'warm_up_s:={c["warm_up"]}']
        planner = ['--params-file', str(cfg / 'planner.param.yaml'),
                   '-p', f'scenario:={planner_scenario}',
                   '-p', f'{strategy_key}:={c["strategy"]}', *lanes,
                   '-p', f'run.label:={self.scenario}_{c["condition"]}',
                   '-p', f'run.seed:={c["seed"]}']
        if gaps_file:
            planner += ['--params-file', gaps_file]
        own = {
            'sim_bridge': sim,
            'perception': ['--params-file', str(cfg / 'perception.param.yaml'),
                           '--params-file', str(map_file), '-p', f'target_lane:={target_lane}'],
            'risk_assessment': ['--params-file', str(cfg / 'risk_assessment.param.yaml')],
            'planner': planner,
            'controller': ['--params-file', str(cfg / 'controller.param.yaml'),
                           '--params-file', str(map_file)],
        }
        for n in self.nodes:
            self.base_args[n] = common + own[n]
        rec = ['--ros-args', '--params-file', str(cfg / 'recorder.param.yaml'),
               '-p', 'use_sim_time:=true', *ns]
        for key, param in (('bag_dir', 'output_dir'), ('bag_name', 'bag_name'),
                           ('bag_form', 'form')):
            if c[key]:
                rec += ['-p', f'{param}:={c[key]}']
        self.base_args['recorder'] = rec
        self.base_args['live_view'] = [
            '--ros-args', '--params-file', str(cfg / 'live_view.param.yaml'),
            '-p', 'use_sim_time:=true', '-p', f'port:={self.live_port}', *ns]
        for i, fargs in enumerate(self.faults, 1):
            self.base_args[f'fault_injector_{i}'] = [
                '--ros-args', '--params-file', str(cfg / 'suite.param.yaml'),
                '-r', f'__node:=fault_injector_{i}', *ns, *fargs]

    def process(self, name: str, args: List[str]) -> ExecuteProcess:
        exe = 'fault_injector' if name.startswith('fault_injector') else name
        extra = self.cfg.get(f'{name}_args', '') or ''
        wrap = os.environ.get(f'RISKMERGE_WRAP_{name}', '').split()
        prio = list(self.rt)
        if name == 'sim_bridge' and self.rt:
            prio = [self.rt[0], '-f', str(self.rt_priority + 1)]
        death = self.pdeath + (['TERM' if name == 'recorder' else 'KILL'] if self.pdeath else [])
        with open(self.log_dir / f'{name}.args', 'wb') as f:
            f.write(b''.join(a.encode() + b'\0' for a in args))
        cmd = prio + wrap + death + [str(self.bin / exe)] + args + extra.split()
        action = ExecuteProcess(cmd=cmd, name=name, output=self.output,
                                additional_env=dict(self.env) or None)
        self.names[id(action)] = name
        self.actions.append(action)
        return action

    def start_nodes(self, gaps_file: Optional[str]) -> List[Action]:
        self.own_args(gaps_file)
        order = (['recorder'] if self.record else []) + \
            (['live_view'] if self.live_view else []) + \
            [f'fault_injector_{i}' for i in range(1, len(self.faults) + 1)] + \
            [n for n in self.nodes if n != 'sim_bridge'] + ['sim_bridge']
        return [self.process(n, self.base_args[n]) for n in order]

    def first_actions(self) -> List[Action]:
        if self.cfg['gaps_file']:
            return self.start_nodes(self.cfg['gaps_file'])
        if self.cfg['strategy'] in ('gap50', 'gap85'):
            # The critical gaps of the condition: the calibration pass `riskmerge experiment`
            # runs; the suite starts once it has written them.
            if not os.access(self.bin / 'riskmerge', os.X_OK):
                raise ValueError(f'missing binary {self.bin}/riskmerge (cargo build -p riskmerge)')
            gaps = ExecuteProcess(
                cmd=[str(self.bin / 'riskmerge'), 'gaps', '--condition', self.cfg['condition'],
                     '--backend', self.backend, '--params-out',
                     str(self.log_dir / 'critical_gaps.param.yaml')],
                name='gaps', output=self.output)
            self.names[id(gaps)] = 'gaps'
            self.actions.append(gaps)
            return [gaps]
        return self.start_nodes(None)

    # -- events ------------------------------------------------------------------------------
    def owns(self, action) -> bool:
        return id(action) in self.names

    def on_start(self, event, context):
        name = self.names[id(event.action)]
        self.live[id(event.action)] = event.pid
        if name == 'gaps':
            return  # run_suite.sh runs it before the nodes, not in its pids file
        with open(self.log_dir / 'pids', 'a') as f:
            f.write(f'{event.pid} {name}\n')

    def _write(self, event, suffix: str) -> None:
        key = self.names[id(event.action)] + suffix
        f = self.files.get(key)
        if f is None:
            f = self.files[key] = open(self.log_dir / key, 'ab')
        f.write(event.text)
        f.flush()

    def on_stdout(self, event):
        self._write(event, '.out')
        if self.names[id(event.action)] == 'live_view' and not self.live_printed:
            # Its address once it listens (the bound port with live_port:=0), as run_suite.sh.
            for ln in event.text.decode(errors='replace').splitlines():
                if ln.startswith('live: '):
                    print(ln, flush=True)
                    self.live_printed = True
                    break

    def on_stderr(self, event):
        self._write(event, '.log')

    def fail(self, message: str):
        if self.stopping:
            return None
        _eprint(message)
        self.stopping = True
        self.failure = message
        return Shutdown(reason=message)

    def on_exit(self, event, context):
        name = self.names[id(event.action)]
        self.live.pop(id(event.action), None)
        rc = event.returncode
        actions = None
        if self.stopping:
            pass
        elif name == 'gaps':
            if rc == 0:
                actions = self.start_nodes(str(self.log_dir / 'critical_gaps.param.yaml'))
            else:
                actions = self.fail(f'riskmerge gaps failed (logs: {self.log_dir}/gaps.log)\n'
                                    + _tail(self.log_dir / 'gaps.log'))
        elif context.is_shutdown:
            # Ctrl-C reached the nodes (the terminal signals the process group) before
            # launch's Shutdown event reached on_shutdown: not the end of the scenario.
            self.stopping = True
            self.failure = f'interrupted before sim_bridge ended (logs: {self.log_dir})'
        elif name == 'sim_bridge':
            self.ended, self.status, self.stopping = True, rc, True
            actions = Shutdown(reason='sim_bridge ended')
        elif self.respawn:
            _eprint(f'{name} (pid {event.pid}) exited with status {rc}')
            if name == 'recorder' and rc == 3:
                _eprint('recorder: the disk is full')
            actions = self.respawn_node(name)
            if actions is None:
                if name != 'recorder':
                    actions = self.fail(f'{name} is down for good (logs: {self.log_dir})')
                else:
                    _eprint('the run goes on without recording')
        elif rc != 0:
            logs = '\n'.join(f'==> {p} <==\n{_tail(p)}'
                             for p in sorted(self.log_dir.glob('*.log')))
            actions = self.fail(f'a node exited early with status {rc} (logs: {self.log_dir})\n'
                                + logs)
        out = actions if isinstance(actions, list) else [actions]
        return [a for a in out + [self.check_done()] if a is not None] or None

    def respawn_node(self, name: str) -> Optional[Action]:
        """Restarts `name` after respawn_delay * 2^(k-1) s (at most 30 s), as run_suite.sh."""
        k = self.respawns.get(name, 0) + 1
        if k > self.respawn_limit:
            _eprint(f'not respawning {name}: restarted {self.respawn_limit} time(s) already '
                    '(respawn_limit)')
            return None
        self.respawns[name] = k
        args = list(self.base_args[name])
        if name == 'recorder':
            # A respawned recorder writes a new bag: the first one's name, _2, _3, ...
            first = next((ln[len('bag: '):] for ln in _lines(self.log_dir / 'recorder.out')
                          if ln.startswith('bag: ')), None)
            if first:
                stem = os.path.basename(first)
                stem = stem[:-len('.mcap')] if stem.endswith('.mcap') else stem
                args += ['-p', f'bag_name:={stem}_{k}']
        delay = min(self.respawn_delay * 2 ** (k - 1), 30.0)
        _eprint(f'respawning {name} ({k}) in {delay:g} s')
        return TimerAction(period=delay, actions=[self.process(name, args)])

    def on_timeout(self, context):
        shutdown = self.fail(f'timeout: the run did not end within {self.cfg["timeout"]} s '
                             f'(logs: {self.log_dir})')
        return [shutdown] if shutdown is not None else None

    def on_shutdown(self, event, context):
        # Ctrl-C, or a shutdown of an enclosing launch: not the end of the scenario.
        if not self.stopping:
            self.stopping = True
            self.failure = f'interrupted before sim_bridge ended (logs: {self.log_dir})'
        return self.check_done()

    def check_done(self) -> Optional[Action]:
        """Once the run is ending and no process is left: the summary, then RunOver."""
        if self.done or not self.stopping or self.live:
            return None
        self.done = True
        for f in self.files.values():
            f.close()
        if self.ended:
            # sim_bridge's stdout: progress lines, then the summary (one JSON line, the last).
            out = _lines(self.log_dir / 'sim_bridge.out')
            if out and out[-1].startswith('{'):
                print(f'summary: {out[-1]}', flush=True)
            else:
                _eprint(f'sim_bridge printed no summary (status {self.status}); see '
                        f'{self.log_dir}/sim_bridge.log')
                _eprint(_tail(self.log_dir / 'sim_bridge.log'))
            for ln in _lines(self.log_dir / 'recorder.out'):
                if ln.startswith('bag:'):
                    print(ln, flush=True)
            for n, k in self.respawns.items():
                print(f'respawned: {n} {k}', flush=True)
            print(f'logs: {self.log_dir}', flush=True)
            if self.status != 0:
                self.failure = f'sim_bridge exited with status {self.status}'
        return EmitEvent(event=RunOver(self.failure))


def _lines(path: Path) -> List[str]:
    try:
        return path.read_text(errors='replace').splitlines()
    except OSError:
        return []


def _setup(context: LaunchContext):
    suite = Suite(context)
    actions: List[Action] = [
        RegisterEventHandler(OnProcessStart(target_action=suite.owns, on_start=suite.on_start)),
        RegisterEventHandler(OnProcessIO(target_action=suite.owns, on_stdout=suite.on_stdout,
                                         on_stderr=suite.on_stderr)),
        RegisterEventHandler(OnProcessExit(target_action=suite.owns, on_exit=suite.on_exit)),
        RegisterEventHandler(OnShutdown(on_shutdown=suite.on_shutdown)),
        RegisterEventHandler(EventHandler(matcher=lambda e: isinstance(e, RunOver),
                                          entities=OpaqueFunction(function=_raise_failure))),
    ]
    if suite.timeout > 0:
        actions.append(TimerAction(period=suite.timeout,
                                   actions=[OpaqueFunction(function=suite.on_timeout)]))
    return actions + suite.first_actions()


def generate_launch_description() -> LaunchDescription:
    return LaunchDescription([DeclareLaunchArgument(n) for n in ARGUMENTS]
                             + [OpaqueFunction(function=_setup)])
