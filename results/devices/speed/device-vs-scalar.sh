#!/usr/bin/env bash
# The same evaluations on the scalar kernels (level `off`) and on the device kernel (level
# `levels=16`: a device option unipolar networks ignore, so the same trials, checked), CPU
# seconds of `robustness --seeds 30`, alternating, the order swapped each round.
cd "$(dirname "$0")/../../.."
B=target/release/evolver_node
seed_of() { python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["config"]["seed"])' "$1/summary.json"; }
uptime
ref=0; dev=0
for round in 1 2; do
  for run in phototaxis-unipolar-00 tmaze-unipolar-00 phototaxis-unipolar-02; do
    task=${run%%-*}; d=results/runs/$run; s=$(seed_of $d)
    args=(robustness --task $task --genome $d/best_genome.json --seed $s --seeds 30)
    one() { /usr/bin/time -f "%U %S" -o /tmp/dev2-t.$1 $B "${args[@]}" --levels "$2" | cut -d, -f2,4,5 > /tmp/dev2-o.$1; awk '{print $1+$2}' /tmp/dev2-t.$1; }
    if (( round % 2 )); then a=$(one a off); b=$(one b levels=16); else b=$(one b levels=16); a=$(one a off); fi
    cmp -s /tmp/dev2-o.a /tmp/dev2-o.b && same=same || same=DIFFER
    echo "$round $run scalar $a device $b ($same evaluations)"
    ref=$(python3 -c "print($ref+$a)"); dev=$(python3 -c "print($dev+$b)")
  done
done
echo "total scalar $ref s, device $dev s, ratio device/scalar $(python3 -c "print(round($dev/$ref,2))")"
uptime
