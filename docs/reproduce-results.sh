#!/usr/bin/env bash
# Reproduces every number in docs/results.md at the paper's scale: one design per scenario and
# method (Nelder-Mead, 60 evaluations of 100 perturbed grasps, the scenario's seed, ODE), each
# followed by the full alignment sweeps of its best design (1246 bracket, 1526 heatshield
# grasps), judged strictly, with the scenario's free axes and with the public code's weights
# (docs/experiments.md). Outputs go to results/paper/<scenario>-<method>/ (apart from the README
# main job's results/bracket-ifm/), the plots are copied to
# docs/results/. On 2 cores: 2.5 min (bracket PFO, IFM) to 7 min (heatshield PFO) per run with
# its sweeps, 5-9 min per co-design run at one thread; docs/trace-table4.py then traces the
# differences from the paper on these designs.
# The co-design (pfo-ifm) runs the same way; a run name ending in @<algorithm> uses that NLopt
# algorithm instead of Nelder-Mead and skips the sweeps (it compares optimizers on Q alone).
#   docs/reproduce-results.sh [scenario-method[@algorithm] ...]
#       e.g. bracket-pfo heatshield-pfo-ifm bracket-pfo-ifm@direct-l (default: the six of docs/results.md)
#   FF_BIN=other-build/fingerforge docs/reproduce-results.sh   (another build of the program)
#   FF_THREADS=1 docs/reproduce-results.sh ...                  (threads per run; results do not depend on it)
set -euo pipefail
cd "$(dirname "$0")/.."
runs=("$@")
[ ${#runs[@]} -gt 0 ] || runs=(bracket-pfo bracket-ifm bracket-pfo-ifm heatshield-pfo heatshield-ifm heatshield-pfo-ifm)
mkdir -p results/paper docs/results
for run in "${runs[@]}"; do
  name=${run%@*} algorithm=nelder-mead
  [ "$name" = "$run" ] || algorithm=${run#*@}
  s=${name%%-*} m=${name#*-}
  extra=()
  [ "$algorithm" = nelder-mead ] || extra=(--no-align)
  [ -z "${FF_THREADS:-}" ] || extra+=(--threads "$FF_THREADS")
  rm -rf "results/paper/$run"
  /usr/bin/time -v "${FF_BIN:-build/fingerforge}" design "scenarios/$s/scenario.yaml" --method "$m" --budget 60 --grasps 100 \
    --algorithm "$algorithm" "${extra[@]}" -o "results/paper/$run" 2> "results/paper/$run.log" || { tail -5 "results/paper/$run.log"; exit 1; }
  grep -E "Elapsed|Maximum resident" "results/paper/$run.log"
  [ "$algorithm" = nelder-mead ] || continue
  mkdir -p "docs/results/$run"
  cp "results/paper/$run/alignment/table.md" "docs/results/$run/table.md"
  [ -f "results/paper/$run/alignment/alignment.png" ] && cp "results/paper/$run/alignment/alignment.png" "docs/results/$run/"
done
