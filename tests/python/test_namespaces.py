"""Two suites side by side (issue 16, item 4): the pipeline's topic names are namespace-relative,
so `--namespace /av1` (every node `-r __ns:=/av1`, its `/clock` remapped to `/av1/clock`)
moves a whole suite; two suites in `/av1` and `/av2` run at the same time on one ROS domain.

Oracles: each suite's summary equals the in-process runner's for its own condition, strategy
and seed (`riskmerge run`, as test_nodes.py's lockstep test; the two runs differ from each other,
so an answer from the other suite would show), neither saw a silent node nor a refused command;
each suite's bag holds only its own namespace's topics, every per-step topic once per step,
every sample from one writer (no second publisher in the other suite reached it).
"""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path
from typing import Any

from mcap.reader import make_reader

import test_nodes as suite

REPO = Path(__file__).resolve().parents[2]
MERGE = REPO / "launch-scripts" / "merge.sh"
DOMAIN_ID = 20 + os.getpid() % 20
RUNS = {
    "/av1": ("near-congested", "risk", 3),
    "/av2": ("congested", "gap85", 5),
}
PER_STEP = ["clock", "sim/ground_truth", "perception/surroundings", "risk/merge",
            "planner/state", "control/command"]


def env() -> dict[str, str]:
    return suite.env() | {"ROS_DOMAIN_ID": str(DOMAIN_ID)}


def start(ns: str, tmp_path: Path) -> subprocess.Popen:
    condition, strategy, seed = RUNS[ns]
    name = ns.strip("/")
    return subprocess.Popen(
        # Ground truth, as the in-process reference (suite.in_process) runs.
        [str(MERGE), "--no-build", "--clock", "lockstep", "--perception", "ground-truth",
         "--namespace", ns,
         "--warm-up", "20", "--duration", "40", "--seed", str(seed), "--condition", condition,
         "--strategy", strategy, "--bag-dir", str(tmp_path), "--bag-name", name,
         "--bag-form", "file", "--log-dir", str(tmp_path / f"{name}.logs")],
        env=env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        start_new_session=True)


def bag_topics(path: Path) -> dict[str, tuple[int, set[int]]]:
    """Per topic: messages and the publishers' channel ids (one channel per topic here)."""
    with path.open("rb") as f:
        summary = make_reader(f).get_summary()
    counts = summary.statistics.channel_message_counts
    out: dict[str, tuple[int, set[int]]] = {}
    for cid, ch in summary.channels.items():
        n, ids = out.get(ch.topic, (0, set()))
        out[ch.topic] = (n + counts.get(cid, 0), ids | {cid})
    return out


def test_two_namespaced_suites_run_side_by_side_without_crosstalk(tmp_path: Path) -> None:
    procs = {ns: start(ns, tmp_path) for ns in RUNS}
    outs: dict[str, Any] = {}
    for ns, p in procs.items():
        try:
            out, err = p.communicate(timeout=900)
        except subprocess.TimeoutExpired:
            p.kill()
            out, err = p.communicate()
        assert p.returncode == 0, (ns, out[-3000:], err[-3000:])
        outs[ns] = out
    for ns, out in outs.items():
        condition, strategy, seed = RUNS[ns]
        dds_run = suite.summary_of(out)
        ref = suite.in_process(condition, strategy, seed)
        for key in ["run", "outcome", "steps", "sim_time_s", "final_state", "events",
                    "margin_samples", "lag_samples"]:
            assert dds_run[key] == ref[key], (ns, key, dds_run[key], ref[key])
        assert dds_run["rejected_commands"] == 0 and dds_run["silent_nodes"] == [], (ns, dds_run)
        bag = tmp_path / f"{ns.strip('/')}.mcap"
        topics = bag_topics(bag)
        foreign = [t for t in topics if not t.startswith(ns + "/")]
        assert not foreign, (ns, foreign)
        for rel in PER_STEP:
            n, channels = topics[f"{ns}/{rel}"]
            assert n == dds_run["steps"] + 1, (ns, rel, n, dds_run["steps"])
            assert len(channels) == 1, (ns, rel, channels)
        # The recorder's own report: one writer per topic, no gap (nothing from the other
        # suite's writers, which publish the same relative names in the other namespace).
        report = json.loads((tmp_path / f"{ns.strip('/')}.logs" / "recorder.out")
                            .read_text().strip().splitlines()[-1])
        for topic, spans in report["writers"].items():
            assert topic.startswith(ns + "/"), (ns, topic)
            # (A topic nothing was published on, /risk/lane_change in a merge, has none.)
            assert len(spans) <= 1 and all(s["gaps"] == 0 for s in spans), (ns, topic, spans)
    # The two runs are different runs (so an answer taken from the other suite would have
    # changed a summary above).
    a, b = (suite.summary_of(outs[ns]) for ns in RUNS)
    assert (a["run"], a["steps"]) != (b["run"], b["steps"])
