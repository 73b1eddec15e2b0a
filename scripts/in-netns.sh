#!/usr/bin/env bash
# Runs its arguments inside a fresh network namespace that holds only loopback (brought up), so
# DDS traffic of tests can never leave this machine: `scripts/in-netns.sh cargo test --offline -p graph_tests`.
# Needs root (CI runs as root). The namespace has no route to package registries: build and
# fetch first, then run the tests in here. Everything else (files, processes) is shared as usual.
set -euo pipefail
if [[ $# -eq 0 ]]; then
  echo "usage: $0 COMMAND [ARG...]" >&2
  exit 64
fi
exec unshare --net -- bash -c 'ip link set lo up && exec "$@"' in-netns "$@"
