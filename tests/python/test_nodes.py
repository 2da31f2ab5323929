"""The node suite over DDS (nodes/suite, launch-scripts/): every node its own process.

- lockstep: the run's summary (METHOD §9 metrics, steps, planner end state, event count) is
  identical to the in-process experiment runner's (`sim_bridge --in-process`, which calls
  `riskmerge_experiment::run_one`) for the same seed; no process is left behind;
- interoperability: a Cyclone DDS participant (PyPI `cyclonedds`, IDL types built from the
  .msg files by test_dds_interop.MsgTypes) reads `rt/risk/merge` and
  `rt/perception/surroundings` of a real-time run; every posterior is recomputed here from
  the Surroundings of the same stamp with scipy (METHOD §1-4, coefficients read from
  config/risk_assessment.param.yaml) and must equal the risk node's; `ddsls -a` lists every
  node's topics with the ROS 2 type names.

Needs `cargo build -p riskmerge_nodes --bins` (RISKMERGE_BIN_DIR = its target/debug).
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
        pytest.fail(f"missing {missing} in {BIN_DIR}: cargo build -p riskmerge_nodes --bins")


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


def in_process(condition: str, strategy: str, seed: int) -> dict[str, Any]:
    cfg = REPO / "config"
    args = [str(BIN_DIR / "sim_bridge"), "--in-process", "--ros-args",
            "--params-file", str(cfg / "suite.param.yaml"),
            "--params-file", str(cfg / "sim_bridge.param.yaml"),
            "--params-file", str(cfg / "risk_assessment.param.yaml"),
            "--params-file", str(cfg / "planner.param.yaml"),
            "--params-file", str(cfg / "controller.param.yaml"),
            "-p", f"suite.condition:={condition}", "-p", f"suite.strategy:={strategy}",
            "-p", f"suite.seed:={seed}", "-p", "sim_bridge:warm_up_s:=20",
            "-p", "sim_bridge:max_run_s:=40"]
    p = subprocess.run(args, env=env(), capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout.strip().splitlines()[-1])


@pytest.mark.parametrize("condition,strategy,seed", [("near-congested", "risk", 3),
                                                     ("congested", "gap85", 5)])
def test_lockstep_suite_equals_in_process_runner(condition: str, strategy: str, seed: int):
    p = subprocess.run([str(MERGE), "--no-build", "--no-record", "--clock", "lockstep",
                        "--warm-up", "20", "--duration", "40", "--seed", str(seed),
                        "--condition", condition, "--strategy", strategy],
                       env=env(), capture_output=True, text=True, timeout=600,
                       start_new_session=True)
    assert p.returncode == 0, p.stdout + p.stderr
    dds_run = summary_of(p.stdout)
    ref = in_process(condition, strategy, seed)
    # The planner acted (prepare/maneuver events) and the run got somewhere.
    assert ref["events"] >= 1 and ref["steps"] > 100, ref
    assert ref["run"]["condition"] == condition and ref["run"]["strategy"] == strategy
    for key in ["run", "outcome", "steps", "sim_time_s", "final_state", "events",
                "margin_samples", "lag_samples"]:
        assert dds_run[key] == ref[key], (key, dds_run[key], ref[key])
    assert dds_run["clock_mode"] == "lockstep"
    assert dds_run["missed_steps"] == 0
    # Every node process is gone once the script returned.
    logs = log_dir_of(p.stdout)
    pids = [(int(ln.split()[0]), ln.split()[1]) for ln in (logs / "pids").read_text().splitlines()]
    assert sorted(n for _, n in pids) == sorted(NODES)
    assert not [n for pid, n in pids if alive(pid)]


# ---------------------------------------------------------------------------------------------
# Independent merge-risk computation (METHOD §1-4)
# ---------------------------------------------------------------------------------------------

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
    suite = subprocess.Popen([str(MERGE), "--no-build", "--no-record", "--clock", "realtime",
                              "--warm-up", "20", "--duration", "15", "--seed", "3"],
                             env=env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                             start_new_session=True)
    try:
        wanted = {
            "rt/perception/surroundings": "riskmerge_msgs::msg::dds_::Surroundings_",
            "rt/risk/merge": "riskmerge_msgs::msg::dds_::MergeRisk_",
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
            time.sleep(0.05)
        risks.extend(risk_r.take(N=5000))
        surs.extend(sur_r.take(N=5000))
        out, err = suite.communicate(timeout=60)
        assert suite.returncode == 0, out + err
    finally:
        if suite.poll() is None:
            os.killpg(suite.pid, signal.SIGINT)
            suite.communicate(timeout=30)
    summary = summary_of(out)
    assert summary["clock_mode"] == "realtime"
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
    assert len(pids) == 4
    assert not [n for pid, n in pids if alive(pid)]
