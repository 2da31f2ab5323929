"""Config errors of every node binary name the file, the line, the key and (for a value
out of range) the allowed range, and exit with code 2 (issue 7, "Bad input").

Each binary gets one bad parameter file at a time, via `--ros-args --params-file`: an
unknown key, a value out of range, a value of the wrong type; and one `-p name:=value` out of range. Needs
`cargo build --workspace --bins` (RISKMERGE_BIN_DIR = that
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
    "perception": (["ego_length_m"], "50.0", "[1, 30]"),
    "risk_assessment": (["merge", "threshold"], "1.5", "[0, 1]"),
    "planner": (["decision_period_s"], "-0.2", "(0, inf)"),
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
        pytest.fail(f"missing {exe}: cargo build --workspace --bins")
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
        pytest.fail(f"missing {exe}: cargo build --workspace --bins")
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
        pytest.fail(f"missing {exe}: cargo build --workspace --bins")
    required = ["-p", "input_topic:=/faults/x", "-p", "output_topic:=/x",
                "-p", "type:=sensor_msgs/msg/NavSatFix", "-p", "mode:=drop"]
    p = subprocess.run([str(exe), "--ros-args", *required, "-p", arg], capture_output=True,
                       text=True, timeout=120, env=env())
    out = p.stderr + p.stdout
    assert p.returncode == 2, f"exit {p.returncode}\n{out}"
    assert f"`-p {arg}`" in out and f"`{key}`" in out and allowed in out, out


MAP = REPO / "config" / "map" / "merge.param.yaml"


@pytest.mark.parametrize("node", ["perception", "controller"])
def test_the_map_is_required_and_checked(node: str, tmp_path: Path):
    """perception and the controller read the road from the shared map file only: without
    one they exit 2 naming `map.lane_width_m`; a map value out of range is named with its
    origin and range."""
    exe = BIN_DIR / node
    if not exe.is_file():
        pytest.fail(f"missing {exe}: cargo build --workspace --bins")
    p = subprocess.run([str(exe), "--ros-args"], capture_output=True, text=True, timeout=120,
                       env=env())
    assert p.returncode == 2, f"exit {p.returncode}\n{p.stderr}"
    assert "`map.lane_width_m`" in p.stderr and "config/map" in p.stderr, p.stderr
    p = subprocess.run([str(exe), "--ros-args", "--params-file", str(MAP),
                        "-p", "map.lane_width_m:=9.0"], capture_output=True, text=True,
                       timeout=120, env=env())
    assert p.returncode == 2, f"exit {p.returncode}\n{p.stderr}"
    assert "`-p map.lane_width_m:=9.0`" in p.stderr and "allowed [2, 6]" in p.stderr, p.stderr


@pytest.mark.parametrize("key", ["suite.seed", "suite.scenario", "suite.safe_decel_mps2"])
def test_run_keys_are_no_longer_shared(key: str):
    """`suite.*` holds only clock_mode and rate_hz: a run key there is an unknown parameter
    (it belongs to the node that reads it)."""
    exe = BIN_DIR / "risk_assessment"
    if not exe.is_file():
        pytest.fail(f"missing {exe}: cargo build --workspace --bins")
    p = subprocess.run([str(exe), "--ros-args", "-p", f"{key}:=1"], capture_output=True,
                       text=True, timeout=120, env=env())
    assert p.returncode == 2, f"exit {p.returncode}\n{p.stderr}"
    assert "unknown parameter" in p.stderr and key.split(".")[1] in p.stderr, p.stderr


@pytest.mark.parametrize("strategy", ["gap50", "gap85"])
def test_planner_gap_strategy_needs_the_calibrated_gaps(strategy: str, tmp_path: Path):
    """The planner runs no calibration: a gap strategy without its critical gaps from a
    parameter file or `-p` (riskmerge gaps --params-out) exits 2 naming
    `merge.critical_gaps`, and so do given gaps that are not positive."""
    exe = BIN_DIR / "planner"
    if not exe.is_file():
        pytest.fail(f"missing {exe}: cargo build --workspace --bins")
    p = subprocess.run([str(exe), "--ros-args", "-p", f"merge.strategy:={strategy}"],
                       capture_output=True, text=True, timeout=120, env=env())
    assert p.returncode == 2, f"exit {p.returncode}\n{p.stderr}"
    assert "merge.critical_gaps" in p.stderr and f"{strategy}.lead_m" in p.stderr, p.stderr
    gaps = tmp_path / "gaps.param.yaml"
    gaps.write_text(f"planner:\n  ros__parameters:\n    merge:\n      critical_gaps:\n"
                    f"        {strategy}:\n          lead_m: 0.0\n          lag_m: 12.5\n",
                    encoding="utf-8")
    p = subprocess.run([str(exe), "--ros-args", "-p", f"merge.strategy:={strategy}",
                        "--params-file", str(gaps)], capture_output=True, text=True,
                       timeout=120, env=env())
    assert p.returncode == 2, f"exit {p.returncode}\n{p.stderr}"
    assert "merge.critical_gaps" in p.stderr and "positive" in p.stderr, p.stderr
