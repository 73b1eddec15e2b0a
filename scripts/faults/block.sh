#!/usr/bin/env bash
# Drops every UDP datagram to the unicast ports of process PID (the sockets it has bound, read
# from /proc/PID/fd and /proc/net/udp; the domain's shared multicast ports 7400 + 250·D and
# 7401 + 250·D are left alone, other participants listen there too) for SECONDS, then removes
# the rule; also on SIGTERM/SIGINT. The process goes on running but hears nothing: a reliable
# writer's samples to it wait and are repaired, in order, once the rule is gone, and a service
# request sent meanwhile is served late, after whatever its client did since (issue 32's stale
# start_trial, made deterministic without a SIGSTOP, which ends rustdds' loops). Only inside a
# loopback-only namespace (scripts/in-netns.sh). Prints `{"block": PID, "ports": [..]}` once
# the rule is in and `{"block_end": PID, "dropped": N}` when it is removed.
#
#   scripts/in-netns.sh bash -c 'scripts/faults/block.sh 1234 30 --domain 80 & ...'
set -euo pipefail
source "$(dirname "$0")/lib.sh"
[[ $# -eq 4 && "$3" == "--domain" ]] || faults_die "usage: block.sh PID SECONDS --domain D"
pid="$1" seconds="$2" domain="$4"
[[ "$pid" =~ ^[0-9]+$ ]] && kill -0 "$pid" 2>/dev/null || faults_die "no process $pid"
faults_seconds "$seconds"
range="$(faults_domain_ports "$domain")"
first="${range%%:*}"
faults_require_test_netns
command -v iptables >/dev/null ||
  FAULTS_EXIT=69 faults_die "iptables is not installed (Debian package iptables; scripts/test.sh installs it)"

# the socket inodes of PID, then the local ports of those inodes (hex in /proc/net/udp)
inodes="$(find "/proc/$pid/fd" -lname 'socket:*' -printf '%l\n' 2>/dev/null | tr -dc '0-9\n' | sort -u)"
[[ -n "$inodes" ]] || faults_die "process $pid has no socket"
ports=""
while read -r _ local _ _ _ _ _ _ _ inode _; do
  [[ " $(echo $inodes) " == *" $inode "* ]] || continue
  port=$((16#${local##*:}))
  ((port >= first && port < first + 250 && port != first && port != first + 1)) || continue
  [[ ",$ports," == *",$port,"* ]] || ports="${ports:+$ports,}$port"
done < <(tail -n +2 /proc/net/udp)
[[ -n "$ports" ]] || faults_die "process $pid has bound no unicast port of domain $domain"

faults_drop_for block "$pid" "$seconds" "{\"block\": $pid, \"ports\": [$ports]}" -m multiport --dports "$ports"
