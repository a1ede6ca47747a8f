#!/bin/sh
# pinned_walls.sh OUT [TDV] [DURATION] -- where the T1s of a patch with
# pinned walls happen (docs/elastic.md, "Pinned walls").  For seeds 1 and 2
# it runs the elastic model on a sheared lattice (40 x 26, s = 0.2, the
# default scene otherwise, [output] events = 1) twice, free and with
# [walls] kind = pinned, for DURATION tau (default 1), one process at a
# time, into OUT/<free|pinned>_<seed>/, and one step of the TDV model from
# the same seed for the initial mesh (OUT/init_<seed>/final.mesh).
# It prints a markdown table: every T1 of events.csv is put in the band of
# the least graph distance of its four vertices a, b, c, d from the outline
# in the initial mesh (the outline's vertices never change; distance 1: a
# vertex of a pinned cell), and the T1s of both runs are counted band by
# band up to the earlier of the two runs' last rows, with their ratio;
# "flip-backs" are flips that undo the edge's previous flip (A-B -> C-D ->
# A-B), which the reference's irreversible-T1 count removes
# (reference_code.md §7).
set -eu
out=${1:?usage: pinned_walls.sh OUT [TDV] [DURATION]}
tdv=${2:-build/release/tdv}
duration=${3:-1}
common="--set output.pictures=0 --set output.events=1 --set initial.shear=0.2 --set run.output_every=20"
mkdir -p "$out"

for seed in 1 2; do
  # shellcheck disable=SC2086 # $common is a list of arguments
  "$tdv" run cases/default.ini --out "$out/init_$seed" $common --set run.seed="$seed" \
    --set run.duration=0.005 2>/dev/null
  for walls in free pinned; do
    scene=$out/${walls}_$seed.ini
    { cat cases/default.ini; printf '[cells]\nmodel = elastic\n'
      [ "$walls" = pinned ] && printf '[walls]\nkind = pinned\n'; } >"$scene"
    # shellcheck disable=SC2086
    "$tdv" run "$scene" --out "$out/${walls}_$seed" $common --set run.seed="$seed" \
      --set run.duration="$duration" 2>/dev/null || [ $? -eq 1 ]
  done
done

echo "| seed | band (distance from the outline) | cells in band | T1s free | T1s pinned | pinned / free | flip-backs free | flip-backs pinned | up to t |"
echo "|---|---|---|---|---|---|---|---|---|"
for seed in 1 2; do
  end() { tail -n 1 "$out/$1_$seed/series.csv" | cut -d, -f2; }
  awk -v seed="$seed" -v tf="$(end free)" -v tp="$(end pinned)" '
    FNR == 1 { file++ }
    file == 1 && $1 == "vertices" { nv = $2; vline = FNR; next }
    file == 1 && vline && FNR <= vline + nv { if ($6 == 0) { dist[$1] = 0; queue[nq++] = $1 } next }
    file == 1 && $1 == "faces" { nf = $2; fline = FNR; next }
    file == 1 && fline && FNR <= fline + nf {
      for (i = 2; i <= 4; i++) for (j = 2; j <= 4; j++) if (i != j) nb[$i, ++deg[$i]] = $j
      next
    }
    file == 2 && FNR == 1 {          # breadth-first distances from the outline
      for (h = 0; h < nq; h++) {
        v = queue[h]
        for (k = 1; k <= deg[v]; k++) { w = nb[v, k]; if (!(w in dist)) { dist[w] = dist[v] + 1; queue[nq++] = w } }
      }
      for (v in dist) { d = dist[v] > 6 ? 6 : dist[v]; cells[d]++ }
      tend = tf < tp ? tf : tp
    }
    file >= 2 && FNR == 1 { FS = ","; $0 = $0; for (i = 1; i <= NF; i++) c[$i] = i; next }
    file >= 2 && $(c["t"]) <= tend + 1e-9 {
      d = 6
      for (i = 4; i <= 7; i++) if (dist[$i] < d) d = dist[$i]
      ab = ($4 < $5) ? $4 "-" $5 : $5 "-" $4
      cd = ($6 < $7) ? $6 "-" $7 : $7 "-" $6
      key = file SUBSEP $3
      back = (key in last && last[key] == ab)
      last[key] = cd
      n[file, d]++; nb_back[file, d] += back
    }
    END {
      for (d = 0; d <= 6; d++) {
        f = n[2, d] + 0; p = n[3, d] + 0
        printf "| %s | %s | %d | %d | %d | %s | %d | %d | %.3f |\n", seed, (d == 6 ? ">= 6" : d),
               cells[d], f, p, (f ? sprintf("%.2f", p / f) : "-"), nb_back[2, d], nb_back[3, d], tend
      }
    }' "$out/init_$seed/final.mesh" "$out/free_$seed/events.csv" "$out/pinned_$seed/events.csv"
done
