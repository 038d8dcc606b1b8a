#!/usr/bin/env bash
# The MPI section of tests/bench/run (docs/performance.md, "Past one machine"): one batch of
# perturbed bracket grasps (PFO fingers, ODE) as 1 rank x 2 threads and as 2 ranks x 1 thread,
# alternated `repeats` times in one run, and the manager's cost per grasp from its -v line.
# Prints grasps/s of each, their ratio (the target: 2x1 >= 0.95 of 1x2), and per batch the
# manager's messages, bytes and busy time.
set -euo pipefail
cd "$(dirname "$0")/../.."
repeats="${1:-3}"
grasps="${FF_BENCH_MPI_GRASPS:-200}"
bin="${FF_BENCH_BIN:-build/fingerforge}"
command -v mpirun >/dev/null || { echo "mpi: mpirun not installed (libopenmpi-dev openmpi-bin)"; exit 0; }
scen=scenarios/bracket/scenario.yaml
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
# The batch alone (simulate --perturb prints "N perturbed grasps (...) in T s"): evaluate would
# add its quality indices, computed on every rank with that rank's threads after the batch.
batch_s() { sed -n 's/.* in \([0-9.]*\) s:$/\1/p' "$1" | tail -n 1; }
$bin -q simulate $scen --method pfo --perturb 4 --threads 2 >/dev/null  # renders cached, page cache warm
echo "## mpi: $grasps perturbed bracket grasps (pfo, ode), $repeats alternated repeats"
echo "| run | 1 rank x 2 threads (grasps/s) | 2 ranks x 1 thread (grasps/s) | ratio 2x1 / 1x2 |"
echo "|---|---|---|---|"
sum1=0; sum2=0
for r in $(seq 1 "$repeats"); do
  $bin simulate $scen --method pfo --perturb "$grasps" --threads 2 >"$out/t.log" 2>&1
  # --bind-to core: one core per rank (Open MPI's default for np <= 2, said explicitly so the
  # comparison does not hang on a default); rank 0's manager thread sleeps between messages.
  mpirun --allow-run-as-root --bind-to core -np 2 $bin -v simulate $scen --method pfo --perturb "$grasps" --threads 1 \
    >"$out/m.log" 2>&1
  t1=$(batch_s "$out/t.log"); t2=$(batch_s "$out/m.log")
  cmp -s <(grep -v ' in .* s:$' "$out/t.log") <(grep -v ' in .* s:$' "$out/m.log" | grep -v '^mpi:') \
    || echo "mpi: WARNING: the two runs' outcome counts differ"
  awk -v r="$r" -v a="$t1" -v b="$t2" -v n="$grasps" 'BEGIN { printf "| %d | %.2f | %.2f | %.3f |\n", r, n/a, n/b, a/b }'
  sum1=$(awk -v s="$sum1" -v a="$t1" 'BEGIN { print s + a }'); sum2=$(awk -v s="$sum2" -v b="$t2" 'BEGIN { print s + b }')
  grep '^mpi:' "$out/m.log" | sed 's/^/    /'
done
awk -v a="$sum1" -v b="$sum2" -v n="$grasps" -v k="$repeats" \
  'BEGIN { printf "| all | %.2f | %.2f | %.3f |\n", n*k/a, n*k/b, a/b }'
