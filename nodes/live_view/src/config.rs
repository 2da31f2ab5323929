//! The live view's typed configuration (`live_view: ros__parameters:`). The defaults are
//! written only in [`LiveViewConfig::default`]; `config/live_view.param.yaml`, the schema and
//! the README table are generated from it (`cargo run -- params gen`).

use std::time::Duration;

use riskmerge_params::{
    Checker, NodeConfig, ParamError, ParamFile, ParamSet, Range, default_param_text, from_params,
};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// The whole live-view configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LiveViewConfig {
    /// Address the Foxglove WebSocket server listens on (127.0.0.1: this machine only;
    /// 0.0.0.0: every interface).
    pub host: String,
    /// TCP port of the Foxglove WebSocket server; 0: any free port (the bound one is printed
    /// on stdout, `live: ws://HOST:PORT`).
    pub port: i64,
    /// true: serve every topic seen in the DDS graph (in the node's namespace) whose type is a
    /// riskmerge_msgs type; false: only `topics`.
    pub serve_all: bool,
    /// Topics served when `serve_all` is false.
    pub topics: Vec<String>,
    /// Topics never served.
    pub exclude_topics: Vec<String>,
    /// Log time of a forwarded sample = the last `/clock` time received (else the receive
    /// wall time); the server then also sends that time to its clients (Foxglove's `time`
    /// capability).
    pub use_sim_time: bool,
    /// How often the DDS graph is polled for new topics (s).
    pub discovery_period_s: f64,
    /// Sleep between reads when no sample is waiting (ms).
    pub poll_period_ms: i64,
    /// Most samples held between the DDS readers and the WebSocket server; past it the oldest
    /// are dropped (counted and logged), so a slow server side never blocks DDS.
    pub queue_messages: i64,
    /// Most bytes of samples held in that queue; past it the oldest are dropped.
    pub queue_bytes: i64,
    /// Most messages queued for one WebSocket client (the Foxglove SDK's backlog); past it
    /// that client's oldest are dropped, so a slow client delays no other.
    pub client_queue_messages: i64,
}

/// Name of the defaults layer in messages.
pub const DEFAULTS_NAME: &str = "<defaults of live_view>";

impl Default for LiveViewConfig {
    /// The shipped defaults, written only here (`config/live_view.param.yaml` is generated
    /// from them).
    fn default() -> Self {
        LiveViewConfig {
            host: "127.0.0.1".into(),
            // foxglove_bridge's port, the Foxglove app's default for a WebSocket connection.
            port: 8765,
            serve_all: true,
            topics: vec!["/clock".into(), "/risk/merge".into()],
            exclude_topics: vec!["/parameter_events".into()],
            use_sim_time: false,
            discovery_period_s: 0.2,
            poll_period_ms: 2,
            queue_messages: 4096,
            queue_bytes: 64 * 1024 * 1024,
            client_queue_messages: 1024,
        }
    }
}

impl NodeConfig for LiveViewConfig {
    const NODE_NAME: &'static str = "live_view";

    fn validate(&self, check: &mut Checker) {
        check.rule(
            "host",
            &self.host,
            valid_host(&self.host),
            "an IPv4 or IPv6 address or a host name",
        );
        check.range("port", self.port as f64, Range::closed(0.0, 65535.0));
        check.range(
            "discovery_period_s",
            self.discovery_period_s,
            Range::open(0.0, 60.0),
        );
        check.range(
            "poll_period_ms",
            self.poll_period_ms as f64,
            Range::closed(0.0, 1000.0),
        );
        check.range(
            "queue_messages",
            self.queue_messages as f64,
            Range::closed(1.0, 1_000_000.0),
        );
        check.range(
            "queue_bytes",
            self.queue_bytes as f64,
            Range::closed(1024.0, 4_294_967_296.0),
        );
        check.range(
            "client_queue_messages",
            self.client_queue_messages as f64,
            Range::closed(1.0, 1_000_000.0),
        );
        for t in self.topics.iter().chain(&self.exclude_topics) {
            check.rule(
                "topics",
                t,
                t.starts_with('/'),
                "absolute topic names (/a/b)",
            );
        }
    }
}

/// A host name or address as a listener takes it: not empty, no blank, no `/`, no scheme.
fn valid_host(host: &str) -> bool {
    !host.is_empty()
        && host.len() <= 253
        && host
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '.' | '-' | ':' | '_'))
}

impl LiveViewConfig {
    /// The shipped defaults with `later` (from `--params-file` and `-p`) applied on top.
    pub fn from_sets(later: ParamSet) -> Result<Self, ParamError> {
        let mut set = ParamFile::parse(&default_param_text::<Self>()?, DEFAULTS_NAME)?
            .params_for(&format!("/{}", Self::NODE_NAME));
        set.merge(later);
        from_params(&set)
    }

    /// The port as a TCP port number (validated to 0..=65535).
    pub fn port(&self) -> u16 {
        u16::try_from(self.port).unwrap_or(0)
    }

    /// Sleep between reads when no sample is waiting.
    pub fn poll_period(&self) -> Duration {
        Duration::from_millis(u64::try_from(self.poll_period_ms).unwrap_or(2))
    }

    /// How often the graph is polled.
    pub fn discovery_period(&self) -> Duration {
        Duration::from_secs_f64(self.discovery_period_s)
    }

    /// The bounds of the queue between DDS and the server.
    pub fn queue_limits(&self) -> crate::backlog::Limits {
        crate::backlog::Limits {
            messages: usize::try_from(self.queue_messages).unwrap_or(1).max(1),
            bytes: usize::try_from(self.queue_bytes).unwrap_or(1024),
        }
    }

    /// The Foxglove SDK's per-client backlog.
    pub fn client_queue(&self) -> usize {
        usize::try_from(self.client_queue_messages)
            .unwrap_or(1)
            .max(1)
    }
}

/// `ws://HOST:PORT`, the URL a client connects to (an IPv6 address in brackets).
pub fn ws_url(host: &str, port: u16) -> String {
    if host.contains(':') {
        format!("ws://[{host}]:{port}")
    } else {
        format!("ws://{host}:{port}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<LiveViewConfig, ParamError> {
        let set = ParamFile::parse(text, "x.yaml")?.params_for("/live_view");
        LiveViewConfig::from_sets(set)
    }

    #[test]
    fn shipped_defaults_parse() {
        let c = parse("live_view:\n  ros__parameters: {}\n").unwrap();
        assert_eq!(c, LiveViewConfig::default());
        assert_eq!(c.port(), 8765);
        assert_eq!(c.host, "127.0.0.1");
        assert_eq!(c.queue_limits().messages, 4096);
    }

    #[test]
    fn bad_values_are_named() {
        for (text, key) in [
            ("port: 70000", "port"),
            ("port: -1", "port"),
            ("host: ''", "host"),
            ("host: 'ws://x'", "host"),
            ("queue_messages: 0", "queue_messages"),
            ("queue_bytes: 10", "queue_bytes"),
            ("client_queue_messages: 0", "client_queue_messages"),
            ("discovery_period_s: 0.0", "discovery_period_s"),
            ("topics: ['risk/merge']", "topics"),
        ] {
            let e = parse(&format!("live_view:\n  ros__parameters:\n    {text}\n"))
                .unwrap_err()
                .to_string();
            assert!(e.contains(key), "{text}: {e}");
        }
        let e = parse("live_view:\n  ros__parameters:\n    prot: 1\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("prot"), "{e}");
    }

    #[test]
    fn port_zero_and_other_hosts_are_allowed() {
        let c = parse("live_view:\n  ros__parameters:\n    port: 0\n    host: '::1'\n").unwrap();
        assert_eq!(c.port(), 0);
        assert_eq!(ws_url(&c.host, 4242), "ws://[::1]:4242");
        assert_eq!(ws_url("127.0.0.1", 8765), "ws://127.0.0.1:8765");
    }
}
