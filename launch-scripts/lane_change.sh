#!/usr/bin/env bash
# Runs one discretionary lane change with the whole node suite (strategies risk | ttc) and
# prints the run's summary. Options: launch-scripts/lane_change.sh --help (see run_suite.sh).
exec "$(dirname "${BASH_SOURCE[0]}")/run_suite.sh" lane-change "$@"
