"""The Autoware adapter (issue 16 item 6): Autoware's messages in, the suite's risk out.

A recorded lockstep run of the whole suite with ground-truth perception holds, per step, the
simulator's ground truth (`/sim/ground_truth`: every vehicle's centre, heading, speed,
acceleration, size), the `Surroundings` sim_bridge built from it and the `MergeRisk` that
`risk_assessment` computed. Here each step's ground truth is turned, in Python, into what
Autoware publishes — `/localization/kinematic_state` (`nav_msgs/Odometry`, pose in `map`,
twist in `base_link`), `/localization/acceleration` and
`/perception/object_recognition/objects` (`autoware_perception_msgs/PredictedObjects` in
`map`: UUIDs, bounding boxes, twist and acceleration) — and written by Cyclone DDS (PyPI
`cyclonedds`, IDL types built from the .msg files by test_dds_interop) with the recorded
`/clock` into `autoware_adapter` + `risk_assessment`, one step at a time (lockstep: each step
is written once the previous step's `MergeRisk` came back).

Oracle: the recorded `MergeRisk` of the same stamp, computed by the suite's own
ground-truth perception (sim_bridge's, crates/run/src/source.rs) — independent of the
adapter and of the messages built here. Every field that depends on the surroundings must
agree (vehicle seen, gap, speeds, accelerations, remaining distance, prior, likelihoods,
posterior, TTC, the rule): to 1e-9 relative, for the rounding of the yaw carried as a
quaternion (it only moves a footprint's lateral extent by ~1e-16 m); in practice every
posterior is bit-identical (merge_congested: 548 steps, 1096 of 1096 side posteriors). Ground
truth counts a vehicle in its target lane from the first step of its lane change (its turn
signal); the adapter has only the object's heading, and counts an object whose heading turned
away from its lane's centre in the lane it turns to (`lane_change_heading_rad` = 0, the
shipped default) — without that rule 52 of 548 steps of merge_congested name another lead.

The check is not vacuous: the same replay with every object moved 0.5 m forward, and with
the object list relabelled so that the lead and lag lanes are swapped (objects mirrored
about the target lane's marking), disagrees with the recording on many steps.

That run is recorded here, once per condition, with launch-scripts/merge.sh (the command
the sample bags were made with before they became sensors-mode runs, issue 20 item 2:
`--perception ground-truth --clock lockstep --strategy risk --seed 1 --warm-up 120
--duration 60`): the committed sample bags hold perception's estimates from the simulated
sensors, whose MergeRisk the adapter, given exact objects, does not reproduce. The suite runs
in its own namespace (`/gt_oracle`), so its topics never match the replay's writers and
readers even while DDS still remembers its participants.

Domains: 1 + pid % 9 (this test's own range), Cyclone's loopback configuration of
test_dds_interop.
"""

from __future__ import annotations

import math
import os
import signal
import subprocess
import time
from pathlib import Path
from typing import Any

import pytest

import test_dds_interop as dds

REPO = Path(__file__).resolve().parents[2]
CONFIG = REPO / "config"
BIN_DIR = Path(os.environ.get("RISKMERGE_BIN_DIR", REPO / "target" / "debug"))
DOMAIN_ID = 1 + os.getpid() % 9
MERGE = REPO / "launch-scripts" / "merge.sh"
ORACLE_NS = "/gt_oracle"
ORACLE_RUN = ["--perception", "ground-truth", "--clock", "lockstep", "--strategy", "risk",
              "--seed", "1", "--warm-up", "120", "--duration", "60"]

TYPES = dds.TYPES
Odometry = TYPES["nav_msgs/Odometry"]
Accel = TYPES["geometry_msgs/AccelWithCovarianceStamped"]
Objects = TYPES["autoware_perception_msgs/PredictedObjects"]
Object = TYPES["autoware_perception_msgs/PredictedObject"]
Clock = TYPES["rosgraph_msgs/Clock"]
MergeRisk = TYPES["riskmerge_msgs/MergeRisk"]
Time = TYPES["builtin_interfaces/Time"]
Header = TYPES["std_msgs/Header"]
UUID = TYPES["unique_identifier_msgs/UUID"]
Classification = TYPES["autoware_perception_msgs/ObjectClassification"]
Kinematics = TYPES["autoware_perception_msgs/PredictedObjectKinematics"]
Shape = TYPES["autoware_perception_msgs/Shape"]
Polygon = TYPES["geometry_msgs/Polygon"]
Vector3 = TYPES["geometry_msgs/Vector3"]
Point = TYPES["geometry_msgs/Point"]
Quaternion = TYPES["geometry_msgs/Quaternion"]
Pose = TYPES["geometry_msgs/Pose"]
PoseCov = TYPES["geometry_msgs/PoseWithCovariance"]
Twist = TYPES["geometry_msgs/Twist"]
TwistCov = TYPES["geometry_msgs/TwistWithCovariance"]
AccelMsg = TYPES["geometry_msgs/Accel"]
AccelCov = TYPES["geometry_msgs/AccelWithCovariance"]

# Fields of a SideRisk that depend on the surroundings (track_id is the adapter's own
# numbering of the UUIDs; av_* and threshold come along).
SIDE_FIELDS = ["vehicle_seen", "gap_m", "av_speed_mps", "av_accel_mps2", "other_speed_mps",
               "other_accel_mps2", "remaining_distance_m", "speed_dif_mps", "prior",
               "lik_risky", "lik_safe", "posterior", "posterior_rule", "ttc_s", "ttc_finite",
               "conflict"]
REL_TOL = 1e-9
TARGET_LANE = 1          # the merge scenario's (config/perception.param.yaml's target_lane)
LANE_WIDTH_M = 3.7       # config/map/merge.param.yaml


def ns(t: Any) -> int:
    return t.sec * 1_000_000_000 + t.nanosec


def stamp(k: int) -> Any:
    return Time(sec=k // 1_000_000_000, nanosec=k % 1_000_000_000)


_ORACLES: dict[str, Path] = {}


def oracle_bag(tmp_root: Path, condition: str) -> Path:
    """The bag of a lockstep ground-truth run of `condition` (recorded once per session)."""
    if condition in _ORACLES:
        return _ORACLES[condition]
    for b in ("sim_bridge", "risk_assessment", "planner", "controller", "recorder"):
        if not (BIN_DIR / b).is_file():
            pytest.fail(f"{BIN_DIR / b} not found: cargo build --workspace --bins")
    out = tmp_root / f"oracle_{condition}"
    env = child_env()
    env["RISKMERGE_BIN_DIR"] = str(BIN_DIR)
    env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    env.pop("ROS_LOCALHOST_ONLY", None)
    env.pop("ROS_STATIC_PEERS", None)
    p = subprocess.run(
        [str(MERGE), "--no-build", "--condition", condition, *ORACLE_RUN,
         "--namespace", ORACLE_NS, "--domain", str(DOMAIN_ID), "--bag-dir", str(out),
         "--bag-name", "run", "--log-dir", str(out / "logs")],
        env=env, capture_output=True, text=True, timeout=600, start_new_session=True)
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
    assert '"completed_run":true' in p.stdout, p.stdout[-3000:]
    _ORACLES[condition] = out / "run"
    return out / "run"


def recorded(bag: Path) -> tuple[list[int], dict[int, Any], dict[int, Any]]:
    """The bag's /clock stamps, ground truth and MergeRisk by stamp (ns) (topics in the
    oracle run's namespace)."""
    from mcap_ros2.reader import read_ros2_messages
    files = sorted(bag.glob("*.mcap"))
    clock_t, gt_t, risk_t = (f"{ORACLE_NS}/clock", f"{ORACLE_NS}/sim/ground_truth",
                             f"{ORACLE_NS}/risk/merge")
    clock, gt, risk = [], {}, {}
    for f in files:
        for m in read_ros2_messages(str(f), topics=[clock_t, gt_t, risk_t]):
            r = m.ros_msg
            if m.channel.topic == clock_t:
                clock.append(ns(r.clock))
            elif m.channel.topic == gt_t:
                gt[ns(r.header.stamp)] = r
            else:
                risk[ns(r.header.stamp)] = r
    return clock, gt, risk


def quaternion(yaw: float) -> Any:
    return Quaternion(x=0.0, y=0.0, z=math.sin(yaw / 2.0), w=math.cos(yaw / 2.0))


def pose(x: float, y: float, yaw: float) -> Any:
    return Pose(position=Point(x=x, y=y, z=0.0), orientation=quaternion(yaw))


def vec(x: float = 0.0, y: float = 0.0) -> Any:
    return Vector3(x=x, y=y, z=0.0)


ZERO36 = [0.0] * 36


def autoware_messages(k: int, state: Any, shift_m: float = 0.0, mirror: bool = False):
    """Odometry, acceleration and objects of one ground-truth step, as Autoware writes them.
    `shift_m` moves every object forward, `mirror` reflects them about the target lane's
    left marking (the broken mappings the test must notice)."""
    av = next(v for v in state.vehicles if v.is_av)
    t = stamp(k)
    odom = Odometry(
        header=Header(stamp=t, frame_id="map"), child_frame_id="base_link",
        pose=PoseCov(pose=pose(av.x_m, av.y_m, av.heading_rad), covariance=ZERO36),
        twist=TwistCov(twist=Twist(linear=vec(av.speed_mps), angular=vec()),
                       covariance=ZERO36))
    acc = Accel(header=Header(stamp=t, frame_id="base_link"),
                accel=AccelCov(accel=AccelMsg(linear=vec(av.accel_mps2), angular=vec()),
                               covariance=ZERO36))
    marking = (TARGET_LANE + 0.5) * LANE_WIDTH_M
    objects = []
    for v in state.vehicles:
        if v.is_av:
            continue
        y = 2.0 * marking - v.y_m if mirror else v.y_m
        heading = -v.heading_rad if mirror else v.heading_rad
        objects.append(Object(
            object_id=UUID(uuid=list(v.id.to_bytes(4, "little")) + [0x52, 0x4D] + [0] * 10),
            existence_probability=1.0,
            classification=[Classification(label=1, probability=1.0)],  # CAR
            kinematics=Kinematics(
                initial_pose_with_covariance=PoseCov(pose=pose(v.x_m + shift_m, y, heading),
                                                     covariance=ZERO36),
                initial_twist_with_covariance=TwistCov(
                    twist=Twist(linear=vec(v.speed_mps), angular=vec()), covariance=ZERO36),
                initial_acceleration_with_covariance=AccelCov(
                    accel=AccelMsg(linear=vec(v.accel_mps2), angular=vec()),
                    covariance=ZERO36),
                predicted_paths=[]),
            shape=Shape(type=0, footprint=Polygon(points=[]),
                        dimensions=Vector3(x=v.length_m, y=v.width_m, z=1.5))))
    return odom, acc, Objects(header=Header(stamp=t, frame_id="map"), objects=objects)


def child_env() -> dict[str, str]:
    env = dds.child_env()
    env["ROS_DOMAIN_ID"] = str(DOMAIN_ID)
    env.setdefault("RUST_LOG", "info")
    return env


class Replay:
    """autoware_adapter + risk_assessment as processes, and the Cyclone writers/reader."""

    def __init__(self, tmp: Path, name: str) -> None:
        from cyclonedds.domain import DomainParticipant
        from cyclonedds.pub import DataWriter
        from cyclonedds.sub import DataReader
        from cyclonedds.topic import Topic

        for b in ("autoware_adapter", "risk_assessment"):
            if not (BIN_DIR / b).is_file():
                pytest.fail(f"{BIN_DIR / b} not found: cargo build -p riskmerge_autoware_adapter "
                            "-p riskmerge_risk_assessment --bins, and set RISKMERGE_BIN_DIR")
        suite = ["--params-file", str(CONFIG / "suite.param.yaml")]
        self.logs = [tmp / f"{name}.adapter.log", tmp / f"{name}.risk.log"]
        self.procs = [
            subprocess.Popen(
                [str(BIN_DIR / "autoware_adapter"), "--ros-args", *suite,
                 "--params-file", str(CONFIG / "map" / "merge.param.yaml"),
                 "--params-file", str(CONFIG / "autoware_adapter.param.yaml")],
                env=child_env(), stdout=subprocess.DEVNULL,
                stderr=self.logs[0].open("w"), start_new_session=True),
            subprocess.Popen(
                [str(BIN_DIR / "risk_assessment"), "--ros-args", *suite,
                 "--params-file", str(CONFIG / "risk_assessment.param.yaml")],
                env=child_env(), stdout=subprocess.DEVNULL,
                stderr=self.logs[1].open("w"), start_new_session=True),
        ]
        self.dp = DomainParticipant(DOMAIN_ID)
        q = dds.RELIABLE
        w = lambda topic, ty: DataWriter(self.dp, Topic(self.dp, f"rt{topic}", ty), qos=q)
        self.clock = w("/clock", Clock)
        self.odom = w("/localization/kinematic_state", Odometry)
        self.acc = w("/localization/acceleration", Accel)
        self.objects = w("/perception/object_recognition/objects", Objects)
        self.risk = DataReader(self.dp, Topic(self.dp, "rt/risk/merge", MergeRisk), qos=q)

    def wait_matched(self, timeout_s: float = 30.0) -> None:
        """Until both nodes' readers and writers are matched with ours."""
        deadline = time.monotonic() + timeout_s
        writers = (self.clock, self.odom, self.acc, self.objects)
        while time.monotonic() < deadline:
            if (all(len(w.get_matched_subscriptions()) >= 1 for w in writers)
                    and len(self.risk.get_matched_publications()) >= 1):
                time.sleep(0.5)
                return
            self.check_alive()
            time.sleep(0.1)
        pytest.fail("the nodes did not match the Cyclone writers: " + self.tail())

    def check_alive(self) -> None:
        for p in self.procs:
            if p.poll() is not None:
                pytest.fail(f"a node exited ({p.returncode}): " + self.tail())

    def tail(self) -> str:
        return " | ".join(f.read_text()[-1500:] for f in self.logs if f.exists())

    def step(self, k: int, msgs: tuple, timeout_s: float = 10.0) -> Any:
        """Writes one step (clock, ego state, then the objects) and returns its MergeRisk."""
        odom, acc, objects = msgs
        self.clock.write(Clock(clock=stamp(k)))
        self.acc.write(acc)
        self.odom.write(odom)
        time.sleep(0.002)  # the ego state before the objects that start the cycle
        self.objects.write(objects)
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            for r in self.risk.take(N=16):
                if ns(r.header.stamp) == k:
                    return r
            time.sleep(0.001)
        self.check_alive()
        pytest.fail(f"no MergeRisk for stamp {k} within {timeout_s} s: " + self.tail())

    def close(self) -> None:
        for p in self.procs:
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGINT)
        for p in self.procs:
            try:
                p.wait(timeout=15)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait(timeout=10)
        dp, self.dp = self.dp, None
        if dp is not None:
            dp.__del__()


def differences(got: Any, want: Any) -> list[str]:
    out = []
    for side in ("lead", "lag"):
        g, w = getattr(got, side), getattr(want, side)
        for f in SIDE_FIELDS:
            a, b = getattr(g, f), getattr(w, f)
            if isinstance(b, float):
                same = (a == b) or (math.isfinite(a) and math.isfinite(b)
                                    and abs(a - b) <= REL_TOL * max(1.0, abs(b)))
            else:
                same = a == b
            if not same:
                out.append(f"{side}.{f}: {a!r} != {b!r}")
    for f in ("safe_to_merge", "risk_status", "threshold"):
        if getattr(got, f) != getattr(want, f):
            out.append(f"{f}: {getattr(got, f)!r} != {getattr(want, f)!r}")
    return out


def replay(tmp: Path, name: str, bag: Path, limit: int | None = None, **broken) -> dict:
    clock, gt, risk = recorded(bag)
    steps = [k for k in clock if k in gt and k in risk][:limit]
    assert len(steps) > 100, (bag, len(steps))
    r = Replay(tmp, name)
    try:
        r.wait_matched()
        bad: dict[int, list[str]] = {}
        seen = {"lead": 0, "lag": 0}
        for k in steps:
            got = r.step(k, autoware_messages(k, gt[k], **broken))
            d = differences(got, risk[k])
            if d:
                bad[k] = d
            for side in seen:
                seen[side] += bool(getattr(risk[k], side).vehicle_seen)
    finally:
        r.close()
    return {"steps": len(steps), "bad": bad, "seen": seen}


@pytest.fixture(scope="module")
def oracle_root(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("oracles")


@pytest.mark.parametrize("condition", ["congested", "near-congested"])
def test_posteriors_from_autoware_objects_equal_the_ground_truth_runs(
        tmp_path: Path, oracle_root: Path, condition: str) -> None:
    out = replay(tmp_path, "faithful", oracle_bag(oracle_root, condition))
    # The run has both sides to compare (not a lane with nobody in it).
    assert out["seen"]["lead"] > 50 and out["seen"]["lag"] > 50, out["seen"]
    first = sorted(out["bad"].items())[:5]
    assert not out["bad"], f'{len(out["bad"])} of {out["steps"]} steps differ, e.g. {first}'


def test_a_broken_mapping_is_noticed(tmp_path: Path, oracle_root: Path) -> None:
    """The comparison is discriminating: objects 0.5 m off, or the lanes mirrored about the
    target lane's marking (lead/lag taken from the wrong lane), disagree on many steps."""
    bag = oracle_bag(oracle_root, "congested")
    shifted = replay(tmp_path, "shifted", bag, limit=150, shift_m=0.5)
    assert len(shifted["bad"]) > 0.5 * shifted["steps"], (len(shifted["bad"]), shifted["steps"])
    mirrored = replay(tmp_path, "mirrored", bag, limit=150, mirror=True)
    assert len(mirrored["bad"]) > 0.5 * mirrored["steps"], (len(mirrored["bad"]),
                                                           mirrored["steps"])
