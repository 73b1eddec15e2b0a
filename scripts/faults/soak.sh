#!/usr/bin/env bash
# The soak (issue 32), run by hand, not in the suite: MINUTES of evolution over the graph (two
# worker pairs, /w0 and /w1) under random faults drawn from SEED, then a recording of the best
# from the graph. Rounds of `evolve` (T-maze, unipolar, population 12, 6 generations, seed
# SEED·1000 + round) follow each other over the same pairs until MINUTES have passed; during
# each round, every 5–20 s one fault is drawn and injected with the injectors of this folder:
#   - kill:   /w1's controller or sim SIGKILLed and started again,
#   - freeze: any node (either pair's sim or controller) or the evolver frozen 1–5 s,
#   - loss:   a burst of 1–5 % UDP loss on the soak's domain for 5–15 s.
# /w0's nodes are never killed, so the same two processes run the whole soak: their RSS at
# the start (after round 1) and at the end says whether a freeze's participant rebuild leaks,
# and OUT/rss.csv samples every node's RSS before each fault and at each round's end (seconds
# since the start, round, then KiB of w0_sim, w0_ctl, w1_sim, w1_ctl), so that a plateau (the
# dead readers' samples freed when their leases end) can be told from a slope (a leak).
# Checks: every round's generations.csv equals the in-process evolution of the same seed and
# size (no lost or wrong evaluation); every process this script started has exited at the end
# (none leaked) and no loss rule is left; the final best, recorded from a fresh /rec pair
# (`record --backend graph`), gives the in-process evaluation and replays identically
# (`replay --check`). Bounded: no round starts after MINUTES, a round is stopped after 15
# minutes, and everything is stopped by its traps. Loopback only, inside the test namespace.
#
#   scripts/in-netns.sh nice -n 5 scripts/faults/soak.sh --minutes 30 --seed 1 --out /tmp/soak
#
# Prints one JSON line per fault and per round, then a closing `{"soak": …}` summary (also in
# OUT/summary.json); exits 1 if any check failed. Needs the release binaries.
set -euo pipefail
source "$(dirname "$0")/lib.sh"
here="$(cd "$(dirname "$0")" && pwd)"
minutes=30 seed=1 out="" domain=81
while (($#)); do
  case "$1" in
    --minutes) minutes="${2:?}"; shift 2 ;;
    --seed) seed="${2:?}"; shift 2 ;;
    --out) out="${2:?}"; shift 2 ;;
    --domain) domain="${2:?}"; shift 2 ;;
    *) faults_die "usage: soak.sh [--minutes M] [--seed S] [--out DIR] [--domain D]" ;;
  esac
done
[[ "$minutes" =~ ^[0-9]+$ ]] && ((minutes >= 1 && minutes <= 120)) || faults_die "--minutes must be 1..120"
[[ "$seed" =~ ^[0-9]+$ ]] || faults_die "--seed must be a whole number"
faults_domain_ports "$domain" >/dev/null
faults_require_test_netns
bin="${CARGO_TARGET_DIR:-$here/../../target}/release"
for b in arena_sim_node snn_controller_node evolver_node; do
  [[ -x "$bin/$b" ]] || faults_die "$bin/$b is not built (cargo build --workspace --bins --release)"
done
[[ -n "$out" ]] || out="$(mktemp -d /tmp/soak.XXXXXX)"
mkdir -p "$out"
[[ -z "$(ls -A "$out")" ]] || faults_die "--out $out is not empty"
RANDOM="$seed"   # the faults' draws: the same seed draws the same faults
started="$out/pids" log="$out/log.jsonl"
: >"$started"
now() { date +%s; }
say() { echo "$1" | tee -a "$log"; }

# node slots: w0_sim w0_ctl w1_sim w1_ctl (and rec_sim rec_ctl at the end); pid in pid_<slot>
declare -A pid=()
start_node() { # slot namespace kind topics
  local slot="$1" ns="$2" kind="$3" topics="$4" args
  if [[ "$kind" == sim ]]; then
    args=("$bin/arena_sim_node" --topics "$topics")
  else
    args=("$bin/snn_controller_node" run --topics "$topics")
  fi
  "${args[@]}" --domain-id "$domain" --ros-args -r "__ns:=$ns" >>"$out/$slot.out" 2>>"$out/$slot.err" &
  pid[$slot]=$!
  echo "${pid[$slot]}" >>"$started"
}
slot_ns() { echo "/${1%%_*}"; }
slot_kind() { echo "${1##*_}"; }
rss_kib() { awk '/^VmRSS:/ { print $2 }' "/proc/$1/status" 2>/dev/null || echo null; }
# one row of OUT/rss.csv: seconds since the start, the round, each node's RSS in KiB
sample_rss() {
  local row="$(($(now) - t0)),$round" sl
  for sl in "${nodes[@]}"; do row+=",$(rss_kib "${pid[$sl]}")"; done
  echo "$row" >>"$out/rss.csv"
}

evo=""
cleanup() {
  local p
  for p in "${pid[@]}" $evo; do kill -TERM "$p" 2>/dev/null || true; done
  sleep 2
  for p in "${pid[@]}" $evo; do kill -KILL "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
}
trap cleanup EXIT
trap 'exit 130' TERM INT

for s in w0_sim w0_ctl w1_sim w1_ctl; do start_node "$s" "$(slot_ns $s)" "$(slot_kind $s)" frame; done
sleep 3
load_start="$(cut -d' ' -f1-3 /proc/loadavg)"
t0="$(now)" deadline=$(($(now) + minutes * 60))
size=(evolve --task tmaze --synapse unipolar --population 12 --generations 6)
nodes=(w0_sim w0_ctl w1_sim w1_ctl)
round=0 failed=0 kills=0 freezes=0 losses=0 dropped=0
declare -A rss_start=() pid_start=()
echo "t_s,round,${nodes[*]}" | tr ' ' ',' >"$out/rss.csv"

inject() { # one fault, drawn
  local what=$((RANDOM % 3)) slot target secs pct line
  case "$what" in
    0) slot="w1_$([[ $((RANDOM % 2)) == 0 ]] && echo ctl || echo sim)"
       kill -KILL "${pid[$slot]}" 2>/dev/null || true
       wait "${pid[$slot]}" 2>/dev/null || true
       start_node "$slot" /w1 "$(slot_kind $slot)" frame
       kills=$((kills + 1))
       say "{\"fault\": \"kill\", \"node\": \"$slot\", \"round\": $round, \"t_s\": $(($(now) - t0))}" ;;
    1) target=$((RANDOM % 5)) secs=$((1 + RANDOM % 5))
       if ((target == 4)); then slot=evolver p="$evo"; else slot="${nodes[$target]}" p="${pid[$slot]}"; fi
       say "{\"fault\": \"freeze\", \"node\": \"$slot\", \"seconds\": $secs, \"round\": $round, \"t_s\": $(($(now) - t0))}"
       "$here/freeze.sh" "$p" "$secs" >/dev/null 2>&1 || true
       freezes=$((freezes + 1)) ;;
    2) pct=$((1 + RANDOM % 5)) secs=$((5 + RANDOM % 11))
       say "{\"fault\": \"loss\", \"percent\": $pct, \"seconds\": $secs, \"round\": $round, \"t_s\": $(($(now) - t0))}"
       line="$("$here/loss.sh" "$pct" "$secs" --domain "$domain" 2>/dev/null | tail -n 1)" || true
       dropped=$((dropped + $(echo "$line" | sed -n 's/.*"dropped": \([0-9]*\).*/\1/p' | grep . || echo 0)))
       losses=$((losses + 1)) ;;
  esac
}

while (($(now) < deadline)); do
  round=$((round + 1))
  s=$((seed * 1000 + round)) dir="$out/round-$round"
  "$bin/evolver_node" "${size[@]}" --seed "$s" --out "$dir/local" >/dev/null 2>&1
  t_round="$(now)"
  "$bin/evolver_node" "${size[@]}" --seed "$s" --out "$dir/graph" --backend graph \
    --workers /w0,/w1 --domain-id "$domain" >"$dir.evolver.out" 2>"$dir.evolver.err" &
  evo=$!
  echo "$evo" >>"$started"
  while kill -0 "$evo" 2>/dev/null; do
    wait_s=$((5 + RANDOM % 16))
    for ((k = 0; k < wait_s * 10; k++)); do kill -0 "$evo" 2>/dev/null || break; sleep 0.1; done
    if (($(now) - t_round > 900)); then
      kill -KILL "$evo" 2>/dev/null || true
      say "{\"round\": $round, \"stopped\": \"over 15 minutes\"}"
    fi
    kill -0 "$evo" 2>/dev/null && sample_rss && inject
  done
  sample_rss
  rc=0; wait "$evo" || rc=$?
  evo=""
  same=false
  if ((rc == 0)) && cmp -s "$dir/local/generations.csv" "$dir/graph/generations.csv"; then same=true; else failed=$((failed + 1)); fi
  rebuilt="$(grep -c "participant stopped" "$dir.evolver.err" || true)"
  say "{\"round\": $round, \"seed\": $s, \"exit\": $rc, \"identical\": $same, \"seconds\": $(($(now) - t_round)), \"evolver_rebuilds\": $rebuilt}"
  if ((round == 1)); then
    for sl in "${nodes[@]}"; do rss_start[$sl]="$(rss_kib "${pid[$sl]}")" pid_start[$sl]="${pid[$sl]}"; done
  fi
done
elapsed=$(($(now) - t0))
rss_json=""
for sl in "${nodes[@]}"; do
  same_proc=$([[ "${pid_start[$sl]}" == "${pid[$sl]}" ]] && echo true || echo false)
  rss_json+="${rss_json:+, }\"$sl\": {\"start_kib\": ${rss_start[$sl]}, \"end_kib\": $(rss_kib "${pid[$sl]}"), \"same_process\": $same_proc}"
done
rebuilds_json=""
for sl in "${nodes[@]}"; do
  # each node warns once per new participant (the sim also prints a participant_rebuilt line)
  rebuilds_json+="${rebuilds_json:+, }\"$sl\": $(grep -c 'participant stopped' "$out/$sl.err" 2>/dev/null || true)"
done

# the best of the last round, recorded from the graph and in process
best="$out/round-$round/graph/best_genome.json"
job=(record --task tmaze --genome "$best" --seed "$((seed * 1000 + round))")
start_node rec_sim /rec sim all
start_node rec_ctl /rec ctl all
sleep 3
recorded=false replayed=false
if "$bin/evolver_node" "${job[@]}" "$out/best-local" >"$out/best-local.json" 2>"$out/best-local.err" &&
  "$bin/evolver_node" "${job[@]}" "$out/best-graph" --backend graph --workers /rec \
    --domain-id "$domain" >"$out/best-graph.json" 2>"$out/best-graph.err" &&
  cmp -s "$out/best-local.json" "$out/best-graph.json"; then
  recorded=true
fi
if "$bin/evolver_node" replay "$out/best-graph" --check >"$out/best-replay.txt" 2>&1 && grep -q identical "$out/best-replay.txt"; then
  replayed=true
fi
cleanup
trap - EXIT
leaked=0
while read -r p; do
  if kill -0 "$p" 2>/dev/null; then leaked=$((leaked + 1)); fi
done <"$started"
rules="$(iptables -S INPUT 2>/dev/null | grep -c 'snn-faults' || true)"
load_end="$(cut -d' ' -f1-3 /proc/loadavg)"
ok=true
((failed == 0 && leaked == 0 && rules == 0)) && $recorded && $replayed || ok=false
summary="{\"soak\": {\"ok\": $ok, \"seed\": $seed, \"minutes\": $minutes, \"elapsed_s\": $elapsed, \"rounds\": $round, \"rounds_not_identical\": $failed, \"kills\": $kills, \"freezes\": $freezes, \"loss_bursts\": $losses, \"datagrams_dropped\": $dropped, \"node_rebuilds\": {$rebuilds_json}, \"rss\": {$rss_json}, \"rss_samples\": $(($(wc -l <"$out/rss.csv") - 1)), \"best_recorded_identical\": $recorded, \"best_replay_identical\": $replayed, \"processes_leaked\": $leaked, \"loss_rules_left\": $rules, \"load_start\": \"$load_start\", \"load_end\": \"$load_end\", \"out\": \"$out\"}}"
say "$summary"
echo "$summary" >"$out/summary.json"
$ok
