# Parameters of the recorder node (crate riskmerge_recorder, struct RecorderConfig).
# These are the shipped defaults: RecorderConfig::default() is parsed from this file, so
# defaults are written only here.
recorder:
  ros__parameters:
    record_all: true            # true: every topic seen in the DDS graph whose type is a
                                #   riskmerge_msgs type (standard or custom); false: `topics`
    topics: ["/clock", "/risk/merge"]  # topics recorded when record_all is false
    exclude_topics: ["/parameter_events"]  # never recorded
    record_clock: true          # record /clock (rosgraph_msgs/msg/Clock) like any topic
    output_dir: bags            # directory bags are written into (created if missing)
    bag_name: ""                # "" -> riskmerge_YYYYmmdd_HHMMSS from the UTC wall clock
    form: directory             # directory: <name>/<name>_0.mcap + metadata.yaml | file: <name>.mcap
    chunk_interval_s: 0.5       # s: a chunk open this long is written out; kill -9 loses at most this
    chunk_size_bytes: 4194304   # bytes: a chunk this large is written out earlier
    compression: zstd           # none | zstd | lz4 (chunk compression)
    use_sim_time: false         # log time = last /clock time received (else the receive wall time)
    discovery_period_s: 0.2     # s: how often the DDS graph is polled for new topics
    poll_period_ms: 2           # ms: sleep between reads when no sample is waiting
