#!/usr/bin/env bash
# Supervises N worker pairs (arena_sim_node + snn_controller_node in /w0 … /w{N-1}) for an
# evolver started elsewhere (`evolver_node evolve --backend graph --workers /w0,/w1,…`):
# a node that dies is started again in its namespace (the evolver re-makes the run it lost),
# until Ctrl-C / SIGTERM, which stops every node cleanly.
#
#   scripts/workers.sh N [--profile release|debug] [--topics frame|all] [--no-pin]
#
# Pair k runs on one CPU, k mod the CPUs allowed here (scripts/cpus.sh); --no-pin leaves it to
# the OS.
#
# Domain: $ROS_DOMAIN_ID (default 0); DDS on 127.0.0.1 unless ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET.
# Logs: $LOG_DIR (default: a temp dir, printed).
set -euo pipefail
cd "$(dirname "$0")/.."
[[ $# -ge 1 && "$1" =~ ^[1-9][0-9]*$ ]] || { sed -n '2,13p' "$0"; exit 64; }
source scripts/cpus.sh
workers="$1"; shift
profile=release topics=frame pin=1
while [[ $# -gt 0 ]]; do
  case "$1" in
    --profile) profile="$2"; shift 2 ;;
    --topics) topics="$2"; shift 2 ;;
    --no-pin) pin=0; shift ;;
    *) echo "workers.sh: unknown option $1" >&2; exit 64 ;;
  esac
done
target="${CARGO_TARGET_DIR:-target}/$profile"
domain="${ROS_DOMAIN_ID:-0}"
log_dir="${LOG_DIR:-$(mktemp -d -t workers.XXXXXX)}"
mkdir -p "$log_dir"

declare -A pid
start() { # start KIND K
  local kind="$1" k="$2" ros=(--domain-id "$domain" --ros-args -r "__ns:=/w$2") on_cpu
  mapfile -t on_cpu < <(pin_prefix "$pin" "$k")
  if [[ "$kind" == sim ]]; then
    ${on_cpu[@]+"${on_cpu[@]}"} "$target/arena_sim_node" --topics "$topics" "${ros[@]}" >>"$log_dir/sim$k.out" 2>>"$log_dir/sim$k.err" &
  else
    ${on_cpu[@]+"${on_cpu[@]}"} "$target/snn_controller_node" run --topics "$topics" "${ros[@]}" >>"$log_dir/ctl$k.out" 2>>"$log_dir/ctl$k.err" &
  fi
  pid["$kind$k"]=$!
}
stopping=0
stop() {
  stopping=1
  trap - EXIT INT TERM
  kill -TERM "${pid[@]}" 2>/dev/null || true
  wait "${pid[@]}" 2>/dev/null || true
}
trap stop EXIT
trap 'stop; exit 130' INT
trap 'stop; exit 143' TERM

for ((k = 0; k < workers; k++)); do start sim "$k"; start ctl "$k"; done
echo "== $workers worker pair(s) on domain $domain, supervised (logs: $log_dir); Ctrl-C stops them"
while [[ $stopping -eq 0 ]]; do
  for key in "${!pid[@]}"; do
    if ! kill -0 "${pid[$key]}" 2>/dev/null; then
      wait "${pid[$key]}" 2>/dev/null || true
      echo "== ${key%%[0-9]*} of /w${key##*[a-z]} died: starting it again" >&2
      start "${key%%[0-9]*}" "${key##*[a-z]}"
    fi
  done
  sleep 0.5
done
