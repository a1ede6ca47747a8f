#!/usr/bin/env bash
# The overhead of `tdv sweep` per run, local and Slurm, against the run
# time, and the wall-clock speed-up of --jobs 2 over --jobs 1.  Each case is
# a sweep of 8 runs (2 x 2 points x 2 replicates) of one scene size, timed:
#   direct   the 8 `tdv run`s one after the other (no sweep)
#   jobs 1   tdv sweep --engine local --jobs 1
#   jobs 2   tdv sweep --engine local --jobs 2
#   slurm    tdv sweep --engine slurm (the cluster of scripts/slurm-start:
#            one node of this machine's cores)
# overhead local = (jobs 1 - direct) / 8; overhead slurm = (slurm - jobs 2)
# / 8 x 2 (the same two runs at once), both per run.  Each time is the
# least of 3 repeats (other work on the machine only adds time); the load
# average before is printed with the table.  Usage:
#   bench/sweep.sh [TDV] [WORKDIR]   (default build/release/tdv, /tmp/tdv_bench_sweep)
# Prints a Markdown table; writes nothing into the repository.
set -euo pipefail
cd "$(dirname "$0")/.."
tdv=$(realpath "${1:-build/release/tdv}")
work=${2:-/tmp/tdv_bench_sweep}
rm -rf "$work"
mkdir -p "$work"
slurm=1
sinfo -h >/dev/null 2>&1 || slurm=0

now() { date +%s.%N; }
seconds() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.3f", b - a }'; }
least() { awk -v a="$1" -v b="$2" 'BEGIN { print (a < b ? a : b) }'; }

# Seconds of the least of 3 runs of a command, each in a fresh output folder
# (the folder named by $out, removed before each run).
best_of_3() {
  local best=1e9 t0 t1
  for _ in 1 2 3; do
    rm -rf "$out"
    t0=$(now)
    "$@" >/dev/null 2>&1
    t1=$(now)
    best=$(least "$best" "$(seconds "$t0" "$t1")")
  done
  echo "$best"
}

direct_runs() { # the runs' own scenes, one after the other
  for d in "$work/$name.ref"/runs/*; do
    "$tdv" run "$d/scene.ini" --out "$out/$(basename "$d")"
  done
}

sweep_file() { # name nx ny duration
  cat >"$work/$1.ini" <<INI
[run]
seed = 1
duration = $4
output_every = 10
[initial]
nx = $2
ny = $3
[output]
pictures = 0
[sweep]
initial.shear = 0.1, 0.3
initial.noise = 0.05, 0.1
replicates = 2
INI
}

echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg), $(nproc) cores"
echo
echo "| runs of | run (s) | direct (s) | jobs 1 (s) | jobs 2 (s) | speed-up | local overhead / run (ms) | slurm (s) | slurm overhead / run (ms) |"
echo "|---|---|---|---|---|---|---|---|---|"
for case in "tiny 8 6 0.25" "small 16 12 1" "default 40 26 0.5"; do
  set -- $case
  name=$1
  sweep_file "$name" "$2" "$3" "$4"
  file="$work/$name.ini"
  "$tdv" sweep "$file" --out "$work/$name.ref" --jobs 1 >/dev/null 2>&1
  out=$work/$name.direct
  direct=$(best_of_3 direct_runs)
  out=$work/$name.j1
  j1=$(best_of_3 "$tdv" sweep "$file" --out "$out" --jobs 1)
  out=$work/$name.j2
  j2=$(best_of_3 "$tdv" sweep "$file" --out "$out" --jobs 2)
  if [ "$slurm" = 1 ]; then
    out=$work/$name.slurm
    sl=$(best_of_3 "$tdv" sweep "$file" --out "$out" --engine slurm)
    slo=$(awk -v s="$sl" -v j="$j2" 'BEGIN { printf "%.0f", (s - j) / 8 * 2 * 1000 }')
  else
    sl="(no Slurm)"
    slo="-"
  fi
  awk -v n="$name ($2 x $3, $4 tau)" -v d="$direct" -v a="$j1" -v b="$j2" -v s="$sl" -v so="$slo" \
    'BEGIN { printf "| %s | %.3f | %.2f | %.2f | %.2f | %.2f | %.1f | %s | %s |\n",
             n, d / 8, d, a, b, a / b, (a - d) / 8 * 1000, s, so }'
done
