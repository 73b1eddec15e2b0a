#!/usr/bin/env bash
# THE MAIN JOB. On a fresh machine (Rust installed, no ROS needed): builds the release
# binaries, starts the ROS 2 graph (arena_sim + snn_controller worker pairs), evolves a
# unipolar-memristor spiking controller for the T-maze over the graph in lock-step
# (MODEL.md §7–§9), records the best controller's trial as a rosbag2 (MCAP) bag, and prints
# where the results and the bag are and how to replay them.
#
#   scripts/run.sh                          # defaults below, a few minutes on 2 cores
#   POPULATION=100 GENERATIONS=500 scripts/run.sh   # the paper's size (hours)
#
# Settings (environment): TASK (tmaze), SYNAPSE (unipolar), POPULATION (20), GENERATIONS (20),
# SEED (1), WORKERS (worker pairs: the CPUs this may use, at most 2, the children a generation
# evaluates), OUT (results/graph-$TASK-$SYNAPSE), ROS_DOMAIN_ID (0).
# DDS stays on 127.0.0.1 (export ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET to widen it).
# The evolving pairs carry only the lock-step topics; the best is recorded from one more pair
# that carries every topic (docs/model-notes/graph.md, "The main job").
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/cpus.sh

task="${TASK:-tmaze}" synapse="${SYNAPSE:-unipolar}"
population="${POPULATION:-20}" generations="${GENERATIONS:-20}" seed="${SEED:-1}"
# One pair per CPU (each pinned to its own, scripts/cpus.sh), at most two: after generation 0
# the steady-state GA evaluates two children at a time (MODEL.md §9).
cpus=$(allowed_cpus | wc -l)
workers="${WORKERS:-$(( cpus < 1 ? 1 : (cpus > 2 ? 2 : cpus) ))}"
out="${OUT:-results/graph-$task-$synapse}"
target="${CARGO_TARGET_DIR:-target}/release"

echo "== build (release)"
cargo build --release -p arena_sim_node -p snn_controller_node -p evolver_node --bins

record=() record_pair=()
if "$target/evolver_node" evolve --help | grep -q -- '--record-worker'; then
  record=(--record best) record_pair=(--record-pair)
fi

echo "== evolve over the graph: $task, $synapse, population $population, $generations generations, seed $seed, $workers worker pair(s)"
start=$(date +%s)
# The evolving pairs with the lock-step topics only; the best trial is recorded from the graph
# on a pair of its own with every INTERFACES.md topic (--record-pair).
scripts/run_graph.sh --workers "$workers" --topics frame ${record_pair[@]+"${record_pair[@]}"} -- \
  --task "$task" --synapse "$synapse" --population "$population" --generations "$generations" \
  --seed "$seed" --out "$out" --force ${record[@]+"${record[@]}"}
echo "== evolved in $(( $(date +%s) - start )) s"

bag_dir="$out/bags"
if [[ ${#record[@]} -eq 0 ]]; then
  # This evolver cannot record from a pair of its own: record the best genome's evaluation
  # in process with `record`.
  best_id="$(sed -n 's/.*"id": *\([0-9]*\).*/\1/p' "$out/summary.json" | head -1)"
  mkdir -p "$bag_dir"
  rm -rf "$bag_dir/best"
  "$target/evolver_node" record --task "$task" --genome "$out/best_genome.json" --seed "$seed" \
    --individual "${best_id:-0}" "$bag_dir/best" >"$out/best_trial.json"
fi

bags=$(find "$bag_dir" -name metadata.yaml -printf '%h\n' 2>/dev/null | sort)
echo
echo "== results in $out/"
echo "   generations.csv (per-generation statistics), best_genome.json, population.json, summary.json"
echo "== bag(s) of the best controller's trial:"
for b in $bags; do echo "   $b"; done
first="${bags%%$'\n'*}"
echo "== replay:"
echo "   $target/evolver_node replay ${first:-BAG} --check            # re-run in process, compare every message"
echo "   $target/evolver_node replay ${first:-BAG} --plot path.png    # arena and the robot's path"
echo "   ros2 bag play ${first:-BAG}                                    # on a machine with ROS 2"
