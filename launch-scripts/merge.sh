#!/usr/bin/env bash
# Runs one freeway merge with the whole node suite, each node its own process, and prints
# the run's summary. Options: launch-scripts/merge.sh --help (see run_suite.sh).
exec "$(dirname "${BASH_SOURCE[0]}")/run_suite.sh" merge "$@"
