"""Benchmarks of the DDS node suite (a script, not a test):

    RISKMERGE_BIN_DIR=<target>/debug DDSPERF=<path to ddsperf> \\
        .venv/bin/python tests/python/bench_nodes.py [--realtime-s 60] [--perception sensors]
        [--realtime-perception ground-truth] [--realtime-seed 3]

1. lockstep merge over the five processes (sensors mode: sim_bridge, perception,
   risk_assessment, planner, controller): real-time factor (sim_bridge's summary:
   simulated seconds / wall seconds) and the latency of a sensor message through
   perception -> risk_assessment -> planner -> controller: the wheel-odometry message of
   step k (the last sensor message sim_bridge writes before `/clock` t_k, which starts the
   perception cycle) to the `/control/command` stamped t_k. In lockstep every node waits
   for the inputs of the same stamp, so that command went through all four nodes. Times are
   the DDS source timestamps the writers set at publish time (one machine, one clock) as a
   Cyclone DDS participant receives them; p50, p99, and per hop;
2. real-time mode at 50 Hz for --realtime-s simulated seconds (lane change, which runs to
   its time limit), two honest counts of missed steps:
   - `missed_steps`: sim_bridge's own deadlines missed (its loop overran the 20 ms period);
   - `control`: for every step k, was the `/control/command` stamped t_k written before
     sim_bridge wrote step k+1 (`/clock` t_{k+1})? Late or never-written commands are
     missed control steps (sim_bridge then holds the previous command one more step);
   and the sensor -> command time of the real-time run (there the planner and controller
   pair each input with the newest of their other stream, so it may skip a hop);
3. (see 1.)
4. Cyclone DDS's own `ddsperf` ping-pong latency in the same run (ddsperf reports half the
   round trip, i.e. a one-way latency), at the suite's rate and message size (50 Hz,
   512 bytes) and as fast as possible (12 bytes); the ratio of the lockstep chain p50 (p99)
   to the 50 Hz ddsperf p50 (p99).
   The PyPI `cyclonedds` wheel ships no `ddsperf`; build it from the Cyclone DDS sources
   of the same release (nodes/suite/README.md, "Building ddsperf") and pass its path in `DDSPERF` (else it is
   looked up on PATH; without it the report says so). The round trip of
   riskmerge_ros_demo ping/pong (RustDDS, one reliable topic each way) is measured too.
Prints one JSON object.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import statistics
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


def dist(xs: list[float]) -> dict:
    return {"n": len(xs), "p50": pct(xs, 0.5), "p99": pct(xs, 0.99), "max": max(xs, default=float("nan"))}


def stamp_ns(t) -> int:
    return t.sec * 1_000_000_000 + t.nanosec


TOPICS = {
    "clock": ("rt/clock", "rosgraph_msgs/Clock"),
    "odometry": ("rt/odom", "nav_msgs/Odometry"),
    "surroundings": ("rt/perception/surroundings", "riskmerge_msgs/Surroundings"),
    "risk": ("rt/risk/merge", "riskmerge_msgs/MergeRisk"),
    "state": ("rt/planner/state", "riskmerge_msgs/PlannerState"),
    "command": ("rt/control/command", "ackermann_msgs/AckermannDriveStamped"),
}


def run_collecting(script: str, args: list[str]) -> tuple[dict, dict[str, dict[int, int]]]:
    """Runs a launch script while a Cyclone participant records, per topic and stamp, the
    DDS source timestamp (ns) of the first sample; returns the summary and those times."""
    from cyclonedds.core import Policy, Qos
    from cyclonedds.domain import DomainParticipant
    from cyclonedds.sub import DataReader
    from cyclonedds.topic import Topic
    from cyclonedds.util import duration

    qos = Qos(Policy.Reliability.Reliable(duration(milliseconds=100)), Policy.Durability.Volatile,
              Policy.History.KeepLast(1000), dds.XCDR1)
    dp = DomainParticipant(tn.DOMAIN_ID)
    readers = {k: DataReader(dp, Topic(dp, name, dds.TYPES[typ]), qos=qos)
               for k, (name, typ) in TOPICS.items()}
    times: dict[str, dict[int, int]] = {k: {} for k in TOPICS}
    suite = subprocess.Popen([str(tn.REPO / "launch-scripts" / script), "--no-build",
                              "--no-record", *args],
                             env=tn.env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             text=True)

    def drain() -> None:
        for k, r in readers.items():
            for m in r.take(N=500):
                if not (hasattr(m, "header") or hasattr(m, "clock")):
                    continue  # a writer leaving: no data
                key = stamp_ns(m.clock) if k == "clock" else stamp_ns(m.header.stamp)
                times[k].setdefault(key, m.sample_info.source_timestamp)

    while suite.poll() is None:
        drain()
        time.sleep(0.002)
    drain()
    out, err = suite.communicate()
    assert suite.returncode == 0, out + err
    return tn.summary_of(out), times


def latencies(times: dict[str, dict[int, int]], perception: str) -> dict:
    def us(a: str, b: str) -> list[float]:
        return [(times[b][k] - times[a][k]) * 1e-3 for k in times[b] if k in times[a]]

    first = "odometry" if perception == "sensors" else "surroundings"
    hops = ["odometry", "surroundings", "risk", "state", "command"]
    if perception != "sensors":
        hops = hops[1:]
    return {"pipeline_latency_us": {"from": first, **dist(us(first, "command"))},
            "hops_us": {f"{a}->{b}": dist(us(a, b)) for a, b in zip(hops, hops[1:])}}


def lockstep(perception: str) -> dict:
    """Lockstep merge: real-time factor, and the strict chain latency (each node waits for
    the inputs of the same stamp, so the command of t_k went through all four nodes)."""
    s, times = run_collecting("merge.sh", ["--clock", "lockstep", "--perception", perception,
                                           "--warm-up", "20", "--duration", "60", "--seed", "3"])
    return {"perception": perception, "sim_s": s["sim_time_s"], "wall_s": s["wall_s"],
            "real_time_factor": s["real_time_factor"], "outcome": s["outcome"],
            **latencies(times, perception)}


def steal_s() -> float | None:
    """CPU time stolen from this virtual machine by its host so far, all CPUs (s), from
    /proc/stat (None where there is none)."""
    try:
        fields = open("/proc/stat").readline().split()
        return int(fields[8]) / os.sysconf("SC_CLK_TCK")
    except (OSError, IndexError, ValueError):
        return None


def start_probe(seconds: float) -> list[subprocess.Popen]:
    """The scheduling-jitter probe (crates/ros/examples/jitter_probe.rs), one pinned to each
    CPU (a virtual CPU preempted by its host stalls only what runs on it), at SCHED_FIFO
    13, above every node of the suite (10, sim_bridge 11), when permitted."""
    exe = os.environ.get("RISKMERGE_PROBE_BIN",
                         str(tn.BIN_DIR / "examples" / "jitter_probe"))
    if not os.access(exe, os.X_OK):
        return []
    chrt, taskset = shutil.which("chrt"), shutil.which("taskset")
    rt = bool(chrt) and subprocess.run([chrt, "-f", "13", "true"],
                                       capture_output=True).returncode == 0
    probes = []
    for cpu in sorted(os.sched_getaffinity(0)):
        cmd = [exe, str(seconds)]
        if rt:
            cmd = [chrt, "-f", "13", *cmd]
        if taskset:
            cmd = [taskset, "-c", str(cpu), *cmd]
        probes.append(subprocess.Popen(cmd, stdout=subprocess.PIPE, text=True))
    return probes


def probe_result(probes: list[subprocess.Popen], times: dict, missed: list[int]) -> dict:
    """The probes' figures (worst over the CPUs), and for each missed control step (stamp
    ns) the longest stall a probe saw within 100 ms of that step's deadline (its `/clock`
    write)."""
    if not probes:
        return {"error": "jitter_probe not built (cargo build --release -p riskmerge_ros "
                         "--example jitter_probe) or not found; set RISKMERGE_PROBE_BIN"}
    runs = [json.loads(p.communicate(timeout=120)[0].strip().splitlines()[-1]) for p in probes]
    stalls = [(int(x["wall_ns"]), float(x["ms"])) for r in runs for x in r.pop("stalls")]
    d = {"cpus": len(runs), "seconds": runs[0]["seconds"],
         "wakeups": sum(r["wakeups"] for r in runs),
         "late_p50_us": max(r["late_p50_us"] for r in runs),
         "late_p99_us": max(r["late_p99_us"] for r in runs),
         "late_max_us": max(r["late_max_us"] for r in runs),
         "over_5ms": sum(r["over_5ms"] for r in runs),
         "over_20ms": sum(r["over_20ms"] for r in runs)}
    clock = times["clock"]
    ks = sorted(clock)
    nxt = dict(zip(ks, ks[1:]))
    near = []
    for k in missed:
        deadline = clock.get(nxt.get(k, k), 0)
        close = [ms for w, ms in stalls if abs(w - deadline) < 100_000_000]
        near.append({"step_s": k * 1e-9, "stall_ms": max(close) if close else None})
    d["stalls_over_5ms_ms"] = sorted(round(ms, 1) for _, ms in stalls)
    d["missed_steps_and_stalls"] = near
    return d


def realtime(seconds: float, perception: str, seed: int) -> dict:
    """50 Hz lane change (it runs to its time limit). In real time the planner and the
    controller use the newest input of their second stream, so the sensor -> command time
    here may skip the same-stamp risk / state (the hops show it). The jitter probe runs
    beside it: a machine stall (the virtual CPU preempted by its host) delays every process,
    whatever its priority."""
    probe = start_probe(seconds + 15.0)
    steal0 = steal_s()
    s, times = run_collecting("lane_change.sh", ["--clock", "realtime", "--perception", perception,
                                                 "--warm-up", "20", "--duration", str(seconds),
                                                 "--seed", str(seed)])
    control = tn.control_deadlines(times["clock"], times["command"])
    late, missing = tn.late_and_missing(times["clock"], times["command"])
    missed = sorted(late + missing)
    return {"perception": perception, "sim_s": s["sim_time_s"], "outcome": s["outcome"],
            "missed_steps": s["missed_steps"], "control": control,
            "machine_jitter": guarded(probe_result, probe, times, missed),
            "cpu_steal_s": None if steal0 is None else round((steal_s() or 0.0) - steal0, 3),
            **latencies(times, perception)}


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


LINE = re.compile(r"size (?P<size>\d+) mean (?P<mean>[\d.]+)us min [\d.]+us 50% (?P<p50>[\d.]+)us "
                  r"90% [\d.]+us 99% (?P<p99>[\d.]+)us max (?P<max>[\d.]+)us cnt (?P<cnt>\d+)")


def ddsperf_exe() -> str | None:
    exe = os.environ.get("DDSPERF") or shutil.which("ddsperf")
    return exe if exe and os.access(exe, os.X_OK) else None


def ddsperf_run(exe: str, ping: list[str], seconds: int) -> dict:
    """One ddsperf ping/pong pair on the suite's domain and loopback configuration. The
    per-second report lines give each interval's median and 99th percentile: the summary
    is the median of the interval medians and the largest interval p99 (the first
    interval, with discovery, is dropped)."""
    dom = ["-i", str(tn.DOMAIN_ID)]
    pong = subprocess.Popen([exe, *dom, "-D", str(seconds + 3), "pong"], env=tn.env(),
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        p = subprocess.run([exe, *dom, "-D", str(seconds), "ping", *ping], env=tn.env(),
                           capture_output=True, text=True, timeout=seconds + 30)
    finally:
        pong.terminate()
        pong.wait(timeout=10)
    rows = [m.groupdict() for m in map(LINE.search, p.stdout.splitlines()) if m][1:]
    if not rows:
        return {"error": f"no latency lines in ddsperf output: {p.stdout[-500:]} {p.stderr[-500:]}"}
    return {"args": ping, "size_bytes": int(rows[0]["size"]), "intervals": len(rows),
            "samples": sum(int(r["cnt"]) for r in rows),
            "p50_us": statistics.median(float(r["p50"]) for r in rows),
            "p99_us": max(float(r["p99"]) for r in rows)}


def ddsperf() -> dict:
    exe = ddsperf_exe()
    if not exe:
        return {"error": "ddsperf not found: set DDSPERF (nodes/suite/README.md, Building ddsperf); the PyPI "
                         "cyclonedds wheel does not ship it"}
    return {"exe": exe,
            "suite_rate": ddsperf_run(exe, ["50Hz", "size", "512"], 10),
            "flat_out": ddsperf_run(exe, ["size", "12"], 5)}


def guarded(f, *args) -> dict:
    """A section's result, or the error that stopped it (the other sections still run)."""
    try:
        return f(*args)
    except Exception as e:  # noqa: BLE001 - reported, not hidden
        return {"error": f"{type(e).__name__}: {e}"}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--realtime-s", type=float, default=60.0)
    ap.add_argument("--perception", choices=["sensors", "ground-truth"], default="sensors",
                    help="lockstep run (five processes with sensors)")
    ap.add_argument("--realtime-perception", choices=["sensors", "ground-truth"],
                    default="ground-truth",
                    help="real-time run (with sensors the lane change starts at once, and the "
                         "MPC's lane change leaves the road with the real-time command delay)")
    ap.add_argument("--realtime-seed", type=int, default=3)
    a = ap.parse_args()
    rt = guarded(realtime, a.realtime_s, a.realtime_perception, a.realtime_seed)
    perf = guarded(ddsperf)
    res = {"realtime": rt, "lockstep": guarded(lockstep, a.perception), "ddsperf": perf,
           "rustdds_ping_pong_rtt_us": guarded(ping_pong)}
    ref = perf.get("suite_rate", {}).get("p50_us")
    lat = res["lockstep"].get("pipeline_latency_us")
    if ref and lat:
        res["ratio_pipeline_p50_to_ddsperf_p50"] = lat["p50"] / ref
        res["ratio_pipeline_p99_to_ddsperf_p99"] = lat["p99"] / perf["suite_rate"]["p99_us"]
    print(json.dumps(res))


if __name__ == "__main__":
    main()
