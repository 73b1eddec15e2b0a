#!/usr/bin/env bash
# Drops PERCENT % of the UDP datagrams arriving on loopback, at random (iptables' `statistic`
# match), for SECONDS, then removes the rule; also on SIGTERM/SIGINT. `--domain D` drops only
# datagrams to ROS domain D's ports (the rest of the namespace is untouched, so tests on other
# domains running beside it see no loss). Only inside a loopback-only namespace
# (scripts/in-netns.sh). Prints one line `{"loss": PERCENT, "domain": D|null}` once the rule is
# in, so a caller can wait for it, and `{"loss_end": PERCENT, "dropped": N}` when it is removed.
#
#   scripts/in-netns.sh bash -c 'scripts/faults/loss.sh 5 60 --domain 61 & ...'
set -euo pipefail
source "$(dirname "$0")/lib.sh"
[[ $# -ge 2 ]] || faults_die "usage: loss.sh PERCENT SECONDS [--domain D]"
percent="$1" seconds="$2"
shift 2
domain=""
while (($#)); do
  case "$1" in
    --domain) domain="${2:?--domain needs a value}"; shift 2 ;;
    *) faults_die "unknown option $1 (expected --domain D)" ;;
  esac
done
[[ "$percent" =~ ^[0-9]+(\.[0-9]+)?$ ]] && awk -v p="$percent" 'BEGIN { exit !(p > 0 && p < 100) }' ||
  faults_die "PERCENT must be in (0, 100), got '$percent'"
faults_seconds "$seconds"
faults_require_test_netns
command -v iptables >/dev/null ||
  FAULTS_EXIT=69 faults_die "iptables is not installed (Debian package iptables; scripts/test.sh installs it)"

match=()
[[ -n "$domain" ]] && match+=(--dport "$(faults_domain_ports "$domain")")
match+=(-m statistic --mode random --probability "$(awk -v p="$percent" 'BEGIN { printf "%.6f", p / 100 }')")
faults_drop_for loss "$percent" "$seconds" "{\"loss\": $percent, \"domain\": ${domain:-null}}" "${match[@]}"
