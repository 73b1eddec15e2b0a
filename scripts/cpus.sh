# Sourced by run_graph.sh and workers.sh: on which CPU a worker pair runs.
#
# A lock-step trial is one sequential round trip per robot step (sensor_frame out, wheel_cmd
# back), and each hop wakes a rustdds thread of the other process. When the sim and the
# controller run on different CPUs, every wake is a cross-CPU wake-up of an idle CPU, which in a
# virtual machine costs more than the step's own work: measured here, a pair pinned to one CPU
# ran about 14 k lock-step robot steps/s against 6.5–8 k unpinned, at half the CPU per step
# (docs/model-notes/graph.md, "One CPU per worker pair"). So pair k runs on CPU k mod (the CPUs
# this script may use), through `taskset` (util-linux), which execs the node: its PID is the
# node's.

# The CPUs this process may run on (its affinity list, e.g. `0-3,6`), one number per line;
# nothing where /proc/self/status has no such line (not Linux).
allowed_cpus() {
  local list part
  list="$(sed -n 's/^Cpus_allowed_list:[[:space:]]*//p' /proc/self/status 2>/dev/null)"
  [[ -n "$list" ]] || return 0
  IFS=, read -ra parts <<<"$list"
  for part in "${parts[@]}"; do
    if [[ "$part" == *-* ]]; then seq "${part%-*}" "${part#*-}"; else echo "$part"; fi
  done
}

# pin_prefix PIN K: prints the command prefix (one word a line) that runs worker pair K on its
# CPU when PIN is 1 and pinning is possible here, else nothing.
pin_prefix() {
  local pin="$1" k="$2" cpus
  [[ "$pin" == 1 ]] || return 0
  command -v taskset >/dev/null || return 0
  mapfile -t cpus < <(allowed_cpus)
  [[ ${#cpus[@]} -gt 0 ]] || return 0
  printf '%s\n' taskset -c "${cpus[k % ${#cpus[@]}]}"
}
