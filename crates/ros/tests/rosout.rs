//! `log` records reach `/rosout` with the node's logger name (own binary: the logger is
//! process-wide).

use std::time::{Duration, Instant};

use riskmerge_msgs::rcl_interfaces::msg::Log;
use riskmerge_ros::{DiscoveryRange, RosContext, RosEnv, attach_rosout, qos};

#[test]
fn log_records_are_published_on_rosout() {
    let env = RosEnv {
        domain_id: 100 + (std::process::id() % 100) as u16,
        discovery_range: DiscoveryRange::Localhost,
        ..RosEnv::default()
    };
    let mut talker = RosContext::new(env.clone())
        .unwrap()
        .node("logger_t1", "/av", &[])
        .unwrap();
    let mut reader = RosContext::new(env)
        .unwrap()
        .node("reader_t1", "/", &[])
        .unwrap();
    let guard = attach_rosout(&mut talker).unwrap();
    let sub = reader
        .subscription::<Log>("/rosout", qos::rosout())
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(10);
    let mut found = None;
    let mut i = 0;
    while found.is_none() && Instant::now() < deadline {
        log::warn!("rosout test record {i}");
        i += 1;
        std::thread::sleep(Duration::from_millis(50));
        while let Ok(Some((m, _))) = sub.take() {
            if m.msg.starts_with("rosout test record") {
                found = Some(m);
            }
        }
    }
    let m = found.expect("no /rosout record within 10 s");
    assert_eq!(m.name, "av.logger_t1");
    assert_eq!(m.level, Log::WARN);
    assert!(m.file.ends_with("rosout.rs"), "{}", m.file);
    assert!(m.stamp.sec > 1_600_000_000, "system time stamp");
    assert!(guard.published_count() >= 1);
    drop(guard);
    let before = sub.take_latest();
    log::warn!("after the guard is gone");
    std::thread::sleep(Duration::from_millis(200));
    let after: Vec<String> = std::iter::from_fn(|| sub.take().ok().flatten())
        .map(|(m, _)| m.msg)
        .collect();
    assert!(
        !after.iter().any(|m| m == "after the guard is gone"),
        "{after:?} {before:?}"
    );
}
