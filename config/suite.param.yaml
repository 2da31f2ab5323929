# Shared parameters of the riskmerge node suite (crate riskmerge_suite, struct SuiteParams;
# values here equal SuiteParams::default()). Every suite node (sim_bridge, perception,
# risk_assessment, planner, controller) reads the `suite.*` group and `use_sim_time`; the
# launch scripts pass this file to each of them before the node's own file, then the -p
# overrides of their options. Durations are wall-clock seconds unless they say otherwise.
/**:
  ros__parameters:
    use_sim_time: true          # node time = /clock (published by sim_bridge)
    suite:
      clock_mode: lockstep      # lockstep | realtime
      scenario: merge           # merge | lane-change
      condition: near-congested # uncongested | near-congested | congested
      strategy: risk            # risk | gap50 | gap85 (merge) | risk | ttc (lane change)
      seed: 1                   # traffic seed
      sensor_seed: 1            # sensor-noise seed
      record: false             # the launch scripts set true when the recorder runs: sim_bridge then
                                #   starts once the recorder reads every topic
      perception: ground-truth  # ground-truth: sim_bridge publishes exact Surroundings (as the
                                #   in-process runner) | sensors: raw sensors -> perception node
      step_timeout_s: 10.0      # lockstep: a step not answered within this ends the run (exit 1)
      start_timeout_s: 30.0     # the other nodes must be discovered within this
      resend_s: 0.5             # lockstep: resend an unanswered step after this
      rate_hz: 50.0             # realtime: simulation / control rate (Hz)
      node_silence_s: 3.0       # sim_bridge: a node silent on /diagnostics this long (wall s) is
                                #   reported dead (ERROR, check `nodes`); nodes report every second
