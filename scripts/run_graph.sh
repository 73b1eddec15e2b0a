#!/usr/bin/env bash
# Runs an evolution over the ROS 2 graph, no ROS install needed: starts N worker pairs
# (arena_sim_node + snn_controller_node in namespaces /w0 … /w{N-1}), runs
# `evolver_node evolve --backend graph` over them, and stops every process it started
# (SIGTERM, then waits) when the evolver ends, on Ctrl-C, on SIGTERM, or on any error.
#
#   scripts/run_graph.sh [--workers N] [--profile release|debug] [--topics frame|all] [--record-pair] [--no-pin] -- EVOLVE_ARGS...
#   e.g. scripts/run_graph.sh --workers 2 -- --task tmaze --synapse unipolar --population 20 --generations 20 --out results/x
#
# --topics sets what the evolving pairs publish (frame: only the lock-step topics, the default).
# --record-pair starts one more pair, in /rec with every topic, and has the evolver record
# from it (`--record-worker /rec`), so that `--record` works while the others carry frames only.
# Each worker pair runs on one CPU (pair k on CPU k mod the CPUs allowed here, scripts/cpus.sh:
# about twice the lock-step rate of a pair spread over two CPUs); --no-pin leaves it to the OS.
# Domain: $ROS_DOMAIN_ID (default 0). DDS stays on 127.0.0.1 unless
# ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET is exported. Builds the binaries if they are missing.
# Logs of the nodes go to $LOG_DIR (default: a temp dir, printed).
set -euo pipefail
cd "$(dirname "$0")/.."

source scripts/cpus.sh
workers=1 profile=release topics=frame pin=1 record_pair=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --workers) workers="$2"; shift 2 ;;
    --profile) profile="$2"; shift 2 ;;
    --topics) topics="$2"; shift 2 ;;
    --no-pin) pin=0; shift ;;
    --record-pair) record_pair=1; shift ;;
    --) shift; break ;;
    -h|--help) sed -n '2,18p' "$0"; exit 0 ;;
    *) echo "run_graph.sh: unknown option $1 (evolver arguments go after --)" >&2; exit 64 ;;
  esac
done
[[ "$workers" =~ ^[1-9][0-9]*$ ]] || { echo "run_graph.sh: --workers must be a positive integer" >&2; exit 64; }

target="${CARGO_TARGET_DIR:-target}/$profile"
bins=(arena_sim_node snn_controller_node evolver_node)
for b in "${bins[@]}"; do
  if [[ ! -x "$target/$b" ]]; then
    flag=(); [[ "$profile" == release ]] && flag=(--release)
    echo "== building ${bins[*]} ($profile)"
    cargo build "${flag[@]}" -p arena_sim_node -p snn_controller_node -p evolver_node --bins
    break
  fi
done

domain="${ROS_DOMAIN_ID:-0}"
log_dir="${LOG_DIR:-$(mktemp -d -t run_graph.XXXXXX)}"
mkdir -p "$log_dir"
pids=() evolver=""
# Stops the evolver first (a background job of a script ignores SIGINT: SIGTERM it), then
# every node, and waits for each.
stop() {
  trap - EXIT INT TERM
  if [[ -n "$evolver" ]]; then
    kill -TERM "$evolver" 2>/dev/null || true
    wait "$evolver" 2>/dev/null || true
  fi
  if [[ ${#pids[@]} -gt 0 ]]; then
    kill -TERM "${pids[@]}" 2>/dev/null || true
    wait "${pids[@]}" 2>/dev/null || true
  fi
}
trap stop EXIT
trap 'stop; exit 130' INT
trap 'stop; exit 143' TERM

# Waits until $1 (a node's stdout log) has its {"ready": …} line, or its process $2 died.
wait_ready() {
  for _ in $(seq 300); do
    grep -q '"ready"' "$1" 2>/dev/null && return 0
    kill -0 "$2" 2>/dev/null || { echo "run_graph.sh: node died, see $1 and ${1%.out}.err" >&2; return 1; }
    sleep 0.1
  done
  echo "run_graph.sh: no ready line in $1 within 30 s" >&2
  return 1
}

# start_pair NS K TOPICS LOG_NAME: the pair in namespace NS, on pair K's CPU, publishing TOPICS.
start_pair() {
  local ns="$1" k="$2" set="$3" name="$4" ros on_cpu
  ros=(--domain-id "$domain" --ros-args -r "__ns:=$ns")
  mapfile -t on_cpu < <(pin_prefix "$pin" "$k")
  ${on_cpu[@]+"${on_cpu[@]}"} "$target/arena_sim_node" --topics "$set" "${ros[@]}" >"$log_dir/sim$name.out" 2>"$log_dir/sim$name.err" &
  pids+=($!); wait_ready "$log_dir/sim$name.out" $!
  ${on_cpu[@]+"${on_cpu[@]}"} "$target/snn_controller_node" run --topics "$set" "${ros[@]}" >"$log_dir/ctl$name.out" 2>"$log_dir/ctl$name.err" &
  pids+=($!); wait_ready "$log_dir/ctl$name.out" $!
}

ns_list=()
for ((k = 0; k < workers; k++)); do
  ns_list+=("/w$k")
  start_pair "/w$k" "$k" "$topics" "$k"
done
pinned="not pinned"; [[ -n "$(pin_prefix "$pin" 0)" ]] && pinned="one CPU each"
echo "== $workers worker pair(s) in ${ns_list[*]} on domain $domain, --topics $topics, $pinned (logs: $log_dir)"
record_arg=()
if [[ $record_pair -eq 1 ]]; then
  # idle while the others evolve; the CPU after theirs
  start_pair /rec "$workers" all rec
  record_arg=(--record-worker /rec)
  echo "== the recording pair in /rec, --topics all"
fi

workers_arg="$(IFS=,; echo "${ns_list[*]}")"
# In the background so `wait` returns on a signal and the traps run at once.
"$target/evolver_node" evolve --backend graph --workers "$workers_arg" --domain-id "$domain" ${record_arg[@]+"${record_arg[@]}"} "$@" &
evolver=$!
status=0
wait "$evolver" || status=$?
evolver=""
stop
exit "$status"
