#!/usr/bin/env bash
# Search strategies against each other: for cube, bracket and heatshield IFM (objective
# aligned), the best design found after k evaluations, for Nelder–Mead from the start with the
# paper's first step (0.1 of each parameter's range), with a larger one (0.3), and a global
# search first (DIRECT-L, then Nelder–Mead from its best; CRS2, likewise). Same seed, same
# evaluation set for all. Writes tests/bench/results/strategies.json (commit, machine, figures)
# and prints a table. Usage: tests/bench/strategies.sh [budget] [grasps]   (default 30 50)
set -euo pipefail
cd "$(dirname "$0")/../.."
budget="${1:-30}"
grasps="${2:-50}"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
strategies=("nelder-mead:0.1" "nelder-mead:0.3" "direct-l+nelder-mead:0.1" "crs2+nelder-mead:0.1")
for s in cube bracket heatshield; do
  for st in "${strategies[@]}"; do
    alg="${st%%:*}" step="${st##*:}"
    dir="$out/$s-${alg}-${step}"
    start=$(date +%s.%N)
    build/fingerforge -q design "scenarios/$s/scenario.yaml" --method ifm --objective aligned --algorithm "$alg" \
      --initial-step "$step" --budget "$budget" --grasps "$grasps" --threads 2 --no-align -o "$dir" >/dev/null
    end=$(date +%s.%N)
    echo "$s $alg $step $(echo "$end - $start" | bc)" >>"$out/times"
  done
done
python3 - "$out" "$budget" "$grasps" <<'PY'
import json, os, sys
sys.path.insert(0, "tests/bench")
import bench_record
out, budget, grasps = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
times = {}
for line in open(os.path.join(out, "times")):
    s, alg, step, t = line.split()
    times[(s, alg, step)] = float(t)
rows = []
for (s, alg, step), wall in times.items():
    entries = [json.loads(l) for l in open(os.path.join(out, f"{s}-{alg}-{step}", "journal.jsonl"))]
    best, curve = None, []
    for e in entries:
        if best is None or e["score"] > best["score"]:
            best = e
        curve.append({"k": e["k"] + 1, "best_score": round(best["score"], 4),
                      "best_aligned": best["counts"].get("success", 0), "best_Q": round(best["Q"], 4)})
    rows.append({"scenario": s, "algorithm": alg, "initial_step": float(step), "wall_s": round(wall, 1),
                 "best_aligned": best["counts"].get("success", 0), "grasps": grasps, "best_Q": round(best["Q"], 4),
                 "best_params": {k: round(v, 3) for k, v in best["params"].items()},
                 "curve": [c for c in curve if c["k"] in (1, 5, 10, 15, 20, 25, 30, 40, 50, 60) or c["k"] == len(curve)]})
record = {**bench_record.header("strategies"), "budget": budget, "grasps": grasps, "objective": "aligned", "rows": rows}
bench_record.write(record)
print(f"# strategies: {budget} evaluations of {grasps} grasps, objective aligned ({record['commit']}, {record['machine']})")
print(f"{'scenario':<11} {'strategy':<22} {'step':>4}  aligned after k = 10 / 20 / {budget}   best Q   wall")
for r in rows:
    at = {c["k"]: c["best_aligned"] for c in r["curve"]}
    print(f"{r['scenario']:<11} {r['algorithm']:<22} {r['initial_step']:>4}  {at.get(10, '-'):>3} / {at.get(20, '-'):>3} / {r['best_aligned']:>3} of {grasps}"
          f"   {r['best_Q']:.4f}  {r['wall_s']:.0f} s")
PY
