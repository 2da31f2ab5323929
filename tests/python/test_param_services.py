"""The nodes' rcl_interfaces parameter services, called from another process the way
`ros2 param list|get|describe|set` does on a Cyclone DDS ROS 2 (RMW_IMPLEMENTATION=
rmw_cyclonedds_cpp): PyPI `cyclonedds` as the client (issue #16 item 7).

The client is built here, independently of the Rust code: the request/reply types from the
upstream .srv files (msgs/std/rcl_interfaces/srv, copied from ros2/rcl_interfaces jazzy) and
the message types they use from the `rosbags` Jazzy type store; DDS type names
`rcl_interfaces::srv::dds_::<Srv>_Request_` / `_Response_`; topics
`rq/<node>/<service>Request` / `rr/<node>/<service>Reply`; each sample prefixed by the
16-byte header rmw_cyclonedds_cpp writes (the client's 64-bit id and the sequence number,
echoed in the reply). XCDR1, reliable, volatile, keep last 10 (ROS 2's service QoS).

Oracles: the values given on the command line here (`-p` with non-default values), the keys of
the shipped config/<node>.param.yaml, the descriptions and ranges in the node's
schema/*.schema.json. A node that does not serve its parameters fails every test (no reply).

Run (after `cargo build -p riskmerge --bins`):
    RISKMERGE_BIN_DIR=<target>/debug .venv/bin/python -m pytest tests/python/test_param_services.py

Domains 10-18 (this file's range); every process started is killed at the end.
"""

from __future__ import annotations

import itertools
import json
import os
import signal
import subprocess
import time
from pathlib import Path
from typing import Any

import pytest
import test_dds_interop as dds
import yaml
from cyclonedds.domain import DomainParticipant
from cyclonedds.idl import IdlStruct, make_idl_struct
from cyclonedds.idl import types as t
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from rosbags.typesys import Stores, get_typestore
from rosbags.typesys.base import Nodetype

REPO = Path(__file__).resolve().parents[2]
BIN_DIR = Path(os.environ.get("RISKMERGE_BIN_DIR", REPO / "target" / "debug"))
DOMAIN_ID = 10 + os.getpid() % 9
SRV_DIR = REPO / "msgs" / "std" / "rcl_interfaces" / "srv"

# rcl_interfaces/msg/ParameterType
NOT_SET, BOOL, INTEGER, DOUBLE, STRING = 0, 1, 2, 3, 4

# Non-default values given with -p (the shipped defaults: merge.threshold 0.5,
# decision_period_s 0.2), and one given by a parameter file.
THRESHOLD = 0.37
TAU = 2.75
DECISION_PERIOD = 0.35
NAMESPACE = "/av7"

# Cyclone on loopback (CYCLONEDDS_URI, set when imported), XCDR1: the interop tests' own.
SERVICE_QOS = dds.RELIABLE  # ROS 2's service QoS: reliable, volatile, keep last 10

# ---------------------------------------------------------------------------------------------
# Types: messages from the rosbags Jazzy store, services from the upstream .srv files
# ---------------------------------------------------------------------------------------------

STORE = get_typestore(Stores.ROS2_JAZZY)
BASE = {
    "bool": bool, "byte": t.uint8, "char": t.uint8, "uint8": t.uint8, "int8": t.int8,
    "uint16": t.uint16, "int16": t.int16, "uint32": t.uint32, "int32": t.int32,
    "uint64": t.uint64, "int64": t.int64, "float32": t.float32, "float64": t.float64,
    "string": str,
}
_msg_cache: dict[str, type[IdlStruct]] = {}


def _node_type(node: tuple) -> Any:
    kind, rest = node
    if kind == Nodetype.BASE:
        return BASE[rest[0]]
    if kind == Nodetype.NAME:
        return msg_type(rest)
    if kind == Nodetype.SEQUENCE:
        elem, bound = rest
        return t.sequence[_node_type(elem), bound] if bound else t.sequence[_node_type(elem)]
    raise ValueError(f"unsupported field node {node}")


def msg_type(full: str) -> type[IdlStruct]:
    """`pkg/msg/Name` as a Cyclone IDL struct, from the rosbags field definitions."""
    if full not in _msg_cache:
        pkg, _, name = full.split("/")
        _consts, fields = STORE.fielddefs[full]
        _msg_cache[full] = make_idl_struct(
            f"{pkg}_{name}", f"{pkg}::msg::dds_::{name}_",
            {fname: _node_type(node) for fname, node in fields})
    return _msg_cache[full]


def _srv_field(token: str) -> Any:
    seq = token.endswith("[]")
    base = token[:-2] if seq else token
    elem = BASE[base] if base in BASE else msg_type(f"rcl_interfaces/msg/{base}")
    return t.sequence[elem] if seq else elem


def srv_types(name: str) -> tuple[type[IdlStruct], type[IdlStruct]]:
    """Request and response of rcl_interfaces/srv/<name>, each with rmw_cyclonedds_cpp's
    header (client id, sequence number) before the fields of the .srv."""
    text = (SRV_DIR / f"{name}.srv").read_text()
    request, response = text.split("\n---\n")
    out = []
    for part, suffix in ((request, "Request"), (response, "Response")):
        fields: dict[str, Any] = {"rmw_client_id": t.uint64, "rmw_sequence": t.int64}
        for raw in part.splitlines():
            line = raw.split("#", 1)[0].strip()
            if not line or "=" in line:  # comment or constant
                continue
            ftype, fname = line.split()[:2]
            fields[fname] = _srv_field(ftype)
        out.append(make_idl_struct(f"{name}_{suffix}", f"rcl_interfaces::srv::dds_::{name}_{suffix}_",
                                   fields))
    return out[0], out[1]


# ---------------------------------------------------------------------------------------------
# The client
# ---------------------------------------------------------------------------------------------

_seq = itertools.count(1)


class ParamClient:
    """The parameter services of one node, called as an rmw_cyclonedds_cpp client does."""

    SERVICES = {
        "list_parameters": "ListParameters",
        "get_parameters": "GetParameters",
        "get_parameter_types": "GetParameterTypes",
        "describe_parameters": "DescribeParameters",
        "set_parameters": "SetParameters",
        "set_parameters_atomically": "SetParametersAtomically",
    }

    def __init__(self, dp: DomainParticipant, node: str) -> None:
        self.node = node
        self.client_id = (os.getpid() << 20) ^ (hash(node) & 0xFFFFF)
        self.ends: dict[str, tuple[Any, DataWriter, DataReader]] = {}
        for service, srv in self.SERVICES.items():
            req_t, resp_t = srv_types(srv)
            base = f"{node.strip('/')}/{service}"
            w = DataWriter(dp, Topic(dp, f"rq/{base}Request", req_t, qos=SERVICE_QOS),
                           qos=SERVICE_QOS)
            r = DataReader(dp, Topic(dp, f"rr/{base}Reply", resp_t, qos=SERVICE_QOS),
                           qos=SERVICE_QOS)
            self.ends[service] = (req_t, w, r)

    def call(self, service: str, timeout_s: float = 40.0, **fields: Any) -> Any:
        """The reply to one request, resent every 0.5 s until it comes (a request written
        before the server's reader is matched is lost, as for any volatile writer)."""
        req_t, w, r = self.ends[service]
        deadline = time.monotonic() + timeout_s
        sent: set[int] = set()
        while time.monotonic() < deadline:
            seq = next(_seq)
            sent.add(seq)
            w.write(req_t(rmw_client_id=self.client_id, rmw_sequence=seq, **fields))
            until = min(deadline, time.monotonic() + 0.5)
            while time.monotonic() < until:
                for reply in r.take(N=20):
                    if reply.rmw_client_id == self.client_id and reply.rmw_sequence in sent:
                        return reply
                time.sleep(0.01)
        raise AssertionError(f"no reply from {self.node}/{service} within {timeout_s} s "
                             "(parameter services not offered?)")


def value_of(v: Any) -> Any:
    return {
        NOT_SET: None, BOOL: v.bool_value, INTEGER: v.integer_value, DOUBLE: v.double_value,
        STRING: v.string_value,
    }.get(v.type, v)


def param_value(ptype: int, x: Any) -> Any:
    pv = msg_type("rcl_interfaces/msg/ParameterValue")
    return pv(type=ptype, bool_value=ptype == BOOL and bool(x),
              integer_value=x if ptype == INTEGER else 0,
              double_value=x if ptype == DOUBLE else 0.0,
              string_value=x if ptype == STRING else "", byte_array_value=[],
              bool_array_value=[], integer_array_value=[], double_array_value=[],
              string_array_value=[])


# ---------------------------------------------------------------------------------------------
# Oracles from the repository's files
# ---------------------------------------------------------------------------------------------


def shipped_keys(node: str) -> set[str]:
    """Every key of config/<node>.param.yaml (the node's generated defaults)."""
    doc = yaml.safe_load((REPO / "config" / f"{node}.param.yaml").read_text())
    out: set[str] = set()

    def walk(prefix: str, d: dict) -> None:
        for k, v in d.items():
            key = f"{prefix}.{k}" if prefix else str(k)
            if isinstance(v, dict):
                walk(key, v)
            else:
                out.add(key)

    walk("", doc[node]["ros__parameters"])
    assert len(out) > 5, out
    return out


def schema_leaf(schema_path: Path, node: str, key: str) -> dict:
    s = json.loads(schema_path.read_text())
    cur = s["definitions"][node]
    for seg in key.split("."):
        cur = cur["properties"][seg]
    return cur


# ---------------------------------------------------------------------------------------------
# Fixtures
# ---------------------------------------------------------------------------------------------


def child_env() -> dict[str, str]:
    env = dict(os.environ)
    env["ROS_DOMAIN_ID"] = str(DOMAIN_ID)
    env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    env.pop("ROS_LOCALHOST_ONLY", None)
    env.pop("ROS_STATIC_PEERS", None)
    return env


@pytest.fixture(scope="module")
def nodes(tmp_path_factory):
    """risk_assessment in the root namespace (a parameter file and -p), planner in /av7."""
    tmp = tmp_path_factory.mktemp("params")
    for exe in ("risk_assessment", "planner"):
        if not (BIN_DIR / exe).is_file():
            pytest.fail(f"{BIN_DIR / exe} not found: cargo build -p riskmerge --bins, "
                        "or set RISKMERGE_BIN_DIR")
    pfile = tmp / "risk.param.yaml"
    pfile.write_text(f"risk_assessment:\n  ros__parameters:\n    merge:\n      tau: {TAU}\n")
    suite = str(REPO / "config" / "suite.param.yaml")
    cmds = [
        [str(BIN_DIR / "risk_assessment"), "--ros-args", "--params-file", suite,
         "--params-file", str(pfile), "-p", f"merge.threshold:={THRESHOLD}"],
        [str(BIN_DIR / "planner"), "--ros-args", "-r", f"__ns:={NAMESPACE}",
         "--params-file", suite, "-p", f"decision_period_s:={DECISION_PERIOD}"],
    ]
    # Logs go to files: a pipe nobody drains would block the node once full.
    procs = []
    for c in cmds:
        log = (tmp / f"{Path(c[0]).name}.log").open("w")
        p = subprocess.Popen(c, env=child_env(), stdout=log, stderr=subprocess.STDOUT,
                             start_new_session=True, cwd=tmp)
        p.log_path = Path(log.name)  # type: ignore[attr-defined]
        procs.append(p)
    try:
        yield procs
    finally:
        for p in procs:
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGINT)
        for p in procs:
            try:
                p.wait(timeout=15)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait(timeout=10)


@pytest.fixture(scope="module")
def dp():
    return DomainParticipant(DOMAIN_ID)


@pytest.fixture(scope="module")
def risk(nodes, dp) -> ParamClient:
    return ParamClient(dp, "/risk_assessment")


@pytest.fixture(scope="module")
def planner(nodes, dp) -> ParamClient:
    return ParamClient(dp, f"{NAMESPACE}/planner")


def alive(procs: list[subprocess.Popen]) -> None:
    for p in procs:
        assert p.poll() is None, \
            f"{p.args[0]} exited {p.returncode}: {p.log_path.read_text()[-3000:]}"


# ---------------------------------------------------------------------------------------------
# Tests
# ---------------------------------------------------------------------------------------------


def test_get_returns_the_loaded_values(nodes, risk):
    names = ["merge.threshold", "merge.tau", "use_sim_time", "suite.clock_mode", "no.such"]
    reply = risk.call("get_parameters", names=names)
    got = [(v.type, value_of(v)) for v in reply.values]
    assert got == [
        (DOUBLE, THRESHOLD),      # -p
        (DOUBLE, TAU),            # the parameter file given here
        (BOOL, True),             # config/suite.param.yaml
        (STRING, "lockstep"),     # the suite default
        (NOT_SET, None),
    ], got
    types = risk.call("get_parameter_types", names=names).types
    assert list(types) == [DOUBLE, DOUBLE, BOOL, STRING, NOT_SET]
    alive(nodes)


def test_list_holds_every_shipped_key_and_only_the_nodes_own(risk):
    reply = risk.call("list_parameters", prefixes=[], depth=0)
    names = set(reply.result.names)
    missing = shipped_keys("risk_assessment") - names
    assert not missing, f"not listed: {sorted(missing)}"
    assert {"use_sim_time", "suite.clock_mode", "suite.rate_hz"} <= names
    # risk_assessment reads no map and nobody else's section.
    assert not [n for n in names if n.startswith("map.")], sorted(names)
    assert "merge" in reply.result.prefixes
    # A prefix lists only what lies under it.
    under = risk.call("list_parameters", prefixes=["merge"], depth=0).result.names
    assert "merge.threshold" in under and all(n.startswith("merge.") for n in under), under


def test_describe_gives_the_schema_description_and_range(risk):
    leaf = schema_leaf(REPO / "nodes/risk_assessment/schema/risk_assessment.schema.json",
                       "risk_assessment", "merge.threshold")
    d, unknown = risk.call("describe_parameters", names=["merge.threshold", "no.such"]).descriptors
    assert d.name == "merge.threshold"
    assert d.type == DOUBLE
    assert d.description == leaf["description"]
    assert d.read_only is True and d.dynamic_typing is False
    if "minimum" in leaf and "maximum" in leaf:
        assert [(r.from_value, r.to_value) for r in d.floating_point_range] == \
            [(leaf["minimum"], leaf["maximum"])]
    else:
        assert list(d.floating_point_range) == []
    assert unknown.type == NOT_SET


def test_set_is_refused_with_the_reason_and_changes_nothing(risk):
    param = msg_type("rcl_interfaces/msg/Parameter")
    want = param(name="merge.threshold", value=param_value(DOUBLE, 0.9))
    results = risk.call("set_parameters", parameters=[want]).results
    assert len(results) == 1 and results[0].successful is False
    reason = results[0].reason
    assert "merge.threshold" in reason and "read-only" in reason, reason
    assert "-p merge.threshold:=0.9" in reason, reason
    atomic = risk.call("set_parameters_atomically", parameters=[want]).result
    assert atomic.successful is False and "read-only" in atomic.reason, atomic.reason
    after = risk.call("get_parameters", names=["merge.threshold"]).values[0]
    assert (after.type, after.double_value) == (DOUBLE, THRESHOLD)


def test_a_namespaced_node_serves_under_its_fully_qualified_name(nodes, planner, dp):
    reply = planner.call("get_parameters", names=["decision_period_s", "use_sim_time"])
    assert [(v.type, value_of(v)) for v in reply.values] == \
        [(DOUBLE, DECISION_PERIOD), (BOOL, True)]
    names = set(planner.call("list_parameters", prefixes=[], depth=0).result.names)
    missing = shipped_keys("planner") - names
    assert not missing, f"not listed: {sorted(missing)}"
    # Nothing answers for the planner outside its namespace.
    with pytest.raises(AssertionError, match="no reply"):
        ParamClient(dp, "/planner").call("get_parameters", timeout_s=3.0,
                                          names=["decision_period_s"])
    alive(nodes)
