#!/usr/bin/env bash
# The T-maze evolvability scan (issue 27, the search's T-maze step). Generation 0 cannot rank
# readings on the T-maze: nearly every reading's first populations hold an R1-reacher in
# every cell (results/READINGS.md, the screen). What Table 3 fixes that the studies miss is
# how fast runs solve: at least 28 of 30 unipolar runs solved by generation 50
# (docs/model-notes/readings.md, "The instrument, continued"). So this scan makes, for each
# reading that can change a T-maze run, a short pilot of one cell (REPEATS repeats,
# GENERATIONS generations, the plan's seeds), every reading on top of BASE (the counting
# that the evolvability check chose: it changes no trajectory), and then writes
# OUT/READINGS.md with `evolver_node readings`, whose evolvability table has each pilot's
# runs solved by generation g with its Wilson interval.
#
#   scripts/scan-tmaze.sh                 # unipolar, 10 repeats, 50 generations
#   SYNAPSE=bipolar GENERATIONS=100 scripts/scan-tmaze.sh
#
# Settings (environment): SYNAPSE (unipolar), REPEATS (10), GENERATIONS (50), JOBS (1),
# BASE (solved=first-run,gens-to-solve=from-first-r1), OUT (results/readings/scan-tmaze-
# $SYNAPSE), READINGS (the list below, space-separated). Resumable: a pilot's complete runs
# are kept and an interrupted one goes on (replicate's own resume); SIGINT stops it.
# Runs at nice 19 (a background study). Needs the release binary (cargo build --release).
set -euo pipefail
cd "$(dirname "$0")/.."

synapse="${SYNAPSE:-unipolar}" repeats="${REPEATS:-10}" generations="${GENERATIONS:-50}"
jobs="${JOBS:-1}" base="${BASE:-solved=first-run,gens-to-solve=from-first-r1}"
out="${OUT:-results/readings/scan-tmaze-$synapse}"
bin="${CARGO_TARGET_DIR:-target}/release/evolver_node"
# Every option value that changes a T-maze run (docs/model-notes/readings.md), one at a time.
readings="${READINGS:-base lowlow=keep lowlow=left lowlow=right lowlow=stop input=mean-in
  input=mean-arrived coincidence=consecutive light=unoccluded noise=relative ir=4cm
  bump=reverse-at-once bump=refuse bulb=top-centre crossbar=narrow r1-in-phase2=ends-run
  retests=kept-state retests=per-phase light-map=inverted light-map=linear reverse=vmax
  zones=small roulette=inverse roulette=rank}"

[[ -x "$bin" ]] || { echo "scan-tmaze: $bin not found: cargo build --release first" >&2; exit 2; }
mkdir -p "$out"
trap 'echo "scan-tmaze: stopped; the same command resumes" >&2; exit 130' INT TERM
n=0 total=$(wc -w <<<"$readings")
for r in $readings; do
  n=$((n + 1))
  if [[ "$r" == base ]]; then reading="$base" name="base"; else reading="$r,$base" name="${r//=/-}"; fi
  echo "== [$n/$total] $reading -> $out/$name"
  nice -n 19 "$bin" replicate --seed 1 --jobs "$jobs" --tasks tmaze --synapses "$synapse" \
    --repeats "$repeats" --tmaze-generations "$generations" --reading "$reading" \
    --out "$out/$name"
done
"$bin" readings --studies "$out" --out "$out/READINGS.md"
echo "== $out/READINGS.md written"
