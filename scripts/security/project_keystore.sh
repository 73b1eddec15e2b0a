#!/usr/bin/env bash
# The project's keystore: an SROS2 keystore (create_keystore.sh) with one enclave per node,
# each allowed only its own topics and services (permissions generated from the topic table
# by `graph_permissions`, see graph_runtime/src/permissions.rs):
#   /evolver                 the evolver (all worker namespaces)
#   <ns>/arena_sim, <ns>/snn_controller   per worker namespace (/w0/arena_sim, …), or
#   /arena_sim, /snn_controller           when the only worker namespace is /
#
#   scripts/security/project_keystore.sh KEYSTORE [--workers /w0,/w1] [--domain ID|MIN-MAX]
#
# Then run each node with ROS_SECURITY_ENABLE=true ROS_SECURITY_STRATEGY=Enforce
# ROS_SECURITY_KEYSTORE=KEYSTORE and its enclave (`--ros-args --enclave /w0/arena_sim`,
# `--enclave /evolver`, or ROS_SECURITY_ENCLAVE_OVERRIDE).
#
# graph_permissions is taken from $GRAPH_PERMISSIONS, else the workspace's target directory
# (release, then debug), else built with cargo.
source "$(dirname "$0")/lib.sh"

[[ $# -ge 1 ]] || die "usage: project_keystore.sh KEYSTORE [--workers /w0,/w1] [--domain ID|MIN-MAX]"
keystore="$1"
shift
workers="/"
domain="${ROS_DOMAIN_ID:-0}"
while [[ $# -gt 0 ]]; do
  case "$1" in
    --workers) workers="${2:?--workers needs a list}"; shift 2 ;;
    --domain) domain="${2:?--domain needs a value}"; shift 2 ;;
    *) die "unknown option $1" ;;
  esac
done

here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
perm="${GRAPH_PERMISSIONS:-}"
if [[ -z "$perm" ]]; then
  target="${CARGO_TARGET_DIR:-$root/target}"
  for p in "$target/release/graph_permissions" "$target/debug/graph_permissions"; do
    if [[ -x "$p" ]]; then
      perm="$p"
      break
    fi
  done
fi
if [[ -z "$perm" ]]; then
  (cd "$root" && cargo build -q -p graph_runtime --bin graph_permissions) ||
    die "cannot build graph_permissions"
  perm="${CARGO_TARGET_DIR:-$root/target}/debug/graph_permissions"
fi

"$here/create_keystore.sh" "$keystore" --domain "$domain"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

enclave() { # NAME ROLE NAMESPACE...
  local name="$1" role="$2"
  shift 2
  local args=(--enclave "$name" --role "$role" --domain "$domain")
  for ns in "$@"; do args+=(--namespace "$ns"); done
  "$perm" "${args[@]}" >"$tmp/p.xml" || die "graph_permissions ${args[*]} failed"
  "$here/create_enclave.sh" "$keystore" "$name" --domain "$domain" --permissions "$tmp/p.xml"
}

IFS=',' read -r -a nss <<<"$workers"
enclave /evolver evolver "${nss[@]}"
for ns in "${nss[@]}"; do
  prefix="${ns%/}"
  enclave "$prefix/arena_sim" arena_sim "$ns"
  enclave "$prefix/snn_controller" snn_controller "$ns"
done
