"""Bad input at the node boundary over DDS (issue 7): a Cyclone DDS participant feeds the
running `risk_assessment`, `planner` and `controller` processes (real-time mode) a stream
of `/perception/surroundings` in which good messages alternate with hostile ones:

- NaN and infinite values, gaps of 1e9 m, speeds of -50 m/s, an empty frame id, a stamp
  going backwards, 100,000 stale-stream names;
- samples that are not a `Surroundings` at all (another struct under the same type name, so
  the bytes do not decode: malformed CDR).

It asserts that every process stays up, no command is non-finite, a command answering a
hostile message is the hold command (straight wheels, comfortable braking), no posterior is
published for a hostile message while every good one gets its posterior, and the nodes'
`/diagnostics` count the rejected and malformed samples. Needs `cargo build --workspace
--bins`.
"""

from __future__ import annotations

import dataclasses
import math
import os
import signal
import subprocess
import time
import typing
from pathlib import Path
from typing import Any

import pytest
from cyclonedds.core import Policy, Qos
from cyclonedds.domain import DomainParticipant
from cyclonedds.idl import make_idl_struct
from cyclonedds.idl import types as t
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from cyclonedds.util import duration

import test_dds_interop as dds
import test_nodes as suite

REPO = dds.REPO
BIN = dds.BIN_DIR
CFG = REPO / "config"
SAFE_DECEL = suite.shipped_params("controller.param.yaml", "controller")["fail_safe"]["safe_decel_mps2"]


def default_of(cls: Any) -> Any:
    """An instance of an IDL struct class with every field zero / empty."""
    hints = typing.get_type_hints(cls, include_extras=True)
    values = {}
    for f in dataclasses.fields(cls):
        values[f.name] = zero(hints[f.name])
    return cls(**values)


def zero(ty: Any) -> Any:
    if dataclasses.is_dataclass(ty):
        return default_of(ty)
    origin = typing.get_origin(ty)
    if origin is typing.Annotated:
        base, meta = typing.get_args(ty)[0], typing.get_args(ty)[1]
        if typing.get_origin(base) in (typing.Sequence, list, tuple) or \
                "sequence" in repr(meta) or "array" in repr(meta):
            if "array" in repr(meta):
                return [zero(typing.get_args(base)[0])] * meta.length
            return []
        return zero(base)
    if ty is bool:
        return False
    if ty is int:
        return 0
    if ty is float:
        return 0.0
    if ty is str:
        return ""
    raise TypeError(f"no zero for {ty!r}")


def stamp(k: int) -> Any:
    ns = 500_000_000_000 + k * 20_000_000  # 500 s + k · 20 ms
    return dds.Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


def good(k: int) -> Any:
    s = default_of(dds.TYPES["riskmerge_msgs/Surroundings"])
    s.header = dds.Header(stamp=stamp(k), frame_id="base_link")
    s.ego_speed_mps, s.lane_index = 25.0, 0
    s.cross_track_error_m, s.remaining_distance_valid, s.remaining_distance_m = 0.1, True, 90.0
    s.lead.present, s.lead.gap_m, s.lead.speed_mps, s.lead.length_m = True, 20.0, 24.0, 4.8
    s.lead.relative_position.x, s.lead.relative_position.y = 24.9, 3.7
    s.lag.present, s.lag.gap_m, s.lag.speed_mps, s.lag.length_m = True, 30.0, 26.0, 4.8
    s.lag.relative_position.x, s.lag.relative_position.y = -34.9, 3.7
    return s


def hostile(k: int, kind: str) -> Any:
    s = good(k)
    if kind == "nan_gap":
        s.lead.gap_m = math.nan
    elif kind == "inf_speed":
        s.ego_speed_mps = math.inf
    elif kind == "huge_gap":
        s.lag.gap_m = 1e9
    elif kind == "negative_speed":
        s.lead.speed_mps = -50.0
    elif kind == "empty_frame":
        s.header.frame_id = ""
    elif kind == "many_stale":
        s.stale_sensors = [f"s{i}" for i in range(100_000)]
    else:
        raise ValueError(kind)
    return s


HOSTILE = ["nan_gap", "inf_speed", "huge_gap", "negative_speed", "empty_frame", "many_stale"]
# A different struct under Surroundings' type name: its bytes are not a Surroundings.
Garbage = make_idl_struct("Garbage", "riskmerge_msgs::msg::dds_::Surroundings_",
                          {"data": t.sequence[t.uint8]})


def node_cmd(name: str) -> list[str]:
    """Each node reads only its own file, the shared suite file and the scenario's map."""
    args = [str(BIN / name), "--ros-args", "--params-file", str(CFG / "suite.param.yaml"),
            "-p", "suite.clock_mode:=realtime", "-p", "use_sim_time:=false",
            "--params-file", str(CFG / "map" / "merge.param.yaml")]
    args += ["--params-file", str(CFG / f"{name}.param.yaml")]
    return args


def stamp_ns(h: Any) -> int:
    return h.stamp.sec * 1_000_000_000 + h.stamp.nanosec


def test_hostile_surroundings_are_rejected_and_nothing_non_finite_comes_out(tmp_path: Path):
    names = ["risk_assessment", "planner", "controller"]
    missing = [n for n in names if not (BIN / n).is_file()]
    if missing:
        pytest.fail(f"missing {missing} in {BIN}: cargo build --workspace --bins")
    qos = Qos(Policy.Reliability.Reliable(duration(milliseconds=500)),
              Policy.Durability.Volatile, Policy.History.KeepLast(2000), dds.XCDR1)
    dp = DomainParticipant(suite.DOMAIN_ID)
    sur_t = Topic(dp, "rt/perception/surroundings", dds.TYPES["riskmerge_msgs/Surroundings"])
    writer = DataWriter(dp, sur_t, qos=qos)
    garbage_dp = DomainParticipant(suite.DOMAIN_ID)
    garbage_w = DataWriter(garbage_dp, Topic(garbage_dp, "rt/perception/surroundings", Garbage),
                           qos=qos)
    readers = {
        "risk": DataReader(dp, Topic(dp, "rt/risk/merge", dds.TYPES["riskmerge_msgs/MergeRisk"]),
                           qos=qos),
        "command": DataReader(dp, Topic(dp, "rt/control/command",
                                        dds.TYPES["ackermann_msgs/AckermannDriveStamped"]), qos=qos),
        "diagnostics": DataReader(dp, Topic(dp, "rt/diagnostics",
                                            dds.TYPES["diagnostic_msgs/DiagnosticArray"]), qos=qos),
    }
    got: dict[str, list[Any]] = {k: [] for k in readers}

    def drain() -> None:
        for k, r in readers.items():
            got[k].extend(s for s in r.take(N=1000)
                          if hasattr(s, "header") or hasattr(s, "status"))

    procs = {n: subprocess.Popen(node_cmd(n), env=suite.env(), stdout=subprocess.DEVNULL,
                                 stderr=open(tmp_path / f"{n}.log", "w"),
                                 start_new_session=True) for n in names}
    try:
        # Every node reads the topic before anything is sent.
        deadline = time.monotonic() + 30
        while len(writer.get_matched_subscriptions()) < 3 and time.monotonic() < deadline:
            time.sleep(0.05)
        assert len(writer.get_matched_subscriptions()) >= 3, "the nodes did not subscribe"
        time.sleep(0.5)
        good_ks, bad_ks = [], []
        k = 0
        for rnd in range(3):
            for kind in HOSTILE:
                writer.write(good(k)); good_ks.append(k); k += 1
                time.sleep(0.02)
                writer.write(hostile(k, kind)); bad_ks.append(k); k += 1
                time.sleep(0.05 if kind == "many_stale" else 0.02)
                garbage_w.write(Garbage(data=list(range(37))))
                time.sleep(0.02)
                drain()
            # A stamp going backwards (older than the last one processed): ignored.
            writer.write(good(k - 5))
            time.sleep(0.02)
        writer.write(good(k)); good_ks.append(k)
        deadline = time.monotonic() + 5
        while time.monotonic() < deadline:
            drain()
            time.sleep(0.05)
        for n, p in procs.items():
            assert p.poll() is None, f"{n} died: {(tmp_path / f'{n}.log').read_text()[-2000:]}"
    finally:
        for p in procs.values():
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGINT)
        for p in procs.values():
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
        drain()
    for n, p in procs.items():
        assert p.returncode == 0, f"{n} exited {p.returncode}"
    # Posteriors: one per good message, none for a hostile one.
    k0 = stamp_ns(dds.Header(stamp=stamp(0), frame_id=""))
    risk_ks = {(stamp_ns(r.header) - k0) // 20_000_000 for r in got["risk"]}
    assert set(good_ks) <= risk_ks, sorted(set(good_ks) - risk_ks)
    assert not (set(bad_ks) & risk_ks), sorted(set(bad_ks) & risk_ks)
    # Commands: all finite; a hostile message's is the hold command.
    cmds = {(stamp_ns(c.header) - k0) // 20_000_000: c for c in got["command"]}
    assert cmds, "no command"
    for c in cmds.values():
        d = c.drive
        assert all(math.isfinite(x) for x in (d.acceleration, d.steering_angle, d.speed)), d
    held = [cmds[k] for k in bad_ks if k in cmds]
    assert len(held) >= len(bad_ks) - 2, (len(held), len(bad_ks))
    for c in held:
        assert c.drive.steering_angle == 0.0
        assert abs(c.drive.acceleration + SAFE_DECEL) < 1e-6, c.drive
    # Diagnostics: the counters of the last report of each node.
    last: dict[str, dict[str, str]] = {}
    for a in got["diagnostics"]:
        for st in a.status:
            if st.name.endswith(": inputs"):
                last[st.name.split(":")[0]] = {kv.key: kv.value for kv in st.values}
    for n in names:
        assert n in last, (n, list(last))
        assert int(last[n]["rejected"]) >= len(bad_ks) - 2, (n, last[n])
        assert int(last[n]["malformed"]) >= len(bad_ks) - 2, (n, last[n])
        assert int(last[n]["old"]) >= 1, (n, last[n])
