"""DDS interoperability of the Rust nodes (riskmerge_ros over ros2-client/RustDDS) with
Eclipse Cyclone DDS, the way a ROS 2 node using rmw_cyclonedds_cpp sees them.

The IDL types are built here, in Python, straight from the .msg files in msgs/ (an
implementation independent of the Rust code generator): struct `pkg::msg::dds_::Type_`, fields
in .msg order, XCDR1 (`use_cdrv0_representation`), topics `rt/<name>`.

Run (after `cargo build -p riskmerge_ros --bins`):
    RISKMERGE_BIN_DIR=<target>/debug .venv/bin/python -m pytest tests/python/test_dds_interop.py

Every process started here is killed at the end, also when a test fails.
"""

from __future__ import annotations

import atexit
import json
import keyword
import math
import os
import re
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any, Callable

import pytest
from cyclonedds.core import Policy, Qos
from cyclonedds.domain import DomainParticipant
from cyclonedds.idl import IdlStruct, make_idl_struct
from cyclonedds.idl import types as t
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from cyclonedds.util import duration

REPO = Path(__file__).resolve().parents[2]
BIN_DIR = Path(os.environ.get("RISKMERGE_BIN_DIR", REPO / "target" / "debug"))
DEMO = BIN_DIR / "riskmerge_ros_demo"
DOMAIN_ID = 100 + os.getpid() % 100

# ---------------------------------------------------------------------------------------------
# .msg -> Cyclone IDL types
# ---------------------------------------------------------------------------------------------

PRIMITIVES: dict[str, Any] = {
    "bool": bool,
    "byte": t.uint8,
    "char": t.uint8,
    "int8": t.int8,
    "uint8": t.uint8,
    "int16": t.int16,
    "uint16": t.uint16,
    "int32": t.int32,
    "uint32": t.uint32,
    "int64": t.int64,
    "uint64": t.uint64,
    "float32": t.float32,
    "float64": t.float64,
    "string": str,
}
CONSTANT = re.compile(r"^\s*\S+\s+[A-Za-z_][A-Za-z0-9_]*\s*=")
FIELD_TYPE = re.compile(r"^(?P<base>[A-Za-z0-9_/]+(<=\d+)?)(\[(?P<arr><=)?(?P<n>\d*)\])?$")


def msg_path(package: str, name: str) -> Path:
    if package == "riskmerge_msgs":
        return REPO / "msgs" / "msg" / f"{name}.msg"
    return REPO / "msgs" / "std" / package / "msg" / f"{name}.msg"


class MsgTypes:
    """Loads .msg files on demand and builds one IdlStruct class per type."""

    def __init__(self) -> None:
        self.cache: dict[str, type[IdlStruct]] = {}

    def __getitem__(self, full: str) -> type[IdlStruct]:
        package, name = full.split("/msg/") if "/msg/" in full else full.split("/")
        key = f"{package}/msg/{name}"
        if key not in self.cache:
            self.cache[key] = self._build(package, name)
        return self.cache[key]

    def _field_type(self, package: str, token: str) -> Any:
        m = FIELD_TYPE.match(token)
        if not m:
            raise ValueError(f"cannot parse field type {token!r} in {package}")
        base = m.group("base")
        if base.startswith("string<="):
            elem: Any = t.bounded_str[int(base[len("string<="):])]
        elif base in PRIMITIVES:
            elem = PRIMITIVES[base]
        elif base == "wstring" or base.startswith("wstring<="):
            raise ValueError("wstring is not used by riskmerge_msgs")
        elif "/" in base:
            elem = self[base]
        elif base == "Header":
            elem = self["std_msgs/Header"]
        else:
            elem = self[f"{package}/{base}"]
        if m.group(3) is None:
            return elem
        n = m.group("n")
        if m.group("arr"):
            return t.sequence[elem, int(n)]
        if n:
            return t.array[elem, int(n)]
        return t.sequence[elem]

    def _build(self, package: str, name: str) -> type[IdlStruct]:
        path = msg_path(package, name)
        fields: dict[str, Any] = {}
        for raw in path.read_text().splitlines():
            if CONSTANT.match(raw):
                continue
            line = raw.split("#", 1)[0].strip()
            if not line:
                continue
            parts = line.split()
            fname = parts[1] + "_" if keyword.iskeyword(parts[1]) else parts[1]
            fields[fname] = self._field_type(package, parts[0])
        if not fields:
            fields["structure_needs_at_least_one_member"] = t.uint8
        return make_idl_struct(f"{package}_{name}", f"{package}::msg::dds_::{name}_", fields)


TYPES = MsgTypes()
Time = TYPES["builtin_interfaces/Time"]
Header = TYPES["std_msgs/Header"]
Clock = TYPES["rosgraph_msgs/Clock"]
DiagnosticArray = TYPES["diagnostic_msgs/DiagnosticArray"]
Log = TYPES["rcl_interfaces/Log"]
MergeRisk = TYPES["riskmerge_msgs/MergeRisk"]
SideRisk = TYPES["riskmerge_msgs/SideRisk"]

# ---------------------------------------------------------------------------------------------
# Expected values of the Rust talker (crates/ros/src/bin/riskmerge_ros_demo/main.rs docs)
# ---------------------------------------------------------------------------------------------


def cycle_time(k: int) -> Any:
    """1000 s + k * 0.1 s as builtin_interfaces/Time."""
    total_ns = 1_000_000_000_000 + k * 100_000_000
    return Time(sec=total_ns // 1_000_000_000, nanosec=total_ns % 1_000_000_000)


def talker_merge_risk(k: int) -> Any:
    lead = SideRisk(side=0, vehicle_seen=True, track_id=10 + k, gap_m=20.0 + 0.5 * k,
                    av_speed_mps=25.0, av_accel_mps2=0.25, other_speed_mps=24.5,
                    other_accel_mps2=-0.125, remaining_distance_m=300.0 - k, speed_dif_mps=-0.5,
                    prior=0.5, lik_risky=0.25, lik_safe=0.75, posterior=0.25, posterior_rule=0,
                    ttc_s=40.0 + k, ttc_finite=True, ttc_threshold_s=3.0, conflict=False)
    lag = SideRisk(side=1, vehicle_seen=(k % 2 == 0), track_id=100 + k, gap_m=-1.5 - 0.25 * k,
                   av_speed_mps=25.0, av_accel_mps2=0.25, other_speed_mps=27.0,
                   other_accel_mps2=0.5, remaining_distance_m=300.0 - k, speed_dif_mps=2.0,
                   prior=0.5, lik_risky=0.0, lik_safe=0.0, posterior=1.0, posterior_rule=1,
                   ttc_s=math.inf, ttc_finite=False, ttc_threshold_s=3.0, conflict=True)
    return MergeRisk(header=Header(stamp=cycle_time(k), frame_id="av"), lead=lead, lag=lag,
                     threshold=0.8, safe_to_merge=(k % 3 == 0), risk_status=(k % 3 != 0), cycle=k)


# ---------------------------------------------------------------------------------------------
# Environment and processes
# ---------------------------------------------------------------------------------------------

CYCLONE_XML = """<?xml version="1.0" encoding="UTF-8"?>
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces><NetworkInterface name="lo"/></Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>30</MaxAutoParticipantIndex>
      <Peers><Peer address="127.0.0.1"/></Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
"""

_cyclone_cfg = Path(tempfile.gettempdir()) / f"riskmerge_cyclonedds_{os.getpid()}.xml"
_cyclone_cfg.write_text(CYCLONE_XML)
atexit.register(_cyclone_cfg.unlink, missing_ok=True)
# The Python participants read CYCLONEDDS_URI when the library creates the domain.
os.environ["CYCLONEDDS_URI"] = f"file://{_cyclone_cfg}"

XCDR1 = Policy.DataRepresentation(use_cdrv0_representation=True)
RELIABLE = Qos(Policy.Reliability.Reliable(duration(milliseconds=100)),
               Policy.Durability.Volatile, Policy.History.KeepLast(10), XCDR1)
BEST_EFFORT = Qos(Policy.Reliability.BestEffort, Policy.Durability.Volatile,
                  Policy.History.KeepLast(1), XCDR1)
ROSOUT = Qos(Policy.Reliability.Reliable(duration(milliseconds=100)),
             Policy.Durability.TransientLocal, Policy.History.KeepLast(1000), XCDR1)


def child_env() -> dict[str, str]:
    env = dict(os.environ)
    env["ROS_DOMAIN_ID"] = str(DOMAIN_ID)
    env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    env.pop("ROS_LOCALHOST_ONLY", None)
    env.pop("ROS_STATIC_PEERS", None)
    return env


class Procs:
    """Started processes, each in its own process group; all killed by `stop_all`."""

    def __init__(self) -> None:
        self.procs: list[subprocess.Popen] = []

    def start(self, args: list[str], **kw: Any) -> subprocess.Popen:
        p = subprocess.Popen(args, env=child_env(), stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True, start_new_session=True, **kw)
        self.procs.append(p)
        return p

    def stop_all(self) -> None:
        for p in self.procs:
            if p.poll() is None:
                try:
                    os.killpg(p.pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
            try:
                p.communicate(timeout=10)
            except subprocess.TimeoutExpired:
                pass


@pytest.fixture
def procs():
    if not DEMO.is_file():
        pytest.fail(f"{DEMO} not found: build it with `cargo build -p riskmerge_ros --bins` "
                    "or set RISKMERGE_BIN_DIR")
    ps = Procs()
    try:
        yield ps
    finally:
        ps.stop_all()


@pytest.fixture(scope="module")
def participant():
    return DomainParticipant(DOMAIN_ID)


def collect(reader: DataReader, until: Callable[[list], bool], timeout_s: float) -> list:
    got: list = []
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline and not until(got):
        got.extend(reader.take(N=100))
        time.sleep(0.02)
    return got


def stop_gracefully(p: subprocess.Popen, sig: int = signal.SIGINT) -> tuple[int, str, str]:
    p.send_signal(sig)
    out, err = p.communicate(timeout=10)
    return p.returncode, out, err


# ---------------------------------------------------------------------------------------------
# Tests
# ---------------------------------------------------------------------------------------------


def test_idl_type_names_are_the_ros2_ones():
    assert MergeRisk.__idl_typename__ == "riskmerge_msgs::msg::dds_::MergeRisk_"
    assert Clock.__idl_typename__ == "rosgraph_msgs::msg::dds_::Clock_"
    assert list(MergeRisk.__annotations__) == ["header", "lead", "lag", "threshold",
                                               "safe_to_merge", "risk_status", "cycle"]


def test_rust_talker_to_cyclone(procs, participant):
    talker = procs.start([str(DEMO), "talk", "--period-ms", "50"])
    risk_r = DataReader(participant, Topic(participant, "rt/risk/merge", MergeRisk), qos=RELIABLE)
    clock_r = DataReader(participant, Topic(participant, "rt/clock", Clock), qos=BEST_EFFORT)
    diag_r = DataReader(participant, Topic(participant, "rt/diagnostics", DiagnosticArray),
                        qos=RELIABLE)
    log_r = DataReader(participant, Topic(participant, "rt/rosout", Log), qos=ROSOUT)

    risks = collect(risk_r, lambda g: len(g) >= 5, 30)
    assert len(risks) >= 5, f"only {len(risks)} /risk/merge samples; talker stderr:\n" + (
        talker.stderr.read() if talker.poll() is not None else "(running)")
    for m in risks:
        assert m == talker_merge_risk(m.cycle), m
    cycles = [m.cycle for m in risks]
    assert cycles == sorted(cycles) and len(set(cycles)) == len(cycles)
    assert math.isinf(risks[0].lag.ttc_s)

    clocks = collect(clock_r, lambda g: len(g) >= 3, 10)
    assert len(clocks) >= 3
    for c in clocks:
        ns = c.clock.sec * 1_000_000_000 + c.clock.nanosec
        k, rem = divmod(ns - 1_000_000_000_000, 100_000_000)
        assert rem == 0 and k >= 0, c

    diags = collect(diag_r, lambda g: len(g) >= 2, 15)
    assert len(diags) >= 2
    for d in diags:
        (status,) = d.status
        assert status.name == "demo_talker: heartbeat"
        assert status.level == 0
        assert status.hardware_id == "demo_talker"
        values = {kv.key: kv.value for kv in status.values}
        assert values["period_ms"] == "50"
        assert status.message == f"cycle {values['cycle']}"
        stamp_ns = d.header.stamp.sec * 1_000_000_000 + d.header.stamp.nanosec
        assert stamp_ns == 1_000_000_000_000 + int(values["cycle"]) * 100_000_000

    logs = collect(log_r, lambda g: any(re.fullmatch(r"demo_talker cycle \d+", x.msg) for x in g),
                   15)
    cycle_logs = [x for x in logs if re.fullmatch(r"demo_talker cycle \d+", x.msg)]
    assert cycle_logs, [x.msg for x in logs]
    assert all(x.level == 20 and x.name == "demo_talker" for x in cycle_logs)
    assert cycle_logs[0].file.endswith("riskmerge_ros_demo/main.rs") and cycle_logs[0].line > 0

    code, _out, err = stop_gracefully(talker)
    assert code == 0, err
    assert "demo_talker stopping after" in err


def test_cyclone_to_rust_listener(procs, participant):
    listener = procs.start([str(DEMO), "listen", "--count", "5", "--timeout-s", "40"])
    risk_w = DataWriter(participant, Topic(participant, "rt/risk/merge", MergeRisk), qos=RELIABLE)
    clock_w = DataWriter(participant, Topic(participant, "rt/clock", Clock), qos=RELIABLE)
    sent: dict[int, Any] = {}
    clock_ns: set[int] = set()
    deadline = time.monotonic() + 40
    i = 0
    while listener.poll() is None and time.monotonic() < deadline:
        ns = 2_000_000_000_000 + i * 500_000_000
        clock_w.write(Clock(clock=Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)))
        clock_ns.add(ns)
        msg = talker_merge_risk(i)
        msg.cycle = 500 + i
        msg.header.frame_id = "from_cyclone"
        msg.lead.gap_m = 12.3456789 + i
        msg.lag.ttc_s = 0.1 * (i + 1)
        msg.lag.ttc_finite = True
        sent[msg.cycle] = msg
        risk_w.write(msg)
        i += 1
        time.sleep(0.1)
    out, err = listener.communicate(timeout=10)
    assert listener.returncode == 0, err
    lines = [json.loads(x) for x in out.splitlines() if x.strip()]
    assert len(lines) == 5, out
    for line in lines:
        assert line["topic"] == "/risk/merge"
        got = line["msg"]
        want = sent[got["cycle"]]
        assert got["header"]["frame_id"] == "from_cyclone"
        assert got["header"]["stamp"] == {"sec": want.header.stamp.sec,
                                          "nanosec": want.header.stamp.nanosec}
        for side in ("lead", "lag"):
            w = getattr(want, side)
            for field, value in got[side].items():
                assert value == getattr(w, field), (side, field, value)
        assert got["threshold"] == want.threshold
        assert got["safe_to_merge"] == want.safe_to_merge
        assert got["risk_status"] == want.risk_status
    assert any(line["sim_time_ns"] in clock_ns for line in lines), \
        [line["sim_time_ns"] for line in lines]


def test_ros_args_remap_topics_and_namespace(procs, participant):
    talker = procs.start([str(DEMO), "talk", "--period-ms", "50", "--ros-args",
                          "-r", "/risk/merge:=/remapped/merge", "-r", "__ns:=/fleet"])
    risk_r = DataReader(participant, Topic(participant, "rt/remapped/merge", MergeRisk),
                        qos=RELIABLE)
    log_r = DataReader(participant, Topic(participant, "rt/rosout", Log), qos=ROSOUT)
    risks = collect(risk_r, lambda g: len(g) >= 2, 30)
    assert len(risks) >= 2
    assert all(m == talker_merge_risk(m.cycle) for m in risks)
    logs = collect(log_r, lambda g: any(x.name == "fleet.demo_talker" for x in g), 15)
    assert any(x.name == "fleet.demo_talker" and x.msg.startswith("demo_talker cycle")
               for x in logs), {x.name for x in logs}
    code, _out, err = stop_gracefully(talker)
    assert code == 0, err


def test_ddsls_lists_rust_topics_with_ros_type_names(procs):
    talker = procs.start([str(DEMO), "talk", "--period-ms", "50"])
    ddsls = Path(sys.executable).with_name("ddsls")
    wanted = {
        "rt/risk/merge": "riskmerge_msgs::msg::dds_::MergeRisk_",
        "rt/clock": "rosgraph_msgs::msg::dds_::Clock_",
        "rt/diagnostics": "diagnostic_msgs::msg::dds_::DiagnosticArray_",
        "rt/rosout": "rcl_interfaces::msg::dds_::Log_",
    }
    seen: dict[str, set[str]] = {}
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline:
        res = subprocess.run([str(ddsls), "-i", str(DOMAIN_ID), "-a", "-j", "-r", "3"],
                             env=child_env(), capture_output=True, text=True, timeout=30)
        assert res.returncode == 0, res.stderr
        seen = publications(res.stdout)
        if all(typ in seen.get(topic, set()) for topic, typ in wanted.items()):
            break
    for topic, typ in wanted.items():
        assert typ in seen.get(topic, set()), (topic, seen)
    assert talker.poll() is None, "talker died"
    code, _out, err = stop_gracefully(talker, signal.SIGTERM)
    assert code == 0, err


def publications(ddsls_json: str) -> dict[str, set[str]]:
    """topic -> type names of the writers in `ddsls -a -j` output (a JSON list of events)."""
    out: dict[str, set[str]] = {}
    for event in json.loads(ddsls_json or "[]"):
        if event.get("type") != "PUBLICATION" or event.get("event") != "new":
            continue
        for w in event.get("value", []):
            out.setdefault(w["topic_name"], set()).add(w["type_name"])
    return out


def test_rust_ping_pong_round_trip(procs):
    """Two Rust processes, one reliable topic each way: every ping answered, latency sane."""
    procs.start([str(DEMO), "pong"])
    ping = procs.start([str(DEMO), "ping", "--count", "500", "--timeout-s", "20"])
    out, err = ping.communicate(timeout=60)
    assert ping.returncode == 0, err
    stats = json.loads(out.strip().splitlines()[-1])
    assert stats["count"] == 500
    assert 0 < stats["p50_us"] <= stats["p99_us"] <= stats["max_us"]
    # Loopback round trip; a generous bound that still catches heartbeat-paced delivery
    # (RustDDS/Cyclone heartbeat periods are ~100 ms).
    assert stats["p99_us"] < 50_000, stats
