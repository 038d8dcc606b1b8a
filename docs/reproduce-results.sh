#!/usr/bin/env bash
# Reproduces every number in docs/results.md: one design per scenario and method (Nelder-Mead,
# 30 evaluations of 50 perturbed grasps, the scenario's seed, ODE), each followed by the full
# alignment sweeps of its best design (1246 bracket, 1526 heatshield grasps). Outputs go to
# results/<scenario>-<method>/. About 40 minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
for s in bracket heatshield; do
  for m in pfo ifm; do
    /usr/bin/time -v build/fingerforge design "scenarios/$s/scenario.yaml" --method "$m" --budget 30 --grasps 50 \
      -o "results/$s-$m" 2> "results/$s-$m.log" || { tail -5 "results/$s-$m.log"; exit 1; }
    tail -1 "results/$s-$m.log" >/dev/null
  done
done
