//! `live_view`: serves the running suite's topics over the Foxglove WebSocket protocol
//! (negotiated as `foxglove.sdk.v1`, foxglove.websocket.v1's name since the Foxglove SDK), so the Foxglove app or Lichtblick connected to
//! `ws://localhost:8765` shows the scene and the posteriors live, as `foxglove_bridge` does
//! for a ROS 2 system.
//!
//! Usage: `live_view [--ros-args --params-file config/live_view.param.yaml -p port:=0 ...]`
//!
//! Topics are found by polling the DDS graph (`discovery_period_s`) and read raw with the QoS
//! that matches all their publishers, as the recorder does (`riskmerge_ros::graph`,
//! `riskmerge_recorder::qos::adapt_request`). Each becomes one Foxglove channel (`cdr`,
//! `ros2msg`, the schema text the recorder writes into bags: `riskmerge_live_view::select`)
//! and every sample is forwarded unchanged, log time as the recorder gives it (the receive
//! wall time; with `use_sim_time` the last `/clock` time, samples before the first one held
//! and sent with it; the server then also sends `/clock`'s time to its clients).
//!
//! The DDS side never waits for a client: samples go through a bounded queue (drop oldest,
//! counted, logged) to a forwarding thread, and the Foxglove SDK keeps a bounded queue per
//! client (drop oldest), so a slow or stuck client delays nobody. A malformed sample is
//! forwarded as received (the node decodes only `/clock`, and a bad `/clock` is a warning);
//! a misbehaving client is the SDK's to handle (it logs and, if need be, drops it).
//!
//! Stdout: `live: ws://HOST:PORT` once the server listens (the bound port with `port:=0`),
//! and at the end one JSON line `{"live": URL, "received": {"/topic": n, ...}, "sent": n,
//! "dropped": n}` (samples taken from DDS per topic, handed to the server, dropped). Exit status: 0 after a clean stop (SIGINT/SIGTERM), 1 on a run-time
//! failure (the port is taken, DDS refused), 2 on bad parameters or environment.

use std::collections::{BTreeMap, BTreeSet};
use std::io::Write;
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::thread::JoinHandle;
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use foxglove::websocket::Capability;
use foxglove::{Context, PartialMetadata, RawChannel, Schema, WebSocketServer};
use riskmerge_live_view::backlog::SharedBacklog;
use riskmerge_live_view::{LiveViewConfig, Scope, Stamper, clock_ns, describe, wants, ws_url};
use riskmerge_node::help::{self, NodeHelp};
use riskmerge_recorder::qos::adapt_request;
use riskmerge_ros::graph::{OfferedTopic, offered_topics};
use riskmerge_ros::{Check, Diagnostics, NodeHandle, RawSubscription, RosTime, Throttle};

/// One sample on its way to the server.
struct Outgoing {
    channel: Arc<RawChannel>,
    log_time: u64,
    data: Vec<u8>,
}

/// A served topic.
struct Served {
    sub: RawSubscription,
    channel: Arc<RawChannel>,
    is_clock: bool,
    /// Samples taken from DDS.
    received: u64,
}

fn help() -> Result<NodeHelp, String> {
    Ok(NodeHelp {
        name: "live_view",
        summary: "serves every topic of the graph (or those its parameters select) over the \
                  Foxglove WebSocket protocol (ws://127.0.0.1:8765), for the Foxglove app or \
                  Lichtblick, as foxglove_bridge does",
        topics: help::standard_topics(true),
        params: vec![help::params_of::<LiveViewConfig>()?],
        notes: vec![
            "Topics: every topic any writer publishes, found in the DDS graph, each read with \
             the QoS its writers offer and forwarded unchanged (cdr, ros2msg schema) on a \
             Foxglove channel of the same name. Stdout: `live: ws://HOST:PORT` once it \
             listens (port 0: any free port), one JSON line of counts at the end. Shipped \
             file: config/live_view.param.yaml.",
        ],
    })
}

fn wall_ns() -> u64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map(|d| u64::try_from(d.as_nanos()).unwrap_or(u64::MAX))
        .unwrap_or(0)
}

fn main() -> ExitCode {
    if help::asked(std::env::args().skip(1)) {
        return help::print(help);
    }
    let mut setup = match riskmerge_ros::setup_node("live_view", "/", std::env::args().skip(1)) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("live_view: {e}");
            return ExitCode::from(e.exit_code());
        }
    };
    if let Some(extra) = setup.args.first() {
        eprintln!("live_view: unexpected argument `{extra}` (parameters go after --ros-args)");
        return ExitCode::from(2);
    }
    let fqn = setup.node.fully_qualified_name();
    let config = match setup
        .ros_args
        .params_for(&fqn, "live_view", "family")
        .and_then(|mut set| {
            let overrides = riskmerge_ros::QosOverrides::take_from(&mut set, &fqn)?;
            setup.node.set_qos_overrides(overrides);
            LiveViewConfig::from_sets(set)
        }) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("live_view: {e}");
            return ExitCode::from(2);
        }
    };
    let served = riskmerge_node::params::served(&fqn, &config)
        .map_err(|e| e.to_string())
        .and_then(|t| setup.node.serve_parameters(t).map_err(|e| e.to_string()));
    if let Err(e) = served {
        eprintln!("live_view: parameter services: {e}");
        return ExitCode::from(1);
    }
    match run(&mut setup, &config) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            log::error!("{e}");
            eprintln!("live_view: {e}");
            ExitCode::from(1)
        }
    }
}

/// The forwarding thread: the queue's samples to their channels, until the queue is closed
/// and empty.
fn forwarder(queue: Arc<SharedBacklog<Outgoing>>, sent: Arc<AtomicU64>) -> JoinHandle<()> {
    std::thread::spawn(move || {
        loop {
            match queue.pop_timeout(Duration::from_millis(100)) {
                Some(o) => {
                    o.channel.log_with_meta(
                        &o.data,
                        PartialMetadata {
                            log_time: Some(o.log_time),
                        },
                    );
                    sent.fetch_add(1, Ordering::Relaxed);
                }
                None if queue.is_closed() => break,
                None => {}
            }
        }
    })
}

/// What the loop keeps between steps.
struct Bridge<'a> {
    config: &'a LiveViewConfig,
    scope: Scope,
    ctx: Arc<Context>,
    topics: BTreeMap<String, Served>,
    ignored: BTreeSet<String>,
    stamper: Stamper<Outgoing>,
    queue: Arc<SharedBacklog<Outgoing>>,
    throttle: Throttle,
}

impl Bridge<'_> {
    /// Serves every newly discovered topic that is wanted and of a known type.
    fn discover(&mut self, node: &mut NodeHandle) -> Result<(), String> {
        let offered = offered_topics(node.context(), |t| {
            self.topics.contains_key(t) || self.ignored.contains(t)
        });
        for OfferedTopic {
            topic,
            type_name,
            offers,
        } in offered
        {
            if !wants(self.config, &topic, &self.scope) {
                log::debug!("not serving {topic} (parameters)");
                self.ignored.insert(topic);
                continue;
            }
            let d = match describe(&topic, &type_name) {
                Ok(d) => d,
                Err(e) => {
                    log::warn!("not serving {e}");
                    self.ignored.insert(topic);
                    continue;
                }
            };
            let sub = node
                .raw_subscription(&topic, &type_name, adapt_request(&offers))
                .map_err(|e| e.to_string())?;
            let channel = self
                .ctx
                .channel_builder(d.topic.as_str())
                .message_encoding(d.message_encoding)
                .schema(Schema::new(
                    d.schema_name,
                    d.schema_encoding,
                    d.schema_text.as_bytes(),
                ))
                .build_raw()
                .map_err(|e| format!("topic {topic}: Foxglove channel: {e}"))?;
            log::info!(
                "serving {topic} [{type_name}] ({} publisher(s))",
                offers.len()
            );
            let is_clock =
                topic == self.scope.clock_topic && type_name == "rosgraph_msgs/msg/Clock";
            self.topics.insert(
                topic,
                Served {
                    sub,
                    channel,
                    is_clock,
                    received: 0,
                },
            );
        }
        Ok(())
    }

    /// Takes every waiting sample of every topic into the queue; returns how many, and the
    /// new sim time when a `/clock` arrived.
    fn drain(&mut self) -> (u64, Option<u64>) {
        let Bridge {
            config,
            topics,
            stamper,
            queue,
            throttle,
            ..
        } = self;
        let mut n = 0;
        let mut clock = None;
        for (topic, s) in topics.iter_mut() {
            loop {
                let raw = match s.sub.take() {
                    Ok(Some((raw, _info))) => raw,
                    Ok(None) => break,
                    Err(e) => {
                        throttle.warn("live_view", topic, Instant::now(), &format!("{topic}: {e}"));
                        break;
                    }
                };
                let received = wall_ns();
                if s.is_clock {
                    match clock_ns(&raw.0) {
                        Ok(t) => {
                            clock = Some(t);
                            for (mut o, t) in stamper.clock(t) {
                                o.log_time = t;
                                enqueue(queue, throttle, config, o);
                            }
                        }
                        Err(e) => {
                            throttle.warn("live_view", "clock", Instant::now(), &e.to_string());
                        }
                    }
                }
                let size = raw.0.len();
                let o = Outgoing {
                    channel: Arc::clone(&s.channel),
                    log_time: received,
                    data: raw.0,
                };
                if let Some((mut o, t)) = stamper.stamp(o, size, received) {
                    o.log_time = t;
                    enqueue(queue, throttle, config, o);
                }
                s.received += 1;
                n += 1;
            }
        }
        (n, clock)
    }
}

/// Pushes `o` into the queue (never waits), warning (rate-limited) when older samples had to
/// go.
fn enqueue(
    queue: &SharedBacklog<Outgoing>,
    throttle: &mut Throttle,
    config: &LiveViewConfig,
    o: Outgoing,
) {
    let size = o.data.len();
    let topic = o.channel.topic().to_owned();
    let r = queue.push(o, size);
    if r.dropped_oldest > 0 || r.rejected {
        let dropped = queue.stats().dropped;
        throttle.warn(
            "live_view",
            "queue full",
            Instant::now(),
            &format!(
                "queue to the WebSocket server full (queue_messages {}, queue_bytes {}): \
                 dropped the oldest sample(s), {dropped} in all (last pushed: {topic})",
                config.queue_messages, config.queue_bytes
            ),
        );
    }
}

fn run(setup: &mut riskmerge_ros::NodeSetup, config: &LiveViewConfig) -> Result<(), String> {
    let ctx = Context::new();
    let mut server = WebSocketServer::new()
        .name("riskmerge live_view")
        .bind(config.host.as_str(), config.port())
        .context(&ctx)
        .message_backlog_size(config.client_queue());
    if config.use_sim_time {
        server = server.capabilities([Capability::Time]);
    }
    let handle = server.start_blocking().map_err(|e| {
        format!(
            "cannot serve on {}:{} (parameters host, port): {e}",
            config.host, config.port
        )
    })?;
    let url = ws_url(&config.host, handle.port());
    println!("live: {url}");
    let _ = std::io::stdout().flush();
    log::info!("serving the graph's topics on {url} (Foxglove WebSocket protocol)");

    let queue = Arc::new(SharedBacklog::new(config.queue_limits()));
    let sent = Arc::new(AtomicU64::new(0));
    let worker = forwarder(Arc::clone(&queue), Arc::clone(&sent));
    let scope = Scope {
        namespace: setup.node.namespace().to_owned(),
        clock_topic: setup
            .node
            .resolve_topic(riskmerge_ros::clock::CLOCK_TOPIC)
            .map_err(|e| e.to_string())?,
    };
    let mut bridge = Bridge {
        config,
        scope,
        ctx,
        topics: BTreeMap::new(),
        ignored: BTreeSet::new(),
        stamper: Stamper::new(config.use_sim_time),
        queue: Arc::clone(&queue),
        throttle: Throttle::new(Duration::from_secs(2)),
    };
    // `serving` on /diagnostics: clients, samples forwarded and dropped.
    let mut diagnostics = Diagnostics::new(&mut setup.node).map_err(|e| e.to_string())?;
    let shutdown = setup.shutdown.clone();
    let mut next_discovery = Instant::now();
    let result = (|| -> Result<(), String> {
        while !shutdown.is_requested() {
            if Instant::now() >= next_discovery {
                bridge.discover(&mut setup.node)?;
                next_discovery = Instant::now() + config.discovery_period();
            }
            let (n, clock) = bridge.drain();
            if let Some(t) = clock.filter(|_| config.use_sim_time) {
                handle.broadcast_time(t);
            }
            let stats = queue.stats();
            let check = if stats.dropped > 0 {
                Check::warn(
                    "serving",
                    format!("{url}: dropped samples (a slow server side)"),
                )
            } else {
                Check::ok("serving", format!("serving on {url}"))
            };
            diagnostics.update(
                check
                    .with("clients", handle.client_count())
                    .with("topics", bridge.topics.len())
                    .with("sent", sent.load(Ordering::Relaxed))
                    .with("dropped", stats.dropped),
            );
            let now = match bridge.stamper.sim_now() {
                Some(t) => RosTime::from_nanos(i64::try_from(t).unwrap_or(i64::MAX)),
                None if config.use_sim_time => RosTime::from_nanos(0),
                None => RosTime::from_nanos(i64::try_from(wall_ns()).unwrap_or(i64::MAX)),
            };
            if let Err(e) = diagnostics.publish_if_due(now) {
                log::warn!("{e}");
            }
            if n == 0 {
                shutdown.wait_timeout(config.poll_period());
            }
        }
        Ok(())
    })();
    log::info!("stopping: draining the queue, closing the WebSocket server");
    // Samples that arrived while stopping, then the queue drained into the server.
    let _ = bridge.drain();
    queue.close();
    if worker.join().is_err() {
        log::warn!("the forwarding thread ended abnormally");
    }
    // Close every connection; a client that stopped reading is not waited for long.
    let stopped = handle.stop();
    let (done_tx, done_rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        stopped.wait_blocking();
        let _ = done_tx.send(());
    });
    if done_rx.recv_timeout(Duration::from_secs(2)).is_err() {
        log::warn!("WebSocket clients still connected after 2 s; leaving them");
    }
    let stats = queue.stats();
    let (held, early_dropped) = bridge.stamper.early();
    let dropped = stats.dropped + early_dropped + held as u64;
    let counts: serde_json::Map<String, serde_json::Value> = bridge
        .topics
        .iter()
        .map(|(t, s)| (t.clone(), serde_json::Value::from(s.received)))
        .collect();
    let sent = sent.load(Ordering::Relaxed);
    if dropped > 0 {
        log::warn!("stopped: {sent} sample(s) sent, {dropped} dropped (queue full or no /clock)");
    } else {
        log::info!("stopped: {sent} sample(s) sent");
    }
    println!(
        "{}",
        serde_json::json!({"live": url, "received": counts, "sent": sent, "dropped": dropped})
    );
    let _ = std::io::stdout().flush();
    result
}
