# Parameters `live_view` (riskmerge_live_view::config::LiveViewConfig), generated from
# LiveViewConfig::default(). Do not edit: change the Rust default or doc comment and regenerate
# (a test fails when this file differs):
#   cargo run --quiet -- params gen
# The whole live-view configuration.
live_view:
  ros__parameters:
    # Address the Foxglove WebSocket server listens on (127.0.0.1: this machine only; 0.0.0.0:
    # every interface). Allowed: an IPv4 or IPv6 address or a host name.
    host: "127.0.0.1"
    # TCP port of the Foxglove WebSocket server; 0: any free port (the bound one is printed on
    # stdout, `live: ws://HOST:PORT`). Allowed: [0, 65535].
    port: 8765
    # true: serve every topic seen in the DDS graph (in the node's namespace) whose type is a
    # riskmerge_msgs type; false: only `topics`.
    serve_all: true
    # Topics served when `serve_all` is false. Allowed: absolute topic names (/a/b).
    topics: ["/clock", "/risk/merge"]
    # Topics never served.
    exclude_topics: ["/parameter_events"]
    # Log time of a forwarded sample = the last `/clock` time received (else the receive wall
    # time); the server then also sends that time to its clients (Foxglove's `time` capability).
    use_sim_time: false
    # How often the DDS graph is polled for new topics (s). Allowed: (0, 60).
    discovery_period_s: 0.2
    # Sleep between reads when no sample is waiting (ms). Allowed: [0, 1000].
    poll_period_ms: 2
    # Most samples held between the DDS readers and the WebSocket server; past it the oldest are
    # dropped (counted and logged), so a slow server side never blocks DDS. Allowed: [1,
    # 1000000].
    queue_messages: 4096
    # Most bytes of samples held in that queue; past it the oldest are dropped. Allowed: [1024,
    # 4294967296].
    queue_bytes: 67108864
    # Most messages queued for one WebSocket client (the Foxglove SDK's backlog); past it that
    # client's oldest are dropped, so a slow client delays no other. Allowed: [1, 1000000].
    client_queue_messages: 1024
