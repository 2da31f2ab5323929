"""Fault injection into the running node suite (issue 7): every node its own process, real
time at 50 Hz, recorded to MCAP, while a fault is injected for real:

- `risk_assessment` is killed (SIGKILL) as soon as the planner enters State 2, and the
  launch script respawns it (`--respawn`, as ROS 2 launch's respawn="true");
- 30 % of the radar messages are lost (the sensor simulation's own dropout);
- the GPS freezes: a `fault_injector` between sim_bridge and perception repeats the last fix,
  stamp and all, for 3 s;
- the posterior is delayed by 500 ms: a `fault_injector` between risk_assessment and the
  planner holds every `/risk/merge` for 0.5 s, for 4 s;
- the recorder is killed (SIGKILL) mid-run and respawned;
- perception is killed in State 2 and respawned 3 s later (the controller holds straight
  wheels and brakes while no surroundings come); so is the planner (the controller holds
  the lane, braking, judging the planner's silence by its own clock);
- perception's output goes nowhere, so no command ever comes (sim_bridge must hold the AV);
- the surroundings are delayed 0.5 s, `/clock` stops for 3 s, a hostile `/risk/merge` says
  threshold 1.0, one Surroundings and three lone `/clock` spikes come stamped 1000 s ahead (issue 17: see
  the section below, whose oracle is this participant's own receipt times).

Each test asserts, from what a Cyclone DDS participant saw on the wire (independent of the
nodes' own code):
- no collision, no AV off the road;
- no merge on stale data: every `maneuver_start` of `/planner/events` was preceded by a
  `/risk/merge` published before it, stamped at most 0.3 s (the planner's freshness bound,
  3 × 0.1 s) before the decision and saying safe, and by a `/perception/surroundings` of the
  decision's stamp listing no stale sensor stream;
- the fault's diagnostic was raised (ERROR) after the fault began and cleared (OK) later;
- the bag is valid: `riskmerge bag info` reads it and every message decodes (after
  `riskmerge bag recover` for the recorder killed by SIGKILL).

The scenario: congested traffic, seed 3, 20 s warm-up: the AV enters the merging zone about
3.6 s after it appears and waits about 3 s in State 2 for the lag vehicle to pass, so every
fault falls into State 2. Needs `cargo build --workspace --bins` (the `riskmerge` binary included) in RISKMERGE_BIN_DIR.
"""

from __future__ import annotations

import dataclasses
import json
import os
import signal
import subprocess
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

import pytest
from mcap_ros2.reader import read_ros2_messages

import test_dds_interop as dds
import test_nodes as suite

REPO = dds.REPO
BIN_DIR = dds.BIN_DIR
MERGE = REPO / "launch-scripts" / "merge.sh"
EV = suite.msg_constants("riskmerge_msgs", "ManeuverEvent")
STATE = suite.msg_constants("riskmerge_msgs", "PlannerState")
# The planner's freshness bound, freshness_cycles × input_period_s (0.3 s shipped), and the
# controller's fail-safe deceleration, from the shipped parameter files.
_PLANNER = suite.shipped_params("planner.param.yaml", "planner")
FRESH_S = _PLANNER["freshness_cycles"] * _PLANNER["input_period_s"]
SAFE_DECEL = suite.shipped_params("controller.param.yaml", "controller")["fail_safe"]["safe_decel_mps2"]
WARM_UP_S = 20.0
# Ground truth unless a test asks for the sensors (a later --perception overrides): the faults
# here are the nodes' and the transport's, and this scenario (the merge of congested seed 3)
# was chosen with the exact surroundings; merge.sh's default is now the sensors.
RUN = ["--perception", "ground-truth", "--clock", "realtime", "--condition", "congested",
       "--seed", "3", "--warm-up", str(WARM_UP_S), "--duration", "30", "--timeout", "240"]
OK, ERROR = 0, 2


@pytest.fixture(autouse=True)
def binaries():
    need = ["sim_bridge", "risk_assessment", "planner", "controller", "perception", "recorder",
            "fault_injector", "riskmerge"]
    missing = [n for n in need if not (BIN_DIR / n).is_file()]
    if missing:
        pytest.fail(f"missing {missing} in {BIN_DIR}: cargo build --workspace --bins")


def stamp_ns(h: Any) -> int:
    return h.stamp.sec * 1_000_000_000 + h.stamp.nanosec


@dataclass
class Seen:
    """What the test's own DDS participant received, with each sample's source time (ns)."""

    samples: dict[str, list[tuple[int, Any]]] = field(default_factory=dict)
    # The same samples with this participant's own receipt time (ns, time.time_ns(), taken
    # every 5 ms): the oracle of lateness, independent of any stamp.
    receipts: dict[str, list[tuple[int, Any]]] = field(default_factory=dict)

    def of(self, topic: str) -> list[tuple[int, Any]]:
        return self.samples.get(topic, [])

    def received(self, topic: str) -> list[tuple[int, Any]]:
        return self.receipts.get(topic, [])


class Listener:
    """Reads the suite's topics on a thread; `hooks` run on every new sample."""

    TOPICS = {
        "rt/planner/state": "riskmerge_msgs/PlannerState",
        "rt/planner/events": "riskmerge_msgs/ManeuverEvent",
        "rt/risk/merge": "riskmerge_msgs/MergeRisk",
        "rt/perception/surroundings": "riskmerge_msgs/Surroundings",
        "rt/diagnostics": "diagnostic_msgs/DiagnosticArray",
        "rt/clock": "rosgraph_msgs/Clock",
        "rt/control/command": "ackermann_msgs/AckermannDriveStamped",
    }

    def __init__(self, hooks: list[Callable[[str, Any], None]]) -> None:
        from cyclonedds.core import Policy, Qos
        from cyclonedds.domain import DomainParticipant
        from cyclonedds.sub import DataReader
        from cyclonedds.topic import Topic
        from cyclonedds.util import duration

        qos = Qos(Policy.Reliability.Reliable(duration(milliseconds=100)),
                  Policy.Durability.Volatile, Policy.History.KeepLast(5000), dds.XCDR1)
        self.dp = DomainParticipant(suite.DOMAIN_ID)
        self.readers = {
            t: DataReader(self.dp, Topic(self.dp, t, dds.TYPES[ty]), qos=qos)
            for t, ty in self.TOPICS.items()
        }
        self.seen = Seen()
        self.hooks = hooks
        self.stop = threading.Event()
        self.error: BaseException | None = None
        self.thread = threading.Thread(target=self.loop, daemon=True)
        self.thread.start()

    def loop(self) -> None:
        try:
            while not self.stop.is_set():
                self.take()
                time.sleep(0.005)
            self.take()
        except BaseException as e:  # reported by close()
            self.error = e

    def take(self) -> None:
        for topic, r in self.readers.items():
            for s in r.take(N=1000):
                # Writers leaving show up as invalid samples (no data): skipped.
                if not (hasattr(s, "header") or hasattr(s, "clock") or hasattr(s, "status")):
                    continue
                name = topic[3:]
                self.seen.samples.setdefault(name, []).append(
                    (s.sample_info.source_timestamp, s))
                self.seen.receipts.setdefault(name, []).append((time.time_ns(), s))
                for h in self.hooks:
                    h(name, s)

    def close(self) -> Seen:
        self.stop.set()
        self.thread.join(timeout=10)
        if self.error is not None:
            raise self.error
        return self.seen


@dataclass
class Run:
    out: str
    summary: dict[str, Any]
    seen: Seen
    log_dir: Path
    bags: list[Path]
    marks: dict[str, int]


def run_suite(tmp_path: Path, *extra: str, hooks: list[Callable[..., None]] | None = None,
              marks: dict[str, int] | None = None) -> Run:
    """Runs the merge scenario with `extra` launch options; `hooks(topic, sample, ctx)` see
    every sample (ctx: the log directory and `marks`, where hooks note wall times, ns)."""
    log_dir = tmp_path / "logs"
    marks = {} if marks is None else marks
    ctx = {"log_dir": log_dir, "marks": marks}
    hooks = hooks or []
    listener = Listener([lambda t, s, h=h: h(t, s, ctx) for h in hooks])
    p = subprocess.Popen([str(MERGE), "--no-build", *RUN, "--bag-dir", str(tmp_path),
                          "--bag-name", "fault", "--log-dir", str(log_dir), *extra],
                         env=suite.env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True, start_new_session=True)
    try:
        out, err = p.communicate(timeout=300)
    finally:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGINT)
            p.communicate(timeout=30)
        seen = listener.close()
    assert p.returncode == 0, out + err
    bags = [Path(ln.split("bag: ", 1)[1]) for ln in out.splitlines() if ln.startswith("bag: ")]
    more = sorted(tmp_path.glob("fault_*"))
    return Run(out + err, suite.summary_of(out), seen, log_dir, bags + more, marks)


def pid_of(log_dir: Path, name: str) -> int:
    pids = [int(ln.split()[0]) for ln in (log_dir / "pids").read_text().splitlines()
            if ln.split()[1] == name]
    assert pids, (log_dir / "pids").read_text()
    return pids[-1]


def kill_once(name: str, when: Callable[[str, Any], bool]) -> Callable[..., None]:
    """A hook that SIGKILLs node `name` the first time `when(topic, sample)` holds."""
    def hook(topic: str, s: Any, ctx: dict[str, Any]) -> None:
        if f"kill_{name}" in ctx["marks"] or not when(topic, s):
            return
        os.kill(pid_of(ctx["log_dir"], name), signal.SIGKILL)
        ctx["marks"][f"kill_{name}"] = time.time_ns()
    return hook


def in_state_2(topic: str, s: Any) -> bool:
    return topic == "planner/state" and s.state == STATE["STATE_PREPARE_MERGE"]


# ---------------------------------------------------------------------------------------------
# The assertions every fault shares
# ---------------------------------------------------------------------------------------------

def assert_safe_end(r: Run) -> None:
    run = r.summary["run"]
    assert run["collisions"] == 0, r.summary
    assert "off" not in r.summary["outcome"], r.summary
    assert r.summary["completed_run"], r.summary


def assert_no_merge_on_stale_data(r: Run) -> int:
    """Every maneuver start had a fresh, safe posterior published before it and fresh
    surroundings with no stale sensor stream. Returns the number of maneuver starts."""
    risks = r.seen.of("risk/merge")
    surroundings = {stamp_ns(s.header): s for _, s in r.seen.of("perception/surroundings")}
    starts = [(t, e) for t, e in r.seen.of("planner/events")
              if e.event == EV["EVENT_MANEUVER_START"]]
    for t_pub, e in starts:
        k = stamp_ns(e.header)
        before = [s for t, s in risks if t <= t_pub and stamp_ns(s.header) <= k]
        assert before, f"maneuver start at {k / 1e9:.2f} s with no posterior published before it"
        newest = max(before, key=lambda s: stamp_ns(s.header))
        age = (k - stamp_ns(newest.header)) / 1e9
        assert age <= FRESH_S + 1e-6, f"merged at {k / 1e9:.2f} s on a posterior {age:.3f} s old"
        assert newest.safe_to_merge, newest
        sur = surroundings.get(k)
        assert sur is not None, f"no surroundings stamped {k / 1e9:.2f} s seen"
        assert list(sur.stale_sensors) == [], (k / 1e9, sur.stale_sensors)
    return len(starts)


def statuses(r: Run, name: str) -> list[tuple[int, Any]]:
    return [(t, st) for t, a in r.seen.of("diagnostics") for st in a.status if st.name == name]


def assert_raised_and_cleared(r: Run, name: str, words: str, after_ns: int) -> tuple[int, int]:
    """An ERROR of status `name` mentioning `words`, published after `after_ns`, then an OK.
    Returns both publication times (ns)."""
    st = statuses(r, name)
    assert st, f"no status {name!r} seen"
    raised = [t for t, s in st if t >= after_ns and s.level == ERROR and words in s.message]
    assert raised, (name, words, [(t - after_ns, s.level, s.message) for t, s in st
                                  if t >= after_ns][:20])
    cleared = [t for t, s in st if t > raised[0] and s.level == OK]
    assert cleared, (name, "never cleared", [(s.level, s.message) for t, s in st][-5:])
    return raised[0], cleared[0]


def assert_bag_valid(bag: Path, recover: bool = False) -> dict[str, int]:
    riskmerge = str(BIN_DIR / "riskmerge")
    if recover:
        subprocess.run([riskmerge, "bag", "recover", "--in-place", str(bag)], check=True,
                       capture_output=True, text=True, timeout=120)
    info = subprocess.run([riskmerge, "bag", "info", "--json", str(bag)], capture_output=True,
                          text=True, timeout=120)
    assert info.returncode == 0, info.stderr
    meta = json.loads(info.stdout)
    assert meta["finished"] is True, meta
    counts = {t["topic"]: t["count"] for t in meta["topics"] if t["count"] > 0}
    files = sorted(bag.glob("*.mcap")) if bag.is_dir() else [bag]
    decoded: dict[str, int] = {}
    for f in files:
        for m in read_ros2_messages(str(f)):
            decoded[m.channel.topic] = decoded.get(m.channel.topic, 0) + 1
    assert decoded == counts, (decoded, counts)
    return counts


def sim_time_of(r: Run, wall_ns: int) -> float:
    """The sim time of the newest /clock published before `wall_ns`."""
    before = [c for t, c in r.seen.of("clock") if t <= wall_ns]
    assert before, "no /clock before the mark"
    c = before[-1].clock
    return c.sec + c.nanosec * 1e-9


# ---------------------------------------------------------------------------------------------
# The faults
# ---------------------------------------------------------------------------------------------

def test_risk_assessment_killed_in_state_2_and_respawned(tmp_path: Path) -> None:
    r = run_suite(tmp_path, "--respawn", "--respawn-delay", "1.5",
                  hooks=[kill_once("risk_assessment", in_state_2)])
    assert "kill_risk_assessment" in r.marks, "the planner never entered State 2"
    assert "respawned: risk_assessment 1" in r.out, r.out
    assert_safe_end(r)
    kill = r.marks["kill_risk_assessment"]
    raised, cleared = assert_raised_and_cleared(r, "planner: inputs", "risk: stale", kill)
    # Nothing merged between the kill and the first posterior of the new process.
    first_new = min(t for t, s in r.seen.of("risk/merge") if t > kill + 1_000_000_000)
    for t, e in r.seen.of("planner/events"):
        if e.event == EV["EVENT_MANEUVER_START"]:
            assert not kill < t < first_new, "merged while risk_assessment was down"
    assert assert_no_merge_on_stale_data(r) == 1, "the AV merged once the risk node was back"
    assert r.summary["run"]["completed"], r.summary
    assert_bag_valid(r.bags[0])


def test_thirty_percent_of_radar_messages_lost(tmp_path: Path) -> None:
    drop = " ".join(f"-p sensors:radars.{side}.dropout_probability:=0.3"
                    for side in ("front", "rear", "left", "right"))
    r = run_suite(tmp_path, "--perception", "sensors", "--node-args", "sim_bridge", drop)
    assert_safe_end(r)
    # Three scans lost in a row (0.3³ per scan, 80 scans/s) leave a radar stale for a moment.
    first = min(t for t, _ in r.seen.of("clock"))
    assert_raised_and_cleared(r, "perception: sensors", "radar", first + 3_000_000_000)
    assert_no_merge_on_stale_data(r)
    # Once running, only radars go stale (the other sensors lose nothing).
    stale = [s for _, s in r.seen.of("perception/surroundings")
             if list(s.stale_sensors) and s.header.stamp.sec >= WARM_UP_S + 1]
    assert stale, "no radar went stale"
    assert all(n.startswith("radar") for s in stale for n in s.stale_sensors), stale[0]
    assert_bag_valid(r.bags[0])


def freeze_or_delay(topic: str, msg_type: str, mode: str, start: float, end: float,
                    **params: Any) -> list[str]:
    """The launch options relaying `topic` through a fault_injector (the writer remapped to
    /faults<topic>)."""
    p = [f"-p input_topic:=/faults{topic}", f"-p output_topic:={topic}",
         f"-p type:={msg_type}", f"-p mode:={mode}", f"-p start_s:={start}",
         f"-p end_s:={end}"] + [f"-p {k}:={v}" for k, v in params.items()]
    return ["--fault", " ".join(p)]


def test_gps_frozen(tmp_path: Path) -> None:
    start, end = WARM_UP_S + 3.0, WARM_UP_S + 6.0
    r = run_suite(tmp_path, "--perception", "sensors",
                  "--node-args", "sim_bridge", "-r /sensors/gps/fix:=/faults/sensors/gps/fix",
                  *freeze_or_delay("/sensors/gps/fix", "sensor_msgs/msg/NavSatFix", "freeze",
                                   start, end))
    assert_safe_end(r)
    t0 = min(t for t, c in r.seen.of("clock") if c.clock.sec + c.clock.nanosec * 1e-9 >= start)
    raised, cleared = assert_raised_and_cleared(r, "perception: sensors", "gps", t0)
    assert sim_time_of(r, cleared) >= end, "cleared before the GPS came back"
    frozen = [s for _, s in r.seen.of("perception/surroundings") if "gps" in s.stale_sensors]
    assert frozen, "no surroundings listed the frozen GPS"
    assert_no_merge_on_stale_data(r)
    assert_bag_valid(r.bags[0])


def test_posterior_delayed_500_ms(tmp_path: Path) -> None:
    start, end = WARM_UP_S + 2.0, WARM_UP_S + 6.0
    r = run_suite(tmp_path,
                  "--node-args", "risk_assessment", "-r /risk/merge:=/faults/risk/merge",
                  *freeze_or_delay("/risk/merge", "riskmerge_msgs/msg/MergeRisk", "delay",
                                   start, end, delay_s=0.5))
    assert_safe_end(r)
    t0 = min(t for t, c in r.seen.of("clock") if c.clock.sec + c.clock.nanosec * 1e-9 >= start)
    raised, cleared = assert_raised_and_cleared(r, "planner: inputs", "risk: stale", t0)
    assert sim_time_of(r, cleared) >= end, "cleared while the posterior was still late"
    # The posteriors the planner got in the window really were 0.5 s late.
    late = [(t - stamp_ns(s.header)) / 1e9 for t, s in r.seen.of("risk/merge")
            if start + 0.6 <= s.header.stamp.sec + s.header.stamp.nanosec * 1e-9 <= end - 0.1]
    assert late and min(late) >= 0.45, late[:5]
    assert assert_no_merge_on_stale_data(r) <= 1
    assert_bag_valid(r.bags[0])


def test_recorder_killed_and_respawned(tmp_path: Path) -> None:
    def at_24s(topic: str, s: Any) -> bool:
        return topic == "clock" and s.clock.sec >= WARM_UP_S + 4

    r = run_suite(tmp_path, "--respawn", "--respawn-delay", "4",
                  hooks=[kill_once("recorder", at_24s)])
    assert "respawned: recorder 1" in r.out, r.out
    assert_safe_end(r)
    assert_no_merge_on_stale_data(r)
    kill = r.marks["kill_recorder"]
    raised, cleared = assert_raised_and_cleared(r, "sim_bridge: nodes", "recorder", kill)
    first, second = tmp_path / "fault", tmp_path / "fault_1"
    assert first.is_dir() and second.is_dir(), list(tmp_path.iterdir())
    # The bag killed mid-run: recovered, it holds everything up to the chunk interval
    # (0.5 s, config/recorder.param.yaml) before the kill.
    counts = assert_bag_valid(first, recover=True)
    killed_at = sim_time_of(r, kill)
    last_clock = 0.0
    for f in first.glob("*.mcap"):
        for m in read_ros2_messages(str(f), topics=["/clock"]):
            last_clock = max(last_clock, m.ros_msg.clock.sec + m.ros_msg.clock.nanosec * 1e-9)
    assert last_clock >= killed_at - 0.5 - 0.2, (last_clock, killed_at)
    assert counts["/clock"] > 100
    # The new recorder's bag: complete from its start to the end of the run.
    counts2 = assert_bag_valid(second)
    assert counts2.get("/planner/events", 0) >= 1 and counts2["/clock"] > 100, counts2


def test_perception_killed_in_state_2_and_respawned(tmp_path: Path) -> None:
    r = run_suite(tmp_path, "--perception", "sensors", "--respawn", "--respawn-delay", "3",
                  hooks=[kill_once("perception", in_state_2)])
    assert "kill_perception" in r.marks, "the planner never entered State 2"
    assert "respawned: perception 1" in r.out, r.out
    assert_safe_end(r)
    kill = r.marks["kill_perception"]
    assert_raised_and_cleared(r, "controller: inputs", "perception silent", kill)
    assert_raised_and_cleared(r, "planner: inputs", "surroundings: none", kill)
    # While perception was down every command was the hold command.
    back = min(t for t, _ in r.seen.of("perception/surroundings") if t > kill + 1_000_000_000)
    outage = [c for t, c in r.seen.of("control/command") if kill + 200_000_000 < t < back]
    assert len(outage) > 50, len(outage)
    for c in outage:
        assert c.drive.steering_angle == 0.0 and abs(c.drive.acceleration + SAFE_DECEL) < 1e-6, c.drive
    assert_no_merge_on_stale_data(r)
    assert_bag_valid(r.bags[0])


def test_planner_killed_in_state_2_and_respawned(tmp_path: Path) -> None:
    """The planner SIGKILLed in State 2 and respawned 3 s later: the controller judges the
    planner's silence by its own clock and holds the lane braking at its safe deceleration
    (or harder) until the new planner's first state, then follows it again."""
    r = run_suite(tmp_path, "--respawn", "--respawn-delay", "3",
                  hooks=[kill_once("planner", in_state_2)])
    assert "kill_planner" in r.marks, "the planner never entered State 2"
    assert "respawned: planner 1" in r.out, r.out
    assert_safe_end(r)
    kill = r.marks["kill_planner"]
    raised, cleared = assert_raised_and_cleared(r, "controller: inputs", "planner silent", kill)
    # Raised by the controller's clock: within about a second of the kill as received here
    # (0.1 s timeout, 1 Hz diagnostics), not only once a new planner state shows the gap.
    assert raised - kill <= 1_500_000_000, (raised - kill) / 1e9
    back = min(t for t, _ in r.seen.received("planner/state") if t > kill + 1_000_000_000)
    assert cleared >= back - 100_000_000, "cleared before the planner was back"
    outage = [c for t, c in r.seen.received("control/command")
              if kill + 300_000_000 < t < back - 100_000_000]
    assert len(outage) > 50, len(outage)
    for c in outage:
        assert c.drive.acceleration <= -SAFE_DECEL + 1e-6, c.drive
    assert_no_maneuver_on_late_data(r)
    assert_bag_valid(r.bags[0])


def test_no_command_ever_is_held(tmp_path: Path) -> None:
    """Perception's output never reaches the planner and the controller (remapped away), so
    the controller never commands anything: sim_bridge's drive-by-wire watchdog coasts the
    AV for its command timeout after the start, then holds it in lane, braking, to a stop —
    it does not drive on with zero acceleration (before this test, a controller that never
    answered left the AV coasting past the merge lane's end)."""
    r = run_suite(tmp_path, "--perception", "sensors",
                  "--node-args", "perception", "-r /perception/surroundings:=/nowhere")
    assert_safe_end(r)
    steps = r.summary["steps"]
    timeout_steps = 1.0 * 50  # run.command_timeout_s (1 s) at suite.rate_hz (50 Hz)
    assert r.summary["held_steps"] >= steps - timeout_steps - 5, (r.summary["held_steps"], steps)
    # From the recorded ground truth: the AV slowed down and stopped, straight in its lane.
    av = [(sec(m.ros_msg.header.stamp), v)
          for f in sorted(r.bags[0].glob("*.mcap"))
          for m in read_ros2_messages(str(f), topics=["/sim/ground_truth"])
          for v in m.ros_msg.vehicles if v.is_av]
    assert av, "no AV in the ground truth"
    t0 = av[0][0]
    after = [v for t, v in av if t > t0 + 2.0]
    assert after and after[-1].speed_mps < 0.1, (av[0][1].speed_mps, after[-1].speed_mps)
    assert len({v.lane for _, v in av}) == 1, sorted({v.lane for _, v in av})
    assert_bag_valid(r.bags[0])


# ---------------------------------------------------------------------------------------------
# Late, far-future and hostile inputs (issue 17): the oracle judges lateness by this
# participant's own receipt times, never by the stamps the nodes judge by.
# ---------------------------------------------------------------------------------------------

# Transport, scheduling and the VM's stalls (20-100 ms) on top of the freshness bound.
SLACK_S = 0.15


def sec(t: Any) -> float:
    return t.sec + t.nanosec * 1e-9


def clock_receipts(r: Run) -> list[tuple[float, int]]:
    """(sim time, receipt time ns) of every /clock this participant received, in order."""
    return sorted((sec(c.clock), t) for t, c in r.seen.received("clock"))


def when_current(clocks: list[tuple[float, int]], k: float) -> int | None:
    """The receipt time of the first /clock at or after sim time `k`: when `k` was now."""
    for t, w in clocks:
        if t >= k - 1e-9:
            return w
    return None


def assert_no_maneuver_on_late_data(r: Run) -> int:
    """Every maneuver start was received at most FRESH_S + SLACK_S after the sim time of the
    data it answers (its stamp) was current, as this participant saw /clock. Returns the
    number of starts."""
    clocks = clock_receipts(r)
    starts = [(t, e) for t, e in r.seen.received("planner/events")
              if e.event == EV["EVENT_MANEUVER_START"]]
    for t, e in starts:
        k = sec(e.header.stamp)
        w = when_current(clocks, k)
        assert w is not None, f"no /clock at or after {k:.2f} s received"
        late = (t - w) / 1e9
        assert late <= FRESH_S + SLACK_S, \
            f"maneuver start on data of {k:.2f} s received {late:.3f} s after that time was now"
    return len(starts)


def values(st: Any) -> dict[str, str]:
    return {kv.key: kv.value for kv in st.values}


def test_surroundings_delayed_500_ms(tmp_path: Path) -> None:
    """Perception's output held 0.5 s for 7 s that cover the merge decision: the planner
    judges the surroundings' age by its own clock, so it starts nothing on them."""
    start, end = WARM_UP_S + 2.0, WARM_UP_S + 9.0
    r = run_suite(tmp_path, "--perception", "sensors",
                  "--node-args", "perception",
                  "-r /perception/surroundings:=/faults/perception/surroundings",
                  *freeze_or_delay("/perception/surroundings", "riskmerge_msgs/msg/Surroundings",
                                   "delay", start, end, delay_s=0.5))
    assert_safe_end(r)
    clocks = clock_receipts(r)
    # The fault was real: in the window, surroundings arrived >= 0.45 s after their time
    # (nine in ten of them: a VM stall that delays this participant's /clock receipts makes a
    # few samples look less late than they were; one run saw a single 0.29 s).
    late = sorted((t - w) / 1e9 for t, s in r.seen.received("perception/surroundings")
                  if start + 0.6 <= sec(s.header.stamp) <= end - 0.1
                  and (w := when_current(clocks, sec(s.header.stamp))) is not None)
    assert len(late) > 100 and late[len(late) // 10] >= 0.45, (len(late), late[:5])
    t0 = when_current(clocks, start)
    assert t0 is not None
    # "ego: stale (0.500 s old > 0.300 s)" in a cycle, "surroundings: none for 0.5 s (> 0.300
    # s)" between cycles: both judged at the planner's clock.
    raised, cleared = assert_raised_and_cleared(r, "planner: inputs", f"> {FRESH_S:.3f} s)", t0)
    assert sim_time_of(r, cleared) >= end, "cleared while the surroundings were still late"
    # Recovery is the OK above; whether the AV then finds its gap before the run's end is
    # the traffic's (congested, real time: not always within 30 s).
    assert_no_maneuver_on_late_data(r)
    assert_bag_valid(r.bags[0])


class Hostile:
    """A foreign DDS writer of `topic` in the suite's domain, for the hostile-publisher
    tests; `send(sample)` writes one sample. The participant is created on first use, when
    the tests call it from a hook, i.e. once the nodes are running: its announcement then
    reaches every node at once (created before them, it relied on Cyclone's periodic
    announcement, 30 s apart, for the nodes that missed its first one, and in two full runs
    some nodes never matched it within the run)."""

    def __init__(self, topic: str, type_name: str) -> None:
        self.topic, self.type_name = topic, type_name
        self.dp: Any = None
        self.writer: Any = None
        self.sent = 0

    def _open(self) -> None:
        if self.dp is not None:
            return
        from cyclonedds.core import Policy, Qos
        from cyclonedds.domain import DomainParticipant
        from cyclonedds.pub import DataWriter
        from cyclonedds.topic import Topic
        from cyclonedds.util import duration

        qos = Qos(Policy.Reliability.Reliable(duration(milliseconds=100)),
                  Policy.Durability.Volatile, Policy.History.KeepLast(10), dds.XCDR1)
        self.dp = DomainParticipant(suite.DOMAIN_ID)
        t = Topic(self.dp, self.topic, dds.TYPES[self.type_name])
        self.writer = DataWriter(self.dp, t, qos=qos)

    def send(self, sample: Any) -> None:
        self._open()
        self.writer.write(sample)
        self.sent += 1

    def matched(self) -> int:
        """Readers matched with the writer now (this process's listener included): a sample
        written before a node's reader has matched is not delivered to it (volatile)."""
        self._open()
        return len(self.writer.get_matched_subscriptions())

    def close(self) -> None:
        """Deletes the participant and its writer now (Cyclone's Python binding deletes an
        entity when it is collected; a failed test's traceback would keep this one alive, and
        its writer would make every later lockstep run on the domain refuse to start)."""
        dp, self.dp, self.writer = self.dp, None, None
        if dp is not None:
            dp.__del__()


@pytest.fixture
def hostile() -> Any:
    """Makes `Hostile` writers (`hostile(topic, type)`), deleted when the test ends, passed or
    failed."""
    made: list[Hostile] = []

    def make(topic: str, type_name: str) -> Hostile:
        h = Hostile(topic, type_name)
        made.append(h)
        return h

    yield make
    for h in made:
        h.close()


def recorded_statuses(bag: Path, name: str) -> list[Any]:
    """Every `/diagnostics` status `name` in the bag (the recorder's complete record of what
    the node reported: the counters do not depend on this participant's own reception)."""
    files = sorted(bag.glob("*.mcap")) if bag.is_dir() else [bag]
    return [st for f in files for m in read_ros2_messages(str(f), topics=["/diagnostics"])
            for st in m.ros_msg.status if st.name == name]


def seen_counts(r: Run) -> dict[str, Any]:
    """What the test's participant received, per topic, and the newest /clock: for the
    message of an assertion about what it should have seen."""
    counts: dict[str, Any] = {t: len(v) for t, v in r.seen.samples.items()}
    if r.seen.of("clock"):
        counts["newest_clock_s"] = sec(newest_clock(r.seen.of("clock")))
    return counts


def newest_clock(r_seen: list[tuple[int, Any]]) -> Any:
    return max((c.clock for _, c in r_seen), key=sec)


def test_hostile_merge_risk_with_threshold_one(tmp_path: Path, hostile: Any) -> None:
    """From State 2 on, a foreign publisher sends /risk/merge saying threshold 1.0 (so
    posteriors of 0.9 read as "safe") at 50 Hz for 3 s, stamped one step ahead of the clock
    so that the planner pairs it. The planner decides at its own threshold: it refuses that
    risk (ERROR), and merges only on the risk node's own posteriors saying safe."""
    foreign = hostile("rt/risk/merge", "riskmerge_msgs/MergeRisk")
    mr, side_t = dds.TYPES["riskmerge_msgs/MergeRisk"], dds.TYPES["riskmerge_msgs/SideRisk"]
    Time, Header = dds.TYPES["builtin_interfaces/Time"], dds.TYPES["std_msgs/Header"]

    def side(k: int) -> Any:
        return side_t(side=k, vehicle_seen=True, track_id=0, gap_m=5.0, av_speed_mps=20.0,
                      av_accel_mps2=0.0, other_speed_mps=20.0, other_accel_mps2=0.0,
                      remaining_distance_m=50.0, speed_dif_mps=0.0, prior=0.9, lik_risky=0.9,
                      lik_safe=0.1, posterior=0.9, posterior_rule=0, ttc_s=1.0,
                      ttc_finite=True, ttc_threshold_s=3.0, conflict=True)

    clocks: list[tuple[int, Any]] = []

    def feed(ctx: dict[str, Any]) -> None:
        try:
            send_for_3_s()
        except BaseException as e:  # reported by the test (a thread's exception is lost)
            ctx["marks"]["hostile_error"] = repr(e)
        ctx["marks"]["hostile_end"] = time.time_ns()

    def send_for_3_s() -> None:
        # The planner, the recorder and this process's listener (at most 2 s).
        t_match = time.monotonic() + 2.0
        while foreign.matched() < 3 and time.monotonic() < t_match:
            time.sleep(0.01)
        t_end = time.monotonic() + 3.0
        while time.monotonic() < t_end:
            if clocks:
                now = sec(clocks[-1][1].clock) + 0.02
                stamp = Time(sec=int(now), nanosec=int(round((now % 1) * 1e9)) % 1_000_000_000)
                foreign.send(mr(header=Header(stamp=stamp, frame_id="base_link"),
                                lead=side(0), lag=side(1), threshold=1.0, safe_to_merge=True,
                                risk_status=False, cycle=0))
            time.sleep(0.02)

    def hook(topic: str, s: Any, ctx: dict[str, Any]) -> None:
        if topic == "clock":
            clocks.append((0, s))
        if "hostile_start" not in ctx["marks"] and in_state_2(topic, s):
            ctx["marks"]["hostile_start"] = time.time_ns()
            threading.Thread(target=feed, args=(ctx,), daemon=True).start()

    r = run_suite(tmp_path, hooks=[hook])
    assert "hostile_start" in r.marks, ("the planner was never seen in State 2", seen_counts(r))
    assert foreign.sent > 50, (foreign.sent, r.marks.get("hostile_error"))
    assert_safe_end(r)
    begin = r.marks["hostile_start"]
    raised, cleared = assert_raised_and_cleared(r, "planner: inputs",
                                                "differs from the planner's", begin)
    # Every maneuver start: the risk node's own newest posterior before it said safe.
    genuine = [(t, m) for t, m in r.seen.received("risk/merge") if m.threshold != 1.0]
    starts = [(t, e) for t, e in r.seen.received("planner/events")
              if e.event == EV["EVENT_MANEUVER_START"]]
    for t, e in starts:
        k = sec(e.header.stamp)
        before = [m for tm, m in genuine if tm <= t and sec(m.header.stamp) <= k + 1e-9]
        assert before, f"maneuver start at {k:.2f} s with no genuine posterior before it"
        newest = max(before, key=lambda m: sec(m.header.stamp))
        assert newest.safe_to_merge, (k, newest.lead.posterior, newest.lag.posterior)
    assert_no_maneuver_on_late_data(r)


def test_one_far_future_stamp_on_surroundings(tmp_path: Path, hostile: Any) -> None:
    """One /perception/surroundings stamped 1000 s ahead, from a foreign publisher, 2 s into
    the run: every reader rejects it at the boundary (counted as `future`), none latches on
    it, and the run goes on to its merge."""
    foreign = hostile("rt/perception/surroundings", "riskmerge_msgs/Surroundings")
    Time, Header = dds.TYPES["builtin_interfaces/Time"], dds.TYPES["std_msgs/Header"]

    def hook(topic: str, s: Any, ctx: dict[str, Any]) -> None:
        if topic != "perception/surroundings" or "future" in ctx["marks"]:
            return
        # risk_assessment, planner, controller, recorder and this process's listener.
        if sec(s.header.stamp) < WARM_UP_S + 2.0 or foreign.matched() < 5:
            return
        ctx["marks"]["future"] = time.time_ns()
        far = Header(stamp=Time(sec=s.header.stamp.sec + 1000, nanosec=s.header.stamp.nanosec),
                     frame_id=s.header.frame_id)
        foreign.send(dataclasses.replace(s, header=far))

    r = run_suite(tmp_path, hooks=[hook])
    assert "future" in r.marks, (seen_counts(r), foreign.sent)
    assert_safe_end(r)
    assert_no_maneuver_on_late_data(r)
    # Counted by every reader, as each reported it (recorded /diagnostics).
    for node in ("risk_assessment", "planner", "controller"):
        counted = [int(values(st).get("future", "0"))
                   for st in recorded_statuses(r.bags[0], f"{node}: inputs")]
        assert counted and max(counted) >= 1, (node, counted[-3:])
    # Nothing stamped in the far future came out of any node.
    for topic in ("risk/merge", "planner/state", "control/command"):
        far = [m for _, m in r.seen.of(topic) if m.header.stamp.sec > WARM_UP_S + 600]
        assert not far, (topic, far[:1])


def test_one_far_future_clock(tmp_path: Path, hostile: Any) -> None:
    """A /clock 1000 s ahead from a foreign publisher, 2 s into a sensors-mode run, sent
    three times 0.2 s apart (each spike alone: ten genuine samples lie between two, and
    perception reads /clock best effort in real time, so a single sample may be lost on the
    way): no node's clock follows a spike (it is held back until a second sample would
    confirm it, and the genuine next one discards it), perception runs no cycle on it, and
    the run goes on to its merge."""
    foreign = hostile("rt/clock", "rosgraph_msgs/Clock")
    clock_t, Time = dds.TYPES["rosgraph_msgs/Clock"], dds.TYPES["builtin_interfaces/Time"]
    spikes: list[int] = []

    def hook(topic: str, s: Any, ctx: dict[str, Any]) -> None:
        if topic != "clock" or len(spikes) >= 3 or sec(s.clock) < WARM_UP_S + 2.0:
            return
        if spikes and time.monotonic_ns() - spikes[-1] < 200_000_000:
            return
        # perception (its cycle's /clock reader and its node clock's), risk_assessment,
        # planner, controller, recorder and the listener.
        if foreign.matched() < 7:
            return
        ctx["marks"]["future"] = time.time_ns()
        spikes.append(time.monotonic_ns())
        foreign.send(clock_t(clock=Time(sec=s.clock.sec + 1000, nanosec=s.clock.nanosec)))

    r = run_suite(tmp_path, "--perception", "sensors", hooks=[hook])
    assert "future" in r.marks, (seen_counts(r), foreign.sent)
    assert_safe_end(r)
    assert_no_maneuver_on_late_data(r)
    counted = [int(values(st).get("future", "0"))
               for st in recorded_statuses(r.bags[0], "perception: inputs")]
    assert counted and max(counted) >= 1, counted[-3:]
    for topic in ("perception/surroundings", "risk/merge", "planner/state", "control/command"):
        far = [m for _, m in r.seen.of(topic) if m.header.stamp.sec > WARM_UP_S + 600]
        assert not far, (topic, far[:1])


def test_clock_stopped_for_3_s(tmp_path: Path) -> None:
    """sim_bridge's /clock goes through a fault_injector that drops every /clock sample of
    sim time [23 s, 26 s) (the window judged by the relayed time): for 3 s of real time no
    node's clock moves while sim_bridge runs on. The nodes must not act on inputs their
    clock cannot place: no maneuver starts during the stop or on data from it, the planner
    raises its inputs ERROR and clears it once the clock is back, and the run ends safe."""
    start, end = WARM_UP_S + 3.0, WARM_UP_S + 6.0
    r = run_suite(tmp_path, "--node-args", "sim_bridge", "-r /clock:=/faults/clock",
                  *freeze_or_delay("/clock", "rosgraph_msgs/msg/Clock", "drop", start, end,
                                   drop_probability=1.0, window_clock="input",
                                   use_sim_time="false"))
    assert_safe_end(r)
    # The fault was real, as this participant saw it: one gap of about 3 s in the /clock
    # receipts, the sim time jumping by as much across it.
    got = sorted(r.seen.received("clock"), key=lambda x: x[0])
    gaps = [(got[i][0], got[i + 1][0], sec(got[i][1].clock), sec(got[i + 1][1].clock))
            for i in range(len(got) - 1) if got[i + 1][0] - got[i][0] > 1_000_000_000]
    assert len(gaps) == 1, [(b - a) / 1e9 for a, b, _, _ in gaps]
    stop_ns, resume_ns, before, after = gaps[0]
    assert 2.7 <= (resume_ns - stop_ns) / 1e9 <= 3.5 and after - before >= 2.9, gaps
    # No maneuver starts while the clock stood still (received from the stop to a freshness
    # bound after it resumed), nor on data that was late when it started.
    starts = [t for t, e in r.seen.received("planner/events")
              if e.event == EV["EVENT_MANEUVER_START"]]
    during = [t for t in starts
              if stop_ns < t <= resume_ns + int((FRESH_S + SLACK_S) * 1e9)]
    assert not during, [(t - stop_ns) / 1e9 for t in during]
    assert_no_maneuver_on_late_data(r)
    # The planner saw its inputs go unjudgeable within a second of the stop, and recovered.
    raised, cleared = assert_raised_and_cleared(r, "planner: inputs", "", stop_ns)
    assert raised - stop_ns <= 1_000_000_000, (raised - stop_ns) / 1e9
    # Why: inputs stamped ahead of the stopped clock, or none accepted for too long.
    why = [s.message for t, s in statuses(r, "planner: inputs") if t == raised]
    assert any("in the future" in m or "none for" in m for m in why), why
    assert cleared > resume_ns, "cleared before the clock was back"
    # sim_bridge (whose time ran on) held the AV in lane once the commands, stamped by the
    # stopped clocks, were older than its command_timeout_s (1 s): about 2 s of 50 Hz steps.
    assert r.summary["held_steps"] >= 25, r.summary["held_steps"]
    assert_bag_valid(r.bags[0])
