#!/usr/bin/env bash
# Regenerates bags/tmaze_unipolar (and its plot) from the genome shipped beside it.
# The trial is deterministic (MODEL.md §10: every seed derives from experiment seed 1 and
# individual 324) and the bag writer uses no wall clock and single-threaded zstd, so the
# result is byte for byte the shipped bag (sha256 in bags/README.md).
# Usage: bags/regenerate.sh   (builds evolver_node --release first)
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/.." && pwd)"
target="${CARGO_TARGET_DIR:-$root/target}"

cargo build --release -p evolver_node --manifest-path "$root/Cargo.toml"
bin="$target/release/evolver_node"

rm -rf "$here/tmaze_unipolar" "$here/tmaze_unipolar.partial"
"$bin" record --task tmaze --genome "$here/tmaze_unipolar_genome.json" --seed 1 --individual 324 \
  --runs first "$here/tmaze_unipolar"
"$bin" replay "$here/tmaze_unipolar" --check --drive --plot "$here/tmaze_unipolar.png"
(cd "$here" && sha256sum tmaze_unipolar/*)
