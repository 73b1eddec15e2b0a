#!/usr/bin/env bash
# The device studies of issue 31 (docs/model-notes/devices.md, "Measured"), each resumable
# (a finished piece is a file that is kept; an interrupted one is made again) and at nice 19
# (a background study). Needs the release binary (cargo build --release).
#
#   scripts/devices-study.sh wear         # every unipolar/bipolar final best of results/runs,
#                                         # `evaluate --wear` on the report's first fresh seeds
#   scripts/devices-study.sh robustness   # the unipolar/bipolar final bests, `robustness`
#                                         # over the levels on SEEDS fresh seeds, repeat by
#                                         # repeat across the cells (so a partial study is
#                                         # balanced)
#   scripts/devices-study.sh sn           # replicate under sn=2 and sn=6 (unipolar)
#   scripts/devices-study.sh variation    # replicate under VARIATION (unipolar, bipolar)
#
# Settings (environment): RUNS (results/runs), OUT (results/devices), TASKS (phototaxis
# tmaze), REPEATS (the sn and variation studies' repeats, and the robustness study's final
# bests per cell: 10), PHOTOTAXIS_GENERATIONS (50), TMAZE_GENERATIONS (30), SEEDS
# (robustness: 10), LEVELS (robustness, both types: the list below), BIPOLAR_LEVELS (what
# bipolar adds: levels=16;levels=4), VARIATION (stuck-hrs=0.1).
set -euo pipefail
cd "$(dirname "$0")/.."

study="${1:?usage: scripts/devices-study.sh wear|robustness|sn|variation}"
runs="${RUNS:-results/runs}" out="${OUT:-results/devices}"
tasks="${TASKS:-phototaxis tmaze}" repeats="${REPEATS:-10}"
tmaze_generations="${TMAZE_GENERATIONS:-30}" seeds="${SEEDS:-10}"
phototaxis_generations="${PHOTOTAXIS_GENERATIONS:-50}"
levels="${LEVELS:-off;d2d=0.3;d2d=1;stuck-hrs=0.2;stuck-lrs=0.2}"
bipolar_levels="${BIPOLAR_LEVELS:-levels=16;levels=4}"
variation="${VARIATION:-stuck-hrs=0.1}"
bin="${CARGO_TARGET_DIR:-target}/release/evolver_node"
[[ -x "$bin" ]] || { echo "devices-study: $bin not found: cargo build --release first" >&2; exit 2; }
trap 'echo "devices-study: stopped; the same command resumes" >&2; exit 130' INT TERM

# The experiment seed of run folder $1 (its summary.json's config.seed).
seed_of() { python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["config"]["seed"])' "$1/summary.json"; }

# Writes $2 from command $3… through a temporary file, so a killed command leaves nothing.
keep() {
  local file="$1"; shift
  [[ -s "$file" ]] && return 0
  nice -n 19 "$@" >"$file.tmp" && mv "$file.tmp" "$file"
}

case "$study" in
  wear)
    mkdir -p "$out/wear"
    for task in $tasks; do for synapse in unipolar bipolar; do
      for dir in "$runs/$task-$synapse"-*; do
        name=$(basename "$dir")
        echo "== wear $name"
        keep "$out/wear/$name.json" "$bin" evaluate --task "$task" --genome "$dir/best_genome.json" \
          --seed "$(seed_of "$dir")" --individual 9223372036854775808 --wear
      done
    done; done ;;
  robustness)
    mkdir -p "$out/robustness"
    for repeat in $(seq -f %02g 0 $((repeats - 1))); do
      for task in $tasks; do for synapse in unipolar bipolar; do
        dir="$runs/$task-$synapse-$repeat" name="$task-$synapse-$repeat"
        these="$levels"
        [[ "$synapse" == bipolar ]] && these="$levels;$bipolar_levels"
        echo "== robustness $name"
        keep "$out/robustness/$name.csv" "$bin" robustness --task "$task" \
          --genome "$dir/best_genome.json" --seed "$(seed_of "$dir")" --seeds "$seeds" \
          --levels "$these"
      done; done
    done ;;
  sn)
    for sn in 2 6; do
      echo "== sn=$sn"
      nice -n 19 "$bin" replicate --seed 1 --jobs 1 --tasks "${tasks// /,}" --synapses unipolar \
        --repeats "$repeats" --phototaxis-generations "$phototaxis_generations" \
        --tmaze-generations "$tmaze_generations" --reading "sn=$sn" --out "$out/sn/sn-$sn"
    done ;;
  variation)
    name="${variation//=/-}"
    echo "== $variation"
    nice -n 19 "$bin" replicate --seed 1 --jobs 1 --tasks "${tasks// /,}" \
      --synapses unipolar,bipolar --repeats "$repeats" \
      --phototaxis-generations "$phototaxis_generations" \
      --tmaze-generations "$tmaze_generations" --reading "$variation" --out "$out/variation/$name" ;;
  *) echo "devices-study: unknown study $study" >&2; exit 2 ;;
esac
