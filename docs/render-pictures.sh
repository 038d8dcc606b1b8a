#!/usr/bin/env bash
# Redraws the scenario pictures: scenarios/<name>/picture.png and docs/images/<name>.png show
# object, fixture, gripper base and the two base fingers (open) at the nominal grasp;
# docs/images/<name>-pfo.png and -ifm.png the same with generated fingers at their start values.
# Needs openscad and, without a display, xvfb-run (both installed by setup.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
ff=build/fingerforge
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for s in scenarios/*/scenario.yaml; do
  name=$(basename "$(dirname "$s")")
  $ff scene "$s" -o "$tmp/$name" --png "scenarios/$name/picture.png"
  cp "scenarios/$name/picture.png" "docs/images/$name.png"
done
for name in bracket heatshield; do
  for m in pfo ifm; do
    $ff scene "scenarios/$name/scenario.yaml" --method $m -o "$tmp/$name-$m" --png "docs/images/$name-$m.png"
  done
done
