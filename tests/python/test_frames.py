"""The AV's ego state and frames (issue 16 item 5): `nav_msgs/Odometry` on /odom, `/tf`
(map -> odom -> base_link) and `/tf_static` (base_link -> the sensor frames), as recorded.

A lockstep sensors-mode merge (launch-scripts/merge.sh, every node its own process, the
recorder on), with the odom frame moved off the map origin (the sensors'
`odometry.odom_origin`: x 250 m, y -2 m, yaw 0.3 rad, so that map -> odom is not the
identity). A Cyclone DDS participant (PyPI `cyclonedds`) joins once sim_bridge has published
/tf_static and reads it with tf2's static-listener QoS. The bag is decoded with
mcap-ros2-support and rosbags. Oracles independent of the code under test: rosbags' ROS 2
Jazzy type store (the RIHS01 of nav_msgs/Odometry and tf2_msgs/TFMessage), the shipped
config/sensors.param.yaml (mounts, noise), scipy's `Rotation` (quaternions) and the run's own
ground truth, /sim/ground_truth:

- /tf_static: recorded though it was written before the recorder subscribed, and received by
  the late Cyclone reader (transient local, as StaticTransformBroadcaster); offered reliable
  and transient local; one message, base_link -> every sensor frame at its configured mount
  (radars), identity for the cameras and the GPS antenna;
- /tf: one per step; map -> odom is the configured offset; composed with odom -> base_link
  it is the AV's pose in /sim/ground_truth of the same stamp;
- /odom: one per step, frame odom, child base_link; its pose is odom -> base_link of the same
  stamp (covariance 0); its twist is the AV's true speed and yaw rate plus noise of the
  configured standard deviations (sample statistics), with those variances in the
  covariance, linear.y unmeasured (1e6); perception, which takes the ego speed and yaw rate
  from it, never reports it stale;
- the committed sample bags (sensors-mode runs, launch-scripts/make_sample_bags.sh) hold the
  same frames, an identity map -> odom and the wheel odometry's /odom.

Domain: $RISKMERGE_FRAMES_DOMAIN, else 20 + pid % 40.
"""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from rosbags.typesys import Stores, get_typestore
from scipy.spatial.transform import Rotation

import test_bags as bags
import test_dds_interop as dds

REPO = bags.REPO
DOMAIN_ID = int(os.environ.get("RISKMERGE_FRAMES_DOMAIN", 20 + os.getpid() % 40))
ODOM_ORIGIN = (250.0, -2.0, 0.3)
SENSORS = yaml.safe_load((REPO / "config" / "sensors.param.yaml").read_text())[
    "sensors"]["ros__parameters"]
FRAMES = ["/tf", "/tf_static", "/odom"]


def ns(t: Any) -> int:
    return t.sec * 1_000_000_000 + t.nanosec


def yaw_of(q: Any) -> float:
    """Heading of the rotated x axis (scipy, scalar-last quaternions)."""
    v = Rotation.from_quat([q.x, q.y, q.z, q.w]).apply([1.0, 0.0, 0.0])
    return math.atan2(v[1], v[0])


def angle_diff(a: float, b: float) -> float:
    return math.atan2(math.sin(a - b), math.cos(a - b))


def compose(parent: Any, child: Any) -> tuple[np.ndarray, Rotation]:
    """parent_T_child composition of two geometry_msgs/Transform (3-D, scipy)."""
    rp = Rotation.from_quat([parent.rotation.x, parent.rotation.y, parent.rotation.z,
                             parent.rotation.w])
    rc = Rotation.from_quat([child.rotation.x, child.rotation.y, child.rotation.z,
                             child.rotation.w])
    tp = np.array([parent.translation.x, parent.translation.y, parent.translation.z])
    tc = np.array([child.translation.x, child.translation.y, child.translation.z])
    return tp + rp.apply(tc), rp * rc


def frames_env() -> dict[str, str]:
    env = dict(os.environ)
    env["ROS_DOMAIN_ID"] = str(DOMAIN_ID)
    env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    env.pop("ROS_LOCALHOST_ONLY", None)
    env.pop("ROS_STATIC_PEERS", None)
    env["RISKMERGE_BIN_DIR"] = str(bags.binary("sim_bridge").parent)
    env.setdefault("RUST_LOG", "info")
    return env


def late_static_reader(log: Path, proc: subprocess.Popen) -> dict[str, Any]:
    """Once sim_bridge has published /tf_static (it logs `waiting for the other nodes` after
    that), a Cyclone participant reads rt/tf_static reliable + transient local, keep last 1
    (tf2's StaticListenerQoS): the sample must come, from history."""
    from cyclonedds.core import Policy, Qos
    from cyclonedds.domain import DomainParticipant
    from cyclonedds.sub import DataReader
    from cyclonedds.topic import Topic
    from cyclonedds.util import duration

    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and proc.poll() is None:
        if log.exists() and "waiting for the other nodes" in log.read_text():
            break
        time.sleep(0.05)
    joined = time.monotonic()
    qos = Qos(Policy.Reliability.Reliable(duration(milliseconds=100)),
              Policy.Durability.TransientLocal, Policy.History.KeepLast(1), dds.XCDR1)
    dp = DomainParticipant(DOMAIN_ID)
    reader = DataReader(dp, Topic(dp, "rt/tf_static", dds.TYPES["tf2_msgs/TFMessage"]),
                        qos=qos)
    got: list = []
    offered: list = []
    while time.monotonic() < joined + 30 and not got:
        got.extend(m for m in reader.take(N=10) if hasattr(m, "transforms"))
        if not offered:
            for h in reader.get_matched_publications():
                d = reader.get_matched_publication_data(h)
                if d is not None:
                    offered.append(d.qos)
        time.sleep(0.02)
    out = {"samples": got, "offered": offered}
    dp.__del__()  # leave now (see test_faults.Hostile.close)
    return out


@pytest.fixture(scope="module")
def run(tmp_path_factory) -> dict[str, Any]:
    for n in ("sim_bridge", "perception", "risk_assessment", "planner", "controller",
              "recorder"):
        bags.binary(n)
    out = tmp_path_factory.mktemp("frames")
    logs = out / "logs"
    x, y, yaw = ODOM_ORIGIN
    moved = (f"-p sensors:odometry.odom_origin.x_m:={x} -p sensors:odometry.odom_origin.y_m:={y}"
             f" -p sensors:odometry.odom_origin.yaw_rad:={yaw}")
    p = subprocess.Popen([bags.MERGE, "--no-build", "--clock", "lockstep", "--perception",
                          "sensors", *bags.RUN, "--bag-dir", out, "--bag-name", "frames",
                          "--log-dir", logs, "--node-args", "sim_bridge", moved],
                         env=frames_env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True, start_new_session=True)
    try:
        static = late_static_reader(logs / "sim_bridge.log", p)
        stdout, stderr = p.communicate(timeout=600)
    finally:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGINT)
            p.communicate(timeout=30)
    assert p.returncode == 0, stdout + stderr
    summary = json.loads(next(ln for ln in stdout.splitlines()
                              if ln.startswith("summary: "))[len("summary: "):])
    report = json.loads((logs / "recorder.out").read_text().strip().splitlines()[-1])
    bag = Path(report["bag"])
    return {"summary": summary, "report": report, "bag": bag, "static": static,
            "decoded": bags.decode_with_mcap_ros2(bags.mcap_file(bag))}


def bag_info(bag: Path) -> dict[str, dict[str, Any]]:
    info = json.loads(subprocess.run([bags.binary("riskmerge"), "bag", "info", "--json", bag],
                                     check=True, capture_output=True, text=True).stdout)
    return {t["topic"]: t for t in info["topics"]}


def test_frames_are_recorded_with_jazzy_hashes_and_tf2_qos(run: dict[str, Any]) -> None:
    s, report = run["summary"], run["report"]
    assert s["completed_run"] and s["clock_mode"] == "lockstep", s
    bags.assert_nothing_lost(report, s)
    counts = report["counts"]
    # rosbags reads the directory (checking each recorded hash against the schema it parses).
    assert dict(bags.check_with_rosbags(run["bag"])) == {t: n for t, n in counts.items() if n}
    jazzy = get_typestore(Stores.ROS2_JAZZY)
    topics = bag_info(run["bag"])
    for topic, typ in (("/odom", "nav_msgs/msg/Odometry"), ("/tf", "tf2_msgs/msg/TFMessage"),
                       ("/tf_static", "tf2_msgs/msg/TFMessage")):
        t = topics[topic]
        assert t["type"] == typ and t["type_hash"] == jazzy.hash_rihs01(typ), t
        assert t["publishers"] == 1 and t["reliable"] is True, t
        assert t["transient_local"] is (topic == "/tf_static"), t
    steps = s["steps"]
    for topic in ("/odom", "/tf"):
        assert steps + 1 <= counts[topic] <= steps + 1 + s["resends"], (topic, counts, steps)
    assert counts["/tf_static"] == 1


def test_static_frames_are_the_mounts_and_reach_a_late_cyclone_reader(
        run: dict[str, Any]) -> None:
    [msg] = run["decoded"]["/tf_static"]
    late = run["static"]["samples"]
    assert len(late) == 1, "the late-joining reader got no /tf_static from history"
    from cyclonedds.core import Policy
    [offered] = run["static"]["offered"]
    assert offered[Policy.Durability] == Policy.Durability.TransientLocal, offered
    assert isinstance(offered[Policy.Reliability], Policy.Reliability.Reliable), offered
    for m in (msg, late[0]):
        by_child = {t.child_frame_id: t for t in m.transforms}
        assert len(by_child) == len(m.transforms) == 7
        assert {t.header.frame_id for t in m.transforms} == {"base_link"}
        for side in ("front", "rear", "left", "right"):
            mount = SENSORS["radars"][side]["mount"]
            t = by_child[f"radar_{side}"].transform
            assert (t.translation.x, t.translation.y, t.translation.z) == (
                mount["x_m"], mount["y_m"], 0.0), side
            assert abs(angle_diff(yaw_of(t.rotation), mount["yaw_rad"])) < 1e-12, side
        for f in ("camera_left", "camera_right", "gps"):
            t = by_child[f].transform
            assert (t.translation.x, t.translation.y, t.translation.z) == (0.0, 0.0, 0.0), f
            assert Rotation.from_quat([t.rotation.x, t.rotation.y, t.rotation.z,
                                       t.rotation.w]).magnitude() == 0.0, f


def truth_by_stamp(decoded: dict[str, list]) -> dict[int, Any]:
    out = {}
    for m in decoded["/sim/ground_truth"]:
        [av] = [v for v in m.vehicles if v.is_av]
        out[ns(m.header.stamp)] = av
    return out


def check_tf_against_truth(decoded: dict[str, list], origin: tuple[float, float, float]) -> int:
    """Every /tf: map -> odom is `origin`; composed with odom -> base_link it is the AV's
    ground-truth pose of that stamp. Returns the number of stamps checked."""
    truth = truth_by_stamp(decoded)
    checked = set()
    for m in decoded["/tf"]:
        [mo, ob] = m.transforms
        assert (mo.header.frame_id, mo.child_frame_id) == ("map", "odom")
        assert (ob.header.frame_id, ob.child_frame_id) == ("odom", "base_link")
        k = ns(mo.header.stamp)
        assert ns(ob.header.stamp) == k
        t = mo.transform
        assert (t.translation.x, t.translation.y, t.translation.z) == (origin[0], origin[1], 0.0)
        assert abs(angle_diff(yaw_of(t.rotation), origin[2])) < 1e-12
        p, r = compose(mo.transform, ob.transform)
        av = truth[k]
        assert abs(p[0] - av.x_m) < 1e-9 and abs(p[1] - av.y_m) < 1e-9 and abs(p[2]) < 1e-12, (
            p, av.x_m, av.y_m)
        v = r.apply([1.0, 0.0, 0.0])
        assert abs(angle_diff(math.atan2(v[1], v[0]), av.heading_rad)) < 1e-9
        assert abs(v[2]) < 1e-12  # no roll or pitch
        checked.add(k)
    assert checked == set(truth), "a step without /tf"
    return len(checked)


def test_odom_to_base_link_after_map_to_odom_is_the_ground_truth_pose(
        run: dict[str, Any]) -> None:
    assert check_tf_against_truth(run["decoded"], ODOM_ORIGIN) > 300


def check_odom(decoded: dict[str, list]) -> tuple[list[float], list[float], list[Any]]:
    """/odom against /tf (its pose is odom -> base_link of the same stamp) and the ground
    truth; returns the speed and yaw-rate errors (reported − true) and the messages."""
    tf = {ns(m.transforms[1].header.stamp): m.transforms[1].transform for m in decoded["/tf"]}
    truth = truth_by_stamp(decoded)
    stamps = sorted(truth)
    prev = {b: a for a, b in zip(stamps, stamps[1:])}
    dv, dw = [], []
    msgs = decoded["/odom"]
    for o in msgs:
        assert (o.header.frame_id, o.child_frame_id) == ("odom", "base_link")
        k = ns(o.header.stamp)
        pose, t = o.pose.pose, tf[k]
        assert (pose.position.x, pose.position.y, pose.position.z) == (
            t.translation.x, t.translation.y, t.translation.z)
        q, tq = pose.orientation, t.rotation
        assert (q.x, q.y, q.z, q.w) == (tq.x, tq.y, tq.z, tq.w)
        assert list(o.pose.covariance) == [0.0] * 36
        tw = o.twist.twist
        assert (tw.linear.y, tw.linear.z, tw.angular.x, tw.angular.y) == (0.0, 0.0, 0.0, 0.0)
        dv.append(tw.linear.x - truth[k].speed_mps)
        if k in prev:
            a, b = truth[prev[k]], truth[k]
            dw.append(tw.angular.z - (b.heading_rad - a.heading_rad) / ((k - prev[k]) * 1e-9))
    return dv, dw, msgs


def test_odom_carries_the_pose_and_the_noisy_wheel_odometry(run: dict[str, Any]) -> None:
    dv, dw, msgs = check_odom(run["decoded"])
    sv, sw = SENSORS["odometry"]["speed_sd_mps"], SENSORS["odometry"]["yaw_rate_sd_radps"]
    for o in msgs:
        c = list(o.twist.covariance)
        diag = [c[i] for i in (0, 7, 14, 21, 28, 35)]
        assert math.isclose(diag[0], sv * sv, rel_tol=1e-12) and diag[1] == 1e6, diag
        assert diag[2:5] == [0.0, 0.0, 0.0] and math.isclose(diag[5], sw * sw, rel_tol=1e-12)
        assert sum(1 for v in c if v != 0.0) == 3
    # The noise is the configured one: zero mean, standard deviations within 20 %.
    for errs, sd in ((dv, sv), (dw, sw)):
        n = len(errs)
        assert n > 300
        assert abs(float(np.mean(errs))) < 4 * sd / math.sqrt(n), (np.mean(errs), sd)
        assert 0.8 * sd < float(np.std(errs)) < 1.2 * sd, (np.std(errs), sd)


def test_perception_reads_the_odometry(run: dict[str, Any]) -> None:
    """Perception's only source of the ego speed is /odom: once it has heard every sensor, no
    Surroundings lists a stale stream (the odometry's is `base_link`), and its speed follows
    the truth."""
    sur = run["decoded"]["/perception/surroundings"]
    truth = truth_by_stamp(run["decoded"])
    first = ns(sur[0].header.stamp)
    late = [x for x in sur if ns(x.header.stamp) > first + 1_000_000_000]
    assert late and not [list(x.stale_sensors) for x in late if list(x.stale_sensors)]
    errs = [x.ego_speed_mps - truth[ns(x.header.stamp)].speed_mps for x in late]
    assert max(abs(e) for e in errs) < 0.5, max(abs(e) for e in errs)


@pytest.mark.parametrize("name", bags.SAMPLE_NAMES)
def test_sample_bags_hold_the_frames_and_the_wheel_odometry(name: str) -> None:
    """The committed sample bags (sensors-mode runs): identity map -> odom, the ground truth
    pose, the static frames once, and /odom every step with the pose of /tf and the wheel
    odometry's twist (the configured variances, errors of the configured size)."""
    bag = bags.SAMPLES / name
    decoded = bags.decode_with_mcap_ros2(bags.mcap_file(bag))
    topics = bag_info(bag)
    assert topics["/tf_static"]["count"] == 1 and topics["/tf_static"]["transient_local"]
    assert len(decoded["/tf_static"][0].transforms) == 7
    assert check_tf_against_truth(decoded, (0.0, 0.0, 0.0)) > 300
    dv, dw, msgs = check_odom(decoded)
    assert len(msgs) == topics["/tf"]["count"] == topics["/sim/ground_truth"]["count"]
    sv, sw = SENSORS["odometry"]["speed_sd_mps"], SENSORS["odometry"]["yaw_rate_sd_radps"]
    for o in msgs:
        c = list(o.twist.covariance)
        assert math.isclose(c[0], sv * sv, rel_tol=1e-12) and c[7] == 1e6
        assert math.isclose(c[35], sw * sw, rel_tol=1e-12)
        assert sum(1 for v in c if v != 0.0) == 3
    # Noise of the configured size (a sample of ~500 steps: within 25 %).
    for errs, sd in ((dv, sv), (dw, sw)):
        assert 0.75 * sd < float(np.std(errs)) < 1.25 * sd, (name, np.std(errs), sd)
