#!/bin/sh
# free_patch.sh OUT [TDV] [CAMPAIGN] -- the free-patch study of
# docs/free_patch.md.  Runs tdv on sheared lattices (s = 0.3, 5 tau, a row
# every 10 steps), one process at a time, into OUT/<campaign>/<run>/, and
# prints markdown tables made from the runs' own series.csv (every
# number is a column tdv wrote, or a mean of rows of one):
#   sizes     30x20 (seeds 1-6), 60x40 (1-3), 120x80 (1-2), both [passive]
#             ring modes, the default scene otherwise (about 8 minutes);
#   switches  60x40, seeds 1-3, the default scene with one modelling choice
#             changed at a time (about 6 minutes).
# Per run: the peak of elongation and aspect_ratio (first row of the largest
# value) and its time, their means over the reference's window (rows at
# steps 450, 460, ..., 490: t = 2.25-2.45 tau, reference_code.md §7) and
# their value at 5 tau; the fall-back rate ln(aspect peak / aspect at 5) /
# (t_end - t_peak) (0 when the peak is the last row); the flip-weighted
# mean of t1_Nx over t > 1.5 tau (the axis of the late T1s: < 0 shortens
# x); the late slope, the least-squares slope of ln aspect_ratio against t
# over t >= 2.5 tau (the drift once N is spent, without the upward bias of
# a peak picked from a noisy series: < 0 falls back); N at 2.5 tau; and the
# patch columns at the end.  A run that fails (exit 1) is kept up to its
# last good row: its end time says where it stopped.
#   long      30x20, seeds 1-4, 15 tau, both ring modes (about 2 minutes);
#   exchange  [passive] boundary = exchange: the sizes runs (30x20 seeds
#             1-6, 60x40 1-3, 120x80 1-2) and the long runs (30x20 seeds
#             1-4, 15 tau), both ring modes (about 6 minutes); a third
#             table gives the exchanges (boundary_exits, boundary_entries,
#             boundary_refused at the end).
#   fixes     [flatten] area_pull = absolute (the reference's), mean,
#             ring_free, ring_mean: 30x20 (seeds 1-6) and 60x40 (1-3), both
#             ring modes (about 15 minutes).
#   fixes2    area_pull = ring_free with boundary = exchange (30x20 seeds
#             1-6, 60x40 1-3, both ring modes), and the dynamic ring's
#             switches (60x40, seeds 1-3: ring_rate = 0, mu_area = 0)
#             (about 8 minutes).
#   fixes3    the static ring with more seeds: the reference, boundary =
#             exchange, and area_pull = ring_free with boundary = exchange
#             on 30x20 (seeds 1-12), the first and the last on 60x40 (1-6)
#             (about 20 minutes).
#   fixes4    area_pull = ring_mean, static ring, on the seeds of fixes3
#             (about 8 minutes).
#   outline   30x20 and 60x40, seed 1: the reference and area_pull =
#             ring_free, static ring, each run stopped every 100 steps and
#             resumed (byte-identical to a run never stopped, README), its
#             final.mesh kept as snap_<step>.mesh, with events.csv; prints
#             bench/free_patch_outline.py's tables of each run (the outline
#             and the ring over time, where the late T1s happen) instead of
#             the tables below (about 2 minutes).
# TABLES_ONLY=1 in the environment skips the runs and tabulates those
# already in OUT/<campaign> (not for outline).
set -eu
out=${1:?usage: free_patch.sh OUT [TDV] [sizes|switches|long|exchange|fixes|fixes2|fixes3|fixes4|outline]}
tdv=${2:-build/release/tdv}
campaign=${3:-sizes}
common="--set output.pictures=0 --set initial.shear=0.3 --set run.duration=5 --set run.output_every=10"
rows=$out/$campaign/rows.tsv
mkdir -p "$out/$campaign"
: >"$rows"

# run GROUP SEED NX NY [--set ...]: one run, its numbers appended to $rows.
run() {
  group=$1 seed=$2 nx=$3 ny=$4
  shift 4
  dir=$out/$campaign/$(echo "$group" | tr ' =' '_-')_seed$seed
  # shellcheck disable=SC2086 # $common is a list of arguments
  [ -n "${TABLES_ONLY:-}" ] ||
    "$tdv" run cases/default.ini --out "$dir" $common --set initial.nx="$nx" \
      --set initial.ny="$ny" --set run.seed="$seed" "$@" 2>/dev/null || [ $? -eq 1 ]
  awk -F, -v group="$group" -v seed="$seed" '
    NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
    function at(k) { return $(c[k]) }
    {
      t = at("t"); e = at("elongation"); a = at("aspect_ratio")
      if (e > pe) { pe = e; tpe = t }
      if (a > pa) { pa = a; tpa = t }
      if (at("step") >= 450 && at("step") <= 490) { ew += e; aw += a; nw++ }
      if (t > 2.4999 && t < 2.5001) N25 = at("N")
      if (t > 1.5) { d = at("t1_total") - last; nf += d; sx += at("t1_Nx") * d }
      if (t > 2.4999) { la = log(a); ln++; lt += t; ll += la; ltt += t * t; ltl += t * la }
      last = at("t1_total")
      if (NR == 2) P0 = at("perimeter")
      tend = t; e5 = e; a5 = a; P5 = at("perimeter"); I5 = at("isoperimetric"); r5 = at("ring_fraction")
      b5 = at("boundary_active"); o5 = at("boundary_obtuse"); g5 = at("boundary_angle")
      q5 = at("q_reset"); cells = at("cells")
      if ("boundary_exits" in c) { x5 = at("boundary_exits"); y5 = at("boundary_entries"); z5 = at("boundary_refused") }
    }
    END {
      OFS = "\t"
      print group, seed, cells, pe, tpe, ew / nw, e5, pa, tpa, aw / nw, a5,
            (tend > tpa ? log(pa / a5) / (tend - tpa) : 0), sx / nf, N25, P0, P5, I5, r5, b5, o5,
            g5 * 180 / 3.141592653589793, q5, tend, x5 + 0, y5 + 0, z5 + 0,
            (ln > 1 ? (ln * ltl - lt * ll) / (ln * ltt - lt * lt) : 0)
    }' "$dir/series.csv" >>"$rows"
}

# snapshots GROUP NX NY [--set ...]: one run of seed 1 stopped every 100
# steps, its outline tables printed.
snapshots() {
  group=$1 nx=$2 ny=$3
  shift 3
  dir=$out/$campaign/$(echo "$group" | tr ' =' '_-')
  rm -rf "$dir"
  # shellcheck disable=SC2086 # $common is a list of arguments
  "$tdv" run cases/default.ini --out "$dir" $common --set output.events=1 --set initial.nx="$nx" \
    --set initial.ny="$ny" --set run.seed=1 "$@" --stop-after 1 2>/dev/null || [ $? -eq 3 ]
  cp "$dir/final.mesh" "$dir/snap_1.mesh"
  for step in 100 200 300 400 500 600 700 800 900; do
    "$tdv" run --resume "$dir" --stop-after $step 2>/dev/null || [ $? -eq 3 ]
    cp "$dir/final.mesh" "$dir/snap_$step.mesh"
  done
  "$tdv" run --resume "$dir" 2>/dev/null
  cp "$dir/final.mesh" "$dir/snap_1000.mesh"
  echo "#### $group"
  echo
  python3 "$(dirname "$0")/free_patch_outline.py" "$dir"
  echo
}

case $campaign in
  fixes3)
    x="--set passive.boundary=exchange"
    # shellcheck disable=SC2086 # $x is a list of arguments
    for seed in 1 2 3 4 5 6 7 8 9 10 11 12; do
      run "30x20 static reference" "$seed" 30 20
      run "30x20 static exchange" "$seed" 30 20 $x
      run "30x20 static area_pull=ring_free exchange" "$seed" 30 20 --set flatten.area_pull=ring_free $x
    done
    # shellcheck disable=SC2086 # $x is a list of arguments
    for seed in 1 2 3 4 5 6; do
      run "60x40 static reference" "$seed" 60 40
      run "60x40 static area_pull=ring_free exchange" "$seed" 60 40 --set flatten.area_pull=ring_free $x
    done
    ;;
  fixes4)
    for seed in 1 2 3 4 5 6 7 8 9 10 11 12; do
      run "30x20 static area_pull=ring_mean" "$seed" 30 20 --set flatten.area_pull=ring_mean
    done
    for seed in 1 2 3 4 5 6; do
      run "60x40 static area_pull=ring_mean" "$seed" 60 40 --set flatten.area_pull=ring_mean
    done
    ;;
  outline)
    snapshots "30x20 reference" 30 20
    snapshots "30x20 area_pull=ring_free" 30 20 --set flatten.area_pull=ring_free
    snapshots "60x40 reference" 60 40
    snapshots "60x40 area_pull=ring_free" 60 40 --set flatten.area_pull=ring_free
    exit 0
    ;;
  sizes)
    for ring in static dynamic; do
      for seed in 1 2 3 4 5 6; do run "30x20 $ring" "$seed" 30 20 --set passive.ring=$ring; done
      for seed in 1 2 3; do run "60x40 $ring" "$seed" 60 40 --set passive.ring=$ring; done
      for seed in 1 2; do run "120x80 $ring" "$seed" 120 80 --set passive.ring=$ring; done
    done
    ;;
  switches)
    for seed in 1 2 3; do
      run "reference (default)" "$seed" 60 40
      run "ring=dynamic" "$seed" 60 40 --set passive.ring=dynamic
      run "boundary_target=face" "$seed" 60 40 --set flatten.boundary_target=face
      run "ring_rate=0" "$seed" 60 40 --set passive.ring_rate=0
      run "ring_rate=24" "$seed" 60 40 --set passive.ring_rate=24
      run "mu_area=0" "$seed" 60 40 --set flatten.mu_area=0
      run "mu_area=0.1" "$seed" 60 40 --set flatten.mu_area=0.1
      run "T1 0.06, refractory 20" "$seed" 60 40 --set t1.threshold=0.06 --set t1.refractory=20
      run "relax=inf" "$seed" 60 40 --set flatten.relax=inf
    done
    ;;
  long)
    for ring in static dynamic; do
      for seed in 1 2 3 4; do
        run "30x20 $ring, 15 tau" "$seed" 30 20 --set run.duration=15 --set passive.ring=$ring
      done
    done
    ;;
  exchange)
    x="--set passive.boundary=exchange"
    for ring in static dynamic; do
      # shellcheck disable=SC2086 # $x is a list of arguments
      {
        for seed in 1 2 3 4 5 6; do run "30x20 $ring exchange" "$seed" 30 20 --set passive.ring=$ring $x; done
        for seed in 1 2 3; do run "60x40 $ring exchange" "$seed" 60 40 --set passive.ring=$ring $x; done
        for seed in 1 2; do run "120x80 $ring exchange" "$seed" 120 80 --set passive.ring=$ring $x; done
        for seed in 1 2 3 4; do
          run "30x20 $ring exchange, 15 tau" "$seed" 30 20 --set run.duration=15 --set passive.ring=$ring $x
        done
      }
    done
    ;;
  fixes)
    for ring in static dynamic; do
      for pull in absolute mean ring_free ring_mean; do
        for seed in 1 2 3 4 5 6; do
          run "30x20 $ring area_pull=$pull" "$seed" 30 20 --set passive.ring=$ring --set flatten.area_pull=$pull
        done
        for seed in 1 2 3; do
          run "60x40 $ring area_pull=$pull" "$seed" 60 40 --set passive.ring=$ring --set flatten.area_pull=$pull
        done
      done
    done
    ;;
  fixes2)
    for ring in static dynamic; do
      x="--set passive.ring=$ring --set flatten.area_pull=ring_free --set passive.boundary=exchange"
      # shellcheck disable=SC2086 # $x is a list of arguments
      {
        for seed in 1 2 3 4 5 6; do run "30x20 $ring area_pull=ring_free exchange" "$seed" 30 20 $x; done
        for seed in 1 2 3; do run "60x40 $ring area_pull=ring_free exchange" "$seed" 60 40 $x; done
      }
    done
    for seed in 1 2 3; do
      run "60x40 dynamic ring_rate=0" "$seed" 60 40 --set passive.ring=dynamic --set passive.ring_rate=0
      run "60x40 dynamic mu_area=0" "$seed" 60 40 --set passive.ring=dynamic --set flatten.mu_area=0
    done
    ;;
  *)
    echo "free_patch.sh: unknown campaign $campaign" >&2
    exit 2
    ;;
esac

# means "COLUMNS" "FORMATS": a row per group of $rows (in the order groups
# first appear): its run count and, for each listed column of rows.tsv, the
# mean and the sample standard deviation, both printed with that column's
# format (the spread without its sign).
means() {
  awk -F'\t' -v cols="$1" -v fmts="$2" '
    BEGIN { nc = split(cols, col, " "); split(fmts, fmt, " ") }
    { g = $1; if (!(g in n)) order[++ng] = g; n[g]++
      for (k = 1; k <= nc; k++) { s[g, k] += $(col[k]); s2[g, k] += $(col[k]) * $(col[k]) } }
    END {
      for (i = 1; i <= ng; i++) {
        g = order[i]; line = sprintf("| %s | %d", g, n[g])
        for (k = 1; k <= nc; k++) {
          m = s[g, k] / n[g]; v = n[g] > 1 ? (s2[g, k] - n[g] * m * m) / (n[g] - 1) : 0
          sd = fmt[k]; sub(/\+/, "", sd)
          line = line sprintf(" | " fmt[k] " +- " sd, m, v > 0 ? sqrt(v) : 0)
        }
        print line " |"
      }
    }' "$rows"
}

echo "| run | seed | cells | end t | elong. peak (t) | elong. 2.25-2.45 | elong. end | aspect peak (t) | aspect 2.25-2.45 | aspect end | fall-back /tau | late slope /tau | late T1 axis | N 2.5 | P 0 | P end | iso end | ring end | active at bdry end | obtuse bdry end | corner angle end | q_reset end |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
awk -F'\t' '{ printf "| %s | %d | %d | %.2f | %.3f (%.2f) | %.3f | %.3f | %.3f (%.2f) | %.3f | %.3f | %.3f | %+.3f | %+.3f | %.3f | %.1f | %.1f | %.3f | %.3f | %.3f | %.3f | %.1f | %.3f |\n",
  $1, $2, $3, $23, $4, $5, $6, $7, $8, $9, $10, $11, $12, $27, $13, $14, $15, $16, $17, $18, $19, $20, $21, $22 }' "$rows"
echo
echo "Means over the seeds of each group (the spread is the sample standard deviation):"
echo
echo "| group | runs | elong. peak | elong. 2.25-2.45 | elong. end | aspect peak | aspect 2.25-2.45 | aspect end | fall-back /tau | late slope /tau | late T1 axis |"
echo "|---|---|---|---|---|---|---|---|---|---|---|"
means "4 6 7 8 10 11 12 27 13" "%.3f %.3f %.3f %.3f %.3f %.3f %.3f %+.3f %+.3f"
echo
echo "The outline at the end, means over the seeds of each group:"
echo
echo "| group | runs | P end | iso end | obtuse bdry end | corner angle end |"
echo "|---|---|---|---|---|---|"
means "16 17 20 21" "%.1f %.3f %.3f %.1f"
if [ "$campaign" = exchange ] || [ "$campaign" = fixes2 ] || [ "$campaign" = fixes3 ]; then
  echo
  echo "Exchanges since t = 0, at the end of each run:"
  echo
  echo "| run | seed | end t | faces left | faces entered | entries refused |"
  echo "|---|---|---|---|---|---|"
  awk -F'\t' '{ printf "| %s | %d | %.2f | %d | %d | %d |\n", $1, $2, $23, $24, $25, $26 }' "$rows"
fi
