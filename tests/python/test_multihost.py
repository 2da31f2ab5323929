"""Two "hosts" on one machine: risk_assessment in its own network namespace, linked to the
rest of the suite by a veth pair (issue 7, item 7).

The namespace has its own loopback, so the only way between the risk node and the others
is the veth link: every node is told about the other side with `ROS_STATIC_PEERS` (our
participant then also uses the interface that routes to the peer; discovery is multicast on
it, as on a real LAN). The lockstep run's summary must equal the in-process runner's, and
the other nodes' DDS discovery must have seen the risk node's participant at the
namespace's address.

Needs root (CAP_NET_ADMIN) and iproute2; otherwise the test is skipped with the reason.
How to run nodes on two real machines: README, "Running nodes on two machines".
"""

from __future__ import annotations

import os
import shutil
import subprocess
import time
import uuid

import pytest

import test_nodes as nodes

HOST_IP, NS_IP = "10.231.0.1", "10.231.0.2"


def sh(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(list(args), capture_output=True, text=True, check=False)


def must_run() -> bool:
    return os.environ.get("CI") == "true" or os.environ.get("RISKMERGE_REQUIRE_NETNS") == "1"


def skip_or_fail(why: str) -> None:
    if must_run() and os.geteuid() == 0:
        pytest.fail(why)
    pytest.skip(why)


@pytest.fixture
def netns():
    if os.geteuid() != 0:
        pytest.skip("needs root to create a network namespace (ip netns add)")
    if shutil.which("ip") is None:
        skip_or_fail("needs iproute2 (`ip`)")
    tag = uuid.uuid4().hex[:6]
    ns, host_if, ns_if = f"rm{tag}", f"rmh{tag}", f"rmn{tag}"
    r = sh("ip", "netns", "add", ns)
    if r.returncode != 0:
        skip_or_fail(f"cannot create a network namespace here: {r.stderr.strip()}")
    try:
        for cmd in (["ip", "link", "add", host_if, "type", "veth", "peer", "name", ns_if],
                    ["ip", "link", "set", ns_if, "netns", ns],
                    ["ip", "addr", "add", f"{HOST_IP}/24", "dev", host_if],
                    ["ip", "link", "set", host_if, "up"],
                    ["ip", "netns", "exec", ns, "ip", "addr", "add", f"{NS_IP}/24", "dev", ns_if],
                    ["ip", "netns", "exec", ns, "ip", "link", "set", ns_if, "up"],
                    ["ip", "netns", "exec", ns, "ip", "link", "set", "lo", "up"]):
            r = sh(*cmd)
            assert r.returncode == 0, (cmd, r.stderr)
        yield ns
    finally:
        sh("ip", "link", "del", host_if)
        sh("ip", "netns", "del", ns)


def test_risk_node_in_its_own_namespace_over_veth(netns: str):
    condition, strategy, seed = "near-congested", "risk", 3
    e = nodes.env()
    e["ROS_STATIC_PEERS"] = NS_IP
    e["RISKMERGE_WRAP_risk_assessment"] = f"ip netns exec {netns} env ROS_STATIC_PEERS={HOST_IP}"
    e["RUST_LOG"] = "warn,rustdds::discovery::discovery_db=info"
    # Ground truth, as the in-process reference (nodes.in_process) runs.
    p = subprocess.run([str(nodes.MERGE), "--no-build", "--no-record", "--clock", "lockstep",
                        "--perception", "ground-truth",
                        "--warm-up", "20", "--duration", "40", "--seed", str(seed),
                        "--condition", condition, "--strategy", strategy],
                       env=e, capture_output=True, text=True, timeout=600,
                       start_new_session=True)
    assert p.returncode == 0, p.stdout + p.stderr
    dds_run = nodes.summary_of(p.stdout)
    ref = nodes.in_process(condition, strategy, seed)
    assert ref["events"] >= 1, ref
    for key in ["run", "outcome", "steps", "final_state", "events"]:
        assert dds_run[key] == ref[key], (key, dds_run[key], ref[key])
    # (missed_steps counts real-time deadlines only: always 0 in lockstep, not asserted.)
    # No command refused and no node silent on /diagnostics during the run.
    assert dds_run["rejected_commands"] == 0 and dds_run["silent_nodes"] == [], dds_run
    logs = nodes.log_dir_of(p.stdout)
    planner_log = (logs / "planner.log").read_text()
    assert f"UdpV4({NS_IP}:" in planner_log, "the planner never discovered the risk node's " \
        f"participant at {NS_IP}:\n{planner_log[-3000:]}"


def demo() -> str:
    return str(nodes.BIN_DIR / "riskmerge_ros_demo")


def wildcard_udp_ports(pid: int) -> list[str]:
    """The UDP sockets of process `pid` bound to the wildcard address (`ss -ulpn`)."""
    r = sh("ss", "-H", "-ulpn")
    return [line.split()[3] for line in r.stdout.splitlines()
            if f"pid={pid}," in line and line.split()[3].startswith(("0.0.0.0:", "*:"))]


def inject_from_second_host(netns: str, listener_prefix: list[str], domain: str,
                            listener_range: str = "LOCALHOST") -> tuple[int, list[str]]:
    """A listener on /control/command on this side with `listener_range` discovery; a
    talker on the second host (the namespace) that knows this host as a static peer
    publishes /control/command for 15 s. Returns how many samples the listener received,
    and the listener's UDP sockets bound to the wildcard address (seen 3 s after its
    start)."""
    remap = ["--ros-args", "-r", "/risk/merge:=/control/command"]
    e = dict(os.environ, ROS_DOMAIN_ID=domain, ROS_AUTOMATIC_DISCOVERY_RANGE=listener_range,
             RUST_LOG="warn")
    e.pop("ROS_STATIC_PEERS", None)
    listener = subprocess.Popen(listener_prefix + [demo(), "listen", "--count", "5",
                                                  "--timeout-s", "20"] + remap,
                                env=e, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                text=True)
    te = dict(e, ROS_STATIC_PEERS=HOST_IP, ROS_AUTOMATIC_DISCOVERY_RANGE="SUBNET")
    talker = subprocess.Popen(["ip", "netns", "exec", netns, demo(), "talk", "--count", "750",
                               "--period-ms", "20"] + remap,
                              env=te, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                              text=True)
    try:
        time.sleep(3.0)
        wildcard = wildcard_udp_ports(listener.pid)
        out, _err = listener.communicate(timeout=60)
    finally:
        for p in (listener, talker):
            if p.poll() is None:
                p.kill()
                p.wait()
    return sum(1 for line in out.splitlines() if line.startswith("{")), wildcard


def test_localhost_range_binds_the_wildcard_but_a_standard_peer_injects_nothing(netns: str):
    """The exposure as measured (RustDDS 0.15): the listener's DDS sockets are bound to
    0.0.0.0 (reachable from the veth side), yet a standard DDS talker on the second host
    that names this host as a static peer gets none of its /control/command samples
    delivered in 15 s: a LOCALHOST participant discovers and advertises loopback only. What
    remains is a hand-crafted RTPS packet to the open ports: README "Network exposure"."""
    domain = str(60 + os.getpid() % 40)
    got, wildcard = inject_from_second_host(netns, [], domain)
    assert wildcard, "no UDP socket bound to 0.0.0.0 (does RustDDS bind loopback now? " \
        "update the README's \"Network exposure\" and participant.rs)"
    assert got == 0, f"{got} sample(s) from the second host reached a LOCALHOST listener"


def test_a_loopback_only_namespace_is_unreachable(netns: str):
    """The recipe: the suite in a network namespace with only `lo` (`unshare -n` / `ip netns
    exec`). Checked against a listener that the second host *does* reach (SUBNET discovery,
    no namespace: the injection arrives), the same listener inside the namespace gets
    nothing."""
    if shutil.which("unshare") is None:
        skip_or_fail("needs unshare (util-linux)")
    domain = str(60 + os.getpid() % 40)
    reached, _ = inject_from_second_host(netns, [], domain, "SUBNET")
    assert reached >= 1, "the second host reaches no SUBNET listener: the check below proves nothing"
    prefix = ["unshare", "-n", "sh", "-c", "ip link set lo up && exec \"$0\" \"$@\""]
    got, _ = inject_from_second_host(netns, prefix, domain, "SUBNET")
    assert got == 0, f"{got} sample(s) from the second host reached the isolated listener"
