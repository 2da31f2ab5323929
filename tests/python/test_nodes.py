"""The node suite over DDS (nodes/suite, launch-scripts/): every node its own process.

- lockstep: the run's summary (METHOD §9 metrics, steps, planner end state, event count) is
  identical to the in-process runner's (`riskmerge run`, which calls `riskmerge_run::run_one`)
  for the same seed, with perception from the simulated sensors (merge.sh's default: the
  perception node in the loop, the same sensor-noise seed) and from ground truth; no process
  is left behind;
- interoperability: a Cyclone DDS participant (PyPI `cyclonedds`, IDL types built from the
  .msg files by test_dds_interop.MsgTypes) reads `rt/risk/merge` and
  `rt/perception/surroundings` of a real-time run; every posterior is recomputed here from
  the Surroundings of the same stamp with scipy (METHOD §1-4, coefficients read from
  config/risk_assessment.param.yaml) and must equal the risk node's; `ddsls -a` lists every
  node's topics with the ROS 2 type names.

Needs `cargo build --workspace --bins` (RISKMERGE_BIN_DIR = its
target/debug).
"""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import pytest
import yaml
from scipy import stats

import test_dds_interop as dds  # .msg -> IDL types, loopback Cyclone config, helpers

REPO = dds.REPO
BIN_DIR = dds.BIN_DIR
DOMAIN_ID = 200 + os.getpid() % 30
MERGE = REPO / "launch-scripts" / "merge.sh"
NODES = ["sim_bridge", "risk_assessment", "planner", "controller"]


def env() -> dict[str, str]:
    e = dict(os.environ)
    e["ROS_DOMAIN_ID"] = str(DOMAIN_ID)
    e["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    e["RISKMERGE_BIN_DIR"] = str(BIN_DIR)
    e.pop("ROS_LOCALHOST_ONLY", None)
    e.pop("ROS_STATIC_PEERS", None)
    return e


@pytest.fixture(autouse=True)
def binaries():
    missing = [n for n in NODES if not (BIN_DIR / n).is_file()]
    if missing:
        pytest.fail(f"missing {missing} in {BIN_DIR}: cargo build --workspace --bins")


def alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return True


def summary_of(stdout: str) -> dict[str, Any]:
    lines = [ln for ln in stdout.splitlines() if ln.startswith("summary: ")]
    assert lines, stdout
    return json.loads(lines[-1][len("summary: "):])


def log_dir_of(stdout: str) -> Path:
    lines = [ln for ln in stdout.splitlines() if ln.startswith("logs: ")]
    assert lines, stdout
    return Path(lines[-1][len("logs: "):])


def in_process(condition: str, strategy: str, seed: int,
               perception: str = "ground-truth") -> dict[str, Any]:
    """The in-process run of the merge (`riskmerge run`), 20 s warm-up, 40 s run."""
    args = [str(BIN_DIR / "riskmerge"), "run", "--scenario", "merge",
            "--condition", condition, "--strategy", strategy, "--seed", str(seed),
            "--perception", perception, "--sensor-seed", "1",  # merge.sh's default
            "--warm-up", "20", "--duration", "40"]
    p = subprocess.run(args, env=env(), capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout.strip().splitlines()[-1])


@pytest.mark.parametrize("condition,strategy,seed,perception", [
    # merge.sh's default: perception from the simulated sensors (its own node)...
    ("near-congested", "risk", 3, "sensors"),
    ("congested", "gap85", 5, "sensors"),
    # ... and the exact surroundings of the experiments.
    ("near-congested", "risk", 3, "ground-truth"),
])
def test_lockstep_suite_equals_in_process_runner(condition: str, strategy: str, seed: int,
                                                 perception: str):
    args = [] if perception == "sensors" else ["--perception", perception]
    p = subprocess.run([str(MERGE), "--no-build", "--no-record", "--clock", "lockstep",
                        "--warm-up", "20", "--duration", "40", "--seed", str(seed),
                        "--condition", condition, "--strategy", strategy, *args],
                       env=env(), capture_output=True, text=True, timeout=600,
                       start_new_session=True)
    assert p.returncode == 0, p.stdout + p.stderr
    dds_run = summary_of(p.stdout)
    ref = in_process(condition, strategy, seed, perception)
    # The planner acted (prepare/maneuver events) and the run got somewhere.
    assert ref["events"] >= 1 and ref["steps"] > 100, ref
    assert ref["run"]["condition"] == condition and ref["run"]["strategy"] == strategy
    for key in ["run", "outcome", "steps", "sim_time_s", "final_state", "events",
                "margin_samples", "lag_samples"]:
        assert dds_run[key] == ref[key], (key, dds_run[key], ref[key])
    assert dds_run["clock_mode"] == "lockstep"
    # (missed_steps counts real-time deadlines only: always 0 in lockstep, not asserted.)
    # No command refused and no node silent on /diagnostics during the run.
    assert dds_run["rejected_commands"] == 0 and dds_run["silent_nodes"] == [], dds_run
    # Every node process is gone once the script returned.
    logs = log_dir_of(p.stdout)
    pids = [(int(ln.split()[0]), ln.split()[1]) for ln in (logs / "pids").read_text().splitlines()]
    assert sorted(n for _, n in pids) == sorted(
        NODES + (["perception"] if perception == "sensors" else []))
    assert not [n for pid, n in pids if alive(pid)]


# ---------------------------------------------------------------------------------------------
# Independent merge-risk computation (METHOD §1-4)
# ---------------------------------------------------------------------------------------------

def shipped_params(file: str, node: str) -> dict[str, Any]:
    """The `ros__parameters` of `node` in the shipped config/<file>."""
    return yaml.safe_load((REPO / "config" / file).read_text())[node]["ros__parameters"]


RISK_CFG = yaml.safe_load((REPO / "config" / "risk_assessment.param.yaml").read_text())[
    "risk_assessment"]["ros__parameters"]


def logistic(z: float) -> float:
    return 1.0 / (1.0 + math.exp(-z))


def cdf(d: dict[str, Any], x: float) -> float:
    fam = d["family"]
    if fam == "uniform":
        return float(stats.uniform(loc=d["min"], scale=d["max"] - d["min"]).cdf(x))
    if fam == "weibull":
        return float(stats.weibull_min(d["shape"], scale=d["scale"]).cdf(x))
    if fam == "gamma":
        return float(stats.gamma(d["shape"], scale=1.0 / d["rate"]).cdf(x))
    raise ValueError(fam)


def expected_side(side: str, s: Any) -> tuple[float, float, float, float]:
    """(prior, lik_risky, lik_safe, posterior) of one side from a Surroundings sample."""
    m = RISK_CFG["merge"][side]
    v, a = s.ego_speed_mps, s.ego_accel_mps2
    rem = s.remaining_distance_m if s.remaining_distance_valid else 0.0
    o = s.lead if side == "lead" else s.lag
    if not o.present:
        return (None, None, None, 0.0)  # type: ignore[return-value]
    if side == "lead":
        z = (m["intercept"] + m["acce_merge"] * a + m["remaining_distance"] * rem
             + m["speed_lead"] * o.speed_mps + m["acce_lead"] * o.accel_mps2
             + m["gap_lead"] * o.gap_m)
    else:
        z = (m["intercept"] + m["speed_merge"] * v + m["acce_merge"] * a
             + m["acce_lag"] * o.accel_mps2 + m["remaining_distance"] * rem
             + m["speed_dif"] * (o.speed_mps - v) + m["gap_lag"] * o.gap_m)
    prior = logistic(z)
    lk = RISK_CFG["likelihood"]
    dg = lk["delta_gap"]
    lr = cdf(lk[side]["risky"], o.gap_m + dg) - cdf(lk[side]["risky"], o.gap_m - dg)
    ls = cdf(lk[side]["safe"], o.gap_m + dg) - cdf(lk[side]["safe"], o.gap_m - dg)
    if lr == 0.0 and ls == 0.0:
        post = 1.0 if o.gap_m < 0 else prior
    else:
        post = prior * lr / (prior * lr + (1.0 - prior) * ls)
    return prior, lr, ls, post


def close(a: float, b: float, tol: float = 1e-9) -> bool:
    return abs(a - b) <= tol * max(1.0, abs(b))


def stamp_key(h: Any) -> int:
    return h.stamp.sec * 1_000_000_000 + h.stamp.nanosec


def late_and_missing(t_clock: dict[int, int], t_cmd: dict[int, int]) -> tuple[list[int], list[int]]:
    """The stamps (ns) of real-time control misses, from DDS source timestamps (ns) per
    stamp: step k's `/control/command` must be written before sim_bridge writes step k+1
    (`/clock` t_{k+1}); a later one is late, none is missing (sim_bridge then holds the
    previous command one more step)."""
    ks = sorted(t_clock)
    late = [k for k, n in zip(ks, ks[1:]) if k in t_cmd and t_cmd[k] >= t_clock[n]]
    missing = [k for k in ks[:-1] if k not in t_cmd]
    return late, missing


def control_deadlines(t_clock: dict[int, int], t_cmd: dict[int, int]) -> dict[str, Any]:
    """Counts of the real-time control misses ([`late_and_missing`])."""
    late, missing = late_and_missing(t_clock, t_cmd)
    return {"steps": max(0, len(t_clock) - 1), "late": len(late), "missing": len(missing),
            "missed": len(late) + len(missing),
            "first_missed_s": [k * 1e-9 for k in sorted(late + missing)[:5]]}


def test_cyclone_reads_risk_merge_of_a_realtime_run_and_ddsls_lists_topics():
    from cyclonedds.core import Policy, Qos
    from cyclonedds.sub import DataReader
    from cyclonedds.topic import Topic
    from cyclonedds.util import duration
    from cyclonedds.domain import DomainParticipant

    qos = Qos(Policy.Reliability.Reliable(duration(milliseconds=100)), Policy.Durability.Volatile,
              Policy.History.KeepLast(1000), dds.XCDR1)
    dp = DomainParticipant(DOMAIN_ID)
    risk_r = DataReader(dp, Topic(dp, "rt/risk/merge", dds.TYPES["riskmerge_msgs/MergeRisk"]), qos=qos)
    sur_r = DataReader(dp, Topic(dp, "rt/perception/surroundings",
                                 dds.TYPES["riskmerge_msgs/Surroundings"]), qos=qos)
    clock_r = DataReader(dp, Topic(dp, "rt/clock", dds.TYPES["rosgraph_msgs/Clock"]), qos=qos)
    cmd_r = DataReader(dp, Topic(dp, "rt/control/command",
                                 dds.TYPES["ackermann_msgs/AckermannDriveStamped"]), qos=qos)
    t_clock: dict[int, int] = {}
    t_cmd: dict[int, int] = {}

    def stamp_times() -> None:
        for c in clock_r.take(N=500):
            if hasattr(c, "clock"):
                t_clock.setdefault(c.clock.sec * 1_000_000_000 + c.clock.nanosec,
                                   c.sample_info.source_timestamp)
        for c in cmd_r.take(N=500):
            if hasattr(c, "header"):
                t_cmd.setdefault(stamp_key(c.header), c.sample_info.source_timestamp)

    suite = subprocess.Popen([str(MERGE), "--no-build", "--no-record", "--clock", "realtime",
                              "--warm-up", "20", "--duration", "15", "--seed", "3"],
                             env=env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                             start_new_session=True)
    try:
        wanted = {
            "rt/perception/surroundings": "riskmerge_msgs::msg::dds_::Surroundings_",
            "rt/risk/merge": "riskmerge_msgs::msg::dds_::MergeRisk_",
            "rt/risk/lane_change": "riskmerge_msgs::msg::dds_::LaneChangeRisk_",
            "rt/planner/state": "riskmerge_msgs::msg::dds_::PlannerState_",
            "rt/planner/events": "riskmerge_msgs::msg::dds_::ManeuverEvent_",
            "rt/control/command": "ackermann_msgs::msg::dds_::AckermannDriveStamped_",
            "rt/sim/ground_truth": "riskmerge_msgs::msg::dds_::TrafficState_",
            "rt/clock": "rosgraph_msgs::msg::dds_::Clock_",
            "rt/diagnostics": "diagnostic_msgs::msg::dds_::DiagnosticArray_",
            "rt/rosout": "rcl_interfaces::msg::dds_::Log_",
        }
        ddsls = Path(sys.executable).with_name("ddsls")
        seen: dict[str, set[str]] = {}
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            res = subprocess.run([str(ddsls), "-i", str(DOMAIN_ID), "-a", "-j", "-r", "3"],
                                 env=env(), capture_output=True, text=True, timeout=30)
            assert res.returncode == 0, res.stderr
            for topic, types in dds.publications(res.stdout).items():
                seen.setdefault(topic, set()).update(types)
            if all(t in seen.get(k, set()) for k, t in wanted.items()):
                break
        for topic, typ in wanted.items():
            assert typ in seen.get(topic, set()), (topic, seen.get(topic))
        risks: list = []
        surs: list = []
        deadline = time.monotonic() + 120
        while suite.poll() is None and time.monotonic() < deadline:
            risks.extend(risk_r.take(N=500))
            surs.extend(sur_r.take(N=500))
            stamp_times()
            time.sleep(0.01)
        risks.extend(risk_r.take(N=5000))
        surs.extend(sur_r.take(N=5000))
        stamp_times()
        out, err = suite.communicate(timeout=60)
        assert suite.returncode == 0, out + err
    finally:
        if suite.poll() is None:
            os.killpg(suite.pid, signal.SIGINT)
            suite.communicate(timeout=30)
    summary = summary_of(out)
    assert summary["clock_mode"] == "realtime"
    # The 50 Hz loop ran and the controller answered it. How many deadlines a run misses
    # depends on the machine's load, so it is a benchmark figure (tests/python/bench_nodes.py
    # --realtime-s 60), not asserted here; this only checks the counts are there and the
    # controller closed the loop on (nearly) every step, counted from the DDS timestamps.
    assert isinstance(summary["missed_steps"], int) and summary["missed_steps"] >= 0, summary
    control = control_deadlines(t_clock, t_cmd)
    assert control["steps"] >= 0.9 * summary["steps"], (control, summary["steps"])
    assert control["missed"] <= 0.1 * control["steps"], control
    # Writers leaving show up as invalid samples (no data): skip them.
    risks = [r for r in risks if hasattr(r, "header")]
    surs = [s for s in surs if hasattr(s, "header")]
    by_stamp = {stamp_key(s.header): s for s in surs}
    assert len(risks) > 100, len(risks)
    checked = 0
    for r in risks:
        s = by_stamp.get(stamp_key(r.header))
        if s is None:
            continue
        for side, sr in (("lead", r.lead), ("lag", r.lag)):
            prior, lr, ls, post = expected_side(side, s)
            o = s.lead if side == "lead" else s.lag
            assert sr.vehicle_seen == o.present
            assert close(sr.posterior, post), (side, sr, s)
            if o.present:
                assert close(sr.prior, prior) and close(sr.lik_risky, lr, 1e-7)
                assert close(sr.lik_safe, ls, 1e-7)
                assert sr.gap_m == o.gap_m and sr.other_speed_mps == o.speed_mps
        assert r.safe_to_merge == (r.lead.posterior < r.threshold and r.lag.posterior < r.threshold)
        checked += 1
    assert checked > 100, checked


def msg_constants(package: str, name: str) -> dict[str, int]:
    """The integer constants of a .msg file (`uint8 NAME=value`), read from the file."""
    out = {}
    for raw in dds.msg_path(package, name).read_text().splitlines():
        line = raw.split("#", 1)[0].strip()
        if "=" in line:
            decl, value = line.split("=", 1)
            out[decl.split()[-1]] = int(value)
    return out


def ttc(gap: float, v: float, a: float) -> float:
    """METHOD §1, written independently: the smallest positive root of ½·a·t² + V·t − D = 0
    (D = gap, V = closing speed, a = closing acceleration); 0 on overlap, ∞ if never."""
    if gap <= 0.0:
        return 0.0
    if abs(a) < 1e-9:
        return gap / v if v > 0.0 else math.inf
    disc = v * v + 2.0 * a * gap
    if disc < 0.0:
        return math.inf
    roots = [(-v + sgn * math.sqrt(disc)) / a for sgn in (1.0, -1.0)]
    pos = [t for t in roots if t > 0.0]
    return min(pos) if pos else math.inf


def test_planner_publishes_the_lane_change_risk_it_acts_on():
    """Lockstep lane change (seed 1 changes lanes within seconds): `/risk/lane_change` comes
    from the planner (the numbers its lane-change stage decided on) on its optimisation
    cycles; its TTCs and risk status equal a hand computation from the Surroundings of the
    same stamp, and the cycle in which the planner starts the maneuver is the one whose
    message says DECISION_START_MANEUVER."""
    from cyclonedds.core import Policy, Qos
    from cyclonedds.domain import DomainParticipant
    from cyclonedds.sub import DataReader
    from cyclonedds.topic import Topic
    from cyclonedds.util import duration

    qos = Qos(Policy.Reliability.Reliable(duration(milliseconds=100)), Policy.Durability.Volatile,
              Policy.History.KeepAll, dds.XCDR1)
    dp = DomainParticipant(DOMAIN_ID)
    lcr = DataReader(dp, Topic(dp, "rt/risk/lane_change", dds.TYPES["riskmerge_msgs/LaneChangeRisk"]),
                     qos=qos)
    sur = DataReader(dp, Topic(dp, "rt/perception/surroundings",
                               dds.TYPES["riskmerge_msgs/Surroundings"]), qos=qos)
    evs = DataReader(dp, Topic(dp, "rt/planner/events", dds.TYPES["riskmerge_msgs/ManeuverEvent"]),
                     qos=qos)
    script = REPO / "launch-scripts" / "lane_change.sh"
    suite = subprocess.Popen([str(script), "--no-build", "--no-record", "--clock", "lockstep",
                              "--warm-up", "20", "--duration", "30", "--seed", "1"],
                             env=env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                             start_new_session=True)
    got: dict[str, list] = {"lcr": [], "sur": [], "evs": []}
    try:
        deadline = time.monotonic() + 240
        while suite.poll() is None and time.monotonic() < deadline:
            for k, r in (("lcr", lcr), ("sur", sur), ("evs", evs)):
                got[k].extend(m for m in r.take(N=1000) if hasattr(m, "header"))
            time.sleep(0.01)
        out, err = suite.communicate(timeout=60)
        for k, r in (("lcr", lcr), ("sur", sur), ("evs", evs)):
            got[k].extend(m for m in r.take(N=100000) if hasattr(m, "header"))
    finally:
        if suite.poll() is None:
            os.killpg(suite.pid, signal.SIGINT)
            suite.communicate(timeout=30)
    assert suite.returncode == 0, out + err
    assert summary_of(out)["final_state"] == 13, out  # lane change done
    lc = msg_constants("riskmerge_msgs", "LaneChangeRisk")
    ev = msg_constants("riskmerge_msgs", "ManeuverEvent")
    by_stamp = {stamp_key(s.header): s for s in got["sur"]}
    msgs = sorted(got["lcr"], key=lambda m: stamp_key(m.header))
    assert msgs, "no /risk/lane_change message"
    # One message per optimisation cycle (1 s apart) while selecting a gap / maneuvering.
    stamps = [stamp_key(m.header) for m in msgs]
    assert len(set(stamps)) == len(stamps)
    for a, b in zip(stamps, stamps[1:]):
        assert (b - a) % 1_000_000_000 == 0 or b - a < 1_000_000_000, (a, b)
    checked = 0
    for m in msgs:
        s = by_stamp[stamp_key(m.header)]
        v, a = s.ego_speed_mps, s.ego_accel_mps2
        ahead = [ttc(o.gap_m, v - o.speed_mps, a - o.accel_mps2) for o in (s.lead, s.front) if o.present]
        behind = [ttc(o.gap_m, o.speed_mps - v, o.accel_mps2 - a) for o in (s.lag, s.following)
                  if o.present]
        assert m.risk_status == any(t <= m.ttc_threshold_s for t in ahead + behind)
        # A gap-selection cycle (also the one that starts the maneuver) reports the TTCs of
        # the downstream gap unless the upstream one was chosen.
        if m.decision != lc["DECISION_MANEUVER"] and m.selected_gap != lc["GAP_UPSTREAM"]:
            lead = ttc(s.lead.gap_m, v - s.lead.speed_mps, a - s.lead.accel_mps2) if s.lead.present else math.inf
            lag = ttc(s.lag.gap_m, s.lag.speed_mps - v, s.lag.accel_mps2 - a) if s.lag.present else math.inf
            assert m.ttc_lead_finite == math.isfinite(lead) and m.ttc_lag_finite == math.isfinite(lag)
            if math.isfinite(lead):
                assert close(m.ttc_lead_s, lead, 1e-9), (m.ttc_lead_s, lead)
            if math.isfinite(lag):
                assert close(m.ttc_lag_s, lag, 1e-9), (m.ttc_lag_s, lag)
            checked += 1
    assert checked >= 1
    starts = [stamp_key(e.header) for e in got["evs"] if e.event == ev["EVENT_MANEUVER_START"]]
    assert len(starts) == 1, starts
    decided = [stamp_key(m.header) for m in msgs if m.decision == lc["DECISION_START_MANEUVER"]]
    assert decided == starts
    assert any(m.stage == lc["STAGE_MANEUVERING"] for m in msgs if stamp_key(m.header) >= starts[0])


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_interrupted_launch_leaves_no_process_behind(sig: int, tmp_path: Path):
    script = REPO / "launch-scripts" / "lane_change.sh"
    p = subprocess.Popen([str(script), "--no-build", "--no-record", "--clock", "realtime",
                          "--warm-up", "20", "--seed", "3", "--log-dir", str(tmp_path)],
                         env=env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         start_new_session=True)
    try:
        deadline = time.monotonic() + 60
        # Wait until every node runs (sim_bridge logs once it has started).
        while time.monotonic() < deadline and p.poll() is None:
            log = tmp_path / "sim_bridge.log"
            if log.exists() and "waiting for the other nodes" in log.read_text():
                break
            time.sleep(0.1)
        time.sleep(1.0)
        assert p.poll() is None, p.communicate()
        p.send_signal(sig)
        _out, err = p.communicate(timeout=30)
    finally:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGKILL)
            p.communicate(timeout=10)
    assert p.returncode == 130, err
    pids = [(int(ln.split()[0]), ln.split()[1]) for ln in (tmp_path / "pids").read_text().splitlines()]
    # lane_change.sh's default perception: the perception node on the simulated sensors.
    assert sorted(n for _, n in pids) == sorted(NODES + ["perception"])
    assert not [n for pid, n in pids if alive(pid)]
