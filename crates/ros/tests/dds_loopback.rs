//! Two DDS participants in one process on a private domain: typed pub/sub, remapping,
//! `/clock`, diagnostics, malformed samples. Each test uses its own topics.

use std::time::{Duration, Instant};

use riskmerge_msgs::RosMessage;
use riskmerge_msgs::diagnostic_msgs::msg::DiagnosticArray;
use riskmerge_msgs::rcl_interfaces::msg::Log;
use riskmerge_ros::diagnostics::DiagnosticsState;
use riskmerge_ros::{
    Check, ClockPublisher, DiscoveryRange, NodeHandle, RemapRule, RosContext, RosEnv, RosError,
    RosPublisher, RosSubscription, RosTime, Shutdown, SimClock, qos,
};
use serde::Serialize;
use serde::de::DeserializeOwned;

fn test_env() -> RosEnv {
    RosEnv {
        domain_id: 100 + (std::process::id() % 100) as u16,
        discovery_range: DiscoveryRange::Localhost,
        ..RosEnv::default()
    }
}

fn two_nodes(a: &str, b: &str, remaps_b: &[RemapRule]) -> (NodeHandle, NodeHandle) {
    let ctx_a = RosContext::new(test_env()).unwrap();
    let ctx_b = RosContext::new(test_env()).unwrap();
    (
        ctx_a.node(a, "/", &[]).unwrap(),
        ctx_b.node(b, "/", remaps_b).unwrap(),
    )
}

/// Publishes `msg` every 50 ms until `sub` yields a sample (or 10 s pass).
fn exchange<T>(publisher: &RosPublisher<T>, sub: &RosSubscription<T>, msg: &T) -> Option<T>
where
    T: RosMessage + Serialize + DeserializeOwned,
{
    let deadline = Instant::now() + Duration::from_secs(10);
    while Instant::now() < deadline {
        publisher.publish(msg.clone()).unwrap();
        std::thread::sleep(Duration::from_millis(50));
        if let Some((got, _)) = sub.take_latest() {
            return Some(got);
        }
    }
    None
}

#[test]
fn typed_messages_cross_participants() {
    let (mut a, mut b) = two_nodes("talker_t1", "listener_t1", &[]);
    let publisher = a
        .publisher::<DiagnosticArray>("/t1/diagnostics", qos::state())
        .unwrap();
    let sub = b
        .subscription::<DiagnosticArray>("/t1/diagnostics", qos::state())
        .unwrap();
    let mut state = DiagnosticsState::new("talker_t1", "hw");
    state.update(Check::warn("gps", "frozen").with("age_s", 2.5));
    let msg = state.to_message(RosTime::from_sec_nanosec(12, 34));
    let got = exchange(&publisher, &sub, &msg).expect("no sample within 10 s");
    assert_eq!(got, msg);
    assert_eq!(got.status[0].name, "talker_t1: gps");
    assert_eq!(got.status[0].level, 1);
    assert_eq!(sub.topic(), "/t1/diagnostics");
    assert!(publisher.published_count() >= 1);
}

#[test]
fn remapping_applies_to_subscriptions() {
    let rules = [RemapRule::new("in", "/t2/out")];
    let (mut a, mut b) = two_nodes("talker_t2", "listener_t2", &rules);
    let publisher = a.publisher::<Log>("/t2/out", qos::state()).unwrap();
    let sub = b.subscription::<Log>("in", qos::state()).unwrap();
    assert_eq!(sub.topic(), "/t2/out");
    let msg = Log {
        level: Log::ERROR,
        name: "talker_t2".to_owned(),
        msg: "remapped".to_owned(),
        ..Log::default()
    };
    let got = exchange(&publisher, &sub, &msg).expect("no sample within 10 s");
    assert_eq!(got.msg, "remapped");
    assert_eq!(b.resolve_topic("in").unwrap(), "/t2/out");
    assert_eq!(b.resolve_topic("other").unwrap(), "/other");
}

#[test]
fn sim_clock_follows_clock_topic() {
    let rules = [RemapRule::new("/clock", "/t3/clock")];
    let ctx_a = RosContext::new(test_env()).unwrap();
    let ctx_b = RosContext::new(test_env()).unwrap();
    let mut a = ctx_a.node("sim_t3", "/", &rules).unwrap();
    let mut b = ctx_b.node("node_t3", "/", &rules).unwrap();
    let clock_pub = ClockPublisher::new(&mut a).unwrap();
    assert_eq!(clock_pub.publisher().topic(), "/t3/clock");
    let sim = SimClock::new(&mut b).unwrap();
    assert_eq!(sim.now(), RosTime::ZERO, "zero before the first /clock");
    let shutdown = Shutdown::new();
    let deadline = Instant::now() + Duration::from_secs(10);
    let t = RosTime::from_sec_nanosec(5, 250_000_000);
    let mut first = None;
    while first.is_none() && Instant::now() < deadline {
        clock_pub.publish(t).unwrap();
        first = sim.wait_for_first(Duration::from_millis(50), &shutdown);
    }
    assert_eq!(first, Some(t));
    // Later values replace it; a jump back is counted.
    let later = RosTime::from_sec_nanosec(6, 0);
    let deadline = Instant::now() + Duration::from_secs(10);
    while sim.now() != later && Instant::now() < deadline {
        clock_pub.publish(later).unwrap();
        std::thread::sleep(Duration::from_millis(20));
    }
    assert_eq!(sim.now(), later);
    let back = RosTime::from_sec_nanosec(1, 0);
    let deadline = Instant::now() + Duration::from_secs(10);
    while sim.now() != back && Instant::now() < deadline {
        clock_pub.publish(back).unwrap();
        std::thread::sleep(Duration::from_millis(20));
    }
    assert_eq!(sim.now(), back);
    assert!(sim.backward_jumps() >= 1);
}

#[test]
fn one_topic_one_type_per_participant() {
    let ctx = RosContext::new(test_env()).unwrap();
    let mut n = ctx.node("typed_t4", "/", &[]).unwrap();
    let _p = n.publisher::<Log>("/t4/x", qos::state()).unwrap();
    let _s = n.subscription::<Log>("/t4/x", qos::state()).unwrap();
    match n.subscription::<DiagnosticArray>("/t4/x", qos::state()) {
        Err(RosError::TypeConflict {
            topic,
            existing,
            requested,
        }) => {
            assert_eq!(topic, "/t4/x");
            assert_eq!(existing, "rcl_interfaces::msg::dds_::Log_");
            assert_eq!(requested, "diagnostic_msgs::msg::dds_::DiagnosticArray_");
        }
        Err(e) => panic!("wrong error {e}"),
        Ok(_) => panic!("type conflict accepted"),
    }
    assert!(matches!(
        n.publisher::<Log>("bad//name", qos::state()),
        Err(RosError::Name(_))
    ));
}

/// Claims to be `rcl_interfaces/msg/Log` but serialises as one byte.
#[derive(Debug, Clone, PartialEq, Default, Serialize, serde::Deserialize)]
struct FakeLog {
    x: u8,
}

impl RosMessage for FakeLog {
    const TYPE_NAME: &'static str = Log::TYPE_NAME;
    const DDS_TYPE_NAME: &'static str = Log::DDS_TYPE_NAME;
    const SCHEMA_TEXT: &'static str = "uint8 x\n";
    const TYPE_HASH: &'static str = Log::TYPE_HASH;
    fn package() -> &'static str {
        Log::package()
    }
    fn name() -> &'static str {
        Log::name()
    }
}

#[test]
fn malformed_samples_are_counted_and_skipped() {
    let (mut a, mut b) = two_nodes("bad_t5", "victim_t5", &[]);
    let bad = a
        .publisher::<FakeLog>("/t5/log", qos::reliable(100))
        .unwrap();
    let sub = b
        .subscription::<Log>("/t5/log", qos::reliable(100))
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(10);
    while sub.malformed_count() == 0 && Instant::now() < deadline {
        bad.publish(FakeLog { x: 7 }).unwrap();
        std::thread::sleep(Duration::from_millis(50));
        loop {
            match sub.take() {
                Ok(Some(_)) => panic!("a 1-byte sample decoded as Log"),
                Ok(None) => break,
                Err(RosError::Malformed { topic, .. }) => assert_eq!(topic, "/t5/log"),
                Err(e) => panic!("unexpected {e}"),
            }
        }
    }
    assert!(sub.malformed_count() >= 1);
    drop(bad);
    // The subscription still works for a well-formed writer on the same topic.
    let good = a.publisher::<Log>("/t5/log_ok", qos::state()).unwrap();
    let sub_ok = b.subscription::<Log>("/t5/log_ok", qos::state()).unwrap();
    let msg = Log {
        msg: "fine".to_owned(),
        ..Log::default()
    };
    assert_eq!(
        exchange(&good, &sub_ok, &msg).map(|m| m.msg),
        Some("fine".to_owned())
    );
}

#[test]
fn discovery_counts_remote_endpoints() {
    let (mut a, mut b) = two_nodes("count_a_t6", "count_b_t6", &[]);
    let _p = a.publisher::<Log>("/t6/topic", qos::state()).unwrap();
    let _s = b.subscription::<Log>("/t6/topic", qos::state()).unwrap();
    let shutdown = Shutdown::new();
    assert!(a.wait_until(
        |n| n.subscription_count("/t6/topic"),
        1,
        Duration::from_secs(10),
        &shutdown
    ));
    assert!(b.wait_until(
        |n| n.publisher_count("/t6/topic"),
        1,
        Duration::from_secs(10),
        &shutdown
    ));
    assert_eq!(a.subscription_count("/t6/nothing"), 0);
}

#[test]
fn raw_endpoints_carry_exact_cdr_bytes() {
    let (mut a, mut b) = two_nodes("raw_a_t7", "raw_b_t7", &[]);
    // Typed writer -> raw reader: the bytes are the message's XCDR1 encoding.
    let typed_pub = a.publisher::<Log>("/t7/typed", qos::state()).unwrap();
    let raw_sub = b
        .raw_subscription("/t7/typed", "rcl_interfaces/msg/Log", qos::state())
        .unwrap();
    assert_eq!(raw_sub.type_name(), "rcl_interfaces/msg/Log");
    let msg = Log {
        level: Log::INFO,
        name: "raw".to_owned(),
        msg: "bytes".to_owned(),
        line: 9,
        ..Log::default()
    };
    let deadline = Instant::now() + Duration::from_secs(10);
    let mut got = None;
    while got.is_none() && Instant::now() < deadline {
        typed_pub.publish(msg.clone()).unwrap();
        std::thread::sleep(Duration::from_millis(50));
        got = raw_sub.take().unwrap();
    }
    let (raw, _info) = got.expect("no raw sample within 10 s");
    assert_eq!(&raw.0[..4], &[0, 1, 0, 0]);
    assert_eq!(riskmerge_msgs::from_cdr::<Log>(&raw.0).unwrap(), msg);

    // Raw writer -> typed reader.
    let raw_pub = a
        .raw_publisher("/t7/raw", "rcl_interfaces/msg/Log", qos::state())
        .unwrap();
    let typed_sub = b.subscription::<Log>("/t7/raw", qos::state()).unwrap();
    let bytes = riskmerge_msgs::to_cdr(&msg);
    let deadline = Instant::now() + Duration::from_secs(10);
    let mut got = None;
    while got.is_none() && Instant::now() < deadline {
        raw_pub.publish(&bytes).unwrap();
        std::thread::sleep(Duration::from_millis(50));
        got = typed_sub.take_latest();
    }
    assert_eq!(got.map(|(m, _)| m), Some(msg));
    assert!(matches!(
        raw_pub.publish(&[0, 0, 0, 0, 1]),
        Err(RosError::Publish { .. })
    ));
    assert!(matches!(
        a.raw_publisher("/t7/raw", "rcl_interfaces/msg/Other", qos::state()),
        Err(RosError::TypeConflict { .. })
    ));
}

#[test]
fn graph_lists_remote_writers_with_type_and_qos() {
    let (mut a, b) = two_nodes("graph_a_t8", "graph_b_t8", &[]);
    let _p = a
        .publisher::<DiagnosticArray>("/t8/diag", qos::latched())
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(10);
    let mut found = None;
    while found.is_none() && Instant::now() < deadline {
        found = riskmerge_ros::graph::writers(b.context())
            .into_iter()
            .find(|w| w.topic == "/t8/diag");
        std::thread::sleep(Duration::from_millis(20));
    }
    let w = found.expect("writer not discovered within 10 s");
    assert_eq!(w.type_name, "diagnostic_msgs/msg/DiagnosticArray");
    assert_eq!(
        w.dds_type_name,
        "diagnostic_msgs::msg::dds_::DiagnosticArray_"
    );
    assert_eq!(
        w.qos.durability,
        ros2_client::qos::Durability::TransientLocal
    );
    assert!(matches!(
        w.qos.reliability,
        ros2_client::qos::Reliability::Reliable { .. }
    ));
}

#[test]
fn async_receive_selects_against_shutdown() {
    use futures::{FutureExt, StreamExt};
    let (mut a, mut b) = two_nodes("async_a_t9", "async_b_t9", &[]);
    let publisher = a.publisher::<Log>("/t9/log", qos::state()).unwrap();
    let sub = b.subscription::<Log>("/t9/log", qos::state()).unwrap();
    let shutdown = Shutdown::new();
    let done = Shutdown::new();
    let stopper = {
        let (s, done) = (shutdown.clone(), done.clone());
        std::thread::spawn(move || {
            if !done.wait_timeout(Duration::from_secs(10)) {
                s.request();
            }
        })
    };
    let writer_done = done.clone();
    let writer = std::thread::spawn(move || {
        for i in 0..500 {
            let msg = Log {
                line: i,
                ..Log::default()
            };
            if publisher.publish(msg).is_err()
                || writer_done.wait_timeout(Duration::from_millis(20))
            {
                break;
            }
        }
    });
    let got = futures::executor::block_on(async {
        let mut stream = std::pin::pin!(sub.stream());
        let mut stop = shutdown.requested().fuse();
        let mut lines = Vec::new();
        while lines.len() < 3 {
            futures::select! {
                r = stream.next() => {
                    if let Some(Ok((m, _))) = r {
                        lines.push(m.line);
                    }
                }
                () = stop => break,
            }
        }
        lines
    });
    done.request();
    assert_eq!(got.len(), 3, "stopped by the 10 s guard: {got:?}");
    assert!(got.windows(2).all(|w| w[0] < w[1]), "{got:?}");
    drop(sub);
    stopper.join().unwrap();
    writer.join().unwrap();
}

#[test]
fn counts_cover_other_participants_only() {
    let ctx = RosContext::new(test_env()).unwrap();
    let mut n = ctx.node("self_t10", "/", &[]).unwrap();
    let _p = n.publisher::<Log>("/t10/x", qos::state()).unwrap();
    let _s = n.subscription::<Log>("/t10/x", qos::state()).unwrap();
    std::thread::sleep(Duration::from_millis(300));
    assert_eq!(n.publisher_count("/t10/x"), 0);
    assert_eq!(n.subscription_count("/t10/x"), 0);
    // A second participant's reader is counted.
    let mut other = RosContext::new(test_env())
        .unwrap()
        .node("other_t10", "/", &[])
        .unwrap();
    let _s2 = other.subscription::<Log>("/t10/x", qos::state()).unwrap();
    assert!(n.wait_until(
        |n| n.subscription_count("/t10/x"),
        1,
        Duration::from_secs(10),
        &Shutdown::new()
    ));
}

#[test]
fn large_samples_are_fragmented_and_reassembled() {
    let (mut a, mut b) = two_nodes("big_a_t11", "big_b_t11", &[]);
    let publisher = a.publisher::<Log>("/t11/big", qos::reliable(2)).unwrap();
    let sub = b.subscription::<Log>("/t11/big", qos::reliable(2)).unwrap();
    // ~300 kB: several hundred RTPS fragments.
    let text: String = (0..300_000u32)
        .map(|i| char::from(b'a' + (i % 26) as u8))
        .collect();
    let msg = Log {
        msg: text,
        ..Log::default()
    };
    let got = exchange(&publisher, &sub, &msg).expect("no large sample within 10 s");
    assert_eq!(got.msg.len(), 300_000);
    assert_eq!(got, msg);
}
