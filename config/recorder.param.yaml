# Parameters `recorder` (riskmerge_recorder::config::RecorderConfig), generated from
# RecorderConfig::default(). Do not edit: change the Rust default or doc comment and regenerate
# (a test fails when this file differs):
#   cargo run --quiet -- params gen
# The whole recorder configuration.
recorder:
  ros__parameters:
    # true: record every topic seen in the DDS graph whose type is a riskmerge_msgs type
    # (standard or custom); false: only `topics`.
    record_all: true
    # Topics recorded when `record_all` is false. Allowed: absolute topic names (/a/b).
    topics: ["/clock", "/risk/merge"]
    # Topics never recorded.
    exclude_topics: ["/parameter_events"]
    # Record `/clock` (rosgraph_msgs/msg/Clock) like any topic.
    record_clock: true
    # Directory the bags are written into (created if missing). Allowed: a non-empty path.
    output_dir: "bags"
    # Bag name; empty: `riskmerge_YYYYmmdd_HHMMSS` (UTC). Allowed: a name without '/' (or
    # empty).
    bag_name: ""
    # `directory`: `<name>/<name>_0.mcap` + `metadata.yaml`; `file`: `<name>.mcap`. Allowed: one
    # of directory | file.
    form: "directory"
    # Longest time a chunk stays open (s): `kill -9` loses at most this. Allowed: (0, 3600).
    chunk_interval_s: 0.5
    # Largest chunk (bytes, uncompressed): a chunk this large is written out earlier. Allowed:
    # [1024, 1073741824].
    chunk_size_bytes: 4194304
    # Chunk compression. Allowed: one of none | zstd | lz4.
    compression: "zstd"
    # Log time = the last `/clock` time received (else the receive wall time).
    use_sim_time: false
    # How often the DDS graph is polled for new topics (s). Allowed: (0, 60).
    discovery_period_s: 0.2
    # Sleep between reads when no sample is waiting (ms). Allowed: [0, 1000].
    poll_period_ms: 2
