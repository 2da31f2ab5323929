//! `riskmerge bag play`: the recorded CDR bytes republished over DDS, paced by their log
//! times (divided by `--rate`), each topic offered with the QoS its publishers offered when
//! recorded (reliability and durability; depth 10 when the depth was not recorded, as
//! rosbag2 does). With `--clock`, `/clock` carries each message's log time before it is sent
//! (a recorded `/clock` topic is then not replayed, so there is one clock).

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::{Duration, Instant};

use clap::Args;
use riskmerge_recorder::bag::{for_each_message, info_of, resolve_with};
use riskmerge_recorder::qos::from_yaml;
use riskmerge_recorder::reader::Flow;
use riskmerge_recorder::reader::ReadOptions;
use riskmerge_ros::{ClockPublisher, NodeHandle, RawPublisher, RosTime, Shutdown, qos};

use crate::cmd::UsageError;

/// Arguments of `bag play`.
#[derive(Debug, Args)]
pub struct PlayArgs {
    /// The bag: a .mcap file or a bag directory.
    bag: PathBuf,
    /// Playback speed factor (2 = twice as fast).
    #[arg(long, default_value_t = 1.0)]
    rate: f64,
    /// Only these topics (default: all).
    #[arg(long, num_args = 1..)]
    topics: Vec<String>,
    /// Start again at the end, until interrupted.
    #[arg(long = "loop")]
    looped: bool,
    /// Publish /clock with the recorded log times.
    #[arg(long)]
    clock: bool,
    /// Seconds to wait after creating the publishers (and after --wait-subscribers), so
    /// subscribers can match.
    #[arg(long, default_value_t = 1.0)]
    delay: f64,
    /// Before playing, wait until every played topic has at least N subscribers in the DDS
    /// graph (at most --wait-timeout seconds; fails if they do not appear).
    #[arg(long, value_name = "N", default_value_t = 0)]
    wait_subscribers: usize,
    /// Limit of --wait-subscribers, seconds (only with --wait-subscribers).
    #[arg(long, default_value_t = 30.0, requires = "wait_subscribers")]
    wait_timeout: f64,
    /// Node name of the player.
    #[arg(long, default_value = "riskmerge_bag_player")]
    node_name: String,
}

/// The QoS to offer for a recorded topic: the recorded offer when all publishers agreed on
/// reliability and durability, else reliable volatile (rosbag2's fallback).
fn offer_for(qos_yaml: &str, topic: &str) -> riskmerge_ros::QosProfile {
    match from_yaml(qos_yaml) {
        Ok(offers) if !offers.is_empty() => {
            let same = offers.iter().all(|o| {
                o.reliable == offers[0].reliable && o.transient_local == offers[0].transient_local
            });
            if same {
                return offers[0].to_profile(qos::STATE_DEPTH);
            }
            log::warn!("{topic}: publishers offered different QoS; offering reliable volatile");
        }
        Ok(_) => {}
        Err(e) => log::warn!("{topic}: {e}; offering reliable volatile"),
    }
    qos::state()
}

/// Runs `bag play`.
pub fn run(a: PlayArgs, read: ReadOptions) -> anyhow::Result<()> {
    if !(a.rate.is_finite() && a.rate > 0.0) {
        return Err(UsageError(format!("--rate {}: must be a positive number", a.rate)).into());
    }
    if !(a.delay.is_finite() && a.delay >= 0.0) {
        return Err(UsageError(format!("--delay {}: must be >= 0", a.delay)).into());
    }
    if !(a.wait_timeout.is_finite() && a.wait_timeout >= 0.0) {
        return Err(UsageError(format!("--wait-timeout {}: must be >= 0", a.wait_timeout)).into());
    }
    let files = resolve_with(&a.bag, read).map_err(|e| UsageError(e.to_string()))?;
    let info = info_of(files.clone()).map_err(|e| UsageError(e.to_string()))?;
    for t in &a.topics {
        if !info.summary.topics.iter().any(|s| &s.topic == t) {
            return Err(
                UsageError(format!("--topics: `{t}` is not in {}", a.bag.display())).into(),
            );
        }
    }
    let shutdown = Shutdown::install()?;
    let mut node = NodeHandle::new(&a.node_name, "/", &[])?;
    let clock = if a.clock {
        Some(ClockPublisher::new(&mut node)?)
    } else {
        None
    };
    let mut pubs: BTreeMap<String, RawPublisher> = BTreeMap::new();
    for t in &info.topics {
        let topic = &t.summary.topic;
        let selected = a.topics.is_empty() || a.topics.contains(topic);
        if !selected || (a.clock && topic == "/clock") {
            continue;
        }
        let yaml = riskmerge_recorder::qos::to_yaml(&t.summary.offers);
        let qos = offer_for(&yaml, topic);
        let p = node.raw_publisher(topic, &t.summary.type_name, qos)?;
        pubs.insert(topic.clone(), p);
    }
    log::info!(
        "playing {} topic(s) of {} at rate {}",
        pubs.len(),
        a.bag.display(),
        a.rate
    );
    if a.wait_subscribers > 0 {
        let timeout = Duration::from_secs_f64(a.wait_timeout);
        for (topic, p) in &pubs {
            let ok = node.wait_until(
                |n| n.subscription_count(p.topic()),
                a.wait_subscribers,
                timeout,
                &shutdown,
            );
            if !ok && !shutdown.is_requested() {
                anyhow::bail!(
                    "--wait-subscribers {}: {topic} has {} subscriber(s) after {} s",
                    a.wait_subscribers,
                    node.subscription_count(p.topic()),
                    a.wait_timeout
                );
            }
        }
    }
    shutdown.wait_timeout(Duration::from_secs_f64(a.delay));
    let mut counts: BTreeMap<String, u64> = BTreeMap::new();
    let mut failures = 0u64;
    loop {
        let t0_wall = Instant::now();
        let mut t0_bag: Option<u64> = None;
        let mut last_clock: Option<u64> = None;
        for_each_message(&files, |c, h, d| {
            if shutdown.is_requested() {
                return Ok(Flow::Stop);
            }
            let Some(p) = pubs.get(&c.topic) else {
                return Ok(Flow::Continue);
            };
            let start = *t0_bag.get_or_insert(h.log_time);
            let offset = Duration::from_nanos(h.log_time.saturating_sub(start)).div_f64(a.rate);
            let due = t0_wall + offset;
            let now = Instant::now();
            if due > now && shutdown.wait_timeout(due - now) {
                return Ok(Flow::Stop);
            }
            if let Some(clock) = &clock
                && last_clock != Some(h.log_time)
            {
                let t = RosTime::from_nanos(i64::try_from(h.log_time).unwrap_or(i64::MAX));
                if let Err(e) = clock.publish(t) {
                    log::warn!("{e}");
                }
                last_clock = Some(h.log_time);
            }
            match p.publish(d) {
                Ok(()) => *counts.entry(c.topic.clone()).or_default() += 1,
                Err(e) => {
                    failures += 1;
                    log::warn!("{e}");
                }
            }
            Ok(Flow::Continue)
        })
        .map_err(anyhow::Error::new)?;
        if !a.looped || shutdown.is_requested() {
            break;
        }
    }
    // Let reliable writers deliver the last samples before the participant goes away.
    std::thread::sleep(Duration::from_millis(300));
    let json: serde_json::Map<String, serde_json::Value> = counts
        .iter()
        .map(|(t, n)| (t.clone(), serde_json::Value::from(*n)))
        .collect();
    println!(
        "{}",
        serde_json::json!({"played": json, "failures": failures})
    );
    Ok(())
}
