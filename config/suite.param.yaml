# Shared parameters of the riskmerge node suite (crate riskmerge_node, struct SuiteParams;
# values here equal SuiteParams::default(), a test checks it). Every suite node
# (sim_bridge, perception, risk_assessment, planner, controller) reads the `suite.*` group and
# `use_sim_time`; the launch scripts pass this file to each of them before the node's own
# file. Everything a single node needs is in that node's own section, not here.
/**:
  ros__parameters:
    use_sim_time: true          # node time = /clock (published by sim_bridge)
    suite:
      clock_mode: lockstep      # lockstep | realtime
      rate_hz: 50.0             # realtime: simulation / control rate (Hz)
