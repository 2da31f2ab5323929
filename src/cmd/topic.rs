//! `riskmerge topic list | echo | hz`: `ros2 topic` for machines without ROS 2, over the
//! suite's own DDS plumbing (riskmerge_ros) and generated message types.
//!
//! - `topic list [-t]`: every topic with a publisher or subscription on the domain.
//! - `topic echo TOPIC [TYPE] [--once] [--field a.b] [--timeout S] [--qos-…]`: each message
//!   as `ros2 topic echo` prints it (`rosidl_runtime_py.message_to_yaml`, then `---`).
//! - `topic hz TOPIC [--window N]`: `ros2 topic hz`'s report once a second.
//!
//! The participant comes from the environment the nodes read (`ROS_DOMAIN_ID`,
//! `ROS_AUTOMATIC_DISCOVERY_RANGE` / `ROS_LOCALHOST_ONLY`, `ROS_STATIC_PEERS`), through
//! `riskmerge_ros::RosContext::from_env`; a relative topic name resolves in the root
//! namespace. Exit codes: 0 when ended by `--once`, `--timeout` or Ctrl-C (as ros2 does, a
//! timeout without a message is not an error); 2 for bad input (topic name, unknown type,
//! `--field` naming no field, bad option); 1 for anything else (no publisher to take the type
//! from, DDS errors).

mod value;
mod yaml;

use std::collections::BTreeMap;
use std::io::Write;
use std::time::{Duration, Instant};

use anyhow::Context;
use clap::{Args, Subcommand, ValueEnum};
use riskmerge_ros::graph::{Endpoint, readers, writers};
use riskmerge_ros::{NodeHandle, QosProfile, RosContext, Shutdown, qos};

use super::UsageError;
use value::{Codec, Specs, Value};

/// Arguments of `riskmerge topic`.
#[derive(Debug, Args)]
#[command(
    after_help = "Domain and discovery from ROS_DOMAIN_ID and ROS_AUTOMATIC_DISCOVERY_RANGE \
(or ROS_LOCALHOST_ONLY), ROS_STATIC_PEERS, as the nodes read them. Exit status: 0 when ended by \
--once, --timeout or Ctrl-C; 2 for bad input (topic name, unknown type, --field naming no field, \
bad option); 1 otherwise (no publisher to take the type from, DDS errors)."
)]
pub struct TopicArgs {
    #[command(subcommand)]
    cmd: TopicCmd,
}

/// How long `list` (and `echo` / `hz` without a type) wait for DDS discovery by default.
const DEFAULT_SPIN_TIME_S: f64 = 2.0;
/// How long `echo` / `hz` wait for a publisher to take the topic's type from.
const TYPE_WAIT: Duration = Duration::from_secs(5);
/// Samples larger than this are skipped (a warning), never decoded.
const MAX_MESSAGE_BYTES: usize = 64 << 20;
/// Polling period of the receive loops.
const POLL: Duration = Duration::from_millis(1);

#[derive(Debug, Subcommand)]
enum TopicCmd {
    /// Topics with a publisher or a subscription on the domain (ROS_DOMAIN_ID), sorted.
    ///
    /// Needs: nothing but the domain's participants (discovery within --spin-time).
    List {
        /// Also print each topic's type(s): `/risk/merge [riskmerge_msgs/msg/MergeRisk]`.
        #[arg(short = 't', long = "show-types")]
        show_types: bool,
        /// Print only the number of topics.
        #[arg(short = 'c', long = "count-topics")]
        count: bool,
        /// Include hidden topics (a name component starting with `_`).
        #[arg(long)]
        include_hidden_topics: bool,
        /// Seconds to collect discovery data before printing.
        #[arg(long, default_value_t = DEFAULT_SPIN_TIME_S)]
        spin_time: f64,
    },
    /// Print each message of a topic as `ros2 topic echo` does (YAML, `---` after each).
    ///
    /// Needs: a publisher on the topic (its type is taken from discovery, within 5 s) or
    /// MESSAGE_TYPE; the type must be one of riskmerge_msgs' generated types (the suite's messages
    /// and the standard ones it uses). QoS as ros2 topic echo chooses it: best effort and
    /// volatile (sensor data, depth 5), reliable when every publisher offers reliable,
    /// transient local when every publisher offers it; --qos-* override that.
    Echo(EchoArgs),
    /// Print the topic's receive rate once a second as `ros2 topic hz` does.
    ///
    /// Needs: a publisher on the topic (discovered within 5 s) or MESSAGE_TYPE. Subscribes best
    /// effort (sensor data QoS, as ros2 topic hz); intervals between arrivals, wall clock.
    Hz(HzArgs),
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum ReliabilityArg {
    Reliable,
    BestEffort,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum DurabilityArg {
    Volatile,
    TransientLocal,
}

#[derive(Debug, Args)]
struct EchoArgs {
    /// Topic name; a relative name resolves in the root namespace (`risk/merge` is
    /// `/risk/merge`).
    topic: String,
    /// Message type (`pkg/msg/Type`); default: the publishers' type from discovery.
    message_type: Option<String>,
    /// Print the first message received, then exit.
    #[arg(long)]
    once: bool,
    /// Print only this field (`a.b` selects sub-fields), as `ros2 topic echo --field`.
    #[arg(long)]
    field: Option<String>,
    /// Exit after this many seconds (waiting for discovery included), with status 0.
    #[arg(long, value_name = "S")]
    timeout: Option<f64>,
    /// Requested reliability (default: as ros2 topic echo, from the publishers' offers).
    #[arg(long, value_enum)]
    qos_reliability: Option<ReliabilityArg>,
    /// Requested durability (default: as ros2 topic echo, from the publishers' offers).
    #[arg(long, value_enum)]
    qos_durability: Option<DurabilityArg>,
    /// History depth of the subscription.
    #[arg(long, default_value_t = qos::SENSOR_DEPTH)]
    qos_depth: usize,
    /// Strings and arrays longer than this are cut to it and end in `...`.
    #[arg(short = 'l', long, default_value_t = yaml::DEFAULT_TRUNCATE_LENGTH)]
    truncate_length: usize,
    /// Print strings and arrays in full (no --truncate-length).
    #[arg(short = 'f', long)]
    full_length: bool,
}

#[derive(Debug, Args)]
struct HzArgs {
    /// Topic name (relative names resolve in the root namespace).
    topic: String,
    /// Message type (`pkg/msg/Type`); default: the publishers' type from discovery.
    message_type: Option<String>,
    /// Number of intervals the statistics are computed over.
    #[arg(short = 'w', long, default_value_t = 10000)]
    window: usize,
    /// Exit after this many seconds (waiting for discovery included), with status 0.
    #[arg(long, value_name = "S")]
    timeout: Option<f64>,
}

/// Runs `riskmerge topic ...`.
pub fn run(args: TopicArgs) -> anyhow::Result<()> {
    match args.cmd {
        TopicCmd::List {
            show_types,
            count,
            include_hidden_topics,
            spin_time,
        } => list(show_types, count, include_hidden_topics, spin_time),
        TopicCmd::Echo(a) => echo(a),
        TopicCmd::Hz(a) => hz(a),
    }
}

fn usage(msg: String) -> anyhow::Error {
    anyhow::Error::new(UsageError(msg))
}

fn seconds(what: &str, s: f64) -> anyhow::Result<Duration> {
    if !(s.is_finite() && s > 0.0 && s <= 1e6) {
        return Err(usage(format!("{what} {s}: must be in (0, 1e6] seconds")));
    }
    Ok(Duration::from_secs_f64(s))
}

/// The participant and a node in the root namespace, named as ros2cli's hidden nodes are.
fn open() -> anyhow::Result<(RosContext, NodeHandle, Shutdown)> {
    let shutdown = Shutdown::install().context("cannot install the Ctrl-C handler")?;
    let ctx = RosContext::from_env().context("cannot create the DDS participant")?;
    let node = ctx
        .node(
            &format!("_riskmerge_topic_{}", std::process::id()),
            "/",
            &[],
        )
        .context("cannot create the node")?;
    Ok((ctx, node, shutdown))
}

/// Writes to stdout; `Ok(false)` once stdout is closed (`| head`).
fn emit(text: &str) -> anyhow::Result<bool> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(true),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(false),
        Err(e) => Err(e.into()),
    }
}

fn hidden(topic: &str) -> bool {
    topic.split('/').any(|c| c.starts_with('_'))
}

fn list(show_types: bool, count: bool, hidden_too: bool, spin_time: f64) -> anyhow::Result<()> {
    let spin = seconds("--spin-time", spin_time)?;
    let (ctx, _node, shutdown) = open()?;
    shutdown.wait_timeout(spin);
    let mut topics: BTreeMap<String, Vec<String>> = BTreeMap::new();
    for e in writers(&ctx).into_iter().chain(readers(&ctx)) {
        let types = topics.entry(e.topic).or_default();
        if !types.contains(&e.type_name) {
            types.push(e.type_name);
        }
    }
    topics.retain(|t, _| hidden_too || !hidden(t));
    let text = if count {
        format!("{}\n", topics.len())
    } else {
        topics
            .iter_mut()
            .map(|(t, types)| {
                types.sort();
                if show_types {
                    format!("{t} [{}]\n", types.join(", "))
                } else {
                    format!("{t}\n")
                }
            })
            .collect()
    };
    emit(&text)?;
    Ok(())
}

/// Waits (up to `until`) for writers of `topic`, then returns them.
fn wait_for_writers(
    ctx: &RosContext,
    topic: &str,
    until: Instant,
    shutdown: &Shutdown,
) -> Vec<Endpoint> {
    loop {
        let found: Vec<Endpoint> = writers(ctx)
            .into_iter()
            .filter(|e| e.topic == topic)
            .collect();
        if !found.is_empty() || Instant::now() >= until || shutdown.wait_timeout(POLL * 10) {
            return found;
        }
    }
}

/// The topic's type: given, or the one its discovered publishers announce.
fn topic_type(given: Option<&str>, topic: &str, found: &[Endpoint]) -> anyhow::Result<Codec> {
    let name = match given {
        Some(t) => t.to_owned(),
        None => {
            let mut types: Vec<&str> = found.iter().map(|e| e.type_name.as_str()).collect();
            types.sort();
            types.dedup();
            match types.as_slice() {
                [] => anyhow::bail!(
                    "could not determine the type of {topic}: no publisher discovered within {} s \
                     (ROS_DOMAIN_ID and the discovery range must match the suite's; or give the \
                     type as second argument)",
                    TYPE_WAIT.as_secs()
                ),
                [one] => (*one).to_owned(),
                many => {
                    return Err(usage(format!(
                        "{topic} is published with several types ({}): give the type as second \
                         argument",
                        many.join(", ")
                    )));
                }
            }
        }
    };
    value::codec(&name).ok_or_else(|| {
        usage(format!(
            "type {name} of {topic} is not one of riskmerge_msgs' generated types (the suite's \
             messages and the standard ones it uses): cannot decode it"
        ))
    })
}

/// The QoS `ros2 topic echo` subscribes with: sensor data, reliable if every publisher
/// offers reliable, transient local if every one offers it (a mixed set falls back, with a
/// note on stderr), then the explicit --qos-* options.
fn echo_qos(a: &EchoArgs, found: &[Endpoint]) -> QosProfile {
    let reliable_policy = qos::reliable(1).reliability;
    let transient_policy = qos::latched().durability;
    let mut asked_tl = qos::best_effort(1);
    asked_tl.durability = transient_policy;
    let offers_reliable = |e: &Endpoint| qos::compatible(&e.qos, &qos::reliable(1));
    let offers_tl = |e: &Endpoint| qos::compatible(&e.qos, &asked_tl);
    let depth = a.qos_depth.max(1);
    let mut q = qos::best_effort(depth);
    let n = found.len();
    let rel = found.iter().filter(|e| offers_reliable(e)).count();
    let tl = found.iter().filter(|e| offers_tl(e)).count();
    if n > 0 && rel == n {
        q.reliability = reliable_policy;
    } else if rel > 0 {
        eprintln!(
            "Some, but not all, publishers are offering reliable; falling back to best effort \
             as it will connect to all publishers"
        );
    }
    if n > 0 && tl == n {
        q.durability = transient_policy;
    } else if tl > 0 {
        eprintln!(
            "Some, but not all, publishers are offering transient local; falling back to \
             volatile as it will connect to all publishers"
        );
    }
    match a.qos_reliability {
        Some(ReliabilityArg::Reliable) => q.reliability = reliable_policy,
        Some(ReliabilityArg::BestEffort) => q.reliability = qos::best_effort(1).reliability,
        None => {}
    }
    match a.qos_durability {
        Some(DurabilityArg::TransientLocal) => q.durability = transient_policy,
        Some(DurabilityArg::Volatile) => q.durability = qos::best_effort(1).durability,
        None => {}
    }
    q
}

/// What `--field a.b` selects in `v`, or the field that does not exist.
fn select<'v>(v: &'v Value, path: &[&str]) -> Result<&'v Value, String> {
    let mut cur = v;
    for (i, name) in path.iter().enumerate() {
        let Value::Msg(fields) = cur else {
            return Err(format!("`{}` is not a message", path[..i].join(".")));
        };
        cur = fields
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, x)| x)
            .ok_or_else(|| {
                let names: Vec<&str> = fields.iter().map(|(k, _)| k.as_str()).collect();
                format!(
                    "no field `{name}` in `{}` (fields: {})",
                    if i == 0 {
                        "the message".to_owned()
                    } else {
                        path[..i].join(".")
                    },
                    names.join(", ")
                )
            })?;
    }
    Ok(cur)
}

/// The type's `.msg` definitions, after checking `--field` (`path`, empty for none) on the
/// type's shape: a misspelt field or an array is an error before subscribing, not at the
/// first message.
fn checked_field(codec: &Codec, path: &[&str]) -> anyhow::Result<Specs> {
    let specs = Specs::parse(codec.type_name, codec.schema_text).map_err(anyhow::Error::msg)?;
    if path.is_empty() {
        return Ok(specs);
    }
    let shape = specs.annotate(codec.default_value().map_err(anyhow::Error::msg)?);
    let sel = select(&shape, path).map_err(|e| {
        usage(format!(
            "--field {}: {e} ({})",
            path.join("."),
            codec.type_name
        ))
    })?;
    if let Value::Seq(_, kind) = sel {
        let element = kind
            .element
            .map_or_else(|| "message".to_owned(), |p| p.to_string());
        return Err(usage(format!(
            "--field {}: selects an array ({element}{}); ros2 topic echo prints arrays as \
             Python objects (array.array / numpy / list) whose text this tool does not \
             reproduce: select a message or a scalar field",
            path.join("."),
            if kind.fixed { "[N]" } else { "[]" }
        )));
    }
    Ok(specs)
}

/// The text `ros2 topic echo` prints for one (selected) value.
fn echo_text(v: Value, truncate: Option<usize>) -> Option<String> {
    match v {
        Value::Msg(_) => {
            let mut s = yaml::message_to_yaml(&yaml::truncate(v, truncate));
            s.push_str("---\n");
            Some(s)
        }
        other => yaml::python_str(&other).map(|s| format!("{s}\n---\n")),
    }
}

fn deadline(timeout: Option<f64>) -> anyhow::Result<Option<Instant>> {
    timeout
        .map(|t| seconds("--timeout", t).map(|d| Instant::now() + d))
        .transpose()
}

fn echo(a: EchoArgs) -> anyhow::Result<()> {
    let end = deadline(a.timeout)?;
    let field: Option<Vec<String>> = match &a.field {
        None => None,
        Some(f) => {
            let parts: Vec<String> = f
                .split('.')
                .filter(|p| !p.is_empty())
                .map(str::to_owned)
                .collect();
            if parts.is_empty() {
                return Err(usage(format!("--field `{f}`: invalid field value")));
            }
            Some(parts)
        }
    };
    let given = a
        .message_type
        .as_deref()
        .map(|t| topic_type(Some(t), &a.topic, &[]))
        .transpose()?;
    if let Some(c) = &given {
        let path: Vec<&str> = field.iter().flatten().map(String::as_str).collect();
        checked_field(c, &path)?;
    }
    let (ctx, mut node, shutdown) = open()?;
    let topic = node
        .resolve_topic(&a.topic)
        .map_err(|e| usage(format!("topic `{}`: {e}", a.topic)))?;
    // With the type given, discovery is only waited for to see the publishers' QoS.
    let type_until = end.unwrap_or_else(|| Instant::now() + TYPE_WAIT);
    let found = wait_for_writers(&ctx, &topic, type_until, &shutdown);
    if shutdown.is_requested() {
        return Ok(());
    }
    if found.is_empty() && a.message_type.is_none() && end.is_some_and(|e| Instant::now() >= e) {
        return Ok(()); // --timeout passed while waiting: as ros2, not an error.
    }
    let codec = match given {
        Some(c) => c,
        None => topic_type(None, &topic, &found)?,
    };
    let path: Vec<&str> = field.iter().flatten().map(String::as_str).collect();
    let specs = checked_field(&codec, &path)?;
    let q = echo_qos(&a, &found);
    log::debug!(
        "subscribing {topic} ({}), {}",
        codec.type_name,
        qos::describe(&q)
    );
    let sub = node
        .raw_subscription(&topic, codec.type_name, q)
        .with_context(|| format!("cannot subscribe {topic}"))?;
    let truncate = (!a.full_length).then_some(a.truncate_length);
    loop {
        if shutdown.is_requested() || end.is_some_and(|e| Instant::now() >= e) {
            return Ok(());
        }
        let Some((raw, _info)) = sub.take()? else {
            shutdown.wait_timeout(POLL);
            continue;
        };
        if raw.0.len() > MAX_MESSAGE_BYTES {
            log::warn!(
                "{topic}: skipped a {} byte sample (more than {MAX_MESSAGE_BYTES})",
                raw.0.len()
            );
            continue;
        }
        let v = match codec.decode(&raw.0) {
            Ok(v) => specs.annotate(v),
            Err(e) => {
                log::warn!(
                    "{topic}: skipped a malformed {} sample: {e}",
                    codec.type_name
                );
                continue;
            }
        };
        let v = match select(&v, &path) {
            Ok(sel) => sel.clone(),
            Err(e) => {
                log::warn!("{topic}: --field {}: {e}", path.join("."));
                continue;
            }
        };
        if let Some(text) = echo_text(v, truncate)
            && !emit(&text)?
        {
            return Ok(());
        }
        if a.once {
            return Ok(());
        }
    }
}

/// `ros2 topic hz`'s statistics over the last `window` intervals (nanoseconds).
#[derive(Debug, Default)]
struct HzStats {
    t0: Option<u128>,
    tn: u128,
    times: std::collections::VecDeque<u128>,
    last_printed_tn: u128,
}

impl HzStats {
    fn arrival(&mut self, now_ns: u128, window: usize) {
        match self.t0 {
            Some(t0) if t0 <= now_ns => {
                self.times.push_back(now_ns - self.tn);
                self.tn = now_ns;
            }
            _ => {
                self.t0 = Some(now_ns);
                self.tn = now_ns;
                self.times.clear();
            }
        }
        while self.times.len() > window {
            self.times.pop_front();
        }
    }

    /// The report, if there is something new since the last one.
    fn report(&mut self) -> Option<String> {
        if self.times.is_empty() || self.tn == self.last_printed_tn {
            return None;
        }
        let n = self.times.len() as f64;
        let mean = self.times.iter().map(|&x| x as f64).sum::<f64>() / n;
        let rate = if mean > 0.0 { 1.0 / mean } else { 0.0 };
        let var = self
            .times
            .iter()
            .map(|&x| (x as f64 - mean).powi(2))
            .sum::<f64>()
            / n;
        let min = self.times.iter().copied().min().unwrap_or(0) as f64;
        let max = self.times.iter().copied().max().unwrap_or(0) as f64;
        self.last_printed_tn = self.tn;
        Some(format!(
            "average rate: {:.3}\n\tmin: {:.3}s max: {:.3}s std dev: {:.5}s window: {}\n",
            rate * 1e9,
            min * 1e-9,
            max * 1e-9,
            var.sqrt() * 1e-9,
            self.times.len()
        ))
    }
}

fn hz(a: HzArgs) -> anyhow::Result<()> {
    if a.window == 0 {
        return Err(usage("--window 0: must be at least 1".into()));
    }
    let end = deadline(a.timeout)?;
    let given = a
        .message_type
        .as_deref()
        .map(|t| topic_type(Some(t), &a.topic, &[]))
        .transpose()?;
    let (ctx, mut node, shutdown) = open()?;
    let topic = node
        .resolve_topic(&a.topic)
        .map_err(|e| usage(format!("topic `{}`: {e}", a.topic)))?;
    if let Some(codec) = given {
        return hz_loop(&mut node, &topic, codec, a.window, end, &shutdown);
    }
    let found = wait_for_writers(
        &ctx,
        &topic,
        end.unwrap_or_else(|| Instant::now() + TYPE_WAIT),
        &shutdown,
    );
    if shutdown.is_requested()
        || (found.is_empty()
            && a.message_type.is_none()
            && end.is_some_and(|e| Instant::now() >= e))
    {
        return Ok(());
    }
    let codec = topic_type(None, &topic, &found)?;
    hz_loop(&mut node, &topic, codec, a.window, end, &shutdown)
}

fn hz_loop(
    node: &mut NodeHandle,
    topic: &str,
    codec: Codec,
    window: usize,
    end: Option<Instant>,
    shutdown: &Shutdown,
) -> anyhow::Result<()> {
    let sub = node
        .raw_subscription(topic, codec.type_name, qos::sensor_data())
        .with_context(|| format!("cannot subscribe {topic}"))?;
    let start = Instant::now();
    let mut stats = HzStats::default();
    let mut next_print = start + Duration::from_secs(1);
    loop {
        if shutdown.is_requested() || end.is_some_and(|e| Instant::now() >= e) {
            return Ok(());
        }
        while let Some(_sample) = sub.take()? {
            stats.arrival(start.elapsed().as_nanos(), window);
        }
        if Instant::now() >= next_print {
            next_print += Duration::from_secs(1);
            if let Some(text) = stats.report()
                && !emit(&text)?
            {
                return Ok(());
            }
        }
        shutdown.wait_timeout(POLL);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hz_statistics_as_ros2_topic_hz() {
        let mut s = HzStats::default();
        assert!(s.report().is_none());
        // Arrivals at 0, 20, 40, 70 ms: intervals 20, 20, 30 ms.
        for t in [0u128, 20, 40, 70] {
            s.arrival(t * 1_000_000, 10);
        }
        let r = s.report().unwrap();
        // mean 23.333 ms -> 42.857 Hz; std dev sqrt(((10/3)^2*2 + (20/3)^2)/3) ms.
        assert_eq!(
            r,
            "average rate: 42.857\n\tmin: 0.020s max: 0.030s std dev: 0.00471s window: 3\n"
        );
        assert!(s.report().is_none(), "nothing new");
        // The window keeps the last N intervals.
        s.arrival(80_000_000, 2);
        assert_eq!(s.times.len(), 2);
    }

    #[test]
    fn field_selection_names_the_missing_field() {
        let v = Value::Msg(vec![(
            "header".into(),
            Value::Msg(vec![("frame_id".into(), Value::Str("map".into()))]),
        )]);
        assert_eq!(
            select(&v, &["header", "frame_id"]).unwrap(),
            &Value::Str("map".into())
        );
        let e = select(&v, &["header", "nope"]).unwrap_err();
        assert!(e.contains("no field `nope` in `header`"), "{e}");
        let e = select(&v, &["header", "frame_id", "x"]).unwrap_err();
        assert!(e.contains("`header.frame_id` is not a message"), "{e}");
    }
}
