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
#   --perception sensors|ground-truth   (default sensors: the perception node estimates the
#                       surroundings from the simulated cameras, radars, GPS and odometry;
#                       ground-truth: sim_bridge publishes the exact surroundings, as the
#                       in-process experiments use, for evaluation)
#   --backend builtin|sumo   traffic simulator of sim_bridge (default builtin; sumo needs
#                       `pip install eclipse-sumo`, e.g. tests/python/setup-venv.sh)
#   --duration S        simulated run length after the AV appears (sim_bridge max_run_s)
#   --warm-up S         traffic-only warm-up (sim_bridge warm_up_s)
#   --timeout S         wall-clock limit of the whole run (default 600)
#   --no-record         do not start the recorder
#   --bag-dir DIR       directory the bag is written into (default: bags/ of the working directory)
#   --bag-name NAME     bag name (default: riskmerge_YYYYmmdd_HHMMSS, UTC)
#   --bag-form F        directory (NAME/NAME_0.mcap + metadata.yaml, default) | file (NAME.mcap)
#   --live              also start the live_view node: the suite's topics over the Foxglove
#                       WebSocket protocol, for the Foxglove app or Lichtblick (prints
#                       `live: ws://127.0.0.1:PORT` once it listens)
#   --live-port N       port of --live (default 8765; 0 = any free port)
#   --no-build          do not run cargo build (by default it runs, showing its progress;
#                       the first build of a fresh clone takes several minutes)
#   --log-dir DIR       node logs (default: a new directory under ${TMPDIR:-/tmp})
#   --domain N          ROS_DOMAIN_ID (default: the environment's, else 0)
#   --namespace NS      run the whole suite in namespace NS (/av1): every node gets
#                       -r __ns:=NS and its /clock remapped to NS/clock (its own simulator's
#                       clock), so several suites share one domain; the recorder records NS's
#                       topics only. --node-args/--fault names stay as given (absolute ones
#                       are not moved)
#   --rt-priority N     realtime clock: run every node SCHED_FIFO at priority N, sim_bridge
#                       (the clock) at N+1 (default 10; 0 = the normal scheduler; needs
#                       CAP_SYS_NICE or an rtprio limit)
#   --respawn           restart a node (not sim_bridge) that exits before the run ends, as
#                       ROS 2 launch's respawn="true" does; a respawned recorder writes a new
#                       bag, NAME_1, NAME_2, ... (the first one stays as the kill left it)
#   --respawn-delay S   wait this long before the first restart of a node; each further
#                       restart of it waits twice as long, at most 30 s (default 1)
#   --respawn-limit N   restart one node at most N times (default 5); past it a recorder
#                       stays down (the run goes on unrecorded), another node ends the run
#                       (a recorder that exits 3 found the disk full: it finished its bag)
#   --node-args NODE "ARGS"  extra --ros-args for one node, e.g. a remapping
#                       (--node-args risk_assessment "-r /risk/merge:=/faults/risk/merge")
#   --fault "ARGS"      also start a fault_injector node with these --ros-args (repeatable),
#                       e.g. "-p input_topic:=/faults/risk/merge -p output_topic:=/risk/merge
#                       -p type:=riskmerge_msgs/msg/MergeRisk -p mode:=delay -p delay_s:=0.5"
# Environment: RISKMERGE_BIN_DIR (binaries; default <target>/debug), RISKMERGE_WRAP_<node>
# (command prefix for one node, e.g. RISKMERGE_WRAP_risk_assessment="ip netns exec h2"), ROS_DOMAIN_ID,
# ROS_AUTOMATIC_DISCOVERY_RANGE / ROS_LOCALHOST_ONLY, ROS_STATIC_PEERS.
# Exit status: sim_bridge's (0 the scenario ran to its end), 1 on timeout, 130 on Ctrl-C.
set -uo pipefail

scenario="$1"; shift
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
condition=near-congested strategy=risk seed=1 sensor_seed=1 clock=lockstep
perception=sensors backend=builtin duration="" warm_up="" timeout=600 record=1 build=1 log_dir=""
rec_args=()
live=0 live_port=8765
namespace=""
rt_priority=10
respawn=0 respawn_delay=1 respawn_limit=5
declare -A node_args=()
faults=()
if [ "$scenario" = lane-change ]; then strategy=risk; fi

usage() { sed -n '5,57p' "$root/launch-scripts/run_suite.sh" | sed 's/^# \{0,1\}//'; }
need() { [ $# -ge 2 ] || { echo "option $1 needs a value" >&2; exit 2; }; }
while [ $# -gt 0 ]; do
  case "$1" in
    --condition) need "$@"; condition=$2; shift 2 ;;
    --strategy) need "$@"; strategy=$2; shift 2 ;;
    --seed) need "$@"; seed=$2; shift 2 ;;
    --sensor-seed) need "$@"; sensor_seed=$2; shift 2 ;;
    --clock) need "$@"; clock=$2; shift 2 ;;
    --perception) need "$@"; perception=$2; shift 2 ;;
    --backend) need "$@"; backend=$2; shift 2 ;;
    --duration) need "$@"; duration=$2; shift 2 ;;
    --warm-up) need "$@"; warm_up=$2; shift 2 ;;
    --timeout) need "$@"; timeout=$2; shift 2 ;;
    --no-record) record=0; shift ;;
    --bag-dir) need "$@"; rec_args+=(-p "output_dir:=$2"); shift 2 ;;
    --bag-name) need "$@"; rec_args+=(-p "bag_name:=$2"); shift 2 ;;
    --bag-form) need "$@"; rec_args+=(-p "form:=$2"); shift 2 ;;
    --live) live=1; shift ;;
    --live-port) need "$@"; live_port=$2; shift 2 ;;
    --no-build) build=0; shift ;;
    --log-dir) need "$@"; log_dir=$2; shift 2 ;;
    --domain) need "$@"; export ROS_DOMAIN_ID=$2; shift 2 ;;
    --namespace) need "$@"; namespace=$2; shift 2 ;;
    --rt-priority) need "$@"; rt_priority=$2; shift 2 ;;
    --respawn) respawn=1; shift ;;
    --respawn-delay) need "$@"; respawn_delay=$2; shift 2 ;;
    --respawn-limit) need "$@"; respawn_limit=$2; shift 2 ;;
    --node-args) [ $# -ge 3 ] || { echo "option --node-args needs NODE and ARGS" >&2; exit 2; }
      node_args[$2]="${node_args[$2]:-} $3"; shift 3 ;;
    --fault) need "$@"; faults+=("$2"); shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "unknown option $1" >&2; usage >&2; exit 2 ;;
  esac
done
case "$clock" in lockstep|realtime) ;; *) echo "--clock must be lockstep or realtime" >&2; exit 2 ;; esac
case "$backend" in builtin|sumo) ;; *) echo "--backend must be builtin or sumo" >&2; exit 2 ;; esac
[[ "$live_port" =~ ^[0-9]{1,5}$ ]] && [ "$live_port" -le 65535 ] \
  || { echo "--live-port must be a TCP port 0..65535 (got '$live_port')" >&2; exit 2; }
if [ -n "$namespace" ]; then
  # A ROS namespace: /name(/name)*, names of letters, digits and _ not starting with a digit.
  [[ "$namespace" =~ ^(/[A-Za-z_][A-Za-z0-9_]*)+$ ]] \
    || { echo "--namespace must be a ROS namespace like /av1 (got '$namespace')" >&2; exit 2; }
fi

target="${CARGO_TARGET_DIR:-$root/target}"
bin="${RISKMERGE_BIN_DIR:-$target/debug}"
if [ "$build" = 1 ]; then
  # The root package riskmerge holds every node binary and the CLI (`riskmerge gaps` gives
  # the gap strategies their critical gaps).
  echo "build: cargo build --bins -p riskmerge (the first build of a fresh clone takes several minutes)"
  (cd "$root" && cargo build --bins -p riskmerge) || { echo "cargo build failed" >&2; exit 2; }
fi
nodes=(sim_bridge risk_assessment planner controller)
[ "$perception" = sensors ] && nodes+=(perception)
[ ${#faults[@]} -gt 0 ] && [ ! -x "$bin/fault_injector" ] && {
  echo "missing binary $bin/fault_injector (cargo build --workspace --bins)" >&2; exit 2; }
for n in "${nodes[@]}"; do
  [ -x "$bin/$n" ] || { echo "missing binary $bin/$n (cargo build --workspace --bins)" >&2; exit 2; }
done
[ "$live" = 1 ] && [ ! -x "$bin/live_view" ] && {
  echo "missing binary $bin/live_view (cargo build --workspace --bins)" >&2; exit 2; }
if [ "$record" = 1 ] && [ ! -x "$bin/recorder" ]; then
  echo "note: $bin/recorder not built; running without recording" >&2; record=0
fi
record_flag=false
[ "$record" = 1 ] && record_flag=true
[ -n "$log_dir" ] || log_dir=$(mktemp -d "${TMPDIR:-/tmp}/riskmerge_run.XXXXXX")
mkdir -p "$log_dir"
# Real time on a shared machine: under the normal time-sharing scheduler a node can wait
# tens of milliseconds for a core (the 20 ms step is then missed); SCHED_FIFO runs the
# suite's processes (and their DDS threads) first, sim_bridge (the clock) above the others.
# Every node blocks between messages, so they take only the CPU they need.
rt=()
if [ "$clock" = realtime ] && [ "$rt_priority" != 0 ]; then
  if command -v chrt >/dev/null && chrt -f "$((rt_priority + 1))" true 2>/dev/null; then
    rt=(chrt -f "$rt_priority")
  else
    echo "note: cannot run SCHED_FIFO priority $rt_priority (chrt missing or not permitted);" \
      "real-time mode uses the normal scheduler and may miss steps on a loaded machine" >&2
  fi
fi

# Each node gets only its own parameters (rcl rule): /** (suite.param.yaml: clock mode,
# rate), its own file, the road (config/map/<scenario>.param.yaml) where it needs it, and
# the run options as its own keys.
cfg="$root/config"
case "$scenario" in
  merge) map_file="$cfg/map/merge.param.yaml" planner_scenario=merge target_lane=1
    strategy_key=merge.strategy
    lanes=() ;;
  # The lane change starts in sim_bridge's ego.lane_change_lane (2) and changes into the
  # road's highest lane (map.highest_lane, 3); the planner's defaults are 1 -> 2.
  lane-change) map_file="$cfg/map/lane_change.param.yaml" planner_scenario=lane_change target_lane=3
    strategy_key=lane_change.strategy
    lanes=(-p lane_change.origin_lane:=2 -p lane_change.target_lane:=3) ;;
  *) echo "unknown scenario $scenario" >&2; exit 2 ;;
esac
common=(--ros-args --params-file "$cfg/suite.param.yaml" -p "suite.clock_mode:=$clock")
ns_args=()
[ -n "$namespace" ] && ns_args=(-r "__ns:=$namespace" -r "/clock:=$namespace/clock")
common+=("${ns_args[@]}")
sim_args=(--params-file "$cfg/sim_bridge.param.yaml" --params-file "$map_file"
  -p "kind:=$scenario" -p "condition:=$condition" -p "strategy:=$strategy" -p "seed:=$seed"
  -p "sensor_seed:=$sensor_seed" -p "perception:=$perception" -p "record:=$record_flag"
  -p "backend:=$backend")
[ "$live" = 1 ] && sim_args+=(-p live:=true)
[ -n "$duration" ] && sim_args+=(-p "max_run_s:=$duration")
[ -n "$warm_up" ] && sim_args+=(-p "warm_up_s:=$warm_up")
planner_args=(--params-file "$cfg/planner.param.yaml" -p "scenario:=$planner_scenario"
  -p "$strategy_key:=$strategy" "${lanes[@]}" -p "run.label:=${scenario}_${condition}"
  -p "run.seed:=$seed")
case "$strategy" in
  gap50|gap85)
    # The critical gaps of the condition: the calibration pass `riskmerge experiment` runs.
    [ -x "$bin/riskmerge" ] || { echo "missing binary $bin/riskmerge (cargo build -p riskmerge)" >&2; exit 2; }
    "$bin/riskmerge" gaps --condition "$condition" --backend "$backend" \
      --params-out "$log_dir/critical_gaps.param.yaml" 2>>"$log_dir/gaps.log" \
      || { echo "riskmerge gaps failed (logs: $log_dir/gaps.log)" >&2; tail -n 5 "$log_dir/gaps.log" >&2; exit 2; }
    planner_args+=(--params-file "$log_dir/critical_gaps.param.yaml") ;;
esac
# Each node's own arguments, as an array (no string is ever re-parsed by the shell).
own_args_of() { # node -> the array `own`
  case "$1" in
    sim_bridge) own=("${sim_args[@]}") ;;
    perception) own=(--params-file "$cfg/perception.param.yaml" --params-file "$map_file"
      -p "target_lane:=$target_lane") ;;
    risk_assessment) own=(--params-file "$cfg/risk_assessment.param.yaml") ;;
    planner) own=("${planner_args[@]}") ;;
    controller) own=(--params-file "$cfg/controller.param.yaml" --params-file "$map_file") ;;
    *) own=() ;;
  esac
}

pids=()
declare -A pid_name=() respawns=()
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

# Every node gets PR_SET_PDEATHSIG (setpriv, right before the binary so the pid stays the
# node's): if this launcher dies, even by kill -9, the kernel signals its nodes and none is
# left orphaned to answer the next run on the same domain (the recorder gets TERM, so that
# it finishes its bag; the others KILL).
pdeath=()
if command -v setpriv >/dev/null && setpriv --pdeathsig KILL true 2>/dev/null; then
  pdeath=(setpriv --pdeathsig)
else
  echo "note: setpriv --pdeathsig unavailable; nodes outlive a launcher killed with -9" >&2
fi
start() { # name, args...
  local n=$1; shift
  # The node's arguments, NUL-separated, for a respawn (never re-parsed by the shell).
  printf '%s\0' "$@" >"$log_dir/$n.args"
  local extra=()
  [ -n "${node_args[$n]:-}" ] && read -r -a extra <<<"${node_args[$n]}"
  # RISKMERGE_WRAP_<node>: a command prefix for that node, e.g. "ip netns exec host2" (it
  # must exec the node, so that the pid is the node's).
  local wrap_var="RISKMERGE_WRAP_$n"
  local wrap=()
  [ -n "${!wrap_var:-}" ] && read -r -a wrap <<<"${!wrap_var}"
  local prio=("${rt[@]}")
  [ "$n" = sim_bridge ] && [ ${#rt[@]} -gt 0 ] && prio=(chrt -f "$((rt_priority + 1))")
  local exe=$n
  case "$n" in fault_injector*) exe=fault_injector ;; esac
  local death=()
  if [ ${#pdeath[@]} -gt 0 ]; then
    death=("${pdeath[@]}" KILL)
    [ "$n" = recorder ] && death=("${pdeath[@]}" TERM)
  fi
  "${prio[@]}" "${wrap[@]}" "${death[@]}" "$bin/$exe" "$@" "${extra[@]}" >>"$log_dir/$n.out" 2>>"$log_dir/$n.log" &
  pids+=($!)
  pid_name[$!]=$n
  echo "$! $n" >>"$log_dir/pids"
  echo "started $n (pid $!, log $log_dir/$n.log)"
}
# Restarts node $1 (its last arguments; a recorder gets the next bag name), waiting
# respawn_delay * 2^(k-1) s (at most 30 s) before the k-th restart. Returns 1 past
# respawn_limit restarts (the node is not restarted).
respawn_node() {
  local n=$1
  local k=$(( ${respawns[$n]:-0} + 1 ))
  if [ "$k" -gt "$respawn_limit" ]; then
    echo "not respawning $n: restarted $respawn_limit time(s) already (--respawn-limit)" >&2
    return 1
  fi
  respawns[$n]=$k
  local args=()
  mapfile -d '' -t args <"$log_dir/$n.args"
  if [ "$n" = recorder ]; then
    local first
    first=$(grep -m1 '^bag:' "$log_dir/recorder.out" | sed 's/^bag: //')
    # The first bag's name, not the previous respawn's.
    [ "$k" -gt 1 ] && unset 'args[-1]' 'args[-2]'
    args+=(-p "bag_name:=$(basename "${first%.mcap}")_$k")
  fi
  local delay
  delay=$(awk -v d="$respawn_delay" -v k="$k" 'BEGIN { x = d * 2 ^ (k - 1); if (x > 30) x = 30; print x }')
  echo "respawning $n ($k) in $delay s" >&2
  sleep "$delay"
  start "$n" "${args[@]}"
}
if [ "$record" = 1 ]; then
  start recorder --ros-args --params-file "$root/config/recorder.param.yaml" -p use_sim_time:=true \
    "${ns_args[@]}" "${rec_args[@]}"
fi
if [ "$live" = 1 ]; then
  start live_view --ros-args --params-file "$root/config/live_view.param.yaml" -p use_sim_time:=true \
    -p "port:=$live_port" "${ns_args[@]}"
  # Its address once it listens (the bound port with --live-port 0).
  live_line=""
  for _ in $(seq 100); do
    live_line=$(grep -m1 '^live: ' "$log_dir/live_view.out" 2>/dev/null) && break
    kill -0 "${pids[-1]}" 2>/dev/null || break
    sleep 0.1
  done
  if [ -z "$live_line" ]; then
    echo "live_view did not start (logs: $log_dir/live_view.log)" >&2
    tail -n 5 "$log_dir/live_view.log" >&2
    exit 1
  fi
  echo "$live_line"
fi
for i in "${!faults[@]}"; do
  read -r -a fargs <<<"${faults[$i]}"
  start "fault_injector_$((i + 1))" --ros-args --params-file "$root/config/suite.param.yaml" \
    -r "__node:=fault_injector_$((i + 1))" "${ns_args[@]}" "${fargs[@]}"
done
for n in "${nodes[@]}"; do
  [ "$n" = sim_bridge ] && continue
  own_args_of "$n"
  start "$n" "${common[@]}" "${own[@]}"
done
own_args_of sim_bridge
start sim_bridge "${common[@]}" "${own[@]}"
sim_pid=${pids[-1]}
# sim_bridge's progress lines (stdout, every run.progress_s of sim time): on a terminal one
# line shown in place, otherwise every tenth line; tail ends with sim_bridge.
if [ -t 1 ]; then
  tail -n +1 -F --pid="$sim_pid" "$log_dir/sim_bridge.out" 2>/dev/null | while IFS= read -r line; do
    case "$line" in progress:*) printf '\r\033[K%s' "${line:0:$(( ${COLUMNS:-120} - 1 ))}" ;; esac
  done &
else
  tail -n +1 -F --pid="$sim_pid" "$log_dir/sim_bridge.out" 2>/dev/null \
    | awk '/^progress:/ { if (n++ % 10 == 0) { print; fflush() } }' &
fi
progress_pid=$!

deadline=$((SECONDS + timeout))
while kill -0 "$sim_pid" 2>/dev/null; do
  if [ $SECONDS -ge $deadline ]; then
    echo "timeout: the run did not end within ${timeout} s (logs: $log_dir)" >&2
    exit 1
  fi
  for p in "${pids[@]}"; do
    if ! kill -0 "$p" 2>/dev/null && [ "$p" != "$sim_pid" ] && [ -n "${pid_name[$p]:-}" ]; then
      wait "$p"; rc=$?
      n=${pid_name[$p]}
      unset "pid_name[$p]"
      if [ "$respawn" = 1 ]; then
        echo "$n (pid $p) exited with status $rc" >&2
        [ "$n" = recorder ] && [ $rc = 3 ] && echo "recorder: the disk is full" >&2
        if ! respawn_node "$n"; then
          if [ "$n" != recorder ]; then
            echo "$n is down for good (logs: $log_dir)" >&2; exit 1
          fi
          echo "the run goes on without recording" >&2
        fi
      elif [ $rc -ne 0 ]; then
        echo "a node exited early with status $rc (logs: $log_dir)" >&2; tail -n 5 "$log_dir"/*.log >&2; exit 1
      fi
    fi
  done
  sleep 0.1
done
wait "$sim_pid"; status=$?
wait "$progress_pid" 2>/dev/null
[ -t 1 ] && printf '\r\033[K'
cleanup
if [ -s "$log_dir/sim_bridge.out" ] && tail -n 1 "$log_dir/sim_bridge.out" | grep -q '^{'; then
  echo "summary: $(tail -n 1 "$log_dir/sim_bridge.out")"
else
  echo "sim_bridge printed no summary (status $status); see $log_dir/sim_bridge.log" >&2
  tail -n 5 "$log_dir/sim_bridge.log" >&2
fi
if [ "$record" = 1 ] && [ -f "$log_dir/recorder.out" ]; then
  grep '^bag:' "$log_dir/recorder.out" || true
fi
for n in "${!respawns[@]}"; do echo "respawned: $n ${respawns[$n]}"; done
echo "logs: $log_dir"
exit $status
