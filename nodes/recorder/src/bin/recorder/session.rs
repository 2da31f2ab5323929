//! The recording loop's state: one raw subscription per recorded topic, created when the
//! topic's first publisher shows up in the DDS graph, with the QoS that matches every
//! publisher (reliable only if all offer it, transient local only if all offer it).

use std::collections::{BTreeMap, BTreeSet};
use std::time::{SystemTime, UNIX_EPOCH};

use riskmerge_msgs::from_cdr;
use riskmerge_msgs::rosgraph_msgs::msg::Clock as ClockMsg;
use riskmerge_recorder::config::Scope;
use riskmerge_recorder::qos::adapt_request;
use riskmerge_recorder::sequence::SequenceTracker;
use riskmerge_recorder::{BagError, BagWriter, ChannelId, ChannelSpec, OfferedQos, RecorderConfig};
use riskmerge_ros::graph::{OfferedTopic, offered_topics};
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

impl SessionError {
    /// The bag could not be written because the file system is full (ENOSPC / EDQUOT).
    pub fn is_no_space(&self) -> bool {
        matches!(self, SessionError::Bag(e) if e.is_no_space())
    }
}

struct Recorded {
    sub: RawSubscription,
    channel: ChannelId,
    count: u64,
    is_clock: bool,
    /// DDS sequence numbers per writer (GID), for the loss report at shutdown.
    sequences: SequenceTracker<ros2_client::Gid>,
}

/// What the recorder got on one topic: samples written, and the writers' sequence spans.
pub struct TopicCount {
    /// Topic name.
    pub topic: String,
    /// Samples written into the bag.
    pub count: u64,
    /// Sequence-number spans per writer.
    pub sequences: SequenceTracker<ros2_client::Gid>,
}

/// A sample that arrived, with `use_sim_time`, before the first `/clock`: held until the
/// clock starts, then written with the first clock time as its log time (so a bag of a
/// sim-time run never starts at time 0 and plays back without a long initial pause).
struct Early {
    channel: ChannelId,
    publish_time: Option<u64>,
    data: Vec<u8>,
    received: u64,
}

/// At most this many samples are held waiting for the first `/clock`; past it they are
/// written with log time 0.
const EARLY_LIMIT: usize = 10_000;

/// A topic the recorder publishes itself and writes directly into the bag (RustDDS does not
/// deliver a participant's own samples to its readers).
struct Own {
    channel: ChannelId,
    count: u64,
}

/// Subscriptions, the open bag and the sim time.
pub struct Session {
    config: RecorderConfig,
    scope: Scope,
    writer: BagWriter,
    topics: BTreeMap<String, Recorded>,
    own: BTreeMap<String, Own>,
    ignored: BTreeSet<String>,
    sim_now_ns: u64,
    clock_seen: bool,
    early: Vec<Early>,
}

/// Writes the held samples with `log_time`.
fn flush_early(
    writer: &mut BagWriter,
    early: &mut Vec<Early>,
    log_time: u64,
) -> Result<(), BagError> {
    for e in early.drain(..) {
        let publish_time = e.publish_time.unwrap_or(log_time);
        writer.write(e.channel, log_time, publish_time, &e.data, e.received)?;
    }
    Ok(())
}

/// What decides a sample's log time.
#[derive(Clone, Copy)]
struct Timing {
    use_sim_time: bool,
    clock_seen: bool,
    sim_now_ns: u64,
}

/// Writes one sample (or holds it until the first `/clock` with `use_sim_time`).
fn store(
    writer: &mut BagWriter,
    early: &mut Vec<Early>,
    timing: Timing,
    sample: Early,
) -> Result<(), BagError> {
    let log_time = if timing.use_sim_time {
        timing.sim_now_ns
    } else {
        sample.received
    };
    if timing.use_sim_time && !timing.clock_seen && early.len() < EARLY_LIMIT {
        early.push(sample);
        return Ok(());
    }
    let publish_time = sample.publish_time.unwrap_or(log_time);
    writer.write(
        sample.channel,
        log_time,
        publish_time,
        &sample.data,
        sample.received,
    )
}

/// Wall-clock time (ns since the epoch): the receive time of a sample.
pub fn wall_ns() -> u64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map(|d| u64::try_from(d.as_nanos()).unwrap_or(u64::MAX))
        .unwrap_or(0)
}

impl Session {
    /// A session writing into `writer`, recording what `config` wants in `scope`.
    pub fn new(config: RecorderConfig, scope: Scope, writer: BagWriter) -> Self {
        Self {
            config,
            scope,
            writer,
            topics: BTreeMap::new(),
            own: BTreeMap::new(),
            ignored: BTreeSet::new(),
            sim_now_ns: 0,
            clock_seen: false,
            early: Vec::new(),
        }
    }

    /// Subscribes to every newly discovered topic that is wanted and of a known type.
    pub fn discover(&mut self, node: &mut NodeHandle) -> Result<(), SessionError> {
        let offered = offered_topics(node.context(), |t| {
            self.topics.contains_key(t) || self.ignored.contains(t)
        });
        for OfferedTopic {
            topic,
            type_name,
            offers,
        } in offered
        {
            if !self.config.wants_in(&topic, &self.scope) {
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
            let is_clock =
                topic == self.scope.clock_topic && type_name == "rosgraph_msgs/msg/Clock";
            self.topics.insert(
                topic,
                Recorded {
                    sub,
                    channel,
                    count: 0,
                    is_clock,
                    sequences: SequenceTracker::new(),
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
                            if !self.clock_seen {
                                self.clock_seen = true;
                                flush_early(&mut self.writer, &mut self.early, self.sim_now_ns)?;
                            }
                        }
                        Err(e) => log::warn!("/clock: undecodable sample: {e}"),
                    }
                }
                let source_time = info
                    .source_timestamp()
                    .and_then(|t| u64::try_from(t.to_nanos()).ok());
                let sample = Early {
                    channel: r.channel,
                    publish_time: source_time,
                    data: raw.0,
                    received,
                };
                let timing = Timing {
                    use_sim_time: self.config.use_sim_time,
                    clock_seen: self.clock_seen,
                    sim_now_ns: self.sim_now_ns,
                };
                store(&mut self.writer, &mut self.early, timing, sample)?;
                r.count += 1;
                r.sequences
                    .note(info.publisher_gid(), info.sequence_number());
                n += 1;
            }
        }
        self.writer.poll(wall_ns())?;
        Ok(n)
    }

    fn timing(&self) -> Timing {
        Timing {
            use_sim_time: self.config.use_sim_time,
            clock_seen: self.clock_seen,
            sim_now_ns: self.sim_now_ns,
        }
    }

    /// Writes a sample the recorder itself published on `topic` (unless its parameters
    /// exclude the topic), timed like a received one.
    pub fn write_own(
        &mut self,
        topic: &str,
        type_name: &str,
        offer: &riskmerge_ros::QosProfile,
        data: Vec<u8>,
    ) -> Result<(), SessionError> {
        if !self.config.wants_in(topic, &self.scope) {
            return Ok(());
        }
        let channel = match self.own.get(topic) {
            Some(o) => o.channel,
            None => {
                let channel = self.writer.add_channel(ChannelSpec {
                    topic: topic.to_owned(),
                    type_name: type_name.to_owned(),
                    offers: vec![OfferedQos::from_profile(offer)],
                })?;
                self.own.insert(topic.to_owned(), Own { channel, count: 0 });
                channel
            }
        };
        let received = wall_ns();
        let publish_time = if self.config.use_sim_time && self.clock_seen {
            Some(self.sim_now_ns)
        } else if self.config.use_sim_time {
            None
        } else {
            Some(received)
        };
        let sample = Early {
            channel,
            publish_time,
            data,
            received,
        };
        let timing = self.timing();
        store(&mut self.writer, &mut self.early, timing, sample)?;
        if let Some(o) = self.own.get_mut(topic) {
            o.count += 1;
        }
        Ok(())
    }

    /// Samples written so far (all topics) and the number of topics recorded.
    pub fn totals(&self) -> (u64, usize) {
        let own_only = self
            .own
            .keys()
            .filter(|t| !self.topics.contains_key(*t))
            .count();
        (
            self.topics.values().map(|r| r.count).sum::<u64>()
                + self.own.values().map(|o| o.count).sum::<u64>(),
            self.topics.len() + own_only,
        )
    }

    /// The recorder's time (ns): the last `/clock` with `use_sim_time` (0 before it), else
    /// the wall clock.
    pub fn now_ns(&self) -> u64 {
        if self.config.use_sim_time {
            self.sim_now_ns
        } else {
            wall_ns()
        }
    }

    /// Per-topic counts (the recorder's own samples included) and writer sequence spans
    /// so far.
    pub fn counts(&self) -> Vec<TopicCount> {
        let mut out: BTreeMap<&str, TopicCount> = self
            .topics
            .iter()
            .map(|(t, r)| {
                let c = TopicCount {
                    topic: t.clone(),
                    count: r.count,
                    sequences: r.sequences.clone(),
                };
                (t.as_str(), c)
            })
            .collect();
        for (t, o) in &self.own {
            out.entry(t.as_str())
                .or_insert_with(|| TopicCount {
                    topic: t.clone(),
                    count: 0,
                    sequences: SequenceTracker::new(),
                })
                .count += o.count;
        }
        out.into_values().collect()
    }

    /// Finishes the bag (summary, statistics, indexes).
    pub fn finish(mut self) -> Result<riskmerge_recorder::BagSummary, SessionError> {
        if !self.early.is_empty() {
            log::warn!(
                "use_sim_time is true but no /clock arrived: {} message(s) written with log time 0",
                self.early.len()
            );
            flush_early(&mut self.writer, &mut self.early, 0)?;
        }
        Ok(self.writer.finish()?)
    }
}
