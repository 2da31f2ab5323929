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
