# Shared by the fault injectors in this folder (sourced, not run). Every injector refuses to
# run outside a network namespace that holds only loopback (scripts/in-netns.sh makes one), so
# a fault can never touch a real interface or another namespace's traffic, and every fault is
# bounded in time: it undoes itself when its time is up or when it is stopped (SIGTERM/SIGINT).

faults_die() {
  echo "$(basename "$0"): $*" >&2
  exit "${FAULTS_EXIT:-64}"
}

# Refuses unless the only interface of this process' namespace is lo (read from
# /proc/self/net/dev: /sys/class/net shows the namespace that mounted sysfs, not ours).
faults_require_test_netns() {
  local others
  others="$(awk -F: 'NR > 2 { gsub(/ /, "", $1); if ($1 != "lo") print $1 }' /proc/self/net/dev)"
  if [[ -n "$others" ]]; then
    faults_die "refusing to inject a fault: interfaces besides lo are present ($(echo $others)); run inside scripts/in-netns.sh"
  fi
}

# A whole number of seconds in 1..3600 (every fault is bounded in time).
faults_seconds() {
  [[ "$1" =~ ^[0-9]+(\.[0-9]+)?$ ]] && awk -v s="$1" 'BEGIN { exit !(s > 0 && s <= 3600) }' ||
    faults_die "seconds must be a number in (0, 3600], got '$1'"
}

# The UDP ports of ROS domain $1 (RTPS: 7400 + 250·domain, 250 ports per domain), as
# iptables' FIRST:LAST, so a fault stays within one test's domain.
faults_domain_ports() {
  [[ "$1" =~ ^[0-9]+$ ]] && (($1 <= 232)) || faults_die "domain must be 0..232, got '$1'"
  local first=$((7400 + 250 * $1))
  echo "$first:$((first + 249))"
}

# Drops, for SECONDS, the UDP datagrams arriving on loopback that the iptables match MATCH…
# selects, then removes the rule; also on SIGTERM/SIGINT (the caller's exit). The rule is on
# INPUT, not OUTPUT: a datagram dropped on output fails the sender's sendto (EPERM), which a
# real network never does; dropped on input it is lost silently, as on a wire. It is tagged
# `snn-faults KIND PID` (soak.sh counts the rules left by that prefix). Prints START_LINE once
# the rule is in, so a caller can wait for it, and `{"KIND_end": END_VALUE, "dropped": N}` when
# it is removed. Returns when the time is up; the caller should end with it.
#   faults_drop_for KIND END_VALUE SECONDS START_LINE MATCH…
faults_drop_for() {
  faults_drop_kind="$1" faults_drop_end="$2"
  local seconds="$3" start="$4"
  shift 4
  faults_drop_tag="snn-faults $faults_drop_kind $$"
  faults_drop_rule=(INPUT -i lo -p udp "$@" -m comment --comment "$faults_drop_tag" -j DROP)
  faults_drop_sleeper=""
  # the traps before the rule, so no signal can leave it in place
  trap faults_drop_undo EXIT
  trap 'exit 0' TERM INT
  iptables -A "${faults_drop_rule[@]}"
  echo "$start"
  # sleep in the background and wait for it, so a signal ends the wait at once
  sleep "$seconds" &
  faults_drop_sleeper=$!
  wait "$faults_drop_sleeper"
}

# faults_drop_for's undo: how many datagrams the rule dropped, then the rule goes.
faults_drop_undo() {
  local dropped
  # the timer too: left running it would hold the caller's stdout and stderr open
  [[ -n "$faults_drop_sleeper" ]] && kill "$faults_drop_sleeper" 2>/dev/null || true
  dropped="$(iptables -L INPUT -v -n -x | awk -v tag="$faults_drop_tag" 'index($0, tag) { print $1 }')"
  iptables -D "${faults_drop_rule[@]}" 2>/dev/null || true
  echo "{\"${faults_drop_kind}_end\": $faults_drop_end, \"dropped\": ${dropped:-null}}"
}
