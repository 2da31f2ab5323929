#!/usr/bin/env bash
# Shared body of merge.sh and lane_change.sh: starts every node of the suite as its own
# process, waits for the scenario to end (sim_bridge exits with the run's summary), stops
# everything and prints the summary. Not meant to be called directly.
#
# Options (all optional):
#   --condition uncongested|near-congested|congested   (default near-congested)
#   --strategy risk|gap50|gap85|ttc                      (default risk)
#   --seed N            traffic seed (default 1)
#   --sensor-seed N     sensor-noise seed (default 1)
#   --clock lockstep|realtime                            (default lockstep)
#   --perception ground-truth|sensors                    (default ground-truth)
#   --duration S        simulated run length after the AV appears (sim_bridge max_run_s)
#   --warm-up S         traffic-only warm-up (sim_bridge warm_up_s)
#   --timeout S         wall-clock limit of the whole run (default 600)
#   --no-record         do not start the recorder
#   --no-build          do not run cargo build
#   --log-dir DIR       node logs (default: a new directory under ${TMPDIR:-/tmp})
#   --domain N          ROS_DOMAIN_ID (default: the environment's, else 0)
# Environment: RISKMERGE_BIN_DIR (binaries; default <target>/debug), ROS_DOMAIN_ID,
# ROS_AUTOMATIC_DISCOVERY_RANGE / ROS_LOCALHOST_ONLY, ROS_STATIC_PEERS.
# Exit status: sim_bridge's (0 the scenario ran to its end), 1 on timeout, 130 on Ctrl-C.
set -uo pipefail

scenario="$1"; shift
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
condition=near-congested strategy=risk seed=1 sensor_seed=1 clock=lockstep
perception=ground-truth duration="" warm_up="" timeout=600 record=1 build=1 log_dir=""
if [ "$scenario" = lane-change ]; then strategy=risk; fi

usage() { sed -n '5,22p' "$root/launch-scripts/run_suite.sh" | sed 's/^# \{0,1\}//'; }
need() { [ $# -ge 2 ] || { echo "option $1 needs a value" >&2; exit 2; }; }
while [ $# -gt 0 ]; do
  case "$1" in
    --condition) need "$@"; condition=$2; shift 2 ;;
    --strategy) need "$@"; strategy=$2; shift 2 ;;
    --seed) need "$@"; seed=$2; shift 2 ;;
    --sensor-seed) need "$@"; sensor_seed=$2; shift 2 ;;
    --clock) need "$@"; clock=$2; shift 2 ;;
    --perception) need "$@"; perception=$2; shift 2 ;;
    --duration) need "$@"; duration=$2; shift 2 ;;
    --warm-up) need "$@"; warm_up=$2; shift 2 ;;
    --timeout) need "$@"; timeout=$2; shift 2 ;;
    --no-record) record=0; shift ;;
    --no-build) build=0; shift ;;
    --log-dir) need "$@"; log_dir=$2; shift 2 ;;
    --domain) need "$@"; export ROS_DOMAIN_ID=$2; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "unknown option $1" >&2; usage >&2; exit 2 ;;
  esac
done
case "$clock" in lockstep|realtime) ;; *) echo "--clock must be lockstep or realtime" >&2; exit 2 ;; esac

target="${CARGO_TARGET_DIR:-$root/target}"
bin="${RISKMERGE_BIN_DIR:-$target/debug}"
if [ "$build" = 1 ]; then
  pkgs=(-p riskmerge_nodes)
  [ "$record" = 1 ] && [ -d "$root/nodes/recorder" ] && pkgs+=(-p riskmerge_recorder)
  (cd "$root" && cargo build --quiet --bins "${pkgs[@]}") || { echo "cargo build failed" >&2; exit 2; }
fi
nodes=(sim_bridge risk_assessment planner controller)
[ "$perception" = sensors ] && nodes+=(perception)
for n in "${nodes[@]}"; do
  [ -x "$bin/$n" ] || { echo "missing binary $bin/$n (cargo build -p riskmerge_nodes --bins)" >&2; exit 2; }
done
if [ "$record" = 1 ] && [ ! -x "$bin/recorder" ]; then
  echo "note: $bin/recorder not built; running without recording" >&2; record=0
fi
record_flag=false
[ "$record" = 1 ] && record_flag=true
[ -n "$log_dir" ] || log_dir=$(mktemp -d "${TMPDIR:-/tmp}/riskmerge_run.XXXXXX")
mkdir -p "$log_dir"

common=(--ros-args --params-file "$root/config/suite.param.yaml"
  -p "suite.scenario:=$scenario" -p "suite.condition:=$condition" -p "suite.strategy:=$strategy"
  -p "suite.seed:=$seed" -p "suite.sensor_seed:=$sensor_seed" -p "suite.clock_mode:=$clock"
  -p "suite.perception:=$perception" -p "suite.record:=$record_flag")
sim_args=()
[ -n "$duration" ] && sim_args+=(-p "sim_bridge:max_run_s:=$duration")
[ -n "$warm_up" ] && sim_args+=(-p "sim_bridge:warm_up_s:=$warm_up")

pids=()
cleanup() {
  trap - INT TERM EXIT
  local alive=()
  for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null && alive+=("$p"); done
  [ ${#alive[@]} -gt 0 ] && kill -INT "${alive[@]}" 2>/dev/null
  for _ in $(seq 50); do
    local left=0
    for p in "${alive[@]}"; do kill -0 "$p" 2>/dev/null && left=1; done
    [ $left = 0 ] && break
    sleep 0.1
  done
  for p in "${alive[@]}"; do kill -0 "$p" 2>/dev/null && kill -KILL "$p" 2>/dev/null; done
  wait 2>/dev/null
}
trap 'cleanup; exit 130' INT TERM
trap cleanup EXIT

start() { # name, args...
  local n=$1; shift
  "$bin/$n" "$@" >"$log_dir/$n.out" 2>"$log_dir/$n.log" &
  pids+=($!)
  echo "$! $n" >>"$log_dir/pids"
}
if [ "$record" = 1 ]; then
  start recorder --ros-args --params-file "$root/config/recorder.param.yaml" -p use_sim_time:=true
fi
for n in "${nodes[@]}"; do
  [ "$n" = sim_bridge ] && continue
  params=()
  [ -f "$root/config/$n.param.yaml" ] && params=(--params-file "$root/config/$n.param.yaml")
  start "$n" "${common[@]}" --params-file "$root/config/sim_bridge.param.yaml" "${params[@]}"
done
start sim_bridge "${common[@]}" --params-file "$root/config/sim_bridge.param.yaml" \
  --params-file "$root/config/risk_assessment.param.yaml" --params-file "$root/config/planner.param.yaml" \
  --params-file "$root/config/controller.param.yaml" "${sim_args[@]}"
sim_pid=${pids[-1]}

deadline=$((SECONDS + timeout))
while kill -0 "$sim_pid" 2>/dev/null; do
  if [ $SECONDS -ge $deadline ]; then
    echo "timeout: the run did not end within ${timeout} s (logs: $log_dir)" >&2
    exit 1
  fi
  for p in "${pids[@]}"; do
    if ! kill -0 "$p" 2>/dev/null && [ "$p" != "$sim_pid" ]; then
      wait "$p"; rc=$?
      [ $rc -ne 0 ] && { echo "a node exited early with status $rc (logs: $log_dir)" >&2; tail -n 5 "$log_dir"/*.log >&2; exit 1; }
    fi
  done
  sleep 0.1
done
wait "$sim_pid"; status=$?
cleanup
if [ -s "$log_dir/sim_bridge.out" ]; then
  echo "summary: $(tail -n 1 "$log_dir/sim_bridge.out")"
else
  echo "sim_bridge printed no summary (status $status); see $log_dir/sim_bridge.log" >&2
  tail -n 5 "$log_dir/sim_bridge.log" >&2
fi
if [ "$record" = 1 ] && [ -f "$log_dir/recorder.out" ]; then
  grep '^bag:' "$log_dir/recorder.out" || true
fi
echo "logs: $log_dir"
exit $status
