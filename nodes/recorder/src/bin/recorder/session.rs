//! The recording loop's state: one raw subscription per recorded topic, created when the
//! topic's first publisher shows up in the DDS graph, with the QoS that matches every
//! publisher (reliable only if all offer it, transient local only if all offer it).

use std::collections::{BTreeMap, BTreeSet};
use std::time::{SystemTime, UNIX_EPOCH};

use riskmerge_msgs::from_cdr;
use riskmerge_msgs::rosgraph_msgs::msg::Clock as ClockMsg;
use riskmerge_recorder::qos::adapt_request;
use riskmerge_recorder::{BagError, BagWriter, ChannelId, ChannelSpec, OfferedQos, RecorderConfig};
use riskmerge_ros::graph::writers;
use riskmerge_ros::{NodeHandle, RawSubscription, RosError};

/// Why recording stopped.
#[derive(Debug, thiserror::Error)]
pub enum SessionError {
    /// DDS refused a subscription or a read failed.
    #[error(transparent)]
    Ros(#[from] RosError),
    /// The bag could not be written.
    #[error(transparent)]
    Bag(#[from] BagError),
}

struct Recorded {
    sub: RawSubscription,
    channel: ChannelId,
    count: u64,
    is_clock: bool,
}

/// Subscriptions, the open bag and the sim time.
pub struct Session {
    config: RecorderConfig,
    writer: BagWriter,
    topics: BTreeMap<String, Recorded>,
    ignored: BTreeSet<String>,
    sim_now_ns: u64,
}

/// Wall-clock time (ns since the epoch): the receive time of a sample.
pub fn wall_ns() -> u64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map(|d| u64::try_from(d.as_nanos()).unwrap_or(u64::MAX))
        .unwrap_or(0)
}

impl Session {
    /// A session writing into `writer`.
    pub fn new(config: RecorderConfig, writer: BagWriter) -> Self {
        Self {
            config,
            writer,
            topics: BTreeMap::new(),
            ignored: BTreeSet::new(),
            sim_now_ns: 0,
        }
    }

    /// Subscribes to every newly discovered topic that is wanted and of a known type.
    pub fn discover(&mut self, node: &mut NodeHandle) -> Result<(), SessionError> {
        let mut by_topic: BTreeMap<String, (String, Vec<riskmerge_ros::QosProfile>)> =
            BTreeMap::new();
        for w in writers(node.context()) {
            if self.topics.contains_key(&w.topic) || self.ignored.contains(&w.topic) {
                continue;
            }
            let entry = by_topic
                .entry(w.topic.clone())
                .or_insert_with(|| (w.type_name.clone(), Vec::new()));
            if entry.0 == w.type_name {
                entry.1.push(w.qos.clone());
            } else {
                log::warn!(
                    "topic {}: publishers disagree on the type ({} vs {}); using {}",
                    w.topic,
                    entry.0,
                    w.type_name,
                    entry.0
                );
            }
        }
        for (topic, (type_name, offers)) in by_topic {
            if !self.config.wants(&topic) {
                log::debug!("not recording {topic} (parameters)");
                self.ignored.insert(topic);
                continue;
            }
            if riskmerge_msgs::find_type(&type_name).is_none() {
                log::warn!("not recording {topic}: type {type_name} has no known schema");
                self.ignored.insert(topic);
                continue;
            }
            let request = adapt_request(&offers);
            let sub = node.raw_subscription(&topic, &type_name, request)?;
            let channel = self.writer.add_channel(ChannelSpec {
                topic: topic.clone(),
                type_name: type_name.clone(),
                offers: offers.iter().map(OfferedQos::from_profile).collect(),
            })?;
            log::info!(
                "recording {topic} [{type_name}] ({} publisher(s))",
                offers.len()
            );
            let is_clock = topic == "/clock" && type_name == "rosgraph_msgs/msg/Clock";
            self.topics.insert(
                topic,
                Recorded {
                    sub,
                    channel,
                    count: 0,
                    is_clock,
                },
            );
        }
        Ok(())
    }

    /// Writes every sample waiting on every subscription; returns how many.
    pub fn drain(&mut self) -> Result<u64, SessionError> {
        let mut n = 0;
        for (topic, r) in &mut self.topics {
            loop {
                let (raw, info) = match r.sub.take() {
                    Ok(Some(x)) => x,
                    Ok(None) => break,
                    Err(e) => {
                        log::warn!("{topic}: {e}");
                        break;
                    }
                };
                let received = wall_ns();
                if r.is_clock {
                    match from_cdr::<ClockMsg>(&raw.0) {
                        Ok(c) => {
                            let t =
                                i64::from(c.clock.sec) * 1_000_000_000 + i64::from(c.clock.nanosec);
                            self.sim_now_ns = u64::try_from(t).unwrap_or(0);
                        }
                        Err(e) => log::warn!("/clock: undecodable sample: {e}"),
                    }
                }
                let log_time = if self.config.use_sim_time {
                    self.sim_now_ns
                } else {
                    received
                };
                let publish_time = info
                    .source_timestamp()
                    .and_then(|t| u64::try_from(t.to_nanos()).ok())
                    .unwrap_or(log_time);
                self.writer
                    .write(r.channel, log_time, publish_time, &raw.0, received)?;
                r.count += 1;
                n += 1;
            }
        }
        self.writer.poll(wall_ns())?;
        Ok(n)
    }

    /// Per-topic counts so far.
    pub fn counts(&self) -> Vec<(String, u64)> {
        self.topics
            .iter()
            .map(|(t, r)| (t.clone(), r.count))
            .collect()
    }

    /// Finishes the bag (summary, statistics, indexes).
    pub fn finish(self) -> Result<riskmerge_recorder::BagSummary, SessionError> {
        Ok(self.writer.finish()?)
    }
}
