"""Every node binary answers `--help` with its parameters and topics instead of starting
(issue 16, item 9).

Oracles independent of the help code: the keys and defaults of the shipped parameter files
in config/ (what the node reads at start), and the topics a recorded run of the suite really
carried (the committed sample bag, plus the raw sensor topics of a sensors-mode run): every
one of them is published by some node's help, and everything a node's help says it reads is
published by another. A help that started the node would fail on the invalid ROS_DOMAIN_ID
given here (exit 2) and would not return at once.
"""

from __future__ import annotations

import json
import os
import re
import subprocess
from pathlib import Path
from typing import Any

import pytest
import yaml

import test_bags as bags

REPO = Path(__file__).resolve().parents[2]
CONFIG = REPO / "config"
NODES = ["sim_bridge", "perception", "risk_assessment", "planner", "controller", "recorder",
         "fault_injector", "autoware_adapter", "live_view"]
# The node's own section of its shipped parameter file (the recorder reads no suite file).
OWN = {"sim_bridge": "sim_bridge.param.yaml", "perception": "perception.param.yaml",
       "risk_assessment": "risk_assessment.param.yaml", "planner": "planner.param.yaml",
       "controller": "controller.param.yaml", "recorder": "recorder.param.yaml",
       "autoware_adapter": "autoware_adapter.param.yaml", "live_view": "live_view.param.yaml"}
SUITE_NODES = ["sim_bridge", "perception", "risk_assessment", "planner", "controller",
               "autoware_adapter"]
MAP_NODES = ["sim_bridge", "perception", "planner", "controller", "autoware_adapter"]
# Nodes whose inputs come from outside the suite (Autoware's topics), not from another node.
EXTERNAL_INPUTS = {"fault_injector", "autoware_adapter"}


def flat(d: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    out: dict[str, Any] = {}
    for k, v in d.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            out |= flat(v, key + ".")
        else:
            out[key] = v
    return out


def params_in(file: Path, entry: str) -> dict[str, Any]:
    return flat(yaml.safe_load(file.read_text())[entry]["ros__parameters"])


def help_of(name: str) -> str:
    env = dict(os.environ, ROS_DOMAIN_ID="not-a-domain")
    p = subprocess.run([str(bags.binary(name)), "--help"], env=env, capture_output=True,
                       text=True, timeout=30)
    assert p.returncode == 0, (name, p.returncode, p.stderr)
    assert p.stdout.startswith(f"{name}: "), p.stdout[:200]
    return p.stdout


def listed(text: str) -> dict[str, str]:
    """`key = value` lines of the help: key -> value text (unit and range cut off)."""
    out = {}
    for m in re.finditer(r"^  (\S+) = (.*)$", text, re.M):
        out[m.group(1)] = m.group(2)
    return out


def topics_of(text: str) -> list[tuple[str, str, str]]:
    """(direction, topic, type) of the help's Topics section."""
    section = text.split("\nTopics", 1)[1].split("\nParameters", 1)[0]
    return [(m.group(1), m.group(2), m.group(3))
            for m in re.finditer(r"^  (in|out)\s+(\S+)\s+(\S+)", section, re.M)]


def same_value(help_value: str, file_value: Any) -> bool:
    """The help's `value  (unit)  [allowed]`: the value is YAML text up to two blanks."""
    return yaml.safe_load(help_value.split("  ")[0]) == file_value


@pytest.fixture(scope="module")
def helps() -> dict[str, str]:
    return {n: help_of(n) for n in NODES}


@pytest.mark.parametrize("name", NODES)
def test_help_lists_every_shipped_parameter_with_its_default(name: str,
                                                              helps: dict[str, str]) -> None:
    got = listed(helps[name])
    expected: dict[str, Any] = {}
    if name in OWN:
        expected |= params_in(CONFIG / OWN[name], name)
    if name in SUITE_NODES:
        expected |= params_in(CONFIG / "suite.param.yaml", "/**")
    if name in MAP_NODES:
        expected |= params_in(CONFIG / "map" / "merge.param.yaml", "/**")
    if name == "sim_bridge":
        expected |= params_in(CONFIG / "sensors.param.yaml", "sensors")
    if name == "fault_injector":
        expected = {k: None for k in ("input_topic", "output_topic", "type", "mode", "start_s",
                                      "end_s", "drop_probability", "delay_s", "seed",
                                      "window_clock")}
    missing = sorted(set(expected) - set(got))
    assert not missing, (name, missing[:10])
    wrong = [(k, got[k], v) for k, v in expected.items()
             if v is not None and not same_value(got[k], v)]
    assert not wrong, (name, wrong[:5])


def test_the_helps_cover_every_topic_of_a_recorded_run(helps: dict[str, str]) -> None:
    info = json.loads(subprocess.run(
        [str(bags.binary("riskmerge")), "bag", "info", "--json",
         str(REPO / "bags" / "samples" / "merge_congested")],
        check=True, capture_output=True, text=True).stdout)
    recorded = {t["topic"]: t["type"] for t in info["topics"]}
    recorded |= {t: "" for t in bags.SENSOR_TOPICS}
    outs = {topic: ty for n in NODES if n != "fault_injector"
            for d, topic, ty in topics_of(helps[n]) if d == "out"}
    missing = sorted(set(recorded) - set(outs))
    assert not missing, missing
    for topic, ty in recorded.items():
        assert not ty or outs[topic] == ty, (topic, outs[topic], ty)
    # Everything a node reads, another node publishes.
    for n in NODES:
        if n in EXTERNAL_INPUTS:
            continue
        for d, topic, ty in topics_of(helps[n]):
            if d == "in":
                assert outs.get(topic) == ty, (n, topic, ty, outs.get(topic))


def test_help_is_not_taken_from_the_ros_arguments() -> None:
    """`--help` after `--ros-args` is a ROS argument (an error), not a request for help."""
    p = subprocess.run([str(bags.binary("risk_assessment")), "--ros-args", "--help"],
                       capture_output=True, text=True, timeout=30)
    assert p.returncode == 2, (p.returncode, p.stdout[:200], p.stderr[-500:])
