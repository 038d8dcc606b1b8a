#!/usr/bin/env bash
# The centring targets, measured as a user would run them: how much of its evaluation set each
# design aligns, and how long it takes (2 threads).
#   cube    design scenarios/cube IFM, the scenario's own budget and objective
#   peg     design scenarios/peg IFM, likewise
#   init    init scenarios/stlbox/lblock.stl (custom gripper, 40 g), then design what it wrote
#   readme  the README main job's design command (bracket IFM, objective aligned, 30 x 50)
#   60x100  bracket IFM, 60 evaluations of 100 grasps, no sweeps: the design's wall time
# Writes tests/bench/results/targets.json (commit, machine, figures) and prints a table.
# Usage: tests/bench/targets.sh [row ...]   (default: all five; about 12 minutes on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/../.."
rows=("$@")
[ ${#rows[@]} -gt 0 ] || rows=(cube peg init readme 60x100)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
ff=build/fingerforge
for row in "${rows[@]}"; do
  dir="$out/$row"
  start=$(date +%s.%N)
  case "$row" in
    cube) $ff -q design scenarios/cube/scenario.yaml --method ifm --threads 2 --no-align -o "$dir" >/dev/null ;;
    peg) $ff -q design scenarios/peg/scenario.yaml --method ifm --threads 2 --no-align -o "$dir" >/dev/null ;;
    init)
      $ff -q init scenarios/stlbox/lblock.stl --gripper custom --mass-g 40 --threads 2 -o "$out/lblock" >/dev/null
      $ff -q design "$out/lblock/scenario.yaml" --threads 2 --no-align -o "$dir" >/dev/null ;;
    readme)
      $ff -q design scenarios/bracket/scenario.yaml --method ifm --objective aligned --initial-step 0.3 --budget 30 --grasps 50 \
        --threads 2 --no-align -o "$dir" >/dev/null ;;
    60x100) $ff -q design scenarios/bracket/scenario.yaml --method ifm --budget 60 --grasps 100 --threads 2 --no-align -o "$dir" >/dev/null ;;
    *) echo "unknown row '$row': cube, peg, init, readme or 60x100 expected" >&2; exit 2 ;;
  esac
  end=$(date +%s.%N)
  echo "$row $(echo "$end - $start" | bc)" >>"$out/times"
done
python3 - "$out" <<'PY'
import json, os, sys
sys.path.insert(0, "tests/bench")
import bench_record
out = sys.argv[1]
rows = []
for line in open(os.path.join(out, "times")):
    row, wall = line.split()
    d = json.load(open(os.path.join(out, row, "design.json")))
    q = d["quality"]
    c = q["evaluation"]
    rows.append({"row": row, "wall_s": round(float(wall), 1), "objective": q["objective"], "evaluations": d["evaluations"],
                 "grasps": c["grasps"], "aligned": c["success"], "aligned_share": round(q["aligned_share"], 3),
                 "held_share": round(q["held_share"], 3), "Q": round(q["Q"], 4),
                 "not_corrected": [a["axis"] + ": " + a["reason"] for a in d.get("capture", []) if not a["correctable"]]})
record = {**bench_record.header("targets"), "rows": rows}
bench_record.write(record)
print(f"# targets ({record['commit']}, {record['machine']})")
print(f"{'row':<8} {'objective':<9} {'evals':>5}  aligned          held    Q       wall")
for r in rows:
    print(f"{r['row']:<8} {r['objective']:<9} {r['evaluations']:>5}  {r['aligned']:>3} of {r['grasps']:<3} {100 * r['aligned_share']:>3.0f} %"
          f"  {100 * r['held_share']:>3.0f} %  {r['Q']:.4f}  {r['wall_s']:.0f} s")
    for n in r["not_corrected"]:
        print(f"         not corrected: {n}")
PY
