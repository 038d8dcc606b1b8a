#!/usr/bin/env bash
# Reproduces every number in docs/results.md at the paper's scale: one design per scenario and
# method (Nelder-Mead, 60 evaluations of 100 perturbed grasps, the scenario's seed, ODE), each
# followed by the full alignment sweeps of its best design (1246 bracket, 1526 heatshield
# grasps), judged strictly, with the scenario's free axes and with the public code's weights
# (docs/experiments.md). Outputs go to results/<scenario>-<method>/, the plots are copied to
# docs/results/. About 1 h 45 min on 2 cores (measured 2026-12-18, beside other jobs).
#   docs/reproduce-results.sh [scenario-method ...]   e.g. bracket-pfo heatshield-ifm (default: all four)
#   FF_BIN=other-build/fingerforge docs/reproduce-results.sh   (another build of the program)
set -euo pipefail
cd "$(dirname "$0")/.."
runs=("$@")
[ ${#runs[@]} -gt 0 ] || runs=(bracket-pfo bracket-ifm heatshield-pfo heatshield-ifm)
mkdir -p results docs/results
for run in "${runs[@]}"; do
  s=${run%-*} m=${run##*-}
  rm -rf "results/$run"
  /usr/bin/time -v "${FF_BIN:-build/fingerforge}" design "scenarios/$s/scenario.yaml" --method "$m" --budget 60 --grasps 100 \
    -o "results/$run" 2> "results/$run.log" || { tail -5 "results/$run.log"; exit 1; }
  grep -E "Elapsed|Maximum resident" "results/$run.log"
  mkdir -p "docs/results/$run"
  cp "results/$run/alignment/table.md" "docs/results/$run/table.md"
  [ -f "results/$run/alignment/alignment.png" ] && cp "results/$run/alignment/alignment.png" "docs/results/$run/"
done
