"""`riskmerge topic list | echo | hz` against a running suite (issue #20 item 4).

One real-time suite run (merge.sh, recorder on) on this helper's DDS domain; while it runs:

- `topic list -t` lists the suite's topics with the ROS 2 type names;
- `topic echo` of /risk/merge (the suite's own message), /odom (fixed float64[36] arrays,
  nested messages) and /diagnostics (sequences of messages, a `byte` field, strings): every
  printed document must be, character for character, what `ros2 topic echo` prints for the
  message of the same stamp in the recorded bag. The oracle is independent of the Rust code:
  rosbags decodes the bag, and `message_to_yaml` below is rosidl_runtime_py's
  (`_convert_value`: bytes to text, arrays to lists, truncation at 128), dumped with PyYAML
  exactly as rosidl_runtime_py calls it;
- `topic echo --once` prints one document; `--field` prints a sub-message as YAML and a scalar
  as Python's `str()`, and a field that does not exist is exit 2 naming it;
- `topic hz /clock` reports the suite's configured real-time rate (config/suite.param.yaml
  `suite.rate_hz`), within 10 %: the average is over hundreds of intervals, so only deadlines
  the loaded machine misses move it, and the run's own `missed_steps` is in the message.

Needs `cargo build --workspace --bins` (RISKMERGE_BIN_DIR = its target/debug).
"""

from __future__ import annotations

import array
import difflib
import json
import os
import re
import signal
import subprocess
import sys
import time
from collections import OrderedDict
from pathlib import Path
from typing import Any

import numpy
import pytest
import yaml
from rosbags.highlevel import AnyReader
from rosbags.typesys import Stores, get_typestore

REPO = Path(__file__).resolve().parents[2]
BIN_DIR = Path(os.environ.get("RISKMERGE_BIN_DIR", REPO / "target" / "debug"))
RISKMERGE = BIN_DIR / "riskmerge"
MERGE = REPO / "launch-scripts" / "merge.sh"
# This test's DDS domains (the other tests use 1-18 and 20-229).
DOMAIN_ID = [230, 231, 232, 19][os.getpid() % 4]
NODES = ["sim_bridge", "risk_assessment", "planner", "controller", "recorder", "riskmerge"]


def env() -> dict[str, str]:
    e = dict(os.environ)
    e["ROS_DOMAIN_ID"] = str(DOMAIN_ID)
    e["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    e["RISKMERGE_BIN_DIR"] = str(BIN_DIR)
    e["RUST_LOG"] = "warn"
    e.pop("ROS_LOCALHOST_ONLY", None)
    e.pop("ROS_STATIC_PEERS", None)
    return e


# ---------------------------------------------------------------------------------------------
# The oracle: rosidl_runtime_py.convert.message_to_yaml over rosbags' decoded messages
# ---------------------------------------------------------------------------------------------

class _Dumper(yaml.Dumper):
    """yaml.Dumper with rosidl_runtime_py's OrderedDict representer (a plain mapping)."""


_Dumper.add_representer(
    OrderedDict,
    lambda dumper, data: yaml.nodes.MappingNode(
        "tag:yaml.org,2002:map",
        [(dumper.represent_data(k), dumper.represent_data(v)) for k, v in data.items()]))


def _as_rclpy(value: Any, ftype: Any, store: Any) -> Any:
    """A rosbags field value as rclpy holds it: `byte` as bytes, `char` as str."""
    kind, detail = ftype
    if kind.name == "BASE":
        base = detail[0]
        if base == "byte":
            return bytes([int(value)])
        if base == "char":
            return chr(int(value))
        return value
    if kind.name == "NAME":
        return value  # nested message: converted by _convert_value
    elem, _size = detail
    if elem[0].name == "BASE" and elem[1][0] in ("byte", "char"):
        return [_as_rclpy(v, elem, store) for v in value]
    return value


def _convert_value(value: Any, store: Any, truncate: int | None) -> Any:
    """rosidl_runtime_py.convert._convert_value (no_arr/no_str off)."""
    if isinstance(value, bytes):
        if truncate is not None and len(value) > truncate:
            return "".join(chr(c) for c in value[:truncate]) + "..."
        return "".join(chr(c) for c in value)
    if isinstance(value, str):
        if truncate is not None and len(value) > truncate:
            return value[:truncate] + "..."
        return value
    if isinstance(value, (list, tuple, array.array, numpy.ndarray)):
        if truncate is not None and len(value) > truncate:
            return [_convert_value(v, store, truncate) for v in value[:truncate]] + ["..."]
        return [_convert_value(v, store, truncate) for v in value]
    if isinstance(value, numpy.number):
        return value.item()
    if isinstance(value, (bool, float, int)):
        return value
    return message_to_ordereddict(value, store, truncate)


def message_to_ordereddict(msg: Any, store: Any, truncate: int | None) -> OrderedDict:
    d: OrderedDict = OrderedDict()
    for name, ftype in store.fielddefs[msg.__msgtype__][1]:
        d[name] = _convert_value(_as_rclpy(getattr(msg, name), ftype, store), store, truncate)
    return d


def message_to_yaml(msg: Any, store: Any, truncate: int | None = 128) -> str:
    return yaml.dump(message_to_ordereddict(msg, store, truncate), Dumper=_Dumper,
                     allow_unicode=True, width=sys.maxsize, default_flow_style=False)


def test_oracle_is_rosidl_runtime_py_formatting():
    """The oracle on hand-made values: the PyYAML rules the Rust side must reproduce."""
    store = get_typestore(Stores.ROS2_JAZZY)
    Status = store.types["diagnostic_msgs/msg/DiagnosticStatus"]
    KeyValue = store.types["diagnostic_msgs/msg/KeyValue"]
    s = Status(level=1, name="true", message="a: b", hardware_id="",
               values=[KeyValue(key="k", value="1e-05")])
    assert message_to_yaml(s, store) == (
        "level: \"\\x01\"\nname: 'true'\nmessage: 'a: b'\nhardware_id: ''\nvalues:\n"
        "- key: k\n  value: 1e-05\n")  # PyYAML's float pattern needs a `.`: plain


# ---------------------------------------------------------------------------------------------
# Helpers
# ---------------------------------------------------------------------------------------------

def topic(*args: str, timeout: float = 60) -> subprocess.CompletedProcess:
    return subprocess.run([str(RISKMERGE), "topic", *args], env=env(), capture_output=True,
                          text=True, timeout=timeout)


def documents(stdout: str) -> list[str]:
    """The printed messages: each document's text up to its `---` line."""
    assert stdout.endswith("---\n"), stdout[-300:]
    return [d + "\n" for d in stdout[: -len("---\n")].rstrip("\n").split("\n---\n")] \
        if stdout.strip() else []


def stamp_of(doc: str) -> tuple[int, int]:
    h = yaml.safe_load(doc)["header"]["stamp"]
    return h["sec"], h["nanosec"]


def identity(m: Any) -> tuple:
    """Which message a decoded one is: its stamp (and first diagnostic status name)."""
    status = getattr(m, "status", None)
    return (m.header.stamp.sec, m.header.stamp.nanosec, status[0].name if status else None)


def doc_identity(doc: str) -> tuple:
    d = yaml.safe_load(doc)
    status = d.get("status")
    return (*stamp_of(doc), status[0]["name"] if status else None)


def configured_rate_hz() -> float:
    doc = yaml.safe_load((REPO / "config" / "suite.param.yaml").read_text())
    return float(doc["/**"]["ros__parameters"]["suite"]["rate_hz"])


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """A real-time suite run with the recorder; the tool's outputs collected while it runs."""
    missing = [n for n in NODES if not (BIN_DIR / n).is_file()]
    if missing:
        pytest.fail(f"missing {missing} in {BIN_DIR}: cargo build --workspace --bins")
    bag_dir = tmp_path_factory.mktemp("topic_bag")
    suite = subprocess.Popen([str(MERGE), "--no-build", "--clock", "realtime", "--warm-up", "20",
                              "--duration", "40", "--seed", "5", "--condition", "congested",
                              "--strategy", "gap85", "--bag-dir", str(bag_dir)],
                             env=env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                             start_new_session=True)
    out: dict[str, Any] = {}
    try:
        deadline = time.monotonic() + 90
        want = {"/risk/merge", "/odom", "/diagnostics", "/clock"}
        while time.monotonic() < deadline:
            res = topic("list", "-t", "--spin-time", "2")
            listed = res.stdout
            if all(f"{t} [" in listed for t in want) and suite.poll() is None:
                break
            assert suite.poll() is None, suite.communicate()
        out["list"] = res
        # Every capture at once, while the run goes on (a merge run ends when the AV merged).
        captures = {
            "hz": ["hz", "/clock", "--timeout", "10"],
            "once": ["echo", "/risk/merge", "--once", "--timeout", "20"],
            "field_msg": ["echo", "/odom", "--once", "--field", "pose.pose.position",
                          "--timeout", "20"],
            "field_scalar": ["echo", "/risk/merge", "--once", "--field", "lead.posterior",
                             "--timeout", "20"],
            "field_bad": ["echo", "/risk/merge", "--once", "--field", "lead.nope",
                          "--timeout", "20"],
            "merge": ["echo", "/risk/merge", "--timeout", "6"],
            "odom": ["echo", "odom", "--timeout", "5"],  # relative: the root namespace
            "diagnostics": ["echo", "/diagnostics", "--timeout", "7"],
            # Latched (transient local): published once at start, long before this echo.
            "tf_static": ["echo", "/tf_static", "--once", "--timeout", "20"],
        }
        # And one with no end but Ctrl-C.
        captures["sigint"] = ["echo", "/clock"]
        procs = {k: subprocess.Popen([str(RISKMERGE), "topic", *a], env=env(),
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
                 for k, a in captures.items()}
        for k, p in procs.items():
            if k == "sigint":
                p.send_signal(signal.SIGINT)
            so, se = p.communicate(timeout=60)
            out[k] = subprocess.CompletedProcess(p.args, p.returncode, so, se)
        out["hz_out"], out["hz_err"] = out["hz"].stdout, out["hz"].stderr
        stdout, stderr = suite.communicate(timeout=180)
        assert suite.returncode == 0, stdout + stderr
    finally:
        if suite.poll() is None:
            os.killpg(suite.pid, signal.SIGINT)
            suite.communicate(timeout=30)
    bags = [ln[len("bag: "):] for ln in stdout.splitlines() if ln.startswith("bag: ")]
    assert bags, stdout
    summary = [json.loads(ln[len("summary: "):]) for ln in stdout.splitlines()
               if ln.startswith("summary: ")]
    out["summary"] = summary[-1]
    out["bag"] = Path(bags[-1])
    return out


def recorded(bag: Path, topic_name: str) -> tuple[Any, list[Any]]:
    with AnyReader([bag]) as reader:
        conns = [c for c in reader.connections if c.topic == topic_name]
        assert conns, topic_name
        msgs = [reader.deserialize(raw, c.msgtype) for c, _t, raw in reader.messages(conns)]
        return reader.typestore, msgs


def check_echo(run: dict[str, Any], key: str, topic_name: str, min_docs: int) -> int:
    """Each echoed document equals the oracle's text of the recorded message it names (same
    header stamp; on /diagnostics, where every node publishes with the same stamps, also the
    same first status name)."""
    res = run[key]
    assert res.returncode == 0, res.stderr
    docs = documents(res.stdout)
    assert len(docs) >= min_docs, (len(docs), res.stderr)
    store, msgs = recorded(run["bag"], topic_name)
    expected: dict[tuple[int, int], list[str]] = {}
    for m in msgs:
        expected.setdefault(identity(m), []).append(message_to_yaml(m, store))
    matched = 0
    for d in docs:
        want = expected.get(doc_identity(d))
        if want is None:
            continue
        matched += 1
        assert d in want, f"{topic_name} at {stamp_of(d)}:\n" + "".join(
            difflib.unified_diff(want[0].splitlines(True), d.splitlines(True), "expected", "echo"))
    # Every echoed message was recorded (the recorder runs the whole time): allow a few at
    # the edges of the recording.
    assert matched >= 0.9 * len(docs), (matched, len(docs))
    return matched


# ---------------------------------------------------------------------------------------------
# Tests
# ---------------------------------------------------------------------------------------------

def test_list_shows_the_suite_topics_with_types(run):
    res = run["list"]
    assert res.returncode == 0, res.stderr
    lines = res.stdout.splitlines()
    assert lines == sorted(lines)
    for line in [
        "/risk/merge [riskmerge_msgs/msg/MergeRisk]",
        "/perception/surroundings [riskmerge_msgs/msg/Surroundings]",
        "/clock [rosgraph_msgs/msg/Clock]",
        "/odom [nav_msgs/msg/Odometry]",
        "/diagnostics [diagnostic_msgs/msg/DiagnosticArray]",
        "/control/command [ackermann_msgs/msg/AckermannDriveStamped]",
    ]:
        assert line in lines, (line, lines)


def test_echo_risk_merge_prints_what_ros2_topic_echo_prints(run):
    assert check_echo(run, "merge", "/risk/merge", 20) >= 20


def test_echo_odometry_with_fixed_arrays(run):
    assert check_echo(run, "odom", "/odom", 10) >= 10


def test_echo_diagnostics_with_byte_field_and_message_sequences(run):
    assert check_echo(run, "diagnostics", "/diagnostics", 1) >= 1
    assert re.search(r'^- level: "\\0"$', run["diagnostics"].stdout, re.M), \
        run["diagnostics"].stdout[:2000]


def test_echo_once_and_field(run):
    res = run["once"]
    assert res.returncode == 0, res.stderr
    assert len(documents(res.stdout)) == 1
    store, msgs = recorded(run["bag"], "/risk/merge")
    by_stamp = {(m.header.stamp.sec, m.header.stamp.nanosec): m for m in msgs}
    (doc,) = documents(res.stdout)
    assert doc == message_to_yaml(by_stamp[stamp_of(doc)], store)
    # A sub-message: YAML of it (rosidl's message_to_yaml); a scalar: print(value).
    res = run["field_msg"]
    assert res.returncode == 0, res.stderr
    (doc,) = documents(res.stdout)
    assert set(yaml.safe_load(doc)) == {"x", "y", "z"}, doc
    store, odoms = recorded(run["bag"], "/odom")
    assert doc in {message_to_yaml(o.pose.pose.position, store) for o in odoms}
    res = run["field_scalar"]
    assert res.returncode == 0, res.stderr
    (doc,) = documents(res.stdout)
    assert doc.rstrip("\n") in {repr(float(m.lead.posterior)) for m in msgs}, doc
    res = run["field_bad"]
    assert res.returncode == 2, (res.returncode, res.stderr)
    assert "no field `nope` in `lead`" in res.stderr, res.stderr


def test_hz_reports_the_configured_rate(run):
    assert run["hz"].returncode == 0, run["hz_err"]
    reports = re.findall(r"average rate: ([0-9.]+)\n\tmin: ([0-9.]+)s max: ([0-9.]+)s "
                         r"std dev: ([0-9.]+)s window: ([0-9]+)\n", run["hz_out"])
    assert len(reports) >= 3, run["hz_out"] + run["hz_err"]
    rate, lo, hi, _sd, window = reports[-1]
    rate, lo, hi, window = float(rate), float(lo), float(hi), int(window)
    want = configured_rate_hz()
    assert abs(rate - want) <= 0.1 * want, (rate, want, run["summary"].get("missed_steps"))
    assert lo <= 1.0 / rate <= hi
    # Several seconds of intervals at that rate are in the window.
    assert window >= 2 * want, window


def test_ctrl_c_ends_echo_cleanly(run):
    res = run["sigint"]
    assert res.returncode == 0, (res.returncode, res.stderr)
    docs = documents(res.stdout)  # whole documents only, the last one finished
    assert len(docs) > 10, len(docs)
    assert all(set(yaml.safe_load(d)) == {"clock"} for d in docs)


def test_unknown_type_and_bad_options_are_exit_2_without_dds():
    res = topic("echo", "/x", "nope_msgs/msg/Nope", timeout=30)
    assert res.returncode == 2, res
    assert "nope_msgs/msg/Nope" in res.stderr and "not one of riskmerge_msgs" in res.stderr
    res = topic("hz", "/x", "std_msgs/msg/Bogus", timeout=30)
    assert res.returncode == 2 and "std_msgs/msg/Bogus" in res.stderr, res
    res = topic("echo", "/x", "--timeout", "0", timeout=30)
    assert res.returncode == 2 and "--timeout" in res.stderr, res
    res = topic("echo", "/x", "--field", "..", timeout=30)
    assert res.returncode == 2 and "--field" in res.stderr, res
    # A field that does not exist, or an array, with the type given: refused at once.
    res = topic("echo", "/x", "nav_msgs/msg/Odometry", "--field", "pose.pose.nope", timeout=30)
    assert res.returncode == 2 and "no field `nope` in `pose.pose`" in res.stderr, res
    res = topic("echo", "/x", "nav_msgs/msg/Odometry", "--field", "pose.covariance", timeout=30)
    assert res.returncode == 2 and "selects an array (float64[N])" in res.stderr, res


def test_echo_takes_a_latched_topic_as_ros2_does(run):
    """Every /tf_static publisher offers transient local, so echo asks for it (ros2 topic
    echo's rule) and gets the transforms published before it started."""
    res = run["tf_static"]
    assert res.returncode == 0, res.stderr
    (doc,) = documents(res.stdout)
    store, msgs = recorded(run["bag"], "/tf_static")
    assert doc in {message_to_yaml(m, store) for m in msgs}, doc
