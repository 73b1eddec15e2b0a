#!/usr/bin/env bash
# Submits a replication as a Slurm job array sized from its plan, or resubmits what is not
# complete yet:
#
#   scripts/slurm/submit.sh [--per-task M] [--todo] [SBATCH OPTION...] -- REPLICATE ARG...
#
# The plan comes from `evolver_node replicate REPLICATE ARG... --list`; array task i makes
# runs i·M … i·M+M−1 (M = --per-task, default 1). With --todo only the tasks that hold a run
# not complete in --out are submitted (a run still claimed by a live task is waited for by
# the new one; a stale claim is taken over). Prints the job id. $EVOLVER names the binary
# (default target/release/evolver_node); SBATCH OPTIONs (e.g. --partition=x, --time=2:00:00,
# --output=logs/%A_%a.out) go to sbatch.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
evolver="${EVOLVER:-target/release/evolver_node}"
per=1 todo=0 sbatch_opts=()
while (($#)); do
  case "$1" in
    --per-task) per="$2"; shift 2 ;;
    --todo) todo=1; shift ;;
    --) shift; break ;;
    *) sbatch_opts+=("$1"); shift ;;
  esac
done
if ! [[ "$per" =~ ^[1-9][0-9]*$ ]]; then
  echo "submit.sh: --per-task takes a positive whole number, not \`$per\`" >&2
  exit 64
fi
if (($# == 0)); then
  echo "usage: $0 [--per-task M] [--todo] [SBATCH OPTION...] -- REPLICATE ARG..." >&2
  exit 64
fi
plan="$("$evolver" replicate "$@" --list)"
# Array indices (one per block of M plan indices), as ranges: 0-5,9,12-13.
indices="$(awk -F'\t' -v per="$per" -v todo="$todo" \
  'todo == 0 || $6 != "complete" { print int($1 / per) }' <<<"$plan" | sort -n -u)"
if [[ -z "$indices" ]]; then
  echo "submit.sh: every run of the plan is complete; nothing to submit" >&2
  exit 0
fi
array="$(awk 'NR == 1 { a = b = $1; next }
  $1 == b + 1 { b = $1; next }
  { printf "%s%s,", a, (a == b ? "" : "-" b); a = b = $1 }
  END { printf "%s%s\n", a, (a == b ? "" : "-" b) }' <<<"$indices")"
export EVOLVER="$(realpath "$evolver")" RUNS_PER_TASK="$per"
echo "submit.sh: array $array ($(wc -l <<<"$indices") tasks, $per runs each)" >&2
sbatch --parsable --export=ALL --array="$array" "${sbatch_opts[@]}" \
  "$here/replicate.sbatch" "$@"
