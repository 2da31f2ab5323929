"""Standard QoS at the suite's inputs (issue 16, item 3): in real time perception reads the raw
sensors and `/clock` best effort, so writers with rclcpp's `SensorDataQoS` (best effort) and a
simulator's `/clock` (Gazebo, AWSIM: `ClockQoS`, best effort) match it, as sim_bridge's
reliable writers do.

The test: a real-time sensors-mode merge in which sim_bridge's `/clock` and every sensor topic
are remapped to `/bridge/...`, and a Cyclone DDS participant (PyPI `cyclonedds`) relays each
sample at once onto the standard topic with a **best-effort** writer. So every node's `/clock`
and every perception input come only from best-effort writers. Oracles, independent of the
nodes: the recorder's bag says those topics were offered best effort by one writer each;
perception published a `Surroundings` for nearly every step and, once running, listed no
stale sensor; the run ended without collision, on the road, and the AV merged or held safely.
"""

from __future__ import annotations

import json
import subprocess
import threading
import time
from pathlib import Path
from typing import Any

import test_dds_interop as dds
import test_faults as faults
import test_nodes as suite
from test_bags import SENSOR_TOPICS

RELAYED = {"/clock": "rosgraph_msgs/Clock"} | {
    t: ty for t, ty in zip(SENSOR_TOPICS, [
        "riskmerge_msgs/LaneMarking", "riskmerge_msgs/LaneMarking",
        "radar_msgs/RadarTracks", "radar_msgs/RadarTracks", "radar_msgs/RadarTracks",
        "radar_msgs/RadarTracks", "sensor_msgs/NavSatFix", "nav_msgs/Odometry"])}


class BestEffortRelay:
    """Reads `/bridge<topic>` (reliable, as sim_bridge writes) and writes every sample at once
    on `<topic>` with a best-effort, keep-last-5 writer (`SensorDataQoS`)."""

    def __init__(self) -> None:
        from cyclonedds.core import Policy, Qos
        from cyclonedds.domain import DomainParticipant
        from cyclonedds.pub import DataWriter
        from cyclonedds.sub import DataReader
        from cyclonedds.topic import Topic
        from cyclonedds.util import duration

        read_qos = Qos(Policy.Reliability.Reliable(duration(milliseconds=100)),
                       Policy.Durability.Volatile, Policy.History.KeepLast(64), dds.XCDR1)
        write_qos = Qos(Policy.Reliability.BestEffort, Policy.Durability.Volatile,
                        Policy.History.KeepLast(5), dds.XCDR1)
        self.dp = DomainParticipant(suite.DOMAIN_ID)
        self.pairs = []
        for topic, ty in RELAYED.items():
            t = dds.TYPES[ty]
            r = DataReader(self.dp, Topic(self.dp, f"rt/bridge{topic}", t), qos=read_qos)
            w = DataWriter(self.dp, Topic(self.dp, f"rt{topic}", t), qos=write_qos)
            self.pairs.append((topic, r, w))
        self.sent = {t: 0 for t in RELAYED}
        self.error: BaseException | None = None
        self.stop = threading.Event()
        self.thread = threading.Thread(target=self.loop, daemon=True)
        self.thread.start()

    def loop(self) -> None:
        try:
            while not self.stop.is_set():
                # What arrived since the last pass, written in sim-time order across topics
                # (after a stall of this thread, /clock's backlog first and the sensors' after
                # it would move perception's clock ahead of its inputs: a relay artefact).
                batch = []
                for i, (topic, r, w) in enumerate(self.pairs):
                    for s in r.take(N=256):
                        if hasattr(s, "header") or hasattr(s, "clock"):
                            t = s.header.stamp if hasattr(s, "header") else s.clock
                            batch.append((t.sec * 1_000_000_000 + t.nanosec, i, s))
                for _, i, s in sorted(batch, key=lambda b: (b[0], b[1])):
                    topic, _, w = self.pairs[i]
                    w.write(s)
                    self.sent[topic] += 1
                time.sleep(0.001)
        except BaseException as e:  # reported by close()
            self.error = e

    def close(self) -> None:
        self.stop.set()
        self.thread.join(timeout=10)
        dp, self.dp, self.pairs = self.dp, None, []
        if dp is not None:
            dp.__del__()  # delete the participant now (see test_faults.Hostile.close)
        if self.error is not None:
            raise self.error


def test_best_effort_sensors_and_clock_feed_perception(tmp_path: Path) -> None:
    remaps = " ".join(f"-r {t}:=/bridge{t}" for t in RELAYED)
    relay = BestEffortRelay()
    try:
        r = faults.run_suite(tmp_path, "--perception", "sensors",
                             "--node-args", "sim_bridge", remaps)
    finally:
        relay.close()
    faults.assert_safe_end(r)
    assert all(n > 100 for n in relay.sent.values()), relay.sent
    # What DDS says the recorder was offered: best effort, one writer (the relay) for /clock
    # and every sensor topic; sim_bridge's own writers only on /bridge/*.
    info = json.loads(subprocess.run(
        [str(faults.BIN_DIR / "riskmerge"), "bag", "info", "--json", str(r.bags[0])],
        check=True, capture_output=True, text=True, timeout=120).stdout)
    topics = {t["topic"]: t for t in info["topics"]}
    for t in RELAYED:
        assert topics[t]["reliable"] is False and topics[t]["publishers"] == 1, topics[t]
        assert topics[f"/bridge{t}"]["reliable"] is True, topics[f"/bridge{t}"]
    # Perception ran on them: a Surroundings for nearly every step, and once every sensor
    # was heard (after the first second), no stream stale but for a moment. Best effort and
    # a relay in this Python process on a VM whose vCPUs stall 20-100 ms: a stalled relay
    # makes a stream skip its freshness window (3 periods) now and then, and perception says
    # so. A stream perception did not match or read would be stale throughout instead.
    steps = r.summary["steps"]
    surroundings = [s for _, s in r.seen.of("perception/surroundings")]
    assert len(surroundings) >= 0.9 * steps, (len(surroundings), steps)
    first = faults.sec(surroundings[0].header.stamp)
    stale = sorted((faults.sec(s.header.stamp), tuple(s.stale_sensors)) for s in surroundings
                   if faults.sec(s.header.stamp) > first + 1.0 and list(s.stale_sensors))
    episodes: list[list[float]] = []  # [start, end] of consecutive stale steps, sim s
    for t, _ in stale:
        if episodes and t - episodes[-1][1] <= 0.05:
            episodes[-1][1] = t
        else:
            episodes.append([t, t])
    assert len(episodes) <= 3 and all(b - a <= 0.5 for a, b in episodes), (episodes, stale[:5])
    faults.assert_bag_valid(r.bags[0])
