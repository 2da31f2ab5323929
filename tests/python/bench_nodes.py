"""Benchmarks of the DDS node suite (a script, not a test):

    RISKMERGE_BIN_DIR=<target>/release .venv/bin/python tests/python/bench_nodes.py [--realtime-s 60]

1. lockstep real-time factor of a merge run over the five processes (sim_bridge's summary:
   simulated seconds / wall seconds);
2. real-time mode at 50 Hz for --realtime-s simulated seconds (lane change, which runs to
   its time limit): missed steps (sim_bridge's
   Rate counts every missed deadline);
3. latency of the pipeline `Surroundings` (sim_bridge) -> risk_assessment -> planner ->
   controller -> `/control/command` of the same stamp: difference of the two samples' DDS
   source timestamps (set by the writers at publish time) as a Cyclone DDS participant
   receives them (p50, p99), beside the round trip of riskmerge_ros_demo ping/pong (RustDDS,
   one reliable topic each way) measured in the same run. Cyclone's own `ddsperf` is not
   shipped with the PyPI `cyclonedds` wheel (only `cyclonedds` and `ddsls` in .venv/bin);
   when `ddsperf` is on PATH it is run too.
Prints one JSON object.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import time

import test_dds_interop as dds
import test_nodes as tn


def pct(xs: list[float], q: float) -> float:
    xs = sorted(xs)
    if not xs:
        return float("nan")
    i = max(1, min(len(xs), int(-(-q * len(xs) // 1))))
    return xs[i - 1]


def lockstep() -> dict:
    p = subprocess.run([str(tn.MERGE), "--no-build", "--no-record", "--clock", "lockstep",
                        "--warm-up", "20", "--duration", "60", "--seed", "3"],
                       env=tn.env(), capture_output=True, text=True, timeout=900)
    s = tn.summary_of(p.stdout)
    return {"sim_s": s["sim_time_s"], "wall_s": s["wall_s"], "real_time_factor": s["real_time_factor"]}


def realtime(seconds: float) -> dict:
    from cyclonedds.core import Policy, Qos
    from cyclonedds.domain import DomainParticipant
    from cyclonedds.sub import DataReader
    from cyclonedds.topic import Topic
    from cyclonedds.util import duration

    qos = Qos(Policy.Reliability.Reliable(duration(milliseconds=100)), Policy.Durability.Volatile,
              Policy.History.KeepLast(1000), dds.XCDR1)
    dp = DomainParticipant(tn.DOMAIN_ID)
    sur = DataReader(dp, Topic(dp, "rt/perception/surroundings", dds.TYPES["riskmerge_msgs/Surroundings"]), qos=qos)
    cmd = DataReader(dp, Topic(dp, "rt/control/command", dds.TYPES["ackermann_msgs/AckermannDriveStamped"]), qos=qos)
    # The lane change runs to its time limit (the merge ends 5 s after the maneuver).
    script = tn.REPO / "launch-scripts" / "lane_change.sh"
    suite = subprocess.Popen([str(script), "--no-build", "--no-record", "--clock", "realtime",
                              "--warm-up", "20", "--duration", str(seconds), "--seed", "3"],
                             env=tn.env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    t_sur: dict[int, float] = {}
    t_cmd: dict[int, float] = {}
    while suite.poll() is None:
        for s in sur.take(N=100):
            if not hasattr(s, "header"):
                continue
            t_sur.setdefault(tn.stamp_key(s.header), s.sample_info.source_timestamp)
        for c in cmd.take(N=100):
            if not hasattr(c, "header"):
                continue
            t_cmd.setdefault(tn.stamp_key(c.header), c.sample_info.source_timestamp)
        time.sleep(0.0005)
    out, _ = suite.communicate()
    s = tn.summary_of(out)
    # Source timestamps (ns, the writers' clock: one machine) of the same stamp's samples.
    lat = [(t_cmd[k] - t_sur[k]) * 1e-3 for k in t_cmd if k in t_sur]
    return {"sim_s": s["sim_time_s"], "missed_steps": s["missed_steps"],
            "pipeline_latency_us": {"n": len(lat), "p50": pct(lat, 0.5), "p99": pct(lat, 0.99)}}


def ping_pong() -> dict:
    demo = os.environ.get("RISKMERGE_DEMO_BIN", str(tn.BIN_DIR / "riskmerge_ros_demo"))
    pong = subprocess.Popen([demo, "pong"], env=tn.env())
    try:
        p = subprocess.run([demo, "ping", "--count", "2000", "--timeout-s", "30"], env=tn.env(),
                           capture_output=True, text=True, timeout=120)
        return json.loads(p.stdout.strip().splitlines()[-1])
    finally:
        pong.terminate()
        pong.wait(timeout=10)


def ddsperf() -> dict | str:
    exe = shutil.which("ddsperf")
    if not exe:
        return "ddsperf not available (not in the PyPI cyclonedds wheel)"
    pong = subprocess.Popen([exe, "-D", "15", "pong"])
    try:
        p = subprocess.run([exe, "-D", "12", "ping"], capture_output=True, text=True, timeout=60)
        return {"output_tail": p.stdout.strip().splitlines()[-3:]}
    finally:
        pong.terminate()


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--realtime-s", type=float, default=60.0)
    a = ap.parse_args()
    rt = realtime(a.realtime_s)
    res = {"lockstep": lockstep(), "realtime": rt, "rustdds_ping_pong_rtt_us": ping_pong(),
           "ddsperf": ddsperf()}
    print(json.dumps(res))


if __name__ == "__main__":
    main()
