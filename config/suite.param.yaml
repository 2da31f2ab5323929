# Parameters `/**` (riskmerge_node::params::SuiteParams), generated from SuiteParams::default().
# Do not edit: change the Rust default or doc comment and regenerate (a test fails when this
# file differs):
#   cargo run --quiet -- params gen
# The `suite.*` parameters shared by every node (under `/**`).
/**:
  ros__parameters:
    # Node time = /clock (published by sim_bridge); the launch scripts pass this file to every
    # node.
    use_sim_time: true
    # The `suite.*` parameters shared by every node (under `/**`).
    suite:
      # `lockstep` or `realtime`. Allowed: one of lockstep | realtime.
      clock_mode: "lockstep"
      # Real-time step rate (Hz): sim_bridge's step rate, the controller's hold period. Allowed:
      # [1, 1000].
      rate_hz: 50.0
      # How far ahead of the node's clock an input's stamp may be (s): a stamp beyond `now +
      # max_future_s` is rejected at the boundary (counted, never processed, never advancing the
      # node's progress), whatever the message type. Several steps of `rate_hz`, so a node whose
      # `/clock` lags a step behind its inputs still accepts them. Allowed: [0.01, 60].
      max_future_s: 0.5
