//! `fault_injector`: relays one topic (`input_topic` -> `output_topic`, any type, raw CDR
//! bytes) and injects a fault into it over a window of the node clock: drop a share of the
//! samples, freeze the stream on its last sample, or delay it
//! ([`riskmerge_suite::faults`] has the rules). For the fault-injection tests: remap a
//! node's input to `output_topic`, and run one relay per faulty topic with
//! `-r __node:=<name>`.
//!
//! Parameters (node `fault_injector`): `input_topic`, `output_topic`, `type`
//! (`pkg/msg/Type`), `mode` (`pass` | `drop` | `freeze` | `delay`), `start_s`, `end_s`,
//! `drop_probability`, `delay_s`, `seed`, `window_clock` (`node` | `input`: a relay of
//! `/clock` itself judges its window by the relayed time); `use_sim_time` defaults to true
//! (`/clock`). Both
//! sides are reliable, keep last [`topics::PIPELINE_DEPTH`] (`topics::pipeline()`).
//!
//! The input is polled every 2 ms (the clock too), so held samples leave within about 2 ms
//! of their due time. `/diagnostics`: check `inputs`, WARN while the fault is active, with
//! the relay's counters.

use std::time::{Duration, Instant};

use riskmerge_node::help::{self, NodeHelp};
use riskmerge_node::params::load;
use riskmerge_node::topics;
use riskmerge_node::{NodeError, exit_with};
use riskmerge_ros::{Check, Clock, Diagnostics, NodeSetup, RawPublisher, Throttle, setup_node};
use riskmerge_suite::faults::{
    DEFAULT_PARAM_FILE, DEFAULT_PARAM_FILE_NAME, FaultConfig, FaultCounters, FaultMode, FaultRelay,
    Phase, WindowClock, clock_ns_of,
};

/// Poll period of the input and the clock.
const TICK: Duration = Duration::from_millis(2);
/// Samples read at most per poll (so the clock and the held samples are looked at often).
const BATCH: usize = 256;

/// Samples that could not be read or sent.
#[derive(Debug, Default, Clone, Copy)]
struct Errors {
    malformed: u64,
    unsent: u64,
}

fn check(cfg: &FaultConfig, active: bool, phase: Phase, c: FaultCounters, e: Errors) -> Check {
    let check = if active {
        Check::warn("inputs", format!("fault active: {}", cfg.describe()))
    } else if e.malformed + e.unsent > 0 {
        Check::warn("inputs", "some samples could not be read or sent")
    } else {
        let when = match phase {
            Phase::Before => "fault window not open yet",
            Phase::Active => "no fault (mode pass)",
            Phase::After => "fault window closed",
        };
        Check::ok("inputs", when)
    };
    check
        .with("mode", cfg.mode.as_str())
        .with("received", c.received)
        .with("forwarded", c.forwarded)
        .with("dropped", c.dropped)
        .with("frozen", c.frozen)
        .with("delayed", c.delayed)
        .with("held", c.held)
        .with("overflow", c.overflow)
        .with("malformed", e.malformed)
        .with("unsent", e.unsent)
}

struct Out<'a> {
    publisher: &'a RawPublisher,
    throttle: Throttle,
    target: String,
    errors: Errors,
}

impl Out<'_> {
    fn warn(&mut self, key: &str, message: &str) {
        self.throttle
            .warn(&self.target, key, Instant::now(), message);
    }

    /// Sends `samples`; a sample that cannot be written (e.g. big-endian CDR) is counted.
    fn send(&mut self, samples: Vec<Vec<u8>>) {
        for s in samples {
            if let Err(e) = self.publisher.publish(&s) {
                self.errors.unsent += 1;
                self.warn("publish", &e.to_string());
            }
        }
    }
}

fn run(mut ns: NodeSetup) -> Result<(), NodeError> {
    let loaded = load::<FaultConfig>(
        &ns.node,
        &ns.ros_args,
        (DEFAULT_PARAM_FILE, DEFAULT_PARAM_FILE_NAME),
    )?;
    ns.node.set_qos_overrides(loaded.qos_overrides.clone());
    let served = loaded.parameter_table(&ns.node.fully_qualified_name())?;
    ns.node.serve_parameters(served)?;
    let cfg = loaded.config;
    let node = &mut ns.node;
    let input = node.raw_subscription(&cfg.input_topic, &cfg.msg_type, topics::pipeline())?;
    let output = node.raw_publisher(&cfg.output_topic, &cfg.msg_type, topics::pipeline())?;
    let clock = Clock::from_use_sim_time(node, loaded.use_sim_time)?;
    let mut diagnostics = Diagnostics::new(node)?;
    riskmerge_node::runtime::warn_unused_qos_overrides(node);
    let mut relay = FaultRelay::new(&cfg);
    let mut out = Out {
        publisher: &output,
        throttle: Throttle::new(Duration::from_secs(1)),
        target: node.name().to_owned(),
        errors: Errors::default(),
    };
    let window = format!("[{} s, {} s)", cfg.start_s, cfg.end_s);
    log::info!(
        "{} ready: {} -> {} ({}), {} in {window} of the {} clock",
        node.fully_qualified_name(),
        input.topic(),
        output.topic(),
        cfg.msg_type,
        cfg.describe(),
        if clock.is_sim() { "/clock" } else { "system" },
    );
    let mut phase = Phase::Before;
    // With `window_clock: input`, the newest relayed /clock time (none before the first).
    let mut input_ns: Option<i64> = None;
    let window_now = |input_ns: Option<i64>, node_ns: i64| match cfg.window_clock {
        WindowClock::Node => node_ns,
        WindowClock::Input => input_ns.unwrap_or(i64::MIN),
    };
    while !ns.shutdown.is_requested() {
        let now = clock.now();
        let now_ns = window_now(input_ns, now.nanos());
        let p = relay.phase(now_ns);
        if cfg.mode != FaultMode::Pass && p != phase {
            if phase == Phase::Before {
                log::info!("fault window opens at {now}: {}", cfg.describe());
            }
            if p == Phase::After {
                let c = relay.counters();
                log::info!(
                    "fault window closes at {now}: {} received, {} dropped, {} frozen, {} delayed ({} still held)",
                    c.received,
                    c.dropped,
                    c.frozen,
                    c.delayed,
                    c.held
                );
            }
        }
        phase = p;
        let mut read = 0;
        while read < BATCH {
            match input.take() {
                Ok(Some((raw, _))) => {
                    read += 1;
                    if cfg.window_clock == WindowClock::Input {
                        match clock_ns_of(&raw.0) {
                            Some(t) => input_ns = Some(t),
                            None => {
                                out.errors.malformed += 1;
                                out.warn("read", "a /clock sample that carries no valid time");
                                continue;
                            }
                        }
                    }
                    out.send(relay.on_input(window_now(input_ns, now.nanos()), raw.0));
                }
                Ok(None) => break,
                Err(e) => {
                    out.errors.malformed += 1;
                    out.warn("read", &e.to_string());
                    break;
                }
            }
        }
        let now_ns = window_now(input_ns, now.nanos());
        out.send(relay.on_tick(now_ns));
        let active = relay.fault_active(now_ns);
        diagnostics.update(check(&cfg, active, phase, relay.counters(), out.errors));
        diagnostics.publish_if_due(now)?;
        if read < BATCH {
            ns.shutdown.wait_timeout(TICK);
        }
    }
    let now = clock.now();
    let active = relay.fault_active(window_now(input_ns, now.nanos()));
    diagnostics.update(check(&cfg, active, phase, relay.counters(), out.errors));
    diagnostics.publish_now(now)?;
    let c = relay.counters();
    log::info!(
        "stopping: {} received, {} forwarded, {} dropped, {} frozen, {} delayed, {} held discarded, {} overflow",
        c.received,
        c.forwarded,
        c.dropped,
        c.frozen,
        c.delayed,
        c.held,
        c.overflow
    );
    Ok(())
}

fn help() -> Result<NodeHelp, String> {
    use riskmerge_node::help::{Direction, TopicDoc};
    let example = FaultConfig::new(
        "/faults/sensors/gps/fix",
        "/sensors/gps/fix",
        "sensor_msgs/msg/NavSatFix",
        FaultMode::Pass,
    );
    let doc = riskmerge_params::doc::describe(&example).map_err(|e| e.to_string())?;
    let mut topics = vec![
        TopicDoc {
            direction: Direction::In,
            topic: "input_topic".to_owned(),
            type_name: "type".to_owned(),
            qos: topics::pipeline(),
            when: None,
        },
        TopicDoc {
            direction: Direction::Out,
            topic: "output_topic".to_owned(),
            type_name: "type".to_owned(),
            qos: topics::pipeline(),
            when: None,
        },
    ];
    topics.extend(help::standard_topics(true));
    Ok(NodeHelp {
        name: "fault_injector",
        summary: "relays one topic of any type (raw CDR) and drops, freezes or delays it over \
                  a window of the node clock, for fault-injection tests",
        topics,
        params: vec![doc],
        notes: vec![
            "input_topic, output_topic and type have no default (the values shown are an \
             example); remap the writer of the topic onto input_topic. Started by \
             `merge.sh --fault \"ARGS\"`.",
        ],
    })
}

fn main() -> std::process::ExitCode {
    if help::asked(std::env::args().skip(1)) {
        return help::print(help);
    }
    match setup_node("fault_injector", "/", std::env::args().skip(1)) {
        Ok(ns) => exit_with("fault_injector", run(ns)),
        Err(e) => {
            eprintln!("fault_injector: {e}");
            std::process::ExitCode::from(e.exit_code())
        }
    }
}
