"""Config errors of every node binary name the file, the line, the key and (for a value
out of range) the allowed range, and exit with code 2 (issue 7, "Bad input").

Each binary gets one bad parameter file at a time, via `--ros-args --params-file`: an
unknown key, a value out of range, a value of the wrong type; and one `-p name:=value` out of range. Needs
`cargo build -p riskmerge_suite -p riskmerge_recorder --bins` (RISKMERGE_BIN_DIR = that
target/debug; default <repo>/target/debug). A missing binary fails the test.
"""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
BIN_DIR = Path(os.environ.get("RISKMERGE_BIN_DIR", REPO / "target" / "debug"))
DOMAIN_ID = 170 + os.getpid() % 30

# node -> (YAML path of a numeric parameter, a value outside its range, the allowed range
# as the error must print it). The ranges are those the configs' validate() functions
# check (config/<node>.param.yaml documents them).
CASES = {
    "sim_bridge": (["yielding_share"], "1.5", "in [0, 1]"),
    "perception": (["map", "lane_width_m"], "9.0", "[2, 6]"),
    "risk_assessment": (["merge", "threshold"], "1.5", "[0, 1]"),
    "planner": (["decision_period_s"], "-0.2", "> 0"),
    "controller": (["idm", "s0"], "-2.0", ">= 0"),
    "recorder": (["chunk_interval_s"], "-1.0", "(0, 3600)"),
}


def env() -> dict[str, str]:
    e = dict(os.environ)
    e["ROS_DOMAIN_ID"] = str(DOMAIN_ID)
    e["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    e.pop("ROS_LOCALHOST_ONLY", None)
    e.pop("ROS_STATIC_PEERS", None)
    return e


def param_file(tmp: Path, node: str, path: list[str], value: str) -> tuple[Path, int]:
    """A parameter file setting `path` to `value` for `node`; returns it and the line of
    the leaf key."""
    lines = ["# a bad parameter file", f"{node}:", "  ros__parameters:"]
    for depth, key in enumerate(path):
        indent = "  " * (depth + 2)
        lines.append(f"{indent}{key}:" + (f" {value}" if depth == len(path) - 1 else ""))
    f = tmp / f"{node}_bad.param.yaml"
    f.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return f, len(lines)


def run(node: str, f: Path) -> subprocess.CompletedProcess[str]:
    exe = BIN_DIR / node
    if not exe.is_file():
        pytest.fail(f"missing {exe}: cargo build -p riskmerge_suite -p riskmerge_recorder --bins")
    return subprocess.run(
        [str(exe), "--ros-args", "--params-file", str(f)],
        capture_output=True,
        text=True,
        timeout=120,
        env=env(),
        cwd=f.parent,
    )


def assert_names(p: subprocess.CompletedProcess[str], f: Path, line: int, key: str) -> None:
    out = p.stderr + p.stdout
    assert p.returncode == 2, f"exit {p.returncode}\n{out}"
    assert f"{f}:{line}" in out, f"error does not name {f}:{line}\n{out}"
    assert f"`{key}`" in out, f"error does not name the key {key}\n{out}"


@pytest.mark.parametrize("node", sorted(CASES))
def test_unknown_key(node: str, tmp_path: Path):
    path = CASES[node][0][:-1] + ["no_such_parameter"]
    f, line = param_file(tmp_path, node, path, "1.0")
    p = run(node, f)
    assert_names(p, f, line, ".".join(path))
    assert "unknown parameter" in p.stderr


@pytest.mark.parametrize("node", sorted(CASES))
def test_value_out_of_range(node: str, tmp_path: Path):
    path, value, allowed = CASES[node]
    f, line = param_file(tmp_path, node, path, value)
    p = run(node, f)
    assert_names(p, f, line, ".".join(path))
    assert f"allowed {allowed}" in p.stderr, p.stderr
    assert str(float(value)).rstrip("0").rstrip(".") in p.stderr, p.stderr


@pytest.mark.parametrize("node", sorted(CASES))
def test_value_of_wrong_type(node: str, tmp_path: Path):
    path = CASES[node][0]
    f, line = param_file(tmp_path, node, path, '"fast"')
    p = run(node, f)
    assert_names(p, f, line, ".".join(path))
    assert "fast" in p.stderr or "string" in p.stderr, p.stderr


@pytest.mark.parametrize("node", sorted(CASES))
def test_override_out_of_range_names_the_argument(node: str):
    path, value, allowed = CASES[node]
    key = ".".join(path)
    exe = BIN_DIR / node
    if not exe.is_file():
        pytest.fail(f"missing {exe}: cargo build -p riskmerge_suite -p riskmerge_recorder --bins")
    p = subprocess.run([str(exe), "--ros-args", "-p", f"{key}:={value}"], capture_output=True,
                       text=True, timeout=120, env=env())
    assert p.returncode == 2, f"exit {p.returncode}\n{p.stderr}"
    assert f"`-p {key}:={value}`" in p.stderr, p.stderr
    assert f"`{key}`" in p.stderr and f"allowed {allowed}" in p.stderr, p.stderr


@pytest.mark.parametrize("arg,key,allowed", [
    ("delay_s:=-1.0", "delay_s", "[0, 3600]"),
    ("drop_probability:=1.5", "drop_probability", "[0, 1]"),
    ("type:=sensor_msgs/msg/NavSatFx", "type", "a message type"),
])
def test_fault_injector_parameter_out_of_range(arg: str, key: str, allowed: str):
    exe = BIN_DIR / "fault_injector"
    if not exe.is_file():
        pytest.fail(f"missing {exe}: cargo build -p riskmerge_suite --bins")
    required = ["-p", "input_topic:=/faults/x", "-p", "output_topic:=/x",
                "-p", "type:=sensor_msgs/msg/NavSatFix", "-p", "mode:=drop"]
    p = subprocess.run([str(exe), "--ros-args", *required, "-p", arg], capture_output=True,
                       text=True, timeout=120, env=env())
    out = p.stderr + p.stdout
    assert p.returncode == 2, f"exit {p.returncode}\n{out}"
    assert f"`-p {arg}`" in out and f"`{key}`" in out and allowed in out, out
