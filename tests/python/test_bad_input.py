"""Bad input at the node boundary over DDS (issue 7): a Cyclone DDS participant feeds the
running `risk_assessment`, `planner` and `controller` processes (real-time mode) a stream
of `/perception/surroundings` in which good messages alternate with the cases of
`tests/data/hostile_inputs.json` — the table the in-process runner's test
(`crates/experiment/tests/hostile_inputs.rs`) feeds through the same stages:

- NaN and infinite values, gaps of 1e9 m, speeds of -50 m/s, an empty frame id, 100,000
  stale-stream names, ... (verdict `reject`), and plausible edge cases (verdict `accept`);
- a stamp going backwards, and samples that are not a `Surroundings` at all (another struct
  under the same type name, so the bytes do not decode: malformed CDR).

It asserts that every process stays up, no command is non-finite, a command answering a
rejected message is the hold command (straight wheels, comfortable braking) and the
planner's state for it knows nothing (`current_lane` -1), no posterior is published for a
rejected message while every good or accepted one gets its posterior, and the nodes'
`/diagnostics` count the rejected and malformed samples. The verdicts are the table's,
written by hand. Needs `cargo build --workspace
--bins`.
"""

from __future__ import annotations

import dataclasses
import json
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
TABLE = json.loads((REPO / "tests" / "data" / "hostile_inputs.json").read_text())
CASES = TABLE["cases"]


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


def assign(s: Any, path: str, value: Any) -> None:
    """Sets the field at dotted `path` of message `s` (the table's conventions)."""
    *parents, leaf = path.split(".")
    for p in parents:
        s = getattr(s, p)
    if leaf == "stale_sensors":
        value = [f"{value['prefix']}{i}" for i in range(value["count"])]
    elif isinstance(value, str) and value in ("NaN", "inf", "-inf"):
        value = float(value)
    elif isinstance(value, (int, float)) and not isinstance(value, bool) and \
            isinstance(getattr(s, leaf), float):
        value = float(value)
    setattr(s, leaf, value)


def good(k: int) -> Any:
    s = default_of(dds.TYPES["riskmerge_msgs/Surroundings"])
    for path, value in TABLE["base"].items():
        assign(s, path, value)
    s.header.stamp = stamp(k)
    return s


def case(k: int, c: dict[str, Any]) -> Any:
    s = good(k)
    for path, value in c["set"].items():
        assign(s, path, value)
    return s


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
        "state": DataReader(dp, Topic(dp, "rt/planner/state",
                                      dds.TYPES["riskmerge_msgs/PlannerState"]), qos=qos),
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
        good_ks, bad_ks, ok_ks = [], [], []
        k = 0
        for rnd in range(2):
            for c in CASES:
                writer.write(good(k)); good_ks.append(k); k += 1
                time.sleep(0.02)
                writer.write(case(k, c))
                (bad_ks if c["verdict"] == "reject" else ok_ks).append(k)
                k += 1
                time.sleep(0.05 if "stale_sensors" in c["set"] else 0.02)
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
    assert bad_ks and ok_ks, "the table has both verdicts"
    # Posteriors: one per good or accepted message, none for a rejected one.
    k0 = stamp_ns(dds.Header(stamp=stamp(0), frame_id=""))
    risk_ks = {(stamp_ns(r.header) - k0) // 20_000_000 for r in got["risk"]}
    assert set(good_ks + ok_ks) <= risk_ks, sorted(set(good_ks + ok_ks) - risk_ks)
    assert not (set(bad_ks) & risk_ks), sorted(set(bad_ks) & risk_ks)
    # Planner: a rejected message's cycle runs on nothing known (lane unknown).
    states = {(stamp_ns(p.header) - k0) // 20_000_000: p for p in got["state"]}
    answered = [k for k in bad_ks if k in states]
    assert len(answered) >= len(bad_ks) - 2, sorted(set(bad_ks) - set(states))
    for k in answered:
        assert states[k].current_lane == -1, (k, states[k])
    for k in good_ks:
        if k in states:
            assert states[k].current_lane == TABLE["base"]["lane_index"], (k, states[k])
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
