"""The node suite over SUMO traffic (issue 8): `launch-scripts/merge.sh --backend sumo`.

- a short lockstep merge, every node its own process, sim_bridge stepping Eclipse SUMO
  (the eclipse-sumo wheel of tests/python/requirements.txt) over TraCI, recorded by the
  recorder: the AV merges into lane 1 with zero collisions; the bag decodes with
  mcap-ros2-support; the realised freeway flow, computed here from the bag's
  /sim/ground_truth (Edie's flow upstream of the ramp, independent of the simulator's own
  detectors), is close to the condition's demand; the `sumo` child
  (its pid from sim_bridge's log) is gone when the script returns;
- the DDS run's summary equals `riskmerge run --backend sumo` over the same SUMO run;
- the `sumo` child also dies when sim_bridge is stopped by SIGTERM (clean shutdown) or
  killed by SIGKILL (no destructor runs: PR_SET_PDEATHSIG).

Needs `cargo build -p riskmerge --bins`
(RISKMERGE_BIN_DIR).
"""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import time
from pathlib import Path

import pytest
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory

import test_dds_interop as dds

REPO = dds.REPO
BIN_DIR = dds.BIN_DIR
MERGE = REPO / "launch-scripts" / "merge.sh"
DOMAIN_ID = 170 + os.getpid() % 25
# Demand of the near-congested merge (METHOD §10; config.rs demand_veh_h_per_lane).
DEMAND_VEH_H_PER_LANE = 2300.0
SUMO_PID = re.compile(r"traffic backend sumo \(process (\d+)\)")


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
    need = ["sim_bridge", "risk_assessment", "planner", "controller", "recorder", "riskmerge"]
    missing = [n for n in need if not (BIN_DIR / n).is_file()]
    if missing:
        pytest.fail(f"missing {missing} in {BIN_DIR}: "
                    "cargo build -p riskmerge --bins")


def alive(pid: int) -> bool:
    """A live process that is not a zombie."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except (FileNotFoundError, ProcessLookupError):
        return False
    return stat.rsplit(")", 1)[1].split()[0] != "Z"


def wait_gone(pid: int, seconds: float = 5.0) -> bool:
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        if not alive(pid):
            return True
        time.sleep(0.05)
    return False


def sumo_pid(log_dir: Path) -> int | None:
    log = log_dir / "sim_bridge.log"
    m = SUMO_PID.search(log.read_text()) if log.is_file() else None
    return int(m.group(1)) if m else None


def decode(path: Path) -> dict[str, list[object]]:
    by_topic: dict[str, list[object]] = {}
    with path.open("rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        assert reader.get_header().profile == "ros2"
        summary = reader.get_summary()
        assert summary is not None and summary.statistics is not None
        for _schema, channel, _message, decoded in reader.iter_decoded_messages():
            by_topic.setdefault(channel.topic, []).append(decoded)
        assert summary.statistics.message_count == sum(len(v) for v in by_topic.values())
    return by_topic


def edie_flow(states: list[object], a: float, b: float) -> tuple[float, float]:
    """Edie's flow of the human vehicles in lanes 1-3 over x in [a, b] (veh/h/lane): the
    distance they travelled inside the region divided by its area (length x time x 3
    lanes). Returns (flow, seconds spanned)."""
    dist = 0.0
    prev: dict[int, float] = {}
    for s in states:
        now = {}
        for v in s.vehicles:
            if v.is_av or not 1 <= v.lane <= 3:
                continue
            now[v.id] = v.x_m
            if v.id in prev:
                dist += max(0.0, min(v.x_m, b) - max(prev[v.id], a))
        prev = now
    t = [s.header.stamp.sec + s.header.stamp.nanosec * 1e-9 for s in states]
    span = t[-1] - t[0]
    return dist / ((b - a) * span * 3.0) * 3600.0, span


def test_merge_over_sumo_traffic_flow_collisions_bag_cleanup(tmp_path: Path):
    logs = tmp_path / "logs"
    p = subprocess.run(
        # Ground truth, as the in-process reference below (and the SUMO experiments) run.
        [str(MERGE), "--no-build", "--backend", "sumo", "--clock", "lockstep",
         "--perception", "ground-truth", "--condition", "near-congested", "--strategy", "risk", "--seed", "2",
         "--warm-up", "60", "--duration", "40", "--timeout", "300",
         "--bag-dir", str(tmp_path), "--bag-name", "sumo_merge", "--bag-form", "file",
         "--log-dir", str(logs)],
        env=env(), capture_output=True, text=True, timeout=360, start_new_session=True)
    assert p.returncode == 0, p.stdout + p.stderr + (logs / "sim_bridge.log").read_text()
    line = [ln for ln in p.stdout.splitlines() if ln.startswith("summary: ")][-1]
    summary = json.loads(line[len("summary: "):])
    pid = sumo_pid(logs)
    assert pid is not None, (logs / "sim_bridge.log").read_text()
    assert not alive(pid), f"sumo {pid} still running after merge.sh returned"
    assert summary["backend"] == "sumo"
    # Lockstep over DDS = the in-process runner on the same SUMO run (one monitor code path).
    ref = subprocess.run(
        [str(BIN_DIR / "riskmerge"), "run", "--scenario", "merge",
         "--condition", "near-congested", "--strategy", "risk", "--seed", "2",
         "--warm-up", "60", "--duration", "40", "--backend", "sumo"],
        env=env(), capture_output=True, text=True, timeout=300)
    assert ref.returncode == 0, ref.stderr
    ref = json.loads(ref.stdout.strip().splitlines()[-1])
    assert ref["backend"] == "sumo"
    for key in ["run", "outcome", "steps", "sim_time_s", "final_state", "events"]:
        assert summary[key] == ref[key], (key, summary[key], ref[key])
    run = summary["run"]
    assert run["collisions"] == 0, summary
    assert run["completed"], summary
    # The bag: every message decodes; the ground truth is one TrafficState per step.
    bag = tmp_path / "sumo_merge.mcap"
    topics = decode(bag)
    # One TrafficState per step (a lockstep resend repeats a step's messages). The recorder
    # is outside the lockstep handshake: at ~1000 steps per wall second on a loaded machine
    # it may miss a few samples once the writer's history (nodes/suite topics.rs
    # PIPELINE_DEPTH) has moved on, so a small loss is tolerated and reported, not hidden.
    by_step = {}
    for s in topics["/sim/ground_truth"]:
        by_step.setdefault(s.step, s)
    steps = summary["steps"] + 1
    assert set(by_step) <= set(range(steps)) and {0, steps - 1} <= set(by_step)
    lost = steps - len(by_step)
    print(f"/sim/ground_truth: {len(by_step)} of {steps} steps recorded")
    assert lost <= 0.02 * steps, f"the bag lost {lost} of {steps} ground-truth steps"
    states = [by_step[k] for k in sorted(by_step)]
    for t in ["/risk/merge", "/planner/state", "/control/command", "/perception/surroundings"]:
        assert len(topics.get(t, [])) >= 0.98 * steps, t
    # The AV ends in lane 1 and never overlapped a human vehicle's footprint there.
    av = [next(v for v in s.vehicles if v.is_av) for s in states]
    assert av[0].lane == 0 and av[-1].lane == 1
    assert len({v.id for s in states for v in s.vehicles if not v.is_av}) > 60
    # Realised flow from the bag against the demand, upstream of the ramp (x = 50-450 m;
    # SUMO's Krauss drivers realise 0.84-0.98 of the demand, see docs/experiments).
    flow, span = edie_flow(states, 50.0, 450.0)
    ratio = flow / DEMAND_VEH_H_PER_LANE
    print(f"SUMO flow from the bag over {span:.1f} s: {flow:.0f} veh/h/lane "
          f"({ratio:.2f} of demand)")
    assert 0.8 <= ratio <= 1.15, (flow, span)


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGKILL])
def test_sumo_dies_with_sim_bridge(tmp_path: Path, sig: signal.Signals):
    logs = tmp_path / "logs"
    proc = subprocess.Popen(
        [str(MERGE), "--no-build", "--no-record", "--backend", "sumo", "--warm-up", "30",
         "--clock", "realtime", "--duration", "600", "--timeout", "120",
         "--log-dir", str(logs)],
        env=env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        start_new_session=True)
    try:
        end = time.monotonic() + 60
        pid = None
        while pid is None and time.monotonic() < end and proc.poll() is None:
            time.sleep(0.1)
            pid = sumo_pid(logs)
        assert pid is not None and alive(pid), proc.poll()
        bridge = next(int(ln.split()[0]) for ln in (logs / "pids").read_text().splitlines()
                      if ln.split()[1] == "sim_bridge")
        time.sleep(1.0)  # into the stepping loop (real time: the run lasts > 10 s)
        assert alive(bridge), (logs / "sim_bridge.log").read_text()
        os.kill(bridge, sig)
        assert wait_gone(pid), f"sumo {pid} survived {sig.name} of sim_bridge"
        proc.wait(timeout=30)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGINT)
            proc.wait(timeout=30)
