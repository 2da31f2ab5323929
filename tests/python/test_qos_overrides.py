"""rclcpp's QoS override parameters (issue 16, item 3): `qos_overrides.<topic>.publisher|
subscription.reliability|durability|history|depth`, from a parameter file (nested, as rclcpp
users write them) or `-p`, change the endpoints a node creates.

The node under test is a `fault_injector` relaying what this test writes (a suite node, loading
its parameters as every node does). Oracles independent of it: a Cyclone DDS participant (PyPI
`cyclonedds`) reads the discovery data (DCPSPublication / DCPSSubscription) its endpoints
announce, and a late-joining transient-local reader receives exactly the last `depth` samples
from the writer an override made transient local (the shipped volatile writer gives none). Bad
overrides end the node with status 2 and a message naming the key and its file and line.
"""

from __future__ import annotations

import os
import signal
import subprocess
import time
from pathlib import Path
from typing import Any

import pytest
from cyclonedds.builtin import (BuiltinDataReader, BuiltinTopicDcpsPublication,
                                BuiltinTopicDcpsSubscription)
from cyclonedds.core import Policy, Qos
from cyclonedds.domain import DomainParticipant
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from cyclonedds.util import duration

import test_dds_interop as dds

REPO = Path(__file__).resolve().parents[2]
BIN_DIR = Path(os.environ.get("RISKMERGE_BIN_DIR", REPO / "target" / "debug"))
CFG = REPO / "config"
DOMAIN_ID = 40 + os.getpid() % 20


def env() -> dict[str, str]:
    e = dds.child_env()
    e["ROS_DOMAIN_ID"] = str(DOMAIN_ID)
    return e


def relay(tmp_path: Path, *extra: str, domain: int = DOMAIN_ID) -> subprocess.Popen:
    """A `fault_injector` passing rosgraph_msgs/Clock samples from /qos_test/in to
    /qos_test/out: a suite node (the suite's parameter loading) whose output is whatever
    this test writes."""
    exe = BIN_DIR / "fault_injector"
    if not exe.is_file():
        pytest.fail(f"{exe} not found: run `cargo build --workspace --bins`")
    return subprocess.Popen(
        [str(exe), "--ros-args", "--params-file", str(CFG / "suite.param.yaml"),
         "-p", "input_topic:=/qos_test/in", "-p", "output_topic:=/qos_test/out",
         "-p", "type:=rosgraph_msgs/msg/Clock", "-p", "mode:=pass", *extra],
        env=env() | {"ROS_DOMAIN_ID": str(domain)}, stdout=subprocess.DEVNULL,
        stderr=(tmp_path / "relay.log").open("w"), start_new_session=True)


def stop(p: subprocess.Popen) -> int:
    if p.poll() is None:
        p.send_signal(signal.SIGINT)
        try:
            return p.wait(timeout=10)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
    return p.wait()


def endpoints(dp: DomainParticipant, kind: Any, topic: str, timeout_s: float = 10.0) -> list:
    """The discovered endpoints of `kind` on DDS topic `topic` (waiting for one)."""
    r = BuiltinDataReader(dp, kind)
    got: list = []
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        got.extend(s for s in r.take(N=1000) if getattr(s, "topic_name", None) == topic)
        if got:
            return got
        time.sleep(0.05)
    return got


def reliability(ep: Any) -> str:
    r = ep.qos[Policy.Reliability]
    if r == Policy.Reliability.BestEffort:
        return "best_effort"
    assert isinstance(r, Policy.Reliability.Reliable), r
    return "reliable"


def durability(ep: Any) -> str:
    return {Policy.Durability.Volatile: "volatile",
            Policy.Durability.TransientLocal: "transient_local"}[ep.qos[Policy.Durability]]


RUSTDDS_CACHE_CLEANING_S = 6.0
RELIABLE = Qos(Policy.Reliability.Reliable(duration(milliseconds=100)),
               Policy.Durability.Volatile, Policy.History.KeepLast(50), dds.XCDR1)


def feed_and_join_late(dp: DomainParticipant, n: int) -> list[int]:
    """Writes `n` /clock-typed samples (sec = 1..n) to /qos_test/in, waits until the relay
    has passed them all on (a live reader of /qos_test/out sees the last), then creates a
    transient-local reader of /qos_test/out: the `sec` of what it receives (nothing is
    written any more, so all of it is the relay writer's history)."""
    Clock, Time = dds.TYPES["rosgraph_msgs/Clock"], dds.TYPES["builtin_interfaces/Time"]
    w = DataWriter(dp, Topic(dp, "rt/qos_test/in", Clock), qos=RELIABLE)
    live = DataReader(dp, Topic(dp, "rt/qos_test/out", Clock), qos=RELIABLE)
    deadline = time.monotonic() + 10
    while (w.get_publication_matched_status().current_count < 1
           or live.get_subscription_matched_status().current_count < 1):
        assert time.monotonic() < deadline, "the relay did not match this participant"
        time.sleep(0.05)
    for k in range(1, n + 1):
        w.write(Clock(clock=Time(sec=k, nanosec=0)))
        time.sleep(0.01)
    got: list[int] = []
    while n not in got:
        assert time.monotonic() < deadline + 10, ("the relay passed on", got)
        got.extend(s.clock.sec for s in live.take(N=100) if hasattr(s, "clock"))
        time.sleep(0.02)
    # RustDDS trims a writer's history to its keep-last depth when it cleans its cache, every
    # 6 s (rustdds 0.15 `Writer::cache_cleaning_period`), not at each write: a reader joining
    # sooner gets more than `depth`. Join after one cleaning for sure.
    time.sleep(RUSTDDS_CACHE_CLEANING_S + 1.0)
    late_qos = Qos(Policy.Reliability.Reliable(duration(milliseconds=100)),
                   Policy.Durability.TransientLocal, Policy.History.KeepLast(50), dds.XCDR1)
    late = DataReader(dp, Topic(dp, "rt/qos_test/out", Clock), qos=late_qos)
    history: list[int] = []
    end = time.monotonic() + 2.0
    while time.monotonic() < end:
        history.extend(s.clock.sec for s in late.take(N=100) if hasattr(s, "clock"))
        time.sleep(0.02)
    return history


def test_overrides_from_a_file_and_the_command_line_change_the_endpoints(tmp_path: Path) -> None:
    """The relay's writer made transient local, keep last 3 by a parameter file (nested, as
    rclcpp users write it), its reader best effort by `-p`: Cyclone sees the QoS announced,
    and a late joiner gets exactly the last three samples; /diagnostics stays as shipped."""
    overrides = tmp_path / "qos.param.yaml"
    overrides.write_text(
        "/**:\n"
        "  ros__parameters:\n"
        "    qos_overrides:\n"
        "      /qos_test/out:\n"
        "        publisher:\n"
        "          durability: transient_local\n"
        "          history: keep_last\n"
        "          depth: 3\n")
    dp = DomainParticipant(DOMAIN_ID)
    p = relay(tmp_path, "--params-file", str(overrides),
              "-p", "qos_overrides./qos_test/in.subscription.reliability:=best_effort")
    try:
        [out] = endpoints(dp, BuiltinTopicDcpsPublication, "rt/qos_test/out")
        assert durability(out) == "transient_local", out.qos
        assert reliability(out) == "reliable", out.qos
        [inp] = endpoints(dp, BuiltinTopicDcpsSubscription, "rt/qos_test/in")
        assert reliability(inp) == "best_effort", inp.qos
        assert durability(inp) == "volatile", inp.qos
        diag = endpoints(dp, BuiltinTopicDcpsPublication, "rt/diagnostics")
        assert diag and all(durability(d) == "volatile" and reliability(d) == "reliable"
                            for d in diag), [d.qos for d in diag]
        assert feed_and_join_late(dp, 8) == [6, 7, 8]
    finally:
        rc = stop(p)
    log = (tmp_path / "relay.log").read_text()
    assert rc == 0, log[-2000:]
    assert "qos_overrides./qos_test/out.publisher: reliable, transient local, keep last 3" in log


def test_without_overrides_the_relay_writer_keeps_no_history(tmp_path: Path) -> None:
    """The control of the test above: the shipped writer is volatile and reliable, so the
    same late joiner gets nothing (the override above made the difference)."""
    domain = DOMAIN_ID + 20
    dp = DomainParticipant(domain)
    p = relay(tmp_path, domain=domain)
    try:
        [out] = endpoints(dp, BuiltinTopicDcpsPublication, "rt/qos_test/out")
        assert durability(out) == "volatile", out.qos
        [inp] = endpoints(dp, BuiltinTopicDcpsSubscription, "rt/qos_test/in")
        assert reliability(inp) == "reliable", inp.qos
        assert feed_and_join_late(dp, 8) == []
    finally:
        assert stop(p) == 0


@pytest.mark.parametrize("where,key,value,why", [
    ("-p", "qos_overrides./qos_test/out.publisher.reliability", "sometimes",
     "`sometimes`: expected one of reliable, best_effort"),
    ("file", "qos_overrides./qos_test/out.publisher.depth", "0",
     "depth 0 is out of range"),
    ("-p", "qos_overrides./qos_test/out.publisher.deadline", "5",
     "unsupported QoS policy `deadline`"),
    ("file", "qos_overrides./qos_test/out.writer.depth", "5",
     "`writer`: expected `publisher` or `subscription`"),
])
def test_a_bad_override_stops_the_node_naming_the_key_and_where(
        tmp_path: Path, where: str, key: str, value: str, why: str) -> None:
    if where == "-p":
        extra, origin = ["-p", f"{key}:={value}"], f"-p {key}:={value}"
    else:
        _, topic, endpoint, policy = key.split(".")
        f = tmp_path / "bad.param.yaml"
        f.write_text("/**:\n  ros__parameters:\n    qos_overrides:\n"
                     f"      {topic}:\n        {endpoint}:\n          {policy}: {value}\n")
        extra, origin = ["--params-file", str(f)], f"{f}:6"
    p = relay(tmp_path, *extra)
    rc = p.wait(timeout=20)
    log = (tmp_path / "relay.log").read_text()
    assert rc == 2, log
    assert key in log and origin in log and why in log, log


def test_an_override_of_a_topic_the_node_lacks_is_warned_about(tmp_path: Path) -> None:
    p = relay(tmp_path, "-p", "qos_overrides./risk/merge.publisher.depth:=4")
    time.sleep(2.0)
    assert stop(p) == 0
    log = (tmp_path / "relay.log").read_text()
    assert "qos_overrides./risk/merge.publisher.*: /fault_injector has no such endpoint" in log, log
